"""Issue 19: a class set of exams, ``python -m helpers.practice exams --seeds A-B``, without and with PDFs.

    python benchmarks/bench_classset.py [--count 30] [--first 2025] [--no-pdf-only] [--jobs N]

Each run is the command as an instructor runs it (a fresh process, imports and worker start
included, PYTHONHASHSEED=0), into a temporary folder, on every core (``--jobs`` to change it).
``run()`` gives, for ``COUNT`` exams (seeds 2025 ...): the seconds without PDFs, with PDFs, and per
exam; the targets are 60 s and 300 s for 30 exams on the 2-core machine (``benchmarks/run.py``).
Also a Moodle bank of the same seeds (``moodle --seeds``), timed once for the default families.
"""
from __future__ import annotations

import argparse
import importlib.util
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from helpers import exercises as families

ROOT = Path(__file__).resolve().parents[1]
COUNT = 30
FIRST = 2025


def available() -> str | None:
    missing = [m for m in families.MODULES.values() if importlib.util.find_spec(m) is None]
    return f"family modules missing: {', '.join(missing)}" if missing else None


def _can_print() -> bool:
    from helpers.publish.exam import MATHJAX_DIR
    from helpers.publish.pdf import CHROMIUM

    return Path(CHROMIUM).exists() and (MATHJAX_DIR / "tex-mml-chtml.js").is_file()


def _cli(*args) -> tuple[float, float]:
    """(wall seconds, CPU seconds of the command and its workers; Chromium's own processes excluded
    when they are not waited for by the command)."""
    import resource

    env = {**os.environ, "PYTHONHASHSEED": "0", "PYTHONPATH": str(ROOT / "src")}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "helpers.practice", *map(str, args)], check=True, cwd=ROOT, env=env,
                   capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def run(count: int = COUNT, first: int = FIRST, pdf: bool | None = None, jobs: int | None = None,
        bank: bool = True) -> dict:
    pdf = _can_print() if pdf is None else pdf
    seeds = f"{first}-{first + count - 1}"
    extra = ["--jobs", jobs] if jobs else []
    figures = {}
    with tempfile.TemporaryDirectory() as tmp:
        t, cpu = _cli("exams", "--seeds", seeds, "--out", Path(tmp) / "html", "--no-pdf", *extra)
        figures[f"class set of {count} exams, no PDFs"] = (t, "s")
        figures[f"class set of {count} exams, no PDFs, CPU seconds"] = (cpu, "s")
        if pdf:
            t, cpu = _cli("exams", "--seeds", seeds, "--out", Path(tmp) / "pdf", *extra)
            figures[f"class set of {count} exams, with PDFs"] = (t, "s")
            figures[f"class set of {count} exams, with PDFs, CPU seconds (Chromium included)"] = (cpu, "s")
        if bank:
            t, cpu = _cli("moodle", "--seeds", seeds, "--out", Path(tmp) / "bank.xml", *extra)
            name = f"Moodle bank of {count} seeds, every registered family ({len(families.MODULES)})"
            figures[name] = (t, "s")
            figures[name + ", CPU seconds"] = (cpu, "s")
    figures["cores"] = (float(len(os.sched_getaffinity(0))), "")
    figures["load average (1 min) at the end"] = (os.getloadavg()[0], "")
    return figures


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=COUNT)
    parser.add_argument("--first", type=int, default=FIRST)
    parser.add_argument("--no-pdf-only", action="store_true", help="do not time the set with PDFs")
    parser.add_argument("--no-bank", action="store_true", help="do not time the Moodle bank")
    parser.add_argument("--jobs", type=int)
    args = parser.parse_args()
    if reason := available():
        raise SystemExit(reason)
    for name, (value, unit) in run(args.count, args.first, False if args.no_pdf_only else None, args.jobs,
                                   not args.no_bank).items():
        print(f"{name:66s} {value:10.3f} {unit}")


if __name__ == "__main__":
    main()
