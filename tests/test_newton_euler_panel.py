"""The ex5 notebook's panel: q, qd, qdd -> tau and the link forces, against values the panel does not compute."""
import math

import numpy as np
import pinocchio as pin

from helpers.panels import ex5_newton_euler as P
from helpers.exercises import newton_euler as F
from helpers.robots.pinocchio_model import PinocchioBuilder


def test_at_rest_the_first_joint_carries_the_weight_of_the_arm():
    rest = P.compute(q1=0.3, q2=0.0, qd1=0.0, qd2=0.0, qdd1=0.0, qdd2=0.0)
    weight = (P.VALUES["m1"] + P.VALUES["m2"]) * 9.81
    assert np.allclose(rest.forces[0], [0.0, 0.0, weight], atol=1e-9)      # f_1 in frame 0: straight up
    # the elbow holds link 2 horizontal: tau_2 = m2 g0 d_c2 (the CoM at d_c2 along x_2), tau_1 = 0 (vertical axis)
    assert math.isclose(rest.result.tau[1], P.VALUES["m2"] * 9.81 * P.VALUES["d_c2"], rel_tol=1e-12)
    assert abs(rest.result.tau[0]) < 1e-12


def test_the_panel_values_agree_with_pinocchio():
    params = P.example()
    R = F.robot(params)
    model = PinocchioBuilder(R.table, list(R.links), R.params).model(params.values)
    model.gravity = pin.Motion(np.array([0.0, 0.0, -9.81]), np.zeros(3))
    data = model.createData()
    rng = np.random.default_rng(5)
    for _ in range(5):
        q, qd, qdd = rng.uniform(-2, 2, (3, 2))
        r = P.compute(*q, *qd, *qdd)
        assert np.allclose(r.result.tau, pin.rnea(model, data, q, qd, qdd), atol=1e-12)
        # f_1 in frame 0 = (m1 + m2) (true accelerations of the CoMs) + weight: Newton for the whole arm
        pin.forwardKinematics(model, data, q, qd, qdd)
        pin.centerOfMass(model, data, q, qd, qdd)
        total = P.VALUES["m1"] + P.VALUES["m2"]
        assert np.allclose(r.forces[0], total * (np.array(data.acom[0]) + [0.0, 0.0, 9.81]), atol=1e-10)


def test_the_panel_shows_and_updates():
    panel = P.build_panel()
    panel.widget()
    first = panel.text.value
    assert "τ = (" in first and panel.image.value and "2R arm in 3D" in panel.image.tooltip
    for name, control in panel.controls.items():
        before = panel.text.value
        control.value = control.value + control.step
        assert panel.text.value != before, name
    panel.controls["qd1"].value = panel.controls["qd1"].max
    assert panel.error is None


def test_the_worked_instance_is_a_well_posed_draw_of_the_family():
    params = P.example()
    assert F.reject(params) is None
    assert params.q == (math.pi / 6, math.pi / 4)
