"""The 50-seed fixture shared by the family tests: every variant generated once, with its timing printed."""
import time

import numpy as np

from helpers.practice.variant import generate


def generate_timed(name: str, seeds) -> dict:
    """{seed: generate(name, seed)} for every seed, printing the total, slowest and median times."""
    out, times = {}, {}
    for seed in seeds:
        start = time.perf_counter()
        out[seed] = generate(name, seed)
        times[seed] = time.perf_counter() - start
    print(f"\n{name}: {len(out)} variants in {sum(times.values()):.1f} s, slowest {max(times.values()):.2f} s, "
          f"median {np.median(list(times.values())):.2f} s")
    return out
