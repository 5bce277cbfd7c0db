"""`make lab`'s server opens each kernel WebSocket with TCP_NODELAY (issue 20, part 3).

A slider move sends the page five small messages within a few milliseconds; with Nagle's algorithm on
(tornado's default for a WebSocket) the later ones wait for the page's delayed acknowledgement of the
first, up to 40 ms. jupyter/jupyter_lab_config.py configures a connection class that switches Nagle off
before the connection starts. This test loads that file as JupyterLab does (traitlets' Python config
loader) and opens the configured connection on a handler that records what it is asked: TCP_NODELAY
first, then jupyter_server's own connect, whose result is handed back. What this buys is measured by
``benchmarks/bench_lab.py`` (the live test's keydown-to-change times), not here.
"""
from __future__ import annotations

from pathlib import Path

from jupyter_server.services.kernels.connection.channels import ZMQChannelsWebsocketConnection
from jupyter_server.services.kernels.websocket import KernelWebsocketHandler
from traitlets.config.loader import PyFileConfigLoader

JUPYTER = Path(__file__).resolve().parents[2] / "jupyter"


class RecordingHandler(KernelWebsocketHandler):
    """jupyter_server's kernel WebSocket handler, never initialised, that records ``set_nodelay`` (no socket)."""

    def set_nodelay(self, value: bool) -> None:
        self.calls.append(("set_nodelay", value))


def test_the_classroom_kernel_websocket_switches_nagle_off_before_it_connects(monkeypatch):
    config = PyFileConfigLoader("jupyter_lab_config.py", path=str(JUPYTER)).load_config()
    connection_class = config.ServerApp.kernel_websocket_connection_class
    assert isinstance(connection_class, type) and issubclass(connection_class, ZMQChannelsWebsocketConnection), (
        f"ServerApp.kernel_websocket_connection_class is {connection_class!r}, not a ZMQChannelsWebsocketConnection")

    calls: list = []
    handler = object.__new__(RecordingHandler)
    handler.calls = calls
    nudged = object()
    monkeypatch.setattr(ZMQChannelsWebsocketConnection, "connect", lambda self: calls.append("connect") or nudged)
    result = connection_class(websocket_handler=handler).connect()
    assert calls == [("set_nodelay", True), "connect"]
    assert result is nudged
