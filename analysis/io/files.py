"""Writing results: atomic text and JSON files, and the JSON-safe form of numbers.

    write_text_atomic(text, path)     temporary file in the same directory, fsync, os.replace
    write_json_atomic(obj, path)      the same for json.dumps(obj, indent=2)
    json_safe(obj)                    numpy scalars to Python numbers, non-finite floats to None (recursively)
    code_digest(name)                 sha256 of an analysis module's sources and those it imports (what made a
                                      derived file)
    ROOT, PACKAGE                     the repository root and the analysis package's directory

A reader never sees a half-written file: it sees the old file or the whole new one.
"""
import ast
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


def _module_files(name):
    """The source files of analysis module or package `name` (dotted): a package's __init__ and all its modules."""
    path = PACKAGE.parent.joinpath(*name.split("."))
    if path.is_dir():
        return sorted(path.rglob("*.py"))
    return [path.with_suffix(".py")] if path.with_suffix(".py").is_file() else []


def _imports(path):
    """The analysis modules and packages a source file imports (relative or absolute, at any depth), by a static
    reading of its import statements."""
    pkg = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts[:-1])
    out = set()
    for node in ast.walk(ast.parse(path.read_bytes())):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.split(".")[0] == PACKAGE.name)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = pkg.split(".")[:len(pkg.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            if base.split(".")[0] != PACKAGE.name:
                continue
            out.add(base)
            out.update(f"{base}.{a.name}" for a in node.names if _module_files(f"{base}.{a.name}"))
    return out


def code_digest(name):
    """sha256 (hex, first 16 digits) over the names and contents of the files of analysis module or package `name`
    and of every analysis module they import, transitively, with the __init__ of each package on the way: a
    derived file that records it is stale once code it depends on changed, and current after edits elsewhere."""
    seen, todo = set(), [name]
    while todo:
        mod = todo.pop()
        parts = mod.split(".")
        # importing a module runs its packages' __init__ first
        inits = [PACKAGE.parent.joinpath(*parts[:k], "__init__.py") for k in range(1, len(parts))]
        for f in _module_files(mod) + inits:
            if f not in seen:
                seen.add(f)
                todo.extend(_imports(f) - {mod})
    h = hashlib.sha256()
    for f in sorted(seen):
        h.update(str(f.relative_to(PACKAGE)).encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()[:16]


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
