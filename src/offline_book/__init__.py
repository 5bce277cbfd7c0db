"""Sphinx extension: keep every page of the built book on the book's own files (issue 7).

sphinx-thebe registers its inline configuration script twice, so every page throws "Identifier
'THEBE_JS_URL' has already been declared". Identical scripts are kept once.

MathJax, require.js and the widget manager are served from the book itself by configuration
(``mathjax_path``, ``nb_ipywidgets_js`` and ``html_extra_path`` in _config.yml). matplotlib's animation
player needs no CDN either: the notebooks show it through ``helpers.ui.animation.animation_html``,
which drops its Font Awesome link and draws its icons inline, in the book and in JupyterLab alike
(this extension used to drop that link at build time; the browser tests fail on any request to another
host, so a raw ``to_jshtml()`` would be caught).
"""
from __future__ import annotations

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
    if "script_files" in context:
        context["script_files"] = unique_scripts(list(context["script_files"]))


def setup(app):
    app.connect("html-page-context", on_html_page_context)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
