"""Time and peak memory of the largest computation that each batched public function accepts.

Each case runs in a fresh Python process (so that its peak resident memory,
``ru_maxrss``, is its own) at the library's limits: ``MAX_BATCH`` elements
(bicycles times speeds), ``MAX_SAMPLES`` times, ``MAX_SECONDS`` of a
nonlinear run. Run with ``make bench-largest`` (several minutes); the numbers
go into the notes of the issues that set the limits, not into the tests.
"""

from __future__ import annotations

import json
import subprocess
import sys

#: name -> the statement that computes it (``p`` is the benchmark bicycle, ``np`` NumPy).
CASES = {
    "eigenvalues(p, 1e7 speeds)": "bikelib.eigenvalues(p, np.linspace(0, 10, MAX_BATCH))",
    "stable_range_batch(1e7 bicycles)": "stable_speeds.stable_range_batch(p.vary(mB=np.linspace(50, 150, MAX_BATCH)))",
    "stability_map(3162 x 3162)": (
        "stable_speeds.stability_map(p, np.linspace(0, 10, 3162), 'mB', np.linspace(50, 150, 3162))"
    ),
    "state_matrices(p, 1e7 speeds)": "model.state_matrices(p, np.linspace(0, 10, MAX_BATCH))",
    "characteristic_polynomial(1e7 bicycles)": (
        "model.characteristic_polynomial(p.vary(mB=np.linspace(50, 150, MAX_BATCH)))"
    ),
    "free_response(p, 5, x0, 1e6 times)": (
        "modes.free_response(p, 5.0, [0, 0, 0.1, 0], np.linspace(0, 100, MAX_SAMPLES))"
    ),
    "simulate(p, 5, [0, 1e4]) to its budget": (
        "try:\n    nonlinear.simulate(p, 5.0, [0, 1e4], roll_rate=0.1)\nexcept BudgetError:\n    pass"
    ),
}

_RUN = """
import json, resource, time
import numpy as np
import bikelib
from bikelib import model, modes, nonlinear, stable_speeds
from bikelib.errors import BudgetError
from bikelib.validation import MAX_BATCH, MAX_SAMPLES
p = bikelib.benchmark()
nonlinear.numeric_model()  # the model's derivation is loaded outside the timing
start = time.perf_counter()
{statement}
print(json.dumps([time.perf_counter() - start, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024]))
"""


def measure(statement: str) -> tuple[float, float]:
    """``(seconds, peak MB)`` of ``statement`` in a fresh process."""
    out = subprocess.run(
        [sys.executable, "-c", _RUN.format(statement=statement)], check=True, capture_output=True, text=True
    )
    seconds, peak = json.loads(out.stdout.strip().splitlines()[-1])
    return seconds, peak


def main() -> None:
    print(f"{'computation':45} {'time':>8} {'peak':>9}")
    for name, statement in CASES.items():
        seconds, peak = measure(statement)
        print(f"{name:45} {seconds:7.1f}s {peak:7.0f}MB")


if __name__ == "__main__":
    main()
