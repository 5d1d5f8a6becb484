r"""Following a path: the bicycle with heading and lateral position, and simulation.

The linear model of :func:`bikelib.model.state_matrices` says how the bicycle
rolls and steers, not where it goes. Two kinematic states of the rear contact
point add that (linearised about straight-ahead running along the x axis):
the heading :math:`\psi` (yaw angle) [rad] and the lateral position
:math:`y` [m],

.. math::

    \dot\psi = \frac{v\,\delta + c\,\dot\delta}{w}\cos\lambda, \qquad
    \dot y = v\,\psi,

the kinematics of the benchmark (Meijaard et al. 2007). Neither enters the balance dynamics,
so the upper-left block of the augmented model is the model of chapter 2.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.signal import lsim

from .model import STATE_NAMES, _speeds, state_matrices
from .parameters import BenchmarkParameters

__all__ = ["PATH_STATE_NAMES", "path_matrices", "smooth_step", "simulate"]

PATH_STATE_NAMES = STATE_NAMES + ("psi", "y")


def path_matrices(
    p: BenchmarkParameters, v: Any, lateral: bool = True
) -> tuple[np.ndarray, np.ndarray]:
    r"""State matrices of the bicycle with heading (and lateral position).

    Parameters
    ----------
    p
        The bicycle.
    v
        Forward speed [m/s], scalar or 1-D array of ``n`` speeds.
    lateral
        Include the lateral position ``y`` (6 states, for lane changes);
        ``False`` gives 5 states ending with the heading ``psi`` (for turns
        to a new heading, where ``y`` grows without bound).

    Returns
    -------
    A, B : numpy.ndarray
        Shapes ``(n, k, k)`` and ``(n, k, 2)`` with ``k = 6`` (or 5); states
        ``phi, delta, phi_dot, delta_dot, psi[, y]``, inputs ``T_phi,
        T_delta`` [N m].

    Examples
    --------
    >>> import bikelib
    >>> A, B = path_matrices(bikelib.benchmark(), 5.0)
    >>> A.shape, A[4].round(4).tolist()
    ((6, 6), [0.0, 4.662, 0.0, 0.0746, 0.0, 0.0])
    >>> A[5].tolist()
    [0.0, 0.0, 0.0, 0.0, 5.0, 0.0]
    """
    speeds = _speeds(v)
    A4, B4 = state_matrices(p, speeds)
    k = 6 if lateral else 5
    A = np.zeros(speeds.shape + (k, k))
    A[..., :4, :4] = A4
    ratio = np.cos(p.lam) / p.w
    A[..., 4, 1] = speeds * ratio
    A[..., 4, 3] = p.c * ratio
    if lateral:
        A[..., 5, 4] = speeds
    B = np.zeros(speeds.shape + (k, 2))
    B[..., :4, :] = B4
    return A, B


def smooth_step(t: Any, t_start: float, duration: float) -> np.ndarray:
    r"""A step from 0 to 1 with continuous velocity and acceleration (a quintic).

    :math:`10\tau^3 - 15\tau^4 + 6\tau^5` with
    :math:`\tau = (t - t_\mathrm{start})/\mathrm{duration}` clipped to [0, 1]:
    the shape of a reference lane change or change of heading. ``t`` and
    the times in [s].

    Examples
    --------
    >>> smooth_step([0.0, 1.5, 2.0, 9.0], t_start=1.0, duration=1.0).tolist()
    [0.0, 0.5, 1.0, 1.0]
    """
    if not (np.isfinite(duration) and duration > 0):
        raise ValueError(f"duration = {duration!r}: must be positive and finite")
    tau = np.clip((np.asarray(t, dtype=float) - t_start) / duration, 0.0, 1.0)
    return tau**3 * (10 - 15 * tau + 6 * tau**2)


def simulate(
    A: np.ndarray, B: np.ndarray, K: np.ndarray, t: Any,
    x0: Any = None, reference: Any = None,
) -> tuple[np.ndarray, np.ndarray]:
    r"""Simulate the closed loop :math:`u = -K(x - r(t))` of a linear model.

    Parameters
    ----------
    A, B
        State and input matrix at one speed, ``(k, k)`` and ``(k, m)`` (pick
        the input columns first, e.g. ``B[:, 1:]`` for steer torque alone).
    K
        Feedback gains ``(m, k)``.
    t
        Increasing, evenly spaced times [s].
    x0
        Initial state (default zero).
    reference
        Reference states ``r(t)``, shape ``(len(t), k)`` (default zero).

    Returns
    -------
    x : numpy.ndarray
        States ``(len(t), k)``.
    u : numpy.ndarray
        Inputs ``(len(t), m)`` [N m].

    Examples
    --------
    >>> A = np.array([[0.0, 1.0], [0.0, 0.0]]); B = np.array([[0.0], [1.0]])
    >>> x, u = simulate(A, B, np.array([[1.0, 2.0]]), np.linspace(0, 10, 501), x0=[1.0, 0.0])
    >>> round(float(x[-1, 0]), 4), round(float(u[0, 0]), 4)
    (0.0005, -1.0)
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    K = np.asarray(K, dtype=float)
    t = np.asarray(t, dtype=float)
    k = A.shape[-1]
    if A.shape != (k, k) or B.shape[0] != k or K.shape != (B.shape[1], k):
        raise ValueError(
            f"A, B, K have shapes {A.shape}, {B.shape}, {K.shape}: need (k, k), (k, m), (m, k)")
    if t.ndim != 1 or t.size < 2 or np.any(np.diff(t) <= 0):
        raise ValueError(f"t has shape {t.shape}: need at least two increasing times")
    r = np.zeros((t.size, k)) if reference is None else np.asarray(reference, dtype=float)
    if r.shape != (t.size, k):
        raise ValueError(f"reference has shape {r.shape}: need (len(t), k) = {(t.size, k)}")
    x0 = np.zeros(k) if x0 is None else np.asarray(x0, dtype=float)
    _, _, x = lsim((A - B @ K, B @ K, np.eye(k), np.zeros((k, k))), r, t, X0=x0)
    x = x.reshape(t.size, k)
    return x, -(x - r) @ K.T
