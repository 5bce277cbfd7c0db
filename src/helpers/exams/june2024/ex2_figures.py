"""Figures of Exercise 2: the pointing scene, the simulation plots and the animation.

The scene is the arm (``helpers.ui.drawing``), the target, the pointing ray along alpha from the end
effector, and the dashed line of sight along alpha_d from the end effector to the target.
"""
from __future__ import annotations

import numpy as np
from matplotlib import animation
from matplotlib.figure import Figure

from helpers.ui.animation import animation_html
from helpers.ui.drawing import draw_base, draw_planar_arm, planar_joint_positions, update_planar_arm
from helpers.control.joint_range import JointRanges
from helpers.robots.planar import PlanarArm

RAY = dict(color="#b03a2e", lw=1.8, zorder=2)
SIGHT = dict(color="0.35", lw=1.2, ls="--", zorder=2)
TARGET = dict(marker="*", ms=16, color="#e67e22", mec="k", mew=0.6, ls="none", zorder=5)


def _ray(arm: PlanarArm, q, length: float) -> np.ndarray:
    p, alpha = planar_joint_positions(q, arm.lengths)[-1], float(np.sum(q))
    return np.array([p, p + length * np.array([np.cos(alpha), np.sin(alpha)])])


def draw_pointing_scene(ax, arm: PlanarArm, q, p_t, ray_length: float = 1.5, ghost_q=None):
    """Draw arm, target, pointing ray and line of sight; return the artists (for ``update_pointing_scene``)."""
    draw_base(ax)
    ghost = draw_planar_arm(ax, ghost_q, arm.lengths, color="0.6", alpha=0.45) if ghost_q is not None else None
    arm_artists = draw_planar_arm(ax, q, arm.lengths)
    (ray,) = ax.plot(*_ray(arm, q, ray_length).T, **RAY, label=r"pointing direction $\alpha$")
    p = planar_joint_positions(q, arm.lengths)[-1]
    (sight,) = ax.plot([p[0], p_t[0]], [p[1], p_t[1]], **SIGHT, label=r"line of sight $\alpha_d$")
    (target,) = ax.plot([p_t[0]], [p_t[1]], **TARGET, label="target $p_t$")
    ax.set_aspect("equal")
    return dict(arm=arm_artists, ghost=ghost, ray=ray, sight=sight, target=target, ray_length=ray_length)


def update_pointing_scene(artists, arm: PlanarArm, q, p_t):
    """Move the scene drawn by ``draw_pointing_scene`` to (q, p_t)."""
    update_planar_arm(artists["arm"], q, arm.lengths)
    artists["ray"].set_data(*_ray(arm, q, artists["ray_length"]).T)
    p = planar_joint_positions(q, arm.lengths)[-1]
    artists["sight"].set_data([p[0], p_t[0]], [p[1], p_t[1]])
    artists["target"].set_data([p_t[0]], [p_t[1]])


def plot_simulation(sim, ranges: JointRanges) -> Figure:
    """Three panels: e_r(t) against e_r(0) e^{-kt}; the joints scaled to their ranges; H(q(t)).

    Joint i is shown as (q_i - qbar_i)/(q_M,i - q_m,i), so that every range is [-1/2, 1/2].
    """
    fig = Figure(figsize=(11, 3.4), dpi=90, layout="constrained")
    ax_e, ax_q, ax_h = fig.subplots(1, 3)
    ax_e.plot(sim.t, sim.e_r, lw=2.5, label="simulated $e_r(t)$")
    ax_e.plot(sim.t, sim.e_r[0] * np.exp(-sim.k * sim.t), "k--", lw=1.2, label=r"$e_r(0)\,e^{-kt}$")
    ax_e.set(xlabel="t [s]", ylabel="$e_r$ [rad]", title="pointing error")
    ax_e.legend()
    scaled = (sim.q - ranges.q_mid) / ranges.width
    for i in range(scaled.shape[1]):
        ax_q.plot(sim.t, scaled[:, i], label=f"$q_{i + 1}$")
    ax_q.axhspan(-0.5, 0.5, color="0.5", alpha=0.1)
    for limit in (-0.5, 0.5):
        ax_q.axhline(limit, color="k", lw=0.8, ls=":")
    ax_q.set(xlabel="t [s]", ylabel=r"$(q_i - \bar q_i)/(q_{M,i} - q_{m,i})$",
             title="joints scaled to their ranges (limits $\\pm 1/2$)")
    ax_q.legend(ncol=2, fontsize=8)
    H = np.array([ranges.H(q) for q in sim.q])
    ax_h.plot(sim.t, H, color="C4")
    ax_h.axhline(1 / (8 * ranges.N), color="0.5", lw=0.8, ls=":", label="one joint at a limit")
    ax_h.set(xlabel="t [s]", ylabel="$H(q)$", title="joint-range objective")
    ax_h.legend(fontsize=8)
    return fig


def pointing_animation(sims, arm: PlanarArm, titles=None, frames: int = 40, dpi: int = 60):
    """A FuncAnimation of the arm pointing at the moving target, one panel per simulation in ``sims``.

    The runs must share their time samples; ``frames`` of them are shown.
    """
    sims = list(sims) if isinstance(sims, (list, tuple)) else [sims]
    titles = titles or [""] * len(sims)
    t = sims[0].t
    idx = np.linspace(0, t.size - 1, frames).round().astype(int)
    fig = Figure(figsize=(4.2 * len(sims), 4.4), dpi=dpi)
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.1, top=0.86, wspace=0.2)
    reach = sum(arm.lengths)
    pts = np.vstack([s.p_t for s in sims] + [[[-reach, -reach], [reach, reach]]])
    lo, hi = pts.min(axis=0) - 0.3, pts.max(axis=0) + 0.3
    scenes, labels = [], []
    for j, (sim, name) in enumerate(zip(sims, titles)):
        ax = fig.add_subplot(1, len(sims), j + 1)
        ax.plot(sim.p_t[:, 0], sim.p_t[:, 1], color="#e67e22", lw=0.8, ls=":")
        scenes.append(draw_pointing_scene(ax, arm, sim.q[0], sim.p_t[0], ray_length=2 * reach))
        ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), xlabel="$x_0$ [m]")
        ax.grid(alpha=0.3)
        if j == 0:
            ax.legend(loc="lower right", fontsize=7)
        ax.set_title(name, fontsize=10)
        labels.append(ax.text(0.03, 0.96, "", transform=ax.transAxes, va="top", fontsize=9))

    def frame(f):
        i = idx[f]
        for sim, scene, label in zip(sims, scenes, labels):
            update_pointing_scene(scene, arm, sim.q[i], sim.p_t[i])
            label.set_text(f"t = {sim.t[i]:4.1f} s\n$e_r$ = {sim.e_r[i]:+.3f} rad")
        return []

    frame(0)
    return animation.FuncAnimation(fig, frame, frames=len(idx), interval=120, blit=False)


def plain(text: str) -> str:
    """A title for a reader of text: the $ of inline math left out ("unwrapped $e_r(0) = -3.8$" -> "unwrapped e_r(0) = -3.8")."""
    return " ".join(text.replace("$", "").split())


def pointing_animation_html(sims, arm: PlanarArm, titles=None, frames: int = 40, dpi: int = 60):
    """``pointing_animation`` as the book's accessible player (``helpers.ui.animation``), with a text
    alternative that says what it shows."""
    sims = list(sims) if isinstance(sims, (list, tuple)) else [sims]
    anim = pointing_animation(sims, arm, titles, frames=frames, dpi=dpi)
    t = sims[0].t
    panels = "; ".join(f"panel {j + 1}: {plain(name)}" for j, name in enumerate(titles or []) if name)
    alt = (f"Animation, {frames} frames over t = {t[0]:g} to {t[-1]:g} s: the planar {len(arm.lengths)}R arm "
           f"turns its last link, the pointing ray, towards the target star, which moves along the dotted "
           f"path; the dashed line is the line of sight. Each frame shows t and the pointing error e_r."
           + (f" Side by side, {panels}." if panels else ""))
    return animation_html(anim, alt, label="the pointing animation")
