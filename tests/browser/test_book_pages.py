"""Every page of the built book, in Chromium, served on 127.0.0.1 with every other host blocked.

For each page, served in a 1300 px window (and once more opened as a file on a 390 px phone, as a student
opens the book on a train: every page but the generated practice pages, of which one per family:
``webtest.one_practice_page_per_family``), first measured in that load as test_widths measures (it
fits its column at that width) when it is a content page:
  - no request goes to another host, and no local request fails;
  - no console errors, no uncaught exceptions;
  - math is typeset (each math element holds a MathJax container, no MathJax error) and no raw TeX
    ($$, \\begin, \\frac, ...) is left in the text that a reader sees;
  - every image and animation loads (an animation's frame also advances), and each has a text
    alternative that says what it shows (not empty, not a file name);
  - the stored widgets render, every slider is visible and its handle moves, and each slider panel
    shows its note that the sliders need a kernel, right under its sliders;
  - the page shows exactly one search field or search button (the theme's navbar adds none);
  - served on 127.0.0.1, in a 1300 px wide window, axe-core (pinned in assets/package-lock.json,
    injected by the test, never loaded by the book) finds no critical or serious violation: every
    picture, animation frame and slider has a name, links have enough contrast, names match labels.
The generated practice pages (book/practice/exN-seed.html) get these served checks in test_practice.py,
on the phone; axe-core on the first of each family, after the reload that restores the answers typed.
A failing page is saved as a screenshot in _build/browser-failures/ (R2_BROWSER_FAILURES).
"""
from __future__ import annotations

import re
from pathlib import Path
from urllib.parse import unquote, urljoin

import pytest

from test_widths import PAGES as WIDTH_PAGES, WIDTHS, fits_its_column
from webtest import BOOK_HTML, OwnHostOnly, axe_source, one_practice_page_per_family

SKIP_DIRS = {"_static", "_sources", "_images", "_downloads", "vendor"}
LOAD_TIMEOUT_MS = 30_000
SETTLE_TIMEOUT_MS = 20_000
AXE_WIDTH = 1300  # px: the window in which axe-core checks each page
AXE_FAILS_ON = ("critical", "serious")


def book_pages(folder: Path) -> list[str]:
    """Every HTML page of the book, as paths relative to its folder (assets excluded)."""
    if not folder.is_dir():
        return []
    return sorted(
        p.relative_to(folder).as_posix() for p in folder.rglob("*.html")
        if not SKIP_DIRS & set(p.relative_to(folder).parts[:-1])
    )


PAGES = book_pages(BOOK_HTML)

# Raw TeX that a reader would see: delimiters, environments and common commands outside typeset math.
RAW_TEX = [
    re.compile(r"\$\$"),
    re.compile(r"\\(?:begin|end)\{"),
    re.compile(r"\\[()\[\]]"),
    re.compile(r"(?<![\w$])\$[^$\n]{0,200}?\\[A-Za-z]+[^$\n]{0,200}?\$"),
    re.compile(r"\\(?:frac|dfrac|dot|ddot|alpha|beta|gamma|delta|theta|omega|rho|tau|sigma|lambda|mu|"
               r"boldsymbol|mathbf|mathrm|operatorname|sum|int|partial|cdot|sqrt|left|right|top|quad|"
               r"qquad|mathcal|hat|tilde|bar|vec|pmatrix|bmatrix)(?![A-Za-z])"),
]

WAIT_FOR_MATH = """async () => {
  if (!document.querySelector('script[src*="mathjax"]')) return 'no-mathjax';
  const start = Date.now();
  while (!(window.MathJax && window.MathJax.startup && window.MathJax.startup.promise)) {
    if (Date.now() - start > %d) return 'mathjax-never-started';
    await new Promise(r => setTimeout(r, 50));
  }
  await window.MathJax.startup.promise;
  return 'ok';
}""" % SETTLE_TIMEOUT_MS

WIDGETS_RENDERED = """() => {
  const views = [...document.querySelectorAll('script[type="application/vnd.jupyter.widget-view+json"]')];
  return views.every(v => {
    const area = v.previousElementSibling;
    return area && area.classList.contains('widget-subarea') && area.querySelector('.jupyter-widgets');
  });
}"""

INSPECT = """() => {
  const visible = e => {
    const r = e.getBoundingClientRect(), s = getComputedStyle(e);
    return r.width > 0 && r.height > 0 && s.display !== 'none' && s.visibility !== 'hidden';
  };
  const describe = e => (e.getAttribute('src') || e.id || e.className || e.tagName).toString().slice(0, 120);
  const out = {};
  // math
  const maths = [...document.querySelectorAll('.math')];
  out.mathCount = maths.length;
  out.untypeset = maths.filter(e => !e.querySelector('mjx-container')).map(e => e.textContent.slice(0, 80));
  out.mathErrors = [...document.querySelectorAll('mjx-merror')].map(e => (e.getAttribute('data-mjx-error') || e.textContent).slice(0, 120));
  // the text a reader sees (code, scripts and typeset math left out)
  const skip = 'script, style, noscript, pre, code, textarea, mjx-container, .highlight, template';
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  const texts = [];
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    const parent = n.parentElement;
    if (!parent || parent.closest(skip)) continue;
    if (n.textContent.trim()) texts.push(n.textContent);
  }
  out.text = texts.join(' ');
  // images (widget images are blob: URLs, animation frames data: URLs)
  out.images = [...document.images].map(img => ({src: describe(img), ok: img.complete && img.naturalWidth > 0,
    alt: (img.getAttribute('alt') || img.getAttribute('title') || '').trim()}));
  // animations from FuncAnimation.to_jshtml()
  out.animations = [...document.querySelectorAll('.animation')].map(a => {
    const img = a.querySelector('img');
    return {id: describe(img || a), ok: !!img && img.complete && img.naturalWidth > 0,
            next: !!a.querySelector('button[onclick*="next_frame"]')};
  });
  // stored widgets
  const state = document.querySelector('script[type="application/vnd.jupyter.widget-state+json"]');
  out.hasWidgetState = !!state;
  out.sliderModels = 0;
  if (state) {
    const models = JSON.parse(state.textContent).state || {};
    out.sliderModels = Object.values(models).filter(m => /Slider(Model)?$/.test(m.model_name || '')).length;
  }
  const sliders = [...document.querySelectorAll('.widget-slider, .widget-hslider, .widget-vslider')];
  out.sliders = sliders.length;
  out.hiddenSliders = sliders.filter(s => !visible(s)).map(s => (s.querySelector('.widget-label') || s).textContent.trim());
  out.panels = [...document.querySelectorAll('.r2-panel')].map((p, i) => {
    const row = p.firstElementChild, note = p.querySelector(':scope > .r2-kernel-note');
    const readout = p.querySelector('.r2-readout');
    const res = {index: i, sliders: p.querySelectorAll('.widget-slider, .widget-hslider').length,
                 readout: !!readout && visible(readout) && readout.textContent.trim().length > 0,
                 note: !!note && visible(note), noteText: note ? note.textContent.trim() : '',
                 noteToAnimation: !!note && !!note.querySelector('a.r2-to-animation[href^="#"]') &&
                   !!document.getElementById(note.querySelector('a.r2-to-animation').getAttribute('href').slice(1))};
    if (note && row && visible(note)) {
      const gap = note.getBoundingClientRect().top - row.getBoundingClientRect().bottom;
      res.noteNextToSliders = gap >= -1 && gap < 40;
    }
    return res;
  });
  out.looseSliders = sliders.filter(s => !s.closest('.r2-panel')).map(s => {
    const output = s.closest('.cell_output') || document.body;
    const note = output.querySelector('.r2-kernel-note-generic');
    return {label: (s.querySelector('.widget-label') || s).textContent.trim(), note: !!note && visible(note)};
  });
  return out;
}"""


# Search fields and buttons that a reader sees (the theme's search dialog is closed, so its field is hidden).
VISIBLE_SEARCH = """() => [...document.querySelectorAll(
    'input[type=search], .search-button-field, button.search-button, .bd-search')].filter(e => {
  const r = e.getBoundingClientRect(), s = getComputedStyle(e);
  return r.width > 0 && r.height > 0 && s.visibility !== 'hidden' && !e.closest('dialog:not([open])') &&
    !(e.matches('input') && e.closest('.bd-search, .search-button-field'));
}).map(e => e.outerHTML.slice(0, 100))"""

RUN_AXE = """async (fails) => {
  const result = await axe.run(document, {resultTypes: ['violations']});
  return result.violations.filter(v => fails.includes(v.impact)).map(v => ({
    id: v.id, impact: v.impact, help: v.help,
    nodes: v.nodes.map(n => n.target.join(' ') + ': ' + (n.failureSummary || '').replace(/\\s+/g, ' ').slice(0, 240))}));
}"""


def open_page(browser, url: str, allowed_origin: str | None, viewport: tuple[int, int] = (1280, 900)):
    """A fresh page that records blocked hosts, failing local requests, console errors and exceptions."""
    context = browser.new_context(viewport={"width": viewport[0], "height": viewport[1]})
    guard = OwnHostOnly(allowed_origin)
    context.route("**/*", guard)
    page = context.new_page()
    problems: list[str] = []
    page.on("console", lambda m: m.type == "error" and problems.append(f"console error: {m.text}"))
    page.on("pageerror", lambda e: problems.append(f"uncaught exception: {e}"))
    # A request the browser aborts itself (a reload or a navigation while MathJax's fonts still load:
    # net::ERR_ABORTED) is not a missing file; a missing one is an HTTP 404, or ERR_FILE_NOT_FOUND on file://.
    page.on("requestfailed", lambda r: guard.is_own(r.url) and "ERR_ABORTED" not in str(r.failure) and problems.append(
        f"local request failed: {r.url} ({r.failure})"))
    page.on("response", lambda r: r.status >= 400 and problems.append(f"HTTP {r.status}: {r.url}"))
    target = redirect_target(url)
    page.goto(url, wait_until="commit" if target else "load", timeout=LOAD_TIMEOUT_MS)
    if target:  # index.html only redirects to the first page: wait for that one
        page.wait_for_url(target, wait_until="load", timeout=LOAD_TIMEOUT_MS)
    return context, page, guard, problems


def redirect_target(url: str) -> str | None:
    """The URL that a page's <meta http-equiv="refresh"> leads to, if the page is such a redirect."""
    relative = url.split("://", 1)[1].split("/", 1)[1] if url.startswith("http") else None
    path = BOOK_HTML / relative if relative is not None else Path(unquote(url.removeprefix("file://")))
    match = re.search(r'<meta http-equiv="refresh" content="\d+;\s*url=([^"]+)"', path.read_text(), re.IGNORECASE)
    return urljoin(url, match.group(1)) if match else None


def settle(page, problems: list[str]):
    """Wait for MathJax's typesetting, the widget manager's rendering and every image."""
    state = page.evaluate(WAIT_FOR_MATH)
    if state == "mathjax-never-started":
        problems.append("MathJax is on the page but never started")
    if page.query_selector('script[type="application/vnd.jupyter.widget-state+json"]'):
        try:
            page.wait_for_function(WIDGETS_RENDERED, timeout=SETTLE_TIMEOUT_MS)
        except Exception:  # noqa: BLE001 (reported as a problem of the page)
            problems.append("the stored widgets did not render")
        page.evaluate(WAIT_FOR_MATH)  # widget labels are typeset after they render
    page.evaluate("() => document.querySelectorAll('img[loading=lazy]').forEach(i => i.loading = 'eager')")
    try:
        page.wait_for_function("() => [...document.images].every(i => i.complete)", timeout=SETTLE_TIMEOUT_MS)
    except Exception:  # noqa: BLE001
        pass  # the images still loading are reported by inspect()
    page.wait_for_timeout(200)  # late console errors


def says_what_it_shows(alt: str) -> bool:
    """An image's text alternative is a description: words, not empty and not a file name (myst-nb's default)."""
    return len(alt.split()) >= 3 and not re.search(r"\.(png|svg|jpe?g|gif)$", alt, re.IGNORECASE)


def raw_tex(text: str) -> list[str]:
    found = []
    for pattern in RAW_TEX:
        for match in pattern.finditer(text):
            start, end = max(match.start() - 30, 0), min(match.end() + 30, len(text))
            found.append(f"raw TeX {match.group(0)[:40]!r} in: ...{text[start:end]}...")
    return found[:10]


def inspect(page) -> list[str]:
    info = page.evaluate(INSPECT)
    problems = [f"math not typeset: {t!r}" for t in info["untypeset"][:10]]
    problems += [f"MathJax error: {e}" for e in info["mathErrors"][:10]]
    problems += raw_tex(info["text"])
    problems += [f"image did not load: {img['src']}" for img in info["images"] if not img["ok"]]
    problems += [f"image without a text alternative that says what it shows: {img['src']} (alt {img['alt']!r})"
                 for img in info["images"] if not says_what_it_shows(img["alt"])]
    problems += [f"animation frame did not load: {a['id']}" for a in info["animations"] if not a["ok"]]
    if info["sliderModels"] and not info["sliders"]:
        problems.append(f"{info['sliderModels']} stored slider model(s) but no slider rendered")
    problems += [f"slider not visible: {label!r}" for label in info["hiddenSliders"]]
    for panel in info["panels"]:
        if not panel["sliders"]:
            problems.append(f"panel {panel['index']}: no slider rendered")
        if not panel["readout"]:
            problems.append(f"panel {panel['index']}: readout (.r2-readout) missing, hidden or empty")
        if not panel["note"]:
            problems.append(f"panel {panel['index']}: the kernel note (.r2-kernel-note) is not shown")
        else:
            if not panel.get("noteNextToSliders"):
                problems.append(f"panel {panel['index']}: the kernel note is not right under the sliders")
            if "make lab" not in panel["noteText"]:
                problems.append(f"panel {panel['index']}: the kernel note does not point to the live options (make lab)")
            if info["animations"] and not panel["noteToAnimation"]:
                problems.append(f"panel {panel['index']}: the kernel note does not link to the page's animation")
            if not info["animations"] and "animation" in panel["noteText"].lower():
                problems.append(f"panel {panel['index']}: the kernel note points to an animation, the page has none")
    problems += [f"slider {s['label']!r} outside a panel has no kernel note" for s in info["looseSliders"]
                 if not s["note"]]
    return problems, info


def check_interaction(page, info) -> list[str]:
    """The first slider's handle moves with the keyboard; the first animation advances a frame."""
    problems = []
    if info["sliders"]:
        slider = page.locator(".widget-slider, .widget-hslider").first
        position = """s => [s.querySelector('.noUi-origin').style.transform,
                             (s.querySelector('.widget-readout') || {}).textContent]"""
        before = slider.evaluate(position)
        handle = slider.locator(".noUi-handle").first
        for key in ("ArrowRight", "ArrowLeft"):  # left when the handle is at its maximum already
            handle.press(key)
            page.wait_for_timeout(100)
            if slider.evaluate(position) != before:
                break
        else:
            problems.append(f"the first slider's handle does not move with the arrow keys (stays at {before})")
    if info["animations"] and info["animations"][0]["next"]:
        animation = page.locator(".animation").first
        frame = animation.locator("img").first
        before = frame.get_attribute("src")
        animation.locator('button[onclick*="next_frame"]').click()
        page.wait_for_timeout(100)
        if frame.get_attribute("src") == before:
            problems.append("the first animation does not advance to its next frame")
    return problems


def one_search_field(page) -> list[str]:
    found = page.evaluate(VISIBLE_SEARCH)
    return [] if len(found) == 1 else [f"{len(found)} visible search fields or buttons, not one: {found}"]


def accessibility(page) -> list[str]:
    """axe-core's critical and serious violations in a window AXE_WIDTH px wide, one line per element."""
    page.set_viewport_size({"width": AXE_WIDTH, "height": 900})
    page.wait_for_timeout(100)
    page.add_script_tag(content=axe_source())
    problems = []
    for v in page.evaluate(RUN_AXE, list(AXE_FAILS_ON)):
        problems.append(f"axe {v['impact']} {v['id']} ({v['help']}) on {len(v['nodes'])} element(s):")
        problems += [f"    {node}" for node in v["nodes"][:12]]
    return problems


def served_problems(page, guard, problems: list[str], axe: bool = False) -> list[str]:
    """What is wrong with the page loaded in ``page`` (its guard and console problems recorded by
    open_page): math, images, widgets, the search field, the first slider and animation, axe-core."""
    settle(page, problems)
    found, info = inspect(page)
    problems = problems + found
    problems += one_search_field(page)
    problems += check_interaction(page, info)
    if axe:
        problems += accessibility(page)
    problems += [f"request to another host (blocked): {u}" for u in guard.blocked]
    return list(dict.fromkeys(problems))


def fail_with_screenshot(page, url: str, problems: list[str], screenshot: Path) -> None:
    screenshot.parent.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(screenshot), full_page=True)
    pytest.fail(f"{url}: {len(problems)} problem(s) (screenshot: {screenshot})\n  " + "\n  ".join(problems),
                pytrace=False)


def check_page(browser, url: str, allowed_origin: str | None, screenshot: Path, axe: bool = False,
               width: str | None = None, page_path: str | None = None) -> None:
    """The checks of a page, opened at ``width`` (one of test_widths.WIDTHS) and first measured there as
    test_widths measures when it is a content page (``page_path`` in test_widths.PAGES); any other page
    (the search page, the index, a redirect) in a 1300 px window."""
    measured = width is not None and page_path in WIDTH_PAGES
    context, page, guard, problems = open_page(browser, url, allowed_origin,
                                               viewport=WIDTHS[width if measured else "window-1300"])
    try:
        if measured:
            fits_its_column(page, page_path, width, screenshot.parent)
        found = served_problems(page, guard, problems, axe)
        if found:
            fail_with_screenshot(page, url, found, screenshot)
    finally:
        context.close()


def screenshot_name(page_path: str, mode: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", page_path.removesuffix(".html")) + f"-{mode}.png"


def test_the_book_has_pages(book_html):
    assert PAGES, f"no HTML pages found in {book_html}"
    assert "index.html" in PAGES


PRACTICE_PAGE = re.compile(r"book/practice/ex\d+-\d+\.html")


# The generated practice pages get these served checks in test_practice, in its load on the phone (axe-core
# on the first of each family, in its reload). Served, a page is opened in a 1300 px window, and from the disk on a 390 px phone: each load is also
# test_widths' measurement at that width (a page load less for each, 44 in all).
SERVED = [p for p in PAGES if not PRACTICE_PAGE.fullmatch(p)]
AS_A_FILE = one_practice_page_per_family(PAGES)


@pytest.mark.parametrize("page_path", SERVED)
def test_page_served_on_localhost(page_path, book_server, browser, failures_dir):
    check_page(browser, f"{book_server.url}/{page_path}", book_server.url,
               failures_dir / screenshot_name(page_path, "http"), axe=True, width="window-1300", page_path=page_path)


@pytest.mark.parametrize("page_path", AS_A_FILE)
def test_page_opened_as_a_file(page_path, book_html, browser, failures_dir):
    check_page(browser, (book_html / page_path).as_uri(), None, failures_dir / screenshot_name(page_path, "file"),
               width="phone-390", page_path=page_path)
