"""Slider latency: for every control of every panel, new value -> compute -> draw (+ PNG) -> readout.

    python benchmarks/bench_sliders.py [--updates N]

Each panel is built as its notebook builds it and shown once (``panel.widget()``: the lazy
lambdify happens there, as in class). Then, for each control, N >= 50 new values are set through
the widget (``control.value = v``, which fires ``Panel.update`` as a moved slider does); the phases
are timed by wrapping the panel's ``compute``, ``draw`` + ``render_png`` and ``readout``, the total
around the assignment. Float sliders walk their step grid like a drag (neighbouring values, bouncing at the
ends; a panel that caches its results, as Exercise 4's does per fault, gets cache hits when a value
comes back), dropdowns and checkboxes cycle. Each control's ``continuous_update`` is recorded too: ``run.py``
checks it against the rule of ``helpers.ui.panel.LIVE_UPDATE_MS`` (follow the drag iff p95 < 30 ms). A compute that raises ``ValueError`` (shown as a message) counts as an update without a draw.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import percentiles_ms, timed  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
UPDATES = 50


def _build(module: str, builder: str = "build_panel"):
    """A factory that imports helpers.panels.<module> when called and builds its panel."""
    def factory():
        import importlib
        return getattr(importlib.import_module(f"helpers.panels.{module}"), builder)()
    return factory


def panels():
    """(name, factory) for every slider panel of the book, as the notebooks build them."""
    from helpers.exams.june2024.ex2 import exam_task
    from helpers.panels.ex2_pointing import nominal_panel, second_case_panel

    task = {}

    def ex2(builder):
        return lambda: builder(task.setdefault("t", exam_task()))

    return [
        ("Ex1 3R M(q)", _build("ex1_moving_frames")),
        ("Ex2 nominal", ex2(nominal_panel)),
        ("Ex2 second case", ex2(second_case_panel)),
        ("Ex3 motor PD", _build("ex3_elastic_pd")),
        ("Ex4 fault residual", _build("ex4_fault_residual")),
        ("Ex5 Newton-Euler", _build("ex5_newton_euler")),
        ("Ex6 time scaling", _build("ex6_time_scaling")),
        ("Ex7 task priority", _build("ex7_task_priority")),
        ("Ex8 impedance contact", _build("ex8_impedance")),
        ("Ex9 computed torque", _build("ex9_computed_torque")),
        ("Ex10 adaptive", _build("ex10_adaptive")),
        ("Ex11 gravity learning", _build("ex11_gravity_learning")),
        ("Ex12 calibration", _build("ex12_calibration")),
        ("Ex13 identification", _build("ex13_identification")),
        ("Ex14 hybrid force/velocity", _build("ex14_hybrid")),
        ("Ex15 visual servoing", _build("ex15_visual_servoing")),
    ]


def new_values(control, n: int) -> list:
    """n successive new values for a control (each differs from the previous one)."""
    if hasattr(control, "options") and control.options:
        options = [o[1] if isinstance(o, tuple) else o for o in control.options]
        start = options.index(control.value) if control.value in options else 0
        return [options[(start + 1 + k) % len(options)] for k in range(n)]
    if isinstance(control.value, bool):
        return [bool((k + (not control.value)) % 2) for k in range(n)]
    lo, hi, step = float(control.min), float(control.max), float(control.step or (control.max - control.min) / n)
    grid = lo + step * np.arange(int(round((hi - lo) / step)) + 1)
    # a drag: neighbouring grid values, evenly spaced so that n moves cross the range, bouncing at the ends
    stride = max(1, (len(grid) - 1) // n)
    i, direction, values = int(np.abs(grid - control.value).argmin()), 1, []
    while len(values) < n:
        if not 0 <= i + direction * stride < len(grid):
            direction = -direction
        i += direction * stride
        values.append(float(grid[i]))
    return values


class _Timer:
    """Wraps a panel's phases, recording the seconds of the last call of each."""

    def __init__(self, panel):
        self.last = {}
        for phase in ("compute", "draw", "render_png", "readout"):
            setattr(panel, phase, self._wrap(phase, getattr(panel, phase)))

    def _wrap(self, phase, f):
        if f is None:
            return None

        def timed_phase(*args, **kwargs):
            start = time.perf_counter()
            try:
                return f(*args, **kwargs)
            finally:
                self.last[phase] = time.perf_counter() - start

        return timed_phase


def bench_panel(name, factory, updates: int) -> dict:
    (panel, t_build) = timed(factory)
    _, t_first = timed(panel.widget)
    timer = _Timer(panel)
    figures = {f"{name}: build + first draw": (t_build + t_first, "s")}
    for control_name, control in panel.controls.items():
        samples = {"compute": [], "draw": [], "total": []}
        errors = 0
        original = control.value
        for v in new_values(control, updates):
            timer.last.clear()
            start = time.perf_counter()
            control.value = v  # observe -> Panel.update -> compute, draw, render_png, readout
            samples["total"].append(time.perf_counter() - start)
            samples["compute"].append(timer.last.get("compute", 0.0))
            samples["draw"].append(timer.last.get("draw", 0.0) + timer.last.get("render_png", 0.0))
            errors += panel.error is not None
        control.value = original
        label = f"{name} / {control_name}"
        for phase, values in samples.items():
            median, p95 = percentiles_ms(values)
            figures[f"{label}: {phase} median"] = (median, "ms")
            figures[f"{label}: {phase} p95"] = (p95, "ms")
        figures[f"{label}: updates"] = (len(samples["total"]), "updates")
        follows = control.continuous_update if control.has_trait("continuous_update") else panel.continuous_update
        figures[f"{label}: continuous update"] = (float(follows), "declared")
        figures[f"{label}: updates shown as an error message"] = (errors, "updates")
    return figures


def run(updates: int = UPDATES, only: str = "") -> dict:
    """Every panel, or those whose name starts with one of the comma-separated prefixes of only."""
    figures = {}
    prefixes = tuple(p.strip() + " " for p in only.split(",") if p.strip())
    for name, factory in panels():
        if prefixes and not name.startswith(prefixes):
            continue
        try:
            figures.update(bench_panel(name, factory, updates))
        except Exception as exc:  # a panel that cannot be built is reported, not fatal
            figures[f"{name}: FAILED ({type(exc).__name__}: {exc})"] = (float("nan"), "")
    return figures


def controls_of(figures: dict) -> list[str]:
    return [k[: -len(": total p95")] for k in figures if k.endswith(": total p95")]


def summary(figures: dict) -> str:
    """One line per control: compute, draw and total (median / p95, ms)."""
    lines = [f"{'panel / control':42s} {'compute ms':>15s} {'draw+png ms':>15s} {'total ms':>15s}  (median / p95)"]
    for label in controls_of(figures):
        cells = [f"{figures[f'{label}: {p} median'][0]:6.2f} / {figures[f'{label}: {p} p95'][0]:6.2f}"
                 for p in ("compute", "draw", "total")]
        lines.append(f"{label:42s} " + " ".join(f"{c:>15s}" for c in cells))
    lines += [f"{k:42s} {v:.2f} {u}" for k, (v, u) in figures.items() if "first draw" in k or "FAILED" in k]
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--updates", type=int, default=UPDATES)
    parser.add_argument("--panels", default="", help="only these panels, e.g. Ex10,Ex13")
    args = parser.parse_args(argv)
    print(summary(run(args.updates, args.panels)))


if __name__ == "__main__":
    main()
