"""Redundancy resolution with two tasks in order of priority (Siciliano's / Nakamura's task-priority law).

A robot with n joints has a primary task x_1 (m_1 components, Jacobian J_1, m_1 x n) and a secondary
task x_2 (m_2 components, J_2, m_2 x n). The primary task velocity xd_1 is realized exactly, and of
all the joint velocities that do so the one that realizes xd_2 best (least squares) is chosen:

    qd = J_1^# xd_1 + (J_2 P_1)^# (xd_2 - J_2 J_1^# xd_1),        P_1 = I - J_1^# J_1,

with ^# the Moore-Penrose pseudoinverse (``numpy.linalg.pinv``; singular values at or below
``RANK_TOL`` are treated as zero, so that the pseudoinverse of a matrix that is singular in exact
arithmetic does not invert its rounding noise). P_1 projects onto the null space of J_1, and
(J_2 P_1)^# maps into it, so J_1 qd = xd_1 whatever the secondary task asks. The secondary task's
residual error, and its size in the Euclidean norm,

    r_2 = xd_2 - J_2 qd,        ||r_2||_2 = min over qd with J_1 qd = xd_1 of ||xd_2 - J_2 qd||_2,

is zero when the null space of J_1 is large enough (n - m_1 >= m_2) and J_2 P_1 has full rank; it
is not when the secondary task asks more than the null space can give.

**Algorithmic singularity.** J_1 and J_2 both have full row rank, but J_2 P_1 has rank below
min(m_2, n - m_1): the two tasks conflict in some direction (equivalently the stacked Jacobian
(J_1; J_2) has rank below min(n, m_1 + m_2)). The test: the min(m_2, n - m_1)-th singular value of
J_2 P_1 is at most ``ALGORITHMIC_TOL``. Near such a configuration (J_2 P_1)^# grows like 1/sigma;
a damping lambda > 0 replaces it by the damped least-squares inverse
(J_2 P_1)^T (J_2 P_1 (J_2 P_1)^T + lambda^2 I)^{-1}, which still maps into the null space of J_1.

Planar kinematics of the tasks (``PlanarTasks``): the primary task is the end-effector position
p(q) of a planar nR arm (``helpers.robots.planar``); the secondary one is either the position of
the origin of DH frame j (the axis of joint j+1, the end of link j), p_j(q) = the end effector of
the arm of the first j links, or the orientation alpha(q) = q_1 + ... + q_n of the last link, with
J_alpha = (1, ..., 1). With a desired end-effector motion p_d(t), a fixed secondary target x_2d and
a gain k, the task velocities commanded are

    xd_1 = pd_d + k (p_d - p(q)),        xd_2 = k (x_2d - x_2(q)),

so that, the primary being realized exactly, e_1 = p_d - p obeys e_1' = -k e_1: e_1(t) = e_1(0) e^{-kt}.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
import numpy as np
from scipy.integrate import solve_ivp

from helpers.robots.checks import finite_array, finite_number, finite_vector, nonnegative, positive
from helpers.robots.planar import planar_arm

#: Singular values at or below RANK_TOL (absolute: the tasks' entries are of order 1 m) are zero in a pseudoinverse.
RANK_TOL = 1e-9
#: J_2 P_1 is algorithmically singular when its min(m_2, n - m_1)-th singular value is <= this.
ALGORITHMIC_TOL = 1e-6
#: J_1 must have full row rank: its smallest singular value above this.
FULL_RANK_TOL = 1e-6


def _matrix(J, name: str) -> np.ndarray:
    J = finite_array(J, name)
    if J.ndim == 1:
        J = J.reshape(1, -1)
    if J.ndim != 2 or J.size == 0:
        raise ValueError(f"{name} must be a non-empty matrix, got shape {J.shape}")
    return J


def pinv(A) -> np.ndarray:
    """The Moore-Penrose pseudoinverse A^# (``numpy.linalg.pinv``), singular values at or below
    ``RANK_TOL`` taken as zero (the zero matrix when all are)."""
    A = _matrix(A, "A")
    sigma_max = float(np.linalg.norm(A, 2))
    if sigma_max <= RANK_TOL:
        return np.zeros(A.T.shape)
    return np.linalg.pinv(A, rtol=RANK_TOL / sigma_max)


def damped_pinv(A, damping: float) -> np.ndarray:
    """A^T (A A^T + lambda^2 I)^{-1}, the damped least-squares inverse (lambda = ``damping`` > 0)."""
    A = _matrix(A, "A")
    lam = positive(damping, "damping")
    return A.T @ np.linalg.inv(A @ A.T + lam**2 * np.eye(A.shape[0]))


def _tasks(J1, J2, xd1=None, xd2=None):
    J1, J2 = _matrix(J1, "J1"), _matrix(J2, "J2")
    if J1.shape[1] != J2.shape[1]:
        raise ValueError(f"J2 must have as many columns as J1 ({J1.shape[1]}), got shape {J2.shape}")
    m1, n = J1.shape
    if m1 >= n:
        raise ValueError(f"J1 must have fewer rows than columns (a redundant primary task), got shape {J1.shape}")
    sigma = np.linalg.svd(J1, compute_uv=False)
    if sigma[-1] <= FULL_RANK_TOL:
        raise ValueError(f"J1 must have full row rank: its smallest singular value is {sigma[-1]:.1e} "
                         f"(<= {FULL_RANK_TOL:.0e}), a singularity of the primary task")
    out = [J1, J2]
    if xd1 is not None:
        out.append(finite_vector(xd1, m1, "xd1"))
    if xd2 is not None:
        out.append(finite_vector(xd2, J2.shape[0], "xd2"))
    return out


def null_projector(J1) -> np.ndarray:
    """P_1 = I - J_1^# J_1, the orthogonal projector onto the null space of J_1 (n x n)."""
    J1 = _matrix(J1, "J1")
    return np.eye(J1.shape[1]) - pinv(J1) @ J1


@dataclass(frozen=True)
class TaskPriority:
    """The task-priority solution and its parts."""

    qd: np.ndarray            # J_1^# xd_1 + (J_2 P_1)^# (xd_2 - J_2 J_1^# xd_1)
    qd_1: np.ndarray          # J_1^# xd_1, the primary task alone (minimum norm)
    P1: np.ndarray            # I - J_1^# J_1
    J2P1: np.ndarray          # J_2 P_1
    residual: np.ndarray      # r_2 = xd_2 - J_2 qd
    sigma: np.ndarray         # singular values of J_2 P_1, largest first
    rank: int                 # rank of J_2 P_1 (singular values above ALGORITHMIC_TOL)
    full_rank: int            # min(m_2, n - m_1): the rank J_2 P_1 has away from algorithmic singularities

    @property
    def residual_norm(self) -> float:
        """||xd_2 - J_2 qd||_2, the Euclidean norm of the secondary residual."""
        return float(np.linalg.norm(self.residual))

    @property
    def singular(self) -> bool:
        """Algorithmically singular: J_2 P_1 of rank below min(m_2, n - m_1)."""
        return self.rank < self.full_rank


def task_priority(J1, J2, xd1, xd2, damping: float = 0.0) -> TaskPriority:
    """qd = J_1^# xd_1 + (J_2 P_1)^# (xd_2 - J_2 J_1^# xd_1), with the residual and the singularity test.

    ``damping`` lambda > 0 uses the damped inverse of J_2 P_1 (the primary task stays exact).
    J_1 of rank below its rows (a singularity of the primary task itself) raises ValueError.
    """
    J1, J2, xd1, xd2 = _tasks(J1, J2, xd1, xd2)
    damping = nonnegative(damping, "damping")
    J1_pinv = pinv(J1)
    P1 = np.eye(J1.shape[1]) - J1_pinv @ J1
    J2P1 = J2 @ P1
    qd_1 = J1_pinv @ xd1
    inverse = damped_pinv(J2P1, damping) if damping > 0 else pinv(J2P1)
    qd = qd_1 + inverse @ (xd2 - J2 @ qd_1)
    sigma = np.linalg.svd(J2P1, compute_uv=False)
    full_rank = min(J2.shape[0], J1.shape[1] - J1.shape[0])
    rank = int(np.sum(sigma[:full_rank] > ALGORITHMIC_TOL))
    return TaskPriority(qd, qd_1, P1, J2P1, xd2 - J2 @ qd, sigma, rank, full_rank)


def qd_damped(J1, J2, xd1, xd2, damping: float) -> np.ndarray:
    """The task-priority law with the damped inverse of J_2 P_1, by linear solves (no SVD, inputs not checked:
    the simulation's inner loop; J_1 of full row rank is required):

        J_1^# = J_1^T (J_1 J_1^T)^{-1},  A = J_2 P_1,  qd = J_1^# xd_1 + A^T (A A^T + lambda^2 I)^{-1} (xd_2 - J_2 J_1^# xd_1).
    """
    J1_pinv = np.linalg.solve(J1 @ J1.T, J1).T
    qd_1 = J1_pinv @ xd1
    A = J2 - (J2 @ J1_pinv) @ J1
    return qd_1 + A.T @ np.linalg.solve(A @ A.T + damping**2 * np.eye(A.shape[0]), xd2 - J2 @ qd_1)


def secondary_residual(J2, qd, xd2) -> np.ndarray:
    """r_2 = xd_2 - J_2 qd (the secondary task velocity not realized by qd)."""
    J2 = _matrix(J2, "J2")
    return finite_vector(xd2, J2.shape[0], "xd2") - J2 @ finite_vector(qd, J2.shape[1], "qd")


def algorithmic_singularity_margin(J1, J2) -> float:
    """The min(m_2, n - m_1)-th singular value of J_2 P_1: at most ``ALGORITHMIC_TOL`` at an
    algorithmic singularity, and how far from one otherwise."""
    J1, J2 = _tasks(J1, J2)
    sigma = np.linalg.svd(J2 @ null_projector(J1), compute_uv=False)
    return float(sigma[min(J2.shape[0], J1.shape[1] - J1.shape[0]) - 1])


# -------------------------------------------------------------------------------------------------
# Neighbouring formulas (what a student writes instead; the family's typical mistakes)
# -------------------------------------------------------------------------------------------------
def qd_stacked(J1, J2, xd1, xd2) -> np.ndarray:
    """qd = (J_1; J_2)^# (xd_1; xd_2): the two tasks stacked with no priority (neither realized exactly
    when they conflict)."""
    J1, J2, xd1, xd2 = _tasks(J1, J2, xd1, xd2)
    return pinv(np.vstack([J1, J2])) @ np.concatenate([xd1, xd2])


def qd_unprojected(J1, J2, xd1, xd2) -> np.ndarray:
    """qd = J_1^# xd_1 + J_2^# (xd_2 - J_2 J_1^# xd_1): J_2^# in place of (J_2 P_1)^# (the second term
    leaves the null space of J_1, so the primary task is disturbed)."""
    J1, J2, xd1, xd2 = _tasks(J1, J2, xd1, xd2)
    qd_1 = pinv(J1) @ xd1
    return qd_1 + pinv(J2) @ (xd2 - J2 @ qd_1)


def qd_uncorrected(J1, J2, xd1, xd2) -> np.ndarray:
    """qd = J_1^# xd_1 + (J_2 P_1)^# xd_2: the correction -J_2 J_1^# xd_1 dropped (the secondary task
    forgets what the primary solution already does to it)."""
    J1, J2, xd1, xd2 = _tasks(J1, J2, xd1, xd2)
    return pinv(J1) @ xd1 + pinv(J2 @ null_projector(J1)) @ xd2


# -------------------------------------------------------------------------------------------------
# Planar kinematics of the two tasks
# -------------------------------------------------------------------------------------------------
SECONDARY = ("point", "orientation")


class PlanarTasks:
    """The primary task p(q) (end effector, 2 x n Jacobian) and a secondary task of a planar nR arm:
    ``"point"``, the origin of DH frame ``frame`` (1 <= frame <= n - 1), or ``"orientation"``,
    alpha = q_1 + ... + q_n. Lambdified from ``helpers.robots.planar`` (derived once per arm)."""

    def __init__(self, n: int, lengths, secondary: str, frame: int | None = None):
        self.arm = planar_arm(n, tuple(lengths))
        self.n = self.arm.n
        if secondary not in SECONDARY:
            raise ValueError(f"secondary must be one of {SECONDARY}, got {secondary!r}")
        self.secondary = secondary
        if secondary == "point":
            if isinstance(frame, bool) or not isinstance(frame, (int, np.integer)) or not 1 <= frame <= self.n - 1:
                raise ValueError(f"frame must be an integer in [1, {self.n - 1}] for a point task, got {frame!r}")
            self.frame = int(frame)
            self.sub_arm = planar_arm(self.frame, tuple(self.arm.lengths[:self.frame]))
        else:
            self.frame = None
        self.m2 = 2 if secondary == "point" else 1

    def x1(self, q) -> np.ndarray:
        return self.arm.p(q)

    def J1(self, q) -> np.ndarray:
        return self.arm.J_p(q)

    def x2(self, q) -> np.ndarray:
        """The secondary task variable: p_j(q) (2,) or (alpha(q),) (1,)."""
        q = self.arm.check_q(q)
        return self.sub_arm.p(q[:self.frame]) if self.frame else np.array([self.arm.alpha(q)])

    def J2(self, q) -> np.ndarray:
        """Its Jacobian, m_2 x n: (J_pj, 0) or (1, ..., 1)."""
        q = self.arm.check_q(q)
        if self.frame:
            return np.hstack([self.sub_arm.J_p(q[:self.frame]), np.zeros((2, self.n - self.frame))])
        return self.arm.J_alpha.reshape(1, -1)

    def task_velocities(self, q, p_d, pd_d, x2_d, k: float) -> tuple[np.ndarray, np.ndarray]:
        """xd_1 = pd_d + k (p_d - p(q)), xd_2 = k (x_2d - x_2(q))."""
        k = nonnegative(k, "k")
        xd1 = finite_vector(pd_d, 2, "pd_d") + k * (finite_vector(p_d, 2, "p_d") - self.x1(q))
        xd2 = k * (finite_vector(x2_d, self.m2, "x2_d") - self.x2(q))
        return xd1, xd2

    def command(self, q, p_d, pd_d, x2_d, k: float, damping: float = 0.0) -> TaskPriority:
        """The task-priority solution at q for the commanded task velocities."""
        xd1, xd2 = self.task_velocities(q, p_d, pd_d, x2_d, k)
        return task_priority(self.J1(q), self.J2(q), xd1, xd2, damping)


@lru_cache(maxsize=64)
def planar_tasks(n: int, lengths: tuple, secondary: str, frame: int | None = None) -> PlanarTasks:
    """The (cached) two planar tasks."""
    return PlanarTasks(n, lengths, secondary, frame)


@dataclass
class TaskPrioritySimulation:
    """Samples of a closed-loop run: t (m,), q (m, n), p_d (m, 2), e_1 = p_d - p(q) (m, 2), x_2 (m, m_2)."""

    t: np.ndarray
    q: np.ndarray
    p_d: np.ndarray
    e1: np.ndarray
    x2: np.ndarray


def simulate_task_priority(tasks: PlanarTasks, q0, p_d0, pd_d, x2_d, k: float, t_final: float,
                           damping: float = 0.0, n_samples: int = 101, rtol: float = 1e-10,
                           atol: float = 1e-12, max_evaluations: int = 20000) -> TaskPrioritySimulation:
    """Integrate qd = task-priority(q, t) (``scipy.integrate.solve_ivp``, DOP853: a third of RK45's evaluations at rtol 1e-10) from q(0) = q0 with the
    end-effector reference p_d(t) = p_d0 + pd_d t and a fixed secondary target x_2d, over [0, t_final].

    A run that needs more than ``max_evaluations`` evaluations of the law (a stiff passage near a
    singularity) raises ValueError, as does a singular J_1 on the way."""
    t_final = positive(t_final, "t_final")
    q0 = tasks.arm.check_q(q0)
    p_d0, pd_d = finite_vector(p_d0, 2, "p_d0"), finite_vector(pd_d, 2, "pd_d")
    x2_d = finite_vector(x2_d, tasks.m2, "x2_d")
    k = finite_number(k, "k")

    def reference(t: float) -> np.ndarray:
        return p_d0 + pd_d * t

    evaluations = [0]

    def rhs(t, q):
        evaluations[0] += 1
        if evaluations[0] > max_evaluations:
            raise ValueError(f"the closed loop needs more than {max_evaluations} evaluations by t = {t:.3f} s "
                             "(a stiff passage near a singularity)")
        if damping > 0:            # the damped law by two small solves, no SVD (it runs at every step)
            xd1, xd2 = tasks.task_velocities(q, reference(t), pd_d, x2_d, k)
            return qd_damped(tasks.J1(q), tasks.J2(q), xd1, xd2, damping)
        return tasks.command(q, reference(t), pd_d, x2_d, k).qd

    t_eval = np.linspace(0.0, t_final, n_samples)
    sol = solve_ivp(rhs, (0.0, t_final), q0, method="DOP853", t_eval=t_eval, rtol=rtol, atol=atol)
    if not sol.success:
        raise ValueError(f"the closed-loop integration failed: {sol.message}")
    q = sol.y.T
    p_d = np.array([reference(t) for t in sol.t])
    e1 = p_d - np.array([tasks.x1(qi) for qi in q])
    return TaskPrioritySimulation(sol.t, q, p_d, e1, np.array([tasks.x2(qi) for qi in q]))

