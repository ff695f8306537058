"""Read LAMMPS text dumps (dump custom / write_dump custom), any number of frames.

    frames = read_dump("runs/case/shear.dump")
    f = frames[-1]
    f["timestep"], f["natoms"], f["box"], f["boundary"], f["columns"]["x"], ...

Each frame is a dict:
    timestep  int
    natoms    int
    boundary  the BOX BOUNDS flags, e.g. ["pp", "ff", "pp"]
    box       (3, 2) float array [[xlo, xhi], [ylo, yhi], [zlo, zhi]] (orthogonal boxes; for a triclinic
              dump the three tilt factors are in frame["tilt"] and box holds the bounding-box values)
    names     column names in file order
    columns   {name: 1-d array}; 'id', 'type', 'mol', 'proc' are int64, every other column float64

A truncated last frame (run still writing, or killed) is dropped; a malformed complete frame raises
DumpError. On big dumps, frame_steps(path) lists the timesteps without parsing atom lines and
iter_dump_steps(path, steps) parses only the frames of the given timesteps; whole_frames(lines) checks each
line of the frames from a file's start, for what a resumed run may append to.
"""
from pathlib import Path

import numpy as np

INT_COLUMNS = {"id", "type", "mol", "proc", "procp1", "element_id"}


class DumpError(ValueError):
    """A file that is not a LAMMPS text dump, or a malformed frame."""


def _parse_frame(lines, pos, path):
    """Parse one frame starting at lines[pos] ('ITEM: TIMESTEP'); return (frame, next pos) or None if
    the file ends before the frame is complete."""
    n = len(lines)

    def need(k):
        if pos + k > n:
            raise EOFError

    try:
        need(2)
        timestep = int(lines[pos + 1].split()[0])
        pos += 2
        need(2)
        if not lines[pos].startswith("ITEM: NUMBER OF ATOMS"):
            raise DumpError(f"{path}: expected 'ITEM: NUMBER OF ATOMS' at line {pos + 1}, got {lines[pos]!r}")
        natoms = int(lines[pos + 1])
        pos += 2
        need(4)
        head = lines[pos]
        if not head.startswith("ITEM: BOX BOUNDS"):
            raise DumpError(f"{path}: expected 'ITEM: BOX BOUNDS' at line {pos + 1}, got {head!r}")
        flags = head.split()[3:]
        triclinic = bool(flags) and flags[0] == "xy"
        boundary = flags[3:] if triclinic else flags
        bounds = np.array([[float(v) for v in lines[pos + 1 + k].split()] for k in range(3)])
        pos += 4
        need(1)
        head = lines[pos]
        if not head.startswith("ITEM: ATOMS"):
            raise DumpError(f"{path}: expected 'ITEM: ATOMS' at line {pos + 1}, got {head!r}")
        names = head.split()[2:]
        pos += 1
        need(natoms)
        body = lines[pos:pos + natoms]
        if natoms and body[-1].startswith("ITEM:"):
            raise DumpError(f"{path}: frame at timestep {timestep} has fewer than {natoms} atom lines")
        pos += natoms
    except EOFError:
        return None
    except (ValueError, IndexError) as exc:
        if isinstance(exc, DumpError):
            raise
        raise DumpError(f"{path}: malformed frame header near line {pos + 1}: {exc}") from None

    table = [ln.split() for ln in body]
    if any(len(r) != len(names) for r in table):
        if pos == n and len(table[-1]) < len(names) and all(len(r) == len(names) for r in table[:-1]):
            return None   # the file ends inside the frame's last line: a dump still being written
        raise DumpError(f"{path}: frame at timestep {timestep}: rows do not all have {len(names)} columns")
    columns = {}
    for k, name in enumerate(names):
        dtype = np.int64 if name in INT_COLUMNS else np.float64
        try:
            columns[name] = np.array([r[k] for r in table], dtype=dtype) if natoms else np.zeros(0, dtype)
        except ValueError as exc:
            raise DumpError(f"{path}: timestep {timestep}, column {name}: {exc}") from None
    frame = {"timestep": timestep, "natoms": natoms, "boundary": boundary, "box": bounds[:, :2].copy(),
             "names": names, "columns": columns}
    if triclinic:
        frame["tilt"] = bounds[:, 2].copy()
    return frame, pos


def iter_dump(path):
    """Yield the complete frames of a dump file in order."""
    path = Path(path)
    lines = path.read_text().splitlines()
    pos = 0
    while pos < len(lines):
        if not lines[pos].strip():
            pos += 1
            continue
        if not lines[pos].startswith("ITEM: TIMESTEP"):
            raise DumpError(f"{path}: expected 'ITEM: TIMESTEP' at line {pos + 1}, got {lines[pos]!r}")
        parsed = _parse_frame(lines, pos, path)
        if parsed is None:
            return  # truncated last frame
        frame, pos = parsed
        yield frame


def _frame_starts(lines, path):
    """(line index, timestep) of each complete frame's header, without parsing its atom lines."""
    pos, n = 0, len(lines)
    while pos < n:
        if not lines[pos].strip():
            pos += 1
            continue
        if not lines[pos].startswith("ITEM: TIMESTEP"):
            raise DumpError(f"{path}: expected 'ITEM: TIMESTEP' at line {pos + 1}, got {lines[pos]!r}")
        if pos + 4 > n:
            return
        try:
            timestep, natoms = int(lines[pos + 1].split()[0]), int(lines[pos + 3])
        except (ValueError, IndexError):
            raise DumpError(f"{path}: malformed frame header near line {pos + 1}") from None
        end = pos + 9 + natoms
        if end > n or (end == n and natoms and len(lines[-1].split()) < len(lines[pos + 8].split()) - 2):
            return  # truncated last frame
        yield pos, timestep
        pos = end


def whole_frames(lines):
    """(timestep, end line) of each frame from the start of lines (a dump's text, split) that is whole and well
    formed, up to the first that is not: one a kill cut short, or whose cut end a later run's appended text
    merged with. Each line is checked (an atom line has the ATOMS header's field count); nothing is parsed."""
    pos, n = 0, len(lines)
    while pos < n:
        if not lines[pos].strip():
            pos += 1
            continue
        try:
            step, natoms = int(lines[pos + 1].split()[0]), int(lines[pos + 3])
            heads = (lines[pos].startswith("ITEM: TIMESTEP") and lines[pos + 2].startswith("ITEM: NUMBER OF ATOMS")
                     and lines[pos + 4].startswith("ITEM: BOX BOUNDS") and lines[pos + 8].startswith("ITEM: ATOMS"))
            box = all(len(lines[pos + k].split()) in (2, 3) for k in (5, 6, 7))
        except (ValueError, IndexError):
            return
        width, end = len(lines[pos + 8].split()) - 2, pos + 9 + natoms
        if not (heads and box) or end > n or any(len(ln.split()) != width for ln in lines[pos + 9:end]):
            return
        yield step, end
        pos = end


def frame_steps(path):
    """Timesteps of the complete frames of a dump, in file order (atom lines are not parsed)."""
    path = Path(path)
    return [step for _, step in _frame_starts(path.read_text().splitlines(), path)]


def iter_dump_steps(path, steps):
    """Yield, in file order, the complete frames whose timestep is in `steps`; other frames are skipped
    without being parsed. A timestep written more than once (a resumed run appends; the deck's final
    write_dump repeats the last snapshot's step) gives its last frame only."""
    path = Path(path)
    wanted = set(int(s) for s in steps)
    lines = path.read_text().splitlines()
    last = {}
    for pos, step in _frame_starts(lines, path):
        if step in wanted:
            last[step] = pos
    for pos in sorted(last.values()):
        parsed = _parse_frame(lines, pos, path)
        if parsed is None:
            return
        yield parsed[0]


def read_dump(path):
    """All complete frames of a dump file, as a list of frame dicts (see the module docstring)."""
    return list(iter_dump(path))


def last_frame(path):
    """The last complete frame, or None for a file without one."""
    frame = None
    for frame in iter_dump(path):
        pass
    return frame

