"""Finite-size forms of a size study: sigma*(L) = sigma_inf + a L^-p fitted along one length of the crystal
(L = N_x at fixed N_y, or N_y at fixed N_x) at one (alpha, mu), and the length each form needs for a given
accuracy (docs/reproduction.md, "Finite size").

    series(rows, along)     {(alpha, mu, other length): [(L, sigma*), ...]} of a size-study table
    fit(ls, sigmas, p)      Fit: sigma_inf, a, p, the rms relative residual of the least-squares fit at p, and
                            the standard error of sigma_inf (None without a degree of freedom left)
    free_fit(ls, sigmas)    the same with p fitted too (on a grid of exponents; 3 points or more)
    size_for(f, tol)        L at which |a| L^-p = tol |sigma_inf|
    fit_table(rows)         the markdown table of every series of 3 points or more, three forms each

Rows are dicts of the size-study CSV (docs/images/reproduction/size/): series, alpha, mu, Nx, Ny and
sigma_xy_star_over_E. Only the rows of the size series ('Nx', 'Ny') take part (the others check the rate at a
size), and a sigma* within ten times the yield rule's absolute floor (the deck's yield_floor) is not resolved
and left out.
"""
from collections import namedtuple

import numpy as np

from ..io.deck_reference import DECK, deck_variables

Fit = namedtuple("Fit", "sigma_inf a p rms err")
SIZE_SERIES = ("Nx", "Ny")
FREE_EXPONENTS = np.arange(0.05, 4.0005, 0.001)
TOLERANCES = (0.01, 0.001)
OTHER = {"Nx": "Ny", "Ny": "Nx"}


def series(rows, along="Nx"):
    """{(alpha, mu, other length): sorted [(L, sigma*)]} of the size series' rows, by the length along."""
    floor = 10 * float(deck_variables(DECK)["yield_floor"][0])
    out = {}
    for r in rows:
        sigma = float(r["sigma_xy_star_over_E"])
        if r["series"] not in SIZE_SERIES or sigma <= floor:
            continue
        key = (float(r["alpha"]), float(r["mu"]), int(r[OTHER[along]]))
        out.setdefault(key, {})[int(r[along])] = sigma
    return {k: sorted(v.items()) for k, v in sorted(out.items())}


def fit(ls, sigmas, p):
    """Least squares of sigma = sigma_inf + a L^-p at exponent p."""
    ls, sigmas = np.asarray(ls, float), np.asarray(sigmas, float)
    design = np.column_stack([np.ones_like(ls), ls ** -p])
    (sigma_inf, a), *_ = np.linalg.lstsq(design, sigmas, rcond=None)
    resid = design @ [sigma_inf, a] - sigmas
    rms = float(np.sqrt(np.mean(resid ** 2)) / abs(sigma_inf))
    err = None
    if len(ls) > 2:
        cov = np.linalg.inv(design.T @ design) * float(resid @ resid) / (len(ls) - 2)
        err = float(np.sqrt(cov[0, 0]))
    return Fit(float(sigma_inf), float(a), float(p), rms, err)


def free_fit(ls, sigmas):
    """The fit at the exponent of FREE_EXPONENTS with the smallest residual (exact through 3 points that allow
    one; with p at an end of the grid the points do not follow the form)."""
    if len(ls) < 3:
        raise ValueError("a free exponent needs 3 points or more")
    return min((fit(ls, sigmas, p) for p in FREE_EXPONENTS), key=lambda f: f.rms)


def size_for(f, tol):
    """The length at which the fitted correction |a| L^-p is tol of |sigma_inf|."""
    return (abs(f.a) / (tol * abs(f.sigma_inf))) ** (1.0 / f.p)


def _fmt_size(f, tol):
    # a form that misses its own points by more than the accuracy asked cannot say where that accuracy is reached
    return "–" if f.rms > tol else f"{size_for(f, tol):,.0f}".replace(",", " ")


def _at_grid_end(f):
    return f.p <= FREE_EXPONENTS[0] + 1e-9 or f.p >= FREE_EXPONENTS[-1] - 1e-9


def fit_table(rows):
    """Markdown: for each series of 3 points or more (along N_x, then N_y), the three forms (p = 1, p = 2, p free)
    with sigma_inf (and its standard error at a fixed p), p, the rms residual relative to sigma_inf, and the
    length for 1 % and 0.1 % ('–' where the form misses its points by more than that, or where a free exponent
    goes through three points and leaves no residual to judge it by)."""
    lines = ["| α | μ | along | at | points | form | σ\\*_∞/E | p | rms residual | for 1 % | for 0.1 % |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for along in ("Nx", "Ny"):
        for (alpha, mu, other), pts in series(rows, along).items():
            if len(pts) < 3:
                continue
            ls, sigmas = zip(*pts)
            at = f"{OTHER[along].replace('N', 'N_')} = {other}"
            head = f"| {alpha:g} | {mu:g} | {along.replace('N', 'N_')} | {at} | {', '.join(map(str, ls))} |"
            for name, f in (("a/L", fit(ls, sigmas, 1)), ("a/L²", fit(ls, sigmas, 2)),
                            ("a/L^p", free_fit(ls, sigmas))):
                if name == "a/L^p" and _at_grid_end(f):
                    lines.append(f"{head} {name} | – | no p in {FREE_EXPONENTS[0]:g}–{FREE_EXPONENTS[-1]:g} fits "
                                 f"| – | – | – |")
                    continue
                err = f" ± {f.err:.2g}" if f.err is not None and name != "a/L^p" else ""
                if name == "a/L^p" and len(ls) == 3:
                    # three parameters through three points: no residual is left to judge the form by, so no
                    # size is claimed from it
                    lines.append(f"{head} {name} | {f.sigma_inf:.4g} | {f.p:.3g} | none left (3 points) | – | – |")
                    continue
                lines.append(f"{head} {name} | {f.sigma_inf:.4g}{err} | {f.p:.3g} | {100 * f.rms:.2g} % | "
                             f"{_fmt_size(f, TOLERANCES[0])} | {_fmt_size(f, TOLERANCES[1])} |")
    return "\n".join(lines) + "\n"
