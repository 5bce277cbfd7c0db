"""robots.identification against independently obtained values: Pinocchio's RNEA and generalized
gravity on models built here, the regressors typed in from the textbook, a pendulum worked by hand,
numpy's lstsq / pinv / cond / matrix_rank, and every mistake recomputed from its stated formula."""
import math
import time

import numpy as np
import pinocchio as pin
import pytest

from helpers.estimation import identification as idn

PENDULUM = dict(m=(1.5,), d=(0.3,), I=(0.02,), l=(0.6,), g0=9.81)
ARM = dict(m=(3.0, 2.0), d=(0.4, 0.3), I=(0.16, 0.06), l=(0.8, 0.6), g0=9.81)
RICH_2R = idn.Trajectory((0.2, -0.5), ((1.0, 0.4), (0.8, 0.3)), ((1.0, 2.3), (1.5, 3.1)))
RICH_1 = idn.Trajectory((0.3,), ((1.0, 0.5),), ((1.3, 2.9),))
T = np.linspace(0.0, 10.0, 60)


def robots():
    for friction in (False, True):
        yield idn.Robot("pendulum", **PENDULUM, friction=friction, F_v=(0.1,) if friction else None)
        for kind in ("2R_horizontal", "2R_vertical"):
            yield idn.Robot(kind, **ARM, friction=friction, F_v=(0.5, 0.3) if friction else None)


def by_hand_Y(kind, friction, q, qd, qdd):
    """The regressors of the module docstring, typed in from the textbook 2R and the pendulum."""
    if kind == "pendulum":
        row = [qdd[0], math.cos(q[0])] + ([qd[0]] if friction else [])
        return np.array([row])
    c1, c2, s2, c12 = math.cos(q[0]), math.cos(q[1]), math.sin(q[1]), math.cos(q[0] + q[1])
    r1 = [qdd[0], c2 * (2 * qdd[0] + qdd[1]) - s2 * (2 * qd[0] * qd[1] + qd[1] ** 2), qdd[1]]
    r2 = [0.0, c2 * qdd[0] + s2 * qd[0] ** 2, qdd[0] + qdd[1]]
    if kind == "2R_vertical":
        r1 += [c1, c12]
        r2 += [0.0, c12]
    if friction:
        r1 += [qd[0], 0.0]
        r2 += [0.0, qd[1]]
    return np.array([r1, r2])


def by_hand_a(robot):
    (m1, *m), (d1, *d), (I1, *I), (l1, *_) = robot.m, robot.d, robot.I, robot.l
    g = robot.g0
    if robot.kind == "pendulum":
        a = [I1 + m1 * d1 * d1, m1 * d1 * g]
    else:
        m2, d2, I2 = m[0], d[0], I[0]
        a = [I1 + m1 * d1**2 + I2 + m2 * (l1**2 + d2**2), m2 * l1 * d2, I2 + m2 * d2**2]
        if robot.kind == "2R_vertical":
            a += [g * (m1 * d1 + m2 * l1), g * m2 * d2]
    return np.array(a + (list(robot.F_v) if robot.friction else []))


def pinocchio_tau(robot, q, qd, qdd, gravity=True, friction=True):
    """RNEA on the Pinocchio model, gravity set here (not by the code under test), plus F_v qd."""
    model = idn.pinocchio_model(robot)
    g = robot.g0 if (gravity and robot.kind != "2R_horizontal") else 0.0
    model.gravity = pin.Motion(np.array([0.0, -g, 0.0]), np.zeros(3))
    tau = np.array(pin.rnea(model, model.createData(), np.array(q), np.array(qd), np.array(qdd)))
    return tau + (np.array(robot.F_v) * qd if friction else 0.0)


def test_regressor_times_a_is_pinocchio_rnea_at_random_points():
    rng = np.random.default_rng(3)
    for robot in robots():
        reg, a = robot.regressor, idn.coefficients(robot)
        assert np.allclose(a, by_hand_a(robot), rtol=1e-15, atol=0)
        for _ in range(8):
            q, qd, qdd = rng.uniform(-3, 3, robot.n), rng.normal(0, 2, robot.n), rng.normal(0, 3, robot.n)
            Y = reg.Y(q, qd, qdd)
            assert Y.shape == (robot.n, reg.p)
            assert np.allclose(Y, by_hand_Y(robot.kind, robot.friction, q, qd, qdd), atol=1e-13)
            assert np.allclose(Y @ a, pinocchio_tau(robot, q, qd, qdd), atol=1e-11)
        assert idn.check_regressor_pinocchio(robot, 10, 1) < 1e-11
        assert idn.check_regressor_lagrange(robot, 10, 1) < 1e-11


def test_horizontal_2r_has_no_gravity_but_the_pinocchio_arm_in_a_vertical_plane_has():
    horizontal = idn.Robot("2R_horizontal", **ARM)
    q = np.array([0.4, -1.1])
    model = idn.pinocchio_model(horizontal)
    assert np.allclose(pin.computeGeneralizedGravity(model, model.createData(), q), 0.0, atol=1e-15)
    vertical = idn.Robot("2R_vertical", **ARM)
    model = idn.pinocchio_model(vertical)
    g = pin.computeGeneralizedGravity(model, model.createData(), q)
    g2 = 2.0 * 9.81 * 0.3 * math.cos(q.sum())  # m2 g0 d2 c12
    assert np.allclose(g, [g2 + (3.0 * 0.4 + 2.0 * 0.8) * 9.81 * math.cos(q[0]), g2], atol=1e-12)


def test_pendulum_worked_by_hand():
    robot = idn.Robot("pendulum", m=(2.0,), d=(0.5,), I=(0.1,), l=(1.0,), g0=10.0, friction=True, F_v=(0.4,))
    # a = (I + m d^2, m d g0, F_v) = (0.6, 10, 0.4)
    assert np.allclose(idn.coefficients(robot), [0.6, 10.0, 0.4])
    # three states chosen so that Ybar = [qdd, cos q, qd] is easy: tau = 0.6 qdd + 10 cos q + 0.4 qd
    Q = np.array([[0.0], [math.pi / 2], [math.pi]])
    QD, QDD = np.array([[0.0], [1.0], [0.0]]), np.array([[1.0], [0.0], [0.0]])
    Y = robot.regressor.stacked(Q, QD, QDD)
    assert np.allclose(Y, [[1, 1, 0], [0, 0, 1], [0, -1, 0]], atol=1e-15)
    tau = idn.tau_samples(robot, Q, QD, QDD)
    assert np.allclose(tau, [0.6 + 10.0, 0.4, -10.0], atol=1e-12)
    # by hand: a2 = -tau_3, a3 = tau_2, a1 = tau_1 - a2
    a_hat, e = idn.least_squares(Y, tau)
    assert np.allclose(a_hat, [tau[0] + tau[2], -tau[2], tau[1]], atol=1e-12)
    assert np.allclose(e, 0, atol=1e-12)
    # an overdetermined one: rows [1, 0], [1, 0], [0, 1] -> ahat = (mean(tau_1, tau_2), tau_3), residual +-(tau_1 - tau_2)/2
    Yo, to = np.array([[1.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), np.array([2.0, 3.0, 7.0])
    a_hat, e = idn.least_squares(Yo, to)
    assert np.allclose(a_hat, [2.5, 7.0]) and np.allclose(e, [-0.5, 0.5, 0.0])


def test_trajectory_derivatives_by_finite_differences():
    tr = idn.Trajectory((0.2, -0.5), ((1.0, 0.4), (0.8, 0.3)), ((1.0, 2.3), (1.5, 3.1)), V=(0.1, -0.2))
    t, h = np.array([0.3, 1.7, 4.0]), 1e-5
    Q, QD, QDD = tr.sample(t)
    assert np.allclose(Q[:, 0], 0.2 + 0.1 * t + np.sin(t) + 0.4 * np.sin(2.3 * t))
    assert np.allclose(QD, (tr.sample(t + h)[0] - tr.sample(t - h)[0]) / (2 * h), atol=1e-8)
    assert np.allclose(QDD, (tr.sample(t + h)[1] - tr.sample(t - h)[1]) / (2 * h), atol=1e-8)


def test_noise_free_recovery_is_exact():
    for robot in robots():
        tr = RICH_1 if robot.n == 1 else RICH_2R
        result = idn.solve(robot, tr, T)
        assert result.Y_bar.shape == (len(T) * robot.n, robot.regressor.p) and result.tau_bar.shape == (len(T) * robot.n,)
        assert result.rank.rank == robot.regressor.p and result.excitation.identifiable
        assert np.allclose(result.a_hat, by_hand_a(robot), rtol=1e-9, atol=1e-9)
        # the data are Pinocchio's, sample by sample
        tau = np.concatenate([pinocchio_tau(robot, q, qd, qdd) for q, qd, qdd in zip(result.Q, result.QD, result.QDD)])
        assert np.allclose(result.tau_bar, tau, atol=1e-12)
        assert result.residual_norm < 1e-9
        check = idn.check_recovery(robot, tr, T)
        assert check["max_relative_error"] < 1e-9 and check["rank"] == check["p"]


def test_least_squares_against_numpy_lstsq_and_pinv_also_rank_deficient():
    rng = np.random.default_rng(5)
    robot = idn.Robot("2R_vertical", **ARM, friction=True, F_v=(0.5, 0.3))
    for tr in (RICH_2R, idn.Trajectory((0.2, 0.0), ((1.0, 0.4), (0.0, 0.0)), ((1.0, 2.3), (1.5, 3.1)))):
        result = idn.solve(robot, tr, T, sigma=0.05, rng=rng)
        ref = np.linalg.lstsq(result.Y_bar, result.tau_bar, rcond=None)[0]  # minimum norm
        assert np.allclose(result.a_hat, ref, atol=1e-9)
        assert np.allclose(result.a_hat, np.linalg.pinv(result.Y_bar) @ result.tau_bar, atol=1e-9)
        assert np.allclose(result.residual, result.tau_bar - result.Y_bar @ ref, atol=1e-9)


def test_noise_is_seeded_and_its_standard_deviations_are_the_covariance_formula():
    robot = idn.Robot("2R_vertical", **ARM)
    r1 = idn.solve(robot, RICH_2R, T, sigma=0.05, rng=np.random.default_rng(7))
    r2 = idn.solve(robot, RICH_2R, T, sigma=0.05, rng=np.random.default_rng(7))
    assert np.array_equal(r1.tau_bar, r2.tau_bar)
    clean = idn.solve(robot, RICH_2R, T)
    w = np.random.default_rng(7).normal(0.0, 0.05, clean.tau_bar.size)
    assert np.allclose(r1.tau_bar, clean.tau_bar + w, atol=1e-14)
    std = idn.standard_deviations(r1.Y_bar, 0.05)
    assert np.allclose(std, 0.05 * np.sqrt(np.diag(np.linalg.inv(r1.Y_bar.T @ r1.Y_bar))), rtol=1e-9)
    assert np.all(np.abs(r1.error) < 5 * std)  # a 5-sigma band for one seeded draw


def test_condition_number_and_rank_against_numpy():
    robot = idn.Robot("2R_vertical", **ARM, friction=True, F_v=(0.5, 0.3))
    result = idn.solve(robot, RICH_2R, T)
    Y = result.Y_bar
    assert math.isclose(result.rank.condition_number, np.linalg.cond(Y), rel_tol=1e-10)
    sv = np.linalg.svd(Y, compute_uv=False)
    assert math.isclose(result.rank.condition_number, sv[0] / sv[-1], rel_tol=1e-12)
    assert result.rank.rank == np.linalg.matrix_rank(Y) == 7
    assert math.isclose(result.rank.tolerance, max(Y.shape) * np.finfo(float).eps * max(sv[0], 1.0))
    c = idn.check_rank(Y)
    assert c["rank"] == c["numpy_rank"] == c["qr_rank"] == 7 and math.isclose(c["numpy_cond"], c["condition_number"])
    # a rank-deficient one: kappa is infinite, the rank matches numpy's
    bad = idn.solve(robot, idn.Trajectory((0.2, 0.0), ((1.0, 0.4), (0.0, 0.0)), ((1.0, 2.3), (1.5, 3.1))), T)
    assert bad.rank.rank == np.linalg.matrix_rank(bad.Y_bar) == 5 and bad.rank.condition_number == math.inf
    c = idn.check_rank(bad.Y_bar)
    assert c["qr_rank"] == 5 and c["largest_dropped_over_scale"] < 1e-13 < 1e-3 < c["smallest_kept_over_scale"]


def _rank_drop(robot, tr, t=T):
    """The rank of Ybar from numpy alone, and the exact null check Ybar v = 0 of every reported direction."""
    result = idn.solve(robot, tr, t)
    Y = result.Y_bar
    for d in result.excitation.directions:
        assert np.linalg.norm(Y @ d.v) <= 1e-12 * max(np.linalg.norm(Y), 1.0) * np.linalg.norm(d.v)
    return int(np.linalg.matrix_rank(Y, tol=max(Y.shape) * np.finfo(float).eps * max(np.linalg.norm(Y, 2), 1.0))), result


def test_2r_with_joint_2_fixed_at_zero_loses_a1_a2_a3_separately_and_F_v2():
    robot = idn.Robot("2R_vertical", **ARM, friction=True, F_v=(0.5, 0.3))
    rank, result = _rank_drop(robot, idn.Trajectory((0.2, 0.0), ((1.0, 0.4), (0.0, 0.0)), ((1.0, 2.3), (1.5, 3.1))))
    ex = result.excitation
    assert rank == ex.rank == 5 and not ex.identifiable
    combo, friction = ex.directions
    # by hand: with s2 = 0, c2 = 1: Y_a2 = c2 (2 Y_a1 + Y_a3), i.e. v = (2, -1, 1) / 2
    assert np.allclose(combo.v, [1.0, -0.5, 0.5, 0, 0, 0, 0], atol=1e-10)
    assert combo.coefficients == ("a1", "a2", "a3") and combo.causes == (("rest", 2, 0.0),) and combo.value_matters
    assert "joint 2 at rest" in combo.reason and "sin q2 = 0" in combo.reason
    assert np.allclose(friction.v, np.eye(7)[6]) and friction.coefficients == ("a7",) and not friction.value_matters
    assert ex.not_identifiable == ("a1", "a2", "a3", "a7")
    # folded at q2 = pi: c2 = -1, v = (-2, -1, -1) / -2
    rank, result = _rank_drop(robot, idn.Trajectory((0.2, math.pi), ((1.0, 0.4), (0.0, 0.0)), ((1.0, 2.3), (1.5, 3.1))))
    assert rank == 5 and np.allclose(result.excitation.directions[0].v[:3], [1.0, 0.5, 0.5], atol=1e-10)


def test_2r_with_joint_2_fixed_at_a_generic_angle_loses_only_F_v2():
    robot = idn.Robot("2R_vertical", **ARM, friction=True, F_v=(0.5, 0.3))
    rank, result = _rank_drop(robot, idn.Trajectory((0.2, 0.7), ((1.0, 0.4), (0.0, 0.0)), ((1.0, 2.3), (1.5, 3.1))))
    assert rank == 6 and result.excitation.not_identifiable == ("a7",)
    assert np.allclose(result.a_hat[:6], by_hand_a(robot)[:6], rtol=1e-9)  # s2 qd1^2 separates a2
    robot = idn.Robot("2R_horizontal", **ARM)
    rank, result = _rank_drop(robot, idn.Trajectory((0.2, 0.7), ((1.0, 0.4), (0.0, 0.0)), ((1.0, 2.3), (1.5, 3.1))))
    assert rank == 3 and result.excitation.identifiable


def test_2r_with_joint_1_at_rest_and_constant_velocities():
    robot = idn.Robot("2R_vertical", **ARM, friction=True, F_v=(0.5, 0.3))
    rank, result = _rank_drop(robot, idn.Trajectory((0.3, 0.2), ((0.0, 0.0), (0.8, 0.3)), ((1.0, 2.3), (1.5, 3.1))))
    assert rank == 5 and result.excitation.not_identifiable == ("a1", "a6")
    # at cos q1 = 0 the gravity column c1 of a4 vanishes too
    rank, result = _rank_drop(robot, idn.Trajectory((math.pi / 2, 0.2), ((0.0, 0.0), (0.8, 0.3)), ((1.0, 2.3), (1.5, 3.1))))
    assert rank == 4 and result.excitation.not_identifiable == ("a1", "a4", "a6")
    a4 = [d for d in result.excitation.directions if d.coefficients == ("a4",)][0]
    assert a4.value_matters and a4.causes[0][:2] == ("rest", 1)
    # both joints at constant velocity: qdd = 0, so a1 and a3 (accelerations only) are lost
    robot = idn.Robot("2R_horizontal", **ARM)
    tr = idn.Trajectory((0.3, 0.2), ((0.0,), (0.0,)), ((1.0,), (1.0,)), V=(0.5, -0.7))
    rank, result = _rank_drop(robot, tr)
    assert rank == 1 and result.excitation.not_identifiable == ("a1", "a3")
    a1, a3 = result.excitation.directions
    assert a1.causes == (("constant_velocity", 1, 0.5),)  # qdd1 alone: a1 multiplies qdd1 only
    assert [c[:2] for c in a3.causes] == [("constant_velocity", 1), ("constant_velocity", 2)]  # qdd1 + qdd2
    assert math.isclose(result.a_hat[1], by_hand_a(robot)[1], rel_tol=1e-9)  # a2 through s2 qd^2


def test_whole_arm_at_rest_keeps_only_gravity():
    robot = idn.Robot("2R_vertical", **ARM, friction=True, F_v=(0.5, 0.3))
    rank, result = _rank_drop(robot, idn.Trajectory((0.3, 0.4), ((0.0,), (0.0,)), ((1.0,), (1.0,))))
    assert rank == 2 and result.excitation.not_identifiable == ("a1", "a2", "a3", "a6", "a7")
    assert np.allclose(result.a_hat[3:5], by_hand_a(robot)[3:5], rtol=1e-9)


def test_pendulum_non_exciting_trajectories():
    robot = idn.Robot("pendulum", **PENDULUM, friction=True, F_v=0.1)
    # at rest: only m d g0 cos q is seen
    rank, result = _rank_drop(robot, idn.Trajectory((0.4,), (0.0,), (1.0,)))
    assert rank == 1 and result.excitation.not_identifiable == ("a1", "a3")
    # at rest hanging straight down: nothing is seen
    rank, result = _rank_drop(robot, idn.Trajectory((-math.pi / 2,), (0.0,), (1.0,)))
    assert rank == result.rank.rank == 0 and result.excitation.not_identifiable == ("a1", "a2", "a3")
    # constant velocity: a1 lost
    rank, result = _rank_drop(robot, idn.Trajectory((0.4,), (0.0,), (1.0,), V=(1.5,)))
    assert rank == 2 and result.excitation.not_identifiable == ("a1",)
    # a sine sampled once a period: every sample is the same state (qdd = 0 there)
    rank, result = _rank_drop(robot, idn.Trajectory((0.3,), (1.0,), (2.0,)), [0.0, math.pi, 2 * math.pi])
    assert rank == 1 and result.excitation.not_identifiable == ("a1", "a2", "a3")
    assert ("samples",) in [c for d in result.excitation.directions for c in d.causes]
    # too few samples for the coefficients
    rank, result = _rank_drop(robot, RICH_1, [0.5, 1.1])
    assert rank == 2 and "too few samples" in result.excitation.directions[0].reason


def test_horizontal_plane_data_with_the_vertical_regressor_is_not_an_excitation_failure():
    horizontal = idn.Robot("2R_horizontal", **ARM)
    Q, QD, QDD = RICH_2R.sample(T)
    reg = idn.Regressor("2R_vertical")
    Y = reg.stacked(Q, QD, QDD)
    tau = idn.tau_samples(horizontal, Q, QD, QDD)
    assert idn.excitation(reg, Q, QD, QDD).identifiable and np.linalg.matrix_rank(Y) == 5
    a_hat, _ = idn.least_squares(Y, tau)
    assert np.allclose(a_hat, list(by_hand_a(horizontal)) + [0.0, 0.0], atol=1e-9)


def test_the_mistakes_recomputed_from_their_formulas():
    robot = idn.Robot("2R_vertical", **ARM, friction=True, F_v=(0.5, 0.3))
    result = idn.solve(robot, RICH_2R, T, sigma=0.05, rng=np.random.default_rng(11))
    Y, tau, p = result.Y_bar, result.tau_bar, 7
    # columns a2 <-> a3 swapped: (Ybar P)^# taubar, i.e. ahat with entries 2 and 3 exchanged
    P = np.eye(p)[:, [0, 2, 1, 3, 4, 5, 6]]
    swapped = idn.mistake_columns_swapped(Y, tau)
    assert np.allclose(swapped, np.linalg.pinv(Y @ P) @ tau, atol=1e-10)
    assert np.allclose(swapped, result.a_hat[[0, 2, 1, 3, 4, 5, 6]], atol=1e-10)
    assert np.allclose(idn.mistake_columns_swapped(Y, tau, 3, 4), result.a_hat[[0, 1, 2, 4, 3, 5, 6]], atol=1e-10)
    # Ybar^T taubar
    assert np.allclose(idn.mistake_transpose(Y, tau), [Y[:, j] @ tau for j in range(p)])
    # the first p rows solved as a square system
    first = idn.mistake_first_rows(Y, tau)
    assert np.allclose(first, np.linalg.solve(Y[:p], tau[:p]), atol=1e-8)
    assert np.linalg.norm(first - result.a_true) > np.linalg.norm(result.a_hat - result.a_true)
    # noise-free, the square solve is right: the mistake only shows with noise
    clean = idn.solve(robot, RICH_2R, T)
    assert np.allclose(idn.mistake_first_rows(clean.Y_bar, clean.tau_bar), clean.a_true, atol=1e-8)
    # the normal matrix's condition number: kappa^2
    kappa2 = idn.mistake_condition_of_normal_matrix(Y)
    assert math.isclose(kappa2, np.linalg.cond(Y.T @ Y), rel_tol=1e-8)
    assert math.isclose(kappa2, np.linalg.cond(Y) ** 2, rel_tol=1e-8)
    # the rank as the number of coefficients, also where the true rank is 5
    bad = idn.solve(robot, idn.Trajectory((0.2, 0.0), ((1.0, 0.4), (0.0, 0.0)), ((1.0, 2.3), (1.5, 3.1))), T)
    assert idn.mistake_rank_as_count(bad.Y_bar) == 7 != np.linalg.matrix_rank(bad.Y_bar)
    # tau without gravity: RNEA with zero gravity, plus friction; tau without friction: RNEA alone
    Q, QD, QDD = clean.Q, clean.QD, clean.QDD
    a = clean.a_true
    no_g = np.concatenate([pinocchio_tau(robot, q, qd, qdd, gravity=False) for q, qd, qdd in zip(Q, QD, QDD)])
    assert np.allclose(idn.mistake_tau_without_term(robot.regressor, a, Q, QD, QDD, "gravity"), no_g, atol=1e-11)
    no_f = np.concatenate([pinocchio_tau(robot, q, qd, qdd, friction=False) for q, qd, qdd in zip(Q, QD, QDD)])
    assert np.allclose(idn.mistake_tau_without_term(robot.regressor, a, Q, QD, QDD, "friction"), no_f, atol=1e-11)
    # the fit without the gravity columns: lstsq on columns 1-3, 6, 7, zeros for a4, a5
    keep = [0, 1, 2, 5, 6]
    ref = np.zeros(p)
    ref[keep] = np.linalg.lstsq(Y[:, keep], tau, rcond=None)[0]
    wrong = idn.mistake_estimate_without_term(robot.regressor, Y, tau, "gravity")
    assert np.allclose(wrong, ref, atol=1e-9) and np.linalg.norm(wrong - result.a_true) > 1.0
    pend = idn.Robot("pendulum", **PENDULUM)
    Qp, QDp, QDDp = RICH_1.sample(T)
    no_g = np.concatenate([pinocchio_tau(pend, q, qd, qdd, gravity=False) for q, qd, qdd in zip(Qp, QDp, QDDp)])
    assert np.allclose(idn.mistake_tau_without_term(pend.regressor, idn.coefficients(pend), Qp, QDp, QDDp), no_g, atol=1e-12)


def test_symbolic_regressor_matches_the_model_and_the_minimal_inertial_count():
    from helpers.robots.catalog import planar_2r
    from helpers.robots.pinocchio_model import coefficient_count

    sym = idn.symbolic_regressor("2R_vertical", True)
    assert sym.Y.shape == (2, 7) and sym.a.shape == (7, 1)
    assert "cos(q1 + q2)" in str(sym.Y_display())
    # the inertial part of Y (qd = 0, no gravity) has as many columns as Pinocchio's minimal count (3)
    robot = planar_2r()
    assert coefficient_count(robot.table, robot.links, robot.params) == 3
    assert idn.Regressor("2R_horizontal").p == 3


def test_bad_inputs_name_the_input():
    cases = [
        (lambda: idn.Regressor("3R"), "kind"),
        (lambda: idn.Regressor("pendulum", friction="yes"), "friction"),
        (lambda: idn.Robot("2R_vertical", m=(1.0,), d=(0.4, 0.3), I=(0.1, 0.1), l=(1, 1)), "m"),
        (lambda: idn.Robot("2R_vertical", m=(1, 1), d=(0.4, -0.3), I=(0.1, 0.1), l=(1, 1)), "d"),
        (lambda: idn.Robot("pendulum", m=(1,), d=(0.4,), I=(float("nan"),), l=(1,)), "I"),
        (lambda: idn.Robot("pendulum", m=(1,), d=(0.4,), I=(0.1,), l=(0,)), "l"),
        (lambda: idn.Robot("pendulum", m=(1,), d=(0.4,), I=(0.1,), l=(1,), g0=-1), "g0"),
        (lambda: idn.Robot("pendulum", m=(1,), d=(0.4,), I=(0.1,), l=(1,), F_v=(0.2,)), "F_v"),
        (lambda: idn.Robot("pendulum", m=(1,), d=(0.4,), I=(0.1,), l=(1,), friction=True, F_v=(-0.2,)), "F_v"),
        (lambda: idn.Trajectory((), (), ()), "B"),
        (lambda: idn.Trajectory((0, 0), (1, 2, 3), (1, 2, 3)), "A"),
        (lambda: idn.Trajectory((0, 0), (1, 2), (1,)), "omega"),
        (lambda: idn.Trajectory((0, 0), (1, 2), (1, 0)), "omega"),
        (lambda: idn.Trajectory((0, 0), (1, 2), (1, 1), V=(1,)), "V"),
        (lambda: RICH_2R.sample([]), "t"),
        (lambda: RICH_2R.sample([0.0, float("inf")]), "t"),
        (lambda: idn.Regressor("2R_vertical").stacked(np.zeros((3, 1)), np.zeros((3, 2)), np.zeros((3, 2))), "Q"),
        (lambda: idn.Regressor("2R_vertical").Y([0, 0], [0, 0], [0]), "qdd"),
        (lambda: idn.solve(idn.Robot("pendulum", **PENDULUM), RICH_2R, T), "trajectory"),
        (lambda: idn.solve(idn.Robot("pendulum", **PENDULUM), RICH_1, T, sigma=-1.0), "sigma"),
        (lambda: idn.solve(idn.Robot("pendulum", **PENDULUM), RICH_1, T, sigma=0.1), "rng"),
        (lambda: idn.solve("pendulum", RICH_1, T), "robot"),
        (lambda: idn.least_squares([[1.0, float("nan")]], [1.0]), "Y_bar"),
        (lambda: idn.least_squares(np.eye(2), [1.0, 2.0, 3.0]), "tau_bar"),
        (lambda: idn.rank_info(np.zeros((0, 2))), "Y_bar"),
        (lambda: idn.standard_deviations(np.ones((4, 2)), 0.1), "Y_bar"),
        (lambda: idn.mistake_columns_swapped(np.eye(3), np.ones(3), 1, 1), "i and j"),
        (lambda: idn.mistake_columns_swapped(np.eye(3), np.ones(3), -1, 2), "i"),
        (lambda: idn.mistake_first_rows(np.ones((2, 3)), np.ones(2)), "Y_bar"),
        (lambda: idn.mistake_tau_without_term(idn.Regressor("2R_horizontal"), np.ones(3), *RICH_2R.sample(T), "gravity"),
         "term"),
        (lambda: idn.mistake_tau_without_term(idn.Regressor("pendulum"), np.ones(2), *RICH_1.sample(T), "friction"), "term"),
        (lambda: idn.mistake_tau_without_term(idn.Regressor("pendulum"), np.ones(2), *RICH_1.sample(T), "inertia"), "term"),
        (lambda: idn.mistake_tau_without_term(idn.Regressor("pendulum"), np.ones(3), *RICH_1.sample(T)), "a"),
        (lambda: idn.check_regressor_pinocchio(idn.Robot("pendulum", **PENDULUM), 0), "count"),
        (lambda: idn.excitation("pendulum", *RICH_1.sample(T)), "reg"),
    ]
    for call, name in cases:
        with pytest.raises(ValueError) as err:
            call()
        assert str(err.value).startswith(name), (name, str(err.value))


def test_one_solve_and_its_verification_is_fast():
    robot = idn.Robot("2R_vertical", **ARM, friction=True, F_v=(0.5, 0.3))
    idn.solve(robot, RICH_2R, T)  # the symbolic work, once
    start = time.perf_counter()
    result = idn.solve(robot, RICH_2R, np.linspace(0, 10, 200), sigma=0.05, rng=np.random.default_rng(1))
    idn.check_regressor_pinocchio(robot)
    idn.check_recovery(robot, RICH_2R, np.linspace(0, 10, 200))
    idn.check_rank(result.Y_bar)
    assert time.perf_counter() - start < 0.5
