"""Generated exams and exercises from the command line.

    python -m helpers.practice exam --seed 2025 [--families ex1,ex5,ex6,ex8] [--out DIR] [--no-pdf]
        one exam (default: the June 2024 four, ex1..ex4): statement.html/.pdf, solution.html/.pdf,
        figures/, answers.json; DIR defaults to _build/exams/<seed>/
    python -m helpers.practice exams --seeds 2025-2054 [--families ...] [--out DIR] [--no-pdf] [--jobs N]
        a class set: one exam folder per seed and the key, key.csv and key.json (helpers.publish.classset);
        DIR defaults to _build/exams/set-<first>-<last>/
    python -m helpers.practice grade --key DIR/key.json --responses answers.csv [--weights F] [--out DIR]
        graded.csv, scores.csv and a summary (helpers.publish.grade)
    python -m helpers.practice moodle --seeds 2025-2054 --out bank.xml [--families ...] [--jobs N]
        a Moodle XML question bank, one Cloze question per family and seed (helpers.publish.moodle)
    python -m helpers.practice variant ex2 --seed 7 [--out DIR] [--pdf]
        one exercise: a summary on stdout; with --out, its pages and answers.json as well

Bad arguments (an unknown family, a seed that is not a non-negative integer, an empty or reversed
seed range, an output folder that cannot be written or, for a class set, holds other files, a
key, responses or weights file that cannot be read) end with a one-line message and exit status 2;
a generation that fails, with status 1.

The process runs with PYTHONHASHSEED=0 (it re-executes itself once when that is not set): sympy's
simplifications may take paths that depend on string hashing, and the same seed must give the same
bytes in every run.
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path


def _seed(text: str) -> int:
    from helpers.exercises.variant import seed_value

    try:
        return seed_value(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def writable_folder(path: Path) -> str | None:
    from helpers.publish.exam import writable_folder as why_not

    return why_not(path)


def _families(text: str) -> tuple[str, ...]:
    from helpers.publish.exam import parse_families

    try:
        return parse_families(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _seeds(text: str) -> tuple[int, ...]:
    from helpers.publish.classset import parse_seeds

    try:
        return parse_seeds(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _jobs(text: str) -> int:
    if not text.strip().isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"--jobs must be a whole number >= 1, got {text!r}")
    return int(text)


def parser() -> argparse.ArgumentParser:
    from helpers.exercises import MODULES

    p = argparse.ArgumentParser(prog="python -m helpers.practice",
                                description="Generated, solved and verified exercises and exams.")
    sub = p.add_subparsers(dest="command", required=True, metavar="{exam,exams,grade,moodle,variant}")
    families_help = (f"comma-separated families, one exercise each, in this order (registered: {', '.join(MODULES)}; "
                     "default: ex1,ex2,ex3,ex4)")
    exam = sub.add_parser("exam", help="one exam with its solution, figures, answers.json and PDFs")
    exam.add_argument("--seed", type=_seed, required=True, help="the exam seed (a non-negative integer)")
    exam.add_argument("--families", type=_families, help=families_help)
    exam.add_argument("--out", type=Path, help="output folder (default: _build/exams/<seed>/)")
    exam.add_argument("--no-pdf", action="store_true", help="write the HTML pages only")
    exams = sub.add_parser("exams", help="a class set: one exam per seed, and key.csv, key.json")
    exams.add_argument("--seeds", type=_seeds, required=True, help="exam seeds: 2025-2054, 2025, or a list 2025,2030-2032")
    exams.add_argument("--families", type=_families, help=families_help)
    exams.add_argument("--out", type=Path, help="output folder (default: _build/exams/set-<first>-<last>/)")
    exams.add_argument("--no-pdf", action="store_true", help="write the HTML pages only")
    exams.add_argument("--jobs", type=_jobs, help="worker processes (default: the number of cores)")
    grade = sub.add_parser("grade", help="grade typed answers against a class set's key")
    grade.add_argument("--key", type=Path, required=True, help="key.json of a class set (or one exam's answers.json)")
    grade.add_argument("--responses", type=Path, required=True,
                       help="CSV with the columns student, exam_seed, exercise, answer, text")
    grade.add_argument("--weights", type=Path, help="CSV with the columns family, answer, weight (optional)")
    grade.add_argument("--out", type=Path, help="folder for graded.csv and scores.csv (default: the responses' folder)")
    moodle = sub.add_parser("moodle", help="a Moodle XML question bank (Cloze), one category per family")
    moodle.add_argument("--seeds", type=_seeds, required=True, help="exam seeds: 2025-2054, 2025, or a list")
    moodle.add_argument("--families", type=_families, help=f"comma-separated families (default: all registered, {', '.join(MODULES)})")
    moodle.add_argument("--out", type=Path, required=True, help="the XML file to write")
    moodle.add_argument("--jobs", type=_jobs, help="worker processes (default: the number of cores)")
    variant = sub.add_parser("variant", help="one exercise of one family")
    variant.add_argument("family", help=f"the family: one of {', '.join(MODULES)}")
    variant.add_argument("--seed", type=_seed, required=True, help="the variant seed (a non-negative integer)")
    variant.add_argument("--out", type=Path, help="also write its pages and answers.json into this folder")
    variant.add_argument("--pdf", action="store_true", help="with --out, print the pages to PDF too")
    return p


def main(argv=None) -> int:
    from helpers.exercises import MODULES

    p = parser()
    args = p.parse_args(argv)
    if args.command == "variant" and args.family not in MODULES:
        p.error(f"unknown family {args.family!r}: choose one of {', '.join(MODULES)}")
    if args.command == "variant" and args.pdf and args.out is None:
        p.error("--pdf needs --out (the folder to write the pages and PDFs into)")
    if args.command == "exam" and args.out is None:
        args.out = Path("_build") / "exams" / str(args.seed)
    if args.command == "exams":
        from helpers.publish.classset import folder_problem

        if args.out is None:
            args.out = Path("_build") / "exams" / f"set-{args.seeds[0]}-{args.seeds[-1]}"
        if reason := folder_problem(args.out):
            p.error(reason)
    elif args.command == "moodle":
        if args.out.is_dir():
            p.error(f"--out {str(args.out)!r} is a folder: give the XML file to write, e.g. bank.xml")
        if reason := writable_folder(args.out.parent if str(args.out.parent) else Path(".")):
            p.error(reason)
    elif args.command == "grade":
        if args.out is None:
            args.out = args.responses.parent
        if reason := writable_folder(args.out):
            p.error(reason)
    elif args.out is not None and (reason := writable_folder(args.out)):
        p.error(reason)
    try:
        return {"exam": _exam, "exams": _exams, "grade": _grade, "moodle": _moodle, "variant": _variant}[args.command](args, p)
    except (ImportError, RuntimeError, ValueError, OSError) as exc:
        print(f"{p.prog} {args.command}: error: {exc}", file=sys.stderr)
        return 1


def _wrote(paths: dict) -> int:
    for name, path in paths.items():
        print(f"wrote {path}  ({name})")
    return 0


def _exam(args, p) -> int:
    from helpers.publish import exam as E

    exam = E.make_exam(args.seed, args.families or E.EXAM_FAMILIES)
    return _wrote(E.write(exam, args.out, pdf=not args.no_pdf))


def _variant(args, p) -> int:
    from helpers.publish import exam as E

    exam = E.single(args.family, args.seed)
    print(E.summary(exam))
    return _wrote(E.write(exam, args.out, pdf=args.pdf) if args.out is not None else {})


def _exams(args, p) -> int:
    import time

    from helpers.publish import classset as C
    from helpers.publish import exam as E

    start = time.perf_counter()
    families = args.families or E.EXAM_FAMILIES
    jobs = min(args.jobs or C.default_jobs(), len(args.seeds))
    paths = C.write_class_set(args.seeds, args.out, families, pdf=not args.no_pdf, jobs=jobs)
    seconds = time.perf_counter() - start
    print(f"wrote {len(args.seeds)} exams ({', '.join(families)}; {'no PDFs' if args.no_pdf else 'with PDFs'}) "
          f"into {args.out}/<seed>/ with {jobs} worker{'s' if jobs > 1 else ''} in {seconds:.1f} s")
    return _wrote(paths)


def _grade(args, p) -> int:
    from helpers.publish import grade as G

    try:
        key = G.Key.load(args.key)
        result = G.grade(key, args.responses, args.weights)
    except G.InputError as exc:
        p.error(str(exc))
    paths = G.write(result, args.out)
    print(result.summary())
    return _wrote(paths)


def _moodle(args, p) -> int:
    from helpers.publish import classset as C
    from helpers.publish import moodle as M
    from helpers.exercises import MODULES

    families = args.families or tuple(MODULES)
    jobs = min(args.jobs or C.default_jobs(), len(args.seeds) * len(families))
    text = M.bank_xml(args.seeds, families, jobs)
    args.out.write_text(text, encoding="utf-8")
    count = len(args.seeds) * len(families)
    print(f"wrote {args.out}: {count} Cloze questions in {len(families)} categories "
          f"({', '.join(families)}; exam seeds {args.seeds[0]}..{args.seeds[-1]}), {len(text.encode()) / 1e6:.1f} MB")
    return 0


def reexec_with_fixed_hash_seed():
    """Run the command again with PYTHONHASHSEED=0 unless it is set so (sympy's paths depend on it)."""
    if os.environ.get("PYTHONHASHSEED") != "0":
        env = {**os.environ, "PYTHONHASHSEED": "0"}
        os.execve(sys.executable, [sys.executable, "-m", "helpers.practice", *sys.argv[1:]], env)
