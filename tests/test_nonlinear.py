"""The nonlinear Whipple bicycle (bikelib.nonlinear) against the linear benchmark."""

import pickle

import numpy as np
import pytest

import bikelib
from bikelib import nonlinear as nl
from bikelib.modes import free_response
from bikelib.nonlinear import STATE

from .reference import C1_PUB, K0_PUB, K2_PUB, M_PUB


@pytest.fixture(scope="module")
def model():
    """Derive and lambdify once for the whole module (functools.cache inside)."""
    return nl.derive(), nl.numeric_model()


def test_mass_matrix_is_symmetric_positive_definite(model):
    derived, numeric = model
    assert derived.mass_matrix.shape == (6, 6)
    # Kane's mass matrix is symmetric and positive definite (checked at a state)
    p = list(bikelib.benchmark().to_dict().values())
    q, u = [0, 0, 0.1, 0.3, -0.01, 1.0, 0.4, 2.0], [0.1, 0.2, 0.0, -12.0, 0.5, -14.0]
    Mu = np.array(numeric.mass_matrix(q, u, [0, 0], p), dtype=float).reshape(6, 6)
    np.testing.assert_allclose(Mu, Mu.T, rtol=1e-13, atol=1e-13)
    assert np.linalg.eigvalsh(Mu).min() > 0


@pytest.mark.slow
def test_linearised_matrices_equal_benchmark(model):
    p = bikelib.benchmark()
    mats = nl.linearised_matrices(p)  # the slow step, once
    for mine, ref in zip(mats, bikelib.canonical_matrices(p)):
        np.testing.assert_allclose(mine, ref, rtol=0, atol=1e-10)
    # published values of the benchmark (Meijaard et al. 2007, eq. 5.3)
    for mine, pub in zip(mats, (M_PUB, C1_PUB, K0_PUB, K2_PUB)):
        np.testing.assert_allclose(mine, pub, rtol=0, atol=1e-10)


@pytest.mark.slow
def test_linearised_matrices_equal_closed_form_at_random_bicycles(model, random_bicycles):
    bikes = random_bicycles[:6]
    mats = nl.linearised_matrices(bikes)  # one batched evaluation
    refs = [bikelib.canonical_matrices(b) for b in bikes]  # once per bicycle
    for k, (mine, name) in enumerate(zip(mats, ("M", "C1", "K0", "K2"))):
        ref = np.stack([r[k] for r in refs])
        assert np.abs(mine - ref).max() < 1e-10, name


def test_pitch_solves_the_holonomic_constraint(model):
    p = bikelib.benchmark()
    _, num = model
    assert abs(float(nl.pitch_angle(p))) < 1e-15
    roll = np.array([0.3, -0.3, 0.0, 0.5])
    steer = np.array([0.2, -0.2, 0.6, -0.4])
    theta = nl.pitch_angle(p, roll, steer)
    assert theta[0] == pytest.approx(theta[1], abs=1e-14)  # mirror symmetry
    q = [0.0] * len(nl.COORDINATE_NAMES)
    q[STATE["phi"]], q[STATE["theta"]], q[STATE["delta"]] = roll, theta, steer
    gap = num.holonomic(q, [0] * 6, [0, 0], list(p.to_dict().values()))[0]
    assert np.abs(gap).max() < 1e-14
    # Steering with zero roll lowers the front of a bicycle with positive
    # trail: the rear frame pitches nose down (negative pitch about y).
    assert theta[2] < 0


def test_pitch_refuses_a_flat_bicycle(model):
    with pytest.raises(ValueError, match=r"roll = .*must lie in \(-pi/2, pi/2\)"):
        nl.pitch_angle(bikelib.benchmark(), 2.0, 0.0)


def test_state_shape_is_checked(model):
    with pytest.raises(ValueError, match="x has shape \\(4,\\): the state has 11 entries"):
        nl.state_derivative(bikelib.benchmark(), np.zeros(4))
    with pytest.raises(ValueError, match="x has shape \\(11, 3\\): .* along the last axis"):
        nl.state_derivative(bikelib.benchmark(), np.zeros((11, 3)))  # state first: refused
    with pytest.raises(ValueError, match="torques has shape \\(2, 3\\)"):
        nl.state_derivative(bikelib.benchmark(), np.zeros(11), np.zeros((2, 3)))


def test_state_names_index_the_state(model):
    assert nl.STATE_NAMES == nl.COORDINATE_NAMES + ("phi_dot", "thetaR_dot", "delta_dot")
    assert [STATE[n] for n in nl.STATE_NAMES] == list(range(11))
    assert set(nl.STATE_NAMES[8:]) <= set(nl.SPEED_NAMES)


def test_batches_are_time_first(model):
    """A batch (n, 11) gives, row by row, the values of the single states."""
    p = bikelib.benchmark()
    rows = np.stack(
        [nl.initial_state(p, v, roll=r, steer_rate=-r) for v, r in ((2.0, 0.1), (4.0, -0.2), (6.0, 0.05))]
    )
    torques = np.array([[0.0, 0.1], [1.0, -0.5], [0.0, 0.0]])
    batch = nl.state_derivative(p, rows, torques)
    assert batch.shape == (3, 11)
    for k in range(3):
        np.testing.assert_allclose(
            batch[k], nl.state_derivative(p, rows[k], torques[k]), rtol=1e-13, atol=1e-13
        )
    speeds, energies = nl.forward_speed(p, rows), nl.energy(p, rows)
    assert speeds.shape == energies.shape == (3,)
    np.testing.assert_allclose(speeds, [2.0, 4.0, 6.0], rtol=1e-12)
    np.testing.assert_allclose(energies, [nl.energy(p, r) for r in rows], rtol=1e-13)


def test_upright_straight_running_is_an_equilibrium(model):
    p = bikelib.benchmark()
    x = nl.initial_state(p, 4.0)
    xd = nl.state_derivative(p, x)
    assert xd[STATE["x"]] == pytest.approx(4.0, abs=1e-12)  # the rear contact moves at v along x
    # everything else is at rest, except the spinning wheels
    still = [k for n, k in STATE.items() if n not in ("x", "thetaR", "thetaF")]
    assert np.abs(xd[still]).max() < 1e-12
    assert x[STATE["thetaR_dot"]] == pytest.approx(-4.0 / p.rR)


def test_energy_is_conserved(model):
    """The rolling constraints do no work: a check independent of the benchmark."""
    p = bikelib.benchmark()
    sim = nl.simulate(p, 4.6, np.linspace(0.0, 3.0, 31), roll=0.05, steer=-0.05, roll_rate=0.3)
    assert sim.x.shape == (31, 11)  # time along the first axis
    assert sim.linear_state.shape == (31, 4) and sim.roll.shape == sim.speed.shape == (31,)
    np.testing.assert_array_equal(sim.roll, sim.x[:, STATE["phi"]])
    np.testing.assert_array_equal(sim.linear_state[:, 1], sim.steer)
    e = nl.energy(p, sim.x)
    assert e.shape == (31,)
    assert not sim.fell
    assert np.ptp(e) < 1e-8 * abs(e[0])
    assert sim.max_ground_gap < 1e-9
    # and the speed does change: the nonlinear model is not the linear one
    assert np.ptp(sim.speed) > 1e-3


@pytest.mark.slow
@pytest.mark.parametrize("v", [3.0, 5.0, 7.0])  # below, inside and above the stable range
def test_small_disturbance_follows_the_linear_model(model, v):
    p = bikelib.benchmark()
    t = np.linspace(0.0, 2.0, 41)
    sim = nl.simulate(p, v, t, roll_rate=1e-4)
    lin = free_response(p, v, sim.linear_state[0], t)
    scale = np.abs(lin).max(axis=0)
    assert np.all(np.abs(sim.linear_state - lin).max(axis=0) < 1e-3 * scale)


@pytest.mark.slow
def test_linearisation_error_is_second_order(model):
    """Halving a disturbance quarters the relative error of the linear model.

    The bicycle is mirror symmetric, so roll and steer enter the equations
    as odd functions: there are no quadratic terms, the first nonlinear one
    is cubic, and the relative error of the linear model grows with the
    square of the disturbance.
    """
    p = bikelib.benchmark()
    t = np.linspace(0.0, 2.0, 41)
    errors = []
    for kick in (0.1, 0.05):
        sim = nl.simulate(p, 5.0, t, roll_rate=kick)
        lin = free_response(p, 5.0, sim.linear_state[0], t)
        roll = lin[:, bikelib.STATE_NAMES.index("phi")]
        errors.append(np.abs(sim.roll - roll).max() / np.abs(roll).max())
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)


def test_free_response_matches_eigenvalues():
    """The linear reference of the comparisons above, against the modal solution."""
    p = bikelib.benchmark()
    v = 5.0
    x0 = np.array([0.0, 0.0, 1.0, 0.0])
    t = np.array([0.0, 0.5, 2.0])
    x = free_response(p, v, x0, t)
    assert x.shape == (3, 4)  # time along the first axis, as Simulation.linear_state
    # modal solution: x(t) = V diag(exp(lambda t)) V^-1 x0, independent of expm
    lam, V = np.linalg.eig(bikelib.state_matrices(p, v)[0])
    modal = (V @ (np.exp(lam[:, None] * t) * np.linalg.solve(V, x0)[:, None])).real.T
    np.testing.assert_allclose(x, modal, rtol=1e-10, atol=1e-12)
    with pytest.raises(ValueError, match="x0 = .*must be 4 finite numbers"):
        free_response(p, v, [0.0, 1.0], [0.0, 1.0])


def test_simulate_checks_times(model):
    with pytest.raises(ValueError, match=r"t = \[1.0, 2.0\]: the times must start at 0"):
        nl.simulate(bikelib.benchmark(), 5.0, [1.0, 2.0])


def test_the_derivation_is_kept_between_processes(tmp_path, monkeypatch):
    """derive() writes its result into the cache once and reads it back after; a damaged file is
    derived again and replaced; BIKELIB_CACHE=off neither reads nor writes."""
    model, calls = nl.derive(), []
    monkeypatch.setattr(nl.derivation, "kane_derivation", lambda: calls.append(1) or model)
    monkeypatch.setenv(nl.CACHE_DIR_ENV, str(tmp_path))
    fresh = nl.derive.__wrapped__  # derive() without its per-process memory
    path = nl.derivation_cache_path()
    assert path.parent == tmp_path and not path.exists()
    first = fresh()
    assert calls == [1] and path.is_file()
    second = fresh()
    assert calls == [1], "read back, not derived"
    assert (
        second.mass_matrix == first.mass_matrix
        and second.q == first.q
        and second.holonomic == first.holonomic
    )
    path.write_bytes(b"not a pickle")
    assert fresh().forcing == model.forcing and calls == [1, 1]
    assert pickle.loads(path.read_bytes()).potential == model.potential, "replaced"
    path.unlink()
    monkeypatch.setenv(nl.CACHE_ENV, "off")
    assert nl.derivation_cache_path() is None
    fresh()
    assert calls == [1, 1, 1] and not path.exists()


@pytest.mark.slow
def test_the_cached_derivation_is_the_derivation():
    """What the cache gives is what Kane's method derives now."""
    derived, cached = nl.kane_derivation(), nl.derive()
    for name in ("mass_matrix", "forcing", "constraint", "holonomic", "speed", "potential"):
        assert getattr(derived, name) == getattr(cached, name), name
