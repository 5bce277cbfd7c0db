"""Family ex7 (task priority): 50 verified variants, determinism, rejections, mistakes, a wrong answer."""
import collections
import dataclasses
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from helpers.grading import check
from helpers.exercises import task_priority as F
from helpers.exercises.variant import Family, UnverifiedVariant, run
from helpers.ui.drawing import planar_joint_positions
from practice_variants import generate_timed
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

SEEDS = range(50)
NAMES = {"J1", "J2", "xd1", "xd2", "qd", "r2", "r2_norm", "rank_J2P1", "singular"}


@pytest.fixture(scope="module")
def variants():
    return generate_timed("ex7", SEEDS)


def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert (v.family, v.seed) == ("ex7", seed)
        assert v.verified and len(v.checks) == 5
        assert {a.name for a in v.answers} == NAMES
        assert sum(len(a.mistakes) for a in v.answers) >= 3
        assert v.data["figure_alt"].startswith(f"The {v.data['n']}R planar arm at q = (")
        json.loads(v.dumps())


def test_the_draws_cover_the_family(variants):
    datas = [v.data for v in variants.values()]
    assert len({json.dumps(d, sort_keys=True) for d in datas}) >= 40
    assert {d["n"] for d in datas} == {3, 4, 5}
    assert {d["secondary"] for d in datas} == {"point", "orientation"}
    flags = collections.Counter(next(a.value for a in v.answers if a.name == "singular") for v in variants.values())
    assert flags[1.0] >= 5 and flags[0.0] >= 20
    residuals = [next(a.value for a in v.answers if a.name == "r2_norm") for v in variants.values()]
    assert sum(r > 0 for r in residuals) >= 5 and sum(r == 0 for r in residuals) >= 5
    assert len({v.title for v in variants.values()}) >= 5


def _resolve_from_data(data):
    """Re-solve a variant from its data alone, with numpy geometry and scipy minimization (no library)."""
    q, lengths, k = np.array(data["q"]), np.array(data["link_lengths"]), data["k"]
    frame = data["secondary_frame"]

    def x(q):
        pts = planar_joint_positions(q, lengths)
        return pts[-1], (pts[frame] if frame else np.array([np.sum(q)]))

    def jac(i, h=1e-6):
        return np.stack([(x(q + h * e)[i] - x(q - h * e)[i]) / (2 * h) for e in np.eye(q.size)], axis=1)

    p, x2 = x(q)
    J1, J2 = jac(0), jac(1)
    xd1 = np.array(data["pd_d"]) + k * (np.array(data["p_d"]) - p)
    xd2 = k * (np.array(data["x2_d"]) - x2)
    # minimize |xd2 - J2 qd|^2 subject to J1 qd = xd1: the KKT system (J2^T J2  J1^T; J1  0)(qd; mu) = (J2^T xd2; xd1)
    n = q.size
    kkt = np.block([[J2.T @ J2, J1.T], [J1, np.zeros((2, 2))]])
    qd = np.linalg.lstsq(kkt, np.concatenate([J2.T @ xd2, xd1]), rcond=1e-10)[0][:n]
    return J1, J2, xd1, xd2, float(np.linalg.norm(xd2 - J2 @ qd))


def test_answers_re_solved_from_the_data_alone(variants):
    for v in variants.values():
        answers = {a.name: a for a in v.answers}
        J1, J2, xd1, xd2, residual = _resolve_from_data(v.data)
        assert np.allclose(np.reshape(answers["J1"].value, J1.shape), J1, atol=1e-6)
        assert np.allclose(np.reshape(answers["J2"].value, J2.shape), J2, atol=1e-6)
        assert np.allclose(answers["xd1"].value, xd1, atol=1e-6)
        assert np.allclose(np.ravel(answers["xd2"].value), xd2, atol=1e-6)
        assert answers["r2_norm"].value == pytest.approx(residual, abs=1e-6)
        qd = np.array(answers["qd"].value)
        assert np.allclose(J1 @ qd, xd1, atol=1e-6)


def test_same_seed_gives_identical_bytes_in_this_and_another_process(variants):
    first = variants[4].dumps()
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex7', 4).dumps())"
    env = dict(os.environ, PYTHONHASHSEED="777")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    assert out == first


def test_rejected_draws_are_counted_and_explained():
    reasons = collections.Counter()
    rng = np.random.default_rng(12345)
    accepted = 0
    for _ in range(60):
        params = F.draw(rng)
        reason = F.reject(params)
        if reason is None:
            accepted += 1
        else:
            reasons[reason.split(":")[0].split(" (")[0]] += 1
    assert accepted >= 10
    print("\nex7 rejections in 60 draws:", dict(reasons))
    known = ("near a singularity of the primary task", "near a singularity of the secondary task",
             "near an algorithmic singularity without being on one", "the primary error is", "a joint velocity of",
             "the closed loop", "the reference leaves")
    assert all(any(r.startswith(k) for k in known) for r in reasons), reasons


def test_a_wrong_answer_fails_its_check_and_a_mistake_is_named(variants):
    v = variants[0]
    answers = {a.name: a for a in v.answers}
    qd = answers["qd"]
    right = ", ".join(repr(x) for x in qd.value)
    assert check.check(qd, right).correct
    wrong = ", ".join(repr(x + 0.1) for x in qd.value)
    assert not check.check(qd, wrong).correct
    J1 = answers["J1"]
    transposed = np.reshape(J1.value, J1.shape).T.reshape(-1)
    mistake = next(m for m in J1.mistakes if m.name == "J1_transposed")
    assert np.allclose(mistake.value, transposed)
    assert not check.check(J1, ", ".join(repr(x) for x in transposed)).correct


def test_a_wrong_solution_fails_verification(variants):
    params = None
    rng = np.random.default_rng(7)
    while params is None or F.reject(params) is not None:
        params = F.draw(rng)
    sol = F.solve(params)
    wrong = dataclasses.replace(sol, result=dataclasses.replace(sol.result, qd=sol.result.qd + 1e-3))
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert "primary task realized exactly: J1 qd = xd1" in failed
    bad = dataclasses.replace(Family.of(F), solve=lambda p: wrong)
    with pytest.raises(UnverifiedVariant):
        run(bad, 7, params=params)


def test_mistakes_are_the_neighbouring_formulas(variants):
    seen = collections.Counter()
    for v in variants.values():
        for a in v.answers:
            for m in a.mistakes:
                seen[m.name] += 1
                assert m.message and m.value is not None
    for name in ("J1_transposed", "qd_stacked", "qd_unprojected", "qd_uncorrected", "xd1_sign_e", "r2_sign"):
        assert seen[name] >= 10, (name, seen)


def test_params_are_checked_and_the_figure_draws(variants):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    good = next(iter(variants.values()))
    params = F.Params(good.data["n"], tuple(good.data["link_lengths"]), tuple(good.data["q"]), good.data["secondary"],
                      good.data["secondary_frame"], tuple(good.data["p_d"]), tuple(good.data["pd_d"]),
                      tuple(good.data["x2_d"]), good.data["k"])
    assert run(Family.of(F), good.seed, params=params).dumps() == good.dumps()
    with pytest.raises(ValueError, match="k > 0"):
        run(Family.of(F), 0, params=dataclasses.replace(params, k=0.0))
    with pytest.raises(ValueError, match="secondary"):
        run(Family.of(F), 0, params=dataclasses.replace(params, secondary="force"))
    for secondary in ("point", "orientation"):
        v = next(v for v in variants.values() if v.data["secondary"] == secondary)
        fig = plt.figure()
        v.draw_figure(fig)
        assert len(fig.axes[0].lines) >= 4
        plt.close(fig)


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
