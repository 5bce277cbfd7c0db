"""Closed-loop simulation of the end-effector position command (10p) with a moving target p_t(t).

The joint velocity is applied as it is (a kinematic, velocity-controlled robot),

    qd = J_p^#(q) (pd_t(t) + k (p_t(t) - p(q))) - (I - J_p^# J_p) beta grad H(q),

and integrated with scipy's ``solve_ivp``: the position counterpart of ``pointing_sim``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.integrate import solve_ivp

from helpers.control.joint_range import JointRanges
from helpers.control.position_task import PositionTask, qd_position_feedback


@dataclass
class PositionSimulation:
    """Samples of a closed-loop run: t (m,), q (m, n), p_t (m, 2), e = p_t - p(q) (m, 2), and the gains."""

    t: np.ndarray
    q: np.ndarray
    p_t: np.ndarray
    e: np.ndarray
    k: float
    beta: float


def simulate_position(task: PositionTask, ranges: JointRanges, q0, p_t: Callable, pd_t: Callable, k: float,
                      beta: float, t_final: float, n_samples: int = 201, damping: float = 0.0,
                      rtol: float = 1e-9, atol: float = 1e-11,
                      command: Callable = qd_position_feedback) -> PositionSimulation:
    """Integrate qd = command (10p) from q(0) = q0 over [0, t_final], sampled at ``n_samples`` times.

    ``command`` has the signature of ``qd_position_feedback``. A singular J_p on the way raises the
    command's ValueError (see ``task_pinv``); a failed integration raises ValueError too.
    """
    if not t_final > 0:
        raise ValueError(f"t_final must be > 0, got {t_final}")
    q0 = task.arm.check_q(q0)

    def rhs(t, q):
        return command(task, ranges, q, p_t(t), pd_t(t), k, beta, damping=damping)

    t_eval = np.linspace(0.0, t_final, n_samples)
    sol = solve_ivp(rhs, (0.0, t_final), q0, t_eval=t_eval, rtol=rtol, atol=atol)
    if not sol.success:
        raise ValueError(f"the closed-loop integration failed: {sol.message}")
    q = sol.y.T
    targets = np.array([p_t(t) for t in sol.t])
    e = targets - np.array([task.arm.p(qi) for qi in q])
    return PositionSimulation(sol.t, q, targets, e, k, beta)
