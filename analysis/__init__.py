"""Analysis library of the dislocation-glide project: running LAMMPS cases, reading their outputs, measuring
the yield point and the dislocation, results of sweeps, figures. Run with Debian's /usr/bin/python3 (numpy,
matplotlib, scipy, ase, MDAnalysis); every tool is a command of `python3 -m analysis` (scripts/analysis).

Its folders are layers; a module imports only from its own layer and the layers before it in this list
(tests/python/project/test_analysis_imports.py reads the list from here and enforces it):

    io -> reference -> measures -> run -> results -> studies -> figures -> cli

    io         reading what a case wrote (dumps, time series, logs, atom types) and writing files atomically
    reference  independent references: the force law, the lattice generator
    measures   what a frame or a series says: core, defects, hexatic order, coordination, yield point, glide,
               the glide/breakage class
    run        running LAMMPS: the lmp/plugin paths, presets and case directories, the partition launcher
    results    one case's summary, a sweep's results.csv, the claims and grid tables made from them
    studies    runs that decide their next cases from results: the second pass, mu_c, rate, glide, window
    figures    matplotlib, set up once in figures/style.py: case plots, discs, the paper's figures, sweeps,
               movies
    cli        the command lines (analysis/__main__.py dispatches to them)
"""
from pathlib import Path

# the project's version: the one line of the top-level VERSION file (CMakeLists.txt reads the same file)
__version__ = (Path(__file__).resolve().parent.parent / "VERSION").read_text().strip()
