"""Answers of the exercises of the part *Modelling the bicycle* (computed, never typed in).

The chapters: the benchmark bicycle, the linear model, the matrices
symbolically and the errata of the thesis. The docstrings do not give the
answers away; the tests (``tests/test_exercises_chapters_1_7.py``) compare
each answer with an independent computation or a published value.

>>> from bikelib.exercises import check
>>> check("ex-mass-entry-by-hand", 80.0)  # doctest: +ELLIPSIS
Not yet: 80 kg m^2 for ex-mass-entry-by-hand is off by ... Hint: ...
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from bikelib import benchmark, canonical_matrices, intermediate_quantities
from bikelib.model import state_matrices
from bikelib.parameters import with_rear_load
from bikelib.stable_speeds import stable_range_batch
from bikelib.symbolic import dependence_table, symbolic_matrices
from bikelib.thesis import thesis_quantities

from . import answer

__all__ = [
    "normal_trail",
    "rear_frame_iyy_range",
    "CARGO_LOAD",
    "cargo_com_height",
    "point_mass_fall_rate",
    "steer_gravity_stiffness",
    "BALANCE_SPEED",
    "wheelbase_for_balance_speed",
    "roll_inertia",
    "k2_parameter_count",
    "heavier_front_frame_mass_matrix",
    "capsize_speed_from_stiffness",
    "thesis_front_height",
    "rest_state_determinant",
]

# -- the benchmark bicycle ---------------------------------------------------------------


@answer(
    "ex-normal-trail",
    rtol=1e-6,
    unit="m",
    hint="the trail c is measured along the ground; the distance to the steer axis is the "
    "side of a right triangle whose other angle is the steer axis tilt lambda",
)
def normal_trail() -> float:
    """The perpendicular distance [m] of the front contact point from the steer axis (normal trail).

    >>> normal_trail() < benchmark().c
    True
    """
    p = benchmark()
    return float(intermediate_quantities(p)["mu"] * p.w)  # mu = c cos(lambda) / w


@answer(
    "ex-rear-frame-iyy-range",
    rtol=1e-6,
    unit="kg m^2",
    hint="the principal moments of the xz block are the eigenvalues I1 <= I2 of "
    "[[IBxx, IBxz], [IBxz, IBzz]]; every moment must not exceed the sum of the other two",
)
def rear_frame_iyy_range() -> np.ndarray:
    """The smallest and largest I_Byy [kg m^2] with which the benchmark's rear frame can exist.

    >>> low, high = rear_frame_iyy_range()
    >>> bool(low < benchmark().IByy < high)
    True
    """
    p = benchmark()
    i1, i2 = np.linalg.eigvalsh([[p.IBxx, p.IBxz], [p.IBxz, p.IBzz]])
    return np.array([i2 - i1, i1 + i2])


#: The load of the cargo exercise: mass [kg], x ahead of the rear contact [m], height [m].
CARGO_LOAD = (20.0, 0.0, 0.6)


@answer(
    "ex-cargo-load-height",
    rtol=1e-6,
    unit="m",
    hint="the height of the centre of mass of the loaded bicycle is the mass-weighted mean "
    "of the bicycle's and the load's heights",
)
def cargo_com_height() -> float:
    """Height [m] of the centre of mass of the benchmark bicycle with the load :data:`CARGO_LOAD`.

    >>> cargo_com_height() > 0
    True
    """
    return float(-intermediate_quantities(with_rear_load(benchmark(), *CARGO_LOAD))["zT"])


# -- the linear model --------------------------------------------------------------------


@answer(
    "ex-point-mass-fall",
    rtol=1e-4,
    unit="1/s",
    hint="for a point mass m at height h on a hinge at the ground, m h^2 phi'' = m g h phi; "
    "try phi = exp(s t) and use the height of the benchmark's centre of mass",
)
def point_mass_fall_rate() -> float:
    """The rate [1/s] at which a point-mass inverted pendulum as high as the benchmark's centre falls.

    >>> point_mass_fall_rate() > 0
    True
    """
    p = benchmark()
    return float(np.sqrt(p.g / -intermediate_quantities(p)["zT"]))


@answer(
    "ex-k0-steer-entry",
    rtol=1e-6,
    unit="kg m",
    hint="K0_deltadelta = -S_A sin(lambda) with S_A = m_A u_A + mu m_T x_T; build m_A, x_A, "
    "z_A and u_A of the front assembly first",
)
def steer_gravity_stiffness() -> float:
    """The entry K0_deltadelta [kg m] of the benchmark bicycle.

    >>> steer_gravity_stiffness() < 0
    True
    """
    return float(canonical_matrices(benchmark())[2][1, 1])


#: The balance speed [m/s] asked for in the wheelbase exercise.
BALANCE_SPEED = 3.0


@answer(
    "ex-balance-wheelbase",
    rtol=1e-5,
    unit="m",
    hint="of K0_phiphi and K2_phidelta only K2_phidelta = (S_T - m_T z_T) cos(lambda)/w "
    "involves w, so the balance speed squared is proportional to w",
)
def wheelbase_for_balance_speed(target: float = BALANCE_SPEED) -> float:
    """The wheelbase [m] at which the benchmark's balance speed sqrt(-g K0_phiphi/K2_phidelta) is ``target``.

    Parameters
    ----------
    target
        The balance speed asked for [m/s]; :data:`BALANCE_SPEED` by default.

    Examples
    --------
    >>> 0.5 < wheelbase_for_balance_speed() < benchmark().w
    True
    """
    p = benchmark()

    def balance_speed(w: float) -> float:
        _, _, K0, K2 = canonical_matrices(p.replace(w=w))
        return float(np.sqrt(-p.g * K0[0, 0] / K2[0, 1]))

    return float(brentq(lambda w: balance_speed(w) - target, 0.7, 1.02, xtol=1e-14))


# -- the matrices, symbolically ----------------------------------------------------------


@answer(
    "ex-mass-entry-by-hand",
    rtol=1e-6,
    unit="kg m^2",
    hint="M_phiphi = I_Txx: add the four moments of inertia about x and, for each body, "
    "its mass times the square of the height of its centre of mass",
)
def roll_inertia() -> float:
    """The entry M_phiphi [kg m^2] of the benchmark bicycle.

    >>> roll_inertia() > sum(benchmark().principal_moments("B"))
    True
    """
    return float(canonical_matrices(benchmark())[0][0, 0])


@answer(
    "ex-k2-dependence",
    rtol=1e-9,
    unit="parameters",
    hint="K2 has two nonzero entries; collect the parameters either of them depends on "
    "(bikelib.symbolic.parameter_dependence)",
)
def k2_parameter_count() -> int:
    """How many of the 26 parameters the matrix K2 depends on.

    >>> 0 < k2_parameter_count() < 26
    True
    """
    table = dependence_table({"K2": symbolic_matrices()["K2"]})  # K2 only: 4 of 16 entries
    return len(set().union(*table.values()))


@answer(
    "ex-front-frame-doubled",
    rtol=1e-6,
    unit="kg m^2",
    hint="replace mH by 2 mH with BenchmarkParameters.replace and recompute M",
)
def heavier_front_frame_mass_matrix() -> np.ndarray:
    """The mass matrix M [kg m^2] of the benchmark with its front frame mass doubled.

    >>> M = heavier_front_frame_mass_matrix()
    >>> M.shape, bool(M[0, 1] == M[1, 0])
    ((2, 2), True)
    """
    p = benchmark()
    return canonical_matrices(p.replace(mH=2 * p.mH))[0]


# -- the errata of the thesis ------------------------------------------------------------


@answer(
    "ex-capsize-from-stiffness",
    rtol=1e-6,
    unit="m/s",
    hint="with u = v^2, det(g K0 + u K2) = g^2 det K0 + g u [K0, K2] + u^2 det K2, "
    "and det K2 = 0: solve the linear equation for u",
)
def capsize_speed_from_stiffness() -> float:
    """The capsize speed [m/s] of the benchmark, where det(g K0 + v^2 K2) = 0.

    >>> from bikelib.exercises import check
    >>> check("ex-capsize-from-stiffness", 5.0)  # doctest: +ELLIPSIS
    Not yet: 5 m/s for ex-capsize-from-stiffness is off by ... Hint: ...
    """
    return float(stable_range_batch(benchmark())[1])


@answer(
    "ex-thesis-front-height",
    rtol=1e-6,
    unit="m",
    hint="evaluate the thesis' z_A = (x_H m_H - r_F m_F)/m_A; z points down",
)
def thesis_front_height() -> float:
    """The height [m] above the ground of the front assembly's centre of mass by the thesis' z_A.

    >>> from bikelib.exercises import check
    >>> check("ex-thesis-front-height", 0.5)  # doctest: +ELLIPSIS
    Not yet: 0.5 m for ex-thesis-front-height is off by ... Hint: ...
    """
    return float(-thesis_quantities(benchmark(), ["zA"])["zA"])


@answer(
    "ex-rest-determinant",
    rtol=1e-6,
    unit="1/s^4",
    hint="det A is the product of the four eigenvalues; at v = 0, "
    "det A = det(g M^-1 K0) = g^2 det K0 / det M",
)
def rest_state_determinant() -> float:
    """The determinant [1/s^4] of the benchmark's state matrix A at rest.

    >>> rest_state_determinant() != 0
    True
    """
    return float(np.linalg.det(state_matrices(benchmark(), 0.0)[0]))
