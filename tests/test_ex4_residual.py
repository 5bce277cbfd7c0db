"""Exercise 4: the discrete momentum residual on simulated signals, against the first-order theory."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from helpers.exams.june2024 import ex4
from helpers.panels import ex4_fault_residual as fault_panel
from helpers.robots.pr_robot import PARAMS, d_c2, m1, m2, pr_model
from helpers.exams.june2024.ex4 import VALUES
from helpers.control.fault_sim import Fault, PDGravity, simulate
from helpers.control.residual import MomentumResidual, residual, residual_from_momentum
from test_ex4_model import planar_2r_under_gravity

K1 = 10.0


@pytest.fixture(scope="module")
def step_fault():
    return ex4.simulate_fault(Fault("step", 2.0, 0.0))


def test_r1_follows_2_1_minus_exp_for_a_2N_step_at_t0_0(step_fault):
    sim = step_fault
    r = residual(pr_model(), sim.t, sim.q, sim.qd, sim.u, K1, VALUES)
    theory = 2 * (1 - np.exp(-K1 * sim.t))  # the solution of r1' = k1 (2 - r1), r1(0) = 0, by hand
    assert r[0, 0] == 0.0
    assert np.abs(r[:, 0] - theory).max() < 2e-3
    assert abs(r[-1, 0] - 2.0) < 1e-5  # steady state
    assert np.abs(r[:, 1]).max() < 3e-3  # isolation: no fault on joint 2
    assert np.ptp(step_fault.q[:, 1]) > 0.7  # while link 2 really turns (the coupling is exercised)


def test_discretization_error_is_second_order():
    errors = []
    for rate in (500.0, 1000.0):
        sim = ex4.simulate_fault(Fault("step", 2.0, 0.0), t_final=1.0, rate=rate)
        r = ex4.residual_of(sim, K1)
        errors.append(np.abs(r[:, 0] - 2 * (1 - np.exp(-K1 * sim.t))).max())
    assert 3.0 < errors[0] / errors[1] < 5.0, errors


def test_no_fault_gives_zero_residual():
    sim = ex4.simulate_fault(Fault("none"))
    assert np.abs(ex4.residual_of(sim, K1)).max() < 2e-3  # moving robot: trapezoidal error only
    still = simulate(pr_model(), VALUES, PDGravity((0.2, 0.5), (200.0, 100.0), (40.0, 20.0)), Fault("none"),
                     (0.2, 0.5), (0.0, 0.0), 1.0)
    assert np.abs(ex4.residual_of(still, K1)).max() < 1e-9  # at rest in equilibrium: exactly zero


def test_start_in_motion_needs_p0_and_the_printed_16_assumes_rest():
    qd0 = (0.5, -1.0)
    sim = ex4.simulate_fault(Fault("step", 2.0, 0.0), qd0=qd0, t_final=1.0)
    theory = 2 * (1 - np.exp(-K1 * sim.t))
    assert np.abs(ex4.residual_of(sim, K1)[:, 0] - theory).max() < 2e-3
    printed = ex4.printed_residual_16(sim, K1)
    p1_0 = (VALUES[m1] + VALUES[m2]) * qd0[0] - VALUES[m2] * VALUES[d_c2] * np.cos(0.0) * qd0[1]  # by hand
    assert printed[0] == pytest.approx(-K1 * p1_0)
    # the offset decays with the filter: printed = general - k1 p1(0) exp(-k1 t)
    assert np.allclose(printed - ex4.residual_of(sim, K1)[:, 0], -K1 * p1_0 * np.exp(-K1 * sim.t), atol=2e-3)
    at_rest = ex4.simulate_fault(Fault("step", 2.0, 0.0), t_final=1.0)
    assert np.allclose(ex4.printed_residual_16(at_rest, K1), ex4.residual_of(at_rest, K1)[:, 0], atol=1e-12)


@pytest.mark.parametrize("shape,onset", [("ramp", 0.5), ("sinusoid", 0.3), ("step", 1.25)])
def test_other_fault_shapes_are_filtered_at_first_order(shape, onset):
    fault = Fault(shape, -3.0, onset)
    sim = ex4.simulate_fault(fault, t_final=2.5)
    # the theory, integrated here numerically (not the closed forms of first_order_response)
    ref = solve_ivp(lambda t, y: K1 * (fault.value(t) - y), (0, sim.t[-1]), [0.0], t_eval=sim.t,
                    rtol=1e-10, atol=1e-12, max_step=1e-3).y[0]
    r = ex4.residual_of(sim, K1)
    assert np.abs(r[:, 0] - ref).max() < 3e-3
    assert np.abs(ex4.first_order_response(fault, K1, sim.t) - ref).max() < 1e-6
    assert np.abs(r[:, 1]).max() < 3e-3


def test_the_residual_works_for_another_model_2R_fault_on_joint_2():
    model = planar_2r_under_gravity()
    values = [1.0, 0.8, 0.5, 0.4, 2.0, 1.5, 0.1, 0.05, 9.81]
    control = PDGravity((0.6, -0.4), (80.0, 40.0), (16.0, 8.0))
    sim = simulate(model, values, control, Fault("step", 1.5, 0.2, joint=1), (0.0, 0.0), (0.0, 0.0), 1.5,
                   rate=2000.0)  # k2 = 20: the trapezoidal error grows with k dt^2
    r = residual(model, sim.t, sim.q, sim.qd, sim.u, (5.0, 20.0), values)
    theory = 1.5 * (1 - np.exp(-20.0 * np.maximum(sim.t - 0.2, 0)))
    assert np.abs(r[:, 1] - theory).max() < 3e-3
    assert np.abs(r[:, 0]).max() < 3e-3


def test_step_by_step_equals_the_array_version(step_fault):
    sim = step_fault
    observer = MomentumResidual(pr_model(), K1, VALUES)
    rows = [observer.start(sim.q[0], sim.qd[0], sim.u[0])]
    for k in range(1, 400):
        rows.append(observer.step(sim.q[k], sim.qd[k], sim.u[k], sim.t[k] - sim.t[k - 1]))
    assert np.allclose(np.array(rows), ex4.residual_of(sim, K1)[:400], atol=1e-12)


def test_bad_input_is_a_clear_value_error(step_fault):
    model = pr_model()
    with pytest.raises(ValueError, match="positive definite"):
        MomentumResidual(model, -1.0, VALUES)
    with pytest.raises(ValueError, match="K must be"):
        MomentumResidual(model, [1.0, 2.0, 3.0], VALUES)
    with pytest.raises(ValueError, match="start"):
        MomentumResidual(model, 1.0, VALUES).step([0, 0], [0, 0], [0, 0], 1e-3)
    with pytest.raises(ValueError, match="missing parameter"):
        MomentumResidual(model, 1.0, {PARAMS[0]: 1.0})
    with pytest.raises(ValueError, match="increasing"):
        residual_from_momentum([0.0, 0.0], np.zeros((2, 2)), np.zeros((2, 2)), 1.0)
    with pytest.raises(ValueError, match="finite"):
        MomentumResidual(model, 1.0, VALUES).start([0, np.nan], [0, 0], [0, 0])
    with pytest.raises(ValueError, match="fault shape"):
        Fault("square")
    with pytest.raises(ValueError, match="k1 must be positive"):
        fault_panel.compute(0.0, 2.0, 0.0, "step")


def test_panel_shows_r1_against_the_fault():
    panel = fault_panel.build_panel()
    view = panel.update(k1=20.0, size=2.0, onset=0.5, shape="ramp")
    assert panel.error is None
    assert np.abs(view.r1 - view.theory).max() < 3e-3
    assert view.u_f1[-1] == pytest.approx(2.0)
    assert "r1 = 2.000 N" in panel.text.value
    panel.update(k1=-1.0)
    assert panel.error and "k1 must be positive" in panel.text.value


def test_animation_plays_the_fault_run(step_fault):
    import matplotlib

    matplotlib.use("Agg")
    anim = ex4.animate_fault(step_fault, ex4.residual_of(step_fault, K1), frames=3)
    html = anim.to_jshtml()
    assert html.count("data:image/png;base64") == 3
