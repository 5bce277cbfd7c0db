"""Family ex11 (PD with gravity compensation, iterative learning of gravity): 50 verified variants,
determinism, rejections, typical mistakes recomputed from their messages, and wrong answers and wrong
solutions that fail.

The answers are re-solved here from the stored data alone, with the gravity of a pendulum / planar 2R
written out by hand (g_1 = g0 (c_1 cos q_1 + c_2 cos(q_1 + q_2)), g_2 = g0 c_2 cos(q_1 + q_2)), every
rest point found as a root of one scalar function (``reduced``) by a grid and ``brentq``, not by the
library's root finder."""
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
from scipy.optimize import brentq

from helpers.control import gravity_learning as gl
from helpers.exercises import gravity_learning as F
from helpers.exercises.variant import Family, UnverifiedVariant, run
from helpers.grading.check import check
from practice_variants import generate_timed
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

SEEDS = range(50)
ANSWERS = {"alpha", "n_equilibria", "q_bar", "q_1", "u_1", "q_2", "u_2", "u_inf", "rho"}
CHECKS = {"g, dg/dq and alpha vs Pinocchio", "iterates vs the simulated learning",
          "equilibria by Pinocchio and by settling runs", "number of equilibria by a one-dimensional scan",
          "PD without compensation by a settling run", "contraction bounds on the iterates"}


@pytest.fixture(scope="module")
def variants():
    return generate_timed("ex11", SEEDS)


# ---------------------------------------------------------------------------------------------------
# The arm by hand, from the data
# ---------------------------------------------------------------------------------------------------
def coefficients(d):
    m, l, dc = (np.array(d[k], dtype=float) for k in ("masses", "link_lengths", "com_distances"))
    if m.size == 1:
        return np.array([m[0] * dc[0]])
    return np.array([m[0] * dc[0] + m[1] * l[0], m[1] * dc[1]])


def gravity(d, q):
    c, g0, q = coefficients(d), d["g0"], np.atleast_1d(np.asarray(q, dtype=float))
    if c.size == 1:
        return np.array([g0 * c[0] * math.cos(q[0])])
    s12 = math.cos(q[0] + q[1])
    return np.array([g0 * (c[0] * math.cos(q[0]) + c[1] * s12), g0 * c[1] * s12])


def alpha_by_hand(d):
    c, g0 = coefficients(d), d["g0"]
    if c.size == 1:
        return g0 * c[0]
    return g0 * (c[0] + 2 * c[1] + math.sqrt(c[0] ** 2 + 4 * c[1] ** 2)) / 2


def reduced(d, K, q_d, u):
    """The rest points of K (q_d - q) + u = g(q), K diagonal, as the roots of one scalar function: the
    pendulum's f(q); for the 2R, g_2 depends on sigma = q_1 + q_2 alone, so the second equation gives
    q_2(sigma) = q_d2 + (u_2 - g0 c_2 cos sigma) / k_2 and the first is f(sigma). Returns (f, q(x), the
    interval of x covering the box |q_j - q_dj| <= (|u_j| + gbar_j) / k_j)."""
    K, q_d, u = np.asarray(K, float), np.asarray(q_d, float), np.asarray(u, float)
    c, g0 = coefficients(d), d["g0"]
    h = (np.abs(u) + g0 * np.cumsum(c[::-1])[::-1]) / K
    if K.size == 1:
        return (lambda x: K[0] * (q_d[0] - x) + u[0] - g0 * c[0] * np.cos(x), lambda x: np.array([x]),
                (q_d[0] - h[0], q_d[0] + h[0]))

    def q_of(s):
        q2 = q_d[1] + (u[1] - g0 * c[1] * np.cos(s)) / K[1]
        return np.array([s - q2, q2])

    def f(s):
        q1, _ = q_of(s)
        return K[0] * (q_d[0] - q1) + u[0] - g0 * (c[0] * np.cos(q1) + c[1] * np.cos(s))

    return f, q_of, (q_d.sum() - h.sum(), q_d.sum() + h.sum())


def roots(d, K, q_d, u, step=1e-3):
    """Every rest point: the sign changes of the reduced function on a grid, each refined by brentq."""
    f, q_of, (lo, hi) = reduced(d, K, q_d, u)
    x = np.arange(lo, hi + step, step)
    y = f(x)
    found = [brentq(f, x[i], x[i + 1], xtol=1e-15) for i in np.nonzero(np.sign(y[:-1]) * np.sign(y[1:]) < 0)[0]]
    return [q_of(r) for r in found]


def rest(d, K, q_d, u):
    """The one rest point (unique for these data: the family rejects the others)."""
    (q,) = roots(d, K, q_d, u)
    assert np.abs(np.asarray(K) * (np.asarray(q_d) - q) + u - gravity(d, q)).max() < 1e-9
    return q


def count_equilibria(d):
    q_d = np.array(d["q_d"])
    return len(roots(d, d["K_P"], q_d, gravity(d, q_d)))


def values(v):
    return {a.name: np.atleast_1d(np.array(a.value, dtype=float)) for a in v.answers}


# ---------------------------------------------------------------------------------------------------
def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert (v.family, v.seed) == ("ex11", seed) and v.verified
        assert {c.name for c in v.checks} == CHECKS
        assert {a.name for a in v.answers} == ANSWERS
        json.loads(v.dumps())
        learning = next(c for c in v.checks if c.name == "iterates vs the simulated learning")
        assert learning.error <= 1.0


def test_the_draws_cover_the_family(variants):
    datas = [v.data for v in variants.values()]
    assert len({json.dumps(d, sort_keys=True) for d in datas}) >= 40
    assert {d["robot"] for d in datas} == {"pendulum", "2R"}
    counts = Counter(int(next(a.value for a in v.answers if a.name == "n_equilibria")) for v in variants.values())
    assert counts[1] >= 25 and counts[3] >= 3, counts             # unique and several equilibria both occur
    ratios = [min(d["K_P"]) / alpha_by_hand(d) for d in datas]
    assert min(ratios) < 1 < max(ratios)                          # the sufficient condition holds and fails
    assert len({d["gamma"] for d in datas}) >= 3
    assert len({v.title for v in variants.values()}) >= 40


def test_answers_from_the_data_alone(variants):
    """Every number asked, re-solved from the stored data with the formulas by hand (no library call)."""
    for v in variants.values():
        d, a = v.data, values(v)
        K, gamma, q_d = np.array(d["K_P"]), d["gamma"], np.array(d["q_d"])
        alpha = alpha_by_hand(d)
        assert a["alpha"][0] == pytest.approx(alpha, rel=1e-10)
        assert a["rho"][0] == pytest.approx(alpha / (gamma * K.min() - alpha), rel=1e-10)
        assert a["u_inf"] == pytest.approx(gravity(d, q_d), abs=1e-10)
        assert int(a["n_equilibria"][0]) == count_equilibria(d), v.seed
        q_bar = rest(d, K, q_d, np.zeros(K.size))
        assert a["q_bar"] == pytest.approx(q_bar, abs=1e-8)
        q_1 = rest(d, gamma * K, q_d, np.zeros(K.size))
        u_1 = gamma * K * (q_d - q_1)
        q_2 = rest(d, gamma * K, q_d, u_1)
        u_2 = gamma * K * (q_d - q_2) + u_1
        assert a["q_1"] == pytest.approx(q_1, abs=1e-8) and a["u_1"] == pytest.approx(u_1, abs=1e-6)
        assert a["q_2"] == pytest.approx(q_2, abs=1e-8) and a["u_2"] == pytest.approx(u_2, abs=1e-6)
        assert u_2 == pytest.approx(gravity(d, q_2), abs=1e-6)            # u_i = g(q_i)


def test_every_mistake_recomputed_from_its_message_and_named_by_the_checker(variants):
    for v in variants.values():
        d, a = v.data, values(v)
        K, gamma, q_d, q_0 = np.array(d["K_P"]), d["gamma"], np.array(d["q_d"]), np.array(d["q_0"])
        m, dc = np.array(d["masses"]), np.array(d["com_distances"])
        # the wrong-sign iterates: u_i = u_{i-1} - gamma K_P (q_d - q_i), each q_i still a rest point
        s_q1 = rest(d, gamma * K, q_d, np.zeros(K.size))
        s_u1 = -gamma * K * (q_d - s_q1)
        s_q2 = rest(d, gamma * K, q_d, s_u1)
        expected = {
            ("alpha", "total_mass"): d["g0"] * m.sum(), ("alpha", "own_links"): d["g0"] * (m * dc).sum(),
            ("q_bar", "at_q_d"): q_d, ("q_1", "at_q_d"): q_d,
            ("u_1", "wrong_sign"): s_u1, ("q_2", "wrong_sign"): s_q2,
            ("u_2", "without_previous"): gamma * K * (q_d - a["q_2"]),
            ("u_2", "wrong_sign"): s_u1 - gamma * K * (q_d - s_q2),
            ("u_inf", "at_start"): gravity(d, q_0),
            ("rho", "without_shift"): alpha_by_hand(d) / (gamma * K.min()),
        }
        total = 0
        for answer in v.answers:
            assert check(answer, ", ".join(f"{x:.8g}" for x in np.ravel(answer.value))).correct
            for mistake in answer.mistakes:
                total += 1
                assert np.atleast_1d(mistake.value) == pytest.approx(np.atleast_1d(expected[answer.name, mistake.name]),
                                                                     rel=1e-8, abs=1e-8), (v.seed, answer.name, mistake.name)
                typed = ", ".join(f"{x:.10e}" for x in np.ravel(mistake.value))
                verdict = check(answer, typed)
                assert not verdict.correct, (v.seed, answer.name, mistake.name)
        assert total >= 6
    names = Counter(m.name for v in variants.values() for a in v.answers for m in a.mistakes)
    for expected_name in ("total_mass", "at_q_d", "wrong_sign", "without_previous", "at_start", "without_shift"):
        assert names[expected_name] >= 40, (expected_name, names)
    assert names["own_links"] >= 15                                 # a 2R's (the pendulum's is the right alpha)


def test_a_wrong_answer_fails_its_check(variants):
    v = variants[3]
    for name, factor in (("alpha", 1.01), ("rho", 0.99), ("u_2", 1.01)):
        answer = next(a for a in v.answers if a.name == name)
        assert not check(answer, ", ".join(f"{x * factor:.6f}" for x in np.ravel(answer.value))).correct
    count = next(a for a in v.answers if a.name == "n_equilibria")
    assert not check(count, str(int(count.value) + 2)).correct and check(count, str(int(count.value))).correct


def test_same_seed_gives_identical_bytes_in_this_and_another_process(variants):
    first = variants[4].dumps()
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex11', 4).dumps())"
    env = dict(os.environ, PYTHONHASHSEED="777")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    assert out == first


def test_rejected_draws_are_counted_and_explained():
    """Over the 50 seeds' draw sequences every rejection has one of the documented reasons; the counts
    (4 when this was written: 2 equilibria near a fold, 1 slow run, 1 gravity vanishing at q_d)
    are printed."""
    kinds = {"contraction": "contraction factor", "margin": "the sufficient condition's verdict",
             "fold": "near a fold", "several rests": "rest points: q_bar", "no gravity": "gravity nearly vanishes",
             "slow": "settling run is too slow"}
    counts = Counter()
    for seed in SEEDS:
        rng = np.random.default_rng(seed)
        while (reason := F.reject(F.draw(rng))) is not None:
            kind = [k for k, text in kinds.items() if text in reason]
            assert len(kind) == 1, reason
            counts[kind[0]] += 1
    print("\nex11 rejections over 50 seeds:", dict(counts))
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
    base = next(p for p in map(accepted_draw, SEEDS) if p.n == 1)   # a pendulum
    alpha = base.masses[0] * 9.81 * base.com[0]
    assert "contraction factor" in F.reject(dataclasses.replace(base, gamma=0.5))
    assert "gravity nearly vanishes" in F.reject(dataclasses.replace(base, q_d=(round(math.pi / 2, 2),)))
    assert "the sufficient condition's verdict" in F.reject(dataclasses.replace(base, K_P=(round(alpha, 2),), gamma=4.0))
    with pytest.raises(ValueError, match="params"):
        run(Family.of(F), 0, params=dataclasses.replace(base, gamma=0.5))


def test_a_wrong_solution_fails_its_checks():
    params = accepted_draw(0)
    sol = F.solve(params)
    # the iterates of the wrong-signed update: the simulated learning disagrees
    wrong_iterates = gl.mistake_update_wrong_sign(params.arm, np.array(params.K_P), np.array(params.q_d),
                                                    params.gamma, F.N_ITERATIONS, q_0=params.q_0)
    wrong = dataclasses.replace(sol, lib=dataclasses.replace(sol.lib, iterates=wrong_iterates))
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert "iterates vs the simulated learning" in failed
    # PD's rest taken as q_d, and one equilibrium too many
    extra = gl.classify(params.arm, np.diag(params.K_P), np.array(params.q_d), gl.gravity(params.arm, params.q_d),
                          np.array(params.q_d) + 1.0)
    wrong = dataclasses.replace(sol, q_bar=np.array(params.q_d),
                                lib=dataclasses.replace(sol.lib, equilibria=sol.lib.equilibria + (extra,)))
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert {"PD without compensation by a settling run", "number of equilibria by a one-dimensional scan",
            "equilibria by Pinocchio and by settling runs"} <= failed
    bad = dataclasses.replace(Family.of(F), solve=lambda p: wrong)
    with pytest.raises(UnverifiedVariant):
        run(bad, 0, params=params)


def test_statement_names_what_makes_the_answer_unique_and_not_the_results(variants):
    for v in list(variants.values())[:12]:
        text = v.statement
        for phrase in ("2-norm", "Euclidean norm", "not taken modulo", "4 significant digits", "-\\boldsymbol y_0",
                       "x_0", "u_0 = \\boldsymbol 0" if v.data["robot"] == "2R" else "u_0 = 0",
                       "initially at rest", "only one"):
            assert phrase in text, (v.seed, phrase)
        for a in v.answers:
            if a.name != "n_equilibria":
                assert all(f"{x:.4f}" not in text for x in np.ravel(a.value)), (v.seed, a.name)


def test_data_holds_every_number_of_the_statement(variants):
    """Every decimal number printed in the statement is a value stored in ``data`` (or a constant of
    the wording: an index, 2 pi, 4 significant digits, a question's number)."""
    def flat(x):
        if isinstance(x, dict):
            return [y for v in x.values() for y in flat(v)]
        if isinstance(x, (list, tuple)):
            return [y for v in x for y in flat(v)]
        return [x] if isinstance(x, (int, float)) and not isinstance(x, bool) else []

    for v in variants.values():
        stored = {round(float(x), 9) for x in flat(v.data)} | {0.0, 1.0, 2.0, 4.0}
        text = re.sub(r"^\d+\. ", "", v.statement, flags=re.M)          # the questions' numbers
        for token in re.findall(r"(?<![A-Za-z_{])-?\d+(?:\.\d+)?", text):
            assert round(float(token), 9) in stored or round(-float(token), 9) in stored, (v.seed, token)


def test_figure_draws_the_arm_at_the_set_point(variants):
    from matplotlib.figure import Figure

    for seed in (0, 2):
        v = variants[seed]
        fig = Figure()
        v.draw_figure(fig)
        ax = fig.axes[0]
        assert len(ax.lines) >= 4 and ax.get_legend() is not None
        assert "set point" in v.data["figure_alt"] and v.draw_figure.alt == v.data["figure_alt"]


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
