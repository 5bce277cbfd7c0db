"""Family ex6 (minimum time scaling under torque bounds): 50 verified variants, rejections, determinism,
typical mistakes, a wrong answer and a wrong solution caught."""
import collections
import dataclasses
import json
import os
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest

from helpers.grading.check import check
from helpers.exercises import fault
from helpers.exercises import time_scaling as F
from helpers.exercises.variant import Family, MAX_DRAWS, UnverifiedVariant, run
from helpers.robots.pinocchio_model import PinocchioBuilder
from practice_variants import generate_timed
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

SEEDS = range(50)
NAMES = ["tau_0", "tau_quarter", "tau_half", "T_star", "joint", "t_star", "tau_star"]


@pytest.fixture(scope="module")
def variants():
    return generate_timed("ex6", SEEDS)


def _answers(v):
    return {a.name: a for a in v.answers}


def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert (v.family, v.seed) == ("ex6", seed) and v.verified and len(v.checks) == 4
        answers = _answers(v)
        assert [a.name for a in v.answers] == NAMES
        i = int(answers["joint"].value) - 1
        # tau_i*(t*) = +-tau_max,i*, and t* lies in [0, T*]
        assert abs(answers["tau_star"].value[i]) == pytest.approx(v.data["tau_max"][i], rel=1e-9)
        assert 0.0 <= answers["t_star"].value <= answers["T_star"].value
        assert sum(len(a.mistakes) for a in v.answers) >= 3
        touch = next(c for c in v.checks if c.name == "binding joint touches its bound at t*")
        assert touch.error <= 1e-6
        json.loads(v.dumps())


def test_the_draws_cover_the_family(variants):
    datas = [v.data for v in variants.values()]
    assert len({json.dumps(d, sort_keys=True) for d in datas}) >= 40
    assert {d["robot"] for d in datas} == {"RR", "RP"}
    assert {d["plane"] for d in datas} == {"vertical", "horizontal"}
    assert {d["trajectory"]["law"] for d in datas} == {"cubic", "quintic"}
    joints = {int(_answers(v)["joint"].value) for v in variants.values()}
    assert joints == {1, 2}
    titles = {v.title for v in variants.values()}
    assert len(titles) >= 6  # robot, law and plane named in the title


def _gravity_torque(params):
    """max_s |g_i(q(s))| by Pinocchio's generalized gravity (not the family's model)."""
    S = fault.structure(params.kinds)
    model = PinocchioBuilder(S.table, list(S.links), S.params).model(list(params.values))
    model.gravity = pin.Motion(np.array([0.0, -params.g0, 0.0]) if params.gravity else np.zeros(3), np.zeros(3))
    data = model.createData()
    s = np.linspace(0.0, 1.0, 2001)
    q = np.array(params.q_start) + np.multiply.outer(3 * s**2 - 2 * s**3, np.subtract(params.q_end, params.q_start))
    return np.abs([pin.computeGeneralizedGravity(model, data, x) for x in q]).max(axis=0)


def test_rejected_draws_are_counted_and_explained():
    counts = collections.Counter()
    for seed in SEEDS:
        rng = np.random.default_rng(seed)
        for _ in range(MAX_DRAWS):
            params = F.draw(rng)
            reason = F.reject(params)
            if reason is None:
                break
            kind = next(k for k in ("moves by less", "gravity alone", "ambiguous binding joint", "ambiguous instant", "T*/T")
                        if k in reason)
            counts[kind] += 1
            if kind == "gravity alone":  # the path's p(s) does not change max |g|: any timing law visits the same q
                ratio = _gravity_torque(params) / np.array(params.tau_max)
                assert ratio.max() >= 1 - 1e-9, reason
    print("\nex6 rejections over 50 seeds:", dict(counts))
    assert counts["gravity alone"] >= 1 and sum(counts.values()) >= 5


def test_same_seed_gives_identical_bytes_in_this_and_another_process(variants):
    first = variants[4].dumps()
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex6', 4).dumps())"
    env = dict(os.environ, PYTHONHASHSEED="777")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    assert out == first


def test_a_wrong_answer_fails_and_a_typical_mistake_is_named(variants):
    v = variants[2]
    answers = _answers(v)
    T = answers["T_star"]
    assert check(T, repr(T.value)).correct
    assert not check(T, repr(T.value * 1.01)).correct
    assert not check(answers["joint"], str(3 - int(answers["joint"].value))).correct
    nominal = next(m for m in T.mistakes if m.name == "nominal_T")
    assert nominal.value == v.data["trajectory"]["T"]
    feedback = check(T, repr(nominal.value))
    assert not feedback.correct


def test_the_mistake_of_dropping_gravity_is_the_minimum_duration_without_gravity(variants):
    """For a vertical-plane variant, the 'gravity dropped' T* equals T* of the same problem in a horizontal plane."""
    for v in variants.values():
        if v.data["plane"] != "vertical":
            continue
        T = _answers(v)["T_star"]
        dropped = next((m for m in T.mistakes if m.name == "gravity_dropped"), None)
        if dropped is None:
            continue
        params = _params(v)
        flat = F.solve(dataclasses.replace(params, gravity=None)).scaling.T_star
        assert dropped.value == pytest.approx(flat, rel=1e-9)
        break
    else:
        pytest.fail("no vertical variant with the mistake")


def _params(v) -> F.Params:
    """The statement's data alone, back into Params (anyone can re-solve from answers.json)."""
    d, S = v.data, None
    S = fault.structure(d["robot"])
    t = d["trajectory"]
    return F.Params(d["robot"], d["gravity"], tuple(d["values"][s.name] for s in S.params), tuple(t["q_start"]),
                    tuple(t["q_end"]), t["law"], t["T"], tuple(d["tau_max"]), d["g0"] or 9.81)


def test_the_data_alone_re_solve_the_variant_by_bisection(variants):
    for seed in (0, 7, 13):
        v = variants[seed]
        T_bis, _ = F.Reference(_params(v)).bisection()
        assert T_bis == pytest.approx(_answers(v)["T_star"].value, rel=1e-4)


def test_a_wrong_solution_fails_its_checks():
    params = F.draw(np.random.default_rng(3))
    while F.reject(params):
        params = F.draw(np.random.default_rng(4))
    sol = F.solve(params)
    sc = sol.scaling
    wrong = dataclasses.replace(sol, scaling=dataclasses.replace(sc, T_star=sc.T_star * 1.01))
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert {"T* vs a bisection on T", "binding joint touches its bound at t*"} <= failed
    bad = dataclasses.replace(Family.of(F), solve=lambda p: wrong)
    with pytest.raises(UnverifiedVariant):
        run(bad, 3, params=params)


def test_params_are_checked():
    good = F.draw(np.random.default_rng(0))
    with pytest.raises(ValueError, match="kinds"):
        dataclasses.replace(good, kinds="PP")
    with pytest.raises(ValueError, match="law"):
        dataclasses.replace(good, law="linear")
    with pytest.raises(ValueError, match="^T must be > 0"):
        dataclasses.replace(good, T=0.0)
    with pytest.raises(ValueError, match="gravity"):
        dataclasses.replace(good, gravity="+x0")


def test_the_figure_draws_both_configurations_with_its_alt(variants):
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    for seed in (0, 1):
        v = variants[seed]
        fig = Figure()
        v.draw_figure(fig)
        assert len(fig.axes) == 1 and len(fig.axes[0].lines) >= 4
        alt = v.data["figure_alt"]
        assert v.data["robot"] in alt and "start configuration" in alt and "end configuration" in alt


def _rnea_terms(params: F.Params, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """a(s) and g(s) from Pinocchio's RNEA, on the path typed here: g = RNEA(q, 0, 0) and
    a = RNEA(q, q', q'') - g (the torque of duration T = 1 without gravity), q' = dq/ds."""
    if params.law == "cubic":
        p, dp, ddp = 3 * s**2 - 2 * s**3, 6 * s - 6 * s**2, 6 - 12 * s
    else:
        p, dp, ddp = 10 * s**3 - 15 * s**4 + 6 * s**5, 30 * s**2 - 60 * s**3 + 30 * s**4, 60 * s - 180 * s**2 + 120 * s**3
    ref = F.Reference(params)
    q0, dq = np.array(params.q_start), np.subtract(params.q_end, params.q_start)
    zero = np.zeros(2)
    g = np.array([pin.rnea(ref.model, ref.data, q0 + pk * dq, zero, zero) for pk in p])
    full = np.array([pin.rnea(ref.model, ref.data, q0 + pk * dq, dpk * dq, ddpk * dq) for pk, dpk, ddpk in zip(p, dp, ddp)])
    return full - g, g


def _mistake_formulas(v) -> dict[tuple[str, str], object]:
    """Each ex6 mistake's value, from the formula its message states, with a and g from RNEA (max over s
    on a grid of 20001 samples of [0, 1], the largest refined by a parabola through its neighbours)."""
    params, answers = _params(v), _answers(v)
    T, tau_max = params.T, np.array(params.tau_max)
    T_star, t_star = answers["T_star"].value, answers["t_star"].value
    s_star = t_star / T_star
    s = np.linspace(0.0, 1.0, 20001)
    a, g = _rnea_terms(params, s)

    def peak(values):                                         # (max over s and joints, joint)
        joint = int(np.argmax(values.max(axis=0)))
        col, k = values[:, joint], int(np.argmax(values[:, joint]))
        if 0 < k < len(col) - 1:                              # the vertex of the parabola through 3 samples
            l, m, r = col[k - 1:k + 2]
            if l - 2 * m + r < 0:
                return m - (r - l) ** 2 / (8 * (l - 2 * m + r)), joint
        return col[k], joint

    out = {}
    for name, s_k in zip(("tau_0", "tau_quarter", "tau_half"), F.SAMPLES):
        a_k, g_k = _rnea_terms(params, np.array([s_k]))
        out[(name, "scaled_by_T")] = a_k[0] / T + g_k[0]               # "divided by T, not T²"
        out[(name, "gravity_dropped")] = a_k[0] / T ** 2                # "gravity is missing"
        out[(name, "gravity_scaled")] = (a_k[0] + g_k[0]) / T ** 2      # "gravity is divided by T² too"
    no_g = peak(np.sqrt(np.abs(a) / tau_max))                           # "|a_i| / τ_max,i"
    linear = peak(np.abs(a) / (tau_max - np.sign(a) * g))               # "as if τ = a/T + g"
    nominal = peak(np.abs(a / T ** 2 + g) / tau_max)                    # max|τ_i|/τ_max,i at the nominal T
    out[("T_star", "gravity_dropped")] = no_g[0]
    out[("T_star", "linear_in_T")] = linear[0]
    out[("T_star", "all_scaled")] = T * np.sqrt(nominal[0])             # "T' = T √(max|τ_i|/τ_max,i)"
    out[("T_star", "nominal_T")] = T
    out[("joint", "gravity_dropped")] = no_g[1] + 1
    out[("joint", "all_scaled")] = nominal[1] + 1                       # "the largest ratio ... at the nominal T"
    out[("t_star", "nominal_time")] = s_star * T                        # "s* T"
    out[("t_star", "normalized")] = s_star                              # "s* = t*/T*"
    a_s, g_s = _rnea_terms(params, np.array([s_star]))
    out[("tau_star", "nominal_duration")] = a_s[0] / T ** 2 + g_s[0]    # "τ at s* on the nominal motion"
    out[("tau_star", "gravity_dropped")] = a_s[0] / T_star ** 2         # "a(s*)/T*²"
    return out


def test_every_mistake_is_the_formula_its_message_states(variants):
    """Over ten seeds or more (until every mistake has been stored once: one that coincides with the
    right answer is dropped), each stored mistake value of every ex6 answer equals the wrong formula
    that its message names, computed here from Pinocchio's RNEA (not the library's time scaling)."""
    seen, expected = set(), {}
    for seed in SEEDS:
        if seed >= 10 and seen == set(expected):
            break
        v = variants[seed]
        expected = _mistake_formulas(v)
        for a in v.answers:
            for m in a.mistakes:
                assert (a.name, m.name) in expected, f"seed {seed}: {a.name}.{m.name} has no formula in this test"
                want = np.atleast_1d(np.asarray(expected[(a.name, m.name)], dtype=float))
                got = np.atleast_1d(np.asarray(m.value, dtype=float))
                assert got == pytest.approx(want, rel=1e-6, abs=1e-9), (seed, a.name, m.name, m.message)
                seen.add((a.name, m.name))
    assert seen == set(expected), f"never stored over these seeds: {sorted(set(expected) - seen)}"


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
