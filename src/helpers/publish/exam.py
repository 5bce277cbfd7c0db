"""A whole generated exam, for instructors: by default four exercises (families ``ex1`` ... ``ex4``, one
variant each), or any registered families (``families.MODULES``) given by ``--families``, written as a
statement page, a solution page, their figures and ``answers.json``, then printed to PDF
(``helpers.publish.pdf``).

Seeds. The exercise of family ``exN`` in the exam with seed S has the seed

    family_seed(S, "exN") = numpy.random.SeedSequence(S, spawn_key=(N - 1,)).generate_state(1, uint32)[0]

(a key that is not of the form ``exN`` has the spawn key ``(zlib.crc32(key),)``). The seed follows from
the exam seed and the family alone, not from the exercise's position: ``--families ex1,ex5`` gives
the same ex1 as the default exam of that seed, the order of ``--families`` changes only the
numbering, and a bank of questions (``helpers.publish.moodle``) built from exam seeds holds exactly
the exercises of those exams. For the default four the spawn key of ``exN`` is its position
``i = N - 1``, so this is the rule that exams have always followed,

    exercise_seed(S, i) = numpy.random.SeedSequence(S, spawn_key=(i,)).generate_state(1, uint32)[0]

i.e. ``SeedSequence(S).spawn(4)[i]`` as one unsigned 32-bit integer, and the default exams keep
their bytes (their ``seed_rule`` text too). ``python -m helpers.practice variant ex2 --seed <that seed>``
reproduces exercise 2 alone. The rule is stored in ``answers.json`` (``seed_rule``). A family can be
chosen once per exam (twice would be the same exercise).

Output folder (everything relative, so the folder can be moved or zipped):

    statement.html, solution.html   the pages (Markdown rendered by ``render.markdown_html``)
    figures/figure<i>.svg           each variant's ``draw_figure(fig)``, with its alt text in the page
    answers.json                    the answers, following ``answers.schema.json`` (next to this module)
    vendor/mathjax/                 the local MathJax 3 the pages load (from ``make vendor``)
    statement.pdf, solution.pdf     printed by headless Chromium once MathJax has typeset the page

The same seed gives byte-identical HTML, SVG and JSON files.
"""
from __future__ import annotations

import html
import json
import os
import re
import shutil
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from helpers.publish.render import html_page, markdown_html
from helpers.exercises import generate
from helpers.exercises.variant import Variant, seed_value
from helpers.grading.answer import Answer

#: The exam's exercises, in order: the family keys of ``helpers.exercises``.
EXAM_FAMILIES = ("ex1", "ex2", "ex3", "ex4")
SEED_RULE = ("exercise i (0-based, in the order of 'exercises') has seed "
             "numpy.random.SeedSequence(exam_seed, spawn_key=(i,)).generate_state(1, numpy.uint32)[0]")
#: The same rule stated by family, for exams composed with ``--families`` (the default four keep SEED_RULE).
FAMILY_SEED_RULE = ("the exercise of family exN has seed "
                    "numpy.random.SeedSequence(exam_seed, spawn_key=(N - 1,)).generate_state(1, numpy.uint32)[0], "
                    "whatever its position (a key not of the form exN: spawn_key=(zlib.crc32(key),))")
SCHEMA_PATH = Path(__file__).with_name("answers.schema.json")
SCHEMA_ID = "https://robotics2.example/schemas/answers-1.schema.json"
ROOT = Path(__file__).resolve().parents[3]
#: The vendored MathJax (``make vendor``); ``R2_MATHJAX`` points elsewhere.
MATHJAX_DIR = Path(os.environ.get("R2_MATHJAX", ROOT / "assets" / "dist" / "vendor" / "mathjax"))
#: The parts of MathJax the pages use: the combined component, its CHTML fonts and the TeX
#: extensions that \require / autoload may fetch. (Speech and the menu are switched off.)
MATHJAX_PARTS = ("tex-mml-chtml.js", "output/chtml/fonts", "input/tex/extensions")
FIGURE_SIZE = (5.0, 3.6)


def exercise_seed(exam_seed, index: int) -> int:
    """The seed of exercise ``index`` (0-based) of the exam with seed ``exam_seed`` (see the module doc)."""
    exam_seed = seed_value(exam_seed)
    state = np.random.SeedSequence(exam_seed, spawn_key=(int(index),)).generate_state(1, np.uint32)
    return int(state[0])


def spawn_index(family: str) -> int:
    """The spawn key of family ``family`` in every exam: N - 1 for ``exN``, else ``zlib.crc32(family)``."""
    m = re.fullmatch(r"ex([1-9][0-9]*)", family)
    return int(m.group(1)) - 1 if m else zlib.crc32(family.encode("utf-8"))


def family_seed(exam_seed, family: str) -> int:
    """The seed of the exercise of ``family`` in the exam with seed ``exam_seed`` (see the module doc)."""
    return exercise_seed(exam_seed, spawn_index(family))


def parse_families(text: str) -> tuple[str, ...]:
    """``"ex1,ex5"`` as a tuple of registered family keys (``ValueError`` naming what is wrong)."""
    from helpers.exercises import MODULES

    names = tuple(name.strip() for name in str(text).split(","))
    if not any(names) or not all(names):
        raise ValueError(f"--families needs family keys separated by commas, got {text!r}")
    unknown = [n for n in names if n not in MODULES]
    if unknown:
        raise ValueError(f"unknown family {unknown[0]!r}: choose one of {', '.join(MODULES)}")
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ValueError(f"family {twice[0]!r} is listed twice: an exam has one exercise per family")
    return names


def writable_folder(path: Path) -> str | None:
    """Why ``path`` cannot be used as an output folder, or None when it can (it is made if missing)."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / ".write-test"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        return f"cannot write to the output folder {str(path)!r}: {exc.strerror or exc}"
    return None


@dataclass
class Exam:
    seed: int | None           # the exam seed (None for a single variant written alone)
    variants: tuple[Variant, ...]

    @property
    def families(self) -> tuple[str, ...]:
        return tuple(v.family for v in self.variants)

    @property
    def title(self) -> str:
        if self.seed is None:
            v = self.variants[0]
            return f"Robotics 2 — generated exercise {v.family}, seed {v.seed}"
        return f"Robotics 2 — generated exam, seed {self.seed}"


def make_exam(seed, families: Sequence[str] = EXAM_FAMILIES) -> Exam:
    """Draw, solve and verify the exam's exercises (``generate`` for each, with its ``family_seed``)."""
    seed = seed_value(seed)
    families = parse_families(families if isinstance(families, str) else ",".join(families))
    return Exam(seed, tuple(generate(name, family_seed(seed, name)) for name in families))


def single(name: str, seed) -> Exam:
    """One exercise on its own (``variant`` command)."""
    return Exam(None, (generate(name, seed_value(seed)),))


# ---------------------------------------------------------------------------------------------------
# answers.json
# ---------------------------------------------------------------------------------------------------
def answers_document(exam: Exam) -> dict:
    """The content of ``answers.json`` (see ``answers.schema.json``)."""
    exercises = []
    for number, v in enumerate(exam.variants, start=1):
        exercises.append({"number": number, **v.to_json(), "verified": v.verified})
    return {"$schema": SCHEMA_ID, "format": "r2-answers", "version": 1, "exam_seed": exam.seed,
            "seed_rule": seed_rule(exam), "exercises": exercises}


def seed_rule(exam: Exam) -> str | None:
    """The ``seed_rule`` text of ``answers.json``: the positional one for the default four, by family else."""
    if exam.seed is None:
        return None
    return SEED_RULE if exam.families == EXAM_FAMILIES else FAMILY_SEED_RULE


def dumps(document: dict) -> str:
    """Canonical JSON text, like ``Variant.dumps``: sorted keys; NaN or infinity is an error."""
    try:
        return json.dumps(document, sort_keys=True, indent=1, ensure_ascii=False, allow_nan=False) + "\n"
    except ValueError as exc:
        raise ValueError(f"answers.json: a value is not finite ({exc})") from None
    except TypeError as exc:
        raise ValueError(f"answers.json: the data must be plain JSON values ({exc})") from None


def schema() -> dict:
    return json.loads(SCHEMA_PATH.read_text())


# ---------------------------------------------------------------------------------------------------
# The pages
# ---------------------------------------------------------------------------------------------------
def format_number(x: float) -> str:
    """How a value is printed on the solution page: 6 significant digits, no "-0"."""
    text = f"{float(x):.6g}"
    return "0" if text in ("-0", "0") else text


def format_value(a: Answer | dict) -> str:
    """An answer's value as the solution page prints it (an ``Answer`` or its ``to_json`` dict)."""
    kind, value, expression = (a["kind"], a["value"], a["expression"]) if isinstance(a, dict) else \
        (a.kind, a.value, a.expression)
    if kind == "number":
        return format_number(value)
    if kind == "vector":
        return "(" + ", ".join(format_number(x) for x in value) + ")"
    return expression


def tolerance_text(a: Answer | dict) -> str:
    """What the checker accepts (an ``Answer`` or its ``to_json`` dict): a number by its digits
    (``helpers.grading.check``), a formula by its values at the stored points."""
    kind, rtol, atol = (a["kind"], a["rtol"], a["atol"]) if isinstance(a, dict) else (a.kind, a.rtol, a.atol)
    if kind == "expression":
        return f"at its points: rtol {rtol:g}, atol {atol:g}"
    return f"4 significant digits (a 0 within {atol:g})"


def _e(text: str) -> str:
    return html.escape(text, quote=True)


def _label(a: Answer) -> str:
    return f"\\({_e(a.label)}\\)"


def _unit(a: Answer) -> str:
    return _e(a.unit) if a.unit else "—"


def figure_alt(v: Variant, fig) -> str:
    """Alt text of a variant's figure: the family's own, as an ``alt`` attribute of its ``draw_figure``
    function or as ``data['figure_alt']``, else one built from the title and the axes' titles."""
    for alt in (getattr(v.draw_figure, "alt", None), v.data.get("figure_alt")):
        if isinstance(alt, str) and alt.strip():
            return alt.strip()
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    return f"Figure of the exercise “{v.title}”" + (": " + "; ".join(titles) if titles else "")


def write_figure(v: Variant, path: Path) -> str | None:
    """Draw ``v.draw_figure`` into ``path`` (SVG, reproducible: no date, fixed ids); its alt text."""
    if v.draw_figure is None:
        return None
    import matplotlib
    from matplotlib.backends.backend_svg import FigureCanvasSVG
    from matplotlib.figure import Figure

    with matplotlib.rc_context({"svg.hashsalt": f"{v.family}-{v.seed}", "svg.fonttype": "path"}):
        fig = Figure(figsize=FIGURE_SIZE)
        FigureCanvasSVG(fig)
        v.draw_figure(fig)
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, format="svg", metadata={"Date": None, "Creator": None}, bbox_inches="tight")
    return figure_alt(v, fig)


def figure_png(v: Variant, dpi: int = 110) -> tuple[bytes, str] | None:
    """``v.draw_figure`` as PNG bytes (no date or software stamp, so the same seed gives the same
    bytes) and its alt text; None when the variant has no figure. For places that take a bitmap
    more safely than an SVG (a Moodle question's embedded file)."""
    if v.draw_figure is None:
        return None
    import io

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=FIGURE_SIZE)
    FigureCanvasAgg(fig)
    v.draw_figure(fig)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi, metadata={"Software": None}, bbox_inches="tight")
    return buffer.getvalue(), figure_alt(v, fig)


def _asked(v: Variant) -> str:
    items = []
    for a in v.answers:
        kind = {"number": "a number", "vector": "a vector", "expression": "an expression"}[a.kind]
        unit = f" [{_e(a.unit)}]" if a.unit else ""
        note = f" — {_e(a.note)}" if a.note else ""
        items.append(f"<li>{_label(a)}{unit}: {kind}{note}</li>")
    return "<h3>Answers asked (kind, unit)</h3>\n<ol>\n" + "\n".join(items) + "\n</ol>\n"


def _answers_table(v: Variant) -> str:
    rows = "\n".join(
        f"<tr><td><code>{_e(a.name)}</code></td><td>{_label(a)}</td><td class=\"value\"><code>{_e(format_value(a))}</code>"
        f"</td><td>{_unit(a)}</td><td>{tolerance_text(a)}</td></tr>" for a in v.answers)
    return ("<h3>Answers</h3>\n<table class=\"answers\">\n<thead><tr><th>name</th><th>quantity</th><th>value</th>"
            f"<th>unit</th><th>tolerance</th></tr></thead>\n<tbody>\n{rows}\n</tbody>\n</table>\n")


def _checks(v: Variant) -> str:
    items = "\n".join(f"<li>{'passed' if c.passed else 'FAILED'}: {_e(c.name)} — {_e(c.detail)}</li>" for c in v.checks)
    return f"<h3>Verification</h3>\n<ul>\n{items}\n</ul>\n"


def _figure(number: int, alt: str | None) -> str:
    if alt is None:
        return ""
    return (f'<figure><img src="figures/figure{number}.svg" alt="{_e(alt)}">'
            f"<figcaption>Figure {number}.</figcaption></figure>\n")


def page_bodies(exam: Exam, alts: Sequence[str | None]) -> tuple[str, str]:
    """The statement and solution pages' bodies (HTML fragments)."""
    seeds = ", ".join(f"{v.family}: {v.seed}" for v in exam.variants)
    head = f"<h1>{_e(exam.title)}</h1>\n<p class=\"seeds\">Exercise seeds: {seeds}.</p>\n"
    statement, solution = [head], [head.replace("</h1>", " — solution</h1>", 1)]
    for number, (v, alt) in enumerate(zip(exam.variants, alts), start=1):
        open_ = f'<section class="exercise" id="exercise-{number}">\n<h2>Exercise {number}: {_e(v.title)}</h2>\n'
        statement.append(open_ + markdown_html(v.statement) + _figure(number, alt) + _asked(v) + "</section>\n")
        solution.append(open_ + markdown_html(v.statement) + _figure(number, alt) + "<h3>Solution</h3>\n"
                        + markdown_html(v.solution) + _answers_table(v) + _checks(v) + "</section>\n")
    return "".join(statement), "".join(solution)


def copy_mathjax(out: Path) -> Path:
    """Copy the parts of the vendored MathJax the pages need into ``out/vendor/mathjax``."""
    source = MATHJAX_DIR
    if not (source / "tex-mml-chtml.js").is_file():
        raise FileNotFoundError(f"MathJax is not vendored at {source}: run `make vendor` (or set R2_MATHJAX)")
    target = out / "vendor" / "mathjax"
    for part in MATHJAX_PARTS:
        src, dst = source / part, target / part
        if src.is_dir():
            shutil.copytree(src, dst, dirs_exist_ok=True)
        elif src.is_file():
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, dst)
    return target


def write(exam: Exam, out, pdf: bool = True) -> dict[str, Path]:
    """Write the exam's files into ``out`` (made if needed); the paths written, by name."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = {}
    alts = []
    for number, v in enumerate(exam.variants, start=1):
        path = out / "figures" / f"figure{number}.svg"
        alt = write_figure(v, path)
        alts.append(alt)
        if alt is not None:
            paths[f"figure{number}"] = path
    copy_mathjax(out)
    statement, solution = page_bodies(exam, alts)
    src = "vendor/mathjax/tex-mml-chtml.js"
    for name, body, title in (("statement", statement, exam.title), ("solution", solution, exam.title + " — solution")):
        paths[name] = out / f"{name}.html"
        paths[name].write_text(html_page(title, body, src), encoding="utf-8")
    paths["answers"] = out / "answers.json"
    paths["answers"].write_text(dumps(answers_document(exam)), encoding="utf-8")
    if pdf:
        from helpers.publish.pdf import print_pdfs

        pdfs = print_pdfs([paths["statement"], paths["solution"]])
        paths.update({f"{name}_pdf": p for name, p in zip(("statement", "solution"), pdfs)})
    return paths


def summary(exam: Exam) -> str:
    """A plain-text summary for the terminal: each exercise, its answers and its checks."""
    lines = [exam.title]
    for number, v in enumerate(exam.variants, start=1):
        lines.append(f"\nExercise {number} [{v.family}, seed {v.seed}]: {v.title}")
        lines.append("  data: " + json.dumps(v.data, sort_keys=True, ensure_ascii=False))
        for a in v.answers:
            unit = f" {a.unit}" if a.unit else ""
            lines.append(f"  {a.name} ({a.kind}) = {format_value(a)}{unit}  [{tolerance_text(a)}]")
        for c in v.checks:
            lines.append(f"  check {'passed' if c.passed else 'FAILED'}: {c.name}: {c.detail}")
    return "\n".join(lines)
