"""Bicycles to and from the ``BicycleParameters`` package (Moore 2012).

`BicycleParameters <https://github.com/moorepants/BicycleParameters>`_
measured and published many real bicycles in the benchmark's
parameterization. :func:`from_bicycleparameters` reads them as
:class:`~bikelib.parameters.BenchmarkParameters`, from any of its forms:

- a dict of the parameters, plain floats or ``uncertainties`` floats (any
  object with a ``nominal_value``), flat or as ``{"Benchmark": {...}}``;
- an object with a ``parameters`` dict, like its ``Bicycle`` (whose
  ``parameters["Benchmark"]`` holds the set) and its parameter sets (whose
  ``parameters`` is the set itself);
- a YAML parameter set (``*.yml``/``*.yaml``), flat or with a top-level
  ``values:`` block beside its metadata (``parameterization``, ``rider``,
  ...); reading YAML needs PyYAML (``pip install bikelib[io]``);
- a ``<Name>Benchmark.txt`` file of lines ``name = value+/-uncertainty`` or
  ``name = value`` (``#`` starts a comment; comma-separated values of one
  name are averaged, as BicycleParameters does).

Uncertainties are dropped: every value becomes its nominal value.

BicycleParameters writes keys that are not among the 26 benchmark
parameters, because the benchmark model fixes them. They are checked, not
ignored (relative tolerance :data:`REDUNDANT_RTOL`), and a set that breaks
an assumption of the model is refused by name:

- ``IRzz`` and ``IFzz`` must equal ``IRxx`` and ``IFxx``: the wheels are
  axisymmetric;
- ``yB`` and ``yH`` must be 0 (relative to the wheelbase): the bicycle is
  symmetric about its plane, so every centre of mass lies in it.

The speed ``v`` of a parameter set is not a parameter of the bicycle:
:func:`from_bicycleparameters` sets it aside (after checking that it is a
number), and :func:`bicycleparameters_speed` returns it, for the ``v`` or
``speeds`` argument of the functions that take a speed (for instance
:func:`bikelib.model.eigenvalues`). :func:`to_bicycleparameters_yaml` writes a
bicycle, with the speed BicycleParameters requires, as a YAML set that its
``Meijaard2007ParameterSet`` reads.

Examples
--------
>>> from bikelib import benchmark
>>> d = benchmark().to_dict() | {"IRzz": 0.0603, "IFzz": 0.1405, "v": 5.0}
>>> from_bicycleparameters(d) == benchmark()
True
>>> bicycleparameters_speed(d)
5.0
>>> from_bicycleparameters(d | {"IRzz": 0.07})
Traceback (most recent call last):
...
bikelib.errors.ArgumentError: IRzz = 0.07 [kg m^2] breaks an assumption of the benchmark model: the rear wheel is axisymmetric, so IRzz must equal IRxx = 0.0603 (to a relative tolerance of 1e-09)
"""

from __future__ import annotations

import functools
import math
import numbers
import os
import types
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, NamedTuple

from .errors import ArgumentError, ArgumentTypeError, BikelibError
from .parameters import BICYCLEPARAMETERS_KEYS, BenchmarkParameters
from .validation import short_repr

__all__ = [
    "from_bicycleparameters",
    "bicycleparameters_speed",
    "to_bicycleparameters_yaml",
    "REDUNDANT_RTOL",
    "MAX_FILE_BYTES",
]

#: The largest parameter file read [bytes]; BicycleParameters' sets are a few kilobytes, and a
#: larger file is refused before it is read.
MAX_FILE_BYTES = 1_000_000

#: Relative tolerance of the checks of the redundant keys.
REDUNDANT_RTOL = 1e-9


class _Redundant(NamedTuple):
    """A key that the benchmark model fixes: its value, the tolerance's scale, the unit and why."""

    expected: Callable[[BenchmarkParameters], float]
    scale: Callable[[BenchmarkParameters], float]
    unit: str
    assumption: str
    tolerance: str


_WHEEL = "(to a relative tolerance of {rtol:g})"
_PLANE = "(to within {rtol:g} times the wheelbase w = {scale!r})"
_REDUNDANT: dict[str, _Redundant] = {
    "IRzz": _Redundant(
        lambda p: p.IRxx,
        lambda p: p.IRxx,
        "kg m^2",
        "the rear wheel is axisymmetric, so IRzz must equal IRxx = {expected!r}",
        _WHEEL,
    ),
    "IFzz": _Redundant(
        lambda p: p.IFxx,
        lambda p: p.IFxx,
        "kg m^2",
        "the front wheel is axisymmetric, so IFzz must equal IFxx = {expected!r}",
        _WHEEL,
    ),
    "yB": _Redundant(
        lambda p: 0.0,
        lambda p: p.w,
        "m",
        "the bicycle is symmetric about its plane, so the centre of mass of the "
        "rear frame lies in it: yB must be 0",
        _PLANE,
    ),
    "yH": _Redundant(
        lambda p: 0.0,
        lambda p: p.w,
        "m",
        "the bicycle is symmetric about its plane, so the centre of mass of the "
        "front frame lies in it: yH must be 0",
        _PLANE,
    ),
}


# Top-level keys of a YAML set with a ``values:`` block, besides it.
_YAML_METADATA = ("parameterization", "parameters", "rider", "description")
# Names that BicycleParameters gives the benchmark's parameterization.
_BENCHMARK_PARAMETERIZATIONS = ("benchmark", "meijaard2007")


def from_bicycleparameters(source: object, triangle_tolerance: float = 0.0) -> BenchmarkParameters:
    """A bicycle of BicycleParameters as :class:`~bikelib.parameters.BenchmarkParameters`.

    Parameters
    ----------
    source
        A dict of parameters (floats or objects with a ``nominal_value``,
        flat or as ``{"Benchmark": {...}}``), an object with such a
        ``parameters`` dict (BicycleParameters' ``Bicycle`` or a parameter
        set), or the path of a YAML set (``.yml``/``.yaml``, flat or with
        ``values:``) or of a ``<Name>Benchmark.txt`` file.
    triangle_tolerance
        Passed to :class:`~bikelib.parameters.BenchmarkParameters`: some
        published measured sets break the triangle inequality of a body's
        principal moments of inertia by a few percent (measurement error);
        the error says which body and by how much, and a tolerance of that
        size accepts it knowingly.

    Returns
    -------
    BenchmarkParameters
        The 26 parameters, as nominal values (uncertainties are dropped).
        The speed ``v``, if the set has one, is checked to be a number and
        left out: get it with :func:`bicycleparameters_speed` and pass it to
        the functions that take a speed.

    Raises
    ------
    ValueError
        If a parameter is missing or unknown (a typo), a redundant key
        (``IRzz``, ``IFzz``, ``yB``, ``yH``) breaks the assumption of the
        benchmark model that fixes it, a value is not finite, the bicycle is
        not physical, a YAML set is of another parameterization or a file
        cannot be parsed. The message names the key, its value and the rule;
        for a file, it starts with the file's name.
    TypeError
        If ``source`` is none of the forms above, or a value is not a real
        number (nor has a real ``nominal_value``).
    ImportError
        If ``source`` is a YAML file and PyYAML is not installed.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> class Set:  # duck-typed like BicycleParameters' Bicycle
    ...     parameters = {"Benchmark": benchmark().to_dict() | {"v": 3.0}}
    >>> from_bicycleparameters(Set()).mB
    85.0
    >>> from_bicycleparameters(benchmark().to_dict() | {"yB": 0.01})
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: yB = 0.01 [m] breaks an assumption of the benchmark model: the bicycle is symmetric about its plane, so the centre of mass of the rear frame lies in it: yB must be 0 (to within 1e-09 times the wheelbase w = 1.02)
    """
    values, origin = _read(source)
    try:
        return _to_parameters(values, triangle_tolerance)
    except BikelibError as err:
        if origin is None:
            raise
        raise err.prefixed(origin) from err


def bicycleparameters_speed(source: object) -> float | None:
    """The speed ``v`` [m/s] that a BicycleParameters set carries, or ``None``.

    BicycleParameters stores a speed with the parameters; bikelib takes the
    speed as an argument of the functions that need one, so
    :func:`from_bicycleparameters` leaves it out and this function returns it
    (its nominal value), read from any ``source`` that function accepts.

    Parameters
    ----------
    source
        A dict, an object with a ``parameters`` dict or the path of a file,
        as for :func:`from_bicycleparameters`.

    Returns
    -------
    float or None
        The speed [m/s], or ``None`` if the set has none.

    Raises
    ------
    TypeError
        If ``source`` is none of those forms, or ``v`` is not a real number.
    ValueError
        If ``v`` is not finite, or ``source`` is a file that is not a
        BicycleParameters set.
    ImportError
        If ``source`` is a YAML file and PyYAML is not installed.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> bicycleparameters_speed({"Benchmark": benchmark().to_dict() | {"v": 5.0}})
    5.0
    >>> bicycleparameters_speed(benchmark().to_dict()) is None
    True
    >>> bicycleparameters_speed({"v": "fast"})
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentTypeError: v = 'fast': must be a real number [m/s], not str
    """
    values, origin = _read(source)
    if "v" not in values:
        return None
    try:
        return _real("v", values["v"], "m/s")
    except BikelibError as err:
        if origin is None:
            raise
        raise err.prefixed(origin) from err


def to_bicycleparameters_yaml(
    p: BenchmarkParameters, path: str | os.PathLike[str], v: float, *, rider: bool = True
) -> Path:
    """Write a bicycle as a YAML parameter set of BicycleParameters.

    The file has the layout of BicycleParameters' sets: metadata
    (``parameterization: Meijaard2007``, ``parameters`` named after the file,
    ``rider``, ``description``) and a ``values:`` block with the 26
    parameters and the speed ``v``, every value a float. BicycleParameters'
    ``Meijaard2007ParameterSet`` reads it (it requires ``v``, which is why
    ``v`` must be given here), and so does :func:`from_bicycleparameters`,
    exactly: floats are written with all their digits. Needs PyYAML
    (``pip install bikelib[io]``).

    Parameters
    ----------
    p
        The bicycle.
    path
        The file to write (overwritten if it exists), ending in ``.yml`` or
        ``.yaml``: the suffixes that :func:`from_bicycleparameters` reads as YAML.
    v
        Forward speed [m/s] stored with the set: BicycleParameters' models
        use it as their default speed.
    rider
        Whether the rear frame B includes a rider (BicycleParameters'
        ``rider`` flag; bikelib's model does not depend on it).

    Returns
    -------
    pathlib.Path
        The path written.

    Examples
    --------
    >>> import tempfile
    >>> from bikelib import benchmark
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = to_bicycleparameters_yaml(benchmark(), Path(tmp, "benchmark-mine.yml"), v=5.0)
    ...     from_bicycleparameters(path) == benchmark(), bicycleparameters_speed(path)
    (True, 5.0)
    """
    if not isinstance(p, BenchmarkParameters):
        raise ArgumentTypeError(
            f"p = {short_repr(p)}: must be a BenchmarkParameters (one bicycle), not {type(p).__name__}"
        )
    speed = _real("v", v, "m/s")
    if not isinstance(rider, bool):
        raise ArgumentTypeError(f"rider = {short_repr(rider)}: must be True or False")
    yaml = _import_yaml()
    path = Path(path)
    if path.suffix.lower() not in (".yml", ".yaml"):
        raise ArgumentError(
            f"path = {short_repr(str(path))}: a YAML set must end in .yml or .yaml (a file ending in "
            f"{path.suffix or 'nothing'} would not be read back as YAML)"
        )
    from . import __version__

    data = {
        "parameterization": "Meijaard2007",
        "parameters": path.stem,
        "rider": rider,
        "description": (
            f"Written by bikelib {__version__}: the 26 parameters of the benchmark "
            "bicycle of Meijaard et al. (2007), SI units, and the speed v [m/s]."
        ),
        "values": {**p.to_dict(), "v": speed},
    }
    path.write_text(yaml.safe_dump(data, sort_keys=False, default_flow_style=False), encoding="utf-8")
    return path


# -- reading ----------------------------------------------------------------------


def _to_parameters(values: Mapping[str, object], triangle_tolerance: float) -> BenchmarkParameters:
    """The 26 parameters of ``values``, once its BicycleParameters keys are checked."""
    foreign = {k: values[k] for k in BICYCLEPARAMETERS_KEYS if k in values}
    rest = {k: v for k, v in values.items() if k not in foreign}
    p = BenchmarkParameters.from_dict(rest, triangle_tolerance=triangle_tolerance)
    if "v" in foreign:
        _real("v", foreign.pop("v"), "m/s")
    for key, raw in foreign.items():
        rule = _REDUNDANT[key]
        value = _real(key, raw, rule.unit)
        expected, scale = rule.expected(p), abs(rule.scale(p))
        if not abs(value - expected) <= REDUNDANT_RTOL * scale:
            fields = {"expected": expected, "scale": scale, "rtol": REDUNDANT_RTOL}
            raise ArgumentError(
                f"{key} = {short_repr(value)} [{rule.unit}] breaks an assumption of the benchmark model: "
                f"{rule.assumption.format(**fields)} {rule.tolerance.format(**fields)}"
            )
    return p


def _real(name: str, value: object, unit: str) -> float:
    """The nominal value of ``value`` as a float, refused unless it is a finite real number."""
    nominal = getattr(value, "nominal_value", value)
    if isinstance(nominal, bool) or not isinstance(nominal, numbers.Real):
        raise ArgumentTypeError(
            f"{name} = {short_repr(value)}: must be a real number [{unit}], not {type(nominal).__name__}"
        )
    if not math.isfinite(nominal):
        raise ArgumentError(f"{name} = {short_repr(value)}: must be finite [{unit}]")
    return float(nominal)


def _read(source: object) -> tuple[Mapping[str, object], str | None]:
    """The key-value pairs of ``source`` and, for a file, its name for the messages."""
    if isinstance(source, (str, os.PathLike)):
        path = Path(source)
        suffix = path.suffix.lower()
        if suffix in (".yml", ".yaml"):
            return _read_yaml(path), path.name
        if suffix == ".txt":
            return _read_text(path), path.name
        raise ArgumentError(
            f"source = {str(source)!r}: a BicycleParameters file is a YAML set (.yml, .yaml) "
            "or a <Name>Benchmark.txt file"
        )
    if isinstance(source, Mapping):
        return _parameter_set(source, "source"), None
    parameters = getattr(source, "parameters", None)
    if isinstance(parameters, Mapping):
        return _parameter_set(parameters, f"{type(source).__name__}.parameters"), None
    raise ArgumentTypeError(
        f"source = {short_repr(source)}: expected a dict of parameters, an object with a "
        "'parameters' dict (a BicycleParameters Bicycle or parameter set), or the "
        "path of a .yml/.yaml or <Name>Benchmark.txt file"
    )


def _parameter_set(mapping: Mapping[str, object], where: str) -> dict[str, object]:
    """The flat parameter dict inside ``mapping``: itself, its ``values`` or its ``Benchmark`` set."""
    for key in ("values", "Benchmark"):
        inner = mapping.get(key)
        if isinstance(inner, Mapping):
            extra = (
                [k for k in mapping if k != "values" and k not in _YAML_METADATA] if key == "values" else []
            )
            if extra:  # a parameter beside the set would be dropped in silence
                raise ArgumentError(
                    f"{where}: unknown key(s) {', '.join(map(short_repr, extra))} beside 'values' "
                    f"(expected {', '.join(_YAML_METADATA)}); put the parameters inside 'values'"
                )
            return dict(inner)
    if mapping and all(isinstance(v, Mapping) for v in mapping.values()):
        raise ArgumentError(
            f"{where} holds the sets {', '.join(map(repr, mapping))} but no 'Benchmark' set: "
            "compute the benchmark parameters in BicycleParameters first"
        )
    return dict(mapping)


def _import_yaml() -> types.ModuleType:
    """PyYAML, imported only when a YAML file is read or written."""
    try:
        import yaml
    except ImportError as err:
        raise ImportError(
            "reading or writing BicycleParameters' YAML sets needs the package PyYAML: "
            "pip install pyyaml (or pip install bikelib[io])"
        ) from err
    return yaml


def _read_yaml(path: Path) -> dict[str, object]:
    """A YAML set: flat, or parameters under ``values:`` beside metadata."""
    yaml = _import_yaml()
    text = _file_text(path)
    try:
        data = yaml.load(text, Loader=_strict_loader(yaml))  # noqa: S506 (a SafeLoader, stricter)
    except yaml.YAMLError as err:
        raise ArgumentError(f"{path.name}: not valid YAML: {err}") from None
    if not isinstance(data, Mapping):
        raise ArgumentError(
            f"{path.name}: a parameter set is a mapping of names to values, not {type(data).__name__}"
        )
    if "values" in data:
        if not isinstance(data["values"], Mapping):
            raise ArgumentError(f"{path.name}: 'values' must be a mapping of names to values")
        kind = data.get("parameterization")
        if kind is not None and str(kind).lower() not in _BENCHMARK_PARAMETERIZATIONS:
            raise ArgumentError(
                f"{path.name}: parameterization = {short_repr(kind)}: only the benchmark's "
                "('benchmark' or 'Meijaard2007') can be read; convert the set to it in "
                "BicycleParameters first"
            )
        extra = [k for k in data if k != "values" and k not in _YAML_METADATA]
        if extra:
            raise ArgumentError(
                f"{path.name}: unknown top-level key(s) {', '.join(map(repr, extra))} beside 'values' "
                f"(expected {', '.join(_YAML_METADATA)})"
            )
        data = data["values"]
    # PyYAML follows YAML 1.1, which reads an exponent without a dot (1e-3) as a string.
    return {str(k): _yaml_number(v) for k, v in data.items()}


def _file_text(path: Path) -> str:
    """The text of a parameter file: at most :data:`MAX_FILE_BYTES`, UTF-8 with or without a
    byte-order mark; anything else is refused, naming the file."""
    size = path.stat().st_size
    if size > MAX_FILE_BYTES:
        raise ArgumentError(
            f"{path.name} has {size} bytes: a parameter set has at most MAX_FILE_BYTES = {MAX_FILE_BYTES}"
        )
    data = path.read_bytes()
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        raise ArgumentError(
            f"{path.name}: not UTF-8 text (byte {err.start} is {data[err.start]:#04x}); save it as UTF-8"
        ) from None


#: YAML 1.2's decimal numbers: the only plain scalars read as numbers (YAML 1.1, PyYAML's
#: default, also reads 1:25 as 85 in base 60, and 010 as octal).
_YAML_FLOAT = (
    r"^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$|^[-+]?\.(inf|Inf|INF)$|^\.(nan|NaN|NAN)$"
)
_YAML_INT = r"^[-+]?[0-9]+$"


@functools.cache
def _strict_loader(yaml: types.ModuleType) -> type:
    """PyYAML's SafeLoader, read as a careful tool reads a parameter set: a key given twice in
    a mapping is refused (as the .txt reader refuses a name twice), and only decimal numbers are
    numbers."""
    import re

    safe: Any = yaml.SafeLoader  # yaml is the module PyYAML, imported when needed

    class StrictLoader(safe):
        def construct_mapping(self, node: Any, deep: bool = False) -> dict[Any, Any]:
            seen: set[object] = set()
            for key_node, _ in node.value:
                key = self.construct_object(key_node, deep=deep)
                if key in seen:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"{short_repr(key)} is given a second time", key_node.start_mark
                    )
                seen.add(key)
            return super().construct_mapping(node, deep=deep)

    numbers = ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float")
    StrictLoader.yaml_implicit_resolvers = {
        first: [(tag, regexp) for tag, regexp in resolvers if tag not in numbers]
        for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
    }
    StrictLoader.add_implicit_resolver(numbers[1], re.compile(_YAML_FLOAT), list("-+0123456789."))
    StrictLoader.add_implicit_resolver(numbers[0], re.compile(_YAML_INT), list("-+0123456789"))
    return StrictLoader


def _yaml_number(value: object) -> object:
    """``value``, or the float a YAML 1.1 string like ``'1e-3'`` spells."""
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return value
    return value


def _read_text(path: Path) -> dict[str, float]:
    """A ``<Name>Benchmark.txt`` file: ``name = value[+/-uncertainty][, value...]`` per line."""
    values: dict[str, float] = {}
    for number, line in enumerate(_file_text(path).splitlines(), start=1):
        content = line.split("#", 1)[0].strip()
        if not content:
            continue
        name, equals, rhs = (part.strip() for part in content.partition("="))
        where = f"{path.name}, line {number}"
        if not equals or not name or not rhs:
            raise ArgumentError(
                f"{where}: {short_repr(line.strip())} is not of the form 'name = value+/-uncertainty'"
            )
        if name in values:
            raise ArgumentError(f"{where}: {name!r} is given a second time")
        nominals = [_nominal_from_text(item.strip(), f"{where} ({name})") for item in rhs.split(",")]
        values[name] = sum(nominals) / len(nominals)
    return values


def _nominal_from_text(text: str, where: str) -> float:
    """The nominal value of ``'0.08+/-0.001'``, ``'0.08±0.001'`` or ``'0.08'``."""
    parts = text.replace("±", "+/-").split("+/-")
    try:
        if len(parts) > 2:
            raise ValueError
        nominal = float(parts[0])
        if len(parts) == 2:
            float(parts[1])
    except ValueError:
        raise ArgumentError(
            f"{where}: {short_repr(text)} is not a number nor 'value+/-uncertainty'"
        ) from None
    return nominal
