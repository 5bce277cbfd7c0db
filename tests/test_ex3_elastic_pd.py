"""Exercise 3: the Lyapunov proof of motor PD on an elastic-joint 2R robot, checked symbolically and in simulation.

Expected values are written by hand from the equations of the exam, or obtained by an independent
route (finite differences, the core's numeric forward dynamics, a textbook gravity vector).
"""
import math

import numpy as np
import pytest
import sympy as sp

from helpers.robots.elastic import planar_2r_elastic
from helpers.control.elastic_pd import (
    PDGains, V_dot_residual, damping_power, equilibria, equilibrium_matrix, lasalle_link_rest,
    lasalle_motor_rest, lyapunov, lyapunov_gravity, potential_matrix, quadratic, skew_symmetry_residual,
    velocity_terms_at_rest,
)
from helpers.control.elastic_sim import (
    ElasticSimulator, gravity_compensated_reference, gravity_gain_margin, settling_time, simulate,
)
from helpers.exams.june2024.ex3 import check_printed_V_dot, derived_motor_equation_12, printed_motor_equation_12

VALUES = dict(l1=0.5, l2=0.4, d1=0.25, d2=0.2, m1=2.0, m2=1.5, I1=0.04, I2=0.02, k1=50.0, k2=30.0, B_m1=0.2, B_m2=0.1)
THETA_D = np.array([math.pi / 4, -math.pi / 6])


@pytest.fixture(scope="module")
def robot():
    return planar_2r_elastic()


@pytest.fixture(scope="module")
def gains():
    return PDGains.symbolic(2)


@pytest.fixture(scope="module")
def sim(robot):
    return ElasticSimulator(robot)


# --- the proof, symbolically ---------------------------------------------------------------------

def test_V_dot_along_the_closed_loop_is_minus_theta_dot_K_D_theta_dot(robot, gains):
    assert V_dot_residual(robot, gains) == 0
    KD1, KD2 = gains.K_D.diagonal()
    th1, th2 = robot.theta_dot
    assert sp.expand(damping_power(robot, gains) + KD1 * th1**2 + KD2 * th2**2) == 0


def test_the_V_dot_check_detects_a_wrong_lyapunov_function(robot, gains):
    # Drop the virtual spring of K_P: then Vdot keeps a term theta_dot^T K_P (theta_d - theta).
    wrong = lyapunov(robot, gains) - quadratic(gains.theta_d - sp.Matrix(robot.theta), gains.K_P) / 2
    assert V_dot_residual(robot, gains, V=wrong) != 0


def test_Mdot_minus_2S_is_skew_symmetric(robot):
    assert skew_symmetry_residual(robot) == sp.zeros(2, 2)


def test_Mdot_minus_2S_is_skew_symmetric_numerically_with_a_finite_difference_Mdot(robot):
    links = robot.links
    values = {s: VALUES[s.name] for s in links.params}
    q, qd, h = np.array([0.4, -1.1]), np.array([0.7, -0.3]), 1e-6
    Mdot = (links.M_num(q + h * qd, values) - links.M_num(q - h * qd, values)) / (2 * h)
    N = Mdot - 2 * links.S_num(q, qd, values)
    assert np.allclose(N, -N.T, atol=1e-8)
    assert abs(N[0, 1]) > 0.1  # a non-trivial skew matrix


def test_the_equilibrium_is_unique_and_is_theta_d(robot, gains):
    assert velocity_terms_at_rest(robot) == sp.zeros(2, 1)
    th_d = list(gains.theta_d)
    expected = dict(zip((*robot.q, *robot.theta), th_d + th_d))
    assert equilibria(robot, gains) == [expected]
    # Block elimination by hand: [[K, -K], [-K, K + K_P]] -> [[K, -K], [0, K_P]], det = det K det K_P.
    k1, k2 = robot.K.diagonal()
    kp1, kp2 = gains.K_P.diagonal()
    assert sp.expand(equilibrium_matrix(robot, gains).det() - k1 * k2 * kp1 * kp2) == 0


def test_potential_part_of_V_is_half_z_A_z_with_A_positive_definite(robot, gains):
    k1, k2 = robot.K.diagonal()
    kp1, kp2 = gains.K_P.diagonal()
    A = sp.Matrix([[k1, 0, -k1, 0], [0, k2, 0, -k2], [-k1, 0, k1 + kp1, 0], [0, -k2, 0, k2 + kp2]])
    assert potential_matrix(robot, gains) == A
    assert equilibrium_matrix(robot, gains) == A
    minors = [sp.factor(A[:k, :k].det()) for k in range(1, 5)]
    assert minors == [k1, k1 * k2, kp1 * k1 * k2, kp1 * kp2 * k1 * k2]


def test_lasalle_largest_invariant_set_in_theta_dot_zero_is_the_equilibrium(robot, gains):
    k1, _ = robot.K.diagonal()
    kp1, _ = gains.K_P.diagonal()
    th1, thd1 = robot.theta[0], gains.theta_d[0]
    q_of_theta = lasalle_motor_rest(robot, gains)
    assert sp.simplify(q_of_theta[robot.q[0]] - (th1 - kp1 / k1 * (thd1 - th1))) == 0
    assert lasalle_link_rest(robot, gains) == [dict(zip(robot.theta, gains.theta_d))]


def test_the_printed_V_dot_derivation_counts_the_damping_twice(robot, gains):
    checks = check_printed_V_dot(robot, gains)
    assert checks["L1 - dV/dt"] == 0
    assert checks["L1 - L2 (without its last term)"] == 0
    assert checks["L2 without its last term - L3"] == 0
    KD1, KD2 = gains.K_D.diagonal()
    th1, th2 = robot.theta_dot
    assert sp.expand(checks["L2 as printed - L3"] + KD1 * th1**2 + KD2 * th2**2) == 0


def test_printed_equation_12_has_theta_dot_where_thetadd_belongs(robot, gains):
    diff = (printed_motor_equation_12(robot, gains) - derived_motor_equation_12(robot, gains)).applyfunc(sp.expand)
    B1, B2 = robot.B_m.diagonal()
    thdd = sp.symbols("thetaddot1:3", real=True)
    expected = sp.Matrix([B1 * (robot.theta_dot[0] - thdd[0]), B2 * (robot.theta_dot[1] - thdd[1])])
    assert (diff - expected).applyfunc(sp.expand) == sp.zeros(2, 1)


def test_gravity_variant_keeps_V_dot_minus_theta_dot_K_D_theta_dot(gains):
    robot_g = planar_2r_elastic(gravity=True)
    u_0 = sp.Matrix(sp.symbols("u_01:3", real=True))
    V_g = lyapunov_gravity(robot_g, gains, robot_g.U, u_0)
    assert V_dot_residual(robot_g, gains, u_0, V=V_g) == 0
    assert V_dot_residual(robot_g, gains, u_0) != 0  # V without U(q) - theta^T u_0 does not work


# --- the numeric closed loop ---------------------------------------------------------------------

def test_closed_loop_field_matches_the_core_forward_dynamics_and_the_motor_equation(robot, sim):
    loop = sim.closed_loop(VALUES, [20, 15], [5, 3], THETA_D)
    rng = np.random.default_rng(3)
    links = robot.links
    link_values = {s: VALUES[s.name] for s in links.params}
    K, B_m = np.array([50.0, 30.0]), np.array([0.2, 0.1])
    for _ in range(5):
        x = rng.normal(size=8)
        q, theta, qd, theta_dot = x[:2], x[2:4], x[4:6], x[6:]
        qdd = links.forward_dynamics(q, qd, -K * (q - theta), link_values)
        u = np.array([20, 15]) * (THETA_D - theta) - np.array([5, 3]) * theta_dot
        thetadd = (u - K * (theta - q)) / B_m
        assert np.allclose(loop.rhs(0.0, x), np.concatenate([qd, theta_dot, qdd, thetadd]), rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("x0", [
    np.zeros(8),
    np.array([1.0, -1.0, 0.5, 0.3, 0.0, 0.0, 0.0, 0.0]),
    np.array([-2.0, 2.5, -1.5, 1.0, 1.0, -2.0, 3.0, 0.5]),
])
def test_simulation_converges_with_V_non_increasing_and_V_dot_as_claimed(sim, x0):
    loop = sim.closed_loop(VALUES, [20, 15], [5, 3], THETA_D)
    tr = simulate(loop, x0, 8.0, n_points=16001)
    assert tr.error()[-1] < 1e-3
    assert np.abs(tr.x[-1, 4:]).max() < 1e-2
    assert np.diff(tr.V).max() <= 1e-10 * tr.V[0]
    dV = np.gradient(tr.V, tr.t, edge_order=2)
    assert np.abs(dV - tr.V_dot).max() < 1e-3 * np.abs(tr.V_dot).max()


def test_V_dot_check_error_is_second_order_in_the_time_step(sim):
    loop = sim.closed_loop(VALUES, [20, 15], [5, 3], THETA_D)
    errors = []
    for n in (2001, 4001):
        tr = simulate(loop, np.zeros(8), 2.0, n_points=n)
        errors.append(np.abs(np.gradient(tr.V, tr.t, edge_order=2) - tr.V_dot).max())
    assert 3.0 < errors[0] / errors[1] < 5.0


def test_gravity_compensation_reaches_q_d_and_plain_pd_does_not():
    sim_g = ElasticSimulator(planar_2r_elastic(gravity=True))
    values = {**VALUES, "k1": 200.0, "k2": 120.0, "g0": 9.81}
    q_d = np.array([math.pi / 4, -math.pi / 6])
    theta_d, u_0 = gravity_compensated_reference(sim_g, values, q_d)
    # Textbook gravity of the planar 2R in a vertical plane.
    c1, c12 = math.cos(q_d[0]), math.cos(q_d.sum())
    g = 9.81 * np.array([(2.0 * 0.25 + 1.5 * 0.5) * c1 + 1.5 * 0.2 * c12, 1.5 * 0.2 * c12])
    assert np.allclose(u_0, g) and np.allclose(theta_d, q_d + g / [200.0, 120.0])
    compensated = simulate(sim_g.closed_loop(values, [80, 60], [10, 6], theta_d, u_0), np.zeros(8), 6.0, 1201)
    assert np.abs(compensated.q[-1] - q_d).max() < 1e-4
    assert np.diff(compensated.V).max() <= 1e-10 * abs(compensated.V).max()
    plain = simulate(sim_g.closed_loop(values, [80, 60], [10, 6], q_d), np.zeros(8), 6.0, 1201)
    assert np.abs(plain.q[-1] - q_d).max() > 0.05
    lam, alpha = gravity_gain_margin(sim_g, values, [80, 60], n_grid=73)
    # alpha <= the Frobenius bound sqrt((a + b)^2 + 3 b^2) of dg/dq = -[[a s1 + b s12, b s12], [b s12, b s12]].
    a, b = 9.81 * (2.0 * 0.25 + 1.5 * 0.5), 9.81 * 1.5 * 0.2
    assert b < alpha <= math.sqrt((a + b) ** 2 + 3 * b**2) < lam


# --- small pieces and bad input ------------------------------------------------------------------

def test_settling_time_of_a_hand_made_signal():
    t = np.linspace(0, 1, 11)
    e = np.array([1, 0.5, 0.3, 0.05, 0.2, 0.01, 0.005, 0.002, 0.001, 0.0, 0.0])
    assert settling_time(t, e, 0.02) == pytest.approx(0.5)
    assert settling_time(t, e + 1, 0.02) == math.inf
    with pytest.raises(ValueError, match="band must be > 0"):
        settling_time(t, e, 0.0)


def test_bad_gains_and_states_raise_clear_errors(sim):
    with pytest.raises(ValueError, match="K_P must be > 0 in every entry"):
        sim.closed_loop(VALUES, [20, -1], [5, 3], THETA_D)
    with pytest.raises(ValueError, match="K_D must have 2 entries"):
        sim.closed_loop(VALUES, [20, 15], [5, 3, 1], THETA_D)
    with pytest.raises(ValueError, match="missing value for the parameter k2"):
        sim.closed_loop({k: v for k, v in VALUES.items() if k != "k2"}, 20, 5, THETA_D)
    with pytest.raises(ValueError, match="K must be > 0 in every entry"):
        sim.closed_loop({**VALUES, "k1": 0.0}, 20, 5, THETA_D)
    loop = sim.closed_loop(VALUES, 20, 5, THETA_D)
    with pytest.raises(ValueError, match="x0 must have 8 entries"):
        simulate(loop, np.zeros(7), 1.0)
    with pytest.raises(ValueError, match="t_final must be > 0"):
        simulate(loop, np.zeros(8), -1.0)
