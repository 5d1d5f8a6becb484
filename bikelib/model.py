r"""The linear Carvallo-Whipple bicycle: canonical matrices, state space, eigenvalues.

The equations of motion are (Meijaard et al. 2007, eq. 5.3)

.. math::

    M \ddot q + v C_1 \dot q + (g K_0 + v^2 K_2) q = f,
    \qquad q = (\phi, \delta), \quad f = (T_\phi, T_\delta).

The closed-form expressions of the benchmark's Appendix A exist exactly once,
in :func:`intermediate_quantities` and :func:`matrix_entries`. They are written
with plain arithmetic plus the ``sin``/``cos`` they are given, so the same code
evaluates with floats, with NumPy arrays (many bicycles at once) or with SymPy
symbols (see ``bikelib.symbolic``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping
from typing import TYPE_CHECKING, TypeAlias

import numpy as np
from numpy.typing import ArrayLike

from .errors import ArgumentError, ModelRangeError
from .parameters import BenchmarkParameters, Bicycle, ParameterBatch, check_bicycle
from .validation import (
    as_real_array,
    as_speeds,
    check_batch_size,
    check_model_range,
    in_whole_batch,
    short_repr,
)

if TYPE_CHECKING:  # for the hints only: the numeric model imports none of these at run time
    import types

    import control
    import sympy

__all__ = [
    "Value",
    "ParameterSource",
    "Override",
    "spin_per_radius",
    "intermediate_quantities",
    "matrix_entries",
    "canonical_matrices",
    "state_matrices",
    "speed_matrices",
    "first_order_form",
    "sorted_eigenvalues",
    "state_space",
    "eigenvalues",
    "characteristic_polynomial",
    "polynomial_of_matrices",
    "eigenvalues_in_chunks",
    "in_chunks",
    "each_chunk",
    "chunks",
    "CHUNK",
    "MIN_RELATIVE_DET",
    "entries_to_matrices",
    "STATE_NAMES",
    "INPUT_NAMES",
]

#: Names of the states of the linear model, in order (roll, steer and their rates).
STATE_NAMES = ("phi", "delta", "phi_dot", "delta_dot")
#: Names of the inputs, in order (roll torque and steer torque).
INPUT_NAMES = ("T_phi", "T_delta")

#: The smallest determinant [-] of the mass matrix relative to the product of
#: its diagonal, det M / (M[0, 0] M[1, 1]), that :func:`canonical_matrices`
#: accepts. Below it more than 12 of the 16 digits of det M are lost to
#: cancellation, and the eigenvalues with them; the benchmark has 0.78, the
#: bicycles of the property tests (each body scaled up to a thousandfold)
#: above 1e-9.
MIN_RELATIVE_DET = 1e-12

#: Order of the quantities returned by :func:`intermediate_quantities`.
QUANTITY_NAMES = (
    "mT",
    "xT",
    "zT",
    "ITxx",
    "ITxz",
    "ITzz",
    "mA",
    "xA",
    "zA",
    "IAxx",
    "IAxz",
    "IAzz",
    "uA",
    "IAll",
    "IAlx",
    "IAlz",
    "mu",
    "SR",
    "SF",
    "ST",
    "SA",
)


#: A value of the model's formulas, which is a float, an array (for a batch of
#: bicycles) or, with SymPy's ``sin`` and ``cos``, a SymPy expression.
Value: TypeAlias = "float | np.ndarray | sympy.Expr"
#: Where the formulas read the 26 parameters from (as attributes), which is a
#: bicycle, a batch or a namespace of SymPy symbols (:func:`bikelib.symbolic.parameter_symbols`).
ParameterSource: TypeAlias = "Bicycle | types.SimpleNamespace"
#: A replacement formula ``f(p, q)`` of one intermediate quantity, where ``q``
#: holds the quantities computed before it (see :func:`intermediate_quantities`).
Override: TypeAlias = "Callable[[ParameterSource, dict[str, Value]], Value]"


def spin_per_radius(inertia: Value, radius: Value) -> Value:
    r"""A wheel's spin inertia over its radius, :math:`I_{yy}/r` [kg m], also for a skate.

    Times the forward speed it is the wheel's spin angular momentum. A skate
    (zero radius) does not spin: its spin inertia is zero too
    (:func:`bikelib.parameters.check_physical`), and so is the ratio, the
    limit of a wheel whose spin inertia vanishes with its radius (as
    :math:`m r^2`). Numbers and arrays get 0 there (``nan`` where a zero
    radius comes with spin inertia, which no bicycle has); SymPy
    expressions get the plain quotient.

    Parameters
    ----------
    inertia
        The wheel's spin inertia :math:`I_{yy}` [kg m^2]: a number, an array
        or a SymPy expression.
    radius
        The wheel's radius [m], of the same kind (arrays broadcast together).

    Returns
    -------
    float, numpy.ndarray or sympy.Expr
        :math:`I_{yy}/r` [kg m]: a float for numbers, an array of the
        broadcast shape for arrays, the quotient for symbols.

    Examples
    --------
    >>> spin_per_radius(0.12, 0.3), spin_per_radius(0.0, 0.0)
    (0.4, 0.0)
    >>> spin_per_radius(np.array([0.28, 0.0, 1.0]), np.array([0.35, 0.0, 0.0])).round(12).tolist()
    [0.8, 0.0, nan]
    """
    if not isinstance(radius, (int, float, np.ndarray, np.generic)):
        return inertia / radius  # symbols
    r, i = np.asarray(radius, dtype=float), np.asarray(inertia, dtype=float)
    ratio = np.where(r != 0.0, i / np.where(r != 0.0, r, 1.0), np.where(i == 0.0, 0.0, np.nan))
    return float(ratio) if ratio.ndim == 0 else ratio


def intermediate_quantities(
    p: ParameterSource,
    sin: Callable[[Value], Value] = np.sin,
    cos: Callable[[Value], Value] = np.cos,
    *,
    overrides: Mapping[str, Override] | None = None,
) -> dict[str, Value]:
    r"""The intermediate quantities of the benchmark's Appendix A.

    Totals of the whole bicycle (T), of the front assembly (A = H + F), the
    front assembly's inertia about the steer axis (``IAll`` is
    :math:`I_{A\lambda\lambda}`, ``IAlx``, ``IAlz``), the trail ratio
    :math:`\mu = (c/w)\cos\lambda`, and the gyrostatic coefficients ``SR``,
    ``SF``, ``ST`` and the static moment ``SA``.

    Parameters
    ----------
    p
        The 26 parameters as attributes: a
        :class:`~bikelib.parameters.BenchmarkParameters` (floats), a
        :class:`~bikelib.parameters.ParameterBatch` or a
        :class:`types.SimpleNamespace` of NumPy arrays (evaluated element-wise
        with broadcasting), or a namespace of SymPy symbols
        (:func:`bikelib.symbolic.parameter_symbols`).
    sin, cos
        The sine and cosine to use: ``numpy.sin`` for numbers and arrays,
        ``sympy.sin`` for symbols. The values of the formulas are floats,
        arrays or SymPy expressions accordingly.
    overrides
        Keyword only, for studying *other* formulas (such as a misprint, see
        :mod:`bikelib.thesis`): ``{name: f}`` replaces quantity ``name`` by
        ``f(p, q)``, where ``q`` holds the quantities computed before it; every
        later quantity is then computed from the replaced value. ``None`` (the
        default) is the benchmark.

    Returns
    -------
    dict
        The quantities keyed by the names of ``QUANTITY_NAMES``, in that order
        (masses [kg], lengths [m], inertias [kg m^2], ``mu`` [-], ``S*``
        [kg m]).

    Raises
    ------
    ValueError
        If ``overrides`` names a quantity that does not exist.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> q = intermediate_quantities(benchmark())
    >>> float(q["mT"]), round(float(q["zT"]), 12)
    (94.0, -0.861170212766)

    Replacing ``mA`` changes ``xA`` and everything after it:

    >>> q2 = intermediate_quantities(benchmark(), overrides={"mA": lambda p, q: 14.0})
    >>> float(q2["xA"]) == (0.9 * 4.0 + 1.02 * 3.0) / 14.0
    True
    """
    unknown = sorted(set(overrides or {}) - set(QUANTITY_NAMES))
    if unknown:
        raise ArgumentError(
            f"overrides = {unknown!r}: not intermediate quantities; "
            f"expected some of {', '.join(QUANTITY_NAMES)}"
        )
    replace = dict(overrides or {})
    q: dict[str, Value] = {}

    def let(name: str, value: Value) -> Value:
        """Record one quantity, or its replacement, in order."""
        q[name] = replace[name](p, dict(q)) if name in replace else value
        return q[name]

    mT = let("mT", p.mR + p.mB + p.mH + p.mF)
    xT = let("xT", (p.xB * p.mB + p.xH * p.mH + p.w * p.mF) / mT)
    zT = let("zT", (-p.rR * p.mR + p.zB * p.mB + p.zH * p.mH - p.rF * p.mF) / mT)
    ITxx = let(
        "ITxx",
        (
            p.IRxx
            + p.IBxx
            + p.IHxx
            + p.IFxx
            + p.mR * p.rR**2
            + p.mB * p.zB**2
            + p.mH * p.zH**2
            + p.mF * p.rF**2
        ),
    )
    ITxz = let("ITxz", p.IBxz + p.IHxz - p.mB * p.xB * p.zB - p.mH * p.xH * p.zH + p.mF * p.w * p.rF)
    IRzz, IFzz = p.IRxx, p.IFxx  # the wheels are axisymmetric
    ITzz = let("ITzz", IRzz + p.IBzz + p.IHzz + IFzz + p.mB * p.xB**2 + p.mH * p.xH**2 + p.mF * p.w**2)
    mA = let("mA", p.mH + p.mF)
    xA = let("xA", (p.xH * p.mH + p.w * p.mF) / mA)
    zA = let("zA", (p.zH * p.mH - p.rF * p.mF) / mA)
    IAxx = let("IAxx", p.IHxx + p.IFxx + p.mH * (p.zH - zA) ** 2 + p.mF * (p.rF + zA) ** 2)
    IAxz = let("IAxz", p.IHxz - p.mH * (p.xH - xA) * (p.zH - zA) + p.mF * (p.w - xA) * (p.rF + zA))
    IAzz = let("IAzz", p.IHzz + IFzz + p.mH * (p.xH - xA) ** 2 + p.mF * (p.w - xA) ** 2)
    sl, cl = sin(p.lam), cos(p.lam)
    uA = let("uA", (xA - p.w - p.c) * cl - zA * sl)
    IAll = let("IAll", mA * uA**2 + IAxx * sl**2 + 2 * IAxz * sl * cl + IAzz * cl**2)
    IAlx = let("IAlx", -mA * uA * zA + IAxx * sl + IAxz * cl)
    IAlz = let("IAlz", mA * uA * xA + IAxz * sl + IAzz * cl)
    mu = let("mu", p.c / p.w * cl)
    SR = let("SR", spin_per_radius(p.IRyy, p.rR))
    SF = let("SF", spin_per_radius(p.IFyy, p.rF))
    ST = let("ST", SR + SF)
    SA = let("SA", mA * uA + mu * mT * xT)
    return q


def matrix_entries(
    p: ParameterSource,
    sin: Callable[[Value], Value] = np.sin,
    cos: Callable[[Value], Value] = np.cos,
    *,
    overrides: Mapping[str, Override] | None = None,
) -> dict[
    str,
    tuple[
        tuple[Value, Value],
        tuple[Value, Value],
    ],
]:
    r"""Entries of :math:`M, C_1, K_0, K_2` as nested tuples (benchmark App. A).

    Parameters
    ----------
    p, sin, cos, overrides
        As for :func:`intermediate_quantities` (``overrides`` are passed on
        to it).

    Returns
    -------
    dict
        ``{"M": ((Mpp, Mpd), (Mdp, Mdd)), "C1": ..., "K0": ..., "K2": ...}``,
        each entry a float, an array or a SymPy expression as the
        parameters are. Units: M [kg m^2], C1 [kg m^2/s per m/s = kg m], K0
        [kg m] (times g gives N m/rad), K2 [kg] (times v^2 gives N m/rad).

    Raises
    ------
    ValueError
        If ``overrides`` names a quantity that does not exist.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> e = matrix_entries(benchmark())
    >>> round(float(e["M"][0][0]), 8)
    80.81722
    """
    q = intermediate_quantities(p, sin, cos, overrides=overrides)
    sl, cl = sin(p.lam), cos(p.lam)
    mu, ST, SF, SA = q["mu"], q["ST"], q["SF"], q["SA"]
    mTzT = q["mT"] * q["zT"]
    zero = 0 * p.w  # a zero of the right kind: float, array or SymPy
    M_pd = q["IAlx"] + mu * q["ITxz"]
    M = ((q["ITxx"], M_pd), (M_pd, q["IAll"] + 2 * mu * q["IAlz"] + mu**2 * q["ITzz"]))
    K0 = ((mTzT, -SA), (-SA, -SA * sl))
    K2 = ((zero, (ST - mTzT) / p.w * cl), (zero, (SA + SF * sl) / p.w * cl))
    C1 = (
        (zero, mu * ST + SF * cl + q["ITxz"] / p.w * cl - mu * mTzT),
        (-(mu * ST + SF * cl), q["IAlz"] / p.w * cl + mu * (SA + q["ITzz"] / p.w * cl)),
    )
    return {"M": M, "C1": C1, "K0": K0, "K2": K2}


def _stack(entries: tuple[tuple[ArrayLike, ArrayLike], tuple[ArrayLike, ArrayLike]]) -> np.ndarray:
    """Stack 2x2 nested entries (scalars or broadcastable arrays) to (..., 2, 2)."""
    flat = np.broadcast_arrays(*(np.asarray(e, dtype=float) for row in entries for e in row))
    return np.stack(flat, axis=-1).reshape(flat[0].shape + (2, 2))


def entries_to_matrices(
    entries: Mapping[str, tuple[tuple[ArrayLike, ArrayLike], tuple[ArrayLike, ArrayLike]]],
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The matrices ``(M, C1, K0, K2)`` as arrays from the nested entries of :func:`matrix_entries`.

    Parameters
    ----------
    entries
        The dict of :func:`matrix_entries`: for each of ``"M"``, ``"C1"``,
        ``"K0"``, ``"K2"`` the 2x2 entries as nested tuples, scalars or
        arrays that broadcast together (a batch of bicycles).

    Returns
    -------
    M, C1, K0, K2 : numpy.ndarray
        Float arrays of shape ``(2, 2)``, or ``broadcast_shape + (2, 2)`` for
        array entries [the units of :func:`matrix_entries`].

    Examples
    --------
    >>> from bikelib import benchmark
    >>> M, C1, K0, K2 = entries_to_matrices(matrix_entries(benchmark()))
    >>> M.shape, float(K2[0, 0])
    ((2, 2), 0.0)
    """
    return _stack(entries["M"]), _stack(entries["C1"]), _stack(entries["K0"]), _stack(entries["K2"])


def canonical_matrices(
    p: Bicycle,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The canonical matrices ``(M, C1, K0, K2)`` of the benchmark bicycle model.

    Parameters
    ----------
    p
        A :class:`~bikelib.parameters.BenchmarkParameters`, or a
        :class:`~bikelib.parameters.ParameterBatch` (then every matrix has
        shape ``batch.shape + (2, 2)``); anything else is refused with a
        :class:`TypeError` (:func:`~bikelib.parameters.check_bicycle`).

    Returns
    -------
    M, C1, K0, K2 : numpy.ndarray
        Mass matrix [kg m^2], velocity-damping-like matrix [kg m], gravity
        stiffness [kg m] and velocity-squared stiffness [kg] matrices.

    Raises
    ------
    ValueError
        If the matrices of a physical but absurd bicycle leave the
        floating-point range (``mB = 1e300`` kg), or its mass matrix is
        singular to working precision, its determinant relative to the
        product of the diagonal at most :data:`MIN_RELATIVE_DET` (one body so
        heavy that the others are lost to round-off, ``mB = 1e20`` kg); the
        message names the most extreme parameters.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> M, C1, K0, K2 = canonical_matrices(benchmark())
    >>> M.round(8)
    array([[80.81722   ,  2.31941332],
           [ 2.31941332,  0.29784188]])
    >>> K2.round(8)
    array([[ 0.        , 76.5973459 ],
           [ 0.        ,  2.65431524]])
    """
    return _canonical_matrices(p)


def _canonical_matrices(p: Bicycle, name: str = "p") -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`canonical_matrices`, naming the bicycle ``name`` in a refusal."""
    check_bicycle(p, name)
    try:
        with np.errstate(over="ignore", invalid="ignore"):  # refused below, by name
            M, C1, K0, K2 = entries_to_matrices(matrix_entries(p))
    except OverflowError:  # a power of a python float (numpy's give inf)
        M = C1 = K0 = K2 = np.full(np.shape(p.w) + (2, 2), np.inf)
    finite = np.isfinite(M) & np.isfinite(C1) & np.isfinite(K0) & np.isfinite(K2)
    check_model_range(
        p, np.all(finite, axis=(-2, -1)), "the model's matrices overflow the floating-point range", name
    )
    with np.errstate(all="ignore"):  # a diagonal entry of 0 gives nan: refused
        relative_det = 1.0 - (M[..., 0, 1] / M[..., 0, 0]) * (M[..., 1, 0] / M[..., 1, 1])
    check_model_range(
        p,
        (M[..., 0, 0] > 0) & (M[..., 1, 1] > 0) & (relative_det > MIN_RELATIVE_DET),
        "the model's mass matrix M is singular to working precision (a diagonal entry is 0, or "
        f"det M / (M[0, 0] M[1, 1]) <= MIN_RELATIVE_DET = {MIN_RELATIVE_DET:g}: roll or steer has no "
        "inertia, or it underflows, or one body is so heavy that the others are lost to round-off)",
        name,
    )
    return M, C1, K0, K2


def state_matrices(p: Bicycle, v: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    r"""First-order form :math:`\dot x = A x + B u`, batched over speed.

    The state is ``x = [phi, delta, phi_dot, delta_dot]`` [rad, rad, rad/s,
    rad/s] and the input ``u = [T_phi, T_delta]`` [N m]:

    .. math::

        A = \begin{bmatrix} 0 & I \\ -M^{-1}(g K_0 + v^2 K_2) & -v M^{-1} C_1
        \end{bmatrix}, \qquad B = \begin{bmatrix} 0 \\ M^{-1} \end{bmatrix}.

    Parameters
    ----------
    p
        The bicycle, or a batch of bicycles.
    v
        Forward speed [m/s], a scalar or a 1-D array of ``n`` speeds.

    Returns
    -------
    A, B : numpy.ndarray
        Shapes ``(4, 4)`` and ``(4, 2)`` for a scalar speed, ``(n, 4, 4)`` and
        ``(n, 4, 2)`` for an array, computed in one batched step. For a batch
        of bicycles (``p`` with array attributes of shape ``S``, see
        :func:`canonical_matrices`) the leading shape is
        ``numpy.broadcast_shapes((n,), S)``, e.g. ``(m, 1)`` bicycles times
        ``n`` speeds give ``(m, n, 4, 4)``.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> A, B = state_matrices(benchmark(), [0.0, 5.0])
    >>> A.shape, B.shape
    ((2, 4, 4), (2, 4, 2))
    """
    M, C, K = speed_matrices(p, v)
    with np.errstate(over="ignore", invalid="ignore"):  # refused below, by name
        A, B = first_order_form(M, C, K)
    finite = np.all(np.isfinite(A), axis=(-2, -1)) & np.all(np.isfinite(B), axis=(-2, -1))
    check_model_range(
        p, finite, "the model's state matrices overflow (or underflow) the floating-point range"
    )
    return A, B


def speed_matrices(p: Bicycle, v: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""``(M, C, K)`` with :math:`C = vC_1` and :math:`K = gK_0 + v^2K_2` at speed ``v``.

    The second-order form :math:`M\ddot q + C\dot q + Kq = f` at a given
    speed, batched like :func:`state_matrices`; its dynamic stiffness
    :math:`Ms^2 + Cs + K` is what mode shapes and transmission zeros use.

    Parameters
    ----------
    p
        A bicycle, or a batch of bicycles (array attributes of shape ``S``).
    v
        Forward speed [m/s], a scalar or a 1-D array of ``n`` speeds.

    Returns
    -------
    M, C, K : numpy.ndarray
        [kg m^2], [kg m^2/s], [N m/rad]; leading shape
        ``numpy.broadcast_shapes((n,), S)`` (``M`` keeps the shape of the
        bicycles).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> M, C, K = speed_matrices(benchmark(), [0.0, 5.0])
    >>> C.shape, float(C[0, 0, 1])  # no velocity terms at rest
    ((2, 2, 2), 0.0)
    >>> bool(np.allclose(C[1], 5.0 * canonical_matrices(benchmark())[1]))
    True
    """
    speeds = as_speeds(v)
    M, C1, K0, K2 = canonical_matrices(p)
    vv = speeds[..., None, None]
    g = np.asarray(p.g, dtype=float)[..., None, None]  # a batch may vary g too
    return M, vv * C1, g * K0 + vv**2 * K2


def first_order_form(M: ArrayLike, C: ArrayLike, K: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    r"""First-order form of :math:`M\ddot q + C\dot q + K q = f` for 2x2 matrices.

    .. math::

        A = \begin{bmatrix} 0 & I \\ -M^{-1}K & -M^{-1}C \end{bmatrix},
        \qquad B = \begin{bmatrix} 0 \\ M^{-1} \end{bmatrix},

    for the state :math:`(q, \dot q)`. :func:`state_matrices` is this with
    :math:`C = vC_1` and :math:`K = gK_0 + v^2K_2`; other matrices (such as
    the thesis' misprinted ones, :mod:`bikelib.thesis`) go through the same
    assembly.

    Parameters
    ----------
    M, C, K
        Mass [kg m^2], damping [kg m^2/s] and stiffness [N m/rad] matrices:
        2x2, or stacks that broadcast to ``(..., 2, 2)``; ``M`` invertible.

    Returns
    -------
    A, B : numpy.ndarray
        Shapes ``(..., 4, 4)`` and ``(..., 4, 2)``.

    Examples
    --------
    >>> A, B = first_order_form(np.eye(2), np.zeros((2, 2)), 4.0 * np.eye(2))
    >>> np.linalg.eigvals(A).imag.round(12).tolist()  # two undamped 2 rad/s oscillators
    [2.0, -2.0, 2.0, -2.0]
    """
    # not finite is allowed: state_matrices refuses an overflow by the model's range, naming the bicycle
    M, C, K = (as_real_array(x, name, finite=False) for x, name in ((M, "M"), (C, "C"), (K, "K")))
    for name, x in (("M", M), ("C", C), ("K", K)):
        if x.shape[-2:] != (2, 2):
            raise ArgumentError(f"{name} has shape {x.shape}: the matrices must be (..., 2, 2)")
    with np.errstate(all="ignore"):
        det = M[..., 0, 0] * M[..., 1, 1] - M[..., 0, 1] * M[..., 1, 0]
    if np.any(det == 0):
        raise ArgumentError(f"M = {short_repr(M.tolist())}: the mass matrix must be invertible (det M = 0)")
    Minv = np.linalg.inv(M)
    lower_q, lower_qd = -Minv @ K, -Minv @ C
    batch = np.broadcast_shapes(lower_q.shape[:-2], lower_qd.shape[:-2])
    A = np.zeros(batch + (4, 4))
    A[..., 0, 2] = A[..., 1, 3] = 1.0
    A[..., 2:, :2] = lower_q
    A[..., 2:, 2:] = lower_qd
    B = np.zeros(batch + (4, 2))
    B[..., 2:, :] = Minv
    return A, B


def sorted_eigenvalues(A: np.ndarray) -> np.ndarray:
    """Eigenvalues of a stack of square matrices, each row sorted by real, then imaginary part.

    Parameters
    ----------
    A
        Square matrices, shape ``(..., k, k)``, such as the state matrices
        of :func:`state_matrices` [1/s and 1/s^2 entries].

    Returns
    -------
    numpy.ndarray
        Complex, shape ``(..., k)`` [1/s for state matrices].

    Examples
    --------
    >>> sorted_eigenvalues(np.diag([2.0, -1.0])).tolist()
    [(-1+0j), (2+0j)]
    """
    A = as_real_array(A, "A")
    if A.ndim < 2 or A.shape[-1] != A.shape[-2]:
        raise ArgumentError(f"A has shape {A.shape}: must be square matrices, (..., k, k)")
    ev = np.linalg.eigvals(A).astype(complex)
    order = np.lexsort((ev.imag, ev.real), axis=-1)
    return np.take_along_axis(ev, order, axis=-1)


def state_space(p: BenchmarkParameters, v: float) -> control.StateSpace:
    """A :class:`control.StateSpace` of the bicycle at one speed.

    States ``phi, delta, phi_dot, delta_dot``, inputs ``T_phi, T_delta`` and
    outputs ``phi, delta, phi_dot, delta_dot`` (the full state, ``C = I``);
    pick outputs with python-control's indexing, e.g. ``sys[1, 1]`` for steer
    torque to steer angle, the output the thesis chose.

    Parameters
    ----------
    p
        The bicycle.
    v
        Forward speed [m/s], one number.

    Returns
    -------
    control.StateSpace
        The system :math:`(A, B, I, 0)` of :func:`state_matrices` at ``v``,
        named ``bicycle_v<v>`` (time in [s], angles in [rad], torques in
        [N m]).

    Raises
    ------
    ValueError
        If ``v`` is not a scalar, or not a valid speed.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> sys = state_space(benchmark(), 5.0)
    >>> sys.input_labels, sys.output_labels[1]
    (['T_phi', 'T_delta'], 'delta')
    >>> state_space(benchmark(), [4.0, 5.0])
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: v = [4.0, 5.0]: state_space takes one speed (a scalar)
    """
    import control

    if np.ndim(v) != 0:
        raise ArgumentError(f"v = {v!r}: state_space takes one speed (a scalar)")
    A, B = state_matrices(p, v)
    return control.ss(
        A,
        B,
        np.eye(4),
        np.zeros((4, 2)),
        states=list(STATE_NAMES),
        inputs=list(INPUT_NAMES),
        outputs=list(STATE_NAMES),
        name=f"bicycle_v{float(v):g}",
    )


def eigenvalues(p: BenchmarkParameters, speeds: ArrayLike) -> np.ndarray:
    """Eigenvalues of the uncontrolled bicycle against speed, in one batched call.

    Parameters
    ----------
    p
        The bicycle.
    speeds
        Forward speeds [m/s], scalar or 1-D array of ``n`` speeds.

    Returns
    -------
    numpy.ndarray
        Complex array of shape ``(n, 4)`` [1/s] (``(4,)`` for a scalar), each
        row sorted by real part. The order is *not* a mode labelling.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> ev = eigenvalues(benchmark(), [0.0, 5.0])
    >>> ev.shape
    (2, 4)
    >>> ev[0].real.round(6)
    array([-5.530944, -3.131643,  3.131643,  5.530944])
    """
    return eigenvalues_in_chunks(p, speeds, sort=True)


#: Speeds per chunk of the batched eigenvalue computations, so that memory
#: stays bounded (a few MB of state matrices per chunk) for any number of speeds.
CHUNK = 65_536


def eigenvalues_in_chunks(p: Bicycle, speeds: ArrayLike, sort: bool = True) -> np.ndarray:
    """Eigenvalues of the state matrices over many speeds, ``CHUNK`` speeds at a time.

    The memory used is the result itself (16 bytes per eigenvalue, 64 per
    speed and bicycle) plus one chunk's state matrices, however many bicycles
    and speeds there are (:func:`in_chunks`).

    Parameters
    ----------
    p
        A bicycle or a batch of bicycles.
    speeds
        Forward speeds [m/s], scalar or 1-D.
    sort
        Sort each row by real part (:func:`sorted_eigenvalues`); otherwise
        LAPACK's order.

    Returns
    -------
    numpy.ndarray
        Complex, shape ``(n, 4)`` for ``n`` speeds, ``(4,)`` for a scalar
        speed, ``numpy.broadcast_shapes((n,), S) + (4,)`` for a batch of
        shape ``S`` [1/s].

    Examples
    --------
    >>> from bikelib import benchmark
    >>> v = np.linspace(0.0, 10.0, 5)
    >>> bool(np.array_equal(eigenvalues_in_chunks(benchmark(), v), sorted_eigenvalues(state_matrices(benchmark(), v)[0])))
    True
    """
    v = as_speeds(speeds, "speeds")
    return in_chunks(p, v, sorted_eigenvalues if sort else np.linalg.eigvals, (4,), complex)


def in_chunks(
    p: Bicycle, v: np.ndarray, solve: Callable[[np.ndarray], np.ndarray], tail: tuple[int, ...], dtype: type
) -> np.ndarray:
    """``solve`` of the state matrices of bicycles ``p`` at speeds ``v``, ``CHUNK`` elements at a time.

    The one way the batched functions bound their memory: the batch (the
    broadcast of the bicycles and the speeds, at most
    :data:`bikelib.validation.MAX_BATCH` elements, refused before anything
    is computed) is flattened and computed one chunk at a time into the
    result, so that only one chunk's matrices exist at once.

    Parameters
    ----------
    p
        A bicycle or a batch of bicycles (checked).
    v
        Forward speeds [m/s], checked (:func:`bikelib.validation.as_speeds`).
    solve
        Maps state matrices of shape ``(k, 4, 4)`` to results of shape ``(k,) + tail``.
    tail, dtype
        The shape and type of one element's result.

    Returns
    -------
    numpy.ndarray
        Of shape ``numpy.broadcast_shapes(v.shape, S) + tail``.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> growth = in_chunks(benchmark(), np.array([3.0, 5.0]), lambda A: np.linalg.eigvals(A).real.max(-1), (), float)
    >>> (growth < 0).tolist()
    [False, True]
    """
    shape = np.broadcast_shapes(v.shape, p.shape if isinstance(p, ParameterBatch) else ())
    size = check_batch_size(shape, "p, speeds")
    if size <= CHUNK:
        return solve(state_matrices(p, v)[0])
    out: np.ndarray = np.empty((size,) + tail, dtype=dtype)

    def compute(part: slice, index: tuple[np.ndarray, ...]) -> None:
        bicycles = p.part(index, shape) if isinstance(p, ParameterBatch) else p
        out[part] = solve(state_matrices(bicycles, np.broadcast_to(v, shape)[index])[0])

    each_chunk(shape, compute)
    return out.reshape(shape + tail)


def each_chunk(shape: tuple[int, ...], compute: Callable[[slice, tuple[np.ndarray, ...]], None]) -> None:
    """Call ``compute(part, index)`` for each of the :func:`chunks` of a batch of ``shape``.

    A :class:`~bikelib.errors.ModelRangeError` raised for a chunk is raised again about the
    whole batch: it names the bicycle's index in ``shape``, not in the chunk
    (:func:`bikelib.validation.in_whole_batch`).

    Parameters
    ----------
    shape
        The batch's shape.
    compute
        Computes one chunk (writes its results where the caller keeps them).

    Examples
    --------
    >>> seen = []
    >>> each_chunk((2, 3), lambda part, index: seen.append((part.start, part.stop)))
    >>> seen
    [(0, 6)]
    """
    for part, index in chunks(shape):
        try:
            compute(part, index)
        except ModelRangeError as error:
            raise in_whole_batch(error, part.start, shape) from None


def chunks(shape: tuple[int, ...]) -> Iterator[tuple[slice, tuple[np.ndarray, ...]]]:
    """The chunks of a batch of ``shape``: ``CHUNK`` elements of its flattened form at a time.

    Parameters
    ----------
    shape
        The batch's shape.

    Yields
    ------
    part : slice
        The chunk's elements in the flattened batch.
    index : tuple of numpy.ndarray
        The same elements as indices into ``shape`` (``numpy.unravel_index``).

    Examples
    --------
    >>> [(part.start, part.stop) for part, _ in chunks((3, 50_000))]
    [(0, 65536), (65536, 131072), (131072, 150000)]
    >>> next(chunks((2, 3)))[1]
    (array([0, 0, 0, 1, 1, 1]), array([0, 1, 2, 0, 1, 2]))
    """
    size = math.prod(shape)
    for start in range(0, size, CHUNK):
        stop = min(start + CHUNK, size)
        yield slice(start, stop), np.unravel_index(np.arange(start, stop), shape)


def _mixdet(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """The mixed term of det(X + Y) - det X - det Y for (stacks of) 2x2 matrices."""
    return (
        X[..., 0, 0] * Y[..., 1, 1]
        + X[..., 1, 1] * Y[..., 0, 0]
        - X[..., 0, 1] * Y[..., 1, 0]
        - X[..., 1, 0] * Y[..., 0, 1]
    )


def characteristic_polynomial(p: Bicycle, name: str = "p") -> np.ndarray:
    r"""Coefficients of :math:`\det(M s^2 + v C_1 s + g K_0 + v^2 K_2)` in s and v.

    Parameters
    ----------
    p
        A bicycle, or a batch of bicycles of shape ``S``.
    name
        The argument's name in error messages (a bicycle whose coefficients
        overflow the floating-point range is refused).

    Returns
    -------
    numpy.ndarray
        Array ``a`` of shape ``(5, 5)`` (``S + (5, 5)`` for a batch of
        bicycles of shape ``S``) with ``a[k, j]`` the coefficient of
        :math:`s^k v^j` [kg^2 m^(4-j) s^(k+j-4): the determinant is in
        (N m)^2 = kg^2 m^4 s^-4, s in 1/s and v in m/s]. Each
        coefficient of the quartic in s is a polynomial in v; only the powers
        with ``k + j`` even occur.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> a = characteristic_polynomial(benchmark())
    >>> bool(a[4, 0] > 0), float(a[4, 1])
    (True, 0.0)
    """
    M, C1, K0, K2 = _canonical_matrices(p, name)
    with np.errstate(over="ignore", invalid="ignore"):  # refused below, by name
        a = polynomial_of_matrices(M, C1, K0, K2, p.g)
    # the coefficients, products of two entries of the matrices, overflow where the entries pass
    # about 1e154, and a[4, 0] = det M > 0 underflows to 0 where they are below about 1e-162
    ok = np.all(np.isfinite(a), axis=(-2, -1)) & (a[..., 4, 0] > 0)
    check_model_range(
        p,
        ok,
        "the model's characteristic polynomial overflows (or underflows) the floating-point range",
        name,
    )
    return a


def polynomial_of_matrices(
    M: ArrayLike, C1: ArrayLike, K0: ArrayLike, K2: ArrayLike, g: float | np.ndarray
) -> np.ndarray:
    r"""Coefficients of :math:`\det(M s^2 + v C_1 s + g K_0 + v^2 K_2)` for given matrices.

    :func:`characteristic_polynomial` is this for the benchmark's matrices of
    a bicycle; other matrices of the same form (such as the thesis'
    misprinted ones, :mod:`bikelib.thesis`) use it too.

    Parameters
    ----------
    M, C1, K0, K2
        2x2 matrices, or stacks of shape ``S + (2, 2)``.
    g
        Gravity [m/s^2], a scalar or an array of shape ``S``.

    Returns
    -------
    numpy.ndarray
        Shape ``S + (5, 5)``, as :func:`characteristic_polynomial`.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> a = polynomial_of_matrices(*canonical_matrices(benchmark()), 9.81)
    >>> bool(np.array_equal(a, characteristic_polynomial(benchmark())))
    True
    """
    M, C1, K0, K2 = (np.asarray(x, dtype=float) for x in (M, C1, K0, K2))
    det = np.linalg.det
    a = np.zeros(M.shape[:-2] + (5, 5))
    a[..., 4, 0] = det(M)
    a[..., 3, 1] = _mixdet(M, C1)
    a[..., 2, 0] = g * _mixdet(M, K0)
    a[..., 2, 2] = _mixdet(M, K2) + det(C1)
    a[..., 1, 1] = g * _mixdet(C1, K0)
    a[..., 1, 3] = _mixdet(C1, K2)
    a[..., 0, 0] = g**2 * det(K0)
    a[..., 0, 2] = g * _mixdet(K0, K2)
    a[..., 0, 4] = det(K2)
    return a
