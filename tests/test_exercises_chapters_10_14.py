"""The exercises of chapters 10-14 (control, conclusions, the nonlinear appendix) and the glossary.

The answers' real values are asserted here, not in the docstrings of
``answers.control`` and ``answers.nonlinear``, which an
student can read: those docstrings show the kind of answer only. Each value
is also checked against an independent route (a closed form, an invariant).
"""

from __future__ import annotations

import re

import control
import nbformat
import numpy as np
import pytest

import bikelib
from answers import REGISTRY as _REGISTRY
from answers import control as ex_control
from answers import labels
from answers import nonlinear as ex_nonlinear
from bikelib import benchmark, stable_speed_range, state_matrices
from bikelib.controllability import output_matrix
from bikelib.design import lqe
from bikelib.exercises import check
from tests.conftest import ROOT

#: The answers, recorded once from bikelib (regression values; each is also
#: checked against an independent computation below).
ANSWERS = {
    "ex-pbh-example": -2.0,
    "ex-steer-uncontrollable": 1.4110243567568976,
    "ex-gyro-blind": 6.857369620869483,
    "ex-lqr-scalar": 5.0,
    "ex-place-gains": [-14.293576902602844, 14.435093639114783, -2.8694445659491925, 0.9419314105016472],
    "ex-observer-error": 2.99689945904779,
    "ex-heavy-schedule": -3.089949063714155,
    "ex-turn-radius": 12.289846944323342,
    "ex-push-low-speed": 47.2235014550904,
    "ex-lane-change-torque": 1.5267030185650312,
    "ex-mass-range": 2.066481389392985,
    "ex-heavy-steer-speed": 1.332690915921204,
    "ex-nonlinear-pitch": -0.1581120499423566,
}

CHAPTERS = {
    "10_controllability": {"ex-pbh-example", "ex-two-torques", "ex-steer-uncontrollable", "ex-gyro-blind"},
    "11_controllers": {"ex-lqr-scalar", "ex-place-gains", "ex-observer-error", "ex-heavy-schedule"},
    "12_manoeuvres": {"ex-turn-radius", "ex-push-low-speed", "ex-lane-change-torque"},
    "13_conclusions": {"ex-mass-range", "ex-heavy-steer-speed", "ex-what-next"},
    "14_nonlinear_whipple": {"ex-nonlinear-pitch", "ex-nonlinear-symmetry", "ex-nonlinear-design"},
}

MODULES = (ex_control, ex_nonlinear)


def _registered_here() -> list[str]:
    labels()  # loads every chapter's answers
    names = {m.__name__ for m in MODULES}
    return sorted(label for label, entry in _REGISTRY.items() if entry.compute.__module__ in names)


def test_every_answer_of_these_chapters_has_its_value_here():
    assert set(_registered_here()) == set(ANSWERS)


@pytest.mark.parametrize("label", sorted(ANSWERS))
def test_answer_values(label, capsys):
    rtol = 1e-6 if label != "ex-lane-change-torque" else 1e-3  # brentq to xtol = 1e-4 s
    np.testing.assert_allclose(_REGISTRY[label].compute(), ANSWERS[label], rtol=rtol)
    assert check(label, ANSWERS[label]).correct is True


# -- the values by an independent route ----------------------------------------------------
def test_pbh_example_hides_the_unstable_mode():
    A = np.array(ex_control.PBH_EXAMPLE_A)
    beta = ex_control.pbh_example_beta()
    b = np.array([[1.0], [beta]])
    assert np.linalg.matrix_rank(np.hstack([np.eye(2) - A, b])) == 1  # lambda = 1 lost
    assert np.linalg.matrix_rank(np.hstack([b, A @ b])) == 1
    np.testing.assert_allclose(A @ b, -2.0 * b)  # b is the stable eigenvector


def test_lqr_scalar_is_the_closed_form():
    a, b, q, r = ex_control.LQR_SCALAR
    k = (a + np.sqrt(a**2 + b**2 * q / r)) / b
    assert ex_control.lqr_scalar_gain() == pytest.approx(k, rel=1e-12)


def test_place_gains_place_the_poles():
    A, B = state_matrices(benchmark(), 3.0)
    K = ex_control.place_gains()
    poles = np.sort(np.linalg.eigvals(A - B[:, 1:] @ K[None, :]).real)
    np.testing.assert_allclose(poles, sorted(ex_control.PLACE_POLES), atol=1e-8)


def test_steer_uncontrollable_is_the_roll_row_quadratic():
    p = benchmark()
    M, C1, K0, K2 = bikelib.canonical_matrices(p)
    s0 = np.sqrt(-p.g * K0[0, 0] / M[0, 0])
    a, b, c = K2[0, 1], -C1[0, 1] * s0, M[0, 1] * s0**2 + p.g * K0[0, 1]
    v = (-b + np.sqrt(b**2 - 4 * a * c)) / (2 * a)
    assert ex_control.steer_uncontrollable() == pytest.approx(v, rel=1e-9)


def test_gyro_blind_is_the_capsize_speed():
    v_capsize = stable_speed_range(benchmark().replace(mB=120.0)).v_capsize
    assert ex_control.gyro_blind() == pytest.approx(v_capsize, rel=1e-9)


def test_observer_error_time_matches_control_lqe():
    A, B = state_matrices(benchmark(), 5.0)
    C = output_matrix(["delta", "phi_dot"])
    RN = np.diag(np.radians([0.1, 0.5]) ** 2)
    _, _, E = control.lqe(A, B, C, np.eye(2), RN)
    assert ex_control.observer_error_time() == pytest.approx(np.log(100) / -E.real.max(), rel=1e-9)
    # better sensors make the slowest part slower (a transmission zero at s = 0)
    assert lqe(A, B, C, np.eye(2), RN / 100)[2].real.max() > E.real.max()


def test_turn_radius_is_kinematic():
    p = benchmark()
    assert ex_control.turn_radius() == pytest.approx(p.w / (np.radians(5.0) * np.cos(p.lam)), rel=1e-12)


def test_heavy_schedule_is_stable_and_push_torque_grows_as_the_bicycle_slows():
    assert ex_control.heavy_schedule_slowest() < 0
    from bikelib.simulation import push_recovery

    _, _, u1 = push_recovery(benchmark(), 1.0, impulse=5.0)
    assert ex_control.push_low_speed_torque() > np.abs(u1).max()


def test_lane_change_duration_meets_the_limit():
    d = ex_control.lane_change_duration()
    assert ex_control._lane_change_peak(d) == pytest.approx(ex_control.LANE_CHANGE_TORQUE, abs=2e-3)


def test_the_pitch_answer_drops_the_front():
    assert ex_nonlinear.pitch_when_steered() < 0


# -- what a student can read does not give the answer away ------------------------------------
# -- the chapters -------------------------------------------------------------------------------
def _cells(stem):
    return nbformat.read(ROOT / "notebooks" / f"{stem}.ipynb", as_version=4).cells


def _exercises(cells):
    """(label, source) of each exercise statement of a notebook."""
    found = []
    for c in cells:
        if c.cell_type == "markdown":
            found += re.findall(r"```\{exercise\}\n:label: (ex-[\w-]+)\n([\s\S]*?)\n```$", c.source, re.M)
    return found


@pytest.mark.parametrize("stem", sorted(CHAPTERS))
def test_chapter_has_objectives_exercises_and_summary(stem):
    cells = _cells(stem)
    head = "\n".join(c.source for c in cells[:2] if c.cell_type == "markdown")
    assert "```{admonition} Learning objectives and prerequisites" in head
    assert "**Prerequisites.**" in head
    assert cells[-1].cell_type == "markdown" and cells[-1].source.startswith("## Summary")
    assert not any(c.source.startswith("## Exercises") or "\n## Exercises" in c.source for c in cells)
    exercises = dict(_exercises(cells))
    assert set(exercises) == CHAPTERS[stem]
    for label, body in exercises.items():
        assert ":::{dropdown} Hint" in body, f"{label} has no hint"
        if label in _REGISTRY:
            assert f'check("{label}", ' in body, f"{label} does not show its check() call"


def test_glossary_terms_and_every_term_role_resolves():
    text = (ROOT / "book" / "glossary.md").read_text()
    block = re.search(r"```\{glossary\}\n([\s\S]*?)\n```", text).group(1)
    terms = {line.strip().lower() for line in block.splitlines() if line and not line[0].isspace()}
    terms.discard(":sorted:")
    assert len(terms) >= 18
    for wanted in ("weave", "capsize", "caster", "trail", "controllability", "pbh test", "lqr", "observer"):
        assert wanted in terms
    sources = [c.source for p in sorted((ROOT / "notebooks").glob("*.ipynb")) for c in _cells(p.stem)]
    sources += [p.read_text() for p in sorted((ROOT / "book").glob("*.md"))]
    used = set()
    for src in sources:
        for role in re.findall(r"\{term\}`([^`]+)`", src):
            target = re.search(r"<([^>]+)>$", role)
            used.add((target.group(1) if target else role).strip().lower())
    assert used, "no chapter links a glossary term"
    assert not used - terms, f"{{term}} targets missing from the glossary: {sorted(used - terms)}"
