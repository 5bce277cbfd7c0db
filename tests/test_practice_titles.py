"""Variants a student can tell apart: titles, index entries with a size, and figure captions (issue 18, item 7)."""
import re

import pytest

from helpers.publish import pages
from helpers.exercises import generate

PRACTICE = pages.PRACTICE_DIR


def _headings() -> dict[str, str]:
    out = {}
    for path in sorted(PRACTICE.glob("ex*.md")):
        out[path.stem] = re.search(r"^# (.+)$", path.read_text(encoding="utf-8"), re.M).group(1)
    return out


def test_the_committed_titles_name_what_differs_and_repeat_little():
    headings = _headings()
    assert len(headings) == sum(len(s) for s in pages.SEEDS.values())
    for key in pages.SEEDS:
        titles = [t.rsplit(", seed", 1)[0] for name, t in headings.items() if name.startswith(key)]
        assert len(set(titles)) >= 4, (key, titles)  # ten pages, at least four different descriptions
    for name, title in headings.items():
        assert title.endswith(f"seed {name.split('-')[1]}")
        key = name.split("-")[0]
        patterns = {"ex1": r"(an?) ([RP]{2,4}|\dR) robot", "ex2": r"planar \dR arm (pointing|on a moving target)",
                    "ex3": r"planar \dR arm (under gravity|in a horizontal plane), PD",
                    "ex4": r"(RR|RP|PR|PP) robot in a (vertical|horizontal) plane, a (step|ramp) fault on joint [12]"}
        if key in patterns:  # the families of issue 17 test their own titles
            assert re.search(patterns[key], title), (name, title)


@pytest.mark.parametrize("key, seed", [("ex1", 101), ("ex2", 201), ("ex3", 303), ("ex4", 404)])
def test_title_caption_and_index_entry_follow_the_variant(key, seed):
    v = generate(key, seed)
    d = v.data
    if key == "ex1":
        joints = f"{d['n']}R" if d["joints"] == "R" * d["n"] else d["joints"]
        assert f" {joints} robot" in v.title
    elif key == "ex2":
        assert f"planar {d['n']}R arm" in v.title and ("pointing" in v.title) == (d["task"] == "pointing")
    elif key == "ex3":
        assert f"planar {d['n']}R arm" in v.title and ("under gravity" in v.title) == d["gravity"]
        assert ("gravity compensation" in v.title) == (d["law"] == "PD+g")
    else:
        f = d["fault"]
        assert f"{d['robot']} robot" in v.title and f"a {f['shape']} fault on joint {f['joint']}" in v.title
    alt = pages.figure_alt(v)
    assert alt == d["figure_alt"] and not alt.startswith("The figure of the exercise")
    assert "q_d = (" in alt or "q = (" in alt
    assert pages.figure_caption(v).endswith(".") and not pages.figure_caption(v).endswith("..")
    n = d.get("n", 2)
    assert pages.index_entry(v) == f"- {{ref}}`practice-{key}-{seed}` ({n} joint{'s' if n != 1 else ''}, {len(v.answers)} answers)"
    page = (PRACTICE / f"{key}-{seed}.md").read_text(encoding="utf-8")
    assert f"# {pages.page_title(v)}\n" in page and f":alt: {alt}\n" in page


def test_the_index_gives_each_entry_a_size():
    index = (PRACTICE / "index.md").read_text(encoding="utf-8")
    entries = re.findall(r"^- \{ref\}`practice-(ex\d+-\d+)` \((?:(\d) joints?, )?(\d+) answers\)$", index, re.M)
    assert len(entries) == sum(len(s) for s in pages.SEEDS.values())
    # the families whose draws have a robot arm give its joints (a free camera, ex15, has none)
    without = {name.split("-")[0] for name, n, _ in entries if not n}
    assert without <= {"ex15"}, without
