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


#: The printed width (``tex_width``) of the expression column of ``latex_table``: the line width less the
#: quantity's name and the words "printed" / "computed".
TABLE_CELL_WIDTH = 30


def table_cell(expr, q, width: float = TABLE_CELL_WIDTH) -> str:
    """One expression of ``latex_table``: as ``latex`` writes it when that fits ``width``; else a column
    vector as a column, and a sum broken between whole terms into left-aligned lines."""
    tex = latex(expr, q)
    if tex_width(tex) <= width:
        return tex
    if isinstance(expr, sp.MatrixBase):
        return column_latex(expr, q) if expr.shape[1] == 1 else tex
    block = split_lines("", signed_terms(expr, q), width)
    return block.replace(r"\begin{aligned}  &= ", r"\begin{aligned} &") if block.startswith(r"\begin{aligned}") else tex


def latex_table(rows: list[Comparison], q) -> str:
    """A LaTeX array, two lines a quantity (printed, then computed), each expression broken into lines of
    whole terms where it is long (``table_cell``), so that it fits a page width."""
    lines = [r"\begin{array}{lll}"]
    for row in rows:
        verdict = r"\color{green}{=}" if row.agree else r"\color{red}{\neq}"
        note = rf"\ \text{{({row.note})}}" if row.note else ""
        shown = row.computed if row.shown is None else row.shown
        lines.append(rf"{row.name} & \text{{printed}} & {table_cell(row.printed, q)} \\")
        lines.append(rf"{verdict}{note} & \text{{computed}} & {table_cell(shown, q)} \\[2pt] \hline")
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


# ---------------------------------------------------------------------------------------------------
# Long formulas on paper: MathJax 3 does not break lines, so a long sum is split here, at whole terms.
# ---------------------------------------------------------------------------------------------------
#: The printed width, in characters of ``tex_width``, that one line of a displayed formula may take.
#: Measured in Chromium: one character is about 11.6 px of MathJax's output next to 16 px text (T_3, T_4
#: and M_11 of exam 2025 agree within 3 %), so an A4 text column (178 mm, 673 px) holds about 58; 44
#: leaves room for the ``lhs &=`` column and for a narrower column.
LINE_WIDTH = 44

_COMMAND = re.compile(r"\\([A-Za-z]+|.)")
_NO_WIDTH = {"left", "right", "big", "Big", "bigl", "bigr", "Bigl", "Bigr", "boldsymbol", "mathbf", "mathrm",
             "text", "operatorname", "displaystyle", "tfrac", "dfrac", "frac", "dot", "ddot", "hat", "bar",
             "tilde", "vec", "mathcal", "limits", "nolimits", "color", "begin", "end"}
_SPACES = {"quad": 2.0, "qquad": 4.0, ",": 0.3, ";": 0.5, ":": 0.4, " ": 0.5, "!": 0.0}


def _groups(tex: str, start: int, count: int) -> tuple[list[str], int]:
    """The ``count`` brace groups of ``tex`` from ``start`` (each without its braces), and where they end."""
    groups, i = [], start
    for _ in range(count):
        while i < len(tex) and tex[i] == " ":
            i += 1
        if i >= len(tex) or tex[i] != "{":
            return groups, i
        depth, j = 0, i
        while j < len(tex):
            depth += tex[j] == "{"
            depth -= tex[j] == "}"
            if depth == 0:
                break
            j += 1
        groups.append(tex[i + 1:j])
        i = j + 1
    return groups, i


def tex_width(tex: str) -> float:
    """A rough printed width of ``tex``, in characters: a command that prints a glyph (``\\rho``,
    ``\\cdot``) counts 1, layout commands (``\\left``, ``\\boldsymbol``) nothing, a fraction the wider of
    its numerator and denominator, sub- and superscripts 0.7 of their length, spaces their em width.
    For choosing where to break a line, not for layout."""
    width, i = 0.0, 0
    scale = 1.0
    while i < len(tex):
        ch = tex[i]
        if ch == "\\":
            m = _COMMAND.match(tex, i)
            name = m.group(1)
            i = m.end()
            if name in ("frac", "tfrac", "dfrac"):
                (num, den), i = (_groups(tex, i, 2)[0] + ["", ""])[:2], _groups(tex, i, 2)[1]
                width += scale * max(tex_width(num), tex_width(den)) * (0.75 if name == "tfrac" else 1.0)
            elif name in ("text", "mathrm", "operatorname"):
                (body,), i = (_groups(tex, i, 1)[0] + [""])[:1], _groups(tex, i, 1)[1]
                width += scale * len(body) * 0.6
            elif name in ("begin", "end", "color"):
                i = _groups(tex, i, 1)[1]
            elif name in _SPACES:
                width += _SPACES[name]
            elif name not in _NO_WIDTH:
                width += scale
        elif ch in "_^":
            i += 1
            if i < len(tex) and tex[i] == "{":
                (body,), i = (_groups(tex, i, 1)[0] + [""])[:1], _groups(tex, i, 1)[1]
                width += 0.7 * tex_width(body)
            elif i < len(tex):
                width += 0.7
                i += 1
        elif ch in "{} &":
            i += 1
        elif ch in "+-=<>":
            width += 1.6  # the operator and the space around it
            i += 1
        else:
            width += 1.0
            i += 1
    return width


def signed_terms(expr, q) -> list[tuple[str, str]]:
    """The terms of the sum ``expr`` in the order the LaTeX printer writes them, each as (sign, LaTeX of
    its magnitude), sign ``+`` or ``-``."""
    expr = short_trig(sp.sympify(expr), q)  # ordered as ``latex`` orders them, after its c_ij, s_ij
    terms = expr.as_ordered_terms() if isinstance(expr, sp.Add) else [expr]
    out = []
    for t in terms:
        tex = latex(t, q)
        out.append(("-", tex[1:].lstrip()) if tex.startswith("-") else ("+", tex))
    return out


def _term_lines(pairs, width: float) -> list[str]:
    """The (sign, tex) terms of a sum on lines of about ``width`` (``tex_width``), broken only between whole
    terms; lines after the first start with ``\\quad ±``."""
    first_sign, first = pairs[0]
    lines, line = [], ("-" if first_sign == "-" else "") + first
    for sign, tex in pairs[1:]:
        candidate = f"{line} {sign} {tex}"
        if tex_width(candidate) > width and line:
            lines.append(line)
            line = rf"\quad {sign} {tex}"
        else:
            line = candidate
    lines.append(line)
    return lines


def split_lines(lhs: str, terms, width: float = LINE_WIDTH) -> str:
    """``lhs = t_1 ± t_2 ± ...`` in LaTeX, on as many lines as it takes to keep each line within about
    ``width`` characters of printed width (``tex_width``), broken only between whole terms, as an
    ``aligned`` block (lines after the first start with ``\\quad ±``); on one line when it fits.

    ``terms``: LaTeX strings (all added), or ``(sign, tex)`` pairs as ``signed_terms`` gives them.
    MathJax 3 has no automatic line breaking, and a formula wider than the text column is cut on paper
    (and scaled down by the pages' fit-to-column script): this is the one place that breaks them."""
    pairs = [("+", t) if isinstance(t, str) else tuple(t) for t in terms]
    if not pairs:
        raise ValueError(f"terms must hold at least one term of {lhs!r}, got none")
    if any(sign not in "+-" or not isinstance(tex, str) or not tex.strip() for sign, tex in pairs):
        raise ValueError(f"terms of {lhs!r} must be LaTeX strings or (sign, LaTeX) with sign + or -, got {terms!r}")
    lines = _term_lines(pairs, width)
    if len(lines) == 1:
        return f"{lhs} = {lines[0]}"
    return rf"\begin{{aligned}} {lhs} &= {lines[0]} " + "".join(rf"\\ &{l} " for l in lines[1:]) + r"\end{aligned}"


def long_sum_latex(lhs: str, expr, q, width: float = LINE_WIDTH) -> str:
    """``lhs = expr`` with the book's symbols (``latex``), broken between whole terms of the sum where it
    is wider than ``width`` (``split_lines``)."""
    return split_lines(lhs, signed_terms(expr, q), width)


def displays(lhs: str, name: str, A, q, width: float = LINE_WIDTH) -> list[str]:
    """The displayed formulas that give the vector or matrix ``A``: ``lhs = A`` as one formula when it fits
    ``width``; otherwise entry by entry, ``name_i = ...`` (``name_{ik}``, ``i <= k`` for a symmetric
    matrix), each broken between whole terms by ``long_sum_latex``."""
    A = sp.Matrix(A)
    whole = f"{lhs} = {latex(A, q)}"
    if tex_width(whole) <= width:
        return [whole]
    if A.shape[1] == 1:
        return [long_sum_latex(f"{name}_{{{i + 1}}}", A[i], q, width) for i in range(A.shape[0])]
    symmetric = A.shape[0] == A.shape[1] and A == A.T
    return [long_sum_latex(f"{name}_{{{i + 1}{k + 1}}}", A[i, k], q, width)
            for i in range(A.shape[0]) for k in range(i if symmetric else 0, A.shape[1])]


def entries_latex(lhs: str, name: str, A, q, width: float = LINE_WIDTH) -> str:
    """The vector or matrix ``A`` as one displayed formula: ``lhs = A`` when it fits ``width``; otherwise its
    entries one under the other in a single ``aligned`` block (``name_i`` or ``name_{ik}``, ``i <= k`` for a
    symmetric matrix, as ``displays`` names them), an entry wider than ``width`` continued on lines of its
    own, broken between whole terms. ``name`` may hold ``%s`` where the index goes (``a_{c2,%s}``), for a
    name that has a subscript already. For a notebook's output: one formula, narrow enough for paper and a
    phone, and the same on both."""
    A = sp.Matrix(A)
    whole = f"{lhs} = {latex(A, q)}"
    if tex_width(whole) <= width:
        return whole
    label = (lambda index: name % index) if "%s" in name else (lambda index: f"{name}_{{{index}}}")
    if A.shape[1] == 1 or A.shape[0] == 1:
        cells = [(label(str(i + 1)), e) for i, e in enumerate(A)]
    else:
        symmetric = A.shape[0] == A.shape[1] and A == A.T
        cells = [(label(f"{i + 1}{k + 1}"), A[i, k]) for i in range(A.shape[0])
                 for k in range(i if symmetric else 0, A.shape[1])]
    rows = []
    for entry_name, entry in cells:
        lines = _term_lines(signed_terms(entry, q), width)
        rows.append(rf"{entry_name} &= {lines[0]}" + "".join(rf" \\ &{line}" for line in lines[1:]))
    return r"\begin{aligned} " + r" \\ ".join(rows) + r" \end{aligned}"


@dataclass(frozen=True)
class Shown:
    """A formula for a notebook's output: typeset from ``tex`` (what IPython's ``Math`` shows), and as
    text the expression itself, so that nbval compares the mathematics and not a placeholder."""
    tex: str
    text: str

    def _repr_latex_(self) -> str:
        return f"$\\displaystyle {self.tex}$"

    def __repr__(self) -> str:
        return self.text


def entries_display(lhs: str, name: str, A, q, width: float = LINE_WIDTH) -> Shown:
    """``entries_latex`` as a notebook output whose text form is the matrix ``A`` as sympy prints it."""
    return Shown(entries_latex(lhs, name, A, q, width), f"Matrix({sp.sstr(sp.Matrix(A).tolist())})")


def vector_latex(lhs: str, v, q, width: float = LINE_WIDTH) -> tuple[str, bool]:
    """``lhs = v`` for a column vector ``v``: as a transposed row, ``(a, b, c)^T``, and ``True`` when that fits
    ``width`` (it may stay inline in a sentence); else as a column (``pmatrix``, as narrow as its widest
    entry) and ``False``: a formula to display on its own line."""
    row = f"{lhs} = {latex(sp.Matrix(v), q)}"
    if tex_width(row) <= width:
        return row, True
    return f"{lhs} = {column_latex(v, q)}", False


def _top_level(tex: str):
    """The positions in ``tex`` outside every brace, parenthesis and bracket (``\\left( ... \\right)``
    included), each with the character there."""
    depth, i = 0, 0
    while i < len(tex):
        ch = tex[i]
        if ch == "\\":
            m = _COMMAND.match(tex, i)
            if depth == 0:
                yield i, m.group(0)
            i = m.end()
            if m.group(1) in ("{", "}", "begin", "end"):  # \{ \} and environments nest like braces
                depth += 1 if m.group(1) in ("{", "begin") else -1
            continue
        if ch in "{([":
            depth += 1
        elif ch in "})]":
            depth -= 1
        elif depth == 0:
            yield i, ch
        i += 1


def split_tex(tex: str, width: float = LINE_WIDTH) -> str:
    """A TeX formula written elsewhere (a notebook's output, a page of the book), broken for print: when it
    is wider than ``width`` (``tex_width``), each relation separated by a top-level ``\\quad`` or
    ``\\qquad`` goes on a line of its own (``gathered``), and a relation ``lhs = a ± b ± ...`` is split
    between its top-level terms (``split_lines``); "top level": outside every brace, parenthesis and
    environment. myst-nb's ``\\begin{split}`` wrapper of an output is taken off. A formula that already
    has lines (a top-level ``\\\\`` or ``&``) is left as it is, and so is one with no sum to split."""
    tex = tex.strip()
    body = tex
    if body.startswith(r"\begin{split}") and body.endswith(r"\end{split}"):  # myst-nb's wrapper of an output
        body = body[len(r"\begin{split}"):-len(r"\end{split}")].strip()
    style = ""
    if body.startswith(r"\displaystyle"):
        style, body = r"\displaystyle ", body[len(r"\displaystyle"):].strip()
    if tex_width(body) <= width or any(token in (r"\\", "&") for _, token in _top_level(body)):
        return tex
    broken = _split_relations(body, width)
    return tex if broken == body else style + broken


def _tuple_as_column(tex: str) -> str | None:
    """``\\left(a,\\ b,\\ c\\right)`` (or ``^T`` of it) written as the column it is, ``None`` for anything else."""
    body = tex.removesuffix("^T").strip()
    if not (body.startswith(r"\left(") and body.endswith(r"\right)")):
        return None
    inner = body[len(r"\left("):-len(r"\right)")]
    depth = 0
    for ch in inner.replace(r"\{", "").replace(r"\}", ""):
        depth += (ch in "({[") - (ch in ")}]")
        if depth < 0:
            return None  # the outer pair is not one group: "\left(a\right) + \left(b\right)"
    commas = [i for i, token in _top_level(inner) if token == ","]
    if not commas:
        return None
    entries = [e.strip().removesuffix(r"\ ").removeprefix(r"\ ").strip()
               for e in (inner[a:b] for a, b in zip([0] + [c + 1 for c in commas], commas + [len(inner)]))]
    return r"\begin{pmatrix}" + r" \\ ".join(entries) + r"\end{pmatrix}"


def _split_relations(tex: str, width: float) -> str:
    cuts = [i for i, token in _top_level(tex) if token in (r"\qquad", r"\quad")]
    if cuts:
        ends = [c + len(r"\qquad" if tex.startswith(r"\qquad", c) else r"\quad") for c in cuts]
        pieces = [p.strip().rstrip(",;").strip() for p in (tex[a:b] for a, b in zip([0] + ends, cuts + [len(tex)]))]
        pieces = [p for p in pieces if p]
        if len(pieces) > 1:
            return r"\begin{gathered} " + r" \\ ".join(_split_relations(p, width) if tex_width(p) > width else p
                                                        for p in pieces) + r" \end{gathered}"
    relation = next((i for i, token in _top_level(tex) if token == "="), None)
    if relation is None:
        return tex
    lhs, rhs = tex[:relation].strip(), tex[relation + 1:].strip()
    column = _tuple_as_column(rhs)
    if column:
        return f"{lhs} = {column}"
    terms, start, sign, previous = [], 0, "+", None
    for i, token in _top_level(rhs):
        if token in "+-" and previous is not None and previous not in "=(,&" and i > start:
            terms.append((sign, rhs[start:i].strip()))
            sign, start = token, i + 1
        if not token.isspace():
            previous = token[-1]
    terms.append((sign, rhs[start:].strip()))
    if terms[0][1].startswith("-"):
        terms[0] = ("-", terms[0][1][1:].strip())
    if len(terms) < 2 or not all(t for _, t in terms):
        return tex
    return split_lines(lhs, terms, width)


def split_inline(tex: str, width: float = LINE_WIDTH) -> list[str]:
    """An inline formula (in a sentence) wider than ``width`` (``tex_width``) as the pieces it can be cut
    into between its top-level relations: ``a = b = c`` -> ``["a", "= b", "= c"]``, for a printer to set
    as consecutive inline formulas, with a line break allowed between them (MathJax 3 never breaks inside
    one, and a sentence cannot wrap a formula wider than the column). One piece, ``[tex]``, when it fits or
    has no top-level relation; "top level": outside every brace, parenthesis and environment."""
    tex = tex.strip()
    if tex_width(tex) <= width:
        return [tex]
    cuts = [i for i, token in _top_level(tex) if token in ("=", r"\approx", r"\neq", r"\ne", r"\le", r"\ge")]
    cuts = [i for i in cuts if tex[:i].strip()]
    if not cuts:
        return [tex]
    pieces = [tex[a:b].strip() for a, b in zip([0] + cuts, cuts + [len(tex)])]
    return [p for p in pieces if p]
