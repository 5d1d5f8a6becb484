format: jb-book
root: book/intro
parts:
  - caption: Modelling the bicycle
    numbered: true
    chapters:
      - file: notebooks/01_benchmark_bicycle
  - caption: Back matter
    chapters:
      - file: book/api
      - file: book/references
