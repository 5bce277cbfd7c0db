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

Two ways in, one model out:

* ``RobotModel.from_energies(T, U, ...)``: from any T(q, qd) and U(q); every term expanded.
* ``RobotModel.from_dh(table, links, g0)``: straight from a DH table, the fast path. M comes from
  the Jacobians of the moving-frames velocities, the Christoffel symbols from dM/dq and g from
  the gradient of U, all on exact polynomials (``dh_ring``); M and g are expanded, while S and c
  stay collected on the Christoffel symbols (S_ij = sum_k c_ijk qd_k, c_i = sum_jk c_ijk qd_j qd_k).

Both give the same M, S, c and g after ``sympy.expand``. The functions below (Hessian, Christoffel,
gradient on expressions) are the expression path: ``from_energies`` falls back on them for energies
that are not polynomial with rational coefficients in sin, cos, the joint variables and parameters.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from itertools import compress
from typing import Callable

import numpy as np
import sympy as sp

from helpers.robots import checks
from helpers.robots.dh import DHTable, forward_kinematics
from helpers.robots.dh_ring import (DHRing, NotPolynomial, PolyEvaluator, build_ring, christoffel_polys, collector_paused,
                                    inertia_polys, link_jacobians, potential_polys)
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


_SEQUENCES = (list, tuple, np.ndarray)  # parameter values the compiled code reads (and checks) itself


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
        q, qd = tuple(q), tuple(qd)
        try:
            M, S, c, g = _terms_from_energy_polys(T, U, q, qd)
        except NotPolynomial:
            M, S, c, g = _terms_from_energy_exprs(T, U, q, qd)
        return cls(q, qd, M, c, g, S, tuple(params))

    @classmethod
    def from_dh(cls, table: DHTable, links: list[LinkInertia], g0=None, params=None) -> "RobotModel":
        """The full model M, S, c, g of a DH robot, by the fast path of the module docstring.

        ``g0``: gravity in the base frame (e.g. (0, 0, -g0)); None for no gravity. ``params``: the
        symbols left free (default: all of them but q, sorted by name). The terms equal, after
        ``sympy.expand``, those of ``from_energies(kinetic_energy(moving_frames(...)),
        potential_energy_dh(...))``; data that are not polynomial with rational coefficients (Floats)
        go that way.
        """
        from helpers.robots.moving_frames import kinetic_energy, moving_frames, velocity_symbols

        if len(links) != table.n:
            raise ValueError(f"{table.n} joints but inertial data for {len(links)} links")
        q, qd, n = table.q, velocity_symbols(table.q), table.n
        g0 = None if g0 is None else sp.Matrix(g0)
        if g0 is not None and g0.shape != (3, 1):
            raise ValueError(f"g0 must be a 3-vector, got shape {g0.shape}")
        table, links, g0 = _exact_data(table, links, g0)
        christoffel, default = None, params is None
        with collector_paused():
            try:
                R = build_ring(table, links, qd, extra=list(g0) if g0 is not None else ())
                M_polys = inertia_polys(R, link_jacobians(R, table, links), links)
                U = potential_polys(R, table, links, g0) if g0 is not None else R.ring.zero
            except NotPolynomial:
                T = kinetic_energy(moving_frames(table, links, qd))
                U = potential_energy_dh(table, links, g0) if g0 is not None else 0
                model = cls.from_energies(T, U, q, qd, ())
                M, S, c, g = model.M, model.S, model.c, model.g
            else:
                M = R.symmetric_matrix(M_polys, n)
                C_polys = christoffel_polys(R, M_polys, n)
                C = {key: R.expr(p) for key, p in C_polys.items()}
                sym = lambda i, j, k: C[(i, min(j, k), max(j, k))]  # noqa: E731
                S = sp.Matrix(n, n, lambda i, j: sp.Add(*[qd[k] * sym(i, j, k) for k in range(n)]))
                c = sp.Matrix([sp.Add(*[(1 if j == k else 2) * qd[j] * qd[k] * C[(i, j, k)]
                                        for j in range(n) for k in range(j, n)]) for i in range(n)])
                g_polys = [R.diff_q(U, k) for k in range(n)]
                g = sp.Matrix([R.expr(p) for p in g_polys])
                christoffel = (R, C_polys)
                if default:  # the generators that occur, read off the exponents
                    used = {i for p in (*M_polys.values(), *g_polys) for mono in p for i in compress(R._positions, mono)}
                    params = {R.gens[i] for i in used if isinstance(R.gens[i], sp.Symbol)}
            if default:
                if params is None:
                    params = set().union(*(x.free_symbols for x in (*M, *g)))
                params = sorted(set(params) - set(q) - set(qd), key=lambda x: x.name)
        model = cls(tuple(q), tuple(qd), M, c, g, S, tuple(params))
        model._numeric["dh"] = (table, links, g0)  # M_num, c_num, g_num compile from these (dynamics_code)
        if christoffel is not None:  # S_num and c_num evaluate the c_ijk on their polynomials
            numeric = _ChristoffelNumeric(christoffel, tuple(q), tuple(params), n)
            model._numeric["S"], model._numeric["c"] = numeric.S, numeric.c
        return model

    @property
    def n(self) -> int:
        return len(self.q)

    def lambdified(self, name: str, expr: sp.Matrix, args: tuple) -> Callable:
        """``expr`` lambdified over ``args`` (numpy, common subexpressions), made once per ``name``."""
        if name not in self._numeric:
            self._numeric[name] = sp.lambdify(args, expr, modules="numpy", cse=True)
        return self._numeric[name]

    def param_values(self, values) -> tuple[float, ...]:
        """The parameter values in the order of ``params``, from a dict or a sequence; ValueError if any
        is missing or not finite."""
        return tuple(checks.parameter_values(self.params, values)) if self.params else ()

    def checked_vector(self, x, name: str) -> np.ndarray:
        """``x`` as a float vector of n finite entries, or a ValueError that names it."""
        return checks.finite_vector(x, self.n, name)

    def compiled(self):
        """The compiled M, c and g of a model made by ``from_dh`` (``dynamics_code``: straight-line C
        from the Jacobian form of Newton-Euler, a few hundred operations), built on first use; None
        for other models, without a C compiler, or when the DH data hold a symbol that matters and
        is not among ``params``."""
        if "compiled" not in self._numeric:
            from helpers.robots.dynamics_code import CompiledDynamics

            dh, fast = self._numeric.get("dh"), None
            if dh is not None:
                table, links, g0 = dh
                kept = set(self.params) | set(self.q)
                unused = _data_symbols(table, links, g0) - kept
                used = set().union(*(x.free_symbols for x in (*self.M, *self.g))) if unused else set()
                if not unused & used:  # e.g. I_1x of a link turning about z only: absent from M, c, g
                    table, links, g0 = _substituted(table, links, g0, {s: 0 for s in unused})
                    try:
                        fast = CompiledDynamics(table, links, g0, self.qd, self.params)
                    except (RuntimeError, OSError):  # no C compiler: the lambdified terms
                        fast = None
            self._numeric["compiled"] = fast
        return self._numeric["compiled"]

    def M_num(self, q, values=None) -> np.ndarray:
        """M(q) for these parameter values: compiled code for a ``from_dh`` model, else lambdified."""
        if (fast := self.compiled()) is not None:  # a sequence goes to the compiled code as it is
            return fast.M(q, values if isinstance(values, _SEQUENCES) else self.param_values(values))
        p = self.param_values(values)
        f = self.lambdified("M", self.M, (self.q, self.params))
        return np.array(f(self.checked_vector(q, "q"), p), dtype=float)

    def M_function(self, values=None, prefer: str = "C") -> Callable[[np.ndarray], np.ndarray]:
        """q -> M(q) with the parameter values bound: the matrix of ``M_num``, by code generated once.

        A fast path for loops (simulation, benchmarks): ``codegen`` writes M after cse as C, compiled
        with the system compiler (``prefer="C"``), or as flat ``math`` Python when there is none. A
        q of the wrong length or not finite raises ``ValueError``, as in ``M_num``.
        """
        from helpers.robots.codegen import CompiledMatrix, fast_matrix_function

        fast = self.compiled() if prefer == "C" else None
        if fast is not None:  # the from_dh program
            return fast.bound("M", self.param_values(values))
        key = f"M_fast_{prefer}"
        if key not in self._numeric:
            self._numeric[key] = fast_matrix_function(self.M, (self.q, self.params), prefer)
        f, p = self._numeric[key], self.param_values(values)
        if isinstance(f, CompiledMatrix):
            return f.bind_rest(p)  # buffers of its own, holding these parameter values
        return lambda q: f(q, p)

    def c_num(self, q, qd, values=None) -> np.ndarray:
        if (fast := self.compiled()) is not None:
            return fast.c(q, qd, values if isinstance(values, _SEQUENCES) else self.param_values(values))
        p = self.param_values(values)
        f = self.lambdified("c", self.c, (self.q, self.qd, self.params))
        return np.array(f(self.checked_vector(q, "q"), self.checked_vector(qd, "qd"), p), dtype=float).reshape(-1)

    def c_function(self, values=None) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
        """(q, qd) -> c(q, qd) with the parameter values bound, for loops: the compiled code of a
        ``from_dh`` model, else ``c_num``."""
        p = self.param_values(values)
        fast = self.compiled()
        return fast.bound("c", p) if fast is not None else (lambda q, qd: self.c_num(q, qd, p))

    def g_num(self, q, values=None) -> np.ndarray:
        if (fast := self.compiled()) is not None:
            return fast.g(q, values if isinstance(values, _SEQUENCES) else self.param_values(values))
        p = self.param_values(values)
        f = self.lambdified("g", self.g, (self.q, self.params))
        return np.array(f(self.checked_vector(q, "q"), p), dtype=float).reshape(-1)

    def g_function(self, values=None) -> Callable[[np.ndarray], np.ndarray]:
        """q -> g(q) with the parameter values bound, for loops: the compiled code of a ``from_dh``
        model (without gravity, zeros), else ``g_num``."""
        p = self.param_values(values)
        fast = self.compiled()
        if fast is not None and fast._has_g:
            return fast.bound("g", p)
        return lambda q: self.g_num(q, p)

    def S_num(self, q, qd, values=None) -> np.ndarray:
        f = self.lambdified("S", self.S, (self.q, self.qd, self.params))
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


class _ChristoffelNumeric:
    """S(q, qd) = C(q) qd and c = S qd from the array C[i, j, k] = c_ijk, evaluated on its polynomials.

    ``lambdify`` of the Christoffel symbols of a 6R arm takes 10-20 s; ``PolyEvaluator`` reads them
    in a fraction of a second (built on first use) and evaluates them in about a millisecond.
    """

    def __init__(self, christoffel, q, params, n: int):
        (self._R, self._C), self._args, self._n, self._f = christoffel, (q, params), n, None
        self._keys = sorted(self._C)
        flat = lambda i, j, k: (i * n + j) * n + k  # noqa: E731
        self._at = np.array([flat(i, j, k) for i, j, k in self._keys])
        self._mirror = np.array([flat(i, k, j) for i, j, k in self._keys])

    def _array(self, q, values) -> np.ndarray:
        if self._f is None:
            self._f = PolyEvaluator(self._R, [self._C[key] for key in self._keys], self._args)
        values = self._f(np.asarray(q, dtype=float), list(values))
        C = np.zeros(self._n**3)
        C[self._at] = values
        C[self._mirror] = values
        return C.reshape((self._n,) * 3)

    def S(self, q, qd, values) -> np.ndarray:
        return self._array(q, values) @ np.asarray(qd, dtype=float)

    def c(self, q, qd, values) -> np.ndarray:
        qd = np.asarray(qd, dtype=float)
        return self.S(q, qd, values) @ qd


def _exact_data(table: DHTable, links: list[LinkInertia], g0):
    """The DH rows, links and g0 with every Float replaced by the rational of its decimal form."""
    def exact(e):
        e = sp.sympify(e)
        floats = e.atoms(sp.Float)
        return e.xreplace({f: sp.Rational(str(f)) for f in floats}) if floats else e

    data = [x for row in table.rows for x in (row.alpha, row.a, row.d, row.theta)]
    data += [x for link in links for x in (link.m, *sp.Matrix(link.r_c), *sp.Matrix(link.I_c))]
    data += list(g0) if g0 is not None else []
    if not any(sp.sympify(x).atoms(sp.Float) for x in data):
        return table, links, g0
    from helpers.robots.dh import DHRow

    rows = tuple(DHRow(exact(r.alpha), exact(r.a), exact(r.d), exact(r.theta), r.joint) for r in table.rows)
    links = [LinkInertia(exact(L.m), sp.Matrix(L.r_c).applyfunc(exact), sp.Matrix(L.I_c).applyfunc(exact)) for L in links]
    return DHTable(rows, table.q), links, (g0.applyfunc(exact) if g0 is not None else None)


def _data_symbols(table: DHTable, links: list[LinkInertia], g0) -> set:
    data = [x for row in table.rows for x in (row.alpha, row.a, row.d, row.theta)]
    data += [x for link in links for x in (link.m, *sp.Matrix(link.r_c), *sp.Matrix(link.I_c))]
    data += list(g0) if g0 is not None else []
    return set().union(*(sp.sympify(x).free_symbols for x in data))


def _substituted(table: DHTable, links: list[LinkInertia], g0, values: dict):
    """The DH rows, links and g0 with some symbols replaced (by the numbers in ``values``)."""
    if not values:
        return table, links, g0
    from helpers.robots.dh import DHRow

    sub = lambda e: sp.sympify(e).xreplace(values)  # noqa: E731
    rows = tuple(DHRow(sub(r.alpha), sub(r.a), sub(r.d), sub(r.theta), r.joint) for r in table.rows)
    links = [LinkInertia(sub(L.m), sp.Matrix(L.r_c).applyfunc(sub), sp.Matrix(L.I_c).applyfunc(sub)) for L in links]
    return DHTable(rows, table.q), links, (g0.applyfunc(sub) if g0 is not None else None)


def _terms_from_energy_exprs(T, U, q, qd):
    """M, S, c, g from T and U on expressions: the Hessian of the expanded T, ``coriolis_matrix``, ``gravity_vector``."""
    from helpers.robots.moving_frames import inertia_from_kinetic_energy

    M = inertia_from_kinetic_energy(sp.expand(T), qd).applyfunc(sp.expand)
    S = coriolis_matrix(M, q, qd)
    c = (S * sp.Matrix(qd)).applyfunc(sp.expand)
    g = gravity_vector(U, q)
    return M, S, c, g


def _terms_from_energy_polys(T, U, q, qd):
    """M, S, c, g of ``from_energies`` computed on polynomials, each expanded as the expression path has them.

    M_ab = d^2 T / dqd_a dqd_b, c_ijk from dM/dq, S_ij = sum_k c_ijk qd_k, c = S qd, g = dU/dq.
    Raises NotPolynomial when T or U is not a polynomial in its sin/cos atoms and symbols.
    """
    R = DHRing(q, [sp.sympify(T), sp.sympify(U)], qd)
    n = len(q)
    T, U = R.poly(T), R.poly(U)
    first = [R.diff_gen(T, x) for x in qd]
    M_polys = {(a, b): R.diff_gen(first[a], qd[b]) for a in range(n) for b in range(a, n)}
    if any(R.diff_gen(p, x) for p in M_polys.values() for x in qd):
        raise NotPolynomial("T is not quadratic in qd")
    C = christoffel_polys(R, M_polys, n)
    qd_polys = [R.gen_polys[R.index[x]] for x in qd]
    sym = lambda i, j, k: C[(i, min(j, k), max(j, k))]  # noqa: E731
    zero = R.ring.zero
    S_polys = [[sum((sym(i, j, k) * qd_polys[k] for k in range(n)), zero) for j in range(n)] for i in range(n)]
    c_polys = [sum((S_polys[i][j] * qd_polys[j] for j in range(n)), zero) for i in range(n)]
    M = R.symmetric_matrix(M_polys, n)
    S = R.matrix(S_polys)
    c = sp.Matrix([R.expr(p) for p in c_polys])
    g = sp.Matrix([R.expr(R.diff_q(U, k)) for k in range(n)])
    return M, S, c, g
