"""Family ex15: image-based visual servoing (IBVS) of point features with a pinhole camera.

The mathematics is ``helpers.robots.camera`` (the pinhole, the pose, the camera on a planar arm) and
``helpers.control.visual_servoing`` (the interaction matrix, the law v_c = -lambda Lhat^+ e, the closed
loops, the checks and the typical mistakes). Conventions, said in every statement: the points are fixed in
the world and the camera moves; the features are the normalized coordinates x = X/Z, y = Y/Z of the points
in the camera frame, stacked s = (x_1, y_1, ..., x_N, y_N); e = s - s_d; v_c = (v, omega) is the camera's
velocity **in the camera frame** (v in m/s, omega in rad/s) and sdot = L v_c; Lhat^+ is the Moore-Penrose
pseudoinverse.

Two setups are drawn:

* **a free camera** (3 or 4 points): given the intrinsics, the current pixels and depths Z, the desired
  pixels and the goal's depths Z_d, and lambda. Asked: the normalized features of one point, its 2 x 6
  interaction matrix, the rank of the stacked L (of all points, or of the first two), the camera velocity
  of the law with the true depths, and with the depths taken at the goal: Lhat = L(s, Z_d) or
  Lhat = L(s_d, Z_d) (the statement says which).
* **a camera on a planar nR arm** (n = 2 or 3, looking down, ``camera.CameraArm``; 1 or 2 points on the
  table): given the arm, q, q_d (the desired image is the one seen at q_d), the world points and lambda.
  Asked: the features and the interaction matrix of one point at q, the rank of L ^cJ(q), the joint
  velocity qd = -lambda (L ^cJ)^+ e and the camera velocity ^cJ qd it gives.

Verified, independently of the library's formulas for L and ^cJ:

- L (and every Lhat) against central differences of the projection under small camera motions (the pose
  moved by the SE(3) exponential, ``camera.move``); the library's own ``check_interaction_matrix`` too;
- the rank by the SVD of that finite-difference matrix, and each velocity against ``numpy.linalg.lstsq``
  (least squares, not the library's SVD pseudoinverse) on the finite-difference matrix;
- the closed loop by ``solve_ivp`` (``simulate`` / ``simulate_arm``): with the true depths and 3 points
  (L square) e(t) = e(0) e^{-lambda t} exactly; with 4 points (L 8 x 6) |e| never increases and the run
  converges, the exponential holding only asymptotically (the deviation is printed); with the goal's
  depths the run converges too but is not exponential (its deviation is at least ``NOT_EXPONENTIAL``);
- for the arm: ^cJ against central differences of the camera pose (``check_camera_jacobian``), v_c against
  the body twist of the pose moved along qd, qd against least squares on d s/d q by finite differences of the
  projection, and the closed loop (1 point: exactly exponential; 2 points: |e| non-increasing, converging).

The free camera's goal pose, which the statement does not give, is found from the data alone (``goal_pose``:
the rigid motion between the back-projected current and goal points, then Gauss-Newton on the reprojection),
so the simulations run on the scene the statement describes; the goal pixels are rounded to 0.01 px, so with 4
points the goal image is reachable to that rounding only (the residual is printed).

Rejected: a point outside the image at the start or the goal, an ill-conditioned L (3 points near the
singular cylinder) or L ^cJ (an arm near a singularity), a run that fails, leaves the image or stalls,
an estimated-depth run that is indistinguishable from the exponential, or an estimated-depth velocity that
reads as the true-depth one.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from helpers.control import visual_servoing as vs
from helpers.exercises.variant import Variant, worded
from helpers.statements import visual_servoing as words
from helpers.statements.visual_servoing import ESTIMATE_TEXT, ESTIMATES
from helpers.grading.answer import Check, number_answer, vector_answer
from helpers.grading.check import reads_as_right
from helpers.grading.mistakes import with_mistakes
from helpers.robots import camera as cam

KEY = "ex15"
TITLE = "Image-based visual servoing of point features"
DRAWN_ESTIMATES = ("current_goal_Z", "desired")   # the estimates of question 5 a draw chooses among (control.visual_servoing's names)
IMAGES = ((320.0, 240.0), (400.0, 300.0), (640.0, 360.0), (640.0, 480.0))   # principal points (u0, v0) [px]
MARGIN = 0.05              # a point within 5 % of the image's border counts as outside
MAX_CONDITION = 150.0      # cond(L) (free camera) or cond(L ^cJ) (arm) above this: too close to a singularity
SETTLE = 8.0               # a run lasts SETTLE / lambda (|e| falls to e^-8 = 3e-4 when exponential)
SAMPLES = 81
FD_STEP = 1e-6
FD_BOUND = 1e-7            # |L - L_fd|
LSTSQ_BOUND = 1e-7         # |v_c - v_lstsq| / |v_c|
EXACT_BOUND = 1e-6         # exponential deviation of a run that must be exactly exponential
INCREASE_BOUND = 1e-9      # the largest relative increase of |e| between samples of a true-depth run
CONVERGED = 2e-3           # |e(t_f)| / |e(0)| of a run that must converge
NOT_EXPONENTIAL = 1e-2     # the least exponential deviation of an estimated-depth run
VC_NOTE = "v_c = (v_x, v_y, v_z, ω_x, ω_y, ω_z) in the camera frame: v in m/s, ω in rad/s"


@dataclass(frozen=True)
class CameraParams:
    """A free camera: statement data, pixels and metres."""

    intrinsics: tuple[float, float, float, float]          # f_x, f_y, u0, v0 [px]
    pixels: tuple[tuple[float, float], ...]                # the current (u_i, v_i) [px]
    depths: tuple[float, ...]                              # the current Z_i [m]
    goal_pixels: tuple[tuple[float, float], ...]           # the desired (u_i, v_i) [px]
    goal_depths: tuple[float, ...]                         # Z_d,i at the goal [m]
    lam: float
    point: int                                             # the point asked about (0-based)
    rank_points: int                                       # the rank asked is that of the first rank_points points
    estimate: str                                          # "current_goal_Z" or "desired"

    @property
    def K(self) -> cam.Intrinsics:
        return cam.Intrinsics(*self.intrinsics)

    @property
    def N(self) -> int:
        return len(self.depths)


@dataclass(frozen=True)
class ArmParams:
    """A downward camera at the tip of a planar nR arm: statement data, SI units (angles in rad)."""

    intrinsics: tuple[float, float, float, float]
    lengths: tuple[float, ...]
    height: float
    q: tuple[float, ...]
    q_d: tuple[float, ...]
    points: tuple[tuple[float, float, float], ...]         # world points (X_w, Y_w, Z_w) [m]
    lam: float
    point: int

    @property
    def K(self) -> cam.Intrinsics:
        return cam.Intrinsics(*self.intrinsics)

    @property
    def arm(self) -> cam.CameraArm:
        return cam.CameraArm(self.lengths, self.height)

    @property
    def N(self) -> int:
        return len(self.points)


def _r(x, digits=2) -> float:
    return float(round(float(x), digits))


def _intrinsics(rng) -> tuple[float, float, float, float]:
    u0, v0 = IMAGES[int(rng.integers(0, len(IMAGES)))]
    f_x = float(50 * rng.integers(10, 21))
    f_y = f_x + float(10 * rng.choice([-3, -2, -1, 0, 0, 0, 1, 2, 3]))
    return f_x, f_y, u0, v0


def draw(rng: np.random.Generator):
    return _draw_arm(rng) if rng.random() < 0.3 else _draw_camera(rng)


def _draw_camera(rng) -> CameraParams:
    K = _intrinsics(rng)
    f_x, f_y, u0, v0 = K
    N = int(rng.choice([3, 3, 4]))
    centre = np.array([u0, v0]) * (1 + rng.uniform(-0.1, 0.1, 2))
    radius = rng.uniform(0.4, 0.7) * min(u0, v0)
    phase = rng.uniform(0, 2 * math.pi)
    angles = phase + 2 * math.pi * np.arange(N) / N + rng.uniform(-0.35, 0.35, N)
    pix = centre + radius * np.column_stack([np.cos(angles), np.sin(angles)]) * rng.uniform(0.8, 1.2, (N, 1))
    pixels = tuple((_r(u, 1), _r(v, 1)) for u, v in pix)
    Z0 = rng.uniform(0.5, 1.2)
    depths = tuple(_r(Z0 + rng.uniform(-0.12, 0.12)) for _ in range(N))
    # the goal: the camera moved by a twist (mostly a rotation about the optical axis and a translation)
    sign = rng.choice([-1.0, 1.0])
    twist = np.array([rng.uniform(-0.12, 0.12) * Z0, rng.uniform(-0.12, 0.12) * Z0, rng.uniform(-0.25, 0.25) * Z0,
                      rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15), sign * rng.uniform(0.15, 0.7)])
    P_w = _back_project(pixels, depths, cam.Intrinsics(*K))
    try:
        s_d, Z_d = vs.features_at(cam.move(_identity(), twist, 1.0), P_w)
    except ValueError:
        s_d, Z_d = np.zeros(2 * N), np.full(N, 1.0)   # a point behind the goal camera: rejected below
        s_d[0] = 1e3
    goal = cam.to_pixels(s_d, cam.Intrinsics(*K)).reshape(-1, 2)
    return CameraParams(K, pixels, depths, tuple((_r(u), _r(v)) for u, v in goal), tuple(_r(z, 3) for z in Z_d),
                        _r(rng.choice([0.5, 0.8, 1.0, 1.2, 1.5, 2.0]), 1), int(rng.integers(0, N)),
                        int(rng.choice([2, N])), str(rng.choice(DRAWN_ESTIMATES)))


def _draw_arm(rng) -> ArmParams:
    K = _intrinsics(rng)
    n = int(rng.choice([2, 3]))
    lengths = tuple(_r(rng.uniform(0.3, 0.6)) for _ in range(n))
    height = _r(rng.uniform(0.5, 1.0))
    q_d = np.concatenate([[rng.uniform(-math.pi, math.pi)], rng.choice([-1, 1]) * rng.uniform(0.4, 2.2, 1),
                          rng.uniform(-1.5, 1.5, n - 2)])
    q_d = np.array([_r(x, 3) for x in q_d])
    q = np.array([_r(x + rng.uniform(-0.2, 0.2), 3) for x in q_d])
    N = int(rng.choice([1, 2]))
    arm = cam.CameraArm(lengths, height)
    pose_d = arm.pose(q_d)
    pts = []
    for i in range(N):
        Z_w = _r(rng.choice([0.0, 0.0, 0.05, 0.1, 0.15]))
        Z = height - Z_w
        xy = rng.uniform(-0.25, 0.25, 2) * np.array(K[2:]) / np.array(K[:2])   # within half the image
        P = pose_d.R @ np.array([xy[0] * Z, xy[1] * Z, Z]) + pose_d.p
        pts.append((_r(P[0], 3), _r(P[1], 3), Z_w))
    return ArmParams(K, lengths, height, tuple(float(x) for x in q), tuple(float(x) for x in q_d), tuple(pts),
                     _r(rng.choice([0.5, 0.8, 1.0, 1.2, 1.5, 2.0]), 1), int(rng.integers(0, N)))


def _identity() -> cam.Pose:
    return cam.Pose(np.eye(3), np.zeros(3))


def _back_project(pixels, depths, K: cam.Intrinsics) -> np.ndarray:
    """The points P = (x Z, y Z, Z) of the camera frame from their pixels and depths."""
    xy = cam.to_normalized(np.ravel(pixels), K).reshape(-1, 2)
    Z = np.asarray(depths, dtype=float)
    return np.column_stack([xy * Z[:, None], Z])


def world_points(params: CameraParams) -> np.ndarray:
    """The scene of the statement: the points in the world frame = the current camera frame (pose0 = I)."""
    return _back_project(params.pixels, params.depths, params.K)


@lru_cache(maxsize=256)
def goal_pose(params: CameraParams) -> cam.Pose:
    """The goal pose from the data alone: the rigid motion (Kabsch) taking the back-projected goal points
    onto the current ones, refined by Gauss-Newton on the reprojection s(pose) = s_d (v = -L^+ (s - s_d),
    pose <- pose exp([v]^)): exact for 3 points, least squares for 4 (the goal pixels are rounded)."""
    P = world_points(params)
    P_d = _back_project(params.goal_pixels, params.goal_depths, params.K)
    c, c_d = P.mean(axis=0), P_d.mean(axis=0)
    U, _, Vt = np.linalg.svd((P_d - c_d).T @ (P - c))
    D = np.diag([1.0, 1.0, float(np.sign(np.linalg.det(Vt.T @ U.T)))])
    R = Vt.T @ D @ U.T                                   # P_i = R P_d,i + p
    pose = cam.Pose(R, c - R @ c_d)
    s_d = cam.to_normalized(np.ravel(params.goal_pixels), params.K)
    for _ in range(12):
        s, Z = vs.features_at(pose, P)
        step = vs.solve(s, Z, s_d, Z, 1.0)
        pose = cam.move(pose, step.v_c, 1.0)
        if np.abs(step.v_c).max() < 1e-15:
            break
    return pose


def goal_residual(params: CameraParams) -> float:
    """max |s(goal pose) - s_d| in pixels: how well the rounded goal image is reachable."""
    s, _ = vs.features_at(goal_pose(params), world_points(params))
    return float(np.abs(cam.to_pixels(s, params.K) - np.ravel(params.goal_pixels)).max())


def _in_image(pix, K: cam.Intrinsics) -> bool:
    uv = np.reshape(pix, (-1, 2))
    w, h = 2 * K.u0, 2 * K.v0
    return bool(((uv[:, 0] > MARGIN * w) & (uv[:, 0] < (1 - MARGIN) * w)
                 & (uv[:, 1] > MARGIN * h) & (uv[:, 1] < (1 - MARGIN) * h)).all())


def _leaves_image(run, K: cam.Intrinsics) -> bool:
    uv = vs.image_trajectories(run, K).reshape(-1, 2)
    return bool((uv[:, 0] < 0).any() or (uv[:, 0] > 2 * K.u0).any() or (uv[:, 1] < 0).any() or (uv[:, 1] > 2 * K.v0).any())


def reject(params) -> str | None:
    return _reject_arm(params) if isinstance(params, ArmParams) else _reject_camera(params)


def _reject_camera(params: CameraParams) -> str | None:
    K = params.K
    if not _in_image(params.pixels, K):
        return "a point of the current image is outside the image (or within 5 % of its border)"
    if not _in_image(params.goal_pixels, K) or min(params.goal_depths) < 0.2:
        return "a point of the goal image is outside the image (or within 5 % of its border), or too close"
    s, s_d = _features(params)
    for name, L in (("the current", vs.interaction_matrix(s, params.depths)),
                    ("the goal", vs.interaction_matrix(s_d, params.goal_depths))):
        sv = np.linalg.svd(L, compute_uv=False)
        if sv[0] / sv[-1] > MAX_CONDITION:
            return f"{name} L is ill-conditioned (cond {sv[0] / sv[-1]:.0f} > {MAX_CONDITION:g}): too close to a singularity"
    if goal_residual(params) > 0.02:
        return f"the goal image is not reachable (residual {goal_residual(params):.3f} px)"
    sol = solve(params)
    if reads_as_right(vector_answer("v", "", sol.step.v_c), sol.step_est.v_c):
        return "the goal depths give the same camera velocity as the true ones to 3 digits"
    try:
        runs = _runs(params)
    except RuntimeError as exc:
        return f"a closed-loop run fails: {exc}"
    for name, run in runs.items():
        if vs.convergence_ratio(run) > CONVERGED:
            return f"the {name} run stalls (|e(t_f)|/|e(0)| = {vs.convergence_ratio(run):.1e})"
        if _leaves_image(run, K):
            return f"a point leaves the image during the {name} run"
    if vs.exponential_deviation(runs["estimated-depth"]) < NOT_EXPONENTIAL:
        return "the estimated-depth run is indistinguishable from the exponential"
    return None


def _reject_arm(params: ArmParams) -> str | None:
    arm, K = params.arm, params.K
    P = np.array(params.points)
    for name, q in (("q", params.q), ("q_d", params.q_d)):
        s, _ = vs.features_at(arm.pose(q), P)
        if not _in_image(cam.to_pixels(s, K), K):
            return f"a point is outside the image at {name} (or within 5 % of its border)"
    step = vs.solve_arm(arm, params.q, params.q_d, P, params.lam)
    sv = np.linalg.svd(step.LJ, compute_uv=False)
    if sv[-1] < 1e-12 or sv[0] / sv[-1] > MAX_CONDITION:
        return f"L cJ is ill-conditioned (cond {sv[0] / max(sv[-1], 1e-300):.0f}): the arm is near a singularity"
    try:
        run = arm_run(params)
    except RuntimeError as exc:
        return f"the closed-loop run fails: {exc}"
    if vs.convergence_ratio(run) > CONVERGED:
        return f"the run stalls (|e(t_f)|/|e(0)| = {vs.convergence_ratio(run):.1e})"
    if _leaves_image(run, K):
        return "a point leaves the image during the run"
    return None


# ---------------------------------------------------------------------------------------------------
# Solution
# ---------------------------------------------------------------------------------------------------
@dataclass
class Solution:
    features: np.ndarray          # (x_k, y_k) of the point asked
    L_point: np.ndarray           # its 2 x 6 interaction matrix
    rank: int
    step: object                  # vs.ServoStep (free camera) or vs.ArmStep (arm), the true depths
    step_est: object | None       # the free camera's estimated-depth ServoStep
    mistakes: dict


def _features(params: CameraParams) -> tuple[np.ndarray, np.ndarray]:
    K = params.K
    return cam.to_normalized(np.ravel(params.pixels), K), cam.to_normalized(np.ravel(params.goal_pixels), K)


def solve(params):
    return _solve_arm(params) if isinstance(params, ArmParams) else _solve_camera(params)


def _point_rows(L: np.ndarray, k: int) -> np.ndarray:
    return L[2 * k:2 * k + 2]


def _solve_camera(params: CameraParams) -> Solution:
    K, k, lam = params.K, params.point, params.lam
    s, s_d = _features(params)
    Z, Z_d = np.array(params.depths), np.array(params.goal_depths)
    step = vs.solve(s, Z, s_d, Z_d, lam, "current")
    step_est = vs.solve(s, Z, s_d, Z_d, lam, params.estimate)
    m = params.rank_points
    rank = vs.rank(vs.interaction_matrix(s[:2 * m], Z[:m]))
    wrong = {}
    for variant in ("current", params.estimate):
        wrong[variant] = {
            "translation_sign": vs.mistake_translation_sign(s, Z, s_d, Z_d, lam, variant),
            "row_sign": vs.mistake_row_sign(s, Z, s_d, Z_d, lam, variant, row=1),
            "unit_depths": vs.mistake_unit_depths(s, Z, s_d, Z_d, lam, variant),
            "transpose": vs.mistake_transpose(s, Z, s_d, Z_d, lam, variant),
            "law_sign": vs.mistake_law_sign(s, Z, s_d, Z_d, lam, variant),
            "pixels": vs.mistake_pixels(s, Z, s_d, Z_d, lam, K, variant),
        }
    other = "desired" if params.estimate == "current_goal_Z" else "current_goal_Z"
    uv = np.array(params.pixels[k])
    mistakes = {
        "features": (("principal_point", "the principal point is not subtracted: x = u/f_x, y = v/f_y in place of "
                      "x = (u − u0)/f_x, y = (v − v0)/f_y",
                      cam.to_normalized(uv, cam.Intrinsics(K.f_x, K.f_y, 0.0, 0.0))),
                     ("focal_swapped", "f_x and f_y are swapped: x = (u − u0)/f_y, y = (v − v0)/f_x",
                      cam.to_normalized(uv, cam.Intrinsics(K.f_y, K.f_x, K.u0, K.v0))),
                     ("metric", "these are the metric coordinates X = x Z, Y = y Z: the features are x = X/Z, y = Y/Z",
                      s[2 * k:2 * k + 2] * Z[k])),
        "L_point": tuple((name, message, _point_rows(wrong["current"][name].L_hat, k)) for name, message in (
            ("translation_sign", "the translational columns have the wrong sign (the point's velocity taken as +v): "
             "L′ = [[+1/Z, 0, −x/Z, …], [0, +1/Z, −y/Z, …]]; for points fixed in the world Ṗ = −v − ω × P"),
            ("row_sign", "the y row has the wrong sign: L′ = [[…], [0, +1/Z, −y/Z, −(1 + y²), x y, x]]"),
            ("unit_depths", "the depth is taken as Z = 1: L(x, y, 1) in place of L(x, y, Z)"),
            ("pixels", "pixels are used for (x, y): L(u, v, Z) in place of L(x, y, Z) with the normalized coordinates"))),
        "rank": (("rows", "this is the number of rows 2N: the rank of a 2N × 6 matrix is at most 6", 2 * m),
                 ("full", "a matrix of 6 columns does not always have rank 6: each point gives 2 rows, so 2 points "
                  "give at most 4", 6)),
        "v_c": _velocity_mistakes(wrong["current"], "L̂ = L(s, Z)"),
        "v_c_est": _velocity_mistakes(wrong[params.estimate], f"L̂ = {ESTIMATE_TEXT[params.estimate]}") + (
            ("true_depths", "this is the law with the true current depths, L̂ = L(s, Z): the question takes the goal's "
             f"depths, L̂ = {ESTIMATE_TEXT[params.estimate]}", step.v_c),
            ("other_estimate", f"this is the law with L̂ = {ESTIMATE_TEXT[other]}: the question takes "
             f"L̂ = {ESTIMATE_TEXT[params.estimate]}", vs.solve(s, Z, s_d, Z_d, lam, other).v_c)),
    }
    return Solution(s[2 * k:2 * k + 2].copy(), _point_rows(step.L, k).copy(), rank, step, step_est, mistakes)


def _velocity_mistakes(wrong: dict, law: str) -> tuple:
    return (("translation_sign", f"the translational part of L has the wrong sign (the points' velocity taken as +v), "
             f"then v_c = −λ L̂′⁺ e with {law}", wrong["translation_sign"].v_c),
            ("row_sign", f"the y row of each point's L has the wrong sign, then v_c = −λ L̂′⁺ e with {law}",
             wrong["row_sign"].v_c),
            ("unit_depths", "every depth is taken as 1: v_c = −λ L̂(Z = 1)⁺ e", wrong["unit_depths"].v_c),
            ("transpose", f"L̂ᵀ is used in place of the pseudoinverse: v_c = −λ L̂ᵀ e with {law}", wrong["transpose"].v_c),
            ("law_sign", "the error is taken as s_d − s: v_c = +λ L̂⁺ e, which drives the features away",
             wrong["law_sign"].v_c),
            ("pixels", "pixels are used in place of normalized coordinates: L̂(u, v, Z) and e in pixels, "
             "v_c = −λ L̂(u, v, Z)⁺ (s_pix − s_d,pix)", wrong["pixels"].v_c))


def _solve_arm(params: ArmParams) -> Solution:
    arm, K, k, lam = params.arm, params.K, params.point, params.lam
    P = np.array(params.points)
    step = vs.solve_arm(arm, params.q, params.q_d, P, lam)
    s, Z, s_d, e, cJ = step.s, step.Z, step.s_d, step.e, step.cJ
    world = vs.mistake_world_jacobian(arm, params.q, params.q_d, P, lam)
    translation = vs.mistake_translation_sign(s, Z, s_d, Z, lam)
    unit = vs.mistake_unit_depths(s, Z, s_d, Z, lam)
    pixels = vs.mistake_pixels(s, Z, s_d, Z, lam, K)
    e_pix = cam.to_pixels(s, K) - cam.to_pixels(s_d, K)
    N, n = params.N, arm.n
    qd_mistakes = (
        ("world_jacobian", "the Jacobian in the world frame is used: q̇ = −λ (L ʷJ)⁺ e; the law needs the camera-frame "
         "ᶜJ = diag(Rᵀ, Rᵀ) ʷJ, since ṡ = L v_c with v_c in the camera frame", world.qd),
        ("translation_sign", "the translational part of L has the wrong sign (the point's velocity taken as +v): "
         "q̇ = −λ (L′ ᶜJ)⁺ e", vs.joint_velocity(translation.L_hat, cJ, e, lam)),
        ("unit_depths", "the depth is taken as 1: q̇ = −λ (L(s, 1) ᶜJ)⁺ e", vs.joint_velocity(unit.L_hat, cJ, e, lam)),
        ("law_sign", "the error is taken as s_d − s: q̇ = +λ (L ᶜJ)⁺ e", vs.joint_velocity(step.L_hat, cJ, -e, lam)),
        ("pixels", "pixels are used in place of normalized coordinates: q̇ = −λ (L(u, v, Z) ᶜJ)⁺ (s_pix − s_d,pix)",
         vs.joint_velocity(pixels.L_hat, cJ, e_pix, lam)),
    )
    mistakes = {
        "features": (),
        "L_point": (("translation_sign", "the translational columns have the wrong sign (the point's velocity taken as "
                     "+v): for points fixed in the world Ṗ = −v − ω × P", _point_rows(translation.L_hat, k)),
                    ("unit_depths", "the depth is taken as Z = 1: L(x, y, 1) in place of L(x, y, Z), Z = h − Z_w",
                     _point_rows(unit.L_hat, k))),
        "rank": (("rows", "this is the number of rows 2N of L ᶜJ: its rank is at most min(2N, n)", 2 * N),
                 ("columns", "this is the number of joints n: the rank of the 2N × n matrix L ᶜJ is at most min(2N, n)", n),
                 ("L_alone", "this is the rank of L alone: the law pseudo-inverts L ᶜJ, of rank at most n",
                  vs.rank(step.L))),
        "qd": qd_mistakes,
        "v_c": (("world_frame", "this is (ṗ, ω) in the world frame, ʷJ q̇: v_c is asked in the camera frame, "
                 "diag(Rᵀ, Rᵀ) ʷJ q̇", arm.world_jacobian(params.q) @ step.qd),
                ("world_jacobian", "this is ᶜJ q̇ with the q̇ of the world-frame Jacobian, q̇ = −λ (L ʷJ)⁺ e", world.v_c)),
    }
    return Solution(s[2 * k:2 * k + 2].copy(), _point_rows(step.L, k).copy(), step.rank, step, None, mistakes)


# ---------------------------------------------------------------------------------------------------
# Simulation and verification
# ---------------------------------------------------------------------------------------------------
def run_time(params) -> float:
    return SETTLE / params.lam


@lru_cache(maxsize=256)
def _runs(params: CameraParams) -> dict:
    P, pose_d = world_points(params), goal_pose(params)
    t = run_time(params)
    return {"true-depth": vs.simulate(P, _identity(), pose_d, params.lam, t, "current", samples=SAMPLES),
            "estimated-depth": vs.simulate(P, _identity(), pose_d, params.lam, t, params.estimate, samples=SAMPLES)}


def simulate(params: CameraParams, variant: str = "current", samples: int = SAMPLES):
    """The closed loop of the statement's scene (pose0 = I, the goal pose from the data) with Lhat of ``variant``."""
    return vs.simulate(world_points(params), _identity(), goal_pose(params), params.lam, run_time(params), variant,
                       samples=samples)


@lru_cache(maxsize=256)
def arm_run(params: ArmParams):
    return vs.simulate_arm(params.arm, params.q, params.q_d, np.array(params.points), params.lam, run_time(params),
                           samples=SAMPLES)


def fd_interaction(pose: cam.Pose, P_w, h: float = FD_STEP) -> np.ndarray:
    """d s / d v_c by central differences: column k is (s(T exp(h [e_k]^)) - s(T exp(-h [e_k]^))) / 2h."""
    cols = []
    for e_k in np.eye(6):
        plus = vs.features_at(cam.move(pose, e_k, h), P_w)[0]
        minus = vs.features_at(cam.move(pose, e_k, -h), P_w)[0]
        cols.append((plus - minus) / (2 * h))
    return np.column_stack(cols)


def _lstsq_velocity(A: np.ndarray, e: np.ndarray, lam: float) -> np.ndarray:
    return -lam * np.linalg.lstsq(A, e, rcond=None)[0]


def _rel(a, b) -> float:
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / max(np.abs(np.asarray(b)).max(), 1e-300))


def _fd_rank(A: np.ndarray) -> int:
    sv = np.linalg.svd(A, compute_uv=False)
    return int((sv > 1e-6 * sv[0]).sum())


def verify(params, sol: Solution) -> list[Check]:
    return _verify_arm(params, sol) if isinstance(params, ArmParams) else _verify_camera(params, sol)


def _verify_camera(params: CameraParams, sol: Solution) -> list[Check]:
    checks = []
    P, k, lam = world_points(params), params.point, params.lam
    s, s_d = _features(params)
    Z_d = np.array(params.goal_depths)
    e = s - s_d
    L_fd = fd_interaction(_identity(), P)
    err = max(float(np.abs(sol.L_point - _point_rows(L_fd, k)).max()), vs.check_interaction_matrix(_identity(), P))
    checks.append(Check("L vs finite differences", bool(err <= FD_BOUND),
                        f"point {k + 1}'s L against central differences (h = {FD_STEP:g}) of its projection under the "
                        f"six unit camera motions, and the library's check_interaction_matrix on all {params.N} points: "
                        f"max difference {err:.1e} (bound {FD_BOUND:g})", err, FD_BOUND))
    m = params.rank_points
    rank_fd = _fd_rank(L_fd[:2 * m])
    checks.append(Check("rank by the SVD of L_fd", rank_fd == sol.rank,
                        f"the finite-difference L of the first {m} points has {rank_fd} singular values above 1e-6 "
                        f"of the largest; the answer {sol.rank}", float(abs(rank_fd - sol.rank)), 0.0))
    err = _rel(sol.step.v_c, _lstsq_velocity(L_fd, e, lam))
    checks.append(Check("v_c vs least squares on L_fd", bool(err <= LSTSQ_BOUND),
                        f"−λ lstsq(L_fd, e) (numpy's least squares on the finite-difference L): max relative difference "
                        f"{err:.1e} (bound {LSTSQ_BOUND:g})", err, LSTSQ_BOUND))
    # the estimate by finite differences of a virtual scene: the points back-projected at the goal's depths
    feats = s if params.estimate == "current_goal_Z" else s_d
    virtual = np.column_stack([feats.reshape(-1, 2) * Z_d[:, None], Z_d])
    err = _rel(sol.step_est.v_c, _lstsq_velocity(fd_interaction(_identity(), virtual), e, lam))
    checks.append(Check("v_c (goal depths) vs least squares", bool(err <= LSTSQ_BOUND),
                        f"L̂ = {ESTIMATE_TEXT[params.estimate]} by central differences of the projection of the points "
                        f"placed at those features and the goal's depths, then −λ lstsq(L̂_fd, e): max relative "
                        f"difference {err:.1e} (bound {LSTSQ_BOUND:g})", err, LSTSQ_BOUND))
    runs = _runs(params)
    true, est = runs["true-depth"], runs["estimated-depth"]
    start = _rel(true.v_c[0], sol.step.v_c)
    residual = goal_residual(params)
    dev, ratio, rise = vs.exponential_deviation(true), vs.convergence_ratio(true), vs.error_norm_increase(true)
    where = (f"solve_ivp (DOP853, rtol 1e-10) of the pose from the statement's image, {true.t.size} samples over "
             f"{true.t[-1]:g} s = {SETTLE:g}/λ; its commanded v_c(0) differs from the answer by {start:.1e} (relative)")
    if params.N == 3:
        ok = dev <= EXACT_BOUND and start <= 1e-6
        checks.append(Check("exponential decrease (true depths, 3 points)", bool(ok),
                            f"{where}; L is 6 × 6, so ė = −λ e: max |e(t) − e(0)e^(−λt)| / |e(0)| = {dev:.1e} "
                            f"(bound {EXACT_BOUND:g})", dev, EXACT_BOUND))
    else:
        ok = rise <= INCREASE_BOUND and ratio <= CONVERGED and start <= 1e-3
        checks.append(Check("|e| non-increasing (true depths, 4 points)", bool(ok),
                            f"{where} (the goal pixels, rounded to 0.01 px, are reachable to {residual:.1e} px); L is "
                            f"8 × 6, ė = −λ L L⁺ e: the largest rise of |e| between samples is {rise:.1e} |e(0)| (bound "
                            f"{INCREASE_BOUND:g}), |e(t_f)|/|e(0)| = {ratio:.1e} (bound {CONVERGED:g}); the exponential "
                            f"holds only asymptotically: max |e(t) − e(0)e^(−λt)| / |e(0)| = {dev:.1e}", rise, INCREASE_BOUND))
    dev_est, ratio_est = vs.exponential_deviation(est), vs.convergence_ratio(est)
    start = _rel(est.v_c[0], sol.step_est.v_c)
    ok = ratio_est <= CONVERGED and dev_est >= NOT_EXPONENTIAL
    checks.append(Check("goal depths: converges, not exponentially", bool(ok),
                        f"the same run with L̂ = {ESTIMATE_TEXT[params.estimate]} (its goal depths are the goal pose's, "
                        f"the statement's rounded to 1 mm, so its v_c(0) differs from answer 5 by {start:.1e}): "
                        f"|e(t_f)|/|e(0)| = {ratio_est:.1e} (bound {CONVERGED:g}), max |e(t) − e(0)e^(−λt)| / |e(0)| = "
                        f"{dev_est:.3f} (at least {NOT_EXPONENTIAL:g}: L L̂⁺ ≠ I away from the goal), image paths off "
                        f"the straight segments by {vs.straight_line_deviation(est):.3f} of the longest",
                        dev_est, NOT_EXPONENTIAL))
    return checks


def _verify_arm(params: ArmParams, sol: Solution) -> list[Check]:
    checks = []
    arm, lam, k = params.arm, params.lam, params.point
    P, q = np.array(params.points), np.array(params.q)
    pose = arm.pose(q)
    L_fd = fd_interaction(pose, P)
    err = max(float(np.abs(sol.L_point - _point_rows(L_fd, k)).max()), vs.check_interaction_matrix(pose, P))
    checks.append(Check("L vs finite differences", bool(err <= FD_BOUND),
                        f"point {k + 1}'s L against central differences (h = {FD_STEP:g}) of its projection under the "
                        f"six unit camera motions at pose(q): max difference {err:.1e} (bound {FD_BOUND:g})", err, FD_BOUND))
    step = sol.step
    # v_c: the body twist of T(q)^-1 (T(q + h qd) - T(q - h qd)) / 2h
    h = FD_STEP
    X = np.linalg.inv(pose.T) @ (arm.pose(q + h * step.qd).T - arm.pose(q - h * step.qd).T) / (2 * h)
    twist = np.concatenate([X[:3, 3], [X[2, 1], X[0, 2], X[1, 0]]])
    err = max(_rel(step.v_c, twist), vs.check_camera_jacobian(arm, q))
    checks.append(Check("v_c vs the pose moved along q̇", bool(err <= FD_BOUND),
                        f"the body twist of T(q)⁻¹ (T(q + h q̇) − T(q − h q̇))/2h against ᶜJ q̇, and the library's "
                        f"check_camera_jacobian: max (relative) difference {err:.1e} (bound {FD_BOUND:g})", err, FD_BOUND))
    # d s / d q by central differences of the projection
    J_s = np.column_stack([(vs.features_at(arm.pose(q + h * d), P)[0] - vs.features_at(arm.pose(q - h * d), P)[0]) / (2 * h)
                           for d in np.eye(arm.n)])
    rank_fd = _fd_rank(J_s)
    checks.append(Check("rank by the SVD of ∂s/∂q", rank_fd == sol.rank,
                        f"∂s/∂q = L ᶜJ by central differences of the projection has {rank_fd} singular values above "
                        f"1e-6 of the largest; the answer {sol.rank}", float(abs(rank_fd - sol.rank)), 0.0))
    err = _rel(step.qd, _lstsq_velocity(J_s, step.e, lam))
    checks.append(Check("q̇ vs least squares on ∂s/∂q", bool(err <= LSTSQ_BOUND),
                        f"−λ lstsq(∂s/∂q, e), numpy's least squares on the finite-difference ∂s/∂q: max relative "
                        f"difference {err:.1e} (bound {LSTSQ_BOUND:g})", err, LSTSQ_BOUND))
    run = arm_run(params)
    start = _rel(run.qd[0], step.qd)
    dev, ratio, rise = vs.exponential_deviation(run), vs.convergence_ratio(run), vs.error_norm_increase(run)
    where = (f"solve_ivp (DOP853, rtol 1e-10) of q from q to the goal image of q_d, {run.t.size} samples over "
             f"{run.t[-1]:g} s; its q̇(0) differs from the answer by {start:.1e}")
    rows = 2 * params.N
    if rows <= arm.n or rows == sol.rank:
        ok = dev <= EXACT_BOUND and start <= 1e-6
        checks.append(Check("exponential decrease (L ᶜJ of full row rank)", bool(ok),
                            f"{where}; L ᶜJ is {rows} × {arm.n} of rank {sol.rank}, so ė = −λ e: max |e(t) − e(0)e^(−λt)| "
                            f"/ |e(0)| = {dev:.1e} (bound {EXACT_BOUND:g})", dev, EXACT_BOUND))
    else:
        ok = rise <= INCREASE_BOUND and ratio <= CONVERGED and start <= 1e-6
        checks.append(Check("|e| non-increasing (L ᶜJ tall)", bool(ok),
                            f"{where}; L ᶜJ is {rows} × {arm.n}, ė = −λ (L ᶜJ)(L ᶜJ)⁺ e: the largest rise of |e| between "
                            f"samples is {rise:.1e} |e(0)| (bound {INCREASE_BOUND:g}), |e(t_f)|/|e(0)| = {ratio:.1e} "
                            f"(bound {CONVERGED:g}); not exactly exponential: deviation {dev:.1e}", rise, INCREASE_BOUND))
    return checks


# ---------------------------------------------------------------------------------------------------
# Answers and data (the words: helpers.statements.visual_servoing)
# ---------------------------------------------------------------------------------------------------
def _answers(params, sol: Solution):
    mk = sol.mistakes
    k = params.point + 1
    arm = isinstance(params, ArmParams)
    where = "at q" if arm else "in the current image"
    answers = [
        with_mistakes(vector_answer("features", f"(x_{k}, y_{k})", sol.features, "",
                                    note=f"normalized coordinates of point {k} {where} (dimensionless)"), *mk["features"]),
        with_mistakes(vector_answer("L_point", f"\\boldsymbol L_{k}", sol.L_point, "", matrix=True,
                                    note="2 × 6, row by row; columns v_x, v_y, v_z, ω_x, ω_y, ω_z"), *mk["L_point"]),
    ]
    if arm:
        answers += [
            with_mistakes(number_answer("rank", r"\operatorname{rank}(\boldsymbol L\,{}^c\!\boldsymbol J)", sol.rank),
                          *mk["rank"]),
            with_mistakes(vector_answer("qd", r"\dot{\boldsymbol q}", sol.step.qd, "rad/s"), *mk["qd"]),
            with_mistakes(vector_answer("v_c", r"\boldsymbol v_c = {}^c\!\boldsymbol J\dot{\boldsymbol q}", sol.step.v_c, "",
                                        note=VC_NOTE), *mk["v_c"]),
        ]
    else:
        answers += [
            with_mistakes(number_answer("rank", r"\operatorname{rank}\boldsymbol L", sol.rank), *mk["rank"]),
            with_mistakes(vector_answer("v_c", r"\boldsymbol v_c\ (\hat{\boldsymbol L} = \boldsymbol L(\boldsymbol s, \boldsymbol Z))",
                                        sol.step.v_c, "", note=VC_NOTE), *mk["v_c"]),
            with_mistakes(vector_answer("v_c_est", f"\\boldsymbol v_c\\ ({ESTIMATES[params.estimate]})", sol.step_est.v_c, "",
                                        note=VC_NOTE), *mk["v_c_est"]),
        ]
    return tuple(answers)


CONVENTIONS = {
    "frames": "z_c is the optical axis (into the scene); P = (X, Y, Z) in the camera frame",
    "features": "x = X/Z, y = Y/Z (normalized); u = u0 + f_x x, v = v0 + f_y y (pixels); s = (x_1, y_1, ..., x_N, y_N)",
    "velocity": "v_c = (v, omega) of the camera, expressed in the camera frame; v in m/s, omega in rad/s",
    "motion": "the points are fixed in the world and the camera moves: sdot = L v_c",
    "law": "v_c = -lambda Lhat^+ e, e = s - s_d (normalized coordinates), Lhat^+ the Moore-Penrose pseudoinverse",
}


def data(params, sol: Solution | None = None) -> dict:
    f_x, f_y, u0, v0 = params.intrinsics
    common = {"intrinsics": {"f_x": f_x, "f_y": f_y, "u0": u0, "v0": v0, "image_size": [2 * u0, 2 * v0], "unit": "pixel"},
              "gain": params.lam, "asked_point": params.point + 1, "points": params.N,
              "conventions": dict(CONVENTIONS), "figure_alt": words.figure_alt(params)}
    if isinstance(params, ArmParams):
        conventions = dict(CONVENTIONS, law="qd = -lambda (L cJ(q))^+ e, e = s - s_d, s_d the image seen at q_d; "
                           "v_c = cJ(q) qd in the camera frame",
                           arm="p(q) = (sum_i l_i cos(q_1 + ... + q_i), sum_i l_i sin(q_1 + ... + q_i), h), phi = q_1 + ... + q_n, "
                               "R = wR_c = [[cos phi, sin phi, 0], [sin phi, -cos phi, 0], [0, 0, -1]], P = R^T (P_w - p)")
        return {**common, "setup": "camera on a planar arm", "conventions": conventions,
                "arm": {"joints": params.arm.n, "lengths": list(params.lengths), "height": params.height,
                        "camera": "at the tip, looking down (z_c = -z_w), x_c along the last link"},
                "q": list(params.q), "q_d": list(params.q_d), "points_world": [list(p) for p in params.points]}
    return {**common, "setup": "free camera",
            "current": {"pixels": [list(p) for p in params.pixels], "depths": list(params.depths)},
            "goal": {"pixels": [list(p) for p in params.goal_pixels], "depths": list(params.goal_depths)},
            "rank_of_points": list(range(1, params.rank_points + 1)),
            "goal_depth_estimate": ESTIMATE_TEXT[params.estimate]}


def variant(seed: int, params, solution: Solution, checks) -> Variant:
    return worded(KEY, seed, words, params, solution, checks, data(params, solution), _answers(params, solution))
