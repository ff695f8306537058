"""The tables of docs/output-files.md as the tests read them: per `## ` section, each table the list of its rows'
names. Used by tests/python/docs/test_output_files_page.py and tests/python/cli/test_analysis_cli.py."""
import re
from pathlib import Path

from analysis.io.files import ROOT

PAGE = ROOT / "docs" / "output-files.md"
CELL_SPLIT = re.compile(r"(?<!\\)\|")     # a cell may hold an escaped \|
SEPARATOR = re.compile(r"^\|(\s*:?-+:?\s*\|)+\s*$")


def section_tables(page=None):
    """{section heading: [table, ...]} of a page (default docs/output-files.md), each table the list of its
    rows' names (the first `...` of the first cell; None for a row without one), header and separator rows
    left out; fenced code is skipped."""
    out, heading, table, fenced = {}, None, None, False
    for line in Path(page or PAGE).read_text(encoding="utf-8").splitlines() + [""]:
        if line.strip().startswith("```"):
            fenced = not fenced
        if fenced:
            continue
        if line.startswith("## "):
            heading = line[3:].strip()
            out.setdefault(heading, [])
            table = None
            continue
        if not line.startswith("|"):
            table = None
            continue
        if heading is None:
            continue
        if table is None:                       # a table's first line is its header
            table = []
            out[heading].append(table)
            continue
        if SEPARATOR.match(line.strip()):
            continue
        cells = CELL_SPLIT.split(line.strip())
        first = cells[1] if len(cells) > 1 else ""
        m = re.search(r"`([^`]+)`", first)
        table.append(m[1] if m else None)
    return out
