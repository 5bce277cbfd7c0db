"""Family ex3 (regulation of an elastic-joint robot): 50 seeds, determinism, and June 2024 as an instance.

The June 2024 instance is compared with what the exam's own pipeline computes: the equilibria of
``control.elastic_pd.equilibria`` and the V of ``lyapunov`` on ``planar_2r_elastic`` with the
worked notebook's numbers (``helpers.panels.ex3_elastic_pd``), evaluated by sympy, not by the
family's code.
"""
import io
import json
import math
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from matplotlib.figure import Figure

from helpers.control.elastic_pd import PDGains, damping_power, equilibria, lyapunov
from helpers.exams.june2024.ex3 import ELASTIC, GAINS, LINKS
from helpers.exercises.elastic import Params, june2024_params
from practice_variants import cannot_be_told_apart, generate_timed
from helpers.exercises import generate
from helpers.exercises.variant import run
from helpers.robots.elastic import planar_2r_elastic
from helpers.exercises import family
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

FAMILY = family("ex3")


SEEDS = range(50)


@pytest.fixture(scope="module")
def variants():
    return generate_timed("ex3", SEEDS)


def answers(v):
    return {a.name: a for a in v.answers}


def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert v.verified, (seed, [c for c in v.checks if not c.passed])
        names = {c.name for c in v.checks}
        assert "Vdot = -theta_dot^T K_D theta_dot (sympy, symbolic data)" in names
        assert {"simulation converges to x_e", "V non-increasing along the simulation"} <= names
        json.loads(v.dumps())


def test_variants_are_distinct_and_cover_sizes_gravity_and_laws(variants):
    assert len({json.dumps(v.data, sort_keys=True) for v in variants.values()}) >= 40
    kinds = {(v.data["n"], v.data["gravity"], v.data["law"]) for v in variants.values()}
    assert {n for n, _, _ in kinds} == {1, 2, 3}
    assert {(g, law) for _, g, law in kinds} == {(False, "PD"), (True, "PD"), (True, "PD+g")}


def test_expression_text_gives_the_stored_values(variants):
    """Parse each expression answer's plain text (not the sympy object) and evaluate it at its points."""
    for v in list(variants.values())[:15]:
        for a in v.answers:
            if a.kind != "expression":
                continue
            symbols = {name: sp.Symbol(name, real=True) for name in a.variables}
            expr = sp.sympify(a.expression.replace("^", "**"), locals=symbols)
            assert expr.free_symbols <= set(symbols.values())
            for point, value in zip(a.points, a.values):
                got = float(expr.subs({symbols[k]: x for k, x in point.items()}))
                assert got == pytest.approx(value, rel=1e-9, abs=1e-9)


def test_equilibria_sag_and_gravity_compensation(variants):
    for v in variants.values():
        a, d = answers(v), v.data
        sag = np.array(a["sag"].value)
        assert np.allclose(np.array(a["q_e"].value) - d["q_d"], sag, atol=1e-11)
        if not d["gravity"]:
            assert np.allclose(a["q_e"].value, d["q_d"]) and np.allclose(a["theta_e"].value, d["q_d"])
        elif d["law"] == "PD+g":
            assert np.allclose(sag, 0.0, atol=1e-12)
            # theta_d = q_d + K^-1 g(q_d), u_0 = g(q_d)
            assert np.allclose(a["theta_e"].value, np.array(d["q_d"]) + np.array(a["u_0"].value) / d["K"], atol=1e-11)
        elif d["n"] == 1:
            # plain PD under gravity, one link: q_e = theta_d - (1/k + 1/K_P) m g0 d cos(q_e) (textbook g)
            g = d["masses"][0] * 9.81 * d["com_distances"][0] * math.cos(a["q_e"].value[0])
            assert sag[0] == pytest.approx(-(1 / d["K"][0] + 1 / d["K_P"][0]) * g, rel=1e-9, abs=1e-12)
    sags = [np.max(np.abs(answers(v)["sag"].value)) for v in variants.values()
            if v.data["gravity"] and v.data["law"] == "PD" and v.data["n"] > 1]
    assert sags and max(sags) > 1e-3                     # plain PD under gravity: the links sag


def test_u_0_of_a_two_link_variant_is_the_textbook_gravity(variants):
    v = next(x for x in variants.values() if x.data["n"] == 2 and x.data["law"] == "PD+g")
    d = v.data
    (m1, m2), (l1, _), (d1, d2), (q1, q2) = d["masses"], d["link_lengths"], d["com_distances"], d["q_d"]
    g = 9.81 * np.array([(m1 * d1 + m2 * l1) * math.cos(q1) + m2 * d2 * math.cos(q1 + q2), m2 * d2 * math.cos(q1 + q2)])
    assert np.allclose(answers(v)["u_0"].value, g, atol=1e-10)


def test_stiffness_bound_by_numpy_eigenvalues(variants):
    for v in variants.values():
        d = v.data
        if not d["gravity"]:
            continue
        a = answers(v)
        alpha, k_min, n = a["alpha"].value, a["k_min"].value, d["n"]
        A = lambda k: np.block([[k * np.eye(n), -k * np.eye(n)], [-k * np.eye(n), k * np.eye(n) + np.diag(d["K_P"])]])  # noqa: E731
        assert np.linalg.eigvalsh(A(k_min))[0] == pytest.approx(alpha, rel=1e-9)
        assert np.linalg.eigvalsh(A(0.99 * k_min))[0] < alpha < np.linalg.eigvalsh(A(d["K"][0]))[0]


def test_same_seed_same_bytes_even_in_a_fresh_process(variants):
    for seed in (0, 11, 42):
        assert generate("ex3", seed).dumps() == variants[seed].dumps()
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex3', 11).dumps())"
    fresh = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert fresh == variants[11].dumps()


def test_statement_and_solution_text(variants):
    for v in list(variants.values())[:10]:
        assert "K_P" in v.statement and "$$" in v.statement
        q_e = answers(v)["q_e"].value
        assert f"{q_e[0]:.4f}" in v.solution
        V_text = "".join(answers(v)["V"].expression.split())
        assert V_text in "".join(v.solution.split()) and V_text not in "".join(v.statement.split())


def test_figure_draws(variants):
    fig = Figure()
    variants[0].draw_figure(fig)
    buffer = io.StringIO()
    fig.savefig(buffer, format="svg")
    assert "<svg" in buffer.getvalue() and len(fig.axes[0].lines) >= 6


def test_june_2024_instance_gives_the_exam_pipelines_equilibrium_and_V():
    v = run(FAMILY, 2024, params=june2024_params())
    a = answers(v)
    robot, gains = planar_2r_elastic(), PDGains.symbolic(2)
    theta_d = (math.pi / 4, -math.pi / 6)
    numbers = {**{s: ({**LINKS, **ELASTIC})[s.name] for s in robot.params},
               **dict(zip(gains.K_P.diagonal(), GAINS["K_P"])), **dict(zip(gains.K_D.diagonal(), GAINS["K_D"])),
               **dict(zip(gains.theta_d, theta_d))}
    (x_e,) = equilibria(robot, gains)
    assert np.allclose(a["q_e"].value, [float(x_e[s].subs(numbers)) for s in robot.q], atol=1e-11)
    assert np.allclose(a["theta_e"].value, [float(x_e[s].subs(numbers)) for s in robot.theta], atol=1e-11)
    V, V_dot = lyapunov(robot, gains).subs(numbers), damping_power(robot, gains).subs(numbers)
    for expr, answer in ((V, a["V"]), (V_dot, a["V_dot"])):
        for point, value in zip(answer.points, answer.values):
            at = {s: point[s.name] for s in robot.state}
            assert float(expr.subs(at)) == pytest.approx(value, rel=1e-7, abs=1e-7)
    assert v.verified and "alpha" not in a


def _params(**changes):
    base = dict(n=1, gravity=True, law="PD", l=(0.5,), d=(0.25,), m=(2.0,), I=(0.04,), K=(400.0,), B_m=(0.1,),
                K_P=(100.0,), K_D=(8.0,), q_d=(0.5,))
    base.update(changes)
    return Params(**base)


def test_degenerate_or_inconsistent_data_are_rejected_with_a_reason():
    assert FAMILY.reject(_params()) is None
    assert "needs gravity" in FAMILY.reject(_params(gravity=False, law="PD+g"))
    assert "lambda_min" in FAMILY.reject(_params(K=(3.0,), K_P=(3.0,)))      # alpha = m g0 d = 4.9 > lambda_min
    assert "positive" in FAMILY.reject(_params(K_D=(0.0,)))
    assert "too slow" in FAMILY.reject(_params(K_D=(0.05,)))
    with pytest.raises(ValueError, match="params"):
        run(FAMILY, 0, params=_params(law="PI"))


# ---------------------------------------------------------------------------------------------------
# Typical mistakes: each stored one is the wrong formula's value, computed here from the data (numpy)
# ---------------------------------------------------------------------------------------------------
def _gravity(d: dict):
    """U(q) and dg/dq(q) of the planar arm under g0 along -y0, by hand: with phi_k = q_1 + ... + q_k and
    c_k = m_k d_k + l_k sum_{i>k} m_i, U = g0 sum_k c_k sin(phi_k) and
    (dg/dq)_ab = -g0 sum_{k >= max(a, b)} c_k sin(phi_k)."""
    l, dc, m, g0 = (np.array(d[x], dtype=float) for x in ("link_lengths", "com_distances", "masses", "g0"))
    n = l.size
    c = np.array([m[k] * dc[k] + l[k] * m[k + 1:].sum() for k in range(n)])

    def U(q):
        return float(g0 * c @ np.sin(np.cumsum(q)))

    def dg(q):
        s = c * np.sin(np.cumsum(q))
        return np.array([[-g0 * s[max(a, b):].sum() for b in range(n)] for a in range(n)])

    return U, dg


def _check(answer, expected: dict, seen: dict, seed, rtol=1e-7):
    stored = {m.name: m for m in answer.mistakes}
    assert set(stored) <= set(expected), (seed, answer.name, set(stored) - set(expected))
    right = np.array(answer.values if answer.kind == "expression" else np.atleast_1d(answer.value), dtype=float)
    for name, wrong in expected.items():
        wrong = np.atleast_1d(np.asarray(wrong, dtype=float))
        if name in stored:
            m = stored[name]
            value = np.array(m.values if answer.kind == "expression" else np.atleast_1d(m.value), dtype=float)
            assert np.allclose(value, wrong, rtol=rtol, atol=1e-6), (seed, answer.name, name, value, wrong)
            seen[name] = seen.get(name, 0) + 1
        else:
            assert cannot_be_told_apart(wrong, right, answer.rtol, answer.atol), (seed, answer.name, name)


def test_declared_mistakes_are_stored_or_coincide_and_have_the_wrong_formulas_value(variants):
    from scipy.optimize import brentq

    seen: dict = {}
    for seed, v in variants.items():
        d, a = v.data, answers(v)
        n, q_d = d["n"], np.array(d["q_d"])
        K, K_P, K_D = (np.array(d[x], dtype=float) for x in ("K", "K_P", "K_D"))
        theta_e, q_e = np.array(a["theta_e"].value), np.array(a["q_e"].value)
        theta_d = theta_e if d["law"] == "PD+g" else q_d
        if d["gravity"] and d["law"] == "PD":  # without gravity the PD law rests at q = theta = theta_d = q_d
            for name in ("q_e", "theta_e"):
                _check(a[name], {"no_gravity": q_d}, seen, seed)
            _check(a["sag"], {"no_gravity": np.zeros(n)}, seen, seed)
        if d["law"] == "PD+g":
            _check(a["theta_e"], {"theta_is_q_d": q_d}, seen, seed)
        V = a["V"]
        names = lambda p, x: np.array([p[f"{x}{i}"] for i in range(1, n + 1)])  # noqa: E731
        spring = [0.5 * K_P @ (theta_d - names(p, "theta")) ** 2 for p in V.points]
        expected = {"no_KP_spring": np.array(V.values) - spring}
        if d["gravity"]:
            U, dg = _gravity(d)
            u_0 = np.array(a["u_0"].value) if d["law"] == "PD+g" else np.zeros(n)
            at_rest = U(q_e) + 0.5 * K @ (q_e - theta_e) ** 2 + 0.5 * K_P @ (theta_d - theta_e) ** 2 - theta_e @ u_0
            expected["not_shifted"] = np.array(V.values) + at_rest
            expected["no_KP_spring"] = expected["no_KP_spring"]
            up = np.r_[np.pi / 2, np.zeros(n - 1)]
            fro, spectral = np.linalg.norm(dg(up), "fro"), np.linalg.norm(dg(up), 2)
            assert a["alpha"].value == pytest.approx(spectral, rel=1e-9)
            _check(a["alpha"], {"frobenius": fro, "at_q_d": np.linalg.norm(dg(q_d), 2)}, seen, seed)
            lam = lambda k: np.min([(2 * k + kp - np.hypot(2 * k, kp)) / 2 for kp in K_P])  # noqa: E731
            k_expected = {"alpha": spectral}
            if np.all(K_P > 2 * fro):  # lambda_min(A(k)) = fro has a root below K_P / 2
                k_expected["frobenius"] = brentq(lambda k: lam(k) - fro, fro, 1e6)
            _check(a["k_min"], k_expected, seen, seed)
        _check(V, expected, seen, seed, rtol=1e-6)
        Vd = a["V_dot"]
        _check(Vd, {"damping_on_links": [-K_D @ names(p, "qd") ** 2 for p in Vd.points]}, seen, seed)
    assert {"no_gravity", "theta_is_q_d", "no_KP_spring", "not_shifted", "frobenius", "at_q_d", "alpha",
            "damping_on_links"} <= set(seen), seen
    assert seen["damping_on_links"] == seen["no_KP_spring"] == 50


def test_statement_names_the_norm_the_infimum_and_the_rates(variants):
    for v in variants.values():
        if v.data["gravity"]:
            assert "spectral norm" in v.statement and "infimum" in v.statement
            assert "k > k_{\\min}" in v.statement
        assert "`q1dot`" in v.statement and "`qd1`" in v.statement  # the dot name, and qd1 said to be read


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
