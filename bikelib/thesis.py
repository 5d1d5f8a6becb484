r"""The thesis' formulas *as printed*, to document where they differ from the benchmark.

The thesis (Dias, IME-USP) copies the closed-form expressions of Meijaard et
al. (2007), Appendix A, into its section 1.4 and builds a state-space form in
its section 2.1. A few of its formulas are misprinted. This module evaluates
the printed forms so that the book can show, computed, what each misprint
would do; it never writes a *correct* formula of the model again: the correct
values always come from :mod:`bikelib.model`, and each misprint is injected
into those formulas with the ``overrides`` of
:func:`bikelib.model.intermediate_quantities`, so that it propagates to every
later quantity exactly as it would in the thesis.

The misprints, keyed by the name used in this module (:data:`MISPRINTS`):

``ITxx``
    :math:`I_{Txx}` has :math:`m_H r_H^2 + m_B r_B^2` where the benchmark has
    :math:`m_B z_B^2 + m_H z_H^2`. The symbols :math:`r_B, r_H` are defined
    nowhere in the thesis. Read as the distance of each centre of mass from the
    x axis they would be :math:`|z_B|, |z_H|` and the formula correct; read as
    the distance from the origin (the rear contact point),
    :math:`r^2 = x^2 + z^2`, which is the reading evaluated here.
``zA``
    :math:`z_A = (x_H m_H - r_F m_F)/m_A` where the benchmark has :math:`z_H m_H`.
``SA``
    :math:`S_A = m_A u_A + \mu I_{Txz}` where the benchmark has :math:`\mu m_T x_T`.
``C1``
    :math:`C_{1\phi\delta}` has :math:`(I_{Tzz}/w)\cos\lambda` where the
    benchmark has :math:`(I_{Txz}/w)\cos\lambda`.

The state matrix of the thesis' eqs. 11 and 15, :math:`A = [0, I; CV, KV]`
with :math:`CV = vM^{-1}C_1` and :math:`KV = M^{-1}(gK_0 + v^2K_2)`, is
:func:`thesis_state_matrix`; the benchmark's is
:func:`bikelib.model.state_matrices`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike

from .errors import ArgumentError
from .model import (
    Override,
    ParameterSource,
    Value,
    canonical_matrices,
    entries_to_matrices,
    intermediate_quantities,
    matrix_entries,
)
from .parameters import BenchmarkParameters, Bicycle
from .validation import as_speeds

__all__ = [
    "THESIS_TABLE_1",
    "THESIS_PARAMETER_COUNT",
    "THESIS_TABLE_2",
    "MISPRINTS",
    "thesis_quantities",
    "thesis_matrices",
    "thesis_state_matrix",
    "thesis_input_matrix",
]

#: The thesis' Table 1 as printed (SI units), including the speed ``v`` that
#: it lists among the parameters.
THESIS_TABLE_1: dict[str, float] = {
    "w": 1.02,
    "c": 0.08,
    "lam": math.pi / 10,
    "g": 9.81,
    "v": 5.0,
    "rR": 0.3,
    "mR": 2.0,
    "IRxx": 0.0603,
    "IRyy": 0.12,
    "rF": 0.35,
    "mF": 3.0,
    "IFxx": 0.1405,
    "IFyy": 0.28,
    "xB": 0.3,
    "zB": -0.9,
    "mB": 85.0,
    "IBxx": 9.2,
    "IByy": 11.0,
    "IBzz": 2.8,
    "IBxz": 2.4,
    "xH": 0.9,
    "zH": -0.7,
    "mH": 4.0,
    "IHxx": 0.05892,
    "IHyy": 0.06,
    "IHzz": 0.00708,
    "IHxz": -0.00756,
}

#: The number of parameters the thesis' section 1.2 says define the model.
THESIS_PARAMETER_COUNT = 25

#: The thesis' Table 2 as printed, the self-stable speed range (start, end)
#: [m/s] keyed by the rear frame mass ``mB`` [kg].
THESIS_TABLE_2: dict[float, tuple[float, float]] = {
    50.0: (3.75, 5.06),
    85.0: (4.30, 6.03),
    180.0: (5.55, 8.10),
}


def _itxx_as_printed(
    p: ParameterSource,
    q: dict[str, Value],
) -> Value:
    """I_Txx with m_H r_H^2 + m_B r_B^2, r read as the distance from the origin."""
    rB2 = p.xB**2 + p.zB**2
    rH2 = p.xH**2 + p.zH**2
    return p.IRxx + p.IBxx + p.IFxx + p.IHxx + p.mR * p.rR**2 + p.mH * rH2 + p.mF * p.rF**2 + p.mB * rB2


def _za_as_printed(
    p: ParameterSource,
    q: dict[str, Value],
) -> Value:
    """z_A with x_H m_H in place of z_H m_H."""
    return (p.xH * p.mH - p.rF * p.mF) / q["mA"]


def _sa_as_printed(
    p: ParameterSource,
    q: dict[str, Value],
) -> Value:
    """S_A with mu I_Txz in place of mu m_T x_T."""
    return q["mA"] * q["uA"] + q["mu"] * q["ITxz"]


#: The thesis' misprinted intermediate quantities, as overrides for
#: :func:`bikelib.model.intermediate_quantities` (``"C1"`` is a matrix entry,
#: handled by :func:`thesis_matrices`).
MISPRINTS: dict[str, Override | None] = {
    "ITxx": _itxx_as_printed,
    "zA": _za_as_printed,
    "SA": _sa_as_printed,
    "C1": None,
}


def _check_misprints(misprints: Iterable[str]) -> tuple[str, ...]:
    chosen = tuple(misprints)
    unknown = [m for m in chosen if m not in MISPRINTS]
    if unknown:
        raise ArgumentError(f"misprints = {unknown!r}: unknown; expected some of {', '.join(MISPRINTS)}")
    return chosen


def thesis_quantities(
    p: Bicycle, misprints: Iterable[str] = tuple(MISPRINTS)
) -> dict[str, float | np.ndarray]:
    """The intermediate quantities with some of the thesis' misprints.

    Parameters
    ----------
    p
        The bicycle, or a batch of bicycles (see :func:`bikelib.model.intermediate_quantities`).
    misprints
        Names of :data:`MISPRINTS` to apply (default: all of them); every
        other quantity is the benchmark's.

    Returns
    -------
    dict
        As :func:`bikelib.model.intermediate_quantities` [SI units].

    Examples
    --------
    >>> from bikelib import benchmark
    >>> q = thesis_quantities(benchmark(), ["zA"])
    >>> round(float(q["zA"]), 6), round(float(intermediate_quantities(benchmark())["zA"]), 6)
    (0.364286, -0.55)
    """
    chosen = _check_misprints(misprints)
    overrides = {m: f for m in chosen if (f := MISPRINTS[m]) is not None}
    return intermediate_quantities(p, overrides=overrides)


def thesis_matrices(
    p: Bicycle, misprints: Iterable[str] = tuple(MISPRINTS)
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    r"""``(M, C1, K0, K2)`` computed with some of the thesis' misprints.

    Parameters
    ----------
    p
        The bicycle, or a batch of bicycles.
    misprints
        Names of :data:`MISPRINTS` to apply (default: all). With ``"C1"``,
        the entry :math:`C_{1\phi\delta}` is the thesis' one, which has
        :math:`I_{Tzz}` in place of :math:`I_{Txz}`: the benchmark's entry
        plus :math:`(I_{Tzz} - I_{Txz})\cos\lambda / w`.

    Returns
    -------
    M, C1, K0, K2 : numpy.ndarray
        As :func:`bikelib.model.canonical_matrices`.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> M, C1, K0, K2 = thesis_matrices(benchmark(), ["C1"])
    >>> round(float(C1[0, 1]), 6), round(float(canonical_matrices(benchmark())[1][0, 1]), 6)
    (22.757365, 33.866414)
    """
    chosen = _check_misprints(misprints)
    overrides = {m: f for m in chosen if (f := MISPRINTS[m]) is not None}
    e = matrix_entries(p, overrides=overrides)
    M, C1, K0, K2 = entries_to_matrices(e)
    if "C1" in chosen:
        q = intermediate_quantities(p, overrides=overrides)
        C1 = C1.copy()
        C1[..., 0, 1] += (q["ITzz"] - q["ITxz"]) / p.w * np.cos(p.lam)
    return M, C1, K0, K2


def thesis_state_matrix(p: BenchmarkParameters, v: ArrayLike) -> np.ndarray:
    r"""The state matrix as the thesis' eqs. 11 and 15 print it.

    :math:`A = \begin{bmatrix} 0 & I \\ CV & KV \end{bmatrix}` with
    :math:`CV = vM^{-1}C_1` (eq. 8) and :math:`KV = M^{-1}(gK_0 + v^2K_2)`
    (eq. 9), for the state :math:`x = (\phi, \delta, \dot\phi, \dot\delta)`
    of eq. 10; the matrices are the benchmark's, so that only the layout of
    eq. 11 is the thesis'. Compare :func:`bikelib.model.state_matrices`.

    Parameters
    ----------
    p
        The bicycle.
    v
        Forward speed [m/s], scalar or 1-D array of ``n`` speeds.

    Returns
    -------
    numpy.ndarray
        Shape ``(4, 4)``, or ``(n, 4, 4)`` [1/s^2 and 1/s entries].

    Examples
    --------
    >>> from bikelib import benchmark
    >>> A = thesis_state_matrix(benchmark(), 0.0)
    >>> float(abs(A[2:, :2]).max())  # CV vanishes at rest
    0.0
    """
    speeds = as_speeds(v)
    M, C1, K0, K2 = canonical_matrices(p)
    Minv = np.linalg.inv(M)
    vv = speeds[..., None, None]
    A = np.zeros(speeds.shape + (4, 4))
    A[..., :2, 2:] = np.eye(2)
    A[..., 2:, :2] = vv * (Minv @ C1)  # CV, eq. 8
    A[..., 2:, 2:] = Minv @ (p.g * K0 + vv**2 * K2)  # KV, eq. 9
    return A


def thesis_input_matrix(p: BenchmarkParameters) -> np.ndarray:
    r"""The single input column of the thesis' eq. 15, ``(0, 0, M^-1_21, M^-1_22)``.

    Eq. 12 writes :math:`B = [0; M^{-1}]`, a 4x2 matrix (two inputs), while
    eq. 7 declares a scalar input :math:`u \in \mathbb{R}`; eq. 15 keeps one
    column, written with the entries of the *second row* of :math:`M^{-1}`.
    Because :math:`M` is symmetric, so is :math:`M^{-1}`, and this equals the
    second column of :math:`B`: the steer-torque input :math:`u = T_\delta`.

    Parameters
    ----------
    p
        The bicycle.

    Returns
    -------
    numpy.ndarray
        Shape ``(4, 1)`` [1/(kg m^2)].

    Examples
    --------
    >>> from bikelib import benchmark, state_matrices
    >>> b = thesis_input_matrix(benchmark())
    >>> bool(np.allclose(b[:, 0], state_matrices(benchmark(), 5.0)[1][:, 1], rtol=1e-14))
    True
    """
    M = canonical_matrices(p)[0]
    Minv = np.linalg.inv(M)
    return np.array([[0.0], [0.0], [Minv[1, 0]], [Minv[1, 1]]])
