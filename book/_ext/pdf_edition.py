"""Sphinx extension: what the PDF does as the site does, or differently on purpose.

Registered in ``_config.yml`` (``sphinx.local_extensions``); it acts on the
LaTeX builder only.

- **Exercises are numbered as on the site** ("Exercise 2.1"). For a book
  with parts, sphinx-jupyterbook-latex numbers the PDF's figures and
  equations by chapter with ``numfig_secnum_depth = 2`` (LaTeX's own
  counters), which makes Sphinx number an exercise (sphinx-exercise) by
  chapter *and section*: "Exercise 2.3.1". Each chapter's exercises are
  numbered again, in their order (``tests/browser/test_site_pdf.py``
  compares the site and the PDF).
- **References to the API read as code.** On paper the API pages hold each
  module's summary only (``book/api/*.md``: the full reference is the
  site's), so a reference from a chapter to a function, say
  ``bikelib.model.eigenvalues()``, keeps its text but not a link to an
  entry that the PDF does not have.
"""

from __future__ import annotations

from typing import Any

from docutils import nodes
from sphinx.application import Sphinx
from sphinx.builders.latex import LaTeXBuilder

#: sphinx-exercise's kind of numbered item.
EXERCISE = "exercise"
#: Where the API's entries live (only on the site), and how their ids begin.
API_PAGES = "%book/api/"
API_ENTRY = "bikelib."
#: How the ids of the API's modules begin (a package's page refers to its modules).
API_MODULE = "module-bikelib."


def number_exercises_by_chapter(app: Sphinx, env: Any) -> list[str]:
    """Number each document's exercises ``(chapter, k)`` in their order (LaTeX builder only)."""
    if not isinstance(app.builder, LaTeXBuilder):
        return []
    for numbers in env.toc_fignumbers.values():
        exercises = numbers.get(EXERCISE)
        if not exercises:
            continue
        for k, (label, number) in enumerate(sorted(exercises.items(), key=lambda item: item[1]), start=1):
            exercises[label] = (number[0], k)
    return []


def api_references_as_code(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    """In the PDF, a reference to an entry of the API pages becomes its text (LaTeX builder only)."""
    if not isinstance(app.builder, LaTeXBuilder):
        return
    for ref in list(doctree.findall(nodes.reference)):
        uri, target = ref.get("refuri", ""), ref.get("refid", "")
        # to another page (%docname#id), or within an API page itself (the entry's own id)
        if (uri.startswith(API_PAGES) and "#" in uri) or target.startswith((API_ENTRY, API_MODULE)):
            ref.replace_self(ref.children)


def setup(app: Sphinx) -> dict[str, Any]:
    # after Sphinx's own toctree collector has numbered the figures (the same event, priority 500)
    app.connect("env-get-updated", number_exercises_by_chapter, priority=900)
    app.connect("doctree-resolved", api_references_as_code)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
