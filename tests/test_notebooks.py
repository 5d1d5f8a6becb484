"""The notebooks as committed: in the table of contents, without outputs, and
written for the person who reads them (in JupyterLab as on the site).

These checks read the notebooks' sources only (no kernel), so they are fast;
``tests/browser/test_jupyterlab.py`` then runs every notebook in a real
JupyterLab, and the site tests look at the built pages.
"""

from __future__ import annotations

import ast
import builtins
import re
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

from tests.conftest import EVAL, ROOT, jupyterlab_cells, toc_notebooks

NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))

#: Tags that keep a cell's source off the page. Such a cell only checks.
HIDDEN_TAGS = {"remove-cell", "remove-input", "hide-input", "hide-cell"}

#: MyST that jupyterlab-myst cannot show as text in a notebook on its own:
#: glue (not rendered there), numbered references (unresolved across
#: notebooks: write {ref}`words <label>`), a tilde in a Python role (shown
#: literally), and inline numbers from a glue store.
RAW_IN_JUPYTERLAB = {
    r"\{glue(:\w+)?\}": 'glue is not rendered in JupyterLab: use {eval}`f"{x:.4f}"`',
    r"\{numref\}": "{numref} reads as its label in JupyterLab: use {ref}`words <label>`",
    r"\{py:\w+\}`~": "a ~ in a Python role is shown literally in JupyterLab: give the full name",
    r"\{doc\}": "{doc} reads as a path in JupyterLab: use {ref}`words <label>`",
    r"```\{glue": "glue is not rendered in JupyterLab: make the figure an output of its cell",
}

#: What visible code must not do: it is code a student would write.
#: (A worked solution may check itself, e.g. ``assert check("ex-...", x)``.)
PLUMBING = {
    r"\bglue\(": "glue() is build plumbing",
    r"\bplt\.close\(": "plt.close() is plumbing: show the figure with plt.show()",
    r"^\s*assert\b": "checks belong in a hidden cell (tag remove-cell) or in tests/",
    r"np\.testing\.": "checks belong in a hidden cell (tag remove-cell) or in tests/",
    r"\bperf_counter\b|\btimeit\b|\btime\.time\(|%%?time": "timings belong in `make bench`",
}


def _cells(path):
    return nbformat.read(path, as_version=4).cells


def _tags(cell) -> set[str]:
    return set(cell.metadata.get("tags", []))


def _hidden(cell) -> bool:
    return bool(_tags(cell) & HIDDEN_TAGS)


def _python(source: str) -> ast.Module:
    """A code cell as Python (IPython magics and shell lines dropped)."""
    lines = ["" if line.lstrip().startswith(("%", "!")) else line for line in source.splitlines()]
    return ast.parse("\n".join(lines))


def _bound(tree: ast.AST) -> set[str]:
    """Names a cell binds at its top level (assignments, imports, defs, loops, with)."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            names.add(node.id)
        elif isinstance(node, (ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef)):
            names.add(node.name)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names.update((a.asname or a.name).split(".")[0] for a in node.names)
    return names


def _loaded(tree: ast.AST) -> set[str]:
    return {n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)}


def name_leaks(cells) -> list[str]:
    """Names that visible code or ``{eval}`` uses but only hidden cells define.

    >>> from nbformat.v4 import new_code_cell as code, new_markdown_cell as md
    >>> hidden = code("x = 1", metadata={"tags": ["remove-cell"]})
    >>> name_leaks([hidden, code("print(x)")])
    ['cell 1 uses x, defined only in a hidden cell']
    >>> name_leaks([hidden, md("{eval}`x`")])
    ['cell 1 uses x, defined only in a hidden cell']
    >>> name_leaks([code("x = 1"), hidden, code("print(x)")])
    []
    """
    visible: set[str] = set(dir(builtins))
    hidden_only: set[str] = set()
    leaks = []
    for i, cell in enumerate(cells):
        if cell.cell_type == "markdown":
            used = set()
            for expr in EVAL.findall(cell.source):
                used |= _loaded(ast.parse(expr, mode="eval"))
        elif cell.cell_type == "code":
            tree = _python(cell.source)
            if _hidden(cell):
                hidden_only |= _bound(tree) - visible
                continue
            used = _loaded(tree)
            visible |= _bound(tree)
            hidden_only -= _bound(tree)
        else:
            continue
        leaks += [f"cell {i} uses {n}, defined only in a hidden cell" for n in sorted(used & hidden_only)]
    return leaks


def test_every_notebook_is_in_the_toc_and_back():
    """nbval runs notebooks/; this makes that the same set as _toc.yml's."""
    on_disk = {str(p.relative_to(ROOT).with_suffix("")) for p in NOTEBOOKS}
    in_toc = set(toc_notebooks())
    assert in_toc, "no notebook in _toc.yml"
    assert on_disk == in_toc, (on_disk - in_toc, in_toc - on_disk)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_committed_without_outputs(path):
    dirty = [
        i for i, c in enumerate(_cells(path)) if c.cell_type == "code" and (c.outputs or c.execution_count)
    ]
    assert not dirty, f"{path.name}: cells {dirty} have outputs; clear them before committing"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_has_hidden_asserts(path):
    """Key numbers are asserted in hidden cells, so a wrong number fails."""
    hidden = [c for c in _cells(path) if c.cell_type == "code" and _hidden(c) and "assert" in c.source]
    assert hidden, f"{path.name} has no hidden assert cell (tag remove-cell)"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_has_no_path_tricks(path):
    text = path.read_text()
    assert "sys.path" not in text, f"{path.name} manipulates sys.path; import bikelib instead"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_markdown_reads_in_jupyterlab(path):
    """No MyST that JupyterLab (with jupyterlab-myst) would show as raw markup."""
    found = [
        f"cell {i}: {why}"
        for i, c in enumerate(_cells(path))
        if c.cell_type == "markdown"
        for pattern, why in RAW_IN_JUPYTERLAB.items()
        if re.search(pattern, c.source)
    ]
    assert not found, f"{path.name}:\n" + "\n".join(found)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_visible_code_is_code_a_student_would_write(path):
    found = [
        f"cell {i}: {why}"
        for i, c in enumerate(_cells(path))
        if c.cell_type == "code" and not _hidden(c)
        for pattern, why in PLUMBING.items()
        if re.search(pattern, c.source, re.M)
        # a worked solution may assert its own answer (assert check(...))
        and not ("solution" in _tags(c) and why.startswith("checks belong"))
    ]
    assert not found, f"{path.name}:\n" + "\n".join(found)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_name_leaks_from_hidden_cells(path):
    """Copying the visible cells alone gives code that runs."""
    leaks = name_leaks(_cells(path))
    assert not leaks, f"{path.name}:\n" + "\n".join(leaks)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_hidden_cells_only_check(path):
    """A hidden cell asserts; it shows nothing and defines nothing the reader needs."""
    bad = [
        i
        for i, c in enumerate(_cells(path))
        if c.cell_type == "code"
        and _hidden(c)
        and not re.search(r"^\s*(assert|np\.testing\.)", c.source, re.M)
    ]
    assert not bad, f"{path.name}: hidden cells {bad} do not assert anything"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_figures_are_outputs_with_caption_name_and_alt(path):
    """A figure is its cell's output: numbered and captioned on the site by the
    cell's ``mystnb`` metadata, with alt text that says what it shows."""
    problems = []
    for i, c in enumerate(_cells(path)):
        if c.cell_type != "code" or "plt.show()" not in c.source:
            continue
        meta = c.metadata.get("mystnb", {})
        alt = meta.get("image", {}).get("alt", "")
        if len(alt.split()) < 4 or re.search(r"\.(png|svg)\b|_images/", alt):
            problems.append(f"cell {i}: mystnb.image.alt must describe the figure in words")
        if c.source.count("plt.show()") != 1:
            problems.append(f"cell {i}: one figure (one plt.show()) per cell")
        if "solution" in _tags(c):
            continue
        fig = meta.get("figure", {})
        if not fig.get("name", "").startswith("fig-") or not fig.get("caption"):
            problems.append(f"cell {i}: mystnb.figure needs a name fig-... and a caption")
    assert not problems, f"{path.name}:\n" + "\n".join(problems)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_solutions_are_tagged_and_collapsed_in_jupyterlab(path):
    """Every cell of a gated solution carries the tag ``solution`` (the student
    edition removes them) and stays closed in JupyterLab after Run All.

    JupyterLab shows again the source of a markdown cell it runs, so prose
    of a solution sits in closed dropdowns: in the body of its
    ``{solution-start}`` or, after the solution's code, in a
    ``{dropdown}``. Code cells keep ``source_hidden`` (collapsed) when run.
    """
    problems, inside = [], False
    for i, c in enumerate(_cells(path)):
        starts = c.cell_type == "markdown" and "{solution-start}" in c.source
        ends = c.cell_type == "markdown" and "{solution-end}" in c.source
        inside = inside or starts
        if inside:
            if "solution" not in _tags(c):
                problems.append(f"cell {i}: inside a solution without the tag 'solution'")
            if c.cell_type == "code" and not c.metadata.get("jupyter", {}).get("source_hidden"):
                problems.append(f"cell {i}: set metadata jupyter.source_hidden = true")
            if (
                c.cell_type == "markdown"
                and not (starts or ends)
                and not re.match(r"^(:{3,}|`{3,})\{dropdown\}", c.source)
            ):
                problems.append(
                    f"cell {i}: prose of a solution goes into a {{dropdown}} (or the "
                    "solution-start body), which JupyterLab keeps closed"
                )
            if starts and re.search(r"^```\s*$(?![\s\S]*^```)[\s\S]*\S", c.source, re.M):
                problems.append(f"cell {i}: text after the solution-start fence shows in JupyterLab")
        if ends:
            inside = False
    assert not problems, f"{path.name}:\n" + "\n".join(problems)


def test_every_notebook_has_its_jupyterlab_cells():
    """The numbering and the solutions' gates that JupyterLab reads are in place
    (``scripts/jupyterlab_cells.py`` writes them; a new exercise needs a run)."""
    stale = [
        path.name
        for path, chapter in jupyterlab_cells().notebooks(ROOT).items()
        if jupyterlab_cells().with_jupyterlab_cells(nb := nbformat.read(path, as_version=4), chapter) != nb
    ]
    assert not stale, f"{stale}: run python scripts/jupyterlab_cells.py"


def test_the_gate_check_sees_a_missing_gate():
    """Positive control: a solution without its gate, or a chapter without its numbering, is stale."""
    lab = jupyterlab_cells()
    nb = nbformat.read(ROOT / "notebooks" / "02_linear_model.ipynb", as_version=4)
    assert lab.with_jupyterlab_cells(nb, 2) == nb
    nb.cells = [c for c in nb.cells if c.source.strip() != lab.GATE_OPEN]
    assert lab.with_jupyterlab_cells(nb, 2) != nb
    assert lab.with_jupyterlab_cells(lab.with_jupyterlab_cells(nb, 2), 3) != lab.with_jupyterlab_cells(nb, 2)


def test_chapter_files_are_named_by_their_chapter_number():
    """``NN_topic.ipynb`` is chapter NN of the site; unnumbered pages have no number."""
    numbers = jupyterlab_cells().chapter_numbers(ROOT)
    wrong = []
    for name in toc_notebooks():
        prefix = re.match(r"(\d+)_", Path(name).name)
        number = numbers.get(name)
        if (int(prefix[1]) if prefix else None) != number:
            wrong.append(f"{name}: chapter {number}, file number {prefix[1] if prefix else None}")
    assert not wrong, "\n".join(wrong)


@pytest.mark.slow  # a few seconds: make test runs it, make check does not
def test_jupyterlab_and_jupyterlab_myst_declare_each_other_compatible():
    """``jupyter labextension list`` marks an extension built for another JupyterLab 'not compatible'."""
    out = subprocess.run(
        [sys.executable, "-m", "jupyterlab.labextensions", "list"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    text = re.sub(r"\x1b\[[0-9;]*m", "", out.stdout + out.stderr)
    assert re.search(r"jupyterlab-myst v[\d.]+ enabled OK", text), text
    assert "not compatible" not in text, text
