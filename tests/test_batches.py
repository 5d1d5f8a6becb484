"""Large batches are refused up front above MAX_BATCH, or computed in chunks of bounded memory.

Was (issue 23): ``stable_range_batch`` of 1e8 bicycles failed with a
``MemoryError`` at 5.4 GB after 14 s; a 2000 x 2000 ``stability_map`` took
1.3 GB; a batch of bicycles went to ``eigenvalues_in_chunks`` in one piece.
Each chunked result is compared here with the one-piece computation, on
chunks small enough that several are used, and on batches of two dimensions.
"""

import time

import numpy as np
import pytest

import bikelib
from bikelib import model, stable_speeds
from bikelib.errors import ArgumentError, ModelRangeError
from bikelib.validation import MAX_BATCH, check_batch_size


@pytest.fixture
def small_chunks(monkeypatch):
    """Chunks of 7 elements, so that every batch below is split into many."""
    monkeypatch.setattr(model, "CHUNK", 7)


def huge_batch_arguments():
    """Two parameters whose broadcast is 1e8 bicycles, held in no more memory than two short arrays."""
    mB = np.broadcast_to(85.0, (10_000, 1))
    c = np.broadcast_to(0.08, (1, 10_000))
    return {"mB": mB, "c": c}


def test_a_batch_above_max_batch_is_refused_before_anything_is_computed():
    started = time.perf_counter()
    with pytest.raises(
        ArgumentError, match=r"values: a batch of shape \(10000, 10000\), 100,000,000 bicycles"
    ):
        bikelib.benchmark().vary(**huge_batch_arguments())
    with pytest.raises(ArgumentError, match=r"speeds: a batch of shape \(10000001,\), 10,000,001 speeds"):
        bikelib.eigenvalues(bikelib.benchmark(), np.zeros(MAX_BATCH + 1))
    assert time.perf_counter() - started < 1.0


def test_bicycles_times_speeds_above_max_batch_are_refused():
    """Each within the limit, their broadcast beyond it: refused by the product, naming both."""
    batch = bikelib.benchmark().vary(mB=np.linspace(50.0, 150.0, 4000)[:, None])
    started = time.perf_counter()
    with pytest.raises(ArgumentError, match=r"p, speeds: a batch of shape \(4000, 4000\), 16,000,000"):
        model.eigenvalues_in_chunks(batch, np.linspace(0.0, 10.0, 4000))
    with pytest.raises(ArgumentError, match=r"p, speeds: a batch of shape \(4000, 4000\)"):
        stable_speeds.stability_map(
            bikelib.benchmark(), np.linspace(0.0, 10.0, 4000), "mB", np.ones(4000) * 85
        )
    assert time.perf_counter() - started < 1.0
    assert check_batch_size((MAX_BATCH,), "v") == MAX_BATCH  # the limit itself is accepted


def test_eigenvalues_of_a_batch_in_chunks_equal_one_piece(small_chunks):
    batch = bikelib.benchmark().vary(mB=np.linspace(50.0, 150.0, 6)[:, None], c=[[0.06], [0.08], [0.1]] * 2)
    v = np.linspace(0.0, 10.0, 5)
    chunked = model.eigenvalues_in_chunks(batch, v)  # the speeds along the last axis
    whole = model.sorted_eigenvalues(model.state_matrices(batch, v)[0])
    assert chunked.shape == (6, 5, 4)
    np.testing.assert_array_equal(chunked, whole)
    one = model.eigenvalues_in_chunks(batch, 5.0)  # a scalar speed broadcast over the batch
    np.testing.assert_array_equal(one, model.sorted_eigenvalues(model.state_matrices(batch, 5.0)[0]))


def test_stable_range_batch_in_chunks_equals_one_piece(small_chunks, monkeypatch):
    batch = bikelib.benchmark().vary(mB=np.linspace(50.0, 150.0, 5)[:, None], w=[0.9, 1.02, 1.2, 1.4])
    chunked = stable_speeds.stable_range_batch(batch)
    monkeypatch.setattr(model, "CHUNK", 10**6)
    whole = stable_speeds.stable_range_batch(batch)
    assert chunked[0].shape == chunked[1].shape == (5, 4)
    np.testing.assert_array_equal(chunked[0], whole[0])
    np.testing.assert_array_equal(chunked[1], whole[1])


def test_stability_map_in_chunks_equals_one_piece(small_chunks):
    p = bikelib.benchmark()
    speeds, values = np.linspace(0.0, 10.0, 9), np.linspace(50.0, 150.0, 4)
    chunked = stable_speeds.stability_map(p, speeds, "mB", values)
    A, _ = model.state_matrices(p.vary(mB=values[:, None]), speeds)
    np.testing.assert_array_equal(chunked, np.linalg.eigvals(A).real.max(axis=-1))


def test_a_chunk_refusal_names_the_bicycle_in_the_whole_batch(small_chunks):
    """The overflowing bicycle is at [3, 1] of the batch, not at its index inside the chunk."""
    mB = np.full((5, 4), 85.0)
    mB[3, 1] = 1e200
    batch = bikelib.benchmark().vary(mB=mB)
    with pytest.raises(ModelRangeError, match=r"^pb\[3, 1\]: .*mB = 1e\+200"):
        stable_speeds.stable_range_batch(batch)
    with pytest.raises(ModelRangeError, match=r"^p\[3, 1\]: .*mB = 1e\+200"):
        model.eigenvalues_in_chunks(batch, 5.0)


def test_part_is_the_broadcast_batch_at_the_index():
    batch = bikelib.benchmark().vary(mB=[60.0, 70.0], c=[[0.06], [0.08], [0.1]])
    index = np.unravel_index(np.array([5, 0, 3]), batch.shape)
    part = batch.part(index, batch.shape)
    assert part.shape == (3,)
    assert part.mB.tolist() == [70.0, 60.0, 70.0] and part.c.tolist() == [0.1, 0.06, 0.08]
    assert part.w.tolist() == [1.02] * 3
