"""Exercise 3 slider panel: compute -> readout, and bad slider values shown as a message."""
import math

import numpy as np

from helpers.panels.ex3_elastic_pd import build_panel, compute, readout


def test_compute_converges_to_theta_d_and_reports_a_settling_time():
    result = compute(K_P=60.0, K_D=10.0, K=300.0, theta_d1=0.5, theta_d2=-0.5)
    tr = result.trajectory
    assert np.allclose(tr.q[-1], [0.5, -0.5], atol=result.band)
    assert 0 < result.settling < tr.t[-1]
    # After the settling time the error stays within the band; just before it, it does not.
    after = tr.t >= result.settling
    assert tr.error()[after].max() <= result.band < tr.error()[~after][-1]
    assert result.V_increase <= 1e-9 * tr.V[0]
    assert f"{result.settling:.2f} s" in readout(result)


def test_weak_damping_does_not_settle_within_the_horizon():
    result = compute(K_P=1.0, K_D=0.2, K=5.0, theta_d1=3.0, theta_d2=-3.0)
    assert result.settling == math.inf
    assert "not settled within 4 s" in readout(result)


def test_panel_shows_a_non_positive_gain_as_a_message():
    panel = build_panel()
    panel.widget()
    assert "settling time" in panel.text.value
    panel.controls["K_P"].min = -5.0
    panel.controls["K_P"].value = -1.0
    assert "K_P must be &gt; 0 in every entry" in panel.text.value  # the message, HTML-escaped
    assert "K_P must be > 0 in every entry" in panel.error
    assert "r2-error" in panel.text._dom_classes
