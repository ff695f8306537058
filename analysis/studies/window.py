"""How long must the shear go on after the first drop for the glide/breakage class to be final?

Re-classifies finished cases (analysis.measures.classify) as if their shear had stopped `window` strain after the
first drop: the class of analysis.measures.classify from the defect counts of the shear.dump frames up to gamma* + window
(summary.json's defect_counts, analysis.measures.defect_trace) and the core's v_d/(N_x v_w) up to there, compared with
the reference class, the one at the paper's gamma ~ 0.13 (analysis.measures.classify.REFERENCE_STRAIN). A shorter post-yield window is a lever only for the
cases where it gives the reference class (docs/sweeps.md).

    python3 -m analysis window-study runs/ref013 --windows 0.01 0.02 0.03 --csv out.csv
"""
import json
from pathlib import Path

from ..io.series import read_series
from ..measures.classify import core_kinematics, defect_class
from ..measures.defect_trace import truncated


def truncated_classes(case_dir, windows):
    """{window: defect_class block} of a finished case (summary.json with a first drop and defect counts) for
    the shear cut at gamma* + window; None if the case has no first drop."""
    summary = json.loads((Path(case_dir) / "summary.json").read_text())
    y = summary["results"].get("yield")
    if not y:
        return None
    counts = summary["sweep"]["defect_counts"]
    p = summary.get("parameters") or {}
    series = read_series(Path(case_dir) / "shear.csv")
    out = {}
    for w in windows:
        cut = float(y["gamma"]) + w
        kin = None
        if all(k in p for k in ("Nx", "Ny", "alpha", "d")):
            kin, _ = core_kinematics(series, y["index"], p["Nx"], p["Ny"], p["alpha"] * p["d"], until=cut)
        out[w] = defect_class(truncated(counts, cut), True, at=cut, ratio=kin["ratio"] if kin else None)
        out[w]["glide_ratio"] = kin["ratio"] if kin else None
    return out
