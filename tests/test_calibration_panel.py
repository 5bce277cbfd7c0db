"""The ex12 notebook's instance, symbolic derivation and slider panel: the instance is seed 3's variant, the
sympy Phi is the library's, the readout is what the library computes, and the extremes show text, not a traceback."""
import time

import numpy as np
import pytest
import sympy as sp

from helpers.estimation import calibration as cal
from helpers.exercises import calibration as F
from helpers.exercises import generate
from helpers.panels import ex12_calibration as P


@pytest.fixture(scope="module")
def instance():
    return P.worked_instance()


def test_the_notebook_instance_is_the_variant_of_its_seed(instance):
    params, sol, v = instance
    assert v.dumps() == generate("ex12", P.SEED).dumps() and F.data(params, sol) == v.data
    assert params.n == 2 and params.kind == "offsets"      # the notebook derives the 2R and holds joint 2


def test_the_symbolic_jacobian_is_the_library_s():
    d = P.derivation()
    assert d["offsets_are_turns"] and d["beta_column_is_dtheta1"]
    q1, q2, a1, a2, d1, d2 = d["symbols"]
    f = sp.lambdify([q1, q2, a1, a2, d1, d2], d["Phi"], "numpy")
    rng = np.random.default_rng(0)
    for _ in range(5):
        q, a, dth = rng.uniform(-3, 3, 2), rng.uniform(0.3, 1.0, 2), rng.uniform(-0.1, 0.1, 2)
        lib = cal.identification_jacobian(q, np.r_[a, dth], cal.Setup(2))
        assert np.allclose(np.array(f(*q, *a, *dth), dtype=float), lib, atol=1e-14)
    h = P.held_factor()
    assert h["C_free_of_q1"] and h["rank_C"] == 2


def test_the_readout_is_what_the_library_computes(instance):
    params, sol, v = instance
    inst = P.Instance.from_params(params)
    r = P.compute(inst, 0.0, params.m, False)
    assert np.array_equal(r.Q, np.array(params.Q))               # the pool starts with the instance's data
    assert r.rank == next(a.value for a in v.answers if a.name == "rank") == 4
    est = cal.calibrate(r.Q, r.y, params.phi_nom, params.setup)
    assert np.allclose(r.phi, est.phi, atol=1e-9)
    assert r.parameter_error < 1e-9 and r.workspace_error < 1e-9  # noise-free, unrounded: the true arm
    held = P.compute(inst, 0.0, 8, True)
    assert held.rank == 2 and np.all(held.Q[:, 1] == params.Q[0][1])
    assert held.residual_after < 1e-9 < 1e-3 < held.workspace_error  # fits the data, not the arm
    assert cal.identifiability(held.Q, params.phi_nom, params.setup).names == held.unidentifiable
    noisy = P.compute(inst, 2.0, 12, False)
    assert noisy.rank == 4 and 1e-5 < noisy.parameter_error < 0.05
    text = P.readout(noisy)
    assert "rank Φ = <b>4</b> of 4" in text and f"{noisy.parameter_error:.2e}" in text and "σ = 2.0 mm" in text


def test_every_slider_at_both_ends_shows_a_picture_and_text_never_a_traceback(instance):
    panel = P.build_panel(instance[0])
    panel.widget()
    for name, control in panel.controls.items():
        ends = (False, True) if name == "hold" else (control.min, control.max)
        for value in ends:
            panel.update(**{name: value})
            assert panel.error is None and panel.image.value and "rank Φ" in panel.text.value, (name, value)
            assert "rank" in panel.alt_text(panel.result)
    panel.update(m=1, hold=True, sigma_mm=5.0)
    assert panel.error is None and "rank Φ = <b>2</b>" in panel.text.value
    panel.update(m=0)
    assert panel.error and panel.error.startswith("m must be between 1 and 12") and "r2-error" in panel.text._dom_classes


def test_a_move_computes_in_a_few_milliseconds(instance):
    inst = P.Instance.from_params(instance[0])
    P.compute(inst, 1.0, 5, False)
    times = []
    for sigma, m, hold in [(0.0, 4, False), (5.0, 12, False), (3.0, 7, True), (1.0, 1, False), (4.3, 12, True)]:
        start = time.process_time()
        P.compute(inst, sigma, m, hold)
        times.append(time.process_time() - start)
    assert np.median(times) < 0.03
