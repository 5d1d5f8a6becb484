"""The graded problem sets, their key and their grader (instructors only; not in the wheel).

- ``assignments/<set>/<set>.ipynb``: the master notebooks, in Otter Assign's format;
- :mod:`assignments.build`: ``make assignments``, the notebooks to hand out;
- :mod:`assignments.key`: each student's answers, computed for their own bicycle;
- :mod:`assignments.grade`: ``make grade SET=<set> SUBMISSIONS=<folder>``, a class in one command.
"""
