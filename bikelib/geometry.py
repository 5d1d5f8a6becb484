"""Where the parts of the bicycle are: points of the upright bicycle from its parameters.

Geometry is computed here and drawn by :mod:`bikelib.plotting`. The formulas are written once,
in :func:`side_view_points`, over the functions they call: NumPy's for the library
(:func:`bicycle_geometry`), SymPy's for the site, whose JavaScript is printed from them
(:mod:`bikelib.javascript`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from .model import intermediate_quantities
from .parameters import BenchmarkParameters

__all__ = ["POINT_NAMES", "side_view_points", "bicycle_geometry"]

#: The points of :func:`bicycle_geometry`, in its order.
POINT_NAMES = (
    "rear_contact",
    "front_contact",
    "rear_hub",
    "front_hub",
    "axis_ground",
    "axis_top",
    "steer_dir",
    "com_B",
    "com_H",
    "com_A",
    "com_T",
)


def side_view_points(
    p: Any,
    q: Mapping[str, Any],
    sin: Callable[[Any], Any] = np.sin,
    cos: Callable[[Any], Any] = np.cos,
    maximum: Callable[..., Any] = max,
) -> dict[str, tuple[Any, Any]]:
    """The side-view points ``(x, height)`` of the upright bicycle, as expressions of ``p`` and ``q``.

    The one copy of the geometry's formulas: numbers with NumPy's functions, SymPy expressions
    with SymPy's (``sympy.sin``, ``sympy.cos``, ``sympy.Max``), which the site prints as
    JavaScript.

    Parameters
    ----------
    p
        The parameters as attributes (``p.w``, ``p.lam``, ...): a bicycle, or symbols.
    q
        The intermediate quantities ``xA, zA, xT, zT`` (of
        :func:`bikelib.model.intermediate_quantities`) [m].
    sin, cos
        The sine and cosine to use.
    maximum
        The maximum of several values.

    Returns
    -------
    dict
        ``{name: (x, height)}`` for :data:`POINT_NAMES` [m] (``steer_dir``: a unit vector [-]).

    Examples
    --------
    >>> import sympy as sm
    >>> from types import SimpleNamespace
    >>> from bikelib.parameters import PARAMETER_NAMES
    >>> p = SimpleNamespace(**{n: sm.Symbol(n) for n in PARAMETER_NAMES})
    >>> q = {n: sm.Symbol(n) for n in ("xA", "zA", "xT", "zT")}
    >>> points = side_view_points(p, q, sm.sin, sm.cos, sm.Max)
    >>> points["axis_ground"], points["com_A"]
    ((c + w, 0.0), (xA, -zA))
    """
    steer = (-sin(p.lam), cos(p.lam))
    ground = (p.w + p.c, 0.0)
    # a point well above the front frame; bounded near lam = pi/2, where the axis lies flat
    reach = 1.3 * maximum(p.rF, -p.zH, 0.5) / maximum(cos(p.lam), 0.25)
    points = {
        "rear_contact": (0.0, 0.0),
        "front_contact": (p.w, 0.0),
        "rear_hub": (0.0, p.rR),
        "front_hub": (p.w, p.rF),
        "axis_ground": ground,
        "axis_top": (ground[0] + reach * steer[0], ground[1] + reach * steer[1]),
        "steer_dir": steer,
        "com_B": (p.xB, -p.zB),
        "com_H": (p.xH, -p.zH),
        "com_A": (q["xA"], -q["zA"]),
        "com_T": (q["xT"], -q["zT"]),
    }
    return points


def bicycle_geometry(p: BenchmarkParameters) -> dict[str, np.ndarray]:
    """Side-view points of the bicycle in the upright reference configuration.

    Coordinates are ``(x, height)`` [m]: x forward from the rear contact
    point, height up from the ground (the benchmark's z points down, so
    ``height = -z``).

    Parameters
    ----------
    p
        The bicycle.

    Returns
    -------
    dict
        ``rear_contact``, ``front_contact``, ``rear_hub``, ``front_hub``, the
        ground point of the steer axis ``axis_ground`` (a trail ``c`` ahead of
        the front contact), ``axis_top`` (a point high on the steer axis),
        ``steer_dir`` (unit vector up the axis), the centres of mass
        ``com_B``, ``com_H``, ``com_A`` (front assembly) and ``com_T`` (whole
        bicycle).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> geo = bicycle_geometry(benchmark())
    >>> geo["axis_ground"].round(3).tolist(), geo["com_B"].tolist()
    ([1.1, 0.0], [0.3, 0.9])
    """
    q = {k: float(v) for k, v in intermediate_quantities(p).items() if k in ("xA", "zA", "xT", "zT")}
    return {k: np.array(v, dtype=float) for k, v in side_view_points(p, q).items()}
