"""The ex14 notebook's panel: its readout is the library's closed form (and the variant's answer at the
instance's own values), its time response is the whole arm's simulation, every slider extreme gives a
picture and a readout (a lost contact a message, not a traceback), and one compute stays well under 30 ms."""
import math
import time

import numpy as np
import pytest

from helpers.control import hybrid as hy
from helpers.exercises import hybrid as F
from helpers.panels import ex14_hybrid as P


@pytest.fixture(scope="module")
def instance():
    return P.worked_instance()


def test_the_readout_is_the_closed_form_and_the_instances_answer(instance):
    params, sol, v = instance
    assert F.data(params, sol) == v.data
    panel = P.build_panel(v.data)
    panel.widget()
    r = panel.result
    f_ss = next(a.value for a in v.answers if a.name == "f_ss")
    assert r.steady.f_n == pytest.approx(f_ss, rel=1e-12) and f"{f_ss:.3f} N" in panel.text.value
    for delta, k_e, k_f, mode in ((4.0, 20000.0, 0.5, "critical"), (-10.0, 90000.0, 1.2, "fixed")):
        r = panel.compute(delta_deg=delta, k_e=k_e, k_f=k_f, k_d_mode=mode)
        k_d = 2 * math.sqrt(k_f * k_e) if mode == "critical" else params.k_d
        d = math.radians(delta)
        by_hand = params.f_n / math.cos(d) + k_d / k_f * params.v_t * math.sin(d) / math.cos(d) ** 2
        assert r.k_d == pytest.approx(k_d) and r.steady.f_n == pytest.approx(by_hand if by_hand < 0 else 0.0, rel=1e-12)
        assert r.steady == hy.misaligned_steady_state(params.v_t, params.f_n, d, hy.HybridGains(params.k_v, k_f, k_d))


def test_the_time_response_is_the_simulated_arm(instance):
    params, sol, v = instance
    task = P.Task.from_data(v.data)
    for delta in (0.0, params.delta):
        run = F.simulate(params, delta)
        t, x_n, f_n = P.normal_response(task, delta, params.k_e, params.k_f, params.k_d, run.t[-1], run.t.size)
        assert np.allclose(t, run.t) and np.abs(x_n - run.x_n).max() < 1e-10
        assert np.abs(f_n - run.f_n).max() < 1e-5 * abs(params.f_n)


def test_the_exponential_against_scipy():
    from scipy.linalg import expm

    rng = np.random.default_rng(1)
    for scale in (1e-3, 1.0, 50.0, 500.0):
        M = rng.normal(size=(4, 4)) * scale
        assert np.abs(P.exponential(M) - expm(M)).max() <= 1e-10 * np.abs(expm(M)).max()


def test_every_control_at_its_ends_gives_a_picture_and_a_readout(instance):
    _, _, v = instance
    panel = P.build_panel(v.data)
    panel.widget()
    for name, control in panel.controls.items():
        for value in ((control.min, control.max) if hasattr(control, "min") else control.options):
            panel.update(**{name: value})
            assert panel.error is None, (name, value, panel.error)
            assert panel.image.value[:4] == b"\x89PNG" and "f<sub>d</sub>" in panel.text.value
            assert "normal force" in panel.image.tooltip
    # the contact lost: a message in the readout, and the picture still drawn
    panel.update(delta_deg=math.copysign(15.0, v.data["task"]["v_t"]), k_f=0.05, k_d_mode="fixed")
    assert panel.error is None and "contact is lost" in panel.text.value
    with pytest.raises(ValueError, match="k_d_mode"):
        panel.compute(delta_deg=0.0, k_e=1e4, k_f=0.5, k_d_mode="none")


def test_one_compute_is_fast(instance):
    _, _, v = instance
    panel = P.build_panel(v.data)
    panel.compute(delta_deg=1.0, k_e=3e4, k_f=0.5, k_d_mode="critical")
    start = time.perf_counter()
    for k in range(20):
        panel.compute(delta_deg=-10 + k, k_e=3e4 + 1000 * k, k_f=0.5, k_d_mode="critical")
    assert (time.perf_counter() - start) / 20 < 0.030
