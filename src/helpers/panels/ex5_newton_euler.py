"""The worked instance of family ex5 (``notebooks/ex5_newton_euler.ipynb``) and its slider panel.

The instance: a spatial 2R arm on a turntable, joint 1 about the vertical z_0 (alpha_1 = pi/2, d_1),
joint 2 an elbow about a horizontal axis (a_2), cylinder links, gravity along -z_0. The panel's sliders
set q, qd and qdd; ``compute`` runs the numeric recursion (``robots.newton_euler.NewtonEuler``, no
sympy) and the frames of the arm; ``draw`` shows the arm in 3D with, at O_{i-1}, the force f_i (solid)
and the moment n_i (dashed) that link i-1 exerts on link i, rotated into frame 0; ``readout`` gives tau
the sizes of f_i and n_i, and f_1 in frame 0 (the force the base exerts on the arm).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import ipywidgets as widgets
import numpy as np

from helpers.exercises import newton_euler as F
from helpers.robots.newton_euler import NewtonEulerResult
from helpers.robots.serial_chain import Chain, Joint, robot
from helpers.ui.panel import Panel, persistent_draw

JOINTS = (Joint("R", 1, a=False, d=True), Joint("R", 0, a=True))
#: masses (kg), d_1, a_2 (m), d_c1, d_c2 (m), I_c1x, I_c1y, I_c2x, I_c2z (kg m^2): in the order of robot(...).params
VALUES = {"m1": 4.0, "m2": 2.5, "d1": 0.6, "a2": 0.8, "d_c1": 0.3, "d_c2": 0.4,
          "I_c1x": 0.12, "I_c1y": 0.02, "I_c2x": 0.01, "I_c2z": 0.13}
STATE = dict(q=(math.pi / 6, math.pi / 4), qd=(1.0, -0.8), qdd=(0.5, 1.2))
FORCE_SCALE = 0.01     # m of arrow per N
MOMENT_SCALE = 0.02    # m of arrow per N m
COLORS = {"f": "#d35400", "n": "#7d3c98"}


def example() -> F.Params:
    """The worked instance as a draw of the family."""
    R = robot(Chain(JOINTS, "cylinder"))
    values = tuple(VALUES[s.name] for s in R.params)
    return F.Params(JOINTS, "-z0", values, STATE["q"], STATE["qd"], STATE["qdd"])


@dataclass
class PanelResult:
    q: np.ndarray
    result: NewtonEulerResult
    frames: np.ndarray                  # ^0T_0, ..., ^0T_n
    forces: list[np.ndarray]            # f_i in frame 0
    moments: list[np.ndarray]           # n_i in frame 0


_frames = None


def _frames_function():
    global _frames
    if _frames is None:
        from helpers.ui.arm3d import frames_function

        R = F.robot(example())
        _frames = frames_function(R.table, R.lengths)
    return _frames


def compute(q1: float, q2: float, qd1: float, qd2: float, qdd1: float, qdd2: float) -> PanelResult:
    """The recursion at the slider values and the frames of the arm (numbers only)."""
    params = example()
    R = F.robot(params)
    res = F.numeric(JOINTS)((q1, q2), (qd1, qd2), (qdd1, qdd2), params.values, params.g_vector)
    lengths = [params.values[R.params.index(s)] for s in R.lengths]
    frames = _frames_function()((q1, q2), lengths)
    rot = [frames[i + 1][:3, :3] for i in range(2)]
    return PanelResult(np.array([q1, q2]), res, frames, [rot[i] @ res.f[i] for i in range(2)],
                       [rot[i] @ res.n[i] for i in range(2)])


def _build(fig, result: PanelResult) -> dict:
    from helpers.ui.arm3d import draw_dh_arm, moving_artists

    ax = fig.add_subplot(projection="3d")
    arm = draw_dh_arm(ax, result.frames, axis_length=0.12, column=0.3)
    arrows = {key: [ax.plot([], [], [], color=COLORS[key], lw=2.2, ls="-" if key == "f" else "--",
                            marker="o", markevery=[1], ms=4, label=label if i == 0 else None)[0]
                    for i in range(2)]
              for key, label in (("f", "force $f_i$ on link $i$"), ("n", "moment $n_i$ on link $i$"))}
    ax.legend(loc="upper left", fontsize=8, frameon=False)
    ax.view_init(elev=20, azim=-60)
    for artist in moving_artists(arm) + arrows["f"] + arrows["n"]:
        artist.set_animated(True)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.02, top=1.0)
    return dict(arm=arm, arrows=arrows)


def _update(artists: dict, result: PanelResult) -> None:
    from helpers.ui.arm3d import update_dh_arm

    update_dh_arm(artists["arm"], result.frames)
    for key, vectors, scale in (("f", result.forces, FORCE_SCALE), ("n", result.moments, MOMENT_SCALE)):
        for i, (line, v) in enumerate(zip(artists["arrows"][key], vectors)):
            start = result.frames[i][:3, 3]
            end = start + scale * v
            line.set_data_3d(*zip(start, end))


draw = persistent_draw(_build, _update)


def readout(result: PanelResult) -> str:
    res = result.result
    f = ", ".join(f"|f<sub>{i + 1}</sub>| = {np.linalg.norm(v):.2f} N" for i, v in enumerate(res.f))
    n = ", ".join(f"|n<sub>{i + 1}</sub>| = {np.linalg.norm(v):.3f} N m" for i, v in enumerate(res.n))
    base = ", ".join(f"{0.0 if abs(x) < 5e-4 else x:.2f}" for x in result.forces[0])
    return (f"τ = (<b>{res.tau[0]:.3f}</b>, <b>{res.tau[1]:.3f}</b>) N m; {f}; {n}; "
            f"f<sub>1</sub> in frame 0 = ({base}) N")


def picture_alt(result: PanelResult) -> str:
    res = result.result
    return (f"The 2R arm in 3D at q = ({result.q[0]:.2f}, {result.q[1]:.2f}) rad, its DH frames drawn at O_0, O_1, O_2; "
            f"at O_0 and O_1 the forces f_1, f_2 (orange arrows, {FORCE_SCALE * 100:g} cm per N: "
            f"{np.linalg.norm(res.f[0]):.1f} N and {np.linalg.norm(res.f[1]):.1f} N) and the moments n_1, n_2 "
            f"(dashed purple, {MOMENT_SCALE * 100:g} cm per N m: {np.linalg.norm(res.n[0]):.2f} and "
            f"{np.linalg.norm(res.n[1]):.2f} N m) that each link receives from the one before; "
            f"tau = ({res.tau[0]:.2f}, {res.tau[1]:.2f}) N m")


def build_panel() -> Panel:
    slider = lambda value, lo, hi, step, text, fmt=".2f": widgets.FloatSlider(  # noqa: E731
        value=value, min=lo, max=hi, step=step, description=text, readout_format=fmt)
    q, qd, qdd = STATE["q"], STATE["qd"], STATE["qdd"]
    controls = {  # angles in steps of pi/60 (3 degrees), so that pi/6 and pi/4 lie on the grid
        "q1": slider(q[0], -math.pi, math.pi, math.pi / 60, "q1 [rad]"),
        "q2": slider(q[1], -math.pi, math.pi, math.pi / 60, "q2 [rad]"),
        "qd1": slider(qd[0], -3.0, 3.0, 0.1, "q̇1 [rad/s]", ".1f"),
        "qd2": slider(qd[1], -3.0, 3.0, 0.1, "q̇2 [rad/s]", ".1f"),
        "qdd1": slider(qdd[0], -5.0, 5.0, 0.1, "q̈1 [rad/s²]", ".1f"),
        "qdd2": slider(qdd[1], -5.0, 5.0, 0.1, "q̈2 [rad/s²]", ".1f"),
    }
    return Panel(controls, compute, draw, readout, figsize=(5.5, 4.5), alt=picture_alt)
