"""An independent check of M(q): the same DH robot as a Pinocchio model, whose CRBA gives M(q).

A standard DH row i is ^{i-1}A_i = Rot_z(theta_i) Trans_z(d_i) Trans_x(a_i) Rot_x(alpha_i). Joint i
turns (R) or slides (P) along z_{i-1}, so in Pinocchio

    joint i:       JointModelRZ / JointModelPZ, placed at frame i-1 of the zero configuration,
                   i.e. after the constant part X_{i-1} of the previous row;
    X_i:           Rot_z(theta_i - q_i) Trans_z(d_i) Trans_x(a_i) Rot_x(alpha_i)   (revolute)
                   Rot_z(theta_i) Trans_z(d_i - q_i) Trans_x(a_i) Rot_x(alpha_i)   (prismatic),
    body of link i: appended to joint i with placement X_i, since its CoM and inertia are given
                   in frame i: pin.Inertia(m_i, ^ir_ci, ^iI_ci).

``pin.crba`` runs the Composite Rigid Body Algorithm, which shares no code with the moving-frames
derivation. In Pinocchio 4.1 it fills the whole symmetric M, in a buffer that the next call reuses:
``crba_M`` returns a copy.

``link_velocities`` reads the other moving-frames results off the same model: Pinocchio's
``forwardKinematics`` gives the spatial velocity of each joint frame in that frame, and frame i of
the DH table is the joint frame moved by X_i, so that

    (^iw_i, ^iv_i) = X_i^{-1} . v_joint_i          (the motion of frame i, expressed in frame i),
    ^iv_ci = ^iv_i + ^iw_i x ^ir_ci,   T_i = 1/2 v_joint_i^T I_i v_joint_i   (I_i: spatial inertia).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin
import sympy as sp

from helpers.robots import checks
from helpers.robots.dh import DHTable
from helpers.robots.moving_frames import LinkInertia


def _rot_z(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rot_x(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def constant_part(theta, d, a, alpha) -> pin.SE3:
    """Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha), with numbers."""
    Rz = _rot_z(theta)
    return pin.SE3(Rz @ _rot_x(alpha), Rz @ np.array([a, 0.0, 0.0]) + np.array([0.0, 0.0, d]))


def _numbers_needed(table: DHTable, links: list[LinkInertia]) -> list[sp.Expr]:
    """Per link: theta, d (without q_i), a, alpha, m, r_c (3), I_c (9): 17 expressions."""
    out = []
    for row, qi, link in zip(table.rows, table.q, links):
        out += [row.theta - qi if row.joint == "R" else row.theta, row.d - qi if row.joint == "P" else row.d,
                row.a, row.alpha, link.m, *sp.Matrix(link.r_c), *sp.Matrix(link.I_c)]
    return [sp.sympify(e) for e in out]


class PinocchioBuilder:
    """Pinocchio models of one DH robot for many numeric parameter values (lambdified once)."""

    def __init__(self, table: DHTable, links: list[LinkInertia], params):
        if len(links) != table.n:
            raise ValueError(f"{table.n} joints but inertial data for {len(links)} links")
        self.table, self.params = table, tuple(params)
        exprs = _numbers_needed(table, links)
        free = set().union(*(e.free_symbols for e in exprs)) - set(self.params)
        if free:
            raise ValueError(f"the robot also depends on {sorted(map(str, free))}: add them to params")
        self._f = sp.lambdify([self.params], exprs, modules="numpy")

    def numbers(self, values) -> np.ndarray:
        """The 17 numbers per link (theta, d without q_i, a, alpha, m, r_c, I_c) for ``values``."""
        x = np.array(self._f(checks.parameter_values(self.params, values)), dtype=float)
        if not np.all(np.isfinite(x)):
            raise ValueError("values: the parameter values give non-finite link data")
        return x

    def model(self, values, physical: bool = True) -> pin.Model:
        """The model for ``values``: a dict {symbol: number} or a sequence in the order of params.

        With ``physical`` every link must get a mass >= 0 (a massless link is real data:
        ``helpers.robots.checks``) and a positive semidefinite inertia tensor
        (``checks.inertia_tensor``); ``physical=False`` allows any numbers (a rank computation).
        """
        x = self.numbers(values)
        if physical:
            for i in range(self.table.n):
                checks.nonnegative(x[17 * i + 4], f"values: the mass of link {i + 1}")
                checks.inertia_tensor(x[17 * i + 8: 17 * i + 17].reshape(3, 3).tolist(), f"values: I_c of link {i + 1}")
        model = pin.Model()
        parent, placement = 0, pin.SE3.Identity()
        for i, row in enumerate(self.table.rows):
            theta, d, a, alpha, m = x[17 * i: 17 * i + 5]
            r_c, I_c = x[17 * i + 5: 17 * i + 8], x[17 * i + 8: 17 * i + 17].reshape(3, 3)
            joint = pin.JointModelRZ() if row.joint == "R" else pin.JointModelPZ()
            jid = model.addJoint(parent, joint, placement, f"joint{i + 1}")
            X = constant_part(theta, d, a, alpha)
            model.appendBodyToJoint(jid, pin.Inertia(m, r_c, I_c), X)
            parent, placement = jid, X
        return model


def link_velocities(builder: PinocchioBuilder, values, q, qd, physical: bool = True) -> list[dict[str, np.ndarray | float]]:
    """Per link i, from Pinocchio alone: ^iw_i, ^iv_i, ^iv_ci (in DH frame i) and T_i (module docstring).

    ``physical`` as in ``PinocchioBuilder.model``."""
    q, qd = (np.asarray(x, dtype=float).reshape(-1) for x in (q, qd))
    n = builder.table.n
    if q.shape != (n,) or qd.shape != (n,):
        raise ValueError(f"q and qd must have {n} entries, got {q.size} and {qd.size}")
    x = builder.numbers(values)
    model = builder.model(values, physical)
    data = model.createData()
    pin.forwardKinematics(model, data, q, qd)
    out = []
    for i in range(n):
        theta, d, a, alpha = x[17 * i: 17 * i + 4]
        r_c = x[17 * i + 5: 17 * i + 8]
        v_joint = data.v[i + 1]
        v = constant_part(theta, d, a, alpha).actInv(v_joint)
        omega, v_o = np.array(v.angular), np.array(v.linear)
        out.append({"omega": omega, "v": v_o, "v_c": v_o + np.cross(omega, r_c),
                    "T": 0.5 * float(model.inertias[i + 1].vtiv(v_joint))})
    return out


def pinocchio_model(table: DHTable, links: list[LinkInertia], values: dict) -> pin.Model:
    """The DH robot with numeric link parameters ``values`` {symbol: number}, as a Pinocchio model."""
    return PinocchioBuilder(table, links, tuple(values)).model(values)


def crba_M(model: pin.Model, q, data: pin.Data | None = None) -> np.ndarray:
    """M(q) from Pinocchio's CRBA (a copy: Pinocchio reuses its buffer)."""
    q = checks.finite_vector(q, model.nq, "q")
    data = data or model.createData()
    return np.array(pin.crba(model, data, q), copy=True)


def max_difference_from_pinocchio(M_num, table: DHTable, links: list[LinkInertia], values: dict,
                                  configurations) -> float:
    """max |M(q) - M_CRBA(q)| over the given configurations; ``M_num(q)`` is the function under test."""
    model = pinocchio_model(table, links, values)
    data = model.createData()
    return max(float(np.max(np.abs(M_num(q) - crba_M(model, q, data)))) for q in configurations)


def coefficient_count(table: DHTable, links: list[LinkInertia], params, parameter_samples: int | None = None,
                      seed: int = 2) -> int:
    """The number of minimal coefficients of M(q) qdd, from Pinocchio alone (no symbolic M).

    Random values in [0.2, 1] for the parameters give ``parameter_samples`` Pinocchio models; the
    rank of their sampled inertial terms M(q) qdd (``parametrization.inertial_term_rank``) is the
    dimension of the span of the functions M(.; params) qdd, i.e. the minimal number of coefficients.
    """
    from helpers.robots.parametrization import inertial_term_rank

    params = tuple(params)
    rng = np.random.default_rng(seed)
    K = parameter_samples or len(params) * 2 + 10
    build = PinocchioBuilder(table, links, params)
    models = []
    for _ in range(K):
        model = build.model(rng.uniform(0.2, 1.0, len(params)), physical=False)  # any numbers span the same functions
        models.append((model, model.createData()))
    return inertial_term_rank(lambda q, k: crba_M(models[k][0], q, models[k][1]), table.n, K,
                              state_samples=max(12, K // table.n + 4))
