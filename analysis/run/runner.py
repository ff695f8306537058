"""Running a sweep: launch every unfinished case through LAMMPS partitions (analysis.run.launch) with the decks
it started with (analysis.run.decks), follow the partitions' screen files, summarise each case as it finishes,
record failed cases; after each launch, end the processes it left, check its cases against their done.json and
relaunch the interrupted ones; stop on a signal or a full disk (docs/sweeps.md, docs/reliability.md)."""
import ctypes
import errno
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from ..io.files import read_json, write_json_atomic, write_text_atomic
from .cases import is_finished, missing_data, prepare_case
from .decks import materialize, taken
from .lammps_run import lmp_env
from .launch import layout, launch_command, longest_first, write_driver


class SweepInterrupted(RuntimeError):
    pass


class DiskFull(OSError):
    """The disk holding a sweep's output is full: the sweep stops (nothing is recorded as failed), and the same
    command resumes it once space is freed."""


# free space below which the disk of a sweep's output counts as full after a launch that lost cases (a write
# that failed leaves next to nothing: LAMMPS's restarts are the largest single writes, 2-4 MB at paper size)
DISK_FULL_BYTES = 1 << 20


def _mount_point(path):
    path = Path(path).resolve()
    while not os.path.ismount(path):
        path = path.parent
    return path


def _disk_full(out, exc=None):
    free = shutil.disk_usage(out).free
    return DiskFull(errno.ENOSPC, f"the disk holding {out} (mounted at {_mount_point(out)}) is full, {free} bytes "
                    f"free{f' ({exc})' if exc else ''}: free space there, then run the same command again to resume")


def _tail(path, nbytes=16384):
    try:
        with open(path, "rb") as fh:
            fh.seek(0, os.SEEK_END)
            size = fh.tell()
            fh.seek(max(0, size - nbytes))
            return fh.read().decode(errors="replace")
    except OSError:
        return ""


PR_SET_PDEATHSIG = 1   # linux/prctl.h


def _die_with(parent):
    """preexec_fn of a launch (Linux): ask for SIGTERM when the sweep's process dies, even by SIGKILL, so no
    mpirun outlives the sweep that supervises it (mpirun ends its ranks on SIGTERM); a parent already gone
    before the request ends the launch at once."""
    def request():
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
        if os.getppid() != parent:
            os._exit(143)
    return request


def _processes_in(work):
    """pids of the processes whose working directory is the launch folder work (its mpirun and lmp ranks)."""
    work, pids = str(Path(work).resolve()), []
    for d in Path("/proc").iterdir():
        try:
            if d.name.isdigit() and int(d.name) != os.getpid() and os.readlink(d / "cwd") == work:
                pids.append(int(d.name))
        except OSError:
            continue
    return pids


def _end_leftovers(work, log, grace=10.0):
    """End the processes a launch left in work (Open MPI's ranks run on after their mpirun is killed, and
    would write into cases the next launch resumes): SIGTERM, then SIGKILL after `grace` seconds."""
    pids = _processes_in(work)
    if not pids:
        return
    log(f"sweep: {len(pids)} process(es) of the launch outlived it ({', '.join(map(str, pids))}); ending them")
    for sig, wait in ((signal.SIGTERM, grace), (signal.SIGKILL, grace)):
        for pid in pids:
            try:
                os.kill(pid, sig)
            except ProcessLookupError:
                pass
        t0 = time.time()
        while pids and time.time() - t0 < wait:
            time.sleep(0.05)
            pids = _processes_in(work)
        if not pids:
            return
    raise RuntimeError(f"processes {pids} of the launch in {work} do not end")


def map_in_processes(fn, items, workers=None):
    """[(fn(item), None) or (None, exception)] for each item, in up to `workers` processes (default: one
    per core; one: in this process). The summaries and second-pass plans between two launches are CPU-bound
    Python of a second or less each, run while the cores are otherwise idle."""
    items = list(items)
    workers = min(len(items), workers or os.cpu_count() or 1)

    def one(item):
        try:
            return fn(item), None
        except Exception as exc:   # noqa: BLE001 - the caller decides per item
            return None, exc

    if workers <= 1:
        return [one(item) for item in items]
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(fn, item) for item in items]
        out = []
        for fut in futures:
            exc = fut.exception()
            out.append((None, exc) if exc is not None else (fut.result(), None))
        return out


def failed_cases(work, k):
    """{case name: error text} of every case whose block in a partition's screen (from its SWEEP_CASE_BEGIN to
    the next one) shows an ERROR line: a case stopped by the deck's checks (which then returns to the driver)
    or by a LAMMPS error (which aborts every partition)."""
    out = {}
    for p in range(k):
        path = Path(work) / f"screen.partition.{p}"
        if not path.exists():
            continue
        text = path.read_text(errors="replace")
        begins = list(re.finditer(r"^SWEEP_CASE_BEGIN (\S+)", text, re.M))
        for b, nxt in zip(begins, begins[1:] + [None]):
            block = text[b.end():nxt.start() if nxt else len(text)]
            err = re.search(r"^ERROR.*$", block, re.M)
            if err:
                out[b[1]] = err[0]
    return out


def _decks_of_cases(cases, work, log):
    """{case name: digest of the decks it runs} (analysis.run.decks): those this process took, except for an
    unfinished case that started with others (inputs/ was edited before this resume): it keeps its own, from
    their copy in work."""
    own = taken()[0]
    out = {}
    for c in cases:
        started = (read_json(Path(c["dir"]) / "case.json") or {}).get("decks")
        keep = started and started != own and not is_finished(c["dir"]) and materialize(work, started) is not None
        out[c["name"]] = started if keep else own
    for d in sorted({d for d in out.values() if d != own}):
        names = [n for n, v in out.items() if v == d]
        log(f"sweep: inputs/ changed since {len(names)} unfinished case(s) started ({', '.join(names)}): they "
            f"keep the decks they started with, {materialize(work, d)} (digest {d}; inputs/ now {own}). To run "
            "them with inputs/ as it is now, use another --out")
    return out


def run_cases(cases, nprocs=2, partitions=2, work=None, poll=1.0, progress=True, max_launches=None, log=None,
              summarize=None, prune_restarts=True, launcher=None):
    """Run every unfinished case of `cases` (make_case dicts) to completion. Returns {'finished': [...],
    'failed': {name: error}, 'unfinished': [...] (neither: given up on, or max_launches reached), 'unsummarized':
    {name: error} (finished, but its summary failed: it has no row in results.csv), 'launches': n}.
    Resumable: see the module docstring. Raises SweepInterrupted on SIGTERM or SIGINT, and DiskFull when the
    disk of the output fills up (before a launch, after one that lost cases to it, or at a write of its own).

    summarize: None, or a function of a finished case's directory (analysis.results.sweep.ensure_summary, which
    the layers above pass in: running a case does not depend on how its results are read), called once per
    finished case in worker processes, so a module-level function."""
    try:
        return _run_cases(cases, nprocs, partitions, work, poll, progress, max_launches, log, summarize,
                          prune_restarts, launcher)
    except DiskFull:
        raise
    except OSError as exc:     # any write of the sweep's own (case.json, the driver, a summary) on a full disk
        if exc.errno in (errno.ENOSPC, errno.EDQUOT):
            raise _disk_full(Path(cases[0]["dir"]).parent, exc) from None
        raise


def _run_cases(cases, nprocs, partitions, work, poll, progress, max_launches, log, summarize, prune_restarts,
               launcher):
    log = log or (lambda msg: print(msg, file=sys.stderr, flush=True))
    if not cases:
        return {"finished": [], "failed": {}, "unfinished": [], "unsummarized": {}, "launches": 0}
    out_root = Path(cases[0]["dir"]).parent
    work = Path(work) if work else out_root / ".sweep"
    work.mkdir(parents=True, exist_ok=True)
    failed = {}
    launches = stalled = 0
    names = [c["name"] for c in cases]
    if len(set(names)) != len(names):
        raise ValueError("duplicate case names in a sweep")
    for c in cases:
        # a done.json whose data was lost or cut short afterwards: the case runs again from scratch (a
        # checkpoint could lie past rows the series has lost), prepare_case clearing the directory
        lacking = missing_data(c["dir"])
        if lacking:
            for f in [Path(c["dir"]) / "done.json", *Path(c["dir"]).glob("shear.*.restart")]:
                f.unlink()
            log(f"sweep: {c['name']}: done.json says complete, but {lacking}; running it again from scratch")
    decks = _decks_of_cases(cases, work, log)
    bar = None
    if progress:
        try:
            from tqdm import tqdm
            bar = tqdm(total=len(cases), initial=sum(is_finished(c["dir"]) for c in cases), unit="case",
                       desc="sweep", file=sys.stderr, dynamic_ncols=True, mininterval=0.5)
        except ImportError:
            bar = None
    seen_done = {c["name"] for c in cases if is_finished(c["dir"])}
    summarized, unsummarized = set(), {}

    # a case's summary (classifier, psi6 from its snapshots) takes seconds of CPU: while a launch runs, only
    # where it leaves a core free; else after the launch (on 2 cores it slowed 2-rank cases 1.7x)
    summarize_while_running = (os.cpu_count() or 1) > nprocs

    def harvest(running=False):
        todo = []
        for c in cases:
            if c["name"] in seen_done and c["name"] in summarized:
                continue
            if is_finished(c["dir"]):
                if c["name"] not in seen_done:
                    seen_done.add(c["name"])
                    if bar is not None:
                        bar.update(1)
                if summarize is not None and c["name"] not in summarized and not (running and not summarize_while_running):
                    if prune_restarts and not c.get("keep_restarts"):
                        # the case is complete (done.json is the deck's last write): its intermediate
                        # restart files are no longer needed (final.restart stays), unless a second pass
                        # starts from one (analysis.studies.second_pass prunes them then)
                        for r in Path(c["dir"]).glob("shear.*.restart"):
                            r.unlink(missing_ok=True)
                    todo.append(c)
        # while a launch runs, only on the cores it leaves free
        free = (os.cpu_count() or 1) - (nprocs if running else 0)
        for c, (_, exc) in zip(todo, map_in_processes(summarize, [c["dir"] for c in todo], max(1, free))):
            if isinstance(exc, SweepInterrupted):
                raise exc              # a signal during a summary stops the sweep, as anywhere else
            if isinstance(exc, OSError) and exc.errno in (errno.ENOSPC, errno.EDQUOT):
                raise _disk_full(out_root, exc)
            if exc is not None:        # a summary failure must not stop the sweep, but it is reported
                log(f"sweep: {c['name']}: summary failed: {exc}")
                unsummarized[c["name"]] = str(exc)
            summarized.add(c["name"])

    harvest()
    proc = None

    def stop(signum, frame):
        if proc is not None and proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()
        raise SweepInterrupted(f"signal {signum}")

    old_handlers = {s: signal.signal(s, stop) for s in (signal.SIGTERM, signal.SIGINT)}
    try:
        while True:
            todo = [c for c in cases if not is_finished(c["dir"]) and c["name"] not in failed]
            if not todo or (max_launches is not None and launches >= max_launches):
                break
            if shutil.disk_usage(out_root).free < DISK_FULL_BYTES:
                raise _disk_full(out_root)
            # one launch runs one copy of the decks: the cases of another (started before inputs/ was edited
            # and resumed now) go in a launch of their own
            todo = longest_first([c for c in todo if decks[c["name"]] == decks[todo[0]["name"]]])
            k, m = layout(nprocs, partitions, len(todo))
            launch = [(c, prepare_case(c, log=log, decks=decks[c["name"]])) for c in todo]
            for f in list(work.glob("screen.partition.*")) + list(work.glob("log.partition.*")) + \
                    list(work.glob("tmp.lammps.variable*")):
                f.unlink()
            driver = write_driver(work, launch, inputs=materialize(work, decks[todo[0]["name"]]))
            cmd = launch_command(driver, k * m, k, m, launcher)
            write_text_atomic(" ".join(cmd) + "\n", work / "command.txt")
            env = lmp_env()
            launches += 1
            if bar is not None:
                bar.set_postfix_str(f"launch {launches}: {len(todo)} cases, {k}x{m}")
            with open(work / "mpirun.out", "w") as out_fh:
                proc = subprocess.Popen(cmd, cwd=str(work), stdout=out_fh, stderr=subprocess.STDOUT, env=env,
                                        preexec_fn=_die_with(os.getpid()))
                while proc.poll() is None:
                    time.sleep(poll)
                    harvest(running=True)
                rc = proc.wait()
            proc = None
            _end_leftovers(work, log)
            lost = [c for c, _ in launch if not is_finished(c["dir"])]
            if lost and shutil.disk_usage(out_root).free < DISK_FULL_BYTES:
                # the cases a full disk stopped are not failures of theirs: they resume once space is freed
                raise _disk_full(out_root)
            harvest()
            for name, err in failed_cases(work, k).items():
                c = next((c for c in cases if c["name"] == name), None)
                if c is None or is_finished(c["dir"]):
                    continue
                failed[name] = err
                write_json_atomic({"case": name, "error": err, "launch": launches, "mpirun_rc": rc,
                                   "time": time.strftime("%Y-%m-%dT%H:%M:%S")}, Path(c["dir"]) / "failed.json")
                log(f"sweep: {name} failed: {err}")
            # every launch is checked: a case of it neither finished nor failed ended early, whatever the exit
            # status says (a killed rank, a driver cut short); it is launched again, to resume, until three
            # launches in a row finish none of their cases
            early = [c["name"] for c, _ in launch if not is_finished(c["dir"]) and c["name"] not in failed]
            if early:
                tail = _tail(work / "mpirun.out", 3000) if rc != 0 else ""
                log(f"sweep: launch {launches} (exit status {rc}) ended before {len(early)} of its cases finished: "
                    f"{', '.join(early)}; launching them again\n{tail}".rstrip())
            stalled = stalled + 1 if early and not any(is_finished(c["dir"]) for c, _ in launch) else 0
            if stalled >= 3:
                log("sweep: ERROR: three launches in a row finished none of their cases; giving up")
                break
    finally:
        for s, h in old_handlers.items():
            signal.signal(s, h)
        if bar is not None:
            bar.close()
    finished = [c["name"] for c in cases if is_finished(c["dir"])]
    unfinished = [c["name"] for c in cases if c["name"] not in failed and c["name"] not in finished]
    return {"finished": finished, "failed": failed, "unfinished": unfinished, "unsummarized": unsummarized,
            "launches": launches}
