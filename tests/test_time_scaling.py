"""control.time_scaling: the scaled torque a(s)/T^2 + g(s), the minimum duration T* and its neighbours,
against closed forms worked by hand (a mass lifted along gravity) and Pinocchio's RNEA (a planar 2R)."""
import math

import numpy as np
import pinocchio as pin
import pytest
import sympy as sp

from helpers.control import time_scaling as ts
from helpers.exercises import fault as F
from helpers.robots.lagrange import RobotModel
from helpers.robots.pinocchio_model import PinocchioBuilder

m, g0 = sp.symbols("m g0", positive=True)
q1, qd1 = sp.symbols("q1 qd1", real=True)
MASS, G0, DELTA, TAU_MAX = 2.0, 9.81, 0.8, 40.0


def lifted_mass() -> RobotModel:
    """One prismatic joint lifting a mass m straight up: tau = m qdd + m g0 (typed by hand)."""
    return RobotModel((q1,), (qd1,), sp.Matrix([[m]]), sp.Matrix([0]), sp.Matrix([m * g0]), sp.Matrix([[0]]), (m, g0))


def lifted(law: str):
    return ts.Dynamics.of(lifted_mass(), {m: MASS, g0: G0}), ts.RestToRest((0.1,), (0.1 + DELTA,), law)


def test_timing_laws_are_rest_to_rest_and_their_derivatives_match_finite_differences():
    for law in ts.LAWS:
        p, dp, ddp = ts.timing_law(law)
        assert (p(0.0), p(1.0), dp(0.0), dp(1.0)) == pytest.approx((0.0, 1.0, 0.0, 0.0), abs=1e-15)
        path = ts.RestToRest((0.2, -0.3), (1.0, 0.5), law)
        s, h = np.linspace(0.05, 0.95, 7), 1e-5
        q, dq, ddq = path.derivatives(s)
        qp, qm = path.derivatives(s + h)[0], path.derivatives(s - h)[0]
        assert np.allclose(dq, (qp - qm) / (2 * h), atol=1e-8)
        assert np.allclose(ddq, (qp - 2 * q + qm) / h**2, atol=1e-4)
    assert ts.timing_law("quintic")[2](0.0) == 0.0 and ts.timing_law("cubic")[2](0.0) == 6.0


def test_a_lifted_mass_has_the_hand_worked_minimum_duration():
    # cubic: a(s) = 6 m D (1 - 2 s), largest at s = 0 where it adds to gravity: T*^2 = 6 m D / (tau_max - m g0)
    dyn, path = lifted("cubic")
    sc = ts.minimum_duration(dyn, path, [TAU_MAX])
    expected = math.sqrt(6 * MASS * DELTA / (TAU_MAX - MASS * G0))
    assert sc.T_star == pytest.approx(expected, rel=1e-12)
    assert (sc.joint, sc.s_star, sc.t_star) == (0, 0.0, 0.0)
    assert sc.tau_star[0] == pytest.approx(TAU_MAX, rel=1e-12)
    # quintic: p'' = 60 s - 180 s^2 + 120 s^3 peaks at s1 = (3 - sqrt 3)/6 with 10/sqrt 3
    dyn, path = lifted("quintic")
    sc = ts.minimum_duration(dyn, path, [TAU_MAX])
    s1 = (3 - math.sqrt(3)) / 6
    expected = math.sqrt(10 / math.sqrt(3) * MASS * DELTA / (TAU_MAX - MASS * G0))
    assert sc.T_star == pytest.approx(expected, rel=1e-10)
    assert sc.s_star == pytest.approx(s1, abs=1e-6) and sc.t_star == pytest.approx(s1 * expected, rel=1e-6)


def test_the_neighbouring_rules_of_the_typical_mistakes_on_the_lifted_mass():
    dyn, path = lifted("cubic")
    a0 = 6 * MASS * DELTA  # the largest |a(s)|, at s = 0 (and s = 1 with the other sign)
    assert ts.duration_without_gravity(dyn, path, [TAU_MAX])[0] == pytest.approx(math.sqrt(a0 / TAU_MAX), rel=1e-12)
    assert ts.duration_linear_in_T(dyn, path, [TAU_MAX])[0] == pytest.approx(a0 / (TAU_MAX - MASS * G0), rel=1e-12)
    assert ts.duration_scaling_all(dyn, path, [TAU_MAX])[0] == pytest.approx(math.sqrt((a0 + MASS * G0) / TAU_MAX), rel=1e-12)
    for T in (0.7, 1.0, 2.5):   # the nominal torques of duration T, peak a0/T^2 + m g0 at s = 0, scaled as a whole
        T_prime, joint, s = ts.duration_scaling_nominal(dyn, path, [TAU_MAX], T)
        assert T_prime == pytest.approx(math.sqrt((a0 + MASS * G0 * T ** 2) / TAU_MAX), rel=1e-12)
        assert (joint, s) == (0, 0.0)


def _two_r():
    S = F.structure("RR")
    values = dict(zip(S.params, (3.0, 1.5, 0.8, 0.6, 0.35, 0.3, 0.16, 0.045)))
    model = PinocchioBuilder(S.table, list(S.links), S.params).model(values)
    model.gravity = pin.Motion(np.array([0.0, -9.81, 0.0]), np.zeros(3))
    dyn = ts.Dynamics.of(F.model("RR", "-y0"), {**values, F.G0: 9.81})
    return dyn, model, model.createData()


def test_the_scaled_torque_is_the_inverse_dynamics_of_the_scaled_trajectory():
    """tau(s; T) = a(s)/T^2 + g(s) against RNEA at (q(s), q'(s)/T, q''(s)/T^2), for several T."""
    dyn, model, data = _two_r()
    path = ts.RestToRest((0.3, -1.0), (1.4, 0.2), "quintic")
    s = np.linspace(0.0, 1.0, 41)
    a, g = ts.torque_terms(dyn, path, s)
    q, dq, ddq = path.derivatives(s)
    for T in (0.5, 1.3, 4.0):
        ref = np.array([pin.rnea(model, data, x, v / T, w / T**2) for x, v, w in zip(q, dq, ddq)])
        assert np.abs(ts.scaled_torque(a, g, T) - ref).max() < 1e-10


def test_every_bound_holds_exactly_from_T_star_on():
    dyn, model, data = _two_r()
    path = ts.RestToRest((0.3, -1.0), (1.4, 0.2), "cubic")
    tau_max = (60.0, 15.0)
    sc = ts.minimum_duration(dyn, path, tau_max)
    s = np.linspace(0.0, 1.0, 3001)
    a, g = ts.torque_terms(dyn, path, s)
    for k in (1.0, 1.05, 2.0, 8.0):
        assert (np.abs(ts.scaled_torque(a, g, k * sc.T_star)) <= np.array(tau_max) * (1 + 1e-9)).all()
    assert (np.abs(ts.scaled_torque(a, g, 0.999 * sc.T_star)) > np.array(tau_max)).any()
    assert abs(sc.tau_star[sc.joint]) == pytest.approx(tau_max[sc.joint], rel=1e-9)
    assert sc.T_star == max(sc.T_joint)


def test_local_maxima_count_both_ends_and_sort_largest_first():
    assert list(ts.local_maxima([3.0, 1.0, 2.0, 5.0, 0.0])) == [3, 0]
    assert list(ts.local_maxima([0.0, 1.0, 0.5, 0.7])) == [1, 3]


def test_bad_input_raises_a_value_error_naming_it():
    dyn, path = lifted("cubic")
    with pytest.raises(ValueError, match="law"):
        ts.RestToRest((0.0,), (1.0,), "linear")
    with pytest.raises(ValueError, match="q_end"):
        ts.RestToRest((0.0, 1.0), (1.0,))
    with pytest.raises(ValueError, match="q_start"):
        ts.RestToRest((float("nan"),), (1.0,))
    with pytest.raises(ValueError, match="q_end must differ"):
        ts.RestToRest((1.0,), (1.0,))
    with pytest.raises(ValueError, match="tau_max"):
        ts.minimum_duration(dyn, path, [-5.0])
    with pytest.raises(ValueError, match="tau_max: gravity alone reaches the bound of joint 1"):
        ts.minimum_duration(dyn, path, [MASS * G0])
    with pytest.raises(ValueError, match="^T must be > 0"):
        ts.scaled_torque([1.0], [0.0], 0.0)
    with pytest.raises(ValueError, match="^s must lie in"):
        path.derivatives([1.5])
    with pytest.raises(ValueError, match="grid"):
        ts.minimum_duration(dyn, path, [TAU_MAX], grid=2)
