"""Slider panels for the classroom: one shared shape for every interactive control of the book.

A panel has three pure parts, so that each can be tested and timed on its own:

    compute(**values) -> result      numbers only (lambdified functions, numpy); never sympy
    draw(fig, result)                redraws a persistent matplotlib figure from the result
    readout(result) -> str           the key numbers, as text (HTML allowed)

``Panel.update(**values)`` runs the three; a ``ValueError`` from ``compute`` (a singular or undefined
case, an extreme slider value) is shown as a message in the readout, never as a traceback. The
figure is rendered to PNG into an ``ipywidgets.Image``, so the stored widget state carries the
picture into the static book.

Fast redraws (a slider answers in a few ms; see ``benchmarks/README.md``):

* ``persistent_draw(build, update)`` makes a ``draw`` that builds the axes, the artists and the layout
  once (``build``, on the first draw of a figure) and afterwards only moves them (``update``:
  ``set_data``, ``set_text``, new limits), with no ``fig.clear()`` and no layout per update.
* ``Panel.render_png`` renders the figure once per update at the panel's dpi and encodes it with
  PIL. When the draw marks the artists that move as animated (``artist.set_animated(True)``), the
  rest of the figure (axes, ticks, labels, legend: everything that depends only on the axes limits)
  is rendered once per set of limits, kept, and the animated artists are drawn over it. An artist that
  does not move but must stay over the moving ones (a legend) is marked ``on_top(artist)``: rendered
  once per view, kept as pixels and copied over them.
* ``picture_key(result)`` (a ``Panel`` argument, or an attribute of its ``draw``): what the picture
  depends on; an update with the same key as the last picture (a mass slider of a drawing of
  positions) skips the draw, the render and the picture's message.
* ``Panel.update`` sends the readout as soon as it is computed (the page shows it while the picture is
  drawn), then the picture and its alt in one message: each message on the image makes the page decode
  a new picture, and a tooltip sent apart from its picture made it decode the same picture twice. The
  live test (tests/live) times both: the first change and the new picture painted.

Every panel that draws a picture takes ``alt``: what the picture shows, as text, for a reader who
cannot see it. A callable ``alt(result) -> str`` is asked again on every update, so the text follows the
sliders with the numbers of the picture. It becomes the picture's ``tooltip`` (the ``title`` of its
``<img>``, which is its accessible name) in the book and in JupyterLab (``PanelImage``).

Sliders follow the drag. ``Panel`` sets ``continuous_update`` on every control that has it, from its
own ``continuous_update`` argument (True by default): the picture is recomputed while the handle
moves, not only on release. That is right while one update (compute + draw + PNG) stays under
``LIVE_UPDATE_MS`` at the 95th percentile, which ``benchmarks/bench_sliders.py`` measures for every
control of every panel and ``make bench`` checks against each panel's declaration. A panel slower
than that passes ``continuous_update=False``, in this one place.

CSS classes for the book and the browser tests: ``r2-panel`` (the whole panel), ``r2-readout``
(the text readout), ``r2-error`` (added to the readout while it shows an error), ``r2-kernel-note``
(a note that the static book reveals: the sliders need a live kernel).
"""
from __future__ import annotations

import html
import io
import math
import re
import weakref
from collections import OrderedDict
from typing import Any, Callable

import ipywidgets as widgets
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.transforms import Bbox
from PIL import Image
from traitlets import Unicode

KERNEL_NOTE = (
    "<b>These sliders need a live Python kernel.</b> In the static book they move but the output "
    "does not change; it shows the panel's first state. Watch the animation on this page, or run the "
    "notebook live: <code>make lab</code> (or a launch button, when the book has a public repository)."
)


class PanelImage(widgets.Image):
    """An ``ipywidgets.Image`` whose ``tooltip`` becomes the ``title`` of its ``<img>``: its accessible name.

    The widget views (ipywidgets 8: JupyterLab and the static book's html-manager) set an element's
    title from ``tooltip`` only when the model's ``description`` is empty, and read
    ``description.length``; ``Image`` has no ``description``, so its view fails to render ("Cannot read
    properties of undefined (reading 'length')") once a tooltip is set. An empty synced description
    makes the tooltip work. The model and the view stay the standard ImageModel and ImageView.
    """

    description = Unicode("", help="Always empty: lets the view show the tooltip").tag(sync=True)


def on_step_grid(name: str, control) -> None:
    """A slider's value must lie on its grid min + k step (k an integer).

    The browser's slider (noUiSlider) snaps an off-grid value to the nearest grid point when it
    renders, and a slider that follows the drag sends that snapped value back at once: the panel would
    then show numbers for a value nobody chose (e.g. q2 = 0.6084 for 0.6 on a grid from -pi by 0.05).
    """
    if not all(control.has_trait(t) for t in ("min", "step", "value")) or not control.step:
        return
    value = control.value
    if isinstance(control, widgets.FloatLogSlider):  # min, max and step are exponents of base
        value = math.log(value, control.base) if value > 0 else float("nan")
    k = (value - control.min) / control.step
    if not abs(k - round(k)) <= 1e-6:
        raise ValueError(f"control {name!r}: value {control.value} is not on its slider's grid min + k step "
                         f"(min {control.min}, step {control.step}): the browser would snap it")


#: A panel follows the drag (continuous_update) while its update stays under this, p95 [ms].
LIVE_UPDATE_MS = 30.0

BACKGROUNDS_KEPT = 12  # rendered backgrounds a panel keeps (about 0.7 MB each at 6.5 x 4.5 in, 80 dpi)


def view_key(figure: Figure) -> tuple:
    """What the non-animated part of a figure depends on: its size, and each axes' identity, limits and title."""
    key = [figure.bbox.bounds]
    for ax in figure.axes:
        limits = ax.get_w_lims() + (ax.elev, ax.azim, ax.roll) if hasattr(ax, "get_w_lims") else tuple(ax.viewLim.bounds)
        key.append((id(ax), tuple(float(v) for v in limits), ax.get_title(), ax.get_position().bounds))
    return tuple(key)


def encode_png(canvas: FigureCanvasAgg) -> bytes:
    """PNG of the canvas as rendered last, as 256 colours (Pillow's fast octree quantizer) at a fast zlib level.

    A panel's figure is opaque and holds a few hundred to a thousand colours (lines, text and their
    antialiasing); as 256 it differs by at most 14 of 255 in a channel, about 1 on average (5 over the
    shaded panes of a 3D plot). A palette PNG is written without PNG's per-row filters, the most of an
    RGB PNG's time: over the nine panels 2.6-5.5 ms against 4.8-13.5 ms, and 6-18 KB against 12-53 KB to
    send to the page and decode there."""
    width, height = canvas.get_width_height()
    image = Image.frombuffer("RGBA", (width, height), canvas.buffer_rgba(), "raw", "RGBA", 0, 1).convert("RGB")
    buffer = io.BytesIO()
    image.quantize(256, method=Image.Quantize.FASTOCTREE).save(buffer, format="png", compress_level=1)
    return buffer.getvalue()


_ON_TOP: weakref.WeakSet = weakref.WeakSet()


def on_top(artist):
    """Mark an artist that does not move but is drawn over the moving ones (a legend): ``Panel.render_png``
    renders it once per view over the kept background, keeps its pixels and copies them over the moving
    artists, instead of drawing it (a legend's layout and mathtext, two thirds of Exercise 2's update) again
    on every update. What moves under it is hidden by it (its pixels are those over the kept background)."""
    artist.set_animated(True)
    _ON_TOP.add(artist)
    return artist


def persistent_draw(build: Callable[[Figure, Any], Any], update: Callable[[Any, Any], None]) -> Callable[[Figure, Any], None]:
    """draw(fig, result): ``build(fig, result) -> artists`` on the first draw of ``fig`` (axes, artists and
    layout, done once), then ``update(artists, result)`` on every draw (data, texts and limits only)."""
    built: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()

    def draw(fig: Figure, result) -> None:
        artists = built.get(fig)
        if artists is None or any(ax not in fig.axes for ax in artists_axes(artists)):
            fig.clear()
            artists = built[fig] = build(fig, result)
        update(artists, result)

    return draw


def on_top_extent(artist, renderer) -> Bbox:
    """Where an ``on_top`` artist paints: its extent, with a legend's frame (which reaches past its box)."""
    boxes = [artist.get_window_extent(renderer)]
    if hasattr(artist, "legendPatch"):
        boxes.append(artist.legendPatch.get_window_extent(renderer))
    return Bbox.union(boxes)


def stepped(x: float, steps=(1.0, 2.0, 5.0)) -> float:
    """The smallest m * 10**k >= x with m in ``steps`` (x > 0): an axis limit that changes in a few steps
    while a slider moves, so that a kept background serves many updates."""
    if not (x > 0 and np.isfinite(x)):
        raise ValueError(f"stepped needs a positive finite number, got {x}")
    k = np.floor(np.log10(x))
    for decade in (k - 1, k, k + 1):
        for m in steps:
            if m * 10.0**decade >= x * (1 - 1e-12):
                return float(m * 10.0**decade)
    return float(steps[0] * 10.0 ** (k + 2))


def artists_axes(artists) -> list:
    """The axes kept in a ``build`` result (a dict with an ``"axes"`` entry), to notice a figure cleared since."""
    axes = artists.get("axes", ()) if isinstance(artists, dict) else ()
    return list(axes) if isinstance(axes, (list, tuple)) else [axes]


class Panel:
    """Sliders (any ipywidgets value controls) driving compute -> draw -> readout."""

    def __init__(
        self,
        controls: dict[str, widgets.ValueWidget],
        compute: Callable[..., Any],
        draw: Callable[[Figure, Any], None] | None = None,
        readout: Callable[[Any], str] = str,
        figsize=(6.0, 4.0),
        dpi: int = 80,
        alt: str | Callable[[Any], str] | None = None,
        continuous_update: bool = True,
        picture_key: Callable[[Any], Any] | None = None,
    ):
        if draw is not None and not (callable(alt) or (isinstance(alt, str) and alt.strip())):
            raise ValueError("Panel: alt must say what the picture shows (a text, or alt(result) -> text) "
                             f"when the panel draws one, got {alt!r}")
        self.alt = alt
        self.controls = controls
        self.continuous_update = bool(continuous_update)
        self.compute = compute
        self.draw = draw
        # what the picture depends on (its draw's own ``picture_key`` unless given): an update whose key
        # equals the last drawn one keeps the picture as it is, with no draw, render or message
        self.picture_key = picture_key if picture_key is not None else getattr(draw, "picture_key", None)
        self._drawn_key: Any = None
        self.readout = readout
        self.dpi = dpi
        self.figure = Figure(figsize=figsize, dpi=dpi) if draw else None
        if self.figure is not None:
            FigureCanvasAgg(self.figure)
        self.image = PanelImage(format="png")
        self.text = widgets.HTML().add_class("r2-readout")
        self.note = widgets.HTML(KERNEL_NOTE, layout=widgets.Layout(display="none")).add_class("r2-kernel-note")
        self.result = None
        self.error: str | None = None
        # what render_png keeps: ("base", size), ("axes", one axes' view), ("figure", view_key) regions, and
        # ("animated", the axes) -> the animated artists in drawing order
        self._backgrounds: OrderedDict = OrderedDict()
        for name, control in controls.items():
            on_step_grid(name, control)
            if control.has_trait("continuous_update"):  # sliders and text boxes; dropdowns and checkboxes have none
                control.continuous_update = self.continuous_update
            control.observe(self._on_change, names="value")

    def values(self) -> dict[str, Any]:
        return {name: control.value for name, control in self.controls.items()}

    def update(self, **values):
        """Compute, draw and show the readout for these control values (the current ones if none)."""
        values = {**self.values(), **values}
        try:
            result = self.compute(**values)
        except ValueError as exc:
            self.error = str(exc)
            self.text.value = f"&#9888; {html.escape(self.error)}"
            self.text.add_class("r2-error")
            return None
        self.error = None
        self.result = result
        with self.text.hold_sync():  # the readout as soon as it is known (the picture takes longer)
            self.text.remove_class("r2-error")
            self.text.value = self.readout(result)
        key = self.picture_key(result) if self.figure is not None and self.picture_key is not None else None
        if self.figure is not None and (key is None or key != self._drawn_key):
            self.draw(self.figure, result)
            png, alt = self.render_png(), self.alt_text(result)
            with self.image.hold_sync():  # one message: each message on the image makes the page decode a new picture
                self.image.value, self.image.tooltip = png, alt
            self._drawn_key = key
        return result

    def alt_text(self, result) -> str:
        """The picture's text alternative for ``result``: ``alt`` (or ``alt(result)``) as one line of plain text."""
        text = self.alt(result) if callable(self.alt) else self.alt
        if not isinstance(text, str) or not text.strip():
            raise ValueError(f"Panel: alt(result) must return a non-empty text, got {text!r}")
        return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", text)).split())

    def render_png(self) -> bytes:
        """The figure as PNG, by kept parts when it has animated artists: the figure without its axes,
        then each axes without its animated artists, kept by that axes' own view (``view_key``), then
        the animated artists drawn over them; PIL encoding. A slider that changes one axes' limits
        redraws that axes alone. Axes whose regions overlap are kept as one picture of the whole figure."""
        figure, canvas = self.figure, self.figure.canvas
        axes = ("animated", tuple(map(id, figure.axes)))  # the artists are made with the axes (persistent_draw)
        if axes not in self._backgrounds:
            self._backgrounds[axes] = sorted((a for a in figure.findobj() if a.get_animated()), key=lambda a: a.get_zorder())
        animated = self._backgrounds[axes]
        if not animated:
            canvas.draw()
            return encode_png(canvas)
        parts = self._kept_parts(figure, canvas)
        for ax in figure.axes:  # 3D axes: the projection of the current limits (set by a full draw only)
            if hasattr(ax, "get_proj"):
                ax.M = ax.get_proj()
                ax.invM = np.linalg.inv(ax.M)
        for region in parts:
            canvas.restore_region(region)
        top = [a for a in animated if a in _ON_TOP and a.get_visible()]
        if top:
            kept_top = self._backgrounds.get(("top", view_key(figure)))
            if kept_top is None:  # the artists on top over the kept background, kept by the view
                renderer = canvas.get_renderer()
                for artist in top:
                    figure.draw_artist(artist)
                kept_top = self._backgrounds[("top", view_key(figure))] = [
                    canvas.copy_from_bbox(Bbox.intersection(on_top_extent(a, renderer), figure.bbox) or figure.bbox) for a in top]
                for region in parts:
                    canvas.restore_region(region)
        for artist in animated:
            if artist.get_visible() and artist not in _ON_TOP:
                figure.draw_artist(artist)
        for region in kept_top if top else ():
            canvas.restore_region(region)
        return encode_png(canvas)

    def _kept_parts(self, figure: Figure, canvas: FigureCanvasAgg) -> list:
        """The kept regions to restore, in order: [the whole figure] when its axes overlap, else the
        figure without its axes and one region per axes (each rendered on first use of its view)."""
        key = view_key(figure)
        whole = self._backgrounds.get(("figure", key))
        if whole is not None:
            self._backgrounds.move_to_end(("figure", key))
            return [whole]
        size = ("base", figure.bbox.bounds)
        if size not in self._backgrounds:  # the figure with every axes hidden
            shown = [ax.get_visible() for ax in figure.axes]
            for ax in figure.axes:
                ax.set_visible(False)
            canvas.draw()
            for ax, visible in zip(figure.axes, shown):
                ax.set_visible(visible)
            self._backgrounds[size] = canvas.copy_from_bbox(figure.bbox)
        parts, boxes = [self._backgrounds[size]], []
        for ax, ax_key in zip(figure.axes, key[1:]):
            kept = self._backgrounds.get(("axes", ax_key))
            if kept is None:
                canvas.restore_region(self._backgrounds[size])
                figure.draw_artist(ax)  # the axes without its animated artists
                # one axes: its region is the figure (its tight box, a second layout of the axes, cost a 3D
                # axes a third of this redraw); several: each axes' own box, to notice overlaps
                box = figure.bbox if len(figure.axes) == 1 else (
                    Bbox.intersection(ax.get_tightbbox(canvas.get_renderer()).padded(2), figure.bbox) or figure.bbox)
                kept = self._backgrounds[("axes", ax_key)] = (canvas.copy_from_bbox(box), box)
            else:
                self._backgrounds.move_to_end(("axes", ax_key))
            parts.append(kept[0])
            boxes.append(kept[1])
        if any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1:]):
            canvas.draw()  # skips the animated artists
            parts = [canvas.copy_from_bbox(figure.bbox)]
            self._backgrounds[("figure", key)] = parts[0]
        while len(self._backgrounds) > BACKGROUNDS_KEPT * (2 + len(figure.axes)):
            self._backgrounds.popitem(last=False)
        return parts

    def _on_change(self, _change):
        self.update()

    def widget(self) -> widgets.Widget:
        """The panel, drawn once with the current values: controls, readout, figure, and the kernel note."""
        self.update()
        parts = [widgets.HBox(list(self.controls.values()), layout=widgets.Layout(flex_flow="row wrap")), self.text]
        if self.figure is not None:
            parts.append(self.image)
        parts.append(self.note)
        return widgets.VBox(parts).add_class("r2-panel")
