"""bikelib.simulation: the path model reduces to the balance model; simulations are right."""

import numpy as np
import pytest

import bikelib
from bikelib import design
from bikelib import simulation as bs
from bikelib.simulation import PATH_STATE

PHI, DELTA, PHI_DOT, DELTA_DOT, PSI, Y = (PATH_STATE[n] for n in bs.PATH_STATE_NAMES)
N = len(bikelib.STATE_NAMES)  # the balance states come first


@pytest.fixture(scope="module")
def p():
    return bikelib.benchmark()


def test_path_model_reduces_to_the_balance_model(p):
    v = np.array([0.0, 2.5, 5.0, 9.0])
    A, B = bs.path_matrices(p, v)
    A4, B4 = bikelib.state_matrices(p, v)
    np.testing.assert_array_equal(A[:, :N, :N], A4)
    np.testing.assert_array_equal(B[:, :N], B4)
    assert np.all(A[:, :N, N:] == 0) and np.all(B[:, N:] == 0)
    # heading: psi' = (v delta + c delta') cos(lam) / w ; position: y' = v psi
    np.testing.assert_allclose(A[:, PSI, DELTA], v * np.cos(p.lam) / p.w)
    np.testing.assert_allclose(A[:, PSI, DELTA_DOT], p.c * np.cos(p.lam) / p.w)
    np.testing.assert_array_equal(A[:, Y, PSI], v)
    A5, _ = bs.path_matrices(p, v, lateral=False)
    np.testing.assert_array_equal(A5, A[:, :Y, :Y])  # all but the lateral position


def test_state_names_index_the_states():
    assert bs.PATH_STATE_NAMES == bikelib.STATE_NAMES + ("psi", "y")
    assert list(PATH_STATE) == list(bs.PATH_STATE_NAMES)
    assert [PATH_STATE[n] for n in bs.PATH_STATE_NAMES] == list(range(6))


def test_steady_turn_kinematics(p):
    """Holding a constant steer angle, the heading rate is v delta cos(lam) / w."""
    A, _ = bs.path_matrices(p, 4.0)
    x = np.zeros(6)
    x[DELTA] = 0.02
    assert (A @ x)[PSI] == pytest.approx(4.0 * 0.02 * np.cos(p.lam) / p.w, rel=1e-14)


def test_simulate_matches_matrix_exponential():
    A = np.array([[0.0, 1.0], [-2.0, -0.5]])
    B = np.array([[0.0], [1.0]])
    K = np.array([[1.0, 0.3]])
    t = np.linspace(0.0, 5.0, 201)
    x, u = bs.simulate(A, B, K, t, x0=[1.0, 0.0])
    from scipy.linalg import expm

    exact = np.array([expm((A - B @ K) * s) @ [1.0, 0.0] for s in t])
    np.testing.assert_allclose(x, exact, atol=1e-8)
    np.testing.assert_allclose(u[:, 0], -(x @ K.T)[:, 0])


def test_lane_change_reaches_the_new_lane_and_countersteers(p):
    v = 5.0
    A, B = bs.path_matrices(p, v)
    Q = np.diag([1 / np.radians(10) ** 2, 1 / np.radians(10) ** 2, 0, 0, 1 / np.radians(10) ** 2, 1.0])
    K = design.lqr_gains(A, B[:, 1:], Q, np.array([[0.01]]))
    t = np.linspace(0, 14, 1401)
    r = np.zeros((t.size, 6))
    r[:, Y] = 3.0 * bs.smooth_step(t, 1.0, 3.0)
    x, u = bs.simulate(A, B[:, 1:], K, t, reference=r)
    assert x[-1, Y] == pytest.approx(3.0, abs=0.01)
    assert np.all(np.abs(x[-1, :Y]) < 1e-3)
    # moving to the right (+y) the bicycle first steers left (delta < 0)
    first = np.argmax(np.abs(x[:, DELTA]) > 1e-4)
    assert x[first, DELTA] < 0 and x[:, DELTA].max() > 0
    assert 0 < np.abs(u).max() < 10.0


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="duration = 0.0"):
        bs.smooth_step([0.0], 0.0, 0.0)
    with pytest.raises(ValueError, match="reference has shape"):
        bs.simulate(np.eye(2), np.ones((2, 1)), np.ones((1, 2)), [0.0, 1.0], reference=np.zeros((3, 2)))
    with pytest.raises(ValueError, match=r"t = \[1.0, 0.0\]: times must increase strictly"):
        bs.simulate(np.eye(2), np.ones((2, 1)), np.ones((1, 2)), [1.0, 0.0])


def test_path_lqr_integrator_gain_and_stability(p):
    """The gain on the final integrator state is sqrt(q/r) = TORQUE_MAX / its maximum."""
    v = np.linspace(0.5, 10.0, 40)
    K6 = bs.path_lqr(p, v)
    np.testing.assert_allclose(-K6[:, 0, Y], bs.TORQUE_MAX / bs.MAXIMA["y"], rtol=1e-9)
    K5 = bs.path_lqr(p, v, lateral=False)
    np.testing.assert_allclose(-K5[:, 0, PSI], bs.TORQUE_MAX / bs.MAXIMA["psi"], rtol=1e-9)
    A, B = bs.path_matrices(p, v)
    assert np.all(np.linalg.eigvals(A - B[:, :, 1:] @ K6).real < 0)
    with pytest.raises(ValueError, match="maxima has keys \\['yaw'\\]"):
        bs.path_lqr(p, 5.0, maxima={"yaw": 0.1})


def test_manoeuvre_helpers(p):
    # push recovery is linear in the impulse and returns to the path
    _, x1, u1 = bs.push_recovery(p, 4.0, impulse=1.0)
    _, x5, u5 = bs.push_recovery(p, 4.0, impulse=5.0)
    np.testing.assert_allclose(x5, 5 * x1, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(u5, 5 * u1, rtol=1e-9, atol=1e-12)
    assert x1[0, PHI_DOT] > 0 and np.all(np.abs(x1[-1]) < 1e-3)  # rolls right, recovers
    # the initial roll and steer rates are M^-1 (J, 0)
    M = bikelib.canonical_matrices(p)[0]
    np.testing.assert_allclose(x1[0, [PHI_DOT, DELTA_DOT]], np.linalg.solve(M, [1.0, 0.0]), rtol=1e-12)
    # a turn reaches its heading, countersteering first
    t, x, u, psi_ref = bs.turn(p, 5.0, heading=np.radians(20.0))
    assert abs(x[-1, PSI] - np.radians(20.0)) < 1e-3 and x[:, DELTA].min() < 0
    with pytest.raises(ValueError, match="one speed"):
        bs.lane_change(p, [4.0, 5.0])


def test_a_manoeuvre_that_ends_after_the_simulation_is_refused(p):
    """lane_change and turn share one body (_manoeuvre): its reference starts at 1 s, so t_end must
    leave duration seconds after that; the push has no such limit."""
    for manoeuvre in (bs.lane_change, bs.turn):
        with pytest.raises(
            bikelib.errors.ArgumentError, match=r"^t_end = 12: the manoeuvre ends at 1 \+ duration = 21 s"
        ):
            manoeuvre(p, 5.0, duration=20.0, t_end=12)
        t, *_ = manoeuvre(p, 5.0, duration=10.0, t_end=11.0)  # ends with the simulation: accepted
        assert t[-1] == pytest.approx(11.0)
    t, x, u = bs.push_recovery(p, 5.0, t_end=0.5)
    assert t[-1] == pytest.approx(0.5)


def counted_checks(monkeypatch) -> list[str]:
    """Record each check of a bicycle (``"bicycle"``) and each state-space build (``"model"``)."""
    import sys

    calls: list[str] = []
    check, build = bikelib.parameters.check_bicycle, bikelib.model.state_matrices

    def counted_check(*args, **kwargs):
        calls.append("bicycle")
        return check(*args, **kwargs)

    def counted_build(*args, **kwargs):
        calls.append("model")
        return build(*args, **kwargs)

    for name, module in list(sys.modules.items()):
        if name.startswith("bikelib") and getattr(module, "check_bicycle", None) is check:
            monkeypatch.setattr(module, "check_bicycle", counted_check)
        if name.startswith("bikelib") and getattr(module, "state_matrices", None) is build:
            monkeypatch.setattr(module, "state_matrices", counted_build)
    return calls


@pytest.mark.parametrize("manoeuvre", [bs.lane_change, bs.turn, bs.push_recovery], ids=lambda f: f.__name__)
def test_a_manoeuvre_checks_the_bicycle_once(p, monkeypatch, manoeuvre):
    """Validation once per public boundary: a manoeuvre with the default controller builds the
    path model once and checks the bicycle once (through path_lqr it used to do both twice)."""
    calls = counted_checks(monkeypatch)
    manoeuvre(p, 5.0)
    assert calls == ["model", "bicycle"]
    # positive control: the counter sees every check, e.g. the model and the gains built apart
    calls.clear()
    bs.path_matrices(p, 5.0)
    bs.path_lqr(p, 5.0)
    assert calls == ["model", "bicycle"] * 2
