"""bikelib.modes (modes, characteristic speeds, shapes, responses) against the
benchmark's published numbers and exact invariants."""

import numpy as np
import pytest
import sympy as sm

import bikelib
from bikelib import modes as st
from bikelib.symbolic import exact_benchmark_values, parameter_symbols, symbolic_matrices

from .reference import EIG_PUB, V_CAPSIZE_PUB, V_WEAVE_PUB

P0 = bikelib.benchmark()
V = np.linspace(0.0, 10.0, 201)  # contains 0, 1, ..., 10 exactly


def test_tracked_modes_match_published_eigenvalues_by_label():
    tm = st.track_modes(P0, V)
    for v, (re, im, capsize, caster) in EIG_PUB.items():
        row = tm.eigenvalues[np.argmin(np.abs(V - v))]
        assert abs(row[0] - complex(re, im)) < 1e-11, v
        assert abs(row[1] - complex(re, -im)) < 1e-11, v
        assert abs(row[2] - capsize) < 1e-11, v
        assert abs(row[3] - caster) < 1e-11, v
    # at rest: the weave's two real roots are the positive ones
    np.testing.assert_allclose(
        tm.eigenvalues[0].real,
        [5.53094371765393, 3.13164324790656, -3.13164324790656, -5.53094371765393],
        atol=1e-11,
    )


@pytest.mark.parametrize("mB", [30.0, 50.0, 85.0, 180.0, 200.0])
def test_labels_survive_merge_double_root_and_zero_crossings(mB):
    p = P0.replace(mB=mB)
    cs = st.characteristic_speeds(p)
    # dense grids straddling the double root and both zero crossings
    for lo, hi in (
        (0.0, 10.0),
        (cs.v_d - 0.05, cs.v_d + 0.05),
        (cs.v_weave - 0.01, cs.v_weave + 0.01),
        (cs.v_capsize - 0.01, cs.v_capsize + 0.01),
    ):
        v = np.linspace(max(lo, 0.0), hi, 301)
        tm = st.track_modes(p, v)
        ev = tm.eigenvalues
        # capsize and caster stay real; every complex value belongs to the weave
        assert np.all(ev[:, 2:].imag == 0)
        # no jumps: the largest step of a track is a small fraction of the spread
        jumps = np.abs(np.diff(ev, axis=0)).max(axis=0)
        assert jumps[2] < 0.1 and jumps[3] < 0.5, (lo, hi, jumps)
        # caster below capsize everywhere
        assert np.all(ev[:, 3].real < ev[:, 2].real)
    tm = st.track_modes(p, V)
    inside = (V > cs.v_weave) & (V < cs.v_capsize)
    assert np.all(tm.mode("weave").real[inside] < 0) and np.all(tm.mode("capsize").real[inside] < 0)
    # the weave loses stability below v_weave, the capsize mode above v_capsize
    assert np.all(tm.mode("weave").real[(V > cs.v_d) & (V < cs.v_weave)] > 0)
    assert np.all(tm.mode("capsize").real[V > cs.v_capsize] > 0)
    # the weave pair is real below v_d and oscillatory above
    assert np.all(tm.mode("weave").imag[V < cs.v_d] == 0)
    assert np.all(tm.mode("weave")[V > cs.v_d + 1e-3, 0].imag > 0)


def test_tracking_does_not_depend_on_the_grid():
    coarse = st.track_modes(P0, V[::4]).eigenvalues
    fine = st.track_modes(P0, V).eigenvalues[::4]
    np.testing.assert_allclose(coarse, fine, atol=1e-12)


def test_characteristic_speeds_of_the_benchmark():
    cs = st.characteristic_speeds(P0)
    assert abs(cs.v_weave - V_WEAVE_PUB) < 1e-12
    assert abs(cs.v_capsize - V_CAPSIZE_PUB) < 1e-12
    # the weave frequency is the imaginary part of the eigenvalue at the weave speed
    ev = bikelib.eigenvalues(P0, cs.v_weave)
    assert abs(ev.imag.max() - cs.omega_weave) < 1e-10
    assert abs(cs.omega_weave - 3.435034) < 1e-6
    # the double root: f = df/ds = 0 to round-off, and eigenvalues meet there
    a = bikelib.characteristic_polynomial(P0)
    k, j = np.meshgrid(np.arange(5), np.arange(5), indexing="ij")
    f = np.sum(a * cs.s_d**k * cs.v_d**j)
    fs = np.sum(a * k * cs.s_d ** np.maximum(k - 1, 0) * cs.v_d**j)
    scale = np.sum(np.abs(a) * abs(cs.s_d) ** k * cs.v_d**j)
    assert abs(f) < 1e-13 * scale and abs(fs) < 1e-13 * scale
    assert abs(cs.v_d - 0.684283) < 1e-6


@pytest.mark.slow  # a few seconds: make test runs it, make check does not
def test_double_root_speed_agrees_with_exact_sympy_discriminant():
    """The discriminant of the exact (rational, lam = pi/10) quartic, to 30 digits."""
    sym = parameter_symbols()
    mats = {k: m.subs(exact_benchmark_values(sym)) for k, m in symbolic_matrices(sym).items()}
    s, v = sm.symbols("s v")
    g = sm.Rational(981, 100)
    det = sm.expand((mats["M"] * s**2 + v * mats["C1"] * s + g * mats["K0"] + v**2 * mats["K2"]).det())
    # rationals within 1e-50 of the exact coefficients (which carry nested
    # radicals of cos(pi/10)), so that the discriminant is computed exactly
    terms = sm.Poly(det, s, v).terms()
    quartic = sm.Poly(sum(sm.Rational(str(sm.N(c, 60))) * s**i * v**j for (i, j), c in terms), s)
    disc = sm.Poly(sm.discriminant(quartic, s), v)
    roots = disc.nroots(n=30, maxsteps=200)
    v_d = st.characteristic_speeds(P0).v_d
    nearest = min((r for r in roots if r.is_real), key=lambda r: abs(r - v_d))
    assert abs(float(nearest) - v_d) < 1e-13


def test_mode_shapes_are_eigenvectors():
    ms = st.mode_shapes(P0, V)
    A, _ = bikelib.state_matrices(P0, V)
    lhs = A @ ms.vectors
    rhs = ms.vectors * ms.modes.eigenvalues[:, None, :]
    ok = V != ms.modes.speeds[np.argmin(np.abs(V - st.characteristic_speeds(P0).v_d))]
    err = np.abs(lhs - rhs).max(axis=(1, 2)) / np.abs(ms.vectors).max(axis=(1, 2))
    assert err[ok].max() < 1e-9
    np.testing.assert_array_equal(ms.vectors[:, 0, :], 1.0)
    # weave pair: conjugate shapes; capsize: real, steer in phase with roll at 5 m/s
    k = 100
    assert abs(ms.steer_roll_ratio[k, 0] - np.conj(ms.steer_roll_ratio[k, 1])) < 1e-12
    assert ms.steer_roll_ratio[k, 2].imag == 0 and ms.steer_roll_ratio[k, 2].real > 0


def test_free_response_semigroup_and_stability():
    x0 = [0.0, 0.0, 0.5, 0.0]
    t = np.linspace(0.0, 10.0, 101)
    x = st.free_response(P0, 5.0, x0, t)
    # x(t + s) = exp(A s) x(t)
    later = st.free_response(P0, 5.0, x[50], t[:51])
    np.testing.assert_allclose(later, x[50:], atol=1e-12)
    assert np.abs(x[-1]).max() < 0.01  # inside the stable range: back upright
    grows = st.free_response(P0, 3.0, x0, t)
    assert np.abs(grows[-1, 0]) > 10 * np.abs(grows[:10, 0]).max()  # weave grows
    slow = st.free_response(P0, 8.0, x0, t)
    rate = st.track_modes(P0, V).mode("capsize")[160].real  # at 8 m/s
    # the slow capsize: the roll ratio over the last 5 s is exp(rate * 5)
    assert abs(slow[-1, 0] / slow[50, 0] - np.exp(5 * rate)) < 1e-3


def test_bad_input_is_refused_by_name():
    with pytest.raises(ValueError, match="speeds must be strictly increasing"):
        st.track_modes(P0, [1.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="x0 = .*must be 4 finite numbers"):
        st.free_response(P0, 5.0, [0.0, 1.0], [0.0, 1.0])
    with pytest.raises(ValueError, match="label = 'wobble'"):
        st.track_modes(P0, V).mode("wobble")


def test_chunked_tracking_equals_one_piece(monkeypatch):
    """Bounded memory: chunks of speeds give the very same tracks and eigenvalues."""
    from bikelib import model

    v = np.linspace(0.0, 10.0, 1001)
    whole = st.track_modes(P0, v)
    eig = bikelib.eigenvalues(P0, v)
    monkeypatch.setattr(model, "CHUNK", 97)
    np.testing.assert_array_equal(st.track_modes(P0, v).eigenvalues, whole.eigenvalues)
    np.testing.assert_array_equal(bikelib.eigenvalues(P0, v), eig)
