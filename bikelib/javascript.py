r"""The linear model as JavaScript, printed from the SymPy expressions of :mod:`bikelib.symbolic`.

The book's site lets the reader move the parameters of the bicycle and see
its eigenvalues change, without a Python kernel: the model runs in the
browser. Its formulas are not written a second time in JavaScript. They are
*printed* at build time (``book/_ext/bikelib_js.py``) from the same SymPy
expressions that :mod:`bikelib.symbolic` obtains from
:func:`bikelib.model.matrix_entries`, with SymPy's JavaScript code printer
(:func:`sympy.printing.jscode.jscode`):

- the intermediate quantities (:func:`bikelib.symbolic.quantity_definitions`,
  each in terms of the parameters and the earlier quantities);
- the entries of :math:`M, C_1, K_0, K_2`
  (:func:`bikelib.symbolic.matrices_in_quantities`);
- the coefficients :math:`a_{kj}` of :math:`s^k v^j` of the characteristic
  polynomial :math:`\det(Ms^2 + vC_1s + gK_0 + v^2K_2)`
  (:func:`characteristic_coefficients`, derived here once in SymPy from
  symbolic matrices; the numeric twin is
  :func:`bikelib.model.characteristic_polynomial`);
- the Routh-Hurwitz conditions as polynomials in :math:`u = v^2`
  (:func:`hurwitz_coefficients`; the numeric twin is
  :func:`bikelib.stable_speeds.hurwitz_polynomials`).

:func:`javascript_model` returns the whole script, which defines
``window.bikelibModel``; the hand-written ``book/_static/bikelib.js``
solves the eigenvalue problem and the stable range with it.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Mapping
from pathlib import Path
from types import SimpleNamespace

import sympy as sm
from sympy.printing.jscode import JavascriptCodePrinter

from .errors import ArgumentError
from .geometry import POINT_NAMES, side_view_points
from .model import MIN_RELATIVE_DET, QUANTITY_NAMES
from .parameters import (
    BODY_NAMES,
    NONNEGATIVE_NAMES,
    PARAMETER_NAMES,
    PHYSICAL_RULES,
    POSITIVE_NAMES,
    ZERO_MEANS,
    BenchmarkParameters,
    benchmark,
)
from .symbolic import matrices_in_quantities, parameter_symbols, quantity_definitions, quantity_symbols

__all__ = [
    "MATRIX_NAMES",
    "entry_symbols",
    "characteristic_coefficients",
    "coefficient_symbols",
    "hurwitz_coefficients",
    "javascript_assignments",
    "site_constants",
    "physical_rules_data",
    "MAX_BROWSER_SPEEDS",
    "javascript_model",
    "write_javascript_model",
]

#: The four matrices of the model, in the order of :func:`bikelib.model.canonical_matrices`.
MATRIX_NAMES = ("M", "C1", "K0", "K2")

#: The pairs (k, j) of the coefficients a_kj of s^k v^j that can be nonzero: k + j even and
#: j <= 4 - k (the degree of det(M s^2 + v C1 s + g K0 + v^2 K2) is 4 in s and v together).
_COEFFICIENTS = ((4, 0), (3, 1), (2, 0), (2, 2), (1, 1), (1, 3), (0, 0), (0, 2), (0, 4))


def _entry_name(matrix: str, i: int, j: int) -> str:
    """The JavaScript name of entry (i, j) of a matrix: ``M_01``, ``C1_10``."""
    return f"{matrix}_{i}{j}"


def entry_symbols() -> dict[str, sm.Matrix]:
    """Matrices of real symbols ``M_00, M_01, ...``, one per entry of ``M, C1, K0, K2``.

    Returns
    -------
    dict
        ``{name: matrix}`` for the names of :data:`MATRIX_NAMES`, each a 2x2
        :class:`sympy.Matrix` of the symbols ``<name>_<row><column>``.

    Examples
    --------
    >>> entry_symbols()["C1"]
    Matrix([
    [C1_00, C1_01],
    [C1_10, C1_11]])
    """
    return {
        k: sm.Matrix(2, 2, lambda i, j, k=k: sm.Symbol(_entry_name(k, i, j), real=True)) for k in MATRIX_NAMES
    }


@functools.lru_cache(maxsize=1)
def _vanishing() -> frozenset[str]:
    """Names of the entries that are identically zero in :func:`bikelib.symbolic.matrices_in_quantities`."""
    return frozenset(
        _entry_name(k, i, j)
        for k, m in matrices_in_quantities().items()
        for i in range(2)
        for j in range(2)
        if m[i, j] == 0
    )


def characteristic_coefficients(zeros: bool = True) -> dict[tuple[int, int], sm.Expr]:
    r"""Coefficients of :math:`s^k v^j` of :math:`\det(Ms^2 + vC_1s + gK_0 + v^2K_2)`, symbolically.

    Derived once in SymPy from the matrices of :func:`entry_symbols`; the
    library computes the same numbers with
    :func:`bikelib.model.polynomial_of_matrices`.

    Parameters
    ----------
    zeros
        Put in the entries that vanish identically for the benchmark model
        (``C1_00``, ``K2_00``, ``K2_10``,
        :func:`bikelib.symbolic.vanishing_entries`), so that the printed
        code is shorter; ``False`` keeps the general 2x2 matrices.

    Returns
    -------
    dict
        ``{(k, j): a_kj}`` for the nine pairs with :math:`k + j` even and
        :math:`j \le 4 - k` (every other coefficient is zero), in terms of the
        entry symbols and the symbol ``g``.

    Examples
    --------
    >>> a = characteristic_coefficients()
    >>> a[4, 0]
    M_00*M_11 - M_01*M_10
    >>> a[0, 4]
    0
    >>> characteristic_coefficients(zeros=False)[0, 4]
    K2_00*K2_11 - K2_01*K2_10
    """
    m = entry_symbols()
    if zeros:
        m = {k: x.subs({s: 0 for s in x.free_symbols if s.name in _vanishing()}) for k, x in m.items()}
    s, v, g = sm.symbols("s v g", real=True)
    det = (m["M"] * s**2 + v * m["C1"] * s + g * m["K0"] + v**2 * m["K2"]).det(method="berkowitz")
    poly = sm.Poly(sm.expand(det), s, v)
    found = {(k, j): sm.factor_terms(poly.coeff_monomial(s**k * v**j)) for k, j in _COEFFICIENTS}
    others = [mono for mono in poly.monoms() if mono not in found]
    assert not others, f"unexpected powers of s, v: {others}"
    return found


def coefficient_symbols() -> dict[tuple[int, int], sm.Symbol]:
    """One real symbol ``a_kj`` per coefficient of :func:`characteristic_coefficients`.

    Returns
    -------
    dict
        ``{(k, j): a_kj}`` for the nine pairs ``(k, j)`` of
        :func:`characteristic_coefficients`.

    Examples
    --------
    >>> coefficient_symbols()[3, 1]
    a_31
    >>> len(coefficient_symbols())
    9
    """
    return {(k, j): sm.Symbol(f"a_{k}{j}", real=True) for k, j in _COEFFICIENTS}


def hurwitz_coefficients() -> list[list[sm.Expr]]:
    r"""The Routh-Hurwitz conditions as polynomials in :math:`u = v^2`, symbolically.

    The quartic :math:`a_4s^4 + a_3s^3 + a_2s^2 + a_1s + a_0` with
    :math:`a_k = \sum_j a_{kj}v^j` has all roots in the open left half plane
    iff :math:`a_0, \dots, a_4 > 0` and
    :math:`H_3 = a_1a_2a_3 - a_0a_3^2 - a_4a_1^2 > 0`. For :math:`v > 0`
    that is: the five rows :math:`b_3 = a_3/v`, :math:`a_2`,
    :math:`b_1 = a_1/v`, :math:`a_0` and :math:`H_3/v^2` are positive
    (:math:`a_4 = \det M > 0` always). Derived here in SymPy, row by row, as
    :func:`bikelib.stable_speeds.hurwitz_polynomials` computes them numerically.

    Returns
    -------
    list of list of sympy.Expr
        Five rows of three ascending coefficients of :math:`1, u, u^2`, in
        terms of :func:`coefficient_symbols`.

    Examples
    --------
    >>> h = hurwitz_coefficients()
    >>> h[0], h[3]
    ([a_31, 0, 0], [a_00, a_02, a_04])
    >>> h[4][0]
    -a_00*a_31**2 - a_11**2*a_40 + a_11*a_20*a_31
    """
    a = coefficient_symbols()
    u = sm.Symbol("u", positive=True)
    v = sm.sqrt(u)
    poly = {k: sum(a[kk, j] * v**j for kk, j in _COEFFICIENTS if kk == k) for k in range(5)}
    h3 = poly[1] * poly[2] * poly[3] - poly[0] * poly[3] ** 2 - poly[4] * poly[1] ** 2
    rows = [poly[3] / v, poly[2], poly[1] / v, poly[0], h3 / v**2]
    out = []
    for row in rows:
        p = sm.Poly(sm.expand(row), u)
        assert p.degree() <= 2, row
        out.append([p.coeff_monomial(u**n) for n in range(3)])
    return out


class _Printer(JavascriptCodePrinter):
    """SymPy's JavaScript printer, with a conditional on one line and ``===`` for equality."""

    def _print_Piecewise(self, expr: sm.Piecewise) -> str:
        *branches, (last, otherwise) = expr.args
        if otherwise != sm.true:
            raise ArgumentError(f"{expr}: the last branch must hold otherwise")
        test = "".join(f"({self._print(c)}) ? ({self._print(e)}) : " for e, c in branches)
        return f"({test}({self._print(last)}))"

    def _print_Equality(self, expr: sm.Eq) -> str:
        return f"{self._print(expr.lhs)} === {self._print(expr.rhs)}"


def jscode(expr: sm.Expr) -> str:
    """``expr`` as a JavaScript expression (:class:`sympy.printing.jscode.JavascriptCodePrinter`)."""
    return _Printer().doprint(expr)


#: The wheels' radii, the only parameters the formulas divide by that may be zero (a skate).
_RADII = ("rR", "rF")


def _guard_skates(expr: sm.Expr) -> sm.Expr:
    """``expr``, with the value for a skate (zero radius) where it divides by a wheel's radius.

    The library's :func:`bikelib.model.intermediate_quantities` divides a
    wheel's spin inertia by its radius; for a skate (zero radius, zero spin
    inertia) it takes the limit, zero (``spin_per_radius``). The printed
    quotient would give ``0/0 = NaN`` there, so each term with a quotient
    by ``r`` becomes a conditional, its value at ``r = 0`` dropping them.

    >>> I, r = sm.symbols("IRyy rR", real=True)
    >>> _guard_skates(I / r)
    Piecewise((0, Eq(rR, 0)), (IRyy/rR, True))
    >>> jscode(_guard_skates(I / r))
    '((rR === 0) ? (0) : (IRyy/rR))'
    """
    for radius in {s for s in expr.free_symbols if s.name in _RADII}:
        inverse = [e for e in expr.atoms(sm.Pow) if e.base == radius and e.exp.is_negative]
        if inverse:
            at_zero = expr.xreplace(dict.fromkeys(inverse, sm.Integer(0)))
            expr = sm.Piecewise((at_zero, sm.Eq(radius, 0)), (expr, True))
    return expr


def _plain_names() -> dict[sm.Symbol, sm.Symbol]:
    """Symbols of the parameters and the quantities (LaTeX names) to symbols with JavaScript names."""
    p = parameter_symbols()
    rename = {getattr(p, name): sm.Symbol(name, real=True) for name in PARAMETER_NAMES}
    rename.update({s: sm.Symbol(name, real=True) for name, s in quantity_symbols().items()})
    return rename


def javascript_assignments() -> dict[str, list[tuple[str, str]]]:
    """The model's formulas as JavaScript, ``(name, expression)`` per assignment, by function.

    Returns
    -------
    dict
        ``"quantities"``: the 21 intermediate quantities in the order of
        ``bikelib.model.QUANTITY_NAMES``, each in the parameters and the
        earlier quantities; ``"matrices"``: the 16 entries ``M_00 ... K2_11``
        in the quantities; ``"polynomial"``: the nine ``a_kj`` in the entries
        and ``g``; ``"hurwitz"``: the 15 ``h_rn`` (row r, power n of u) in
        the ``a_kj``; ``"geometry"``: the side-view points of
        :func:`bikelib.geometry.side_view_points`, ``<point>_x`` and
        ``<point>_y`` each, in the parameters and the quantities.

    Examples
    --------
    >>> js = javascript_assignments()
    >>> js["quantities"][0]
    ('mT', 'mB + mF + mH + mR')
    >>> dict(js["matrices"])["K0_00"]
    'mT*zT'
    >>> dict(js["polynomial"])["a_40"]
    'M_00*M_11 - M_01*M_10'
    """
    rename = _plain_names()
    definitions = quantity_definitions()
    quantities = [
        (name, jscode(_guard_skates(definitions[name].xreplace(rename)))) for name in QUANTITY_NAMES
    ]
    in_quantities = matrices_in_quantities()
    entries = [
        (_entry_name(k, i, j), jscode(_guard_skates(in_quantities[k][i, j].xreplace(rename))))
        for k in MATRIX_NAMES
        for i in range(2)
        for j in range(2)
    ]
    polynomial = [(f"a_{k}{j}", jscode(e)) for (k, j), e in characteristic_coefficients().items()]
    hurwitz = [
        (f"h_{r}{n}", jscode(e)) for r, row in enumerate(hurwitz_coefficients()) for n, e in enumerate(row)
    ]
    names = SimpleNamespace(**{name: sm.Symbol(name, real=True) for name in PARAMETER_NAMES})
    q = {name: sm.Symbol(name, real=True) for name in QUANTITY_NAMES}
    points = side_view_points(names, q, sm.sin, sm.cos, sm.Max)
    geometry = [
        (f"{point}_{axis}", jscode(sm.sympify(points[point][k])))
        for point in POINT_NAMES
        for k, axis in enumerate("xy")
    ]
    return {
        "quantities": quantities,
        "matrices": entries,
        "polynomial": polynomial,
        "hurwitz": hurwitz,
        "geometry": geometry,
    }


def _body(assignments: list[tuple[str, str]]) -> str:
    return "\n".join(f"    const {name} = {expr};" for name, expr in assignments)


_TEMPLATE = """\
// The linear Carvallo-Whipple bicycle of the benchmark (Meijaard et al. 2007) as JavaScript.
// GENERATED at build time by bikelib.javascript.javascript_model() (SymPy {sympy}) from the
// SymPy expressions of bikelib.symbolic: a build output, not a source. Do not edit, do not commit.
// The solvers that use it are hand-written: book/_static/bikelib.js.
(function (root) {{
  "use strict";

  const PARAMETER_NAMES = Object.freeze({parameter_names});
  const QUANTITY_NAMES = Object.freeze({quantity_names});

  /** The intermediate quantities of Appendix A, {{mT: ..., SA: ...}}, of parameters p. */
  function quantities(p) {{
    const {{{unpack}}} = p;
{quantities}
    return {{{quantity_list}}};
  }}

  /** {{M, C1, K0, K2}} as 2x2 nested arrays [[m00, m01], [m10, m11]] of parameters p. */
  function matrices(p) {{
    const {{{unpack}}} = p;
    const {{{quantity_list}}} = quantities(p);
{matrices}
    return {{
      M: [[M_00, M_01], [M_10, M_11]],
      C1: [[C1_00, C1_01], [C1_10, C1_11]],
      K0: [[K0_00, K0_01], [K0_10, K0_11]],
      K2: [[K2_00, K2_01], [K2_10, K2_11]],
    }};
  }}

  /** a[k][j], the coefficient of s^k v^j of det(M s^2 + v C1 s + g K0 + v^2 K2) (5x5, zeros elsewhere). */
  function polynomial(m, g) {{
    const [[M_00, M_01], [M_10, M_11]] = m.M;
    const [[C1_00, C1_01], [C1_10, C1_11]] = m.C1;
    const [[K0_00, K0_01], [K0_10, K0_11]] = m.K0;
    const [[K2_00, K2_01], [K2_10, K2_11]] = m.K2;
{polynomial}
    const a = [0, 1, 2, 3, 4].map(() => [0, 0, 0, 0, 0]);
{fill_polynomial}
    return a;
  }}

  /** The Routh-Hurwitz rows b3, a2, b1, a0, H3/v^2, each [1, u, u^2] coefficients (u = v^2), from a. */
  function hurwitz(a) {{
{unpack_a}
{hurwitz}
    return [
{hurwitz_rows}
    ];
  }}

  /** Side-view points [x, height] [m] of the upright bicycle (bikelib.geometry.side_view_points). */
  function geometry(p) {{
    const {{{unpack}}} = p;
    const {{{quantity_list}}} = quantities(p);
{geometry}
    return {{
{geometry_points}
    }};
  }}

  // Data of the library (not formulas), for the explorer: bikelib.javascript.site_constants().
  const constants = Object.freeze({constants});

  root.bikelibModel = Object.freeze({{
    PARAMETER_NAMES, QUANTITY_NAMES, quantities, matrices, polynomial, hurwitz, geometry, constants,
    generator: "bikelib.javascript (SymPy {sympy})",
  }});
}})(typeof window !== "undefined" ? window : globalThis);
"""


#: The most speeds [-] the browser computes in one call. Its eigenvalues run on
#: the page's main thread, which they block: 100,000 speeds take about half a second
#: in Chromium on this book's 2-core machine, against the 201 the explorer draws.
#: A longer sweep is refused, pointing to the library (up to
#: :data:`bikelib.validation.MAX_BATCH`).
MAX_BROWSER_SPEEDS = 100_000


def site_constants() -> dict[str, object]:
    """Data of the library that the site's explorer shows: the benchmark, the thesis' masses, colours.

    Returns
    -------
    dict
        ``benchmark``: the 26 parameters of :func:`bikelib.parameters.benchmark`;
        ``thesis_table_2``: the thesis' printed stable ranges by rear frame mass
        (:data:`bikelib.thesis.THESIS_TABLE_2`) as ``[[mB, start, end], ...]``;
        ``mode_colors``: :data:`bikelib.plotting.theme.MODE_COLORS` as ``#rrggbb``;
        ``max_speed``: :data:`bikelib.validation.MAX_SPEED` [m/s];
        ``controls``: the sliders of :data:`bikelib.explorer.CONTROLS`, each
        with its ``default`` (the benchmark's value);
        ``speeds``: the plots' speeds (:data:`bikelib.explorer.EXPLORER_SPEEDS`)
        as ``[first, last, count]`` [m/s];
        ``rules``: what the browser checks, from the library
        (:func:`physical_rules_data`); ``words``: the library's words in the
        language of the edition being built (:func:`bikelib.i18n.language`;
        empty for English), which the explorer shows, with the sliders'
        labels translated.

    Examples
    --------
    >>> c = site_constants()
    >>> c["benchmark"]["mB"], [row[0] for row in c["thesis_table_2"]], c["mode_colors"]["weave"]
    (85.0, [50.0, 85.0, 180.0], '#d62728')
    >>> c["controls"][0]["key"], c["controls"][0]["default"], c["speeds"]
    ('mB', 85.0, [0.0, 10.0, 201])
    """
    from dataclasses import asdict

    from matplotlib.colors import to_hex

    from .explorer import CONTROLS, EXPLORER_SPEEDS, control_values
    from .i18n import language, translate, translations
    from .plotting import MODE_COLORS
    from .thesis import THESIS_TABLE_2
    from .validation import MAX_SPEED

    return {
        "benchmark": benchmark().to_dict(),
        "thesis_table_2": [[m, lo, hi] for m, (lo, hi) in THESIS_TABLE_2.items()],
        "mode_colors": {k: to_hex(c) for k, c in MODE_COLORS.items()},
        "max_speed": MAX_SPEED,
        "controls": [
            {**asdict(c), "label": translate(c.label), "default": control_values(benchmark())[c.key]}
            for c in CONTROLS
        ],
        "speeds": [float(EXPLORER_SPEEDS[0]), float(EXPLORER_SPEEDS[-1]), len(EXPLORER_SPEEDS)],
        "rules": physical_rules_data(),
        "words": translations(language()),
    }


def physical_rules_data() -> dict[str, object]:
    """The data of the physical rules (:func:`bikelib.parameters.check_physical`) that the site's
    JavaScript applies: which parameters, their units and meanings, the bodies, the limits.

    Returns
    -------
    dict
        ``names``: :data:`bikelib.parameters.PHYSICAL_RULES`; ``positive`` and
        ``nonnegative``: ``{name: [unit, description]}`` of
        :data:`bikelib.parameters.POSITIVE_NAMES` and ``NONNEGATIVE_NAMES``
        (the latter with what a zero means, :data:`bikelib.parameters.ZERO_MEANS`);
        ``units``: every parameter's unit; ``bodies``:
        :data:`bikelib.parameters.BODY_NAMES`; ``max_speed`` [m/s] and
        ``min_relative_det`` [-]: :data:`bikelib.validation.MAX_SPEED` and
        :data:`bikelib.model.MIN_RELATIVE_DET`; ``max_speeds`` and ``max_batch``
        [-]: :data:`MAX_BROWSER_SPEEDS` and :data:`bikelib.validation.MAX_BATCH`.

    Examples
    --------
    >>> rules = physical_rules_data()
    >>> rules["positive"]["mB"], rules["nonnegative"]["rF"][2], rules["min_relative_det"]
    (['kg', 'rear frame (with rider) mass'], 'a skate, which does not spin', 1e-12)
    """
    from .validation import MAX_BATCH, MAX_SPEED

    def meta(name: str) -> list[str]:
        return [BenchmarkParameters.unit(name), BenchmarkParameters.description(name, "en")]

    return {
        "names": dict(PHYSICAL_RULES),
        "positive": {name: meta(name) for name in POSITIVE_NAMES},
        "nonnegative": {name: [*meta(name), ZERO_MEANS[name]] for name in NONNEGATIVE_NAMES},
        "units": {name: BenchmarkParameters.unit(name) for name in PARAMETER_NAMES},
        "bodies": dict(BODY_NAMES),
        "max_speed": MAX_SPEED,
        "min_relative_det": MIN_RELATIVE_DET,
        "max_speeds": MAX_BROWSER_SPEEDS,
        "max_batch": MAX_BATCH,
    }


def javascript_model(constants: Mapping[str, object] | None = None) -> str:
    """The script that defines ``window.bikelibModel``, printed from the SymPy expressions.

    ``bikelibModel.quantities(p)``, ``.matrices(p)`` (``{M, C1, K0, K2}``),
    ``.polynomial(matrices, g)`` (``a[k][j]``) and ``.hurwitz(a)`` (five rows
    of three coefficients) evaluate :func:`javascript_assignments`; ``p`` is
    an object with the 26 parameters by name (unchecked: the hand-written
    ``bikelib.js`` validates them first). ``bikelibModel.constants`` holds
    ``constants`` as JSON.

    Parameters
    ----------
    constants
        A mapping of values that ``json.dumps`` can write, its numbers finite
        (default :func:`site_constants`).

    Returns
    -------
    str
        The JavaScript source of the script.

    Examples
    --------
    >>> code = javascript_model()
    >>> "const M_11 = " in code and "root.bikelibModel" in code
    True
    """
    js = javascript_assignments()
    quantity_list = ", ".join(QUANTITY_NAMES)
    return _TEMPLATE.format(
        sympy=sm.__version__,
        parameter_names=repr(list(PARAMETER_NAMES)).replace("'", '"'),
        quantity_names=repr(list(QUANTITY_NAMES)).replace("'", '"'),
        unpack=", ".join(PARAMETER_NAMES),
        quantity_list=quantity_list,
        quantities=_body(js["quantities"]),
        matrices=_body(js["matrices"]),
        polynomial=_body(js["polynomial"]),
        fill_polynomial="\n".join(f"    a[{k}][{j}] = a_{k}{j};" for k, j in _COEFFICIENTS),
        unpack_a="\n".join(f"    const a_{k}{j} = a[{k}][{j}];" for k, j in _COEFFICIENTS),
        hurwitz=_body(js["hurwitz"]),
        hurwitz_rows="\n".join(f"      [h_{r}0, h_{r}1, h_{r}2]," for r in range(5)),
        geometry=_body(js["geometry"]),
        geometry_points="\n".join(f"      {n}: [{n}_x, {n}_y]," for n in POINT_NAMES),
        constants=json.dumps(site_constants() if constants is None else dict(constants), allow_nan=False),
    )


def write_javascript_model(path: str | Path) -> Path:
    """Write :func:`javascript_model` to ``path`` (its directory is created), and return the path.

    Parameters
    ----------
    path
        The file to write (UTF-8), e.g. ``_static/bikelib_model.js`` of the
        build; an existing file is replaced.

    Returns
    -------
    pathlib.Path
        ``path``, as a :class:`pathlib.Path`.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     out = write_javascript_model(Path(d, "_static", "bikelib_model.js"))
    ...     out.name, out.read_text(encoding="utf-8").startswith("// The linear")
    ('bikelib_model.js', True)
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(javascript_model(), encoding="utf-8")
    return path
