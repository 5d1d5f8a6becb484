"""bikelib.io: BicycleParameters' parameter sets in and out.

The fixtures in ``tests/fixtures/bicycleparameters/`` were written for these
tests in BicycleParameters' formats (a YAML set with ``values:``, a flat YAML
set, a ``<Name>Benchmark.txt`` file with uncertainties); the reference
matrices come from bikelib's own benchmark formulas and, for the benchmark
bicycle, from the paper.
"""

import math
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import bikelib
from bikelib import BenchmarkParameters, benchmark, canonical_matrices
from bikelib import io as bio
from bikelib.errors import ArgumentError, BikelibError, NotPhysicalError
from bikelib.io import (
    BICYCLEPARAMETERS_KEYS,
    bicycleparameters_speed,
    from_bicycleparameters,
    to_bicycleparameters_yaml,
)
from tests.reference import C1_PUB, K0_PUB, K2_PUB, M_PUB

FIXTURES = Path(__file__).parent / "fixtures" / "bicycleparameters"

#: The invented city bicycle of the fixtures benchmark-citybike.yml and CitybikeBenchmark.txt.
CITY = dict(
    w=1.12,
    c=0.07,
    lam=0.35,
    g=9.81,
    rR=0.34,
    mR=3.0,
    IRxx=0.09,
    IRyy=0.15,
    xB=0.30,
    zB=-1.05,
    mB=90.0,
    IBxx=10.5,
    IByy=11.8,
    IBzz=3.1,
    IBxz=-1.9,
    xH=0.87,
    zH=-0.75,
    mH=3.5,
    IHxx=0.25,
    IHyy=0.24,
    IHzz=0.09,
    IHxz=-0.07,
    rF=0.34,
    mF=2.2,
    IFxx=0.09,
    IFyy=0.15,
)


class UFloat:
    """Like an ``uncertainties`` float: a nominal value and a standard deviation."""

    def __init__(self, nominal_value, std_dev=0.0):
        self.nominal_value = nominal_value
        self.std_dev = std_dev

    def __repr__(self):
        return f"{self.nominal_value}+/-{self.std_dev}"


def uncertain(values, rel=0.01):
    return {k: UFloat(v, abs(v) * rel) for k, v in values.items()}


def bicycleparameters_extras(values):
    """The keys BicycleParameters adds to a benchmark set, consistent with ``values``."""
    return {"IRzz": values["IRxx"], "IFzz": values["IFxx"], "yB": 0.0, "yH": 0.0, "v": 5.0}


def assert_same_matrices(p, q):
    for a, b in zip(canonical_matrices(p), canonical_matrices(q)):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=0.0)


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


# -- what loads ---------------------------------------------------------------------


def test_yaml_with_values_block_is_the_benchmark():
    path = FIXTURES / "benchmark-paper.yml"
    p = from_bicycleparameters(path)
    assert p == benchmark()
    for got, published in zip(canonical_matrices(p), (M_PUB, C1_PUB, K0_PUB, K2_PUB)):
        np.testing.assert_allclose(got, published, rtol=1e-9, atol=1e-12)
    assert bicycleparameters_speed(path) == 5.0
    assert from_bicycleparameters(str(path)) == p  # a path as a string too


def test_flat_yaml_and_benchmark_txt_give_the_same_bicycle():
    reference = BenchmarkParameters(**CITY)
    from_yaml = from_bicycleparameters(FIXTURES / "benchmark-citybike.yml")
    from_text = from_bicycleparameters(FIXTURES / "CitybikeBenchmark.txt")
    assert from_yaml == reference
    assert from_text.to_dict() == pytest.approx(CITY, rel=1e-15)  # mB averages 89.5 and 90.5
    assert_same_matrices(from_yaml, reference)
    assert_same_matrices(from_text, reference)
    assert bicycleparameters_speed(FIXTURES / "benchmark-citybike.yml") == 4.0
    assert bicycleparameters_speed(FIXTURES / "CitybikeBenchmark.txt") is None


def test_dict_of_uncertain_values_with_the_extra_keys():
    d = uncertain(CITY | bicycleparameters_extras(CITY))
    assert from_bicycleparameters(d) == BenchmarkParameters(**CITY)
    assert bicycleparameters_speed(d) == 5.0


def test_plain_dict_as_bicycleparameters_gives_it():
    d = benchmark().to_dict() | bicycleparameters_extras(benchmark().to_dict())
    assert from_bicycleparameters(d) == benchmark()
    assert from_bicycleparameters({"Benchmark": d}) == benchmark()


def test_duck_typed_bicycle_and_parameter_set():
    class Bicycle:  # like bicycleparameters.Bicycle: sets by name, uncertain values
        def __init__(self):
            self.parameters = {
                "Benchmark": uncertain(CITY | bicycleparameters_extras(CITY)),
                "Measured": {"mB": UFloat(90.0, 0.1), "lB1": UFloat(0.5, 0.01)},
            }

    class ParameterSet:  # like Meijaard2007ParameterSet: the set itself, with v
        def __init__(self):
            self.parameters = CITY | {"v": 3.0}
            self.includes_rider = True

    assert from_bicycleparameters(Bicycle()) == BenchmarkParameters(**CITY)
    assert from_bicycleparameters(ParameterSet()) == BenchmarkParameters(**CITY)
    assert bicycleparameters_speed(ParameterSet()) == 3.0


def test_redundant_keys_within_the_tolerance_are_accepted():
    d = CITY | {
        "IRzz": CITY["IRxx"] * (1 + 1e-12),
        "IFzz": CITY["IFxx"] * (1 - 1e-12),
        "yB": 1e-12,
        "yH": -1e-12,
    }
    assert from_bicycleparameters(d) == BenchmarkParameters(**CITY)


def test_yaml_exponent_without_a_dot_is_a_number(tmp_path):
    # PyYAML (YAML 1.1) reads 7e-2 as a string; a set written by hand may have it.
    text = (FIXTURES / "benchmark-citybike.yml").read_text().replace("IHxz: -0.07", "IHxz: -7e-2")
    assert from_bicycleparameters(write(tmp_path, "benchmark-hand.yml", text)).IHxz == -0.07


def test_triangle_tolerance_is_passed_through(tmp_path):
    text = (
        (FIXTURES / "CitybikeBenchmark.txt").read_text().replace("IHyy = 0.24+/-0.003", "IHyy = 0.35+/-0.003")
    )
    path = write(tmp_path, "MeasuredBenchmark.txt", text)
    with pytest.raises(
        ValueError,
        match=r"^MeasuredBenchmark.txt: front frame .*\(H\).*triangle inequality"
        r".*by 2.94 %.*accept it knowingly with triangle_tolerance = 0.0295",
    ):
        from_bicycleparameters(path)
    assert from_bicycleparameters(path, triangle_tolerance=0.03).IHyy == 0.35


@pytest.mark.parametrize(
    ("name", "body", "enough"),
    [("benchmark-realizedopttwo.yml", "R", 1.49), ("benchmark-extendedoptc.yml", "R", 1.01)],
)
def test_published_sets_that_break_the_triangle_rule_load_only_knowingly(name, body, enough):
    """Was: no triangle_tolerance (it had to lie in [0, 1)) could load these two published sets.

    The default still refuses each by name, the message gives the tolerance that is
    enough for that body, and ``math.inf`` loads the set whatever its excess.
    """
    path = FIXTURES / name
    with pytest.raises(
        NotPhysicalError, match=rf"^{name}: .*\({body}\).*triangle_tolerance = {enough}$"
    ) as caught:
        from_bicycleparameters(path)
    assert (caught.value.parameter, caught.value.rule) == (body, "triangle")
    p = from_bicycleparameters(path, triangle_tolerance=math.inf)
    assert (
        math.isinf(p.triangle_tolerance)
        and p.to_dict() == from_bicycleparameters(path, triangle_tolerance=9.0).to_dict()
    )
    assert np.isfinite(bikelib.eigenvalues(p, np.linspace(0.0, 10.0, 11))).all()
    assert bikelib.stable_speed_range(p) is not None  # both are self-stable above some speed


# -- writing ----------------------------------------------------------------------------


@pytest.mark.parametrize("p", [benchmark(), BenchmarkParameters(**CITY)], ids=["benchmark", "city"])
def test_yaml_round_trip_is_exact(tmp_path, p):
    path = to_bicycleparameters_yaml(p, tmp_path / "benchmark-out.yml", v=4.5)
    assert path == tmp_path / "benchmark-out.yml"
    back = from_bicycleparameters(path)
    assert back == p and back.to_dict() == p.to_dict()
    assert bicycleparameters_speed(path) == 4.5


def test_written_yaml_is_what_bicycleparameters_reads(tmp_path):
    """As BicycleParameters' Meijaard2007ParameterSet._from_yaml and _check_parameters read a set."""
    path = to_bicycleparameters_yaml(benchmark(), tmp_path / "benchmark-mine.yml", v=5.0)
    with open(path) as f:
        data = yaml.load(f, Loader=yaml.FullLoader)
    values, rider = data["values"], data["rider"]
    assert (
        rider is True
        and data["parameterization"] == "Meijaard2007"
        and data["parameters"] == "benchmark-mine"
    )
    required = [*benchmark().to_dict(), "v"]  # Meijaard2007ParameterSet.par_strings
    assert sorted(values) == sorted(required)
    assert all(isinstance(values[k], float) for k in required)  # ints would be refused
    assert values["v"] == 5.0 and values["lam"] == math.pi / 10


def test_written_yaml_loads_in_bicycleparameters_itself(tmp_path):
    parameter_sets = pytest.importorskip("bicycleparameters.parameter_sets")
    path = to_bicycleparameters_yaml(BenchmarkParameters(**CITY), tmp_path / "benchmark-city.yml", v=4.0)
    pset = parameter_sets.Meijaard2007ParameterSet._from_yaml(str(path))
    assert from_bicycleparameters(pset) == BenchmarkParameters(**CITY)
    assert bicycleparameters_speed(pset) == 4.0


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        (
            {"p": benchmark().vary(mB=[80.0, 90.0])},
            TypeError,
            r"must be a BenchmarkParameters \(one bicycle\), not ParameterBatch",
        ),
        ({"v": float("nan")}, ValueError, r"v = nan: must be finite \[m/s\]"),
        ({"v": "5"}, TypeError, r"v = '5': must be a real number \[m/s\], not str"),
        ({"rider": "yes"}, TypeError, r"rider = 'yes': must be True or False"),
    ],
)
def test_writing_refuses(tmp_path, kwargs, error, message):
    args = {"p": benchmark(), "path": tmp_path / "out.yml", "v": 5.0} | kwargs
    with pytest.raises(error, match=message):
        to_bicycleparameters_yaml(**args)
    assert not (tmp_path / "out.yml").exists()


# -- what is refused, and why ----------------------------------------------------------------


@pytest.mark.parametrize(
    "key, value, message",
    [
        (
            "IRzz",
            0.095,
            r"IRzz = 0.095 \[kg m\^2\] breaks an assumption of the benchmark model: the rear wheel "
            r"is axisymmetric, so IRzz must equal IRxx = 0.09 \(to a relative tolerance of 1e-09\)",
        ),
        (
            "IFzz",
            0.0901,
            r"IFzz = 0.0901 \[kg m\^2\] breaks an assumption .*: the front wheel is axisymmetric, "
            r"so IFzz must equal IFxx = 0.09",
        ),
        (
            "yB",
            0.02,
            r"yB = 0.02 \[m\] breaks an assumption of the benchmark model: the bicycle is symmetric "
            r"about its plane, so the centre of mass of the rear frame lies in it: yB must be 0 "
            r"\(to within 1e-09 times the wheelbase w = 1.12\)",
        ),
        ("yH", -1e-6, r"yH = -1e-06 \[m\] breaks an assumption .*front frame .*: yH must be 0"),
        ("yH", float("nan"), r"yH = nan: must be finite \[m\]"),
        ("v", float("inf"), r"v = inf: must be finite \[m/s\]"),
    ],
)
def test_a_key_that_breaks_an_assumption_is_refused(key, value, message):
    with pytest.raises(ValueError, match=message):
        from_bicycleparameters(uncertain(CITY) | {key: value})


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("IRzz", "0.09", r"IRzz = '0.09': must be a real number \[kg m\^2\], not str"),
        ("v", "fast", r"v = 'fast': must be a real number \[m/s\], not str"),
        ("yB", UFloat(None), r"yB = None\+/-0.0: must be a real number \[m\], not NoneType"),
        ("mB", "ninety", r"mB = 'ninety': must be a real number"),
    ],
)
def test_a_value_that_is_not_a_number_is_a_type_error(key, value, message):
    with pytest.raises(TypeError, match=message):
        from_bicycleparameters(CITY | {key: value})


def test_assumption_broken_in_a_file_names_the_file(tmp_path):
    text = (FIXTURES / "CitybikeBenchmark.txt").read_text() + "IRzz = 0.1+/-0.001\n"
    with pytest.raises(
        ValueError, match=r"^BrokenBenchmark.txt: IRzz = 0.1 \[kg m\^2\] breaks an assumption"
    ):
        from_bicycleparameters(write(tmp_path, "BrokenBenchmark.txt", text))


def test_bad_speed_is_refused_by_the_speed_function_too(tmp_path):
    with pytest.raises(TypeError, match=r"^benchmark-v.yml: v = 'fast': must be a real number"):
        bicycleparameters_speed(write(tmp_path, "benchmark-v.yml", "values:\n  v: fast\n"))


def test_typos_and_missing_parameters_are_refused():
    d = CITY | {"IBxy": 0.0, "v": 5.0}
    del d["IBxz"]
    with pytest.raises(ValueError, match=r"unknown parameter\(s\) 'IBxy'.*missing parameter\(s\) 'IBxz'"):
        from_bicycleparameters(d)


def test_unphysical_values_are_refused_by_name():
    with pytest.raises(ValueError, match=r"mR = -3.0 \[kg\]: rear wheel mass must be positive"):
        from_bicycleparameters(CITY | {"mR": -3.0})


@pytest.mark.parametrize(
    "text, message",
    [
        (
            "parameterization: principal\nvalues:\n  kDaa: 0.3\n",
            r"benchmark-x.yml: parameterization = 'principal': only the benchmark's .* convert the set",
        ),
        (
            "rider: true\nowner: me\nvalues:\n  w: 1.0\n",
            r"benchmark-x.yml: unknown top-level key\(s\) 'owner' beside 'values'",
        ),
        ("values: [1.0, 2.0]\n", r"benchmark-x.yml: 'values' must be a mapping"),
        ("- 1.0\n- 2.0\n", r"benchmark-x.yml: a parameter set is a mapping of names to values, not list"),
        ("w: [1.0\n", r"benchmark-x.yml: not valid YAML"),
    ],
)
def test_bad_yaml_is_refused(tmp_path, text, message):
    with pytest.raises(ValueError, match=message):
        from_bicycleparameters(write(tmp_path, "benchmark-x.yml", text))


@pytest.mark.parametrize(
    "line, message",
    [
        ("c 0.08", r"XBenchmark.txt, line 2: 'c 0.08' is not of the form 'name = value\+/-uncertainty'"),
        ("c =", r"XBenchmark.txt, line 2: 'c =' is not of the form"),
        (
            "c = 0.08+/-x",
            r"XBenchmark.txt, line 2 \(c\): '0.08\+/-x' is not a number nor 'value\+/-uncertainty'",
        ),
        ("c = eight", r"XBenchmark.txt, line 2 \(c\): 'eight' is not a number"),
        ("w = 1.0", r"XBenchmark.txt, line 2: 'w' is given a second time"),
    ],
)
def test_bad_benchmark_txt_is_refused(tmp_path, line, message):
    with pytest.raises(ValueError, match=message):
        from_bicycleparameters(write(tmp_path, "XBenchmark.txt", f"w = 1.0\n{line}\n"))


def test_other_sources_are_refused(tmp_path):
    with pytest.raises(ValueError, match=r"source = '.*bike.csv': a BicycleParameters file is a YAML set"):
        from_bicycleparameters(tmp_path / "bike.csv")
    with pytest.raises(TypeError, match=r"source = 42: expected a dict of parameters, an object with"):
        from_bicycleparameters(42)
    with pytest.raises(TypeError, match=r"an object with a 'parameters' dict"):
        from_bicycleparameters(object())
    with pytest.raises(ValueError, match=r"holds the sets 'Measured' but no 'Benchmark' set"):
        from_bicycleparameters({"Measured": {"mB": 90.0}})


def test_missing_pyyaml_is_named(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "yaml", None)  # import yaml now raises ImportError
    with pytest.raises(ImportError, match=r"needs the package PyYAML: pip install pyyaml"):
        from_bicycleparameters(FIXTURES / "benchmark-paper.yml")
    with pytest.raises(ImportError, match=r"PyYAML"):
        to_bicycleparameters_yaml(benchmark(), tmp_path / "out.yml", v=5.0)
    # the other sources need no PyYAML
    assert from_bicycleparameters(FIXTURES / "CitybikeBenchmark.txt").mB == pytest.approx(90.0)


# -- BenchmarkParameters.from_dict and replace --------------------------------------------------


def test_from_dict_points_foreign_keys_to_from_bicycleparameters():
    with pytest.raises(ValueError) as err:
        BenchmarkParameters.from_dict(benchmark().to_dict() | {"IRzz": 0.0603})
    message = str(err.value)
    assert message == (
        "'IRzz' is a key of BicycleParameters, not a benchmark parameter: read such a set "
        "with bikelib.io.from_bicycleparameters, which checks it"
    )
    assert "did you mean" not in message


def test_from_dict_names_every_foreign_key_and_still_the_typos():
    d = benchmark().to_dict() | bicycleparameters_extras(benchmark().to_dict()) | {"mb": 1.0}
    with pytest.raises(ValueError) as err:
        BenchmarkParameters.from_dict(d)
    message = str(err.value)
    assert message.startswith(
        "'IRzz', 'IFzz', 'yB', 'yH', 'v' are keys of BicycleParameters, "
        "not benchmark parameters: read such a set with bikelib.io.from_bicycleparameters"
    )
    assert "; unknown parameter(s) 'mb' (did you mean 'mB'?)" in message
    assert set(BICYCLEPARAMETERS_KEYS) == {"IRzz", "IFzz", "yB", "yH", "v"}


def test_replace_takes_uncertain_values_like_from_dict():
    p = benchmark().replace(mB=UFloat(90.0, 0.5), c=UFloat(0.07))
    assert (p.mB, p.c) == (90.0, 0.07) and isinstance(p.mB, float)
    with pytest.raises((TypeError, ValueError), match=r"mB = '85': must be a real number"):
        benchmark().replace(mB="85")


def test_the_foreign_keys_are_the_checked_ones_and_the_speed():
    from bikelib import io, parameters

    assert set(parameters.BICYCLEPARAMETERS_KEYS) == set(io._REDUNDANT) | {"v"}


# -- files read as a careful tool reads them (issue 23) ------------------------------------------


@pytest.fixture
def written(tmp_path):
    """The benchmark written as a YAML set, and its text."""
    path = bio.to_bicycleparameters_yaml(bikelib.benchmark(), tmp_path / "good.yml", 5.0)
    return path, path.read_text(encoding="utf-8")


@pytest.mark.parametrize(
    ("name", "edit", "message"),
    [
        ("dup.yml", lambda t: t.replace("  mB: 85.0\n", "  mB: 85.0\n  mB: 200.0\n"), r"dup\.yml: not valid YAML: 'mB' is given a second time"),
        ("sexagesimal.yml", lambda t: t.replace("  mB: 85.0\n", "  mB: 1:25\n"), r"sexagesimal\.yml: mB = '1:25': must be a real number"),
        ("octal.yml", lambda t: t.replace("  mB: 85.0\n", "  mB: 0o125\n"), r"octal\.yml: mB = '0o125': must be a real number"),
    ],
    ids=["a key twice", "base 60", "octal"],
)  # fmt: skip
def test_a_yaml_set_is_read_strictly(tmp_path, written, name, edit, message):
    path = tmp_path / name
    path.write_text(edit(written[1]), encoding="utf-8")
    with pytest.raises(BikelibError, match=message):
        bio.from_bicycleparameters(path)


def test_decimal_numbers_and_a_byte_order_mark_are_read(tmp_path, written):
    path = tmp_path / "forms.yml"
    text = written[1].replace("  mB: 85.0\n", "  mB: 8.5e1\n").replace("  mH: 4.0\n", "  mH: 4\n")
    path.write_text("\ufeff" + text, encoding="utf-8")
    assert bio.from_bicycleparameters(path) == bikelib.benchmark()
    txt = tmp_path / "BomBenchmark.txt"
    lines = [f"{k} = {v!r}" for k, v in bikelib.benchmark().to_dict().items()]
    txt.write_text("\ufeff" + "\n".join(lines) + "\n", encoding="utf-8")
    assert bio.from_bicycleparameters(txt) == bikelib.benchmark()


def test_another_encoding_or_a_huge_file_is_refused_naming_the_file(tmp_path, written):
    latin = tmp_path / "latin.yml"
    latin.write_bytes(written[1].replace("Written", "Écrit").encode("latin-1"))
    with pytest.raises(ArgumentError, match=r"latin\.yml: not UTF-8 text \(byte \d+ is 0xc9\)"):
        bio.from_bicycleparameters(latin)
    huge = tmp_path / "huge.yml"
    huge.write_text("# a comment\n" * 100_000)
    with pytest.raises(ArgumentError, match=r"huge\.yml has 1200000 bytes: .* MAX_FILE_BYTES = 1000000"):
        bio.from_bicycleparameters(huge)


def test_writing_refuses_a_suffix_that_is_not_read_back_as_yaml(tmp_path):
    with pytest.raises(ArgumentError, match=r"a YAML set must end in \.yml or \.yaml .* ending in \.txt"):
        bio.to_bicycleparameters_yaml(bikelib.benchmark(), tmp_path / "x.txt", 5.0)
    assert not (tmp_path / "x.txt").exists()


def test_a_parameter_beside_the_values_is_refused_not_dropped():
    """``{'values': {...}, 'mB': 200.0}`` kept the set's mB and dropped the other in silence."""
    values = bikelib.benchmark().to_dict()
    with pytest.raises(ArgumentError, match=r"source: unknown key\(s\) 'mB' beside 'values'"):
        bio.from_bicycleparameters({"values": values, "mB": 200.0})
    assert (
        bio.from_bicycleparameters({"values": values, "rider": True, "description": "mine"})
        == bikelib.benchmark()
    )
