"""The worked task-priority example and its slider panel: the secondary target and the gain k.

The example (``EXAMPLE``): a planar 3R arm, l = (1.0, 0.8, 0.6) m, at q = (pi/6, pi/3, -pi/4), whose
primary task is the end-effector position (reference p_d, moving with pd_d) and whose secondary task
is the position of the wrist (the origin of DH frame 2, joint 3's centre), towards a fixed target
x_2d. The null space of J_1 has one direction and the secondary task two components, so the
secondary residual is not zero in general: the panel shows the commanded secondary velocity xd_2
and the one realized, J_2 qd, at the wrist.

``compute`` runs only lambdified numbers and numpy (``control.task_priority``), never sympy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import ipywidgets as widgets
import numpy as np

from helpers.control.task_priority import PlanarTasks, TaskPriority, planar_tasks, task_priority
from helpers.ui.drawing import draw_base, planar_joint_positions
from helpers.ui.panel import Panel, persistent_draw

EXAMPLE = dict(n=3, lengths=(1.0, 0.8, 0.6), q=(math.pi / 6, math.pi / 3, -math.pi / 4), frame=2,
               p_d=(0.6, 1.9), pd_d=(0.2, -0.1), x2_d=(0.2, 1.6), k=2.0)
#: The arrows of the picture: a velocity v is drawn as the segment from its point to point + ARROW v.
ARROW = 0.4


def tasks() -> PlanarTasks:
    return planar_tasks(EXAMPLE["n"], EXAMPLE["lengths"], "point", EXAMPLE["frame"])


@dataclass
class PanelResult:
    q: np.ndarray
    points: np.ndarray           # base, joints, end effector (numpy geometry)
    x2_d: np.ndarray
    k: float
    xd1: np.ndarray
    xd2: np.ndarray
    solution: TaskPriority
    J2qd: np.ndarray             # the secondary velocity realized


def compute(x2d_x: float, x2d_y: float, k: float) -> PanelResult:
    """The task-priority solution of the example for the secondary target (x2d_x, x2d_y) and the gain k."""
    t = tasks()
    q = np.array(EXAMPLE["q"])
    x2_d = np.array([x2d_x, x2d_y], dtype=float)
    xd1, xd2 = t.task_velocities(q, EXAMPLE["p_d"], EXAMPLE["pd_d"], x2_d, k)
    J1, J2 = t.J1(q), t.J2(q)
    solution = task_priority(J1, J2, xd1, xd2)
    return PanelResult(q, planar_joint_positions(q, EXAMPLE["lengths"]), x2_d, float(k), xd1, xd2, solution,
                       J2 @ solution.qd)


def _build(fig, result: PanelResult) -> dict:
    ax = fig.add_subplot()
    draw_base(ax)
    pts = result.points
    ax.plot(pts[:, 0], pts[:, 1], color="#1f4e79", lw=5, solid_capstyle="round", zorder=3)
    ax.plot(pts[:-1, 0], pts[:-1, 1], marker="o", ms=9, mfc="white", mec="#1f4e79", mew=2, ls="none", zorder=4)
    for i, (x, y) in enumerate(pts[:-1], start=1):
        ax.annotate(f"$q_{i}$", (x, y), xytext=(8, -14), textcoords="offset points", fontsize=10)
    p_d = np.array(EXAMPLE["p_d"])
    ax.plot([p_d[0]], [p_d[1]], marker="*", ms=15, color="#e67e22", mec="k", mew=0.6, ls="none", label="$p_d$")
    artists = dict(axes=ax)
    (artists["target"],) = ax.plot([], [], marker="D", ms=9, color="#7d3c98", mec="k", mew=0.6, ls="none",
                                   label=r"target $x_{2d}$")
    (artists["xd2"],) = ax.plot([], [], color="#7d3c98", lw=2.5, label=r"commanded $\dot x_2$")
    (artists["J2qd"],) = ax.plot([], [], color="#27ae60", lw=2.5, ls="--", label=r"realized $J_2\dot q$")
    (artists["xd1"],) = ax.plot([], [], color="#e67e22", lw=2.5, label=r"$\dot x_1 = J_1\dot q$")
    for a in ("target", "xd2", "J2qd", "xd1"):
        artists[a].set_animated(True)
    ax.set(xlim=(-0.6, 2.0), ylim=(-0.4, 2.4), xlabel="$x_0$ [m]", ylabel="$y_0$ [m]", aspect="equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    return artists


def _segment(start, velocity):
    end = start + ARROW * velocity
    return [start[0], end[0]], [start[1], end[1]]


def _update(artists: dict, result: PanelResult) -> None:
    wrist, ee = result.points[EXAMPLE["frame"]], result.points[-1]
    artists["target"].set_data([result.x2_d[0]], [result.x2_d[1]])
    artists["xd2"].set_data(*_segment(wrist, result.xd2))
    artists["J2qd"].set_data(*_segment(wrist, result.J2qd))
    artists["xd1"].set_data(*_segment(ee, result.xd1))


draw = persistent_draw(_build, _update)


def readout(result: PanelResult) -> str:
    s = result.solution
    qd = ", ".join(f"{x:.4f}" for x in s.qd)
    return (f"q&#775; = ({qd}) rad/s; secondary residual ‖r<sub>2</sub>‖ = <b>{s.residual_norm:.4f} m/s</b>; "
            f"rank J<sub>2</sub>P<sub>1</sub> = {s.rank} of {s.full_rank}: "
            f"{'algorithmically singular' if s.singular else 'regular'}")


def picture_alt(result: PanelResult) -> str:
    v, w = result.xd2, result.J2qd
    return (f"The 3R arm at q = (30, 60, -45) degrees with the end-effector reference p_d = (0.6, 1.9) m and the "
            f"secondary target ({result.x2_d[0]:.2f}, {result.x2_d[1]:.2f}) m; at the wrist the commanded velocity "
            f"({v[0]:.2f}, {v[1]:.2f}) m/s and the realized one ({w[0]:.2f}, {w[1]:.2f}) m/s, at the end effector "
            f"its velocity ({result.xd1[0]:.2f}, {result.xd1[1]:.2f}) m/s, drawn {ARROW:g} s long.")


def build_panel() -> Panel:
    slider = lambda value, lo, hi, step, text: widgets.FloatSlider(  # noqa: E731
        value=value, min=lo, max=hi, step=step, description=text, readout_format=".2f")
    controls = {
        "x2d_x": slider(EXAMPLE["x2_d"][0], -0.5, 1.5, 0.05, "x_2d,x [m]"),
        "x2d_y": slider(EXAMPLE["x2_d"][1], 0.0, 2.0, 0.05, "x_2d,y [m]"),
        "k": slider(EXAMPLE["k"], 0.0, 10.0, 0.5, "k [1/s]"),
    }
    return Panel(controls, compute, draw, readout, figsize=(5.0, 4.5), alt=picture_alt)
