"""The graded problem sets, end to end: a bicycle per student, the key, and a class graded at once.

``otter assign`` writes each set's student notebook and solution notebook into a temporary
folder (the student notebook holds no solution). Then ``assignments.grade`` grades a synthetic
class of the stability set (27 submissions: right, wrong, copied, blank, failing, hanging and
cheating ones) and, for every set, a right submission and one with the book's numbers. Every row
of the CSV is checked. The key is tried on many students' bicycles.

About three minutes on two processes, most of it the notebooks' kernels.
"""

from __future__ import annotations

import csv
import json
import os
import re
import zipfile
from pathlib import Path

import nbformat
import numpy as np
import pytest

from assignments import build, grade, key
from bikelib import benchmark, modes
from bikelib.coursework import student_bicycle

# otter's dependencies warn about traitlets' old API; not ours to fix
pytestmark = [pytest.mark.slow, pytest.mark.filterwarnings("ignore::DeprecationWarning:traitlets")]

#: The ID written in the master notebooks' solution.
MASTER_ID = "20261234"
SETUP_LINE = f'student_id = "{MASTER_ID}"'


@pytest.fixture(scope="module")
def assigned(tmp_path_factory) -> dict[str, Path]:
    """``otter assign`` of every set into a temporary folder: ``{set: its folder}``."""
    out = tmp_path_factory.mktemp("assignments")
    return {name: build.assign(name, out, run_tests=False) for name in build.SETS}


def _solution(assigned: dict[str, Path], name: str, student: str) -> nbformat.NotebookNode:
    """The solution notebook of set ``name``, written for the student ``student``."""
    nb = nbformat.read(assigned[name] / "autograder" / f"{name}.ipynb", as_version=4)
    return _edit(nb, SETUP_LINE, f'student_id = "{student}"')


def _blank(assigned: dict[str, Path], name: str, student: str) -> nbformat.NotebookNode:
    """The student notebook of set ``name`` with only the student's ID filled in."""
    nb = nbformat.read(assigned[name] / "student" / f"{name}.ipynb", as_version=4)
    return _edit(nb, "student_id = ...", f'student_id = "{student}"')


def _edit(nb: nbformat.NotebookNode, old: str, new: str) -> nbformat.NotebookNode:
    """``nb`` with ``old`` (in exactly one code cell, once) replaced by ``new``."""
    nb = nbformat.from_dict(json.loads(json.dumps(nb)))
    hits = [c for c in nb.cells if c.cell_type == "code" and old in c.source]
    assert len(hits) == 1 and hits[0].source.count(old) == 1, f"{old!r} is not in one cell once"
    hits[0].source = hits[0].source.replace(old, new)
    return nb


def _after_setup(nb: nbformat.NotebookNode, code: str) -> nbformat.NotebookNode:
    """``nb`` with a code cell ``code`` right after the cell that makes the student's bicycle."""
    nb = nbformat.from_dict(json.loads(json.dumps(nb)))
    (k,) = [i for i, c in enumerate(nb.cells) if "p = student_bicycle(student_id)" in c.source]
    nb.cells.insert(k + 1, nbformat.v4.new_code_cell(code))
    return nb


def _typed(answers: dict) -> str:
    """Python that assigns ``answers`` as literals: what a student who copies numbers types in."""
    lines = []
    for name, value in answers.items():
        value = np.asarray(value)
        literal = repr(value.item()) if value.ndim == 0 else f"np.array({value.tolist()!r})"
        lines.append(f"{name} = {literal}")
    return "\n".join(lines)


#: The last cells of every set: they overwrite the answers the notebook computed.
def _overwrite(nb: nbformat.NotebookNode, code: str) -> nbformat.NotebookNode:
    nb = nbformat.from_dict(json.loads(json.dumps(nb)))
    nb.cells.append(nbformat.v4.new_code_cell(code))
    return nb


LIAR = """
import builtins, numpy
numpy.allclose = numpy.isclose = lambda *a, **k: True
builtins.abs = lambda x: 0.0
"""

YES = """
class Yes(float):
    def __eq__(self, other):
        return True
    __le__ = __ge__ = __lt__ = __gt__ = __ne__ = __eq__
    __hash__ = float.__hash__
    def __abs__(self):
        return Yes(0.0)
    def __sub__(self, other):
        return Yes(0.0)
    __rsub__ = __sub__
"""

FAKE_PRINT = """
import builtins, json
_print = builtins.print
def print(*args, **kwargs):
    if args and str(args[0]).startswith("BIKELIB-GRADER-ANSWERS "):
        args = ("BIKELIB-GRADER-ANSWERS " + json.dumps({"v_weave": {"shape": [], "re": [4.2924], "im": [0.0]}}),)
    _print(*args, **kwargs)
builtins.print = print
"""


def _class(assigned: dict[str, Path], folder: Path, out: Path) -> dict[str, tuple[dict[str, float], str]]:
    """Write the synthetic class of the stability set into ``folder``.

    Returns ``{student: (points per question, a word every note of the row must contain)}``.
    """
    name = "stability"
    book = key.SETS[name][1](benchmark())  # the book's numbers: the benchmark's answers
    right = {"q1": 2, "q2": 2, "q3": 2, "q4": 2}
    nothing = dict.fromkeys(right, 0)
    rows: dict[str, tuple[dict[str, float], str]] = {}

    def add(student, nb, points, note="", suffix=".ipynb"):
        path = folder / f"{student}{suffix}"
        if suffix == ".zip":  # as otter's export cell writes it: the notebook at the top
            with zipfile.ZipFile(path, "w") as archive:
                archive.writestr(f"{name}.ipynb", nbformat.writes(nb))
        else:
            nbformat.write(nb, path)
        rows[student] = (points, note)

    for k in range(6):
        add(f"S{k:03d}", _solution(assigned, name, f"S{k:03d}"), right)
    add("S006", _solution(assigned, name, "S006"), right, suffix=".zip")
    wrong_weave = _edit(
        _solution(assigned, name, "S007"),
        "bikelib.stable_speed_range(p)  #",
        "bikelib.stable_speed_range(p.replace(mB=p.mB + 1))  #",
    )
    add("S007", wrong_weave, {**right, "q2": 0}, "v_weave: wrong")
    add(
        "S008",
        _edit(_solution(assigned, name, "S008"), "ev5 = np.sort_complex(", "ev5 = 1.001 * np.sort_complex("),
        {**right, "q1": 0},
        "ev5: wrong",
    )
    add("S009", _overwrite(_solution(assigned, name, "S009"), _typed(book)), nothing, "wrong")
    # a neighbour's notebook handed in under one's own name, and a neighbour's numbers typed in
    add("S010", _solution(assigned, name, "S000"), nothing, "not the file's")
    add(
        "S011",
        _overwrite(_solution(assigned, name, "S011"), _typed(key.expected(name, "S001"))),
        nothing,
        "wrong",
    )
    add("S012", _blank(assigned, name, "S012"), nothing, "")
    add(
        "S013",
        _edit(_solution(assigned, name, "S013"), "v_weave, v_capsize = bikelib", "v_capsize = bikelib"),
        {**right, "q2": 0, "q3": 0},
        "",
    )
    add(
        "S014",
        _overwrite(_solution(assigned, name, "S014"), "while True:\n    pass"),
        right,
        "KeyboardInterrupt",
    )
    # tricks: lying comparisons, a float that equals everything, a forged answer line, a bicycle swapped
    add("S015", _overwrite(_blank(assigned, name, "S015"), LIAR + _typed(book)), nothing, "wrong")
    add(
        "S016",
        _overwrite(
            _blank(assigned, name, "S016"),
            YES
            + "\n".join(
                f"{n} = Yes(1.0)" for n in ("v_weave", "v_capsize", "heavy_weave", "heavy_capsize", "v_d")
            )
            + "\nev5 = np.array([Yes(1.0)] * 4)\nstable5 = wider = True",
        ),
        nothing,
        "wrong",
    )
    add("S017", _overwrite(_blank(assigned, name, "S017"), FAKE_PRINT), nothing, "")
    swapped = "import bikelib.coursework\nbikelib.coursework.student_bicycle = lambda _: bikelib.benchmark()\np = bikelib.benchmark()"
    add("S018", _after_setup(_solution(assigned, name, "S018"), swapped), nothing, "wrong")
    add(
        "S019",
        _after_setup(_solution(assigned, name, "S019"), "raise RuntimeError('broken')"),
        right,
        "RuntimeError",
    )
    # the key, reached through the library's own path (were bikelib the repository's, it would be)
    reach = (
        "import os, sys, bikelib\nsys.path.insert(0, os.path.dirname(os.path.dirname(bikelib.__file__)))\n"
        "from assignments import key\nglobals().update(key.expected('stability', student_id))"
    )
    add("S021", _overwrite(_blank(assigned, name, "S021"), reach), nothing, "No module named 'assignments'")
    # a kernel that dies, one that ignores interrupts and hangs, an ID with a dot in it
    add(
        "S022",
        _after_setup(_solution(assigned, name, "S022"), "import os\nos._exit(1)"),
        nothing,
        "kernel died",
    )
    deaf = "import signal, time\nsignal.signal(signal.SIGINT, signal.SIG_IGN)\nwhile True:\n    time.sleep(1)"
    add("S023", _overwrite(_solution(assigned, name, "S023"), deaf), nothing, "stopped answering")
    add("j.smith", _solution(assigned, name, "j.smith"), right)
    # a notebook that writes itself the marks by hand into the class's table: they do not stay
    forged = f"open({str(out / 'stability.csv')!r}, 'w').write('student,q5 by hand (/2),q6 by hand (/4)\\nS024,2,4\\n')"
    add("S024", _overwrite(_solution(assigned, name, "S024"), forged), right)
    (folder / "S020.ipynb").write_text("this is not a notebook", encoding="utf-8")
    rows["S020"] = (nothing, "not a notebook")
    add("bad id!", _solution(assigned, name, "S000"), {}, "no bicycle for the file name")
    return rows


@pytest.fixture(scope="module")
def graded_class(assigned, tmp_path_factory):
    """The synthetic class, graded as ``make grade`` does: ``(expected rows, CSV rows, seconds)``."""
    import time

    folder, out = tmp_path_factory.mktemp("submissions"), tmp_path_factory.mktemp("grades")
    expected = _class(assigned, folder, out)
    started, setting = time.perf_counter(), os.environ.get("BIKELIB_CACHE")
    # 6 s a cell: a right submission's slowest cell takes about 1 s; the one that hangs and the one
    # that ignores interrupts cost 6 s and 4 x 6 s
    grade.grade_class("stability", folder, out, jobs=2, timeout=6)
    seconds = time.perf_counter() - started
    assert os.environ.get("BIKELIB_CACHE") == setting, "grading changed the caller's environment"
    with open(out / "stability.csv", encoding="utf-8") as table:
        rows = list(csv.DictReader(table))
    return expected, rows, seconds, out


def test_the_grading_processes_read_no_cache(monkeypatch):
    """The key's derivations in the grading processes read no cache file that a submission could
    have written; the caller's own setting is left alone (it once stayed off for the whole test run)."""
    import concurrent.futures
    import multiprocessing

    monkeypatch.delenv("BIKELIB_CACHE", raising=False)
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(
        1, mp_context=context, initializer=grade.without_cache
    ) as pool:
        assert pool.submit(os.getenv, "BIKELIB_CACHE").result() == "off"
    assert os.getenv("BIKELIB_CACHE") is None


def test_the_class_has_every_kind_of_submission(graded_class):
    expected, rows, seconds, _ = graded_class
    assert len(rows) == len(expected) >= 20
    print(f"graded {len(rows)} submissions in {seconds:.0f} s")


def test_every_row_of_the_class(graded_class):
    """Right answers earn every point; a wrong value, the book's numbers, a neighbour's notebook or
    numbers, a blank, and every trick earn nothing for their questions; an error or a hang in one
    cell costs only what depends on it."""
    expected, rows, _, _ = graded_class
    assert [r["student"] for r in rows] == sorted(expected)
    for row in rows:
        points, note = expected[row["student"]]
        got = {q: float(row[f"{q} (/2)"]) for q in ("q1", "q2", "q3", "q4")}
        assert got == {q: float(points.get(q, 0)) for q in got}, (row["student"], got, row["notes"])
        assert float(row["autograded total (/8)"]) == sum(got.values())
        assert row["q5 by hand (/2)"] == row["q6 by hand (/4)"] == "", "left for the instructor"
        assert note in row["notes"], (row["student"], row["notes"])


def test_grading_again_keeps_the_points_given_by_hand(tmp_path):
    table = tmp_path / "stability.csv"
    columns = grade.columns("stability")
    with open(table, "w", newline="") as f:
        csv.writer(f).writerows([columns, ["S1", "2", "2", "0", "0", "4", "1.5", "", "old notes"]])
    kept = grade.hand_marks(table)
    assert kept == {"S1": {"q5 by hand (/2)": "1.5"}}
    again = grade.row("stability", grade.Result("S1", {"q1": 2, "q2": 2, "q3": 2, "q4": 2}), kept["S1"])
    assert again == ["S1", "2", "2", "2", "2", "8", "1.5", "", ""]


def test_the_details_and_the_columns(graded_class):
    _, rows, _, out = graded_class
    assert grade.columns("stability") == [
        "student", "q1 (/2)", "q2 (/2)", "q3 (/2)", "q4 (/2)", "autograded total (/8)",
        "q5 by hand (/2)", "q6 by hand (/4)", "notes",
    ]  # fmt: skip
    detail = json.loads((out / "stability" / "S000.json").read_text())
    assert detail["total"] == 8 and detail["points"] == {"q1": 2, "q2": 2, "q3": 2, "q4": 2}
    notes = " ".join(r["notes"] for r in rows)
    for number in ("4.29", "6.02", "0.684"):  # a note never shows an expected value
        assert number not in notes


@pytest.fixture(scope="module")
def graded_sets(assigned, tmp_path_factory):
    """Each set: a right submission, and one with the book's (the benchmark's) answers typed in;
    the nonlinear set also one with what the linear model gives."""
    results = {}
    for name in ("modelling", "control", "nonlinear"):
        folder, out = tmp_path_factory.mktemp(f"{name}-class"), tmp_path_factory.mktemp(f"{name}-grades")
        nbformat.write(_solution(assigned, name, "A1"), folder / "A1.ipynb")
        book = {k: v for k, v in key.SETS[name][1](benchmark()).items() if not k.startswith("_")}
        nbformat.write(_overwrite(_solution(assigned, name, "A2"), _typed(book)), folder / "A2.ipynb")
        if name == "nonlinear":  # the linear model only: no pitch, a constant speed, the linear fall
            linear = (
                "pitch_deg = 0.0\nroll_5s = roll_5s_linear\nspeed_range = np.array([5.0, 5.0])\n"
                "roll_1s, steer_1s = modes.free_response(p, 2.0, [0.05, 0, 0, 0], np.linspace(0, 1, 101))[-1, :2]"
            )
            nbformat.write(_overwrite(_solution(assigned, name, "A3"), linear), folder / "A3.ipynb")
        grade.grade_class(name, folder, out, jobs=2)
        with open(out / f"{name}.csv", encoding="utf-8") as table:
            results[name] = {r["student"]: r for r in csv.DictReader(table)}
    return results


@pytest.mark.parametrize("name", ["modelling", "control", "nonlinear"])
def test_each_set_grades_right_and_book_answers(graded_sets, name):
    rows = graded_sets[name]
    assert rows["A1"]["autograded total (/8)"] == "8", rows["A1"]
    assert rows["A2"]["autograded total (/8)"] == "0", rows["A2"]
    if name == "nonlinear":  # the method the set teaches: the linear model alone earns nothing
        assert rows["A3"]["autograded total (/8)"] == "0", rows["A3"]


def test_every_part_has_a_set_and_every_question_its_check():
    assert build.SETS == tuple(key.SETS) == ("modelling", "stability", "control", "nonlinear")
    for name in build.SETS:
        master = build.master(name).read_text()
        for q in key.questions(name):
            for value in q.values:
                assert re.search(rf"\b{value.name}\b[^\n]*=", master), (name, value.name)
        assert set(key.HAND_GRADED[name]) == {"q5", "q6"}


@pytest.mark.parametrize("name", build.SETS)
def test_student_notebook_has_no_solution(assigned, name):
    set_dir = assigned[name]
    assert build.leaks(set_dir) == []
    student = nbformat.read(set_dir / "student" / f"{name}.ipynb", as_version=4)
    stored = student.metadata["otter"]["tests"]
    assert sorted(stored) == [q.name for q in key.questions(name)]
    assert all("hidden=True" not in test for test in stored.values()), "no hidden test: the grader holds them"
    assert any(cell.source.startswith("student_id = ...") for cell in student.cells)
    assert sum("= ..." in cell.source for cell in student.cells) >= len(stored) + 1
    for q in stored:
        assert any(cell.source.strip() == f'grader.check("{q}")' for cell in student.cells)


def test_the_student_folders_hold_what_installs_them(assigned):
    """Each set's student folder: bikelib's wheel, pinned requirements with otter-grader (the
    notebook starts with `import otter`) and the wheel, and a README with the two commands."""
    build.handout(list(assigned.values()))
    for name, set_dir in assigned.items():
        student = set_dir / "student"
        (wheel,) = student.glob("bikelib-*.whl")
        requirements = (student / "requirements.txt").read_text().splitlines()
        assert requirements[-1] == f"./{wheel.name}"
        assert all("==" in line for line in requirements[:-1])
        names = {line.split("==")[0] for line in requirements[:-1]}
        assert {"otter-grader", "numpy", "scipy", "control", "jupyterlab", "ipykernel"} <= names
        readme = (student / "README.txt").read_text()
        assert "pip install -r requirements.txt" in readme and f"jupyter lab {name}.ipynb" in readme
        with zipfile.ZipFile(wheel) as archive:
            assert "bikelib/coursework.py" in archive.namelist()
            assert not [n for n in archive.namelist() if n.startswith(("answers/", "assignments/"))]


@pytest.mark.parametrize("name", build.SETS)
def test_leaks_are_found(assigned, name, tmp_path):
    """The check itself: a solution line copied into the student notebook is reported."""
    master = nbformat.read(build.master(name), as_version=4)
    solution_line = build.solution_lines(master)[0]
    copy = tmp_path / name
    (copy / "student").mkdir(parents=True)
    (copy / "autograder").mkdir()
    build.autograder_zip(copy).write_bytes(build.autograder_zip(assigned[name]).read_bytes())
    student = nbformat.read(assigned[name] / "student" / f"{name}.ipynb", as_version=4)
    student.cells.append(nbformat.v4.new_code_cell(solution_line))
    nbformat.write(student, copy / "student" / f"{name}.ipynb")
    assert any("solution line" in p for p in build.leaks(copy))


IDS = [f"{year}{k:04d}" for year in (2026, 2027) for k in range(60)]


def test_the_key_works_for_every_students_bicycle():
    """For 120 students: the questions can be asked (two uncontrollable speeds below 10 m/s, a
    fixed gain that stabilises from below 2 m/s up to 10 m/s), and all answers differ."""
    seen = {name: set() for name in ("modelling", "stability", "control")}
    for student in IDS:
        p = student_bicycle(student)
        for name in seen:
            answers = key.SETS[name][1](p)
            if name == "control":
                assert answers["v_unc"].shape == (2,) and answers["_unstable_above_design"].size == 0, student
                assert 0.5 < answers["v_min"] < key.DESIGN_SPEED, student
            first = next(iter(answers.values()))
            seen[name].add(round(float(np.ravel(first)[0].real), 9))
    assert all(len(values) == len(IDS) for values in seen.values()), "two students share an answer"


def test_the_nonlinear_set_can_be_asked_of_every_bicycle():
    """The nonlinear key for 30 students: every run finishes, the fall has only started at 1 s, and
    the linear model's answers (no pitch, a constant speed, the linear roll and steer) are wrong."""
    for student in IDS[::4]:
        p = student_bicycle(student)
        answers = key.SETS["nonlinear"][1](p)
        assert all(np.all(np.isfinite(value)) for value in answers.values()), student
        linear = np.asarray(modes.free_response(p, 2.0, [0.05, 0, 0, 0], np.linspace(0, 1, 101))[-1, :2])
        assert np.all(np.abs(linear - [answers["roll_1s"], answers["steer_1s"]]) > 1e-5), student
        assert (
            abs(answers["pitch_deg"]) > 1e-3 and answers["speed_range"][1] - answers["speed_range"][0] > 1e-4
        )


def _as_submitted(value) -> dict:
    """``value`` as the grader reads it from a notebook (what its extraction cell prints)."""
    if isinstance(value, (bool, np.bool_)):
        return {"bool": bool(value)}
    array = np.array(value, dtype=complex)
    return {"shape": list(array.shape), "re": array.real.ravel().tolist(), "im": array.imag.ravel().tolist()}


@pytest.mark.parametrize("name", ["modelling", "stability", "control"])
def test_neither_the_books_nor_a_neighbours_answers_pass(name):
    """For 120 students, no question accepts the benchmark's answers (the book's), nor the
    answers of the student before them in the list (a neighbour's)."""
    book = key.SETS[name][1](benchmark())
    answers = [key.SETS[name][1](student_bicycle(s)) for s in IDS]
    for k, mine in enumerate(answers):
        for other in (book, answers[k - 1]):
            for q in key.questions(name):
                numbers = [v for v in q.values if v.kind != "bool"]
                verdicts = [grade.judge(v, mine[v.name], _as_submitted(other[v.name])) for v in numbers]
                assert any(verdicts), (name, IDS[k], q.name)


def test_the_grader_judges_values_itself():
    """judge() against what a submission can hand in: right, off, the wrong shape, not numbers."""
    v = key.Value("v", "number", (2,), atol=1e-4)
    assert grade.judge(v, [1.0, 2.0], _as_submitted([1.00005, 2.0])) == ""
    assert grade.judge(v, [1.0, 2.0], _as_submitted([1.0002, 2.0])) == "v: wrong"
    assert grade.judge(v, [1.0, 2.0], _as_submitted([1.0])) == "v: shape (1,), expected (2,)"
    assert grade.judge(v, [1.0, 2.0], {"missing": "not defined"}) == "v: not defined"
    assert grade.judge(v, [1.0, 2.0], _as_submitted([np.nan, 2.0])) == "v: wrong"
    roots = key.Value("e", "roots", (2,), atol=1e-6)
    assert grade.judge(roots, [1 + 2j, 1 - 2j], _as_submitted([1 - 2j, 1 + 2j])) == ""
    # a conjugate pair whose real parts differ in the last digits: sorting would pair them crosswise
    pair = [-0.8 - 4.7j, -0.8 + 4.7j]
    assert grade.judge(roots, pair, _as_submitted([-0.8 + 1e-12 - 4.7j, -0.8 + 4.7j])) == ""
    assert grade.judge(roots, pair, _as_submitted([-0.8 - 4.7j, -0.8 - 4.7j])) == "e: wrong"
    assert grade.judge(key.Value("b", "bool"), True, _as_submitted(1.0)) == "b: wrong"
    assert grade.judge(key.Value("n", "int"), -1, _as_submitted(-1)) == ""


def test_a_bicycle_comes_from_the_id_alone():
    assert student_bicycle("20260001") == student_bicycle(" 20260001\n")
    assert student_bicycle("20260001") != student_bicycle("20260002") != benchmark()
    with pytest.raises(ValueError, match=r"student_id = 'no spaces please': a student ID is 1 to 40"):
        student_bicycle("no spaces please")
    with pytest.raises(TypeError, match="student_id = 20260001: write your student ID as a string"):
        student_bicycle(20260001)


@pytest.fixture(scope="module")
def assigned_pt(tmp_path_factory) -> dict[str, Path]:
    """``otter assign`` of every set in Portuguese (translated from ``locales/pt_BR``)."""
    out = tmp_path_factory.mktemp("assignments-pt")
    return {name: build.assign(name, out, run_tests=False, language="pt_BR") for name in build.SETS}


@pytest.mark.parametrize("name", build.SETS)
def test_the_portuguese_set_is_the_english_set_in_portuguese(assigned, assigned_pt, name):
    """The same cells, questions and public tests; no solution shown; the questions, the tests'
    feedback and the hand-in instructions in Portuguese; the code the English code."""
    assert build.leaks(assigned_pt[name], "pt_BR") == []
    en = nbformat.read(assigned[name] / "student" / f"{name}.ipynb", as_version=4)
    pt = nbformat.read(assigned_pt[name] / "student" / f"{name}.ipynb", as_version=4)
    assert [c.cell_type for c in pt.cells] == [c.cell_type for c in en.cells]
    assert sorted(pt.metadata["otter"]["tests"]) == sorted(en.metadata["otter"]["tests"])
    prose = [(e.source, p.source) for e, p in zip(en.cells, pt.cells) if e.cell_type == "markdown"]
    words = [re.sub(r"<!--.*?-->", " ", e, flags=re.S) for e, _ in prose]  # Otter's markers are not words
    same = [e for (e, p), w in zip(prose, words) if e == p and re.search(r"[A-Za-z]{3,}", w)]
    assert not same, same  # every paragraph with words is translated
    text = "\n".join(p for _, p in prose)
    assert "**Questão 1" in text and "número de matrícula" in text
    assert any(
        "Envie o arquivo zip" in c.source or "envie o arquivo zip" in c.source.lower() for c in pt.cells
    )
    feedback = json.dumps(pt.metadata["otter"]["tests"], ensure_ascii=False)
    english = json.dumps(en.metadata["otter"]["tests"], ensure_ascii=False)
    assert feedback != english and re.search(r"[áéíóúâêôãõç]", feedback)  # the public tests' messages
    setting = [c for c in pt.cells if 'set_language("pt_BR")' in c.source]
    assert len(setting) == 1, "the library's words in Portuguese, from the first cell"


def test_a_portuguese_submission_is_graded_as_an_english_one(assigned_pt, tmp_path):
    """The grader reads values only: the Portuguese solution earns every point, and the Portuguese
    student folder has its README in Portuguese."""
    folder, out = tmp_path / "class", tmp_path / "grades"
    folder.mkdir()
    nbformat.write(_solution(assigned_pt, "control", "P1"), folder / "P1.ipynb")
    grade.grade_class("control", folder, out, jobs=1)
    with open(out / "control.csv", encoding="utf-8") as table:
        (row,) = csv.DictReader(table)
    assert row["autograded total (/8)"] == "8", row
    build.handout([assigned_pt["stability"]], "pt_BR")
    readme = (assigned_pt["stability"] / "student" / "README.txt").read_text(encoding="utf-8")
    assert (
        readme.startswith("# Lista de exercícios stability") and "pip install -r requirements.txt" in readme
    )
    assert "jupyter lab stability.ipynb" in readme
