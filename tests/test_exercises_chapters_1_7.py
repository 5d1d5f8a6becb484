"""The answers of the exercises of the chapters on modelling and stability, against
published values and computations independent of the answer functions.

The docstrings of ``answers.modelling`` and ``answers.stability`` do not
reveal the answers; their values are asserted here instead.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from answers import REGISTRY as _REGISTRY
from answers import labels
from answers import modelling as mo
from answers import stability as st
from bikelib import benchmark, canonical_matrices, characteristic_polynomial, eigenvalues, stable_speed_range
from bikelib.exercises import check
from bikelib.parameters import with_rear_load
from bikelib.stable_speeds import hurwitz_polynomials
from tests.reference import EIG_AT_REST_PUB, EIG_PUB, K0_PUB, K2_PUB, M_PUB, V_CAPSIZE_PUB, V_WEAVE_PUB

P = benchmark()


def mixed(X, Y):
    """The mixed determinant [X, Y] of two 2x2 matrices."""
    X, Y = np.asarray(X), np.asarray(Y)
    return X[0, 0] * Y[1, 1] + X[1, 1] * Y[0, 0] - X[0, 1] * Y[1, 0] - X[1, 0] * Y[0, 1]


# -- the benchmark bicycle ---------------------------------------------------------------
def test_normal_trail():
    assert mo.normal_trail() == pytest.approx(0.08 * np.cos(np.pi / 10), rel=1e-12)


def test_rear_frame_iyy_range_is_where_the_body_can_exist():
    low, high = mo.rear_frame_iyy_range()
    assert (low, high) == pytest.approx((8.0, 12.0), rel=1e-12)  # principal xz moments 2 and 10
    for inside in (low * (1 + 1e-9), high * (1 - 1e-9)):
        P.replace(IByy=inside)
    for outside in (low * (1 - 1e-3), high * (1 + 1e-3)):
        with pytest.raises(ValueError, match="triangle inequality"):
            P.replace(IByy=outside)


def test_cargo_load():
    m, x, h = mo.CARGO_LOAD
    loaded = with_rear_load(P, m, x, h)
    # the centre of mass: the mass-weighted mean of the bicycle's (0.8612 m) and the load's
    heights = {"R": P.rR, "B": -P.zB, "H": -P.zH, "F": P.rF}
    masses = {"R": P.mR, "B": P.mB, "H": P.mH, "F": P.mF}
    moment = sum(masses[b] * heights[b] for b in masses) + m * h
    assert mo.cargo_com_height() == pytest.approx(moment / (sum(masses.values()) + m), rel=1e-12)
    assert mo.cargo_com_height() == pytest.approx(0.815351, abs=1e-6)
    # the merged rear frame's inertia about the ground line, by the parallel-axis theorem
    about_ground = loaded.IBxx + loaded.mB * loaded.zB**2
    assert about_ground == pytest.approx(P.IBxx + P.mB * P.zB**2 + m * h**2, rel=1e-12)
    # a rear load raises the weave speed and barely moves the capsize speed
    before, after = stable_speed_range(P), stable_speed_range(loaded)
    assert after.v_weave > before.v_weave + 0.3 and abs(after.v_capsize - before.v_capsize) < 0.05


# -- the linear model --------------------------------------------------------------------
def test_point_mass_fall_rate():
    height = 80.95 / 94.0  # m_T z_T = K0_phiphi = -80.95 kg m, m_T = 94 kg
    assert mo.point_mass_fall_rate() == pytest.approx(np.sqrt(9.81 / height), rel=1e-12)
    # faster than the whole bicycle with the steer locked (it has its own roll inertia)
    locked = np.sqrt(-9.81 * K0_PUB[0][0] / M_PUB[0][0])
    assert mo.point_mass_fall_rate() > locked > EIG_AT_REST_PUB[2]


def test_steer_gravity_stiffness():
    assert mo.steer_gravity_stiffness() == pytest.approx(K0_PUB[1][1], rel=1e-12)


def test_wheelbase_for_balance_speed_scales_with_the_square_of_the_speed():
    v_balance = np.sqrt(-9.81 * K0_PUB[0][0] / K2_PUB[0][1])
    expected = P.w * (mo.BALANCE_SPEED / v_balance) ** 2
    assert mo.wheelbase_for_balance_speed() == pytest.approx(expected, rel=1e-9)
    assert mo.wheelbase_for_balance_speed() == pytest.approx(0.885463, abs=1e-6)


# -- the matrices, symbolically ----------------------------------------------------------
def test_symbolic_chapter_answers():
    assert mo.roll_inertia() == pytest.approx(M_PUB[0][0], rel=1e-12)
    assert mo.k2_parameter_count() == 15
    np.testing.assert_allclose(
        mo.heavier_front_frame_mass_matrix(), [[82.77722, 2.58046851], [2.58046851, 0.33261219]], rtol=1e-8
    )


# -- the errata --------------------------------------------------------------------------
def test_errata_chapter_answers():
    u = -9.81 * np.linalg.det(K0_PUB) / mixed(K0_PUB, K2_PUB)  # det K2 = 0
    assert mo.capsize_speed_from_stiffness() == pytest.approx(np.sqrt(u), rel=1e-12)
    assert mo.capsize_speed_from_stiffness() == pytest.approx(V_CAPSIZE_PUB, rel=1e-12)
    assert mo.thesis_front_height() == pytest.approx(-(0.9 * 4 - 0.35 * 3) / 7, rel=1e-12)
    assert mo.rest_state_determinant() == pytest.approx(np.prod(EIG_AT_REST_PUB), rel=1e-10)
    assert mo.rest_state_determinant() == pytest.approx(
        9.81**2 * np.linalg.det(K0_PUB) / np.linalg.det(M_PUB), rel=1e-10
    )


# -- state space -------------------------------------------------------------------------
def test_state_space_chapter_answers():
    C1 = canonical_matrices(P)[1]
    assert st.mixed_determinant_m_c1() == pytest.approx(mixed(M_PUB, C1), rel=1e-12)
    roots = np.sort(
        np.roots([np.linalg.det(M_PUB), 9.81 * mixed(M_PUB, K0_PUB), 9.81**2 * np.linalg.det(K0_PUB)])
    )
    np.testing.assert_allclose(st.rest_roots_squared(), roots, rtol=1e-10)
    np.testing.assert_allclose(st.rest_roots_squared(), np.square(EIG_AT_REST_PUB[2:]), rtol=1e-12)


def test_steer_damper_limit_is_where_the_hurwitz_determinant_vanishes():
    """Independently: det(M s^2 + C s + K) expanded with numpy, H3 = a1 a2 a3 - a0 a3^2 - a4 a1^2."""
    M, C1, K0, K2 = canonical_matrices(P)
    v = st.DAMPER_SPEED

    def h3(c):
        C, K = v * C1 + np.diag([0.0, c]), 9.81 * K0 + v**2 * K2
        entry = [[np.poly1d([M[i, j], C[i, j], K[i, j]]) for j in range(2)] for i in range(2)]
        a4, a3, a2, a1, a0 = (entry[0][0] * entry[1][1] - entry[0][1] * entry[1][0]).coeffs
        return a1 * a2 * a3 - a0 * a3**2 - a4 * a1**2

    assert st.steer_damper_limit() == pytest.approx(brentq(h3, 0.0, 10.0, xtol=1e-14), rel=1e-8)
    assert st.steer_damper_limit() == pytest.approx(1.901272, abs=1e-6)


# -- eigenvalues against speed -----------------------------------------------------------
def test_eigenvalue_chapter_answers():
    c0, c1, c2 = hurwitz_polynomials(P)[4]
    u = (-c1 + np.sqrt(c1**2 - 4 * c2 * c0)) / (2 * c2)  # the positive root (c2 > 0 > c0)
    assert c2 > 0 > c0
    assert st.weave_speed_from_hurwitz() == pytest.approx(np.sqrt(u), rel=1e-10)
    assert st.weave_speed_from_hurwitz() == pytest.approx(V_WEAVE_PUB, rel=1e-12)
    # the crossing lies between the published rows at 4 and 5 m/s, where the order swaps
    weave4, capsize4 = EIG_PUB[4][0], EIG_PUB[4][2]
    weave5, capsize5 = EIG_PUB[5][0], EIG_PUB[5][2]
    assert weave4 > capsize4 and weave5 < capsize5
    v = st.weave_capsize_crossing()
    ev = eigenvalues(P, v)
    real = ev[ev.imag == 0].real
    assert ev[ev.imag != 0].real[0] == pytest.approx(real.max(), abs=1e-9)
    assert v == pytest.approx(4.723720, abs=1e-6)
    i_fyy = st.front_wheel_for_weave_speed()
    assert stable_speed_range(P.replace(IFyy=i_fyy)).v_weave == pytest.approx(5.0, rel=1e-10)
    assert i_fyy == pytest.approx(0.184636, abs=1e-6)


# -- modes and responses -----------------------------------------------------------------
def test_modes_chapter_answers():
    M, C1, K0, K2 = canonical_matrices(P)
    v = 8.0
    s = EIG_PUB[8][2]  # the capsize eigenvalue at 8 m/s
    roll_row = M[0] * s**2 + v * C1[0] * s + 9.81 * K0[0] + v**2 * K2[0]
    assert st.capsize_ratio_at_8() == pytest.approx(-roll_row[0] / roll_row[1], rel=1e-8)
    assert st.slow_weave_growth_rate() == pytest.approx(EIG_PUB[1][0], rel=1e-12)
    c = st.trail_for_slow_capsize()
    ev = eigenvalues(P.replace(c=c), v)
    capsize = ev[ev.imag == 0].real.max()  # at 8 m/s the caster is far negative
    assert np.log(2) / capsize == pytest.approx(st.CAPSIZE_DOUBLING, rel=1e-8)
    assert c == pytest.approx(0.116214, abs=1e-6)


# -- design (values once shown in the docstrings) ----------------------------------------
def test_design_chapter_answers():
    a = characteristic_polynomial(P)
    vw = V_WEAVE_PUB
    omega = np.sqrt((a[1, 1] * vw + a[1, 3] * vw**3) / (a[3, 1] * vw))
    assert st.weave_period() == pytest.approx(2 * np.pi / omega, rel=1e-9)
    assert st.weave_period() == pytest.approx(1.8291, abs=1e-4)
    assert st.trail_capsize_shift() == pytest.approx(0.5599, abs=1e-4)
    assert stable_speed_range(P.replace(mB=st.mass_for_weave_speed())).v_weave == pytest.approx(5.0, rel=1e-9)
    assert st.mass_for_weave_speed() == pytest.approx(135.88, abs=1e-2)
    assert st.widest_range_tilt_deg() == pytest.approx(18.6, abs=0.05)


def test_every_answer_passes_its_own_check(capsys):
    for label in labels():
        entry = _REGISTRY[label]
        if entry.compute.__module__ in (mo.__name__, st.__name__):
            assert check(label, entry.compute()), label
