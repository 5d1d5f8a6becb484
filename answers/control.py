"""Answers of the exercises of the chapters *Controllability and control* and *Conclusions*.

Each answer is computed with :mod:`bikelib`, never typed in; students check
theirs with :func:`bikelib.exercises.check`. The examples below show the kind
of answer (a number, a row of gains), never its value: the values are
asserted in ``tests/test_exercises_chapters_10_14.py``.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from bikelib import STATE_NAMES, benchmark, state_matrices
from bikelib.controllability import input_matrix, output_matrix, uncontrollable_speeds, unobservable_speeds
from bikelib.design import bryson_weights, lqe, lqr_schedule
from bikelib.simulation import MAXIMA, PATH_STATE, TORQUE_MAX, lane_change, path_matrices, push_recovery
from bikelib.stable_speeds import stable_range_batch

from . import answer

#: The two-state system :math:`\dot x = Ax + bu` of the worked PBH example
#: (its eigenvalues are 1 and -2 [1/s]).
PBH_EXAMPLE_A = ((0.0, 1.0), (2.0, -1.0))

#: The scalar LQR problem :math:`\dot x = ax + bu`, cost
#: :math:`\int (qx^2 + ru^2)\,dt` of the by-hand exercise: ``(a, b, q, r)``.
LQR_SCALAR = (2.0, 1.0, 5.0, 1.0)

#: The closed-loop poles [1/s] of the pole-placement exercise.
PLACE_POLES = (-2.0, -3.0, -4.0, -5.0)

#: Noise of the book's Kalman filter: torque [N m] on each input, and the
#: steer-angle [rad] and roll-rate [rad/s] sensors (standard deviations).
OBSERVER_NOISE = (1.0, np.radians(0.1), np.radians(0.5))

#: Speeds [m/s] of the book's LQR gain schedule.
SCHEDULE_SPEEDS = np.linspace(0.5, 10.0, 100)

#: The steer-torque limit [N m] of the lane-change design exercise.
LANE_CHANGE_TORQUE = 1.0


def book_weights() -> tuple[np.ndarray, np.ndarray]:
    """The LQR weights ``(Q, R)`` of the book, by Bryson's rule from MAXIMA and TORQUE_MAX.

    >>> [w.shape for w in book_weights()]
    [(4, 4), (1, 1)]
    """
    Q = bryson_weights(*(MAXIMA[name] for name in STATE_NAMES))
    return Q, bryson_weights(TORQUE_MAX)


@answer(
    "ex-pbh-example",
    rtol=1e-6,
    unit="",
    hint="find the left eigenvector w of A for the unstable eigenvalue (w^T (lambda I - A) = 0) "
    "and choose beta so that w^T b = 0 for b = (1, beta)",
)
def pbh_example_beta() -> float:
    """The second entry of ``b = (1, beta)`` that hides the unstable mode of PBH_EXAMPLE_A.

    >>> isinstance(pbh_example_beta(), float)
    True
    """
    lam, W = np.linalg.eig(np.array(PBH_EXAMPLE_A).T)  # left eigenvectors of A
    w = W[:, np.argmax(lam.real)].real
    return float(-w[0] / w[1])


@answer(
    "ex-steer-uncontrollable",
    rtol=1e-5,
    unit="m/s",
    hint="set the whole roll row of P(s) to zero: s^2 = -g K0[phi,phi]/M[phi,phi] "
    "with the negative root s, then solve the quadratic in v",
)
def steer_uncontrollable() -> float:
    """The higher speed at which steer torque loses a mode (the stable one).

    >>> isinstance(steer_uncontrollable(), float)
    True
    """
    return float(uncontrollable_speeds(benchmark(), "T_delta")[-1])


@answer(
    "ex-gyro-blind",
    rtol=1e-5,
    unit="m/s",
    hint="a rate sensor cannot see a motion whose eigenvalue is zero; "
    "find the speed at which an eigenvalue of this bicycle passes through zero",
)
def gyro_blind() -> float:
    """Highest speed below 10 m/s where a roll-rate gyro alone fails, rider of 120 kg.

    >>> isinstance(gyro_blind(), float)
    True
    """
    return float(unobservable_speeds(benchmark().replace(mB=120.0), "phi_dot")[-1])


@answer(
    "ex-lqr-scalar",
    rtol=1e-6,
    unit="",
    hint="the Riccati equation of one state is 2 a s - b^2 s^2 / r + q = 0: take its positive root s, "
    "then k = b s / r",
)
def lqr_scalar_gain() -> float:
    """The LQR gain k of the scalar problem LQR_SCALAR, from ``control.lqr``.

    >>> isinstance(lqr_scalar_gain(), float)
    True
    """
    import control

    a, b, q, r = LQR_SCALAR
    K, _, _ = control.lqr(a, b, q, r)
    return float(np.asarray(K).item())


@answer(
    "ex-place-gains",
    rtol=1e-4,
    unit="N m/rad, N m s/rad",
    hint="use control.place(A, B[:, 1:], poles) on the state matrices at 3 m/s; "
    "the answer is the gain row [k_phi, k_delta, k_phi_dot, k_delta_dot]",
)
def place_gains() -> np.ndarray:
    """Steer-torque gains placing the closed-loop poles at PLACE_POLES at 3 m/s.

    >>> place_gains().shape
    (4,)
    """
    import control

    A, B = state_matrices(benchmark(), 3.0)
    return np.asarray(control.place(A, input_matrix(B, "T_delta"), PLACE_POLES))[0]


def observer_eigenvalues(v: float, sensor_scale: float = 1.0) -> np.ndarray:
    """Eigenvalues [1/s] of the book's Kalman filter (steer angle and roll rate) at speed ``v`` [m/s].

    ``sensor_scale`` divides both sensor standard deviations of OBSERVER_NOISE.

    >>> observer_eigenvalues(5.0).shape
    (4,)
    """
    torque, *sensors = OBSERVER_NOISE
    A, B = state_matrices(benchmark(), v)
    RN = np.diag((np.array(sensors) / sensor_scale) ** 2)
    return lqe(A, B, output_matrix(["delta", "phi_dot"]), torque**2 * np.eye(2), RN)[2]


@answer(
    "ex-observer-error",
    rtol=1e-3,
    unit="s",
    hint="the error obeys e' = (A - LC) e: its slowest part decays like exp(Re(lambda) t) with the "
    "observer eigenvalue of largest real part; solve exp(Re(lambda) t) = 0.01 for t",
)
def observer_error_time() -> float:
    """Time [s] for the slowest part of the observer's error to fall to 1 % at 5 m/s.

    >>> isinstance(observer_error_time(), float)
    True
    """
    return float(np.log(100.0) / -observer_eigenvalues(5.0).real.max())


@answer(
    "ex-heavy-schedule",
    rtol=1e-3,
    unit="1/s",
    hint="bikelib.design.lqr_schedule(p.replace(mB=180.0), speeds, Q, R) with the book's Q, R and "
    "speeds; the answer is the largest real part of all its closed-loop eigenvalues",
)
def heavy_schedule_slowest() -> float:
    """Largest real part [1/s] of the closed loop of the gain schedule for a rear frame and rider of 180 kg.

    >>> isinstance(heavy_schedule_slowest(), float)
    True
    """
    _, _, closed = lqr_schedule(benchmark().replace(mB=180.0), SCHEDULE_SPEEDS, *book_weights())
    return float(closed.real.max())


@answer(
    "ex-turn-radius",
    rtol=1e-4,
    unit="m",
    hint="in a steady turn the steer rate is zero: the heading rate is v delta cos(lambda) / w, "
    "and the radius is the speed divided by the heading rate (delta in radians)",
)
def turn_radius() -> float:
    """Radius [m] of the rear contact's steady turn with a steer angle of 5 degrees (linear model).

    >>> isinstance(turn_radius(), float)
    True
    """
    v = 5.0
    A6, _ = path_matrices(benchmark(), v)
    heading_rate = A6[PATH_STATE["psi"], PATH_STATE["delta"]] * np.radians(5.0)  # [rad/s]
    return float(v / heading_rate)


@answer(
    "ex-push-low-speed",
    rtol=1e-3,
    unit="N m",
    hint="bikelib.simulation.push_recovery(p, 0.5, impulse=5.0) returns (t, x, u); "
    "the answer is the largest absolute steer torque u",
)
def push_low_speed_torque() -> float:
    """Peak steer torque [N m] recovering from the book's push (5 N m s) at 0.5 m/s.

    >>> isinstance(push_low_speed_torque(), float)
    True
    """
    _, _, u = push_recovery(benchmark(), 0.5, impulse=5.0)
    return float(np.max(np.abs(u)))


def _lane_change_peak(duration: float) -> float:
    """Peak steer torque [N m] of the book's 3 m lane change at 5 m/s."""
    _, _, u, _ = lane_change(benchmark(), 5.0, duration=duration, t_end=duration + 11.0)
    return float(np.max(np.abs(u)))


@answer(
    "ex-lane-change-torque",
    rtol=1e-2,
    unit="s",
    hint="the peak torque falls as the lane change gets slower: find where it "
    "crosses the limit, e.g. with scipy.optimize.brentq on peak(duration) - limit",
)
def lane_change_duration() -> float:
    """Shortest duration of the lane change whose peak steer torque is the limit.

    >>> isinstance(lane_change_duration(), float)
    True
    """
    return float(brentq(lambda d: _lane_change_peak(d) - LANE_CHANGE_TORQUE, 0.5, 6.0, xtol=1e-4))


@answer(
    "ex-mass-range",
    rtol=1e-4,
    unit="m/s",
    hint="the width is v_capsize - v_weave of bikelib.stable_speed_range for the bicycle with mB = 120 kg",
)
def mass_range_width() -> float:
    """Width of the self-stable speed range with a rear frame and rider of 120 kg.

    >>> isinstance(mass_range_width(), float)
    True
    """
    v_weave, v_capsize = stable_range_batch(benchmark().replace(mB=120.0))
    return float(v_capsize - v_weave)


@answer(
    "ex-heavy-steer-speed",
    rtol=1e-5,
    unit="m/s",
    hint="the same roll-row condition as ex-steer-uncontrollable, with mB = 180 kg",
)
def heavy_steer_speed() -> float:
    """The higher steer-uncontrollable speed with a rear frame and rider of 180 kg.

    >>> isinstance(heavy_steer_speed(), float)
    True
    """
    return float(uncontrollable_speeds(benchmark().replace(mB=180.0), "T_delta")[-1])
