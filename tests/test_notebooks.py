"""The notebooks as committed: in the table of contents, and without outputs."""

import nbformat
import pytest

from tests.conftest import ROOT, toc_notebooks

NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def test_every_notebook_is_in_the_toc_and_back():
    """nbval runs notebooks/; this makes that the same set as _toc.yml's."""
    on_disk = {str(p.relative_to(ROOT).with_suffix("")) for p in NOTEBOOKS}
    in_toc = set(toc_notebooks())
    assert in_toc, "no notebook in _toc.yml"
    assert on_disk == in_toc, (on_disk - in_toc, in_toc - on_disk)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_committed_without_outputs(path):
    nb = nbformat.read(path, as_version=4)
    dirty = [i for i, c in enumerate(nb.cells)
             if c.cell_type == "code" and (c.outputs or c.execution_count)]
    assert not dirty, f"{path.name}: cells {dirty} have outputs; clear them before committing"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_has_hidden_asserts(path):
    """Key numbers are asserted in hidden cells, so a wrong number fails."""
    nb = nbformat.read(path, as_version=4)
    hidden = [c for c in nb.cells if c.cell_type == "code"
              and "remove-cell" in c.metadata.get("tags", []) and "assert" in c.source]
    assert hidden, f"{path.name} has no hidden assert cell (tag remove-cell)"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_has_no_path_tricks(path):
    text = path.read_text()
    assert "sys.path" not in text, f"{path.name} manipulates sys.path; import bikelib instead"
