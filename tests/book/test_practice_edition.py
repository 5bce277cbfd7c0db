"""The practice edition holds what a student practising should see, and no solution.

`make book-practice` is built once, into a temporary folder, as a user builds it (`-W`: a link to a
page left out would fail the build). Then, for the built site:

* no worked notebook (every notebooks/*.ipynb) and no corrections page (book/errata) is built, listed
  in the search index or linked from any page;
* the exam, the notation and every page under book/practice/ are built (every part that holds no
  worked solution stays);
* no text of a solution is on any page: the words of every ``{solution}`` block of the book's
  sources, of the worked notebooks' narrative and of the corrections, wherever they are not also
  words of a page that stays (a statement may share a phrase with its solution).

The sources are read here, independently of scripts/book_config.py, which decides what is left out.
R2_PRACTICE_HTML=<folder> tests a practice site built before instead (its _build/html folder).
"""
from __future__ import annotations

import html
import json
import os
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
WORKED = sorted(ROOT.glob("notebooks/*.ipynb"))
CORRECTIONS = [ROOT / "book" / "errata.md", *sorted((ROOT / "book" / "_errata").glob("*.md"))]
LEFT_OUT = [p.relative_to(ROOT).with_suffix("").as_posix() for p in [*WORKED, CORRECTIONS[0]]]
KEPT = ["book/intro", "book/exam", "book/notation"] + sorted(
    p.relative_to(ROOT).with_suffix("").as_posix() for p in (ROOT / "book" / "practice").rglob("*")
    if p.suffix in (".md", ".ipynb") and not any(part.startswith((".", "_")) for part in p.parts))
MIN_WORDS = 4  # a solution's phrase shorter than this may well be in a statement too

# A fenced directive block of MyST: ```{name} or :::{name}, up to the same fence alone on a line.
BLOCK = re.compile(r"^(?P<fence>`{3,}|:{3,})\{(?P<name>[\w:-]+)\}[^\n]*\n(?P<body>.*?)^(?P=fence)[ \t]*$",
                   re.MULTILINE | re.DOTALL)
# What a page does not show as the same words: math, roles, options, markup, HTML tags.
MARKUP = re.compile(r"\$\$.*?\$\$|\$[^$\n]+\$|\{[\w:-]+\}`[^`]*`|`[^`]*`|^:[\w-]+:[^\n]*$|<[^>]+>|\\\w+|\(\w[\w-]*\)=",
                    re.MULTILINE | re.DOTALL)


def words(text: str) -> str:
    """Lower-case words and numbers only, one space apart and around (quotes, dashes, markup aside):
    ``words(phrase) in words(text)`` finds whole words only."""
    return " " + " ".join(re.findall(r"[a-z0-9]+", text.lower())) + " "


def phrases(markdown: str) -> list[str]:
    """The runs of plain words of a markdown text, each cut at math, a role or a sentence end."""
    runs = re.split(r"[.:;!?()\[\]|]\s|\n\s*\n", MARKUP.sub("\n\n", markdown))
    return [w for w in map(words, runs) if len(w.split()) >= MIN_WORDS]  # each with a space around


def markdown_of(path: Path) -> str:
    if path.suffix == ".ipynb":
        cells = json.loads(path.read_text())["cells"]
        return "\n\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    return path.read_text()


def solution_blocks(markdown: str) -> list[str]:
    return [m["body"] for m in BLOCK.finditer(markdown) if m["name"] == "solution"]


def kept_sources() -> list[Path]:
    # the page source of each kept doc (a practice page has its figure, doc.png, beside it)
    return [next(p for p in sorted(ROOT.glob(f"{doc}.*")) if p.suffix in (".md", ".ipynb")) for doc in KEPT]


def page_text(page: Path) -> str:
    text = re.sub(r"<(script|style)\b.*?</\1>", " ", page.read_text(errors="replace"), flags=re.DOTALL | re.I)
    return words(html.unescape(re.sub(r"<[^>]+>", " ", text)))


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    if os.environ.get("R2_PRACTICE_HTML"):  # a practice site built before, e.g. by another version
        return Path(os.environ["R2_PRACTICE_HTML"])
    out = tmp_path_factory.mktemp("practice")
    env = {k: v for k, v in os.environ.items() if not k.startswith("MAKE")}  # a make of its own
    run = subprocess.run(["make", "--no-print-directory", "book-practice", f"PRACTICE_DIR={out}"],
                         cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, f"make book-practice failed:\n{run.stdout[-3000:]}\n{run.stderr[-3000:]}"
    html_dir = out / "_build" / "html"
    assert (html_dir / "book" / "exam.html").exists(), f"no practice site in {html_dir}"
    return html_dir


@pytest.fixture(scope="module")
def pages(site) -> dict[str, str]:
    return {p.relative_to(site).as_posix(): page_text(p) for p in sorted(site.rglob("*.html"))}


def test_the_sources_hold_solutions_to_look_for():
    exam = markdown_of(ROOT / "book" / "exam.md")
    assert len(solution_blocks(exam)) == 4, "book/exam.md: one folded solution per exercise"
    assert all(phrases(block) for block in solution_blocks(exam))
    assert WORKED and all(phrases(markdown_of(p)) for p in WORKED)


def test_no_worked_solution_page_is_built_listed_or_linked(site):
    index = site.joinpath("searchindex.js").read_text()
    docnames = json.loads(re.search(r'"docnames":\s*(\[[^\]]*\])', index)[1])
    problems = []
    for doc in LEFT_OUT:
        if site.joinpath(f"{doc}.html").exists():
            problems.append(f"{doc}.html is built")
        if doc in docnames:
            problems.append(f"{doc} is in the search index")
        name = doc.rsplit("/", 1)[-1]
        for page in sorted(site.rglob("*.html")):
            if re.search(rf'href="[^"]*\b{re.escape(name)}\.(html|ipynb)', page.read_text(errors="replace")):
                problems.append(f"{page.relative_to(site)} links to {doc}")
    assert not problems, "\n".join(problems)


def test_every_page_without_solutions_stays(site):
    missing = [doc for doc in KEPT if not site.joinpath(f"{doc}.html").exists()]
    assert not missing, f"left out of the practice edition: {missing}"


def test_no_page_shows_solution_text(pages):
    shown_anyway = set()  # the words of the pages that stay, solutions taken out
    for path in kept_sources():
        source = markdown_of(path)
        for block in solution_blocks(source):
            source = source.replace(block, "")
        shown_anyway.add(words(source))
    shown_anyway = "".join(shown_anyway)

    solutions = {}  # phrase -> where it comes from
    for path in [*ROOT.glob("book/**/*.md"), *ROOT.glob("book/**/*.ipynb")]:
        for block in solution_blocks(markdown_of(path)):
            solutions.update({p: f"a solution in {path.relative_to(ROOT)}" for p in phrases(block)})
    for path in [*WORKED, *CORRECTIONS]:
        solutions.update({p: str(path.relative_to(ROOT)) for p in phrases(markdown_of(path))})
    solutions = {p: where for p, where in solutions.items() if p not in shown_anyway}
    assert len(solutions) > 50, "too few solution phrases to look for: the reader of the sources is broken"

    found = [f"{page}: {phrase.strip()[:80]!r} (from {where})" for page, text in pages.items()
             for phrase, where in solutions.items() if phrase in text]
    assert not found, f"{len(found)} solution phrase(s) on the practice pages:\n" + "\n".join(found[:30])


def test_the_statements_are_there(pages):
    """The check above reads pages the way it should: each exercise statement is found on the exam page."""
    exam = markdown_of(ROOT / "book" / "exam.md")
    statements = [m["body"] for m in BLOCK.finditer(exam) if m["name"] == "exercise"]
    assert len(statements) == 4
    for statement in statements:
        shown = [p for p in phrases(statement) if p in pages["book/exam.html"]]
        assert len(shown) >= len(phrases(statement)) // 2, f"statement not found on the exam page: {statement[:80]!r}"


def test_the_practice_toc_drops_the_solution_parts_only():
    """A part that the script does not know, e.g. one added later, stays; a renamed solution part is an error."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("book_config", ROOT / "scripts" / "book_config.py")
    book_config = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(book_config)
    toc = {"format": "jb-book", "root": "book/intro", "parts": [
        {"caption": "The exam", "chapters": [{"file": "book/exam"}]},
        {"caption": "Worked exercises", "chapters": [{"file": "notebooks/a", "sections": [{"file": "notebooks/b"}]}]},
        {"caption": "Further worked exercises", "chapters": [{"file": "book/further"}, {"file": "notebooks/c"}]},
        {"caption": "Something new", "chapters": [{"file": "book/practice/x"}]},
        {"caption": "Corrections", "chapters": [{"file": "book/errata"}]},
    ]}
    kept, dropped = book_config.practice_toc(toc)
    assert [p["caption"] for p in kept["parts"]] == ["The exam", "Something new"]
    assert kept["root"] == "book/intro"
    assert sorted(dropped) == ["book/errata", "book/further", "notebooks/a", "notebooks/b", "notebooks/c"]
    with pytest.raises(SystemExit, match="Corrections"):
        book_config.practice_toc({**toc, "parts": toc["parts"][:4]})
