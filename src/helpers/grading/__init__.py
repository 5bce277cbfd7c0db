"""One grading truth: the answer model (``answer``: ``Answer``, ``Mistake``, ``Check``, tolerances), the
typical mistakes attached to an answer (``mistakes``) and the checker of typed answers (``check``), which
the practice pages' script mirrors and which ``grade`` and the Moodle bank use.

May import only the robot library's input checks and numpy/sympy: nothing of control, ui, the exams,
the exercises or what publishes them.
"""
