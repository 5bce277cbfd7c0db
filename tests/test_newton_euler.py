"""The recursive Newton-Euler algorithm (robots.newton_euler) against values obtained without it:
the textbook planar 2R written by hand, Pinocchio's RNEA (tau and, through pinocchio_recursion, every
vector of the recursion), the Lagrange model M qdd + c + g, and finite differences of the link
velocities of the moving-frames recursion."""
import numpy as np
import pytest
import sympy as sp

from helpers.exercises import dynamics as D
from helpers.robots.dh import dh_table
from helpers.robots.lagrange import RobotModel
from helpers.robots.moving_frames import LinkInertia, moving_frames, velocity_symbols
from helpers.robots.newton_euler import MISTAKES, NewtonEuler, acceleration_symbols, newton_euler_symbolic
from helpers.robots.pinocchio_model import PinocchioBuilder
from helpers.robots.pinocchio_recursion import rnea_vectors
from helpers.ui.latex import same

from finite_differences import central_difference

l1, l2, d1, d2, m1, m2, I1, I2, g0 = sp.symbols("l1 l2 d1 d2 m1 m2 I1 I2 g0", positive=True)


def planar_2r():
    table = dh_table([(0, l1, 0, None), (0, l2, 0, None)], "RR")
    links = [LinkInertia(m1, sp.Matrix([d1 - l1, 0, 0]), sp.diag(0, 0, I1)),
             LinkInertia(m2, sp.Matrix([d2 - l2, 0, 0]), sp.diag(0, 0, I2))]
    return table, links


def random_robots(seed: int, count: int, inertia: str = "principal"):
    """(table, links, params, values) of random 2-3 joint DH robots of the ex1 family's kinds."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        n = int(rng.integers(2, 4))
        params = D.Params(tuple(D._draw_joint(rng, i == 0, n) for i in range(n)), inertia)
        if D.structural_reason(params):
            continue
        R = D.robot(params)
        out.append((R.table, list(R.links), R.params, [float(rng.uniform(0.5, 2.0)) for _ in R.params]))
    return out


def test_planar_2r_torques_are_the_textbook_ones():
    table, links = planar_2r()
    q1, q2 = table.q
    qd1, qd2 = velocity_symbols(table.q)
    qdd1, qdd2 = acceleration_symbols(table.q)
    tau = newton_euler_symbolic(table, links, sp.Matrix([0, -g0, 0])).tau
    c2, s2 = sp.cos(q2), sp.sin(q2)
    c1, c12 = sp.cos(q1), sp.cos(q1 + q2)
    # Siciliano et al. (7.82), written out by hand
    M11 = I1 + I2 + m1 * d1**2 + m2 * (l1**2 + d2**2 + 2 * l1 * d2 * c2)
    M12 = I2 + m2 * (d2**2 + l1 * d2 * c2)
    M22 = I2 + m2 * d2**2
    h = m2 * l1 * d2 * s2
    textbook = sp.Matrix([M11 * qdd1 + M12 * qdd2 - h * (2 * qd1 * qd2 + qd2**2) + (m1 * d1 + m2 * l1) * g0 * c1 + m2 * d2 * g0 * c12,
                          M12 * qdd1 + M22 * qdd2 + h * qd1**2 + m2 * d2 * g0 * c12])
    assert same(tau, textbook)


def test_planar_2r_last_link_vectors_by_hand():
    """Link 2 of the planar 2R: w = (0, 0, qd1 + qd2), and the force on it is m2 (a_c2 - g0)."""
    table, links = planar_2r()
    qd1, qd2 = velocity_symbols(table.q)
    qdd1, qdd2 = acceleration_symbols(table.q)
    res = newton_euler_symbolic(table, links, sp.zeros(3, 1))
    assert res.omega[1] == sp.Matrix([0, 0, qd1 + qd2])
    assert res.omega_dot[1] == sp.Matrix([0, 0, qdd1 + qdd2])
    q2 = table.q[1]
    # O_2 seen in frame 2 from the rotating joint 1 and 2: a_c2 by hand (point at d2 along x2)
    w1, w12, a1 = qd1, qd1 + qd2, qdd1
    hand = sp.Matrix([-l1 * (w1**2 * sp.cos(q2) - a1 * sp.sin(q2)) - d2 * w12**2,
                      l1 * (w1**2 * sp.sin(q2) + a1 * sp.cos(q2)) + d2 * (qdd1 + qdd2), 0])
    assert same(res.a_c[1], hand)
    assert same(res.f[1], m2 * hand)


def test_tau_against_pinocchio_rnea_and_the_lagrange_model():
    G = sp.Symbol("g0", positive=True)
    rng = np.random.default_rng(7)
    for table, links, params, values in random_robots(11, 8):
        ne = NewtonEuler(table, links, params)
        model = RobotModel.from_dh(table, links, sp.Matrix([0, 0, -G]), params=list(params) + [G])
        builder = PinocchioBuilder(table, links, params)
        for _ in range(3):
            q, qd, qdd = rng.normal(size=(3, table.n))
            tau = ne.tau(q, qd, qdd, values, (0, 0, -9.81))
            ref = rnea_vectors(builder, values, q, qd, qdd, (0, 0, -9.81))["tau"]
            v = {**dict(zip(params, values)), G: 9.81}
            lagrange = model.M_num(q, v) @ qdd + model.c_num(q, qd, v) + model.g_num(q, v)
            scale = max(1.0, np.abs(ref).max())
            assert np.abs(tau - ref).max() / scale < 1e-12
            assert np.abs(tau - lagrange).max() / scale < 1e-12


def test_every_vector_of_the_recursion_against_pinocchio():
    rng = np.random.default_rng(8)
    for table, links, params, values in random_robots(12, 8):
        ne = NewtonEuler(table, links, params)
        builder = PinocchioBuilder(table, links, params)
        q, qd, qdd, g = rng.normal(size=(4, table.n))[:3].tolist() + [rng.normal(size=3) * 5]
        mine = ne(q, qd, qdd, values, g)
        ref = rnea_vectors(builder, values, q, qd, qdd, g)
        for key in ("omega", "omega_dot", "a", "a_c", "f", "n"):
            assert np.allclose(np.array(getattr(mine, key)), np.array(ref[key]), rtol=0, atol=1e-12), (table.joint_types, key)


def test_accelerations_are_the_time_derivatives_of_the_moving_frames_velocities():
    """^iwd_i = d/dt ^iw_i and ^ia_i = d/dt ^iv_i + ^iw_i x ^iv_i (frame i rotates with w_i), along
    q(t) = q + qd t + qdd t^2 / 2, by central differences of the moving-frames velocities."""
    rng = np.random.default_rng(9)
    for table, links, params, values in random_robots(13, 6):
        qd_s = velocity_symbols(table.q)
        steps = moving_frames(table, links, qd_s)
        f = sp.lambdify((table.q, qd_s, params), [[*s.omega, *s.v, *s.v_c] for s in steps], modules="numpy")
        q, qd, qdd = rng.normal(size=(3, table.n))
        at = lambda t: np.array(f(q + qd * t + qdd * t**2 / 2, qd + qdd * t, values), dtype=float)  # noqa: E731
        now, rate = at(0.0), central_difference(lambda t: at(t[0]), [0.0], h=1e-5)[..., 0]
        res = NewtonEuler(table, links, params)(q, qd, qdd, values, (0, 0, 0))
        for i in range(table.n):
            w, v, v_c = now[i, :3], now[i, 3:6], now[i, 6:]
            assert np.allclose(res.omega[i], w, atol=1e-12)
            assert np.allclose(res.omega_dot[i], rate[i, :3], atol=1e-7)
            assert np.allclose(res.a[i], rate[i, 3:6] + np.cross(w, v), atol=1e-7)
            assert np.allclose(res.a_c[i], rate[i, 6:] + np.cross(w, v_c), atol=1e-7)


def test_symbolic_and_numeric_recursions_agree():
    G = sp.Symbol("g0", positive=True)
    rng = np.random.default_rng(10)
    for table, links, params, values in random_robots(14, 4, "cylinder"):
        sym = newton_euler_symbolic(table, links, sp.Matrix([0, -G, 0]))
        q, qd, qdd = rng.normal(size=(3, table.n))
        sub = {**dict(zip(params, values)), G: 9.81, **dict(zip(table.q, q)),
               **dict(zip(velocity_symbols(table.q), qd)), **dict(zip(acceleration_symbols(table.q), qdd))}
        num = NewtonEuler(table, links, params)(q, qd, qdd, values, (0, -9.81, 0))
        for key in ("omega", "omega_dot", "a_c", "f", "n"):
            for a, b in zip(getattr(sym, key), getattr(num, key)):
                assert np.allclose(np.array(a.subs(sub), dtype=float).ravel(), b, atol=1e-10), key
        assert np.allclose(np.array(sym.tau.subs(sub), dtype=float).ravel(), num.tau, atol=1e-10)


def test_the_mistakes_are_what_their_names_say():
    table, links, params, values = random_robots(15, 1)[0]
    ne = NewtonEuler(table, links, params)
    q, qd, qdd = np.random.default_rng(1).normal(size=(3, table.n))
    g = np.array([1.0, -2.0, -9.0])  # oblique: it acts on every robot
    right = ne(q, qd, qdd, values, g)
    assert np.allclose(ne(q, qd, qdd, values, g, mistake="no_gravity").tau, ne.tau(q, qd, qdd, values, (0, 0, 0)))
    assert np.allclose(ne(q, qd, qdd, values, g, mistake="gravity_sign").tau, ne.tau(q, qd, qdd, values, -g))
    # at rest, only gravity acts: no velocity term can matter
    for mistake in ("no_euler", "no_centripetal", "no_coupling"):
        assert np.allclose(ne(q, 0 * qd, 0 * qdd, values, g, mistake=mistake).tau, ne.tau(q, 0 * qd, 0 * qdd, values, g))
    assert all(np.abs(ne(q, qd, qdd, values, g, mistake=m).tau - right.tau).max() > 1e-6 for m in ("no_gravity", "no_euler"))


def test_bad_input_is_a_value_error_that_names_it():
    table, links = planar_2r()
    ne = NewtonEuler(table, links, (l1, l2, d1, d2, m1, m2, I1, I2))
    values = [1, 1, 0.5, 0.5, 1, 1, 0.1, 0.1]
    with pytest.raises(ValueError, match="^q "):
        ne([0.0], [0, 0], [0, 0], values)
    with pytest.raises(ValueError, match="^qd "):
        ne([0, 0], [np.nan, 0], [0, 0], values)
    with pytest.raises(ValueError, match="^qdd "):
        ne([0, 0], [0, 0], [0, 0, 0], values)
    with pytest.raises(ValueError, match="^g0 "):
        ne([0, 0], [0, 0], [0, 0], values, g0=(0, 9.81))
    with pytest.raises(ValueError, match="values"):
        ne([0, 0], [0, 0], [0, 0], values[:-1])
    with pytest.raises(ValueError, match="mass of link 1"):
        ne([0, 0], [0, 0], [0, 0], [1, 1, 0.5, 0.5, -1, 1, 0.1, 0.1])
    with pytest.raises(ValueError, match="mistake"):
        ne([0, 0], [0, 0], [0, 0], values, mistake="craig")
    with pytest.raises(ValueError, match="params"):
        NewtonEuler(table, links, (l1, l2))
    with pytest.raises(ValueError, match="links"):
        NewtonEuler(table, links[:1], ())
    with pytest.raises(ValueError, match="g0"):
        newton_euler_symbolic(table, links, [0, 1])
    with pytest.raises(ValueError, match="qd"):
        newton_euler_symbolic(table, links, [0, 0, -g0], qd=(sp.Symbol("x"),))
    assert set(MISTAKES) >= {"no_gravity", "gravity_sign", "modified_dh"}
