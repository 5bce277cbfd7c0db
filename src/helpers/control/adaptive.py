"""Adaptive trajectory tracking (Slotine-Li) of a robot linear in its dynamic coefficients.

The robot (n joints)

    M(q) qdd + C(q, qd) qd + g(q) + F_v qd = tau,                                       (0)

has C from the Christoffel symbols, C_ij = sum_k c_ijk qd_k (``helpers.robots.lagrange``), so
that Mdot - 2C is skew-symmetric, and F_v >= 0 the viscous friction (zero but for the
``pendulum_friction`` kind). A desired trajectory q_d(t) (with qd_d, qdd_d) is tracked; with the
convention e = q_d - q,

    qd_r = qd_d + Lambda e,   qdd_r = qdd_d + Lambda ed,   s = qd_r - qd = ed + Lambda e,   (1)

(Lambda > 0; s -> 0 implies e -> 0: ed = -Lambda e + s is a stable filter). The left-hand side of
(0) evaluated on the *reference* velocity and acceleration is linear in the coefficients a:

    M(q) qdd_r + C(q, qd) qd_r + g(q) + F_v qd_r = Y(q, qd, qd_r, qdd_r) a,             (2)

Y (n x p) a regressor of known functions, a (p) constant combinations of the physical parameters.
The kinds supported here (``KINDS``; the names of their physical parameters in ``PARAMETERS``):

    pendulum           1 link, q from the downward vertical, I about the CoM at distance d:
                       M = I + m d^2,  g = m d g0 sin q;       a = (I + m d^2, m d g0)
    pendulum_friction  the same with the viscous friction F_v: a = (I + m d^2, m d g0, F_v)
    2R_horizontal      the planar 2R of ``robots.two_link`` (CoM at d_i from joint i, I_iz about it):
                       a1 = I_1z + m1 d1^2 + I_2z + m2 (l1^2 + d2^2),  a2 = m2 l1 d2,  a3 = I_2z + m2 d2^2
    2R_vertical        the same in the vertical plane (gravity g0 along -y0), also
                       a4 = g0 (m1 d1 + m2 l1),  a5 = g0 m2 d2
    PR                 the PR robot of ``robots.pr_robot`` (z down along gravity):
                       a = (m1 + m2, m2 d_c2, I_c2 + m2 d_c2^2, g0 (m1 + m2), g0 m2 d_c2)

Y is derived symbolically (``derive_regressor``): the expanded left-hand side of (2) is a
polynomial in the physical parameters, each coefficient a_l is one too, and Y solves the exact
linear system that matches their monomials; the identity (2) is then checked by expansion.

The adaptive law and the update law (Gamma symmetric positive definite, K_D > 0):

    tau = Y(q, qd, qd_r, qdd_r) a_hat + K_D s,                                           (3)
    a_hat_dot = Gamma Y^T s.                                                             (4)

**Lyapunov.** With the estimation error a_tilde = a_hat - a (a is constant, a_tilde_dot = a_hat_dot),

    V = 1/2 s^T M(q) s + 1/2 a_tilde^T Gamma^{-1} a_tilde,   Vdot = -s^T K_D s - s^T F_v s <= 0.   (5)

Step by step:
  (i)   M sdot = M qdd_r - M qdd = M qdd_r - (tau - C qd - g - F_v qd)               by (0)
             = M qdd_r + C qd_r + g + F_v qd_r - C s - F_v s - tau                  (qd = qd_r - s)
             = Y a - C s - F_v s - tau                                               by (2)
             = -Y a_tilde - (K_D + F_v) s - C s                                      by (3);
  (ii)  Vdot = s^T M sdot + 1/2 s^T Mdot s + a_tilde^T Gamma^{-1} a_hat_dot
             = -s^T Y a_tilde - s^T (K_D + F_v) s + 1/2 s^T (Mdot - 2C) s + a_tilde^T Y^T s   by (i), (4);
  (iii) s^T (Mdot - 2C) s = 0 (skew-symmetry) and s^T Y a_tilde = a_tilde^T Y^T s (a scalar), so
        Vdot = -s^T (K_D + F_v) s, which is (5) (without friction: Vdot = -s^T K_D s).
The other convention a_tilde' = a - a_hat gives the same V (a quadratic form in a_tilde) and the
same law: then M sdot = +Y a_tilde' - ..., a_tilde'_dot = -a_hat_dot, and with (4) the cross terms
cancel again; only the sign of (4) matters. With the opposite sign in (4) the two cross terms add,
Vdot = -s^T (K_D + F_v) s - 2 s^T Y a_tilde (the mistake ``mistake_update_sign``).
Barbalat: V is bounded and non-increasing, Vddot is bounded on bounded references, so s -> 0 and
e -> 0; a_hat -> a only when Y along the trajectory is persistently exciting
(``adaptive_sim.excitation``).

``V_dot_residual`` recomputes Vdot along the closed loop (0)-(4) symbolically (chain rule over
q, qd, q_d, qd_d, a_hat) and returns Vdot + s^T (K_D + F_v) s, simplified: zero when (5) holds.

Typical mistakes (one function each, same arguments as ``solve``; each returns the ``AdaptiveStep``
of its wrong formula): Y with qd and qdd_d for qd_r and qdd_r, the update law's sign flipped,
tau without K_D s, e = q - q_d throughout (1), and Y a with C qd for C qd_r (``mistakes_for(kind)``
leaves out those that coincide with the right answer for a kind: C qd for a 1-link robot, C = 0).

Symbolic work happens once per kind (``functools.lru_cache``); numeric calls evaluate lambdified
functions only.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from typing import Callable

import numpy as np
import sympy as sp

from sympy.simplify.fu import TR10i

from helpers.robots import checks
from helpers.robots.lagrange import RobotModel, mass_matrix_time_derivative

KINDS = ("pendulum", "pendulum_friction", "2R_horizontal", "2R_vertical", "PR")

#: The names of each kind's physical parameters (the keys of ``values``).
PARAMETERS = {
    "pendulum": ("m", "d", "I", "g0"),
    "pendulum_friction": ("m", "d", "I", "g0", "F_v"),
    "2R_horizontal": ("m1", "m2", "d1", "d2", "I_1z", "I_2z", "l1"),
    "2R_vertical": ("m1", "m2", "d1", "d2", "I_1z", "I_2z", "l1", "g0"),
    "PR": ("m1", "m2", "d_c2", "I_c2", "g0"),
}
#: Parameters that may be zero (no gravity, no friction); every other one must be > 0.
_MAY_BE_ZERO = ("g0", "F_v")


def _kind(kind: str) -> str:
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
    return kind


# -------------------------------------------------------------------------------------------------
# Symbolic: the model (0) and the regressor (2)
# -------------------------------------------------------------------------------------------------
def _robot(kind: str):
    """(RobotModel, F_v matrix, {name: symbol}, the coefficients a) of one kind."""
    if kind.startswith("pendulum"):
        q, qd = sp.symbols("q1", real=True), sp.symbols("qd1", real=True)
        m, d, I, g0 = sp.symbols("m d I g0", positive=True)
        T = sp.Rational(1, 2) * (I + m * d**2) * qd**2
        U = -m * g0 * d * sp.cos(q)  # q from the downward vertical
        model = RobotModel.from_energies(T, U, (q,), (qd,), (m, d, I, g0))
        symbols = {"m": m, "d": d, "I": I, "g0": g0}
        a = [I + m * d**2, m * d * g0]
        F = sp.zeros(1, 1)
        if kind == "pendulum_friction":
            F_v = sp.Symbol("F_v", positive=True)
            symbols["F_v"], F = F_v, sp.Matrix([[F_v]])
            a.append(F_v)
        return model, F, symbols, tuple(a)
    if kind.startswith("2R"):
        from helpers.robots import two_link

        model = two_link.model()
        symbols = {s.name: s for s in model.params}
        if kind == "2R_horizontal":
            g0 = symbols.pop("g0")
            model = RobotModel(model.q, model.qd, model.M, model.c.subs(g0, 0), model.g.subs(g0, 0).applyfunc(sp.expand),
                               model.S, tuple(symbols.values()))
        m1, m2, d1, d2, I1, I2, l1 = (symbols[k] for k in ("m1", "m2", "d1", "d2", "I_1z", "I_2z", "l1"))
        a = [I1 + m1 * d1**2 + I2 + m2 * (l1**2 + d2**2), m2 * l1 * d2, I2 + m2 * d2**2]
        if kind == "2R_vertical":
            g0 = symbols["g0"]
            a += [g0 * (m1 * d1 + m2 * l1), g0 * m2 * d2]
        return model, sp.zeros(2, 2), symbols, tuple(a)
    from helpers.robots.pr_robot import pr_model

    model = pr_model()
    symbols = {s.name: s for s in model.params}
    m1, m2, d, I, g0 = (symbols[k] for k in ("m1", "m2", "d_c2", "I_c2", "g0"))
    a = (m1 + m2, m2 * d, I + m2 * d**2, g0 * (m1 + m2), g0 * m2 * d)
    return model, sp.zeros(2, 2), symbols, a


def canonical(expr, q) -> sp.Expr:
    """expr with sines and cosines of sums expanded and sin(q_i)^2 replaced by 1 - cos(q_i)^2, expanded:
    a unique form of a polynomial in sin q_i, cos q_i (so that an identity holds iff this is 0)."""
    expr = sp.expand(sp.sympify(expr), trig=True)
    rules = {sp.sin(qi) ** 2: 1 - sp.cos(qi) ** 2 for qi in q}
    for _ in range(8):  # sin^4 = (sin^2)^2 ... until no sin(q_i)^2 is left
        new = sp.expand(expr.subs(rules))
        if new == expr:
            break
        expr = new
    return expr


def _compact(expr) -> sp.Expr:
    """cos a cos b - sin a sin b -> cos(a + b) and the like (``fu.TR10i``), for a readable Y."""
    return TR10i(expr)


def derive_regressor(E: sp.Matrix, a, params, q=()) -> sp.Matrix:
    """The Y of E = Y a (eq. (2)), with E a column polynomial in ``params`` and a the coefficients.

    E is first put in the ``canonical`` form in the joint variables ``q``; then E_i = sum_mu
    phi_i,mu mu(params) over monomials mu, and a_l = sum_mu K_l,mu mu(params) with K rational; Y_i
    is the exact solution of Y_i K = phi_i, Y_i = phi_i K^T (K K^T)^{-1}, its entries compacted by
    ``TR10i``. ValueError when E is not in the span of the a_l (E - Y a, in canonical form, is not 0)."""
    params, q = tuple(params), tuple(q)
    a = [sp.expand(x) for x in a]
    monomials, K_rows = {}, []
    for al in a:
        poly = sp.Poly(al, *params)
        row = {}
        for mono, coeff in poly.terms():
            if not coeff.is_Rational:
                raise ValueError(f"a: the coefficient {al} is not a polynomial with rational coefficients")
            row[monomials.setdefault(mono, len(monomials))] = coeff
        K_rows.append(row)
    E = sp.Matrix(E).applyfunc(lambda x: canonical(x, q))
    phis = []
    for Ei in E:
        poly = sp.Poly(Ei, *params)
        phi = {}
        for mono, coeff in poly.terms():
            if mono not in monomials:
                raise ValueError(f"E is not linear in the coefficients a: its monomial "
                                 f"{sp.Mul(*[p**k for p, k in zip(params, mono)])} is in no a_l")
            phi[monomials[mono]] = coeff
        phis.append(phi)
    K = sp.Matrix(len(a), len(monomials), lambda l, j: K_rows[l].get(j, 0))
    if K.rank() < len(a):
        raise ValueError("a: the coefficients are not linearly independent")
    P = K.T * (K * K.T).inv()  # exact rationals
    Y = sp.Matrix(len(E), len(a), lambda i, l: _compact(sp.factor_terms(sp.expand(
        sum((c * P[j, l] for j, c in phis[i].items()), sp.Integer(0))))))
    if (E - Y * sp.Matrix(a)).applyfunc(lambda x: canonical(x, q)) != sp.zeros(len(E), 1):
        raise ValueError("E is not linear in the coefficients a (E - Y a does not vanish)")
    return Y


@dataclass(frozen=True)
class AdaptiveModel:
    """One kind's model (0), regressor (2) and coefficients, symbolic and lambdified.

    ``q``, ``qd``, ``qd_r``, ``qdd_r``: symbol tuples; ``names``/``params``: the physical parameters;
    ``M``, ``C`` (Christoffel), ``g``, ``F`` (viscous friction, n x n): sympy matrices in q, qd and the
    params; ``Y``: n x p in (q, qd, qd_r, qdd_r); ``a``: the p coefficients in the params;
    ``Y_C_qd``: the regressor of the wrong expression M qdd_r + C qd + g + F qd_r (a mistake).
    """

    kind: str
    q: tuple
    qd: tuple
    qd_r: tuple
    qdd_r: tuple
    names: tuple
    params: tuple
    M: sp.Matrix
    C: sp.Matrix
    g: sp.Matrix
    F: sp.Matrix
    Y: sp.Matrix
    a: tuple
    Y_C_qd: sp.Matrix
    _f: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def n(self) -> int:
        return len(self.q)

    @property
    def p(self) -> int:
        return len(self.a)

    def values(self, values) -> list[float]:
        """The physical parameter values in the order of ``names``, from {name: number}; each checked
        (> 0, or >= 0 for g0 and F_v)."""
        if not isinstance(values, dict):
            raise ValueError(f"values must be a dict {{name: number}} for {self.names}, got {values!r}")
        missing = [k for k in self.names if k not in values]
        if missing:
            raise ValueError(f"values: missing {missing} (the {self.kind} needs {self.names})")
        return [checks.nonnegative(values[k], f"values[{k}]") if k in _MAY_BE_ZERO
                else checks.positive(values[k], f"values[{k}]") for k in self.names]

    def _lambda(self, key, args, expr):
        if key not in self._f:
            self._f[key] = sp.lambdify(args, list(expr), "math", cse=True)
        return self._f[key]

    def Y_unchecked(self, q, qd, qd_r, qdd_r) -> np.ndarray:
        """Y(q, qd, qd_r, qdd_r) of (2), n x p, without input checks (for loops)."""
        f = self._lambda("Y", (self.q, self.qd, self.qd_r, self.qdd_r), self.Y)
        return np.array(f(q, qd, qd_r, qdd_r), dtype=float).reshape(self.n, self.p)

    def Y_num(self, q, qd, qd_r, qdd_r) -> np.ndarray:
        """Y(q, qd, qd_r, qdd_r) of (2), n x p, the lambdified regressor."""
        n = self.n
        return self.Y_unchecked(checks.finite_vector(q, n, "q"), checks.finite_vector(qd, n, "qd"),
                                checks.finite_vector(qd_r, n, "qd_r"), checks.finite_vector(qdd_r, n, "qdd_r"))

    def Y_C_qd_num(self, q, qd, qd_r, qdd_r) -> np.ndarray:
        """The regressor of M qdd_r + C(q, qd) qd + g + F_v qd_r (``mistake_C_times_qd``), n x p."""
        f = self._lambda("YCqd", (self.q, self.qd, self.qd_r, self.qdd_r), self.Y_C_qd)
        return np.array(f(q, qd, qd_r, qdd_r), dtype=float).reshape(self.n, self.p)

    def a_num(self, values) -> np.ndarray:
        """The coefficients a of (2) for the physical parameter values {name: number}."""
        f = self._lambda("a", (self.params,), self.a)
        return np.array(f(self.values(values)), dtype=float)

    def terms(self, values) -> tuple[Callable, Callable, Callable, np.ndarray]:
        """(M(q), C(q, qd), g(q), F_v) of (0) with the parameter values bound, for loops (no checks)."""
        p = self.values(values)
        n = self.n
        fM = self._lambda("M", (self.q, self.params), self.M)
        fC = self._lambda("C", (self.q, self.qd, self.params), self.C)
        fg = self._lambda("g", (self.q, self.params), self.g)
        F = np.array(self._lambda("F", (self.params,), self.F)(p), dtype=float).reshape(n, n)
        return (lambda q: np.array(fM(q, p), dtype=float).reshape(n, n),
                lambda q, qd: np.array(fC(q, qd, p), dtype=float).reshape(n, n),
                lambda q: np.array(fg(q, p), dtype=float), F)


def _symbols(name: str, n: int) -> tuple:
    return tuple(sp.symbols(f"{name}1:{n + 1}", real=True))


@lru_cache(maxsize=None)
def model(kind: str) -> AdaptiveModel:
    """The ``AdaptiveModel`` of a kind (derived once)."""
    kind = _kind(kind)
    robot, F, symbols, a = _robot(kind)
    n = robot.n
    q, qd = tuple(robot.q), tuple(robot.qd)
    qd_r, qdd_r = _symbols("qd_r", n), _symbols("qdd_r", n)
    C = robot.S.applyfunc(sp.expand)
    names = PARAMETERS[kind]
    params = tuple(symbols[k] for k in names)
    M, g = (X.applyfunc(lambda x: canonical(x, q)) for X in (robot.M, robot.g))
    vr, ar = sp.Matrix(qd_r), sp.Matrix(qdd_r)
    Y = derive_regressor(M * ar + C * vr + g + F * vr, a, params, q)
    Y_C_qd = derive_regressor(M * ar + C * sp.Matrix(qd) + g + F * vr, a, params, q)
    g = g.applyfunc(_compact)
    return AdaptiveModel(kind, q, qd, qd_r, qdd_r, names, params, M, C, g, F, Y, a, Y_C_qd)


def regressor(kind: str) -> tuple[sp.Matrix, tuple, dict]:
    """(2): (Y as a sympy Matrix, a as a tuple of expressions of the physical parameters, the symbols
    {"q", "qd", "qd_r", "qdd_r": tuples, "params": {name: symbol}}). Numeric: ``model(kind).Y_num``."""
    mo = model(kind)
    return mo.Y, mo.a, {"q": mo.q, "qd": mo.qd, "qd_r": mo.qd_r, "qdd_r": mo.qdd_r,
                        "params": dict(zip(mo.names, mo.params))}


def regressor_residual(kind: str) -> sp.Matrix:
    """Y a - (M qdd_r + C qd_r + g + F_v qd_r), expanded: the zero vector when (2) holds."""
    mo = model(kind)
    vr, ar = sp.Matrix(mo.qd_r), sp.Matrix(mo.qdd_r)
    return (mo.Y * sp.Matrix(mo.a) - (mo.M * ar + mo.C * vr + mo.g + mo.F * vr)).applyfunc(lambda x: canonical(x, mo.q))


def skew_symmetry_residual(kind: str) -> sp.Matrix:
    """N + N^T with N = Mdot - 2C: the zero matrix when N is skew-symmetric (the step (iii) of (5))."""
    mo = model(kind)
    N = mass_matrix_time_derivative(mo.M, mo.q, mo.qd) - 2 * mo.C
    return (N + N.T).applyfunc(lambda x: canonical(x, mo.q))


# -------------------------------------------------------------------------------------------------
# Symbolic: the Lyapunov proof (5)
# -------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ClosedLoopSymbols:
    """The symbols of the closed loop: desired q_d, qd_d, qdd_d, the estimates a_hat and the
    diagonal gains Lambda, K_D (n) and Gamma (p), and the expressions of (1), (3), (4) and V."""

    q_d: tuple
    qd_d: tuple
    qdd_d: tuple
    a_hat: tuple
    Lambda: sp.Matrix
    K_D: sp.Matrix
    Gamma: sp.Matrix
    e: sp.Matrix
    s: sp.Matrix
    qd_r: sp.Matrix
    qdd_r: sp.Matrix
    Y: sp.Matrix
    tau: sp.Matrix
    a_hat_dot: sp.Matrix
    V: sp.Expr


@lru_cache(maxsize=None)
def closed_loop_symbols(kind: str) -> ClosedLoopSymbols:
    """(1), (3), (4) and V of (5) in sympy, with diagonal symbolic gains Lambda, K_D, Gamma > 0."""
    mo = model(kind)
    n, p = mo.n, mo.p
    q_d, qd_d, qdd_d = _symbols("q_d", n), _symbols("qd_d", n), _symbols("qdd_d", n)
    a_hat = _symbols("a_hat", p)
    Lam = sp.diag(*sp.symbols(f"Lambda1:{n + 1}", positive=True))
    K_D = sp.diag(*sp.symbols(f"K_D1:{n + 1}", positive=True))
    Gam = sp.diag(*sp.symbols(f"Gamma1:{p + 1}", positive=True))
    q, qd = sp.Matrix(mo.q), sp.Matrix(mo.qd)
    e = sp.Matrix(q_d) - q
    ed = sp.Matrix(qd_d) - qd
    qd_r = sp.Matrix(qd_d) + Lam * e
    qdd_r = sp.Matrix(qdd_d) + Lam * ed
    s = qd_r - qd
    Y = mo.Y.subs({**dict(zip(mo.qd_r, qd_r)), **dict(zip(mo.qdd_r, qdd_r))}, simultaneous=True)
    tau = Y * sp.Matrix(a_hat) + K_D * s
    a_hat_dot = Gam * Y.T * s
    a_tilde = sp.Matrix(a_hat) - sp.Matrix(mo.a)
    V = sp.Rational(1, 2) * ((s.T * mo.M * s)[0] + (a_tilde.T * Gam.inv() * a_tilde)[0])
    return ClosedLoopSymbols(q_d, qd_d, qdd_d, a_hat, Lam, K_D, Gam, e, s, qd_r, qdd_r, Y, tau, a_hat_dot, V)


@lru_cache(maxsize=None)
def V_dot_residual(kind: str, method: str = "polynomial", update_sign: int = 1) -> sp.Expr:
    """Vdot along the closed loop (0)-(4) plus s^T (K_D + F_v) s, simplified: zero when (5) holds.

    Vdot = dV/dq qd + dV/dqd qdd + dV/dq_d qd_d + dV/dqd_d qdd_d + dV/da_hat a_hat_dot, with
    a_hat_dot from (4) and qdd from (0) under the law (3); the numerator is put in the ``canonical``
    form (sin q_i^2 = 1 - cos q_i^2 is the only identity used, sums of angles expanded):

    ``method="inverse"``:    qdd = M^{-1} (tau - C qd - g - F_v qd) = adj(M) (...) / det M, and the
                             residual is (numerator in canonical form) / det M;

    ``update_sign=-1`` runs the proof with the flipped update law a_hat_dot = -Gamma Y^T s
    (``mistake_update_sign``): the cross terms add, and the residual is -2 s^T Y a_tilde, not 0.
    ``method="polynomial"``: dV/dqd = -M s (checked: ValueError otherwise), so the acceleration
                             enters only as dV/dqd qdd = -s^T (tau - C qd - g - F_v qd): no M^{-1}.
    """
    if method not in ("polynomial", "inverse"):
        raise ValueError(f"method must be 'polynomial' or 'inverse', got {method!r}")
    if update_sign not in (1, -1):
        raise ValueError(f"update_sign must be +1 or -1, got {update_sign!r}")
    mo, cl = model(kind), closed_loop_symbols(kind)
    qd = sp.Matrix(mo.qd)
    rhs = cl.tau - mo.C * qd - mo.g - mo.F * qd  # = M qdd
    V = cl.V
    dV_dqd = sp.Matrix([sp.diff(V, v) for v in mo.qd])
    pairs = [*zip(mo.q, qd), *zip(cl.q_d, cl.qd_d), *zip(cl.qd_d, cl.qdd_d), *zip(cl.a_hat, update_sign * cl.a_hat_dot)]
    rest = sum((sp.diff(V, x) * xdot for x, xdot in pairs), sp.Integer(0)) + (cl.s.T * (cl.K_D + mo.F) * cl.s)[0]
    if method == "polynomial":
        if (dV_dqd + mo.M * cl.s).applyfunc(lambda x: canonical(x, mo.q)) != sp.zeros(mo.n, 1):
            raise ValueError("V: dV/dqd != -M s")
        return canonical(rest - (cl.s.T * rhs)[0], mo.q)
    det = canonical(mo.M.det(method="berkowitz"), mo.q)  # qdd = adj(M) rhs / det M
    numerator = canonical(rest * det + (dV_dqd.T * mo.M.adjugate() * rhs)[0], mo.q)
    return sp.Integer(0) if numerator == 0 else sp.cancel(numerator / det)


# -------------------------------------------------------------------------------------------------
# Numbers at an instant: (1), (3), (4)
# -------------------------------------------------------------------------------------------------
def gain_matrix(G, n: int, name: str) -> np.ndarray:
    """A gain as an n x n symmetric positive definite matrix: a scalar (times I), n diagonal entries, or
    the matrix itself; a ValueError naming it otherwise."""
    if np.ndim(G) == 0:
        return checks.positive(G, name) * np.eye(n)
    A = checks.finite_array(G, name)
    if A.ndim == 1:
        return np.diag(checks.positive_vector(A, n, name))
    if A.shape != (n, n):
        raise ValueError(f"{name} must be a scalar, {n} entries or a {n}x{n} matrix, got shape {A.shape}")
    if not np.allclose(A, A.T, rtol=1e-12, atol=1e-12) or np.linalg.eigvalsh(0.5 * (A + A.T)).min() <= 0:
        raise ValueError(f"{name} must be symmetric positive definite, got {A.tolist()}")
    return A


def reference_velocity(qd_d, Lambda, e) -> np.ndarray:
    """(1): qd_r = qd_d + Lambda e."""
    return np.asarray(qd_d, dtype=float) + np.asarray(Lambda, dtype=float) @ np.asarray(e, dtype=float)


def reference_acceleration(qdd_d, Lambda, ed) -> np.ndarray:
    """(1): qdd_r = qdd_d + Lambda ed."""
    return np.asarray(qdd_d, dtype=float) + np.asarray(Lambda, dtype=float) @ np.asarray(ed, dtype=float)


def adaptive_torque(Y, a_hat, K_D, s) -> np.ndarray:
    """(3): tau = Y a_hat + K_D s."""
    return np.asarray(Y, dtype=float) @ np.asarray(a_hat, dtype=float) + np.asarray(K_D, dtype=float) @ np.asarray(s, dtype=float)


def update_law(Y, s, Gamma) -> np.ndarray:
    """(4): a_hat_dot = Gamma Y^T s."""
    return np.asarray(Gamma, dtype=float) @ (np.asarray(Y, dtype=float).T @ np.asarray(s, dtype=float))


def lyapunov_value(M, s, a_tilde, Gamma) -> float:
    """V of (5): 1/2 s^T M s + 1/2 a_tilde^T Gamma^{-1} a_tilde, a_tilde = a_hat - a."""
    s, a_tilde = np.asarray(s, dtype=float), np.asarray(a_tilde, dtype=float)
    return float(0.5 * s @ np.asarray(M, dtype=float) @ s + 0.5 * a_tilde @ np.linalg.solve(Gamma, a_tilde))


@dataclass(frozen=True)
class AdaptiveStep:
    """Every quantity of (1), (3), (4) at one instant (``Y`` is n x p)."""

    e: np.ndarray
    ed: np.ndarray
    qd_r: np.ndarray
    qdd_r: np.ndarray
    s: np.ndarray
    Y: np.ndarray
    tau: np.ndarray
    a_hat_dot: np.ndarray


@dataclass(frozen=True)
class _Inputs:
    mo: AdaptiveModel
    q: np.ndarray
    qd: np.ndarray
    q_d: np.ndarray
    qd_d: np.ndarray
    qdd_d: np.ndarray
    a_hat: np.ndarray
    Lambda: np.ndarray
    K_D: np.ndarray
    Gamma: np.ndarray


def _inputs(kind, q, qd, q_d, qd_d, qdd_d, a_hat, Lambda, K_D, Gamma) -> _Inputs:
    mo = model(kind)
    n, p = mo.n, mo.p
    vec = lambda x, name: checks.finite_vector(x, n, name)  # noqa: E731
    return _Inputs(mo, vec(q, "q"), vec(qd, "qd"), vec(q_d, "q_d"), vec(qd_d, "qd_d"), vec(qdd_d, "qdd_d"),
                   checks.finite_vector(a_hat, p, "a_hat"), gain_matrix(Lambda, n, "Lambda"),
                   gain_matrix(K_D, n, "K_D"), gain_matrix(Gamma, p, "Gamma"))


def _step(x: _Inputs, e, ed, regressor_of=None) -> AdaptiveStep:
    qd_r = reference_velocity(x.qd_d, x.Lambda, e)
    qdd_r = reference_acceleration(x.qdd_d, x.Lambda, ed)
    s = qd_r - x.qd
    Y = (regressor_of or x.mo.Y_unchecked)(x.q, x.qd, qd_r, qdd_r)
    return AdaptiveStep(e, ed, qd_r, qdd_r, s, Y, adaptive_torque(Y, x.a_hat, x.K_D, s), update_law(Y, s, x.Gamma))


def solve(kind: str, q, qd, q_d, qd_d, qdd_d, a_hat, Lambda, K_D, Gamma) -> AdaptiveStep:
    """(1), (2), (3), (4) at one instant: e = q_d - q, ed, qd_r, qdd_r, s, Y(q, qd, qd_r, qdd_r),
    tau = Y a_hat + K_D s and a_hat_dot = Gamma Y^T s. Gains: ``gain_matrix`` (scalar, diagonal or matrix)."""
    x = _inputs(kind, q, qd, q_d, qd_d, qdd_d, a_hat, Lambda, K_D, Gamma)
    return _step(x, x.q_d - x.q, x.qd_d - x.qd)


# -------------------------------------------------------------------------------------------------
# Typical mistakes
# -------------------------------------------------------------------------------------------------
def mistake_Y_without_qd_r(kind: str, q, qd, q_d, qd_d, qdd_d, a_hat, Lambda, K_D, Gamma) -> AdaptiveStep:
    """"Y without qd_r": the regressor of computed torque, Y' = Y(q, qd, qd, qdd_d), in both laws:
    tau = Y' a_hat + K_D s, a_hat_dot = Gamma Y'^T s (e, qd_r, qdd_r, s as in (1))."""
    x = _inputs(kind, q, qd, q_d, qd_d, qdd_d, a_hat, Lambda, K_D, Gamma)
    return _step(x, x.q_d - x.q, x.qd_d - x.qd, lambda q_, qd_, _v, _w: x.mo.Y_unchecked(q_, qd_, qd_, x.qdd_d))


def mistake_update_sign(kind: str, q, qd, q_d, qd_d, qdd_d, a_hat, Lambda, K_D, Gamma) -> AdaptiveStep:
    """The update law's sign flipped: a_hat_dot = -Gamma Y^T s (everything else as in ``solve``)."""
    right = solve(kind, q, qd, q_d, qd_d, qdd_d, a_hat, Lambda, K_D, Gamma)
    return AdaptiveStep(right.e, right.ed, right.qd_r, right.qdd_r, right.s, right.Y, right.tau, -right.a_hat_dot)


def mistake_no_damping(kind: str, q, qd, q_d, qd_d, qdd_d, a_hat, Lambda, K_D, Gamma) -> AdaptiveStep:
    """The law without K_D s: tau = Y a_hat (everything else as in ``solve``)."""
    right = solve(kind, q, qd, q_d, qd_d, qdd_d, a_hat, Lambda, K_D, Gamma)
    tau = right.Y @ np.asarray(a_hat, dtype=float)
    return AdaptiveStep(right.e, right.ed, right.qd_r, right.qdd_r, right.s, right.Y, tau, right.a_hat_dot)


def mistake_error_sign(kind: str, q, qd, q_d, qd_d, qdd_d, a_hat, Lambda, K_D, Gamma) -> AdaptiveStep:
    """The sign of e flipped, e' = q - q_d, kept through (1): qd_r' = qd_d + Lambda e',
    qdd_r' = qdd_d + Lambda ed', s' = ed' + Lambda e' (= -s), Y' = Y(q, qd, qd_r', qdd_r'),
    tau = Y' a_hat + K_D s', a_hat_dot = Gamma Y'^T s'."""
    x = _inputs(kind, q, qd, q_d, qd_d, qdd_d, a_hat, Lambda, K_D, Gamma)
    e, ed = x.q - x.q_d, x.qd - x.qd_d
    qd_r = reference_velocity(x.qd_d, x.Lambda, e)
    qdd_r = reference_acceleration(x.qdd_d, x.Lambda, ed)
    s = ed + x.Lambda @ e
    Y = x.mo.Y_unchecked(x.q, x.qd, qd_r, qdd_r)
    return AdaptiveStep(e, ed, qd_r, qdd_r, s, Y, adaptive_torque(Y, x.a_hat, x.K_D, s), update_law(Y, s, x.Gamma))


def mistake_C_times_qd(kind: str, q, qd, q_d, qd_d, qdd_d, a_hat, Lambda, K_D, Gamma) -> AdaptiveStep:
    """Y a with C qd instead of C qd_r: Y' the regressor of M qdd_r + C(q, qd) qd + g + F_v qd_r
    (Y' a = that), in both laws: tau = Y' a_hat + K_D s, a_hat_dot = Gamma Y'^T s."""
    x = _inputs(kind, q, qd, q_d, qd_d, qdd_d, a_hat, Lambda, K_D, Gamma)
    return _step(x, x.q_d - x.q, x.qd_d - x.qd, x.mo.Y_C_qd_num)


#: The mistakes by name: each takes the arguments of ``solve`` and returns the wrong ``AdaptiveStep``.
MISTAKES = {
    "Y_without_qd_r": mistake_Y_without_qd_r,
    "update_sign": mistake_update_sign,
    "no_damping": mistake_no_damping,
    "error_sign": mistake_error_sign,
    "C_times_qd": mistake_C_times_qd,
}


def mistakes_for(kind: str) -> dict[str, Callable]:
    """The mistakes that give a wrong answer for this kind: all but ``C_times_qd`` for a 1-link
    robot, whose C is zero (C qd = C qd_r = 0, the mistake is no mistake there)."""
    mo = model(kind)
    return {k: f for k, f in MISTAKES.items() if not (k == "C_times_qd" and mo.C == sp.zeros(mo.n, mo.n))}
