"""Family ex5 (inverse dynamics by the recursive Newton-Euler algorithm): 50 verified variants, the
rejected draws, determinism, a re-solve from the stored data alone, mistakes and wrong answers."""
import collections
import dataclasses
import json
import os
import re
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest
import sympy as sp

from helpers.grading.check import check
from helpers.exercises import newton_euler as F
from helpers.exercises.variant import Family, MAX_DRAWS, UnverifiedVariant, run
from helpers.robots.dh import dh_table
from helpers.robots.moving_frames import LinkInertia
from helpers.robots.pinocchio_model import PinocchioBuilder

from practice_variants import generate_timed
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

SEEDS = range(50)
REASONS = (r"joints \d and \d turn about the same axis", r"joints \d and \d slide along parallel axes",
           r"a Cartesian robot: M is constant", r"gravity along -[xyz]0 hardly acts at this state",
           r"no Coriolis or centrifugal torque at this state", r"a symbolic tau_i has \d+ operations")


@pytest.fixture(scope="module")
def variants():
    return generate_timed("ex5", SEEDS)


def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert (v.family, v.seed) == ("ex5", seed) and v.verified
        n = v.data["n"]
        names = {a.name for a in v.answers}
        expected = {f"w{n}", f"wd{n}", f"ac{n}", *(f"{x}{i}" for i in range(1, n + 1) for x in ("f", "n", "tau"))}
        if n == 2:
            expected |= {"tau1_expr", "tau2_expr"}
        assert names == expected
        assert {c.name for c in v.checks} >= {"tau vs Pinocchio rnea", "tau vs Lagrange M qdd + c + g",
                                              "recursion vectors vs Pinocchio"}
        assert all(c.error <= c.bound for c in v.checks)
        assert sum(len(a.mistakes) for a in v.answers) >= 3
        assert v.data["figure_alt"].startswith(f"The {v.data['joints']} arm")
        assert v.data["joints"] in v.title
        json.loads(v.dumps())
    worst = max(c.error for v in variants.values() for c in v.checks)
    print(f"\nex5: worst verification error over {len(variants)} seeds: {worst:.1e}")


def test_the_draws_cover_the_family(variants):
    datas = [v.data for v in variants.values()]
    assert len({json.dumps(d, sort_keys=True) for d in datas}) >= 40
    assert {d["n"] for d in datas} == {2, 3}
    assert {d["gravity"]["direction"] for d in datas} == set(F.GRAVITIES)
    kinds = "".join(d["joints"] for d in datas)
    assert "R" in kinds and "P" in kinds
    assert any("planar" in v.title for v in variants.values()) and any("spatial" in v.title for v in variants.values())
    assert len({v.title for v in variants.values()}) >= 15


def test_rejected_draws_are_counted_and_explained():
    """Run the pipeline's draw loop by hand: every rejection has one of the known reasons, and the first
    accepted draw is the variant's."""
    reasons = collections.Counter()
    for seed in range(20):
        rng = np.random.default_rng(seed)
        for _ in range(MAX_DRAWS):
            params = F.draw(rng)
            reason = F.reject(params)
            if reason is None:
                break
            pattern = next((p for p in REASONS if re.match(p, reason)), None)
            assert pattern, reason
            reasons[pattern] += 1
        assert F.data(params)["q"] == run(Family.of(F), seed, np.random.default_rng(seed)).data["q"]
    print(f"\nex5 rejections over seeds 0-19: {sum(reasons.values())}: {dict(reasons)}")
    assert sum(reasons.values()) < 20 * 10


def test_same_seed_gives_identical_bytes_in_this_and_another_process(variants):
    first = variants[6].dumps()
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex5', 6).dumps())"
    env = dict(os.environ, PYTHONHASHSEED="777")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    assert out == first


def _from_data(d: dict):
    """The robot rebuilt from answers.json data alone: sympy reads the DH and link texts."""
    names = {}

    def read(text):
        return sp.sympify(text.replace("^", "**"), locals=names)

    for key in d["values"]:
        names[key] = sp.Symbol(key, positive=True)
    q = sp.symbols(f"q1:{d['n'] + 1}", real=True)
    names.update({s.name: s for s in q})
    rows = []
    for r in d["dh"]:
        rows.append(tuple(read(r[k]) for k in ("alpha", "a", "d", "theta")))
    table = dh_table(rows, d["joints"], q)
    links = [LinkInertia(read(L["m"]), sp.Matrix([read(x) for x in L["r_c"]]), sp.Matrix([[read(x) for x in r] for r in L["I_c"]]))
             for L in d["links"]]
    params = [names[k] for k in d["values"]]
    return table, links, params, list(d["values"].values())


def test_a_re_solve_from_the_data_alone_gives_the_answers(variants):
    """Pinocchio's rnea on the robot read back from the stored data (DH and link texts, numbers, gravity, state)
    gives the stored tau."""
    for seed in range(0, 50, 5):
        v = variants[seed]
        d = v.data
        table, links, params, values = _from_data(d)
        model = PinocchioBuilder(table, links, params).model(values)
        model.gravity = pin.Motion(np.array(d["gravity"]["vector"]), np.zeros(3))
        tau = pin.rnea(model, model.createData(), np.array(d["q"]), np.array(d["qd"]), np.array(d["qdd"]))
        answers = {a.name: a for a in v.answers}
        for i in range(d["n"]):
            a = answers[f"tau{i + 1}"]
            assert abs(a.value - tau[i]) <= a.atol + a.rtol * abs(tau[i]), (seed, i)


def test_every_answer_checks_and_a_wrong_one_fails(variants):
    v = variants[6]
    for a in v.answers:
        if a.kind == "expression":
            assert check(a, a.expression).correct
            assert not check(a, f"({a.expression}) + 1").correct
        elif a.kind == "vector":
            assert check(a, ", ".join(repr(x) for x in a.value)).correct
            wrong = list(a.value)
            wrong[0] += 0.5
            assert not check(a, ", ".join(repr(x) for x in wrong)).correct
        else:
            assert check(a, repr(a.value)).correct
            assert not check(a, repr(a.value * 1.1 + 0.1)).correct


def test_the_mistakes_are_the_library_s_wrong_recursions(variants):
    """gravity left out: tau(g0 = 0); gravity's sign: tau(-g0); a frame-(i-1) vector: its norm is the same."""
    seen = collections.Counter()
    for v in variants.values():
        for a in v.answers:
            right = np.atleast_1d(a.value) if a.kind != "expression" else np.array(a.values)
            for m in a.mistakes:
                seen[m.name] += 1
                wrong = np.atleast_1d(m.value) if a.kind != "expression" else np.array(m.values)
                assert np.abs(wrong - right).max() > a.atol, (v.seed, a.name, m.name)
                if m.name == "frame_prev":
                    assert np.isclose(np.linalg.norm(wrong), np.linalg.norm(right))
                if m.name == "reaction":
                    assert np.allclose(wrong, -right)
    assert {"no_gravity", "gravity_sign", "no_euler", "no_centripetal", "modified_dh", "frame_prev", "reaction", "sign"} <= set(seen)
    print(f"\nex5 mistakes declared over 50 seeds: {dict(seen)}")


def test_a_wrong_solution_fails_its_checks():
    rng = np.random.default_rng(0)
    params = F.draw(rng)
    while F.reject(params):
        params = F.draw(rng)
    sol = F.solve(params)
    wrong = dataclasses.replace(sol, result=sol.wrong["modified_dh"])
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert {"tau vs Pinocchio rnea", "tau vs Lagrange M qdd + c + g", "recursion vectors vs Pinocchio"} <= failed
    bad = dataclasses.replace(Family.of(F), solve=lambda p: wrong)
    with pytest.raises(UnverifiedVariant):
        run(bad, 0, params=params)


def test_params_are_checked(variants):
    good = F.draw(np.random.default_rng(3))
    with pytest.raises(ValueError, match="gravity"):
        dataclasses.replace(good, gravity="+z0")
    with pytest.raises(ValueError, match="qd"):
        dataclasses.replace(good, qd=good.qd[:1])
    with pytest.raises(ValueError, match="joints"):
        dataclasses.replace(good, joints=good.joints[:1], q=good.q[:1], qd=good.qd[:1], qdd=good.qdd[:1])


def test_the_figure_draws_each_size(variants):
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    for n in (2, 3):
        v = next(v for v in variants.values() if v.data["n"] == n)
        fig = Figure()
        v.draw_figure(fig)
        assert len(fig.axes) == 1 and len(fig.axes[0].lines) >= 3 * (n + 1)


def _dh_frames(d: dict) -> list[np.ndarray]:
    """^0T_i, i = 0..n, typed here from the data's DH table (standard: Rz(theta) Tz(d) Tx(a) Rx(alpha))."""
    env = {**d["values"], **{f"q{k + 1}": x for k, x in enumerate(d["q"])}, "pi": np.pi}
    value = lambda text: float(sp.sympify(text).subs(env))               # noqa: E731
    frames = [np.eye(4)]
    for r in d["dh"]:
        th, dd, a, al = value(r["theta"]), value(r["d"]), value(r["a"]), value(r["alpha"])
        A = np.array([[np.cos(th), -np.sin(th) * np.cos(al), np.sin(th) * np.sin(al), a * np.cos(th)],
                      [np.sin(th), np.cos(th) * np.cos(al), -np.cos(th) * np.sin(al), a * np.sin(th)],
                      [0, np.sin(al), np.cos(al), dd], [0, 0, 0, 1]])
        frames.append(frames[-1] @ A)
    return frames


def test_the_statement_says_where_each_centre_of_mass_is_measured_from(variants):
    """Each link's line names c_i = P + d_ci u (P a DH origin, maybe moved along z_{i-1}; u = ±x_i or ±z_{i-1}):
    read back with the frames computed here, it is the centre of mass O_i + R_i ^ir_ci of the data. The θ
    column prints π/2 as the α column does; friction, motor inertias and the projection τ_i are stated."""
    term = r"([+-]) (d_\{\d\}|q_\{\d\}|d_\{c\d\})\\,\\boldsymbol (x|z)_\{(\d)\}"
    cases = collections.Counter()
    for seed, v in variants.items():
        d = v.data
        frames = _dh_frames(d)
        env = {**d["values"], **{f"q{k + 1}": x for k, x in enumerate(d["q"])}}
        for i, link in enumerate(d["links"], start=1):
            r_c = np.array([float(sp.sympify(x).subs(env)) for x in link["r_c"]])
            com = frames[i][:3, 3] + frames[i][:3, :3] @ r_c
            m = re.search(rf"\(\$c_\{{{i}\}} = O_\{{(\d)\}}((?: {term})+)\$\)", v.statement)
            assert m, (seed, i)
            point = frames[int(m.group(1))][:3, 3].copy()
            for sign, length, axis, frame in re.findall(term, m.group(2)):
                k = int(re.search(r"\d", length).group())
                size = env[f"q{k}"] if length.startswith("q") else env["d_c%d" % k if "c" in length else "d%d" % k]
                point += (1 if sign == "+" else -1) * size * frames[int(frame)][:3, 0 if axis == "x" else 2]
            assert point == pytest.approx(com, abs=1e-12), (seed, i, m.group(0))
            cases[(d["dh"][i - 1]["joint"], d["dh"][i - 1]["a"] != "0", m.group(1) == str(i))] += 1
        table = v.statement.split("Inertial data")[0]
        assert r"\frac" not in table
        for r, line in zip(d["dh"], [l for l in table.splitlines() if l.startswith("| ") and "joint" not in l]):
            if r["theta"] == "pi/2":
                assert line.endswith(r"| $\pi / 2$ |"), line
        assert "Friction and the inertias of the motors are neglected" in v.statement
        assert r"\tau_i = {}^i\boldsymbol n_i^T\,{}^i\boldsymbol z_{i-1}$ for a revolute joint" in v.statement
    assert {("R", True, False), ("R", False, False), ("P", False, True)} <= set(cases), cases
    assert any(r["theta"] == "pi/2" for v in variants.values() for r in v.data["dh"])


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
