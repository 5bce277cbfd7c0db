"""The compiled dynamics of a DH robot (robots.dynamics_code), against Pinocchio's CRBA, RNEA and
gravity, which share no code with it, and against the symbolic model of the same robot."""
import numpy as np
import pinocchio as pin
import pytest
import sympy as sp

from helpers.robots.catalog import puma_like_6r
from helpers.robots.dh import dh_table
from helpers.robots.dynamics_code import CompiledDynamics, RobotData, gravity_vector, inertia_matrix, velocity_terms
from helpers.robots.lagrange import RobotModel
from helpers.robots.moving_frames import LinkInertia, velocity_symbols
from helpers.robots.pinocchio_model import PinocchioBuilder

G0 = (0.0, 0.0, -9.81)


def rpr_robot():
    """An RPR arm with off-axis centres of mass and full inertia tensors (no symmetry to hide a sign)."""
    table = dh_table([(sp.pi / 2, 0.1, 0.4, None), (-sp.pi / 2, 0, None, sp.pi / 2), (0, 0.3, 0.05, None)], "RPR")
    links = [LinkInertia(m, sp.Matrix(r), sp.Matrix(I)) for m, r, I in [
        (3.0, [0.02, -0.1, 0.05], [[0.2, 0.01, 0.0], [0.01, 0.15, 0.02], [0.0, 0.02, 0.1]]),
        (2.0, [0.0, 0.03, -0.2], [[0.05, 0.0, 0.01], [0.0, 0.05, 0.0], [0.01, 0.0, 0.01]]),
        (1.0, [-0.15, 0.01, 0.0], [[0.01, 0.0, 0.0], [0.0, 0.02, 0.003], [0.0, 0.003, 0.02]])]]
    return table, links, {}


def puma_generic():
    robot = puma_like_6r("generic")
    rng = np.random.default_rng(6)
    # physical values: a positive mass, and a tensor diag + a small symmetric part (positive definite)
    values = {s: float(rng.uniform(0.05, 0.5)) for s in robot.params}
    for s in robot.params:
        if s.name.startswith("I") and s.name[-2] != s.name[-1] and len(s.name) > 3:
            values[s] = float(rng.uniform(-0.01, 0.01))
    return robot.table, robot.links, values


@pytest.fixture(scope="module", params=["RPR", "PUMA-like 6R, generic links"])
def robot(request):
    table, links, values = rpr_robot() if request.param == "RPR" else puma_generic()
    params = sorted(values, key=lambda s: s.name)
    fast = CompiledDynamics(table, links, G0, velocity_symbols(table.q), params)
    builder = PinocchioBuilder(table, links, params)
    model = builder.model([values[s] for s in params])
    model.gravity = pin.Motion(np.array(G0), np.zeros(3))
    return table, fast, [values[s] for s in params], model


def test_M_c_g_equal_pinocchio(robot):
    table, fast, p, model = robot
    data, rng, n = model.createData(), np.random.default_rng(7), table.n
    worst = 0.0
    for _ in range(25):
        q, qd, qdd = rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(-2, 2, n)
        M = fast.M(q, p)
        tau = M @ qdd + fast.c(q, qd, p) + fast.g(q, p)
        worst = max(worst, np.abs(M - pin.crba(model, data, q)).max(),
                    np.abs(tau - pin.rnea(model, data, q, qd, qdd)).max(),
                    np.abs(fast.g(q, p) - pin.computeGeneralizedGravity(model, data, q)).max())
    assert worst < 1e-11, worst


def test_the_algorithm_on_symbols_is_the_textbook_2r():
    """The same algorithm run on sympy expressions gives the textbook M and g of a planar 2R."""
    l1, l2, m1, m2, d1, d2, I1, I2, g = sp.symbols("l1 l2 m1 m2 d1 d2 I1 I2 g0", positive=True)
    table = dh_table([(0, l1, 0, None), (0, l2, 0, None)], "RR")
    links = [LinkInertia(m1, sp.Matrix([d1 - l1, 0, 0]), sp.diag(0, 0, I1)),
             LinkInertia(m2, sp.Matrix([d2 - l2, 0, 0]), sp.diag(0, 0, I2))]
    data = RobotData.symbolic(table, links)
    M = sp.Matrix(inertia_matrix(data)).applyfunc(lambda e: sp.simplify(sp.expand(e)))
    q1, q2 = table.q
    textbook = sp.Matrix([[I1 + m1 * d1**2 + I2 + m2 * (l1**2 + d2**2 + 2 * l1 * d2 * sp.cos(q2)),
                           I2 + m2 * (d2**2 + l1 * d2 * sp.cos(q2))],
                          [I2 + m2 * (d2**2 + l1 * d2 * sp.cos(q2)), I2 + m2 * d2**2]])
    assert (M - textbook).applyfunc(sp.simplify) == sp.zeros(2, 2)
    G = sp.Matrix(gravity_vector(data, [0, -g, 0])).applyfunc(sp.simplify)
    assert (G - sp.Matrix([(m1 * d1 + m2 * l1) * g * sp.cos(q1) + m2 * d2 * g * sp.cos(q1 + q2),
                           m2 * d2 * g * sp.cos(q1 + q2)])).applyfunc(sp.simplify) == sp.zeros(2, 1)


def test_the_compiled_code_is_the_algorithm_run_on_sympy():
    """The emitted C (numbers folded, one line per operation) against the same functions on sympy."""
    table, links, _ = rpr_robot()
    qd = velocity_symbols(table.q)
    fast = CompiledDynamics(table, links, G0, qd, ())
    data = RobotData.symbolic(table, links)
    M, c, g = sp.Matrix(inertia_matrix(data)), sp.Matrix(velocity_terms(data, qd)), sp.Matrix(gravity_vector(data, G0))
    q, v = [0.3, 0.2, -1.0], [1.0, -0.5, 2.0]
    at = dict(zip(table.q, q)) | dict(zip(qd, v))
    np.testing.assert_allclose(fast.M(q, []), np.array(M.subs(at), dtype=float), rtol=0, atol=1e-13)
    np.testing.assert_allclose(fast.c(q, v, []), np.array(c.subs(at), dtype=float).ravel(), rtol=0, atol=1e-13)
    np.testing.assert_allclose(fast.g(q, []), np.array(g.subs(at), dtype=float).ravel(), rtol=0, atol=1e-13)


def test_from_dh_models_use_the_compiled_code_and_agree_with_lambdify():
    robot = puma_like_6r("simple")
    model = RobotModel.from_dh(robot.table, robot.links, G0)
    rng = np.random.default_rng(3)
    p = rng.uniform(0.1, 1.0, len(model.params))
    q, qd = rng.uniform(-2, 2, 6), rng.uniform(-2, 2, 6)
    assert model.compiled() is not None
    lam_M = sp.lambdify((model.q, model.params), model.M, "numpy")
    lam_g = sp.lambdify((model.q, model.params), model.g, "numpy")
    np.testing.assert_allclose(model.M_num(q, p), lam_M(q, p), rtol=0, atol=1e-12)
    np.testing.assert_allclose(model.g_num(q, p), np.ravel(lam_g(q, p)), rtol=0, atol=1e-12)
    # c against Christoffel symbols from the symbolic M, by finite differences of M along qd
    h = 1e-6
    dM = [(model.M_num(q + h * e, p) - model.M_num(q - h * e, p)) / (2 * h) for e in np.eye(6)]
    Mdot = sum(qd[k] * dM[k] for k in range(6))
    c_fd = Mdot @ qd - 0.5 * np.array([qd @ dM[k] @ qd for k in range(6)])
    np.testing.assert_allclose(model.c_num(q, qd, p), c_fd, rtol=0, atol=1e-6)


@pytest.mark.parametrize("call, match", [
    (lambda m, p: m.M_num([0.1, np.nan, 0, 0, 0, 0], p), "q"),
    (lambda m, p: m.M_num([0.1, 0.2], p), "q"),
    (lambda m, p: m.c_num(np.zeros(6), [0, 0, np.inf, 0, 0, 0], p), "qd"),
    (lambda m, p: m.g_num(np.zeros(6), [np.nan] * len(p)), "values"),
    (lambda m, p: m.M_function(p)([0.1, 0.2]), "q"),
    (lambda m, p: m.c_function(p)(np.zeros(6), [0, np.nan, 0, 0, 0, 0]), "qd"),
    (lambda m, p: m.g_function(p)([np.inf] + [0] * 5), "q"),
    (lambda m, p: m.c_function([np.nan] * len(p)), "values"),
])
def test_bad_input_is_named(call, match):
    robot = puma_like_6r("simple")
    model = RobotModel.from_dh(robot.table, robot.links, G0)
    with pytest.raises(ValueError, match=match):
        call(model, np.full(len(model.params), 0.5))


def test_gravity_may_be_a_parameter():
    """g0 = (0, -g, 0) with g a parameter (a model for both planes): g_num follows its value."""
    g = sp.Symbol("g0", nonnegative=True)
    table, links, _ = rpr_robot()
    model = RobotModel.from_dh(table, links, (0, -g, 0))
    fixed = RobotModel.from_dh(table, links, (0, -9.81, 0))
    q = [0.4, 0.3, -0.8]
    np.testing.assert_allclose(model.g_num(q, [9.81]), fixed.g_num(q), rtol=0, atol=1e-12)
    np.testing.assert_allclose(model.g_num(q, [0.0]), np.zeros(3), rtol=0, atol=1e-15)


def test_the_bound_functions_equal_pinocchio_and_follow_their_values():
    """M_function, c_function, g_function of a from_dh model against CRBA, RNEA(q, qd, 0) without
    gravity and Pinocchio's gravity, for two sets of values used in turn (each keeps its own)."""
    table, links, values = puma_generic()
    model = RobotModel.from_dh(table, links, G0)
    rng = np.random.default_rng(11)
    every = sorted(values, key=lambda s: s.name)  # Pinocchio takes every symbol, the model those that matter
    sets = [{s: values[s] * scale for s in every} for scale in (1.0, 1.3)]
    bound = [(model.M_function(v), model.c_function(v), model.g_function(v)) for v in sets]
    builder = PinocchioBuilder(table, links, every)
    worst = 0.0
    for _ in range(10):
        q, qd = rng.uniform(-2, 2, 6), rng.uniform(-2, 2, 6)
        for v, (M, c, g) in zip(sets, bound):
            p = [v[s] for s in model.params]
            pin_model = builder.model([v[s] for s in every])
            pin_model.gravity = pin.Motion(np.array(G0), np.zeros(3))
            data = pin_model.createData()
            g_ref = pin.computeGeneralizedGravity(pin_model, data, q)
            c_ref = pin.rnea(pin_model, data, q, qd, np.zeros(6)) - g_ref
            worst = max(worst, np.abs(M(q) - pin.crba(pin_model, data, q)).max(), np.abs(c(q, qd) - c_ref).max(),
                        np.abs(g(q) - g_ref).max(), np.abs(model.M_num(q, p) - M(q)).max())
    assert worst < 1e-10, worst


def test_every_form_of_input_gives_pinocchio_s_numbers():
    """The compiled builtins read a float array or a list in place and convert anything else; each
    form of the same q, qd and values gives CRBA's M, RNEA's c and Pinocchio's g."""
    table, links, values = rpr_robot()
    model = RobotModel.from_dh(table, links, G0)
    pin_model = PinocchioBuilder(table, links, ()).model([])
    pin_model.gravity = pin.Motion(np.array(G0), np.zeros(3))
    data = pin_model.createData()
    q, qd = np.array([0.4, 0.25, -1.1]), np.array([0.7, -0.3, 1.2])
    g_ref = pin.computeGeneralizedGravity(pin_model, data, q)
    M_ref, c_ref = pin.crba(pin_model, data, q), pin.rnea(pin_model, data, q, qd, np.zeros(3)) - g_ref
    M_ref = np.triu(M_ref) + np.triu(M_ref, 1).T  # crba fills the upper triangle
    strided = np.zeros(6)
    strided[::2] = q
    forms = {"array": q, "list": q.tolist(), "tuple": tuple(q), "strided view": strided[::2],
             "column": q.reshape(3, 1), "float32": q.astype(np.float32), "numpy scalars": list(q),
             "read-only": np.frombuffer(q.tobytes())}
    M_bound, c_bound, g_bound = model.M_function(), model.c_function(), model.g_function()
    for name, x in forms.items():
        tol = 1e-6 if name == "float32" else 1e-12
        for M in (model.M_num(x), M_bound(x)):
            np.testing.assert_allclose(M, M_ref, rtol=0, atol=tol, err_msg=name)
        for c in (model.c_num(x, qd), c_bound(x, qd), model.c_num(q, x if name != "column" else qd)):
            assert c.shape == (3,)
        np.testing.assert_allclose(model.c_num(x, qd), c_ref, rtol=0, atol=tol * 10, err_msg=name)
        np.testing.assert_allclose(g_bound(x), g_ref, rtol=0, atol=tol * 10, err_msg=name)
    np.testing.assert_allclose(model.M_num([0, 0, 0]), model.M_num(np.zeros(3)), rtol=0, atol=0)  # integers


@pytest.mark.parametrize("bad, named", [([0.1] * 5, "q must have 6 entries"), ([0.1, np.nan] * 3, "q must be finite"),
                                        ([0.1, -np.inf] * 3, "q must be finite"), ("abcdef", "q must be numbers"),
                                        ([0.1, None] * 3, "q must be"), ([[0.1] * 6] * 2, "q must have 6 entries")])
def test_a_wrong_q_is_a_value_error_that_names_it_on_every_path(bad, named):
    table, links, values = puma_generic()
    model = RobotModel.from_dh(table, links, G0)
    p = [values[s] for s in model.params]
    qd = np.zeros(6)
    cases = [lambda: model.M_num(bad, p), lambda: model.c_num(bad, qd, p), lambda: model.g_num(bad, p),
             lambda: model.M_function(p)(bad), lambda: model.c_function(p)(bad, qd), lambda: model.g_function(p)(bad)]
    for call in cases:
        with pytest.raises(ValueError, match=named):
            call()
    with pytest.raises(ValueError, match="qd must"):
        model.c_num(np.zeros(6), [np.nan] * 6, p)
    with pytest.raises(ValueError, match="values"):
        model.M_num(np.zeros(6), p[:-1])
    with pytest.raises(ValueError, match="values"):
        model.M_num(np.zeros(6), [True] + p[1:])
    with pytest.raises(ValueError, match="values"):
        model.g_num(np.zeros(6), [np.nan] + p[1:])


def test_the_compiled_calls_keep_no_memory():
    """A million calls of the C wrapper (new arrays, lists read in place, errors) hold no memory after."""
    import gc
    import tracemalloc

    table, links, values = rpr_robot()
    model = RobotModel.from_dh(table, links, G0)
    q, qd = np.array([0.4, 0.25, -1.1]), [0.7, -0.3, 1.2]
    M = model.M_function()

    def calls(k):
        for _ in range(k):
            model.M_num(q)
            M(q.tolist())
            model.c_num(q, qd)
            try:
                M([0.0, np.nan, 0.0])
            except ValueError:
                pass

    calls(1000)
    gc.collect()
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    calls(20000)
    gc.collect()
    grown = tracemalloc.get_traced_memory()[0] - before
    tracemalloc.stop()
    assert grown < 20000, grown  # 80,000 calls: a leak of one array a call would be megabytes
