"""bikelib against the published numbers of Meijaard et al. (2007)."""

import numpy as np
import pytest

import bikelib

from .reference import C1_PUB, EIG_AT_REST_PUB, EIG_PUB, K0_PUB, K2_PUB, M_PUB, V_CAPSIZE_PUB, V_WEAVE_PUB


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
    np.testing.assert_allclose(np.sort(ev.real), EIG_AT_REST_PUB, atol=1e-11)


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


def test_the_chapters_compare_with_the_published_range():
    """The chapters' hidden checks take the published range from the library: it is the paper's."""
    from bikelib.stable_speeds import PUBLISHED_STABLE_RANGE

    assert PUBLISHED_STABLE_RANGE == (V_WEAVE_PUB, V_CAPSIZE_PUB)
