r"""Controllability and observability of the linear bicycle, exactly, against speed.

Everything here works on the state space of :func:`bikelib.model.state_matrices`
(state ``phi, delta, phi_dot, delta_dot``, inputs ``T_phi, T_delta``) and is
batched over speed: one call handles a whole array of speeds.

- Controllability and observability matrices per input or sensor set, their
  singular values against speed, and the *exact* speeds where one input or
  one sensor loses its grip on the bicycle: roots of the determinant of the
  controllability (observability) matrix, a polynomial in ``v``, refined by
  bracketing to ``1e-12`` m/s.
- The Popov-Belevitch-Hautus (PBH) test, which names the mode that is lost.
- Zeros of the transfer functions from steer torque to roll and to steer.

Controllers and observers are designed in :mod:`bikelib.design`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

import numpy as np
from numpy.polynomial import chebyshev as Ch
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from .errors import ArgumentError, ArgumentTypeError
from .model import (
    INPUT_NAMES,
    STATE_NAMES,
    canonical_matrices,
    speed_matrices,
    state_matrices,
)
from .parameters import BenchmarkParameters
from .validation import check_speed_range, short_repr

__all__ = [
    "SENSORS",
    "input_matrix",
    "output_matrix",
    "controllability_matrices",
    "observability_matrices",
    "singular_values",
    "uncontrollable_speeds",
    "unobservable_speeds",
    "steer_uncontrollable_speeds",
    "pbh_lost_mode",
    "steer_torque_zeros",
    "roll_zero_speed",
]

#: The index of the state that each named sensor measures (a row of ``C``).
SENSORS = {name: k for k, name in enumerate(STATE_NAMES)}


def _names(signals: str | Sequence[str], known: Sequence[str], what: str) -> list[str]:
    """Validate one name or a sequence of names of inputs or sensors."""
    if isinstance(signals, str):
        names = [signals]
    elif isinstance(signals, Iterable):
        names = list(signals)
    else:
        raise ArgumentTypeError(
            f"{what} = {signals!r}: must be a name or a list of names (of {', '.join(known)}), "
            f"not {type(signals).__name__}"
        )
    if not names:
        raise ArgumentError(f"{what} = {signals!r}: name at least one of {', '.join(known)}")
    for name in names:
        if not isinstance(name, str) or name not in known:
            raise ArgumentError(f"{what} = {name!r}: not one of {', '.join(known)}")
    return names


def input_matrix(B: np.ndarray, inputs: str | Sequence[str] = "T_delta") -> np.ndarray:
    """The columns of ``B`` (shape ``(..., n, 2)``) of the named inputs.

    Parameters
    ----------
    B
        Input matrices of :func:`bikelib.model.state_matrices`, columns
        ``T_phi, T_delta`` [1/(kg m^2)].
    inputs
        ``"T_phi"``, ``"T_delta"`` or a list of them, in the order wanted.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., n, m)`` for ``m`` inputs [1/(kg m^2)].

    Raises
    ------
    ValueError
        If an input is not one of ``T_phi, T_delta``, or none is named.

    Examples
    --------
    >>> import bikelib
    >>> _, B = bikelib.state_matrices(bikelib.benchmark(), 5.0)
    >>> input_matrix(B, "T_delta").shape
    (4, 1)
    """
    cols = [INPUT_NAMES.index(name) for name in _names(inputs, INPUT_NAMES, "inputs")]
    return B[..., cols]


def output_matrix(sensors: str | Sequence[str] = "delta", n_states: int = 4) -> np.ndarray:
    """The output matrix ``C`` of a set of sensors, each measuring one state.

    Parameters
    ----------
    sensors
        A state name of :data:`SENSORS` (``"phi"``, ``"delta"``,
        ``"phi_dot"``, ``"delta_dot"``) or a list of them, one row each.
    n_states
        The number of states, the columns of ``C``.

    Returns
    -------
    numpy.ndarray
        Shape ``(k, n_states)`` for ``k`` sensors, rows of the identity [-].

    Raises
    ------
    ValueError
        If a sensor is not a state name, or none is named.

    Examples
    --------
    >>> output_matrix(["delta", "phi_dot"])
    array([[0., 1., 0., 0.],
           [0., 0., 1., 0.]])
    >>> output_matrix("roll")
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: sensors = 'roll': not one of phi, delta, phi_dot, delta_dot
    """
    rows = [SENSORS[name] for name in _names(sensors, STATE_NAMES, "sensors")]
    if (
        isinstance(n_states, bool)
        or not isinstance(n_states, (int, np.integer))
        or n_states < len(STATE_NAMES)
    ):
        raise ArgumentError(
            f"n_states = {short_repr(n_states)}: must be an integer of at least {len(STATE_NAMES)} "
            f"(the sensors measure the states {', '.join(STATE_NAMES)})"
        )
    return np.eye(n_states)[rows]


def _krylov(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``[B, AB, A^2 B, ..., A^{n-1} B]`` batched over leading axes."""
    blocks = [np.broadcast_to(B, A.shape[:-2] + B.shape[-2:])]
    for _ in range(A.shape[-1] - 1):
        blocks.append(A @ blocks[-1])
    return np.concatenate(blocks, axis=-1)


def controllability_matrices(
    p: BenchmarkParameters, v: ArrayLike, inputs: str | Sequence[str] = "T_delta"
) -> np.ndarray:
    r"""Controllability matrices :math:`[B, AB, A^2B, A^3B]` against speed.

    Parameters
    ----------
    p
        The bicycle.
    v
        Forward speed [m/s], scalar or 1-D array of ``n`` speeds.
    inputs
        ``"T_delta"`` (steer torque, the rider's hands), ``"T_phi"`` (roll
        torque, a lean of the upper body) or both.

    Returns
    -------
    numpy.ndarray
        Shape ``(n, 4, 4 m)`` for ``m`` inputs (``(4, 4 m)`` for a scalar
        speed).

    Examples
    --------
    >>> import bikelib
    >>> W = controllability_matrices(bikelib.benchmark(), [2.0, 5.0])
    >>> W.shape, np.linalg.matrix_rank(W).tolist()
    ((2, 4, 4), [4, 4])
    """
    A, B = state_matrices(p, v)
    return _krylov(A, input_matrix(B, inputs))


def observability_matrices(
    p: BenchmarkParameters, v: ArrayLike, sensors: str | Sequence[str] = "delta"
) -> np.ndarray:
    r"""Observability matrices :math:`[C; CA; CA^2; CA^3]` against speed.

    Parameters
    ----------
    p
        The bicycle.
    v
        Forward speed [m/s], scalar or 1-D array of ``n`` speeds.
    sensors
        The measured states: ``"delta"`` (steer angle, the output of the
        thesis), ``"phi_dot"`` (roll rate, a gyro), ``"phi"``,
        ``"delta_dot"``, or a list of them.

    Returns
    -------
    numpy.ndarray
        Shape ``(n, 4 k, 4)`` for ``k`` sensors (``(4 k, 4)`` for a scalar
        speed).

    Examples
    --------
    >>> import bikelib
    >>> observability_matrices(bikelib.benchmark(), 5.0, ["delta", "phi_dot"]).shape
    (8, 4)
    """
    A, _ = state_matrices(p, v)
    C = output_matrix(sensors)
    return np.swapaxes(_krylov(np.swapaxes(A, -1, -2), C.T), -1, -2)


def singular_values(W: np.ndarray) -> np.ndarray:
    """Singular values of a batch of matrices, largest first (shape ``(..., k)``).

    The ratio of the smallest to the largest measures how close the
    bicycle is to losing controllability (observability) at each speed.

    Parameters
    ----------
    W
        Matrices of shape ``(..., r, c)``, such as those of
        :func:`controllability_matrices`.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., k)`` with ``k = min(r, c)``, in the unit of the
        entries.

    Examples
    --------
    >>> singular_values(np.diag([3.0, 1e-3])).tolist()
    [3.0, 0.001]
    """
    return np.linalg.svd(W, compute_uv=False)


def _pieces(lo: float, hi: float) -> list[tuple[float, float]]:
    """``[lo, hi]`` cut into pieces whose ends differ by at most a factor 10 (the first ends at 10).

    On each piece the determinant's values span a limited range, so its
    Chebyshev interpolation keeps the small roots that one interpolation over
    the whole range would drown in round-off (over 0-1000 m/s the root at
    0.025 m/s moved to 0.034 m/s).

    >>> _pieces(0.0, 1000.0)
    [(0.0, 10.0), (10.0, 100.0), (100.0, 1000.0)]
    >>> _pieces(2.0, 5.0)
    [(2.0, 5.0)]
    >>> _pieces(-20.0, 5.0)
    [(-20.0, -10.0), (-10.0, 0.0), (0.0, 5.0)]
    """
    if lo < 0.0:  # backwards: the mirror image of the pieces of [max(0, -hi), -lo]
        back = [(-b, 0.0 - a) for a, b in reversed(_pieces(max(0.0, -hi), -lo))]
        return back + (_pieces(0.0, hi) if hi > 0.0 else [])
    pieces, start = [], lo
    while start < hi:
        end = min(hi, max(10.0, 10.0 * start))
        pieces.append((start, end))
        start = end
    return pieces


def _rank_loss_speeds(
    det: Callable[[np.ndarray], np.ndarray], v_range: tuple[float, float], degree: int
) -> np.ndarray:
    """Real roots in ``v_range`` of ``det(v)``, a polynomial in v of at most ``degree``.

    On each piece of :func:`_pieces` the polynomial is interpolated exactly
    at Chebyshev points, its roots found, and every real root refined by
    Brent's method on ``det`` itself (tolerance 1e-13 m/s) where it changes
    sign.
    """
    lo, hi = check_speed_range(v_range)
    found: list[float] = []
    for a, b in _pieces(lo, hi):
        for v in _piece_roots(det, a, b, degree):
            if not found or v - found[-1] > 1e-9 * max(1.0, v):
                found.append(v)
    return np.array(found)


def _piece_roots(det: Callable[[np.ndarray], np.ndarray], lo: float, hi: float, degree: int) -> list[float]:
    """The roots of ``det`` in ``[lo, hi]`` (see :func:`_rank_loss_speeds`), sorted."""
    nodes = np.cos(np.pi * (np.arange(degree + 1) + 0.5) / (degree + 1))
    coef = Ch.chebfit(nodes, det(lo + (nodes + 1) * (hi - lo) / 2), degree)
    roots = Ch.chebroots(coef)
    scale = np.max(np.abs(coef))
    tol = 1e-6
    real = roots[(np.abs(roots.imag) < tol) & (roots.real > -1 - tol) & (roots.real < 1 + tol)].real
    speeds = []
    for r in np.sort(real):
        v = lo + (r + 1) * (hi - lo) / 2
        a, b = v - 1e-6 * (hi - lo), v + 1e-6 * (hi - lo)
        fa, fb = det(np.array([a, b]))
        if fa * fb < 0:
            v = brentq(lambda s: float(det(np.array([s]))[0]), a, b, xtol=1e-13, rtol=1e-15)
        elif abs(Ch.chebval(r, coef)) > 1e-9 * scale:
            continue
        if lo <= v <= hi:
            speeds.append(float(v))
    return sorted(speeds)


def uncontrollable_speeds(
    p: BenchmarkParameters,
    inputs: str | Sequence[str] = "T_delta",
    v_range: tuple[float, float] = (0.0, 10.0),
) -> np.ndarray:
    r"""The exact speeds [m/s] in ``v_range`` where the bicycle is not controllable.

    For one input the controllability matrix is square and its determinant
    is a polynomial in ``v`` of degree at most 12 (column ``k`` of
    :math:`A^k B` has degree ``2k``): its real roots are the speeds where the
    rank drops. For both inputs together the rank can drop only where it
    drops for each input alone (a left eigenvector orthogonal to both
    columns is orthogonal to each), so those common speeds are kept if the
    PBH test confirms them.

    Parameters
    ----------
    p
        The bicycle.
    inputs
        ``"T_delta"``, ``"T_phi"`` or both (a list).
    v_range
        The speeds searched, ``(v_min, v_max)`` [m/s]
        (:func:`bikelib.validation.check_speed_range`).

    Returns
    -------
    numpy.ndarray
        The speeds, ascending, 1-D (empty if there is none) [m/s].

    Examples
    --------
    >>> import bikelib
    >>> uncontrollable_speeds(bikelib.benchmark(), "T_delta").round(9).tolist()
    [0.025077854, 1.411024357]
    """

    def pair(v: np.ndarray, names: list[str]) -> tuple[np.ndarray, np.ndarray]:
        A, B = state_matrices(p, v)
        return A, input_matrix(B, names)

    return _lost_rank_speeds(pair, _names(inputs, INPUT_NAMES, "inputs"), v_range)


def unobservable_speeds(
    p: BenchmarkParameters,
    sensors: str | Sequence[str] = "delta",
    v_range: tuple[float, float] = (0.0, 10.0),
) -> np.ndarray:
    """The exact speeds [m/s] in ``v_range`` where the sensors do not observe the bicycle.

    The dual of :func:`uncontrollable_speeds` (determinant of the
    observability matrix of each sensor, then the common speeds of a set).

    Parameters
    ----------
    p
        The bicycle.
    sensors
        A state name or a list of them, as for :func:`observability_matrices`.
    v_range
        The speeds searched, ``(v_min, v_max)`` [m/s]
        (:func:`bikelib.validation.check_speed_range`).

    Returns
    -------
    numpy.ndarray
        The speeds, ascending, 1-D (empty if there is none) [m/s].

    Examples
    --------
    >>> import bikelib
    >>> unobservable_speeds(bikelib.benchmark(), "phi_dot").round(6).tolist()
    [0.333929, 5.386395, 6.024262]
    >>> unobservable_speeds(bikelib.benchmark(), ["delta", "phi_dot"]).tolist()
    []
    """

    def dual(v: np.ndarray, names: list[str]) -> tuple[np.ndarray, np.ndarray]:
        """Observability of (A, C) is controllability of the dual pair (A^T, C^T)."""
        A, _ = state_matrices(p, v)
        return np.swapaxes(A, -1, -2), output_matrix(names).T

    return _lost_rank_speeds(dual, _names(sensors, STATE_NAMES, "sensors"), v_range)


def _lost_rank_speeds(
    pair: Callable[[np.ndarray, list[str]], tuple[np.ndarray, np.ndarray]],
    names: list[str],
    v_range: tuple[float, float],
) -> np.ndarray:
    """The speeds where the pair ``(A, B) = pair(v, names)`` is not controllable.

    Per name the roots of ``det [B, AB, A^2B, A^3B]`` (degree at most 12 in ``v``); for several names,
    the speeds common to all, kept where the PBH test confirms them.
    """

    def determinant(name: str) -> Callable[[np.ndarray], np.ndarray]:
        return lambda v: np.linalg.det(_krylov(*pair(v, [name])))

    single = [_rank_loss_speeds(determinant(name), v_range, 12) for name in names]
    return _common_speeds(single, lambda v: _pbh(*pair(v, names))[1])


def _common_speeds(single: list[np.ndarray], pbh_residual: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
    """Speeds found for every signal alone; for a set, those the PBH test confirms."""
    if len(single) == 1:
        return single[0]
    first = single[0]
    keep = np.array([all(np.any(np.abs(s - v) < 1e-7) for s in single[1:]) for v in first], bool)
    cand = first[keep]
    if cand.size == 0:
        return cand
    return cand[pbh_residual(cand) < 1e-8]


def _pbh(A: np.ndarray, B: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each eigenvalue of A, smallest singular value of [A - lam I, B]; the worst one."""
    lam = np.linalg.eigvals(A)
    n = A.shape[-1]
    shifted = A[..., None, :, :] - lam[..., :, None, None] * np.eye(n)
    Bs = np.broadcast_to(B[..., None, :, :], shifted.shape[:-1] + (B.shape[-1],))
    sigma = np.linalg.svd(np.concatenate([shifted, Bs], axis=-1), compute_uv=False)[..., -1]
    worst = np.argmin(sigma, axis=-1)
    pick = np.take_along_axis
    return pick(lam, worst[..., None], -1)[..., 0], pick(sigma, worst[..., None], -1)[..., 0]


def pbh_lost_mode(
    p: BenchmarkParameters, v: ArrayLike, inputs: str | Sequence[str] = "T_delta"
) -> tuple[np.ndarray, np.ndarray]:
    r"""The PBH test: which mode is hardest to reach from the inputs, at each speed.

    The pair ``(A, B)`` is controllable iff :math:`[A - \lambda I,\; B]`
    has full rank for every eigenvalue :math:`\lambda` of ``A``. For each
    speed this returns the eigenvalue whose PBH matrix is closest to rank
    deficient and that matrix's smallest singular value (zero exactly where
    the mode is lost).

    Parameters
    ----------
    p
        The bicycle.
    v
        Forward speed [m/s], scalar or 1-D array of ``n`` speeds.
    inputs
        ``"T_delta"``, ``"T_phi"`` or both (a list).

    Returns
    -------
    lam : numpy.ndarray
        The eigenvalue [1/s] (complex), one per speed (shape ``(n,)``, or
        ``()`` for a scalar speed).
    sigma : numpy.ndarray
        The smallest singular value of its PBH matrix [1/s].

    Examples
    --------
    >>> import bikelib
    >>> lam, sigma = pbh_lost_mode(bikelib.benchmark(), 1.4110243567569)
    >>> round(float(lam.real), 4), bool(sigma < 1e-8)
    (-3.1347, True)
    """
    A, B = state_matrices(p, v)
    return _pbh(A, input_matrix(B, inputs))


def steer_uncontrollable_speeds(p: BenchmarkParameters) -> tuple[np.ndarray, np.ndarray]:
    r"""Closed form of the speeds where steer torque loses a mode, and that mode.

    An independent second method. With steer torque alone,
    :math:`(s, v)` is uncontrollable iff a left null vector of
    :math:`P(s) = M s^2 + v C_1 s + g K_0 + v^2 K_2` is orthogonal to
    :math:`(0, 1)`, i.e. the whole *roll row* of :math:`P(s)` vanishes.
    As :math:`C_{1\phi\phi} = K_{2\phi\phi} = 0` (benchmark eq. A.1) the
    first entry gives :math:`s = \pm s_0`,
    :math:`s_0 = \sqrt{-g K_{0\phi\phi}/M_{\phi\phi}}` (the rigid bicycle
    falling over like an inverted pendulum with its steer locked at zero),
    and the second entry is a quadratic in ``v`` for each sign.

    Parameters
    ----------
    p
        The bicycle.

    Returns
    -------
    speeds : numpy.ndarray
        The real non-negative roots [m/s], sorted.
    modes : numpy.ndarray
        The eigenvalue lost at each speed [1/s] (``+s0`` or ``-s0``).

    Raises
    ------
    ValueError
        If :math:`M_{\phi\phi} K_{0\phi\phi} \ge 0` (a centre of mass not
        above the ground): then no real :math:`s_0` exists.

    Examples
    --------
    >>> import bikelib
    >>> v, s = steer_uncontrollable_speeds(bikelib.benchmark())
    >>> v.round(9).tolist(), s.round(4).tolist()
    ([0.025077854, 1.411024357], [3.1347, -3.1347])
    """
    M, C1, K0, K2 = canonical_matrices(p)
    if M[0, 0] * K0[0, 0] >= 0:
        raise ArgumentError(
            f"K0[phi, phi] = {K0[0, 0]!r}: the centre of mass must lie above the ground "
            "(K0[phi, phi] < 0) for the roll row to vanish at a real s"
        )
    s0 = np.sqrt(-p.g * K0[0, 0] / M[0, 0])
    speeds, modes = [], []
    for s in (s0, -s0):
        for r in np.roots([K2[0, 1], C1[0, 1] * s, M[0, 1] * s**2 + p.g * K0[0, 1]]):
            if abs(r.imag) < 1e-12 and r.real >= 0:
                speeds.append(r.real)
                modes.append(s)
    order = np.argsort(speeds)
    return np.array(speeds)[order], np.array(modes)[order]


def steer_torque_zeros(p: BenchmarkParameters, v: ArrayLike) -> dict[str, np.ndarray]:
    r"""Zeros of the transfer functions from steer torque to roll and to steer.

    With :math:`P(s) = M s^2 + v C_1 s + g K_0 + v^2 K_2`, the transfer
    functions are the second column of :math:`P(s)^{-1}`, that is the
    adjugate's column over :math:`\det P(s)` (whose roots, the poles, are
    :func:`bikelib.model.eigenvalues`):

    .. math::

        \frac{\phi}{T_\delta} = \frac{-P_{\phi\delta}(s)}{\det P(s)}, \qquad
        \frac{\delta}{T_\delta} = \frac{P_{\phi\phi}(s)}{\det P(s)}.

    Parameters
    ----------
    p
        The bicycle.
    v
        Forward speed [m/s], scalar or 1-D array of ``n`` speeds.

    Returns
    -------
    dict
        ``"phi"`` and ``"delta"``: complex arrays of shape ``(n, 2)`` (``(2,)``
        for a scalar speed) of the zeros [1/s], sorted by real part.

    Examples
    --------
    >>> import bikelib
    >>> z = steer_torque_zeros(bikelib.benchmark(), 5.0)
    >>> z["delta"].real.round(4).tolist()
    [-3.1347, 3.1347]
    """
    M, C, K = speed_matrices(p, v)
    out = {}
    for name, (i, j) in (("phi", (0, 1)), ("delta", (0, 0))):
        a1, a0 = C[..., i, j], K[..., i, j]
        a2 = np.broadcast_to(M[..., i, j], a1.shape)
        root = np.sqrt((a1**2 - 4 * a2 * a0).astype(complex))
        z = np.stack([(-a1 - root) / (2 * a2), (-a1 + root) / (2 * a2)], axis=-1)
        out[name] = np.take_along_axis(z, np.argsort(z.real, axis=-1), axis=-1)
    return out


def roll_zero_speed(p: BenchmarkParameters) -> float:
    r"""The speed [m/s] below which steer torque to roll has a right-half-plane zero.

    The numerator :math:`M_{\phi\delta}s^2 + vC_{1\phi\delta}s + gK_{0\phi\delta}
    + v^2K_{2\phi\delta}` has a zero in the right half plane while its
    coefficients differ in sign; with :math:`M_{\phi\delta}, C_{1\phi\delta}
    > 0` that is while the last one is negative, below
    :math:`v_z = \sqrt{-gK_{0\phi\delta}/K_{2\phi\delta}}`.

    Parameters
    ----------
    p
        The bicycle.

    Returns
    -------
    float
        :math:`v_z` [m/s].

    Raises
    ------
    ValueError
        Unless the signs of :math:`M_{\phi\delta}, C_{1\phi\delta},
        K_{0\phi\delta}, K_{2\phi\delta}` are ``+, +, -, +`` (as for the
        benchmark), which this speed assumes.

    Examples
    --------
    >>> import bikelib
    >>> round(roll_zero_speed(bikelib.benchmark()), 9)
    0.57699754
    """
    M, C1, K0, K2 = canonical_matrices(p)
    if not (M[0, 1] > 0 and C1[0, 1] > 0 and K0[0, 1] < 0 and K2[0, 1] > 0):
        raise ArgumentError(
            "M[phi, delta], C1[phi, delta], K0[phi, delta], K2[phi, delta] = "
            f"{M[0, 1]!r}, {C1[0, 1]!r}, {K0[0, 1]!r}, {K2[0, 1]!r}: need signs +, +, -, + "
            "(as for the benchmark) for a single zero-crossing speed"
        )
    return float(np.sqrt(-p.g * K0[0, 1] / K2[0, 1]))
