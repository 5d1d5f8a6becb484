"""bikelib.exercises: feedback without the answer, and a registry that matches the book."""

import functools
import importlib
import inspect
import re
import types

import nbformat
import numpy as np
import pytest

from bikelib import benchmark, exercises, stable_speed_range
from bikelib.exercises import _REGISTRY, check, register_answer
from tests.conftest import ROOT, answer_modules, exercise_labels, student_edition


@pytest.fixture
def demo():
    """Two demo answers computed with bikelib, removed again after the test."""
    register_answer(
        "ex-test-weave-speed",
        lambda: stable_speed_range(benchmark()).v_weave,
        rtol=1e-3,
        hint="find where the weave eigenvalues cross the imaginary axis",
        unit="m/s",
    )
    register_answer(
        "ex-test-eigs",
        lambda: np.array([1 + 2j, 1 - 2j]),
        atol=1e-6,
        hint="solve the characteristic equation",
    )
    yield stable_speed_range(benchmark()).v_weave
    del _REGISTRY["ex-test-weave-speed"], _REGISTRY["ex-test-eigs"]


def test_right_answer_is_accepted(demo, capsys):
    feedback = check("ex-test-weave-speed", demo * (1 + 5e-4))
    assert feedback.correct is True and bool(feedback) is True
    assert capsys.readouterr().out == "", "check() returns its feedback and prints nothing"
    out = repr(feedback)
    assert out.startswith("Correct: ex-test-weave-speed = ") and "within 0.1 %" in out


def test_wrong_answer_gives_the_hint_and_never_the_value(demo, capsys):
    feedback = check("ex-test-weave-speed", 5.0)
    assert feedback.correct is False and not feedback
    out = repr(feedback)
    assert (
        out
        == str(feedback)
        == feedback.message
        == (
            "Not yet: 5 m/s for ex-test-weave-speed is off by more than 0.1 %. "
            "Hint: find where the weave eigenvalues cross the imaginary axis."
        )
    )
    digits = set(re.findall(r"\d+(?:\.\d+)?", out))
    for shown in (f"{demo:.6g}", f"{demo:.4g}", f"{demo:.3g}", f"{demo:.2f}", f"{demo:.1f}"):
        assert shown not in digits


def test_non_finite_answers_are_wrong(demo, capsys):
    assert check("ex-test-weave-speed", float("nan")).correct is False
    assert check("ex-test-weave-speed", np.inf).correct is False


def test_complex_answers(demo, capsys):
    assert check("ex-test-eigs", [1 + 2j, 1 - 2j]).correct is True
    assert check("ex-test-eigs", [1 + 2j, 1 + 2j]).correct is False


def test_bad_input_is_refused_by_name(demo):
    with pytest.raises(
        ValueError, match=r"value has shape \(2,\): the answer to ex-test-weave-speed has shape \(\)"
    ):
        check("ex-test-weave-speed", [4.3, 6.0])
    with pytest.raises(TypeError, match="value = 'four': the answer to ex-test-weave-speed is a number"):
        check("ex-test-weave-speed", "four")
    with pytest.raises(TypeError, match="value = True: the answer"):
        check("ex-test-weave-speed", True)
    with pytest.raises(ValueError, match=r"the answer to ex-test-weave-speed is real; give a real number"):
        check("ex-test-weave-speed", np.complex128(4.29 + 5j))
    with pytest.raises(TypeError, match=r"label = \['ex-test-weave-speed'\]: must be an exercise label"):
        check(["ex-test-weave-speed"], 1.0)
    with pytest.raises(ValueError, match="label = 'ex-nope': no such exercise; known: .*ex-test-weave-speed"):
        check("ex-nope", 1.0)


def test_registration_rules(demo):
    with pytest.raises(ValueError, match="label = 'weave': exercise labels start with 'ex-'"):
        register_answer("weave", lambda: 1.0, hint="h")
    with pytest.raises(ValueError, match="rtol = 0, atol = 0.0: need"):
        register_answer("ex-x", lambda: 1.0, rtol=0, hint="h")
    with pytest.raises(ValueError, match="hint = '': a wrong answer needs a hint"):
        register_answer("ex-x", lambda: 1.0, hint="")
    with pytest.raises(ValueError, match="label = 'ex-test-weave-speed': already registered by"):
        register_answer("ex-test-weave-speed", lambda: 2.0, hint="other")
    assert "ex-x" not in _REGISTRY


@functools.cache
def _answers() -> dict[str, np.ndarray]:
    """Every registered answer, computed once."""
    return {label: np.asarray(_REGISTRY[label].compute()) for label in exercises.labels()}


def _shown_forms(value: float) -> set[str]:
    """How a value could be printed (2, 3, 4 or 6 decimals, 3, 4 or 6 significant digits), where that
    shows 3 significant digits or more: an integer such as 3, or 0.08 for 0.0755, is no giveaway."""
    forms = {f"{value:.2f}", f"{value:.3f}", f"{value:.4f}", f"{value:.6f}"}
    if abs(value - round(value)) > 1e-6:
        forms |= {f"{value:.3g}", f"{value:.4g}", f"{value:.6g}"}
    return {f for f in forms if "." in f and len(f.replace(".", "").lstrip("0")) >= 3}


def _readable_text(module: types.ModuleType) -> str:
    """Docstrings and comments of a module: what `help()` and the source show a student."""
    docs = [inspect.getdoc(module) or ""]
    own = [f for _, f in inspect.getmembers(module, inspect.isfunction) if f.__module__ == module.__name__]
    docs += [inspect.getdoc(f) or "" for f in own]
    return "\n".join(docs + re.findall(r"#.*", inspect.getsource(module)))


def _revealed(value: np.ndarray, text: str, integers: bool) -> list[str]:
    """The printed forms of an answer (each part, real and imaginary) that occur in ``text`` as numbers
    of their own; ``integers``: also a whole-number answer as a bare integer (in a short text)."""
    found = []
    for x in np.ravel(value):
        for part in {abs(float(x.real)), abs(float(x.imag))} - {0.0}:
            forms = _shown_forms(part) | ({f"{part:.0f}"} if integers and part.is_integer() else set())
            found += [f for f in forms if re.search(rf"(?<![\d.]){re.escape(f)}(?!\d)", text)]
    return found


def test_the_printed_forms_are_what_a_reader_would_recognise():
    assert {"4.29", "4.292", "4.2924", "4.292383"} <= _shown_forms(4.2923825363)
    assert "0.0755" in _shown_forms(0.07552) and "0.08" not in _shown_forms(0.07552)
    assert "5" not in _shown_forms(5.0) and "5.00" in _shown_forms(5.0)
    assert _revealed(np.array(15.0), "k = 15 here", integers=True) == ["15"]
    assert _revealed(np.array(15.0), "k = 15 here", integers=False) == []
    assert _revealed(np.array([8.0, 12.0]), "(8, 12)", integers=True) == ["8", "12"]
    assert _revealed(np.array(4.2923825), "v = 4.2924 m/s, not 14.29", integers=True) == ["4.2924"]


ANSWER_MODULES = answer_modules()


def test_every_answer_is_finite_and_its_hint_does_not_give_it_away():
    for label, value in _answers().items():
        assert np.all(np.isfinite(value)), label
        assert not _revealed(value, _REGISTRY[label].hint, integers=True), (label, _REGISTRY[label].hint)


def test_answers_live_in_the_chapter_modules():
    assert ANSWER_MODULES == [
        f"bikelib.exercises.{part}" for part in ("balance", "control", "modelling", "nonlinear", "stability")
    ]


@pytest.mark.parametrize("module_name", ANSWER_MODULES)
def test_docstrings_and_comments_do_not_reveal_the_answers(module_name):
    """No answer appears in its module's docstrings or comments, in any of the usual printed forms
    (whole numbers aside: a docstring may well say 5 m/s of something else)."""
    text = _readable_text(importlib.import_module(module_name))
    for label, value in _answers().items():
        if _REGISTRY[label].compute.__module__ == module_name:
            assert not _revealed(value, text, integers=False), label


@pytest.mark.parametrize("module_name", ANSWER_MODULES)
def test_no_doctest_of_an_answer_shows_a_number(module_name):
    """The examples of the answers' functions print True, False, a shape or check's refusal, never a
    value: not even a whole-number answer as a shape."""
    truth_or_shape = (
        r"True|False|\((\d+|True|False)(, (\d+|True|False))*,?\)|\(\(\d+(, \d+)*,?\), (True|False)\)"
    )
    for label, value in _answers().items():
        compute = _REGISTRY[label].compute
        if compute.__module__ != module_name:
            continue
        outputs = re.findall(r">>> .*\n(?!>>>)(.+)", inspect.getdoc(compute) or "")
        assert outputs, f"{label}: {compute.__name__} has no example"
        for out in outputs:
            refusal = re.fullmatch(r"Not yet: .* is off by \.\.\. Hint: \.\.\.", out)
            assert refusal or re.fullmatch(truth_or_shape, out), (label, out)
            assert refusal or not _revealed(value, out, integers=True), (label, out)


# -- the registry and the book agree ---------------------------------------------------
@functools.cache
def _book() -> tuple[set[str], str]:
    """Exercise labels of the book, and the source of every solution cell."""
    se = student_edition()
    labels, solutions = set(), []
    for rel in se.book_files(ROOT):
        if rel.suffix == ".ipynb":
            nb = nbformat.read(ROOT / rel, as_version=4)
            for cell in nb.cells:
                if cell.cell_type == "markdown":
                    labels.update(exercise_labels(cell.source))
            solutions += [nb.cells[i].source for i in se.solution_cells(nb)]
        elif rel.suffix == ".md":
            text = (ROOT / rel).read_text()
            labels.update(exercise_labels(text))
            solutions += se.strip_markdown(text)[1]
    return labels, "\n".join(solutions)


def test_registered_labels_are_exercises_of_the_book():
    labels, _ = _book()
    missing = set(exercises.labels()) - labels
    assert not missing, f"answers registered for exercises not in the book: {sorted(missing)}"


def test_every_registered_answer_is_asserted_by_its_worked_solution():
    """The solution's own value passes check(): registry and solution agree."""
    _, solutions = _book()
    asserted = set(re.findall(r"assert\s+(?:\w+\.)*check\(\s*[\"'](ex-[\w-]+)[\"']", solutions))
    unasserted = set(exercises.labels()) - asserted
    assert not unasserted, f"no solution cell asserts check(...) for {sorted(unasserted)}"
    unknown = asserted - set(exercises.labels())
    assert not unknown, f"solutions check exercises with no registered answer: {sorted(unknown)}"
