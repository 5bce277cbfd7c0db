"""Exercise 1: the minimal parametrization M qdd = Y rho, identically, and its minimality certificate."""
import numpy as np
import pytest
import sympy as sp

from helpers.exams.june2024 import ex1 as E
from helpers.robots.pinocchio_model import coefficient_count
from helpers.robots.catalog import planar_2r, puma_like_6r
from helpers.robots.moving_frames import LinkInertia
from helpers.robots.parametrization import (LinearParametrization, minimal_parametrization, rank_certificate,
                                     reparametrize)


def vanishes(expr) -> bool:
    """Zero identically: cos and sin rewritten with exp, then expanded (sympy only)."""
    return sp.expand(sp.sympify(expr).rewrite(sp.exp)) == 0


def test_exam_3r_Y_rho_is_M_qdd_identically():
    d = E.derivation()
    residual = d.par.Y * d.par.rho - d.M * sp.Matrix(E.qdd)
    assert all(vanishes(x) for x in residual)


def test_exam_3r_has_six_coefficients_certified_three_ways():
    d = E.derivation()
    assert d.par.n_coefficients == 6  # by hand: the printed rho_1..rho_6 (checked below) are independent
    cert = rank_certificate(d.par)
    assert cert["rank"] == 6 and cert["minimal"] and cert["smallest_over_largest_sv"] > 1e-6
    assert coefficient_count(E.TABLE, E.links(), E.PARAMS) == 6  # Pinocchio alone


def test_printed_rho_is_a_minimal_set_but_printed_Y_row_3_is_wrong():
    d = E.derivation()
    printed = reparametrize(d.par, E.PRINTED["rho"])  # raises unless same span, same size
    residual = printed.Y * printed.rho - d.M * sp.Matrix(E.qdd)
    assert all(vanishes(x) for x in residual)
    # hand: row 3 of M qdd is (rho6 + rho5 c3) qdd2 + rho6 qdd3, so Y_35 = c3 qdd2 (printed: c2 qdd2)
    assert vanishes(printed.Y[2, 4] - sp.cos(E.q3) * E.qdd2)
    assert not vanishes(E.PRINTED["Y"][2, 4] - printed.Y[2, 4])
    wrong = E.PRINTED["Y"] * E.PRINTED["rho"] - d.M * sp.Matrix(E.qdd)
    assert vanishes(wrong[0]) and vanishes(wrong[1])
    assert vanishes(wrong[2] - E.m3 * E.a2 * E.d_c3 * (sp.cos(E.q2) - sp.cos(E.q3)) * E.qdd2)


def test_generic_3r_inertias_give_thirteen_coefficients():
    links = []
    params = [E.a2, E.a3]
    for i in range(1, 4):
        m = sp.Symbol(f"m{i}", positive=True)
        r = sp.Matrix(sp.symbols(f"x{i} y{i} z{i}", real=True))
        I = sp.Matrix(3, 3, lambda j, k: sp.Symbol(f"I{i}_{min(j, k)}{max(j, k)}", real=True))
        links.append(LinkInertia(m, r, I))
        params += [m, *r, *[I[j, k] for j in range(3) for k in range(j, 3)]]
    from helpers.robots.moving_frames import inertia_from_steps, moving_frames

    M = inertia_from_steps(moving_frames(E.TABLE, links, E.qd), links, E.qd)
    par = minimal_parametrization(M, E.q, params)
    assert par.n_coefficients == 13 == rank_certificate(par)["rank"]
    assert coefficient_count(E.TABLE, links, params) == 13


def test_planar_2r_has_the_three_textbook_coefficients():
    robot = planar_2r()
    par = minimal_parametrization(robot.inertia_matrix(), robot.table.q, robot.params)
    assert par.n_coefficients == 3 == rank_certificate(par)["rank"]
    from helpers.robots.catalog import I1z, I2z, d1, d2, l1, m1, m2

    textbook = [I1z + I2z + m1 * d1**2 + m2 * (l1**2 + d2**2), m2 * l1 * d2, I2z + m2 * d2**2]
    other = reparametrize(par, textbook)
    q2 = robot.table.q[1]
    qdd1, qdd2 = other.qdd
    expected_Y = sp.Matrix([[qdd1, 2 * sp.cos(q2) * qdd1 + sp.cos(q2) * qdd2, qdd2],
                            [0, sp.cos(q2) * qdd1, qdd1 + qdd2]])
    assert all(vanishes(x) for x in other.Y - expected_Y)


@pytest.fixture(scope="module")
def six_r():
    robot = puma_like_6r("simple")
    M = robot.inertia_matrix()
    return robot, M, minimal_parametrization(M, robot.table.q, robot.params)


def test_6r_Y_rho_is_M_qdd_at_random_points(six_r):
    robot, M, par = six_r
    rng = np.random.default_rng(6)
    f_M = sp.lambdify((robot.table.q, robot.params), M, modules="numpy", cse=True)
    for _ in range(3):
        q, qdd, p = rng.uniform(-3, 3, 6), rng.normal(size=6), rng.uniform(0.2, 1.5, len(robot.params))
        values = dict(zip(robot.params, p))
        assert np.allclose(par.Y_num(q, qdd) @ par.rho_num(values), np.array(f_M(q, p)) @ qdd, atol=1e-10)


def test_6r_count_is_certified_by_its_rank_and_by_pinocchio(six_r):
    robot, _, par = six_r
    assert rank_certificate(par)["rank"] == par.n_coefficients
    assert coefficient_count(robot.table, robot.links, robot.params) == par.n_coefficients


def test_a_redundant_regressor_fails_the_certificate():
    d = E.derivation()
    Y = d.par.Y.row_join(d.par.Y[:, 0] + 2 * d.par.Y[:, 1])
    bad = LinearParametrization(d.par.q, d.par.qdd, d.par.params, d.par.rho.col_join(sp.Matrix([0])), Y, ())
    cert = rank_certificate(bad)
    assert cert["rank"] == 6 and not cert["minimal"]


def test_bad_input_is_a_clear_value_error():
    q = E.q
    with pytest.raises(ValueError, match="must be 3x3"):
        minimal_parametrization(sp.eye(2), q)
    with pytest.raises(ValueError, match="symmetric"):
        minimal_parametrization(sp.Matrix([[1, sp.cos(q[1]), 0], [0, 1, 0], [0, 0, 1]]), q)
    with pytest.raises(ValueError, match="polynomial"):
        minimal_parametrization(sp.diag(1 / E.m1, 1, 1), q)
    with pytest.raises(ValueError, match="polynomial"):
        minimal_parametrization(sp.diag(sp.exp(q[0]), 1, 1), q)
    d = E.derivation()
    with pytest.raises(ValueError, match="6 coefficients"):
        reparametrize(d.par, E.PRINTED["rho"][:5, :])
    with pytest.raises(ValueError, match="not independent"):
        reparametrize(d.par, list(E.PRINTED["rho"][:5]) + [E.PRINTED["rho"][0]])
    with pytest.raises(ValueError, match="not a combination"):
        reparametrize(d.par, list(E.PRINTED["rho"][:5]) + [E.m1])
    with pytest.raises(ValueError, match="q must have 3"):
        d.par.Y_num([0.0, 1.0], [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="missing parameter"):
        d.par.rho_num({E.m1: 1.0})
