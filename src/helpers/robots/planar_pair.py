"""The two-joint robots of a plane (RR, RP, PR, PP) of the fault-detection and time-scaling exercises:
their DH tables and link inertias, and their Lagrange model.

Each robot moves in the plane of two base axes (``Structure.plane``); a link's inertia acts only about
the normal to that plane (``I_ci``). The model is

    M(q) from the moving-frames kinetic energy,  c(q, qd) = S(q, qd) qd  with S from the Christoffel
    symbols of M,  g(q) = dU/dq  for gravity g0 along one of the base directions ``UNIT_VECTORS``.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from helpers.robots.dh import DHTable, dh_table
from helpers.robots.lagrange import RobotModel, coriolis_matrix, gravity_vector, potential_energy_dh
from helpers.robots.moving_frames import LinkInertia, inertia_from_steps, moving_frames, velocity_symbols


STRUCTURES = ("RR", "RP", "PR", "PP")


m1, m2 = sp.symbols("m1 m2", positive=True)


l1, l2 = sp.symbols("l1 l2", positive=True)


d_c1, d_c2 = sp.symbols("d_c1 d_c2", positive=True)


I_c1, I_c2 = sp.symbols("I_c1 I_c2", positive=True)


G0 = sp.Symbol("g0", positive=True)


UNIT_VECTORS = {"+x0": (1, 0, 0), "-x0": (-1, 0, 0), "+y0": (0, 1, 0), "-y0": (0, -1, 0), "+z0": (0, 0, 1), "-z0": (0, 0, -1)}


@dataclass(frozen=True)
class Structure:
    """A 2-DOF robot of a plane: DH rows, link inertias, the plane (two base axes) and its vertical directions."""

    kinds: str
    table: DHTable
    links: tuple[LinkInertia, ...]
    params: tuple[sp.Symbol, ...]     # the link parameters (g0 apart)
    plane: tuple[int, int]            # the base axes spanning the plane of motion
    gravities: tuple[str, ...]        # the directions gravity may have in a vertical plane
    assumptions: str


def _normal_inertia(I, axis: int) -> sp.Matrix:
    """The inertia I about the axis ``axis`` of frame i (the normal to the plane): the only one that acts."""
    return sp.diag(*[I if k == axis else 0 for k in range(3)])


@lru_cache(maxsize=None)
def structure(kinds: str) -> Structure:
    """The DH table and links of each robot (see the module docstring; the PR is the exam's)."""
    pi = sp.pi
    if kinds == "RR":
        table = dh_table([(0, l1, 0, None), (0, l2, 0, None)], "RR")
        links = (LinkInertia(m1, sp.Matrix([d_c1 - l1, 0, 0]), _normal_inertia(I_c1, 2)),
                 LinkInertia(m2, sp.Matrix([d_c2 - l2, 0, 0]), _normal_inertia(I_c2, 2)))
        return Structure(kinds, table, links, (m1, m2, l1, l2, d_c1, d_c2, I_c1, I_c2), (0, 1), ("-y0",),
                         "link $i$ has its centre of mass on $x_i$ at distance $d_{ci}$ from joint $i$, and the "
                         "inertia $I_{ci}$ about the axis through it normal to the plane")
    if kinds == "RP":
        table = dh_table([(pi / 2, 0, 0, None), (0, 0, None, 0)], "RP")
        links = (LinkInertia(m1, sp.Matrix([0, 0, d_c1]), _normal_inertia(I_c1, 1)),
                 LinkInertia(m2, sp.Matrix([0, 0, -d_c2]), _normal_inertia(I_c2, 1)))
        return Structure(kinds, table, links, (m1, m2, d_c1, d_c2, I_c1, I_c2), (0, 1), ("-y0",),
                         "link 1 has its centre of mass on the sliding axis $z_1$ at distance $d_{c1}$ from joint 1, "
                         "link 2 at distance $d_{c2}$ behind its end $O_2$; $I_{ci}$ is the inertia about the axis "
                         "through the centre of mass normal to the plane")
    if kinds == "PR":
        table = dh_table([(-pi / 2, 0, None, 0), (0, l2, 0, None)], "PR")
        links = (LinkInertia(m1, sp.zeros(3, 1), sp.zeros(3, 3)),
                 LinkInertia(m2, sp.Matrix([d_c2 - l2, 0, 0]), _normal_inertia(I_c2, 2)))
        return Structure(kinds, table, links, (m1, m2, l2, d_c2, I_c2), (0, 2), ("+z0", "-x0"),
                         "link 1 translates (only its mass $m_1$ acts); link 2 has its centre of mass on $x_2$ at "
                         "distance $d_{c2}$ from joint 2, and the inertia $I_{c2}$ about the axis through it normal "
                         "to the plane")
    if kinds == "PP":
        table = dh_table([(pi / 2, 0, None, pi / 2), (0, 0, None, 0)], "PP")
        links = (LinkInertia(m1, sp.zeros(3, 1), sp.zeros(3, 3)), LinkInertia(m2, sp.zeros(3, 1), sp.zeros(3, 3)))
        return Structure(kinds, table, links, (m1, m2), (0, 2), ("+z0", "-x0"),
                         "both links translate: only their masses $m_1$, $m_2$ act")
    raise ValueError(f"structure must be one of {STRUCTURES}, got {kinds!r}")


@lru_cache(maxsize=None)
def model(kinds: str, gravity: str | None) -> RobotModel:
    """M from the moving frames, c and S from its Christoffel symbols, g from U (gravity g0 along ``gravity``)."""
    S = structure(kinds)
    q = S.table.q
    qd = velocity_symbols(q)
    M = inertia_from_steps(moving_frames(S.table, list(S.links), qd), list(S.links), qd)
    Sm = coriolis_matrix(M, q, qd)
    c = (Sm * sp.Matrix(qd)).applyfunc(sp.expand)
    if gravity is None:
        g = sp.zeros(2, 1)
    else:
        g = gravity_vector(potential_energy_dh(S.table, list(S.links), G0 * sp.Matrix(UNIT_VECTORS[gravity])), q)
    return RobotModel(q, qd, M, c, g, Sm, S.params + (G0,))
