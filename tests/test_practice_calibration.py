"""Family ex12 (kinematic calibration of a planar 2R/3R arm): 50 verified variants, the answers re-solved
from the data alone, determinism, rejections, typical mistakes recomputed from their messages, and wrong
answers and wrong solutions that fail."""
import dataclasses
import json
import math
import os
import subprocess
import sys
from collections import Counter

import numpy as np
import pytest

from helpers.exercises import calibration as F
from helpers.exercises.variant import Family, UnverifiedVariant, run
from helpers.grading.check import check
from practice_variants import generate_timed
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

SEEDS = range(50)
ANSWERS = {"Phi1", "Dp1", "Dphi", "phi", "rank"}
CHECKS = {"Phi vs central differences", "step: least squares and minimum norm",
          "rank vs an SVD of the finite-difference Phi", "Gauss-Newton vs scipy least_squares",
          "residuals before and after", "estimate vs the true parameters"}


@pytest.fixture(scope="module")
def variants():
    return generate_timed("ex12", SEEDS)


def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert (v.family, v.seed) == ("ex12", seed) and v.verified
        assert {c.name for c in v.checks} == CHECKS
        assert {a.name for a in v.answers} == ANSWERS
        json.loads(v.dumps())
        ls = next(c for c in v.checks if c.name == "Gauss-Newton vs scipy least_squares")
        assert ls.error <= 1e-7


def test_the_draws_cover_the_family(variants):
    datas = [v.data for v in variants.values()]
    assert len({json.dumps(d, sort_keys=True) for d in datas}) >= 40
    assert {d["kind"] for d in datas} == {"offsets", "base", "held"}
    assert {d["n"] for d in datas} == {2, 3}
    assert {len(d["configurations"]) for d in datas} == {3, 4, 5}
    assert {d["noise"]["sigma_p"] == 0 for d in datas} == {True, False}
    assert any(any(d["nominal"]["dtheta"]) for d in datas) and any(not any(d["nominal"]["dtheta"]) for d in datas)
    deficient = [v for v in variants.values() if next(a.value for a in v.answers if a.name == "rank") < len(v.data["parameters"])]
    assert 10 <= len(deficient) <= 40           # the rank is sometimes deficient, not always
    assert len({v.title for v in variants.values()}) >= 20


def _hand(d, phi, q):
    """p and Phi (2 x P) of the statement's model, written out in loops (no library call)."""
    n = d["n"]
    a, dth = phi[:n], phi[n:2 * n]
    beta = phi[2 * n] if d["base_rotation"] else 0.0
    th = beta + np.cumsum(np.add(q, dth))
    p = np.array([sum(a[i] * math.cos(th[i]) for i in range(n)), sum(a[i] * math.sin(th[i]) for i in range(n))])
    cols = [[math.cos(th[i]), math.sin(th[i])] for i in range(n)]
    for i in range(n):
        cols.append([-sum(a[j] * math.sin(th[j]) for j in range(i, n)), sum(a[j] * math.cos(th[j]) for j in range(i, n))])
    if d["base_rotation"]:
        cols.append(cols[n])
    return p, np.array(cols).T


def _resolve(d):
    nom = np.array(d["phi_nominal"])
    rows = [_hand(d, nom, q) for q in d["configurations"]]
    Phi = np.vstack([J for _, J in rows])
    Dp = np.concatenate([np.subtract(y, p) for y, (p, _) in zip(d["measured_positions"], rows)])
    return nom, Phi, Dp


def test_answers_from_the_data_alone(variants):
    """Re-solve every answer from the stored data with the statement's formulas and numpy's pinv."""
    for v in variants.values():
        d, ans = v.data, {a.name: a for a in v.answers}
        assert len(d["phi_nominal"]) == len(d["parameters"])
        nom, Phi, Dp = _resolve(d)
        P = nom.size
        assert np.allclose(np.reshape(ans["Phi1"].value, (2, P)), Phi[:2], atol=1e-12)
        assert ans["Phi1"].shape == (2, P)
        assert np.allclose(ans["Dp1"].value, Dp[:2], atol=1e-12)
        Dphi = np.linalg.pinv(Phi, rcond=1e-9) @ Dp
        assert np.allclose(ans["Dphi"].value, Dphi, atol=1e-10)
        assert np.allclose(ans["phi"].value, nom + Dphi, atol=1e-10)
        assert ans["rank"].value == np.linalg.matrix_rank(Phi, tol=1e-9 * np.linalg.norm(Phi, 2))
        # the rank deficiency has its named cause: beta with dtheta_1, or a joint held
        expected = P - (1 if d["base_rotation"] else 0) - (2 if d["held_joint"] else 0)
        assert ans["rank"].value == expected, v.seed
        if d["held_joint"]:
            assert len({q[d["held_joint"] - 1] for q in d["configurations"]}) == 1
            assert f"joint {d['held_joint']} is at q_{d['held_joint']}" in v.solution
        if d["base_rotation"]:
            assert "beta + dtheta_1" in v.solution and r"\beta + \delta\theta_1" in v.solution


def test_at_least_three_typical_mistakes_and_each_one_is_named_by_the_checker(variants):
    for v in variants.values():
        assert sum(len(a.mistakes) for a in v.answers) >= 3
        for a in v.answers:
            assert check(a, ", ".join(f"{x:.8g}" for x in np.ravel(a.value))).correct
            for m in a.mistakes:
                typed = ", ".join(f"{x:.10e}" for x in np.ravel(m.value))
                assert not check(a, typed).correct, (v.seed, a.name, m.name)
    names = Counter(m.name for v in variants.values() for a in v.answers for m in a.mistakes)
    for expected in ("lengths_only", "sign_flipped", "transpose", "single_configuration"):
        assert names[expected] >= 80, (expected, names)   # on Dphi and on phi
    assert 10 <= names["rank_is_parameter_count"] <= 40


def test_every_mistake_is_its_message_s_formula(variants):
    """Each kept mistake recomputed here from the formula its message states (numpy, the hand Phi)."""
    for v in variants.values():
        d, ans = v.data, {a.name: a for a in v.answers}
        nom, Phi, Dp = _resolve(d)
        n = d["n"]
        single = np.linalg.pinv(Phi[:2], rcond=1e-9) @ Dp[:2]
        lengths = np.zeros(nom.size)
        lengths[:n] = np.linalg.lstsq(Phi[:, :n], Dp, rcond=None)[0]
        formulas = {"lengths_only": lengths, "sign_flipped": -np.linalg.pinv(Phi, rcond=1e-9) @ Dp,
                    "transpose": Phi.T @ Dp, "single_configuration": single}
        for m in ans["Dphi"].mistakes:
            assert np.allclose(m.value, formulas[m.name], atol=1e-9), (v.seed, m.name)
        for m in ans["phi"].mistakes:
            assert np.allclose(m.value, nom + formulas[m.name], atol=1e-9), (v.seed, m.name)
            assert m.message.startswith("φ_nom + Δφ with this step: ")
        for m in ans["Dp1"].mistakes:
            assert m.name == "sign_flipped" and np.allclose(m.value, -Dp[:2], atol=1e-12)
        for m in ans["rank"].mistakes:
            assert m.name == "rank_is_parameter_count" and m.value == nom.size
        messages = {m.name: m.message for m in ans["Dphi"].mistakes}
        assert "Φᵀ Δp" in messages.get("transpose", "Φᵀ Δp") and "−Φ# Δp" in messages.get("sign_flipped", "−Φ# Δp")


def test_a_wrong_answer_fails_its_check(variants):
    v = variants[3]
    ans = {a.name: a for a in v.answers}
    wrong = np.array(ans["Dphi"].value)
    wrong[0] *= 1.01
    assert not check(ans["Dphi"], ", ".join(f"{x:.8f}" for x in wrong)).correct
    assert not check(ans["rank"], f"{ans['rank'].value - 1:g}").correct
    phi = ", ".join(f"{x:.4g}" for x in ans["phi"].value)
    assert check(ans["phi"], phi).correct       # 4 significant digits are enough


def test_same_seed_gives_identical_bytes_in_this_and_another_process(variants):
    first = variants[4].dumps()
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex12', 4).dumps())"
    env = dict(os.environ, PYTHONHASHSEED="777")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    assert out == first
    cli = subprocess.run([sys.executable, "-m", "helpers.practice", "variant", "ex12", "--seed", "4"], capture_output=True,
                         text=True, env=dict(os.environ, PYTHONHASHSEED="13"), check=True).stdout
    assert variants[4].title in cli and json.dumps(variants[4].data["measured_positions"]) in cli


def test_rejected_draws_are_counted_and_explained():
    """Over the 50 seeds' draw sequences every rejection has one of the documented reasons (none when this
    was written: the perturbations are small and the configurations spread over the whole joint space)."""
    kinds = {"unexplained rank": "for no structural or held-joint reason", "ill-conditioned": "ill-conditioned data",
             "ambiguous rank": "the rank is ambiguous", "no convergence": "does not converge",
             "fails": "Gauss-Newton iteration fails", "no improvement": "does not lower the residual"}
    counts = Counter()
    for seed in SEEDS:
        rng = np.random.default_rng(seed)
        while (reason := F.reject(F.draw(rng))) is not None:
            kind = [k for k, text in kinds.items() if text in reason]
            assert len(kind) == 1, reason
            counts[kind[0]] += 1
    print("\nex12 rejections over 50 seeds:", dict(counts))
    assert sum(counts.values()) < 50


def accepted_draw(seed: int, kind: str | None = None):
    rng = np.random.default_rng(seed)
    for _ in range(400):
        params = F.draw(rng)
        if F.reject(params) is None and (kind is None or params.kind == kind):
            return params
    raise AssertionError(f"no accepted draw for seed {seed}")


def test_degenerate_draws_are_rejected_with_a_reason():
    base = accepted_draw(0, "offsets")
    # two configurations only for a 2R (4 equations, 4 unknowns, but) repeated: too few distinct equations
    twice = dataclasses.replace(base, Q=(base.Q[0],) * base.m, y=(base.y[0],) * base.m)
    assert "for no structural or held-joint reason" in F.reject(twice)
    # configurations that nearly coincide: Phi ill-conditioned
    near = tuple(tuple(x + 0.01 * k for x in base.Q[0]) for k in range(base.m))
    y = tuple(tuple(float(v) for v in np.round(F.cal.stacked_kinematics(near, base.phi_true, base.setup)[k], 4))
              for k in range(base.m))
    reason = F.reject(dataclasses.replace(base, Q=near, y=y))
    assert "ill-conditioned" in reason or "no structural" in reason
    # the arm turned by ~pi from the nominal: a Gauss-Newton step gives a negative length
    far = F.cal.measurements(base.Q, base.phi_nom + np.r_[np.zeros(base.n), 3.1, np.zeros(base.n - 1)], base.setup)
    reason = F.reject(dataclasses.replace(base, y=tuple(map(tuple, np.round(far, 4)))))
    assert reason is not None
    with pytest.raises(ValueError, match="params"):
        run(Family.of(F), 0, params=twice)


def test_a_wrong_solution_fails_its_checks():
    params = accepted_draw(0, "base")
    sol = F.solve(params)
    # the transpose for the pseudoinverse: neither least squares nor minimum norm
    step = dataclasses.replace(sol.step, Dphi=sol.mistakes["transpose"].Dphi)
    wrong = dataclasses.replace(sol, result=dataclasses.replace(sol.result, step=step))
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert "step: least squares and minimum norm" in failed
    # the rank taken as P
    idf = dataclasses.replace(sol.result.identifiability, rank=params.setup.size)
    wrong = dataclasses.replace(sol, result=dataclasses.replace(sol.result, identifiability=idf))
    assert "rank vs an SVD of the finite-difference Phi" in {c.name for c in F.verify(params, wrong) if not c.passed}
    # an estimate stopped at the nominal parameters
    est = dataclasses.replace(sol.result.calibration, phi=params.phi_nom)
    wrong = dataclasses.replace(sol, result=dataclasses.replace(sol.result, calibration=est))
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert {"Gauss-Newton vs scipy least_squares", "estimate vs the true parameters"} <= failed
    bad = dataclasses.replace(Family.of(F), solve=lambda p: wrong)
    with pytest.raises(UnverifiedVariant):
        run(bad, 0, params=params)


def test_statement_gives_the_data_and_not_the_results(variants):
    for v in list(variants.values())[:12]:
        text, d = v.statement, v.data
        assert "give 4 significant digits" in text and "minimum-norm" in text and "evaluated at the nominal" in text
        assert r"\Delta\boldsymbol p = \boldsymbol p_{measured} - \boldsymbol p(\boldsymbol q;\boldsymbol\varphi_{nom})" in text
        assert "order of the table" in text and "the $p_x$ row first" in text
        for q, y in zip(d["configurations"], d["measured_positions"]):
            assert all(f"{x:.2f}" in text for x in q) and all(f"{x:.4f}" in text for x in y)
        for a in d["nominal"]["a"]:
            assert f"= {a:g}" in text
        assert ("noise-free" in text) == (d["noise"]["sigma_p"] == 0)
        dphi = next(a.value for a in v.answers if a.name == "Dphi")
        assert f"{dphi[0]:.4f}" not in text or abs(dphi[0]) < 1e-3
        assert not any("true" in key for key in d)      # the true parameters are not in the data


def test_figure_draws_the_arms_and_the_measurements(variants):
    from matplotlib.figure import Figure

    v = variants[0]
    fig = Figure()
    v.draw_figure(fig)
    ax = fig.axes[0]
    assert ax.get_legend() is not None and len(ax.lines) >= 3 * len(v.data["configurations"])
    assert "measured" in v.data["figure_alt"] and v.draw_figure.alt == v.data["figure_alt"]


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
