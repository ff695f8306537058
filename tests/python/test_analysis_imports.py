"""The import graph of analysis/ (built from the source with ast, every import statement counted, also those
inside functions): no cycle, no private name imported from another module, imports only from the same or
a lower layer (readers -> measures -> results -> figures -> CLI), package __init__ files import nothing,
and no module over 400 lines."""
import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PKG = ROOT / "analysis"

# the layers, lowest first; a module may import from its own layer and the layers below it
LAYERS = {
    "readers": ("atom_types", "files", "series", "dump", "lammps_log", "lammps_run", "force_law", "generator",
                "deck_reference"),
    "measures": ("core", "hexatic", "defects", "defect_trace", "yield_point", "elastic_departure", "coordination",
                 "glide", "classify"),
    "results": ("case_summary", "sweep.presets", "sweep.cases", "sweep.launch", "sweep.results", "sweep.runner",
                "sweep.second_pass", "sweep.muc", "claims", "rate_study", "glide_study", "window_study", "grid_tables"),
    "figures": ("plots", "sweep_figures", "discs", "figures_paper", "animate"),
    "cli": ("sweep.cli", "sweep.__main__", "__main__", "reference_pages"),
}
LEVEL = {m: k for k, names in enumerate(LAYERS.values()) for m in names}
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


def test_every_module_has_a_layer():
    mods, edges, _ = graph()
    packages = {m for m, p in mods.items() if p.name == "__init__.py"}
    assert sorted(set(mods) - packages - set(LEVEL)) == [], "add new modules to LAYERS"


def test_no_import_cycle():
    _, edges, _ = graph()
    assert find_cycle(edges) is None, " -> ".join(find_cycle(edges))


def test_no_private_import_across_modules():
    _, _, private = graph()
    assert private == []


def test_imports_run_one_way():
    mods, edges, _ = graph()
    bad = []
    for mod, deps in edges.items():
        if mods[mod].name == "__init__.py":
            bad += [f"package {mod or 'analysis'} imports {d}" for d in deps]
            continue
        for d in deps:
            if d in LEVEL and LEVEL[d] > LEVEL[mod]:
                bad.append(f"{mod} ({list(LAYERS)[LEVEL[mod]]}) imports {d} ({list(LAYERS)[LEVEL[d]]})")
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
