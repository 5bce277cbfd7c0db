"""Family ex9 (computed-torque tracking): 50 verified variants, determinism, rejections, typical mistakes
recomputed from their messages' formulas, the answers re-solved from the data alone, and wrong answers and
wrong solutions that fail."""
import dataclasses
import json
import math
import os
import subprocess
import sys
from collections import Counter

import numpy as np
import pytest
from scipy.optimize import fsolve

from helpers.exercises import computed_torque as F
from helpers.exercises.variant import Family, UnverifiedVariant, run
from helpers.grading.check import check
from practice_variants import generate_timed
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

SEEDS = range(50)
ANSWERS = {"K_P", "K_D", "tau", "e_t", "e_ss"}
CHECKS = {"printed model vs Pinocchio", "the law by Pinocchio's forward dynamics", "the gains' closed-loop poles",
          "the nonlinear arm under the exact law", "the mismatched regulation by simulation",
          "the rest point holds the true arm"}


@pytest.fixture(scope="module")
def variants():
    return generate_timed("ex9", SEEDS)


def by_name(v):
    return {a.name: a for a in v.answers}


# ---------------------------------------------------------------------------------------------------
# The textbook formulas, typed here from the statement (no library call)
# ---------------------------------------------------------------------------------------------------
def coefficients(d, masses=None):
    (m1, m2), (l1, _), (d1, d2), (I1, I2), g0 = masses or d["masses"], d["link_lengths"], d["com_distances"], \
        d["inertias"], d["g0"]
    return (I1 + m1 * d1**2 + I2 + m2 * (l1**2 + d2**2), m2 * l1 * d2, I2 + m2 * d2**2, g0 * (m1 * d1 + m2 * l1),
            g0 * m2 * d2)


def model(a, q, qd):
    a1, a2, a3, a4, a5 = a
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    M = np.array([[a1 + 2 * a2 * c2, a3 + a2 * c2], [a3 + a2 * c2, a3]])
    c = a2 * s2 * np.array([-(2 * qd[0] * qd[1] + qd[1] ** 2), qd[0] ** 2])
    g = np.array([a4 * math.cos(q[0]) + a5 * math.cos(q[0] + q[1]), a5 * math.cos(q[0] + q[1])])
    return M, c, g


def error_at(t, e0, ed0, w, z, sign=-1.0):
    """(4) written out per regime; sign = +1 is the exponent-sign mistake (the bracket kept)."""
    s = z * w
    k = ed0 + s * e0
    if z == 1.0:
        return math.exp(sign * w * t) * (e0 + (ed0 + w * e0) * t)
    if z < 1:
        wd = w * math.sqrt(1 - z * z)
        return math.exp(sign * s * t) * (e0 * math.cos(wd * t) + k * math.sin(wd * t) / wd)
    mu = w * math.sqrt(z * z - 1)
    return math.exp(sign * s * t) * (e0 * math.cosh(mu * t) + k * math.sinh(mu * t) / mu)


def law(a, q, qd, q_d, qd_d, qdd_d, K_P, K_D, parts="Mcg", sign=1.0):
    M, c, g = model(a, q, qd)
    e, ed = sign * (np.array(q_d) - q), sign * (np.array(qd_d) - qd)
    acc = np.array(qdd_d) + K_D * ed + K_P * e
    return (M @ acc if "M" in parts else acc) + (c if "c" in parts else 0) + (g if "g" in parts else 0)


# ---------------------------------------------------------------------------------------------------
def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert (v.family, v.seed) == ("ex9", seed) and v.verified
        assert {c.name for c in v.checks} == CHECKS
        assert set(by_name(v)) == ANSWERS
        json.loads(v.dumps())
        exact = next(c for c in v.checks if c.name == "the nonlinear arm under the exact law")
        assert exact.error <= 1e-6
        steady = next(c for c in v.checks if c.name == "the mismatched regulation by simulation")
        assert steady.error <= 1e-6


def test_the_draws_cover_the_family(variants):
    datas = [v.data for v in variants.values()]
    assert len({json.dumps(d, sort_keys=True) for d in datas}) >= 40
    assert {d["regulation"]["link"] for d in datas} == {1, 2}
    assert {d["regulation"]["percent"] > 0 for d in datas} == {True, False}
    zetas = [z for d in datas for z in d["gains"]["zeta"]]
    assert min(zetas) < 1 < max(zetas) and 1.0 in zetas  # all three regimes of (4)
    assert len({v.title for v in variants.values()}) >= 30
    for d in datas:
        assert min(abs(x) for x in d["instant"]["qd"]) >= 0.2


def test_answers_from_the_data_alone(variants):
    """Re-solve every number asked from the stored data with the statement's formulas."""
    for v in variants.values():
        d, ans = v.data, by_name(v)
        a = coefficients(d)
        assert np.allclose(a, d["dynamic_coefficients"], atol=1e-6)
        w, z = np.array(d["gains"]["omega_n"]), np.array(d["gains"]["zeta"])
        K_P, K_D = w**2, 2 * z * w
        assert np.allclose(ans["K_P"].value, K_P, rtol=1e-12) and np.allclose(ans["K_D"].value, K_D, rtol=1e-12)
        i = d["instant"]
        tau = law(a, i["q"], i["qd"], i["q_d"], i["qd_d"], i["qdd_d"], K_P, K_D)
        assert np.allclose(ans["tau"].value, tau, rtol=1e-10, atol=1e-10)
        tr = d["transient"]
        e_t = [error_at(tr["t_star"], tr["e0"][j], tr["ed0"][j], w[j], z[j]) for j in range(2)]
        assert np.allclose(ans["e_t"].value, e_t, rtol=1e-10, atol=1e-12)
        reg = d["regulation"]
        masses = list(d["masses"])
        masses[reg["link"] - 1] = reg["mass_hat"]
        assert reg["mass_hat"] == pytest.approx(d["masses"][reg["link"] - 1] * (1 + reg["percent"] / 100), rel=1e-12)
        a_hat, q_d = coefficients(d, masses), np.array(reg["q_d"])

        def rest(e):  # M_hat(q) K_P e + g_hat(q) - g(q) at q = q_d - e
            q = q_d - e
            M_hat, _, g_hat = model(a_hat, q, (0, 0))
            return M_hat @ (K_P * e) + g_hat - model(a, q, (0, 0))[2]

        e_ss = fsolve(rest, np.zeros(2), xtol=1e-13)
        assert np.abs(rest(e_ss)).max() < 1e-9
        assert np.allclose(ans["e_ss"].value, e_ss, atol=1e-9)


def test_every_mistake_from_its_message_formula_and_the_checker_names_it(variants):
    names = Counter()
    for v in variants.values():
        d = v.data
        a, i = coefficients(d), d["instant"]
        w, z = np.array(d["gains"]["omega_n"]), np.array(d["gains"]["zeta"])
        K_P, K_D = w**2, 2 * z * w
        args = (a, np.array(i["q"]), np.array(i["qd"]), i["q_d"], i["qd_d"], i["qdd_d"], K_P, K_D)
        tr = d["transient"]
        expected = {
            ("K_P", "K_P_not_squared"): w,
            ("K_D", "K_D_without_zeta"): 2 * w,
            ("tau", "without_c"): law(*args, parts="Mg"),
            ("tau", "without_g"): law(*args, parts="Mc"),
            ("tau", "without_M"): law(*args, parts="cg"),
            ("tau", "error_sign"): law(*args, sign=-1.0),
            ("e_t", "exponent_sign"): [error_at(tr["t_star"], tr["e0"][j], tr["ed0"][j], w[j], z[j], sign=1.0)
                                       for j in range(2)],
        }
        for answer in v.answers:
            assert check(answer, ", ".join(f"{x:.8g}" for x in np.ravel(answer.value))).correct
            for m in answer.mistakes:
                assert np.allclose(m.value, expected[(answer.name, m.name)], rtol=1e-9, atol=1e-9), (v.seed, m.name)
                typed = ", ".join(f"{x:.10e}" for x in np.ravel(m.value))
                assert not check(answer, typed).correct, (v.seed, answer.name, m.name)
                names[m.name] += 1
    # rejection leaves every declared mistake in every variant
    assert all(names[name] == len(variants) for _, name in expected), names


def test_mistake_messages_state_their_formula(variants):
    messages = {m.name: m.message for a in variants[0].answers for m in a.mistakes}
    assert "K_P,i = ω_n,i" in messages["K_P_not_squared"] and "2ω_n,i" in messages["K_D_without_zeta"]
    assert "+ g(q)" in messages["without_c"] and "+ c(q, q̇)" in messages["without_g"]
    assert "q̈_d + K_D ė + K_P e + c + g" in messages["without_M"] and "(q − q_d)" in messages["error_sign"]
    assert "e^{+ζω_n t}" in messages["exponent_sign"]


def test_a_wrong_answer_fails_its_check(variants):
    ans = by_name(variants[3])
    assert not check(ans["e_ss"], ", ".join(f"{x * 1.01:.8f}" for x in ans["e_ss"].value)).correct
    assert not check(ans["e_ss"], "0, 0").correct
    assert not check(ans["tau"], ", ".join(f"{x + 0.05:.6f}" for x in ans["tau"].value)).correct
    assert not check(ans["e_t"], ", ".join(f"{x * 1.005:.8f}" for x in ans["e_t"].value)).correct


def test_same_seed_gives_identical_bytes_in_this_and_another_process(variants):
    first = variants[4].dumps()
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex9', 4).dumps())"
    env = dict(os.environ, PYTHONHASHSEED="777")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    assert out == first


def test_rejected_draws_are_counted_and_explained():
    """Over the 50 seeds' draw sequences every rejection has one of the documented reasons; the counts
    (when this was written: about 20 rest points too far from q_d, 10 mistakes that read as right, mostly
    "c left out" near sin q2 = 0, and a few decayed errors) are printed."""
    kinds = {"velocity": "joint velocity", "no rest point": "no rest point near q_d",
             "decayed": "decayed too far", "small offset": "leaves a steady error of only",
             "far rest point": "not a nearby rest point", "mistake": "reads as the right answer"}
    counts = Counter()
    for seed in SEEDS:
        rng = np.random.default_rng(seed)
        while (reason := F.reject(F.draw(rng))) is not None:
            kind = [k for k, text in kinds.items() if text in reason]
            assert len(kind) == 1, reason
            counts[kind[0]] += 1
    print("\nex9 rejections over 50 seeds:", dict(counts))
    assert 0 < sum(counts.values()) < 100


def accepted_draw(seed: int):
    rng = np.random.default_rng(seed)
    for _ in range(200):
        params = F.draw(rng)
        if F.reject(params) is None:
            return params
    raise AssertionError(f"no accepted draw for seed {seed}")


def test_degenerate_draws_are_rejected_with_a_reason():
    base = accepted_draw(0)
    assert "velocity" in F.reject(dataclasses.replace(base, qd=(0.0, 0.0)))
    # sin q2 = 0 makes c = 0 whatever qd, so "c left out" is the right answer: rejected past the velocity guard
    assert "without_c" in F.reject(dataclasses.replace(base, qd=(0.5, 0.7), q=(base.q[0], 0.0)))
    assert "K_D_without_zeta" in F.reject(dataclasses.replace(base, zeta=(1.0, 1.0)))
    assert "decayed" in F.reject(dataclasses.replace(base, t_star=20.0))
    far = F.reject(dataclasses.replace(base, percent=-90.0, link=1, q_reg=(0.0, 0.0), omega_n=(1.0, 1.0)))
    assert "rest point" in far, far
    with pytest.raises(ValueError, match="params"):
        run(Family.of(F), 0, params=dataclasses.replace(base, qd=(0.0, 0.0)))


def test_a_wrong_solution_fails_its_checks():
    params = accepted_draw(0)
    sol = F.solve(params)
    wrong = dataclasses.replace(sol, e_ss=np.zeros(2), e_t=sol.e_t * 1.01)
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert failed == {"the nonlinear arm under the exact law", "the mismatched regulation by simulation",
                      "the rest point holds the true arm"}
    broken_law = dataclasses.replace(sol.law, tau=sol.law.tau + 0.5)
    failed = {c.name for c in F.verify(params, dataclasses.replace(sol, law=broken_law)) if not c.passed}
    assert failed == {"the law by Pinocchio's forward dynamics"}
    bad = dataclasses.replace(Family.of(F), solve=lambda p: wrong)
    with pytest.raises(UnverifiedVariant):
        run(bad, 0, params=params)


def test_statement_gives_the_data_and_not_the_results(variants):
    for v in list(variants.values())[:10]:
        text, d = v.statement, v.data
        assert r"\boldsymbol e = \boldsymbol q_d - \boldsymbol q" in text and "4 significant digits" in text
        assert "vertical plane" in text and r"-\boldsymbol y_0" in text
        assert f"t^* = {d['transient']['t_star']:g}" in text
        assert f"{d['regulation']['percent']:+g} %" in text and "near $\\boldsymbol q_d$" in text
        for x in d["instant"]["q"] + d["instant"]["qd"] + d["regulation"]["q_d"]:
            assert f"{x:.2f}" in text
        ans = by_name(v)
        assert f"{ans['tau'].value[0]:.4f}" not in text and f"{ans['e_ss'].value[0]:.6f}" not in text


def test_figure_draws_the_arm_and_its_references(variants):
    from matplotlib.figure import Figure

    v = variants[0]
    fig = Figure()
    v.draw_figure(fig)
    ax = fig.axes[0]
    assert ax.get_legend() is not None and len(ax.lines) >= 4
    assert "set point" in v.data["figure_alt"] and v.draw_figure.alt == v.data["figure_alt"]


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
