"""benchmarks/grid_compare.py: cases matched by name on the reference's grid (bisection and control rows left
out), each file's sigma*_xy against the reference's, the class filter, a missing case and the summary counts."""
import csv
import subprocess
import sys

from analysis.run.lammps_run import ROOT

COLUMNS = ("case", "alpha", "mu", "dislocation", "class", "sigma_xy_star_over_E", "gamma_star")


def write(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        w.writerows(rows)
    return str(path)


def test_compare_counts_and_filters(tmp_path):
    ref = write(tmp_path / "ref.csv", [
        ("a0.93_mu0.1", 0.93, 0.1, "yes", "glide", 1.0e-3, 0.02),
        ("a0.93_mu0.5", 0.93, 0.5, "yes", "breakage", 6.0e-3, 0.06),
        ("a0.97_mu0.5", 0.97, 0.5, "yes", "breakage", 2.0e-3, 0.03),
        ("a0.93_mu0.116667", 0.93, 0.116667, "yes", "breakage", 3.0e-3, 0.03),     # bisection: not on the grid
        ("a0.93_mu0.1_nodisl", 0.93, 0.1, "no", "breakage", 5.0e-3, 0.05)])       # control crystal
    other = write(tmp_path / "other.csv", [
        ("a0.93_mu0.1", 0.93, 0.1, "yes", "glide", 1.001e-3, 0.02),              # +0.1 %
        ("a0.93_mu0.5", 0.93, 0.5, "yes", "glide", 6.09e-3, 0.06)])              # +1.5 %, class differs
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "grid_compare.py"), ref, other, "--labels", "ref",
                           "new", "--csv-out", str(tmp_path / "cmp.csv")], capture_output=True, text=True, check=True)
    lines = [l for l in proc.stdout.splitlines() if l.startswith("| 0.")]
    assert [l.split("|")[1].strip() for l in lines] == ["0.93, 0.1", "0.93, 0.5", "0.97, 0.5"]
    assert "+0.10 %" in lines[0] and "+1.50 %" in lines[1] and "glide (differs)" in lines[1]
    assert lines[2].count("–") == 4                                             # not in the other file
    assert "- new: 2 cases; within 1 %: 1, within 2 %: 2; largest +1.50 %" in proc.stdout
    assert len(list(csv.reader(open(tmp_path / "cmp.csv")))) == 4
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "grid_compare.py"), ref, other, "--class",
                           "breakage"], capture_output=True, text=True, check=True)
    assert [l.split("|")[1].strip() for l in proc.stdout.splitlines() if l.startswith("| 0.")] == ["0.93, 0.5", "0.97, 0.5"]


def test_compare_other_columns_and_every_case(tmp_path):
    """--stress/--strain compare another pair of columns (here the glide peak's), --all keeps the bisection
    and control rows, and a column the reference lacks is an error naming it."""
    cols = COLUMNS + ("sigma_xy_peak_over_E", "gamma_peak")
    def table(name, rows):
        with open(tmp_path / name, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(cols)
            w.writerows(rows)
        return str(tmp_path / name)
    ref = table("ref.csv", [("a0.93_mu0.1", 0.93, 0.1, "yes", "glide", 1.0e-3, 0.02, 1.1e-3, 0.022),
                            ("a0.93_mu0.116667", 0.93, 0.116667, "yes", "glide", 1.2e-3, 0.03, 1.3e-3, 0.032)])
    other = table("other.csv", [("a0.93_mu0.1", 0.93, 0.1, "yes", "glide", 0.9e-3, 0.02, 1.1099e-3, 0.022),
                                ("a0.93_mu0.116667", 0.93, 0.116667, "yes", "glide", 1.2e-3, 0.03, 1.2e-3, 0.031)])
    run = lambda *a: subprocess.run([sys.executable, str(ROOT / "benchmarks" / "grid_compare.py"), ref, other, "--labels",
                                     "ref", "other", *a], capture_output=True, text=True)
    proc = run("--stress", "sigma_xy_peak_over_E", "--strain", "gamma_peak")
    assert proc.returncode == 0 and "- other: 1 cases; within 1 %: 1, within 2 %: 1; largest +0.90 %" in proc.stdout
    assert "sigma_xy_peak_over_E ref" in proc.stdout.splitlines()[0]
    proc = run("--stress", "sigma_xy_peak_over_E", "--strain", "gamma_peak", "--all")
    assert "- other: 2 cases; within 1 %: 1, within 2 %: 1; largest -7.69 %" in proc.stdout
    proc = run("--stress", "sigma_xy_nowhere")
    assert proc.returncode == 2 and "no column sigma_xy_nowhere" in proc.stderr
