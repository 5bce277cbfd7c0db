"""The expected side of the live test: a notebook's slider panels, rebuilt in the test process.

The notebook's code cells run here in an IPython shell with no kernel and no frontend, exactly as
written, and every ``helpers.ui.panel.Panel`` whose ``widget()`` is called is recorded, in the order the
notebook shows them. The live test then asks such a panel what it shows for a new slider value:
``panel.update(name=value)`` runs the panel's own compute and readout (the helpers), and
``panel.text.value`` is the readout HTML that JupyterLab must show after the same slider move.
"""
from __future__ import annotations

import contextlib
import math
import os
from dataclasses import dataclass
from pathlib import Path

import ipywidgets as widgets
import nbformat

os.environ.setdefault("MPLBACKEND", "Agg")

from helpers.ui.panel import Panel  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
DEMO = Path(__file__).resolve().parent / "demo_panel.ipynb"


def live_notebooks() -> list[Path]:
    """Every exercise notebook, and the demo panel that proves the test's own machinery."""
    return sorted((ROOT / "notebooks").glob("*.ipynb")) + [DEMO]


SLIDERS = (widgets.FloatSlider, widgets.IntSlider, widgets.FloatLogSlider, widgets.SelectionSlider)


def code_cells(path: Path) -> list[str]:
    notebook = nbformat.read(path, as_version=4)
    return [cell.source for cell in notebook.cells if cell.cell_type == "code"]


def clean_copy(source: Path, target: Path) -> None:
    """The notebook without outputs, execution counts or stored widget state, as a class starts it."""
    notebook = nbformat.read(source, as_version=4)
    for cell in notebook.cells:
        if cell.cell_type == "code":
            cell.outputs = []
            cell.execution_count = None
    notebook.metadata.pop("widgets", None)
    nbformat.write(notebook, target)


def mentions_a_panel(path: Path) -> bool:
    """Whether any code cell builds or shows a panel (a scaffold notebook has none)."""
    return any("panel" in source.lower() for source in code_cells(path))


@contextlib.contextmanager
def recording_panels():
    """Within the block, each Panel whose widget() is called is appended to the yielded list."""
    shown: list[Panel] = []
    original = Panel.widget

    def widget(self):
        view = original(self)
        shown.append(self)
        return view

    Panel.widget = widget
    try:
        yield shown
    finally:
        Panel.widget = original


def run_notebook_here(path: Path) -> list[Panel]:
    """Run every code cell of the notebook in this process; return the panels it showed, in order."""
    from IPython.core.interactiveshell import InteractiveShell
    from traitlets.config import Config

    config = Config()
    config.HistoryManager.enabled = False  # no history database in the user's home
    shell = InteractiveShell.instance(config=config)
    shell.enable_gui = lambda gui=None: None  # `%matplotlib inline` asks for an event loop; none is needed here
    shell.reset(new_session=False)
    cwd = os.getcwd()
    os.chdir(path.parent)
    try:
        with recording_panels() as shown, contextlib.redirect_stdout(open(os.devnull, "w")):
            for index, source in enumerate(code_cells(path)):
                result = shell.run_cell(source, store_history=False)
                if not result.success:
                    error = result.error_in_exec or result.error_before_exec
                    raise RuntimeError(f"{path.name}: code cell {index} fails in the test process: {error!r}")
    finally:
        os.chdir(cwd)
        import matplotlib.pyplot as plt

        plt.close("all")
    return shown


@dataclass
class Move:
    """One arrow-key step of one slider of a panel, and what the panel shows after it."""

    index: int          # position of the control in the panel's row of controls
    name: str           # the keyword of compute() that the control sets
    key: str            # "ArrowRight" or "ArrowLeft"
    old: object
    new: object
    readout_before: str
    readout_after: str  # the readout HTML that the helpers compute for the new value
    error_after: bool   # whether that readout is an error message (CSS class r2-error)
    image_changes: bool  # whether the panel's figure changes
    slider_text: str | None  # the slider's own readout label after the step, e.g. "0.65"


def grid_step(value: float, lo: float, hi: float, step: float) -> tuple[str, float]:
    """(key, new value) of one arrow-key step of a noUiSlider over [lo, hi] with this step.

    noUiSlider's handle sits on the grid lo + k*step (a value between grid points is shown at the
    nearest one), and an arrow key moves it to the next grid point: up, or down when up would pass hi.
    """
    k = round((value - lo) / step)
    up = lo + (k + 1) * step <= hi + 1e-9 * step
    return ("ArrowRight", lo + (k + 1) * step) if up else ("ArrowLeft", lo + (k - 1) * step)


def one_step(control) -> tuple[str, object] | None:
    """(key, new value) of one arrow-key step of this slider, as ipywidgets' slider view sends it."""
    if isinstance(control, widgets.FloatLogSlider):  # the handle moves on the exponent
        key, exponent = grid_step(math.log(control.value, control.base), control.min, control.max, control.step)
        return key, float(control.base ** exponent)
    if isinstance(control, widgets.SelectionSlider):
        values = control._options_values
        up = control.index + 1 < len(values)
        return ("ArrowRight" if up else "ArrowLeft"), values[control.index + 1 if up else control.index - 1]
    if isinstance(control, widgets.IntSlider):
        key, value = grid_step(control.value, control.min, control.max, control.step)
        return key, int(round(value))
    if isinstance(control, widgets.FloatSlider):
        return grid_step(control.value, control.min, control.max, control.step)
    return None


def slider_text(control, value) -> str | None:
    """The slider's own readout label for this value (ipywidgets' readout_format), where it has one."""
    if isinstance(control, (widgets.FloatSlider, widgets.IntSlider)) and control.readout:
        return format(value, control.readout_format)
    return None


def shown(panel: Panel) -> tuple[str, bool, bytes]:
    return panel.text.value, panel.error is not None, panel.image.value


def slider_moves(panel: Panel):
    """For each slider of the panel, in order: (name, the Move of one step, or None when the step
    does not change the readout). Each Move is computed from the panel's current values; after the
    live check the caller applies it (`apply`), so the next one starts from the same state as the kernel."""
    for index, (name, control) in enumerate(panel.controls.items()):
        if not isinstance(control, SLIDERS) or control.disabled:
            continue
        step = one_step(control)
        if step is None:
            continue
        panel.update()
        before, _, image_before = shown(panel)
        key, new = step
        panel.update(**{name: new})
        after, error, image_after = shown(panel)
        panel.update()  # back to the current values
        if after == before:
            yield name, None
        else:
            yield name, Move(index, name, key, control.value, new, before, after, error,
                             image_after != image_before, slider_text(control, new))


def apply(panel: Panel, move: Move) -> None:
    """Set the slider to its new value in the test process too, as the live move did in the kernel."""
    panel.controls[move.name].value = move.new
