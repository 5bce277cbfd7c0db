"""Tested mathematics for the worked Robotics 2 exam of June 12, 2024.

Shared core: ``dh`` (DH table -> frames), ``moving_frames`` (recursive kinetic energy, M(q)),
``lagrange`` (Christoffel symbols, c(q, qd), S(q, qd), g(q), the ``RobotModel``).
Exercise modules build on it.
"""
