"""The shared core against textbook results derived by hand (not by the code under test)."""
import numpy as np
import pytest
import sympy as sp

from helpers.robots.dh import dh_table, forward_kinematics
from helpers.robots.lagrange import RobotModel, mass_matrix_time_derivative, potential_energy_dh
from helpers.robots.moving_frames import LinkInertia, kinetic_energy, moving_frames, velocity_symbols

l1, l2, d1, d2, m1, m2, I1, I2, g0 = sp.symbols("l1 l2 d1 d2 m1 m2 I1 I2 g0", positive=True)


def planar_2r():
    table = dh_table([(0, l1, 0, None), (0, l2, 0, None)], "RR")
    links = [
        LinkInertia(m1, sp.Matrix([d1 - l1, 0, 0]), sp.diag(0, 0, I1)),
        LinkInertia(m2, sp.Matrix([d2 - l2, 0, 0]), sp.diag(0, 0, I2)),
    ]
    return table, links


def test_planar_2r_inertia_matrix_is_the_textbook_one():
    table, links = planar_2r()
    q, qd = table.q, velocity_symbols(table.q)
    T = kinetic_energy(moving_frames(table, links, qd))
    model = RobotModel.from_energies(T, 0, q, qd)
    c2 = sp.cos(q[1])
    textbook = sp.Matrix(
        [
            [I1 + I2 + m1 * d1**2 + m2 * (l1**2 + d2**2 + 2 * l1 * d2 * c2), I2 + m2 * (d2**2 + l1 * d2 * c2)],
            [I2 + m2 * (d2**2 + l1 * d2 * c2), I2 + m2 * d2**2],
        ]
    )
    assert sp.simplify(model.M - textbook) == sp.zeros(2, 2)
    s2 = sp.sin(q[1])
    textbook_c = sp.Matrix([-m2 * l1 * d2 * s2 * (qd[1] ** 2 + 2 * qd[0] * qd[1]), m2 * l1 * d2 * s2 * qd[0] ** 2])
    assert sp.simplify(model.c - textbook_c) == sp.zeros(2, 1)


def test_skew_symmetry_of_Mdot_minus_2S():
    table, links = planar_2r()
    q, qd = table.q, velocity_symbols(table.q)
    model = RobotModel.from_energies(kinetic_energy(moving_frames(table, links, qd)), 0, q, qd)
    N = mass_matrix_time_derivative(model.M, q, qd) - 2 * model.S
    assert sp.simplify(N + N.T) == sp.zeros(2, 2)


def test_gravity_of_planar_2r_in_vertical_plane():
    table, links = planar_2r()
    U = potential_energy_dh(table, links, sp.Matrix([0, -g0, 0]))
    model = RobotModel.from_energies(0, U, table.q, velocity_symbols(table.q))
    c1, c12 = sp.cos(table.q[0]), sp.cos(table.q[0] + table.q[1])
    textbook = sp.Matrix([(m1 * d1 + m2 * l1) * g0 * c1 + m2 * d2 * g0 * c12, m2 * d2 * g0 * c12])
    assert sp.simplify(model.g - textbook) == sp.zeros(2, 1)


def test_prismatic_joint_moves_the_link_along_z_prev():
    d = sp.Symbol("q1", real=True)
    table = dh_table([(0, 0, None, 0)], "P")
    m = sp.Symbol("m", positive=True)
    steps = moving_frames(table, [LinkInertia(m, sp.zeros(3, 1), sp.eye(3))], velocity_symbols(table.q))
    qd1 = velocity_symbols(table.q)[0]
    assert sp.simplify(steps[0].T - m * qd1**2 / 2) == 0
    assert forward_kinematics(table)[0][2, 3] == d


def test_numeric_functions_match_symbolic_and_reject_bad_input():
    table, links = planar_2r()
    q, qd = table.q, velocity_symbols(table.q)
    params = (l1, l2, d1, d2, m1, m2, I1, I2)
    model = RobotModel.from_energies(kinetic_energy(moving_frames(table, links, qd)), 0, q, qd, params)
    values = dict(zip(params, [1.0, 0.8, 0.5, 0.4, 2.0, 1.5, 0.1, 0.05]))
    qv = [0.3, -0.7]
    expected = np.array(model.M.subs(values).subs(dict(zip(q, qv))).evalf(), dtype=float)
    assert np.allclose(model.M_num(qv, values), expected, atol=1e-12)
    with pytest.raises(ValueError, match="q must have 2 entries"):
        model.M_num([0.1], values)
    with pytest.raises(ValueError, match="finite"):
        model.M_num([np.nan, 0.0], values)
    with pytest.raises(ValueError, match="missing parameter"):
        model.M_num(qv, {l1: 1.0})


def test_dh_rejects_a_wrong_joint_type():
    with pytest.raises(ValueError, match="joint type"):
        dh_table([(0, 1, 0, None)], "X")
