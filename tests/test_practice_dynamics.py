"""Family ex1 (dynamics by moving frames): 50 verified variants, determinism, and June 2024 as an instance."""
import dataclasses
import json
import os
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from helpers.exams.june2024 import ex1
from helpers.exercises import dynamics as D
from helpers.statements import serial_robot
from helpers.exercises import generate
from helpers.exercises.variant import Family, UnverifiedVariant, run
from helpers.robots.moving_frames import moving_frames
from helpers.robots.pinocchio_model import PinocchioBuilder, coefficient_count, link_velocities
from helpers.ui.latex import same
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

SEEDS = range(50)
CHECKS = {"M(q) vs Pinocchio CRBA", "Y rho vs M_CRBA qdd", "rank certificate of Y",
          "coefficient count from Pinocchio alone", "answers vs Pinocchio at their sample points"}


def _clear_caches():
    for f in (D.robot, D.core, D.derive, serial_robot.short_primitive):
        f.cache_clear()


@pytest.fixture(scope="module")
def variants():
    return {seed: generate("ex1", seed) for seed in SEEDS}


def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert (v.family, v.seed) == ("ex1", seed)
        assert v.verified and {c.name for c in v.checks} == CHECKS
        names = [a.name for a in v.answers]
        assert len(names) == len(set(names))
        n = v.data["n"]
        assert {f"M{i}{k}" for i in range(1, n + 1) for k in range(i, n + 1)} <= set(names)
        assert "n_rho" in names and f"w{n}_z" in names and f"vc{n}_x" in names
        assert len(v.answers) <= 40  # a page, not 60 fields
        json.loads(v.dumps())


def test_the_draws_cover_the_family(variants):
    datas = [v.data for v in variants.values()]
    assert len({json.dumps(d, sort_keys=True) for d in datas}) >= 40
    assert {d["n"] for d in datas} == {2, 3, 4}
    assert {d["inertia"] for d in datas} == {"cylinder", "principal", "generic"}
    assert any("P" in d["joints"] for d in datas) and any("c" in d["asked"] for d in datas)
    assert any("g" in d["asked"] for d in datas)
    assert {row["alpha"] for d in datas for row in d["dh"]} == {"0", "pi/2", "-pi/2"}


def test_the_count_answer_is_the_rank_of_the_regressor(variants):
    for v in variants.values():
        count = next(a.value for a in v.answers if a.name == "n_rho")
        assert count >= 2 and "rank of Y stacked" in next(c.detail for c in v.checks if c.name == "rank certificate of Y")
        assert f"= {int(count)}, coefficients {int(count)}" in next(
            c.detail for c in v.checks if c.name == "coefficient count from Pinocchio alone")


def test_same_seed_gives_identical_bytes_in_this_and_another_process():
    first = generate("ex1", 3).dumps()
    _clear_caches()
    assert generate("ex1", 3).dumps() == first
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex1', 3).dumps())"
    env = dict(os.environ, PYTHONHASHSEED="12345")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    assert out == first


def test_june_2024_instance_is_the_exam_exercise():
    params = D.june2024_params()
    v = run(Family.of(D), 2024, params=params)
    R = D.robot(params)
    assert R.table == ex1.TABLE
    exam_links = ex1.links()
    for mine, theirs in zip(R.links, exam_links):  # the family's rule gives the exam's cylinders
        assert mine.m == theirs.m and mine.r_c == theirs.r_c and mine.I_c == theirs.I_c
    exam = ex1.derivation()
    sol = D.derive(params)
    assert (sol.M - exam.M).applyfunc(sp.expand) == sp.zeros(3, 3)
    assert sol.par.n_coefficients == exam.par.n_coefficients == next(a.value for a in v.answers if a.name == "n_rho")
    names = {s.name: s for s in (*ex1.PARAMS, *ex1.q, *ex1.qd)}
    for a in v.answers:  # the answered expressions, parsed, equal the exam module's results
        if a.name.startswith("M"):
            i, k = int(a.name[1]) - 1, int(a.name[2]) - 1
            assert same(sp.parse_expr(a.expression.replace("^", "**"), local_dict=names), exam.M[i, k]), a.name
        if a.name.startswith("T"):
            step = exam.steps[int(a.name[1]) - 1]
            assert same(sp.parse_expr(a.expression.replace("^", "**"), local_dict=names), step.T), a.name
    assert {a.name for a in v.answers} >= {"T1", "T2", "T3", "M11", "M22", "M23", "M33", "n_rho"}
    assert "c" not in v.data["asked"] and "g" not in v.data["asked"]  # the exam asks neither


def test_a_wrong_answer_fails_its_check():
    params = D.june2024_params()
    sol = D.solve(params)
    wrong = [a if a.name != "M22" else dataclasses.replace(a, values=tuple(x * 1.001 for x in a.values))
             for a in sol.answers]
    checks = D.verify(params, dataclasses.replace(sol, answers=tuple(wrong)))
    failed = [c for c in checks if not c.passed]
    assert [c.name for c in failed] == ["answers vs Pinocchio at their sample points"]
    assert "M22" in failed[0].detail
    bad = dataclasses.replace(Family.of(D), verify=lambda p, s: checks)  # a family whose verification fails: run() must refuse the variant
    with pytest.raises(UnverifiedVariant, match="M22"):
        run(bad, 2024, params=params)


def test_degenerate_draws_are_rejected():
    R0, P0 = D.Joint("R", 0, False), D.Joint("P", 0, False)
    assert "same axis" in D.reject(D.Params((R0, D.Joint("R", 1, True))))
    assert "parallel axes" in D.reject(D.Params((P0, D.Joint("P", 1, False), D.Joint("R", 0, True))))
    assert "constant" in D.reject(D.Params((D.Joint("P", 1, False), D.Joint("P", 1, False, theta=1))))
    assert "does not depend on q" in D.reject(D.Params((D.Joint("R", 0, False, True), D.Joint("P", 0, False))))
    with pytest.raises(ValueError, match="2-4 joints"):
        D.Params((R0,))
    with pytest.raises(ValueError, match="inertia"):
        D.Params((R0, R0), inertia="hollow")
    with pytest.raises(ValueError, match="alpha"):
        D.Joint("R", 2, False)


def test_link_velocities_from_pinocchio_equal_the_moving_frames():
    """The library addition used by the checks, against the exam's recursion at a random point."""
    rng = np.random.default_rng(5)
    values, q, qd = rng.uniform(0.5, 2.0, len(ex1.PARAMS)), rng.uniform(-3, 3, 3), rng.normal(size=3)
    sub = {**dict(zip(ex1.PARAMS, values)), **dict(zip(ex1.q, q)), **dict(zip(ex1.qd, qd))}
    steps = moving_frames(ex1.TABLE, ex1.links(), ex1.qd)
    pin_links = link_velocities(PinocchioBuilder(ex1.TABLE, ex1.links(), ex1.PARAMS), values, q, qd)
    for step, link in zip(steps, pin_links):
        for name, key in (("omega", "omega"), ("v", "v"), ("v_c", "v_c")):
            assert np.allclose(np.array(getattr(step, name).subs(sub), dtype=float).ravel(), link[key], atol=1e-12)
        assert float(step.T.subs(sub)) == pytest.approx(link["T"], abs=1e-12)


def test_the_figure_draws_the_arm(variants):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for seed in (0, 2, 7):
        fig = plt.figure()
        variants[seed].draw_figure(fig)
        ax = fig.axes[0]
        assert ax.name == "3d" and len(ax.lines) >= 3 * (variants[seed].data["n"] + 1)
        plt.close(fig)


# ---------------------------------------------------------------------------------------------------
# The reading of the count, and the typical mistakes
# ---------------------------------------------------------------------------------------------------
def _params_of(seed: int) -> D.Params:
    """The draw that ``generate`` keeps for ``seed`` (the loop of ``variant.run``)."""
    rng = np.random.default_rng(seed)
    while True:
        params = D.draw(rng)
        if D.reject(params) is None:
            return params


def _count_with_lengths_fixed(R: D.Robot, seed: int = 11) -> int:
    """The other reading from Pinocchio alone: the rank of M_CRBA(q) qdd over models whose DH lengths are
    one fixed set of numbers and whose other parameters are random (no symbolic M, no parametrization)."""
    from helpers.robots.parametrization import inertial_term_rank
    from helpers.robots.pinocchio_model import crba_M

    rng = np.random.default_rng(seed)
    lengths = {s: float(rng.uniform(0.3, 1.0)) for s in R.lengths}
    builder = PinocchioBuilder(R.table, list(R.links), R.params)
    K = 2 * len(R.params) + 10
    models = []
    for _ in range(K):
        values = [lengths.get(s, float(rng.uniform(0.2, 1.0))) for s in R.params]
        model = builder.model(values, physical=False)
        models.append((model, model.createData()))
    return inertial_term_rank(lambda q, k: crba_M(models[k][0], q, models[k][1]), R.table.n, K,
                              state_samples=max(12, K // R.table.n + 4))


def test_the_count_follows_the_reading_the_statement_fixes(variants):
    differ = 0
    for seed, v in variants.items():
        R = D.robot(_params_of(seed))
        n_rho = next(a for a in v.answers if a.name == "n_rho")
        assert "depends on $\\boldsymbol q$ and $\\ddot{\\boldsymbol q}$ only" in v.statement
        assert "to $\\boldsymbol\\rho$ like the masses" in v.statement
        for s in R.lengths:  # each DH length is named among those that belong to rho
            assert f"${sp.latex(s)}$" in v.statement.split(" belong")[0].rsplit("only: the DH length", 1)[1]
        # the answer is the count with the lengths in rho: Pinocchio's rank with every parameter random
        assert n_rho.value == coefficient_count(R.table, list(R.links), R.params)
        other = _count_with_lengths_fixed(R)
        stored = {m.name: m.value for m in n_rho.mistakes}
        if other != n_rho.value:
            differ += 1
            assert stored == {"lengths_known": other}, (seed, stored, other)
        else:
            assert stored == {}
    assert differ >= 10, differ  # the two readings differ often: the statement has to fix one


def test_declared_mistakes_are_stored_or_coincide_and_have_the_wrong_formulas_value(variants):
    seen: dict = {}
    for seed, v in variants.items():
        params = _params_of(seed)
        sol = D.derive(params)
        ref = D._Reference(sol)
        n, by = params.n, {a.name: a for a in v.answers}
        for k, axis in enumerate("xyz"):  # ^n v_n for ^n v_cn, from Pinocchio's body velocity of O_n
            a = by[f"vc{n}_{axis}"]
            typable = {s.name for s in sol.steps[-1].v[k].free_symbols} <= set(a.variables)
            expected = [ref.quantity(f"v{n}_{axis}", p) for p in a.points] if typable else None
            for m in a.mistakes:
                assert m.name == "v_origin" and m.message and typable
                assert np.allclose(m.values, expected, rtol=1e-9, atol=1e-9), (seed, a.name)
                seen["v_origin"] = seen.get("v_origin", 0) + 1
            if not a.mistakes and typable:  # dropped: then v_n equals v_cn at the points
                assert np.allclose(expected, a.values, rtol=a.rtol, atol=a.atol), (seed, a.name)
        names = {s: sp.Symbol(s) for v_ in by.values() for s in v_.variables}
        for a in v.answers:
            if not (a.name.startswith("M") and len(a.name) == 3):
                continue
            expr = sp.parse_expr(a.expression.replace("^", "**"), local_dict=names)
            stored = {m.name: m for m in a.mistakes}
            assert set(stored) <= {f"c{j - 1}_for_c{j}" for j in range(2, n + 1)}, (seed, a.name, set(stored))
            for j in range(2, n + 1):
                qj, qb = sp.Symbol(f"q{j}"), sp.Symbol(f"q{j - 1}")
                if not expr.has(sp.cos(qj)) or params.kinds[j - 2:j] != "RR":
                    assert f"c{j - 1}_for_c{j}" not in stored
                    continue
                f = sp.lambdify(list(names.values()), expr.xreplace({sp.cos(qj): sp.cos(qb)}), "math")
                wrong = [f(*(p.get(s, 0.0) for s in names)) for p in a.points]
                name = f"c{j - 1}_for_c{j}"
                if name in stored:
                    assert np.allclose(stored[name].values, wrong, rtol=1e-9, atol=1e-9), (seed, a.name, name)
                    seen[name[:2]] = seen.get(name[:2], 0) + 1
                else:
                    assert np.allclose(wrong, a.values, rtol=a.rtol, atol=a.atol), (seed, a.name, name)
    assert seen.get("v_origin", 0) >= 25 and sum(n for k, n in seen.items() if k != "v_origin") >= 25, seen


def test_the_figure_caption_says_what_is_drawn(variants):
    for v in variants.values():
        alt = v.data["figure_alt"]
        assert v.data["joints"] in alt and "x_i (red) and z_i (blue)" in alt and "at q = (" in alt
        assert v.data["joints"] in v.title or f"{v.data['n']}R" in v.title


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
