"""The Robotics 2 written exam of June 12, 2024, one module per exercise (with its figures and panels
beside it): ``ex1`` (the 3R by moving frames), ``ex2`` (pointing with a 4R planar arm),
``ex3`` (PD on an elastic-joint robot), ``ex4`` (fault detection on the PR robot)."""
