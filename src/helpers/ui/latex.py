"""Display and comparison of the symbolic results of Exercise 1 (small robots only).

``pretty`` turns an expanded trigonometric polynomial into the short form a textbook prints
(cos^2(q2+q3) rather than 2 c2^2 c3^2 - 2 c2 c3 s2 s3 - c2^2 - c3^2 + 1); ``latex`` writes it with
the book's symbols (c_23, \\dot q_1); ``same`` decides whether two expressions are equal, by a
canonical form that shares nothing with the parametrization code: rewrite cos and sin with
exponentials and expand, so that a difference is zero exactly when it vanishes identically.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

import sympy as sp
from sympy.simplify.fu import TR9, fu


def same(a, b) -> bool:
    """a == b identically in q (and every other symbol): expand((a - b) rewritten with exp) == 0."""
    A, B = sp.Matrix([a]) if not isinstance(a, sp.MatrixBase) else a, sp.Matrix([b]) if not isinstance(b, sp.MatrixBase) else b
    if A.shape != B.shape:
        return False
    return all(sp.expand(sp.sympify(x - y).rewrite(sp.exp)) == 0 for x, y in zip(A, B))


def _even_argument(f) -> bool:
    return all(t.as_coeff_Mul()[0] % 2 == 0 for t in sp.Add.make_args(f.args[0]))


def _half_angle(expr, kind: str):
    """cos(2u) -> 2cos(u)^2 - 1 (kind 'c') or 1 - 2 sin(u)^2 (kind 's')."""
    def rewrite(f):
        u = f.args[0] / 2
        return 2 * sp.cos(u) ** 2 - 1 if kind == "c" else 1 - 2 * sp.sin(u) ** 2
    return expr.replace(lambda f: isinstance(f, sp.cos) and _even_argument(f), rewrite)


def pretty(expr) -> sp.Expr:
    """A short equivalent form: products to sums (fu), sums of cosines to products (TR9), then
    double angles back to squares; the shortest candidate wins. For display only."""
    expr = sp.sympify(expr)
    if not expr.has(sp.sin, sp.cos):
        return sp.factor(expr) if expr.free_symbols else expr
    linear = TR9(fu(expr))
    candidates = [sp.factor(sp.expand(_half_angle(linear, k))) for k in "cs"] + [sp.factor(linear), expr]
    return min(candidates, key=lambda e: (sp.count_ops(e), sp.default_sort_key(e)))


def pretty_matrix(M) -> sp.Matrix:
    return sp.Matrix(M).applyfunc(pretty)


def quadratic_form(T, qd) -> sp.Expr:
    """T written as sum_{j<=k} (pretty coefficient) qd_j qd_k."""
    H = sp.hessian(sp.expand(T), qd)
    n = len(qd)
    terms = [pretty(H[j, j] / 2) * qd[j] ** 2 for j in range(n)]
    terms += [pretty(H[j, k]) * qd[j] * qd[k] for j in range(n) for k in range(j + 1, n)]
    return sp.Add(*terms)


def _index(q) -> dict:
    return {qi: re.sub(r"\D", "", qi.name) for qi in q}


def short_trig(expr, q):
    """cos(q2 + q3) -> c_23, sin(q2) -> s_2, ...: the book's shorthand, as symbols."""
    idx = _index(q)

    def short(f):
        args = sp.Add.make_args(f.args[0])
        if not all(a in idx for a in args):
            return f
        name = "".join(sorted((idx[a] for a in args), key=int))
        return sp.Symbol(("c" if isinstance(f, sp.cos) else "s") + "_{" + name + "}")

    return sp.sympify(expr).replace(lambda f: isinstance(f, (sp.sin, sp.cos)), short)


def latex(expr, q) -> str:
    """LaTeX with c_ij, s_ij, \\dot q_i and \\ddot q_i."""
    names = {}
    for qi, i in _index(q).items():
        names[sp.Symbol(qi.name.replace("q", "qd", 1), real=True)] = r"\dot{q}_{%s}" % i
        names[sp.Symbol(qi.name.replace("q", "qdd", 1), real=True)] = r"\ddot{q}_{%s}" % i
    if isinstance(expr, sp.MatrixBase):
        expr = expr.applyfunc(lambda e: short_trig(e, q))
        if expr.shape[1] == 1 and expr.shape[0] > 1:  # a column vector, written as a transposed row
            return r"\left(" + r",\ ".join(sp.latex(e, symbol_names=names) for e in expr) + r"\right)^T"
    else:
        expr = short_trig(expr, q)
    return sp.latex(expr, symbol_names=names, mat_delim="(")


@dataclass(frozen=True)
class Comparison:
    """One line of the printed-against-computed table."""

    name: str  # LaTeX
    printed: sp.Expr
    computed: sp.Expr
    agree: bool
    note: str = ""
    shown: sp.Expr | None = None  # the computed expression as displayed (an equivalent short form)


def compare(name: str, printed, computed, note: str = "", shown=None) -> Comparison:
    """Compare the printed expression with the computed one (not with its displayed form)."""
    return Comparison(name, printed, computed, same(printed, computed), note, shown)


def latex_table(rows: list[Comparison], q) -> str:
    """A LaTeX array, two lines a quantity (printed, then computed) so that it fits a page width."""
    lines = [r"\begin{array}{lll}"]
    for row in rows:
        verdict = r"\color{green}{=}" if row.agree else r"\color{red}{\neq}"
        note = rf"\ \text{{({row.note})}}" if row.note else ""
        shown = row.computed if row.shown is None else row.shown
        lines.append(rf"{row.name} & \text{{printed}} & {latex(row.printed, q)} \\")
        lines.append(rf"{verdict}{note} & \text{{computed}} & {latex(shown, q)} \\[2pt] \hline")
    lines.append(r"\end{array}")
    return "\n".join(lines)


def verdict_lines(rows: list[Comparison]) -> str:
    """The verdicts as plain text, one per line (kept in the notebook's text output)."""
    plain = lambda s: re.sub(r"[\\{}]|\^|mathbf|boldsymbol", "", s)  # noqa: E731
    return "\n".join(f"{plain(r.name):<12} {'agrees' if r.agree else 'DIFFERS'}{'  (' + r.note + ')' if r.note else ''}"
                     for r in rows)


def column_latex(vector, q) -> str:
    """A 3-vector as a LaTeX column (pmatrix), with the book's shorthand, as the printed solution writes it."""
    return r"\begin{pmatrix}" + r" \\ ".join(latex(e, q) for e in sp.Matrix(vector)) + r"\end{pmatrix}"


def multiline_latex(lhs: str, expr, q, per_line: int = 2) -> str:
    """``lhs = expr`` as an aligned block, ``per_line`` terms of the sum on each line, so it fits a page."""
    terms = [latex(t, q) for t in sp.Add.make_args(sp.sympify(expr))]
    lines = [" + ".join(terms[k:k + per_line]) for k in range(0, len(terms), per_line)]
    body = r" \\ &\quad + ".join(lines).replace("+ -", "-")
    return rf"\begin{{aligned}} {lhs} &= {body} \end{{aligned}}"
