"""Feedback on the book's exercises, without giving the answer away.

Each exercise with a numeric answer registers a function that *computes* the
expected answer with :mod:`bikelib` (no answer is typed in), together with a
tolerance and a hint. A student calls :func:`check` with the exercise's label
and their answer and is told "correct" or "not yet", with the hint, but never
the expected value.

The answers live in one module per chapter (``bikelib.exercises.<chapter>``),
found automatically.

>>> register_answer("ex-demo-total-mass", lambda: 94.0, rtol=1e-3,
...                 hint="add the four masses", unit="kg")  # doctest: +ELLIPSIS
<function <lambda> at ...>
>>> check("ex-demo-total-mass", 94.0)
Correct: ex-demo-total-mass = 94 kg is right (within 0.1 %).
True
>>> check("ex-demo-total-mass", 90.0)
Not yet: 90 kg for ex-demo-total-mass is off by more than 0.1 %. Hint: add the four masses.
False
>>> del _REGISTRY["ex-demo-total-mass"]  # the demo is not an exercise of the book
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["check", "register_answer", "answer", "labels"]


@dataclass(frozen=True)
class _Answer:
    compute: Callable[[], Any]
    rtol: float
    atol: float
    hint: str
    unit: str


_REGISTRY: dict[str, _Answer] = {}
_loaded = False


def register_answer(
    label: str, compute: Callable[[], Any], *, rtol: float = 1e-3,
    atol: float = 0.0, hint: str, unit: str = "",
) -> Callable[[], Any]:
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
    """
    if not label.startswith("ex-"):
        raise ValueError(f"label = {label!r}: exercise labels start with 'ex-'")
    if rtol < 0 or atol < 0 or (rtol == 0 and atol == 0):
        raise ValueError(f"rtol = {rtol!r}, atol = {atol!r}: need rtol >= 0, atol >= 0, not both 0")
    _REGISTRY[label] = _Answer(compute, rtol, atol, hint, unit)
    return compute


def answer(label: str, **options: Any) -> Callable[[Callable[[], Any]], Callable[[], Any]]:
    """Decorator form of :func:`register_answer`: ``@answer("ex-...", hint=...)``."""
    def decorate(compute: Callable[[], Any]) -> Callable[[], Any]:
        return register_answer(label, compute, **options)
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
    """Labels of all exercises that :func:`check` knows, sorted."""
    _load_chapters()
    return sorted(_REGISTRY)


def _fmt(value: Any, unit: str) -> str:
    text = np.array2string(np.asarray(value), precision=6) if np.ndim(value) else f"{value:.6g}"
    return f"{text} {unit}".strip()


def check(label: str, value: Any) -> bool:
    """Tell a student whether ``value`` answers exercise ``label``; never reveal it.

    Prints one line of feedback and returns ``True`` if correct.

    Raises
    ------
    ValueError
        If ``label`` is not a known exercise, or ``value`` is not a number
        or array of the answer's shape.
    """
    _load_chapters()
    if label not in _REGISTRY:
        raise ValueError(f"label = {label!r}: no such exercise; known: {', '.join(sorted(_REGISTRY))}")
    entry = _REGISTRY[label]
    expected = np.asarray(entry.compute(), dtype=float)
    try:
        given = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"value = {value!r}: the answer to {label} is a number or an array of numbers") from None
    if given.shape != expected.shape:
        raise ValueError(
            f"value has shape {given.shape}: the answer to {label} has shape {expected.shape}"
        )
    ok = bool(np.all(np.isfinite(given)) and np.allclose(given, expected, rtol=entry.rtol, atol=entry.atol))
    tol = f"{100 * entry.rtol:.2g} %" if entry.rtol else f"{entry.atol:g} {entry.unit}".strip()
    if ok:
        print(f"Correct: {label} = {_fmt(value, entry.unit)} is right (within {tol}).")
    else:
        print(f"Not yet: {_fmt(value, entry.unit)} for {label} is off by more than {tol}. Hint: {entry.hint}.")
    return ok
