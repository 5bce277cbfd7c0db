"""Family ex13 (identification of the dynamic coefficients): 50 verified variants, determinism, rejections,
the answers re-solved from the data alone with a regressor typed in here, every typical mistake recomputed
from its message's formula, and wrong answers and wrong solutions that fail."""
import dataclasses
import json
import math
import os
import re
import subprocess
import sys
from collections import Counter

import numpy as np
import pytest
import sympy as sp

from helpers.exercises import identification as F
from helpers.exercises.variant import Family, UnverifiedVariant, run
from helpers.grading.check import check
from practice_variants import generate_timed
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

SEEDS = range(50)
ANSWERS = {"size", "rank_A", "a_hat", "kappa", "tau_star", "rank_B", "a_hat_B"}
CHECKS = 9
EPS = np.finfo(float).eps


@pytest.fixture(scope="module")
def variants():
    return generate_timed("ex13", SEEDS)


def by_hand_Y(kind, friction, q, qd, qdd):
    """The regressors of the textbook pendulum and 2R, typed in (not the library's)."""
    if kind == "pendulum":
        return np.array([[qdd[0], math.cos(q[0])] + ([qd[0]] if friction else [])])
    c1, c2, s2, c12 = math.cos(q[0]), math.cos(q[1]), math.sin(q[1]), math.cos(q[0] + q[1])
    r1 = [qdd[0], c2 * (2 * qdd[0] + qdd[1]) - s2 * (2 * qd[0] * qd[1] + qd[1] ** 2), qdd[1]]
    r2 = [0.0, c2 * qdd[0] + s2 * qd[0] ** 2, qdd[0] + qdd[1]]
    if kind == "2R_vertical":
        r1 += [c1, c12]
        r2 += [0.0, c12]
    if friction:
        r1 += [qd[0], 0.0]
        r2 += [0.0, qd[1]]
    return np.array([r1, r2])


def stacked(d, samples):
    S = d[samples]
    Y = np.vstack([by_hand_Y(d["robot"], d["friction"], q, qd, qdd) for q, qd, qdd in zip(S["q"], S["qd"], S["qdd"])])
    return Y, np.ravel(S["tau"])


def rank(Y):
    s = np.linalg.svd(Y, compute_uv=False)
    return int(np.sum(s > max(Y.shape) * EPS * max(s[0], 1.0)))


def gravity_columns(d):
    return {"pendulum": [1], "2R_horizontal": [], "2R_vertical": [3, 4]}[d["robot"]]


def friction_columns(d, p):
    return list(range(p - d["joints"], p)) if d["friction"] else []


def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert (v.family, v.seed) == ("ex13", seed) and v.verified and len(v.checks) == CHECKS
        assert {a.name for a in v.answers} == ANSWERS
        json.loads(v.dumps())
        truth = next(c for c in v.checks if c.name == "estimate vs the true coefficients")
        assert truth.error <= truth.bound
        if v.data["noise_sigma"] == 0:
            assert truth.bound < 0.02  # noise-free: only the printed rounding separates â from a


def test_the_draws_cover_the_family(variants):
    datas = [v.data for v in variants.values()]
    assert len({json.dumps(d, sort_keys=True) for d in datas}) >= 40
    assert {d["robot"] for d in datas} == {"pendulum", "2R_horizontal", "2R_vertical"}
    assert {d["friction"] for d in datas} == {True, False}
    assert {d["noise_sigma"] > 0 for d in datas} == {True, False}
    assert set(F.FAILURES) == {d["failure"] for d in datas}
    assert len({v.title for v in variants.values()}) >= 20


def test_answers_from_the_data_alone(variants):
    """Re-solve every number asked from the stored samples with the regressor typed in here and numpy."""
    for v in variants.values():
        d, ans = v.data, {a.name: a for a in v.answers}
        Y, tau = stacked(d, "samples_A")
        p = Y.shape[1]
        assert ans["size"].value == Y.shape and len(d["regressor"]["coefficients"]) == p
        assert ans["rank_A"].value == rank(Y) == np.linalg.matrix_rank(Y) == p
        a_hat = np.linalg.lstsq(Y, tau, rcond=None)[0]
        assert np.allclose(ans["a_hat"].value, a_hat, rtol=1e-9, atol=1e-9)
        assert ans["kappa"].value == pytest.approx(np.linalg.cond(Y), rel=1e-9)
        x = d["prediction_state"]
        assert np.allclose(ans["tau_star"].value, by_hand_Y(d["robot"], d["friction"], x["q"], x["qd"], x["qdd"]) @ a_hat,
                           rtol=1e-9, atol=1e-9)
        Y_B, tau_B = stacked(d, "samples_B")
        assert ans["rank_B"].value == rank(Y_B) < p
        assert np.allclose(ans["a_hat_B"].value, np.linalg.pinv(Y_B) @ tau_B, rtol=1e-8, atol=1e-9)
        # noise-free: the estimate is the generating coefficients up to the printed rounding
        if d["noise_sigma"] == 0:
            a = np.array(d["generated_from"]["a_true"])
            assert np.linalg.norm(a_hat - a) <= F.data_bound(Y.shape[0], 0.0, np.linalg.svd(Y, compute_uv=False)[-1])


def test_the_printed_regressor_is_the_textbook_one(variants):
    """data["regressor"]["Y"] (plain text, from Y_display) evaluated at a state equals the regressor typed in here."""
    q1, q2, qd1, qd2, qdd1, qdd2 = sp.symbols("q1 q2 qd1 qd2 qdd1 qdd2")
    rng = np.random.default_rng(0)
    seen = set()
    for v in variants.values():
        d = v.data
        key = (d["robot"], d["friction"])
        if key in seen:
            continue
        seen.add(key)
        n = d["joints"]
        q, qd, qdd = rng.uniform(-3, 3, n), rng.normal(size=n), rng.normal(size=n)
        values = dict(zip((q1, q2)[:n], q)) | dict(zip((qd1, qd2)[:n], qd)) | dict(zip((qdd1, qdd2)[:n], qdd))
        printed = np.array([[float(sp.sympify(e.replace("^", "**")).subs(values)) for e in row]
                            for row in d["regressor"]["Y"]])
        assert np.allclose(printed, by_hand_Y(d["robot"], d["friction"], q, qd, qdd), atol=1e-12), key
    assert len(seen) == 6


def recomputed(d, name, mistake, Y, tau, a_hat, Y_star):
    """A mistake's value from the formula its message states, with numpy only."""
    p = Y.shape[1]
    msg = mistake.message
    if mistake.name == "columns_swapped":
        i, j = (int(x) - 1 for x in re.search(r"columns of a(\d) and a(\d)", msg).groups())
        P = np.eye(p)
        P[:, [i, j]] = P[:, [j, i]]
        return np.linalg.pinv(Y @ P) @ tau
    if mistake.name == "transpose":
        assert "Ȳᵀ τ̄" in msg
        return Y.T @ tau
    if mistake.name == "first_rows":
        assert "first p rows" in msg
        return np.linalg.lstsq(Y[:p], tau[:p], rcond=None)[0]
    if mistake.name in ("no_gravity", "no_friction"):
        cols = gravity_columns(d) if mistake.name == "no_gravity" else friction_columns(d, p)
        keep = [k for k in range(p) if k not in cols]
        if name == "tau_star":
            return Y_star[:, keep] @ np.asarray(a_hat)[keep]
        out = np.zeros(p)
        out[keep] = np.linalg.pinv(Y[:, keep]) @ tau
        return out
    if mistake.name == "normal_matrix":
        assert "κ(Ȳ)²" in msg
        return np.linalg.cond(Y.T @ Y)
    if mistake.name == "rank_as_count":
        return p
    raise AssertionError(f"unknown mistake {mistake.name}")


def test_every_mistake_is_its_message_s_formula_and_is_named_by_the_checker(variants):
    names = Counter()
    for v in variants.values():
        d, ans = v.data, {a.name: a for a in v.answers}
        Y, tau = stacked(d, "samples_A")
        Y_B, tau_B = stacked(d, "samples_B")
        x = d["prediction_state"]
        Y_star = by_hand_Y(d["robot"], d["friction"], x["q"], x["qd"], x["qdd"])
        assert sum(len(a.mistakes) for a in v.answers) >= 3
        for a in v.answers:
            assert check(a, ", ".join(f"{x:.8g}" for x in np.ravel(a.value))).correct
            Ya, ta = (Y_B, tau_B) if a.name in ("rank_B", "a_hat_B") else (Y, tau)
            for m in a.mistakes:
                names[(a.name, m.name)] += 1
                expected = recomputed(d, a.name, m, Ya, ta, ans["a_hat"].value, Y_star)
                assert np.allclose(m.value, expected, rtol=1e-7, atol=1e-8), (v.seed, a.name, m.name)
                typed = ", ".join(f"{x:.10e}" for x in np.ravel(m.value))
                assert not check(a, typed).correct, (v.seed, a.name, m.name)
    for expected in (("a_hat", "transpose"), ("a_hat", "columns_swapped"), ("kappa", "normal_matrix"),
                     ("rank_B", "rank_as_count"), ("a_hat_B", "transpose")):
        assert names[expected] >= 40, expected
    for expected in (("a_hat", "first_rows"), ("a_hat", "no_gravity"), ("a_hat", "no_friction"),
                     ("tau_star", "no_gravity"), ("tau_star", "no_friction")):
        assert names[expected] >= 5, expected
    assert names[("rank_A", "rank_as_count")] == 0  # A has full rank: the count is right there


def test_a_wrong_answer_fails_its_check(variants):
    v = variants[3]
    ans = {a.name: a for a in v.answers}
    wrong = np.array(ans["a_hat"].value)
    wrong[0] *= 1.01
    assert not check(ans["a_hat"], ", ".join(f"{x:.6g}" for x in wrong)).correct
    assert not check(ans["kappa"], f"{ans['kappa'].value * 1.01:.6g}").correct
    assert not check(ans["rank_B"], f"{ans['rank_B'].value + 1:g}").correct


def test_same_seed_gives_identical_bytes_in_this_and_another_process(variants):
    first = variants[4].dumps()
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex13', 4).dumps())"
    env = dict(os.environ, PYTHONHASHSEED="777")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    assert out == first


def test_rejected_draws_are_counted_and_explained():
    """Over the 50 seeds' draw sequences every rejection has one of the documented reasons (3 when this was
    written: twice a noise that drowns a coefficient, once samples of A that excite poorly); the counts are printed."""
    kinds = {"poor excitation": "excite poorly", "noise": "the noise drowns", "ambiguous rank": "ambiguous",
             "samples": "lost to the samples", "full rank B": "excites every coefficient"}
    counts = Counter()
    for seed in SEEDS:
        rng = np.random.default_rng(seed)
        while (reason := F.reject(F.draw(rng))) is not None:
            kind = [k for k, text in kinds.items() if text in reason]
            assert len(kind) == 1, reason
            counts[kind[0]] += 1
    print("\nex13 rejections over 50 seeds:", dict(counts))
    assert 0 < sum(counts.values()) < 50


def accepted_draw(seed: int):
    """The first draw of ``seed``'s sequence that the family accepts (as ``run`` takes it)."""
    rng = np.random.default_rng(seed)
    for _ in range(200):
        params = F.draw(rng)
        if F.reject(params) is None:
            return params
    raise AssertionError(f"no accepted draw for seed {seed}")


def test_degenerate_draws_are_rejected_with_a_reason():
    base = accepted_draw(0)
    assert "excites every coefficient" in F.reject(dataclasses.replace(base, B=base.A, trajectory_B=base.trajectory_A))
    one = F.Samples(base.A.t[:1] * len(base.A.t), base.A.q[:1] * len(base.A.t), base.A.qd[:1] * len(base.A.t),
                    base.A.qdd[:1] * len(base.A.t), base.A.tau[:1] * len(base.A.t))
    assert "excite poorly" in F.reject(dataclasses.replace(base, A=one))
    short = F.Samples(*(getattr(base.B, f)[:1] for f in ("t", "q", "qd", "qdd", "tau")))
    assert "lost to the samples" in F.reject(dataclasses.replace(base, B=short))
    with pytest.raises(ValueError, match="params"):
        run(Family.of(F), 0, params=dataclasses.replace(base, A=one))


def test_a_wrong_solution_fails_its_checks():
    params = accepted_draw(0)
    sol = F.solve(params)
    i, j = F.swap_pair(params.kind)
    perm = list(range(sol.a_hat.size))
    perm[i], perm[j] = j, i
    wrong = dataclasses.replace(sol, a_hat=sol.a_hat[perm], tau_star=sol.tau_star + 0.5)
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert {"estimates vs numpy lstsq and pinv", "estimate vs the true coefficients", "prediction at x* vs Pinocchio"} <= failed
    # the rank of B taken as p: the SVD disagrees
    full = dataclasses.replace(sol, info_B=dataclasses.replace(sol.info_B, rank=params.reg.p))
    failed = {c.name for c in F.verify(params, full) if not c.passed}
    assert {"ranks vs SVD", "null directions of B"} <= failed
    bad = dataclasses.replace(Family.of(F), solve=lambda p: wrong)
    with pytest.raises(UnverifiedVariant):
        run(bad, 0, params=params)


def test_statement_gives_the_data_and_what_makes_the_answers_unique(variants):
    for v in list(variants.values())[:12]:
        text, d = v.statement, v.data
        for phrase in ("4 significant digits", "from the printed numbers", "minimum norm", r"\sigma_{\max}/\sigma_{\min}",
                       "rows by sample, then joint", "matrix_rank", r"(a_1, \dots, a_"):
            assert phrase in text, phrase
        assert ("-\\boldsymbol y_0" in text) == (d["gravity"] == "-y0")
        assert "from $\\boldsymbol x_0$" in text or "from the horizontal axis $\\boldsymbol x_0$" in text
        assert ("noise-free" in text) == (d["noise_sigma"] == 0)
        ans = {a.name: a for a in v.answers}
        assert f"{ans['kappa'].value:.4g}" not in text and f"{ans['a_hat'].value[0]:.4f}" not in text


def _numbers(obj):
    if isinstance(obj, bool) or obj is None:
        return
    if isinstance(obj, (int, float)):
        yield float(obj)
    elif isinstance(obj, dict):
        for x in obj.values():
            yield from _numbers(x)
    elif isinstance(obj, (list, tuple)):
        for x in obj:
            yield from _numbers(x)


def test_the_data_hold_every_number_of_the_statement(variants):
    for v in list(variants.values())[:20]:
        allowed = set()
        for x in _numbers(v.data):
            allowed |= {f"{abs(x):g}", f"{abs(x):.4f}"}
        for token in re.findall(r"\d+(?:\.\d+)?", v.statement):
            if "." not in token and int(token) <= 20:  # indices, sizes, powers, the digit count
                continue
            assert token in allowed, (v.seed, token)


def test_figure_draws_both_trajectories_and_their_samples(variants):
    from matplotlib.figure import Figure

    for seed in (0, 2):
        v = variants[seed]
        fig = Figure()
        v.draw_figure(fig)
        assert len(fig.axes) == v.data["joints"] and fig.axes[0].get_legend() is not None
        assert len(fig.axes[0].lines) == 4
        assert "trajectory A" in v.data["figure_alt"] and v.draw_figure.alt == v.data["figure_alt"]


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
