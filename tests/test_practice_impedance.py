"""Family ex8 (Cartesian impedance control in contact): 50 verified variants, determinism, rejections,
typical mistakes, and wrong answers and wrong solutions that fail."""
import dataclasses
import json
import math
import os
import subprocess
import sys
from collections import Counter

import numpy as np
import pytest

from helpers.grading.check import check
from helpers.exercises import impedance as F
from helpers.exercises.variant import Family, UnverifiedVariant, run
from practice_variants import generate_timed
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

SEEDS = range(50)
ANSWERS = {"Lambda", "tau_force", "tau_no_force", "zeta", "d_crit", "x_ss", "F_ss"}


@pytest.fixture(scope="module")
def variants():
    return generate_timed("ex8", SEEDS)


def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert (v.family, v.seed) == ("ex8", seed) and v.verified and len(v.checks) == 7
        assert {a.name for a in v.answers} == ANSWERS
        json.loads(v.dumps())
        run_check = next(c for c in v.checks if c.name == "simulated rest position and force")
        assert run_check.error <= 1e-6
        fit = next(c for c in v.checks if c.name == "fitted double root")
        assert fit.error <= 1e-4


def test_the_draws_cover_the_family(variants):
    datas = [v.data for v in variants.values()]
    assert len({json.dumps(d, sort_keys=True) for d in datas}) >= 40
    assert {d["plane"] for d in datas} == {"vertical", "horizontal"}
    assert {(d["wall"]["normal_axis"], d["wall"]["side"]) for d in datas} == {("x0", 1), ("x0", -1), ("y0", 1), ("y0", -1)}
    assert {d["elbow"] for d in datas} == {1, -1}
    zetas = [next(a.value for a in v.answers if a.name == "zeta") for v in variants.values()]
    assert min(zetas) < 1 < max(zetas)  # under- and overdamped given D_d both occur
    assert len({v.title for v in variants.values()}) >= 40  # titles name the wall and the plane


def test_answers_from_the_data_alone(variants):
    """Re-solve the numbers asked from the stored data with the textbook formulas, no library call."""
    for v in variants.values():
        d, ans = v.data, {a.name: a for a in v.answers}
        wall, ctrl = d["wall"], d["controller"]
        n = 0 if wall["normal_axis"] == "x0" else 1
        k_d, k_e, m_d = ctrl["K_d"][n], wall["k_e"], ctrl["M_d"][n]
        x_d, x_e = ctrl["p_d"][n], wall["x_e"]
        x_ss = (k_d * x_d + k_e * x_e) / (k_d + k_e)
        assert ans["x_ss"].value[n] == pytest.approx(x_ss, abs=1e-12)
        assert ans["x_ss"].value[1 - n] == pytest.approx(ctrl["p_d"][1 - n], abs=1e-12)
        assert ans["F_ss"].value[n] == pytest.approx(-k_d * k_e / (k_d + k_e) * (x_d - x_e), rel=1e-12)
        assert ans["d_crit"].value == pytest.approx(2 * math.sqrt(m_d * (k_d + k_e)), rel=1e-12)
        assert ans["zeta"].value == pytest.approx(ctrl["D_d"][n] / (2 * math.sqrt(m_d * (k_d + k_e))), rel=1e-12)
        # Lambda from the printed coefficients: J^-T M J^-1
        a1, a2, a3, _, _ = d["dynamic_coefficients"]
        (q1, q2), (l1, l2) = d["instant"]["q"], d["link_lengths"]
        M = np.array([[a1 + 2 * a2 * math.cos(q2), a3 + a2 * math.cos(q2)], [a3 + a2 * math.cos(q2), a3]])
        s1, s12, c1, c12 = math.sin(q1), math.sin(q1 + q2), math.cos(q1), math.cos(q1 + q2)
        J = np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])
        Jinv = np.linalg.inv(J)
        assert np.allclose(np.reshape(ans["Lambda"].value, (2, 2)), Jinv.T @ M @ Jinv, rtol=1e-5, atol=1e-6)


def test_at_least_three_typical_mistakes_and_each_one_is_named_by_the_checker(variants):
    for v in variants.values():
        assert sum(len(a.mistakes) for a in v.answers) >= 3
        for a in v.answers:
            assert check(a, ", ".join(f"{x:.8g}" for x in np.ravel(a.value))).correct
            for m in a.mistakes:
                # at full precision: a mistake within a unit of the last of 3 digits typed is read as right
                typed = ", ".join(f"{x:.10e}" for x in np.ravel(m.value))
                assert not check(a, typed).correct, (v.seed, a.name, m.name)
    names = Counter(m.name for v in variants.values() for a in v.answers for m in a.mistakes)
    for expected in ("reference", "K_d_alone", "free_stiffness", "no_mass", "transpose", "simple", "sign"):
        assert names[expected] >= 40, expected


def test_a_wrong_answer_fails_its_check(variants):
    v = variants[3]
    x_ss = next(a for a in v.answers if a.name == "x_ss")
    n = 0 if v.data["wall"]["normal_axis"] == "x0" else 1
    wrong = list(x_ss.value)
    wrong[n] += 0.002
    assert not check(x_ss, ", ".join(f"{x:.6f}" for x in wrong)).correct
    d_crit = next(a for a in v.answers if a.name == "d_crit")
    assert not check(d_crit, f"{d_crit.value * 1.01:.6f}").correct


def test_same_seed_gives_identical_bytes_in_this_and_another_process(variants):
    first = variants[4].dumps()
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex8', 4).dumps())"
    env = dict(os.environ, PYTHONHASHSEED="777")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    assert out == first


def test_rejected_draws_are_counted_and_explained():
    """Over the 50 seeds' draw sequences every rejection has one of the documented reasons; the counts
    (5 when this was written: contact points drawn out to 95 % of the reach; then 22 more for walls too
    stiff to show at 3 digits) are printed."""
    kinds = {"workspace": "outside the comfortable workspace", "singularity": "too close to the singularity",
             "no contact": "not in contact", "base": "the base is inside the wall",
             "stiff wall": "reads as x_ss"}
    counts = Counter()
    for seed in SEEDS:
        rng = np.random.default_rng(seed)
        while (reason := F.reject(F.draw(rng))) is not None:
            kind = [k for k, text in kinds.items() if text in reason]
            assert len(kind) == 1, reason
            counts[kind[0]] += 1
    print("\nex8 rejections over 50 seeds:", dict(counts))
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
    stretched = dataclasses.replace(base, q=(0.3, 0.05))
    assert "singularity" in F.reject(stretched)
    far = dataclasses.replace(base, p_d=(5.0, 5.0))
    assert "workspace" in F.reject(far)
    with pytest.raises(ValueError, match="params"):
        run(Family.of(F), 0, params=stretched)


def test_a_wrong_solution_fails_its_checks():
    params = accepted_draw(0)
    sol = F.solve(params)
    # the free-motion damping in place of the critical one in contact: the run is underdamped
    wrong = dataclasses.replace(sol, d_crit=2 * math.sqrt(params.normal[0] * params.normal[2]))
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert {"no overshoot along the normal", "fitted double root"} <= failed
    # the rest position of the reference p_d (environment ignored)
    wrong = dataclasses.replace(sol, x_ss=np.array(params.p_d), tau_force=sol.tau_force + 0.5)
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert {"simulated rest position and force", "closed loop with force measurement"} <= failed
    bad = dataclasses.replace(Family.of(F), solve=lambda p: wrong)
    with pytest.raises(UnverifiedVariant):
        run(bad, 0, params=params)


def test_statement_gives_the_data_and_not_the_results(variants):
    for v in list(variants.values())[:10]:
        text = v.statement
        assert f"{v.data['wall']['k_e']:g}" in text and "e = \\boldsymbol p - \\boldsymbol p_d" in text.replace("\\boldsymbol e = ", "e = ")
        assert "force that the wall exerts on the end effector" in text
        d_crit = next(a.value for a in v.answers if a.name == "d_crit")
        assert f"{d_crit:.4f}" not in text


def test_figure_draws_the_arm_the_wall_and_the_reference(variants):
    from matplotlib.figure import Figure

    v = variants[0]
    fig = Figure()
    v.draw_figure(fig)
    ax = fig.axes[0]
    assert len(ax.patches) >= 1 and ax.get_legend() is not None
    assert "wall" in v.data["figure_alt"] and "p_d" in v.data["figure_alt"] and v.draw_figure.alt == v.data["figure_alt"]


def test_the_notebook_panel_agrees_with_the_variant_and_survives_its_extremes(variants):
    from helpers.panels import ex8_impedance as P

    v = variants[7]
    params, sol, again = P.worked_instance(7)
    assert again.dumps() == v.dumps() and F.data(params, sol) == v.data  # the notebook's instance is seed 7's
    panel = P.build_panel(v.data)
    panel.widget()
    answers = {a.name: a for a in v.answers}
    n = params.axis
    r = panel.compute(K_d=params.k_d[n], D_d=params.d_d[n], k_e=params.k_e)  # the instance's own gains
    assert r.x_ss == pytest.approx(answers["x_ss"].value[n], abs=1e-12)
    assert r.F_ss == pytest.approx(answers["F_ss"].value[n], rel=1e-12)
    assert r.zeta == pytest.approx(answers["zeta"].value, rel=1e-12)
    assert r.d_crit == pytest.approx(answers["d_crit"].value, rel=1e-12)
    # the closed form from rest on the surface against the simulated whole arm (critical damping)
    run = F.simulate(params, sol)
    closed = sol.x_ss[n] + P.imp.contact_response(run.t, run.p[0, n] - sol.x_ss[n], params.m_d[n], sol.d_crit,
                                                  params.k_d[n], params.k_e)
    assert np.abs(run.p[:, n] - closed).max() < 1e-9
    # every slider at both ends: a picture and a readout, never a traceback; underdamped overshoots
    for name, control in panel.controls.items():
        for value in (control.min, control.max):
            panel.update(**{name: value})
            assert panel.error is None and panel.image.value and "&zeta;" in panel.text.value
            assert "rest x" in panel.text.value
    low = panel.compute(K_d=2000.0, D_d=10.0, k_e=9500.0)
    assert low.zeta < 0.1 and low.overshoot > 0
    assert panel.compute(K_d=2000.0, D_d=low.d_crit, k_e=9500.0).overshoot < 1e-12


def test_the_wall_force_is_printed_with_the_sign_of_x_e_and_the_figure_names_its_damping(variants):
    """F_n = -k_e (p_n - x_e) as printed: read back, it vanishes on the surface x_e of the data and gives
    -k_e * 0.1 at 0.1 m beyond it, for walls at negative, positive (and zero) positions, never "- -"."""
    import re
    signs = set()
    for seed, v in variants.items():
        wall = v.data["wall"]
        n, x_e, k_e = wall["normal_axis"][0], wall["x_e"], wall["k_e"]
        m = re.search(r"\$F_\{" + n + r"\} = -k_e\\,(?:\(p_\{" + n + r"\} ([+-]) ([0-9.]+)\)|p_\{" + n + r"\})\$", v.statement)
        assert m, (seed, v.statement)
        shift = 0.0 if m.group(1) is None else float(m.group(1) + m.group(2))
        force = lambda p: -k_e * (p + shift)                                   # noqa: E731
        assert force(x_e) == pytest.approx(0.0, abs=1e-9) and force(x_e + 0.1) == pytest.approx(-k_e * 0.1)
        assert "- -" not in v.statement and "+ -" not in v.statement
        signs.add(math.copysign(1, x_e) if x_e else 0)
        note = v.statement.strip().splitlines()[-1]
        assert note.startswith("(The figure") and "critical normal damping $d_{d,n}$ of question 5" in note
    assert {-1, 1} <= signs


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
