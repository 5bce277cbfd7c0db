"""The end-effector position task of a planar arm: the pointing task's sibling, with the same commands.

Task variable p(q) (2 x 1, ``helpers.robots.planar``), desired value a target p_t(t) moving with
pd_t. The position error and its rate are

    e = p_t - p(q),            e_dot = pd_t - J_p(q) qd,

and with J_p^# = J_p^T (J_p J_p^T)^{-1} (J_p of full row rank 2, so J_p J_p^# = I) the
projected-gradient commands, the analogues of the pointing task's (9) and (10), are

    (9p)   qd_H = J_p^# pd_t             - (I - J_p^# J_p) beta grad H(q)
    (10p)  qd   = J_p^# (pd_t + k e)     - (I - J_p^# J_p) beta grad H(q)

so that (10p) gives e_dot = -k e, and (9p) keeps e constant. Both take the arguments of
``helpers.control.pointing.qd_feedback`` (task, ranges, q, p_t, pd_t, k, beta, ..., damping).

A singular J_p (smallest singular value below ``SINGULAR_TOL``: the arm stretched or folded so
that the end effector cannot move in some direction) raises ``ValueError`` unless a damping
lambda > 0 is asked for, J_p^T (J_p J_p^T + lambda^2 I)^{-1}; it is never switched on silently.
"""
from __future__ import annotations

import numpy as np

from helpers.control.joint_range import JointRanges
from helpers.control.pointing import SINGULAR_TOL
from helpers.robots.planar import PlanarArm


def _vector2(name: str, v) -> np.ndarray:
    v = np.asarray(v, dtype=float).reshape(-1)
    if v.size != 2 or not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be 2 finite numbers, got {v}")
    return v


class PositionTask:
    """p(q), J_p(q) and the error e = p_t - p(q) of a planar arm's end effector (``arm``'s lambdified functions)."""

    def __init__(self, arm: PlanarArm):
        self.arm = arm

    def error(self, q, p_t) -> np.ndarray:
        """e = p_t - p(q), shape (2,)."""
        return _vector2("the target p_t", p_t) - self.arm.p(q)

    def J(self, q) -> np.ndarray:
        """The task Jacobian J_p(q) = dp/dq, shape (2, n): e_dot = pd_t - J_p qd."""
        return self.arm.J_p(q)


def task_pinv(J, damping: float = 0.0) -> np.ndarray:
    """J^# = J^T (J J^T)^{-1} of an m x n task Jacobian of full row rank (shape (n, m)).

    A smallest singular value below ``SINGULAR_TOL`` raises ValueError, unless a damping lambda > 0
    is given: then the damped least-squares inverse J^T (J J^T + lambda^2 I)^{-1}.
    """
    J = np.atleast_2d(np.asarray(J, dtype=float))
    if not np.all(np.isfinite(J)):
        raise ValueError(f"the task Jacobian must be finite, got {J}")
    if damping < 0:
        raise ValueError(f"damping must be >= 0, got {damping}")
    if damping > 0:
        return J.T @ np.linalg.inv(J @ J.T + damping**2 * np.eye(J.shape[0]))
    sigma_min = np.linalg.svd(J, compute_uv=False)[-1] if J.shape[0] <= J.shape[1] else 0.0
    if sigma_min < SINGULAR_TOL:
        raise ValueError(
            f"singular task: the smallest singular value of J is {sigma_min:.1e}, so some task velocity "
            "cannot be produced (pass damping > 0 for a damped least-squares command)"
        )
    return J.T @ np.linalg.inv(J @ J.T)


def qd_position_projected_gradient(task: PositionTask, ranges: JointRanges, q, p_t, pd_t, beta: float,
                                   damping: float = 0.0) -> np.ndarray:
    """(9p): qd_H = J_p^# pd_t - (I - J_p^# J_p) beta grad H(q)  (no error feedback)."""
    return qd_position_feedback(task, ranges, q, p_t, pd_t, k=0.0, beta=beta, e=np.zeros(2), damping=damping)


def qd_position_feedback(task: PositionTask, ranges: JointRanges, q, p_t, pd_t, k: float, beta: float,
                         e=None, damping: float = 0.0) -> np.ndarray:
    """(10p): qd = J_p^# (pd_t + k e) - (I - J_p^# J_p) beta grad H(q), with e = p_t - p(q) by default."""
    pd_t = _vector2("the target velocity pd_t", pd_t)
    q = task.arm.check_q(q)
    e = task.error(q, p_t) if e is None else _vector2("the error e", e)
    J = task.J(q)
    J_pinv = task_pinv(J, damping)
    null = np.eye(q.size) - J_pinv @ J
    return J_pinv @ (pd_t + k * e) - null @ (beta * ranges.grad_H(q))
