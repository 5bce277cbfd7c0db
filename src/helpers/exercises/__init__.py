"""The exercise families, one module per kind of exercise, and their registry.

A family module only draws, rejects, verifies and wires: it defines ``KEY``, ``TITLE`` and the five
functions of the pipeline (``helpers.exercises.variant``), takes the mathematics it asks about from the
library (``helpers.robots``, ``helpers.control``, ``helpers.estimation``), and its words (title,
statement, worked solution, figure) from the module of the same name in ``helpers.statements``. Its
``variant`` wires the answers (with their typical mistakes), the ``answers.json`` data and those words
into a ``Variant``. No family imports another family, and none takes a name starting with ``_`` from
another module.

May import: the library, control, estimation, ui, grading (the answer model), the statements and the
exams' data (the June 2024 instances); nothing that publishes (``helpers.publish``) or a notebook's panel.
"""
from __future__ import annotations

from importlib import import_module

import numpy as np

from helpers.exercises.variant import Family, Variant, run, seed_value

#: key -> module of the family (the key is the exercise number of the exam it generalizes).
MODULES = {
    "ex1": "helpers.exercises.dynamics",
    "ex2": "helpers.exercises.redundancy",
    "ex3": "helpers.exercises.elastic",
    "ex4": "helpers.exercises.fault",
    "ex5": "helpers.exercises.newton_euler",
    "ex6": "helpers.exercises.time_scaling",
    "ex7": "helpers.exercises.task_priority",
    "ex8": "helpers.exercises.impedance",
    "ex9": "helpers.exercises.computed_torque",
    "ex10": "helpers.exercises.adaptive",
    "ex11": "helpers.exercises.gravity_learning",
    "ex12": "helpers.exercises.calibration",
    "ex13": "helpers.exercises.identification",
    "ex14": "helpers.exercises.hybrid",
    "ex15": "helpers.exercises.visual_servoing",
}


def family(name: str) -> Family:
    """The family registered as ``name`` (``ValueError`` naming the known ones otherwise)."""
    if name not in MODULES:
        raise ValueError(f"unknown family {name!r}: choose one of {', '.join(MODULES)}")
    return Family.of(import_module(MODULES[name]))


def generate(name: str, seed) -> Variant:
    """Draw, solve and verify one variant of family ``name`` from ``seed`` (deterministic).

    Degenerate draws are redrawn from the same generator, so a seed always gives the same variant.
    """
    fam, seed = family(name), seed_value(seed)
    return run(fam, seed, np.random.default_rng(seed))
