"""Closed-loop simulation of the pointing command: qd = command(q, t) with a moving target p_t(t).

The joint velocity of eq. (10) is applied as it is (a kinematic, velocity-controlled robot), and

    qd = J_r^#(q, p_t(t)) (J_alpha_d pd_t(t) - k e_r) - (I - J_r^# J_r) beta grad H(q)

is integrated with scipy's ``solve_ivp``. With ``wrap=True`` the error is e_r = wrap(alpha_d - alpha)
in (-pi, pi]. With ``wrap=False`` it is alpha_d - alpha with alpha_d followed continuously in time
from atan2's value at t = 0: the state carries one extra number theta, integrated with
theta_dot = J_alpha_d (J_p qd - pd_t), and alpha_d = theta + wrap(atan2(...) - theta) is the
branch of atan2 nearest to it (so the geometry fixes the value and theta only picks the branch).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.integrate import solve_ivp

from helpers.control.joint_range import JointRanges
from helpers.control.pointing import PointingTask, qd_feedback, wrap_angle
from helpers.robots.checks import count, finite_vector, nonnegative, positive


def linear_target(p_t0, pd_t) -> tuple[Callable, Callable]:
    """A target moving at constant velocity: p_t(t) = p_t0 + pd_t t, and pd_t(t) = pd_t."""
    p_t0, pd_t = finite_vector(p_t0, 2, "p_t0"), finite_vector(pd_t, 2, "pd_t")
    return (lambda t: p_t0 + pd_t * t), (lambda t: pd_t)


@dataclass
class PointingSimulation:
    """Samples of a closed-loop run: t (m,), q (m, n), p_t (m, 2), e_r (m,), and the gains used."""

    t: np.ndarray
    q: np.ndarray
    p_t: np.ndarray
    e_r: np.ndarray
    alpha_d: np.ndarray
    k: float
    beta: float
    wrap: bool

    @property
    def alpha(self) -> np.ndarray:
        return self.q.sum(axis=1)


def simulate_pointing(task: PointingTask, ranges: JointRanges, q0, p_t: Callable, pd_t: Callable,
                      k: float, beta: float, t_final: float, wrap: bool = True, n_samples: int = 201,
                      damping: float = 0.0, rtol: float = 1e-9, atol: float = 1e-11,
                      command: Callable = qd_feedback, min_distance: float = 1e-3) -> PointingSimulation:
    """Integrate qd = command (10) from q(0) = q0 over [0, t_final], sampled at ``n_samples`` times.

    ``command`` has the signature of ``helpers.control.pointing.qd_feedback``; pass another one to see what
    a different law does in the same closed loop (the error is always measured the same way).

    The run stops with a ValueError if the target comes within ``min_distance`` of the end effector
    (alpha_d is undefined there), or if J_r vanishes on the way (a singular task, see ``row_pinv``).
    """
    t_final, n_samples = positive(t_final, "t_final"), count(n_samples, "n_samples", minimum=2)
    k, beta, damping = nonnegative(k, "k"), nonnegative(beta, "beta"), nonnegative(damping, "damping")
    rtol, atol, min_distance = positive(rtol, "rtol"), positive(atol, "atol"), nonnegative(min_distance, "min_distance")
    q0 = task.arm.check_q(q0)
    n = task.arm.n
    theta0 = task.alpha_d(q0, p_t(0.0))

    def alpha_d_branch(q, theta, t):
        return theta + float(wrap_angle(task.alpha_d(q, p_t(t)) - theta))

    def error(q, theta, t):
        e_r = alpha_d_branch(q, theta, t) - task.arm.alpha(q)
        return float(wrap_angle(e_r)) if wrap else e_r

    def rhs(t, x):
        q, theta = x[:n], x[n]
        target, target_velocity = p_t(t), pd_t(t)
        qd = command(task, ranges, q, target, target_velocity, k, beta, e_r=error(q, theta, t), damping=damping)
        theta_dot = task.J_alpha_d(q, target) @ (task.arm.J_p(q) @ qd - target_velocity)
        return np.append(qd, theta_dot)

    def target_distance(t, x):
        return np.hypot(*(p_t(t) - task.arm.p(x[:n]))) - min_distance

    target_distance.terminal = True
    t_eval = np.linspace(0.0, t_final, n_samples)
    sol = solve_ivp(rhs, (0.0, t_final), np.append(q0, theta0), t_eval=t_eval, rtol=rtol, atol=atol,
                    events=target_distance)
    if sol.status == 1:
        raise ValueError(f"the target reached the end effector (within {min_distance} m) at t = "
                         f"{sol.t_events[0][0]:.4f} s: alpha_d is undefined there")
    if not sol.success:
        raise ValueError(f"the closed-loop integration failed: {sol.message}")
    q, theta = sol.y[:n].T, sol.y[n]
    alpha_d = np.array([alpha_d_branch(qi, th, t) for qi, th, t in zip(q, theta, sol.t)])
    e_r = np.array([error(qi, th, t) for qi, th, t in zip(q, theta, sol.t)])
    targets = np.array([p_t(t) for t in sol.t])
    return PointingSimulation(sol.t, q, targets, e_r, alpha_d, k, beta, wrap)
