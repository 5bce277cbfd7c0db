"""Small Markdown/LaTeX formatting shared by the families.

Numbers are printed with a fixed number of decimals (no "-0.0000"), so that the same data always
gives the same text.
"""
from __future__ import annotations

import numpy as np
import sympy as sp


def num(x, digits: int = 4) -> str:
    """x with ``digits`` decimals, never "-0.000"."""
    s = f"{float(x):.{digits}f}"
    return s[1:] if s.startswith("-") and float(s) == 0 else s


def row(v, digits: int = 4) -> str:
    """A vector as a LaTeX row tuple (a, b, c)."""
    return "(" + ",\\ ".join(num(x, digits) for x in np.ravel(v)) + ")"


def vector(v, digits: int = 4, most: int = 6) -> str:
    """A vector as a row (``row``), or as a column (``column``) when it has more than ``most`` entries: a
    row of more would be wider than the text column on paper and on a phone."""
    return row(v, digits) if np.size(v) <= most else column(v, digits)


def column(v, digits: int = 4) -> str:
    """A vector as a LaTeX column."""
    return r"\begin{pmatrix} " + r" \\ ".join(num(x, digits) for x in np.ravel(v)) + r" \end{pmatrix}"


def matrix(A, digits: int = 4) -> str:
    """A matrix as a LaTeX pmatrix."""
    A = np.atleast_2d(np.asarray(A, dtype=float))
    rows = [" & ".join(num(x, digits) for x in r) for r in A]
    return r"\begin{pmatrix} " + r" \\ ".join(rows) + r" \end{pmatrix}"


def diag(v, digits: int = 4) -> str:
    """diag(a, b, c) in LaTeX."""
    return r"\mathrm{diag}" + row(v, digits)


def pi_multiple(x: float, max_denominator: int = 12) -> str:
    """An angle in rad that is a simple multiple of pi, in LaTeX (e.g. -\\frac{\\pi}{4}); else 4 decimals."""
    r = sp.Rational(x / np.pi).limit_denominator(max_denominator)
    if abs(float(r) * np.pi - x) > 1e-9:
        return num(x)
    return sp.latex(r * sp.pi)


def pi_row(v) -> str:
    """A vector of angles as multiples of pi: (0, \\frac{\\pi}{2}, ...)."""
    return "(" + ",\\ ".join(pi_multiple(x) for x in np.ravel(v)) + ")"


def wrap_plain(text: str, width: int = 88) -> str:
    """A long plain-syntax expression broken into lines of at most ~``width`` characters, only before a
    top-level `` + `` or `` - `` (outside parentheses), so that every line reads as a sum of whole terms."""
    pieces, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        depth += ch == "("
        depth -= ch == ")"
        if depth == 0 and text.startswith((" + ", " - "), i) and i > start:
            pieces.append(text[start:i])
            start = i + 1
    pieces.append(text[start:])
    lines, line = [], ""
    for piece in pieces:
        if line and len(line) + 1 + len(piece) > width:
            lines.append(line)
            line = "    " + piece
        else:
            line = f"{line} {piece}" if line else piece
    lines.append(line)
    return "\n".join(lines)


def plain_text(expr) -> str:
    """An expression as plain text for the statement data (``^`` for powers)."""
    return str(sp.sympify(expr)).replace("**", "^")


def verified_list(checks, of: str = "the derivation") -> str:
    """The solution's record of the independent checks, one line each: "**Verified** (independently of
    ``of``):" then "- name: passed; detail"."""
    return (f"**Verified** (independently of {of}):\n\n"
            + "\n".join(f"- {c.name}: {'passed' if c.passed else 'FAILED'}; {c.detail}" for c in checks) + "\n")
