r"""The canonical matrices as SymPy expressions, from the same formulas as the numbers.

:func:`symbolic_matrices` evaluates :func:`bikelib.model.matrix_entries` (the
one and only copy of the benchmark's Appendix A) with SymPy symbols instead of
floats, so the symbolic and the numeric matrices cannot drift apart.
"""

from __future__ import annotations

import functools
import types

import sympy as sm

from . import notation
from .errors import ArgumentError
from .model import QUANTITY_NAMES, Override, intermediate_quantities, matrix_entries
from .parameters import (
    NONNEGATIVE_NAMES,
    PARAMETER_NAMES,
    POSITIVE_NAMES,
    BenchmarkParameters,
    benchmark,
)

__all__ = [
    "parameter_symbols",
    "symbolic_quantities",
    "symbolic_matrices",
    "exact_benchmark_values",
    "QUANTITY_LATEX",
    "quantity_symbols",
    "quantity_definitions",
    "matrices_in_quantities",
    "exact_matrices",
    "is_zero_trig",
    "is_symmetric",
    "vanishing_entries",
    "parameter_dependence",
    "dependence_table",
]

#: LaTeX symbols of the intermediate quantities, keyed by the names of
#: ``QUANTITY_NAMES`` (kept once, in :mod:`bikelib.notation`).
QUANTITY_LATEX: dict[str, str] = {s.name: s.symbol for s in notation.symbols("quantities")}


def parameter_symbols() -> types.SimpleNamespace:
    r"""A namespace of real SymPy symbols, one per benchmark parameter.

    Each symbol is named by its parameter (``p.mB``) and prints as its LaTeX
    symbol (:math:`m_B`). Masses, radii, ``w`` and ``g`` are positive (the
    symbols stand for a bicycle whose wheels have mass and radius, although
    numbers may make a wheel a skate, :data:`bikelib.parameters.NONNEGATIVE_NAMES`).

    Returns
    -------
    types.SimpleNamespace
        One :class:`sympy.Symbol` per name of
        :data:`~bikelib.parameters.PARAMETER_NAMES`, as an attribute.

    Examples
    --------
    >>> p = parameter_symbols()
    >>> sm.latex(p.IBxz), p.mB.is_positive
    ('I_{Bxz}', True)
    """
    return types.SimpleNamespace(
        **{
            name: sm.Symbol(
                BenchmarkParameters.symbol(name),
                real=True,
                positive=True if name in POSITIVE_NAMES + NONNEGATIVE_NAMES else None,
            )
            for name in PARAMETER_NAMES
        }
    )


def symbolic_quantities(p: types.SimpleNamespace | None = None) -> dict[str, sm.Expr]:
    r"""The intermediate quantities of Appendix A as SymPy expressions.

    Parameters
    ----------
    p
        A namespace of symbols (default :func:`parameter_symbols`).

    Returns
    -------
    dict
        ``{name: expression}`` of the 21 quantities of
        ``bikelib.model.QUANTITY_NAMES``, in the parameter symbols.

    Examples
    --------
    >>> q = symbolic_quantities()
    >>> q["mT"]
    m_B + m_F + m_H + m_R
    """
    p = parameter_symbols() if p is None else p
    return intermediate_quantities(p, sm.sin, sm.cos)


def symbolic_matrices(p: types.SimpleNamespace | None = None) -> dict[str, sm.Matrix]:
    r"""``{"M": M, "C1": C1, "K0": K0, "K2": K2}`` as 2x2 SymPy matrices.

    Unsimplified: they are exactly the expressions that
    :func:`bikelib.model.canonical_matrices` evaluates with floats.

    Parameters
    ----------
    p
        A namespace of symbols (default :func:`parameter_symbols`).

    Returns
    -------
    dict
        ``{"M": M, "C1": C1, "K0": K0, "K2": K2}``, each a 2x2
        :class:`sympy.Matrix` in the symbols of ``p``.

    Examples
    --------
    >>> K2 = symbolic_matrices()["K2"]
    >>> K2[0, 0], K2[1, 0]
    (0, 0)
    """
    p = parameter_symbols() if p is None else p
    return {k: sm.Matrix(v) for k, v in matrix_entries(p, sm.sin, sm.cos).items()}


def exact_benchmark_values(p: types.SimpleNamespace | None = None) -> dict[sm.Symbol, sm.Expr]:
    r"""Substitutions of the benchmark bicycle as exact numbers.

    Decimal values become exact rationals and ``lam`` becomes ``pi/10``,
    so that sines and cosines stay exact.

    Parameters
    ----------
    p
        The namespace of symbols to substitute for (default
        :func:`parameter_symbols`).

    Returns
    -------
    dict
        ``{symbol: value}`` for the 26 parameters: SymPy rationals, and
        ``pi/10`` for ``lam``.

    Examples
    --------
    >>> s = exact_benchmark_values()
    >>> s[parameter_symbols().lam], s[parameter_symbols().IHxx]
    (pi/10, 1473/25000)
    """
    p = parameter_symbols() if p is None else p
    values = benchmark().to_dict()
    subs = {getattr(p, k): sm.nsimplify(str(v)) for k, v in values.items() if k != "lam"}
    subs[p.lam] = sm.pi / 10
    return subs


def quantity_symbols() -> dict[str, sm.Symbol]:
    r"""One real SymPy symbol per intermediate quantity, printing as its LaTeX.

    Returns
    -------
    dict
        ``{name: symbol}`` for the names of ``bikelib.model.QUANTITY_NAMES``,
        the LaTeX of :data:`QUANTITY_LATEX`.

    Examples
    --------
    >>> sm.latex(quantity_symbols()["IAlz"])
    'I_{A\\lambda z}'
    """
    return {name: sm.Symbol(QUANTITY_LATEX[name], real=True) for name in QUANTITY_NAMES}


def quantity_definitions(p: types.SimpleNamespace | None = None) -> dict[str, sm.Expr]:
    r"""Each intermediate quantity in terms of the parameters and the *earlier* quantities.

    The form in which the benchmark's Appendix A (and the thesis' section 1.4)
    writes them, e.g. :math:`x_A = (x_H m_H + w m_F)/m_A`. Obtained from
    :func:`bikelib.model.intermediate_quantities` itself: quantity ``k`` is
    evaluated with every other quantity replaced by its symbol (the
    ``overrides`` of that function), so no formula is written twice.

    Parameters
    ----------
    p
        A namespace of symbols (default :func:`parameter_symbols`).

    Returns
    -------
    dict
        ``{name: expression}`` of the 21 quantities, in the symbols of ``p``
        and of :func:`quantity_symbols`.

    Examples
    --------
    >>> d = quantity_definitions()
    >>> d["xA"]
    (m_F*w + m_H*x_H)/m_A
    >>> d["ST"]
    S_F + S_R
    """
    p = parameter_symbols() if p is None else p
    as_symbols = _symbol_overrides()
    definitions = {}
    for name in QUANTITY_NAMES:
        others = {k: f for k, f in as_symbols.items() if k != name}
        definitions[name] = intermediate_quantities(p, sm.sin, sm.cos, overrides=others)[name]
    return definitions


def _symbol_overrides() -> dict[str, Override]:
    """Overrides that replace every intermediate quantity by its own symbol."""
    syms = quantity_symbols()
    return {k: (lambda s: lambda p, q: s)(syms[k]) for k in QUANTITY_NAMES}


def matrices_in_quantities(p: types.SimpleNamespace | None = None) -> dict[str, sm.Matrix]:
    r"""``M, C1, K0, K2`` in terms of the intermediate quantities' symbols.

    Parameters
    ----------
    p
        A namespace of symbols (default :func:`parameter_symbols`).

    Returns
    -------
    dict
        ``{"M": M, "C1": C1, "K0": K0, "K2": K2}``, 2x2 :class:`sympy.Matrix`
        in the symbols of :func:`quantity_symbols` and of the parameters of
        ``p`` outside the quantities (``w``, ``lam``).

    Examples
    --------
    >>> matrices_in_quantities()["K0"][0, 0]
    m_T*z_T
    """
    p = parameter_symbols() if p is None else p
    entries = matrix_entries(p, sm.sin, sm.cos, overrides=_symbol_overrides())
    return {k: sm.Matrix(v) for k, v in entries.items()}


def exact_matrices(digits: int = 30) -> dict[str, sm.Matrix]:
    r"""The benchmark's ``M, C1, K0, K2`` evaluated to ``digits`` significant digits.

    The symbolic matrices with the exact substitutions of
    :func:`exact_benchmark_values` (rationals, :math:`\lambda = \pi/10`),
    evaluated with SymPy's arbitrary precision: a reference more precise than
    the 14 digits the benchmark publishes.

    Parameters
    ----------
    digits
        Significant digits, at least 15.

    Returns
    -------
    dict
        ``{"M": M, "C1": C1, "K0": K0, "K2": K2}``, 2x2 :class:`sympy.Matrix`
        of :class:`sympy.Float` (units as in
        :func:`bikelib.model.canonical_matrices`).

    Raises
    ------
    ValueError
        If ``digits`` is not an integer of at least 15.

    Examples
    --------
    >>> exact_matrices(20)["K2"][0, 1]
    76.597345895732221519
    """
    if not (isinstance(digits, int) and digits >= 15):
        raise ArgumentError(f"digits = {digits!r}: must be an integer >= 15")
    subs = exact_benchmark_values()
    return {k: m.xreplace(subs).evalf(digits) for k, m in symbolic_matrices().items()}


_RECIPROCAL_TRIG = {
    sm.tan: lambda a: sm.sin(a) / sm.cos(a),
    sm.cot: lambda a: sm.cos(a) / sm.sin(a),
    sm.sec: lambda a: 1 / sm.cos(a),
    sm.csc: lambda a: 1 / sm.sin(a),
}


def is_zero_trig(expr: sm.Expr | float) -> bool:
    r"""Whether ``expr`` is identically zero, decided by polynomial algebra (no ``simplify``).

    For rational functions of symbols and of the sines and cosines of symbols
    (the form of every expression of the benchmark; tangents, secants and
    sums or multiples of angles are rewritten into them first): each
    :math:`\sin a, \cos a` is replaced by new variables :math:`s_a, c_a`, the
    expression is brought to one fraction, and its expanded numerator is
    divided by :math:`s_a^2 + c_a^2 - 1` as a polynomial in :math:`s_a`. The
    expression is zero if and only if the remainder is: the remainder is
    linear in :math:`s_a`, and a polynomial :math:`r_0(c_a) + r_1(c_a)\,s_a`
    that vanishes at both :math:`s_a = \pm\sqrt{1 - c_a^2}` has
    :math:`r_0 = r_1 = 0`. Deterministic, unlike :func:`sympy.simplify`,
    whose result and run time depend on its heuristics.

    Parameters
    ----------
    expr
        A SymPy expression (or a number).

    Returns
    -------
    bool
        Whether ``expr`` is zero for all values of its symbols.

    Raises
    ------
    ValueError
        For other functions (a square root of a symbol, a sine of a product
        of symbols, ...), where the test would not be exact.

    Examples
    --------
    >>> x, y = sm.symbols("x y")
    >>> is_zero_trig(sm.sin(x)**2 + sm.cos(x)**2 - 1), is_zero_trig(sm.sin(2*x) - sm.sin(x))
    (True, False)
    >>> is_zero_trig(sm.tan(x) * sm.cos(x) - sm.sin(x)), is_zero_trig(sm.cos(x + y) - sm.cos(x))
    (True, False)
    >>> is_zero_trig(sm.sqrt(x))
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: expr = sqrt(x): not a rational function of symbols and their sines and cosines
    """
    expr = sm.sympify(expr)
    if expr == 0:
        return True
    expr = sm.expand_trig(
        expr.replace(lambda e: type(e) in _RECIPROCAL_TRIG, lambda e: _RECIPROCAL_TRIG[type(e)](*e.args))
    )
    angles = sorted({f.args[0] for f in expr.atoms(sm.sin, sm.cos)}, key=sm.default_sort_key)
    bad = [a for a in angles if not isinstance(a, sm.Symbol)]
    if bad:
        raise ArgumentError(f"expr has sines or cosines of {bad}: is_zero_trig needs those of symbols")
    pairs = [(sm.Dummy(f"s_{a}"), sm.Dummy(f"c_{a}")) for a in angles]
    polynomial = expr.xreplace(
        {f(a): v for a, pair in zip(angles, pairs) for f, v in zip((sm.sin, sm.cos), pair)}
    )
    numerator = sm.numer(sm.together(polynomial))
    if not numerator.is_polynomial(*numerator.free_symbols):
        raise ArgumentError(f"expr = {expr}: not a rational function of symbols and their sines and cosines")
    remainder = sm.expand(numerator)
    for s, c in pairs:
        remainder = sm.rem(remainder, s**2 + c**2 - 1, s)
    return sm.expand(remainder) == 0


def is_symmetric(matrix: sm.Matrix) -> bool:
    r"""Whether a square symbolic matrix is symmetric *identically* in its symbols.

    An off-diagonal pair is equal if its difference is zero after SymPy's
    automatic simplification, or by :func:`is_zero_trig` if it vanishes at
    the benchmark; one exact nonzero value at the benchmark proves the
    matrix is not symmetric.

    Parameters
    ----------
    matrix
        A square SymPy matrix in the parameter symbols (of
        :func:`parameter_symbols`, whose benchmark values decide a nonzero
        difference).

    Returns
    -------
    bool
        Whether ``matrix`` equals its transpose for all parameter values.

    Raises
    ------
    ValueError
        If ``matrix`` is not square.

    Examples
    --------
    >>> m = symbolic_matrices()
    >>> is_symmetric(m["M"]), is_symmetric(m["C1"])
    (True, False)
    """
    if not matrix.is_square:
        raise ArgumentError(f"matrix has shape {matrix.shape}: must be square")
    subs = exact_benchmark_values()
    n = matrix.shape[0]
    for i in range(n):
        for j in range(i + 1, n):
            diff = matrix[i, j] - matrix[j, i]
            if diff == 0:
                continue
            if abs(diff.xreplace(subs).evalf(30)) > 1e-25:
                return False
            if not is_zero_trig(diff):
                return False
    return True


def vanishing_entries(matrices: dict[str, sm.Matrix] | None = None) -> list[tuple[str, int, int]]:
    r"""The entries ``(name, row, column)`` that are identically zero.

    Parameters
    ----------
    matrices
        SymPy matrices by name (default :func:`symbolic_matrices`).

    Returns
    -------
    list of tuple
        ``(name, row, column)`` of each entry that SymPy's automatic
        simplification makes zero, in the order of ``matrices``, row by row.

    Examples
    --------
    >>> vanishing_entries()
    [('C1', 0, 0), ('K2', 0, 0), ('K2', 1, 0)]
    """
    matrices = symbolic_matrices() if matrices is None else matrices
    return [
        (k, i, j) for k, m in matrices.items() for i in range(m.rows) for j in range(m.cols) if m[i, j] == 0
    ]


@functools.lru_cache(maxsize=4)
def _benchmark_floats(symbols: tuple[sm.Symbol, ...]) -> dict[sm.Symbol, sm.Float]:
    """The benchmark's values as 30-digit floats, keyed by the given parameter symbols."""
    p = types.SimpleNamespace(**dict(zip(PARAMETER_NAMES, symbols)))
    return {k: v.evalf(30) for k, v in exact_benchmark_values(p).items()}


def parameter_dependence(expr: sm.Expr, p: types.SimpleNamespace | None = None) -> frozenset[str]:
    r"""Names of the parameters an expression really depends on.

    Each free symbol counts only if changing it changes the value: the
    expression is evaluated at the benchmark (30-digit floats) and with that
    one parameter moved by one part in a million; where the two agree to
    round-off, :func:`is_zero_trig` of the derivative decides. So a symbol
    that cancels is not reported.

    Parameters
    ----------
    expr
        A SymPy expression in the parameter symbols of ``p``.
    p
        A namespace of symbols (default :func:`parameter_symbols`).

    Returns
    -------
    frozenset of str
        The names (:data:`~bikelib.parameters.PARAMETER_NAMES`) of the
        parameters that ``expr`` depends on.

    Raises
    ------
    ValueError
        If ``expr`` has a symbol that is not a parameter of ``p``.

    Examples
    --------
    >>> sorted(parameter_dependence(symbolic_matrices()["K0"][0, 0]))
    ['mB', 'mF', 'mH', 'mR', 'rF', 'rR', 'zB', 'zH']
    >>> parameter_dependence(sm.Symbol("v") * parameter_symbols().mB)
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: expr contains v: not parameter symbols
    """
    p = parameter_symbols() if p is None else p
    name_of = {getattr(p, n): n for n in PARAMETER_NAMES}
    subs = _benchmark_floats(tuple(getattr(p, n) for n in PARAMETER_NAMES))
    expr = sm.sympify(expr)
    strangers = sorted(map(str, expr.free_symbols - set(name_of)))
    if strangers:
        raise ArgumentError(f"expr contains {', '.join(strangers)}: not parameter symbols")
    base = expr.xreplace(subs)
    found = set()
    for sym in expr.free_symbols:
        moved = expr.xreplace({**subs, sym: subs[sym] * (1 + sm.Float("1e-6", 30))})
        if abs(moved - base) > 1e-20 * (1 + abs(base)) or not is_zero_trig(sm.diff(expr, sym)):
            found.add(name_of[sym])
    return frozenset(found)


def dependence_table(
    matrices: dict[str, sm.Matrix] | None = None, p: types.SimpleNamespace | None = None
) -> dict[tuple[str, int, int], frozenset[str]]:
    r"""For every entry ``(name, row, column)``, the parameters it depends on.

    Parameters
    ----------
    matrices
        SymPy matrices by name, in the symbols of ``p`` (default
        :func:`symbolic_matrices` of ``p``).
    p
        A namespace of symbols (default :func:`parameter_symbols`).

    Returns
    -------
    dict
        ``{(name, row, column): names}``, the :func:`parameter_dependence`
        of each entry.

    Examples
    --------
    >>> t = dependence_table()
    >>> sorted(t["K2", 0, 1])[:4], t["K2", 0, 0]
    (['IFyy', 'IRyy', 'lam', 'mB'], frozenset())
    """
    p = parameter_symbols() if p is None else p
    matrices = symbolic_matrices(p) if matrices is None else matrices
    return {
        (k, i, j): parameter_dependence(m[i, j], p)
        for k, m in matrices.items()
        for i in range(m.rows)
        for j in range(m.cols)
    }
