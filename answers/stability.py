"""Answers of the exercises of the part *Stability* (computed, never typed in).

The chapters: state space, eigenvalues against speed, mode shapes and the
motion after a push, and design. The docstrings do not give the answers
away; the tests (``tests/test_exercises_chapters_1_7.py``) compare each
answer with an independent computation or a published value.

>>> from bikelib.exercises import check
>>> check("ex-trail-capsize", 0.0)  # doctest: +ELLIPSIS
Not yet: 0 m/s for ex-trail-capsize is off by ... Hint: ...
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from bikelib import benchmark, canonical_matrices, characteristic_polynomial, eigenvalues
from bikelib.model import first_order_form
from bikelib.modes import characteristic_speeds, mode_shapes, track_modes
from bikelib.stable_speeds import stable_range_batch, stable_range_sweep

from . import answer

__all__ = [
    "mixed_determinant_m_c1",
    "rest_roots_squared",
    "DAMPER_SPEED",
    "steer_damper_limit",
    "weave_speed_from_hurwitz",
    "weave_capsize_crossing",
    "front_wheel_for_weave_speed",
    "capsize_ratio_at_8",
    "slow_weave_growth_rate",
    "CAPSIZE_DOUBLING",
    "trail_for_slow_capsize",
    "weave_period",
    "trail_capsize_shift",
    "mass_for_weave_speed",
    "widest_range_tilt_deg",
]

# -- state space and the characteristic polynomial ---------------------------------------


@answer(
    "ex-mixed-determinant",
    rtol=1e-6,
    unit="kg^2 m^3",
    hint="[X, Y] = X11 Y22 + X22 Y11 - X12 Y21 - X21 Y12 with X = M and Y = C1",
)
def mixed_determinant_m_c1() -> float:
    """The mixed determinant [M, C1] [kg^2 m^3] of the benchmark, the coefficient a3 / v.

    >>> mixed_determinant_m_c1() > 0
    True
    """
    return float(characteristic_polynomial(benchmark())[3, 1])


@answer(
    "ex-rest-char-poly",
    rtol=1e-6,
    unit="1/s^2",
    hint="at v = 0, det(M s^2 + g K0) = det M s^4 + g [M, K0] s^2 + g^2 det K0: "
    "a quadratic in s^2; give its two roots in increasing order",
)
def rest_roots_squared() -> np.ndarray:
    """The two roots s^2 [1/s^2] of the benchmark's characteristic polynomial at rest, ascending.

    >>> rest_roots_squared().shape
    (2,)
    """
    ev = eigenvalues(benchmark(), 0.0)
    return np.sort(ev.real[ev.real > 0] ** 2)


#: The speed [m/s] of the steer-damper exercise.
DAMPER_SPEED = 4.5


@answer(
    "ex-steer-damper",
    rtol=1e-4,
    unit="N m s/rad",
    hint="add c to the steer-steer entry of C = v C1, build A with "
    "bikelib.model.first_order_form and find where its largest real part crosses zero",
)
def steer_damper_limit(v: float = DAMPER_SPEED) -> float:
    """The steer damping [N m s/rad] above which the benchmark at ``v`` [m/s] is no longer self-stable.

    Parameters
    ----------
    v
        Forward speed [m/s]; :data:`DAMPER_SPEED` by default.

    Examples
    --------
    >>> steer_damper_limit() > 0
    True
    """
    p = benchmark()
    M, C1, K0, K2 = canonical_matrices(p)

    def largest_real_part(c: float) -> float:
        A, _ = first_order_form(M, v * C1 + np.diag([0.0, c]), p.g * K0 + v**2 * K2)
        return float(np.linalg.eigvals(A).real.max())

    return float(brentq(largest_real_part, 0.0, 10.0, xtol=1e-14))


# -- eigenvalues against speed -----------------------------------------------------------


@answer(
    "ex-weave-speed-quadratic",
    rtol=1e-6,
    unit="m/s",
    hint="the last row of hurwitz_polynomials holds c0, c1, c2 of H3/v^2 = c0 + c1 u + c2 u^2; "
    "solve the quadratic for u = v^2 and keep the positive root",
)
def weave_speed_from_hurwitz() -> float:
    """The weave speed [m/s] of the benchmark as the positive root of the Hurwitz row H3 / v^2.

    >>> from bikelib.stable_speeds import hurwitz_polynomials
    >>> h3 = hurwitz_polynomials(benchmark())[4]
    >>> bool(np.polynomial.polynomial.polyval(weave_speed_from_hurwitz() ** 2, h3) < 1e-6 * abs(h3).max())
    True
    """
    return float(stable_range_batch(benchmark())[0])


@answer(
    "ex-weave-capsize-crossing",
    rtol=1e-5,
    unit="m/s",
    hint="between 4 and 5 m/s the weave is a complex pair and the capsize the real eigenvalue "
    "nearest zero: find the speed where their real parts are equal",
)
def weave_capsize_crossing() -> float:
    """The speed [m/s] between 4 and 5 m/s where the weave's real part equals the capsize eigenvalue.

    >>> 4.0 < weave_capsize_crossing() < 5.0
    True
    """
    p = benchmark()

    def gap(v: float) -> float:
        modes = track_modes(p, np.linspace(0.0, v, 201))
        return float(modes.mode("weave")[-1, 0].real - modes.mode("capsize")[-1].real)

    return float(brentq(gap, 4.0, 5.0, xtol=1e-12))


@answer(
    "ex-light-front-wheel",
    rtol=1e-4,
    unit="kg m^2",
    hint="the weave speed rises as the front wheel's spin inertia IFyy falls: "
    "bracket 5 m/s between two values of IFyy and find the root of v_weave(IFyy) - 5",
)
def front_wheel_for_weave_speed(target: float = 5.0) -> float:
    """The front wheel spin inertia I_Fyy [kg m^2] at which the benchmark's weave speed is ``target``.

    Parameters
    ----------
    target
        The weave speed asked for [m/s].

    Examples
    --------
    >>> 0 < front_wheel_for_weave_speed() < benchmark().IFyy
    True
    """
    return parameter_for_weave_speed("IFyy", target, (0.05, benchmark().IFyy), xtol=1e-14)


# -- mode shapes and the motion after a push ---------------------------------------------


@answer(
    "ex-capsize-shape-8",
    rtol=1e-4,
    unit="rad/rad",
    hint="put phi = 1 into the roll row of (M s^2 + v C1 s + g K0 + v^2 K2)(phi, delta) = 0 "
    "with the capsize eigenvalue s at 8 m/s and solve for delta",
)
def capsize_ratio_at_8() -> float:
    """The steer per radian of roll [-] of the benchmark's capsize mode at 8 m/s.

    >>> isinstance(capsize_ratio_at_8(), float)
    True
    """
    shapes = mode_shapes(benchmark(), np.linspace(0.0, 8.0, 161))
    return float(shapes.steer_roll_ratio[-1, 2].real)


@answer(
    "ex-slow-weave-growth",
    rtol=1e-4,
    unit="1/s",
    hint="the eigenvalues at 1 m/s are a complex pair and two negative reals; "
    "the motion grows as exp(sigma t) with sigma the real part of the pair",
)
def slow_weave_growth_rate() -> float:
    """The rate sigma [1/s] at which the benchmark's weave grows at 1 m/s.

    >>> slow_weave_growth_rate() > 0
    True
    """
    modes = track_modes(benchmark(), np.linspace(0.0, 1.0, 21))
    return float(modes.mode("weave")[-1, 0].real)


#: The doubling time [s] of the capsize lean at 8 m/s asked for in the trail design exercise.
CAPSIZE_DOUBLING = 10.0


@answer(
    "ex-trail-slow-capsize",
    rtol=1e-4,
    unit="m",
    hint="the capsize lean doubles in ln 2 / s_capsize; track the capsize eigenvalue "
    "at 8 m/s as a function of the trail c and find where it equals ln 2 / 10 s",
)
def trail_for_slow_capsize(doubling: float = CAPSIZE_DOUBLING) -> float:
    """The trail c [m] at which the capsize lean of the benchmark at 8 m/s doubles in ``doubling`` [s].

    Parameters
    ----------
    doubling
        Doubling time of the capsize lean [s]; :data:`CAPSIZE_DOUBLING` by default.

    Examples
    --------
    >>> trail_for_slow_capsize() > benchmark().c
    True
    """
    p = benchmark()
    speeds = np.linspace(0.0, 8.0, 81)

    def rate(c: float) -> float:
        return float(track_modes(p.replace(c=c), speeds).mode("capsize")[-1].real)

    return float(brentq(lambda c: rate(c) - np.log(2) / doubling, 0.08, 0.2, xtol=1e-14))


# -- design ------------------------------------------------------------------------------


@answer(
    "ex-weave-period",
    rtol=1e-3,
    unit="s",
    hint="at the weave speed the weave eigenvalues are +-i omega with omega^2 = a1/a3; "
    "the period is 2 pi / omega",
)
def weave_period() -> float:
    """Period [s] of the weave oscillation of the benchmark bicycle at its weave speed.

    >>> from bikelib.exercises import check
    >>> check("ex-weave-period", 1.0)  # doctest: +ELLIPSIS
    Not yet: 1 s for ex-weave-period is off by ... Hint: ...
    """
    return float(2 * np.pi / characteristic_speeds(benchmark()).omega_weave)


@answer(
    "ex-trail-capsize",
    rtol=1e-3,
    unit="m/s",
    hint="compute the capsize speed for c = 0.10 m and for c = 0.08 m and subtract",
)
def trail_capsize_shift() -> float:
    """How far [m/s] the capsize speed moves when the trail grows from 0.08 m to 0.10 m.

    >>> isinstance(trail_capsize_shift(), float)
    True
    """
    _, vc = stable_range_sweep(benchmark(), "c", [0.08, 0.10])
    return float(vc[1] - vc[0])


@answer(
    "ex-mass-weave-5",
    rtol=1e-3,
    unit="kg",
    hint="the weave speed grows with the frame mass: bracket 5 m/s between two masses "
    "and find the root of v_weave(m_B) - 5",
)
def mass_for_weave_speed(target: float = 5.0) -> float:
    """The frame mass m_B [kg] at which the benchmark's weave speed is ``target`` [m/s].

    Parameters
    ----------
    target
        The weave speed asked for [m/s].

    Examples
    --------
    >>> 30.0 < mass_for_weave_speed() < 300.0
    True
    """
    return parameter_for_weave_speed("mB", target, (30.0, 300.0), xtol=1e-12)


def parameter_for_weave_speed(name: str, target: float, bracket: tuple[float, float], xtol: float) -> float:
    """The value of the benchmark's parameter ``name`` within ``bracket`` whose weave speed is ``target``.

    Parameters
    ----------
    name
        A benchmark parameter (``"mB"``, ``"IFyy"``, ...).
    target
        The weave speed asked for [m/s].
    bracket
        Two values of the parameter between which the weave speed crosses ``target``.
    xtol
        The absolute tolerance of the root (in the parameter's unit).

    Examples
    --------
    >>> from bikelib.stable_speeds import stable_range_sweep
    >>> m = parameter_for_weave_speed("mB", 5.0, (30.0, 300.0), 1e-9)
    >>> round(float(stable_range_sweep(benchmark(), "mB", [m])[0][0]), 6)
    5.0
    """
    p = benchmark()
    return float(brentq(lambda x: stable_range_sweep(p, name, [x])[0][0] - target, *bracket, xtol=xtol))


@answer(
    "ex-widest-tilt",
    rtol=1e-2,
    unit="deg",
    hint="sweep the steer axis tilt, compute v_capsize - v_weave and find its maximum; "
    "it lies near the benchmark's own tilt",
)
def widest_range_tilt_deg() -> float:
    """The steer axis tilt [deg] at which the benchmark's self-stable range is widest.

    >>> from bikelib.exercises import check
    >>> check("ex-widest-tilt", 45.0)  # doctest: +ELLIPSIS
    Not yet: 45 deg for ex-widest-tilt is off by ... Hint: ...
    """

    def minus_width(lam: float) -> float:
        vw, vc = stable_range_sweep(benchmark(), "lam", [lam])
        return float(vw[0] - vc[0])

    best = minimize_scalar(minus_width, bounds=(0.2, 0.6), method="bounded", options={"xatol": 1e-8})
    return float(np.degrees(best.x))
