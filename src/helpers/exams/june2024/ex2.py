"""The data of Exercise 2, its two cases, and the printed solution's numbers to compare against.

Nominal case: the target is pointed at, at an unknown distance d along the pointing line, and moves
with pd_t = (-1, -1) m/s, along that line. Second case: p_t = (0, 2.5) m with the same velocity,
commanded by eq. (10) with k = 0.2 and beta = 20.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from helpers.control.joint_range import JointRanges
from helpers.robots.planar import planar_arm
from helpers.control.pointing import PointingTask, null_space_projector, nominal_target, qd_feedback, row_pinv

#: The exam's eq. (1): q1 in [-pi/2, pi/2], q2 in [0, pi/2], q3, q4 in [-pi/4, pi/4].
EXAM_RANGES = JointRanges(
    q_min=(-np.pi / 2, 0.0, -np.pi / 4, -np.pi / 4),
    q_max=(np.pi / 2, np.pi / 2, np.pi / 4, np.pi / 4),
)


Q0 = np.array([0.0, np.pi / 2, 0.0, -np.pi / 4])
PD_T = np.array([-1.0, -1.0])
P_T_SECOND = np.array([0.0, 2.5])
K, BETA = 0.2, 20.0

#: The printed solution's numbers, as printed.
PRINTED = {
    "p": [1.7071, 2.7071],
    "J_p": [[-2.7071, -2.7071, -1.7071, -0.7071], [1.7071, 0.7071, 0.7071, 0.7071]],
    "alpha": np.pi / 4,
    "H": 0.0625,
    "grad_H": [0.0, 0.0796, 0.0, -0.0796],
    "J_alpha_d J_p * d / 0.7071": [-4.4142, -3.4142, -2.4142, -1.4142],
    "d J_r(d) + d": [-3.2113, -2.4142, -1.7071, -1.0],
    "alpha_d": -3.0209,
    "e_r": -3.8063,
    "J_r": [0.1751, -0.4022, -0.4722, -0.5423],
    "qd": [0.3681, -2.4370, -0.9927, 0.4516],
}


def exam_task() -> PointingTask:
    """The pointing task of the exam's 4R arm with unit links."""
    return PointingTask(planar_arm(4))


@dataclass
class SecondCase:
    """The numbers of the second case: alpha_d, e_r (as chosen), J_alpha_d pd_t, J_r and qd of (10)."""

    alpha_d: float
    e_r: float
    J_alpha_d_pd_t: float
    J_r: np.ndarray
    qd: np.ndarray


def second_case(task: PointingTask, ranges: JointRanges = EXAM_RANGES, q=Q0, p_t=P_T_SECOND, pd_t=PD_T,
                k: float = K, beta: float = BETA, wrap: bool = False) -> SecondCase:
    """Evaluate eq. (10) at the exam's second case (unwrapped e_r by default, as printed)."""
    return SecondCase(
        alpha_d=task.alpha_d(q, p_t),
        e_r=task.error(q, p_t, wrap),
        J_alpha_d_pd_t=float(task.J_alpha_d(q, p_t) @ pd_t),
        J_r=task.J_r(q, p_t),
        qd=qd_feedback(task, ranges, q, p_t, pd_t, k, beta, wrap=wrap),
    )


def qd_as_printed(task, ranges, q, p_t, pd_t, k, beta, e_r=None, wrap=False, damping=0.0):
    """What the printed qd of the second case evaluates: (10) with the sign of J_alpha_d pd_t flipped.

    Only to reproduce the printed number and to show what that law does in closed loop; it is not a
    correct command (with it, e_r_dot = -k e_r - 2 J_alpha_d pd_t).
    """
    return qd_feedback(task, ranges, q, p_t, -np.asarray(pd_t, dtype=float), k, beta, e_r=e_r, wrap=wrap,
                       damping=damping)


def nominal_case(task: PointingTask, d: float, beta: float, ranges: JointRanges = EXAM_RANGES, q=Q0,
                 pd_t=PD_T):
    """Nominal case at distance d: (p_t, J_alpha_d pd_t, J_r(d), qd_H of eq. (9))."""
    p_t = nominal_target(task.arm, q, d)
    J_r = task.J_r(q, p_t)
    J_r_pinv = row_pinv(J_r)
    feedforward = float(task.J_alpha_d(q, p_t) @ pd_t)
    qd_H = J_r_pinv * feedforward - null_space_projector(J_r, J_r_pinv) @ (beta * ranges.grad_H(q))
    return p_t, feedforward, J_r, qd_H


def comparison_rows(task: PointingTask, ranges: JointRanges = EXAM_RANGES, d: float = 1.0):
    """Rows (quantity, printed, computed, verdict) for every number of the printed solution."""
    arm = task.arm
    second = second_case(task, ranges)
    _, _, J_r_d, _ = nominal_case(task, d, BETA, ranges)
    computed = {
        "p": arm.p(Q0),
        "J_p": arm.J_p(Q0),
        "alpha": arm.alpha(Q0),
        "H": ranges.H(Q0),
        "grad_H": ranges.grad_H(Q0),
        "J_alpha_d J_p * d / 0.7071": task.J_alpha_d(Q0, nominal_target(arm, Q0, d)) @ arm.J_p(Q0) * d / np.sqrt(0.5),
        "d J_r(d) + d": d * J_r_d + d,
        "alpha_d": second.alpha_d,
        "e_r": second.e_r,
        "J_r": second.J_r,
        "qd": second.qd,
    }
    rows = []
    for name, printed in PRINTED.items():
        value = np.asarray(computed[name], dtype=float)
        agrees = np.allclose(np.round(value, 4), printed, atol=1.5e-4)
        rows.append((name, np.asarray(printed, dtype=float), value, "agrees" if agrees else "DIFFERS"))
    return rows


def format_rows(rows, per_line: int = 4) -> str:
    """The comparison as a fixed-width text table (4 decimals), narrow enough for the book's column.

    Each quantity has a line of its own, then its printed and computed values, ``per_line`` numbers
    to a line (J_p's 2 x 4 entries take two lines each), and the verdict after the computed ones.
    """
    def fmt(x) -> list[str]:
        x = [f"{round(v, 4) + 0.0:9.4f}" for v in np.atleast_1d(x).ravel()]
        return ["".join(x[i:i + per_line]) for i in range(0, len(x), per_line)]

    lines = ["quantity: printed and computed values (4 decimals)"]
    for name, printed, value, verdict in rows:
        lines.append(name)
        for label, values in (("printed", fmt(printed)), ("computed", fmt(value))):
            for k, chunk in enumerate(values):
                lines.append(f"  {label if k == 0 else '':9s}{chunk}")
        lines[-1] = f"{lines[-1]:{11 + 9 * per_line}s}   {verdict}"
    return "\n".join(lines)


def qd_naive_unwrapped(task, ranges, q, p_t, pd_t, k, beta, e_r=None, wrap=False, damping=0.0):
    """(10) with e_r recomputed at each instant as atan2(...) - sum(q), neither wrapped nor followed in time.

    Only to show why the unwrapped error must be followed continuously: this e_r jumps by 2 pi
    whenever the line of sight crosses atan2's branch cut (the negative x_0 axis).
    """
    return qd_feedback(task, ranges, q, p_t, pd_t, k, beta, e_r=task.error(q, p_t, wrap=False), damping=damping)


def naive_unwrapped_run(task, ranges=EXAM_RANGES, t_final: float = 3.0, dt: float = 1e-3):
    """Samples (t, alpha_d, e_r) of the second case under ``qd_naive_unwrapped``, by explicit Euler steps.

    Fixed steps on purpose: the naive error switches by 2 pi across the branch cut and the loop
    chatters there (a sliding motion that holds the line of sight on the negative x_0 axis), on
    which an adaptive solver such as ``solve_ivp`` stalls; that stall is the symptom.
    """
    q = np.array(Q0, dtype=float)
    steps = int(round(t_final / dt))
    out = []
    for i in range(steps + 1):
        t = i * dt
        p_t = P_T_SECOND + PD_T * t
        out.append((t, task.alpha_d(q, p_t), task.error(q, p_t, wrap=False)))
        q = q + dt * qd_naive_unwrapped(task, ranges, q, p_t, PD_T, K, BETA)
    return np.array(out)


def nominal_J_r_symbolic(task: PointingTask, q=(0, sp.pi / 2, 0, -sp.pi / 4)):
    """J_r(d) at q0, exactly, for the target at distance d on the pointing line: (d, J_r(d)) in sympy.

    Uses J_alpha_d in terms of p and p_t with p_t - p = d (cos alpha, sin alpha), then eq. (8).
    """
    d = sp.Symbol("d", positive=True)
    arm = task.arm
    at_q = dict(zip(arm.q, q))
    p = arm.p_sym.subs(at_q)
    alpha = arm.alpha_sym.subs(at_q)
    p_t = p + d * sp.Matrix([sp.cos(alpha), sp.sin(alpha)])
    subs = {task.p_xy[0]: p[0], task.p_xy[1]: p[1], task.p_t[0]: p_t[0], task.p_t[1]: p_t[1]}
    J_r = task.J_alpha_d_of_p.subs(subs) * arm.J_p_sym.subs(at_q) - arm.J_alpha_sym
    return d, J_r.applyfunc(lambda e: sp.factor(sp.simplify(e)))
