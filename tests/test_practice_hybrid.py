"""Family ex14 (hybrid force/velocity control on a straight surface): 50 verified variants, determinism,
rejections, every typical mistake recomputed from its message's formula, wrong answers and wrong solutions
that fail, a statement that fixes the conventions and a data dict that holds its numbers."""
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

from helpers.exercises import hybrid as F
from helpers.exercises.variant import Family, UnverifiedVariant, run
from helpers.grading.check import check
from practice_variants import generate_timed
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

SEEDS = range(50)
ANSWERS = {"t", "n", "J_t", "qd", "tau", "f_ss"}
CHECKS = {"directions vs the line's geometry", "J_t vs finite differences", "command recomputed in frame 0",
          "gravity vs Pinocchio", "simulated sliding speed and force", "simulated misaligned frame vs the closed form"}


@pytest.fixture(scope="module")
def variants():
    return generate_timed("ex14", SEEDS)


def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert (v.family, v.seed) == ("ex14", seed) and v.verified
        assert {c.name for c in v.checks} == CHECKS and {a.name for a in v.answers} == ANSWERS
        json.loads(v.dumps())
        for c in v.checks:
            assert c.error <= c.bound, (seed, c.name)


def test_the_draws_cover_the_family(variants):
    datas = [v.data for v in variants.values()]
    assert len({json.dumps(d, sort_keys=True) for d in datas}) >= 40
    assert len({v.title for v in variants.values()}) >= 40
    assert {d["plane"] for d in datas} == {"vertical", "horizontal"}
    assert {d["surface"]["given"] for d in datas} == {"points", "angle"}
    assert {d["elbow"] for d in datas} == {1, -1}
    assert {math.copysign(1, d["task"]["v_t"]) for d in datas} == {1, -1}
    assert {math.copysign(1, d["controller"]["delta_deg"]) for d in datas} == {1, -1}
    errors = [next(a.value for a in v.answers if a.name == "f_ss") - v.data["task"]["f_n"] for v in variants.values()]
    assert min(errors) < 0 < max(errors)  # the misalignment presses harder in some, less in others
    # the surface is never within 15 deg of x0's direction (J vs J_t, R_t vs R_t^T would coincide)
    for v in variants.values():
        t = next(a.value for a in v.answers if a.name == "t")
        assert abs(t[1]) >= math.sin(math.radians(15)) - 1e-12


def _by_hand(d):
    """t, n, J, J_t, R_t, g, qd, tau, f_ss from the data alone, with the textbook formulas (no library call)."""
    s = d["surface"]
    if s["given"] == "points":
        a, b = np.array(s["p_a"]), np.array(s["p_b"])
    else:
        a = np.array(s["o"])
        b = a + [math.cos(math.radians(s["beta_deg"])), math.sin(math.radians(s["beta_deg"]))]
    u = (b - a) / np.linalg.norm(b - a)
    n = np.array([-u[1], u[0]])
    if n @ (np.zeros(2) - a) < 0:
        n = -n
    t = np.array([n[1], -n[0]])
    R = np.column_stack([t, n])
    (q1, q2), (l1, l2) = d["q"], d["link_lengths"]
    s1, s12, c1, c12 = math.sin(q1), math.sin(q1 + q2), math.cos(q1), math.cos(q1 + q2)
    J = np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])
    if d["plane"] == "vertical":
        a4, a5 = d["gravity_coefficients"]
        g = np.array([a4 * c1 + a5 * c12, a5 * c12])
    else:
        g = np.zeros(2)
    v, f = d["task"]["v_t"], d["task"]["f_n"]
    c = d["controller"]
    dl = math.radians(c["delta_deg"])
    f_ss = f / math.cos(dl) + c["k_d"] / c["k_f"] * v * math.sin(dl) / math.cos(dl) ** 2
    return dict(t=t, n=n, R=R, J=J, J_t=R.T @ J, g=g, v=v, f=f, delta=dl, c=c,
                qd=np.linalg.solve(J, v * t), tau=J.T @ (f * n) + g, f_ss=f_ss)


def test_answers_from_the_data_alone(variants):
    for v in variants.values():
        h, ans = _by_hand(v.data), {a.name: a for a in v.answers}
        for name in ("t", "n", "qd", "tau"):
            assert np.allclose(ans[name].value, h[name], rtol=1e-6, atol=1e-5), (v.seed, name)
        assert np.allclose(np.reshape(ans["J_t"].value, (2, 2)), h["J_t"], rtol=1e-6, atol=1e-6)
        assert ans["f_ss"].value == pytest.approx(h["f_ss"], rel=1e-9)
        assert ans["J_t"].shape == (2, 2)


def _mistake_by_hand(h, answer, name, vertical):
    """Each mistake's value from the formula its message states, by hand."""
    J, J_t, R, t, n, g, v, f = h["J"], h["J_t"], h["R"], h["t"], h["n"], h["g"], h["v"], h["f"]
    c, dl = h["c"], h["delta"]
    R_wrong = np.column_stack([-n, t])            # t' = -n, n' = t
    table = {
        ("t", "reversed"): -t, ("t", "normal"): n, ("n", "into_wall"): -n, ("n", "tangent"): t,
        ("J_t", "base"): J, ("J_t", "rotation"): R @ J, ("J_t", "n_as_t"): R_wrong.T @ J,
        ("qd", "swapped"): np.linalg.solve(J_t, [0.0, v]),
        ("qd", "base_jacobian"): np.linalg.solve(J, [v, 0.0]),
        ("qd", "n_as_t"): -v * np.linalg.solve(J, n),
        ("qd", "rotation"): v * np.linalg.solve(J, [t[0], -t[1]]),
        ("tau", "swapped"): J_t.T @ [f, 0.0] + g,
        ("tau", "base_jacobian"): J.T @ [0.0, f] + g,
        ("tau", "inverse"): np.linalg.solve(J_t, [0.0, f]) + g,
        ("tau", "force_sign"): -J_t.T @ [0.0, f] + g,
        ("tau", "n_as_t"): f * J.T @ t + g,
        ("tau", "rotation"): J.T @ R.T @ [0.0, f] + g,
        ("tau", "no_gravity"): J_t.T @ [0.0, f],
        ("f_ss", "no_error"): f,
        ("f_ss", "no_damping"): f / math.cos(dl),
        ("f_ss", "delta_sign"): f / math.cos(dl) - c["k_d"] / c["k_f"] * v * math.sin(dl) / math.cos(dl) ** 2,
    }
    assert vertical or name != "no_gravity"
    return np.ravel(table[(answer, name)])


def test_every_mistake_is_its_messages_formula_and_the_checker_names_it(variants):
    names = Counter()
    for v in variants.values():
        h = _by_hand(v.data)
        assert sum(len(a.mistakes) for a in v.answers) >= 10
        for a in v.answers:
            assert check(a, ", ".join(f"{x:.8g}" for x in np.ravel(a.value))).correct
            for m in a.mistakes:
                names[(a.name, m.name)] += 1
                assert np.allclose(np.ravel(m.value), _mistake_by_hand(h, a.name, m.name, v.data["plane"] == "vertical"),
                                   rtol=1e-7, atol=1e-9), (v.seed, a.name, m.name)
                typed = ", ".join(f"{x:.10e}" for x in np.ravel(m.value))
                assert not check(a, typed).correct, (v.seed, a.name, m.name)
    for expected in (("t", "reversed"), ("n", "into_wall"), ("J_t", "base"), ("J_t", "rotation"), ("qd", "swapped"),
                     ("qd", "base_jacobian"), ("qd", "rotation"), ("tau", "inverse"), ("tau", "force_sign"),
                     ("tau", "base_jacobian"), ("f_ss", "no_error"), ("f_ss", "no_damping")):
        assert names[expected] >= 40, (expected, names[expected])


def test_a_wrong_answer_fails_its_check(variants):
    v = variants[3]
    tau = next(a for a in v.answers if a.name == "tau")
    wrong = np.array(tau.value) * [1.01, 1.0]
    assert not check(tau, ", ".join(f"{x:.6f}" for x in wrong)).correct
    f_ss = next(a for a in v.answers if a.name == "f_ss")
    assert not check(f_ss, f"{f_ss.value * 1.005:.6f}").correct
    assert check(f_ss, f"{f_ss.value:.4g}").correct   # 4 significant digits, as the statement asks


def test_same_seed_gives_identical_bytes_in_this_and_another_process(variants):
    first = variants[4].dumps()
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex14', 4).dumps())"
    env = dict(os.environ, PYTHONHASHSEED="777")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    assert out == first


def test_rejected_draws_are_counted_and_explained():
    """Over the 50 seeds' draw sequences every rejection has one of the documented reasons; the counts
    (3 when this was written: 2 controllers that barely keep contact, 1 line rounded to within 15 deg of x0)
    are printed."""
    kinds = {"workspace": "leaves the workspace", "singularity": "too close to the singularity",
             "elbow": "the elbow is inside the wall", "base": "the base is within", "flat": "within 15 deg",
             "off": "does not put the end effector", "start": "leave the surface at the start",
             "contact": "barely keeps contact", "small": "does not show at 3 significant digits"}
    counts = Counter()
    for seed in SEEDS:
        rng = np.random.default_rng(seed)
        while (reason := F.reject(F.draw(rng))) is not None:
            kind = [k for k, text in kinds.items() if text in reason]
            assert len(kind) == 1, reason
            counts[kind[0]] += 1
    print("\nex14 rejections over 50 seeds:", dict(counts))
    assert sum(counts.values()) < 50


def accepted_draw(seed: int):
    rng = np.random.default_rng(seed)
    for _ in range(200):
        params = F.draw(rng)
        if F.reject(params) is None:
            return params
    raise AssertionError(f"no accepted draw for seed {seed}")


def test_degenerate_draws_are_rejected_with_a_reason():
    base = accepted_draw(0)
    assert "singularity" in F.reject(dataclasses.replace(base, q=(base.q[0], 0.05)))
    flat = dataclasses.replace(base, given="angle", p_a=(0.0, -0.8), p_b=None, beta_deg=5.0)
    assert "within 15 deg" in F.reject(flat)
    lost = dataclasses.replace(base, delta_deg=math.copysign(40.0, base.v_t), f_n=-1.0)
    assert any(text in F.reject(lost) for text in ("barely keeps contact", "leave the surface at the start"))
    tiny = dataclasses.replace(base, delta_deg=0.01, k_d=1.0)
    assert F.reject(tiny) is not None
    with pytest.raises(ValueError, match="params"):
        run(Family.of(F), 0, params=dataclasses.replace(base, q=(base.q[0], 0.05)))


def test_a_wrong_solution_fails_its_checks():
    params = accepted_draw(0)
    sol = F.solve(params)
    # J used for J_t and the force sign flipped: the Jacobian, the command and nothing else
    wrong = dataclasses.replace(sol, J_t=sol.hybrid.J, tau=sol.tau - 2 * sol.hybrid.tau_force)
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert failed == {"J_t vs finite differences", "command recomputed in frame 0"}
    # -t (a left-handed frame) and the misaligned force without its damping term
    wrong = dataclasses.replace(sol, t=-sol.t, f_ss=sol.f_ss * 1.01)
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert {"directions vs the line's geometry", "simulated misaligned frame vs the closed form"} <= failed
    bad = dataclasses.replace(Family.of(F), solve=lambda p: wrong)
    with pytest.raises(UnverifiedVariant):
        run(bad, 0, params=params)


def test_statement_fixes_the_conventions_and_gives_no_result(variants):
    for v in list(variants.values())[:10]:
        text = v.statement
        assert "give 4 significant digits" in text
        assert "the robot applies on the surface" in text and "f_n < 0" in text
        assert f"f_n = {v.data['task']['f_n']:g}$ N" in text and f"with {-v.data['task']['f_n']:g} N" in text
        assert "toward the robot" in text and "turned by $+90^\\circ$" in text
        assert "misaligned" in text and f"\\delta = {v.data['controller']['delta_deg']:g}^\\circ" in text
        f_ss = next(a.value for a in v.answers if a.name == "f_ss")
        assert f"{f_ss:.4f}" not in text and f"{f_ss:.3f}" not in text


def _numbers(value):
    if isinstance(value, dict):
        for x in value.values():
            yield from _numbers(x)
    elif isinstance(value, (list, tuple)):
        for x in value:
            yield from _numbers(x)
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        yield float(value)


def test_the_data_hold_every_number_of_the_statement(variants):
    """Every number the statement prints (LaTeX indices, the questions' numbers, the frame's 90 deg and the
    constants 0, 1, 2 of the formulas aside) is a number of the data, or its magnitude."""
    constants = {0.0, 1.0, 2.0, 90.0, 9.81}
    for v in variants.values():
        known = set(_numbers(v.data)) | constants
        text = re.sub(r"_\{[^}]*\}|_[0-9]|\^[0-9]|[lqmacs]_[0-9]|\\mathrm\{diag\}\([01], [01]\)", "", v.statement)
        text = re.sub(r"(?m)^\d+\. |question \d|4 significant", "", text.replace("D-H", ""))
        for token in re.findall(r"-?\d+(?:\.\d+)?", text):
            x = float(token)
            assert any(math.isclose(abs(x), abs(k), rel_tol=1e-9, abs_tol=5e-7) for k in known), (v.seed, token)


def test_figure_draws_the_arm_the_surface_and_the_frames(variants):
    from matplotlib.figure import Figure

    for seed in (0, 3):
        v = variants[seed]
        fig = Figure()
        v.draw_figure(fig)
        ax = fig.axes[0]
        assert len(ax.patches) >= 1 and ax.get_legend() is not None
        assert {"$t$", "$n$", "$t'$", "$n'$"} <= {t.get_text() for t in ax.texts}
        assert "t (along the surface)" in v.data["figure_alt"] and v.draw_figure.alt == v.data["figure_alt"]


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
