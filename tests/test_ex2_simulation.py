"""Closed loop: with command (10), e_r(t) = e_r(0) e^{-kt} while the target moves.

The error is re-measured from the simulated q(t) and p_t(t) by geometry alone (numpy arctan2 on the
positions of ``helpers.ui.drawing``, unwrapped in time), not by the simulator's own bookkeeping.
"""
import numpy as np
import pytest

from helpers.ui.drawing import planar_joint_positions
from helpers.exams.june2024.ex2 import BETA, K, P_T_SECOND, PD_T, Q0, exam_task, qd_as_printed
from helpers.exams.june2024.ex2_figures import plot_simulation, pointing_animation
from helpers.exams.june2024.ex2 import EXAM_RANGES
from helpers.control.pointing import nominal_target
from helpers.control.pointing_sim import linear_target, simulate_pointing

TASK = exam_task()


def measured_error(sim):
    """alpha_d - alpha from geometry, continuous in time, on the branch of the simulator's e_r(0)."""
    p = np.array([planar_joint_positions(q)[-1] for q in sim.q])
    delta = sim.p_t - p
    e = np.unwrap(np.arctan2(delta[:, 1], delta[:, 0])) - sim.q.sum(axis=1)
    return e + 2 * np.pi * np.round((sim.e_r[0] - e[0]) / (2 * np.pi))


@pytest.fixture(scope="module")
def runs():
    p_t, pd_t = linear_target(P_T_SECOND, PD_T)
    return {wrap: simulate_pointing(TASK, EXAM_RANGES, Q0, p_t, pd_t, K, BETA, 10.0, wrap=wrap, n_samples=401)
            for wrap in (False, True)}


@pytest.mark.parametrize("wrap, e0", [(False, -3.806260494459252), (True, -3.806260494459252 + 2 * np.pi)])
def test_pointing_error_decays_exponentially_while_the_target_moves(runs, wrap, e0):
    sim = runs[wrap]
    assert sim.e_r[0] == pytest.approx(e0)
    e = measured_error(sim)
    assert np.max(np.abs(e - e0 * np.exp(-K * sim.t))) < 1e-6
    assert np.max(np.abs(sim.e_r - e)) < 1e-8
    assert np.linalg.norm(sim.p_t[-1] - sim.p_t[0]) == pytest.approx(10 * np.sqrt(2))


def test_unwrapped_and_wrapped_errors_turn_the_arm_opposite_ways(runs):
    turn_unwrapped = runs[False].alpha[-1] - runs[False].alpha[0]
    turn_wrapped = runs[True].alpha[-1] - runs[True].alpha[0]
    assert turn_unwrapped < -2.0 and turn_wrapped > 1.5
    # both point at the same target at the end, up to the decayed error, modulo 2 pi
    for sim in runs.values():
        assert abs(np.angle(np.exp(1j * (sim.alpha_d[-1] - sim.alpha[-1])))) < abs(sim.e_r[0]) * np.exp(-K * 10) + 1e-6


def test_the_printed_command_does_not_give_exponential_decay():
    p_t, pd_t = linear_target(P_T_SECOND, PD_T)
    sim = simulate_pointing(TASK, EXAM_RANGES, Q0, p_t, pd_t, K, BETA, 5.0, wrap=False, command=qd_as_printed)
    e = measured_error(sim)
    assert np.max(np.abs(e - e[0] * np.exp(-K * sim.t))) > 0.3


def test_another_target_path_and_other_gains():
    center = np.array([-2.5, 3.5])
    p_t = lambda t: center + 0.5 * np.array([np.cos(t), np.sin(t)])  # noqa: E731
    pd_t = lambda t: 0.5 * np.array([-np.sin(t), np.cos(t)])  # noqa: E731
    q0 = np.array([0.3, 0.5, -0.2, 0.4])
    sim = simulate_pointing(TASK, EXAM_RANGES, q0, p_t, pd_t, 1.5, 3.0, 4.0, wrap=True)
    e = measured_error(sim)
    assert np.max(np.abs(e - e[0] * np.exp(-1.5 * sim.t))) < 1e-6


def test_nominal_case_keeps_the_target_pointed_and_stops_when_it_reaches_the_end_effector():
    d = 1.0
    p_t, pd_t = linear_target(nominal_target(TASK.arm, Q0, d), PD_T)
    sim = simulate_pointing(TASK, EXAM_RANGES, Q0, p_t, pd_t, K, BETA, 0.3, wrap=True)
    assert np.max(np.abs(measured_error(sim))) < 1e-7
    # with beta = 0 the command is qd = 0 (J_alpha_d pd_t = 0, e_r = 0): the target, moving along the
    # pointing line towards the end effector at sqrt(2) m/s, reaches it at t = d / sqrt(2)
    with pytest.raises(ValueError, match=r"target reached the end effector .* t = 0\.70[67]"):
        simulate_pointing(TASK, EXAM_RANGES, Q0, p_t, pd_t, K, 0.0, 2.0, wrap=True)


def test_a_singular_task_on_the_way_is_a_clear_error():
    q0, p_t0 = np.array([0, 0, 0, np.pi / 2]), np.array([3.0, 0.0])
    p_t, pd_t = linear_target(p_t0, [0.0, 0.0])
    with pytest.raises(ValueError, match="singular task"):
        simulate_pointing(TASK, EXAM_RANGES, q0, p_t, pd_t, K, BETA, 1.0)


def test_figures_build():
    p_t, pd_t = linear_target(P_T_SECOND, PD_T)
    sim = simulate_pointing(TASK, EXAM_RANGES, Q0, p_t, pd_t, K, BETA, 2.0, n_samples=21)
    fig = plot_simulation(sim, EXAM_RANGES)
    assert len(fig.axes) == 3
    anim = pointing_animation([sim, sim], TASK.arm, ["a", "b"], frames=3)
    assert "<script" in anim.to_jshtml()
