"""Uniform time scaling of a rest-to-rest trajectory under joint torque bounds.

A path q(s), s in [0, 1], is traversed in a duration T with the uniform scaling s = t/T. With
q' = dq/ds and q'' = d^2q/ds^2,

    qdot(t) = q'(s) / T,        qddot(t) = q''(s) / T^2.

The velocity terms are quadratic in qdot: c(q, qdot) = S(q, qdot) qdot with S linear in qdot, so
c(q, q'/T) = c(q, q') / T^2. The torque of M(q) qddot + c(q, qdot) + g(q) = tau along the scaled
trajectory is therefore

    tau(s; T) = M(q(s)) q''(s) / T^2 + c(q(s), q'(s)) / T^2 + g(q(s)) = a(s) / T^2 + g(s),

    a(s) = M(q(s)) q''(s) + c(q(s), q'(s))      (the inertial part at T = 1),   g(s) = g(q(s)).

Rest-to-rest timing laws q(s) = q_start + (q_end - q_start) p(s), p(0) = 0, p(1) = 1, p'(0) = p'(1) = 0:

    cubic     p(s) = 3 s^2 - 2 s^3                   (p''(0) = 6, p''(1) = -6: a jump of qddot at the ends)
    quintic   p(s) = 10 s^3 - 15 s^4 + 6 s^5         (also p''(0) = p''(1) = 0).

**The bound** |tau_i(t)| <= tau_max,i for every t in [0, T] (continuously, not at samples only).
Where |g_i(s)| >= tau_max,i no duration helps: tau -> g as T -> oo. Otherwise, at each s and joint i,

    a_i(s) > 0:  a_i/T^2 + g_i <= tau_max,i   <=>  T^2 >= a_i / (tau_max,i - g_i)
    a_i(s) < 0:  a_i/T^2 + g_i >= -tau_max,i  <=>  T^2 >= -a_i / (tau_max,i + g_i)

(the other side holds for every T, since |g_i| < tau_max,i), that is

    T >= T_i(s) = sqrt(|a_i(s)| / (tau_max,i - sign(a_i(s)) g_i(s))).

Each condition is monotone in T, so the durations that satisfy every bound are exactly T >= T*,

    T* = max_i max_{s in [0, 1]} T_i(s),

reached by the binding joint i* at s*, the instant t* = s* T*, where tau_i* = sign(a_i*(s*)) tau_max,i*.
T_i(s) is evaluated on a dense grid of s and its largest grid value refined by a bounded scalar
search (``scipy.optimize.minimize_scalar``, Brent's method) between the neighbouring samples; the
two ends s = 0, s = 1 are samples themselves (the cubic's peak is usually there).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from numpy.polynomial import Polynomial
from scipy.optimize import minimize_scalar

from helpers.robots import checks

#: The rest-to-rest timing laws p(s), by name (module docstring).
LAWS = {"cubic": Polynomial([0.0, 0.0, 3.0, -2.0]), "quintic": Polynomial([0.0, 0.0, 0.0, 10.0, -15.0, 6.0])}
#: Samples of s in [0, 1] on which T_i(s) is first evaluated, before refinement.
GRID = 401


def timing_law(law: str) -> tuple[Polynomial, Polynomial, Polynomial]:
    """p(s), p'(s), p''(s) of the rest-to-rest timing law ``law`` ("cubic" or "quintic")."""
    if law not in LAWS:
        raise ValueError(f"law must be one of {tuple(LAWS)}, got {law!r}")
    p = LAWS[law]
    return p, p.deriv(1), p.deriv(2)


@dataclass(frozen=True)
class RestToRest:
    """q(s) = q_start + (q_end - q_start) p(s) for s in [0, 1], at rest at both ends."""

    q_start: tuple[float, ...]
    q_end: tuple[float, ...]
    law: str = "cubic"

    def __post_init__(self):
        start = checks.finite_vector(self.q_start, None, "q_start")
        end = checks.finite_vector(self.q_end, start.size, "q_end")
        timing_law(self.law)
        if np.all(start == end):
            raise ValueError(f"q_end must differ from q_start, got {tuple(end)} for both")
        object.__setattr__(self, "q_start", tuple(float(x) for x in start))
        object.__setattr__(self, "q_end", tuple(float(x) for x in end))

    @property
    def delta(self) -> np.ndarray:
        return np.subtract(self.q_end, self.q_start)

    def derivatives(self, s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q(s), q'(s), q''(s), each of shape (len(s), n) for an array s (n,) for a scalar s."""
        s_arr = np.asarray(s, dtype=float)
        if not np.isfinite(s_arr).all() or (s_arr < 0).any() or (s_arr > 1).any():
            raise ValueError(f"s must lie in [0, 1], got {s}")
        p, dp, ddp = timing_law(self.law)
        start, delta = np.asarray(self.q_start), self.delta
        out = tuple(start * (k == 0) + np.multiply.outer(f(s_arr), delta) for k, f in enumerate((p, dp, ddp)))
        return out  # type: ignore[return-value]


@dataclass(frozen=True)
class Dynamics:
    """Numeric M(q), c(q, qdot), g(q) of one robot with its parameter values bound, vectorized over samples:
    for q, qd of shape (N, n), ``M(q)`` is (N, n, n), ``c(q, qd)`` and ``g(q)`` are (N, n)."""

    M: Callable[[np.ndarray], np.ndarray]
    c: Callable[[np.ndarray, np.ndarray], np.ndarray]
    g: Callable[[np.ndarray], np.ndarray]

    @classmethod
    def of(cls, model, values) -> "Dynamics":
        """From a ``helpers.robots.lagrange.RobotModel`` and its parameter values (lambdified once per model)."""
        M, c, g = _entry_functions(model)
        p = model.param_values(values)
        n = model.n

        def stack(fs, shape, *args):
            N = args[0].shape[0]
            cols = [a[:, k] for a in args for k in range(n)]
            return np.stack([np.broadcast_to(np.asarray(f(*cols, *p), dtype=float), (N,)) for f in fs],
                            axis=-1).reshape((N, *shape))

        return cls(lambda q: stack(M, (n, n), q), lambda q, qd: stack(c, (n,), q, qd), lambda q: stack(g, (n,), q))


_ENTRY_FUNCTIONS: dict[int, tuple] = {}


def _entry_functions(model) -> tuple[list, list, list]:
    """One numpy function per entry of M, c and g (an entry that is a constant broadcasts to the samples)."""
    import sympy as sp

    key = id(model)
    if key not in _ENTRY_FUNCTIONS or _ENTRY_FUNCTIONS[key][0] is not model:
        args_q = (*model.q, *model.params)
        args_qd = (*model.q, *model.qd, *model.params)
        funcs = ([sp.lambdify(args_q, e, modules="numpy") for e in model.M],
                 [sp.lambdify(args_qd, e, modules="numpy") for e in model.c],
                 [sp.lambdify(args_q, e, modules="numpy") for e in model.g])
        _ENTRY_FUNCTIONS[key] = (model, funcs)
    return _ENTRY_FUNCTIONS[key][1]


def torque_terms(dynamics: Dynamics, path: RestToRest, s) -> tuple[np.ndarray, np.ndarray]:
    """a(s) = M(q(s)) q''(s) + c(q(s), q'(s)) and g(s) = g(q(s)), each (len(s), n): tau(s; T) = a/T^2 + g."""
    s = np.atleast_1d(np.asarray(s, dtype=float))
    q, dq, ddq = path.derivatives(s)
    a = np.einsum("kij,kj->ki", dynamics.M(q), ddq) + dynamics.c(q, dq)
    return a, dynamics.g(q)


def scaled_torque(a, g, T) -> np.ndarray:
    """tau(s; T) = a(s)/T^2 + g(s) (module docstring), for a duration T > 0."""
    return np.asarray(a) / checks.positive(T, "T") ** 2 + np.asarray(g)


def _bounds(tau_max, n: int) -> np.ndarray:
    return checks.positive_vector(tau_max, n, "tau_max")


def gravity_margin(g, tau_max) -> np.ndarray:
    """max_s |g_i(s)| / tau_max,i per joint: a joint with 1 or more cannot meet its bound at any duration."""
    g = np.atleast_2d(g)
    return np.abs(g).max(axis=0) / _bounds(tau_max, g.shape[1])


def duration_bounds(a, g, tau_max) -> np.ndarray:
    """T_i(s) = sqrt(|a_i(s)| / (tau_max,i - sign(a_i(s)) g_i(s))) per sample and joint (module docstring).

    ``ValueError`` naming the joint when gravity alone reaches a bound (|g_i(s)| >= tau_max,i).
    """
    a, g = np.atleast_2d(a), np.atleast_2d(g)
    tau_max = _bounds(tau_max, a.shape[1])
    for i, ratio in enumerate(gravity_margin(g, tau_max)):
        if ratio >= 1:
            raise ValueError(f"tau_max: gravity alone reaches the bound of joint {i + 1} (max |g_{i + 1}| = "
                             f"{ratio * tau_max[i]:.6g} >= tau_max,{i + 1} = {tau_max[i]:.6g}): no duration helps")
    return np.sqrt(np.abs(a) / (tau_max - np.sign(a) * g))


def local_maxima(values) -> np.ndarray:
    """The indices of the local maxima of a sampled function (the two ends count), largest first."""
    v = np.asarray(values, dtype=float)
    left = np.r_[-np.inf, v[:-1]]
    right = np.r_[v[1:], -np.inf]
    idx = np.flatnonzero((v >= left) & (v >= right) & ((v > left) | (v > right)))
    return idx[np.argsort(-v[idx], kind="stable")]


def refine_peak(f: Callable[[float], float], s: np.ndarray, values: np.ndarray) -> tuple[float, float]:
    """(s, f(s)) at the maximum of f on [0, 1], from its samples ``values`` at the grid ``s``: the largest
    sample, then a bounded Brent search between its neighbours (kept only when it improves on the sample)."""
    k = int(np.argmax(values))
    best = (float(s[k]), float(values[k]))
    lo, hi = s[max(k - 1, 0)], s[min(k + 1, s.size - 1)]
    result = minimize_scalar(lambda x: -f(x), bounds=(lo, hi), method="bounded", options={"xatol": 1e-10})
    if result.success and -result.fun > best[1]:
        best = (float(result.x), float(-result.fun))
    return best


@dataclass(frozen=True)
class Scaling:
    """The minimum uniform scaling: T*, the binding joint (0-based), s*, t* = s* T* and tau(t*)."""

    T_star: float
    joint: int
    s_star: float
    t_star: float
    tau_star: tuple[float, ...]
    T_joint: tuple[float, ...]        # max_s T_i(s) per joint, refined (T* is the largest)
    s_joint: tuple[float, ...]        # where each joint's maximum is


def minimum_duration(dynamics: Dynamics, path: RestToRest, tau_max, grid: int = GRID) -> Scaling:
    """The minimum duration T* of a uniform scaling of ``path`` at which |tau_i(t)| <= tau_max,i on all of [0, T]."""
    grid = checks.count(grid, "grid", 3)
    s = np.linspace(0.0, 1.0, grid)
    a, g = torque_terms(dynamics, path, s)
    tau_max = _bounds(tau_max, a.shape[1])
    bounds = duration_bounds(a, g, tau_max)
    peaks = []
    for i in range(a.shape[1]):
        def T_i(x, i=i):
            a_x, g_x = torque_terms(dynamics, path, [x])
            return float(duration_bounds(a_x, g_x, tau_max)[0, i])
        peaks.append(refine_peak(T_i, s, bounds[:, i]))
    joint = int(np.argmax([T for _, T in peaks]))
    s_star, T_star = peaks[joint]
    a_x, g_x = torque_terms(dynamics, path, [s_star])
    tau_star = scaled_torque(a_x, g_x, T_star)[0]
    return Scaling(T_star, joint, s_star, s_star * T_star, tuple(float(x) for x in tau_star),
                   tuple(T for _, T in peaks), tuple(x for x, _ in peaks))


# ---------------------------------------------------------------------------------------------------
# Neighbouring (wrong) rules, for the typical mistakes of an exercise
# ---------------------------------------------------------------------------------------------------
def peak_over_path(f: Callable[[np.ndarray, np.ndarray], np.ndarray], dynamics: Dynamics, path: RestToRest,
                   grid: int = GRID) -> tuple[float, int, float]:
    """max_{i, s} f(a(s), g(s))_i, refined as in ``minimum_duration``: (value, joint, s)."""
    s = np.linspace(0.0, 1.0, checks.count(grid, "grid", 3))
    a, g = torque_terms(dynamics, path, s)
    values = f(a, g)
    best = None
    for i in range(values.shape[1]):
        x, v = refine_peak(lambda x, i=i: float(f(*torque_terms(dynamics, path, [x]))[0, i]), s, values[:, i])
        if best is None or v > best[0]:
            best = (v, i, x)
    return best


def duration_without_gravity(dynamics: Dynamics, path: RestToRest, tau_max, grid: int = GRID) -> tuple[float, int, float]:
    """max_{i,s} sqrt(|a_i(s)| / tau_max,i): the inertial part alone (gravity dropped from the bound)."""
    tau_max = _bounds(tau_max, path.delta.size)
    return peak_over_path(lambda a, g: np.sqrt(np.abs(a) / tau_max), dynamics, path, grid)


def duration_linear_in_T(dynamics: Dynamics, path: RestToRest, tau_max, grid: int = GRID) -> tuple[float, int, float]:
    """max_{i,s} |a_i(s)| / (tau_max,i - sign(a_i) g_i): the bound solved as if tau = a/T + g (T, not T^2)."""
    tau_max = _bounds(tau_max, path.delta.size)
    return peak_over_path(lambda a, g: np.abs(a) / (tau_max - np.sign(a) * g), dynamics, path, grid)


def duration_scaling_all(dynamics: Dynamics, path: RestToRest, tau_max, grid: int = GRID) -> tuple[float, int, float]:
    """max_{i,s} sqrt(|a_i(s) + g_i(s)| / tau_max,i): the whole torque scaled by 1/T^2, gravity included
    (the rule T' = T sqrt(max_i max_t |tau_i(t)| / tau_max,i), right only without gravity)."""
    tau_max = _bounds(tau_max, path.delta.size)
    return peak_over_path(lambda a, g: np.sqrt(np.abs(a + g) / tau_max), dynamics, path, grid)


def duration_scaling_nominal(dynamics: Dynamics, path: RestToRest, tau_max, T, grid: int = GRID) -> tuple[float, int, float]:
    """T' = T sqrt(max_{i,s} |tau_i(s; T)| / tau_max,i), tau(s; T) = a(s)/T^2 + g(s): the nominal torques
    of duration T scaled as a whole, as if all of tau went as 1/T^2 (right only without gravity, where
    it is T*). The joint is the one of the largest ratio max_s |tau_i(s; T)| / tau_max,i at the nominal
    T, and s where it is reached: (T', joint, s)."""
    tau_max = _bounds(tau_max, path.delta.size)
    T = checks.positive(T, "T")
    return peak_over_path(lambda a, g: T * np.sqrt(np.abs(a / T ** 2 + g) / tau_max), dynamics, path, grid)
