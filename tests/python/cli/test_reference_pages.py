"""The generated reference pages (analysis.cli.reference_pages) are current: docs/deck-variables.md against the decks,
docs/presets.md against PRESETS, docs/cli.md against every command's --help (regenerate them with
`scripts/analysis reference`); and what they list is complete: every deck variable with the default LAMMPS uses
and a meaning, every preset, every command."""
import re

import pytest

from analysis.cli import reference_pages as ref
from analysis.__main__ import COMMANDS
from analysis.io.deck_reference import DECK, FAST, deck_checks, deck_variables
from analysis.run.presets import PRESETS
from lmp_helpers import deck_defaults


@pytest.mark.parametrize("page", sorted(ref.PAGES))
def test_the_page_is_current(page):
    assert (ref.TREE / page).read_text(encoding="utf-8") == ref.PAGES[page](), f"{page} is stale: scripts/analysis reference"


def test_every_deck_variable_with_its_default_and_meaning():
    main, fast = deck_variables(DECK), deck_variables(FAST)
    page = (ref.DOCS / "deck-variables.md").read_text(encoding="utf-8")
    rows = {m[1]: m[0] for m in re.finditer(r"^\| `(\w+)` \|.*$", page, re.M)}
    assert set(rows) == set(main) | set(fast)
    effective = deck_defaults()                       # the fast deck's own first, then the main deck's
    for name, (default, comment) in main.items():
        assert f"| `{name}` | `{default}` |" in rows[name]
        assert comment, f"{name}: no comment in inputs/in.dislocation.lmp to say what it is"
        if effective[name] != default:                # the fast deck overrides it
            assert f"| `{effective[name]}` |" in rows[name]
    for name in set(fast) - set(main):
        assert fast[name][1], f"{name}: no comment in inputs/in.fast.lmp"


def test_the_checks_are_read_from_check_params():
    checks = deck_checks()
    assert "must lie in [0.8, 1.0]" in checks["alpha"]
    assert checks["relax_damp_from"][:2] == ["must be an integer >= 0", "needs relax_damp > 0 (it delays the drag)"]
    assert not any("${" in r or r == "is not a finite number" for rs in checks.values() for r in rs)


def test_every_preset_and_command_is_listed():
    presets = (ref.DOCS / "presets.md").read_text(encoding="utf-8")
    assert all(f"## `{name}`" in presets for name in PRESETS)
    assert "`shear_stop=peak`" in presets                        # the glide pass 2 of paper-stepped
    cli = (ref.DOCS / "cli.md").read_text(encoding="utf-8")
    assert all(f"## `{name}`" in cli for name in COMMANDS)


def test_check_names_a_stale_page(tmp_path, monkeypatch, capsys):
    for page in ref.PAGES:
        (tmp_path / page).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / page).write_text((ref.TREE / page).read_text(encoding="utf-8"))
    monkeypatch.setattr(ref, "TREE", tmp_path)
    assert ref.main(["--check"]) == 0
    (tmp_path / "docs" / "presets.md").write_text("old\n")
    assert ref.main(["--check"]) == 1
    assert "presets.md" in capsys.readouterr().err


def test_the_parameter_table_covers_the_deck():
    """inputs/parameters.txt names deck variables only, each once, and every deck variable but the free text
    ones (paths); a malformed row is an error naming the line."""
    from analysis.io.parameter_table import read_table
    names = [p.name for p in read_table()]
    assert len(names) == len(set(names))
    free = {"outdir", "plugin", "restart_file"}
    assert set(names) == set(deck_variables(DECK)) - free


@pytest.mark.parametrize("row, message", [
    ("alpha  real", "expected 'name kind rule"),
    ("alpha  float  > 0", "expected 'name kind rule"),
    ("alpha  real   0.8 to 1", "is none of"),
])
def test_a_malformed_table_row_is_named(tmp_path, row, message):
    from analysis.io.parameter_table import read_table
    table = tmp_path / "parameters.txt"
    table.write_text("# comment\n" + row + "\n")
    with pytest.raises(ValueError, match=message) as err:
        read_table(table)
    assert ("parameters.txt:2" in str(err.value)) or "alpha" in str(err.value)
