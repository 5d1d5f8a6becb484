r"""The nonlinear Whipple bicycle in numbers: its equations as NumPy functions, batched.

:func:`numeric_model` lambdifies the equations of
:mod:`bikelib.nonlinear.derivation` once per process. On them stand the
equations of motion (:func:`state_derivative`), the pitch on the ground,
the forward speed, the energy, consistent initial states and the
linearisation by complex steps. The public functions check their
arguments; :func:`unchecked_state_derivative` and the helpers below it are
for the integrator's inner loop, after the checks.
"""

from __future__ import annotations

import dataclasses
import functools
import time
import warnings
from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np
import sympy as sm
from numpy.typing import ArrayLike

from ..errors import ArgumentError, ArgumentTypeError
from ..parameters import PARAMETER_NAMES, BenchmarkParameters, ParameterBatch
from ..validation import (
    as_real_array,
    as_real_scalar,
    as_speeds,
    short_repr,
)
from .derivation import (
    DEPENDENT_SPEEDS,
    INDEPENDENT_SPEEDS,
    LINEAR_STATES,
    N_COORDINATES,
    STATE,
    STATE_NAMES,
    derive,
)

__all__ = [
    "NumericWhipple",
    "numeric_model",
    "state_derivative",
    "pitch_angle",
    "forward_speed",
    "energy",
    "initial_state",
    "linearised_matrices",
    "one_bicycle",
    "entries",
    "unchecked_state_derivative",
    "constraint_determinant",
    "ground_gap",
]


#: What a lambdified function of :class:`NumericWhipple` returns: the flattened
#: entries, each a number (a constant entry) or an array of the broadcast arguments.
_Entries = list[float | complex | np.ndarray]
_N_STATES = len(STATE_NAMES)


@dataclasses.dataclass(frozen=True)
class NumericWhipple:
    r"""Lambdified pieces of :class:`~bikelib.nonlinear.derivation.NonlinearWhipple` (see :func:`numeric_model`).

    Every field but ``seconds`` is a function ``f(q, u, T, p)`` of the 8
    coordinates, 6 speeds, 2 torques and 26 parameters that returns the
    entries of the expression of the same name, flattened row by row.

    Parameters
    ----------
    mass_matrix, forcing, constraint, constraint_rate
        The entries of :math:`M_u` (36), :math:`F_u` (6), :math:`A` (18) and
        :math:`\dot A u` (3).
    holonomic, holonomic_dpitch
        The height of the front contact point [m] and its derivative by the
        pitch ``theta`` [m/rad].
    contact_rates, speed, potential
        ``(x', y')`` of the rear contact point [m/s], its forward speed
        [m/s] and the potential energy of gravity [J].
    seconds
        Wall-clock time of the lambdification [s].

    Examples
    --------
    >>> from bikelib import benchmark
    >>> num = numeric_model()  # cached: lambdified once per process
    >>> q, u, T, p = [0.0] * 8, [0.0] * 6, [0.0, 0.0], list(benchmark().to_dict().values())
    >>> len(num.mass_matrix(q, u, T, p)), len(num.constraint(q, u, T, p))
    (36, 18)
    >>> round(float(num.potential(q, u, T, p)[0]), 4)  # upright [J]
    794.1195
    """

    mass_matrix: Callable[..., _Entries]
    forcing: Callable[..., _Entries]
    constraint: Callable[..., _Entries]
    constraint_rate: Callable[..., _Entries]
    holonomic: Callable[..., _Entries]
    holonomic_dpitch: Callable[..., _Entries]
    contact_rates: Callable[..., _Entries]
    speed: Callable[..., _Entries]
    potential: Callable[..., _Entries]
    seconds: float


@functools.cache
def numeric_model() -> NumericWhipple:
    """The equations of :func:`~bikelib.nonlinear.derivation.derive` as NumPy functions (lambdified once per process).

    Every function takes ``(q, u, T, p)``: the 8 coordinates, 6 speeds, 2
    torques and 26 parameters, each a sequence of scalars or of broadcastable
    arrays (complex values are allowed, for complex-step derivatives), and
    returns a list of the flattened entries.

    Examples
    --------
    >>> num = numeric_model()
    >>> from bikelib import benchmark
    >>> p = list(benchmark().to_dict().values())
    >>> abs(float(num.holonomic([0] * 8, [0] * 6, [0, 0], p)[0])) < 1e-15  # upright: on the ground
    True
    """
    model = derive()
    start = time.perf_counter()
    args = [list(model.q), list(model.u), list(model.T), list(model.params)]

    def fun(exprs: sm.Matrix | sm.Expr | list[sm.Expr]) -> Callable[..., _Entries]:
        flat = list(sm.Matrix(exprs)) if not isinstance(exprs, sm.Expr) else [exprs]
        return sm.lambdify(args, flat, modules="numpy", cse=True)

    theta = model.q[4]
    num = NumericWhipple(
        mass_matrix=fun(model.mass_matrix),
        forcing=fun(model.forcing),
        constraint=fun(model.constraint),
        constraint_rate=fun(model.constraint_rate),
        holonomic=fun(model.holonomic),
        holonomic_dpitch=fun(model.holonomic.diff(theta)),
        contact_rates=fun(list(model.contact_rates)),
        speed=fun(model.speed),
        potential=fun(model.potential),
        seconds=0.0,
    )
    return dataclasses.replace(num, seconds=time.perf_counter() - start)


def _param_values(
    p: BenchmarkParameters | ParameterBatch | Sequence[BenchmarkParameters],
) -> np.ndarray:
    """The 26 parameter values, shape (26,) for one bicycle, (26, m) for m, (26,) + S for a batch."""
    if isinstance(p, BenchmarkParameters):
        return _rolling_wheels(np.array([getattr(p, n) for n in PARAMETER_NAMES]))
    if isinstance(p, ParameterBatch):
        if not all(p.shape):
            raise ArgumentError(f"p = {p!r}: an empty batch of bicycles")
        return _rolling_wheels(np.stack([getattr(p, n) for n in PARAMETER_NAMES]))
    if (
        isinstance(p, Sequence)
        and not isinstance(p, str)
        and len(p) > 0
        and all(isinstance(b, BenchmarkParameters) for b in p)
    ):
        return _rolling_wheels(np.array([[getattr(b, n) for n in PARAMETER_NAMES] for b in p]).T)
    raise ArgumentTypeError(
        f"p = {short_repr(p)}: must be a BenchmarkParameters, a ParameterBatch or a non-empty sequence "
        "of BenchmarkParameters; make one from a dict with BenchmarkParameters.from_dict(d)"
    )


def _rolling_wheels(pv: np.ndarray) -> np.ndarray:
    """``pv`` (26, ...), or a ValueError if a wheel is a skate (zero radius).

    The nonlinear model's wheels roll: the rear contact moves with the rear
    wheel's spin times its radius, and the front wheel's spin is fixed by its
    contact. A skate of zero radius (the linear model takes it, as in
    :func:`bikelib.parameters.two_mass_skate`) leaves the bicycle without
    forward motion here and its equations singular.
    """
    for name in ("rR", "rF"):
        radius = pv[PARAMETER_NAMES.index(name)]
        if np.any(radius == 0.0):
            where = "" if np.ndim(radius) == 0 else f" (bicycle {np.argwhere(radius == 0.0)[0].tolist()})"
            raise ArgumentError(
                f"{name} = 0.0 [m]{where}: the nonlinear Whipple bicycle rolls on wheels of positive "
                "radius; a skate (zero radius) is a bicycle of the linear model only"
            )
    return pv


def one_bicycle(p: object) -> np.ndarray:
    """The 26 parameter values of one bicycle, the form the lambdified equations take.

    Parameters
    ----------
    p
        The bicycle; its wheels must roll (positive radii).

    Returns
    -------
    numpy.ndarray
        Shape ``(26,)``, in :data:`bikelib.parameters.PARAMETER_NAMES` order.

    Raises
    ------
    bikelib.errors.ArgumentTypeError
        If ``p`` is not one bicycle.
    bikelib.errors.ArgumentError
        If a wheel is a skate (zero radius).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> one_bicycle(benchmark()).shape
    (26,)
    >>> one_bicycle({"w": 1.02})
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentTypeError: p = {'w': 1.02}: must be one bicycle, a BenchmarkParameters; make one from a dict with BenchmarkParameters.from_dict(d)
    """
    if not isinstance(p, BenchmarkParameters):
        raise ArgumentTypeError(
            f"p = {short_repr(p)}: must be one bicycle, a BenchmarkParameters; make one from a dict "
            "with BenchmarkParameters.from_dict(d)"
        )
    return _param_values(p)


def _stack(values: Sequence[float | complex | np.ndarray], shape: tuple[int, ...]) -> np.ndarray:
    """Entries (scalars or arrays) broadcast to ``shape`` and stacked last."""
    if not shape:  # one state: the entries are scalars
        return np.array(values)
    out = np.empty(shape + (len(values),), dtype=np.result_type(*values))
    for k, value in enumerate(values):  # over the matrix entries, not over states
        out[..., k] = value
    return out


def _dependent_speeds(
    num: NumericWhipple, q: list[np.ndarray], ui: np.ndarray, pv: np.ndarray, shape: tuple[int, ...]
) -> tuple[np.ndarray, np.ndarray]:
    """All six speeds, shape ``shape + (6,)``, from the three independent ones ``(..., 3)``.

    Also returns the constraint matrix ``A`` (shape ``shape + (3, 6)``) they solve.
    """
    zeros6 = [0.0] * 6
    A = _stack(num.constraint(q, zeros6, [0.0, 0.0], pv), shape).reshape(shape + (3, 6))
    ui = np.broadcast_to(ui, shape + (3,))
    try:
        ud = -np.linalg.solve(A[..., DEPENDENT_SPEEDS], (A[..., INDEPENDENT_SPEEDS] @ ui[..., None]))[..., 0]
    except np.linalg.LinAlgError:
        raise ArgumentError(
            "x: the rolling constraints are singular at this state (they do not fix the yaw, "
            "pitch and front wheel rates); it is not a configuration the model can run"
        ) from None
    u = np.zeros(shape + (6,), dtype=np.result_type(ui, ud))
    u[..., list(INDEPENDENT_SPEEDS)] = ui
    u[..., list(DEPENDENT_SPEEDS)] = ud
    return u, A


class _Speeds(NamedTuple):
    """States with all six speeds solved (see :func:`_all_speeds`)."""

    num: NumericWhipple
    shape: tuple[int, ...]
    q: list[np.ndarray]  # the 8 coordinates
    u: np.ndarray  # the 6 speeds, shape + (6,)
    ul: list[np.ndarray]  # the same as a list of 6 arrays, for the lambdified functions
    A: np.ndarray  # the constraint matrix, shape + (3, 6)


def _all_speeds(pv: np.ndarray, x: np.ndarray, *shapes: tuple[int, ...]) -> _Speeds:
    """Coordinates and all six speeds of checked states ``x`` (..., 11).

    ``pv`` are the raw parameter values (26, ...); the batch shape broadcasts
    those of ``x``, ``pv`` and ``shapes`` (e.g. of the torques).
    """
    num = numeric_model()
    shape = np.broadcast_shapes(x.shape[:-1], pv.shape[1:], *shapes)
    q = entries(x[..., :N_COORDINATES])
    u, A = _dependent_speeds(num, q, x[..., N_COORDINATES:], pv, shape)
    return _Speeds(num, shape, q, u, list(np.moveaxis(u, -1, 0)), A)


def entries(a: np.ndarray) -> list[np.ndarray]:
    """The entries along the last axis of ``a`` as a list: the form the lambdified functions take.

    Parameters
    ----------
    a
        An array ``(..., k)``.

    Returns
    -------
    list of numpy.ndarray
        ``k`` arrays of shape ``a.shape[:-1]`` (views, not copies).

    Examples
    --------
    >>> [e.tolist() for e in entries(np.array([[1.0, 2.0], [3.0, 4.0]]))]
    [[1.0, 3.0], [2.0, 4.0]]
    """
    return list(np.moveaxis(a, -1, 0))


def _numbers(value: ArrayLike, name: str) -> np.ndarray:
    """``value`` as a finite float (or complex, for complex steps) array, or an error naming ``name``."""
    try:
        arr = np.asarray(value)
    except ValueError:  # ragged
        raise ArgumentError(f"{name} = {short_repr(value)}: must be a rectangular array of numbers") from None
    if arr.dtype.kind not in "biufc" or isinstance(value, (bool, np.bool_)):
        raise ArgumentTypeError(f"{name} = {short_repr(value)}: must be numbers, not {type(value).__name__}")
    arr = arr.astype(complex if arr.dtype.kind == "c" else float)
    bad = ~np.isfinite(arr)
    if np.any(bad):
        where = tuple(int(i) for i in np.argwhere(bad)[0])
        first = f" ({name}[{', '.join(map(str, where))}] = {arr[where].item()!r})" if where else ""
        raise ArgumentError(f"{name} = {short_repr(value)}: must be finite{first}")
    return arr


def _check_state(x: ArrayLike) -> np.ndarray:
    """States ``(..., 11)``: finite numbers, the roll inside (-pi/2, pi/2)."""
    arr = _numbers(x, "x")
    if arr.shape[-1:] != (_N_STATES,):
        raise ArgumentError(
            f"x has shape {arr.shape}: the state has {_N_STATES} entries along the "
            "last axis (8 coordinates, then the roll, rear wheel and steer rates)"
        )
    roll = arr[..., STATE["phi"]].real
    bad = np.abs(roll) >= np.pi / 2
    if np.any(bad):
        value = float(roll[bad][0]) if roll.ndim else float(roll)
        raise ArgumentError(
            f"x: the roll x[..., {STATE['phi']}] = {value!r} must lie in (-pi/2, pi/2) [rad] "
            "(at pi/2 the bicycle lies on the ground)"
        )
    return arr


def constraint_determinant(pv: np.ndarray, x: np.ndarray) -> float:
    """Determinant of the constraints' block of the dependent speeds (yaw, pitch, front wheel).

    Zero where the rolling constraints do not determine those speeds: the
    kinematic singularity of a steer near 90 degrees. Its sign changes there,
    which is how :func:`bikelib.nonlinear.simulation.simulate` notices the singularity.

    Parameters
    ----------
    pv
        The parameter values of one bicycle, ``(26,)`` (:func:`one_bicycle`).
    x
        One state ``(11,)``, already checked.

    Returns
    -------
    float
        The determinant of the 3x3 block [m^3].

    Examples
    --------
    >>> from bikelib import benchmark
    >>> p = benchmark()
    >>> upright = constraint_determinant(one_bicycle(p), initial_state(p, 5.0))
    >>> steered = constraint_determinant(one_bicycle(p), initial_state(p, 5.0, steer=1.5))
    >>> bool(upright * steered > 0), bool(abs(steered) < abs(upright))
    (True, True)
    """
    q = list(x[:N_COORDINATES])
    A = np.array(numeric_model().constraint(q, [0.0] * 6, [0.0, 0.0], pv), dtype=float).reshape(3, 6)
    return float(np.linalg.det(A[:, list(DEPENDENT_SPEEDS)]))


def _check_torques(torques: ArrayLike) -> np.ndarray:
    T = _numbers(torques, "torques")
    if T.shape[-1:] != (2,):
        raise ArgumentError(f"torques has shape {T.shape}: must be (2,) or (..., 2) [N m]")
    return T


def _finite(values: np.ndarray, what: str) -> np.ndarray:
    """``values`` unless some are not finite: then a ValueError saying ``what`` overflowed."""
    if not np.all(np.isfinite(values)):
        raise ArgumentError(
            f"{what} are not finite (the numbers overflow): the inputs are too large for the model"
        )
    return values


def state_derivative(
    p: BenchmarkParameters | ParameterBatch | Sequence[BenchmarkParameters],
    x: ArrayLike,
    torques: ArrayLike = (0.0, 0.0),
) -> np.ndarray:
    r"""The nonlinear equations of motion :math:`\dot x = f(x, T)`, batched.

    Parameters
    ----------
    p
        The bicycle, a sequence of ``m`` bicycles (then the batch axes of
        ``x`` and ``torques`` must broadcast with ``(m,)``) or a
        :class:`~bikelib.parameters.ParameterBatch` (its shape must
        broadcast with them).
    x
        State, shape ``(11,)`` or a batch ``(..., 11)``, e.g. a time series
        ``(n_times, 11)``: the entries :data:`~bikelib.nonlinear.derivation.STATE_NAMES` along the last
        axis, the coordinates :data:`~bikelib.nonlinear.derivation.COORDINATE_NAMES` [m, m, rad x 6], then
        the roll rate, rear wheel rate and steer rate [rad/s]. Complex values
        are allowed.
    torques
        ``(T_phi, T_delta)`` [N m], shape ``(2,)`` or ``(..., 2)``.

    Returns
    -------
    numpy.ndarray
        :math:`\dot x`, the shape of the broadcast state.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> p = benchmark()
    >>> x = initial_state(p, 5.0)
    >>> xd = state_derivative(p, x)
    >>> accelerations = xd[[STATE["phi_dot"], STATE["thetaR_dot"], STATE["delta_dot"]]]
    >>> xd[STATE["x"]].round(12), abs(accelerations).max() < 1e-12  # forward at 5 m/s, upright
    (np.float64(5.0), np.True_)
    >>> state_derivative(p, np.stack([x, x, x])).shape  # a batch, e.g. a time series
    (3, 11)
    """
    pv = _param_values(p)
    x = _check_state(x)
    T = _check_torques(torques)
    _batch_shape(pv, x, T)
    with np.errstate(all="ignore"):  # overflow is refused below
        xd = unchecked_state_derivative(pv, x, T)
    return _finite(xd, "x, torques: the state derivatives")


def _batch_shape(pv: np.ndarray, x: np.ndarray, T: np.ndarray | None = None) -> tuple[int, ...]:
    """The broadcast batch shape of bicycles, states (and torques), or a ValueError naming them."""
    shapes = {"p": pv.shape[1:], "x": x.shape[:-1]} | ({} if T is None else {"torques": T.shape[:-1]})
    try:
        return np.broadcast_shapes(*shapes.values())
    except ValueError:
        raise ArgumentError(
            "the batch shapes " + ", ".join(f"{k} {v}" for k, v in shapes.items()) + " do not broadcast"
        ) from None


def unchecked_state_derivative(pv: np.ndarray, x: np.ndarray, T: np.ndarray) -> np.ndarray:
    r""":func:`state_derivative` without its checks, for the integrator's inner loop.

    Parameters
    ----------
    pv
        Parameter values ``(26, ...)`` (:func:`one_bicycle`, or stacked).
    x
        States ``(..., 11)``, already checked.
    T
        Torques ``(..., 2)`` [N m], already checked.

    Returns
    -------
    numpy.ndarray
        :math:`\dot x`, the broadcast shape of the states.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> p = benchmark()
    >>> x = initial_state(p, 5.0, roll_rate=0.1)
    >>> fast = unchecked_state_derivative(one_bicycle(p), x, np.zeros(2))
    >>> bool(np.array_equal(fast, state_derivative(p, x)))
    True
    """
    num, shape, q, u, ul, A = _all_speeds(pv, x, T.shape[:-1])
    Tl = entries(T)
    Mu = _stack(num.mass_matrix(q, ul, Tl, pv), shape).reshape(shape + (6, 6))
    Fu = _stack(num.forcing(q, ul, Tl, pv), shape)
    Adu = _stack(num.constraint_rate(q, ul, Tl, pv), shape)
    kkt = np.zeros(shape + (9, 9), dtype=np.result_type(Mu, A, Fu))
    kkt[..., :6, :6] = Mu
    kkt[..., :6, 6:] = np.swapaxes(A, -1, -2)
    kkt[..., 6:, :6] = A
    rhs = np.concatenate([Fu, -Adu], axis=-1)
    try:
        udot = np.linalg.solve(kkt, rhs[..., None])[..., :6, 0]
    except np.linalg.LinAlgError:
        raise ArgumentError(
            "x: the equations of motion are singular at this state (the constrained mass matrix "
            "cannot be inverted); it is not a configuration the model can run"
        ) from None
    rates = _stack(num.contact_rates(q, ul, Tl, pv), shape)
    return np.concatenate([rates, u, udot[..., list(INDEPENDENT_SPEEDS)]], axis=-1)


def pitch_angle(p: BenchmarkParameters, roll: ArrayLike = 0.0, steer: ArrayLike = 0.0) -> np.ndarray:
    """The rear frame's pitch that keeps the front wheel on the ground [rad].

    Solves the holonomic constraint (front contact height zero) by Newton's
    method, vectorised over roll and steer; the pitch is zero in the upright,
    straight reference configuration, where the benchmark's geometry is given.

    Parameters
    ----------
    p
        The bicycle.
    roll, steer
        Roll and steer angles [rad], scalars or broadcastable arrays, each
        finite and inside (-pi/2, pi/2).

    Returns
    -------
    numpy.ndarray
        The pitch [rad], the broadcast shape of ``roll`` and ``steer`` (0-d
        for two scalars).

    Raises
    ------
    ValueError
        If no pitch puts the front wheel on the ground (a strong roll and
        steer together can lay the front wheel flat beneath the ground
        plane: then no configuration of the bicycle has them), naming the
        roll and steer. Among several pitches the one nearest zero is taken.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> abs(float(pitch_angle(benchmark()))) < 1e-15
    True
    >>> th = pitch_angle(benchmark(), 0.0, [-0.3, 0.3])
    >>> bool(th[0] == th[1] and th[0] < 0)  # symmetric; the front drops when steered
    True
    """
    pv = one_bicycle(p)
    angles = {"roll": as_real_array(roll, "roll"), "steer": as_real_array(steer, "steer")}
    for name, val in angles.items():
        if not np.all(np.abs(val) < np.pi / 2):
            raise ArgumentError(f"{name} = {short_repr(val.tolist())}: must lie in (-pi/2, pi/2) [rad]")
    try:
        phi, delta = np.broadcast_arrays(angles["roll"], angles["steer"])
    except ValueError:
        raise ArgumentError(
            f"roll and steer have shapes {angles['roll'].shape} and {angles['steer'].shape}: "
            "they must broadcast together"
        ) from None
    theta = _solve_pitch(pv, phi.ravel(), delta.ravel())
    return theta.reshape(phi.shape) if phi.ndim else np.asarray(theta[0])


#: Pitches [rad] on which :func:`pitch_angle` looks for the root nearest zero
#: when Newton's method from zero does not converge.
_PITCH_GRID = np.linspace(-np.pi, np.pi, 721)


def _solve_pitch(pv: np.ndarray, phi: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """Pitches (n,) on the ground for roll and steer (n,): Newton, then brackets, else a ValueError."""
    from scipy.optimize import brentq, newton

    num = numeric_model()

    def height(theta: ArrayLike, k: int | np.integer | slice = slice(None)) -> np.ndarray:
        q = [0.0, 0.0, 0.0, phi[k], theta, 0.0, delta[k], 0.0]
        return np.asarray(num.holonomic(q, [0.0] * 6, [0.0, 0.0], pv)[0], dtype=float)

    def slope(theta: ArrayLike) -> float | complex | np.ndarray:
        q = [0.0, 0.0, 0.0, phi, theta, 0.0, delta, 0.0]
        return num.holonomic_dpitch(q, [0.0] * 6, [0.0, 0.0], pv)[0]

    if phi.size == 0:
        return np.zeros(0)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # failures are handled below
        result = newton(
            height, np.zeros(phi.shape), fprime=slope, tol=1e-14, maxiter=50, full_output=True, disp=False
        )
    root, info = result[0], result[1]  # (root, RootResults) for one, (root, converged, ...) for more
    theta = np.array(root, dtype=float).reshape(phi.shape)
    converged = np.asarray(getattr(info, "converged", info), dtype=bool).reshape(phi.shape)
    scale = pv[PARAMETER_NAMES.index("rF")] + pv[PARAMETER_NAMES.index("rR")]
    with np.errstate(all="ignore"):
        good = converged & np.isfinite(theta) & (np.abs(height(theta)) < 1e-12 * scale)
    good &= np.abs(theta) < np.pi
    for k in np.flatnonzero(~good):  # Newton failed: the sign change nearest zero pitch
        h = height(_PITCH_GRID, k)
        change = np.flatnonzero(np.sign(h[:-1]) * np.sign(h[1:]) <= 0)
        if change.size == 0:
            where = "below" if h.min() > 0 else "above"  # z points down
            raise ArgumentError(
                f"roll = {float(phi[k])!r}, steer = {float(delta[k])!r}: no pitch puts the front wheel "
                f"on the ground (at every pitch its lowest point stays {np.abs(h).min():.3g} to "
                f"{np.abs(h).max():.3g} m {where} the ground plane); no configuration of the bicycle "
                "has this roll and steer together"
            )
        i = change[np.argmin(np.abs(_PITCH_GRID[change] + _PITCH_GRID[change + 1]))]
        a, b = _PITCH_GRID[i], _PITCH_GRID[i + 1]
        if h[i] == 0:
            theta[k] = a
        else:
            theta[k] = brentq(
                lambda th, k=k: float(height(th, k)), a, b, xtol=1e-15, rtol=4 * np.finfo(float).eps
            )
    return theta


def forward_speed(p: BenchmarkParameters, x: ArrayLike) -> np.ndarray:
    """Forward speed of the rear contact point [m/s] in states ``x`` (..., 11).

    Parameters
    ----------
    p
        The bicycle (bicycles broadcast with the states as in
        :func:`state_derivative`).
    x
        States ``(11,)`` or ``(..., 11)``, as for :func:`state_derivative`.

    Returns
    -------
    numpy.ndarray
        The forward speed [m/s], the batch shape of ``x`` (0-d for one state).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> float(forward_speed(benchmark(), initial_state(benchmark(), 4.0, roll_rate=0.5)))
    4.0
    """
    pv = _param_values(p)
    x = _check_state(x)
    _batch_shape(pv, x)
    with np.errstate(all="ignore"):  # overflow is refused below
        s = _all_speeds(pv, x)
        speed = np.broadcast_to(s.num.speed(s.q, s.ul, [0.0, 0.0], pv)[0], s.shape).copy()
    return _finite(speed, "x: the forward speeds")


def energy(p: BenchmarkParameters, x: ArrayLike) -> np.ndarray:
    r"""Total mechanical energy [J] in states ``x`` (..., 11): kinetic plus gravity.

    The kinetic energy is :math:`\tfrac12 u^T M_u u` with the dependent
    speeds solved from the constraints. The rolling constraints do no work,
    so without torques the energy is constant along a motion: a check of the
    equations independent of the linear benchmark.

    Parameters
    ----------
    p
        The bicycle (bicycles broadcast with the states as in
        :func:`state_derivative`).
    x
        States ``(11,)`` or ``(..., 11)``, as for :func:`state_derivative`.

    Returns
    -------
    numpy.ndarray
        The energy [J], the batch shape of ``x`` (0-d for one state).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> p = benchmark()
    >>> kinetic = energy(p, initial_state(p, 1.0)) - energy(p, initial_state(p, 0.0))
    >>> bool(kinetic > 0.5 * 94 * 1.0**2)  # more than the translation: the wheels spin
    True
    """
    pv = _param_values(p)
    x = _check_state(x)
    _batch_shape(pv, x)
    with np.errstate(all="ignore"):  # overflow is refused below
        num, shape, q, u, ul, _ = _all_speeds(pv, x)
        Mu = _stack(num.mass_matrix(q, ul, [0.0, 0.0], pv), shape).reshape(shape + (6, 6))
        kinetic = 0.5 * np.einsum("...i,...ij,...j->...", u, Mu, u)
        total = kinetic + np.broadcast_to(num.potential(q, ul, [0.0, 0.0], pv)[0], shape)
    return _finite(total, "x: the energies")


def initial_state(
    p: BenchmarkParameters,
    v: float,
    roll: float = 0.0,
    steer: float = 0.0,
    roll_rate: float = 0.0,
    steer_rate: float = 0.0,
) -> np.ndarray:
    """A consistent state (11,) at forward speed ``v``: pitch solved, speeds rolling.

    The bicycle starts at the origin heading along x, with the given roll and
    steer and their rates; the pitch solves the holonomic constraint
    (:func:`pitch_angle`) and the rear wheel rate gives the rear contact the
    forward speed ``v``. Every argument but ``p`` is one finite number.

    Parameters
    ----------
    p
        The bicycle.
    v
        Forward speed of the rear contact [m/s], ``|v|`` at most
        :data:`bikelib.validation.MAX_SPEED`.
    roll, steer
        Roll and steer angles [rad], inside (-pi/2, pi/2) and on the ground
        together (see :func:`pitch_angle`).
    roll_rate, steer_rate
        Roll and steer rates [rad/s].

    Returns
    -------
    numpy.ndarray
        The state, shape ``(11,)``: the entries :data:`~bikelib.nonlinear.derivation.STATE_NAMES`.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> x = initial_state(benchmark(), 5.0)
    >>> float(x[STATE["thetaR_dot"]])  # rear wheel rate = -v / rR [rad/s]
    -16.666666666666668
    """
    one_bicycle(p)
    speed = as_speeds(v)
    if speed.ndim != 0:
        raise ArgumentError(f"v = {short_repr(v)}: initial_state takes one speed (a scalar) [m/s]")
    v = float(speed)
    roll, steer = as_real_scalar(roll, "roll"), as_real_scalar(steer, "steer")
    roll_rate = as_real_scalar(roll_rate, "roll_rate")
    steer_rate = as_real_scalar(steer_rate, "steer_rate")
    x = np.zeros(_N_STATES)
    x[STATE["phi"]], x[STATE["delta"]] = roll, steer
    x[STATE["theta"]] = pitch_angle(p, roll, steer)
    x[STATE["phi_dot"]], x[STATE["delta_dot"]] = roll_rate, steer_rate
    wheel = STATE["thetaR_dot"]  # forward speed is affine in the rear wheel rate
    x[wheel] = 0.0
    s0 = forward_speed(p, x)
    x[wheel] = 1.0
    slope = forward_speed(p, x) - s0
    x[wheel] = (v - s0) / slope
    return _finite(x, "roll_rate, steer_rate: the rates of the initial state")


#: Complex step [-] of :func:`linearised_matrices`.
_STEP = 1e-30


def linearised_matrices(
    p: BenchmarkParameters | ParameterBatch | Sequence[BenchmarkParameters],
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    r"""``(M, C1, K0, K2)`` of the nonlinear model, linearised about upright running.

    The nonlinear right-hand side :func:`state_derivative` is differentiated
    at the upright, straight configuration by the complex step
    :math:`f'(x) = \operatorname{Im} f(x + ih)/h` (``h = 1e-30``): no
    subtraction, so the derivatives are exact to rounding. With
    :math:`J_q, J_{\dot q}, J_T` the derivatives of the roll and steer
    accelerations by roll and steer, their rates and the torques,

    .. math::

        M = J_T^{-1}, \quad v C_1 = -M J_{\dot q}, \quad
        g K_0 + v^2 K_2 = -M J_q,

    evaluated at ``v = 0`` (which isolates :math:`g K_0`) and at ``v = 1``
    m/s with ``g = 0`` (which isolates :math:`C_1` and :math:`K_2`), all in
    one batched evaluation.

    Parameters
    ----------
    p
        A bicycle, a sequence of ``m`` bicycles or a
        :class:`~bikelib.parameters.ParameterBatch` of shape ``S``.

    Returns
    -------
    M, C1, K0, K2 : numpy.ndarray
        Shapes ``(2, 2)``, ``(m, 2, 2)`` for ``m`` bicycles or ``S + (2, 2)``
        for a batch; units as in :func:`bikelib.model.canonical_matrices`.

    Examples
    --------
    >>> from bikelib import benchmark, canonical_matrices
    >>> M, C1, K0, K2 = linearised_matrices(benchmark())
    >>> bool(np.abs(M - canonical_matrices(benchmark())[0]).max() < 1e-10)
    True
    """
    pv = _param_values(p)
    single = pv.ndim == 1
    batch = pv.shape[1:]
    pv = pv.reshape(26, -1)
    m = pv.shape[1]
    rR = pv[PARAMETER_NAMES.index("rR")]
    g_index = PARAMETER_NAMES.index("g")
    # 2 conditions (v = 0 with gravity; v = 1 without) x 6 directions
    # (phi, delta, phi', delta', T_phi, T_delta).
    cases = pv[:, :, None, None] * np.ones((1, 1, 2, 6))
    cases[g_index, :, 1, :] = 0.0
    x = np.zeros((m, 2, 6, _N_STATES), dtype=complex)
    x[:, 1, :, STATE["thetaR_dot"]] = -1.0 / rR[:, None]  # v = 1 m/s upright: thetaR' = -v / rR
    T = np.zeros((m, 2, 6, 2), dtype=complex)
    for k, row in enumerate(LINEAR_STATES):  # directions 0-3: phi, delta, phi', delta'
        x[:, :, k, row] += 1j * _STEP
    T[:, :, 4, 0] += 1j * _STEP
    T[:, :, 5, 1] += 1j * _STEP
    xd = unchecked_state_derivative(cases, x, T)  # (m, 2, 6, 11)
    rates = [STATE["phi_dot"], STATE["delta_dot"]]
    acc = xd[..., rates].imag / _STEP  # (m, 2, 6, 2): d(phi'', delta'')/d(direction)
    J = np.swapaxes(acc, -1, -2)  # (m, 2 cases, 2 rows, 6 directions)
    M = np.linalg.inv(J[:, 0, :, 4:6])
    K0 = -M @ J[:, 0, :, 0:2] / pv[g_index][:, None, None]
    K2 = -M @ J[:, 1, :, 0:2]
    C1 = -M @ J[:, 1, :, 2:4]
    if single:
        return M[0], C1[0], K0[0], K2[0]
    shape = batch + (2, 2)
    return M.reshape(shape), C1.reshape(shape), K0.reshape(shape), K2.reshape(shape)


def ground_gap(pv: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Height of the front contact point above the ground plane [m], in states ``x``.

    Zero on the ground: the holonomic constraint, which an integration does
    not enforce, so its drift measures the integration's error.

    Parameters
    ----------
    pv
        The parameter values of one bicycle, ``(26,)`` (:func:`one_bicycle`).
    x
        States ``(..., 11)``, already checked.

    Returns
    -------
    numpy.ndarray
        The height [m] (z points down: positive below the ground), the batch shape of ``x``.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> p = benchmark()
    >>> gap = ground_gap(one_bicycle(p), np.stack([initial_state(p, 5.0, roll=0.2, steer=0.3)] * 2))
    >>> gap.shape, bool(np.abs(gap).max() < 1e-12)
    ((2,), True)
    """
    height = numeric_model().holonomic(entries(x[..., :N_COORDINATES]), [0.0] * 6, [0.0, 0.0], pv)[0]
    return np.broadcast_to(height, x.shape[:-1]).copy()
