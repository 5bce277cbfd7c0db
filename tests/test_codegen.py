"""The generated fast M(q) (C as a CPython builtin, or flat math Python) against independent references."""
import numpy as np
import pytest
import sympy as sp

from helpers.robots import codegen
from helpers.exams.june2024 import ex1 as E
from helpers.robots.catalog import planar_2r, planar_2r_textbook_M
from helpers.robots.lagrange import RobotModel
from helpers.robots.moving_frames import velocity_symbols

RNG = np.random.default_rng(8)


def model_of(robot) -> RobotModel:
    n = robot.table.n
    z = sp.zeros(n, 1)
    return RobotModel(robot.table.q, velocity_symbols(robot.table.q), robot.inertia_matrix(), z, z, sp.zeros(n, n),
                      robot.params)


@pytest.fixture(autouse=True)
def own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv(codegen.CACHE_ENV, str(tmp_path))


@pytest.mark.parametrize("prefer", ["C", "math"])
def test_planar_2r_matches_the_textbook_formula(prefer):
    robot = planar_2r()
    model = model_of(robot)
    q = robot.table.q
    textbook = sp.lambdify((q, robot.params), planar_2r_textbook_M(q), modules="numpy")
    for _ in range(5):
        p = RNG.uniform(0.2, 2.0, len(robot.params))
        M = model.M_function(p, prefer=prefer)
        for qv in RNG.uniform(-np.pi, np.pi, (4, 2)):
            np.testing.assert_allclose(M(qv), textbook(qv, p), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("prefer", ["C", "math"])
def test_exam_3r_matches_the_lambdified_M_num(prefer):
    model = E.derivation().model
    values = E.cylinder_values()
    M = model.M_function(values, prefer=prefer)
    for qv in RNG.uniform(-np.pi, np.pi, (10, 3)):
        np.testing.assert_allclose(M(qv), model.M_num(qv, values), rtol=1e-13, atol=1e-14)


def test_the_compiled_path_is_used_when_a_compiler_exists():
    if codegen.compiler() is None:
        pytest.skip("no C compiler")
    f = codegen.fast_matrix_function(sp.Matrix([[sp.Symbol("x") ** 2]]), [(sp.Symbol("x"),)])
    assert f.kind == "C"
    assert f([3.0])[0, 0] == 9.0


def test_without_a_compiler_the_math_path_gives_the_same_matrix(monkeypatch):
    model = E.derivation().model
    values = E.cylinder_values()
    monkeypatch.setattr(codegen, "compiler", lambda: None)
    model._numeric.pop("M_fast_C", None)
    M = model.M_function(values)
    assert model._numeric.pop("M_fast_C").kind == "math"
    qv = np.array([0.4, -1.2, 2.0])
    np.testing.assert_allclose(M(qv), model.M_num(qv, values), rtol=1e-13)


def test_bound_functions_keep_their_own_parameters():
    model = E.derivation().model
    light, heavy = E.cylinder_values(m=(1.0, 1.0, 1.0)), E.cylinder_values(m=(2.0, 2.0, 2.0))
    M_light, M_heavy = model.M_function(light), model.M_function(heavy)
    qv = np.array([0.1, 0.2, 0.3])
    # every entry of M is linear in the masses and inertias, which all double here
    np.testing.assert_allclose(M_heavy(qv), 2 * M_light(qv), rtol=1e-13)
    np.testing.assert_allclose(M_light(qv), model.M_num(qv, light), rtol=1e-13)


@pytest.mark.parametrize("prefer", ["C", "math"])
@pytest.mark.parametrize("bad", [[0.1, 0.2], [0.1, np.nan, 0.3], [np.inf, 0.0, 0.0], "abc"])
def test_bad_q_is_a_clear_value_error(prefer, bad):
    M = E.derivation().model.M_function(E.cylinder_values(), prefer=prefer)
    with pytest.raises(ValueError, match="finite|numbers"):
        M(bad)


def test_free_symbols_must_be_arguments():
    x, y = sp.symbols("x y")
    with pytest.raises(ValueError, match="not among the arguments"):
        codegen.c_source(sp.Matrix([x + y]), [(x,)])
    with pytest.raises(ValueError, match="twice"):
        codegen.c_source(sp.Matrix([x]), [(x,), (x,)])
