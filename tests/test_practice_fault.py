"""Family ex4 (fault detection with the momentum residual): 50 verified variants, determinism, June 2024."""
import dataclasses
import json
import os
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from helpers.control.fault_sim import Fault, PDGravity, simulate_lsoda
from helpers.control.residual import alpha, generalized_momentum, residual_response
from helpers.exams.june2024 import ex4
from helpers.exercises import fault as F
from helpers.exercises import generate
from helpers.exercises.variant import Family, UnverifiedVariant, run
from helpers.robots import pr_robot
from helpers.ui.latex import same
from practice_variants import cannot_be_told_apart
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

SEEDS = range(50)


@pytest.fixture(scope="module")
def variants():
    return {seed: generate("ex4", seed) for seed in SEEDS}


def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert (v.family, v.seed) == ("ex4", seed)
        assert v.verified and len(v.checks) == 5
        j = v.data["fault"]["joint"]
        names = {a.name for a in v.answers}
        assert names == {"M11", "M12", "M22", "c1", "c2", "g1", "g2", "alpha1", "alpha2", "p1", "p2",
                         f"r{j}_t", f"r{j}_steady", "responds"}
        responds = next(a.value for a in v.answers if a.name == "responds")
        assert responds == tuple(1.0 if i == j else 0.0 for i in (1, 2))
        assert next(a.value for a in v.answers if a.name == f"r{j}_steady") == v.data["fault"]["size"]
        sim = next(c for c in v.checks if c.name == f"simulated r{j} follows r{j}(t)")
        assert "samples at 1000 Hz" in sim.detail and sim.error <= sim.bound
        json.loads(v.dumps())


def test_the_draws_cover_the_family(variants):
    datas = [v.data for v in variants.values()]
    assert len({json.dumps(d, sort_keys=True) for d in datas}) >= 40
    assert {d["robot"] for d in datas} == set(F.STRUCTURES)
    assert {d["plane"] for d in datas} == {"vertical", "horizontal"}
    assert {d["fault"]["shape"] for d in datas} == {"step", "ramp"}
    assert {d["fault"]["joint"] for d in datas} == {1, 2}
    assert any(d["fault"]["size"] < 0 for d in datas) and any(d["fault"]["onset"] > 0 for d in datas)


def test_same_seed_gives_identical_bytes_in_this_and_another_process():
    first = generate("ex4", 4).dumps()
    assert generate("ex4", 4).dumps() == first
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex4', 4).dumps())"
    env = dict(os.environ, PYTHONHASHSEED="777")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    assert out == first


def _parsed(answer, symbols):
    return sp.parse_expr(answer.expression.replace("^", "**"), local_dict={s.name: s for s in symbols})


def test_june_2024_instance_is_the_exam_exercise():
    params = F.june2024_params()
    v = run(Family.of(F), 2024, params=params)
    exam = pr_robot.pr_model()  # the exam's model, from its energies
    mine = F.model(params.kinds, params.gravity)  # the family's, from the DH table by moving frames
    for name in ("M", "c", "g"):
        assert same(getattr(mine, name), getattr(exam, name)), name
    assert same(generalized_momentum(mine), generalized_momentum(exam))
    assert same(alpha(mine), alpha(exam))
    symbols = (*pr_robot.Q, *pr_robot.QD, *pr_robot.PARAMS, F.T_SYMBOL)
    answers = {a.name: a for a in v.answers}
    derived = ex4.derived()  # what the exam module computes
    for name, expected in (("M11", exam.M[0, 0]), ("M12", exam.M[0, 1]), ("M22", exam.M[1, 1]),
                           ("c1", exam.c[0]), ("g2", exam.g[1]), ("alpha1", derived["alpha_1"]), ("p1", derived["p_1"])):
        assert same(_parsed(answers[name], symbols), expected), name
    response = derived["r_1(t) for u_f1 = 2"].subs(ex4.k1, 10).subs(ex4.t, F.T_SYMBOL)
    assert same(_parsed(answers["r1_t"], symbols), response)
    assert answers["r1_steady"].value == 2.0 and answers["responds"].value == (1.0, 0.0)
    # the family's closed loop and residual are the exam module's (same robot, numbers, controller, fault)
    sim, r = F.simulate_residual(params)
    exam_sim = ex4.simulate_fault(Fault("step", 2.0, 0.0), t_final=params.t_final, fast=True)
    assert np.allclose(sim.q, exam_sim.q, atol=1e-9)
    assert np.allclose(r, ex4.residual_of(exam_sim, 10.0), atol=1e-9)
    assert abs(r[-1, 0] - 2.0) < 1e-3 and np.abs(r[:, 1]).max() < 2e-3


def test_a_wrong_closed_form_fails_its_checks():
    params = F.june2024_params()
    sol = F.solve(params)
    t = F.T_SYMBOL
    wrong = dataclasses.replace(sol, response=[(0, sp.oo, 2 * (1 - sp.exp(-12 * t)))])  # k = 12 instead of 10
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert failed == {"r_j(t) solves rdot = k (u_f - r)", "simulated r1 follows r1(t)"}
    bad = dataclasses.replace(Family.of(F), solve=lambda p: wrong)
    with pytest.raises(UnverifiedVariant):
        run(bad, 2024, params=params)


def test_residual_response_against_a_numerical_integration():
    t = sp.Symbol("t", real=True)
    for shape, size, onset, k, rise in (("step", -3.0, 0.4, 12.0, None), ("ramp", 2.5, 0.3, 7.0, 0.6)):
        fault = Fault(shape, size, onset, rise=rise or 1.0)
        times = np.linspace(0.0, 2.5, 501)
        ref = solve_ivp(lambda s, y: k * (fault.value(s) - y), (0, 2.5), [0.0], t_eval=times, rtol=1e-11, atol=1e-12,
                        max_step=1e-3).y[0]
        closed = np.zeros_like(times)
        for start, end, expr in residual_response(shape, t, size, onset, k, rise):
            inside = (times >= float(start)) & (times <= float(end))
            closed[inside] = sp.lambdify(t, expr, "numpy")(times[inside])
        assert np.abs(closed - ref).max() < 1e-8
        assert np.abs(closed - ex4.first_order_response(fault, k, times)).max() < 1e-12


def test_a_ramp_whose_end_is_not_a_float_sample_simulates():
    """fault_sim snaps the corners onto the samples: 1.18 + 1.0 = 2.1799999999999997 made LSODA fail."""
    fault = Fault("ramp", -2.4, 1.18, 0, rise=1.0)
    sim = simulate_lsoda(pr_robot.pr_model(), ex4.VALUES, PDGravity((0.2, 0.3), (100.0, 50.0), (20.0, 10.0)),
                         fault, (0.2, 0.3), (0.0, 0.0), 2.7)
    assert sim.t.size == 2701 and np.all(np.isfinite(sim.q))
    assert sim.u_f[2180, 0] == pytest.approx(-2.4)


def test_params_are_checked():
    good = F.june2024_params()
    with pytest.raises(ValueError, match="kinds"):
        dataclasses.replace(good, kinds="RRR")
    with pytest.raises(ValueError, match="shape"):
        dataclasses.replace(good, shape="sinusoid")
    with pytest.raises(ValueError, match="rise"):
        dataclasses.replace(good, shape="ramp", rise=0.0)
    assert "damping ratio" in F.reject(dataclasses.replace(good, Kd=(1.0, 20.0)))


def test_the_figure_draws_each_robot(variants):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from helpers.ui.drawing import draw_two_joint_robot

    seen = set()
    for v in variants.values():
        if v.data["robot"] in seen:
            continue
        seen.add(v.data["robot"])
        fig = plt.figure()
        v.draw_figure(fig)
        assert len(fig.axes[0].lines) >= 3
        plt.close(fig)
    assert seen == set(F.STRUCTURES)
    with pytest.raises(ValueError, match="kinds"):
        draw_two_joint_robot(plt.figure().add_subplot(), "RRR", (0, 0), (1, 0), (2, 0), [(1, 0), (1, 0)])


# ---------------------------------------------------------------------------------------------------
# Typical mistakes: each stored one is the wrong formula's value, computed here independently
# ---------------------------------------------------------------------------------------------------
def _params_of(seed: int) -> F.Params:
    """The draw that ``generate`` keeps for ``seed`` (the same loop as ``variant.run``)."""
    rng = np.random.default_rng(seed)
    while True:
        params = F.draw(rng)
        if F.reject(params) is None:
            return params


def _integrated(shape, size, onset, k, rise, times) -> np.ndarray:
    """r(t) of rdot = k (u_f - r), r(0) = 0, by solve_ivp (not the closed form under test). The asked
    piece of a ramp is its rising part, a formula that a mistake may evaluate past t0 + T: the ramp
    here keeps rising (slope a/T) until 1000 T."""
    fault = Fault(shape, size * (1000.0 if shape == "ramp" else 1.0), onset, rise=1000.0 * rise if rise else 1.0)
    end = float(max(times)) + 0.01
    return solve_ivp(lambda s, y: k * (fault.value(s) - y), (0, end), [0.0], t_eval=sorted(times), rtol=1e-11,
                     atol=1e-12, max_step=2e-3).y[0]


def _check_mistakes(answer, expected: dict, seen: dict, seed):
    stored = {m.name: m for m in answer.mistakes}
    assert set(stored) <= set(expected), (seed, answer.name, set(stored) - set(expected))
    right = np.array(answer.values if answer.kind == "expression" else np.atleast_1d(answer.value), dtype=float)
    for name, wrong in expected.items():
        wrong = np.atleast_1d(np.asarray(wrong, dtype=float))
        if name in stored:
            m = stored[name]
            value = np.array(m.values if answer.kind == "expression" else np.atleast_1d(m.value), dtype=float)
            assert np.allclose(value, wrong, rtol=1e-7, atol=1e-7), (seed, answer.name, name, value, wrong)
            assert m.message
            seen[name] = seen.get(name, 0) + 1
        else:
            assert cannot_be_told_apart(wrong, right, answer.rtol, answer.atol), (seed, answer.name, name)


def test_declared_mistakes_are_stored_or_coincide_and_have_the_wrong_formulas_value(variants):
    seen: dict = {}
    for seed, v in variants.items():
        params, by = _params_of(seed), {a.name: a for a in v.answers}
        assert v.data["robot"] == params.kinds and v.data["fault"]["size"] == params.size
        j, fault = params.joint, v.data["fault"]
        k, rise = params.k[j], fault.get("rise")
        r_t = by[f"r{j + 1}_t"]
        times = [p["t"] for p in r_t.points]
        expected = {"no_gain": _integrated(fault["shape"], fault["size"], fault["onset"], 1.0, rise, times),
                    "from_zero": _integrated(fault["shape"], fault["size"], 0.0, k, rise, times)}
        if fault["shape"] == "ramp":
            expected["step_for_ramp"] = _integrated("step", fault["size"], fault["onset"], k, None, times)
        _check_mistakes(r_t, expected, seen, seed)
        _check_mistakes(by[f"r{j + 1}_steady"], {"back_to_zero": 0.0}, seen, seed)
        _check_mistakes(by["responds"], {"both": [1.0, 1.0]}, seen, seed)
        ref = F._Reference(params)
        for i in (1, 2):
            a = by[f"alpha{i}"]
            at = [{n: ref.quantity(f"{n}{i}", p) for n in ("c", "g", "alpha")} for p in a.points]  # Pinocchio
            _check_mistakes(a, {"c_plus_g": [x["c"] + x["g"] for x in at],
                                "sign_quadratic": [2 * x["g"] - x["alpha"] for x in at]}, seen, seed)
    assert {"no_gain", "from_zero", "step_for_ramp", "back_to_zero", "both", "c_plus_g", "sign_quadratic"} <= set(seen)
    assert min(seen[n] for n in ("no_gain", "back_to_zero", "both")) == 50, seen


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
