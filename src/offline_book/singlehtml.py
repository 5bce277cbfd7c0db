"""Sphinx extension for the one-page build of the book that ``make book-pdf`` prints (``--builder singlehtml``).

Sphinx looks up a node's HTML visitor by the builder's name first and falls back to its format
(``html``) only when no extension registered a visitor for that name at all. sphinx-exercise
registers ``singlehtml`` visitors, so the fallback is gone, and sphinx-proof, which registers only
``html`` ones, fails the build ("unknown node type: theorem_node"). This extension gives the
``singlehtml`` builder every ``html`` visitor that it lacks, the same functions, so the one page is
written exactly as the pages of ``make book`` are.
"""
from __future__ import annotations


def inherit_html_visitors(app) -> None:
    """Copy the ``html`` visitors that ``singlehtml`` lacks (an explicit ``singlehtml`` one wins)."""
    handlers = app.registry.translation_handlers
    single = handlers.setdefault("singlehtml", {})
    for node, pair in handlers.get("html", {}).items():
        single.setdefault(node, pair)


def setup(app):
    app.connect("builder-inited", inherit_html_visitors)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
