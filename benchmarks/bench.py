"""Timings of bikelib's hot paths (a benchmark, not a test): `make bench`.

Targets on the book's 2-core machine: eigenvalues over 1,000 speeds in at most
3 ms, stable_speed_range in at most 1 ms.
"""

import subprocess
import sys
import timeit

import control as python_control
import numpy as np

import bikelib
from bikelib import controllability, design, nonlinear, stable_speeds
from bikelib.explorer import explorer_view
from bikelib.plotting import EigenvalueExplorerFigure


def best_ms(stmt, number: int, repeat: int = 7) -> float:
    """Best time of one call, in milliseconds, over `repeat` runs of `number` calls."""
    return 1e3 * min(timeit.repeat(stmt, number=number, repeat=repeat)) / number


def _explorer_state(bike: bikelib.BenchmarkParameters) -> tuple:
    """What the explorer shows of a bicycle (bikelib.explorer.explorer_view): modes and stable range."""
    return explorer_view(bike, 5.0)[:2]


def _explorer_redraw(view: EigenvalueExplorerFigure, bike: bikelib.BenchmarkParameters) -> bytes:
    """One explorer update as the notebook does it: compute, update, render PNG."""
    view.update(*_explorer_state(bike), 5.0)
    return view.png()


V_SCHEDULE = np.linspace(0.5, 10.0, 100)


def _lqr_loop(p: bikelib.BenchmarkParameters, speeds: np.ndarray) -> list:
    """What design.lqr_schedule replaces: python-control's lqr, one speed at a time."""
    A, B = bikelib.state_matrices(p, speeds)
    return [python_control.lqr(a, b[:, 1:], np.eye(4), 1.0) for a, b in zip(A, B)]


PEAK_MEMORY = """
import resource, numpy as np, bikelib
from bikelib.modes import track_modes
p, v = bikelib.benchmark(), np.linspace(0.0, 10.0, 10_000_000)
{call}
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
"""


def peak_memory_mb(call: str) -> float:
    """Peak resident memory [MB] of a fresh process that makes one call over 10 million speeds."""
    out = subprocess.run(
        [sys.executable, "-c", PEAK_MEMORY.format(call=call)],
        check=True,
        capture_output=True,
        text=True,
        timeout=600,
    )
    return float(out.stdout.split()[-1])


def main() -> None:
    p = bikelib.benchmark()
    v1k = np.linspace(0.0, 10.0, 1_000)
    v100k = np.linspace(0.0, 10.0, 100_000)
    view = EigenvalueExplorerFigure(*_explorer_state(p), 5.0)
    rows = [
        ("canonical_matrices", best_ms(lambda: bikelib.canonical_matrices(p), 200)),
        ("eigenvalues, 1,000 speeds (batched)", best_ms(lambda: bikelib.eigenvalues(p, v1k), 20)),
        (
            "eigenvalues, 1,000 speeds (per-speed loop, for comparison)",
            best_ms(lambda: [bikelib.eigenvalues(p, v) for v in v1k], 1, repeat=3),
        ),
        (
            "eigenvalues, 100,000 speeds (batched)",
            best_ms(lambda: bikelib.eigenvalues(p, v100k), 1, repeat=3),
        ),
        ("stable_speed_range", best_ms(lambda: bikelib.stable_speed_range(p), 200)),
        # chapter 2 (stability); targets: map <= 500 ms, explorer update <= 10 ms
        (
            "stability map, 200 speeds x 200 m_B (batched)",
            best_ms(
                lambda: stable_speeds.stability_map(
                    p, np.linspace(0, 10, 200), "mB", np.linspace(30, 200, 200)
                ),
                1,
                repeat=3,
            ),
        ),
        (
            "explorer update (track_modes 201 speeds + stable range)",
            best_ms(lambda: _explorer_state(p.replace(mB=60.0)), 20),
        ),
        (
            "explorer update with redraw (computation + PNG of the figure), target <= 100 ms",
            best_ms(lambda: _explorer_redraw(view, p.replace(mB=60.0)), 5, repeat=3),
        ),
        (
            "stable_range_sweep, 400 values of m_B",
            best_ms(lambda: stable_speeds.stable_range_sweep(p, "mB", np.linspace(30, 200, 400)), 50),
        ),
        # chapter 3 (control); target: gain schedule over 100 speeds <= 1 s
        (
            "LQR gain schedule, 100 speeds (batched Hamiltonian, design.lqr_schedule)",
            best_ms(lambda: design.lqr_schedule(p, V_SCHEDULE, np.eye(4), 1.0), 20),
        ),
        (
            "LQR gain schedule, 100 speeds (loop of control.lqr, for comparison)",
            best_ms(lambda: _lqr_loop(p, V_SCHEDULE), 3, repeat=3),
        ),
        (
            "uncontrollable_speeds (steer torque, exact)",
            best_ms(lambda: controllability.uncontrollable_speeds(p, "T_delta"), 20),
        ),
    ]
    # appendix (nonlinear); each is done once per process (cached)
    rows += [
        ("nonlinear: Kane's method derivation (once per process)", 1e3 * nonlinear.derive().seconds),
        ("nonlinear: lambdify of the equations (once per process)", 1e3 * nonlinear.numeric_model().seconds),
    ]
    width = max(len(name) for name, _ in rows)
    for name, ms in rows:
        print(f"{name:<{width}}  {ms:10.3f} ms")
    # bounded memory: chunks of bikelib.model.CHUNK speeds (the result alone is 640 MB)
    for name, call in (
        ("eigenvalues, 10 million speeds", "bikelib.eigenvalues(p, v)"),
        ("track_modes, 10 million speeds", "track_modes(p, v)"),
    ):
        print(f"{name + ': peak memory':<{width}}  {peak_memory_mb(call):10.0f} MB")


if __name__ == "__main__":
    main()
