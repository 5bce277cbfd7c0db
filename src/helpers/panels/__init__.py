"""The notebooks' slider panels: one module per notebook, named after it (``ex5_newton_euler`` is the
panel of ``notebooks/ex5_newton_euler.ipynb``; ``practice`` that of ``notebooks/practice.ipynb``).

A panel module builds its sliders and wires them to numbers that the layers below compute (a
callback never runs sympy); the slider machinery itself is ``helpers.ui.panel``.

May import every layer below it: publish (the practice notebook's page helpers), exercises, exams, ui,
grading, control and the robot library. Nothing imports a panel but a notebook, a test or a bench.
"""
