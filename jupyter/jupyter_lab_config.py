"""`make lab`'s JupyterLab: a classroom server that asks no host but itself (the only place for its flags).

`make lab` puts this folder first on JUPYTER_CONFIG_PATH, so these settings win over a user's own
~/.jupyter ones, which stay untouched. labconfig/page_config.json, next to this file, switches off the
announcements plugin, the one that asks on first start whether to fetch Jupyter news.
"""
import os

c = get_config()  # noqa: F821 (traitlets provides it when it loads this file)

# No news feed (jupyterlab.github.io), no check for a newer JupyterLab (pypi.org).
c.LabApp.news_url = None
c.LabApp.check_for_updates_class = "jupyterlab.NeverCheckForUpdate"
# The extension manager lists the installed extensions only; the default one searches and installs from PyPI.
c.LabApp.extension_manager = "readonly"
# A container or a classroom image often runs as root, which JupyterLab refuses unless told.
c.ServerApp.allow_root = os.geteuid() == 0
