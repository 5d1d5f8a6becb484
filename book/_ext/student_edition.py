"""Sphinx extension: the student edition is the book's own build, written without its solutions.

With the configuration value ``student_edition`` true (``scripts/student_edition.py`` sets it;
the book's build leaves it false), every page loses, as it is written, its solutions: each
sphinx-exercise ``solution`` (a ``{solution}``, or a gated ``{solution-start}`` ...
``{solution-end}``, which sphinx-exercise merges into one node) and each notebook cell tagged
``solution``. The search index is made from the pages as written, so it loses them too.

The value is registered with no rebuild: reading the sources (executing the notebooks) does not
depend on it. So the student edition, given a copy of the book's ``.doctrees``, reuses the
executions of ``make book`` and writes its pages only, as ``make pdf`` does. Since ``make pdf``
pickles the environment again with its own settings, the HTML build keeps a copy of its own
(``environment-html.pickle``), which the student edition starts from.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

from docutils import nodes
from sphinx.application import Sphinx
from sphinx_exercise.nodes import solution_node

#: The copy of the HTML build's environment, in the doctrees (scripts/student_edition.py reads this name).
HTML_ENVIRONMENT = "environment-html.pickle"
#: The tag of a notebook's solution cells (CONTRIBUTING.md); myst-nb gives a cell a class per tag.
TAG_CLASS = "tag_solution"


def is_solution(node: nodes.Node) -> bool:
    """A solution of sphinx-exercise, or a notebook cell tagged ``solution``."""
    return isinstance(node, solution_node) or (
        isinstance(node, nodes.container) and TAG_CLASS in node.get("classes", [])
    )


def remove_solutions(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    """Drop every solution of the page ``docname`` (student edition only)."""
    if not app.config.student_edition:
        return
    for node in list(doctree.findall(is_solution)):
        if node.parent is not None:
            node.parent.remove(node)


def keep_html_environment(app: Sphinx, exception: Exception | None) -> None:
    """After the book's HTML build, keep a copy of its pickled environment for the student edition.

    ``make pdf`` reuses the same doctrees and pickles the environment again with the LaTeX
    builder's settings (``numfig_secnum_depth``), which the next HTML build would take for a
    changed configuration, reading (executing) every page again.
    """
    if exception is None and app.builder.format == "html" and not app.config.student_edition:
        shutil.copyfile(Path(app.doctreedir) / "environment.pickle", Path(app.doctreedir) / HTML_ENVIRONMENT)


def setup(app: Sphinx) -> dict[str, Any]:
    app.add_config_value("student_edition", False, "")
    app.connect("doctree-resolved", remove_solutions)
    app.connect("build-finished", keep_html_environment)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
