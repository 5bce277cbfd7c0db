"""Bad input to the robot and control library is a ValueError that names the input, never a silent NaN.

Every case below gives one public function of helpers.robots or helpers.control one bad value (NaN,
an infinity, a negative or zero where a positive number is needed, a wrong shape, an impossible
inertia) and expects a ValueError whose message contains the input's name. The good-input cases at
the end check that what the book relies on is still accepted (symbolic data, point masses, rods).
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pytest
import sympy as sp

from helpers.control import elastic_sim, fault_sim, pointing, pointing_sim, residual
from helpers.control.joint_range import JointRanges
from helpers.robots import catalog, checks, dh, elastic, lagrange, parametrization, pinocchio_model, planar
from helpers.robots.moving_frames import LinkInertia
from helpers.robots.pr_robot import PARAMS, Q, pr_model

NAN, INF = math.nan, math.inf
m, I_sym = sp.symbols("m I", positive=True)


# ------------------------------------------------------------------------------------------------
# Objects the cases call into (built once, on first use)
# ------------------------------------------------------------------------------------------------
@lru_cache(maxsize=None)
def arm():
    return planar.planar_arm(4)


@lru_cache(maxsize=None)
def task():
    return pointing.PointingTask(arm())


RANGES = JointRanges((-1.0,) * 4, (1.0,) * 4)
Q0 = np.array([0.0, np.pi / 2, 0.0, -np.pi / 4])
P_T = np.array([0.0, 2.5])
PR_VALUES = dict(zip(PARAMS, (5.0, 3.0, 0.5, 0.25, 9.81)))
EL_VALUES = dict(l1=0.5, l2=0.4, d1=0.25, d2=0.2, m1=2.0, m2=1.5, I1=0.04, I2=0.02, k1=50.0, k2=30.0, B_m1=0.2, B_m2=0.1)
CONTROL = dict(q_d=(0.4, 0.8), Kp=(200.0, 100.0), Kd=(40.0, 20.0))


@lru_cache(maxsize=None)
def elastic_simulator():
    return elastic_sim.ElasticSimulator(elastic.planar_2r_elastic())


@lru_cache(maxsize=None)
def closed_loop():
    return elastic_simulator().closed_loop(EL_VALUES, 20.0, 5.0, [0.5, -0.5])


@lru_cache(maxsize=None)
def pr_parametrization():
    return parametrization.minimal_parametrization(pr_model().M, Q)


@lru_cache(maxsize=None)
def momentum_residual():
    r = residual.MomentumResidual(pr_model(), 10.0, PR_VALUES)
    r.start([0.0, 0.0], [0.0, 0.0], [0.0, 0.0])
    return r


@lru_cache(maxsize=None)
def pinocchio_2r():
    robot = catalog.planar_2r()
    return robot, pinocchio_model.PinocchioBuilder(robot.table, robot.links, robot.params)


def two_r_values(**change):
    robot, _ = pinocchio_2r()
    values = dict(zip(robot.params, (1.0, 0.8, 0.5, 0.4, 0.25, 0.2, 0.01, 0.02, 0.01, 0.02)))
    by_name = {str(p): p for p in robot.params}
    values.update({by_name[k]: v for k, v in change.items()})
    return values


def qd_feedback(**change):
    args = dict(q=Q0, p_t=P_T, pd_t=[-1.0, -1.0], k=1.0, beta=20.0)
    args.update(change)
    e_r = args.pop("e_r", None)
    return pointing.qd_feedback(task(), RANGES, args["q"], args["p_t"], args["pd_t"], args["k"], args["beta"], e_r=e_r)


def simulate_pointing(**change):
    target, velocity = pointing_sim.linear_target(P_T, [-1.0, -1.0])
    args = dict(k=1.0, beta=20.0, t_final=0.1, n_samples=5)
    args.update(change)
    return pointing_sim.simulate_pointing(task(), RANGES, Q0, target, velocity, **args)


def fault(**change):
    return fault_sim.Fault(**{**dict(shape="step", size=2.0, onset=0.0, joint=0), **change})


def fault_run(**change):
    args = dict(t_final=0.01, rate=1000.0)
    args.update(change)
    return fault_sim.simulate(pr_model(), PR_VALUES, fault_sim.PDGravity(**CONTROL), fault(), [0.0, 0.0], [0.0, 0.0], **args)


# ------------------------------------------------------------------------------------------------
# The cases: (call with the bad value, the bad values, the name the message must contain)
# ------------------------------------------------------------------------------------------------
SCALAR = (NAN, INF, -INF)  # never acceptable for a number
POSITIVE = SCALAR + (0.0, -1.0)  # a number that must be > 0
NONNEGATIVE = SCALAR + (-1.0,)  # a number that must be >= 0
COUNT = (0, -1, 2.5, NAN)  # a number of things


def vectors(n):
    """NaN, an infinity and a wrong length, for a vector of n entries."""
    return ([NAN] + [0.1] * (n - 1), [0.1] * (n - 1) + [INF], [0.1] * (n + 1))


CASES = [
    # helpers.robots: the link data of the moving-frames recursion
    ("LinkInertia m", lambda v: LinkInertia(v, sp.zeros(3, 1), sp.eye(3)), NONNEGATIVE + (sp.Symbol("m", negative=True),), "m"),
    ("LinkInertia r_c", lambda v: LinkInertia(m, v, sp.eye(3)),
     (sp.Matrix([0, 0]), sp.Matrix([NAN, 0, 0]), sp.Matrix([0, sp.oo, 0])), "r_c"),
    ("LinkInertia I_c", lambda v: LinkInertia(m, sp.zeros(3, 1), v),
     (sp.diag(1, 1, -1),                                      # a negative principal moment
      sp.Matrix([[1, 2, 0], [2, 1, 0], [0, 0, 1]]),           # symmetric, diagonal > 0, yet indefinite
      sp.Matrix([[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]),         # not symmetric
      sp.diag(1, NAN, 1), sp.eye(2),
      sp.diag(I_sym, sp.Symbol("J", negative=True), I_sym)),   # a moment known to be negative
     "I_c"),
    ("DHRow a", lambda v: dh.DHRow(0, v, 0, sp.Symbol("q1")), (sp.nan, sp.oo, NAN, INF), "a"),
    ("DHRow alpha", lambda v: dh.DHRow(v, 1, 0, sp.Symbol("q1")), (sp.zoo, NAN), "alpha"),
    ("joint_symbols n", dh.joint_symbols, COUNT, "n"),
    ("diagonal_symbols n", lambda v: elastic.diagonal_symbols("k", v), COUNT, "n"),
    ("potential_energy_dh g0", lambda v: lagrange.potential_energy_dh(catalog.planar_2r().table, catalog.planar_2r().links, v),
     (sp.Matrix([0, -9.81]), sp.Matrix([0, NAN, 0])), "g0"),
    # helpers.robots: numeric models
    ("RobotModel.M_num q", lambda v: pr_model().M_num(v, PR_VALUES), vectors(2), "q"),
    ("RobotModel.M_num values", lambda v: pr_model().M_num([0.1, 0.2], {**PR_VALUES, PARAMS[0]: v}), SCALAR, "values"),
    ("RobotModel.c_num qd", lambda v: pr_model().c_num([0.1, 0.2], v, PR_VALUES), vectors(2), "qd"),
    ("RobotModel.forward_dynamics u", lambda v: pr_model().forward_dynamics([0.1, 0.2], [0, 0], v, PR_VALUES), vectors(2), "u"),
    ("RobotModel.M_function values", lambda v: pr_model().M_function([v, 3.0, 0.5, 0.25, 9.81], prefer="math"), SCALAR, "values"),
    ("LinearParametrization.Y_num qdd", lambda v: pr_parametrization().Y_num([0.1, 0.2], v), vectors(2), "qdd"),
    ("LinearParametrization.rho_num", lambda v: pr_parametrization().rho_num({**PR_VALUES, PARAMS[0]: v}), SCALAR, "m1"),
    ("PlanarArm n", lambda v: planar.PlanarArm(v), COUNT, "n"),
    ("PlanarArm lengths", lambda v: planar.PlanarArm(2, (1.0, v)), POSITIVE, "lengths"),
    ("PlanarArm.p q", lambda v: arm().p(v), vectors(4), "q"),
    ("PlanarArm.J_p q", lambda v: arm().J_p(v), vectors(4), "q"),
    ("PinocchioBuilder values", lambda v: pinocchio_2r()[1].model(two_r_values(m2=v)), SCALAR, "m2"),
    ("PinocchioBuilder mass", lambda v: pinocchio_2r()[1].model(two_r_values(m2=v)), (-1.0, -1e-9), "mass of link 2"),
    ("PinocchioBuilder inertia", lambda v: pinocchio_2r()[1].model(two_r_values(I_1z=v)), (-0.5,), "I_c of link 1"),
    ("crba_M q", lambda v: pinocchio_model.crba_M(pinocchio_2r()[1].model(two_r_values()), v), vectors(2), "q"),
    # helpers.control: the pointing task
    ("wrap_angle x", pointing.wrap_angle, SCALAR + ([0.0, NAN],), "x"),
    ("PointingTask p_t", lambda v: task().J_r(Q0, v), vectors(2), "p_t"),
    ("PointingTask q", lambda v: task().alpha_d(v, P_T), vectors(4), "q"),
    ("row_pinv J_r", lambda v: pointing.row_pinv(v), ([NAN, 1.0], [INF, 0.0]), "J_r"),
    ("row_pinv damping", lambda v: pointing.row_pinv([1.0, 0.0], damping=v), NONNEGATIVE, "damping"),
    ("null_space_projector J_r_pinv", lambda v: pointing.null_space_projector(np.array([1.0, 0.0]), v), vectors(2), "J_r_pinv"),
    ("qd_feedback k", lambda v: qd_feedback(k=v), NONNEGATIVE, "k"),
    ("qd_feedback beta", lambda v: qd_feedback(beta=v), NONNEGATIVE, "beta"),
    ("qd_feedback pd_t", lambda v: qd_feedback(pd_t=v), vectors(2), "pd_t"),
    ("qd_feedback e_r", lambda v: qd_feedback(e_r=v), SCALAR, "e_r"),
    ("qd_projected_gradient beta", lambda v: pointing.qd_projected_gradient(task(), RANGES, Q0, P_T, [-1, -1], v), NONNEGATIVE, "beta"),
    ("nominal_target d", lambda v: pointing.nominal_target(arm(), Q0, v), POSITIVE, "d"),
    ("JointRanges q_min", lambda v: JointRanges((v, -1.0), (1.0, 1.0)), SCALAR, "q_min"),
    ("JointRanges.H q", lambda v: RANGES.H(v), vectors(4), "q"),
    ("JointRanges.grad_H q", lambda v: RANGES.grad_H(v), vectors(4), "q"),
    ("linear_target p_t0", lambda v: pointing_sim.linear_target(v, [0.0, 0.0]), vectors(2), "p_t0"),
    ("simulate_pointing t_final", lambda v: simulate_pointing(t_final=v), POSITIVE, "t_final"),
    ("simulate_pointing k", lambda v: simulate_pointing(k=v), NONNEGATIVE, "k"),
    ("simulate_pointing n_samples", lambda v: simulate_pointing(n_samples=v), COUNT + (1,), "n_samples"),
    # helpers.control: the elastic-joint simulation
    ("ElasticSimulator K_P", lambda v: elastic_simulator().closed_loop(EL_VALUES, v, 5.0, [0, 0]),
     POSITIVE + ([20.0, 20.0, 20.0],), "K_P"),
    ("ElasticSimulator K_D", lambda v: elastic_simulator().closed_loop(EL_VALUES, 20.0, v, [0, 0]), POSITIVE, "K_D"),
    ("ElasticSimulator theta_d", lambda v: elastic_simulator().closed_loop(EL_VALUES, 20.0, 5.0, v), vectors(2), "theta_d"),
    ("ElasticSimulator parameter", lambda v: elastic_simulator().closed_loop({**EL_VALUES, "m1": v}, 20.0, 5.0, [0, 0]),
     SCALAR, "m1"),
    ("ElasticSimulator stiffness", lambda v: elastic_simulator().closed_loop({**EL_VALUES, "k2": v}, 20.0, 5.0, [0, 0]),
     (0.0, -1.0), "K"),
    ("elastic simulate t_final", lambda v: elastic_sim.simulate(closed_loop(), np.zeros(8), v), POSITIVE, "t_final"),
    ("elastic simulate x0", lambda v: elastic_sim.simulate(closed_loop(), v, 0.1), vectors(8), "x0"),
    ("elastic simulate n_points", lambda v: elastic_sim.simulate(closed_loop(), np.zeros(8), 0.1, n_points=v), COUNT, "n_points"),
    ("elastic simulate_lsoda t_final", lambda v: elastic_sim.simulate_lsoda(closed_loop(), np.zeros(8), v), POSITIVE, "t_final"),
    ("settling_time band", lambda v: elastic_sim.settling_time([0, 1], [1, 0], v), POSITIVE, "band"),
    ("settling_time error", lambda v: elastic_sim.settling_time([0, 1], v, 0.1), vectors(2), "error"),
    ("gravity_compensated_reference q_d",
     lambda v: elastic_sim.gravity_compensated_reference(elastic_simulator(), EL_VALUES, v), vectors(2), "q_d"),
    # helpers.control: the momentum residual
    ("gain_matrix K", lambda v: residual.gain_matrix(v, 2), POSITIVE + (np.ones((3, 3)), [[1.0, 2.0], [2.0, 1.0]]), "K"),
    ("MomentumResidual.step dt", lambda v: momentum_residual().step([0, 0], [0, 0], [0, 0], v), POSITIVE, "dt"),
    ("MomentumResidual.step u", lambda v: momentum_residual().step([0, 0], [0, 0], v, 1e-3), vectors(2), "u"),
    ("MomentumResidual.step q", lambda v: momentum_residual().step(v, [0, 0], [0, 0], 1e-3), vectors(2), "q"),
    ("residual_from_momentum t", lambda v: residual.residual_from_momentum([0.0, v], np.zeros((2, 2)), np.zeros((2, 2)), 1.0),
     SCALAR, "t"),
    ("residual_scalar_gain k", lambda v: residual.residual_scalar_gain([0.0, 1e-3], np.zeros((2, 2)), np.zeros((2, 2)), v),
     POSITIVE, "k"),
    ("MomentumTerms.along u", lambda v: residual.MomentumTerms(pr_model(), PR_VALUES).along([[0, 0]], [[0, 0]], [v]),
     vectors(2)[:2], "u"),
    # helpers.control: the fault simulation
    ("Fault size", lambda v: fault(size=v), SCALAR, "size"),
    ("Fault onset", lambda v: fault(onset=v), NONNEGATIVE, "onset"),
    ("Fault rise", lambda v: fault(shape="ramp", rise=v), POSITIVE, "rise"),
    ("Fault frequency", lambda v: fault(shape="sinusoid", frequency=v), POSITIVE, "frequency"),
    ("Fault joint", lambda v: fault(joint=v), (-1, 0.5, NAN), "joint"),
    ("Fault.value t", lambda v: fault().value(v), SCALAR + ([0.0, NAN],), "t"),
    ("PDGravity Kp", lambda v: fault_sim.PDGravity(**{**CONTROL, "Kp": v}), POSITIVE + ((1.0, 2.0, 3.0),), "Kp"),
    ("PDGravity Kd", lambda v: fault_sim.PDGravity(**{**CONTROL, "Kd": v}), POSITIVE, "Kd"),
    ("PDGravity q_d", lambda v: fault_sim.PDGravity(**{**CONTROL, "q_d": v}), vectors(2)[:2], "q_d"),
    ("fault simulate t_final", lambda v: fault_run(t_final=v), POSITIVE, "t_final"),
    ("fault simulate rate", lambda v: fault_run(rate=v), POSITIVE, "rate"),
    ("fault simulate q_d length", lambda v: fault_sim.simulate(pr_model(), PR_VALUES, fault_sim.PDGravity(v, (1, 1, 1), (1, 1, 1)),
                                                              fault(), [0, 0], [0, 0], 0.01), ((0.0, 0.0, 0.0),), "q_d"),
    ("command_along q", lambda v: fault_sim.command_along(pr_model(), PR_VALUES, fault_sim.PDGravity(**CONTROL), [v], [[0, 0]]),
     vectors(2)[:2], "q"),
]


def _params():
    for label, call, bad_values, name in CASES:
        for k, bad in enumerate(bad_values):
            yield pytest.param(call, bad, name, id=f"{label}-{k}:{_short(bad)}")


def _short(v) -> str:
    text = str(v).replace("\n", " ")
    return text if len(text) < 24 else text[:21] + "..."


@pytest.mark.parametrize("call, bad, name", list(_params()))
def test_bad_input_is_a_value_error_that_names_it(call, bad, name):
    with pytest.raises(ValueError) as info:
        call(bad)
    assert name in str(info.value), f"the message does not name {name!r}: {info.value}"


def test_every_case_has_its_name_and_values():
    labels = [c[0] for c in CASES]
    assert len(labels) == len(set(labels))
    assert all(c[2] and len(c[2]) >= 1 for c in CASES)


# ------------------------------------------------------------------------------------------------
# What must stay accepted
# ------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("I_c", [
    sp.zeros(3, 3),                                   # a point mass
    sp.diag(0, I_sym, I_sym),                         # a thin rod along x
    sp.diag(0, 0, I_sym),                             # the planar models of the book
    sp.diag(0.1, 0.2, 0.25),                          # numbers, positive definite
    sp.Matrix([[2, 1, 0], [1, 2, 0], [0, 0, 1]]),     # a full tensor, positive definite
    sp.Matrix(3, 3, lambda i, k: sp.Symbol(f"I{min(i, k)}{max(i, k)}", real=True)),  # generic symbols
])
def test_physical_or_symbolic_link_data_is_accepted(I_c):
    link = LinkInertia(m, sp.Matrix([sp.Symbol("x", real=True), 0, 0]), I_c)
    assert link.I_c == I_c


def test_a_plain_real_symbol_mass_is_accepted():
    LinkInertia(sp.Symbol("m", real=True), sp.zeros(3, 1), sp.eye(3))
    LinkInertia(2.5, sp.zeros(3, 1), sp.eye(3))


def test_the_checks_return_the_value_they_accept():
    assert checks.finite_number(np.float64(2.5), "x") == 2.5
    assert checks.positive(3, "x") == 3.0
    assert checks.count(4.0, "n") == 4
    np.testing.assert_array_equal(checks.finite_vector([[1, 2]], 2, "v"), [1.0, 2.0])
    np.testing.assert_array_equal(checks.positive_vector(2.0, 3, "K"), [2.0, 2.0, 2.0])
    assert checks.parameter_values(("a", "b"), {"a": 1, "b": 2}) == [1.0, 2.0]


def test_a_number_that_is_not_a_number_is_named():
    for f in (checks.finite_number, checks.positive):
        with pytest.raises(ValueError, match="gain"):
            f("fast", "gain")
    with pytest.raises(ValueError, match="flag"):
        checks.finite_number(True, "flag")
