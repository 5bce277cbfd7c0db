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
from helpers.exercises.redundancy import Params, june2024_params
from practice_variants import cannot_be_told_apart, generate_timed
from helpers.exercises import generate
from helpers.exercises.variant import run
from helpers.exercises import family
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

FAMILY = family("ex2")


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
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex2', 7).dumps())"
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


# ---------------------------------------------------------------------------------------------------
# Typical mistakes, against a numpy re-computation from the statement data (no library call)
# ---------------------------------------------------------------------------------------------------
def _reference(d: dict) -> dict:
    """Positions, J (central differences), J_alpha_d, grad H and a command builder, from the data alone."""
    q, lengths = np.array(d["q"]), np.array(d["link_lengths"])
    p_t, pd_t, k, beta = np.array(d["p_t"]), np.array(d["pd_t"]), d["k"], d["beta"]
    n = q.size

    def tip(q):
        angles = np.cumsum(q)
        return np.array([lengths @ np.cos(angles), lengths @ np.sin(angles)])

    p = tip(q)
    h = 1e-6
    J_p = np.stack([(tip(q + h * np.eye(n)[i]) - tip(q - h * np.eye(n)[i])) / (2 * h) for i in range(n)], axis=1)
    q_min, q_max = np.array(d["q_min"]), np.array(d["q_max"])
    grad_H = (q - (q_min + q_max) / 2) / (q_max - q_min) ** 2 / n
    delta = p_t - p
    J_ad = np.array([delta[1], -delta[0]]) / (delta @ delta)
    if d["task"] == "pointing":
        J = (J_ad @ J_p - np.ones(n)).reshape(1, -1)
        raw = np.arctan2(delta[1], delta[0]) - q.sum()
        e = np.array([(raw + np.pi) % (2 * np.pi) - np.pi if d["error_wrapped"] else raw])
        feedforward, gain = np.array([J_ad @ pd_t]), -k       # J_r qd = J_ad pd_t - k e_r
    else:
        J, e, feedforward, gain = J_p, delta, pd_t, k         # J_p qd = pd_t + k e
    J_pinv = np.linalg.pinv(J)
    null = (np.eye(n) - J_pinv @ J) @ (beta * grad_H)

    def command(ff, e_used, beta_used=beta):
        return J_pinv @ (ff + gain * e_used) - (np.eye(n) - J_pinv @ J) @ (beta_used * grad_H)

    return dict(J_p=J_p, J_ad=J_ad, J=J, e=e, raw=raw if d["task"] == "pointing" else None, ff=feedforward,
                command=command, null=null)


def test_declared_mistakes_are_stored_or_coincide_and_have_the_wrong_formulas_value(variants):
    counts: dict[str, int] = {}
    for seed, v in variants.items():
        d, ref = v.data, _reference(v.data)
        pointing = d["task"] == "pointing"
        by = {a.name: a for a in v.answers}
        e_name = "e_r" if pointing else "e"
        expected = {
            ("qd", "qd_H"): ref["command"](ref["ff"], 0 * ref["e"]),
            ("qd", "sign_feedforward"): ref["command"](-ref["ff"], ref["e"]),
            ("qd", "sign_e_feedback"): ref["command"](ref["ff"], -ref["e"]),
            ("qd_H", "qd_with_feedback"): ref["command"](ref["ff"], ref["e"]),
            ("qd_H", "no_null_space"): ref["command"](ref["ff"], 0 * ref["e"], 0.0),
            (e_name, "sign_e"): -ref["e"],
        }
        if pointing:
            expected[("J", "J_alpha_missing")] = ref["J_ad"] @ ref["J_p"]
            if d["error_wrapped"]:
                expected[("e_r", "unwrapped")] = np.array([ref["raw"]])
        else:
            expected[("J", "J_transposed")] = ref["J_p"].T
        for (answer, name), wrong in expected.items():
            a = by[answer]
            right = np.atleast_1d(a.value)
            wrong = np.asarray(wrong, dtype=float).reshape(-1)
            stored = {m.name: m for m in a.mistakes}
            if name in stored:
                counts[name] = counts.get(name, 0) + 1
                value = np.atleast_1d(stored[name].value)
                assert np.allclose(value, wrong, rtol=0, atol=1e-5), (seed, answer, name, value, wrong)
                assert stored[name].message
            else:  # dropped only when it cannot be told from the right answer
                assert cannot_be_told_apart(wrong, right, a.rtol, a.atol), (seed, answer, name)
        assert set(m.name for a in v.answers for m in a.mistakes) <= {n for _, n in expected}
    # every model is shown in many variants: none is dropped everywhere
    assert {"qd_H", "sign_feedforward", "sign_e_feedback", "qd_with_feedback", "no_null_space", "sign_e",
            "J_alpha_missing", "J_transposed", "unwrapped"} <= set(counts), counts
    assert min(counts[k] for k in ("qd_H", "sign_feedforward", "sign_e_feedback", "sign_e")) >= 40, counts


def test_the_position_jacobian_is_a_matrix_answer(variants):
    for v in variants.values():
        J = next(a for a in v.answers if a.name == "J")
        assert J.shape == (() if v.data["task"] == "pointing" else (2, v.data["n"]))


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
