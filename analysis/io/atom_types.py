"""Atom types of the bicrystal: the bulk, the bottom wall row, the top wall row.

The same numbers are set in inputs/include/geometry.lmp (type_bulk, type_bottom, type_top) and are the defaults
of fix dislocation/lattice; tests/python/project/test_single_sources.py compares the three.
"""
BULK = 1
BOTTOM = 2
TOP = 3
BULK_TYPES = (BULK,)
