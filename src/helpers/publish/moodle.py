"""A Moodle question bank of generated exercises: ``python -m helpers.practice moodle --seeds A-B --out bank.xml``.

The file is Moodle XML (the ``quiz`` format of Moodle's question import, "Moodle XML format"):

    <quiz>
      <question type="category">   <category><text>$course$/top/Robotics 2/ex1 ...</text></category>
      <question type="cloze">       one per exercise variant of that family, then the next category ...
    </quiz>

A ``category`` question sets the category of the questions after it (one category per family), so
that a quiz can draw one random question per category and every student gets a variant of their own.

Each exercise variant is one Cloze ("embedded answers", qtype multianswer) question:

- ``questiontext`` (format html, in CDATA) holds the statement as HTML with its math as TeX between
  ``\\( \\)`` and ``\\[ \\]`` (``render.markdown_html``), typeset by Moodle's MathJax filter; the figure
  as ``<img src="@@PLUGINFILE@@/<name>.png" alt="...">`` with the PNG in a ``<file name=... path="/"
  encoding="base64">`` element of the question text (a PNG rather than the exam's SVG: every Moodle
  shows a PNG, while SVG files may be served as downloads or sanitized);
- each number, and each entry of a vector (a matrix row by row, in a table), is a subquestion
  ``{1:NUMERICAL:=value:tolerance#feedback~%0%mistake:tolerance#message}``. Moodle's tolerance is
  absolute and fixed, so it is the one the practice pages' rule (``helpers.grading.check``) gives an
  answer typed with 4 significant digits: 1.1 units of the value's 4th significant digit
  (``answer.tolerance``; SARP.moodle's ±1.1 units, the 0.1 a margin so that no verdict hangs on
  floating-point rounding), and the answer's zero tolerance ``atol`` for a value that is exactly 0. A
  number given with 4 digits (or fewer, when they are right to 4) so gets the same verdict as on the
  page and in ``grade``; the question text asks for 4 significant digits. The typical mistakes the
  family stores (``Answer.mistakes``) are 0 % alternatives with their messages and the same rule's
  tolerance, after the right answer; since Moodle takes the first that matches, a mistake whose value
  for that entry lies within the right answer's tolerance is not written (no one would be shown it);
- an expression answer (Cloze cannot read a formula) is asked as its value at its first stored
  sample point, which the text states, with the same tolerance as a number of that value;
- ``generalfeedback`` holds the worked solution, shown after the attempt.

Numbers are written as Moodle's NUMBER_REGEX reads them, ``-?digits.digits`` (no exponent), with the
shortest digits that give back the same float. In a feedback text the characters that the Cloze
syntax uses, ``} # ~ / " \\``, are written as HTML character references (``&#125;`` ...), which
Moodle's parser does not take for syntax and decodes (html_entity_decode) when it stores the
feedback; ``<``, ``>`` and ``&`` are escaped as in any HTML.

A question's exercise is the one of that family in the exam of that seed (``exam.family_seed``), so
the bank for seeds 2025-2054 holds exactly the exercises of ``exams --seeds 2025-2054``. The same
seeds give the same bytes.
"""
from __future__ import annotations

import base64
import html
import re
from decimal import ROUND_FLOOR, Decimal
from typing import Sequence

import numpy as np

from helpers.publish import exam as E
from helpers.publish.render import markdown_html
from helpers.exercises import generate
from helpers.exercises.variant import Variant
from helpers.grading.answer import Answer, tolerance

TOP = "$course$/top/Robotics 2 generated exercises"
PENALTY = "0.3333333"
#: What the Cloze syntax reads in an answer or feedback, as character references.
CLOZE_CHARACTERS = {"}": "&#125;", "#": "&#35;", "~": "&#126;", "/": "&#47;", '"': "&#34;", "\\": "&#92;"}


def number(x: float) -> str:
    """A value as Moodle's Cloze parser reads it: positional (no exponent), shortest round trip."""
    x = float(x)
    if not np.isfinite(x):
        raise ValueError(f"a Moodle answer must be finite, got {x}")
    text = np.format_float_positional(x, unique=True, trim="-")
    return "0" if text in ("-0", "0") else text


def tolerance_text(value: float, a: Answer) -> str:
    """Moodle's absolute tolerance for ``value``: the page's tolerance of a number typed with 4
    significant digits (``answer.tolerance``: 1.1 units of its 4th digit, ``atol`` for 0), written
    positionally (a zero tolerance rounded down to 4 significant digits, never laxer than the page)."""
    exact = tolerance(float(value), a.atol)
    if not exact > 0:
        return "0"
    d = Decimal(repr(exact))
    return format(d.quantize(Decimal(1).scaleb(d.adjusted() - 3), rounding=ROUND_FLOOR).normalize(), "f")


def moodle_tolerance(value: float, a: Answer) -> float:
    return float(tolerance_text(value, a))


def feedback_text(text: str) -> str:
    """Plain text as a Cloze feedback: HTML-escaped, and the Cloze syntax characters as references."""
    escaped = html.escape(text, quote=False)
    return "".join(CLOZE_CHARACTERS.get(ch, ch) for ch in escaped)


def subquestion(value: float, a: Answer, mistakes: Sequence[tuple[float, str]] = (), weight: int = 1) -> str:
    """``{weight:NUMERICAL:=value:tol#correct~%0%wrong:tol#message...}``."""
    parts = [f"={number(value)}:{tolerance_text(value, a)}#{feedback_text('correct')}"]
    for wrong, message in mistakes:
        if abs(float(wrong) - float(value)) <= moodle_tolerance(value, a):
            continue                       # Moodle would take the right answer first: never shown
        parts.append(f"%0%{number(wrong)}:{tolerance_text(wrong, a)}#{feedback_text(message)}")
    return "{" + f"{weight}:NUMERICAL:" + "~".join(parts) + "}"


def _entry_mistakes(a: Answer, index: int) -> list[tuple[float, str]]:
    out = []
    for m in a.mistakes:
        if a.kind == "expression":
            if m.values:
                out.append((m.values[0], m.message))
        elif isinstance(m.value, tuple):
            out.append((m.value[index], m.message))
        elif m.value is not None:
            out.append((m.value, m.message))
    return out


def _label(a: Answer) -> str:
    return f"\\({html.escape(a.label, quote=False)}\\)"


def _unit(a: Answer) -> str:
    return f" {html.escape(a.unit)}" if a.unit else ""


def _point(point: dict) -> str:
    return ", ".join(f"<code>{html.escape(name)}</code> = {number(value)}" for name, value in point.items())


def answer_html(a: Answer) -> tuple[str, int]:
    """The answer's line(s) with its subquestions; the number of subquestions."""
    if a.kind == "number":
        return f"<p>{_label(a)} = {subquestion(a.value, a, _entry_mistakes(a, 0))}{_unit(a)}</p>\n", 1
    if a.kind == "vector" and len(a.shape) == 2:
        rows, cols = a.shape
        cells = "\n".join("<tr>" + "".join(f"<td>{subquestion(a.value[r * cols + c], a, _entry_mistakes(a, r * cols + c))}</td>"
                                           for c in range(cols)) + "</tr>" for r in range(rows))
        return (f"<p>{_label(a)}{_unit(a) and ' [' + _unit(a).strip() + ']'}, entry by entry:</p>\n"
                f"<table class=\"r2-matrix\">\n{cells}\n</table>\n"), rows * cols
    if a.kind == "vector":
        fields = ", ".join(subquestion(x, a, _entry_mistakes(a, i)) for i, x in enumerate(a.value))
        return f"<p>{_label(a)} = ({fields}){_unit(a)}</p>\n", len(a.value)
    point, value = a.points[0], a.values[0]
    return (f"<p>{_label(a)} is an expression; give its value at {_point(point)}: "
            f"{subquestion(value, a, _entry_mistakes(a, 0))}{_unit(a)}</p>\n"), 1


def figure_name(v: Variant) -> str:
    return f"{v.family}-seed{v.seed}.png"


def cdata(text: str) -> str:
    return "<![CDATA[" + text.replace("]]>", "]]]]><![CDATA[>") + "]]>"


def _xml(text: str) -> str:
    return html.escape(text, quote=True)


def question_xml(v: Variant, exam_seed: int) -> str:
    """One Cloze question for variant ``v`` (of the exam with seed ``exam_seed``)."""
    figure = E.figure_png(v)
    parts = [markdown_html(v.statement)]
    files = ""
    if figure is not None:
        png, alt = figure
        parts.append(f'<p><img src="@@PLUGINFILE@@/{figure_name(v)}" alt="{_xml(alt)}" '
                     'style="max-width: 100%; height: auto;"></p>\n')
        files = (f'\n      <file name="{figure_name(v)}" path="/" encoding="base64">'
                 f"{base64.b64encode(png).decode('ascii')}</file>")
    parts.append("<p>Answers (numbers in SI units; give 4 significant digits):</p>\n")
    parts += [answer_html(a)[0] for a in v.answers]
    name = f"{v.family} · exam {exam_seed} · seed {v.seed}: {v.title}"
    return (
        '  <question type="cloze">\n'
        f"    <name><text>{_xml(name)}</text></name>\n"
        f'    <questiontext format="html">\n      <text>{cdata("".join(parts))}</text>{files}\n    </questiontext>\n'
        f'    <generalfeedback format="html">\n      <text>{cdata(markdown_html(v.solution))}</text>\n'
        "    </generalfeedback>\n"
        f"    <penalty>{PENALTY}</penalty>\n    <hidden>0</hidden>\n"
        f"    <idnumber>r2-{_xml(v.family)}-{v.seed}</idnumber>\n"
        "  </question>\n")


def category_path(family: str, title: str) -> str:
    """The family's category under ``TOP`` (a "/" in a name is written "//", as Moodle reads paths)."""
    return f"{TOP}/{family}: {title.replace('/', '//')}"


def category_xml(family: str, title: str) -> str:
    return ('  <question type="category">\n'
            f"    <category><text>{_xml(category_path(family, title))}</text></category>\n"
            f'    <info format="html"><text>{cdata(f"Generated and verified variants of {html.escape(title)}.")}</text></info>\n'
            "  </question>\n")


def _one(task: tuple[str, int]) -> tuple[str, str | None, str | None]:
    """Worker: (family title, question XML, error) for one family and exam seed."""
    family, seed = task
    try:
        v = generate(family, E.family_seed(seed, family))
        return v.title, question_xml(v, seed), None
    except Exception as exc:
        return "", None, f"{family}, exam seed {seed}: {type(exc).__name__}: {exc}"


def bank_xml(seeds: Sequence[int], families: Sequence[str], jobs: int = 1) -> str:
    """The whole file: per family, its category and one question per seed (``RuntimeError`` naming
    every variant that failed)."""
    from helpers.publish.classset import map_tasks, preload
    from helpers.exercises import family as family_of

    preload(families)
    tasks = [(f, s) for f in families for s in seeds]
    results = map_tasks(_one, tasks, jobs)
    failed = [error for _, _, error in results if error]
    if failed:
        raise RuntimeError(f"{len(failed)} of {len(tasks)} variants failed: " + "; ".join(failed))
    out = ['<?xml version="1.0" encoding="UTF-8"?>\n<quiz>\n']
    for i, f in enumerate(families):
        out.append(category_xml(f, family_of(f).title))
        out += [xml for _, xml, _ in results[i * len(seeds):(i + 1) * len(seeds)]]
    out.append("</quiz>\n")
    return "".join(out)


# ---------------------------------------------------------------------------------------------------
# Reading the Cloze syntax back (the tests, and anyone checking a file): Moodle's own regular
# expressions (question/type/multianswer/questiontype.php), in Python's syntax.
# ---------------------------------------------------------------------------------------------------
NUMBER_REGEX = r"-?(?:(?:[0-9]+[.,]?[0-9]*|[.,][0-9]+)(?:[eE][-+]?[0-9]+)?)"
_FRACTION = r"=|%(-?[0-9]+)%"
_ANSWER = r".+?(?<!\\)(?<!&)(?<!&amp;)(?=[~#}]|$)"
_FEEDBACK = r".*?(?<!\\)(?=[~}]|$)"
_ALTERNATIVE = f"({_FRACTION})?({_ANSWER})(#({_FEEDBACK}))?"
ANSWER_REGEX = re.compile(r"\{([0-9]*):(NUMERICAL|NM|MULTICHOICE|MC|SHORTANSWER|SA|MW):(" + _ALTERNATIVE
                          + "(?:~" + _ALTERNATIVE + ")*)\\}", re.S)
_NUMERICAL = re.compile(f"^({NUMBER_REGEX})(?::({NUMBER_REGEX}))?$")


def read_subquestions(text: str) -> list[list[dict]]:
    """Every subquestion of a Cloze text, in order, as its alternatives: {fraction, value, tolerance,
    feedback} (feedback with its character references decoded, as Moodle stores it)."""
    out = []
    for m in ANSWER_REGEX.finditer(text):
        if m.group(2) not in ("NUMERICAL", "NM"):
            raise ValueError(f"not a NUMERICAL subquestion: {m.group(0)[:60]}")
        rest, alternatives = m.group(3), []
        alt = re.compile("~?" + _ALTERNATIVE, re.S)
        while rest and (a := alt.match(rest)):
            fraction = 1.0 if a.group(1) == "=" else (0.01 * int(a.group(2)) if a.group(2) else 0.0)
            n = _NUMERICAL.match(a.group(3))
            if not n:
                raise ValueError(f"not a number with a tolerance: {a.group(3)!r}")
            alternatives.append({"fraction": fraction, "value": float(n.group(1).replace(",", ".")),
                                 "tolerance": float(n.group(2).replace(",", ".")) if n.group(2) else 0.0,
                                 "value_text": n.group(1),
                                 "feedback": html.unescape(a.group(5) or "").replace("\\}", "}").replace("\\#", "#")})
            rest = rest[a.end():]
        out.append(alternatives)
    return out


#: Moodle's qtype_numerical_answer::get_tolerance_interval adds 10^-precision (PHP's precision, 14 by
#: default) to a nominal tolerance "to make the comparison work correctly" (MDL-3225).
MOODLE_EPSILON = 1e-14


def moodle_grade(alternatives: list[dict], response: float) -> tuple[float, str]:
    """What Moodle gives a response: the fraction and feedback of the first alternative whose
    interval [value - t, value + t], t = tolerance + 1e-14 (Moodle's nominal interval), holds it,
    else (0, "")."""
    for a in alternatives:
        t = abs(a["tolerance"]) + MOODLE_EPSILON
        if a["value"] - t <= response <= a["value"] + t:
            return a["fraction"], a["feedback"]
    return 0.0, ""
