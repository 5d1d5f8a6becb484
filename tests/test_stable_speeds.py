"""bikelib.stable_speeds: the one exact solver of the self-stable speeds, for one
bicycle and for batches, and the batches' physical validation."""

import numpy as np
import pytest

import bikelib
from bikelib import stable_speeds as ss

from .reference import V_CAPSIZE_PUB, V_WEAVE_PUB

P0 = bikelib.benchmark()


def test_published_weave_and_capsize_speeds():
    vw, vc = ss.stable_speed_range(P0)
    assert abs(vw - V_WEAVE_PUB) < 1e-12 and abs(vc - V_CAPSIZE_PUB) < 1e-12
    bw, bc = ss.stable_range_batch(P0)
    assert abs(float(bw) - V_WEAVE_PUB) < 1e-12 and abs(float(bc) - V_CAPSIZE_PUB) < 1e-12


@pytest.mark.slow  # a few seconds: make test runs it, make check does not
def test_scalar_and_batched_entries_agree_with_an_eigenvalue_scan(random_bicycles):
    """Between the exact edges the largest real part has the predicted sign."""
    speeds = np.linspace(0.01, 12.0, 1200)
    for b in random_bicycles[:20]:
        intervals = ss.stable_speed_intervals(b)
        inside = np.zeros(speeds.shape, bool)
        for lo, hi in intervals:
            inside |= (speeds > lo) & (speeds < hi)
        largest = bikelib.eigenvalues(b, speeds).real.max(axis=1)
        near_edge = np.zeros(speeds.shape, bool)
        for edge in (e for r in intervals for e in r if np.isfinite(e)):
            near_edge |= np.abs(speeds - edge) < 0.02
        np.testing.assert_array_equal((largest < 0)[~near_edge], inside[~near_edge])


def test_batched_stable_range_equals_the_scalar_one(random_bicycles):
    batch = P0.vary(
        **{name: np.array([getattr(b, name) for b in random_bicycles]) for name in bikelib.PARAMETER_NAMES}
    )
    vw, vc = ss.stable_range_batch(batch)
    for b, lo, hi in zip(random_bicycles, vw, vc):
        rng = bikelib.stable_speed_range(b)
        if rng is None:
            assert np.isnan(lo) and np.isnan(hi)
        else:
            assert abs(lo - rng.v_weave) < 1e-9 * max(1, lo)
            assert hi == rng.v_capsize or abs(hi - rng.v_capsize) < 1e-9 * hi


def test_thesis_masses_and_sweeps():
    vw, vc = ss.stable_range_sweep(P0, "mB", [50.0, 85.0, 180.0])
    np.testing.assert_allclose(vw, [3.7195823013, 4.2923825363, 5.5384324933], atol=1e-9)
    np.testing.assert_allclose(vc, [5.0610745113, 6.0242620154, 8.0905366348], atol=1e-9)
    # negative trail: never self-stable
    vw, vc = ss.stable_range_sweep(P0, "c", [-0.08])
    assert np.isnan(vw[0]) and np.isnan(vc[0])


def test_stability_map_sign_matches_the_exact_range():
    speeds = np.linspace(0.5, 10.0, 96)
    masses = np.array([50.0, 85.0, 180.0])
    m = ss.stability_map(P0, speeds, "mB", masses)
    assert m.shape == (3, 96)
    vw, vc = ss.stable_range_sweep(P0, "mB", masses)
    inside = (speeds > vw[:, None]) & (speeds < vc[:, None])
    np.testing.assert_array_equal(m < 0, inside)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"mB": [50.0, 0.0]}, r"mB\[1\] = 0.0 \[kg\]: rear frame \(with rider\) mass must be positive"),
        ({"mB": [-5.0]}, r"mB\[0\] = -5.0 \[kg\]"),
        ({"w": [1.0, -1.0]}, r"w\[1\] = -1.0 \[m\]: wheelbase must be positive"),
        ({"lam": [0.3, 1.7]}, r"lam\[1\] = 1.7 \[rad\]: steer axis tilt must lie in \(-pi/2, pi/2\)"),
        (
            {"IBxz": [2.4, 9.0]},
            r"IBxz\[1\] = 9.0 \[kg m\^2\]: the inertia tensor of the rear frame and rider "
            r"must be positive semi-definite",
        ),
        ({"c": [0.08, np.nan]}, r"c\[1\] = nan: must be finite"),
        (
            {"IByy": [11.0, 40.0]},
            r"rear frame and rider \(B\)\[1\]: principal moments .* triangle inequality",
        ),
        ({"mb": [1.0]}, r"unknown parameter\(s\) 'mb' \(did you mean 'mB'\?\)"),
        ({"mB": np.ones(3), "c": np.ones(2)}, r"do not broadcast"),
    ],
)
def test_batches_are_held_to_the_rules_of_one_bicycle(change, message):
    with pytest.raises(ValueError, match=message):
        P0.vary(**change)


def test_every_parameter_can_be_swept():
    """Parameters that M does not depend on (IFyy, g, ...) broadcast like the rest."""
    for name in bikelib.PARAMETER_NAMES:
        value = getattr(P0, name)
        vw, vc = ss.stable_range_sweep(P0, name, [value, value])
        assert vw.shape == (2,) and abs(vw[0] - V_WEAVE_PUB) < 1e-9, name
