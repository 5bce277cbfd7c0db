"""Markdown with math to HTML: the one renderer of a variant's statement and solution text.

A variant's ``statement`` and ``solution`` are Markdown (CommonMark with tables) with ``$...$`` and
``$$...$$`` math, as MyST writes it. ``markdown_html`` turns them into an HTML fragment in which every
formula is left as TeX between MathJax's own delimiters, ``\\(...\\)`` inline and ``\\[...\\]``
displayed (HTML-escaped), so that a page that loads MathJax typesets it. Top-level ``\\begin{align}``
blocks (MyST's amsmath extension) are passed through for MathJax as well.

``html_page`` wraps a fragment into a whole page that loads MathJax from a local path (never a CDN).
"""
from __future__ import annotations

import html
from functools import lru_cache

from markdown_it import MarkdownIt
from mdit_py_plugins.amsmath import amsmath_plugin
from mdit_py_plugins.dollarmath import dollarmath_plugin


def _tex(content: str, display: bool) -> str:
    """The TeX between MathJax's delimiters, HTML-escaped."""
    tex = html.escape(content.strip(), quote=False)
    return f"\\[{tex}\\]" if display else f"\\({tex}\\)"


@lru_cache(maxsize=1)
def _parser() -> MarkdownIt:
    md = MarkdownIt("commonmark", {"html": False}).enable("table")
    md.use(dollarmath_plugin, double_inline=True, allow_labels=False)
    md.use(amsmath_plugin)
    # Each formula wrapped once: $...$ in a span, $$...$$ inside a paragraph in a span too (a <div>
    # may not sit in a <p>), a $$...$$ block (its own paragraph) in a div.
    wrap = {"math_inline": ('<span class="math inline">', False, "</span>"),
            "math_inline_double": ('<span class="math display">', True, "</span>"),
            "math_block": ('<div class="math display">', True, "</div>\n")}
    for rule, (start, display, end) in wrap.items():
        md.add_render_rule(rule, lambda self, tokens, idx, options, env, start=start, display=display, end=end:
                           start + _tex(tokens[idx].content, display) + end)
    return md


def markdown_html(text: str) -> str:
    """The HTML fragment of Markdown ``text``; its math stays TeX, between ``\\(..\\)`` / ``\\[..\\]``."""
    if not isinstance(text, str):
        raise ValueError(f"text must be a str of Markdown, got {type(text).__name__}")
    return _parser().render(text)


#: MathJax 3 configuration of the pages: TeX in, CommonHTML out, no context menu (nothing to load
#: on demand beyond the fonts), and the \bm macro of the book's notation. MathJax 3 (3.2.2 here) does
#: not break long formulas: the text splits long sums into aligned lines at whole terms
#: (``helpers.ui.latex.split_lines``). Once the page is typeset, a display still a little wider than
#: its column is scaled down to fit, but never below ``MIN_MATH_SCALE`` of the text size (it used to go
#: down to 50 %, which printed T_3 of exam 2025 at 64 %); beyond that it scrolls on screen and the
#: print test fails. ``MathJax.startup.promise`` resolves after that, so a printer that waits for it
#: prints the fitted page.
MIN_MATH_SCALE = 0.85
#: The fit-to-column step, as a JavaScript function of the smallest font size allowed (in % of the text's):
#: each displayed formula wider than its box is scaled down to fit, but not below that size. The pages
#: run it once MathJax has typeset them; the book's printer (scripts/book_pdf.py) runs it on the book.
FIT_DISPLAYS_JS = """function (minPercent) {
  document.querySelectorAll('mjx-container[display="true"]').forEach(function (box) {
    var math = box.querySelector('mjx-math'), room = Math.min(box.clientWidth, box.parentElement.clientWidth);
    if (!math || math.offsetWidth <= room) return;
    var base = parseFloat(box.style.fontSize) || 100;
    box.style.fontSize = Math.max(minPercent, base * 0.98 * room / math.offsetWidth).toFixed(1) + '%';
  });
}"""
MATHJAX_CONFIG = r"""window.MathJax = {
  tex: {inlineMath: [['\\(', '\\)']], displayMath: [['\\[', '\\]']], processEscapes: false,
        macros: {bm: ['\\boldsymbol{#1}', 1]}},
  options: {enableMenu: false, renderActions: {assistiveMml: []}},
  startup: {pageReady: function () {
    return MathJax.startup.defaultPageReady().then(function () { (FIT)(MIN_SCALE_PERCENT); });
  }}
};""".replace("FIT", FIT_DISPLAYS_JS).replace("MIN_SCALE_PERCENT", str(round(100 * MIN_MATH_SCALE)))

PAGE_CSS = """body { font-family: "DejaVu Serif", Georgia, serif; max-width: 48rem; margin: 1.5rem auto;
  padding: 0 1rem; line-height: 1.45; color: #111; }
h1 { font-size: 1.6rem; } h2 { font-size: 1.3rem; border-bottom: 1px solid #999; margin-top: 2rem; }
table { border-collapse: collapse; margin: 0.6rem 0; } th, td { border: 1px solid #888; padding: 0.2rem 0.6rem; }
figure { margin: 1rem 0; text-align: center; } figure img { max-width: 100%; max-height: 16rem; }
figcaption { font-size: 0.9rem; color: #333; } .math.display { display: block; overflow-x: auto; }
table.answers { width: 100%; } table.answers td.value code { overflow-wrap: anywhere; }
tr { break-inside: avoid; }
.exercise { break-inside: auto; } .exercise + .exercise { break-before: page; }
@page { size: A4; margin: 18mm 16mm; }
@media print { body { max-width: none; margin: 0; padding: 0; }
  .math.display { overflow-x: visible; } }
"""


def html_page(title: str, body: str, mathjax_src: str, lang: str = "en") -> str:
    """A whole HTML page around the fragment ``body``, loading MathJax from the local ``mathjax_src``."""
    if "://" in mathjax_src or mathjax_src.startswith("//"):
        raise ValueError(f"mathjax_src must be a local path, got {mathjax_src!r}")
    return (f'<!DOCTYPE html>\n<html lang="{lang}">\n<head>\n<meta charset="utf-8">\n'
            f"<title>{html.escape(title)}</title>\n<style>\n{PAGE_CSS}</style>\n"
            f"<script>\n{MATHJAX_CONFIG}\n</script>\n"
            f'<script id="MathJax-script" src="{html.escape(mathjax_src)}"></script>\n'
            f"</head>\n<body>\n{body}</body>\n</html>\n")
