"""The planar 2R's five dynamic coefficients (``robots.two_link``): the textbook formulas worked here,
and the coefficient model against Pinocchio's CRBA, RNEA and generalized gravity."""
import numpy as np
import pytest

from helpers.robots import two_link

M_, D_, I_, L_, G = (4.0, 2.5), (0.3, 0.25), (0.12, 0.07), (0.7, 0.6), 9.81


def test_the_coefficients_are_the_textbook_ones():
    a = two_link.dynamic_coefficients(two_link.parameter_values(M_, D_, I_, L_, G))
    m, d, I, l = M_, D_, I_, L_
    assert a == pytest.approx((I[0] + m[0] * d[0] ** 2 + I[1] + m[1] * (l[0] ** 2 + d[1] ** 2), m[1] * l[0] * d[1],
                               I[1] + m[1] * d[1] ** 2, G * (m[0] * d[0] + m[1] * l[0]), G * m[1] * d[1]), rel=1e-13)


def test_the_coefficient_model_is_pinocchios_arm():
    import pinocchio as pin

    a = two_link.dynamic_coefficients(two_link.parameter_values(M_, D_, I_, L_, G))
    model = two_link.pinocchio_model(M_, D_, I_, L_, G)
    data = model.createData()
    q, qd = np.array([0.4, -1.1]), np.array([0.8, -0.3])
    M, c, g = two_link.coefficient_model(a, q, qd)
    pin.crba(model, data, q)
    assert np.allclose(M, np.triu(data.M) + np.triu(data.M, 1).T, rtol=1e-12, atol=1e-12)
    assert np.allclose(c + g, pin.rnea(model, data, q, qd, np.zeros(2)), rtol=1e-12, atol=1e-12)
    assert np.allclose(g, pin.computeGeneralizedGravity(model, data, q), rtol=1e-12, atol=1e-12)
    assert two_link.coefficient_model_error(model, a, np.random.default_rng(0)) < 1e-12
    wrong = (a[0], a[1] * 1.01, *a[2:])
    assert two_link.coefficient_model_error(model, wrong, np.random.default_rng(0)) > 1e-4
