"""Answers of the exercises of the chapter *Why a bicycle balances* (computed, never typed in).

>>> from bikelib.exercises import check
>>> check("ex-front-spin", 5.0)  # doctest: +ELLIPSIS
Not yet: 5 m/s for ex-front-spin is off by ... Hint: ...
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize_scalar

from bikelib import benchmark
from bikelib.model import intermediate_quantities
from bikelib.parameters import two_mass_skate
from bikelib.stable_speeds import stable_range_batch, stable_speed_intervals

from . import answer

__all__ = ["tms_steer_torque", "front_spin_weave_speed", "tms_negative_trail_lowest_weave"]


@answer(
    "ex-tms-steer-torque",
    rtol=1e-3,
    unit="N m",
    hint="the trail is zero, so S_A = m_H u_A with u_A = (x_H - w - c) cos(lam) - z_H sin(lam); "
    "the torque is g S_A phi with phi in radians",
)
def tms_steer_torque(lean_deg: float = 5.0) -> float:
    """Gravity's steer torque [N m] on the two-mass-skate bicycle held at rest at a lean of ``lean_deg``.

    Parameters
    ----------
    lean_deg
        The lean angle [deg].

    Examples
    --------
    >>> isinstance(tms_steer_torque(), float)
    True
    """
    p = two_mass_skate()
    return float(p.g * intermediate_quantities(p)["SA"] * np.radians(lean_deg))


@answer(
    "ex-front-spin",
    rtol=1e-3,
    unit="m/s",
    hint="replace IFyy by 0 (keep IRyy) and compute the self-stable speed intervals; "
    "the answer is where the first one starts",
)
def front_spin_weave_speed() -> float:
    """The speed [m/s] from which the benchmark without its front wheel's spin is self-stable.

    >>> isinstance(front_spin_weave_speed(), float)
    True
    """
    return float(stable_speed_intervals(benchmark().replace(IFyy=0.0))[0].v_weave)


@answer(
    "ex-tms-negative-trail",
    rtol=1e-3,
    unit="m/s",
    hint="with c = -0.02 m and lam = -5 deg, sweep x_H from 1.0 to 1.25 m with stable_range_batch, "
    "then minimise the weave speed near the lowest point of the sweep",
)
def tms_negative_trail_lowest_weave() -> float:
    """The lowest weave speed [m/s] of the TMS with c = -0.02 m, lam = -5 deg, over the front mass's x_H.

    >>> isinstance(tms_negative_trail_lowest_weave(), float)
    True
    """
    p = two_mass_skate().replace(c=-0.02, lam=np.radians(-5.0))
    best = minimize_scalar(
        lambda xH: float(stable_range_batch(p.replace(xH=xH))[0]),  # nan where never self-stable
        bounds=(1.03, 1.17),
        method="bounded",
        options={"xatol": 1e-9},
    )
    return float(best.fun)
