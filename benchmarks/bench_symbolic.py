"""Time to derive M(q) by moving frames and its minimal parametrization, for the exam's 3R and a 6R.

    python benchmarks/bench_symbolic.py

``run()`` returns the figures as a dict {name: (value, unit)} for ``benchmarks/run.py``.
Strategy: no trigsimp anywhere. M(q) is assembled link by link from the Jacobians of the
recursion's velocities (``moving_frames.inertia_from_steps``); the parametrization reduces each
entry modulo s_i^2 + c_i^2 - 1 in a sparse polynomial ring (``parametrization``). A per-entry
trigsimp of the 6R M(q) runs for minutes instead.
"""
from __future__ import annotations

import time

import sympy as sp

from helpers.exams.june2024 import ex1 as E
from helpers.ui.latex import pretty_matrix
from helpers.robots.catalog import puma_like_6r
from helpers.robots.moving_frames import inertia_from_steps, moving_frames, velocity_symbols
from helpers.robots.parametrization import minimal_parametrization, rank_certificate


def _time(f):
    start = time.perf_counter()
    out = f()
    return out, time.perf_counter() - start


def _robot(name, table, links, params, printed_form=False):
    qd = velocity_symbols(table.q)
    M, t_M = _time(lambda: inertia_from_steps(moving_frames(table, links, qd), links, qd))
    par, t_par = _time(lambda: minimal_parametrization(M, table.q, params))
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
        f"{name}: rank certificate (lambdify + SVD)": (t_cert, "s"),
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
    return figures


def main():
    for name, (value, unit) in run().items():
        text = f"{value:.2f}" if isinstance(value, float) else f"{value}"
        print(f"{name:50s} {text:>10s} {unit}")


if __name__ == "__main__":
    main()
