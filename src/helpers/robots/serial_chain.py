"""Symbolic serial robots in standard DH, of the kind an exercise on dynamics draws: each joint
revolute (R) or prismatic (P), alpha_i in {0, +pi/2, -pi/2}, a_i (and d_i of a revolute joint) either 0
or a length symbol, theta_i of a prismatic joint 0 or pi/2, and link inertias in frame i under one of
three assumptions:

    cylinder   the CoM on the link's axis, the inertia symmetric about that axis. The axis of link i is
               x_i when a_i != 0, else z_{i-1}; with u = ^i z_{i-1} = (0, sin alpha_i, cos alpha_i):
                   a_i != 0:              ^ir_ci = (d_ci - a_i, 0, 0)     (CoM at d_ci from O_{i-1} along x_i)
                   a_i = 0, R, d_i != 0:  ^ir_ci = (d_ci - d_i) u          (at d_ci from O_{i-1} along z_{i-1})
                   otherwise:             ^ir_ci = -d_ci u                 (at d_ci behind O_i on z_{i-1})
               ^iI_ci = diag with I_ci<axis> about the axis and I_ci<t> across it (t = z for axis x, else x);
    principal  the same CoM, ^iI_ci = diag(I_cix, I_ciy, I_ciz);
    generic    ^ir_ci = (r_cix, r_ciy, r_ciz) and a full symmetric ^iI_ci.

``robot(chain)`` gives the DH table, the links and the parameters in the exam's order (masses, DH
lengths, CoM distances, then each link's inertia); ``structural_reason(chain)`` names kinematics that
are degenerate before any derivation (two revolute joints on one axis, parallel sliding axes, a
Cartesian robot).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from helpers.robots.dh import DHTable, dh_table
from helpers.robots.moving_frames import LinkInertia


INERTIAS = ("cylinder", "principal", "generic")


ALPHA = {-1: -sp.pi / 2, 0: sp.S.Zero, 1: sp.pi / 2}


@dataclass(frozen=True)
class Joint:
    """One DH row: joint kind, alpha_i = alpha pi/2, a_i (and d_i for R) a symbol or 0, theta_i = theta pi/2 for P."""

    kind: str
    alpha: int
    a: bool
    d: bool = False
    theta: int = 0

    def __post_init__(self):
        if self.kind not in ("R", "P"):
            raise ValueError(f"joint kind must be 'R' or 'P', got {self.kind!r}")
        if self.alpha not in ALPHA:
            raise ValueError(f"alpha must be -1, 0 or 1 (times pi/2), got {self.alpha!r}")
        if self.kind == "P" and self.d:
            raise ValueError("a prismatic joint has d_i = q_i: d must be False")
        if self.theta not in (0, 1) or (self.kind == "R" and self.theta):
            raise ValueError("theta must be 0 or 1 (times pi/2), and 0 for a revolute joint")


@dataclass(frozen=True)
class Robot:
    table: DHTable
    links: tuple[LinkInertia, ...]
    params: tuple[sp.Symbol, ...]    # every link parameter (g0 apart), in the exam's order
    lengths: tuple[sp.Symbol, ...]   # the DH symbols a_i, d_i


def link_inertia(i: int, joint: Joint, a, d, inertia: str) -> LinkInertia:
    m = sp.Symbol(f"m{i}", positive=True)
    if inertia == "generic":
        r_c = sp.Matrix(sp.symbols(f"r_c{i}x r_c{i}y r_c{i}z", real=True))
        names = {(0, 0): "xx", (1, 1): "yy", (2, 2): "zz", (0, 1): "xy", (0, 2): "xz", (1, 2): "yz"}
        I = sp.Matrix(3, 3, lambda j, k: sp.Symbol(f"I_c{i}{names[(min(j, k), max(j, k))]}", **(
            {"positive": True} if j == k else {"real": True})))
        return LinkInertia(m, r_c, I)
    d_c = sp.Symbol(f"d_c{i}", positive=True)
    if joint.a:
        axis, r_c = 0, sp.Matrix([d_c - a, 0, 0])
    else:
        u = sp.Matrix([0, sp.sin(ALPHA[joint.alpha]), sp.cos(ALPHA[joint.alpha])])
        axis = 1 if joint.alpha else 2
        r_c = (d_c - d) * u if (joint.kind == "R" and joint.d) else -d_c * u
    letters = "xyz"
    if inertia == "cylinder":
        across = "z" if axis == 0 else "x"
        diag = [sp.Symbol(f"I_c{i}{letters[k] if k == axis else across}", positive=True) for k in range(3)]
    else:
        diag = [sp.Symbol(f"I_c{i}{letters[k]}", positive=True) for k in range(3)]
    return LinkInertia(m, r_c, sp.diag(*diag))


@lru_cache(maxsize=256)
def robot(params: "Chain") -> Robot:
    """The DH table and link inertias of a chain (see the module docstring)."""
    rows, links, lengths = [], [], []
    for i, joint in enumerate(params.joints, start=1):
        a = sp.Symbol(f"a{i}", positive=True) if joint.a else sp.S.Zero
        d = sp.Symbol(f"d{i}", positive=True) if joint.d else sp.S.Zero
        lengths += [s for s in (a, d) if s != 0]
        if joint.kind == "R":
            rows.append((ALPHA[joint.alpha], a, d, None))
        else:
            rows.append((ALPHA[joint.alpha], a, None, joint.theta * sp.pi / 2))
        links.append(link_inertia(i, joint, a, d, params.inertia))
    table = dh_table(rows, params.kinds)
    # the exam's order: masses, DH lengths, CoM distances, then each link's inertia (by name)
    masses = [L.m for L in links]
    inertial = []
    for L in links:
        inertial += sorted((L.r_c.free_symbols | L.I_c.free_symbols) - set(lengths), key=lambda s: s.name)
    d_cs = [s for s in inertial if s.name.startswith("d_c")]
    rest = [s for s in inertial if not s.name.startswith("d_c")]
    return Robot(table, tuple(links), tuple(masses + lengths + d_cs + rest), tuple(lengths))


def structural_reason(params: "Chain") -> str | None:
    """Degenerate kinematics that need no derivation to see."""
    for i, (j, nxt) in enumerate(zip(params.joints, params.joints[1:]), start=1):
        if j.kind == nxt.kind == "R" and j.alpha == 0 and not j.a:
            return f"joints {i} and {i + 1} turn about the same axis"
        if j.kind == nxt.kind == "P" and j.alpha == 0:
            return f"joints {i} and {i + 1} slide along parallel axes"
    if params.kinds == "P" * params.n:
        return "a Cartesian robot: M is constant"
    return None


@dataclass(frozen=True)
class Chain:
    """The joints of a robot and its inertia assumption: what ``robot`` needs (any object with
    ``joints``, ``inertia`` and ``kinds`` will do, e.g. an exercise's draw)."""
    joints: tuple[Joint, ...]
    inertia: str = "cylinder"

    @property
    def n(self) -> int:
        return len(self.joints)

    @property
    def kinds(self) -> str:
        return "".join(j.kind for j in self.joints)
