"""Exercise 4: the PR robot's model against independent derivations, and the residual's theory."""
import numpy as np
import pytest
import sympy as sp
import sympy.physics.mechanics as me

from helpers.robots.dh import dh_table
from helpers.exams.june2024.ex4 import printed_vs_derived
from helpers.robots.lagrange import RobotModel, potential_energy_dh
from helpers.robots.moving_frames import LinkInertia, kinetic_energy, moving_frames, velocity_symbols
from helpers.robots.pr_robot import PARAMS, QD, Q, I_c2, d_c2, g0, m1, m2, pr_model
from helpers.exams.june2024.ex4 import VALUES
from helpers.control.fault_sim import Fault, simulate
from helpers.control.residual import residual_rate

NUM = [VALUES[p] for p in PARAMS]


def test_model_matches_sympy_mechanics_lagranges_method():
    """Points, a rigid body and gravity *forces* (not U) in sympy.physics.mechanics: M qdd = forcing."""
    a, b = me.dynamicsymbols("a b")
    ad, bd = me.dynamicsymbols("a b", 1)
    N = me.ReferenceFrame("N")  # x horizontal, z down along gravity
    O = me.Point("O")
    O.set_vel(N, 0)
    B = N.orientnew("B", "Axis", [b, N.y])
    carriage = O.locatenew("P1", a * N.z)
    carriage.set_vel(N, carriage.pos_from(O).dt(N))
    com2 = carriage.locatenew("C2", d_c2 * B.x)
    com2.set_vel(N, com2.pos_from(O).dt(N))
    Ix, Iz = sp.symbols("Ix Iz", positive=True)  # they do not act in planar motion about y
    link1 = me.Particle("link1", carriage, m1)
    link2 = me.RigidBody("link2", com2, B, m2, (me.inertia(B, Ix, I_c2, Iz), com2))
    lm = me.LagrangesMethod(me.Lagrangian(N, link1, link2), [a, b],
                            forcelist=[(carriage, m1 * g0 * N.z), (com2, m2 * g0 * N.z)], frame=N)
    lm.form_lagranges_equations()
    plain = {ad: QD[0], bd: QD[1], a: Q[0], b: Q[1]}
    M_ref = me.msubs(lm.mass_matrix, plain)
    c_plus_g_ref = -me.msubs(lm.forcing, plain)  # M qdd = u - c - g with u = 0
    model = pr_model()
    assert sp.simplify(model.M - M_ref) == sp.zeros(2, 2)
    assert sp.simplify(model.c + model.g - c_plus_g_ref) == sp.zeros(2, 1)
    assert sp.simplify(model.g - c_plus_g_ref.subs({QD[0]: 0, QD[1]: 0})) == sp.zeros(2, 1)


def lagrangian(q, qd):
    """L = T - U written by hand from the geometry, numbers only (x horizontal, z down)."""
    m1v, m2v, d, I, g = NUM
    v_c2 = np.array([-d * np.sin(q[1]) * qd[1], qd[0] - d * np.cos(q[1]) * qd[1]])
    T = 0.5 * m1v * qd[0] ** 2 + 0.5 * m2v * v_c2 @ v_c2 + 0.5 * I * qd[1] ** 2
    U = -m1v * g * q[0] - m2v * g * (q[0] - d * np.sin(q[1]))
    return T - U


def test_model_satisfies_euler_lagrange_by_finite_differences():
    """u = d/dt dL/dqd - dL/dq along q(t) (central differences) equals M qdd + c + g of the model."""
    model, h = pr_model(), 1e-4

    def path(t):
        return np.array([0.3 + 0.2 * np.sin(2 * t), 0.7 - 1.1 * np.cos(3 * t)])

    def dL(q, qd, which):
        grad = np.zeros(2)
        for i in range(2):
            e = np.eye(2)[i] * h
            plus = (q + e, qd) if which == "q" else (q, qd + e)
            minus = (q - e, qd) if which == "q" else (q, qd - e)
            grad[i] = (lagrangian(*plus) - lagrangian(*minus)) / (2 * h)
        return grad

    for t in (0.0, 0.4, 1.3):
        q = path(t)
        qd = (path(t + h) - path(t - h)) / (2 * h)
        qdd = (path(t + h) - 2 * q + path(t - h)) / h**2
        p_at = lambda s: dL(path(s), (path(s + h) - path(s - h)) / (2 * h), "qd")  # noqa: E731
        u_fd = (p_at(t + h) - p_at(t - h)) / (2 * h) - dL(q, qd, "q")
        u_model = model.M_num(q, NUM) @ qdd + model.c_num(q, qd, NUM) + model.g_num(q, NUM)
        assert np.allclose(u_model, u_fd, atol=1e-4), (t, u_model, u_fd)


def test_free_motion_conserves_energy():
    """With u = 0 and no fault, T + U (hand-written) stays constant along the simulator's solution."""
    model = pr_model()
    sim = simulate(model, VALUES, lambda *_: np.zeros(2), Fault("none"), (0.1, 0.3), (0.5, -2.0), 2.0, 200.0)
    m1v, m2v, d, I, g = NUM
    E = []
    for q, qd in zip(sim.q, sim.qd):
        v_c2 = np.array([-d * np.sin(q[1]) * qd[1], qd[0] - d * np.cos(q[1]) * qd[1]])
        E.append(0.5 * m1v * qd[0] ** 2 + 0.5 * m2v * v_c2 @ v_c2 + 0.5 * I * qd[1] ** 2
                 - m1v * g * q[0] - m2v * g * (q[0] - d * np.sin(q[1])))
    assert sim.q[-1, 0] > 10.0  # it really falls along q1
    assert np.ptp(E) < 1e-6 * np.abs(E).max()


def test_printed_model_and_residual_agree_with_the_derivation():
    rows = {name: equal for name, _p, _d, equal in printed_vs_derived()}
    assert set(rows) >= {"M", "c", "g", "alpha_1", "p_1", "(16) integrand", "(16) outside the integral", "d(16)/dt"}
    assert all(rows.values()), rows


def test_a_wrong_printed_sign_would_be_caught():
    """The comparison is not vacuous: a flipped sign of g_2 is reported as different."""
    import helpers.exams.june2024.ex4 as ex4

    saved = ex4.PRINTED["g"]
    ex4.PRINTED["g"] = g0 * sp.Matrix([-(m1 + m2), -m2 * d_c2 * sp.cos(Q[1])])
    try:
        rows = {name: equal for name, _p, _d, equal in printed_vs_derived()}
    finally:
        ex4.PRINTED["g"] = saved
    assert rows["g"] is False and rows["M"] is True


def planar_2r_under_gravity() -> RobotModel:
    l1, l2, d1, d2, M1, M2, I1, I2, G = sp.symbols("l1 l2 d1 d2 M1 M2 I1 I2 G", positive=True)
    table = dh_table([(0, l1, 0, None), (0, l2, 0, None)], "RR")
    links = [LinkInertia(M1, sp.Matrix([d1 - l1, 0, 0]), sp.diag(0, 0, I1)),
             LinkInertia(M2, sp.Matrix([d2 - l2, 0, 0]), sp.diag(0, 0, I2))]
    qd = velocity_symbols(table.q)
    T = kinetic_energy(moving_frames(table, links, qd))
    U = potential_energy_dh(table, links, sp.Matrix([0, -G, 0]))
    return RobotModel.from_energies(T, U, table.q, qd, (l1, l2, d1, d2, M1, M2, I1, I2, G))


@pytest.mark.parametrize("make", [pr_model, planar_2r_under_gravity], ids=["PR", "2R"])
def test_residual_rate_is_a_first_order_filter_of_the_fault(make):
    rdot, s = residual_rate(make())
    expected = sp.Matrix([k * (uf - r) for k, uf, r in zip(s["k"], s["u_f"], s["r"])])
    assert sp.simplify(rdot - expected) == sp.zeros(2, 1)
