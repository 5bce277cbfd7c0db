"""Family ex7: redundancy resolution of a planar nR arm with two tasks in order of priority.

A 3R-5R arm with random link lengths sits at a configuration q on a 15 degree grid. The primary task
is the end-effector position p(q), tracking a reference p_d + pd_d t; the secondary one is either
the position of an intermediate point (the origin of DH frame j: the wrist, frame 2, for a 3R; frame
n - 2 for a 4R or 5R) or the orientation alpha = q_1 + ... + q_n of the last link, towards a fixed
target x_2d. With the gain k the commanded task velocities are xd_1 = pd_d + k (p_d - p),
xd_2 = k (x_2d - x_2), and the joint velocity is the task-priority solution of
``helpers.control.task_priority``:

    qd = J_1^# xd_1 + (J_2 P_1)^# (xd_2 - J_2 J_1^# xd_1),        P_1 = I - J_1^# J_1.

Asked: J_1 and J_2 (matrices), xd_1 and xd_2, qd, the secondary residual r_2 = xd_2 - J_2 qd and its
Euclidean norm, the rank of J_2 P_1 and whether q is an algorithmic singularity. About a fifth of
the draws are put on one on purpose (orientation: q_2 = ... = q_{n-1} = 0, the chain to the wrist
stretched; point of frame n - 2: q_n = 0, the last two links aligned); a 3R with the wrist as
secondary point has more secondary components (2) than null-space directions (1), so its residual is
not zero although it is regular.

Verified, independently of the library's lambdified kinematics and of its pseudoinverses: both
Jacobians by central differences of numpy geometry (``ui.drawing.planar_joint_positions``); the
primary task realized exactly, J_1 qd = xd_1 with J_1 and xd_1 from that geometry; qd and the
residual equal the least-squares minimum over the null space of J_1 (``numpy.linalg.lstsq`` on a
null-space basis from ``scipy.linalg.null_space``); the rank of J_2 P_1 and the singularity flag
against the rank of the stacked Jacobian (``numpy.linalg.matrix_rank``); a closed-loop ``solve_ivp``
run in which the primary error, re-measured from geometry, follows e_1(0) e^{-kt}.

Rejected: J_1 (or a point task's J_2) with smallest singular value below ``MIN_SINGULAR_VALUE``; a
reference that leaves ``MAX_REACH_FRACTION`` of the reach; a configuration within ``SINGULAR_MARGIN`` of an algorithmic singularity without being on one (the
yes/no answer would hang on rounding); a primary error below ``MIN_ERROR``; joint velocities above
``MAX_QD``; a closed loop that fails or comes near a singularity of J_1.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.linalg import null_space

from helpers.control import task_priority as tp
from helpers.exercises.variant import Variant, worded
from helpers.grading.answer import Check, number_answer, vector_answer
from helpers.grading.mistakes import with_mistakes
from helpers.statements import task_priority as words
from helpers.statements.task_priority import snap
from helpers.ui.drawing import planar_joint_positions

KEY = "ex7"
TITLE = "Redundancy resolution with task priority"
#: J_1 and a point task's J_2 need this smallest singular value at q (no kinematic singularity).
MIN_SINGULAR_VALUE = 0.2
#: Regular draws need the min(m_2, n - 2)-th singular value of J_2 P_1 above this.
SINGULAR_MARGIN = 0.05
#: Along the closed loop the smallest singular value of J_1 stays above this.
RUN_SINGULAR_VALUE = 0.1
#: The primary error |p_d - p| at q at least this [m].
MIN_ERROR = 0.05
#: The reference p_d(t) stays within this fraction of the reach sum(l_i) over the closed loop.
MAX_REACH_FRACTION = 0.85
#: No joint velocity of the answer above this [rad/s].
MAX_QD = 8.0
#: Probability that a draw is put on an algorithmic singularity.
P_SINGULAR = 0.3
#: The closed loop: horizon [s], samples, damping of the secondary term (the primary is exact anyway).
T_FINAL, N_SAMPLES, SIM_DAMPING, SIM_EVALUATIONS = 1.0, 51, 0.2, 3000
#: Bounds of the checks.
FD_STEP, FD_TOL, EXACT_TOL, RUN_TOL = 1e-6, 1e-7, 1e-7, 1e-6
STEP = np.pi / 12


@dataclass(frozen=True)
class Params:
    """Statement data, SI units (angles in rad)."""

    n: int
    lengths: tuple[float, ...]
    q: tuple[float, ...]
    secondary: str                 # "point" or "orientation"
    frame: int | None              # the point's DH frame (its origin), None for orientation
    p_d: tuple[float, float]       # the end-effector reference at this instant
    pd_d: tuple[float, float]      # its velocity
    x2_d: tuple[float, ...]        # the secondary target: a point (2,) or an angle (1,)
    k: float

    @property
    def tasks(self) -> tp.PlanarTasks:
        return tp.planar_tasks(self.n, self.lengths, self.secondary, self.frame)

    @property
    def m2(self) -> int:
        return 2 if self.secondary == "point" else 1


@dataclass
class Solution:
    p: np.ndarray
    x2: np.ndarray
    J1: np.ndarray
    J2: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    xd1: np.ndarray
    xd2: np.ndarray
    result: tp.TaskPriority
    # The closed loop that verify runs, as the worked solution's check describes it:
    t_final: float = T_FINAL           # its horizon [s]
    sim_damping: float = SIM_DAMPING   # the damping of its secondary term


def point_frame(n: int) -> int:
    """The secondary point's DH frame: the wrist (frame 2) of a 3R, frame n - 2 of a 4R or 5R."""
    return 2 if n == 3 else n - 2


# ---------------------------------------------------------------------------------------------------
# Independent geometry (numpy only)
# ---------------------------------------------------------------------------------------------------
def geometry_x(params: Params, q) -> tuple[np.ndarray, np.ndarray]:
    """p(q) and x_2(q) from the joint positions (numpy), alpha as the angle sum."""
    pts = planar_joint_positions(q, params.lengths)
    return pts[-1], (pts[params.frame] if params.secondary == "point" else np.array([np.sum(q)]))


def geometry_jacobians(params: Params, q) -> tuple[np.ndarray, np.ndarray]:
    """J_1 and J_2 by central differences of ``geometry_x``."""
    q = np.asarray(q, dtype=float)
    cols1, cols2 = [], []
    for h in FD_STEP * np.eye(q.size):
        (p_plus, x_plus), (p_minus, x_minus) = geometry_x(params, q + h), geometry_x(params, q - h)
        cols1.append((p_plus - p_minus) / (2 * FD_STEP))
        cols2.append((x_plus - x_minus) / (2 * FD_STEP))
    return np.stack(cols1, axis=1), np.stack(cols2, axis=1)


def _sigma_min(J) -> float:
    return float(np.linalg.svd(np.atleast_2d(J), compute_uv=False)[-1])


@lru_cache(maxsize=8)
def closed_loop(params: Params) -> tp.TaskPrioritySimulation:
    """The closed-loop run from q (cached: reject and verify share it)."""
    return tp.simulate_task_priority(params.tasks, params.q, params.p_d, params.pd_d, params.x2_d, params.k, T_FINAL,
                                     damping=SIM_DAMPING, n_samples=N_SAMPLES,
                                     max_evaluations=SIM_EVALUATIONS)


def decade(x: float) -> float:
    """The power of ten at or above x >= 0 (0 for 0): how a check's discrepancy is stored. The measured value
    is rounding noise whose last bits vary between runs (numpy's vectorized cos, the lambdified term order),
    and the same seed must give the same bytes; the decade is stable, and still an upper bound."""
    return 0.0 if x <= 0 else float(10.0 ** np.ceil(np.log10(x) - 1e-9))


# ---------------------------------------------------------------------------------------------------
# The family
# ---------------------------------------------------------------------------------------------------
def draw(rng: np.random.Generator) -> Params:
    n = int(rng.integers(3, 6))
    lengths = tuple(float(x) / 10 for x in rng.integers(5, 16, n))
    secondary = str(rng.choice(["point", "orientation"]))
    frame = point_frame(n) if secondary == "point" else None
    steps = np.concatenate([[rng.integers(-6, 7)], rng.choice([-1, 1], n - 1) * rng.integers(1, 9, n - 1)])
    can_be_singular = secondary == "orientation" or n >= 4
    if can_be_singular and rng.random() < P_SINGULAR:
        if secondary == "orientation":
            steps[1:n - 1] = 0           # q_2 = ... = q_{n-1} = 0: the chain to the wrist stretched
        else:
            steps[n - 1] = 0             # q_n = 0: the two links after the point aligned
    q = tuple(float(STEP * s) + 0.0 for s in steps)
    p, x2 = geometry_x(Params(n, lengths, q, secondary, frame, (0, 0), (0, 0), (0,), 1.0), q)
    offset = rng.uniform(0.1, 0.4) * np.array([np.cos(phi := rng.uniform(-np.pi, np.pi)), np.sin(phi)])
    p_d = tuple(round(float(x), 1) + 0.0 for x in p + offset)
    pd_d = tuple(float(x) / 10 + 0.0 for x in rng.integers(-3, 4, 2))
    if secondary == "point":
        offset = rng.uniform(0.1, 0.4) * np.array([np.cos(phi := rng.uniform(-np.pi, np.pi)), np.sin(phi)])
        x2_d = tuple(round(float(x), 1) + 0.0 for x in x2 + offset)
    else:
        x2_d = (float(x2[0] + STEP * rng.choice([-1, 1]) * rng.integers(1, 5)),)
    k = float(rng.integers(1, 6))
    return Params(n, lengths, q, secondary, frame, p_d, pd_d, x2_d, k)


def reject(params: Params) -> str | None:
    if params.secondary not in tp.SECONDARY:
        return f"unknown secondary task {params.secondary!r}"
    if not params.k > 0:
        return f"the gain needs k > 0, got {params.k}"
    q = np.array(params.q)
    p, _ = geometry_x(params, q)
    error = float(np.hypot(*(np.array(params.p_d) - p)))
    if error < MIN_ERROR:
        return f"the primary error is {error:.3f} m (< {MIN_ERROR} m)"
    reach = MAX_REACH_FRACTION * sum(params.lengths)
    ends = (np.array(params.p_d), np.array(params.p_d) + T_FINAL * np.array(params.pd_d))
    if max(np.hypot(*x) for x in ends) > reach:
        return f"the reference leaves {MAX_REACH_FRACTION:.0%} of the reach"
    J1, J2 = geometry_jacobians(params, q)
    if _sigma_min(J1) < MIN_SINGULAR_VALUE:
        return f"near a singularity of the primary task: smallest singular value of J1 {_sigma_min(J1):.3f}"
    if params.secondary == "point" and _sigma_min(J2) < MIN_SINGULAR_VALUE:
        return f"near a singularity of the secondary task: smallest singular value of J2 {_sigma_min(J2):.3f}"
    margin = tp.algorithmic_singularity_margin(J1, J2)
    if tp.ALGORITHMIC_TOL < margin < SINGULAR_MARGIN:
        return f"near an algorithmic singularity without being on one (sigma = {margin:.3f} of J2 P1)"
    solution = solve(params)
    if np.abs(solution.result.qd).max() > MAX_QD:
        return f"a joint velocity of {np.abs(solution.result.qd).max():.1f} rad/s (> {MAX_QD})"
    try:
        run = closed_loop(params)
    except ValueError as err:
        return f"the closed loop fails: {err}"
    worst = min(_sigma_min(params.tasks.J1(qi)) for qi in run.q)
    if worst < RUN_SINGULAR_VALUE:
        return f"the closed loop passes near a singularity of J1 (smallest singular value {worst:.3f})"
    return None


def solve(params: Params) -> Solution:
    tasks, q = params.tasks, np.array(params.q)
    p, x2, J1, J2 = tasks.x1(q), tasks.x2(q), tasks.J1(q), tasks.J2(q)
    xd1, xd2 = tasks.task_velocities(q, params.p_d, params.pd_d, params.x2_d, params.k)
    result = tp.task_priority(J1, J2, xd1, xd2)
    return Solution(p, x2, J1, J2, np.array(params.p_d) - p, np.array(params.x2_d) - x2, xd1, xd2, result)


def verify(params: Params, s: Solution) -> list[Check]:
    q = np.array(params.q)
    checks = []
    p, x2 = geometry_x(params, q)
    J1, J2 = geometry_jacobians(params, q)
    gap = float(max(np.abs(s.J1 - J1).max(), np.abs(s.J2 - J2).max()))
    checks.append(Check("J1 and J2 vs central differences of the geometry", bool(gap <= FD_TOL),
                        f"max |J - J_fd| <= {decade(gap):.0e} (bound {FD_TOL:.0e})", decade(gap), FD_TOL))
    # The primary task velocity from geometry, realized by qd.
    xd1 = np.array(params.pd_d) + params.k * (np.array(params.p_d) - p)
    xd2 = params.k * (np.array(params.x2_d) - x2)
    gap = float(max(np.abs(J1 @ s.result.qd - xd1).max(), np.abs(s.xd1 - xd1).max(), np.abs(s.xd2 - xd2).max()))
    checks.append(Check("primary task realized exactly: J1 qd = xd1", bool(gap <= EXACT_TOL),
                        f"max |J1 qd - xd1| (J1 and xd1 from geometry) <= {decade(gap):.0e} (bound {EXACT_TOL:.0e})",
                        decade(gap), EXACT_TOL))
    # The least-squares minimum of the secondary error over qd = qd_0 + N z, N a basis of null(J1).
    N = null_space(J1)
    qd0 = np.linalg.lstsq(J1, xd1, rcond=None)[0]
    A = J2 @ N                 # singular values <= 1e-6 (absolute) are zero, as in the library's RANK_TOL
    sigma_max = float(np.linalg.norm(A, 2))
    z = (np.linalg.lstsq(A, xd2 - J2 @ qd0, rcond=1e-6 / sigma_max)[0] if sigma_max > 1e-6
         else np.zeros(N.shape[1]))
    qd_ls = qd0 + N @ z
    r_ls = xd2 - J2 @ qd_ls
    gap = float(max(np.abs(qd_ls - s.result.qd).max(), abs(np.linalg.norm(r_ls) - s.result.residual_norm),
                    np.abs(r_ls - s.result.residual).max()))
    checks.append(Check("qd and r2 = the least-squares minimum over null(J1) (lstsq on scipy's null-space basis)",
                        bool(gap <= EXACT_TOL), f"max difference <= {decade(gap):.0e} (bound {EXACT_TOL:.0e}); "
                        f"min ||xd2 - J2 qd|| = {np.linalg.norm(r_ls):.6f}", decade(gap), EXACT_TOL))
    # Rank of J2 P1 = rank of the stacked Jacobian - rank J1 (another algorithm: matrix_rank).
    stacked = int(np.linalg.matrix_rank(np.vstack([J1, J2]), tol=1e-4))
    rank = stacked - int(np.linalg.matrix_rank(J1, tol=1e-4))
    singular = stacked < min(params.n, 2 + params.m2)
    agree = bool(rank == s.result.rank and singular == s.result.singular)
    checks.append(Check("rank of J2 P1 and algorithmic singularity vs the stacked Jacobian's rank", agree,
                        f"rank (J1; J2) = {stacked} of at most {min(params.n, 2 + params.m2)}, so rank J2 P1 = {rank}, "
                        f"{'singular' if singular else 'regular'}; the library: rank {s.result.rank}, "
                        f"{'singular' if s.result.singular else 'regular'}", float(not agree), 0.0))
    # The closed loop: the primary error, re-measured from geometry, follows e1(0) e^{-kt}.
    run = closed_loop(params)
    measured = run.p_d - np.array([geometry_x(params, qi)[0] for qi in run.q])
    expected = s.e1[None, :] * np.exp(-params.k * run.t)[:, None]
    gap = float(np.abs(measured - expected).max())
    checks.append(Check("closed loop: e1(t) = e1(0) exp(-k t)", bool(gap <= RUN_TOL),
                        f"solve_ivp over {T_FINAL:g} s ({run.t.size} samples, secondary term damped with "
                        f"lambda = {SIM_DAMPING:g}): max |e1(t) - e1(0) e^(-kt)| <= {decade(gap):.0e} (bound {RUN_TOL:.0e})",
                        decade(gap), RUN_TOL))
    return checks


# ---------------------------------------------------------------------------------------------------
# Answers and their typical mistakes (each computed by the library), and data
# (the words: helpers.statements.task_priority)
# ---------------------------------------------------------------------------------------------------
def _vector_or_number(name, label, value, unit, note="", scale=None):
    value = np.ravel(value)
    return (number_answer(name, label, value[0], unit, note=note, scale=scale) if value.size == 1
            else vector_answer(name, label, value, unit, note=note, scale=scale))


def answers_of(params: Params, s: Solution) -> list:
    n, point, r = params.n, params.secondary == "point", s.result
    unit2 = "m/s" if point else "rad/s"
    J1, J2, xd1, xd2 = s.J1, s.J2, s.xd1, s.xd2
    J1_ = with_mistakes(
        vector_answer("J1", r"\boldsymbol J_1(\boldsymbol q)", J1, "m", matrix=True,
                      note=f"2 x {n}, row by row"),
        ("J1_transposed", "This is J₁ᵀ, or J₁ typed column by column: J₁ has one row per component of p "
                          "(2 rows) and one column per joint; type it row by row.", J1.T.reshape(J1.shape)),
    )
    if point:
        sub = np.zeros_like(J1)
        sub[:, :params.frame] = J1[:, :params.frame]
        J2_ = with_mistakes(
            vector_answer("J2", r"\boldsymbol J_2(\boldsymbol q)", J2, "m", matrix=True, note=f"2 x {n}, row by row"),
            ("J2_transposed", "This is J₂ᵀ, or J₂ typed column by column: type it row by row.", J2.T.reshape(J2.shape)),
            ("J2_is_J1", f"This is J₁, the end effector's Jacobian. The point of frame {params.frame} is moved only by "
                         f"joints 1 to {params.frame}: the other columns of J₂ are zero.", J1),
            ("J2_partial_columns", f"The first {params.frame} columns of J₁ are not those of the point: each column i of "
                                   "J₂ is the derivative of the point's position, which depends on the links before it only.",
             sub),
        )
    else:
        last = np.zeros((1, n))
        last[0, -1] = 1.0
        J2_ = with_mistakes(
            vector_answer("J2", r"\boldsymbol J_2(\boldsymbol q)", J2, "", matrix=True, note=f"1 x {n}"),
            ("J2_last_joint", "α = q₁ + … + qₙ depends on every joint (the D-H angles are relative): J₂ = (1, …, 1), "
                              "not only the last joint's column.", last),
        )
    xd1_ = with_mistakes(
        vector_answer("xd1", r"\dot{\boldsymbol x}_1 = \dot{\boldsymbol p}_d + k\,(\boldsymbol p_d - \boldsymbol p)", xd1, "m/s"),
        ("xd1_sign_e", "The sign of the error is flipped: the feedback is + k (p_d − p), which drives p towards p_d.",
         np.array(params.pd_d) - params.k * s.e1),
        ("xd1_no_feedforward", "The feedforward ṗ_d is missing: the reference moves, so ẋ₁ = ṗ_d + k (p_d − p).",
         params.k * s.e1),
    )
    xd2_label = (r"\dot{\boldsymbol x}_2 = k\,(\boldsymbol x_{2d} - \boldsymbol x_2)" if point
                 else r"\dot x_2 = k\,(\alpha_d - \alpha)")
    xd2_ = with_mistakes(
        _vector_or_number("xd2", xd2_label, xd2, unit2),
        ("xd2_sign_e", "The sign of the error is flipped: ẋ₂ = k (x₂d − x₂) moves the secondary variable towards its target.",
         -xd2),
    )
    qd_ = with_mistakes(
        vector_answer("qd", r"\dot{\boldsymbol q}", r.qd, "rad/s", note="by the task-priority formula"),
        ("qd_stacked", "This is the pseudoinverse of the stacked Jacobian (J₁; J₂)# (ẋ₁; ẋ₂): the two tasks with the "
                       "same priority. With priority the primary task is realized exactly and the secondary one only "
                       "in the null space of J₁.", tp.qd_stacked(J1, J2, xd1, xd2)),
        ("qd_unprojected", "J₂# is used where (J₂P₁)# belongs: the secondary correction then leaves the null space of J₁ "
                           "and disturbs the primary task.", tp.qd_unprojected(J1, J2, xd1, xd2)),
        ("qd_uncorrected", "The correction − J₂J₁#ẋ₁ is missing: the secondary term must act on what the primary "
                           "solution J₁#ẋ₁ leaves undone, ẋ₂ − J₂J₁#ẋ₁.", tp.qd_uncorrected(J1, J2, xd1, xd2)),
        ("qd_primary_only", "This is J₁#ẋ₁, the primary task alone: the secondary term (J₂P₁)#(ẋ₂ − J₂J₁#ẋ₁) is missing.",
         r.qd_1),
        ("qd_sign_e", "This q̇ uses ẋ₁ with the sign of the error flipped (ṗ_d − k (p_d − p)).",
         tp.task_priority(J1, J2, np.array(params.pd_d) - params.k * s.e1, xd2).qd),
    )
    residual_label = (r"\boldsymbol r_2 = \dot{\boldsymbol x}_2 - \boldsymbol J_2\dot{\boldsymbol q}" if point
                      else r"r_2 = \dot x_2 - \boldsymbol J_2\dot{\boldsymbol q}")
    r2 = snap(r.residual)
    # r2 = xd2 - J2 qd is 0 when the secondary task is met: 0 at the size of what it is computed from
    xd2_size = float(np.max(np.abs(np.ravel(xd2))))
    r2_ = with_mistakes(
        _vector_or_number("r2", residual_label, r2, unit2, scale=xd2_size),
        ("r2_sign", "The sign is flipped: the residual is ẋ₂ − J₂q̇, what the secondary task asks minus what it gets.",
         -r2),
        ("r2_primary_only", "This is the secondary error of J₁#ẋ₁ alone, ẋ₂ − J₂J₁#ẋ₁: the null-space term "
                            "(J₂P₁)#(…) reduces it.", snap(xd2 - J2 @ r.qd_1)),
        ("r2_stacked", "This is the residual of the stacked pseudoinverse (no priority).",
         snap(xd2 - J2 @ tp.qd_stacked(J1, J2, xd1, xd2))),
    )
    norm = float(np.linalg.norm(r2))
    norm_ = with_mistakes(
        number_answer("r2_norm", r"\|\boldsymbol r_2\|_2", norm, unit2, note="the Euclidean norm", scale=xd2_size),
        ("r2_norm_squared", "This is ‖r₂‖², the squared norm: take its square root.", norm**2),
        ("r2_norm_primary_only", "This is the norm of ẋ₂ − J₂J₁#ẋ₁, the secondary error before the null-space term.",
         float(np.linalg.norm(xd2 - J2 @ r.qd_1))),
    )
    rank_ = with_mistakes(
        number_answer("rank_J2P1", r"\operatorname{rank}(\boldsymbol J_2\boldsymbol P_1)", r.rank),
        ("rank_P1", f"This is n − 2 = {n - 2}, the rank of P₁ (the dimension of the null space of J₁), not the rank of J₂P₁.",
         float(n - 2)),
        ("rank_J2", f"This is the rank of J₂ ({params.m2}); projected on the null space of J₁ it can lose rank.",
         float(params.m2)),
    )
    if r.singular:
        wrong_flag = ("singular_missed", f"J₁ and J₂ have full rank, but J₂P₁ has rank {r.rank}, below "
                                         f"min(m₂, n − 2) = {r.full_rank}: the secondary task loses a direction inside the "
                                         "null space of J₁, an algorithmic singularity.", 0.0)
    else:
        wrong_flag = ("singular_wrong", f"J₂P₁ has its full rank min(m₂, n − 2) = {r.full_rank} here, so q is not an "
                                        "algorithmic singularity"
                      + (" (a non-zero residual alone, with more secondary components than null-space directions, is not one)."
                         if norm > 0 else "."), 1.0)
    singular_ = with_mistakes(
        number_answer("singular", r"\text{algorithmic singularity (1 yes, 0 no)}", float(r.singular),
                      note="1 if q is an algorithmic singularity, 0 if not"),
        wrong_flag,
    )
    return [_rounded(a) for a in (J1_, J2_, xd1_, xd2_, qd_, r2_, norm_, rank_, singular_)]


def _rounded(answer):
    """Values and mistakes to 10 decimals: the lambdified kinematics may differ in the last bit between
    processes (sympy's term order follows string hashing), and 12 decimals would show it in rare cases."""
    def r(x):
        return tuple(round(v, 10) + 0.0 for v in x) if isinstance(x, tuple) else round(x, 10) + 0.0
    return dataclasses.replace(answer, value=r(answer.value),
                               mistakes=tuple(dataclasses.replace(m, value=r(m.value)) for m in answer.mistakes))


def data(params: Params, s: Solution) -> dict:
    return {
        "n": params.n,
        "link_lengths": [round(x, 12) for x in params.lengths],
        "q": [round(x, 12) for x in params.q],
        "primary": "end-effector position p(q) in the base frame",
        "secondary": params.secondary,
        "secondary_frame": params.frame,
        "p_d": list(params.p_d),
        "pd_d": list(params.pd_d),
        "x2_d": [round(x, 12) for x in params.x2_d],
        "k": params.k,
        "pseudoinverse": f"Moore-Penrose; singular values <= {tp.RANK_TOL:g} taken as zero",
        "algorithmic_singularity_tol": tp.ALGORITHMIC_TOL,
        "residual_norm": "Euclidean",
        "figure_alt": words.figure_alt(params),
    }


def variant(seed: int, params: Params, s: Solution, checks) -> Variant:
    return worded(KEY, seed, words, params, s, checks, data(params, s), answers_of(params, s))
