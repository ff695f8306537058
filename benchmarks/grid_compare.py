#!/usr/bin/python3
"""Compare sweeps case by case: sigma*_xy/E, gamma* and the class of each case in several results.csv files,
each against the first (the reference), as a markdown table and a summary line per file.

    /usr/bin/python3 benchmarks/grid_compare.py docs/images/reproduction/paper_results.csv \
        runs/a/results.csv runs/b/results.csv [--labels paper a b] [--class breakage] [--csv-out out.csv] \
        [--stress sigma_xy_peak_over_E --strain gamma_peak] [--all]

Cases are matched by name and taken from the reference's grid only (dislocation yes, alpha and mu on the
default grid: no bisection or control rows; --all keeps every case of the reference). --stress and --strain
compare other results.csv columns than the headline sigma*_xy/E and gamma* (the first drop's, the glide
peak's: docs/sweeps.md, "Outputs"). --class keeps the cases whose
class in the reference is that one. The summary counts the cases within 1 % and 2 % of the reference and
the largest deviation; --csv writes the same table as CSV.
"""
import argparse
import csv
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from analysis.results.grid_tables import grid_rows  # noqa: E402
from analysis.results.sweep import read_results  # noqa: E402


def deviation(value, ref):
    """Relative deviation of value from ref, or None where either is missing."""
    if value is None or ref is None or ref == 0:
        return None
    return value / ref - 1.0


def compare(tables, klass=None, every=False):
    """[(case, [row or None per table])] of the reference's grid cases (every case with `every`; of class klass,
    if given), by alpha, mu."""
    grid = ({(r["alpha"], r["mu"], r["case"]): r for r in tables[0].values()} if every
            else grid_rows(tables[0].values()))
    names = [grid[k]["case"] for k in sorted(grid) if klass is None or grid[k].get("class") == klass]
    return [(n, [t.get(n) for t in tables]) for n in names]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", nargs="+", help="results.csv files, the reference first")
    ap.add_argument("--labels", nargs="+", default=None)
    ap.add_argument("--class", dest="klass", default=None, help="only cases of this class in the reference")
    ap.add_argument("--csv-out", dest="csv_out", default=None)
    ap.add_argument("--stress", default="sigma_xy_star_over_E", help="the stress column (default %(default)s)")
    ap.add_argument("--strain", default="gamma_star", help="the strain column (default %(default)s)")
    ap.add_argument("--all", action="store_true", help="every case of the reference, not only its grid")
    args = ap.parse_args(argv)
    if len(args.csv) < 2:
        ap.error("give the reference and at least one results.csv to compare with it")
    labels = args.labels or [Path(p).parent.name or p for p in args.csv]
    if len(labels) != len(args.csv):
        ap.error(f"--labels: {len(labels)} labels for {len(args.csv)} files")
    tables = [{r["case"]: r for r in read_results(p)} for p in args.csv]
    missing = [c for c in (args.stress, args.strain) if tables[0] and c not in next(iter(tables[0].values()))]
    if missing:
        ap.error(f"no column {', '.join(missing)} in {args.csv[0]}")
    rows = compare(tables, args.klass, args.all)
    sxy, gam = args.stress, args.strain
    sname = "σ*_xy/E" if sxy == "sigma_xy_star_over_E" else sxy
    gname = "γ*" if gam == "gamma_star" else gam
    head = ["α, μ", f"class ({labels[0]})", f"{sname} {labels[0]}", f"{gname} {labels[0]}"]
    for lab in labels[1:]:
        head += [f"{sname} {lab}", f"vs {labels[0]}", f"{gname} {lab}", f"class {lab}"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    flat, devs = [], [[] for _ in labels[1:]]
    for name, rs in rows:
        ref = rs[0]
        cells = [f"{ref['alpha']:g}, {ref['mu']:g}", ref["class"], _g(ref[sxy]), _g(ref[gam])]
        for k, r in enumerate(rs[1:]):
            if r is None:
                cells += ["–"] * 4
                continue
            d = deviation(r.get(sxy), ref[sxy])
            if d is not None:
                devs[k].append(d)
            mark = "" if r["class"] == ref["class"] else " (differs)"
            cells += [_g(r.get(sxy)), "–" if d is None else f"{100 * d:+.2f} %", _g(r.get(gam)),
                      r["class"] + mark]
        print("| " + " | ".join(cells) + " |")
        flat.append(cells)
    print()
    for lab, ds in zip(labels[1:], devs):
        if ds:
            print(f"- {lab}: {len(ds)} cases; within 1 %: {sum(abs(d) <= 0.01 for d in ds)}, within 2 %: "
                  f"{sum(abs(d) <= 0.02 for d in ds)}; largest {100 * max(ds, key=abs):+.2f} %")
    if args.csv_out:
        with open(args.csv_out, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(head)
            w.writerows(flat)
    return 0


def _g(v):
    return "–" if v is None else format(v, ".5e")


if __name__ == "__main__":
    sys.exit(main())
