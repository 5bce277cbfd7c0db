"""What a generated exercise is: its data, its solution, the answers asked of a student, and the
record of its independent verification. One pipeline for every family (``generate``).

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
names it. A checker that finds a typed answer wrong compares it with each mistake under the answer's
own tolerance, and shows the first one that matches. ``with_mistakes`` builds them and drops a
mistake that coincides with the right answer (or with an earlier mistake) for that variant, so a
message is never shown for an answer that is right.
"""
from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field, replace
from typing import Any, Callable, Literal, Protocol, Sequence

import numpy as np
import sympy as sp

KINDS = ("number", "vector", "expression")
#: How many sample points an expression answer stores.
N_POINTS = 5
#: How many draws a family may reject before ``generate`` gives up on a seed.
MAX_DRAWS = 200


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


@dataclass
class Variant:
    family: str                    # "ex1" ... "ex4"
    seed: int
    title: str
    data: dict[str, Any]           # statement data, JSON-able, SI units
    statement: str                 # Markdown with $...$ / $$...$$ math (MyST-compatible), no solution in it
    solution: str                  # Markdown: the worked solution
    answers: tuple[Answer, ...]
    checks: tuple[Check, ...]
    draw_figure: Callable | None = field(default=None, repr=False, compare=False)  # draw_figure(fig) -> None

    @property
    def verified(self) -> bool:
        return bool(self.checks) and all(c.passed for c in self.checks)

    def to_json(self) -> dict:
        return {"family": self.family, "seed": self.seed, "title": self.title, "data": self.data,
                "answers": [a.to_json() for a in self.answers],
                "checks": [asdict(c) for c in self.checks]}

    def dumps(self) -> str:
        """Canonical JSON text (sorted keys, fixed float format): the same seed gives the same bytes."""
        return json.dumps(self.to_json(), sort_keys=True, indent=1, ensure_ascii=False) + "\n"


class Family(Protocol):
    key: str                       # "ex1" ...
    title: str

    def draw(self, rng: np.random.Generator) -> Any: ...
    def reject(self, params: Any) -> str | None: ...     # a reason when the draw is degenerate, else None
    def solve(self, params: Any) -> Any: ...
    def verify(self, params: Any, solution: Any) -> Sequence[Check]: ...
    def variant(self, seed: int, params: Any, solution: Any, checks: Sequence[Check]) -> Variant: ...


@dataclass(frozen=True)
class FamilyOf:
    """A ``Family`` made of a module's five functions, for a family written as functions (ex6, ex8)."""
    key: str
    title: str
    draw: Callable[[np.random.Generator], Any]
    reject: Callable[[Any], str | None]
    solve: Callable[[Any], Any]
    verify: Callable[[Any, Any], Sequence[Check]]
    variant: Callable[[int, Any, Any, Sequence[Check]], Variant]


class UnverifiedVariant(RuntimeError):
    """A variant whose independent check failed: it is never shown."""


def seed_value(seed) -> int:
    """The seed as a non-negative int (``ValueError`` naming it otherwise)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        try:
            seed = int(str(seed), 10)
        except ValueError:
            raise ValueError(f"seed must be a non-negative integer, got {seed!r}") from None
    if seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    return int(seed)


def generate(name: str, seed) -> Variant:
    """Draw, solve and verify one variant of family ``name`` from ``seed`` (deterministic).

    Degenerate draws are redrawn from the same generator, so a seed always gives the same variant.
    """
    from helpers.practice.families import family

    fam, seed = family(name), seed_value(seed)
    return run(fam, seed, np.random.default_rng(seed))


def run(fam: Family, seed: int, rng: np.random.Generator | None = None, params=None) -> Variant:
    """The pipeline for given ``params`` (the exam's own data) or for draws from ``rng``."""
    if params is None:
        for _ in range(MAX_DRAWS):
            params = fam.draw(rng)
            if fam.reject(params) is None:
                break
        else:
            raise RuntimeError(f"family {fam.key}: no well-posed draw in {MAX_DRAWS} tries for seed {seed}")
    elif (reason := fam.reject(params)) is not None:
        raise ValueError(f"params: {reason}")
    solution = fam.solve(params)
    checks = tuple(fam.verify(params, solution))
    v = fam.variant(seed, params, solution, checks)
    if not v.verified:
        failed = "; ".join(f"{c.name}: {c.detail}" for c in checks if not c.passed) or "no check ran"
        raise UnverifiedVariant(f"{fam.key} seed {seed}: {failed}")
    return v


# ---------------------------------------------------------------------------------------------------
# Answers from library results
# ---------------------------------------------------------------------------------------------------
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
                  atol: float = 1e-4, note: str = "") -> Answer:
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"answer {name!r}: value must be finite, got {value}")
    return Answer(name, label, "number", unit, value=round(value, 12), rtol=rtol, atol=atol, note=note)


def vector_answer(name: str, label: str, value, unit: str = "", rtol: float = 1e-3,
                  atol: float = 1e-4, note: str = "", matrix: bool = False) -> Answer:
    """A vector answer; with ``matrix=True`` a 2-D ``value`` keeps its shape (entries row by row)."""
    array = np.asarray(value, dtype=float)
    if matrix and array.ndim != 2:
        raise ValueError(f"answer {name!r}: a matrix needs a 2-D value, got shape {array.shape}")
    v = tuple(round(float(x), 12) for x in array.reshape(-1))
    if not all(math.isfinite(x) for x in v):
        raise ValueError(f"answer {name!r}: value must be finite, got {v}")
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


def _close(a: Sequence[float], b: Sequence[float], answer: Answer) -> bool:
    """Every entry of ``a`` within the answer's tolerance of ``b``: |a - b| <= atol + rtol |b|."""
    return len(a) == len(b) and all(abs(x - y) <= answer.atol + answer.rtol * abs(y) for x, y in zip(a, b))


def with_mistakes(answer: Answer, *mistakes: tuple[str, str, Any]) -> Answer:
    """``answer`` with its typical mistakes, each given as ``(name, message, wrong)``.

    ``wrong`` is what the mistake gives: a number or an array for a number or vector answer (a matrix
    in its own shape), a sympy expression in the answer's variables for an expression answer (it is
    evaluated at the answer's sample points). A mistake whose values coincide with the right answer's,
    or with those of a mistake kept before it, under the answer's tolerance, is dropped for this
    variant: it could never be told apart, so its message would be shown for a right answer. So is a
    number or vector mistake that the checker would read as right when typed in full or to 3 significant
    digits (``check.reads_as_right``): the digit rule accepts the right value rounded to its last digit,
    within one unit, so a mistake that close is one no student can be caught making.
    """
    right = (answer.values if answer.kind == "expression"
             else answer.value if isinstance(answer.value, tuple) else (answer.value,))
    kept: list[Mistake] = list(answer.mistakes)
    seen = [tuple(m.values) if answer.kind == "expression"
            else m.value if isinstance(m.value, tuple) else (m.value,) for m in kept]
    for name, message, wrong in mistakes:
        if any(m.name == name for m in kept):
            raise ValueError(f"answer {answer.name!r}: mistake {name!r} declared twice")
        if answer.kind == "expression":
            symbols = [sp.Symbol(v) for v in answer.variables]
            expr = sp.sympify(wrong).subs({sp.Symbol(v, **a): sp.Symbol(v) for v in answer.variables
                                           for a in ({"positive": True}, {"real": True})})
            extra = expr.free_symbols - set(symbols)
            if extra:
                raise ValueError(f"answer {answer.name!r}: mistake {name!r} uses {sorted(map(str, extra))} "
                                 "beyond the answer's variables")
            f = sp.lambdify(symbols, expr, modules="math")
            values = tuple(round(float(f(*(p[v] for v in answer.variables))), 12) for p in answer.points)
            entries, mistake = values, Mistake(name, message, values=values)
        else:
            array = np.asarray(wrong, dtype=float).reshape(-1)
            entries = tuple(round(float(x), 12) for x in array)
            if len(entries) != len(right):
                raise ValueError(f"answer {answer.name!r}: mistake {name!r} has {len(entries)} entries, "
                                 f"the answer {len(right)}")
            mistake = Mistake(name, message, value=entries if answer.kind == "vector" else entries[0])
        if not all(math.isfinite(x) for x in entries):
            raise ValueError(f"answer {answer.name!r}: mistake {name!r} is not finite")
        if _close(entries, right, answer) or any(_close(entries, s, answer) for s in seen):
            continue
        if answer.kind != "expression":
            from helpers.practice.check import reads_as_right  # check reads Answer: imported here, not above
            if reads_as_right(answer, entries):
                continue
        kept.append(mistake)
        seen.append(entries)
    return replace(answer, mistakes=tuple(kept))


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
