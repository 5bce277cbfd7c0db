"""Closed-loop simulation of the planar 2R arm (``robots.two_link``) under Cartesian impedance control
against an elastic wall (``control.impedance``), and the exponent fitted from its response.

The state is (q, qd); at every instant the wall's force F = F(p(q)) (eq. (5) of ``impedance``) is
measured exactly, the law gives tau, and the library's model gives

    qdd = M(q)^{-1} (tau + J(q)^T F - c(q, qd) - g(q)),

integrated by scipy's ``solve_ivp`` (DOP853, an explicit 8th-order Runge-Kutta method with error
control: the right-hand side is smooth while the end effector stays in contact, which the runs
here do). ``law`` is ``"force"`` (eq. (2)) or ``"no_force"`` (eq. (4)).

``fitted_double_root(t, y)`` fits y(t) = (A + B t) e^{-lambda t}, the response of a critically
damped second-order system, by nonlinear least squares (``scipy.optimize.curve_fit``), started from
a scan and a bounded scalar search on lambda (``minimize_scalar``, A and B by linear least squares for each
lambda) within a factor of 10 of the slope of log|y|: no knowledge of the expected root is used: a critically damped response gives
lambda = w_n and B / A = lambda.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import curve_fit, minimize_scalar

from helpers.control.impedance import Wall, positive_definite, tau_force, tau_no_force
from helpers.robots import checks, two_link

LAWS = ("force", "no_force")


@dataclass(frozen=True)
class Gains:
    """M_d, D_d, K_d (2 x 2, frame 0) and the constant reference p_d."""

    M_d: np.ndarray
    D_d: np.ndarray
    K_d: np.ndarray
    p_d: np.ndarray


@dataclass
class ContactRun:
    t: np.ndarray
    q: np.ndarray         # (N, 2)
    qd: np.ndarray
    p: np.ndarray         # end-effector positions (N, 2)
    F: np.ndarray         # the wall's force (N, 2)


def simulate_contact(lengths, values: dict, gains: Gains, wall: Wall, q0, t_final: float, law: str = "force",
                     samples: int = 401, rtol: float = 1e-11, atol: float = 1e-12) -> ContactRun:
    """The closed loop of the module docstring from rest at q0, sampled at ``samples`` instants of [0, t_final]."""
    if law not in LAWS:
        raise ValueError(f"law must be one of {LAWS}, got {law!r}")
    q0 = checks.finite_vector(q0, 2, "q0")
    t_final = checks.positive(t_final, "t_final")
    lengths = tuple(checks.positive_vector(lengths, 2, "lengths"))
    mo = two_link.model()
    theta = mo.param_values(values)
    M_of = mo.lambdified("M", mo.M, (mo.q, mo.params))
    c_of = mo.lambdified("c", mo.c, (mo.q, mo.qd, mo.params))
    g_of = mo.lambdified("g", mo.g, (mo.q, mo.params))
    kin = two_link.kinematics()
    p_d = checks.finite_vector(gains.p_d, 2, "p_d")
    M_d, D_d, K_d = (positive_definite(A, 2, name) for A, name in ((gains.M_d, "M_d"), (gains.D_d, "D_d"), (gains.K_d, "K_d")))
    zero = np.zeros(2)

    def terms(q, qd):
        M = np.array(M_of(q, theta), dtype=float)
        c = np.array(c_of(q, qd, theta), dtype=float).reshape(-1)
        g = np.array(g_of(q, theta), dtype=float).reshape(-1)
        J = np.array(kin[1](q, lengths))
        x = np.array(kin[0](q, lengths))
        F = wall.force_unchecked(x)
        Jdot_qd = np.array(kin[2](q, qd, lengths))
        tau = (tau_force(M, c, g, J, Jdot_qd, x - p_d, J @ qd, zero, F, M_d, D_d, K_d) if law == "force"
               else tau_no_force(M, c, g, J, Jdot_qd, x - p_d, J @ qd, zero, D_d, K_d))
        return M, c, g, J, x, F, tau

    def rhs(_t, y):
        q, qd = y[:2], y[2:]
        M, c, g, J, _x, F, tau = terms(q, qd)
        return np.concatenate([qd, np.linalg.solve(M, tau + J.T @ F - c - g)])

    times = np.linspace(0.0, t_final, samples)
    sol = solve_ivp(rhs, (0.0, t_final), np.concatenate([q0, np.zeros(2)]), method="DOP853", t_eval=times,
                    rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"the contact simulation failed: {sol.message}")
    q, qd = sol.y[:2].T, sol.y[2:].T
    p = np.array([kin[0](a, lengths) for a in q])
    return ContactRun(sol.t, q, qd, p, np.array([wall.force_unchecked(x) for x in p]))


def fitted_double_root(t, y) -> tuple[float, float, float]:
    """(lambda, A, B) of the least-squares fit y = (A + B t) e^{-lambda t} (module docstring)."""
    t = checks.finite_array(t, "t").reshape(-1)
    y = checks.finite_array(y, "y").reshape(-1)
    if t.size != y.size or t.size < 10:
        raise ValueError(f"t and y must be as long, with at least 10 samples, got {t.size} and {y.size}")
    if not np.all(np.abs(y) > 0):
        raise ValueError("y must not vanish on the fitted window")
    slope = -np.polyfit(t, np.log(np.abs(y)), 1)[0]  # a first guess of lambda, within a factor of ~2
    scale = float(np.abs(y).max())

    def linear_part(lam):  # for a fixed lambda, A and B by linear least squares (variable projection)
        basis = np.column_stack([np.exp(-lam * t), t * np.exp(-lam * t)])
        coef, *_ = np.linalg.lstsq(basis, y / scale, rcond=None)
        return coef, float(np.sum((basis @ coef - y / scale) ** 2))

    guess = max(slope, 1e-6)
    grid = np.linspace(math.log(guess / 10), math.log(guess * 10), 201)  # a coarse scan, then Brent's method
    k = int(np.argmin([linear_part(math.exp(u))[1] for u in grid]))
    best = minimize_scalar(lambda u: linear_part(math.exp(u))[1], bounds=(grid[max(k - 1, 0)], grid[min(k + 1, 200)]),
                           method="bounded", options={"xatol": 1e-12})
    lam0 = math.exp(best.x)
    f = lambda s, A, B, lam: (A + B * s) * np.exp(-lam * s)  # noqa: E731
    (A, B, lam), _ = curve_fit(f, t, y / scale, p0=(*linear_part(lam0)[0], lam0), xtol=1e-15, ftol=1e-15, maxfev=2000)
    return float(lam), float(A * scale), float(B * scale)
