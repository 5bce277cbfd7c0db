"""3D drawing of a DH arm with its frames (matplotlib 3D), for the slider panel of Exercise 1.

The frames ^0T_i(q) come from ``dh.forward_kinematics``, lambdified once (``frames_function``);
drawing takes numbers only. Frame i is drawn at the origin O_i with x_i red, y_i green, z_i blue;
the links are segments O_{i-1} O_i, and a column under O_0 stands for a link that lies on the
axis of joint 1 (as link 1 of the exam's 3R).
"""
from __future__ import annotations

from typing import Callable

import numpy as np
import sympy as sp

from helpers.robots.dh import DHTable, forward_kinematics

AXIS_COLORS = ("#c0392b", "#27ae60", "#2e6fd8")


def frames_function(table: DHTable, params=()) -> Callable:
    """f(q, values) -> array (n+1, 4, 4) of the frames ^0T_0 = I, ^0T_1(q), ..., ^0T_n(q)."""
    params = tuple(params)
    T = forward_kinematics(table)
    f = sp.lambdify((table.q, params), [sp.eye(4)] + T, modules="numpy", cse=True)

    def frames(q, values=()):
        q = np.asarray(q, dtype=float).reshape(-1)
        if q.shape != (table.n,) or not np.all(np.isfinite(q)):
            raise ValueError(f"q must be {table.n} finite numbers, got {q}")
        return np.array([np.asarray(A, dtype=float) for A in f(q, [float(v) for v in values])])

    return frames


def draw_frame(ax, A: np.ndarray, length: float, label: str | None = None):
    """The three axes of the frame A (4x4) as coloured segments."""
    o = A[:3, 3]
    for k, color in enumerate(AXIS_COLORS):
        tip = o + length * A[:3, k]
        ax.plot(*zip(o, tip), color=color, lw=1.8)
    if label:
        ax.text(*(o + 0.25 * length), label, fontsize=9)


def draw_dh_arm(ax, frames: np.ndarray, axis_length: float = 0.12, column: float = 0.0) -> dict:
    """Links O_{i-1} O_i, joints, the frames, and an optional base column of height ``column`` under O_0.

    Returns the artists that move with q (for ``update_dh_arm``). The limits hold the arm in any
    configuration: they come from the lengths |O_{i-1} O_i|, constant for a DH arm.
    """
    if column > 0:
        ax.plot([0, 0], [0, 0], [-column, 0], color="#7f8c8d", lw=8, solid_capstyle="butt")
    (links,) = ax.plot([], [], [], color="#1f4e79", lw=5, solid_capstyle="round")
    (joints,) = ax.plot([], [], [], ls="none", marker="o", ms=6.5, mfc="white", mec="#1f4e79")
    frame_axes = [[ax.plot([], [], [], color=color, lw=1.8)[0] for color in AXIS_COLORS] for _ in frames]
    labels = [ax.text(0.0, 0.0, 0.0, f"{i}", fontsize=9) for i in range(len(frames))]
    ax.set_xlabel("$x_0$")
    ax.set_ylabel("$y_0$")
    ax.set_zlabel("$z_0$")
    artists = dict(axes=ax, links=links, joints=joints, frame_axes=frame_axes, labels=labels, axis_length=axis_length, column=column)
    update_dh_arm(artists, frames)
    return artists


def moving_artists(artists: dict) -> list:
    """The artists of ``draw_dh_arm`` that move with q."""
    return [artists["links"], artists["joints"], *(a for frame in artists["frame_axes"] for a in frame), *artists["labels"]]


def update_dh_arm(artists: dict, frames: np.ndarray) -> None:
    """Move the arm drawn by ``draw_dh_arm`` to new frames (and set limits that hold it in any configuration)."""
    from helpers.ui.panel import stepped

    O = frames[:, :3, 3]
    artists["links"].set_data_3d(O[:, 0], O[:, 1], O[:, 2])
    artists["joints"].set_data_3d(O[:-1, 0], O[:-1, 1], O[:-1, 2])
    length, column = artists["axis_length"], artists["column"]
    for A, lines, label in zip(frames, artists["frame_axes"], artists["labels"]):
        o = A[:3, 3]
        for k, line in enumerate(lines):
            tip = o + length * A[:3, k]
            line.set_data_3d(*zip(o, tip))
        label.set_position_3d(o + 0.25 * length)
    arm_length = float(np.linalg.norm(np.diff(O, axis=0), axis=1).sum())  # >= max |O_i| in any configuration
    reach = stepped(max(arm_length + length, column), steps=(1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0))
    ax = artists["axes"]
    low = max(column, 0.2 * reach)
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_zlim(-low, reach)
    ax.set_box_aspect((1, 1, (reach + low) / (2 * reach)))
