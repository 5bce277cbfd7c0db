"""The polynomial fast path (dh_ring, RobotModel.from_dh) against the expression path and Pinocchio.

The expression path is the recursion on sympy expressions (``moving_frames._moving_frames_expr``),
T and U from it, then the Hessian of T, the Christoffel symbols of ``coriolis_matrix`` and the
gradient of U (``lagrange._terms_from_energy_exprs``): no polynomial ring anywhere. Pinocchio
(CRBA, RNEA, generalized gravity) shares no code with either.
"""
import numpy as np
import pinocchio as pin
import pytest
import sympy as sp

from helpers.exams.june2024 import ex1 as E
from helpers.robots.catalog import PUMA560_LENGTHS, planar_2r, puma_like_6r
from helpers.robots.dh import DHTable, dh_table
from helpers.robots.lagrange import RobotModel, _terms_from_energy_exprs, potential_energy_dh
from helpers.robots.moving_frames import (LinkInertia, _moving_frames_expr, inertia_from_steps, inertia_matrix,
                                          kinetic_energy, moving_frames, velocity_symbols)
from helpers.robots.parametrization import minimal_parametrization, rank_certificate, stacked_rank, LinearParametrization
from helpers.robots.pinocchio_model import PinocchioBuilder, coefficient_count

G0 = sp.Symbol("g0", positive=True)
GRAVITY = sp.Matrix([0, 0, -G0])


def cut(robot, n):
    """The first n joints of a catalog robot, with the parameters they use."""
    table = DHTable(robot.table.rows[:n], robot.table.q[:n])
    links = robot.links[:n]
    used = set().union(*(sp.sympify(x).free_symbols for row in table.rows for x in (row.alpha, row.a, row.d)),
                       *(l.m.free_symbols | l.r_c.free_symbols | sp.Matrix(l.I_c).free_symbols for l in links))
    return table, links, tuple(p for p in robot.params if p in used)


def cylindrical_rpr():
    """A robot with a prismatic joint: R about z0, P along z1, R at the tip (generic link 3)."""
    a3, m1, m2, m3, x3, y3 = sp.symbols("a3 m1 m2 m3 x3 y3", positive=True)
    table = dh_table([(0, 0, sp.Symbol("h", positive=True), None), (-sp.pi / 2, 0, None, 0), (0, a3, 0, None)], "RPR")
    I = lambda i: sp.Matrix(3, 3, lambda j, k: sp.Symbol(f"J{i}_{min(j, k)}{max(j, k)}", real=True))  # noqa: E731
    links = [LinkInertia(m1, sp.zeros(3, 1), I(1)), LinkInertia(m2, sp.Matrix([0, 0, -1]), I(2)),
             LinkInertia(m3, sp.Matrix([x3, y3, 0]), I(3))]
    return table, links


def twisted_3r():
    """The exam's arm with a symbolic twist beta between joints 2 and 3: cos(beta), sin(beta) are generators too."""
    beta = sp.Symbol("beta", real=True)
    rows = [(r.alpha, r.a, r.d, None) for r in E.TABLE.rows]
    rows[1] = (beta, rows[1][1], rows[1][2], None)
    return dh_table(rows, "RRR"), E.links()


ROBOTS = {
    "2R": lambda: (planar_2r().table, planar_2r().links),
    "exam 3R": lambda: (E.TABLE, E.links()),
    "3R generic": lambda: cut(puma_like_6r("generic"), 3)[:2],
    "4R": lambda: cut(puma_like_6r("simple"), 4)[:2],
    "RPR": cylindrical_rpr,
    "3R with a symbolic twist": twisted_3r,
}


def expression_path(table, links, g0=GRAVITY):
    qd = velocity_symbols(table.q)
    T = kinetic_energy(_moving_frames_expr(table, links, qd))
    return _terms_from_energy_exprs(T, potential_energy_dh(table, links, g0), table.q, qd)


@pytest.mark.parametrize("name", list(ROBOTS))
def test_recursion_on_polynomials_gives_the_same_expressions(name):
    table, links = ROBOTS[name]()
    qd = velocity_symbols(table.q)
    fast, slow = moving_frames(table, links, qd), _moving_frames_expr(table, links, qd)
    for a, b in zip(fast, slow):
        assert (a.omega, a.v, a.v_c, a.T) == (b.omega, b.v, b.v_c, b.T)
    M = inertia_from_steps(slow, links, qd)  # on expressions: the steps carry no polynomials
    assert inertia_from_steps(fast, links, qd) == M == inertia_matrix(table, links)


@pytest.mark.parametrize("name", list(ROBOTS))
def test_full_model_is_identical_after_expansion(name):
    table, links = ROBOTS[name]()
    M, S, c, g = expression_path(table, links)
    fast = RobotModel.from_dh(table, links, GRAVITY)
    assert fast.M == M and fast.g == g  # expanded already
    assert fast.S.applyfunc(sp.expand) == S and fast.c.applyfunc(sp.expand) == c
    qd = velocity_symbols(table.q)
    T = kinetic_energy(moving_frames(table, links, qd))
    energies = RobotModel.from_energies(T, potential_energy_dh(table, links, GRAVITY), table.q, qd)
    assert (energies.M, energies.S, energies.c, energies.g) == (M, S, c, g)  # every term expanded, as before


@pytest.fixture(scope="module", params=[5, 6])
def long_chain(request):
    """The PUMA-like arm (simple links) cut after 5 or 6 joints: the fast model, and M(q), U(q) of the expression path."""
    table, links, params = cut(puma_like_6r("simple"), request.param)
    params = params + (G0,)
    fast = RobotModel.from_dh(table, links, GRAVITY, params)
    qd = velocity_symbols(table.q)
    M = inertia_from_steps(_moving_frames_expr(table, links, qd), links, qd)
    U = potential_energy_dh(table, links, GRAVITY)
    lam = lambda e: sp.lambdify((table.q, params), e, modules="numpy", cse=True)  # noqa: E731
    return fast, lam(M), lam(U)


def complex_step(f, q, p, h=1e-30):
    """[df/dq_k]: exact to rounding for an analytic f (the imaginary part of f(q + i h e_k) / h)."""
    out = []
    for k in range(len(q)):
        z = np.array(q, dtype=complex)
        z[k] += 1j * h
        out.append(np.imag(np.asarray(f(z, p), dtype=complex)) / h)
    return out


def test_5r_and_6r_agree_with_the_expression_path_at_random_points(long_chain):
    """M and U of the expression path; their derivatives by complex step into today's formulas for S, c, g."""
    fast, f_M, f_U = long_chain
    n = fast.n
    rng = np.random.default_rng(14)
    for _ in range(3):
        q, qd, p = rng.uniform(-np.pi, np.pi, n), rng.normal(size=n), rng.uniform(0.2, 1.5, len(fast.params))
        dM = complex_step(f_M, q, p)
        C = np.array([[[0.5 * (dM[k][i, j] + dM[j][i, k] - dM[i][j, k]) for k in range(n)] for j in range(n)]
                      for i in range(n)])
        S = C @ qd
        assert np.allclose(fast.M_num(q, p), np.asarray(f_M(q, p), dtype=float), rtol=1e-12, atol=1e-12)
        assert np.allclose(fast.g_num(q, p), np.array(complex_step(f_U, q, p)), rtol=1e-12, atol=1e-12)
        assert np.allclose(fast.S_num(q, qd, p), S, rtol=1e-12, atol=1e-12)
        assert np.allclose(fast.c_num(q, qd, p), S @ qd, rtol=1e-12, atol=1e-12)


def test_6r_generic_with_numeric_lengths_matches_pinocchio():
    robot = puma_like_6r("generic", PUMA560_LENGTHS)
    g = 9.81
    model = RobotModel.from_dh(robot.table, robot.links, sp.Matrix([0, 0, -g]), robot.params)
    rng = np.random.default_rng(3)
    values = rng.uniform(0.2, 1.0, len(robot.params))
    pin_model = PinocchioBuilder(robot.table, robot.links, robot.params).model(values, physical=False)
    pin_model.gravity.linear = np.array([0.0, 0.0, -g])
    data = pin_model.createData()
    for _ in range(3):
        q, qd = rng.uniform(-np.pi, np.pi, 6), rng.normal(size=6)
        M_pin = np.array(pin.crba(pin_model, data, q), copy=True)
        g_pin = np.array(pin.computeGeneralizedGravity(pin_model, data, q), copy=True)
        cg_pin = np.array(pin.rnea(pin_model, data, q, qd, np.zeros(6)), copy=True)
        assert np.allclose(model.M_num(q, values), M_pin, atol=1e-12)
        assert np.allclose(model.g_num(q, values), g_pin, atol=1e-11)
        assert np.allclose(model.c_num(q, qd, values) + model.g_num(q, values), cg_pin, atol=1e-11)
        assert np.allclose(model.S_num(q, qd, values) @ qd, cg_pin - g_pin, atol=1e-11)


def test_floats_are_read_exactly_and_other_data_take_the_expression_path():
    r = planar_2r()
    l1, l2 = sp.symbols("l1 l2", positive=True)
    exact, floats = {l1: sp.Rational("0.7"), l2: sp.Rational("0.45")}, {l1: sp.Float(0.7), l2: sp.Float(0.45)}

    def robot(lengths, alpha1=0):
        table = dh_table([(alpha1, lengths[l1], 0, None), (0, lengths[l2], 0, None)], "RR")
        return table, [LinkInertia(L.m, L.r_c.subs(lengths), L.I_c) for L in r.links]

    a = RobotModel.from_dh(*robot(floats), sp.Matrix([0, -9.81, 0]))
    b = RobotModel.from_dh(*robot(exact), sp.Matrix([0, -sp.Rational(981, 100), 0]))
    assert (a.M, a.S, a.c, a.g) == (b.M, b.S, b.c, b.g)  # the Floats read as 7/10, 9/20, 981/100
    table, links = robot(exact, sp.pi / 4)  # cos(pi/4) = sqrt(2)/2: no rational ring, the expression path
    fallback = RobotModel.from_dh(table, links, GRAVITY)
    assert (fallback.M, fallback.S, fallback.c, fallback.g) == expression_path(table, links)


def test_from_dh_rejects_bad_input():
    table, links = ROBOTS["exam 3R"]()
    with pytest.raises(ValueError, match="inertial data for 2 links"):
        RobotModel.from_dh(table, links[:2])
    with pytest.raises(ValueError, match="g0 must be a 3-vector"):
        RobotModel.from_dh(table, links, [0, -9.81])
    with pytest.raises(ValueError, match="lengths may fix"):
        puma_like_6r("simple", {"a4": 1})
    with pytest.raises(ValueError, match="length a2 must be a positive number"):
        puma_like_6r("simple", {"a2": -0.3})


# ---------------------------------------------------------------------------------------------
# The rank certificate with numeric link lengths
# ---------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def numeric_6r():
    robot = puma_like_6r("generic", PUMA560_LENGTHS)
    return robot, minimal_parametrization(inertia_matrix(robot.table, robot.links), robot.table.q, robot.params)


def test_6r_with_numeric_lengths_certifies_34_of_34(numeric_6r):
    robot, par = numeric_6r
    assert par.n_coefficients == 34
    cert = rank_certificate(par)
    assert cert["rank"] == 34 and cert["minimal"] and cert["margin"] > 1e-4
    assert coefficient_count(robot.table, robot.links, robot.params) == 34  # Pinocchio alone
    # the bug of issue 14: the unscaled stack has a column near the rank tolerance
    Q = np.random.default_rng(0).uniform(-np.pi, np.pi, (cert["samples"], 6))
    blocks = [par.Y_num(q, np.ones(6)) for q in Q]
    _, sv = stacked_rank(blocks)
    assert sv[-1] / sv[0] < 1e-8 < stacked_rank(blocks, scale_columns=True)[1][-1]


def test_a_dependent_column_is_caught_whatever_its_scale(numeric_6r):
    _, par = numeric_6r
    extra = sp.Symbol("extra")
    for scale in (1, sp.Rational(1, 10**6)):
        Y = par.Y.row_join(scale * (par.Y[:, 0] + 3 * par.Y[:, 5]))
        bad = LinearParametrization(par.q, par.qdd, par.params + (extra,), par.rho.col_join(sp.Matrix([extra])), Y, ())
        cert = rank_certificate(bad)
        assert cert["rank"] == 34 and cert["coefficients"] == 35 and not cert["minimal"]
        assert cert["margin"] < 1e-12
