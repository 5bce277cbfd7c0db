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
from helpers.exercises.variant import Variant
from helpers.exercises.wording import matrix, num, row, vector, verified_list
from helpers.grading.answer import Check, number_answer, vector_answer
from helpers.grading.mistakes import with_mistakes

KEY = "ex12"
TITLE = "Kinematic calibration of a planar arm"
KINDS = ("offsets", "base", "held")
NOISE_LEVELS = (0.0002, 0.0005, 0.001)   # [m] the stated noise, when there is one
DIGITS_Q = 2                             # joint readings printed with 2 decimals [rad]
DIGITS_Y = 4                             # measured positions printed with 4 decimals [m] (0.1 mm)
MIN_SINGULAR = 0.05                      # smallest nonzero singular value / largest of the stacked Phi
GAP = 1e-12                              # the "zero" singular values below this times the largest
NEW_CONFIGURATIONS = 20                  # the predictions compared at new configurations
JACOBIAN_BOUND = 1e-8
STEP_BOUND = 1e-10
LS_BOUND = 1e-7
MARGIN = 3.0                             # the true-parameter bound: MARGIN x the linear propagation of the errors
ATOL = 1e-5
SYMBOLS = {"a": "a", "dtheta": r"\delta\theta", "beta": r"\beta"}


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
# Answers, data, title, statement, figure
# ---------------------------------------------------------------------------------------------------
def tex_name(name: str) -> str:
    """a_1 -> a_1, dtheta_2 -> \\delta\\theta_2, beta -> \\beta."""
    if name == "beta":
        return r"\beta"
    base, i = name.split("_")
    return f"{SYMBOLS[base]}_{i}"


def plain_name(name: str) -> str:
    return name.replace("dtheta", "δθ").replace("beta", "β")


def order(setup: cal.Setup) -> str:
    return "(" + ", ".join(plain_name(x) for x in setup.names) + ")"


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


def title(params: Params) -> str:
    what = {"offsets": "lengths and offsets", "base": "lengths, offsets and base rotation",
            "held": f"joint {params.held} held"}[params.kind]
    noise = "noise-free" if params.sigma == 0 else f"noise {params.sigma * 1000:g} mm"
    return f"Calibration of a planar {params.n}R arm: {params.m} configurations, {what}, {noise}"


def figure_alt(params: Params) -> str:
    return (f"The nominal {params.n}R arm (links {', '.join(f'{a:g}' for a in params.a_nom)} m) drawn faintly at "
            f"each of the {params.m} measured configurations, with the measured end-effector positions as crosses "
            "and the nominal model's positions as circles, joined by the residual segments Δp.")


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
        "figure_alt": figure_alt(params),
    }
    return d


def _table(params: Params) -> list[str]:
    n = params.n
    head = "| $k$ | " + " | ".join(f"$q_{i}$ [rad]" for i in range(1, n + 1)) + " | $p_x$ [m] | $p_y$ [m] |"
    lines = [head, "|" + "---|" * (n + 3)]
    for k, (q, p) in enumerate(zip(params.Q, params.y), start=1):
        lines.append(f"| {k} | " + " | ".join(num(x, DIGITS_Q) for x in q) + " | "
                     + " | ".join(num(x, DIGITS_Y) for x in p) + " |")
    return lines


def statement(params: Params, sol: Solution) -> str:
    setup, n = params.setup, params.n
    names = ", ".join(tex_name(x) for x in setup.names)
    a_text = ", ".join(f"a_{i} = {a:g}" for i, a in enumerate(params.a_nom, start=1))
    d_text = ("all joint offsets $\\delta\\theta_i = 0$" if not any(params.dtheta_nom) else
              "joint offsets $" + ", ".join(f"\\delta\\theta_{i} = {d:g}" for i, d in enumerate(params.dtheta_nom, 1))
              + "$ rad")
    base = (" The sensor's frame may also be rotated about joint 1's axis by an unknown angle $\\beta$ (nominal "
            "$\\beta = 0$), which is calibrated too." if setup.base_rotation else "")
    noise = ("The measurements are noise-free apart from their rounding to 0.1 mm." if params.sigma == 0 else
             f"The measurements carry independent Gaussian noise of standard deviation $\\sigma = {params.sigma * 1000:g}$ mm "
             "on each coordinate, and are rounded to 0.1 mm.")
    held = (f" (Joint {params.held} was at the same reading in every measurement.)" if params.held else "")
    lines = [
        f"A planar {n}R arm has joint readings ${', '.join(f'q_{i}' for i in range(1, n + 1))}$ [rad], but the true "
        "angle of joint $i$ is "
        f"$q_i + \\delta\\theta_i$ (an offset of the encoder's zero), and its true link lengths $a_i$ [m] differ from "
        f"the drawing's. Its base (joint 1) is at the origin of the sensor's frame, and the end-effector position is",
        "",
        r"$$ \boldsymbol p(\boldsymbol q;\boldsymbol\varphi) = \sum_{i=1}^{" + str(n) + r"} a_i\begin{pmatrix}\cos\theta_{1..i}\\ "
        r"\sin\theta_{1..i}\end{pmatrix},\qquad \theta_{1..i} = " + (r"\beta + " if setup.base_rotation else "")
        + r"\sum_{j\le i}(q_j + \delta\theta_j). $$",
        "",
        f"The nominal parameters are ${a_text}$ m and {d_text}.{base} The parameter vector is, in this order,",
        "",
        f"$$ \\boldsymbol\\varphi = ({names}) \\quad (P = {setup.size}\\text{{ entries}}). $$",
        "",
        f"The end-effector position was measured at {params.m} configurations.{held} {noise}",
        "",
        *_table(params),
        "",
        "Use the identification Jacobian $\\boldsymbol\\Phi(\\boldsymbol q) = \\partial\\boldsymbol p/\\partial\\boldsymbol\\varphi$ "
        "**evaluated at the nominal parameters**, the residual $\\Delta\\boldsymbol p = \\boldsymbol p_{measured} - "
        "\\boldsymbol p(\\boldsymbol q;\\boldsymbol\\varphi_{nom})$, and stack the configurations in the order of the table "
        "($\\Delta\\boldsymbol p$ and $\\boldsymbol\\Phi$ of configuration 1 first).",
        "",
        "Asked (give 4 significant digits; lengths in m, angles in rad; vectors in the order of $\\boldsymbol\\varphi$):",
        "",
        f"1. the $2\\times{setup.size}$ matrix $\\boldsymbol\\Phi(\\boldsymbol q^{{(1)}};\\boldsymbol\\varphi_{{nom}})$ at "
        "configuration 1, row by row (the $p_x$ row first), its columns in the order of $\\boldsymbol\\varphi$;",
        "2. the residual $\\Delta\\boldsymbol p^{(1)}$ [m] at configuration 1;",
        f"3. the least-squares correction step $\\Delta\\boldsymbol\\varphi = \\boldsymbol\\Phi^\\#\\Delta\\boldsymbol p$ of the "
        f"stacked data ($\\boldsymbol\\Phi$ is ${2 * params.m}\\times{setup.size}$, $\\boldsymbol\\Phi^\\#$ its Moore-Penrose "
        "pseudoinverse: if $\\boldsymbol\\Phi$ is rank deficient, the **minimum-norm** least-squares solution);",
        "4. the corrected parameters $\\boldsymbol\\varphi_{nom} + \\Delta\\boldsymbol\\varphi$ (one step);",
        "5. the rank of the stacked $\\boldsymbol\\Phi$ (singular values below $10^{-9}$ times the largest count as zero).",
        "",
        "(The figure shows the nominal arm at each configuration, the measured positions and the nominal model's.)",
    ]
    return "\n".join(lines) + "\n"


def _vec(v, digits=5) -> str:
    return vector(v, digits)


def solution_text(params: Params, sol: Solution, checks=()) -> str:
    setup, step, idf = params.setup, sol.step, sol.result.identifiability
    est = sol.result.calibration
    n = params.n
    names = ", ".join(tex_name(x) for x in setup.names)
    cols = [r"\frac{\partial\boldsymbol p}{\partial a_i} = \begin{pmatrix}\cos\theta_{1..i}\\ \sin\theta_{1..i}\end{pmatrix}",
            r"\frac{\partial\boldsymbol p}{\partial\delta\theta_i} = \sum_{j\ge i} a_j\begin{pmatrix}-\sin\theta_{1..j}\\ "
            r"\cos\theta_{1..j}\end{pmatrix}"]
    if setup.base_rotation:
        cols.append(r"\frac{\partial\boldsymbol p}{\partial\beta} = \frac{\partial\boldsymbol p}{\partial\delta\theta_1}")
    theta = cal.angles(params.Q[0], params.phi_nom, setup)
    p1 = cal.direct_kinematics(params.Q[0], params.phi_nom, setup)
    lines = [
        "**1.** Differentiating $\\boldsymbol p$ (the offset column $i$ is $\\boldsymbol z\\times(\\boldsymbol p - \\boldsymbol p_{i-1})$, "
        "the turn of the arm beyond joint $i$):",
        "",
        "$$ " + ",\\qquad ".join(cols) + ". $$",
        "",
        f"At configuration 1 with the nominal parameters $\\theta_{{1..i}} = {row(theta)}$ rad, so",
        "",
        f"$$ \\boldsymbol\\Phi(\\boldsymbol q^{{(1)}}) = {matrix(sol.Phi1)} $$",
        "",
        f"(columns ${names}$).",
        "",
        f"**2.** $\\boldsymbol p(\\boldsymbol q^{{(1)}};\\boldsymbol\\varphi_{{nom}}) = {row(p1, 5)}$ m, so "
        f"$\\Delta\\boldsymbol p^{{(1)}} = {row(params.y[0], DIGITS_Y)} - {row(p1, 5)} = {_vec(sol.Dp1)}$ m.",
        "",
        f"**3.** Stacking the {params.m} configurations: $\\boldsymbol\\Phi$ is ${2 * params.m}\\times{setup.size}$, "
        f"$\\Delta\\boldsymbol p = {_vec(step.Dp)}$ m, and",
        "",
        f"$$ \\Delta\\boldsymbol\\varphi = \\boldsymbol\\Phi^\\#\\Delta\\boldsymbol p = {_vec(step.Dphi, 6)} $$",
        "",
    ]
    if idf.identifiable:
        lines.append("($\\boldsymbol\\Phi$ has full column rank: $\\boldsymbol\\Phi^\\# = (\\boldsymbol\\Phi^T\\boldsymbol\\Phi)^{-1}"
                     "\\boldsymbol\\Phi^T$, the normal equations.)")
    else:
        lines.append("($\\boldsymbol\\Phi$ is rank deficient: among the least-squares solutions, the pseudoinverse gives the one of "
                     "minimum norm, with no component along the unidentifiable directions below.)")
    lines += [
        "",
        f"**4.** $\\boldsymbol\\varphi_{{nom}} + \\Delta\\boldsymbol\\varphi = {_vec(step.phi, 6)}$. The residual norm "
        f"$|\\Delta\\boldsymbol p|$ drops from {num(step.residual_before * 1000, 3)} mm to {num(step.residual_after * 1000, 3)} mm "
        f"(by the kinematics, not the linearization). Iterating the step (Gauss-Newton, {est.iterations} steps) reaches "
        f"$\\boldsymbol\\varphi = {_vec(est.phi, 6)}$ with residual {num(est.residual_norms[-1] * 1000, 4)} mm; the "
        f"measurements were generated from $\\boldsymbol\\varphi_{{true}} = {_vec(params.phi_true, 6)}$.",
        "",
        f"**5.** $\\operatorname{{rank}}\\boldsymbol\\Phi = {idf.rank}$ of $P = {setup.size}$.",
    ]
    if idf.identifiable:
        lines[-1] += " Every parameter is identifiable from these data."
    else:
        lines[-1] += (f" The null space has dimension {setup.size - idf.rank}; the combinations that change no measurement "
                     "(to first order) are")
        lines.append("")
        for name, reason in zip(idf.names, idf.reasons):
            lines.append(f"- ${_tex_combination(name)}$: {reason}.")
        lines.append("")
        if setup.base_rotation:
            lines.append("Only $\\beta + \\delta\\theta_1$ is determined: the minimum-norm step shares its correction equally "
                         f"between $\\beta$ and $\\delta\\theta_1$ ({num(step.Dphi[setup.index('beta')], 6)} rad each).")
        if params.held:
            lines.append(f"With joint {params.held} never moved, the data determine the arm only at configurations with "
                         f"$q_{params.held} = {params.Q[0][params.held - 1]:g}$ rad; measure with joint {params.held} at "
                         "other angles to identify every parameter.")
    lines.append("")
    if checks:
        lines.append(verified_list(checks))
    return "\n".join(lines)


def _tex_combination(name: str) -> str:
    out = name
    for plain, tex in (("dtheta_", r"\delta\theta_"), ("beta", r"\beta")):
        out = out.replace(plain, tex)
    return out


def draw_figure(fig, params: Params) -> None:
    """The nominal arm at every configuration, the measured and the nominal end-effector positions."""
    from helpers.ui.drawing import draw_base

    ax = fig.add_subplot()
    setup = params.setup
    nom = cal.stacked_kinematics(params.Q, params.phi_nom, setup)
    y = np.array(params.y)
    for k, q in enumerate(params.Q):
        theta = cal.angles(q, params.phi_nom, setup)
        pts = np.vstack([np.zeros(2), np.cumsum(np.column_stack([np.array(params.a_nom) * np.cos(theta),
                                                                  np.array(params.a_nom) * np.sin(theta)]), axis=0)])
        ax.plot(pts[:, 0], pts[:, 1], color="#1f4e79", lw=3, alpha=0.35, solid_capstyle="round", zorder=2)
        ax.plot(pts[:-1, 0], pts[:-1, 1], "o", ms=5, mfc="white", mec="#1f4e79", alpha=0.6, zorder=3)
        ax.plot([nom[k, 0], y[k, 0]], [nom[k, 1], y[k, 1]], color="#c0392b", lw=1.2, zorder=4)
        ax.annotate(f"{k + 1}", y[k], xytext=(5, 5), textcoords="offset points", fontsize=9)
    ax.plot(nom[:, 0], nom[:, 1], "o", ms=6, mfc="none", mec="#566573", ls="none", zorder=5, label="nominal model")
    ax.plot(y[:, 0], y[:, 1], "x", ms=8, mew=2, color="#c0392b", ls="none", zorder=6, label="measured")
    draw_base(ax, size=0.08)
    reach = sum(params.a_nom) * 1.1
    ax.set(xlim=(-reach, reach), ylim=(-reach, reach), xlabel="$x$ [m]", ylabel="$y$ [m]", aspect="equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8, framealpha=0.9)


def variant(seed: int, params: Params, solution: Solution, checks) -> Variant:
    def figure(fig):
        draw_figure(fig, params)

    figure.alt = figure_alt(params)
    return Variant(KEY, seed, title(params), data(params, solution), statement(params, solution),
                   solution_text(params, solution, checks), _answers(params, solution), tuple(checks),
                   draw_figure=figure)
