"""bikelib.exercises: feedback without the answer; the key (answers/) matches the book and the shipped digests."""

import functools
import importlib
import inspect
import json
import re
import types

import nbformat
import numpy as np
import pytest

import answers
from bikelib import benchmark, exercises, stable_speed_range
from bikelib.exercises import check, encode_answer
from tests.conftest import ROOT, answer_modules, exercise_labels, revealed, shown_forms, student_edition


@pytest.fixture
def demo():
    """Two demo answers computed with bikelib, encoded as the book's are: ``(weave speed, table)``."""
    v_weave = stable_speed_range(benchmark()).v_weave
    table = {
        "ex-test-weave-speed": encode_answer(
            "ex-test-weave-speed",
            v_weave,
            rtol=1e-3,
            hint="find where the weave eigenvalues cross the imaginary axis",
            unit="m/s",
        ),
        "ex-test-eigs": encode_answer(
            "ex-test-eigs",
            np.array([1 + 2j, 1 - 2j]),
            rtol=0,
            atol=1e-6,
            hint="solve the characteristic equation",
        ),
    }
    return v_weave, table


def test_right_answer_is_accepted(demo, capsys):
    v_weave, table = demo
    feedback = check("ex-test-weave-speed", v_weave * (1 + 5e-4), table=table)
    assert feedback.correct is True and bool(feedback) is True
    assert capsys.readouterr().out == "", "check() returns its feedback and prints nothing"
    out = repr(feedback)
    assert out.startswith("Correct: ex-test-weave-speed = ") and "within 0.1 %" in out


@pytest.mark.parametrize("sign", [1, -1])
def test_the_tolerance_holds_to_a_fifth_of_it(demo, sign):
    """Within the tolerance always right; beyond 1.2 times it, always wrong (the grid's cells are at
    most a fifth of the tolerance), on both sides, for real and complex answers."""
    v_weave, table = demo
    tol = 1e-3 * v_weave
    for f in np.linspace(0, 0.999, 41):
        assert check("ex-test-weave-speed", v_weave + sign * f * tol, table=table).correct, f
    for f in np.linspace(1.2, 50, 41):
        assert not check("ex-test-weave-speed", v_weave + sign * f * tol, table=table).correct, f
    assert check("ex-test-eigs", [1 + 2j + sign * 9e-7, 1 - 2j - 9e-7j], table=table).correct
    assert not check("ex-test-eigs", [1 + 2j, 1 - 2j + sign * 1.3e-6j], table=table).correct


def test_the_encoded_answer_does_not_hold_the_answer(demo):
    v_weave, table = demo
    text = json.dumps(table)
    assert not revealed(np.array(v_weave), text, integers=False)
    assert not re.search(r"4\.29", text)


def test_a_kernel_that_lies_does_not_fool_check(demo, monkeypatch):
    """check() compares digests of plain floats: replacing NumPy's comparisons, abs, or handing in a
    float whose comparisons always say yes changes nothing."""
    v_weave, table = demo

    class Yes(float):
        def __eq__(self, other):
            return True

        __le__ = __ge__ = __lt__ = __gt__ = __eq__
        __hash__ = float.__hash__

        def __abs__(self):
            return Yes(0.0)

        def __sub__(self, other):
            return Yes(0.0)

        __rsub__ = __sub__

    for name in ("allclose", "isclose", "all", "array_equal"):
        monkeypatch.setattr(np, name, lambda *a, **k: True)
    monkeypatch.setattr("builtins.abs", lambda x: 0.0)
    assert not check("ex-test-weave-speed", Yes(1.0), table=table).correct
    assert not check("ex-test-weave-speed", 1.0, table=table).correct
    assert check("ex-test-weave-speed", v_weave, table=table).correct


def test_wrong_answer_gives_the_hint_and_never_the_value(demo, capsys):
    v_weave, table = demo
    feedback = check("ex-test-weave-speed", 5.0, table=table)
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
    for shown in (f"{v_weave:.6g}", f"{v_weave:.4g}", f"{v_weave:.3g}", f"{v_weave:.2f}", f"{v_weave:.1f}"):
        assert shown not in digits


def test_non_finite_answers_are_wrong(demo):
    _, table = demo
    assert check("ex-test-weave-speed", float("nan"), table=table).correct is False
    assert check("ex-test-weave-speed", np.inf, table=table).correct is False
    assert check("ex-test-weave-speed", 1e308, table=table).correct is False


def test_complex_answers(demo):
    _, table = demo
    assert check("ex-test-eigs", [1 + 2j, 1 - 2j], table=table).correct is True
    assert check("ex-test-eigs", [1 + 2j, 1 + 2j], table=table).correct is False


def test_bad_input_is_refused_by_name(demo):
    _, table = demo
    with pytest.raises(
        ValueError, match=r"value has shape \(2,\): the answer to ex-test-weave-speed has shape \(\)"
    ):
        check("ex-test-weave-speed", [4.3, 6.0], table=table)
    with pytest.raises(TypeError, match="value = 'four': the answer to ex-test-weave-speed is a number"):
        check("ex-test-weave-speed", "four", table=table)
    with pytest.raises(TypeError, match="value = True: the answer"):
        check("ex-test-weave-speed", True, table=table)
    with pytest.raises(ValueError, match=r"the answer to ex-test-weave-speed is real; give a real number"):
        check("ex-test-weave-speed", np.complex128(4.29 + 5j), table=table)
    with pytest.raises(TypeError, match=r"label = \['ex-test-weave-speed'\]: must be an exercise label"):
        check(["ex-test-weave-speed"], 1.0, table=table)
    with pytest.raises(ValueError, match="label = 'ex-nope': no such exercise; known: .*ex-test-weave-speed"):
        check("ex-nope", 1.0, table=table)
    with pytest.raises(TypeError, match=r"value = 'xxxxx.*\.\.\.: the answer") as refused:
        check("ex-test-weave-speed", "x" * 10**7, table=table)
    assert len(str(refused.value)) < 200, "a huge value is shortened in the message"


def test_registration_rules():
    with pytest.raises(ValueError, match="label = 'weave': exercise labels start with 'ex-'"):
        answers.answer("weave", hint="h")
    with pytest.raises(ValueError, match="rtol = 0, atol = 0.0: need"):
        answers.answer("ex-x", rtol=0, hint="h")
    with pytest.raises(ValueError, match="hint = '': a wrong answer needs a hint"):
        answers.answer("ex-x", hint="")
    label = answers.labels()[0]
    with pytest.raises(ValueError, match=f"label = '{label}': already registered by"):
        answers.answer(label, hint="other")(lambda: 2.0)
    assert "ex-x" not in answers.REGISTRY
    with pytest.raises(ValueError, match="number 0 of ex-x has a tolerance of 0"):
        encode_answer("ex-x", [0.0, 1.0], rtol=1e-3, hint="h")
    with pytest.raises(ValueError, match="number 1 of ex-x is not finite"):
        encode_answer("ex-x", [1.0, np.nan], rtol=1e-3, hint="h")


@functools.cache
def _answers() -> dict[str, np.ndarray]:
    """Every registered answer, computed once."""
    return {label: np.asarray(answers.compute(label)) for label in answers.labels()}


def _readable_text(module: types.ModuleType) -> str:
    """Docstrings and comments of a module: what `help()` and the source show a student."""
    docs = [inspect.getdoc(module) or ""]
    own = [f for _, f in inspect.getmembers(module, inspect.isfunction) if f.__module__ == module.__name__]
    docs += [inspect.getdoc(f) or "" for f in own]
    return "\n".join(docs + re.findall(r"#.*", inspect.getsource(module)))


def test_the_printed_forms_are_what_a_reader_would_recognise():
    assert {"4.29", "4.292", "4.2924", "4.292383"} <= shown_forms(4.2923825363)
    assert "0.0755" in shown_forms(0.07552) and "0.08" not in shown_forms(0.07552)
    assert "5" not in shown_forms(5.0) and "5.00" in shown_forms(5.0)
    assert revealed(np.array(15.0), "k = 15 here", integers=True) == ["15"]
    assert revealed(np.array(15.0), "k = 15 here", integers=False) == []
    assert revealed(np.array([8.0, 12.0]), "(8, 12)", integers=True) == ["8", "12"]
    assert revealed(np.array(4.2923825), "v = 4.2924 m/s, not 14.29", integers=True) == ["4.2924"]


ANSWER_MODULES = answer_modules()


def test_every_answer_is_finite_and_its_hint_does_not_give_it_away():
    for label, value in _answers().items():
        assert np.all(np.isfinite(value)), label
        assert not revealed(value, answers.REGISTRY[label].hint, integers=True), (
            label,
            answers.REGISTRY[label].hint,
        )


def test_answers_live_in_the_chapter_modules():
    assert ANSWER_MODULES == [
        f"answers.{part}" for part in ("balance", "control", "modelling", "nonlinear", "stability")
    ]


@pytest.mark.parametrize("module_name", ANSWER_MODULES)
def test_docstrings_and_comments_do_not_reveal_the_answers(module_name):
    """No answer appears in its module's docstrings or comments, in any of the usual printed forms
    (whole numbers aside: a docstring may well say 5 m/s of something else)."""
    text = _readable_text(importlib.import_module(module_name))
    for label, value in _answers().items():
        if answers.REGISTRY[label].compute.__module__ == module_name:
            assert not revealed(value, text, integers=False), label


@pytest.mark.parametrize("module_name", ANSWER_MODULES)
def test_no_doctest_of_an_answer_shows_a_number(module_name):
    """The examples of the answers' functions print True, False, a shape or check's refusal, never a
    value: not even a whole-number answer as a shape."""
    truth_or_shape = (
        r"True|False|\((\d+|True|False)(, (\d+|True|False))*,?\)|\(\(\d+(, \d+)*,?\), (True|False)\)"
    )
    for label, value in _answers().items():
        compute = answers.REGISTRY[label].compute
        if compute.__module__ != module_name:
            continue
        outputs = re.findall(r">>> .*\n(?!>>>)(.+)", inspect.getdoc(compute) or "")
        assert outputs, f"{label}: {compute.__name__} has no example"
        for out in outputs:
            refusal = re.fullmatch(r"Not yet: .* is off by \.\.\. Hint: \.\.\.", out)
            assert refusal or re.fullmatch(truth_or_shape, out), (label, out)
            assert refusal or not revealed(value, out, integers=True), (label, out)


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


@pytest.mark.slow  # a few seconds: make test runs it, make check does not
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


def test_the_shipped_answers_are_those_of_the_key():
    """bikelib/exercises/answers.json is what ``python -m answers`` writes now (else: run it), every
    computed answer passes check(), and the file shows none of them in any printed form."""
    shipped = json.loads(answers.ANSWERS_PATH.read_text(encoding="utf-8"))
    assert sorted(shipped) == answers.labels() == exercises.labels()
    text = answers.ANSWERS_PATH.read_text(encoding="utf-8")
    for label, value in _answers().items():
        assert shipped[label] == answers.encoded(label, value), f"{label}: run python -m answers"
        assert check(label, value).correct, label
        assert not revealed(value, text, integers=False), label
