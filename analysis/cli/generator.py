"""Independent generator of the dislocated bicrystal, stock tools only (ase + a LAMMPS data file).

The command line of analysis.reference.generator (python3 -m analysis generator).
"""
import argparse
import sys

from ..reference.generator import CONVENTIONS, TYPES, write_data


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m analysis generator",
                                 description="Write the dislocated bicrystal as a LAMMPS data file (atom_style sphere).")
    ap.add_argument("--Nx", type=int, required=True)
    ap.add_argument("--Ny", type=int, required=True)
    ap.add_argument("--alpha", type=float, required=True)
    ap.add_argument("--d", type=float, default=1.0e-3, help="diameter [m] (default %(default)s)")
    ap.add_argument("--rho", type=float, default=1000.0, help="density [kg/m^3] (default %(default)s)")
    ap.add_argument("--dislocation", choices=("yes", "no"), default="yes")
    ap.add_argument("--types", type=int, nargs=3, default=TYPES, metavar=("BULK", "BOTTOM", "TOP"))
    ap.add_argument("--mass-convention", choices=CONVENTIONS, default="volume",
                    help="how the LAMMPS reading the file turns density into mass (4Jul2026: volume, "
                         "29Sep2021 and 4Feb2025: volume-computed)")
    ap.add_argument("-o", "--output", required=True)
    args = ap.parse_args(argv)
    try:
        atoms = write_data(args.output, args.Nx, args.Ny, args.alpha, args.d, args.rho, args.dislocation == "yes",
                           tuple(args.types), args.mass_convention, ntypes=max(3, *args.types))
    except (ValueError, RuntimeError) as exc:
        print(f"generator: {exc}", file=sys.stderr)
        return 2
    print(f"{args.output}: {len(atoms)} atoms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
