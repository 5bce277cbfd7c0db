"""The shared slider panel: compute -> draw -> readout, and errors shown as messages."""
import ipywidgets as widgets

from helpers.ui.panel import Panel


def square_root(x):
    if x < 0:
        raise ValueError(f"x must be >= 0, got {x}")
    return x ** 0.5


def draw(fig, result):
    fig.clear()
    fig.add_subplot().bar([0], [result])


def test_panel_updates_readout_and_image_when_a_slider_moves():
    x = widgets.FloatSlider(value=4.0, min=-1, max=9)
    panel = Panel({"x": x}, lambda x: square_root(x), draw, lambda r: f"sqrt = {r:.3f}")
    panel.widget()
    assert panel.text.value == "sqrt = 2.000"
    first = panel.image.value
    assert first[:4] == b"\x89PNG"
    x.value = 9.0
    assert panel.text.value == "sqrt = 3.000"
    assert panel.image.value != first


def test_panel_shows_a_value_error_as_a_message_not_a_traceback():
    x = widgets.FloatSlider(value=1.0, min=-1, max=9)
    panel = Panel({"x": x}, lambda x: square_root(x), draw, lambda r: f"{r}")
    panel.widget()
    x.value = -1.0
    assert "x must be &gt;= 0" in panel.text.value or "x must be >= 0" in panel.text.value
    assert "r2-error" in panel.text._dom_classes
    x.value = 1.0
    assert "r2-error" not in panel.text._dom_classes
