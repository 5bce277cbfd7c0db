"""Symbolic scaling, 2R to 6R: the helpers' moving frames beside sympy.physics.mechanics (Kane), same robots.

    python benchmarks/bench_mechanics.py [--timeout SECONDS]

Robots (standard DH, the same tables and link inertias for both):

* 2R: ``ex1_robots.planar_2r``;   3R: the exam's arm (``exam_3r``, cylinder links);
* 4R, 5R, 6R: the PUMA-like arm of ``ex1_robots`` (simple links) cut after joint 4, 5, 6.

For each robot and each tool: the seconds to derive M(q), its size (``count_ops``), the seconds
of the minimal parametrization of M(q) qdd (``parametrization.minimal_parametrization``; mechanics
has none, so it runs on mechanics' M, expanded first), and the seconds of the full model with
gravity: the helpers' ``RobotModel.from_dh`` (M, S, c, g) beside Kane's equations with gravity
loads (M and the forcing vector, -(c + g)). Kane's method (``KanesMethod.kanes_equations``)
forms the whole equations of motion, not M alone: a user of mechanics has no cheaper way to M.
Both M(q), and both c + g, are compared numerically at random parameters, q and qd (the max
differences are figures).
The helpers' 3R and 6R figures with more detail are in ``bench_symbolic`` (the Exercise 1 owner's).

Each derivation runs in its own subprocess with a time limit, so a runaway does not stall the run.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

import numpy as np
import sympy as sp

ROBOTS = ("2R", "3R", "4R", "5R", "6R")
TOOLS = ("helpers", "mechanics")
TIMEOUT = 90.0


def robot(name: str):
    """(table, links, params) of one robot of the series."""
    from helpers.exams.june2024 import ex1 as E
    from helpers.robots.dh import DHTable
    from helpers.robots.catalog import planar_2r, puma_like_6r

    if name == "2R":
        r = planar_2r()
        return r.table, r.links, r.params
    if name == "3R":
        return E.TABLE, E.links(), E.PARAMS
    n = int(name[0])
    r = puma_like_6r("simple")
    table = DHTable(r.table.rows[:n], r.table.q[:n])
    links = r.links[:n]
    used = set().union(*(sp.sympify(x).free_symbols for row in table.rows for x in (row.alpha, row.a, row.d)),
                       *(l.m.free_symbols | l.r_c.free_symbols | sp.Matrix(l.I_c).free_symbols for l in links))
    return table, links, tuple(p for p in r.params if p in used)


def helpers_M(table, links):
    from helpers.robots.moving_frames import inertia_from_steps, moving_frames, velocity_symbols

    qd = velocity_symbols(table.q)
    return inertia_from_steps(moving_frames(table, links, qd), links, qd)


def helpers_full(table, links, g, params):
    from helpers.robots.lagrange import RobotModel

    return RobotModel.from_dh(table, links, sp.Matrix([0, 0, -g]), tuple(params) + (g,))


def mechanics_M(table, links):
    """M(q) by Kane's method: DH frames as body-fixed Z-X rotations, CoM and inertia in frame i."""
    return mechanics_kane(table, links)[0].mass_matrix.xreplace(mechanics_kane.back)


def mechanics_full(table, links, g):
    """Kane's equations with gravity -g z_0 on every CoM: M(q) and forcing(q, u) = -(c + g)(q, qd)."""
    kane, back, u = mechanics_kane(table, links, g)
    to_qd = {ui: sp.Symbol(f"qd{i + 1}", real=True) for i, ui in enumerate(u)}
    return kane.mass_matrix.xreplace(back), kane.forcing.xreplace(back).xreplace(to_qd)


def mechanics_kane(table, links, g=None):
    """The KanesMethod object after kanes_equations, the map back to the helpers' q, and the speeds u."""
    import sympy.physics.mechanics as me

    n = table.n
    q = me.dynamicsymbols(f"q1:{n + 1}")
    u = me.dynamicsymbols(f"u1:{n + 1}")
    to_t = dict(zip(table.q, q))
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    frame, origin, bodies = N, O, []
    for i, (row, link) in enumerate(zip(table.rows, links), start=1):
        F = me.ReferenceFrame(f"F{i}")
        F.orient_body_fixed(frame, (row.theta.xreplace(to_t), row.alpha, 0), "ZXZ")  # Rot_z(theta) Rot_x(alpha)
        O_i = origin.locatenew(f"O{i}", row.d * frame.z + row.a * F.x)
        O_i.v2pt_theory(origin, N, F)
        r = link.r_c
        C = O_i.locatenew(f"C{i}", r[0] * F.x + r[1] * F.y + r[2] * F.z)
        C.v2pt_theory(O_i, N, F)
        I = sp.Matrix(link.I_c)
        dyadic = me.inertia(F, I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[1, 2], I[0, 2])
        bodies.append(me.RigidBody(f"B{i}", C, F, link.m, (dyadic, C)))
        frame, origin = F, O_i
    kane = me.KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=[qi.diff() - ui for qi, ui in zip(q, u)])
    loads = [] if g is None else [(b.masscenter, -b.mass * g * N.z) for b in bodies]
    kane.kanes_equations(bodies, loads)
    back = {qi: s for qi, s in zip(q, table.q)}
    mechanics_kane.back = back
    return kane, back, u


def one(robot_name: str, tool: str) -> dict:
    """Figures of one robot and one tool (run in a subprocess)."""
    from helpers.robots.parametrization import minimal_parametrization

    table, links, params = robot(robot_name)
    start = time.perf_counter()
    M = helpers_M(table, links) if tool == "helpers" else mechanics_M(table, links)
    t_M = time.perf_counter() - start
    ops = int(sum(sp.count_ops(x) for x in M))
    start = time.perf_counter()
    par = minimal_parametrization(M.applyfunc(sp.expand), table.q, params)
    t_par = time.perf_counter() - start
    g = sp.Symbol("g0", positive=True)
    start = time.perf_counter()
    if tool == "helpers":
        model = helpers_full(table, links, g, params)
        t_full = time.perf_counter() - start
        cg = lambda qv, qdv, p: model.c_num(qv, qdv, p) + model.g_num(qv, p)  # noqa: E731
    else:
        _, forcing = mechanics_full(table, links, g)
        t_full = time.perf_counter() - start
        qd = sp.symbols(f"qd1:{table.n + 1}", real=True)
        f_forcing = sp.lambdify((table.q, qd, tuple(params) + (g,)), forcing, modules="numpy", cse=True)
        cg = lambda qv, qdv, p: -np.asarray(f_forcing(qv, qdv, p), dtype=float).reshape(-1)  # noqa: E731
    rng = np.random.default_rng(1)
    f = sp.lambdify((table.q, params), M, modules="numpy", cse=True)
    samples = [(rng.uniform(-np.pi, np.pi, table.n), rng.uniform(0.2, 1.5, len(params))) for _ in range(3)]
    qds = [rng.normal(size=table.n) for _ in samples]
    return {"M_s": t_M, "ops": ops, "par_s": t_par, "coefficients": par.n_coefficients, "full_s": t_full,
            "M_samples": [np.asarray(f(qv, p), dtype=float).tolist() for qv, p in samples],
            "cg_samples": [np.asarray(cg(qv, qdv, list(p) + [9.81]), dtype=float).tolist()
                           for (qv, p), qdv in zip(samples, qds)]}


def _subprocess(robot_name, tool, timeout):
    cmd = [sys.executable, __file__, "--one", robot_name, tool]
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    if out.returncode != 0:
        raise RuntimeError(f"{robot_name} {tool} failed:\n{out.stderr[-2000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def run(timeout: float = TIMEOUT) -> dict:
    figures = {}
    for name in ROBOTS:
        results = {tool: _subprocess(name, tool, timeout) for tool in TOOLS}
        for tool, r in results.items():
            label = f"{name} {tool}"
            if r is None:
                figures[f"{label}: derive M(q) + parametrization (timed out)"] = (timeout, "s (limit)")
                continue
            figures[f"{label}: derive M(q)"] = (r["M_s"], "s")
            figures[f"{label}: operations in M(q)"] = (r["ops"], "ops")
            figures[f"{label}: minimal parametrization"] = (r["par_s"], "s")
            figures[f"{label}: M(q) + parametrization"] = (r["M_s"] + r["par_s"], "s")
            figures[f"{label}: minimal coefficients"] = (r["coefficients"], "coefficients")
            figures[f"{label}: full model with gravity"] = (r["full_s"], "s")
        if all(results.values()):
            a, b = (np.array(results[t]["M_samples"]) for t in TOOLS)
            figures[f"{name}: max |M_helpers - M_mechanics| (3 random samples)"] = (float(np.abs(a - b).max()), "")
            a, b = (np.array(results[t]["cg_samples"]) for t in TOOLS)
            figures[f"{name}: max |(c + g)_helpers - (c + g)_mechanics| (3 random samples)"] = (float(np.abs(a - b).max()), "")
    return figures


def summary(figures: dict) -> str:
    head = (f"{'robot':6s} {'tool':10s} {'M(q) s':>9s} {'ops':>8s} {'param. s':>9s} {'total s':>9s} {'coeffs':>7s}"
            f" {'full s':>8s}")
    lines = [head]
    for name in ROBOTS:
        for tool in TOOLS:
            label = f"{name} {tool}"
            if f"{label}: derive M(q)" not in figures:
                lines.append(f"{name:6s} {tool:10s} {'timed out':>9s}")
                continue
            g = lambda k: figures[f"{label}: {k}"][0]  # noqa: E731
            lines.append(f"{name:6s} {tool:10s} {g('derive M(q)'):9.2f} {g('operations in M(q)'):8d} "
                         f"{g('minimal parametrization'):9.2f} {g('M(q) + parametrization'):9.2f} "
                         f"{g('minimal coefficients'):7d} {g('full model with gravity'):8.2f}")
        key = f"{name}: max |M_helpers - M_mechanics| (3 random samples)"
        if key in figures:
            cg = figures[f"{name}: max |(c + g)_helpers - (c + g)_mechanics| (3 random samples)"][0]
            lines.append(f"{'':6s} agreement: max |difference| = {figures[key][0]:.1e} (M), {cg:.1e} (c + g)")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timeout", type=float, default=TIMEOUT)
    parser.add_argument("--one", nargs=2, metavar=("ROBOT", "TOOL"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.one:
        print(json.dumps(one(*args.one)))
        return
    print(summary(run(args.timeout)))


if __name__ == "__main__":
    main()
