"""bikelib against the published numbers of Meijaard et al. (2007)."""

import numpy as np
import pytest

import bikelib

# Published values (Meijaard et al. 2007, section 6 and Table 2).
M_PUB = [[80.81722, 2.31941332208709], [2.31941332208709, 0.29784188199686]]
C1_PUB = [[0.0, 33.86641391492494], [-0.85035641456978, 1.68540397397560]]
K0_PUB = [[-80.95, -2.59951685249872], [-2.59951685249872, -0.80329488458618]]
K2_PUB = [[0.0, 76.59734589573222], [0.0, 2.65431523794604]]

# v: (weave pair real, weave pair imag, the other two real eigenvalues);
# at v = 0 all four are real (two opposite pairs).
EIG_PUB = {
    1: (3.52696170990070, 0.80774027519930, -3.13423125066578, -7.11008014637442),
    2: (2.68234517512745, 1.68066296590675, -3.07158645641514, -8.67387984831735),
    3: (1.70675605663975, 2.31582447384325, -2.63366137253667, -10.35101467245920),
    4: (0.41325331521125, 3.07910818603206, -1.42944427361326, -12.15861426576450),
    5: (-0.77534188219585, 4.46486771378823, -0.32286642900409, -14.07838969279820),
    6: (-1.52644486584142, 5.87673060598709, -0.00406690076970, -16.08537123098030),
    7: (-2.13875644258362, 7.19525913329805, 0.10268170574766, -18.15788466125262),
    8: (-2.69348683581097, 8.46037971396931, 0.14327879765713, -20.27940894394569),
    9: (-3.21675402252485, 9.69377351531791, 0.15790184030917, -22.43788559040858),
    10: (-3.72016840437287, 10.90681139476287, 0.16105338653172, -24.62459635017404),
}
V_WEAVE_PUB = 4.29238253634111
V_CAPSIZE_PUB = 6.02426201538837


@pytest.mark.parametrize(
    "index, published",
    [(0, M_PUB), (1, C1_PUB), (2, K0_PUB), (3, K2_PUB)],
    ids=["M", "C1", "K0", "K2"],
)
def test_canonical_matrices_match_benchmark(index, published):
    matrix = bikelib.canonical_matrices(bikelib.benchmark())[index]
    published = np.array(published)
    assert matrix.shape == (2, 2)
    np.testing.assert_allclose(matrix, published, rtol=1e-12, atol=1e-13)
    # exact zeros stay exact zeros
    assert np.all(matrix[published == 0.0] == 0.0)


def test_eigenvalues_at_rest_match_benchmark():
    ev = bikelib.eigenvalues(bikelib.benchmark(), 0.0)
    np.testing.assert_allclose(ev.imag, 0.0, atol=1e-11)
    expected = [-5.53094371765393, -3.13164324790656, 3.13164324790656, 5.53094371765393]
    np.testing.assert_allclose(ev.real, expected, atol=1e-11)


def test_eigenvalues_against_speed_match_benchmark():
    speeds = np.array(sorted(EIG_PUB), dtype=float)
    ev = bikelib.eigenvalues(bikelib.benchmark(), speeds)
    assert ev.shape == (len(speeds), 4)
    for row, v in zip(ev, speeds):
        re, im, r1, r2 = EIG_PUB[int(v)]
        expected = np.array([complex(re, -im), complex(re, im), r1, r2])
        # match each published eigenvalue to the nearest computed one
        for lam in expected:
            assert np.min(np.abs(row - lam)) < 1e-11, (v, lam, row)


def test_weave_and_capsize_speeds_match_benchmark():
    vw, vc = bikelib.stable_speed_range(bikelib.benchmark())
    assert abs(vw - V_WEAVE_PUB) < 1e-12
    assert abs(vc - V_CAPSIZE_PUB) < 1e-12


def test_stable_range_agrees_with_eigenvalue_signs():
    p = bikelib.benchmark()
    vw, vc = bikelib.stable_speed_range(p)
    eps = 1e-7
    largest = bikelib.eigenvalues(p, [vw - eps, vw + eps, vc - eps, vc + eps]).real.max(axis=1)
    assert largest[0] > 0 > largest[1]
    assert largest[2] < 0 < largest[3]
    # at the boundaries the largest real part is zero (to round-off)
    at = bikelib.eigenvalues(p, [vw, vc]).real.max(axis=1)
    np.testing.assert_allclose(at, 0.0, atol=1e-9)
