"""The key of the graded problem sets: each student's expected answers, computed at grading time.

Instructors only: this module is not in ``bikelib``, its wheel, the student
edition or a set's student folder. For each set (:data:`SETS`) it lists the
autograded questions: the variables a student's notebook must define, how
each is compared and the points; :func:`expected` computes one student's
answers from their bicycle (:func:`bikelib.coursework.student_bicycle`), in
the grader's own process. Where it can, the key takes another route than
the one the set teaches (``control.lqr`` for the gain, a grid and a root
finder for speeds that ``bikelib`` has in closed form).

The hand-graded questions (a short explanation and a derivation by hand on
paper) are listed in :data:`HAND_GRADED`, with their points; their rubrics
are in ``assignments/rubrics.md``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import control
import numpy as np
from scipy.optimize import brentq

import bikelib
from bikelib import controllability, modes, nonlinear
from bikelib.coursework import student_bicycle

__all__ = ["Value", "Question", "SETS", "HAND_GRADED", "expected", "questions"]


@dataclass(frozen=True)
class Value:
    """One variable a question asks for, and how it is compared.

    ``kind`` is ``"number"`` (a real number or an array of them, compared
    entry by entry within ``atol + rtol * |expected|``), ``"roots"`` (complex
    numbers compared as a set: both sides sorted), ``"bool"`` or ``"int"``
    (equal). ``shape`` is the shape asked for (``()`` for one number).
    """

    name: str
    kind: str = "number"
    shape: tuple[int, ...] = ()
    rtol: float = 0.0
    atol: float = 0.0


@dataclass(frozen=True)
class Question:
    """An autograded question: its name in the notebook (``q1``), points and values."""

    name: str
    points: float
    values: tuple[Value, ...]


Answers = dict[str, Any]

# -- modelling ------------------------------------------------------------------------------------

#: The steeper steering head of the modelling set: the tilt made smaller by 3 degrees [rad].
STEEPER_BY = np.pi / 60


def _modelling(p: bikelib.BenchmarkParameters) -> Answers:
    iq = bikelib.intermediate_quantities(p)
    M, C1, K0, K2 = bikelib.canonical_matrices(p)
    K0_steep = bikelib.canonical_matrices(p.replace(lam=p.lam - STEEPER_BY))[2]
    return {
        "mT": iq["mT"],
        "xT": iq["xT"],
        "zT": iq["zT"],
        "M": M,
        "C1": C1,
        "K0": K0,
        "K2": K2,
        "K5": p.g * K0 + 25.0 * K2,
        "v_z": np.sqrt(-p.g * K0[0, 1] / K2[0, 1]),
        "K0_steep": K0_steep,
        "ratio": K0_steep[1, 1] / K0[1, 1],
    }


# -- stability ------------------------------------------------------------------------------------

#: How much heavier the rider of the stability set's question 3 is [kg].
HEAVIER_BY = 35.0


def _largest_real_part(p: bikelib.BenchmarkParameters, v: float) -> float:
    return float(np.linalg.eigvals(bikelib.state_matrices(p, v)[0]).real.max())


def _stable_range(p: bikelib.BenchmarkParameters) -> tuple[float, float]:
    """The self-stable range by a grid and a root finder (not the exact method of the book)."""
    speeds = np.linspace(0.05, 20.0, 800)
    stable = np.linalg.eigvals(bikelib.state_matrices(p, speeds)[0]).real.max(axis=-1) < 0
    (edges,) = np.nonzero(np.diff(stable.astype(int)))
    first, last = edges[0], edges[-1]
    weave = brentq(lambda v: _largest_real_part(p, v), speeds[first], speeds[first + 1], xtol=1e-12)
    capsize = brentq(lambda v: _largest_real_part(p, v), speeds[last], speeds[last + 1], xtol=1e-12)
    return weave, capsize


def _stability(p: bikelib.BenchmarkParameters) -> Answers:
    ev5 = np.linalg.eigvals(bikelib.state_matrices(p, 5.0)[0])
    weave, capsize = _stable_range(p)
    heavy_weave, heavy_capsize = _stable_range(p.replace(mB=p.mB + HEAVIER_BY))
    return {
        "ev5": np.sort_complex(ev5),
        "stable5": bool(np.all(ev5.real < 0)),
        "v_weave": weave,
        "v_capsize": capsize,
        "heavy_weave": heavy_weave,
        "heavy_capsize": heavy_capsize,
        "wider": bool(heavy_capsize - heavy_weave > capsize - weave),
        "v_d": modes.characteristic_speeds(p).v_d,
    }


# -- control --------------------------------------------------------------------------------------

#: The design speed of the control set's LQR question [m/s].
DESIGN_SPEED = 2.0


def _closed_loop_largest(p: bikelib.BenchmarkParameters, v: float, K: np.ndarray) -> float:
    A, B = bikelib.state_matrices(p, v)
    return float(np.linalg.eigvals(A - B[:, [1]] @ K).real.max())


def _control(p: bikelib.BenchmarkParameters) -> Answers:
    speeds, lost_modes = controllability.steer_uncontrollable_speeds(p)
    inside = (speeds >= 0) & (speeds <= 10)
    order = np.argsort(speeds[inside])
    v_unc, lost_all = speeds[inside][order], lost_modes[inside][order]
    A, B = bikelib.state_matrices(p, DESIGN_SPEED)
    K, _, E = control.lqr(A, B[:, [1]], np.eye(4), np.eye(1))
    K = np.asarray(K)
    grid = np.linspace(0.01, 10.0, 1000)
    As, Bs = bikelib.state_matrices(p, grid)
    unstable = grid[np.linalg.eigvals(As - Bs[:, :, [1]] @ K).real.max(axis=-1) >= 0]
    below = unstable[unstable < DESIGN_SPEED].max()
    step = grid[1] - grid[0]
    v_min = brentq(lambda v: _closed_loop_largest(p, v, K), below, below + step, xtol=1e-10)
    return {
        "v_unc": v_unc,
        "lost": float(np.real(lost_all[-1])),
        "stabilizable": bool(np.real(lost_all[-1]) < 0),
        "K2": K,
        "E2": np.sort_complex(np.asarray(E, dtype=complex)),
        "v_min": v_min,
        "_unstable_above_design": unstable[unstable > DESIGN_SPEED],
    }


# -- nonlinear ------------------------------------------------------------------------------------


def _nonlinear(p: bikelib.BenchmarkParameters) -> Answers:
    t = np.linspace(0, 5, 51)
    run = nonlinear.simulate(p, 5.0, t, roll=0.05)
    linear = modes.free_response(p, 5.0, [0.05, 0, 0, 0], t)
    speed = nonlinear.forward_speed(p, run.x)
    start = nonlinear.simulate(p, 2.0, np.linspace(0, 1, 101), roll=0.05)
    return {
        "pitch_deg": float(np.degrees(nonlinear.pitch_angle(p, 0.0, np.radians(30.0)))),
        "roll_5s": float(run.roll[-1]),
        "roll_5s_linear": float(linear[-1, 0]),
        "speed_range": np.array([speed.min(), speed.max()]),
        "roll_1s": float(start.roll[-1]),
        "steer_1s": float(start.steer[-1]),
    }


# -- the sets -------------------------------------------------------------------------------------

_N = "number"

#: For each set: its autograded questions, and the function that computes a bicycle's answers.
SETS: dict[str, tuple[tuple[Question, ...], Callable[[bikelib.BenchmarkParameters], Answers]]] = {
    "modelling": (
        (
            Question("q1", 2, (Value("mT", rtol=1e-9), Value("xT", rtol=1e-9), Value("zT", rtol=1e-9))),
            Question(
                "q2",
                2,
                tuple(Value(n, _N, (2, 2), rtol=1e-8, atol=1e-10) for n in ("M", "C1", "K0", "K2", "K5")),
            ),
            Question("q3", 2, (Value("v_z", rtol=1e-7),)),
            Question("q4", 2, (Value("K0_steep", _N, (2, 2), rtol=1e-7), Value("ratio", rtol=1e-7))),
        ),
        _modelling,
    ),
    "stability": (
        (
            Question("q1", 2, (Value("ev5", "roots", (4,), atol=1e-6), Value("stable5", "bool"))),
            Question("q2", 2, (Value("v_weave", atol=1e-4), Value("v_capsize", atol=1e-4))),
            Question(
                "q3",
                2,
                (Value("heavy_weave", atol=1e-4), Value("heavy_capsize", atol=1e-4), Value("wider", "bool")),
            ),
            Question("q4", 2, (Value("v_d", atol=1e-6),)),
        ),
        _stability,
    ),
    "control": (
        (
            Question("q1", 2, (Value("v_unc", _N, (2,), atol=1e-4),)),
            Question("q2", 2, (Value("lost", atol=1e-4), Value("stabilizable", "bool"))),
            Question("q3", 2, (Value("K2", _N, (1, 4), rtol=1e-6), Value("E2", "roots", (4,), atol=1e-6))),
            Question("q4", 2, (Value("v_min", atol=1e-4),)),
        ),
        _control,
    ),
    "nonlinear": (
        (
            Question("q1", 2, (Value("pitch_deg", rtol=1e-6),)),
            Question("q2", 2, (Value("roll_5s", atol=1e-6), Value("roll_5s_linear", atol=1e-6))),
            Question("q3", 2, (Value("speed_range", _N, (2,), atol=1e-6),)),
            Question("q4", 2, (Value("roll_1s", atol=1e-6), Value("steer_1s", atol=1e-6))),
        ),
        _nonlinear,
    ),
}

#: The questions graded by hand, with their points: an explanation (q5) and a derivation by
#: hand on paper or as a PDF (q6). Their rubrics: ``assignments/rubrics.md``.
HAND_GRADED: dict[str, dict[str, float]] = {name: {"q5": 2, "q6": 4} for name in SETS}


def questions(name: str) -> tuple[Question, ...]:
    """The autograded questions of the set ``name``."""
    if name not in SETS:
        raise ValueError(f"set = {name!r}: must be one of {', '.join(SETS)}")
    return SETS[name][0]


def expected(name: str, student_id: str) -> Answers:
    """The answers of the student ``student_id`` to the set ``name``, computed now."""
    questions(name)
    answers = SETS[name][1](student_bicycle(student_id))
    return {k: v for k, v in answers.items() if not k.startswith("_")}
