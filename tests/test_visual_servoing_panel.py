"""The ex15 notebook's instance and panel: the panel's coarse loop against the library's solve_ivp runs, the
lambda slider as a pure time scaling, every slider's extremes (a message, never a traceback), the alt text."""
import numpy as np
import pytest

from helpers.control import visual_servoing as vs
from helpers.exercises import visual_servoing as F
from helpers.panels import ex15_visual_servoing as P


@pytest.fixture(scope="module")
def instance():
    return P.worked_instance()


def test_the_notebook_instance_is_the_variant_of_its_seed(instance):
    params, sol, v = instance
    assert isinstance(params, F.CameraParams) and v.verified
    assert F.data(params, sol) == v.data
    assert np.allclose([a.value for a in v.answers if a.name == "v_c"][0], sol.step.v_c, atol=1e-12)


def test_the_fast_interaction_matrix_is_the_library_s():
    rng = np.random.default_rng(4)
    x, y, Z = rng.uniform(-0.4, 0.4, 4), rng.uniform(-0.4, 0.4, 4), rng.uniform(0.3, 2.0, 4)
    s = np.column_stack([x, y]).reshape(-1)
    assert np.allclose(P.interaction_fast(x, y, Z), vs.interaction_matrix(s, Z), atol=1e-15)


@pytest.mark.parametrize("depths, variant", [("true Z(t)", "current"), ("goal Z_d", "current_goal_Z"),
                                             ("goal matrix", "desired")])
def test_the_panel_loop_follows_the_library_run(instance, depths, variant):
    params, _, v = instance
    scene = P.Scene.from_data(v.data)
    r = P.compute(scene, params.lam, depths, 1.0, 0.0)
    run = F.simulate(params, variant, samples=P.STEPS + 1)
    assert np.allclose(r.t, run.t)
    # the run's goal is the goal pose's image (the statement's pixels to their 0.01 px rounding), its goal depths the
    # goal pose's (the statement's to 1 mm): the coarse RK4 agrees to a small fraction of a pixel
    assert np.abs(r.uv - vs.image_trajectories(run, params.K)).max() < 0.05
    assert r.final == pytest.approx(vs.convergence_ratio(run), rel=2e-2)
    assert r.deviation == pytest.approx(vs.exponential_deviation(run), abs=2e-3)
    if variant == "current" and params.N == 3:
        assert r.deviation < 1e-4 and "exponential (e(t)" in P.readout(r)
    if variant == params.estimate:  # the statement's estimate: verified not exponential by the family
        assert r.deviation > 1e-2 and "not exponential" in P.readout(r)


def test_lambda_only_stretches_time(instance):
    _, _, v = instance
    scene = P.Scene.from_data(v.data)
    a, b = P.compute(scene, 0.5, "goal Z_d", 1.3, 20.0), P.compute(scene, 2.0, "goal Z_d", 1.3, 20.0)
    assert np.array_equal(a.uv, b.uv) and np.allclose(a.t, 4 * b.t) and a.deviation == b.deviation


def test_every_slider_extreme_shows_a_picture_or_a_message(instance):
    _, _, v = instance
    panel = P.build_panel(v.data)
    panel.widget()
    assert panel.error is None and "|e(t<sub>f</sub>)|/|e(0)|" in panel.text.value
    for name, control in panel.controls.items():
        values = control.options if name == "depths" else (control.min, control.max)
        for value in values:
            panel.update(**{name: value})
            assert panel.error is None or "camera" in panel.error or "singular" in panel.error
            if panel.error is None:
                assert panel.image.value and "L&#770;" in panel.text.value
    for angle in (-180.0, 180.0):
        for depths in P.DEPTHS:
            panel.update(angle=angle, depths=depths, factor=3.0)  # a message or a picture, never a traceback
    with pytest.raises(ValueError, match="lambda"):
        P.compute(P.Scene.from_data(v.data), 0.0, "true Z(t)", 1.0, 0.0)
    with pytest.raises(ValueError, match="free-camera"):
        P.Scene.from_data({"setup": "camera on a planar arm"})


def test_alt_text_follows_the_sliders(instance):
    _, _, v = instance
    scene = P.Scene.from_data(v.data)
    r = P.compute(scene, 1.0, "goal Z_d", 2.0, -30.0)
    alt = P.picture_alt(r)
    assert "L(s, 2 Z_d)" in alt and "-30 degrees" in alt and f"{r.final:.1e}" in alt
