"""docs/output-files.md names every output column and key, and only those the code has: the time-series
columns (analysis.io.series, the decks' series_header), the params.json keys (inputs/include/params.lmp), the
results.csv columns in CSV_COLUMNS order
(analysis.results.sweep), the done.json keys the decks write, and the summary.json keys of
analysis.results.case_summary.summarize. Pure: reads the page and the sources, runs nothing.

The page's tables are read per `## ` section (page_tables.section_tables; a row's name is the first backticked
name of its first cell); tests/python/cli/test_analysis_cli.py checks a real summary.json against them too."""
import ast
import re

from analysis.io.series import COLUMNS, OPTIONAL_COLUMNS
from analysis.results.sweep import CSV_COLUMNS

from analysis.io.files import ROOT
from page_tables import PAGE, section_tables

INPUTS = ROOT / "inputs"

SECTIONS = ("A case directory", "The time series: relax.csv, shear.csv", "params.json", "done.json", "summary.json",
            "A sweep directory", "results.csv")
def section_names(heading, tables=None):
    """The row names of every table of a section, in order."""
    tables = section_tables() if tables is None else tables
    assert heading in tables, f"docs/output-files.md has no section '## {heading}' (sections: {list(tables)})"
    return [name for table in tables[heading] for name in table]


def _difference_message(what, page, code):
    missing = [n for n in code if n not in page]
    extra = [n for n in page if n not in code]
    return f"{what}: missing from the page {missing}; on the page but not in the code {extra}"


def test_page_has_the_sections_in_order():
    headings = list(section_tables())
    assert headings == list(SECTIONS), f"docs/output-files.md sections {headings}, expected {list(SECTIONS)}"
    assert PAGE.read_text(encoding="utf-8").startswith("# Output files\n")


def test_every_table_row_names_its_entry():
    for heading, tables in section_tables().items():
        for table in tables:
            assert table, f"section '{heading}': an empty table"
            assert None not in table, f"section '{heading}': a row without a backticked name in its first cell"
            dup = sorted({n for n in table if table.count(n) > 1})
            assert not dup, f"section '{heading}': rows named twice in one table: {dup}"


def _series_header():
    text = (INPUTS / "include" / "outputs.lmp").read_text()
    m = re.search(r'^variable\s+series_header\s+string\s+"([^"]+)"', text, re.M)
    assert m, "inputs/include/outputs.lmp: no `variable series_header string \"...\"` line"
    return [c.strip() for c in m[1].split(",")]


def test_time_series_columns():
    page = section_names("The time series: relax.csv, shear.csv")
    code = list(COLUMNS) + list(OPTIONAL_COLUMNS)
    header = _series_header()
    assert sorted(header) == sorted(code), \
        _difference_message("the deck's series_header against analysis.io.series", header, code)
    assert sorted(set(page)) == sorted(set(code)), _difference_message("time-series columns", page, code)


def test_results_csv_columns_in_order():
    page = section_names("results.csv")
    code = list(CSV_COLUMNS)
    assert set(page) == set(code), _difference_message("results.csv columns", page, code)
    dup = sorted({n for n in page if page.count(n) > 1})
    assert not dup, f"results.csv columns listed more than once on the page: {dup}"
    if page != code:
        k = next(i for i, (a, b) in enumerate(zip(page, code)) if a != b)
        raise AssertionError(f"results.csv columns out of CSV_COLUMNS order: row {k + 1} of the page is "
                             f"'{page[k]}', CSV_COLUMNS has '{code[k]}' there")


def deck_done_keys():
    """The keys of the JSON object the decks print into done.json (the one such print)."""
    writers = []
    for path in sorted(INPUTS.rglob("*.lmp")):
        for lineno, line in enumerate(path.read_text().splitlines(), start=1):
            if "done.json" in line and re.match(r"\s*print\s", line):
                writers.append((path, lineno, line))
    assert len(writers) == 1, f"expected one `print ... done.json` in inputs/, found {[(str(p), n) for p, n, _ in writers]}"
    keys = re.findall(r'"(\w+)"\s*:', writers[0][2])
    assert keys, f"{writers[0][0]}:{writers[0][1]}: no JSON keys found in {writers[0][2]!r}"
    return keys


def test_done_json_keys():
    page = section_names("done.json")
    code = deck_done_keys()
    assert sorted(page) == sorted(code), _difference_message("done.json keys", page, code)


def params_json_keys():
    """The top-level keys of the JSON object inputs/include/params.lmp prints (those at two spaces' indent)."""
    text = (INPUTS / "include" / "params.lmp").read_text()
    body = text[text.index('print """{'):]
    return re.findall(r'^  "(\w+)":', body, re.M)


def test_params_json_keys():
    """The params.json section's rows are the object's top-level keys, in order, and the rows of its derived
    and pair blocks name each of their keys."""
    page = section_names("params.json")
    code = params_json_keys()
    assert page == code, _difference_message("params.json keys", page, code)
    text, doc = (INPUTS / "include" / "params.lmp").read_text(), PAGE.read_text(encoding="utf-8")
    for block in ("derived", "pair"):
        names = re.findall(r'"(\w+)":', text[text.index(f'"{block}": {{'):].split("}")[0])[1:]
        row = doc.split(f"| `{block}` |")[1].split("\n")[0]
        assert names and [n for n in names if f"`{n}`" not in row] == [], block


def summary_keys():
    """(top-level keys, keys of 'results') that analysis.results.case_summary.summarize writes, read from its source,
    with the 'sweep' key analysis.results.sweep adds."""
    tree = ast.parse((ROOT / "analysis" / "results" / "case_summary.py").read_text())
    fn = next(n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef) and n.name == "summarize")

    def keys(d):
        return [k.value for k in d.keys if isinstance(k, ast.Constant) and isinstance(k.value, str)]

    results = [n.value for n in ast.walk(fn) if isinstance(n, ast.Assign) and isinstance(n.value, ast.Dict)
               and any(isinstance(t, ast.Name) and t.id == "results" for t in n.targets)]
    returned = [a for n in ast.walk(fn) if isinstance(n, ast.Return) and isinstance(n.value, ast.Call)
                for a in n.value.args if isinstance(a, ast.Dict)]
    assert len(results) == 1 and len(returned) == 1, \
        "analysis/results/case_summary.py: summarize() no longer builds `results = {...}` and returns json_safe({...})"
    added = re.findall(r'summary\["(\w+)"\]\s*=', (ROOT / "analysis" / "results" / "sweep.py").read_text())
    return keys(returned[0]) + added, keys(results[0])


def test_summary_json_keys():
    tables = section_tables()["summary.json"]
    assert len(tables) == 2, f"summary.json section: {len(tables)} tables, expected 2 (top level, results)"
    top, results = summary_keys()
    assert sorted(tables[0]) == sorted(top), _difference_message("summary.json top-level keys", tables[0], top)
    assert sorted(tables[1]) == sorted(results), _difference_message("summary.json results keys", tables[1],
                                                                     results)


def test_the_parser_reads_tables(tmp_path):
    page = tmp_path / "p.md"
    page.write_text("# T\n\n## A\n\ntext `not` a row\n\n| k | m |\n|---|---|\n| `x` | a \\| b |\n| `y`, `z` | c |\n\n"
                    "| k2 |\n|---|\n| `w` |\n\n## B\n\n```\n| `no` |\n```\n| h |\n|---|\n| plain |\n")
    assert section_tables(page) == {"A": [["x", "y"], ["w"]], "B": [[None]]}
