"""Writing results: atomic text and JSON files, and the JSON-safe form of numbers.

    write_text_atomic(text, path)     temporary file in the same directory, fsync, os.replace
    write_json_atomic(obj, path)      the same for json.dumps(obj, indent=2)
    json_safe(obj)                    numpy scalars to Python numbers, non-finite floats to None (recursively)
    source_digest()                   sha256 of the analysis package's sources (what made a derived file)
    ROOT, PACKAGE                     the repository root and the analysis package's directory

A reader never sees a half-written file: it sees the old file or the whole new one.
"""
import hashlib
import json
import math
import os
import tempfile
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]
ROOT = PACKAGE.parent

import numpy as np


def json_safe(obj):
    """JSON-safe copy: numpy scalars to Python, non-finite floats to None (dicts, lists and tuples recursively)."""
    if isinstance(obj, dict):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_safe(v) for v in obj]
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def _digest_of_sources():
    h = hashlib.sha256()
    for f in sorted(PACKAGE.rglob("*.py")):
        h.update(str(f.relative_to(PACKAGE)).encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()[:16]


# taken when the package is imported: the digest of the code this process runs (its forked workers inherit it),
# not that of sources edited while a long sweep runs, which would mark summaries its old code wrote as current
_SOURCE_DIGEST = _digest_of_sources()


def source_digest():
    """sha256 (hex, first 16 digits) over the names and contents of the analysis package's .py files, as they
    were when this process imported the package: a derived file (summary.json) that records it is known stale
    once any analysis code changed."""
    return _SOURCE_DIGEST


def write_text_atomic(text, path):
    """Write text to path through a temporary file in the same directory, fsync and os.replace: a reader
    sees the old file or the whole new one, never a part."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=str(path.parent), prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_json_atomic(obj, path):
    """json.dumps(obj, indent=2) written atomically (write_text_atomic)."""
    write_text_atomic(json.dumps(obj, indent=2) + "\n", path)


def read_json(path, default=None):
    """The JSON content of path, or default if it is missing or does not parse."""
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return default
