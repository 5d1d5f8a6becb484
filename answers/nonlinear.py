"""Answers of the exercises of the appendix *The nonlinear model* (computed, never typed in).

The nonlinear model is derived on first use (a few seconds), so it is imported
only when an answer is checked, not when the exercises are loaded. The
examples show the kind of answer, never its value or sign: the values are
asserted in ``tests/test_exercises_chapters_10_14.py``.
"""

from __future__ import annotations

import numpy as np

from bikelib import benchmark

from . import answer

__all__ = ["pitch_when_steered"]


@answer(
    "ex-nonlinear-pitch",
    rtol=1e-3,
    unit="deg",
    hint="solve the front wheel's contact condition with bikelib.nonlinear.pitch_angle "
    "at zero roll and a steer angle of 30 degrees, converted to radians; answer in degrees",
)
def pitch_when_steered() -> float:
    """Pitch [deg] of the benchmark's rear frame, upright and steered by 30 degrees.

    >>> isinstance(pitch_when_steered(), float)  # the kind of answer, not its value or sign
    True
    """
    from bikelib.nonlinear import pitch_angle

    return float(np.degrees(pitch_angle(benchmark(), 0.0, np.radians(30.0))))
