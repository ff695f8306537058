"""Analysis library of the dislocation-glide project: running LAMMPS cases, reading their outputs,
yield detection, pictures. Run with Debian's /usr/bin/python3 (numpy, matplotlib, ase, MDAnalysis)."""
from pathlib import Path

# the project's version: the one line of the top-level VERSION file (CMakeLists.txt reads the same file)
__version__ = (Path(__file__).resolve().parent.parent / "VERSION").read_text().strip()
