"""Robot drawings with matplotlib: the planar nR arm (Fig. 1) and the PR robot under gravity (Fig. 2).

Drawing functions take an existing ``Axes`` and return the artists they made, so that a slider
callback or an animation can update them without rebuilding the figure.
"""
from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.patches import Arc, FancyArrowPatch, Rectangle

LINK = dict(color="#1f4e79", lw=5, solid_capstyle="round", zorder=3)
JOINT = dict(marker="o", ms=9, mfc="white", mec="#1f4e79", mew=2, ls="none", zorder=4)


def planar_joint_positions(q, lengths=None) -> np.ndarray:
    """Positions of the base, of every joint and of the end effector of a planar nR arm, shape (n+1, 2).

    Uses absolute angles q_1 + ... + q_i (DH convention for a planar arm with parallel z axes).
    """
    q = np.asarray(q, dtype=float).reshape(-1)
    lengths = np.ones_like(q) if lengths is None else np.asarray(lengths, dtype=float).reshape(-1)
    if lengths.shape != q.shape:
        raise ValueError(f"{q.size} joint angles but {lengths.size} link lengths")
    angles = np.cumsum(q)
    steps = np.stack([lengths * np.cos(angles), lengths * np.sin(angles)], axis=1)
    return np.vstack([np.zeros(2), np.cumsum(steps, axis=0)])


def draw_planar_arm(ax: Axes, q, lengths=None, *, color=None, label_joints=False, alpha=1.0):
    """Draw a planar nR arm on ``ax``; return the (links, joints) line artists."""
    pts = planar_joint_positions(q, lengths)
    style = dict(LINK, alpha=alpha)
    if color:
        style["color"] = color
    (links,) = ax.plot(pts[:, 0], pts[:, 1], **style)
    (joints,) = ax.plot(pts[:-1, 0], pts[:-1, 1], **dict(JOINT, alpha=alpha))
    if label_joints:
        for i, (x, y) in enumerate(pts[:-1], start=1):
            ax.annotate(f"$q_{i}$", (x, y), xytext=(8, -14), textcoords="offset points", fontsize=11)
    return links, joints


def update_planar_arm(artists, q, lengths=None):
    """Move the artists made by ``draw_planar_arm`` to a new configuration."""
    links, joints = artists
    pts = planar_joint_positions(q, lengths)
    links.set_data(pts[:, 0], pts[:, 1])
    joints.set_data(pts[:-1, 0], pts[:-1, 1])


def draw_base(ax: Axes, at=(0.0, 0.0), size=0.25):
    """A hatched ground block under a base joint."""
    x, y = at
    ax.add_patch(Rectangle((x - size, y - size), 2 * size, size * 0.6, hatch="///", fill=False, lw=1, zorder=1))


def draw_axes_arrows(ax: Axes, origin, length, labels=("$x_0$", "$y_0$"), angle=0.0, color="k"):
    """Two arrows for the axes of a planar frame, rotated by ``angle``."""
    o = np.asarray(origin, dtype=float)
    for k, label in enumerate(labels):
        a = angle + k * np.pi / 2
        tip = o + length * np.array([np.cos(a), np.sin(a)])
        ax.add_patch(FancyArrowPatch(o, tip, arrowstyle="-|>", mutation_scale=12, color=color, lw=1.2, zorder=2))
        ax.annotate(label, tip, xytext=(4, 2), textcoords="offset points", color=color, fontsize=11)


def draw_angle(ax: Axes, center, start, extent, radius, label, color="#b03a2e"):
    """An arc from angle ``start`` spanning ``extent`` (radians) with a label at its middle."""
    c = np.asarray(center, dtype=float)
    a0, a1 = sorted([start, start + extent])
    ax.add_patch(Arc(c, 2 * radius, 2 * radius, theta1=np.degrees(a0), theta2=np.degrees(a1), color=color, lw=1.2))
    mid = start + extent / 2
    ax.annotate(label, c + 1.25 * radius * np.array([np.cos(mid), np.sin(mid)]), color=color, fontsize=11,
                ha="center", va="center")


def pr_robot_points(q, d_c2=0.5, l2=1.0):
    """Key points of the PR robot in the vertical plane, as (horizontal, up) pairs.

    The prismatic joint moves along gravity: the base frame has x horizontal and z pointing *down*
    (so that U1 = -m1 g0 q1), and link 2 rotates about the joint-2 axis by q2 from x, with the CoM
    of link 2 at (d_c2 cos q2, q1 - d_c2 sin q2) in (x, z). Drawing coordinates use up = -z.
    """
    q1, q2 = np.asarray(q, dtype=float).reshape(2)
    joint2 = np.array([0.0, -q1])
    tip = joint2 + l2 * np.array([np.cos(q2), np.sin(q2)])
    com2 = joint2 + d_c2 * np.array([np.cos(q2), np.sin(q2)])
    return joint2, com2, tip


def draw_pr_robot(ax: Axes, q, d_c2=0.5, l2=1.0, *, rail=(-0.4, 2.2), annotate=True):
    """Draw the PR robot of Exercise 4 (Fig. 2); return the artists that move with q."""
    joint2, com2, tip = pr_robot_points(q, d_c2, l2)
    top, bottom = rail
    ax.plot([0, 0], [-top, -bottom], color="0.6", lw=10, solid_capstyle="butt", zorder=1)  # the guide
    carriage = Rectangle((joint2[0] - 0.12, joint2[1] - 0.12), 0.24, 0.24, color="#1f4e79", zorder=3)
    ax.add_patch(carriage)
    (link2,) = ax.plot([joint2[0], tip[0]], [joint2[1], tip[1]], **LINK)
    (com,) = ax.plot(*com2, marker="o", ms=8, color="#b03a2e", zorder=5)
    (joint,) = ax.plot(*joint2, **JOINT)
    if annotate:
        ax.add_patch(FancyArrowPatch((0.55, 0.35), (0.55, -0.35), arrowstyle="-|>", mutation_scale=14, lw=1.5))
        ax.annotate("$g_0$", (0.6, 0.0), fontsize=12)
        ax.add_patch(FancyArrowPatch((-0.3, 0.0), (-0.3, -0.6), arrowstyle="-|>", mutation_scale=12, lw=1.2, color="#b03a2e"))
        ax.annotate("$q_1$", (-0.55, -0.35), color="#b03a2e", fontsize=12)
        ax.annotate("$d_{c2}$", com2, xytext=(6, 6), textcoords="offset points", fontsize=11)
        ax.annotate("$q_2$", joint2 + 0.35 * np.array([1.0, 0.18]), color="#b03a2e", fontsize=12)
    return carriage, link2, com, joint


def draw_two_joint_robot(ax: Axes, kinds: str, base, joint2, tip, axes, coms=(), gravity=None, annotate=True):
    """A 2-DOF robot of a plane (RR, RP, PR or PP) in drawing coordinates (right, up); returns its artists.

    ``base``: the position of joint 1 (where its guide starts, when it is prismatic); ``joint2``: the
    position of joint 2 (the carriage of a prismatic joint 1); ``tip``: the end of link 2 (the carriage
    of a prismatic joint 2); ``axes``: the unit directions, in the drawing, of the two joint axes
    (used for prismatic joints: their guides); ``coms``: the centres of mass, drawn as red dots;
    ``gravity``: a unit direction for a g_0 arrow, or None (a horizontal plane).
    """
    if len(kinds) != 2 or set(kinds) - {"R", "P"}:
        raise ValueError(f"kinds must be two letters R or P, got {kinds!r}")
    base, joint2, tip = (np.asarray(p, dtype=float).reshape(2) for p in (base, joint2, tip))
    axes = [np.asarray(a, dtype=float).reshape(2) for a in axes]
    artists = []
    guide = dict(color="0.65", lw=9, solid_capstyle="butt", zorder=1)
    if kinds[0] == "R":
        draw_base(ax, base, size=0.12)
    else:
        along = float(np.dot(joint2 - base, axes[0]))
        ends = [base + min(along, 0.0) * axes[0] - 0.15 * axes[0], base + max(along, 0.0) * axes[0] + 0.25 * axes[0]]
        artists += ax.plot(*np.array(ends).T, **guide)
        artists.append(ax.add_patch(Rectangle(joint2 - 0.07, 0.14, 0.14, color="#1f4e79", zorder=3)))
    if kinds[0] == "R" and np.linalg.norm(joint2 - base) > 1e-9:
        artists += ax.plot(*np.array([base, joint2]).T, **LINK)
    if kinds[1] == "R":
        artists += ax.plot(*np.array([joint2, tip]).T, **LINK)
    else:
        along = float(np.dot(tip - joint2, axes[1]))
        ends = [joint2 + min(along, 0.0) * axes[1] - 0.1 * axes[1], joint2 + max(along, 0.0) * axes[1] + 0.2 * axes[1]]
        artists += ax.plot(*np.array(ends).T, **dict(guide, lw=6))
        artists += ax.plot(*np.array([tip - 0.3 * axes[1], tip]).T, **LINK)
    for position, kind in ((base, kinds[0]), (joint2, kinds[1])):
        if kind == "R":
            artists += ax.plot(*position, **JOINT)
    for com in coms:
        artists += ax.plot(*np.asarray(com, dtype=float), marker="o", ms=7, color="#b03a2e", zorder=5)
    points = np.array([base, joint2, tip, *[np.asarray(c, dtype=float).reshape(2) for c in coms]])
    low, high = points.min(axis=0) - 0.45, points.max(axis=0) + 0.45
    if gravity is not None:
        g = np.asarray(gravity, dtype=float).reshape(2)
        start = np.array([high[0] - 0.1, (low[1] + high[1]) / 2]) - 0.2 * g
        ax.add_patch(FancyArrowPatch(start, start + 0.4 * g, arrowstyle="-|>", mutation_scale=14, lw=1.5))
        if annotate:
            ax.annotate("$g_0$", start + 0.2 * g, xytext=(6, 0), textcoords="offset points", fontsize=12)
    if annotate:
        for i, position in enumerate(((joint2 if kinds[0] == "P" else base), (tip if kinds[1] == "P" else joint2)), 1):
            ax.annotate(f"$q_{i}$", position, xytext=(8, -16), textcoords="offset points", color="#b03a2e", fontsize=12)
    ax.set_xlim(low[0], high[0])
    ax.set_ylim(low[1], high[1])
    ax.set_aspect("equal")
    ax.axis("off")
    return artists
