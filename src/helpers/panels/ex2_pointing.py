"""Slider panels of Exercise 2 (``helpers.ui.panel.Panel``): the second case and the nominal case.

``compute`` functions evaluate lambdified functions only (about 0.2 ms); ``draw`` redraws the arm at
q0, a grey ghost of the arm a short time ``GHOST_DT`` later under the command, the target and the
pointing line; ``readout`` prints the key numbers.
"""
from __future__ import annotations

import ipywidgets as widgets
import numpy as np

from helpers.exams.june2024.ex2 import BETA, K, P_T_SECOND, PD_T, Q0, nominal_case
from helpers.exams.june2024.ex2_figures import draw_pointing_scene, update_pointing_scene
from helpers.exams.june2024.ex2 import EXAM_RANGES
from helpers.ui.drawing import update_planar_arm
from helpers.ui.panel import Panel, on_top, persistent_draw
from helpers.control.pointing import PointingTask, qd_feedback

#: The ghost arm shows q0 + qd * GHOST_DT: where the command takes the arm in a short time.
GHOST_DT = 0.15


def _vector(x) -> str:
    return "(" + ", ".join(f"{round(v, 4) + 0.0:.4f}" for v in np.ravel(x)) + ")"


def second_case_compute(task: PointingTask, beta, k, p_tx, p_ty, v_tx, v_ty, wrap=True, ranges=EXAM_RANGES):
    """Eq. (10) at q0 for a target at (p_tx, p_ty) moving at (v_tx, v_ty)."""
    p_t, pd_t = np.array([p_tx, p_ty]), np.array([v_tx, v_ty])
    e_r = task.error(Q0, p_t, wrap)
    qd = qd_feedback(task, ranges, Q0, p_t, pd_t, k, beta, e_r=e_r)
    return dict(q=Q0, p_t=p_t, pd_t=pd_t, alpha_d=task.alpha_d(Q0, p_t), e_r=e_r, J_r=task.J_r(Q0, p_t), qd=qd,
                e_r_dot=float(task.J_r(Q0, p_t) @ qd - task.J_alpha_d(Q0, p_t) @ pd_t), k=k)


def nominal_compute(task: PointingTask, d, beta, ranges=EXAM_RANGES):
    """Eq. (9) at q0 with the target pointed at, at distance d (J_alpha_d pd_t = 0 there)."""
    p_t, feedforward, J_r, qd = nominal_case(task, d, beta, ranges)
    return dict(q=Q0, p_t=p_t, pd_t=PD_T, J_r=J_r, qd=qd, feedforward=feedforward, d=d)


def _build_case(arm, fig, result) -> dict:
    """The pointing scene with the ghost arm and the target velocity, on fixed axes (built once)."""
    ax = fig.add_subplot()
    q, p_t = result["q"], result["p_t"]
    scene = draw_pointing_scene(ax, arm, q, p_t, ray_length=2.0, ghost_q=q + GHOST_DT * result["qd"])
    velocity = ax.annotate("", p_t + 0.5 * result["pd_t"], p_t, arrowprops=dict(arrowstyle="-|>", color="#e67e22", lw=1.5))
    ax.set(xlim=(-2.2, 5.2), ylim=(-1.0, 5.0), xlabel="$x_0$ [m]", ylabel="$y_0$ [m]")
    ax.grid(alpha=0.3)
    on_top(ax.legend(loc="lower right", fontsize=7))  # over the moving artists, kept as pixels (Panel.render_png)
    moving = [*scene["arm"], *scene["ghost"], scene["ray"], scene["sight"], scene["target"], velocity]
    for artist in moving:
        artist.set_animated(True)  # drawn over the kept axes (see Panel.render_png)
    fig.tight_layout()
    return dict(axes=ax, scene=scene, velocity=velocity)


def _update_case(arm, artists, result) -> None:
    q, p_t = result["q"], result["p_t"]
    update_pointing_scene(artists["scene"], arm, q, p_t)
    update_planar_arm(artists["scene"]["ghost"], q + GHOST_DT * result["qd"], arm.lengths)
    artists["velocity"].xy = p_t + 0.5 * result["pd_t"]
    artists["velocity"].set_position(p_t)


def case_drawing(arm):
    """draw(fig, result) for a panel of this arm: the scene built once, then moved (``persistent_draw``)."""
    return persistent_draw(lambda fig, r: _build_case(arm, fig, r), lambda artists, r: _update_case(arm, artists, r))


def second_case_readout(result) -> str:
    return (
        f"alpha_d = {result['alpha_d']:.4f} rad, e_r = {result['e_r']:.4f} rad<br>"
        f"J_r = {_vector(result['J_r'])}<br>"
        f"qd = {_vector(result['qd'])} rad/s<br>"
        f"check: e_r_dot = J_r qd - J_alpha_d pd_t = {result['e_r_dot']:.4f} = -k e_r = {-result['k'] * result['e_r']:.4f}"
    )


def nominal_readout(result) -> str:
    return (
        f"d = {result['d']:.2f} m, J_alpha_d pd_t = {round(result['feedforward'], 4) + 0.0:.4f}<br>"
        f"J_r(d) = {_vector(result['J_r'])}<br>"
        f"qd_H = {_vector(result['qd'])} rad/s"
    )


def case_alt(result) -> str:
    """What a panel's picture shows, as text (its alt): the arm at q0, its ghost under the command, the target."""
    p_t, qd = result["p_t"], result["qd"]
    return (f"The planar 4R arm at q0 with its pointing ray, a grey ghost of the arm {GHOST_DT:g} s later under "
            f"the command qd = {_vector(qd)} rad/s, and the target star at ({p_t[0]:.2f}, {p_t[1]:.2f}) m with "
            f"its velocity arrow; the dashed line is the line of sight.")


def _slider(value, lo, hi, step, label):
    return widgets.FloatSlider(value=value, min=lo, max=hi, step=step, description=label,
                               readout_format=".2f", layout=widgets.Layout(width="300px"))


def second_case_panel(task: PointingTask) -> Panel:
    """Sliders beta, k, p_tx, p_ty, the target velocity and the wrapping of e_r, for eq. (10) at q0."""
    controls = dict(
        beta=_slider(BETA, 0.0, 40.0, 0.5, "β"),
        k=_slider(K, 0.0, 2.0, 0.05, "k"),
        p_tx=_slider(P_T_SECOND[0], -2.0, 5.0, 0.05, "p_tx [m]"),
        p_ty=_slider(P_T_SECOND[1], -1.0, 5.0, 0.05, "p_ty [m]"),
        v_tx=_slider(PD_T[0], -2.0, 2.0, 0.1, "ṗ_tx [m/s]"),
        v_ty=_slider(PD_T[1], -2.0, 2.0, 0.1, "ṗ_ty [m/s]"),
        wrap=widgets.Checkbox(value=False, description="wrap e_r to (-π, π]"),
    )
    return Panel(controls, lambda **v: second_case_compute(task, **v), case_drawing(task.arm),
                 second_case_readout, figsize=(5.2, 4.2), dpi=72, alt=case_alt)


def nominal_panel(task: PointingTask) -> Panel:
    """Sliders d and beta for the nominal case, eq. (9) at q0."""
    controls = dict(d=_slider(1.0, 0.05, 3.0, 0.05, "d [m]"), beta=_slider(BETA, 0.0, 40.0, 0.5, "β"))
    return Panel(controls, lambda **v: nominal_compute(task, **v), case_drawing(task.arm),
                 nominal_readout, figsize=(5.2, 4.2), dpi=72, alt=case_alt)
