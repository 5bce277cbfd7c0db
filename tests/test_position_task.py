"""The end-effector position task (control.position_task, control.position_sim), checked by numpy geometry.

References: the forward kinematics of ``helpers.ui.drawing`` (numpy, not the sympy-derived arm) and
central differences of it.
"""
import numpy as np
import pytest

from finite_differences import central_difference
from helpers.control.joint_range import JointRanges
from helpers.control.pointing_sim import linear_target
from helpers.control.position_sim import simulate_position
from helpers.control.position_task import (PositionTask, qd_position_feedback, qd_position_projected_gradient,
                                           task_pinv)
from helpers.robots.planar import planar_arm
from helpers.ui.drawing import planar_joint_positions

LENGTHS = (0.8, 1.1, 0.6, 0.9)
TASK = PositionTask(planar_arm(4, LENGTHS))
RANGES = JointRanges((-1.5, -0.5, -1.0, -2.0), (1.5, 2.0, 1.0, 0.5))
Q = np.array([0.3, 0.9, -0.4, -1.1])
P_T, PD_T = np.array([0.9, 1.9]), np.array([-0.2, 0.3])


def p_numpy(q):
    return planar_joint_positions(q, LENGTHS)[-1]


def test_error_and_jacobian_against_numpy_geometry():
    assert np.allclose(TASK.error(Q, P_T), P_T - p_numpy(Q), atol=1e-14)
    assert np.allclose(TASK.J(Q), central_difference(p_numpy, Q), atol=1e-8)


def test_pinv_is_a_right_inverse_and_singular_rows_raise():
    J = TASK.J(Q)
    assert np.allclose(J @ task_pinv(J), np.eye(2), atol=1e-12)
    stretched = TASK.J(np.zeros(4))           # every link along x_0: J_p has rank 1
    with pytest.raises(ValueError, match="singular task"):
        task_pinv(stretched)
    damped = task_pinv(stretched, damping=0.1)
    assert np.allclose(damped, stretched.T @ np.linalg.inv(stretched @ stretched.T + 0.01 * np.eye(2)))
    with pytest.raises(ValueError, match="damping"):
        task_pinv(J, damping=-1.0)


@pytest.mark.parametrize("k", [0.0, 0.7])
def test_commands_give_e_dot_minus_k_e_by_finite_differences(k):
    command = (qd_position_projected_gradient(TASK, RANGES, Q, P_T, PD_T, beta=5.0) if k == 0
               else qd_position_feedback(TASK, RANGES, Q, P_T, PD_T, k, beta=5.0))
    h = 1e-6
    e = lambda s: P_T + s * PD_T - p_numpy(Q + s * command)  # noqa: E731
    e_dot = (e(h) - e(-h)) / (2 * h)
    assert np.allclose(e_dot, -k * (P_T - p_numpy(Q)), atol=1e-7)


def test_null_space_term_descends_H_without_touching_the_task():
    beta = 5.0
    qd_H = qd_position_projected_gradient(TASK, RANGES, Q, P_T, np.zeros(2), beta)
    assert np.allclose(TASK.J(Q) @ qd_H, 0.0, atol=1e-12)       # no task motion with a target at rest
    assert RANGES.grad_H(Q) @ qd_H < 0                           # H decreases


def test_closed_loop_error_decays_exponentially():
    k = 1.3
    p_t, pd_t = linear_target(P_T, PD_T)
    sim = simulate_position(TASK, RANGES, Q, p_t, pd_t, k, beta=5.0, t_final=2.0, n_samples=41)
    measured = sim.p_t - np.array([p_numpy(q) for q in sim.q])
    e0 = P_T - p_numpy(Q)
    assert np.max(np.abs(measured - e0 * np.exp(-k * sim.t)[:, None])) < 1e-7
    assert np.allclose(sim.e, measured, atol=1e-12)


def test_bad_input_names_the_argument():
    with pytest.raises(ValueError, match="target velocity"):
        qd_position_feedback(TASK, RANGES, Q, P_T, [1.0], 1.0, 1.0)
    with pytest.raises(ValueError, match="target p_t"):
        TASK.error(Q, [np.nan, 0.0])
    with pytest.raises(ValueError, match="t_final"):
        simulate_position(TASK, RANGES, Q, *linear_target(P_T, PD_T), 1.0, 1.0, t_final=0.0)
