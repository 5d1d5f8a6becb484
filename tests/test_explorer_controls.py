"""The explorers' one table of controls (bikelib.explorer), read by the site and the notebook."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bikelib import benchmark, stable_speed_range
from bikelib.explorer import CONTROLS, EXPLORER_SPEEDS, SPEED, apply_controls, control_values, explorer_view
from bikelib.javascript import site_constants


def test_every_control_starts_at_the_benchmark_inside_its_range():
    start = control_values(benchmark())
    for c in CONTROLS:
        assert c.minimum < start[c.key] < c.maximum or (c.spin and start[c.key] <= c.maximum), c.key
        steps = (c.maximum - c.minimum) / c.step
        assert abs(steps - round(steps)) < 1e-6, f"{c.key}: the range is not a whole number of steps"
    assert start["lam"] == pytest.approx(18.0) and start["hB"] == pytest.approx(0.9)


def test_controls_round_trip_to_the_same_bicycle():
    p = benchmark()
    assert apply_controls(p, control_values(p)).to_dict() == pytest.approx(p.to_dict(), rel=1e-15)
    q = apply_controls(p, {"lam": 30.0, "hB": 1.2, "IFyy": 0.0})
    assert q.lam == pytest.approx(math.radians(30.0)) and q.zB == -1.2 and q.IFyy == 0.0
    assert p.lam == pytest.approx(math.pi / 10), "the bicycle given is not changed"


def test_an_unknown_or_unphysical_control_is_refused_by_name():
    with pytest.raises(ValueError, match=r"values has the key 'v': not a control"):
        apply_controls(benchmark(), {"v": 5.0})
    with pytest.raises(ValueError, match=r"w"):
        apply_controls(benchmark(), {"w": -1.0})


def test_the_site_reads_the_same_table():
    constants = site_constants()
    assert [c["key"] for c in constants["controls"]] == [c.key for c in CONTROLS]
    for row, c in zip(constants["controls"], CONTROLS):
        assert (row["minimum"], row["maximum"], row["step"], row["scale"]) == (
            c.minimum,
            c.maximum,
            c.step,
            c.scale,
        )
        assert row["default"] == control_values(benchmark())[c.key]
    assert constants["speeds"] == [SPEED.minimum, SPEED.maximum, len(EXPLORER_SPEEDS)]


def test_explorer_view_is_the_library_s_own_answers():
    p = benchmark()
    modes, stable, title = explorer_view(p, 5.0)
    assert stable == stable_speed_range(p)
    np.testing.assert_array_equal(modes.speeds, EXPLORER_SPEEDS)
    assert title.startswith("self-stable from 4.292 to 6.024 m/s; at 5.0 m/s")
    _, none, text = explorer_view(p.replace(c=-0.04), 5.0)
    assert none is None and text.startswith("never self-stable")
