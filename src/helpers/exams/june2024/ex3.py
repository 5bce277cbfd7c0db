"""The printed solution of Exercise 3, line by line, as sympy expressions to check.

The printed derivation of Vdot has three lines (its lines 2 and 3 are one expression split over two
rows):

    (L1)  qd^T M qdd + 1/2 qd^T Mdot qd + theta_dot^T B_m thetadd + (qd - theta_dot)^T K (q - theta)
          - theta_dot^T K_P (theta_d - theta)
    (L2)  -qd^T (S qd + K (q - theta)) + 1/2 qd^T Mdot qd
          + theta_dot^T (K (q - theta) + K_P (theta_d - theta) - K_D theta_dot)
          + qd^T K (q - theta) - theta_dot^T K (q - theta) - theta_dot^T K_P (theta_d - theta)
          - theta_dot^T K_D theta_dot
    (L3)  -theta_dot^T K_D theta_dot

and the printed closed-loop motor equation (12) reads B_m theta_dot + K (theta - q) = K_P (theta_d -
theta) - K_D theta_dot. ``printed_*`` build these as printed; the checks compare them with what
``elastic_pd`` derives.
"""
from __future__ import annotations

import sympy as sp

from helpers.robots.dh import joint_symbols
from helpers.robots.elastic import ElasticJointRobot
from helpers.control.elastic_pd import PDGains, lyapunov, pd_torque, quadratic, simplify_rational, time_derivative_along
from helpers.robots.lagrange import mass_matrix_time_derivative

# The planar 2R of the notebook (SI units): link lengths, CoM distances, masses, inertias about the
# CoM, joint stiffness and motor inertias.
LINKS = dict(l1=0.5, l2=0.4, d1=0.25, d2=0.2, m1=2.0, m2=1.5, I1=0.04, I2=0.02)
ELASTIC = dict(k1=50.0, k2=30.0, B_m1=0.2, B_m2=0.1)
EXAMPLE = {**LINKS, **ELASTIC}
GAINS = dict(K_P=(20.0, 15.0), K_D=(5.0, 3.0))


def acceleration_symbols(robot: ElasticJointRobot):
    """Free symbols qdd_i and thetaddot_i for the accelerations (line L1 holds for any motion)."""
    return sp.Matrix(joint_symbols(robot.n, "qdd")), sp.Matrix(joint_symbols(robot.n, "thetaddot"))


def _pieces(robot: ElasticJointRobot, gains: PDGains):
    L = robot.links
    qd, thd = sp.Matrix(robot.qd), sp.Matrix(robot.theta_dot)
    delta, e = robot.deflection(), gains.theta_d - sp.Matrix(robot.theta)
    Mdot = mass_matrix_time_derivative(L.M, L.q, L.qd)
    dot = lambda a, b: (a.T * b)[0]  # noqa: E731
    return L, qd, thd, delta, e, Mdot, dot


def printed_line_1(robot: ElasticJointRobot, gains: PDGains) -> sp.Expr:
    L, qd, thd, delta, e, Mdot, dot = _pieces(robot, gains)
    qdd, thdd = acceleration_symbols(robot)
    half = sp.Rational(1, 2)
    return (dot(qd, L.M * qdd) + half * quadratic(qd, Mdot) + dot(thd, robot.B_m * thdd)
            + dot(qd - thd, robot.K * delta) - dot(thd, gains.K_P * e))


def printed_line_2(robot: ElasticJointRobot, gains: PDGains, as_printed: bool = True) -> sp.Expr:
    """L2 as printed (with the last -theta_dot^T K_D theta_dot), or without that term (``as_printed=False``)."""
    L, qd, thd, delta, e, Mdot, dot = _pieces(robot, gains)
    half = sp.Rational(1, 2)
    KD = gains.K_D * thd
    line = (-dot(qd, L.S * qd + robot.K * delta) + half * quadratic(qd, Mdot)
            + dot(thd, robot.K * delta + gains.K_P * e - KD)
            + dot(qd, robot.K * delta) - dot(thd, robot.K * delta) - dot(thd, gains.K_P * e))
    return line - dot(thd, KD) if as_printed else line


def printed_line_3(robot: ElasticJointRobot, gains: PDGains) -> sp.Expr:
    thd = sp.Matrix(robot.theta_dot)
    return -quadratic(thd, gains.K_D)


def printed_motor_equation_12(robot: ElasticJointRobot, gains: PDGains) -> sp.Matrix:
    """(12) as printed, left minus right: B_m theta_dot + K (theta - q) - K_P (theta_d - theta) + K_D theta_dot."""
    thd = sp.Matrix(robot.theta_dot)
    return robot.B_m * thd - robot.K * robot.deflection() - pd_torque(robot, gains)


def derived_motor_equation_12(robot: ElasticJointRobot, gains: PDGains) -> sp.Matrix:
    """(3) with (4) substituted, left minus right: B_m thetadd + K (theta - q) - K_P (theta_d - theta) + K_D theta_dot."""
    _, thdd = acceleration_symbols(robot)
    return robot.motor_equation(thdd, pd_torque(robot, gains))


def closed_loop_accelerations(robot: ElasticJointRobot, gains: PDGains) -> dict:
    """{qdd_i: ..., thetaddot_i: ...} from (11) and the derived (12)."""
    qdd, thdd = acceleration_symbols(robot)
    values = [*robot.link_accelerations(), *robot.motor_accelerations(pd_torque(robot, gains))]
    return dict(zip([*qdd, *thdd], values))


def check_printed_V_dot(robot: ElasticJointRobot, gains: PDGains) -> dict[str, sp.Expr]:
    """Each printed step minus what it should equal, simplified (0 means the step is right).

    - ``L1 - dV/dt``: L1 against the chain rule on V, for any accelerations qdd, thetadd;
    - ``L1 - L2 (without its last term)``: the substitution of (11) and the derived (12) into L1;
    - ``L2 as printed - L3`` and ``L2 without its last term - L3``: the final simplification.
    """
    qdd, thdd = acceleration_symbols(robot)
    state = robot.state
    V_dot_any = time_derivative_along(lyapunov(robot, gains), state, [*robot.qd, *robot.theta_dot, *qdd, *thdd])
    L1 = printed_line_1(robot, gains)
    L1_closed = L1.subs(closed_loop_accelerations(robot, gains))
    L2, L2_fixed, L3 = printed_line_2(robot, gains), printed_line_2(robot, gains, as_printed=False), printed_line_3(robot, gains)
    return {
        "L1 - dV/dt": simplify_rational(L1 - V_dot_any),
        "L1 - L2 (without its last term)": simplify_rational(L1_closed - L2_fixed),
        "L2 as printed - L3": simplify_rational(L2 - L3),
        "L2 without its last term - L3": simplify_rational(L2_fixed - L3),
    }
