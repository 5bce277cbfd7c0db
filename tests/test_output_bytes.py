"""Every output an instructor gets keeps its bytes across a change of the code's layout (issue 26).

The class set of exam seed 2025 with all fifteen families (each exam's pages, answers.json, figures and
the key), one variant written alone, and the Moodle bank of the same seed: their SHA-256 digests were
stored in ``tests/data/output_digests.json`` by running this file with ``R2_WRITE_DIGESTS=1`` *before*
the package was rearranged, and the commands must still write exactly those bytes. A change meant to
alter an output (a new tolerance, a new wording) rewrites the file in the same commit and says why.
The copied MathJax is left out (it is vendored, not generated).
"""
from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DIGESTS = Path(__file__).with_name("data") / "output_digests.json"
FAMILIES = "ex1,ex2,ex3,ex4,ex5,ex6,ex7,ex8,ex9,ex10,ex11,ex12,ex13,ex14,ex15"
COMMANDS = {
    "exams": ["exams", "--seeds", "2025", "--families", FAMILIES, "--no-pdf", "--jobs", "1", "--out", "{out}"],
    "variant": ["variant", "ex5", "--seed", "7", "--out", "{out}"],
    "moodle": ["moodle", "--seeds", "2025", "--families", FAMILIES, "--jobs", "1", "--out", "{out}/bank.xml"],
}


def digests(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file() and "vendor" not in p.relative_to(folder).parts}


def run(name: str, out: Path) -> dict[str, str]:
    out.mkdir(parents=True, exist_ok=True)
    args = [a.replace("{out}", str(out)) for a in COMMANDS[name]]
    result = subprocess.run([sys.executable, "-m", "helpers.practice", *args], capture_output=True, text=True,
                            cwd=ROOT, env={**os.environ}, timeout=600)
    assert result.returncode == 0, result.stderr
    return digests(out)


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    base = tmp_path_factory.mktemp("outputs")
    with ThreadPoolExecutor(max_workers=2) as pool:
        found = dict(zip(COMMANDS, pool.map(lambda n: run(n, base / n), COMMANDS)))
    if os.environ.get("R2_WRITE_DIGESTS"):
        DIGESTS.write_text(json.dumps(found, indent=1, sort_keys=True) + "\n")
    return found


@pytest.mark.parametrize("name", list(COMMANDS))
def test_the_outputs_keep_their_bytes(outputs, name):
    stored = json.loads(DIGESTS.read_text())[name]
    assert outputs[name].keys() == stored.keys()
    changed = sorted(f for f in stored if outputs[name][f] != stored[f])
    assert changed == [], f"{name}: these files changed bytes: {changed}"
