"""No stale results: a change to the library re-executes the notebooks.

The book executes notebooks inline while Sphinx reads them, and Sphinx reads
again only pages whose source changed. ``book/_ext/offline_site.py`` adds the
library (``bikelib/**/*.py``, ``requirements.txt``, ``pyproject.toml``) to
what decides that. A tiny book (``tests/fixtures/stale_book``, with its own
stand-in ``bikelib/``) is built three times with the real extension: the
notebook counts its executions. Its figure differs from run to run, as the
book's SVG figures do (they carry their date), and the site keeps only the
figure of the last execution.
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import ROOT

FIXTURE = ROOT / "tests" / "fixtures" / "stale_book"
JUPYTER_BOOK = Path(sys.executable).with_name("jupyter-book")

CONFIG = """title: stale results
only_build_toc_files: true
execute:
  execute_notebooks: inline
sphinx:
  local_extensions:
    offline_site: {ext}
  config:
    html_static_path: [static]
    mathjax_path: mathjax.js
"""


@pytest.mark.slow
def test_a_library_change_executes_the_notebooks_again(tmp_path):
    book = tmp_path / "book"
    shutil.copytree(FIXTURE, book)
    (book / "_config.yml").write_text(CONFIG.format(ext=ROOT / "book" / "_ext"))
    log = tmp_path / "executions.log"
    env = {**os.environ, "STALE_LOG": str(log)}

    def build() -> int:
        subprocess.run(
            [str(JUPYTER_BOOK), "build", str(book), "-W", "-n", "--keep-going"],
            check=True,
            env=env,
            capture_output=True,
            timeout=300,
        )
        return len(log.read_text().splitlines())

    assert build() == 1
    assert build() == 1, "an unchanged rebuild must not execute the notebook"
    model = book / "bikelib" / "model.py"
    model.write_text(model.read_text().replace("VERSION = 1", "VERSION = 2"))
    assert build() == 2, "a change to bikelib must execute the notebook again"
    assert build() == 2
    images = list((book / "_build" / "html" / "_images").iterdir())
    assert len(images) == 1, f"figures of earlier executions are left in the site: {images}"
    assert f"_images/{images[0].name}" in (book / "_build" / "html" / "counter.html").read_text()
    (book / "requirements.txt").write_text("numpy==2.4.6\n")
    assert build() == 3, "a change to the requirements must execute the notebook again"
    # a static file alone (the explorer's scripts): copied into the site, nothing executed
    script, served = book / "static" / "mathjax.js", book / "_build" / "html" / "_static" / "mathjax.js"
    assert served.read_text() == script.read_text()
    script.write_text(script.read_text() + "\n// changed\n")
    assert build() == 3, "a static file is no reason to execute the notebook"
    assert served.read_text() == script.read_text(), "the site serves the old script"
