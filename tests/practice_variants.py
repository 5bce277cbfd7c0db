"""The 50-seed fixture shared by the family tests: every variant generated once, with its timing printed."""
import time

import numpy as np

from helpers.exercises import generate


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


def _typed_as(x: float, decimals: int) -> tuple[float, float]:
    """``x`` typed with ``decimals`` decimals: its value and the unit of its last digit."""
    return round(x, decimals), 10.0 ** -decimals


def _decimals(x: float) -> int:
    text = repr(float(x))
    return 0 if "e" in text or "." not in text else len(text.split(".")[1])


def cannot_be_told_apart(wrong, right, rtol: float, atol: float) -> bool:
    """Why a declared mistake may be missing from a variant: its value is within the answer's tolerance
    of the right one, or, typed in full or to 3 significant digits (of the largest entry), it is the right
    value rounded to that last digit within one unit, as the checker's digit rule accepts. Written here
    from the rule's statement (helpers.grading.check's docstring), not from the checker's code."""
    wrong, right = np.atleast_1d(np.asarray(wrong, dtype=float)), np.atleast_1d(np.asarray(right, dtype=float))
    if np.all(np.abs(wrong - right) <= atol + rtol * np.abs(right)):
        return True
    scale = float(np.max(np.abs(wrong)))
    three = max(1, 2 - int(np.floor(np.log10(scale)))) if scale > 0 else 2
    for decimals in ([_decimals(x) for x in wrong], [three] * wrong.size):
        if all(abs(t - round(v / u) * u) <= u * (1 + 1e-9)
               for (t, u), v in ((_typed_as(x, d), v) for x, d, v in zip(wrong, decimals, right))):
            return True
    return False
