"""The ex10 notebook's panel: its pendulum runs against the library's simulation, its readout against the
library's excitation, and every control at both ends gives a picture and a readout, never a traceback."""
import time

import numpy as np
import pytest

from helpers.control import adaptive as ad
from helpers.control import adaptive_sim as sim
from helpers.exercises import generate
from helpers.panels import ex10_adaptive as P


@pytest.fixture(scope="module")
def variant():
    return generate("ex10", P.SEED)


@pytest.fixture(scope="module")
def panel(variant):
    p = P.build_panel(variant.data)
    p.widget()
    return p


def test_the_default_seed_is_a_pendulum_and_the_regressor_is_the_librarys(variant):
    kind = variant.data["kind"]
    assert kind.startswith("pendulum")
    mo = ad.model(kind)
    rng = np.random.default_rng(0)
    for _ in range(5):
        q, qd, v, w = rng.uniform(-2, 2, 4)
        Y = mo.Y_num([q], [qd], [v], [w])[0]
        assert np.allclose(Y, [w, np.sin(q), v][:mo.p])  # the regressor the panel's right-hand side types


@pytest.mark.parametrize("rich", [True, False])
def test_the_panel_run_is_the_librarys_simulation(variant, rich):
    p = P.Pendulum.from_data(variant.data)
    r = P.simulate(p, 1.0, p.K_D, p.Lambda, rich)
    run = sim.simulate(p.kind, variant.data["parameters"], p.reference(rich), [p.q0], [0.0], p.a_hat0, p.Lambda,
                       p.K_D, p.Gamma, P.T_PANEL, samples=P.SAMPLES)
    assert np.abs(run.e[:, 0] - r.e).max() < 1e-5
    assert np.abs(run.a_hat - r.a_hat).max() < 1e-3
    assert np.allclose(run.V, r.V, rtol=1e-3, atol=1e-8)
    c = sim.check_run(run)
    assert r.e_final == pytest.approx(c.e_final, rel=1e-2, abs=1e-6)
    assert r.a_error_final == pytest.approx(c.a_error_final, rel=1e-3, abs=1e-6)
    ex = sim.excitation(p.kind, p.reference(rich), P.T_PANEL)
    assert r.rank == ex.rank and r.excitation_rate == ex.lambda_min_rate
    assert (r.rank == p.a.size) == rich  # the set point does not excite, the sinusoids do


def test_richness_decides_whether_a_hat_converges(panel):
    grid = panel.grid
    K = grid.values["K_D"][2]
    rich = grid.compute(3.0, K, 5.0, True)
    flat = grid.compute(3.0, K, 5.0, False)
    assert rich.a_error_final < 0.5 * rich.a_error_initial
    assert flat.a_error_final > 0.1  # the set point learns only the gravity torque at q_d
    for r in grid.runs.values():
        assert np.max(np.diff(r.V)) <= 1e-5 * r.V[0]  # V never increases (up to the integrator's tolerance)


def test_every_control_at_both_ends_and_the_readout(panel):
    for name, control in panel.controls.items():
        options = [o[1] for o in control.options]
        for value in (options[0], options[-1]):
            panel.update(**{name: value})
            assert panel.error is None and panel.image.value, (name, value)
            assert "final tracking error" in panel.text.value and "&Vert;" in panel.text.value
    r = panel.result
    assert f"{r.e_final:.2e} rad" in panel.text.value and f"{r.a_error_final:.3f}" in panel.text.value
    with pytest.raises(ValueError, match="no precomputed run"):
        panel.grid.compute(7.0, 1.0, 1.0, True)
    panel.update(gamma_scale=1.0, K_D=panel.grid.values["K_D"][0], Lambda=10.0, rich=False)
    assert panel.error is None


def test_a_move_is_a_look_up(panel):
    grid = panel.grid
    key = next(iter(grid.runs))
    start = time.perf_counter()
    for _ in range(100):
        grid.compute(*key)
    assert (time.perf_counter() - start) / 100 < 1e-3
    with pytest.raises(ValueError, match="pendulum"):
        P.Pendulum.from_data(generate("ex10", 4).data)
    with pytest.raises(ValueError, match="> 0"):
        P.simulate(grid.pendulum, 1.0, 0.0, 1.0, True)
