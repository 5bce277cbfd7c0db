"""Numeric M(q): microseconds per call, the helpers' paths beside Pinocchio's CRBA and the Robotics Toolbox.

    python benchmarks/bench_numeric.py

Robots: the exam's 3R with uniform cylinders (``exam_3r.cylinder_values``) and the PUMA-like 6R
(``ex1_robots``, simple links, seeded random positive parameters). For each, one M(q) call of

* ``RobotModel.M_num``: the lambdified numpy matrix, with its input checks (the book's default);
* the bare lambdified function (``lambdify(..., modules="numpy", cse=True)``), no checks;
* ``RobotModel.M_function``: cse + C compiled once and called through ctypes (fresh array, checked q);
  and its flat ``math`` fallback (used when no C compiler is found);
* Pinocchio ``pin.crba(model, data, q)`` from Python (returns its reused buffer ``data.M``);
* the Robotics Toolbox ``DHRobot.inertia(q)`` (3R only: on the 6R it takes about as long per call).

Every path is first checked against ``M_num`` at the same q (the max difference is a figure too).
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import sympy as sp

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import per_call_interleaved, timed  # noqa: E402

from helpers.exams.june2024 import ex1 as E  # noqa: E402
from helpers.robots.pinocchio_model import pinocchio_model  # noqa: E402
from helpers.robots.catalog import puma_like_6r  # noqa: E402
from helpers.robots.lagrange import RobotModel  # noqa: E402
from helpers.robots.moving_frames import velocity_symbols  # noqa: E402


def robot_toolbox_model(table, links, values):
    """The same robot as an ``roboticstoolbox.DHRobot`` (standard DH; CoM and inertia in link frame i)."""
    import roboticstoolbox as rtb

    number = lambda e: float(sp.sympify(e).subs(values))  # noqa: E731
    num = lambda m: np.array(sp.Matrix(m).subs(values), dtype=float)  # noqa: E731
    dh_links = [rtb.RevoluteDH(d=number(row.d), a=number(row.a), alpha=number(row.alpha), m=number(link.m),
                               r=num(link.r_c).ravel(), I=num(link.I_c), Jm=0.0, G=1.0)
                for row, link in zip(table.rows, links)]
    return rtb.DHRobot(dh_links, name="bench")


def _case(name, table, links, model: RobotModel, values: dict, q, with_rtb: bool) -> dict:
    import pinocchio as pin

    p = [values[s] for s in model.params]
    figures = {}
    reference = model.M_num(q, p)
    raw = model._function("M", model.M, (model.q, model.params))
    compiled, t_compile = timed(model.M_function, p)
    flat = model.M_function(p, prefer="math")
    pin_model = pinocchio_model(table, links, values)
    pin_data = pin_model.createData()
    paths = {
        "lambdified M_num (numpy, checked)": lambda: model.M_num(q, p),
        "lambdified, bare function": lambda: raw(q, p),
        "generated C via ctypes (M_function)": lambda: compiled(q),
        "generated flat math (fallback)": lambda: flat(q),
        "Pinocchio pin.crba": lambda: pin.crba(pin_model, pin_data, q),
        "Pinocchio pin.crba + copy": lambda: pin.crba(pin_model, pin_data, q).copy(),
    }
    if with_rtb:
        robot = robot_toolbox_model(table, links, values)
        paths["Robotics Toolbox inertia"] = lambda: robot.inertia(q)
    for label, seconds in per_call_interleaved(paths).items():
        figures[f"{name}: {label}"] = (1e6 * seconds, "us/call")
    for label in ("generated C via ctypes (M_function)", "Pinocchio pin.crba", "Robotics Toolbox inertia"):
        if label in paths:
            figures[f"{name}: |M - M_num| max, {label}"] = (float(np.abs(np.asarray(paths[label]()) - reference).max()), "")
    figures[f"{name}: generate + compile the C code (once)"] = (t_compile, "s")
    figures[f"{name}: C path / pin.crba"] = (
        figures[f"{name}: generated C via ctypes (M_function)"][0] / figures[f"{name}: Pinocchio pin.crba"][0], "x")
    return figures


def run() -> dict:
    import os
    import tempfile

    from helpers.robots import codegen

    os.environ[codegen.CACHE_ENV] = tempfile.mkdtemp(prefix="bench-codegen-")  # time a real compile
    figures = {}
    values = E.cylinder_values()
    figures.update(_case("3R", E.TABLE, E.links(), E.derivation().model, values, np.array([0.3, -0.7, 1.1]), True))
    robot = puma_like_6r("simple")
    M = robot.inertia_matrix()
    n = robot.table.n
    model = RobotModel(robot.table.q, velocity_symbols(robot.table.q), M, sp.zeros(n, 1), sp.zeros(n, 1),
                       sp.zeros(n, n), robot.params)
    rng = np.random.default_rng(6)
    values6 = {s: float(rng.uniform(0.1, 1.0)) for s in robot.params}
    figures.update(_case("6R", robot.table, robot.links, model, values6, np.array([0.1, -0.4, 0.7, 1.0, -1.3, 0.5]), False))
    return figures


def main():
    for name, (value, unit) in run().items():
        print(f"{name:62s} {value:12.4g} {unit}")


if __name__ == "__main__":
    main()
