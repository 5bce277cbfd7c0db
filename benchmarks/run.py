"""``make bench``: every benchmark in one run; a table on stdout and every figure in ``_build/bench.json``.

    python benchmarks/run.py [--only notebooks,sliders,symbolic,mechanics,numeric,generate] [--updates N]

Sections (one module each, ``run()`` -> {figure: (value, unit)}):

    notebooks  bench_notebooks   each notebook in a fresh kernel, and the total
    sliders    bench_sliders     per control: compute, draw (+ PNG) and total, median and p95
    symbolic   bench_symbolic    the helpers' M(q) + minimal parametrization and full model, exam 3R and 6R
    mechanics  bench_mechanics   2R..6R, helpers beside sympy.physics.mechanics (Kane)
    numeric    bench_numeric     us per M(q) call: lambdified, generated C, Pinocchio CRBA, Robotics Toolbox
    generate   bench_generate    one whole generated exam (generate, solve, verify; pages; PDFs), one variant per family
    classset   bench_classset    issue 19: a class set of 30 exams without and with PDFs (exams --seeds), a Moodle bank

The targets of issues 8, 12, 14 and 19 are checked at the end (met / missed, by how much). A module whose
``available()`` gives a reason is skipped with it.
"""
from __future__ import annotations

import argparse
import importlib
import json
import math
import os
import platform
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
os.environ.setdefault("MPLBACKEND", "Agg")

from timing import machine  # noqa: E402

SECTIONS = {
    "notebooks": "bench_notebooks",
    "sliders": "bench_sliders",
    "symbolic": "bench_symbolic",
    "mechanics": "bench_mechanics",
    "numeric": "bench_numeric",
    "generate": "bench_generate",
    "classset": "bench_classset",
    "lab": "bench_lab",
}


#: Sections run in a process of their own: sympy's global cache would otherwise remember the
#: derivations that the notebooks' panels made earlier in this process (the 3R would take 0.01 s).
FRESH_PROCESS = ("symbolic", "generate", "classset")


def _in_fresh_process(section: str) -> dict:
    import subprocess

    out = subprocess.run([sys.executable, __file__, "--child", section], capture_output=True, text=True, check=True)
    return {k: tuple(v) for k, v in json.loads(out.stdout.strip().splitlines()[-1]).items()}


def _value(figures, key):
    return figures.get(key, (math.nan, ""))[0]


def targets(results: dict) -> list[dict]:
    """The issue's targets against the figures: (target, measured, limit, unit, met)."""
    rows = []

    def add(target, measured, limit, unit):
        met = bool(measured < limit) if not math.isnan(measured) else False
        rows.append({"target": target, "measured": measured, "limit": limit, "unit": unit, "met": met,
                     "ratio": measured / limit if limit and not math.isnan(measured) else math.nan})

    if "notebooks" in results:
        add("all notebooks execute, total", _value(results["notebooks"], "total"), 60.0, "s")
    if "sliders" in results:
        s = results["sliders"]
        from helpers.ui.panel import LIVE_UPDATE_MS

        for label in [k[: -len(": total p95")] for k in s if k.endswith(": total p95")]:
            p95 = s[f"{label}: total p95"][0]
            add(f"slider {label}: total p95", p95, LIVE_UPDATE_MS, "ms")
            add(f"slider {label}: compute p95", s[f"{label}: compute p95"][0], 1.0, "ms")
            # the panel's declaration against its measurement: continuous_update iff p95 < LIVE_UPDATE_MS
            follows = bool(_value(s, f"{label}: continuous update"))
            add(f"slider {label}: continuous_update {follows} as its p95 says", float(follows != (p95 < LIVE_UPDATE_MS)), 0.5,
                "wrong")
    if "symbolic" in results:
        s = results["symbolic"]
        add("exam 3R: M(q) + minimal parametrization, simplified to the printed form",
            _value(s, "exam 3R: M(q) + parametrization + printed form"), 2.0, "s")
        for kind in ("simple", "generic"):
            add(f"6R {kind} links: M(q) + minimal parametrization",
                _value(s, f"6R {kind} links: derive M(q)") + _value(s, f"6R {kind} links: minimal parametrization"),
                10.0, "s")
        # issue 14: well ahead of SymPyBotics
        add("issue 14: exam 3R, M(q) + minimal parametrization", _value(s, "exam 3R: M(q) + minimal parametrization"),
            0.1, "s")
        for robot in ("6R generic links", "6R generic links, numeric lengths"):
            add(f"issue 14: {robot}: M(q) + minimal parametrization",
                _value(s, f"{robot}: M(q) + minimal parametrization"), 2.0, "s")
            add(f"issue 14: {robot}: full model M, S, c, g", _value(s, f"{robot}: full model M, S, c, g (from_dh)"),
                2.0, "s")
        add("issue 14: 6R all parameters numeric: full model M, S, c, g",
            _value(s, "6R all parameters numeric: full model M, S, c, g (from_dh)"), 2.0, "s")
    if "numeric" in results:
        n = results["numeric"]
        for robot, limit in (("3R", 1.5), ("6R", 2.0), ("Puma 560", 2.0)):  # issue 20: the 3R within 1.5x
            for what, label, theirs in (("M(q) by M_num", "M_num (compiled, checked)", "Pinocchio pin.crba"),
                                        ("M(q) by M_function", "M_function (compiled, values bound)", "Pinocchio pin.crba"),
                                        ("c(q, qd) by c_num", "c_num (compiled, checked)", "Pinocchio pin.rnea(q, qd, 0), no gravity"),
                                        ("c(q, qd) by c_function", "c_function (compiled, values bound)", "Pinocchio pin.rnea(q, qd, 0), no gravity"),
                                        ("g(q) by g_num", "g_num (compiled, checked)", "Pinocchio pin.computeGeneralizedGravity"),
                                        ("g(q) by g_function", "g_function (compiled, values bound)", "Pinocchio pin.computeGeneralizedGravity")):
                add(f"issue 20: {robot}: {what}, within {limit}x of {theirs}", _value(n, f"{robot}: {label}"),
                    limit * _value(n, f"{robot}: {theirs}"), "us")
        for name in ("M_num", "c_num", "g_num"):
            add(f"issue 20: Puma 560: first call of {name}, fresh process, cold cache",
                _value(n, f"Puma 560: first call of {name} (code written and compiled)"), 0.5, "s")
    if "generate" in results:
        g = results["generate"]
        for name in [k for k in g if k.endswith("generate, solve and verify (4 exercises)")]:
            add(f"one whole {name}", _value(g, name), 10.0, "s")
        for name in [k for k in g if k.endswith("median of 5")]:
            add(name, _value(g, name), 2.0, "s")
    if "lab" in results:                           # issue 20, part 3
        add("issue 20: JupyterLab keydown to the panel's first painted change, p95",
            _value(results["lab"], "JupyterLab keydown to painted change: p95"), 50.0, "ms")
        # Beyond the target (the first visible change): the new picture too, held to the same 50 ms.
        add("JupyterLab keydown to the panel's new picture and readout painted, p95 (beyond issue 20)",
            _value(results["lab"], "JupyterLab keydown to new picture painted: p95"), 50.0, "ms")
    if "classset" in results:                      # issue 19, on the 2-core machine
        c = results["classset"]
        add("issue 19: class set of 30 exams, no PDFs", _value(c, "class set of 30 exams, no PDFs"), 60.0, "s")
        add("issue 19: class set of 30 exams, with PDFs", _value(c, "class set of 30 exams, with PDFs"), 300.0, "s")
    return rows


def _generic(figures: dict) -> str:
    def text(v):
        return f"{v:.4g}" if isinstance(v, float) else str(v)
    return "\n".join(f"{name:66s} {text(value):>12s} {unit}" for name, (value, unit) in figures.items())


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default=",".join(SECTIONS), help="comma-separated sections")
    parser.add_argument("--updates", type=int, default=50, help="slider updates per control (>= 50 for the issue)")
    parser.add_argument("--out", default=str(ROOT / "_build" / "bench.json"))
    parser.add_argument("--child", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        print(json.dumps(importlib.import_module(SECTIONS[args.child]).run()))
        return
    chosen = [s.strip() for s in args.only.split(",") if s.strip()]
    unknown = set(chosen) - set(SECTIONS)
    if unknown:
        parser.error(f"unknown sections {sorted(unknown)}; choose from {list(SECTIONS)}")

    context = {**machine(), "python": platform.python_version(), "started": time.strftime("%Y-%m-%d %H:%M:%S")}
    print(f"bench: {context}", flush=True)
    results, seconds, summaries = {}, {}, {}
    for section in chosen:
        print(f"\n== {section} ({SECTIONS[section]}) ...", flush=True)
        start = time.perf_counter()
        try:
            module = importlib.import_module(SECTIONS[section])
        except ImportError as exc:
            print(f"   skipped: {exc}")
            continue
        if hasattr(module, "available") and (reason := module.available()):
            print(f"   skipped: {reason}")
            continue
        if section in FRESH_PROCESS:
            figures = _in_fresh_process(section)
        else:
            figures = module.run(args.updates) if section == "sliders" else module.run()
        seconds[section] = time.perf_counter() - start
        results[section] = figures
        summaries[section] = module.summary(figures) if hasattr(module, "summary") else _generic(figures)
        print(summaries[section])
        print(f"   ({section}: {seconds[section]:.0f} s)", flush=True)

    rows = targets(results)
    print("\n== targets")
    for r in rows:
        verdict = "met   " if r["met"] else f"MISSED ({r['ratio']:.1f}x the limit)"
        print(f"{r['target']:72s} {r['measured']:10.3g} {r['unit']:3s} < {r['limit']:8.3g}  {verdict}")
    print(f"\n{sum(r['met'] for r in rows)} of {len(rows)} targets met; run took {sum(seconds.values()):.0f} s")

    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    payload = {
        "machine": context,
        "section_seconds": seconds,
        "figures": {s: [{"name": k, "value": v, "unit": u} for k, (v, u) in f.items()] for s, f in results.items()},
        "targets": rows,
    }
    out.write_text(json.dumps(payload, indent=1, default=float))
    print(f"figures written to {out}")


if __name__ == "__main__":
    main()
