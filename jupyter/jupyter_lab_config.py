"""`make lab`'s JupyterLab: a classroom server that asks no host but itself (the only place for its flags).

`make lab` puts this folder first on JUPYTER_CONFIG_PATH, so these settings win over a user's own
~/.jupyter ones, which stay untouched. labconfig/page_config.json, next to this file, switches off the
announcements plugin, the one that asks on first start whether to fetch Jupyter news.
"""
import os

from jupyter_server.services.kernels.connection.channels import ZMQChannelsWebsocketConnection

c = get_config()  # noqa: F821 (traitlets provides it when it loads this file)

# No news feed (jupyterlab.github.io), no check for a newer JupyterLab (pypi.org).
c.LabApp.news_url = None
c.LabApp.check_for_updates_class = "jupyterlab.NeverCheckForUpdate"
# The extension manager lists the installed extensions only; the default one searches and installs from PyPI.
c.LabApp.extension_manager = "readonly"
# A container or a classroom image often runs as root, which JupyterLab refuses unless told.
c.ServerApp.allow_root = os.geteuid() == 0


class NoDelayKernelConnection(ZMQChannelsWebsocketConnection):
    """The kernel's WebSocket to the page, with TCP_NODELAY: every message leaves the server when it is written.

    A slider move sends the page five small messages within a few milliseconds (the kernel busy, the
    slider's echo, the new readout, the new picture, idle). Tornado leaves Nagle's algorithm on for a
    WebSocket, so a message written while the page has not yet acknowledged the one before waits for that
    acknowledgement, which the page's TCP delays by up to 40 ms (delayed ACK). In the live test the server
    had written the readout 8-15 ms after the key, and in a fifth of the moves the page got it 35-40 ms
    later than in the others. Tornado's own remedy is ``WebSocketHandler.set_nodelay(True)`` once the
    connection is open; jupyter_server has no setting for it, hence this class.
    """

    def connect(self):
        self.websocket_handler.set_nodelay(True)
        return super().connect()


c.ServerApp.kernel_websocket_connection_class = NoDelayKernelConnection
