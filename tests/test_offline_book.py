"""The Sphinx extension that keeps the built book's pages on the book's own files (src/offline_book)."""
from matplotlib import _animation_data
from sphinx.builders.html._assets import _JavaScript

from offline_book import strip_cdn_font_awesome, unique_scripts


def test_the_animation_template_loses_its_cdn_stylesheet_and_keeps_its_script():
    # matplotlib's own to_jshtml() template, as it is embedded in a notebook output
    html = _animation_data.JS_INCLUDE + '<div class="animation"><img id="_anim_img1"></div>'
    assert "maxcdn.bootstrapcdn.com" in html
    stripped = strip_cdn_font_awesome(html)
    assert "bootstrapcdn" not in stripped and "<link" not in stripped
    assert '<script language="javascript">' in stripped
    assert stripped.endswith('<div class="animation"><img id="_anim_img1"></div>')


def test_other_links_are_left_alone():
    html = '<link rel="stylesheet" href="../_static/r2-offline.css"><p>font-awesome</p>'
    assert strip_cdn_font_awesome(html) == html


def test_an_inline_script_registered_twice_is_kept_once_in_order():
    thebe = 'const THEBE_JS_URL = "x"'
    scripts = [_JavaScript("_static/a.js"), _JavaScript(None, body=thebe), _JavaScript("_static/b.js"),
               _JavaScript("", body=thebe, priority=501), _JavaScript("_static/a.js", defer="defer")]
    kept = unique_scripts(scripts)
    assert [s.filename for s in kept] == ["_static/a.js", None, "_static/b.js", "_static/a.js"]
    assert kept[3].attributes == {"defer": "defer"}
