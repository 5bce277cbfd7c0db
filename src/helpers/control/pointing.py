"""The pointing task of Exercise 2: aim the last link of a planar arm at a moving target p_t.

Task variable and its desired value (the exam's Fig. 3):

    alpha(q)        = q_1 + ... + q_n                                  (direction of the last link)
    alpha_d(q, p_t) = atan2(p_ty - p_y(q), p_tx - p_x(q))              (direction to the target)

With r^2 = |p_t - p|^2, differentiating alpha_d gives eq. (7),

    alpha_d_dot = J_alpha_d (p_dot - p_t_dot),     J_alpha_d = (p_ty - p_y, -(p_tx - p_x)) / r^2,

and keeping alpha = alpha_d gives the task equation (8),

    J_r(q, p_t) qd = J_alpha_d p_t_dot,            J_r = J_alpha_d J_p(q) - J_alpha.

The pointing error is e_r = alpha_d - alpha, so  e_r_dot = J_r qd - J_alpha_d p_t_dot, and the
commands are

    (9)   qd_H = J_r^# J_alpha_d p_t_dot            - (I - J_r^# J_r) beta grad H(q)
    (10)  qd   = J_r^# (J_alpha_d p_t_dot - k e_r)  - (I - J_r^# J_r) beta grad H(q)

With J_r != 0, J_r J_r^# = 1 and (10) gives e_r_dot = -k e_r.

Undefined and singular cases raise ``ValueError``: a target at the end effector (alpha_d and J_alpha_d
undefined, r = 0) and a vanishing row J_r (no joint velocity changes the error). A damped
pseudoinverse J_r^T / (J_r J_r^T + lambda^2) is available on request (``damping=lambda``); it is
never switched on silently.

Wrapping of e_r. e_r is an angle, defined modulo 2 pi. ``wrap=True`` (the default) takes it in
(-pi, pi]: the arm turns the short way to the target, and the error is a smooth function of (q, p_t)
wherever |e_r| < pi, which (10) never leaves once inside. ``wrap=False`` takes alpha_d from atan2
in (-pi, pi] and alpha = q_1 + ... + q_n as they are, as the printed solution does
(e_r = -3.8063 rad): the arm turns the long way round, and in closed loop the value must be followed
continuously in time (``helpers.control.pointing_sim`` does), since atan2 jumps by 2 pi across its branch cut.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from helpers.control.joint_range import JointRanges
from helpers.robots.checks import finite_array, finite_number, finite_vector, nonnegative, positive
from helpers.robots.planar import PlanarArm

#: Below this distance |p_t - p| [m] the target is taken as being at the end effector.
TARGET_TOL = 1e-9
#: Below this norm of J_r the task is taken as singular.
SINGULAR_TOL = 1e-6


def wrap_angle(x):
    """The angle x taken in (-pi, pi] (x finite: a number or an array)."""
    return np.pi - np.mod(np.pi - finite_array(x, "x"), 2 * np.pi)


class PointingTask:
    """alpha_d, J_alpha_d and J_r of a planar arm, derived once with sympy, evaluated by lambdify."""

    def __init__(self, arm: PlanarArm):
        self.arm = arm
        self.p_t = sp.Matrix(sp.symbols("p_tx p_ty", real=True))
        p_x, p_y = sp.symbols("p_x p_y", real=True)
        delta = self.p_t - sp.Matrix([p_x, p_y])
        at_p = {p_x: arm.p_sym[0], p_y: arm.p_sym[1]}
        alpha_d_of_p = sp.atan2(delta[1], delta[0])
        # J_alpha_d = d alpha_d / d p, eq. (7), written with delta = p_t - p.
        self.p_xy = (p_x, p_y)
        self.J_alpha_d_of_p = sp.Matrix([[alpha_d_of_p]]).jacobian([p_x, p_y]).applyfunc(sp.simplify)
        self.J_alpha_d_sym = self.J_alpha_d_of_p.subs(at_p)
        self.alpha_d_sym = alpha_d_of_p.subs(at_p)
        # J_r by the chain rule on alpha_d(q, p_t) - alpha(q) directly (eq. (8) is checked against it).
        self.J_r_sym = sp.Matrix([[self.alpha_d_sym - arm.alpha_sym]]).jacobian(arm.q)
        args = [arm.q, list(self.p_t)]
        self._alpha_d = sp.lambdify(args, self.alpha_d_sym, "numpy")
        self._J_alpha_d = sp.lambdify(args, self.J_alpha_d_sym.tolist()[0], "numpy")
        self._J_r = sp.lambdify(args, self.J_r_sym.tolist()[0], "numpy")

    def _check(self, q, p_t):
        q = self.arm.check_q(q)
        p_t = finite_vector(p_t, 2, "p_t")
        distance = np.hypot(*(p_t - self.arm.p(q)))
        if distance < TARGET_TOL:
            raise ValueError(
                f"the target is at the end effector (|p_t - p| = {distance:.1e} m): "
                "alpha_d = atan2(0, 0) and J_alpha_d are undefined"
            )
        return q, p_t

    def alpha_d(self, q, p_t) -> float:
        """alpha_d(q, p_t) = atan2(p_ty - p_y, p_tx - p_x), in (-pi, pi]."""
        return float(self._alpha_d(*self._check(q, p_t)))

    def J_alpha_d(self, q, p_t) -> np.ndarray:
        """J_alpha_d = (p_ty - p_y, -(p_tx - p_x)) / |p_t - p|^2, eq. (7), shape (2,)."""
        return np.array(self._J_alpha_d(*self._check(q, p_t)), dtype=float)

    def J_r(self, q, p_t) -> np.ndarray:
        """The task row J_r = J_alpha_d J_p - J_alpha, eq. (8), shape (n,)."""
        return np.array(self._J_r(*self._check(q, p_t)), dtype=float)

    def error(self, q, p_t, wrap: bool = True) -> float:
        """The pointing error e_r = alpha_d - alpha: in (-pi, pi] if ``wrap``, else atan2(...) - sum(q)."""
        e_r = self.alpha_d(q, p_t) - self.arm.alpha(q)
        return float(wrap_angle(e_r)) if wrap else e_r


def row_pinv(J_r, damping: float = 0.0) -> np.ndarray:
    """J_r^# for a 1 x n task row: the pseudoinverse J_r^T / (J_r J_r^T), shape (n,).

    A row with |J_r| < ``SINGULAR_TOL`` raises ValueError unless a damping lambda > 0 is given,
    in which case the damped least-squares inverse J_r^T / (J_r J_r^T + lambda^2) is returned.
    """
    J_r = finite_vector(J_r, None, "J_r").reshape(1, -1)
    damping = nonnegative(damping, "damping")
    if damping > 0:
        return J_r[0] / (J_r[0] @ J_r[0] + damping**2)
    norm = np.linalg.norm(J_r)
    if norm < SINGULAR_TOL:
        raise ValueError(
            f"singular task: |J_r| = {norm:.1e}, so no joint velocity changes the pointing error "
            "(pass damping > 0 for a damped least-squares command)"
        )
    return np.linalg.pinv(J_r)[:, 0]


def null_space_projector(J_r, J_r_pinv) -> np.ndarray:
    """I - J_r^# J_r, the orthogonal projector onto the null space of the task row."""
    J_r = finite_vector(J_r, None, "J_r")
    J_r_pinv = finite_vector(J_r_pinv, J_r.size, "J_r_pinv")
    return np.eye(J_r.size) - np.outer(J_r_pinv, J_r)


def qd_projected_gradient(task: PointingTask, ranges: JointRanges, q, p_t, pd_t, beta: float,
                          damping: float = 0.0) -> np.ndarray:
    """Eq. (9): qd_H = J_r^# J_alpha_d pd_t - (I - J_r^# J_r) beta grad H(q)  (no error feedback)."""
    return qd_feedback(task, ranges, q, p_t, pd_t, k=0.0, beta=beta, e_r=0.0, damping=damping)


def qd_feedback(task: PointingTask, ranges: JointRanges, q, p_t, pd_t, k: float, beta: float,
                e_r: float | None = None, wrap: bool = True, damping: float = 0.0) -> np.ndarray:
    """Eq. (10): qd = J_r^# (J_alpha_d pd_t - k e_r) - (I - J_r^# J_r) beta grad H(q).

    ``e_r`` defaults to ``task.error(q, p_t, wrap)``; a simulator that follows e_r continuously
    passes its own value. The gains are finite and >= 0: k > 0 makes e_r decay, beta > 0 descends H.
    """
    k, beta = nonnegative(k, "k"), nonnegative(beta, "beta")
    pd_t = finite_vector(pd_t, 2, "pd_t")
    e_r = task.error(q, p_t, wrap) if e_r is None else finite_number(e_r, "e_r")
    J_r = task.J_r(q, p_t)
    J_r_pinv = row_pinv(J_r, damping)
    task_rate = task.J_alpha_d(q, p_t) @ pd_t - k * e_r
    return J_r_pinv * task_rate - null_space_projector(J_r, J_r_pinv) @ (beta * ranges.grad_H(q))


def nominal_target(arm: PlanarArm, q, d: float) -> np.ndarray:
    """The target on the pointing half-line at distance d > 0: p_t = p(q) + d (cos alpha, sin alpha)."""
    d = positive(d, "d (the distance along the pointing line)")
    alpha = arm.alpha(q)
    return arm.p(q) + d * np.array([np.cos(alpha), np.sin(alpha)])
