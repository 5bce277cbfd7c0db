"""What the families of the two-joint robots of a plane (ex4 fault detection, ex6 time scaling) share:
their formulas in LaTeX and the drawing coordinates of a robot (``helpers.robots.planar_pair``)."""
from __future__ import annotations

import numpy as np
import sympy as sp

from helpers.robots.planar_pair import UNIT_VECTORS, structure


def figure_points(params, q=None) -> dict:
    """``params``: a draw with ``kinds``, ``gravity``, ``q_d`` and ``value_dict()``. Drawing coordinates (right, up) of joint 1, joint 2, the tip, the CoMs and the joint axes, at q (default q_d)."""
    from helpers.robots.dh import forward_kinematics

    S = structure(params.kinds)
    values = params.value_dict()
    q = params.q_d if q is None else q
    sub = {**{s: values[s] for s in S.params}, **dict(zip(S.table.q, q))}
    frames = [sp.eye(4)] + forward_kinematics(S.table)
    A = [np.array(F.subs(sub), dtype=float) for F in frames]
    up = -np.array(UNIT_VECTORS[params.gravity], dtype=float) if params.gravity else np.eye(3)[S.plane[1]]
    right = next(np.eye(3)[a] for a in S.plane if abs(np.eye(3)[a] @ up) < 0.5)
    project = lambda v: np.array([right @ v, up @ v])  # noqa: E731
    origin = [F[:3, 3] for F in A]
    coms = [A[i + 1][:3, 3] + A[i + 1][:3, :3] @ np.array(sp.Matrix(L.r_c).subs(sub), dtype=float).ravel()
            for i, L in enumerate(S.links)]
    joint2 = origin[1]
    return {"base": project(origin[0]), "joint2": project(joint2), "tip": project(origin[2]),
            "axes": [project(A[0][:3, 2]), project(A[1][:3, 2])], "coms": [project(c) for c in coms],
            "gravity": project(-up) if params.gravity else None}


def latex_pair(expr) -> str:
    """``expr`` in LaTeX, in the book's shorthand for the joint variables q1, q2 (``ui.latex.latex``)."""
    from helpers.ui.latex import latex

    return latex(expr, (sp.Symbol("q1", real=True), sp.Symbol("q2", real=True)))
