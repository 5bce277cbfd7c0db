"""Sliders follow the drag: every panel of the book declares continuous updates, and Panel applies them.

The rule (``helpers.ui.panel.LIVE_UPDATE_MS``): a panel whose update stays under 30 ms (p95) redraws
while the handle moves. The measurement is ``benchmarks/bench_sliders.py`` (``make bench`` checks
each panel's declaration against its p95); here the declaration itself is checked, with no timing.
"""
import sys
from pathlib import Path

import ipywidgets as widgets
import pytest

from helpers.ui.panel import LIVE_UPDATE_MS, Panel

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import bench_sliders  # noqa: E402  (the list of the book's panels, built as the notebooks build them)


def test_panel_sets_continuous_update_on_every_control_that_has_it():
    released = widgets.FloatSlider(value=1.0, continuous_update=False)
    dropdown = widgets.Dropdown(options=["a", "b"])
    panel = Panel({"x": released, "choice": dropdown}, lambda x, choice: x)
    assert panel.continuous_update is True
    assert released.continuous_update is True
    slow = widgets.FloatSlider(value=1.0)
    Panel({"x": slow}, lambda x: x, continuous_update=False)
    assert slow.continuous_update is False


def test_the_live_budget_is_the_issue_limit():
    assert LIVE_UPDATE_MS == 30.0


@pytest.mark.parametrize("name, factory", bench_sliders.panels(), ids=[n for n, _ in bench_sliders.panels()])
def test_every_book_panel_follows_the_drag(name, factory):
    panel = factory()
    assert panel.continuous_update, f"{name} declares release-only updates"
    sliders = {k: c for k, c in panel.controls.items() if c.has_trait("continuous_update")}
    assert sliders, f"{name} has no slider"
    slow = [k for k, c in sliders.items() if not c.continuous_update]
    assert not slow, f"{name}: {slow} update on release only"
