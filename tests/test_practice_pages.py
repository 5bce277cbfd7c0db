"""The Practice part (book/practice/) is what helpers.publish.pages writes from its seeds.

Regenerating from the manifest's families and seeds into a temporary folder gives byte-identical
files, so the committed pages cannot drift from the code. Once the four families are in the
registry, the part must hold exactly the seeds of ``pages.SEEDS``.
"""
from __future__ import annotations

import html
import importlib
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from helpers.publish import pages
from helpers.exercises import MODULES


SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "make_practice_pages.py"


def committed_files():
    return {p.name: p.read_bytes() for p in pages.PRACTICE_DIR.iterdir() if p.is_file()}


def test_regenerating_from_the_manifest_gives_identical_files(tmp_path):
    """The script, in a fresh process, regenerates the manifest's families and seeds byte for byte."""
    families = pages.read_manifest()["families"]
    command = [sys.executable, str(SCRIPT), "--out", str(tmp_path)]
    for key, entry in families.items():
        command += ["--seeds", f"{key}=" + ",".join(map(str, entry["seeds"])), "--family", f"{key}={entry['module']}"]
    done = subprocess.run(command, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr
    fresh = {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()}
    committed = committed_files()
    assert sorted(fresh) == sorted(committed), "run `make practice-pages` and commit book/practice/"
    changed = [name for name in fresh if fresh[name] != committed[name]]
    assert not changed, f"book/practice/ differs from a regeneration in {changed}: run `make practice-pages`"


def test_the_part_holds_the_seeds_of_every_family():
    missing = []
    for key, module in MODULES.items():
        try:
            importlib.import_module(module)
        except ModuleNotFoundError:
            missing.append(key)
    if missing:
        pytest.skip(f"families not in this tree yet: {', '.join(missing)}; the committed pages are those of the families present")
    manifest = pages.read_manifest()["families"]
    assert {k: e["seeds"] for k, e in manifest.items()} == {k: list(s) for k, s in pages.SEEDS.items()}
    assert {k: e["module"] for k, e in manifest.items()} == {k: MODULES[k] for k in pages.SEEDS}


def test_seeds_are_ten_per_family_of_the_four():
    assert {"ex1", "ex2", "ex3", "ex4"} <= set(pages.SEEDS)  # and the further families of issue 17
    assert all(len(set(s)) >= 10 for s in pages.SEEDS.values())


def test_every_page_has_its_fields_figure_and_folded_solution():
    manifest = pages.read_manifest()["families"]
    for key, entry in manifest.items():
        for seed in entry["seeds"]:
            text = (pages.PRACTICE_DIR / f"{key}-{seed}.md").read_text()
            assert "````{exercise}" in text and f"````{{solution}} exercise-{key}-{seed}" in text
            assert ":class: dropdown" in text
            figure = re.search(r"```\{figure\} (\S+)\n:alt: (.+)", text)
            assert figure and (pages.PRACTICE_DIR / figure.group(1)).is_file() and figure.group(2).strip()
            answers = [json.loads(html.unescape(m)) for m in re.findall(r'data-answer="([^"]*)"', text)]
            assert answers and all(a["kind"] in ("number", "vector", "expression") for a in answers)
            ids = re.findall(r'<input id="([^"]+)"', text)
            assert len(ids) == len(answers) and all(f'<label for="{i}">' in text for i in ids)
            assert text.count('aria-live="polite"') == len(answers)


def test_a_stored_answer_that_its_checker_rejects_stops_the_generation(tmp_path):
    from helpers.exercises import demo as fake_family
    from dataclasses import replace

    def broken(key, seed):
        v = fake_family.demo_variant(seed)
        bad = replace(v.answers[2], expression="m1 +")
        v.answers = (v.answers[0], v.answers[1], bad, v.answers[3])
        return v

    with pytest.raises(ValueError, match="its own stored answer 'm1 \\+'"):
        pages.write_pages(tmp_path, {"demo": (1,)}, make=broken)
