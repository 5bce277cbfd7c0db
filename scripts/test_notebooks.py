"""Run nbval on each notebook, saying which one ran and how long it took.

nbval re-executes the notebook in a fresh kernel and compares every text output with the stored one.
Notebooks run two at a time (one per core, R2_NBVAL_JOBS=<n> for another number): a kernel keeps one
core busy while its pytest process waits, and no notebook writes a file that another reads. Each
notebook's report is printed whole when it ends. Exit status is non-zero when any notebook fails.
"""
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def jobs(count: int) -> int:
    """How many notebooks run at a time: R2_NBVAL_JOBS, else one per core (at most ``count``)."""
    text = os.environ.get("R2_NBVAL_JOBS", "")
    if text and not (text.isdigit() and int(text) > 0):
        raise ValueError(f"R2_NBVAL_JOBS must be a positive integer, got {text!r}")
    return max(1, min(count, int(text) if text else (os.cpu_count() or 1)))


def nbval(path: Path) -> tuple[int, str, float]:
    """nbval on one notebook: its exit status, its output, its time in seconds."""
    start = time.perf_counter()
    run = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--nbval", "--nbval-current-env",
         "--nbval-sanitize-with", str(ROOT / "tests" / "nbval_sanitize.cfg"), str(path)],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )
    return run.returncode, run.stdout, time.perf_counter() - start


def main(args):
    paths = [Path(a) for a in args] or sorted((ROOT / "notebooks").glob("*.ipynb"))
    names = {p: p.resolve().relative_to(ROOT) if p.resolve().is_relative_to(ROOT) else p for p in paths}
    n_jobs = jobs(len(paths))
    print(f"== nbval on {len(paths)} notebook(s), {n_jobs} at a time", flush=True)
    failed, total, start = [], 0.0, time.perf_counter()
    with ThreadPoolExecutor(n_jobs) as pool:
        running = {pool.submit(nbval, path): path for path in paths}
        for done in as_completed(running):
            rc, output, seconds = done.result()
            name = names[running[done]]
            total += seconds
            print(f"== nbval {name}\n{output.rstrip()}", flush=True)
            print(f"== {name}: {'passed' if rc == 0 else 'FAILED'} in {seconds:.1f} s", flush=True)
            if rc != 0:
                failed.append(str(name))
    print(f"== {len(paths)} notebook(s) in {time.perf_counter() - start:.1f} s ({total:.1f} s of notebook time); "
          f"failed: {', '.join(sorted(failed)) or 'none'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
