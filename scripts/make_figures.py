"""Redraw the exam's lost figures (Fig. 1, the 4R planar robot; Fig. 2, the PR robot) into book/_generated/."""
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from helpers.ui.drawing import (  # noqa: E402
    draw_angle, draw_axes_arrows, draw_base, draw_planar_arm, draw_pr_robot, planar_joint_positions,
)

OUT = Path(__file__).resolve().parents[1] / "book" / "_generated"


def figure_4r():
    q = np.array([0.35, 0.6, 0.45, -0.5])
    fig, ax = plt.subplots(figsize=(6, 4.6))
    draw_base(ax)
    draw_axes_arrows(ax, (0, 0), 0.7)
    draw_planar_arm(ax, q)
    pts = planar_joint_positions(q)
    angles = np.concatenate([[0.0], np.cumsum(q)])
    for i in range(4):
        ax.plot(*zip(pts[i], pts[i] + 0.55 * np.array([np.cos(angles[i]), np.sin(angles[i])])), ls=":", color="0.5", lw=1)
        draw_angle(ax, pts[i], angles[i], q[i], 0.35, f"$q_{i + 1}$")
    ax.annotate("", pts[-1] + 0.6 * np.array([np.cos(angles[-1]), np.sin(angles[-1])]), pts[-1],
                arrowprops=dict(arrowstyle="-|>", color="#b03a2e", lw=1.5, ls="--"))
    ax.annotate("pointing\ndirection $\\alpha$", pts[-1] + np.array([0.15, 0.25]), color="#b03a2e", fontsize=10)
    for i in range(4):
        mid = (pts[i] + pts[i + 1]) / 2
        ax.annotate("1 m", mid, xytext=(-6, 8), textcoords="offset points", fontsize=9, color="0.3")
    ax.set_aspect("equal")
    ax.set_xlim(-0.5, 3.6)
    ax.set_ylim(-0.4, 3.9)
    ax.axis("off")
    ax.set_title("Fig. 1: a 4R planar robot with unit links (DH angles $q_i$)")
    return fig


def figure_pr():
    fig, ax = plt.subplots(figsize=(5, 4.6))
    draw_pr_robot(ax, (0.9, 0.6), d_c2=0.55, l2=1.1, rail=(-0.5, 1.8))
    joint2 = np.array([0.0, -0.9])
    ax.plot(*zip(joint2, joint2 + [0.8, 0]), ls=":", color="0.5", lw=1)
    draw_angle(ax, joint2, 0.0, 0.6, 0.4, "")
    draw_axes_arrows(ax, (-0.9, 0.4), 0.45, labels=("$x_0$", ""), color="0.2")
    ax.annotate("", (-0.9, -0.05), (-0.9, 0.4), arrowprops=dict(arrowstyle="-|>", color="0.2"))
    ax.annotate("$z_0$", (-1.1, -0.05), fontsize=11)
    ax.set_aspect("equal")
    ax.set_xlim(-1.3, 1.6)
    ax.set_ylim(-1.9, 0.7)
    ax.axis("off")
    ax.set_title("Fig. 2: the PR planar robot under gravity")
    return fig


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    for name, make in [("fig1_4r_planar", figure_4r), ("fig2_pr_robot", figure_pr)]:
        fig = make()
        # Written beside and then renamed over the old file: two `make` runs at once (tests/pdf builds both
        # editions at the same time) never let a build read a half-written figure.
        partial = OUT / f".{name}.{os.getpid()}.svg"
        fig.savefig(partial, bbox_inches="tight")
        os.replace(partial, OUT / f"{name}.svg")
        plt.close(fig)
        print(f"wrote {OUT / (name + '.svg')}")


if __name__ == "__main__":
    main()
