"""Control on top of the robot library: laws, closed-loop simulators and residuals.

``pointing`` (the pointing task, its Jacobians and the projected-gradient commands), ``joint_range``
(the joint-range objective H(q)), ``pointing_sim`` (the kinematic closed loop), ``position_task`` and
``position_sim`` (the end-effector position task with the same commands, and its closed loop), ``elastic_pd`` (motor
PD for elastic joints and its Lyapunov function), ``elastic_sim`` (its simulation), ``fault_sim``
(PD plus gravity compensation with actuator faults) and ``residual`` (the generalized-momentum
residual).
"""
