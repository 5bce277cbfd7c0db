"""The whole book as a PDF (`make book-pdf`, issue 19 item 4), read back with pdftotext.

`make book-pdf` runs once per edition into a temporary folder, as a user runs it (the two editions at
the same time). The full edition's PDF must hold every chapter's title (read from the sources of _toc.yml,
not from the build), a sample of the numbers that each worked notebook prints (read from the notebooks'
stored text outputs), the errata, page numbers, and no raw TeX and no blank page; every formula of every
page, measured as printed (the report that `book_pdf.py --report` writes), fits the A4 text column at
85 % of the text size or more. The practice edition's PDF holds the practice pages and none of the worked notebooks, the
corrections or a solution.
R2_BOOK_PDF_DIR=<folder> tests the PDFs that `make book-pdf` wrote there before (both editions).
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
TOC = yaml.safe_load((ROOT / "_toc.yml").read_text())
WORKED = [ROOT / "notebooks" / f"{name}.ipynb" for name in ("ex1_moving_frames", "ex2_pointing", "ex3_elastic_pd",
                                                             "ex4_fault_residual")]
NUMBER = re.compile(r"(?<![\w.])-?\d+\.\d{3,}(?![\d])")
SAMPLE = 6  # numbers per notebook
#: TeX that typeset math never leaves in the text; the notebooks' code cells may show it (their source).
RAW_TEX = (r"\frac", "$$", r"\begin{", r"\boldsymbol", r"\(", r"\[")


def toc_files(entry) -> list[str]:
    files = [entry["file"]] if "file" in entry else []
    for key in ("parts", "chapters", "sections"):
        for child in entry.get(key, []):
            files += toc_files(child)
    return files


def title(file: str) -> str:
    """The first heading of a page of _toc.yml, as plain text (its math and markup dropped)."""
    path = ROOT / file
    path = next(p for p in (path.with_suffix(".md"), path.with_suffix(".ipynb")) if p.exists())
    if path.suffix == ".ipynb":
        text = "\n".join("".join(c["source"]) for c in json.loads(path.read_text())["cells"] if c["cell_type"] == "markdown")
    else:
        text = path.read_text()
    heading = next(line for line in text.splitlines() if line.startswith("# "))[2:]
    return re.sub(r"\$[^$]*\$|[*_`]", " ", heading)


def plain(text: str) -> str:
    """Words and numbers only, one space apart: what survives pdftotext's line breaks and ligatures."""
    text = text.replace("\ufb01", "fi").replace("\ufb02", "fl").replace("\u2019", "'")
    return " " + " ".join(re.findall(r"[A-Za-z0-9]+", text)) + " "


def code_sources() -> str:
    """The source of every code cell of the notebooks, as the book shows it."""
    return "\n".join("".join(c["source"]) for nb in sorted(ROOT.glob("notebooks/*.ipynb"))
                     for c in json.loads(nb.read_text())["cells"] if c["cell_type"] == "code")


def printed_numbers(notebook: Path) -> list[str]:
    """A sample of the numbers the notebook prints as text (stored text/plain and stream outputs of the
    cells whose output is shown), spread over the notebook."""
    numbers = []
    for cell in json.loads(notebook.read_text())["cells"]:
        tags = cell.get("metadata", {}).get("tags", [])
        if cell["cell_type"] != "code" or {"remove-output", "remove-cell"} & set(tags):
            continue
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "application/vnd.jupyter.widget-view+json" in data or "text/html" in data or "text/latex" in data:
                continue
            text = "".join(out.get("text", "")) if out.get("output_type") == "stream" else "".join(data.get("text/plain", ""))
            numbers += NUMBER.findall(text)
    numbers = list(dict.fromkeys(n.lstrip("-") for n in numbers))
    assert len(numbers) >= 3, f"{notebook.name}: only {numbers} printed"
    count = min(SAMPLE, len(numbers))
    step = len(numbers) / count
    return [numbers[int(k * step)] for k in range(count)]


@pytest.fixture(scope="module")
def pdfs(tmp_path_factory):
    """{edition: (pdf path, pages' text, formula report, seconds)}, `make book-pdf` run for each edition."""
    given = os.environ.get("R2_BOOK_PDF_DIR")
    folder = Path(given) if given else tmp_path_factory.mktemp("book-pdf")
    editions = {"full": "robotics2-book", "practice": "robotics2-book-practice"}

    def book_pdf(edition: str) -> float:
        start = time.monotonic()
        if not given:
            subprocess.run(["make", "-s", "book-pdf", f"EDITION={edition}", f"PDF_DIR={folder}"], cwd=ROOT, check=True)
        return time.monotonic() - start

    # Both editions at the same time: each build is one Python process (Sphinx) and then one Chromium
    # renderer (MathJax, the print), each busy on one core, so on CI's two cores the pair takes about as long
    # as the full edition alone. Each writes its own PDF_DIR/EDITION/; `make figures` replaces its files whole.
    with ThreadPoolExecutor(max_workers=len(editions)) as pool:
        times = dict(zip(editions, pool.map(book_pdf, editions)))
    out = {}
    for edition, name in editions.items():
        seconds = times[edition]
        pdf = folder / f"{name}.pdf"
        text = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], check=True, capture_output=True, text=True).stdout
        report = json.loads((folder / f"{name}.formulas.json").read_text())
        out[edition] = (pdf, text.split("\f")[:-1], report, seconds)
        print(f"\n{edition}: {pdf.name}, {len(out[edition][1])} pages, {len(report)} formulas, {seconds:.0f} s")
    return out


def test_the_pdf_holds_every_chapter_and_the_errata(pdfs):
    _, pages, _, _ = pdfs["full"]
    text = plain(" ".join(pages))
    titles = [title(f) for f in toc_files(TOC)]
    assert "Errata" in " ".join(titles) or any("rrat" in t for t in titles)
    missing = [t for t in titles if plain(t) not in text]
    assert not missing, f"chapter titles not in the PDF: {missing}"
    assert plain("Contents") in plain(pages[0] + pages[1])


def test_the_pdf_holds_numbers_printed_by_each_worked_notebook(pdfs):
    text = " ".join(pdfs["full"][1])
    for notebook in WORKED:
        missing = [n for n in printed_numbers(notebook) if n not in text]
        assert not missing, f"{notebook.name}: numbers of its stored outputs not in the PDF: {missing}"


def test_the_panels_are_printed_as_pictures_with_a_pointer_to_the_live_notebook(pdfs):
    text = plain(" ".join(pdfs["full"][1]))
    for notebook in WORKED:
        assert plain(f"is in the notebook notebooks/{notebook.name}") in text, notebook.name


@pytest.mark.parametrize("edition", ["full", "practice"])
def test_pages_are_numbered_none_blank_and_no_raw_tex_is_left(pdfs, edition):
    _, pages, _, _ = pdfs[edition]
    assert len(pages) > 50
    for number, page in enumerate(pages, start=1):
        footer = f"{number} / {len(pages)}"
        assert footer in page, f"page {number} has no page number"
        body = page.replace(footer, "").strip()
        assert len(body.split()) >= 5, f"page {number} is blank or nearly: {body!r}"
    code = " ".join(code_sources().split())
    for number, page in enumerate(pages, start=1):
        for line in page.splitlines():
            if any(raw in line for raw in RAW_TEX) and " ".join(line.split()) not in code:
                pytest.fail(f"raw TeX left on page {number} of the {edition} PDF (not code of a notebook): {line.strip()!r}")


@pytest.mark.parametrize("edition", ["full", "practice"])
def test_every_formula_of_the_book_is_printed_at_85_percent_or_more(pdfs, edition):
    report = pdfs[edition][2]
    assert len(report) > 1000
    small = [(round(b["scale"], 2), b["tex"][:80]) for b in report if b["scale"] < 0.85]
    assert not small, f"formulas below 85 % of the text size: {small[:10]}"


@pytest.mark.parametrize("edition", ["full", "practice"])
def test_every_formula_of_the_book_is_printed_whole(pdfs, edition):
    report = pdfs[edition][2]
    wide = [(round(b["width"]), b["tex"][:80]) for b in report if b["overflow"] > 0.5]
    assert not wide, f"{len(wide)} formulas wider than the text column: {wide[:10]}"


def test_the_practice_edition_has_no_worked_solution(pdfs):
    text = plain(" ".join(pdfs["practice"][1]))
    for file in ("book/practice/index", "book/exam"):
        assert plain(title(file)) in text
    for notebook in WORKED:
        assert plain(title(notebook.relative_to(ROOT).with_suffix("").as_posix())) not in text
    assert plain(title("book/errata")) not in text
    assert " Solution to " not in text
