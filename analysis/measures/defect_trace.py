"""The defects of a case over its shear: analysis.measures.defects on the relaxed frame and on every shear.dump frame.

    trace = defect_trace(case_dir)
    trace["gamma"], trace["n_dislocations"], trace["excess"], ...      one entry per frame, relaxed first
    trace["frames"][k]["dislocations"]                                    positions, Burgers vectors

Per frame: the strain (0 for the relaxed crystal), the counts of analysis.measures.defects (dislocations, point defects,
disordered clusters and their sites), the dislocations' largest distance from the glide plane in rows, the
positions of the dislocations, and the excess over the relaxed crystal,

    excess = |n_dislocations - n_dislocations(relaxed)| + n_point + n_disordered

the number of defects the shear has made (or removed) beyond the relaxed crystal's own: 0 while the relaxed
crystal's one dislocation carries the strain alone; the point defects and disordered clusters of the relaxed
crystal (none at the paper's size, tests/python/measures/test_defects.py) are subtracted too. A frame written twice
(a resumed run's appended frame, the deck's final write_dump) counts once, its last copy.
"""
from pathlib import Path

from ..io.dump import iter_dump, last_frame
from ..io.series import gamma_at_step, read_series
from .defects import find_defects

COUNTS = ("n_dislocations", "n_point", "n_disordered", "disordered_sites", "defect_sites", "max_rows_from_glide_plane")


def _frames(path):
    frames = {}
    for f in iter_dump(path):
        frames[f["timestep"]] = f
    return [frames[k] for k in sorted(frames)]


def frame_record(frame, gamma):
    """One frame's entry: gamma, the counts, the dislocations' positions and largest |rows from glide plane|."""
    d = find_defects(frame)
    disl = [x for x in d.defects if x.kind == "dislocation"]
    rec = dict(gamma=float(gamma), step=int(frame["timestep"]), **d.counts(),
               max_rows_from_glide_plane=max((abs(x.rows_from_glide_plane) for x in disl), default=None),
               dislocations=[dict(x=x.x, y=x.y, burgers=list(x.burgers), units=x.units,
                                  rows_from_glide_plane=x.rows_from_glide_plane) for x in disl],
               other=[x.as_dict() for x in d.defects if x.kind != "dislocation"])
    return rec


def defect_trace(case_dir):
    """{'frames': [record per frame, relaxed first], 'gamma', every COUNTS entry and 'excess' as lists}."""
    cdir = Path(case_dir)
    records = []
    relaxed = last_frame(cdir / "relaxed.dump") if (cdir / "relaxed.dump").exists() else None
    if relaxed is not None:
        records.append(frame_record(relaxed, 0.0))
    if (cdir / "shear.dump").exists():
        series = read_series(cdir / "shear.csv")
        for f in _frames(cdir / "shear.dump"):
            g = gamma_at_step(f["timestep"], series)
            if g is not None:
                records.append(frame_record(f, g))
    out = {"frames": records, "gamma": [r["gamma"] for r in records]}
    for k in COUNTS:
        out[k] = [r[k] for r in records]
    base = records[0] if records else None
    n0 = base["n_dislocations"] if base else 0
    p0 = base["n_point"] + base["n_disordered"] if base else 0
    out["excess"] = [abs(r["n_dislocations"] - n0) + max(r["n_point"] + r["n_disordered"] - p0, 0) for r in records]
    return out


def counts_of(trace):
    """The per-frame lists of a trace without the frames' details: gamma, COUNTS and excess (what a case's
    summary keeps, and all that analysis.measures.classify reads)."""
    return {k: list(trace[k]) for k in ("gamma", *COUNTS, "excess")}


def truncated(counts, until):
    """The per-frame lists of the frames at strain <= until (a shear that had ended there)."""
    keep = [k for k, g in enumerate(counts["gamma"]) if g <= until + 1e-12]
    return {k: [v[i] for i in keep] for k, v in counts.items()}
