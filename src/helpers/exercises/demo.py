"""A small stand-in family ("demo") with answers of every kind: it proves the practice machinery
(pages, page checker, notebook) on every run, whatever families are merged. Not in the registry
``MODULES``; ``demo_variant`` runs it through the same pipeline.

A planar 3R arm with random link lengths and configuration. Asked: the x coordinate of the end
effector (number), its position (vector), the inertia entry M11(q) of a 2R with point masses at the
link ends (expression with the c2 shorthand) and a sum with s23 (expression). Verified: the forward
kinematics against the product of complex exponentials.
"""
from __future__ import annotations

import cmath
import sys
import math
from dataclasses import dataclass

import numpy as np
import sympy as sp

from helpers.exercises.variant import Family, Variant, run
from helpers.grading.answer import Check, expression_answer, number_answer, vector_answer


@dataclass(frozen=True)
class Params:
    lengths: tuple[float, float, float]
    q: tuple[float, float, float]


KEY = "demo"
TITLE = "Demo: a planar 3R arm"


def draw(rng: np.random.Generator) -> Params:
    lengths = tuple(round(float(x), 2) for x in rng.uniform(0.4, 1.2, 3))
    q = tuple(round(float(x), 2) for x in rng.uniform(-1.5, 1.5, 3))
    return Params(lengths, q)


def reject(params: Params) -> str | None:
    if min(abs(x) for x in params.q) < 0.1:
        return "a joint angle near zero"
    return None


def solve(params: Params):
    angles = np.cumsum(params.q)
    p = np.array([sum(l * math.cos(a) for l, a in zip(params.lengths, angles)),
                  sum(l * math.sin(a) for l, a in zip(params.lengths, angles))])
    q2, q3 = sp.symbols("q2 q3")
    m1, m2, l1, l2, a2, a3 = sp.symbols("m1 m2 l1 l2 a2 a3", positive=True)
    M11 = m1 * l1 ** 2 + m2 * (l1 ** 2 + l2 ** 2 + 2 * l1 * l2 * sp.cos(q2))
    y23 = a2 * sp.sin(q2) + a3 * sp.sin(q2 + q3)
    return {"p": p, "M11": M11, "y23": y23}


def verify(params: Params, solution) -> list[Check]:
    z = sum(l * cmath.exp(1j * a) for l, a in zip(params.lengths, np.cumsum(params.q)))
    err = abs(complex(*solution["p"]) - z)
    return [Check("p vs complex exponentials", err < 1e-12, f"|p - p_complex| = {err:.1e}", err, 1e-12)]


def variant(seed: int, params: Params, solution, checks) -> Variant:
    rng = np.random.default_rng([seed, 1])
    l1, l2, l3 = params.lengths
    q1, q2, q3 = params.q
    p = solution["p"]
    answers = (
        number_answer("x_E", r"x_E", p[0], unit="m"),
        vector_answer("p_E", r"\boldsymbol p_E", p, unit="m"),
        expression_answer("M11", r"M_{11}(\boldsymbol q)", solution["M11"], rng, unit="kg m^2"),
        expression_answer("y23", r"a_2 \sin q_2 + a_3 \sin(q_2 + q_3)", solution["y23"], rng, unit="m"),
    )
    statement = (
        f"A planar 3R arm has links of lengths $l_1 = {l1}$ m, $l_2 = {l2}$ m, $l_3 = {l3}$ m and is "
        f"at $\\boldsymbol q = ({q1}, {q2}, {q3})$ rad.\n\n"
        "1. Give the $x$ coordinate $x_E$ of its end effector and its position $\\boldsymbol p_E$.\n"
        "2. For a 2R arm with point masses $m_1$, $m_2$ at the ends of links of lengths $l_1$, $l_2$, "
        "give $M_{11}(\\boldsymbol q)$.\n"
        "3. Write $a_2 \\sin q_2 + a_3 \\sin(q_2 + q_3)$ with the shorthands of the book.\n"
    )
    solution_md = (
        f"$x_E = \\sum_i l_i \\cos(q_1 + \\dots + q_i) = {p[0]:.4f}$ m and "
        f"$\\boldsymbol p_E = ({p[0]:.4f}, {p[1]:.4f})$ m.\n\n"
        "$$M_{11} = m_1 l_1^2 + m_2 (l_1^2 + l_2^2 + 2 l_1 l_2 c_2)$$\n\n"
        "and the sum is $a_2 s_2 + a_3 s_{23}$.\n"
    )

    def draw_figure(fig):
        from helpers.ui.drawing import draw_base, draw_planar_arm

        ax = fig.add_subplot()
        draw_base(ax)
        draw_planar_arm(ax, params.q, params.lengths, label_joints=True)
        ax.set_aspect("equal")
        ax.set_xlim(-3.2, 3.2)
        ax.set_ylim(-3.2, 3.2)
        ax.grid(alpha=0.3)

    data = {"lengths": list(params.lengths), "q": list(params.q),
            "figure_alt": f"A planar 3R arm with links {l1}, {l2}, {l3} m at q = ({q1}, {q2}, {q3}) rad"}
    return Variant(KEY, seed, f"{TITLE} (seed {seed})", data, statement, solution_md,
                   answers, tuple(checks), draw_figure)


def demo_variant(seed: int) -> Variant:
    return run(Family.of(sys.modules[__name__]), seed, np.random.default_rng(seed))
