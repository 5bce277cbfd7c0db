"""robots.camera and control.visual_servoing against independently obtained values: the interaction matrix
worked by hand and by finite differences of a projection written here (scipy's expm for the camera's motion),
the rank facts, the closed loop re-integrated here on the points' camera coordinates, the arm's Jacobian by
finite differences of a forward kinematics written here, and each mistake recomputed from its formula."""
import functools
import math
import time

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from helpers.control import visual_servoing as vs
from helpers.robots import camera as cam

P_SQUARE = np.array([[0.1, 0.1, 0.0], [-0.1, 0.1, 0.0], [-0.1, -0.1, 0.0], [0.1, -0.1, 0.0]])
POSE_D = cam.look_at((0.0, 0.0, 0.6), (0.0, 0.0, 0.0), up=(0.0, 1.0, 0.0))
TWIST0 = np.array([0.05, -0.04, -0.1, 0.15, -0.1, 0.4])


def hat(v_c):
    """The 4 x 4 matrix [[[w]_x, v], [0, 0]] of a body twist, written out here."""
    v, w = v_c[:3], v_c[3:]
    return np.array([[0, -w[2], w[1], v[0]], [w[2], 0, -w[0], v[1]], [-w[1], w[0], 0, v[2]], [0, 0, 0, 0.0]])


def project_here(T, P_w):
    """s of world points seen from the camera pose T (4 x 4, camera to world): X/Z, Y/Z of R^T (P_w - p)."""
    P = (np.linalg.inv(T) @ np.column_stack([P_w, np.ones(len(P_w))]).T)[:3].T
    return (P[:, :2] / P[:, 2:]).reshape(-1), P[:, 2]


def L_here(x, y, Z):
    """The point's interaction matrix as printed in Chaumette-Hutchinson (2006), eq. (11)."""
    return np.array([[-1 / Z, 0, x / Z, x * y, -(1 + x * x), y], [0, -1 / Z, y / Z, 1 + y * y, -x * y, -x]])


def stack_here(s, Z, point=L_here):
    return np.vstack([point(s[2 * i], s[2 * i + 1], Z[i]) for i in range(len(Z))])


POSE0 = cam.Pose(*(lambda T: (T[:3, :3], T[:3, 3]))(POSE_D.T @ expm(hat(TWIST0))))


# ---------------------------------------------------------------------------------------------------
# The camera
# ---------------------------------------------------------------------------------------------------
def test_projection_pixels_and_intrinsics():
    P = np.array([[0.2, -0.1, 2.0], [0.0, 0.3, 1.5]])
    assert np.allclose(cam.features(P), [0.1, -0.05, 0.0, 0.2])
    K = cam.Intrinsics.metric(f=0.008, rho_u=1e-5, rho_v=2e-5, u0=320, v0=240)
    assert (K.f_x, K.f_y) == pytest.approx((800.0, 400.0))
    pix = cam.to_pixels([0.1, -0.05, 0.0, 0.2], K)
    assert np.allclose(pix, [320 + 80, 240 - 20, 320, 240 + 80])
    assert np.allclose(cam.to_normalized(pix, K), [0.1, -0.05, 0.0, 0.2])
    # world to camera: P = R^T (P_w - p)
    P_w = np.array([[1.0, 2.0, 3.0]])
    assert np.allclose(cam.in_camera(POSE0, P_w)[0], POSE0.R.T @ (P_w[0] - POSE0.p))


def test_look_at_and_exp_twist_against_expm():
    pose = cam.look_at((1.0, 2.0, 3.0), (0.0, 0.0, 0.0))
    assert np.allclose(pose.R[:, 2], -np.array([1, 2, 3]) / math.sqrt(14))
    assert abs(pose.R[2, 0]) < 1e-15 and np.isclose(np.linalg.det(pose.R), 1.0)
    rng = np.random.default_rng(3)
    for v_c in (rng.normal(size=6), np.array([0.3, -0.2, 0.1, 0, 0, 0]), 1e-10 * rng.normal(size=6)):
        assert np.allclose(cam.exp_twist(v_c, 0.7), expm(0.7 * hat(v_c)), atol=1e-14)
    moved = cam.move(POSE_D, TWIST0, 1.0)
    assert np.allclose(moved.T, POSE0.T, atol=1e-14)


def test_camera_velocity_convention_moves_points_as_minus_v_minus_w_cross_P():
    """Eq. (5) of camera: a world point seen from T exp(t [v_c]^) moves as Pdot = -v - omega x P (t = 0)."""
    v_c = np.array([0.2, -0.1, 0.3, 0.4, 0.5, -0.6])
    P_w = np.array([[0.3, 0.2, 0.1]])
    h = 1e-6
    P = lambda t: (np.linalg.inv(POSE0.T @ expm(t * hat(v_c))) @ np.append(P_w[0], 1.0))[:3]  # noqa: E731
    Pdot = (P(h) - P(-h)) / (2 * h)
    assert np.allclose(Pdot, -v_c[:3] - np.cross(v_c[3:], P(0.0)), atol=1e-8)


# ---------------------------------------------------------------------------------------------------
# The interaction matrix
# ---------------------------------------------------------------------------------------------------
def test_single_point_by_hand():
    # x = 0.1, y = -0.2, Z = 2: 1/Z = 0.5, x/Z = 0.05, y/Z = -0.1, xy = -0.02, 1 + x^2 = 1.01, 1 + y^2 = 1.04
    L = vs.interaction_matrix_point(0.1, -0.2, 2.0)
    assert np.allclose(L, [[-0.5, 0, 0.05, -0.02, -1.01, -0.2], [0, -0.5, -0.1, 1.04, 0.02, -0.1]], atol=1e-15)
    # at the image centre (x = y = 0), Z = 2: L = [[-1/2, 0, 0, 0, -1, 0], [0, -1/2, 0, 1, 0, 0]], L L^T = 1.25 I,
    # L^+ = L^T / 1.25; e = (0.1, 0), lambda = 1: v_c = -L^T e / 1.25 = (0.04, 0, 0, 0, 0.08, 0)
    step = vs.solve([0.0, 0.0], 2.0, [-0.1, 0.0], 2.0, lam=1.0)
    assert np.allclose(step.v_c, [0.04, 0, 0, 0, 0.08, 0], atol=1e-15)
    # xdot = -v_x/Z - (1 + x^2) omega_y = -0.02 - 0.08 = -0.1 = -lambda e_x; ydot = 0
    assert np.allclose(step.sdot, [-0.1, 0.0], atol=1e-15)
    assert step.rank == 2


def test_interaction_matrix_against_finite_differences_of_the_projection():
    rng = np.random.default_rng(7)
    h = 1e-6
    for _ in range(4):
        pose = cam.Pose(*(lambda T: (T[:3, :3], T[:3, 3]))(POSE_D.T @ expm(hat(0.3 * rng.normal(size=6)))))
        P_w = np.column_stack([rng.uniform(-0.2, 0.2, (5, 2)), rng.uniform(-0.2, 0.1, 5)])
        s, Z = project_here(pose.T, P_w)
        fd = np.column_stack([(project_here(pose.T @ expm(h * hat(e)), P_w)[0]
                               - project_here(pose.T @ expm(-h * hat(e)), P_w)[0]) / (2 * h) for e in np.eye(6)])
        assert np.allclose(vs.interaction_matrix(s, Z), fd, atol=1e-8)
        assert np.allclose(vs.interaction_matrix(s, Z), stack_here(s, Z), atol=1e-15)
        assert vs.check_interaction_matrix(pose, P_w) < 1e-8


def test_rank_of_one_to_four_points_and_of_collinear_points():
    P = np.array([[0.1, 0.2, 2.0], [-0.3, 0.1, 1.5], [0.2, -0.3, 2.5], [-0.1, -0.2, 1.8]])
    for N, expected in ((1, 2), (2, 4), (3, 6), (4, 6)):
        s, Z = cam.features(P[:N]), P[:N, 2]
        assert vs.rank(vs.interaction_matrix(s, Z)) == expected
    # three collinear points P = a + t d: rotating about their line (omega = d, v = a x d, the camera's origin
    # moving on a circle about the line) changes no image, so L (a x d, d) = 0 and the rank is 5
    a, d = np.array([0.1, 0.2, 2.0]), np.array([0.3, -0.1, 0.5])
    line = np.array([a, a + d, a + 2.3 * d])
    L = vs.interaction_matrix(cam.features(line), line[:, 2])
    assert vs.rank(L) == 5
    assert np.allclose(L @ np.concatenate([np.cross(a, d), d]), 0.0, atol=1e-14)
    # the pseudoinverse of this rank-5 matrix: the four Penrose conditions, X = L^+ column by column
    X = np.column_stack([vs.pinv_times(L, b) for b in np.eye(6)])
    for lhs, rhs in ((L @ X @ L, L), (X @ L @ X, X), ((L @ X).T, L @ X), ((X @ L).T, X @ L)):
        assert np.allclose(lhs, rhs, atol=1e-10)
    # the mean of L and L_d, written out
    s_d, Z_d = cam.features(P + 0.05), P[:, 2] + 0.05
    s, Z = cam.features(P), P[:, 2]
    assert np.allclose(vs.mean_interaction_matrix(s, Z, s_d, Z_d), (stack_here(s, Z) + stack_here(s_d, Z_d)) / 2)
    assert np.allclose(vs.interaction_estimate("current_goal_Z", s, Z, s_d, Z_d), stack_here(s, Z_d))
    assert np.allclose(vs.interaction_estimate("desired", s, Z, s_d, Z_d), stack_here(s_d, Z_d))


# ---------------------------------------------------------------------------------------------------
# The closed loop
# ---------------------------------------------------------------------------------------------------
def points_loop_here(P_w, pose0, s_d, Z_d, lam, t, variant):
    """The closed loop integrated on the points' camera coordinates, Pdot = -v - omega x P, with the law
    v_c = -lambda Lhat^+ (s - s_d) and the matrices of this file."""
    P0 = (P_w - pose0.p) @ pose0.R

    K_d = -lam * np.linalg.pinv(stack_here(s_d, Z_d))

    def rhs(_t, y):
        P = y.reshape(-1, 3)
        x, yy, Z = P[:, 0] / P[:, 2], P[:, 1] / P[:, 2], P[:, 2]
        e = np.column_stack([x, yy]).reshape(-1) - s_d
        if variant == "current":  # the rows of L_here, for every point at once
            o = np.zeros_like(Z)
            L = np.stack([np.column_stack([-1 / Z, o, x / Z, x * yy, -(1 + x * x), yy]),
                          np.column_stack([o, -1 / Z, yy / Z, 1 + yy * yy, -x * yy, -x])], axis=1).reshape(-1, 6)
            v_c = -lam * np.linalg.lstsq(L, e, rcond=None)[0]
        else:
            v_c = K_d @ e
        return (-v_c[:3] - np.cross(v_c[3:], P)).reshape(-1)

    sol = solve_ivp(rhs, (0, t[-1]), P0.reshape(-1), method="DOP853", t_eval=t, rtol=1e-10, atol=1e-12)
    P = sol.y.T.reshape(len(t), -1, 3)
    return (P[:, :, :2] / P[:, :, 2:]).reshape(len(t), -1)


def test_true_L_three_points_decay_exactly_as_e0_exp_minus_lambda_t():
    lam = 1.5
    run = vs.simulate(P_SQUARE[:3], POSE0, POSE_D, lam, 5.0, "current", samples=101)
    s_d, Z_d = project_here(POSE_D.T, P_SQUARE[:3])
    e = run.s - s_d
    assert np.abs(e - e[0] * np.exp(-lam * run.t)[:, None]).max() < 1e-8 * np.abs(e[0]).max()
    assert np.allclose(run.s, points_loop_here(P_SQUARE[:3], POSE0, s_d, Z_d, lam, run.t, "current"), atol=1e-8)
    assert vs.exponential_deviation(run) < 1e-8 and vs.straight_line_deviation(run) < 1e-8
    # the camera reaches the goal pose (3 points: one of up to 4 poses with the same image; here the goal)
    assert np.allclose(run.p[-1], POSE_D.p, atol=1e-3) and np.allclose(run.R[-1], POSE_D.R, atol=1e-3)


def test_true_L_four_points_decrease_but_not_exactly_exponentially():
    lam = 1.0
    run = vs.simulate(P_SQUARE, POSE0, POSE_D, lam, 8.0, "current", samples=161)
    s_d, Z_d = project_here(POSE_D.T, P_SQUARE)
    assert np.allclose(run.s, points_loop_here(P_SQUARE, POSE0, s_d, Z_d, lam, run.t, "current"), atol=1e-8)
    e = run.s - s_d
    norms = np.linalg.norm(e, axis=1)
    assert np.all(np.diff(norms) < 0)                          # d|e|^2/dt = -2 lambda |Pi e|^2 <= 0
    dev = np.abs(e - e[0] * np.exp(-lam * run.t)[:, None]).max() / np.abs(e[0]).max()
    assert 1e-4 < dev < 0.02                                  # O(|e(0)|^2): small, not zero
    assert dev == pytest.approx(vs.exponential_deviation(run), rel=1e-12)
    # edot = -lambda Pi e with Pi = L L^+ the projector on range L: differentiate e along the run
    h = 1e-5
    for k in (0, 40, 100):
        pose = cam.Pose(run.R[k], run.p[k])
        step = vs.solve_pose(P_SQUARE, pose, POSE_D, lam)
        T_plus, T_minus = pose.T @ expm(h * hat(step.v_c)), pose.T @ expm(-h * hat(step.v_c))
        edot = (project_here(T_plus, P_SQUARE)[0] - project_here(T_minus, P_SQUARE)[0]) / (2 * h)
        L = step.L
        assert np.allclose(edot, -lam * L @ np.linalg.pinv(L) @ step.e, atol=1e-8)
    assert np.allclose(run.p[-1], POSE_D.p, atol=1e-3)


@functools.lru_cache(maxsize=None)
def true_run():
    return vs.simulate(P_SQUARE, POSE0, POSE_D, 1.0, 10.0, "current", samples=101)


@pytest.mark.parametrize("variant", ["desired", "current_goal_Z", "mean"])
def test_estimated_depths_still_converge_along_curved_image_paths(variant):
    lam = 1.0
    run = vs.simulate(P_SQUARE, POSE0, POSE_D, lam, 10.0, variant, samples=101)
    s_d, Z_d = project_here(POSE_D.T, P_SQUARE)
    if variant == "desired":
        assert np.allclose(run.s, points_loop_here(P_SQUARE, POSE0, s_d, Z_d, lam, run.t, variant), atol=1e-8)
    e = run.s - s_d
    assert np.linalg.norm(e[-1]) / np.linalg.norm(e[0]) < 1e-3
    assert np.allclose(run.p[-1], POSE_D.p, atol=1e-3) and np.allclose(run.R[-1], POSE_D.R, atol=1e-3)
    true = true_run()
    dev = np.abs(e - e[0] * np.exp(-lam * run.t)[:, None]).max() / np.abs(e[0]).max()
    assert dev > 4 * vs.exponential_deviation(true)
    assert vs.straight_line_deviation(run) > 4 * vs.straight_line_deviation(true)
    traj = vs.image_trajectories(run)
    assert traj.shape == (101, 4, 2) and np.allclose(traj[0].reshape(-1), run.s[0])
    K = cam.Intrinsics(800, 800, 320, 240)
    assert np.allclose(vs.image_trajectories(run, K)[:, :, 0], 320 + 800 * traj[:, :, 0])


# ---------------------------------------------------------------------------------------------------
# The camera on a planar arm
# ---------------------------------------------------------------------------------------------------
def arm_pose_here(lengths, h, q):
    """The tip frame of the planar arm by products of planar rotations, then the camera: z_c down, x_c along link n."""
    R, p = np.eye(3), np.zeros(3)
    for l, qi in zip(lengths, q):
        c, s = math.cos(qi), math.sin(qi)
        R = R @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
        p = p + R @ np.array([l, 0, 0])
    R_c = R @ np.diag([1.0, -1.0, -1.0])          # rotation by pi about x_tip
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R_c, p + [0, 0, h]
    return T


def test_camera_arm_pose_and_jacobian_against_finite_differences():
    arm = cam.CameraArm((0.5, 0.4, 0.3), 0.8)
    rng = np.random.default_rng(5)
    h = 1e-6
    for _ in range(3):
        q = rng.uniform(-2, 2, 3)
        assert np.allclose(arm.pose(q).T, arm_pose_here(arm.lengths, 0.8, q), atol=1e-14)
        T = arm_pose_here(arm.lengths, 0.8, q)
        cols = []
        for i in range(3):
            X = np.linalg.inv(T) @ (arm_pose_here(arm.lengths, 0.8, q + h * np.eye(3)[i])
                                    - arm_pose_here(arm.lengths, 0.8, q - h * np.eye(3)[i])) / (2 * h)
            cols.append([X[0, 3], X[1, 3], X[2, 3], X[2, 1], X[0, 2], X[1, 0]])
        assert np.allclose(arm.camera_jacobian(q), np.array(cols).T, atol=1e-8)
        assert vs.check_camera_jacobian(arm, q) < 1e-8
    # omega_c = (0, 0, -phidot) and the depth of a table point is h
    assert np.allclose(arm.camera_jacobian([0.1, 0.2, 0.3])[3:], [[0, 0, 0], [0, 0, 0], [-1, -1, -1]])
    assert np.allclose(vs.features_at(arm.pose([0.1, 0.2, 0.3]), [[0.7, 0.4, 0.0]])[1], [0.8])


def test_arm_servo_exponential_when_square_and_converging_otherwise():
    P_table = np.array([[0.9, 0.3, 0.0], [1.0, 0.2, 0.0]])
    lam = 1.0
    # 2R, one point: L cJ is 2 x 2, nonsingular: e(t) = e(0) e^{-lambda t}
    arm2 = cam.CameraArm((0.5, 0.4), 0.8)
    run = vs.simulate_arm(arm2, [0.3, 0.5], [0.2, 0.6], P_table[:1], lam, 6.0, samples=61)
    e = run.e
    assert np.abs(e - e[0] * np.exp(-lam * run.t)[:, None]).max() < 1e-8 * np.abs(e[0]).max()
    assert np.allclose(run.q[-1], [0.2, 0.6], atol=1e-2)
    # by hand at q: v_c = cJ qd and qd = -lambda (L cJ)^{-1} e
    step = vs.solve_arm(arm2, [0.3, 0.5], [0.2, 0.6], P_table[:1], lam)
    LJ = stack_here(step.s, step.Z) @ step.cJ
    assert np.allclose(step.qd, -lam * np.linalg.solve(LJ, step.e)) and step.rank == 2
    assert np.allclose(step.v_c, step.cJ @ step.qd)
    # 3R, two points: L cJ is 4 x 3 of rank 3; the camera pose (x, y, phi) is fixed by the image
    arm3 = cam.CameraArm((0.5, 0.4, 0.3), 0.8)
    run = vs.simulate_arm(arm3, [0.3, 0.5, -0.5], [0.2, 0.6, -0.3], P_table, lam, 10.0, samples=101)
    assert np.linalg.norm(run.e[-1]) / np.linalg.norm(run.e[0]) < 1e-3
    assert np.allclose(arm3.pose(run.q[-1]).T, arm3.pose([0.2, 0.6, -0.3]).T, atol=1e-3)
    assert vs.exponential_deviation(run) > 1e-4


# ---------------------------------------------------------------------------------------------------
# Mistakes, each recomputed from its docstring's formula
# ---------------------------------------------------------------------------------------------------
S = np.array([0.12, -0.05, -0.08, 0.1, 0.03, 0.15, -0.1, -0.12])
Z = np.array([0.7, 0.65, 0.8, 0.75])
S_D = np.array([0.15, 0.15, -0.15, 0.15, -0.15, -0.15, 0.15, -0.15])
Z_D = np.full(4, 0.6)
LAM = 0.8


def test_mistakes_recomputed_from_their_formulas():
    e = S - S_D
    L = stack_here(S, Z)
    right = -LAM * np.linalg.pinv(L) @ e
    assert np.allclose(vs.solve(S, Z, S_D, Z_D, LAM).v_c, right)

    flipped_v = lambda x, y, z: np.array([[1 / z, 0, -x / z, x * y, -(1 + x * x), y],  # noqa: E731
                                          [0, 1 / z, -y / z, 1 + y * y, -x * y, -x]])
    m = vs.mistake_translation_sign(S, Z, S_D, Z_D, LAM)
    assert np.allclose(m.v_c, -LAM * np.linalg.pinv(stack_here(S, Z, flipped_v)) @ e)

    flipped_y = lambda x, y, z: np.array([[-1 / z, 0, x / z, x * y, -(1 + x * x), y],  # noqa: E731
                                          [0, 1 / z, -y / z, -(1 + y * y), x * y, x]])
    m = vs.mistake_row_sign(S, Z, S_D, Z_D, LAM, row=1)
    assert np.allclose(m.v_c, -LAM * np.linalg.pinv(stack_here(S, Z, flipped_y)) @ e)
    flipped_x = lambda x, y, z: np.array([[1 / z, 0, -x / z, -x * y, 1 + x * x, -y],  # noqa: E731
                                          [0, -1 / z, y / z, 1 + y * y, -x * y, -x]])
    assert np.allclose(vs.mistake_row_sign(S, Z, S_D, Z_D, LAM, row=0).v_c,
                       -LAM * np.linalg.pinv(stack_here(S, Z, flipped_x)) @ e)

    m = vs.mistake_unit_depths(S, Z, S_D, Z_D, LAM)
    assert np.allclose(m.v_c, -LAM * np.linalg.pinv(stack_here(S, np.ones(4))) @ e)
    assert np.allclose(m.sdot, L @ m.v_c)

    assert np.allclose(vs.mistake_transpose(S, Z, S_D, Z_D, LAM).v_c, -LAM * L.T @ e)
    assert np.allclose(vs.mistake_law_sign(S, Z, S_D, Z_D, LAM).v_c, -LAM * np.linalg.pinv(L) @ (S_D - S))

    K = cam.Intrinsics(800, 780, 320, 240)
    u = np.array([320 + 800 * S[0::2], 240 + 780 * S[1::2]]).T.reshape(-1)
    u_d = np.array([320 + 800 * S_D[0::2], 240 + 780 * S_D[1::2]]).T.reshape(-1)
    assert np.allclose(vs.mistake_pixels(S, Z, S_D, Z_D, LAM, K).v_c, -LAM * np.linalg.pinv(stack_here(u, Z)) @ (u - u_d))

    # with the goal's matrix too: each mistake acts on the estimate Lhat = L(s_d, Z_d)
    L_d = stack_here(S_D, Z_D)
    assert np.allclose(vs.mistake_transpose(S, Z, S_D, Z_D, LAM, "desired").v_c, -LAM * L_d.T @ e)
    assert np.allclose(vs.solve(S, Z, S_D, Z_D, LAM, "desired").v_c, -LAM * np.linalg.pinv(L_d) @ e)

    arm = cam.CameraArm((0.5, 0.4, 0.3), 0.8)
    P_table = np.array([[0.9, 0.3, 0.0], [1.0, 0.2, 0.0]])
    m = vs.mistake_world_jacobian(arm, [0.3, 0.5, -0.5], [0.2, 0.6, -0.3], P_table, LAM)
    right = vs.solve_arm(arm, [0.3, 0.5, -0.5], [0.2, 0.6, -0.3], P_table, LAM)
    Jw = arm.world_jacobian([0.3, 0.5, -0.5])
    assert np.allclose(m.qd, -LAM * np.linalg.pinv(stack_here(right.s, right.Z) @ Jw) @ right.e)
    assert not np.allclose(m.qd, right.qd, atol=1e-3)
    for wrong in (vs.mistake_translation_sign, vs.mistake_unit_depths, vs.mistake_transpose, vs.mistake_law_sign):
        assert not np.allclose(wrong(S, Z, S_D, Z_D, LAM).v_c, vs.solve(S, Z, S_D, Z_D, LAM).v_c, atol=1e-3)


# ---------------------------------------------------------------------------------------------------
# Bad input and the time of one solve + verification
# ---------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("call, name", [
    (lambda: vs.interaction_matrix([0.1, 0.2], [0.0]), "Z"),
    (lambda: vs.interaction_matrix([0.1, 0.2, 0.3, 0.4], [1.0, -2.0]), "Z"),
    (lambda: vs.interaction_matrix_point(0.1, 0.2, -1.0), "Z"),
    (lambda: vs.solve(S, Z, S_D, np.r_[Z_D[:3], 0.0], LAM), "Z_d"),
    (lambda: vs.solve(S, Z, S_D, Z_D, 0.0), "lam"),
    (lambda: vs.solve(S, Z, S_D[:6], Z_D, LAM), "s_d"),
    (lambda: vs.solve(S[:7], Z, S_D, Z_D, LAM), "s"),
    (lambda: vs.solve(S, Z, S_D, Z_D, LAM, "true"), "variant"),
    (lambda: vs.interaction_matrix([np.nan, 0.2], [1.0]), "s"),
    (lambda: cam.project([[0.1, 0.2, 1.0], [0.1, 0.2, -0.5]]), "Z"),
    (lambda: vs.features_at(POSE_D, [[0.0, 0.0, 1.0]]), "Z"),
    (lambda: cam.Intrinsics(-800, 800, 320, 240), "f_x"),
    (lambda: cam.Pose(np.diag([1.0, 1.0, -1.0]), [0, 0, 0]), "R"),
    (lambda: cam.CameraArm((0.5,), 0.8), "lengths"),
    (lambda: cam.CameraArm((0.5, 0.4), 0.0), "height"),
    (lambda: vs.simulate(P_SQUARE, POSE0, POSE_D, 1.0, -1.0), "t_final"),
])
def test_bad_input_names_it(call, name):
    with pytest.raises(ValueError) as info:
        call()
    assert str(info.value).startswith(name + " ")


def test_one_solve_and_verification_is_fast():
    start = time.perf_counter()
    out = vs.verify(P_SQUARE, POSE0, POSE_D, 1.0, 8.0, "current")
    elapsed = time.perf_counter() - start
    print(f"one solve + verification: {elapsed:.3f} s")
    assert out["L finite-difference error"] < 1e-8 and out["convergence ratio"] < 1e-3
    assert elapsed < 2.0
