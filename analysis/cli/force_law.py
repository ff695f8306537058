"""Independent reference implementation of the paper's contact law (Method, Eqs. (3)-(4)).

The command line of analysis.reference.force_law (python3 -m analysis force-law).
"""
import sys
import argparse

from ..reference import force_law
from ..reference.force_law import PAPER, e_pair_for, k_n, k_tau, kappa, particle_mass, predicted_restitution


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m analysis force-law", description=force_law.__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--e", type=float, action="append",
                   help="requested restitution coefficient (repeatable; default 0.3 0.6 0.9)")
    args = p.parse_args(argv)
    es = args.e or [0.3, 0.6, 0.9]
    pr = PAPER
    m = particle_mass(pr["d"], pr["rho"])
    print(f"paper's particles: d={pr['d']} m={m:.6g} kg  k_n={k_n(pr['E'], pr['nu'], pr['d']):.8g} N/m^1.5  "
          f"k_tau={k_tau(pr['E'], pr['nu'], pr['d']):.8g} N/m^1.5")
    print(f"{'e':>8} {'kappa(e)':>10} {'e_pair':>10} {'e_eff paper':>12} {'e_eff restitution':>18}")
    for e in es:
        print(f"{e:8.4f} {kappa(e):10.6f} {e_pair_for(e):10.6f} {predicted_restitution(e, 'paper'):12.6f} "
              f"{predicted_restitution(e, 'restitution'):18.6f}")


if __name__ == "__main__":
    sys.exit(main())
