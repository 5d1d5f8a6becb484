"""Why a bicycle balances: the two-mass-skate bicycle, the limits it needs, and the ingredients.

The two-mass-skate (TMS) bicycle of Kooijman, Meijaard, Papadopoulos, Ruina &
Schwab (2011, Science 332:339) has point masses and skates for wheels:
bikelib must accept that limit (positive semi-definite inertia, zero radius
with zero spin inertia, massless wheels) without a division by zero, and still
refuse what cannot exist, by name.
"""

import math
import warnings

import matplotlib
import numpy as np
import pytest

import bikelib
from bikelib import BenchmarkParameters, benchmark, stable_speed_intervals, stable_speed_range
from bikelib.exercises import check
from bikelib.model import canonical_matrices, intermediate_quantities, spin_per_radius
from bikelib.parameters import two_mass_skate
from bikelib.stable_speeds import hurwitz_polynomials, stable_range_batch

#: The TMS's weave speed [m/s], computed with the benchmark's equations
#: (Meijaard et al. 2007) from its parameters (found by the exact Routh-Hurwitz
#: roots here, checked against the eigenvalues below).
TMS_WEAVE = 2.8410083233664


@pytest.fixture
def no_float_warnings():
    """Numpy's divide, invalid and overflow warnings are errors inside the test."""
    with np.errstate(all="raise"), warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        yield


# -- the two-mass-skate bicycle -------------------------------------------------------------------


def test_two_mass_skate_has_the_parameters_of_the_paper():
    p = two_mass_skate()
    assert isinstance(p, BenchmarkParameters)
    nonzero = {k: v for k, v in p.to_dict().items() if v != 0.0}
    assert nonzero == {
        "w": 1.0,
        "lam": math.radians(5.0),
        "g": 9.81,
        "xB": 1.2,
        "zB": -0.4,
        "mB": 10.0,
        "xH": 1.02,
        "zH": -0.2,
        "mH": 1.0,
    }
    q = intermediate_quantities(p)
    # no gyroscopic effect (skates do not spin) and no caster effect (no trail)
    assert q["SR"] == q["SF"] == q["ST"] == 0.0 and p.c == 0.0 and q["mu"] == 0.0
    # ... its static moment is all the front mass ahead of the steer axis
    assert q["uA"] > 0 and q["SA"] == pytest.approx(p.mH * q["uA"], rel=1e-15)


def test_two_mass_skate_is_self_stable_above_its_weave_speed(no_float_warnings):
    """The paper's central claim: self-stable without gyroscopic or caster effects.

    With the benchmark's equations the TMS is self-stable at every speed above
    2.841 m/s (the capsize mode never becomes unstable). The brief of this
    chapter quoted "about 2.7 m/s" for the paper, a figure not checked against
    its text: 2.841 is 5 % above it.
    """
    p = two_mass_skate()
    rng = stable_speed_range(p)
    assert rng.v_weave == pytest.approx(TMS_WEAVE, abs=1e-12)
    assert rng.v_capsize == math.inf
    assert stable_speed_intervals(p) == [rng]
    ev = bikelib.eigenvalues(
        p, [0.5 * TMS_WEAVE, 0.99 * TMS_WEAVE, 1.01 * TMS_WEAVE, 5.0, 10.0, 100.0, 999.0]
    )
    assert np.all(ev[:2].real.max(axis=-1) > 0)
    assert np.all(ev[2:].real.max(axis=-1) < 0)


def test_every_function_takes_the_two_mass_skate_without_dividing_by_zero(no_float_warnings):
    from bikelib import controllability, geometry, modes, plotting, simulation  # noqa: F401

    p = two_mass_skate()
    M, C1, K0, K2 = canonical_matrices(p)
    assert all(np.all(np.isfinite(m)) for m in (M, C1, K0, K2))
    assert np.linalg.det(M) > 0
    assert np.all(np.isfinite(hurwitz_polynomials(p)))
    speeds = np.linspace(0.0, 10.0, 201)
    tracked = modes.track_modes(p, speeds)
    assert np.all(np.isfinite(tracked.eigenvalues))
    cs = modes.characteristic_speeds(p)
    assert cs.v_weave == pytest.approx(TMS_WEAVE, abs=1e-12) and cs.omega_weave > 0
    shapes = modes.mode_shapes(p, np.linspace(0.5, 10.0, 40))
    assert np.all(np.isfinite(shapes.vectors))
    x = modes.free_response(p, 5.0, [0.02, 0.0, 0.0, 0.0], np.linspace(0.0, 10.0, 101))
    assert np.all(np.isfinite(x)) and np.abs(x[-1]).max() < 1e-3 * 0.02
    geo = geometry.bicycle_geometry(p)
    assert all(np.all(np.isfinite(v)) for v in geo.values())
    vw, vc = stable_range_batch(p.vary(xH=[1.0, 1.02, 1.1]))
    assert np.all(np.isfinite(vw)) and np.all(vc == np.inf)


def test_the_bicycle_drawing_takes_the_two_mass_skate():
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from bikelib.plotting import draw_bicycle, style

    with style(), np.errstate(all="raise"):
        fig, ax = plt.subplots()
        draw_bicycle(two_mass_skate(), ax=ax)
        fig.canvas.draw()
    plt.close(fig)


def test_the_nonlinear_model_refuses_skates_by_name():
    from bikelib import nonlinear

    with pytest.raises(ValueError, match=r"rR = 0.0 \[m\]: the nonlinear Whipple bicycle rolls on wheels"):
        nonlinear.pitch_angle(two_mass_skate())
    with pytest.raises(ValueError, match=r"rF = 0.0 \[m\].*: the nonlinear Whipple bicycle rolls"):
        nonlinear.initial_state(benchmark().replace(rF=0.0, IFyy=0.0), 5.0)


def test_a_front_mass_on_the_steer_axis_without_inertia_is_refused():
    """Point masses only, no trail, the front mass on the steer axis: nothing resists steering."""
    bike = two_mass_skate().replace(lam=0.0, xH=1.0)  # the axis is vertical through the front contact
    assert intermediate_quantities(bike)["uA"] == 0.0
    with pytest.raises(ValueError, match=r"mass matrix M is singular"):
        canonical_matrices(bike)
    with pytest.raises(ValueError, match=r"mass matrix M is singular"):
        stable_speed_range(bike)


# -- the limits that the TMS needs, and what stays refused ----------------------------------------


def test_spin_per_radius_of_a_skate_is_zero():
    assert spin_per_radius(0.0, 0.0) == 0.0
    assert spin_per_radius(0.12, 0.3) == 0.12 / 0.3
    out = spin_per_radius(np.array([0.0, 0.28]), np.array([0.0, 0.35]))
    assert out.tolist() == [0.0, 0.28 / 0.35]
    assert math.isnan(spin_per_radius(0.1, 0.0))  # no bicycle has it: never a silent number
    import sympy as sm

    r, i = sm.symbols("r I", positive=True)
    assert spin_per_radius(i, r) == i / r


@pytest.mark.parametrize(
    "changes",
    [
        {"IRyy": 0.0, "IFyy": 0.0},  # wheels without spin inertia: no gyroscopic effect
        {"rR": 0.0, "IRyy": 0.0},  # a skate with a wheel's mass and diametral inertia
        {"mF": 0.0, "IFxx": 0.0, "IFyy": 0.0},  # a massless front wheel of radius rF
        {"IBxx": 0.0, "IByy": 0.0, "IBzz": 0.0, "IBxz": 0.0},  # a point mass
        {"IHxx": 0.0, "IHyy": 0.06, "IHzz": 0.06, "IHxz": 0.0},  # a rod along x
        {"IBxx": 1.0, "IBzz": 4.0, "IBxz": 2.0, "IByy": 5.0},  # a rod in the xz plane (det = 0)
    ],
    ids=["no-spin", "skate", "massless-wheel", "point-mass", "rod", "tilted-rod"],
)
def test_limits_of_real_bodies_are_accepted(changes, no_float_warnings):
    p = benchmark().replace(**changes)
    M, C1, K0, K2 = canonical_matrices(p)
    assert all(np.all(np.isfinite(m)) for m in (M, C1, K0, K2))
    assert isinstance(stable_speed_intervals(p), list)


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"rR": -0.3}, r"rR = -0.3 \[m\]: rear wheel radius must be positive or zero \(zero: a skate"),
        ({"mF": -3.0}, r"mF = -3.0 \[kg\]: front wheel mass must be positive or zero"),
        (
            {"rF": 0.0},
            r"rF = 0.0 \[m\]: a front wheel of zero radius is a skate, which does not spin, so its spin "
            r"inertia IFyy must be zero too, not 0.28 \[kg m\^2\]",
        ),
        (
            {"mR": 0.0, "IRyy": 0.0},
            r"mR = 0.0 \[kg\]: a rear wheel without mass has no inertia, so IRxx and IRyy must be zero "
            r"too, not 0.0603 and 0.0 \[kg m\^2\]",
        ),
        ({"IHzz": -0.007}, r"IHzz = -0.007 \[kg m\^2\]: the inertia tensor of the front frame .* must be "),
        (
            {"IBxx": 0.0},
            r"IBxx = 0.0 \[kg m\^2\]: the inertia tensor of the rear frame and rider must be positive "
            r"semi-definite: a zero moment IBxx needs a zero product of inertia, but IBxz = 2.4",
        ),
        ({"IBxz": 5.1}, r"IBxz = 5.1 \[kg m\^2\]: .*needs IBxz\^2 <= IBxx\*IBzz = 25.76"),
        (
            {"IBxx": 0.0, "IBzz": 0.0, "IBxz": 0.0},  # a "point" with a moment about y only
            r"rear frame and rider \(B\): principal moments of inertia \(0, 0, 11\) kg m\^2 break the "
            r"triangle inequality: the largest is not zero, but the other two are",
        ),
        (
            {"IRxx": 0.01},
            r"rear wheel \(R\): principal moments .* by 500 %. .*accept it knowingly with triangle_tolerance = 5",
        ),
        ({"mB": 0.0}, r"mB = 0.0 \[kg\]: rear frame \(with rider\) mass must be positive"),
        ({"mH": 0.0}, r"mH = 0.0 \[kg\]: front frame .* mass must be positive"),
    ],
)
def test_what_cannot_exist_is_still_refused_by_name(changes, message):
    with pytest.raises(ValueError, match=message):
        benchmark().replace(**changes)


def test_batches_name_the_first_bicycle_that_breaks_a_limit():
    with pytest.raises(ValueError, match=r"rR\[1\] = 0.0 \[m\]: a rear wheel of zero radius is a skate"):
        benchmark().vary(rR=[0.3, 0.0])
    with pytest.raises(ValueError, match=r"mF\[2\] = 0.0 \[kg\]: a front wheel without mass"):
        benchmark().vary(mF=[3.0, 1.0, 0.0])
    batch = two_mass_skate().vary(xH=[1.0, 1.1], mF=[0.0, 0.0])
    assert batch.shape == (2,)


# -- the ingredients, taken away one at a time ------------------------------------------------------


def test_taking_the_ingredients_away_from_the_benchmark():
    p = benchmark()
    assert stable_speed_intervals(p.replace(IRyy=0.0, IFyy=0.0)) == []  # no gyroscopic effect
    assert stable_speed_intervals(p.replace(c=-0.02)) == []  # negative trail
    assert stable_speed_intervals(p.replace(lam=0.0)) == []  # vertical steer axis
    no_trail = stable_speed_range(p.replace(c=0.0))
    assert no_trail.v_weave == pytest.approx(2.933073, abs=1e-6)
    assert no_trail.v_capsize == pytest.approx(3.128986, abs=1e-6)
    rear = stable_speed_range(p.replace(IRyy=0.0))  # the rear wheel's spin hardly matters
    assert rear.v_weave == pytest.approx(4.277411, abs=1e-6) and rear.v_capsize == pytest.approx(
        5.846995, abs=1e-6
    )
    front = stable_speed_intervals(p.replace(IFyy=0.0))  # the front wheel's does
    assert len(front) == 1 and front[0].v_weave == pytest.approx(16.260968, abs=1e-6)
    assert front[0].v_capsize == math.inf
    # without gyroscopic effect and without trail the benchmark is never self-stable ...
    assert stable_speed_intervals(p.replace(IRyy=0.0, IFyy=0.0, c=0.0)) == []
    # ... while the TMS, which has neither, is: its front mass is ahead of the steer axis
    t = two_mass_skate()
    assert stable_speed_intervals(t.replace(c=-0.02)) == []
    assert stable_speed_intervals(t.replace(lam=0.0)) == []
    assert stable_speed_intervals(t.replace(xH=0.97)) == []  # behind the steer axis (at 0.9825 m)


def test_a_lean_steers_the_front_into_the_fall_at_rest():
    """At rest, an initial lean accelerates the steer to the same side, for both bicycles."""
    for p in (benchmark(), two_mass_skate()):
        M, _, K0, _ = canonical_matrices(p)
        acc = -np.linalg.solve(M, p.g * K0 @ [1.0, 0.0])
        assert acc[1] > 0 and acc[0] > 0  # falls to the right, steers to the right
        assert -K0[1, 0] == pytest.approx(intermediate_quantities(p)["SA"], rel=1e-15)


def test_the_exercises_of_the_chapter():
    t = two_mass_skate()
    torque = t.g * t.mH * ((t.xH - t.w - t.c) * math.cos(t.lam) - t.zH * math.sin(t.lam)) * math.radians(5)
    assert check("ex-tms-steer-torque", torque)
    assert check("ex-front-spin", stable_speed_intervals(benchmark().replace(IFyy=0.0))[0].v_weave)
    tn = t.replace(c=-0.02, lam=math.radians(-5.0))
    xH = np.linspace(1.0, 1.25, 501)
    vw, _ = stable_range_batch(tn.vary(xH=xH))
    assert check("ex-tms-negative-trail", np.nanmin(vw))  # a fine sweep is within the tolerance
    assert not check("ex-tms-negative-trail", TMS_WEAVE)
