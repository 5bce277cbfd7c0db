"""Published robot models taken in as published: the Robotics Toolbox's standard-DH robots.

A ``roboticstoolbox.DHRobot`` (standard DH, e.g. ``roboticstoolbox.models.DH.Puma560()`` with
Corke's parameters, or ``.Stanford()``) lists, per link i:

    a_i, d_i, alpha_i, theta_i   the DH row; the joint variable enters with the toolbox's offset,
                                 theta_i = q_i + offset_i (revolute) or d_i = q_i + offset_i (prismatic)
    m_i, r_i, I_i                the link's mass, its centre of mass in frame i, and its inertia
                                 tensor about the centre of mass in frame i (the toolbox's ``r`` and
                                 ``I``), which are exactly this library's ``LinkInertia(m, r_c, I_c)``
    Jm_i, G_i, B_i, Tc_i         drive data: rotor inertia, gear ratio, viscous and Coulomb friction

``dh_robot`` returns the DH table and the link inertias unchanged, number for number: every float
is kept (``RobotModel.from_dh`` later reads it as the rational of its decimal text), except an
alpha_i or an offset equal to a multiple of pi/2 in floating point, which the toolbox's own source
writes as pi/2 and which becomes exactly k pi/2 (so sin and cos stay exact). A massless link
(Puma 560 link 1: m = 0, I = diag(0, 0.35, 0)) is taken as it is (``helpers.robots.checks``).

The drive data are not rigid-body link data and are left out: the rigid-body torque
tau = M(q) qdd + c(q, qd) + g(q) of the model equals the toolbox's ``rne`` with the rotor inertias set
to zero and friction switched off (``robot.nofriction(coulomb=True, viscous=True)``). The gravity
vector is the toolbox's ``robot.gravity`` (base frame); a base or tool transform other than the
identity is refused, since it would change what g0 and frame n mean.
"""
from __future__ import annotations

import math

import numpy as np
import sympy as sp

from helpers.robots import checks
from helpers.robots.dh import DHRow, DHTable, joint_symbols
from helpers.robots.moving_frames import LinkInertia


def exact_angle(x: float, name: str) -> sp.Expr:
    """An angle from a float: k pi/2 exactly when x is that multiple of pi/2 in floating point."""
    x = checks.finite_number(x, name)
    k = round(x / (math.pi / 2))
    return sp.pi * k / 2 if x == k * (math.pi / 2) else sp.Float(x)


def _number(x, name: str) -> sp.Expr:
    x = checks.finite_number(x, name)
    return sp.Integer(int(x)) if x == int(x) else sp.Float(x)


def dh_robot(robot) -> tuple[DHTable, list[LinkInertia], sp.Matrix]:
    """(table, links, g0) of a toolbox ``DHRobot``, as published (see the module docstring)."""
    links = getattr(robot, "links", None)
    if not links or getattr(robot, "mdh", 0):
        raise ValueError("robot must be a standard-DH roboticstoolbox DHRobot (mdh = 0) with links")
    for name in ("base", "tool"):
        T = getattr(robot, name, None)
        if T is not None and not np.allclose(np.asarray(T.A if hasattr(T, "A") else T, dtype=float), np.eye(4)):
            raise ValueError(f"robot.{name} must be the identity transform, got {np.asarray(T.A if hasattr(T, 'A') else T)}")
    q = joint_symbols(len(links))
    rows, inertias = [], []
    for i, (L, qi) in enumerate(zip(links, q), start=1):
        alpha = exact_angle(L.alpha, f"link {i} alpha")
        a = _number(L.a, f"link {i} a")
        offset = exact_angle(L.offset, f"link {i} offset")
        if L.isprismatic:
            row = DHRow(alpha, a, qi + offset, exact_angle(L.theta, f"link {i} theta"), "P")
        else:
            row = DHRow(alpha, a, _number(L.d, f"link {i} d"), qi + offset, "R")
        rows.append(row)
        r_c = sp.Matrix([_number(x, f"link {i} r") for x in np.asarray(L.r, dtype=float).reshape(3)])
        I_c = sp.Matrix(3, 3, [_number(x, f"link {i} I") for x in np.asarray(L.I, dtype=float).reshape(9)])
        inertias.append(LinkInertia(_number(L.m if L.m is not None else 0.0, f"link {i} m"), r_c, I_c))
    g0 = sp.Matrix([_number(x, "robot.gravity") for x in np.asarray(robot.gravity, dtype=float).reshape(3)])
    return DHTable(tuple(rows), q), inertias, g0
