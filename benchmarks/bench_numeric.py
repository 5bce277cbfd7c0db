"""Numeric M(q), c(q, qd), g(q): microseconds per call, the helpers beside Pinocchio and the Robotics Toolbox.

    python benchmarks/bench_numeric.py

Robots: the exam's 3R with uniform cylinders (``exam_3r.cylinder_values``), the PUMA-like 6R
(``puma_like_6r``, simple links, seeded random positive parameters) and the Robotics Toolbox's
Puma 560 as published (``robots.published``: every parameter a number). For each, one call of

* ``RobotModel.M_num``, ``c_num``, ``g_num``: what a user gets; for a ``from_dh`` model the
  straight-line C of ``robots.dynamics_code`` (the Jacobian form of Newton-Euler), checked inputs;
* ``RobotModel.M_function``, ``c_function``, ``g_function``: the same with the parameter values
  bound, for loops;
* the lambdified expanded M (``lambdify(..., cse=True)``, the former M_num), no checks;
* Pinocchio ``pin.crba`` (M), ``pin.rnea(q, qd, 0)`` on the model without gravity (c) and
  ``pin.computeGeneralizedGravity`` (g), called from Python;
* the Robotics Toolbox ``DHRobot.inertia(q)`` (3R only: on the 6R it takes about as long per call).

Every path is first checked against Pinocchio at the same state (the max difference is a figure).
The first calls of M_num, c_num and g_num (code written and compiled, with an empty compile cache)
are timed in a fresh process for the 6R, as a user meets them.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import sympy as sp

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import per_call_interleaved  # noqa: E402

from helpers.exams.june2024 import ex1 as E  # noqa: E402
from helpers.robots.catalog import puma_like_6r  # noqa: E402
from helpers.robots.lagrange import RobotModel  # noqa: E402


def robot_toolbox_model(table, links, values):
    """The same robot as an ``roboticstoolbox.DHRobot`` (standard DH; CoM and inertia in link frame i)."""
    import roboticstoolbox as rtb

    number = lambda e: float(sp.sympify(e).subs(values))  # noqa: E731
    num = lambda m: np.array(sp.Matrix(m).subs(values), dtype=float)  # noqa: E731
    dh_links = [rtb.RevoluteDH(d=number(row.d), a=number(row.a), alpha=number(row.alpha), m=number(link.m),
                               r=num(link.r_c).ravel(), I=num(link.I_c), Jm=0.0, G=1.0)
                for row, link in zip(table.rows, links)]
    return rtb.DHRobot(dh_links, name="bench")


def _case(name, table, links, g0, values: dict, q, qd, with_rtb: bool) -> dict:
    import pinocchio as pin

    from helpers.robots.pinocchio_model import PinocchioBuilder

    model = RobotModel.from_dh(table, links, g0)
    p = [values[s] for s in model.params]
    builder = PinocchioBuilder(table, links, tuple(values))
    pin_model = builder.model([values[s] for s in values])
    pin_model.gravity = pin.Motion(np.array(g0, dtype=float), np.zeros(3))
    no_gravity = builder.model([values[s] for s in values])
    no_gravity.gravity = pin.Motion(np.zeros(3), np.zeros(3))
    data, data0, zero = pin_model.createData(), no_gravity.createData(), np.zeros(len(q))
    raw = sp.lambdify((model.q, model.params), model.M, modules="numpy", cse=True)
    bound, bound_c, bound_g = model.M_function(p), model.c_function(p), model.g_function(p)
    paths = {
        "M_num (compiled, checked)": lambda: model.M_num(q, p),
        "M_function (compiled, values bound)": lambda: bound(q),
        "lambdified expanded M, bare function": lambda: raw(q, p),
        "Pinocchio pin.crba": lambda: pin.crba(pin_model, data, q),
        "c_num (compiled, checked)": lambda: model.c_num(q, qd, p),
        "c_function (compiled, values bound)": lambda: bound_c(q, qd),
        "Pinocchio pin.rnea(q, qd, 0), no gravity": lambda: pin.rnea(no_gravity, data0, q, qd, zero),
        "g_num (compiled, checked)": lambda: model.g_num(q, p),
        "g_function (compiled, values bound)": lambda: bound_g(q),
        "Pinocchio pin.computeGeneralizedGravity": lambda: pin.computeGeneralizedGravity(pin_model, data, q),
    }
    if with_rtb:
        robot = robot_toolbox_model(table, links, values)
        paths["Robotics Toolbox inertia"] = lambda: robot.inertia(q)
    figures = {}
    for label, seconds in per_call_interleaved(paths).items():
        figures[f"{name}: {label}"] = (1e6 * seconds, "us/call")
    figures[f"{name}: |M - pin.crba| max"] = (float(np.abs(model.M_num(q, p) - pin.crba(pin_model, data, q)).max()), "")
    figures[f"{name}: |c - pin.rnea| max"] = (float(np.abs(model.c_num(q, qd, p) - pin.rnea(no_gravity, data0, q, qd, zero)).max()), "")
    figures[f"{name}: |g - pin gravity| max"] = (float(np.abs(model.g_num(q, p) - pin.computeGeneralizedGravity(pin_model, data, q)).max()), "")
    for what, mine, theirs in (("M", "M_num (compiled, checked)", "Pinocchio pin.crba"),
                               ("M bound", "M_function (compiled, values bound)", "Pinocchio pin.crba"),
                               ("c", "c_num (compiled, checked)", "Pinocchio pin.rnea(q, qd, 0), no gravity"),
                               ("c bound", "c_function (compiled, values bound)", "Pinocchio pin.rnea(q, qd, 0), no gravity"),
                               ("g", "g_num (compiled, checked)", "Pinocchio pin.computeGeneralizedGravity"),
                               ("g bound", "g_function (compiled, values bound)", "Pinocchio pin.computeGeneralizedGravity")):
        figures[f"{name}: {what} / Pinocchio"] = (figures[f"{name}: {mine}"][0] / figures[f"{name}: {theirs}"][0], "x")
    return figures


FIRST_CALLS = """
import json, os, sys, tempfile, time
os.environ["HELPERS_CODEGEN_CACHE"] = tempfile.mkdtemp(prefix="bench-first-")
import numpy as np, roboticstoolbox as rtb
from helpers.robots.lagrange import RobotModel
from helpers.robots.published import dh_robot
model = RobotModel.from_dh(*dh_robot(rtb.models.DH.Puma560()))
q, qd, out = np.linspace(-1, 1, 6), np.linspace(0.5, -0.5, 6), {}
for name, call in (("M_num", lambda: model.M_num(q)), ("c_num", lambda: model.c_num(q, qd)), ("g_num", lambda: model.g_num(q))):
    start = time.perf_counter(); call(); out[name] = time.perf_counter() - start
print(json.dumps(out))
"""


def first_calls() -> dict:
    """The first call of each of M_num, c_num, g_num of the Puma 560 in a fresh process, cold cache."""
    import json
    import subprocess

    out = subprocess.run([sys.executable, "-c", FIRST_CALLS], capture_output=True, text=True, check=True)
    times = json.loads(out.stdout.strip().splitlines()[-1])
    return {f"Puma 560: first call of {k} (code written and compiled)": (v, "s") for k, v in times.items()}


def run() -> dict:
    import roboticstoolbox as rtb

    from helpers.robots.published import dh_robot

    figures = {}
    g0 = (0.0, 0.0, -9.81)
    q3, qd3 = np.array([0.3, -0.7, 1.1]), np.array([0.5, -0.2, 0.9])
    figures.update(_case("3R", E.TABLE, E.links(), g0, E.cylinder_values(), q3, qd3, True))
    robot = puma_like_6r("simple")
    rng = np.random.default_rng(6)
    values6 = {s: float(rng.uniform(0.1, 1.0)) for s in robot.params}
    q6, qd6 = np.array([0.1, -0.4, 0.7, 1.0, -1.3, 0.5]), np.array([0.3, 0.2, -0.1, 0.5, 0.4, -0.6])
    figures.update(_case("6R", robot.table, robot.links, g0, values6, q6, qd6, False))
    table, links, g0_puma = dh_robot(rtb.models.DH.Puma560())
    figures.update(_case("Puma 560", table, links, tuple(float(v) for v in g0_puma), {}, q6, qd6, False))
    figures.update(first_calls())
    return figures


def main():
    for name, (value, unit) in run().items():
        print(f"{name:62s} {value:12.4g} {unit}")


if __name__ == "__main__":
    main()
