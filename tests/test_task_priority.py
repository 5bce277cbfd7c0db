"""helpers.control.task_priority against hand-solved cases, brute-force minimization and geometry."""
import numpy as np
import pytest
from scipy.linalg import null_space
from scipy.optimize import minimize

from helpers.control import task_priority as tp
from helpers.ui.drawing import planar_joint_positions


def test_hand_solved_cases():
    # J1 = (1 0 0): P1 = diag(0, 1, 1), J2 P1 = (0 1 0); qd = (1, 0, 0) + (0, 1, 0)(3 - 1) by hand
    r = tp.task_priority([[1, 0, 0]], [[1, 1, 0]], [1.0], [3.0])
    assert np.allclose(r.qd, [1, 2, 0]) and np.allclose(r.residual, 0) and not r.singular
    assert np.allclose(r.P1, np.diag([0, 1, 1]))
    # more secondary components (2) than null-space directions (1): q3 minimizes (3 - q3)^2 + (5 - q3)^2 at 4
    r = tp.task_priority([[1, 0, 0], [0, 1, 0]], [[1, 0, 1], [0, 0, 1]], [1.0, 2.0], [4.0, 5.0])
    assert np.allclose(r.qd, [1, 2, 4]) and np.allclose(r.residual, [-1, 1])
    assert r.residual_norm == pytest.approx(np.sqrt(2)) and r.rank == r.full_rank == 1 and not r.singular
    # J1 and J2 full rank, J2 P1 = 0: an algorithmic singularity; the primary alone is realized
    r = tp.task_priority([[1, 0, 0], [0, 1, 0]], [[1, 0, 0]], [1.0, 2.0], [5.0])
    assert r.singular and r.rank == 0 and r.full_rank == 1
    assert np.allclose(r.qd, [1, 2, 0]) and np.allclose(r.residual, [4.0])


@pytest.mark.parametrize("seed", range(5))
def test_random_tasks_primary_exact_and_secondary_least_squares(seed):
    rng = np.random.default_rng(seed)
    n, m1, m2 = 5, 2, 2 + seed % 2  # 3 null-space directions; 2 or 3 secondary rows
    J1, J2 = rng.normal(size=(m1, n)), rng.normal(size=(m2, n))
    xd1, xd2 = rng.normal(size=m1), rng.normal(size=m2)
    r = tp.task_priority(J1, J2, xd1, xd2)
    assert np.allclose(J1 @ r.qd, xd1, atol=1e-12)
    # brute force: the best secondary error over qd = qd_0 + N z (N a null-space basis, scipy)
    N, qd0 = null_space(J1), np.linalg.lstsq(J1, xd1, rcond=None)[0]
    best = minimize(lambda z: np.sum((xd2 - J2 @ (qd0 + N @ z)) ** 2), np.zeros(N.shape[1]), method="BFGS",
                    options={"gtol": 1e-12})
    assert r.residual_norm == pytest.approx(np.sqrt(best.fun), abs=1e-6)
    # stacked pseudoinverse = task priority when the tasks do not conflict (m1 + m2 <= n, full rank)
    assert np.allclose(tp.qd_stacked(J1, J2, xd1, xd2), r.qd, atol=1e-10)
    # the neighbouring formulas differ, and J2^# in place of (J2 P1)^# disturbs the primary
    assert not np.allclose(tp.qd_unprojected(J1, J2, xd1, xd2), r.qd)
    assert not np.allclose(J1 @ tp.qd_unprojected(J1, J2, xd1, xd2), xd1)
    assert not np.allclose(tp.qd_uncorrected(J1, J2, xd1, xd2), r.qd)


def _fd_jacobian(f, q, h=1e-6):
    return np.stack([(f(q + h * e) - f(q - h * e)) / (2 * h) for e in np.eye(q.size)], axis=-1)


@pytest.mark.parametrize("n, secondary, frame", [(3, "orientation", None), (3, "point", 2), (4, "point", 2),
                                                 (5, "point", 3), (5, "orientation", None)])
def test_planar_tasks_against_numpy_geometry(n, secondary, frame):
    lengths = tuple(0.6 + 0.2 * i for i in range(n))
    tasks = tp.planar_tasks(n, lengths, secondary, frame)
    q = np.linspace(0.3, -0.9, n)
    pts = planar_joint_positions(q, lengths)
    assert np.allclose(tasks.x1(q), pts[-1])
    x2 = (lambda q: planar_joint_positions(q, lengths)[frame]) if frame else (lambda q: np.array([np.sum(q)]))
    assert np.allclose(tasks.x2(q), x2(q))
    assert np.allclose(tasks.J1(q), _fd_jacobian(lambda q: planar_joint_positions(q, lengths)[-1], q), atol=1e-8)
    assert np.allclose(tasks.J2(q), _fd_jacobian(x2, q), atol=1e-8)


@pytest.mark.parametrize("n, secondary, frame, q, singular", [
    (3, "orientation", None, (0.3, 0.0, 0.8), True),   # q2 = 0: the 2R to the wrist is stretched
    (3, "orientation", None, (0.3, 0.5, 0.8), False),
    (4, "point", 2, (0.3, 0.5, 0.7, 0.0), True),       # q4 = 0: links 3 and 4 aligned
    (4, "point", 2, (0.3, 0.5, 0.7, 0.4), False),
    (5, "point", 3, (0.3, 0.5, 0.7, 0.4, np.pi), True),
    (3, "point", 2, (0.3, 0.5, 0.7), False),           # a residual error, but J2 P1 has its full rank 1
])
def test_algorithmic_singularity_against_the_stacked_rank(n, secondary, frame, q, singular):
    tasks = tp.planar_tasks(n, (1.0,) * n, secondary, frame)
    J1, J2 = tasks.J1(q), tasks.J2(q)
    r = tp.task_priority(J1, J2, [0.1, 0.2], np.full(tasks.m2, 0.3))
    stacked = np.linalg.matrix_rank(np.vstack([J1, J2]), tol=1e-8)
    assert np.linalg.matrix_rank(J1) == 2 and np.linalg.matrix_rank(J2) == tasks.m2
    assert r.singular == singular == (stacked < min(n, 2 + tasks.m2))
    assert (tp.algorithmic_singularity_margin(J1, J2) <= tp.ALGORITHMIC_TOL) == singular
    assert np.allclose(J1 @ r.qd, [0.1, 0.2], atol=1e-12)  # the primary holds at the singularity too
    damped = tp.task_priority(J1, J2, [0.1, 0.2], np.full(tasks.m2, 0.3), damping=0.1)
    assert np.allclose(J1 @ damped.qd, [0.1, 0.2], atol=1e-12)


def test_closed_loop_primary_error_decays_exponentially():
    tasks = tp.planar_tasks(4, (1.0, 0.8, 0.7, 0.5), "point", 2)
    q0 = np.array([0.2, 1.0, -1.1, 1.3])
    p_d0 = tasks.x1(q0) + np.array([0.2, -0.1])
    k = 2.0
    x2_d = tasks.x2(q0) + np.array([-0.2, 0.1])
    run = tp.simulate_task_priority(tasks, q0, p_d0, (-0.1, 0.1), x2_d, k, 1.5, damping=0.05)
    assert np.linalg.norm(run.x2[-1] - x2_d) < 0.2 * np.linalg.norm(run.x2[0] - x2_d)  # the secondary converges too
    e_geometry = run.p_d - np.array([planar_joint_positions(q, tasks.arm.lengths)[-1] for q in run.q])
    assert np.abs(e_geometry - np.array([0.2, -0.1]) * np.exp(-k * run.t)[:, None]).max() < 1e-7


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="J1"):
        tp.task_priority([[np.nan, 0, 0]], [[1, 0, 0]], [1.0], [1.0])
    with pytest.raises(ValueError, match="xd1"):
        tp.task_priority([[1, 0, 0]], [[0, 1, 0]], [1.0, 2.0], [1.0])
    with pytest.raises(ValueError, match="xd2"):
        tp.task_priority([[1, 0, 0]], [[0, 1, 0]], [1.0], [1.0, 2.0])
    with pytest.raises(ValueError, match="J1 must have full row rank"):
        tp.task_priority([[1, 0, 0], [2, 0, 0]], [[0, 1, 0]], [1.0, 2.0], [1.0])
    with pytest.raises(ValueError, match="J2 must have as many columns"):
        tp.task_priority([[1, 0, 0]], [[0, 1]], [1.0], [1.0])
    with pytest.raises(ValueError, match="damping"):
        tp.task_priority([[1, 0, 0]], [[0, 1, 0]], [1.0], [1.0], damping=-1.0)
    with pytest.raises(ValueError, match="secondary"):
        tp.PlanarTasks(3, (1.0, 1.0, 1.0), "velocity")
    with pytest.raises(ValueError, match="frame"):
        tp.PlanarTasks(3, (1.0, 1.0, 1.0), "point", 3)
    with pytest.raises(ValueError, match="q"):
        tp.planar_tasks(3, (1.0, 1.0, 1.0), "orientation").J2([0.0, np.inf, 0.0])
    with pytest.raises(ValueError, match="t_final"):
        tp.simulate_task_priority(tp.planar_tasks(3, (1.0, 1.0, 1.0), "orientation"), [0, 1, 1], [1, 1], [0, 0],
                                  [0.5], 1.0, 0.0)


def test_the_simulation_fast_path_is_the_damped_law():
    rng = np.random.default_rng(3)
    J1, J2, xd1, xd2 = rng.normal(size=(2, 4)), rng.normal(size=(2, 4)), rng.normal(size=2), rng.normal(size=2)
    assert np.allclose(tp.qd_damped(J1, J2, xd1, xd2, 0.1), tp.task_priority(J1, J2, xd1, xd2, damping=0.1).qd)
    assert np.allclose(J1 @ tp.qd_damped(J1, J2, xd1, xd2, 0.1), xd1)
