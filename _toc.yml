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
  - caption: Corrections
    chapters:
      - file: book/errata
