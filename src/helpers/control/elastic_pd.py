"""PD control on the motor positions of an elastic-joint robot, and its Lyapunov proof, in sympy.

    u = K_P (theta_d - theta) - K_D theta_dot                                        (4)

    V(x) = 1/2 qd^T M(q) qd + 1/2 theta_dot^T B_m theta_dot
         + 1/2 (q - theta)^T K (q - theta) + 1/2 (theta_d - theta)^T K_P (theta_d - theta)

Along the closed loop (2)-(4) (no gravity) Vdot = -theta_dot^T K_D theta_dot, because Mdot - 2S is
skew-symmetric; the only equilibrium is x_e = (theta_d, theta_d, 0, 0). Under gravity, the PD law
with the constant compensation g(q_d) and theta_d = q_d + K^{-1} g(q_d) keeps Vdot = -theta_dot^T
K_D theta_dot for the function V_g (see ``lyapunov_gravity``).

The proof's functions are symbolic (sympy; the simulator in ``elastic_sim`` lambdifies them); two are numeric:
the stiffness a uniqueness condition asks for (``minimum_stiffness``) and the slowest decay rate of the
linearized closed loop (``slowest_rate``).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from helpers.robots.dh import joint_symbols
from helpers.robots.elastic import ElasticJointRobot, diagonal_symbols
from helpers.robots.lagrange import mass_matrix_time_derivative


@dataclass
class PDGains:
    """The symbols of the controller: diagonal K_P, K_D > 0 and the constant motor reference theta_d."""

    K_P: sp.Matrix
    K_D: sp.Matrix
    theta_d: sp.Matrix

    @classmethod
    def symbolic(cls, n: int) -> "PDGains":
        return cls(diagonal_symbols("K_P", n), diagonal_symbols("K_D", n), sp.Matrix(joint_symbols(n, "theta_d")))

    @property
    def params(self) -> tuple[sp.Symbol, ...]:
        return tuple(self.K_P.diagonal()) + tuple(self.K_D.diagonal()) + tuple(self.theta_d)


def pd_law(theta, theta_dot, theta_d, K_P, K_D):
    """(4): u = K_P (theta_d - theta) - K_D theta_dot (sympy matrices or numpy arrays alike)."""
    return K_P @ (theta_d - theta) - K_D @ theta_dot


def pd_torque(robot: ElasticJointRobot, gains: PDGains, gravity_compensation=None) -> sp.Matrix:
    """u of (4) on the robot's motor states, plus an optional constant vector (the gravity compensation g(q_d))."""
    u = pd_law(sp.Matrix(robot.theta), sp.Matrix(robot.theta_dot), gains.theta_d, gains.K_P, gains.K_D)
    return u if gravity_compensation is None else u + sp.Matrix(gravity_compensation)


def closed_loop(robot: ElasticJointRobot, gains: PDGains, gravity_compensation=None) -> sp.Matrix:
    """xdot = f(x): the closed loop (2)-(3)-(4), x = (q, theta, qd, theta_dot)."""
    return robot.vector_field(pd_torque(robot, gains, gravity_compensation))


def quadratic(v: sp.Matrix, A: sp.Matrix) -> sp.Expr:
    """v^T A v."""
    return (v.T * A * v)[0]


def lyapunov(robot: ElasticJointRobot, gains: PDGains) -> sp.Expr:
    """V(x): kinetic energy of links and motors + elastic energy + the virtual spring of K_P."""
    qd, thd = sp.Matrix(robot.qd), sp.Matrix(robot.theta_dot)
    e = gains.theta_d - sp.Matrix(robot.theta)
    half = sp.Rational(1, 2)
    return half * (
        quadratic(qd, robot.links.M) + quadratic(thd, robot.B_m)
        + quadratic(robot.deflection(), robot.K) + quadratic(e, gains.K_P)
    )


def potential_matrix(robot: ElasticJointRobot, gains: PDGains) -> sp.Matrix:
    """The Hessian in (q, theta) of the potential part 1/2 (q-theta)^T K (q-theta) + 1/2 (theta_d-theta)^T K_P (theta_d-theta).

    It is constant, [[K, -K], [-K, K + K_P]]: the potential part is 1/2 z^T A z with z = (q - theta_d, theta - theta_d).
    """
    e = gains.theta_d - sp.Matrix(robot.theta)
    P = sp.Rational(1, 2) * (quadratic(robot.deflection(), robot.K) + quadratic(e, gains.K_P))
    return sp.hessian(P, (*robot.q, *robot.theta))


def lyapunov_gravity(robot: ElasticJointRobot, gains: PDGains, U: sp.Expr, g_d: sp.Matrix) -> sp.Expr:
    """V_g(x) = V(x) + U(q) - theta^T g(q_d): the Lyapunov function of PD + constant gravity compensation."""
    return lyapunov(robot, gains) + U - (sp.Matrix(robot.theta).T * sp.Matrix(g_d))[0]


def time_derivative_along(expr: sp.Expr, state, f: sp.Matrix) -> sp.Expr:
    """d/dt expr(x(t)) along xdot = f(x): grad(expr) . f (chain rule)."""
    return sum((sp.diff(expr, xi) * fi for xi, fi in zip(state, f)), sp.Integer(0))


def damping_power(robot: ElasticJointRobot, gains: PDGains) -> sp.Expr:
    """-theta_dot^T K_D theta_dot: what Vdot must equal."""
    return -quadratic(sp.Matrix(robot.theta_dot), gains.K_D)


def simplify_rational(expr: sp.Expr) -> sp.Expr:
    """Put a rational expression in sines and cosines over a common denominator and expand the numerator.

    No trigonometric identity is used: the identities of the proof hold as polynomials in
    sin q_i and cos q_i.
    """
    num, den = sp.fraction(sp.together(expr))
    num = sp.expand(num)
    return sp.Integer(0) if num == 0 else sp.cancel(num / den)


def V_dot_residual(robot: ElasticJointRobot, gains: PDGains, gravity_compensation=None, V=None) -> sp.Expr:
    """Vdot along the closed loop minus (-theta_dot^T K_D theta_dot), simplified: zero when the proof holds."""
    V = lyapunov(robot, gains) if V is None else V
    V_dot = time_derivative_along(V, robot.state, closed_loop(robot, gains, gravity_compensation))
    return simplify_rational(V_dot - damping_power(robot, gains))


def skew_symmetry_residual(robot: ElasticJointRobot) -> sp.Matrix:
    """N + N^T with N = Mdot - 2S: the zero matrix when N is skew-symmetric."""
    L = robot.links
    N = mass_matrix_time_derivative(L.M, L.q, L.qd) - 2 * L.S
    return (N + N.T).applyfunc(sp.expand)


def velocity_terms_at_rest(robot: ElasticJointRobot) -> sp.Matrix:
    """c(q, 0) = S(q, 0) 0: the velocity terms at rest (zero, so the equilibria solve linear equations)."""
    return robot.links.c.subs({qdi: 0 for qdi in robot.qd})


def equilibrium_equations(robot: ElasticJointRobot, gains: PDGains) -> list[sp.Expr]:
    """(2) and (3)-(4) with qd = theta_dot = 0 and qdd = thetadd = 0: K(q - theta) = 0, K(theta - q) = K_P(theta_d - theta)."""
    n = robot.n
    rest = {v: 0 for v in (*robot.qd, *robot.theta_dot)}
    link = robot.link_equation(sp.zeros(n, 1)).subs(rest)
    motor = robot.motor_equation(sp.zeros(n, 1), pd_torque(robot, gains)).subs(rest)
    return [sp.expand(e) for e in (*link, *motor)]


def equilibria(robot: ElasticJointRobot, gains: PDGains) -> list[dict]:
    """All solutions (q, theta) of the equilibrium equations (no gravity: they are linear)."""
    unknowns = (*robot.q, *robot.theta)
    solutions = sp.linsolve(equilibrium_equations(robot, gains), unknowns)
    return [dict(zip(unknowns, s)) for s in solutions]


def equilibrium_matrix(robot: ElasticJointRobot, gains: PDGains) -> sp.Matrix:
    """A with A (q, theta) = b for the equilibrium equations: [[K, -K], [-K, K + K_P]]."""
    A, _ = sp.linear_eq_to_matrix(equilibrium_equations(robot, gains), (*robot.q, *robot.theta))
    return A


def lasalle_motor_rest(robot: ElasticJointRobot, gains: PDGains) -> dict:
    """The LaSalle step, first half: on a solution with theta_dot = 0 for all t, thetadd = 0 and (3)-(4) give
    q = theta - K^{-1} K_P (theta_d - theta), a constant. Returns {q_i: that expression}."""
    n = robot.n
    rest = {v: 0 for v in robot.theta_dot}
    motor = robot.motor_equation(sp.zeros(n, 1), pd_torque(robot, gains)).subs(rest)
    (solution,) = sp.linsolve(list(motor), robot.q)
    return dict(zip(robot.q, solution))


def lasalle_link_rest(robot: ElasticJointRobot, gains: PDGains) -> list[dict]:
    """The LaSalle step, second half: q constant means qd = qdd = 0, and (2) with q from the first half
    leaves equations in theta alone. Returns their solutions {theta_i: value}."""
    n = robot.n
    q_of_theta = lasalle_motor_rest(robot, gains)
    rest = {v: 0 for v in robot.qd}
    link = robot.link_equation(sp.zeros(n, 1)).subs(rest).subs(q_of_theta)
    return [dict(zip(robot.theta, s)) for s in sp.linsolve([sp.expand(e) for e in link], robot.theta)]


def V_dot_residual_polynomial(robot: ElasticJointRobot, gains: PDGains, gravity_compensation=None, V=None) -> sp.Expr:
    """``V_dot_residual`` without M^{-1}: fast for n = 3, and a polynomial in sin q_i, cos q_i.

    For a V whose velocity part is 1/2 qd^T M(q) qd, dV/dqd = M qd (checked: ValueError otherwise),
    so the link accelerations enter Vdot only through qd^T M qdd = qd^T r, with r = -(S qd + g +
    K (q - theta)) from (2):

        Vdot = dV/dq qd + dV/dtheta theta_dot + dV/dtheta_dot thetadd + qd^T r,

    thetadd from (3) with the law (4) (+ the constant ``gravity_compensation``). Returns Vdot minus
    (-theta_dot^T K_D theta_dot), expanded: zero when the proof holds.
    """
    V = lyapunov(robot, gains) if V is None else V
    L, qd = robot.links, sp.Matrix(robot.qd)
    momentum = sp.Matrix([sp.diff(V, v) for v in robot.qd]) - L.M * qd
    if momentum.applyfunc(sp.expand) != sp.zeros(robot.n, 1):
        raise ValueError("V: its velocity part is not 1/2 qd^T M(q) qd (dV/dqd != M qd)")
    r = -(L.S * qd + L.g + robot.K * robot.deflection())
    thetadd = robot.motor_accelerations(pd_torque(robot, gains, gravity_compensation))
    positions = (*robot.q, *robot.theta)
    rates = (*robot.qd, *robot.theta_dot)
    V_dot = (sum((sp.diff(V, x) * v for x, v in zip(positions, rates)), sp.Integer(0))
             + sum((sp.diff(V, w) * a for w, a in zip(robot.theta_dot, thetadd)), sp.Integer(0))
             + (qd.T * r)[0])
    return sp.expand(V_dot - damping_power(robot, gains))


def minimum_stiffness(alpha: float, K_P) -> float:
    """The smallest k with lambda_min([[k I, -k I], [-k I, k I + K_P]]) >= alpha (K_P diagonal, min K_P > 2 alpha).

    A is a direct sum of 2x2 blocks [[k, -k], [-k, k + k_Pi]] with smallest eigenvalue
    (2k + k_Pi - sqrt(4k^2 + k_Pi^2))/2, increasing in k towards k_Pi/2; it equals alpha at
    k = alpha (k_Pi - alpha)/(k_Pi - 2 alpha). The bound is the largest of these over the joints.
    """
    K_P = np.asarray(K_P, dtype=float)
    if np.any(K_P <= 2 * alpha):
        raise ValueError(f"K_P needs every entry > 2 alpha = {2 * alpha:.4g} for a stiffness bound, got {K_P}")
    return float(np.max(alpha * (K_P - alpha) / (K_P - 2 * alpha)))


def slowest_rate(loop, x_e, h: float = 1e-6) -> float:
    """min over the eigenvalues lambda of df/dx(x_e) (central differences) of -Re(lambda): the slowest decay rate."""
    x_e = np.asarray(x_e, dtype=float)
    columns = []
    for i in range(x_e.size):
        e = np.zeros_like(x_e)
        e[i] = h
        columns.append((loop.rhs(0.0, x_e + e) - loop.rhs(0.0, x_e - e)) / (2 * h))
    return float(np.min(-np.linalg.eigvals(np.stack(columns, axis=1)).real))
