"""For instructors (issue 19, items 1-3, and issue 17's exam composition): ``exam --families``, a class
set with one key (``exams``), grading typed answers (``grade``) and a Moodle question bank (``moodle``).

Most tests run on the fake family of ``fake_family`` (registered under ex1..ex4, plus ex7 where a
family outside the default four is needed); the last ones run the real families once (skipped while
they are missing). Expected values are obtained independently of the code under test: seeds from
numpy's SeedSequence directly, right answers typed from the stored values, wrong ones 20 tolerances
away (as the practice pages' browser test does) or an expression with a coefficient changed by sympy,
Moodle's Cloze syntax read back with Moodle's own regular expressions.
"""
from __future__ import annotations

import base64
import csv
import importlib.util
import io
import json
import math
from decimal import Decimal
import os
import re
import subprocess
import sys

import xml.etree.ElementTree as ET
from pathlib import Path

import jsonschema
import numpy as np
import pytest
import referencing
import sympy as sp

import fake_family
from helpers.publish import classset as C
from helpers.publish import exam as E
from helpers import exercises as families
from helpers.publish import grade as G
from helpers.publish import moodle as M
from helpers.grading.check import check
from helpers.grading.answer import plain, vector_answer
from helpers.grading.mistakes import with_mistakes

ROOT = Path(__file__).resolve().parents[1]
FAKE_CLI = [sys.executable, str(Path(__file__).with_name("fake_cli.py"))]
REAL_CLI = [sys.executable, "-m", "helpers.practice"]
REAL_AVAILABLE = all(importlib.util.find_spec(m) is not None for m in families.MODULES.values())
SEEDS = (2025, 2026, 2027)


def cli(command, *args, env=None):
    return subprocess.run([*command, *map(str, args)], capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, **(env or {})}, timeout=900)


@pytest.fixture
def fake(monkeypatch):
    """The fake family under ex1..ex4 and under ex7 (a family outside the default exam)."""
    fake_family.install(monkeypatch)
    module = fake_family.family_module("fake_family_ex7", fake_family.FakeFamily("ex7"))
    monkeypatch.setitem(sys.modules, "fake_family_ex7", module)
    monkeypatch.setattr(families, "MODULES", {**families.MODULES, "ex7": "fake_family_ex7"})


def spawned(seed: int, key: int) -> int:
    return int(np.random.SeedSequence(seed, spawn_key=(key,)).generate_state(1, np.uint32)[0])


# --- exam --families: seeds ------------------------------------------------------------------------
def test_a_family_seed_depends_on_the_exam_seed_and_the_family_only(fake):
    default = E.make_exam(2025)
    assert [v.seed for v in default.variants] == [spawned(2025, i) for i in range(4)]   # the old rule, unchanged
    composed = E.make_exam(2025, ("ex7", "ex2"))
    assert [v.family for v in composed.variants] == ["ex7", "ex2"]
    assert composed.variants[0].seed == spawned(2025, 6)                  # ex7: spawn key 6, at position 0
    assert composed.variants[1].seed == default.variants[1].seed          # the same ex2 as the default exam
    assert E.answers_document(default)["seed_rule"] == E.SEED_RULE
    assert E.answers_document(composed)["seed_rule"] == E.FAMILY_SEED_RULE
    assert E.spawn_index("extra") == __import__("zlib").crc32(b"extra")


@pytest.mark.parametrize("text, message", [
    ("ex1,ex99", "unknown family 'ex99'"), ("ex1,,ex2", "family keys separated by commas"),
    ("", "family keys separated by commas"), ("ex1,ex1", "family 'ex1' is listed twice"),
])
def test_bad_families_are_named(fake, text, message):
    with pytest.raises(ValueError, match=message):
        E.parse_families(text)


def test_exam_command_composes_families(fake, tmp_path, capsys):
    from helpers.publish.cli import main

    assert main(["exam", "--seed", "7", "--families", "ex7,ex1", "--out", str(tmp_path), "--no-pdf"]) == 0
    document = json.loads((tmp_path / "answers.json").read_text())
    assert [(x["family"], x["seed"]) for x in document["exercises"]] == [("ex7", spawned(7, 6)), ("ex1", spawned(7, 0))]
    with pytest.raises(SystemExit) as stop:
        main(["exam", "--seed", "7", "--families", "ex1,ex99"])
    assert stop.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert "unknown family 'ex99'" in err[-1] and "Traceback" not in "\n".join(err)


# --- the class set ---------------------------------------------------------------------------------
@pytest.mark.parametrize("text, seeds", [("2025-2027", (2025, 2026, 2027)), ("7", (7,)),
                                         ("3,10-11", (3, 10, 11)), (" 5 - 6 ", (5, 6))])
def test_seed_ranges(text, seeds):
    assert C.parse_seeds(text) == seeds


@pytest.mark.parametrize("text, message", [
    ("2054-2025", "reversed or empty"), ("", "empty"), ("1,,2", "empty item"), ("a-b", "non-negative integer"),
    ("-3", "non-negative integer"), ("1-3,2", "seed 2 is given twice"), ("0-5000", "more than 1000"),
])
def test_bad_seed_ranges(text, message):
    with pytest.raises(ValueError, match=message):
        C.parse_seeds(text)


@pytest.mark.parametrize("args, message", [
    (["exams", "--seeds", "2030-2025", "--no-pdf"], r"the seed range '2030-2025' is reversed or empty"),
    (["exams", "--seeds", "", "--no-pdf"], r"--seeds is empty"),
    (["exams", "--seeds", "1-2", "--families", "ex1,ex0"], r"unknown family 'ex0'"),
    (["exams", "--seeds", "1-2", "--jobs", "0"], r"--jobs must be a whole number >= 1"),
    (["moodle", "--seeds", "5-4", "--out", "x.xml"], r"reversed or empty"),
    (["grade", "--key", "nokey.json", "--responses", "x.csv"], r"cannot read the key"),
])
def test_bad_arguments_exit_2_with_one_line(args, message):
    result = cli(FAKE_CLI, *args)
    assert result.returncode == 2, result.stdout + result.stderr
    assert re.search(message, result.stderr.strip().splitlines()[-1]), result.stderr
    assert "Traceback" not in result.stderr


def test_a_folder_with_other_files_is_refused(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    result = cli(FAKE_CLI, "exams", "--seeds", "1-2", "--out", tmp_path, "--no-pdf")
    assert result.returncode == 2
    assert "holds other files (notes.txt)" in result.stderr and "Traceback" not in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


@pytest.fixture
def class_set(fake, tmp_path):
    out = tmp_path / "set"
    C.write_class_set(SEEDS, out, pdf=False, jobs=2)
    return out


def key_validator():
    answers = E.schema()
    registry = referencing.Registry().with_resource(answers["$id"], referencing.Resource.from_contents(answers))
    schema = C.key_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema, registry=registry)


def files(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_the_set_holds_each_exam_as_exam_writes_it_and_one_key(class_set, tmp_path):
    assert sorted(p.name for p in class_set.iterdir()) == ["2025", "2026", "2027", "key.csv", "key.json"]
    key = json.loads((class_set / "key.json").read_text())
    key_validator().validate(key)
    assert key["version"] == E.answers_document(E.make_exam(1))["version"] == 1
    assert [d["exam_seed"] for d in key["exams"]] == list(SEEDS)
    for seed, document in zip(SEEDS, key["exams"]):
        alone = tmp_path / f"alone-{seed}"
        E.write(E.make_exam(seed), alone, pdf=False)                       # what `exam --seed` writes
        assert files(class_set / str(seed)) == files(alone)
        assert document == json.loads((alone / "answers.json").read_text())
    bad = json.loads((class_set / "key.json").read_text())
    bad["exams"][1]["exercises"][0]["answers"][0]["rtol"] = -1.0
    assert not key_validator().is_valid(bad)


def test_key_csv_has_one_row_per_exam_exercise_and_answer(class_set):
    key = json.loads((class_set / "key.json").read_text())
    rows = list(csv.DictReader(io.StringIO((class_set / "key.csv").read_text())))
    expected = [(d["exam_seed"], x["number"], a["name"]) for d in key["exams"] for x in d["exercises"] for a in x["answers"]]
    assert [(int(r["exam_seed"]), int(r["exercise"]), r["answer"]) for r in rows] == expected
    by_name = {(d["exam_seed"], x["number"], a["name"]): (x, a) for d in key["exams"] for x in d["exercises"] for a in x["answers"]}
    for r in rows:
        x, a = by_name[(int(r["exam_seed"]), int(r["exercise"]), r["answer"])]
        assert int(r["exercise_seed"]) == x["seed"] and r["family"] == x["family"] and r["unit"] == a["unit"]
        if a["kind"] == "number":
            assert float(r["value"]) == a["value"]
        elif a["kind"] == "vector":
            assert json.loads(r["value"]) == a["value"]
        else:
            assert r["value"] == a["expression"]
        # the tolerance column says what the checker accepts, as the solution page does
        if a["kind"] == "expression":
            assert r["tolerance"] == f"at its points: rtol {a['rtol']:g}, atol {a['atol']:g}"
        else:
            assert r["tolerance"] == f"4 significant digits (a 0 within {a['atol']:g})"


def test_the_same_set_with_one_worker_or_two_is_the_same_bytes_and_can_be_rewritten(class_set, tmp_path):
    serial = tmp_path / "serial"
    C.write_class_set(SEEDS, serial, pdf=False, jobs=1)
    assert files(serial) == files(class_set)
    assert C.folder_problem(class_set) is None                             # an earlier set is replaced
    C.write_class_set(SEEDS[:2], class_set, pdf=False, jobs=2)
    assert sorted(p.name for p in class_set.iterdir()) == ["2025", "2026", "key.csv", "key.json"]


@pytest.mark.skipif(not (Path("/usr/bin/chromium").exists() and (E.MATHJAX_DIR / "tex-mml-chtml.js").is_file()),
                    reason="Chromium or the vendored MathJax is missing")
def test_the_set_with_pdfs(fake, tmp_path):
    C.write_class_set((2025, 2026), tmp_path, pdf=True, jobs=2)
    for seed in (2025, 2026):
        for name in ("statement", "solution"):
            assert (tmp_path / str(seed) / f"{name}.pdf").read_bytes().startswith(b"%PDF-")


# --- grading ---------------------------------------------------------------------------------------
def right_text(a: dict) -> str:
    if a["kind"] == "expression":
        return a["expression"]
    if a["kind"] == "vector":
        return ", ".join(repr(x) for x in a["value"])
    return repr(a["value"])


def away(a: dict, v: float) -> float:            # 20 tolerances away from v (the practice pages' test)
    return v + math.copysign(20 * (a["rtol"] * abs(v) + a["atol"]), v if v else 1.0)


def wrong_text(a: dict) -> str:
    if a["kind"] == "number":
        return repr(away(a, a["value"]))
    if a["kind"] == "vector":
        return ", ".join(repr(x) for x in a["value"][:-1] + [away(a, a["value"][-1])])
    return plain(2 * sp.sympify(a["expression"].replace("^", "**")) + 1)


HOSTILE = ["__import__('os').system('touch {sentinel}')", "open('{sentinel}', 'w')", "lambda: 1",
           "().__class__.__bases__[0]", "9" * 5000, "(" * 200 + "1" + ")" * 200, "exec('1')", "=1+1"]


def write_responses(path: Path, rows) -> Path:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["student", "exam_seed", "exercise", "answer", "text"])
        w.writerows(rows)
    return path


def test_grading_right_wrong_malformed_and_hostile_rows(class_set, tmp_path):
    key_doc = json.loads((class_set / "key.json").read_text())
    ann, bob = key_doc["exams"][0], key_doc["exams"][1]
    sentinel = tmp_path / "pwned"
    rows = []
    for x in ann["exercises"]:                                             # ann: every answer right
        rows += [["ann", 2025, x["number"], a["name"], right_text(a)] for a in x["answers"]]
    for x in bob["exercises"]:                                             # bob: the first right, the others wrong
        rows += [["bob", 2026, x["number"], a["name"], right_text(a) if i == 0 else wrong_text(a)]
                 for i, a in enumerate(x["answers"])]
    ex1 = bob["exercises"][0]["answers"]
    eve_fields = [(x["number"], a["name"]) for x in key_doc["exams"][2]["exercises"] for a in x["answers"]]
    assert len(eve_fields) >= len(HOSTILE)
    hostile = [["eve", 2027, *eve_fields[i], h.format(sentinel=sentinel)] for i, h in enumerate(HOSTILE)]
    rows += hostile
    n_good = len(rows)
    problems = [["bob", 2026, 1, ex1[0]["name"], "1"],                    # duplicate (the first one counts)
                ["zed", 1999, 1, "px", "1"],                               # unknown exam seed
                ["zed", 2025, 9, "px", "1"],                               # unknown exercise
                ["zed", 2025, 1, "nope", "1"],                             # unknown answer
                ["zed", "twenty", 1, "px", "1"],                          # malformed seed
                ["", 2025, 1, "px", "1"]]                                  # no student
    responses = write_responses(tmp_path / "answers.csv", rows + problems)
    with responses.open("a") as f:
        f.write("zed,2025\n")                                              # too few fields
    key = G.Key.load(class_set / "key.json")
    result = G.grade(key, responses)
    assert not sentinel.exists()
    assert [g.row for g in result.rows] == list(range(2, len(rows) + len(problems) + 3))   # every row, in order
    graded = [g for g in result.rows if g.verdict != G.REJECTED]
    rejected = [g for g in result.rows if g.verdict == G.REJECTED]
    assert len(graded) == n_good and len(rejected) == len(problems) + 1
    assert [g.problem for g in rejected] == ["duplicate", "unknown exam seed", "unknown exercise", "unknown answer",
                                             "malformed row", "malformed row", "malformed row"]
    first_bob = next(g.row for g in graded if g.fields["student"] == "bob")
    assert f"already given in row {first_bob}" in rejected[0].message
    assert all(g.message.startswith(f"row {g.row}: ") for g in rejected)
    verdicts = {(g.fields["student"], g.fields["exercise"], g.fields["answer"]): g.verdict for g in graded if g.fields["student"] != "eve"}
    assert all(v == "correct" for (s, _, _), v in verdicts.items() if s == "ann")
    for x in bob["exercises"]:
        for i, a in enumerate(x["answers"]):
            assert verdicts[("bob", str(x["number"]), a["name"])] == ("correct" if i == 0 else "not correct"), a["name"]
    eve = [g for g in graded if g.fields["student"] == "eve"]
    assert len(eve) == len(HOSTILE) and all(g.verdict in ("cannot read", "unknown symbol") for g in eve)
    for g in graded:                                                       # exactly the practice pages' rule
        answer = key.exams[int(g.fields["exam_seed"])][int(g.fields["exercise"])][1][g.fields["answer"]]
        assert (g.verdict, g.message) == (lambda f: (f.verdict, f.message))(check(answer, g.fields["text"]))
    summary = result.summary()
    numbers = [int(n) for n in re.findall(r"(\d+) (?:correct|not correct|cannot read|unknown symbol)\b", summary.splitlines()[1])]
    assert sum(numbers) == len(graded)
    assert f"read {len(result.rows)} rows" in summary and f"{len(graded)} graded, {len(rejected)} rejected" in summary
    scores = {(s["student"], s["exercise"]): s for s in result.scores}
    for x in ann["exercises"]:
        assert scores[("ann", x["number"])]["score"] == "1.0000"
    for x in bob["exercises"]:
        assert float(scores[("bob", x["number"])]["score"]) == pytest.approx(1 / len(x["answers"]), abs=1e-4)
    assert scores[("ann", "total")]["score"] == "1.0000"
    eve_asked = sum(len(x["answers"]) for x in key_doc["exams"][2]["exercises"])
    eve_answered = len(hostile)
    assert result.missing == eve_asked - eve_answered
    paths = G.write(result, tmp_path)
    graded_rows = list(csv.DictReader(io.StringIO(paths["graded.csv"].read_text())))
    assert len(graded_rows) == len(result.rows)
    assert any(r["text"] == "'=1+1" for r in graded_rows)                  # not a formula for a spreadsheet


def test_weights(class_set, tmp_path):
    key_doc = json.loads((class_set / "key.json").read_text())
    x1 = key_doc["exams"][0]["exercises"][0]
    names = [a["name"] for a in x1["answers"]]
    responses = write_responses(tmp_path / "r.csv", [["ann", 2025, 1, names[0], right_text(x1["answers"][0])],
                                                     ["ann", 2025, 2, names[0], right_text(key_doc["exams"][0]["exercises"][1]["answers"][0])]])
    weights = tmp_path / "w.csv"
    weights.write_text(f"family,answer,weight\nex1,{names[0]},3\nex1,,2\nex2,,0\n")
    result = G.grade(G.Key.load(class_set / "key.json"), responses, weights)
    scores = {s["exercise"]: float(s["score"]) for s in result.scores}
    ex1_score = 3 / (3 + len(names) - 1)                                    # by hand: weights 3, 1, 1
    assert scores[1] == pytest.approx(ex1_score, abs=1e-4)
    assert scores[2] == pytest.approx(1 / len(names), abs=1e-4)
    n_ex = len(key_doc["exams"][0]["exercises"])
    assert scores["total"] == pytest.approx((2 * ex1_score) / (2 + 0 + (n_ex - 2)), abs=1e-4)
    for text, message in [("family,answer,weight\nex9,,1\n", "family 'ex9' is in no exam"),
                          ("family,answer,weight\nex1,zz,1\n", "no answer 'zz'"),
                          ("family,answer,weight\nex1,,-1\n", ">= 0"), ("family,weight\n", "no column answer")]:
        weights.write_text(text)
        with pytest.raises(G.InputError, match=message):
            G.grade(G.Key.load(class_set / "key.json"), responses, weights)


def test_the_grade_command(class_set, tmp_path):
    key_doc = json.loads((class_set / "key.json").read_text())
    a = key_doc["exams"][0]["exercises"][0]["answers"][0]
    responses = write_responses(tmp_path / "r.csv", [["ann", 2025, 1, a["name"], right_text(a)], ["ann", 2025, 1, "nope", "1"]])
    result = cli(FAKE_CLI, "grade", "--key", class_set / "key.json", "--responses", responses)
    assert result.returncode == 0, result.stderr
    assert "read 2 rows" in result.stdout and "1 correct" in result.stdout and "1 unknown answer" in result.stdout
    assert (tmp_path / "graded.csv").is_file() and (tmp_path / "scores.csv").is_file()
    (tmp_path / "bad.csv").write_text("name,text\nx,1\n")
    result = cli(FAKE_CLI, "grade", "--key", class_set / "key.json", "--responses", tmp_path / "bad.csv")
    assert result.returncode == 2 and "has no column student, exam_seed, exercise, answer" in result.stderr


# --- Moodle ----------------------------------------------------------------------------------------
def parse_bank(text: str):
    root = ET.fromstring(text.encode("utf-8"))
    assert root.tag == "quiz"
    return root


def expected_entries(a: dict) -> list[float]:
    """What each subquestion of an answer asks, from the key alone: a number, the entries of a vector
    (row by row), an expression's value at its first sample point."""
    return [a["value"]] if a["kind"] == "number" else list(a["value"]) if a["kind"] == "vector" else [a["values"][0]]


def check_bank(text: str, documents_by_family: dict[str, list[dict]]):
    """The file against Moodle's documented format and the stored answers (see the module doc)."""
    root = parse_bank(text)
    questions = list(root)
    assert all(q.tag == "question" for q in questions)
    category = None
    seen = {f: [] for f in documents_by_family}
    for q in questions:
        if q.get("type") == "category":
            category = q.find("category/text").text
            assert category.startswith("$course$/top/")
            continue
        assert q.get("type") == "cloze"
        family = category.rsplit("/", 1)[1].split(":")[0]
        name = q.find("name/text").text
        seed = int(re.search(r"· seed (\d+)", name).group(1))
        x = next(x for x in documents_by_family[family] if x["seed"] == seed)
        seen[family].append(seed)
        qt = q.find("questiontext")
        assert qt.get("format") == "html"
        body = qt.find("text").text
        assert "$" not in body.replace("$course$", "")                        # math is \( \) for MathJax
        image = re.search(r'<img src="@@PLUGINFILE@@/([^"]+)" alt="([^"]{10,})"', body)
        file = qt.find("file")
        assert image and file.get("name") == image.group(1) and file.get("encoding") == "base64" and file.get("path") == "/"
        assert base64.b64decode(file.text).startswith(b"\x89PNG\r\n\x1a\n")
        subs = M.read_subquestions(body)
        wanted = [(a, v) for a in x["answers"] for v in expected_entries(a)]
        assert len(subs) == len(wanted), (family, seed)
        spans = [m.span() for m in M.ANSWER_REGEX.finditer(body)]
        before = [body[(spans[k - 1][1] if k else 0):start] for k, (start, _) in enumerate(spans)]
        for (a, v), alternatives, lead in zip(wanted, subs, before):
            right = alternatives[0]
            assert right["fraction"] == 1.0
            assert float(right["value_text"]) == v                          # the digits give back the float
            # the page's rule for 4 digits: 1.1 units of the 4th significant digit, the zero tolerance for 0
            exact = float(f"11e{Decimal(repr(abs(v))).adjusted() - 4}") if v else a["atol"]
            assert exact * (1 - 1e-3) <= right["tolerance"] <= exact               # 4 digits, rounded down
            assert M.moodle_grade(alternatives, v)[0] == 1.0
            for off in (v + 20 * exact, v - 20 * exact):                   # 20 tolerances either side
                assert M.moodle_grade(alternatives, off)[0] == 0.0, (a["name"], v, off)
            if a["kind"] == "expression":
                point = a["points"][0]
                for k, val in point.items():                                # the point is written in the text
                    assert float(re.search(rf"<code>{k}</code> = (-?[0-9.]+)", lead).group(1)) == val
                names = {k: sp.Symbol(k) for k in a["variables"]}
                expr = sp.sympify(a["expression"].replace("^", "**"), locals=names)
                terms = sp.Add.make_args(sp.expand(expr))
                for wrong in (sp.Rational(3, 2) * terms[0] + sp.Add(*terms[1:]), 2 * expr + 1):
                    w = float(wrong.subs({names[k]: val for k, val in point.items()}))
                    if abs(w - v) > 20 * max(exact, a["atol"] + a["rtol"] * abs(v)):
                        assert M.moodle_grade(alternatives, w)[0] == 0.0
        assert q.find("generalfeedback").get("format") == "html" and q.find("generalfeedback/text").text
    return seen


def test_moodle_bank_follows_the_format_and_accepts_only_the_stored_answers(fake):
    families_ = ("ex1", "ex7")
    text = M.bank_xml(SEEDS, families_, jobs=2)
    assert text.startswith('<?xml version="1.0" encoding="UTF-8"?>\n<quiz>')
    documents = {f: [E.answers_document(E.single(f, E.family_seed(s, f)))["exercises"][0] for s in SEEDS]
                 for f in families_}
    seen = check_bank(text, documents)
    assert seen == {f: [E.family_seed(s, f) for s in SEEDS] for f in families_}     # the exams' exercises
    categories = [q.find("category/text").text for q in parse_bank(text) if q.get("type") == "category"]
    assert categories == [f"{M.TOP}/{f}: Planar 2R position ({f})" for f in families_]
    assert M.bank_xml(SEEDS, families_, jobs=1) == text                     # same seeds, same bytes


def test_cloze_feedback_keeps_the_syntax_characters():
    message = 'a } closes, # starts, ~ splits, a/b, "q", \\dot q & <b>'
    a = with_mistakes(vector_answer("K", "K", [[1.0, -2.5], [0.0, 3e-7]], "N m/rad", matrix=True),
                      ("swap", message, [[-2.5, 1.0], [3.0, 0.0]]))
    html_text, count = M.answer_html(a)
    assert count == 4 and "<table" in html_text
    subs = M.read_subquestions(html_text)
    assert len(subs) == 4
    assert [s[0]["value"] for s in subs] == [1.0, -2.5, 0.0, 3e-7]
    assert M.number(3e-7) == "0.0000003" and M.number(-0.0) == "0"
    fraction, feedback = M.moodle_grade(subs[0], -2.5)
    assert fraction == 0.0 and feedback == message                         # the mistake, its message intact
    assert M.moodle_grade(subs[0], 1.0) == (1.0, "correct")
    assert "}" not in M.feedback_text(message) and "~" not in M.feedback_text(message)


def test_the_moodle_command(tmp_path):
    out = tmp_path / "bank.xml"
    result = cli(FAKE_CLI, "moodle", "--seeds", "2025-2026", "--out", out, "--families", "ex2")
    assert result.returncode == 0, result.stderr
    assert "2 Cloze questions in 1 categories" in result.stdout
    root = parse_bank(out.read_text())
    assert [q.get("type") for q in root] == ["category", "cloze", "cloze"]
    result = cli(FAKE_CLI, "moodle", "--seeds", "1", "--out", tmp_path)
    assert result.returncode == 2 and "is a folder" in result.stderr


# --- the real families, once -----------------------------------------------------------------------
@pytest.mark.skipif(not REAL_AVAILABLE, reason="the families are not in this branch yet")
def test_real_families_set_key_grading_and_bank(tmp_path):
    result = cli(REAL_CLI, "exams", "--seeds", "2025", "--out", tmp_path / "set", "--no-pdf")
    assert result.returncode == 0, result.stderr
    key_doc = json.loads((tmp_path / "set" / "key.json").read_text())
    key_validator().validate(key_doc)
    rows = [["ann", 2025, x["number"], a["name"], right_text(a)] for x in key_doc["exams"][0]["exercises"] for a in x["answers"]]
    rows += [["bob", 2025, x["number"], a["name"], wrong_text(a)] for x in key_doc["exams"][0]["exercises"] for a in x["answers"]]
    graded = G.grade(G.Key.load(tmp_path / "set" / "key.json"), write_responses(tmp_path / "r.csv", rows))
    verdicts = [(g.fields["student"], g.verdict) for g in graded.rows]
    assert all(v == "correct" for s, v in verdicts if s == "ann") and all(v == "not correct" for s, v in verdicts if s == "bob")
    bank = tmp_path / "bank.xml"
    result = cli(REAL_CLI, "moodle", "--seeds", "2025", "--out", bank, "--families", ",".join(E.EXAM_FAMILIES))
    assert result.returncode == 0, result.stderr
    by_family = {x["family"]: [x] for x in key_doc["exams"][0]["exercises"]}
    assert check_bank(bank.read_text(), by_family) == {f: [x[0]["seed"]] for f, x in by_family.items()}


# --- what spreadsheets write: ';' with decimal commas, tabs, a byte-order mark ----------------------
@pytest.fixture
def small_key():
    """A key of one exam (seed 7) built here: a number, a 2-vector and a force in N."""
    from helpers.grading.answer import number_answer
    answers = {"x": number_answer("x", "x", 0.1659), "v": vector_answer("v", "v", [0.1659, 0.3372]),
               "F": number_answer("F", "F", -4.5, "N")}
    return G.Key({7: {1: ("ex1", answers)}})


def verdicts_of(result) -> list[tuple[str, str, str]]:
    return [(g.fields["student"], g.fields["answer"], g.verdict) for g in result.rows]


def test_a_semicolon_file_with_decimal_commas(small_key, tmp_path):
    """A European spreadsheet's CSV: ';' between fields, a field holding ';' quoted, ',' as the decimal
    mark. A comma between digits is a decimal point only when every comma of the text is one."""
    path = tmp_path / "eu.csv"
    path.write_bytes("student;exam_seed;exercise;answer;text\r\n"
                     "ann;7;1;x;0,1659\r\n"
                     'ann;7;1;v;"[0,1659; 0,3372]"\r\n'
                     "ann;7;1;F;-4,5 N\r\n"
                     "bob;7;1;x;0.1659\r\n"
                     "bob;7;1;v;0,1659 0,3372\r\n"
                     "bob;7;1;F;-4,4 N\r\n"
                     "cid;7;1;x;1,659\r\n"
                     "cid;7;1;v;0,1659, 0,3372\r\n"            # a separator comma too: read as typed
                     "cid;7;1;F;-4,5,0\r\n".encode())          # two marks in one number: as typed
    result = G.grade(small_key, path)
    assert verdicts_of(result) == [("ann", "x", "correct"), ("ann", "v", "correct"), ("ann", "F", "correct"),
                                   ("bob", "x", "correct"), ("bob", "v", "correct"), ("bob", "F", "not correct"),
                                   ("cid", "x", "not correct"), ("cid", "v", "cannot read"), ("cid", "F", "cannot read")]
    assert "use a decimal point" in result.rows[7].message and "use a decimal point" in result.rows[8].message
    assert result.rows[1].fields["text"] == "[0,1659; 0,3372]"      # graded.csv keeps what was typed
    assert G.decimal_commas("1,2,3") == "1,2,3" and G.decimal_commas("1.234,5") == "1.234,5"
    assert G.decimal_commas("(0,5; -1,25)") == "(0.5; -1.25)"


def test_a_comma_file_never_reads_a_decimal_comma(small_key, tmp_path):
    path = tmp_path / "c.csv"
    path.write_text('student,exam_seed,exercise,answer,text\nann,7,1,x,"0,1659"\nann,7,1,v,"0,1659; 0,3372"\n')
    assert [g.verdict for g in G.grade(small_key, path).rows] == ["cannot read", "cannot read"]


def test_a_tab_file_and_a_byte_order_mark(small_key, tmp_path):
    tab = tmp_path / "tab.txt"
    tab.write_text("student\texam_seed\texercise\tanswer\ttext\nann\t7\t1\tv\t0.1659, 0.3372\nann\t7\t1\tx\t0,1659\n")
    assert verdicts_of(G.grade(small_key, tab)) == [("ann", "v", "correct"), ("ann", "x", "cannot read")]
    for sep in (",", ";", "\t"):
        bom = tmp_path / f"bom{ord(sep)}.csv"
        bom.write_bytes(b"\xef\xbb\xbf" + sep.join(["student", "exam_seed", "exercise", "answer", "text"]).encode()
                        + b"\r\n" + sep.join(["ann", "7", "1", "x", "0.1659"]).encode() + b"\r\n")
        result = G.grade(small_key, bom)
        assert verdicts_of(result) == [("ann", "x", "correct")], sep
    weights = tmp_path / "w.csv"
    weights.write_text("family;answer;weight\nex1;x;1,5\n")
    answer_w, _ = G.read_weights(weights, small_key)
    assert answer_w == {("ex1", "x"): 1.5}
    other = tmp_path / "other.csv"
    other.write_text("name;text\nx;1\n")
    with pytest.raises(G.InputError, match="has no column student, exam_seed, exercise, answer"):
        G.grade(small_key, other)
