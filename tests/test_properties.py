"""Property-based tests of bikelib's public API (hypothesis): right, or refused by name.

Every call below gets inputs drawn at random, valid and invalid: bicycles
(the benchmark's parameters scaled body by body, so that every physical rule
holds, up to a thousandfold; and bicycles with one parameter made zero,
negative, out of range, non-finite or not a number at all), speeds (finite,
huge, ``nan``, ``inf``, arrays of several shapes), times, states, torques
and weights. Each call must EITHER return finite results that pass the
invariants of the model (batched = scalar, eigenvalues are roots of the
characteristic polynomial, a stable range's edges have zero largest real
part, ``M`` symmetric positive definite, LQR solves its Riccati equation,
simulations linear in their inputs and conserving energy, ...) OR raise a
ValueError or TypeError whose message names the argument. Any other
exception, a ``nan``, or an example slower than the deadline fails.

The settings are the profile ``bikelib-properties`` registered here:
derandomised (the same examples on every run, so CI is reproducible), no
example database written, 5 s deadline per example. For a longer random
search set ``BIKELIB_PROPERTIES=explore`` (random seeds, five times the
examples). The number of inputs tried is written at the end of the run.
"""

import collections
import contextlib
import io
import math
import os
import re
from datetime import timedelta

import control
import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import answers as _key
import bikelib
from bikelib import controllability, design, exercises, modes, stable_speeds
from bikelib import nonlinear as nl
from bikelib import simulation as bs
from bikelib.parameters import PARAMETER_NAMES, BenchmarkParameters, ParameterBatch
from bikelib.validation import MAX_SPEED

#: about 80 s: run by make test, not by the quick make check
pytestmark = pytest.mark.slow

settings.register_profile(
    "bikelib-properties",
    deadline=timedelta(seconds=5),  # catches hangs; CI machines run about twice as slow as a laptop
    database=None,  # write nothing into the repository
    derandomize=True,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "bikelib-properties-explore", settings.get_profile("bikelib-properties"), derandomize=False
)
EXPLORE = os.environ.get("BIKELIB_PROPERTIES") == "explore"
PROFILE = settings.get_profile("bikelib-properties-explore" if EXPLORE else "bikelib-properties")


#: Examples per unit of :func:`examples`: the whole file runs in about a minute on two cores.
SCALE = 15 if EXPLORE else 3


def examples(n: int) -> settings:
    """The profile with ``SCALE * n`` examples."""
    return settings(PROFILE, max_examples=SCALE * n)


#: Inputs tried and refused, per function (written at the end of the module).
TRIED: collections.Counter = collections.Counter()
REFUSED: collections.Counter = collections.Counter()


@pytest.fixture(scope="module", autouse=True)
def report(request):
    nl.numeric_model()  # derive and lambdify the nonlinear model once, outside the deadlines
    exercises.labels()
    yield
    if TRIED:
        total = sum(TRIED.values())
        detail = ", ".join(f"{k} {v} ({REFUSED[k]} refused)" for k, v in sorted(TRIED.items()))
        capture = request.config.pluginmanager.get_plugin("capturemanager")
        with capture.global_and_fixture_disabled() if capture else contextlib.nullcontext():
            print(f"\ntest_properties: {total} inputs tried ({detail})")


class Refusal(str):
    """The message of a ValueError or TypeError that refused a call."""


def names_in(message: str, name: str) -> bool:
    """Whether ``message`` names the argument ``name`` (``name =``, ``name has``, ``name[i] =``, ...).

    A ``name`` with a space is a phrase, looked for as it is.
    """
    if " " in name:
        return name in message
    pattern = rf"(?<![\w']){re.escape(name)}(\([^)]*\))?(\[[^\]]*\])*\s*(=|has\b|:|,)"
    return re.search(pattern, message) is not None


def outcome(test: str, call, *names: str):
    """``call()``, or a :class:`Refusal` if it raised a ValueError/TypeError naming one of ``names``.

    Any other exception propagates (the test fails); a refusal whose message
    names none of the arguments (:func:`names_in`) fails too.
    """
    TRIED[test] += 1
    try:
        return call()
    except (ValueError, TypeError) as error:
        message = str(error)
        assert any(names_in(message, name) for name in names), (
            f"{type(error).__name__} does not name any of {names}: {message}"
        )
        REFUSED[test] += 1
        return Refusal(message)


def finite(*arrays) -> bool:
    return all(np.all(np.isfinite(np.asarray(a))) for a in arrays)


# -- strategies -----------------------------------------------------------------------------------

BASE = bikelib.benchmark().to_dict()
INERTIA = {body: [n for n in PARAMETER_NAMES if n.startswith(f"I{body}")] for body in "RBHF"}
SINGLE = ["w", "c", "g", "rR", "rF", "xB", "zB", "xH", "zH", "mR", "mB", "mH", "mF"]


def factors(wide: bool):
    """A positive scale factor: in [0.5, 2], or log-uniform in [1e-3, 1e3] when ``wide``."""
    if wide:
        return st.floats(-3.0, 3.0).map(lambda e: 10.0**e)
    return st.floats(0.5, 2.0)


@st.composite
def bicycles(draw, wide: bool | None = None) -> BenchmarkParameters:
    """A physical bicycle: the benchmark with each length, mass and body's inertia scaled.

    A body's inertia tensor is scaled as a whole, which keeps it positive
    definite and within the triangle inequality; positive factors keep the
    frames above the ground. The steer axis tilt is drawn in (-1.5, 1.5) rad,
    the trail may be negative. ``wide`` scales by up to a thousandfold.
    """
    if wide is None:
        wide = draw(st.booleans())
    d = dict(BASE)
    for name in SINGLE:
        d[name] = BASE[name] * draw(factors(wide))
    for names in INERTIA.values():
        k = draw(factors(wide))
        for name in names:
            d[name] = BASE[name] * k
    d["lam"] = draw(st.one_of(st.just(BASE["lam"]), st.floats(-1.5, 1.5)))
    if draw(st.booleans()):
        d["c"] = -d["c"] if draw(st.booleans()) else 0.0
    return BenchmarkParameters.from_dict(d)  # must not raise: every rule holds by construction


MODERATE = bicycles(wide=False)
BAD_NUMBERS = st.sampled_from([0.0, -1.0, -1e-300, math.nan, math.inf, -math.inf])
#: Not numbers; no string here spells an argument's name (a message that repeats the value
#: would seem to name the argument).
NOT_NUMBERS = st.sampled_from(["1.0", None, True, 1j, [1.0], {"key": 1.0}, b"1", [[1.0], [1.0, 2.0]]])


def mostly(valid, *invalid):
    """``valid`` four times in five, else one of ``invalid`` (so that most examples reach the maths)."""
    bad = st.one_of(*invalid)
    return st.integers(0, 4).flatmap(lambda k: valid if k < 4 else bad)


@st.composite
def broken(draw):
    """The benchmark's dict with one parameter broken: ``(dict, name)``."""
    d = dict(BASE)
    name = draw(st.sampled_from(PARAMETER_NAMES))
    choice = draw(st.integers(0, 3))
    if choice == 0:
        value = draw(st.sampled_from([math.nan, math.inf, -math.inf]))
    elif choice == 1:
        value = draw(NOT_NUMBERS)
    elif choice == 2 and name in ("mR", "mB", "mH", "mF", "w", "g", "rR", "rF"):
        value = draw(st.sampled_from([0.0, -BASE[name], -1e-300]))
    elif name == "lam":
        value = draw(st.sampled_from([math.pi / 2, -math.pi / 2, 2.0, -3.0]))
    elif name in ("zB", "zH"):
        value = draw(st.sampled_from([0.0, 0.5]))
    elif name in ("IRxx", "IFxx"):
        value = draw(st.sampled_from([0.0, -1.0, 1e-6]))  # 1e-6: the triangle inequality broken
    elif name in ("IRyy", "IFyy"):
        value = draw(st.sampled_from([-1.0, 1e6]))  # (0 is physical: a wheel without spin inertia)
    elif name in ("IBxx", "IBzz", "IHxx", "IHzz", "IByy", "IHyy"):
        value = draw(st.sampled_from([0.0, -1.0, 1e6]))  # 1e6: the triangle inequality broken
    elif name in ("IBxz", "IHxz"):
        value = 100.0  # the tensor is no longer positive definite
    else:
        value = draw(st.sampled_from([math.nan, "x"]))
    d[name] = value
    return d, name


GOOD_SPEEDS = st.floats(-MAX_SPEED, MAX_SPEED, allow_nan=False)
BAD_SPEEDS = st.one_of(
    st.sampled_from([math.nan, math.inf, -math.inf, 1.0001 * MAX_SPEED, -1e300, "5", None, [[1.0, 2.0]]]),
    st.floats(MAX_SPEED * 1.000001, 1e308),
)


def speed_arrays(elements=GOOD_SPEEDS):
    """A scalar, or a 1-D array of 0 to 6 speeds."""
    return st.one_of(elements, st.lists(elements, max_size=6).map(np.array))


ANY_SPEEDS = st.one_of(
    speed_arrays(),
    speed_arrays(st.one_of(GOOD_SPEEDS, st.sampled_from([math.nan, math.inf, 2e3]))),
    BAD_SPEEDS,
    st.lists(GOOD_SPEEDS, min_size=1, max_size=3).map(lambda v: np.array(v)[:, None]),  # 2-D
)


def is_good_speed(v) -> bool:
    try:
        arr = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        return False
    return (
        isinstance(v, (float, int, np.ndarray))
        and not isinstance(v, bool)
        and arr.ndim <= 1
        and bool(np.all(np.isfinite(arr)))
        and bool(np.all(np.abs(arr) <= MAX_SPEED))
    )


SPEED_NAMES = ("v", "speeds")


# -- parameters -----------------------------------------------------------------------------------


@examples(150)
@given(bicycles())
def test_valid_bicycles_round_trip(p):
    TRIED["BenchmarkParameters"] += 1
    d = p.to_dict()
    assert BenchmarkParameters.from_dict(d) == p
    assert p.replace(mB=p.mB) == p
    batch = p.vary(mB=[p.mB, 2 * p.mB])
    assert isinstance(batch, ParameterBatch) and batch.shape == (2,)
    assert batch.mB.tolist() == [p.mB, 2 * p.mB] and np.all(batch.w == p.w)


@examples(250)
@given(broken())
def test_broken_bicycles_are_refused_by_name(case):
    d, name = case
    # the triangle inequality is a rule of a body's whole tensor: its message names the body
    names = (name, f"({name[1]})") if name.startswith("I") else (name,)
    assert isinstance(outcome("from_dict", lambda: BenchmarkParameters.from_dict(d), *names), Refusal)
    assert isinstance(
        outcome("replace", lambda: bikelib.benchmark().replace(**{name: d[name]}), *names), Refusal
    )
    value = d[name]
    assert isinstance(
        outcome("vary", lambda: bikelib.benchmark().vary(**{name: [BASE[name], value]}), *names), Refusal
    )


def test_vary_names_a_ragged_parameter():
    assert isinstance(outcome("vary", lambda: bikelib.benchmark().vary(lam=[0.3, [1.0]]), "lam"), Refusal)


def test_vary_refuses_a_bool_in_a_list():
    assert isinstance(outcome("vary", lambda: bikelib.benchmark().vary(w=[1.02, True]), "w"), Refusal)


@examples(40)
@given(
    st.one_of(st.dictionaries(st.text(max_size=5), st.floats()), NOT_NUMBERS, st.just(BASE | {"extra": 1.0}))
)
def test_from_dict_refuses_what_is_not_a_bicycle(values):
    result = outcome(
        "from_dict",
        lambda: BenchmarkParameters.from_dict(values),
        "values",
        "unknown parameter",
        "missing parameter",
    )
    assert isinstance(result, Refusal)


# -- the linear model -----------------------------------------------------------------------------


@examples(150)
@given(bicycles())
def test_canonical_matrices_are_physical_and_batch_like_scalars(p):
    M, C1, K0, K2 = outcome("canonical_matrices", lambda: bikelib.canonical_matrices(p), "p")
    assert finite(M, C1, K0, K2)
    np.testing.assert_allclose(M, M.T, rtol=1e-12, atol=0)
    np.linalg.cholesky(M)  # positive definite
    masses = [p.mB, 1.7 * p.mB]
    batch = bikelib.canonical_matrices(p.vary(mB=masses))
    for k, mB in enumerate(masses):
        for one, many in zip(bikelib.canonical_matrices(p.replace(mB=mB)), batch):
            np.testing.assert_allclose(many[k], one, rtol=1e-13, atol=1e-300)


@examples(200)
@given(bicycles(), ANY_SPEEDS)
def test_state_matrices_and_eigenvalues(p, v):
    result = outcome("state_matrices", lambda: bikelib.state_matrices(p, v), *SPEED_NAMES)
    ev = outcome("eigenvalues", lambda: bikelib.eigenvalues(p, v), *SPEED_NAMES)
    assert isinstance(result, Refusal) == isinstance(ev, Refusal) == (not is_good_speed(v))
    if isinstance(result, Refusal):
        return
    A, B = result
    speeds = np.asarray(v, dtype=float)
    assert A.shape == speeds.shape + (4, 4) and ev.shape == speeds.shape + (4,)
    assert finite(A, B, ev)
    M, C1, K0, K2 = bikelib.canonical_matrices(p)
    np.testing.assert_array_equal(A[..., :2, 2:], np.broadcast_to(np.eye(2), A[..., :2, 2:].shape))
    np.testing.assert_allclose(
        B[..., 2:, :], np.broadcast_to(np.linalg.inv(M), B[..., 2:, :].shape), rtol=1e-12, atol=0
    )
    # eigenvalues are the roots of the characteristic polynomial det(M s^2 + v C1 s + g K0 + v^2 K2)
    a = bikelib.characteristic_polynomial(p)
    k, j = np.arange(5)[:, None], np.arange(5)[None, :]
    # (to the accuracy of an eigenvalue solver: sigma_min(A - s I) is rounding of ||A||; the polynomial,
    # whose terms cancel over ten orders of magnitude for a wheel of 0.35 mm, is held to less)
    As = A.reshape(-1, 4, 4)
    for s, speed, Ak in zip(ev.reshape(-1), np.repeat(speeds.reshape(-1), 4), np.repeat(As, 4, axis=0)):
        terms = a * s**k * speed**j
        assert abs(terms.sum()) <= 1e-5 * np.abs(terms).sum() + 1e-300
        sigma = np.linalg.svd(Ak - s * np.eye(4), compute_uv=False)[-1]
        assert sigma <= 1e-10 * (np.linalg.norm(Ak, 2) + abs(s))
    if speeds.ndim == 1:  # batched = one speed at a time
        for i, speed in enumerate(speeds):
            np.testing.assert_array_equal(bikelib.state_matrices(p, speed)[0], A[i])


@examples(120)
@given(bicycles(), st.floats(-50.0, 50.0), st.floats(-50.0, 50.0), st.floats(-20.0, 20.0))
def test_characteristic_polynomial_is_the_determinant(p, re, im, v):
    a = outcome("characteristic_polynomial", lambda: bikelib.characteristic_polynomial(p), "p")
    assert finite(a) and a.shape == (5, 5)
    M, C1, K0, K2 = bikelib.canonical_matrices(p)
    s = complex(re, im)
    det = np.linalg.det(M * s**2 + v * C1 * s + p.g * K0 + v**2 * K2)
    k, j = np.arange(5)[:, None], np.arange(5)[None, :]
    terms = a * s**k * v**j
    assert abs(terms.sum() - det) <= 1e-9 * (np.abs(terms).sum() + abs(det)) + 1e-300


def largest_real_part(p, v) -> float:
    ev = bikelib.eigenvalues(p, v)
    return float(np.max(ev.real)), float(np.max(np.abs(ev)))


@examples(150)
@given(bicycles())
def test_stable_speed_range_edges(p):
    rng = outcome("stable_speed_range", lambda: bikelib.stable_speed_range(p), "p")
    intervals = outcome("stable_speed_intervals", lambda: bikelib.stable_speed_intervals(p), "p")
    assert (rng is None) == (intervals == [])
    if rng is not None:
        assert tuple(rng) == tuple(intervals[0])
    for lo, hi in intervals:
        assert 0 <= lo < hi and not math.isnan(hi)
        for edge in (lo, hi):
            if math.isfinite(edge) and 0 < edge <= MAX_SPEED:
                re, scale = largest_real_part(p, edge)
                assert abs(re) <= 1e-6 * (1.0 + scale), f"edge {edge}: largest real part {re}"
        top = hi if math.isfinite(hi) else 2 * lo + 1.0
        mid = 0.5 * (lo + top)
        if mid <= MAX_SPEED:
            assert largest_real_part(p, mid)[0] < 0  # stable inside
    # stable exactly inside the intervals, on a grid of speeds up to MAX_SPEED
    grid = np.concatenate([np.linspace(0.0, 20.0, 201)[1:], np.geomspace(20.0, MAX_SPEED, 100)])
    ev = bikelib.eigenvalues(p, grid)
    re, scale = ev.real.max(axis=-1), 1 + np.abs(ev).max(axis=-1)
    inside = np.zeros(grid.shape, bool)
    near = np.zeros(grid.shape, bool)
    for lo, hi in intervals:
        inside |= (grid > lo) & (grid < hi)
        near |= np.isclose(grid, lo, rtol=1e-6) | np.isclose(grid, hi, rtol=1e-6)
    clear = ~near & (np.abs(re) > 1e-9 * scale)  # not on an edge, nor marginal
    wrong = clear & ((re < 0) != inside)
    assert not np.any(wrong), f"stability at {grid[wrong][:5]} m/s disagrees with the intervals {intervals}"


#: Physical by every rule of check_physical, but so heavy that the model's numbers overflow.
HUGE = bikelib.benchmark().replace(mB=1e300)


@pytest.mark.parametrize(
    "function",
    [
        bikelib.canonical_matrices,  # finite, but det M is lost to round-off: the eigenvalues were +-9e8
        bikelib.characteristic_polynomial,
        bikelib.stable_speed_intervals,
        modes.characteristic_speeds,
    ],
)
def test_overflowing_bicycles_are_refused(function):
    result = outcome("overflow", lambda: function(HUGE), "p")
    assert isinstance(result, Refusal)


@examples(60)
@given(st.lists(bicycles(), min_size=1, max_size=4), st.floats(0.5, 2.0))
def test_stable_range_batch_is_scalar_ranges(bikes, factor):
    d = {n: np.array([getattr(b, n) for b in bikes]) for n in PARAMETER_NAMES}
    batch = ParameterBatch(d)
    vw, vc = outcome("stable_range_batch", lambda: stable_speeds.stable_range_batch(batch), "pb")
    assert vw.shape == vc.shape == (len(bikes),)
    for k, b in enumerate(bikes):
        rng = bikelib.stable_speed_range(b)
        if rng is None:
            assert np.isnan(vw[k]) and np.isnan(vc[k])
        else:
            np.testing.assert_allclose([vw[k], vc[k]], tuple(rng), rtol=1e-12)
    p = bikes[0]
    values = p.mB * np.array([1.0, factor])
    sw, sc = stable_speeds.stable_range_sweep(p, "mB", values)
    bw, bc = stable_speeds.stable_range_batch(p.vary(mB=values))
    np.testing.assert_array_equal(sw, bw)
    np.testing.assert_array_equal(sc, bc)


@examples(40)
@given(
    st.one_of(st.text(max_size=4), st.sampled_from(["mB", "c", "lam"])),
    st.one_of(st.lists(st.floats(), max_size=3), BAD_NUMBERS, NOT_NUMBERS),
)
def test_stable_range_sweep_refuses_by_name(name, values):
    result = outcome(
        "stable_range_sweep",
        lambda: stable_speeds.stable_range_sweep(bikelib.benchmark(), name, values),
        "name",
        "values",
        "unknown parameter",
        name or "values",
    )
    if not isinstance(result, Refusal):
        assert name in PARAMETER_NAMES
        vw, vc = result
        assert not np.any(np.isnan(vc) & ~np.isnan(vw))


@pytest.mark.parametrize("values", [1j, {"mB": 1.0}, [[1.0], [1.0, 2.0]]])
def test_stable_range_sweep_names_values_that_are_not_numbers(values):
    result = outcome(
        "stable_range_sweep",
        lambda: stable_speeds.stable_range_sweep(bikelib.benchmark(), "mB", values),
        "values",
    )
    assert isinstance(result, Refusal)


@pytest.mark.parametrize("function", [bikelib.eigenvalues, modes.track_modes])
def test_speeds_are_named_speeds(function):
    result = outcome("speeds", lambda: function(bikelib.benchmark(), [[1.0, 2.0]]), "speeds")
    assert isinstance(result, Refusal)


# -- modes ----------------------------------------------------------------------------------------


@examples(100)
@given(bicycles(), st.lists(st.floats(-30.0, 30.0), min_size=2, max_size=40, unique=True))
def test_track_modes_follow_the_eigenvalues(p, speeds):
    speeds = np.sort(speeds)
    assume(np.all(np.diff(speeds) > 1e-9))
    tm = outcome("track_modes", lambda: modes.track_modes(p, speeds), *SPEED_NAMES)
    assert finite(tm.eigenvalues) and tm.eigenvalues.shape == (len(speeds), 4)
    ev = bikelib.eigenvalues(p, speeds)
    for row, ref in zip(tm.eigenvalues, ev):  # the same four eigenvalues at each speed
        np.testing.assert_allclose(np.sort_complex(row), np.sort_complex(ref), rtol=1e-12, atol=1e-12)


@examples(40)
@given(st.one_of(ANY_SPEEDS, st.lists(GOOD_SPEEDS, min_size=2, max_size=4).map(np.array)))
def test_track_modes_refuse_bad_speeds(speeds):
    result = outcome("track_modes", lambda: modes.track_modes(bikelib.benchmark(), speeds), *SPEED_NAMES)
    if not isinstance(result, Refusal):
        assert np.ndim(speeds) == 1 and np.all(np.diff(speeds) > 0) and finite(result.eigenvalues)


@examples(100)
@given(bicycles())
def test_characteristic_speeds(p):
    cs = outcome("characteristic_speeds", lambda: modes.characteristic_speeds(p), "p")
    assert not isinstance(cs, Refusal), f"a physical bicycle refused: {cs}"
    assert all(isinstance(x, float) for x in cs)
    assert not any(math.isinf(x) for x in (cs.v_d, cs.s_d, cs.v_weave, cs.omega_weave))
    assert math.isnan(cs.v_d) or 0 < cs.v_d <= MAX_SPEED  # within the model's speeds
    rng = bikelib.stable_speed_range(p)
    if rng is None:
        assert math.isnan(cs.v_weave) and math.isnan(cs.v_capsize)
    else:
        assert (cs.v_weave, cs.v_capsize) == tuple(rng)
    if cs.v_weave <= MAX_SPEED:
        ev = bikelib.eigenvalues(p, cs.v_weave)
        scale = 1 + np.max(np.abs(ev))
        if math.isfinite(cs.omega_weave):  # the weave pair crosses the axis there: +-i omega are eigenvalues
            assert np.min(np.abs(ev - 1j * cs.omega_weave)) <= 1e-6 * scale
        else:  # no pair on the axis: the stable range begins where a real root crosses zero
            assert np.min(np.abs(ev)) <= 1e-6 * scale, f"omega_weave is nan, but no root is 0: {ev}"


#: A bicycle whose stable range starts where a real eigenvalue crosses zero, not the weave pair.
REAL_EDGE = bikelib.benchmark().replace(xB=9.486832980505138)


def test_characteristic_speeds_of_a_long_bicycle():
    cs = modes.characteristic_speeds(bikelib.benchmark().replace(w=10.2, zH=-0.07, mH=400.0))
    assert all(math.isnan(x) or x <= MAX_SPEED for x in (cs.v_d, cs.v_weave))


def test_omega_weave_is_an_eigenvalue_or_nan():
    cs = modes.characteristic_speeds(REAL_EDGE)
    ev = bikelib.eigenvalues(REAL_EDGE, cs.v_weave)
    assert math.isnan(cs.omega_weave) or np.min(np.abs(ev - 1j * cs.omega_weave)) < 1e-6 * np.abs(ev).max()
    if math.isfinite(cs.v_d):
        assert cs.v_d > 0 and math.isfinite(cs.s_d)


@examples(120)
@given(
    bicycles(),
    mostly(GOOD_SPEEDS, BAD_SPEEDS),
    mostly(
        st.lists(st.floats(-10.0, 10.0), min_size=4, max_size=4),
        st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=3, max_size=5),
        NOT_NUMBERS,
    ),
    mostly(
        st.lists(st.floats(-20.0, 20.0), min_size=1, max_size=5),
        st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=3),
        NOT_NUMBERS,
    ),
)
def test_free_response(p, v, x0, t):
    x = outcome("free_response", lambda: modes.free_response(p, v, x0, t), "v", "x0", "t")
    if isinstance(x, Refusal):  # bad arguments, or e^(A t) overflows (an unstable mode over a long time)
        return
    assert x.shape == (len(t), 4)
    assert finite(x), f"free_response returned non-finite states for v = {v}, x0 = {x0}, t = {t}"
    x2 = outcome("free_response", lambda: modes.free_response(p, v, 2 * np.asarray(x0), t), "t")
    if isinstance(x2, Refusal):  # only if twice the motion overflows
        with np.errstate(over="ignore"):
            assert not finite(2 * x), x2
        return
    np.testing.assert_allclose(x2, 2 * x, rtol=1e-9, atol=1e-300)  # linear in the initial state
    zero = np.flatnonzero(np.asarray(t) == 0)
    if zero.size:
        np.testing.assert_allclose(x[zero[0]], x0, rtol=1e-12, atol=1e-300)


@pytest.mark.parametrize(
    "v, x0, t",
    [
        ("5", [0, 0, 1, 0], [0, 1]),
        (None, [0, 0, 1, 0], [0, 1]),
        (5.0, "abcd", [0, 1]),
        (5.0, [0, 0, 1, 0], "ab"),
        (5.0, 1j, [0, 1]),
        (5.0, [0, 0, 1, 0], [[1.0], [1.0, 2.0]]),
    ],
)
def test_free_response_names_arguments_that_are_not_numbers(v, x0, t):
    result = outcome(
        "free_response", lambda: modes.free_response(bikelib.benchmark(), v, x0, t), "v", "x0", "t"
    )
    assert isinstance(result, Refusal)


def test_free_response_refuses_an_overflow():
    p = bikelib.benchmark().replace(mB=8500.0, zH=-70.0)  # an eigenvalue of +705 /s at 262 m/s
    x = outcome("free_response", lambda: modes.free_response(p, 262.0, [0.0, 0.0, 0.0, 0.0], [1.0]), "t")
    assert isinstance(x, Refusal) or finite(x)


# -- controllability ------------------------------------------------------------------------------


def sign_changes(f, lo, hi, n=2001):
    v = np.linspace(lo, hi, n)
    d = f(v)
    idx = np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)
    return [(v[i], v[i + 1]) for i in idx]


@examples(80)
@given(
    bicycles(wide=False),
    st.sampled_from(["T_delta", "T_phi", ["T_phi", "T_delta"]]),
    st.tuples(st.floats(-20.0, 20.0), st.floats(-20.0, 20.0)),
)
def test_uncontrollable_speeds_are_the_roots(p, inputs, v_range):
    lo, hi = sorted(v_range)
    assume(hi - lo > 1e-3)
    found = outcome(
        "uncontrollable_speeds",
        lambda: controllability.uncontrollable_speeds(p, inputs, (lo, hi)),
        "v_range",
        "p",
    )
    assert finite(found) and np.all((found >= lo) & (found <= hi)) and np.all(np.diff(found) > 0)
    names = [inputs] if isinstance(inputs, str) else inputs
    if len(names) == 1:  # every sign change of det(controllability matrix) holds a speed found

        def det(v):
            return np.linalg.det(controllability.controllability_matrices(p, v, names[0]))

        for a, b in sign_changes(det, lo, hi):
            assert np.any((found >= a - 1e-9) & (found <= b + 1e-9)), f"root in ({a}, {b}) missing: {found}"
    if found.size:
        _, sigma = controllability.pbh_lost_mode(p, found, names)
        A, _ = bikelib.state_matrices(p, found)
        scale = 1 + np.max(np.abs(np.linalg.eigvals(A)), axis=-1)
        assert np.all(sigma <= 1e-6 * scale), f"speeds {found}: PBH residuals {sigma}"


@examples(60)
@given(
    bicycles(wide=False),
    st.sampled_from(["delta", "phi_dot", "phi", ["delta", "phi_dot"]]),
    st.tuples(st.floats(0.0, 20.0), st.floats(0.0, 20.0)),
)
def test_unobservable_speeds_are_the_roots(p, sensors, v_range):
    lo, hi = sorted(v_range)
    assume(hi - lo > 1e-3)
    found = outcome(
        "unobservable_speeds",
        lambda: controllability.unobservable_speeds(p, sensors, (lo, hi)),
        "v_range",
        "p",
    )
    assert finite(found) and np.all((found >= lo) & (found <= hi))
    names = [sensors] if isinstance(sensors, str) else sensors
    if len(names) == 1:

        def det(v):
            return np.linalg.det(controllability.observability_matrices(p, v, names[0]))

        for a, b in sign_changes(det, lo, hi):
            assert np.any((found >= a - 1e-9) & (found <= b + 1e-9)), f"root in ({a}, {b}) missing: {found}"


@examples(60)
@given(
    st.one_of(
        st.tuples(GOOD_SPEEDS, GOOD_SPEEDS),
        st.tuples(BAD_SPEEDS, GOOD_SPEEDS),
        BAD_SPEEDS,
        st.sampled_from([(1.0,), (0.0, 1.0, 2.0), "ab"]),
    ),
    st.one_of(st.sampled_from(["T_delta", "T_phi", [], ["T_x"], "x"]), NOT_NUMBERS),
)
def test_controllability_refuses_by_name(v_range, inputs):
    result = outcome(
        "uncontrollable_speeds",
        lambda: controllability.uncontrollable_speeds(bikelib.benchmark(), inputs, v_range),
        "v_range",
        "inputs",
    )
    if not isinstance(result, Refusal):
        assert finite(result)


@pytest.mark.parametrize("inputs", [None, True, 1.0])
def test_uncontrollable_speeds_name_inputs_that_are_not_names(inputs):
    result = outcome(
        "uncontrollable_speeds",
        lambda: controllability.uncontrollable_speeds(bikelib.benchmark(), inputs),
        "inputs",
    )
    assert isinstance(result, Refusal)


# -- design ---------------------------------------------------------------------------------------


@examples(120)
@given(
    bicycles(wide=False),
    st.lists(st.floats(0.2, 20.0), min_size=1, max_size=4),
    st.lists(st.floats(1e-3, 1e3), min_size=4, max_size=4),
    st.floats(1e-3, 1e3),
)
def test_lqr_solves_the_riccati_equation(p, speeds, q, r):
    Q, R = np.diag(q), np.array([[r]])
    result = outcome(
        "lqr_schedule", lambda: design.lqr_schedule(p, speeds, Q, R), "A", "B", "must be stabilisable"
    )
    if isinstance(result, Refusal):  # only where the bicycle is not stabilisable by steer torque at a speed
        return
    K, S, E = result
    assert finite(K, S, E) and np.all(E.real < 0)
    A, B = bikelib.state_matrices(p, speeds)
    B = B[..., 1:]
    for k in range(len(speeds)):  # python-control's answer, to the accuracy the conditioning allows
        Kc, Sc, _ = control.lqr(A[k], B[k], Q, R)
        tol = 1e-11 + 1e-14 * np.linalg.cond(Sc)  # (eps cond(S) is 1e-8 where S is 1e9-ill-conditioned)
        for mine, theirs in ((K[k], Kc), (S[k], Sc)):
            error = np.abs(mine - theirs).max() / np.abs(theirs).max()
            assert error <= tol, (
                f"differs from control.lqr by {error:.3g} (cond(S) = {np.linalg.cond(Sc):.3g})"
            )
    for k, v in enumerate(speeds):  # batched = one speed at a time
        Kk = design.lqr_gains(
            *(m[..., 1:] if i else m for i, m in enumerate(bikelib.state_matrices(p, v))), Q, R
        )
        np.testing.assert_allclose(K[k], Kk, rtol=1e-8, atol=1e-10 * np.abs(Kk).max())


@st.composite
def weights(draw, n: int):
    """A symmetric positive semi-definite (n, n) matrix: G G^T of a random G."""
    g = np.reshape(draw(st.lists(st.floats(-3.0, 3.0), min_size=n * n, max_size=n * n)), (n, n))
    return g @ g.T


BAD_WEIGHTS = st.one_of(
    st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=4, max_size=4).map(np.diag),
    st.lists(st.floats(-10, 10), min_size=16, max_size=16).map(lambda x: np.reshape(x, (4, 4))),  # asymmetric
    st.sampled_from([np.eye(3), -np.eye(4), np.zeros((1, 1)), None]),
    NOT_NUMBERS,
)


@examples(80)
@given(
    mostly(weights(4), BAD_WEIGHTS),
    mostly(
        st.floats(1e-3, 1e3),
        st.floats(allow_nan=True, allow_infinity=True),
        st.sampled_from([np.eye(2), -1.0, 0.0, [[0.0]]]),
        NOT_NUMBERS,
    ),
)
def test_lqr_stabilises_or_refuses_the_weights_by_name(Q, R):
    A, B = bikelib.state_matrices(bikelib.benchmark(), 5.0)
    result = outcome("lqr", lambda: design.lqr(A, B[:, 1:], Q, R), "Q", "R", "must be stabilisable")
    if not isinstance(result, Refusal):
        K, S, E = result
        assert finite(K, S, E) and np.all(E.real < 0)


@pytest.mark.parametrize("Q", ["weights", {"key": 1.0}, [[1.0, 2.0], [3.0]]])
def test_lqr_names_weights_that_are_not_numbers(Q):
    A, B = bikelib.state_matrices(bikelib.benchmark(), 5.0)
    assert isinstance(outcome("lqr", lambda: design.lqr(A, B[:, 1:], Q, 1.0), "Q"), Refusal)


# -- simulation (linear) --------------------------------------------------------------------------


@examples(80)
@given(
    bicycles(wide=False),
    mostly(st.floats(-15.0, 15.0), BAD_SPEEDS),
    mostly(st.floats(-10.0, 10.0), BAD_NUMBERS, NOT_NUMBERS),
    mostly(st.floats(0.5, 5.0), BAD_NUMBERS),
    mostly(st.floats(0.005, 0.1), BAD_NUMBERS, NOT_NUMBERS),
)
def test_lane_change_is_linear_in_the_width(p, v, width, duration, dt):
    t_end = 8.0
    run = outcome(
        "lane_change",
        lambda: bs.lane_change(p, v, width=width, duration=duration, t_end=t_end, dt=dt),
        "v",
        "width",
        "duration",
        "dt",
        "t_end",
    )
    if isinstance(run, Refusal):
        return
    t, x, u, y_ref = run
    assert finite(t, x, u, y_ref) and x.shape == (t.size, 6)
    _, x1, u1, _ = bs.lane_change(p, v, width=1.0, duration=duration, t_end=t_end, dt=dt)
    scale = np.abs(x1).max(axis=0) + 1e-300
    assert np.all(np.abs(x - width * x1).max(axis=0) <= 1e-8 * abs(width) * scale + 1e-300)


@examples(60)
@given(
    bicycles(wide=False),
    st.floats(-15.0, 15.0).filter(lambda v: abs(v) > 1e-3),
    mostly(st.floats(-1e3, 1e3), BAD_NUMBERS, NOT_NUMBERS),
)
def test_push_recovery_is_linear_in_the_impulse(p, v, impulse):
    run = outcome("push_recovery", lambda: bs.push_recovery(p, v, impulse=impulse, t_end=4.0), "v", "impulse")
    if isinstance(run, Refusal):
        return
    t, x, u = run
    assert finite(x, u)
    _, x1, _ = bs.push_recovery(p, v, impulse=1.0, t_end=4.0)
    scale = np.abs(x1).max(axis=0) + 1e-300
    assert np.all(np.abs(x - impulse * x1).max(axis=0) <= 1e-8 * abs(impulse) * scale + 1e-300)


@examples(80)
@given(
    st.lists(st.floats(-3.0, 3.0), min_size=4, max_size=4),
    st.lists(st.floats(-3.0, 3.0), min_size=2, max_size=2),
    st.floats(0.1, 50.0),
    st.integers(2, 200),
    st.one_of(st.just(None), st.lists(st.floats(-1e3, 1e3), min_size=2, max_size=2)),
)
def test_linear_simulate_is_the_matrix_exponential(a, k, t_end, n, x0):
    from scipy.linalg import expm

    A = np.reshape(a, (2, 2))
    B = np.array([[0.0], [1.0]])
    K = np.reshape(k, (1, 2))
    t = np.linspace(0.0, t_end, n)
    run = outcome("simulation.simulate", lambda: bs.simulate(A, B, K, t, x0=x0), "K, t")
    if isinstance(run, Refusal):  # an unstable loop that overflows: the only refusal of valid arrays
        assert not np.all(np.isfinite(expm((A - B @ K) * t_end) @ (np.ones(2) if x0 is None else x0)))
        return
    x, u = run
    assert finite(x, u)
    start = np.zeros(2) if x0 is None else np.asarray(x0)
    exact = expm((A - B @ K) * t_end) @ start
    assert np.allclose(x[-1], exact, rtol=1e-6, atol=1e-9 * (1 + np.abs(exact).max()))


@examples(60)
@given(bicycles(wide=False), mostly(speed_arrays(st.floats(-20.0, 20.0)), BAD_SPEEDS), st.booleans())
def test_path_lqr_stabilises_or_names_the_speed(p, v, lateral):
    K = outcome("path_lqr", lambda: bs.path_lqr(p, v, lateral=lateral), "v")
    if isinstance(K, Refusal):
        return
    A, B = bs.path_matrices(p, v, lateral=lateral)
    assert finite(K)
    assert np.all(np.linalg.eigvals(A - B[..., 1:] @ K).real < 0)


# -- the nonlinear model --------------------------------------------------------------------------


@examples(60)
@given(
    bicycles(),
    st.floats(-12.0, 12.0),
    st.floats(-0.4, 0.4),
    st.floats(-0.4, 0.4),
    st.floats(-2.0, 2.0),
    st.floats(-2.0, 2.0),
    st.floats(0.02, 0.2),
)
def test_nonlinear_simulate_conserves_energy(p, v, roll, steer, roll_rate, steer_rate, t_end):
    # t_end in units of the benchmark's time scale: a thousandfold gravity makes the
    # same motion sqrt(1000) times faster, and as many more steps would pass the deadline
    t = np.linspace(0.0, t_end * math.sqrt(9.81 / p.g), 5)
    sim = outcome(
        "nonlinear.simulate",
        lambda: nl.simulate(p, v, t, roll=roll, steer=steer, roll_rate=roll_rate, steer_rate=steer_rate),
        "roll",
        "steer",
        "roll_rate",
        "steer_rate",
    )
    if isinstance(sim, Refusal):
        return
    assert finite(sim.x, sim.speed, sim.max_ground_gap)
    assert np.all(np.abs(sim.roll) <= np.pi / 3 + 1e-12)
    if not sim.fell:
        np.testing.assert_array_equal(sim.t, t)
    e = nl.energy(p, sim.x)
    assert np.ptp(e) <= 1e-6 * (np.abs(e).max() + p.mB * p.g * p.rR)
    assert sim.max_ground_gap <= 1e-6 * p.rF
    assert sim.speed[0] == pytest.approx(v, abs=1e-9 * (1 + abs(v)))


@examples(60)
@given(
    mostly(GOOD_SPEEDS, BAD_SPEEDS),
    mostly(
        st.lists(st.floats(1e-3, 0.1), min_size=1, max_size=4, unique=True).map(lambda t: [0.0, *sorted(t)]),
        st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=1, max_size=3),
        NOT_NUMBERS,
    ),
    mostly(st.floats(-1.5, 1.5), BAD_NUMBERS, NOT_NUMBERS),
    mostly(st.floats(-1.5, 1.5), BAD_NUMBERS),
    st.one_of(
        st.just(None),
        st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=2, max_size=2),
        st.sampled_from(["T", 1.0, [0.0, 0.0, 0.0]]),
    ),
)
def test_nonlinear_simulate_answers_or_refuses(v, t, roll, steer, torque):
    if isinstance(torque, list):  # a function returning it (two numbers, or three)

        def torques(time, x):
            return torque
    else:  # None, or not a function at all
        torques = torque
    sim = outcome(
        "nonlinear.simulate",
        lambda: nl.simulate(bikelib.benchmark(), v, t, roll=roll, steer=steer, torques=torques),
        "v",
        "t",
        "roll",
        "steer",
        "torques",
        "rtol",
    )
    if not isinstance(sim, Refusal):
        assert finite(sim.x, sim.speed) and sim.x.shape == (sim.t.size, 11)
        assert sim.max_ground_gap < 1e-6


@examples(80)
@given(
    st.lists(bicycles(), min_size=1, max_size=3),
    st.lists(st.floats(-0.5, 0.5), min_size=3, max_size=3),
    st.floats(-10.0, 10.0),
    st.lists(st.floats(-50.0, 50.0), min_size=2, max_size=2),
)
def test_state_derivative_batches_like_scalars(bikes, angles, v, torque):
    p = bikes[0]
    x = outcome(
        "initial_state",
        lambda: nl.initial_state(p, v, roll=angles[0], steer=angles[1], roll_rate=angles[2]),
        "roll",
        "steer",
    )
    if isinstance(x, Refusal):
        return
    xs = np.stack([x] * len(bikes))
    xd = outcome("state_derivative", lambda: nl.state_derivative(bikes, xs, torque), "x", "p", "torques")
    assert finite(xd)
    for k, b in enumerate(bikes):
        # the same equations, solved by a batched and a single LAPACK call: they differ by the
        # round-off of the largest terms (3e-12 of 1.7 for roll = 0.5 at rest), not of each entry
        scale = 1.0 + float(np.abs(xd[k]).max())
        np.testing.assert_allclose(xd[k], nl.state_derivative(b, x, torque), rtol=1e-12, atol=1e-11 * scale)
    assert nl.forward_speed(p, x) == pytest.approx(v, abs=1e-9 * (1 + abs(v)))


@examples(60)
@given(
    st.one_of(
        st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=11, max_size=11),
        st.lists(st.floats(-1.0, 1.0), min_size=1, max_size=12),
        NOT_NUMBERS,
    ),
    st.one_of(st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=2, max_size=2), NOT_NUMBERS),
)
def test_state_derivative_refuses_bad_states(x, torque):
    for f, args in ((nl.state_derivative, (x, torque)), (nl.energy, (x,)), (nl.forward_speed, (x,))):
        result = outcome(
            "state functions", lambda f=f, args=args: f(bikelib.benchmark(), *args), "x", "torques"
        )
        if not isinstance(result, Refusal):
            assert finite(result)


# -- exercises.check ------------------------------------------------------------------------------


LABELS = sorted(exercises.labels())


@st.composite
def answers(draw):
    """``(label, value, right)``: the expected answer (right), a wrong one, or any value (right None)."""
    label = draw(st.sampled_from(LABELS))
    expected = np.asarray(_key.compute(label))
    kind = draw(st.integers(0, 2))
    if kind == 0:
        return label, expected.tolist(), True
    if kind == 1:
        return label, (expected + 0.5 * (np.abs(expected) + 1.0)).tolist(), False  # never the answer
    value = draw(
        st.one_of(
            st.floats(allow_nan=True, allow_infinity=True),
            st.complex_numbers(),
            st.lists(st.floats(-10, 10), max_size=4),
            NOT_NUMBERS,
            st.lists(st.lists(st.floats(-1, 1), min_size=2, max_size=2), min_size=2, max_size=2),
        )
    )
    return label, value, None


@examples(150)
@given(st.one_of(answers(), st.tuples(st.one_of(st.text(max_size=12), NOT_NUMBERS), st.floats(), st.none())))
def test_check_answers_or_refuses(case):
    label, value, right = case
    with contextlib.redirect_stdout(io.StringIO()) as out:  # check() returns its feedback, prints nothing
        result = outcome("exercises.check", lambda: exercises.check(label, value), "label", "value")
    assert out.getvalue() == ""
    if isinstance(result, Refusal):
        assert right is None
        return
    assert isinstance(result, exercises.Feedback) and isinstance(result.correct, bool)
    assert right is None or result.correct == right
    if label in LABELS and right is False:  # the feedback never reveals the answer
        expected = np.asarray(_key.compute(label))
        if expected.ndim == 0 and expected != 0:
            shown = re.escape(f"{float(expected):.6g}")  # as a number of its own, not inside 8.5 or 15
            assert not re.search(rf"(?<![\d.]){shown}(?![\d]|\.\d)", result.message), result.message
