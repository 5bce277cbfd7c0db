"""The ex7 notebook's panel: values against an independent least-squares solution, every slider extreme."""
import numpy as np
import pytest
from scipy.linalg import null_space

from helpers.panels import ex7_task_priority as P
from helpers.ui.drawing import planar_joint_positions


def _fd(f, q, h=1e-6):
    return np.stack([(f(q + h * e) - f(q - h * e)) / (2 * h) for e in np.eye(q.size)], axis=1)


@pytest.mark.parametrize("x, y, k", [(0.2, 1.6, 2.0), (-0.5, 0.0, 10.0), (1.5, 2.0, 0.0)])
def test_compute_against_least_squares_on_the_null_space(x, y, k):
    r = P.compute(x, y, k)
    q, lengths = np.array(P.EXAMPLE["q"]), P.EXAMPLE["lengths"]
    J1 = _fd(lambda q: planar_joint_positions(q, lengths)[-1], q)
    J2 = _fd(lambda q: planar_joint_positions(q, lengths)[2], q)
    pts = planar_joint_positions(q, lengths)
    xd1 = np.array(P.EXAMPLE["pd_d"]) + k * (np.array(P.EXAMPLE["p_d"]) - pts[-1])
    xd2 = k * (np.array([x, y]) - pts[2])
    N = null_space(J1)
    qd0 = np.linalg.lstsq(J1, xd1, rcond=None)[0]
    qd = qd0 + N @ np.linalg.lstsq(J2 @ N, xd2 - J2 @ qd0, rcond=None)[0]
    assert np.allclose(r.solution.qd, qd, atol=1e-7)
    assert r.solution.residual_norm == pytest.approx(np.linalg.norm(xd2 - J2 @ qd), abs=1e-7)
    assert np.allclose(J1 @ r.solution.qd, xd1, atol=1e-7)


def test_every_slider_end_updates_with_a_picture_and_its_alt():
    panel = P.build_panel()
    panel.widget()
    assert "regular" in panel.text.value and "0.1393 m/s" in panel.text.value
    for name, control in panel.controls.items():
        for value in (control.min, control.max):
            panel.update(**{name: value})
            assert panel.error is None, (name, value, panel.error)
            assert panel.image.value[:4] == b"\x89PNG"
            assert "The 3R arm at q = (30, 60, -45) degrees" in panel.image.tooltip
