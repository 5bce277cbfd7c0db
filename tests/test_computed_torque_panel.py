"""The ex9 notebook's panel: its instance is seed 9's variant, its readout is the library's numbers, its
RK4 run agrees with the library's DOP853 simulation, the extremes of every slider give a message, not a
traceback, and one compute stays well under 30 ms."""
import time

import numpy as np
import pytest

from helpers.control import computed_torque as ct
from helpers.control import computed_torque_sim as cs
from helpers.exercises import computed_torque as F
from helpers.panels import ex9_computed_torque as P
from helpers.robots import two_link


@pytest.fixture(scope="module")
def instance():
    params, sol, variant = P.worked_instance(P.SEED)
    return params, sol, variant, P.Setup.from_data(variant.data)


def test_the_notebook_instance_is_the_variant(instance):
    params, sol, variant, setup = instance
    assert F.data(params, sol) == variant.data
    m, d, I, l = params.masses, params.com, params.inertia, params.lengths   # the textbook coefficients
    textbook = (I[0] + m[0] * d[0] ** 2 + I[1] + m[1] * (l[0] ** 2 + d[1] ** 2), m[1] * l[0] * d[1], I[1] + m[1] * d[1] ** 2,
                F.G0 * (m[0] * d[0] + m[1] * l[0]), F.G0 * m[1] * d[1])
    assert setup.coefficients() == pytest.approx(textbook, rel=1e-12)
    assert setup.coefficients(params.percent) == pytest.approx(sol.coefficients_hat, rel=1e-12)


def test_the_readout_is_what_the_library_computes(instance):
    params, sol, variant, setup = instance
    w, z = params.omega_n[0], params.zeta[0]
    r = P.compute(setup, w, z, params.percent, 0.0)
    K_P, K_D = ct.gains_from_frequency(w, z, 2)
    assert np.allclose(r.K_P, K_P) and np.allclose(r.K_D, K_D)
    true = ct.ModelTerms.of(two_link.model(), params.values)
    assert np.allclose(r.e_ss, cs.steady_error(true, F.estimated_terms(params), params.q_reg, K_P), atol=1e-12)
    # the exact curve is the closed form (4) from e(0) = e_0, ed(0) = 0 (A = 0)
    e, _ = ct.error_history(r.t, params.e0, [0.0, 0.0], K_P, K_D)
    assert np.abs(r.e_exact - e).max() < 1e-15
    # regulation with the wrong mass: the RK4 run settles at the library's e_ss (slow joints: 4 s of ~ 30 / w)
    assert np.abs(r.e_wrong[-1] - r.e_ss).max() < 1e-3
    assert f"{r.e_ss[0]:.4f}" in P.readout(r)


@pytest.mark.parametrize("omega_n, zeta, percent, amplitude", [(6.0, 0.7, 20.0, 0.2), (12.0, 1.5, -40.0, 0.5)])
def test_the_rk4_run_agrees_with_the_library_simulation(instance, omega_n, zeta, percent, amplitude):
    params, _, _, setup = instance
    r = P.compute(setup, omega_n, zeta, percent, amplitude)
    K_P, K_D = ct.gains_from_frequency(omega_n, zeta, 2)
    true = ct.ModelTerms.of(two_link.model(), params.values)
    wrong = ct.ModelTerms.of(two_link.model(), cs.perturbed_values(params.values, {f"m{params.link}": percent}))
    ref = cs.SinusoidReference(setup.q_0, amplitude, setup.Omega)
    q0 = np.array(setup.q_0) - np.array(setup.e0)
    run = cs.simulate(true, wrong, ref, K_P, K_D, q0, np.zeros(2), P.HORIZON, n_points=r.t.size, rtol=1e-9, atol=1e-11)
    assert np.abs(run.e - r.e_wrong).max() < 1e-4
    exact = cs.simulate(true, true, ref, K_P, K_D, q0, np.zeros(2), P.HORIZON, n_points=r.t.size, rtol=1e-9, atol=1e-11)
    assert np.abs(exact.e - r.e_exact).max() < 1e-6
    assert r.tail_wrong.max() > 10 * r.tail_exact.max()  # the wrong mass leaves an error the exact law does not


def test_every_slider_at_both_ends_gives_a_picture_or_a_message(instance):
    _, _, variant, _ = instance
    panel = P.build_panel(variant.data)
    panel.widget()
    assert panel.error is None and panel.image.value and "K<sub>P</sub>" in panel.text.value
    for name, control in panel.controls.items():
        for value in (control.min, control.max):
            panel.update(**{name: value})
            assert "Traceback" not in panel.text.value
            assert panel.error is None or "loses the reference" in str(panel.error) or "zeta" in str(panel.error)
        panel.update(**{name: control.value})
    # the worst corner: soft gains, little damping, the mass far off: a message, never a traceback
    panel.update(omega_n=1.0, zeta=0.1, percent=-50.0, amplitude=0.5)
    assert panel.error is not None and "loses the reference" in panel.text.value


def test_one_compute_is_fast(instance):
    _, _, _, setup = instance
    a = setup.coefficients()
    P.compute(setup, 6.0, 0.7, 20.0, 0.2, a)
    times = []
    for w in (3.0, 6.0, 9.0, 12.0, 15.0):
        start = time.perf_counter()
        P.compute(setup, w, 0.7, 20.0, 0.2, a)
        times.append(time.perf_counter() - start)
    print(f"\nex9 panel compute: median {1e3 * np.median(times):.1f} ms")
    assert np.median(times) < 0.03


def test_the_symbolic_derivation():
    d = P.symbolic_error_dynamics()
    assert d["closed loop"] == [0, 0] and d["error dynamics"] == [0, 0] and d["difference"] == 0
    assert {str(k): str(v) for k, v in d["gains"].items()} == {"K_P": "omega_n**2", "K_D": "2*omega_n*zeta"}
