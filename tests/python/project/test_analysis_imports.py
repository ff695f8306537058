"""The import graph of analysis/ (built from the source with ast, every import statement counted, also those
inside functions): no cycle, no private name imported from another module, imports only from the same or a
lower layer, package __init__ files import nothing, only analysis/run/ starts processes, and no module over
400 lines.

The layers are the package's folders (analysis/__init__.py lists them, lowest first; a module in no folder,
analysis/__main__.py, is the command line, the top):

    io -> reference -> measures -> run -> results -> studies -> figures -> cli
"""
import ast
import re

import pytest

from analysis.io.files import PACKAGE as PKG


def layers():
    """The layer folders in the order analysis/__init__.py's docstring lists them (lowest first)."""
    doc = ast.get_docstring(ast.parse((PKG / "__init__.py").read_text()))
    return re.search(r"^\s*(\w+(?: -> \w+)+)\s*$", doc, re.M)[1].split(" -> ")


def layer(mod):
    """A module's layer: its top folder; a module outside every folder (__main__) is the command line."""
    return mod.split(".")[0] if "." in mod or mod in layers() else "cli"


MAX_LINES = 400


def module_name(path):
    rel = path.relative_to(PKG).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def modules():
    return {module_name(p): p for p in sorted(PKG.rglob("*.py"))}


def resolve(mod, path, node):
    """Absolute analysis-relative names a from-import or import refers to: [(module, [names])]."""
    out = []
    if isinstance(node, ast.Import):
        for a in node.names:
            if a.name == "analysis" or a.name.startswith("analysis."):
                out.append((a.name[len("analysis."):] if "." in a.name else "", []))
        return out
    if node.level == 0:
        if not (node.module == "analysis" or (node.module or "").startswith("analysis.")):
            return out
        base = node.module[len("analysis."):] if "." in node.module else ""
    else:
        package = mod.split(".") if path.name == "__init__.py" else mod.split(".")[:-1]
        package = [p for p in package if p]
        up = package[:len(package) - (node.level - 1)] if node.level > 1 else package
        base = ".".join(up + ([node.module] if node.module else []))
    names = [a.name for a in node.names]
    out.append((base, names))
    return out


def graph():
    mods = modules()
    edges, private = {}, []
    for mod, path in mods.items():
        tree = ast.parse(path.read_text(), filename=str(path))
        deps = set()
        for node in ast.walk(tree):
            if not isinstance(node, (ast.Import, ast.ImportFrom)):
                continue
            for base, names in resolve(mod, path, node):
                targets = []
                for n in names:
                    sub = f"{base}.{n}" if base else n
                    if sub in mods:            # `from . import x` / `from .pkg import module`
                        targets.append(sub)
                    else:
                        targets.append(base)
                        if n.startswith("_") and not n.startswith("__"):
                            private.append(f"{mod}: from {base or 'analysis'} import {n}")
                if not names:
                    targets.append(base)
                for t in targets:
                    if t != mod:
                        deps.add(t)
        edges[mod] = deps
    return mods, edges, private


def find_cycle(edges):
    state, stack = {}, []

    def visit(n):
        state[n] = 1
        stack.append(n)
        for m in sorted(edges.get(n, ())):
            if state.get(m) == 1:
                return stack[stack.index(m):] + [m]
            if m not in state:
                c = visit(m)
                if c:
                    return c
        stack.pop()
        state[n] = 2
        return None

    for n in sorted(edges):
        if n not in state:
            c = visit(n)
            if c:
                return c
    return None


def test_the_folders_are_the_layers():
    """Every folder of analysis/ is a layer of the docstring's list, and every layer a folder."""
    folders = {p.parent.name for p in PKG.glob("*/__init__.py")}
    assert folders == set(layers())
    assert [m for m in modules() if "." in m and m.count(".") > 1] == [], "one folder level only"


def test_only_run_starts_processes():
    """LAMMPS (and any other process) is started only by analysis/run/: the studies and the command line
    launch cases through it."""
    bad = [m for m, p in modules().items() if layer(m) != "run" and re.search(r"^\s*(import|from) subprocess\b",
                                                                             p.read_text(), re.M)]
    assert bad == []


def test_no_import_cycle():
    _, edges, _ = graph()
    assert find_cycle(edges) is None, " -> ".join(find_cycle(edges))


def test_no_private_import_across_modules():
    _, _, private = graph()
    assert private == []


def test_imports_run_one_way():
    mods, edges, _ = graph()
    bad = []
    order = layers()
    for mod, deps in edges.items():
        if mods[mod].name == "__init__.py":
            bad += [f"package {mod or 'analysis'} imports {d}" for d in deps]
            continue
        for d in deps:
            if d and order.index(layer(d)) > order.index(layer(mod)):
                bad.append(f"{mod} ({layer(mod)}) imports {d} ({layer(d)})")
    assert bad == []


def test_modules_are_short():
    long = {m: n for m, p in modules().items() if (n := len(p.read_text().splitlines())) > MAX_LINES}
    assert long == {}


@pytest.mark.parametrize("source, expect", [
    ("from .b import helper\n", None),
    ("from .b import _helper\n", "private"),
    ("def f():\n    from .b import x\n", None),
])
def test_the_checker_sees_what_it_must(tmp_path, monkeypatch, source, expect):
    """The checker on a toy package: a lazy import inside a function still makes an edge (and a cycle)."""
    pkg = tmp_path / "analysis"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text(source)
    (pkg / "b.py").write_text("def f():\n    from .a import g\n")
    monkeypatch.setattr(__import__(__name__), "PKG", pkg)
    _, edges, private = graph()
    assert "b" in edges["a"] and "a" in edges["b"]
    assert find_cycle(edges) is not None
    assert bool(private) == (expect == "private")
