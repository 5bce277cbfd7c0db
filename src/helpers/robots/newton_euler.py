"""Inverse dynamics by the recursive Newton-Euler algorithm, for a DH robot of R/P joints (standard DH).

Notation (Siciliano et al., ch. 7.5; De Luca's Robotics 2), everything of link i expressed in its own
DH frame i: ^{i-1}R_i from the DH row, ^ir_{i-1,i} = (a_i, d_i sin alpha_i, d_i cos alpha_i) the origin
O_i seen from O_{i-1}, ^iz_{i-1} = ^{i-1}R_i^T z = (0, sin alpha_i, cos alpha_i) the axis of joint i,
^ir_ci the centre of mass C_i from O_i, m_i and ^iI_ci (about C_i) the link's inertia
(``moving_frames.LinkInertia``), sigma_i = 1 for a prismatic joint and 0 for a revolute one.

Forward recursion (i = 1 ... n), from the base at rest, with gravity as an acceleration of the base:

    ^0w_0 = 0,   ^0wd_0 = 0,   ^0a_0 = -g_0
    ^iw_i   = ^{i-1}R_i^T (^{i-1}w_{i-1} + (1 - sigma_i) qd_i z)
    ^iwd_i  = ^{i-1}R_i^T (^{i-1}wd_{i-1} + (1 - sigma_i) (qdd_i z + qd_i ^{i-1}w_{i-1} x z))
    ^ia_i   = ^{i-1}R_i^T (^{i-1}a_{i-1} + sigma_i qdd_i z) + sigma_i 2 qd_i ^iw_i x ^iz_{i-1}
              + ^iwd_i x ^ir_{i-1,i} + ^iw_i x (^iw_i x ^ir_{i-1,i})
    ^ia_ci  = ^ia_i + ^iwd_i x ^ir_ci + ^iw_i x (^iw_i x ^ir_ci)

so that ^ia_i and ^ia_ci are the accelerations of O_i and C_i minus g_0 (in frame i). The angular
velocity in the cross products is ^iw_i, which already holds qd_i: with ^{i-1}w_{i-1} (and the
offset ^{i-1}r_{i-1,i} of frame i-1) one gets the modified-DH (Craig) form, wrong for a standard table.

Backward recursion (i = n ... 1), with no load on the end effector (^{n+1}f_{n+1} = ^{n+1}n_{n+1} = 0).
^if_i and ^in_i are the force and the moment (about O_{i-1}) that link i-1 exerts on link i, in frame i:

    ^if_i = ^iR_{i+1} ^{i+1}f_{i+1} + m_i ^ia_ci
    ^in_i = ^iR_{i+1} ^{i+1}n_{i+1} + (^ir_{i-1,i} + ^ir_ci) x ^if_i - ^ir_ci x ^iR_{i+1} ^{i+1}f_{i+1}
            + ^iI_ci ^iwd_i + ^iw_i x (^iI_ci ^iw_i)

(Newton for link i: its mass times a_ci + g_0 is f_i - f_{i+1}; Euler about C_i, with f_i acting at
O_{i-1} and -f_{i+1} at O_i.) The joint torque or force is the component along the joint axis:

    tau_i = ^in_i^T ^iz_{i-1}   (revolute),      tau_i = ^if_i^T ^iz_{i-1}   (prismatic),

i.e. n_i^T z or f_i^T z written in frame i-1. Then tau = M(q) qdd + c(q, qd) + g(q) (``lagrange``).

Two ways to run it: ``newton_euler_symbolic`` on sympy expressions (every entry expanded), and
``NewtonEuler``, which lambdifies the DH rows and link data once and then runs on numpy 3-vectors (a
slider callback, a verification loop). Both run the one recursion ``_recursion``. Its keyword
``mistake`` gives the typical wrong recursions of a student, for an exercise's feedback:
``"no_gravity"`` (^0a_0 = 0), ``"gravity_sign"`` (^0a_0 = +g_0), ``"no_euler"`` (wd x r dropped),
``"no_centripetal"`` (w x (w x r) dropped), ``"no_coupling"`` (qd_i w_{i-1} x z and 2 qd_i w x z
dropped), ``"modified_dh"`` (the Craig form above).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import sympy as sp

from helpers.robots import checks
from helpers.robots.dh import DHTable
from helpers.robots.moving_frames import LinkInertia

MISTAKES = ("no_gravity", "gravity_sign", "no_euler", "no_centripetal", "no_coupling", "modified_dh")


@dataclass(frozen=True)
class NewtonEulerResult:
    """The recursion's vectors, link by link (index i - 1 for link i), each in frame i, and tau."""

    omega: tuple          # ^iw_i
    omega_dot: tuple      # ^iwd_i
    a: tuple              # ^ia_i, the acceleration of O_i minus g_0
    a_c: tuple            # ^ia_ci, the acceleration of C_i minus g_0
    f: tuple              # ^if_i, the force of link i-1 on link i
    n: tuple              # ^in_i, the moment of link i-1 on link i about O_{i-1}
    tau: object           # (tau_1, ..., tau_n)


class _Numpy:
    """3-vector algebra on numpy arrays."""
    zero = staticmethod(lambda: np.zeros(3))
    cross = staticmethod(lambda a, b: np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                                                a[0] * b[1] - a[1] * b[0]]))  # np.cross costs 20x more on 3-vectors
    dot = staticmethod(lambda a, b: float(a @ b))
    mul = staticmethod(lambda A, x: A @ x)
    mul_t = staticmethod(lambda A, x: A.T @ x)
    tidy = staticmethod(lambda x: x)
    vector = staticmethod(lambda xs: np.array(xs, dtype=float))


class _Sympy:
    """3-vector algebra on sympy column matrices, every entry expanded."""
    zero = staticmethod(lambda: sp.zeros(3, 1))
    cross = staticmethod(lambda a, b: a.cross(b))
    dot = staticmethod(lambda a, b: sp.expand((a.T * b)[0]))
    mul = staticmethod(lambda A, x: A * x)
    mul_t = staticmethod(lambda A, x: A.T * x)
    tidy = staticmethod(lambda x: x.applyfunc(sp.expand))
    vector = staticmethod(lambda xs: sp.Matrix(xs))


def _recursion(ops, kinds: str, R: Sequence, r: Sequence, links: Sequence, qd, qdd, g0, mistake: str | None):
    """The forward and backward recursions of the module docstring.

    ``R[i]`` = ^{i-1}R_i, ``r[i]`` = ^ir_{i-1,i}; ``links[i]`` = (m_i, ^ir_ci, ^iI_ci); ``g0`` in frame 0.
    """
    if mistake is not None and mistake not in MISTAKES:
        raise ValueError(f"mistake must be None or one of {MISTAKES}, got {mistake!r}")
    z = ops.vector([0, 0, 1])
    euler, centripetal = mistake != "no_euler", mistake != "no_centripetal"
    coupling, modified = mistake != "no_coupling", mistake == "modified_dh"
    w, wd = ops.zero(), ops.zero()
    a = ops.zero() if mistake == "no_gravity" else (g0 if mistake == "gravity_sign" else -1 * g0)
    omega, omega_dot, acc, acc_c = [], [], [], []
    for kind, Ri, ri, (m, r_c, I_c), qdi, qddi in zip(kinds, R, r, links, qd, qdd):
        z_prev = ops.mul_t(Ri, z)                                         # ^iz_{i-1}
        if kind == "R":
            w_new = ops.mul_t(Ri, w + qdi * z)
            wd_new = ops.mul_t(Ri, wd + qddi * z + (qdi * ops.cross(w, z) if coupling else ops.zero()))
            a_joint = ops.mul_t(Ri, a)
        else:
            w_new, wd_new = ops.mul_t(Ri, w), ops.mul_t(Ri, wd)
            a_joint = ops.mul_t(Ri, a + qddi * z) + (2 * qdi * ops.cross(w_new, z_prev) if coupling else ops.zero())
        if modified:  # Craig's form on a standard table: w_{i-1}, wd_{i-1} and the offset in frame i-1
            p = ops.mul(Ri, ri)
            a_new = a_joint + ops.mul_t(Ri, (ops.cross(wd, p) if euler else ops.zero())
                                        + (ops.cross(w, ops.cross(w, p)) if centripetal else ops.zero()))
        else:
            a_new = a_joint + (ops.cross(wd_new, ri) if euler else ops.zero()) \
                + (ops.cross(w_new, ops.cross(w_new, ri)) if centripetal else ops.zero())
        w, wd, a = ops.tidy(w_new), ops.tidy(wd_new), ops.tidy(a_new)
        a_c = a + (ops.cross(wd, r_c) if euler else ops.zero()) + (ops.cross(w, ops.cross(w, r_c)) if centripetal else ops.zero())
        omega.append(w), omega_dot.append(wd), acc.append(a), acc_c.append(ops.tidy(a_c))
    n = len(kinds)
    f_next, n_next = ops.zero(), ops.zero()
    forces, moments, tau = [None] * n, [None] * n, [None] * n
    for i in reversed(range(n)):
        m, r_c, I_c = links[i]
        if i + 1 < n:
            f_next, n_next = ops.mul(R[i + 1], forces[i + 1]), ops.mul(R[i + 1], moments[i + 1])
        f = ops.tidy(f_next + m * acc_c[i])
        moment = (n_next + ops.cross(r[i] + r_c, f) - ops.cross(r_c, f_next)
                  + ops.mul(I_c, omega_dot[i]) + ops.cross(omega[i], ops.mul(I_c, omega[i])))
        forces[i], moments[i] = f, ops.tidy(moment)
        z_prev = ops.mul_t(R[i], z)
        tau[i] = ops.dot(moments[i] if kinds[i] == "R" else forces[i], z_prev)
    return NewtonEulerResult(tuple(omega), tuple(omega_dot), tuple(acc), tuple(acc_c), tuple(forces),
                             tuple(moments), ops.vector(tau))


def _rotation(alpha, theta, cos, sin, matrix):
    """^{i-1}R_i = Rot_z(theta) Rot_x(alpha) (``dh.rotation``), for numbers or expressions."""
    ca, sa, ct, st = cos(alpha), sin(alpha), cos(theta), sin(theta)
    return matrix([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0, sa, ca]])


def newton_euler_symbolic(table: DHTable, links: Sequence[LinkInertia], g0, qd=None, qdd=None,
                          mistake: str | None = None) -> NewtonEulerResult:
    """The recursion on sympy expressions: ^iw_i ... ^in_i as 3x1 matrices, tau as an n x 1 matrix.

    ``g0``: the gravity acceleration in frame 0 (e.g. (0, 0, -g0)); ``qd``, ``qdd`` default to the
    symbols qd_i, qdd_i named after q (q1 -> qd1, qdd1). Every entry is expanded.
    """
    from helpers.robots.moving_frames import velocity_symbols

    if len(links) != table.n:
        raise ValueError(f"links: {table.n} joints but inertial data for {len(links)} links")
    g0 = checks.expr_vector(g0, 3, "g0")
    qd = tuple(qd) if qd is not None else velocity_symbols(table.q)
    qdd = tuple(qdd) if qdd is not None else acceleration_symbols(table.q)
    for name, x in (("qd", qd), ("qdd", qdd)):
        if len(x) != table.n:
            raise ValueError(f"{name} must have {table.n} entries, got {len(x)}")
    R = [_rotation(row.alpha, row.theta, sp.cos, sp.sin, sp.Matrix) for row in table.rows]
    r = [sp.Matrix([row.a, row.d * sp.sin(row.alpha), row.d * sp.cos(row.alpha)]) for row in table.rows]
    data = [(L.m, sp.Matrix(L.r_c), sp.Matrix(L.I_c)) for L in links]
    return _recursion(_Sympy, table.joint_types, R, r, data, qd, qdd, g0, mistake)


def acceleration_symbols(q: Sequence[sp.Symbol]) -> tuple[sp.Symbol, ...]:
    """qdd_i, the joint accelerations, named after q (q1 -> qdd1)."""
    return tuple(sp.Symbol(qi.name.replace("q", "qdd", 1), real=True) for qi in q)


class NewtonEuler:
    """The numeric recursion for one DH robot and any parameter values: sympy runs once, here.

    ``params``: the symbols of the table and links that are given numbers at each call (``values``,
    a dict by symbol or a sequence in this order).
    """

    def __init__(self, table: DHTable, links: Sequence[LinkInertia], params: Sequence[sp.Symbol] = ()):
        if len(links) != table.n:
            raise ValueError(f"links: {table.n} joints but inertial data for {len(links)} links")
        self.table, self.params, self.n = table, tuple(params), table.n
        rows = [[row.alpha, row.a, row.d, row.theta] for row in table.rows]
        inert = [[L.m, *sp.Matrix(L.r_c), *sp.Matrix(L.I_c)] for L in links]
        exprs = [sp.sympify(e) for e in sum(rows + inert, [])]
        free = set().union(*(e.free_symbols for e in exprs)) - set(self.params) - set(table.q)
        if free:
            raise ValueError(f"params: the robot also depends on {sorted(map(str, free))}")
        self._rows = sp.lambdify([table.q, self.params], rows, modules="math")
        self._links = sp.lambdify([self.params], inert, modules="math")

    def _values(self, values) -> list[float]:
        """The parameter values in the order of params: a dict by symbol, or a sequence (checked as a vector, fast)."""
        if not self.params:
            return []
        if isinstance(values, dict):
            return checks.parameter_values(self.params, values)
        return list(checks.finite_vector(values, len(self.params), "values"))

    def geometry(self, q, values=()) -> tuple[list[np.ndarray], list[np.ndarray], list[np.ndarray]]:
        """(^{i-1}R_i, ^ir_{i-1,i}, ^iz_{i-1}) of every link at q, as numpy arrays."""
        q = checks.finite_vector(q, self.n, "q")
        p = self._values(values)
        R, r, z = [], [], []
        for alpha, a, d, theta in self._rows(list(q), p):
            R.append(_rotation(alpha, theta, np.cos, np.sin, np.array))
            r.append(np.array([a, d * np.sin(alpha), d * np.cos(alpha)], dtype=float))
            z.append(np.array([0.0, np.sin(alpha), np.cos(alpha)]))
        return R, r, z

    def link_data(self, values=()) -> list[tuple[float, np.ndarray, np.ndarray]]:
        """(m_i, ^ir_ci, ^iI_ci) of every link for ``values``."""
        p = self._values(values)
        out = []
        for i, x in enumerate(self._links(p), start=1):
            m = checks.positive(x[0], f"values: the mass of link {i}")
            out.append((m, np.array(x[1:4], dtype=float), np.array(x[4:13], dtype=float).reshape(3, 3)))
        return out

    def __call__(self, q, qd, qdd, values=(), g0=(0.0, 0.0, -9.81), mistake: str | None = None) -> NewtonEulerResult:
        """The recursion at (q, qd, qdd) with gravity ``g0`` (in frame 0, m/s^2), on numpy arrays."""
        qd = checks.finite_vector(qd, self.n, "qd")
        qdd = checks.finite_vector(qdd, self.n, "qdd")
        g0 = checks.finite_vector(g0, 3, "g0")
        R, r, _ = self.geometry(q, values)
        return _recursion(_Numpy, self.table.joint_types, R, r, self.link_data(values), qd, qdd, g0, mistake)

    def tau(self, q, qd, qdd, values=(), g0=(0.0, 0.0, -9.81)) -> np.ndarray:
        """tau = M(q) qdd + c(q, qd) + g(q), by the recursion."""
        return self(q, qd, qdd, values, g0).tau
