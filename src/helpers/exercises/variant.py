"""What a generated exercise is, and the one pipeline that makes it: draw, then solve, then verify,
then display (PrairieLearn's ``server.py`` pattern: draw the parameters, then compute the answers).

    params = family.draw(rng)            # statement data, SI units; redrawn while family.reject(params)
    solution = family.solve(params)      # the library's answer, symbolic and numeric
    checks = family.verify(params, solution)   # independent: Pinocchio, simulation, finite differences
    variant = family.variant(seed, params, solution, checks)   # answers and data, worded (``worded``)

``run`` is that pipeline, and ``worded`` the last step: a family's ``variant`` hands its answers and
``answers.json`` data with the words of its statements module (``helpers.statements``). A ``Variant`` holds the statement data, the statement and solution texts, the
answers a student is asked (``helpers.grading.answer``) and the record of the checks. A variant whose
check failed is never returned (``UnverifiedVariant``).
"""
from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from typing import Any, Callable, Sequence

import numpy as np

from helpers.grading.answer import Answer, Check

#: How many draws a family may reject before ``generate`` gives up on a seed.
MAX_DRAWS = 200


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


@dataclass(frozen=True)
class Family:
    """A family as the pipeline sees it: its key, its title and its module's five functions

        draw(rng) -> params,  reject(params) -> reason | None,  solve(params) -> solution,
        verify(params, solution) -> checks,  variant(seed, params, solution, checks) -> Variant.

    A family module defines ``KEY``, ``TITLE`` and those functions; ``Family.of(module)`` reads them, so
    no module repeats them as methods."""
    key: str
    title: str
    draw: Callable[[np.random.Generator], Any]
    reject: Callable[[Any], str | None]
    solve: Callable[[Any], Any]
    verify: Callable[[Any, Any], Sequence[Check]]
    variant: Callable[[int, Any, Any, Sequence[Check]], Variant]

    @classmethod
    def of(cls, module) -> "Family":
        return cls(module.KEY, module.TITLE, module.draw, module.reject, module.solve, module.verify, module.variant)


def worded(key: str, seed: int, words, params, solution, checks: Sequence[Check], data: dict,
           answers: Sequence[Answer]) -> Variant:
    """The ``Variant`` of a family's draw, solution and checks, in the words of its statements module
    ``words`` (``helpers.statements.<family>``): ``title(params, sol)``, ``statement(params, sol)``,
    ``solution_text(params, sol, checks)``, ``draw_figure(fig, params, sol)`` and, when it has one,
    ``figure_alt(params, sol)``, the figure's text alternative (a figure may show the solution, as ex3's arm
    at rest at q_e). ``data`` and ``answers`` are the family's own."""
    def figure(fig):
        words.draw_figure(fig, params, solution)

    if hasattr(words, "figure_alt"):
        figure.alt = words.figure_alt(params, solution)
    return Variant(key, seed, words.title(params, solution), data, words.statement(params, solution),
                   words.solution_text(params, solution, checks), tuple(answers), tuple(checks), draw_figure=figure)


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


