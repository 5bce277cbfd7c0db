"""A class set of exams with one key, for instructors: ``python -m helpers.practice exams --seeds 2025-2054``.

Each seed's exam is written by ``exam.write`` into its own folder ``DIR/<seed>/``, exactly the files
``python -m helpers.practice exam --seed <seed>`` writes (same bytes). Beside them:

    key.json   every exam's answers.json document, in seed order, in one file (``key.schema.json``:
               format "r2-key", version 1, each exam under the answers schema of the same version)
    key.csv    one row per exam, exercise and answer: exam_seed, exercise, family, exercise_seed,
               answer, kind, unit, value, rtol, atol, tolerance (what the checker accepts, as the
               solution page says it: "4 significant digits (a 0 within atol)"), label

The exams are generated in parallel by up to ``jobs`` worker processes (default: the cores this
process may use), then printed to PDF by up to ``jobs`` Chromium instances, each printing its share
of the pages in one browser. The workers are forked, so they inherit the registry of families and
the fixed hash seed of the command; each exam depends on its seed alone, so the set has the same
bytes whatever the number of workers.

Seeds are given as ``2025-2054`` (inclusive), ``2025`` or a comma-separated list of both
(``2025,2030-2032``); an empty or reversed range, a repeated seed or more than ``MAX_EXAMS`` exams is
refused (``parse_seeds``). The output folder must be new, empty, or an earlier class set (its
key.json, key.csv and the seed folders that key.json lists, which are replaced): a folder holding
anything else is refused, so that no file of the instructor's is overwritten or mixed in.
"""
from __future__ import annotations

import csv
import io
import json
import multiprocessing
import os
import shutil
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Sequence

from helpers.publish import exam as E
from helpers.exercises.variant import seed_value

KEY_FORMAT = "r2-key"
KEY_VERSION = 1
KEY_SCHEMA_PATH = Path(__file__).with_name("key.schema.json")
KEY_SCHEMA_ID = "https://robotics2.example/schemas/key-1.schema.json"
KEY_FILES = ("key.json", "key.csv")
KEY_COLUMNS = ("exam_seed", "exercise", "family", "exercise_seed", "answer", "kind", "unit", "value",
               "rtol", "atol", "tolerance", "label")
#: Most exams in one set (a typo such as 2025-20540 would otherwise run for hours).
MAX_EXAMS = 1000


def parse_seeds(text: str) -> tuple[int, ...]:
    """``"2025-2054"``, ``"2025"`` or ``"2025,2030-2032"`` as a tuple of exam seeds, in the order given."""
    items = [item.strip() for item in str(text).split(",")]
    if not any(items):
        raise ValueError("--seeds is empty: give a range such as 2025-2054")
    seeds: list[int] = []
    for item in items:
        if not item:
            raise ValueError(f"--seeds {text!r} has an empty item between commas")
        first, dash, last = item.partition("-")
        if dash:
            a, b = seed_value(first.strip()), seed_value(last.strip())
            if b < a:
                raise ValueError(f"the seed range {item!r} is reversed or empty: write it low-high, e.g. {b}-{a}")
            if b - a + 1 > MAX_EXAMS:
                raise ValueError(f"the seed range {item!r} holds {b - a + 1} exams, more than {MAX_EXAMS}")
            seeds.extend(range(a, b + 1))
        else:
            seeds.append(seed_value(item))
    twice = sorted({s for s in seeds if seeds.count(s) > 1}) if len(seeds) != len(set(seeds)) else []
    if twice:
        raise ValueError(f"seed {twice[0]} is given twice in --seeds {text!r}")
    if len(seeds) > MAX_EXAMS:
        raise ValueError(f"--seeds gives {len(seeds)} exams, more than {MAX_EXAMS}")
    return tuple(seeds)


def default_jobs() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:       # not on Linux
        return os.cpu_count() or 1


# ---------------------------------------------------------------------------------------------------
# The output folder
# ---------------------------------------------------------------------------------------------------
def previous_set(out: Path) -> tuple[list[str], list[str]]:
    """What an earlier class set left in ``out`` (names to replace) and what else is there (names)."""
    if not out.exists():
        return [], []
    entries = sorted(p.name for p in out.iterdir())
    ours: set[str] = set()
    key = out / "key.json"
    if key.is_file():
        try:
            document = json.loads(key.read_text(encoding="utf-8"))
            if document.get("format") == KEY_FORMAT:
                ours = {"key.json", "key.csv"} | {str(x["exam_seed"]) for x in document.get("exams", [])}
        except (OSError, ValueError, TypeError, KeyError, AttributeError):
            ours = set()
    return [n for n in entries if n in ours], [n for n in entries if n not in ours]


def folder_problem(out: Path) -> str | None:
    """Why ``out`` cannot take a class set, or None (it is then made, or an earlier set in it replaced)."""
    if out.exists() and not out.is_dir():
        return f"the output folder {str(out)!r} is a file"
    _, other = previous_set(out)
    if other:
        shown = ", ".join(other[:5]) + (f" and {len(other) - 5} more" if len(other) > 5 else "")
        return (f"the output folder {str(out)!r} holds other files ({shown}): "
                "choose a new or empty folder, or one that holds an earlier class set")
    return E.writable_folder(out)


def clear_previous(out: Path) -> None:
    for name in previous_set(out)[0]:
        path = out / name
        shutil.rmtree(path) if path.is_dir() else path.unlink()


# ---------------------------------------------------------------------------------------------------
# Generation, in parallel
# ---------------------------------------------------------------------------------------------------
def _one_exam(task: tuple[int, str, tuple[str, ...]]) -> tuple[int, dict | None, str | None]:
    """Worker: generate and write one exam without PDFs; (seed, answers document, error)."""
    seed, out, families = task
    try:
        exam = E.make_exam(seed, families)
        E.write(exam, out, pdf=False)
        return seed, E.answers_document(exam), None
    except Exception as exc:      # reported by the parent with the seed; the other exams go on
        return seed, None, f"{type(exc).__name__}: {exc}"


def _print(pages: list[str]) -> str | None:
    """Worker: print a share of the pages in one Chromium; the error, or None."""
    from helpers.publish.pdf import print_pdfs

    try:
        print_pdfs([Path(p) for p in pages])
        return None
    except Exception as exc:
        return f"{type(exc).__name__}: {exc}"


def _pool(jobs: int) -> ProcessPoolExecutor:
    # fork: the workers inherit the registry of families (tests register fakes) and PYTHONHASHSEED.
    method = "fork" if "fork" in multiprocessing.get_all_start_methods() else None
    return ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context(method))


def preload(families: Sequence[str]) -> None:
    """Import the families' modules (sympy, the library) once, before the workers fork and share them."""
    from helpers.exercises import family

    for name in families:
        family(name)


def map_tasks(function, tasks: list, jobs: int) -> list:
    if jobs <= 1 or len(tasks) <= 1:
        return [function(t) for t in tasks]
    with _pool(min(jobs, len(tasks))) as pool:
        return list(pool.map(function, tasks))


def write_class_set(seeds: Sequence[int], out, families: Sequence[str] = E.EXAM_FAMILIES, pdf: bool = True,
                    jobs: int | None = None) -> dict[str, Path]:
    """Write one exam folder per seed and the key into ``out``; the key's paths. ``RuntimeError`` names
    every exam that failed (the others are written, the key is not)."""
    out = Path(out)
    families = E.parse_families(",".join(families))
    jobs = max(1, int(jobs or default_jobs()))
    clear_previous(out)
    out.mkdir(parents=True, exist_ok=True)
    preload(families)
    results = map_tasks(_one_exam, [(seed, str(out / str(seed)), families) for seed in seeds], jobs)
    failed = [f"exam {seed}: {error}" for seed, _, error in results if error]
    if failed:
        raise RuntimeError(f"{len(failed)} of {len(seeds)} exams failed: " + "; ".join(failed))
    if pdf:
        pages = [str(out / str(seed) / f"{name}.html") for seed in seeds for name in ("statement", "solution")]
        shares = [pages[i::jobs] for i in range(min(jobs, len(pages)))]
        errors = [e for e in map_tasks(_print, shares, jobs) if e]
        if errors:
            raise RuntimeError("printing failed: " + "; ".join(errors))
    documents = [document for _, document, _ in results]
    paths = {"key.json": out / "key.json", "key.csv": out / "key.csv"}
    paths["key.json"].write_text(E.dumps(key_document(documents, families)), encoding="utf-8")
    paths["key.csv"].write_text(key_csv(documents), encoding="utf-8")
    return paths


# ---------------------------------------------------------------------------------------------------
# The key
# ---------------------------------------------------------------------------------------------------
def key_document(documents: Sequence[dict], families: Sequence[str]) -> dict:
    """The content of ``key.json`` (see ``key.schema.json``)."""
    return {"$schema": KEY_SCHEMA_ID, "format": KEY_FORMAT, "version": KEY_VERSION,
            "families": list(families), "exams": list(documents)}


def key_schema() -> dict:
    return json.loads(KEY_SCHEMA_PATH.read_text())


def _number(x: float) -> str:
    return repr(float(x))


def key_value(a: dict) -> str:
    """An answer's value in the key: the stored number (full precision), a vector as [a, b, ...]
    (row by row for a matrix), an expression as its plain text."""
    if a["kind"] == "number":
        return _number(a["value"])
    if a["kind"] == "vector":
        return "[" + ", ".join(_number(x) for x in a["value"]) + "]"
    return a["expression"]


def key_rows(documents: Sequence[dict]) -> list[dict]:
    rows = []
    for document in documents:
        for x in document["exercises"]:
            for a in x["answers"]:
                rows.append({"exam_seed": document["exam_seed"], "exercise": x["number"], "family": x["family"],
                             "exercise_seed": x["seed"], "answer": a["name"], "kind": a["kind"], "unit": a["unit"],
                             "value": key_value(a), "rtol": f"{a['rtol']:g}", "atol": f"{a['atol']:g}",
                             "tolerance": E.tolerance_text(a), "label": a["label"]})
    return rows


def key_csv(documents: Sequence[dict]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=KEY_COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(key_rows(documents))
    return buffer.getvalue()
