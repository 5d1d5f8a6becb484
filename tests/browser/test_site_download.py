"""The site's download (book/_ext/site_download.py) is enough to run the notebooks.

The zip that ``make book`` puts on the site is unpacked into a temporary
folder. A new virtual environment there gets bikelib from the zip's wheel,
and borrows every other package from the environment running the tests,
whose versions must be the ones the zip's ``requirements.txt`` pins: what a
reader's ``pip install -r requirements.txt`` would install, without a
download (the tests run offline). Then a chapter notebook executes in that
environment, away from the repository.
"""

from __future__ import annotations

import importlib.metadata
import zipfile
from pathlib import Path

import nbformat
import pytest

from tests.conftest import ROOT, clean_environment, jupyterlab_cells, run_command, toc_notebooks

ZIP_NAME = "bicycle-book-notebooks.zip"
NOTEBOOK = "notebooks/02_linear_model.ipynb"  # quick, and with a figure


@pytest.fixture(scope="module")
def download(site: Path, tmp_path_factory) -> Path:
    archive = site / ZIP_NAME
    assert archive.is_file(), f"{ZIP_NAME} is not on the site"
    folder = tmp_path_factory.mktemp("download")
    with zipfile.ZipFile(archive) as z:
        z.extractall(folder)
    return folder


def test_the_download_holds_every_notebook_the_wheel_and_pinned_requirements(download):
    assert {f"{n}.ipynb" for n in toc_notebooks()} <= {
        str(p.relative_to(download)) for p in download.rglob("*.ipynb")
    }
    wheels = sorted(download.glob("bikelib-*.whl"))
    assert len(wheels) == 1
    requirements = (download / "requirements.txt").read_text().splitlines()
    assert requirements[-1] == f"./{wheels[0].name}"
    assert all("==" in line for line in requirements[:-1]) and len(requirements) >= 9
    # the graded sets' notebooks start with `import otter`: students get it with the rest
    assert any(line.startswith("otter-grader==") for line in requirements), requirements
    with zipfile.ZipFile(wheels[0]) as wheel:  # the encoded answers, not the key that computes them
        assert "bikelib/exercises/answers.json" in wheel.namelist()
        assert not [n for n in wheel.namelist() if n.startswith(("answers/", "assignments/"))]
    lab = jupyterlab_cells()
    chapters = lab.chapter_numbers(ROOT)
    for notebook in download.rglob("*.ipynb"):  # as committed: no outputs
        nb = nbformat.read(notebook, as_version=4)
        assert not [c for c in nb.cells if c.get("outputs")], notebook
        # what JupyterLab reads to hide solutions and number exercises as the site does
        chapter = chapters.get(f"notebooks/{notebook.stem}")
        assert lab.with_jupyterlab_cells(nb, chapter) == nb, f"{notebook.name} lacks its JupyterLab cells"


@pytest.mark.slow
def test_a_notebook_runs_with_the_wheel_and_the_pinned_versions(download):
    """The wheel of the zip in a new environment that borrows the test's own packages (offline),
    whose versions are those the zip's requirements.txt pins; then a chapter notebook executes."""
    *pins, wheel = (download / "requirements.txt").read_text().splitlines()
    assert {p.split("==")[0]: p.split("==")[1] for p in pins} == {
        p.split("==")[0]: importlib.metadata.version(p.split("==")[0]) for p in pins
    }
    readme = (download / "README.txt").read_text()
    assert "python3 -m venv .venv && .venv/bin/pip install -r requirements.txt" in readme
    python, site_packages, env = clean_environment(download / ".venv", download / wheel)
    env.pop("MPLBACKEND")  # the kernel's inline backend shows the figures, as for a reader
    where = run_command([str(python), "-c", "import bikelib; print(bikelib.__file__)"], download, env).strip()
    assert Path(where).is_relative_to(site_packages), f"bikelib came from {where}, not the wheel"
    out = download / "executed.ipynb"
    run_command(
        [str(python), "-m", "nbconvert", "--to", "notebook", "--execute", "--output", str(out), NOTEBOOK],
        download,
        env,
    )
    cells = nbformat.read(out, as_version=4).cells
    assert not [o for c in cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert sum(o.get("output_type") == "display_data" for c in cells for o in c.get("outputs", [])) >= 1


def test_the_checksum_on_the_site_is_the_zips(site: Path):
    """``bicycle-book-notebooks.zip.sha256`` holds the zip's SHA-256, as ``sha256sum -c`` checks it
    (it once held a fingerprint of the build's inputs, so a reader was told the zip was corrupt)."""
    import hashlib
    import shutil
    import subprocess

    checksum = (site / f"{ZIP_NAME}.sha256").read_text()
    assert checksum == f"{hashlib.sha256((site / ZIP_NAME).read_bytes()).hexdigest()}  {ZIP_NAME}\n"
    if shutil.which("sha256sum"):
        done = subprocess.run(
            ["sha256sum", "-c", f"{ZIP_NAME}.sha256"], cwd=site, capture_output=True, text=True
        )
        assert done.returncode == 0 and "OK" in done.stdout, done.stdout + done.stderr
