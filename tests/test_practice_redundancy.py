"""Family ex2 (redundancy resolution of a planar arm): 50 seeds, determinism, and June 2024 as an instance.

The June 2024 numbers come from ``helpers.exams.june2024.ex2`` (the exam's own module), never from
the printed solution; the no-feedback command is checked through the relation qd - qd_H =
-k e_r J_r / |J_r|^2 on the exam module's J_r and e_r.
"""
import io
import json
import subprocess
import sys

import numpy as np
import pytest
from matplotlib.figure import Figure

from helpers.exams.june2024 import ex2
from helpers.practice.families.redundancy import FAMILY, Params, june2024_params
from practice_variants import generate_timed
from helpers.practice.variant import generate, run

SEEDS = range(50)


@pytest.fixture(scope="module")
def variants():
    return generate_timed("ex2", SEEDS)


def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert v.verified, (seed, [c for c in v.checks if not c.passed])
        assert {c.name for c in v.checks} >= {"closed loop: e(t) = e(0) exp(-k t)", "task Jacobian vs central differences"}
        for a in v.answers:
            assert np.all(np.isfinite(np.atleast_1d(a.value)))
        json.loads(v.dumps())                          # JSON-able


def test_variants_are_distinct_and_cover_both_tasks_and_every_size(variants):
    distinct = {json.dumps(v.data, sort_keys=True) for v in variants.values()}
    assert len(distinct) >= 40
    assert {v.data["task"] for v in variants.values()} == {"pointing", "position"}
    assert {v.data["n"] for v in variants.values()} == {3, 4, 5}


def test_the_closed_loop_error_follows_the_exponential_within_its_bound(variants):
    for v in variants.values():
        (check,) = [c for c in v.checks if c.name.startswith("closed loop")]
        assert check.error <= check.bound <= 1e-5


def test_data_are_statement_data_in_si_units(variants):
    for v in variants.values():
        d = v.data
        n = d["n"]
        assert len(d["link_lengths"]) == len(d["q"]) == len(d["q_min"]) == len(d["q_max"]) == n
        assert all(lo <= q <= hi for lo, q, hi in zip(d["q_min"], d["q"], d["q_max"]))
        assert d["k"] > 0 and d["beta"] > 0 and len(d["p_t"]) == len(d["pd_t"]) == 2


def test_same_seed_same_bytes_even_in_a_fresh_process(variants):
    for seed in (0, 7, 31):
        assert generate("ex2", seed).dumps() == variants[seed].dumps()
    code = "from helpers.practice.variant import generate; import sys; sys.stdout.write(generate('ex2', 7).dumps())"
    fresh = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert fresh == variants[7].dumps()


def test_statement_gives_the_data_and_not_the_results(variants):
    for v in list(variants.values())[:10]:
        qd = dict((a.name, a.value) for a in v.answers)["qd"]
        shown = f"{qd[0]:.4f}"
        assert "m/s" in v.statement and "\\beta" in v.statement
        assert shown in v.solution and shown not in v.statement


def test_figure_draws_the_arm_and_its_target(variants):
    for v in (variants[0], next(x for x in variants.values() if x.data["task"] == "pointing")):
        fig = Figure()
        v.draw_figure(fig)
        (ax,) = fig.axes
        assert len(ax.lines) >= 4
        buffer = io.StringIO()
        fig.savefig(buffer, format="svg")
        assert "<svg" in buffer.getvalue()


def test_june_2024_instance_gives_the_exam_modules_numbers():
    v = run(FAMILY, 2024, params=june2024_params())
    answers = {a.name: np.array(a.value) for a in v.answers}
    task = ex2.exam_task()
    case = ex2.second_case(task)                          # the exam's second case, unwrapped e_r as printed
    assert np.allclose(answers["qd"], case.qd, atol=1e-11)
    assert np.allclose(answers["J"], case.J_r, atol=1e-11)
    assert answers["e_r"] == pytest.approx(case.e_r, abs=1e-11)
    assert np.allclose(answers["p"], task.arm.p(ex2.Q0), atol=1e-11)
    assert np.allclose(answers["grad_H"], ex2.EXAM_RANGES.grad_H(ex2.Q0), atol=1e-11)
    # Without feedback: (10) - (9) = J_r^# (-k e_r), from the exam module's J_r and e_r.
    expected = answers["qd"] + ex2.K * case.e_r * case.J_r / (case.J_r @ case.J_r)
    assert np.allclose(answers["qd_H"], expected, atol=1e-11)
    assert v.data["error_wrapped"] is False and v.verified


def _params(**changes):
    base = dict(n=4, lengths=(1.0,) * 4, q_min=(-3.0,) * 4, q_max=(3.0,) * 4, q=(0.0, 0.0, 0.0, np.pi / 2),
                task="pointing", p_t=(0.0, 2.5), pd_t=(-1.0, -1.0), k=1.0, beta=2.0)
    base.update(changes)
    return Params(**base)


def test_degenerate_draws_are_rejected_with_a_reason():
    # Links 1-3 along x_0, link 4 vertical, target at joint 4: J_r = 0 (the notebook's singular case).
    assert "singular" in FAMILY.reject(_params(p_t=(3.0, 0.0), pd_t=(0.0, -0.5)))
    assert "end effector" in FAMILY.reject(_params(p_t=(3.0, 1.1)))
    assert "outside" in FAMILY.reject(_params(q=(0.0, 0.0, 0.0, 3.5)))
    stretched = _params(task="position", q=(0.0, 0.0, 0.0, 0.0), p_t=(3.5, 0.3), pd_t=(0.0, 0.0))
    assert FAMILY.reject(stretched) is not None
    with pytest.raises(ValueError, match="params"):
        run(FAMILY, 0, params=_params(p_t=(3.0, 0.0), pd_t=(0.0, -0.5)))
