"""docs/deck-variables.md is what analysis.deck_reference writes from the decks (regenerate it with
`scripts/analysis deck-reference --output docs/deck-variables.md`), it lists every index variable of both decks
with the default LAMMPS uses, and every variable has a meaning."""
import re

from analysis import deck_reference as ref
from lmp_helpers import deck_defaults


def test_the_page_is_generated_from_the_decks():
    assert ref.PAGE.read_text() == ref.render(), \
        "docs/deck-variables.md is stale: scripts/analysis deck-reference --output docs/deck-variables.md"


def test_every_variable_with_its_default_and_meaning():
    main, fast = ref.deck_variables(ref.DECK), ref.deck_variables(ref.FAST)
    page = ref.PAGE.read_text()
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
    checks = ref.deck_checks()
    assert "must lie in [0.8, 1.0]" in checks["alpha"]
    assert checks["relax_damp_from"][:2] == ["must be an integer >= 0", "needs relax_damp > 0 (it delays the drag)"]
    assert not any("${" in r or r == "is not a finite number" for rs in checks.values() for r in rs)
