"""Family ex10 (Slotine-Li adaptive control): 50 verified variants, determinism, rejections, the answers
re-solved from the data with hand formulas, every typical mistake recomputed from its message's formula,
and wrong answers and wrong solutions that fail."""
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

from helpers.exercises import adaptive as F
from helpers.exercises.variant import Family, UnverifiedVariant, run
from helpers.grading.check import check
from practice_variants import generate_timed
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

SEEDS = range(50)
CHECKS = {"regressor identity (symbolic)", "Y a vs the energies' model", "coefficients a vs the energies' model",
          "Lyapunov proof (symbolic)", "V̇ at the instant by the closed loop", "simulated V non-increasing",
          "simulated tracking error falls", "rank of W by a second quadrature"}


@pytest.fixture(scope="module")
def variants():
    return generate_timed("ex10", SEEDS)


def answers_of(v):
    return {a.name: a for a in v.answers}


def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert (v.family, v.seed) == ("ex10", seed) and v.verified
        names = {c.name for c in v.checks}
        set_point = v.data["run"]["reference"] == "set point"
        assert names == CHECKS | ({"set point: the gravity torque at q_d is learned"} if set_point else set())
        ans = answers_of(v)
        common = {"qd_r", "s", "tau", "a_hat_dot", "V_dot_expr", "V_dot", "rank_W"}
        if v.data["kind"].startswith("pendulum"):
            p = 3 if v.data["kind"] == "pendulum_friction" else 2
            assert set(ans) == common | {f"a{l}" for l in range(1, p + 1)} | {f"Y1{l}" for l in range(1, p + 1)}
        else:
            assert set(ans) == common | {"a", "Y"}
        json.loads(v.dumps())


def test_the_draws_cover_the_family(variants):
    datas = [v.data for v in variants.values()]
    assert len({json.dumps(d, sort_keys=True) for d in datas}) >= 40
    kinds = Counter(d["kind"] for d in datas)
    assert set(kinds) == set(F.ad.KINDS), kinds
    assert {d["run"]["reference"] for d in datas} == {"set point", "sinusoids"}
    ranks = {(v.data["run"]["reference"], answers_of(v)["rank_W"].value) for v in variants.values()}
    assert ("sinusoids", 5.0) in ranks and ("set point", 0.0) in ranks and ("set point", 2.0) in ranks


# -------------------------------------------------------------------------------------------------
# The answers from the data alone: textbook formulas typed here
# -------------------------------------------------------------------------------------------------
def hand_a(kind, v):
    if kind.startswith("pendulum"):
        return np.array([v["I"] + v["m"] * v["d"] ** 2, v["m"] * v["d"] * v["g0"]] + ([v["F_v"]] if "F_v" in v else []))
    if kind.startswith("2R"):
        a = [v["I_1z"] + v["m1"] * v["d1"] ** 2 + v["I_2z"] + v["m2"] * (v["l1"] ** 2 + v["d2"] ** 2),
             v["m2"] * v["l1"] * v["d2"], v["I_2z"] + v["m2"] * v["d2"] ** 2]
        if kind == "2R_vertical":
            a += [v["g0"] * (v["m1"] * v["d1"] + v["m2"] * v["l1"]), v["g0"] * v["m2"] * v["d2"]]
        return np.array(a)
    return np.array([v["m1"] + v["m2"], v["m2"] * v["d_c2"], v["I_c2"] + v["m2"] * v["d_c2"] ** 2,
                     v["g0"] * (v["m1"] + v["m2"]), v["g0"] * v["m2"] * v["d_c2"]])


def hand_Y(kind, q, qd, v, w):
    """Y(q, qd, qd_r = v, qdd_r = w) of the textbooks."""
    if kind.startswith("pendulum"):
        return np.array([[w[0], math.sin(q[0])] + ([v[0]] if kind == "pendulum_friction" else [])])
    if kind.startswith("2R"):
        c1, c2, s2, c12 = math.cos(q[0]), math.cos(q[1]), math.sin(q[1]), math.cos(q[0] + q[1])
        Y = np.array([[w[0], c2 * (2 * w[0] + w[1]) - s2 * (qd[1] * v[0] + (qd[0] + qd[1]) * v[1]), w[1], c1, c12],
                      [0.0, c2 * w[0] + s2 * qd[0] * v[0], w[0] + w[1], 0.0, c12]])
        return Y if kind == "2R_vertical" else Y[:, :3]
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    return np.array([[w[0], s2 * qd[1] * v[1] - c2 * w[1], 0.0, -1.0, 0.0], [0.0, -c2 * w[0], w[1], 0.0, c2]])


def hand_MCg(kind, a, q, qd):
    """M, C (Christoffel), g of the printed models, in terms of a."""
    if kind.startswith("pendulum"):
        return np.array([[a[0]]]), np.zeros((1, 1)), np.array([a[1] * math.sin(q[0])])
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    if kind.startswith("2R"):
        M = np.array([[a[0] + 2 * a[1] * c2, a[2] + a[1] * c2], [a[2] + a[1] * c2, a[2]]])
        C = a[1] * s2 * np.array([[-qd[1], -(qd[0] + qd[1])], [qd[0], 0.0]])
        g = (np.array([a[3] * math.cos(q[0]) + a[4] * math.cos(q[0] + q[1]), a[4] * math.cos(q[0] + q[1])])
             if kind == "2R_vertical" else np.zeros(2))
        return M, C, g
    return (np.array([[a[0], -a[1] * c2], [-a[1] * c2, a[2]]]), np.array([[0.0, a[1] * s2 * qd[1]], [0.0, 0.0]]),
            np.array([-a[3], a[4] * c2]))


def instant(d):
    x = {k: np.array(d["instant"][k], dtype=float) for k in ("q", "qd", "q_d", "qd_d", "qdd_d", "a_hat")}
    g = d["gains"]
    return x, np.diag(g["Lambda"]), np.diag(g["K_D"]), np.diag(g["Gamma"])


def by_hand(kind, x, Lam, K, Gam, sign=1, Y_of=None):
    e, ed = sign * (x["q_d"] - x["q"]), sign * (x["qd_d"] - x["qd"])
    qd_r, qdd_r = x["qd_d"] + Lam @ e, x["qdd_d"] + Lam @ ed
    s = ed + Lam @ e
    Y = (Y_of or (lambda v, w: hand_Y(kind, x["q"], x["qd"], v, w)))(qd_r, qdd_r)
    return qd_r, s, Y, Y @ x["a_hat"] + K @ s, Gam @ Y.T @ s


def test_answers_from_the_data_alone(variants):
    for v in variants.values():
        d, ans = v.data, answers_of(v)
        kind, vals = d["kind"], d["parameters"]
        x, Lam, K, Gam = instant(d)
        a = hand_a(kind, vals)
        qd_r, s, Y, tau, a_hat_dot = by_hand(kind, x, Lam, K, Gam)
        assert np.allclose(s, qd_r - x["qd"])  # the stated convention s = qd_r - qd
        for name, want in (("qd_r", qd_r), ("s", s), ("tau", tau), ("a_hat_dot", a_hat_dot)):
            assert np.allclose(ans[name].value, want, rtol=1e-9, atol=1e-9), (v.seed, name)
        F_v = vals.get("F_v", 0.0)
        assert ans["V_dot"].value == pytest.approx(-(s @ K @ s + F_v * s @ s), rel=1e-9)
        # Y a = M qdd_r + C qd_r + g + F_v qd_r with the printed models
        M, C, g = hand_MCg(kind, a, x["q"], x["qd"])
        qdd_r = x["qdd_d"] + Lam @ (x["qd_d"] - x["qd"])
        assert np.allclose(Y @ a, M @ qdd_r + C @ qd_r + g + F_v * qd_r, atol=1e-9)
        if kind.startswith("pendulum"):
            for l, want in enumerate(a):
                point = ans[f"a{l + 1}"].points[0]
                assert ans[f"a{l + 1}"].values[0] == pytest.approx(hand_a(kind, point)[l], rel=1e-9)
            for l in range(len(a)):
                Yl = ans[f"Y1{l + 1}"]
                for point, value in zip(Yl.points, Yl.values):
                    want = hand_Y(kind, [point["q1"]], [point["qd1"]], [point["qd_r1"]], [point["qdd_r1"]])[0, l]
                    assert value == pytest.approx(want, abs=1e-9)
        else:
            assert np.allclose(ans["a"].value, a, rtol=1e-9)
            assert np.allclose(np.reshape(ans["Y"].value, Y.shape), Y, atol=1e-9)
        # Vdot: -s^T (K_D + F_v) s as an expression
        Ve = ans["V_dot_expr"]
        for point, value in zip(Ve.points, Ve.values):
            n = len(x["q"])
            want = -sum((point[f"K_D{i + 1}"] + point.get("F_v", 0.0)) * point[f"s{i + 1}"] ** 2 for i in range(n))
            assert value == pytest.approx(want, rel=1e-9, abs=1e-12)
        # the rank: a set point leaves the gravity columns Y(q_d, 0, 0, 0); sinusoids excite all p
        run_ = d["run"]
        if run_["reference"] == "set point":
            z = np.zeros(len(x["q"]))
            Yd = hand_Y(kind, run_["offset"], z, z, z)
            assert ans["rank_W"].value == np.linalg.matrix_rank(Yd, tol=1e-9)
        else:
            assert ans["rank_W"].value == len(a)


def test_every_mistake_recomputed_from_its_message(variants):
    """Each mistake's value from the formula its message states, typed here (hand regressors)."""
    seen = Counter()
    for v in variants.values():
        d = v.data
        kind = d["kind"]
        x, Lam, K, Gam = instant(d)
        q, qd = x["q"], x["qd"]
        a = hand_a(kind, d["parameters"])
        right = by_hand(kind, x, Lam, K, Gam)
        qd_r, s = right[0], right[1]
        Yw = hand_Y(kind, q, qd, qd, x["qdd_d"])                    # Y(q, qd, qd, qdd_d)
        flipped = by_hand(kind, x, Lam, K, Gam, sign=-1)             # e = q - q_d throughout
        qdd_r = x["qdd_d"] + Lam @ (x["qd_d"] - qd)

        def Y_C_qd(v_, w_):
            """Y' with Y' a = M w + C(q, qd) qd + g (+ F_v v): from the hand model, column by column."""
            cols = []
            for l in range(len(a)):
                unit = np.eye(len(a))[l]
                M, C, g = hand_MCg(kind, unit, q, qd)
                extra = v_ if (kind == "pendulum_friction" and l == 2) else 0.0 * v_
                cols.append(M @ w_ + C @ qd + g + extra)
            return np.column_stack(cols)

        Yc = Y_C_qd(qd_r, qdd_r)
        assert np.allclose(Yc @ a, hand_MCg(kind, a, q, qd)[0] @ qdd_r + hand_MCg(kind, a, q, qd)[1] @ qd
                           + hand_MCg(kind, a, q, qd)[2] + d["parameters"].get("F_v", 0.0) * qd_r)
        expected = {
            ("qd_r", "error_sign"): flipped[0],
            ("s", "error_sign"): flipped[1],
            ("tau", "Y_without_qd_r"): Yw @ x["a_hat"] + K @ s,
            ("tau", "no_damping"): right[2] @ x["a_hat"],
            ("tau", "error_sign"): flipped[3],
            ("tau", "C_times_qd"): Yc @ x["a_hat"] + K @ s,
            ("a_hat_dot", "update_sign"): -right[4],
            ("a_hat_dot", "Y_without_qd_r"): Gam @ Yw.T @ s,
            ("a_hat_dot", "error_sign"): flipped[4],
            ("a_hat_dot", "C_times_qd"): Gam @ Yc.T @ s,
            ("Y", "Y_without_qd_r"): Yw, ("Y", "error_sign"): flipped[2], ("Y", "C_times_qd"): Yc,
        }
        for answer in v.answers:
            for m in answer.mistakes:
                seen[(answer.name, m.name)] += 1
                if answer.kind == "expression":  # Y13 with qd for qd_r
                    assert (answer.name, m.name) == ("Y13", "Y_without_qd_r")
                    assert m.values == tuple(p["qd1"] for p in answer.points)
                    continue
                assert np.allclose(np.ravel(m.value), np.ravel(expected[(answer.name, m.name)]), atol=1e-9), \
                    (v.seed, answer.name, m.name)
    for key in [("tau", "no_damping"), ("a_hat_dot", "update_sign"), ("tau", "Y_without_qd_r"), ("s", "error_sign"),
                ("tau", "C_times_qd"), ("Y", "error_sign")]:
        assert seen[key] >= 10, key


def test_the_checker_takes_the_answers_and_names_the_mistakes(variants):
    for v in variants.values():
        assert sum(len(a.mistakes) for a in v.answers) >= 5
        for a in v.answers:
            if a.kind == "expression":
                assert check(a, a.expression).correct, (v.seed, a.name)
                continue
            assert check(a, ", ".join(f"{x:.8g}" for x in np.ravel(a.value))).correct
            for m in a.mistakes:
                typed = ", ".join(f"{x:.10e}" for x in np.ravel(m.value))
                feedback = check(a, typed)
                assert not feedback.correct, (v.seed, a.name, m.name)


def test_a_wrong_answer_fails_its_check(variants):
    v = next(v for v in variants.values() if v.data["kind"] == "pendulum_friction")
    ans = answers_of(v)
    assert not check(ans["a1"], "I").correct  # the parallel-axis term forgotten
    assert check(ans["a1"], "I + m*d^2").correct and check(ans["a2"], "m g0 d").correct
    assert check(ans["V_dot_expr"], "-(K_D1 + F_v) s1^2").correct
    assert not check(ans["V_dot_expr"], "-K_D1 s1^2").correct
    tau = ans["tau"]
    assert not check(tau, ", ".join(f"{x * 1.01:.6f}" for x in tau.value)).correct
    assert not check(ans["rank_W"], "2").correct


def test_same_seed_gives_identical_bytes_in_this_and_another_process(variants):
    first = variants[4].dumps()
    env = dict(os.environ, PYTHONHASHSEED="777")
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex10', 4).dumps())"
    again = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    assert again == first
    assert json.loads(first)["data"]["instant"]["q"]


def test_rejected_draws_are_counted_and_explained():
    """Every rejection over the 50 seeds' draw sequences has a documented reason (2 in the first 40
    seeds when this was written: a set point with a vanishing gravity column)."""
    kinds = {"small s": "nothing to adapt", "set point column": "nearly vanish", "weak": "excite weakly"}
    counts = Counter()
    for seed in SEEDS:
        rng = np.random.default_rng(seed)
        while (reason := F.reject(F.draw(rng))) is not None:
            kind = [k for k, text in kinds.items() if text in reason]
            assert len(kind) == 1, reason
            counts[kind[0]] += 1
    print("\nex10 rejections over 50 seeds:", dict(counts))
    assert sum(counts.values()) < 50


def accepted_draw(seed: int, kind: str | None = None):
    rng = np.random.default_rng(seed)
    for _ in range(500):
        params = F.draw(rng)
        if F.reject(params) is None and (kind is None or params.kind == kind):
            return params
    raise AssertionError(f"no accepted draw for seed {seed}")


def test_degenerate_draws_are_rejected_with_a_reason():
    base = accepted_draw(0, "pendulum")
    still = dataclasses.replace(base, qd=base.qd_d, q=base.q_d)  # e = ed = 0: s = 0
    assert "nothing to adapt" in F.reject(still)
    flat = dataclasses.replace(base, offset=(0.02,), amplitudes=((),), omegas=())  # sin q_d ~ 0
    assert "nearly vanish" in F.reject(flat)
    with pytest.raises(ValueError, match="params"):
        run(Family.of(F), 0, params=still)


def test_a_wrong_solution_fails_its_checks():
    params = accepted_draw(1, "2R_vertical")
    sol = F.solve(params)
    no_damping = sol.mistakes["no_damping"]
    wrong = dataclasses.replace(sol, step=dataclasses.replace(sol.step, tau=no_damping.tau))
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert "V̇ at the instant by the closed loop" in failed
    wrong = dataclasses.replace(sol, step=dataclasses.replace(sol.step, a_hat_dot=-sol.step.a_hat_dot))
    assert "V̇ at the instant by the closed loop" in {c.name for c in F.verify(params, wrong) if not c.passed}
    wrong = dataclasses.replace(sol, a=sol.a * np.array([1.0, 1.0, 1.0, 1.1, 1.0]))
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert {"Y a vs the energies' model", "coefficients a vs the energies' model"} <= failed
    bad = dataclasses.replace(Family.of(F), solve=lambda p: wrong)
    with pytest.raises(UnverifiedVariant):
        run(bad, 0, params=params)


def test_statement_gives_the_convention_and_the_data(variants):
    for v in list(variants.values())[:15]:
        text = v.statement
        assert r"\boldsymbol e = \boldsymbol q_d - \boldsymbol q" in text and "give 4 significant digits" in text
        assert r"\boldsymbol s = \dot{\boldsymbol q}_r - \dot{\boldsymbol q}" in text
        # every decimal of the statement is a number of the data (or g0, or the dimensions)
        flat = []

        def walk(x):
            if isinstance(x, dict):
                for y in x.values():
                    walk(y)
            elif isinstance(x, (list, tuple)):
                for y in x:
                    walk(y)
            elif isinstance(x, (int, float)) and not isinstance(x, bool):
                flat.append(float(x))
        walk(v.data)
        for token in re.findall(r"(?<![\w_{])-?\d+\.\d+", text):
            assert any(abs(float(token) - y) < 1e-9 for y in flat), (v.seed, token)
        # the statement does not give the results
        tau = answers_of(v)["tau"].value
        assert f"{tau[0]:.4f}" not in text


def test_figure_draws_the_reference(variants):
    from matplotlib.figure import Figure

    for seed in (0, 1):
        v = variants[seed]
        fig = Figure()
        v.draw_figure(fig)
        ax = fig.axes[0]
        assert len(ax.lines) == 2 * len(v.data["instant"]["q"]) and ax.get_legend() is not None
        assert v.draw_figure.alt == v.data["figure_alt"] and "q_d(t)" in v.data["figure_alt"]


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
