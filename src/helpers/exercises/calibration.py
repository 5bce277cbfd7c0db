"""Family ex12: kinematic calibration of a planar 2R or 3R arm from measured end-effector positions.

A draw is a planar nR arm (n = 2 or 3) with nominal link lengths a_i and joint offsets dtheta_i (zero or
stated), optionally a base rotation beta among the parameters, a few (3-5) joint configurations q^(k) and
the end-effector positions measured there. The measurements come from "true" parameters near the nominal
ones (not in the statement), noise-free or with a stated Gaussian noise, printed to 0.1 mm. The
mathematics is ``estimation.calibration`` (eqs. (1)-(5) there; phi = (a_1.., dtheta_1.., [beta])).

Three kinds of draw, so that the rank of the stacked Phi is sometimes deficient:

- ``offsets``: lengths and offsets, configurations spread over the joint space: rank P;
- ``base``: the base rotation beta too: beta and dtheta_1 turn the whole arm alike, rank P - 1
  (structural, the combination beta - dtheta_1 unseen);
- ``held``: one joint (2, or 2 or 3 for the 3R) at the same angle in every measurement: the links on its
  two sides move as one rigid body, rank P - 2 (poor data).

Asked: the identification Jacobian Phi(q^(1); phi_nom) (2 x P, columns in the order of phi), Dp at q^(1),
the least-squares step Dphi = Phi# Dp of the stacked data (the minimum-norm one when Phi is rank deficient),
the corrected parameters phi_nom + Dphi and the rank of the stacked Phi. The solution names the
unidentifiable combinations (``identifiability``).

Verified: Phi against central differences of the kinematics; the step against LAPACK's ``gelsy`` and
against the normal equations and the null space of an SVD of the finite-difference Phi (least squares,
minimum norm); the Gauss-Newton estimate against ``scipy.optimize.least_squares`` run to convergence
(the same residual; the same parameters up to the structural direction, or, when a joint is held, the same
predictions wherever that joint is at its held angle); the residual norms before and after (one step
lowers it, the estimate's is at most the true parameters'); and the estimate against the true parameters
(their identifiable part, and the predicted positions at new configurations) within the bound that the
measurement errors (noise and rounding), propagated through Phi#, allow.

Rejected: a data set whose rank is not the one its kind explains (P, P - 1 or P - 2: special
configurations, repeated ones, too few equations), a stacked Phi whose smallest nonzero singular value is below ``MIN_SINGULAR`` of the
largest (the step would amplify the rounding of the data), a Gauss-Newton iteration that does not
converge, or a first step that does not lower the residual.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from helpers.estimation import calibration as cal
from helpers.exercises.variant import Variant, worded
from helpers.statements import calibration as words
from helpers.statements.calibration import DIGITS_Q, DIGITS_Y, order
from helpers.grading.answer import Check, number_answer, vector_answer
from helpers.grading.mistakes import with_mistakes

KEY = "ex12"
TITLE = "Kinematic calibration of a planar arm"
KINDS = ("offsets", "base", "held")
NOISE_LEVELS = (0.0002, 0.0005, 0.001)   # [m] the stated noise, when there is one
MIN_SINGULAR = 0.05                      # smallest nonzero singular value / largest of the stacked Phi
GAP = 1e-12                              # the "zero" singular values below this times the largest
NEW_CONFIGURATIONS = 20                  # the predictions compared at new configurations
JACOBIAN_BOUND = 1e-8
STEP_BOUND = 1e-10
LS_BOUND = 1e-7
MARGIN = 3.0                             # the true-parameter bound: MARGIN x the linear propagation of the errors
ATOL = 1e-5


@dataclass(frozen=True)
class Params:
    """Statement data (SI units, angles in rad) and the true parameters that made the measurements."""

    n: int
    kind: str                            # "offsets", "base" or "held"
    a_nom: tuple[float, ...]
    dtheta_nom: tuple[float, ...]
    Q: tuple[tuple[float, ...], ...]     # the joint readings q^(k), one row per configuration
    y: tuple[tuple[float, float], ...]   # the measured positions (p_x, p_y) there, rounded to 0.1 mm
    sigma: float                         # the stated noise's standard deviation [m] (0: noise-free)
    held: int | None                     # the joint (1-based) held at one angle, for kind "held"
    phi_true: tuple[float, ...]          # not in the statement

    @property
    def setup(self) -> cal.Setup:
        return cal.Setup(self.n, base_rotation=self.kind == "base")

    @property
    def phi_nom(self) -> np.ndarray:
        return cal.parameter_vector(self.setup, self.a_nom, self.dtheta_nom, 0.0)

    @property
    def m(self) -> int:
        return len(self.Q)


def _r(x, digits) -> float:
    return float(round(float(x), digits))


def draw(rng: np.random.Generator) -> Params:
    n = 2 if rng.random() < 0.6 else 3
    kind = KINDS[int(rng.choice(3, p=[0.4, 0.3, 0.3]))]
    a_nom = [_r(rng.uniform(0.4, 0.8), 2), _r(rng.uniform(0.3, 0.7), 2), _r(rng.uniform(0.2, 0.5), 2)][:n]
    dtheta_nom = [0.0] * n if rng.random() < 0.6 else [_r(rng.uniform(-0.1, 0.1), 2) for _ in range(n)]
    setup = cal.Setup(n, base_rotation=kind == "base")
    m = int(rng.integers(3, 6)) if n == 2 else int(rng.integers(4, 6))
    held = None
    fixed = None
    if kind == "held":
        held = 2 if n == 2 else int(rng.integers(2, 4))
        fixed = {held: _r(rng.choice([-1, 1]) * rng.uniform(0.3, 2.8), DIGITS_Q)}
    Q = np.round(cal.configurations(rng, m, n, fixed=fixed), DIGITS_Q)
    true = cal.parameter_vector(setup, np.add(a_nom, rng.uniform(-0.02, 0.02, n)),
                                np.add(dtheta_nom, rng.uniform(-0.05, 0.05, n)), rng.uniform(-0.05, 0.05))
    sigma = 0.0 if rng.random() < 0.5 else float(rng.choice(NOISE_LEVELS))
    y = np.round(cal.measurements(Q, true, setup, sigma_p=sigma, rng=rng), DIGITS_Y)
    return Params(n, kind, tuple(a_nom), tuple(dtheta_nom), tuple(tuple(float(x) for x in r) for r in Q),
                  tuple(tuple(float(x) for x in r) for r in y), sigma, held, tuple(float(x) for x in true))


def reject(params: Params) -> str | None:
    setup = params.setup
    try:
        sol = cal.solve(params.Q, params.y, params.phi_nom, setup)
    except ValueError as exc:
        return f"the Gauss-Newton iteration fails: {exc}"
    idf = sol.identifiability
    expected = setup.size - setup.base_rotation - (2 if params.held else 0)
    if idf.rank != expected:
        extra = [r for r in idf.reasons if not r.startswith("structural")
                 and not (params.held and f"joint {params.held} is at" in r and r.count(" is at q_") == 1)]
        return (f"the rank drops for no structural or held-joint reason: rank {idf.rank}, expected {expected}"
                + (f" ({extra[0]})" if extra else ""))
    s = np.linalg.svd(sol.step.Phi, compute_uv=False)
    if s[idf.rank - 1] < MIN_SINGULAR * s[0]:
        return (f"ill-conditioned data: the smallest nonzero singular value of the stacked Phi is "
                f"{s[idf.rank - 1] / s[0]:.3f} of the largest (below {MIN_SINGULAR})")
    if idf.rank < s.size and s[idf.rank] > GAP * s[0]:
        return f"the rank is ambiguous: a 'zero' singular value is {s[idf.rank] / s[0]:.1e} of the largest"
    if not sol.calibration.converged:
        return "the Gauss-Newton iteration does not converge"
    if not sol.step.residual_after < sol.step.residual_before:
        return "the first correction step does not lower the residual"
    return None


# ---------------------------------------------------------------------------------------------------
# Solution
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Solution:
    result: cal.Solution
    Phi1: np.ndarray                      # Phi(q^(1); phi_nom), 2 x P
    Dp1: np.ndarray                       # Dp at q^(1)
    mistakes: dict                        # name -> the library's wrong Step (or rank)

    @property
    def step(self) -> cal.Step:
        return self.result.step

    @property
    def rank(self) -> int:
        return self.result.identifiability.rank


def solve(params: Params) -> Solution:
    setup, Q, y, nom = params.setup, params.Q, params.y, params.phi_nom
    result = cal.solve(Q, y, nom, setup)
    mistakes = {"lengths_only": cal.mistake_lengths_only(Q, y, nom, setup),
                "sign_flipped": cal.mistake_sign_flipped(Q, y, nom, setup),
                "transpose": cal.mistake_transpose(Q, y, nom, setup),
                "single_configuration": cal.mistake_single_configuration(Q, y, nom, setup, k=0),
                "rank_is_parameter_count": cal.mistake_rank_is_parameter_count(setup)}
    return Solution(result, cal.identification_jacobian(Q[0], nom, setup), result.step.Dp[:2].copy(), mistakes)


# ---------------------------------------------------------------------------------------------------
# Verification
# ---------------------------------------------------------------------------------------------------
def new_configurations(params: Params, count: int = NEW_CONFIGURATIONS) -> np.ndarray:
    """Fixed pseudo-random configurations, with the held joint (if any) at its held angle: where the data
    determine the arm's positions."""
    fixed = {params.held: params.Q[0][params.held - 1]} if params.held else None
    return cal.configurations(np.random.default_rng(1212), count, params.n, fixed=fixed)


def measurement_error(params: Params) -> np.ndarray:
    """y - y(Q; phi_true): the noise and the rounding of the printed data (known to the generator only)."""
    return (np.array(params.y) - cal.stacked_kinematics(params.Q, params.phi_true, params.setup)).reshape(-1)


def verify(params: Params, sol: Solution) -> list[Check]:
    setup, Q, y, nom = params.setup, np.array(params.Q), np.array(params.y), params.phi_nom
    true = np.array(params.phi_true)
    est = sol.result.calibration
    ver = cal.verify(Q, y, nom, setup, sol.result, true)
    checks = [Check("Phi vs central differences", bool(ver.jacobian_error <= JACOBIAN_BOUND),
                    f"the stacked Phi at phi_nom ({Q.shape[0] * 2} x {setup.size}) against central differences of the "
                    f"kinematics (h = 1e-6): max difference {ver.jacobian_error:.1e} (bound {JACOBIAN_BOUND:g})",
                    ver.jacobian_error, JACOBIAN_BOUND)]
    # the step: LAPACK gelsy, and the two properties of Phi# Dp from an independent SVD of the FD Phi
    Phi_fd = cal.jacobian_fd(Q, nom, setup)
    U, s, Vt = np.linalg.svd(Phi_fd)
    r = int((s > 1e-7 * s[0]).sum())
    N = Vt[r:].T
    normal = float(np.abs(Phi_fd.T @ (sol.step.Dp - Phi_fd @ sol.step.Dphi)).max())
    null = float(np.abs(N.T @ sol.step.Dphi).max()) if N.shape[1] else 0.0
    err = max(ver.step_error, normal, null)
    bound = max(STEP_BOUND, 1e-7)
    checks.append(Check("step: least squares and minimum norm", bool(ver.step_error <= STEP_BOUND and err <= bound),
                        f"Dphi against LAPACK gelsy: {ver.step_error:.1e} (bound {STEP_BOUND:g}); with Phi by finite "
                        f"differences (its SVD: rank {r}), the normal equations |Phiᵀ(Dp − Phi Dphi)| = {normal:.1e} "
                        f"and the component in the null space {null:.1e} (bound {bound:g})", err, bound))
    checks.append(Check("rank vs an SVD of the finite-difference Phi", r == sol.rank,
                        f"singular values of the FD Phi above 1e-7 of the largest: {r}; the answer {sol.rank}; "
                        f"the next one {s[r] / s[0] if r < s.size else 0.0:.1e} of the largest",
                        float(abs(r - sol.rank)), 0.0))
    # Gauss-Newton vs scipy least_squares
    ls = ver.least_squares
    res_diff = abs(ls.residual_norm - est.residual_norms[-1])
    G = new_configurations(params)
    pred_diff = float(np.abs(cal.stacked_kinematics(G, ls.phi, setup) - cal.stacked_kinematics(G, est.phi, setup)).max())
    diff = pred_diff if params.held else max(ls.difference, pred_diff)
    ok = res_diff <= 1e-9 + 1e-6 * est.residual_norms[-1] and diff <= LS_BOUND
    what = ("the predicted positions at 20 new configurations with joint "
            f"{params.held} at its held angle" if params.held else
            "the parameters (identifiable part) and the predicted positions at 20 new configurations")
    checks.append(Check("Gauss-Newton vs scipy least_squares", bool(ok),
                        f"scipy.optimize.least_squares (trf) from phi_nom to convergence: residual norms "
                        f"{ls.residual_norm:.6e} and {est.residual_norms[-1]:.6e} m ({est.iterations} Gauss-Newton "
                        f"steps); max difference in {what} {diff:.1e} (bound {LS_BOUND:g})", diff, LS_BOUND))
    # residuals before and after
    e = measurement_error(params)
    e_norm = float(np.linalg.norm(e))
    ok = sol.step.residual_after < sol.step.residual_before and est.residual_norms[-1] <= e_norm + 1e-12
    checks.append(Check("residuals before and after", bool(ok),
                        f"|Dp| = {sol.step.residual_before:.4e} m at phi_nom, {sol.step.residual_after:.4e} m after "
                        f"one step, {est.residual_norms[-1]:.4e} m at the estimate, at most the true parameters' "
                        f"{e_norm:.4e} m (the noise and rounding of the data)", est.residual_norms[-1], e_norm))
    # the estimate against the truth, within the propagated measurement error
    Phi_est = cal.stacked_jacobian(Q, est.phi, setup)
    pinv = np.linalg.pinv(Phi_est, rcond=1e-9)
    amp_pred = float(np.linalg.norm(cal.stacked_jacobian(G, est.phi, setup) @ pinv, 2))
    pred_err = float(np.linalg.norm(cal.stacked_kinematics(G, est.phi, setup) - cal.stacked_kinematics(G, true, setup),
                                    axis=1).max())
    pred_bound = MARGIN * amp_pred * e_norm + 1e-9
    if params.held:
        ok, err, bound = pred_err <= pred_bound, pred_err, pred_bound
        detail = (f"at 20 new configurations with joint {params.held} at its held angle the estimate's positions are "
                  f"within {pred_err:.2e} m of the true arm's (bound {pred_bound:.2e} m: {MARGIN:g} x |Phi_new Phi#| "
                  f"x |y − y_true|); its parameters differ along the unidentifiable directions only")
    else:
        par_bound = MARGIN * float(np.linalg.norm(pinv, 2)) * e_norm + 1e-9
        ok = ver.true_error <= par_bound and pred_err <= pred_bound
        err, bound = ver.true_error, par_bound
        detail = (f"max |phi_est − phi_true| (identifiable part) = {ver.true_error:.2e} (bound {par_bound:.2e}: "
                  f"{MARGIN:g} x |Phi#| x |y − y_true| = {e_norm:.2e} m of noise and rounding); positions at 20 new "
                  f"configurations within {pred_err:.2e} m (bound {pred_bound:.2e} m)")
    checks.append(Check("estimate vs the true parameters", bool(ok), detail, err, bound))
    return checks


# ---------------------------------------------------------------------------------------------------
# Answers and data (the words: helpers.statements.calibration)
# ---------------------------------------------------------------------------------------------------
def _answers(params: Params, sol: Solution):
    setup, mk = params.setup, sol.mistakes
    names = order(setup)
    units = "lengths in m, angles in rad"

    def steps(attr):
        return tuple((key, message, getattr(mk[key], attr)) for key, message in STEP_MISTAKES)

    dphi_mistakes = steps("Dphi")
    phi_mistakes = tuple((k, f"φ_nom + Δφ with this step: {msg}", v + params.phi_nom)
                         for k, msg, v in dphi_mistakes)
    return (
        vector_answer("Phi1", r"\boldsymbol\Phi(\boldsymbol q^{(1)})", sol.Phi1, "", rtol=1e-3, atol=ATOL, matrix=True,
                      note=f"row by row (p_x row, then p_y), columns in the order {names}; m/m and m/rad"),
        with_mistakes(vector_answer("Dp1", r"\Delta\boldsymbol p^{(1)}", sol.Dp1, "m", rtol=1e-3, atol=ATOL),
                      ("sign_flipped", "the sign is flipped: Δp = p_measured − p(q; φ_nom), not the nominal minus the "
                       "measured", mk["sign_flipped"].Dp[:2])),
        with_mistakes(vector_answer("Dphi", r"\Delta\boldsymbol\varphi = \boldsymbol\Phi^\#\Delta\boldsymbol p", sol.step.Dphi,
                                    "", rtol=1e-3, atol=ATOL, note=f"in the order {names}; {units}"), *dphi_mistakes),
        with_mistakes(vector_answer("phi", r"\boldsymbol\varphi_{nom} + \Delta\boldsymbol\varphi", sol.step.phi, "",
                                    rtol=1e-3, atol=ATOL, note=f"in the order {names}; {units}"), *phi_mistakes),
        with_mistakes(number_answer("rank", r"\operatorname{rank}\boldsymbol\Phi \text{ (stacked)}", sol.rank, ""),
                      ("rank_is_parameter_count", "this is P, the number of parameters: the rank is the number of "
                       "independent columns of the stacked Φ (rank = P only when every parameter is identifiable)",
                       mk["rank_is_parameter_count"])),
    )


STEP_MISTAKES = (
    ("lengths_only", "Φ without the offset columns: Δφ_a = Φ_a# Δp with Φ_a the columns ∂p/∂a_i only, the offsets "
     "(and β) left at their nominal values (Δ = 0)"),
    ("sign_flipped", "Δp with the sign flipped: Δφ = Φ# (p(q; φ_nom) − p_measured) = −Φ# Δp"),
    ("transpose", "the transpose for the pseudoinverse: Δφ = Φᵀ Δp; the least-squares step is Φ# Δp"),
    ("single_configuration", "the step from configuration 1 only: Δφ = Φ(q⁽¹⁾)# Δp⁽¹⁾ (2 equations), not from the "
     "stacked data of every configuration"),
)


def data(params: Params, sol: Solution) -> dict:
    setup = params.setup
    d = {
        "robot": f"{params.n}R", "n": params.n, "kind": params.kind,
        "parameters": list(setup.names),
        "base_rotation": setup.base_rotation,
        "nominal": {"a": list(params.a_nom), "dtheta": list(params.dtheta_nom),
                    **({"beta": 0.0} if setup.base_rotation else {})},
        "phi_nominal": [float(x) for x in params.phi_nom],
        "configurations": [list(q) for q in params.Q],
        "measured_positions": [list(p) for p in params.y],
        "noise": {"sigma_p": params.sigma, "rounding": 10.0 ** -DIGITS_Y},
        "held_joint": params.held,
        "model": "p = sum_i a_i (cos theta_1..i, sin theta_1..i), theta_1..i = beta + sum_{j<=i} (q_j + dtheta_j)",
        "Dp": "p_measured - p(q; phi_nom)",
        "step": "Dphi = pinv(Phi) Dp over the stacked data, the minimum-norm least-squares solution; Phi at phi_nom",
        "rank_threshold": "singular values above 1e-9 times the largest",
        "asked_configuration": 1,
        "figure_alt": words.figure_alt(params),
    }
    return d


def variant(seed: int, params: Params, solution: Solution, checks) -> Variant:
    return worded(KEY, seed, words, params, solution, checks, data(params, solution), _answers(params, solution))
