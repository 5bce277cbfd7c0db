"""Write a variant of _config.yml for the two documented build switches.

    --practice        the book without solutions (sphinx-exercise's ``hide_solutions``), for exam practice
    --repo-url URL    the book's public repository: turns on the repository button and the launch
                      buttons (Binder, Colab, JupyterHub); without it no button points nowhere

Prints the path of the written config (under _build/), for ``jupyter-book build . --config``.
"""
import argparse
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--practice", action="store_true")
    parser.add_argument("--repo-url", default="")
    parser.add_argument("--out", default=str(ROOT / "_build" / "config" / "_config.yml"))
    args = parser.parse_args()

    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    if args.practice:
        config["sphinx"]["config"]["hide_solutions"] = True
        config["title"] += " (practice edition, no solutions)"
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
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(yaml.safe_dump(config, sort_keys=False, allow_unicode=True))
    print(out)


if __name__ == "__main__":
    main()
