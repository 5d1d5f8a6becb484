r"""Controllers and observers of the linear bicycle: LQR over many speeds, Kalman filter, margins.

Built on the state space of :func:`bikelib.model.state_matrices`; whether a
design is possible at all (controllability, observability) is
:mod:`bikelib.controllability`.

- Bryson's rule for LQR weights; weights are validated (symmetric, ``Q``
  positive semi-definite, ``R`` positive definite, right shapes).
- :func:`lqr` and :func:`lqe` return what ``control.lqr`` and
  ``control.lqe`` return, for a whole batch of systems (many speeds) in one
  step: the stable invariant subspace of the Hamiltonian matrix, batched.
  They exist because they are faster than a loop of python-control calls
  (``make bench``); the tests hold them equal to python-control.
- The closed loop with state feedback or with an observer.
- Exact gain and phase margins at the plant input, by
  ``control.stability_margins``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import control
import numpy as np
from numpy.typing import ArrayLike

from .controllability import input_matrix
from .errors import ArgumentError
from .model import sorted_eigenvalues, state_matrices
from .parameters import BenchmarkParameters
from .validation import as_real_array, as_speeds

__all__ = [
    "bryson_weights",
    "lqr",
    "lqr_gains",
    "lqr_schedule",
    "lqe",
    "closed_loop_eigenvalues",
    "observer_closed_loop",
    "InputMargins",
    "input_margins",
]


def bryson_weights(*maxima: float) -> np.ndarray:
    r"""Diagonal LQR weights from the largest acceptable values (Bryson's rule).

    Each state (or input) is weighted by :math:`1/x_\mathrm{max}^2`, so that
    reaching its largest acceptable value costs the same for all of them;
    ``inf`` leaves a quantity unweighted.

    Parameters
    ----------
    *maxima
        The largest acceptable value of each state (or input), in its unit
        (e.g. [rad], [rad/s], [N m]); ``inf`` for no weight.

    Returns
    -------
    numpy.ndarray
        The diagonal weight matrix ``(k, k)`` for ``k`` maxima, in the inverse
        square of each quantity's unit.

    Raises
    ------
    ValueError
        If no maximum is given or one is not positive (zero, negative, nan).

    Examples
    --------
    >>> bryson_weights(0.5, np.inf, 2.0).tolist()
    [[4.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.25]]
    """
    m = np.asarray(maxima, dtype=float)
    if m.ndim != 1 or m.size == 0 or np.any(~(m > 0)):
        raise ArgumentError(f"maxima = {maxima!r}: need one or more positive values (inf allowed)")
    return np.diag(1.0 / m**2)


def _first(mask: np.ndarray) -> tuple[int, ...]:
    """The index of the first true entry of ``mask`` (``()`` for a true scalar)."""
    return tuple(int(i) for i in np.unravel_index(np.flatnonzero(mask)[0], mask.shape))


def _weight(X: ArrayLike, name: str, n: int, what: str, definite: bool) -> np.ndarray:
    """A weight (or covariance) ``X`` checked: shape ``(..., n, n)``, finite, symmetric, (semi-)definite."""
    X = as_real_array(X, name, finite=False)  # not finite: refused below, with the rule
    if X.ndim < 2 and X.size == 1:
        X = X.reshape(1, 1)
    rule = (
        f"{name} must be a symmetric positive {'' if definite else 'semi-'}definite "
        f"({n}, {n}) matrix, one row and column per {what}"
    )
    if X.ndim < 2 or X.shape[-2:] != (n, n):
        raise ArgumentError(f"{name} has shape {X.shape}: {rule}")
    if not np.all(np.isfinite(X)):
        raise ArgumentError(f"{name} = {X.tolist()!r}: not finite; {rule}")
    scale = np.max(np.abs(X), axis=(-2, -1), keepdims=True)
    asym = np.abs(X - np.swapaxes(X, -1, -2)) > 1e-12 * scale
    if np.any(asym):
        *where, i, j = _first(asym)
        at = tuple(where)
        raise ArgumentError(
            f"{name} = {X[at].tolist()!r}: not symmetric ({name}[{i}, {j}] = {X[at][i, j]:.6g} but "
            f"{name}[{j}, {i}] = {X[at][j, i]:.6g}); {rule}"
        )
    ev = np.linalg.eigvalsh(X)
    tol = 1e-12 * np.max(np.abs(ev), axis=-1, initial=0.0)
    bad = ev[..., 0] <= tol if definite else ev[..., 0] < -tol
    if np.any(bad):
        at = _first(bad)
        prop = "positive definite" if definite else "positive semi-definite"
        raise ArgumentError(
            f"{name} = {X[at].tolist()!r}: not {prop} (smallest eigenvalue {ev[at][0]:.6g}); {rule}"
        )
    return X


def _shapes(
    A: ArrayLike, B: ArrayLike, a: str = "A", b: str = "B"
) -> tuple[np.ndarray, np.ndarray, int, int]:
    """``A`` as ``(..., n, n)`` and ``B`` as ``(..., n, m)`` floats, or ValueError."""
    A, B = as_real_array(A, a), as_real_array(B, b)
    if A.ndim < 2 or A.shape[-1] != A.shape[-2]:
        raise ArgumentError(f"{a} has shape {A.shape}: must be square, (..., n, n)")
    if B.ndim < 2 or B.shape[-2] != A.shape[-1]:
        raise ArgumentError(f"{b} has shape {B.shape}: must be (..., {A.shape[-1]}, m), one row per state")
    return A, B, A.shape[-1], B.shape[-1]


def _riccati(
    A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray, need: str
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stabilising solution of the Riccati equation of a batch, the gain and the closed loop.

    ``need`` says, in a ValueError, what the problem must satisfy.
    """
    n = A.shape[-1]
    batch = np.broadcast_shapes(A.shape[:-2], B.shape[:-2], Q.shape[:-2], R.shape[:-2])
    A = np.broadcast_to(A, batch + A.shape[-2:])
    B = np.broadcast_to(B, batch + B.shape[-2:])
    Rinv_Bt = np.linalg.solve(R, np.swapaxes(B, -1, -2))
    H = np.concatenate(
        [
            np.concatenate([A, -B @ Rinv_Bt], axis=-1),
            np.concatenate([-np.broadcast_to(Q, A.shape), -np.swapaxes(A, -1, -2)], axis=-1),
        ],
        axis=-2,
    )
    lam, V = np.linalg.eig(H)
    margin = np.min(np.abs(lam.real), axis=-1)
    on_axis = np.atleast_1d(margin < 1e-9 * (1 + np.max(np.abs(lam), axis=-1)))
    if np.any(on_axis):
        raise ArgumentError(
            f"system(s) {np.flatnonzero(on_axis).tolist()}: Hamiltonian eigenvalues on the imaginary axis; "
            f"{need}"
        )
    order = np.argsort(lam.real, axis=-1)[..., :n]
    Vs = np.take_along_axis(V, order[..., None, :], axis=-1)
    U1, U2 = Vs[..., :n, :], Vs[..., n:, :]
    sv = np.linalg.svd(U1, compute_uv=False)
    singular = np.atleast_1d(sv[..., -1] < 1e-12 * sv[..., 0])
    if np.any(singular):
        raise ArgumentError(
            f"system(s) {np.flatnonzero(singular).tolist()}: no stabilising Riccati solution; {need}"
        )
    X = np.linalg.solve(np.swapaxes(U1, -1, -2), np.swapaxes(U2, -1, -2))
    S = np.real(X + np.swapaxes(X, -1, -2).conj()) / 2
    K = Rinv_Bt @ S
    E = sorted_eigenvalues(A - B @ K)
    # a mode on the axis that the input cannot move makes a defective pair of Hamiltonian
    # eigenvalues, split by rounding to about 1e-8: caught here, by the closed loop
    marginal = np.atleast_1d(np.max(E.real, axis=-1) >= -1e-9 * (1 + np.max(np.abs(E), axis=-1)))
    if np.any(marginal):
        raise ArgumentError(
            f"system(s) {np.flatnonzero(marginal).tolist()}: the closed loop keeps an eigenvalue on the "
            f"imaginary axis; {need}"
        )
    return K, S, E


def lqr(A: ArrayLike, B: ArrayLike, Q: ArrayLike, R: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""``control.lqr(A, B, Q, R)`` for a batch of systems at once: ``(K, S, E)``.

    Minimises :math:`\int_0^\infty x^T Q x + u^T R u \, dt` with ``u = -K x``.
    The Riccati solution is :math:`S = U_2 U_1^{-1}`, with :math:`[U_1; U_2]`
    spanning the stable invariant subspace of the Hamiltonian matrix
    :math:`\begin{bmatrix} A & -BR^{-1}B^T \\ -Q & -A^T \end{bmatrix}`,
    found for every system of the batch in one ``numpy.linalg.eig`` call
    (Astrom & Murray 2008, ch. 6, treat the LQR problem). The results are
    those of ``control.lqr`` at each system, to about ``1e-12`` relative
    (the tests hold them to ``1e-10``); it exists because it is faster than a
    loop of ``control.lqr`` (``make bench``).

    Parameters
    ----------
    A, B
        Shapes ``(..., n, n)`` and ``(..., n, m)``.
    Q, R
        Weights, ``(n, n)`` symmetric positive semi-definite and ``(m, m)``
        symmetric positive definite (or batches that broadcast); a scalar
        ``R`` for one input.

    Returns
    -------
    K : numpy.ndarray
        Gains, ``(..., m, n)``.
    S : numpy.ndarray
        Solution of the Riccati equation, ``(..., n, n)``.
    E : numpy.ndarray
        Closed-loop eigenvalues (of ``A - B K``), ``(..., n)``, complex, sorted
        by real part, then imaginary part (``control.lqr`` returns them in the
        order of ``numpy.linalg.eig``).

    Raises
    ------
    ValueError
        If ``Q`` or ``R`` has the wrong shape, is not symmetric, or is not
        positive semi-definite (``Q``) or positive definite (``R``); or if a
        system has Hamiltonian eigenvalues on the imaginary axis or no
        stabilising solution (not stabilisable or not detectable).

    Examples
    --------
    >>> import bikelib
    >>> A, B = bikelib.state_matrices(bikelib.benchmark(), [3.0, 5.0])
    >>> K, S, E = lqr(A, B[..., 1:], np.eye(4), 1.0)
    >>> K.shape, S.shape, E.shape, bool(np.all(E.real < 0))
    ((2, 1, 4), (2, 4, 4), (2, 4), True)
    """
    A, B, n, m = _shapes(A, B)
    Q = _weight(Q, "Q", n, "state", definite=False)
    R = _weight(R, "R", m, "input", definite=True)
    return _riccati(A, B, Q, R, "(A, B) must be stabilisable and (Q, A) detectable")


def lqr_gains(A: ArrayLike, B: ArrayLike, Q: ArrayLike, R: ArrayLike) -> np.ndarray:
    """The gains ``K`` of :func:`lqr` alone, ``(..., m, n)`` (``u = -K x``).

    Parameters
    ----------
    A, B
        Shapes ``(..., n, n)`` and ``(..., n, m)``.
    Q, R
        Weights, as in :func:`lqr`: ``(n, n)`` symmetric positive
        semi-definite and ``(m, m)`` symmetric positive definite (or batches
        that broadcast); a scalar ``R`` for one input.

    Returns
    -------
    numpy.ndarray
        Gains, ``(..., m, n)``.

    Raises
    ------
    ValueError
        As :func:`lqr`.

    Examples
    --------
    >>> import bikelib
    >>> A, B = bikelib.state_matrices(bikelib.benchmark(), 5.0)
    >>> K = lqr_gains(A, B[:, 1:], np.eye(4), np.eye(1))
    >>> bool(np.all(np.linalg.eigvals(A - B[:, 1:] @ K).real < 0))
    True
    """
    return lqr(A, B, Q, R)[0]


def lqr_schedule(
    p: BenchmarkParameters,
    speeds: ArrayLike,
    Q: ArrayLike,
    R: ArrayLike,
    inputs: str | Sequence[str] = "T_delta",
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """LQR designed at every speed (a gain schedule), in one batched step: ``(K, S, E)``.

    :func:`lqr` on the state matrices at every speed, with the inputs
    ``inputs``. For ``n`` speeds and ``m`` inputs: gains ``K`` of shape
    ``(n, m, 4)``, Riccati solutions ``S`` ``(n, 4, 4)``, closed-loop
    eigenvalues ``E`` ``(n, 4)`` (no leading axis for a scalar speed); the
    control is ``u = -K(v) x``.

    Parameters
    ----------
    p
        The bicycle.
    speeds
        Forward speed or speeds [m/s], a scalar or 1-D.
    Q, R
        Weights on the four states ``(4, 4)`` and on the ``m`` inputs
        ``(m, m)``, as in :func:`lqr` (a scalar ``R`` for one input).
    inputs
        The input or inputs the controller uses, of
        ``bikelib.model.INPUT_NAMES`` (``"T_phi"``, ``"T_delta"``).

    Returns
    -------
    K : numpy.ndarray
        Gains at each speed, ``(n, m, 4)``.
    S : numpy.ndarray
        Solutions of the Riccati equation, ``(n, 4, 4)``.
    E : numpy.ndarray
        Closed-loop eigenvalues [1/s], ``(n, 4)``, sorted by real part, then
        imaginary part.

    Raises
    ------
    ValueError
        If a speed is invalid, an input name unknown, or as :func:`lqr`.

    Examples
    --------
    >>> import bikelib
    >>> K, S, E = lqr_schedule(bikelib.benchmark(), [3.0, 6.0], np.eye(4), 1.0)
    >>> K.shape, bool(np.all(E.real < 0))
    ((2, 1, 4), True)
    """
    A, B = state_matrices(p, as_speeds(speeds, "speeds"))
    return lqr(A, input_matrix(B, inputs), Q, R)


def lqe(
    A: ArrayLike, G: ArrayLike, C: ArrayLike, QN: ArrayLike, RN: ArrayLike
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""``control.lqe(A, G, C, QN, RN)`` for a batch of systems: the Kalman filter ``(L, P, E)``.

    For :math:`\dot x = Ax + Bu + Gw`, :math:`y = Cx + v` with white noises of
    covariances :math:`E\{ww^T\} = Q_N`, :math:`E\{vv^T\} = R_N`, the
    stationary Kalman filter :math:`\dot{\hat x} = A\hat x + Bu + L(y - C\hat x)`
    has the gain :math:`L = PC^TR_N^{-1}`, where the error covariance
    :math:`P` solves the dual Riccati equation; as in ``control.lqe``, it is
    the LQR problem of :math:`(A^T, C^T)` with weights :math:`GQ_NG^T` and
    :math:`R_N` (:func:`lqr`, batched).

    Parameters
    ----------
    A, G, C
        Shapes ``(..., n, n)``, ``(..., n, g)`` and ``(..., p, n)``.
    QN, RN
        Covariances of the process noise ``(g, g)``, symmetric positive
        semi-definite, and of the sensor noise ``(p, p)``, symmetric positive
        definite (or batches that broadcast).

    Returns
    -------
    L : numpy.ndarray
        Observer gains, ``(..., n, p)``.
    P : numpy.ndarray
        Stationary error covariance, ``(..., n, n)``.
    E : numpy.ndarray
        Eigenvalues of the observer, ``A - L C``, ``(..., n)``, sorted by real
        part, then imaginary part.

    Raises
    ------
    ValueError
        If ``QN`` or ``RN`` breaks its rule (shape, symmetry, definiteness),
        or the problem has no stabilising solution ((C, A) must be
        detectable and (A, G QN G^T) stabilisable).

    Examples
    --------
    >>> A = np.array([[0.0, 1.0], [2.0, 0.0]]); G = np.array([[0.0], [1.0]]); C = np.array([[1.0, 0.0]])
    >>> L, P, E = lqe(A, G, C, 1.0, 1.0)
    >>> bool(np.all(E.real < 0)), bool(np.allclose(L, P @ C.T))
    (True, True)
    """
    A, G, n, g = _shapes(A, G, "A", "G")
    C = as_real_array(C, "C")
    if C.ndim < 2 or C.shape[-1] != n:
        raise ArgumentError(f"C has shape {C.shape}: must be (..., p, {n}), one column per state")
    QN = _weight(QN, "QN", g, "noise input (column of G)", definite=False)
    RN = _weight(RN, "RN", C.shape[-2], "sensor (row of C)", definite=True)
    W = G @ QN @ np.swapaxes(G, -1, -2)
    W = (W + np.swapaxes(W, -1, -2)) / 2
    At, Ct = np.swapaxes(A, -1, -2), np.swapaxes(C, -1, -2)
    Lt, P, _ = _riccati(At, Ct, W, RN, "(C, A) must be detectable and (A, G QN G^T) stabilisable")
    L = np.swapaxes(Lt, -1, -2)
    return L, P, sorted_eigenvalues(A - L @ C)


def closed_loop_eigenvalues(
    p: BenchmarkParameters, speeds: ArrayLike, K: np.ndarray, inputs: str | Sequence[str] = "T_delta"
) -> np.ndarray:
    """Eigenvalues [1/s] of ``A(v) - B K`` at each speed, sorted by real part.

    ``K`` is one gain ``(m, 4)`` used at every speed (fixed gains) or a
    schedule ``(n, m, 4)``.

    Parameters
    ----------
    p
        The bicycle.
    speeds
        Forward speed or ``n`` speeds [m/s], a scalar or 1-D.
    K
        State-feedback gains, ``u = -K x``: ``(m, 4)`` or ``(n, m, 4)``.
    inputs
        The ``m`` inputs ``K`` drives, of ``bikelib.model.INPUT_NAMES``
        (``"T_phi"``, ``"T_delta"``).

    Returns
    -------
    numpy.ndarray
        Complex eigenvalues [1/s], ``(4,)`` for a scalar speed or ``(n, 4)``,
        each row sorted by real part, then imaginary part.

    Examples
    --------
    >>> import bikelib
    >>> p = bikelib.benchmark()
    >>> closed_loop_eigenvalues(p, 5.0, np.zeros((1, 4))).real.round(4).tolist()
    [-14.0784, -0.7753, -0.7753, -0.3229]
    """
    A, B = state_matrices(p, as_speeds(speeds, "speeds"))
    Bu, K = input_matrix(B, inputs), as_real_array(K, "K")
    m, n = Bu.shape[-1], np.shape(A)[0] if np.ndim(A) == 3 else None
    if K.shape not in ((m, 4), (n, m, 4)):
        choices = (
            f"({m}, 4) at one speed" if n is None else f"({m}, 4) for every speed, or ({n}, {m}, 4) per speed"
        )
        raise ArgumentError(f"K has shape {K.shape}: the gains of {m} input(s) are {choices}")
    return sorted_eigenvalues(A - Bu @ K)


def observer_closed_loop(
    A: np.ndarray, B: np.ndarray, C: np.ndarray, K: np.ndarray, L: np.ndarray
) -> np.ndarray:
    r"""State matrix of plant plus observer-based controller (batched).

    The controller is :math:`u = -K\hat x` with the observer
    :math:`\dot{\hat x} = A\hat x + Bu + L(y - C\hat x)`, :math:`y = Cx`.
    In the coordinates :math:`(x, \hat x)`:

    .. math::

        \begin{bmatrix} A & -BK \\ LC & A - BK - LC \end{bmatrix}.

    By the separation principle its eigenvalues are those of
    :math:`A - BK` and of :math:`A - LC`.

    Parameters
    ----------
    A, B, C
        The plant: ``(..., n, n)``, ``(..., n, m)`` and ``(..., p, n)``.
    K
        State-feedback gain on the estimate, ``(..., m, n)``.
    L
        Observer gain, ``(..., n, p)``.

    Returns
    -------
    numpy.ndarray
        The closed-loop state matrix, ``(..., 2n, 2n)``, of the state
        ``(x, x_hat)``.

    Examples
    --------
    >>> A = np.array([[0.0, 1.0], [2.0, 0.0]]); B = np.array([[0.0], [1.0]])
    >>> C = np.array([[1.0, 0.0]]); K = np.array([[4.0, 3.0]]); L = np.array([[5.0], [10.0]])
    >>> np.sort(np.linalg.eigvals(observer_closed_loop(A, B, C, K, L)).real).round(6).tolist()
    [-2.5, -2.5, -2.0, -1.0]
    """
    BK, LC = B @ K, L @ C
    top = np.concatenate(np.broadcast_arrays(A, -BK), axis=-1)
    bottom = np.concatenate(np.broadcast_arrays(LC, A - BK - LC), axis=-1)
    return np.concatenate(np.broadcast_arrays(top, bottom), axis=-2)


def _transfer_function(sys: control.StateSpace) -> control.TransferFunction:
    r"""A single-input, single-output ``sys`` as a transfer function with its true relative degree.

    Converting a state space to a transfer function subtracts characteristic
    polynomials, which leaves rounding noise (about ``1e-14``) where the
    numerator's leading coefficients are exactly zero; that noise would add a
    spurious crossing of the negative real axis at a huge frequency. The
    relative degree ``r`` is that of the first Markov parameter
    :math:`CA^{r-1}B` that is not zero (relative to
    :math:`\|C\|\|A\|^{r-1}\|B\|`), and the numerator keeps its ``n - r + 1``
    lowest coefficients, the highest of which is that Markov parameter.
    """
    A, B, C = sys.A, sys.B, sys.C
    n = A.shape[0]
    tf = control.tf(sys)
    num, den = np.atleast_1d(tf.num[0][0]), np.atleast_1d(tf.den[0][0])
    nA, nB, nC = (np.linalg.norm(X, 2) for X in (A, B, C))
    AkB = B
    for r in range(1, n + 1):
        markov = (C @ AkB).item()
        if abs(markov) > 1e-10 * nC * nA ** (r - 1) * nB:
            break
        AkB = A @ AkB
    else:
        return control.tf([0.0], [1.0])
    num = num[-(n - r + 1) :] if num.size >= n - r + 1 else num
    return control.tf(num, den)


class InputMargins(NamedTuple):
    """Margins of a single-input loop broken at the plant input (arrays over the batch).

    Returned by :func:`input_margins`; the loop is stable for every factor on
    the input between ``lower`` and ``upper``.

    Examples
    --------
    >>> A = np.array([[0.0, 1.0], [1.0, 0.0]]); B = np.array([[0.0], [1.0]])
    >>> m = input_margins(A, B, np.array([[2.0, 1.0]]))
    >>> m._fields, bool(m.lower < 1 < m.upper)
    (('lower', 'upper', 'phase'), True)
    """

    #: Smallest factor on the input for which the loop is stable (0 if none down to 0).
    lower: np.ndarray
    #: Largest factor on the input for which the loop is stable (``inf`` if any increase).
    upper: np.ndarray
    #: Phase margin [deg] at the gain crossover nearest to instability (``inf`` if none).
    phase: np.ndarray


def input_margins(
    A: np.ndarray,
    B: np.ndarray,
    K: np.ndarray,
    C: np.ndarray | None = None,
    L: np.ndarray | None = None,
) -> InputMargins:
    r"""Exact gain and phase margins at the (single) plant input, batched.

    The loop is broken at the plant input: its transfer function is
    :math:`K(sI - A)^{-1}B` for state feedback ``u = -K x``, and
    :math:`K(sI - A + BK + LC)^{-1}L \cdot C(sI - A)^{-1}B` for the
    observer-based controller of :func:`observer_closed_loop` (when ``C`` and
    ``L`` are given). ``control.stability_margins`` finds every frequency
    where it crosses the negative real axis, from the roots of a polynomial
    (exact, no frequency grid). At each crossing a factor :math:`k` on the
    input puts a closed-loop pole on the imaginary axis, and only there can
    stability change; so the loop is stable for every factor between the
    nearest crossing factor below 1 (``lower``, 0 if none) and the nearest
    above 1 (``upper``, ``inf`` if none). ``phase`` is the phase margin
    [deg], the one nearest to zero over the gain crossovers.

    Parameters
    ----------
    A, B
        The plant, ``(..., n, n)`` and ``(..., n, 1)`` (one input).
    K
        State-feedback gain, ``u = -K x`` (or ``u = -K x_hat``), ``(..., 1, n)``.
    C, L
        The output matrix ``(..., p, n)`` and the observer gain ``(..., n, p)``
        of an observer-based controller; with ``L`` ``None``, state feedback
        (``C`` is not used then).

    Returns
    -------
    InputMargins
        ``lower`` and ``upper`` factors [-] and ``phase`` margin [deg], each an
        array of the batch's shape (``()`` for one system).

    Raises
    ------
    ValueError
        If the input is not single, or the nominal loop (factor 1) is unstable.

    Examples
    --------
    >>> A = np.array([[0.0, 1.0], [1.0, 0.0]]); B = np.array([[0.0], [1.0]])
    >>> m = input_margins(A, B, np.array([[2.0, 1.0]]))
    >>> round(float(m.lower), 12), float(m.upper), round(float(m.phase), 2)
    (0.5, inf, 29.71)
    """
    A, B, n, m = _shapes(A, B)
    if m != 1:
        raise ArgumentError(f"B has {m} columns: margins at the plant input need a single input")
    K = as_real_array(K, "K")
    if L is None:
        Acl = A - B @ K
    else:
        C, L = as_real_array(C, "C"), as_real_array(L, "L")
        Acl = observer_closed_loop(A, B, C, K, L)
    batch = Acl.shape[:-2]
    unstable = np.max(np.linalg.eigvals(Acl).real, axis=-1) >= 0
    if np.any(unstable):
        raise ArgumentError(
            f"system(s) {np.flatnonzero(unstable).tolist()}: the nominal loop (factor 1) "
            "is unstable: no margins"
        )
    lower, upper, phase = np.zeros(batch), np.full(batch, np.inf), np.full(batch, np.inf)
    for i in np.ndindex(*batch):
        Ai, Bi, Ki = (np.broadcast_to(X, batch + X.shape[-2:])[i] for X in (A, B, K))
        loop = control.ss(Ai, Bi, Ki, 0)
        if L is not None and C is not None:  # C is an array wherever L is (checked above)
            Ci, Li = (np.broadcast_to(X, batch + X.shape[-2:])[i] for X in (C, L))
            plant = control.ss(Ai, Bi, Ci, 0)
            controller = control.ss(Ai - Bi @ Ki - Li @ Ci, Li, Ki, 0)
            loop = control.series(plant, controller)
        gm, pm, *_ = control.stability_margins(_transfer_function(loop), returnall=True)
        below, above = gm[gm < 1], gm[gm > 1]
        lower[i] = below.max() if below.size else 0.0
        upper[i] = above.min() if above.size else np.inf
        if pm.size:
            phase[i] = pm[np.argmin(np.abs(pm))]
    return InputMargins(lower, upper, phase)
