"""Computed-torque tracking (``control.computed_torque``, ``control.computed_torque_sim``), checked independently:
the law against a pendulum worked by hand and against Pinocchio's forward dynamics (ABA), the closed-form
error against ``solve_ivp`` of the linear loop, the nonlinear robot (Pinocchio) under the exact law against
the closed form, the steady error of a wrong model against the robot at rest, and each mistake from its formula.
"""
import math
import time

import numpy as np
import pinocchio as pin
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from helpers.control import computed_torque as ct
from helpers.control import computed_torque_sim as cs
from helpers.robots import two_link
from helpers.robots.catalog import planar_2r
from helpers.robots.dh import dh_table
from helpers.robots.lagrange import RobotModel
from helpers.robots.moving_frames import LinkInertia
from helpers.robots.pinocchio_model import PinocchioBuilder

G = 9.81


# ---------------------------------------------------------------------------------------------------
# Robots
# ---------------------------------------------------------------------------------------------------
def pendulum(m=2.0, l=0.5, g0=G) -> ct.ModelTerms:
    """One link: M = m l^2, c = 0, g = m g0 l cos q (angle from the horizontal)."""
    return ct.ModelTerms(lambda q: np.array([[m * l * l]]), lambda q, qd: np.zeros(1),
                         lambda q: np.array([m * g0 * l * math.cos(q[0])]), 1)


@pytest.fixture(scope="module")
def arm():
    """The planar 2R in a vertical plane: the Lagrangian model (law) and Pinocchio's (plant, ABA)."""
    robot = planar_2r()
    values = two_link.parameter_values([2.0, 1.5], [0.5, 0.4], [0.1, 0.05], [1.0, 0.8], G)
    by_name = {s.name: v for s, v in values.items()} | {"l2": 0.8, "I_1x": 0.01, "I_2x": 0.01}
    builder = PinocchioBuilder(robot.table, robot.links, robot.params)
    pin_values = {s: by_name[s.name] for s in robot.params}
    model = builder.model(pin_values)
    model.gravity = pin.Motion(np.array([0.0, -G, 0.0]), np.zeros(3))
    return {"law": ct.ModelTerms.of(two_link.model(), values), "values": values,
            "plant": cs.pinocchio_terms(builder, pin_values, (0.0, -G, 0.0)), "pin": (model, model.createData())}


def pin_terms(arm, q, qd):
    """M, c, g straight from Pinocchio (for recomputing formulas in the tests)."""
    model, data = arm["pin"]
    M = np.array(pin.crba(model, data, q), copy=True)
    M = np.triu(M) + np.triu(M, 1).T
    g = np.array(pin.computeGeneralizedGravity(model, data, q), copy=True)
    c = np.array(pin.nonLinearEffects(model, data, q, qd), copy=True) - g
    return M, c, g


def spatial_3r():
    """An anthropomorphic RRR (DH numbers, link masses symbolic): the Lagrangian model and a Pinocchio builder."""
    R = sp.Rational
    m = sp.symbols("m1 m2 m3", positive=True)
    table = dh_table([(sp.pi / 2, 0, R(1, 2), None), (0, R(2, 5), 0, None), (0, R(3, 10), 0, None)], "RRR")
    links = [LinkInertia(m[0], sp.Matrix([0, -R(1, 5), 0]), sp.diag(R(2, 100), R(1, 100), R(2, 100))),
             LinkInertia(m[1], sp.Matrix([-R(1, 5), 0, 0]), sp.diag(R(1, 100), R(3, 100), R(3, 100))),
             LinkInertia(m[2], sp.Matrix([-R(3, 20), 0, 0]), sp.diag(R(5, 1000), R(2, 100), R(2, 100)))]
    g0 = sp.Symbol("g0", positive=True)
    return RobotModel.from_dh(table, links, g0=(0, 0, -g0)), PinocchioBuilder(table, links, m), m


Q, QD = np.array([0.3, -0.4]), np.array([0.5, 1.0])
REF = ct.Reference([0.5, -0.1], [0.2, -0.3], [-0.4, 0.6])
K_P, K_D = np.array([16.0, 36.0]), np.array([5.6, 12.0])


# ---------------------------------------------------------------------------------------------------
# The law (1)
# ---------------------------------------------------------------------------------------------------
def test_law_on_a_pendulum_worked_by_hand():
    # m = 2, l = 0.5: M = 0.5; e = 0.5 - 0.3 = 0.2, ed = 0.1 - (-0.2) = 0.3; a = -0.4 + 8 (0.3) + 25 (0.2) = 7
    tau = ct.computed_torque(pendulum(), [0.3], [-0.2], ct.Reference([0.5], [0.1], [-0.4]), 25.0, 8.0)
    assert tau[0] == pytest.approx(0.5 * 7.0 + 2.0 * G * 0.5 * math.cos(0.3), rel=1e-14)


def test_law_gives_the_outer_loop_acceleration_in_pinocchio_forward_dynamics(arm):
    tau = ct.computed_torque(arm["law"], Q, QD, REF, K_P, K_D)
    model, data = arm["pin"]
    qdd = pin.aba(model, data, Q, QD, tau)
    e, ed = REF.q_d - Q, REF.qd_d - QD
    assert np.allclose(qdd, REF.qdd_d + K_D * ed + K_P * e, atol=1e-12)


def test_lagrangian_and_pinocchio_terms_agree(arm):
    for a, b in zip(arm["law"].evaluate(Q, QD), arm["plant"].evaluate(Q, QD)):
        assert np.allclose(a, b, atol=1e-12)


def test_solve_returns_the_asked_quantities(arm):
    sol = ct.solve(arm["law"], Q, QD, REF, [4.0, 6.0], [0.7, 1.0], t=[0.0, 0.5])
    assert np.allclose(sol.K_P, [16.0, 36.0]) and np.allclose(sol.K_D, [5.6, 12.0])
    assert sol.regimes == ("under-damped", "critically damped")
    e, ed = REF.q_d - Q, REF.qd_d - QD
    assert np.allclose(sol.e, e) and np.allclose(sol.ed, ed)
    M, c, g = pin_terms(arm, Q, QD)
    assert np.allclose(sol.tau, M @ (REF.qdd_d + sol.K_D * ed + sol.K_P * e) + c + g, atol=1e-12)
    assert np.allclose(sol.e_t[0], e)
    # joint 2, critically damped: e(t) = e^{-w t} (e0 + (ed0 + w e0) t), w = 6
    assert sol.e_t[1, 1] == pytest.approx(math.exp(-3.0) * (e[1] + (ed[1] + 6.0 * e[1]) * 0.5), rel=1e-12)


# ---------------------------------------------------------------------------------------------------
# Gains (3), (3')
# ---------------------------------------------------------------------------------------------------
def test_gains_from_frequency_and_from_poles():
    K_P, K_D = ct.gains_from_frequency([4.0, 10.0], [0.5, 2.0])
    assert np.allclose(K_P, [16.0, 100.0]) and np.allclose(K_D, [4.0, 40.0])
    w, z = ct.frequency_and_damping(K_P, K_D)
    assert np.allclose(w, [4.0, 10.0]) and np.allclose(z, [0.5, 2.0])
    K_P, K_D = ct.gains_from_poles([-2.0, -3.0], [-5.0, -3.0])
    assert np.allclose(K_P, [10.0, 9.0]) and np.allclose(K_D, [7.0, 6.0])
    assert np.allclose(sorted(np.roots([1.0, K_D[0], K_P[0]]).real), [-5.0, -2.0])
    p = ct.closed_loop_poles(10.0, 2.0)
    assert np.allclose(sorted([p[0].real, p[1].real]), sorted(np.roots([1.0, 40.0, 100.0]).real))


def test_damping_regimes():
    assert [ct.damping_regime(z) for z in (0.0, 0.7, 1.0, 1.0 + 1e-12, 1.3)] == [
        "under-damped", "under-damped", "critically damped", "critically damped", "over-damped"]


# ---------------------------------------------------------------------------------------------------
# The closed form (4) against solve_ivp of the linear loop (2)
# ---------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("omega_n, zeta, t_final", [(3.0, 0.0, 4.0), (3.0, 0.3, 4.0), (3.0, 1.0, 4.0),
                                                    (3.0, 2.5, 4.0), (10.0, 8.0, 5.0)])
def test_closed_form_against_the_linear_ode(omega_n, zeta, t_final):
    e0, ed0 = 0.4, -1.1
    t = np.linspace(0.0, t_final, 81)
    sol = solve_ivp(lambda _t, x: [x[1], -2 * zeta * omega_n * x[1] - omega_n**2 * x[0]], (0.0, t_final), [e0, ed0],
                    method="DOP853", t_eval=t, rtol=1e-12, atol=1e-14, max_step=0.01)
    e, ed = ct.error_response(t, e0, ed0, omega_n, zeta)
    assert np.abs(e - sol.y[0]).max() < 1e-9 and np.abs(ed - sol.y[1]).max() < 1e-8
    K_P, K_D = ct.gains_from_frequency(omega_n, zeta, 1)
    if zeta > 0:
        e_h, ed_h = ct.error_history(t, [e0], [ed0], K_P, K_D)
        assert np.abs(e_h[:, 0] - sol.y[0]).max() < 1e-9


def test_closed_form_is_continuous_at_critical_damping():
    t, e0, ed0, w = np.linspace(0, 3, 31), 0.4, -1.1, 3.0
    critical = np.exp(-w * t) * (e0 + (ed0 + w * e0) * t)
    for zeta in (1 - 1e-6, 1 + 1e-6):
        assert np.abs(ct.error_response(t, e0, ed0, w, zeta)[0] - critical).max() < 1e-5


# ---------------------------------------------------------------------------------------------------
# The independent check: the nonlinear robot (Pinocchio) under the exact law, against (4)
# ---------------------------------------------------------------------------------------------------
def test_nonlinear_2r_under_the_exact_law_follows_the_closed_form(arm):
    K_P, K_D = ct.gains_from_frequency([4.0, 6.0], [0.4, 1.6])  # under- and over-damped joints
    ref = cs.SinusoidReference([0.2, 0.5], [0.3, 0.2], [1.5, 2.0])
    check = cs.exact_law_check(arm["plant"], arm["law"], ref, K_P, K_D, [0.0, 0.0], [0.3, -0.2], 4.0)
    assert check.max_difference < 1e-6 and check.max_rate_difference < 1e-5
    assert np.abs(check.e_simulated[0]).max() > 0.1  # a real transient, not a trivial zero
    # the run's own error against (4) written out for joint 1 (under-damped, w = 4, zeta = 0.4)
    t, e0, ed0 = check.t, check.e_simulated[0, 0], check.run.ed[0, 0]
    s, wd = 1.6, 4.0 * math.sqrt(1 - 0.16)
    by_hand = np.exp(-s * t) * (e0 * np.cos(wd * t) + (ed0 + s * e0) * np.sin(wd * t) / wd)
    assert np.abs(check.e_simulated[:, 0] - by_hand).max() < 1e-6


def test_nonlinear_spatial_3r_under_the_exact_law_follows_the_closed_form():
    model, builder, m = spatial_3r()
    masses = {"m1": 3.0, "m2": 2.0, "m3": 1.0, "g0": G}
    law = ct.ModelTerms.of(model, {s: masses[s.name] for s in model.params})
    plant = cs.pinocchio_terms(builder, {s: masses[s.name] for s in m}, (0.0, 0.0, -G))
    K_P, K_D = ct.gains_from_frequency([4.0, 6.0, 5.0], [0.5, 1.0, 1.8])
    ref = cs.SinusoidReference([0.2, 0.5, -0.3], [0.3, 0.2, 0.4], [1.5, 2.0, 1.0])
    check = cs.exact_law_check(plant, law, ref, K_P, K_D, [0.0, 0.0, 0.1], [0.0, 0.0, 0.0], 3.0)
    assert check.max_difference < 1e-6


# ---------------------------------------------------------------------------------------------------
# A model error
# ---------------------------------------------------------------------------------------------------
def test_steady_error_of_a_mass_error_against_the_robot_at_rest(arm):
    estimate = ct.ModelTerms.of(two_link.model(), cs.perturbed_values(arm["values"], {"m2": 20}))
    q_d, (K_P, K_D) = np.array([0.4, 0.3]), ct.gains_from_frequency([4.0, 6.0], [0.7, 1.0])
    check = cs.steady_error_check(arm["plant"], estimate, q_d, K_P, K_D)
    assert np.abs(check.e_ss).max() > 1e-3           # the mass error leaves a real offset
    assert check.max_difference < 1e-6               # the simulation ends where (6) says
    # at q_ss = q_d - e_ss the law's torque holds the TRUE robot at rest: Pinocchio's ABA gives qdd = 0
    q_ss = q_d - check.e_ss
    tau = ct.computed_torque(estimate, q_ss, [0.0, 0.0], ct.Reference(q_d, [0, 0], [0, 0]), K_P, K_D)
    model, data = arm["pin"]
    assert np.abs(pin.aba(model, data, q_ss, np.zeros(2), tau)).max() < 1e-9


def test_an_inertia_error_alone_leaves_no_steady_error(arm):
    estimate = ct.ModelTerms.of(two_link.model(), cs.perturbed_values(arm["values"], {"I_2z": 50}))
    e_ss = cs.steady_error(arm["plant"], estimate, [0.4, 0.3], [16.0, 36.0])
    assert np.abs(e_ss).max() < 1e-12


def test_tracking_with_a_mass_error_stays_bounded_but_does_not_vanish(arm):
    estimate = ct.ModelTerms.of(two_link.model(), cs.perturbed_values(arm["values"], {"m2": -30}))
    K_P, K_D = ct.gains_from_frequency([5.0, 5.0], [1.0, 1.0])
    ref = cs.SinusoidReference([0.2, 0.5], [0.3, 0.2], [1.5, 2.0])
    wrong = cs.simulate(arm["plant"], estimate, ref, K_P, K_D, [0.2, 0.5], [0.45, 0.4], 6.0, rtol=1e-8, atol=1e-10)
    exact = cs.simulate(arm["plant"], arm["law"], ref, K_P, K_D, [0.2, 0.5], [0.45, 0.4], 6.0, rtol=1e-8, atol=1e-10)
    assert np.abs(exact.e).max() < 1e-7              # on the reference from t = 0: stays on it
    tail = wrong.tail_max_error(0.3)
    assert 1e-3 < tail.max() < 0.5
    assert np.allclose(tail, np.abs(wrong.e[wrong.t >= 0.7 * 6.0 - 1e-12]).max(axis=0))
    # the run's torque is the law of the estimate: Pinocchio's ABA of it gives back the run's acceleration
    model, data = arm["pin"]
    k = 100
    qdd = pin.aba(model, data, wrong.q[k], wrong.qd[k], wrong.tau[k])
    qdd_fd = (wrong.qd[k + 1] - wrong.qd[k - 1]) / (wrong.t[k + 1] - wrong.t[k - 1])
    assert np.allclose(qdd, qdd_fd, atol=2e-3)


def test_perturbed_values():
    m2 = sp.Symbol("m2")
    assert cs.perturbed_values({m2: 2.0, "m1": 1.0}, {"m2": -10, "m1": 50}) == {m2: 1.8, "m1": 1.5}


# ---------------------------------------------------------------------------------------------------
# Mistakes, each recomputed from its formula
# ---------------------------------------------------------------------------------------------------
def test_mistaken_laws_from_their_formulas(arm):
    M, c, g = pin_terms(arm, Q, QD)
    e, ed = REF.q_d - Q, REF.qd_d - QD
    a = REF.qdd_d + K_D * ed + K_P * e
    right = ct.computed_torque(arm["law"], Q, QD, REF, K_P, K_D)
    cases = {ct.mistake_without_c: M @ a + g, ct.mistake_without_g: M @ a + c, ct.mistake_without_M: a + c + g,
             ct.mistake_error_sign: M @ (REF.qdd_d + K_D * (QD - REF.qd_d) + K_P * (Q - REF.q_d)) + c + g}
    for mistake, expected in cases.items():
        wrong = mistake(arm["law"], Q, QD, REF, K_P, K_D)
        assert np.allclose(wrong, expected, atol=1e-12), mistake.__name__
        assert np.abs(wrong - right).max() > 1e-2, mistake.__name__


def test_mistaken_gains_from_their_formulas():
    w, z = np.array([4.0, 10.0]), np.array([0.5, 2.0])
    K_P, K_D = ct.mistake_K_D_without_zeta(w, z)
    assert np.allclose(K_P, w**2) and np.allclose(K_D, 2 * w)
    K_P, K_D = ct.mistake_K_P_not_squared(w, z)
    assert np.allclose(K_P, w) and np.allclose(K_D, 2 * z * w)
    K_P, K_D = ct.mistake_poles_sign(-2.0, -5.0)
    assert np.allclose(K_P, 10.0) and np.allclose(K_D, -7.0)


def test_mistaken_exponent_sign_from_its_formula():
    t, e0, ed0, w = np.linspace(0, 2, 21), 0.4, -1.1, 3.0
    s, k = 0.3 * w, ed0 + 0.3 * w * e0
    wd = w * math.sqrt(1 - 0.09)
    assert np.allclose(ct.mistake_exponent_sign(t, e0, ed0, w, 0.3),
                       np.exp(s * t) * (e0 * np.cos(wd * t) + k * np.sin(wd * t) / wd), rtol=1e-12)
    assert np.allclose(ct.mistake_exponent_sign(t, e0, ed0, w, 1.0), np.exp(w * t) * (e0 + (ed0 + w * e0) * t), rtol=1e-12)
    s, mu = 2.0 * w, w * math.sqrt(3.0)
    assert np.allclose(ct.mistake_exponent_sign(t, e0, ed0, w, 2.0),
                       np.exp(s * t) * (e0 * np.cosh(mu * t) + (ed0 + s * e0) * np.sinh(mu * t) / mu), rtol=1e-12)


# ---------------------------------------------------------------------------------------------------
# Bad input
# ---------------------------------------------------------------------------------------------------
def test_bad_input_names_the_input(arm):
    law, plant, ref = arm["law"], arm["plant"], cs.SinusoidReference([0.2, 0.5])
    bad = [
        ("omega_n", lambda: ct.gains_from_frequency([4.0, 0.0], 0.5)),
        ("zeta", lambda: ct.gains_from_frequency(4.0, -0.1)),
        ("s_1", lambda: ct.gains_from_poles(1.0, -2.0)),
        ("s_2", lambda: ct.gains_from_poles(-1.0, 0.0)),
        ("t", lambda: ct.error_response([-1.0, 0.0], 0.1, 0.0, 2.0, 0.5)),
        ("e_0", lambda: ct.error_response([0.0], math.nan, 0.0, 2.0, 0.5)),
        ("q", lambda: ct.computed_torque(law, [math.nan, 0.0], QD, REF, K_P, K_D)),
        ("qd_d", lambda: ct.Reference([0.0, 0.0], [0.0], [0.0, 0.0])),
        ("reference", lambda: ct.computed_torque(law, Q, QD, ct.Reference([0.0] * 3, [0.0] * 3, [0.0] * 3), K_P, K_D)),
        ("K_P", lambda: ct.computed_torque(law, Q, QD, REF, [16.0, -1.0], K_D)),
        ("K_D", lambda: ct.computed_torque(law, Q, QD, REF, K_P, [1.0, 2.0, 3.0])),
        ("zeta", lambda: ct.solve(law, Q, QD, REF, 4.0, 0.0)),
        ("M", lambda: ct.ModelTerms(None, law.c, law.g, 2)),
        ("M(q)", lambda: ct.ModelTerms(lambda q: -np.eye(2), law.c, law.g, 2).evaluate(Q, QD)),
        ("omega", lambda: cs.SinusoidReference([0.0], 0.1, -1.0)),
        ("t_final", lambda: cs.simulate(plant, law, ref, K_P, K_D, Q, QD, 0.0)),
        ("q0", lambda: cs.simulate(plant, law, ref, K_P, K_D, [0.0], QD, 1.0)),
        ("percent", lambda: cs.perturbed_values(arm["values"], {"m9": 10})),
        ("percent[m2]", lambda: cs.perturbed_values(arm["values"], {"m2": -100})),
        ("gravity", lambda: cs.pinocchio_terms(None, {}, (0.0, 1.0))),
    ]
    for name, call in bad:
        with pytest.raises(ValueError, match="^" + name.replace("(", r"\(").replace(")", r"\)").replace("[", r"\[")):
            call()


# ---------------------------------------------------------------------------------------------------
# Speed: one variant's solve and verification
# ---------------------------------------------------------------------------------------------------
def test_one_solve_and_its_verification_is_fast(arm):
    start = time.perf_counter()
    K_P, K_D = ct.gains_from_frequency([4.0, 6.0], [0.7, 1.3])
    ct.solve(arm["law"], Q, QD, REF, [4.0, 6.0], [0.7, 1.3], t=[0.5, 1.0])
    ref = cs.SinusoidReference([0.2, 0.5], [0.3, 0.2], [1.5, 2.0])
    exact = cs.exact_law_check(arm["plant"], arm["law"], ref, K_P, K_D, [0.0, 0.0], [0.0, 0.0], 3.0)
    estimate = ct.ModelTerms.of(two_link.model(), cs.perturbed_values(arm["values"], {"m2": 20}))
    steady = cs.steady_error_check(arm["plant"], estimate, [0.4, 0.3], K_P, K_D)
    elapsed = time.perf_counter() - start
    print(f"solve + exact check + steady-error check: {elapsed:.3f} s")
    assert exact.max_difference < 1e-6 and steady.max_difference < 1e-6
    assert elapsed < 2.0
