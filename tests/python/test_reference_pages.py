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
    assert (ref.DOCS / page).read_text(encoding="utf-8") == ref.PAGES[page](), f"docs/{page} is stale: scripts/analysis reference"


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
    assert "`post_yield=0.01`" in presets                        # the glide pass 2 of paper-stepped
    cli = (ref.DOCS / "cli.md").read_text(encoding="utf-8")
    assert all(f"## `{name}`" in cli for name in COMMANDS)


def test_check_names_a_stale_page(tmp_path, monkeypatch, capsys):
    for page in ref.PAGES:
        (tmp_path / page).write_text((ref.DOCS / page).read_text(encoding="utf-8"))
    monkeypatch.setattr(ref, "DOCS", tmp_path)
    assert ref.main(["--check"]) == 0
    (tmp_path / "presets.md").write_text("old\n")
    assert ref.main(["--check"]) == 1
    assert "presets.md" in capsys.readouterr().err
