"""The answer model: what a student is asked, with its tolerance, and the record of a check.

An ``Answer`` is one quantity a student types:

- ``number``: ``value`` is a float, accepted when |x - value| <= atol + rtol |value|;
- ``vector``: ``value`` is a tuple of floats, each entry checked the same way;
- ``expression``: ``expression`` is the correct expression in plain syntax (``^`` for powers,
  ``sin``/``cos``, names such as ``q2``, ``qd1``, ``m3``, ``d_c3``, ``I_c3z``); ``variables`` lists
  the symbols it may use; ``points`` are sample points of those variables and ``values`` the correct
  expression's values there, so that a page can check a typed expression with no CAS: evaluate it at
  each point and compare with the same tolerance.

A ``vector`` with a ``shape`` (rows, columns) is a matrix, its ``value`` read row by row.

Each answer may carry ``mistakes``: typical wrong answers that the library computes (q̇_H typed for q̇,
the sign of e flipped, Jᵀ for J, the PD equilibrium without gravity ...), each with the message that
names it; ``helpers.grading.mistakes.with_mistakes`` builds them. A ``Check`` is one independent
verification of a variant (what was compared, whether it passed, by how much).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from decimal import Decimal
from typing import Callable, Literal, Sequence

import numpy as np
import sympy as sp


KINDS = ("number", "vector", "expression")


#: How many sample points an expression answer stores.
N_POINTS = 5

#: Significant digits a number is asked with (every statement says "give 4 significant digits"), and
#: the margin of its tolerance in units of the last digit: SARP.moodle's convention of ±1.1 units, so
#: that a typed decimal exactly one unit away (2.501 for 2.5) is never decided by floating-point error.
DIGITS = 4
MARGIN_TENTHS = 11


def decimal_exponent(x: float) -> int:
    """The decimal exponent of ``x`` (of its shortest round-trip digits, as JavaScript's toExponential)."""
    return Decimal(repr(float(x))).adjusted()


def digit_tolerance(exponent: int) -> float:
    """1.1 units of the digit 10^exponent, parsed from its decimal text (the same float in the page)."""
    return float(f"{MARGIN_TENTHS}e{exponent - 1}")


def tolerance(value: float, atol: float, exponent: int | None = None) -> float:
    """The absolute tolerance of a plain number typed for ``value``: 1.1 units of its ``DIGITS``-th
    significant digit, or of the last digit typed (10^exponent) when that is finer (a more precise
    answer must be right to its own last digit); ``atol`` for a value that is exactly 0 (the answer's
    zero tolerance, from the scale of the quantities it is computed from: ``zero_tolerance``)."""
    if value == 0:
        return atol
    own = decimal_exponent(value) - DIGITS + 1
    if exponent is None:
        return digit_tolerance(own)
    # never finer than the 12th significant digit or the 12th decimal, the precision values are stored
    # with (a repr of a float sum, 0.6999999999999998 for 0.7, is right)
    return digit_tolerance(min(own, max(exponent, own - 8, -12)))


def zero_tolerance(scale: float) -> float:
    """The tolerance of an answer that is exactly 0 among quantities of size ``scale``: what a number of
    that size gets, 1.1 units of its 4th significant digit (1e-4 when the scale is 0 too)."""
    scale = abs(float(scale))
    return tolerance(scale, 1e-4) if scale > 0 and math.isfinite(scale) else 1e-4


@dataclass(frozen=True)
class Mistake:
    """A typical wrong answer and what it is: ``value`` for a number or vector answer, ``values`` (at
    the answer's own sample points) for an expression answer."""
    name: str                      # key, unique within the answer: "qd_H", "sign_e", "J_transposed"
    message: str                   # shown to the student, e.g. "this is q̇_H, the command without feedback"
    value: float | tuple[float, ...] | None = None
    values: tuple[float, ...] = ()

    def to_json(self) -> dict:
        return {"name": self.name, "message": self.message,
                "value": list(self.value) if isinstance(self.value, tuple) else self.value,
                "values": list(self.values)}


@dataclass(frozen=True)
class Answer:
    name: str                      # key, unique within a variant: "M11", "qd_feedback", "r1_steady"
    label: str                     # LaTeX shown before the answer field, e.g. r"M_{11}(\boldsymbol q)"
    kind: Literal["number", "vector", "expression"]
    unit: str = ""                 # SI unit ("" when dimensionless), e.g. "rad/s", "kg m^2"
    value: float | tuple[float, ...] | None = None
    expression: str | None = None
    variables: tuple[str, ...] = ()
    points: tuple[dict[str, float], ...] = ()
    values: tuple[float, ...] = ()
    rtol: float = 1e-3
    atol: float = 1e-6
    note: str = ""                 # what the statement fixes, e.g. "the basis of rho named in the statement"
    shape: tuple[int, ...] = ()    # a vector that is a matrix: (rows, columns), value row by row
    mistakes: tuple[Mistake, ...] = ()

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}, got {self.kind!r}")
        if self.kind == "expression":
            if not self.expression or len(self.points) != len(self.values) or not self.points:
                raise ValueError(f"answer {self.name!r}: an expression needs its text, points and values")
        elif self.value is None:
            raise ValueError(f"answer {self.name!r}: a {self.kind} needs its value")
        if self.shape and (self.kind != "vector" or math.prod(self.shape) != len(self.value)):
            raise ValueError(f"answer {self.name!r}: shape {self.shape} does not fit a {self.kind} "
                             f"of {len(self.value) if isinstance(self.value, tuple) else 1} entries")

    def to_json(self) -> dict:
        d = asdict(self)
        d["points"] = [dict(p) for p in self.points]
        d["values"] = list(self.values)
        d["variables"] = list(self.variables)
        if isinstance(self.value, tuple):
            d["value"] = list(self.value)
        d["shape"] = list(self.shape)
        d["mistakes"] = [m.to_json() for m in self.mistakes]
        return d


@dataclass(frozen=True)
class Check:
    """One independent verification: what was compared, whether it passed, and by how much."""
    name: str                      # e.g. "M vs Pinocchio CRBA"
    passed: bool
    detail: str                    # e.g. "max |M - M_pin| = 3e-16 at 5 random points (bound 1e-9)"
    error: float | None = None     # the measured discrepancy, when there is one
    bound: float | None = None


#: A float coefficient at most this fraction of the expression's largest number (or of 1) is rounding noise.
NOISE = 1e-12


def snap_noise(expr: sp.Expr) -> sp.Expr:
    """``expr`` with its rounding noise set to zero: every float ``c`` with

        |c| <= NOISE * max(1, max |x| over the numbers x of expr)

    becomes 0 (the -1.8e-16 theta2 of a g(q_d) evaluated where a cosine vanishes), so that a term
    that is zero in exact arithmetic is neither shown nor asked. Exact numbers are left alone."""
    expr = sp.sympify(expr)
    floats = expr.atoms(sp.Float)
    if not floats:
        return expr
    numbers = [abs(float(x)) for x in expr.atoms(sp.Number) if x.is_finite]
    tol = NOISE * max([1.0, *numbers])
    noise = {x: sp.S.Zero for x in floats if abs(float(x)) <= tol}
    return expr.xreplace(noise) if noise else expr


def plain(expr: sp.Expr) -> str:
    """An expression in the plain syntax a student types: ``^`` for powers, ``sin``/``cos``, ``*``;
    rounding noise snapped to zero first (``snap_noise``)."""
    return sp.sstr(snap_noise(expr), order="lex").replace("**", "^")


def number_answer(name: str, label: str, value: float, unit: str = "", rtol: float = 1e-3,
                  atol: float | None = None, note: str = "", scale: float | None = None) -> Answer:
    """A number answer. ``atol`` is its tolerance when the value is exactly 0 (a plain number that is
    not 0 is judged by its digits, ``tolerance``); ``scale``, the size of the quantities the value is
    computed from, sets it to ``zero_tolerance(scale)`` (default 1e-4). ``rtol`` and ``atol`` also
    judge a formula typed for the number (``pi/6``)."""
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"answer {name!r}: value must be finite, got {value}")
    if atol is None:
        atol = zero_tolerance(scale) if scale is not None else 1e-4
    return Answer(name, label, "number", unit, value=round(value, 12), rtol=rtol, atol=atol, note=note)


def vector_answer(name: str, label: str, value, unit: str = "", rtol: float = 1e-3,
                  atol: float | None = None, note: str = "", matrix: bool = False,
                  scale: float | None = None) -> Answer:
    """A vector answer; with ``matrix=True`` a 2-D ``value`` keeps its shape (entries row by row).

    ``atol`` is the tolerance of an entry that is exactly 0; by default ``zero_tolerance`` of
    ``scale``, or of the vector's largest entry (a 0 among entries of size 27 is 0 to 1.1e-2). Every
    other entry is judged by its own digits (``tolerance``)."""
    array = np.asarray(value, dtype=float)
    if matrix and array.ndim != 2:
        raise ValueError(f"answer {name!r}: a matrix needs a 2-D value, got shape {array.shape}")
    v = tuple(round(float(x), 12) for x in array.reshape(-1))
    if not all(math.isfinite(x) for x in v):
        raise ValueError(f"answer {name!r}: value must be finite, got {v}")
    if atol is None:
        atol = zero_tolerance(scale if scale is not None else max((abs(x) for x in v), default=0.0))
    return Answer(name, label, "vector", unit, value=v, rtol=rtol, atol=atol, note=note,
                  shape=tuple(array.shape) if matrix else ())


def sample_point(symbols: Sequence[sp.Symbol], rng: np.random.Generator) -> dict[str, float]:
    """A random point: joint angles and rates in [-pi, pi] and [-2, 2], positive parameters in [0.5, 2]."""
    point = {}
    for s in symbols:
        if s.is_positive:
            point[s.name] = round(float(rng.uniform(0.5, 2.0)), 6)
        else:
            point[s.name] = round(float(rng.uniform(-math.pi, math.pi)), 6)
    return point


def expression_answer(name: str, label: str, expr: sp.Expr, rng: np.random.Generator, unit: str = "",
                      rtol: float = 1e-6, atol: float = 1e-9, note: str = "",
                      variables: Sequence[sp.Symbol] | None = None) -> Answer:
    """An expression answer with ``N_POINTS`` sample points drawn from ``rng`` and the values there
    (rounding noise in ``expr`` snapped to zero first, ``snap_noise``: the text and the values agree).

    ``variables`` are the symbols a student may use (default: those of ``expr``, sorted by name).
    """
    expr = snap_noise(expr)
    symbols = sorted(variables if variables is not None else expr.free_symbols, key=lambda s: s.name)
    missing = expr.free_symbols - set(symbols)
    if missing:
        raise ValueError(f"answer {name!r}: expression uses {sorted(map(str, missing))} beyond its variables")
    f = sp.lambdify(symbols, expr, modules="math")
    points = tuple(sample_point(symbols, rng) for _ in range(N_POINTS))
    values = tuple(round(float(f(*(p[s.name] for s in symbols))), 12) for p in points)
    return Answer(name, label, "expression", unit, expression=plain(expr),
                  variables=tuple(s.name for s in symbols), points=points, values=values,
                  rtol=rtol, atol=atol, note=note)


def worst_at_points(answers: Sequence[Answer], reference: Callable[[str, dict], float]) -> tuple[float, str, int]:
    """An independent check of expression answers at their own sample points:

        max over answers a, points x_k of |a.values[k] - reference(a.name, x_k)| / max(1, |reference(a.name, x_k)|),

    with the answer where it is reached and the number of expression answers checked.
    """
    worst, where, count = 0.0, "", 0
    for answer in answers:
        if answer.kind != "expression":
            continue
        count += 1
        for point, value in zip(answer.points, answer.values):
            expected = reference(answer.name, point)
            err = abs(value - expected) / max(1.0, abs(expected))
            if err > worst or not where:
                worst, where = err, answer.name
    return worst, where, count
