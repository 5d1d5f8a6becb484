"""Sphinx extension: the site offers everything a reader needs to run its notebooks.

A reader of the site has no repository, and a downloaded notebook imports
``bikelib``, which is not on PyPI. At the end of an HTML build this writes
``bicycle-book-notebooks.zip`` into the site's root, with

- the book's notebooks, as committed (without outputs);
- ``bikelib``'s wheel, built from the sources by pip (``--no-build-isolation``:
  offline, with the setuptools pinned in ``requirements.txt``);
- ``requirements.txt``: the wheel, and the versions pinned by the book's own
  ``requirements.txt`` of bikelib's dependencies and of JupyterLab;
- ``README.txt`` with the two commands that the intro also gives.

It also copies the book's PDF (``make pdf``: ``_build/latex/book.pdf``) to
``book.pdf`` in the site, when it has been built.

No configuration option of Sphinx or Jupyter Book builds a wheel or a zip.
The zip is written again only when one of its inputs changed (its
fingerprint is stored beside it), so an unchanged rebuild stays fast.
"""

from __future__ import annotations

import hashlib
import importlib.util
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
import zipfile
from pathlib import Path
from typing import Any

from sphinx.application import Sphinx
from sphinx.errors import ExtensionError

#: The download, at the root of the HTML site.
ZIP_NAME = "bicycle-book-notebooks.zip"
#: What runs the notebooks and the graded sets (otter's checks) besides bikelib's own dependencies.
NOTEBOOK_TOOLS = ("jupyterlab", "jupyterlab-myst", "ipykernel", "ipywidgets", "otter-grader")
#: The sources of the wheel.
PACKAGE_SOURCES = ("bikelib", "pyproject.toml", "README.md", "LICENSE")

README = """\
The notebooks of "Bicycle stability and control", ready to run.

With Python 3.11 or newer, in this folder:

    python3 -m venv .venv && .venv/bin/pip install -r requirements.txt
    .venv/bin/jupyter lab notebooks

(On Windows: .venv\\Scripts\\pip and .venv\\Scripts\\jupyter.) The first
command installs the library bikelib (the wheel in this folder) and the
versions of NumPy, SciPy, SymPy, python-control, matplotlib and JupyterLab
that the book was built with, and otter-grader, which the graded problem sets
use for their checks; the second opens the notebooks in JupyterLab.
"""


def _name(requirement: str) -> str:
    """The normalised project name of a requirement line (``Jupyterlab_Myst==2.7`` -> ``jupyterlab-myst``)."""
    return re.sub(r"[-_.]+", "-", re.split(r"[<>=!~\[; ]", requirement.strip(), maxsplit=1)[0]).lower()


def pinned_requirements(root: Path) -> list[str]:
    """The lines of ``requirements.txt`` that pin bikelib's dependencies and :data:`NOTEBOOK_TOOLS`."""
    project = tomllib.loads((root / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    wanted = {_name(r) for r in project["dependencies"]} | set(NOTEBOOK_TOOLS)
    lines = (root / "requirements.txt").read_text(encoding="utf-8").splitlines()
    pins = [line.strip() for line in lines if "==" in line and _name(line) in wanted]
    missing = wanted - {_name(p) for p in pins}
    if missing:
        raise ExtensionError(
            f"requirements.txt pins no version of {sorted(missing)}, which the download needs"
        )
    return pins


def package_root() -> Path:
    """The folder of bikelib's ``pyproject.toml``: the repository, also when the book built is a copy
    without the library (the student edition's sources)."""
    root = Path(importlib.util.find_spec("bikelib").origin).parents[1]
    if not (root / "pyproject.toml").is_file():
        raise ExtensionError(f"bikelib at {root} is not installed from its sources (no pyproject.toml there)")
    return root


def build_wheel(root: Path, dest: Path) -> Path:
    """bikelib's wheel, built by pip from a copy of the sources (the repository stays untouched)."""
    with tempfile.TemporaryDirectory() as tmp:
        for name in PACKAGE_SOURCES:
            (shutil.copytree if (root / name).is_dir() else shutil.copy)(root / name, Path(tmp) / name)
        command = [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w"]
        done = subprocess.run([*command, str(dest), tmp], capture_output=True, text=True)
        if done.returncode:
            raise ExtensionError(f"building bikelib's wheel for the download failed:\n{done.stderr}")
    return next(dest.glob("bikelib-*.whl"))


def _fingerprint(files: list[Path]) -> str:
    digest = hashlib.sha256()
    for path in files:
        digest.update(str(path).encode() + path.read_bytes())
    return digest.hexdigest()


def write_checksum(archive: Path) -> Path:
    """Write ``<archive>.sha256``: the archive's SHA-256 in the form ``sha256sum -c`` checks."""
    digest = hashlib.sha256(archive.read_bytes()).hexdigest()
    checksum = archive.with_name(archive.name + ".sha256")
    checksum.write_text(f"{digest}  {archive.name}\n")
    return checksum


def write_download(app: Sphinx, exception: Exception | None) -> None:
    """Write the zip into the HTML output, unless it is there with the same inputs; copy the PDF."""
    if exception is not None or app.builder.format != "html":
        return
    root, env = package_root(), app.env
    pdf = Path(app.outdir).parent / "latex" / "book.pdf"
    if pdf.is_file():
        shutil.copy(pdf, Path(app.outdir, "book.pdf"))
    notebooks = sorted(
        Path(env.doc2path(d)) for d in env.found_docs if str(env.doc2path(d)).endswith(".ipynb")
    )
    package = [f for f in (root / "bikelib").rglob("*") if f.is_file() and "__pycache__" not in f.parts]
    inputs = sorted(package) + [root / n for n in PACKAGE_SOURCES[1:]]
    inputs += [root / "requirements.txt", *notebooks]
    # the inputs' fingerprint is kept beside the doctrees (no reader gets it); the site gets the
    # zip's own SHA-256, which `sha256sum -c bicycle-book-notebooks.zip.sha256` checks
    target, stamp = Path(app.outdir, ZIP_NAME), Path(app.doctreedir, ZIP_NAME + ".inputs")
    fingerprint = _fingerprint(inputs)
    if target.is_file() and stamp.is_file() and stamp.read_text() == fingerprint:
        write_checksum(target)
        return
    with tempfile.TemporaryDirectory() as tmp:
        wheel = build_wheel(root, Path(tmp))
        requirements = "\n".join([*pinned_requirements(root), f"./{wheel.name}"]) + "\n"
        with zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as archive:
            archive.writestr("README.txt", README)
            archive.writestr("requirements.txt", requirements)
            archive.write(wheel, wheel.name)
            for path in notebooks:
                archive.write(path, str(path.relative_to(app.srcdir)))
    write_checksum(target)
    stamp.write_text(fingerprint)


def setup(app: Sphinx) -> dict[str, Any]:
    app.connect("build-finished", write_download)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
