"""The slider speed-ups keep what the panels show: each fast path against the previous slow one.

* drawing: a panel that keeps its axes (``persistent_draw``) and draws its moving artists over a kept
  background gives the picture of a full render of the same figure;
* Exercise 3: the compiled field + exact Jacobian + ``odeint`` against ``solve_ivp`` LSODA with the
  lambdified field, both against a tight DOP853 reference;
* Exercise 4: the compiled LSODA simulation and the vectorized momentum terms against ``solve_ivp``
  DOP853 and the per-sample loops.
"""
import io
import math

import numpy as np
import pytest
from PIL import Image

from helpers.panels import ex3_elastic_pd as ex3_panel
from helpers.panels import ex4_fault_residual as ex4_fault
from helpers.robots.codegen import compiler
from helpers.control.elastic_sim import simulate
from helpers.ui.panel import Panel, persistent_draw, stepped
from helpers.robots.pr_robot import pr_model
from helpers.exams.june2024.ex4 import CONTROL, VALUES
from helpers.control.fault_sim import Fault, simulate as simulate_dop853, simulate_lsoda

needs_cc = pytest.mark.skipif(compiler() is None, reason="no C compiler: the fast paths fall back to the slow ones")


def pixels(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)


def full_render(panel: Panel) -> np.ndarray:
    """The panel's figure rendered in one piece, every artist in place (no kept background)."""
    animated = [a for a in panel.figure.findobj() if a.get_animated()]
    for a in animated:
        a.set_animated(False)
    buffer = io.BytesIO()
    panel.figure.savefig(buffer, format="png", dpi=panel.dpi)
    for a in animated:
        a.set_animated(True)
    return pixels(buffer.getvalue())


def assert_same_picture(panel: Panel):
    """The blitted PNG differs from a full render only where a line crosses a spine or a tick (drawing order)."""
    blitted, full = pixels(panel.image.value), full_render(panel)
    assert blitted.shape == full.shape
    differs = np.abs(blitted - full).max(axis=2) > 40
    assert differs.mean() < 0.005, f"{differs.mean():.2%} of the pixels differ"


def ex1_panel():
    from helpers.panels.ex1_moving_frames import build_panel

    return build_panel()


def ex2_nominal_panel():
    from helpers.exams.june2024.ex2 import exam_task
    from helpers.panels.ex2_pointing import nominal_panel

    return nominal_panel(exam_task())


@pytest.mark.parametrize("build, moves", [
    (ex3_panel.build_panel, [("theta_d1", 2.5), ("K_D", 1.0), ("theta_d1", 0.8)]),
    (ex4_fault.build_panel, [("size", -4.0), ("shape", "sinusoid"), ("size", 2.0), ("k1", 30.0)]),
    (ex1_panel, [("a2", 0.9), ("q2", 2.0), ("a2", 0.5), ("m1", 6.0), ("q3", 0.5)]),
    (ex2_nominal_panel, [("beta", 12.0), ("d", 2.5), ("beta", 3.0)]),
])
def test_kept_axes_and_background_give_the_full_picture(build, moves):
    panel = build()
    panel.widget()
    axes = list(panel.figure.axes)
    assert_same_picture(panel)
    for name, value in moves:
        panel.controls[name].value = value
        assert panel.error is None
        assert panel.figure.axes == axes  # built once: no fig.clear() per update
        assert_same_picture(panel)
    kept_views = [k for k in panel._backgrounds if k[0] in ("axes", "figure")]
    assert 1 <= len(kept_views) <= (len(moves) + 1) * len(axes)


def test_a_draw_without_animated_artists_is_rendered_in_full_each_time():
    import ipywidgets as widgets

    def build(fig, r):
        ax = fig.add_subplot()
        ax.set(xlim=(0, 1), ylim=(0, 10))
        return dict(axes=ax, line=ax.plot([0, 1], [r, r])[0])

    x = widgets.FloatSlider(value=2.0, min=0, max=9)
    panel = Panel({"x": x}, lambda x: x, persistent_draw(build, lambda a, r: a["line"].set_ydata([r, r])), str,
                  alt="a horizontal line at height x")
    panel.widget()
    first = panel.image.value
    x.value = 7.0  # same limits, new data: the picture must change
    assert panel.image.value != first and not [k for k in panel._backgrounds if k[0] != "animated"]


def test_stepped_limits():
    assert stepped(0.9) == 1.0 and stepped(1.0) == 1.0 and stepped(1.01) == 2.0 and stepped(3.3) == 5.0
    assert stepped(0.031, (1.0, 1.5, 2.0, 3.0, 5.0)) == pytest.approx(0.05) and stepped(640.0, (1.0, 2.0, 4.0)) == 1000.0
    with pytest.raises(ValueError):
        stepped(0.0)


# ------------------------------------------------------------------------------------------------
# Exercise 3
# ------------------------------------------------------------------------------------------------
EX3_CASES = [  # (K_P, K_D, K, theta_d1, theta_d2): the default, strong and weak damping, large steps, soft joints
    (20.0, 4.0, 50.0, math.pi / 4, -math.pi / 6), (52.0, 19.0, 76.0, 2.7, -1.1), (92.0, 1.0, 265.0, -0.25, -2.65),
    (9.0, 17.0, 430.0, 2.25, -0.15), (1.0, 0.2, 5.0, 3.0, -3.0), (100.0, 20.0, 500.0, -3.1, 3.1),
]


@needs_cc
@pytest.mark.parametrize("args", EX3_CASES)
def test_ex3_fast_simulation_is_as_accurate_as_the_slow_one(args):
    fast, slow = ex3_panel.compute(*args), ex3_panel.compute(*args, fast=False)
    loop = fast.trajectory.loop
    reference = simulate(loop, np.zeros(8), ex3_panel.PANEL_HORIZON, n_points=401, rtol=1e-11, atol=1e-13)
    error_fast = np.abs(fast.trajectory.x - reference.x).max()
    error_slow = np.abs(slow.trajectory.x - reference.x).max()
    # the same tolerances (rtol 1e-6): the same order of error, both far below what the plot resolves
    assert error_fast <= max(3 * error_slow, 1e-6) and error_fast < 5e-4
    assert np.abs(fast.trajectory.x - slow.trajectory.x).max() < 5e-4
    # what the readout shows: the settling time (on the 0.01 s grid), V(0), and whether V is non-increasing
    assert fast.settling == slow.settling or abs(fast.settling - slow.settling) <= 0.0101
    assert fast.trajectory.V[0] == pytest.approx(slow.trajectory.V[0], rel=1e-12)
    tolerance = 1e-9 * max(fast.trajectory.V[0], 1.0)
    assert (fast.V_increase <= tolerance) == (slow.V_increase <= tolerance)


def test_ex3_results_are_kept_by_slider_values():
    a = ex3_panel.compute(30.0, 5.0, 100.0, 0.5, -0.5)
    assert ex3_panel.compute(30.0, 5.0, 100.0, 0.5, -0.5).trajectory is a.trajectory
    assert ex3_panel.compute(31.0, 5.0, 100.0, 0.5, -0.5).trajectory is not a.trajectory


# ------------------------------------------------------------------------------------------------
# Exercise 4
# ------------------------------------------------------------------------------------------------
FAULTS = [Fault("step", 2.5, 0.3), Fault("ramp", -1.5, 0.4), Fault("sinusoid", 4.0, 1.0), Fault("step", -5.0, 2.0),
          Fault("none", 0.0, 0.0)]


@needs_cc
@pytest.mark.parametrize("fault", FAULTS, ids=lambda f: f"{f.shape}-{f.size}-{f.onset}")
def test_ex4_compiled_lsoda_simulation_matches_dop853(fault):
    slow = simulate_dop853(pr_model(), VALUES, CONTROL, fault, (0.0, 0.0), (0.0, 0.0), 3.0)
    fast = simulate_lsoda(pr_model(), VALUES, CONTROL, fault, (0.0, 0.0), (0.0, 0.0), 3.0)
    np.testing.assert_array_equal(fast.t, slow.t)
    np.testing.assert_array_equal(fast.u_f, slow.u_f)
    np.testing.assert_allclose(fast.q, slow.q, rtol=0, atol=1e-8)
    np.testing.assert_allclose(fast.qd, slow.qd, rtol=0, atol=1e-7)
    np.testing.assert_allclose(fast.u, slow.u, rtol=0, atol=1e-5)  # u = K_P e - K_D qd + g: gains 200 and 40


@pytest.mark.parametrize("args", [(10.0, 2.5, 0.3, "step"), (25.0, -1.5, 0.4, "ramp"), (5.0, 4.0, 1.0, "sinusoid"),
                                  (50.0, -5.0, 2.0, "step")])
def test_ex4_fast_panel_result_matches_the_reference_path(args):
    fast, slow = ex4_fault.compute(*args), ex4_fault.compute(*args, fast=False)
    for name in ("u_f1", "theory"):
        np.testing.assert_array_equal(getattr(fast, name), getattr(slow, name))
    for name in ("r1", "r2"):
        np.testing.assert_allclose(getattr(fast, name), getattr(slow, name), rtol=0, atol=1e-6)
    assert ex4_fault.readout(fast) == ex4_fault.readout(slow)


def test_ex4_vectorized_momentum_terms_equal_the_loop():
    sim = ex4_fault.simulate_fault(Fault("sinusoid", 3.0, 0.5), t_final=0.5)
    terms = ex4_fault.momentum_terms()
    p, beta = terms.along_vectorized(sim.q, sim.qd, sim.u)
    p_loop, beta_loop = terms.along(sim.q, sim.qd, sim.u)
    np.testing.assert_allclose(p, p_loop, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(beta, beta_loop, rtol=1e-13, atol=1e-12)
    with pytest.raises(ValueError, match="shape"):
        terms.along_vectorized(sim.q, sim.qd, sim.u[:-1])


@pytest.mark.parametrize("fault", FAULTS + [Fault("ramp", 2.0, 0.5, rise=0.3), Fault("sinusoid", -1.0, 0.2, frequency=3.0)])
def test_fault_value_at_equals_value(fault):
    t = np.linspace(0.0, 3.0, 601)
    np.testing.assert_allclose([fault.value_at(tk) for tk in t], fault.value(t), rtol=0, atol=1e-15)


@needs_cc
def test_codegen_bind_rest_flat_gives_odeint_its_vector():
    import sympy as sp

    from helpers.robots.codegen import CompiledMatrix

    x, y, a = sp.symbols("x y a")
    f = CompiledMatrix(sp.Matrix([a * x + y, x * y]), ((x, y), (a,)))
    column, flat = f.bind_rest([2.0]), f.bind_rest([2.0], flat=True)
    first = flat([1.0, 3.0])
    assert first.shape == (2,) and column([1.0, 3.0]).shape == (2, 1)
    np.testing.assert_array_equal(first, [2.0 * 1.0 + 3.0, 1.0 * 3.0])
    np.testing.assert_array_equal(flat(np.array([2.0, 1.0])), [5.0, 2.0])
    np.testing.assert_array_equal(first, [5.0, 3.0])  # a new array each call: the first is kept
    with pytest.raises(ValueError, match="finite"):
        flat([1.0, np.nan])
    with pytest.raises(ValueError, match="argument 0 must be 2 numbers"):
        flat([1.0])


def test_an_artist_on_top_is_drawn_once_per_view_and_hides_what_moves_under_it(monkeypatch):
    import ipywidgets as widgets
    from matplotlib.legend import Legend

    from helpers.ui.panel import on_top

    def build(fig, r):
        ax = fig.add_subplot()
        ax.set(xlim=(0, 10), ylim=(0, 10))
        (line,) = ax.plot([0, 10], [r, r], lw=6, color="red")
        line.set_animated(True)
        ax.plot([], [], color="blue", label="a still blue line")
        on_top(ax.legend(loc="lower right", framealpha=1.0))
        return dict(axes=ax, line=line)

    x = widgets.FloatSlider(value=8.0, min=0, max=10, step=0.5)
    panel = Panel({"x": x}, lambda x: x, persistent_draw(build, lambda a, r: a["line"].set_ydata([r, r])), str,
                  alt="a horizontal red line at height x")
    panel.widget()
    assert_same_picture(panel)  # the line far above the legend: as a full render
    drawn = []
    original = Legend.draw
    monkeypatch.setattr(Legend, "draw", lambda self, renderer: (drawn.append(self), original(self, renderer))[1])
    legend = panel.figure.axes[0].get_legend()
    box = legend.legendPatch.get_window_extent(panel.figure.canvas.get_renderer())
    for value in (7.0, 6.5):
        x.value = value
    assert drawn == []  # kept as pixels, not drawn again
    x.value = 0.5  # the line passes under the legend: the legend's middle shows the legend, not red
    shown = pixels(panel.image.value)
    y = panel.figure.axes[0].transData.transform((0.0, 0.5))[1]
    assert box.y0 + 2 < y < box.y1 - 2
    row = shown.shape[0] - 1 - int(y)
    assert not (shown[row, int(box.x0) + 3:int(box.x1) - 3] == [255, 0, 0]).all(axis=1).any()
    assert (shown[row, 5:int(box.x0) - 5] == [255, 0, 0]).all(axis=1).any()  # and red beside it


def test_a_picture_key_skips_the_draw_when_the_picture_stays():
    panel = ex1_panel()
    panel.widget()
    image, calls = panel.image.value, []
    draw = panel.draw
    panel.draw = lambda fig, result: (calls.append(1), draw(fig, result))[1]
    panel.controls["m2"].value = 5.0  # a mass: the readout changes, the arm does not
    panel.controls["qd1"].value = -1.0
    assert calls == [] and panel.image.value is image
    panel.controls["q2"].value = 1.2  # a joint: the arm moves
    assert calls == [1] and panel.image.value != image
    assert_same_picture(panel)
