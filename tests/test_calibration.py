"""robots.calibration against independently obtained values: the 2R kinematics and Jacobian worked by hand,
central finite differences, the normal equations, scipy's least_squares, hand-derived null directions of poor
data, and each typical mistake recomputed from the formula its docstring states."""
import math
import time

import numpy as np
import pytest
from scipy.optimize import least_squares

from helpers.estimation import calibration as cal
from finite_differences import central_difference

SETUPS = [cal.Setup(2), cal.Setup(3), cal.Setup(2, base_rotation=True), cal.Setup(2, base_translation=True),
          cal.Setup(3, True, True, True, 0.2), cal.Setup(2, angle=True, angle_weight=0.05)]


def nominal(setup):
    return cal.parameter_vector(setup, [0.5, 0.4, 0.3][:setup.n], np.zeros(setup.n), 0.0, (0.0, 0.0))


def perturbed(setup, seed=0, size=0.03):
    return nominal(setup) + size * np.random.default_rng(seed).uniform(-1, 1, setup.size)


def hand_2r(q, a1, a2, d1, d2):
    """p and Phi of the 2R arm without base terms, written out: t1 = q1 + d1, t12 = t1 + q2 + d2."""
    t1, t12 = q[0] + d1, q[0] + d1 + q[1] + d2
    c1, s1, c12, s12 = math.cos(t1), math.sin(t1), math.cos(t12), math.sin(t12)
    p = np.array([a1 * c1 + a2 * c12, a1 * s1 + a2 * s12])
    Phi = np.array([[c1, c12, -a1 * s1 - a2 * s12, -a2 * s12],
                    [s1, s12, a1 * c1 + a2 * c12, a2 * c12]])
    return p, Phi


def test_2r_kinematics_jacobian_and_step_by_hand():
    setup = cal.Setup(2)
    a1, a2, d1, d2 = 0.7, 0.45, 0.02, -0.03
    phi = [a1, a2, d1, d2]
    q = (0.4, -1.1)
    p, Phi = hand_2r(q, a1, a2, d1, d2)
    assert np.allclose(cal.direct_kinematics(q, phi, setup), p, atol=1e-15)
    assert np.allclose(cal.identification_jacobian(q, phi, setup), Phi, atol=1e-15)
    assert np.allclose(cal.angles(q, phi, setup), [0.4 + d1, 0.4 + d1 - 1.1 + d2])
    # q = 0: p = (a1 + a2, 0) when the offsets are 0
    assert np.allclose(cal.direct_kinematics((0, 0), [a1, a2, 0, 0], setup), [a1 + a2, 0])
    # one step from phi_nom = (0.7, 0.45, 0, 0) on three configurations: the normal equations by hand
    Q = np.array([[0.4, -1.1], [1.5, 0.8], [-2.0, 2.2]])
    true = np.array([0.72, 0.44, 0.015, -0.02])
    y = np.array([hand_2r(qk, *true)[0] for qk in Q])
    nom = np.array([a1, a2, 0.0, 0.0])
    rows = [hand_2r(qk, *nom) for qk in Q]
    Dp = np.concatenate([yk - pk for yk, (pk, _) in zip(y, rows)])
    A = np.vstack([Phik for _, Phik in rows])
    Dphi = np.linalg.solve(A.T @ A, A.T @ Dp)
    step = cal.correction_step(Q, y, nom, setup)
    assert step.rank == 4
    assert np.allclose(step.Dp, Dp, atol=1e-15) and np.allclose(step.Phi, A, atol=1e-15)
    assert np.allclose(step.Dphi, Dphi, atol=1e-12) and np.allclose(step.phi, nom + Dphi, atol=1e-12)
    assert step.residual_before == pytest.approx(np.linalg.norm(Dp))
    after = np.concatenate([yk - hand_2r(qk, *(nom + Dphi))[0] for qk, yk in zip(Q, y)])
    assert step.residual_after == pytest.approx(np.linalg.norm(after)) and step.residual_after < 0.05 * step.residual_before


@pytest.mark.parametrize("setup", SETUPS, ids=str)
def test_jacobian_against_central_differences(setup):
    rng = np.random.default_rng(3)
    phi = perturbed(setup, 1)
    Q = cal.configurations(rng, 4, setup.n)
    stacked = cal.stacked_jacobian(Q, phi, setup)
    for k, q in enumerate(Q):
        fd = central_difference(lambda x: cal.direct_kinematics(q, x, setup), phi)
        J = cal.identification_jacobian(q, phi, setup)
        assert np.abs(J - fd).max() < 1e-8
        assert np.allclose(stacked[k * setup.rows:(k + 1) * setup.rows], J)
    assert cal.jacobian_error(Q, phi, setup) < 1e-8
    if setup.base_rotation:  # the structural equality of the columns
        assert np.allclose(stacked[:, setup.index("beta")], stacked[:, setup.index("dtheta_1")])


@pytest.mark.parametrize("setup", SETUPS, ids=str)
def test_noise_free_gauss_newton_reaches_the_true_parameters(setup):
    rng = np.random.default_rng(5)
    true, nom = perturbed(setup, 2, 0.05), nominal(setup)
    Q = cal.configurations(rng, 6, setup.n)
    y = cal.measurements(Q, true, setup)
    c = cal.calibrate(Q, y, nom, setup)
    assert c.converged and c.iterations < 10
    assert c.residual_norms[0] > 1e-3 and c.residual_norms[-1] < 1e-12
    assert c.rank == setup.size - setup.base_rotation
    err = c.phi - true
    if setup.base_rotation:
        ib, i1 = setup.index("beta"), setup.index("dtheta_1")
        # only beta + dtheta_1 is identified; the minimum-norm steps keep the nominal beta - dtheta_1
        assert c.phi[ib] + c.phi[i1] == pytest.approx(true[ib] + true[i1], abs=1e-12)
        assert c.phi[ib] - c.phi[i1] == pytest.approx(nom[ib] - nom[i1], abs=1e-12)
        err[[ib, i1]] = 0.0
    assert np.abs(err).max() < 1e-10


@pytest.mark.parametrize("setup", [cal.Setup(3), cal.Setup(2, base_translation=True), cal.Setup(3, angle=True, angle_weight=0.1)],
                         ids=str)
def test_against_scipy_least_squares_with_noise(setup):
    rng = np.random.default_rng(11)
    true, nom = perturbed(setup, 4, 0.04), nominal(setup)
    Q = cal.configurations(rng, 10, setup.n)
    y = cal.measurements(Q, true, setup, sigma_p=1e-3, sigma_theta=5e-3, rng=rng)
    est = cal.calibrate(Q, y, nom, setup)
    W = np.tile([1.0, 1.0, setup.angle_weight][:setup.rows], Q.shape[0])

    def r(x):
        d = y - cal.stacked_kinematics(Q, x, setup)
        if setup.angle:
            d[:, 2] = (d[:, 2] + np.pi) % (2 * np.pi) - np.pi
        return W * d.reshape(-1)

    ref = least_squares(r, nom, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15)
    assert np.abs(est.phi - ref.x).max() < 1e-8
    assert est.residual_norms[-1] == pytest.approx(np.linalg.norm(ref.fun), rel=1e-9)
    assert np.abs(est.phi - true).max() < 0.01          # noise of 1 mm: the estimate within a centimetre/centiradian
    check = cal.least_squares_check(Q, y, nom, setup, est.phi)
    assert check.difference < 1e-7 and check.residual_norm == pytest.approx(est.residual_norms[-1], rel=1e-7)


def test_the_step_is_the_minimum_norm_least_squares_solution_when_rank_deficient():
    setup = cal.Setup(2, base_rotation=True)
    rng = np.random.default_rng(2)
    Q = cal.configurations(rng, 5, 2, fixed={2: 0.9})
    true, nom = perturbed(setup, 7), nominal(setup)
    y = cal.measurements(Q, true, setup)
    s = cal.correction_step(Q, y, nom, setup)
    Phi = central_difference(lambda x: cal.stacked_kinematics(Q, x, setup).reshape(-1), nom)
    U, sv, Vt = np.linalg.svd(Phi)
    r = int((sv > 1e-8 * sv[0]).sum())
    assert s.rank == r == 2
    N = Vt[r:].T
    assert np.abs(Phi.T @ (s.Dp - Phi @ s.Dphi)).max() < 1e-7   # normal equations: a least-squares solution
    assert np.abs(N.T @ s.Dphi).max() < 1e-7                    # no null-space component: the minimum norm
    assert cal.step_error(s, setup) < 1e-12


def test_identifiability_structural_base_rotation():
    setup = cal.Setup(3, base_rotation=True)
    rng = np.random.default_rng(8)
    Q = cal.configurations(rng, 8, 3)
    phi = perturbed(setup, 3)
    Phi = central_difference(lambda x: cal.stacked_kinematics(Q, x, setup).reshape(-1), phi)
    assert np.linalg.matrix_rank(Phi, tol=1e-7) == setup.size - 1
    idf = cal.identifiability(Q, phi, setup)
    assert idf.rank == 6 and idf.parameters == 7 and not idf.identifiable
    v = np.zeros(7)
    v[setup.index("beta")], v[setup.index("dtheta_1")] = 1, -1
    assert np.allclose(idf.directions[:, 0] / idf.directions[setup.index("beta"), 0], v)
    assert idf.structural == (True,) and "beta + dtheta_1" in idf.reasons[0]
    assert idf.names[0] in ("beta - dtheta_1", "dtheta_1 - beta")
    assert np.abs(Phi @ idf.null_space).max() < 1e-7
    # without beta the same data identify every parameter (the sum of the offsets included)
    plain = cal.Setup(3)
    assert cal.identifiability(Q, phi[:6], plain).identifiable


def test_poor_data_joint_2_fixed_drops_the_rank_2r():
    setup = cal.Setup(2)
    a1, a2, gamma = 0.5, 0.4, 0.7      # nominal offsets 0: gamma = q2
    Q = cal.configurations(np.random.default_rng(4), 7, 2, fixed={2: gamma})
    phi = nominal(setup)
    Phi = central_difference(lambda x: cal.stacked_kinematics(Q, x, setup).reshape(-1), phi)
    assert np.linalg.matrix_rank(Phi, tol=1e-7) == 2
    # by hand: p = e^{i(q1 + d1)} (a1 + a2 e^{i(gamma + d2)}): invisible when d[e^{i d1} w] = 0,
    # w = a1 + a2 e^{i gamma}: da1 + e^{i gamma} da2 + i a2 e^{i gamma} dd2 + i w dd1 = 0.
    w = a1 + a2 * np.exp(1j * gamma)
    dd1 = -math.sin(gamma) / w.real                     # da2 = 1, dd2 = 0: imaginary part
    da1 = -math.cos(gamma) + w.imag * dd1               # real part
    v1 = np.array([da1, 1.0, dd1, 0.0])
    dd1 = -a2 * math.cos(gamma) / w.real                # dd2 = 1, da2 = 0
    v2 = np.array([a2 * math.sin(gamma) + w.imag * dd1, 0.0, dd1, 1.0])
    for v in (v1, v2):
        assert np.abs(Phi @ v).max() < 1e-8
    idf = cal.identifiability(Q, phi, setup)
    assert idf.rank == 2 and idf.null_space.shape == (4, 2) and idf.structural == (False, False)
    assert all("joint 2 is at q_2 = 0.7 rad" in r for r in idf.reasons)
    P = idf.null_space @ idf.null_space.T
    for v in (v1, v2):
        assert np.allclose(P @ v, v, atol=1e-9)                    # v lies in the reported null space
        assert np.allclose(idf.directions @ np.linalg.lstsq(idf.directions, v, rcond=None)[0], v, atol=1e-9)
    assert "a_2" in " ".join(idf.names)
    # varied q2 restores full rank
    assert cal.identifiability(cal.configurations(np.random.default_rng(4), 7, 2), phi, setup).rank == 4


def test_poor_data_joint_1_fixed_with_base_translation():
    setup = cal.Setup(2, base_translation=True)
    phi = nominal(setup)
    q1 = 0.3
    Q = cal.configurations(np.random.default_rng(6), 6, 2, fixed={1: q1})
    # joint 2 sits at b + a1 (cos q1, sin q1): moving a1 and b together along (cos q1, sin q1) changes nothing;
    # turning link 1 by e (dtheta_1 = e, dtheta_2 = -e) moves joint 2 by a1 e (-sin q1, cos q1), undone by b
    v1 = np.array([1, 0, 0, 0, -math.cos(q1), -math.sin(q1)])
    v2 = np.array([0, 0, 1, -1, 0.5 * math.sin(q1), -0.5 * math.cos(q1)])
    Phi = central_difference(lambda x: cal.stacked_kinematics(Q, x, setup).reshape(-1), phi)
    assert np.abs(Phi @ v1).max() < 1e-8 and np.abs(Phi @ v2).max() < 1e-8
    idf = cal.identifiability(Q, phi, setup)
    assert idf.rank == 4 and all("joint 1 is at q_1" in r for r in idf.reasons)
    P = idf.null_space @ idf.null_space.T
    assert np.allclose(P @ v1, v1, atol=1e-9) and np.allclose(P @ v2, v2, atol=1e-9)
    # without the base translation, the same data identify a_1, a_2, dtheta_1, dtheta_2
    assert cal.identifiability(Q, phi[:4], cal.Setup(2)).identifiable


def test_single_configuration_and_too_few():
    setup = cal.Setup(3)
    phi = nominal(setup)
    idf = cal.identifiability([[0.1, 0.5, -0.4]], phi, setup)
    assert idf.rank == 2 and idf.directions.shape == (6, 4) and "single configuration" in idf.reasons[0]
    Q = np.array([[0.1, 0.5, -0.4], [1.0, -0.7, 0.9]])
    idf = cal.identifiability(Q, phi, setup)
    assert idf.rank == 4 and "2 configurations give 4 equations for 6 parameters" in idf.reasons[0]
    assert np.abs(cal.stacked_jacobian(Q, phi, setup) @ idf.directions).max() < 1e-12


def test_direction_names():
    setup = cal.Setup(2, base_rotation=True)
    assert cal.direction_name([0, 0, -1, 0, 1], setup) == "dtheta_1 - beta"
    assert cal.direction_name([2, -1, 0, 0, 0], setup) == "a_1 - 0.5 a_2"
    with pytest.raises(ValueError, match="^v must not be zero"):
        cal.direction_name(np.zeros(5), setup)


def test_measurements_and_configurations():
    setup = cal.Setup(2, angle=True)
    Q = cal.configurations(np.random.default_rng(1), 4, 2, low=-1, high=1, fixed={1: 0.25})
    assert Q.shape == (4, 2) and np.all(Q[:, 0] == 0.25) and np.all(np.abs(Q[:, 1]) <= 1)
    phi = perturbed(setup, 9)
    clean = cal.measurements(Q, phi, setup)
    for qk, yk in zip(Q, clean):
        p, _ = hand_2r(qk, *phi)
        assert np.allclose(yk, [*p, qk.sum() + phi[2] + phi[3]])
    noisy = cal.measurements(Q, phi, setup, sigma_p=0.002, sigma_theta=0.01, rng=np.random.default_rng(42))
    draws = np.random.default_rng(42)
    e_p, e_t = draws.standard_normal((4, 2)), draws.standard_normal(4)
    assert np.allclose(noisy - clean, np.column_stack([0.002 * e_p, 0.01 * e_t]))
    assert cal.weight_from_noise(0.002, 0.01) == pytest.approx(0.2)


def test_angle_residual_is_wrapped():
    setup = cal.Setup(2, angle=True)
    phi = nominal(setup)
    q = np.array([[3.0, 0.1]])
    y = cal.measurements(q, phi, setup)
    y[0, 2] -= 2 * np.pi          # the same angle, written one turn lower
    assert np.abs(cal.residual(q, y, phi, setup)).max() < 1e-12


def test_bad_inputs():
    s2 = cal.Setup(2)
    phi = nominal(s2)
    Q = [[0.1, 0.2], [0.3, 0.4], [1.0, -1.0]]
    y = cal.measurements(Q, phi, s2)
    with pytest.raises(ValueError, match="^n must be 2 or 3"):
        cal.Setup(4)
    with pytest.raises(ValueError, match="^n must be >= 2"):
        cal.Setup(1)
    with pytest.raises(ValueError, match="^angle_weight must be > 0"):
        cal.Setup(2, angle=True, angle_weight=0)
    with pytest.raises(ValueError, match="^base_rotation must be True or False"):
        cal.Setup(2, base_rotation="yes")
    with pytest.raises(ValueError, match="^phi must have 4 entries"):
        cal.direct_kinematics((0, 0), [1, 1, 0], s2)
    with pytest.raises(ValueError, match="^phi: the link lengths"):
        cal.direct_kinematics((0, 0), [1, -1, 0, 0], s2)
    with pytest.raises(ValueError, match="^phi must be finite"):
        cal.stacked_jacobian(Q, [1, np.nan, 0, 0], s2)
    with pytest.raises(ValueError, match="^q must have 2 entries"):
        cal.identification_jacobian((0, 0, 0), phi, s2)
    with pytest.raises(ValueError, match="^Q must be an m x 2 array"):
        cal.stacked_kinematics(np.zeros((3, 3)), phi, s2)
    with pytest.raises(ValueError, match=r"^y_measured must have shape \(3, 2\)"):
        cal.correction_step(Q, y[:2], phi, s2)
    with pytest.raises(ValueError, match="^y_measured must be finite"):
        cal.calibrate(Q, np.full((3, 2), np.inf), phi, s2)
    with pytest.raises(ValueError, match="^phi_nom must have 4 entries"):
        cal.calibrate(Q, y, phi[:3], s2)
    with pytest.raises(ValueError, match="^setup must be a Setup"):
        cal.correction_step(Q, y, phi, "2R")
    with pytest.raises(ValueError, match="^rcond must be > 0"):
        cal.identifiability(Q, phi, s2, rcond=-1)
    with pytest.raises(ValueError, match="^tol must be > 0"):
        cal.calibrate(Q, y, phi, s2, tol=0)
    with pytest.raises(ValueError, match="^a must be > 0 in every entry"):
        cal.parameter_vector(s2, [0.5, 0], [0, 0])
    with pytest.raises(ValueError, match="^rng must be a numpy Generator when there is noise"):
        cal.measurements(Q, phi, s2, sigma_p=0.01)
    with pytest.raises(ValueError, match="^sigma_p must be >= 0"):
        cal.measurements(Q, phi, s2, sigma_p=-0.01, rng=np.random.default_rng(0))
    with pytest.raises(ValueError, match="^rng must be a numpy Generator"):
        cal.configurations(0, 3, 2)
    with pytest.raises(ValueError, match="^fixed joint must be between 1 and 2"):
        cal.configurations(np.random.default_rng(0), 3, 2, fixed={3: 0.0})
    with pytest.raises(ValueError, match="^high must be > low"):
        cal.configurations(np.random.default_rng(0), 3, 2, low=1, high=1)
    with pytest.raises(ValueError, match="^k must be < 3"):
        cal.mistake_single_configuration(Q, y, phi, s2, k=3)
    with pytest.raises(ValueError, match="^name must be one of"):
        s2.index("beta")
    with pytest.raises(ValueError, match="^phi_nom: the Gauss-Newton step 1 gives a link length"):
        cal.calibrate(Q, cal.measurements(Q, [0.5, 0.4, 3.1, 0], s2), phi, s2)   # the arm turned by ~pi


def _data(setup, seed=0, m=6, noise=0.0):
    rng = np.random.default_rng(seed)
    Q = cal.configurations(rng, m, setup.n)
    y = cal.measurements(Q, perturbed(setup, seed + 1, 0.05), setup, sigma_p=noise, sigma_theta=noise * 5,
                         rng=rng)
    return Q, y, nominal(setup)


def _hand_step(Q, y, nom, setup, cols=None, w=None, flip=1.0, transpose=False):
    """Dphi recomputed from a mistake's formula, with Phi by finite differences and Dp = y - y(q; phi_nom)."""
    Phi = central_difference(lambda x: cal.stacked_kinematics(Q, x, setup).reshape(-1), nom)
    Dp = flip * (y - cal.stacked_kinematics(Q, nom, setup)).reshape(-1)
    wv = np.tile([1.0, 1.0, setup.angle_weight if w is None else w][:setup.rows], len(Q))
    A, b = wv[:, None] * Phi, wv * Dp
    cols = list(range(setup.size)) if cols is None else cols
    Dphi = np.zeros(setup.size)
    Dphi[cols] = A[:, cols].T @ b if transpose else np.linalg.pinv(A[:, cols], rcond=1e-9) @ b
    return Dphi


@pytest.mark.parametrize("setup", [cal.Setup(3), cal.Setup(2, base_rotation=True),
                                   cal.Setup(3, angle=True, angle_weight=0.1)], ids=str)
def test_mistakes_recomputed_from_their_formulas(setup):
    Q, y, nom = _data(setup, 3)
    right = cal.correction_step(Q, y, nom, setup)
    assert np.allclose(right.Dphi, _hand_step(Q, y, nom, setup), atol=1e-7)
    # Phi without the offset columns: Dphi_a = Phi_a# Dp, the rest 0
    m = cal.mistake_lengths_only(Q, y, nom, setup)
    assert np.allclose(m.Dphi, _hand_step(Q, y, nom, setup, cols=list(range(setup.n))), atol=1e-7)
    assert np.all(m.Dphi[setup.n:] == 0) and m.residual_after > right.residual_after
    # Dp with the sign flipped: Phi# (p_nom - p_meas)
    m = cal.mistake_sign_flipped(Q, y, nom, setup)
    assert np.allclose(m.Dphi, _hand_step(Q, y, nom, setup, flip=-1.0), atol=1e-7)
    assert m.residual_after > m.residual_before           # walks away from the data
    # Phi^T Dp instead of Phi# Dp
    m = cal.mistake_transpose(Q, y, nom, setup)
    assert np.allclose(m.Dphi, _hand_step(Q, y, nom, setup, transpose=True), atol=1e-7)
    assert not np.allclose(m.Dphi, right.Dphi, atol=1e-4)
    # one configuration only: Phi(q^(1))# Dp^(1), minimum norm
    m = cal.mistake_single_configuration(Q, y, nom, setup, k=1)
    assert np.allclose(m.Dphi, _hand_step(Q[1:2], y[1:2], nom, setup), atol=1e-7)
    assert m.rank == setup.rows and m.residual_before == pytest.approx(right.residual_before)
    assert m.residual_after > right.residual_after
    # unweighted stacking: (6) with w = 1
    m = cal.mistake_unweighted(Q, y, nom, setup)
    assert np.allclose(m.Dphi, _hand_step(Q, y, nom, setup, w=1.0), atol=1e-7)
    if setup.angle:
        assert not np.allclose(m.Dphi, right.Dphi, atol=1e-6)
    else:
        assert np.allclose(m.Dphi, right.Dphi)
    # the rank taken as the number of parameters
    assert cal.mistake_rank_is_parameter_count(setup) == len(setup.names)
    if setup.base_rotation:
        assert cal.mistake_rank_is_parameter_count(setup) == right.rank + 1


def test_weighted_estimate_is_the_maximum_likelihood_one_and_differs_from_unweighted():
    setup = cal.Setup(2, angle=True, angle_weight=cal.weight_from_noise(1e-3, 2e-2))
    Q, y, nom = _data(setup, 5, m=8, noise=1e-3)   # sigma_theta = 5 sigma_p here, as generated
    weighted = cal.calibrate(Q, y, nom, setup).phi
    unweighted = cal.calibrate(Q, y, nom, cal.Setup(2, angle=True, angle_weight=1.0)).phi
    assert np.abs(weighted - unweighted).max() > 1e-5


def test_solve_and_verify_time():
    setup = cal.Setup(3, base_rotation=True, base_translation=True, angle=True, angle_weight=0.1)
    rng = np.random.default_rng(0)
    Q = cal.configurations(rng, 8, 3)
    true = perturbed(setup, 12, 0.04)
    y = cal.measurements(Q, true, setup)
    nom = nominal(setup)
    cal.verify(Q, y, nom, setup, cal.solve(Q, y, nom, setup), true)   # warm up
    start = time.perf_counter()
    sol = cal.solve(Q, y, nom, setup)
    v = cal.verify(Q, y, nom, setup, sol, true)
    elapsed = time.perf_counter() - start
    print(f"solve + verify: {elapsed * 1e3:.1f} ms")
    assert elapsed < 0.5
    assert sol.identifiability.rank == 8 and sol.identifiability.structural == (True,)
    assert v.jacobian_error < 1e-8 and v.step_error < 1e-10 and v.least_squares.difference < 1e-8
    assert v.true_error < 1e-10 and sol.calibration.converged
