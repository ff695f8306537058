"""Independent reference implementation of the paper's contact law (Method, Eqs. (3)-(4)) for two identical
spheres of diameter d, written from the paper's text and not from LAMMPS:

    F_n   = k_n xi^(3/2) + eta v_n                          (Eq. 3, v_n > 0 while approaching)
    F_tau = min(|k_tau sqrt(xi) xi_tau + eta v_tau|, mu F_n) (Eq. 4)
    k_n   = E sqrt(d) / (3 (1 - nu^2)),   k_tau = E sqrt(d) / ((1 + nu)(2 - nu))
    eta   = kappa(e) sqrt(m k_n sqrt(xi) / 2)                ('paper' convention, the same eta in Eqs. 3 and 4)
    kappa = 1.2728 - 4.2783 e + 11.087 e^2 - 22.348 e^3 + 27.467 e^4 - 18.022 e^5 + 4.8218 e^6
    m     = rho pi d^3 / 6

The 'restitution' convention puts the full particle mass m under the square root,
eta = kappa(e) sqrt(m k_n sqrt(xi)), which is Tsuji's fit used with the effective mass it was made for
(m_eff = m/2 for two identical spheres); it equals the 'paper' eta evaluated at e_pair_for(e).

predicted_restitution(e, convention) integrates the head-on collision of two free identical spheres,
(m/2) xi'' = -F_n(xi, xi'), from first contact (xi = 0, xi' = v0) to separation (xi = 0) and returns
-xi'(end)/v0. For a Hertz spring with xi^(1/4) damping the result does not depend on v0, E, nu, d or rho
(the equation has no length or time scale once xi and t are scaled), so it is a function of e and the
convention only.

CLI:  /usr/bin/python3 -m analysis force-law --e 0.6 [--e 0.3 ...]
"""
import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

# Tsuji et al. (1992) polynomial as quoted in the paper, coefficients of e^0 .. e^6
KAPPA_COEFFS = (1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218)
CONVENTIONS = ("paper", "restitution")

# the paper's Table 1
PAPER = dict(d=1.0e-3, rho=1000.0, E=1.0e6, nu=0.45, e=0.6)
# below this e, sqrt(2) kappa(e) > kappa(0): e_pair_for(e) is negative
E_PAIR_POSITIVE_MIN = 0.11414074453920081


def kappa(e):
    """Tsuji's damping factor kappa(e) (the paper's polynomial)."""
    return sum(c * e**k for k, c in enumerate(KAPPA_COEFFS))


def particle_mass(d, rho):
    """m = rho pi d^3 / 6."""
    return rho * math.pi * d**3 / 6.0


def k_n(E, nu, d):
    """Normal Hertz constant k_n = E sqrt(d) / (3 (1 - nu^2)) [N m^-3/2]."""
    return E * math.sqrt(d) / (3.0 * (1.0 - nu**2))


def k_tau(E, nu, d):
    """Tangential Mindlin constant k_tau = E sqrt(d) / ((1 + nu)(2 - nu)) [N m^-3/2]."""
    return E * math.sqrt(d) / ((1.0 + nu) * (2.0 - nu))


def _mass_factor(convention):
    if convention == "paper":
        return 0.5
    if convention == "restitution":
        return 1.0
    raise ValueError(f"convention must be one of {CONVENTIONS}, not {convention!r}")


def eta(xi, e, m, kn, convention="paper"):
    """Damping constant at overlap xi: kappa(e) sqrt(m k_n sqrt(xi)/2) ('paper') or
    kappa(e) sqrt(m k_n sqrt(xi)) ('restitution')."""
    return kappa(e) * math.sqrt(_mass_factor(convention) * m * kn * math.sqrt(xi))


def normal_force(xi, v_n, E, nu, d, m, e, convention="paper"):
    """Eq. (3): F_n = k_n xi^(3/2) + eta v_n (repulsive positive; v_n > 0 while approaching). 0 if xi <= 0."""
    if xi <= 0.0:
        return 0.0
    kn = k_n(E, nu, d)
    return kn * xi**1.5 + eta(xi, e, m, kn, convention) * v_n


def tangential_force(xi, xi_t, v_t, F_n, E, nu, d, m, e, mu, convention="paper"):
    """Eq. (4) as a vector: the trial force k_tau sqrt(xi) xi_t + eta v_t (xi_t the accumulated tangential
    displacement, v_t the tangential contact velocity, both vectors), capped in magnitude at mu |F_n|.
    Returns the vector opposing the tangential motion (the force on the particle whose relative
    displacement is xi_t), i.e. minus the capped trial force."""
    xi_t = np.asarray(xi_t, dtype=float)
    v_t = np.asarray(v_t, dtype=float)
    if xi <= 0.0:
        return np.zeros_like(xi_t)
    kn = k_n(E, nu, d)
    trial = k_tau(E, nu, d) * math.sqrt(xi) * xi_t + eta(xi, e, m, kn, convention) * v_t
    mag = float(np.linalg.norm(trial))
    cap = mu * abs(F_n)
    if mag > cap and mag > 0.0:
        trial = trial * (cap / mag)
    return -trial


def e_pair_for(e):
    """The e_pair with kappa(e_pair) = sqrt(2) kappa(e): fed to a pair style that uses
    kappa(e_pair) sqrt(m_eff k_n sqrt(xi)) with m_eff = m/2, it gives the 'restitution' eta.
    kappa is strictly decreasing on [-1, 1], so the root is unique. For e < E_PAIR_POSITIVE_MIN (= 0.11414)
    sqrt(2) kappa(e) > kappa(0) and the root is negative: a formal value that only makes sense because
    LAMMPS 29Sep2021 evaluates the polynomial at whatever number it is given."""
    target = math.sqrt(2.0) * kappa(e)
    return brentq(lambda x: kappa(x) - target, -1.0, e, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)


def predicted_restitution(e, convention="paper", rtol=1e-12, atol=1e-15):
    """Restitution coefficient of a head-on collision of two identical free spheres under Eq. (3)
    with the given damping convention. Scaled form: with xi = X x, t = T s, X^(1/2) T^2 k_n / m_eff = 1 and
    X / T = v0, (m_eff = m/2) the equation is x'' = -x^(3/2) - c x^(1/4) x', c = kappa(e) sqrt(m_fac / (1/2)),
    x(0) = 0, x'(0) = 1; the result is -x'(t_end) at the return to x = 0."""
    c = kappa(e) * math.sqrt(_mass_factor(convention) / 0.5)

    def rhs(t, y):
        x = max(y[0], 0.0)
        return [y[1], -x**1.5 - c * x**0.25 * y[1]]

    def separation(t, y):
        return y[0]
    separation.terminal = True
    separation.direction = -1

    # start slightly after contact (series x = s - s^2.5 ..., negligible here) to keep the event off t = 0
    s0 = 1e-9
    sol = solve_ivp(rhs, (s0, 100.0), [s0, 1.0], method="DOP853", rtol=rtol, atol=atol,
                    events=separation, dense_output=False)
    if sol.status != 1 or len(sol.t_events[0]) != 1:
        raise RuntimeError(f"collision did not end (status {sol.status}): {sol.message}")
    return -float(sol.y_events[0][0][1])
