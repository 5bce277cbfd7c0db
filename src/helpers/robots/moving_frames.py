"""The recursive moving-frames algorithm for the kinetic energy of a serial robot.

For link i, with ^{i-1}R_i and ^{i}r_{i-1,i} from the DH table (standard DH), sigma_i = 1 for a
prismatic joint and 0 for a revolute one, and z = (0, 0, 1), everything in the moving frame i:

    ^iw_i    = ^{i-1}R_i^T (^{i-1}w_{i-1} + (1 - sigma_i) qd_i z)
    ^iv_i    = ^{i-1}R_i^T (^{i-1}v_{i-1} + sigma_i qd_i z) + ^iw_i x ^ir_{i-1,i}
    ^iv_ci   = ^iv_i + ^iw_i x ^ir_ci
    T_i      = 1/2 m_i ^iv_ci^T ^iv_ci + 1/2 ^iw_i^T ^iI_ci ^iw_i

initialised with ^0w_0 = 0, ^0v_0 = 0 (a fixed base). Note that ^iw_i (which already contains qd_i)
is the angular velocity used in the cross product: with ^{i-1}w_{i-1} there one gets the modified
(Craig) DH recursion, which is wrong for a standard DH table.

Then T = sum_i T_i = 1/2 qd^T M(q) qd, and M(q) is the Hessian of T with respect to qd.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from helpers.robots.checks import expr_vector, inertia_tensor, positive_expr
from helpers.robots.dh import DHTable, r_prev_in_moving, rotation

Z = sp.Matrix([0, 0, 1])


@dataclass(frozen=True)
class LinkInertia:
    """Inertial data of link i, in its own DH frame i.

    ``m``: mass; ``r_c``: ^ir_ci, the CoM position from the origin O_i; ``I_c``: ^iI_ci, the 3x3
    inertia tensor about the CoM. Checked where numbers or assumptions decide (``helpers.robots.checks``):
    m > 0, r_c finite, I_c symmetric with a diagonal >= 0, positive semidefinite when numeric.
    """

    m: sp.Expr
    r_c: sp.Matrix
    I_c: sp.Matrix

    def __post_init__(self):
        positive_expr(self.m, "m")
        expr_vector(self.r_c, 3, "r_c")
        inertia_tensor(self.I_c, "I_c")


@dataclass(frozen=True)
class LinkStep:
    """What step i of the recursion yields, all in frame i."""

    omega: sp.Matrix  # ^iw_i
    v: sp.Matrix  # ^iv_i (origin O_i)
    v_c: sp.Matrix  # ^iv_ci (centre of mass)
    T: sp.Expr  # kinetic energy of link i


def velocity_symbols(q: tuple[sp.Symbol, ...]) -> tuple[sp.Symbol, ...]:
    """qd_i, the joint velocities, named after q (q1 -> qd1)."""
    return tuple(sp.Symbol(f"{qi.name.replace('q', 'qd', 1)}", real=True) for qi in q)


def moving_frames(table: DHTable, links: list[LinkInertia], qd: tuple[sp.Symbol, ...]) -> list[LinkStep]:
    """Run the recursion link by link and return ^iw_i, ^iv_i, ^iv_ci and T_i for every link."""
    if len(links) != table.n:
        raise ValueError(f"{table.n} joints but inertial data for {len(links)} links")
    if len(qd) != table.n:
        raise ValueError(f"{table.n} joints but {len(qd)} joint velocities")
    omega, v = sp.zeros(3, 1), sp.zeros(3, 1)
    steps = []
    for row, link, qdi in zip(table.rows, links, qd):
        sigma = 1 if row.joint == "P" else 0
        Rt = rotation(row).T
        omega = Rt * (omega + (1 - sigma) * qdi * Z)
        v = Rt * (v + sigma * qdi * Z) + omega.cross(r_prev_in_moving(row))
        omega, v = _expand(omega), _expand(v)
        v_c = _expand(v + omega.cross(sp.Matrix(link.r_c)))
        T = sp.Rational(1, 2) * link.m * (v_c.T * v_c)[0] + sp.Rational(1, 2) * (omega.T * sp.Matrix(link.I_c) * omega)[0]
        steps.append(LinkStep(omega, v, v_c, sp.expand(T)))
    return steps


def kinetic_energy(steps: list[LinkStep]) -> sp.Expr:
    """T = sum of the link kinetic energies T_i."""
    return sp.Add(*(step.T for step in steps))


def inertia_from_kinetic_energy(T: sp.Expr, qd: tuple[sp.Symbol, ...]) -> sp.Matrix:
    """M(q) = d^2 T / d qd^2, the Hessian of the kinetic energy with respect to the joint velocities."""
    return sp.hessian(T, qd)


def _expand(vector: sp.Matrix) -> sp.Matrix:
    return vector.applyfunc(sp.expand)


def inertia_from_steps(steps: list[LinkStep], links: list[LinkInertia], qd: tuple[sp.Symbol, ...]) -> sp.Matrix:
    """M(q) = sum_i (m_i J_ci^T J_ci + J_wi^T ^iI_ci J_wi), where ^iv_ci = J_ci qd and ^iw_i = J_wi qd.

    The same matrix as ``inertia_from_kinetic_energy`` (the Hessian of T = sum_i T_i in qd), computed
    link by link in closed form: T_i = 1/2 qd^T (m_i J_ci^T J_ci + J_wi^T I_ci J_wi) qd, since the
    velocities of the moving-frames recursion are linear in qd. For a 6R arm this takes about a second,
    where differentiating the expanded T twice takes 10-20 s.
    """
    if len(steps) != len(links):
        raise ValueError(f"{len(steps)} recursion steps but inertial data for {len(links)} links")
    n = len(qd)
    M = sp.zeros(n, n)
    for step, link in zip(steps, links):
        J_c, J_w = step.v_c.jacobian(qd), step.omega.jacobian(qd)
        M += link.m * (J_c.T * J_c) + J_w.T * sp.Matrix(link.I_c) * J_w
    return M.applyfunc(sp.expand)
