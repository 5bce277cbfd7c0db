"""Trajectory tracking by feedback linearization (computed torque) of a robot M(q) qdd + c(q, qd) + g(q) = tau.

**Convention.** The tracking error is the reference minus the joint position,

    e = q_d - q,        ed = qd_d - qd        (a positive e_i: joint i lags behind its reference).

**The law.** With diagonal gains K_P, K_D > 0 (one value a joint),

    tau = M(q) (qdd_d + K_D ed + K_P e) + c(q, qd) + g(q)                                   (1)

i.e. tau = M(q) a + c + g with the outer-loop acceleration a = qdd_d + K_D ed + K_P e.

**The closed loop.** Substituting (1) into the model gives M(q) (qdd - a) = 0, and M(q) is
nonsingular, so qdd = a, i.e. edd = qdd_d - qdd:

    edd + K_D ed + K_P e = 0,                                                               (2)

n decoupled linear equations edd_i + K_D,i ed_i + K_P,i e_i = 0, whatever the robot and the
reference (when M, c, g of the law are those of the robot).

**The gains.** Matching s^2 + K_D,i s + K_P,i to s^2 + 2 zeta_i w_n,i s + w_n,i^2 (natural frequency
w_n,i > 0, damping ratio zeta_i >= 0):

    K_P,i = w_n,i^2,        K_D,i = 2 zeta_i w_n,i;                                          (3)

conversely w_n,i = sqrt(K_P,i), zeta_i = K_D,i / (2 sqrt(K_P,i)). **Poles.** Two given real closed-loop
poles of joint i are the *roots* s_1, s_2 of s^2 + K_D,i s + K_P,i (so both are negative numbers
for a stable loop, e.g. s_1 = -2, s_2 = -5 rad/s): s^2 + K_D s + K_P = (s - s_1)(s - s_2) gives

    K_P,i = s_1 s_2,        K_D,i = -(s_1 + s_2)                                             (3')

(s_1 = -2, s_2 = -5: K_P = 10, K_D = 7). A double pole s_1 = s_2 = -w_n is the critically damped case.

**The error in time.** With sigma = zeta w_n, the solution of (2) for one joint from e(0) = e_0,
ed(0) = ed_0, and k = ed_0 + sigma e_0:

    under-damped  (0 <= zeta < 1), w_d = w_n sqrt(1 - zeta^2):
        e(t) = e^{-sigma t} (e_0 cos(w_d t) + k sin(w_d t) / w_d)
    critically damped (zeta = 1):
        e(t) = e^{-w_n t} (e_0 + (ed_0 + w_n e_0) t)                                       (4)
    over-damped   (zeta > 1), mu = w_n sqrt(zeta^2 - 1), poles s_1,2 = -sigma +- mu:
        e(t) = e^{-sigma t} (e_0 cosh(mu t) + k sinh(mu t) / mu)
             = ((ed_0 - s_2 e_0) e^{s_1 t} + (s_1 e_0 - ed_0) e^{s_2 t}) / (s_1 - s_2)

(zeta = 0 is the undamped oscillation e_0 cos(w_n t) + ed_0 sin(w_n t)/w_n). Its derivative, with
C(t) = cos(w_d t), 1, cosh(mu t) and S(t) = sin(w_d t)/w_d, t, sinh(mu t)/mu in the three cases and
r = w_n^2 (zeta^2 - 1) (negative, zero, positive), is

    ed(t) = -sigma e(t) + e^{-sigma t} (r e_0 S(t) + k C(t)).                               (4')

The damping regime is decided with a relative tolerance ``CRITICAL_TOLERANCE`` on |zeta - 1|; the
three formulas agree in the limit zeta -> 1, so the tolerance only names the case.

**Typical mistakes** (the ``mistake_*`` functions, one wrong formula each): the law without c, without
g, without M (M taken as the identity), K_D = 2 w_n (zeta forgotten, i.e. taken 1), K_P = w_n (not
squared), the error sign flipped (e = q - q_d in (1)), the poles' sign flipped in (3'), and the envelope
of (4) with the wrong exponent sign (e^{+sigma t}).

Everything here is numbers (numpy); M, c, g come as callables (``ModelTerms``), so any robot works:
``ModelTerms.of(RobotModel, values)`` binds a ``helpers.robots.lagrange`` model, and
``computed_torque_sim.pinocchio_terms`` a Pinocchio one.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from helpers.robots import checks

#: |zeta - 1| <= CRITICAL_TOLERANCE * max(1, zeta) names the critically damped case.
CRITICAL_TOLERANCE = 1e-9
#: The names of the three damping regimes of (4).
REGIMES = ("under-damped", "critically damped", "over-damped")


# ---------------------------------------------------------------------------------------------------
# The robot's terms
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ModelTerms:
    """M(q), c(q, qd), g(q) of one robot with numbers bound, as callables on float vectors of n entries.

    ``M(q)`` returns an n x n array, ``c(q, qd)`` and ``g(q)`` n-vectors. The law (1) takes these as
    its model: the true robot's, or an estimate M_hat, c_hat, g_hat (other parameter values).
    """

    M: Callable[[np.ndarray], np.ndarray]
    c: Callable[[np.ndarray, np.ndarray], np.ndarray]
    g: Callable[[np.ndarray], np.ndarray]
    n: int

    def __post_init__(self):
        checks.count(self.n, "n", minimum=1)
        for name in ("M", "c", "g"):
            if not callable(getattr(self, name)):
                raise ValueError(f"{name} must be a callable, got {getattr(self, name)!r}")

    @classmethod
    def of(cls, model, values) -> "ModelTerms":
        """From a ``helpers.robots.lagrange.RobotModel`` and its parameter values (its fast bound functions)."""
        return cls(model.M_function(values), model.c_function(values), model.g_function(values), model.n)

    def evaluate(self, q, qd) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M(q), c(q, qd), g(q)) as fresh float arrays, checked: shapes, finite, M symmetric positive definite."""
        n = self.n
        q, qd = checks.finite_vector(q, n, "q"), checks.finite_vector(qd, n, "qd")
        M = checks.finite_array(np.array(self.M(q), dtype=float), "M(q)", (n, n))
        c = checks.finite_vector(np.array(self.c(q, qd), dtype=float), n, "c(q, qd)")
        g = checks.finite_vector(np.array(self.g(q), dtype=float), n, "g(q)")
        if not np.allclose(M, M.T, rtol=1e-9, atol=1e-12) or np.linalg.eigvalsh(0.5 * (M + M.T)).min() <= 0:
            raise ValueError(f"M(q) must be symmetric positive definite, got {M.tolist()} at q = {q.tolist()}")
        return M, c, g


@dataclass(frozen=True)
class Reference:
    """The reference at one instant: q_d, qd_d, qdd_d (n entries each)."""

    q_d: np.ndarray
    qd_d: np.ndarray
    qdd_d: np.ndarray

    def __post_init__(self):
        q_d = checks.finite_vector(self.q_d, None, "q_d")
        object.__setattr__(self, "q_d", q_d)
        object.__setattr__(self, "qd_d", checks.finite_vector(self.qd_d, q_d.size, "qd_d"))
        object.__setattr__(self, "qdd_d", checks.finite_vector(self.qdd_d, q_d.size, "qdd_d"))

    @property
    def n(self) -> int:
        return self.q_d.size


def _gains(K_P, K_D, n: int) -> tuple[np.ndarray, np.ndarray]:
    return checks.positive_vector(K_P, n, "K_P"), checks.positive_vector(K_D, n, "K_D")


# ---------------------------------------------------------------------------------------------------
# The law (1) and the error
# ---------------------------------------------------------------------------------------------------
def tracking_error(q, qd, q_d, qd_d) -> tuple[np.ndarray, np.ndarray]:
    """(e, ed) = (q_d - q, qd_d - qd): the convention of the module docstring."""
    q_d = checks.finite_vector(q_d, None, "q_d")
    n = q_d.size
    q, qd, qd_d = checks.finite_vector(q, n, "q"), checks.finite_vector(qd, n, "qd"), checks.finite_vector(qd_d, n, "qd_d")
    return q_d - q, qd_d - qd


def outer_loop_acceleration(e, ed, qdd_d, K_P, K_D) -> np.ndarray:
    """a = qdd_d + K_D ed + K_P e, the acceleration that (1) imposes (K_P, K_D diagonals)."""
    qdd_d = checks.finite_vector(qdd_d, None, "qdd_d")
    n = qdd_d.size
    e, ed = checks.finite_vector(e, n, "e"), checks.finite_vector(ed, n, "ed")
    K_P, K_D = _gains(K_P, K_D, n)
    return qdd_d + K_D * ed + K_P * e


def tau_unchecked(M, c, g, e, ed, qdd_d, K_P, K_D) -> np.ndarray:
    """Eq. (1) on arrays, unchecked (the inner loop of a simulation): M (qdd_d + K_D ed + K_P e) + c + g."""
    return M @ (qdd_d + K_D * ed + K_P * e) + c + g


def computed_torque(terms: ModelTerms, q, qd, reference: Reference, K_P, K_D) -> np.ndarray:
    """Eq. (1): tau = M(q) (qdd_d + K_D ed + K_P e) + c(q, qd) + g(q), e = q_d - q, ed = qd_d - qd.

    ``terms`` is the model the controller uses (true or estimated); K_P, K_D are the diagonals
    (a scalar is repeated for every joint)."""
    n = _same_size(terms, reference)
    e, ed = tracking_error(q, qd, reference.q_d, reference.qd_d)
    K_P, K_D = _gains(K_P, K_D, n)
    M, c, g = terms.evaluate(q, qd)
    return tau_unchecked(M, c, g, e, ed, reference.qdd_d, K_P, K_D)


def _same_size(terms: ModelTerms, reference: Reference) -> int:
    if reference.n != terms.n:
        raise ValueError(f"reference: {reference.n} joints, but the model has {terms.n}")
    return terms.n


# ---------------------------------------------------------------------------------------------------
# The gains (3), (3')
# ---------------------------------------------------------------------------------------------------
def gains_from_frequency(omega_n, zeta, n: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Eq. (3): K_P = w_n^2, K_D = 2 zeta w_n per joint (w_n > 0, zeta >= 0; zeta = 0 gives K_D = 0,
    the undamped loop, allowed here though the law needs K_D > 0). Scalars are repeated n times."""
    omega_n, zeta = _frequency_and_damping(omega_n, zeta, n)
    return omega_n**2, 2.0 * zeta * omega_n


def _frequency_and_damping(omega_n, zeta, n: int | None) -> tuple[np.ndarray, np.ndarray]:
    if n is None:
        n = max(np.size(omega_n), np.size(zeta))
    omega_n = checks.positive_vector(omega_n, n, "omega_n")
    zeta = checks.finite_vector(np.broadcast_to(np.asarray(zeta, dtype=float), (n,)) if np.ndim(zeta) == 0 else zeta,
                                n, "zeta")
    if (zeta < 0).any():
        raise ValueError(f"zeta must be >= 0 in every entry, got {zeta}")
    return omega_n, zeta


def frequency_and_damping(K_P, K_D, n: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(w_n, zeta) = (sqrt(K_P), K_D / (2 sqrt(K_P))), the inverse of (3) (K_P > 0, K_D >= 0)."""
    n = max(np.size(K_P), np.size(K_D)) if n is None else n
    K_P = checks.positive_vector(K_P, n, "K_P")
    K_D = checks.finite_vector(np.broadcast_to(np.asarray(K_D, dtype=float), (n,)) if np.ndim(K_D) == 0 else K_D, n, "K_D")
    if (K_D < 0).any():
        raise ValueError(f"K_D must be >= 0 in every entry, got {K_D}")
    w = np.sqrt(K_P)
    return w, K_D / (2.0 * w)


def _poles(s_1, s_2) -> tuple[np.ndarray, np.ndarray]:
    n = max(np.size(s_1), np.size(s_2))
    out = []
    for name, s in (("s_1", s_1), ("s_2", s_2)):
        s = checks.finite_vector(np.broadcast_to(np.asarray(s, dtype=float), (n,)) if np.ndim(s) == 0 else s, n, name)
        if (s >= 0).any():
            raise ValueError(f"{name} must be < 0 in every entry (a pole of a stable loop, the root s of "
                             f"s^2 + K_D s + K_P), got {s}")
        out.append(s)
    return out[0], out[1]


def gains_from_poles(s_1, s_2) -> tuple[np.ndarray, np.ndarray]:
    """Eq. (3'): K_P = s_1 s_2, K_D = -(s_1 + s_2), for the real poles s_1, s_2 < 0 (the roots of
    s^2 + K_D s + K_P; e.g. -2 and -5 give K_P = 10, K_D = 7). Per joint; scalars are repeated."""
    s_1, s_2 = _poles(s_1, s_2)
    return s_1 * s_2, -(s_1 + s_2)


def damping_regime(zeta: float) -> str:
    """One of ``REGIMES``: under-damped (0 <= zeta < 1), critically damped (zeta = 1 within
    ``CRITICAL_TOLERANCE``), over-damped (zeta > 1)."""
    zeta = checks.nonnegative(zeta, "zeta")
    if abs(zeta - 1.0) <= CRITICAL_TOLERANCE * max(1.0, zeta):
        return REGIMES[1]
    return REGIMES[0] if zeta < 1.0 else REGIMES[2]


def closed_loop_poles(omega_n: float, zeta: float) -> tuple[complex, complex]:
    """The roots of s^2 + 2 zeta w_n s + w_n^2: -zeta w_n +- w_n sqrt(zeta^2 - 1) (complex when zeta < 1)."""
    w, z = checks.positive(omega_n, "omega_n"), checks.nonnegative(zeta, "zeta")
    root = w * np.sqrt(complex(z * z - 1.0))
    return complex(-z * w + root), complex(-z * w - root)


# ---------------------------------------------------------------------------------------------------
# The error in time (4), (4')
# ---------------------------------------------------------------------------------------------------
def _times(t) -> np.ndarray:
    t = checks.finite_array(t, "t")
    if (t < 0).any():
        raise ValueError(f"t must be >= 0, got {t.min()}")
    return t


def _response(t: np.ndarray, e_0: float, ed_0: float, w: float, zeta: float, envelope_sign: float = -1.0):
    """e(t), ed(t) of (4), (4'), with the envelope e^{envelope_sign sigma t} (-1: right; +1: the mistake).
    For ed the derivative is that of the formula written with this envelope."""
    sigma = zeta * w
    k = ed_0 + sigma * e_0
    regime = damping_regime(zeta)
    if regime == REGIMES[1]:
        C, S, r = np.ones_like(t), t, 0.0
    elif regime == REGIMES[0]:
        w_d = w * math.sqrt(1.0 - zeta * zeta)
        C, S, r = np.cos(w_d * t), np.sin(w_d * t) / w_d, -w_d * w_d
    else:
        mu = w * math.sqrt(zeta * zeta - 1.0)
        r = mu * mu
        if envelope_sign < 0 and mu * float(t.max(initial=0.0)) > 30.0:
            # the two exponentials of (4), without the overflow of cosh, sinh (both poles negative)
            s_1, s_2 = -sigma + mu, -sigma - mu
            A, B = (ed_0 - s_2 * e_0) / (s_1 - s_2), (s_1 * e_0 - ed_0) / (s_1 - s_2)
            E1, E2 = np.exp(s_1 * t), np.exp(s_2 * t)
            return A * E1 + B * E2, A * s_1 * E1 + B * s_2 * E2
        C, S = np.cosh(mu * t), np.sinh(mu * t) / mu
    env = np.exp(envelope_sign * sigma * t)
    e = env * (e_0 * C + k * S)
    ed = envelope_sign * sigma * e + env * (r * e_0 * S + k * C)
    return e, ed


def error_response(t, e_0: float, ed_0: float, omega_n: float, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """Eq. (4) and (4'): e(t) and ed(t) of one joint's loop edd + 2 zeta w_n ed + w_n^2 e = 0 from
    e(0) = e_0, ed(0) = ed_0, at the times t >= 0 (any shape), in whichever regime zeta >= 0 gives."""
    t = _times(t)
    e_0, ed_0 = checks.finite_number(e_0, "e_0"), checks.finite_number(ed_0, "ed_0")
    w, z = checks.positive(omega_n, "omega_n"), checks.nonnegative(zeta, "zeta")
    return _response(t, e_0, ed_0, w, z)


def error_history(t, e_0, ed_0, K_P, K_D) -> tuple[np.ndarray, np.ndarray]:
    """Eq. (4) for every joint: e(t), ed(t) of shape (len(t), n) from the gains K_P > 0, K_D >= 0 (w_n, zeta by
    the inverse of (3))."""
    t = _times(np.atleast_1d(t)).reshape(-1)
    e_0 = checks.finite_vector(e_0, None, "e_0")
    n = e_0.size
    ed_0 = checks.finite_vector(ed_0, n, "ed_0")
    w, z = frequency_and_damping(K_P, K_D, n)
    out = [_response(t, e_0[i], ed_0[i], w[i], z[i]) for i in range(n)]
    return np.column_stack([e for e, _ in out]), np.column_stack([ed for _, ed in out])


# ---------------------------------------------------------------------------------------------------
# One exercise's answer
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Solution:
    """What an exercise on (1)-(4) asks, for one state and reference (every array per joint).

    ``e_t``: the predicted e(t) of (4) at the asked times ``t`` (shape (len(t), n)), starting from the
    current e, ed (the law applied from this instant on, with the exact model)."""

    K_P: np.ndarray
    K_D: np.ndarray
    omega_n: np.ndarray
    zeta: np.ndarray
    regimes: tuple[str, ...]
    e: np.ndarray
    ed: np.ndarray
    a: np.ndarray
    M: np.ndarray
    c: np.ndarray
    g: np.ndarray
    tau: np.ndarray
    t: np.ndarray
    e_t: np.ndarray


def solve(terms: ModelTerms, q, qd, reference: Reference, omega_n, zeta, t=()) -> Solution:
    """The gains (3) from (w_n, zeta), the error, a = qdd_d + K_D ed + K_P e, M, c, g, tau of (1) at the state
    (q, qd), each joint's damping regime and, at the times ``t``, e(t) of (4) from the current e, ed."""
    n = _same_size(terms, reference)
    omega_n, zeta = _frequency_and_damping(omega_n, zeta, n)
    K_P, K_D = gains_from_frequency(omega_n, zeta, n)
    if (K_D <= 0).any():
        raise ValueError(f"zeta must be > 0 for the law (1) (K_D > 0), got {zeta}")
    e, ed = tracking_error(q, qd, reference.q_d, reference.qd_d)
    M, c, g = terms.evaluate(q, qd)
    a = reference.qdd_d + K_D * ed + K_P * e
    t = _times(np.atleast_1d(np.asarray(t, dtype=float))).reshape(-1)
    e_t = error_history(t, e, ed, K_P, K_D)[0] if t.size else np.zeros((0, n))
    return Solution(K_P, K_D, omega_n, zeta, tuple(damping_regime(z) for z in zeta), e, ed, a, M, c, g,
                    M @ a + c + g, t, e_t)


# ---------------------------------------------------------------------------------------------------
# Typical mistakes: each the wrong formula of its docstring
# ---------------------------------------------------------------------------------------------------
def _law_inputs(terms: ModelTerms, q, qd, reference: Reference, K_P, K_D):
    n = _same_size(terms, reference)
    e, ed = tracking_error(q, qd, reference.q_d, reference.qd_d)
    K_P, K_D = _gains(K_P, K_D, n)
    M, c, g = terms.evaluate(q, qd)
    return M, c, g, e, ed, reference.qdd_d, K_P, K_D


def mistake_without_c(terms: ModelTerms, q, qd, reference: Reference, K_P, K_D) -> np.ndarray:
    """The law without the velocity terms: tau = M(q) (qdd_d + K_D ed + K_P e) + g(q)."""
    M, c, g, e, ed, qdd_d, K_P, K_D = _law_inputs(terms, q, qd, reference, K_P, K_D)
    return M @ (qdd_d + K_D * ed + K_P * e) + g


def mistake_without_g(terms: ModelTerms, q, qd, reference: Reference, K_P, K_D) -> np.ndarray:
    """The law without gravity: tau = M(q) (qdd_d + K_D ed + K_P e) + c(q, qd)."""
    M, c, g, e, ed, qdd_d, K_P, K_D = _law_inputs(terms, q, qd, reference, K_P, K_D)
    return M @ (qdd_d + K_D * ed + K_P * e) + c


def mistake_without_M(terms: ModelTerms, q, qd, reference: Reference, K_P, K_D) -> np.ndarray:
    """The law with M taken as the identity: tau = qdd_d + K_D ed + K_P e + c(q, qd) + g(q)."""
    M, c, g, e, ed, qdd_d, K_P, K_D = _law_inputs(terms, q, qd, reference, K_P, K_D)
    return qdd_d + K_D * ed + K_P * e + c + g


def mistake_error_sign(terms: ModelTerms, q, qd, reference: Reference, K_P, K_D) -> np.ndarray:
    """The law with the error's sign flipped, e = q - q_d, ed = qd - qd_d:
    tau = M(q) (qdd_d + K_D (qd - qd_d) + K_P (q - q_d)) + c(q, qd) + g(q)."""
    M, c, g, e, ed, qdd_d, K_P, K_D = _law_inputs(terms, q, qd, reference, K_P, K_D)
    return M @ (qdd_d - K_D * ed - K_P * e) + c + g


def mistake_K_D_without_zeta(omega_n, zeta, n: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """K_D from w_n alone, zeta forgotten (taken 1): K_P = w_n^2, K_D = 2 w_n."""
    omega_n, _ = _frequency_and_damping(omega_n, zeta, n)
    return omega_n**2, 2.0 * omega_n


def mistake_K_P_not_squared(omega_n, zeta, n: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """K_P not squared: K_P = w_n, K_D = 2 zeta w_n."""
    omega_n, zeta = _frequency_and_damping(omega_n, zeta, n)
    return omega_n.copy(), 2.0 * zeta * omega_n


def mistake_poles_sign(s_1, s_2) -> tuple[np.ndarray, np.ndarray]:
    """The poles' sign flipped in (3'): K_P = s_1 s_2, K_D = s_1 + s_2 (negative: an unstable loop)."""
    s_1, s_2 = _poles(s_1, s_2)
    return s_1 * s_2, s_1 + s_2


def mistake_exponent_sign(t, e_0: float, ed_0: float, omega_n: float, zeta: float) -> np.ndarray:
    """e(t) of (4) with the envelope's exponent sign flipped, e^{+sigma t} for e^{-sigma t} (sigma = zeta w_n),
    the bracket kept: e^{+sigma t} (e_0 cos(w_d t) + k sin(w_d t)/w_d) under-damped, e^{+w_n t} (e_0 + (ed_0 +
    w_n e_0) t) critically damped, e^{+sigma t} (e_0 cosh(mu t) + k sinh(mu t)/mu) over-damped, k = ed_0 +
    sigma e_0; that is e^{2 sigma t} times the right e(t)."""
    t = _times(t)
    e_0, ed_0 = checks.finite_number(e_0, "e_0"), checks.finite_number(ed_0, "ed_0")
    w, z = checks.positive(omega_n, "omega_n"), checks.nonnegative(zeta, "zeta")
    e = _response(t, e_0, ed_0, w, z, envelope_sign=+1.0)[0]
    if not np.isfinite(e).all():
        raise ValueError(f"t: the wrong envelope e^(+sigma t) overflows at t = {float(t.max())}")
    return e
