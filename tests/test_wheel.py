"""bikelib as a package: its metadata, its wheel, and the wheel in a clean environment.

The slow test builds the wheel from a copy of the sources (so that nothing is
written into the repository), installs it into a new virtual environment
that does not see the repository, imports every module from there and checks
one exercise. The environment borrows only the dependencies (NumPy, SciPy,
SymPy, control, matplotlib) of the interpreter running the tests, through a
path entry added after the wheel is installed: no download, and bikelib
itself can only come from the wheel.
"""

import importlib.metadata
import importlib.util
import json
import shutil
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest
import yaml

import bikelib
from tests.conftest import clean_environment, run_command

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def repository_modules() -> set[str]:
    """Every module of bikelib in the repository, by its dotted name."""
    names = set()
    for path in (ROOT / "bikelib").rglob("*.py"):
        parts = path.relative_to(ROOT).with_suffix("").parts
        names.add(".".join(parts[:-1] if parts[-1] == "__init__" else parts))
    return names


def test_version_is_written_once_and_cited():
    project = PYPROJECT["project"]
    assert "version" not in project and "version" in project["dynamic"]
    assert PYPROJECT["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "bikelib.__version__"}
    citation = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    assert citation["cff-version"] == "1.2.0"
    assert str(citation["version"]) == bikelib.__version__
    assert (
        citation["message"] and citation["title"] and citation["authors"] == [{"name": "The bikelib authors"}]
    )
    assert "BSD-3-Clause" in citation["license"] and project["license"] == "BSD-3-Clause"
    assert [r["doi"] for r in citation["references"]] == ["10.1098/rspa.2007.1857"]
    for name in project["license-files"]:
        assert (ROOT / name).is_file()


def build_wheel(tmp_path: Path) -> Path:
    """The wheel of bikelib, built without isolation from a copy of the sources."""
    required = next(r for r in PYPROJECT["build-system"]["requires"] if r.startswith("setuptools"))
    minimum = int(required.split(">=")[1])
    have = importlib.metadata.version("setuptools")
    if int(have.split(".")[0]) < minimum:
        pytest.fail(
            f"setuptools {have} is installed, the build needs {required} (pyproject.toml): "
            "install requirements.txt again"
        )
    source = tmp_path / "source"
    source.mkdir()
    for name in ("pyproject.toml", "README.md", *PYPROJECT["project"]["license-files"]):
        shutil.copy(ROOT / name, source / name)
    shutil.copytree(
        ROOT / "bikelib",
        source / "bikelib",
        ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "*.egg-info"),
    )
    dist = tmp_path / "dist"
    run_command(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "--no-index",
            "-q",
            "-w",
            str(dist),
            str(source),
        ],
        cwd=tmp_path,
    )
    (wheel,) = dist.glob("bikelib-*.whl")
    return wheel


CHECK_INSTALLED = """
import importlib, importlib.metadata, json, pkgutil, sys
import bikelib
modules = sorted(m.name for m in pkgutil.walk_packages(bikelib.__path__, "bikelib."))
for name in modules:
    importlib.import_module(name)
from bikelib import benchmark, canonical_matrices
from bikelib.exercises import check
right = check("ex-mass-entry-by-hand", float(canonical_matrices(benchmark())[0][0, 0]))
print(right)
print(json.dumps({"file": bikelib.__file__, "modules": ["bikelib", *modules], "right": right.correct,
                  "version": importlib.metadata.version("bikelib"), "prefix": sys.prefix}))
"""


@pytest.mark.slow
def test_wheel_installs_every_module_into_a_clean_environment(tmp_path):
    wheel = build_wheel(tmp_path)
    version = bikelib.__version__
    assert wheel.name == f"bikelib-{version}-py3-none-any.whl"

    # the wheel: every module, the licence, the metadata; nothing else
    with zipfile.ZipFile(wheel) as archive:
        names = archive.namelist()
        metadata = archive.read(f"bikelib-{version}.dist-info/METADATA").decode()
    modules = {n[:-3].removesuffix("/__init__").replace("/", ".") for n in names if n.endswith(".py")}
    assert modules == repository_modules()
    assert all(n.startswith(("bikelib/", f"bikelib-{version}.dist-info/")) for n in names), names
    assert f"bikelib-{version}.dist-info/licenses/LICENSE" in names
    # the encoded answers, and no function that computes one: the key (answers/) stays out
    assert "bikelib/exercises/answers.json" in names
    assert [n for n in names if n.startswith("bikelib/exercises/")] == [
        "bikelib/exercises/__init__.py",
        "bikelib/exercises/answers.json",
    ]
    for line in (
        f"Version: {version}",
        "License-Expression: BSD-3-Clause",
        "Requires-Python: >=3.11",
        "Author: The bikelib authors",
        "Provides-Extra: io",
        "Programming Language :: Python :: 3.11",
    ):
        assert line in metadata.splitlines() or f"Classifier: {line}" in metadata.splitlines(), line

    env_dir = tmp_path / "venv"
    python, site_packages, env = clean_environment(env_dir, wheel)
    outside = tmp_path / "elsewhere"  # a working directory outside the repository
    outside.mkdir()
    output = run_command([str(python), "-c", CHECK_INSTALLED], cwd=outside, env=env).strip().splitlines()
    assert output[0].startswith("Correct: ex-mass-entry-by-hand"), output
    report = json.loads(output[-1])

    imported_from = Path(report["file"]).resolve()
    assert imported_from.is_relative_to(site_packages.resolve()), imported_from
    assert not imported_from.is_relative_to(ROOT), imported_from
    assert Path(report["prefix"]).resolve() == env_dir.resolve()
    assert set(report["modules"]) == repository_modules()
    assert report["right"] is True and report["version"] == version
