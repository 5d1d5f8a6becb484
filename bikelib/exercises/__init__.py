"""Feedback on the book's exercises, without the answers.

A student calls :func:`check` with an exercise's label and their answer and
is told "correct" or "not yet", with a hint, but never the expected value.

This package holds no answer and no function that computes one. The answers
are computed by the instructors' key (the repository's ``answers/``, which
is not part of the package); what ships is ``answers.json``, written from it
by :func:`encode_answer`: for each exercise the answer's shape, unit,
tolerance and hint, and for each of its numbers the digests of the cells of
a fine grid that lie within the tolerance of it. :func:`check` puts the
student's number on the same grid and compares digests. Within the
tolerance an answer is always accepted; beyond it by more than a grid cell
(a fifth of the tolerance at most), never.

The digests keep the answers out of sight, not out of reach: someone who
tries every cell of the grid finds an answer in the end. Graded work does
not rely on them (its grader computes each student's answers itself).

>>> entry = encode_answer("ex-demo-total-mass", 94.0, rtol=1e-3,
...                       hint="add the four masses", unit="kg")
>>> check("ex-demo-total-mass", 94.05, table={"ex-demo-total-mass": entry})
Correct: ex-demo-total-mass = 94.05 kg is right (within 0.1 %).
>>> check("ex-demo-total-mass", 90.0, table={"ex-demo-total-mass": entry})
Not yet: 90 kg for ex-demo-total-mass is off by more than 0.1 %. Hint: add the four masses.
>>> "94.0" in str(entry)  # the entry does not show the answer
False
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ArgumentError, ArgumentTypeError
from ..i18n import translate as _

__all__ = ["check", "Feedback", "labels", "encode_answer", "check_answer_rules", "ANSWERS_FILE"]

#: The file of this package that holds the encoded answers (see :func:`encode_answer`).
ANSWERS_FILE = "answers.json"
#: Cells per tolerance, at least: a grid cell is at most a fifth of the tolerance.
_CELLS_PER_TOLERANCE = 5
#: Characters of each stored digest (48 bits: a wrong answer matches by chance with
#: a probability below 1e-12).
_DIGEST_CHARS = 12
#: A student's value is shown with at most this many characters in a message.
_SHOWN = 60


@dataclass(frozen=True)
class Feedback:
    """What :func:`check` tells a student: true when the answer is right.

    A notebook shows it as its message, once (a cell ending in ``check(...)``
    prints no stray ``True``); ``if check(...)`` and ``assert check(...)``
    read it as a boolean.

    Attributes
    ----------
    label : str
        The exercise's label (``ex-...``).
    correct : bool
        Whether the answer is right within the exercise's tolerance.
    message : str
        One line of feedback, without the expected value.

    Examples
    --------
    >>> Feedback("ex-demo", True, "Correct: ex-demo = 1 is right (within 0.1 %).")
    Correct: ex-demo = 1 is right (within 0.1 %).
    >>> bool(Feedback("ex-demo", False, "Not yet."))
    False
    """

    label: str
    correct: bool
    message: str

    def __bool__(self) -> bool:
        return self.correct

    def __repr__(self) -> str:
        return self.message

    __str__ = __repr__


def _step(tolerance: float) -> tuple[int, int]:
    """The grid cell for an absolute ``tolerance`` > 0: ``(mantissa, exponent)``, cell = m * 10**e.

    The largest of 1, 2 and 5 times a power of ten that fits :data:`_CELLS_PER_TOLERANCE`
    times into the tolerance: it tells the tolerance to a factor of 2.5, never the answer.
    """
    target = tolerance / _CELLS_PER_TOLERANCE
    exponent = math.floor(math.log10(target))
    mantissa = max(m for m in (1, 2, 5) if m * 10.0**exponent <= target * (1 + 1e-12))
    return mantissa, exponent


def _cell(x: float, mantissa: int, exponent: int) -> int:
    """The index of the grid cell ``[k h, (k + 1) h)`` that holds ``x``, with ``h = mantissa * 10**exponent``."""
    return math.floor(x / (mantissa * 10.0**exponent))


def _digest(label: str, position: int, cell: int) -> str:
    """The digest of grid cell ``cell`` for number ``position`` of exercise ``label``."""
    text = f"bikelib-exercise:{label}:{position}:{cell}".encode()
    return hashlib.sha256(text).hexdigest()[:_DIGEST_CHARS]


def _parts(values: np.ndarray) -> list[float]:
    """The real numbers of an answer, in order: real and imaginary parts for a complex one."""
    flat = values.ravel()
    if np.iscomplexobj(flat):
        return [float(x) for z in flat for x in (z.real, z.imag)]
    return [float(x) for x in flat]


def _tolerance_text(rtol: float, atol: float, unit: str) -> str:
    return f"{100 * rtol:.2g} %" if rtol else f"{atol:g} {unit}".strip()


def check_answer_rules(label: str, rtol: float, atol: float, hint: str) -> None:
    """Refuse what no exercise's answer may have: a label, tolerances or hint that break a rule.

    Parameters
    ----------
    label
        The exercise's label in the book: it starts with ``ex-``.
    rtol, atol
        Relative and absolute tolerance: not negative, not both zero.
    hint
        What to tell a student whose answer is wrong: not empty.

    Raises
    ------
    ValueError
        Naming the argument that breaks its rule.

    Examples
    --------
    >>> check_answer_rules("weave", 1e-3, 0.0, "h")
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: label = 'weave': exercise labels start with 'ex-'
    """
    if not isinstance(label, str) or not label.startswith("ex-"):
        raise ArgumentError(f"label = {_shown(label)}: exercise labels start with 'ex-'")
    if not (rtol >= 0 and atol >= 0) or (rtol == 0 and atol == 0):
        raise ArgumentError(f"rtol = {rtol!r}, atol = {atol!r}: need rtol >= 0, atol >= 0, not both 0")
    if not isinstance(hint, str) or not hint.strip():
        raise ArgumentError(f"hint = {_shown(hint)}: a wrong answer needs a hint (a non-empty string)")


def encode_answer(
    label: str, value: ArrayLike, *, rtol: float = 1e-3, atol: float = 0.0, hint: str, unit: str = ""
) -> dict[str, Any]:
    """The entry of ``answers.json`` for exercise ``label`` with answer ``value``, without the answer.

    Each number ``x`` of the answer (each real and imaginary part of a complex
    one) has the tolerance ``atol + rtol * |x|`` (as :func:`numpy.isclose`; of
    a complex number, its modulus). The entry stores the grid cell for that
    tolerance and the digests of every cell within the tolerance of ``x``.

    Parameters
    ----------
    label
        The exercise's label in the book (``ex-...``).
    value
        The expected answer, a number or an array, in the unit ``unit``.
    rtol, atol
        Relative and absolute tolerance of a correct answer.
    hint
        What to tell a student whose answer is wrong (no answer in it).
    unit
        The unit of the answer, e.g. ``"m/s"``.

    Returns
    -------
    dict
        ``shape``, ``kind`` (``"float"`` or ``"complex"``), ``unit``,
        ``tolerance`` (as :func:`check` says it), ``hint`` and ``numbers``: for each
        number, its grid cell ``[mantissa, exponent]`` and its digests.

    Raises
    ------
    ValueError
        If the label does not start with ``ex-``, the tolerances are negative
        or both zero, the hint is empty, or a number of the answer is not
        finite or has a tolerance of zero (an answer of 0 needs ``atol``).

    Examples
    --------
    >>> entry = encode_answer("ex-demo", [4.29, 6.02], rtol=1e-3, hint="h", unit="m/s")
    >>> entry["shape"], entry["tolerance"], len(entry["numbers"])
    ([2], '0.1 %', 2)
    >>> encode_answer("ex-demo", 0.0, rtol=1e-3, hint="h")
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: value = 0.0: number 0 of ex-demo has a tolerance of 0; an answer that can be 0 needs atol > 0
    """
    check_answer_rules(label, rtol, atol, hint)
    values = np.asarray(value)
    kind = "complex" if np.iscomplexobj(values) else "float"
    values = values.astype(complex if kind == "complex" else float)
    moduli = np.repeat(np.abs(values.ravel()), 2 if kind == "complex" else 1)
    numbers = []
    for position, (x, modulus) in enumerate(zip(_parts(values), moduli)):
        tolerance = atol + rtol * float(modulus)
        if not math.isfinite(x):
            raise ArgumentError(f"value = {value!r}: number {position} of {label} is not finite")
        if tolerance <= 0:
            raise ArgumentError(
                f"value = {value!r}: number {position} of {label} has a tolerance of 0; "
                "an answer that can be 0 needs atol > 0"
            )
        mantissa, exponent = _step(tolerance)
        cells = range(_cell(x - tolerance, mantissa, exponent), _cell(x + tolerance, mantissa, exponent) + 1)
        digests = sorted(_digest(label, position, k) for k in cells)
        numbers.append({"cell": [mantissa, exponent], "digests": digests})
    return {
        "shape": list(values.shape),
        "kind": kind,
        "unit": unit,
        "tolerance": _tolerance_text(rtol, atol, unit),
        "hint": hint.strip().rstrip("."),
        "numbers": numbers,
    }


@functools.cache
def _table() -> Mapping[str, Any]:
    """The encoded answers shipped with the package (:data:`ANSWERS_FILE`), read once."""
    text = resources.files(__name__).joinpath(ANSWERS_FILE).read_text(encoding="utf-8")
    return json.loads(text)


def labels() -> list[str]:
    """Labels of all exercises that :func:`check` knows, sorted.

    Returns
    -------
    list of str
        The labels (``ex-...``), sorted.

    Examples
    --------
    >>> "ex-weave-period" in labels()
    True
    """
    return sorted(_table())


def _fmt(value: np.ndarray, unit: str) -> str:
    """A student's answer as text, e.g. ``"4.29 m/s"`` (never the expected one), shortened."""
    text = np.array2string(value, precision=6, threshold=8) if value.ndim else f"{value.item():.6g}"
    text = text if len(text) <= _SHOWN else text[: _SHOWN - 3] + "..."
    return f"{text} {_(unit) if unit else ''}".strip()  # a unit that is a word ("parameters") is translated


def _shown(value: object) -> str:
    if isinstance(value, (str, bytes)) and len(value) > _SHOWN:
        value = value[:_SHOWN]  # a huge text is never copied whole into a message
    text = repr(value)
    return text if len(text) <= _SHOWN else text[: _SHOWN - 3] + "..."


def _as_numbers(value: ArrayLike, label: str, kind: str) -> np.ndarray:
    """``value`` as a plain array of ``kind`` (``"float"`` or ``"complex"``), or an error."""
    if isinstance(value, (str, bytes, bool, np.bool_)):
        raise ArgumentTypeError(
            f"value = {_shown(value)}: the answer to {label} is a number or an array of numbers"
        )
    try:
        numbers = np.array(value, dtype=complex)
    except (TypeError, ValueError, OverflowError):
        raise ArgumentTypeError(
            f"value = {_shown(value)}: the answer to {label} is a number or an array of numbers"
        ) from None
    if kind == "float" and np.any(numbers.imag != 0):
        raise ArgumentError(
            f"value = {_shown(value)}: the answer to {label} is real; give a real number, not a complex one"
        )
    return numbers.real.astype(float) if kind == "float" else numbers


def _matches(label: str, given: np.ndarray, numbers: list[dict[str, Any]]) -> bool:
    """Whether every number of ``given`` lies in a grid cell whose digest ``numbers`` stores."""
    for position, (x, stored) in enumerate(zip(_parts(given), numbers)):
        if not math.isfinite(x):
            return False
        mantissa, exponent = stored["cell"]
        if not math.isfinite(x / (mantissa * 10.0**exponent)):
            return False
        if _digest(label, position, _cell(x, mantissa, exponent)) not in stored["digests"]:
            return False
    return True


def check(label: str, value: ArrayLike, *, table: Mapping[str, Any] | None = None) -> Feedback:
    """Tell a student whether ``value`` answers exercise ``label``; never reveal it.

    Returns one line of feedback, which a notebook shows and which is true
    if the answer is correct. The feedback repeats the student's value, the
    tolerance and, if the answer is wrong, the exercise's hint; it never
    contains the expected value.

    Parameters
    ----------
    label
        The exercise's label, as in the book (``ex-...``).
    value
        The student's answer, a number or an array, in the unit the exercise
        asks for. Complex answers (eigenvalues) are accepted where the
        expected answer is complex.
    table
        The encoded answers to check against (entries of
        :func:`encode_answer`); by default the book's, shipped with the package.

    Returns
    -------
    Feedback
        The feedback; ``bool(feedback)`` tells whether the answer is right
        within the exercise's tolerance.

    Raises
    ------
    TypeError
        If ``label`` is not a string or ``value`` is not numbers.
    ValueError
        If ``label`` is not a known exercise, ``value`` does not have the
        answer's shape, or is complex where the answer is real.

    Examples
    --------
    >>> check("ex-weave-period", 0.0)  # doctest: +ELLIPSIS
    Not yet: 0 s for ex-weave-period is off by more than ... Hint: ...
    >>> check("ex-no-such-exercise", 1.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: label = 'ex-no-such-exercise': no such exercise; known: ...
    """
    if not isinstance(label, str):
        raise ArgumentTypeError(
            f"label = {_shown(label)}: must be an exercise label (a str such as 'ex-weave-period')"
        )
    entries = _table() if table is None else table
    if label not in entries:
        raise ArgumentError(f"label = {_shown(label)}: no such exercise; known: {', '.join(sorted(entries))}")
    entry = entries[label]
    given = _as_numbers(value, label, entry["kind"])
    shape = tuple(entry["shape"])
    if given.shape != shape:
        raise ArgumentError(f"value has shape {given.shape}: the answer to {label} has shape {shape}")
    ok = _matches(label, given, entry["numbers"])
    shown = _fmt(given, entry["unit"])
    words = {"label": label, "shown": shown, "tolerance": entry["tolerance"]}
    if ok:
        message = _("Correct: {label} = {shown} is right (within {tolerance}).").format(**words)
    else:
        message = _("Not yet: {shown} for {label} is off by more than {tolerance}. Hint: {hint}.").format(
            **words, hint=_(entry["hint"])
        )
    return Feedback(label, ok, message)
