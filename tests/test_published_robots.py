"""Published robots go in as published: the Robotics Toolbox's Puma 560 (a massless link 1) and
Stanford arm (a prismatic joint), against the toolbox's own recursive Newton-Euler ``rne``."""
import math

import numpy as np
import pytest
import roboticstoolbox as rtb
import sympy as sp

from helpers.robots.dh import dh_table
from helpers.robots.lagrange import RobotModel
from helpers.robots.moving_frames import LinkInertia
from helpers.robots.published import dh_robot


def rigid_body(robot):
    """The toolbox robot without its drives: rotor inertia 0 and no friction (not link data)."""
    bare = robot.nofriction(coulomb=True, viscous=True)
    for link in bare.links:
        link.Jm = 0.0
    return bare


@pytest.fixture(scope="module", params=["Puma560", "Stanford"])
def published(request):
    robot = getattr(rtb.models.DH, request.param)()
    table, links, g0 = dh_robot(robot)
    return robot, table, links, RobotModel.from_dh(table, links, g0)


def test_the_data_are_the_toolbox_numbers(published):
    robot, table, links, _ = published
    for row, L, link in zip(table.rows, robot.links, links):
        assert float(row.alpha) == L.alpha and float(row.a) == L.a
        assert (row.joint == "P") == bool(L.isprismatic)
        assert float(link.m) == (L.m or 0.0)
        np.testing.assert_array_equal(np.array(link.r_c, dtype=float).reshape(3), L.r)
        np.testing.assert_array_equal(np.array(link.I_c, dtype=float), L.I)


def test_tau_equals_the_toolbox_rne_at_random_states(published):
    robot, table, links, model = published
    bare = rigid_body(robot)
    rng = np.random.default_rng(560)
    worst = 0.0
    for _ in range(20):
        q, qd, qdd = rng.uniform(-2, 2, table.n), rng.uniform(-2, 2, table.n), rng.uniform(-2, 2, table.n)
        if table.joint_types[2] == "P":
            q[2] = rng.uniform(*robot.links[2].qlim)
        tau = model.M_num(q) @ qdd + model.c_num(q, qd) + model.g_num(q)
        expected = np.asarray(bare.rne(q, qd, qdd), dtype=float)
        worst = max(worst, np.abs(tau - expected).max() / max(1.0, np.abs(expected).max()))
    assert worst < 1e-12, worst


def test_gravity_and_inertia_equal_the_toolbox(published):
    robot, table, _, model = published
    bare = rigid_body(robot)
    q = np.linspace(-1.0, 1.2, table.n)
    if table.joint_types[2] == "P":
        q[2] = 0.5
    np.testing.assert_allclose(model.g_num(q), bare.gravload(q), rtol=0, atol=1e-12)
    np.testing.assert_allclose(model.M_num(q), bare.inertia(q), rtol=0, atol=1e-12)


def test_the_puma_has_a_massless_link_one():
    table, links, _ = dh_robot(rtb.models.DH.Puma560())
    assert links[0].m == 0
    assert np.array(links[0].I_c, dtype=float).tolist() == [[0, 0, 0], [0, 0.35, 0], [0, 0, 0]]
    assert table.rows[0].alpha == sp.pi / 2      # the toolbox's pi/2, exactly


def test_a_massless_links_offset_has_no_effect():
    """m = 0 with a CoM offset: the same M and g as with no offset (the offset enters only with m)."""
    q1, q2 = sp.symbols("q1 q2", real=True)
    table = dh_table([(0, 1, 0, None), (0, 1, 0, None)], "RR")
    rod = LinkInertia(2, sp.Matrix([-0.5, 0, 0]), sp.diag(0, 0, sp.Rational(1, 6)))
    g0 = (0, -9.81, 0)
    with_offset = RobotModel.from_dh(table, [LinkInertia(0, sp.Matrix([0.3, -0.2, 0.1]), sp.diag(0, 0, 2)), rod], g0)
    without = RobotModel.from_dh(table, [LinkInertia(0, sp.zeros(3, 1), sp.diag(0, 0, 2)), rod], g0)
    for q in ([0.3, -1.1], [2.0, 0.4]):
        np.testing.assert_allclose(with_offset.M_num(q), without.M_num(q), rtol=0, atol=1e-14)
        np.testing.assert_allclose(with_offset.g_num(q), without.g_num(q), rtol=0, atol=1e-14)
    # link 1 adds exactly its inertia about z to M11 (independently: 2 + the rod's own terms)
    rod_only = RobotModel.from_dh(table, [LinkInertia(0, sp.zeros(3, 1), sp.zeros(3, 3)), rod], g0)
    np.testing.assert_allclose(without.M_num([0.3, -1.1]) - rod_only.M_num([0.3, -1.1]),
                               [[2.0, 0.0], [0.0, 0.0]], rtol=0, atol=1e-14)


@pytest.mark.parametrize("m, I_c, match", [
    (-1.0, sp.eye(3), "m must be >= 0"),
    (0, sp.Matrix([[1, 0.2, 0], [0, 1, 0], [0, 0, 1]]), "I_c must be symmetric"),
    (0, sp.diag(1, -0.1, 1), r"I_c\[2,2\]"),
    (0, sp.Matrix([[1, 2, 0], [2, 1, 0], [0, 0, 1]]), "positive semidefinite"),
])
def test_what_is_still_refused(m, I_c, match):
    with pytest.raises(ValueError, match=match):
        LinkInertia(m, sp.zeros(3, 1), I_c)


def test_a_dh_offset_works_in_the_table_and_the_model():
    """('+', offset): theta = q + offset. The 2R with offset pi/2 on joint 1 is the plain 2R at q1 + pi/2."""
    rod = LinkInertia(1, sp.Matrix([-0.5, 0, 0]), sp.diag(0, 0, sp.Rational(1, 12)))
    shifted = dh_table([(0, 1, 0, ("+", sp.pi / 2)), (0, 1, 0, None)], "RR")
    plain = dh_table([(0, 1, 0, None), (0, 1, 0, None)], "RR")
    assert shifted.rows[0].theta == shifted.q[0] + sp.pi / 2
    g0 = (0, -9.81, 0)
    a, b = RobotModel.from_dh(shifted, [rod, rod], g0), RobotModel.from_dh(plain, [rod, rod], g0)
    for q in ([0.2, 0.7], [-1.0, 2.5]):
        np.testing.assert_allclose(a.g_num(q), b.g_num([q[0] + math.pi / 2, q[1]]), rtol=0, atol=1e-13)
    prismatic = dh_table([(0, 0, ("+", 0.25), 0)], "P")
    assert prismatic.rows[0].d == prismatic.q[0] + 0.25
    with pytest.raises(ValueError, match="row 1 is a R joint, so its theta must be q_1"):
        dh_table([(0, 1, 0, 2 * shifted.q[0])], "R", q=shifted.q[:1])
