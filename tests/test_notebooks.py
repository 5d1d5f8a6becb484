"""The notebooks as committed: in the table of contents, and without outputs."""

from pathlib import Path

import nbformat
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


def _toc_files(entries):
    for entry in entries:
        if "file" in entry:
            yield entry["file"]
        for key in ("parts", "chapters", "sections"):
            yield from _toc_files(entry.get(key, []))


def toc_notebooks() -> set[str]:
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    files = [toc["root"], *_toc_files(toc.get("parts", []) + toc.get("chapters", []))]
    return {f for f in files if (ROOT / f"{f}.ipynb").exists()}


NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def test_every_notebook_is_in_the_toc_and_back():
    """nbval runs notebooks/; this makes that the same set as _toc.yml's."""
    on_disk = {str(p.relative_to(ROOT).with_suffix("")) for p in NOTEBOOKS}
    in_toc = toc_notebooks()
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
