"""The book's Practice part: one MyST page per generated variant, written from fixed seeds.

``SEEDS`` is the one list of what the part holds: family key -> seeds. ``write_pages`` writes, into
``book/practice/`` (``PRACTICE_DIR``):

- ``index.md``: how to type an answer, and the list of the variants;
- per variant ``<key>-<seed>.md``: the statement and its figure in a sphinx-exercise ``exercise``,
  one answer field per asked quantity, and the solution in a folded sphinx-exercise ``solution``
  (which the practice edition, ``hide_solutions``, leaves out);
- per variant ``<key>-<seed>.png``: the figure (matplotlib Agg, no creation metadata, so the same
  seed gives the same bytes);
- ``manifest.json``: which family module and seeds made the pages (for the regeneration test).

Each answer field carries its ``Answer`` as JSON (``data-answer``); assets/static/r2-practice.js
checks what the reader types against it in the page, with no kernel. Regenerating from the seeds
gives identical files (tests/test_practice_pages.py checks the committed pages against this code).
"""
from __future__ import annotations

import html
import json
import re
from pathlib import Path
from typing import Callable, Mapping, Sequence

from helpers.grading.check import check as check_answer
from helpers.grading.check import shorthand_examples, spellings
from helpers.exercises import MODULES
from helpers.exercises import generate
from helpers.exercises.variant import Variant
from helpers.grading.answer import DIGITS, Answer

ROOT = Path(__file__).resolve().parents[3]
PRACTICE_DIR = ROOT / "book" / "practice"

#: The Practice part: ten variants of each of the four families, from these seeds.
SEEDS: dict[str, tuple[int, ...]] = {
    "ex1": tuple(range(101, 111)),
    "ex2": tuple(range(201, 211)),
    "ex3": tuple(range(301, 311)),
    "ex4": tuple(range(401, 411)),
    "ex5": tuple(range(501, 511)),
    "ex6": tuple(range(601, 611)),
    "ex7": tuple(range(701, 711)),
    "ex8": tuple(range(801, 811)),
    "ex9": tuple(range(901, 911)),
    "ex10": tuple(range(1001, 1011)),
    "ex11": tuple(range(1101, 1111)),
    "ex12": tuple(range(1201, 1211)),
    "ex13": tuple(range(1301, 1311)),
    "ex14": tuple(range(1401, 1411)),
    "ex15": tuple(range(1501, 1511)),
}

FAMILY_NAMES = {
    "ex1": "Dynamics by moving frames",
    "ex2": "Redundancy resolution of a planar arm",
    "ex3": "Regulation of an elastic-joint robot",
    "ex4": "Fault detection with the momentum residual",
    "ex5": "Inverse dynamics by Newton-Euler",
    "ex6": "Time scaling under torque bounds",
    "ex7": "Redundancy resolution with task priority",
    "ex8": "Impedance control in contact with a wall",
    "ex9": "Trajectory tracking by computed torque",
    "ex10": "Adaptive control (Slotine-Li)",
    "ex11": "Learning gravity compensation",
    "ex12": "Kinematic calibration of a planar arm",
    "ex13": "Identification of the dynamic coefficients",
    "ex14": "Hybrid force/velocity control on a surface",
    "ex15": "Image-based visual servoing",
}

FIGURE_SIZE = (5.0, 4.0)
FIGURE_DPI = 100
MANIFEST = "manifest.json"


def page_name(v: Variant) -> str:
    return f"{v.family}-{v.seed}"


def page_title(v: Variant) -> str:
    """The page's heading (and its sidebar entry): the variant's title, which names what differs
    (joints, task, gravity, law, fault), and its seed, which tells apart two variants that agree."""
    return v.title if str(v.seed) in v.title else f"{v.title}, seed {v.seed}"


def joints(v: Variant) -> int | None:
    """The number of joints of the variant's robot, from its data (``n`` or ``joints``, or the letters of
    ``robot``); None when the exercise has no robot (a free camera) or does not say."""
    data = v.data if isinstance(v.data, dict) else {}
    for key in ("n", "joints"):
        if isinstance(data.get(key), int) and not isinstance(data.get(key), bool):
            return data[key]
    robot = data.get("robot")
    if isinstance(robot, str) and (m := re.fullmatch(r"(\d)R", robot)):  # "2R"
        return int(m.group(1))
    return len(robot) if isinstance(robot, str) and robot and set(robot) <= set("RP") else None


def difficulty(v: Variant) -> str:
    """The index's measure of size: the number of joints and of answers to give."""
    n = joints(v)
    answers = f"{len(v.answers)} answer{'s' if len(v.answers) != 1 else ''}"
    return f"{n} joint{'s' if n != 1 else ''}, {answers}" if n else answers


def index_entry(v: Variant) -> str:
    """One line of the index: the page (its title names what differs) and its size."""
    return f"- {{ref}}`practice-{page_name(v)}` ({difficulty(v)})"


# ---------------------------------------------------------------------------------------------------
# Figures
# ---------------------------------------------------------------------------------------------------
def write_figure(v: Variant, path: Path) -> bool:
    """The variant's figure as a PNG with no time or software stamp; False when it has none."""
    if v.draw_figure is None:
        return False
    import matplotlib
    from matplotlib.figure import Figure

    with matplotlib.rc_context({"svg.hashsalt": "r2-practice", "path.simplify": True}):
        fig = Figure(figsize=FIGURE_SIZE, dpi=FIGURE_DPI)
        v.draw_figure(fig)
        fig.savefig(path, format="png", dpi=FIGURE_DPI, metadata={"Software": None})
    return True


def figure_alt(v: Variant) -> str:
    """What the figure shows (its alt text and caption): ``data["figure_alt"]``, else the ``alt`` of the
    variant's drawing function, else its title."""
    alt = v.data.get("figure_alt") if isinstance(v.data, dict) else None
    alt = alt or getattr(v.draw_figure, "alt", None)
    return str(alt or f"The figure of the exercise: {v.title}").strip()


def figure_caption(v: Variant) -> str:
    """The caption under the figure: the same words as its alt text, ending with one full stop."""
    return figure_alt(v).rstrip(".") + "."


# ---------------------------------------------------------------------------------------------------
# Answer fields
# ---------------------------------------------------------------------------------------------------
def variable_hint(variable: str) -> str:
    """A variable as the hint names it, with its other accepted spellings: ``qd1 = q̇1 (or dq1, q1dot)``."""
    dot = re.fullmatch(r"qd(\d+)", variable)
    name = f"{variable} = q\u0307{dot.group(1)}" if dot else variable
    other = spellings(variable)
    return f"{name} (or {', '.join(other)})" if other else name


def answer_hint(a: Answer) -> str:
    """What to type, under the field (plain text): every accepted form and spelling of this answer."""
    unit = f"; the unit may follow ({a.unit})" if a.unit else ""
    digits = f"at least {DIGITS} significant digits (0.4343, not 0.434); a decimal point, not a comma"
    if a.kind == "number" and float(a.value).is_integer() and a.rtol == 0 and a.atol < 1:
        hint = f"a whole number{unit}"
    elif a.kind == "number":
        hint = f"a number: 0.25, -1.5e-3, pi/4, sqrt(2)/2, 2pi; {digits}{unit}"
    elif a.kind == "vector" and len(a.shape) == 2:
        r, c = a.shape
        hint = (f"a {r}×{c} matrix row by row: [[a, b], [c, d]], or rows separated by ';' "
                f"(a b; c d), or its {r * c} entries row by row; {digits}{unit}")
    elif a.kind == "vector":
        hint = (f"{len(a.value)} numbers, in ( ) or [ ] or bare, separated by commas, semicolons or spaces: "
                f"(0.1, -0.2), [0.1 -0.2], 0.1; -0.2; {digits}{unit}")
    else:
        hint = ("a formula in " + ", ".join(variable_hint(v) for v in a.variables) if a.variables
                else "a number or a formula of numbers (pi, sqrt(2), ...)")
        short = shorthand_examples(a.variables)
        if short:
            hint += "; shorthands such as " + ", ".join(short[:4]) + " are read"
        if a.variables:
            hint += "; products as 2*q2, 2q2 or q2 qd1, m3(d_c3 - q3)^2"
        hint += "; ^ or ** for powers; a decimal of 3 or more significant digits is read as rounded"
    if a.note:
        hint += f". {a.note}"
    return hint


def page_answer_json(a: Answer) -> dict:
    """The Answer as the page holds it: points, values, tolerances and mistakes, but not the correct
    expression's text (the folded solution shows it; a page's data should not give it away)."""
    d = a.to_json()
    d.pop("expression", None)
    return d


def answer_field(v: Variant, a: Answer) -> str:
    """The HTML of one answer field: label (with math), input, button, live feedback. One line per
    element and no blank line, so that MyST keeps it as one raw HTML block. ``data-page``,
    ``data-name`` and ``data-page-answers`` are where the page keeps the reader's progress."""
    fid = f"r2-{v.family}-{v.seed}-{a.name}".replace("_", "-")
    unit = f" [{html.escape(a.unit)}]" if a.unit else ""
    data = html.escape(json.dumps(page_answer_json(a), sort_keys=True, ensure_ascii=False, separators=(",", ":")),
                       quote=True)
    label = html.escape(a.label, quote=False)
    return "\n".join([
        f'<div class="r2-answer" data-kind="{a.kind}" data-page="{page_name(v)}" data-name="{html.escape(a.name)}" '
        f'data-page-answers="{len(v.answers)}" data-answer="{data}">',
        f'<label for="{fid}"><span class="math notranslate nohighlight">\\({label}\\)</span>{unit}'
        f'<span class="r2-sr-only"> (answer {html.escape(a.name)})</span></label>',
        f'<input id="{fid}" class="r2-answer-input" type="text" autocomplete="off" autocapitalize="off" '
        f'spellcheck="false" aria-describedby="{fid}-hint {fid}-feedback">',
        '<button type="button" class="r2-answer-check">Check</button>',
        f'<div id="{fid}-hint" class="r2-answer-hint">{html.escape(answer_hint(a))}</div>',
        f'<div id="{fid}-feedback" class="r2-answer-feedback" role="status" aria-live="polite"></div>',
        "</div>",
    ])


def progress_block(variants: Sequence[Variant], modules: Mapping[str, str] | None = None) -> str:
    """The index's progress: per kind, how many of its exercises this browser has solved (every
    answer correct, kept in localStorage by the pages), and a button that clears it. Raw HTML, one
    block; r2-practice.js fills the counts. Nothing is sent anywhere."""
    by_family: dict[str, list[str]] = {}
    for v in variants:
        by_family.setdefault(v.family, []).append(page_name(v))
    if not by_family:
        return ""
    data = html.escape(json.dumps(by_family, sort_keys=True, separators=(",", ":")), quote=True)
    items = [f'<li class="r2-progress-kind" data-kind="{key}">{html.escape(family_title(key, modules or MODULES))}: '
             f'<span class="r2-progress-count">0</span> of {len(pages)} solved</li>'
             for key, pages in by_family.items()]
    return "\n".join([
        f'<div class="r2-progress" data-kinds="{data}" role="region" aria-label="Your progress">',
        "<p><strong>Your progress</strong> (kept in this browser only; nothing is sent anywhere):</p>",
        '<ul class="r2-progress-list">', *items, "</ul>",
        '<button type="button" class="r2-progress-clear">Clear my progress</button>',
        '<span class="r2-progress-note" role="status" aria-live="polite"></span>',
        "</div>",
    ]) + "\n"


# ---------------------------------------------------------------------------------------------------
# Pages
# ---------------------------------------------------------------------------------------------------
def variant_page(v: Variant, figure: str | None) -> str:
    name = page_name(v)
    fields = "\n".join(answer_field(v, a) for a in v.answers)
    figure_md = ""
    if figure:
        figure_md = (f"```{{figure}} {figure}\n:alt: {figure_alt(v)}\n:width: 420px\n:name: fig-{name}\n\n"
                     f"{html.escape(figure_caption(v), quote=False)}\n```\n\n")
    return (
        f"(practice-{name})=\n"
        f"# {page_title(v)}\n\n"
        f"<!-- Generated by scripts/make_practice_pages.py from family {v.family}, seed {v.seed}: "
        f"do not edit, regenerate. -->\n\n"
        f"````{{exercise}}\n:label: exercise-{name}\n:nonumber:\n\n"
        f"{v.statement.strip()}\n\n"
        f"{figure_md}"
        f"**Your answers.** Type each one and press Enter (or *Check*). The page checks it; "
        f"nothing is sent anywhere.\n\n"
        f'<div class="r2-answers">\n{fields}\n</div>\n'
        f"````\n\n"
        f"````{{solution}} exercise-{name}\n:label: solution-{name}\n:class: dropdown\n\n"
        f"{v.solution.strip()}\n"
        f"````\n"
    )


def family_title(key: str, modules: Mapping[str, str]) -> str:
    """The heading of a family on the index: the exam's name for it, else its module's ``TITLE``."""
    if key in FAMILY_NAMES:
        return FAMILY_NAMES[key]
    from importlib import import_module
    try:
        return str(import_module(modules[key]).TITLE)
    except (KeyError, ImportError, AttributeError):
        return key


def index_page(variants: Sequence[Variant], modules: Mapping[str, str] | None = None) -> str:
    lines = [
        "(practice)=",
        "# Practice",
        "",
        "New exercises of the exam's four kinds and of the course's other kinds, generated from fixed "
        "seeds, solved and verified by the same code as the worked exercises. Each page checks your "
        "answers itself, in the browser, with no kernel and no network: type an answer and press Enter.",
        "",
        "**How to type an answer.**",
        "",
        "- A number: `0.25`, `-1.5e-3`, `pi/4`, `sqrt(2)/2`, with its unit after it if you like (`-4.5 N`). "
        f"Give at least {DIGITS} significant digits, for each entry of a vector: a value rounded to the digits you "
        "type is right.",
        "- A vector: in `( )` or `[ ]` or bare, its entries separated by commas, semicolons or spaces, "
        "`0.1, -0.2, 0.3`. A matrix row by row: `[[a, b], [c, d]]` or `a b; c d`. Use a decimal point, "
        "not a comma.",
        "- A formula: plain syntax, `I_c3z + m3*d_c3^2`, `cos(q2)`, `^` or `**` for powers; products may "
        "be written `2q2`, `q2 qd1` or `m3(d_c3 - q3)^2`. `m_2` and `m2`, `d_c3` and `dc3`, `qd1`, `dq1` "
        "and `q1dot` (for q̇1) are read alike. The book's shorthands are read: `c2` = cos(q2), `s23` = "
        "sin(q2 + q3), `c12` = cos(q1 + q2). Functions: sin, cos, tan, asin, acos, atan, sqrt, exp, log, abs.",
        "- A formula is checked by its values at a few random points of its variables; any correct form "
        "is accepted. When an answer is wrong, the feedback names a point where it differs and the two "
        "values there, or the typical mistake it matches (a sign flipped, a term left out, a matrix "
        "transposed, one entry wrong).",
        "",
        "The solutions fold out under each exercise (the practice edition, `make book-practice`, has none).",
        "",
    ]
    lines += [progress_block(variants, modules)] if variants else []
    by_family: dict[str, list[Variant]] = {}
    for v in variants:
        by_family.setdefault(v.family, []).append(v)
    for key, vs in by_family.items():
        lines += [f"## {family_title(key, modules or MODULES)}", ""]
        lines += [index_entry(v) for v in vs]
        lines.append("")
    if not variants:
        lines += ["No variants are generated yet: `python scripts/make_practice_pages.py` writes them.", ""]
    return "\n".join(lines)


def self_check(v: Variant) -> None:
    """Every stored answer, typed as it is stored, is read and accepted by the checker."""
    for a in v.answers:
        if a.kind == "expression":
            typed = a.expression
        elif a.kind == "vector":
            typed = ", ".join(repr(float(x)) for x in a.value)
        else:
            typed = repr(float(a.value))
        feedback = check_answer(a, typed)
        if not feedback.correct:
            raise ValueError(f"{v.family} seed {v.seed}, answer {a.name!r}: its own stored answer "
                             f"{typed!r} gives {feedback.message!r}")


def family_number(key: str) -> tuple:
    """The sort key of a family: its number for ``exN`` (ex2 before ex10), then the key itself."""
    digits = key[2:] if key.startswith("ex") else ""
    return (int(digits), key) if digits.isdigit() else (10**9, key)


def write_pages(out_dir: Path = PRACTICE_DIR, seeds: Mapping[str, Sequence[int]] = SEEDS,
                make: Callable[[str, int], Variant] = generate,
                modules: Mapping[str, str] | None = None) -> list[Path]:
    """Generate every variant of ``seeds`` and write the part into ``out_dir`` (its old pages removed).

    Returns the written files. ``modules`` records which module made each family (the manifest).
    """
    out_dir = Path(out_dir)
    # the families in the order of their numbers (ex2 before ex10), whatever order they are given in:
    # the manifest stores them with sorted keys, and a regeneration from it must write the same index
    seeds = dict(sorted(seeds.items(), key=lambda kv: family_number(kv[0])))
    # every variant first: a family that fails (or is missing) leaves the committed pages as they are
    variants = []
    for key, family_seeds in seeds.items():
        for seed in family_seeds:
            v = make(key, seed)
            if v.family != key or v.seed != seed:
                raise ValueError(f"asked for {key} seed {seed}, got {v.family} seed {v.seed}")
            self_check(v)
            variants.append(v)
    out_dir.mkdir(parents=True, exist_ok=True)
    for old in out_dir.iterdir():
        if old.is_file() and old.suffix in (".md", ".png", ".json"):
            old.unlink()
    written = []
    for v in variants:
        name = page_name(v)
        png = out_dir / f"{name}.png"
        figure = png.name if write_figure(v, png) else None
        if figure:
            written.append(png)
        page = out_dir / f"{name}.md"
        page.write_text(variant_page(v, figure), encoding="utf-8")
        written.append(page)
    modules = dict(modules or MODULES)
    index = out_dir / "index.md"
    index.write_text(index_page(variants, modules), encoding="utf-8")
    manifest = {"families": {key: {"module": modules.get(key, ""), "seeds": list(s)} for key, s in seeds.items()}}
    (out_dir / MANIFEST).write_text(json.dumps(manifest, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    return [index, out_dir / MANIFEST] + written


def read_manifest(out_dir: Path = PRACTICE_DIR) -> dict:
    return json.loads((Path(out_dir) / MANIFEST).read_text(encoding="utf-8"))
