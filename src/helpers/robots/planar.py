"""Kinematics of a planar nR arm: the end-effector position p(q), the pointing angle alpha(q) and their Jacobians.

The arm is the DH chain with rows (alpha_i, a_i, d_i, theta_i) = (0, l_i, 0, q_i), so that

    p(q)     = sum_i l_i (cos(q_1 + ... + q_i), sin(q_1 + ... + q_i))       (the exam's f_p)
    alpha(q) = q_1 + ... + q_n                                              (f_alpha: last link's angle)
    J_p(q)   = dp/dq  (2 x n),        J_alpha = dalpha/dq = (1 ... 1)       (eqs. (6) and (5))

The expressions are derived once with sympy from the shared DH core (``helpers.robots.dh``) and
lambdified; every numeric method evaluates the lambdified functions only.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp
from sympy.simplify.fu import TR10i

from helpers.robots.checks import count, finite_vector, positive_vector
from helpers.robots.dh import dh_table, rotation, r_prev_in_moving


def planar_dh_position(table) -> tuple[sp.Matrix, sp.Expr]:
    """p(q) (2 x 1) and alpha(q) of a planar chain of revolute joints with parallel z axes.

    Walks the DH chain, p_i = p_{i-1} + ^0R_i ^i r_{i-1,i}, and folds each rotation into the angle
    sum with the sum-to-product rule cos a cos b - sin a sin b = cos(a + b) (sympy's ``TR10i``), so
    that p comes out as a sum of l_i cos(q_1 + ... + q_i) terms without a slow ``trigsimp``.
    """
    R, p = sp.eye(3), sp.zeros(3, 1)
    for row in table.rows:
        R = (R * rotation(row)).applyfunc(TR10i)
        p = p + R * r_prev_in_moving(row)
    alpha = sum(table.q)
    planar = sp.Matrix([[sp.cos(alpha), -sp.sin(alpha), 0], [sp.sin(alpha), sp.cos(alpha), 0], [0, 0, 1]])
    if p[2] != 0 or (R - planar).applyfunc(sp.simplify) != sp.zeros(3, 3):
        raise ValueError("not a planar chain: every DH alpha_i and d_i must be zero")
    return p[:2, :], alpha


class PlanarArm:
    """A planar nR arm with link lengths ``lengths`` (unit links by default)."""

    def __init__(self, n: int = 4, lengths=None):
        n = count(n, "n (the number of joints)")
        lengths = (1.0,) * n if lengths is None else tuple(positive_vector(np.ravel(lengths), len(np.ravel(lengths)), "lengths"))
        if len(lengths) != n:
            raise ValueError(f"lengths: {n} joints but {len(lengths)} link lengths")
        self.n, self.lengths = n, lengths
        sym_lengths = [sp.Integer(1) if l == 1 else sp.nsimplify(l) for l in lengths]
        self.table = dh_table([(0, l, 0, None) for l in sym_lengths], "R" * n)
        self.q = self.table.q
        self.p_sym, self.alpha_sym = planar_dh_position(self.table)
        self.J_p_sym = self.p_sym.jacobian(self.q)
        self.J_alpha_sym = sp.Matrix([[self.alpha_sym]]).jacobian(self.q)
        self._p = sp.lambdify([self.q], list(self.p_sym), "numpy")
        self._J_p = sp.lambdify([self.q], self.J_p_sym.tolist(), "numpy")
        self._J_alpha = np.array(self.J_alpha_sym.tolist(), dtype=float)

    def check_q(self, q) -> np.ndarray:
        """q as a float array of length n; a ValueError if it has the wrong size or is not finite."""
        return finite_vector(q, self.n, "q")

    def p(self, q) -> np.ndarray:
        """End-effector position p(q) = f_p(q), shape (2,)."""
        return np.array(self._p(self.check_q(q)), dtype=float)

    def alpha(self, q) -> float:
        """Orientation of the last link alpha(q) = q_1 + ... + q_n (not wrapped)."""
        return float(np.sum(self.check_q(q)))

    def J_p(self, q) -> np.ndarray:
        """Position Jacobian J_p(q) = df_p/dq, eq. (6), shape (2, n)."""
        return np.array(self._J_p(self.check_q(q)), dtype=float)

    @property
    def J_alpha(self) -> np.ndarray:
        """Orientation Jacobian J_alpha = (1 ... 1), eq. (5), shape (n,)."""
        return self._J_alpha[0].copy()


@lru_cache(maxsize=None)
def planar_arm(n: int = 4, lengths: tuple | None = None) -> PlanarArm:
    """The (cached) planar arm: derived once per (n, lengths)."""
    return PlanarArm(n, lengths)
