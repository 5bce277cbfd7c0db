"""control.adaptive and control.adaptive_sim against independently obtained values: Pinocchio's CRBA,
Coriolis matrix and gravity for the 2R, hand-derived models of the pendulum and the PR robot, a
textbook 2R regressor typed in here, the symbolic Lyapunov proof, solve_ivp runs (V recomputed from
the hand model), excitation integrals by hand, and each mistake recomputed from its formula."""
import math

import numpy as np
import pinocchio as pin
import pytest
import sympy as sp
from scipy.integrate import cumulative_trapezoid

from helpers.control import adaptive as ad
from helpers.control import adaptive_sim as sim
from helpers.robots.catalog import planar_2r
from helpers.robots.pinocchio_model import PinocchioBuilder

G = 9.81
VALUES = {
    "pendulum": {"m": 1.2, "d": 0.45, "I": 0.07, "g0": G},
    "pendulum_friction": {"m": 1.2, "d": 0.45, "I": 0.07, "g0": G, "F_v": 0.3},
    "2R_horizontal": {"m1": 2.0, "m2": 1.5, "d1": 0.5, "d2": 0.4, "I_1z": 0.2, "I_2z": 0.1, "l1": 1.0},
    "2R_vertical": {"m1": 2.0, "m2": 1.5, "d1": 0.5, "d2": 0.4, "I_1z": 0.2, "I_2z": 0.1, "l1": 1.0, "g0": G},
    "PR": {"m1": 3.0, "m2": 1.4, "d_c2": 0.35, "I_c2": 0.08, "g0": G},
}


def hand_coefficients(kind, v):
    """a of the module docstring, typed from the formulas."""
    if kind.startswith("pendulum"):
        a = [v["I"] + v["m"] * v["d"] ** 2, v["m"] * v["d"] * v["g0"]]
        return np.array(a + ([v["F_v"]] if kind == "pendulum_friction" else []))
    if kind.startswith("2R"):
        a = [v["I_1z"] + v["m1"] * v["d1"] ** 2 + v["I_2z"] + v["m2"] * (v["l1"] ** 2 + v["d2"] ** 2),
             v["m2"] * v["l1"] * v["d2"], v["I_2z"] + v["m2"] * v["d2"] ** 2]
        if kind == "2R_vertical":
            a += [v["g0"] * (v["m1"] * v["d1"] + v["m2"] * v["l1"]), v["g0"] * v["m2"] * v["d2"]]
        return np.array(a)
    m1, m2, d, I, g0 = (v[k] for k in ("m1", "m2", "d_c2", "I_c2", "g0"))
    return np.array([m1 + m2, m2 * d, I + m2 * d * d, g0 * (m1 + m2), g0 * m2 * d])


def hand_regressor(kind, q, qd, v, w):
    """Textbook regressors Y(q, qd, qd_r = v, qdd_r = w), typed in (checked against Pinocchio / hand models below)."""
    if kind.startswith("pendulum"):
        row = [w[0], math.sin(q[0])] + ([v[0]] if kind == "pendulum_friction" else [])
        return np.array([row])
    if kind.startswith("2R"):
        c1, c2, s2, c12 = math.cos(q[0]), math.cos(q[1]), math.sin(q[1]), math.cos(q[0] + q[1])
        Y = np.array([[w[0], c2 * (2 * w[0] + w[1]) - s2 * (qd[1] * v[0] + (qd[0] + qd[1]) * v[1]), w[1], c1, c12],
                      [0.0, c2 * w[0] + s2 * qd[0] * v[0], w[0] + w[1], 0.0, c12]])
        return Y if kind == "2R_vertical" else Y[:, :3]
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    return np.array([[w[0], s2 * qd[1] * v[1] - c2 * w[1], 0.0, -1.0, 0.0],
                     [0.0, -c2 * w[0], w[1], 0.0, c2]])


def hand_model(kind, val, q, qd):
    """(M, C, g, F) of the pendulum and the PR robot, derived by hand (Christoffel symbols of M)."""
    if kind.startswith("pendulum"):
        M = np.array([[val["I"] + val["m"] * val["d"] ** 2]])
        F = np.array([[val.get("F_v", 0.0)]])
        return M, np.zeros((1, 1)), np.array([val["m"] * val["d"] * val["g0"] * math.sin(q[0])]), F
    m1, m2, d, I, g0 = (val[k] for k in ("m1", "m2", "d_c2", "I_c2", "g0"))
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    M = np.array([[m1 + m2, -m2 * d * c2], [-m2 * d * c2, I + m2 * d * d]])
    C = np.array([[0.0, m2 * d * s2 * qd[1]], [0.0, 0.0]])  # the only symbol: c_122 = dM_12/dq_2
    return M, C, np.array([-(m1 + m2) * g0, m2 * g0 * d * c2]), np.zeros((2, 2))


def pinocchio_terms(kind, val, q, qd):
    """(M, C, g) of the planar 2R by Pinocchio (CRBA, Coriolis matrix, generalized gravity)."""
    robot = planar_2r()
    numbers = {"m1": val["m1"], "m2": val["m2"], "l1": val["l1"], "l2": 0.7, "d1": val["d1"], "d2": val["d2"],
               "I_1x": 0.01, "I_1z": val["I_1z"], "I_2x": 0.02, "I_2z": val["I_2z"]}
    builder = PinocchioBuilder(robot.table, robot.links, robot.params)
    model = builder.model([numbers[s.name] for s in robot.params])
    model.gravity = pin.Motion(np.array([0.0, -val.get("g0", 0.0), 0.0]), np.zeros(3))
    data = model.createData()
    M = np.array(pin.crba(model, data, q), copy=True)
    C = np.array(pin.computeCoriolisMatrix(model, data, q, qd), copy=True)
    g = np.array(pin.computeGeneralizedGravity(model, data, q), copy=True)
    nle = np.array(pin.nonLinearEffects(model, data, q, qd), copy=True)
    assert np.allclose(nle, C @ qd + g, atol=1e-12)  # Pinocchio agrees with itself: rnea(q, qd, 0) = C qd + g
    return M, C, g


# -------------------------------------------------------------------------------------------------
# (2): Y a = M qdd_r + C qd_r + g (+ F_v qd_r)
# -------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind", ["2R_horizontal", "2R_vertical"])
def test_regressor_of_the_2r_against_pinocchio(kind):
    mo, val = ad.model(kind), VALUES[kind]
    a = mo.a_num(val)
    assert np.allclose(a, hand_coefficients(kind, val), rtol=1e-14)
    rng = np.random.default_rng(3)
    for _ in range(6):
        q, qd, v, w = rng.uniform(-3, 3, (4, 2))
        M, C, g = pinocchio_terms(kind, val, q, qd)
        Y = mo.Y_num(q, qd, v, w)
        assert np.allclose(Y @ a, M @ w + C @ v + g, atol=1e-11)
        assert np.allclose(Y, hand_regressor(kind, q, qd, v, w), atol=1e-13)
        Mm, Cm, gm, _F = mo.terms(val)  # the plant's terms of the simulator, too
        assert np.allclose(Mm(q), M, atol=1e-12) and np.allclose(Cm(q, qd), C, atol=1e-12) and np.allclose(gm(q), g, atol=1e-12)


@pytest.mark.parametrize("kind", ["pendulum", "pendulum_friction", "PR"])
def test_regressor_against_hand_models(kind):
    mo, val = ad.model(kind), VALUES[kind]
    a = mo.a_num(val)
    assert np.allclose(a, hand_coefficients(kind, val), rtol=1e-14)
    rng = np.random.default_rng(4)
    for _ in range(6):
        q, qd, v, w = rng.uniform(-3, 3, (4, mo.n))
        M, C, g, F = hand_model(kind, val, q, qd)
        Y = mo.Y_num(q, qd, v, w)
        assert np.allclose(Y @ a, M @ w + C @ v + g + F @ v, atol=1e-12)
        assert np.allclose(Y, hand_regressor(kind, q, qd, v, w), atol=1e-13)
        # and the hand C is the Christoffel one: Mdot - 2C skew, Mdot by a finite difference along qd
        h = 1e-6
        Mdot = (hand_model(kind, val, q + h * qd, qd)[0] - hand_model(kind, val, q - h * qd, qd)[0]) / (2 * h)
        N = Mdot - 2 * C
        assert np.allclose(N + N.T, 0, atol=1e-8)


def test_symbolic_regressor_identities_and_shapes():
    for kind in ad.KINDS:
        Y, a, symbols = ad.regressor(kind)
        mo = ad.model(kind)
        assert Y.shape == (mo.n, len(a)) and set(symbols["params"]) == set(ad.PARAMETERS[kind])
        assert ad.regressor_residual(kind) == sp.zeros(mo.n, 1)
        assert ad.skew_symmetry_residual(kind) == sp.zeros(mo.n, mo.n)
        assert not Y.free_symbols & set(symbols["params"].values())  # Y holds no physical parameter
    m, d, I, g0 = (ad.regressor("pendulum")[2]["params"][k] for k in ("m", "d", "I", "g0"))
    assert ad.regressor("pendulum")[1] == (I + m * d**2, m * d * g0)


def test_derive_regressor_refuses_a_model_outside_the_span():
    x, p1, p2 = sp.symbols("x p1 p2")
    assert ad.derive_regressor(sp.Matrix([x * p1 + 2 * x * p2]), (p1 + 2 * p2,), (p1, p2)) == sp.Matrix([[x]])
    with pytest.raises(ValueError, match="E is not linear"):
        ad.derive_regressor(sp.Matrix([x * p1 + x**2 * p2]), (p1 + 2 * p2,), (p1, p2))
    with pytest.raises(ValueError, match="monomial"):
        ad.derive_regressor(sp.Matrix([x * p1 * p2]), (p1, p2), (p1, p2))
    with pytest.raises(ValueError, match="not linearly independent"):
        ad.derive_regressor(sp.Matrix([x * p1]), (p1, 2 * p1), (p1,))


# -------------------------------------------------------------------------------------------------
# (5): the Lyapunov proof
# -------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind", ad.KINDS)
def test_V_dot_is_minus_the_dissipation(kind):
    assert ad.V_dot_residual(kind) == 0


@pytest.mark.parametrize("kind", ["pendulum_friction", "PR"])
def test_V_dot_by_the_inverse_of_M(kind):
    assert ad.V_dot_residual(kind, "inverse") == 0


@pytest.mark.parametrize("kind", ["pendulum_friction", "PR"])
def test_flipped_update_law_leaves_twice_the_cross_term(kind):
    """With a_hat_dot = -Gamma Y^T s the residual is -2 s^T Y (a_hat - a): checked at random numbers
    against ``solve`` and the hand coefficients."""
    residual = ad.V_dot_residual(kind, update_sign=-1)
    assert residual != 0
    mo, cl, val = ad.model(kind), ad.closed_loop_symbols(kind), VALUES[kind]
    rng = np.random.default_rng(5)
    n, p = mo.n, mo.p
    q, qd, q_d, qd_d, qdd_d = rng.uniform(-2, 2, (5, n))
    a_hat = rng.uniform(-1, 1, p)
    Lam, K_D, Gam = rng.uniform(1, 3, n), rng.uniform(1, 3, n), rng.uniform(1, 3, p)
    subs = {**dict(zip(mo.q, q)), **dict(zip(mo.qd, qd)), **dict(zip(cl.q_d, q_d)), **dict(zip(cl.qd_d, qd_d)),
            **dict(zip(cl.qdd_d, qdd_d)), **dict(zip(cl.a_hat, a_hat)), **dict(zip(cl.Lambda.diagonal(), Lam)),
            **dict(zip(cl.K_D.diagonal(), K_D)), **dict(zip(cl.Gamma.diagonal(), Gam)),
            **{mo.params[i]: val[k] for i, k in enumerate(mo.names)}}
    step = ad.solve(kind, q, qd, q_d, qd_d, qdd_d, a_hat, Lam, K_D, Gam)
    expected = -2 * step.s @ step.Y @ (a_hat - hand_coefficients(kind, val))
    assert float(residual.xreplace({k: sp.Float(v, 30) for k, v in subs.items()})) == pytest.approx(expected, rel=1e-10, abs=1e-10)


def test_V_dot_residual_bad_options():
    with pytest.raises(ValueError, match="method"):
        ad.V_dot_residual("pendulum", "cholesky")
    with pytest.raises(ValueError, match="update_sign"):
        ad.V_dot_residual("pendulum", update_sign=2)


# -------------------------------------------------------------------------------------------------
# Numbers at an instant and the mistakes
# -------------------------------------------------------------------------------------------------
def random_instant(kind, seed):
    mo = ad.model(kind)
    rng = np.random.default_rng(seed)
    n, p = mo.n, mo.p
    q, qd, q_d, qd_d, qdd_d = rng.uniform(-2, 2, (5, n))
    return dict(q=q, qd=qd, q_d=q_d, qd_d=qd_d, qdd_d=qdd_d, a_hat=rng.uniform(-1, 3, p),
                Lambda=np.diag(rng.uniform(1, 4, n)), K_D=np.diag(rng.uniform(5, 9, n)), Gamma=np.diag(rng.uniform(1, 5, p)))


def by_hand(x, Y_of):
    """(1), (3), (4) with e = q_d - q and a regressor function Y_of(qd_r, qdd_r)."""
    e, ed = x["q_d"] - x["q"], x["qd_d"] - x["qd"]
    qd_r = x["qd_d"] + x["Lambda"] @ e
    qdd_r = x["qdd_d"] + x["Lambda"] @ ed
    s = ed + x["Lambda"] @ e
    Y = Y_of(qd_r, qdd_r)
    return qd_r, qdd_r, s, Y, Y @ x["a_hat"] + x["K_D"] @ s, x["Gamma"] @ Y.T @ s


def assert_step(step, qd_r, qdd_r, s, Y, tau, a_hat_dot):
    for got, want in ((step.qd_r, qd_r), (step.qdd_r, qdd_r), (step.s, s), (step.Y, Y), (step.tau, tau),
                      (step.a_hat_dot, a_hat_dot)):
        assert np.allclose(got, want, atol=1e-12)


@pytest.mark.parametrize("kind", ad.KINDS)
def test_solve_and_each_mistake_from_its_formula(kind):
    x = random_instant(kind, 7)
    q, qd = x["q"], x["qd"]
    Yh = lambda v, w: hand_regressor(kind, q, qd, v, w)  # noqa: E731
    e = x["q_d"] - x["q"]
    right = ad.solve(kind, **x)
    assert np.allclose(right.e, e) and np.allclose(right.ed, x["qd_d"] - qd)
    qd_r, qdd_r, s, Y, tau, a_hat_dot = by_hand(x, Yh)
    assert np.allclose(s, qd_r - qd)  # (1): s = qd_r - qd = ed + Lambda e
    assert_step(right, qd_r, qdd_r, s, Y, tau, a_hat_dot)

    # Y without qd_r: Y' = Y(q, qd, qd, qdd_d)
    Yw = Yh(qd, x["qdd_d"])
    assert_step(ad.mistake_Y_without_qd_r(kind, **x), qd_r, qdd_r, s, Yw, Yw @ x["a_hat"] + x["K_D"] @ s,
                x["Gamma"] @ Yw.T @ s)
    # the update law's sign flipped
    assert_step(ad.mistake_update_sign(kind, **x), qd_r, qdd_r, s, Y, tau, -a_hat_dot)
    # tau = Y a_hat, without K_D s
    assert_step(ad.mistake_no_damping(kind, **x), qd_r, qdd_r, s, Y, Y @ x["a_hat"], a_hat_dot)
    # e = q - q_d throughout (1)
    wrong = ad.mistake_error_sign(kind, **x)
    e2 = x["q"] - x["q_d"]
    ed2 = x["qd"] - x["qd_d"]
    qd_r2, qdd_r2 = x["qd_d"] + x["Lambda"] @ e2, x["qdd_d"] + x["Lambda"] @ ed2
    s2 = ed2 + x["Lambda"] @ e2
    assert np.allclose(s2, -s)
    Y2 = Yh(qd_r2, qdd_r2)
    assert np.allclose(wrong.e, e2)
    assert_step(wrong, qd_r2, qdd_r2, s2, Y2, Y2 @ x["a_hat"] + x["K_D"] @ s2, x["Gamma"] @ Y2.T @ s2)
    # C qd for C qd_r: Y' a = M qdd_r + C(q, qd) qd + g + F_v qd_r (the true a, the hand / Pinocchio model)
    wrong = ad.mistake_C_times_qd(kind, **x)
    a = hand_coefficients(kind, VALUES[kind])
    if kind.startswith("2R"):
        M, C, g = pinocchio_terms(kind, VALUES[kind], q, qd)
        F = np.zeros((2, 2))
    else:
        M, C, g, F = hand_model(kind, VALUES[kind], q, qd)
    assert np.allclose(wrong.Y @ a, M @ qdd_r + C @ qd + g + F @ qd_r, atol=1e-11)
    assert_step(wrong, qd_r, qdd_r, s, wrong.Y, wrong.Y @ x["a_hat"] + x["K_D"] @ s, x["Gamma"] @ wrong.Y.T @ s)
    if kind.startswith("2R") or kind == "PR":
        assert not np.allclose(wrong.Y, Y)  # a real mistake where C is not zero
    offered = ad.mistakes_for(kind)
    assert set(offered) == set(ad.MISTAKES) - ({"C_times_qd"} if kind.startswith("pendulum") else set())
    for name, f in offered.items():
        assert not np.allclose(f(kind, **x).tau, right.tau) or not np.allclose(f(kind, **x).a_hat_dot, right.a_hat_dot), name


def test_gain_forms_and_hand_numbers_of_the_pendulum():
    """A worked instant: pendulum, q = 0.2, qd = 0.1, q_d = 0.5, qd_d = 1, qdd_d = -0.5, Lambda = 2, K_D = 3, Gamma = 4."""
    x = dict(q=[0.2], qd=[0.1], q_d=[0.5], qd_d=[1.0], qdd_d=[-0.5], a_hat=[0.3, 5.0])
    step = ad.solve("pendulum", **x, Lambda=2.0, K_D=3.0, Gamma=4.0)
    e, ed = 0.3, 0.9
    qd_r, qdd_r = 1.0 + 2 * e, -0.5 + 2 * ed
    s = qd_r - 0.1
    Y = np.array([[qdd_r, math.sin(0.2)]])
    assert step.s == pytest.approx([s]) and step.qd_r == pytest.approx([qd_r]) and step.qdd_r == pytest.approx([qdd_r])
    assert step.tau == pytest.approx([0.3 * qdd_r + 5.0 * math.sin(0.2) + 3 * s])
    assert step.a_hat_dot == pytest.approx(4 * Y[0] * s)
    for Gamma in ([4.0, 4.0], np.diag([4.0, 4.0])):
        other = ad.solve("pendulum", **x, Lambda=[2.0], K_D=np.array([[3.0]]), Gamma=Gamma)
        assert np.allclose(other.tau, step.tau) and np.allclose(other.a_hat_dot, step.a_hat_dot)
    Gam = np.array([[4.0, 1.0], [1.0, 2.0]])  # a full Gamma
    full = ad.solve("pendulum", **x, Lambda=2.0, K_D=3.0, Gamma=Gam)
    assert np.allclose(full.a_hat_dot, Gam @ Y[0] * s)


def test_bad_inputs_name_the_input():
    x = random_instant("2R_vertical", 1)
    cases = [
        ({"q": [0.0]}, "q must have 2"), ({"qd": [np.nan, 0.0]}, "qd must be finite"),
        ({"q_d": [0, 0, 0]}, "q_d must have"), ({"qdd_d": ["a", 1]}, "qdd_d must be numbers"),
        ({"a_hat": np.zeros(3)}, "a_hat must have 5"), ({"Lambda": -1.0}, "Lambda must be > 0"),
        ({"K_D": [1.0, 0.0]}, "K_D must be > 0"), ({"Gamma": -np.eye(5)}, "Gamma must be symmetric positive definite"),
        ({"Gamma": np.ones((2, 2))}, "Gamma must be a scalar"), ({"Lambda": [[1, 2], [0, 1]]}, "Lambda must be symmetric"),
    ]
    for change, message in cases:
        with pytest.raises(ValueError, match=message):
            ad.solve("2R_vertical", **{**x, **change})
    with pytest.raises(ValueError, match="kind must be one of"):
        ad.solve("3R", **x)
    mo = ad.model("2R_vertical")
    with pytest.raises(ValueError, match=r"values: missing \['g0'\]"):
        mo.a_num({k: v for k, v in VALUES["2R_vertical"].items() if k != "g0"})
    with pytest.raises(ValueError, match=r"values\[m1\] must be > 0"):
        mo.a_num({**VALUES["2R_vertical"], "m1": 0.0})
    with pytest.raises(ValueError, match=r"values\[g0\] must be >= 0"):
        mo.a_num({**VALUES["2R_vertical"], "g0": -1.0})
    assert mo.a_num({**VALUES["2R_vertical"], "g0": 0.0})[3] == 0.0  # no gravity is allowed
    with pytest.raises(ValueError, match="values must be a dict"):
        mo.a_num([1.0] * 8)
    with pytest.raises(ValueError, match="qd_r must be finite"):
        mo.Y_num([0, 0], [0, 0], [np.inf, 0], [0, 0])


# -------------------------------------------------------------------------------------------------
# Simulation and excitation
# -------------------------------------------------------------------------------------------------
RICH = sim.sinusoids([0.0], [[0.8, 0.3]], [1.0, 2.5])


def hand_V(run, val, Lam, Gam):
    """V of (5) recomputed from the run's q, qd and a_hat with the hand pendulum model and the analytic reference."""
    M = val["I"] + val["m"] * val["d"] ** 2
    a = hand_coefficients("pendulum", val)
    V = []
    for t, q, qd, a_hat in zip(run.t, run.q[:, 0], run.qd[:, 0], run.a_hat):
        q_d, qd_d = 0.8 * math.sin(t) + 0.3 * math.sin(2.5 * t), 0.8 * math.cos(t) + 0.75 * math.cos(2.5 * t)
        s = (qd_d - qd) + Lam * (q_d - q)
        V.append(0.5 * M * s * s + 0.5 * (a_hat - a) @ (a_hat - a) / Gam)
    return np.array(V)


def test_pendulum_tracks_and_learns_under_excitation():
    val, Lam, K, Gam = VALUES["pendulum"], 5.0, 10.0, 100.0
    run = sim.simulate("pendulum", val, RICH, [0.5], [0.0], [0.0, 0.0], Lam, K, Gam, 10.0, samples=101)
    V = hand_V(run, val, Lam, Gam)
    assert np.allclose(run.V, V, rtol=1e-9)
    assert np.max(np.diff(V)) <= 1e-9 * V[0]  # non-increasing
    assert V[-1] < 1e-4 * V[0]
    assert np.max(np.abs(run.e[-10:])) < 1e-3 and abs(run.e[0, 0]) == pytest.approx(0.5)
    assert np.linalg.norm(run.a_hat[-1] - hand_coefficients("pendulum", val)) < 1e-2
    c = sim.check_run(run)
    assert c.V_increase <= 1e-9 and c.V_balance < 1e-6 and c.e_final < 1e-3 and c.a_error_final < 1e-2
    # V(t) + D(t) = V(0), with D the integral of s^T K_D s by the trapezoid rule on a fine grid (the first second)
    fine = sim.simulate("pendulum", val, RICH, [0.5], [0.0], [0.0, 0.0], Lam, K, Gam, 1.0, samples=2001)
    V = hand_V(fine, val, Lam, Gam)
    D = cumulative_trapezoid(K * fine.s[:, 0] ** 2, fine.t, initial=0.0)
    assert np.max(np.abs(V + D - V[0])) < 1e-3 * V[0]  # the trapezoid error (h = 5e-4 s): 6e-5 V(0)
    assert V[-1] < 0.9 * V[0]


def test_set_point_tracks_but_learns_only_the_gravity_term():
    val, q_d = VALUES["pendulum"], 0.8
    run = sim.simulate("pendulum", val, sim.set_point([q_d]), [0.5], [0.0], [0.0, 0.0], 5.0, 10.0, 100.0, 10.0, samples=101)
    a = hand_coefficients("pendulum", val)
    c = sim.check_run(run)
    assert c.V_increase <= 1e-9 and c.e_final < 1e-6
    assert abs(run.a_hat[-1, 1] - a[1]) < 1e-4  # Y_d = (0, sin q_d): the gravity coefficient is learned
    assert abs(run.a_hat[-1, 0] - a[0]) > 0.1  # the inertia is not
    assert c.a_error_final > 0.1


def test_2r_vertical_short_run_V_non_increasing():
    ref = sim.sinusoids([0.3, -0.2], [[0.6, 0.3, 0.0], [0.4, 0.0, 0.3]], [1.0, 2.3, 3.7])
    run = sim.simulate("2R_vertical", VALUES["2R_vertical"], ref, [0.0, 0.0], [0.0, 0.0], np.zeros(5), 5.0, 20.0, 5.0,
                       3.0, samples=61)
    c = sim.check_run(run)
    assert c.V_increase <= 1e-9 and c.V_balance < 1e-6
    assert c.e_final < 0.5 * c.e_initial
    assert np.allclose(run.q_d[-1], ref.at(3.0)[0]) and np.allclose(run.e, run.q_d - run.q)
    # the torque history is (3) at the sampled states
    k = 30
    step = ad.solve("2R_vertical", run.q[k], run.qd[k], *ref.at(run.t[k]), run.a_hat[k], 5.0, 20.0, 5.0)
    assert np.allclose(step.tau, run.tau[k], atol=1e-12) and np.allclose(step.s, run.s[k], atol=1e-12)


def test_excitation_by_hand():
    """Pendulum: Y_d = (qdd_d, sin q_d), so W = [[int qdd_d^2, int qdd_d sin q_d], [., int sin^2 q_d]] (dense trapezoid)."""
    T = 2 * math.pi * 2
    ex = sim.excitation("pendulum", RICH, T, samples=801)
    t = np.linspace(0, T, 20001)
    q_d = 0.8 * np.sin(t) + 0.3 * np.sin(2.5 * t)
    qdd_d = -0.8 * np.sin(t) - 0.3 * 6.25 * np.sin(2.5 * t)
    Y = np.stack([qdd_d, np.sin(q_d)], axis=1)
    W = np.trapezoid(Y[:, :, None] * Y[:, None, :], t, axis=0)
    assert np.allclose(ex.W, W, rtol=1e-6)
    assert ex.exciting() and ex.rank == 2 and ex.lambda_min == pytest.approx(np.linalg.eigvalsh(W)[0], rel=1e-6)
    assert ex.lambda_min_rate == pytest.approx(ex.lambda_min / T)
    flat = sim.excitation("pendulum", sim.set_point([0.8]), T)
    assert flat.lambda_min == 0.0 and not flat.exciting() and flat.rank == 1
    assert flat.W[1, 1] == pytest.approx(T * math.sin(0.8) ** 2)
    # the 2R in a horizontal plane at a set point: Y_d = 0, nothing is excited
    assert sim.excitation("2R_horizontal", sim.set_point([0.3, 0.4]), 3.0).rank == 0
    rich = sim.sinusoids([0.3, -0.2], [[0.6, 0.3, 0.0], [0.4, 0.0, 0.3]], [1.0, 2.3, 3.7])
    ex2 = sim.excitation("2R_vertical", rich, 10.0)
    assert ex2.exciting() and ex2.rank == 5
    one = sim.sinusoids([0.0, 0.0], [[0.5], [0.0]], [1.0])  # joint 2 at rest at 0: fewer directions than 5
    assert not sim.excitation("2R_vertical", one, 10.0).exciting()


def test_simulation_bad_inputs():
    val = VALUES["pendulum"]
    args = dict(kind="pendulum", values=val, reference=RICH, q0=[0.0], qd0=[0.0], a_hat0=[0.0, 0.0],
                Lambda=1.0, K_D=1.0, Gamma=1.0, t_final=1.0)
    for change, message in [({"reference": "sin"}, "reference must be a Reference"),
                            ({"reference": sim.set_point([0.0, 0.0])}, "reference: 1 joints"),
                            ({"q0": [0.0, 0.0]}, "q0 must have 1"), ({"a_hat0": [0.0]}, "a_hat0 must have 2"),
                            ({"t_final": 0.0}, "t_final must be > 0"), ({"Gamma": [1.0, -1.0]}, "Gamma must be > 0"),
                            ({"values": {**val, "d": -0.1}}, r"values\[d\] must be > 0")]:
        with pytest.raises(ValueError, match=message):
            sim.simulate(**{**args, **change})
    with pytest.raises(RuntimeError, match="diverged"):
        sim.simulate(**{**args, "t_final": 5.0}, max_evaluations=50)
    with pytest.raises(ValueError, match="omegas must be > 0"):
        sim.sinusoids([0.0], [[1.0]], [-1.0])
    with pytest.raises(ValueError, match="amplitudes must be 1 x 2"):
        sim.sinusoids([0.0], [[1.0]], [1.0, 2.0])
    with pytest.raises(ValueError, match="T must be > 0"):
        sim.excitation("pendulum", RICH, -1.0)
    with pytest.raises(ValueError, match="samples must be >= 5"):
        sim.excitation("pendulum", RICH, 1.0, samples=3)
