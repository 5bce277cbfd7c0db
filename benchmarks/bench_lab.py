"""Issue 20: in JupyterLab, the time from a key press on a slider to the panel's first painted change.

    python benchmarks/bench_lab.py

It runs the classroom test (``tests/live/test_live_panels.py``: JupyterLab on 127.0.0.1, every
exercise notebook run, each slider moved one step with the keyboard) in a process of its own. That
test records, for every move, the time from the keydown (a capturing listener in the page) to the
first animation frame after the readout or the figure changed (a MutationObserver), and to the frame
after the new picture was decoded (``img.decode()`` of its new ``src``; the readout for a move whose
picture stays), and writes them to ``_build/live-timing.json``; this module reads the file. The whole round trip is in it: the
widget's message to the kernel, the panel's update in Python, the new PNG and readout back, and the
browser's layout and paint. The target is a p95 under 50 ms.

Every slider is moved three times here (``R2_LIVE_ROUNDS``, 3 unless set; CI's live test moves each
once): three times as many moves (127 against 42 today), so that the p95 is about the 7th-slowest move
rather than the 3rd, and one stray frame of the host moves it less.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TIMING = ROOT / "_build" / "live-timing.json"
ROUNDS = os.environ.get("R2_LIVE_ROUNDS", "3")


def run() -> dict:
    TIMING.unlink(missing_ok=True)
    subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "tests/live/test_live_panels.py"],
                   cwd=ROOT, check=True, capture_output=True, text=True, env={**os.environ, "R2_LIVE_ROUNDS": ROUNDS})
    t = json.loads(TIMING.read_text())
    return {"JupyterLab keydown to painted change: moves": (t["n"], ""),
            "JupyterLab keydown to painted change: median": (t["median"], "ms"),
            "JupyterLab keydown to painted change: p95": (t["p95"], "ms"),
            "JupyterLab keydown to painted change: max": (t["max"], "ms"),
            "JupyterLab keydown to new picture painted: median": (t["picture"]["median"], "ms"),
            "JupyterLab keydown to new picture painted: p95": (t["picture"]["p95"], "ms"),
            "JupyterLab keydown to new picture painted: max": (t["picture"]["max"], "ms")}


def main():
    for name, (value, unit) in run().items():
        print(f"{name:55s} {value:10.4g} {unit}")
    print("slowest:", *json.loads(TIMING.read_text())["slowest"], sep="\n  ")


if __name__ == "__main__":
    main()
