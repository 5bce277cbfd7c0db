"""The pointing task, eqs. (7)-(10), against independent references.

References: numpy's arctan2 on positions from ``helpers.ui.drawing`` (no sympy) with central finite
differences; the hand-derived geometric row J_r,i = -(p_t - p).(p - o_{i-1}) / r^2 - 1 (o_{i-1}: joint
i); the command (10) solved as an equality-constrained least-squares problem through its KKT system;
hand-derived exact values of the nominal case; the printed numbers that agree.
"""

import numpy as np
import pytest

from helpers.ui.drawing import planar_joint_positions
from helpers.exams.june2024.ex2 import BETA, K, P_T_SECOND, PD_T, PRINTED, Q0, exam_task, nominal_case, qd_as_printed, \
    second_case
from helpers.panels.ex2_pointing import nominal_panel, second_case_panel
from helpers.exams.june2024.ex2 import EXAM_RANGES
from helpers.control.pointing import PointingTask, qd_feedback, qd_projected_gradient, row_pinv, wrap_angle
from helpers.robots.planar import PlanarArm
from finite_differences import central_difference

TASK = exam_task()
rng = np.random.default_rng(12)


def geometric_alpha_d(q, p_t, lengths=None):
    d = np.asarray(p_t) - planar_joint_positions(q, lengths)[-1]
    return np.arctan2(d[1], d[0])


def geometric_J_r(q, p_t, lengths=None):
    pts = planar_joint_positions(q, lengths)
    p = pts[-1]
    delta = np.asarray(p_t) - p
    return np.array([-(delta @ (p - o)) / (delta @ delta) - 1 for o in pts[:-1]])



def kkt_command(J_r, b, beta_grad_H):
    """argmin |qd + beta grad H|^2 subject to J_r qd = b, by solving the KKT system."""
    n = J_r.size
    A = np.block([[np.eye(n), J_r[:, None]], [J_r[None, :], np.zeros((1, 1))]])
    rhs = np.concatenate([-beta_grad_H, [b]])
    return np.linalg.solve(A, rhs)[:n]


@pytest.mark.parametrize("lengths", [None, (0.8, 1.2, 0.5, 1.5)])
def test_alpha_d_J_alpha_d_and_J_r_match_finite_differences(lengths):
    task = TASK if lengths is None else PointingTask(PlanarArm(4, lengths))
    for _ in range(5):
        q = rng.uniform(-np.pi, np.pi, 4)
        p_t = rng.uniform(-4, 4, 2)
        assert task.alpha_d(q, p_t) == pytest.approx(geometric_alpha_d(q, p_t, lengths))
        # J_alpha_d = d alpha_d / d p (eq. 7): the derivative with respect to the end-effector position
        p = planar_joint_positions(q, lengths)[-1]
        fd = central_difference(lambda x: np.arctan2(p_t[1] - x[1], p_t[0] - x[0]), p)
        assert np.allclose(task.J_alpha_d(q, p_t), fd, atol=1e-7)
        # J_r = d(alpha_d - alpha)/dq (eq. 8)
        fd = central_difference(lambda x: np.unwrap([0.0, geometric_alpha_d(x, p_t, lengths) - geometric_alpha_d(
            q, p_t, lengths)])[1] - x.sum(), q)
        assert np.allclose(task.J_r(q, p_t), fd, atol=1e-6)
        assert np.allclose(task.J_r(q, p_t), geometric_J_r(q, p_t, lengths))
        assert np.allclose(task.J_r(q, p_t), task.J_alpha_d(q, p_t) @ task.arm.J_p(q) - task.arm.J_alpha)


def test_second_case_alpha_d_e_r_and_J_r_are_the_printed_ones():
    alpha_d = geometric_alpha_d(Q0, P_T_SECOND)
    assert TASK.alpha_d(Q0, P_T_SECOND) == pytest.approx(alpha_d)
    assert round(alpha_d, 4) == PRINTED["alpha_d"]
    assert round(TASK.error(Q0, P_T_SECOND, wrap=False), 4) == PRINTED["e_r"]
    assert TASK.error(Q0, P_T_SECOND, wrap=True) == pytest.approx(alpha_d - np.pi / 4 + 2 * np.pi)
    assert np.allclose(np.round(geometric_J_r(Q0, P_T_SECOND), 4), PRINTED["J_r"])
    assert np.allclose(TASK.J_r(Q0, P_T_SECOND), geometric_J_r(Q0, P_T_SECOND))


@pytest.mark.parametrize("wrap", [False, True])
def test_second_case_qd_is_the_constrained_least_squares_solution(wrap):
    J_r = geometric_J_r(Q0, P_T_SECOND)
    delta = P_T_SECOND - planar_joint_positions(Q0)[-1]
    J_alpha_d = np.array([delta[1], -delta[0]]) / (delta @ delta)
    e_r = geometric_alpha_d(Q0, P_T_SECOND) - np.pi / 4 + (2 * np.pi if wrap else 0.0)
    grad_H = np.array([0, 1, 0, -1]) / (4 * np.pi)
    expected = kkt_command(J_r, J_alpha_d @ PD_T - K * e_r, BETA * grad_H)
    assert np.allclose(second_case(TASK, wrap=wrap).qd, expected)
    # the command realizes the task rate: J_r qd = J_alpha_d pd_t - k e_r
    assert J_r @ expected == pytest.approx(J_alpha_d @ PD_T - K * e_r)


def test_printed_qd_is_eq_10_with_the_feedforward_sign_flipped():
    correct = second_case(TASK).qd
    assert np.allclose(np.round(correct, 4), [0.1177, -1.8619, -0.3174, 1.2270])
    assert not np.allclose(correct, PRINTED["qd"], atol=0.01)
    flipped = qd_as_printed(TASK, EXAM_RANGES, Q0, P_T_SECOND, PD_T, K, BETA)
    assert np.allclose(np.round(flipped, 4), PRINTED["qd"])
    # the printed claim about the signs of qd_2 and qd_4 holds for the correct command too
    assert correct[1] < 0 < correct[3]


def test_nominal_case_J_r_is_the_hand_derived_one_and_qd_H_stays_in_the_null_space():
    s = np.sqrt(2)
    for d in (0.3, 1.0, 2.5):
        _, feedforward, J_r, qd_H = nominal_case(TASK, d, BETA)
        expected = -np.array([1 + 3 * s / 2 + d, 1 + s + d, 1 + s / 2 + d, 1 + d]) / d
        assert np.allclose(J_r, expected)
        assert feedforward == pytest.approx(0.0, abs=1e-12)
        assert J_r @ qd_H == pytest.approx(0.0, abs=1e-12)
        grad_H = np.array([0, 1, 0, -1]) / (4 * np.pi)
        assert np.allclose(qd_H, kkt_command(J_r, 0.0, BETA * grad_H))
    assert round(1 + 3 * s / 2, 4) == 3.1213  # the printed 3.2113 is a transposition of these digits


def test_projected_gradient_is_feedback_with_k_zero():
    q, p_t = rng.uniform(-1, 1, 4), np.array([2.0, 3.0])
    assert np.allclose(qd_projected_gradient(TASK, EXAM_RANGES, q, p_t, PD_T, 5.0),
                       qd_feedback(TASK, EXAM_RANGES, q, p_t, PD_T, 0.0, 5.0))


def test_a_target_at_the_end_effector_is_a_clear_error():
    q = np.array([0.2, 0.4, -0.3, 0.1])
    p = planar_joint_positions(q)[-1]
    for f in (TASK.alpha_d, TASK.J_alpha_d, TASK.J_r, TASK.error):
        with pytest.raises(ValueError, match="target is at the end effector"):
            f(q, p)
    with pytest.raises(ValueError, match="target is at the end effector"):
        qd_feedback(TASK, EXAM_RANGES, q, p, PD_T, K, BETA)


def test_a_vanishing_J_r_is_a_clear_error_and_damping_gives_finite_numbers():
    # links 1-3 along x_0, link 4 up: the target at joint 4, (3, 0), is 1 m behind the end effector,
    # perpendicular to links 1-3, so every joint moves alpha and alpha_d alike
    q, p_t = np.array([0, 0, 0, np.pi / 2]), np.array([3.0, 0.0])
    assert np.allclose(geometric_J_r(q, p_t), 0.0, atol=1e-15)
    with pytest.raises(ValueError, match="singular task"):
        qd_feedback(TASK, EXAM_RANGES, q, p_t, PD_T, K, BETA)
    with pytest.raises(ValueError, match="singular task"):
        row_pinv(np.zeros(4))
    qd = qd_feedback(TASK, EXAM_RANGES, q, p_t, PD_T, K, BETA, damping=0.1)
    assert np.all(np.isfinite(qd))
    J = np.array([0.3, -0.1, 0.2, 0.05])
    assert np.allclose(row_pinv(J), J / (J @ J))
    assert np.allclose(row_pinv(J, damping=0.5), J / (J @ J + 0.25))


def test_wrap_angle_is_in_minus_pi_pi():
    assert wrap_angle(np.pi) == pytest.approx(np.pi)
    assert wrap_angle(-np.pi) == pytest.approx(np.pi)
    assert wrap_angle(3 * np.pi / 2) == pytest.approx(-np.pi / 2)
    assert wrap_angle(-3.8063) == pytest.approx(-3.8063 + 2 * np.pi)


def test_panels_show_their_readout_and_errors_as_messages():
    # (their speed is measured by make bench, benchmarks/bench_sliders.py: no timed test here)
    panel = second_case_panel(TASK)
    panel.widget()
    assert "-3.8063" in panel.text.value and "1.2270" in panel.text.value
    p = planar_joint_positions(Q0)[-1]
    panel.update(p_tx=p[0], p_ty=p[1])
    assert "end effector" in panel.error
    nominal = nominal_panel(TASK)
    nominal.widget()
    assert "-4.1213" in nominal.text.value
