"""Grade a class: ``make grade SET=<set> SUBMISSIONS=<folder>`` (``python -m assignments.grade``).

Every notebook in the folder is one student's submission, named by the
student's ID: ``<id>.ipynb``, or ``<id>.zip`` as the export cell of a set
writes it (the notebook inside is graded). For each, in a worker process:

1. the key (:mod:`assignments.key`) computes that student's answers from
   their own bicycle, in the grader's process;
2. the submission runs from the top in a new kernel, in an empty temporary
   folder, offline, each cell at most :data:`CELL_TIMEOUT` seconds, on past
   errors (a question that fails loses its own points only); otter's export
   cell is skipped. The kernel's Python is :func:`kernel_environment`: bikelib
   installed from its wheel, so that neither the repository nor the key is on
   its path;
3. one cell appended at the end prints the answers' variables as plain
   numbers (JSON), and nothing else is read from the kernel;
4. the grader compares them with the key, in its own process, with its own
   functions: nothing the submission defines or replaces (NumPy's
   ``allclose``, ``abs``, a float subclass that equals everything) takes
   part in the comparison.

A question earns its points when every value it asks for is right (within
its tolerance), nothing otherwise; a notebook whose ``student_id`` is not
its file's earns nothing and says so. Public tests give feedback to the
student and earn no points, unless ``--form-points`` gives each question
that many for an answer of the right form.

It writes ``_build/grades/<set>.csv`` (one row per student: a column per
autograded question, the autograded total, columns for the hand-graded
questions, and notes), and ``_build/grades/<set>/<id>.json`` with the
details. The hand-graded columns are empty at first; the points typed into
them are kept when the class is graded again (a late submission, a fix). Nothing is fetched and no container is needed; the
submissions' code runs on this machine with the grader's rights, as with
``otter run``: grade on a machine (or an account) that holds nothing else.

    python -m assignments.grade stability submissions/
    python -m assignments.grade stability --key 20261234   # a student's bicycle and answers
"""

from __future__ import annotations

import argparse
import asyncio
import concurrent.futures
import csv
import json
import math
import multiprocessing
import os
import shutil
import site
import sys
import sysconfig
import tempfile
import time
import venv
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import nbformat
import numpy as np
from scipy.optimize import linear_sum_assignment

from assignments import key

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_OUT = ROOT / "_build" / "grades"
#: Seconds one cell of a submission may run.
CELL_TIMEOUT = 300
#: A whole submission may run this many times :data:`CELL_TIMEOUT`.
RUN_CELLS = 4
#: The line the extraction cell prints before its JSON.
MARKER = "BIKELIB-GRADER-ANSWERS "

#: The cell appended to each submission: it prints the answers as plain JSON. It runs in the
#: student's kernel, so what it prints is only *read*; every judgement is made by the grader.
EXTRACT = """\
def _bikelib_grader_plain(name):
    import numpy
    if name not in globals():
        return {"missing": "not defined"}
    value = globals()[name]
    if isinstance(value, (bool, numpy.bool_)):
        return {"bool": bool(value)}
    if isinstance(value, str):
        return {"text": str.__str__(value)[:100]}
    try:
        array = numpy.array(value, dtype=complex)
    except Exception as error:
        return {"missing": f"not numbers ({type(error).__name__})"}
    return {"shape": list(array.shape), "re": array.real.ravel().tolist(), "im": array.imag.ravel().tolist(),
            "integer": isinstance(value, (int, numpy.integer))}
import json as _bikelib_grader_json
print(%r + _bikelib_grader_json.dumps({name: _bikelib_grader_plain(name) for name in %r}))
"""


#: The kernel of the submissions (see :func:`kernel_environment`).
KERNEL_NAME = "bikelib-grading"


def kernel_environment(root: Path) -> Path:
    """Make, in the empty or new folder ``root``, the Python environment that runs the submissions.

    A virtual environment with bikelib's wheel (built now from the sources) unpacked into its own
    site-packages, which borrows the grader's other packages (NumPy, otter, ipykernel, ...)
    offline through a path entry read after its own (a plain path: the editable install's finder
    there is not run). So a submission imports bikelib from the wheel, as a student does: its
    ``bikelib.__file__`` leads to no repository, and ``answers`` and ``assignments`` cannot be
    imported. :func:`grade_class` makes one per run, in a temporary folder, so that a submission
    that changes it changes nothing for a later run. Its kernel spec is
    ``root/share/jupyter/kernels/``:data:`KERNEL_NAME`. Returns ``root``.
    """
    from assignments.build import site_download

    download = site_download()
    root = Path(root)
    venv.create(root, clear=True, with_pip=False, symlinks=True)
    version = f"python{sys.version_info.major}.{sys.version_info.minor}"
    own = root / "lib" / version / "site-packages"
    with tempfile.TemporaryDirectory() as tmp:
        with zipfile.ZipFile(download.build_wheel(download.package_root(), Path(tmp))) as wheel:
            wheel.extractall(own)
    borrowed = [*site.getsitepackages(), sysconfig.get_paths()["purelib"]]
    (own / "zz_grader_packages.pth").write_text("\n".join(dict.fromkeys(borrowed)) + "\n")
    spec = root / "share" / "jupyter" / "kernels" / KERNEL_NAME
    spec.mkdir(parents=True, exist_ok=True)
    argv = [str(root / "bin" / "python"), "-m", "ipykernel_launcher", "-f", "{connection_file}"]
    kernel = {"argv": argv, "display_name": "bikelib (grading)", "language": "python"}
    (spec / "kernel.json").write_text(json.dumps(kernel, indent=1))
    return root


@dataclass
class Result:
    """The grade of one submission."""

    student: str
    points: dict[str, float] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def total(self) -> float:
        return sum(self.points.values())


def _notebook(path: Path) -> nbformat.NotebookNode:
    """The submitted notebook: the file itself, or the one notebook at the top of a zip."""
    if path.suffix == ".zip":
        with zipfile.ZipFile(path) as archive:
            names = [n for n in archive.namelist() if n.endswith(".ipynb") and "/" not in n.strip("/")]
            if len(names) != 1:
                raise ValueError(f"{path.name}: the zip holds {len(names)} notebooks at its top, not 1")
            return nbformat.reads(archive.read(names[0]).decode("utf-8"), as_version=4)
    return nbformat.read(path, as_version=4)


def _run(
    nb: nbformat.NotebookNode, name: str, names: list[str], timeout: float, kernels: Path
) -> tuple[dict[str, Any], list[str]]:
    """Run ``nb`` (of the set ``name``) in the environment ``kernels`` and read the variables
    ``names`` and ``student_id``; also the cells' errors. The whole run may last
    :data:`RUN_CELLS` times ``timeout``; then its kernel is killed."""
    from nbclient import NotebookClient
    from nbclient.exceptions import DeadKernelError

    nb.cells = [c for c in nb.cells if not (c.cell_type == "code" and "grader.export(" in c.source)]
    nb.cells.append(nbformat.v4.new_code_cell(EXTRACT % (MARKER, [*names, "student_id"])))
    keep = {k: v for k, v in os.environ.items() if k in ("HOME", "LANG", "TMPDIR")}
    env = {**keep, "PATH": str(kernels / "bin"), "MPLBACKEND": "Agg", "OPENBLAS_NUM_THREADS": "1"}
    # BIKELIB_CACHE=off: no kernel reads a cache file that another submission could have written
    env |= {"OMP_NUM_THREADS": "1", "PYTHONNOUSERSITE": "1", "BIKELIB_CACHE": "off"}
    os.environ["JUPYTER_PATH"] = str(kernels / "share" / "jupyter")  # this worker finds the kernel
    with tempfile.TemporaryDirectory() as folder:
        # otter's checks read the notebook (its public tests are in its metadata) from the folder
        nbformat.write(nb, Path(folder) / f"{name}.ipynb")
        client = NotebookClient(
            nb,
            timeout=timeout,
            interrupt_on_timeout=True,  # a cell that hangs fails, and the next ones run
            kernel_name=KERNEL_NAME,
            allow_errors=True,
            resources={"metadata": {"path": folder}},
        )
        try:  # a kernel that ignores interrupts, or dies, stops this submission only
            asyncio.run(asyncio.wait_for(client.async_execute(cwd=folder, env=env), RUN_CELLS * timeout))
        except TimeoutError:
            return {}, [f"stopped after {RUN_CELLS * timeout:g} s: the notebook did not finish"]
        except DeadKernelError:
            return {}, ["the notebook's kernel died or stopped answering"]
    errors = [
        f"cell {k}: {out.get('ename')}: {str(out.get('evalue'))[:120]}"
        for k, cell in enumerate(nb.cells[:-1])
        for out in cell.get("outputs", [])
        if out.get("output_type") == "error"
    ]
    printed = "".join(
        out.get("text", "") for out in nb.cells[-1].get("outputs", []) if out.get("output_type") == "stream"
    )
    lines = [line for line in printed.splitlines() if line.startswith(MARKER)]
    if not lines:
        return {}, [*errors, "the answers could not be read from the notebook"]
    return json.loads(lines[-1][len(MARKER) :]), errors


def _plain_numbers(given: dict[str, Any]) -> np.ndarray | None:
    """A submitted value as a plain array (the grader's own), or None if it is not numbers."""
    if "re" not in given:
        return None
    re_, im = [float(x) for x in given["re"]], [float(x) for x in given["im"]]
    return (np.array(re_) + 1j * np.array(im)).reshape([int(n) for n in given["shape"]])


def _close(got: float, want: float, rtol: float, atol: float) -> bool:
    return math.isfinite(got) and abs(got - want) <= atol + rtol * abs(want)


def judge(value: key.Value, want: Any, given: dict[str, Any] | None) -> str:
    """``""`` if ``given`` (a submitted value, as extracted) is right, else what is wrong (no answer)."""
    if given is None or "missing" in given:
        return f"{value.name}: {(given or {}).get('missing', 'not defined')}"
    if value.kind == "bool":
        return "" if given.get("bool") is bool(want) else f"{value.name}: wrong"
    array = _plain_numbers(given)
    if array is None:
        return f"{value.name}: not a number"
    if value.kind == "int":
        ok = array.shape == () and array.imag == 0 and float(array.real) == float(want)
        return "" if ok else f"{value.name}: wrong"
    if array.shape != value.shape:
        return f"{value.name}: shape {array.shape}, expected {value.shape}"
    want = np.asarray(want)
    if value.kind == "roots":  # as a set: each expected root paired with the nearest given one
        given_roots, want_roots = [complex(a) for a in array.ravel()], [complex(w) for w in want.ravel()]
        if not all(math.isfinite(abs(a)) for a in given_roots):
            return f"{value.name}: wrong"
        distance = np.array([[abs(a - w) for a in given_roots] for w in want_roots])
        rows, cols = linear_sum_assignment(distance)
        ok = all(
            _close(distance[r, c], 0.0, 0.0, value.atol + value.rtol * abs(want_roots[r]))
            for r, c in zip(rows, cols)
        )
        return "" if ok else f"{value.name}: wrong"
    if np.any(array.imag != 0):
        return f"{value.name}: complex, expected real"
    pairs = [(float(a), float(w)) for a, w in zip(array.real.ravel(), want.astype(float).ravel())]
    ok = all(_close(a, w, value.rtol, value.atol) for a, w in pairs)
    return "" if ok else f"{value.name}: wrong"


def grade_submission(
    set_name: str,
    path: Path,
    form_points: float = 0.0,
    timeout: float = CELL_TIMEOUT,
    kernels: Path | None = None,
) -> Result:
    """Grade one submission of the set ``set_name``, whose file name is the student's ID.

    ``kernels`` is the environment of :func:`kernel_environment` to run it in (by default one is
    made for this call). Whatever the submission does, this returns its row: a failure of the
    grading itself is a note, and no points.
    """
    started = time.perf_counter()
    student = path.name[: -len(path.suffix)] if path.suffix else path.name
    result = Result(student, {q.name: 0.0 for q in key.questions(set_name)})
    try:
        if kernels is None:
            with tempfile.TemporaryDirectory(prefix="bikelib-grading-") as folder:
                return grade_submission(
                    set_name, path, form_points, timeout, kernel_environment(Path(folder))
                )
        _grade(set_name, path, form_points, timeout, kernels, result)
    except Exception as error:  # noqa: BLE001 - one submission must not stop the class
        result.points = dict.fromkeys(result.points, 0.0)
        result.notes.append(
            f"the grading of this submission failed: {type(error).__name__}: {str(error)[:200]}"
        )
    result.seconds = time.perf_counter() - started
    return result


def _grade(
    set_name: str, path: Path, form_points: float, timeout: float, kernels: Path, result: Result
) -> None:
    """Fill ``result`` for the submission ``path`` (see :func:`grade_submission`)."""
    questions = key.questions(set_name)
    try:
        want = key.expected(set_name, result.student)
    except (TypeError, ValueError) as error:
        result.notes.append(f"no bicycle for the file name: {error}")
        return
    try:
        nb = _notebook(path)
    except (
        ValueError,
        OSError,
        UnicodeDecodeError,
        zipfile.BadZipFile,
        nbformat.reader.NotJSONError,
    ) as error:
        result.notes.append(f"not a notebook: {str(error)[:200]}")
        return
    names = [v.name for q in questions for v in q.values]
    given, errors = _run(nb, set_name, names, timeout, kernels)
    result.notes += errors
    written = given.get("student_id", {}).get("text")
    if written is None or written.strip() != result.student:
        note = f"the notebook's student_id is {written!r}, not the file's {result.student!r}: no points"
        result.notes.insert(0, note)
        return
    for q in questions:
        problems = [p for p in (judge(v, want[v.name], given.get(v.name)) for v in q.values) if p]
        wrong_form = any(
            p.endswith(("not defined", "not a number", "complex, expected real")) or "shape" in p
            for p in problems
        )
        result.points[q.name] = (0.0 if problems else q.points) + (0.0 if wrong_form else form_points)
        if problems:
            result.notes.append(f"{q.name}: " + "; ".join(problems))


def submissions(folder: Path) -> list[Path]:
    """The submissions in ``folder``: every ``*.ipynb`` and ``*.zip``, sorted by name."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ValueError(f"submissions = {str(folder)!r}: not a folder")
    found = sorted(
        p for p in folder.iterdir() if p.suffix in (".ipynb", ".zip") and not p.name.startswith(".")
    )
    stems = [p.stem for p in found]
    twice = sorted({s for s in stems if stems.count(s) > 1})
    if twice:
        raise ValueError(f"submissions = {str(folder)!r}: more than one file for {', '.join(twice)}")
    return found


def columns(set_name: str) -> list[str]:
    """The CSV's columns: student, each autograded question, their total, the hand-graded ones, notes."""
    auto = [f"{q.name} (/{q.points:g})" for q in key.questions(set_name)]
    hand = [f"{name} by hand (/{points:g})" for name, points in key.HAND_GRADED[set_name].items()]
    possible = sum(q.points for q in key.questions(set_name))
    return ["student", *auto, f"autograded total (/{possible:g})", *hand, "notes"]


def row(set_name: str, result: Result, hand: dict[str, str] | None = None) -> list[str]:
    """One CSV row; the hand-graded columns hold ``hand`` (``{column: points}``), else are empty."""
    auto = [f"{result.points.get(q.name, 0.0):g}" for q in key.questions(set_name)]
    hand_columns = [c for c in columns(set_name) if " by hand " in c]
    marks = [(hand or {}).get(c, "") for c in hand_columns]
    return [result.student, *auto, f"{result.total:g}", *marks, " | ".join(result.notes)]


def hand_marks(table: Path) -> dict[str, dict[str, str]]:
    """The hand-graded points already typed into an earlier ``table``: ``{student: {column: points}}``."""
    if not Path(table).is_file():
        return {}
    with open(table, newline="", encoding="utf-8") as earlier:
        return {
            r["student"]: {c: v for c, v in r.items() if c and " by hand " in c and v}
            for r in csv.DictReader(earlier)
        }


def without_cache() -> None:
    """Start a grading process: the key's derivations there read no cache file (a submission runs as
    the same user and could have written one). Only the grading processes: the caller keeps its own
    setting (``make grade`` is a process of its own, a test is not)."""
    os.environ["BIKELIB_CACHE"] = "off"


def grade_class(
    set_name: str,
    folder: Path,
    out: Path = DEFAULT_OUT,
    jobs: int | None = None,
    form_points: float = 0.0,
    timeout: float = CELL_TIMEOUT,
) -> list[Result]:
    """Grade every submission in ``folder``; write ``out/<set>.csv`` and ``out/<set>/<id>.json``."""
    key.questions(set_name)  # an unknown set fails before any work
    found = submissions(folder)
    target = Path(out) / f"{set_name}.csv"
    kept = hand_marks(target)  # read before any submission runs: grading again keeps them
    workers = max(1, min(jobs or os.cpu_count() or 1, len(found) or 1))
    context = multiprocessing.get_context("spawn")  # no kernel or event loop inherited
    kernels = Path(tempfile.mkdtemp(prefix="bikelib-grading-"))
    try:
        kernel_environment(kernels)
        with concurrent.futures.ProcessPoolExecutor(
            max_workers=workers, mp_context=context, initializer=without_cache
        ) as pool:
            n = len(found)
            args = ([set_name] * n, found, [form_points] * n, [timeout] * n, [kernels] * n)
            results = list(pool.map(grade_submission, *args))
    finally:
        shutil.rmtree(kernels, ignore_errors=True)
    details = Path(out) / set_name
    details.mkdir(parents=True, exist_ok=True)
    with open(target, "w", newline="", encoding="utf-8") as table:
        writer = csv.writer(table)
        writer.writerow(columns(set_name))
        writer.writerows(row(set_name, r, kept.get(r.student)) for r in results)
    for r in results:
        record = {
            "student": r.student,
            "points": r.points,
            "total": r.total,
            "notes": r.notes,
            "seconds": r.seconds,
        }
        (details / f"{r.student}.json").write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
    return results


def print_key(set_name: str, student_id: str) -> None:
    """Print a student's bicycle (what differs from the benchmark) and their answers."""
    from bikelib import benchmark
    from bikelib.coursework import student_bicycle

    p, base = student_bicycle(student_id), benchmark()
    print(f"bicycle of {student_id.strip()} (benchmark value -> theirs):")
    for name, value in p.to_dict().items():
        if value != getattr(base, name):
            print(f"  {name:5} {getattr(base, name):<10.6g} -> {value:.6g}")
    print(f"answers to {set_name}:")
    with np.printoptions(precision=8, suppress=False):
        for name, value in key.expected(set_name, student_id).items():
            print(f"  {name} = {value!r}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m assignments.grade", description=__doc__.splitlines()[0])
    parser.add_argument("set", choices=list(key.SETS), help="the problem set")
    parser.add_argument(
        "submissions", nargs="?", type=Path, help="the folder of submissions (<id>.ipynb or .zip)"
    )
    parser.add_argument("--key", metavar="ID", help="print this student's bicycle and answers, grade nothing")
    parser.add_argument(
        "--out", type=Path, default=DEFAULT_OUT, help="where the CSV goes (default _build/grades)"
    )
    parser.add_argument(
        "--jobs", type=int, default=None, help="submissions graded at once (default: the cores)"
    )
    parser.add_argument(
        "--form-points", type=float, default=0.0, help="points for an answer of the right form"
    )
    parser.add_argument("--timeout", type=float, default=CELL_TIMEOUT, help="seconds one cell may run")
    args = parser.parse_args(argv)
    if args.key:
        print_key(args.set, args.key)
        return 0
    if args.submissions is None:
        parser.error("give the folder of submissions (or --key ID)")
    started = time.perf_counter()
    try:
        results = grade_class(args.set, args.submissions, args.out, args.jobs, args.form_points, args.timeout)
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    seconds = time.perf_counter() - started
    print(f"graded {len(results)} submissions of {args.set} in {seconds:.0f} s: {args.out / args.set}.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
