"""Bad input to the simulations answers correctly or is refused clearly, and never hangs.

One regression test per reported failure of ``bikelib.nonlinear`` and
``bikelib.simulation`` (hangs, silent ``nan`` trajectories, unhelpful
errors), and of the linear model and its analyses (overflowing bicycles,
speeds beyond ``MAX_SPEED``, arguments that are not numbers), plus the boundary checks of their public functions: every refusal
is a ValueError or TypeError whose message names the argument, and every
call here returns within a few seconds (:func:`within`).
"""

import contextlib
import math
import signal

import numpy as np
import pytest

import bikelib
from bikelib import controllability, design, modes, stable_speeds
from bikelib import nonlinear as nl
from bikelib import simulation as bs
from bikelib.errors import BudgetError
from bikelib.nonlinear import STATE
from bikelib.validation import MAX_SAMPLES, as_real_array, as_real_scalar, as_times

INF, NAN = float("inf"), float("nan")


@contextlib.contextmanager
def within(seconds: float):
    """Fail (instead of hanging) if the block takes longer than ``seconds``."""

    def timeout(signum, frame):
        raise AssertionError(f"did not return within {seconds} s: a hang")

    old = signal.signal(signal.SIGALRM, timeout)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


@pytest.fixture(scope="module")
def p():
    nl.numeric_model()  # derive and lambdify once, outside the time limits
    return bikelib.benchmark()


# -- nonlinear.simulate: the hangs -------------------------------------------------------------


@pytest.mark.parametrize("end", [INF, NAN, -INF])
def test_simulate_refuses_non_finite_times(p, end):
    """Was: never returned (solve_ivp integrating towards t = inf or nan)."""
    with within(5), pytest.raises(ValueError, match=r"t = \[0.0, (-?inf|nan)\]: must be finite"):
        nl.simulate(p, 5.0, [0.0, end])


@pytest.mark.parametrize("bad", [NAN, INF])
def test_simulate_refuses_non_finite_torques_at_once(p, bad):
    """Was: never returned (a torque function returning nan)."""
    with (
        within(5),
        pytest.raises(ValueError, match=r"torques\(t, x\) = \[.*\] at t = 0 s: the torques must be finite"),
    ):
        nl.simulate(p, 5.0, [0.0, 1.0], torques=lambda t, x: (bad, 0.0))


def test_simulate_refuses_torques_that_turn_nan_during_the_run(p):
    def torques(t, x):
        return (0.0, NAN if t > 0.5 else 0.1)

    with within(5), pytest.raises(ValueError, match=r"torques\(t, x\) = \[0.0, nan\] at t = 0.5\d* s"):
        nl.simulate(p, 5.0, [0.0, 1.0], torques=torques)


def test_simulate_never_integrates_through_an_overflow(p):
    """Finite but enormous torques make the step size collapse: refused, naming the torques."""
    with within(5), pytest.raises(ValueError, match=r"rtol = .*atol = .*torques\(t, x\) = \[1e\+300, 0.0\]"):
        nl.simulate(p, 5.0, [0.0, 1.0], torques=lambda t, x: (1e300, 0.0))


def test_simulate_checks_the_equations_are_finite(p, monkeypatch):
    """A non-finite right-hand side (from any cause) stops the run with the time and the state."""
    real = nl.simulation.unchecked_state_derivative

    def poisoned(pv, x, T):
        xd = real(pv, x, T)
        return xd * NAN if np.abs(x[STATE["phi"]]) > 0.01 else xd

    monkeypatch.setattr(nl.simulation, "unchecked_state_derivative", poisoned)
    with (
        within(5),
        pytest.raises(ValueError, match=r"equations of motion are not finite at t = .* s \(phi = "),
    ):
        nl.simulate(p, 5.0, [0.0, 1.0], roll_rate=0.5)


def test_simulate_is_bounded_by_max_steps(p):
    t = np.linspace(0.0, 2.0, 201)
    with (
        within(10),
        pytest.raises(BudgetError, match=r"t = .*budget of max_steps = 5 integration steps") as caught,
    ):
        nl.simulate(p, 5.0, t, roll_rate=0.5, max_steps=5)
    error = caught.value
    assert error.budget == "max_steps" and 0.0 < error.reached < 2.0
    partial = error.partial  # the motion up to the last step, the same as a run that ends there
    assert partial.t[-1] <= error.reached < partial.t[-1] + 0.01 and not partial.fell
    whole = nl.simulate(p, 5.0, t[: len(partial.t)], roll_rate=0.5)
    np.testing.assert_allclose(partial.x, whole.x, rtol=1e-7, atol=1e-10)
    assert nl.MAX_STEPS >= 10_000  # the default leaves room for every run of the book
    for bad, error in ((0, ValueError), (2.5, TypeError), (True, TypeError)):
        with pytest.raises(error, match="max_steps = "):
            nl.simulate(p, 5.0, [0.0, 1.0], max_steps=bad)


def test_simulate_a_very_long_run_stops_at_its_budget_in_seconds(p):
    """Was: 20,000 steps of a 1e4 s run took 100 s before the step guard refused it."""
    with (
        within(6),
        pytest.raises(BudgetError, match=r"max_seconds = 1.5 s of computing \(it reached t = ") as caught,
    ):
        nl.simulate(p, 5.0, [0.0, 1e4], roll_rate=0.1, max_seconds=1.5)
    error = caught.value
    assert error.budget == "max_seconds" and 1.0 < error.reached < 1e4
    assert error.partial.t.tolist() == [0.0] and not error.partial.fell  # no output time was reached
    assert nl.MAX_SECONDS <= 15  # "within seconds" by default
    for bad, error_type in ((0.0, ValueError), (-1.0, ValueError), (INF, ValueError), ("5", TypeError)):
        with pytest.raises(error_type, match="max_seconds = "):
            nl.simulate(p, 5.0, [0.0, 1.0], max_seconds=bad)


def test_simulate_a_long_run_ends(p):
    """A finite but long run either finishes or is refused by the step guard, quickly here."""
    with within(20):
        sim = nl.simulate(
            p, 2.0, [0.0, 1e6], roll_rate=0.01, fall_angle=0.5
        )  # below the stable range: it falls
    assert sim.fell and sim.fall == "roll" and sim.t[-1] < 60 and np.all(np.isfinite(sim.x))
    with within(20):  # it steers past 90 degrees before rolling 60: a fall too (it once was refused)
        sim = nl.simulate(p, 2.0, [0.0, 1e6], roll_rate=0.01)
    assert sim.fell and sim.fall == "steer" and sim.t.tolist() == [0.0]


# -- nonlinear: fallen and impossible starts ----------------------------------------------------


def test_simulate_refuses_to_start_fallen(p):
    """Was: integrated a fallen bicycle (the fall event cannot fire from past the angle)."""
    with pytest.raises(
        ValueError, match=r"roll = 1.2: the bicycle would start fallen, at or past fall_angle = 1.0"
    ):
        nl.simulate(p, 5.0, [0.0, 1.0], roll=1.2, fall_angle=1.0)
    with pytest.raises(ValueError, match=r"roll = -1.0: .*fall_angle = 1.0"):
        nl.simulate(p, 5.0, [0.0, 1.0], roll=-1.0, fall_angle=1.0)


@pytest.mark.parametrize("fall_angle", [np.pi / 3, 1.5])
def test_no_pitch_puts_the_front_wheel_on_the_ground(p, fall_angle):
    """Was: RuntimeError from scipy's newton ('Failed to converge after 50 iterations')."""
    message = r"roll = 1.4, steer = 1.4: no pitch puts the front wheel on the ground"
    with within(5), pytest.raises(ValueError, match=message):
        nl.simulate(p, 5.0, [0.0, 1.0], roll=1.4, steer=1.4, fall_angle=fall_angle)
    with pytest.raises(ValueError, match=message):
        nl.pitch_angle(p, [0.0, 1.4], [0.0, 1.4])
    with pytest.raises(ValueError, match=message):
        nl.initial_state(p, 5.0, roll=1.4, steer=1.4)


def test_pitch_angle_where_newton_fails_but_a_root_exists(p):
    """Strong roll and steer: the pitch nearest zero that puts the front wheel on the ground."""
    num = nl.numeric_model()
    pv = list(p.to_dict().values())
    roll, steer = np.array([0.0, 1.2, 1.0, -1.2]), np.array([0.0, 1.2, 1.0, 1.2])
    theta = nl.pitch_angle(p, roll, steer)
    gap = num.holonomic([0, 0, 0, roll, theta, 0, steer, 0], [0] * 6, [0, 0], pv)[0]
    assert np.abs(gap).max() < 1e-12 and np.all(np.abs(theta) < np.pi / 2)
    for k in range(4):  # batched = one at a time
        assert float(nl.pitch_angle(p, roll[k], steer[k])) == pytest.approx(theta[k], abs=1e-12)


def test_pitch_angle_refuses_bad_angles(p):
    with pytest.raises(ValueError, match=r"roll = nan: must be finite"):
        nl.pitch_angle(p, NAN)
    with pytest.raises(TypeError, match=r"steer = 'a': must be real numbers"):
        nl.pitch_angle(p, 0.0, "a")
    with pytest.raises(ValueError, match=r"steer = \[0.0, 2.0\]: must lie in \(-pi/2, pi/2\)"):
        nl.pitch_angle(p, 0.0, [0.0, 2.0])
    with pytest.raises(ValueError, match=r"roll and steer have shapes \(2,\) and \(3,\)"):
        nl.pitch_angle(p, [0.1, 0.2], [0.1, 0.2, 0.3])
    with pytest.raises(TypeError, match=r"p = \[BenchmarkParameters\(.*: must be one bicycle"):
        nl.pitch_angle([p, p], 0.1)


# -- nonlinear: the other public functions --------------------------------------------------------


def test_simulate_checks_every_argument(p):
    t = [0.0, 0.5]
    cases = [
        (dict(v=NAN), ValueError, r"v = nan: must be finite"),
        (dict(v=2000.0), ValueError, r"v = 2000.0: speeds must lie within \+-1000"),
        (dict(v=[1.0, 2.0]), ValueError, r"v = \[1.0, 2.0\]: initial_state takes one speed"),
        (dict(v="5"), TypeError, r"v = '5': must be real numbers"),
        (dict(t=[0.0]), ValueError, r"t = \[0.0\]: times must increase strictly"),
        (dict(t=[0.0, 1.0, 0.5]), ValueError, r"times must increase strictly"),
        (dict(t=[[0.0, 1.0]]), ValueError, r"times must increase strictly \(at least two, a 1-D array\)"),
        (dict(t=[0.0, [1.0, 2.0]]), ValueError, r"t = .*must be a number or a rectangular array"),
        (dict(t="0 1"), TypeError, r"t = '0 1': must be real numbers"),
        (dict(roll=NAN), ValueError, r"roll = nan: must be finite"),
        (dict(steer=INF), ValueError, r"steer = inf: must be finite"),
        (dict(roll_rate=NAN), ValueError, r"roll_rate = nan: must be finite"),
        (dict(steer_rate="x"), TypeError, r"steer_rate = 'x'"),
        (dict(fall_angle=0.0), ValueError, r"fall_angle = 0.0: must lie in \(0, pi/2\)"),
        (dict(fall_angle=NAN), ValueError, r"fall_angle = nan: must be finite"),
        (dict(fall_angle=2.0), ValueError, r"fall_angle = 2.0: must lie in \(0, pi/2\)"),
        (dict(rtol=0.0), ValueError, r"rtol = 0.0: must lie in \[1e-13, 1\)"),
        (dict(rtol=1e-20), ValueError, r"rtol = 1e-20"),
        (dict(rtol=NAN), ValueError, r"rtol = nan: must be finite"),
        (dict(atol=0.0), ValueError, r"atol = 0.0: must be positive"),
        (dict(atol=-1.0), ValueError, r"atol = -1.0: must be positive"),
        (dict(torques=3.0), TypeError, r"torques = 3.0: must be a function"),
        (
            dict(torques=lambda t, x: "ab"),
            TypeError,
            r"torques\(t, x\) = 'ab' at t = 0 s: must return two real numbers",
        ),
        (dict(torques=lambda t, x: None), TypeError, r"torques\(t, x\) = None at t = 0 s"),
        (dict(torques=lambda t, x: [0, 0, 0]), ValueError, r"torques\(t, x\) has shape \(3,\) at t = 0 s"),
        (dict(torques=lambda t, x: [[0, 1], [2]]), TypeError, r"torques\(t, x\) = \[\[0, 1\], \[2\]\]"),
        (dict(p={"w": 1.02}), TypeError, r"p = \{'w': 1.02\}: must be one bicycle"),
        (dict(p=p.vary(mB=[80.0, 90.0])), TypeError, r"p = ParameterBatch.*must be one bicycle"),
    ]
    for change, error, message in cases:
        args = dict(p=p, v=5.0, t=t) | change
        with within(5), pytest.raises(error, match=message):
            nl.simulate(args.pop("p"), args.pop("v"), args.pop("t"), **args)


def test_simulate_passes_the_torques_a_copy_of_the_state(p):
    """A torques function that writes into its x cannot corrupt the integration."""

    def vandal(t, x):
        x[:] = NAN
        return (0.0, 0.0)

    sim = nl.simulate(p, 5.0, [0.0, 0.5], roll_rate=0.1, torques=vandal)
    ref = nl.simulate(p, 5.0, [0.0, 0.5], roll_rate=0.1)
    np.testing.assert_array_equal(sim.x, ref.x)


def test_state_functions_refuse_bad_states(p):
    x = nl.initial_state(p, 5.0)
    for f in (nl.state_derivative, nl.forward_speed, nl.energy):
        with pytest.raises(
            ValueError, match=r"x = array of shape \(11,\) .*: must be finite \(x\[3\] = nan\)"
        ):
            f(p, np.where(np.arange(11) == 3, NAN, x))
        with pytest.raises(TypeError, match=r"x = 'state': must be numbers"):
            f(p, "state")
        with pytest.raises(ValueError, match=r"x: the roll x\[..., 3\] = 1.6 must lie in \(-pi/2, pi/2\)"):
            f(p, np.where(np.arange(11) == STATE["phi"], 1.6, x))
        with pytest.raises(ValueError, match=r"x has shape \(10,\)"):
            f(p, x[:10])
        with pytest.raises(TypeError, match=r"p = \{\}: must be a BenchmarkParameters"):
            f({}, x)
    huge = x.copy()
    huge[STATE["phi_dot"]] = 1e200  # the squares of the rates overflow
    for f in (nl.state_derivative, nl.energy):
        with pytest.raises(ValueError, match=r"x.*not finite \(the numbers overflow\)"):
            f(p, huge)
    with pytest.raises(ValueError, match=r"torques = \[nan, 0.0\]: must be finite"):
        nl.state_derivative(p, x, [NAN, 0.0])
    with pytest.raises(ValueError, match=r"the batch shapes p \(2,\), x \(3,\)"):
        nl.state_derivative(p.vary(mB=[80.0, 90.0]), np.stack([x] * 3))


def test_state_functions_take_batches_of_bicycles(p):
    """A ParameterBatch gives, bicycle by bicycle, the values of the single bicycles."""
    batch = p.vary(mB=[80.0, 90.0])
    x = np.stack([nl.initial_state(p, 4.0, roll_rate=0.2), nl.initial_state(p, 6.0, steer=0.1)])
    xd = nl.state_derivative(batch, x)
    for k, mB in enumerate([80.0, 90.0]):
        np.testing.assert_allclose(xd[k], nl.state_derivative(p.replace(mB=mB), x[k]), rtol=1e-13, atol=1e-13)


def test_initial_state_checks_its_arguments(p):
    with pytest.raises(ValueError, match=r"v = inf: must be finite"):
        nl.initial_state(p, INF)
    with pytest.raises(ValueError, match=r"v = 10000.0: speeds must lie within"):
        nl.initial_state(p, 1e4)
    with pytest.raises(ValueError, match=r"roll = \[0.1, 0.2\]: must be one number"):
        nl.initial_state(p, 5.0, roll=[0.1, 0.2])


def test_linearised_matrices_refuse_what_is_not_a_bicycle():
    with pytest.raises(TypeError, match=r"p = \[\]: must be a BenchmarkParameters"):
        nl.linearised_matrices([])
    with pytest.raises(TypeError, match=r"p = 'benchmark'"):
        nl.linearised_matrices("benchmark")


# -- simulation: manoeuvres ----------------------------------------------------------------------


def test_manoeuvres_refuse_non_finite_sizes(p):
    """Was: nan trajectories, returned in silence."""
    with pytest.raises(ValueError, match=r"width = nan: must be finite"):
        bs.lane_change(p, 5.0, width=NAN)
    with pytest.raises(ValueError, match=r"impulse = inf: must be finite"):
        bs.push_recovery(p, 5.0, impulse=INF)
    with pytest.raises(ValueError, match=r"heading = nan: must be finite"):
        bs.turn(p, 5.0, heading=NAN)
    with pytest.raises(ValueError, match=r"duration = inf: must be finite"):
        bs.lane_change(p, 5.0, duration=INF)


def test_manoeuvre_time_steps_are_checked(p):
    """Was: ZeroDivisionError for dt = 0."""
    with pytest.raises(ValueError, match=r"dt = 0: must be positive"):
        bs.lane_change(p, 5.0, dt=0)
    with pytest.raises(ValueError, match=r"dt = -0.01: must be positive"):
        bs.turn(p, 5.0, dt=-0.01)
    with pytest.raises(ValueError, match=r"dt = nan: must be finite"):
        bs.push_recovery(p, 5.0, dt=NAN)
    with pytest.raises(ValueError, match=r"dt = 20.0: the time step must be smaller than t_end = 12.0"):
        bs.lane_change(p, 5.0, dt=20.0)
    with pytest.raises(
        ValueError,
        match=rf"dt = 1e-09, t_end = 12.0: 1.2e\+10 time steps, at most MAX_SAMPLES = {MAX_SAMPLES}",
    ):
        bs.lane_change(p, 5.0, dt=1e-9)  # not a memory error after minutes
    with pytest.raises(ValueError, match=r"t_end = 0.0: must be positive"):
        bs.push_recovery(p, 5.0, t_end=0.0)


def test_path_lqr_at_rest_says_why(p):
    """Was: 'Hamiltonian eigenvalues on the imaginary axis'."""
    message = r"v = 0.0: at v = 0 the heading and the lateral position cannot be steered \(the path is uncontrollable at rest\)"
    with pytest.raises(ValueError, match=message):
        bs.path_lqr(p, 0.0)
    with pytest.raises(ValueError, match=r"v = \[2.0, 0.0\]: at v = 0 the heading and"):
        bs.path_lqr(p, [2.0, 0.0])
    with pytest.raises(ValueError, match=r"v = 0.0: at v = 0 the heading cannot be steered"):
        bs.path_lqr(p, 0.0, lateral=False)
    with pytest.raises(ValueError, match=message):
        bs.lane_change(p, 0.0)  # the default controller


def test_path_lqr_names_the_speeds_without_a_controller(p):
    """Where steer torque cannot stabilise the bicycle the error names the speed, not an index."""
    v_lost = float(bikelib.controllability.uncontrollable_speeds(p, "T_delta")[0])
    with pytest.raises(ValueError, match=r"v = \[0\.02507785\d*\]: no stabilising LQR of the path model"):
        bs.path_lqr(p, [3.0, v_lost, 5.0])


def test_path_lqr_checks_its_weights(p):
    with pytest.raises(ValueError, match=r"maxima\['y'\] = nan: must be positive"):
        bs.path_lqr(p, 5.0, maxima={"y": NAN})
    with pytest.raises(ValueError, match=r"maxima\['phi'\] = -1.0: must be positive"):
        bs.path_lqr(p, 5.0, maxima={"phi": -1.0})
    with pytest.raises(TypeError, match=r"maxima\['y'\] = '0.3': must be a number"):
        bs.path_lqr(p, 5.0, maxima={"y": "0.3"})
    with pytest.raises(TypeError, match=r"maxima = \[0.3\]: must be a dict"):
        bs.path_lqr(p, 5.0, maxima=[0.3])
    with pytest.raises(ValueError, match=r"maxima has keys \[1\]"):
        bs.path_lqr(p, 5.0, maxima={1: 0.3})
    with pytest.raises(ValueError, match=r"torque_max = inf: must be finite"):
        bs.path_lqr(p, 5.0, torque_max=INF)
    with pytest.raises(ValueError, match=r"torque_max = 0.0: must be positive"):
        bs.path_lqr(p, 5.0, torque_max=0.0)
    with pytest.raises(ValueError, match=r"v = 5.0: no stabilising LQR .*\(maxima, torque_max\)"):
        bs.path_lqr(p, 5.0, maxima=dict.fromkeys(bs.PATH_STATE_NAMES, INF))  # nothing weighted
    with pytest.raises(TypeError, match=r"lateral = 'no': must be True or False"):
        bs.path_lqr(p, 5.0, lateral="no")


def test_manoeuvre_gains_are_checked(p):
    with pytest.raises(ValueError, match=r"K has shape \(4,\): the steer-torque gains are \(1, 6\)"):
        bs.lane_change(p, 5.0, K=np.zeros(4))
    with pytest.raises(ValueError, match=r"K = \[nan, nan, nan, nan, nan, nan\]: must be finite"):
        bs.push_recovery(p, 5.0, K=np.full(6, NAN))
    with pytest.raises(ValueError, match=r"v = \[4.0, 5.0\]: a manoeuvre is simulated at one speed"):
        bs.turn(p, [4.0, 5.0])
    with pytest.raises(TypeError, match=r"p = \{\}: must be a BenchmarkParameters"):
        bs.lane_change({}, 5.0)


def test_linear_simulate_checks_its_arrays():
    A, B, K = np.eye(2), np.ones((2, 1)), np.ones((1, 2))
    with pytest.raises(ValueError, match=r"A = \[\[nan, nan\], \[nan, nan\]\]: must be finite"):
        bs.simulate(np.full((2, 2), NAN), B, K, [0.0, 1.0])
    with pytest.raises(ValueError, match=r"x0 = \[nan, 0\]: must be finite"):
        bs.simulate(A, B, K, [0.0, 1.0], x0=[NAN, 0])
    with pytest.raises(ValueError, match=r"x0 has shape \(3,\)"):
        bs.simulate(A, B, K, [0.0, 1.0], x0=[0, 0, 0])
    with pytest.raises(ValueError, match=r"reference = \[\[inf, inf\], \[inf, inf\]\]: must be finite"):
        bs.simulate(A, B, K, [0.0, 1.0], reference=np.full((2, 2), INF))
    with pytest.raises(ValueError, match=r"t = \[0.0, 1.0, 3.0\]: the times must be evenly spaced"):
        bs.simulate(A, B, K, [0.0, 1.0, 3.0])
    with pytest.raises(ValueError, match=r"t = \[0.0, inf\]: must be finite"):
        bs.simulate(A, B, K, [0.0, INF])
    with pytest.raises(ValueError, match=r"A, B, K have shapes \(\), \(2, 1\), \(1, 2\)"):
        bs.simulate(1.0, B, K, [0.0, 1.0])
    with pytest.raises(TypeError, match=r"K = 'gain'"):
        bs.simulate(A, B, "gain", [0.0, 1.0])


def test_linear_simulate_refuses_an_overflowing_closed_loop():
    """An unstable loop over a long time overflows: refused with the time, never inf or nan."""
    A, B, K = np.array([[1.0]]), np.array([[1.0]]), np.array([[0.0]])
    t = np.linspace(0.0, 1000.0, 1001)
    with (
        within(5),
        pytest.raises(ValueError, match=r"K, t: the states of the closed loop overflow by t = 7\d\d s"),
    ):
        bs.simulate(A, B, K, t, x0=[1.0])
    x, _ = bs.simulate(A, B, K, t[:101], x0=[1.0])  # e^100: large, finite and right
    assert x[-1, 0] == pytest.approx(np.exp(100.0), rel=1e-9)


def test_smooth_step_checks_its_arguments():
    with pytest.raises(TypeError, match=r"t_start = 'a'"):
        bs.smooth_step([0.0], "a", 1.0)
    with pytest.raises(ValueError, match=r"t = \[nan\]: must be finite"):
        bs.smooth_step([NAN], 0.0, 1.0)
    with pytest.raises(ValueError, match=r"duration = -1.0: must be positive"):
        bs.smooth_step([0.0], 0.0, -1.0)


def test_path_matrices_check_their_arguments(p):
    with pytest.raises(TypeError, match=r"lateral = None: must be True or False"):
        bs.path_matrices(p, 5.0, lateral=None)
    with pytest.raises(ValueError, match=r"v = nan: must be finite"):
        bs.path_matrices(p, NAN)


# -- the shared validators -----------------------------------------------------------------------


def test_validators_name_the_argument():
    with pytest.raises(
        ValueError, match=r"v = \[\[1.0, 2.0\], \[3.0\]\]: must be a number or a rectangular array"
    ):
        as_real_array([[1.0, 2.0], [3.0]], "v")
    with pytest.raises(ValueError, match=r"dt = \[1.0\]: must be one number"):
        as_real_scalar([1.0], "dt")
    with pytest.raises(ValueError, match=r"t = \[1.0, 2.0\]: the times must start at 0"):
        as_times([1.0, 2.0], from_zero=True)
    with pytest.raises(ValueError, match=rf"t has {MAX_SAMPLES + 1} times: at most MAX_SAMPLES"):
        as_times(np.arange(MAX_SAMPLES + 1.0))


def test_simulate_stops_at_the_kinematic_singularity():
    """Found by the property suite: the steer swung past 90 degrees, across the singularity of the
    rolling constraints, and the energy jumped by 0.09 J (1e-5 of it) in one step, silently."""
    p = bikelib.benchmark().replace(w=0.6375, g=19.62, zB=-1.8, mB=170.0, xH=0.45)
    t = np.linspace(0.0, 0.1875, 5)
    with within(10):
        sim = nl.simulate(p, -2.0, t, steer=0.25)  # the steer reaches the singularity at 0.1874 s
    assert sim.fell and sim.fall == "steer" and sim.t.tolist() == t[:4].tolist()
    assert abs(sim.steer[-1]) < np.pi / 2 < 1.6  # the last output before it
    e = nl.energy(p, sim.x)  # up to the singularity: energy conserved
    assert np.ptp(e) < 1e-10 * e[0]


def test_pitch_angle_falls_back_to_a_bracket_when_newton_fails(p, monkeypatch):
    """Found by the property suite: the bracketing fallback (brentq) was called with an rtol it refuses."""
    import scipy.optimize

    roll, steer = np.array([0.0, 0.3, -0.5]), np.array([0.2, -0.6, 0.4])
    newton_roots = nl.pitch_angle(p, roll, steer)

    def failing_newton(f, x0, **kwargs):  # as scipy's newton does when it does not converge
        x0 = np.asarray(x0, dtype=float)
        return x0 + 0.3, np.zeros(x0.shape, bool), np.zeros(x0.shape, bool)

    monkeypatch.setattr(scipy.optimize, "newton", failing_newton)
    np.testing.assert_allclose(nl.pitch_angle(p, roll, steer), newton_roots, rtol=0, atol=1e-13)
    # a (strange but physical) bicycle where Newton's method from zero pitch really fails
    monkeypatch.undo()
    odd = bikelib.BenchmarkParameters.from_dict(
        {
            "w": 0.003316,
            "c": 0.03954,
            "lam": -0.1305,
            "g": 14.42,
            "rR": 39.53,
            "mR": 0.02387,
            "IRxx": 0.2378,
            "IRyy": 0.4732,
            "xB": 12.48,
            "zB": -398.2,
            "mB": 171.0,
            "IBxx": 0.0136,
            "IByy": 0.01626,
            "IBzz": 0.004139,
            "IBxz": 0.003548,
            "xH": 1.828,
            "zH": -0.007724,
            "mH": 0.8304,
            "IHxx": 0.006444,
            "IHyy": 0.006562,
            "IHzz": 0.0007743,
            "IHxz": -0.0008268,
            "rF": 0.02094,
            "mF": 1.124,
            "IFxx": 0.0001409,
            "IFyy": 0.0002809,
        }
    )
    theta = float(nl.pitch_angle(odd, -0.01746, 0.108))
    gap = nl.numeric_model().holonomic(
        [0, 0, 0, -0.01746, theta, 0, 0.108, 0], [0] * 6, [0, 0], list(odd.to_dict().values())
    )[0]
    assert abs(gap) < 1e-12 and abs(theta) < 0.01


def test_simulate_refuses_runaway_rates(p):
    """Found by the property suite: finite but absurd torques (5.8e79 N m) ran for minutes at
    ever smaller steps (the rejected ones were not counted by the step guard)."""
    with (
        within(10),
        pytest.raises(
            ValueError,
            match=r"the rate delta_dot = .* rad/s exceeds 2 MAX_SPEED / min\(rR, rF\) = 6666.67 rad/s",
        ),
    ):
        nl.simulate(p, -622.5, [0.0, 0.04], roll=0.15, torques=lambda t, x: (3.1e16, 5.8e79))
    with within(10), pytest.raises(ValueError, match=r"roll_rate = 1e\+04|the rate phi_dot = "):
        nl.simulate(p, 5.0, [0.0, 0.1], roll_rate=1e4)  # the initial rates are checked too


# -- the linear model and its analyses (issue 14) -------------------------------------------------


def test_vary_names_a_ragged_parameter():
    with pytest.raises(ValueError, match=r"lam = \[0.3, \[1.0\]\]: must be a number or a rectangular array"):
        bikelib.benchmark().vary(lam=[0.3, [1.0]])


@pytest.mark.parametrize("w", [[1.02, True], np.array([True, False])])
def test_vary_refuses_bools_like_a_single_bicycle(w):
    """A bool in a batch's list was taken as 1.0, where a single bicycle refuses it."""
    with pytest.raises(TypeError, match=r"w = .*: must be real numbers, not bool"):
        bikelib.benchmark().vary(w=w)
    with pytest.raises(TypeError, match=r"w = True: must be a real number, not bool"):
        bikelib.benchmark().replace(w=True)


#: Physical by every rule of check_physical, but absurd: the numbers of the model overflow.
HEAVY = bikelib.benchmark().replace(mB=1e300)
WIDE = bikelib.benchmark().replace(w=1e200)
DENSE = bikelib.benchmark().replace(IBxx=1e200, IByy=1e200, IBzz=1e200)
DENSE_BATCH = {"IBxx": [9.2, 1e200], "IByy": [11.0, 1e200], "IBzz": [2.8, 1e200]}


@pytest.mark.parametrize(
    "call, message",
    [
        (  # finite matrices, but det M = 8.1e299 * 5.0e296 - (2.0e298)^2 is all round-off
            lambda: bikelib.canonical_matrices(HEAVY),
            r"^p: the model's mass matrix M is singular to working precision .* mB = 1e\+300 \(SI units\)",
        ),
        (  # the eigenvalues were +-9.3e8 1/s, silently
            lambda: bikelib.eigenvalues(bikelib.benchmark().replace(mB=1e20), 5.0),
            r"^p: the model's mass matrix M is singular to working precision .* mB = 1e\+20",
        ),
        (  # a python float's power raised OverflowError
            lambda: bikelib.canonical_matrices(WIDE),
            r"^p: the model's matrices overflow the floating-point range .* w = 1e\+200",
        ),
        (  # the coefficients were inf and nan
            lambda: bikelib.characteristic_polynomial(DENSE),
            r"^p: the model's characteristic polynomial overflows .* IBxx = 1e\+200",
        ),
        (  # said 'never stable' (no interval)
            lambda: bikelib.stable_speed_intervals(DENSE),
            r"^p: the model's characteristic polynomial overflows",
        ),
        (  # raised LinAlgError
            lambda: modes.characteristic_speeds(DENSE),
            r"^p: the model's characteristic polynomial overflows",
        ),
        (
            lambda: stable_speeds.stable_range_batch(bikelib.benchmark().vary(**DENSE_BATCH)),
            r"^pb\[1\]: the model's characteristic polynomial overflows .* IBxx = 1e\+200",
        ),
        (
            lambda: stable_speeds.stable_range_sweep(bikelib.benchmark(), "mB", [85.0, 1e300]),
            r"^values\[1\]: the model's mass matrix M is singular .* mB = 1e\+300",
        ),
    ],
)
def test_overflowing_bicycles_are_refused_by_name(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_a_heavy_bicycle_is_computed_right():
    """All masses and inertias 2^200 times the benchmark's: the Routh-Hurwitz determinant, a cube of
    the coefficients, overflowed (the bicycle was 'never stable', characteristic_speeds raised
    LinAlgError); the coefficients are now scaled exactly by a power of two first."""
    p = bikelib.benchmark()
    heavy = p.replace(**{k: v * 2.0**200 for k, v in p.to_dict().items() if k[0] in "mI"})
    np.testing.assert_allclose(bikelib.stable_speed_range(heavy), bikelib.stable_speed_range(p), rtol=1e-12)
    np.testing.assert_allclose(modes.characteristic_speeds(heavy), modes.characteristic_speeds(p), rtol=1e-10)
    with pytest.raises(ValueError, match=r"^p: the Routh-Hurwitz polynomials .* overflow"):
        stable_speeds.hurwitz_polynomials(heavy)  # its own numbers are not representable


def test_characteristic_speeds_stay_within_max_speed():
    """The real pair of this bicycle meets only at 2589 m/s: the candidate was probed beyond MAX_SPEED
    and a valid bicycle refused with 'v = [2589.26...]: speeds must lie within', a speed never given."""
    cs = modes.characteristic_speeds(bikelib.benchmark().replace(w=10.2, zH=-0.07, mH=400.0))
    assert math.isnan(cs.v_d) and math.isnan(cs.s_d)
    assert modes.characteristic_speeds(bikelib.benchmark()).v_d == pytest.approx(0.684283, abs=1e-6)


def test_omega_weave_is_nan_where_a_real_root_starts_the_stable_range():
    """The stable range of this bicycle begins where a real root crosses zero (a0 = 0), not at a Hopf
    bifurcation: omega_weave = sqrt(a1/a3) was returned all the same, though no +-i omega is a root."""
    p = bikelib.benchmark().replace(xB=9.486832980505138)
    cs = modes.characteristic_speeds(p)
    assert math.isnan(cs.omega_weave) and cs.v_weave == pytest.approx(20.80334327, rel=1e-8)
    assert np.min(np.abs(bikelib.eigenvalues(p, cs.v_weave))) < 1e-12  # the real root at zero
    assert modes.characteristic_speeds(bikelib.benchmark()).omega_weave == pytest.approx(3.435034, abs=1e-6)


@pytest.mark.parametrize(
    "v, x0, t, error, message",
    [
        ("5", [0, 0, 1, 0], [0, 1], TypeError, r"v = '5': must be real numbers, not str"),
        (None, [0, 0, 1, 0], [0, 1], TypeError, r"v = None: must be real numbers"),
        (2e3, [0, 0, 1, 0], [0, 1], ValueError, r"v = 2000.0: speeds must lie within"),
        ([4.0, 5.0], [0, 0, 1, 0], [0, 1], ValueError, r"v = \[4.0, 5.0\]: free_response takes one speed"),
        (5.0, "abcd", [0, 1], TypeError, r"x0 = 'abcd': must be real numbers, not str"),
        (5.0, 1j, [0, 1], TypeError, r"x0 = 1j: must be real numbers, not complex"),
        (5.0, [0, 0, 1, 0], "ab", TypeError, r"t = 'ab': must be real numbers, not str"),
        (5.0, [0, 0, 1, 0], [[1.0], [1.0, 2.0]], ValueError, r"t = \[\[1.0\], \[1.0, 2.0\]\]: must be a num"),
        (5.0, [0, 0, 1, 0], [0, np.nan], ValueError, r"t = \[0, nan\]: must be finite"),
    ],
)
def test_free_response_names_bad_arguments(v, x0, t, error, message):
    with pytest.raises(error, match=message):
        modes.free_response(bikelib.benchmark(), v, x0, t)


def test_free_response_refuses_an_overflow():
    """e^(A t) overflowed and inf * 0 gave nan states, silently."""
    p = bikelib.benchmark().replace(mB=8500.0, zH=-70.0)  # an eigenvalue of +705 /s at 262 m/s
    with pytest.raises(
        ValueError, match=r"t = \[1.0\]: the free response overflows the floating-point range at t = 1 s"
    ):
        modes.free_response(p, 262.0, [0.0, 0.0, 0.0, 0.0], [1.0])
    with pytest.raises(
        ValueError, match=r"t = \[0.0, 1e\+40\]: the free response overflows .* at t = 1e\+40 s"
    ):
        modes.free_response(bikelib.benchmark(), 5.0, [0.0, 0.0, 0.5, 0.0], [0.0, 1e40])


@pytest.mark.parametrize("inputs", [None, True, 1.0])
def test_inputs_that_are_not_names_are_refused_by_name(inputs):
    with pytest.raises(TypeError, match=rf"inputs = {inputs!r}: must be a name or a list of names"):
        controllability.uncontrollable_speeds(bikelib.benchmark(), inputs)
    with pytest.raises(TypeError, match=rf"sensors = {inputs!r}: must be a name or a list of names"):
        controllability.unobservable_speeds(bikelib.benchmark(), inputs)


@pytest.mark.parametrize(
    "Q, error, message",
    [
        ("weights", TypeError, r"Q = 'weights': must be real numbers, not str"),
        ({"key": 1.0}, TypeError, r"Q = \{'key': 1.0\}: must be real numbers, not dict"),
        (
            [[1.0, 2.0], [3.0]],
            ValueError,
            r"Q = \[\[1.0, 2.0\], \[3.0\]\]: must be a number or a rectangular",
        ),
    ],
)
def test_lqr_names_weights_that_are_not_numbers(Q, error, message):
    A, B = bikelib.state_matrices(bikelib.benchmark(), 5.0)
    with pytest.raises(error, match=message):
        design.lqr(A, B[:, 1:], Q, 1.0)
    with pytest.raises(error, match=message.replace("Q", "R")):
        design.lqr(A, B[:, 1:], np.eye(4), Q)
    with pytest.raises(TypeError, match=r"A = 'A': must be real numbers"):
        design.lqr("A", B[:, 1:], np.eye(4), 1.0)


@pytest.mark.parametrize(
    "values, error, message",
    [
        (1j, TypeError, r"values = 1j: must be real numbers, not complex"),
        ({"mB": 1.0}, TypeError, r"values = \{'mB': 1.0\}: must be real numbers, not dict"),
        ([[1.0], [1.0, 2.0]], ValueError, r"values = \[\[1.0\], \[1.0, 2.0\]\]: must be a number or a rect"),
        ([85.0, True], TypeError, r"values = \[85.0, True\]: must be real numbers, not bool"),
    ],
)
def test_stable_range_sweep_names_values_that_are_not_numbers(values, error, message):
    with pytest.raises(error, match=message):
        stable_speeds.stable_range_sweep(bikelib.benchmark(), "mB", values)
    with pytest.raises(error, match=message):
        stable_speeds.stability_map(bikelib.benchmark(), [1.0, 5.0], "mB", values)


@pytest.mark.parametrize(
    "call",
    [
        lambda speeds: bikelib.eigenvalues(bikelib.benchmark(), speeds),
        lambda speeds: modes.track_modes(bikelib.benchmark(), speeds),
        lambda speeds: modes.mode_shapes(bikelib.benchmark(), speeds),
        lambda speeds: design.lqr_schedule(bikelib.benchmark(), speeds, np.eye(4), 1.0),
        lambda speeds: design.closed_loop_eigenvalues(bikelib.benchmark(), speeds, np.zeros((1, 4))),
        lambda speeds: stable_speeds.stability_map(bikelib.benchmark(), speeds, "mB", [85.0]),
    ],
)
def test_speeds_are_named_speeds(call):
    """The messages said 'v' for an argument called 'speeds'."""
    with pytest.raises(ValueError, match=r"^speeds has shape \(1, 2\): must be a scalar or a 1-D array"):
        call([[1.0, 2.0]])
    with pytest.raises(ValueError, match=r"^speeds = \[1.0, nan\]: must be finite"):
        call([1.0, math.nan])


# -- issue 23: every message bounded, no raw error --------------------------------------------


def _nested(depth: int, width: int = 9) -> list:
    """A list nested ``depth`` levels, ``width`` items each: shared, as a YAML alias bomb builds it
    (width**depth leaves, but only ``depth`` distinct lists)."""
    value: list = [1] * width
    for _ in range(depth):
        value = [value] * width
    return value


@pytest.mark.parametrize(
    "value",
    [_nested(9), list(range(10**6)), "x" * 10**7, 10**400, 10**100_000, {str(k): k for k in range(10**5)}],
    ids=["alias bomb", "long list", "long text", "huge int", "int beyond str", "big dict"],
)
def test_a_refused_value_is_shown_short_whatever_its_size(value):
    from bikelib.validation import short_repr

    with within(1):
        text = short_repr(value)
    assert len(text) <= 80, text


def test_a_yaml_alias_bomb_is_refused_at_once(tmp_path):
    """A BicycleParameters file whose ``w`` is an alias bomb (9**9 leaves) is refused by name in
    well under a second; the message once printed the whole value and hung."""
    import yaml

    from bikelib import io

    good = tmp_path / "good.yml"
    io.to_bicycleparameters_yaml(bikelib.benchmark(), good, 5.0)
    data = yaml.safe_load(good.read_text())
    anchors = ["&x0 [1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    anchors += [f"&x{k} [" + ", ".join([f"*x{k - 1}"] * 9) + "]" for k in range(1, 9)]
    lines = ["description: [" + ", ".join(anchors) + "]", f"parameterization: {data['parameterization']}"]
    lines += ["values:"] + [f"  {k}: " + ("*x8" if k == "w" else repr(v)) for k, v in data["values"].items()]
    bomb = tmp_path / "bomb.yml"
    bomb.write_text("\n".join(lines) + "\n")
    with within(2), pytest.raises(bikelib.errors.ArgumentTypeError, match=r"bomb\.yml: w = \[\[\[") as caught:
        io.from_bicycleparameters(bomb)
    assert len(str(caught.value)) < 200


M_B, C1_B, K0_B, K2_B = bikelib.canonical_matrices(bikelib.benchmark())


@pytest.mark.parametrize(
    ("call", "error", "message"),
    [
        (lambda p: p.replace(mB=10**400), "NotPhysicalError", r"mB = <an integer of about 401 digits>: must be finite"),
        (lambda p: bikelib.model.first_order_form(np.zeros((2, 2)), np.eye(2), np.eye(2)), "ArgumentError", r"M = .*must be invertible"),
        (lambda p: bikelib.model.sorted_eigenvalues(np.full((4, 4), np.nan)), "ArgumentError", r"A = .*must be finite"),
        (lambda p: bikelib.model.sorted_eigenvalues(np.ones((4, 3))), "ArgumentError", r"A has shape \(4, 3\): must be square"),
        (lambda p: stable_speeds.hopf_speeds([1, 2]), "ArgumentError", r"a has shape \(2,\): the coefficients"),
        (lambda p: stable_speeds.normalised_polynomial(np.zeros(5)), "ArgumentError", r"a has shape \(5,\)"),
        (lambda p: controllability.output_matrix("delta", n_states=0), "ArgumentError", r"n_states = 0: must be an integer of at least 4"),
        (lambda p: design.closed_loop_eigenvalues(p, 5.0, np.zeros((3, 3))), "ArgumentError", r"K has shape \(3, 3\): the gains of 1 input\(s\) are \(1, 4\) at one speed"),
        (lambda p: design.closed_loop_eigenvalues(p, [4.0, 5.0], np.zeros((3, 1, 4))), "ArgumentError", r"or \(2, 1, 4\) per speed"),
        (lambda p: stable_speeds.stable_intervals_of_matrices(M_B, C1_B, K0_B, K2_B, g=-9.81), "ArgumentError", r"g = -9.81: must be positive"),
        (lambda p: bs.turn(p, 5.0, heading=10.0), "ArgumentError", r"heading = 10.0: must lie in \(-pi/2, pi/2\)"),
        (lambda p: bikelib.stable_speed_range(p.vary(mB=[50.0, 85.0])), "ArgumentTypeError", r"takes one bicycle; for a batch .*stable_range_batch"),
    ],
    ids=[
        "mB=10**400", "singular M", "nan A", "non-square A", "hopf_speeds([1, 2])", "normalised_polynomial(zeros(5))",
        "output_matrix n_states=0", "K of another shape", "K schedule of another length", "g < 0",
        "turn of 10 rad", "stable_speed_range of a batch",
    ],
)  # fmt: skip
def test_bad_input_gets_the_librarys_error_naming_it(p, call, error, message):
    """Each of these raised a raw OverflowError, LinAlgError, IndexError, AxisError or numpy's
    "truth value is ambiguous", or (g, the heading) answered in silence."""
    with within(2), pytest.raises(getattr(bikelib.errors, error), match=message):
        call(p)


def test_a_long_free_response_finishes_or_is_refused_at_once(p):
    """A million even times take a fraction of a second and agree with the exponential at each
    time; more than MAX_SAMPLES are refused by name (ten million ran for minutes)."""
    from scipy.linalg import expm

    t, x0 = np.linspace(0.0, 5.0, 10**6), np.array([0.01, 0.0, 0.1, 0.0])
    with within(10):
        x = modes.free_response(p, 3.0, x0, t)
    A, _ = bikelib.state_matrices(p, 3.0)
    some = np.r_[0:3, 1023:1027, 500_000, 10**6 - 1]
    exact = expm(A * t[some][:, None, None]) @ x0
    assert np.abs(x[some] - exact).max() <= 1e-9 * np.abs(exact).max()
    uneven = np.sort(np.random.default_rng(1).uniform(0.0, 5.0, 2000))
    np.testing.assert_allclose(
        modes.free_response(p, 3.0, x0, uneven), expm(A * uneven[:, None, None]) @ x0, rtol=1e-12, atol=1e-15
    )
    with (
        within(2),
        pytest.raises(bikelib.errors.ArgumentError, match=r"t has 10000000 times: at most MAX_SAMPLES"),
    ):
        modes.free_response(p, 3.0, x0, np.linspace(0.0, 5.0, 10**7))
