"""One source of truth per fact: each test parses every copy of one fact and fails when a copy drifts.

    Tsuji's kappa(e) polynomial  inputs/include/model.lmp (twice, and its derivative), pair granular/hmt's
                                 lifecycles granular_2021/ and granular_2023/ (in the summation order of each
                                 generation's stock pair granular),
                                 tests/unit/test_granular_hmt_kernel.cpp, analysis/reference/force_law.py (KAPPA_COEFFS,
                                 the reference)
    the case CSV columns         inputs/include/outputs.lmp (header, row, thermo), analysis/io/series.py; relax.lmp and
                                 shear.lmp use the row variable, never a copy of it
    the atom types               inputs/include/geometry.lmp, analysis/io/atom_types.py, fix dislocation/lattice's
                                 defaults
    the parameter ranges         inputs/parameters.txt (check_params.lmp and parameter_ranges.h are generated from
                                 it); the styles that take a parameter check it with the header's predicate
    the deck's relaxation bound  inputs/in.dislocation.lmp (relax_tol_ke), analysis/run/presets.py
                                 (DECK_RELAX_TOL_KE, which paper-stepped's small-mu regimes keep)
    the deck's relax_min         inputs/in.dislocation.lmp; paper-stepped keeps it and starts its drag before it
    the glide peak's window      analysis/measures/glide.py (WINDOW_PERIODS, the definition), inputs/include/
                                 yield_stop.lmp (the deck's glide-peak stop, shear_stop peak)
"""
import re

import pytest

from analysis.io.files import ROOT  # noqa: E402
INC = ROOT / "inputs" / "include"
PLUGIN = ROOT / "lammps_plugin"

from analysis.io import atom_types, series  # noqa: E402
from analysis.io.parameter_table import read_table  # noqa: E402
from analysis.reference import force_law  # noqa: E402


def lmp_poly(expr, var):
    """Coefficients {power: value} of a LAMMPS polynomial such as 1.2728-4.2783*v_e+11.087*v_e^2."""
    out = {}
    for m in re.finditer(rf"([+-]?\s*[\d.]+(?:e[+-]?\d+)?)(\*v_{var}(?:\^(\d+))?)?", expr.replace(" ", "")):
        power = 0 if not m[2] else int(m[3] or 1)
        out[power] = float(m[1])
    return out


def cpp_poly(expr, var):
    """Coefficients {power: value} of 1.2728 - 4.2783 * cor + 11.087 * square(cor) + ... powint(cor, 4)."""
    out = {}
    term = (rf"([+-]?\s*[\d.]+)\s*(?:\*\s*(?:({var})|square\(({var})\)|cube\(({var})\)|"
            rf"powint\(\s*{var}\s*,\s*(\d+)\s*\)))?")
    for m in re.finditer(term, expr):
        power = 1 if m[2] else 2 if m[3] else 3 if m[4] else int(m[5]) if m[5] else 0
        out[power] = float(re.sub(r"\s", "", m[1]))
    return out


def reference():
    return {k: c for k, c in enumerate(force_law.KAPPA_COEFFS)}


def test_tsuji_coefficients_agree():
    ref = reference()
    model = (INC / "model.lmp").read_text()
    target = re.search(r"variable kappa_target equal \"\(([^)]*)\)", model)[1]
    newton = re.search(r"v_e_pair-\(\(([^)]*)\)-v_kappa_target\)/\(([^)]*)\)", model)
    def alpha_body(generation):
        cpp = (PLUGIN / f"granular_{generation}" / "pair_granular_hmt_base.cpp").read_text()
        return re.search(r"double tsuji_alpha\(double e\)\n\{(.*?)\n\}", cpp, re.S)[1]
    body_2021, body_2023 = alpha_body(2021), alpha_body(2023)
    sum_2023 = " ".join(re.findall(r"alpha \+?= (.*?);", body_2023, re.S))
    copies = {"model.lmp kappa_target": lmp_poly(target, "e"), "model.lmp Newton step": lmp_poly(newton[1], "e_pair"),
              "granular_2021/pair_granular_hmt_base.cpp": cpp_poly(re.search(r"return (.*?);", body_2021, re.S)[1], "e"),
              "granular_2023/pair_granular_hmt_base.cpp": cpp_poly(sum_2023, "e")}
    unit = (ROOT / "tests" / "unit" / "test_granular_hmt_kernel.cpp").read_text()
    listed = re.search(r"const double c\[7\] = \{([^}]*)\}", unit)[1]
    copies["tests/unit/test_granular_hmt_kernel.cpp"] = {k: float(c) for k, c in enumerate(listed.split(","))}
    for where, coeffs in copies.items():
        assert coeffs == ref, where
    derivative = lmp_poly(newton[2], "e_pair")
    assert derivative.keys() == {k - 1 for k in ref if k}
    for k, c in derivative.items():
        assert c == pytest.approx((k + 1) * ref[k + 1], rel=1e-12), f"model.lmp derivative, e^{k}"


def test_the_parsers_see_a_drift():
    assert lmp_poly("1.2728-4.2783*v_e+11.087*v_e^2", "e") == {0: 1.2728, 1: -4.2783, 2: 11.087}
    assert cpp_poly("1.2728 - 4.2783 * cor + 11.087 * square(cor) - 22.348 * cube(cor) + 27.467 * powint(cor, 4)",
                    "cor") == {0: 1.2728, 1: -4.2783, 2: 11.087, 3: -22.348, 4: 27.467}
    assert lmp_poly("1.2728-4.2784*v_e", "e") != {0: 1.2728, 1: -4.2783}


def test_csv_columns_have_one_source():
    out = (INC / "outputs.lmp").read_text()
    header = re.search(r'^variable series_header string "([^"]+)"', out, re.M)[1].split(",")
    row = re.search(r"""^variable series_row string '"([^"]+)"'""", out, re.M)[1].split(",")
    thermo = re.search(r"^thermo_style custom (.*)$", out, re.M)[1].split()
    # a field reads a variable of the column's name, or the compute that variable is defined as (outputs.lmp says why)
    defined_as = {ref: name for name, ref in re.findall(r"^variable (\w+)\s+equal (c_\w+\[\d+\])", out, re.M)}
    fields = [re.fullmatch(r"\$\((?:(step)|v_(\w+)|(c_\w+\[\d+\]))(?::%\.10g)?\)", f) for f in row]
    names = [m[1] or m[2] or defined_as.get(m[3]) for m in fields]
    assert names == header
    assert [t[2:] if t.startswith("v_") else t for t in thermo] == header
    assert tuple(header) == series.COLUMNS + series.OPTIONAL_COLUMNS    # the deck writes both
    # relax.lmp: the series, its last row, and the single row of a relaxed state read back (resume relaxed)
    for deck, uses in (("relax.lmp", 3), ("shear.lmp", 2)):
        text = (INC / deck).read_text()
        assert "$(step),$(v_" not in text, f"{deck} writes its own copy of the row"
        assert len(re.findall(r"print\b.*\$\{series_row\}", text)) == uses, deck


def test_atom_types_have_one_source():
    geo = (INC / "geometry.lmp").read_text()
    deck = {k: int(v) for k, v in re.findall(r"^variable type_(\w+)\s+equal (\d+)", geo, re.M)}
    assert deck == {"bulk": atom_types.BULK, "bottom": atom_types.BOTTOM, "top": atom_types.TOP}
    assert atom_types.BULK_TYPES == (atom_types.BULK,)
    fix = (PLUGIN / "fix_dislocation_lattice.cpp").read_text()
    defaults = {k: int(v) for k, v in re.findall(r"^\s*type_(bulk|bottom|top) = (\d+);", fix, re.M)}
    assert defaults == deck
    # no literal types left where the variables belong
    assert not re.search(r"types \d|group \w+ type \d", geo)


# (deck variable, C++ file, C++ variable): the deck's condition and the style's condition, as sets of
# (comparison, bound), must be the same
STYLE_SOURCES = {"fix dislocation/lattice": "fix_dislocation_lattice.cpp", "pair granular/hmt": "pair_granular_hmt.cpp"}


@pytest.mark.parametrize("row", [p for p in read_table() if p.style], ids=lambda p: p.name)
def test_the_styles_check_the_tables_ranges(row):
    """A parameter the table marks as checked by a style is checked there through the generated header's
    predicate (lammps_plugin/parameter_ranges.h, current by test_reference_pages), not a range of its own."""
    source = (PLUGIN / STYLE_SOURCES[row.style]).read_text()
    assert re.search(rf"\b{row.name}_ok\(", source) and f"{row.name}_rule" in source, row


def test_the_decks_relaxation_bound_has_one_source():
    from analysis.run.presets import DECK_RELAX_TOL_KE, PRESETS
    m = re.search(r"^variable relax_tol_ke\s+index\s+(\S+)", (ROOT / "inputs" / "in.dislocation.lmp").read_text(), re.M)
    assert m and float(m[1]) == DECK_RELAX_TOL_KE
    regimes = PRESETS["paper-stepped"]["regimes"]
    assert regimes and all(extra["relax_tol_ke"] == DECK_RELAX_TOL_KE for _, extra in regimes)


def test_the_stepped_drag_starts_before_the_decks_relax_min():
    """The deck refuses relax_damp_from >= relax_min (the rule could end the relaxation before the drag): the
    preset leaves relax_min at the deck's default, so its drag must start before that."""
    from analysis.run.presets import PRESETS, STEPPED_RELAX_DAMP_FROM
    from lmp_helpers import deck_defaults
    assert "relax_min" not in PRESETS["paper-stepped"]["variables"]
    assert 0 < STEPPED_RELAX_DAMP_FROM < int(deck_defaults()["relax_min"])


def test_the_glide_peaks_window_has_one_source():
    from analysis.measures.glide import WINDOW_PERIODS
    m = re.search(r"^variable peak_window_periods\s+equal\s+(\S+)", (ROOT / "inputs" / "include" / "yield_stop.lmp").read_text(), re.M)
    assert m and float(m[1]) == WINDOW_PERIODS
