"""Slider panels for the classroom: one shared shape for every interactive control of the book.

A panel has three pure parts, so that each can be tested and timed on its own:

    compute(**values) -> result      numbers only (lambdified functions, numpy); never sympy
    draw(fig, result)                redraws a persistent matplotlib figure from the result
    readout(result) -> str           the key numbers, as text (HTML allowed)

``Panel.update(**values)`` runs the three; a ``ValueError`` from ``compute`` (a singular or undefined
case, an extreme slider value) is shown as a message in the readout, never as a traceback. The
figure is rendered to PNG into an ``ipywidgets.Image``, so the stored widget state carries the
picture into the static book.

CSS classes for the book and the browser tests: ``r2-panel`` (the whole panel), ``r2-readout``
(the text readout), ``r2-error`` (added to the readout while it shows an error), ``r2-kernel-note``
(a note that the static book reveals: the sliders need a live kernel).
"""
from __future__ import annotations

import io
from typing import Any, Callable

import ipywidgets as widgets
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

KERNEL_NOTE = (
    "<b>These sliders need a live Python kernel.</b> In the static book they move but the output "
    "does not change; it shows the panel's first state. Watch the animation on this page, or run the "
    "notebook live: <code>make lab</code> (or a launch button, when the book has a public repository)."
)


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
    ):
        self.controls = controls
        self.compute = compute
        self.draw = draw
        self.readout = readout
        self.dpi = dpi
        self.figure = Figure(figsize=figsize, dpi=dpi) if draw else None
        if self.figure is not None:
            FigureCanvasAgg(self.figure)
        self.image = widgets.Image(format="png")
        self.text = widgets.HTML().add_class("r2-readout")
        self.note = widgets.HTML(KERNEL_NOTE, layout=widgets.Layout(display="none")).add_class("r2-kernel-note")
        self.result = None
        self.error: str | None = None
        for control in controls.values():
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
            self.text.value = f"&#9888; {self.error}"
            self.text.add_class("r2-error")
            return None
        self.error = None
        self.result = result
        self.text.remove_class("r2-error")
        self.text.value = self.readout(result)
        if self.figure is not None:
            self.draw(self.figure, result)
            self.image.value = self.render_png()
        return result

    def render_png(self) -> bytes:
        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png", dpi=self.dpi)
        return buffer.getvalue()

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
