format: jb-book
root: book/intro
parts:
  - caption: The exam
    chapters:
      - file: book/exam
      - file: book/notation
  - caption: Worked exercises
    chapters:
      - file: notebooks/ex1_moving_frames
      - file: notebooks/ex2_pointing
      - file: notebooks/ex3_elastic_pd
      - file: notebooks/ex4_fault_residual
  # The course's other classic kinds of exercise, each worked in a notebook (the practice edition drops
  # this part too: scripts/book_config.py SOLUTION_PARTS).
  - caption: Further worked exercises
    chapters:
      - file: book/further
      - file: notebooks/ex5_newton_euler
      - file: notebooks/ex6_time_scaling
      - file: notebooks/ex7_task_priority
      - file: notebooks/ex8_impedance
      - file: notebooks/ex9_computed_torque
      - file: notebooks/ex10_adaptive
      - file: notebooks/ex11_gravity_learning
      - file: notebooks/ex12_calibration
      - file: notebooks/ex13_identification
      - file: notebooks/ex14_hybrid
      - file: notebooks/ex15_visual_servoing
  # Generated from fixed seeds by scripts/make_practice_pages.py (helpers.practice.pages.SEEDS): the
  # glob takes whatever variant pages that wrote, so regenerating never needs an edit here.
  - caption: Practice
    chapters:
      - file: book/practice/index
        sections:
          - glob: book/practice/*-*
  - caption: Corrections
    chapters:
      - file: book/errata
