"""The ex11 notebook's panel: its readout against the variant and the library, the iterates by hand,
every slider extreme (a message or a picture, never a traceback), and the cost of a move."""
import math
import time

import numpy as np
import pytest
from scipy.optimize import brentq

from helpers.control import gravity_learning as gl
from helpers.exercises import generate
from helpers.panels import ex11_gravity_learning as P


@pytest.fixture(scope="module")
def variant():
    return generate("ex11", P.SEED)


def test_the_notebook_instance_is_the_variant_and_the_panel_reads_its_answers(variant):
    params, sol, again = P.worked_instance()
    assert again.dumps() == variant.dumps() and params.n == 2 and sol.n_equilibria == 3   # a 2R with 3 equilibria
    inst = P.Instance.from_data(variant.data)
    r = P.compute(inst, 1.0, inst.gamma, inst.q_d)
    answers = {a.name: np.atleast_1d(a.value) for a in variant.answers}
    for i in (1, 2):
        assert r.q[i] == pytest.approx(answers[f"q_{i}"], abs=1e-10)
        assert r.u[i] == pytest.approx(answers[f"u_{i}"], abs=1e-9)
    assert r.conditions["rho"] == pytest.approx(answers["rho"][0], rel=1e-12)
    assert r.conditions["alpha"] == pytest.approx(answers["alpha"][0], rel=1e-12)
    assert r.g_d == pytest.approx(answers["u_inf"], abs=1e-12)
    assert r.conditions["contraction"] and np.all(r.error[2:] <= r.bound[2:] + 1e-12)


def test_pendulum_iterates_by_hand():
    """A pendulum's iterates: each rest k (q_d - q) + u = alpha cos q by brentq, u = g(q) after each step."""
    data = next(v.data for v in map(lambda s: generate("ex11", s), range(20)) if v.data["robot"] == "pendulum")
    inst = P.Instance.from_data(data)
    r = P.compute(inst, 1.5, 2.5, inst.q_d)
    alpha = data["masses"][0] * data["g0"] * data["com_distances"][0]
    K, q_d, u, q = 2.5 * 1.5 * data["K_P"][0], inst.q_d[0], 0.0, inst.q_0[0]
    for k in range(1, P.ITERATIONS + 1):
        h = (abs(u) + alpha) / K
        q = brentq(lambda x: K * (q_d - x) + u - alpha * math.cos(x), q_d - h, q_d + h, xtol=1e-15)
        u = K * (q_d - q) + u
        assert r.q[k, 0] == pytest.approx(q, abs=1e-10) and r.u[k, 0] == pytest.approx(u, abs=1e-8)
        assert u == pytest.approx(alpha * math.cos(q), abs=1e-8)


def test_every_slider_end_gives_a_picture_or_a_message(variant):
    panel = P.build_panel(variant.data)
    panel.widget()
    assert panel.error is None and "converges" in panel.text.value
    for name, control in panel.controls.items():
        for value in (control.min, control.max):
            panel.update(**{name: value})
            if panel.error is not None:          # gamma lambda_min(K_P) <= alpha: said, not guessed
                assert "γλ_min(K_P)" in panel.error and "r2-error" in panel.text._dom_classes
            else:
                assert panel.image.value[:4] == b"\x89PNG" and "Top: the error" in panel.image.tooltip
        panel.update(**{name: control.value})
    low = panel.update(scale=0.1)
    assert low is None and "not on the data" in panel.error


def test_between_alpha_and_two_alpha_the_iterates_need_not_converge(variant):
    inst = P.Instance.from_data(variant.data)
    alpha, lam = gl.gravity_bound(inst.arm), inst.K_P.min()
    gamma = 1.5 * alpha / lam                    # alpha < gamma lambda_min < 2 alpha: unique rests, no contraction
    r = P.compute(inst, 1.0, gamma, inst.q_d)
    assert not r.conditions["contraction"] and np.isnan(r.bound).all()
    assert "no contraction guarantee" in P.readout(r) and r.error[-1] > 1e-3


def test_a_move_costs_little(variant):
    """The callback's compute: the root finder only (no simulation, no sympy): milliseconds."""
    inst = P.Instance.from_data(variant.data)
    times = []
    for scale in np.linspace(0.8, 3.0, 12):
        start = time.perf_counter()
        P.compute(inst, float(scale), inst.gamma, inst.q_d)
        times.append(time.perf_counter() - start)
    print(f"\nex11 panel compute: median {1000 * np.median(times):.1f} ms, max {1000 * max(times):.1f} ms")
    assert np.median(times) < 0.05          # 15-30 ms measured at load 7 on 2 cores
