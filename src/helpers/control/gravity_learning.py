"""Regulation under gravity: PD with constant gravity compensation, PD without it, and the iterative
learning of gravity (De Luca and Panzieri), on a planar nR arm in a vertical plane (n = 1: a pendulum).

**The arm.** Link i has length l_i, mass m_i, its centre of mass on the link axis at distance d_i from
joint i, inertia I_i about the CoM (normal to the plane); gravity g0 along -y_0. q_1 is measured from
x_0, q_i (i > 1) from link i - 1, and sigma_k = q_1 + ... + q_k is the absolute angle of link k. The
potential energy and the gravity vector are

    U(q)   = g0 sum_k c_k sin sigma_k,      c_k = m_k d_k + l_k (m_{k+1} + ... + m_n),          (1)
    g_j(q) = dU/dq_j = g0 sum_{k >= j} c_k cos sigma_k,                                          (2)
    dg_j/dq_i = -g0 sum_{k >= max(i, j)} c_k sin sigma_k        (symmetric: dg/dq = d^2U/dq^2).   (3)

For the pendulum g(q) = m g0 d cos q and dg/dq = -m g0 d sin q.

**The bound alpha.** Here ||.|| is the Euclidean norm of vectors and the induced 2-norm (largest
singular value) of matrices, as for ex3 (``practice.families.elastic.gravity_bound``):

    alpha = max_q ||dg/dq(q)||_2 = ||B||_2,     B_ij = g0 sum_{k >= max(i, j)} c_k,              (4)

attained at the upright pose q = (pi/2, 0, ..., 0): every entry of (3) is bounded in absolute value by
the entry of B (all sines 1), where dg/dq = -B; and the 2-norm grows with the absolute values of the
entries (Perron-Frobenius). Pendulum: alpha = m g0 d. 2R: alpha = g0 (c_1 + 2 c_2 + sqrt(c_1^2 + 4 c_2^2))/2.
A valid but conservative bound is the largest row sum ||B||_inf = g0 sum_k k c_k >= ||B||_2 (B is
symmetric), for the 2R g0 (m_1 d_1 + m_2 l_1 + 2 m_2 d_2) (``gravity_bound_row_sum``). By the mean-value
inequality ||g(a) - g(b)|| <= alpha ||a - b|| for all a, b.                                     (5)

**PD with constant gravity compensation** at the set point (K_P, K_D symmetric positive definite):

    tau = K_P (q_d - q) - K_D qdot + g(q_d).                                                     (6)

Its equilibria (qdot = 0) solve

    K_P (q_d - q) + g(q_d) - g(q) = 0.                                                           (7)

q = q_d always does. It is the only one, and globally asymptotically stable, when

    lambda_min(K_P) > alpha                                                                      (8)

(with e = q - q_d, (7) and (5) give lambda_min(K_P) ||e|| <= ||K_P e|| = ||g(q_d) - g(q)|| <= alpha ||e||).
Below the bound other equilibria may exist (a pendulum with q_d = pi/2 and k < m g0 d has three).

**PD without gravity compensation.** tau = K_P (q_d - q) - K_D qdot                              (9)
rests at q_bar with

    K_P (q_d - q_bar) = g(q_bar),      steady error e_bar = q_d - q_bar (zero only if g(q_d) = 0).   (10)

**Rest points of a PD with a constant input u** (all three cases): with a position gain K,

    K (q_d - q) + u = g(q).                                                                      (11)

Every solution lies in the box |q_j - q_dj| <= (|u_j| + gbar_j) / K_jj (K diagonal; gbar_j = g0
sum_{k >= j} c_k >= |g_j(q)|), or in the ball ||q - q_d|| <= || |u| + gbar || / lambda_min(K) (any K) (12),
which ``rest_points`` covers with a grid of starts for ``scipy.optimize.root``. A rest point is stable
(a strict minimum of the potential 1/2 (q - q_d)^T K (q - q_d) - u^T q + U(q)) when
K + dg/dq(q) is positive definite, unstable when it has a negative eigenvalue.                  (13)
It is unique for every u when lambda_min(K) > alpha (as for (8)).

**Iterative learning of gravity** (the course's scheme). Iteration i = 1, 2, ... starts at rest at
q_{i-1} (q_0: the initial configuration) and applies

    tau = gamma K_P (q_d - q) - K_D qdot + u_{i-1},     gamma > 0, u_0 = 0 by default,           (14)

with the constant compensation u_{i-1}; the robot settles at q_i:

    gamma K_P (q_d - q_i) + u_{i-1} = g(q_i).                                                    (15)

The update, for the next iteration, needs no model (left) and equals gravity at the rest point (right):

    u_i = gamma K_P (q_d - q_i) + u_{i-1}  ( = g(q_i) ).                                         (16)

The course's theorem: (a) lambda_min(K_P) > alpha and (b) gamma >= 2 give q_i -> q_d and u_i -> g(q_d)
from any q_0, u_0.                                                                               (17)
Proof: for i >= 2, (15) and (16) give gamma K_P (q_d - q_i) = g(q_i) - g(q_{i-1}), so by (5)

    gamma lambda_min(K_P) ||q_i - q_d|| <= alpha ||q_i - q_{i-1}||    (an a posteriori bound)     (18)
                                        <= alpha (||q_i - q_d|| + ||q_{i-1} - q_d||),

    ||q_i - q_d|| <= rho ||q_{i-1} - q_d||,      rho = alpha / (gamma lambda_min(K_P) - alpha),  (19)

a contraction when rho < 1, i.e.

    gamma lambda_min(K_P) > 2 alpha,                                                             (20)

which (a) and (b) imply. The factor is rho, not alpha / (gamma lambda_min(K_P)): the triangle
inequality costs the "- alpha", and it is sharp (g(q) = g(q_d) - alpha (q - q_d) in one joint gives
q_i - q_d = -rho (q_{i-1} - q_d) exactly; a pendulum near q_d = pi/2 is that case). Also

    ||u_i - g(q_d)|| = ||g(q_i) - g(q_d)|| <= alpha ||q_i - q_d||.                              (21)

A limit (q*, u*) of the iterates has u* = g(q*) by (16), and (15) then gives gamma K_P (q_d - q*) = 0:

    q_inf = q_d,      u_inf = g(q_d).                                                            (22)

The numbers are closed forms (1)-(4) and ``scipy.optimize.root`` on (7), (10), (11), (15), with the
analytic Jacobian -K - dg/dq; the checks by simulation (Pinocchio's dynamics, ``solve_ivp``) are in
``gravity_learning_sim``. The ``mistake_*`` functions compute the typical wrong answers.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import root

from helpers.robots import checks

#: A rest point's residual ||K (q_d - q) + u - g(q)|| must be below RESIDUAL_TOL * (1 + scale of the torques).
RESIDUAL_TOL = 1e-10
#: Two rest points closer than this [rad] are the same.
SAME_POINT_TOL = 1e-6
#: Grid of starts for ``rest_points``: at most this many per joint (n = 1, 2, 3), spacing at most GRID_SPACING [rad].
GRID_MAX = {1: 201, 2: 41, 3: 15}
GRID_SPACING = 0.3
#: Iterations of the learning scheme that a solve may ask.
MAX_ITERATIONS = 50


# ---------------------------------------------------------------------------------------------------
# The arm: data, gravity, bound
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Arm:
    """A planar nR arm in a vertical plane (module docstring), SI units: l, d, m, I per link, g0 > 0."""

    l: tuple[float, ...]
    d: tuple[float, ...]
    m: tuple[float, ...]
    I: tuple[float, ...]
    g0: float = 9.81

    def __post_init__(self):
        n = len(np.ravel(self.m))
        if n < 1:
            raise ValueError("m: the arm needs at least one link")
        object.__setattr__(self, "m", tuple(checks.positive_vector(np.ravel(self.m), n, "m")))
        object.__setattr__(self, "l", tuple(checks.positive_vector(np.ravel(self.l), n, "l")))
        object.__setattr__(self, "d", tuple(checks.positive_vector(np.ravel(self.d), n, "d")))
        I = checks.finite_vector(np.ravel(self.I), n, "I")
        if (I < 0).any():
            raise ValueError(f"I must be >= 0 in every entry, got {I}")
        object.__setattr__(self, "I", tuple(I))
        object.__setattr__(self, "g0", checks.positive(self.g0, "g0"))

    @property
    def n(self) -> int:
        return len(self.m)

    @classmethod
    def pendulum(cls, m: float, d: float, I: float = 0.0, g0: float = 9.81, l: float | None = None) -> "Arm":
        """One link: mass m, CoM at distance d from the joint, inertia I about the CoM (l = d by default)."""
        return cls((d if l is None else l,), (d,), (m,), (I,), g0)


def gravity_coefficients(arm: Arm) -> np.ndarray:
    """c_k = m_k d_k + l_k (m_{k+1} + ... + m_n) of (1) [kg m]."""
    m, l, d = (np.array(x) for x in (arm.m, arm.l, arm.d))
    outer = np.concatenate([np.cumsum(m[::-1])[::-1][1:], [0.0]])  # m_{k+1} + ... + m_n
    return m * d + l * outer


def _q(arm: Arm, q, name: str = "q") -> np.ndarray:
    return checks.finite_vector(q, arm.n, name)


def gravity(arm: Arm, q) -> np.ndarray:
    """g(q) of (2) [N m]."""
    sigma = np.cumsum(_q(arm, q))
    terms = arm.g0 * gravity_coefficients(arm) * np.cos(sigma)
    return np.cumsum(terms[::-1])[::-1]


def gravity_jacobian(arm: Arm, q) -> np.ndarray:
    """dg/dq(q) of (3), n x n symmetric [N m/rad]."""
    sigma = np.cumsum(_q(arm, q))
    tail = np.cumsum((arm.g0 * gravity_coefficients(arm) * np.sin(sigma))[::-1])[::-1]  # sum_{k >= j}
    idx = np.arange(arm.n)
    return -tail[np.maximum.outer(idx, idx)]


def gravity_bound_matrix(arm: Arm) -> np.ndarray:
    """B of (4): B_ij = g0 sum_{k >= max(i, j)} c_k, = -dg/dq at the upright pose (pi/2, 0, ..., 0)."""
    tail = np.cumsum((arm.g0 * gravity_coefficients(arm))[::-1])[::-1]
    idx = np.arange(arm.n)
    return tail[np.maximum.outer(idx, idx)]


def gravity_bound(arm: Arm) -> float:
    """alpha = max_q ||dg/dq(q)||_2 = ||B||_2 of (4) (largest eigenvalue of B, which is positive semidefinite)."""
    return float(np.linalg.eigvalsh(gravity_bound_matrix(arm))[-1])


def gravity_bound_row_sum(arm: Arm) -> float:
    """||B||_inf = g0 sum_k k c_k: the largest row sum of B, a valid but conservative bound >= alpha (4)."""
    return float(np.abs(gravity_bound_matrix(arm)).sum(axis=1).max())


def gravity_max(arm: Arm) -> np.ndarray:
    """gbar_j = g0 sum_{k >= j} c_k >= |g_j(q)| for every q (12)."""
    return np.cumsum((arm.g0 * gravity_coefficients(arm))[::-1])[::-1]


# ---------------------------------------------------------------------------------------------------
# Gains
# ---------------------------------------------------------------------------------------------------
def gain_matrix(K, n: int, name: str = "K_P") -> np.ndarray:
    """A symmetric positive definite n x n gain from a scalar (K I), a vector (its diagonal) or a matrix."""
    a = np.asarray(K, dtype=float) if not isinstance(K, (bool, np.bool_)) else None
    if a is None or a.ndim == 0:
        return np.diag(checks.positive_vector(checks.finite_number(K, name), n, name))
    if a.ndim == 1:
        return np.diag(checks.positive_vector(a, n, name))
    A = checks.finite_array(a, name, (n, n))
    if not np.allclose(A, A.T, rtol=1e-12, atol=1e-12):
        raise ValueError(f"{name} must be symmetric, got {A.tolist()}")
    if np.linalg.eigvalsh(A)[0] <= 0:
        raise ValueError(f"{name} must be positive definite, got {A.tolist()}")
    return 0.5 * (A + A.T)


def lambda_min(K) -> float:
    """The smallest eigenvalue of a symmetric gain matrix."""
    return float(np.linalg.eigvalsh(np.asarray(K, dtype=float))[0])


def _gamma(gamma) -> float:
    return checks.positive(gamma, "gamma")


# ---------------------------------------------------------------------------------------------------
# Rest points of (11)
# ---------------------------------------------------------------------------------------------------
def rest_residual(arm: Arm, K, q_d, u, q) -> np.ndarray:
    """K (q_d - q) + u - g(q): the left side minus the right side of (11)."""
    return K @ (q_d - q) + u - gravity(arm, q)


def _tolerance(arm: Arm, K, u) -> float:
    return RESIDUAL_TOL * (1.0 + float(np.abs(K).max()) + float(np.abs(u).max()) + float(gravity_max(arm)[0]))


def _solve_from(arm: Arm, K, q_d, u, q_start) -> tuple[np.ndarray, float]:
    """One root of (11) from q_start: ``scipy.optimize.root`` (hybr, Jacobian -K - dg/dq), then Newton steps."""
    f = lambda q: rest_residual(arm, K, q_d, u, q)  # noqa: E731
    jac = lambda q: -K - gravity_jacobian(arm, q)  # noqa: E731
    q = root(f, q_start, jac=jac, method="hybr", options={"xtol": 1e-13}).x
    for _ in range(3):
        try:
            q = q - np.linalg.solve(jac(q), f(q))
        except np.linalg.LinAlgError:
            break
    return q, float(np.linalg.norm(f(q)))


def rest_point(arm: Arm, K, q_d, u, q_start) -> np.ndarray:
    """The root of (11) that ``scipy.optimize.root`` reaches from q_start; a ValueError if none is found.

    K: the position gain (``gain_matrix`` input), u: the constant input. Unique when lambda_min(K) > alpha."""
    n = arm.n
    K = gain_matrix(K, n, "K")
    q_d, u, q_start = _q(arm, q_d, "q_d"), _q(arm, u, "u"), _q(arm, q_start, "q_start")
    q, r = _solve_from(arm, K, q_d, u, q_start)
    if not r <= _tolerance(arm, K, u):
        raise ValueError(f"q_start: no rest point found from {q_start} (residual {r:.1e})")
    return q


def rest_box(arm: Arm, K, q_d, u) -> np.ndarray:
    """Half-widths h_j with every solution of (11) in |q_j - q_dj| <= h_j (12)."""
    bound = np.abs(u) + gravity_max(arm)
    if np.allclose(K, np.diag(np.diag(K))):
        return bound / np.diag(K)
    return np.full(arm.n, float(np.linalg.norm(bound)) / lambda_min(K))


@dataclass(frozen=True)
class RestPoint:
    """A solution q of (11), the eigenvalues of K + dg/dq(q) (13) and its residual."""

    q: np.ndarray
    hessian_eigenvalues: np.ndarray
    residual: float

    @property
    def stable(self) -> bool:
        """K + dg/dq(q) positive definite: a strict minimum of the potential, asymptotically stable with K_D > 0 (13)."""
        return bool(self.hessian_eigenvalues[0] > 0)


def classify(arm: Arm, K, q_d, u, q) -> RestPoint:
    """The ``RestPoint`` at q: eigenvalues of K + dg/dq(q) (13) and the residual of (11)."""
    H = K + gravity_jacobian(arm, q)
    return RestPoint(np.array(q, dtype=float), np.linalg.eigvalsh(0.5 * (H + H.T)),
                     float(np.linalg.norm(rest_residual(arm, K, q_d, u, q))))


def _gravity_batch(arm: Arm, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """g (N, n) and dg/dq (N, n, n) of (2)-(3) at the N rows of Q."""
    sigma = np.cumsum(Q, axis=1)
    gc = arm.g0 * gravity_coefficients(arm)
    g = np.cumsum((gc * np.cos(sigma))[:, ::-1], axis=1)[:, ::-1]
    tail = np.cumsum((gc * np.sin(sigma))[:, ::-1], axis=1)[:, ::-1]
    idx = np.arange(arm.n)
    return g, -tail[:, np.maximum.outer(idx, idx)]


def _newton_batch(arm: Arm, K, q_d, u, Q: np.ndarray, tol: float, box: np.ndarray, iterations: int = 60) -> tuple[np.ndarray, np.ndarray]:
    """Damped Newton on (11) from every row of Q at once: the step is halved until ||F|| decreases; a row
    stops when ||F|| <= tol or when no step decreases it. Returns (Q, ||F||)."""
    def F_of(Q):
        g, dg = _gravity_batch(arm, Q)
        return (q_d - Q) @ K.T + u - g, -K - dg

    Q = np.array(Q, dtype=float)
    F, J = F_of(Q)
    r = np.linalg.norm(F, axis=1)
    active = np.nonzero(r > tol)[0]
    for _ in range(iterations):
        if active.size == 0:
            break
        Fa, Ja, ra, Qa = F[active], J[active], r[active], Q[active]
        try:
            step = np.linalg.solve(Ja, Fa[..., None])[..., 0]
        except np.linalg.LinAlgError:  # an exactly singular Jacobian somewhere: least squares row by row
            step = np.array([np.linalg.lstsq(j, f, rcond=None)[0] for j, f in zip(Ja, Fa)])
        t = np.ones(active.size)
        improved = np.zeros(active.size, dtype=bool)
        Q_new, F_new, J_new, r_new = Qa.copy(), Fa.copy(), Ja.copy(), ra.copy()
        todo = np.arange(active.size)
        for _ in range(12):
            Qt = Qa[todo] - t[todo, None] * step[todo]
            Ft, Jt = F_of(Qt)
            rt = np.linalg.norm(Ft, axis=1)
            ok = rt < ra[todo]
            done = todo[ok]
            Q_new[done], F_new[done], J_new[done], r_new[done] = Qt[ok], Ft[ok], Jt[ok], rt[ok]
            improved[done] = True
            todo = todo[~ok]
            if todo.size == 0:
                break
            t[todo] /= 2
        Q[active], F[active], J[active], r[active] = Q_new, F_new, J_new, r_new
        inside = (np.abs(Q_new - q_d) <= 2 * box).all(axis=1)  # no root lies outside the box (12)
        active = active[improved & (r_new > tol) & inside]
    return Q, r


def rest_points(arm: Arm, K, q_d, u) -> list[RestPoint]:
    """All solutions of (11): Newton from a grid of starts covering the box (12), each root polished by
    ``scipy.optimize.root``.

    The grid has spacing <= GRID_SPACING (at most GRID_MAX[n] starts per joint, n <= 3); a damped
    Newton iteration runs from all starts at once (numpy), the candidates with a small residual are
    polished by ``scipy.optimize.root`` (``rest_point``'s solver), kept when their residual is tiny
    and they lie in the box, and merged when closer than SAME_POINT_TOL. Sorted by ||q - q_d||."""
    n = arm.n
    if n > 3:
        raise ValueError(f"arm: rest_points searches n <= 3 joints, got n = {n}")
    K = gain_matrix(K, n, "K")
    q_d, u = _q(arm, q_d, "q_d"), _q(arm, u, "u")
    h = rest_box(arm, K, q_d, u)
    axes = []
    for hj in h:
        count = min(GRID_MAX[n], max(3, int(math.ceil(2 * hj / GRID_SPACING)) + 1))
        axes.append(np.linspace(-hj, hj, count))
    starts = q_d + np.array(list(itertools.product(*axes)))
    tol = _tolerance(arm, K, u)
    Q, r = _newton_batch(arm, K, q_d, u, starts, tol, h)
    inside = (np.abs(Q - q_d) <= h * 1.01 + 1e-9).all(axis=1)
    candidates = np.unique(np.round(Q[(r <= 1e3 * tol) & inside], 7), axis=0)  # one start per root
    found: list[np.ndarray] = []
    for q0 in candidates:
        q, res = _solve_from(arm, K, q_d, u, q0)
        if not res <= tol or (np.abs(q - q_d) > h * (1 + 1e-9) + 1e-12).any():
            continue
        if all(np.linalg.norm(q - p) > SAME_POINT_TOL for p in found):
            found.append(q)
    found.sort(key=lambda q: float(np.linalg.norm(q - q_d)))
    return [classify(arm, K, q_d, u, q) for q in found]


# ---------------------------------------------------------------------------------------------------
# PD with and without gravity compensation
# ---------------------------------------------------------------------------------------------------
def pd_gravity_torque(arm: Arm, K_P, K_D, q_d, q, qdot) -> np.ndarray:
    """tau of (6): K_P (q_d - q) - K_D qdot + g(q_d)."""
    n = arm.n
    K_P, K_D = gain_matrix(K_P, n, "K_P"), gain_matrix(K_D, n, "K_D")
    q_d = _q(arm, q_d, "q_d")
    return K_P @ (q_d - _q(arm, q)) - K_D @ _q(arm, qdot, "qdot") + gravity(arm, q_d)


def unique_equilibrium_condition(arm: Arm, K_P) -> tuple[float, float, bool]:
    """(lambda_min(K_P), alpha, lambda_min(K_P) > alpha): the sufficient condition (8)."""
    lam, alpha = lambda_min(gain_matrix(K_P, arm.n, "K_P")), gravity_bound(arm)
    return lam, alpha, lam > alpha


def pd_gravity_equilibria(arm: Arm, K_P, q_d) -> list[RestPoint]:
    """All equilibria of PD + g(q_d): the solutions of (7) (``rest_points`` with u = g(q_d)); q_d is among them."""
    q_d = _q(arm, q_d, "q_d")
    return rest_points(arm, gain_matrix(K_P, arm.n, "K_P"), q_d, gravity(arm, q_d))


def pd_steady_states(arm: Arm, K_P, q_d) -> list[RestPoint]:
    """All rest points q_bar of PD without compensation: the solutions of (10) (``rest_points`` with u = 0)."""
    return rest_points(arm, gain_matrix(K_P, arm.n, "K_P"), _q(arm, q_d, "q_d"), np.zeros(arm.n))


def pd_steady_state(arm: Arm, K_P, q_d, q_start=None) -> np.ndarray:
    """The rest point q_bar of (10) reached by the root finder from q_start (default q_d); unique if (8) holds."""
    q_d = _q(arm, q_d, "q_d")
    return rest_point(arm, K_P, q_d, np.zeros(arm.n), q_d if q_start is None else q_start)


# ---------------------------------------------------------------------------------------------------
# Iterative learning
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Iterates:
    """q[i] = q_i (q[0] = q_0 the initial configuration, q[i] the rest of iteration i) and u[i] = u_i
    (u[0] the initial compensation), i = 0..N; ``unique``: every rest point (15) is unique (gamma lambda_min(K_P) > alpha)."""

    q: np.ndarray
    u: np.ndarray
    unique: bool


def _learning_inputs(arm, K_P, q_d, gamma, n_iterations, u_0, q_0):
    n = arm.n
    K_P = gain_matrix(K_P, n, "K_P")
    q_d = _q(arm, q_d, "q_d")
    gamma = _gamma(gamma)
    N = checks.count(n_iterations, "n_iterations")
    if N > MAX_ITERATIONS:
        raise ValueError(f"n_iterations must be <= {MAX_ITERATIONS}, got {N}")
    u_0 = np.zeros(n) if u_0 is None else _q(arm, u_0, "u_0")
    q_0 = q_d.copy() if q_0 is None else _q(arm, q_0, "q_0")
    return K_P, q_d, gamma, N, u_0, q_0


def _iterate(arm, K_P, q_d, gamma, N, u_0, q_0, update) -> Iterates:
    """The rest points (15) for i = 1..N, each from the previous one, with u_i = update(q_i, u_{i-1})."""
    K = gamma * K_P
    qs, us = [q_0], [u_0]
    for _ in range(N):
        u_prev = us[-1]
        q, r = _solve_from(arm, K, q_d, u_prev, qs[-1])
        if not r <= _tolerance(arm, K, u_prev):  # the root finder missed from q_{i-1}: the nearest rest point
            candidates = rest_points(arm, K, q_d, u_prev)
            if not candidates:
                raise ValueError(f"no rest point found for u = {u_prev}")
            q = min((c.q for c in candidates), key=lambda p: float(np.linalg.norm(p - qs[-1])))
        qs.append(q)
        us.append(update(q, u_prev))
    return Iterates(np.array(qs), np.array(us), lambda_min(K) > gravity_bound(arm))


def learning_torque(arm: Arm, K_P, K_D, q_d, gamma, u_prev, q, qdot) -> np.ndarray:
    """tau of (14): gamma K_P (q_d - q) - K_D qdot + u_{i-1}."""
    n = arm.n
    K_P, K_D = gain_matrix(K_P, n, "K_P"), gain_matrix(K_D, n, "K_D")
    return (_gamma(gamma) * K_P @ (_q(arm, q_d, "q_d") - _q(arm, q)) - K_D @ _q(arm, qdot, "qdot")
            + _q(arm, u_prev, "u_prev"))


def learning_iterates(arm: Arm, K_P, q_d, gamma: float = 2.0, n_iterations: int = 5, u_0=None, q_0=None) -> Iterates:
    """q_1..q_N solving (15), each by ``scipy.optimize.root`` from q_{i-1}, and u_i of (16).

    u_0 defaults to 0, q_0 (the initial configuration, where iteration 1 starts) to q_d. The update
    is computed as u_i = gamma K_P (q_d - q_i) + u_{i-1}, the implementable form of (16)."""
    K_P, q_d, gamma, N, u_0, q_0 = _learning_inputs(arm, K_P, q_d, gamma, n_iterations, u_0, q_0)
    return _iterate(arm, K_P, q_d, gamma, N, u_0, q_0, lambda q, u: gamma * K_P @ (q_d - q) + u)


def iterate_errors(iterates: Iterates, q_d) -> np.ndarray:
    """||q_i - q_d|| for i = 0..N."""
    return np.linalg.norm(iterates.q - np.asarray(q_d, dtype=float), axis=1)


def contraction_factor(arm: Arm, K_P, gamma: float = 2.0) -> float:
    """rho = alpha / (gamma lambda_min(K_P) - alpha) of (19); inf when gamma lambda_min(K_P) <= alpha."""
    den = _gamma(gamma) * lambda_min(gain_matrix(K_P, arm.n, "K_P")) - gravity_bound(arm)
    return gravity_bound(arm) / den if den > 0 else math.inf


def convergence_conditions(arm: Arm, K_P, gamma: float = 2.0) -> dict:
    """The course's (a) lambda_min(K_P) > alpha, (b) gamma >= 2 (17), and the contraction (20) gamma lambda_min(K_P) > 2 alpha."""
    lam, alpha = lambda_min(gain_matrix(K_P, arm.n, "K_P")), gravity_bound(arm)
    gamma = _gamma(gamma)
    return {"lambda_min": lam, "alpha": alpha, "a": lam > alpha, "b": gamma >= 2.0,
            "contraction": gamma * lam > 2 * alpha, "rho": contraction_factor(arm, K_P, gamma)}


def contraction_bounds(iterates: Iterates, q_d, rho: float) -> np.ndarray:
    """rho ||q_{i-1} - q_d|| for i = 2..N: the bounds (19) on ||q_i - q_d|| (the first step, from u_0, has none)."""
    e = iterate_errors(iterates, q_d)
    return rho * e[1:-1]


def a_posteriori_bounds(arm: Arm, iterates: Iterates, K_P, gamma: float = 2.0) -> np.ndarray:
    """alpha ||q_i - q_{i-1}|| / (gamma lambda_min(K_P)) for i = 2..N: the bounds (18) on ||q_i - q_d||."""
    lam = lambda_min(gain_matrix(K_P, arm.n, "K_P"))
    steps = np.linalg.norm(np.diff(iterates.q, axis=0), axis=1)
    return gravity_bound(arm) * steps[1:] / (_gamma(gamma) * lam)


def learning_limit(arm: Arm, q_d) -> tuple[np.ndarray, np.ndarray]:
    """(q_inf, u_inf) = (q_d, g(q_d)) of (22)."""
    q_d = _q(arm, q_d, "q_d")
    return q_d.copy(), gravity(arm, q_d)


# ---------------------------------------------------------------------------------------------------
# Everything asked, in one call
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Solution:
    alpha: float                       # (4)
    alpha_row_sum: float               # ||B||_inf >= alpha
    lambda_min_K_P: float
    unique_equilibrium: bool           # (8)
    equilibria: tuple                  # RestPoint of (7), q_d first
    steady_states: tuple               # RestPoint of (10)
    steady_error: np.ndarray           # q_d - q_bar for the q_bar nearest q_d
    iterates: Iterates                 # (15)-(16)
    rho: float                         # (19)
    conditions: dict                   # (17), (20)
    q_limit: np.ndarray                # (22)
    u_limit: np.ndarray


def solve(arm: Arm, K_P, q_d, gamma: float = 2.0, n_iterations: int = 5, u_0=None, q_0=None) -> Solution:
    """alpha, the equilibria of PD + g(q_d), the steady state of PD, the learning iterates and their limit."""
    K = gain_matrix(K_P, arm.n, "K_P")
    q_d = _q(arm, q_d, "q_d")
    lam, alpha, unique = unique_equilibrium_condition(arm, K)
    equilibria = tuple(pd_gravity_equilibria(arm, K, q_d))
    steady = tuple(pd_steady_states(arm, K, q_d))
    iterates = learning_iterates(arm, K, q_d, gamma, n_iterations, u_0, q_0)
    q_inf, u_inf = learning_limit(arm, q_d)
    return Solution(alpha, gravity_bound_row_sum(arm), lam, unique, equilibria, steady,
                    q_d - steady[0].q, iterates, contraction_factor(arm, K, gamma),
                    convergence_conditions(arm, K, gamma), q_inf, u_inf)


# ---------------------------------------------------------------------------------------------------
# Typical mistakes
# ---------------------------------------------------------------------------------------------------
def mistake_update_without_previous(arm: Arm, K_P, q_d, gamma: float = 2.0, n_iterations: int = 5, u_0=None,
                                    q_0=None) -> Iterates:
    """The iterates with the update u_i = gamma K_P (q_d - q_i), the previous compensation u_{i-1} dropped
    (instead of (16)); each q_i still solves (15)."""
    K_P, q_d, gamma, N, u_0, q_0 = _learning_inputs(arm, K_P, q_d, gamma, n_iterations, u_0, q_0)
    return _iterate(arm, K_P, q_d, gamma, N, u_0, q_0, lambda q, u: gamma * K_P @ (q_d - q))


def mistake_update_wrong_sign(arm: Arm, K_P, q_d, gamma: float = 2.0, n_iterations: int = 5, u_0=None,
                              q_0=None) -> Iterates:
    """The iterates with the update u_i = u_{i-1} - gamma K_P (q_d - q_i) (the sign of the correction
    flipped, instead of (16)); each q_i still solves (15)."""
    K_P, q_d, gamma, N, u_0, q_0 = _learning_inputs(arm, K_P, q_d, gamma, n_iterations, u_0, q_0)
    return _iterate(arm, K_P, q_d, gamma, N, u_0, q_0, lambda q, u: u - gamma * K_P @ (q_d - q))


def mistake_steady_state_at_q_d(arm: Arm, K_P, q_d) -> np.ndarray:
    """The steady state of PD without gravity compensation taken as q_bar = q_d (zero error), instead of (10)."""
    return _q(arm, q_d, "q_d").copy()


def mistake_condition_on_K_D(arm: Arm, K_D) -> tuple[float, bool]:
    """(lambda_min(K_D), lambda_min(K_D) > alpha): the condition (8) checked on the damping gain instead of K_P."""
    lam = lambda_min(gain_matrix(K_D, arm.n, "K_D"))
    return lam, lam > gravity_bound(arm)


def mistake_alpha_total_mass(arm: Arm) -> float:
    """alpha taken as g0 (m_1 + ... + m_n): gravity times the total mass, no lever arms, instead of (4)."""
    return arm.g0 * float(sum(arm.m))


def mistake_alpha_own_links(arm: Arm) -> float:
    """alpha taken as g0 (m_1 d_1 + ... + m_n d_n): each link's own CoM only, forgetting that link k also
    carries the outer masses at distance l_k (the l_k terms of c_k in (1)), instead of (4)."""
    return arm.g0 * float(np.dot(arm.m, arm.d))


def mistake_limit_gravity_at_start(arm: Arm, q_0) -> np.ndarray:
    """u_inf taken as g(q_0), gravity at the initial configuration, instead of g(q_d) (22)."""
    return gravity(arm, _q(arm, q_0, "q_0"))


def mistake_factor_without_shift(arm: Arm, K_P, gamma: float = 2.0) -> float:
    """The contraction factor taken as alpha / (gamma lambda_min(K_P)) (the a posteriori ratio of (18)),
    instead of rho = alpha / (gamma lambda_min(K_P) - alpha) of (19)."""
    return gravity_bound(arm) / (_gamma(gamma) * lambda_min(gain_matrix(K_P, arm.n, "K_P")))


def mistake_convergence_on_uniqueness(arm: Arm, K_P, gamma: float = 2.0) -> bool:
    """The learning declared convergent when gamma lambda_min(K_P) > alpha (the uniqueness condition (8) for
    the gain gamma K_P), instead of the contraction condition (20) gamma lambda_min(K_P) > 2 alpha."""
    return _gamma(gamma) * lambda_min(gain_matrix(K_P, arm.n, "K_P")) > gravity_bound(arm)
