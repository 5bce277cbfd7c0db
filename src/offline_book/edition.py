"""Sphinx extension: one source for the two editions of the book, the full one and the practice one.

``make book-practice`` builds the book with ``book_edition: practice`` (scripts/book_config.py), which
leaves the worked notebooks and the corrections out of the table of contents. A page that stays in
both editions must then not link to a page that is left out (under ``-W`` a broken link fails the
build). Two markups keep such links to the full book:

* a block in ``:::{only} not practice`` (or ``:::{only} practice``): Sphinx's own ``only`` directive,
  with the tag ``practice`` set in the practice edition. Its blocks are resolved as soon as a page is
  read, before any link in them is looked up, so a link inside a block of the other edition is
  never looked for;
* the role ``{worked}`../notebooks/ex1_moving_frames```: a ``{doc}`` link in the full book, and
  the words *the full book* in the practice edition, for one cell of a table or a few words inline.
"""
from __future__ import annotations

from docutils import nodes
from sphinx.util.docutils import SphinxRole
from sphinx.util.nodes import process_only_nodes

EDITIONS = ("full", "practice")
PRACTICE_TEXT = "the full book"


def is_practice(config) -> bool:
    return config.book_edition == "practice"


def check_edition(app, config):
    if config.book_edition not in EDITIONS:
        raise ValueError(f"book_edition must be one of {EDITIONS}, got {config.book_edition!r}")
    if is_practice(config):
        app.tags.add("practice")


def resolve_only_blocks(app, doctree):
    """Keep only the ``only`` blocks of this edition, before links and titles are collected."""
    process_only_nodes(doctree, app.tags)


class WorkedRole(SphinxRole):
    """``{worked}`target``: a ``{doc}`` link to a page of the full book only."""

    def run(self):
        if is_practice(self.config):
            return [nodes.inline(self.rawtext, PRACTICE_TEXT, classes=["r2-full-book-only"])], []
        doc_role = self.env.get_domain("std").roles["doc"]
        return doc_role("std:doc", self.rawtext, self.text, self.lineno, self.inliner, self.options, self.content)


def setup(app):
    app.add_config_value("book_edition", "full", "env", [str])
    app.connect("config-inited", check_edition)
    # before Sphinx's own collectors of titles and table-of-contents entries (priority 500)
    app.connect("doctree-read", resolve_only_blocks, priority=100)
    app.add_role("worked", WorkedRole())
    return {"parallel_read_safe": True, "parallel_write_safe": True}
