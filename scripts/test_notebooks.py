"""Run nbval on each notebook in turn, saying which one runs and how long it took.

nbval re-executes the notebook in a fresh kernel and compares every text output with the stored one.
Exit status is non-zero when any notebook fails.
"""
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main(args):
    paths = [Path(a) for a in args] or sorted((ROOT / "notebooks").glob("*.ipynb"))
    failed, total = [], 0.0
    for path in paths:
        name = path.resolve().relative_to(ROOT) if path.resolve().is_relative_to(ROOT) else path
        print(f"== nbval {name}", flush=True)
        start = time.perf_counter()
        rc = subprocess.call(
            [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--nbval", "--nbval-current-env",
             "--nbval-sanitize-with", str(ROOT / "tests" / "nbval_sanitize.cfg"), str(path)],
            cwd=ROOT,
        )
        seconds = time.perf_counter() - start
        total += seconds
        print(f"== {name}: {'passed' if rc == 0 else 'FAILED'} in {seconds:.1f} s", flush=True)
        if rc != 0:
            failed.append(str(name))
    print(f"== {len(paths)} notebook(s) in {total:.1f} s; failed: {', '.join(failed) or 'none'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
