"""Planar nR kinematics and the joint-range objective, against values obtained another way.

References: hand-derived exact values at the exam's q0, the drawing module's own forward kinematics
(cumulative angles, no sympy), central finite differences, and Pinocchio's frame Jacobian.
"""
import numpy as np
import pinocchio as pin
import pytest
import sympy as sp

from helpers.ui.drawing import planar_joint_positions
from helpers.control.joint_range import JointRanges
from helpers.exams.june2024.ex2 import EXAM_RANGES
from helpers.robots.planar import PlanarArm, planar_arm
from finite_differences import central_difference

Q0 = np.array([0.0, np.pi / 2, 0.0, -np.pi / 4])
R2 = np.sqrt(2) / 2
rng = np.random.default_rng(2024)



def test_p_and_J_p_at_q0_are_the_hand_derived_values():
    arm = planar_arm(4)
    # absolute link angles 0, pi/2, pi/2, pi/4
    assert np.allclose(arm.p(Q0), [1 + R2, 2 + R2])
    J_p = np.array([[-(2 + R2), -(2 + R2), -(1 + R2), -R2], [1 + R2, R2, R2, R2]])
    assert np.allclose(arm.J_p(Q0), J_p)
    assert arm.alpha(Q0) == pytest.approx(np.pi / 4)
    assert np.array_equal(arm.J_alpha, np.ones(4))


@pytest.mark.parametrize("lengths", [None, (0.7, 1.3, 0.4, 2.0), (1.0, 0.5, 2.0)])
def test_p_matches_the_drawing_forward_kinematics_and_J_p_matches_finite_differences(lengths):
    n = 4 if lengths is None else len(lengths)
    arm = PlanarArm(n, lengths)
    for q in rng.uniform(-np.pi, np.pi, size=(5, n)):
        assert np.allclose(arm.p(q), planar_joint_positions(q, lengths)[-1], atol=1e-12)
        fd = central_difference(lambda x: planar_joint_positions(x, lengths)[-1], q)
        assert np.allclose(arm.J_p(q), fd, atol=1e-7)
        fd_alpha = central_difference(lambda x: [np.arctan2(np.sin(x.sum()), np.cos(x.sum()))], q)
        assert np.allclose(arm.J_alpha, fd_alpha[0], atol=1e-7)


def pinocchio_planar(lengths):
    model = pin.Model()
    parent = 0
    offset = 0.0
    for i, length in enumerate(lengths):
        placement = pin.SE3(np.eye(3), np.array([offset, 0.0, 0.0]))
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"q{i + 1}")
        offset = length
    model.addFrame(pin.Frame("ee", parent, 0, pin.SE3(np.eye(3), np.array([offset, 0, 0])), pin.FrameType.OP_FRAME))
    return model


def test_J_p_and_J_alpha_match_pinocchio():
    lengths = (0.7, 1.3, 0.4, 2.0)
    arm = PlanarArm(4, lengths)
    model = pinocchio_planar(lengths)
    data = model.createData()
    ee = model.getFrameId("ee")
    for q in rng.uniform(-np.pi, np.pi, size=(5, 4)):
        J = pin.computeFrameJacobian(model, data, q, ee, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        assert np.allclose(data.oMf[ee].translation[:2], arm.p(q))
        assert np.allclose(J[:2], arm.J_p(q), atol=1e-12)
        assert np.allclose(J[5], arm.J_alpha, atol=1e-12)


def test_bad_arm_input_is_a_clear_value_error():
    with pytest.raises(ValueError, match="4 joints but 3 link lengths"):
        PlanarArm(4, (1, 1, 1))
    with pytest.raises(ValueError, match="> 0"):
        PlanarArm(2, (1, -1))
    arm = planar_arm(4)
    with pytest.raises(ValueError, match="q must have 4 entries"):
        arm.p([0, 1])
    with pytest.raises(ValueError, match="finite"):
        arm.J_p([0, np.nan, 0, 0])


def test_H_and_grad_H_at_q0_are_the_hand_derived_values():
    # (q - qbar)/(qM - qm) = (0, 1/2, 0, -1/2): H = (1/8)(1/4 + 1/4) = 1/16, grad = 1/4 * (0, 1/2, 0, -1/2)/(pi/2)
    assert EXAM_RANGES.H(Q0) == pytest.approx(1 / 16)
    assert np.allclose(EXAM_RANGES.grad_H(Q0), [0, 1 / (4 * np.pi), 0, -1 / (4 * np.pi)])
    assert np.allclose(EXAM_RANGES.q_mid, [0, np.pi / 4, 0, 0])


def test_grad_H_is_the_sympy_gradient_and_the_finite_difference_of_H():
    q = sp.symbols("q1:5", real=True)
    lo, hi = sp.symbols("lo1:5", real=True), sp.symbols("hi1:5", real=True)
    H = sum(((qi - (a + b) / 2) / (b - a)) ** 2 for qi, a, b in zip(q, lo, hi)) / (2 * 4)
    grad = sp.lambdify([q, lo, hi], [sp.diff(H, qi) for qi in q])
    ranges = JointRanges((-1.0, 0.0, -0.3, 0.2), (2.0, 0.5, 0.3, 1.2))
    for x in rng.uniform(-2, 2, size=(5, 4)):
        expected = grad(x, ranges.q_min, ranges.q_max)
        assert np.allclose(ranges.grad_H(x), expected)
        assert np.allclose(ranges.grad_H(x), central_difference(lambda y: [ranges.H(y)], x)[0], atol=1e-8)


def test_bad_ranges_are_a_clear_value_error():
    with pytest.raises(ValueError, match="q_max > q_min"):
        JointRanges((0.0, 1.0), (1.0, 1.0))
    with pytest.raises(ValueError, match="2 lower limits but 1 upper"):
        JointRanges((0.0, 1.0), (1.0,))
    with pytest.raises(ValueError, match="q must have 4 entries"):
        EXAM_RANGES.H([0, 0])
