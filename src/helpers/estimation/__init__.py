"""Estimation from measured data, on top of the robot library: ``calibration`` (the kinematic
parameters of a planar arm from measured end-effector positions, by the identification Jacobian and
least squares) and ``identification`` (the dynamic coefficients of a robot linear in them, from samples
of q, q̇, q̈, τ along a trajectory).

May import the robot library only (beside control, below ui); no UI toolkit.
"""
