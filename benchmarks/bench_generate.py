"""Time to generate, solve and verify a whole exam (issue 12: under 10 s) and one variant of each family.

    python benchmarks/bench_generate.py [--seed 2025] [--no-pdf] [--fake]

``run()`` returns {name: (value, unit)} for ``benchmarks/run.py``, which runs it in a fresh process
(sympy's cache would otherwise remember other sections' derivations). In that process: the four
family modules are imported first (timed on its own), then the exam of ``SEED`` is generated
(``helpers.publish.exam.make_exam``: draw, solve, verify, for ex1..ex4 with their derived seeds),
then its pages, figures and answers.json are written, and its PDFs printed
(Chromium's start included; by default when Chromium and the vendored MathJax are there). Then each family alone, seed ``VARIANT_SEED``, with sympy's cache
cleared before each; and each family beyond the exam's four (issue 17) five times, every cache cleared before
each run, its median. ``--fake`` runs it all on the test's fake family (to try the benchmark itself).
"""
from __future__ import annotations

import argparse
import importlib
import importlib.util
import statistics
import sys
import tempfile
import time
from pathlib import Path

from sympy.core.cache import clear_cache

from helpers.publish import exam as E
from helpers import exercises as families
from helpers.exercises import generate

SEED = 2025
VARIANT_SEED = 7


def available() -> str | None:
    """Why this section cannot run (the families are not in this checkout), or None."""
    missing = [m for m in families.MODULES.values() if m not in sys.modules and importlib.util.find_spec(m) is None]
    return f"family modules missing: {', '.join(missing)}" if missing else None


def _time(f):
    start = time.perf_counter()
    out = f()
    return out, time.perf_counter() - start


def _can_print() -> bool:
    from helpers.publish.pdf import CHROMIUM

    return Path(CHROMIUM).exists() and (E.MATHJAX_DIR / "tex-mml-chtml.js").is_file()


def run(seed: int = SEED, pdf: bool | None = None) -> dict:
    """The figures; ``pdf`` (default: when Chromium and the vendored MathJax are there) times the PDFs too."""
    pdf = _can_print() if pdf is None else pdf
    figures = {}
    _, t = _time(lambda: [importlib.import_module(families.MODULES[k]) for k in E.EXAM_FAMILIES])
    figures["import the four families"] = (t, "s")
    exam, t = _time(lambda: E.make_exam(seed))
    figures[f"exam seed {seed}: generate, solve and verify (4 exercises)"] = (t, "s")
    with tempfile.TemporaryDirectory() as out:
        _, t = _time(lambda: E.write(exam, out, pdf=False))
        figures[f"exam seed {seed}: write pages, figures, answers.json"] = (t, "s")
        if pdf:
            from helpers.publish.pdf import print_pdfs

            _, t = _time(lambda: print_pdfs([Path(out) / "statement.html", Path(out) / "solution.html"]))
            figures[f"exam seed {seed}: print both PDFs (Chromium start included)"] = (t, "s")
    for key in E.EXAM_FAMILIES:
        clear_cache()
        _, t = _time(lambda: generate(key, VARIANT_SEED))
        figures[f"{key} seed {VARIANT_SEED}: generate, solve and verify"] = (t, "s")
    for key in [k for k in families.MODULES if k not in E.EXAM_FAMILIES]:  # issue 17: median of 5, <= 2 s
        times = []
        for _ in range(5):
            importlib.import_module(families.MODULES[key])
            _clear_caches()  # sympy's cache and every lru_cache of the helpers (the family's solutions too)
            times.append(_time(lambda: generate(key, VARIANT_SEED))[1])
        figures[f"{key} seed {VARIANT_SEED}: generate, solve and verify, median of 5"] = (statistics.median(times), "s")
    return figures


def _clear_caches() -> None:
    """sympy's cache and every lru_cache of the helpers, so that each timed run derives from scratch."""
    clear_cache()
    for module in [m for name, m in sys.modules.items() if name.startswith("helpers.")]:
        for value in list(vars(module).values()):
            if callable(getattr(value, "cache_clear", None)) and getattr(value, "__module__", None) == module.__name__:
                value.cache_clear()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=SEED)
    parser.add_argument("--no-pdf", action="store_true", help="do not time printing the two PDFs")
    parser.add_argument("--fake", action="store_true", help="use the tests' fake family under every key")
    args = parser.parse_args()
    if args.fake:
        sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
        importlib.import_module("fake_family").install()
    elif reason := available():
        raise SystemExit(reason)
    for name, (value, unit) in run(args.seed, False if args.no_pdf else None).items():
        print(f"{name:66s} {value:10.3f} {unit}")


if __name__ == "__main__":
    main()
