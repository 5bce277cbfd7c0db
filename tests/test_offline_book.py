"""The Sphinx extension that keeps the built book's pages on the book's own files (src/offline_book)."""
from sphinx.builders.html._assets import _JavaScript

from offline_book import unique_scripts


def test_an_inline_script_registered_twice_is_kept_once_in_order():
    thebe = 'const THEBE_JS_URL = "x"'
    scripts = [_JavaScript("_static/a.js"), _JavaScript(None, body=thebe), _JavaScript("_static/b.js"),
               _JavaScript("", body=thebe, priority=501), _JavaScript("_static/a.js", defer="defer")]
    kept = unique_scripts(scripts)
    assert [s.filename for s in kept] == ["_static/a.js", None, "_static/b.js", "_static/a.js"]
    assert kept[3].attributes == {"defer": "defer"}
