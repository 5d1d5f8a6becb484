"""The 26 parameters of the benchmark bicycle and their physical validation.

The names follow Meijaard, Papadopoulos, Ruina & Schwab (2007) and the
``BicycleParameters`` package: ``w, c, lam, g`` for the whole bicycle, then the
rear wheel (R), the rear frame with the rider (B), the front frame, i.e.
handlebar and fork (H), and the front wheel (F). All values are SI units.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import numbers
import sys
from collections.abc import Callable, Iterable, Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .errors import ArgumentError, ArgumentTypeError, NotPhysicalError
from .i18n import N_
from .i18n import translate as _
from .validation import as_real_array, check_batch_size, short_repr

__all__ = [
    "BenchmarkParameters",
    "ParameterBatch",
    "Bicycle",
    "benchmark",
    "check_physical",
    "check_bicycle",
    "principal_moments",
    "PARAMETER_NAMES",
    "BODY_NAMES",
    "POSITIVE_NAMES",
    "PHYSICAL_RULES",
    "NONNEGATIVE_NAMES",
    "ZERO_MEANS",
    "two_mass_skate",
    "with_rear_load",
]

#: Keys of BicycleParameters' benchmark sets that are not benchmark parameters:
#: redundant ones (checked by :func:`bikelib.io.from_bicycleparameters`) and
#: the speed ``v``. ``from_dict`` names them and points to ``bikelib.io``.
BICYCLEPARAMETERS_KEYS = ("IRzz", "IFzz", "yB", "yH", "v")

#: Parameters that must be positive (the wheelbase, gravity and the masses of the frames).
POSITIVE_NAMES = ("w", "g", "mB", "mH")

#: The wheels' radii and masses, which may also be zero. A wheel of zero
#: radius is a skate, which does not spin (its spin inertia must be zero too);
#: a wheel of zero mass has no inertia. The two-mass-skate bicycle
#: (:func:`two_mass_skate`) has both.
NONNEGATIVE_NAMES = ("rR", "rF", "mR", "mF")

#: What a zero of each of :data:`NONNEGATIVE_NAMES` means (for the messages of :func:`check_physical`).
ZERO_MEANS = {
    "rR": "a skate, which does not spin",
    "rF": "a skate, which does not spin",
    "mR": "a massless wheel",
    "mF": "a massless wheel",
}

#: The physical rules of :func:`check_physical` by the name that
#: :class:`bikelib.errors.NotPhysicalError` carries as ``rule`` (and the site's
#: JavaScript reports too), each with what it asks, in words.
PHYSICAL_RULES = {
    "finite": "every parameter is a finite number",
    "positive": "the wheelbase, gravity and the masses of the two frames are positive",
    "nonnegative": "the wheels' radii and masses are positive or zero",
    "steer_tilt": "the steer axis tilt lies in (-pi/2, pi/2)",
    "above_ground": "the centres of mass of the two frames are above the ground",
    "skate": "a wheel of zero radius (a skate) does not spin: its spin inertia is zero",
    "massless": "a wheel of zero mass has no inertia",
    "semidefinite": "every inertia tensor is positive semi-definite",
    "triangle": "every body's principal moments of inertia obey the triangle inequality",
}

#: The four bodies of the model by their letters, as messages and figures name them.
BODY_NAMES = {
    "R": "rear wheel",
    "B": "rear frame and rider",
    "H": "front frame (handlebar and fork)",
    "F": "front wheel",
}


def _param(unit: str, symbol: str, description: str) -> Any:
    """A dataclass field carrying the unit, LaTeX symbol and description.

    Typed ``Any`` like :func:`dataclasses.field` itself: in the class body the
    field stands for the value of its annotation.
    """
    return dataclasses.field(metadata={"unit": unit, "symbol": symbol, "description": description})


@dataclasses.dataclass(frozen=True)
class BenchmarkParameters:
    r"""The 26 parameters of the linear Carvallo-Whipple bicycle (SI units).

    Instances are immutable and validated on construction: a bicycle that is
    not physical raises a :class:`ValueError` that names the parameter, its
    value and the rule it breaks.

    The parameters come body by body, after the four of the whole bicycle:
    the rear wheel R, the rear frame with the rider B, the front frame H
    (handlebar and fork) and the front wheel F. Positions are those of the
    centres of mass in the benchmark's axes, ``x`` forward of the rear
    contact point and ``z`` down (so a height above the ground is negative);
    each body's inertia is taken about its own centre of mass, and a wheel's
    about a diameter (``xx``) and about its axle (``yy``).

    Parameters
    ----------
    w
        Wheelbase [m].
    c
        Trail [m].
    lam
        Steer axis tilt (from the vertical) [rad].
    g
        Gravitational acceleration [m/s^2].
    rR
        Rear wheel radius [m].
    mR
        Rear wheel mass [kg].
    IRxx
        Rear wheel moment of inertia about a diameter [kg m^2].
    IRyy
        Rear wheel moment of inertia about the axle [kg m^2].
    xB
        Rear frame centre of mass, forward of the rear contact [m].
    zB
        Rear frame centre of mass, height (negative up) [m].
    mB
        Rear frame (with rider) mass [kg].
    IBxx
        Rear frame moment of inertia about x [kg m^2].
    IByy
        Rear frame moment of inertia about y [kg m^2].
    IBzz
        Rear frame moment of inertia about z [kg m^2].
    IBxz
        Rear frame product of inertia xz [kg m^2].
    xH
        Front frame centre of mass, forward of the rear contact [m].
    zH
        Front frame centre of mass, height (negative up) [m].
    mH
        Front frame (handlebar and fork) mass [kg].
    IHxx
        Front frame moment of inertia about x [kg m^2].
    IHyy
        Front frame moment of inertia about y [kg m^2].
    IHzz
        Front frame moment of inertia about z [kg m^2].
    IHxz
        Front frame product of inertia xz [kg m^2].
    rF
        Front wheel radius [m].
    mF
        Front wheel mass [kg].
    IFxx
        Front wheel moment of inertia about a diameter [kg m^2].
    IFyy
        Front wheel moment of inertia about the axle [kg m^2].
    triangle_tolerance
        Keyword only, not one of the 26 parameters (it is left out of
        :meth:`to_dict` and of comparisons). Measured bicycles can break the
        triangle inequality of principal moments of inertia by a few percent
        through measurement error. With ``triangle_tolerance=0.05`` a largest
        principal moment up to 5 % above the sum of the other two is accepted
        knowingly, and ``math.inf`` accepts any excess (two of BicycleParameters'
        published sets need it); the default ``0.0`` accepts none.

    Raises
    ------
    ValueError
        If a value is not finite, the wheelbase, gravity or a frame's mass is
        not positive, a wheel's mass or radius is negative, ``lam`` lies
        outside (-pi/2, pi/2), an inertia tensor is not positive
        semi-definite, or its principal moments break the triangle
        inequality by more than ``triangle_tolerance``, a wheel of zero
        radius has spin inertia or a wheel of zero mass has inertia (the
        rules of :func:`check_physical`). Point masses (zero inertia) and
        massless skates for wheels (zero mass, radius and inertia) are
        accepted: :func:`two_mass_skate` is such a bicycle.

    Examples
    --------
    >>> p = benchmark()
    >>> p.w, p.mB
    (1.02, 85.0)
    >>> p.replace(mB=50.0).mB
    50.0
    >>> p.replace(mR=-2.0)
    Traceback (most recent call last):
    ...
    bikelib.errors.NotPhysicalError: mR = -2.0 [kg]: rear wheel mass must be positive or zero (zero: a massless wheel)
    """

    w: float = _param("m", "w", N_("wheelbase"))
    c: float = _param("m", "c", N_("trail"))
    lam: float = _param("rad", r"\lambda", N_("steer axis tilt (from the vertical)"))
    g: float = _param("m/s^2", "g", N_("gravitational acceleration"))
    rR: float = _param("m", "r_R", N_("rear wheel radius"))
    mR: float = _param("kg", "m_R", N_("rear wheel mass"))
    IRxx: float = _param("kg m^2", "I_{Rxx}", N_("rear wheel moment of inertia about a diameter"))
    IRyy: float = _param("kg m^2", "I_{Ryy}", N_("rear wheel moment of inertia about the axle"))
    xB: float = _param("m", "x_B", N_("rear frame centre of mass, forward of the rear contact"))
    zB: float = _param("m", "z_B", N_("rear frame centre of mass, height (negative up)"))
    mB: float = _param("kg", "m_B", N_("rear frame (with rider) mass"))
    IBxx: float = _param("kg m^2", "I_{Bxx}", N_("rear frame moment of inertia about x"))
    IByy: float = _param("kg m^2", "I_{Byy}", N_("rear frame moment of inertia about y"))
    IBzz: float = _param("kg m^2", "I_{Bzz}", N_("rear frame moment of inertia about z"))
    IBxz: float = _param("kg m^2", "I_{Bxz}", N_("rear frame product of inertia xz"))
    xH: float = _param("m", "x_H", N_("front frame centre of mass, forward of the rear contact"))
    zH: float = _param("m", "z_H", N_("front frame centre of mass, height (negative up)"))
    mH: float = _param("kg", "m_H", N_("front frame (handlebar and fork) mass"))
    IHxx: float = _param("kg m^2", "I_{Hxx}", N_("front frame moment of inertia about x"))
    IHyy: float = _param("kg m^2", "I_{Hyy}", N_("front frame moment of inertia about y"))
    IHzz: float = _param("kg m^2", "I_{Hzz}", N_("front frame moment of inertia about z"))
    IHxz: float = _param("kg m^2", "I_{Hxz}", N_("front frame product of inertia xz"))
    rF: float = _param("m", "r_F", N_("front wheel radius"))
    mF: float = _param("kg", "m_F", N_("front wheel mass"))
    IFxx: float = _param("kg m^2", "I_{Fxx}", N_("front wheel moment of inertia about a diameter"))
    IFyy: float = _param("kg m^2", "I_{Fyy}", N_("front wheel moment of inertia about the axle"))
    triangle_tolerance: float = dataclasses.field(default=0.0, kw_only=True, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name in PARAMETER_NAMES:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise ArgumentTypeError(
                    f"{name} = {short_repr(value)}: must be a real number, not {type(value).__name__}"
                )
            try:  # plain floats, so that arithmetic and printing are uniform
                object.__setattr__(self, name, float(value))
            except OverflowError:  # an integer beyond floating point, such as 10**400
                raise NotPhysicalError(
                    f"{name} = {short_repr(value)}: must be finite (it is beyond floating point, "
                    f"{sys.float_info.max:.3g})",
                    name,
                    "finite",
                ) from None
        check_physical(self.to_dict(), self.triangle_tolerance)

    def principal_moments(self, body: str) -> tuple[float, float, float]:
        """Principal moments of inertia of one body, ascending [kg m^2].

        Parameters
        ----------
        body
            One of ``"R"``, ``"B"``, ``"H"``, ``"F"``.

        Returns
        -------
        tuple of float
            The three principal moments, smallest first [kg m^2].

        Raises
        ------
        ValueError
            If ``body`` is not one of the four.

        Examples
        --------
        >>> [round(i, 6) for i in benchmark().principal_moments("B")]
        [2.0, 10.0, 11.0]
        """
        if body not in BODY_NAMES:
            raise ArgumentError(f"body = {body!r}: must be one of {list(BODY_NAMES)}")
        small, middle, large = principal_moments(self.to_dict(), body)
        return float(small), float(middle), float(large)

    def vary(self, **values: ArrayLike) -> ParameterBatch:
        """A batch of bicycles: this one with some parameters replaced by arrays.

        Every bicycle of the batch is held to the rules of a single bicycle.

        Parameters
        ----------
        **values
            Parameter names with their values, numbers or arrays in the
            parameter's SI unit, which broadcast together; the other
            parameters keep this bicycle's values.

        Returns
        -------
        ParameterBatch
            Of the broadcast shape of the values, with this bicycle's
            ``triangle_tolerance``.

        Raises
        ------
        ValueError
            If a name is not a parameter, or a bicycle of the batch is not
            physical (:func:`check_physical`).

        Examples
        --------
        >>> batch = benchmark().vary(mB=[50.0, 85.0, 180.0])
        >>> batch.shape, batch.mB.tolist()
        ((3,), [50.0, 85.0, 180.0])
        """
        return ParameterBatch({**self.to_dict(), **values}, triangle_tolerance=self.triangle_tolerance)

    # -- metadata -------------------------------------------------------------
    @staticmethod
    def _meta(name: str) -> Mapping[str, str]:
        try:
            return _FIELDS[name].metadata
        except KeyError:
            raise ArgumentError(
                f"name = {name!r}: not a benchmark parameter; expected one of {', '.join(PARAMETER_NAMES)}"
            ) from None

    @classmethod
    def unit(cls, name: str) -> str:
        """SI unit of a parameter, e.g. ``"kg m^2"``.

        Parameters
        ----------
        name
            A parameter name, one of :data:`PARAMETER_NAMES`.

        Returns
        -------
        str
            The unit as plain text (``"m"``, ``"rad"``, ``"m/s^2"``, ...).

        Raises
        ------
        ValueError
            If ``name`` is not a benchmark parameter.

        Examples
        --------
        >>> BenchmarkParameters.unit("IBxz")
        'kg m^2'
        """
        return cls._meta(name)["unit"]

    @classmethod
    def symbol(cls, name: str) -> str:
        r"""LaTeX symbol of a parameter.

        Parameters
        ----------
        name
            A parameter name, one of :data:`PARAMETER_NAMES`.

        Returns
        -------
        str
            The symbol in LaTeX, without dollars (``"I_{Bxz}"``).

        Raises
        ------
        ValueError
            If ``name`` is not a benchmark parameter.

        Examples
        --------
        >>> BenchmarkParameters.symbol("lam")
        '\\lambda'
        """
        return cls._meta(name)["symbol"]

    @classmethod
    def description(cls, name: str, language: str | None = None) -> str:
        """Plain-language description of a parameter, in the reader's language.

        Parameters
        ----------
        name
            A parameter name, one of :data:`PARAMETER_NAMES`.
        language
            One of :data:`bikelib.i18n.LANGUAGES`, or ``None`` for :func:`bikelib.i18n.language`.

        Returns
        -------
        str
            The description, lower case, without its unit.

        Raises
        ------
        ValueError
            If ``name`` is not a benchmark parameter.

        Examples
        --------
        >>> BenchmarkParameters.description("c", "en"), BenchmarkParameters.description("c", "pt_BR")
        ('trail', 'trilha')
        >>> BenchmarkParameters.description("v")  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        bikelib.errors.ArgumentError: name = 'v': not a benchmark parameter; expected one of w, c, lam, g, rR, ...
        """
        return _(cls._meta(name)["description"], language)

    # -- conversion -------------------------------------------------------------
    @classmethod
    def from_dict(
        cls, values: Mapping[str, object], *, triangle_tolerance: float = 0.0
    ) -> BenchmarkParameters:
        """Build from a plain dict keyed by the 26 parameter names.

        Values may be numbers or objects with a ``nominal_value`` (the
        ``uncertainties`` floats that BicycleParameters returns). Unknown and
        missing keys are refused by name, so a typo cannot pass silently. The
        keys that BicycleParameters adds (``IRzz``, ``IFzz``, ``yB``, ``yH``,
        ``v``) are refused too, with a pointer to
        ``bikelib.io.from_bicycleparameters``, which checks them.

        Parameters
        ----------
        values
            The 26 parameters by name [SI units].
        triangle_tolerance
            Keyword only, as for :class:`BenchmarkParameters`.

        Returns
        -------
        BenchmarkParameters
            The bicycle, validated.

        Raises
        ------
        TypeError
            If ``values`` is not a mapping, or a value not a real number.
        ValueError
            If a key is unknown or missing, or the bicycle is not physical.

        Examples
        --------
        >>> d = benchmark().to_dict()
        >>> BenchmarkParameters.from_dict(d) == benchmark()
        True
        >>> d["mb"] = d.pop("mB")
        >>> BenchmarkParameters.from_dict(d)
        Traceback (most recent call last):
        ...
        bikelib.errors.ArgumentError: unknown parameter(s) 'mb' (did you mean 'mB'?); missing parameter(s) 'mB'
        >>> BenchmarkParameters.from_dict(benchmark().to_dict() | {"IRzz": 0.0603})
        Traceback (most recent call last):
        ...
        bikelib.errors.ArgumentError: 'IRzz' is a key of BicycleParameters, not a benchmark parameter: read such a set with bikelib.io.from_bicycleparameters, which checks it
        """
        if not isinstance(values, Mapping):
            raise ArgumentTypeError(
                f"values = {values!r}: must be a mapping (a dict) of parameter names to values"
            )
        foreign: list[str] = []
        if any(k not in _FIELDS for k in values):
            foreign = [k for k in values if k in BICYCLEPARAMETERS_KEYS]
        unknown = _unknown_names(k for k in values if k not in foreign)
        missing = [k for k in PARAMETER_NAMES if k not in values]
        problems = [unknown] if unknown else []
        if foreign:
            one = len(foreign) == 1
            problems.insert(
                0,
                (
                    f"{', '.join(map(repr, foreign))} {'is a key' if one else 'are keys'} of "
                    f"BicycleParameters, not {'a benchmark parameter' if one else 'benchmark parameters'}: "
                    "read such a set with bikelib.io.from_bicycleparameters, "
                    f"which checks {'it' if one else 'them'}"
                ),
            )
        if missing:
            problems.append("missing parameter(s) " + ", ".join(map(repr, missing)))
        if problems:
            raise ArgumentError("; ".join(problems))
        plain = {k: getattr(v, "nominal_value", v) for k, v in values.items()}
        return cls(**plain, triangle_tolerance=triangle_tolerance)  # type: ignore[arg-type]  # checked there

    def to_dict(self) -> dict[str, float]:
        """The 26 parameters as a plain dict, in the benchmark's order.

        Returns
        -------
        dict
            Parameter name to value, floats [SI units]; ``triangle_tolerance``
            is not among them.

        Examples
        --------
        >>> list(benchmark().to_dict())[:4]
        ['w', 'c', 'lam', 'g']
        """
        return {name: getattr(self, name) for name in PARAMETER_NAMES}

    def replace(self, **changes: float) -> BenchmarkParameters:
        """A copy with some parameters changed (validated like a new one).

        Like :meth:`from_dict`, it takes numbers or objects with a
        ``nominal_value`` (``uncertainties`` floats), whose nominal value is
        used.

        Parameters
        ----------
        **changes
            Parameter names with their new values [SI units].

        Returns
        -------
        BenchmarkParameters
            The new bicycle (with this one's ``triangle_tolerance``).

        Raises
        ------
        TypeError
            If a value is not a real number.
        ValueError
            If a name is not a parameter, or the new bicycle is not physical.

        Examples
        --------
        >>> benchmark().replace(c=0.1).c
        0.1
        >>> benchmark().replace(mb=50.0)
        Traceback (most recent call last):
        ...
        bikelib.errors.ArgumentError: unknown parameter(s) 'mb' (did you mean 'mB'?); expected some of w, c, lam, g, rR, mR, IRxx, IRyy, xB, zB, mB, IBxx, IByy, IBzz, IBxz, xH, zH, mH, IHxx, IHyy, IHzz, IHxz, rF, mF, IFxx, IFyy
        """
        unknown = _unknown_names(changes)
        if unknown:
            raise ArgumentError(f"{unknown}; expected some of {', '.join(PARAMETER_NAMES)}")
        return dataclasses.replace(self, **{k: getattr(v, "nominal_value", v) for k, v in changes.items()})

    def _repr_html_(self) -> str:
        """An HTML table (symbol, value, unit, description) for notebooks."""
        rows = "".join(
            f"<tr><td>{name}</td><td>\\({self.symbol(name)}\\)</td>"
            f"<td>{getattr(self, name):.6g}</td><td>{self.unit(name)}</td>"
            f"<td>{self.description(name)}</td></tr>"
            for name in PARAMETER_NAMES
        )
        head = "".join(f"<th>{_(word)}</th>" for word in (N_("name"), N_("symbol"), N_("value"), N_("unit")))
        return (
            f"<table><thead><tr>{head}<th>{_('description')}</th></tr></thead><tbody>{rows}</tbody></table>"
        )


def _unknown_names(keys: Iterable[object]) -> str:
    """``"unknown parameter(s) 'x' (did you mean 'X'?), ..."``, or ``""`` if all are known."""
    lower = {n.lower(): n for n in PARAMETER_NAMES}
    described = []
    for key in keys:
        if key in _FIELDS:
            continue
        close = difflib.get_close_matches(str(key).lower(), lower, n=1)
        hint = f" (did you mean {lower[close[0]]!r}?)" if close else ""
        if key in BICYCLEPARAMETERS_KEYS:
            hint = " (a key of BicycleParameters: read its sets with bikelib.io.from_bicycleparameters)"
        described.append(f"{key!r}{hint}")
    return "unknown parameter(s) " + ", ".join(described) if described else ""


_FIELDS = {f.name: f for f in dataclasses.fields(BenchmarkParameters) if f.name != "triangle_tolerance"}
#: The 26 parameter names, in the benchmark's order.
PARAMETER_NAMES: tuple[str, ...] = tuple(_FIELDS)


def _inertia_components(
    values: Mapping[str, ArrayLike], body: str
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(Ixx, Iyy, Izz, Ixz) of one body as float arrays; wheels are axisymmetric (Izz = Ixx, Ixz = 0)."""
    if body in "RF":
        ixx = np.asarray(values[f"I{body}xx"], dtype=float)
        return ixx, np.asarray(values[f"I{body}yy"], dtype=float), ixx, 0.0 * ixx
    ixx, iyy, izz, ixz = (np.asarray(values[f"I{body}{k}"], dtype=float) for k in ("xx", "yy", "zz", "xz"))
    return ixx, iyy, izz, ixz


def principal_moments(values: Mapping[str, ArrayLike], body: str) -> np.ndarray:
    """Principal moments of inertia of one body, ascending along the last axis [kg m^2].

    Parameters
    ----------
    values
        Parameter name to value or array (a bicycle's ``to_dict()``, or a batch).
    body
        One of ``"R"``, ``"B"``, ``"H"``, ``"F"``.

    Returns
    -------
    numpy.ndarray
        Shape ``S + (3,)`` for values of broadcast shape ``S``: the three
        principal moments, smallest first [kg m^2].

    Examples
    --------
    >>> principal_moments(benchmark().to_dict(), "B").round(6).tolist()
    [2.0, 10.0, 11.0]
    """
    ixx, iyy, izz, ixz = _inertia_components(values, body)
    mean, radius = 0.5 * (ixx + izz), np.hypot(0.5 * (ixx - izz), ixz)
    return np.sort(np.stack(np.broadcast_arrays(mean - radius, iyy, mean + radius), axis=-1), axis=-1)


def _first_failure(mask: np.ndarray, shape: tuple[int, ...]) -> tuple[int, ...] | None:
    """Index of the first True of ``mask`` broadcast to ``shape``, or None."""
    mask = np.broadcast_to(mask, shape)
    if not mask.any():
        return None
    return tuple(int(i) for i in np.unravel_index(int(np.argmax(mask)), shape))


def check_physical(values: Mapping[str, ArrayLike], triangle_tolerance: float = 0.0) -> None:
    """Raise NotPhysicalError (a ValueError) if a bicycle (or any bicycle of a batch) is not physical.

    The one copy of the physical rules, for :class:`BenchmarkParameters` and
    :class:`ParameterBatch` alike:

    - every value finite;
    - the wheelbase, gravity and the masses of the two frames positive
      (:data:`POSITIVE_NAMES`); the wheels' radii and masses positive or zero
      (:data:`NONNEGATIVE_NAMES`);
    - ``lam`` in (-pi/2, pi/2), the centres of mass of the frames above the
      ground (``zB, zH < 0``);
    - a wheel of zero radius (a skate) does not spin, so its spin inertia
      ``I*yy`` is zero; a wheel of zero mass has no inertia;
    - every inertia tensor positive semi-definite (zero for a point mass),
      its principal moments within the triangle inequality (within
      ``triangle_tolerance``; the largest at most the sum of the other two).

    The message names the parameter (with the index of the first offending
    bicycle of a batch), its value and the rule.

    Parameters
    ----------
    values
        The 26 parameters by name, numbers or arrays that broadcast together.
    triangle_tolerance
        Accepted relative excess of the largest principal moment, a real
        number >= 0; ``math.inf`` accepts any excess (the rule is not applied),
        for a published set that breaks it and is reproduced knowingly.

    Raises
    ------
    bikelib.errors.NotPhysicalError
        Naming the first rule broken (its ``parameter`` and ``rule``, a key
        of :data:`PHYSICAL_RULES`).
    bikelib.errors.ArgumentError
        If the arrays do not broadcast together, or make a batch of more than
        :data:`bikelib.validation.MAX_BATCH` bicycles (before any rule is checked).
    TypeError
        If ``triangle_tolerance`` is not a real number.

    Examples
    --------
    >>> d = benchmark().to_dict()
    >>> check_physical({**d, "mB": [50.0, -1.0]})
    Traceback (most recent call last):
    ...
    bikelib.errors.NotPhysicalError: mB[1] = -1.0 [kg]: rear frame (with rider) mass must be positive
    >>> check_physical(two_mass_skate().to_dict())  # point masses on skates: accepted
    >>> check_physical({**d, "rF": 0.0})
    Traceback (most recent call last):
    ...
    bikelib.errors.NotPhysicalError: rF = 0.0 [m]: a front wheel of zero radius is a skate, which does not spin, so its spin inertia IFyy must be zero too, not 0.28 [kg m^2]
    """
    tol = triangle_tolerance
    if isinstance(tol, bool) or not isinstance(tol, numbers.Real):
        raise ArgumentTypeError(
            f"triangle_tolerance = {tol!r}: must be a real number >= 0 (math.inf accepts any excess), "
            f"not {type(tol).__name__}"
        )
    if not tol >= 0.0:  # nan too
        raise ArgumentError(f"triangle_tolerance = {tol!r}: must be >= 0 (math.inf accepts any excess)")
    arrays = {name: np.asarray(values[name], dtype=float) for name in PARAMETER_NAMES}
    try:
        shape = np.broadcast_shapes(*(a.shape for a in arrays.values()))
    except ValueError:
        shapes = {n: a.shape for n, a in arrays.items() if a.shape}
        raise ArgumentError(f"parameter arrays of shapes {shapes} do not broadcast together") from None
    check_batch_size(shape, "values", "bicycles")  # before any rule is checked on it

    def where(index: tuple[int, ...]) -> str:
        return f"[{', '.join(map(str, index))}]" if shape else ""

    def at(value: ArrayLike, index: tuple[int, ...]) -> float:
        return float(np.broadcast_to(value, shape)[index])

    def refuse(
        kind: str,
        name: str,
        mask: np.ndarray,
        rule: str | Callable[[tuple[int, ...]], str],
        value: np.ndarray | None = None,
    ) -> None:
        """Raise for the first bicycle where ``mask`` holds; ``rule(index)`` may depend on it."""
        index = _first_failure(mask, shape)
        if index is None:
            return
        shown = at(arrays[name] if value is None else value, index)
        text = rule(index) if callable(rule) else rule
        raise NotPhysicalError(f"{name}{where(index)} = {shown!r}{text}", name, kind)

    def meta(name: str) -> tuple[str, str]:
        return _FIELDS[name].metadata["unit"], _FIELDS[name].metadata["description"]

    for name, a in arrays.items():
        refuse("finite", name, ~np.isfinite(a), ": must be finite")
    for name in POSITIVE_NAMES:
        unit, description = meta(name)
        refuse("positive", name, arrays[name] <= 0.0, f" [{unit}]: {description} must be positive")
    for name in NONNEGATIVE_NAMES:
        unit, description = meta(name)
        zero = ZERO_MEANS[name]
        refuse(
            "nonnegative",
            name,
            arrays[name] < 0.0,
            f" [{unit}]: {description} must be positive or zero (zero: {zero})",
        )
    refuse(
        "steer_tilt",
        "lam",
        np.abs(arrays["lam"]) >= math.pi / 2,
        " [rad]: steer axis tilt must lie in (-pi/2, pi/2)",
    )
    for name, body_name in (("zB", BODY_NAMES["B"]), ("zH", BODY_NAMES["H"])):
        refuse(
            "above_ground",
            name,
            arrays[name] >= 0.0,
            f" [m]: the centre of mass of the {body_name} must be above "
            f"the ground (z points down, so {name} < 0)",
        )
    for body in "RF":  # the limits of a wheel: a skate (no radius), no mass
        wheel = BODY_NAMES[body]
        spin, diameter = arrays[f"I{body}yy"], arrays[f"I{body}xx"]
        refuse(
            "skate",
            f"r{body}",
            (arrays[f"r{body}"] == 0.0) & (spin != 0.0),
            lambda i, b=body, w=wheel, spin=spin: (
                f" [m]: a {w} of zero radius is a skate, which does not spin, so its spin inertia "
                f"I{b}yy must be zero too, not {at(spin, i)!r} [kg m^2]"
            ),
        )
        refuse(
            "massless",
            f"m{body}",
            (arrays[f"m{body}"] == 0.0) & ((spin != 0.0) | (diameter != 0.0)),
            lambda i, b=body, w=wheel, spin=spin, diameter=diameter: (
                f" [kg]: a {w} without mass has no inertia, so I{b}xx and I{b}yy must be zero too, "
                f"not {at(diameter, i)!r} and {at(spin, i)!r} [kg m^2]"
            ),
        )
    for body, body_name in BODY_NAMES.items():
        ixx, iyy, izz, ixz = _inertia_components(arrays, body)
        semi_definite = f"the inertia tensor of the {body_name} must be positive semi-definite"
        for key, value in (("xx", ixx), ("yy", iyy), ("zz", izz)):
            param = f"I{body}{key}"
            refuse(
                "semidefinite",
                param if param in arrays else f"I{body}xx",
                value < 0.0,
                f" [kg m^2]: {semi_definite}, so {param} must not be negative",
                value,
            )
        # I_xx I_zz >= I_xz^2, up to round-off (a body in a plane, a rod, has equality);
        # a product beyond the float range is inf, and then not broken
        with np.errstate(over="ignore", invalid="ignore"):
            broken = ixx * izz - ixz**2 < -1e-12 * ixz**2
        if body in "BH" and _first_failure(broken, shape) is not None:
            xz = f"I{body}xz"
            for zero in (f"I{body}xx", f"I{body}zz"):  # name a vanishing moment, the cause
                refuse(
                    "semidefinite",
                    zero,
                    broken & (arrays[zero] == 0.0),
                    lambda i, zero=zero, xz=xz, ixz=ixz, sd=semi_definite: (
                        f" [kg m^2]: {sd}: a zero moment {zero} needs a zero product of "
                        f"inertia, but {xz} = {at(ixz, i)!r}"
                    ),
                )
            refuse(
                "semidefinite",
                xz,
                broken,
                lambda i, b=body, sd=semi_definite, product=ixx * izz: (
                    f" [kg m^2]: {sd}, which needs I{b}xz^2 <= I{b}xx*I{b}zz = {at(product, i):.6g}"
                ),
            )
        if math.isinf(tol):  # accepted knowingly, whatever the excess
            continue
        moments = principal_moments(arrays, body)
        small, middle, large = moments[..., 0], moments[..., 1], moments[..., 2]
        rest = np.maximum(small + middle, 0.0)  # round-off may leave -1e-18 for a point mass
        index = _first_failure(large - rest > tol * rest + 1e-12 * large, shape)
        if index is not None:
            s_, m_, l_ = np.broadcast_to(moments, shape + (3,))[index]
            head = (
                f"{body_name} ({body}){where(index)}: principal moments of inertia "
                f"({s_:.6g}, {m_:.6g}, {l_:.6g}) kg m^2 break the triangle inequality: the largest "
            )
            if s_ + m_ <= 0.0:
                raise NotPhysicalError(
                    head + "is not zero, but the other two are (a body whose moments vanish about "
                    "two axes is a point or a rod, and has none about the third either)",
                    body,
                    "triangle",
                )
            e = float(l_ / (s_ + m_) - 1.0)
            digit = 10.0 ** (math.floor(math.log10(e)) - 2)  # the least that accepts it, in three digits
            enough = math.ceil(e / digit) * digit
            raise NotPhysicalError(
                head + f"exceeds the sum of the other two by {100 * e:.3g} %. If this is measurement error, "
                f"or a published set you reproduce, accept it knowingly with triangle_tolerance = {enough:.3g}",
                body,
                "triangle",
            )


class ParameterBatch:
    """Many bicycles at once: each of the 26 parameters an array, broadcast together.

    Passed wherever a bicycle is (:func:`bikelib.model.canonical_matrices`,
    :func:`bikelib.model.state_matrices`, the batched stable range, ...), it
    gives results of shape ``shape`` (an attribute). Every bicycle of the batch is
    validated by :func:`check_physical`, the rules of a single bicycle.
    Make one with :meth:`BenchmarkParameters.vary`.

    Parameters
    ----------
    values
        The 26 parameters by name (numbers or arrays, in their SI units).
    triangle_tolerance
        As for :class:`BenchmarkParameters`.

    Raises
    ------
    TypeError
        If a value is not real numbers (a string, ``None``, a complex number,
        or a bool, alone or in a list: a single bicycle refuses them too).
    ValueError
        If a value is a ragged nesting of lists, or a bicycle of the batch is
        not physical (:func:`check_physical`).

    Examples
    --------
    >>> batch = ParameterBatch({**benchmark().to_dict(), "c": [0.06, 0.08]})
    >>> batch.shape, batch.c.tolist(), batch.w.shape
    ((2,), [0.06, 0.08], (2,))
    >>> benchmark().vary(mb=[1.0])
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: unknown parameter(s) 'mb' (did you mean 'mB'?)
    """

    __slots__ = ("_values", "shape")
    _values: dict[str, np.ndarray]
    shape: tuple[int, ...]

    def __init__(self, values: Mapping[str, ArrayLike], *, triangle_tolerance: float = 0.0) -> None:
        if not isinstance(values, Mapping):
            raise ArgumentTypeError(f"values = {values!r}: must be a mapping of parameter names to arrays")
        problems = [_unknown_names(values)] if _unknown_names(values) else []
        missing = [k for k in PARAMETER_NAMES if k not in values]
        if missing:
            problems.append("missing parameter(s) " + ", ".join(map(repr, missing)))
        if problems:
            raise ArgumentError("; ".join(problems))
        # real numbers, rectangular, no bools (a single bicycle refuses them too); finite is a physical rule
        values = {name: as_real_array(values[name], name, finite=False) for name in PARAMETER_NAMES}
        check_physical(values, triangle_tolerance)
        arrays = np.broadcast_arrays(*(np.asarray(values[n], dtype=float) for n in PARAMETER_NAMES))
        object.__setattr__(self, "_values", dict(zip(PARAMETER_NAMES, arrays)))
        object.__setattr__(self, "shape", arrays[0].shape)

    def part(self, index: tuple[np.ndarray, ...], shape: tuple[int, ...]) -> ParameterBatch:
        """The bicycles at ``index`` of the batch broadcast to ``shape``: a 1-D batch, not checked again.

        What the batched functions compute in chunks with (their bicycles are
        checked once, in the whole batch).

        Parameters
        ----------
        index
            Integer arrays, one per axis of ``shape`` (``numpy.unravel_index``).
        shape
            A shape that the batch's broadcasts to (the batch's own, or its
            broadcast with the speeds).

        Returns
        -------
        ParameterBatch
            Of shape ``(len(index[0]),)``.

        Examples
        --------
        >>> batch = benchmark().vary(c=[0.06, 0.08, 0.1])
        >>> batch.part((np.array([2, 0]),), batch.shape).c.tolist()
        [0.1, 0.06]
        """
        new = object.__new__(ParameterBatch)
        values = {n: np.broadcast_to(a, shape)[index] for n, a in self._values.items()}
        object.__setattr__(new, "_values", values)
        object.__setattr__(new, "shape", values[PARAMETER_NAMES[0]].shape)
        return new

    def __getattr__(self, name: str) -> np.ndarray:
        try:
            return self._values[name]
        except KeyError:
            raise AttributeError(f"ParameterBatch has no attribute {name!r}") from None

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError("a ParameterBatch is immutable")

    def to_dict(self) -> dict[str, np.ndarray]:
        """The 26 parameters as arrays of shape ``shape``, in the benchmark's order.

        Returns
        -------
        dict
            Parameter name to a float array of shape ``shape`` [SI units] (a
            new dict; the arrays are the batch's own, broadcast views).

        Examples
        --------
        >>> d = benchmark().vary(c=[0.06, 0.08]).to_dict()
        >>> len(d), d["c"].tolist(), d["w"].tolist()
        (26, [0.06, 0.08], [1.02, 1.02])
        """
        return dict(self._values)

    def __repr__(self) -> str:
        varied = (
            [n for n, a in self._values.items() if np.ptp(a) > 0]
            if self.shape and min(self.shape) > 0
            else []
        )
        return f"ParameterBatch(shape={self.shape}, varied={varied})"


#: A bicycle or a batch of bicycles, as the model's batched functions take them.
Bicycle = BenchmarkParameters | ParameterBatch


def check_bicycle(p: object, name: str = "p") -> None:
    """Refuse, with a TypeError naming the argument, anything that is not a bicycle.

    The numeric functions take a :class:`BenchmarkParameters` or a
    :class:`ParameterBatch`; a plain dict is refused with the way to make one.

    Parameters
    ----------
    p
        The object to check.
    name
        The argument's name, for the message.

    Raises
    ------
    TypeError
        If ``p`` is neither a :class:`BenchmarkParameters` nor a
        :class:`ParameterBatch`.

    Examples
    --------
    >>> check_bicycle(benchmark())
    >>> check_bicycle({"w": 1.02})
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentTypeError: p = {'w': 1.02}: must be a BenchmarkParameters or a ParameterBatch; make one from a dict with BenchmarkParameters.from_dict(d)
    """
    if not isinstance(p, (BenchmarkParameters, ParameterBatch)):
        shown = repr(p) if len(repr(p)) <= 80 else repr(p)[:77] + "..."
        raise ArgumentTypeError(
            f"{name} = {shown}: must be a BenchmarkParameters or a ParameterBatch; "
            "make one from a dict with BenchmarkParameters.from_dict(d)"
        )


def benchmark() -> BenchmarkParameters:
    """The benchmark bicycle of Meijaard et al. (2007), Table 1 (thesis Table 1).

    Returns
    -------
    BenchmarkParameters
        The 26 parameters of the benchmark [SI units].

    Examples
    --------
    >>> p = benchmark()
    >>> round(p.lam, 12) == round(math.pi / 10, 12)
    True
    """
    return BenchmarkParameters(
        w=1.02,
        c=0.08,
        lam=math.pi / 10,
        g=9.81,
        rR=0.3,
        mR=2.0,
        IRxx=0.0603,
        IRyy=0.12,
        xB=0.3,
        zB=-0.9,
        mB=85.0,
        IBxx=9.2,
        IByy=11.0,
        IBzz=2.8,
        IBxz=2.4,
        xH=0.9,
        zH=-0.7,
        mH=4.0,
        IHxx=0.05892,
        IHyy=0.06,
        IHzz=0.00708,
        IHxz=-0.00756,
        rF=0.35,
        mF=3.0,
        IFxx=0.1405,
        IFyy=0.28,
    )


def with_rear_load(p: BenchmarkParameters, m: float, x: float, height: float) -> BenchmarkParameters:
    """The bicycle ``p`` with a point mass ``m`` [kg] at ``(x, height)`` [m] fixed to the rear frame.

    The load joins the rear frame: its mass, centre of mass and (by the
    parallel-axis theorem) its inertia about the new centre of mass.

    Parameters
    ----------
    p
        The bicycle.
    m
        Mass of the load [kg].
    x
        Position of the load forward of the rear contact point [m].
    height
        Height of the load above the ground [m].

    Returns
    -------
    BenchmarkParameters
        ``p`` with the rear frame's ``mB``, ``xB``, ``zB`` and inertia
        replaced; the other parameters unchanged.

    Examples
    --------
    A rack load of 20 kg, 60 cm above the rear contact point:

    >>> loaded = with_rear_load(benchmark(), 20.0, 0.0, 0.6)
    >>> loaded.mB == benchmark().mB + 20.0
    True
    >>> bool(loaded.zB > benchmark().zB)  # z points down: 60 cm is below the frame's 90 cm
    True
    """
    check_bicycle(p)
    z = -height  # z points down
    mB = p.mB + m
    xB, zB = (p.mB * p.xB + m * x) / mB, (p.mB * p.zB + m * z) / mB
    # each part's offset from the new centre of mass
    (dx1, dz1), (dx2, dz2) = (p.xB - xB, p.zB - zB), (x - xB, z - zB)
    return p.replace(
        mB=mB,
        xB=xB,
        zB=zB,
        IBxx=p.IBxx + p.mB * dz1**2 + m * dz2**2,
        IByy=p.IByy + p.mB * (dx1**2 + dz1**2) + m * (dx2**2 + dz2**2),
        IBzz=p.IBzz + p.mB * dx1**2 + m * dx2**2,
        IBxz=p.IBxz - p.mB * dx1 * dz1 - m * dx2 * dz2,
    )


def two_mass_skate() -> BenchmarkParameters:
    """The two-mass-skate (TMS) bicycle of Kooijman et al. (2011), the theoretical one.

    A bicycle without gyroscopic effect and without trail: the wheels are
    skates (zero radius, mass and inertia, so no spin angular momentum), the
    trail is zero, and each frame is a point mass (zero inertia), the rear
    frame's 10 kg at (1.2, -0.4) m, ahead of the front contact, the front
    frame's 1 kg at (1.02, -0.2) m, ahead of the steer axis, which is tilted
    back by 5 degrees. Kooijman, Meijaard, Papadopoulos, Ruina & Schwab,
    "A bicycle can be self-stable without gyroscopic or caster effects",
    *Science* 332:339-342 (2011), use it to show that neither effect is
    needed for self-stability. The values are those of the paper's
    theoretical TMS (tabulated in its supplementary material) as the data set
    ``TmsBenchmark`` of the BicycleParameters package gives them, not the
    measured ones of the machine the paper built (which has counter-rotating
    wheels and a negative trail). The parameters that are not zero:
    ``w, lam, g``, ``xB, zB, mB`` and ``xH, zH, mH``.

    With the benchmark's equations (Meijaard et al. 2007) it is self-stable
    at every speed above 2.841 m/s (:func:`bikelib.stable_speeds.stable_speed_range`).

    Returns
    -------
    BenchmarkParameters
        The 26 parameters of the theoretical TMS [SI units].

    Examples
    --------
    >>> p = two_mass_skate()
    >>> p.w, p.c, round(math.degrees(p.lam), 12), p.mB, p.mH
    (1.0, 0.0, 5.0, 10.0, 1.0)
    >>> p.rR, p.mF, p.IFyy, p.IHxx
    (0.0, 0.0, 0.0, 0.0)
    """
    values = dict.fromkeys(PARAMETER_NAMES, 0.0)  # skates and point masses: all else is zero
    values.update(w=1.0, c=0.0, lam=math.radians(5.0), g=9.81)
    values.update(xB=1.2, zB=-0.4, mB=10.0)  # the rear frame's point mass
    values.update(xH=1.02, zH=-0.2, mH=1.0)  # the front frame's point mass
    return BenchmarkParameters(**values)
