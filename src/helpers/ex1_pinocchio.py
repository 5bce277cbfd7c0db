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
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin
import sympy as sp

from .dh import DHTable
from .moving_frames import LinkInertia


def _number(expr, values: dict, what: str) -> float:
    x = sp.sympify(expr).subs(values)
    if x.free_symbols:
        raise ValueError(f"{what} needs values for {sorted(map(str, x.free_symbols))}")
    return float(x)


def _rot_z(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rot_x(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def constant_part(table: DHTable, i: int, values: dict) -> pin.SE3:
    """X_i, the part of row i of the DH table that does not move with q_i (index i from 0)."""
    row, qi = table.rows[i], table.q[i]
    theta = _number(row.theta - qi if row.joint == "R" else row.theta, values, f"theta_{i + 1}")
    d = _number(row.d - qi if row.joint == "P" else row.d, values, f"d_{i + 1}")
    a, alpha = _number(row.a, values, f"a_{i + 1}"), _number(row.alpha, values, f"alpha_{i + 1}")
    Rz = _rot_z(theta)
    # Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha)
    return pin.SE3(Rz @ _rot_x(alpha), Rz @ np.array([a, 0.0, 0.0]) + np.array([0.0, 0.0, d]))


def pinocchio_model(table: DHTable, links: list[LinkInertia], values: dict) -> pin.Model:
    """The DH robot with numeric link parameters ``values`` {symbol: number}, as a Pinocchio model."""
    if len(links) != table.n:
        raise ValueError(f"{table.n} joints but inertial data for {len(links)} links")
    model = pin.Model()
    parent, placement = 0, pin.SE3.Identity()
    for i, (row, link) in enumerate(zip(table.rows, links)):
        joint = pin.JointModelRZ() if row.joint == "R" else pin.JointModelPZ()
        jid = model.addJoint(parent, joint, placement, f"joint{i + 1}")
        m = _number(link.m, values, f"m of link {i + 1}")
        r_c = np.array([_number(x, values, f"r_c of link {i + 1}") for x in sp.Matrix(link.r_c)])
        I_c = np.array([[_number(x, values, f"I_c of link {i + 1}") for x in r] for r in sp.Matrix(link.I_c).tolist()])
        X = constant_part(table, i, values)
        model.appendBodyToJoint(jid, pin.Inertia(m, r_c, I_c), X)
        parent, placement = jid, X
    return model


def crba_M(model: pin.Model, q, data: pin.Data | None = None) -> np.ndarray:
    """M(q) from Pinocchio's CRBA (a copy: Pinocchio reuses its buffer)."""
    q = np.asarray(q, dtype=float).reshape(-1)
    if q.shape != (model.nq,):
        raise ValueError(f"q must have {model.nq} entries, got {q.shape[0]}")
    data = data or model.createData()
    return np.array(pin.crba(model, data, q), copy=True)


def max_difference_from_pinocchio(M_num, table: DHTable, links: list[LinkInertia], values: dict,
                                  configurations) -> float:
    """max |M(q) - M_CRBA(q)| over the given configurations; ``M_num(q)`` is the function under test."""
    model = pinocchio_model(table, links, values)
    data = model.createData()
    return max(float(np.max(np.abs(M_num(q) - crba_M(model, q, data)))) for q in configurations)
