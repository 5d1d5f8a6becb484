"""Build the graded problem sets with Otter Assign (otter-grader): ``make assignments``.

Each set ``NAME`` is one master notebook, ``assignments/NAME/NAME.ipynb``: the questions, their
solutions, public tests (shown to students) and hidden tests (``# HIDDEN``), in Otter Assign's
format. ``otter assign`` turns it into ``_build/assignments/NAME/``:

- ``student/NAME.ipynb``: the notebook to hand out, without solutions, with the public tests
  (in its metadata, run by its ``grader.check`` cells), and beside it what a student installs
  it with: ``requirements.txt`` (the pinned versions, otter-grader included, and bikelib's
  wheel, which is in the folder) and ``README.txt``;
- ``autograder/NAME.ipynb``: the solution notebook (instructors only);
- ``autograder/NAME-autograder.zip``: Otter's own autograder, which holds the public tests only
  (every question is worth 0 points to Otter). The grades come from ``make grade``
  (``assignments/grade.py``), which computes each student's answers itself.

After writing them Otter runs the solution notebook's public tests (they must pass), and this
script checks that no solution is in the student notebook (:func:`leaks`). Nothing is fetched.

    python assignments/build.py                # every set
    python assignments/build.py stability      # one set
    python assignments/build.py --no-run-tests # skip grading the solutions (faster)
"""

from __future__ import annotations

import argparse
import concurrent.futures
import importlib.util
import json
import multiprocessing
import os
import re
import shutil
import sys
import tempfile
import zipfile
from pathlib import Path
from typing import Any

import nbformat

HERE = Path(__file__).resolve().parent
DEFAULT_OUT = HERE.parent / "_build" / "assignments"
#: The problem sets, one per part of the book; ``nonlinear`` (the appendix) is optional.
SETS = ("modelling", "stability", "control", "nonlinear")
_MARKERS = re.compile(r"^\s*#\s*(BEGIN|END) SOLUTION( NO PROMPT)?\s*$")
_SOLUTION_LINE = re.compile(r"\s*#\s*SOLUTION\s*$")


#: The languages of the sets: English, and Brazilian Portuguese translated from the catalogues of
#: ``locales/pt_BR/LC_MESSAGES/assignments/`` (``scripts/translation.py``), into ``out/pt_BR/``.
LANGUAGES = ("en", "pt_BR")
#: Where the translated master notebooks are written before Otter reads them.
TRANSLATED = HERE.parent / "_build" / "assignments-src"


def master(name: str, language: str = "en") -> Path:
    """The master notebook of the set ``name`` (one of :data:`SETS`) in ``language`` (one of
    :data:`LANGUAGES`); a translated one is written from the English and its catalogue."""
    if name not in SETS:
        raise ValueError(f"name = {name!r}: must be one of {', '.join(SETS)}")
    if language not in LANGUAGES:
        raise ValueError(f"language = {language!r}: must be one of {', '.join(LANGUAGES)}")
    english = HERE / name / f"{name}.ipynb"
    if language == "en":
        return english
    translation = _module(HERE.parent / "scripts" / "translation.py")
    (written,) = translation.apply(language, TRANSLATED / language, [english])
    return written


#: The sentences that Otter writes into a student notebook (the submission cell, the answer
#: placeholders), as a page of the catalogues: translated in a set's other languages.
OTTER_WORDS = HERE / "OTTER.md"


def translate_otter_words(notebook: Path, language: str) -> None:
    """Translate, in the markdown cells of ``notebook``, the sentences of :data:`OTTER_WORDS`."""
    translation = _module(HERE.parent / "scripts" / "translation.py")
    translate = translation.translator(language, OTTER_WORDS)
    nb = nbformat.read(notebook, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            cell.source = translation.translate_markdown(cell.source, translate)
    nbformat.write(nb, notebook)


def set_dir(out: Path, name: str, language: str = "en") -> Path:
    """Where the set ``name`` in ``language`` is built: ``out/name``, or ``out/<language>/name``."""
    return Path(out).resolve() / ("" if language == "en" else language) / name


def autograder_zip(set_dir: Path) -> Path:
    """The autograder zip file that :func:`assign` wrote into ``set_dir``."""
    return Path(set_dir) / "autograder" / f"{Path(set_dir).name}-autograder.zip"


def assign(name: str, out: Path = DEFAULT_OUT, run_tests: bool = True, language: str = "en") -> Path:
    """Run ``otter assign`` on the set ``name`` in ``language`` into :func:`set_dir`; return it.

    The autograder zip gets a fixed name (Otter's carries a timestamp). With ``run_tests`` Otter
    grades the solution notebook and raises if it does not get full marks.
    """
    from otter.assign import main as otter_assign

    dest = set_dir(out, name, language)
    otter_assign(str(master(name, language)), str(dest), no_pdfs=True, no_run_tests=not run_tests)
    if language != "en":
        for notebook in (dest / "student" / f"{name}.ipynb", dest / "autograder" / f"{name}.ipynb"):
            translate_otter_words(notebook, language)
    (made,) = (dest / "autograder").glob(f"{name}-autograder_*.zip")
    made.replace(autograder_zip(dest))
    return dest


def _blocks(nb: nbformat.NotebookNode) -> list[tuple[str, nbformat.NotebookNode]]:
    """Each cell of a master notebook with the block it is in: "solution", "tests" or ""."""
    block, out = "", []
    for cell in nb.cells:
        first = cell.source.strip().splitlines()[0].strip().upper() if cell.source.strip() else ""
        if cell.cell_type == "raw" and first in ("# BEGIN SOLUTION", "# BEGIN TESTS"):
            block = first.split()[-1].lower()
        elif cell.cell_type == "raw" and first in ("# END SOLUTION", "# END TESTS"):
            block = ""
        else:
            out.append((block, cell))
    return out


def solution_lines(nb: nbformat.NotebookNode) -> list[str]:
    """The lines of the solutions of a master notebook that students must not see (stripped).

    In a code cell of a solution: each line ending in ``# SOLUTION`` and each line between
    ``# BEGIN SOLUTION`` and ``# END SOLUTION``; in a markdown solution, every line; except
    lines that students see elsewhere in the notebook.
    """
    lines = []
    for block, cell in _blocks(nb):
        if block != "solution":
            continue
        inside = False
        for line in cell.source.splitlines():
            if cell.cell_type == "markdown":
                lines.append(line.strip())
            elif _MARKERS.match(line):
                inside = "BEGIN" in line
            elif inside or _SOLUTION_LINE.search(line):
                lines.append(_SOLUTION_LINE.sub("", line).strip())
    given = _given(nb)
    return [line for line in lines if len(line) > 3 and line not in given]


def _given(nb: nbformat.NotebookNode) -> str:
    """The text of the master notebook that students may see: every cell but solutions and hidden tests."""
    return "\n".join(
        cell.source
        for block, cell in _blocks(nb)
        if block != "solution"
        and not (block == "tests" and re.search(r"\bhidden\b", cell.source.split("\n")[0], re.IGNORECASE))
    )


def hidden_tests(nb: nbformat.NotebookNode) -> dict[str, list[str]]:
    """The hidden tests of a master notebook: ``{test function name: its stripped lines}``.

    Lines that students see elsewhere (a public test with the same line) are left out.
    """
    tests = {}
    for block, cell in _blocks(nb):
        lines = cell.source.splitlines()
        if block == "tests" and lines and re.search(r"\bhidden\b", lines[0], re.IGNORECASE):
            (name,) = re.findall(r"^def (\w+)\(", cell.source, re.M)
            tests[name] = [line.strip() for line in lines[1:] if line.strip()]
    given = _given(nb)
    return {name: [line for line in lines if line not in given] for name, lines in tests.items()}


def _flat(text: str) -> str:
    """``text`` without spaces and quotes (Otter rewrites the tests it stores with ``ast.unparse``)."""
    return re.sub(r"[\s'\"]", "", text)


def leaks(set_dir: Path, language: str = "en") -> list[str]:
    """What the student notebook of ``set_dir`` shows that it must not: solutions, hidden tests.

    Also checks that the autograder zip holds every hidden test. Returns messages, empty if
    all is well.
    """
    set_dir = Path(set_dir)
    name = set_dir.name
    nb = nbformat.read(master(name, language), as_version=4)
    student = (set_dir / "student" / f"{name}.ipynb").read_text(encoding="utf-8")
    text = json.dumps(json.loads(student))  # cells and metadata, one escaping of the sources
    cells = "\n".join(c.source for c in nbformat.reads(student, as_version=4).cells)
    problems = [
        f"{name}: the student notebook contains the solution line {line!r}"
        for line in solution_lines(nb)
        if line in cells
    ]
    flat = _flat(text)
    with zipfile.ZipFile(autograder_zip(set_dir)) as zf:
        graded = _flat("\n".join(zf.read(n).decode() for n in zf.namelist() if n.startswith("tests/")))
    for test, lines in hidden_tests(nb).items():
        if test in text or any(len(line) > 20 and _flat(line) in flat for line in lines):
            problems.append(f"{name}: the student notebook contains the hidden test {test}")
        if f"def{test}(" not in graded:
            problems.append(f"{name}: the autograder zip lacks the hidden test {test}")
    if "hidden=True" in text:
        problems.append(f"{name}: the student notebook stores a hidden test case")
    return problems


def _module(path: Path) -> Any:
    """The module of the repository's file ``path`` (a script or a book extension, not a package)."""
    if path.stem in sys.modules:
        return sys.modules[path.stem]
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[path.stem] = module
    spec.loader.exec_module(module)
    return module


def site_download() -> Any:
    """``book/_ext/site_download.py``, the site's download, whose wheel and pins the sets share."""
    return _module(HERE.parent / "book" / "_ext" / "site_download.py")


def handout_readme(name: str, language: str = "en") -> str:
    """The ``README.txt`` of the set ``name`` in ``language``: :data:`HANDOUT`, translated."""
    text = HANDOUT.read_text(encoding="utf-8")
    if language != "en":
        translation = _module(HERE.parent / "scripts" / "translation.py")
        text = translation.translate_markdown(text, translation.translator(language, HANDOUT))
    return text.replace("{name}", name)


#: What a student reads first, ``README.txt`` beside the notebook (its Portuguese comes from the
#: catalogue ``locales/pt_BR/LC_MESSAGES/assignments/HANDOUT.po``).
HANDOUT = HERE / "HANDOUT.md"


def handout(set_dirs: list[Path], language: str = "en") -> None:
    """Put bikelib's wheel, ``requirements.txt`` and ``README.txt`` beside each student notebook."""
    download = site_download()
    root = download.package_root()
    with tempfile.TemporaryDirectory() as tmp:
        wheel = download.build_wheel(root, Path(tmp))
        requirements = "\n".join([*download.pinned_requirements(root), f"./{wheel.name}"]) + "\n"
        for set_dir in set_dirs:
            student = Path(set_dir) / "student"
            for old in student.glob("bikelib-*.whl"):
                old.unlink()
            shutil.copy(wheel, student / wheel.name)
            (student / "requirements.txt").write_text(requirements, encoding="utf-8")
            (student / "README.txt").write_text(
                handout_readme(Path(set_dir).name, language), encoding="utf-8"
            )


def _build_one(name: str, out: Path, run_tests: bool, language: str) -> tuple[Path, list[str]]:
    built = assign(name, out, run_tests, language)
    return built, leaks(built, language)


def worker_pool(n: int) -> concurrent.futures.ProcessPoolExecutor:
    """Worker processes (forked where the platform can, so they share the parent's imports)."""
    ctx = multiprocessing.get_context("fork" if "fork" in multiprocessing.get_all_start_methods() else None)
    return concurrent.futures.ProcessPoolExecutor(
        max_workers=max(1, min(n, os.cpu_count() or 1)), mp_context=ctx
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "sets", nargs="*", default=list(SETS), help=f"sets to build (default: {' '.join(SETS)})"
    )
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output directory")
    parser.add_argument("--no-run-tests", action="store_true", help="do not grade the solution notebooks")
    parser.add_argument(
        "--language", nargs="+", default=list(LANGUAGES), choices=LANGUAGES, help="default: every language"
    )
    args = parser.parse_args(argv)
    for name in args.sets:
        for language in args.language:
            master(name, language)  # an unknown name fails before any work; the translations are written
    import otter.assign  # noqa: F401  (imported once, before the workers fork)

    todo = [(name, language) for language in args.language for name in args.sets]
    with worker_pool(len(todo)) as pool:
        jobs = [pool.submit(_build_one, n, args.out, not args.no_run_tests, lang) for n, lang in todo]
        results = [job.result() for job in jobs]
    for language in args.language:
        handout([built for (built, _), (_, lang) in zip(results, todo) if lang == language], language)
    problems = [p for _, found in results for p in found]
    for built, _ in results:
        print(f"{built.name}: {built}/student (hand out), {built}/autograder (keep)")
    print("\n".join(problems) or "no solution and no hidden test in any student notebook", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
