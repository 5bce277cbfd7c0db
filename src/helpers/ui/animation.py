"""matplotlib animations as a self-contained, accessible HTML player: ``animation_html(anim, alt, label)``.

``FuncAnimation.to_jshtml()`` embeds every frame as a PNG data URL in a small JavaScript player. As it
comes from matplotlib, the player

* links Font Awesome 4 from a CDN (maxcdn) for the icons of its buttons, so offline (the static book,
  a classroom JupyterLab without a network) it asks a host it cannot reach, and the icons are lost;
* shows its frames in an ``<img>`` without alternative text, and has a frame slider
  (``<input type=range>``) without a label.

``animation_html`` post-processes that HTML: the CDN ``<link>`` is dropped, every ``<i class="fa ...">``
icon becomes an inline SVG (hidden from assistive technology; each button keeps its ``aria-label``),
the frame image gets ``alt`` (what the animation shows), and the controls are one labelled group with
a labelled frame slider. The same HTML works in the book, in JupyterLab and in a saved notebook.
"""
from __future__ import annotations

import html
import re

from IPython.display import HTML

# Inline icons, 16 x 16, drawn in the button's text colour: the same shapes as Font Awesome 4's.
_SVG = ('<svg class="r2-anim-icon" viewBox="0 0 16 16" width="1em" height="1em" fill="currentColor" '
        'aria-hidden="true" focusable="false" style="vertical-align:-0.125em"><path d="{}"/></svg>')
ICON_PATHS = {
    "fa-minus": "M2 7h12v2H2z",
    "fa-plus": "M7 2h2v5h5v2H9v5H7V9H2V7h5z",
    "fa-fast-backward": "M1 2h2v12H1zM9 2 3 8l6 6zM15 2 9 8l6 6z",
    "fa-step-backward": "M2 2h2v12H2zM14 2 5 8l9 6z",
    "fa-play fa-flip-horizontal": "M12 2 3 8l9 6z",
    "fa-pause": "M3 2h4v12H3zM9 2h4v12H9z",
    "fa-play": "M4 2l9 6-9 6z",
    "fa-step-forward": "M12 2h2v12h-2zM2 2l9 6-9 6z",
    "fa-fast-forward": "M13 2h2v12h-2zM1 2l6 6-6 6zM7 2l6 6-6 6z",
}

_CDN_LINK = re.compile(r'<link\b[^>]*\bhref="https?://[^"]*"[^>]*>\s*', re.IGNORECASE)
_ICON = re.compile(r'<i class="fa ([^"]*)"\s*></i>')
_IMG = re.compile(r'<img id="(_anim_img\w+)"\s*>')
_SLIDER = re.compile(r'<input id="(_anim_slider\w+)" type="range"')
_CONTROLS = '<div class="anim-controls">'


def _icon(match: re.Match) -> str:
    name = " ".join(match.group(1).split())
    if name not in ICON_PATHS:
        raise ValueError(f"animation_html: unknown player icon 'fa {name}' in the to_jshtml() output "
                         "(a matplotlib with another player template): add its shape to ICON_PATHS")
    return _SVG.format(ICON_PATHS[name])


def _text(value, name: str) -> str:
    if not isinstance(value, str) or not value.strip():
        raise ValueError(f"animation_html: {name} must be a non-empty text, got {value!r}")
    return " ".join(value.split())


def accessible_player(jshtml: str, alt: str, label: str) -> str:
    """The HTML of ``to_jshtml()`` with no external link, inline icons, ``alt`` on the frame image and a
    labelled control group and frame slider (``label`` names the animation, e.g. "the 2R arm moving")."""
    alt, label = _text(alt, "alt"), _text(label, "label")
    out, links = _CDN_LINK.subn("", jshtml)
    out, images = _IMG.subn(lambda m: f'<img id="{m.group(1)}" alt="{html.escape(alt)}">', out)
    out, sliders = _SLIDER.subn(
        lambda m: f'<input id="{m.group(1)}" type="range" aria-label="{html.escape("Frame of " + label)}"', out)
    if images != 1 or sliders != 1 or out.count(_CONTROLS) != 1:
        raise ValueError("animation_html: not the output of FuncAnimation.to_jshtml() with embedded frames "
                         f"({images} frame image(s), {sliders} frame slider(s))")
    out = out.replace(_CONTROLS, f'<div class="anim-controls" role="group" '
                                 f'aria-label="{html.escape("Controls of " + label)}">')
    out = _ICON.sub(_icon, out)
    if "<i class=" in out or "font-awesome" in out.lower():
        raise ValueError("animation_html: a Font Awesome icon or link is left in the player")
    return out


def animation_html(anim, alt: str, label: str = "the animation") -> HTML:
    """The animation ``anim`` (a matplotlib ``Animation``) as a self-contained, accessible HTML player.

    ``alt`` says what the animation shows (the frame image's text alternative); ``label`` names it in
    the names of its frame slider ("Frame of <label>") and of its control group.
    """
    if not hasattr(anim, "to_jshtml"):
        raise ValueError(f"animation_html: anim must be a matplotlib Animation, got {type(anim).__name__}")
    return HTML(accessible_player(anim.to_jshtml(), alt, label))
