"""Re-execute notebooks in place, storing their outputs and widget state (for the static book).

Usage: python scripts/execute_notebooks.py [NOTEBOOK ...]   (default: every notebook in notebooks/)
"""
import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]


def execute(path: Path) -> float:
    nb = nbformat.read(path, as_version=4)
    start = time.perf_counter()
    client = NotebookClient(
        nb, timeout=600, kernel_name="python3", store_widget_state=True,
        resources={"metadata": {"path": str(path.parent)}},
    )
    client.execute()
    nbformat.write(nb, path)
    return time.perf_counter() - start


def main(args):
    paths = [Path(a) for a in args] or sorted((ROOT / "notebooks").glob("*.ipynb"))
    total = 0.0
    for path in paths:
        print(f"executing {path} ...", flush=True)
        seconds = execute(path.resolve())
        total += seconds
        print(f"  done in {seconds:.1f} s", flush=True)
    print(f"{len(paths)} notebook(s) executed in {total:.1f} s")


if __name__ == "__main__":
    main(sys.argv[1:])
