"""Image-based visual servoing (IBVS) of point features, Chaumette-Hutchinson notation.

The camera model, its pose (R, p) = (^wR_c, ^wp_c) and the velocity v_c = (v, omega), **both parts
expressed in the camera frame**, are those of ``helpers.robots.camera``: a point P = (X, Y, Z) in
the camera frame has the normalized image coordinates x = X/Z, y = Y/Z (Z > 0). **The features are
normalized coordinates**, s = (x_1, y_1, ..., x_N, y_N); pixels (u, v) are converted first,
x = (u - u0)/f_x, y = (v - v0)/f_y (``camera.to_normalized``).

**The interaction matrix of a point.** The points are fixed in the world and the camera moves with
v_c; in the camera frame a point then moves as Pdot = -v - omega x P, i.e.

    Xdot = -v_x - omega_y Z + omega_z Y,   Ydot = -v_y - omega_z X + omega_x Z,   Zdot = -v_z - omega_x Y + omega_y X.

Differentiating x = X/Z, xdot = Xdot/Z - X Zdot/Z^2 = (Xdot - x Zdot)/Z, and the same for y:

    xdot = -v_x/Z + x v_z/Z + x y omega_x - (1 + x^2) omega_y + y omega_z,
    ydot = -v_y/Z + y v_z/Z + (1 + y^2) omega_x - x y omega_y - x omega_z,

that is  sdot = L v_c  with

    L(x, y, Z) = [[-1/Z,    0, x/Z,    x y, -(1 + x^2),  y],
                  [   0, -1/Z, y/Z, 1 + y^2,      -x y, -x]]                                (1)

(the first three columns L_v multiply v, the last three L_omega multiply omega; only L_v depends on
the depth). With the opposite convention (a fixed camera and the points moving with v_c) every sign
flips: sdot = -L v_c.

**Several points.** For N points the rows stack, L = [L_1; ...; L_N] (2N x 6), sdot = L v_c:

    rank L = 2 for 1 point, 4 for 2 distinct points, 6 for 3 points generically,          (2)

except when the 3 points are collinear (rank 5: rotating the camera about the 3-D line through them
changes no image) or the optical centre lies on the cylinder through the 3 points with its axis
normal to their plane (det L = 0). Three points also leave the pose ambiguous (up to 4 poses give
the same s), so 4 points (2N = 8 > 6) are used for robustness: L is 8 x 6 of rank 6.

**The law.** With the error e = s - s_d (s_d the desired features, constant) and a gain lambda > 0,

    v_c = -lambda Lhat^+ e,                                                               (3)

Lhat^+ the Moore-Penrose pseudoinverse of an estimate Lhat of L ((L^T L)^{-1} L^T when 2N >= 6 at
full rank). The estimates (``interaction_estimate``), Z the current depths, Z_d those at the goal:

    "current"        Lhat = L(s, Z)                    the true matrix (the depths measured or known),
    "desired"        Lhat = L_d = L(s_d, Z_d)          constant, computed once at the goal,
    "current_goal_Z" Lhat = L(s, Z_d)                  the current features with the goal's depths Z*,
    "mean"           Lhat = (L(s, Z) + L(s_d, Z_d))/2  the mean of the current and the goal matrix.

**The closed loop.** With (3), edot = sdot = L v_c = -lambda L Lhat^+ e.                    (4)

* True L, 3 points (L square and nonsingular): edot = -lambda e, so each component decays
  exactly, e(t) = e(0) e^{-lambda t}, and each point moves on the straight segment to its goal.
* True L, N >= 4 points (L tall, rank 6): L L^+ = Pi is the orthogonal projector onto range L
  (6-dimensional, in R^{2N}), so edot = -lambda Pi e: the part of e in range L decays at the rate
  lambda, d|e|^2/dt = -2 lambda |Pi e|^2 <= 0 (|e| never increases; it stalls only where Pi e = 0,
  a local minimum with e != 0 that a large initial error can reach), but e(0) e^{-lambda t} is not
  exact: a straight line in R^{2N} is not a set of reachable images. Near the goal e = L_d de + O(|e|^2)
  lies in range L up to second order, so e(t) = e(0) e^{-lambda t} + O(|e(0)|^2): exponential
  asymptotically, with a deviation quadratic in the initial error (``exponential_deviation``).
* Estimated Lhat: edot = -lambda L Lhat^+ e is only locally asymptotically stable (for 2N = 6 while
  L Lhat^+ > 0, which holds near the goal; for 2N > 6 in a neighbourhood of the goal, and local
  minima, e != 0 in the kernel of Lhat^+ where v_c = 0, can exist farther away). Since
  L Lhat^+ != I away from the goal, e(t) is not e(0) e^{-lambda t}: the components do not decay at the
  common rate lambda (only asymptotically, as Lhat -> L near the goal), and the image trajectories
  curve away from the straight segments (``straight_line_deviation``); from a neighbourhood of the
  goal the camera still converges.

**The camera on a planar arm** (``camera.CameraArm``: an nR arm in the plane z_w = h, a camera at
its tip looking down): v_c = ^cJ(q) qd, so sdot = L ^cJ qd, and the law becomes

    qd = -lambda (Lhat ^cJ(q))^+ e,           edot = -lambda (L ^cJ)(Lhat ^cJ)^+ e,          (5)

exponential exactly when L ^cJ is square and nonsingular (n = 2 with one point) or of full row rank
(n = 3 with one point: (L ^cJ)(L ^cJ)^+ = I). The depth of each point is constant, Z = h - Z_w.

**Typical mistakes** (one function each, formula in its docstring): the translational part of L with
the wrong sign (the points' velocity taken as +v), one row of L with the wrong sign, every depth taken
as 1, Lhat^T in place of Lhat^+, the error s_d - s in place of s - s_d, pixels in place of normalized
coordinates, and for the arm the world-frame Jacobian ^wJ in place of ^cJ.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.integrate import solve_ivp

from helpers.robots import checks
from helpers.robots.camera import CameraArm, Intrinsics, Pose, in_camera, move, points_array, project, to_pixels

VARIANTS = ("current", "desired", "current_goal_Z", "mean")


# ---------------------------------------------------------------------------------------------------
# The interaction matrix, eqs. (1) and (2)
# ---------------------------------------------------------------------------------------------------
def _point_L(x: np.ndarray, y: np.ndarray, Z: np.ndarray) -> np.ndarray:
    """Eq. (1) for arrays of points, unchecked: (2N x 6), rows x_1, y_1, x_2, ..."""
    N = x.size
    L = np.empty((N, 2, 6))
    iz = 1.0 / Z
    L[:, 0] = np.column_stack([-iz, np.zeros(N), x * iz, x * y, -(1 + x * x), y])
    L[:, 1] = np.column_stack([np.zeros(N), -iz, y * iz, 1 + y * y, -x * y, -x])
    return L.reshape(2 * N, 6)


def _stack_unchecked(s: np.ndarray, Z: np.ndarray) -> np.ndarray:
    return _point_L(s[0::2], s[1::2], Z)


def _features(s, name: str) -> np.ndarray:
    s = checks.finite_vector(s, None, name)
    if s.size == 0 or s.size % 2:
        raise ValueError(f"{name} must hold (x, y) pairs: an even, nonzero number of entries, got {s.size}")
    return s


def _depths(Z, N: int, name: str) -> np.ndarray:
    """N depths, every one > 0; a scalar is the same depth for every point."""
    Z = np.broadcast_to(np.asarray(Z, dtype=float), (N,)) if np.ndim(Z) == 0 else Z
    return checks.positive_vector(Z, N, name)


def pinv_times(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A^+ b, the Moore-Penrose pseudoinverse applied to b, by one thin SVD (the singular values below
    max(shape) eps sigma_max dropped, numpy's rank rule); unchecked: the inner loop of the simulations."""
    u, sv, vt = np.linalg.svd(A, full_matrices=False)
    keep = sv > max(A.shape) * np.finfo(float).eps * sv[0]
    return vt[keep].T @ ((u[:, keep].T @ b) / sv[keep])


def _gain(lam) -> float:
    return checks.positive(lam, "lam")


def interaction_matrix_point(x: float, y: float, Z: float) -> np.ndarray:
    """Eq. (1): the 2 x 6 interaction matrix of one point at normalized (x, y) and depth Z > 0."""
    x, y = checks.finite_number(x, "x"), checks.finite_number(y, "y")
    return _point_L(np.array([x]), np.array([y]), np.array([checks.positive(Z, "Z")]))


def interaction_matrix(s, Z) -> np.ndarray:
    """Eq. (2): the stacked L(s, Z) (2N x 6) of the features s = (x_1, y_1, ...) at depths Z (N, or one
    number for all). Called with (s_d, Z_d) it is the goal's matrix L_d."""
    s = _features(s, "s")
    return _stack_unchecked(s, _depths(Z, s.size // 2, "Z"))


def mean_interaction_matrix(s, Z, s_d, Z_d) -> np.ndarray:
    """The "mean" estimate of eq. (3): (L(s, Z) + L(s_d, Z_d)) / 2."""
    s, s_d = _same_size(s, s_d)
    N = s.size // 2
    return 0.5 * (_stack_unchecked(s, _depths(Z, N, "Z")) + _stack_unchecked(s_d, _depths(Z_d, N, "Z_d")))


def _same_size(s, s_d) -> tuple[np.ndarray, np.ndarray]:
    s = _features(s, "s")
    s_d = _features(s_d, "s_d")
    if s_d.size != s.size:
        raise ValueError(f"s_d must have as many entries as s ({s.size}), got {s_d.size}")
    return s, s_d


def interaction_estimate(variant: str, s, Z, s_d, Z_d) -> np.ndarray:
    """Lhat of eq. (3) for ``variant`` in VARIANTS: "current" L(s, Z), "desired" L(s_d, Z_d),
    "current_goal_Z" L(s, Z_d), "mean" (L(s, Z) + L(s_d, Z_d))/2."""
    s, s_d = _same_size(s, s_d)
    N = s.size // 2
    return _estimate(_check_variant(variant), s, _depths(Z, N, "Z"), s_d, _depths(Z_d, N, "Z_d"))


def _check_variant(variant: str) -> str:
    if variant not in VARIANTS:
        raise ValueError(f"variant must be one of {VARIANTS}, got {variant!r}")
    return variant


def _estimate(variant: str, s, Z, s_d, Z_d, point_L: Callable = _point_L) -> np.ndarray:
    stack = lambda a, z: point_L(a[0::2], a[1::2], z)  # noqa: E731
    if variant == "current":
        return stack(s, Z)
    if variant == "desired":
        return stack(s_d, Z_d)
    if variant == "current_goal_Z":
        return stack(s, Z_d)
    return 0.5 * (stack(s, Z) + stack(s_d, Z_d))


def rank(L, tol: float | None = None) -> int:
    """The rank of L (numpy's SVD rank, tolerance max(shape) eps sigma_max unless given): eq. (2)."""
    return int(np.linalg.matrix_rank(checks.finite_array(L, "L"), tol=tol))


def error(s, s_d) -> np.ndarray:
    """e = s - s_d."""
    s, s_d = _same_size(s, s_d)
    return s - s_d


def camera_velocity(L_hat, e, lam: float) -> np.ndarray:
    """Eq. (3): v_c = -lambda Lhat^+ e (Lhat^+ the Moore-Penrose pseudoinverse)."""
    L_hat = checks.finite_array(L_hat, "L_hat")
    if L_hat.ndim != 2 or L_hat.shape[1] != 6:
        raise ValueError(f"L_hat must be a (2N x 6) matrix, got shape {L_hat.shape}")
    e = checks.finite_vector(e, L_hat.shape[0], "e")
    return -_gain(lam) * pinv_times(L_hat, e)


def joint_velocity(L_hat, cJ, e, lam: float) -> np.ndarray:
    """Eq. (5): qd = -lambda (Lhat ^cJ)^+ e, the law for the camera carried by an arm (^cJ of eq. (8) of ``camera``)."""
    L_hat = checks.finite_array(L_hat, "L_hat")
    cJ = checks.finite_array(cJ, "cJ")
    if L_hat.ndim != 2 or L_hat.shape[1] != 6 or cJ.ndim != 2 or cJ.shape[0] != 6:
        raise ValueError(f"L_hat must be 2N x 6 and cJ 6 x n, got shapes {L_hat.shape} and {cJ.shape}")
    e = checks.finite_vector(e, L_hat.shape[0], "e")
    return -_gain(lam) * pinv_times(L_hat @ cJ, e)


# ---------------------------------------------------------------------------------------------------
# One step: every asked quantity
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ServoStep:
    """One evaluation of the law (3): the features s, s_d, depths Z, Z_d, e = s - s_d, the true L = L(s, Z),
    the estimate Lhat used, its rank, v_c = -lambda Lhat^+ e and the features' velocity sdot = L v_c (4)."""

    s: np.ndarray
    s_d: np.ndarray
    Z: np.ndarray
    Z_d: np.ndarray
    e: np.ndarray
    L: np.ndarray
    L_hat: np.ndarray
    rank: int
    v_c: np.ndarray
    sdot: np.ndarray


def _step(s, Z, s_d, Z_d, L_hat, v_c) -> ServoStep:
    L = _stack_unchecked(s, Z)
    return ServoStep(s, s_d, Z, Z_d, s - s_d, L, L_hat, int(np.linalg.matrix_rank(L_hat)), v_c, L @ v_c)


def _inputs(s, Z, s_d, Z_d, lam):
    s, s_d = _same_size(s, s_d)
    N = s.size // 2
    return s, _depths(Z, N, "Z"), s_d, _depths(Z_d, N, "Z_d"), _gain(lam)


def solve(s, Z, s_d, Z_d, lam: float, variant: str = "current") -> ServoStep:
    """The law (3) at the features s (depths Z) towards s_d (depths Z_d at the goal) with Lhat of ``variant``."""
    s, Z, s_d, Z_d, lam = _inputs(s, Z, s_d, Z_d, lam)
    L_hat = _estimate(_check_variant(variant), s, Z, s_d, Z_d)
    return _step(s, Z, s_d, Z_d, L_hat, -lam * pinv_times(L_hat, s - s_d))


def features_at(pose: Pose, P_w) -> tuple[np.ndarray, np.ndarray]:
    """(s, Z): the normalized features and the depths of the world points P_w seen from ``pose``."""
    P = in_camera(pose, P_w)
    return project(P).reshape(-1), P[:, 2].copy()


def solve_pose(P_w, pose: Pose, pose_d: Pose, lam: float, variant: str = "current") -> ServoStep:
    """``solve`` with s, Z seen from ``pose`` and s_d, Z_d from the goal ``pose_d`` (world points P_w)."""
    s, Z = features_at(pose, P_w)
    s_d, Z_d = features_at(pose_d, P_w)
    return solve(s, Z, s_d, Z_d, lam, variant)


@dataclass(frozen=True)
class ArmStep:
    """The law (5) at q: s, s_d, Z, e, the true L, Lhat, ^cJ(q), Lhat ^cJ, its rank, qd and v_c = ^cJ qd."""

    s: np.ndarray
    s_d: np.ndarray
    Z: np.ndarray
    e: np.ndarray
    L: np.ndarray
    L_hat: np.ndarray
    cJ: np.ndarray
    LJ: np.ndarray
    rank: int
    qd: np.ndarray
    v_c: np.ndarray


def solve_arm(arm: CameraArm, q, q_d, P_w, lam: float, variant: str = "current") -> ArmStep:
    """Eq. (5) for the camera on ``arm`` at q, the goal image being the one seen at q_d (world points P_w)."""
    return _arm_step(arm, q, q_d, P_w, lam, variant, "camera")


def _arm_step(arm, q, q_d, P_w, lam, variant, frame) -> ArmStep:
    lam = _gain(lam)
    variant = _check_variant(variant)
    s, Z = features_at(arm.pose(q), P_w)
    s_d, Z_d = features_at(arm.pose(checks.finite_vector(q_d, arm.n, "q_d")), P_w)
    L_hat = _estimate(variant, s, Z, s_d, Z_d)
    cJ = arm.camera_jacobian(q)
    J = cJ if frame == "camera" else arm.world_jacobian(q)
    LJ = L_hat @ J
    qd = -lam * pinv_times(LJ, s - s_d)
    return ArmStep(s, s_d, Z, s - s_d, _stack_unchecked(s, Z), L_hat, J, LJ, int(np.linalg.matrix_rank(LJ)), qd, cJ @ qd)


# ---------------------------------------------------------------------------------------------------
# Closed-loop simulation, eq. (4): points fixed in the world, the pose integrated from v_c
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ServoRun:
    """A closed-loop run sampled at t: features s (T x 2N), errors e, depths Z (T x N), camera positions p
    (T x 3) and rotations R (T x 3 x 3), the commanded v_c (T x 6); and its gain lam, variant and goal s_d."""

    t: np.ndarray
    s: np.ndarray
    e: np.ndarray
    Z: np.ndarray
    p: np.ndarray
    R: np.ndarray
    v_c: np.ndarray
    lam: float
    variant: str
    s_d: np.ndarray


#: The most right-hand-side evaluations a simulation may use (a few hundred suffice for a converging run; a
#: diverging one, e.g. a camera flying off, would otherwise shrink its steps for minutes).
MAX_EVALUATIONS = 20000


def _budget(calls: list) -> None:
    calls[0] += 1
    if calls[0] > MAX_EVALUATIONS:
        raise RuntimeError(f"the simulation needed more than {MAX_EVALUATIONS} evaluations: the loop is probably "
                           "diverging (check the gain, the goal and the initial pose)")


def _law(variant, s_d, Z_d, lam):
    """v_c(s, Z) of eq. (3), unchecked (the inner loop of a simulation); the constant Lhat^+ precomputed."""
    if variant == "desired":
        K = -lam * np.linalg.pinv(_stack_unchecked(s_d, Z_d))
        return lambda s, Z: K @ (s - s_d)
    return lambda s, Z: -lam * pinv_times(_estimate(variant, s, Z, s_d, Z_d), s - s_d)


def simulate(P_w, pose0: Pose, pose_d: Pose, lam: float, t_final: float, variant: str = "current",
             samples: int = 201, rtol: float = 1e-10, atol: float = 1e-12) -> ServoRun:
    """Eq. (4) by ``solve_ivp`` (DOP853): the state is the pose (p, R), pdot = R v, Rdot = R [omega]_x
    (eq. (4) of ``camera``), v_c = -lambda Lhat^+ (s - s_d) with s, Z projected from the current pose."""
    P_w = points_array(P_w, "P_w")
    variant = _check_variant(variant)
    lam, t_final = _gain(lam), checks.positive(t_final, "t_final")
    samples = checks.count(samples, "samples", 2)
    features_at(pose0, P_w)  # every point must start in front of the camera
    s_d, Z_d = features_at(pose_d, P_w)
    law = _law(variant, s_d, Z_d, lam)

    def look(y):
        R = y[3:].reshape(3, 3)
        P = (P_w - y[:3]) @ R
        Z = P[:, 2]
        if not (Z > 0).all():
            raise RuntimeError("a point went behind the camera (Z <= 0) during the simulation")
        return R, (P[:, :2] / Z[:, None]).reshape(-1), Z

    calls = [0]

    def rhs(_t, y):
        _budget(calls)
        R, s, Z = look(y)
        v_c = law(s, Z)
        w = v_c[3:]
        W = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
        return np.concatenate([R @ v_c[:3], (R @ W).reshape(-1)])

    t = np.linspace(0.0, t_final, samples)
    sol = solve_ivp(rhs, (0.0, t_final), np.concatenate([pose0.p, pose0.R.reshape(-1)]), method="DOP853",
                    t_eval=t, rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"the visual-servoing simulation failed: {sol.message}")
    looks = [look(y) for y in sol.y.T]
    s = np.array([x[1] for x in looks])
    Z = np.array([x[2] for x in looks])
    v_c = np.array([law(a, z) for a, z in zip(s, Z)])
    return ServoRun(sol.t, s, s - s_d, Z, sol.y[:3].T.copy(), sol.y[3:].T.reshape(-1, 3, 3), v_c, lam, variant, s_d)


@dataclass(frozen=True)
class ArmRun:
    """A closed-loop run of the arm (5): t, q (T x n), s (T x 2N), e, the commanded qd (T x n); lam, variant, s_d."""

    t: np.ndarray
    q: np.ndarray
    s: np.ndarray
    e: np.ndarray
    qd: np.ndarray
    lam: float
    variant: str
    s_d: np.ndarray


def simulate_arm(arm: CameraArm, q0, q_d, P_w, lam: float, t_final: float, variant: str = "current",
                 samples: int = 201, rtol: float = 1e-10, atol: float = 1e-12) -> ArmRun:
    """Eq. (5) by ``solve_ivp`` (DOP853) on q: qd = -lambda (Lhat ^cJ(q))^+ (s(q) - s_d), s_d seen at q_d."""
    P_w = points_array(P_w, "P_w")
    variant = _check_variant(variant)
    lam, t_final = _gain(lam), checks.positive(t_final, "t_final")
    samples = checks.count(samples, "samples", 2)
    q0 = checks.finite_vector(q0, arm.n, "q0")
    features_at(arm.pose(q0), P_w)
    s_d, Z_d = features_at(arm.pose(checks.finite_vector(q_d, arm.n, "q_d")), P_w)

    def command(q):
        R, p = arm.frame_unchecked(q)
        P = (P_w - p) @ R
        Z = P[:, 2]
        if not (Z > 0).all():
            raise RuntimeError("a point went behind the camera (Z <= 0) during the simulation")
        s = (P[:, :2] / Z[:, None]).reshape(-1)
        LJ = _estimate(variant, s, Z, s_d, Z_d) @ arm.camera_jacobian_unchecked(q)
        return s, -lam * pinv_times(LJ, s - s_d)

    calls = [0]

    def rhs(_t, q):
        _budget(calls)
        return command(q)[1]

    t = np.linspace(0.0, t_final, samples)
    sol = solve_ivp(rhs, (0.0, t_final), q0, method="DOP853", t_eval=t, rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"the arm's visual-servoing simulation failed: {sol.message}")
    out = [command(q) for q in sol.y.T]
    s = np.array([a for a, _ in out])
    return ArmRun(sol.t, sol.y.T.copy(), s, s - s_d, np.array([b for _, b in out]), lam, variant, s_d)


def image_trajectories(run, K: Intrinsics | None = None) -> np.ndarray:
    """The points' image trajectories of a run, (T, N, 2): normalized (x, y), or pixels (u, v) with intrinsics K."""
    s = run.s
    if K is not None:
        s = np.array([to_pixels(a, K) for a in s])
    return s.reshape(s.shape[0], -1, 2)


# ---------------------------------------------------------------------------------------------------
# Independent checks, each returning a measured error
# ---------------------------------------------------------------------------------------------------
def check_interaction_matrix(pose: Pose, P_w, h: float = 1e-6) -> float:
    """max |L(s, Z) - L_fd|: L_fd's column k is (s(T exp(h [e_k]^)) - s(T exp(-h [e_k]^))) / 2h, the
    features after moving the camera by +-h along the k-th unit velocity e_k (eq. (6) of ``camera``)."""
    h = checks.positive(h, "h")
    s, Z = features_at(pose, P_w)
    cols = []
    for k in range(6):
        e_k = np.eye(6)[k]
        cols.append((features_at(move(pose, e_k, h), P_w)[0] - features_at(move(pose, e_k, -h), P_w)[0]) / (2 * h))
    return float(np.abs(interaction_matrix(s, Z) - np.column_stack(cols)).max())


def check_camera_jacobian(arm: CameraArm, q, h: float = 1e-6) -> float:
    """max |^cJ(q) - J_fd|: column i of J_fd is the body twist of T(q)^{-1} (T(q + h e_i) - T(q - h e_i)) / 2h
    (the matrix [[[omega]_x, v], [0, 0]], read as (v, omega)), T(q) the camera pose of eq. (7) of ``camera``."""
    h = checks.positive(h, "h")
    q = checks.finite_vector(q, arm.n, "q")
    Tinv = np.linalg.inv(arm.pose(q).T)
    cols = []
    for i in range(arm.n):
        dq = h * np.eye(arm.n)[i]
        X = Tinv @ (arm.pose(q + dq).T - arm.pose(q - dq).T) / (2 * h)
        cols.append(np.concatenate([X[:3, 3], [X[2, 1], X[0, 2], X[1, 0]]]))
    return float(np.abs(arm.camera_jacobian(q) - np.column_stack(cols)).max())


def exponential_deviation(run) -> float:
    """max over t of |e(t) - e(0) e^{-lambda t}|_inf / |e(0)|_inf: ~0 (integration error) when eq. (4) gives
    edot = -lambda e exactly, O(|e(0)|) otherwise."""
    e0 = run.e[0]
    return float(np.abs(run.e - np.exp(-run.lam * run.t)[:, None] * e0).max() / np.abs(e0).max())


def convergence_ratio(run) -> float:
    """|e(t_final)| / |e(0)| (Euclidean norms): < 1 when the run converges towards s_d."""
    return float(np.linalg.norm(run.e[-1]) / np.linalg.norm(run.e[0]))


def error_norm_increase(run) -> float:
    """max over consecutive samples of |e(t_k+1)| - |e(t_k)|, relative to |e(0)|: <= ~0 when |e| never increases
    (the true L, eq. (4): d|e|^2/dt = -2 lambda |Pi e|^2)."""
    n = np.linalg.norm(run.e, axis=1)
    return float(np.diff(n).max() / n[0])


def straight_line_deviation(run) -> float:
    """max over t and points of the distance of the point's image (x_i, y_i)(t) from the straight line through
    its start and its goal, relative to the largest start-to-goal distance: 0 for e(t) = e(0) e^{-lambda t}."""
    xy = run.s.reshape(run.s.shape[0], -1, 2)
    start, goal = xy[0], run.s_d.reshape(-1, 2)
    d = goal - start
    length = np.linalg.norm(d, axis=1)
    rel = xy - start
    out = 0.0
    for i in range(xy.shape[1]):
        if length[i] > 1e-12:
            cross = rel[:, i, 0] * d[i, 1] - rel[:, i, 1] * d[i, 0]
            out = max(out, float(np.abs(cross).max() / length[i]))
        else:
            out = max(out, float(np.linalg.norm(rel[:, i], axis=1).max()))
    return out / float(length.max())


def verify(P_w, pose0: Pose, pose_d: Pose, lam: float, t_final: float, variant: str = "current") -> dict:
    """One solve and its verification: the law at pose0, L against finite differences, and the closed loop
    simulated, with its exponential deviation, convergence ratio and straight-line deviation."""
    step = solve_pose(P_w, pose0, pose_d, lam, variant)
    run = simulate(P_w, pose0, pose_d, lam, t_final, variant)
    return {"step": step, "run": run, "L finite-difference error": check_interaction_matrix(pose0, P_w),
            "exponential deviation": exponential_deviation(run), "convergence ratio": convergence_ratio(run),
            "straight-line deviation": straight_line_deviation(run)}


# ---------------------------------------------------------------------------------------------------
# Typical mistakes: each computes the wrong answer by the wrong formula of its docstring
# ---------------------------------------------------------------------------------------------------
def _translation_flipped(x, y, Z):
    L = _point_L(x, y, Z)
    L[:, :3] *= -1
    return L


def _row_flipped(row: int):
    def point_L(x, y, Z):
        L = _point_L(x, y, Z)
        L[row::2] *= -1
        return L
    return point_L


def _mistake(s, Z, s_d, Z_d, lam, variant, point_L=_point_L, law=None) -> ServoStep:
    s, Z, s_d, Z_d, lam = _inputs(s, Z, s_d, Z_d, lam)
    L_hat = _estimate(_check_variant(variant), s, Z, s_d, Z_d, point_L)
    e = s - s_d
    v_c = -lam * pinv_times(L_hat, e) if law is None else law(L_hat, e, lam)
    return _step(s, Z, s_d, Z_d, L_hat, v_c)


def mistake_translation_sign(s, Z, s_d, Z_d, lam: float, variant: str = "current") -> ServoStep:
    """The translational part of L with the wrong sign (the point's velocity taken as +v instead of -v):
    L' = [[+1/Z, 0, -x/Z, x y, -(1 + x^2), y], [0, +1/Z, -y/Z, 1 + y^2, -x y, -x]] per point, v_c = -lambda L'^+ e."""
    return _mistake(s, Z, s_d, Z_d, lam, variant, _translation_flipped)


def mistake_row_sign(s, Z, s_d, Z_d, lam: float, variant: str = "current", row: int = 1) -> ServoStep:
    """One row of each point's L with the wrong sign: row 1 (the y row) gives
    L' = [[-1/Z, 0, x/Z, x y, -(1 + x^2), y], [0, +1/Z, -y/Z, -(1 + y^2), x y, x]] (row 0: the x row negated),
    v_c = -lambda L'^+ e."""
    if row not in (0, 1):
        raise ValueError(f"row must be 0 (the x row) or 1 (the y row), got {row!r}")
    return _mistake(s, Z, s_d, Z_d, lam, variant, _row_flipped(row))


def mistake_unit_depths(s, Z, s_d, Z_d, lam: float, variant: str = "current") -> ServoStep:
    """Every depth taken as 1: Lhat built from eq. (1) with Z_i = 1 (and Z_d,i = 1), v_c = -lambda Lhat(Z = 1)^+ e."""
    s, s_d = _same_size(s, s_d)
    one = np.ones(s.size // 2)
    _inputs(s, Z, s_d, Z_d, lam)
    step = _mistake(s, one, s_d, one, lam, variant)
    return ServoStep(step.s, step.s_d, _depths(Z, one.size, "Z"), _depths(Z_d, one.size, "Z_d"), step.e,
                     interaction_matrix(s, Z), step.L_hat, step.rank, step.v_c, interaction_matrix(s, Z) @ step.v_c)


def mistake_transpose(s, Z, s_d, Z_d, lam: float, variant: str = "current") -> ServoStep:
    """Lhat^T in place of the pseudoinverse: v_c = -lambda Lhat^T e."""
    return _mistake(s, Z, s_d, Z_d, lam, variant, law=lambda L, e, lam: -lam * L.T @ e)


def mistake_law_sign(s, Z, s_d, Z_d, lam: float, variant: str = "current") -> ServoStep:
    """The error s_d - s in place of s - s_d: v_c = -lambda Lhat^+ (s_d - s) = +lambda Lhat^+ e."""
    return _mistake(s, Z, s_d, Z_d, lam, variant, law=lambda L, e, lam: -lam * pinv_times(L, -e))


def mistake_pixels(s, Z, s_d, Z_d, lam: float, K: Intrinsics, variant: str = "current") -> ServoStep:
    """Pixels used where normalized coordinates are required (no division by f): with (u_i, v_i) = (u0 + f_x x_i,
    v0 + f_y y_i), Lhat = L(u, v, Z) of eq. (1) and v_c = -lambda Lhat^+ (s_pix - s_d,pix)."""
    s, Z, s_d, Z_d, lam = _inputs(s, Z, s_d, Z_d, lam)
    if not isinstance(K, Intrinsics):
        raise ValueError(f"K must be a camera.Intrinsics, got {K!r}")
    u, u_d = to_pixels(s, K), to_pixels(s_d, K)
    L_hat = _estimate(_check_variant(variant), u, Z, u_d, Z_d)
    return _step(s, Z, s_d, Z_d, L_hat, -lam * pinv_times(L_hat, u - u_d))


def mistake_world_jacobian(arm: CameraArm, q, q_d, P_w, lam: float, variant: str = "current") -> ArmStep:
    """For the arm, the Jacobian in the world frame in place of the camera frame: qd = -lambda (Lhat ^wJ(q))^+ e
    (``ArmStep.cJ`` then holds ^wJ; ``v_c`` is still the true ^cJ qd)."""
    return _arm_step(arm, q, q_d, P_w, lam, variant, "world")
