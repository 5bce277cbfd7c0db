"""A small stand-in family for the exam writer's tests, with the ``Family`` protocol of
``helpers.exercises.variant``: a planar 2R arm (a DH table with random link lengths and a
configuration), asked for its end-effector position (number, vector and expression answers).

It is solved with the library's DH kinematics and verified against the closed form
p = (l1 c1 + l2 c12, l1 s1 + l2 s12), so its checks can fail. ``install()`` registers it under
every key of ``helpers.exercises.MODULES`` (one module per key, ``fake_family_ex1`` ...), so
that the exam writer can be tested before the real families exist.
"""
from __future__ import annotations

import math
import sys
import types

import numpy as np
import sympy as sp

from helpers import exercises as families
from helpers.exercises.variant import Variant
from helpers.grading.answer import Check, expression_answer, number_answer, vector_answer


class FakeFamily:
    def __init__(self, key: str):
        self.key = key
        self.title = f"Planar 2R position ({key})"

    def draw(self, rng):
        return {"l": [round(float(x), 3) for x in rng.uniform(0.3, 1.5, 2)],
                "q": [round(float(x), 3) for x in rng.uniform(-2.5, 2.5, 2)]}

    def reject(self, params):
        return "arm stretched (singular)" if abs(math.sin(params["q"][1])) < 0.1 else None

    def solve(self, params):
        from helpers.robots.dh import dh_table, forward_kinematics  # the library's DH kinematics

        (l1, l2) = params["l"]
        table = dh_table([(0, l1, 0, None), (0, l2, 0, None)], "RR")
        T = forward_kinematics(table)[-1].subs(dict(zip(table.q, params["q"])))
        return {"p": np.array([float(T[0, 3]), float(T[1, 3])])}

    def verify(self, params, solution):
        (l1, l2), (q1, q2) = params["l"], params["q"]
        closed = np.array([l1 * math.cos(q1) + l2 * math.cos(q1 + q2), l1 * math.sin(q1) + l2 * math.sin(q1 + q2)])
        err = float(np.max(np.abs(solution["p"] - closed)))
        return [Check("p vs closed form", err < 1e-12, f"max |p - p_closed| = {err:.1e} (bound 1e-12)", err, 1e-12)]

    def variant(self, seed, params, solution, checks):
        rng = np.random.default_rng([seed, 1])
        (l1, l2), (q1, q2) = params["l"], params["q"]
        p = solution["p"]
        s_q1, s_q2 = sp.symbols("q1 q2", real=True)
        s_l1, s_l2 = sp.symbols("l1 l2", positive=True)
        px_expr = s_l1 * sp.cos(s_q1) + s_l2 * sp.cos(s_q1 + s_q2)
        statement = (
            "A planar 2R arm has the DH table\n\n"
            "| $i$ | $\\alpha_i$ | $a_i$ [m] | $d_i$ | $\\theta_i$ |\n|---|---|---|---|---|\n"
            f"| 1 | 0 | {l1} | 0 | $q_1$ |\n| 2 | 0 | {l2} | 0 | $q_2$ |\n\n"
            f"and is at $\\boldsymbol q = ({q1}, {q2})$ rad. Find the end-effector position "
            "$\\boldsymbol p = (p_x, p_y)$ and $p_x(\\boldsymbol q)$ as an expression.\n")
        solution_md = ("$$p_x = l_1 \\cos q_1 + l_2 \\cos(q_1 + q_2), \\quad "
                       "p_y = l_1 \\sin q_1 + l_2 \\sin(q_1 + q_2)$$\n")
        answers = (
            number_answer("px", "p_x", p[0], "m"),
            vector_answer("p", r"\boldsymbol p", p, "m"),
            expression_answer("px_q", r"p_x(\boldsymbol q)", px_expr, rng, "m"),
        )

        def draw_figure(fig):
            ax = fig.add_subplot()
            pts = np.array([[0, 0], [l1 * math.cos(q1), l1 * math.sin(q1)], p])
            ax.plot(pts[:, 0], pts[:, 1], "o-", lw=3)
            ax.set_aspect("equal")
            ax.set_title("The 2R arm at q")

        return Variant(self.key, seed, self.title, {"dh": [{"alpha": 0.0, "a": l1, "d": 0.0, "theta": "q1"},
                                                           {"alpha": 0.0, "a": l2, "d": 0.0, "theta": "q2"}],
                                                    "q": params["q"]},
                       statement, solution_md, answers, tuple(checks), draw_figure)


def family_module(name: str, fam: FakeFamily) -> types.ModuleType:
    """A module that holds ``fam`` as a family module does: KEY, TITLE and the five functions."""
    module = types.ModuleType(name)
    module.KEY, module.TITLE = fam.key, fam.title
    for function in ("draw", "reject", "solve", "verify", "variant"):
        setattr(module, function, getattr(fam, function))
    return module


def install(monkeypatch=None):
    """Register the fake family under every key (with pytest's ``monkeypatch``, undone after the test)."""
    modules = {}
    for key in families.MODULES:
        name = f"fake_family_{key}"
        sys.modules[name] = family_module(name, FakeFamily(key))
        modules[key] = name
    if monkeypatch is not None:
        monkeypatch.setattr(families, "MODULES", modules)
    else:
        families.MODULES = modules
    return modules
