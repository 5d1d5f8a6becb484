"""Feedback on the book's exercises, without giving the answer away.

Each exercise with a numeric answer registers a function that *computes* the
expected answer with :mod:`bikelib` (no answer is typed in), together with a
tolerance and a hint. A student calls :func:`check` with the exercise's label
and their answer and is told "correct" or "not yet", with the hint, but never
the expected value.

The answers live in one module per chapter (``bikelib.exercises.<chapter>``),
found automatically. A label can be registered once only, so two chapters
cannot silently claim the same exercise.

>>> register_answer("ex-demo-total-mass", lambda: 94.0, rtol=1e-3,
...                 hint="add the four masses", unit="kg")  # doctest: +ELLIPSIS
<function <lambda> at ...>
>>> check("ex-demo-total-mass", 94.0)
Correct: ex-demo-total-mass = 94 kg is right (within 0.1 %).
>>> check("ex-demo-total-mass", 90.0)
Not yet: 90 kg for ex-demo-total-mass is off by more than 0.1 %. Hint: add the four masses.
>>> del _REGISTRY["ex-demo-total-mass"]  # the demo is not an exercise of the book
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["check", "Feedback", "register_answer", "answer", "labels"]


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


@dataclass(frozen=True)
class _Answer:
    compute: Callable[[], ArrayLike]
    rtol: float
    atol: float
    hint: str
    unit: str

    @property
    def origin(self) -> str:
        """``module.qualname`` of the function that computes the answer."""
        return f"{getattr(self.compute, '__module__', '?')}.{getattr(self.compute, '__qualname__', '?')}"


_REGISTRY: dict[str, _Answer] = {}
_loaded = False


def register_answer(
    label: str,
    compute: Callable[[], ArrayLike],
    *,
    rtol: float = 1e-3,
    atol: float = 0.0,
    hint: str,
    unit: str = "",
) -> Callable[[], ArrayLike]:
    """Register how to compute the answer of exercise ``label``.

    Parameters
    ----------
    label
        The exercise's label in the book (``ex-...``).
    compute
        A function of no arguments returning the expected answer (a number
        or an array) in the unit ``unit``.
    rtol, atol
        Relative and absolute tolerance of a correct answer.
    hint
        What to tell a student whose answer is wrong (no answer in it).
    unit
        The unit of the answer, e.g. ``"m/s"``.

    Returns
    -------
    Callable
        ``compute`` itself, so that the decorator form keeps the function.

    Raises
    ------
    ValueError
        If the label does not start with ``ex-``, is already registered by
        another function, the tolerances are negative or both zero, ``compute``
        is not callable or the hint is empty.

    Examples
    --------
    >>> register_answer("demo", lambda: 1.0, hint="h")
    Traceback (most recent call last):
    ...
    ValueError: label = 'demo': exercise labels start with 'ex-'
    """
    if not isinstance(label, str) or not label.startswith("ex-"):
        raise ValueError(f"label = {label!r}: exercise labels start with 'ex-'")
    if not callable(compute):
        raise ValueError(f"compute = {compute!r}: must be a function of no arguments")
    if not (rtol >= 0 and atol >= 0) or (rtol == 0 and atol == 0):
        raise ValueError(f"rtol = {rtol!r}, atol = {atol!r}: need rtol >= 0, atol >= 0, not both 0")
    if not isinstance(hint, str) or not hint.strip():
        raise ValueError(f"hint = {hint!r}: a wrong answer needs a hint (a non-empty string)")
    entry = _Answer(compute, rtol, atol, hint.strip().rstrip("."), unit)
    old = _REGISTRY.get(label)
    if old is not None and old.origin != entry.origin:  # a re-import may register again
        raise ValueError(
            f"label = {label!r}: already registered by {old.origin}, not again by {entry.origin}"
        )
    _REGISTRY[label] = entry
    return compute


def answer(
    label: str, *, rtol: float = 1e-3, atol: float = 0.0, hint: str, unit: str = ""
) -> Callable[[Callable[[], ArrayLike]], Callable[[], ArrayLike]]:
    """Decorator form of :func:`register_answer`: ``@answer("ex-...", hint=...)``, with its options.

    Parameters
    ----------
    label
        The exercise's label in the book (``ex-...``).
    rtol, atol
        Relative and absolute tolerance of a correct answer.
    hint
        What to tell a student whose answer is wrong (no answer in it).
    unit
        The unit of the answer, e.g. ``"m/s"``.

    Returns
    -------
    Callable
        The decorator: it registers the function of no arguments it is
        applied to, as :func:`register_answer` does, and returns it unchanged.

    Raises
    ------
    ValueError
        When the decorator is applied, for the reasons of :func:`register_answer`.

    Examples
    --------
    >>> @answer("ex-demo-wheelbase", rtol=1e-3, hint="read it from the parameters", unit="m")
    ... def demo_wheelbase() -> float:
    ...     return 1.5
    >>> check("ex-demo-wheelbase", 1.2)
    Not yet: 1.2 m for ex-demo-wheelbase is off by more than 0.1 %. Hint: read it from the parameters.
    >>> del _REGISTRY["ex-demo-wheelbase"]  # the demo is not an exercise of the book
    """

    def decorate(compute: Callable[[], ArrayLike]) -> Callable[[], ArrayLike]:
        return register_answer(label, compute, rtol=rtol, atol=atol, hint=hint, unit=unit)

    return decorate


def _load_chapters() -> None:
    """Import every ``bikelib.exercises.*`` module once, to fill the registry."""
    global _loaded
    if _loaded:
        return
    for info in pkgutil.iter_modules(__path__):
        importlib.import_module(f"{__name__}.{info.name}")
    _loaded = True


def labels() -> list[str]:
    """Labels of all exercises that :func:`check` knows, sorted.

    Every chapter's module of answers is imported first (once).

    Returns
    -------
    list of str
        The labels (``ex-...``), sorted.

    Examples
    --------
    >>> all(label.startswith("ex-") for label in labels())
    True
    """
    _load_chapters()
    return sorted(_REGISTRY)


def _fmt(value: np.ndarray, unit: str) -> str:
    """A student's answer as text, e.g. ``"4.29 m/s"`` (never the expected one)."""
    text = np.array2string(value, precision=6) if value.ndim else f"{value.item():.6g}"
    return f"{text} {unit}".strip()


def _as_numbers(value: ArrayLike, label: str, kind: type) -> np.ndarray:
    """``value`` as an array of ``kind`` (float or complex), or a ValueError."""
    if isinstance(value, (str, bytes, bool, np.bool_)):
        raise TypeError(f"value = {value!r}: the answer to {label} is a number or an array of numbers")
    try:
        numbers = np.asarray(value, dtype=complex)
    except (TypeError, ValueError):
        raise TypeError(
            f"value = {value!r}: the answer to {label} is a number or an array of numbers"
        ) from None
    if kind is float and np.any(numbers.imag != 0):
        raise ValueError(
            f"value = {value!r}: the answer to {label} is real; give a real number, not a complex one"
        )
    return numbers.real.astype(float) if kind is float else numbers


def check(label: str, value: ArrayLike) -> Feedback:
    """Tell a student whether ``value`` answers exercise ``label``; never reveal it.

    Returns one line of feedback, which a notebook shows and which is true
    if the answer is correct. The feedback repeats the student's value, the tolerance and, if the answer is
    wrong, the exercise's hint; it never contains the expected value.

    Parameters
    ----------
    label
        The exercise's label, as in the book (``ex-...``).
    value
        The student's answer, a number or an array, in the unit the exercise
        asks for. Complex answers (eigenvalues) are accepted where the
        expected answer is complex.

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
    A made-up exercise (those of the book are registered by their chapters):

    >>> register_answer("ex-demo-speed", lambda: 5.0, rtol=0.01,
    ...                 hint="read it off the graph", unit="m/s")  # doctest: +ELLIPSIS
    <function <lambda> at ...>
    >>> check("ex-demo-speed", 4.0)
    Not yet: 4 m/s for ex-demo-speed is off by more than 1 %. Hint: read it off the graph.
    >>> feedback = check("ex-demo-speed", 5.02)
    >>> feedback
    Correct: ex-demo-speed = 5.02 m/s is right (within 1 %).
    >>> bool(feedback)
    True
    >>> del _REGISTRY["ex-demo-speed"]  # the demo is not an exercise of the book
    """
    if not isinstance(label, str):
        raise TypeError(f"label = {label!r}: must be an exercise label (a str such as 'ex-weave-period')")
    _load_chapters()
    if label not in _REGISTRY:
        raise ValueError(f"label = {label!r}: no such exercise; known: {', '.join(sorted(_REGISTRY))}")
    entry = _REGISTRY[label]
    expected = np.asarray(entry.compute())
    kind = complex if np.iscomplexobj(expected) else float
    expected = expected.astype(kind)
    given = _as_numbers(value, label, kind)
    if given.shape != expected.shape:
        raise ValueError(f"value has shape {given.shape}: the answer to {label} has shape {expected.shape}")
    ok = bool(np.all(np.isfinite(given)) and np.allclose(given, expected, rtol=entry.rtol, atol=entry.atol))
    tol = f"{100 * entry.rtol:.2g} %" if entry.rtol else f"{entry.atol:g} {entry.unit}".strip()
    if ok:
        message = f"Correct: {label} = {_fmt(given, entry.unit)} is right (within {tol})."
    else:
        message = (
            f"Not yet: {_fmt(given, entry.unit)} for {label} is off by more than {tol}. Hint: {entry.hint}."
        )
    return Feedback(label, ok, message)
