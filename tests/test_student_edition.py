"""The student edition (scripts/student_edition.py) drops every solution, and nothing leaks.

The fast tests check the stripping on small texts and notebooks. The build
tests build a tiny fixture book twice (full, then student) as a positive
control of the leak search, and then build the student edition of the real
book and search its pages, page sources and downloadable notebooks for every
distinctive line of every solution of the full book. The real build keeps
its execution cache (in ``_build/student`` unless ``STUDENT_EDITION_OUT`` says
otherwise), so a rerun with unchanged notebooks does not execute them again.
"""

import os
from pathlib import Path

import nbformat
import pytest

from tests.conftest import ROOT, student_edition, toc_notebooks

FIXTURE = ROOT / "tests" / "fixtures" / "student_book"
se = student_edition()
md, code = nbformat.v4.new_markdown_cell, nbformat.v4.new_code_cell
SOL = {"tags": ["solution"]}


def _notebook(*cells):
    nb = nbformat.v4.new_notebook()
    nb.cells = list(cells)
    return nb


def _gated(tag_all=True):
    """An exercise, its gated solution over three cells, and text after it."""
    meta = SOL if tag_all else {}
    return _notebook(
        md("```{exercise}\n:label: ex-a\n\nCompute x.\n```"),
        md("```{solution-start} ex-a\n:class: dropdown\n```\nWorked solution text.", metadata=SOL),
        code("x = secret_formula()", metadata=meta),
        md("So x is found.\n```{solution-end}\n```", metadata=SOL),
        md("After the solution."),
    )


# -- stripping ------------------------------------------------------------------------
def test_fenced_blocks_nest_and_close_by_fence_length():
    text = "````{exercise}\n:label: ex-a\n```python\nx\n```\n````\n:::{note}\nn\n:::\n```{solution}\nopen"
    blocks = se.fenced_blocks(text)
    assert [(b.name, b.start, b.end) for b in blocks] == [("exercise", 0, 5), ("note", 6, 8), ("solution", 9, 10)]


def test_strip_markdown_removes_plain_and_gated_solutions_only():
    text = ("Intro\n```{exercise}\n:label: ex-a\nQ?\n```\n```{solution} ex-a\nA.\n```\n"
            "Mid\n```{solution-start} ex-b\n```\nB.\n```{solution-end}\n```\nEnd")
    new, removed = se.strip_markdown(text)
    assert new == "Intro\n```{exercise}\n:label: ex-a\nQ?\n```\nMid\nEnd"
    assert removed == ["```{solution} ex-a\nA.\n```", "```{solution-start} ex-b\n```\nB.\n```{solution-end}\n```"]


def test_strip_notebook_drops_the_gated_solution_and_keeps_the_rest():
    nb = _gated()
    stripped, removed = se.strip_notebook(nb)
    assert [c.source for c in stripped.cells] == [nb.cells[0].source, "After the solution."]
    assert "x = secret_formula()" in removed and len(removed) == 3
    assert len(nb.cells) == 5, "the original notebook is not modified"


def test_a_forgotten_tag_is_still_stripped_and_reported():
    nb = _gated(tag_all=False)
    stripped, removed = se.strip_notebook(nb)
    assert "secret_formula" not in nbformat.writes(stripped)
    assert se.lint_notebook(nb, "nb") == ["nb: cell 2 is part of a solution but is not tagged 'solution'"]


def test_exercise_and_solution_in_one_untagged_cell_keep_the_exercise():
    nb = _notebook(md("```{exercise}\n:label: ex-a\nQ?\n```\n```{solution} ex-a\nA secret.\n```"))
    stripped, _ = se.strip_notebook(nb)
    assert stripped.cells[0].source == "```{exercise}\n:label: ex-a\nQ?\n```"
    assert se.lint_notebook(nb, "nb") == ["nb: cell 0 is part of a solution but is not tagged 'solution'"]


def test_lint_finds_unclosed_nested_and_stray_solutions():
    unclosed = _notebook(md("```{solution-start} ex-a\n```", metadata=SOL), code("y = 1", metadata=SOL))
    assert se.lint_notebook(unclosed, "nb") == ["nb: the solution opened in cell 0 has no {solution-end}"]
    stray = _notebook(code("z = 2", metadata=SOL))
    assert se.lint_notebook(stray, "nb") == ["nb: cell 0 is tagged 'solution' but is not inside a solution"]
    end_only = _notebook(md("```{solution-end}\n```", metadata=SOL))
    assert se.lint_notebook(end_only, "nb") == ["nb: cell 0 closes a solution that was never opened"]
    assert se.lint_notebook(_gated(), "nb") == []


def test_the_books_notebooks_follow_the_solution_convention():
    assert se.lint_book(ROOT) == []


def test_toc_documents_are_the_built_pages():
    docs = se.toc_documents(ROOT)
    assert docs[0] == Path("book/intro.md")
    assert Path("book/instructors.md") in docs and Path("notebooks/notation.ipynb") in docs
    assert se.toc_documents(FIXTURE) == [Path("intro.md"), Path("exercises.ipynb")]


def test_the_toc_walk_includes_the_root_and_sections(tmp_path):
    """One walk of _toc.yml serves every test: a notebook added as a section is not missed."""
    (tmp_path / "_toc.yml").write_text("format: jb-book\nroot: index\nparts:\n  - caption: P\n"
                                       "    chapters:\n      - file: a\n        sections:\n"
                                       "          - file: a/b\n")
    assert se.toc_files(tmp_path) == ["index", "a", "a/b"]
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "b.ipynb").write_text("{}")
    (tmp_path / "index.md").write_text("# Index")
    assert se.toc_documents(tmp_path) == [Path("index.md"), Path("a/b.ipynb")]


def test_student_sources_are_written_only_when_changed(tmp_path):
    dest = tmp_path / "copy"
    first = se.write_student_sources(FIXTURE, dest)
    assert sorted(first.written) == ["_config.yml", "_toc.yml", "exercises.ipynb", "intro.md"]
    assert "(student edition)" in (dest / "_config.yml").read_text()
    (dest / "stale.md").write_text("left over")
    second = se.write_student_sources(FIXTURE, dest)
    assert second.written == [] and second.deleted == ["stale.md"]
    nb = nbformat.read(dest / "exercises.ipynb", as_version=4)
    assert not [c for c in nb.cells if "solution" in c.metadata.get("tags", [])]
    with pytest.raises(ValueError, match="must lie outside the book's sources"):
        se.write_student_sources(FIXTURE, FIXTURE / "notebooks")


def test_normalised_fragments_survive_rendering():
    source = "The answer uses {py:func}`~bikelib.model.eigenvalues` and [a link](http://x.y/z) here."
    assert list(se.fragments(source)) == ["the answer uses", "and a link", "here"]
    assert se.normalise("&lt;a&gt; <b>x = f(1)</b>\n") == "lt a gt b x f 1 b"


# -- builds ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def fixture_builds(tmp_path_factory):
    """The fixture book built in full and as the student edition."""
    tmp = tmp_path_factory.mktemp("student")
    assert se.build(FIXTURE, tmp / "full") == 0, "the full build of the fixture book failed"
    assert se.main(["--src", str(FIXTURE), "--copy", str(tmp / "src"), "--out", str(tmp / "student")]) == 0
    return tmp / "full", tmp / "student"


def test_leak_search_finds_solutions_in_the_full_build(fixture_builds):
    """Positive control: every distinctive fragment is found in the full site."""
    full, _ = fixture_builds
    solutions, rest = se.solutions_and_rest(FIXTURE)
    frags = se.distinctive_fragments(solutions, rest)
    assert "a distinctive closing remark of the worked solution" in frags
    assert len(frags) >= 4
    leaks = se.find_leaks(full / "_build", frags)
    assert set(leaks) == frags
    assert "html/_sources/exercises.ipynb" in leaks["a distinctive closing remark of the worked solution"]
    assert set(se.verify(FIXTURE, full)) == frags | {"<a rendered solution admonition>"}


def test_fixture_student_build_has_the_exercises_but_no_solution(fixture_builds):
    _, student = fixture_builds
    assert se.verify(FIXTURE, student) == {}
    exercises = {"compute the mass of the front assembly m a", "name the rear frame s symbol"}
    assert set(se.find_leaks(student / "_build", exercises)) == exercises
    assert "after the solution stays" in se.site_text(se.html_dir(student) / "intro.html")


@pytest.mark.slow
def test_student_edition_of_the_book_leaks_no_solution():
    """Build the real book's student edition and search it for every solution."""
    copy_dir = Path(os.environ.get("STUDENT_EDITION_COPY", ROOT / "_build" / "student-src"))
    out = Path(os.environ.get("STUDENT_EDITION_OUT", ROOT / "_build" / "student"))
    assert se.main(["--copy", str(copy_dir), "--out", str(out)]) == 0
    solutions, rest = se.solutions_and_rest(ROOT)
    frags = se.distinctive_fragments(solutions, rest)
    assert frags or not solutions, "the solutions have distinctive lines to search for"
    assert se.find_leaks(out / "_build", frags) == {}
    # positive control: every exercise statement of the book is found in the student site
    html_text = "\n".join(se.site_text(page) for page in se.html_dir(out).rglob("*.html"))
    unseen = []
    for notebook in toc_notebooks():
        for cell in nbformat.read(ROOT / f"{notebook}.ipynb", as_version=4).cells:
            if cell.cell_type == "markdown" and se.exercise_labels(cell.source):
                pieces = [f for f in se.fragments(cell.source) if len(f) >= 16]
                if not any(f in html_text for f in pieces):
                    unseen += se.exercise_labels(cell.source)
    assert not unseen, f"exercises missing from the student site: {unseen}"
    for page in (se.html_dir(out) / "_sources").rglob("*.ipynb"):
        nb = nbformat.read(page, as_version=4)
        assert not [c for c in nb.cells if "solution" in c.metadata.get("tags", [])], page
