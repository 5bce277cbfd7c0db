"""Generated exams and exercises from the command line.

    python -m helpers.practice exam --seed 2025 [--out DIR] [--no-pdf]
        a four-exercise exam (ex1..ex4): statement.html/.pdf, solution.html/.pdf, figures/,
        answers.json; DIR defaults to _build/exams/<seed>/
    python -m helpers.practice variant ex2 --seed 7 [--out DIR] [--pdf]
        one exercise: a summary on stdout; with --out, its pages and answers.json as well

Bad arguments (an unknown family, a seed that is not a non-negative integer, an output folder that
cannot be written) end with a message and exit status 2; a generation that fails, with status 1.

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
    from helpers.practice.variant import seed_value

    try:
        return seed_value(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def writable_folder(path: Path) -> str | None:
    """Why ``path`` cannot be used as an output folder, or None when it can (it is made if missing)."""
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / ".write-test"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        return f"cannot write to the output folder {str(path)!r}: {exc.strerror or exc}"
    return None


def parser() -> argparse.ArgumentParser:
    from helpers.practice.families import MODULES

    p = argparse.ArgumentParser(prog="python -m helpers.practice",
                                description="Generated, solved and verified exercises and exams.")
    sub = p.add_subparsers(dest="command", required=True, metavar="{exam,variant}")
    exam = sub.add_parser("exam", help="a four-exercise exam with its solution, figures, answers.json and PDFs")
    exam.add_argument("--seed", type=_seed, required=True, help="the exam seed (a non-negative integer)")
    exam.add_argument("--out", type=Path, help="output folder (default: _build/exams/<seed>/)")
    exam.add_argument("--no-pdf", action="store_true", help="write the HTML pages only")
    variant = sub.add_parser("variant", help="one exercise of one family")
    variant.add_argument("family", help=f"the family: one of {', '.join(MODULES)}")
    variant.add_argument("--seed", type=_seed, required=True, help="the variant seed (a non-negative integer)")
    variant.add_argument("--out", type=Path, help="also write its pages and answers.json into this folder")
    variant.add_argument("--pdf", action="store_true", help="with --out, print the pages to PDF too")
    return p


def main(argv=None) -> int:
    from helpers.practice import exam as E
    from helpers.practice.families import MODULES

    p = parser()
    args = p.parse_args(argv)
    if args.command == "variant" and args.family not in MODULES:
        p.error(f"unknown family {args.family!r}: choose one of {', '.join(MODULES)}")
    if args.command == "variant" and args.pdf and args.out is None:
        p.error("--pdf needs --out (the folder to write the pages and PDFs into)")
    if args.command == "exam" and args.out is None:
        args.out = Path("_build") / "exams" / str(args.seed)
    if args.out is not None and (reason := writable_folder(args.out)):
        p.error(reason)
    try:
        exam = E.make_exam(args.seed) if args.command == "exam" else E.single(args.family, args.seed)
        if args.command == "exam":
            paths = E.write(exam, args.out, pdf=not args.no_pdf)
        else:
            print(E.summary(exam))
            paths = E.write(exam, args.out, pdf=args.pdf) if args.out is not None else {}
    except (ImportError, RuntimeError, ValueError, OSError) as exc:
        print(f"{p.prog} {args.command}: error: {exc}", file=sys.stderr)
        return 1
    for name, path in paths.items():
        print(f"wrote {path}  ({name})")
    return 0


def _reexec_with_fixed_hash_seed():
    if os.environ.get("PYTHONHASHSEED") != "0":
        env = {**os.environ, "PYTHONHASHSEED": "0"}
        os.execve(sys.executable, [sys.executable, "-m", "helpers.practice", *sys.argv[1:]], env)


if __name__ == "__main__":
    _reexec_with_fixed_hash_seed()
    sys.exit(main())
