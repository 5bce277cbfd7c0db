"""Exercise 3 figures: simulated motions, the Vdot check, the gravity comparison and an arm animation."""
from __future__ import annotations

import numpy as np
from matplotlib import animation
from matplotlib.figure import Figure

from helpers.ui.animation import animation_html
from helpers.ui.drawing import draw_base, draw_planar_arm, update_planar_arm
from helpers.control.elastic_sim import Trajectory

COLORS = ("#1f4e79", "#b03a2e", "#2e7d32", "#6a1b9a")


def plot_runs(runs: list[Trajectory], labels: list[str]) -> Figure:
    """Three rows: q_i and theta_i against theta_d; V(t) and the position error (log scales); over the first
    2 s, Vdot as claimed against np.gradient of V, and their difference."""
    fig = Figure(figsize=(9, 7.5), dpi=80)
    axes = fig.subplots(3, 2)
    for run, label, color in zip(runs, labels, COLORS):
        for i in range(2):
            axes[0, i].plot(run.t, run.q[:, i], color=color, label=label)
            axes[0, i].plot(run.t, run.theta[:, i], color=color, ls="--", lw=1)
        axes[1, 0].semilogy(run.t, np.maximum(run.V, 1e-14), color=color, label=label)
        axes[1, 1].semilogy(run.t, np.maximum(run.error(), 1e-14), color=color)
        axes[2, 0].plot(run.t, run.V_dot, color=color, lw=2, alpha=0.5)
        axes[2, 0].plot(run.t, np.gradient(run.V, run.t, edge_order=2), color="k", ls=":", lw=1)
        axes[2, 1].semilogy(run.t, np.maximum(np.abs(np.gradient(run.V, run.t, edge_order=2) - run.V_dot), 1e-16), color=color)
    for i in range(2):
        axes[0, i].axhline(runs[0].loop.theta_d[i], color="0.3", ls=":", lw=1)
        axes[0, i].set_title(rf"$q_{i + 1}$ (solid), $\theta_{i + 1}$ (dashed), $\theta_{{d{i + 1}}}$ (dotted)", fontsize=10)
    axes[0, 0].legend(fontsize=8)
    axes[1, 0].set_title("$V(t)$", fontsize=10)
    axes[1, 1].set_title(r"$\max_i(|q_i-\theta_{di}|, |\theta_i-\theta_{di}|)$ [rad]", fontsize=10)
    axes[2, 0].set_title(r"$-\dot\theta^T K_D \dot\theta$ (colour) and np.gradient of $V$ (black dots)", fontsize=10)
    axes[2, 1].set_title(r"$|$np.gradient$(V) + \dot\theta^T K_D\dot\theta|$", fontsize=10)
    for ax in axes[2]:
        ax.set_xlim(0, 2)  # the fast start, where Vdot is large
    for ax in axes.flat:
        ax.set_xlabel("t [s]", fontsize=9)
    fig.tight_layout()
    return fig


def plot_gravity(plain: Trajectory, compensated: Trajectory, q_d) -> Figure:
    """Link positions under gravity: plain PD (theta_d = q_d) against PD + g(q_d) with theta_d = q_d + K^{-1} g(q_d)."""
    fig = Figure(figsize=(9, 3.2), dpi=80)
    axes = fig.subplots(1, 2, sharey=True)
    for ax, run, title in zip(axes, (plain, compensated), ("plain PD, $\\theta_d = q_d$", "PD + $g(q_d)$, $\\theta_d = q_d + K^{-1}g(q_d)$")):
        for i, color in enumerate(COLORS[:2]):
            ax.plot(run.t, run.q[:, i], color=color, label=f"$q_{i + 1}$")
            ax.axhline(q_d[i], color=color, ls=":", lw=1)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("t [s]")
    axes[0].set_ylabel("rad")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    return fig


def animate_arm(run: Trajectory, lengths, frames: int = 40, dpi: int = 70) -> animation.FuncAnimation:
    """The links (q, solid) and the motors (theta, faint) of the 2R arm moving to theta_d."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(4, 4), dpi=dpi)
    reach = float(np.sum(lengths)) * 1.1
    ax.set(xlim=(-reach, reach), ylim=(-reach, reach), aspect="equal")
    ax.set_axis_off()
    draw_base(ax, size=0.08)
    draw_planar_arm(ax, run.loop.theta_d, lengths, color="0.7", alpha=0.5)
    motors = draw_planar_arm(ax, run.theta[0], lengths, color="#b03a2e", alpha=0.35)
    links = draw_planar_arm(ax, run.q[0], lengths)
    clock = ax.text(0.02, 0.95, "", transform=ax.transAxes)
    index = np.linspace(0, len(run.t) - 1, frames).astype(int)

    def frame(k):
        i = index[k]
        update_planar_arm(motors, run.theta[i], lengths)
        update_planar_arm(links, run.q[i], lengths)
        clock.set_text(f"t = {run.t[i]:.2f} s")
        return (*motors, *links, clock)

    anim = animation.FuncAnimation(fig, frame, frames=frames, interval=100, blit=True)
    plt.close(fig)
    return anim


def animate_arm_html(run: Trajectory, lengths, frames: int = 40, dpi: int = 70):
    """``animate_arm`` as the book's accessible player (``helpers.ui.animation``), with a text alternative
    that says what it shows."""
    anim = animate_arm(run, lengths, frames=frames, dpi=dpi)
    fmt = lambda v: "(" + ", ".join(f"{x:.2f}" for x in v) + ") rad"  # noqa: E731
    alt = (f"Animation, {frames} frames over t = {run.t[0]:g} to {run.t[-1]:g} s: the elastic 2R arm moves from "
           f"q = {fmt(run.q[0])} to q = {fmt(run.q[-1])}; the links are drawn solid, the motor positions theta "
           f"faint red, and the goal theta_d = {fmt(run.loop.theta_d)} light grey. The clock shows t.")
    return animation_html(anim, alt, label="the arm animation")
