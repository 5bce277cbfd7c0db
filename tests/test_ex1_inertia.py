"""Exercise 1: M(q) from the moving frames against Pinocchio's CRBA, and the recursion against hand work."""
import numpy as np
import pytest
import sympy as sp

from helpers.exams.june2024 import ex1 as E
from helpers.panels import ex1_moving_frames as P
from helpers.robots.pinocchio_model import PinocchioBuilder, crba_M, max_difference_from_pinocchio
from helpers.robots.catalog import planar_2r, planar_2r_textbook_M, puma_like_6r
from helpers.robots.lagrange import RobotModel
from helpers.robots.moving_frames import inertia_from_kinetic_energy, inertia_from_steps, moving_frames, velocity_symbols

RNG = np.random.default_rng(20240612)


def random_values(params):
    return {p: RNG.uniform(0.2, 1.5) for p in params}


def test_exam_3r_M_agrees_with_pinocchio_crba():
    d = E.derivation()
    for values in (E.cylinder_values(), random_values(E.PARAMS)):
        Q = RNG.uniform(-np.pi, np.pi, (8, 3))
        assert max_difference_from_pinocchio(lambda q: d.model.M_num(q, values), E.TABLE, E.links(), values, Q) < 1e-9


@pytest.mark.parametrize("robot", [planar_2r(), puma_like_6r("simple")], ids=["2R", "6R"])
def test_other_robots_M_agrees_with_pinocchio_crba(robot):
    M = robot.inertia_matrix()
    q, qd = robot.table.q, velocity_symbols(robot.table.q)
    model = RobotModel(q, qd, M, sp.zeros(len(q), 1), sp.zeros(len(q), 1), sp.zeros(len(q), len(q)), robot.params)
    values = random_values(robot.params)
    Q = RNG.uniform(-np.pi, np.pi, (5, len(q)))
    vec = [values[p] for p in robot.params]
    assert max_difference_from_pinocchio(lambda x: model.M_num(x, vec), robot.table, robot.links, values, Q) < 1e-9


def test_planar_2r_M_is_the_textbook_one():
    robot = planar_2r()
    assert sp.simplify(robot.inertia_matrix() - planar_2r_textbook_M(robot.table.q)) == sp.zeros(2, 2)


def test_M_from_the_steps_is_the_hessian_of_T():
    L = E.links()
    steps = moving_frames(E.TABLE, L, E.qd)
    T = sum(s.T for s in steps)
    diff = inertia_from_steps(steps, L, E.qd) - inertia_from_kinetic_energy(T, E.qd)
    assert diff.applyfunc(sp.expand) == sp.zeros(3, 3)


def test_recursion_steps_against_hand_derivation():
    """Hand work: w_i = R_i^T (w_{i-1} + qd_i z), v_i = R_i^T v_{i-1} + w_i x (a_i, 0, 0), v_ci = v_i + w_i x r_ci."""
    c, s = sp.cos, sp.sin
    q1, q2, q3 = E.q
    qd1, qd2, qd3 = E.qd
    a2, a3, dc2, dc3 = E.a2, E.a3, E.d_c2, E.d_c3
    c2, c23, s3 = c(q2), c(q2 + q3), s(q3)
    hand = {
        (1, "omega"): sp.Matrix([0, qd1, 0]), (1, "v_c"): sp.zeros(3, 1),
        (2, "omega"): sp.Matrix([s(q2) * qd1, c2 * qd1, qd2]),
        (2, "v"): sp.Matrix([0, a2 * qd2, -a2 * c2 * qd1]),
        (2, "v_c"): sp.Matrix([0, dc2 * qd2, -dc2 * c2 * qd1]),
        (3, "omega"): sp.Matrix([s(q2 + q3) * qd1, c23 * qd1, qd2 + qd3]),
        (3, "v"): sp.Matrix([a2 * s3 * qd2, a2 * c(q3) * qd2 + a3 * (qd2 + qd3), -(a2 * c2 + a3 * c23) * qd1]),
        # the third entry has d_c3, not a3 as printed
        (3, "v_c"): sp.Matrix([a2 * s3 * qd2, a2 * c(q3) * qd2 + dc3 * (qd2 + qd3), -(a2 * c2 + dc3 * c23) * qd1]),
    }
    steps = E.derivation().steps
    for (i, name), expected in hand.items():
        got = getattr(steps[i - 1], name)
        assert (got - expected).applyfunc(lambda e: sp.expand(sp.expand_trig(e))) == sp.zeros(3, 1), (i, name)


def test_M_entries_against_hand_derivation():
    c2, c3, c23, s2, s23 = sp.cos(E.q2), sp.cos(E.q3), sp.cos(E.q2 + E.q3), sp.sin(E.q2), sp.sin(E.q2 + E.q3)
    m2, m3, a2, dc2, dc3 = E.m2, E.m3, E.a2, E.d_c2, E.d_c3
    M11 = (E.I_c1y + E.I_c2x * s2**2 + (E.I_c2z + m2 * dc2**2) * c2**2 + E.I_c3x * s23**2 + E.I_c3z * c23**2
           + m3 * (a2 * c2 + dc3 * c23) ** 2)
    M22 = E.I_c2z + m2 * dc2**2 + E.I_c3z + m3 * (a2**2 + dc3**2 + 2 * a2 * dc3 * c3)
    M23 = E.I_c3z + m3 * (dc3**2 + a2 * dc3 * c3)
    hand = sp.Matrix([[M11, 0, 0], [0, M22, M23], [0, M23, E.I_c3z + m3 * dc3**2]])
    diff = (E.derivation().M - hand).applyfunc(lambda e: sp.expand(e.rewrite(sp.exp)))
    assert diff == sp.zeros(3, 3)


def test_sign_of_link1_com_does_not_change_M():
    assert (E.derivation(-1).M - E.derivation(+1).M).applyfunc(sp.expand) == sp.zeros(3, 3)


def test_cylinder_values_are_uniform_cylinders_and_reject_bad_input():
    v = E.cylinder_values(m=(4, 3, 2), a=(0.5, 0.4), column=0.6, radius=0.05)
    assert v[E.I_c2z] == pytest.approx(3 * (3 * 0.05**2 + 0.25) / 12)
    assert v[E.I_c3x] == pytest.approx(2 * 0.05**2 / 2)
    assert v[E.d_c2] == pytest.approx(0.25)
    with pytest.raises(ValueError, match="positive"):
        E.cylinder_values(m=(4, -3, 2))
    with pytest.raises(ValueError, match="need 3 masses"):
        E.cylinder_values(m=(4, 3))
    with pytest.raises(ValueError, match="link1_sign"):
        E.links(0)


def test_panel_gives_pinocchio_M_and_T_as_the_quadratic_form():
    r = P.panel_compute(q2=0.3, q3=1.1, m2=2.5, a3=0.35, qd1=0.7, qd2=-0.2, qd3=0.9)
    values = E.cylinder_values((4.0, 2.5, 2.0), (0.5, 0.35))
    model = PinocchioBuilder(E.TABLE, E.links(), E.PARAMS).model(values)
    assert np.allclose(r["M"], crba_M(model, r["q"]), atol=1e-9)
    assert r["T"] == pytest.approx(0.5 * r["qd"] @ r["M"] @ r["qd"], rel=1e-12)
    assert np.allclose(r["frames"][0], np.eye(4))
    assert "M(q)" in P.panel_readout(r)
    with pytest.raises(ValueError):
        P.panel_compute(m1=0.0)


def test_panel_draws_the_arm():
    from matplotlib.figure import Figure

    fig = Figure()
    P.panel_draw(fig, P.panel_compute())
    assert len(fig.axes) == 1


def test_pinocchio_builder_rejects_missing_values():
    with pytest.raises(ValueError, match="missing parameter"):
        PinocchioBuilder(E.TABLE, E.links(), E.PARAMS).model({E.m1: 1.0})
    with pytest.raises(ValueError, match="also depends on"):
        PinocchioBuilder(E.TABLE, E.links(), E.PARAMS[:3])
