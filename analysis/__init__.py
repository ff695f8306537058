"""Analysis library of the dislocation-glide project: running LAMMPS cases, reading their outputs,
yield detection, pictures. Run with Debian's /usr/bin/python3 (numpy, matplotlib, ase, MDAnalysis)."""
