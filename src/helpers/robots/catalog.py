"""Beyond the exam: the same helpers on a planar 2R arm and on a 6R (PUMA-like) arm.

Planar 2R (DH: alpha_i = 0, a_i = l_i), links along x_i with the CoM at distance d_i from joint i:

    ^ir_ci = (d_i - l_i, 0, 0),   ^iI_ci = diag(I_ix, I_iz, I_iz)   (cylinder about x_i)

and the textbook inertia matrix (Siciliano et al., Robotics, eq. 7.82, with I_i := I_iz)

    M = [[I1 + I2 + m1 d1^2 + m2 (l1^2 + d2^2 + 2 l1 d2 c2),  I2 + m2 (d2^2 + l1 d2 c2)],
         [I2 + m2 (d2^2 + l1 d2 c2),                          I2 + m2 d2^2            ]],

typed in here as the independent reference (3 minimal coefficients).

6R, PUMA-like (standard DH as in Corke's puma560 model, lengths left symbolic):

    i   alpha_i   a_i   d_i
    1   pi/2      0     0
    2   0         a2    0
    3   -pi/2     a3    d3
    4   pi/2      0     d4
    5   -pi/2     0     0
    6   0         0     0

with two inertial models: ``simple`` (CoM on the x_i axis, principal axes along frame i: 5
parameters a link) and ``generic`` (CoM anywhere, full inertia tensor: 10 parameters a link).
``lengths`` fixes some of a2, a3, d3, d4 to numbers, e.g. ``PUMA560_LENGTHS``, Corke's values in
metres as exact rationals: a2 = 0.4318 = 2159/5000, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from helpers.robots.dh import DHTable, dh_table
from helpers.robots.moving_frames import LinkInertia, inertia_matrix


@dataclass(frozen=True)
class Robot:
    name: str
    table: DHTable
    links: list
    params: tuple

    def inertia_matrix(self) -> sp.Matrix:
        """M(q) by the moving-frames recursion of the shared core."""
        return inertia_matrix(self.table, self.links)


l1, l2, d1, d2, m1, m2 = sp.symbols("l1 l2 d1 d2 m1 m2", positive=True)
I1x, I1z, I2x, I2z = sp.symbols("I_1x I_1z I_2x I_2z", positive=True)


def planar_2r() -> Robot:
    table = dh_table([(0, l1, 0, None), (0, l2, 0, None)], "RR")
    links = [LinkInertia(m1, sp.Matrix([d1 - l1, 0, 0]), sp.diag(I1x, I1z, I1z)),
             LinkInertia(m2, sp.Matrix([d2 - l2, 0, 0]), sp.diag(I2x, I2z, I2z))]
    return Robot("planar 2R", table, links, (m1, m2, l1, l2, d1, d2, I1x, I1z, I2x, I2z))


def planar_2r_textbook_M(q) -> sp.Matrix:
    """The textbook M(q) of the planar 2R (typed from the formula in the module docstring)."""
    c2 = sp.cos(q[1])
    M12 = I2z + m2 * (d2**2 + l1 * d2 * c2)
    return sp.Matrix([[I1z + I2z + m1 * d1**2 + m2 * (l1**2 + d2**2 + 2 * l1 * d2 * c2), M12],
                      [M12, I2z + m2 * d2**2]])


PUMA560_LENGTHS = {"a2": sp.Rational(2159, 5000), "a3": sp.Rational(203, 10000), "d3": sp.Rational(3001, 20000),
                   "d4": sp.Rational(2159, 5000)}


def _exact(name: str, value) -> sp.Rational:
    """A length as an exact rational (a float through its shortest decimal form: 0.4318 -> 2159/5000)."""
    x = sp.Rational(str(value)) if isinstance(value, float) else sp.sympify(value)
    if not (x.is_Rational and x > 0):
        raise ValueError(f"length {name} must be a positive number, got {value!r}")
    return x


def puma_like_6r(inertia: str = "simple", lengths: dict | None = None) -> Robot:
    """The 6R arm of the module docstring, with ``simple`` or ``generic`` link inertias.

    ``lengths``: {name: number} for some of a2, a3, d3, d4 (e.g. ``PUMA560_LENGTHS``), which then
    are numbers in the DH table and not parameters; the others stay symbols.
    """
    if inertia not in ("simple", "generic"):
        raise ValueError(f"inertia must be 'simple' or 'generic', got {inertia!r}")
    a2, a3, d3, d4 = symbols = sp.symbols("a2 a3 d3 d4", positive=True)
    lengths = dict(lengths or {})
    unknown = set(lengths) - {"a2", "a3", "d3", "d4"}
    if unknown:
        raise ValueError(f"lengths may fix a2, a3, d3, d4, got {sorted(unknown)}")
    fixed = {sym: _exact(sym.name, lengths[sym.name]) for sym in symbols if sym.name in lengths}
    a2, a3, d3, d4 = (fixed.get(sym, sym) for sym in symbols)
    pi = sp.pi
    table = dh_table([(pi / 2, 0, 0, None), (0, a2, 0, None), (-pi / 2, a3, d3, None),
                      (pi / 2, 0, d4, None), (-pi / 2, 0, 0, None), (0, 0, 0, None)], "RRRRRR")
    links, params = [], [x for x in (a2, a3, d3, d4) if isinstance(x, sp.Symbol)]
    for i in range(1, 7):
        m = sp.Symbol(f"m{i}", positive=True)
        if inertia == "simple":
            x = sp.Symbol(f"x{i}", real=True)
            Ix, Iy, Iz = sp.symbols(f"I_{i}x I_{i}y I_{i}z", positive=True)
            links.append(LinkInertia(m, sp.Matrix([x, 0, 0]), sp.diag(Ix, Iy, Iz)))
            params += [m, x, Ix, Iy, Iz]
        else:
            r = sp.Matrix(sp.symbols(f"x{i} y{i} z{i}", real=True))
            names = {(0, 0): "xx", (1, 1): "yy", (2, 2): "zz", (0, 1): "xy", (0, 2): "xz", (1, 2): "yz"}
            I = sp.Matrix(3, 3, lambda j, k: sp.Symbol(f"I_{i}{names[(min(j, k), max(j, k))]}", real=True))
            links.append(LinkInertia(m, r, I))
            params += [m, *r, *[I[j, k] for j, k in names]]
    name = f"PUMA-like 6R ({inertia} links{', numeric lengths' if fixed else ''})"
    return Robot(name, table, links, tuple(params))
