"""Closed-loop simulation of the Slotine-Li adaptive law (``control.adaptive``) and persistent excitation.

**Reference.** Per joint i, a constant plus a sum of sinusoids (``Reference``),

    q_d,i(t) = c_i + sum_k A_ik sin(w_k t),   qd_d,i = sum_k A_ik w_k cos(w_k t),
    qdd_d,i = -sum_k A_ik w_k^2 sin(w_k t);                                             (6)

a set point is the case A = 0 (``set_point``).

**Simulation.** The state x = (q, qd, a_hat, D) with D the dissipated energy, integrated by
``scipy.integrate.solve_ivp`` (LSODA by default, see ``simulate``):

    qdd       = M(q)^{-1} (tau - C(q, qd) qd - g(q) - F_v qd),   tau of (3)  (the plant (0): the
                robot's model M, C, g, F_v with the true parameters, not the regressor),
    a_hat_dot = Gamma Y^T s                                       (4),
    Ddot      = s^T (K_D + F_v) s.                                                      (7)

Along the run, V(t) of (5) must not increase, and by (5) and (7) V(t) + D(t) = V(0) exactly
(``check_run`` measures both, and the tracking error at the end).

**Excitation.** a_hat -> a needs persistent excitation: with Y_d(t) = Y(q_d, qd_d, qd_d, qdd_d),
the regressor along the desired trajectory (where qd_r = qd_d, qdd_r = qdd_d once e = 0),

    W = integral_{t0}^{t0+T} Y_d^T Y_d dt   (p x p, positive semidefinite),             (8)

and the reference is exciting over the window when lambda_min(W) > 0 (``excitation``: W by the
composite Simpson rule on a grid, its eigenvalues and lambda_min(W) / T). A set point gives
Y_d = Y(q_d, 0, 0, 0), the gravity columns alone: rank W <= n < p, lambda_min(W) = 0, and a_hat
stops wherever Y_d (a_hat - a) = 0 (the gravity torque at q_d is learned, not a).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import simpson, solve_ivp

from helpers.control.adaptive import adaptive_torque, gain_matrix, model, update_law
from helpers.robots import checks


@dataclass(frozen=True)
class Reference:
    """(6): q_d(t) = offset + amplitudes @ sin(omegas t); ``offset`` (n), ``amplitudes`` (n x K), ``omegas`` (K)."""

    offset: np.ndarray
    amplitudes: np.ndarray
    omegas: np.ndarray

    def __post_init__(self):
        offset = checks.finite_vector(self.offset, None, "offset")
        n = offset.size
        omegas = checks.finite_vector(self.omegas, None, "omegas")
        if omegas.size and (omegas <= 0).any():
            raise ValueError(f"omegas must be > 0, got {omegas}")
        A = checks.finite_array(self.amplitudes, "amplitudes").reshape(n, omegas.size) \
            if np.size(self.amplitudes) == n * omegas.size else None
        if A is None:
            raise ValueError(f"amplitudes must be {n} x {omegas.size}, got shape {np.shape(self.amplitudes)}")
        object.__setattr__(self, "offset", offset)
        object.__setattr__(self, "omegas", omegas)
        object.__setattr__(self, "amplitudes", A)

    @property
    def n(self) -> int:
        return self.offset.size

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q_d, qd_d, qdd_d) at time t, eq. (6)."""
        wt = self.omegas * t
        sin, cos = np.sin(wt), np.cos(wt)
        A = self.amplitudes
        return self.offset + A @ sin, A @ (self.omegas * cos), -(A @ (self.omegas**2 * sin))


def set_point(q_d) -> Reference:
    """A constant reference q_d (no sinusoids)."""
    q_d = checks.finite_vector(q_d, None, "q_d")
    return Reference(q_d, np.zeros((q_d.size, 0)), np.zeros(0))


def sinusoids(offset, amplitudes, omegas) -> Reference:
    """The reference (6) (the same as ``Reference(...)``)."""
    return Reference(offset, amplitudes, omegas)


def _reference(reference, n: int) -> Reference:
    if not isinstance(reference, Reference):
        raise ValueError(f"reference must be a Reference (sinusoids or set_point), got {reference!r}")
    if reference.n != n:
        raise ValueError(f"reference: {n} joints but a reference of {reference.n}")
    return reference


# -------------------------------------------------------------------------------------------------
# Persistent excitation (8)
# -------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Excitation:
    """(8): W, its eigenvalues (ascending), lambda_min(W), lambda_min(W) / T and the numeric rank of W."""

    W: np.ndarray
    eigenvalues: np.ndarray
    lambda_min: float
    lambda_min_rate: float
    rank: int

    def exciting(self, rtol: float = 1e-6) -> bool:
        """lambda_min(W) > rtol * lambda_max(W): every direction of a is excited over the window."""
        return bool(self.eigenvalues[0] > rtol * max(self.eigenvalues[-1], np.finfo(float).tiny))


def excitation(kind: str, reference: Reference, T: float, t0: float = 0.0, samples: int = 401) -> Excitation:
    """(8) on the desired trajectory of ``reference`` over [t0, t0 + T], by Simpson's rule on
    ``samples`` points (odd, >= 5)."""
    mo = model(kind)
    reference = _reference(reference, mo.n)
    T = checks.positive(T, "T")
    t0 = checks.finite_number(t0, "t0")
    samples = checks.count(samples, "samples", 5)
    t = np.linspace(t0, t0 + T, samples)
    products = np.empty((samples, mo.p, mo.p))
    for k, tk in enumerate(t):
        q_d, qd_d, qdd_d = reference.at(tk)
        Y = mo.Y_unchecked(q_d, qd_d, qd_d, qdd_d)
        products[k] = Y.T @ Y
    W = simpson(products, x=t, axis=0)
    W = 0.5 * (W + W.T)
    eig = np.linalg.eigvalsh(W)
    scale = max(eig[-1], np.finfo(float).tiny)
    rank = int(np.sum(eig > 1e-9 * scale))
    lam = float(max(eig[0], 0.0)) if eig[0] > 1e-12 * scale else 0.0
    return Excitation(W, eig, lam, lam / T, rank)


# -------------------------------------------------------------------------------------------------
# The closed loop (0), (3), (4), (7)
# -------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class AdaptiveRun:
    """Histories at the sampled instants ``t`` (N): q, qd, q_d, e (N x n), a_hat (N x p), s, tau (N x n),
    V (5) and D (7) (N), and the true coefficients a (p)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    q_d: np.ndarray
    e: np.ndarray
    s: np.ndarray
    a_hat: np.ndarray
    tau: np.ndarray
    V: np.ndarray
    D: np.ndarray
    a: np.ndarray


def simulate(kind: str, values: dict, reference: Reference, q0, qd0, a_hat0, Lambda, K_D, Gamma, t_final: float,
             samples: int = 201, rtol: float = 1e-8, atol: float = 1e-10, method: str = "LSODA",
             bound: float = 1e6, max_evaluations: int = 200_000) -> AdaptiveRun:
    """The closed loop of the module docstring from (q0, qd0, a_hat0), sampled at ``samples`` instants
    of [0, t_final]. ``values``: the physical parameters {name: number} (``adaptive.PARAMETERS``).

    ``method``: of ``solve_ivp``. LSODA by default: the adaptation (4) couples s and a_hat through
    Gamma Y^T Y / M, a fast mode (tens to hundreds of rad/s) that makes explicit Runge-Kutta methods
    take steps far shorter than the reference needs; LSODA switches to BDF there.

    A run whose state leaves |x_i| <= ``bound`` or that needs more than ``max_evaluations`` of the
    right-hand side raises ``RuntimeError`` (a diverging loop, e.g. a flipped update law)."""
    mo = model(kind)
    n, p = mo.n, mo.p
    reference = _reference(reference, n)
    M_of, C_of, g_of, F = mo.terms(values)
    a = mo.a_num(values)
    q0, qd0 = checks.finite_vector(q0, n, "q0"), checks.finite_vector(qd0, n, "qd0")
    a_hat0 = checks.finite_vector(a_hat0, p, "a_hat0")
    Lam, K, Gam = gain_matrix(Lambda, n, "Lambda"), gain_matrix(K_D, n, "K_D"), gain_matrix(Gamma, p, "Gamma")
    t_final = checks.positive(t_final, "t_final")
    samples = checks.count(samples, "samples", 2)
    Y_of = mo.Y_unchecked
    bound = checks.positive(bound, "bound")
    max_evaluations = checks.count(max_evaluations, "max_evaluations")
    evaluations = [0]

    def loop(t, x):
        q, qd, a_hat = x[:n], x[n:2 * n], x[2 * n:2 * n + p]
        q_d, qd_d, qdd_d = reference.at(t)
        e, ed = q_d - q, qd_d - qd
        qd_r = qd_d + Lam @ e
        s = qd_r - qd
        Y = Y_of(q, qd, qd_r, qdd_d + Lam @ ed)
        tau = adaptive_torque(Y, a_hat, K, s)
        return q, qd, a_hat, e, s, tau, update_law(Y, s, Gam)

    def rhs(t, x):
        evaluations[0] += 1
        if evaluations[0] > max_evaluations:
            raise _Diverged(f"more than {max_evaluations} evaluations of the right-hand side (at t = {t:.4g})")
        q, qd, _a_hat, _e, s, tau, a_hat_dot = loop(t, x)
        qdd = _solve(M_of(q), tau - C_of(q, qd) @ qd - g_of(q) - F @ qd)
        return np.concatenate([qd, qdd, a_hat_dot, [s @ (K + F) @ s]])

    times = np.linspace(0.0, t_final, samples)
    x0 = np.concatenate([q0, qd0, a_hat0, [0.0]])
    def escape(_t, x):
        return bound - np.max(np.abs(x))
    escape.terminal = True

    try:
        sol = solve_ivp(rhs, (0.0, t_final), x0, method=method, t_eval=times, rtol=rtol, atol=atol, events=escape)
    except _Diverged as error:
        raise RuntimeError(f"the adaptive simulation diverged: {error}") from None
    if sol.status == 1:
        raise RuntimeError(f"the adaptive simulation diverged: |x| reached {bound:g} at t = {sol.t_events[0][0]:.4g}")
    if not sol.success:
        raise RuntimeError(f"the adaptive simulation failed: {sol.message}")
    rows = [loop(tk, xk) for tk, xk in zip(sol.t, sol.y.T)]
    q, qd, a_hat, e, s, tau = (np.array([r[i] for r in rows]) for i in range(6))
    Gam_inv = np.linalg.inv(Gam)
    V = np.array([0.5 * sk @ M_of(qk) @ sk + 0.5 * (ak - a) @ Gam_inv @ (ak - a) for qk, sk, ak in zip(q, s, a_hat)])
    q_d = np.array([reference.at(tk)[0] for tk in sol.t])
    return AdaptiveRun(sol.t, q, qd, q_d, e, s, a_hat, tau, V, sol.y[-1].copy(), a)


class _Diverged(Exception):
    pass


def _solve(M: np.ndarray, b: np.ndarray) -> np.ndarray:
    """M^{-1} b: by hand for n = 1, 2 (Cramer's rule, M positive definite), else LAPACK."""
    if M.shape == (1, 1):
        return b / M[0, 0]
    if M.shape == (2, 2):
        det = M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]
        return np.array([M[1, 1] * b[0] - M[0, 1] * b[1], M[0, 0] * b[1] - M[1, 0] * b[0]]) / det
    return np.linalg.solve(M, b)


@dataclass(frozen=True)
class RunCheck:
    """What a run measures: the largest increase of V between samples (relative to V(0)), the largest
    |V(t) + D(t) - V(0)| / V(0) (the balance of (5), (7)), max |e| over the last ``tail`` of the run and
    at t = 0, and |a_hat - a| at the start and at the end."""

    V_increase: float
    V_balance: float
    e_final: float
    e_initial: float
    a_error_initial: float
    a_error_final: float


def check_run(run: AdaptiveRun, tail: float = 0.1) -> RunCheck:
    """The measures of ``RunCheck`` on a run (``tail``: the final fraction of the samples, in (0, 1])."""
    tail = checks.positive(tail, "tail")
    if tail > 1:
        raise ValueError(f"tail must be <= 1, got {tail}")
    V0 = max(float(run.V[0]), np.finfo(float).tiny)
    k = max(1, int(round(tail * run.t.size)))
    return RunCheck(
        V_increase=float(max(np.max(np.diff(run.V)), 0.0) / V0),
        V_balance=float(np.max(np.abs(run.V + run.D - run.V[0])) / V0),
        e_final=float(np.max(np.abs(run.e[-k:]))),
        e_initial=float(np.max(np.abs(run.e[0]))),
        a_error_initial=float(np.linalg.norm(run.a_hat[0] - run.a)),
        a_error_final=float(np.linalg.norm(run.a_hat[-1] - run.a)),
    )
