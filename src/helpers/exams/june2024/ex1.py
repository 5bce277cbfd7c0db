"""The exam's 3R robot (Exercise 1, Table 1) with cylindrical links, built on the shared core.

DH table (standard DH):

    i   alpha_i   a_i   d_i   theta_i
    1   pi/2      0     0     q1
    2   0         a2    0     q2
    3   0         a3    0     q3

Cylinder assumption (uniform mass, CoM on the kinematic axis of the link, inertia symmetric about it):

    link 1: a vertical column on the axis of joint 1, which is z_0 = y_1 (frame 1 has alpha_1 = pi/2);
            ^1r_c1 = (0, -d_c1, 0): the column stands below O_0 = O_1 (the shoulder), d_c1 > 0;
            ^1I_c1 = diag(I_c1x, I_c1y, I_c1x)  (symmetric about y_1)
    link i = 2, 3: along x_i, from O_{i-1} to O_i;  ^ir_ci = (d_ci - a_i, 0, 0),
            d_ci the distance of the CoM from O_{i-1};  ^iI_ci = diag(I_cix, I_ciz, I_ciz)

The printed solution writes ^1r_c1 = (0, d_c1, 0). Either sign puts the CoM on the axis of joint 1,
where it does not move: T_1 and M(q) do not depend on it (``links(link1_sign=+1)`` gives the printed
choice; the notebook derives both).

``PRINTED`` holds the expressions of the printed solution, typed in from the seed text. They are data
for the side-by-side table of the notebook ONLY: nothing in this package computes with them.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from helpers.robots.dh import dh_table
from helpers.robots.lagrange import RobotModel
from helpers.robots.moving_frames import LinkInertia, LinkStep, inertia_from_steps, kinetic_energy, moving_frames, velocity_symbols
from helpers.robots.parametrization import LinearParametrization, acceleration_symbols, minimal_parametrization

TABLE = dh_table([(sp.pi / 2, 0, 0, None), (0, sp.Symbol("a2", positive=True), 0, None),
                  (0, sp.Symbol("a3", positive=True), 0, None)], "RRR")
q = q1, q2, q3 = TABLE.q
qd = qd1, qd2, qd3 = velocity_symbols(q)
qdd = qdd1, qdd2, qdd3 = acceleration_symbols(q)
a2, a3 = TABLE.rows[1].a, TABLE.rows[2].a
m1, m2, m3 = sp.symbols("m1 m2 m3", positive=True)
d_c1, d_c2, d_c3 = sp.symbols("d_c1 d_c2 d_c3", positive=True)
I_c1x, I_c1y, I_c2x, I_c2z, I_c3x, I_c3z = sp.symbols("I_c1x I_c1y I_c2x I_c2z I_c3x I_c3z", positive=True)
PARAMS = (m1, m2, m3, a2, a3, d_c1, d_c2, d_c3, I_c1x, I_c1y, I_c2x, I_c2z, I_c3x, I_c3z)


def links(link1_sign: int = -1) -> list[LinkInertia]:
    """The cylinder-assumption inertial data, in the DH frames (see the module docstring)."""
    if link1_sign not in (-1, 1):
        raise ValueError(f"link1_sign must be +1 or -1, got {link1_sign}")
    return [
        LinkInertia(m1, sp.Matrix([0, link1_sign * d_c1, 0]), sp.diag(I_c1x, I_c1y, I_c1x)),
        LinkInertia(m2, sp.Matrix([d_c2 - a2, 0, 0]), sp.diag(I_c2x, I_c2z, I_c2z)),
        LinkInertia(m3, sp.Matrix([d_c3 - a3, 0, 0]), sp.diag(I_c3x, I_c3z, I_c3z)),
    ]


@dataclass(frozen=True)
class Derivation:
    """Every result of Exercise 1: the recursion steps, T, M(q), the model and the parametrization."""

    steps: list[LinkStep]
    T: sp.Expr
    M: sp.Matrix
    model: RobotModel
    par: LinearParametrization


@lru_cache(maxsize=2)
def derivation(link1_sign: int = -1) -> Derivation:
    """Moving frames -> T = sum T_i -> M(q) (Hessian of T) -> minimal parametrization of M qdd."""
    L = links(link1_sign)
    steps = moving_frames(TABLE, L, qd)
    T = kinetic_energy(steps)
    M = inertia_from_steps(steps, L, qd)
    model = RobotModel(q, qd, M, sp.zeros(3, 1), sp.zeros(3, 1), sp.zeros(3, 3), PARAMS)
    return Derivation(steps, T, M, model, minimal_parametrization(M, q, PARAMS, qdd))


def cylinder_values(m=(4.0, 3.0, 2.0), a=(0.5, 0.4), column=0.6, radius=0.05) -> dict:
    """Numeric link parameters of uniform solid cylinders: CoM at mid-length, and

        I_axis = m r^2 / 2,   I_transverse = m (3 r^2 + L^2) / 12,

    for link 1 a column of length ``column`` (its axis y_1) and for links 2, 3 of lengths a2, a3.
    """
    m = tuple(float(x) for x in m)
    a = tuple(float(x) for x in a)
    if len(m) != 3 or len(a) != 2:
        raise ValueError(f"need 3 masses and 2 lengths, got {len(m)} and {len(a)}")
    for name, x in [("masses", m), ("lengths", a + (float(column), float(radius)))]:
        if not all(np.isfinite(v) and v > 0 for v in x):
            raise ValueError(f"{name} must be positive and finite, got {x}")
    r2 = float(radius) ** 2
    axial = lambda mass: mass * r2 / 2  # noqa: E731
    transverse = lambda mass, L: mass * (3 * r2 + L**2) / 12  # noqa: E731
    return {
        m1: m[0], m2: m[1], m3: m[2], a2: a[0], a3: a[1],
        d_c1: column / 2, d_c2: a[0] / 2, d_c3: a[1] / 2,
        I_c1x: transverse(m[0], column), I_c1y: axial(m[0]),
        I_c2x: axial(m[1]), I_c2z: transverse(m[1], a[0]),
        I_c3x: axial(m[2]), I_c3z: transverse(m[2], a[1]),
    }


# ---------------------------------------------------------------------------------------------
# PRINTED: typed in from the printed solution (seed text), for the side-by-side table ONLY.
# ---------------------------------------------------------------------------------------------
_c, _s = sp.cos, sp.sin
_c2, _s2, _c3, _s3 = _c(q2), _s(q2), _c(q3), _s(q3)
_c23, _s23 = _c(q2 + q3), _s(q2 + q3)
_c1, _s1 = _c(q1), _s(q1)
_rho = sp.symbols("rho1:7")

PRINTED_RHO = {
    _rho[0]: I_c1y + I_c2x + I_c3x,
    _rho[1]: I_c2z + m2 * d_c2**2 - I_c2x + m3 * a2**2,
    _rho[2]: I_c3z + m3 * d_c3**2 - I_c3x,
    _rho[3]: I_c2z + m2 * d_c2**2 + I_c3z + m3 * (a2**2 + d_c3**2),
    _rho[4]: m3 * a2 * d_c3,
    _rho[5]: I_c3z + m3 * d_c3**2,
}

PRINTED = {
    "0R1": sp.Matrix([[_c1, 0, _s1], [_s1, 0, -_c1], [0, 1, 0]]),
    "1R2": sp.Matrix([[_c2, -_s2, 0], [_s2, _c2, 0], [0, 0, 1]]),
    "2R3": sp.Matrix([[_c3, -_s3, 0], [_s3, _c3, 0], [0, 0, 1]]),
    "0r01": sp.Matrix([0, 0, 0]),
    "1r12": sp.Matrix([a2 * _c2, a2 * _s2, 0]),
    "2r23": sp.Matrix([a3 * _c3, a3 * _s3, 0]),
    "1r01": sp.Matrix([0, 0, 0]),
    "2r12": sp.Matrix([a2, 0, 0]),
    "3r23": sp.Matrix([a3, 0, 0]),
    "1rc1": sp.Matrix([0, d_c1, 0]),
    "2rc2": sp.Matrix([d_c2 - a2, 0, 0]),
    "3rc3": sp.Matrix([d_c3 - a3, 0, 0]),
    "1Ic1": sp.diag(I_c1x, I_c1y, I_c1x),
    "2Ic2": sp.diag(I_c2x, I_c2z, I_c2z),
    "3Ic3": sp.diag(I_c3x, I_c3z, I_c3z),
    "w1": sp.Matrix([0, qd1, 0]),
    "v1": sp.Matrix([0, 0, 0]),
    "vc1": sp.Matrix([0, 0, 0]),
    "T1": I_c1y * qd1**2 / 2,
    "w2": sp.Matrix([_s2 * qd1, _c2 * qd1, qd2]),
    "v2": sp.Matrix([0, a2 * qd2, -a2 * _c2 * qd1]),
    "vc2": sp.Matrix([0, d_c2 * qd2, -d_c2 * _c2 * qd1]),
    "T2": (I_c2x * _s2**2 + (I_c2z + m2 * d_c2**2) * _c2**2) * qd1**2 / 2 + (I_c2z + m2 * d_c2**2) * qd2**2 / 2,
    "w3": sp.Matrix([_s23 * qd1, _c23 * qd1, qd2 + qd3]),
    "v3": sp.Matrix([a2 * _s3 * qd2, a2 * _c3 * qd2 + a3 * (qd2 + qd3), -(a2 * _c2 + a3 * _c23) * qd1]),
    "vc3": sp.Matrix([a2 * _s3 * qd2, a2 * _c3 * qd2 + d_c3 * (qd2 + qd3), -(a2 * _c2 + a3 * _c23) * qd1]),
    "T3": (I_c3x * _s23**2 + I_c3z * _c23**2 + m3 * (a2 * _c2 + d_c3 * _c23) ** 2) * qd1**2 / 2
    + m3 * a2**2 * qd2**2 / 2 + (I_c3z + m3 * d_c3**2) * (qd2 + qd3) ** 2 / 2
    + (2 * m3 * a2 * d_c3 * _c3 * qd2 * (qd2 + qd3)) / 2,
    "M_in_rho": sp.Matrix([
        [_rho[0] + _rho[1] * _c2**2 + _rho[2] * _c23**2 + 2 * _rho[4] * _c2 * _c23, 0, 0],
        [0, _rho[3] + 2 * _rho[4] * _c3, _rho[5] + _rho[4] * _c3],
        [0, _rho[5] + _rho[4] * _c3, _rho[5]],
    ]),
    "rho_symbols": sp.Matrix(_rho),
    "rho": sp.Matrix([PRINTED_RHO[r] for r in _rho]),
    "Y": sp.Matrix([
        [qdd1, _c2**2 * qdd1, _c23**2 * qdd1, 0, 2 * _c2 * _c23 * qdd1, 0],
        [0, 0, 0, qdd2, _c3 * (2 * qdd2 + qdd3), qdd3],
        [0, 0, 0, 0, _c2 * qdd2, qdd2 + qdd3],
    ]),
}
PRINTED["M"] = PRINTED["M_in_rho"].subs(PRINTED_RHO)


def comparisons() -> dict[str, list]:
    """Every printed expression against the computed one, grouped as in the printed solution.

    The computed side comes from the DH table, the recursion and the parametrization; the printed
    ρ and Y are compared by asking the code for the regressor of the printed ρ (``reparametrize``).
    """
    from helpers.robots.dh import r_prev_in_moving, r_prev_in_prev, rotation
    from helpers.ui.latex import compare, pretty, pretty_matrix, quadratic_form  # noqa: F401
    from helpers.robots.parametrization import reparametrize

    d, P = derivation(), PRINTED
    rows = TABLE.rows
    L = links()
    geometry = [compare(rf"{{}}^{{{i}}}R_{{{i + 1}}}", P[f"{i}R{i + 1}"], rotation(rows[i])) for i in range(3)]
    geometry += [compare(rf"{{}}^{{{i}}}r_{{{i}{i + 1}}}", P[f"{i}r{i}{i + 1}"], r_prev_in_prev(rows[i])) for i in range(3)]
    geometry += [compare(rf"{{}}^{{{i + 1}}}r_{{{i}{i + 1}}}", P[f"{i + 1}r{i}{i + 1}"], r_prev_in_moving(rows[i]))
                 for i in range(3)]
    geometry += [compare(rf"{{}}^{{{i}}}r_{{c{i}}}", P[f"{i}rc{i}"], L[i - 1].r_c,
                         "sign convention, T unaffected" if i == 1 else "") for i in (1, 2, 3)]
    geometry += [compare(rf"{{}}^{{{i}}}I_{{c{i}}}", P[f"{i}Ic{i}"], L[i - 1].I_c) for i in (1, 2, 3)]
    recursion = []
    for i, step in enumerate(d.steps, start=1):
        recursion += [compare(rf"{{}}^{{{i}}}\omega_{{{i}}}", P[f"w{i}"], step.omega, shown=pretty_matrix(step.omega)),
                      compare(rf"{{}}^{{{i}}}v_{{{i}}}", P[f"v{i}"], step.v, shown=pretty_matrix(step.v)),
                      compare(rf"{{}}^{{{i}}}v_{{c{i}}}", P[f"vc{i}"], step.v_c, shown=pretty_matrix(step.v_c)),
                      compare(rf"T_{{{i}}}", P[f"T{i}"], step.T, shown=quadratic_form(step.T, qd))]
    printed_basis = reparametrize(d.par, P["rho"])  # raises if the printed ρ are not a minimal set
    model = [compare(rf"M_{{{i + 1}{j + 1}}}", P["M"][i, j], d.M[i, j], shown=pretty(d.M[i, j]))
             for i in range(3) for j in range(i, 3)]
    model += [compare(rf"Y_{{{i + 1}{j + 1}}}", P["Y"][i, j], printed_basis.Y[i, j], shown=pretty(printed_basis.Y[i, j]))
              for i in range(3) for j in range(6) if P["Y"][i, j] != 0 or printed_basis.Y[i, j] != 0]
    return {"geometry": geometry, "recursion": recursion, "model": model}
