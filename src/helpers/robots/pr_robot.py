"""The PR planar robot of Exercise 4 (Fig. 2): kinematics, energies and its Lagrangian model.

Fig. 2 is lost; the geometry is the one the printed model implies. The robot moves in the vertical
(x, z) plane of the base frame, with x horizontal and z pointing *down*, along gravity:

    joint 1 (prismatic) slides along z by q1,
    joint 2 (revolute)  turns link 2 about the y axis by q2, measured from x,

    p_c1 = (0, 0, q1),   p_c2 = (d_c2 cos q2, 0, q1 - d_c2 sin q2),   omega_2 = qd2 (about y).

The energies are

    T = 1/2 m1 |v_c1|^2 + 1/2 m2 |v_c2|^2 + 1/2 I_c2 qd2^2,    v_ci = (d p_ci / d q) qd,
    U = - sum_i m_i g0^T p_ci,   g0 = (0, 0, g0)   =>   U1 = -m1 g0 q1,  U2 = -m2 g0 (q1 - d_c2 sin q2),

and ``RobotModel.from_energies`` (the shared core) turns them into M(q), c(q, qd) via the
Christoffel symbols, and g(q): the model (14) M(q) qdd + c(q, qd) + g(q) = u - u_f.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from helpers.robots.lagrange import RobotModel

q1, q2 = Q = sp.symbols("q1 q2", real=True)
qd1, qd2 = QD = sp.symbols("qd1 qd2", real=True)
m1, m2, d_c2, I_c2, g0 = PARAMS = sp.symbols("m1 m2 d_c2 I_c2 g0", positive=True)



def com_positions() -> tuple[sp.Matrix, sp.Matrix]:
    """p_c1(q), p_c2(q): the centres of mass in the base frame (x horizontal, z down along gravity)."""
    p_c1 = sp.Matrix([0, 0, q1])
    p_c2 = sp.Matrix([d_c2 * sp.cos(q2), 0, q1 - d_c2 * sp.sin(q2)])
    return p_c1, p_c2


def com_velocities() -> tuple[sp.Matrix, sp.Matrix]:
    """v_ci = (d p_ci / d q) qd, the linear velocities of the centres of mass."""
    return tuple((p.jacobian(Q) * sp.Matrix(QD)).applyfunc(sp.expand) for p in com_positions())


def link_kinetic_energies() -> tuple[sp.Expr, sp.Expr]:
    """T1 = 1/2 m1 |v_c1|^2 and T2 = 1/2 m2 |v_c2|^2 + 1/2 I_c2 qd2^2 (link 2 turns at qd2 about y)."""
    v_c1, v_c2 = com_velocities()
    T1 = sp.Rational(1, 2) * m1 * (v_c1.T * v_c1)[0]
    T2 = sp.Rational(1, 2) * m2 * (v_c2.T * v_c2)[0] + sp.Rational(1, 2) * I_c2 * qd2**2
    return sp.simplify(T1), sp.expand(sp.simplify(T2))


def link_potential_energies() -> tuple[sp.Expr, sp.Expr]:
    """U_i = -m_i g0^T p_ci with g0 = (0, 0, g0): gravity acts along +z, the prismatic axis."""
    gravity = sp.Matrix([0, 0, g0])
    return tuple(sp.expand(-m * (gravity.T * p)[0]) for m, p in zip((m1, m2), com_positions()))


@lru_cache(maxsize=1)
def pr_model() -> RobotModel:
    """The PR robot's RobotModel (symbolic M, c, S, g with params m1, m2, d_c2, I_c2, g0)."""
    T = sp.Add(*link_kinetic_energies())
    U = sp.Add(*link_potential_energies())
    return RobotModel.from_energies(T, U, Q, QD, PARAMS)
