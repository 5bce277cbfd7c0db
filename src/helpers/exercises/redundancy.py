"""Family ex2: redundancy resolution of a planar nR arm by the projected gradient, with a moving target.

A 3R-5R arm with random link lengths sits at a configuration q inside random joint ranges; the
extra degrees of freedom keep the joints near mid-range (``JointRanges``: H(q) and grad H). The
primary task is either

- ``pointing``: the exam's task, the last link pointed at a moving target p_t (``control.pointing``:
  e_r = alpha_d - alpha, J_r, commands (9) and (10)); or
- ``position``: the end effector on the moving target (``control.position_task``: e = p_t - p,
  J_p, commands (9p) and (10p)).

Asked: p(q), grad H(q), the task Jacobian, the task error, the command without feedback (9) and with
feedback (10). Verified, independently of the library's lambdified kinematics: p and e by numpy
geometry (``ui.drawing.planar_joint_positions``), the task Jacobian by central differences of that
geometry, the error rates produced by both commands at t = 0 by finite differences along the
command, and a closed-loop ``solve_ivp`` run in which the error, re-measured from the geometry,
follows e(0) e^{-kt}. Rejected: the target within ``MIN_TARGET_DISTANCE`` of the end effector, a
task Jacobian with smallest singular value below ``MIN_SINGULAR_VALUE`` (at q or along the
closed-loop run), a wrapped pointing error within 0.1 rad of +-pi, a position target out of reach.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from helpers.control.joint_range import JointRanges
from helpers.control.pointing import PointingTask, qd_feedback, qd_projected_gradient, wrap_angle
from helpers.control.pointing_sim import linear_target, simulate_pointing
from helpers.control.position_sim import simulate_position
from helpers.control.position_task import PositionTask, qd_position_feedback, qd_position_projected_gradient
from helpers.exercises.variant import Variant, worded
from helpers.grading.answer import Check, number_answer, vector_answer
from helpers.grading.mistakes import with_mistakes
from helpers.robots.planar import planar_arm
from helpers.statements import redundancy as words
from helpers.ui.drawing import planar_joint_positions

#: Below this distance [m] between target and end effector a draw is rejected (alpha_d ill-conditioned).
MIN_TARGET_DISTANCE = 0.3
#: Below this smallest singular value of the task Jacobian a draw is rejected (near a singularity).
MIN_SINGULAR_VALUE = 0.2
#: Along the closed-loop run the same bounds, relaxed by this factor.
RUN_RELAXATION = 0.5
#: A position target must stay within this fraction of the reach sum(l_i).
MAX_REACH_FRACTION = 0.85
#: Closed-loop check: max |e(t) - e(0) e^{-kt}| <= RUN_TOL * max(1, |e(0)|).
RUN_TOL = 1e-6
#: Finite-difference checks: step and bound.
FD_STEP, FD_TOL = 1e-6, 1e-6
N_SAMPLES = 61


@dataclass(frozen=True)
class Params:
    """Statement data, SI units (angles in rad)."""

    n: int
    lengths: tuple[float, ...]
    q_min: tuple[float, ...]
    q_max: tuple[float, ...]
    q: tuple[float, ...]
    task: str                      # "pointing" or "position"
    p_t: tuple[float, float]
    pd_t: tuple[float, float]
    k: float
    beta: float
    wrap: bool = True              # pointing error taken in (-pi, pi] (False: atan2(...) - sum q, as the exam)

    @property
    def ranges(self) -> JointRanges:
        return JointRanges(self.q_min, self.q_max)

    @property
    def t_final(self) -> float:
        """Closed-loop horizon: two time constants 2/k, within [1, 2] s (short: the check holds at every t)."""
        return float(np.clip(2.0 / self.k, 1.0, 2.0))


@dataclass
class Solution:
    p: np.ndarray
    H: float
    grad_H: np.ndarray
    J: np.ndarray                  # J_r (n,) or J_p (2, n)
    e: float | np.ndarray          # e_r or p_t - p
    qd_H: np.ndarray               # (9) / (9p)
    qd: np.ndarray                 # (10) / (10p)
    alpha: float | None = None     # pointing only
    alpha_d: float | None = None
    J_alpha_d: np.ndarray | None = None


# ---------------------------------------------------------------------------------------------------
# Library objects, built once per arm
# ---------------------------------------------------------------------------------------------------
@lru_cache(maxsize=64)
def _task(n: int, lengths: tuple, kind: str):
    arm = planar_arm(n, lengths)
    return PointingTask(arm) if kind == "pointing" else PositionTask(arm)


def task_of(params: Params):
    return _task(params.n, params.lengths, params.task)


def _error(task, params: Params, q, p_t) -> float | np.ndarray:
    if params.task == "pointing":
        return task.error(q, p_t, params.wrap)
    return task.error(q, p_t)


def _jacobian(task, params: Params, q, p_t) -> np.ndarray:
    return task.J_r(q, p_t) if params.task == "pointing" else task.J(q)


def _commands(task, params: Params, q, p_t, pd_t, e=None):
    """(qd_H, qd): the commands without and with feedback at (q, p_t, pd_t)."""
    ranges = params.ranges
    if params.task == "pointing":
        qd_H = qd_projected_gradient(task, ranges, q, p_t, pd_t, params.beta)
        qd = qd_feedback(task, ranges, q, p_t, pd_t, params.k, params.beta, e_r=e, wrap=params.wrap)
    else:
        qd_H = qd_position_projected_gradient(task, ranges, q, p_t, pd_t, params.beta)
        qd = qd_position_feedback(task, ranges, q, p_t, pd_t, params.k, params.beta, e=e)
    return qd_H, qd


def sigma_min(J) -> float:
    """The smallest singular value of the task Jacobian (|J_r| for a row)."""
    return float(np.linalg.svd(np.atleast_2d(J), compute_uv=False)[-1])


@lru_cache(maxsize=8)
def closed_loop(params: Params):
    """The closed-loop run of (10)/(10p) from q with the target p_t + pd_t t (cached: reject and verify share it)."""
    task = task_of(params)
    p_t, pd_t = linear_target(params.p_t, params.pd_t)
    if params.task == "pointing":
        return simulate_pointing(task, params.ranges, params.q, p_t, pd_t, params.k, params.beta, params.t_final,
                                 wrap=params.wrap, n_samples=N_SAMPLES, min_distance=MIN_TARGET_DISTANCE * RUN_RELAXATION)
    return simulate_position(task, params.ranges, params.q, p_t, pd_t, params.k, params.beta, params.t_final,
                             n_samples=N_SAMPLES)


# ---------------------------------------------------------------------------------------------------
# Independent geometry (numpy only)
# ---------------------------------------------------------------------------------------------------
def geometry_p(params: Params, q) -> np.ndarray:
    """p(q) = sum_i l_i (cos, sin)(q_1 + ... + q_i), by ``ui.drawing``'s numpy forward kinematics."""
    return planar_joint_positions(q, params.lengths)[-1]


def geometry_error(params: Params, q, p_t) -> float | np.ndarray:
    """The task error from geometry alone: atan2 of the line of sight minus sum q, or p_t - p."""
    p_t = np.asarray(p_t, dtype=float)
    delta = p_t - geometry_p(params, q)
    if params.task == "position":
        return delta
    e = np.arctan2(delta[1], delta[0]) - np.sum(q)
    return float(wrap_angle(e)) if params.wrap else float(e)


def geometry_jacobian(params: Params, q, p_t) -> np.ndarray:
    """The task Jacobian by central differences of the geometric error: J_r = de_r/dq, or J_p = -de/dq."""
    sign = 1.0 if params.task == "pointing" else -1.0
    q = np.asarray(q, dtype=float)
    columns = []
    for i in range(q.size):
        h = np.zeros(q.size)
        h[i] = FD_STEP
        columns.append(sign * _difference(params, geometry_error(params, q + h, p_t), geometry_error(params, q - h, p_t)) / (2 * FD_STEP))
    return np.stack(columns, axis=-1)


def _difference(params: Params, a, b):
    """a - b for errors; for pointing errors taken mod 2 pi into (-pi, pi] (a finite difference never jumps a branch)."""
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    return wrap_angle(d) if params.task == "pointing" else d


# ---------------------------------------------------------------------------------------------------
# The family
# ---------------------------------------------------------------------------------------------------
KEY = "ex2"
TITLE = "Redundancy resolution of a planar arm with a moving target"


def draw(rng: np.random.Generator) -> Params:
    n = int(rng.integers(3, 6))
    lengths = tuple(float(x) / 10 for x in rng.integers(5, 16, n))
    step = np.pi / 12                                 # ranges and q on a 15 degree grid
    mid = rng.integers(-6, 7, n)
    half = rng.choice([2, 3, 4, 6], n)
    q_min, q_max = (mid - half) * step, (mid + half) * step
    q = tuple(float(step * rng.integers(lo, hi + 1)) for lo, hi in zip(mid - half, mid + half))
    task = str(rng.choice(["pointing", "position"]))
    p = planar_joint_positions(q, lengths)[-1]
    phi = rng.uniform(-np.pi, np.pi)
    if task == "pointing":
        r = rng.uniform(1.0, 2.5)
        pd_t = tuple(float(x) / 10 for x in rng.integers(-10, 11, 2))
    else:
        r = rng.uniform(0.3, 1.0)
        pd_t = tuple(float(x) / 10 for x in rng.integers(-3, 4, 2))
    p_t = tuple(round(float(x), 1) + 0.0 for x in p + r * np.array([np.cos(phi), np.sin(phi)]))
    k = float(rng.integers(2, 21)) / 10
    beta = float(rng.integers(1, 21))
    return Params(n, lengths, tuple(map(float, q_min)), tuple(map(float, q_max)), q, task, p_t, pd_t, k, beta)


def reject(params: Params) -> str | None:
    if params.task not in ("pointing", "position"):
        return f"unknown task {params.task!r}"
    if not (params.k > 0 and params.beta >= 0):
        return f"gains need k > 0 and beta >= 0, got k = {params.k}, beta = {params.beta}"
    if params.task == "pointing" and not np.any(params.pd_t):
        return "a pointing target at rest"
    q, p_t = np.array(params.q), np.array(params.p_t)
    if np.any(q < np.array(params.q_min) - 1e-12) or np.any(q > np.array(params.q_max) + 1e-12):
        return "q outside its joint ranges"
    distance = float(np.hypot(*(p_t - geometry_p(params, q))))
    if distance < MIN_TARGET_DISTANCE:
        return f"the target is {distance:.2f} m from the end effector (< {MIN_TARGET_DISTANCE} m)"
    pd_t, p_0 = np.array(params.pd_t), geometry_p(params, q)
    speed2 = float(pd_t @ pd_t)
    t_closest = float(np.clip((p_0 - p_t) @ pd_t / speed2, 0.0, params.t_final)) if speed2 > 0 else 0.0
    passing = float(np.hypot(*(p_t + pd_t * t_closest - p_0)))
    if params.task == "pointing" and passing < 2 * MIN_TARGET_DISTANCE:
        return f"the target passes {passing:.2f} m from the initial end-effector position (< {2 * MIN_TARGET_DISTANCE} m)"
    reach = MAX_REACH_FRACTION * sum(params.lengths)
    if params.task == "position":
        ends = (p_t, p_t + np.array(params.pd_t) * params.t_final)
        if max(np.hypot(*x) for x in ends) > reach:
            return f"the target leaves {MAX_REACH_FRACTION:.0%} of the reach"
    # Cheap checks on numpy geometry first: the sympy-derived task is built only for a draw that passes them.
    J = geometry_jacobian(params, q, p_t)
    if sigma_min(J) < MIN_SINGULAR_VALUE:
        return f"near a singularity: smallest singular value of the task Jacobian {sigma_min(J):.3f}"
    if params.task == "pointing" and params.wrap and abs(geometry_error(params, q, p_t)) > np.pi - 0.1:
        return "the pointing error is within 0.1 rad of +-pi (its wrapped value is ambiguous)"
    task = task_of(params)
    try:
        run = closed_loop(params)
    except ValueError as err:
        return f"the closed loop fails: {err}"
    worst = min(sigma_min(_jacobian(task, params, qi, pi)) for qi, pi in zip(run.q, run.p_t))
    if worst < RUN_RELAXATION * MIN_SINGULAR_VALUE:
        return f"the closed loop passes near a singularity (smallest singular value {worst:.3f})"
    if params.task == "position" and max(np.hypot(*x) for x in run.p_t) > reach:
        return "the target leaves the reach during the run"
    return None


def solve(params: Params) -> Solution:
    task, ranges = task_of(params), params.ranges
    q, p_t, pd_t = np.array(params.q), np.array(params.p_t), np.array(params.pd_t)
    arm = task.arm
    e = _error(task, params, q, p_t)
    qd_H, qd = _commands(task, params, q, p_t, pd_t)
    sol = Solution(arm.p(q), ranges.H(q), ranges.grad_H(q), _jacobian(task, params, q, p_t), e, qd_H, qd)
    if params.task == "pointing":
        sol.alpha, sol.alpha_d, sol.J_alpha_d = arm.alpha(q), task.alpha_d(q, p_t), task.J_alpha_d(q, p_t)
    return sol


def verify(params: Params, solution: Solution) -> list[Check]:
    q, p_t, pd_t = np.array(params.q), np.array(params.p_t), np.array(params.pd_t)
    checks = []
    # p and e from numpy geometry.
    gap = max(np.max(np.abs(solution.p - geometry_p(params, q))),
              np.max(np.abs(_difference(params, solution.e, geometry_error(params, q, p_t)))))
    checks.append(Check("p and e vs numpy geometry", bool(gap <= 1e-12), f"max difference {gap:.1e} (bound 1e-12)", float(gap), 1e-12))
    # The task Jacobian by central differences of the geometric error: J_r = de_r/dq, J_p = -de/dq.
    J_fd = geometry_jacobian(params, q, p_t)
    gap = float(np.max(np.abs(J_fd - solution.J)))
    checks.append(Check("task Jacobian vs central differences", gap <= FD_TOL,
                        f"max |J - J_fd| = {gap:.1e} (bound {FD_TOL:.0e})", gap, FD_TOL))
    # The error rates of both commands at t = 0: e_dot = 0 without feedback, -k e with it.
    rates = []
    for qd, expected in ((solution.qd_H, 0.0 * np.asarray(solution.e)), (solution.qd, -params.k * np.asarray(solution.e))):
        e_plus = geometry_error(params, q + FD_STEP * qd, p_t + FD_STEP * pd_t)
        e_minus = geometry_error(params, q - FD_STEP * qd, p_t - FD_STEP * pd_t)
        rates.append(float(np.max(np.abs(_difference(params, e_plus, e_minus) / (2 * FD_STEP) - expected))))
    gap = max(rates)
    checks.append(Check("e_dot(0) = 0 under (9), -k e(0) under (10) (finite differences)", gap <= FD_TOL,
                        f"max deviation {gap:.1e} (bound {FD_TOL:.0e})", gap, FD_TOL))
    # The closed loop: e(t) re-measured from geometry follows e(0) e^{-kt}.
    run = closed_loop(params)
    measured = np.array([geometry_error(params, qi, pi) for qi, pi in zip(run.q, run.p_t)])
    if params.task == "pointing":
        measured = solution.e + np.concatenate([[0.0], np.cumsum(_difference(params, measured[1:], measured[:-1]))])
    e0 = np.asarray(solution.e, dtype=float)
    expected = e0[None, ...] * np.exp(-params.k * run.t).reshape(-1, *([1] * e0.ndim))
    gap = float(np.max(np.abs(measured.reshape(expected.shape) - expected)))
    bound = RUN_TOL * max(1.0, float(np.max(np.abs(e0))))
    checks.append(Check("closed loop: e(t) = e(0) exp(-k t)", gap <= bound,
                        f"solve_ivp over {params.t_final:.2f} s ({run.t.size} samples): max |e(t) - e(0) e^(-kt)| "
                        f"= {gap:.1e} (bound {bound:.0e})", gap, bound))
    return checks


# ---------------------------------------------------------------------------------------------------
# Answers and data (the words: helpers.statements.redundancy)
# ---------------------------------------------------------------------------------------------------
def data(params: Params, solution: Solution) -> dict:
    d = {
        "n": params.n,
        "link_lengths": [round(x, 12) for x in params.lengths],
        "q": [round(x, 12) for x in params.q],
        "q_min": [round(x, 12) for x in params.q_min],
        "q_max": [round(x, 12) for x in params.q_max],
        "task": params.task,
        "p_t": [round(x, 12) for x in params.p_t],
        "pd_t": [round(x, 12) for x in params.pd_t],
        "k": round(params.k, 12),
        "beta": round(params.beta, 12),
    }
    if params.task == "pointing":
        d["error_wrapped"] = params.wrap
    d["figure_alt"] = words.figure_alt(params)
    return d


def _answers(params: Params, solution: Solution) -> list:
    pointing = params.task == "pointing"
    J_label = r"\boldsymbol J_r(\boldsymbol q)" if pointing else r"\boldsymbol J_p(\boldsymbol q)"
    wrong = mistakes(params, solution)
    return [
        vector_answer("p", r"\boldsymbol p(\boldsymbol q)", solution.p, "m"),
        vector_answer("grad_H", r"\nabla H(\boldsymbol q)", solution.grad_H, "1/rad"),
        with_mistakes(vector_answer("J", J_label, solution.J, "" if pointing else "m", matrix=not pointing,
                                    note="" if pointing else "row by row: (J_11, ..., J_1n; J_21, ..., J_2n)"),
                      *wrong["J"]),
        with_mistakes(number_answer("e_r", r"e_r = \alpha_d - \alpha", solution.e, "rad") if pointing
                      else vector_answer("e", r"\boldsymbol e = \boldsymbol p_t - \boldsymbol p", solution.e, "m"),
                      *wrong["e"]),
        with_mistakes(vector_answer("qd_H", r"\dot{\boldsymbol q}_H", solution.qd_H, "rad/s",
                                    note="the command without feedback"), *wrong["qd_H"]),
        with_mistakes(vector_answer("qd", r"\dot{\boldsymbol q}", solution.qd, "rad/s",
                                    note="the command with feedback gain k"), *wrong["qd"]),
    ]


def variant(seed: int, params: Params, solution: Solution, checks) -> Variant:
    return worded(KEY, seed, words, params, solution, checks, data(params, solution), _answers(params, solution))


# ---------------------------------------------------------------------------------------------------
# Typical mistakes: the library's commands with one ingredient wrong
# ---------------------------------------------------------------------------------------------------
def mistakes(params: Params, s: Solution) -> dict[str, list[tuple]]:
    """The typical wrong answers of each asked quantity, each the library's formula with one
    ingredient wrong, as ``(name, message, value)`` for ``with_mistakes``:

    - J: the transpose J_p^T typed (column by column) for J_p (position); J_alpha_d J_p, without
      - J_alpha (pointing);
    - e: alpha - alpha_d, or p - p_t (the sign of the error); the unwrapped e_r when the statement
      wraps it into (-pi, pi];
    - qd_H: qd (the command with feedback); the task term alone, without the null-space term (beta = 0);
    - qd: qd_H (no feedback); the feedforward J_alpha_d pd_t (pd_t) with its sign flipped (the printed
      solution's own error in June 2024); the feedback with -e for e.
    """
    task, pointing = task_of(params), params.task == "pointing"
    q, p_t, pd_t = np.array(params.q), np.array(params.p_t), np.array(params.pd_t)
    e_name = "e_r = α_d − α" if pointing else "e = p_t − p"
    out: dict[str, list[tuple]] = {"J": [], "e": [], "qd_H": [], "qd": []}
    if pointing:
        out["J"].append(("J_alpha_missing", "this is J_αd J_p: the task row is J_r = J_αd J_p − J_α, "
                         "with J_α = (1, ..., 1) from α = q_1 + ... + q_n",
                         task.J_alpha_d(q, p_t) @ task.arm.J_p(q)))
        out["e"].append(("sign_e", "this is α − α_d: the error is e_r = α_d − α", -s.e))
        if params.wrap:
            out["e"].append(("unwrapped", "this is atan2(...) − Σ q_i not taken into (−π, π]: "
                             "add or subtract 2π", task.error(q, p_t, wrap=False)))
    else:
        out["J"].append(("J_transposed", "this is J_p typed column by column (J_p^T): give it row by row, "
                         "(∂p_x/∂q_1, ..., ∂p_x/∂q_n; ∂p_y/∂q_1, ...)", s.J.T))
        out["e"].append(("sign_e", "this is p − p_t: the error is e = p_t − p", -s.e))
    feedforward = "J_αd ṗ_t" if pointing else "ṗ_t"
    out["qd_H"] += [
        ("qd_with_feedback", f"this is the command with feedback k {e_name.split(' = ')[0]}: q̇_H has no error feedback",
         s.qd),
        ("no_null_space", "this is the task term alone: add the null-space term −(I − J^# J) β ∇H",
         _commands(task, replace(params, beta=0.0), q, p_t, pd_t)[0]),
    ]
    out["qd"] += [
        ("qd_H", "this is q̇_H, the command without error feedback: add J^# k e", s.qd_H),
        ("sign_feedforward", f"the sign of the feedforward {feedforward} is flipped (the printed solution of June 2024 "
         "made this error)", _commands(task, params, q, p_t, -pd_t, e=s.e)[1]),
        ("sign_e_feedback", f"the feedback uses −e for e ({e_name}): with it the error grows instead of "
         "decaying as ė = −k e",
         _commands(task, params, q, p_t, pd_t, e=-s.e)[1]),
    ]
    return out


# ---------------------------------------------------------------------------------------------------
# The exam's own case
# ---------------------------------------------------------------------------------------------------
def june2024_params() -> Params:
    """The exam's second case (``helpers.exams.june2024.ex2``): the 4R unit arm, its ranges, q0, p_t = (0, 2.5),
    pd_t = (-1, -1), k = 0.2, beta = 20, and the unwrapped error as printed."""
    from helpers.exams.june2024 import ex2

    ranges = ex2.EXAM_RANGES
    return Params(4, (1.0, 1.0, 1.0, 1.0), tuple(ranges.q_min), tuple(ranges.q_max), tuple(map(float, ex2.Q0)),
                  "pointing", tuple(map(float, ex2.P_T_SECOND)), tuple(map(float, ex2.PD_T)), float(ex2.K),
                  float(ex2.BETA), wrap=False)
