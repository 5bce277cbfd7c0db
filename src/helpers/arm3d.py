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

from .dh import DHTable, forward_kinematics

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


def draw_dh_arm(ax, frames: np.ndarray, axis_length: float = 0.12, column: float = 0.0):
    """Links O_{i-1} O_i, joints, the frames, and an optional base column of height ``column`` under O_0."""
    O = frames[:, :3, 3]
    if column > 0:
        ax.plot([0, 0], [0, 0], [-column, 0], color="#7f8c8d", lw=8, solid_capstyle="butt")
    ax.plot(O[:, 0], O[:, 1], O[:, 2], color="#1f4e79", lw=5, solid_capstyle="round")
    ax.scatter(O[:-1, 0], O[:-1, 1], O[:-1, 2], s=40, c="white", edgecolors="#1f4e79", depthshade=False)
    for i, A in enumerate(frames):
        draw_frame(ax, A, axis_length, f"{i}")
    reach = max(float(np.max(np.abs(O))), column, axis_length) * 1.15
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_zlim(-max(column, 0.2 * reach), reach)
    ax.set_xlabel("$x_0$")
    ax.set_ylabel("$y_0$")
    ax.set_zlabel("$z_0$")
    ax.set_box_aspect((1, 1, (reach + max(column, 0.2 * reach)) / (2 * reach)))
