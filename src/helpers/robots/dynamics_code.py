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

The algorithms use only + - * and the sines and cosines of the joint angles, so they run on any
numbers: on sympy expressions (the symbolic form, for the tests), or on ``CValue``s, which write one
line of C per operation into an ``Emitter`` as they go, folding numbers (the zeros and ones of
alpha = +-pi/2) on the spot. One run records straight-line C, compiled once by ``codegen``.
"""
from __future__ import annotations

from typing import Callable, Sequence

import numpy as np
import sympy as sp

from helpers.robots import checks
from helpers.robots.dh import DHTable
from helpers.robots.moving_frames import LinkInertia


# ---------------------------------------------------------------------------------------------------
# The algorithms, on any numbers with + - *
# ---------------------------------------------------------------------------------------------------
def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _plus(*vectors):
    return [_sum(v[k] for v in vectors) for k in range(3)]


def _minus(a, b):
    return [a[k] - b[k] for k in range(3)]


def _scaled(s, v):
    return [s * x for x in v]


def _matvec(A, v):
    return [_sum(A[r][k] * v[k] for k in range(3)) for r in range(3)]


def _dot(a, b):
    return _sum(x * y for x, y in zip(a, b))


def _sum(terms):
    total = 0
    for t in terms:
        total = total + t
    return total


class RobotData:
    """The DH robot as numbers of one kind: per row cos/sin of theta (with q), cos/sin of alpha, a, d
    (with q); per link m, r_c, I_c; and the joint types."""

    def __init__(self, cos_theta, sin_theta, cos_alpha, sin_alpha, a, d, m, r_c, I_c, revolute):
        self.cos_theta, self.sin_theta, self.cos_alpha, self.sin_alpha = cos_theta, sin_theta, cos_alpha, sin_alpha
        self.a, self.d, self.m, self.r_c, self.I_c, self.revolute = a, d, m, r_c, I_c, revolute

    @property
    def n(self) -> int:
        return len(self.revolute)

    @classmethod
    def symbolic(cls, table: DHTable, links: Sequence[LinkInertia]) -> "RobotData":
        """The sympy data of the table and links (their own expressions)."""
        rows = table.rows
        return cls([sp.cos(r.theta) for r in rows], [sp.sin(r.theta) for r in rows],
                   [sp.cos(r.alpha) for r in rows], [sp.sin(r.alpha) for r in rows],
                   [r.a for r in rows], [r.d for r in rows], [L.m for L in links],
                   [list(sp.Matrix(L.r_c)) for L in links], [sp.Matrix(L.I_c).tolist() for L in links],
                   [r.joint == "R" for r in rows])


class _Kinematics:
    """The frames in the base frame: z_{i-1}, p_i, R_i, p_ci, ^0I_i, and the Jacobians J_vi, J_wi."""

    def __init__(self, data: RobotData):
        n = data.n
        R = [[1 if r == k else 0 for k in range(3)] for r in range(3)]
        p = [0, 0, 0]
        self.z, self.p, self.p_c, self.I0 = [], [p], [], []
        for i in range(n):
            ct, st, ca, sa = data.cos_theta[i], data.sin_theta[i], data.cos_alpha[i], data.sin_alpha[i]
            # ^{i-1}R_i and ^{i-1}r_{i-1,i} of the DH row (as dh.rotation and dh.r_prev_in_prev)
            A = [[ct, -(st * ca), st * sa], [st, ct * ca, -(ct * sa)], [0, sa, ca]]
            self.z.append([R[r][2] for r in range(3)])
            p = _plus(p, _matvec(R, [data.a[i] * ct, data.a[i] * st, data.d[i]]))
            R = [[_sum(R[r][k] * A[k][c] for k in range(3)) for c in range(3)] for r in range(3)]
            self.p.append(p)
            self.p_c.append(_plus(p, _matvec(R, data.r_c[i])))
            RI = [[_sum(R[r][k] * data.I_c[i][k][c] for k in range(3)) for c in range(3)] for r in range(3)]
            self.I0.append([[_sum(RI[r][k] * R[c][k] for k in range(3)) for c in range(3)] for r in range(3)])
        zero = [0, 0, 0]
        self.J_v = [[(_cross(self.z[j], _minus(self.p_c[i], self.p[j])) if data.revolute[j] else self.z[j])
                     if j <= i else zero for j in range(n)] for i in range(n)]
        self.J_w = [[self.z[j] if j <= i and data.revolute[j] else zero for j in range(n)] for i in range(n)]


def inertia_matrix(data: RobotData) -> list[list]:
    """M(q) = sum_i m_i J_vi^T J_vi + J_wi^T ^0I_i J_wi (n x n, symmetric)."""
    K, n = _Kinematics(data), data.n
    M = [[0] * n for _ in range(n)]
    for i in range(n):
        for k in range(i + 1):
            Iw = _matvec(K.I0[i], K.J_w[i][k])
            for j in range(k + 1):
                M[j][k] = M[j][k] + data.m[i] * _dot(K.J_v[i][j], K.J_v[i][k]) + _dot(K.J_w[i][j], Iw)
    return [[M[min(r, c)][max(r, c)] for c in range(n)] for r in range(n)]


def gravity_vector(data: RobotData, g0) -> list:
    """g(q) = - sum_i m_i J_vi^T g0."""
    K, n = _Kinematics(data), data.n
    return [-_sum(data.m[i] * _dot(K.J_v[i][j], g0) for i in range(n)) for j in range(n)]


def velocity_terms(data: RobotData, qd) -> list:
    """c(q, qd) = sum_i m_i J_vi^T a_ci + J_wi^T (^0I_i wd_i + w_i x ^0I_i w_i), by the forward recursion."""
    K, n = _Kinematics(data), data.n
    w = wd = a = [0, 0, 0]
    c = [0] * n
    for i in range(n):
        z, r = K.z[i], _minus(K.p[i + 1], K.p[i])
        if data.revolute[i]:
            wd = _plus(wd, _scaled(qd[i], _cross(w, z)))
            w = _plus(w, _scaled(qd[i], z))
            a = _plus(a, _cross(wd, r), _cross(w, _cross(w, r)))
        else:
            a = _plus(a, _scaled(2 * qd[i], _cross(w, z)), _cross(wd, r), _cross(w, _cross(w, r)))
        arm = _minus(K.p_c[i], K.p[i + 1])
        f = _scaled(data.m[i], _plus(a, _cross(wd, arm), _cross(w, _cross(w, arm))))
        moment = _plus(_matvec(K.I0[i], wd), _cross(w, _matvec(K.I0[i], w)))
        for j in range(i + 1):
            c[j] = c[j] + _dot(K.J_v[i][j], f) + _dot(K.J_w[i][j], moment)
    return c


# ---------------------------------------------------------------------------------------------------
# C code, one line per operation
# ---------------------------------------------------------------------------------------------------
class Emitter:
    """The lines of a C function body: ``value(text)`` names a C expression once, as ``const double tK``."""

    def __init__(self):
        self.lines: list[str] = []
        self._names: dict[str, str] = {}

    def value(self, text: str) -> "CValue":
        if text not in self._names:  # the same operation on the same operands is written once
            name = f"t{len(self._names)}"
            self._names[text] = name
            self.lines.append(f"  const double {name} = {text};")
        return CValue(self, self._names[text])


def _c(x) -> str:
    """A number or a value as a C operand."""
    if isinstance(x, CValue):
        return x.name
    x = float(x)
    return repr(x) if x >= 0 else f"({x!r})"


def _number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


class CValue:
    """A double of the generated C function; + - * with numbers fold 0 and 1 and write one line."""

    __slots__ = ("emitter", "name")

    def __init__(self, emitter: Emitter, name: str):
        self.emitter, self.name = emitter, name

    def __add__(self, other):
        if _number(other) and other == 0:
            return self
        return self.emitter.value(f"{self.name} + {_c(other)}")

    __radd__ = __add__

    def __sub__(self, other):
        if _number(other) and other == 0:
            return self
        return self.emitter.value(f"{self.name} - {_c(other)}")

    def __rsub__(self, other):
        return -self if _number(other) and other == 0 else self.emitter.value(f"{_c(other)} - {self.name}")

    def __mul__(self, other):
        if _number(other):
            if other == 0:
                return 0
            if other == 1:
                return self
            if other == -1:
                return -self
        return self.emitter.value(f"{self.name}*{_c(other)}")

    __rmul__ = __mul__

    def __neg__(self):
        return self.emitter.value(f"-{self.name}")


def _c_value(expr, emitter: Emitter, inputs: dict):
    """A datum as a float (a number) or a ``CValue`` (an input, or an expression of the inputs)."""
    expr = sp.sympify(expr)
    if expr.is_number:
        return float(expr)
    if expr in inputs:
        return inputs[expr]
    return emitter.value(sp.ccode(expr.xreplace({s: sp.Symbol(v.name) for s, v in inputs.items()})))


def _c_data(table: DHTable, links: Sequence[LinkInertia], emitter: Emitter, inputs: dict) -> RobotData:
    """The robot's data as numbers (folded) and ``CValue``s of the inputs (q, and parameters by symbol)."""
    def value(expr):
        return _c_value(expr, emitter, inputs)

    cos_t, sin_t, d = [], [], []
    for row, qi in zip(table.rows, table.q):
        if row.joint == "R":
            angle = value(row.theta)
            cos_t.append(emitter.value(f"cos({angle.name})"))
            sin_t.append(emitter.value(f"sin({angle.name})"))
            d.append(value(row.d))
        else:
            cos_t.append(value(sp.cos(row.theta)))
            sin_t.append(value(sp.sin(row.theta)))
            d.append(value(row.d))
    return RobotData(cos_t, sin_t, [value(sp.cos(r.alpha)) for r in table.rows],
                     [value(sp.sin(r.alpha)) for r in table.rows], [value(r.a) for r in table.rows], d,
                     [value(L.m) for L in links], [[value(x) for x in sp.Matrix(L.r_c)] for L in links],
                     [[[value(x) for x in row] for row in sp.Matrix(L.I_c).tolist()] for L in links],
                     [r.joint == "R" for r in table.rows])


def c_function(name: str, groups: Sequence[Sequence[sp.Symbol]], compute: Callable) -> str:
    """C source of ``int name(const double *x_0, ..., double *out)``: the inputs checked finite
    (return 1 otherwise), then the lines that ``compute(emitter, inputs)`` writes, then ``out``.
    Each of M, c and g is compiled on its first use, so a call pays only for what it needs."""
    emitter = Emitter()
    inputs = {s: CValue(emitter, f"x_{k}[{i}]") for k, g in enumerate(groups) for i, s in enumerate(g)}
    outputs = compute(emitter, inputs)
    head = ["#include <math.h>", f"int {name}({', '.join(f'const double *x_{k}' for k in range(len(groups)))}, double *out) {{"]
    head += [f"  for (int i = 0; i < {len(g)}; ++i) if (!isfinite(x_{k}[i])) return 1;" for k, g in enumerate(groups) if g]
    tail = [f"  out[{i}] = {_c(v)};" for i, v in enumerate(outputs)] + ["  return 0;", "}", ""]
    return "\n".join(head + emitter.lines + tail)


class CompiledDynamics:
    """M(q), c(q, qd) and g(q) of one DH robot by the algorithms above, as compiled C functions.

    ``M(q, p)``, ``c(q, qd, p)``, ``g(q, p)`` take the parameter values ``p`` in the order of
    ``params``; each is a Python builtin of its own (``codegen.compile_function``) that reads float
    arrays and lists in place, so that a call costs about what Pinocchio's does. Inputs of another
    form are converted and checked (a wrong length or a non-finite entry raises ``ValueError`` naming
    q, qd or the parameter values). It needs a C compiler and Python's headers (``codegen``):
    without them, building it raises ``RuntimeError``.
    """

    def __init__(self, table: DHTable, links: Sequence[LinkInertia], g0, qd: Sequence[sp.Symbol],
                 params: Sequence[sp.Symbol]):
        from helpers.robots.codegen import compiler

        if compiler() is None:
            raise RuntimeError("no C compiler found (set $CC)")
        self.n, self.table, self.links, self.g0 = table.n, table, list(links), g0
        self.qd, self.params = tuple(qd), tuple(params)
        q, qd, params, n = tuple(table.q), tuple(qd), tuple(params), table.n
        data = lambda e, x: _c_data(table, links, e, x)  # noqa: E731
        sources = {
            "M": ((q, params), (n, n), lambda e, x: [v for row in inertia_matrix(data(e, x)) for v in row]),
            "c": ((q, qd, params), (n,), lambda e, x: velocity_terms(data(e, x), [x[s] for s in qd])),
        }
        if g0 is not None:  # numbers, or expressions of the parameters (a symbol g0)
            g0 = list(sp.Matrix(g0))
            sources["g"] = ((q, params), (n,),
                            lambda e, x: gravity_vector(data(e, x), [_c_value(v, e, x) for v in g0]))
        self._sources, self._f = sources, {}
        self._has_g = g0 is not None

    def _function(self, name: str) -> Callable:
        """The compiled function ``name``: M(q, p), c(q, qd, p) or g(q, p) -> array, written and
        compiled on its first use (so a call pays only for what it needs)."""
        if name not in self._f:
            from helpers.robots.codegen import compile_function

            groups, shape, compute = self._sources[name]
            self._f[name] = compile_function(c_function(name, groups, compute), name, [len(g) for g in groups], shape)
        return self._f[name]

    def _values(self, p) -> np.ndarray:
        """The parameter values as a float array in the order of ``params``, or the ValueError that names them."""
        return np.array(checks.parameter_values(self.params, p), dtype=float)

    def _checked(self, q, p, qd=None):
        """(q, p) or (q, qd, p) as contiguous float arrays (the form the compiled code reads in
        place), or the ValueError that names the wrong input."""
        q, p = np.ascontiguousarray(checks.finite_vector(q, self.n, "q")), self._values(p)
        return (q, p) if qd is None else (q, np.ascontiguousarray(checks.finite_vector(qd, self.n, "qd")), p)

    def _call(self, name: str, q, p, qd=None) -> np.ndarray:
        f = self._function(name)
        try:
            return f(q, p) if qd is None else f(q, qd, p)
        except (TypeError, ValueError):  # another form of input, or a wrong one: checked, converted
            return f(*self._checked(q, p, qd))

    def M(self, q, p) -> np.ndarray:
        """M(q) for parameter values ``p`` (a sequence in the order of ``params``); a ValueError that
        names q or the values when either is of the wrong length or not finite."""
        return self._call("M", q, p)

    def c(self, q, qd, p) -> np.ndarray:
        return self._call("c", q, p, qd)

    def g(self, q, p) -> np.ndarray:
        if not self._has_g:
            self._checked(q, p)
            return np.zeros(self.n)
        return self._call("g", q, p)

    def bound(self, name: str, p) -> Callable:
        """``name`` (M, c or g) with the parameter values ``p`` fixed: q -> M(q), (q, qd) -> c(q, qd),
        q -> g(q), for loops. Wrong or non-finite inputs raise the ``ValueError`` of ``M``, ``c``
        and ``g``, naming q or qd."""
        f, p = self._function(name), self._values(p)
        if name == "c":
            def evaluate(q, qd) -> np.ndarray:
                try:
                    return f(q, qd, p)
                except (TypeError, ValueError):
                    return f(*self._checked(q, p, qd))
        else:
            def evaluate(q) -> np.ndarray:
                try:
                    return f(q, p)
                except (TypeError, ValueError):
                    return f(*self._checked(q, p))
        return evaluate
