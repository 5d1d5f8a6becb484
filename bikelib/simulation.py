r"""Simulating the linear bicycle on a path: heading, lateral position and manoeuvres.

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

Every time series is returned with time along the first axis, states
``(len(t), k)`` in the order of :data:`PATH_STATE_NAMES`; index a state by
name with :data:`PATH_STATE`, e.g. ``x[:, PATH_STATE["y"]]``.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike
from scipy.signal import lsim

from .design import bryson_weights, lqr_gains
from .errors import ArgumentError, ArgumentTypeError
from .model import STATE_NAMES, intermediate_quantities, state_matrices
from .parameters import BenchmarkParameters
from .validation import MAX_SAMPLES, as_real_array, as_real_scalar, as_speeds, as_times, short_repr

__all__ = [
    "PATH_STATE_NAMES",
    "PATH_STATE",
    "MAXIMA",
    "TORQUE_MAX",
    "path_matrices",
    "path_lqr",
    "smooth_step",
    "simulate",
    "lane_change",
    "turn",
    "push_recovery",
]

#: Names of the states of the path model, in order. First the balance states
#: of :data:`bikelib.model.STATE_NAMES`, then the heading and the lateral position.
PATH_STATE_NAMES = STATE_NAMES + ("psi", "y")
#: Index of each state of :data:`PATH_STATE_NAMES` (a row of the matrices,
#: a column of the simulated states), e.g. ``x[:, PATH_STATE["y"]]``.
PATH_STATE = {name: k for k, name in enumerate(PATH_STATE_NAMES)}
_N_BALANCE = len(STATE_NAMES)  # the balance block: the first four states
_DELTA, _DELTA_DOT, _PSI, _Y = (PATH_STATE[n] for n in ("delta", "delta_dot", "psi", "y"))

#: The book's largest acceptable values of the states in a manoeuvre (Bryson's
#: rule): 10 degrees of roll, steer and heading error, 0.3 m off the path;
#: the rates are not weighted. Units rad, rad, rad/s, rad/s, rad, m.
MAXIMA = {
    "phi": np.radians(10.0),
    "delta": np.radians(10.0),
    "phi_dot": np.inf,
    "delta_dot": np.inf,
    "psi": np.radians(10.0),
    "y": 0.3,
}

#: The book's largest acceptable steer torque [N m] (weight ``1/TORQUE_MAX**2``).
TORQUE_MAX = 10.0


def path_matrices(
    p: BenchmarkParameters, v: ArrayLike, lateral: bool = True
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
    >>> A.shape, A[PATH_STATE["psi"]].round(4).tolist()
    ((6, 6), [0.0, 4.662, 0.0, 0.0746, 0.0, 0.0])
    >>> A[PATH_STATE["y"]].tolist()
    [0.0, 0.0, 0.0, 0.0, 5.0, 0.0]
    """
    lateral = _check_flag(lateral, "lateral")
    A, B = _path_matrices(p, as_speeds(v))  # state_matrices checks the bicycle
    k = _n_states(lateral)
    return A[..., :k, :k], B[..., :k, :]


def _path_matrices(p: BenchmarkParameters, speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`path_matrices` with the lateral position, for checked speeds (the bicycle is checked here)."""
    A4, B4 = state_matrices(p, speeds)
    k = len(PATH_STATE_NAMES)
    n = _N_BALANCE
    A = np.zeros(speeds.shape + (k, k))
    A[..., :n, :n] = A4
    A[..., _PSI, _DELTA] = speeds * np.cos(p.lam) / p.w
    A[..., _PSI, _DELTA_DOT] = intermediate_quantities(p)["mu"]  # (c/w) cos(lam)
    A[..., _Y, _PSI] = speeds
    B = np.zeros(speeds.shape + (k, 2))
    B[..., :n, :] = B4
    return A, B


def _check_flag(value: object, name: str) -> bool:
    """A bool argument (``True``/``False``), or a TypeError naming it."""
    if not isinstance(value, (bool, np.bool_)):
        raise ArgumentTypeError(f"{name} = {short_repr(value)}: must be True or False")
    return bool(value)


def _n_states(lateral: bool) -> int:
    """6 states with the lateral position, 5 (up to the heading) without."""
    return len(PATH_STATE_NAMES) if lateral else _Y


def smooth_step(t: ArrayLike, t_start: float, duration: float) -> np.ndarray:
    r"""A step from 0 to 1 with continuous velocity and acceleration (a quintic).

    :math:`10\tau^3 - 15\tau^4 + 6\tau^5` with
    :math:`\tau = (t - t_\mathrm{start})/\mathrm{duration}` clipped to [0, 1]:
    the shape of a reference lane change or change of heading.

    Parameters
    ----------
    t
        Times [s], finite, of any shape.
    t_start
        Time where the step starts [s], one finite number.
    duration
        Duration of the step [s], positive and finite.

    Returns
    -------
    numpy.ndarray
        The step [-] at each time, the shape of ``t``: 0 until ``t_start``,
        1 from ``t_start + duration`` on.

    Examples
    --------
    >>> smooth_step([0.0, 1.5, 2.0, 9.0], t_start=1.0, duration=1.0).tolist()
    [0.0, 0.5, 1.0, 1.0]
    """
    times = as_real_array(t, "t")
    t_start = as_real_scalar(t_start, "t_start")
    duration = as_real_scalar(duration, "duration", positive=True)
    tau = np.clip((times - t_start) / duration, 0.0, 1.0)
    return tau**3 * (10 - 15 * tau + 6 * tau**2)


def simulate(
    A: np.ndarray,
    B: np.ndarray,
    K: np.ndarray,
    t: ArrayLike,
    x0: ArrayLike | None = None,
    reference: ArrayLike | None = None,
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
        Strictly increasing, evenly spaced, finite times [s] (at least two,
        at most :data:`bikelib.validation.MAX_SAMPLES`).
    x0
        Initial state (default zero), ``k`` finite numbers.
    reference
        Reference states ``r(t)``, shape ``(len(t), k)`` (default zero), finite.

    Returns
    -------
    x : numpy.ndarray
        States ``(len(t), k)``.
    u : numpy.ndarray
        Inputs ``(len(t), m)`` [N m].

    Raises
    ------
    ValueError
        If an array is not finite or has the wrong shape, or ``t`` is not as
        above. Every array must be finite: a closed loop whose states
        overflow (an unstable one over a long time) raises a ValueError
        instead of returning ``inf`` or ``nan``.
    TypeError
        If an array does not hold real numbers.

    Examples
    --------
    >>> A = np.array([[0.0, 1.0], [0.0, 0.0]]); B = np.array([[0.0], [1.0]])
    >>> x, u = simulate(A, B, np.array([[1.0, 2.0]]), np.linspace(0, 10, 501), x0=[1.0, 0.0])
    >>> round(float(x[-1, 0]), 4), round(float(u[0, 0]), 4)
    (0.0005, -1.0)
    """
    A, B, K = as_real_array(A, "A"), as_real_array(B, "B"), as_real_array(K, "K")
    k = A.shape[-1] if A.ndim else 0
    if (
        A.ndim != 2
        or A.shape != (k, k)
        or k == 0
        or B.ndim != 2
        or B.shape[0] != k
        or B.shape[1] == 0
        or K.shape != (B.shape[1], k)
    ):
        raise ArgumentError(
            f"A, B, K have shapes {A.shape}, {B.shape}, {K.shape}: need (k, k), (k, m), (m, k)"
        )
    t = as_times(t, "t", even=True)
    r = np.zeros((t.size, k)) if reference is None else as_real_array(reference, "reference")
    if r.shape != (t.size, k):
        raise ArgumentError(f"reference has shape {r.shape}: need (len(t), k) = {(t.size, k)}")
    x0 = np.zeros(k) if x0 is None else as_real_array(x0, "x0")
    if x0.shape != (k,):
        raise ArgumentError(f"x0 has shape {x0.shape}: need ({k},), one value per state")
    return _closed_loop(A, B, K, t, r, x0)


def _closed_loop(
    A: np.ndarray, B: np.ndarray, K: np.ndarray, t: np.ndarray, r: np.ndarray, x0: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`simulate` for checked arrays: ``lsim`` of the loop, refused if it overflows."""
    k = A.shape[-1]
    with np.errstate(all="ignore"):  # overflow is refused below
        _, _, x = lsim((A - B @ K, B @ K, np.eye(k), np.zeros((k, k))), r, t, X0=x0)
        x = np.asarray(x).reshape(t.size, k)
        u = -(x - r) @ K.T
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(u))):
        bad = int(np.argmax(~np.all(np.isfinite(x), axis=-1) | ~np.all(np.isfinite(u), axis=-1)))
        raise ArgumentError(
            f"K, t: the states of the closed loop overflow by t = {t[bad]:.6g} s (the loop A - B K "
            "diverges too fast for the duration, or x0 or the reference is too large); nothing "
            "finite to return"
        )
    return x, u


def path_lqr(
    p: BenchmarkParameters,
    v: ArrayLike,
    lateral: bool = True,
    maxima: dict[str, float] | None = None,
    torque_max: float = TORQUE_MAX,
) -> np.ndarray:
    """LQR steer-torque gains of the path model (batched over speed).

    Weights by Bryson's rule from ``maxima`` and ``torque_max``. At ``v = 0``
    the heading and the lateral position cannot be steered (the path is
    uncontrollable at rest), so a zero speed is refused; so is any speed
    where no stabilising LQR exists, naming it.

    Parameters
    ----------
    p
        The bicycle.
    v
        Forward speed [m/s], nonzero, scalar or 1-D array of ``n`` speeds.
    lateral
        Include the lateral position ``y`` (``k = 6`` states, as
        :func:`path_matrices`); ``False`` gives ``k = 5``, up to the heading.
    maxima
        Largest acceptable values of the states (default :data:`MAXIMA`; keys
        are state names, missing ones take the default; values positive,
        ``inf`` for no weight) [the states' units].
    torque_max
        Largest acceptable steer torque [N m], positive and finite.

    Returns
    -------
    numpy.ndarray
        Gains ``(n, 1, k)`` (``(1, k)`` for a scalar speed) for the steer
        torque ``u = -K (x - r)`` [N m].

    Raises
    ------
    ValueError
        For a zero speed, a key of ``maxima`` that is no state, a value that
        is not positive, or a speed without a stabilising LQR (naming it).
    TypeError
        If ``maxima`` is not a dict of numbers or ``lateral`` not a bool.

    Examples
    --------
    >>> import bikelib
    >>> K = path_lqr(bikelib.benchmark(), [3.0, 5.0])
    >>> K.shape, round(float(K[1, 0, PATH_STATE["y"]]), 4)
    ((2, 1, 6), -33.3333)
    """
    if maxima is not None and not isinstance(maxima, Mapping):
        raise ArgumentTypeError(
            f"maxima = {short_repr(maxima)}: must be a dict of state names to largest values"
        )
    bad = set(maxima or {}) - set(PATH_STATE_NAMES)
    if bad:
        raise ArgumentError(f"maxima has keys {sorted(bad, key=str)!r}: not states of {PATH_STATE_NAMES}")
    m = {**MAXIMA, **(maxima or {})}
    for name, value in (maxima or {}).items():
        arr = np.asarray(value) if not isinstance(value, (str, bytes)) else np.asarray(None)
        if arr.dtype.kind not in "iuf" or arr.ndim != 0 or isinstance(value, (bool, np.bool_)):
            raise ArgumentTypeError(
                f"maxima[{name!r}] = {short_repr(value)}: must be a number [the state's unit]"
            )
        if not float(arr) > 0:  # nan fails too
            raise ArgumentError(
                f"maxima[{name!r}] = {short_repr(value)}: must be positive (inf: not weighted)"
            )
    torque_max = as_real_scalar(torque_max, "torque_max", positive=True)
    lateral = _check_flag(lateral, "lateral")
    speeds = as_speeds(v)
    A, B = _path_matrices(p, speeds)
    return _path_gains(A, B, speeds, lateral, m, torque_max)


def _path_gains(
    A: np.ndarray,
    B: np.ndarray,
    speeds: np.ndarray,
    lateral: bool,
    maxima: Mapping[str, float],
    torque_max: float,
) -> np.ndarray:
    """:func:`path_lqr` on the path model's matrices (6 states) at checked ``speeds``, with checked weights."""
    k = _n_states(lateral)
    what = "heading and the lateral position" if lateral else "heading"
    if np.any(speeds == 0):
        raise ArgumentError(
            f"v = {short_repr(speeds.tolist())}: at v = 0 the {what} cannot be steered (the path is "
            "uncontrollable at rest), so no LQR exists; give nonzero speeds"
        )
    Q = bryson_weights(*(maxima[name] for name in PATH_STATE_NAMES[:k]))
    try:
        return lqr_gains(A[..., :k, :k], B[..., :k, 1:], Q, bryson_weights(torque_max))
    except ValueError as error:
        bad_speeds = _failed_systems(str(error), np.asarray(speeds))
        raise ArgumentError(
            f"v = {bad_speeds}: no stabilising LQR of the path model at this speed with these weights "
            f"(maxima, torque_max); {error}"
        ) from None


def _failed_systems(message: str, speeds: np.ndarray) -> str:
    """The speeds of the systems a :func:`bikelib.design.lqr` error names (``system(s) [i, ...]``)."""
    import re

    match = re.search(r"system\(s\) \[([0-9, ]*)\]", message)
    if not match or not match.group(1).strip():
        return short_repr(speeds.tolist())
    flat = speeds.reshape(-1)
    index = [int(i) for i in match.group(1).split(",")]
    return short_repr([float(flat[i]) for i in index if i < flat.size] if flat.size > 1 else float(flat[0]))


def _run(
    p: BenchmarkParameters,
    v: float,
    K: ArrayLike | None,
    t: np.ndarray,
    lateral: bool,
    impulse: float = 0.0,
    reference: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Simulate the path model at speed ``v`` with gains ``K`` (book's LQR if ``None``).

    The motion starts from rest on the path, or just after a roll-torque
    ``impulse`` [N m s]: ``x0 = impulse * B[:, 0]`` (see :func:`push_recovery`).
    """
    if np.ndim(v) != 0:
        raise ArgumentError(f"v = {short_repr(v)}: a manoeuvre is simulated at one speed (a scalar)")
    speed = as_speeds(v)
    impulse = as_real_scalar(impulse, "impulse")
    K = None if K is None else as_real_array(K, "K")
    A, B = _path_matrices(p, speed)  # the one check of the bicycle
    x0 = impulse * B[:, 0]
    if K is None:
        K = _path_gains(A, B, speed, lateral, MAXIMA, TORQUE_MAX)
    if K.shape not in ((5,), (6,), (1, 5), (1, 6)):
        raise ArgumentError(
            f"K has shape {K.shape}: the steer-torque gains are (1, 6) or (6,), or (1, 5) or (5,) "
            "without a gain on the lateral position"
        )
    K = K.reshape(1, -1)
    if K.shape[1] == _n_states(False):  # no gain on the lateral position
        K = np.concatenate([K, np.zeros((1, 1))], axis=1)
    r = np.zeros((t.size, len(PATH_STATE_NAMES))) if reference is None else reference
    x, u = _closed_loop(A, B[:, 1:], K, t, r, x0)
    return x, u[:, 0]


def _times(t_end: float, dt: float) -> np.ndarray:
    """The times ``0, dt, ..., t_end`` [s] of a manoeuvre, checked (at most ``MAX_SAMPLES``)."""
    t_end = as_real_scalar(t_end, "t_end", positive=True)
    dt = as_real_scalar(dt, "dt", positive=True)
    if dt >= t_end:
        raise ArgumentError(f"dt = {dt!r}: the time step must be smaller than t_end = {t_end!r} [s]")
    if t_end / dt >= MAX_SAMPLES:
        raise ArgumentError(
            f"dt = {dt!r}, t_end = {t_end!r}: {t_end / dt:.3g} time steps, at most MAX_SAMPLES = "
            f"{MAX_SAMPLES}; take a larger dt"
        )
    return np.arange(0.0, t_end + dt / 2, dt)


#: When a manoeuvre's reference starts to change [s] (the bicycle rides straight before).
MANOEUVRE_START = 1.0


def _manoeuvre(
    p: BenchmarkParameters,
    v: float,
    K: ArrayLike | None,
    t_end: float,
    dt: float,
    lateral: bool,
    state: int = _Y,
    change: float = 0.0,
    duration: float = 1.0,
    impulse: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``t, x, u`` and the reference of ``state``: a :func:`smooth_step` by ``change`` over ``duration``.

    The reference starts to change at :data:`MANOEUVRE_START`; ``t_end`` must leave it time to end.
    """
    t = _times(t_end, dt)
    duration = as_real_scalar(duration, "duration", positive=True)
    if change != 0.0 and MANOEUVRE_START + duration > t[-1]:
        raise ArgumentError(
            f"t_end = {t_end!r}: the manoeuvre ends at {MANOEUVRE_START:g} + duration = "
            f"{MANOEUVRE_START + duration:g} s, after the simulation; take t_end >= {MANOEUVRE_START + duration:g}"
        )
    r = np.zeros((t.size, len(PATH_STATE_NAMES)))
    r[:, state] = change * smooth_step(t, MANOEUVRE_START, duration)
    x, u = _run(p, v, K, t, lateral, impulse=impulse, reference=r)
    return t, x, u, r[:, state]


def lane_change(
    p: BenchmarkParameters,
    v: float,
    width: float = 3.0,
    duration: float = 3.0,
    t_end: float = 12.0,
    K: ArrayLike | None = None,
    dt: float = 0.01,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A lane change: the reference path moves ``width`` [m] to the right.

    The reference lateral position is a :func:`smooth_step` from 0 to
    ``width`` between 1 s and ``1 + duration`` [s]; the controller is
    ``K``, simulated at times ``0, dt, ..., t_end`` [s].

    Parameters
    ----------
    p
        The bicycle.
    v
        Forward speed [m/s], one finite number (nonzero for the default
        controller).
    width
        Lateral displacement of the path [m], to the right for a positive one.
    duration
        Duration of the lane change [s], positive.
    t_end
        End of the simulation [s], positive.
    K
        Steer-torque gains for ``u = -K (x - r)``, shape ``(1, 6)`` or
        ``(6,)``, or ``(1, 5)`` or ``(5,)`` without a gain on the lateral
        position; default :func:`path_lqr` at ``v``.
    dt
        Time step [s], positive, with ``dt < t_end`` and at most
        :data:`bikelib.validation.MAX_SAMPLES` steps.

    Returns
    -------
    t, x, u, y_ref : numpy.ndarray
        Times [s], states ``(len(t), 6)``, steer torque [N m] and the
        reference lateral position [m].

    Raises
    ------
    ValueError
        If a number is not finite or out of its range, or ``K`` has another
        shape, naming it.
    TypeError
        If an argument is not of the right kind, naming it.

    Examples
    --------
    >>> import bikelib
    >>> t, x, u, y_ref = lane_change(bikelib.benchmark(), 5.0)
    >>> round(float(x[-1, PATH_STATE["y"]]), 2), bool(x[:, PATH_STATE["delta"]].min() < 0)
    (3.0, True)
    """
    return _manoeuvre(p, v, K, t_end, dt, True, _Y, as_real_scalar(width, "width"), duration)


def turn(
    p: BenchmarkParameters,
    v: float,
    heading: float = np.radians(20.0),
    duration: float = 3.0,
    t_end: float = 12.0,
    K: ArrayLike | None = None,
    dt: float = 0.01,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A turn to a new ``heading`` [rad] (to the right for a positive one).

    The reference heading is a :func:`smooth_step` over ``duration`` [s]
    starting at 1 s; the controller (default :func:`path_lqr` without the
    lateral position) does not try to hold a lateral position.

    Parameters
    ----------
    p
        The bicycle.
    v
        Forward speed [m/s], as for :func:`lane_change`.
    heading
        The new heading [rad], to the right for a positive one.
    duration
        Duration of the turn [s], positive.
    t_end, dt
        End of the simulation and time step [s], as for :func:`lane_change`.
    K
        Steer-torque gains, as for :func:`lane_change`; default
        :func:`path_lqr` at ``v`` with ``lateral=False``.

    Returns
    -------
    t, x, u, psi_ref : numpy.ndarray
        As :func:`lane_change`, with the reference heading [rad].

    Examples
    --------
    >>> import bikelib
    >>> t, x, u, psi_ref = turn(bikelib.benchmark(), 5.0)
    >>> round(float(np.degrees(x[-1, PATH_STATE["psi"]])), 2)
    20.0
    """
    heading = as_real_scalar(heading, "heading")
    if not abs(heading) < np.pi / 2:
        raise ArgumentError(
            f"heading = {heading!r}: must lie in (-pi/2, pi/2) [rad]; the linear path model is for "
            "small angles, and a turn of a quarter circle or more leaves it"
        )
    return _manoeuvre(p, v, K, t_end, dt, False, _PSI, heading, duration)


def push_recovery(
    p: BenchmarkParameters,
    v: float,
    impulse: float = 5.0,
    t_end: float = 8.0,
    K: ArrayLike | None = None,
    dt: float = 0.01,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""Recovery from a sideways push: a roll-torque impulse ``impulse`` [N m s].

    A short push changes the generalised momentum by
    :math:`M\Delta\dot q = (J, 0)`, so the motion starts from
    :math:`\dot q = M^{-1}(J, 0)` at zero angles (a positive ``J`` rolls the
    bicycle to the right). The controller is ``K`` (default
    :func:`path_lqr`, which also brings the bicycle back to its path).

    Parameters
    ----------
    p
        The bicycle.
    v
        Forward speed [m/s], as for :func:`lane_change`.
    impulse
        The roll-torque impulse ``J`` of the push [N m s], one finite number.
    t_end, dt
        End of the simulation and time step [s], as for :func:`lane_change`.
    K
        Steer-torque gains, as for :func:`lane_change` (default
        :func:`path_lqr` at ``v``).

    Returns
    -------
    t, x, u : numpy.ndarray
        Times [s], states ``(len(t), 6)`` and steer torque [N m].

    Examples
    --------
    >>> import bikelib
    >>> t, x, u = push_recovery(bikelib.benchmark(), 5.0)
    >>> bool(np.all(np.abs(x[-1]) < 1e-2))
    True
    """
    t, x, u, _ = _manoeuvre(p, v, K, t_end, dt, True, impulse=impulse)
    return t, x, u
