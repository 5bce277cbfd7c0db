"""Tested mathematics for a Robotics 2 course, in layers (a lower layer never imports a higher one):

- ``helpers.robots``: models and algorithms for any robot: DH geometry, moving frames, Lagrange and
  Christoffel, the minimal parametrization, Newton-Euler, code generation, planar kinematics, elastic
  joints, a catalog of robots and the Pinocchio cross-check;
- ``helpers.control``: laws, simulators and residuals on top of the models;
- ``helpers.estimation``: calibration and identification from measured data, beside control;
- ``helpers.ui``: panels' machinery, drawings and LaTeX display (matplotlib and ipywidgets live only
  here and above);
- ``helpers.grading``: the answer model (answers, tolerances, mistakes) and the checker of typed
  answers, beside ui and above the robot library only;
- ``helpers.exams``: exams as data: ``helpers.exams.june2024``, the exam of June 12, 2024;
- ``helpers.statements``: what a reader sees of each family (title, statement, worked solution, figure),
  one module per family, named as the family's module;
- ``helpers.exercises``: the generated exercise families (draw, reject, solve, verify, answers and data),
  one module per kind, and their registry;
- ``helpers.publish``: exams, class sets, keys, grading, the Moodle bank, the practice pages, PDFs, and the
  command line (``python -m helpers.practice``, whose name ``helpers.practice`` keeps);
- ``helpers.panels``: each notebook's slider panel, in a module named after the notebook.

The rule is checked by ``tests/test_layers.py`` (import-linter contracts in ``.importlinter``).
"""
