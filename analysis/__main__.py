"""python3 -m analysis COMMAND [ARGS...]: one command line for every analysis tool (scripts/analysis runs it with
Debian's /usr/bin/python3 from any working directory).

Each command is one module of analysis/cli/, imported only when called, whose main(argv) parses the options and
calls the layers below; `python3 -m analysis COMMAND --help` shows its options.
"""
import importlib
import importlib.util
import sys

# command -> module whose main(argv) it runs; the one list of the tools (tests/python/cli/test_analysis_cli.py
# checks that every module with a main() is here)
COMMANDS = {
    "sweep": "analysis.cli.sweep",
    "summary": "analysis.cli.summary",
    "yield": "analysis.cli.yield_point",
    "plots": "analysis.cli.plots",
    "animate": "analysis.cli.animate",
    "figures": "analysis.cli.figures",
    "claims": "analysis.cli.claims",
    "grid-tables": "analysis.cli.grid_tables",
    "rate-study": "analysis.cli.rate_study",
    "glide-study": "analysis.cli.glide_study",
    "window-study": "analysis.cli.window_study",
    "size-fit": "analysis.cli.size_fit",
    "generator": "analysis.cli.generator",
    "force-law": "analysis.cli.force_law",
    "reference": "analysis.cli.reference_pages",
}


def usage():
    width = max(map(len, COMMANDS))
    lines = ["usage: python3 -m analysis COMMAND [ARGS...]   (COMMAND --help for its options)", "", "commands:"]
    for name, module in COMMANDS.items():
        doc = (importlib.util.find_spec(module) and _first_line(module)) or ""
        lines.append(f"  {name:<{width}}  {doc}")
    return "\n".join(lines)


def _first_line(module):
    """The first line of a module's docstring, read from its source (the module is not imported)."""
    import ast
    spec = importlib.util.find_spec(module)
    with open(spec.origin, encoding="utf-8") as fh:
        doc = ast.get_docstring(ast.parse(fh.read())) or ""
    return doc.splitlines()[0] if doc else ""


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(usage())
        return 0 if argv else 2
    name, rest = argv[0], argv[1:]
    if name not in COMMANDS:
        print(f"python3 -m analysis: unknown command {name!r}; one of: {', '.join(COMMANDS)}", file=sys.stderr)
        return 2
    module = importlib.import_module(COMMANDS[name])
    return module.main(rest)


if __name__ == "__main__":
    sys.exit(main())
