"""The moving-frames recursion, M(q), the Christoffel symbols and U(q) as exact polynomials.

Every quantity of the recursion for a DH robot is a polynomial, with rational coefficients, in the
generators

    sin and cos of the joint angles (and of any symbolic twist),  the prismatic q_i,
    the link parameters (masses, lengths, CoM, inertias),          the joint velocities qd_i,

so the derivation runs in sympy's sparse polynomial ring Q[generators] (a dict {exponents:
coefficient} per quantity) instead of on expression trees that would be rebuilt and re-expanded
at every step. For link i (standard DH, sigma_i = 1 for a prismatic joint, z = (0, 0, 1)), with
^iw_i = J_wi qd, ^iv_i = J_vi qd and ^iv_ci = J_ci qd:

    J_wi = ^{i-1}R_i^T (J_w,i-1 + (1 - sigma_i) z e_i^T)
    J_vi = ^{i-1}R_i^T (J_v,i-1 + sigma_i z e_i^T) + J_wi x ^ir_{i-1,i}      (column by column)
    J_ci = J_vi + J_wi x ^ir_ci
    M    = sum_i m_i J_ci^T J_ci + J_wi^T ^iI_ci J_wi
    c_ijk = 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i),   U = - sum_i m_i g0^T p_ci(q).

Derivatives in q follow the chain rule on the generators (d sin q_i/dq_i = cos q_i, ...). The
identity s^2 + c^2 = 1 is NOT used here, so a polynomial converted back (``DHRing.expr``) is the
very expression that ``sympy.expand`` gives for the same products, term by term: the results are
those of the expression path (``moving_frames._moving_frames_expr``, ``lagrange.coriolis_matrix``).

A robot whose data are not polynomial in these generators with rational coefficients (a Float,
a sqrt, 1/m, ...) raises ``NotPolynomial``; the callers then fall back to the expression path.
"""
from __future__ import annotations

import gc
from contextlib import contextmanager
from dataclasses import dataclass
from itertools import compress

import numpy as np
import sympy as sp
from sympy.core.basic import Basic, ordering_of_classes
from sympy.polys.rings import ring as poly_ring

from helpers.robots.dh import DHTable, r_prev_in_moving, r_prev_in_prev, rotation


_UNKNOWN = len(ordering_of_classes) + 1


def _class_key(cls: type) -> tuple:
    """The order of ``Basic.compare`` on classes (``basic._cmp_name``) as a sort key."""
    name = cls.__name__
    try:
        return (ordering_of_classes.index(name), "")
    except ValueError:
        return (_UNKNOWN, name)


def compare_key(e) -> tuple:
    """A sort key that orders expressions as ``Basic.compare`` does, so sympy's canonical order of
    the args of Add and Mul (``_args_sortkey``) costs one tuple comparison instead of a recursion."""
    content = e._hashable_content()
    return (_class_key(type(e)), len(content), *[compare_key(x) if isinstance(x, Basic) else x for x in content])


@contextmanager
def collector_paused():
    """Pause the cyclic garbage collector while tens of thousands of (acyclic) terms are built.

    Its full collections rescan every expression made so far: about 20 % of ``from_dh`` on a 6R.
    """
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


class NotPolynomial(ValueError):
    """An expression is not a polynomial with rational coefficients in the ring's generators."""


def to_poly(expr, ring, index: dict):
    """``expr`` as an element of ``ring``, whose generator i is the expression k with index[k] = i.

    Linear in the size of an expanded expression (each term read once, its exponents summed
    directly), and correct for any expression that is a polynomial in the generators, expanded or
    not; NotPolynomial otherwise (a Float, another function, a negative power, ...).
    """
    expr = sp.sympify(expr)
    n, QQ = ring.ngens, ring.domain
    terms = {}

    def add(m, c):
        v = terms.get(m, 0) + c
        if v:
            terms[m] = v
        else:
            terms.pop(m, None)

    for term in sp.Add.make_args(expr):
        coeff, factors = term.as_coeff_mul()
        if not coeff.is_Rational:
            raise NotPolynomial(f"{term} has a coefficient that is not rational")
        exps = [0] * n
        for f in factors:
            i = index.get(f)
            if i is not None:
                exps[i] += 1
            elif f.is_Pow and f.exp.is_Integer and f.exp > 0 and f.base in index:
                exps[index[f.base]] += int(f.exp)
            else:
                for m, c in _rebuild(term, ring, index).items():
                    add(m, c)
                break
        else:
            if coeff:
                add(tuple(exps), QQ(int(coeff.p), int(coeff.q)))
    p = ring.zero
    p.update(terms)
    return p


def _rebuild(expr, ring, index):
    """Any polynomial expression (nested sums and products), by ring arithmetic."""
    i = index.get(expr)
    if i is not None:
        return ring.gens[i]
    if expr.is_Rational:
        return ring.ground_new(ring.domain(int(expr.p), int(expr.q)))
    if expr.is_Add:
        return to_poly(expr, ring, index)
    if expr.is_Mul:
        out = ring.one
        for a in expr.args:
            out = out * _rebuild(a, ring, index)
        return out
    if expr.is_Pow and expr.exp.is_Integer and expr.exp > 0:
        return _rebuild(expr.base, ring, index) ** int(expr.exp)
    raise NotPolynomial(f"{expr} is not a polynomial in {ring.symbols}")


class DHRing:
    """Q[sin/cos atoms, other symbols, qd] for one robot, with exact conversions both ways and d/dq_k."""

    def __init__(self, q, exprs, qd=()):
        self.q, self.qd = tuple(q), tuple(qd)
        functions, symbols = set(), set()
        for e in exprs:
            e = sp.sympify(e)
            functions |= e.atoms(sp.sin, sp.cos)
            symbols |= e.free_symbols
        for f in list(functions):  # d sin(x)/dq = cos(x) dx/dq: both of each pair are generators
            functions |= {sp.sin(f.args[0]), sp.cos(f.args[0])}
        functions = {f for f in functions if isinstance(f, (sp.sin, sp.cos))}
        if any(f.free_symbols & set(self.qd) for f in functions):
            raise NotPolynomial("a joint velocity appears inside sin or cos")
        symbols = (symbols | set(self.q)) - set(self.qd)
        self.gens = (tuple(sorted(functions, key=sp.default_sort_key)) + tuple(sorted(symbols, key=sp.default_sort_key))
                     + self.qd)
        self.ring, *self.gen_polys = poly_ring(self.gens, sp.QQ, sp.lex)
        self.index = {g: i for i, g in enumerate(self.gens)}
        self._powers, self._numbers, self._terms, self._factors = {}, {}, {}, {}
        self._mul_key = _class_key(sp.Mul)
        self._positions = range(len(self.gens))
        self._qq = sp.QQ
        self._derivatives = {}
        for k, qk in enumerate(self.q):
            self._derivatives[k] = [(i, d) for i, g in enumerate(self.gens) if g.has(qk) for d in [self.poly(sp.diff(g, qk))] if d]

    # -- conversions ------------------------------------------------------------------------------
    def new(self, terms: dict):
        """The ring element of ``terms`` {exponents: nonzero coefficient of QQ}."""
        p = self.ring.zero
        p.update(terms)
        return p

    def poly(self, expr):
        """``expr`` as a ring element (it need not be expanded); NotPolynomial if it is not one."""
        return to_poly(expr, self.ring, self.index)

    def _power(self, i: int, e: int) -> tuple:
        """(gen_i**e, its compare_key), cached."""
        key = (i, e)
        if key not in self._powers:
            x = self.gens[i] if e == 1 else sp.Pow(self.gens[i], e)
            self._powers[key] = (x, compare_key(x))
        return self._powers[key]

    def _number(self, coeff) -> tuple:
        key = (coeff.numerator, coeff.denominator)
        if key not in self._numbers:
            x = sp.Rational(int(coeff.numerator), int(coeff.denominator))
            self._numbers[key] = (x, compare_key(x))
        return self._numbers[key]

    def expr(self, p) -> sp.Expr:
        """The ring element as a sympy expression, built directly in sympy's canonical (expanded) form.

        Equal (``==``, same args in the same order) to ``sympy.expand`` of any expression of the
        same polynomial, at a fraction of the cost of ``Add(*[Mul(...)])``.
        """
        if not p:
            return sp.S.Zero
        terms, number, cache = [], None, self._terms
        for mono, coeff in p.items():
            term = cache.get((mono, coeff))
            if term is None:
                term = cache[(mono, coeff)] = self._term(mono, coeff)
            if term[1] is None:
                number = term[0]
            else:
                terms.append(term)
        if not terms:
            return number
        if len(terms) == 1 and number is None:
            return terms[0][0]
        terms.sort(key=lambda t: t[1])
        args = [t[0] for t in terms]
        if number is not None:
            args.insert(0, number)
        return sp.Add._from_args(args)

    def _term(self, mono, coeff) -> tuple:
        """(c * prod gen_i^e_i as a canonical Mul, its compare_key); (c, None) for a constant."""
        c, c_key = self._number(coeff)
        factors = self._factors.get(mono)
        if factors is None:
            factors = sorted((self._power(i, mono[i]) for i in compress(self._positions, mono)), key=lambda f: f[1])
            self._factors[mono] = factors
        if not factors:
            return c, None
        if c is sp.S.One and len(factors) == 1:
            return factors[0]
        if c is sp.S.One:
            return (sp.Mul._from_args([f[0] for f in factors], True),
                    (self._mul_key, len(factors), *[f[1] for f in factors]))
        return (sp.Mul._from_args([c, *[f[0] for f in factors]], True),
                (self._mul_key, len(factors) + 1, c_key, *[f[1] for f in factors]))

    def matrix(self, rows) -> sp.Matrix:
        """A list of lists of ring elements as a sympy Matrix."""
        return sp.Matrix([[self.expr(p) for p in row] for row in rows])

    def symmetric_matrix(self, upper: dict, n: int) -> sp.Matrix:
        """The n x n symmetric Matrix of {(a, b): entry, a <= b}, each entry converted once."""
        exprs = {key: self.expr(p) for key, p in upper.items()}
        return sp.Matrix(n, n, lambda a, b: exprs[(min(a, b), max(a, b))])

    # -- calculus ---------------------------------------------------------------------------------
    def diff_q(self, p, k: int):
        """d p / d q_k, by the chain rule on the generators that depend on q_k."""
        out = {}
        for i, dg in self._derivatives[k]:
            dterms = [(tuple(compress(self._positions, dm)), dm, dc) for dm, dc in dg.items()]
            for mono, coeff in p.items():
                e = mono[i]
                if not e:
                    continue
                c0 = coeff * e
                for support, dm, dc in dterms:
                    m = list(mono)
                    m[i] -= 1
                    for j in support:
                        m[j] += dm[j]
                    m = tuple(m)
                    v = out.get(m, 0) + c0 * dc
                    if v:
                        out[m] = v
                    else:
                        out.pop(m, None)
        return self.new(out)

    def diff_gen(self, p, gen):
        """d p / d gen for a generator (e.g. qd_i)."""
        return p.diff(self.gen_polys[self.index[gen]])


# ---------------------------------------------------------------------------------------------
# The recursion and the dynamic terms
# ---------------------------------------------------------------------------------------------


def _link_data(table: DHTable, links) -> list[sp.Expr]:
    out = []
    for row, link in zip(table.rows, links):
        out += list(rotation(row)) + list(r_prev_in_moving(row)) + list(r_prev_in_prev(row))
        out += [link.m, *sp.Matrix(link.r_c), *sp.Matrix(link.I_c)]
    return out


def build_ring(table: DHTable, links, qd=(), extra=()) -> DHRing:
    """The ring of one robot: generators from its DH rows and link data (and ``extra`` expressions)."""
    return DHRing(table.q, _link_data(table, links) + [sp.sympify(e) for e in extra], qd)


def _matmul(A, B, zero):
    return [[_dot([A[i][k] for k in range(len(B))], [B[k][j] for k in range(len(B))], zero) for j in range(len(B[0]))]
            for i in range(len(A))]


def _dot(a, b, zero):
    out = zero
    for x, y in zip(a, b):
        if x and y:
            out = out + x * y
    return out


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


@dataclass(frozen=True)
class LinkJacobians:
    """^iw_i = J_w qd, ^iv_i = J_v qd, ^iv_ci = J_c qd: 3 x n lists of ring elements, in frame i."""

    J_w: list
    J_v: list
    J_c: list


def link_jacobians(R: DHRing, table: DHTable, links) -> list[LinkJacobians]:
    """The Jacobians of the moving-frames velocities, link by link (module docstring)."""
    n, zero = table.n, R.ring.zero
    conv = lambda M: [[R.poly(x) for x in row] for row in sp.Matrix(M).tolist()]  # noqa: E731
    J_w = [[zero] * n for _ in range(3)]
    J_v = [[zero] * n for _ in range(3)]
    out = []
    for i, (row, link) in enumerate(zip(table.rows, links)):
        Rt = conv(rotation(row).T)
        r = [R.poly(x) for x in r_prev_in_moving(row)]
        r_c = [R.poly(x) for x in sp.Matrix(link.r_c)]
        J_w = [list(rw) for rw in J_w]
        J_v = [list(rv) for rv in J_v]
        target = J_v if row.joint == "P" else J_w
        target[2][i] = target[2][i] + 1
        J_w, J_v = _matmul(Rt, J_w, zero), _matmul(Rt, J_v, zero)
        cols_w = [[J_w[a][j] for a in range(3)] for j in range(n)]
        w_x_r = [_cross(w, r) for w in cols_w]
        J_v = [[J_v[a][j] + w_x_r[j][a] for j in range(n)] for a in range(3)]
        w_x_rc = [_cross(w, r_c) for w in cols_w]
        J_c = [[J_v[a][j] + w_x_rc[j][a] for j in range(n)] for a in range(3)]
        out.append(LinkJacobians(J_w, J_v, J_c))
    return out


def inertia_polys(R: DHRing, jacobians: list[LinkJacobians], links) -> dict[tuple[int, int], object]:
    """{(a, b): M_ab} for a <= b: M = sum_i m_i J_ci^T J_ci + J_wi^T I_ci J_wi."""
    n = len(jacobians[0].J_w[0]) if jacobians else 0
    zero = R.ring.zero
    M = {(a, b): zero for a in range(n) for b in range(a, n)}
    for J, link in zip(jacobians, links):
        m = R.poly(link.m)
        I = [[R.poly(x) for x in row] for row in sp.Matrix(link.I_c).tolist()]
        IJ = _matmul(I, J.J_w, zero)
        for a in range(n):
            for b in range(a, n):
                lin = _dot([J.J_c[k][a] for k in range(3)], [J.J_c[k][b] for k in range(3)], zero)
                rot = _dot([J.J_w[k][a] for k in range(3)], [IJ[k][b] for k in range(3)], zero)
                term = (m * lin if lin else lin) + rot
                if term:
                    M[(a, b)] = M[(a, b)] + term
    return M


def christoffel_polys(R: DHRing, M: dict, n: int) -> dict[tuple[int, int, int], object]:
    """{(i, j, k): c_ijk} for j <= k (c_ijk = c_ikj), from dM/dq computed on the polynomials."""
    entry = lambda a, b: M[(min(a, b), max(a, b))]  # noqa: E731
    dM = {}
    for k in range(n):
        for a in range(n):
            for b in range(a, n):
                dM[(k, a, b)] = R.diff_q(entry(a, b), k)
    d = lambda k, a, b: dM[(k, min(a, b), max(a, b))]  # noqa: E731
    half = sp.QQ(1, 2)
    return {(i, j, k): (d(k, i, j) + d(j, i, k) - d(i, j, k)) * half
            for i in range(n) for j in range(n) for k in range(j, n)}


def potential_polys(R: DHRing, table: DHTable, links, g0) -> object:
    """U(q) = - sum_i m_i g0^T p_ci(q), p_ci from the forward kinematics (as ``potential_energy_dh``)."""
    zero = R.ring.zero
    g = [R.poly(x) for x in sp.Matrix(g0)]
    Rot = [[R.ring.one if a == b else zero for b in range(3)] for a in range(3)]
    o = [zero, zero, zero]
    U = zero
    for row, link in zip(table.rows, links):
        step = [R.poly(x) for x in r_prev_in_prev(row)]
        o = [o[a] + _dot(Rot[a], step, zero) for a in range(3)]
        Rot = _matmul(Rot, [[R.poly(x) for x in r] for r in rotation(row).tolist()], zero)
        r_c = [R.poly(x) for x in sp.Matrix(link.r_c)]
        p_c = [o[a] + _dot(Rot[a], r_c, zero) for a in range(3)]
        U = U - R.poly(link.m) * _dot(g, p_c, zero)
    return U


class PolyEvaluator:
    """Many ring elements evaluated at once with numpy, from their exponents: no code is generated.

    For the thousands of terms of the Christoffel symbols of a 6R arm, ``lambdify`` (with or
    without cse) spends 10-20 s writing and compiling code; this reads the terms in a fraction
    of a second and evaluates all of them in about a millisecond:

        value_p = sum_t coeff_t prod_g x_g^e_tg,   x = the generators at (q, params).
    """

    def __init__(self, R: DHRing, polys: list, args: tuple):
        used = sorted({i for p in polys for mono in p for i in compress(R._positions, mono)})
        local = {i: j for j, i in enumerate(used)}
        self._gens = sp.lambdify(args, [R.gens[i] for i in used], modules="numpy") if used else None
        gen, exponent, coeff, poly_of_term, starts, has_factors = [], [], [], [], [], []
        for index, p in enumerate(polys):
            for mono, c in p.items():
                support = [i for i in compress(R._positions, mono)]
                starts.append(len(gen))
                has_factors.append(bool(support))
                gen += [local[i] for i in support]
                exponent += [mono[i] for i in support]
                coeff.append(float(c.numerator) / float(c.denominator))
                poly_of_term.append(index)
        self._gen, self._exponent = np.array(gen, dtype=np.intp), np.array(exponent, dtype=np.intp)
        self._powers = np.arange(int(self._exponent.max()) + 1 if len(exponent) else 1)
        self._flat = self._gen * len(self._powers) + self._exponent  # the entry (g, e) of the table of powers
        self._coeff, self._poly = np.array(coeff), np.array(poly_of_term, dtype=np.intp)
        self._has = np.array(has_factors, dtype=bool)
        self._starts = np.array(starts, dtype=np.intp)[self._has]
        self._n = len(polys)

    def __call__(self, *args) -> np.ndarray:
        terms = self._coeff.copy()
        if self._gens is not None and len(self._gen):
            x = np.asarray(self._gens(*args), dtype=float).reshape(-1)
            table = x[:, None] ** self._powers  # x_g^e for every generator and exponent used
            terms[self._has] *= np.multiply.reduceat(np.take(table.ravel(), self._flat), self._starts)
        return np.bincount(self._poly, weights=terms, minlength=self._n)
