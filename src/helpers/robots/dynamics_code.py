"""Straight-line code for the numeric dynamics of a DH robot: M(q), c(q, qd), g(q), compiled once.

The symbolic M(q) of a 6R arm, expanded, is about 30,000 operations (3,900 after cse): fine for
reading, slow to evaluate and slow to compile. The same numbers follow from the Jacobian form of the
Newton-Euler equations, which costs a few hundred operations. In the base frame, with z_{j-1} the
axis of joint j, p_j the origin of frame j, p_ci and R_i the centre of mass and orientation of link i,
and ^0I_i = R_i ^iI_ci R_i^T its inertia tensor about the centre of mass:

    J_vi[:, j] = z_{j-1} x (p_ci - p_{j-1})  (revolute j <= i),   z_{j-1}  (prismatic j <= i)
    J_wi[:, j] = z_{j-1}                     (revolute j <= i),   0        (prismatic), 0 for j > i

    M(q)  = sum_i  m_i J_vi^T J_vi + J_wi^T ^0I_i J_wi
    g(q)  = - sum_i m_i J_vi^T g0
    c(q, qd) = sum_i  m_i J_vi^T a_ci + J_wi^T (^0I_i wd_i + w_i x ^0I_i w_i)

where w_i, wd_i and a_ci come from the forward recursion with qdd = 0 and no gravity (Siciliano et
al., Sec. 7.5, written in the base frame):

    revolute i:   w_i = w_{i-1} + qd_i z_{i-1}      wd_i = wd_{i-1} + qd_i w_{i-1} x z_{i-1}
                  a_i = a_{i-1} + wd_i x r_i + w_i x (w_i x r_i)
    prismatic i:  w_i = w_{i-1}                      wd_i = wd_{i-1}
                  a_i = a_{i-1} + 2 qd_i w_i x z_{i-1} + wd_i x r_i + w_i x (w_i x r_i)
    a_ci = a_i + wd_i x (p_ci - p_i) + w_i x (w_i x (p_ci - p_i)),       r_i = p_i - p_{i-1}.

The last line of c is the principle of virtual work applied to each link's Newton and Euler
equations (Kane's form): projecting m_i a_ci and the Euler torque on the link's Jacobians gives the
joint torques of the velocity terms. ``tests/test_dynamics_code.py`` checks all three against the
symbolic model and Pinocchio.

Each algorithm runs once on sympy symbols through a ``Tape``: every intermediate scalar that is
not a number or a symbol is given a name the first time it is computed, so the run records
straight-line code (no expression ever grows) that ``codegen`` compiles as C, or runs as flat
Python with ``math`` when there is no compiler.
"""
from __future__ import annotations

from typing import Callable, Sequence

import numpy as np
import sympy as sp

from helpers.robots import checks
from helpers.robots.dh import DHTable
from helpers.robots.moving_frames import LinkInertia


class Tape:
    """Names every intermediate value of a computation on symbols: ``tape(expr)`` is a symbol
    ``t_k`` standing for ``expr`` (a number or a symbol is returned as it is); ``assignments`` is
    the straight-line program, in order."""

    def __init__(self, prefix: str = "r2t"):
        self.assignments: list[tuple[sp.Symbol, sp.Expr]] = []
        self._names = sp.numbered_symbols(prefix, real=True)
        self._known: dict[sp.Expr, sp.Symbol] = {}

    def __call__(self, expr) -> sp.Expr:
        expr = sp.sympify(expr)
        if expr.is_Atom:
            return expr
        if expr not in self._known:  # the same value computed twice is named once
            name = next(self._names)
            self.assignments.append((name, expr))
            self._known[expr] = name
        return self._known[expr]

    def vector(self, entries) -> list[sp.Expr]:
        return [self(e) for e in entries]


def _cross(tape: Tape, a, b):
    return tape.vector([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _plus(tape: Tape, *vectors):
    return tape.vector([sp.Add(*(v[k] for v in vectors)) for k in range(3)])


def _scaled(tape: Tape, s, v):
    return tape.vector([s * x for x in v])


def _matvec(tape: Tape, A, v):
    return tape.vector([sp.Add(*(A[r][k] * v[k] for k in range(3))) for r in range(3)])


def _dot(a, b):
    return sp.Add(*(x * y for x, y in zip(a, b)))


class _Kinematics:
    """The frames of the robot in the base frame, recorded on a tape: z_{i-1}, p_i, R_i, p_ci, J_vi, J_wi."""

    def __init__(self, tape: Tape, table: DHTable, links: Sequence[LinkInertia]):
        t, n = tape, table.n
        R = [[sp.Integer(int(r == k)) for k in range(3)] for r in range(3)]
        p = [sp.Integer(0)] * 3
        self.z, self.p, self.R, self.p_c, self.I0 = [], [p], [], [], []
        for row, link in zip(table.rows, links):
            z_prev = [R[r][2] for r in range(3)]
            ct, st = t(sp.cos(row.theta)), t(sp.sin(row.theta))
            ca, sa = sp.cos(row.alpha), sp.sin(row.alpha)
            # ^{i-1}R_i and ^{i-1}r_{i-1,i} of the DH row (dh.rotation, dh.r_prev_in_prev)
            A = [[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0, sa, ca]]
            offset = _matvec(t, R, [row.a * ct, row.a * st, row.d])
            p = _plus(t, p, offset)
            R = [[t(sp.Add(*(R[r][k] * A[k][c] for k in range(3)))) for c in range(3)] for r in range(3)]
            self.z.append(z_prev)
            self.p.append(p)
            self.R.append(R)
            self.p_c.append(_plus(t, p, _matvec(t, R, list(sp.Matrix(link.r_c)))))
            I = sp.Matrix(link.I_c)
            RI = [[t(sp.Add(*(R[r][k] * I[k, c] for k in range(3)))) for c in range(3)] for r in range(3)]
            self.I0.append([[t(sp.Add(*(RI[r][k] * R[c][k] for k in range(3)))) for c in range(3)] for r in range(3)])
        self.revolute = [row.joint == "R" for row in table.rows]
        self.J_v, self.J_w = [], []
        zero = [sp.Integer(0)] * 3
        for i in range(n):
            J_v, J_w = [], []
            for j in range(n):
                if j > i:
                    J_v.append(zero), J_w.append(zero)
                elif self.revolute[j]:
                    arm = tape.vector([self.p_c[i][k] - self.p[j][k] for k in range(3)])
                    J_v.append(_cross(t, self.z[j], arm)), J_w.append(self.z[j])
                else:
                    J_v.append(self.z[j]), J_w.append(zero)
            self.J_v.append(J_v)
            self.J_w.append(J_w)


def inertia_program(table: DHTable, links: Sequence[LinkInertia]) -> tuple[Tape, list[sp.Expr]]:
    """The tape and the n x n entries (row by row) of M(q) = sum_i m_i J_vi^T J_vi + J_wi^T ^0I_i J_wi."""
    tape, n = Tape(), table.n
    K = _Kinematics(tape, table, links)
    M = [[sp.Integer(0)] * n for _ in range(n)]
    for i, link in enumerate(links):
        for k in range(i + 1):
            Iw = _matvec(tape, K.I0[i], K.J_w[i][k])
            for j in range(k + 1):
                term = link.m * _dot(K.J_v[i][j], K.J_v[i][k]) + _dot(K.J_w[i][j], Iw)
                M[j][k] = tape(M[j][k] + term)
    return tape, [M[min(r, c)][max(r, c)] for r in range(n) for c in range(n)]


def gravity_program(table: DHTable, links: Sequence[LinkInertia], g0) -> tuple[Tape, list[sp.Expr]]:
    """The tape and the entries of g(q) = - sum_i m_i J_vi^T g0."""
    tape, n = Tape(), table.n
    K = _Kinematics(tape, table, links)
    g0 = list(sp.Matrix(g0))
    g = [tape(-sp.Add(*(link.m * _dot(K.J_v[i][j], g0) for i, link in enumerate(links)))) for j in range(n)]
    return tape, g


def velocity_terms_program(table: DHTable, links: Sequence[LinkInertia], qd: Sequence[sp.Symbol]) -> tuple[Tape, list[sp.Expr]]:
    """The tape and the entries of c(q, qd) = sum_i m_i J_vi^T a_ci + J_wi^T (^0I_i wd_i + w_i x ^0I_i w_i)."""
    tape, n = Tape(), table.n
    K = _Kinematics(tape, table, links)
    zero = [sp.Integer(0)] * 3
    w, wd, a = zero, zero, zero
    c = [sp.Integer(0)] * n
    for i, link in enumerate(links):
        z, r = K.z[i], [K.p[i + 1][k] - K.p[i][k] for k in range(3)]
        if K.revolute[i]:
            wd = _plus(tape, wd, _scaled(tape, qd[i], _cross(tape, w, z)))
            w = _plus(tape, w, _scaled(tape, qd[i], z))
            a = _plus(tape, a, _cross(tape, wd, r), _cross(tape, w, _cross(tape, w, r)))
        else:
            a = _plus(tape, a, _scaled(tape, 2 * qd[i], _cross(tape, w, z)), _cross(tape, wd, r),
                      _cross(tape, w, _cross(tape, w, r)))
        arm = [K.p_c[i][k] - K.p[i + 1][k] for k in range(3)]
        a_c = _plus(tape, a, _cross(tape, wd, arm), _cross(tape, w, _cross(tape, w, arm)))
        f = _scaled(tape, link.m, a_c)
        Iw = _matvec(tape, K.I0[i], w)
        moment = _plus(tape, _matvec(tape, K.I0[i], wd), _cross(tape, w, Iw))
        for j in range(i + 1):
            c[j] = tape(c[j] + _dot(K.J_v[i][j], f) + _dot(K.J_w[i][j], moment))
    return tape, c


class CompiledDynamics:
    """M(q), c(q, qd) and g(q) of one DH robot by the programs above, compiled into one library.

    ``M(q, p)``, ``c(q, qd, p)``, ``g(q, p)`` take the parameter values ``p`` in the order of
    ``params``; the inputs are checked in the compiled code (a length or a non-finite entry raises
    ``ValueError`` naming q, qd or the parameter values).
    """

    def __init__(self, table: DHTable, links: Sequence[LinkInertia], g0, qd: Sequence[sp.Symbol],
                 params: Sequence[sp.Symbol], prefer: str = "C"):
        from helpers.robots.codegen import Program, compile_programs

        n, q, qd, params = table.n, tuple(table.q), tuple(qd), tuple(params)
        tape_M, M = inertia_program(table, links)
        tape_c, c = velocity_terms_program(table, links, qd)
        programs = {"M": (Program(tuple(tape_M.assignments), tuple(M), (n, n)), (q, params)),
                    "c": (Program(tuple(tape_c.assignments), tuple(c), (n, 1)), (q, qd, params))}
        if g0 is not None:
            tape_g, g = gravity_program(table, links, g0)
            programs["g"] = (Program(tuple(tape_g.assignments), tuple(g), (n, 1)), (q, params))
        self.n, self._f, self._bound = n, compile_programs(programs, prefer), {}
        self.kind = next(iter(self._f.values())).kind

    def _call(self, name: str, groups: tuple, labels: tuple[str, ...]) -> np.ndarray:
        try:
            return self._f[name](*groups)
        except ValueError:
            for values, label in zip(groups, labels):
                checks.finite_vector(values, None if label == "values" else self.n, label)
            raise

    def _with(self, name: str, p) -> Callable:
        """The function of q alone for these parameter values (kept while they stay the same)."""
        key = (name, tuple(p))
        cached = self._bound.get(name)
        if cached is None or cached[0] != key:
            f = self._f[name]
            cached = (key, f.bind_rest(p) if hasattr(f, "bind_rest") else (lambda q, f=f, p=p: f(q, p)))
            self._bound[name] = cached
        return cached[1]

    def M(self, q, p) -> np.ndarray:
        try:
            return self._with("M", p)(q)
        except ValueError:
            return self._call("M", (q, p), ("q", "values"))

    def c(self, q, qd, p) -> np.ndarray:
        return self._call("c", (q, qd, p), ("q", "qd", "values")).reshape(-1)

    def g(self, q, p) -> np.ndarray:
        if "g" not in self._f:
            checks.finite_vector(q, self.n, "q")
            return np.zeros(self.n)
        try:
            return self._with("g", p)(q).reshape(-1)
        except ValueError:
            return self._call("g", (q, p), ("q", "values")).reshape(-1)
