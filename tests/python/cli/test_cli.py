"""The one command line (analysis/__main__.py, scripts/analysis): every tool with a main() is a command, the
commands run from any working directory and give what the module entry points give, a wrong command is an
error naming the choices."""
import ast
import csv
import subprocess
import sys

from analysis.__main__ import COMMANDS
from analysis.run.lammps_run import ROOT

WRAPPER = ROOT / "scripts" / "analysis"


def tool_modules():
    """Modules of analysis/ that define a top-level main(): the command-line tools."""
    out = set()
    for path in (ROOT / "analysis").rglob("*.py"):
        tree = ast.parse(path.read_text())
        if path.name != "__main__.py" and any(isinstance(n, ast.FunctionDef) and n.name == "main" for n in tree.body):
            rel = path.relative_to(ROOT).with_suffix("")
            out.add(".".join(rel.parts))
    return out


def run(*args, cwd):
    return subprocess.run([str(WRAPPER), *args], cwd=str(cwd), capture_output=True, text=True, timeout=120,
                          env={"PATH": "/usr/bin:/bin"})


def test_every_tool_is_a_command():
    """Every module with a main() is a command, and every one of them is in analysis/cli/."""
    assert tool_modules() == set(COMMANDS.values())
    assert all(m.startswith("analysis.cli.") for m in tool_modules())


def test_help_lists_the_commands_from_anywhere(tmp_path):
    proc = run("--help", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    for name in COMMANDS:
        assert f"  {name} " in proc.stdout
    bad = run("nosuch", cwd=tmp_path)
    assert bad.returncode == 2 and "unknown command 'nosuch'" in bad.stderr and "grid-tables" in bad.stderr
    assert run(cwd=tmp_path).returncode == 2                      # no command: the usage, and an error exit


def test_a_command_gives_what_its_module_gives(tmp_path):
    grid = ROOT / "docs" / "images" / "levers" / "stepped_grid65_2026-12-22_0336.csv"
    assert list(csv.DictReader(grid.open()))                      # the committed grid the command reads
    via_cli = run("grid-tables", str(grid), cwd=tmp_path)
    direct = subprocess.run([sys.executable, "-m", "analysis.cli.grid_tables", str(grid)], cwd=str(ROOT),
                            capture_output=True, text=True, timeout=120)
    assert via_cli.returncode == 0 and direct.returncode == 0, via_cli.stderr + direct.stderr
    assert via_cli.stdout == direct.stdout and "α = 0.91" in via_cli.stdout
    # a relative path is the caller's
    (tmp_path / "g.csv").write_bytes(grid.read_bytes())
    assert run("grid-tables", "g.csv", cwd=tmp_path).stdout == direct.stdout

