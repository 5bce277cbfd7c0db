"""A minimal linear parametrization of the inertial term M(q) qdd, found by the code.

For any serial robot, the entries of M(q) are polynomials in

    c_i = cos q_i, s_i = sin q_i   (revolute joints),   q_i   (prismatic joints),

and in the link parameters (masses, lengths, CoM distances, inertias). Writing every entry in a
*canonical* form, in which the identity s_i^2 = 1 - c_i^2 has been used until no s_i appears
squared, turns each entry into a unique sum

    M_ik(q) = sum_f  f(q) p_ikf(params),                                           (1)

where the f are distinct monomials in (c_i, s_i, q_i), which are linearly independent functions of q,
and the p_ikf are polynomials in the parameters. The dynamic coefficients rho are a basis of the
linear span (over the rationals) of all the p_ikf: every p_ikf = sum_l K_ikf,l rho_l, so that

    (M(q) qdd)_i = sum_k M_ik qdd_k = sum_l Y_il(q, qdd) rho_l,
    Y_il = sum_k sum_f K_ikf,l f(q) qdd_k,                                          (2)

that is M(q) qdd = Y(q, qdd) rho identically. The parametrization is minimal: the rho_l are
linearly independent functions of the parameters and the columns of Y are linearly independent
functions of (q, qdd). The certificate of the second fact is numeric: Y stacked over random
samples (q, qdd) has full column rank (``rank_certificate``).

Among the many bases of the span, the code picks the coefficients with the fewest terms: the
distinct p_ikf are scanned from the shortest, each is kept when it is independent of those kept
before, and then a kept coefficient is replaced by (rho_a + t rho_b) whenever that has fewer terms
(``_fewer_terms``). This is how the code finds, for the exam's 3R, the same six coefficients as the
printed solution, with no expression typed in.

No trigsimp is used: the canonical form is a polynomial remainder modulo s_i^2 + c_i^2 - 1 (a
Groebner basis, so the remainder is unique), computed in sympy's sparse polynomial rings. A 6R arm
is parametrized in about a second.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from math import gcd
from typing import Callable

import numpy as np
import sympy as sp
from sympy.polys.rings import ring

from helpers.robots.checks import finite_number, finite_vector

# ---------------------------------------------------------------------------------------------
# Canonical form of one entry of M(q)
# ---------------------------------------------------------------------------------------------


def joint_kinds(M: sp.Matrix, q) -> tuple[str, ...]:
    """'R' for a q_i found inside cos/sin in M, 'P' for a q_i that appears only polynomially."""
    trig_args = set()
    for atom in M.atoms(sp.sin, sp.cos):
        trig_args |= atom.args[0].free_symbols
    kinds = []
    for qi in q:
        kinds.append("R" if qi in trig_args else "P")
    return tuple(kinds)


@dataclass(frozen=True)
class TrigRing:
    """The polynomial ring Q[s_i, c_i (revolute), q_i (prismatic), params], lex order with the s_i first."""

    q: tuple[sp.Symbol, ...]
    kinds: tuple[str, ...]
    params: tuple[sp.Symbol, ...]
    ring: object = field(repr=False)
    n_function_gens: int  # the first generators are functions of q; the others are parameters
    function_exprs: tuple[sp.Expr, ...]  # sin(q_i), cos(q_i) or q_i, one per function generator
    unit_circle: tuple = field(repr=False)  # the polynomials s_i^2 + c_i^2 - 1

    @classmethod
    def build(cls, q, kinds, params) -> "TrigRing":
        q, params = tuple(q), tuple(params)
        revolute = [qi for qi, k in zip(q, kinds) if k == "R"]
        prismatic = [qi for qi, k in zip(q, kinds) if k == "P"]
        s = [sp.Dummy(f"s_{qi.name}") for qi in revolute]
        c = [sp.Dummy(f"c_{qi.name}") for qi in revolute]
        gens = s + c + prismatic + list(params)
        R, *G = ring(gens, sp.QQ, sp.lex)
        nr = len(revolute)
        unit = tuple(G[i] ** 2 + G[nr + i] ** 2 - 1 for i in range(nr))
        exprs = tuple([sp.sin(qi) for qi in revolute] + [sp.cos(qi) for qi in revolute] + prismatic)
        return cls(q, tuple(kinds), params, R, 2 * nr + len(prismatic), exprs, unit)

    def canonical(self, expr: sp.Expr):
        """The entry as a ring element, reduced modulo s_i^2 + c_i^2 = 1 (no s_i squared left)."""
        expr = sp.sympify(expr)
        replace = {}
        for atom in expr.atoms(sp.sin, sp.cos):
            replace[atom] = sp.expand_trig(atom)
        expr = sp.expand(expr.xreplace(replace)) if replace else sp.expand(expr)
        gens = self.ring.symbols
        nr = sum(k == "R" for k in self.kinds)
        revolute = [qi for qi, k in zip(self.q, self.kinds) if k == "R"]
        to_gens = {}
        for i, qi in enumerate(revolute):
            to_gens[sp.sin(qi)] = gens[i]
            to_gens[sp.cos(qi)] = gens[nr + i]
        expr = expr.xreplace(to_gens)
        leftover = expr.free_symbols - set(gens)
        if leftover or expr.has(sp.sin, sp.cos):
            raise ValueError(
                "M(q) must be a polynomial in cos q_i, sin q_i (revolute), q_i (prismatic) and the "
                f"parameters {self.params}; it also contains {sorted(map(str, leftover)) or 'other trigonometric terms'}"
            )
        try:
            p = self.ring.from_expr(expr)
        except (ValueError, sp.PolynomialError) as exc:
            raise ValueError(f"an entry of M(q) is not polynomial in the parameters: {exc}") from None
        return p.rem(list(self.unit_circle)) if self.unit_circle else p

    def split(self, p) -> dict[tuple, dict[tuple, object]]:
        """{function monomial: {parameter monomial: coefficient}}, the decomposition (1)."""
        k = self.n_function_gens
        out: dict[tuple, dict[tuple, object]] = {}
        for mono, coeff in p.terms():
            out.setdefault(mono[:k], {})[mono[k:]] = coeff
        return out

    def function_expr(self, mono: tuple) -> sp.Expr:
        """The function f(q) of a function monomial, with sin, cos and q_i."""
        return sp.Mul(*(e**x for e, x in zip(self.function_exprs, mono) if x))

    def param_expr(self, poly: dict) -> sp.Expr:
        """A parameter polynomial {monomial: coefficient} as a sympy expression."""
        return sp.Add(
            *(sp.Rational(int(c.numerator), int(c.denominator)) * sp.Mul(*(p**x for p, x in zip(self.params, mono) if x))
              for mono, c in sorted(poly.items(), reverse=True))
        )


# ---------------------------------------------------------------------------------------------
# Linear algebra over Q on sparse vectors {monomial: coefficient}
# ---------------------------------------------------------------------------------------------


def _normalized(poly: dict) -> dict:
    """The same polynomial scaled to integer coefficients with gcd 1 and a positive first term."""
    fr = {m: Fraction(int(c.numerator), int(c.denominator)) for m, c in poly.items()}
    den = 1
    for c in fr.values():
        den = den * c.denominator // gcd(den, c.denominator)
    ints = {m: int(c * den) for m, c in fr.items()}
    g = 0
    for v in ints.values():
        g = gcd(g, v)
    lead = ints[max(ints)]
    sign = 1 if lead > 0 else -1
    return {m: Fraction(sign * v, g) for m, v in ints.items()}


def _axpy(x: dict, t: Fraction, y: dict) -> dict:
    """x + t y."""
    out = dict(x)
    for m, c in y.items():
        v = out.get(m, 0) + t * c
        if v:
            out[m] = v
        else:
            out.pop(m, None)
    return out


class _Echelon:
    """Reduced echelon rows of a growing set of vectors, each row tracking its combination of inputs."""

    def __init__(self):
        self.rows: list[tuple[tuple, dict, dict]] = []  # (pivot, vector, combination {input index: coeff})

    def reduce(self, v: dict) -> tuple[dict, dict]:
        """v minus its projection on the rows: (remainder, combination such that v = remainder + sum)."""
        v, combo = dict(v), {}
        for pivot, row, row_combo in self.rows:
            c = v.get(pivot)
            if c:
                t = c / row[pivot]
                v = _axpy(v, -t, row)
                for j, cj in row_combo.items():
                    combo[j] = combo.get(j, 0) + t * cj
        return v, {j: c for j, c in combo.items() if c}

    def add(self, v: dict, index: int) -> bool:
        """Add input ``index`` if it is independent of the rows; return whether it was added."""
        rem, combo = self.reduce(v)
        if not rem:
            return False
        new_combo = {j: -c for j, c in combo.items()}
        new_combo[index] = new_combo.get(index, 0) + 1
        pivot = max(rem)
        # keep the rows reduced: eliminate the new pivot from the existing rows
        rows = []
        for p, row, row_combo in self.rows:
            c = row.get(pivot)
            if c:
                t = c / rem[pivot]
                row = _axpy(row, -t, rem)
                row_combo = dict(row_combo)
                for j, cj in new_combo.items():
                    row_combo[j] = row_combo.get(j, 0) - t * cj
                row_combo = {j: x for j, x in row_combo.items() if x}
            rows.append((p, row, row_combo))
        rows.append((pivot, rem, new_combo))
        self.rows = rows
        return True

    def coordinates(self, v: dict) -> dict:
        """The coordinates of v on the inputs that were added (raises if v is not in their span)."""
        rem, combo = self.reduce(v)
        if rem:
            raise ArithmeticError("vector not in the span of the basis")
        return combo


def _key(poly: dict):
    return (len(poly), sorted(poly.items()))


def _fewer_terms(basis: list[dict], max_rounds: int = 20) -> list[dict]:
    """Replace rho_a by (rho_a + t rho_b), normalized, while that lowers its number of terms."""
    basis = [dict(b) for b in basis]
    for _ in range(max_rounds):
        improved = False
        for a in range(len(basis)):
            for b in range(len(basis)):
                if a == b:
                    continue
                best = basis[a]
                for m in set(basis[a]) & set(basis[b]):
                    candidate = _axpy(basis[a], -basis[a][m] / basis[b][m], basis[b])
                    if candidate and _key(candidate) < _key(best):
                        best = candidate
                if best is not basis[a]:
                    basis[a] = _normalized(best)
                    improved = True
        if not improved:
            break
    return basis


# ---------------------------------------------------------------------------------------------
# The parametrization
# ---------------------------------------------------------------------------------------------


@dataclass
class LinearParametrization:
    """M(q) qdd = Y(q, qdd) rho, with rho a minimal set of dynamic coefficients."""

    q: tuple[sp.Symbol, ...]
    qdd: tuple[sp.Symbol, ...]
    params: tuple[sp.Symbol, ...]
    rho: sp.Matrix  # r x 1, expressions in the parameters
    Y: sp.Matrix  # n x r, expressions in q and qdd
    functions: tuple[sp.Expr, ...]  # the distinct functions f(q) of (1) found in M(q)
    _numeric: dict[str, Callable] = field(default_factory=dict, repr=False)

    @property
    def n_coefficients(self) -> int:
        return self.rho.shape[0]

    def Y_num(self, q, qdd) -> np.ndarray:
        """The regressor at one (q, qdd), lambdified once."""
        if "Y" not in self._numeric:
            self._numeric["Y"] = sp.lambdify((self.q, self.qdd), self.Y, modules="numpy", cse=True)
        q, qdd = finite_vector(q, len(self.q), "q"), finite_vector(qdd, len(self.q), "qdd")
        return np.array(self._numeric["Y"](q, qdd), dtype=float).reshape(len(self.q), -1)

    def rho_num(self, values: dict) -> np.ndarray:
        """rho for numeric parameter values {symbol: number}."""
        missing = [p for p in self.rho.free_symbols if p not in values]
        if missing:
            raise ValueError(f"missing parameter values for {sorted(map(str, missing))}")
        if "rho" not in self._numeric:
            self._numeric["rho"] = sp.lambdify((self.params,), self.rho, modules="numpy", cse=True)
        numbers = [finite_number(values.get(p, 0.0), str(p)) for p in self.params]
        return np.array(self._numeric["rho"](numbers), dtype=float).reshape(-1)


def acceleration_symbols(q) -> tuple[sp.Symbol, ...]:
    """qdd_i, the joint accelerations, named after q (q1 -> qdd1)."""
    return tuple(sp.Symbol(qi.name.replace("q", "qdd", 1), real=True) for qi in q)


def minimal_parametrization(M: sp.Matrix, q, params=None, qdd=None) -> LinearParametrization:
    """The minimal linear parametrization M(q) qdd = Y(q, qdd) rho of eqs. (1)-(2).

    ``params``: the symbols the coefficients are made of (default: every free symbol of M that is
    not a joint variable). M must be square, symmetric, and polynomial in cos q_i, sin q_i
    (revolute joints), q_i (prismatic joints) and the parameters.
    """
    M = sp.Matrix(M)
    n = len(q)
    if M.shape != (n, n):
        raise ValueError(f"M must be {n}x{n} for {n} joints, got {M.shape}")
    q = tuple(q)
    params = tuple(sorted(M.free_symbols - set(q), key=lambda s: s.name)) if params is None else tuple(params)
    qdd = acceleration_symbols(q) if qdd is None else tuple(qdd)
    TR = TrigRing.build(q, joint_kinds(M, q), params)

    # (1): every upper-triangle entry as {function monomial: parameter polynomial}
    entries = {}
    for i in range(n):
        for k in range(i, n):
            p = TR.canonical(M[i, k])
            if k > i and p != TR.canonical(M[k, i]):
                raise ValueError(f"M must be symmetric: entries ({i + 1},{k + 1}) and ({k + 1},{i + 1}) differ")
            entries[(i, k)] = TR.split(p)

    # the span of all parameter polynomials: keep the shortest independent ones, then shorten
    candidates = {}
    for decomposition in entries.values():
        for poly in decomposition.values():
            normalized = _normalized(poly)
            candidates[tuple(sorted(normalized.items()))] = normalized
    echelon, kept = _Echelon(), []
    for poly in sorted(candidates.values(), key=_key):
        if echelon.add(poly, len(kept)):
            kept.append(poly)
    basis = _fewer_terms(kept)

    # coordinates of every p_ikf on the basis
    echelon = _Echelon()
    for index, poly in enumerate(basis):
        if not echelon.add(poly, index):  # pragma: no cover - _fewer_terms keeps a basis
            raise ArithmeticError("the shortened coefficients are not independent")
    coords = {}
    for (i, k), decomposition in entries.items():
        for mono, poly in decomposition.items():
            coords[(i, k, mono)] = echelon.coordinates(
                {m: Fraction(int(v.numerator), int(v.denominator)) for m, v in poly.items()})
    # rho_1, rho_2, ...: from the shortest coefficient, ties broken by the order of the parameters
    order = sorted(range(len(basis)), key=lambda l: (len(basis[l]), sorted(tuple(-x for x in m) for m in basis[l])))
    position = {l: j for j, l in enumerate(order)}

    # (2): Y_il = sum_k sum_f K_ikf,l f(q) qdd_k, using M_ki = M_ik
    Y = [[[] for _ in order] for _ in range(n)]
    for (i, k, mono), c in coords.items():
        f = TR.function_expr(mono)
        for l, t in c.items():
            term = sp.Rational(t.numerator, t.denominator) * f
            Y[i][position[l]].append(term * qdd[k])
            if k != i:
                Y[k][position[l]].append(term * qdd[i])
    Y = sp.Matrix([[sp.Add(*terms) for terms in row] for row in Y])
    rho = sp.Matrix([TR.param_expr(basis[l]) for l in order])
    functions = tuple(sorted({TR.function_expr(mono) for d in entries.values() for mono in d}, key=sp.default_sort_key))
    return LinearParametrization(q, qdd, params, rho, Y, functions)


# ---------------------------------------------------------------------------------------------
# Numeric certificates of minimality
# ---------------------------------------------------------------------------------------------


def _random_states(n: int, samples: int, seed: int):
    rng = np.random.default_rng(seed)
    return rng.uniform(-np.pi, np.pi, (samples, n)), rng.normal(size=(samples, n))


def stacked_rank(blocks: list[np.ndarray], rtol: float = 1e-9) -> tuple[int, np.ndarray]:
    """Numeric rank of the stacked matrix (singular values above rtol * the largest) and its singular values."""
    W = np.vstack(blocks)
    sv = np.linalg.svd(W, compute_uv=False)
    return int(np.sum(sv > rtol * sv[0])), sv


def rank_certificate(par: LinearParametrization, samples: int | None = None, seed: int = 0) -> dict:
    """Rank of Y(q, qdd) stacked over random (q, qdd): equal to the number of coefficients iff minimal.

    Returns the rank, the number of coefficients, and the ratio of the smallest to the largest
    singular value (far from 0 for a minimal parametrization).
    """
    n, r = len(par.q), par.n_coefficients
    samples = samples or max(10, 3 * r // n + 5)
    Q, QDD = _random_states(n, samples, seed)
    rank, sv = stacked_rank([par.Y_num(q, qdd) for q, qdd in zip(Q, QDD)])
    return {"rank": rank, "coefficients": r, "minimal": rank == r, "smallest_over_largest_sv": float(sv[r - 1] / sv[0]),
            "samples": samples}


def inertial_term_rank(M_of: Callable[[np.ndarray, int], np.ndarray], n: int, parameter_samples: int,
                       state_samples: int = 12, seed: int = 1) -> int:
    """Dimension of the span of the functions (q, qdd) -> M(q; pi) qdd over the parameter values pi.

    Independent of any parametrization: ``M_of(q, k)`` returns the numeric M at configuration q for
    the k-th random parameter sample (from any source, e.g. Pinocchio's CRBA). The rows of the
    stacked matrix are the parameter samples, its columns the sampled values of M qdd; its rank is
    the number of minimal coefficients when ``parameter_samples`` exceeds it.
    """
    Q, QDD = _random_states(n, state_samples, seed)
    rows = [np.concatenate([M_of(q, k) @ qdd for q, qdd in zip(Q, QDD)]) for k in range(parameter_samples)]
    rank, _ = stacked_rank([np.array(rows)])
    return rank


def reparametrize(par: LinearParametrization, rho_new) -> LinearParametrization:
    """The regressor of another set of coefficients rho' = K rho (K invertible): Y' = Y K^{-1}.

    Each rho'_j must be a linear combination of the coefficients of ``par``; K is found exactly
    (rational), so M qdd = Y rho = Y' rho' still holds identically. Raises ValueError when rho'
    is not a basis of the same span (too few, too many, or not in the span).
    """
    rho_new = sp.Matrix(rho_new)
    r = par.n_coefficients
    if rho_new.shape[0] != r:
        raise ValueError(f"a minimal parametrization has {r} coefficients, got {rho_new.shape[0]}")
    R, *_ = ring(list(par.params), sp.QQ, sp.lex)

    def vector(expr):
        try:
            p = R.from_expr(sp.expand(expr))
        except (ValueError, sp.PolynomialError):
            raise ValueError(f"{expr} is not a polynomial in the parameters") from None
        return {m: Fraction(int(c.numerator), int(c.denominator)) for m, c in p.terms()}

    echelon = _Echelon()
    for l, expr in enumerate(par.rho):
        echelon.add(vector(expr), l)
    K = sp.zeros(r, r)
    for j, expr in enumerate(rho_new):
        try:
            coords = echelon.coordinates(vector(expr))
        except ArithmeticError:
            raise ValueError(f"rho'_{j + 1} = {expr} is not a combination of the coefficients") from None
        for l, t in coords.items():
            K[j, l] = sp.Rational(t.numerator, t.denominator)
    if K.rank() < r:
        raise ValueError("the new coefficients are not independent: they are not a minimal set")
    Y_new = (par.Y * K.inv()).applyfunc(sp.expand)
    return LinearParametrization(par.q, par.qdd, par.params, rho_new, Y_new, par.functions)
