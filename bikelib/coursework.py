"""A bicycle of one's own: each student's bicycle for the graded problem sets.

Every student of a course gets a bicycle of their own, derived from their
student ID: the benchmark bicycle with its dimensions, masses and inertias
changed by up to :data:`SPREAD` (a tenth), each by its own factor. The
same ID always gives the same bicycle, on every machine and with every
version of NumPy (the factors come from SHA-256 of the ID, not from a random
number generator whose stream may change). Two students' bicycles differ,
so are their answers; the book's numbers, which are the benchmark's, are
nobody's.

A bicycle is drawn again (from the same ID) until it is one the problem sets
can ask about: physical, self-stable in one range of speeds between
:data:`STABLE_RANGE_LIMITS`, at least :data:`MIN_RANGE_WIDTH` wide, and with
a weave that oscillates below its weave speed.

>>> p = student_bicycle("20261234")
>>> p == student_bicycle(" 20261234 ")  # the same ID, the same bicycle
True
>>> p == student_bicycle("20261235") or p == benchmark()
False
"""

from __future__ import annotations

import hashlib
import re

from .errors import ArgumentError, ArgumentTypeError
from .modes import characteristic_speeds
from .parameters import BenchmarkParameters, benchmark, check_physical
from .stable_speeds import stable_speed_range

__all__ = ["student_bicycle", "SPREAD", "STABLE_RANGE_LIMITS", "MIN_RANGE_WIDTH", "VARIED", "STUDENT_ID_RULE"]

#: The largest relative change of any parameter from the benchmark's value.
SPREAD = 0.1
#: The self-stable range of every student's bicycle lies within these speeds [m/s].
STABLE_RANGE_LIMITS = (1.0, 12.0)
#: The narrowest self-stable range of a student's bicycle [m/s].
MIN_RANGE_WIDTH = 0.5
#: The groups of parameters that change together, each by one factor (a body's whole
#: inertia tensor scales as one, so that it stays physical; its mass and centre on their own).
VARIED: tuple[tuple[str, ...], ...] = (
    ("w",),
    ("c",),
    ("lam",),
    ("rR",),
    ("rF",),
    ("mR",),
    ("IRxx", "IRyy"),
    ("xB",),
    ("zB",),
    ("mB",),
    ("IBxx", "IByy", "IBzz", "IBxz"),
    ("xH",),
    ("zH",),
    ("mH",),
    ("IHxx", "IHyy", "IHzz", "IHxz"),
    ("mF",),
    ("IFxx", "IFyy"),
)
#: The rule of a student ID, 1 to 40 letters, digits, dots, hyphens or underscores.
STUDENT_ID_RULE = re.compile(r"[A-Za-z0-9._-]{1,40}")
#: Draws tried before giving up (about one in three is accepted; the test suite tries many IDs).
_MAX_DRAWS = 100


def _factor(student_id: str, draw: int, group: tuple[str, ...]) -> float:
    """The factor in ``[1 - SPREAD, 1 + SPREAD)`` of one group of parameters, from SHA-256."""
    digest = hashlib.sha256(f"bikelib-coursework:{student_id}:{draw}:{'+'.join(group)}".encode()).digest()
    u = int.from_bytes(digest[:8], "big") / 2.0**64
    return 1.0 + SPREAD * (2.0 * u - 1.0)


def _usable(p: BenchmarkParameters) -> bool:
    """Whether the problem sets can ask about ``p``: one self-stable range within the limits and
    wide enough, and a weave that oscillates below its weave speed."""
    stable = stable_speed_range(p)
    if stable is None:
        return False
    low, high = STABLE_RANGE_LIMITS
    v_d = characteristic_speeds(p).v_d
    wide = stable.v_capsize - stable.v_weave >= MIN_RANGE_WIDTH
    return bool(low < stable.v_weave and stable.v_capsize < high and wide and 0 < v_d < stable.v_weave)


def _checked_id(student_id: object) -> str:
    if not isinstance(student_id, str):
        shown = repr(student_id) if len(repr(student_id)) <= 40 else repr(student_id)[:37] + "..."
        raise ArgumentTypeError(
            f'student_id = {shown}: write your student ID as a string, e.g. student_id = "20261234"'
        )
    cleaned = student_id.strip()
    if not STUDENT_ID_RULE.fullmatch(cleaned):
        shown = repr(student_id) if len(repr(student_id)) <= 40 else repr(student_id)[:37] + "..."
        raise ArgumentError(
            f"student_id = {shown}: a student ID is 1 to 40 letters, digits, '.', '-' or '_' "
            "(write yours, as the course list gives it)"
        )
    return cleaned


def student_bicycle(student_id: str) -> BenchmarkParameters:
    """The bicycle of the student with ID ``student_id``, for the graded problem sets.

    Parameters
    ----------
    student_id
        The student's ID as the course list gives it (1 to 40 letters,
        digits, ``.``, ``-`` or ``_``; spaces around it are ignored).

    Returns
    -------
    BenchmarkParameters
        The benchmark bicycle with each group of :data:`VARIED` scaled by its
        own factor within ``1 ± SPREAD`` [SI units, as the benchmark]; always
        the same for the same ID.

    Raises
    ------
    TypeError
        If ``student_id`` is not a string (``...``, the blank of a problem
        set, included).
    ValueError
        If ``student_id`` breaks :data:`STUDENT_ID_RULE`.
    RuntimeError
        If no usable bicycle is found in 100 draws (no ID of the tests does this).

    Examples
    --------
    >>> p = student_bicycle("A-17")
    >>> bool(abs(p.mB / benchmark().mB - 1) <= SPREAD and p.g == benchmark().g)
    True
    >>> student_bicycle(...)
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentTypeError: student_id = Ellipsis: write your student ID as a string, e.g. student_id = "20261234"
    """
    cleaned = _checked_id(student_id)
    base = benchmark()
    for draw in range(_MAX_DRAWS):
        changes = {
            name: getattr(base, name) * _factor(cleaned, draw, group) for group in VARIED for name in group
        }
        try:
            check_physical({**base.to_dict(), **changes})
        except ValueError:
            continue
        p = base.replace(**changes)
        if _usable(p):
            return p
    raise RuntimeError(f"student_id = {cleaned!r}: no usable bicycle in {_MAX_DRAWS} draws")
