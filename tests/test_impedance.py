"""control.impedance, control.impedance_sim and robots.two_link against independently obtained values:
hand-computed steady states and dampings, the textbook 2R model, finite differences, the closed loop
of each law by forward dynamics, and scipy's solve_ivp of the reduced contact model."""
import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from helpers.control import impedance as imp
from helpers.control.impedance_sim import Gains, fitted_double_root, simulate_contact
from helpers.robots import two_link
from helpers.robots.catalog import d1, d2, I1z, I2z, l1, m1, m2, planar_2r, planar_2r_textbook_M
from helpers.ui.drawing import planar_joint_positions

L = (0.8, 0.6)
VALUES = two_link.parameter_values((3.0, 2.0), (0.4, 0.3), (0.16, 0.06), L, 9.81)


def test_two_link_kinematics_against_numpy_geometry_and_finite_differences():
    rng = np.random.default_rng(1)
    for _ in range(5):
        q, qd = rng.uniform(-3, 3, 2), rng.uniform(-2, 2, 2)
        assert np.allclose(two_link.position(q, L), planar_joint_positions(q, L)[-1], atol=1e-14)
        h = 1e-6
        J_fd = np.column_stack([(planar_joint_positions(q + h * e, L)[-1] - planar_joint_positions(q - h * e, L)[-1]) / (2 * h)
                                for e in np.eye(2)])
        assert np.allclose(two_link.jacobian(q, L), J_fd, atol=1e-8)
        # d/dt (J qd) along q(t) = q + t qd: (J(q + h qd) - J(q - h qd)) qd / 2h
        Jdot_qd = (two_link.jacobian(q + h * qd, L) - two_link.jacobian(q - h * qd, L)) @ qd / (2 * h)
        assert np.allclose(two_link.jacobian_dot_qd(q, qd, L), Jdot_qd, atol=1e-7)
        for elbow in (1, -1):
            back = two_link.inverse_kinematics(two_link.position(q, L), L, elbow)
            assert np.allclose(two_link.position(back, L), two_link.position(q, L), atol=1e-12)
            assert elbow * back[1] >= 0


def test_two_link_model_is_the_textbook_2r():
    q = planar_2r().table.q
    by_name = {s.name: v for s, v in VALUES.items()}
    sub = {m1: by_name["m1"], m2: by_name["m2"], l1: by_name["l1"], d1: by_name["d1"], d2: by_name["d2"],
           I1z: by_name["I_1z"], I2z: by_name["I_2z"]}
    textbook = sp.lambdify([q], planar_2r_textbook_M(q).subs(sub), "numpy")
    for qq in ((0.3, -1.2), (2.0, 0.4)):
        assert np.allclose(two_link.model().M_num(qq, VALUES), textbook(qq), atol=1e-12)
    # gravity along -y0: g2 = m2 g0 d2 cos(q1 + q2), g1 = g2 + (m1 d1 + m2 l1) g0 cos q1
    qq = (0.7, -0.4)
    g2 = 2.0 * 9.81 * 0.3 * math.cos(0.3)
    assert np.allclose(two_link.model().g_num(qq, VALUES), [g2 + (3.0 * 0.4 + 2.0 * 0.8) * 9.81 * math.cos(0.7), g2])


def test_cartesian_inertia_by_hand():
    # M = I, J = diag(2, 4): Lambda = J^-T J^-1 = diag(1/4, 1/16)
    assert np.allclose(imp.cartesian_inertia(np.eye(2), np.diag([2.0, 4.0])), np.diag([0.25, 1 / 16]))
    M = np.array([[3.0, 1.0], [1.0, 2.0]])
    J = np.array([[1.0, 2.0], [0.5, -1.0]])
    Jinv = np.linalg.inv(J)
    assert np.allclose(imp.cartesian_inertia(M, J), Jinv.T @ M @ Jinv)


def _random_state(rng):
    A = rng.normal(size=(2, 2))
    M = A @ A.T + 2 * np.eye(2)
    return imp.RobotState(M, rng.normal(size=2), rng.normal(size=2), rng.normal(size=(2, 2)) + 2 * np.eye(2),
                          rng.normal(size=2), rng.normal(size=2), rng.normal(size=2), rng.normal(size=2))


def test_each_law_gives_its_closed_loop_by_forward_dynamics():
    rng = np.random.default_rng(2)
    M_d, D_d, K_d = np.diag([2.0, 5.0]), np.diag([30.0, 12.0]), np.diag([400.0, 900.0])
    for _ in range(5):
        s, F = _random_state(rng), rng.normal(size=2) * 10
        for tau, inertia in ((imp.torque_with_force(s, F, M_d, D_d, K_d), M_d),
                             (imp.torque_without_force(s, D_d, K_d), imp.cartesian_inertia(s.M, s.J))):
            qdd = np.linalg.solve(s.M, tau + s.J.T @ F - s.c - s.g)     # the robot, with the contact force
            edd = s.J @ qdd + s.Jdot_qd - s.pdd_d                         # e = p - p_d
            assert np.allclose(inertia @ edd + D_d @ s.ed + K_d @ s.e, F, atol=1e-10)
        # the simple law is g - J^T(K e + D ed) and only that
        assert np.allclose(imp.simple_torque(s, D_d, K_d), s.g - s.J.T @ (K_d @ s.e + D_d @ s.ed))


def test_steady_state_and_damping_by_hand():
    K = np.diag([1000.0, 300.0])
    # wall x0 >= 1: x_ss = (1000 * 1.05 + 4000 * 1)/5000 = 1.01, F = -4000 * 0.01 = -40
    x, F = imp.steady_state((1.05, 0.2), K, imp.Wall(0, 1, 1.0, 4000.0))
    assert np.allclose(x, (1.01, 0.2)) and np.allclose(F, (-40.0, 0.0))
    # floor y0 <= 0.5 with k_y = 300: x_ss = (300 * 0.45 + 1200 * 0.5)/1500 = 0.49, F_y = +1200 * 0.01 = 12
    x, F = imp.steady_state((0.3, 0.45), K, imp.Wall(1, -1, 0.5, 1200.0))
    assert np.allclose(x, (0.3, 0.49)) and np.allclose(F, (0.0, 12.0))
    # the reference outside the wall: no contact
    x, F = imp.steady_state((0.9, 0.2), K, imp.Wall(0, 1, 1.0, 4000.0))
    assert np.allclose(x, (0.9, 0.2)) and np.allclose(F, 0.0)
    assert imp.critical_damping(1.0, 500.0, 2000.0) == pytest.approx(100.0)  # 2 sqrt(1 * 2500)
    assert imp.damping_ratio(1.0, 50.0, 500.0, 2000.0) == pytest.approx(0.5)
    assert imp.natural_frequency(2.0, 500.0, 2000.0) == pytest.approx(math.sqrt(1250.0))
    assert np.allclose(imp.Wall(1, -1, 0.5, 1200.0).force((0.0, 0.48)), (0.0, 24.0))
    assert np.allclose(imp.Wall(1, -1, 0.5, 1200.0).force((0.0, 0.52)), 0.0)


@pytest.mark.parametrize("d", [30.0, 100.0, 100.0 * (1 + 1e-9), 300.0])
def test_contact_response_against_solve_ivp(d):
    m, k, k_e, y0 = 1.0, 500.0, 2000.0, -0.01  # critical at d = 2 sqrt(1 * 2500) = 100
    t = np.linspace(0.0, 0.5, 201)
    ref = solve_ivp(lambda _t, x: [x[1], -(d * x[1] + (k + k_e) * x[0]) / m], (0, 0.5), [y0, 0.0], t_eval=t,
                    rtol=1e-11, atol=1e-14).y[0]
    assert np.abs(imp.contact_response(t, y0, m, d, k, k_e) - ref).max() < 1e-9


def test_fitted_double_root_recovers_a_synthetic_response():
    t = np.linspace(0.01, 0.4, 100)
    lam, A, B = fitted_double_root(t, 0.02 * (1 + 25.0 * t) * np.exp(-25.0 * t))
    assert lam == pytest.approx(25.0, rel=1e-9) and B / A == pytest.approx(25.0, rel=1e-8)
    lam, *_ = fitted_double_root(t, np.exp(-10.0 * t) - 0.5 * np.exp(-40.0 * t))  # not a double root
    assert abs(lam - 10.0) > 0.5


def test_simulated_contact_settles_at_the_hand_computed_rest():
    wall = imp.Wall(0, 1, 1.0, 2000.0)
    gains = Gains(np.diag([2.0, 2.0]), np.diag([imp.critical_damping(2.0, 500.0, 2000.0), 80.0]),
                  np.diag([500.0, 800.0]), np.array([1.05, 0.3]))
    q0 = two_link.inverse_kinematics((1.0, 0.3), L, 1)
    run = simulate_contact(L, VALUES, gains, wall, q0, 20 / math.sqrt(1250.0))
    # x_ss = (500 * 1.05 + 2000 * 1)/2500 = 1.01, F = -2000 * 0.01 = -20
    assert np.abs(run.p[-1] - (1.01, 0.3)).max() < 1e-6
    assert np.abs(run.F[-1] - (-20.0, 0.0)).max() < 1e-4
    assert (run.p[:, 0] <= 1.01 + 1e-9).all() and (run.p[:, 0] >= 1.0 - 1e-12).all()


def test_bad_input_raises_a_value_error_naming_it():
    s = _random_state(np.random.default_rng(3))
    with pytest.raises(ValueError, match="stiffness"):
        imp.Wall(0, 1, 1.0, -5.0)
    with pytest.raises(ValueError, match="side"):
        imp.Wall(0, 0, 1.0, 5.0)
    with pytest.raises(ValueError, match="J is singular"):
        imp.cartesian_inertia(np.eye(2), [[1.0, 2.0], [2.0, 4.0]])
    with pytest.raises(ValueError, match="M_d"):
        imp.torque_with_force(s, (0.0, 0.0), np.diag([1.0, -1.0]), np.eye(2), np.eye(2))
    with pytest.raises(ValueError, match="F"):
        imp.torque_with_force(s, (0.0, float("nan")), np.eye(2), np.eye(2), np.eye(2))
    with pytest.raises(ValueError, match="K_d must be diagonal"):
        imp.steady_state((1.0, 0.0), [[1.0, 0.5], [0.5, 1.0]], imp.Wall(0, 1, 1.0, 5.0))
    with pytest.raises(ValueError, match="m_d"):
        imp.critical_damping(0.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="out of reach"):
        two_link.inverse_kinematics((2.0, 0.0), L)
    with pytest.raises(ValueError, match="lengths"):
        two_link.position((0.0, 0.0), (1.0, -1.0))
    with pytest.raises(ValueError, match="law"):
        simulate_contact(L, VALUES, Gains(np.eye(2), np.eye(2), np.eye(2), np.zeros(2)), imp.Wall(0, 1, 1.0, 5.0),
                         (0.0, 1.0), 1.0, law="magic")


def test_symbolic_derivation_gives_both_closed_loops_and_the_contact_formulas():
    out, _ = imp.symbolic_closed_loops()
    assert all(entry == 0 for m in out.values() for entry in m)
    c = imp.symbolic_contact()
    x, x_d, x_e, m_d, d_d, k_d, k_e, s = c["symbols"]
    values = {x_d: 1.05, x_e: 1.0, k_d: 1000.0, k_e: 4000.0, m_d: 1.0}
    assert float(c["x_ss"].subs(values)) == pytest.approx(1.01)        # by hand, as above
    assert float(c["F_ss"].subs(values)) == pytest.approx(-40.0)
    assert float(c["d_crit"].subs(values)) == pytest.approx(2 * math.sqrt(5000.0))
    assert float(c["double root"][0].subs(values)) == pytest.approx(-math.sqrt(5000.0))
