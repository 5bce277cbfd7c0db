"""Cartesian impedance control of a robot's end effector, in contact with an elastic wall.

Notation. p in R^m is the end-effector position (frame 0), J(q) = dp/dq (square and nonsingular
here), pdd = J qdd + Jdot qd. ``F`` is the force that the **environment exerts on the end effector**
(frame 0), so that the robot's model reads

    M(q) qdd + c(q, qd) + g(q) = tau + J(q)^T F.

The **error** is e = p - p_d (the deviation from the reference p_d(t)), and the desired impedance
(a mass-spring-damper of apparent inertia M_d, damping D_d, stiffness K_d, all positive definite)

    M_d edd + D_d ed + K_d e = F.                                                       (1)

**With force measurement.** Asking pdd = pdd_d + M_d^{-1}(F - D_d ed - K_d e) and solving the model
for tau with qdd = J^{-1}(pdd - Jdot qd):

    tau = M(q) J^{-1} (pdd_d - Jdot qd + M_d^{-1}(F - D_d ed - K_d e)) + c(q, qd) + g(q) - J^T F.   (2)

Substituting (2) into the model gives M qdd = M J^{-1}(pdd - Jdot qd) exactly, i.e. (1) for any
constant M_d: the closed loop is linear and decoupled in the axes of M_d, D_d, K_d.

**Without force measurement.** Choosing M_d = Lambda(q), the robot's Cartesian inertia

    Lambda(q) = (J M^{-1} J^T)^{-1} = J^{-T} M J^{-1},                                  (3)

makes the force terms of (2) cancel (M J^{-1} Lambda^{-1} = J^T), and

    tau = M(q) J^{-1} (pdd_d - Jdot qd) + c(q, qd) + g(q) - J^T (K_d e + D_d ed),       (4)

whose closed loop is Lambda(q) edd + D_d ed + K_d e = F (still exact, but with the configuration-
dependent inertia Lambda(q)). In regulation (p_d constant) the terms M J^{-1}(-Jdot qd) + c vanish at
rest; dropping them gives the simpler tau = g(q) - J^T(K_d e + D_d ed) (``simple_torque``), whose
closed loop has the same equilibria but is not (1).

**The wall.** An elastic wall of stiffness k_e fills a half-plane whose boundary is normal to a base
axis n (x0 or y0): the points with side (p_n - x_e) > 0, side = +1 (the wall beyond x_e) or -1 (before
it). The penetration is delta = side (p_n - x_e); in contact (delta > 0) the wall pushes the end
effector back along its inward normal side e_n:

    F = -k_e max(delta, 0) side e_n,  i.e.  F_n = -k_e (p_n - x_e) in contact, 0 otherwise.     (5)

**Steady state.** With M_d, D_d, K_d diagonal in the base axes, (1) splits per axis. At rest
(edd = ed = 0) K_d e = F; along the normal in contact k_d (p_n - x_dn) = -k_e (p_n - x_e), so

    x_ss,n = (k_d x_dn + k_e x_e) / (k_d + k_e),
    F_ss,n = -k_e (x_ss,n - x_e) = -(k_d k_e / (k_d + k_e)) (x_dn - x_e),                 (6)

the two springs in series; contact holds iff side (x_dn - x_e) > 0 (the reference is inside the
wall). Along the tangent F = 0 and x_ss,t = x_dt. Without contact, x_ss = p_d.

**Contact dynamics.** In contact, along the normal, (1) with (5) is m_d edd + d_d ed + (k_d + k_e) y = 0
for y = p_n - x_ss,n: natural frequency w_n = sqrt((k_d + k_e)/m_d), damping ratio

    zeta = d_d / (2 sqrt(m_d (k_d + k_e))),   critically damped for d_d = 2 sqrt(m_d (k_d + k_e)),   (7)

when the double root of m_d s^2 + d_d s + (k_d + k_e) is s = -w_n, and from rest
y(t) = y(0)(1 + w_n t) e^{-w_n t}, with no overshoot (``contact_response``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from helpers.robots import checks

AXES = ("x0", "y0")


def _square(A, n: int, name: str) -> np.ndarray:
    return checks.finite_array(A, name, (n, n))


def positive_definite(A, n: int, name: str) -> np.ndarray:
    A = _square(A, n, name)
    if not np.allclose(A, A.T, rtol=1e-12, atol=1e-12) or np.linalg.eigvalsh(0.5 * (A + A.T)).min() <= 0:
        raise ValueError(f"{name} must be symmetric positive definite, got {A.tolist()}")
    return A


def _nonsingular(J, name: str = "J") -> np.ndarray:
    J = checks.finite_array(J, name)
    if J.ndim != 2 or J.shape[0] != J.shape[1]:
        raise ValueError(f"{name} must be a square matrix, got shape {J.shape}")
    if np.linalg.cond(J) > 1e12:
        raise ValueError(f"{name} is singular (condition number {np.linalg.cond(J):.1e}): "
                         "the Cartesian impedance law needs J^{-1}")
    return J


def cartesian_inertia(M, J) -> np.ndarray:
    """Lambda(q) = (J M^{-1} J^T)^{-1}, eq. (3)."""
    J = _nonsingular(J)
    M = positive_definite(M, J.shape[1], "M")
    Lambda = np.linalg.inv(J @ np.linalg.solve(M, J.T))
    return 0.5 * (Lambda + Lambda.T)


@dataclass(frozen=True)
class RobotState:
    """What a law needs at one instant: M(q), c(q, qd), g(q), J(q), Jdot qd, and the error e = p - p_d, ed."""

    M: np.ndarray
    c: np.ndarray
    g: np.ndarray
    J: np.ndarray
    Jdot_qd: np.ndarray
    e: np.ndarray
    ed: np.ndarray
    pdd_d: np.ndarray | None = None

    def __post_init__(self):
        J = _nonsingular(self.J)
        n = J.shape[0]
        object.__setattr__(self, "J", J)
        object.__setattr__(self, "M", positive_definite(self.M, n, "M"))
        for name in ("c", "g", "Jdot_qd", "e", "ed"):
            object.__setattr__(self, name, checks.finite_vector(getattr(self, name), n, name))
        pdd_d = np.zeros(n) if self.pdd_d is None else checks.finite_vector(self.pdd_d, n, "pdd_d")
        object.__setattr__(self, "pdd_d", pdd_d)


def tau_force(M, c, g, J, Jdot_qd, e, ed, pdd_d, F, M_d, D_d, K_d) -> np.ndarray:
    """Eq. (2) on arrays, unchecked (the inner loop of a simulation; ``torque_with_force`` checks)."""
    a = pdd_d - Jdot_qd + np.linalg.solve(M_d, F - D_d @ ed - K_d @ e)
    return M @ np.linalg.solve(J, a) + c + g - J.T @ F


def tau_no_force(M, c, g, J, Jdot_qd, e, ed, pdd_d, D_d, K_d) -> np.ndarray:
    """Eq. (4) on arrays, unchecked (``torque_without_force`` checks)."""
    return M @ np.linalg.solve(J, pdd_d - Jdot_qd) + c + g - J.T @ (K_d @ e + D_d @ ed)


def torque_with_force(s: RobotState, F, M_d, D_d, K_d) -> np.ndarray:
    """Eq. (2): tau = M J^{-1}(pdd_d - Jdot qd + M_d^{-1}(F - D_d ed - K_d e)) + c + g - J^T F."""
    n = s.J.shape[0]
    F = checks.finite_vector(F, n, "F")
    M_d = positive_definite(M_d, n, "M_d")
    D_d, K_d = positive_definite(D_d, n, "D_d"), positive_definite(K_d, n, "K_d")
    return tau_force(s.M, s.c, s.g, s.J, s.Jdot_qd, s.e, s.ed, s.pdd_d, F, M_d, D_d, K_d)


def torque_without_force(s: RobotState, D_d, K_d) -> np.ndarray:
    """Eq. (4), M_d = Lambda(q): tau = M J^{-1}(pdd_d - Jdot qd) + c + g - J^T(K_d e + D_d ed)."""
    n = s.J.shape[0]
    D_d, K_d = positive_definite(D_d, n, "D_d"), positive_definite(K_d, n, "K_d")
    return tau_no_force(s.M, s.c, s.g, s.J, s.Jdot_qd, s.e, s.ed, s.pdd_d, D_d, K_d)


def simple_torque(s: RobotState, D_d, K_d) -> np.ndarray:
    """The regulation law with only gravity compensated: tau = g - J^T(K_d e + D_d ed) (not eq. (1) in closed loop)."""
    n = s.J.shape[0]
    D_d, K_d = positive_definite(D_d, n, "D_d"), positive_definite(K_d, n, "K_d")
    return s.g - s.J.T @ (K_d @ s.e + D_d @ s.ed)


@dataclass(frozen=True)
class Wall:
    """The elastic wall of eq. (5): the half-plane side (p_axis - position) > 0, stiffness k_e [N/m]."""

    axis: int            # 0: normal along x0, 1: along y0
    side: int            # +1: the wall is where p_axis > position; -1: where p_axis < position
    position: float      # x_e [m]
    stiffness: float     # k_e [N/m]

    def __post_init__(self):
        if self.axis not in (0, 1):
            raise ValueError(f"axis must be 0 (x0) or 1 (y0), got {self.axis!r}")
        if self.side not in (1, -1):
            raise ValueError(f"side must be +1 or -1, got {self.side!r}")
        object.__setattr__(self, "position", checks.finite_number(self.position, "position"))
        object.__setattr__(self, "stiffness", checks.positive(self.stiffness, "stiffness (k_e)"))

    @property
    def tangent(self) -> int:
        return 1 - self.axis

    def penetration(self, p) -> float:
        """delta = side (p_axis - x_e): > 0 inside the wall."""
        return self.side * (checks.finite_vector(p, 2, "p")[self.axis] - self.position)

    def force(self, p) -> np.ndarray:
        """Eq. (5): the force the wall exerts on the end effector at p [N]."""
        p = checks.finite_vector(p, 2, "p")
        return self.force_unchecked(p)

    def force_unchecked(self, p) -> np.ndarray:
        F = np.zeros(2)
        F[self.axis] = -self.stiffness * max(self.side * (p[self.axis] - self.position), 0.0) * self.side
        return F


def _diagonal(K, name: str) -> np.ndarray:
    K = positive_definite(K, 2, name)
    if abs(K[0, 1]) > 1e-12:
        raise ValueError(f"{name} must be diagonal in the base axes, got {K.tolist()}")
    return np.diag(K).copy()


def steady_state(p_d, K_d, wall: Wall) -> tuple[np.ndarray, np.ndarray]:
    """Eq. (6): the rest position x_ss and the wall's force F_ss there, for a constant reference p_d."""
    p_d = checks.finite_vector(p_d, 2, "p_d")
    k = _diagonal(K_d, "K_d")
    x, F = p_d.copy(), np.zeros(2)
    n = wall.axis
    if wall.penetration(p_d) > 0:
        k_d, k_e = k[n], wall.stiffness
        x[n] = (k_d * p_d[n] + k_e * wall.position) / (k_d + k_e)
        F[n] = -k_e * (x[n] - wall.position)
    return x, F


def contact_stiffness(k_d: float, k_e: float) -> float:
    """The stiffness of the contact loop along the normal: k_d + k_e (the two springs side by side on the mass)."""
    return checks.positive(k_d, "k_d") + checks.positive(k_e, "k_e")


def damping_ratio(m_d: float, d_d: float, k_d: float, k_e: float) -> float:
    """Eq. (7): zeta = d_d / (2 sqrt(m_d (k_d + k_e)))."""
    m_d, d_d = checks.positive(m_d, "m_d"), checks.nonnegative(d_d, "d_d")
    return d_d / (2.0 * math.sqrt(m_d * contact_stiffness(k_d, k_e)))


def critical_damping(m_d: float, k_d: float, k_e: float) -> float:
    """Eq. (7): d_d = 2 sqrt(m_d (k_d + k_e))."""
    return 2.0 * math.sqrt(checks.positive(m_d, "m_d") * contact_stiffness(k_d, k_e))


def natural_frequency(m_d: float, k_d: float, k_e: float) -> float:
    """w_n = sqrt((k_d + k_e)/m_d) [rad/s]."""
    return math.sqrt(contact_stiffness(k_d, k_e) / checks.positive(m_d, "m_d"))


def contact_response(t, y0: float, m_d: float, d_d: float, k_d: float, k_e: float) -> np.ndarray:
    """y(t) of m_d ydd + d_d yd + (k_d + k_e) y = 0 from rest at y(0) = y0 (the normal coordinate minus x_ss,n):

        y = y0 e^{-sigma t} (cosh(mu t) + sigma sinh(mu t)/mu),   sigma = zeta w_n,  mu^2 = w_n^2 (zeta^2 - 1),

    read as cos/sin for mu^2 < 0 and as y0 (1 + w_n t) e^{-w_n t} at mu = 0.
    """
    t = checks.finite_array(t, "t")
    y0 = checks.finite_number(y0, "y0")
    w = natural_frequency(m_d, k_d, k_e)
    zeta = damping_ratio(m_d, d_d, k_d, k_e)
    sigma, mu2 = zeta * w, w * w * (zeta * zeta - 1.0)
    if mu2 >= 0:
        mu = math.sqrt(mu2)
        # sinh(mu t)/mu without 0/0: t at mu = 0
        ratio = np.sinh(mu * t) / mu if mu > 0 else t
        shape = np.cosh(mu * t) + sigma * ratio
        # for zeta >> 1 split into the two exponentials to avoid overflow of cosh
        return y0 * np.exp(-sigma * t) * shape if mu * float(np.max(t, initial=0.0)) < 600 else y0 * (
            0.5 * (1 + sigma / mu) * np.exp((mu - sigma) * t) + 0.5 * (1 - sigma / mu) * np.exp(-(mu + sigma) * t))
    omega = math.sqrt(-mu2)
    return y0 * np.exp(-sigma * t) * (np.cos(omega * t) + sigma * np.sin(omega * t) / omega)


# ---------------------------------------------------------------------------------------------------
# The derivation, symbolic (sympy; for the worked notebook and the tests, never in a slider callback)
# ---------------------------------------------------------------------------------------------------
def symbolic_closed_loops():
    """Substitute laws (2) and (4) into the model of a generic 2-joint robot (symbolic M, c, g, J, Jdot qd,
    F, gains) and return, per law, the closed loop's left-hand side minus F (each entry simplifies to 0):

        with force:     M_d (pdd - pdd_d) + D_d ed + K_d e - F,
        without force:  Lambda (pdd - pdd_d) + D_d ed + K_d e - F,   Lambda = J^{-T} M J^{-1},

    where pdd = J qdd + Jdot qd and qdd = M^{-1}(tau + J^T F - c - g). Also the symbols used."""
    import sympy as sp

    def mat(name, symmetric=False):
        return sp.Matrix(2, 2, lambda i, j: sp.Symbol(f"{name}{min(i, j) + 1}{max(i, j) + 1}" if symmetric
                                                      else f"{name}{i + 1}{j + 1}"))

    def vec(name):
        return sp.Matrix(sp.symbols(f"{name}1 {name}2"))

    M, J, M_d, D_d, K_d = mat("M", True), mat("J"), mat("Md", True), mat("Dd", True), mat("Kd", True)
    c, g, h, F, e, ed, pdd_d = (vec(n) for n in ("c", "g", "h", "F", "e", "ed", "a_d"))  # h = Jdot qd
    Jinv = J.inv()
    tau_f = M * Jinv * (pdd_d - h + M_d.inv() * (F - D_d * ed - K_d * e)) + c + g - J.T * F
    Lambda = Jinv.T * M * Jinv
    tau_n = M * Jinv * (pdd_d - h) + c + g - J.T * (K_d * e + D_d * ed)
    out = {}
    for name, tau, inertia in (("with force", tau_f, M_d), ("without force", tau_n, Lambda)):
        qdd = M.inv() * (tau + J.T * F - c - g)
        pdd = J * qdd + h
        out[name] = (inertia * (pdd - pdd_d) + D_d * ed + K_d * e - F).applyfunc(sp.simplify)
    return out, {"M": M, "J": J, "tau_force": tau_f, "tau_no_force": tau_n, "Lambda": Lambda}


def symbolic_contact():
    """Along the normal, in contact: the rest position and force from k_d (x - x_d) = -k_e (x - x_e), and the
    critical damping from a zero discriminant of m_d s^2 + d_d s + (k_d + k_e) (sympy ``solve``)."""
    import sympy as sp

    x, x_d, x_e, s = sp.symbols("x x_d x_e s", real=True)
    m_d, d_d, k_d, k_e = sp.symbols("m_d d_d k_d k_e", positive=True)
    x_ss = sp.solve(sp.Eq(k_d * (x - x_d), -k_e * (x - x_e)), x)[0]
    F_ss = sp.factor(-k_e * (x_ss - x_e))
    poly = m_d * s**2 + d_d * s + k_d + k_e
    d_crit = [r for r in sp.solve(sp.discriminant(poly, s), d_d) if r.is_positive][0]
    root = sp.solve(poly.subs(d_d, d_crit), s)
    return {"x_ss": sp.simplify(x_ss), "F_ss": F_ss, "characteristic polynomial": poly, "d_crit": d_crit,
            "double root": root, "symbols": (x, x_d, x_e, m_d, d_d, k_d, k_e, s)}
