"""Control on top of the robot library: laws, closed-loop simulators and residuals.

Trajectory tracking and regulation: ``computed_torque`` and ``computed_torque_sim`` (feedback
linearization, the decoupled error dynamics, the law with a wrong model), ``adaptive`` and
``adaptive_sim`` (Slotine-Li adaptive control: the regressor, the update law, its Lyapunov proof,
persistent excitation), ``gravity_learning`` and ``gravity_learning_sim`` (PD with gravity compensation,
the iterative learning of gravity and its contraction), ``time_scaling``. Interaction with the
environment: ``impedance`` and ``impedance_sim``, ``hybrid`` and ``hybrid_sim`` (hybrid force/velocity
control in a task frame). Vision: ``visual_servoing`` (image-based visual servoing of point features).
Redundancy: ``task_priority`` and ``pointing`` (the pointing task, its Jacobians and the projected-gradient commands), ``joint_range``
(the joint-range objective H(q)), ``pointing_sim`` (the kinematic closed loop), ``position_task`` and
``position_sim`` (the end-effector position task with the same commands, and its closed loop), ``elastic_pd`` (motor
PD for elastic joints and its Lyapunov function), ``elastic_sim`` (its simulation), ``fault_sim``
(PD plus gravity compensation with actuator faults) and ``residual`` (the generalized-momentum
residual).
"""
