"""The instructors' side of the generator: ``python -m helpers.practice exam|variant``.

Every test runs against the small fake family of ``fake_family`` (registered under ex1..ex4), and
again against the real families once they are importable (``registry`` = "real"; skipped before).
The command-line runs are subprocesses, as a user runs them: ``tests/fake_cli.py`` for the fake
registry, ``python -m helpers.practice`` for the real one.
"""
from __future__ import annotations

import importlib.util
import json
import math
import os
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import jsonschema
import numpy as np
import pytest

import fake_family
from helpers.publish import exam as E
from helpers import exercises as families
from helpers.publish.render import markdown_html
from helpers.exercises import generate

ROOT = Path(__file__).resolve().parents[1]
FAKE_CLI = [sys.executable, str(Path(__file__).with_name("fake_cli.py"))]
REAL_CLI = [sys.executable, "-m", "helpers.practice"]
REAL_AVAILABLE = all(importlib.util.find_spec(m) is not None for m in families.MODULES.values())
CHROMIUM = Path(os.environ.get("R2_CHROMIUM", "/usr/bin/chromium"))
PDF_TOOLS = CHROMIUM.exists() and shutil.which("pdftotext") and (E.MATHJAX_DIR / "tex-mml-chtml.js").is_file()
SEED = 2025

registries = pytest.mark.parametrize("registry", [
    "fake",
    pytest.param("real", marks=pytest.mark.skipif(not REAL_AVAILABLE, reason="the four families are not in this branch yet")),
])


@pytest.fixture
def use_registry(monkeypatch):
    def use(registry):
        if registry == "fake":
            fake_family.install(monkeypatch)
        return FAKE_CLI if registry == "fake" else REAL_CLI
    return use


def cli(command, *args, env=None):
    return subprocess.run([*command, *map(str, args)], capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, **(env or {})}, timeout=600)


# --- the renderer ----------------------------------------------------------------------------------
def test_markdown_keeps_math_as_tex_for_mathjax():
    html = markdown_html("Let $q_1 < 2$ and\n\n$$M = \\begin{bmatrix} a & b \\end{bmatrix}$$\n\n| $i$ | a |\n|---|---|\n| 1 | 0.5 |\n")
    assert r"\(q_1 &lt; 2\)" in html                        # inline, HTML-escaped, MathJax's delimiters
    assert r"\[M = \begin{bmatrix} a &amp; b \end{bmatrix}\]" in html
    assert "<table>" in html and "<td>0.5</td>" in html and r"<th>\(i\)</th>" in html.replace('<span class="math inline">', "").replace("</span>", "")
    assert "$" not in html


def test_each_formula_is_wrapped_once_and_no_div_sits_in_a_paragraph():
    from html.parser import HTMLParser

    class Elements(HTMLParser):
        def __init__(self):
            super().__init__()
            self.open, self.wrapped, self.div_in_p = [], [], 0

        def handle_starttag(self, tag, attrs):
            self.div_in_p += tag == "div" and "p" in self.open
            self.open.append(tag)

        def handle_endtag(self, tag):
            self.open.pop()

        def handle_data(self, data):
            if "\\(" in data or "\\[" in data:
                self.wrapped.append(len(self.open) - self.open.index("p") - 1 if "p" in self.open else len(self.open))

    parsed = Elements()
    parsed.feed(markdown_html("In a line $a$ and $$b$$ too.\n\n$$c$$\n"))
    assert parsed.wrapped == [1, 1, 1] and parsed.div_in_p == 0, (parsed.wrapped, parsed.div_in_p)


def test_markdown_needs_text():
    with pytest.raises(ValueError, match="text"):
        markdown_html(None)


# --- seeds -----------------------------------------------------------------------------------------
def test_exercise_seeds_are_the_spawned_streams_of_the_exam_seed():
    spawned = [int(s.generate_state(1, np.uint32)[0]) for s in np.random.SeedSequence(SEED).spawn(4)]
    assert [E.exercise_seed(SEED, i) for i in range(4)] == spawned
    assert len(set(spawned)) == 4
    assert E.exercise_seed(SEED + 1, 0) != spawned[0]
    with pytest.raises(ValueError, match="seed"):
        E.exercise_seed("x", 0)


# --- answers.json and its schema -------------------------------------------------------------------
def validator():
    schema = E.schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    assert schema["$id"] == E.SCHEMA_ID
    return jsonschema.Draft202012Validator(schema)


@registries
def test_answers_follow_the_schema_and_regenerate(registry, use_registry):
    use_registry(registry)
    exam = E.make_exam(SEED)
    document = json.loads(E.dumps(E.answers_document(exam)))
    validator().validate(document)
    assert [x["family"] for x in document["exercises"]] == list(E.EXAM_FAMILIES)
    for i, x in enumerate(document["exercises"]):
        assert x["seed"] == E.exercise_seed(SEED, i)
        alone = json.loads(generate(x["family"], x["seed"]).dumps())      # the variant command's seed
        assert {k: x[k] for k in alone} == alone
        for a in x["answers"]:
            if a["kind"] == "expression":
                assert_expression_matches_its_values(a)


def assert_expression_matches_its_values(a):
    """What a grading script does with an expression answer: its text, evaluated at each sample point,
    gives the stored value (here with sympy, on the file's own text; a page does it with math.js)."""
    import sympy as sp

    names = {v: sp.Symbol(v) for v in a["variables"]}
    expr = sp.sympify(a["expression"].replace("^", "**"), locals=names)
    assert {str(s) for s in expr.free_symbols} <= set(a["variables"])
    for point, value in zip(a["points"], a["values"], strict=True):
        got = float(expr.subs({names[k]: v for k, v in point.items()}))
        assert abs(got - value) <= a["atol"] + a["rtol"] * abs(value), (a["name"], point, got, value)


def test_the_schema_rejects_what_it_describes_as_wrong(use_registry):
    use_registry("fake")
    good = json.loads(E.dumps(E.answers_document(E.make_exam(SEED))))
    v = validator()
    v.validate(good)
    answers = good["exercises"][0]["answers"]
    number = next(a for a in answers if a["kind"] == "number")
    expression = next(a for a in answers if a["kind"] == "expression")
    bad = [
        ("a number given as a list", number, "value", [1.0]),
        ("an expression without text", expression, "expression", None),
        ("an unknown kind", number, "kind", "matrix"),
        ("a negative tolerance", number, "rtol", -1.0),
    ]
    for what, answer, key, value in bad:
        saved = answer[key]
        answer[key] = value
        assert not v.is_valid(good), what
        answer[key] = saved
    del good["exercises"][0]["data"]
    assert not v.is_valid(good)


def test_numbers_as_the_solution_page_prints_them():
    assert [E.format_number(x) for x in (-0.0, 0, 1.23456789, -2.5e-7, 12345678.0)] == \
        ["0", "0", "1.23457", "-2.5e-07", "1.23457e+07"]


def test_a_value_that_is_not_finite_is_refused():
    with pytest.raises(ValueError, match="not finite"):
        E.dumps({"x": math.nan})


# --- command-line errors ---------------------------------------------------------------------------
@pytest.mark.parametrize("args, message", [
    (["variant", "ex99", "--seed", "7"], r"unknown family 'ex99': choose one of ex1, ex2, ex3, ex4"),
    (["variant", "ex2", "--seed", "seven"], r"seed must be a non-negative integer, got 'seven'"),
    (["variant", "ex2", "--seed", "1.5"], r"seed must be a non-negative integer, got '1.5'"),
    (["exam", "--seed", "-3"], r"seed must be a non-negative integer"),
    (["exam"], r"the following arguments are required: --seed"),
    (["variant", "ex1", "--seed", "3", "--pdf"], r"--pdf needs --out"),
    ([], r"the following arguments are required: \{exam,variant\}|required"),
])
def test_bad_arguments_get_a_clear_message_and_exit_2(args, message):
    result = cli(FAKE_CLI, *args)
    assert result.returncode == 2, result.stdout + result.stderr
    assert re.search(message, result.stderr), result.stderr
    assert "Traceback" not in result.stderr


def test_an_output_folder_that_cannot_be_written(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    for args in (["exam", "--seed", "1", "--out", blocker / "exam"], ["variant", "ex1", "--seed", "1", "--out", blocker]):
        result = cli(FAKE_CLI, *args)
        assert result.returncode == 2, result.stdout + result.stderr
        assert "cannot write to the output folder" in result.stderr and str(blocker) in result.stderr
        assert "Traceback" not in result.stderr


def test_a_missing_mathjax_copy_is_a_clear_error(tmp_path):
    result = cli(FAKE_CLI, "exam", "--seed", 1, "--out", tmp_path, "--no-pdf", env={"R2_MATHJAX": str(tmp_path / "none")})
    assert result.returncode == 1
    assert "MathJax is not vendored" in result.stderr and "make vendor" in result.stderr
    assert "Traceback" not in result.stderr


def test_the_answers_must_be_plain_json():
    with pytest.raises(ValueError, match="plain JSON"):
        E.dumps({"x": np.float32(1.0)})


# --- one variant -----------------------------------------------------------------------------------
@registries
def test_variant_command_prints_its_answers_and_writes_them(registry, use_registry, tmp_path):
    command = use_registry(registry)
    result = cli(command, "variant", "ex2", "--seed", 7, "--out", tmp_path)
    assert result.returncode == 0, result.stderr
    v = generate("ex2", 7)
    assert f"[ex2, seed 7]: {v.title}" in result.stdout
    for a in v.answers:
        assert f"{a.name} ({a.kind}) = {E.format_value(a)}" in result.stdout
    document = json.loads((tmp_path / "answers.json").read_text())
    validator().validate(document)
    assert document["exam_seed"] is None and document["exercises"][0]["seed"] == 7
    assert (tmp_path / "statement.html").is_file() and not (tmp_path / "statement.pdf").exists()


# --- the whole exam: determinism, pages, PDFs ------------------------------------------------------
@pytest.fixture(scope="module", params=[
    "fake",
    pytest.param("real", marks=pytest.mark.skipif(not REAL_AVAILABLE, reason="the four families are not in this branch yet")),
])
def two_runs(request, tmp_path_factory):
    """The exam of SEED written twice, with PDFs, by separate processes (different hash seeds for the fake)."""
    if not PDF_TOOLS:
        pytest.skip("Chromium, pdftotext or the vendored MathJax is missing: `make test-helpers` installs them")
    command = FAKE_CLI if request.param == "fake" else REAL_CLI
    outs = [tmp_path_factory.mktemp(f"exam-{request.param}") for _ in range(2)]

    def run(out: Path, hash_seed: str):
        return cli(command, "exam", "--seed", SEED, "--out", out, env={"PYTHONHASHSEED": hash_seed})

    # The two processes at the same time (each is one busy Python process, then one Chromium renderer):
    # nothing is shared between them but the source tree they read, so the comparison is as strict.
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(run, outs, ("1", "2")))
    for result in results:
        assert result.returncode == 0, result.stderr
    return request.param, outs


def files(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_the_same_seed_gives_the_same_bytes(two_runs):
    _, (a, b) = two_runs
    first, second = files(a), files(b)
    assert first.keys() == second.keys()
    expected = {"answers.json", "statement.html", "solution.html", "statement.pdf", "solution.pdf",
                "vendor/mathjax/tex-mml-chtml.js"}
    assert expected <= first.keys()
    different = [name for name in first if first[name] != second[name]]
    assert different == []           # PDFs included: their dates are fixed (helpers.publish.pdf)
    assert b"/CreationDate (D:20000101000000" in first["statement.pdf"]


def test_the_pages_are_offline_with_alt_texts(two_runs):
    _, (out, _) = two_runs
    for page in ("statement.html", "solution.html"):
        text = (out / page).read_text()
        assert "http://" not in text and "https://" not in text
        for src in re.findall(r'src="([^"]+)"', text):
            assert (out / src).is_file(), src
        images = re.findall(r"<img [^>]*>", text)
        assert images and all(re.search(r'alt="[^"]{10,}"', img) for img in images)
    for svg in (out / "figures").glob("*.svg"):
        assert svg.read_text().lstrip().startswith("<?xml") and "<dc:date>" not in svg.read_text()


def pdf_text(path: Path) -> str:
    """The PDF's text, without whitespace (a table cell or a long value may wrap)."""
    text = subprocess.run(["pdftotext", "-raw", str(path), "-"], capture_output=True, text=True, check=True).stdout
    return re.sub(r"\s+", "", text.replace("\u2212", "-"))


def dh_entries(data) -> list[set[str]]:
    """The entries of the DH table(s) in a variant's data (keys containing 'dh'), each as the set of
    texts it may print as: a number with the pages' 6 digits or a family's fixed decimals, a
    symbol as MathJax renders it in text (d_{c2} -> dc2, pi -> π). Zeros and multiples of pi/2
    (printed as 0, π/2, ...) are left out."""
    entries = []

    def walk(x):
        if isinstance(x, dict):
            for value in x.values():
                walk(value)
        elif isinstance(x, (list, tuple)):
            for value in x:
                walk(value)
        elif isinstance(x, (int, float)) and not isinstance(x, bool):
            if abs(x / (math.pi / 2) - round(x / (math.pi / 2))) > 1e-9:
                entries.append({E.format_number(x), f"{x:g}", *(f"{x:.{d}f}" for d in range(1, 5))})
        elif isinstance(x, str) and x.strip() not in ("", "0"):
            entries.append({re.sub(r"[\s_{}*]", "", x).replace("pi", "π")})
    for key, value in data.items():
        if "dh" in key.lower():
            walk(value)
    return entries


def test_the_pdfs_hold_the_dh_tables_and_the_answers(two_runs):
    registry, (out, _) = two_runs
    document = json.loads((out / "answers.json").read_text())
    statement, solution = pdf_text(out / "statement.pdf"), pdf_text(out / "solution.pdf")
    tables = 0
    for x in document["exercises"]:
        entries = dh_entries(x["data"])
        tables += bool(entries)
        for texts in entries:
            assert any(t in statement for t in texts), f"exercise {x['number']}: DH entry {texts} not in statement.pdf"
        for a in x["answers"]:
            shown = re.sub(r"\s+", "", E.format_value(a))
            assert shown in solution, f"exercise {x['number']}: answer {a['name']} = {shown} not in solution.pdf"
            if registry == "fake":     # the statement page does not give the answers away
                assert shown not in statement, a["name"]
    assert tables >= 1, f"no DH table (a data key containing 'dh') in {[sorted(x['data']) for x in document['exercises']]}"


@pytest.mark.skipif(not PDF_TOOLS, reason="Chromium or the vendored MathJax is missing")
def test_printing_refuses_a_page_that_is_not_offline_or_not_typeset(tmp_path):
    from helpers.publish.pdf import print_pdfs
    from helpers.publish.render import html_page

    E.copy_mathjax(tmp_path)
    body = ('<p>\\(x^\\)</p><img src="figures/missing.svg" alt="a missing figure">'
            '<img src="https://cdn.example/x.png" alt="a remote figure">')
    page = tmp_path / "bad.html"
    page.write_text(html_page("bad", body, "vendor/mathjax/tex-mml-chtml.js"))
    with pytest.raises(RuntimeError) as error:
        print_pdfs([page])
    message = str(error.value)
    assert "refused https://cdn.example/x.png" in message
    assert "images that did not load" in message and "missing.svg" in message
    assert "MathJax errors" in message
    assert not (tmp_path / "bad.pdf").exists()
