"""Small Markdown/LaTeX formatting shared by the redundancy (ex2) and elastic (ex3) families.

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
