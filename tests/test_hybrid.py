"""control.hybrid and control.hybrid_sim against independently obtained values: a 2R against a horizontal
floor and a vertical wall worked by hand (J, t, n, the command), a 3R's command by hand, finite differences
of the task coordinates, the closed-loop responses written here from the linear loops of the docstring,
the misaligned steady state re-derived here, solve_ivp runs of the full arm, and each mistake's formula."""
import math
import time

import numpy as np
import pytest

from helpers.control import hybrid as hy
from helpers.control import hybrid_sim as hs
from helpers.robots import two_link

L = (0.8, 0.6)
VALUES = two_link.parameter_values((3.0, 2.0), (0.4, 0.3), (0.16, 0.06), L, 9.81)
FLOOR = hy.Surface((0.0, -0.6), 0.0)          # y = -0.6, the robot above it
K_E = 1e4
K_F = 0.25
GAINS = hy.HybridGains(40.0, K_F, 2 * math.sqrt(K_F * K_E))   # critical by hand: 2 sqrt(0.25 * 1e4) = 100


def J_by_hand(q, l=L):
    l1, l2 = l
    s1, c1, s12, c12 = math.sin(q[0]), math.cos(q[0]), math.sin(q[0] + q[1]), math.cos(q[0] + q[1])
    return np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])


def inv2(A):
    (a, b), (c, d) = A
    return np.array([[d, -b], [-c, a]]) / (a * d - b * c)


def test_floor_by_hand():
    q = np.array([-0.4, -1.1])
    J = J_by_hand(q)
    s = hy.solve(q, L, FLOOR, 0.2, -15.0)
    # alpha = 0: t = x0, n = y0, R_t = I, J_t = J
    assert np.allclose(FLOOR.t, [1, 0]) and np.allclose(FLOOR.n, [0, 1])
    assert np.allclose(s.J_t, J, atol=1e-15)
    assert np.allclose(s.S_v, [[1, 0], [0, 0]]) and np.allclose(s.S_f, [[0, 0], [0, 1]])
    assert np.allclose(s.S_v + s.S_f, np.eye(2))
    assert np.allclose(s.qd, inv2(J) @ [0.2, 0.0])
    # tau = J^T (0, f_n) = f_n (second row of J)
    assert np.allclose(s.tau, -15.0 * J[1])
    assert s.natural == ("xd_n = 0", "f_t = 0") and s.artificial == ("xd_t = v_t", "f_n = f_d")


def test_vertical_wall_by_hand_from_two_points():
    # the wall x = 1.1, the robot (base at the origin) on its left: n = -x0, t = (n_y, -n_x) = +y0
    wall = hy.surface_from_points((1.1, -2.0), (1.1, 3.0))
    assert np.allclose(wall.n, [-1, 0], atol=1e-15) and np.allclose(wall.t, [0, 1], atol=1e-15)
    assert math.isclose(wall.alpha, math.pi / 2)
    q = np.array([0.2, 0.9])
    J = J_by_hand(q)
    s = hy.solve(q, L, wall, -0.3, -8.0, g=[1.5, -0.5])
    # R_t^T = [[0, 1], [-1, 0]]: J_t = (J row y ; -J row x)
    assert np.allclose(s.J_t, np.vstack([J[1], -J[0]]), atol=1e-15)
    assert np.allclose(s.qd, inv2(J) @ [0.0, -0.3])           # along +y0 at v_t = -0.3: downward
    # f_base = f_n n = (8, 0): tau = J^T (8, 0) + g
    assert np.allclose(s.tau, 8.0 * J[0] + np.array([1.5, -0.5]))
    assert np.allclose(s.tau_force, 8.0 * J[0])
    err = hy.check_command(s, wall, g=[1.5, -0.5])
    assert err["velocity"] < 1e-14 and err["force"] < 1e-13


def test_oblique_surface_directions():
    # through (1, 0) and (0, 1), the base at the origin: n = -(1, 1)/sqrt 2, t = (n_y, -n_x) = (-1, 1)/sqrt 2
    s = hy.surface_from_points((1.0, 0.0), (0.0, 1.0))
    r = 1 / math.sqrt(2)
    assert np.allclose(s.n, [-r, -r]) and np.allclose(s.t, [-r, r]) and math.isclose(s.alpha, 3 * math.pi / 4)
    rng = np.random.default_rng(3)
    for _ in range(20):
        a, b, base = rng.uniform(-2, 2, 2), rng.uniform(-2, 2, 2), rng.uniform(-2, 2, 2)
        surf = hy.surface_from_points(a, b, base)
        d = (b - a) / np.linalg.norm(b - a)
        assert abs(surf.n @ d) < 1e-14 and abs(abs(surf.t @ d) - 1) < 1e-14
        assert surf.n @ (base - a) > 0                       # toward the robot
        assert math.isclose(surf.t[0] * surf.n[1] - surf.t[1] * surf.n[0], 1.0)   # right-handed
        chk = hy.check_directions(surf, a, b, base)
        assert max(v for k, v in chk.items() if k != "robot side") < 1e-13 and chk["robot side"] > 0
    # a surface not through the two points is seen by the check
    chk = hy.check_directions(hy.Surface((0, 0), 0.1), (0, 0), (1, 0))
    assert chk["n.d"] > 0.09 and chk["points off the line"] > 0.09


def test_task_jacobian_against_finite_differences_and_two_link():
    rng = np.random.default_rng(5)
    for _ in range(5):
        q, qd = rng.uniform(-3, 3, 2), rng.uniform(-2, 2, 2)
        surf = hy.Surface(rng.uniform(-1, 1, 2), rng.uniform(-3, 3))
        R = np.array([[math.cos(surf.alpha), -math.sin(surf.alpha)], [math.sin(surf.alpha), math.cos(surf.alpha)]])
        x = lambda qq: R.T @ (two_link.position(qq, L) - surf.o)  # noqa: E731
        h = 1e-6
        J_fd = np.column_stack([(x(q + h * e) - x(q - h * e)) / (2 * h) for e in np.eye(2)])
        assert np.allclose(hy.task_jacobian(q, L, surf), J_fd, atol=1e-8)
        assert hy.check_task_jacobian(q, L, surf) < 1e-8
        assert np.allclose(hy.jacobian(q, L), two_link.jacobian(q, L), atol=1e-14)
        assert np.allclose(hy.position(q, L), two_link.position(q, L), atol=1e-14)
        assert np.allclose(hy.jacobian_dot_qd(q, qd, L), two_link.jacobian_dot_qd(q, qd, L), atol=1e-13)
    # 3R: orientation row, by differences of (R^T (p - o), q1 + q2 + q3 - alpha)
    l3 = (0.7, 0.5, 0.3)
    q = np.array([0.3, -0.8, 1.1])
    surf = hy.Surface((0.2, -0.4), 0.4)
    assert hy.check_task_jacobian(q, l3, surf) < 1e-8
    assert np.allclose(hy.task_jacobian(q, l3, surf)[2], [1, 1, 1])


def test_3r_command_by_hand():
    l = (0.7, 0.5, 0.3)
    q = np.array([-0.3, -0.9, 0.6])
    th = np.cumsum(q)
    # floor alpha = 0: J rows d p_x/dq, d p_y/dq, (1 1 1)
    Jx = [-sum(l[i] * math.sin(th[i]) for i in range(j, 3)) for j in range(3)]
    Jy = [sum(l[i] * math.cos(th[i]) for i in range(j, 3)) for j in range(3)]
    J = np.array([Jx, Jy, [1, 1, 1]])
    s = hy.solve(q, l, hy.Surface((0, -0.9), 0.0), 0.15, -12.0, omega=0.4)
    assert np.allclose(s.S_v, np.diag([1, 0, 1])) and np.allclose(s.S_f, np.diag([0, 1, 0]))
    assert np.allclose(J @ s.qd, [0.15, 0.0, 0.4])
    assert np.allclose(s.tau, -12.0 * np.array(Jy))                 # no moment at a point contact
    assert len(s.natural) == 3 and "mu = 0" in s.natural
    # oblique: the base-frame check
    surf = hy.Surface((0.3, -0.5), -0.6)
    s = hy.solve(q, l, surf, -0.1, -5.0, omega=-0.2)
    err = hy.check_command(s, surf)
    assert err["velocity"] < 1e-13 and err["force"] < 1e-12


def test_simulation_reaches_commanded_velocity_and_force():
    q0 = hs.configuration_on_surface(L, FLOOR, 0.5)
    assert abs(FLOOR.normal_coordinate(two_link.position(q0, L))) < 1e-12
    run = hs.simulate_hybrid(L, VALUES, FLOOR, K_E, GAINS, 0.1, -10.0, q0, 0.5)
    # the linear loops by hand: xd_t = v_t (1 - e^{-k_v t}); critically damped force from x_n = 0 at rest,
    # w = sqrt(k_f k_e) = 50: f_n = f_d (1 - (1 + w t) e^{-w t})
    t = run.t
    assert np.allclose(run.v[:, 0], 0.1 * (1 - np.exp(-40.0 * t)), atol=1e-7)
    assert np.allclose(run.f_n, -10.0 * (1 - (1 + 50 * t) * np.exp(-50 * t)), atol=2e-5)
    assert np.allclose(run.f_n, hy.aligned_force_response(t, -10.0, K_F, K_E), atol=2e-5)
    assert np.all(run.x_n <= 1e-12)                                  # stays in contact
    assert abs(run.f_n[-1] + 10.0) < 1e-4 and abs(run.v[-1, 0] - 0.1) < 1e-7
    chk = hs.check_hybrid(run, 0.1, -10.0)
    assert chk["v_t error"] < 1e-6 and chk["f_n error"] < 1e-4 and chk["v_n error"] < 1e-6


def _steady_by_hand(v, f_d, d, k_f, k_d):
    # at rest in contact: w = -v tan d, k_f (f_d - cos d f_n) = k_d w
    f_n = (f_d + k_d / k_f * v * math.tan(d)) / math.cos(d)
    return f_n, v * math.cos(d) - math.sin(d) * (-v * math.tan(d))


@pytest.mark.parametrize("deg", [4.0, -4.0])
def test_misaligned_frame_steady_state(deg):
    d = math.radians(deg)
    q0 = hs.configuration_on_surface(L, FLOOR, 0.5)
    f_ss, v_ss = _steady_by_hand(0.1, -10.0, d, K_F, GAINS.k_d)
    ss = hy.misaligned_steady_state(0.1, -10.0, d, GAINS)
    assert ss.contact and math.isclose(ss.f_n, f_ss, rel_tol=1e-12) and math.isclose(ss.v_t, v_ss, rel_tol=1e-12)
    # small delta: error ~ (k_d/k_f) v delta = 400 * 0.1 * delta (first order)
    assert abs(ss.f_n_error - 40.0 * d) < 0.05 * abs(40.0 * d)
    run = hs.simulate_hybrid(L, VALUES, FLOOR, K_E, GAINS, 0.1, -10.0, q0, 0.5, delta=d)
    assert abs(run.f_n[-1] - f_ss) < 1e-4 and abs(run.v[-1, 0] - v_ss) < 1e-7 and abs(run.v[-1, 1]) < 1e-7
    assert abs(run.f_n[-1] + 10.0) > 2.0                             # a visible error of about 2.8 N
    chk = hs.check_hybrid(run, 0.1, -10.0, d, GAINS)
    assert chk["f_n error"] < 1e-4 and chk["v_t error"] < 1e-6


def test_misaligned_error_does_not_grow_with_k_e_for_fixed_gains():
    d = math.radians(-3.0)
    q0 = hs.configuration_on_surface(L, FLOOR, 0.4)
    gains = hy.HybridGains(40.0, 0.25, 100.0)
    ends = [hs.simulate_hybrid(L, VALUES, FLOOR, k_e, gains, 0.1, -10.0, q0, 0.6, delta=d, samples=11).f_n[-1]
            for k_e in (1e4, 4e4)]
    f_ss, _ = _steady_by_hand(0.1, -10.0, d, 0.25, 100.0)
    assert abs(ends[0] - f_ss) < 1e-4 and abs(ends[1] - f_ss) < 1e-4


def test_misaligned_loss_of_contact_drift():
    d = math.radians(20.0)
    # f_d cos d + (k_d/k_f) v sin d = -9.40 + 13.68 > 0: the robot leaves; drift v sin d + (k_f/k_d) f_d cos d
    drift = 0.1 * math.sin(d) + 0.25 / 100.0 * (-10.0) * math.cos(d)
    ss = hy.misaligned_steady_state(0.1, -10.0, d, GAINS)
    assert not ss.contact and math.isclose(ss.v_n, drift) and ss.f_n == 0.0
    q0 = hs.configuration_on_surface(L, FLOOR, 0.4)
    run = hs.simulate_hybrid(L, VALUES, FLOOR, K_E, GAINS, 0.1, -10.0, q0, 0.5, delta=d)
    assert run.f_n[-1] == 0.0 and run.x_n[-1] > 0 and abs(run.v[-1, 1] - drift) < 1e-6
    assert hs.check_hybrid(run, 0.1, -10.0, d, GAINS)["v_n error"] < 1e-5


def test_kinematic_command_force_grows_with_k_e_and_time():
    d = math.radians(-2.0)
    q0 = hs.configuration_on_surface(L, FLOOR, 0.4)
    for k_e in (1e4, 3e4):
        run = hs.simulate_kinematic(L, FLOOR, k_e, 0.1, q0, 0.5, delta=d, samples=21)
        assert np.allclose(run.f_n, k_e * 0.1 * math.sin(d) * run.t, atol=1e-6)   # k_e v t sin(delta), by hand
        assert np.allclose(run.f_n, hy.kinematic_normal_force(run.t, 0.1, d, k_e), atol=1e-6)
        assert math.isclose(hy.kinematic_force_rate(0.1, d, k_e), k_e * 0.1 * math.sin(d))
    # leaving the surface when v sin(delta) > 0: no force
    run = hs.simulate_kinematic(L, FLOOR, 1e4, 0.1, q0, 0.3, delta=-d, samples=5)
    assert np.all(run.f_n == 0.0) and run.x_n[-1] > 0


def test_critical_damping_and_frequency():
    assert math.isclose(hy.critical_damping(0.25, 1e4), 100.0)
    assert math.isclose(hy.force_loop_frequency(0.25, 1e4, math.radians(60)), 25.0)


def test_slowest_rate():
    # critical k_d = 2 sqrt(k_f k_e): the double root -sqrt(k_f k_e) = -50, slower than k_v = 80
    assert math.isclose(hy.slowest_rate(hy.HybridGains(80.0, 0.25, 100.0), 1e4), 50.0)
    # at delta = 60 deg, k_f k_e cos^2 = 625: with k_d = 50 the double root -25 of s^2 + 50 s + 625
    assert math.isclose(hy.slowest_rate(hy.HybridGains(80.0, 0.25, 50.0), 1e4, math.radians(60)), 25.0, rel_tol=1e-6)
    # overdamped: the slower root of s^2 + 101 s + 100 is -1; a slower velocity loop k_v = 0.5 wins
    assert math.isclose(hy.slowest_rate(hy.HybridGains(80.0, 0.01, 101.0), 1e4), 1.0)
    assert math.isclose(hy.slowest_rate(hy.HybridGains(0.5, 0.01, 101.0), 1e4), 0.5)


OBLIQUE = hy.Surface((0.4, -0.5), math.radians(25.0))
Q = np.array([-0.5, -1.2])
G = np.array([2.0, -0.7])


def _right():
    s = hy.solve(Q, L, OBLIQUE, 0.12, -9.0, g=G)
    return s.qd, s.tau


def test_mistakes_from_their_formulas():
    J = J_by_hand(Q)
    a = OBLIQUE.alpha
    t, n = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
    R = np.column_stack([t, n])
    J_t = R.T @ J
    qd_ok, tau_ok = _right()
    assert np.allclose(qd_ok, np.linalg.solve(J, 0.12 * t)) and np.allclose(tau_ok, J.T @ (-9.0 * n) + G)
    cases = {
        "swapped": (hy.mistake_swapped_selection, inv2(J_t) @ [0, 0.12], J_t.T @ [-9.0, 0] + G),
        "base J": (hy.mistake_base_jacobian, inv2(J) @ [0.12, 0], J.T @ [0, -9.0] + G),
        "inverse": (hy.mistake_inverse_for_force, qd_ok, inv2(J_t) @ [0, -9.0] + G),
        "sign": (hy.mistake_force_sign, qd_ok, -J_t.T @ [0, -9.0] + G),
        "n as t": (hy.mistake_normal_as_tangent, -0.12 * inv2(J) @ n, -9.0 * J.T @ t + G),
        "R not transposed": (hy.mistake_rotation_not_transposed, inv2(R @ J) @ [0.12, 0], (R @ J).T @ [0, -9.0] + G),
    }
    for name, (f, qd, tau) in cases.items():
        c = f(Q, L, OBLIQUE, 0.12, -9.0, g=G)
        assert np.allclose(c.qd, qd) and np.allclose(c.tau, tau), name
        assert not (np.allclose(c.qd, qd_ok) and np.allclose(c.tau, tau_ok)), name
    assert set(hy.MISTAKES.values()) == {f for f, _, _ in cases.values()}


@pytest.mark.parametrize("call, name", [
    (lambda: hy.solve(Q, (0.8, 0.6, 0.4, 0.2), OBLIQUE, 0.1, -1.0), "lengths"),
    (lambda: hy.solve([0.1, float("nan")], L, OBLIQUE, 0.1, -1.0), "q"),
    (lambda: hy.solve(Q, L, OBLIQUE, 0.1, 2.0), "f_n"),
    (lambda: hy.solve(Q, L, OBLIQUE, float("inf"), -1.0), "v_t"),
    (lambda: hy.solve(Q, L, OBLIQUE, 0.1, -1.0, omega=0.3), "omega"),
    (lambda: hy.solve([0.3, 0.0], L, OBLIQUE, 0.1, -1.0), "J_t"),
    (lambda: hy.solve(Q, L, OBLIQUE, 0.1, -1.0, g=[1.0]), "g"),
    (lambda: hy.solve(Q, L, "floor", 0.1, -1.0), "surface"),
    (lambda: hy.Surface((0.0, float("nan")), 0.0), "o"),
    (lambda: hy.surface_from_points((1, 1), (1, 1)), "p_b"),
    (lambda: hy.surface_from_points((1, 0), (0, 1), (0.5, 0.5)), "robot_point"),
    (lambda: hy.HybridGains(1.0, -0.1, 1.0), "k_f"),
    (lambda: hy.misaligned_steady_state(0.1, -1.0, math.pi / 2, GAINS), "delta"),
    (lambda: hy.critical_damping(0.25, 0.0), "k_e"),
    (lambda: hy.slowest_rate(GAINS, -1.0), "k_e"),
    (lambda: hy.slowest_rate((1.0, 1.0, 1.0), 1e4), "gains"),
    (lambda: hs.simulate_hybrid(L, VALUES, FLOOR, K_E, GAINS, 0.1, -1.0, Q, -0.5), "t_final"),
    (lambda: hs.simulate_hybrid(L, VALUES, FLOOR, K_E, GAINS, 0.1, 1.0, Q, 0.5), "f_n"),
    (lambda: hs.configuration_on_surface(L, hy.Surface((5.0, 0.0), 1.0)), "p"),
])
def test_bad_inputs(call, name):
    with pytest.raises(ValueError, match=f"^{name}"):
        call()


def test_one_solve_and_verification_is_fast():
    two_link.model().M_function(VALUES)   # the model's one-time derivation, shared by every variant
    start = time.perf_counter()
    s = hy.solve(Q, L, OBLIQUE, 0.12, -9.0, g=two_link.model().g_num(Q, VALUES))
    hy.check_command(s, OBLIQUE, two_link.model().g_num(Q, VALUES))
    hy.check_task_jacobian(Q, L, OBLIQUE)
    q0 = hs.configuration_on_surface(L, OBLIQUE, 0.1)
    d = math.radians(3.0)
    run = hs.simulate_hybrid(L, VALUES, OBLIQUE, K_E, GAINS, 0.1, -9.0, q0, 0.5, delta=d)
    chk = hs.check_hybrid(run, 0.1, -9.0, d, GAINS)
    elapsed = time.perf_counter() - start
    assert chk["f_n error"] < 1e-4
    assert elapsed < 2.0, elapsed
