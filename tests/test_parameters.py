"""Validation, conversion and metadata of BenchmarkParameters."""

import math

import pytest

import bikelib
from bikelib import BenchmarkParameters, benchmark


def test_benchmark_has_the_26_parameters_in_order():
    assert bikelib.PARAMETER_NAMES == (
        "w",
        "c",
        "lam",
        "g",
        "rR",
        "mR",
        "IRxx",
        "IRyy",
        "xB",
        "zB",
        "mB",
        "IBxx",
        "IByy",
        "IBzz",
        "IBxz",
        "xH",
        "zH",
        "mH",
        "IHxx",
        "IHyy",
        "IHzz",
        "IHxz",
        "rF",
        "mF",
        "IFxx",
        "IFyy",
    )
    d = benchmark().to_dict()
    assert d["lam"] == math.pi / 10 and d["IHxz"] == -0.00756 and d["mB"] == 85.0


def test_metadata_for_every_parameter():
    for name in bikelib.PARAMETER_NAMES:
        assert BenchmarkParameters.unit(name) in {"m", "rad", "m/s^2", "kg", "kg m^2"}
        assert BenchmarkParameters.symbol(name)
        assert BenchmarkParameters.description(name)
    with pytest.raises(ValueError, match="'mass': not a benchmark parameter"):
        BenchmarkParameters.unit("mass")


def test_round_trip_and_frozen():
    p = benchmark()
    assert BenchmarkParameters.from_dict(p.to_dict()) == p
    with pytest.raises(AttributeError):
        p.mB = 50.0  # frozen
    assert p.replace(mB=50.0).mB == 50.0 and p.mB == 85.0


def test_from_dict_accepts_uncertain_values():
    class Uncertain:  # like uncertainties.ufloat, as BicycleParameters returns
        def __init__(self, nominal):
            self.nominal_value = nominal

    d = {k: Uncertain(v) for k, v in benchmark().to_dict().items()}
    assert BenchmarkParameters.from_dict(d) == benchmark()


def test_from_dict_names_unknown_and_missing_keys():
    d = benchmark().to_dict()
    d["IBxy"] = 0.0
    del d["IBxz"]
    with pytest.raises(ValueError) as err:
        BenchmarkParameters.from_dict(d)
    msg = str(err.value)
    assert "unknown parameter(s) 'IBxy'" in msg and "missing parameter(s) 'IBxz'" in msg


def test_replace_refuses_unknown_names():
    with pytest.raises(ValueError, match="unknown parameter.*'trail'"):
        benchmark().replace(trail=0.1)


@pytest.mark.parametrize(
    "name, value, message",
    [
        ("mB", float("nan"), r"mB = nan: must be finite"),
        ("w", float("inf"), r"w = inf: must be finite"),
        (
            "zB",
            0.9,
            r"zB = 0.9 \[m\]: the centre of mass of the rear frame and rider must be above the ground",
        ),
        ("zH", 0.0, r"zH = 0.0 \[m\]: the centre of mass of the front frame .* must be above the ground"),
        ("mR", -2.0, r"mR = -2.0 \[kg\]: rear wheel mass must be positive or zero"),
        ("mR", 0.0, r"mR = 0.0 \[kg\]: a rear wheel without mass has no inertia"),
        ("mH", -1.0, r"mH = -1.0 \[kg\]: front frame .* mass must be positive"),
        ("rF", -0.35, r"rF = -0.35 \[m\]: front wheel radius must be positive"),
        ("w", 0.0, r"w = 0.0 \[m\]: wheelbase must be positive"),
        ("g", -9.81, r"g = -9.81 \[m/s\^2\]: gravitational acceleration must be positive"),
        ("lam", math.pi / 2, r"lam = 1.57.* must lie in \(-pi/2, pi/2\)"),
        ("lam", -2.0, r"lam = -2.0 .* must lie in \(-pi/2, pi/2\)"),
        ("IByy", -11.0, r"IByy = -11.0 .*positive semi-definite"),
        ("IRxx", -0.06, r"IRxx = -0.06 .*positive semi-definite"),
        ("IRxx", 0.0, r"rear wheel \(R\): principal moments .* triangle inequality"),
        ("IBxz", 6.0, r"IBxz = 6.0 .*positive semi-definite.*IBxz\^2 <= IBxx\*IBzz"),
    ],
)
def test_unphysical_values_are_refused(name, value, message):
    with pytest.raises(ValueError, match=message):
        benchmark().replace(**{name: value})


def test_triangle_inequality_names_body_and_excess():
    # rear wheel: IRyy must not exceed IRxx + IRzz = 2 IRxx = 0.1206
    with pytest.raises(ValueError, match=r"rear wheel \(R\).*by 4.48 %.*triangle_tolerance = 0.0448"):
        benchmark().replace(IRyy=0.126)
    with pytest.raises(ValueError, match=r"rear frame and rider \(B\).*triangle"):
        benchmark().replace(IByy=13.0)  # 2 + 10 = 12 < 13


def test_triangle_tolerance_accepts_measured_bicycle_knowingly():
    d = benchmark().to_dict() | {"IRyy": 0.126}
    p = BenchmarkParameters.from_dict(d, triangle_tolerance=0.05)
    assert p.IRyy == 0.126
    assert p.to_dict() == d  # the option is not a parameter
    for bad in (-0.1, float("nan")):
        with pytest.raises(
            ValueError, match=rf"triangle_tolerance = {bad}: must be >= 0 \(math.inf accepts any"
        ):
            BenchmarkParameters(**benchmark().to_dict(), triangle_tolerance=bad)


def test_principal_moments_of_benchmark():
    p = benchmark()
    assert p.principal_moments("B") == pytest.approx((2.0, 10.0, 11.0), rel=1e-12)
    assert p.principal_moments("H") == pytest.approx((0.006, 0.06, 0.06), rel=1e-9)
    with pytest.raises(ValueError, match="body = 'X'"):
        p.principal_moments("X")


def test_html_table_lists_every_parameter():
    html = benchmark()._repr_html_()
    assert html.count("<tr>") == 27
    assert r"\(\lambda\)" in html and "kg m^2" in html


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: benchmark().replace(mB="85"), r"mB = '85': must be a real number, not str"),
        (lambda: BenchmarkParameters.from_dict(None), r"values = None: must be a mapping"),
        (
            lambda: BenchmarkParameters.from_dict(benchmark().to_dict(), triangle_tolerance="0.1"),
            r"triangle_tolerance = '0.1': must be a real number >= 0 \(math.inf accepts any excess\), not str",
        ),
    ],
)
def test_wrong_kinds_of_input_are_type_errors(call, message):
    with pytest.raises(TypeError, match=message):
        call()


def test_foreign_keys_get_a_pointer_to_bikelib_io_not_a_wrong_hint():
    for call in (lambda: benchmark().replace(IRzz=0.0603), lambda: benchmark().vary(IFzz=[0.1405])):
        with pytest.raises(
            ValueError,
            match=r"'I[RF]zz' \(a key of BicycleParameters: read its sets with "
            r"bikelib.io.from_bicycleparameters\)",
        ):
            call()
