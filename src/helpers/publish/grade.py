"""Grading typed answers against a class set's key: ``python -m helpers.practice grade``.

    python -m helpers.practice grade --key DIR/key.json --responses answers.csv [--weights w.csv] [--out DIR]

The responses are a CSV file with a header and one row per student and answer; the columns (any
order, others are ignored):

    student     who answered (any text, e.g. a matriculation number)
    exam_seed   the seed of the exam the student sat (the folder name in the class set)
    exercise    the exercise's number in that exam (1, 2, ...)
    answer      the answer's name, as in key.csv (M11, qd_feedback, ...)
    text        what the student typed, in the syntax of the practice pages

Each row is checked by exactly the function the practice pages' rules come from,
``helpers.grading.check.check(answer, text)``: the text is parsed through its whitelist, never run.
A row that cannot be graded is kept with the verdict ``rejected`` and a message that names its row:
a malformed row (a missing field, a seed or exercise that is not a whole number), an unknown exam
seed, exercise or answer name, or a duplicate (the same student, exam, exercise and answer again:
the first row counts, the later one names it). Nothing is dropped: every row read is in graded.csv,
and the summary's counts add up (rows read = graded + rejected; graded = the sum of the verdicts).

Outputs (in ``--out``, by default the folder of the responses file):

    graded.csv   every row read, with row (its record number, the header being row 1), student,
                 exam_seed, exercise, answer, text, verdict, message
    scores.csv   per student, exam and exercise: the answers asked, answered and right, and the
                 weighted share right (an answer asked and not given counts as not right); then a
                 row "total" per student: the exercises' scores averaged with the exercise weights

Weights (``--weights``, optional): a CSV with the columns family, answer, weight. A row with an
answer name weighs that answer within its exercise; a row with an empty answer weighs the exercise
in the student's total. Anything not listed weighs 1.

What spreadsheets write is read (the responses and the weights alike): the separator is the one of
``,``, ``;`` or a tab that splits the header line into fields naming every required column (tried in
that order; a European locale saves ``;``, "Unicode text" is tab-separated), quoted fields as the
csv module reads them, and a UTF-8 byte-order mark (Excel's) is dropped.

In a ``;``-separated file the decimal mark of its locale is the comma, so there a comma between two
digits is read as a decimal point, but only when that reading is the only one: every comma of the
text stands between two digits, and no number would get two decimal marks (``1,2,3``, ``1.234,5``).
So ``0,1659`` is 0.1659, ``[0,1659; 0,3372]`` and ``0,1659 0,3372`` are (0.1659, 0.3372), and
``-4,5 N`` is -4.5 N, while ``0,1659, 0,3372`` or ``1,2,3`` are checked as typed (the checker then
says "use a decimal point"). A weight ``1,5`` is 1.5. In a ``,``- or tab-separated file a comma is
never a decimal mark: the practice pages' rule applies as it is.

Spreadsheets compute a cell that starts with = + - @ (CSV injection), so a text or a student field
written to graded.csv or scores.csv that starts with one of these is written with a leading
apostrophe, as spreadsheets themselves mark text; the verdict is computed on the text as typed (its
decimal commas read as above). graded.csv keeps the text as typed.
"""
from __future__ import annotations

import csv
import io
import json
import math
import re
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from helpers.grading.check import VERDICTS, check
from helpers.grading.answer import Answer, Mistake

COLUMNS = ("student", "exam_seed", "exercise", "answer", "text")
GRADED_COLUMNS = ("row", "student", "exam_seed", "exercise", "answer", "text", "verdict", "message")
SCORE_COLUMNS = ("student", "exam_seed", "exercise", "family", "asked", "answered", "right", "score")
WEIGHT_COLUMNS = ("family", "answer", "weight")
REJECTED = "rejected"
PROBLEMS = ("malformed row", "unknown exam seed", "unknown exercise", "unknown answer", "duplicate")
#: Longest responses file read (a student's text is at most check.MAX_LENGTH characters anyway).
MAX_BYTES = 50_000_000
#: The separators a responses or weights file may use, in the order they are tried on its header.
DELIMITERS = (",", ";", "\t")
#: A comma between two digits, and the numbers that a decimal comma would give two decimal marks.
DECIMAL_COMMA = re.compile(r"(?<=\d),(?=\d)")
TWO_MARKS = re.compile(r"\d[.,]\d*,\d|\d,\d*\.\d")


class InputError(ValueError):
    """The key, the responses or the weights file cannot be used at all (a clear one-line reason)."""


def answer_from_json(d: dict) -> Answer:
    """An ``Answer`` from its ``to_json`` dict in answers.json or key.json (lists back to tuples)."""
    def tup(x):
        return tuple(x) if isinstance(x, list) else x

    mistakes = tuple(Mistake(m["name"], m["message"], tup(m.get("value")), tuple(m.get("values", ())))
                     for m in d.get("mistakes", ()))
    return Answer(d["name"], d["label"], d["kind"], d.get("unit", ""), value=tup(d.get("value")),
                  expression=d.get("expression"), variables=tuple(d.get("variables", ())),
                  points=tuple(dict(p) for p in d.get("points", ())), values=tuple(d.get("values", ())),
                  rtol=d["rtol"], atol=d["atol"], note=d.get("note", ""), shape=tuple(d.get("shape", ())),
                  mistakes=mistakes)


@dataclass
class Key:
    """seed -> exercise number -> (family, {answer name: Answer in the exercise's order})."""
    exams: dict[int, dict[int, tuple[str, dict[str, Answer]]]]

    @classmethod
    def load(cls, path) -> "Key":
        path = Path(path)
        try:
            document = json.loads(path.read_text(encoding="utf-8"))
        except OSError as exc:
            raise InputError(f"cannot read the key {str(path)!r}: {exc.strerror or exc}") from None
        except ValueError as exc:
            raise InputError(f"the key {str(path)!r} is not JSON: {exc}") from None
        if isinstance(document, dict) and document.get("format") == "r2-answers" and document.get("exam_seed") is not None:
            documents = [document]                     # one exam's answers.json is a key of one exam
        elif isinstance(document, dict) and document.get("format") == "r2-key":
            documents = document.get("exams", [])
        else:
            raise InputError(f"{str(path)!r} is not a key: expected the key.json of `exams` (format r2-key) "
                            "or an exam's answers.json")
        exams = {}
        try:
            for d in documents:
                exams[int(d["exam_seed"])] = {
                    int(x["number"]): (x["family"], {a["name"]: answer_from_json(a) for a in x["answers"]})
                    for x in d["exercises"]}
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(f"the key {str(path)!r} does not follow the answers schema: {exc!r}") from None
        return cls(exams)


@dataclass
class Graded:
    row: int
    fields: dict
    verdict: str
    message: str
    problem: str | None = None     # one of PROBLEMS for a rejected row


@dataclass
class Result:
    rows: list[Graded]
    scores: list[dict]
    missing: int                    # answers asked of a student who answered the exam, not given
    source: str = ""
    students: int = 0
    counts: Counter = field(default_factory=Counter)

    def summary(self) -> str:
        graded = [g for g in self.rows if g.verdict != REJECTED]
        rejected = [g for g in self.rows if g.verdict == REJECTED]
        verdicts = Counter(g.verdict for g in graded)
        problems = Counter(g.problem for g in rejected)
        lines = [f"read {len(self.rows)} rows from {self.source}: {len(graded)} graded, {len(rejected)} rejected",
                 "graded: " + ", ".join(f"{verdicts[v]} {v}" for v in VERDICTS)]
        if rejected:
            lines.append("rejected: " + ", ".join(f"{problems[p]} {p}" for p in PROBLEMS if problems[p]))
            lines += [f"  {g.message}" for g in rejected]
        lines.append(f"{self.students} students; {self.missing} answers asked were not given "
                     "(counted as not right in scores.csv)")
        return "\n".join(lines)


def _safe(text: str) -> str:
    """A cell that a spreadsheet would not compute (see the module doc)."""
    return "'" + text if text[:1] in ("=", "+", "-", "@", "\t", "\r") else text


def _whole(text) -> int | None:
    text = (text or "").strip()
    return int(text) if text.isdigit() else None


def decimal_commas(text: str) -> str:
    """``text`` of a ``;``-separated file with its decimal commas as points, when every comma in it is
    one (see the module doc): ``0,1659`` -> ``0.1659``; ``1,5, 2`` and ``1,2,3`` are left as typed."""
    if "," not in text or text.count(",") != len(DECIMAL_COMMA.findall(text)) or TWO_MARKS.search(text):
        return text
    return DECIMAL_COMMA.sub(".", text)


def delimiter(first_line: str, required: tuple[str, ...]) -> str:
    """The separator of a file whose header is ``first_line``: the first of ``DELIMITERS`` whose
    split names every required column, else the one that splits it into the most fields."""
    def fields(d):
        return [h.strip() for h in next(csv.reader([first_line], delimiter=d), [])]
    for d in DELIMITERS:
        if all(c in fields(d) for c in required):
            return d
    return max(DELIMITERS, key=lambda d: len(fields(d)))


def read_csv(path, what: str, required: tuple[str, ...]) -> tuple[list[str], list[tuple[int, dict, int]], str]:
    """(header, [(row number, {column: text}, number of fields)], separator) of a CSV file with a
    header, separated by ``,``, ``;`` or a tab (``delimiter``), a byte-order mark dropped."""
    path = Path(path)
    try:
        if path.stat().st_size > MAX_BYTES:
            raise InputError(f"the {what} file {str(path)!r} is larger than {MAX_BYTES // 1_000_000} MB")
        data = path.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise InputError(f"cannot read the {what} file {str(path)!r}: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise InputError(f"the {what} file {str(path)!r} is not UTF-8 text: {exc.reason} at byte {exc.start}") from None
    sep = delimiter(data.split("\n", 1)[0].rstrip("\r"), required)
    try:
        records = list(csv.reader(io.StringIO(data, newline=""), delimiter=sep))
    except csv.Error as exc:
        raise InputError(f"the {what} file {str(path)!r} is not CSV: {exc}") from None
    if not records:
        raise InputError(f"the {what} file {str(path)!r} is empty: it needs a header with {', '.join(required)}")
    header = [h.strip() for h in records[0]]
    missing = [c for c in required if c not in header]
    if missing:
        raise InputError(f"the {what} file {str(path)!r} has no column {', '.join(missing)} "
                        f"(its header must name {', '.join(required)})")
    rows = []
    for number, record in enumerate(records[1:], start=2):
        if not any(cell.strip() for cell in record):
            continue                                    # a blank line is not a row
        rows.append((number, {c: (record[i] if i < len(record) else None) for i, c in enumerate(header)}, len(record)))
    return header, rows, sep


def read_weights(path, key: Key) -> tuple[dict[tuple[str, str], float], dict[str, float]]:
    """({(family, answer): weight}, {family: exercise weight}) from a weights file."""
    header, rows, sep = read_csv(path, "weights", WEIGHT_COLUMNS)
    known = {(family, name) for exam in key.exams.values() for family, answers in exam.values() for name in answers}
    families = {family for family, _ in known}
    answer_w, exercise_w = {}, {}
    for number, r, n in rows:
        family, name, text = ((r.get(c) or "").strip() for c in WEIGHT_COLUMNS)
        if n != len(header):
            raise InputError(f"weights row {number}: {n} fields, the header has {len(header)}")
        try:
            weight = float(decimal_commas(text) if sep == ";" else text)
        except ValueError:
            raise InputError(f"weights row {number}: the weight {text!r} is not a number") from None
        if not math.isfinite(weight) or weight < 0:
            raise InputError(f"weights row {number}: the weight must be a finite number >= 0, got {text!r}")
        if family not in families:
            raise InputError(f"weights row {number}: family {family!r} is in no exam of the key "
                            f"(its families: {', '.join(sorted(families))})")
        if name and (family, name) not in known:
            raise InputError(f"weights row {number}: family {family} has no answer {name!r} in the key")
        target, k = (answer_w, (family, name)) if name else (exercise_w, family)
        if k in target:
            raise InputError(f"weights row {number}: {family} {name or '(exercise)'} is weighed twice")
        target[k] = weight
    return answer_w, exercise_w


def grade(key: Key, responses, weights=None) -> Result:
    """Check every response row; the graded rows and the scores (see the module doc)."""
    header, rows, sep = read_csv(responses, "responses", COLUMNS)
    answer_w, exercise_w = read_weights(weights, key) if weights is not None else ({}, {})
    graded: list[Graded] = []
    first: dict[tuple, int] = {}
    right: dict[tuple, set] = {}          # (student, seed, exercise) -> names right
    given: dict[tuple, set] = {}
    sat: dict[tuple, None] = {}           # (student, seed) in order of appearance

    def reject(number, r, problem, message):
        graded.append(Graded(number, r, REJECTED, f"row {number}: {message}", problem))

    for number, r, n in rows:
        student, text = (r.get("student") or "").strip(), r.get("text")
        seed, exercise, name = _whole(r.get("exam_seed")), _whole(r.get("exercise")), (r.get("answer") or "").strip()
        if n != len(header):
            reject(number, r, "malformed row", f"{n} fields, the header has {len(header)}")
        elif not student:
            reject(number, r, "malformed row", "the student is empty")
        elif seed is None:
            reject(number, r, "malformed row", f"exam_seed {r.get('exam_seed')!r} is not a whole number")
        elif exercise is None:
            reject(number, r, "malformed row", f"exercise {r.get('exercise')!r} is not a whole number")
        elif text is None:
            reject(number, r, "malformed row", "the text is missing")
        elif seed not in key.exams:
            reject(number, r, "unknown exam seed", f"exam seed {seed} is not in the key")
        elif exercise not in key.exams[seed]:
            reject(number, r, "unknown exercise",
                   f"exam {seed} has no exercise {exercise} (it has 1 to {len(key.exams[seed])})")
        elif name not in key.exams[seed][exercise][1]:
            reject(number, r, "unknown answer", f"exercise {exercise} of exam {seed} has no answer {name!r} "
                                                f"(its answers: {', '.join(key.exams[seed][exercise][1])})")
        elif (student, seed, exercise, name) in first:
            reject(number, r, "duplicate", f"{student}, exam {seed}, exercise {exercise}, answer {name} was "
                                           f"already given in row {first[(student, seed, exercise, name)]}; "
                                           "the first row counts")
        else:
            first[(student, seed, exercise, name)] = number
            feedback = check(key.exams[seed][exercise][1][name], decimal_commas(text) if sep == ";" else text)
            graded.append(Graded(number, r, feedback.verdict, feedback.message))
            sat.setdefault((student, seed))
            given.setdefault((student, seed, exercise), set()).add(name)
            if feedback.correct:
                right.setdefault((student, seed, exercise), set()).add(name)

    scores, missing = [], 0
    for student, seed in sat:
        total, weight_sum = 0.0, 0.0
        for exercise, (family, answers) in sorted(key.exams[seed].items()):
            w = {name: answer_w.get((family, name), 1.0) for name in answers}
            got = right.get((student, seed, exercise), set())
            answered = given.get((student, seed, exercise), set())
            missing += len(answers) - len(answered)
            score = sum(w[n] for n in got) / sum(w.values()) if sum(w.values()) > 0 else 0.0
            scores.append({"student": student, "exam_seed": seed, "exercise": exercise, "family": family,
                           "asked": len(answers), "answered": len(answered), "right": len(got),
                           "score": f"{score:.4f}"})
            ew = exercise_w.get(family, 1.0)
            total, weight_sum = total + ew * score, weight_sum + ew
        scores.append({"student": student, "exam_seed": seed, "exercise": "total", "family": "",
                       "asked": "", "answered": "", "right": "",
                       "score": f"{total / weight_sum if weight_sum > 0 else 0.0:.4f}"})
    return Result(graded, scores, missing, str(responses), len({s for s, _ in sat}))


def graded_csv(result: Result) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=GRADED_COLUMNS, lineterminator="\n")
    writer.writeheader()
    for g in result.rows:
        f = g.fields
        writer.writerow({"row": g.row, "student": _safe(f.get("student") or ""), "exam_seed": f.get("exam_seed") or "",
                         "exercise": f.get("exercise") or "", "answer": _safe(f.get("answer") or ""),
                         "text": _safe(f.get("text") or ""), "verdict": g.verdict, "message": _safe(g.message)})
    return buffer.getvalue()


def scores_csv(result: Result) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=SCORE_COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows({**s, "student": _safe(s["student"])} for s in result.scores)
    return buffer.getvalue()


def write(result: Result, out) -> dict[str, Path]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = {"graded.csv": out / "graded.csv", "scores.csv": out / "scores.csv"}
    paths["graded.csv"].write_text(graded_csv(result), encoding="utf-8")
    paths["scores.csv"].write_text(scores_csv(result), encoding="utf-8")
    return paths
