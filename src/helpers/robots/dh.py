"""Denavit-Hartenberg geometry: from a DH table to rotations, transforms and origin offsets.

Standard (distal) DH convention, as in Siciliano et al. and the exam's Table 1:

    ^{i-1}A_i = Rot_z(theta_i) Trans_z(d_i) Trans_x(a_i) Rot_x(alpha_i)

so that

    ^{i-1}R_i = [[c_th, -s_th c_al,  s_th s_al],
                 [s_th,  c_th c_al, -c_th s_al],
                 [0,     s_al,       c_al     ]]

    ^{i-1}r_{i-1,i} = (a_i c_th, a_i s_th, d_i)       (origin O_i seen from O_{i-1}, in frame i-1)
    ^{i}r_{i-1,i}   = (a_i, d_i s_al, d_i c_al)       (the same vector, in frame i)

The joint variable q_i is theta_i for a revolute joint ("R") and d_i for a prismatic one ("P").
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from helpers.robots.checks import count, finite_expr

JOINT_TYPES = ("R", "P")


@dataclass(frozen=True)
class DHRow:
    """One row of a DH table. ``theta`` or ``d`` holds the joint variable (a sympy symbol)."""

    alpha: sp.Expr
    a: sp.Expr
    d: sp.Expr
    theta: sp.Expr
    joint: str = "R"

    def __post_init__(self):
        if self.joint not in JOINT_TYPES:
            raise ValueError(f"joint type must be 'R' or 'P', got {self.joint!r}")
        for name in ("alpha", "a", "d", "theta"):
            finite_expr(getattr(self, name), name)


@dataclass(frozen=True)
class DHTable:
    """A serial chain: its DH rows and the joint variables q = (q_1, ..., q_n).

    Row i holds q_i in theta_i (revolute) or d_i (prismatic), plus a constant offset when the data
    has one (theta_i = q_i + offset_i, as the Robotics Toolbox writes its tables); no other row
    entry may depend on a joint variable.
    """

    rows: tuple[DHRow, ...]
    q: tuple[sp.Symbol, ...]

    def __post_init__(self):
        if len(self.rows) != len(self.q):
            raise ValueError(f"{len(self.rows)} DH rows but {len(self.q)} joint variables")
        for i, (row, qi) in enumerate(zip(self.rows, self.q), start=1):
            name = "theta" if row.joint == "R" else "d"
            variable = row.theta if row.joint == "R" else row.d
            offset = sp.expand(variable - qi)
            if offset.free_symbols & set(self.q):
                raise ValueError(f"row {i} is a {row.joint} joint, so its {name} must be q_{i} = {qi} "
                                 f"plus a constant offset, got {variable}")
            constants = (row.alpha, row.a, row.d) if row.joint == "R" else (row.alpha, row.a, row.theta)
            for entry_name, entry in zip(("alpha", "a", "d" if row.joint == "R" else "theta"), constants):
                if sp.sympify(entry).free_symbols & set(self.q):
                    raise ValueError(f"row {i}: {entry_name} = {entry} depends on a joint variable")

    @property
    def n(self) -> int:
        return len(self.rows)

    @property
    def joint_types(self) -> str:
        return "".join(row.joint for row in self.rows)


def joint_symbols(n: int, name: str = "q") -> tuple[sp.Symbol, ...]:
    """The real symbols q1, ..., qn (or another ``name``)."""
    n = count(n, "n (the number of joints)")
    return tuple(sp.symbols(f"{name}1:{n + 1}", real=True))


def dh_table(rows: list[tuple], joint_types: str, q: tuple[sp.Symbol, ...] | None = None) -> DHTable:
    """Build a DH table from rows ``(alpha, a, d, theta)``.

    For a revolute joint write ``None`` for theta (it becomes q_i); for a prismatic joint write
    ``None`` for d. A constant offset is ``('+', offset)`` in the joint variable's place:
    ``theta_i = q_i + offset`` (revolute) or ``d_i = q_i + offset`` (prismatic).
    """
    if len(rows) != len(joint_types):
        raise ValueError(f"{len(rows)} rows but joint types {joint_types!r}")
    q = q or joint_symbols(len(rows))
    built = []
    for row, kind, qi in zip(rows, joint_types, q):
        alpha, a, d, theta = (_variable(v, qi) for v in row)
        built.append(DHRow(sp.sympify(alpha), sp.sympify(a), sp.sympify(d), sp.sympify(theta), kind))
    return DHTable(tuple(built), tuple(q))


def _variable(value, qi):
    if value is None:
        return qi
    if isinstance(value, tuple) and len(value) == 2 and value[0] == "+":
        return qi + value[1]
    return value


def rotation(row: DHRow) -> sp.Matrix:
    """^{i-1}R_i for one DH row."""
    ca, sa = sp.cos(row.alpha), sp.sin(row.alpha)
    ct, st = sp.cos(row.theta), sp.sin(row.theta)
    return sp.Matrix([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0, sa, ca]])


def r_prev_in_prev(row: DHRow) -> sp.Matrix:
    """^{i-1}r_{i-1,i}: origin O_i from O_{i-1}, expressed in frame i-1."""
    return sp.Matrix([row.a * sp.cos(row.theta), row.a * sp.sin(row.theta), row.d])


def r_prev_in_moving(row: DHRow) -> sp.Matrix:
    """^{i}r_{i-1,i}: origin O_i from O_{i-1}, expressed in the moving frame i."""
    return sp.Matrix([row.a, row.d * sp.sin(row.alpha), row.d * sp.cos(row.alpha)])


def transform(row: DHRow) -> sp.Matrix:
    """The homogeneous transform ^{i-1}A_i."""
    A = sp.eye(4)
    A[:3, :3] = rotation(row)
    A[:3, 3] = r_prev_in_prev(row)
    return A


def forward_kinematics(table: DHTable) -> list[sp.Matrix]:
    """The frames ^0T_1, ..., ^0T_n, each a 4x4 homogeneous transform."""
    frames, T = [], sp.eye(4)
    for row in table.rows:
        T = T * transform(row)
        frames.append(T)
    return frames
