"""Sphinx extension: keep every page of the built book on the book's own files (issue 7).

Two things that Jupyter Book 1 and matplotlib put on pages do not fit a self-contained book:

* matplotlib's ``FuncAnimation.to_jshtml()`` output links Font Awesome 4 from a CDN (for its
  play/pause icons). The link is removed from the page body: the theme's own bundled Font Awesome
  draws the same ``fa fa-*`` icons.
* sphinx-thebe registers its inline configuration script twice, so every page throws
  "Identifier 'THEBE_JS_URL' has already been declared". Identical scripts are kept once.

MathJax, require.js and the widget manager are served from the book itself by configuration
(``mathjax_path``, ``nb_ipywidgets_js`` and ``html_extra_path`` in _config.yml).
"""
from __future__ import annotations

import re

# <link rel="stylesheet" href="https://…font-awesome….css"> (the to_jshtml template spans two lines)
CDN_FONT_AWESOME = re.compile(r"<link\b[^>]*\bhref=\"https?://[^\"]*font-awesome[^\"]*\"[^>]*>\s*", re.IGNORECASE)


def strip_cdn_font_awesome(body: str) -> str:
    """The page body without stylesheet links to a Font Awesome CDN."""
    return CDN_FONT_AWESOME.sub("", body)


def _script_key(script) -> tuple:
    attributes = getattr(script, "attributes", {}) or {}
    filename = getattr(script, "filename", str(script)) or None  # an inline script: None or ""
    return (filename, tuple(sorted((k, str(v)) for k, v in attributes.items())))


def unique_scripts(scripts: list) -> list:
    """The scripts in order, each identical one (same file, attributes and body; any priority) kept once."""
    seen, kept = set(), []
    for script in scripts:
        key = _script_key(script)
        if key not in seen:
            seen.add(key)
            kept.append(script)
    return kept


def on_html_page_context(app, pagename, templatename, context, doctree):
    if "body" in context:
        context["body"] = strip_cdn_font_awesome(context["body"])
    if "script_files" in context:
        context["script_files"] = unique_scripts(list(context["script_files"]))


def setup(app):
    app.connect("html-page-context", on_html_page_context)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
