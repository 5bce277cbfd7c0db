"""Notebook execution: each notebook in a fresh kernel, as ``make execute`` runs it, and the total.

    python benchmarks/bench_notebooks.py [NOTEBOOK ...]

nbclient, kernel ``python3``, widget state stored (as ``scripts/execute_notebooks.py``), but the
executed notebook is thrown away: nothing is written. The time of a notebook includes starting
its kernel (about 1 s here) and its imports, which is what a student's "Restart and run all" costs.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]


def execute_seconds(path: Path) -> float:
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(nb, timeout=600, kernel_name="python3", store_widget_state=True,
                            resources={"metadata": {"path": str(path.parent)}})
    start = time.perf_counter()
    client.execute()
    return time.perf_counter() - start


def run(paths=None) -> dict:
    paths = [Path(p) for p in paths] if paths else sorted((ROOT / "notebooks").glob("*.ipynb"))
    figures, total = {}, 0.0
    for path in paths:
        try:
            seconds = execute_seconds(path.resolve())
        except Exception as exc:  # a failing notebook is reported, the others still run
            figures[f"{path.name}: FAILED ({type(exc).__name__})"] = (float("nan"), "s")
            total = float("nan")
            continue
        figures[path.name] = (seconds, "s")
        total += seconds
    figures["total"] = (total, "s")
    return figures


def main(argv):
    for name, (value, unit) in run(argv).items():
        print(f"{name:40s} {value:8.2f} {unit}")


if __name__ == "__main__":
    main(sys.argv[1:])
