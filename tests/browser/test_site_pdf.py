"""The book as one PDF (``make pdf``, Jupyter Book's LaTeX builder): complete and resolved.

Read with pypdf: every chapter is in it, in the order of ``_toc.yml``, with
its figures (each SVG figure of the notebooks becomes a PDF figure), numbered
equations and the bibliography; no reference is left as "??", and LaTeX
reported no undefined reference or citation. The site links the PDF.
Without a built PDF the tests skip with the command to run (and fail under
``CI=true``, where ``.ci/run`` installs TeX and runs ``make pdf``).
"""

from __future__ import annotations

import re
from pathlib import Path

import nbformat
import pytest

from tests.browser.conftest import ROOT, skip_or_fail
from tests.conftest import expected_exercise_numbers, toc_notebooks

LATEX = ROOT / "_build" / "latex"


@pytest.fixture(scope="module")
def pdf_text() -> list[str]:
    """The text of each page of the PDF."""
    pdf = LATEX / "book.pdf"
    if not pdf.is_file():
        skip_or_fail(
            f"the PDF is not built in {pdf}: run `make pdf` (TeX: sudo apt-get install $(make tex-packages))"
        )
    from pypdf import PdfReader

    return [page.extract_text() or "" for page in PdfReader(pdf).pages]


def _squash(text: str) -> str:
    """``text`` without white space: pypdf reads XeLaTeX's words without the spaces between them."""
    return re.sub(r"\s+", "", text)


def chapter_titles() -> list[str]:
    """The first heading of each notebook of the book, in the order of ``_toc.yml``."""
    titles = []
    for name in toc_notebooks():
        cells = nbformat.read(ROOT / f"{name}.ipynb", as_version=4).cells
        heading = next(
            line
            for c in cells
            if c.cell_type == "markdown"
            for line in c.source.splitlines()
            if line.startswith("# ")
        )
        titles.append(heading[2:].strip())
    return titles


def figure_count() -> int:
    """Figure cells (``mystnb.figure``) of the book's notebooks."""
    return sum(
        "figure" in c.metadata.get("mystnb", {})
        for name in toc_notebooks()
        for c in nbformat.read(ROOT / f"{name}.ipynb", as_version=4).cells
    )


def test_every_chapter_is_in_the_pdf_in_order(pdf_text):
    text = _squash(" ".join(pdf_text))
    positions = []
    for title in chapter_titles():
        # the chapter's opening page: CHAPTER <NUMBER IN WORDS> <TITLE>, in capitals
        found = re.search("CHAPTER[A-Z]+?" + re.escape(_squash(title).upper()), text)
        assert found, f"chapter {title!r} is not in the PDF"
        positions.append(found.start())
    assert positions == sorted(positions)
    assert 60 <= len(pdf_text) <= 600, f"{len(pdf_text)} pages"


def test_no_unresolved_reference(pdf_text):
    unresolved = [i + 1 for i, page in enumerate(pdf_text) if "??" in page]
    assert not unresolved, f'"??" on pages {unresolved}'
    log = (LATEX / "book.log").read_text(encoding="utf-8", errors="replace")
    assert not re.findall(r"(Reference|Citation) `[^']*' on page \d+ undefined", log)
    assert "There were undefined references" not in log


def test_every_figure_is_in_the_pdf(pdf_text):
    tex = (LATEX / "book.tex").read_text(encoding="utf-8")
    graphics = re.findall(r"\\sphinxincludegraphics(?:\[[^\]]*\])?\{\{?([^}]+)\}", tex)
    assert len(graphics) >= figure_count() > 20
    for name in graphics:
        assert list(LATEX.glob(f"{name}*")), f"{name} is not in {LATEX}"
    log = (LATEX / "book.log").read_text(encoding="utf-8", errors="replace")
    assert not re.findall(r"File `[^']*' not found|Unable to load picture", log)
    captions = re.findall(r"Fig\.\s*\d+\.\d+", " ".join(pdf_text))
    assert len(set(captions)) >= figure_count()


def test_equations_are_numbered_and_the_bibliography_is_there(pdf_text):
    tex = (LATEX / "book.tex").read_text(encoding="utf-8")
    labelled = tex.count("\\label{equation:")
    numbers = {
        (c, n) for c, n in re.findall(r"\((\d{1,2})\.(\d{1,2})\)", " ".join(pdf_text)) if int(c) and int(n)
    }
    assert len(numbers) >= labelled >= 5
    pages = [_squash(page) for page in pdf_text]
    # the benchmark's entry in the bibliography (not only a citation of it)
    assert [p for p in pages if "[Meijaardetal.,2007]J.P.Meijaard" in p and "10.1098/rspa.2007.1857" in p]


def test_the_site_links_the_pdf(site: Path):
    assert 'href="../book.pdf"' in (site / "book" / "intro.html").read_text(encoding="utf-8")


def site_exercise_numbers(site: Path) -> list[str]:
    """The numbers of the site's exercises, chapter by chapter in the order of ``_toc.yml``."""
    numbers = []
    for name in toc_notebooks():
        html = (site / f"{name}.html").read_text(encoding="utf-8")
        numbers += re.findall(r'<span class="caption-number">Exercise (\d+(?:\.\d+)*) </span>', html)
    return numbers


def test_exercises_are_numbered_alike_on_the_site_and_in_the_pdf(site, pdf_text):
    """One numbering: chapter, then order in the chapter, on the site, in the PDF (and in
    JupyterLab, tests/browser/test_jupyterlab.py)."""
    expected = [number for name in toc_notebooks() for number in expected_exercise_numbers(name)]
    assert site_exercise_numbers(site) == expected
    # in the PDF (whose words pypdf reads without the spaces between them): each number, first
    # met in the book's order, and no number by section ("Exercise 2.3.1")
    text = _squash(" ".join(pdf_text))
    first = [text.find(f"Exercise{number}") for number in expected]
    missing = [n for n, at in zip(expected, first) if at < 0]
    assert not missing, f"exercises not numbered as on the site in the PDF: {missing}"
    assert first == sorted(first)
    # the LaTeX source keeps the spaces: every exercise's title there, in order
    tex = (LATEX / "book.tex").read_text(encoding="utf-8")
    assert list(dict.fromkeys(re.findall(r"Exercise (\d+(?:\.\d+)*)", tex))) == expected
