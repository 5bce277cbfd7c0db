"""Hybrid force/velocity control of a planar 2R or 3R arm whose end effector slides on a line surface.

**The surface and the task frame.** The surface is a straight line of the plane (a wall), through the
point o (base frame 0), at the angle alpha from x0. The task frame has its origin o on the surface,

    t = (cos alpha, sin alpha)      along the surface,
    n = (-sin alpha, cos alpha)     its normal, pointing out of the surface toward the robot,

so that (t, n) is right-handed (n = t turned by +90 deg) and the wall is the half-plane n.(p - o) < 0.
From two points p_a, p_b of the line and a point r of the robot's side (the base): n is the unit
vector normal to p_b - p_a with n.(r - p_a) > 0, and t = (n_y, -n_x) (``surface_from_points``).
The rotation from the task frame to the base, and the task coordinates of the end effector, are

    R_t = [t  n] = [[cos alpha, -sin alpha], [sin alpha, cos alpha]],     x = R_t^T (p - o).

For a 3R the orientation phi = q1 + q2 + q3 of the last link is a third task coordinate, phi - alpha,
and R_t = blockdiag([t n], 1) (3 x 3).

**Constraints** (1). A frictionless point contact with the line, in the task frame:

    natural     xd_n = 0   (the surface: no velocity into or out of it),
                f_t = 0    (frictionless: no force along it),        [3R: mu = 0, no moment at a point]
    artificial  xd_t = v_t (the desired sliding velocity),
                f_n        (the desired normal force),                [3R: phidot = omega]

so each task direction has exactly one natural and one artificial constraint.

**Force sign.** f = (f_t, f_n[, mu]) is the force the **robot applies on the surface**, in the task
frame (f_base = R_t f in frame 0). Pushing on the surface is pushing against n, so a held contact
needs f_n < 0 (``solve`` refuses f_n >= 0); the surface pushes back on the robot with -f. With this
sign the static balance is tau = J^T f_base = J_t^T f, and the model of the arm in contact reads

    M(q) qdd + c(q, qd) + g(q) = tau - J_t(q)^T f.

**Selection matrices** (2), in the task frame, diagonal with S_v + S_f = I:

    2R (m = 2, coordinates (t, n)):         S_v = diag(1, 0),     S_f = diag(0, 1),
    3R (m = 3, coordinates (t, n, phi)):    S_v = diag(1, 0, 1),  S_f = diag(0, 1, 0).

The desired vectors are v_d = (v_t, 0[, omega]) and f_d = (0, f_n[, 0]) (their entries in the other
directions are irrelevant: S_v v_d and S_f f_d keep only the controlled ones).

**Task-frame Jacobian** (3). With p(q) = sum_i l_i (cos theta_i, sin theta_i), theta_i = q_1 + ... + q_i,
and J(q) = dp/dq (2 x n; a row (1 ... 1) below it for a 3R), R_t constant,

    J_t(q) = R_t^T J(q) = d/dq (R_t^T (p(q) - o)),     xd = J_t qd,     xdd = J_t qdd + J_t_dot qd,
    J_t_dot qd = R_t^T Jdot qd,   Jdot qd = -sum_i l_i (cos theta_i, sin theta_i) thetadot_i^2.

**Kinematic and static command** (4) at a configuration q (J_t square and nonsingular):

    qd  = J_t^{-1} S_v v_d                  (4a: moves along t at v_t, nothing along n),
    tau = J_t^T S_f f_d  [+ g(q)]           (4b: pushes with f_n along n, nothing along t).

**The hybrid law in dynamics** (5). With the force f measured (a sensor: the same f as in the model),
feedback linearization in the task frame,

    tau = M(q) J_t^{-1} (a - J_t_dot qd) + c(q, qd) + g(q) + J_t^T f,                    (5)

turns the closed loop into xdd = a exactly (the whole measured f cancels the contact force, not S_f f
alone: the frictionless surface gives f_t = 0, but a misaligned frame measures f'_t != 0). The new
input a is split by the selection matrices,

    a = S_v (vd_d + k_v (v_d - xd)) + S_f (k_f (f_d - f) - k_d xd),                      (6)

velocity feedback on the velocity directions (xd_t -> v_t with rate k_v), force feedback with a
velocity damping on the force direction. Against an elastic surface f_n = k_e x_n (x_n < 0 in
contact), so along n: xdd_n + k_d xd_n + k_f k_e x_n = k_f f_d,n, i.e. the force error obeys

    s^2 + k_d s + k_f k_e = 0,   omega_n = sqrt(k_f k_e),   critical damping k_d = 2 sqrt(k_f k_e)   (7)

and at rest f_n = f_d,n exactly, whatever k_e (only the speed of the loop depends on it).

**A misaligned task frame** (8). The controller uses the frame rotated by delta from the true one:
t' = cos delta t + sin delta n, n' = -sin delta t + cos delta n, and measures the true force f = f_n n
(frictionless) in its own axes: f'_n = f_n cos delta, f'_t = f_n sin delta (ignored by S_f). Law (5)
is still exact in the primed frame (xdd' = a'): u = xd'_t -> v_t, and with w = xd'_n,

    wd = k_f (f_d,n - k_e cos(delta) x_n) - k_d w,     xd_n = sin(delta) u + cos(delta) w.

At rest along n (xd_n = 0) the robot must move along n' at w = -v_t tan(delta), which the damping
resists with the force error it needs (k_f (f_d,n - f'_n) = k_d w): the steady state is

    f_n,ss  = f_d,n / cos(delta) + (k_d / k_f) v_t sin(delta) / cos(delta)^2,
    xd_t,ss = v_t / cos(delta),      xd_n,ss = 0,                                          (8)

a bounded force error ~ (k_d/k_f) v_t delta + f_d,n delta^2/2 for small delta, independent of k_e
for fixed gains (but growing as 2 v_t delta sqrt(k_e/k_f) when k_d is tuned critical for k_e, eq. (7));
it is reached with the characteristic polynomial s^2 + k_d s + k_f k_e cos(delta)^2 (stable for
|delta| < 90 deg). The contact holds iff f_n,ss < 0, i.e. f_d,n cos(delta) + (k_d/k_f) v_t sin(delta) < 0;
otherwise the robot leaves the surface and drifts away along n at
xd_n = v_t sin(delta) + (k_f/k_d) f_d,n cos(delta) > 0 (no force: w -> k_f f_d,n / k_d).

**A pure kinematic command** (9) with the misaligned frame, qd = J_t'^{-1} S_v v_d, moves the end
effector along t' at v_t, so x_n(t) = x_n(0) + v_t sin(delta) t and, while in contact,

    f_n(t) = k_e (x_n(0) + v_t sin(delta) t),      |f_n(t) - f_n(0)| = k_e |v_t sin(delta)| t,   (9)

a force error growing without bound with k_e and t when v_t sin(delta) < 0 (into the surface), or a
loss of contact after t = -x_n(0) / (v_t sin(delta)) when v_t sin(delta) > 0.

Every function here is numpy on plain numbers (no sympy); the simulation is ``hybrid_sim``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from helpers.robots import checks

_COND_MAX = 1e8


# ---------------------------------------------------------------------------------------------------
# Surface and task frame
# ---------------------------------------------------------------------------------------------------
def rotation(angle: float) -> np.ndarray:
    """[[cos, -sin], [sin, cos]] of ``angle`` [rad]: the planar rotation by that angle."""
    ca, sa = math.cos(angle), math.sin(angle)
    return np.array([[ca, -sa], [sa, ca]])


@dataclass(frozen=True)
class Surface:
    """The line surface through ``o`` (frame 0) at the angle ``alpha`` [rad] from x0; the robot on the +n side."""

    o: np.ndarray
    alpha: float

    def __post_init__(self):
        object.__setattr__(self, "o", checks.finite_vector(self.o, 2, "o"))
        object.__setattr__(self, "alpha", checks.finite_number(self.alpha, "alpha"))

    @property
    def t(self) -> np.ndarray:
        """t = (cos alpha, sin alpha), along the surface."""
        return np.array([math.cos(self.alpha), math.sin(self.alpha)])

    @property
    def n(self) -> np.ndarray:
        """n = (-sin alpha, cos alpha), the normal toward the robot."""
        return np.array([-math.sin(self.alpha), math.cos(self.alpha)])

    @property
    def R(self) -> np.ndarray:
        """[t n] (2 x 2): task frame to base."""
        return rotation(self.alpha)

    def rotated(self, delta: float) -> "Surface":
        """The same origin, the axes turned by ``delta`` [rad]: the misaligned frame of eq. (8)."""
        return Surface(self.o, self.alpha + checks.finite_number(delta, "delta"))

    def normal_coordinate(self, p) -> float:
        """x_n = n.(p - o): > 0 on the robot's side, < 0 inside the wall."""
        return float(self.n @ (checks.finite_vector(p, 2, "p") - self.o))


def surface_from_points(p_a, p_b, robot_point=(0.0, 0.0)) -> Surface:
    """The surface through p_a and p_b with n normal to p_b - p_a toward ``robot_point`` (module docstring):
    n = +-(-d_y, d_x)/|d|, d = p_b - p_a, the sign with n.(robot_point - p_a) > 0, t = (n_y, -n_x), o = p_a."""
    p_a, p_b = checks.finite_vector(p_a, 2, "p_a"), checks.finite_vector(p_b, 2, "p_b")
    r = checks.finite_vector(robot_point, 2, "robot_point")
    d = p_b - p_a
    length = float(np.hypot(*d))
    if length < 1e-12:
        raise ValueError(f"p_b must differ from p_a to define a line, got p_a = {p_a.tolist()}, p_b = {p_b.tolist()}")
    n = np.array([-d[1], d[0]]) / length
    side = float(n @ (r - p_a))
    if abs(side) < 1e-12:
        raise ValueError(f"robot_point must lie off the line through p_a and p_b, got {r.tolist()}")
    if side < 0:
        n = -n
    t = np.array([n[1], -n[0]])
    return Surface(p_a, math.atan2(t[1], t[0]))


def task_dimension(lengths) -> int:
    """m = 2 for a 2R (position on the plane), 3 for a 3R (position and orientation)."""
    m = np.size(lengths)
    if m not in (2, 3):
        raise ValueError(f"lengths must have 2 (a 2R) or 3 (a 3R) entries, got {m}")
    return int(m)


def task_rotation(surface: Surface, m: int = 2) -> np.ndarray:
    """R_t: [t n] for m = 2, blockdiag([t n], 1) for m = 3 (module docstring)."""
    if m not in (2, 3):
        raise ValueError(f"m must be 2 or 3, got {m!r}")
    R = np.eye(m)
    R[:2, :2] = surface.R
    return R


def selection_matrices(m: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """Eq. (2): (S_v, S_f), diag(1, 0) and diag(0, 1) for m = 2; diag(1, 0, 1) and diag(0, 1, 0) for m = 3."""
    if m not in (2, 3):
        raise ValueError(f"m must be 2 or 3, got {m!r}")
    S_f = np.zeros((m, m))
    S_f[1, 1] = 1.0
    return np.eye(m) - S_f, S_f


NATURAL = {2: ("xd_n = 0", "f_t = 0"), 3: ("xd_n = 0", "f_t = 0", "mu = 0")}
ARTIFICIAL = {2: ("xd_t = v_t", "f_n = f_d"), 3: ("xd_t = v_t", "f_n = f_d", "phidot = omega")}


def constraints(m: int = 2) -> dict:
    """Eq. (1): the natural and artificial constraints of the frictionless point contact, as text."""
    if m not in (2, 3):
        raise ValueError(f"m must be 2 or 3, got {m!r}")
    return {"natural": NATURAL[m], "artificial": ARTIFICIAL[m]}


# ---------------------------------------------------------------------------------------------------
# Kinematics of the planar arm and the task-frame Jacobian
# ---------------------------------------------------------------------------------------------------
def _arm(q, lengths) -> tuple[np.ndarray, np.ndarray]:
    lengths = checks.positive_vector(lengths, task_dimension(lengths), "lengths")
    return checks.finite_vector(q, lengths.size, "q"), lengths


def position(q, lengths) -> np.ndarray:
    """p(q) = sum_i l_i (cos theta_i, sin theta_i) in frame 0 [m] (module docstring)."""
    q, lengths = _arm(q, lengths)
    th = np.cumsum(q)
    return np.array([lengths @ np.cos(th), lengths @ np.sin(th)])


def jacobian(q, lengths) -> np.ndarray:
    """J(q) = dp/dq (2 x 2) for a 2R; [dp/dq; 1 1 1] (3 x 3) for a 3R, frame 0."""
    q, lengths = _arm(q, lengths)
    return jacobian_unchecked(q, lengths)


def jacobian_unchecked(q, lengths) -> np.ndarray:
    th = np.cumsum(q)
    xs, ys = lengths * np.cos(th), lengths * np.sin(th)
    # column j: sum over i >= j of l_i (-sin theta_i, cos theta_i)
    J = np.vstack([-np.cumsum(ys[::-1])[::-1], np.cumsum(xs[::-1])[::-1]])
    return J if q.size == 2 else np.vstack([J, np.ones(3)])


def jacobian_dot_qd_unchecked(q, qd, lengths) -> np.ndarray:
    th, thd = np.cumsum(q), np.cumsum(qd)
    w = lengths * thd * thd
    out = -np.array([w @ np.cos(th), w @ np.sin(th)])
    return out if q.size == 2 else np.append(out, 0.0)


def jacobian_dot_qd(q, qd, lengths) -> np.ndarray:
    """Jdot qd = -sum_i l_i (cos theta_i, sin theta_i) thetadot_i^2 (and 0 for the 3R's orientation row)."""
    q, lengths = _arm(q, lengths)
    return jacobian_dot_qd_unchecked(q, checks.finite_vector(qd, q.size, "qd"), lengths)


def task_coordinates(q, lengths, surface: Surface) -> np.ndarray:
    """x = R_t^T (p - o) (and phi - alpha for a 3R): the end effector in the task frame."""
    q, lengths = _arm(q, lengths)
    x = surface.R.T @ (position(q, lengths) - surface.o)
    return x if q.size == 2 else np.append(x, float(np.sum(q)) - surface.alpha)


def task_jacobian(q, lengths, surface: Surface) -> np.ndarray:
    """Eq. (3): J_t(q) = R_t^T J(q)."""
    q, lengths = _arm(q, lengths)
    return task_rotation(surface, q.size).T @ jacobian_unchecked(q, lengths)


def _nonsingular(J_t, name: str = "J_t") -> np.ndarray:
    J_t = checks.finite_array(J_t, name)
    if J_t.ndim != 2 or J_t.shape[0] != J_t.shape[1] or J_t.shape[0] not in (2, 3):
        raise ValueError(f"{name} must be a square 2 x 2 or 3 x 3 matrix, got shape {J_t.shape}")
    cond = np.linalg.cond(J_t)
    if not cond < _COND_MAX:
        raise ValueError(f"{name} is singular (condition number {cond:.1e}): the arm is at a singular "
                         "configuration, the command needs J_t^{-1}")
    return J_t


# ---------------------------------------------------------------------------------------------------
# The kinematic and static command (4)
# ---------------------------------------------------------------------------------------------------
def desired_vectors(v_t: float, f_n: float, m: int = 2, omega: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """v_d = (v_t, 0[, omega]) and f_d = (0, f_n[, 0]) in the task frame (module docstring)."""
    v_t, f_n = checks.finite_number(v_t, "v_t"), checks.finite_number(f_n, "f_n")
    omega = checks.finite_number(omega, "omega")
    if m == 2:
        return np.array([v_t, 0.0]), np.array([0.0, f_n])
    if m == 3:
        return np.array([v_t, 0.0, omega]), np.array([0.0, f_n, 0.0])
    raise ValueError(f"m must be 2 or 3, got {m!r}")


def velocity_command(J_t, S_v, v_d) -> np.ndarray:
    """Eq. (4a): qd = J_t^{-1} S_v v_d."""
    J_t = _nonsingular(J_t)
    m = J_t.shape[0]
    return np.linalg.solve(J_t, checks.finite_array(S_v, "S_v", (m, m)) @ checks.finite_vector(v_d, m, "v_d"))


def force_torque(J_t, S_f, f_d, g=None) -> np.ndarray:
    """Eq. (4b): tau = J_t^T S_f f_d (+ g(q) when the gravity vector g is given)."""
    J_t = checks.finite_array(J_t, "J_t")
    m = J_t.shape[0]
    if J_t.shape != (m, m):
        raise ValueError(f"J_t must be square, got shape {J_t.shape}")
    tau = J_t.T @ (checks.finite_array(S_f, "S_f", (m, m)) @ checks.finite_vector(f_d, m, "f_d"))
    return tau if g is None else tau + checks.finite_vector(g, m, "g")


@dataclass(frozen=True)
class HybridSolution:
    """Everything asked at one configuration: the frame, the matrices of (1)-(3) and the command (4)."""

    m: int
    R_t: np.ndarray
    J: np.ndarray
    J_t: np.ndarray
    S_v: np.ndarray
    S_f: np.ndarray
    v_d: np.ndarray
    f_d: np.ndarray
    qd: np.ndarray          # eq. (4a)
    tau: np.ndarray         # eq. (4b), with g when given
    tau_force: np.ndarray   # J_t^T S_f f_d alone
    x: np.ndarray           # task coordinates of the end effector
    natural: tuple
    artificial: tuple


def _checked_problem(q, lengths, v_t, f_n, omega, g):
    q, lengths = _arm(q, lengths)
    m = q.size
    f_n = checks.finite_number(f_n, "f_n")
    if not f_n < 0:
        raise ValueError(f"f_n must be < 0 (the force the robot applies on the surface, along n, which points "
                         f"out of the surface toward the robot: pushing is against n), got {f_n!r}")
    if m == 2 and omega not in (None, 0, 0.0):
        raise ValueError(f"omega: a 2R has no orientation task, got {omega!r}")
    v_d, f_d = desired_vectors(v_t, f_n, m, 0.0 if omega is None else omega)
    g = None if g is None else checks.finite_vector(g, m, "g")
    return q, lengths, m, v_d, f_d, g


def solve(q, lengths, surface: Surface, v_t: float, f_n: float, omega: float | None = None, g=None) -> HybridSolution:
    """Eqs. (1)-(4) at the configuration q: R_t, J, J_t = R_t^T J, S_v, S_f, qd = J_t^{-1} S_v v_d and
    tau = J_t^T S_f f_d (+ g). f_n < 0: the robot pushes on the surface (module docstring); omega is the
    3R's desired angular velocity (default 0); g the gravity vector g(q), if any."""
    if not isinstance(surface, Surface):
        raise ValueError(f"surface must be a Surface, got {type(surface).__name__}")
    q, lengths, m, v_d, f_d, g = _checked_problem(q, lengths, v_t, f_n, omega, g)
    R_t = task_rotation(surface, m)
    J = jacobian_unchecked(q, lengths)
    J_t = _nonsingular(R_t.T @ J)
    S_v, S_f = selection_matrices(m)
    tau_force = J_t.T @ S_f @ f_d
    return HybridSolution(m, R_t, J, J_t, S_v, S_f, v_d, f_d, np.linalg.solve(J_t, S_v @ v_d),
                          tau_force if g is None else tau_force + g, tau_force,
                          task_coordinates(q, lengths, surface), NATURAL[m], ARTIFICIAL[m])


# ---------------------------------------------------------------------------------------------------
# The hybrid law in dynamics (5)-(7)
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class HybridGains:
    """k_v [1/s] (velocity loop), k_f [m/(s^2 N)] (force loop) and k_d [1/s] (damping on the force direction) of eq. (6)."""

    k_v: float
    k_f: float
    k_d: float

    def __post_init__(self):
        for name in ("k_v", "k_f", "k_d"):
            object.__setattr__(self, name, checks.positive(getattr(self, name), name))


def hybrid_input(xd, f, v_d, f_d, S_v, S_f, gains: HybridGains, vd_d=None) -> np.ndarray:
    """Eq. (6), unchecked: a = S_v (vd_d + k_v (v_d - xd)) + S_f (k_f (f_d - f) - k_d xd), all in the task frame."""
    a_v = gains.k_v * (v_d - xd) if vd_d is None else vd_d + gains.k_v * (v_d - xd)
    return S_v @ a_v + S_f @ (gains.k_f * (f_d - f) - gains.k_d * xd)


def hybrid_torque(M, c, g, J_t, J_t_dot_qd, f, a) -> np.ndarray:
    """Eq. (5), unchecked: tau = M J_t^{-1} (a - J_t_dot qd) + c + g + J_t^T f (f: robot on surface, task frame)."""
    return M @ np.linalg.solve(J_t, a - J_t_dot_qd) + c + g + J_t.T @ f


def critical_damping(k_f: float, k_e: float) -> float:
    """Eq. (7): k_d = 2 sqrt(k_f k_e), the double root s = -sqrt(k_f k_e) of s^2 + k_d s + k_f k_e."""
    return 2.0 * math.sqrt(checks.positive(k_f, "k_f") * checks.positive(k_e, "k_e"))


def force_loop_frequency(k_f: float, k_e: float, delta: float = 0.0) -> float:
    """omega_n = sqrt(k_f k_e) cos(delta) [rad/s] of s^2 + k_d s + k_f k_e cos(delta)^2 (eqs. (7), (8))."""
    return math.sqrt(checks.positive(k_f, "k_f") * checks.positive(k_e, "k_e")) * math.cos(misalignment(delta))


def slowest_rate(gains: HybridGains, k_e: float, delta: float = 0.0) -> float:
    """The slowest decay rate [1/s] of the closed loop (5)-(6) against the surface of stiffness k_e, the frame
    misaligned by delta: k_v along t' (u -> v_t), and along n the slower root of (7)-(8),

        s^2 + k_d s + k_f k_e cos(delta)^2 = 0,     rate = min(k_v, min(-Re s)).
    """
    if not isinstance(gains, HybridGains):
        raise ValueError(f"gains must be HybridGains, got {type(gains).__name__}")
    k_e, d = checks.positive(k_e, "k_e"), misalignment(delta)
    roots = np.roots([1.0, gains.k_d, gains.k_f * k_e * math.cos(d) ** 2])
    return float(min(gains.k_v, np.min(-roots.real)))


def aligned_force_response(t, f_n: float, k_f: float, k_e: float) -> np.ndarray:
    """f_n(t) = f_d (1 - (1 + w t) e^{-w t}), w = sqrt(k_f k_e): the critically damped loop (7) from the
    surface (x_n = 0) at rest, while in contact."""
    t = checks.finite_array(t, "t")
    w = math.sqrt(checks.positive(k_f, "k_f") * checks.positive(k_e, "k_e"))
    return checks.finite_number(f_n, "f_n") * (1.0 - (1.0 + w * t) * np.exp(-w * t))


def misalignment(delta) -> float:
    delta = checks.finite_number(delta, "delta")
    if not abs(delta) < 0.5 * math.pi:
        raise ValueError(f"delta must lie strictly between -90 and 90 deg, got {math.degrees(delta):g} deg")
    return delta


@dataclass(frozen=True)
class MisalignedSteadyState:
    """Eq. (8): the steady normal force and velocities under law (5)-(6) with the frame rotated by delta."""

    contact: bool
    f_n: float            # the true normal force at rest (robot on surface; 0 without contact)
    f_n_error: float      # f_n - f_d
    v_t: float            # the true sliding velocity xd_t
    v_n: float            # the true normal velocity: 0 in contact, the drift speed otherwise
    f_t_measured: float   # f'_t = f_n sin(delta), the force the controller sees along its t'


def misaligned_steady_state(v_t: float, f_n: float, delta: float, gains: HybridGains) -> MisalignedSteadyState:
    """Eq. (8): f_n,ss = f_d / cos d + (k_d/k_f) v_t sin d / cos^2 d, xd_t = v_t / cos d, contact iff f_n,ss < 0;
    else the drift xd_n = v_t sin d + (k_f/k_d) f_d cos d, xd_t = v_t cos d - sin d (k_f/k_d) f_d."""
    v_t, f_d, d = checks.finite_number(v_t, "v_t"), checks.finite_number(f_n, "f_n"), misalignment(delta)
    if not isinstance(gains, HybridGains):
        raise ValueError(f"gains must be HybridGains, got {type(gains).__name__}")
    cd, sd = math.cos(d), math.sin(d)
    f_ss = f_d / cd + (gains.k_d / gains.k_f) * v_t * sd / cd**2
    if f_ss < 0:
        return MisalignedSteadyState(True, f_ss, f_ss - f_d, v_t / cd, 0.0, f_ss * sd)
    w = gains.k_f * f_d / gains.k_d  # out of contact: u = v_t, w = k_f f_d / k_d
    return MisalignedSteadyState(False, 0.0, -f_d, cd * v_t - sd * w, sd * v_t + cd * w, 0.0)


def kinematic_normal_force(t, v_t: float, delta: float, k_e: float, x_n0: float = 0.0) -> np.ndarray:
    """Eq. (9): f_n(t) = k_e min(x_n0 + v_t sin(delta) t, 0) under the pure kinematic command with the frame
    rotated by delta (x_n0 <= 0 the initial normal coordinate)."""
    t = checks.finite_array(t, "t")
    v_t, d = checks.finite_number(v_t, "v_t"), misalignment(delta)
    k_e, x_n0 = checks.positive(k_e, "k_e"), checks.finite_number(x_n0, "x_n0")
    return k_e * np.minimum(x_n0 + v_t * math.sin(d) * t, 0.0)


def kinematic_force_rate(v_t: float, delta: float, k_e: float) -> float:
    """Eq. (9): the growth rate of the normal-force error k_e v_t sin(delta) [N/s] while in contact."""
    return checks.positive(k_e, "k_e") * checks.finite_number(v_t, "v_t") * math.sin(misalignment(delta))


# ---------------------------------------------------------------------------------------------------
# Independent checks
# ---------------------------------------------------------------------------------------------------
def check_directions(surface: Surface, p_a, p_b, robot_point=(0.0, 0.0)) -> dict:
    """The constraint directions against the line's geometry (two points of it): |n.d|, |t x d| with
    d = (p_b - p_a)/|p_b - p_a| (n normal to the line, t along it), ||t| - 1|, ||n| - 1|, |det R_t - 1|,
    the distances of p_a and p_b from the surface |n.(p - o)|, and the robot point's side n.(r - o) (> 0)."""
    p_a, p_b = checks.finite_vector(p_a, 2, "p_a"), checks.finite_vector(p_b, 2, "p_b")
    r = checks.finite_vector(robot_point, 2, "robot_point")
    d = p_b - p_a
    d = d / np.linalg.norm(d)
    t, n = surface.t, surface.n
    return {"n.d": abs(float(n @ d)), "t x d": abs(float(t[0] * d[1] - t[1] * d[0])),
            "|t| - 1": abs(float(np.linalg.norm(t)) - 1.0), "|n| - 1": abs(float(np.linalg.norm(n)) - 1.0),
            "det R_t - 1": abs(float(np.linalg.det(surface.R)) - 1.0),
            "points off the line": max(abs(surface.normal_coordinate(p_a)), abs(surface.normal_coordinate(p_b))),
            "robot side": float(n @ (r - surface.o))}


def check_task_jacobian(q, lengths, surface: Surface, h: float = 1e-6) -> float:
    """max |J_t - central differences of x(q) = R_t^T (p(q) - o) (and phi - alpha)|, step h."""
    q, lengths = _arm(q, lengths)
    h = checks.positive(h, "h")
    J_fd = np.column_stack([(task_coordinates(q + h * e, lengths, surface) - task_coordinates(q - h * e, lengths, surface))
                            / (2 * h) for e in np.eye(q.size)])
    return float(np.max(np.abs(task_jacobian(q, lengths, surface) - J_fd)))


def check_command(solution: HybridSolution, surface: Surface, g=None) -> dict:
    """A second computation of (4) in frame 0: the end-effector velocity J qd against v_t t (and omega), and
    the force f_base = J^{-T} (tau - g) the torque applies, against f_n n (and no moment); max errors."""
    s = solution
    m = s.m
    tau = s.tau if g is None else s.tau - checks.finite_vector(g, m, "g")
    v_base = s.J @ s.qd
    v_want = s.v_d[0] * surface.t
    f_base = np.linalg.solve(s.J.T, tau)
    f_want = s.f_d[1] * surface.n
    out = {"velocity": float(np.max(np.abs(v_base[:2] - v_want))), "force": float(np.max(np.abs(f_base[:2] - f_want)))}
    if m == 3:
        out["velocity"] = max(out["velocity"], abs(float(v_base[2] - s.v_d[2])))
        out["force"] = max(out["force"], abs(float(f_base[2])))
    return out


# ---------------------------------------------------------------------------------------------------
# Typical mistakes (each: the wrong (qd, tau) by the stated formula)
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Command:
    qd: np.ndarray
    tau: np.ndarray


def _mistake_setup(q, lengths, surface, v_t, f_n, omega, g):
    q, lengths, m, v_d, f_d, g = _checked_problem(q, lengths, v_t, f_n, omega, g)
    S_v, S_f = selection_matrices(m)
    J = jacobian_unchecked(q, lengths)
    R_t = task_rotation(surface, m)
    return m, J, R_t, S_v, S_f, v_d, f_d, (np.zeros(m) if g is None else g)


def mistake_swapped_selection(q, lengths, surface: Surface, v_t, f_n, omega=None, g=None) -> Command:
    """Force and velocity directions swapped (S_v <-> S_f, the asked values put in the other direction):
    qd = J_t^{-1} S_f (0, v_t[, 0]) (moves along n), tau = J_t^T S_v (f_n, 0[, 0]) + g (pushes along t)."""
    m, J, R_t, S_v, S_f, v_d, f_d, g = _mistake_setup(q, lengths, surface, v_t, f_n, omega, g)
    J_t = _nonsingular(R_t.T @ J)
    v_sw, f_sw = np.zeros(m), np.zeros(m)
    v_sw[1], f_sw[0] = v_d[0], f_d[1]
    return Command(np.linalg.solve(J_t, S_f @ v_sw), J_t.T @ S_v @ f_sw + g)


def mistake_base_jacobian(q, lengths, surface: Surface, v_t, f_n, omega=None, g=None) -> Command:
    """J instead of J_t (task-frame components used in frame 0): qd = J^{-1} S_v v_d, tau = J^T S_f f_d + g
    (moves along x0 and pushes along y0; right only when alpha = 0)."""
    m, J, R_t, S_v, S_f, v_d, f_d, g = _mistake_setup(q, lengths, surface, v_t, f_n, omega, g)
    J = _nonsingular(J, "J")
    return Command(np.linalg.solve(J, S_v @ v_d), J.T @ S_f @ f_d + g)


def mistake_inverse_for_force(q, lengths, surface: Surface, v_t, f_n, omega=None, g=None) -> Command:
    """tau = J_t^{-1} S_f f_d + g instead of J_t^T S_f f_d + g (qd right: J_t^{-1} S_v v_d)."""
    m, J, R_t, S_v, S_f, v_d, f_d, g = _mistake_setup(q, lengths, surface, v_t, f_n, omega, g)
    J_t = _nonsingular(R_t.T @ J)
    return Command(np.linalg.solve(J_t, S_v @ v_d), np.linalg.solve(J_t, S_f @ f_d) + g)


def mistake_force_sign(q, lengths, surface: Surface, v_t, f_n, omega=None, g=None) -> Command:
    """The force sign flipped (f_n read as the surface-on-robot force in tau = J_t^T f): tau = -J_t^T S_f f_d + g
    (pulls away from the surface); qd right."""
    m, J, R_t, S_v, S_f, v_d, f_d, g = _mistake_setup(q, lengths, surface, v_t, f_n, omega, g)
    J_t = _nonsingular(R_t.T @ J)
    return Command(np.linalg.solve(J_t, S_v @ v_d), -J_t.T @ S_f @ f_d + g)


def mistake_normal_as_tangent(q, lengths, surface: Surface, v_t, f_n, omega=None, g=None) -> Command:
    """n taken as the surface direction: the frame built with n' = t (the line's direction) and t' = (n'_y, -n'_x)
    = -n, i.e. R' = R_t rotated by -90 deg; qd = J_t'^{-1} S_v v_d = -v_t J^{-1} n (into/out of the surface),
    tau = J_t'^T S_f f_d + g = f_n J^T t + g (along the surface). (Same tau as the swap, qd of opposite sign.)"""
    m, J, R_t, S_v, S_f, v_d, f_d, g = _mistake_setup(q, lengths, surface, v_t, f_n, omega, g)
    R_wrong = task_rotation(Surface(surface.o, surface.alpha - 0.5 * math.pi), m)
    J_t = _nonsingular(R_wrong.T @ J)
    return Command(np.linalg.solve(J_t, S_v @ v_d), J_t.T @ S_f @ f_d + g)


def mistake_rotation_not_transposed(q, lengths, surface: Surface, v_t, f_n, omega=None, g=None) -> Command:
    """R_t instead of R_t^T in (3): J_t' = R_t J, qd = J_t'^{-1} S_v v_d = J^{-1} R_t^T S_v v_d,
    tau = J_t'^T S_f f_d + g = J^T R_t^T S_f f_d + g (the frame turned by -alpha; right only when alpha = 0 or 180 deg)."""
    m, J, R_t, S_v, S_f, v_d, f_d, g = _mistake_setup(q, lengths, surface, v_t, f_n, omega, g)
    J_t = _nonsingular(R_t @ J)
    return Command(np.linalg.solve(J_t, S_v @ v_d), J_t.T @ S_f @ f_d + g)


MISTAKES = {
    "swapped S_v and S_f": mistake_swapped_selection,
    "J instead of J_t": mistake_base_jacobian,
    "J_t^{-1} f instead of J_t^T f": mistake_inverse_for_force,
    "force sign flipped (surface on robot)": mistake_force_sign,
    "n taken as the surface direction": mistake_normal_as_tangent,
    "R_t instead of R_t^T": mistake_rotation_not_transposed,
}
