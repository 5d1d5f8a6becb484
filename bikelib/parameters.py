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
from collections.abc import Iterable, Mapping
from typing import Any

__all__ = ["BenchmarkParameters", "benchmark", "PARAMETER_NAMES", "BODY_NAMES", "POSITIVE_NAMES"]

#: Parameters that must be positive: the wheelbase, gravity, radii and masses.
POSITIVE_NAMES = ("w", "g", "rR", "rF", "mR", "mB", "mH", "mF")

BODY_NAMES = {
    "R": "rear wheel",
    "B": "rear frame and rider",
    "H": "front frame (handlebar and fork)",
    "F": "front wheel",
}


def _param(unit: str, symbol: str, description: str) -> Any:
    """A dataclass field carrying the unit, LaTeX symbol and description."""
    return dataclasses.field(
        metadata={"unit": unit, "symbol": symbol, "description": description}
    )


@dataclasses.dataclass(frozen=True)
class BenchmarkParameters:
    r"""The 26 parameters of the linear Carvallo-Whipple bicycle (SI units).

    Instances are immutable and validated on construction: a bicycle that is
    not physical raises a :class:`ValueError` that names the parameter, its
    value and the rule it breaks.

    Parameters
    ----------
    w, c, lam, g
        Wheelbase [m], trail [m], steer axis tilt from the vertical [rad] and
        gravity [m/s^2].
    rR, mR, IRxx, IRyy
        Rear wheel radius [m], mass [kg], and moments of inertia about a
        diameter and about the axle [kg m^2].
    xB, zB, mB, IBxx, IByy, IBzz, IBxz
        Rear frame (with rider) centre of mass [m] (``z`` points down, so it
        is negative above the ground), mass [kg] and inertia tensor about its
        centre of mass [kg m^2].
    xH, zH, mH, IHxx, IHyy, IHzz, IHxz
        Front frame (handlebar and fork) centre of mass [m], mass [kg] and
        inertia tensor [kg m^2].
    rF, mF, IFxx, IFyy
        Front wheel radius [m], mass [kg] and moments of inertia [kg m^2].
    triangle_tolerance
        Keyword only, not one of the 26 parameters (it is left out of
        :meth:`to_dict` and of comparisons). Measured bicycles can break the
        triangle inequality of principal moments of inertia by a few percent
        through measurement error. With ``triangle_tolerance=0.05`` a largest
        principal moment up to 5 % above the sum of the other two is accepted
        knowingly; the default ``0.0`` accepts none.

    Raises
    ------
    ValueError
        If a value is not finite, a mass, radius, the wheelbase or gravity is
        not positive, ``lam`` lies outside (-pi/2, pi/2), an inertia tensor is
        not positive definite, or its principal moments break the triangle
        inequality by more than ``triangle_tolerance``.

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
    ValueError: mR = -2.0 [kg]: rear wheel mass must be positive
    """

    w: float = _param("m", "w", "wheelbase")
    c: float = _param("m", "c", "trail")
    lam: float = _param("rad", r"\lambda", "steer axis tilt (from the vertical)")
    g: float = _param("m/s^2", "g", "gravitational acceleration")
    rR: float = _param("m", "r_R", "rear wheel radius")
    mR: float = _param("kg", "m_R", "rear wheel mass")
    IRxx: float = _param("kg m^2", "I_{Rxx}", "rear wheel moment of inertia about a diameter")
    IRyy: float = _param("kg m^2", "I_{Ryy}", "rear wheel moment of inertia about the axle")
    xB: float = _param("m", "x_B", "rear frame centre of mass, forward of the rear contact")
    zB: float = _param("m", "z_B", "rear frame centre of mass, height (negative up)")
    mB: float = _param("kg", "m_B", "rear frame (with rider) mass")
    IBxx: float = _param("kg m^2", "I_{Bxx}", "rear frame moment of inertia about x")
    IByy: float = _param("kg m^2", "I_{Byy}", "rear frame moment of inertia about y")
    IBzz: float = _param("kg m^2", "I_{Bzz}", "rear frame moment of inertia about z")
    IBxz: float = _param("kg m^2", "I_{Bxz}", "rear frame product of inertia xz")
    xH: float = _param("m", "x_H", "front frame centre of mass, forward of the rear contact")
    zH: float = _param("m", "z_H", "front frame centre of mass, height (negative up)")
    mH: float = _param("kg", "m_H", "front frame (handlebar and fork) mass")
    IHxx: float = _param("kg m^2", "I_{Hxx}", "front frame moment of inertia about x")
    IHyy: float = _param("kg m^2", "I_{Hyy}", "front frame moment of inertia about y")
    IHzz: float = _param("kg m^2", "I_{Hzz}", "front frame moment of inertia about z")
    IHxz: float = _param("kg m^2", "I_{Hxz}", "front frame product of inertia xz")
    rF: float = _param("m", "r_F", "front wheel radius")
    mF: float = _param("kg", "m_F", "front wheel mass")
    IFxx: float = _param("kg m^2", "I_{Fxx}", "front wheel moment of inertia about a diameter")
    IFyy: float = _param("kg m^2", "I_{Fyy}", "front wheel moment of inertia about the axle")
    triangle_tolerance: float = dataclasses.field(
        default=0.0, kw_only=True, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        for name in PARAMETER_NAMES:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise ValueError(
                    f"{name} = {value!r}: must be a real number, "
                    f"not {type(value).__name__}"
                )
            # Store plain floats so that arithmetic and printing are uniform.
            object.__setattr__(self, name, float(value))
            if not math.isfinite(value):
                raise ValueError(f"{name} = {value!r}: must be finite")
        tol = self.triangle_tolerance
        if not (math.isfinite(tol) and 0.0 <= tol < 1.0):
            raise ValueError(
                f"triangle_tolerance = {tol!r}: must lie in [0, 1)"
            )
        for name in POSITIVE_NAMES:
            value = getattr(self, name)
            if value <= 0.0:
                raise ValueError(
                    f"{name} = {value!r} [{self.unit(name)}]: "
                    f"{self.description(name)} must be positive"
                )
        if not -math.pi / 2 < self.lam < math.pi / 2:
            raise ValueError(
                f"lam = {self.lam!r} [rad]: steer axis tilt must lie in "
                "(-pi/2, pi/2)"
            )
        for body in "RBHF":
            self._check_inertia(body)

    # -- validation helpers -------------------------------------------------
    def _inertia_components(self, body: str) -> tuple[float, float, float, float]:
        """(Ixx, Iyy, Izz, Ixz) of one body; wheels are symmetric (Izz = Ixx)."""
        if body in "RF":
            ixx = getattr(self, f"I{body}xx")
            return ixx, getattr(self, f"I{body}yy"), ixx, 0.0
        return tuple(getattr(self, f"I{body}{k}") for k in ("xx", "yy", "zz", "xz"))

    def principal_moments(self, body: str) -> tuple[float, float, float]:
        """Principal moments of inertia of one body, ascending [kg m^2].

        Parameters
        ----------
        body
            One of ``"R"``, ``"B"``, ``"H"``, ``"F"``.

        Examples
        --------
        >>> [round(i, 6) for i in benchmark().principal_moments("B")]
        [2.0, 10.0, 11.0]
        """
        if body not in BODY_NAMES:
            raise ValueError(f"body = {body!r}: must be one of {list(BODY_NAMES)}")
        ixx, iyy, izz, ixz = self._inertia_components(body)
        mean = 0.5 * (ixx + izz)
        radius = math.hypot(0.5 * (ixx - izz), ixz)
        return tuple(sorted((mean - radius, iyy, mean + radius)))

    def _check_inertia(self, body: str) -> None:
        ixx, iyy, izz, ixz = self._inertia_components(body)
        name = BODY_NAMES[body]
        for key, value in (("xx", ixx), ("yy", iyy), ("zz", izz)):
            if value <= 0.0:
                param = f"I{body}{key}"
                raise ValueError(
                    f"{param} = {value!r} [kg m^2]: the inertia tensor of the "
                    f"{name} must be positive definite, so {param} must be positive"
                )
        if ixx * izz - ixz**2 <= 0.0:
            raise ValueError(
                f"I{body}xz = {ixz!r} [kg m^2]: the inertia tensor of the {name} "
                f"must be positive definite, which needs I{body}xz^2 < "
                f"I{body}xx*I{body}zz = {ixx * izz!r}"
            )
        small, middle, large = self.principal_moments(body)
        excess = large / (small + middle) - 1.0
        if excess > self.triangle_tolerance:
            raise ValueError(
                f"{name} ({body}): principal moments of inertia "
                f"({small:.6g}, {middle:.6g}, {large:.6g}) kg m^2 break the "
                f"triangle inequality: the largest exceeds the sum of the other "
                f"two by {100 * excess:.3g} %. If this is measurement error, "
                f"accept it knowingly with triangle_tolerance >= {excess:.3g}"
            )

    # -- metadata -------------------------------------------------------------
    @staticmethod
    def _meta(name: str) -> Mapping[str, str]:
        try:
            return _FIELDS[name].metadata
        except KeyError:
            raise ValueError(
                f"name = {name!r}: not a benchmark parameter; "
                f"expected one of {', '.join(PARAMETER_NAMES)}"
            ) from None

    @classmethod
    def unit(cls, name: str) -> str:
        """SI unit of a parameter, e.g. ``"kg m^2"``.

        >>> BenchmarkParameters.unit("IBxz")
        'kg m^2'
        """
        return cls._meta(name)["unit"]

    @classmethod
    def symbol(cls, name: str) -> str:
        r"""LaTeX symbol of a parameter.

        >>> BenchmarkParameters.symbol("lam")
        '\\lambda'
        """
        return cls._meta(name)["symbol"]

    @classmethod
    def description(cls, name: str) -> str:
        """Plain-language description of a parameter.

        >>> BenchmarkParameters.description("c")
        'trail'
        """
        return cls._meta(name)["description"]

    # -- conversion -------------------------------------------------------------
    @classmethod
    def from_dict(
        cls, values: Mapping[str, Any], *, triangle_tolerance: float = 0.0
    ) -> BenchmarkParameters:
        """Build from a plain dict keyed by the 26 parameter names.

        Values may be numbers or objects with a ``nominal_value`` (the
        ``uncertainties`` floats that BicycleParameters returns). Unknown and
        missing keys are refused by name, so a typo cannot pass silently.

        Examples
        --------
        >>> d = benchmark().to_dict()
        >>> BenchmarkParameters.from_dict(d) == benchmark()
        True
        >>> d["mb"] = d.pop("mB")
        >>> BenchmarkParameters.from_dict(d)
        Traceback (most recent call last):
        ...
        ValueError: unknown parameter(s) 'mb' (did you mean 'mB'?); missing parameter(s) 'mB'
        """
        unknown = _unknown_names(values)
        missing = [k for k in PARAMETER_NAMES if k not in values]
        problems = [unknown] if unknown else []
        if missing:
            problems.append("missing parameter(s) " + ", ".join(map(repr, missing)))
        if problems:
            raise ValueError("; ".join(problems))
        plain = {
            k: getattr(v, "nominal_value", v) for k, v in values.items()
        }
        return cls(**plain, triangle_tolerance=triangle_tolerance)

    def to_dict(self) -> dict[str, float]:
        """The 26 parameters as a plain dict, in the benchmark's order.

        >>> list(benchmark().to_dict())[:4]
        ['w', 'c', 'lam', 'g']
        """
        return {name: getattr(self, name) for name in PARAMETER_NAMES}

    def replace(self, **changes: float) -> BenchmarkParameters:
        """A copy with some parameters changed (validated like a new one).

        >>> benchmark().replace(c=0.1).c
        0.1
        """
        unknown = _unknown_names(changes)
        if unknown:
            raise ValueError(f"{unknown}; expected some of {', '.join(PARAMETER_NAMES)}")
        return dataclasses.replace(self, **changes)

    def _repr_html_(self) -> str:
        """An HTML table (symbol, value, unit, description) for notebooks."""
        rows = "".join(
            f"<tr><td>{name}</td><td>\\({self.symbol(name)}\\)</td>"
            f"<td>{getattr(self, name):.6g}</td><td>{self.unit(name)}</td>"
            f"<td>{self.description(name)}</td></tr>"
            for name in PARAMETER_NAMES
        )
        return (
            "<table><thead><tr><th>name</th><th>symbol</th><th>value</th>"
            f"<th>unit</th><th>description</th></tr></thead><tbody>{rows}"
            "</tbody></table>"
        )


def _unknown_names(keys: Iterable[Any]) -> str:
    """``"unknown parameter(s) 'x' (did you mean 'X'?), ..."``, or ``""`` if all are known."""
    lower = {n.lower(): n for n in PARAMETER_NAMES}
    described = []
    for key in keys:
        if key in _FIELDS:
            continue
        close = difflib.get_close_matches(str(key).lower(), lower, n=1)
        hint = f" (did you mean {lower[close[0]]!r}?)" if close else ""
        described.append(f"{key!r}{hint}")
    return "unknown parameter(s) " + ", ".join(described) if described else ""


_FIELDS = {
    f.name: f
    for f in dataclasses.fields(BenchmarkParameters)
    if f.name != "triangle_tolerance"
}
#: The 26 parameter names, in the benchmark's order.
PARAMETER_NAMES: tuple[str, ...] = tuple(_FIELDS)


def benchmark() -> BenchmarkParameters:
    """The benchmark bicycle of Meijaard et al. (2007), Table 1 (thesis Table 1).

    Examples
    --------
    >>> p = benchmark()
    >>> round(p.lam, 12) == round(math.pi / 10, 12)
    True
    """
    return BenchmarkParameters(
        w=1.02, c=0.08, lam=math.pi / 10, g=9.81,
        rR=0.3, mR=2.0, IRxx=0.0603, IRyy=0.12,
        xB=0.3, zB=-0.9, mB=85.0, IBxx=9.2, IByy=11.0, IBzz=2.8, IBxz=2.4,
        xH=0.9, zH=-0.7, mH=4.0, IHxx=0.05892, IHyy=0.06, IHzz=0.00708,
        IHxz=-0.00756,
        rF=0.35, mF=3.0, IFxx=0.1405, IFyy=0.28,
    )
