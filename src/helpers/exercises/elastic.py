"""Family ex3: regulation of a planar robot with elastic joints, by PD on the motors (+ gravity compensation).

A planar 1R-3R arm (``robots.elastic.planar_elastic``: links from the DH table, joints of stiffness
K, motors of inertia B_m), in a horizontal plane or in a vertical one under gravity, with one of

- ``PD``: u = K_P (theta_d - theta) - K_D theta_dot, theta_d = q_d (the exam's law (4));
- ``PD+g``: the same plus the constant u_0 = g(q_d), with theta_d = q_d + K^{-1} g(q_d) (gravity only).

Asked: the equilibrium (q_e, theta_e), the link's steady error q_e - q_d (its sag under gravity),
the Lyapunov function V (shifted to V(x_e) = 0) and its derivative along the closed loop, written
for the data as expressions, and, under gravity, alpha = max_q ||dg/dq|| and the smallest joint
stiffness k (K = k I) with lambda_min([[K, -K], [-K, K + K_P]]) > alpha, the sufficient condition
for a unique equilibrium.

Verified: Vdot = -theta_dot^T K_D theta_dot identically with sympy, for symbolic data
(``elastic_pd.V_dot_residual_polynomial``); f(x_e) = 0 in the numeric closed loop; a ``solve_ivp``
run from rest at q = theta = 0 that reaches x_e with V non-increasing; the V answer against the
library's lambdified V; V >= 0 at random states; alpha against the library's grid search
(``elastic_sim.gravity_gain_margin``) and lambda_min(A) = alpha at k_min.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
import sympy as sp

from sympy.simplify.fu import TR8, TR10i

from helpers.control.elastic_pd import (PDGains, V_dot_residual_polynomial, damping_power, equilibria, lyapunov,
                                        lyapunov_gravity, minimum_stiffness, slowest_rate)
from helpers.control.elastic_sim import (ElasticSimulator, gravity_compensated_reference, gravity_equilibrium,
                                         gravity_gain_margin, simulate)
from helpers.exercises.variant import Variant, worded
from helpers.grading.answer import Check, expression_answer, number_answer, plain, vector_answer
from helpers.grading.mistakes import with_mistakes
from helpers.robots.elastic import planar_elastic
from helpers.statements import elastic as words

G0 = 9.81
LAWS = ("PD", "PD+g")
#: The equilibrium must be unique with a margin: lambda_min(A) >= UNIQUENESS_MARGIN * alpha.
UNIQUENESS_MARGIN = 1.2
#: Simulation horizon: SETTLE_RATES / (slowest decay rate of the linearization), within [T_MIN, T_MAX].
SETTLE_RATES, T_MIN, T_MAX = 12.0, 2.0, 9.0
#: Closed-loop checks: distance to x_e at the end, V increase per sample, f(x_e).
CONVERGED_TOL, V_INCREASE_TOL, REST_TOL = 1e-3, 1e-8, 1e-9
N_POINTS = 801
#: Derived constants in the expression answers: significant digits.
DIGITS = 10
#: An expression answer longer than this (characters of plain syntax) is too long for an exam.
MAX_EXPRESSION_CHARS = 1000


@dataclass(frozen=True)
class Params:
    """Statement data, SI units."""

    n: int
    gravity: bool
    law: str                       # "PD" or "PD+g"
    l: tuple[float, ...]           # link lengths [m]
    d: tuple[float, ...]           # CoM distances from joint i [m]
    m: tuple[float, ...]           # masses [kg]
    I: tuple[float, ...]           # inertias about the CoM [kg m^2]
    K: tuple[float, ...]           # joint stiffness [N m/rad]
    B_m: tuple[float, ...]         # motor inertias [kg m^2]
    K_P: tuple[float, ...]         # [N m/rad]
    K_D: tuple[float, ...]         # [N m s/rad]
    q_d: tuple[float, ...]         # desired link position [rad] (= theta_d for PD)

    def values(self) -> dict:
        """The robot's parameters by name, as ``ElasticSimulator`` takes them."""
        out = {}
        for name, v in (("l", self.l), ("d", self.d), ("m", self.m), ("I", self.I), ("k", self.K), ("B_m", self.B_m)):
            out.update({f"{name}{i}": float(x) for i, x in enumerate(v, start=1)})
        if self.gravity:
            out["g0"] = G0
        return out


@dataclass
class Solution:
    theta_d: np.ndarray
    u_0: np.ndarray
    q_e: np.ndarray
    theta_e: np.ndarray
    sag: np.ndarray                # q_e - q_d
    V: sp.Expr                     # for the data, V(x_e) = 0
    V_dot: sp.Expr
    alpha: float | None = None
    k_min: float | None = None
    lambda_min: float | None = None
    t_final: float = 0.0
    wrong: dict = field(default_factory=dict)   # answer name -> [(name, message, value)], see ``mistakes``


# ---------------------------------------------------------------------------------------------------
# Library objects, built once per (n, gravity)
# ---------------------------------------------------------------------------------------------------
@lru_cache(maxsize=None)
def model(n: int, gravity: bool):
    """(robot, simulator, symbolic gains, u_0 symbols, dg/dq lambdified) for a planar nR elastic arm."""
    robot = planar_elastic(n, gravity)
    gains = PDGains.symbolic(n)
    u_0 = sp.Matrix(sp.symbols(f"u_0_1:{n + 1}", real=True))
    dg = sp.lambdify((robot.q, robot.params), robot.links.g.jacobian(robot.q).tolist(), "numpy")
    return robot, ElasticSimulator(robot), gains, u_0, dg


def lyapunov_of(n: int, gravity: bool, law: str) -> sp.Expr:
    """V of the proof: V (no gravity), V + U (PD under gravity), V + U - theta^T u_0 (PD + constant compensation)."""
    robot, _, gains, u_0, _ = model(n, gravity)
    if not gravity:
        return lyapunov(robot, gains)
    return lyapunov_gravity(robot, gains, robot.U, u_0 if law == "PD+g" else sp.zeros(n, 1))


@lru_cache(maxsize=None)
def V_dot_identity(n: int, gravity: bool, law: str) -> sp.Expr:
    """Vdot + theta_dot^T K_D theta_dot along the closed loop, for symbolic data (zero when the proof holds)."""
    robot, _, gains, u_0, _ = model(n, gravity)
    compensation = u_0 if law == "PD+g" else None
    return V_dot_residual_polynomial(robot, gains, compensation, V=lyapunov_of(n, gravity, law))


def short_float(x: float) -> sp.Float:
    """x as a sympy Float printed with ``DIGITS`` significant digits (a derived constant in an expression answer)."""
    text = f"{float(x):.{DIGITS}g}"
    return sp.Float(text, DIGITS)


def exact(x: float) -> sp.Rational:
    """A statement datum (a short decimal) as an exact rational."""
    return sp.Rational(repr(float(x)))


def gravity_bound(params: Params) -> float:
    """alpha = max_q ||dg/dq||_2 for a planar arm under gravity along -y_0: its value at the upright pose.

    Every entry of dg/dq = d^2U/dq^2 is -g0 sum_k c_k sin(q_1 + ... + q_k) with c_k >= 0, so
    |dg/dq(q)| <= |dg/dq(q_up)| entrywise, q_up = (pi/2, 0, ..., 0), where every sine is 1; and the
    spectral norm is monotone in the entrywise absolute values (Perron-Frobenius).
    """
    q_up = np.zeros(params.n)
    q_up[0] = np.pi / 2
    return gravity_jacobian_norm(params, q_up)


def gravity_jacobian_norm(params: Params, q, ord=2) -> float:
    """||dg/dq(q)|| in the matrix norm ``ord`` of ``numpy.linalg.norm`` (2: spectral, "fro": Frobenius)."""
    _, sim, _, _, dg = model(params.n, True)
    J = np.array(dg(np.asarray(q, dtype=float), list(sim.parameter_vector(params.values()))), dtype=float)
    return float(np.linalg.norm(J.reshape(params.n, params.n), ord))


def trig_sum(expr: sp.Expr) -> sp.Expr:
    """Products of sines and cosines folded into sums of cos/sin(q_i + q_j + ...) (sympy's TR8, then TR10i): for display."""
    return TR10i(sp.expand(TR8(sp.expand(expr))))


def display_lyapunov(params: Params, numbers: dict, u_0) -> sp.Expr:
    """The V of ``lyapunov_of`` for the data, written short: 1/2 qd^T M qd as sum_{i<=j} M_ij-terms with M_ij and U(q)
    folded by ``trig_sum``. (``verify`` compares it with the simulator's V at random states.)"""
    n = params.n
    robot, _, gains, _, _ = model(n, params.gravity)
    M = robot.links.M.xreplace(numbers).applyfunc(trig_sum)
    qd, theta, theta_dot = robot.qd, sp.Matrix(robot.theta), sp.Matrix(robot.theta_dot)
    kinetic = sum((M[i, i] / 2 * qd[i] ** 2 for i in range(n)), sp.Integer(0)) + sum(
        (M[i, j] * qd[i] * qd[j] for i in range(n) for j in range(i + 1, n)), sp.Integer(0))

    def diagonal_form(v, A):  # 1/2 v^T A v for a diagonal A, one square per joint
        return sum((A[i, i] / 2 * v[i] ** 2 for i in range(n)), sp.Integer(0))

    V = (kinetic + diagonal_form(theta_dot, robot.B_m.xreplace(numbers))
         + diagonal_form(robot.deflection(), robot.K.xreplace(numbers))
         + diagonal_form(gains.theta_d.xreplace(numbers) - theta, gains.K_P.xreplace(numbers)))
    if params.gravity:
        V += trig_sum(robot.U.xreplace(numbers))
    if params.law == "PD+g":
        V -= (theta.T * sp.Matrix([short_float(x) for x in u_0]))[0]
    return V


def _loop(params: Params, solution_theta_d, u_0):
    _, sim, _, _, _ = model(params.n, params.gravity)
    return sim.closed_loop(params.values(), params.K_P, params.K_D, solution_theta_d,
                           u_0 if params.law == "PD+g" else None)


def _rest_state(q_e, theta_e) -> np.ndarray:
    n = len(q_e)
    return np.concatenate([q_e, theta_e, np.zeros(2 * n)])


@lru_cache(maxsize=8)
def _equilibrium(params: Params):
    """(theta_d, u_0, q_e, theta_e) by the library: linsolve (no gravity), Newton (PD under gravity), or
    ``gravity_compensated_reference`` (PD + g(q_d))."""
    robot, sim, gains, _, _ = model(params.n, params.gravity)
    q_d = np.array(params.q_d)
    if params.law == "PD+g":
        theta_d, u_0 = gravity_compensated_reference(sim, params.values(), q_d)
        return theta_d, u_0, q_d.copy(), theta_d.copy()
    theta_d, u_0 = q_d.copy(), np.zeros(params.n)
    if params.gravity:
        q_e, theta_e = gravity_equilibrium(sim, params.values(), params.K_P, theta_d)
        return theta_d, u_0, q_e, theta_e
    numbers = {**dict(zip(gains.K_P.diagonal(), params.K_P)), **dict(zip(gains.K_D.diagonal(), params.K_D)),
               **dict(zip(gains.theta_d, q_d)), **{s: params.values()[s.name] for s in robot.params}}
    (solution,) = equilibria(robot, gains)
    x_e = np.array([float(solution[s].subs(numbers)) for s in (*robot.q, *robot.theta)])
    return theta_d, u_0, x_e[:params.n], x_e[params.n:]


@lru_cache(maxsize=8)
def linear_rate(params: Params) -> float:
    """The slowest decay rate of the closed loop linearized at x_e (cached)."""
    theta_d, u_0, q_e, theta_e = _equilibrium(params)
    return slowest_rate(_loop(params, theta_d, u_0), _rest_state(q_e, theta_e))


def horizon(params: Params) -> float:
    """SETTLE_RATES time constants of the slowest linear mode, within [T_MIN, T_MAX] s."""
    return float(np.clip(SETTLE_RATES / linear_rate(params), T_MIN, T_MAX))


@lru_cache(maxsize=8)
def closed_loop_run(params: Params):
    """The verification run from rest at q = theta = 0 over ``horizon(params)`` (cached: reject and verify share it)."""
    theta_d, u_0, _, _ = _equilibrium(params)
    return simulate(_loop(params, theta_d, u_0), np.zeros(4 * params.n), horizon(params), n_points=N_POINTS,
                    rtol=1e-8, atol=1e-10, method="LSODA")


# ---------------------------------------------------------------------------------------------------
# The family
# ---------------------------------------------------------------------------------------------------
KEY = "ex3"
TITLE = "Regulation of a robot with elastic joints by PD on the motors"


def draw(rng: np.random.Generator) -> Params:
    n = int(rng.integers(1, 4))
    gravity = bool(rng.random() < 2 / 3)
    law = str(rng.choice(LAWS)) if gravity else "PD"
    l = tuple(float(x) / 10 for x in rng.integers(3, 11, n))
    d = tuple(round(li * float(rng.integers(3, 8)) / 10, 3) for li in l)
    m = tuple(float(x) / 2 for x in rng.integers(1, 9, n))
    I = tuple(round(mi * li**2 / 12, 4) for mi, li in zip(m, l))
    q_d = tuple(float(np.pi / 12 * x) for x in rng.integers(-6, 7, n))
    # Motor inertias comparable to the link inertias seen by each joint in the stretched pose, M_ii(0).
    links = model(n, gravity)[0].links
    values = Params(n, gravity, law, l, d, m, I, (1.0,) * n, (1.0,) * n, (1.0,) * n, (1.0,) * n, q_d).values()
    M_0 = np.diag(links.M_num(np.zeros(n), {s: values[s.name] for s in links.params}))
    B_m = tuple(float(max(0.01, round(Mi * rng.uniform(0.3, 1.0), 2))) for Mi in M_0)
    if gravity:
        provisional = Params(n, True, law, l, d, m, I, (1.0,) * n, B_m, (1.0,) * n, (1.0,) * n, q_d)
        alpha = gravity_bound(provisional)
        K_P = tuple(float(round(alpha * rng.uniform(3.0, 6.0))) for _ in range(n))
        k = float(round(minimum_stiffness(alpha, K_P) * rng.uniform(3.0, 8.0), -1))
        K = (k,) * n
    else:
        K = tuple(float(x) for x in 10 * rng.integers(10, 51, n))
        K_P = tuple(float(x) for x in 5 * rng.integers(2, 21, n))
    # K_D near critical damping of each joint taken alone: link M_ii(q_d) + motor B_mi on the springs K, K_P in series.
    M_ii = np.diag(links.M_num(q_d, {s: values[s.name] for s in links.params}))
    K_series = np.array(K) * np.array(K_P) / (np.array(K) + np.array(K_P))
    zeta = rng.uniform(0.6, 1.2, n)
    K_D = tuple(float(max(1, round(x))) for x in 2 * zeta * np.sqrt(K_series * (M_ii + np.array(B_m))))
    return Params(n, gravity, law, l, d, m, I, K, B_m, K_P, K_D, q_d)


def reject(params: Params) -> str | None:
    if params.law not in LAWS or (params.law == "PD+g" and not params.gravity):
        return f"law {params.law!r} needs gravity" if params.law in LAWS else f"unknown law {params.law!r}"
    for name in ("l", "d", "m", "I", "K", "B_m", "K_P", "K_D"):
        v = getattr(params, name)
        if len(v) != params.n or min(v) <= 0:
            return f"{name} needs {params.n} positive entries, got {v}"
    if any(di > li for di, li in zip(params.d, params.l)):
        return "a centre of mass beyond its link"
    if params.gravity:
        alpha = gravity_bound(params)
        lam, _ = gravity_gain_margin(model(params.n, True)[1], params.values(), params.K_P, n_grid=5)
        if lam < UNIQUENESS_MARGIN * alpha:
            return f"lambda_min(A) = {lam:.3g} < {UNIQUENESS_MARGIN} alpha = {UNIQUENESS_MARGIN * alpha:.3g}"
    try:
        rate = linear_rate(params)
        if not SETTLE_RATES / rate <= T_MAX:
            return f"too slow to settle in {T_MAX:g} s: slowest linear decay rate {rate:.3g} 1/s"
        run = closed_loop_run(params)
    except ValueError as err:
        return f"the closed loop fails: {err}"
    theta_d, u_0, q_e, theta_e = _equilibrium(params)
    distance = float(np.max(np.abs(run.x[-1] - _rest_state(q_e, theta_e))))
    if not distance <= CONVERGED_TOL * max(1.0, float(np.max(np.abs(_rest_state(q_e, theta_e))))):
        return f"the nonlinear transient does not settle within {horizon(params):.2f} s (distance {distance:.1e})"
    return None


def solve(params: Params) -> Solution:
    n = params.n
    robot, sim, gains, u_0_sym, _ = model(n, params.gravity)
    theta_d, u_0, q_e, theta_e = _equilibrium(params)
    numbers = {**{s: exact(params.values()[s.name]) for s in robot.params if s.name != "g0"},
               **dict(zip(gains.K_P.diagonal(), map(exact, params.K_P))),
               **dict(zip(gains.K_D.diagonal(), map(exact, params.K_D))),
               **dict(zip(gains.theta_d, map(short_float, theta_d))),
               **dict(zip(u_0_sym, map(short_float, u_0)))}
    if params.gravity:
        numbers[sp.Symbol("g0", positive=True)] = exact(G0)
    V_unshifted = display_lyapunov(params, numbers, u_0)
    at_rest = dict(zip(robot.state, _rest_state(q_e, theta_e)))
    V_rest = float(V_unshifted.xreplace({s: sp.Float(x, 30) for s, x in at_rest.items()}).evalf(30))
    shift = short_float(V_rest) if params.gravity else sp.Integer(0)
    V = V_unshifted - shift
    V_dot = damping_power(robot, gains).xreplace(numbers)
    sol = Solution(theta_d, u_0, q_e, theta_e, q_e - np.array(params.q_d), V, V_dot)
    if params.gravity:
        sol.alpha = gravity_bound(params)
        sol.k_min = minimum_stiffness(sol.alpha, params.K_P)
        sol.lambda_min, _ = gravity_gain_margin(sim, params.values(), params.K_P, n_grid=5)
    sol.t_final = horizon(params)
    sol.wrong = mistakes(params, sol, numbers, V_unshifted, shift)
    return sol


def verify(params: Params, solution: Solution) -> list[Check]:
    n = params.n
    robot, sim, _, _, _ = model(n, params.gravity)
    checks = []
    residual = V_dot_identity(n, params.gravity, params.law)
    checks.append(Check("Vdot = -theta_dot^T K_D theta_dot (sympy, symbolic data)", residual == 0,
                        f"Vdot + theta_dot^T K_D theta_dot = {residual} for the {n}-link arm"
                        f"{' under gravity' if params.gravity else ''}, law {params.law}"))
    loop = _loop(params, solution.theta_d, solution.u_0)
    x_e = _rest_state(solution.q_e, solution.theta_e)
    rest = float(np.max(np.abs(loop.rhs(0.0, x_e))))
    checks.append(Check("x_e is a rest point: f(x_e) = 0", rest <= REST_TOL,
                        f"max |f(x_e)| = {rest:.1e} (bound {REST_TOL:.0e})", rest, REST_TOL))
    run, t_final, rate = closed_loop_run(params), horizon(params), linear_rate(params)
    distance = float(np.max(np.abs(run.x[-1] - x_e)))
    start = float(np.max(np.abs(run.x[0] - x_e)))
    bound = CONVERGED_TOL * max(1.0, start)
    checks.append(Check("simulation converges to x_e", distance <= bound,
                        f"solve_ivp (LSODA) from rest at q = theta = 0 over {t_final:.2f} s (slowest linear rate "
                        f"{rate:.3g} 1/s): max |x(T) - x_e| = {distance:.1e} (bound {bound:.0e})", distance, bound))
    increase = float(np.max(np.diff(run.V)))
    bound = V_INCREASE_TOL * max(1.0, float(np.max(np.abs(run.V))))
    checks.append(Check("V non-increasing along the simulation", increase <= bound,
                        f"max V(t_k+1) - V(t_k) = {increase:.1e} over {run.t.size} samples (bound {bound:.0e})",
                        increase, bound))
    # The V answer (numbers substituted before lambdify) against the simulator's V (after), shifted alike.
    symbols = robot.state
    f = sp.lambdify(symbols, solution.V, "math")
    rng = np.random.default_rng(0)
    states = rng.uniform(-np.pi, np.pi, (200, 4 * n))
    ours = np.array([f(*x) for x in states])
    library = loop.V(states) - loop.V(x_e)
    gap = float(np.max(np.abs(ours - library)))
    bound = 1e-8 * max(1.0, float(np.max(np.abs(library))))
    checks.append(Check("V answer vs the simulator's V - V(x_e), at 200 random states", gap <= bound,
                        f"max difference {gap:.1e} (bound {bound:.0e}); min V = {ours.min():.3g} (>= 0: "
                        f"{bool(ours.min() >= -bound)}), V(x_e) = {f(*x_e):.1e}", gap, bound))
    checks.append(Check("V >= 0 at the 200 states, V(x_e) = 0", bool(ours.min() >= -bound and abs(f(*x_e)) <= bound),
                        f"min V = {ours.min():.3g}, V(x_e) = {f(*x_e):.1e}"))
    size = len(plain(solution.V))
    checks.append(Check("V fits an exam answer", size <= MAX_EXPRESSION_CHARS,
                        f"{size} characters in plain syntax (bound {MAX_EXPRESSION_CHARS})", float(size),
                        float(MAX_EXPRESSION_CHARS)))
    if params.gravity:
        lam, alpha_grid = gravity_gain_margin(sim, params.values(), params.K_P, n_grid=41 if n == 3 else 121)
        gap = abs(alpha_grid - solution.alpha)
        checks.append(Check("alpha vs the grid search of max ||dg/dq||", gap <= 1e-9 * solution.alpha,
                            f"grid max {alpha_grid:.6g}, upright-pose value {solution.alpha:.6g}", gap, 1e-9 * solution.alpha))
        at_k_min = {**params.values(), **{f"k{i}": solution.k_min for i in range(1, n + 1)}}
        lam_min, _ = gravity_gain_margin(sim, at_k_min, params.K_P, n_grid=5)
        gap = abs(lam_min - solution.alpha)
        checks.append(Check("lambda_min(A) = alpha at K = k_min I", gap <= 1e-9 * solution.alpha,
                            f"lambda_min(A(k_min)) = {lam_min:.9g}, alpha = {solution.alpha:.9g}; with the data "
                            f"lambda_min(A) = {lam:.6g} > alpha", gap, 1e-9 * solution.alpha))
    return checks


# ---------------------------------------------------------------------------------------------------
# Answers and data (the words: helpers.statements.elastic)
# ---------------------------------------------------------------------------------------------------
def data(params: Params, solution: Solution) -> dict:
    return {
        "n": params.n, "gravity": params.gravity, "g0": G0 if params.gravity else 0.0, "law": params.law,
        "link_lengths": list(params.l), "com_distances": list(params.d), "masses": list(params.m),
        "inertias": list(params.I), "K": list(params.K), "B_m": list(params.B_m), "K_P": list(params.K_P),
        "K_D": list(params.K_D), "q_d": [round(x, 12) for x in params.q_d],
        "figure_alt": words.figure_alt(params, solution),
    }


def _answers(params: Params, solution: Solution, seed: int) -> list:
    """The answers; the expression answers' sample points are drawn from the variant's own seed."""
    rng = np.random.default_rng([seed, 3])
    state = list(model(params.n, params.gravity)[0].state)
    answers = [
        vector_answer("q_e", r"\boldsymbol q_e", solution.q_e, "rad"),
        vector_answer("theta_e", r"\boldsymbol\theta_e", solution.theta_e, "rad"),
        vector_answer("sag", r"\boldsymbol q_e - \boldsymbol q_d", solution.sag, "rad",
                      scale=float(np.max(np.abs(solution.q_e))),      # 0 at the size of the angles
                      note="zero when the link reaches q_d"),
    ]
    if params.law == "PD+g":
        answers.append(vector_answer("u_0", r"\boldsymbol u_0 = \boldsymbol g(\boldsymbol q_d)", solution.u_0, "N m"))
    answers += [
        expression_answer("V", r"V(\boldsymbol x)", solution.V, rng, "J", rtol=1e-6, atol=1e-6, variables=state,
                          note="shifted so that V(x_e) = 0; q1dot (or dq1) is the rate of q1, not q_d"),
        expression_answer("V_dot", r"\dot V(\boldsymbol x)", solution.V_dot, rng, "W", variables=state),
    ]
    if params.gravity:
        answers += [
            number_answer("alpha", r"\alpha = \max_{\boldsymbol q}\|\partial\boldsymbol g/\partial\boldsymbol q\|_2",
                          solution.alpha, "N m/rad", note="the spectral norm (largest singular value)"),
            number_answer("k_min", r"k_{\min}", solution.k_min, "N m/rad",
                          note="the infimum: the condition holds for every k > k_min"),
        ]
    return [with_mistakes(a, *solution.wrong.get(a.name, ())) for a in answers]


def variant(seed: int, params: Params, solution: Solution, checks) -> Variant:
    return worded(KEY, seed, words, params, solution, checks, data(params, solution), _answers(params, solution, seed))


# ---------------------------------------------------------------------------------------------------
# Typical mistakes: the library's results with one ingredient wrong
# ---------------------------------------------------------------------------------------------------
def mistakes(params: Params, s: Solution, numbers: dict, V_unshifted: sp.Expr, shift) -> dict[str, list[tuple]]:
    """The typical wrong answers, ``{answer name: [(name, message, value)]}`` for ``with_mistakes``:

    - q_e, theta_e, q_e - q_d (PD under gravity): the equilibrium without gravity, the library's
      ``gravity_equilibrium`` with g0 = 0 (q_e = theta_e = theta_d, no sag);
    - theta_e (PD + g): q_d, the motor reference of ``gravity_compensated_reference`` with g0 = 0
      (without the K^{-1} g(q_d) that holds the link);
    - V: without the constant that makes V(x_e) = 0 (under gravity); without the virtual spring
      1/2 (theta_d - theta)^T K_P (theta_d - theta) (``display_lyapunov`` with K_P = 0);
    - Vdot: -qd^T K_D qd, the damping put on the links instead of the motors;
    - alpha: the Frobenius norm of dg/dq at the upright pose (instead of the spectral norm); the norm
      at q_d instead of its maximum over q;
    - k_min: alpha itself (k > alpha is not the condition); k_min for the Frobenius alpha.
    """
    n = params.n
    robot, sim, gains, _, _ = model(n, params.gravity)
    out: dict[str, list[tuple]] = {}
    if params.gravity and params.law == "PD":
        q_0, theta_0 = gravity_equilibrium(sim, {**params.values(), "g0": 0.0}, params.K_P, s.theta_d)
        message = ("this is the equilibrium without gravity (q_e = θ_e = θ_d): under gravity the PD law leaves "
                   "the link sagging, solve g(q) + K(q − θ) = 0 with K(θ − q) = K_P(θ_d − θ)")
        out["q_e"] = [("no_gravity", message, q_0)]
        out["theta_e"] = [("no_gravity", message, theta_0)]
        out["sag"] = [("no_gravity", "this is the sag without gravity: under gravity the PD law does not bring the link "
                       "to q_d", q_0 - np.array(params.q_d))]
    if params.law == "PD+g":
        theta_0, _ = gravity_compensated_reference(sim, {**params.values(), "g0": 0.0}, params.q_d)
        out["theta_e"] = [("theta_is_q_d", "this is q_d: to hold the link at q_d against gravity the motor sits at "
                           "θ_d = q_d + K⁻¹ g(q_d)", theta_0)]
    no_spring = display_lyapunov(params, {**numbers, **dict.fromkeys(gains.K_P.diagonal(), sp.Integer(0))},
                                 s.u_0) - shift
    out["V"] = [("no_KP_spring", "the energy of the virtual spring ½(θ_d − θ)ᵀ K_P (θ_d − θ) "
                 "is missing", no_spring)]
    if params.gravity:
        out["V"].insert(0, ("not_shifted", "V is not zero at the equilibrium: subtract its value V(x_e) (a constant)",
                            V_unshifted))
    on_links = damping_power(robot, gains).xreplace(dict(zip(robot.theta_dot, robot.qd))).xreplace(numbers)
    out["V_dot"] = [("damping_on_links", "this is −q̇ᵀ K_D q̇: the PD damps the motors, "
                     "V̇ = −θ̇ᵀ K_D θ̇", on_links)]
    if params.gravity:
        alpha_fro = gravity_jacobian_norm(params, [np.pi / 2] + [0.0] * (n - 1), "fro")
        out["alpha"] = [
            ("frobenius", "this is the Frobenius norm of ∂g/∂q: α is the spectral norm (the largest "
             "singular value)", alpha_fro),
            ("at_q_d", "this is ‖∂g/∂q‖ at q_d: α is its maximum over every q (at the upright pose)",
             gravity_jacobian_norm(params, params.q_d)),
        ]
        out["k_min"] = [("alpha", "this is α: the condition is λ_min(A) > α, and λ_min(A) < k; solve "
                         "(2k + K_Pi − √(4k² + K_Pi²))/2 = α", s.alpha)]
        if np.all(np.asarray(params.K_P) > 2 * alpha_fro):
            out["k_min"].append(("frobenius", "this is k_min for the Frobenius norm of ∂g/∂q: α is the "
                                 "spectral norm", minimum_stiffness(alpha_fro, params.K_P)))
    return out


# ---------------------------------------------------------------------------------------------------
# The exam's own case
# ---------------------------------------------------------------------------------------------------
def june2024_params() -> Params:
    """Exercise 3 of June 2024 with the numbers of its worked notebook: the planar 2R elastic robot without gravity
    (``helpers.panels.ex3_elastic_pd``: links, K, B_m, K_P, K_D) under motor PD, theta_d = (pi/4, -pi/6)."""
    from helpers.exams.june2024.ex3 import ELASTIC, GAINS, LINKS

    pick = lambda prefix, source: tuple(float(source[f"{prefix}{i}"]) for i in (1, 2))  # noqa: E731
    return Params(2, False, "PD", pick("l", LINKS), pick("d", LINKS), pick("m", LINKS), pick("I", LINKS),
                  pick("k", ELASTIC), pick("B_m", ELASTIC), tuple(map(float, GAINS["K_P"])),
                  tuple(map(float, GAINS["K_D"])), (np.pi / 4, -np.pi / 6))
