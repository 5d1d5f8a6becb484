"""Shared fixtures: a reproducible sample of random, physically valid bicycles."""

import numpy as np
import pytest

from bikelib import BenchmarkParameters, benchmark


def _random_bicycles(n: int, seed: int) -> list[BenchmarkParameters]:
    """Benchmark parameters each scaled by a random factor in [0.6, 1.4].

    Samples that break a physical rule (checked by BenchmarkParameters
    itself) are drawn again, so every returned bicycle is valid.
    """
    rng = np.random.default_rng(seed)
    base = benchmark().to_dict()
    bikes = []
    while len(bikes) < n:
        d = {k: v * rng.uniform(0.6, 1.4) for k, v in base.items()}
        try:
            bikes.append(BenchmarkParameters.from_dict(d))
        except ValueError:
            continue
    return bikes


@pytest.fixture(scope="session")
def random_bicycles() -> list[BenchmarkParameters]:
    """Fifty random valid bicycles around the benchmark (fixed seed)."""
    return _random_bicycles(50, seed=2007)
