"""Write a variant of _config.yml for the two documented build switches.

    --practice        the book without solutions, for exam practice: sphinx-exercise's ``hide_solutions``,
                      and a table of contents without the parts that hold worked solutions
                      (SOLUTION_PARTS), written as _toc.yml next to the config, for ``--toc``
    --pdf             the one-page build that ``make book-pdf`` prints (``--builder singlehtml``): adds the
                      extension ``offline_book.singlehtml`` (sphinx-proof's nodes on that builder); combines
                      with ``--practice``
    --repo-url URL    the book's public repository: turns on the repository button and the launch
                      buttons (Binder, Colab, JupyterHub); without it no button points nowhere

Prints the path of the written config (under _build/), for ``jupyter-book build . --config``.
"""
import argparse
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]

# The parts of _toc.yml whose pages are worked solutions: the practice edition leaves them out. Every
# other part (the exam, the notation, the practice pages, any part added later) stays in it.
SOLUTION_PARTS = ("Worked exercises", "Further worked exercises", "Corrections")


def toc_files(entry: dict) -> list[str]:
    """Every file of a _toc.yml part, chapter or section, its subtree included."""
    files = [entry["file"]] if "file" in entry else []
    for key in ("parts", "chapters", "sections"):
        for child in entry.get(key, []):
            files += toc_files(child)
    return files


def practice_toc(toc: dict) -> tuple[dict, list[str]]:
    """The table of contents without the SOLUTION_PARTS, and the files that it leaves out."""
    captions = [part.get("caption") for part in toc["parts"]]
    missing = [caption for caption in SOLUTION_PARTS if caption not in captions]
    if missing:  # a renamed part would otherwise put its solutions back into the practice edition
        raise SystemExit(f"_toc.yml has no part {missing}; its parts are {captions}: update SOLUTION_PARTS")
    kept = [part for part in toc["parts"] if part.get("caption") not in SOLUTION_PARTS]
    dropped = [file for part in toc["parts"] if part.get("caption") in SOLUTION_PARTS for file in toc_files(part)]
    return {**toc, "parts": kept}, dropped


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--practice", action="store_true")
    parser.add_argument("--pdf", action="store_true")
    parser.add_argument("--repo-url", default="")
    parser.add_argument("--out", default=str(ROOT / "_build" / "config" / "_config.yml"))
    args = parser.parse_args()

    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    if args.practice:
        toc, dropped = practice_toc(yaml.safe_load((ROOT / "_toc.yml").read_text()))
        (out.parent / "_toc.yml").write_text(yaml.safe_dump(toc, sort_keys=False, allow_unicode=True))
        config["sphinx"]["config"]["hide_solutions"] = True
        config["sphinx"]["config"]["book_edition"] = "practice"  # offline_book.edition: {only} and {worked}
        config["exclude_patterns"] += [f"{file}.*" for file in dropped]
        config["title"] += " (practice edition, no solutions)"
    if args.pdf:
        config["sphinx"]["extra_extensions"] = config["sphinx"]["extra_extensions"] + ["offline_book.singlehtml"]
    if args.repo_url:
        if not args.repo_url.startswith(("https://", "http://")):
            raise SystemExit(f"REPO_URL must be an http(s) URL, got {args.repo_url!r}")
        config["repository"]["url"] = args.repo_url
        config["html"]["use_repository_button"] = True
        config["launch_buttons"] = {
            "notebook_interface": "jupyterlab",
            "binderhub_url": "https://mybinder.org",
            "colab_url": "https://colab.research.google.com",
        }
    out.write_text(yaml.safe_dump(config, sort_keys=False, allow_unicode=True))
    print(out)


if __name__ == "__main__":
    main()
