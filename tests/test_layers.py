"""The layer rule of src/helpers: robots <- control | estimation <- ui | grading <- exams <- statements <- exercises
<- publish <- panels <- practice,
no UI toolkit below ui, and grading above the robot library only.

The contract is ``.importlinter`` at the root (run by ``make test-layers``). These tests run it on the
real package, and on a copy with one upward import added, to show that the contract can fail.
"""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LINT = Path(sys.executable).with_name("lint-imports")


def lint(src: Path) -> subprocess.CompletedProcess:
    env = {"PYTHONPATH": str(src), "PATH": str(LINT.parent)}
    return subprocess.run([str(LINT), "--no-cache", "--config", str(ROOT / ".importlinter")],
                          cwd=ROOT, env=env, capture_output=True, text=True)


def test_the_package_keeps_its_layers():
    result = lint(ROOT / "src")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "3 kept, 0 broken" in result.stdout


@pytest.mark.parametrize("module, line", [
    ("robots/dh.py", "from helpers.control import pointing  # upward"),
    ("control/residual.py", "import matplotlib  # a UI toolkit below ui"),
    ("robots/lagrange.py", "from helpers.exams.june2024 import ex1  # an exam in the library"),
    ("grading/answer.py", "from helpers.exercises import family  # the answer model on the families"),
    ("grading/check.py", "from helpers.control import pointing  # grading above the robot library"),
    ("exercises/dynamics.py", "from helpers.publish import exam  # a family on what publishes it"),
    ("publish/exam.py", "from helpers.panels import ex5_newton_euler  # publishing on a notebook's panel"),
    ("exams/june2024/ex1.py", "from helpers.exercises import dynamics  # the exam's data on a family"),
    ("statements/calibration.py", "from helpers.exercises import calibration  # the words on the family they word"),
    ("statements/wording.py", "from helpers.publish import pages  # the words on what publishes them"),
])
def test_an_upward_import_breaks_the_contract(tmp_path, module, line):
    shutil.copytree(ROOT / "src" / "helpers", tmp_path / "helpers", ignore=shutil.ignore_patterns("__pycache__"))
    target = tmp_path / "helpers" / module
    target.write_text(target.read_text() + "\n" + line + "\n")
    result = lint(tmp_path)
    assert result.returncode != 0
    assert "BROKEN" in result.stdout
