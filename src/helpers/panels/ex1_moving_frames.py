"""The panel of ``notebooks/ex1_moving_frames.ipynb``: M(q) and T(q, q̇) of the June 2024 3R arm for
uniform cylinders, with the arm and its DH frames in 3D (numbers only: sympy ran once, in
``numeric_functions``)."""
from __future__ import annotations

from functools import lru_cache

import ipywidgets as widgets
import numpy as np
import sympy as sp

from helpers.exams.june2024.ex1 import PARAMS, TABLE, cylinder_values, d_c1, derivation, q, qd
from helpers.ui.panel import Panel, persistent_draw


@lru_cache(maxsize=1)
def numeric_functions():
    """(M_num(q, values), T_num(q, qd, values), frames(q, values)): lambdified once."""
    from helpers.ui.arm3d import frames_function

    d = derivation()
    T_f = sp.lambdify((q, qd, PARAMS), d.T, modules="numpy", cse=True)
    frames = frames_function(TABLE, PARAMS)

    def vector(values):
        return [float(values[p]) for p in PARAMS]

    def M_num(qv, values):
        return d.model.M_num(qv, vector(values))

    def T_num(qv, qdv, values):
        return float(T_f(np.asarray(qv, dtype=float), np.asarray(qdv, dtype=float), vector(values)))

    return M_num, T_num, lambda qv, values: frames(qv, vector(values))


def panel_compute(q2=0.6, q3=-1.0, m1=4.0, m2=3.0, m3=2.0, a2=0.5, a3=0.4, qd1=1.0, qd2=0.5, qd3=-0.5,
                  q1=np.pi / 6):
    """Slider callback: M(q) and T(q, qd) for uniform cylinders (``cylinder_values``) and the frames."""
    values = cylinder_values((m1, m2, m3), (a2, a3))
    M_num, T_num, frames = numeric_functions()
    qv, qdv = np.array([q1, q2, q3]), np.array([qd1, qd2, qd3])
    M = M_num(qv, values)
    return {"q": qv, "qd": qdv, "M": M, "T": T_num(qv, qdv, values), "frames": frames(qv, values),
            "column": 2 * values[d_c1]}


def _panel_build(fig, result) -> dict:
    """The 3D axes, the arm and its frames, made once; the moving artists drawn over the kept axes."""
    from helpers.ui.arm3d import LENGTH_SLIDER_REACH_STEPS, draw_dh_arm, moving_artists

    ax = fig.add_subplot(projection="3d")
    artists = draw_dh_arm(ax, result["frames"], axis_length=0.12, column=result["column"],
                          reach_steps=LENGTH_SLIDER_REACH_STEPS)  # the a2, a3 sliders: few new boxes
    ax.view_init(elev=20, azim=-60)
    for artist in moving_artists(artists):
        artist.set_animated(True)  # see Panel.render_png
    return artists


def _panel_update(artists, result) -> None:
    from helpers.ui.arm3d import update_dh_arm

    update_dh_arm(artists, result["frames"])


def panel_draw(fig, result):
    """The arm at q with its DH frames, in 3D (built on the first draw of ``fig``, then moved)."""
    _panel_drawing(fig, result)


_panel_drawing = persistent_draw(_panel_build, _panel_update)


def _panel_picture_key(result) -> tuple:
    """What the picture shows: the frames and the column (the masses and q-dots change the readout only)."""
    return result["frames"].tobytes(), float(result["column"])


panel_draw.picture_key = _panel_picture_key  # see ui.panel.Panel: a mass or q-dot slider sends no new picture


def panel_alt(result) -> str:
    """What the panel's picture shows, as text (its alt): the 3R arm in 3D at the sliders' q."""
    q1_, q2_, q3_ = (float(v) for v in result["q"])
    n = len(result["frames"])
    return (f"3D drawing of the 3R arm at q = ({q1_:.2f}, {q2_:.2f}, {q3_:.2f}) rad, on its base column: the links, "
            f"the joints and the DH frames 0 to {n - 1}, each with its x, y, z axes.")


def panel_readout(result) -> str:
    M, qdv = result["M"], result["qd"]
    rows = "".join("<tr>" + "".join(f"<td>{x:8.4f}</td>" for x in row) + "</tr>" for row in M)
    return (f"<b>M(q)</b> [kg m²]<table>{rows}</table>"
            f"<b>T</b> = {result['T']:.4f} J &nbsp; (½ q̇ᵀ M q̇ = {0.5 * qdv @ M @ qdv:.4f} J)")


def _slider(value, lo, hi, step, description):
    return widgets.FloatSlider(value=value, min=lo, max=hi, step=step, description=description,
                               readout_format=".2f", layout=widgets.Layout(width="260px"))


def build_panel() -> Panel:
    """The sliders q2, q3, the masses, the lengths a2, a3 and the joint rates, and the panel on them."""
    controls = {
        "q2": _slider(0.6, -3.15, 3.15, 0.05, "q2 [rad]"), "q3": _slider(-1.0, -3.15, 3.15, 0.05, "q3 [rad]"),
        "m1": _slider(4.0, 0.5, 10, 0.1, "m1 [kg]"), "m2": _slider(3.0, 0.5, 10, 0.1, "m2 [kg]"),
        "m3": _slider(2.0, 0.5, 10, 0.1, "m3 [kg]"),
        "a2": _slider(0.5, 0.1, 1.0, 0.01, "a2 [m]"), "a3": _slider(0.4, 0.1, 1.0, 0.01, "a3 [m]"),
        "qd1": _slider(1.0, -2, 2, 0.1, "q̇1 [rad/s]"), "qd2": _slider(0.5, -2, 2, 0.1, "q̇2 [rad/s]"),
        "qd3": _slider(-0.5, -2, 2, 0.1, "q̇3 [rad/s]"),
    }
    return Panel(controls, panel_compute, panel_draw, panel_readout, figsize=(5.5, 4.5), dpi=70, alt=panel_alt)
