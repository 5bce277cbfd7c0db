"""Typical mistakes attached to an answer: each a wrong value computed by the library's wrong formula,
with the message that names it, kept only when a checker can tell it from the right answer."""
from __future__ import annotations

import math
from dataclasses import replace
from typing import Any, Sequence

import numpy as np
import sympy as sp

from helpers.grading.answer import Answer, Mistake
from helpers.grading.check import reads_as_right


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
            if reads_as_right(answer, entries):
                continue
        kept.append(mistake)
        seen.append(entries)
    return replace(answer, mistakes=tuple(kept))
