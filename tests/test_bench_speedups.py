"""Speed-ups made for the slider benchmarks keep the results: each fast path against the original loop."""
import numpy as np
import pytest

from helpers.exams.june2024 import ex4
from helpers.panels import ex4_fault_residual as panel
from helpers.control.fault_sim import Fault
from helpers.control.residual import residual_from_momentum, residual_scalar_gain


@pytest.fixture(scope="module")
def signals():
    return panel._signals("ramp", 2.0, 0.3)  # t, p, beta, u_f1 of a simulated faulty run


@pytest.mark.parametrize("k", [1.0, 10.0, 50.0])
def test_the_filter_equals_the_trapezoidal_loop(signals, k):
    t, p, beta, _ = signals
    fast = residual_scalar_gain(t, p, beta, k)
    loop = residual_from_momentum(t, p, beta, k)
    assert fast.shape == loop.shape
    np.testing.assert_allclose(fast, loop, rtol=0, atol=1e-10 * np.abs(loop).max())


def test_non_uniform_samples_fall_back_to_the_loop():
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.5e-3, 1.5e-3, 200))
    p, beta = rng.normal(size=(200, 2)), rng.normal(size=(200, 2))
    np.testing.assert_allclose(residual_scalar_gain(t, p, beta, 5.0), residual_from_momentum(t, p, beta, 5.0))


def test_the_panel_result_still_follows_the_first_order_theory():
    view = panel.compute(k1=10.0, size=2.0, onset=0.0, shape="step")
    # r1 -> u_f1 = 2 N with time constant 1/k1 (the same check as the exercise's own test, by theory)
    assert abs(view.r1[-1] - 2.0) < 1e-3
    assert np.abs(view.r1 - ex4.first_order_response(Fault("step", 2.0, 0.0), 10.0, view.t)).max() < 0.05


@pytest.mark.parametrize("k", [0.0, -1.0, np.nan])
def test_bad_gain_is_a_value_error(signals, k):
    t, p, beta, _ = signals
    with pytest.raises(ValueError):
        residual_scalar_gain(t, p, beta, k)
