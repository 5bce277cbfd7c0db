"""Tested mathematics for a Robotics 2 course, in layers (a lower layer never imports a higher one):

- ``helpers.robots``: models and algorithms for any robot: DH geometry, moving frames, Lagrange and
  Christoffel, the minimal parametrization, code generation, planar kinematics, elastic joints, a
  catalog of robots and the Pinocchio cross-check;
- ``helpers.control``: laws, simulators and residuals on top of the models;
- ``helpers.ui``: panels, drawings and LaTeX display (matplotlib and ipywidgets live only here and above);
- ``helpers.exams``: exams as data on top: ``helpers.exams.june2024``, the exam of June 12, 2024.

The rule is checked by ``tests/test_layers.py`` (import-linter contract in ``.importlinter``).
"""
