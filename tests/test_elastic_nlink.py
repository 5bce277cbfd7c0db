"""Planar nR elastic robots (robots.elastic.planar_links), the inverse-free Vdot check and the gravity equilibrium.

References: M(q) and g(q) from numpy geometry (CoM Jacobians and potential energy by central
differences), the adj/det form of the Vdot check (``V_dot_residual``), and the numeric closed loop.
"""
import numpy as np
import pytest
import sympy as sp

from finite_differences import central_difference
from helpers.control.elastic_pd import PDGains, V_dot_residual, V_dot_residual_polynomial, lyapunov, lyapunov_gravity, quadratic
from helpers.control.elastic_sim import ElasticSimulator, gravity_equilibrium, gravity_gain_margin, simulate
from helpers.robots.elastic import planar_elastic, planar_links

L, D, M_, I_ = (0.5, 0.4, 0.3), (0.2, 0.25, 0.1), (2.0, 1.5, 1.0), (0.05, 0.03, 0.01)
G0 = 9.81


def values(n):
    out = {}
    for name, v in (("l", L), ("d", D), ("m", M_), ("I", I_)):
        out.update({f"{name}{i}": v[i - 1] for i in range(1, n + 1)})
    return out


def com_positions(q, n):
    """CoM of each link by numpy geometry: sum of the previous links plus d_i along link i."""
    angles = np.cumsum(q)
    out, joint = [], np.zeros(2)
    for i in range(n):
        u = np.array([np.cos(angles[i]), np.sin(angles[i])])
        out.append(joint + D[i] * u)
        joint = joint + L[i] * u
    return out


@pytest.mark.parametrize("n", [1, 3])
def test_M_and_g_against_numpy_geometry(n):
    model, _ = planar_links(n, gravity=True)
    q = np.array([0.4, -0.7, 1.1][:n])
    vals = {s: {**values(n), "g0": G0}[s.name] for s in model.params}
    M = np.zeros((n, n))
    for i in range(n):
        J = central_difference(lambda x: com_positions(x, n)[i], q)            # 2 x n
        J_w = np.array([1.0] * (i + 1) + [0.0] * (n - i - 1))                  # link i turns with q_1..q_i
        M += M_[i] * J.T @ J + I_[i] * np.outer(J_w, J_w)
    assert np.allclose(model.M_num(q, vals), M, atol=1e-8)
    U = lambda x: G0 * sum(M_[i] * com_positions(x, n)[i][1] for i in range(n))  # noqa: E731
    g = np.array([float(e) for e in model.g.subs(dict(zip(model.q, q))).subs(vals)])
    assert np.allclose(g, central_difference(U, q), atol=1e-7)


def test_planar_links_of_two_keeps_the_names_and_order_of_the_2r():
    model, _ = planar_links(2, gravity=True)
    assert [s.name for s in model.params] == ["l1", "l2", "d1", "d2", "m1", "m2", "I1", "I2", "g0"]


@pytest.mark.parametrize("n, gravity", [(1, False), (2, True), (3, False), (3, True)])
def test_V_dot_without_inverse_is_zero(n, gravity):
    robot = planar_elastic(n, gravity)
    gains = PDGains.symbolic(n)
    if gravity:
        u_0 = sp.Matrix(sp.symbols(f"u_01:{n + 1}", real=True))
        assert V_dot_residual_polynomial(robot, gains, u_0, V=lyapunov_gravity(robot, gains, robot.U, u_0)) == 0
    else:
        assert V_dot_residual_polynomial(robot, gains) == 0


def test_V_dot_without_inverse_agrees_with_the_adjugate_form_on_a_wrong_V():
    robot, gains = planar_elastic(2), PDGains.symbolic(2)
    wrong = lyapunov(robot, gains) - quadratic(gains.theta_d - sp.Matrix(robot.theta), gains.K_P) / 2
    a, b = V_dot_residual_polynomial(robot, gains, V=wrong), V_dot_residual(robot, gains, V=wrong)
    assert a != 0
    rng = np.random.default_rng(1)
    symbols = sorted(a.free_symbols | b.free_symbols, key=lambda s: s.name)
    for _ in range(5):
        point = dict(zip(symbols, rng.uniform(0.5, 2.0, len(symbols))))
        assert float(a.subs(point)) == pytest.approx(float(b.subs(point)), rel=1e-9, abs=1e-12)


def test_V_dot_without_inverse_refuses_a_V_without_the_link_kinetic_energy():
    robot, gains = planar_elastic(1), PDGains.symbolic(1)
    qd = sp.Matrix(robot.qd)
    with pytest.raises(ValueError, match="velocity part"):
        V_dot_residual_polynomial(robot, gains, V=lyapunov(robot, gains) - quadratic(qd, robot.links.M) / 2)


def test_gravity_equilibrium_is_a_rest_point_that_the_closed_loop_reaches():
    sim = ElasticSimulator(planar_elastic(2, gravity=True))
    vals = {**values(2), "k1": 300.0, "k2": 300.0, "B_m1": 0.3, "B_m2": 0.1, "g0": G0}
    K_P, K_D, theta_d = [120.0, 80.0], [25.0, 8.0], [0.6, -0.4]
    lam, alpha = gravity_gain_margin(sim, vals, K_P, n_grid=61)
    assert lam > alpha                                        # a unique equilibrium
    q_e, theta_e = gravity_equilibrium(sim, vals, K_P, theta_d)
    loop = sim.closed_loop(vals, K_P, K_D, theta_d)
    x_e = np.concatenate([q_e, theta_e, np.zeros(4)])
    assert np.max(np.abs(loop.rhs(0.0, x_e))) < 1e-9
    run = simulate(loop, np.zeros(8), 8.0, n_points=401, rtol=1e-9, atol=1e-11, method="LSODA")
    assert np.max(np.abs(run.x[-1] - x_e)) < 1e-4
    assert np.max(np.abs(q_e - theta_d)) > 0.01               # plain PD sags under gravity
