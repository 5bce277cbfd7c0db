"""The classroom without a network: `make lab` starts a JupyterLab that asks no host but itself.

JupyterLab opens in Chromium with every other host blocked and recorded. After it is restored, it
must not have asked about Jupyter news (the announcements plugin is off), and its page config must
say: news off, an extension manager that cannot install (no PyPI). Then the test asks the server what
a user's clicks would ask: the news feed, a check for updates and an extension search. Neither the
page nor any Python process of the server may have tried to reach another host meanwhile (a name
lookup or a connection: netaudit/sitecustomize.py). `make lab` itself ran as the test's user, root
here in a container, which it once refused.
"""
from __future__ import annotations

import json
import sys
import urllib.error
import urllib.request
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "browser"))

from webtest import OwnHostOnly  # noqa: E402

ANNOUNCEMENTS = "@jupyterlab/apputils-extension:announcements"
OPEN_TIMEOUT_MS = 90_000

STATE = """async (plugin) => {
  const app = window.jupyterapp;
  await app.started;
  await app.restored;
  await new Promise(r => setTimeout(r, 3000));  // the news question would come right after restore
  const config = JSON.parse(document.getElementById('jupyter-config-data').textContent);
  return {
    announcements: app.hasPlugin(plugin) && app.isPluginActivated(plugin),
    extensionManager: config.extensionManager || null,
    news: config.news || null,
    toasts: [...document.querySelectorAll('.Toastify__toast')].map(t => t.textContent.trim()),
  };
}"""

# What a user's clicks ask the server: the news feed, "check for updates", a search in the extension manager.
SERVER_ASKS = ["lab/api/news", "lab/api/update", "lab/api/extensions?query=jupyterlab-git&page=1&per_page=10"]


def test_make_lab_asks_no_host_but_itself(lab, lab_browser):
    context = lab_browser.new_context(viewport={"width": 1400, "height": 1000})
    guard = OwnHostOnly(lab.url)
    context.route("**/*", guard)
    page = context.new_page()
    problems = []
    try:
        page.goto(f"{lab.url}/lab?reset&token={lab.token}", wait_until="load", timeout=OPEN_TIMEOUT_MS)
        page.wait_for_function("() => !!window.jupyterapp", timeout=OPEN_TIMEOUT_MS)
        state = page.evaluate(STATE, ANNOUNCEMENTS)
    finally:
        context.close()
    if state["announcements"]:
        problems.append(f"the announcements plugin ({ANNOUNCEMENTS}) is on: it asks whether to fetch Jupyter news")
    problems += [f"a notification on start: {text!r}" for text in state["toasts"]]
    if not (state["news"] or {}).get("disabled"):
        problems.append(f"news are not disabled in the page config: {state['news']}")
    manager = state["extensionManager"] or {}
    if manager.get("can_install") is not False:
        problems.append(f"the extension manager can install extensions (from PyPI): {manager}")

    for path in SERVER_ASKS:
        request = urllib.request.Request(f"{lab.url}/{path}", headers={"Authorization": f"token {lab.token}"})
        try:
            with urllib.request.urlopen(request, timeout=30) as reply:
                answer = json.loads(reply.read())
        except urllib.error.HTTPError as error:  # e.g. a search that needs PyPI, offline
            problems.append(f"GET /{path}: HTTP {error.code} {error.reason}")
            continue
        if path == "lab/api/news" and answer.get("news"):
            problems.append(f"the server fetched news: {answer}")
        if path == "lab/api/update" and answer.get("notification"):
            problems.append(f"the server checked for updates: {answer}")

    problems += [f"the page asked another host (blocked): {url}" for url in dict.fromkeys(guard.blocked)]
    problems += [f"the server asked another host: {line}" for line in lab.new_external_requests()]
    assert not problems, "\n".join(problems) + f"\nJupyterLab log:\n{lab.log_tail(15)}"
