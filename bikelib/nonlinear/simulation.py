r"""Simulations of the nonlinear Whipple bicycle: :func:`simulate` and its result.

The integrator (``scipy.integrate.solve_ivp``, DOP853) is watched: the
torques are checked at every evaluation, the motion is kept inside the
model's range, the steps are counted, and the fall and the kinematic
singularity end the run. Nothing is integrated through a non-finite value.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ArgumentError, ArgumentTypeError, BudgetError
from ..parameters import PARAMETER_NAMES, BenchmarkParameters
from ..validation import (
    MAX_SPEED,
    as_real_scalar,
    as_times,
    short_repr,
)
from .derivation import LINEAR_STATES, N_COORDINATES, STATE, STATE_NAMES
from .numeric import (
    constraint_determinant,
    forward_speed,
    ground_gap,
    initial_state,
    one_bicycle,
    unchecked_state_derivative,
)

__all__ = [
    "Simulation",
    "MAX_STEPS",
    "MAX_SECONDS",
    "simulate",
]


@dataclasses.dataclass(frozen=True)
class Simulation:
    """A nonlinear simulation (the result of :func:`simulate`).

    Attributes
    ----------
    t
        Times [s], shape ``(n,)``.
    x
        States, shape ``(n, 11)``: time along the first axis, the entries
        :data:`~bikelib.nonlinear.derivation.STATE_NAMES` along the second (index them with :data:`~bikelib.nonlinear.derivation.STATE`).
    speed
        Forward speed of the rear contact [m/s], shape ``(n,)``.
    fell
        Whether the bicycle fell: the run stopped early, at the fall (see ``fall``).
    max_ground_gap
        Largest height of the front contact above or below the ground over
        the run [m]: the drift of the holonomic constraint, which the
        integration does not enforce.
    fall
        What ended the run early: ``"roll"``, the roll reached ``fall_angle``; ``"steer"``, the
        front wheel turned across the rear frame's heading, the kinematic singularity of the
        rolling constraints past which the model cannot go (a bicycle that falls slowly often
        steers there first); ``None`` if the run went to its end.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> sim = simulate(benchmark(), 5.0, np.linspace(0.0, 1.0, 11), roll_rate=0.1)
    >>> sim.t.shape, sim.x.shape, sim.fell
    ((11,), (11, 11), False)
    >>> round(float(sim.speed[0]), 6), bool(sim.max_ground_gap < 1e-9)
    (5.0, True)
    >>> slow = simulate(benchmark(), 2.0, np.linspace(0.0, 5.0, 6), roll_rate=0.1)
    >>> slow.fell, slow.t.tolist()  # below the weave speed it falls, between 1 and 2 s
    (True, [0.0, 1.0])
    """

    t: np.ndarray
    x: np.ndarray
    speed: np.ndarray
    fell: bool
    max_ground_gap: float
    fall: str | None = None

    @property
    def roll(self) -> np.ndarray:
        """Roll angle [rad], shape ``(n,)``.

        Examples
        --------
        >>> from bikelib import benchmark
        >>> sim = simulate(benchmark(), 5.0, np.linspace(0.0, 1.0, 11), roll_rate=0.1)
        >>> sim.roll[:5].round(4)  # the first 0.4 s after a push to the right
        array([0.    , 0.0094, 0.0166, 0.0205, 0.0208])
        """
        return self.x[:, STATE["phi"]]

    @property
    def steer(self) -> np.ndarray:
        """Steer angle [rad], shape ``(n,)``.

        Examples
        --------
        >>> from bikelib import benchmark
        >>> sim = simulate(benchmark(), 5.0, np.linspace(0.0, 1.0, 11), roll_rate=0.1)
        >>> sim.steer[:5].round(4)  # the bicycle steers into the roll
        array([0.    , 0.0057, 0.0145, 0.0208, 0.0229])
        """
        return self.x[:, STATE["delta"]]

    @property
    def linear_state(self) -> np.ndarray:
        """The linear model's states (:data:`bikelib.model.STATE_NAMES`), shape ``(n, 4)``.

        ``[phi, delta, phi_dot, delta_dot]`` at every time, the shape of
        :func:`bikelib.modes.free_response`.

        Examples
        --------
        >>> from bikelib import benchmark
        >>> sim = simulate(benchmark(), 5.0, np.linspace(0.0, 1.0, 11), roll_rate=0.1)
        >>> sim.linear_state.shape, sim.linear_state[0].tolist()
        ((11, 4), [0.0, 0.0, 0.1, 0.0])
        """
        return self.x[:, LINEAR_STATES]


#: Default largest number of integration steps of :func:`simulate`: a guard
#: behind the real ones (finite times, finite equations, the fall event), so
#: that no run can go on without end; a typical run of a few seconds takes
#: a few hundred steps, one at 1000 m/s about 400 a second.
MAX_STEPS = 20_000

#: Default budget of :func:`simulate` in seconds of computing (wall-clock)
#: time: a run of the benchmark bicycle takes about 0.2 s for every 10 s of
#: motion at 5 m/s, so the book's runs take a small part of it; a longer run
#: stops at the budget and reports how far it got (:class:`bikelib.errors.BudgetError`).
MAX_SECONDS = 10.0


class _Terminal:
    """An event function of ``solve_ivp`` that ends the run when it crosses zero."""

    terminal = True

    def __init__(self, function: Callable[[float, np.ndarray], float]) -> None:
        self.function = function

    def __call__(self, time_: float, x: np.ndarray) -> float:
        return self.function(time_, x)


@dataclasses.dataclass
class _Watch:
    """What watches one integration of :func:`simulate`, so that nothing passes unnoticed.

    It checks the torques at every evaluation, keeps the integration inside
    the model's range (finite equations, rates below ``max_rate``), counts the
    steps against ``max_steps``, and gives the fall and the kinematic
    singularity as terminal events. Every refusal names the time and the state.
    """

    pv: np.ndarray
    torques: Callable[[float, np.ndarray], ArrayLike] | None
    t: ArrayLike  # the output times as given, for the messages
    t_end: float
    fall_angle: float
    rtol: float
    max_steps: int
    max_seconds: float
    x0: np.ndarray
    steps: int = 0  # accepted steps (calls of the event functions)
    step_time: float = 0.0  # the time [s] of the last accepted step
    stop_at: float = np.inf  # where the budget ends the run, once it is spent
    spent: str | None = None  # the budget spent: "max_steps" or "max_seconds"
    evaluations: int = 0  # of the equations, rejected steps included
    last: tuple[float, np.ndarray, np.ndarray] = (0.0, np.zeros(0), np.zeros(2))  # t, x, T

    def __post_init__(self) -> None:
        radii = self.pv[PARAMETER_NAMES.index("rR")], self.pv[PARAMETER_NAMES.index("rF")]
        self.max_rate = 2 * MAX_SPEED / min(radii)
        self.det0 = constraint_determinant(self.pv, self.x0)
        if not abs(self.det0) > 0:
            raise ArgumentError(
                f"roll = {float(self.x0[STATE['phi']])!r}, steer = {float(self.x0[STATE['delta']])!r}: the "
                "bicycle starts at a kinematic singularity of the rolling constraints (they do not determine "
                "the yaw and pitch rates)"
            )
        self.last = (0.0, self.x0, self.torque(0.0, self.x0))  # a bad torques function is refused now
        self.started = time.perf_counter()

    def torque(self, time_: float, x: np.ndarray) -> np.ndarray:
        """The torques at ``time_``, checked: two finite real numbers [N m]."""
        if self.torques is None:
            return np.zeros(2)
        value = self.torques(time_, x.copy())
        try:
            T = np.asarray(value)
            kind = T.dtype.kind
        except ValueError:
            kind = "O"
        at = f"at t = {float(time_):.6g} s"
        if kind not in "biuf":
            raise ArgumentTypeError(
                f"torques(t, x) = {short_repr(value)} {at}: must return two real numbers (T_phi, T_delta) [N m]"
            )
        if T.shape != (2,):
            raise ArgumentError(
                f"torques(t, x) has shape {T.shape} {at}: must return two numbers (T_phi, T_delta) [N m]"
            )
        T = T.astype(float)
        if not np.all(np.isfinite(T)):
            raise ArgumentError(
                f"torques(t, x) = {T.tolist()!r} {at}: the torques must be finite [N m]; "
                "the motion is not integrated through them"
            )
        return T

    def where(self, time_: float, x: np.ndarray, T: np.ndarray) -> str:
        """``at t = ... s (phi = ..., ...)``: where a refusal happened."""
        shown = ", ".join(f"{n} = {x[STATE[n]]:.6g}" for n in ("phi", "delta", "phi_dot", "delta_dot"))
        if self.torques is not None:
            shown += f", torques(t, x) = {T.tolist()!r}"
        return f"at t = {float(time_):.6g} s ({shown})"

    def too_long(self, time_: float, partial: Simulation | None = None) -> BudgetError:
        """The refusal of a run that spent its budget of steps or seconds at ``time_``."""
        spent = self.spent or "max_steps"
        budget = (
            f"max_steps = {self.max_steps} integration steps"
            if spent == "max_steps"
            else (f"max_seconds = {self.max_seconds!r} s of computing")
        )
        return BudgetError(
            f"t = {short_repr(self.t)}: the run spent its budget of {budget} (it reached t = "
            f"{float(time_):.6g} of {self.t_end:.6g} s, in {self.steps} steps and "
            f"{time.perf_counter() - self.started:.3g} s; the motion so far is the error's 'partial'); "
            f"shorten it, loosen rtol = {self.rtol!r} and atol, or raise {spent}",
            spent,
            float(time_),
            partial,
        )

    def budget(self, time_: float, x: np.ndarray) -> float:
        """Positive until the steps or the seconds are spent, then ends the run at the last step.

        It is the last event, so ``falls`` has counted this step; from then on it is
        ``stop_at - t``, whose root the integrator finds at the previous step.
        """
        if self.spent is None:
            if self.steps > self.max_steps:
                self.spent = "max_steps"
            elif time.perf_counter() - self.started > self.max_seconds:
                self.spent = "max_seconds"
            if self.spent is not None:
                self.stop_at = self.step_time
            else:
                self.step_time = time_
                return 1.0
        return self.stop_at - time_

    def rhs(self, time_: float, x: np.ndarray) -> np.ndarray:
        """The equations of motion, refused where they are not finite."""
        self.evaluations += 1
        if self.evaluations > 20 * self.max_steps or (  # rejected steps too (a DOP853 step takes 12 to 15)
            self.evaluations % 64 == 0 and time.perf_counter() - self.started > 2 * self.max_seconds
        ):
            self.spent = self.spent or (
                "max_steps" if self.evaluations > 20 * self.max_steps else "max_seconds"
            )
            raise self.too_long(time_)
        T = self.torque(time_, x)
        self.last = time_, x, T
        if np.all(np.isfinite(x)):
            xd = unchecked_state_derivative(self.pv, x, T)
            if np.all(np.isfinite(xd)):
                return xd
        raise ArgumentError(
            f"the equations of motion are not finite {self.where(time_, x, T)}: the motion left the range "
            "of the model (rates or torques too large); the run is refused rather than integrated "
            "through non-finite values"
        )

    def falls(self, time_: float, x: np.ndarray) -> float:
        """Positive until ``|roll|`` reaches the fall angle; called once a step, so it counts them."""
        self.steps += 1
        rates = np.abs(x[N_COORDINATES:])
        if not np.all(rates <= self.max_rate):
            name = STATE_NAMES[N_COORDINATES + int(np.argmax(rates))]
            raise ArgumentError(
                f"the motion leaves the range of the model {self.where(time_, x, self.last[2])}: the rate "
                f"{name} = {x[STATE[name]]:.6g} rad/s exceeds 2 MAX_SPEED / min(rR, rF) = {self.max_rate:.6g} "
                f"rad/s (points of the bicycle faster than about {2 * MAX_SPEED:g} m/s); the torques or the "
                f"initial rates (roll_rate = {self.x0[STATE['phi_dot']]:.6g}, steer_rate = "
                f"{self.x0[STATE['delta_dot']]:.6g} rad/s) are too large"
            )
        return self.fall_angle - abs(x[STATE["phi"]])

    def singular(self, time_: float, x: np.ndarray) -> float:
        """Positive until the rolling constraints become singular (the sign of their determinant)."""
        return constraint_determinant(self.pv, x) / self.det0


def _checked_options(
    fall_angle: float, rtol: float, atol: float, max_steps: int, max_seconds: float, torques: object
) -> tuple[float, float, float, float]:
    """``fall_angle``, ``rtol``, ``atol`` and ``max_seconds`` as floats, every option checked (see :func:`simulate`)."""
    fall_angle = as_real_scalar(fall_angle, "fall_angle")
    if not 0.0 < fall_angle < np.pi / 2:
        raise ArgumentError(f"fall_angle = {fall_angle!r}: must lie in (0, pi/2) [rad]")
    rtol = as_real_scalar(rtol, "rtol")
    if not 1e-13 <= rtol < 1.0:
        raise ArgumentError(f"rtol = {rtol!r}: must lie in [1e-13, 1) (the integrator's relative tolerance)")
    atol = as_real_scalar(atol, "atol", positive=True)
    if isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)):
        raise ArgumentTypeError(f"max_steps = {max_steps!r}: must be a positive integer")
    if max_steps < 1:
        raise ArgumentError(f"max_steps = {max_steps!r}: must be a positive integer")
    max_seconds = as_real_scalar(max_seconds, "max_seconds", positive=True)
    if torques is not None and not callable(torques):
        raise ArgumentTypeError(
            f"torques = {short_repr(torques)}: must be a function torques(t, x) -> (T_phi, T_delta)"
        )
    return fall_angle, rtol, atol, max_seconds


def simulate(
    p: BenchmarkParameters,
    v: float,
    t: ArrayLike,
    *,
    roll: float = 0.0,
    steer: float = 0.0,
    roll_rate: float = 0.0,
    steer_rate: float = 0.0,
    torques: Callable[[float, np.ndarray], ArrayLike] | None = None,
    fall_angle: float = np.pi / 3,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    max_steps: int = MAX_STEPS,
    max_seconds: float = MAX_SECONDS,
) -> Simulation:
    """Simulate the nonlinear bicycle with ``scipy.integrate.solve_ivp``.

    Parameters
    ----------
    p
        The bicycle.
    v
        Initial forward speed [m/s], ``|v|`` at most
        :data:`bikelib.validation.MAX_SPEED`.
    t
        Finite, strictly increasing output times [s], starting at 0 (at most
        :data:`bikelib.validation.MAX_SAMPLES`).
    roll, steer, roll_rate, steer_rate
        Initial disturbance [rad, rad/s], see :func:`~bikelib.nonlinear.numeric.initial_state`; the
        roll must be smaller than ``fall_angle``.
    torques
        ``torques(t, x) -> (T_phi, T_delta)`` [N m], two finite numbers at
        every time; none applied if ``None``.
    fall_angle
        The run stops when ``|roll|`` reaches this angle [rad] (the bicycle
        has fallen; the rider's body would touch the ground), in (0, pi/2).
    rtol, atol
        Tolerances of the integrator (DOP853): ``rtol`` in [1e-13, 1),
        ``atol`` positive.
    max_steps, max_seconds
        The run's budget: the largest number of integration steps, and of
        seconds of computing (wall-clock) time. A run that spends either
        stops at its last step and raises a :class:`~bikelib.errors.BudgetError`
        that says how far it got and holds the motion so far (``partial``).

    Returns
    -------
    Simulation
        The times, states and forward speeds of the run, up to the fall if
        the bicycle fell: when the roll reaches ``fall_angle``, or the steer the
        kinematic singularity of the rolling constraints (``Simulation.fall``
        says which).

    Raises
    ------
    ValueError
        For an argument out of its range (naming it, its value and the
        rule); if the torques or the equations of motion stop being finite
        during the run (naming the time and the state; the equations are
        never integrated through a non-finite value); if the integrator
        cannot meet the tolerances; a :class:`~bikelib.errors.BudgetError` if it spends
        ``max_steps`` or ``max_seconds``;
        if a roll, steer or rear wheel rate exceeds ``2 MAX_SPEED / min(rR, rF)``
        (points of the bicycle faster than about 2000 m/s: beyond the model's
        range, see :data:`bikelib.validation.MAX_SPEED`); if it starts at the
        kinematic singularity of the rolling constraints.
    TypeError
        For an argument of the wrong kind (a ``torques`` that is not
        callable, or that returns no numbers).

    Examples
    --------
    >>> from bikelib import benchmark
    >>> sim = simulate(benchmark(), 5.0, [0.0, 1.0], roll_rate=0.1)
    >>> sim.fell, sim.x.shape, bool(sim.max_ground_gap < 1e-9)
    (False, (2, 11), True)
    >>> simulate(benchmark(), 5.0, [0.0, float("inf")])
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: t = [0.0, inf]: must be finite
    """
    from scipy.integrate import solve_ivp

    pv = one_bicycle(p)
    times = as_times(t, "t", from_zero=True)
    fall_angle, rtol, atol, max_seconds = _checked_options(
        fall_angle, rtol, atol, max_steps, max_seconds, torques
    )
    x0 = initial_state(p, v, roll, steer, roll_rate, steer_rate)  # refuses roll and steer off the ground
    if abs(x0[STATE["phi"]]) >= fall_angle:
        raise ArgumentError(
            f"roll = {float(x0[STATE['phi']])!r}: the bicycle would start fallen, at or past fall_angle = "
            f"{fall_angle!r} [rad]; |roll| must be smaller than fall_angle"
        )
    watch = _Watch(pv, torques, t, float(times[-1]), fall_angle, rtol, max_steps, max_seconds, x0)
    with np.errstate(all="ignore"):  # overflow ends the run in the watch, never silently
        sol = solve_ivp(
            watch.rhs,
            (0.0, times[-1]),
            x0,
            method="DOP853",
            t_eval=times,
            events=[_Terminal(watch.falls), _Terminal(watch.singular), _Terminal(watch.budget)],
            rtol=rtol,
            atol=atol,
        )
    if sol.status < 0:
        raise ArgumentError(
            f"rtol = {rtol!r}, atol = {atol!r}: the integrator cannot meet these tolerances "
            f"{watch.where(*watch.last)} ({sol.message}); the motion is too violent for them (torques or "
            "rates too large), or they are too tight"
        )
    x = sol.y.T  # time along the first axis
    fell = sol.status == 1 and not sol.t_events[2].size
    result = Simulation(
        t=sol.t,
        x=x,
        speed=forward_speed(p, x),
        fell=bool(fell),
        max_ground_gap=float(np.max(np.abs(ground_gap(pv, x)))) if len(x) else 0.0,
        fall=None if not fell else "steer" if sol.t_events[1].size else "roll",
    )
    if sol.t_events[2].size:
        raise watch.too_long(float(sol.t_events[2][0]), result)
    return result
