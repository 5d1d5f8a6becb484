"""The cells that only JupyterLab reads, written into every chapter notebook.

The site (myst-nb) leaves out every cell tagged ``remove-cell``, so these
cells shape what a student sees in JupyterLab (with jupyterlab-myst) and
nothing else:

- **the chapter's numbering**: a first cell of MyST front matter that numbers
  exercises and equations as the site does (``Exercise 2.1`` in chapter 2),
  from the chapter's place in ``_toc.yml``;
- **a closed gate around each solution**: a heading ``Solution`` just before
  its ``{solution-start}``, collapsed (JupyterLab hides every cell under a
  collapsed heading, outputs included, also after Run All), and a heading
  just after its ``{solution-end}`` where the hidden part ends. Both carry the
  tag ``solution`` too, so that the student edition removes them with the
  solution.

Code cells that JupyterLab should keep collapsed get the metadata for it:
hidden checks (``remove-cell``) and a solution's code keep their source and
outputs hidden when the notebook opens. JupyterLab shows a collapsed cell as
its first line, so a hidden check starts with a comment that says what it
is (:data:`CHECK_HEADER`), not with an ``assert``.

Usage::

    python scripts/jupyterlab_cells.py           # write the cells into notebooks/
    python scripts/jupyterlab_cells.py --check   # exit 1 and name the notebooks that lack them

``tests/test_notebooks.py`` runs the check, so a new exercise or chapter
that lacks its cells fails the tests.
"""

from __future__ import annotations

import argparse
import copy
import re
import sys
from pathlib import Path

import nbformat
from sphinx_external_toc.parsing import parse_toc_yaml

ROOT = Path(__file__).resolve().parents[1]

#: The tags of a cell that the site leaves out and the student edition removes with the solution.
GATE_TAGS = ["solution", "remove-cell"]
#: The heading that hides a solution (collapsed) and the one where the hidden part ends.
GATE_OPEN = "###### Solution"
GATE_CLOSE = "###### End of the solution"
#: JupyterLab's own metadata for a heading whose cells are hidden.
COLLAPSED = "jp-MarkdownHeadingCollapsed"
#: The front matter that numbers a chapter's exercises and equations in JupyterLab.
NUMBERING = '---\nnumbering:\n  enumerator: "{chapter}.%s"\n---'
NUMBERING_ID = "jupyterlab-numbering"

#: The first line of a hidden check: JupyterLab shows a collapsed cell as its first line.
CHECK_HEADER = "# A check of the numbers above (the site leaves this cell out)"

_SOLUTION_START = re.compile(r"\{solution-start\}\s+(\S+)")


def chapter_numbers(src: Path = ROOT) -> dict[str, int]:
    """The number of every numbered chapter of ``_toc.yml``, by document name.

    Jupyter Book numbers the chapters of the numbered parts one after the
    other, across parts; the chapters of unnumbered parts have no number.

    Parameters
    ----------
    src
        The book's root folder, which holds ``_toc.yml``.

    Returns
    -------
    dict
        Document name without suffix (``notebooks/02_linear_model``) to its number.
    """
    site = parse_toc_yaml(Path(src) / "_toc.yml")
    numbers: dict[str, int] = {}
    for tree in site[site.root.docname].subtrees:
        if tree.numbered:
            for item in tree.items:
                numbers[str(item)] = len(numbers) + 1
    return numbers


def _is_gate(cell: nbformat.NotebookNode) -> bool:
    return cell.cell_type == "markdown" and cell.source.strip() in (GATE_OPEN, GATE_CLOSE)


def _is_numbering(cell: nbformat.NotebookNode) -> bool:
    return cell.get("id") == NUMBERING_ID


def is_jupyterlab_only(cell: nbformat.NotebookNode) -> bool:
    """Whether ``cell`` is one of the cells that this script writes (numbering or a solution's gate).

    Parameters
    ----------
    cell
        A notebook cell.

    Returns
    -------
    bool
        True for the numbering front matter and the two headings around a solution.
    """
    return _is_gate(cell) or _is_numbering(cell)


def _markdown(source: str, cell_id: str, tags: list[str], **metadata: object) -> nbformat.NotebookNode:
    cell = nbformat.v4.new_markdown_cell(source, metadata={**metadata, "tags": list(tags)})
    cell.id = cell_id
    return cell


def with_jupyterlab_cells(nb: nbformat.NotebookNode, chapter: int | None) -> nbformat.NotebookNode:
    """A copy of ``nb`` with the cells that JupyterLab reads, written anew.

    Parameters
    ----------
    nb
        A chapter notebook (with or without these cells already).
    chapter
        The chapter's number, or None for an unnumbered page (no numbering cell).

    Returns
    -------
    nbformat.NotebookNode
        The notebook with the numbering cell first, a gate around each
        ``{solution-start}`` ... ``{solution-end}``, and hidden checks and
        solution code collapsed.
    """
    out = copy.deepcopy(nb)
    cells = [c for c in out.cells if not is_jupyterlab_only(c)]
    result = []
    if chapter is not None:
        result.append(_markdown(NUMBERING.format(chapter=chapter), NUMBERING_ID, ["remove-cell"]))
    label = None
    for cell in cells:
        tags = cell.metadata.get("tags", [])
        if cell.cell_type == "code" and ("remove-cell" in tags or "solution" in tags):
            cell.metadata.setdefault("jupyter", {}).update(source_hidden=True, outputs_hidden=True)
        if cell.cell_type == "code" and "remove-cell" in tags and "solution" not in tags:
            if not cell.source.startswith(CHECK_HEADER):
                cell.source = f"{CHECK_HEADER}\n{cell.source}"
        start = _SOLUTION_START.search(cell.source) if cell.cell_type == "markdown" else None
        if start:
            label = start.group(1)
            result.append(_markdown(GATE_OPEN, f"{label}-gate", GATE_TAGS, **{COLLAPSED: True}))
        result.append(cell)
        if label and cell.cell_type == "markdown" and "{solution-end}" in cell.source:
            result.append(_markdown(GATE_CLOSE, f"{label}-gate-end", GATE_TAGS))
            label = None
    out.cells = result
    return out


def notebooks(src: Path = ROOT) -> dict[Path, int | None]:
    """The book's notebooks and their chapter numbers (None where unnumbered)."""
    numbers = chapter_numbers(src)
    docs = parse_toc_yaml(Path(src) / "_toc.yml")
    paths = (Path(src) / f"{name}.ipynb" for name in docs)
    return {p: numbers.get(str(p.relative_to(src).with_suffix(""))) for p in paths if p.exists()}


def main(argv: list[str] | None = None) -> int:
    """Write (or with ``--check``, only check) the JupyterLab cells of every notebook."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--check", action="store_true", help="write nothing; exit 1 if a notebook lacks its cells"
    )
    args = parser.parse_args(argv)
    stale = []
    for path, chapter in notebooks().items():
        nb = nbformat.read(path, as_version=4)
        new = with_jupyterlab_cells(nb, chapter)
        if new != nb:
            stale.append(path.relative_to(ROOT))
            if not args.check:
                nbformat.write(new, path)
    verb = "lack their JupyterLab cells (run python scripts/jupyterlab_cells.py)" if args.check else "updated"
    for path in stale:
        print(f"{path}: {verb}")
    return 1 if args.check and stale else 0


if __name__ == "__main__":
    sys.exit(main())
