"""Identification of the dynamic coefficients of a 1- or 2-joint robot from samples of a trajectory.

**The regressor form.** The model M(q) qdd + c(q, qd) + g(q) + F_v qd = tau is linear in a few
combinations a of the physical parameters (the dynamic coefficients):

    Y(q, qd, qdd) a = tau,        Y: n x p, a: p x 1.                                     (1)

Three robot kinds (``KINDS``), each with or without viscous friction F_v qd (``friction``):

* ``"pendulum"``: one revolute joint, DH row (0, l, 0, q), the CoM on the link axis at distance d
  from the joint, inertia I about the CoM (normal to the plane), gravity g0 along -y0 (so q is the
  angle from the horizontal x0 axis):

      tau = (I + m d^2) qdd + m d g0 cos q  [+ F_v qd],
      Y = [qdd, cos q  [, qd]],        a = (I + m d^2, m d g0  [, F_v]).

* ``"2R_horizontal"``: the planar 2R of ``catalog.planar_2r`` (links l_i, CoM at d_i from joint i,
  inertias I_i) moving in a horizontal plane (gravity along the joint axes: g(q) = 0), and
  ``"2R_vertical"``: the same arm in a vertical plane, gravity g0 along -y0. With c_i = cos q_i,
  s_2 = sin q_2, c12 = cos(q1 + q2):

      a1 = I1 + m1 d1^2 + I2 + m2 (l1^2 + d2^2),  a2 = m2 l1 d2,  a3 = I2 + m2 d2^2,
      a4 = g0 (m1 d1 + m2 l1),  a5 = g0 m2 d2            (vertical plane only)
      [a6 = F_v1, a7 = F_v2]                             (with friction; a4, a5 without gravity)

      Y = [[qdd1, c2 (2 qdd1 + qdd2) - s2 (2 qd1 qd2 + qd2^2), qdd2,         c1, c12, qd1, 0  ],
           [0,    c2 qdd1 + s2 qd1^2,                        qdd1 + qdd2,  0,  c12, 0,   qd2]]

  (the columns of a4, a5 only in the vertical plane, those of F_v only with friction).

Y is not typed in: it is derived **symbolically**, once (``functools.lru_cache``), from the
Lagrangian model of ``lagrange.RobotModel.from_dh`` (M, c, g of the DH robot) plus F_v qd. Each
tau_i is written with s_i = sin q_i, c_i = cos q_i, reduced modulo s_i^2 + c_i^2 - 1 (a Groebner
remainder, so unique), and split into monomials f(q, qd, qdd) times parameter polynomials p_f; each
p_f is solved exactly (``sympy.linsolve``) as a rational combination of the a_j above, which gives
Y_ij; finally Y a - tau is checked to expand to 0. Y is lambdified for numbers.

**The stacked regressor.** Along a trajectory sampled at t_1, ..., t_N (``Trajectory``: per joint a
constant, a constant-velocity term and a sum of sines)

    q_i(t) = B_i + V_i t + sum_k A_ik sin(w_ik t),
    qd_i(t) = V_i + sum_k A_ik w_ik cos(w_ik t),   qdd_i(t) = -sum_k A_ik w_ik^2 sin(w_ik t),

    Ybar = [Y(t_1); ...; Y(t_N)]  (N n x p),      taubar = [tau(t_1); ...; tau(t_N)]  (N n),   (2)

rows ordered by sample, then joint. Its singular values s_1 >= ... >= s_p (``numpy.linalg.svd``)
give the numeric rank r = #{s_j > tol},

    tol = max(N n, p) eps max(s_1, 1)      (eps = 2.2e-16),

numpy's ``matrix_rank`` rule (s_1 max(N n, p) eps) with a floor for a Ybar made of rounding errors
only: the entries of Y are sines, cosines, velocities and accelerations of order 1, so a pendulum at
rest hanging straight down (cos q = 6e-17 in floating point) has rank 0, not 1. The 2-norm condition
number is kappa(Ybar) = s_1 / s_p (infinite when r < p).

**The least-squares estimate.**

    ahat = Ybar^# taubar = V_r S_r^{-1} U_r^T taubar,                                        (3)

the pseudoinverse from the r singular triplets above tol: for r = p it is (Ybar^T Ybar)^{-1}
Ybar^T taubar, the unique minimiser of |taubar - Ybar a|; for r < p it is the minimum-norm one among
the minimisers. The residual is e = taubar - Ybar ahat (0 up to rounding with noise-free data).
With white noise of standard deviation sigma on every torque sample, the estimate's covariance is
sigma^2 (Ybar^T Ybar)^{-1} (``standard_deviations``).

**Excitation.** Coefficients are identifiable iff r = p. A null vector v of Ybar (Ybar v = 0) means
that a and a + t v give the same taubar: only the combinations of a orthogonal to the null space are
identified. ``excitation`` returns the rank, a basis of the null space in reduced echelon form (each
vector has a 1 on one coefficient and 0 on the other pivots: a zero column gives e_j) and a reason
per null direction, found by testing which property of the samples makes Y(q, qd, qdd) v vanish
identically. Worked out for the regressors above:

    (4a) a joint at rest (q_i const, qd_i = qdd_i = 0): the columns that only multiply qd_i, qdd_i
         vanish. Pendulum: a1 (and F_v); at cos q = 0 (hanging straight down or up), a2 too. 2R
         with joint 1 at rest: a1 and F_v1 (and a4 when cos q1 = 0). 2R with joint 2 at rest:
         F_v2 only, *unless* sin q2 = 0 (arm stretched or folded): then
         Y_a2 = c2 (2 Y_a1 + Y_a3), only a1 + 2 c2 a2 and a3 + c2 a2 are identified, and the null
         direction is v = (2 c2, -1, c2, 0, ...). At a generic fixed q2 the centrifugal term
         s2 qd1^2 of tau_2 separates a2, so a1, a2, a3 all stay identifiable.
    (4b) a joint at constant velocity (qdd_i = 0, qd_i = V_i != 0): the pendulum loses a1; the 2R
         with both joints at constant velocity loses a1 and a3 (they multiply accelerations
         only), while a2 stays identifiable through s2 qd^2 (and F_v through the constant qd_i).
    (4c) the whole 2R at rest: only the gravity coefficients a4, a5 remain (rank <= 2).
    (4d) a horizontal plane is **not** an excitation failure: g(q) = 0 there, so the gravity
         coefficients are zero and dropped from the model (``2R_horizontal``); the vertical-plane
         regressor fitted to horizontal data still has independent columns c1, c12 and estimates
         a4 = a5 = 0.
    (4e) too few samples (N n < p) or samples that repeat one state: rank <= N n, or the rank of
         the distinct states; reported as "not a property of the motion law".

**Data.** taubar is generated from the true parameters **independently of Y**: Pinocchio's RNEA
(``pin.rnea``) on the model of ``pinocchio_model.PinocchioBuilder`` (gravity set in the model)
plus F_v qd, and, with a stated noise, taubar + sigma w, w ~ N(0, I) drawn from a seeded
``numpy.random.Generator`` passed in.                                                      (5)

The typical mistakes (``mistake_*``) compute a wrong answer by the wrong formula in their docstring;
the checks (``check_*``) return measured errors.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Callable

import numpy as np
import pinocchio as pin
import scipy.linalg
import sympy as sp

from helpers.robots import checks
from helpers.robots.catalog import planar_2r
from helpers.robots.dh import dh_table
from helpers.robots.lagrange import RobotModel
from helpers.robots.moving_frames import LinkInertia
from helpers.robots.parametrization import acceleration_symbols
from helpers.robots.pinocchio_model import PinocchioBuilder

#: The robot kinds of eq. (1).
KINDS = ("pendulum", "2R_horizontal", "2R_vertical")
#: The rank tolerance factor of eq. (2): tol = max(N n, p) EPS max(s_1, 1).
EPS = float(np.finfo(float).eps)
#: Relative size under which Y(x) v counts as identically zero in the reason search of ``excitation``.
NULL_RTOL = 1e-9
#: Relative spread under which a sampled signal counts as constant (a joint at rest, a constant velocity).
SIGNAL_RTOL = 1e-12

G0 = sp.Symbol("g0", nonnegative=True)
_P_l1, _P_d1, _P_m1 = sp.symbols("l1 d1 m1", positive=True)
_P_I1x, _P_I1z = sp.symbols("I_1x I_1z", positive=True)


def _joints(kind: str) -> int:
    return 1 if kind == "pendulum" else 2


def _kind(kind) -> str:
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    return kind


# ---------------------------------------------------------------------------------------------
# The symbolic regressor (1), derived once
# ---------------------------------------------------------------------------------------------


@lru_cache(maxsize=None)
def _pendulum_robot():
    table = dh_table([(0, _P_l1, 0, None)], "R")
    links = [LinkInertia(_P_m1, sp.Matrix([_P_d1 - _P_l1, 0, 0]), sp.diag(_P_I1x, _P_I1z, _P_I1z))]
    return table, links, (_P_m1, _P_l1, _P_d1, _P_I1x, _P_I1z)


@lru_cache(maxsize=None)
def _lagrange_model(kind: str) -> RobotModel:
    """M, c, g of the kind's DH robot (``RobotModel.from_dh``), gravity along -y0 (none for the horizontal 2R)."""
    if kind == "pendulum":
        table, links, _ = _pendulum_robot()
        return RobotModel.from_dh(table, links, g0=(0, -G0, 0))
    robot = planar_2r()
    return RobotModel.from_dh(robot.table, robot.links, g0=(0, -G0, 0) if kind == "2R_vertical" else None)


def _friction_symbols(n: int) -> tuple[sp.Symbol, ...]:
    return tuple(sp.Symbol(f"F_v{i + 1}", nonnegative=True) for i in range(n))


@lru_cache(maxsize=None)
def _coefficient_exprs(kind: str, friction: bool) -> tuple[sp.Expr, ...]:
    """The a_j of eq. (1) in the physical symbols (typed from the module docstring)."""
    n = _joints(kind)
    if kind == "pendulum":
        a = [_P_I1z + _P_m1 * _P_d1**2, _P_m1 * _P_d1 * G0]
    else:
        from helpers.robots.catalog import I1z, I2z, d1, d2, l1, m1, m2
        a = [I1z + m1 * d1**2 + I2z + m2 * (l1**2 + d2**2), m2 * l1 * d2, I2z + m2 * d2**2]
        if kind == "2R_vertical":
            a += [G0 * (m1 * d1 + m2 * l1), G0 * m2 * d2]
    if friction:
        a += list(_friction_symbols(n))
    return tuple(a)


def _coefficient_meanings(kind: str, friction: bool) -> tuple[str, ...]:
    if kind == "pendulum":
        m = ["I + m d^2", "m d g0"]
    else:
        m = ["I1 + m1 d1^2 + I2 + m2 (l1^2 + d2^2)", "m2 l1 d2", "I2 + m2 d2^2"]
        if kind == "2R_vertical":
            m += ["g0 (m1 d1 + m2 l1)", "g0 m2 d2"]
    if friction:
        m += ["F_v"] if kind == "pendulum" else ["F_v1", "F_v2"]
    return tuple(m)


@dataclass
class SymbolicRegressor:
    """Y(q, qd, qdd) and a(params) of eq. (1) as sympy objects, with Y a - tau = 0 checked."""

    q: tuple[sp.Symbol, ...]
    qd: tuple[sp.Symbol, ...]
    qdd: tuple[sp.Symbol, ...]
    Y: sp.Matrix  # n x p, in sin q_i, cos q_i, qd, qdd
    a: sp.Matrix  # p x 1, in the physical symbols
    tau: sp.Matrix  # n x 1, M qdd + c + g + F_v qd from the Lagrangian model
    params: tuple[sp.Symbol, ...]
    _Y_num: Callable = field(repr=False, default=None)

    def Y_display(self) -> sp.Matrix:
        """Y with sums of products of sin/cos written as cos(q1 + q2) (``sympy.trigsimp``), for statements."""
        return self.Y.applyfunc(lambda e: sp.factor_terms(sp.trigsimp(e)))


def _reduced_terms(expr: sp.Expr, q, qd, qdd) -> dict[tuple, sp.Expr]:
    """{monomial in (s_i, c_i, qd, qdd): parameter polynomial}, after s_i^2 -> 1 - c_i^2 (unique form)."""
    s = [sp.Dummy(f"s{i}") for i in range(len(q))]
    c = [sp.Dummy(f"c{i}") for i in range(len(q))]
    expr = sp.expand(sp.expand_trig(sp.sympify(expr)))
    expr = expr.xreplace({**{sp.sin(qi): si for qi, si in zip(q, s)}, **{sp.cos(qi): ci for qi, ci in zip(q, c)}})
    gens = (*s, *c, *qd, *qdd)
    if expr.has(*q):
        raise ValueError(f"tau is not polynomial in sin q_i, cos q_i: {expr}")
    params = sorted(expr.free_symbols - set(gens), key=lambda x: x.name)
    unit = [si**2 + ci**2 - 1 for si, ci in zip(s, c)]
    _, rem = sp.reduced(expr, unit, *gens, *params, order="lex")
    back = {**{si: sp.sin(qi) for qi, si in zip(q, s)}, **{ci: sp.cos(qi) for qi, ci in zip(q, c)}}
    poly = sp.Poly(rem, *gens)
    out = {}
    for mono, coeff in poly.terms():
        f = sp.Mul(*(g**e for g, e in zip(gens, mono))).xreplace(back)
        out[f] = coeff
    return out


def _as_combination(p: sp.Expr, a: tuple[sp.Expr, ...], params) -> list[sp.Expr]:
    """Rationals k with p = sum_j k_j a_j identically in the parameters (ValueError when none)."""
    k = sp.symbols(f"k0:{len(a)}")
    eq = sp.expand(p - sum(kj * aj for kj, aj in zip(k, a)))
    equations = sp.Poly(eq, *params).coeffs() if eq != 0 else []
    solutions = sp.linsolve(equations, k) if equations else {tuple(sp.S.Zero for _ in k)}
    if not solutions:
        raise ValueError(f"the torque term with coefficient {p} is not a combination of the coefficients a")
    (sol,) = solutions
    free = set().union(*(sp.sympify(x).free_symbols for x in sol)) & set(k)
    return [sp.sympify(x).xreplace({kk: 0 for kk in free}) for x in sol]


@lru_cache(maxsize=None)
def symbolic_regressor(kind: str, friction: bool = False) -> SymbolicRegressor:
    """Y and a of eq. (1), derived from the Lagrangian model (module docstring), cached."""
    kind = _kind(kind)
    mo = _lagrange_model(kind)
    n = mo.n
    q, qd = mo.q, mo.qd
    qdd = acceleration_symbols(q)
    Fv = _friction_symbols(n) if friction else (0,) * n
    tau = mo.M * sp.Matrix(qdd) + mo.c + mo.g + sp.Matrix([F * x for F, x in zip(Fv, qd)])
    tau = tau.applyfunc(sp.expand)
    a = _coefficient_exprs(kind, friction)
    params = tuple(sorted(set().union(*(x.free_symbols for x in (*tau, *a))) - set(q) - set(qd) - set(qdd),
                          key=lambda x: x.name))
    Y = sp.zeros(n, len(a))
    for i in range(n):
        for f, p in _reduced_terms(tau[i], q, qd, qdd).items():
            for j, kj in enumerate(_as_combination(p, a, params)):
                if kj != 0:
                    Y[i, j] += kj * f
    check = (Y * sp.Matrix(a) - tau).applyfunc(lambda e: sp.expand(sp.expand_trig(e)))
    check = check.applyfunc(lambda e: sp.expand(e.subs({sp.sin(x)**2: 1 - sp.cos(x)**2 for x in q})))
    if check != sp.zeros(n, 1):  # pragma: no cover - a guard on the derivation
        raise ArithmeticError(f"Y a - tau does not vanish: {check}")
    reg = SymbolicRegressor(tuple(q), tuple(qd), tuple(qdd), Y, sp.Matrix(a), tau, params)
    reg._Y_num = sp.lambdify((q, qd, qdd), list(Y), modules="numpy", cse=True)
    return reg


# ---------------------------------------------------------------------------------------------
# Data: robots, trajectories
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Regressor:
    """The regressor of eq. (1) for one robot kind, with or without viscous friction, as numbers."""

    kind: str
    friction: bool = False

    def __post_init__(self):
        _kind(self.kind)
        if not isinstance(self.friction, (bool, np.bool_)):
            raise ValueError(f"friction must be True or False, got {self.friction!r}")

    @property
    def n(self) -> int:
        """The number of joints."""
        return _joints(self.kind)

    @property
    def p(self) -> int:
        """The number of coefficients."""
        return len(_coefficient_exprs(self.kind, self.friction))

    @property
    def names(self) -> tuple[str, ...]:
        """a1, ..., ap."""
        return tuple(f"a{j + 1}" for j in range(self.p))

    @property
    def meanings(self) -> tuple[str, ...]:
        """Each a_j in the physical parameters (module docstring), as text."""
        return _coefficient_meanings(self.kind, self.friction)

    @property
    def gravity_columns(self) -> tuple[int, ...]:
        """The indices of the gravity coefficients (a2 of the pendulum, a4 and a5 of the vertical 2R)."""
        return {"pendulum": (1,), "2R_horizontal": (), "2R_vertical": (3, 4)}[self.kind]

    @property
    def friction_columns(self) -> tuple[int, ...]:
        """The indices of the friction coefficients F_v (the last n), empty without friction."""
        return tuple(range(self.p - self.n, self.p)) if self.friction else ()

    def symbolic(self) -> SymbolicRegressor:
        return symbolic_regressor(self.kind, bool(self.friction))

    def Y(self, q, qd, qdd) -> np.ndarray:
        """Y(q, qd, qdd) of eq. (1) at one state (n x p)."""
        n = self.n
        q, qd, qdd = (checks.finite_vector(x, n, name) for x, name in ((q, "q"), (qd, "qd"), (qdd, "qdd")))
        return self.stacked(q[None], qd[None], qdd[None])

    def stacked(self, Q, QD, QDD) -> np.ndarray:
        """Ybar of eq. (2): Y at the N states (rows of Q, QD, QDD, each N x n), stacked (N n x p)."""
        Q, QD, QDD = _states(Q, QD, QDD, self.n)
        N = Q.shape[0]
        values = self.symbolic()._Y_num(Q.T, QD.T, QDD.T)
        cols = np.array([np.broadcast_to(np.asarray(v, dtype=float), (N,)) for v in values])  # (n p, N)
        return cols.reshape(self.n, self.p, N).transpose(2, 0, 1).reshape(N * self.n, self.p)


def _states(Q, QD, QDD, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    out = []
    for x, name in ((Q, "Q"), (QD, "QD"), (QDD, "QDD")):
        a = checks.finite_array(x, name)
        if a.ndim == 1 and n == 1:
            a = a[:, None]
        if a.ndim != 2 or a.shape[1] != n or a.shape[0] < 1:
            raise ValueError(f"{name} must be N x {n} (one row per sample), got shape {a.shape}")
        out.append(a)
    if not out[0].shape == out[1].shape == out[2].shape:
        raise ValueError(f"Q, QD, QDD must have the same shape, got {out[0].shape}, {out[1].shape}, {out[2].shape}")
    return tuple(out)


@dataclass(frozen=True)
class Robot:
    """The physical parameters of a robot of ``kind`` (module docstring), one entry per link.

    ``m`` masses, ``d`` CoM distances from the joint, ``I`` inertias about the CoM (normal to the
    plane), ``l`` link lengths (l2 does not enter the model, only the Pinocchio geometry), ``g0``
    gravity (not used by ``2R_horizontal``), ``F_v`` viscous friction coefficients (only with
    ``friction``; zero otherwise).
    """

    kind: str
    m: tuple
    d: tuple
    I: tuple
    l: tuple
    g0: float = 9.81
    friction: bool = False
    F_v: tuple | None = None

    def __post_init__(self):
        n = _joints(_kind(self.kind))
        if not isinstance(self.friction, (bool, np.bool_)):
            raise ValueError(f"friction must be True or False, got {self.friction!r}")
        for name in ("m", "d", "I", "l"):
            object.__setattr__(self, name, tuple(float(x) for x in checks.positive_vector(getattr(self, name), n, name)))
        object.__setattr__(self, "g0", checks.nonnegative(self.g0, "g0"))
        if self.F_v is None:
            F = np.zeros(n)
        else:
            F = checks.finite_vector(np.broadcast_to(np.asarray(self.F_v, dtype=float), (n,)) if np.ndim(self.F_v) == 0
                                     else self.F_v, n, "F_v")
            if (F < 0).any():
                raise ValueError(f"F_v must be >= 0 in every entry, got {F}")
            if not self.friction and (F != 0).any():
                raise ValueError(f"F_v must be zero for a robot without friction (friction=False), got {F}")
        object.__setattr__(self, "F_v", tuple(float(x) for x in F))

    @property
    def n(self) -> int:
        return _joints(self.kind)

    @property
    def regressor(self) -> Regressor:
        return Regressor(self.kind, bool(self.friction))

    def symbol_values(self) -> dict:
        """{physical symbol: value} for the symbolic model and the Pinocchio builder."""
        from helpers.robots.catalog import I1x, I1z, I2x, I2z, d1, d2, l1, l2, m1, m2
        if self.kind == "pendulum":
            values = {_P_m1: self.m[0], _P_l1: self.l[0], _P_d1: self.d[0], _P_I1x: 0.0, _P_I1z: self.I[0]}
        else:
            values = {m1: self.m[0], m2: self.m[1], l1: self.l[0], l2: self.l[1], d1: self.d[0], d2: self.d[1],
                      I1x: 0.0, I1z: self.I[0], I2x: 0.0, I2z: self.I[1]}
        values[G0] = self.g0 if self.kind != "2R_horizontal" else 0.0
        values.update({F: v for F, v in zip(_friction_symbols(self.n), self.F_v)})
        return values


def coefficients(robot: Robot) -> np.ndarray:
    """The true a of eq. (1) from the physical parameters (the formulas of the module docstring)."""
    (m1, *m), (d1, *d), (I1, *I), (l1, *_) = robot.m, robot.d, robot.I, robot.l
    g0 = robot.g0
    if robot.kind == "pendulum":
        a = [I1 + m1 * d1**2, m1 * d1 * g0]
    else:
        m2, d2, I2 = m[0], d[0], I[0]
        a = [I1 + m1 * d1**2 + I2 + m2 * (l1**2 + d2**2), m2 * l1 * d2, I2 + m2 * d2**2]
        if robot.kind == "2R_vertical":
            a += [g0 * (m1 * d1 + m2 * l1), g0 * m2 * d2]
    if robot.friction:
        a += list(robot.F_v)
    return np.array(a, dtype=float)


@dataclass(frozen=True)
class Trajectory:
    """q_i(t) = B_i + V_i t + sum_k A_ik sin(w_ik t) (eq. 2): B, V of n entries; A, omega n x K.

    A 1-D ``A`` / ``omega`` of n entries is one sine per joint; A_ik = 0 is allowed (a joint at rest
    when also V_i = 0), every w_ik must be > 0.
    """

    B: tuple
    A: tuple
    omega: tuple
    V: tuple | None = None

    def __post_init__(self):
        B = checks.finite_vector(self.B, None, "B")
        n = B.size
        if n < 1:
            raise ValueError("B must have at least one entry (one per joint)")
        A = checks.finite_array(self.A, "A")
        W = checks.finite_array(self.omega, "omega")
        A = A.reshape(n, 1) if A.ndim <= 1 and A.size == n else A
        W = W.reshape(n, 1) if W.ndim <= 1 and W.size == n else W
        if A.ndim != 2 or A.shape[0] != n or A.shape[1] < 1:
            raise ValueError(f"A must be {n} x K (K sines per joint), got shape {np.shape(self.A)}")
        if W.shape != A.shape:
            raise ValueError(f"omega must have the shape of A {A.shape}, got {np.shape(self.omega)}")
        if (W <= 0).any():
            raise ValueError(f"omega must be > 0 in every entry, got {W.tolist()}")
        V = np.zeros(n) if self.V is None else checks.finite_vector(self.V, n, "V")
        object.__setattr__(self, "B", tuple(map(float, B)))
        object.__setattr__(self, "A", tuple(tuple(map(float, row)) for row in A))
        object.__setattr__(self, "omega", tuple(tuple(map(float, row)) for row in W))
        object.__setattr__(self, "V", tuple(map(float, V)))

    @property
    def n(self) -> int:
        return len(self.B)

    def sample(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Q, QD, QDD at the times t (each N x n), by the closed forms of eq. (2)."""
        t = sample_times(t)
        A, W = np.array(self.A), np.array(self.omega)  # n x K
        wt = W[None] * t[:, None, None]  # N x n x K
        S, C = np.sin(wt), np.cos(wt)
        Q = np.array(self.B)[None] + np.array(self.V)[None] * t[:, None] + (A[None] * S).sum(axis=2)
        QD = np.array(self.V)[None] + (A[None] * W[None] * C).sum(axis=2)
        QDD = -(A[None] * W[None] ** 2 * S).sum(axis=2)
        return Q, QD, QDD


def sample_times(t) -> np.ndarray:
    """t as a vector of N >= 1 finite sample times."""
    t = checks.finite_vector(t, None, "t")
    if t.size < 1:
        raise ValueError("t must hold at least one sample time")
    return t


# ---------------------------------------------------------------------------------------------
# Data generation (5), independent of Y
# ---------------------------------------------------------------------------------------------


@lru_cache(maxsize=None)
def _pinocchio_builder(kind: str) -> PinocchioBuilder:
    if kind == "pendulum":
        table, links, params = _pendulum_robot()
    else:
        robot = planar_2r()
        table, links, params = robot.table, robot.links, robot.params
    return PinocchioBuilder(table, links, params)


def pinocchio_model(robot: Robot) -> pin.Model:
    """The robot as a Pinocchio model, gravity g0 along -y0 (zero for ``2R_horizontal``)."""
    if not isinstance(robot, Robot):
        raise ValueError(f"robot must be a Robot, got {robot!r}")
    builder = _pinocchio_builder(robot.kind)
    model = builder.model(robot.symbol_values())
    g = robot.g0 if robot.kind != "2R_horizontal" else 0.0
    model.gravity = pin.Motion(np.array([0.0, -g, 0.0]), np.zeros(3))
    return model


@lru_cache(maxsize=32)
def _model_and_data(robot: Robot) -> tuple[pin.Model, pin.Data]:
    """``pinocchio_model`` and its data, kept for the robot (a frozen, hashable dataclass): building
    the model checks every inertia tensor with sympy, tens of milliseconds."""
    model = pinocchio_model(robot)
    return model, model.createData()


def tau_samples(robot: Robot, Q, QD, QDD, sigma: float = 0.0, rng: np.random.Generator | None = None) -> np.ndarray:
    """taubar of eq. (5): pin.rnea(q, qd, qdd) + F_v qd at each sample, stacked like Ybar, plus sigma w.

    ``sigma`` [N m] is the standard deviation of independent Gaussian noise on every torque sample,
    drawn as ``rng.normal(0, sigma, N n)``; a positive sigma needs a ``numpy.random.Generator``.
    """
    Q, QD, QDD = _states(Q, QD, QDD, robot.n)
    sigma = checks.nonnegative(sigma, "sigma")
    model, data = _model_and_data(robot)
    F = np.array(robot.F_v)
    tau = np.concatenate([np.array(pin.rnea(model, data, q, qd, qdd)) + F * qd for q, qd, qdd in zip(Q, QD, QDD)])
    if sigma > 0:
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng must be a numpy.random.Generator for noise sigma = {sigma:g}, got {rng!r}")
        tau = tau + rng.normal(0.0, sigma, tau.size)
    return tau


def tau_lagrange(robot: Robot, Q, QD, QDD) -> np.ndarray:
    """taubar from the Lagrangian model: M(q) qdd + c(q, qd) + g(q) + F_v qd (``RobotModel``, a second source)."""
    Q, QD, QDD = _states(Q, QD, QDD, robot.n)
    mo = _lagrange_model(robot.kind)
    values = robot.symbol_values()
    values = {s: values[s] for s in mo.params}
    F = np.array(robot.F_v)
    return np.concatenate([mo.M_num(q, values) @ qdd + mo.c_num(q, qd, values) + mo.g_num(q, values) + F * qd
                           for q, qd, qdd in zip(Q, QD, QDD)])


# ---------------------------------------------------------------------------------------------
# Rank, conditioning (2), least squares (3)
# ---------------------------------------------------------------------------------------------


def _matrix(Y_bar) -> np.ndarray:
    Y = checks.finite_array(Y_bar, "Y_bar")
    if Y.ndim != 2 or Y.shape[0] < 1 or Y.shape[1] < 1:
        raise ValueError(f"Y_bar must be a non-empty matrix, got shape {Y.shape}")
    return Y


def _rhs(tau_bar, rows: int) -> np.ndarray:
    return checks.finite_vector(tau_bar, rows, "tau_bar")


@dataclass(frozen=True, eq=False)
class RankInfo:
    """The SVD facts of eq. (2): singular values (descending, min(N n, p) of them), tol, rank, kappa."""

    singular_values: np.ndarray
    tolerance: float
    rank: int
    condition_number: float
    shape: tuple[int, int]


def _svd(Y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """U, s, Vt of Y (thin; Vt square p x p even when N n < p) and the rank r of eq. (2)."""
    U, s, Vt = np.linalg.svd(Y, full_matrices=Y.shape[0] < Y.shape[1])
    return U, s, Vt, int(np.sum(s > rank_tolerance(s, Y.shape)))


def rank_tolerance(singular_values, shape) -> float:
    """tol = max(N n, p) eps max(s_1, 1) of eq. (2), for a matrix of ``shape`` (N n, p)."""
    s1 = float(np.max(singular_values)) if np.size(singular_values) else 0.0
    return max(shape) * EPS * max(s1, 1.0)


def rank_info(Y_bar) -> RankInfo:
    """Rank r = #{s_j > tol}, tol = max(N n, p) eps max(s_1, 1), and kappa = s_1 / s_p (inf when r < p): eq. (2)."""
    Y = _matrix(Y_bar)
    return _rank_info(Y, np.linalg.svd(Y, compute_uv=False))


def _rank_info(Y, sv) -> RankInfo:
    tol = rank_tolerance(sv, Y.shape)
    rank = int(np.sum(sv > tol))
    p = Y.shape[1]
    cond = float(sv[0] / sv[p - 1]) if rank == p else math.inf
    return RankInfo(sv, tol, rank, cond, Y.shape)


def least_squares(Y_bar, tau_bar) -> tuple[np.ndarray, np.ndarray]:
    """ahat = Ybar^# taubar (eq. 3), minimum-norm when rank deficient, and the residual taubar - Ybar ahat."""
    Y = _matrix(Y_bar)
    return _least_squares(Y, _rhs(tau_bar, Y.shape[0]), _svd(Y))


def _least_squares(Y, tau, svd) -> tuple[np.ndarray, np.ndarray]:
    U, s, Vt, r = svd
    a_hat = Vt[:r].T @ ((U[:, :r].T @ tau) / s[:r])
    return a_hat, tau - Y @ a_hat


def standard_deviations(Y_bar, sigma: float) -> np.ndarray:
    """sigma sqrt(diag((Ybar^T Ybar)^{-1})): the standard deviations of ahat under white noise sigma (eq. 3).

    Only for a full column rank Ybar (ValueError otherwise: a non-identifiable coefficient has no
    finite variance)."""
    Y = _matrix(Y_bar)
    sigma = checks.nonnegative(sigma, "sigma")
    info = rank_info(Y)
    if info.rank < Y.shape[1]:
        raise ValueError(f"Y_bar has rank {info.rank} < {Y.shape[1]}: the estimate's covariance is not finite")
    _, s, Vt = np.linalg.svd(Y, full_matrices=False)
    cov = (Vt.T / s**2) @ Vt  # (Y^T Y)^{-1} = V S^-2 V^T
    return sigma * np.sqrt(np.diag(cov))


# ---------------------------------------------------------------------------------------------
# Excitation (4)
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class NullDirection:
    """One null vector v of Ybar (Ybar v = 0) on the coefficients, with why it is not excited.

    ``causes`` are the properties of the samples that make Y v vanish identically, each a tuple:
    ("rest", i, q_i) a joint at rest at q_i (``value_matters``: whether the direction would be
    excited at a generic rest angle), ("constant_velocity", i, qd_i), or ("samples",) when no
    property of the motion explains it (too few or repeated samples)."""

    v: np.ndarray
    coefficients: tuple[str, ...]
    causes: tuple[tuple, ...]
    value_matters: bool
    reason: str


@dataclass(frozen=True, eq=False)
class Excitation:
    """The rank of Ybar, a reduced echelon basis of its null space (k x p) and a reason per direction (eq. 4)."""

    rank: int
    n_coefficients: int
    null_space: np.ndarray
    directions: tuple[NullDirection, ...]

    @property
    def identifiable(self) -> bool:
        return self.rank == self.n_coefficients

    @property
    def not_identifiable(self) -> tuple[str, ...]:
        """The coefficients that take part in some null direction (not identifiable separately)."""
        names = []
        for d in self.directions:
            names += [x for x in d.coefficients if x not in names]
        return tuple(sorted(names, key=lambda x: int(x[1:])))


def _rref_rows(N: np.ndarray, tol: float = 1e-10) -> np.ndarray:
    """A reduced row echelon basis of the row space of N (partial pivoting), tiny entries set to 0."""
    A = np.array(N, dtype=float)
    k, p = A.shape
    row = 0
    for col in range(p):
        if row == k:
            break
        piv = row + int(np.argmax(np.abs(A[row:, col])))
        if abs(A[piv, col]) < tol:
            continue
        A[[row, piv]] = A[[piv, row]]
        A[row] /= A[row, col]
        for r in range(k):
            if r != row:
                A[r] -= A[r, col] * A[row]
        row += 1
    A = A[:row]
    A[np.abs(A) < tol] = 0.0
    return A


def _signal_facts(Q, QD, QDD) -> list[tuple]:
    """("rest", i, q_i) for a joint with constant q_i and qd_i = qdd_i = 0 at every sample,
    ("constant_velocity", i, qd_i) for qdd_i = 0 and constant qd_i != 0 (i counted from 1)."""
    facts = []
    scale = 1.0 + max(np.abs(Q).max(), np.abs(QD).max(), np.abs(QDD).max())
    tol = SIGNAL_RTOL * scale
    for i in range(Q.shape[1]):
        q, qd, qdd = Q[:, i], QD[:, i], QDD[:, i]
        if np.abs(qdd).max() <= tol:
            if np.abs(qd).max() <= tol and np.ptp(q) <= tol:
                facts.append(("rest", i + 1, float(q.mean())))
            elif np.ptp(qd) <= tol:
                facts.append(("constant_velocity", i + 1, float(qd.mean())))
    return facts


def _null_under(reg: Regressor, v: np.ndarray, facts: list[tuple], fixed_value: bool = True, states: int = 6) -> bool:
    """Whether Y(x) v = 0 at random states x that have the properties ``facts``:
    |Ybar(x) v| <= NULL_RTOL |v| max(|Ybar(x)|, 1) (the floor of eq. 2's tolerance, for the same reason)."""
    rng = np.random.default_rng(12345)  # a fixed internal probe, not data
    n = reg.n
    Q = rng.uniform(-np.pi, np.pi, (states, n))
    QD, QDD = rng.normal(size=(states, n)), rng.normal(size=(states, n))
    for fact in facts:
        if fact[0] == "rest":
            i = fact[1] - 1
            if fixed_value:
                Q[:, i] = fact[2]
            QD[:, i] = QDD[:, i] = 0.0
        elif fact[0] == "constant_velocity":
            i = fact[1] - 1
            QD[:, i], QDD[:, i] = fact[2], 0.0
    Y = reg.stacked(Q, QD, QDD)
    return float(np.linalg.norm(Y @ v)) <= NULL_RTOL * float(np.linalg.norm(v)) * max(float(np.linalg.norm(Y)), 1.0)


def _fact_text(fact: tuple, value_matters: bool) -> str:
    if fact[0] == "rest":
        text = f"joint {fact[1]} at rest (q{fact[1]} = {fact[2]:.4g} rad, qd{fact[1]} = qdd{fact[1]} = 0)"
        if value_matters:
            i, x = fact[1], fact[2]
            text += f", and at this very angle (sin q{i} = {math.sin(x):.3g}, cos q{i} = {math.cos(x):.3g})"
        return text
    if fact[0] == "constant_velocity":
        return (f"qdd{fact[1]} = 0 and qd{fact[1]} = {fact[2]:.4g} rad/s at every sample (joint {fact[1]} at constant "
                f"velocity, or sampled only where its acceleration vanishes)")
    return fact[0]


def _direction_text(v: np.ndarray, names: tuple[str, ...]) -> str:
    terms = [f"{x:+.4g} {name}" for x, name in zip(v, names) if x != 0]
    return " ".join(terms).lstrip("+")


def excitation(reg: Regressor, Q, QD, QDD) -> Excitation:
    """Rank, null space on the coefficients and a reason per null direction of Ybar (eq. 4).

    Each reduced echelon null vector v is tested (``_null_under``) against the properties found in
    the samples (``_signal_facts``): the smallest set of them under which Y(q, qd, qdd) v = 0
    identically is its cause; for a joint at rest, whether the rest angle itself matters (sin q2 = 0,
    cos q1 = 0). A direction no property explains is put down to the samples (too few: N n < p, or
    repeated states).
    """
    if not isinstance(reg, Regressor):
        raise ValueError(f"reg must be a Regressor, got {reg!r}")
    Q, QD, QDD = _states(Q, QD, QDD, reg.n)
    Y = reg.stacked(Q, QD, QDD)
    return _excitation(reg, Q, QD, QDD, Y, _svd(Y))


def _excitation(reg: Regressor, Q, QD, QDD, Y, svd) -> Excitation:
    _, s, Vt, r = svd
    N = _rref_rows(Vt[r:]) if r < reg.p else np.zeros((0, reg.p))
    facts = _signal_facts(Q, QD, QDD)
    directions = []
    for v in N:
        names = tuple(name for name, x in zip(reg.names, v) if x != 0)
        if facts and _null_under(reg, v, facts):
            kept = list(facts)
            for fact in list(kept):  # drop the properties the direction does not need
                trial = [f for f in kept if f is not fact]
                if _null_under(reg, v, trial):
                    kept = trial
            matters = any(f[0] == "rest" for f in kept) and not _null_under(reg, v, kept, fixed_value=False)
            causes = tuple(kept)
            if kept:
                why = "; ".join(_fact_text(f, matters and f[0] == "rest") for f in kept)
            else:  # pragma: no cover - Y v = 0 for every state: a dependent parametrization
                why = "the columns are dependent at every state"
        else:
            causes, matters = (("samples",),), False
            rows = Y.shape[0]
            why = (f"too few samples: N n = {rows} equations for p = {reg.p} coefficients" if rows < reg.p else
                   "not a property of the motion law: the samples are too few or repeat the same states")
        meaning = dict(zip(reg.names, reg.meanings))
        if len(names) == 1:
            j = reg.names.index(names[0])
            col = ", ".join(str(e) for e in reg.symbolic().Y[:, j])
            reason = (f"{names[0]} = {meaning[names[0]]} is not identifiable: its column of Y ({col}) is zero "
                      f"at every sample, because of: {why}")
        else:
            reason = (f"{', '.join(names)} are not identifiable separately: Ybar v = 0 for v = "
                      f"({_direction_text(v, reg.names)}), so a and a + t v give the same taubar; because of: {why}")
        directions.append(NullDirection(v, names, causes, matters, reason))
    return Excitation(r, reg.p, N, tuple(directions))


# ---------------------------------------------------------------------------------------------
# The solve
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Identification:
    """Everything eqs. (1)-(5) give for one robot, trajectory and sampling."""

    robot: Robot
    trajectory: Trajectory
    t: np.ndarray
    Q: np.ndarray
    QD: np.ndarray
    QDD: np.ndarray
    Y_bar: np.ndarray  # N n x p
    tau_bar: np.ndarray  # N n (Pinocchio + friction + noise)
    sigma: float
    rank: RankInfo
    a_true: np.ndarray
    a_hat: np.ndarray
    residual: np.ndarray
    excitation: Excitation

    @property
    def residual_norm(self) -> float:
        """|taubar - Ybar ahat|_2."""
        return float(np.linalg.norm(self.residual))

    @property
    def error(self) -> np.ndarray:
        """ahat - a."""
        return self.a_hat - self.a_true


def solve(robot: Robot, trajectory: Trajectory, t, sigma: float = 0.0,
          rng: np.random.Generator | None = None) -> Identification:
    """Sample the trajectory at t, generate taubar (eq. 5), stack Ybar (eq. 2), estimate ahat (eq. 3)
    and analyse the excitation (eq. 4)."""
    if not isinstance(robot, Robot):
        raise ValueError(f"robot must be a Robot, got {robot!r}")
    if not isinstance(trajectory, Trajectory):
        raise ValueError(f"trajectory must be a Trajectory, got {trajectory!r}")
    if trajectory.n != robot.n:
        raise ValueError(f"trajectory must have {robot.n} joints for a {robot.kind}, got {trajectory.n}")
    t = sample_times(t)
    Q, QD, QDD = trajectory.sample(t)
    reg = robot.regressor
    Y = reg.stacked(Q, QD, QDD)
    tau = tau_samples(robot, Q, QD, QDD, sigma, rng)
    svd = _svd(Y)  # one SVD for eqs. (2), (3) and (4)
    a_hat, e = _least_squares(Y, tau, svd)
    return Identification(robot, trajectory, t, Q, QD, QDD, Y, tau, float(sigma), _rank_info(Y, svd[1]),
                          coefficients(robot), a_hat, e, _excitation(reg, Q, QD, QDD, Y, svd))


# ---------------------------------------------------------------------------------------------
# Independent checks
# ---------------------------------------------------------------------------------------------


def _random_states(n: int, count: int, rng) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    return rng.uniform(-np.pi, np.pi, (count, n)), rng.normal(0, 2, (count, n)), rng.normal(0, 3, (count, n))


def check_regressor_pinocchio(robot: Robot, count: int = 20, rng=0) -> float:
    """max |Y(q, qd, qdd) a - (pin.rnea(q, qd, qdd) + F_v qd)| over ``count`` random states (eq. 1 vs Pinocchio)."""
    count = checks.count(count, "count")
    Q, QD, QDD = _random_states(robot.n, count, rng)
    return float(np.max(np.abs(robot.regressor.stacked(Q, QD, QDD) @ coefficients(robot) - tau_samples(robot, Q, QD, QDD))))


def check_regressor_lagrange(robot: Robot, count: int = 20, rng=0) -> float:
    """max |Y a - (M qdd + c + g + F_v qd)| over random states, the model's terms from ``RobotModel``."""
    count = checks.count(count, "count")
    Q, QD, QDD = _random_states(robot.n, count, rng)
    return float(np.max(np.abs(robot.regressor.stacked(Q, QD, QDD) @ coefficients(robot) - tau_lagrange(robot, Q, QD, QDD))))


def check_recovery(robot: Robot, trajectory: Trajectory, t) -> dict:
    """With noise-free Pinocchio data, max |ahat - a| and the same relative to max(1, |a_j|); the rank too."""
    result = solve(robot, trajectory, t)
    err = np.abs(result.a_hat - result.a_true)
    return {"rank": result.rank.rank, "p": robot.regressor.p, "max_error": float(err.max()),
            "max_relative_error": float(np.max(err / np.maximum(1.0, np.abs(result.a_true)))),
            "residual_norm": result.residual_norm}


def check_rank(Y_bar) -> dict:
    """The rank of eq. (2) against two other computations with the same tolerance rule: numpy's
    ``matrix_rank`` (its own SVD, given tol) and a column-pivoted QR (``scipy.linalg.qr``), counting
    |R_jj| > max(N n, p) eps max(|R_11|, 1); and the gap: the last kept and the first dropped singular
    values, relative to max(s_1, 1); kappa against ``numpy.linalg.cond``."""
    Y = _matrix(Y_bar)
    info = rank_info(Y)
    R = scipy.linalg.qr(Y, mode="r", pivoting=True)[0]
    d = np.abs(np.diag(R))
    qr_rank = int(np.sum(d > max(Y.shape) * EPS * max(float(d[0]) if d.size else 0.0, 1.0)))
    sv = info.singular_values
    scale = max(float(sv[0]), 1.0)
    kept = float(sv[info.rank - 1] / scale) if info.rank > 0 else 0.0
    dropped = float(sv[info.rank] / scale) if info.rank < sv.size else 0.0
    return {"rank": info.rank, "numpy_rank": int(np.linalg.matrix_rank(Y, tol=info.tolerance)), "qr_rank": qr_rank,
            "smallest_kept_over_scale": kept, "largest_dropped_over_scale": dropped,
            "condition_number": info.condition_number, "numpy_cond": float(np.linalg.cond(Y))}


# ---------------------------------------------------------------------------------------------
# Typical mistakes: each computes the wrong answer by the formula in its docstring
# ---------------------------------------------------------------------------------------------


def mistake_columns_swapped(Y_bar, tau_bar, i: int = 1, j: int = 2) -> np.ndarray:
    """ahat' = (Ybar P_ij)^# taubar: the regressor written with the columns i and j swapped (0-based,
    default a2 <-> a3), its estimate read in the order a1, ..., ap. For full rank this is ahat with
    entries i and j exchanged."""
    Y = _matrix(Y_bar)
    tau = _rhs(tau_bar, Y.shape[0])
    p = Y.shape[1]
    i, j = checks.count(i, "i", 0), checks.count(j, "j", 0)
    if i >= p or j >= p or i == j:
        raise ValueError(f"i and j must be two different column indices below {p}, got {i}, {j}")
    perm = list(range(p))
    perm[i], perm[j] = j, i
    return least_squares(Y[:, perm], tau)[0]


def mistake_transpose(Y_bar, tau_bar) -> np.ndarray:
    """ahat' = Ybar^T taubar: the transpose taken for the pseudoinverse (no (Ybar^T Ybar)^{-1})."""
    Y = _matrix(Y_bar)
    return Y.T @ _rhs(tau_bar, Y.shape[0])


def mistake_first_rows(Y_bar, tau_bar) -> np.ndarray:
    """ahat' = Ybar_{1:p}^# taubar_{1:p}: taubar = Ybar a solved on the first p rows only (a square
    system, no Ybar^T: the other samples are dropped). Equal to the inverse when Ybar_{1:p} is
    nonsingular, so right with noise-free data and much noisier with noise; minimum-norm otherwise."""
    Y = _matrix(Y_bar)
    tau = _rhs(tau_bar, Y.shape[0])
    p = Y.shape[1]
    if Y.shape[0] < p:
        raise ValueError(f"Y_bar has {Y.shape[0]} rows, fewer than its {p} columns")
    return least_squares(Y[:p], tau[:p])[0]


def mistake_condition_of_normal_matrix(Y_bar) -> float:
    """kappa' = s_max(Ybar^T Ybar) / s_min(Ybar^T Ybar) = kappa(Ybar)^2: the normal matrix's condition number."""
    Y = _matrix(Y_bar)
    s = np.linalg.svd(Y.T @ Y, compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0 else math.inf


def mistake_rank_as_count(Y_bar) -> int:
    """r' = p: the rank taken as the number of coefficients (columns), whatever the trajectory."""
    return int(_matrix(Y_bar).shape[1])


def _term_columns(reg: Regressor, term: str) -> tuple[int, ...]:
    if term not in ("gravity", "friction"):
        raise ValueError(f"term must be 'gravity' or 'friction', got {term!r}")
    cols = reg.gravity_columns if term == "gravity" else reg.friction_columns
    if not cols:
        which = f"{reg.kind} regressor" + ("" if reg.friction else " without friction")
        raise ValueError(f"term: the {which} has no {term} columns")
    return cols


def mistake_tau_without_term(reg: Regressor, a, Q, QD, QDD, term: str = "gravity") -> np.ndarray:
    """taubar' = Ybar a - Ybar_T a_T: the model's torque without the ``term`` ("gravity": g(q);
    "friction": F_v qd), i.e. M qdd + c (+ F_v qd) or M qdd + c + g at every sample."""
    cols = _term_columns(reg, term)
    a = checks.finite_vector(a, reg.p, "a")
    Y = reg.stacked(Q, QD, QDD)
    return Y @ a - Y[:, cols] @ a[list(cols)]


def mistake_estimate_without_term(reg: Regressor, Y_bar, tau_bar, term: str = "gravity") -> np.ndarray:
    """ahat' = Ybar_{-T}^# taubar, 0 on the T entries: the fit with the ``term``'s columns left out of
    the regressor (the model without gravity or friction), biased when that term is not zero."""
    cols = _term_columns(reg, term)
    Y = _matrix(Y_bar)
    tau = _rhs(tau_bar, Y.shape[0])
    if Y.shape[1] != reg.p:
        raise ValueError(f"Y_bar must have {reg.p} columns for this regressor, got {Y.shape[1]}")
    keep = [j for j in range(reg.p) if j not in cols]
    out = np.zeros(reg.p)
    out[keep] = least_squares(Y[:, keep], tau)[0]
    return out


#: The mistakes offered, by name.
MISTAKES = ("columns_swapped", "transpose", "first_rows", "condition_of_normal_matrix", "rank_as_count",
            "tau_without_term", "estimate_without_term")
