"""The ex6 notebook's instance and T panel: numbers against Pinocchio, the slider's extremes, alt text."""
import numpy as np
import pinocchio as pin
import pytest

from helpers.exercises import fault
from helpers.panels import ex6_time_scaling as P
from helpers.robots.pinocchio_model import PinocchioBuilder


def _rnea_profile(T: float, samples: int = 801) -> np.ndarray:
    """tau(t) on [0, T] for the example by Pinocchio, with the cubic's derivatives typed in t."""
    ex = P.EXAMPLE
    S = fault.structure(ex.kinds)
    model = PinocchioBuilder(S.table, list(S.links), S.params).model(list(ex.values))
    model.gravity = pin.Motion(np.array([0.0, -ex.g0, 0.0]), np.zeros(3))
    data = model.createData()
    t = np.linspace(0.0, T, samples)
    dq = np.subtract(ex.q_end, ex.q_start)
    p, v, a = 3 * t**2 / T**2 - 2 * t**3 / T**3, 6 * t / T**2 - 6 * t**2 / T**3, 6 / T**2 - 12 * t / T**3
    return np.array([pin.rnea(model, data, ex.q_start + dq * x, dq * y, dq * z) for x, y, z in zip(p, v, a)])


def test_the_example_is_a_well_posed_draw_of_the_family():
    assert P.F.reject(P.EXAMPLE) is None
    lo, hi, step = P.T_RANGE
    assert lo < P.EXAMPLE.T < hi and abs((P.EXAMPLE.T - lo) / step - round((P.EXAMPLE.T - lo) / step)) < 1e-9


@pytest.mark.parametrize("T", [0.8, 1.5])
def test_compute_gives_pinocchio_s_worst_ratio(T):
    r = P.compute(T)
    ref = np.abs(_rnea_profile(T)).max(axis=0) / np.array(P.EXAMPLE.tau_max)
    assert np.allclose(r.ratio, ref, rtol=1e-3)
    assert r.feasible == bool((ref <= 1).all())


def test_the_readout_switches_at_T_star():
    T_star = P.scaling().T_star
    assert "exceeds its bound" in P.readout(P.compute(0.999 * T_star))
    assert "every bound holds" in P.readout(P.compute(1.001 * T_star))
    assert f"{T_star:.4f}" in P.readout(P.compute(1.0))


def test_the_slider_extremes_and_a_bad_T_show_text_not_a_traceback():
    panel = P.build_panel()
    for T in (P.T_RANGE[0], P.T_RANGE[1]):
        panel.update(T=T)
        assert panel.error is None and "T* =" in panel.text.value
        assert f"{T:.2f} s" in P.picture_alt(panel.result)
    panel.update(T=0.0)
    assert panel.error and panel.error.startswith("T must be > 0")


def test_the_worked_numbers_are_the_family_s_answers():
    w = P.worked()
    T_bis, _ = P.F.Reference(P.EXAMPLE).bisection()
    assert w["T*"] == pytest.approx(T_bis, rel=1e-6)
    assert w["binding joint"] == 2 and w["t*"] == 0.0
    assert P.derivation()["c_scales_as_1/T^2"] is True
