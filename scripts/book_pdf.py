"""Print the whole book to one PDF (``make book-pdf``; ``EDITION=practice`` for the practice edition).

``make book-pdf`` first builds the book as one page (Jupyter Book's ``--builder singlehtml``, with the
config of ``scripts/book_config.py --pdf``); this script then

1. makes that page printable, as ``robotics2-book.html`` next to it (at the build's root, where its
   relative links to ``_static/``, ``_images/`` and ``vendor/`` resolve): each stored slider panel
   (a ``widget-view+json`` script, which the one-page build leaves without its widget state and
   which no printer could move anyway) becomes its current picture, its readout, the slider values
   and a line saying that the live version is in the notebook. The widget state is read from the
   notebooks' own metadata, where ``make execute`` stored it;
2. prints it with the exams' printer (``helpers.publish.pdf``: Debian's headless Chromium under
   Playwright, every non-local request refused, after MathJax has typeset every formula; a display a
   little too wide is then fitted to the column, never below 85 % of the text size, as on the exam
   pages), with the
   book's print styles (``book_print.css``: no sidebars or buttons, solutions unfolded, each chapter
   on a new page) and the page numbers at the foot of every page.

The page's own "Contents" (the root page's table of contents, which the one-page build writes as a
list of links to the chapters and sections) is the PDF's table of contents; its links work in the PDF.
"""
from __future__ import annotations

import argparse
import html
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from helpers.publish.pdf import browser, formula_boxes, open_offline, save_pdf  # noqa: E402
from helpers.publish.render import FIT_DISPLAYS_JS, MIN_MATH_SCALE  # noqa: E402
from helpers.ui.latex import split_inline, split_tex  # noqa: E402

#: The whole book typesets in about 100 s on the 2-core machine; this leaves room for a busy one.
TIMEOUT_MS = 600_000
PRINT_CSS = Path(__file__).with_name("book_print.css")
#: A displayed formula of the one-page build: MyST's ``$$`` and a notebook's text/latex output.
DISPLAY_MATH = re.compile(r'(<div class="(?:output text_latex )?math notranslate nohighlight">\s*)\\\[(.*?)\\\](\s*</div>)', re.S)
#: A table wider than the text column (its cells hold formulas, which cannot wrap) is printed in a smaller
#: font, just small enough to fit and never below ``minPercent`` of the text size (the formula report then
#: counts its formulas at that size); one that still does not fit is left for the report to show.
FIT_TABLES_JS = """function (minPercent) {
  const column = (document.querySelector('article') || document.body).clientWidth;
  document.querySelectorAll('article table').forEach(function (table) {
    for (let k = 0; k < 4 && table.scrollWidth > column; k++) {
      const size = parseFloat(table.style.fontSize) || 100;
      if (size <= minPercent) break;
      table.style.fontSize = Math.max(minPercent, size * 0.98 * column / table.scrollWidth).toFixed(1) + '%';
    }
  });
}"""
#: An inline formula of the one-page build (MyST's ``$...$``).
INLINE_MATH = re.compile(r'<span class="math notranslate nohighlight">\\\((.*?)\\\)</span>', re.S)
WIDGET_VIEW = re.compile(r'<script type="application/vnd\.jupyter\.widget-view\+json">(\{.*?\})</script>', re.S)
PRINTABLE = "robotics2-book.html"
STATE_KEY = "application/vnd.jupyter.widget-state+json"
SLIDERS = ("FloatSliderModel", "IntSliderModel", "SelectionSliderModel", "FloatLogSliderModel")
LIVE_LINE = ("This is the panel's stored picture. The live version, with sliders that recompute it, is in the "
             "notebook <code>{notebook}</code>: run it with <code>make lab</code>.")


def widget_states(notebooks) -> dict[str, tuple[str, dict]]:
    """Every stored widget model of the notebooks, by model id: (the notebook's path, the model)."""
    models = {}
    for path in map(Path, notebooks):
        metadata = json.loads(path.read_text(encoding="utf-8")).get("metadata", {})
        state = metadata.get("widgets", {}).get(STATE_KEY, {}).get("state", {})
        for model_id, model in state.items():
            models[model_id] = (path, model)
    return models


def _descendants(model_id: str, models: dict) -> list[dict]:
    """The model ``model_id`` and every model below it (``children``), depth first, in order."""
    if model_id not in models:
        return []
    model = models[model_id][1]
    out = [model]
    for child in model.get("state", {}).get("children", []):
        out += _descendants(child.removeprefix("IPY_MODEL_"), models)
    return out


def _slider_text(model: dict) -> str:
    state = model["state"]
    value = state.get("value")
    if isinstance(value, float):
        value = f"{value:.4g}"
    return f"{html.escape(str(state.get('description', '')).rstrip(': '))} = {html.escape(str(value))}"


def panel_figure(model_id: str, models: dict, root: Path = ROOT) -> str:
    """The printed stand-in of the stored widget ``model_id``: its picture (the panel's ``PanelImage``, with
    its alt text), its readout, its slider values and the line that points to the live notebook."""
    if model_id not in models:
        raise ValueError(f"widget {model_id} is not in any notebook's stored widget state: re-run `make execute`")
    notebook = models[model_id][0]
    try:
        notebook = notebook.resolve().relative_to(root)
    except ValueError:
        pass
    parts = []
    tree = _descendants(model_id, models)
    for model in tree:
        name, state = model["model_name"], model.get("state", {})
        if name == "ImageModel":
            data = next((b["data"] for b in model.get("buffers", []) if b.get("path") == ["value"]), None)
            if data:
                fmt = html.escape(state.get("format", "png"))
                alt = html.escape(state.get("tooltip") or "The panel's picture")
                parts.append(f'<img src="data:image/{fmt};base64,{data}" alt="{alt}">')
        elif name == "HTMLModel" and "r2-readout" in state.get("_dom_classes", []):
            parts.append(f'<div class="r2-print-readout">{state.get("value", "")}</div>')
    sliders = [_slider_text(m) for m in tree if m["model_name"] in SLIDERS]
    if sliders:
        parts.append(f'<p class="r2-print-values">Shown for {", ".join(sliders)}.</p>')
    parts.append(f'<p class="r2-print-live">{LIVE_LINE.format(notebook=html.escape(str(notebook)))}</p>')
    return '<figure class="r2-print-panel">' + "".join(parts) + "</figure>"


def _broken(escaped_tex: str) -> str:
    """A displayed formula of the page (HTML-escaped TeX) broken into lines where it is too wide for paper."""
    return html.escape(split_tex(html.unescape(escaped_tex)), quote=False)


def _inline_pieces(escaped_tex: str) -> str:
    """An inline formula of the page (HTML-escaped TeX) as consecutive inline formulas, cut between its
    top-level relations where it is too wide for a line of paper (``split_inline``), so the sentence can
    wrap there."""
    pieces = split_inline(html.unescape(escaped_tex))
    if len(pieces) == 1:
        return f'<span class="math notranslate nohighlight">\\({escaped_tex}\\)</span>'
    return " ".join(f'<span class="math notranslate nohighlight">\\({html.escape(p, quote=False)}\\)</span>'
                    for p in pieces)


def printable(page: str, models: dict) -> str:
    """The one-page book for print: every displayed formula too wide for the A4 column broken into lines
    (``helpers.ui.latex.split_tex``: the book's pages and the notebooks' stored outputs are written for a
    screen, where a long formula scrolls in its box), every long inline formula cut between its relations
    into consecutive ones (``split_inline``), every stored widget view replaced by ``panel_figure``,
    and no search script (the one-page build has no index for it, and paper cannot be searched)."""
    page = page.replace('<script src="searchindex.js"></script>', "")  # the one-page build writes no search index
    page = DISPLAY_MATH.sub(lambda m: m.group(1) + r"\[" + _broken(m.group(2)) + r"\]" + m.group(3), page)
    page = INLINE_MATH.sub(lambda m: _inline_pieces(m.group(1)), page)
    return WIDGET_VIEW.sub(lambda m: panel_figure(json.loads(m.group(1))["model_id"], models), page)


def single_page(build: Path) -> Path:
    """The page that ``--builder singlehtml`` wrote in ``build`` (its root document's page)."""
    pages = sorted(p for p in build.rglob("*.html") if p.name not in ("index.html", PRINTABLE) and "_static" not in p.parts)
    if len(pages) != 1:
        raise SystemExit(f"{build}: expected the one page of a singlehtml build, found {[str(p) for p in pages]}")
    return pages[0]


def print_book(build: Path, out: Path, notebooks, check_formulas: bool = True) -> dict:
    """Write ``build``/robotics2-book.html and print it to ``out``; what was printed, for the summary."""
    source = single_page(build)
    target = build / PRINTABLE
    text = printable(source.read_text(encoding="utf-8"), widget_states(notebooks))
    css = PRINT_CSS.read_text(encoding="utf-8")
    text = text.replace("</head>", f'<style id="r2-print">\n{css}</style>\n</head>', 1)
    target.write_text(text, encoding="utf-8")
    out.parent.mkdir(parents=True, exist_ok=True)
    with browser() as chromium:
        problems: list[str] = []
        page = open_offline(chromium, target, problems, timeout_ms=TIMEOUT_MS)
        if problems:
            raise SystemExit(f"{target}: " + "; ".join(problems[:10]))
        page.evaluate(f"({FIT_TABLES_JS})({round(100 * MIN_MATH_SCALE)})")
        page.evaluate(f"({FIT_DISPLAYS_JS})({round(100 * MIN_MATH_SCALE)})")  # as the exam pages do, down to 85 %
        boxes = formula_boxes(page) if check_formulas else []
        save_pdf(page, out, page_numbers=True)
    return {"page": target, "pdf": out, "formulas": boxes}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", required=True, help="the singlehtml build folder (holds _static/ and the page)")
    parser.add_argument("--out", required=True, help="the PDF to write")
    parser.add_argument("--report", help="a JSON file for every formula as printed (helpers.publish.pdf.formula_boxes)")
    parser.add_argument("--notebooks", nargs="*", default=sorted(map(str, (ROOT / "notebooks").glob("*.ipynb"))))
    args = parser.parse_args(argv)
    result = print_book(Path(args.build), Path(args.out), args.notebooks)
    if args.report:
        Path(args.report).write_text(json.dumps(result["formulas"], indent=0, ensure_ascii=False), encoding="utf-8")
    wide = [b for b in result["formulas"] if b["overflow"] > 0.5]
    small = [b for b in result["formulas"] if b["scale"] < 0.85]
    print(f"wrote {result['pdf']} ({len(result['formulas'])} formulas; {len(wide)} wider than the column, "
          f"{len(small)} below 85 % of the text size)")


if __name__ == "__main__":
    main()
