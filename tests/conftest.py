"""Shared fixtures and helpers of the tests.

- a reproducible sample of random, physically valid bicycles;
- :func:`student_edition`, the script ``scripts/student_edition.py`` imported
  once, and through it :func:`toc_files` and :func:`toc_documents`, the one
  walk of ``_toc.yml`` (root, parts, chapters and sections) that every test
  uses (import them with ``from tests.conftest import ...``).
"""

import functools
import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

from bikelib import BenchmarkParameters, benchmark

ROOT = Path(__file__).resolve().parents[1]


@functools.cache
def student_edition() -> ModuleType:
    """``scripts/student_edition.py`` (a script, not a package), imported once by its path."""
    spec = importlib.util.spec_from_file_location("student_edition", ROOT / "scripts" / "student_edition.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up here
    spec.loader.exec_module(module)
    return module


def toc_files() -> list[str]:
    """Every ``file`` of the book's ``_toc.yml`` as written (no suffix), root first."""
    return student_edition().toc_files(ROOT)


def toc_documents() -> list[Path]:
    """The documents of ``_toc.yml`` that exist, relative paths with suffix, root first."""
    return student_edition().toc_documents(ROOT)


def toc_notebooks() -> list[str]:
    """The notebooks of ``_toc.yml`` (root, parts, chapters, sections), as paths without suffix."""
    return [str(p.with_suffix("")) for p in toc_documents() if p.suffix == ".ipynb"]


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
