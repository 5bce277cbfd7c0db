"""3D drawing of a DH arm with its frames (matplotlib 3D), for the slider panel of Exercise 1 and the
figures of the practice family ex1 (pages and exam PDFs).

The frames ^0T_i(q) come from ``dh.forward_kinematics``, lambdified once (``frames_function``);
drawing takes numbers only. As in a printed exam figure, frame i is drawn at its origin O_i with
the axes x_i (red) and z_i (blue), each labelled at its tip ($x_i$, $z_i$), and y_i as a thin
green segment without a label; the links are thick segments O_{i-1} O_i, the joints circles, and a
column under O_0 stands for a link that lies on the axis of joint 1 (as link 1 of the exam's 3R).
Frames whose origins coincide (a_i = d_i = 0) are drawn with longer axes, one step per frame
already at that origin, so that their labels do not overlap.

Two ways to set the limits (``fit``):

- ``"reach"`` (the panel): a box that holds the arm in any configuration, from the lengths
  |O_{i-1} O_i| (constant for a DH arm), so that a slider never moves the axes;
- ``"tight"`` (a still figure): the box of what is drawn at this q, with equal scales, no axes
  panes or ticks, so that the arm fills the picture.
"""
from __future__ import annotations

from typing import Callable

import numpy as np
import sympy as sp

from helpers.robots.dh import DHTable, forward_kinematics

AXIS_COLORS = ("#c0392b", "#27ae60", "#2e6fd8")
LABELLED = (0, 2)                    # x_i and z_i carry a label; y_i is drawn thin
FITS = ("reach", "tight")
#: A frame that shares its origin with k earlier frames has axes (1 + STACK_STEP k) times longer.
STACK_STEP = 0.6
#: Frames closer than this fraction of the arm's size share an origin (for the stacking above).
SAME_ORIGIN = 1e-6
#: A still figure's box: margin around what is drawn, and the smallest side relative to the largest.
MARGIN, MIN_SIDE = 0.06, 0.35
#: How much a still figure's box is enlarged in its axes (matplotlib leaves room for panes and ticks).
TIGHT_ZOOM = 1.2
#: The same for the panel's box, which keeps its ticks.
REACH_ZOOM = 1.3
#: The box of ``fit="reach"`` ends at one of these times 10^k (``reach_steps``).
REACH_STEPS = (1.0, 1.1, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0)
#: Fewer steps, for a panel with a link-length slider: each new box redraws the 3D axes (about 40 ms), and
#: Exercise 1's a2 crossed three steps of REACH_STEPS in the bench's 50 moves (30 ms missed at p95); the
#: price is a box up to 1.5 times the arm's reach.
LENGTH_SLIDER_REACH_STEPS = (1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0)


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
    """The three axes of the frame A (4x4) as coloured segments, x and z labelled with ``label`` as index."""
    o = A[:3, 3]
    for k, color in enumerate(AXIS_COLORS):
        tip = o + length * A[:3, k]
        ax.plot(*zip(o, tip), color=color, lw=1.8 if k in LABELLED else 0.9)
        if label is not None and k in LABELLED:
            ax.text(*tip, f"${'xyz'[k]}_{{{label}}}$", color=color, fontsize=9)


def arm_size(frames: np.ndarray) -> float:
    """sum_i |O_{i-1} O_i|: constant for a DH arm, and >= max_i |O_i| in any configuration."""
    O = np.asarray(frames)[:, :3, 3]
    return float(np.linalg.norm(np.diff(O, axis=0), axis=1).sum())


def axis_lengths(frames: np.ndarray, length: float) -> np.ndarray:
    """The axis length of each frame: ``length``, times (1 + STACK_STEP k) for a frame whose origin
    coincides with those of k earlier frames."""
    O = np.asarray(frames)[:, :3, 3]
    tol = SAME_ORIGIN * max(1.0, arm_size(frames))
    stacked = [sum(np.linalg.norm(O[i] - O[j]) <= tol for j in range(i)) for i in range(len(O))]
    return length * (1.0 + STACK_STEP * np.array(stacked, dtype=float))


def draw_dh_arm(ax, frames: np.ndarray, axis_length: float | None = 0.12, column: float = 0.0,
                fit: str = "reach", reach_steps=REACH_STEPS) -> dict:
    """Links O_{i-1} O_i, joints, the frames (x_i, z_i labelled), and an optional base column of
    height ``column`` under O_0. ``axis_length=None`` takes a quarter of the arm's size (at least
    a fifth of the column).

    Returns the artists that move with q (for ``update_dh_arm``). With ``fit="reach"`` the limits
    hold the arm in any configuration; with ``fit="tight"`` they hold what is drawn at these frames
    (a still figure: no panes, ticks or grid). The reach box ends at one of ``reach_steps`` times 10^k.
    """
    if fit not in FITS:
        raise ValueError(f"fit must be one of {FITS}, got {fit!r}")
    frames = np.asarray(frames, dtype=float)
    if frames.ndim != 3 or frames.shape[1:] != (4, 4) or not np.all(np.isfinite(frames)):
        raise ValueError(f"frames must be finite 4x4 matrices, got an array of shape {frames.shape}")
    if not column >= 0:
        raise ValueError(f"column must be >= 0, got {column}")
    if axis_length is None:
        axis_length = max(0.25 * arm_size(frames), 0.2 * column, 0.05)
    if not axis_length > 0:
        raise ValueError(f"axis_length must be > 0, got {axis_length}")
    if column > 0:
        ax.plot([0, 0], [0, 0], [-column, 0], color="#7f8c8d", lw=8, solid_capstyle="butt")
    (links,) = ax.plot([], [], [], color="#1f4e79", lw=5, solid_capstyle="round")
    (joints,) = ax.plot([], [], [], ls="none", marker="o", ms=7, mfc="white", mec="#1f4e79", mew=1.5)
    frame_axes = [[ax.plot([], [], [], color=color, lw=1.8 if k in LABELLED else 0.9)[0]
                   for k, color in enumerate(AXIS_COLORS)] for _ in frames]
    labels = [[ax.text(0.0, 0.0, 0.0, f"${'xyz'[k]}_{{{i}}}$", color=AXIS_COLORS[k], fontsize=10)
               for k in LABELLED] for i in range(len(frames))]
    if fit == "reach":
        ax.set_xlabel("$x_0$")
        ax.set_ylabel("$y_0$")
        ax.set_zlabel("$z_0$")
        ax.tick_params(labelsize=7, pad=0)  # once: on every update it cost the panel several ms (new ticks)
    else:
        ax.set_axis_off()
        ax.set_position((0.0, 0.0, 1.0, 1.0))
    artists = dict(axes=ax, links=links, joints=joints, frame_axes=frame_axes, labels=labels,
                   axis_length=axis_length, column=column, fit=fit, reach_steps=tuple(reach_steps))
    update_dh_arm(artists, frames)
    return artists


def moving_artists(artists: dict) -> list:
    """The artists of ``draw_dh_arm`` that move with q."""
    return [artists["links"], artists["joints"], *(a for frame in artists["frame_axes"] for a in frame),
            *(t for frame in artists["labels"] for t in frame)]


def update_dh_arm(artists: dict, frames: np.ndarray) -> None:
    """Move the arm drawn by ``draw_dh_arm`` to new frames (and set its limits, see ``draw_dh_arm``)."""
    O = frames[:, :3, 3]
    artists["links"].set_data_3d(O[:, 0], O[:, 1], O[:, 2])
    artists["joints"].set_data_3d(O[:-1, 0], O[:-1, 1], O[:-1, 2])
    lengths, column = axis_lengths(frames, artists["axis_length"]), artists["column"]
    tips = []
    for A, L, lines, texts in zip(frames, lengths, artists["frame_axes"], artists["labels"]):
        o = A[:3, 3]
        for k, line in enumerate(lines):
            tip = o + L * A[:3, k]
            line.set_data_3d(*zip(o, tip))
            tips.append(tip)
        for k, text in zip(LABELLED, texts):
            text.set_position_3d(o + 1.08 * L * A[:3, k])
    ax = artists["axes"]
    if artists["fit"] == "tight":
        _fit_tight(ax, np.vstack([O, np.array(tips), [[0.0, 0.0, -column]]]))
    else:
        _fit_reach(ax, arm_size(frames) + 0.5 * artists["axis_length"], column, artists["reach_steps"])


def _fit_reach(ax, size: float, column: float, steps=REACH_STEPS) -> None:
    """A box that holds the arm in any configuration, in a few steps (``ui.panel.stepped`` on ``steps``)."""
    from helpers.ui.panel import stepped

    reach = stepped(max(size, column), steps=steps)
    low = max(column, 0.2 * reach)
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_zlim(-low, reach)
    ax.set_box_aspect((1, 1, (reach + low) / (2 * reach)), zoom=REACH_ZOOM)


def _fit_tight(ax, points: np.ndarray) -> None:
    """Equal scales on a box around ``points`` (each side at least MIN_SIDE of the largest)."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    side = float(max(np.max(hi - lo), 1e-3))
    centre = (lo + hi) / 2
    half = np.maximum(hi - lo, MIN_SIDE * side) / 2 * (1 + 2 * MARGIN)
    ax.set_xlim(centre[0] - half[0], centre[0] + half[0])
    ax.set_ylim(centre[1] - half[1], centre[1] + half[1])
    ax.set_zlim(centre[2] - half[2], centre[2] + half[2])
    ax.set_box_aspect(tuple(half / half.max()), zoom=TIGHT_ZOOM)
