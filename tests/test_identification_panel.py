"""The ex13 notebook's instance and panel: the readout against numpy and Pinocchio, the slider extremes
(a message, never a traceback), amplitude 0 not exciting, the cost of a move, the symbolic derivation."""
import time

import numpy as np
import pinocchio as pin
import pytest

from helpers.estimation import identification as idn
from helpers.panels import ex13_identification as P


@pytest.fixture(scope="module")
def instance():
    return P.worked_instance(P.SEED)


@pytest.fixture(scope="module")
def panel(instance):
    _, _, variant = instance
    panel = P.build_panel(variant.data)
    panel.widget()
    return panel


def test_the_notebook_instance_is_the_variant_of_its_seed(instance):
    params, sol, variant = instance
    assert params.kind == "2R_vertical" and params.friction and params.failure == "joint2_stretched"
    from helpers.exercises import identification as F

    assert F.data(params, sol) == variant.data and variant.verified


def _pinocchio_tau(robot, tr, t):
    """RNEA plus F_v qd along the trajectory, on a Pinocchio model whose gravity is set here."""
    model = idn.pinocchio_model(robot)
    model.gravity = pin.Motion(np.array([0.0, -robot.g0, 0.0]), np.zeros(3))
    data = model.createData()
    Q, QD, QDD = tr.sample(t)
    return np.array([np.array(pin.rnea(model, data, q, qd, qdd)) + np.array(robot.F_v) * qd for q, qd, qdd in zip(Q, QD, QDD)])


def test_the_readout_is_numpy_s_least_squares_on_pinocchio_s_torques(instance, panel):
    _, _, variant = instance
    setup = P.Setup.from_data(variant.data)
    r = panel.compute(sigma=0.0, A2=0.8, w2=2.0, N=40)
    tr = setup.trajectory(0.8, 2.0)
    tau = _pinocchio_tau(setup.robot, tr, r.t)
    assert np.allclose(r.tau, tau, atol=1e-12)
    Y = setup.robot.regressor.stacked(*tr.sample(r.t))
    assert r.rank == np.linalg.matrix_rank(Y) == 7
    assert r.kappa == pytest.approx(np.linalg.cond(Y), rel=1e-10)
    assert np.allclose(r.a_hat, np.linalg.lstsq(Y, tau.ravel(), rcond=None)[0], atol=1e-10)
    assert np.allclose(r.a_hat, idn.coefficients(setup.robot), rtol=1e-9)  # noise-free: exact
    assert f"{r.kappa:.1f}" in P.readout(r) and "rank <b>7</b>" in P.readout(r)
    # with noise the error is there, within 5 standard deviations, and the standard deviations shrink as 1/sqrt(N)
    few, many = (panel.compute(sigma=0.1, A2=0.8, w2=2.0, N=N) for N in (20, 200))
    for res in (few, many):
        assert 0 < res.relative_error.max() and np.all(res.relative_error < 5 * res.relative_std)
        Y = setup.robot.regressor.stacked(*tr.sample(res.t))
        assert np.allclose(res.relative_std * np.abs(res.a_true), 0.1 * np.sqrt(np.diag(np.linalg.inv(Y.T @ Y))))
    assert np.allclose(many.relative_std / few.relative_std, np.sqrt(20 / 200), rtol=0.25)


def test_amplitude_zero_is_not_exciting(panel):
    r = panel.compute(sigma=0.02, A2=0.0, w2=2.0, N=40)
    assert r.rank == 5 and np.isinf(r.kappa)
    text = P.readout(r)
    assert "not exciting" in text and "a1, a2, a3 only in a combination" in text and "a7 unseen" in text
    assert "too few" in P.readout(panel.compute(sigma=0.0, A2=0.8, w2=2.0, N=3))


def test_every_slider_end_gives_a_readout_and_a_bad_value_a_message(panel):
    for name, control in panel.controls.items():
        for value in (control.min, control.max):
            panel.update(**{name: value})
            assert panel.error is None and "rank" in panel.text.value, (name, value)
            assert "singular values" in P.picture_alt(panel.result)
        panel.update(**{name: control.value})
    panel.update(w2=0.0)
    assert panel.error and panel.error.startswith("omega")
    panel.update(w2=2.0)
    assert panel.error is None


def test_a_move_costs_a_few_milliseconds(panel):
    panel.compute(sigma=0.05, A2=1.0, w2=3.0, N=200)
    best = min(_timed(lambda: panel.compute(sigma=0.05, A2=1.0, w2=3.0, N=200)) for _ in range(5))
    assert best < 0.03


def _timed(f):
    start = time.perf_counter()
    f()
    return time.perf_counter() - start


def test_the_symbolic_derivation_gives_the_library_s_regressor():
    steps = P.derivation("2R_vertical", True)
    assert list(steps["residual"]) == [0, 0] and steps["same_as_library"]
    assert len(steps["a"]) == 7 and all(len(c) == 1 for *_, c in steps["terms"])  # each monomial is one a_j
