"""The (alpha, mu) grid of a sweep's results.csv as markdown tables, one per quantity: mu down, alpha across,
the grid cases only (dislocation yes, mu on the preset's grid; bisection and control rows left out).

    python3 -m analysis grid-tables runs/paper_study/results.csv [--mus 0 1e-4 ...] > tables.md

Cells: the class letter with the defects the shear made (excess_max) and the core's v_d/(N_x v_w), and in
brackets the former D_Z/psi6 rule's letter where it differs, and D_Z per column; the headline sigma*_xy/E (^ where it
is the glide peak; in brackets sigma_xy,max/E where there is no first drop), the first drop's sigma_xy/E; sigma*_yy/E; their ratio; gamma*; the drop over E and over the noise; sigma*_xy/E under 1 % and 5 %
drop fractions; Z-bar at the start and end of the shear; the wall time per case and its relaxation + shear
steps. Numbers to 3 significant digits, '–' where the quantity is undefined.
"""

from ..run.presets import DEFAULT_ALPHAS, DEFAULT_MUS
from .sweep import EVENT_GLIDE_PEAK

CLASS_LETTER = {"glide": "G", "breakage": "B", "no-yield": "N"}


def _g(v, digits=3):
    return "–" if v is None else format(v, f".{digits}g")


def _class(r):
    """'G 0 / 1.01' (class, excess_max, glide ratio), '(was B)' where the former rule differs."""
    letter = CLASS_LETTER.get(r.get("class"), "?")
    old = CLASS_LETTER.get(r.get("class_dz_psi6"))
    cell = f"{letter} {_g(r.get('excess_max'))} / {_g(r.get('glide_ratio'))}"
    return cell + (f" (was {old})" if old and old != letter else "")


def _dz(r):
    return _g(r.get("dZ_per_column"), 2)


def _sxy(r):
    """The headline sigma*_xy/E, marked ^ where it is the glide peak (docs/analysis.md, "The headline sigma*")."""
    if r.get("sigma_xy_star_over_E") is not None:
        return _g(r["sigma_xy_star_over_E"]) + ("^" if r.get("yield_event") == EVENT_GLIDE_PEAK else "")
    return f"({_g(r.get('sigma_xy_max_over_E'))})"


def _first_drop(r):
    """The first drop's sigma_xy/E against the headline's: '1.29e-03 (-7.7 %)' where they differ."""
    fd, head = r.get("sigma_xy_first_drop_over_E"), r.get("sigma_xy_star_over_E")
    if fd is None or head is None or fd == head:
        return _g(fd)
    return f"{_g(fd)} ({100 * (fd / head - 1):+.1f} %)"


def _drop(r):
    return f"{_g(r.get('drop_over_E'), 2)} / {_g(r.get('drop_over_noise'), 2)}"


def _cost(r):
    steps = int((r.get("relax_steps") or 0) + (r.get("shear_steps") or 0))
    return f"{_g(r.get('wall_time_s'))} / {steps}"


TABLES = (
    ("class (G glide, B breakage, N no first drop) / defects made by the shear / v_d/(N_x v_w); (was X): the "
     "former D_Z/ψ6 rule's class", _class),
    ("D_Z: contact ends changed per lattice column (the former rule's measure)", _dz),
    ("σ*_xy/E (^: the glide peak, else the first drop; in brackets the largest σ_xy/E when there is none)", _sxy),
    ("σ_xy/E at the first drop (0.2 % rule), and how far below the headline σ*_xy where they differ",
     _first_drop),
    ("σ*_yy/E", lambda r: _g(r.get("sigma_yy_star_over_E"))),
    ("σ*_xy/σ*_yy", lambda r: _g(r.get("ratio"))),
    ("γ*", lambda r: _g(r.get("gamma_star"))),
    ("drop at the first drop / E, and drop / noise", _drop),
    ("σ*_xy/E with a 1 % and a 5 % drop fraction instead of 0.2 % (– : no drop)",
     lambda r: f"{_g(r.get('sigma_xy_star_drop1pct'))} / {_g(r.get('sigma_xy_star_drop5pct'))}"),
    ("Z̄ at the start of shear → at the end (γ_end)",
     lambda r: f"{_g(r.get('Zbar_start'), 4)}→{_g(r.get('Zbar_end'), 4)} ({_g(r.get('gamma_end'), 2)})"),
    ("wall time per case [s] and relaxation + shear steps", _cost),
)


def grid_rows(rows, alphas=DEFAULT_ALPHAS, mus=DEFAULT_MUS):
    """{(alpha, mu): row} of the grid cases of a results.csv (dislocation yes, alpha and mu on the grid)."""
    grid = {}
    for r in rows:
        if r.get("dislocation", "yes") != "yes":
            continue
        a, m = float(r["alpha"]), float(r["mu"])
        if any(abs(a - x) < 1e-12 for x in alphas) and any(abs(m - x) < 1e-12 for x in mus):
            grid[(min(alphas, key=lambda x: abs(x - a)), min(mus, key=lambda x: abs(x - m)))] = r
    return grid


def pivot(grid, cell, alphas=DEFAULT_ALPHAS, mus=DEFAULT_MUS):
    lines = ["| μ | " + " | ".join(f"α = {a:g}" for a in alphas) + " |", "|---|" + "---|" * len(alphas)]
    for m in mus:
        lines.append(f"| {m:g} | " + " | ".join(cell(grid[(a, m)]) if (a, m) in grid else "" for a in alphas) + " |")
    return "\n".join(lines)


def grid_tables(rows, alphas=DEFAULT_ALPHAS, mus=DEFAULT_MUS):
    grid = grid_rows(rows, alphas, mus)
    return "\n\n".join(f"**{title}**\n\n{pivot(grid, cell, alphas, mus)}" for title, cell in TABLES) + "\n"
