"""bikelib.manoeuvres: the path model reduces to the balance model; simulations are right."""

import numpy as np
import pytest

import bikelib
from bikelib import control as bc
from bikelib import manoeuvres as bm


@pytest.fixture(scope="module")
def p():
    return bikelib.benchmark()


def test_path_model_reduces_to_the_balance_model(p):
    v = np.array([0.0, 2.5, 5.0, 9.0])
    A, B = bm.path_matrices(p, v)
    A4, B4 = bikelib.state_matrices(p, v)
    np.testing.assert_array_equal(A[:, :4, :4], A4)
    np.testing.assert_array_equal(B[:, :4], B4)
    assert np.all(A[:, :4, 4:] == 0) and np.all(B[:, 4:] == 0)
    # heading: psi' = (v delta + c delta') cos(lam) / w ; position: y' = v psi
    np.testing.assert_allclose(A[:, 4, 1], v * np.cos(p.lam) / p.w)
    np.testing.assert_allclose(A[:, 4, 3], p.c * np.cos(p.lam) / p.w)
    np.testing.assert_array_equal(A[:, 5, 4], v)
    A5, _ = bm.path_matrices(p, v, lateral=False)
    np.testing.assert_array_equal(A5, A[:, :5, :5])


def test_steady_turn_kinematics(p):
    """Holding a constant steer angle, the heading rate is v delta cos(lam) / w."""
    A, _ = bm.path_matrices(p, 4.0)
    x = np.array([0.0, 0.02, 0.0, 0.0, 0.0, 0.0])
    assert (A @ x)[4] == pytest.approx(4.0 * 0.02 * np.cos(p.lam) / p.w, rel=1e-14)


def test_simulate_matches_matrix_exponential():
    A = np.array([[0.0, 1.0], [-2.0, -0.5]])
    B = np.array([[0.0], [1.0]])
    K = np.array([[1.0, 0.3]])
    t = np.linspace(0.0, 5.0, 201)
    x, u = bm.simulate(A, B, K, t, x0=[1.0, 0.0])
    from scipy.linalg import expm
    exact = np.array([expm((A - B @ K) * s) @ [1.0, 0.0] for s in t])
    np.testing.assert_allclose(x, exact, atol=1e-8)
    np.testing.assert_allclose(u[:, 0], -(x @ K.T)[:, 0])


def test_lane_change_reaches_the_new_lane_and_countersteers(p):
    v = 5.0
    A, B = bm.path_matrices(p, v)
    Q = np.diag([1 / np.radians(10) ** 2, 1 / np.radians(10) ** 2, 0, 0, 1 / np.radians(10) ** 2, 1.0])
    K = bc.lqr_gains(A, B[:, 1:], Q, np.array([[0.01]]))
    t = np.linspace(0, 14, 1401)
    r = np.zeros((t.size, 6))
    r[:, 5] = 3.0 * bm.smooth_step(t, 1.0, 3.0)
    x, u = bm.simulate(A, B[:, 1:], K, t, reference=r)
    assert x[-1, 5] == pytest.approx(3.0, abs=0.01)
    assert np.all(np.abs(x[-1, :5]) < 1e-3)
    # moving to the right (+y) the bicycle first steers left (delta < 0)
    first = np.argmax(np.abs(x[:, 1]) > 1e-4)
    assert x[first, 1] < 0 and x[:, 1].max() > 0
    assert 0 < np.abs(u).max() < 10.0


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="duration = 0.0"):
        bm.smooth_step([0.0], 0.0, 0.0)
    with pytest.raises(ValueError, match="reference has shape"):
        bm.simulate(np.eye(2), np.ones((2, 1)), np.ones((1, 2)), [0.0, 1.0], reference=np.zeros((3, 2)))
    with pytest.raises(ValueError, match="need at least two increasing times"):
        bm.simulate(np.eye(2), np.ones((2, 1)), np.ones((1, 2)), [1.0, 0.0])


def test_path_lqr_integrator_gain_and_stability(p):
    """The gain on the final integrator state is sqrt(q/r) = TORQUE_MAX / its maximum."""
    v = np.linspace(0.5, 10.0, 40)
    K6 = bm.path_lqr(p, v)
    np.testing.assert_allclose(-K6[:, 0, 5], bm.TORQUE_MAX / bm.MAXIMA["y"], rtol=1e-9)
    K5 = bm.path_lqr(p, v, lateral=False)
    np.testing.assert_allclose(-K5[:, 0, 4], bm.TORQUE_MAX / bm.MAXIMA["psi"], rtol=1e-9)
    A, B = bm.path_matrices(p, v)
    assert np.all(np.linalg.eigvals(A - B[:, :, 1:] @ K6).real < 0)
    with pytest.raises(ValueError, match="maxima has keys \\['yaw'\\]"):
        bm.path_lqr(p, 5.0, maxima={"yaw": 0.1})


def test_manoeuvre_helpers(p):
    # push recovery is linear in the impulse and returns to the path
    _, x1, u1 = bm.push_recovery(p, 4.0, impulse=1.0)
    _, x5, u5 = bm.push_recovery(p, 4.0, impulse=5.0)
    np.testing.assert_allclose(x5, 5 * x1, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(u5, 5 * u1, rtol=1e-9, atol=1e-12)
    assert x1[0, 2] > 0 and np.all(np.abs(x1[-1]) < 1e-3)   # rolls right, recovers
    # the initial roll rate is M^-1 (J, 0)
    M = bikelib.canonical_matrices(p)[0]
    np.testing.assert_allclose(x1[0, 2:4], np.linalg.solve(M, [1.0, 0.0]), rtol=1e-12)
    # a turn reaches its heading, countersteering first
    t, x, u, psi_ref = bm.turn(p, 5.0, heading=np.radians(20.0))
    assert abs(x[-1, 4] - np.radians(20.0)) < 1e-3 and x[:, 1].min() < 0
    with pytest.raises(ValueError, match="one speed"):
        bm.lane_change(p, [4.0, 5.0])
