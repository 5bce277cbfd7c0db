"""JupyterLab 4 for the live classroom test, started by `make lab` as a user starts it.

`make lab` brings the classroom settings (jupyter/: no news, no update check, no PyPI, root allowed
for root); the test adds only what a test needs: a folder, a port on 127.0.0.1, a token, no browser
and ``window.jupyterapp``. The server works on copies in a temporary folder (autosave off as well), so
a test run never rewrites the committed notebooks and their stored outputs. Its user settings,
runtime and workspace folders are temporary too, so a developer's own JupyterLab settings do not
change the test. Every Python process of the server (kernels included) records any attempt to reach
another host (netaudit/sitecustomize.py); ``Lab.new_external_requests()`` reads them.
Session fixtures are per process: under pytest-xdist (``make test-live`` runs ``-n 2``) each worker starts
a JupyterLab of its own, on its own port and folder, and drives a Chromium of its own; the moves and
keydown timings of every worker are merged here for the summary and _build/live-timing.json.
"""
from __future__ import annotations

import json
import os
import secrets
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "browser"))

from panel_model import clean_copy, live_notebooks  # noqa: E402
from webtest import chromium_browser  # noqa: E402

LAB_START_TIMEOUT_S = 90

ROOT = Path(__file__).resolve().parents[2]
NET_AUDIT = Path(__file__).resolve().parent / "netaudit"

# JupyterLab user settings for a test: no autosave, every cell kept in the page (no windowing, so that
# each panel is in the DOM). News and update checks are `make lab`'s own business (jupyter/).
LAB_SETTINGS = {
    "@jupyterlab/docmanager-extension/plugin.jupyterlab-settings": {"autosave": False},
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": {"windowingMode": "none"},
}


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


class Lab:
    def __init__(self, folder: Path):
        self.folder = folder
        self.notebooks = folder / "notebooks"
        self.token = secrets.token_hex(16)
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.log = folder / "jupyterlab.log"
        self.net_log = folder / "external-requests.log"
        self.net_seen = 0
        self.process: subprocess.Popen | None = None

    def start(self):
        settings = self.folder / "lab-settings"
        for name, values in LAB_SETTINGS.items():
            path = settings / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(json.dumps(values))
        self.net_log.write_text("")
        env = {
            **{k: v for k, v in os.environ.items() if not k.startswith("MAKE")},  # a make of its own
            "JUPYTER_CONFIG_DIR": str(self.folder / "config"),
            "JUPYTER_DATA_DIR": str(self.folder / "data"),  # kernels and extensions still come from the venv
            "JUPYTER_RUNTIME_DIR": str(self.folder / "runtime"),
            "JUPYTERLAB_SETTINGS_DIR": str(settings),
            "JUPYTERLAB_WORKSPACES_DIR": str(self.folder / "workspaces"),
            "PYTHONPATH": os.pathsep.join(filter(None, [str(NET_AUDIT), os.environ.get("PYTHONPATH")])),
            "R2_NET_AUDIT_LOG": str(self.net_log),
        }
        test_args = [
            "--no-browser", "--ip=127.0.0.1", f"--port={self.port}", "--ServerApp.port_retries=0",
            f"--IdentityProvider.token={self.token}", "--LabApp.expose_app_in_browser=True",
        ]
        command = ["make", "--no-print-directory", "-C", str(ROOT), "lab", f"LAB_DIR={self.folder}",
                   "LAB_ARGS=" + " ".join(test_args)]
        self.process = subprocess.Popen(command, env=env, stdout=self.log.open("w"), stderr=subprocess.STDOUT,
                                        start_new_session=True)
        deadline = time.monotonic() + LAB_START_TIMEOUT_S
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"JupyterLab exited with {self.process.returncode}:\n{self.log_tail()}")
            try:
                with urllib.request.urlopen(f"{self.url}/api/status?token={self.token}", timeout=2) as reply:
                    if reply.status == 200:
                        return
            except OSError:
                time.sleep(0.3)
        raise RuntimeError(f"JupyterLab did not answer within {LAB_START_TIMEOUT_S} s:\n{self.log_tail()}")

    def notebook_url(self, name: str) -> str:
        """The notebook alone in a fresh workspace (``reset``: no tabs restored from a previous test)."""
        return f"{self.url}/lab/tree/notebooks/{name}?reset&token={self.token}"

    def log_tail(self, lines: int = 40) -> str:
        return "\n".join(self.log.read_text(errors="replace").splitlines()[-lines:]) if self.log.exists() else ""

    def new_external_requests(self) -> list[str]:
        """The attempts of the server and its kernels to reach another host, since the last call."""
        lines = self.net_log.read_text(errors="replace").splitlines()
        new, self.net_seen = lines[self.net_seen:], len(lines)
        return new

    def stop(self):
        """Stop `make lab` and the JupyterLab it started: its own process group (start_new_session)."""
        if self.process and self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGTERM)
            try:
                self.process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(self.process.pid, signal.SIGKILL)
                self.process.wait(timeout=5)


@pytest.fixture(scope="session")
def lab(tmp_path_factory):
    folder = tmp_path_factory.mktemp("lab")
    (folder / "notebooks").mkdir()
    for path in live_notebooks():
        clean_copy(path, folder / "notebooks" / path.name)
    server = Lab(folder)
    try:
        server.start()
        yield server
    finally:
        server.stop()


@pytest.fixture(scope="session")
def lab_browser():
    with chromium_browser() as chromium:
        yield chromium


def keydown_timing(timings) -> dict:
    """Median, p95 and max of the keydown-to-painted-change times, and the slowest moves: of the first
    change (``first``: the readout or the figure, whichever comes first) and of the whole change the user
    waits for (``picture``: the new picture decoded and painted, or the first change for a move whose
    figure stays; the later of the two). Each move's times are kept in ``moves``."""
    import statistics

    def stats(ms: list[float]) -> dict:
        return {"median": statistics.median(ms), "p95": statistics.quantiles(ms, n=20)[-1] if len(ms) > 1 else ms[0],
                "max": max(ms)}

    def whole(t: dict) -> float:
        return max(t["first"], t["picture"]) if t.get("picture") is not None else t["first"]

    first = [t[-1]["first"] for t in timings]
    picture = [whole(t[-1]) for t in timings]
    slowest = sorted(timings, key=lambda t: -whole(t[-1]))[:5]
    return {"n": len(first), **stats(first), "picture": stats(picture), "target_p95_ms": 50.0,
            "slowest": [f"{whole(t[-1]):.1f} ms (first change {t[-1]['first']:.1f}) {t[0]} panel {t[1]} {t[2]}"
                        for t in slowest],
            "moves": [{"notebook": t[0], "panel": t[1], "slider": t[2], **t[-1]} for t in timings]}


PARTS: list[dict] = []  # the workers' moves and timings, as they finish (pytest-xdist: `make test-live` runs -n 2)


def pytest_sessionfinish(session):
    workeroutput = getattr(session.config, "workeroutput", None)
    if workeroutput is not None:  # a pytest-xdist worker: its record goes to the controller
        from test_live_panels import MOVES, TIMINGS

        workeroutput["live"] = json.dumps({"moves": MOVES, "timings": TIMINGS})


def pytest_testnodedown(node, error):
    part = getattr(node, "workeroutput", {}).get("live")
    if part:
        PARTS.append(json.loads(part))


def pytest_terminal_summary(terminalreporter, config):
    if hasattr(config, "workeroutput"):
        return
    from test_live_panels import MOVES, TIMINGS
    from webtest import ROOT

    MOVES = MOVES + [m for part in PARTS for m in part["moves"]]
    TIMINGS = TIMINGS + [t for part in PARTS for t in part["timings"]]
    if TIMINGS:  # recorded, not asserted: benchmarks/bench_lab.py reads the file
        out = keydown_timing(TIMINGS)
        path = ROOT / "_build" / "live-timing.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(out, indent=1))
        terminalreporter.section("keydown to the panel's painted changes (JupyterLab)")
        terminalreporter.write_line(f"{out['n']} moves, first change: median {out['median']:.1f} ms, p95 {out['p95']:.1f} ms, "
                                    f"max {out['max']:.1f} ms (written to {path})")
        pic = out["picture"]
        terminalreporter.write_line(f"{out['n']} moves, picture and readout: median {pic['median']:.1f} ms, "
                                    f"p95 {pic['p95']:.1f} ms, max {pic['max']:.1f} ms")
        for line in out["slowest"]:
            terminalreporter.write_line("  " + line)

    if MOVES:
        terminalreporter.section("sliders moved live")
        for line in MOVES:
            terminalreporter.write_line(line)
