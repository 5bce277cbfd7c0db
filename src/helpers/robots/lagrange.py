"""Lagrangian dynamics from the energies: M(q), c(q, qd) via Christoffel symbols, S(q, qd) and g(q).

With T = 1/2 qd^T M(q) qd and a potential energy U(q), the Euler-Lagrange equations are

    M(q) qdd + c(q, qd) + g(q) = u,

where (De Luca's notation, Robotics 2)

    c_i(q, qd)   = qd^T C_i(q) qd,     C_i = 1/2 (dM_i/dq + (dM_i/dq)^T - dM/dq_i)     (M_i: column i)
    c_ijk        = 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i)                          (Christoffel)
    S_ij(q, qd)  = sum_k c_ijk qd_k     so that  c = S qd  and  Mdot - 2S  is skew-symmetric,
    g(q)         = (dU/dq)^T.

This module is the shared core that Exercises 1, 3 and 4 use; ``RobotModel`` bundles the symbolic
terms with their lambdified (numpy) versions, so numeric code never calls sympy.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import sympy as sp

from helpers.robots import checks
from helpers.robots.dh import DHTable, forward_kinematics
from helpers.robots.moving_frames import LinkInertia


def christoffel_symbols(M: sp.Matrix, q: tuple[sp.Symbol, ...]) -> list[list[list[sp.Expr]]]:
    """c[i][j][k] = 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i), the Christoffel symbols of the first kind."""
    n = len(q)
    dM = [M.diff(qk) for qk in q]  # dM[k][i, j] = dM_ij/dq_k
    return [
        [[sp.Rational(1, 2) * (dM[k][i, j] + dM[j][i, k] - dM[i][j, k]) for k in range(n)] for j in range(n)]
        for i in range(n)
    ]


def coriolis_matrix(M: sp.Matrix, q: tuple[sp.Symbol, ...], qd: tuple[sp.Symbol, ...]) -> sp.Matrix:
    """S(q, qd) with S_ij = sum_k c_ijk qd_k: the Christoffel factorization of the velocity terms."""
    c = christoffel_symbols(M, q)
    n = len(q)
    return sp.Matrix(n, n, lambda i, j: sp.expand(sum(c[i][j][k] * qd[k] for k in range(n))))


def coriolis_vector(M: sp.Matrix, q: tuple[sp.Symbol, ...], qd: tuple[sp.Symbol, ...]) -> sp.Matrix:
    """c(q, qd) = S(q, qd) qd, the Coriolis and centrifugal terms."""
    return (coriolis_matrix(M, q, qd) * sp.Matrix(qd)).applyfunc(sp.expand)


def gravity_vector(U: sp.Expr, q: tuple[sp.Symbol, ...]) -> sp.Matrix:
    """g(q) = (dU/dq)^T."""
    return sp.Matrix([sp.expand(sp.diff(U, qi)) for qi in q])


def mass_matrix_time_derivative(M: sp.Matrix, q: tuple[sp.Symbol, ...], qd: tuple[sp.Symbol, ...]) -> sp.Matrix:
    """Mdot(q, qd) = sum_k dM/dq_k qd_k."""
    return sum((M.diff(qk) * qdk for qk, qdk in zip(q, qd)), sp.zeros(*M.shape))


def potential_energy_dh(table: DHTable, links: list[LinkInertia], g0: sp.Matrix) -> sp.Expr:
    """U(q) = - sum_i m_i g0^T p_ci(q), with p_ci the CoM of link i in the base frame.

    ``g0`` is the gravity acceleration vector in the base frame, e.g. (0, 0, -9.81).
    """
    g0 = checks.expr_vector(g0, 3, "g0")
    if len(links) != table.n:
        raise ValueError(f"links: {table.n} joints but inertial data for {len(links)} links")
    U = 0
    for T0i, link in zip(forward_kinematics(table), links):
        p_c = T0i[:3, 3] + T0i[:3, :3] * sp.Matrix(link.r_c)
        U -= link.m * (g0.T * p_c)[0]
    return sp.expand(U)


@dataclass
class RobotModel:
    """The terms of M(q) qdd + c(q, qd) + g(q) = u, symbolic and lambdified.

    ``params`` are the symbols that stay free in the expressions (masses, lengths, ...); numeric
    functions take them as a last argument ``values`` (a dict symbol -> number or a sequence in
    the order of ``params``).
    """

    q: tuple[sp.Symbol, ...]
    qd: tuple[sp.Symbol, ...]
    M: sp.Matrix
    c: sp.Matrix
    g: sp.Matrix
    S: sp.Matrix
    params: tuple[sp.Symbol, ...] = ()
    _numeric: dict[str, Callable] = field(default_factory=dict, repr=False)

    @classmethod
    def from_energies(cls, T: sp.Expr, U: sp.Expr, q, qd, params=()) -> "RobotModel":
        """Derive M = Hessian of T in qd, then c and S from the Christoffel symbols, and g = dU/dq."""
        from helpers.robots.moving_frames import inertia_from_kinetic_energy

        q, qd = tuple(q), tuple(qd)
        M = inertia_from_kinetic_energy(sp.expand(T), qd).applyfunc(sp.expand)
        S = coriolis_matrix(M, q, qd)
        c = (S * sp.Matrix(qd)).applyfunc(sp.expand)
        g = gravity_vector(U, q)
        return cls(q, qd, M, c, g, S, tuple(params))

    @property
    def n(self) -> int:
        return len(self.q)

    def _function(self, name: str, expr: sp.Matrix, args: tuple) -> Callable:
        if name not in self._numeric:
            self._numeric[name] = sp.lambdify(args, expr, modules="numpy", cse=True)
        return self._numeric[name]

    def param_values(self, values) -> list[float]:
        """The parameter values in the order of ``params``, from a dict or a sequence; ValueError if any is missing or not finite."""
        if not self.params:
            return []
        return checks.parameter_values(self.params, values)

    def checked_vector(self, x, name: str) -> np.ndarray:
        """``x`` as a float vector of n finite entries, or a ValueError that names it."""
        return checks.finite_vector(x, self.n, name)

    def M_num(self, q, values=None) -> np.ndarray:
        f = self._function("M", self.M, (self.q, self.params))
        return np.array(f(self.checked_vector(q, "q"), self.param_values(values)), dtype=float)

    def M_function(self, values=None, prefer: str = "C") -> Callable[[np.ndarray], np.ndarray]:
        """q -> M(q) with the parameter values bound: the matrix of ``M_num``, by code generated once.

        A fast path for loops (simulation, benchmarks): ``codegen`` writes M after cse as C, compiled
        with the system compiler (``prefer="C"``), or as flat ``math`` Python when there is none. A
        q of the wrong length or not finite raises ``ValueError``, as in ``M_num``.
        """
        from helpers.robots.codegen import CompiledMatrix, fast_matrix_function

        key = f"M_fast_{prefer}"
        if key not in self._numeric:
            self._numeric[key] = fast_matrix_function(self.M, (self.q, self.params), prefer)
        f, p = self._numeric[key], self.param_values(values)
        if isinstance(f, CompiledMatrix):
            return f.bind_rest(p)  # buffers of its own, holding these parameter values
        return lambda q: f(q, p)

    def c_num(self, q, qd, values=None) -> np.ndarray:
        f = self._function("c", self.c, (self.q, self.qd, self.params))
        return np.array(f(self.checked_vector(q, "q"), self.checked_vector(qd, "qd"), self.param_values(values)), dtype=float).reshape(-1)

    def g_num(self, q, values=None) -> np.ndarray:
        f = self._function("g", self.g, (self.q, self.params))
        return np.array(f(self.checked_vector(q, "q"), self.param_values(values)), dtype=float).reshape(-1)

    def S_num(self, q, qd, values=None) -> np.ndarray:
        f = self._function("S", self.S, (self.q, self.qd, self.params))
        return np.array(f(self.checked_vector(q, "q"), self.checked_vector(qd, "qd"), self.param_values(values)), dtype=float)

    def forward_dynamics(self, q, qd, u, values=None) -> np.ndarray:
        """qdd = M(q)^{-1} (u - c(q, qd) - g(q))."""
        u = self.checked_vector(u, "u")
        rhs = u - self.c_num(q, qd, values) - self.g_num(q, values)
        return np.linalg.solve(self.M_num(q, values), rhs)

    def subs(self, values: dict) -> "RobotModel":
        """The same model with some parameters replaced by numbers (or other expressions)."""
        keep = tuple(p for p in self.params if p not in values)
        sub = lambda m: m.subs(values)  # noqa: E731
        return RobotModel(self.q, self.qd, sub(self.M), sub(self.c), sub(self.g), sub(self.S), keep)
