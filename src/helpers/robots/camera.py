"""The pinhole camera, its pose and motion, and a camera carried by a planar nR arm (for visual servoing).

**Frames and pose.** The world frame w and the camera frame c: z_c is the optical axis (pointing
into the scene), x_c and y_c are parallel to the image rows and columns. The camera's pose is
(R, p) with R = ^wR_c (the camera axes in world coordinates, its columns) and p = ^wp_c (the optical
centre in the world frame). A point P_w of the world has camera coordinates

    P = (X, Y, Z) = R^T (P_w - p).                                                         (1)

**Projection.** The normalized (metric, focal length 1) image coordinates of P, defined for Z > 0
(the point in front of the camera), and its pixel coordinates with the intrinsics
(f_x, f_y, u0, v0):

    x = X / Z,   y = Y / Z,                                                               (2)
    u = u0 + f_x x,   v = v0 + f_y y,          f_x = f / rho_u,  f_y = f / rho_v,          (3)

with f the metric focal length and rho_u, rho_v the pixel's width and height (``Intrinsics.metric``),
or f_x, f_y given directly in pixels. The visual features of N points are the normalized
coordinates, stacked point by point: s = (x_1, y_1, ..., x_N, y_N) in R^{2N}. Pixels are converted
by inverting (3): x = (u - u0) / f_x, y = (v - v0) / f_y (``to_normalized``).

**Camera velocity.** v_c = (v, omega) in R^6 is the camera's linear velocity v (of its optical
centre) and angular velocity omega, **both expressed in the camera frame**:

    pdot = R v,     Rdot = R [omega]_x,                                                    (4)

[a]_x the skew matrix of a (a x b = [a]_x b). A point fixed in the world then moves in the camera
frame as (differentiate (1) with (4))

    Pdot = -v - omega x P.                                                                 (5)

A constant v_c over a time dt moves the pose by the SE(3) exponential of the body twist (the
camera's motion written in its own frame): T(t + dt) = T(t) exp(dt [v_c]^), T = [[R, p], [0, 1]],
[v_c]^ = [[[omega]_x, v], [0, 0]], whose closed form for theta = |omega| dt is

    exp(dt [v_c]^) = [[E, V v dt], [0, 1]],
    E = I + sin(theta)/theta [w]_x + (1 - cos theta)/theta^2 [w]_x^2,                      (6)
    V = I + (1 - cos theta)/theta^2 [w]_x + (theta - sin theta)/theta^3 [w]_x^2,   w = omega dt

(Rodrigues' formula for E; E = V = I at theta = 0).

**The camera on a planar arm.** A planar nR arm moves in the horizontal plane z_w = h (link
lengths l_i, joint axes along z_w), and carries at its tip a camera **looking down** (z_c = -z_w)
with x_c along the last link. With phi = q_1 + ... + q_n:

    p(q) = (sum_i l_i cos(q_1 + ... + q_i), sum_i l_i sin(q_1 + ... + q_i), h),
    R(q) = [x_c y_c z_c] = [[cos phi, sin phi, 0], [sin phi, -cos phi, 0], [0, 0, -1]]     (7)

(y_c = z_c x x_c; det R = 1). The depth of a world point P_w = (X_w, Y_w, Z_w) is Z = h - Z_w,
the same at every configuration: the arm's points on a table Z_w = 0 are all seen at depth h.
The camera velocity in the camera frame is linear in qd, v_c = ^cJ(q) qd, with (from (4))

    ^wJ(q) = [[J_p(q)], [0 ... 0], [0 ... 0], [0 ... 0], [1 ... 1]]   (6 x n: the tip's velocity and omega in w),
    ^cJ(q) = diag(R^T, R^T) ^wJ(q),                                                       (8)

J_p = dp_xy/dq the planar arm's 2 x n position Jacobian: v = R^T pdot, omega = R^T (0, 0, phidot).
Only v_x, v_y and omega_z of v_c can be nonzero: omega_c = (0, 0, -phidot) (z_c points down).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from helpers.robots import checks


def skew(a) -> np.ndarray:
    """[a]_x, the 3 x 3 matrix of the cross product a x b = [a]_x b."""
    a = checks.finite_vector(a, 3, "a")
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def _rotation(R, name: str = "R") -> np.ndarray:
    R = checks.finite_array(R, name, (3, 3))
    if not np.allclose(R.T @ R, np.eye(3), atol=1e-9) or np.linalg.det(R) < 0:
        raise ValueError(f"{name} must be a rotation matrix (R^T R = I, det R = +1), got {R.tolist()}")
    return R


@dataclass(frozen=True)
class Intrinsics:
    """The pinhole intrinsics of eq. (3): focal lengths f_x, f_y [pixel] and principal point (u0, v0) [pixel]."""

    f_x: float
    f_y: float
    u0: float
    v0: float

    def __post_init__(self):
        object.__setattr__(self, "f_x", checks.positive(self.f_x, "f_x"))
        object.__setattr__(self, "f_y", checks.positive(self.f_y, "f_y"))
        object.__setattr__(self, "u0", checks.finite_number(self.u0, "u0"))
        object.__setattr__(self, "v0", checks.finite_number(self.v0, "v0"))

    @classmethod
    def metric(cls, f: float, rho_u: float, rho_v: float, u0: float, v0: float) -> "Intrinsics":
        """Eq. (3) from the metric focal length f [m] and the pixel size rho_u x rho_v [m/pixel]:
        f_x = f/rho_u, f_y = f/rho_v."""
        f = checks.positive(f, "f")
        return cls(f / checks.positive(rho_u, "rho_u"), f / checks.positive(rho_v, "rho_v"), u0, v0)


@dataclass(frozen=True)
class Pose:
    """The camera's pose: R = ^wR_c (3 x 3 rotation) and p = ^wp_c (the optical centre in the world frame)."""

    R: np.ndarray
    p: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "R", _rotation(self.R, "R"))
        object.__setattr__(self, "p", checks.finite_vector(self.p, 3, "p"))

    @property
    def T(self) -> np.ndarray:
        """The 4 x 4 homogeneous transform [[R, p], [0, 1]] (camera to world)."""
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = self.R, self.p
        return T


def look_at(eye, target, up=(0.0, 0.0, 1.0)) -> Pose:
    """The pose of a camera at ``eye`` whose optical axis z_c points at ``target``; x_c is horizontal,
    along z_c x up (so that y_c points "down" in the image for up = z_w), y_c = z_c x x_c."""
    eye = checks.finite_vector(eye, 3, "eye")
    target = checks.finite_vector(target, 3, "target")
    up = checks.finite_vector(up, 3, "up")
    z = target - eye
    if np.linalg.norm(z) < 1e-12:
        raise ValueError(f"target must differ from eye, got {target.tolist()} for both")
    z = z / np.linalg.norm(z)
    x = np.cross(z, up)
    if np.linalg.norm(x) < 1e-9:
        raise ValueError(f"up must not be parallel to the optical axis, got up = {up.tolist()}")
    x = x / np.linalg.norm(x)
    return Pose(np.column_stack([x, np.cross(z, x), z]), eye)


def points_array(P, name: str) -> np.ndarray:
    """P as an (N, 3) float array of finite entries (N >= 1); one point may be given as a 3-vector."""
    P = checks.finite_array(P, name)
    if P.ndim == 1 and P.size == 3:
        P = P.reshape(1, 3)
    if P.ndim != 2 or P.shape[1] != 3 or P.shape[0] < 1:
        raise ValueError(f"{name} must be an (N, 3) array of points, got shape {P.shape}")
    return P


def in_camera(pose: Pose, P_w) -> np.ndarray:
    """Eq. (1): the camera coordinates P = R^T (P_w - p) of the world points P_w, (N, 3)."""
    return (points_array(P_w, "P_w") - pose.p) @ pose.R


def _front(P: np.ndarray) -> np.ndarray:
    Z = P[:, 2]
    bad = np.flatnonzero(~(Z > 0))
    if bad.size:
        raise ValueError(f"Z (the depth of point {bad[0] + 1}) must be > 0, the point in front of the camera, "
                         f"got Z = {Z[bad[0]]:g}")
    return Z


def depths(P) -> np.ndarray:
    """Z of each point P = (X, Y, Z) in the camera frame (N,), every one > 0 (else a ValueError naming Z)."""
    return _front(points_array(P, "P")).copy()


def project(P) -> np.ndarray:
    """Eq. (2): the normalized coordinates (x, y) = (X/Z, Y/Z) of the camera-frame points P, (N, 2)."""
    P = points_array(P, "P")
    Z = _front(P)
    return P[:, :2] / Z[:, None]


def features(P) -> np.ndarray:
    """s = (x_1, y_1, ..., x_N, y_N) of eq. (2), the stacked normalized coordinates (2N,)."""
    return project(P).reshape(-1)


def to_pixels(s, K: Intrinsics) -> np.ndarray:
    """Eq. (3): (u_1, v_1, ..., u_N, v_N) from the normalized s = (x_1, y_1, ...)."""
    xy = _pairs(s, "s")
    return np.column_stack([K.u0 + K.f_x * xy[:, 0], K.v0 + K.f_y * xy[:, 1]]).reshape(-1)


def to_normalized(s_pix, K: Intrinsics) -> np.ndarray:
    """Eq. (3) inverted: (x_i, y_i) = ((u_i - u0)/f_x, (v_i - v0)/f_y) from the pixels (u_1, v_1, ...)."""
    uv = _pairs(s_pix, "s_pix")
    return np.column_stack([(uv[:, 0] - K.u0) / K.f_x, (uv[:, 1] - K.v0) / K.f_y]).reshape(-1)


def _pairs(s, name: str) -> np.ndarray:
    s = checks.finite_vector(s, None, name)
    if s.size == 0 or s.size % 2:
        raise ValueError(f"{name} must hold (x, y) pairs: an even, nonzero number of entries, got {s.size}")
    return s.reshape(-1, 2)


def exp_twist(v_c, dt: float = 1.0) -> np.ndarray:
    """Eq. (6): the 4 x 4 exp(dt [v_c]^) of the body twist v_c = (v, omega), closed form."""
    v_c = checks.finite_vector(v_c, 6, "v_c")
    dt = checks.finite_number(dt, "dt")
    v, w = v_c[:3] * dt, v_c[3:] * dt
    theta = float(np.linalg.norm(w))
    W = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
    if theta < 1e-8:  # the series to second order: E = I + W + W^2/2, V = I + W/2 + W^2/6
        a, b, c = 1.0, 0.5, 1.0 / 6.0
    else:
        a, b, c = math.sin(theta) / theta, (1 - math.cos(theta)) / theta**2, (theta - math.sin(theta)) / theta**3
    W2 = W @ W
    T = np.eye(4)
    T[:3, :3] = np.eye(3) + a * W + b * W2
    T[:3, 3] = (np.eye(3) + b * W + c * W2) @ v
    return T


def move(pose: Pose, v_c, dt: float) -> Pose:
    """The pose after moving with the constant camera-frame velocity v_c for dt: T exp(dt [v_c]^) (eq. (6))."""
    T = pose.T @ exp_twist(v_c, dt)
    R = T[:3, :3]
    u, _, vt = np.linalg.svd(R)  # remove the rounding (R is a rotation to ~1e-16)
    return Pose(u @ vt, T[:3, 3])


# ---------------------------------------------------------------------------------------------------
# The camera on a planar nR arm, looking down (eqs. (7), (8))
# ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class CameraArm:
    """A planar nR arm (link lengths l_i, n >= 2) moving in the plane z_w = h, a downward camera at its tip (eq. (7))."""

    lengths: tuple[float, ...]
    height: float

    def __post_init__(self):
        l = checks.finite_vector(self.lengths, None, "lengths")
        if l.size < 2:
            raise ValueError(f"lengths must have at least 2 entries (a 2R or longer arm), got {l.size}")
        l = checks.positive_vector(l, l.size, "lengths")
        object.__setattr__(self, "lengths", tuple(float(x) for x in l))
        object.__setattr__(self, "height", checks.positive(self.height, "height"))

    @property
    def n(self) -> int:
        return len(self.lengths)

    def _q(self, q) -> np.ndarray:
        return checks.finite_vector(q, self.n, "q")

    def pose(self, q) -> Pose:
        """Eq. (7): the camera's pose (R(q), p(q))."""
        R, p = self.frame_unchecked(self._q(q))
        return Pose(R, p)

    def frame_unchecked(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(R(q), p(q)) of eq. (7) for a checked float vector q (the inner loop of a simulation)."""
        phi = np.cumsum(q)
        l = np.array(self.lengths)
        c, s = math.cos(phi[-1]), math.sin(phi[-1])
        R = np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])
        return R, np.array([l @ np.cos(phi), l @ np.sin(phi), self.height])

    def world_jacobian(self, q) -> np.ndarray:
        """^wJ(q) of eq. (8) (6 x n): (pdot, omega) in the world frame = ^wJ qd."""
        return self.world_jacobian_unchecked(self._q(q))

    def world_jacobian_unchecked(self, q: np.ndarray) -> np.ndarray:
        phi = np.cumsum(q)
        l = np.array(self.lengths)
        # joint i moves the links i..n: dp/dq_i = sum_{k>=i} l_k (-sin phi_k, cos phi_k)
        J = np.zeros((6, self.n))
        J[0] = -np.cumsum((l * np.sin(phi))[::-1])[::-1]
        J[1] = np.cumsum((l * np.cos(phi))[::-1])[::-1]
        J[5] = 1.0
        return J

    def camera_jacobian(self, q) -> np.ndarray:
        """^cJ(q) = diag(R^T, R^T) ^wJ(q) of eq. (8) (6 x n): v_c = ^cJ(q) qd, in the camera frame."""
        return self.camera_jacobian_unchecked(self._q(q))

    def camera_jacobian_unchecked(self, q: np.ndarray) -> np.ndarray:
        R, _ = self.frame_unchecked(q)
        Jw = self.world_jacobian_unchecked(q)
        return np.vstack([R.T @ Jw[:3], R.T @ Jw[3:]])
