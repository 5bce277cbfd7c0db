"""The exercise families, by key. Each module defines ``FAMILY``, an object with the ``Family`` protocol
of ``helpers.practice.variant``; it is imported only when asked for."""
from __future__ import annotations

from importlib import import_module

#: key -> module of the family (the key is the exercise number of the exam it generalizes).
MODULES = {
    "ex1": "helpers.practice.families.dynamics",
    "ex2": "helpers.practice.families.redundancy",
    "ex3": "helpers.practice.families.elastic",
    "ex4": "helpers.practice.families.fault",
    "ex5": "helpers.practice.families.newton_euler",
    "ex6": "helpers.practice.families.time_scaling",
    "ex7": "helpers.practice.families.task_priority",
    "ex8": "helpers.practice.families.impedance",
}


def family(name: str):
    """The family registered as ``name`` (``ValueError`` naming the known ones otherwise)."""
    if name not in MODULES:
        raise ValueError(f"unknown family {name!r}: choose one of {', '.join(MODULES)}")
    return import_module(MODULES[name]).FAMILY
