"""The key of the book's exercises: how each numeric answer is computed (instructors only).

This package is not part of ``bikelib`` and is not in its wheel, the
student edition or the site's download. Each exercise with a numeric answer
registers, in the module of its part of the book (``answers.modelling``,
``.stability``, ``.control``, ``.nonlinear``, ``.balance``), a function
that *computes* the answer with ``bikelib`` (no answer is typed in), with a
tolerance and a hint. From them ``python -m answers`` writes
``bikelib/exercises/answers.json``, the encoded answers with which
:func:`bikelib.exercises.check` gives feedback; ``python -m answers
--check`` (run by ``make check``) fails when that file is out of date.

A label can be registered once only, so two parts cannot silently claim
the same exercise.

>>> @answer("ex-demo-wheelbase", rtol=1e-3, hint="read it from the parameters", unit="m")
... def demo_wheelbase() -> float:
...     return 1.5
>>> compute("ex-demo-wheelbase")
1.5
>>> del REGISTRY["ex-demo-wheelbase"]  # the demo is not an exercise of the book
"""

from __future__ import annotations

import argparse
import importlib
import json
import pkgutil
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from bikelib.exercises import ANSWERS_FILE, check_answer_rules, encode_answer

__all__ = ["Answer", "REGISTRY", "answer", "compute", "labels", "encoded", "ANSWERS_PATH", "main"]

#: Where the encoded answers go: the file that ``bikelib.exercises`` ships.
ANSWERS_PATH = Path(__file__).resolve().parents[1] / "bikelib" / "exercises" / ANSWERS_FILE


@dataclass(frozen=True)
class Answer:
    """How an exercise's answer is computed and judged."""

    compute: Callable[[], ArrayLike]
    rtol: float
    atol: float
    hint: str
    unit: str

    @property
    def origin(self) -> str:
        """``module.qualname`` of the function that computes the answer."""
        return f"{getattr(self.compute, '__module__', '?')}.{getattr(self.compute, '__qualname__', '?')}"


#: Every registered answer, by label.
REGISTRY: dict[str, Answer] = {}
_loaded = False


def answer(
    label: str, *, rtol: float = 1e-3, atol: float = 0.0, hint: str, unit: str = ""
) -> Callable[[Callable[[], ArrayLike]], Callable[[], ArrayLike]]:
    """Register the decorated function of no arguments as the answer of exercise ``label``.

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
        The decorator; it returns the function unchanged.

    Raises
    ------
    ValueError
        If the label does not start with ``ex-`` or is registered already by
        another function, the tolerances are negative or both zero, or the
        hint is empty.
    """
    check_answer_rules(label, rtol, atol, hint)

    def decorate(function: Callable[[], ArrayLike]) -> Callable[[], ArrayLike]:
        entry = Answer(function, rtol, atol, hint.strip().rstrip("."), unit)
        old = REGISTRY.get(label)
        if old is not None and old.origin != entry.origin:  # a re-import may register again
            raise ValueError(
                f"label = {label!r}: already registered by {old.origin}, not again by {entry.origin}"
            )
        REGISTRY[label] = entry
        return function

    return decorate


def _load() -> None:
    """Import every part's module once, to fill :data:`REGISTRY`."""
    global _loaded
    if not _loaded:
        for info in pkgutil.iter_modules(__path__):
            if not info.name.startswith("_"):
                importlib.import_module(f"{__name__}.{info.name}")
        _loaded = True


def labels() -> list[str]:
    """The labels of every registered exercise, sorted."""
    _load()
    return sorted(REGISTRY)


def compute(label: str) -> Any:
    """The answer of exercise ``label``, computed now."""
    _load()
    if label not in REGISTRY:
        raise ValueError(f"label = {label!r}: no such exercise; known: {', '.join(sorted(REGISTRY))}")
    return REGISTRY[label].compute()


def encoded(label: str, value: ArrayLike | None = None) -> dict[str, Any]:
    """The entry of ``answers.json`` for ``label``: its answer ``value`` (by default computed now), encoded."""
    value = compute(label) if value is None else value
    entry = REGISTRY[label]
    return encode_answer(
        label, np.asarray(value), rtol=entry.rtol, atol=entry.atol, hint=entry.hint, unit=entry.unit
    )


def _text(table: dict[str, Any]) -> str:
    return json.dumps(table, indent=1, sort_keys=True) + "\n"


def main(argv: list[str] | None = None) -> int:
    """``python -m answers [--check]``: write (or check) ``bikelib/exercises/answers.json``."""
    parser = argparse.ArgumentParser(prog="python -m answers", description=main.__doc__)
    parser.add_argument("--check", action="store_true", help="fail if the file is out of date")
    args = parser.parse_args(argv)
    text = _text({label: encoded(label) for label in labels()})
    if args.check:
        if not ANSWERS_PATH.is_file() or ANSWERS_PATH.read_text(encoding="utf-8") != text:
            print(f"{ANSWERS_PATH} is out of date: run python -m answers", file=sys.stderr)
            return 1
        return 0
    ANSWERS_PATH.write_text(text, encoding="utf-8")
    print(f"wrote {len(REGISTRY)} encoded answers to {ANSWERS_PATH}")
    return 0
