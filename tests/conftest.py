"""Shared fixtures and helpers of the tests.

- a reproducible sample of random, physically valid bicycles;
- :func:`student_edition`, the script ``scripts/student_edition.py`` imported
  once, and through it :func:`toc_documents`, the one walk of ``_toc.yml``
  (sphinx-external-toc's parser: root, parts, chapters and sections) that every
  test uses (import them with ``from tests.conftest import ...``);
- :func:`exercise_labels` of a MyST text (markdown-it-py, as the script);
- :func:`answer_modules`, the modules that register exercise answers.
"""

import functools
import importlib.util
import os
import re
import site
import subprocess
import sys
import sysconfig
import tomllib
import venv
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

from bikelib import BenchmarkParameters, benchmark

ROOT = Path(__file__).resolve().parents[1]


@functools.cache
def script(name: str) -> ModuleType:
    """``scripts/<name>.py`` (a script, not a package), imported once by its path."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up here
    spec.loader.exec_module(module)
    return module


def student_edition() -> ModuleType:
    """``scripts/student_edition.py``, imported once."""
    return script("student_edition")


def jupyterlab_cells() -> ModuleType:
    """``scripts/jupyterlab_cells.py``, imported once."""
    return script("jupyterlab_cells")


def toc_files() -> list[str]:
    """Every document of the book's ``_toc.yml`` that has a source, without suffix, root first."""
    return [str(p.with_suffix("")) for p in toc_documents()]


def toc_documents() -> list[Path]:
    """The documents of ``_toc.yml`` that exist, relative paths with suffix, root first."""
    return student_edition().toc_documents(ROOT)


def exercise_labels(text: str) -> list[str]:
    """The labels of the ``{exercise}`` directives of a MyST text.

    >>> exercise_labels("```{exercise}\\n:label: ex-a\\nQ\\n```")
    ['ex-a']
    """
    tokens = student_edition()._MYST.parse(text)  # the script's parser: CommonMark and colon fences
    return [
        m[1]
        for tok in tokens
        if re.match(r"\{exercise(-start)?\}", tok.info.strip())
        for m in re.finditer(r"^:label:\s*(\S+)\s*$", tok.content, re.M)
    ]


#: The expression of an ``{eval}`` role in a MyST text.
EVAL = re.compile(r"\{eval\}`([^`]+)`")


def expected_exercise_numbers(name: str) -> list[str]:
    """The site's numbers of the exercises of notebook ``name`` (``notebooks/02_linear_model``):
    its chapter's number, then the exercise's order in the chapter (``["2.1", "2.2", ...]``)."""
    import nbformat

    chapter = jupyterlab_cells().chapter_numbers(ROOT).get(name)
    cells = nbformat.read(ROOT / f"{name}.ipynb", as_version=4).cells
    count = sum(len(exercise_labels(c.source)) for c in cells if c.cell_type == "markdown")
    return [f"{chapter}.{k}" for k in range(1, count + 1)]


def answer_modules() -> list[str]:
    """The modules of the key (``answers/``) that register answers, from the registry itself."""
    import answers

    return sorted({answers.REGISTRY[label].compute.__module__ for label in answers.labels()})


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


def dependency_paths() -> list[str]:
    """The site directories of the running interpreter and those bikelib's dependencies come from."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    paths = [*site.getsitepackages(), sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]]
    for requirement in project["dependencies"]:
        spec = importlib.util.find_spec(requirement)
        locations = spec.submodule_search_locations or [spec.origin]  # a package, or one module (polib)
        paths += [str(Path(location).parent) for location in locations]
    assert not any(Path(p).resolve() == ROOT for p in paths)
    return list(dict.fromkeys(p for p in paths if Path(p).is_dir()))


def clean_environment(env_dir: Path, wheel: Path) -> tuple[Path, Path, dict[str, str]]:
    """A new virtual environment with only ``wheel`` installed, which then borrows the packages of
    the running interpreter (no download: the tests stay offline), through a path entry read after
    its own site-packages (plain paths: the ``.pth`` files there, such as an editable bikelib's, are
    not read). Returns its Python, its site-packages and the environment variables to run it with."""
    venv.create(env_dir, with_pip=False, symlinks=os.name != "nt")
    python = env_dir / ("Scripts/python.exe" if os.name == "nt" else "bin/python")
    install = [sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--no-index"]
    subprocess.run(
        [*install, "--force-reinstall", "-q", str(wheel)], check=True, capture_output=True, timeout=300
    )
    purelib = "import sysconfig; print(sysconfig.get_paths()['purelib'])"
    site_packages = Path(
        subprocess.run([str(python), "-c", purelib], capture_output=True, text=True).stdout.strip()
    )
    (site_packages / "zz_test_dependencies.pth").write_text("\n".join(dependency_paths()) + "\n")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "PYTHONSTARTUP")}
    env |= {"MPLBACKEND": "Agg", "MPLCONFIGDIR": str(env_dir / "mpl"), "PYTHONNOUSERSITE": "1"}
    return python, site_packages, env


def run_command(args: list[str], cwd: Path, env: dict[str, str] | None = None, timeout: float = 300) -> str:
    """Run a command, time-bound; its stdout, or a test failure that shows its output."""
    try:
        done = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{' '.join(map(str, args))} took more than {timeout} s")
    if done.returncode:
        pytest.fail(
            f"{' '.join(map(str, args))} failed ({done.returncode}):\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}"
        )
    return done.stdout


def shown_forms(value: float) -> set[str]:
    """How a value could be printed (2, 3, 4 or 6 decimals, 3, 4 or 6 significant digits), where that
    shows 3 significant digits or more: an integer such as 3, or 0.08 for 0.0755, is no giveaway."""
    forms = {f"{value:.2f}", f"{value:.3f}", f"{value:.4f}", f"{value:.6f}"}
    if abs(value - round(value)) > 1e-6:
        forms |= {f"{value:.3g}", f"{value:.4g}", f"{value:.6g}"}
    return {f for f in forms if "." in f and len(f.replace(".", "").lstrip("0")) >= 3}


def revealed(value: np.ndarray, text: str, integers: bool) -> list[str]:
    """The printed forms of an answer (each part, real and imaginary) that occur in ``text`` as numbers
    of their own; ``integers``: also a whole-number answer as a bare integer (in a short text)."""
    found = []
    for x in np.ravel(value):
        for part in {abs(float(x.real)), abs(float(x.imag))} - {0.0}:
            forms = shown_forms(part) | ({f"{part:.0f}"} if integers and part.is_integer() else set())
            found += [f for f in forms if re.search(rf"(?<![\d.]){re.escape(f)}(?!\d)", text)]
    return found


def code_without_words(source: str) -> str:
    """What a code cell does: its syntax tree with every string emptied, and without the line that
    sets the library's language (the Portuguese edition's two differences from the English)."""
    import ast

    class Blank(ast.NodeTransformer):
        def visit_Constant(self, node):
            return ast.Constant("") if isinstance(node.value, str) else node

    lines = [line for line in source.split("\n") if "set_language" not in line]
    return ast.dump(Blank().visit(ast.parse("\n".join(lines))))
