"""State of a case directory on disk: finished (done.json), resumable (a readable shear restart), or to be
rerun; prepare_case makes an unfinished one ready to launch (docs/sweeps.md: resuming)."""
import fcntl
import json
import os
import re
import shutil
import subprocess
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

from ..io.dump import DumpError, frame_steps, whole_frames
from ..io.files import write_json_atomic
from .lammps_run import lmp_binary, plugin_path

# a case's rate-stepped second pass lives in this subdirectory of the case (analysis.studies.second_pass)
PASS2_DIR = "pass2"
# where prepare_case moves an unfinished case directory that holds another case's variables
MOVED_ASIDE = ".moved_aside"
# the lock a running sweep holds on its output directory
LOCK = ".sweep.lock"


class SweepLocked(RuntimeError):
    """Another sweep runs on the same output directory (the message names it)."""


@contextmanager
def sweep_lock(out):
    """Hold OUT/.sweep.lock for a sweep's lifetime: a second sweep on OUT refuses (SweepLocked, naming the
    holder's pid) instead of launching the same cases twice. An flock: the kernel releases it when its holder
    dies, however, so a killed sweep leaves no stale lock (the file itself stays)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    fh = open(out / LOCK, "a+")
    try:
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            fh.seek(0)
            holder = fh.read().strip() or "unknown"
            raise SweepLocked(f"{out} is in use by another sweep (pid {holder}, lock {out / LOCK}): wait for it "
                              "to end, or stop it, before starting one there") from None
        fh.seek(0)
        fh.truncate()
        fh.write(f"{os.getpid()}\n")
        fh.flush()
        yield
    finally:
        fh.close()


def read_done(case_dir):
    """done.json as a dict if the case is complete (status 'complete'), else None."""
    path = Path(case_dir) / "done.json"
    try:
        done = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return done if isinstance(done, dict) and done.get("status") == "complete" else None


def is_finished(case_dir):
    return read_done(case_dir) is not None


def missing_data(case_dir):
    """Why a case whose done.json says complete lacks the data it reports (a file lost or cut short after the
    deck wrote it: a full disk, a copy interrupted, a hand edit), or None when relax.csv and shear.csv end on the
    steps done.json gives and shear.dump's last frame is the shear's last step."""
    case_dir = Path(case_dir)
    done = read_done(case_dir)
    if done is None:
        return None
    checks = (("relax.csv", done.get("relax_steps"), _last_series_step),
              ("shear.csv", done.get("shear_steps"), _last_series_step),
              ("shear.dump", done.get("shear_steps"), _last_frame_step))
    for name, step, last_step in checks:
        if not isinstance(step, int):
            continue
        path = case_dir / name
        if not path.exists():
            return f"{name} is missing"
        try:
            last = last_step(path)
        except (DumpError, OSError, UnicodeDecodeError) as exc:
            return f"{name} does not parse ({exc})"
        if last != step:
            return f"{name} ends at step {last}, done.json says {step}"
    return None


def _last_series_step(path):
    """The step of a series CSV's last complete row (a row cut short mid-line is not one), or None."""
    for line in reversed(Path(path).read_bytes().split(b"\n")[1:-1]):    # the text after the last newline is cut
        fields = line.split(b",")
        if len(fields) > 1:
            try:
                return int(fields[0])
            except ValueError:
                return None
    return None


def _last_frame_step(path):
    steps = frame_steps(path)
    return steps[-1] if steps else None


def _series_end(data, step):
    """Bytes of a series CSV to keep before a resume from `step`: up to its first line that is not a whole row
    (cut short by a kill while it was written, or garbled) or that lies past `step`. A repeated header, blank
    and comment lines stay (analysis.io.series.read_series skips them)."""
    lines = data.split(b"\n")
    keep = len(lines[0]) + 1
    width = len(lines[0].split(b","))
    for line in lines[1:-1]:                  # the text after the last newline is a cut row
        fields = line.split(b",")
        if line != lines[0] and line.strip() and not line.startswith(b"#"):
            try:
                if len(fields) != width or int(fields[0]) > step:
                    break
                [float(f) for f in fields]
            except ValueError:
                break
        keep += len(line) + 1
    return keep


def _dump_end(data, step):
    """Bytes of a dump to keep before a resume from `step`: its whole frames up to the first frame past `step`,
    or to the first one cut short or garbled."""
    lines = data.split(b"\n")
    offsets = [0]
    for line in lines[:-1]:
        offsets.append(offsets[-1] + len(line) + 1)
    keep = 0
    for timestep, end in whole_frames([ln.decode(errors="replace") for ln in lines[:-1]]):
        if timestep > step:
            break
        keep = offsets[end]
    return keep


def trim_to_checkpoint(case_dir, step, log=print, name="case"):
    """Cut shear.csv and shear.dump back to what a resume from the checkpoint at `step` appends to: the rows and
    frames up to that step, without a row or frame a kill left half-written (appended to, it would merge with
    the resumed run's first line, and the file would no longer parse). Atomic, like every rewrite here."""
    for fname, end_of in (("shear.csv", _series_end), ("shear.dump", _dump_end)):
        path = Path(case_dir) / fname
        if not path.exists():
            continue
        data = path.read_bytes()
        keep = end_of(data, step)
        if keep < len(data):
            tmp = path.with_name(f".{fname}.trim")
            tmp.write_bytes(data[:keep])
            os.replace(tmp, path)
            log(f"sweep: {name}: {fname} cut back to step {step}, the checkpoint it resumes from "
                f"({len(data) - keep} bytes after it)")


def restart_step(path):
    m = re.search(r"shear\.(\d+)\.restart$", str(path))
    return int(m[1]) if m else -1


def restart_readable(path, timeout=300):
    """True if lmp can read the restart file back (a file cut short by a kill fails here)."""
    path = Path(path)
    if not path.is_file() or path.stat().st_size == 0:
        return False
    with tempfile.TemporaryDirectory(prefix="restart_check_") as tmp:
        script = Path(tmp) / "in.check"
        script.write_text(f"plugin load {plugin_path()}\nread_restart {path}\nprint \"RESTART_OK $(atoms)\"\n")
        try:
            proc = subprocess.run([lmp_binary(), "-in", str(script), "-log", "none", "-nocite", "-screen", "none"],
                                  cwd=tmp, capture_output=True, text=True, timeout=timeout)
        except (subprocess.TimeoutExpired, OSError):
            return False
        # with -screen none nothing is printed: the exit status tells
        return proc.returncode == 0


def prepare_case(case, log=print, decks=None):
    """Make an unfinished case ready to launch. Returns the variables to run it with (adds resume/restart_file
    for a resumable one). Cleans a case directory that cannot be resumed. A case dict's 'seed_files' (paths)
    are copied into a directory that starts from scratch (a second pass starts from its first pass's files).
    decks: the digest of the decks it runs (analysis.run.decks), recorded in case.json; a directory holding a
    case started with other decks is moved aside like one of other variables."""
    cdir = Path(case["dir"])
    variables = dict(case["variables"])
    record = {k: case[k] for k in ("name", "preset", "deck", "variables")}
    if decks:
        record["decks"] = decks
    if cdir.exists():
        old = None
        try:
            old = json.loads((cdir / "case.json").read_text())
        except (OSError, ValueError):
            pass
        if old is not None and (old.get("variables") != case["variables"]
                                or old.get("decks", decks) != decks):
            # an unfinished case of another preset, --set or decks: kept, out of the sweep's way (case_dirs
            # skips it)
            aside = cdir.parent / MOVED_ASIDE / f"{cdir.name}.{time.strftime('%Y%m%dT%H%M%S')}"
            aside.parent.mkdir(exist_ok=True)
            cdir.rename(aside)
            log(f"sweep: {case['name']}: its directory held an unfinished case with other variables or decks "
                f"({old.get('variables')}, decks {old.get('decks')}); moved aside to {aside}")
            return prepare_case(case, log=log, decks=decks)
        restarts = sorted(cdir.glob("shear.*.restart"), key=restart_step, reverse=True)
        chosen = None
        if (cdir / "shear_start.lmp").exists() and (cdir / "relax.csv").exists():
            for r in restarts:
                if restart_readable(r):
                    chosen = r
                    break
                log(f"sweep: {case['name']}: restart file {r.name} is not readable; deleting it")
                r.unlink()
        if chosen is not None:
            log(f"sweep: {case['name']}: resuming from {chosen.name}")
            for stale in ("final.restart", "failed.json", "summary.json"):
                (cdir / stale).unlink(missing_ok=True)
            trim_to_checkpoint(cdir, restart_step(chosen), log=log, name=case["name"])
            variables.update(resume="yes", restart_file=str(chosen))
        else:
            if any(p.name != "case.json" for p in cdir.iterdir()):
                log(f"sweep: {case['name']}: interrupted before any readable restart; rerunning from scratch")
            shutil.rmtree(cdir)
    cdir.mkdir(parents=True, exist_ok=True)
    for src in case.get("seed_files", ()):
        if not (cdir / Path(src).name).exists():
            shutil.copy2(src, cdir)
    write_json_atomic(record, cdir / "case.json")
    variables["outdir"] = str(cdir)
    variables["plugin"] = plugin_path()
    return variables


def case_dirs(out):
    """Case directories under out (those with a case.json), sorted by name."""
    out = Path(out)
    return sorted(p.parent for p in out.glob("*/case.json"))
