r"""The canonical matrices as SymPy expressions, from the same formulas as the numbers.

:func:`symbolic_matrices` evaluates :func:`bikelib.model.matrix_entries` (the
one and only copy of the benchmark's Appendix A) with SymPy symbols instead of
floats, so the symbolic and the numeric matrices cannot drift apart.
"""

from __future__ import annotations

import types
from typing import Any

import sympy as sm

from .model import QUANTITY_NAMES, intermediate_quantities, matrix_entries
from .parameters import PARAMETER_NAMES, BenchmarkParameters

__all__ = ["parameter_symbols", "symbolic_quantities", "symbolic_matrices", "exact_benchmark_values"]


def parameter_symbols() -> types.SimpleNamespace:
    r"""A namespace of real SymPy symbols, one per benchmark parameter.

    Each symbol is named by its parameter (``p.mB``) and prints as its LaTeX
    symbol (:math:`m_B`). Masses, radii, ``w`` and ``g`` are positive.

    >>> p = parameter_symbols()
    >>> sm.latex(p.IBxz), p.mB.is_positive
    ('I_{Bxz}', True)
    """
    positive = {"w", "g", "rR", "rF", "mR", "mB", "mH", "mF"}
    return types.SimpleNamespace(**{
        name: sm.Symbol(BenchmarkParameters.symbol(name), real=True,
                        positive=True if name in positive else None)
        for name in PARAMETER_NAMES
    })


def symbolic_quantities(p: Any = None) -> dict[str, sm.Expr]:
    r"""The intermediate quantities of Appendix A as SymPy expressions.

    Parameters
    ----------
    p
        A namespace of symbols (default :func:`parameter_symbols`).

    >>> q = symbolic_quantities()
    >>> q["mT"]
    m_B + m_F + m_H + m_R
    """
    p = parameter_symbols() if p is None else p
    return intermediate_quantities(p, sm.sin, sm.cos)


def symbolic_matrices(p: Any = None) -> dict[str, sm.Matrix]:
    r"""``{"M": M, "C1": C1, "K0": K0, "K2": K2}`` as 2x2 SymPy matrices.

    Unsimplified: they are exactly the expressions that
    :func:`bikelib.model.canonical_matrices` evaluates with floats.

    >>> K2 = symbolic_matrices()["K2"]
    >>> K2[0, 0], K2[1, 0]
    (0, 0)
    """
    p = parameter_symbols() if p is None else p
    return {k: sm.Matrix(v) for k, v in matrix_entries(p, sm.sin, sm.cos).items()}


def exact_benchmark_values(p: Any = None) -> dict[sm.Symbol, sm.Expr]:
    r"""Substitutions of the benchmark bicycle as exact numbers.

    Decimal values become exact rationals and ``lam`` becomes ``pi/10``,
    so that sines and cosines stay exact.

    >>> s = exact_benchmark_values()
    >>> s[parameter_symbols().lam], s[parameter_symbols().IHxx]
    (pi/10, 1473/25000)
    """
    from .parameters import benchmark

    p = parameter_symbols() if p is None else p
    values = benchmark().to_dict()
    subs = {getattr(p, k): sm.nsimplify(str(v)) for k, v in values.items() if k != "lam"}
    subs[p.lam] = sm.pi / 10
    return subs
