"""The explorers' controls and what they show, said once for the site and the notebook.

The book has two explorers of the same model: one on the site, computed in
the reader's browser (``book/_static/explorer.js``), and one in the notebook
of the design chapter, with ipywidgets on the Python kernel. Both read the
table :data:`CONTROLS` (the site through
:func:`bikelib.javascript.site_constants`), so a slider has the same name,
range, step and starting value in both.

>>> from bikelib import benchmark
>>> [c.key for c in CONTROLS]
['mB', 'c', 'lam', 'w', 'hB', 'IRyy', 'IFyy']
>>> p = apply_controls(benchmark(), {"lam": 20.0, "hB": 1.0})
>>> round(float(p.lam), 6), p.zB
(0.349066, -1.0)
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .errors import ArgumentError
from .i18n import N_
from .model import eigenvalues
from .modes import TrackedModes, track_modes
from .parameters import BenchmarkParameters
from .stable_speeds import StableSpeedRange, stable_speed_range

__all__ = [
    "Control",
    "CONTROLS",
    "SPEED",
    "EXPLORER_SPEEDS",
    "control_values",
    "apply_controls",
    "explorer_view",
]


@dataclass(frozen=True)
class Control:
    """A slider of the explorers: what it sets, in which unit, over which range.

    The value shown is ``scale * p.<parameter>``: degrees for the steer-axis
    tilt, a height above the ground for the rear frame's centre of mass.

    Attributes
    ----------
    key : str
        The control's name (a parameter's, or ``lam`` shown in degrees, ``hB`` for ``-zB``).
    label : str
        What it sets, in words.
    symbol : str
        Its symbol, with ``_`` before a subscript (``m_B``).
    unit : str
        The unit of the value shown.
    minimum, maximum, step : float
        The slider's range and step, in that unit.
    parameter : str
        The benchmark parameter it sets.
    scale : float
        Shown value per unit of the parameter.
    spin : bool
        Whether it is a wheel's spin inertia (which the site's switch turns off).

    Examples
    --------
    >>> CONTROLS[2].symbol, CONTROLS[2].unit, CONTROLS[2].minimum, CONTROLS[2].maximum
    ('λ', 'deg', 0.0, 45.0)
    """

    key: str
    label: str
    symbol: str
    unit: str
    minimum: float
    maximum: float
    step: float
    parameter: str
    scale: float = 1.0
    spin: bool = False


#: The explorers' sliders, in the order shown. The ranges reach past the
#: benchmark on both sides: a negative trail, an upright steer axis, wheels
#: that do not spin.
CONTROLS: tuple[Control, ...] = (
    Control("mB", N_("rear-frame mass"), "m_B", "kg", 30.0, 200.0, 0.5, "mB"),
    Control("c", N_("trail"), "c", "m", -0.05, 0.3, 0.001, "c"),
    Control("lam", N_("steer-axis tilt"), "λ", "deg", 0.0, 45.0, 0.1, "lam", scale=180.0 / math.pi),
    Control("w", N_("wheelbase"), "w", "m", 0.6, 1.5, 0.005, "w"),
    Control("hB", N_("rear-frame centre-of-mass height"), "−z_B", "m", 0.3, 1.4, 0.005, "zB", scale=-1.0),
    Control("IRyy", N_("rear wheel spin inertia"), "I_Ryy", "kg m²", 0.0, 0.12, 0.001, "IRyy", spin=True),
    Control("IFyy", N_("front wheel spin inertia"), "I_Fyy", "kg m²", 0.0, 0.28, 0.001, "IFyy", spin=True),
)

#: The slider of the speed [m/s] at which the explorers mark the eigenvalues (its ``parameter`` is empty).
SPEED = Control("v", N_("forward speed"), "v", "m/s", 0.0, 10.0, 0.1, "")

#: The speeds of the explorers' eigenvalue plots [m/s].
EXPLORER_SPEEDS = np.linspace(SPEED.minimum, SPEED.maximum, 201)


def control_values(p: BenchmarkParameters) -> dict[str, float]:
    """The value of every control of :data:`CONTROLS` for the bicycle ``p``, in the controls' units.

    Parameters
    ----------
    p
        A bicycle.

    Returns
    -------
    dict
        Control key to value (the sliders' starting values for the benchmark).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> {k: round(v, 3) for k, v in control_values(benchmark()).items()}
    {'mB': 85.0, 'c': 0.08, 'lam': 18.0, 'w': 1.02, 'hB': 0.9, 'IRyy': 0.12, 'IFyy': 0.28}
    """
    return {c.key: c.scale * float(getattr(p, c.parameter)) for c in CONTROLS}


def apply_controls(p: BenchmarkParameters, values: Mapping[str, float]) -> BenchmarkParameters:
    """The bicycle ``p`` with the controls in ``values`` set (a new bicycle; ``p`` is unchanged).

    Parameters
    ----------
    p
        The bicycle to start from.
    values
        Control key (of :data:`CONTROLS`) to value, in the control's unit.

    Returns
    -------
    BenchmarkParameters
        The new bicycle, validated as any bicycle is.

    Raises
    ------
    ValueError
        If a key is not a control's, or the bicycle it gives is not physical.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> apply_controls(benchmark(), {"speed": 5.0})
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: values has the key 'speed': not a control; the controls are mB, c, lam, w, hB, IRyy, IFyy
    """
    by_key = {c.key: c for c in CONTROLS}
    unknown = [k for k in values if k not in by_key]
    if unknown:
        raise ArgumentError(
            f"values has the key {unknown[0]!r}: not a control; the controls are {', '.join(by_key)}"
        )
    return p.replace(**{by_key[k].parameter: float(x) / by_key[k].scale for k, x in values.items()})


def explorer_view(p: BenchmarkParameters, v: float) -> tuple[TrackedModes, StableSpeedRange | None, str]:
    """What an explorer shows of the bicycle ``p`` marked at the speed ``v``.

    Parameters
    ----------
    p
        The bicycle.
    v
        The marked speed [m/s].

    Returns
    -------
    modes : TrackedModes
        Its eigenvalues over :data:`EXPLORER_SPEEDS`, tracked and named.
    stable : StableSpeedRange or None
        Its exact self-stable range, None if it is never self-stable.
    title : str
        The sentence above the plots.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> _, stable, title = explorer_view(benchmark(), 5.0)
    >>> title
    'self-stable from 4.292 to 6.024 m/s; at 5.0 m/s the largest real part is -0.323 1/s'
    """
    modes = track_modes(p, EXPLORER_SPEEDS)
    stable = stable_speed_range(p)
    largest = float(eigenvalues(p, v).real.max())
    text = "never self-stable" if stable is None else f"self-stable {stable:.3f}"
    return modes, stable, f"{text}; at {v:.1f} m/s the largest real part is {largest:+.3f} 1/s"
