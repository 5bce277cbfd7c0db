"""Copy the book's own copies of MathJax, require.js and the widget manager into assets/dist/.

The packages come from the npm registry at the versions pinned in assets/package-lock.json
(``npm ci --prefix assets``, run by ``make vendor``). Sphinx copies assets/dist/ as it is into the
root of the built book (``html_extra_path`` in _config.yml), so each page loads them as
``vendor/...`` from the book itself and never from a CDN. Only what the pages load is copied:

    vendor/mathjax/        tex-mml-chtml.js and the components it loads on demand (fonts, TeX
                           extensions, the accessibility menu)
    vendor/requirejs/      require.js (the widget manager is an AMD module)
    vendor/html-manager/   embed-amd.js (renders stored widget state) and its Font Awesome fonts
    vendor/mathjs/         math.js (the browser bundle) and its licence: the practice pages' answer
                           checker (assets/static/r2-practice.js) loads it on those pages only

Usage: python scripts/vendor_assets.py [--check]   (--check: only say whether dist/ is complete)
"""
import json
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODULES = ROOT / "assets" / "node_modules"
DIST = ROOT / "assets" / "dist"
VENDOR = DIST / "vendor"

MATHJAX_FILES = ["tex-mml-chtml.js"]
MATHJAX_DIRS = ["a11y", "adaptors", "input", "output/chtml", "sre", "ui"]
FONT_SUFFIXES = {".woff2", ".woff", ".ttf", ".eot", ".svg"}
PACKAGES = ("mathjax", "requirejs", "@jupyter-widgets/html-manager", "mathjs")


def installed_version(package: str) -> str:
    return json.loads((MODULES / package / "package.json").read_text())["version"]


def pinned_version(package: str) -> str:
    lock = json.loads((ROOT / "assets" / "package-lock.json").read_text())
    return lock["packages"][f"node_modules/{package}"]["version"]


def copy_tree(source: Path, target: Path):
    target.parent.mkdir(parents=True, exist_ok=True)
    shutil.copytree(source, target, dirs_exist_ok=True)


def copy_file(source: Path, target: Path):
    target.parent.mkdir(parents=True, exist_ok=True)
    shutil.copy2(source, target)


def vendor():
    for package in PACKAGES:
        if not (MODULES / package).is_dir():
            raise SystemExit(f"{MODULES / package} is missing: run `npm ci --prefix assets` (make vendor)")
        if installed_version(package) != pinned_version(package):
            raise SystemExit(f"{package} {installed_version(package)} is installed, the lock pins "
                             f"{pinned_version(package)}: run `npm ci --prefix assets`")
    if VENDOR.exists():
        shutil.rmtree(VENDOR)
    mathjax = MODULES / "mathjax" / "es5"
    for name in MATHJAX_FILES:
        copy_file(mathjax / name, VENDOR / "mathjax" / name)
    for name in MATHJAX_DIRS:
        copy_tree(mathjax / name, VENDOR / "mathjax" / name)
    copy_file(MODULES / "requirejs" / "require.js", VENDOR / "requirejs" / "require.js")
    manager = MODULES / "@jupyter-widgets" / "html-manager" / "dist"
    copy_file(manager / "embed-amd.js", VENDOR / "html-manager" / "embed-amd.js")
    for font in manager.iterdir():
        if font.suffix in FONT_SUFFIXES:
            copy_file(font, VENDOR / "html-manager" / font.name)
    mathjs = MODULES / "mathjs"
    copy_file(mathjs / "lib" / "browser" / "math.js", VENDOR / "mathjs" / "math.js")
    copy_file(mathjs / "LICENSE", VENDOR / "mathjs" / "LICENSE")
    versions = {p: installed_version(p) for p in PACKAGES}
    (VENDOR / "VERSIONS.json").write_text(json.dumps(versions, indent=2) + "\n")
    size = sum(f.stat().st_size for f in VENDOR.rglob("*") if f.is_file())
    print(f"vendored {', '.join(f'{p}@{v}' for p, v in versions.items())} into "
          f"{VENDOR.relative_to(ROOT)} ({size / 1e6:.1f} MB)")


def check() -> int:
    needed = [VENDOR / "mathjax" / "tex-mml-chtml.js", VENDOR / "requirejs" / "require.js",
              VENDOR / "html-manager" / "embed-amd.js", VENDOR / "mathjs" / "math.js"]
    missing = [str(p.relative_to(ROOT)) for p in needed if not p.is_file()]
    if missing:
        print("missing: " + ", ".join(missing) + " (run `make vendor`)")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(check() if "--check" in sys.argv[1:] else vendor())
