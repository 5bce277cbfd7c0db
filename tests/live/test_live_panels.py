"""The classroom test: each exercise notebook, run live in JupyterLab, answers its sliders.

For every notebook (a scaffold with no panel yet is skipped, with the reason): JupyterLab 4 on
127.0.0.1 opens a clean copy, runs all cells and waits for the kernel to be idle. No cell may fail.
Each slider panel (helpers.ui.panel.Panel) must be on the page; in each, every slider whose one step
changes the readout is moved one step with the keyboard, in turn (only the first with
R2_LIVE_SLIDERS=first), and the readout (.r2-readout) must change to exactly what the helpers compute
for the new value: the test process runs the notebook's own code, without a kernel, and asks its
panel (panel_model.py). The slider must show the new value, the figure must change too where the
helpers' figure does, and the static book's kernel note must stay hidden.
tests/live/demo_panel.ipynb runs as well: a panel with a known readout that proves this machinery.
"""
from __future__ import annotations

import os
import re
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "browser"))

from panel_model import apply, live_notebooks, mentions_a_panel, run_notebook_here, slider_moves  # noqa: E402
from webtest import FAILURES, OwnHostOnly  # noqa: E402

NOTEBOOKS = live_notebooks()
MOVES: list[str] = []  # one line per slider moved, printed at the end of the run (conftest.py)
OPEN_TIMEOUT_MS = 90_000
RUN_TIMEOUT_MS = 240_000
ANSWER_TIMEOUT_MS = 30_000
ONLY_FIRST_SLIDER = os.environ.get("R2_LIVE_SLIDERS", "all") == "first"
#: R2_LIVE_ROUNDS=n moves every slider n times (one step each time, in turn): more timed moves per notebook
ROUNDS = int(os.environ.get("R2_LIVE_ROUNDS", "1"))

OPEN = """async (name) => {
  const app = window.jupyterapp;
  await app.started;
  await app.restored;
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  const deadline = Date.now() + %d;
  let panel = app.shell.currentWidget;
  while (!(panel && panel.sessionContext && panel.context && panel.context.path.endsWith(name))) {
    if (Date.now() > deadline) throw new Error('the notebook ' + name + ' did not open');
    await sleep(100);
    panel = app.shell.currentWidget;
  }
  await panel.context.ready;
  await panel.sessionContext.ready;
  return panel.context.path;
}""" % OPEN_TIMEOUT_MS

KERNEL_IDLE = """() => {
  const panel = window.jupyterapp.shell.currentWidget;
  const kernel = panel && panel.sessionContext.session && panel.sessionContext.session.kernel;
  return !!kernel && kernel.status === 'idle' && kernel.connectionStatus === 'connected';
}"""

RUN_ALL = """() => { window.jupyterapp.commands.execute('notebook:run-all-cells'); return true; }"""

CODE_CELLS = """const codeCells = () => window.jupyterapp.shell.currentWidget.content.widgets.filter(
  c => c.model.type === 'code' && c.model.sharedModel.getSource().trim() !== '');"""

ALL_RUN = """() => { %s
  const panel = window.jupyterapp.shell.currentWidget;
  const kernel = panel.sessionContext.session && panel.sessionContext.session.kernel;
  if (!kernel || kernel.status !== 'idle') return false;
  const cells = codeCells();
  // a failing cell stops "run all": the cells after it never run
  if (cells.some(c => c.model.outputs.toJSON().some(o => o.output_type === 'error'))) return true;
  return cells.every(
    c => c.model.executionCount !== null && (c.model.executionState === undefined || c.model.executionState === 'idle'));
}""" % CODE_CELLS

CELL_ERRORS = """() => { %s
  return codeCells().flatMap((c, i) => c.model.outputs.toJSON()
    .filter(o => o.output_type === 'error').map(o => `code cell ${i}: ${o.ename}: ${o.evalue}`));
}""" % CODE_CELLS

PANEL_COUNT = """() => window.jupyterapp.shell.currentWidget.content.node.querySelectorAll('.r2-panel').length"""

# What panel i shows; control k's handle gets data-r2-live="handle" for the keyboard.
READ_PANEL = """([i, k, expected]) => {
  const panel = window.jupyterapp.shell.currentWidget.content.node.querySelectorAll('.r2-panel')[i];
  const content = panel.querySelector('.r2-readout .widget-html-content');
  const row = panel.firstElementChild;
  const control = row ? row.children[k] : null;
  document.querySelectorAll('[data-r2-live]').forEach(e => e.removeAttribute('data-r2-live'));
  const handle = control ? control.querySelector('.noUi-handle') : null;
  if (handle) handle.setAttribute('data-r2-live', 'handle');
  const image = panel.querySelector('img.widget-image');
  const note = panel.querySelector('.r2-kernel-note');
  const normal = document.createElement('div');
  normal.innerHTML = expected;
  return {
    readout: content ? content.innerHTML : null,
    expected: normal.innerHTML,
    error: !!panel.querySelector('.r2-readout.r2-error'),
    image: image ? image.getAttribute('src') : null,
    handle: !!handle,
    label: control && control.querySelector('.widget-label') ? control.querySelector('.widget-label').textContent.trim() : '',
    sliderText: control && control.querySelector('.widget-readout') ? control.querySelector('.widget-readout').textContent.trim() : null,
    noteShown: !!note && getComputedStyle(note).display !== 'none',
  };
}"""


# Resolves once the page has painted twice and is idle (at most 2 s): what a focus or a scroll set off is done.
SETTLED = """() => new Promise(done => requestAnimationFrame(() => requestAnimationFrame(
  () => requestIdleCallback(done, {timeout: 2000}))))"""

# Times one key press to the panel's visible changes: the press (a capturing keydown listener), the first
# mutation of the readout or the figure and the next animation frame (``first``: painted); and for the
# picture, the change of its ``src``, the decoded new image (``img.decode()``) and the next animation frame
# (``picture``: the new picture painted). A move whose figure does not change has no picture time.
WATCH = """([i]) => {
  const panel = window.jupyterapp.shell.currentWidget.content.node.querySelectorAll('.r2-panel')[i];
  const readout = panel.querySelector('.r2-readout');
  const image = panel.querySelector('img.widget-image');
  const t = window.__r2KeyToChange = {key: null, epoch: null, change: null, painted: null, readout: null,
                                      src: null, last: null, decoded: null, picture: null};
  document.addEventListener('keydown', () => {
    if (t.key === null) { t.key = performance.now(); t.epoch = performance.timeOrigin + t.key; }
  }, {capture: true, once: true});
  const first = () => {
    if (t.change !== null) return;
    t.change = performance.now();
    requestAnimationFrame(() => { t.painted = performance.now(); });
  };
  const readoutObserver = new MutationObserver(() => {
    if (t.key === null || t.readout !== null) return;
    t.readout = performance.now();
    readoutObserver.disconnect();
    first();
  });
  readoutObserver.observe(readout, {subtree: true, childList: true, characterData: true, attributes: true});
  if (image) {
    const before = image.getAttribute('src');
    const imageObserver = new MutationObserver(() => {
      const src = image.getAttribute('src');
      if (t.key === null || src === before || src === t.last) return;
      first();
      if (t.src === null) t.src = performance.now();
      t.last = src;  // the view may set a new src more than once per update: the picture is the last one's
      t.decoded = t.picture = null;
      image.decode().catch(() => null).then(() => {
        if (image.getAttribute('src') !== src) return;
        t.decoded = performance.now();
        requestAnimationFrame(() => { if (image.getAttribute('src') === src) t.picture = performance.now(); });
      });
    });
    imageObserver.observe(image, {attributes: true, attributeFilter: ['src']});
  }
  return [readout, image].filter(Boolean).length;
}"""
# The times of the last move, ms from its keydown: first painted change, readout and picture (null if not yet).
KEY_TO_CHANGE = """() => { const t = window.__r2KeyToChange;
  if (!t || t.key === null || t.painted === null) return null;
  const since = v => v === null ? null : v - t.key;
  return {first: since(t.painted), change: since(t.change), readout: since(t.readout), src: since(t.src),
          decoded: since(t.decoded), picture: since(t.picture), key_epoch_ms: t.epoch}; }"""
#: (notebook, panel, slider, the times of KEY_TO_CHANGE), written to _build/live-timing.json
TIMINGS: list[tuple[str, int, str, dict]] = []


def fmt(value) -> str:
    return f"{value:.6g}" if isinstance(value, (int, float)) else repr(value)


def text_of(html: str | None) -> str:
    return re.sub(r"\s+", " ", re.sub(r"<[^>]+>", " ", html or "")).strip()[:300]


def check_panel(page, index: int, panel) -> list[str]:
    """Move the sliders of panel `index` one step each (the first only, with R2_LIVE_SLIDERS=first; R2_LIVE_ROUNDS
    times); the problems found, none when every move shows what the helpers compute."""
    moved = 0
    for _ in range(ROUNDS):
        for name, move in slider_moves(panel):
            if move is None:
                MOVES.append(f"{page_name(page)} panel {index}, slider {name!r}: one step leaves the readout as it is; not moved")
                continue
            problems = move_and_check(page, index, move)
            if problems:
                return problems
            apply(panel, move)
            moved += 1
            if ONLY_FIRST_SLIDER:
                break
    if not moved:
        return [f"panel {index}: no slider whose one-step move changes the readout (controls: {list(panel.controls)})"]
    return []


def page_name(page) -> str:
    return page.url.split("/")[-1].split("?")[0]


def move_and_check(page, index: int, move) -> list[str]:
    """Move one slider one step; the problems found (none when the readout is what the helpers compute)."""
    where = f"{page_name(page)} panel {index}, slider {move.name!r} {fmt(move.old)} -> {fmt(move.new)}"
    before = page.evaluate(READ_PANEL, [index, move.index, move.readout_before])
    problems = []
    if before["noteShown"]:
        problems.append(f"panel {index}: the static book's kernel note is shown in JupyterLab")
    if not before["handle"]:
        return problems + [f"{where}: no slider handle at position {move.index} of the panel's row"]
    if before["readout"] != before["expected"]:
        return problems + [f"panel {index}: before any move, JupyterLab shows {text_of(before['readout'])!r} but "
                           f"the helpers in the test process compute {text_of(before['expected'])!r}"]
    # As a student does: the handle is brought into view and focused (a click or Tab), the page settles,
    # then the key is pressed. Only the key is timed: bringing a cell into view and making it the active
    # cell is the page's answer to the focus, not to the key (it cost the first move of a notebook 30-200 ms).
    handle = page.locator('[data-r2-live="handle"]')
    handle.scroll_into_view_if_needed()
    handle.focus()
    page.evaluate(SETTLED)
    page.evaluate(WATCH, [index])
    page.keyboard.press(move.key)
    deadline = time.monotonic() + ANSWER_TIMEOUT_MS / 1000
    after = before
    while time.monotonic() < deadline:
        after = page.evaluate(READ_PANEL, [index, move.index, move.readout_after])
        if after["readout"] != before["readout"]:
            break
        page.wait_for_timeout(50)
    else:
        return problems + [f"{where} ({move.key}): the readout did not change within {ANSWER_TIMEOUT_MS} ms "
                           f"(still {text_of(before['readout'])!r})"]
    MOVES.append(f"{where} ({move.key}): {text_of(before['readout'])[:70]!r} -> {text_of(after['readout'])[:70]!r}")
    shown_text = (after["sliderText"] or "").replace("\u2212", "-")  # d3-format writes a minus sign U+2212
    if move.slider_text is not None and shown_text != move.slider_text:
        problems.append(f"{where}: the slider shows {after['sliderText']!r}, one step should give {move.slider_text!r}")
    if after["readout"] != after["expected"]:
        problems.append(f"{where}: JupyterLab shows {text_of(after['readout'])!r}, the helpers compute "
                        f"{text_of(after['expected'])!r}")
    if after["error"] != move.error_after:
        problems.append(f"{where}: r2-error class is {after['error']}, expected {move.error_after}")
    if move.image_changes:
        for _ in range(100):  # the figure follows the readout in the same update
            if page.evaluate(READ_PANEL, [index, move.index, ""])["image"] != before["image"]:
                break
            page.wait_for_timeout(50)
        else:
            problems.append(f"{where}: the panel's figure did not change")
    for _ in range(50):  # the painted frames after the changes (the picture's a decode later)
        times = page.evaluate(KEY_TO_CHANGE)
        if times is not None and (times["picture"] is not None or not move.image_changes):
            break
        page.wait_for_timeout(20)
    if times is not None:
        TIMINGS.append((page_name(page), index, move.name, times))
    return problems


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_panels_answer_their_sliders_live(notebook: Path, request):
    if not mentions_a_panel(notebook):
        pytest.skip(f"{notebook.name} has no slider panel yet (a scaffold): nothing to move")
    lab = request.getfixturevalue("lab")
    browser = request.getfixturevalue("lab_browser")
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    guard = OwnHostOnly(lab.url)
    context.route("**/*", guard)
    page = context.new_page()
    problems: list[str] = []
    page.on("pageerror", lambda e: problems.append(f"uncaught exception in JupyterLab: {e}"))
    try:
        page.goto(lab.notebook_url(notebook.name), wait_until="load", timeout=OPEN_TIMEOUT_MS)
        page.wait_for_function("() => !!window.jupyterapp", timeout=OPEN_TIMEOUT_MS)
        page.evaluate(OPEN, notebook.name)
        page.wait_for_function(KERNEL_IDLE, timeout=OPEN_TIMEOUT_MS)
        page.evaluate(RUN_ALL)
        panels = run_notebook_here(notebook)  # the expected side, while the kernel runs the notebook
        page.wait_for_function(ALL_RUN, timeout=RUN_TIMEOUT_MS, polling=200)
        problems += page.evaluate(CELL_ERRORS)
        if not panels and not problems:
            pytest.skip(f"{notebook.name} shows no helpers.ui.panel.Panel (no Panel.widget() call): nothing to move")
        page.wait_for_function(f"() => ({PANEL_COUNT})() >= {len(panels)}", timeout=ANSWER_TIMEOUT_MS)
        shown = page.evaluate(PANEL_COUNT)
        if shown != len(panels):
            problems.append(f"JupyterLab shows {shown} panel(s), the notebook's code shows {len(panels)}")
        else:
            for index, panel in enumerate(panels):
                problems += check_panel(page, index, panel)
        # The classroom has no network: neither the page nor the server (its kernel included) asks another host.
        problems += [f"the page asked another host (blocked): {url}" for url in dict.fromkeys(guard.blocked)]
        problems += [f"the server asked another host: {line}" for line in lab.new_external_requests()]
        if problems:
            FAILURES.mkdir(parents=True, exist_ok=True)
            shot = FAILURES / f"live-{notebook.stem}.png"
            page.screenshot(path=str(shot), full_page=True)
            pytest.fail(f"{notebook.name}: {len(problems)} problem(s) (screenshot: {shot})\n  "
                        + "\n  ".join(problems) + f"\nJupyterLab log:\n{lab.log_tail(15)}", pytrace=False)
    finally:
        try:
            page.evaluate("""async () => {
              await window.jupyterapp.shell.currentWidget.sessionContext.shutdown();
              await window.jupyterapp.commands.execute('application:close-all');
            }""")
        except Exception:  # noqa: BLE001 (the kernel may be gone already)
            pass
        context.close()
