"""The decks a sweep runs: inputs/ as it was when the sweep's process first launched a case, copied into the
sweep's work directory under its digest (which each case.json records), so a case keeps the decks it started
with, however inputs/ is edited while the sweep runs or before it is resumed (docs/sweeps.md, "Resuming").

    taken()                    (digest, {path under inputs/: bytes}), read once per process
    materialize(work, digest)  work/decks/DIGEST/inputs, written from what was taken if absent; the path, or
                               None for another digest whose copy is gone
    deck_path(deck)            a deck of inputs/ as the launch names it (inputs/...), through the copy
"""
import hashlib
import os
import shutil
import tempfile
from pathlib import Path

from ..io.files import ROOT

INPUTS = ROOT / "inputs"
DECKS_DIR = "decks"

_TAKEN = None


def _digest(files):
    h = hashlib.sha256()
    for name in sorted(files):
        h.update(name.encode() + b"\0" + files[name] + b"\0")
    return h.hexdigest()[:16]


def taken():
    """The decks of this process's sweeps: every file under inputs/, read the first time it is asked for (a
    study's later launches and its second passes get the same bytes), and their digest."""
    global _TAKEN
    if _TAKEN is None:
        files = {str(p.relative_to(INPUTS)): p.read_bytes() for p in sorted(INPUTS.rglob("*")) if p.is_file()}
        _TAKEN = (_digest(files), files)
    return _TAKEN


def materialize(work, digest=None):
    """work/decks/DIGEST/inputs (DIGEST: the taken decks' by default), written from the taken decks if it is not
    there yet: through a temporary directory renamed into place, so a copy that exists is whole. Returns None
    when DIGEST is another one whose copy is not there."""
    own, files = taken()
    digest = digest or own
    target = Path(work) / DECKS_DIR / digest / "inputs"
    if target.is_dir() or digest != own:
        return target if target.is_dir() else None
    target.parent.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=target.parent.parent, prefix=f".{digest}."))
    try:
        for name, data in files.items():
            (tmp / "inputs" / name).parent.mkdir(parents=True, exist_ok=True)
            (tmp / "inputs" / name).write_bytes(data)
        os.rename(tmp, target.parent)
    except OSError:
        shutil.rmtree(tmp, ignore_errors=True)
        if not target.is_dir():     # another process may have renamed its own copy into place first
            raise
    return target


def deck_path(deck):
    """inputs/REL for a deck inside inputs/ (the launch's inputs link resolves it to the copy); ValueError for one
    outside, whose later edits a sweep could not keep out of its cases."""
    deck = Path(deck)
    deck = deck if deck.is_absolute() else ROOT / deck
    try:
        return str(Path("inputs") / deck.resolve().relative_to(INPUTS.resolve()))
    except ValueError:
        raise ValueError(f"deck {deck} is not in {INPUTS}: a sweep runs the decks of inputs/ only") from None
