"""The robot library: models and algorithms that work for any robot, with nothing of one exam in them.

``dh`` (DH table -> rotations, transforms, offsets), ``moving_frames`` (the standard-DH velocity
recursion, T_i and M(q)), ``lagrange`` (Christoffel symbols, S, c = S qd, g = dU/dq and the
``RobotModel``), ``parametrization`` (a minimal linear parametrization M(q) qdd = Y(q, qdd) rho),
``codegen`` (numeric M(q) as C or flat Python), ``planar`` (planar nR kinematics), ``elastic``
(elastic-joint robots), ``catalog`` (a planar 2R, a PUMA-like 6R), ``pr_robot`` (the PR robot under
gravity), ``serial_chain`` (symbolic DH robots with cylinder, principal or generic links), ``planar_pair`` (the
two-joint robots of a plane and their model), ``newton_euler``, ``dh_ring``, ``dynamics_code``,
``published`` (the Robotics Toolbox's robots as published), ``camera`` (the pinhole camera, its motion,
a camera carried by a planar arm), ``pinocchio_model`` (the same DH robot in Pinocchio, an independent
check of M(q)) and
``checks`` (the input checks of this layer and of ``helpers.control``: a ValueError naming the input).
"""
