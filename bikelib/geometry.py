"""Where the parts of the bicycle are: points of the upright bicycle from its parameters.

Geometry is computed here and drawn by :mod:`bikelib.plotting`.
"""

from __future__ import annotations

import numpy as np

from .model import intermediate_quantities
from .parameters import BenchmarkParameters

__all__ = ["bicycle_geometry"]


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
    q = intermediate_quantities(p)
    steer_dir = np.array([-np.sin(p.lam), np.cos(p.lam)])
    axis_ground = np.array([p.w + p.c, 0.0])
    return {
        "rear_contact": np.array([0.0, 0.0]),
        "front_contact": np.array([p.w, 0.0]),
        "rear_hub": np.array([0.0, p.rR]),
        "front_hub": np.array([p.w, p.rF]),
        "axis_ground": axis_ground,
        "axis_top": axis_ground + 1.3 * max(p.rF, -p.zH, 0.5) / np.cos(p.lam) * steer_dir,
        "steer_dir": steer_dir,
        "com_B": np.array([p.xB, -p.zB]),
        "com_H": np.array([p.xH, -p.zH]),
        "com_A": np.array([float(q["xA"]), -float(q["zA"])]),
        "com_T": np.array([float(q["xT"]), -float(q["zT"])]),
    }
