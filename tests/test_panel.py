"""The shared slider panel: compute -> draw -> readout, and errors shown as messages."""
import ipywidgets as widgets
import numpy as np
import pytest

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
    panel = Panel({"x": x}, lambda x: square_root(x), draw, lambda r: f"sqrt = {r:.3f}", alt="a bar of height sqrt(x)")
    panel.widget()
    assert panel.text.value == "sqrt = 2.000"
    first = panel.image.value
    assert first[:4] == b"\x89PNG"
    x.value = 9.0
    assert panel.text.value == "sqrt = 3.000"
    assert panel.image.value != first


def test_panel_shows_a_value_error_as_a_message_not_a_traceback():
    x = widgets.FloatSlider(value=1.0, min=-1, max=9)
    panel = Panel({"x": x}, lambda x: square_root(x), draw, lambda r: f"{r}", alt="a bar of height sqrt(x)")
    panel.widget()
    x.value = -1.0
    assert "x must be &gt;= 0" in panel.text.value or "x must be >= 0" in panel.text.value
    assert "r2-error" in panel.text._dom_classes
    x.value = 1.0
    assert "r2-error" not in panel.text._dom_classes


def test_a_panel_that_draws_needs_an_alt_text():
    x = widgets.FloatSlider(value=4.0, min=0, max=9)
    for bad in (None, "", "   "):
        with pytest.raises(ValueError, match="alt"):
            Panel({"x": x}, lambda x: square_root(x), draw, str, alt=bad)
    Panel({"x": x}, lambda x: square_root(x), readout=str)  # no picture, no alt needed


def test_the_picture_has_its_alt_text_and_it_follows_the_sliders():
    x = widgets.FloatSlider(value=4.0, min=-1, max=9)
    panel = Panel({"x": x}, lambda x: square_root(x), draw, str,
                  alt=lambda r: f"A bar of height <b>{r:.1f}</b> &amp; its axes")
    panel.widget()
    assert panel.image.tooltip == "A bar of height 2.0 & its axes"  # plain text: tags out, entities decoded
    x.value = 9.0
    assert panel.image.tooltip == "A bar of height 3.0 & its axes"
    x.value = 1.0  # an error keeps the last picture, and its text
    x.value = -1.0
    assert panel.error and panel.image.tooltip == "A bar of height 1.0 & its axes"
    static = Panel({"x": x}, lambda x: 1.0, draw, str, alt="A bar")
    static.widget()
    assert static.image.tooltip == "A bar"


def test_an_alt_function_that_returns_no_text_is_an_error():
    x = widgets.FloatSlider(value=4.0, min=0, max=9)
    with pytest.raises(ValueError, match="alt"):
        Panel({"x": x}, lambda x: square_root(x), draw, str, alt=lambda r: "").widget()


def test_the_picture_state_lets_the_widget_view_show_the_tooltip():
    # ipywidgets' views read model.description.length before setting the title from the tooltip: the
    # stored state of the picture must carry an empty description (Image has none of its own)
    x = widgets.FloatSlider(value=4.0, min=0, max=9)
    panel = Panel({"x": x}, lambda x: square_root(x), draw, str, alt="A bar")
    panel.widget()
    state = panel.image.get_state()
    assert state["_model_name"] == "ImageModel" and state["_view_name"] == "ImageView"
    assert state["description"] == "" and state["tooltip"] == "A bar"


@pytest.mark.parametrize("slider", [
    lambda: widgets.FloatSlider(value=0.6, min=-np.pi, max=np.pi, step=0.05),       # the browser snaps it to 0.6084
    lambda: widgets.IntSlider(value=4, min=1, max=9, step=2),
    lambda: widgets.FloatLogSlider(value=2.0, base=10, min=-2, max=2, step=0.5),
])
def test_a_value_off_its_slider_grid_is_refused(slider):
    with pytest.raises(ValueError, match="'x'.*not on its slider's grid"):
        Panel({"x": slider()}, lambda x: x)


@pytest.mark.parametrize("slider", [
    lambda: widgets.FloatSlider(value=0.6, min=-3.15, max=3.15, step=0.05),
    lambda: widgets.FloatSlider(value=np.pi / 4, min=-np.pi, max=np.pi, step=np.pi / 60),
    lambda: widgets.FloatLogSlider(value=1.0, base=10, min=-2, max=2, step=0.5),
])
def test_a_value_on_its_slider_grid_is_kept(slider):
    control = slider()
    value = control.value
    Panel({"x": control}, lambda x: x)
    assert control.value == value
