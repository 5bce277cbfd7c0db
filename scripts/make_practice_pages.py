"""Write the book's Practice part (book/practice/) from the seeds in helpers.publish.pages.SEEDS.

Usage:
    python scripts/make_practice_pages.py                 # every family, the seeds of SEEDS
    python scripts/make_practice_pages.py --out DIR       # somewhere else (the regeneration test)
    python scripts/make_practice_pages.py --seeds demo=1,2,3 --family demo=helpers.exercises.demo
        # other seeds, or a family module not in the registry (here the stand-in demo family);
        # --path DIR adds a folder to import such a module from

Regenerating gives identical files; commit book/practice/ after running it. The script runs with
PYTHONHASHSEED=0 (it re-executes itself once when that is not set), as `python -m helpers.practice`
does: sympy's simplification paths can depend on string hashing.
"""
import argparse
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def key_value(text: str) -> tuple[str, str]:
    key, sep, value = text.partition("=")
    if not sep or not key or not value:
        raise argparse.ArgumentTypeError(f"expected KEY=VALUE, got {text!r}")
    return key, value


def seed_list(text: str) -> tuple[str, tuple[int, ...]]:
    key, value = key_value(text)
    try:
        seeds = tuple(int(s, 10) for s in value.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"seeds must be integers separated by commas, got {value!r}") from None
    return key, seeds


def main(argv=None) -> int:
    from helpers.publish import pages
    from helpers.exercises import MODULES

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=pages.PRACTICE_DIR)
    parser.add_argument("--seeds", type=seed_list, action="append", default=[], metavar="KEY=S1,S2,...")
    parser.add_argument("--family", type=key_value, action="append", default=[], metavar="KEY=MODULE")
    parser.add_argument("--path", action="append", default=[], help="a folder to import family modules from")
    args = parser.parse_args(argv)
    for folder in args.path:
        sys.path.insert(0, str(Path(folder).resolve()))
    MODULES.update(dict(args.family))
    seeds = dict(args.seeds) or pages.SEEDS
    unknown = [k for k in seeds if k not in MODULES]
    if unknown:
        parser.error(f"unknown family {', '.join(unknown)}: known are {', '.join(MODULES)} (or give --family KEY=MODULE)")
    start = time.perf_counter()
    try:
        written = pages.write_pages(args.out, seeds, modules=MODULES)
    except ModuleNotFoundError as e:
        print(f"a family module is missing ({e.name}): merge the families first, or pass --seeds for "
              f"the ones present (e.g. --seeds demo=1,2,3 --family demo=helpers.exercises.demo)",
              file=sys.stderr)
        return 2
    n_pages = sum(1 for p in written if p.suffix == ".md") - 1
    print(f"wrote {n_pages} practice pages ({len(written)} files) into {args.out} in "
          f"{time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    if os.environ.get("PYTHONHASHSEED") != "0":
        os.execve(sys.executable, [sys.executable, *sys.argv], {**os.environ, "PYTHONHASHSEED": "0"})
    sys.exit(main())
