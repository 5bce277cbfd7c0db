"""The planar 2R arm of ``catalog.planar_2r`` with numbers: kinematics, inverse kinematics and its model.

DH rows (alpha_i, a_i, d_i, theta_i) = (0, l_i, 0, q_i), so that (``planar.planar_dh_position``)

    p(q)        = (l1 c1 + l2 c12,  l1 s1 + l2 s12),          c12 = cos(q1 + q2), ...
    J(q)        = dp/dq = [[-l1 s1 - l2 s12, -l2 s12],
                           [ l1 c1 + l2 c12,  l2 c12]],        det J = l1 l2 sin q2
    Jdot(q, qd) qd = d/dq (J qd) qd                             (the velocity-product term of pdd = J qdd + Jdot qd)

Inverse kinematics of a point p at distance r = |p| from the base (|l1 - l2| <= r <= l1 + l2):

    cos q2 = (r^2 - l1^2 - l2^2) / (2 l1 l2),   q2 = +-arccos(...)   (elbow: +1 gives q2 >= 0)
    q1     = atan2(p_y, p_x) - atan2(l2 sin q2, l1 + l2 cos q2).

The model M(q) qdd + c(q, qd) + g(q) = tau is ``RobotModel.from_dh`` of the catalog's table and links
(CoM on x_i at distance d_i from joint i, inertia I_iz about the normal to the plane), with gravity
g0 along -y0 (a vertical plane; g0 = 0 for a horizontal one). Its parameters, in the order of
``MODEL_PARAMS``: I_1z, I_2z, d1, d2, g0, l1, m1, m2 (sorted by name).

Its five dynamic coefficients, the form the exercises print (``dynamic_coefficients``, ``coefficient_model``):

    M = [[a1 + 2 a2 c2, a3 + a2 c2], [a3 + a2 c2, a3]],   c = a2 s2 (-(2 qd1 qd2 + qd2^2), qd1^2),
    g = (a4 c1 + a5 c12, a5 c12),
    a1 = I_1z + m1 d1^2 + I_2z + m2 (l1^2 + d2^2),  a2 = m2 l1 d2,  a3 = I_2z + m2 d2^2,
    a4 = g0 (m1 d1 + m2 l1),  a5 = g0 m2 d2.

Every function is derived once with sympy and lambdified; numeric calls never run sympy. The same arm
in Pinocchio (``pinocchio_model``) is the independent side of the checks.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import sympy as sp

from helpers.robots import checks
from helpers.robots.catalog import planar_2r
from helpers.robots.lagrange import RobotModel
from helpers.robots.moving_frames import velocity_symbols
from helpers.robots.pinocchio_model import PinocchioBuilder, crba_M
from helpers.robots.planar import planar_dh_position

G0 = sp.Symbol("g0", nonnegative=True)


@lru_cache(maxsize=None)
def kinematics():
    """(p, J, Jdot qd lambdified with math, then their sympy forms) of the planar 2R, made once."""
    robot = planar_2r()
    q = robot.table.q
    qd = velocity_symbols(q)
    l1, l2 = robot.params[2], robot.params[3]
    p, _ = planar_dh_position(robot.table)
    J = p.jacobian(q)
    Jdot_qd = (J * sp.Matrix(qd)).jacobian(q) * sp.Matrix(qd)
    args = (q, (l1, l2))
    return (sp.lambdify(args, list(p), "math"), sp.lambdify(args, J.tolist(), "math"),
            sp.lambdify((q, qd, (l1, l2)), list(Jdot_qd), "math"), p, J, Jdot_qd)


def _lengths(lengths) -> tuple[float, float]:
    return tuple(checks.positive_vector(lengths, 2, "lengths"))


def position(q, lengths) -> np.ndarray:
    """p(q) in frame 0 [m]."""
    return np.array(kinematics()[0](checks.finite_vector(q, 2, "q"), _lengths(lengths)))


def jacobian(q, lengths) -> np.ndarray:
    """J(q) = dp/dq (2 x 2)."""
    return np.array(kinematics()[1](checks.finite_vector(q, 2, "q"), _lengths(lengths)))


def jacobian_dot_qd(q, qd, lengths) -> np.ndarray:
    """Jdot(q, qd) qd, the term of pdd = J qdd + Jdot qd."""
    return np.array(kinematics()[2](checks.finite_vector(q, 2, "q"), checks.finite_vector(qd, 2, "qd"),
                                     _lengths(lengths)))


def inverse_kinematics(p, lengths, elbow: int = 1) -> np.ndarray:
    """q with p(q) = p, elbow +1 (q2 >= 0) or -1 (module docstring); ValueError naming p when out of reach."""
    px, py = checks.finite_vector(p, 2, "p")
    l1, l2 = _lengths(lengths)
    if elbow not in (1, -1):
        raise ValueError(f"elbow must be +1 or -1, got {elbow!r}")
    c2 = (px * px + py * py - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    if not -1.0 <= c2 <= 1.0:
        raise ValueError(f"p = ({px:g}, {py:g}) is out of reach of links {l1:g}, {l2:g} "
                         f"(|p| must lie in [{abs(l1 - l2):g}, {l1 + l2:g}])")
    q2 = elbow * math.acos(c2)
    q1 = math.atan2(py, px) - math.atan2(l2 * math.sin(q2), l1 + l2 * math.cos(q2))
    return np.array([q1, q2])


#: The names of the model's parameters, in the order of ``model().params``.
MODEL_PARAMS = ("I_1z", "I_2z", "d1", "d2", "g0", "l1", "m1", "m2")


@lru_cache(maxsize=None)
def model() -> RobotModel:
    """M, c, g of the 2R (module docstring), symbolic in the parameters of ``MODEL_PARAMS`` and lambdified."""
    robot = planar_2r()
    mo = RobotModel.from_dh(robot.table, robot.links, g0=(0, -G0, 0))
    names = tuple(s.name for s in mo.params)
    if names != MODEL_PARAMS:  # a guard on the order the callers rely on
        raise RuntimeError(f"the 2R model's parameters are {names}, expected {MODEL_PARAMS}")
    return mo


def parameter_values(m, d, I, lengths, g0: float) -> dict:
    """The model's parameter values from the link masses m, CoM distances d, inertias I (about the CoM,
    normal to the plane), the lengths and gravity g0 (0 for a horizontal plane), each checked."""
    m = checks.positive_vector(m, 2, "m")
    d = checks.positive_vector(d, 2, "d")
    I = checks.positive_vector(I, 2, "I")
    l1, _ = _lengths(lengths)
    g0 = checks.nonnegative(g0, "g0")
    by_name = {"d1": d[0], "d2": d[1], "g0": g0, "I_1z": I[0], "I_2z": I[1], "l1": l1, "m1": m[0], "m2": m[1]}
    return {s: float(by_name[s.name]) for s in model().params}


def dynamic_coefficients(values: dict) -> tuple[float, ...]:
    """a1 ... a5 of the module docstring, read off ``model()`` with ``values`` at chosen configurations:
    a3 = M22(0), a2 = M12(0) - a3, a1 = M11(q2 = pi/2), a4 = g1(q1 = 0, q2 = pi/2), a5 = g2(0)."""
    mo = model()
    a3 = mo.M_num((0.0, 0.0), values)[1, 1]
    a2 = mo.M_num((0.0, 0.0), values)[0, 1] - a3
    a1 = mo.M_num((0.0, math.pi / 2), values)[0, 0]
    a4 = mo.g_num((0.0, math.pi / 2), values)[0]
    a5 = mo.g_num((0.0, 0.0), values)[1]
    return tuple(float(x) for x in (a1, a2, a3, a4, a5))


def coefficient_model(a, q, qd) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """M(q), c(q, qd), g(q) of the module docstring's formulas with the coefficients a = (a1, ..., a5)."""
    a1, a2, a3, a4, a5 = a
    c2, s2, c1, c12 = math.cos(q[1]), math.sin(q[1]), math.cos(q[0]), math.cos(q[0] + q[1])
    M = np.array([[a1 + 2 * a2 * c2, a3 + a2 * c2], [a3 + a2 * c2, a3]])
    c = a2 * s2 * np.array([-(2 * qd[0] * qd[1] + qd[1] ** 2), qd[0] ** 2])
    g = np.array([a4 * c1 + a5 * c12, a5 * c12])
    return M, c, g


def pinocchio_builder() -> PinocchioBuilder:
    """The catalog's 2R as a Pinocchio model builder (``pinocchio_values`` gives its numbers)."""
    robot = planar_2r()
    return PinocchioBuilder(robot.table, robot.links, robot.params)


def pinocchio_values(m, d, I, lengths) -> dict:
    """The catalog's parameters from the link masses m, CoM distances d, inertias I about the normal to
    the plane and the lengths (the inertias about x_i, which do not act in the plane, are 0)."""
    by_name = {"m1": m[0], "m2": m[1], "l1": lengths[0], "l2": lengths[1], "d1": d[0], "d2": d[1],
               "I_1x": 0.0, "I_1z": I[0], "I_2x": 0.0, "I_2z": I[1]}
    return {s: by_name[s.name] for s in planar_2r().params}


def pinocchio_model(m, d, I, lengths, g0: float):
    """The same arm in Pinocchio, with gravity g0 along -y0."""
    model = pinocchio_builder().model(pinocchio_values(m, d, I, lengths))
    model.gravity.linear = np.array([0.0, -g0, 0.0])
    return model


def coefficient_model_error(model, a, rng: np.random.Generator, samples: int = 5) -> float:
    """max over ``samples`` random states (q in [-pi, pi], qd in [-2, 2]) of the differences of
    ``coefficient_model(a)``'s M, c + g and g from Pinocchio's CRBA, RNEA (qdd = 0) and generalized
    gravity on ``model``, each relative to max(1, |M_pin|, |h_pin|)."""
    import pinocchio as pin

    data = model.createData()
    worst = 0.0
    for _ in range(samples):
        q, qd = rng.uniform(-math.pi, math.pi, 2), rng.uniform(-2, 2, 2)
        M, c, g = coefficient_model(a, q, qd)
        M_pin = crba_M(model, q, data)
        h_pin = np.array(pin.rnea(model, data, q, qd, np.zeros(2)))
        g_pin = np.array(pin.computeGeneralizedGravity(model, data, q))
        scale = max(1.0, np.abs(M_pin).max(), np.abs(h_pin).max())
        worst = max(worst, np.abs(M - M_pin).max() / scale, np.abs(c + g - h_pin).max() / scale,
                    np.abs(g - g_pin).max() / scale)
    return worst
