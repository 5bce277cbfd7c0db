"""What turns exercises into something a person opens: exam and class-set pages (``exam``,
``classset``, ``render``), their PDFs (``pdf``), the key and the grading of a class's typed answers
(``grade``), the Moodle bank (``moodle``), the book's Practice part (``pages``), and the command line
(``cli``, run as ``python -m helpers.practice``).

May import: exercises (the registry and the pipeline), grading (the answer model and the checker) and
every layer below; never a notebook's panel.
"""
