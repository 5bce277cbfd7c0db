"""Central finite differences: the independent reference for the Jacobians and gradients in the tests."""
import numpy as np


def central_difference(f, x, h=1e-6):
    """d f / d x at x, one column per entry of x: (f(x + h e_i) - f(x - h e_i)) / 2h. Scalar f gives a vector."""
    x = np.asarray(x, dtype=float)
    cols = []
    for i in range(x.size):
        e = np.zeros_like(x)
        e[i] = h
        cols.append((np.asarray(f(x + e)) - np.asarray(f(x - e))) / (2 * h))
    return np.stack(cols, axis=-1)
