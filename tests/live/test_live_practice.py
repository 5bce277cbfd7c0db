"""The practice notebook live in JupyterLab: "new variant" shows the next seed, and a typed answer
gets the Python checker's verdict (one right, one wrong).

The expected side is computed in the test process by the same code (helpers.panels.practice), for
the family and seed that JupyterLab shows.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "browser"))

from test_live_panels import ALL_RUN, CELL_ERRORS, KERNEL_IDLE, OPEN, OPEN_TIMEOUT_MS, RUN_ALL, RUN_TIMEOUT_MS  # noqa: E402
from webtest import FAILURES, OwnHostOnly  # noqa: E402

from helpers.grading.check import check  # noqa: E402
from helpers.panels.practice import make_variant, panel_title  # noqa: E402
from helpers.publish.pages import answer_hint  # noqa: E402

NOTEBOOK = "practice.ipynb"
ANSWER_TIMEOUT_MS = 20_000

STATE = """() => {
  const root = window.jupyterapp.shell.currentWidget.content.node;
  const panel = root.querySelector('.r2-practice-panel');
  if (!panel) return null;
  const family = panel.querySelector('select');
  return {
    family: family ? family.value : null,
    seed: panel.querySelector('.r2-practice-seed input').value,
    title: panel.querySelector('.r2-practice-title').textContent.trim(),
    feedback: [...panel.querySelectorAll('.r2-practice-field')].map(
      f => (f.querySelector('.r2-practice-feedback') || f).textContent.trim()),
  };
}"""


KERNEL_SAYS = """async (code) => {
  const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
  const future = kernel.requestExecute({code: code, silent: false, store_history: false});
  const out = [];
  future.onIOPub = msg => { if (msg.content && msg.content.text) out.push(msg.content.text);
                            if (msg.content && msg.content.evalue) out.push(msg.content.evalue); };
  await future.done;
  return out.join('');
}"""


def wait_for(page, predicate, what: str):
    deadline = time.monotonic() + ANSWER_TIMEOUT_MS / 1000
    while time.monotonic() < deadline:
        state = page.evaluate(STATE)
        if state and predicate(state):
            return state
        page.wait_for_timeout(100)
    kernel = page.evaluate(KERNEL_SAYS, "print([(f.answer.name, f.text.value, f.last) for f in panel.fields])")
    raise AssertionError(f"{what} within {ANSWER_TIMEOUT_MS} ms; JupyterLab shows {page.evaluate(STATE)}; "
                         f"the kernel has {kernel}")


def test_new_variant_and_one_right_one_wrong_answer(request):
    lab = request.getfixturevalue("lab")
    browser = request.getfixturevalue("lab_browser")
    if not (lab.notebooks / NOTEBOOK).exists():
        pytest.skip(f"notebooks/{NOTEBOOK} is not among the live notebooks")
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    guard = OwnHostOnly(lab.url)
    context.route("**/*", guard)
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(f"uncaught exception in JupyterLab: {e}"))
    try:
        page.goto(lab.notebook_url(NOTEBOOK), wait_until="load", timeout=OPEN_TIMEOUT_MS)
        page.wait_for_function("() => !!window.jupyterapp", timeout=OPEN_TIMEOUT_MS)
        page.evaluate(OPEN, NOTEBOOK)
        page.wait_for_function(KERNEL_IDLE, timeout=OPEN_TIMEOUT_MS)
        page.evaluate(RUN_ALL)
        page.wait_for_function(ALL_RUN, timeout=RUN_TIMEOUT_MS, polling=200)
        assert not page.evaluate(CELL_ERRORS)
        before = wait_for(page, lambda s: s["seed"] and s["title"], "the practice panel did not show")

        page.locator(".r2-practice-new").first.click()
        after = wait_for(page, lambda s: int(s["seed"]) == int(before["seed"]) + 1 and s["title"] != before["title"],
                         '"new variant" did not show the next seed')
        variant = make_variant(after["family"], int(after["seed"]))
        assert after["title"] == panel_title(variant)
        # the fields of the new variant are rendered (their placeholders are its answers' hints)
        hints = [answer_hint(a) for a in variant.answers]
        page.wait_for_function("""(hints) => {
          const inputs = [...document.querySelectorAll('.r2-practice-panel .r2-practice-field input')];
          return inputs.length === hints.length && inputs.every((e, i) => e.placeholder === hints[i]);
        }""", arg=hints, timeout=ANSWER_TIMEOUT_MS)

        index, answer = next(((i, a) for i, a in enumerate(variant.answers) if a.kind == "expression"),
                             (0, variant.answers[0]))
        right = answer.expression if answer.kind == "expression" else repr(answer.value)
        wrong = f"3*({right})" if answer.kind == "expression" else repr(3 * answer.value + 1)
        field = page.locator(".r2-practice-panel .r2-practice-field").nth(index).locator("input")
        for typed in (right, wrong):
            expected = check(answer, typed).message
            field.fill(typed)
            field.press("Enter")
            wait_for(page, lambda s: s["feedback"][index] == expected, f"{typed!r} did not get {expected!r}")
        assert expected.startswith("not correct: at ")
        assert not errors, errors
        # the classroom has no network: neither the page nor the server (its kernel included) asks another host
        assert not guard.blocked, f"the page asked another host: {guard.blocked}"
        assert not lab.new_external_requests()
    except Exception:
        FAILURES.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(FAILURES / "live-practice.png"), full_page=True)
        raise
    finally:
        try:
            page.evaluate("""async () => {
              await window.jupyterapp.shell.currentWidget.sessionContext.shutdown();
              await window.jupyterapp.commands.execute('application:close-all');
            }""")
        except Exception:  # noqa: BLE001
            pass
        context.close()
