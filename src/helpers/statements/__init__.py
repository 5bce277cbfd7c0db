"""What a reader sees of each exercise family: its title, statement, worked solution and figure.

One module per family, named as the family's module in ``helpers.exercises`` (``statements.calibration``
words what ``exercises.calibration`` draws, solves and verifies), as PrairieLearn keeps a question's
``question.html`` beside its ``server.py``: the family computes, this room words. A statement module
reads the family's draw (``params``), solution and checks by their attributes and computes nothing the
exercise asks; a figure is drawn from the library's geometry. What several families share is here
too: ``wording`` (numbers, vectors, matrices and tables in Markdown), ``serial_robot`` (the DH table
and inertias of a robot of the ex1 kind, in Markdown and LaTeX), ``planar_pair`` (the two-joint robots
of a plane of ex4 and ex6: their formulas and drawing coordinates).

May import: the library, control, estimation, ui (LaTeX and drawings), grading (the answer model)
and the exams' data; nothing of the families (``helpers.exercises``), nothing that publishes.
"""
