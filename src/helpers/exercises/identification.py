"""Family ex13: identification of the dynamic coefficients of a 1- or 2-joint robot from samples.

A draw is a robot of ``estimation.identification.KINDS`` (a pendulum, a planar 2R in a horizontal or
a vertical plane), with or without viscous friction, whose model is written in the regressor form
Y(q, qd, qdd) a = tau of that module (eq. (1) there; gravity g0 along -y0, q1 measured from x0, q2
relative to link 1). The statement prints Y column by column (from ``Y_display``) with the meaning of
each coefficient a_j, and two small tables of samples (q, qd, qdd, tau):

* A: N instants of a sine per joint, q_i(t) = B_i + A_i sin(w_i t), which excite every coefficient;
* B: a few instants of a trajectory chosen to fail excitation (``FAILURES``): a joint at rest (at
  q2 = 0, the arm stretched, or at a generic angle), or both joints (the pendulum's one) at constant
  velocity;

each noise-free or with a stated Gaussian noise of standard deviation sigma on the torques. The
printed samples are the data: q, qd, qdd are rounded to ``DIGITS`` decimals first, the torques are
Pinocchio's RNEA (plus F_v qd, plus the noise) **at the rounded states**, then rounded too; every
answer is computed from the printed numbers.

Asked (4 significant digits): the size and the rank of the stacked regressor of A, the least-squares
estimate ahat = Ybar^# taubar (order a1 ... ap), the 2-norm condition number s_max / s_min, the torque
Y(x*) ahat that the identified model predicts at a given state x*; for B the rank and the
minimum-norm estimate. Which coefficients (or which combination) B cannot identify is named in the
solution (``excitation``'s null directions and reasons).

Verified: Y a against Pinocchio's RNEA (random states and every printed state); the ranks against
numpy's SVD, ``matrix_rank`` and a pivoted QR (``check_rank``), with a clear gap; kappa against
``numpy.linalg.cond``; both estimates against ``numpy.linalg.lstsq``; ahat against the true
coefficients within the bound that the printed data allow,

    |ahat - a|_2 <= (sqrt(N n) 10^-DIGITS / 2 + sigma (sqrt(N n) + 5)) / s_min,

(the torques' rounding, plus a 5-sigma concentration bound of the noise's norm); the prediction
against Pinocchio at x* within |Y(x*)|_2 times that bound; each reported null direction v of B
(Ybar_B v = 0) and ahat_B against the projection of the true a on the identifiable subspace, with the
same bound over the smallest kept singular value; the library's noise-free recovery along A.

Rejected: samples of A that excite poorly (kappa > ``KAPPA_MAX``), a noise that drowns a coefficient
(its standard deviation over |a_j| above ``NOISE_STD_MAX``), a B whose rank is ambiguous (a kept
singular value under ``GAP_MIN`` of the largest) or whose lost directions come from the samples
(too few, repeated) rather than from the motion law.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from helpers.estimation import identification as idn
from helpers.exercises.variant import Variant, worded
from helpers.statements import identification as words
from helpers.statements.identification import DIGITS, displayed_Y, law_text, units
from helpers.statements.wording import plain_text
from helpers.grading.answer import Check, number_answer, vector_answer
from helpers.grading.mistakes import with_mistakes

KEY = "ex13"
TITLE = "Identification of the dynamic coefficients"
G0 = 9.81
KAPPA_MAX = 150.0               # kappa(Ybar_A) above this: the samples excite poorly
NOISE_STD_MAX = 0.1             # a coefficient's standard deviation over |a_j| above this: drowned in noise
GAP_MIN = 1e-3                  # B's smallest kept singular value over max(s_1, 1) below this: ambiguous rank
NOISES = (0.0, 0.0, 0.01, 0.02)  # sigma [N m], drawn uniformly
CONCENTRATION = 5.0             # |w|_2 <= sigma (sqrt(k) + 5) but with probability e^(-12.5)
MODEL_BOUND = 1e-9              # Y a vs Pinocchio, relative to max(1, |tau|)
NUMERIC_BOUND = 1e-9            # the library's numbers vs numpy's, relative
NULL_BOUND = 1e-12              # |Ybar v| / (|Ybar| |v|)
FAILURES = {
    "rest": "joint 1 at rest",
    "constant_velocity": "constant velocity",
    "joint2_stretched": "joint 2 at rest with the arm stretched (q2 = 0)",
    "joint2_rest": "joint 2 at rest",
    "joint1_rest": "joint 1 at rest",
}


@dataclass(frozen=True)
class Samples:
    """A table of printed samples: times and, per sample (rows), q, qd, qdd and tau (n entries each)."""

    t: tuple[float, ...]
    q: tuple[tuple[float, ...], ...]
    qd: tuple[tuple[float, ...], ...]
    qdd: tuple[tuple[float, ...], ...]
    tau: tuple[tuple[float, ...], ...]

    @property
    def states(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return np.array(self.q), np.array(self.qd), np.array(self.qdd)

    @property
    def tau_bar(self) -> np.ndarray:
        """The torques stacked like Ybar: by sample, then joint."""
        return np.array(self.tau).reshape(-1)

    @property
    def N(self) -> int:
        return len(self.t)

    def to_json(self) -> dict:
        return {"t": list(self.t), "q": [list(x) for x in self.q], "qd": [list(x) for x in self.qd],
                "qdd": [list(x) for x in self.qdd], "tau": [list(x) for x in self.tau]}


@dataclass(frozen=True)
class Params:
    """Statement data, SI units (angles in rad). ``robot``'s physical parameters generate the data only."""

    kind: str
    friction: bool
    masses: tuple[float, ...]
    com: tuple[float, ...]                # d_i: CoM of link i at d_i from joint i, on the link
    inertia: tuple[float, ...]            # I_i about the CoM, normal to the plane
    lengths: tuple[float, ...]
    F_v: tuple[float, ...]                # zeros without friction
    sigma: float                          # the torques' noise [N m], 0: noise-free
    trajectory_A: idn.Trajectory
    A: Samples
    failure: str                          # a key of FAILURES
    trajectory_B: idn.Trajectory
    B: Samples
    x_star: tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]  # (q*, qd*, qdd*)

    @property
    def robot(self) -> idn.Robot:
        return idn.Robot(self.kind, self.masses, self.com, self.inertia, self.lengths, G0, self.friction,
                         self.F_v if self.friction else None)

    @property
    def reg(self) -> idn.Regressor:
        return idn.Regressor(self.kind, self.friction)

    @property
    def n(self) -> int:
        return 1 if self.kind == "pendulum" else 2

    @property
    def gravity(self) -> bool:
        return self.kind != "2R_horizontal"


def _r(x, digits: int = 2) -> float:
    return float(round(float(x), digits)) + 0.0


def _rounded(a) -> np.ndarray:
    return np.round(np.asarray(a, dtype=float), DIGITS) + 0.0


def _samples(robot: idn.Robot, trajectory: idn.Trajectory, t, sigma: float, rng) -> Samples:
    """The trajectory at t with q, qd, qdd rounded to DIGITS decimals; tau (eq. 5 of the library: Pinocchio
    plus F_v qd plus sigma w) at those rounded states, rounded in turn."""
    t = np.asarray(t, dtype=float)
    Q, QD, QDD = (_rounded(x) for x in trajectory.sample(t))
    tau = _rounded(idn.tau_samples(robot, Q, QD, QDD, sigma, rng if sigma > 0 else None)).reshape(len(t), -1)
    rows = lambda a: tuple(tuple(float(x) for x in r) for r in a)  # noqa: E731
    return Samples(tuple(float(x) for x in t), rows(Q), rows(QD), rows(QDD), rows(tau))


def _failing_trajectory(failure: str, rich: idn.Trajectory, rng) -> idn.Trajectory:
    B, A, W = rich.B, [row[0] for row in rich.A], [row[0] for row in rich.omega]
    speed = lambda: _r(rng.choice([-1, 1]) * rng.uniform(0.4, 1.2))  # noqa: E731
    if failure == "rest":
        return idn.Trajectory(B, (0.0,), (1.0,))
    if failure == "constant_velocity":
        return idn.Trajectory(B, (0.0,) * len(B), (1.0,) * len(B), V=tuple(speed() for _ in B))
    if failure == "joint2_stretched":
        return idn.Trajectory((B[0], 0.0), (A[0], 0.0), (W[0], 1.0))
    if failure == "joint2_rest":
        return idn.Trajectory(B, (A[0], 0.0), (W[0], 1.0))
    if failure == "joint1_rest":
        return idn.Trajectory(B, (0.0, A[1]), (1.0, W[1]))
    raise ValueError(f"failure must be one of {tuple(FAILURES)}, got {failure!r}")


def draw(rng: np.random.Generator) -> Params:
    kind = str(rng.choice(idn.KINDS, p=[0.3, 0.3, 0.4]))
    friction = bool(rng.random() < 0.5)
    if kind == "pendulum":
        lengths = (_r(rng.uniform(0.3, 1.0)),)
        masses = (_r(rng.uniform(0.5, 4.0), 1),)
        com = (_r(rng.uniform(0.3, 0.7) * lengths[0]),)
    else:
        lengths = (_r(rng.uniform(0.5, 1.0)), _r(rng.uniform(0.4, 0.9)))
        masses = (_r(rng.uniform(2.0, 8.0), 1), _r(rng.uniform(1.0, 5.0), 1))
        com = tuple(_r(rng.uniform(0.35, 0.65) * l) for l in lengths)
    n = len(lengths)
    inertia = tuple(_r(m * l * l / 12, 3) for m, l in zip(masses, lengths))
    F_v = tuple(_r(rng.uniform(0.05, 0.6)) for _ in range(n)) if friction else (0.0,) * n
    sigma = float(rng.choice(NOISES))
    robot = idn.Robot(kind, masses, com, inertia, lengths, G0, friction, F_v if friction else None)
    p = robot.regressor.p
    rich = idn.Trajectory(tuple(_r(rng.uniform(-1.0, 1.0)) for _ in range(n)),
                          tuple(_r(rng.uniform(0.6, 1.5)) for _ in range(n)),
                          tuple(_r(rng.uniform(1.2, 3.0)) for _ in range(n)))
    N = max(3, math.ceil((p + 1) / n)) + int(rng.integers(1, 3))
    dt = _r(rng.uniform(0.25, 0.6))
    A = _samples(robot, rich, np.round(dt * np.arange(1, N + 1), 2), sigma, rng)
    if kind == "pendulum":
        failure = str(rng.choice(["rest", "constant_velocity"], p=[0.3, 0.7]))
    else:
        options = ["joint2_stretched", "joint1_rest", "constant_velocity"] + (["joint2_rest"] if friction else [])
        failure = str(rng.choice(options))
    slow = _failing_trajectory(failure, rich, rng)
    N_B = max(3, math.ceil((p + 1) / n))
    B = _samples(robot, slow, np.round(dt * np.arange(1, N_B + 1), 2), sigma, rng)
    x_star = (tuple(_r(rng.uniform(-math.pi, math.pi)) for _ in range(n)), tuple(_r(rng.uniform(-2, 2)) for _ in range(n)),
              tuple(_r(rng.uniform(-3, 3)) for _ in range(n)))
    return Params(kind, friction, masses, com, inertia, lengths, F_v, sigma, rich, A, failure, slow, B, x_star)


def reject(params: Params) -> str | None:
    reg = params.reg
    Y_A = reg.stacked(*params.A.states)
    info = idn.rank_info(Y_A)
    if info.rank < reg.p or info.condition_number > KAPPA_MAX:
        return (f"the samples of A excite poorly: rank {info.rank} of {reg.p}, kappa = {info.condition_number:.4g} "
                f"> {KAPPA_MAX:g}")
    if params.sigma > 0:
        rel = idn.standard_deviations(Y_A, params.sigma) / np.abs(idn.coefficients(params.robot))
        j = int(np.argmax(rel))
        if rel[j] > NOISE_STD_MAX:
            return (f"the noise drowns a{j + 1}: its standard deviation is {rel[j]:.0%} of |a{j + 1}| "
                    f"(above {NOISE_STD_MAX:.0%})")
    Y_B = reg.stacked(*params.B.states)
    c = idn.check_rank(Y_B)
    if c["rank"] == reg.p:
        return "the trajectory B excites every coefficient: nothing to lose"
    if c["smallest_kept_over_scale"] < GAP_MIN:
        return (f"the rank of B is ambiguous: a kept singular value is {c['smallest_kept_over_scale']:.1e} of the "
                f"largest (below {GAP_MIN:g})")
    ex = idn.excitation(reg, *params.B.states)
    if any(("samples",) in d.causes for d in ex.directions):
        return "a direction of B is lost to the samples (too few or repeated), not to the motion law"
    return None


# ---------------------------------------------------------------------------------------------------
# Solution
# ---------------------------------------------------------------------------------------------------
@dataclass
class Solution:
    Y_A: np.ndarray
    info_A: idn.RankInfo
    a_hat: np.ndarray
    residual_A: np.ndarray
    Y_star: np.ndarray
    tau_star: np.ndarray
    Y_B: np.ndarray
    info_B: idn.RankInfo
    a_hat_B: np.ndarray
    excitation_B: idn.Excitation
    a_true: np.ndarray
    mistakes: dict


def swap_pair(kind: str) -> tuple[int, int]:
    """The columns a student may swap (0-based): a1 <-> a2 of the pendulum, a2 <-> a3 of the 2R."""
    return (0, 1) if kind == "pendulum" else (1, 2)


def _estimate_mistakes(reg: idn.Regressor, Y, tau, kind: str) -> list[tuple[str, str, np.ndarray]]:
    i, j = swap_pair(kind)
    out = [("columns_swapped", f"the columns of a{i + 1} and a{j + 1} are swapped: (Ȳ P)^# τ̄ read in the order "
            f"a1, …, ap, i.e. a{i + 1} and a{j + 1} exchanged", idn.mistake_columns_swapped(Y, tau, i, j)),
           ("transpose", "this is Ȳᵀ τ̄: the transpose is no pseudoinverse; â = Ȳ^# τ̄ = (ȲᵀȲ)⁻¹Ȳᵀ τ̄ at full rank",
            idn.mistake_transpose(Y, tau))]
    if Y.shape[0] >= Y.shape[1]:
        out.append(("first_rows", "only the first p rows are solved (a square system): the least-squares fit "
                    "uses every sample, Ȳ^# τ̄", idn.mistake_first_rows(Y, tau)))
    if reg.gravity_columns:
        out.append(("no_gravity", "the gravity columns are left out of the regressor (the model without g(q)): "
                    "Ȳ_{−g}^# τ̄, 0 for the gravity coefficients", idn.mistake_estimate_without_term(reg, Y, tau, "gravity")))
    if reg.friction:
        out.append(("no_friction", "the friction columns are left out of the regressor (no F_v q̇): "
                    "Ȳ_{−F}^# τ̄, 0 for F_v", idn.mistake_estimate_without_term(reg, Y, tau, "friction")))
    return out


def solve(params: Params) -> Solution:
    reg = params.reg
    Y_A, tau_A = reg.stacked(*params.A.states), params.A.tau_bar
    a_hat, res = idn.least_squares(Y_A, tau_A)
    info_A = idn.rank_info(Y_A)
    Q, QD, QDD = (np.array(x)[None] for x in params.x_star)
    Y_star = reg.stacked(Q, QD, QDD)
    tau_star = Y_star @ a_hat
    Y_B, tau_B = reg.stacked(*params.B.states), params.B.tau_bar
    a_hat_B, _ = idn.least_squares(Y_B, tau_B)
    info_B = idn.rank_info(Y_B)
    mistakes = {
        "rank_A": (("rank_as_count", "the rank is not the number of coefficients p: count the singular values of Ȳ "
                    "above the tolerance", idn.mistake_rank_as_count(Y_A)),),
        "a_hat": tuple(_estimate_mistakes(reg, Y_A, tau_A, params.kind)),
        "kappa": (("normal_matrix", "this is κ(ȲᵀȲ) = κ(Ȳ)², the normal matrix's condition number: the one asked "
                   "is σ_max(Ȳ)/σ_min(Ȳ)", idn.mistake_condition_of_normal_matrix(Y_A)),),
        "tau_star": tuple(
            (f"no_{term}", f"the {what} term is missing from the predicted torque: Y(x*) â without the "
             f"{term} columns", idn.mistake_tau_without_term(reg, a_hat, Q, QD, QDD, term))
            for term, what, cols in (("gravity", "gravity g(q)", reg.gravity_columns),
                                     ("friction", "friction F_v q̇", reg.friction_columns)) if cols),
        "rank_B": (("rank_as_count", "the rank is not the number of coefficients p: this trajectory leaves "
                    "directions of Ȳ_B unexcited (zero singular values)", idn.mistake_rank_as_count(Y_B)),),
        "a_hat_B": tuple(m for m in _estimate_mistakes(reg, Y_B, tau_B, params.kind) if m[0] != "first_rows"),
    }
    return Solution(Y_A, info_A, a_hat, res, Y_star, tau_star, Y_B, info_B, a_hat_B,
                    idn.excitation(reg, *params.B.states), idn.coefficients(params.robot), mistakes)


# ---------------------------------------------------------------------------------------------------
# Verification
# ---------------------------------------------------------------------------------------------------
def data_bound(rows: int, sigma: float, s_min: float) -> float:
    """(sqrt(rows) 10^-DIGITS / 2 + sigma (sqrt(rows) + 5)) / s_min: how far the estimate may be from the
    true coefficients with torques rounded to DIGITS decimals and a noise of standard deviation sigma."""
    rounding = math.sqrt(rows) * 0.5 * 10.0 ** -DIGITS
    noise = sigma * (math.sqrt(rows) + CONCENTRATION)
    return (rounding + noise) / s_min if s_min > 0 else math.inf


def pinocchio_torques(params: Params):
    """tau(Q, QD, QDD): Pinocchio's RNEA plus F_v qd at each state, stacked by sample then joint, on a model
    built once (gravity set here, not by the library)."""
    robot = params.robot
    model = idn.pinocchio_model(robot)
    model.gravity = pin.Motion(np.array([0.0, -G0 if params.gravity else 0.0, 0.0]), np.zeros(3))
    data = model.createData()
    F = np.array(robot.F_v)

    def tau(Q, QD, QDD) -> np.ndarray:
        return np.concatenate([np.array(pin.rnea(model, data, np.array(q, dtype=float), np.array(qd, dtype=float),
                                                 np.array(qdd, dtype=float))) + F * np.array(qd)
                               for q, qd, qdd in zip(Q, QD, QDD)])

    return tau


def verify(params: Params, sol: Solution) -> list[Check]:
    checks = []
    robot, reg, a = params.robot, params.reg, sol.a_true
    rnea = pinocchio_torques(params)
    # 1. Y a against Pinocchio's RNEA, at random states and at every printed state
    worst = idn.check_regressor_pinocchio(robot, 20, rng=1301)
    scale_worst = worst
    for Q, QD, QDD in (params.A.states, params.B.states, tuple(np.array(x)[None] for x in params.x_star)):
        tau = rnea(Q, QD, QDD)
        err = float(np.max(np.abs(reg.stacked(Q, QD, QDD) @ a - tau)) / max(1.0, float(np.max(np.abs(tau)))))
        scale_worst = max(scale_worst, err)
    checks.append(Check("Y a vs Pinocchio RNEA", bool(scale_worst <= MODEL_BOUND),
                        f"Y(q, q̇, q̈) a with the true coefficients against pin.rnea + F_v q̇ at 20 random states and at "
                        f"the {params.A.N + params.B.N + 1} printed states (A, B, x*): max relative difference "
                        f"{scale_worst:.1e} (bound {MODEL_BOUND:g})", scale_worst, MODEL_BOUND))
    # 2. the ranks against numpy's SVD, matrix_rank and a pivoted QR
    cA, cB = idn.check_rank(sol.Y_A), idn.check_rank(sol.Y_B)
    ranks_ok = all(c["rank"] == c["numpy_rank"] == c["qr_rank"] for c in (cA, cB))
    svd_ranks = []
    for Y in (sol.Y_A, sol.Y_B):
        s = np.linalg.svd(Y, compute_uv=False)
        svd_ranks.append(int(np.sum(s > max(Y.shape) * np.finfo(float).eps * max(s[0], 1.0))))
    dropped = max(cA["largest_dropped_over_scale"], cB["largest_dropped_over_scale"])
    kept = min(cA["smallest_kept_over_scale"], cB["smallest_kept_over_scale"])
    ok = (ranks_ok and svd_ranks == [sol.info_A.rank, sol.info_B.rank] and sol.info_A.rank == reg.p
          and sol.info_B.rank < reg.p and dropped <= NULL_BOUND and kept >= GAP_MIN)
    checks.append(Check("ranks vs SVD", bool(ok),
                        f"rank of Ȳ_A = {cA['rank']} (numpy SVD {svd_ranks[0]}, matrix_rank {cA['numpy_rank']}, QR "
                        f"{cA['qr_rank']}), of Ȳ_B = {cB['rank']} (SVD {svd_ranks[1]}, matrix_rank {cB['numpy_rank']}, "
                        f"QR {cB['qr_rank']}) of p = {reg.p}; largest dropped singular value {dropped:.1e} of the "
                        f"largest (bound {NULL_BOUND:g}), smallest kept {kept:.2e} (at least {GAP_MIN:g})",
                        dropped, NULL_BOUND))
    # 3. kappa against numpy.linalg.cond
    err = abs(sol.info_A.condition_number - float(np.linalg.cond(sol.Y_A))) / sol.info_A.condition_number
    checks.append(Check("condition number vs numpy.linalg.cond", bool(err <= NUMERIC_BOUND),
                        f"κ = {sol.info_A.condition_number:.6g} against numpy.linalg.cond {np.linalg.cond(sol.Y_A):.6g}: "
                        f"relative difference {err:.1e} (bound {NUMERIC_BOUND:g})", err, NUMERIC_BOUND))
    # 4. both estimates against numpy's lstsq (minimum norm) and pinv
    errs = []
    for Y, tau, est in ((sol.Y_A, params.A.tau_bar, sol.a_hat), (sol.Y_B, params.B.tau_bar, sol.a_hat_B)):
        ref = np.linalg.lstsq(Y, tau, rcond=None)[0]
        ref_pinv = np.linalg.pinv(Y) @ tau
        scale = max(1.0, float(np.abs(ref).max()))
        errs.append(max(float(np.abs(est - ref).max()), float(np.abs(est - ref_pinv).max())) / scale)
    err = max(errs)
    checks.append(Check("estimates vs numpy lstsq and pinv", bool(err <= NUMERIC_BOUND),
                        f"â and â_B against numpy.linalg.lstsq (minimum norm) and pinv on the printed samples: max "
                        f"relative difference {err:.1e} (bound {NUMERIC_BOUND:g})", err, NUMERIC_BOUND))
    # 5. ahat against the true coefficients, within what the printed data allow
    rows = sol.Y_A.shape[0]
    bound = data_bound(rows, params.sigma, float(sol.info_A.singular_values[-1]))
    err = float(np.linalg.norm(sol.a_hat - a))
    noise = "noise-free" if params.sigma == 0 else f"noise σ = {params.sigma:g} N m (5-sigma bound of |w|)"
    checks.append(Check("estimate vs the true coefficients", bool(err <= bound),
                        f"|â − a|₂ = {err:.2e} with the coefficients that generated the data ({noise}, torques rounded "
                        f"to {DIGITS} decimals): bound (√{rows}·0.5e-{DIGITS} + σ(√{rows} + 5))/σ_min = {bound:.2e}",
                        err, bound))
    # 6. the prediction at x* against Pinocchio
    Q, QD, QDD = (np.array(x)[None] for x in params.x_star)
    tau_pin = rnea(Q, QD, QDD)
    err = float(np.linalg.norm(sol.tau_star - tau_pin))
    pred_bound = float(np.linalg.norm(sol.Y_star, 2)) * bound + 1e-9
    checks.append(Check("prediction at x* vs Pinocchio", bool(err <= pred_bound),
                        f"|Y(x*) â − (pin.rnea(x*) + F_v q̇*)|₂ = {err:.2e} (bound |Y(x*)|₂ × {bound:.2e} = {pred_bound:.2e})",
                        err, pred_bound))
    # 7. the null directions of B
    ex = sol.excitation_B
    normY = max(float(np.linalg.norm(sol.Y_B)), 1.0)
    worst = max([float(np.linalg.norm(sol.Y_B @ d.v)) / (normY * float(np.linalg.norm(d.v))) for d in ex.directions],
                default=math.inf)
    ok = worst <= NULL_BOUND and len(ex.directions) == reg.p - sol.info_B.rank
    checks.append(Check("null directions of B", bool(ok),
                        f"{len(ex.directions)} reported direction(s) v (p − rank = {reg.p - sol.info_B.rank}): "
                        f"max |Ȳ_B v| / (|Ȳ_B| |v|) = {worst:.1e} (bound {NULL_BOUND:g}), so a and a + t v give the "
                        "same torques", worst, NULL_BOUND))
    # 8. ahat_B is the identifiable part of a: its projection on the row space of Ybar_B
    _, s, Vt = np.linalg.svd(sol.Y_B)
    r = svd_ranks[1]  # numpy's own count, not the solution's
    P = Vt[:r].T @ Vt[:r]
    bound_B = data_bound(sol.Y_B.shape[0], params.sigma, float(s[r - 1]))
    err = float(np.linalg.norm(sol.a_hat_B - P @ a))
    checks.append(Check("minimum-norm estimate of B vs the identifiable part of a", bool(err <= bound_B),
                        f"|â_B − V_r V_rᵀ a|₂ = {err:.2e}, the true coefficients projected on the row space of Ȳ_B "
                        f"(bound {bound_B:.2e}, over σ_r = {s[r - 1]:.4g})", err, bound_B))
    # 9. the library's own recovery along A, unrounded and noise-free
    T = params.A.t[-1]
    rec = idn.check_recovery(robot, params.trajectory_A, np.linspace(0.0, T, 8 * params.A.N))
    err = rec["max_relative_error"]
    checks.append(Check("noise-free recovery along A", bool(err <= 1e-8 and rec["rank"] == rec["p"]),
                        f"{8 * params.A.N} unrounded, noise-free samples of A on [0, {T:g}] s: max |â − a| / max(1, |a|) = "
                        f"{err:.1e} (bound 1e-8), rank {rec['rank']} of {rec['p']}", err, 1e-8))
    return checks


# ---------------------------------------------------------------------------------------------------
# Answers and data (the words: helpers.statements.identification)
# ---------------------------------------------------------------------------------------------------
def _answers(params: Params, sol: Solution):
    reg, mk = params.reg, sol.mistakes
    unit_note = "in the order a1, …, a{p}; units {u}".format(p=reg.p, u=", ".join(units(reg)))
    tau_star = (number_answer("tau_star", r"\boldsymbol Y(\boldsymbol x^*)\hat{\boldsymbol a}", sol.tau_star[0], "N m")
                if params.n == 1 else
                vector_answer("tau_star", r"\boldsymbol Y(\boldsymbol x^*)\hat{\boldsymbol a}", sol.tau_star, "N m"))
    return (
        vector_answer("size", r"\text{size of } \bar{\boldsymbol Y}_A \text{ (rows, columns)}", sol.Y_A.shape),
        with_mistakes(number_answer("rank_A", r"\operatorname{rank}\bar{\boldsymbol Y}_A", sol.info_A.rank), *mk["rank_A"]),
        with_mistakes(vector_answer("a_hat", r"\hat{\boldsymbol a}", sol.a_hat, note=unit_note), *mk["a_hat"]),
        with_mistakes(number_answer("kappa", r"\kappa(\bar{\boldsymbol Y}_A)", sol.info_A.condition_number,
                                    note="2-norm: sigma_max / sigma_min"), *mk["kappa"]),
        with_mistakes(tau_star, *mk["tau_star"]),
        with_mistakes(number_answer("rank_B", r"\operatorname{rank}\bar{\boldsymbol Y}_B", sol.info_B.rank), *mk["rank_B"]),
        with_mistakes(vector_answer("a_hat_B", r"\hat{\boldsymbol a}_B \text{ (minimum norm)}", sol.a_hat_B,
                                    note=unit_note), *mk["a_hat_B"]),
    )


def data(params: Params, sol: Solution) -> dict:
    reg = params.reg
    Y = displayed_Y(reg.kind, reg.friction)
    tr = lambda x: {"law": "q_i(t) = B_i + V_i t + A_i sin(omega_i t)", "B": list(x.B), "V": list(x.V),  # noqa: E731
                    "A": [r[0] for r in x.A], "omega": [r[0] for r in x.omega], "text": law_text(x, tex=False)}
    return {
        "robot": params.kind, "joints": params.n, "friction": params.friction,
        "plane": "horizontal" if params.kind == "2R_horizontal" else "vertical",
        "g0": G0 if params.gravity else 0.0, "gravity": "-y0" if params.gravity else None,
        "angles": "q1 from the x0 axis; q2 of link 2 from link 1 (D-H)" if params.n == 2 else "q1 from the x0 axis",
        "regressor": {"form": "Y(q, qd, qdd) a = tau",
                      "Y": [[plain_text(Y[i, j]) for j in range(reg.p)] for i in range(reg.n)],
                      "coefficients": list(reg.names), "meanings": list(reg.meanings), "units": units(reg)},
        "digits": DIGITS, "rounding": "q, qd, qdd rounded first; tau measured at the rounded state, then rounded",
        "noise_sigma": params.sigma,
        "trajectory_A": tr(params.trajectory_A), "samples_A": params.A.to_json(),
        "failure": params.failure, "trajectory_B": tr(params.trajectory_B), "samples_B": params.B.to_json(),
        "prediction_state": {"q": list(params.x_star[0]), "qd": list(params.x_star[1]), "qdd": list(params.x_star[2])},
        "stacking": "rows by sample, then joint",
        "rank_rule": "count singular values above max(N n, p) eps max(s_1, 1)",
        "condition_number": "2-norm, s_max / s_min",
        "estimate_B": "minimum norm (pseudoinverse)",
        "generated_from": {"not_in_statement": True, "masses": list(params.masses), "com_distances": list(params.com),
                           "inertias": list(params.inertia), "link_lengths": list(params.lengths),
                           "F_v": list(params.F_v), "a_true": [round(float(x), 12) for x in sol.a_true]},
        "figure_alt": words.figure_alt(params),
    }


def variant(seed: int, params: Params, solution: Solution, checks) -> Variant:
    return worded(KEY, seed, words, params, solution, checks, data(params, solution), _answers(params, solution))
