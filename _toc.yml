format: jb-book
root: book/intro
parts:
  - caption: Modelling the bicycle
    numbered: true
    chapters:
      - file: notebooks/01_benchmark_bicycle
      - file: notebooks/02_linear_model
      - file: notebooks/03_symbolic_derivation
      - file: notebooks/04_thesis_errata
  - caption: Stability
    numbered: true
    chapters:
      - file: notebooks/05_state_space
      - file: notebooks/06_eigenvalues_vs_speed
      - file: notebooks/07_modes_and_responses
      - file: notebooks/08_design_and_explorer
      - file: notebooks/09_why_it_balances
  - caption: Controllability and control
    numbered: true
    chapters:
      - file: notebooks/10_controllability
      - file: notebooks/11_controllers
      - file: notebooks/12_manoeuvres
  - caption: Conclusions
    numbered: true
    chapters:
      - file: notebooks/13_conclusions
  - caption: For instructors
    chapters:
      - file: book/instructors
  - caption: Appendix
    numbered: true
    chapters:
      - file: notebooks/14_nonlinear_whipple
  - caption: Back matter
    chapters:
      - file: notebooks/notation
      - file: book/glossary
      - file: book/api
        sections:
          - file: book/api/parameters
          - file: book/api/validation
          - file: book/api/errors
          - file: book/api/io
          - file: book/api/model
          - file: book/api/stable_speeds
          - file: book/api/modes
          - file: book/api/controllability
          - file: book/api/design
          - file: book/api/simulation
          - file: book/api/nonlinear
          - file: book/api/symbolic
          - file: book/api/geometry
          - file: book/api/explorer
          - file: book/api/plotting
          - file: book/api/javascript
          - file: book/api/thesis
          - file: book/api/notation
          - file: book/api/tables
          - file: book/api/i18n
          - file: book/api/coursework
          - file: book/api/exercises
      - file: book/references
