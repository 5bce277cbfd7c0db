"""Every Python process of the live test's JupyterLab (server and kernels) loads this (PYTHONPATH).

It records each attempt to reach a host other than this machine's loopback: a name looked up or a
socket connected to (Python's audit events ``socket.getaddrinfo``, ``socket.gethostbyname``,
``socket.connect``, ``socket.sendto``), one line per attempt, in the file R2_NET_AUDIT_LOG. The live
test asserts that the file stays empty: the browser's requests are watched by the test's route guard,
and the server's own (news feed, update check, PyPI) by this. Nothing is blocked, only recorded.
"""
import os
import sys

_LOG = os.environ.get("R2_NET_AUDIT_LOG")
_EVENTS = {"socket.getaddrinfo": 0, "socket.gethostbyname": 0, "socket.connect": 1, "socket.sendto": 1}
_LOOPBACK = {"localhost", "ip6-localhost", "::1", "", "0.0.0.0", "::"}


def _is_loopback(host) -> bool:
    if isinstance(host, bytes):
        host = host.decode(errors="replace")
    if host is None:
        return True
    host = str(host)
    return host in _LOOPBACK or host.startswith("127.") or host.startswith("::ffff:127.")


def _hook(event, args):
    index = _EVENTS.get(event)
    if index is None:
        return
    address = args[index]
    if index == 1:
        if not isinstance(address, tuple):  # a Unix socket path: this machine
            return
        host, port = address[0], address[1]
    else:
        host, port = address, args[1] if len(args) > 1 else None
    if _is_loopback(host):
        return
    with open(_LOG, "a", encoding="utf-8") as log:
        log.write(f"{event} {host}:{port} (pid {os.getpid()}: {' '.join(sys.argv[:2])})\n")


if _LOG:
    sys.addaudithook(_hook)
