"""The generalized-momentum residual for actuator fault detection, for any ``RobotModel``.

With the model M(q) qdd + c(q, qd) + g(q) = u - u_f and the generalized momentum p = M(q) qd,

    pdot = u - u_f - alpha(q, qd),    alpha_i = -1/2 qd^T (dM/dq_i) qd + g_i(q),

(since pdot = M qdd + Mdot qd and Mdot qd - c = (1/2 qd^T dM/dq_i qd)_i). The residual

    r(t) = K ( int_0^t (u - alpha(q, qd) - r) dtau - (p(t) - p(0)) ),    r(0) = 0,          (15)

with K > 0 diagonal, then obeys rdot = K (u_f - r): each r_i is u_f,i seen through a first-order
filter of time constant 1/k_i, and it is zero when there is no fault. It needs the measured q, qd
and the commanded u only, never the accelerations.

Discrete time, as it runs on a controller: at each sample t_k (q_k, qd_k, u_k measured, dt = t_k -
t_{k-1}) the integral is advanced by the trapezoidal rule, which makes r_k implicit but linear:

    J_k = I_{k-1} + dt/2 (beta_{k-1} - r_{k-1} + beta_k),       beta = u - alpha(q, qd),
    (1 + dt/2 K) r_k = K (J_k - p_k + p_0),                     I_k = J_k - dt/2 r_k.

The momentum difference p_k - p_0 is exact, so the only discretization error is that of the
trapezoidal rule, O(dt^2).
"""
from __future__ import annotations

from functools import lru_cache
from typing import Callable

import numpy as np
import sympy as sp
from scipy.signal import lfilter

from helpers.robots.checks import finite_array, finite_vector, positive
from helpers.robots.lagrange import RobotModel


def generalized_momentum(model: RobotModel) -> sp.Matrix:
    """p(q, qd) = M(q) qd."""
    return (model.M * sp.Matrix(model.qd)).applyfunc(sp.expand)


def alpha(model: RobotModel) -> sp.Matrix:
    """alpha_i(q, qd) = -1/2 qd^T (dM/dq_i) qd + g_i(q), so that pdot = u - u_f - alpha."""
    qd = sp.Matrix(model.qd)
    return sp.Matrix(
        [sp.expand(-sp.Rational(1, 2) * (qd.T * model.M.diff(qi) * qd)[0] + model.g[i]) for i, qi in enumerate(model.q)]
    )


def short_form(expr) -> sp.Expr:
    """An equivalent, shorter form of a trigonometric polynomial, for display and answers: sin^2 x = 1 - cos^2 x
    (``fu.TR5``), then cos a cos b - sin a sin b = cos(a + b) and sin a cos b + cos a sin b = sin(a + b)
    (``fu.TR10i``), grouped by the sines and cosines: m1 + m2, not m1 + m2 (s2^2 + c2^2)."""
    from sympy.simplify.fu import TR5, TR10i

    expr = TR10i(sp.expand(TR5(sp.expand(expr))))
    return sp.factor_terms(sp.collect(expr, sorted(expr.atoms(sp.sin, sp.cos), key=sp.default_sort_key)))


_SHORT_TERMS: dict[int, tuple] = {}


def short_terms(model: RobotModel) -> dict[str, sp.Matrix]:
    """M, c, g, the momentum p = M qd and alpha (``generalized_momentum``, ``alpha``) of ``model``, each entry in
    ``short_form``; once per model (kept while the model lives, as the library's models are built once)."""
    key = id(model)
    if key not in _SHORT_TERMS or _SHORT_TERMS[key][0] is not model:
        _SHORT_TERMS[key] = (model, {name: sp.Matrix(value).applyfunc(short_form) for name, value in
                                     (("M", model.M), ("c", model.c), ("g", model.g), ("p", generalized_momentum(model)),
                                      ("alpha", alpha(model)))})
    return _SHORT_TERMS[key][1]


def residual_rate(model: RobotModel) -> tuple[sp.Matrix, dict[str, tuple[sp.Symbol, ...]]]:
    """rdot of (15) along the model, with diagonal K = diag(k_i): K (u - alpha - r - pdot), where

    pdot = (dp/dq) qd + (dp/dqd) qdd and qdd = M^{-1} (u - u_f - c - g) from the model (14).
    Returns the simplified rdot and the symbols used (u, u_f, r, k); the theory says K (u_f - r).
    """
    n = model.n
    u, u_f, r, k = (sp.symbols(f"{name}1:{n + 1}", real=True) for name in ("u", "u_f", "r", "k"))
    qdd = model.M.LUsolve(sp.Matrix(u) - sp.Matrix(u_f) - model.c - model.g)
    p = generalized_momentum(model)
    pdot = p.jacobian(model.q) * sp.Matrix(model.qd) + p.jacobian(model.qd) * qdd
    rdot = sp.diag(*k) * (sp.Matrix(u) - alpha(model) - sp.Matrix(r) - pdot)
    return rdot.applyfunc(sp.simplify), {"u": u, "u_f": u_f, "r": r, "k": k}


def gain_matrix(K, n: int) -> np.ndarray:
    """K as an n x n matrix: a scalar k (K = k I), n diagonal gains, or a full matrix; all positive."""
    K = finite_array(K, "K")
    if K.ndim == 0:
        K = K * np.eye(n)
    elif K.shape == (n,):
        K = np.diag(K)
    if K.shape != (n, n):
        raise ValueError(f"K must be a scalar, {n} gains or a {n}x{n} matrix, got shape {K.shape}")
    if not np.allclose(K, K.T) or np.linalg.eigvalsh(K).min() <= 0:
        raise ValueError(f"K must be symmetric positive definite, got {K.tolist()}")
    return K


class MomentumTerms:
    """Numeric p(q, qd) and alpha(q, qd) of a model (lambdified once; numbers only afterwards)."""

    def __init__(self, model: RobotModel, values=None):
        self.n = model.n
        self._model = model
        self._values = model.param_values(values)
        args = (model.q, model.qd, model.params)
        self._p: Callable = sp.lambdify(args, generalized_momentum(model), modules="numpy", cse=True)
        self._alpha: Callable = sp.lambdify(args, alpha(model), modules="numpy", cse=True)
        self._columns = None  # the vectorized p and alpha, lambdified on first use

    def p(self, q, qd) -> np.ndarray:
        q, qd = self._model.checked_vector(q, "q"), self._model.checked_vector(qd, "qd")
        return np.asarray(self._p(q, qd, self._values), dtype=float).reshape(-1)

    def alpha(self, q, qd) -> np.ndarray:
        q, qd = self._model.checked_vector(q, "q"), self._model.checked_vector(qd, "qd")
        return np.asarray(self._alpha(q, qd, self._values), dtype=float).reshape(-1)

    def along(self, q, qd, u) -> tuple[np.ndarray, np.ndarray]:
        """p_k and beta_k = u_k - alpha(q_k, qd_k) over sampled arrays of shape (N, n)."""
        q, qd, u = (np.atleast_2d(finite_array(x, name)) for x, name in ((q, "q"), (qd, "qd"), (u, "u")))
        if not (q.shape == qd.shape == u.shape) or q.shape[1] != self.n:
            raise ValueError(f"q, qd and u must all have shape (N, {self.n}), got {q.shape}, {qd.shape}, {u.shape}")
        p = np.array([self.p(qk, qdk) for qk, qdk in zip(q, qd)])
        beta = u - np.array([self.alpha(qk, qdk) for qk, qdk in zip(q, qd)])
        return p, beta

    def along_vectorized(self, q, qd, u) -> tuple[np.ndarray, np.ndarray]:
        """``along`` with every sample at once: p(q, qd) and alpha(q, qd) evaluated on whole columns."""
        q, qd, u = (np.atleast_2d(finite_array(x, name)) for x, name in ((q, "q"), (qd, "qd"), (u, "u")))
        if not (q.shape == qd.shape == u.shape) or q.shape[1] != self.n:
            raise ValueError(f"q, qd and u must all have shape (N, {self.n}), got {q.shape}, {qd.shape}, {u.shape}")
        if self._columns is None:
            args = (self._model.q, self._model.qd, self._model.params)
            self._columns = tuple(sp.lambdify(args, list(expr), modules="numpy", cse=True)
                                  for expr in (generalized_momentum(self._model), alpha(self._model)))
        p_f, alpha_f = self._columns

        def columns(entries):  # a constant entry comes back as a scalar: broadcast it to N samples
            return np.stack(np.broadcast_arrays(*entries, q[:, 0]), axis=1)[:, :self.n]

        return columns(p_f(q.T, qd.T, self._values)), u - columns(alpha_f(q.T, qd.T, self._values))


class MomentumResidual:
    """The residual (15) in discrete time: ``start`` with the first sample, then ``step`` each sample."""

    def __init__(self, model: RobotModel, K, values=None, terms: MomentumTerms | None = None):
        self.terms = terms or MomentumTerms(model, values)
        self.K = gain_matrix(K, model.n)
        self._last = None  # (integral I, beta, r) at the previous sample

    def start(self, q0, qd0, u0) -> np.ndarray:
        """Take the sample at t = 0: store p(0), set the integral and r(0) to zero."""
        self.p0 = self.terms.p(q0, qd0)
        beta0 = finite_vector(u0, self.terms.n, "u0") - self.terms.alpha(q0, qd0)
        self._last = (np.zeros(self.terms.n), beta0, np.zeros(self.terms.n))
        return self._last[2].copy()

    def step(self, q, qd, u, dt: float) -> np.ndarray:
        """Take the sample at t_k = t_{k-1} + dt and return r_k (trapezoidal update of the integral)."""
        if self._last is None:
            raise ValueError("call start(q0, qd0, u0) with the first sample before step()")
        dt = positive(dt, "dt")
        beta = finite_vector(u, self.terms.n, "u") - self.terms.alpha(q, qd)
        self._last = trapezoid_update(self._last, beta, self.terms.p(q, qd) - self.p0, dt, self.K)
        return self._last[2].copy()


def trapezoid_update(last, beta, dp, dt, K):
    """One sample of (15): from (I, beta, r) at t_{k-1} and beta_k, dp_k = p_k - p_0 to (I, beta, r) at t_k."""
    integral, beta_prev, r_prev = last
    J = integral + dt / 2 * (beta_prev - r_prev + beta)
    r = np.linalg.solve(np.eye(len(beta)) + dt / 2 * K, K @ (J - dp))
    return J - dt / 2 * r, beta, r


def residual_from_momentum(t, p, beta, K) -> np.ndarray:
    """r_k for all samples, from p_k and beta_k = u_k - alpha_k (the loop of ``MomentumResidual``)."""
    t, p, beta = finite_array(t, "t"), finite_array(p, "p"), finite_array(beta, "beta")
    if t.ndim != 1 or p.shape != beta.shape or p.shape[0] != t.size:
        raise ValueError(f"t must be (N,), p and beta (N, n); got {t.shape}, {p.shape}, {beta.shape}")
    dt = np.diff(t)
    if not np.all(dt > 0):
        raise ValueError("sample times must be strictly increasing")
    K = gain_matrix(K, p.shape[1])
    r = np.zeros_like(p)
    last = (np.zeros(p.shape[1]), beta[0], r[0])
    for k in range(1, t.size):
        last = trapezoid_update(last, beta[k], p[k] - p[0], dt[k - 1], K)
        r[k] = last[2]
    return r


def residual(model: RobotModel, t, q, qd, u, K, values=None) -> np.ndarray:
    """r(t_k), shape (N, n), from sampled measured q, qd and commanded u (eq. (15), discrete time)."""
    p, beta = MomentumTerms(model, values).along(q, qd, u)
    return residual_from_momentum(t, p, beta, K)


def residual_scalar_gain(t, p, beta, k: float) -> np.ndarray:
    """``residual_from_momentum`` for K = k I and uniform samples, as one linear filter (no Python loop).

    With a = dt/2, x_k = I_k - (p_k - p_0) and r_k = k x_k, the trapezoidal update of (15) reads

        (1 + a k) x_k = (1 - a k) x_{k-1} + a (beta_{k-1} + beta_k) - (p_k - p_{k-1}),   x_0 = 0,

    the Tustin discretization of rdot = k (beta - r - pdot); ``scipy.signal.lfilter`` runs it.
    Non-uniform samples fall back to the loop.
    """
    k = positive(k, "k")
    t, p, beta = finite_array(t, "t"), finite_array(p, "p"), finite_array(beta, "beta")
    dt = np.diff(t)
    if t.ndim != 1 or t.size < 2 or p.shape != beta.shape or p.shape[0] != t.size or not np.allclose(dt, dt[0], rtol=1e-9, atol=0):
        return residual_from_momentum(t, p, beta, k)
    a = dt.mean() / 2
    w = np.zeros_like(p)
    w[1:] = a * (beta[:-1] + beta[1:]) - np.diff(p, axis=0)
    return k * lfilter([1.0], [1 + a * k, -(1 - a * k)], w, axis=0)


def residual_response(shape: str, t: sp.Symbol, size=None, onset=None, k=None, rise=None) -> list[tuple]:
    """The residual of a faulty joint in closed form: the solution of rdot = k (u_f - r), r = 0 before the fault,

        r(t) = k int_{t0}^{t} exp(-k (t - s)) u_f(s) ds,                 t >= t0 (the onset),

    for a step u_f = a (t >= t0) or a ramp u_f = a min((t - t0) / T, 1) (rise time T). Returns the
    pieces [(start, end, r(t) on [start, end])] from the onset on (end = oo for the last); r -> a.
    The integrals are done once with the symbols a, k, t0, T (``response_symbols``); the given
    ``size``, ``onset``, ``k``, ``rise`` (numbers or expressions; None keeps the symbol) are then
    substituted, floats as exact decimals.
    """
    pieces = _response_pieces(shape)
    a, k_, t0, T, t_ = response_symbols()
    values = {t_: t}
    for symbol, value in ((a, size), (k_, k), (t0, onset), (T, rise)):
        if value is not None:
            values[symbol] = sp.Rational(repr(float(value))) if isinstance(value, (float, np.floating)) else sp.sympify(value)
    return [tuple(sp.sympify(x).xreplace(values) for x in piece) for piece in pieces]


def response_symbols() -> tuple[sp.Symbol, ...]:
    """a (fault size), k (residual gain), t0 (onset), T (rise time of a ramp) and t, as in ``residual_response``."""
    a = sp.Symbol("a", real=True)
    return (a, *sp.symbols("k t0 T", positive=True), sp.Symbol("t", real=True))


@lru_cache(maxsize=4)
def _response_pieces(shape: str) -> tuple[tuple, ...]:
    """The integrals in tau = t - t0: r = int_0^tau k exp(-k (tau - s)) u_f(t0 + s) ds."""
    if shape not in ("step", "ramp"):
        raise ValueError(f"shape must be 'step' or 'ramp', got {shape!r}")
    a, k, t0, T, t = response_symbols()
    tau, s = sp.symbols("tau s", positive=True)
    kernel = k * sp.exp(-k * (tau - s))

    def tidy(expr):  # a times a function of tau, then tau -> t - t0 (kept as a difference)
        return a * sp.factor_terms(sp.simplify(sp.expand(expr / a))).subs(tau, t - t0)

    if shape == "step":
        return ((t0, sp.oo, tidy(sp.integrate(kernel * a, (s, 0, tau)))),)
    ramp = sp.integrate(kernel * a * s / T, (s, 0, tau))
    after = sp.integrate(kernel * a * s / T, (s, 0, T)) + sp.integrate(kernel * a, (s, T, tau))
    return ((t0, t0 + T, tidy(ramp)), (t0 + T, sp.oo, tidy(after)))
