r"""The book's notation: every symbol with its meaning and unit, kept once.

The 26 parameters take their symbol, unit and description from
:class:`~bikelib.parameters.BenchmarkParameters` itself; the other symbols
(the intermediate quantities named in ``bikelib.model.QUANTITY_NAMES``, the
states and inputs of ``bikelib.model.STATE_NAMES`` and ``INPUT_NAMES``,
speed, time, the matrices, the
characteristic speeds, the control and path quantities) are described here.
The notation page of the book is rendered from :func:`symbols` by
:func:`markdown_table`, so nothing is typed twice.

Units are SI, written as in the parameters (``"kg m^2"``); ``"-"`` marks a
dimensionless quantity and ``"mixed"`` a matrix whose entries have different
units.

>>> lookup("lam").unit, lookup("mu").unit
('rad', '-')
>>> lookup("T_delta").symbol
'T_\\delta'
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from . import tables
from .errors import ArgumentError
from .i18n import N_
from .i18n import translate as _
from .model import INPUT_NAMES, QUANTITY_NAMES, STATE_NAMES
from .parameters import PARAMETER_NAMES, BenchmarkParameters

__all__ = ["Symbol", "GROUPS", "symbols", "lookup", "latex_unit", "markdown_table"]


@dataclass(frozen=True)
class Symbol:
    """One symbol of the book.

    Examples
    --------
    >>> s = lookup("v")
    >>> s.symbol, s.unit, s.group
    ('v', 'm/s', 'model')
    """

    name: str
    """Its name in ``bikelib`` (attribute, dict key, state or input label)."""
    symbol: str
    """LaTeX, without dollars (``r"\\lambda"``)."""
    unit: str
    """SI unit (``"kg m^2"``), ``"-"`` if dimensionless, ``"mixed"`` for mixed matrices."""
    description: str
    """What it means, in a few words."""
    group: str
    """The key of its group in :data:`GROUPS`."""


#: Groups of symbols, in the order of the notation page, with their titles.
GROUPS: dict[str, str] = {
    "parameters": "Parameters of the bicycle",
    "quantities": "Intermediate quantities of the model",
    "states": "States and inputs",
    "model": "Speed, time and the matrices of the model",
    "stability": "Characteristic speeds and eigenvalues",
    "control": "Control and observation",
    "path": "Following a path",
}

# (name, LaTeX symbol, unit, description); the names are those of bikelib.model.
_QUANTITIES = (
    ("mT", "m_T", "kg", N_("total mass of the bicycle")),
    ("xT", "x_T", "m", N_("centre of mass of the whole bicycle, forward of the rear contact")),
    ("zT", "z_T", "m", N_("centre of mass of the whole bicycle, height (negative up)")),
    ("ITxx", "I_{Txx}", "kg m^2", N_("moment of inertia of the whole bicycle about x, at the rear contact")),
    ("ITxz", "I_{Txz}", "kg m^2", N_("product of inertia xz of the whole bicycle, at the rear contact")),
    ("ITzz", "I_{Tzz}", "kg m^2", N_("moment of inertia of the whole bicycle about z, at the rear contact")),
    ("mA", "m_A", "kg", N_("mass of the front assembly A (front frame H and front wheel F)")),
    ("xA", "x_A", "m", N_("centre of mass of the front assembly, forward of the rear contact")),
    ("zA", "z_A", "m", N_("centre of mass of the front assembly, height (negative up)")),
    (
        "IAxx",
        "I_{Axx}",
        "kg m^2",
        N_("moment of inertia of the front assembly about x, at its centre of mass"),
    ),
    ("IAxz", "I_{Axz}", "kg m^2", N_("product of inertia xz of the front assembly, at its centre of mass")),
    (
        "IAzz",
        "I_{Azz}",
        "kg m^2",
        N_("moment of inertia of the front assembly about z, at its centre of mass"),
    ),
    ("uA", "u_A", "m", N_("distance of the front assembly's centre of mass ahead of the steer axis")),
    (
        "IAll",
        r"I_{A\lambda\lambda}",
        "kg m^2",
        N_("moment of inertia of the front assembly about the steer axis"),
    ),
    ("IAlx", r"I_{A\lambda x}", "kg m^2", N_("product of inertia of the front assembly, steer axis and x")),
    ("IAlz", r"I_{A\lambda z}", "kg m^2", N_("product of inertia of the front assembly, steer axis and z")),
    ("mu", r"\mu", "-", N_(r"trail ratio, $\mu = (c/w)\cos\lambda$")),
    ("SR", "S_R", "kg m", N_("gyrostatic coefficient of the rear wheel, $I_{Ryy}/r_R$")),
    ("SF", "S_F", "kg m", N_("gyrostatic coefficient of the front wheel, $I_{Fyy}/r_F$")),
    ("ST", "S_T", "kg m", N_("gyrostatic coefficient of both wheels, $S_R + S_F$")),
    (
        "SA",
        "S_A",
        "kg m",
        N_(r"static moment of the front assembly about the steer axis, $m_A u_A + \mu m_T x_T$"),
    ),
)
_STATES = (
    ("phi", r"\phi", "rad", N_("lean (roll) angle of the rear frame, positive to the right")),
    ("delta", r"\delta", "rad", N_("steer angle of the front frame relative to the rear frame")),
    ("phi_dot", r"\dot\phi", "rad/s", N_("lean rate")),
    ("delta_dot", r"\dot\delta", "rad/s", N_("steer rate")),
    ("T_phi", r"T_\phi", "N m", N_("lean torque, applied to the rear frame")),
    ("T_delta", r"T_\delta", "N m", N_("steer torque, between the rear frame and the front frame")),
)
_OTHERS = (
    ("model", "v", "v", "m/s", N_("forward speed of the rear contact point")),
    ("model", "t", "t", "s", N_("time")),
    ("model", "q", r"q = (\phi, \delta)", "rad", N_("the two degrees of freedom of the linear model")),
    ("model", "f", r"f = (T_\phi, T_\delta)", "N m", N_("the applied torques")),
    (
        "model",
        "x",
        r"x = (\phi, \delta, \dot\phi, \dot\delta)",
        "mixed",
        N_("state of the first-order model"),
    ),
    ("model", "u", r"u = (T_\phi, T_\delta)", "N m", N_("input of the first-order model")),
    ("model", "M", "M", "kg m^2", N_("mass matrix")),
    ("model", "C1", "C_1", "kg m", N_("velocity damping-like matrix ($v C_1$ multiplies the rates)")),
    ("model", "K0", "K_0", "kg m", N_("gravity-dependent stiffness matrix (multiplied by $g$)")),
    ("model", "K2", "K_2", "kg", N_("speed-dependent stiffness matrix (multiplied by $v^2$)")),
    ("model", "A", "A", "mixed", N_(r"state matrix of $\dot x = A x + B u$ (entries in 1/s and 1/s$^2$)")),
    ("model", "B", "B", "1/(kg m^2)", N_(r"input matrix of $\dot x = A x + B u$")),
    (
        "stability",
        "s",
        "s",
        "1/s",
        N_("eigenvalue: a free motion goes as $e^{st}$ (also the Laplace variable)"),
    ),
    ("stability", "v_weave", "v_w", "m/s", N_("weave speed: the weave oscillation becomes stable")),
    ("stability", "v_capsize", "v_c", "m/s", N_("capsize speed: the capsize mode becomes unstable")),
    (
        "stability",
        "v_d",
        "v_d",
        "m/s",
        N_("speed where two real eigenvalues meet and the weave oscillation begins"),
    ),
    (
        "stability",
        "omega_weave",
        r"\omega_w",
        "rad/s",
        N_("angular frequency of the weave at the weave speed"),
    ),
    ("control", "C", "C", "-", N_("output matrix: which states the sensors measure")),
    ("control", "outputs", "y = C x", "mixed", N_("measured outputs (sensors)")),
    (
        "control",
        "controllability_matrix",
        r"\mathcal{C} = [B, AB, A^2B, A^3B]",
        "mixed",
        N_("controllability matrix"),
    ),
    (
        "control",
        "observability_matrix",
        r"\mathcal{O}",
        "mixed",
        N_("observability matrix, rows $C, CA, CA^2, CA^3$"),
    ),
    ("control", "K", "K", "mixed", N_("state-feedback gain, $u = -Kx$ (N m per rad and per rad/s)")),
    ("control", "Q", "Q", "mixed", N_("LQR weight on the states")),
    ("control", "R", "R", "mixed", N_("LQR weight on the input torques")),
    ("control", "L", "L", "mixed", N_("observer (estimator) gain")),
    ("path", "psi", r"\psi", "rad", N_("heading (yaw) angle of the rear frame")),
    ("path", "y", "y", "m", N_("lateral position of the rear contact point")),
)


def _all_symbols() -> tuple[Symbol, ...]:
    params = tuple(
        Symbol(
            n,
            BenchmarkParameters.symbol(n),
            BenchmarkParameters.unit(n),
            BenchmarkParameters.description(n, "en"),
            "parameters",
        )
        for n in PARAMETER_NAMES
    )
    quantities = tuple(Symbol(*row, "quantities") for row in _QUANTITIES)
    states = tuple(Symbol(*row, "states") for row in _STATES)
    others = tuple(Symbol(name, sym, unit, text, group) for group, name, sym, unit, text in _OTHERS)
    return params + quantities + states + others


_SYMBOLS = _all_symbols()
if [s.name for s in _SYMBOLS if s.group in ("quantities", "states")] != [
    *QUANTITY_NAMES,
    *STATE_NAMES,
    *INPUT_NAMES,
]:  # pragma: no cover - caught by the tests
    raise ImportError("bikelib.notation is out of step with bikelib.model's names")


def symbols(group: str | None = None) -> tuple[Symbol, ...]:
    """The book's symbols, all of them or one group's, in the page's order.

    Parameters
    ----------
    group
        A key of :data:`GROUPS`, or ``None`` for every symbol.

    Returns
    -------
    tuple of Symbol
        The symbols, in the order of the notation page.

    Raises
    ------
    ValueError
        If ``group`` is not a key of :data:`GROUPS`.

    Examples
    --------
    >>> [s.name for s in symbols("states")][:2]
    ['phi', 'delta']
    >>> len(symbols("parameters"))
    26
    """
    if group is None:
        return _SYMBOLS
    if group not in GROUPS:
        raise ArgumentError(f"group = {group!r}: must be one of {', '.join(GROUPS)}")
    return tuple(s for s in _SYMBOLS if s.group == group)


def lookup(name: str) -> Symbol:
    """The symbol named ``name`` in bikelib.

    Parameters
    ----------
    name
        A parameter's, quantity's, state's or other symbol's name in
        ``bikelib`` (e.g. ``"lam"``, ``"mu"``, ``"T_delta"``).

    Returns
    -------
    Symbol
        Its symbol, unit, description and group.

    Raises
    ------
    ValueError
        If no symbol has that name.

    Examples
    --------
    >>> lookup("IAll").symbol
    'I_{A\\\\lambda\\\\lambda}'
    >>> lookup("mass")
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: name = 'mass': no such symbol in bikelib.notation
    """
    for s in _SYMBOLS:
        if s.name == name:
            return s
    raise ArgumentError(f"name = {name!r}: no such symbol in bikelib.notation")


def latex_unit(unit: str) -> str:
    r"""A unit as LaTeX in upright type: ``"kg m^2"`` becomes ``\mathrm{kg\,m^{2}}``.

    ``"-"`` (dimensionless) and ``"mixed"`` are returned as words.

    Parameters
    ----------
    unit
        A unit as written in :class:`Symbol` (``"kg m^2"``, ``"1/s"``,
        ``"-"``, ``"mixed"``).

    Returns
    -------
    str
        The LaTeX (without dollars), or ``"dimensionless"`` or ``"mixed"``.

    Examples
    --------
    >>> latex_unit("kg m^2"), latex_unit("1/(N m)^2"), latex_unit("-")
    ('\\mathrm{kg\\,m^{2}}', '\\mathrm{1/(N\\,m)^{2}}', 'dimensionless')
    """
    if unit == "-":
        return "dimensionless"
    if unit == "mixed":
        return "mixed"
    body = re.sub(r"\^(-?\d+)", r"^{\1}", unit).replace(" ", r"\,")
    return rf"\mathrm{{{body}}}"


def markdown_table(group: str) -> str:
    """One group of symbols as a MyST (Markdown) table: symbol, name, unit, meaning.

    Parameters
    ----------
    group
        A key of :data:`GROUPS`.

    Returns
    -------
    str
        The table: a header row, a separator row and one row per symbol,
        symbols and units as inline math.

    Raises
    ------
    ValueError
        If ``group`` is not a key of :data:`GROUPS`.

    Examples
    --------
    >>> print(markdown_table("states").splitlines()[2])
    | $\\phi$ | `phi` | $\\mathrm{rad}$ | lean (roll) angle of the rear frame, positive to the right |
    """
    rows = []
    for s in symbols(group):
        unit = latex_unit(s.unit)
        rows.append(
            [
                f"${s.symbol}$",
                f"`{s.name}`",
                _(unit) if unit in (N_("dimensionless"), N_("mixed")) else f"${unit}$",
                _(s.description),
            ]
        )
    header = [_("symbol"), _("name in `bikelib`"), _("unit"), _("meaning")]
    return tables.markdown_table(header, rows).text
