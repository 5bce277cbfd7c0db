"""Small timing tools shared by the benchmarks (wall clock, ``time.perf_counter``)."""
from __future__ import annotations

import os
import time
import timeit

import numpy as np


def per_call(f, target_seconds: float = 0.2, repeats: int = 7) -> float:
    """Seconds per call of f(): the median over ``repeats`` runs of a loop calibrated to ~target_seconds.

    The median (not the minimum) because the machine is shared: it is what a user would see.
    """
    timer = timeit.Timer(f)
    number, _ = timer.autorange()  # calls taking >= 0.2 s
    number = max(1, int(number * target_seconds / 0.2))
    return float(np.median([t / number for t in timer.repeat(repeat=repeats, number=number)]))


def per_call_interleaved(functions: dict, target_seconds: float = 0.05, repeats: int = 9) -> dict:
    """{name: seconds per call}: the functions timed in turns (round robin), the median of the repeats each.

    Taking turns exposes every path to the same load of a shared machine, so their ratios hold.
    """
    timers = {name: timeit.Timer(f) for name, f in functions.items()}
    numbers = {name: max(1, int(t.autorange()[0] * target_seconds / 0.2)) for name, t in timers.items()}
    samples = {name: [] for name in functions}
    for _ in range(repeats):
        for name, t in timers.items():
            samples[name].append(t.timeit(numbers[name]) / numbers[name])
    return {name: float(np.median(s)) for name, s in samples.items()}


def timed(f, *args, **kwargs):
    """(f(*args, **kwargs), seconds)."""
    start = time.perf_counter()
    out = f(*args, **kwargs)
    return out, time.perf_counter() - start


def percentiles_ms(samples_s) -> tuple[float, float]:
    """(median, p95) in milliseconds."""
    a = 1e3 * np.asarray(samples_s, dtype=float)
    return float(np.median(a)), float(np.percentile(a, 95))


def machine() -> dict:
    """The context of a run: cores and load average at its start."""
    load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    return {"cpu_count": os.cpu_count(), "load_average_1min": round(load[0], 2)}
