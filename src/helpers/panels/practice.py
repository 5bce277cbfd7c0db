"""The practice panel of notebooks/practice.ipynb: a fresh variant live, answers checked in Python.

``PracticePanel`` shows a family selector, a seed control and a "new variant" button; the variant's
statement (Markdown with math), its figure, and one field per asked quantity. Each typed answer is
checked by ``helpers.grading.check`` (a whitelist parser, never ``eval``), with the same feedback
texts as the practice pages of the book. The callbacks (``show``, ``new_variant``, ``check_field``)
are plain methods, tested without a kernel (tests/test_practice_notebook.py).
"""
from __future__ import annotations

import html
import io
from importlib import import_module
from typing import Callable

import ipywidgets as w
from helpers.grading.check import Feedback, check
from helpers.exercises import MODULES
from helpers.publish.pages import FIGURE_DPI, answer_hint, figure_alt
from helpers.publish.render import markdown_html
from helpers.publish.pages import SEEDS
from helpers.exercises import generate
from helpers.exercises.variant import Variant
from helpers.grading.answer import Answer

DEMO = "demo"
#: The seed a family opens with: its first practice page's (every family, ex5-ex8 too), 1 for the demo.
FIRST_SEEDS = {**{key: seeds[0] for key, seeds in SEEDS.items()}, DEMO: 1}


def available_families() -> list[str]:
    """The registered families whose module is present; the demo family when none is."""
    keys = []
    for key, module in MODULES.items():
        try:
            import_module(module)
        except ModuleNotFoundError:
            continue
        keys.append(key)
    return keys or [DEMO]


def make_variant(key: str, seed: int) -> Variant:
    if key == DEMO:
        from helpers.exercises.demo import demo_variant

        return demo_variant(seed)
    return generate(key, seed)


def panel_title(v: Variant) -> str:
    """The panel's heading: the variant's title with its family and seed (titles repeat across seeds)."""
    return f"{v.title} ({v.family}, seed {v.seed})"


def figure_png(v: Variant) -> bytes:
    if v.draw_figure is None:
        return b""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(5.0, 4.0), dpi=FIGURE_DPI)
    v.draw_figure(fig)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=FIGURE_DPI, metadata={"Software": None})
    return buffer.getvalue()


class AnswerField:
    """One asked quantity: its label, a text field, a Check button and the feedback."""

    def __init__(self, answer: Answer):
        self.answer = answer
        unit = f" [{answer.unit}]" if answer.unit else ""
        self.label = w.HTMLMath(f"\\({html.escape(answer.label, quote=False)}\\){html.escape(unit)}")
        self.text = w.Text(placeholder=answer_hint(answer), continuous_update=False,
                           description=answer.name, layout=w.Layout(width="32em"))
        self.button = w.Button(description="Check", tooltip=f"check {answer.name}")
        self.feedback = w.HTML("")
        self.last: Feedback | None = None
        self.button.on_click(lambda _: self.check())
        self.text.observe(lambda change: self.check(), names="value")
        self.box = w.VBox([self.label, w.HBox([self.text, self.button]), self.feedback],
                          layout=w.Layout(margin="0.4em 0"))
        self.box.add_class("r2-practice-field")
        self.feedback.add_class("r2-practice-feedback")

    def check(self, typed: str | None = None) -> Feedback:
        if typed is not None and typed != self.text.value:
            self.text.value = typed   # the observer of "value" checks it
            return self.last
        self.last = check(self.answer, self.text.value)
        colour = {"correct": "#1b6e2a", "not correct": "#a4262c"}.get(self.last.verdict, "#7a4f00")
        self.feedback.value = (f'<span role="status" aria-live="polite" class="r2-nb-feedback" '
                               f'style="color:{colour};font-weight:600">{html.escape(self.last.message)}</span>')
        return self.last


class PracticePanel:
    """A family, a seed, a "new variant" button, and the variant with its answer fields."""

    def __init__(self, family: str | None = None, seed: int | None = None,
                 make: Callable[[str, int], Variant] = make_variant):
        keys = available_families()
        family = family or keys[0]
        self.make = make
        self.family = w.Dropdown(options=keys, value=family, description="family")
        self.seed = w.BoundedIntText(value=seed if seed is not None else FIRST_SEEDS.get(family, 1),
                                     min=0, max=2 ** 31 - 1, description="seed")
        self.new_button = w.Button(description="new variant", button_style="primary",
                                   tooltip="the next seed of this family")
        self.title = w.HTML()
        self.statement = w.HTMLMath()
        self.figure = w.Image(format="png", layout=w.Layout(max_width="28em"))
        self.caption = w.HTML()
        self.fields_box = w.VBox()
        self.fields: list[AnswerField] = []
        self.variant: Variant | None = None
        self.new_button.on_click(lambda _: self.new_variant())
        self.seed.observe(lambda change: self.show(), names="value")
        self.family.observe(lambda change: self.show(), names="value")
        self.widget = w.VBox([w.HBox([self.family, self.seed, self.new_button]), self.title,
                              self.statement, self.figure, self.caption, self.fields_box])
        # classes by which the live test (tests/live/test_live_practice.py) finds the parts
        self.widget.add_class("r2-practice-panel")
        self.seed.add_class("r2-practice-seed")
        self.new_button.add_class("r2-practice-new")
        self.title.add_class("r2-practice-title")
        self.show()

    def show(self) -> Variant:
        """Generate and show the variant of the current family and seed."""
        v = self.make(self.family.value, int(self.seed.value))
        self.variant = v
        self.statement.value = markdown_html(v.statement)
        png = figure_png(v)
        self.figure.value = png
        self.figure.layout.display = "" if png else "none"
        self.caption.value = f"<i>{html.escape(figure_alt(v))}</i>" if png else ""
        self.fields = [AnswerField(a) for a in v.answers]
        self.fields_box.children = [f.box for f in self.fields]
        self.title.value = f"<h3>{html.escape(panel_title(v))}</h3>"   # last: a new title means all is shown
        return v

    def new_variant(self) -> Variant:
        """The next seed (observing the seed shows it)."""
        self.seed.value = int(self.seed.value) + 1
        return self.variant

    def field(self, name: str) -> AnswerField:
        for f in self.fields:
            if f.answer.name == name:
                return f
        raise ValueError(f"no answer {name!r} in this variant: {', '.join(f.answer.name for f in self.fields)}")

    def summary(self) -> str:
        """The variant in text (for a notebook's text output): family, seed and what is asked."""
        v = self.variant
        lines = [f"{v.family} seed {v.seed}: {v.title}; {len(v.answers)} answers"]
        for a in v.answers:
            unit = f" [{a.unit}]" if a.unit else ""
            lines.append(f"  {a.name} ({a.kind}){unit}")
        return "\n".join(lines)

    def _ipython_display_(self):
        from IPython.display import display
        display(self.widget)
