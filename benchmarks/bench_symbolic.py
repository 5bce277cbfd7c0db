"""Time to derive M(q), its minimal parametrization and the full model, for the exam's 3R and a 6R.

    python benchmarks/bench_symbolic.py

``run()`` returns the figures as a dict {name: (value, unit)} for ``benchmarks/run.py``.
Strategy: no trigsimp anywhere. M(q) is assembled link by link from the Jacobians of the
recursion's velocities, on exact polynomials (``moving_frames.inertia_matrix``, ``dh_ring``); the
parametrization reads each entry into a sparse polynomial ring and reduces it modulo
s_i^2 + c_i^2 - 1 (``parametrization``); the full model M, S, c, g is ``RobotModel.from_dh``
(Christoffel symbols from dM/dq on the polynomials, g from the gradient of U). A per-entry
trigsimp of the 6R M(q) runs for minutes instead.

Robots: the exam 3R; the PUMA-like 6R with simple and generic links, all symbolic; the generic 6R
with Corke's lengths as exact rationals (``PUMA560_LENGTHS``); and for the full model also a 6R
whose every parameter is a number.
"""
from __future__ import annotations

import time

import sympy as sp

from helpers.exams.june2024 import ex1 as E
from helpers.ui.latex import pretty_matrix
from helpers.robots.catalog import PUMA560_LENGTHS, puma_like_6r
from helpers.robots.lagrange import RobotModel, potential_energy_dh
from helpers.robots.moving_frames import inertia_matrix, kinetic_energy, moving_frames, velocity_symbols
from helpers.robots.parametrization import minimal_parametrization, rank_certificate

G0 = sp.Matrix([0, 0, -sp.Symbol("g0", positive=True)])


def _time(f):
    start = time.perf_counter()
    out = f()
    return out, time.perf_counter() - start


def _timed(f):
    """(result, wall seconds, CPU seconds): on a shared machine the CPU time does not depend on the load."""
    start, cpu = time.perf_counter(), time.process_time()
    out = f()
    return out, time.perf_counter() - start, time.process_time() - cpu


def _robot(name, table, links, params, printed_form=False):
    M, t_M, c_M = _timed(lambda: inertia_matrix(table, links))
    par, t_par, c_par = _timed(lambda: minimal_parametrization(M, table.q, params))
    _, t_full, c_full = _timed(lambda: RobotModel.from_dh(table, links, G0))
    cert, t_cert = _time(lambda: rank_certificate(par))
    ops = sum(sp.count_ops(x) for x in M)
    extra = {}
    if printed_form:  # the 3R's M(q) simplified to the short form the notebook shows (c_2^2, c_23, ...)
        _, t_pretty = _time(lambda: pretty_matrix(M))
        extra = {
            f"{name}: simplify M(q) to the printed form": (t_pretty, "s"),
            f"{name}: M(q) + parametrization + printed form": (t_M + t_par + t_pretty, "s"),
        }
    return extra | {
        f"{name}: derive M(q)": (t_M, "s"),
        f"{name}: minimal parametrization": (t_par, "s"),
        f"{name}: M(q) + minimal parametrization": (t_M + t_par, "s"),
        f"{name}: full model M, S, c, g (from_dh)": (t_full, "s"),
        f"{name}: M(q) + minimal parametrization, CPU": (c_M + c_par, "s CPU"),
        f"{name}: full model M, S, c, g (from_dh), CPU": (c_full, "s CPU"),
        f"{name}: rank certificate (lambdify + SVD)": (t_cert, "s"),
        f"{name}: rank certificate margin (smallest / largest sv, unit columns)": (cert["margin"], ""),
        f"{name}: operations in M(q)": (ops, "ops"),
        f"{name}: minimal coefficients": (par.n_coefficients, "coefficients"),
        f"{name}: rank of sampled Y": (cert["rank"], ""),
    }


def run() -> dict:
    """{figure name: (value, unit)} for the 3R of the exam and the PUMA-like 6R (simple and generic links)."""
    figures = _robot("exam 3R", E.TABLE, E.links(), E.PARAMS, printed_form=True)
    for kind in ("simple", "generic"):
        robot = puma_like_6r(kind)
        figures.update(_robot(f"6R {kind} links", robot.table, robot.links, robot.params))
    robot = puma_like_6r("generic", PUMA560_LENGTHS)
    figures.update(_robot("6R generic links, numeric lengths", robot.table, robot.links, robot.params))
    # every parameter a number: masses, CoM and diagonal inertias 0.2-0.8, products of inertia 0.01 (a physical tensor)
    off_diagonal = lambda p: p.name[-2:] in ("xy", "xz", "yz")  # noqa: E731
    numbers = {p: sp.Rational(1, 100) if off_diagonal(p) else sp.Rational(k % 7 + 2, 10) for k, p in enumerate(robot.params)}
    links = [type(L)(L.m.subs(numbers), L.r_c.subs(numbers), L.I_c.subs(numbers)) for L in robot.links]
    _, t_full, c_full = _timed(lambda: RobotModel.from_dh(robot.table, links, sp.Matrix([0, 0, -sp.Rational(981, 100)])))
    figures["6R all parameters numeric: full model M, S, c, g (from_dh)"] = (t_full, "s")
    figures["6R all parameters numeric: full model M, S, c, g (from_dh), CPU"] = (c_full, "s CPU")
    # last: its 60,000 expanded terms of S and c would slow the garbage collector for the others
    robot = puma_like_6r("generic")
    qd = velocity_symbols(robot.table.q)
    T = kinetic_energy(moving_frames(robot.table, robot.links, qd))
    U = potential_energy_dh(robot.table, robot.links, G0)
    _, t_energies, c_energies = _timed(lambda: RobotModel.from_energies(T, U, robot.table.q, qd, robot.params))
    figures["6R generic links: full model by from_energies(T, U), every term expanded"] = (t_energies, "s")
    figures["6R generic links: full model by from_energies(T, U), every term expanded, CPU"] = (c_energies, "s CPU")
    return figures


def main():
    for name, (value, unit) in run().items():
        text = f"{value:.2f}" if isinstance(value, float) else f"{value}"
        print(f"{name:50s} {text:>10s} {unit}")


if __name__ == "__main__":
    main()
