"""Layer io: what a case wrote, read into numpy (dump frames, the time series, the LAMMPS log, atom types),
and files written atomically (a reader sees the old file or the whole new one). Imports no other layer."""
