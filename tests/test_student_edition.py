"""The student edition (scripts/student_edition.py) drops every solution, and nothing leaks.

The fast tests check the stripping and the lint on small texts and notebooks.
The build tests build a tiny fixture book twice (full, then student) as a
positive control of the leak search (the student build from the full build's
doctrees, executing nothing), and then build the student edition of the real
book and search its pages, page sources and downloadable notebooks for every
distinctive line of every solution of the full book. It reuses the
executions of ``make book`` (``_build/.doctrees``), into ``_build/student``
unless ``STUDENT_EDITION_OUT`` says otherwise.
"""

import hashlib
import html
import os
import pickle
import re
import shutil
import zipfile
from pathlib import Path

import nbformat
import numpy as np
import pytest
import yaml

from tests.conftest import ROOT, exercise_labels, jupyterlab_cells, student_edition, toc_notebooks

FIXTURE = ROOT / "tests" / "fixtures" / "student_book"
se = student_edition()
md, code = nbformat.v4.new_markdown_cell, nbformat.v4.new_code_cell
SOL = {"tags": ["solution"], "jupyter": {"source_hidden": True}}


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


def _site(tmp_path, files):
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    return tmp_path


# -- stripping ------------------------------------------------------------------------
def test_directives_are_top_level_fences_of_every_kind():
    text = (
        "````{exercise}\n:label: ex-a\n```{solution} inner\nx\n```\n````\n:::{note}\nn\n:::\n"
        "- item\n\n  ```{solution} ex-b\n  y\n  ```\n```{solution}\nopen"
    )
    assert se.directives(text) == [
        ("exercise", "", 0, 6),
        ("note", "", 6, 9),
        ("solution", "ex-b", 11, 14),
        ("solution", "", 14, 16),
    ]
    assert exercise_labels(text) == ["ex-a"]


def test_strip_markdown_removes_plain_and_gated_solutions_only():
    text = (
        "Intro\n```{exercise}\n:label: ex-a\nQ?\n```\n```{solution} ex-a\nA.\n```\n"
        "Mid\n```{solution-start} ex-b\n```\nB.\n```{solution-end}\n```\nEnd"
    )
    new, removed = se.strip_markdown(text)
    assert new == "Intro\n```{exercise}\n:label: ex-a\nQ?\n```\nMid\nEnd"
    assert removed == [
        "```{solution} ex-a\nA.\n```",
        "```{solution-start} ex-b\n```\nB.\n```{solution-end}\n```",
    ]
    code_block = "````md\n```{solution} ex-a\nshown as code\n```\n````"
    assert se.strip_markdown(code_block) == (code_block, []), "a solution inside a code fence is only text"


def test_strip_notebook_drops_the_gated_solution_and_keeps_the_rest():
    nb = _gated()
    stripped, removed = se.strip_notebook(nb)
    assert [c.source for c in stripped.cells] == [nb.cells[0].source, "After the solution."]
    assert removed == [c.source for c in nb.cells[1:4]]
    assert se.solution_cells(nb) == [1, 2, 3]
    assert len(nb.cells) == 5, "the original notebook is not modified"


def test_an_untagged_solution_directive_is_cut_from_its_cell_and_reported():
    nb = _notebook(md("```{exercise}\n:label: ex-a\nQ?\n```\n```{solution} ex-a\nA secret.\n```"))
    stripped, removed = se.strip_notebook(nb)
    assert stripped.cells[0].source == "```{exercise}\n:label: ex-a\nQ?\n```"
    assert removed == ["```{solution} ex-a\nA secret.\n```"]
    assert se.lint_notebook(nb, "nb") == ["nb: cell 0 is part of a solution but is not tagged 'solution'"]


def test_lint_names_each_cell_that_breaks_the_convention():
    assert se.lint_notebook(_gated(), "nb") == []
    assert se.lint_notebook(_gated(tag_all=False), "nb") == [
        "nb: cell 2 is part of a solution but is not tagged 'solution'"
    ]
    unclosed = _notebook(md("```{solution-start} ex-a\n```", metadata=SOL), code("y = 1", metadata=SOL))
    assert se.lint_notebook(unclosed, "nb") == ["nb: the solution opened in cell 0 has no {solution-end}"]
    stray = _notebook(md("Text"), code("z = 2", metadata=SOL))
    assert se.lint_notebook(stray, "nb") == ["nb: cell 1 is tagged 'solution' but is not inside a solution"]
    fenced_code = _notebook(code('s = """\n```{solution} ex-a\n```\n"""'))
    assert se.lint_notebook(fenced_code, "nb") == [], "code cells hold no directives"


def test_a_forgotten_tag_stops_the_command_before_anything_is_written(tmp_path, capsys):
    book = tmp_path / "book"
    shutil.copytree(FIXTURE, book)
    nb = nbformat.read(book / "exercises.ipynb", as_version=4)
    del nb.cells[5].metadata["tags"]  # the code cell of the gated solution
    nbformat.write(nb, book / "exercises.ipynb")
    assert se.main(["--src", str(book), "--check"]) == 1
    assert se.main(["--src", str(book), "--out", str(tmp_path / "out")]) == 1
    assert not (tmp_path / "out").exists()
    err = capsys.readouterr().err
    assert "exercises.ipynb: cell 5 is part of a solution but is not tagged 'solution'" in err
    assert se.main(["--src", str(FIXTURE), "--check"]) == 0


def test_the_books_notebooks_follow_the_solution_convention():
    assert se.lint_book(ROOT) == []


def test_toc_documents_are_the_built_pages():
    docs = se.toc_documents(ROOT)
    assert docs[0] == Path("book/intro.md")
    assert Path("book/instructors.md") in docs and Path("notebooks/notation.ipynb") in docs
    assert se.toc_documents(FIXTURE) == [Path("intro.md"), Path("exercises.ipynb")]


def test_the_toc_walk_includes_the_root_and_sections(tmp_path):
    """One walk of _toc.yml serves every test: a notebook added as a section is not missed."""
    (tmp_path / "_toc.yml").write_text(
        "format: jb-book\nroot: index\nparts:\n  - caption: P\n"
        "    chapters:\n      - file: a\n        sections:\n"
        "          - file: a/b\n"
    )
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "b.ipynb").write_text("{}")
    (tmp_path / "index.md").write_text("# Index")
    assert se.toc_documents(tmp_path) == [Path("index.md"), Path("a/b.ipynb")]  # no file a: skipped
    (tmp_path / "a.md").write_text("# A")
    assert se.toc_documents(tmp_path) == [Path("index.md"), Path("a.md"), Path("a/b.ipynb")]


def test_the_student_config_turns_the_edition_on_and_names_it(tmp_path):
    config = yaml.safe_load(se.student_config(FIXTURE, tmp_path).read_text())
    assert config["title"] == "Fixture book (student edition)"
    assert config["sphinx"]["config"] == {"nb_execution_raise_on_error": True, "student_edition": True}
    assert config["sphinx"]["local_extensions"] == {"student_edition": str(ROOT / "book" / "_ext")}


def test_the_sites_sources_and_download_lose_their_solutions(tmp_path):
    """strip_site: the copies of the sources in _sources and the notebooks of the download."""
    html_dir = tmp_path / "html"
    (html_dir / "_sources").mkdir(parents=True)
    shutil.copy(FIXTURE / "exercises.ipynb", html_dir / "_sources" / "exercises.ipynb")
    shutil.copy(FIXTURE / "intro.md", html_dir / "_sources" / "intro.md")
    with zipfile.ZipFile(html_dir / se.DOWNLOAD, "w") as archive:
        archive.write(FIXTURE / "exercises.ipynb", "exercises.ipynb")
        archive.writestr("README.txt", "run me")
    replaced = se.strip_site(FIXTURE, html_dir)
    assert replaced == ["_sources/exercises.ipynb", "_sources/intro.md", f"{se.DOWNLOAD}:exercises.ipynb"]
    with zipfile.ZipFile(html_dir / se.DOWNLOAD) as archive:
        zipped = nbformat.reads(archive.read("exercises.ipynb").decode(), as_version=4)
        assert archive.read("README.txt") == b"run me"
    digest = hashlib.sha256((html_dir / se.DOWNLOAD).read_bytes()).hexdigest()
    assert (html_dir / f"{se.DOWNLOAD}.sha256").read_text() == f"{digest}  {se.DOWNLOAD}\n", (
        "the new zip's checksum"
    )
    for nb in (nbformat.read(html_dir / "_sources" / "exercises.ipynb", as_version=4), zipped):
        assert not [c for c in nb.cells if "solution" in c.metadata.get("tags", [])]
        assert "Exercises after the solution remain visible" in nb.cells[-1].source
    intro = (html_dir / "_sources" / "intro.md").read_text()
    assert (
        "quartered disc" not in intro
        and "Name the rear frame" in intro
        and "Text after the solution" in intro
    )


def test_normalised_fragments_survive_rendering():
    source = "The answer uses {py:func}`~bikelib.model.eigenvalues` and [a link](http://x.y/z) here."
    assert se.fragments(source) == ["the answer uses", "and a link", "here"]
    assert se.fragments("```{solution-start} ex-a\n:class: dropdown\n```") == []
    assert se.normalise("&lt;a&gt; <b>x = f(1)</b>\n") == "lt a gt b x f 1 b"


def test_find_leaks_reads_pages_sources_and_notebooks_but_not_theme_assets(tmp_path):
    line = 'print("the secret value is", 42)\n'
    site = _site(
        tmp_path,
        {
            "html/page.html": "<p>the <em>secret</em> value&nbsp;is</p><pre>42</pre>",
            "html/_sources/page.ipynb": nbformat.writes(_notebook(code(line + "x = 1"))),
            "html/_static/theme.js": line,
            "html/.buildinfo": line,
            "html/clean.html": "<p>nothing</p>",
        },
    )
    assert se.find_leaks(site, {"the secret value is 42"}) == {
        "the secret value is 42": ["html/_sources/page.ipynb", "html/page.html"]
    }


# -- builds ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def fixture_builds(tmp_path_factory):
    """The fixture book built in full and as the student edition."""
    tmp = tmp_path_factory.mktemp("student")
    assert se.build(FIXTURE, tmp / "full", student=False) == 0, "the full build of the fixture book failed"
    # then, as make pdf does after make book, the environment pickled again with another setting of
    # the LaTeX builder's (sphinx-jupyterbook-latex sets numfig_secnum_depth = 2 for a book in
    # parts): an HTML build would take it for a changed configuration and read every page again
    pickled = tmp / "full" / "_build" / ".doctrees" / "environment.pickle"
    env = pickle.loads(pickled.read_bytes())
    env.config.numfig_secnum_depth = 2
    pickled.write_bytes(pickle.dumps(env, pickle.HIGHEST_PROTOCOL))
    reuse = tmp / "full" / "_build" / ".doctrees"
    assert se.main(["--src", str(FIXTURE), "--out", str(tmp / "student"), "--reuse", str(reuse)]) == 0
    return tmp / "full", tmp / "student"


def test_the_student_build_reuses_the_executions_of_the_full_build(fixture_builds):
    """Given the full build's doctrees, the student edition executes nothing: myst-nb writes an
    executed notebook (into jupyter_execute/) for each notebook it runs, and it wrote none."""
    full, student = fixture_builds
    assert list((full / "_build" / "jupyter_execute").glob("*.ipynb")), "positive control: the full build ran"
    assert not list((student / "_build" / "jupyter_execute").glob("*.ipynb"))


def test_leak_search_finds_solutions_in_the_full_build(fixture_builds, monkeypatch, capsys, tmp_path):
    """Positive control: every distinctive fragment is found in the full site, and the command fails."""
    full, _ = fixture_builds
    solutions, rest = se.solutions_and_rest(FIXTURE)
    frags = se.distinctive_fragments(solutions, rest)
    assert {
        "a distinctive closing remark of the worked solution",
        "front assembly mass bikelib benchmark mh bikelib benchmark mf",
        "the rear frame is called body b and the quartered disc marks its centre of mass",
    } <= frags
    assert not {f for f in frags if "compute the mass" in f or "name the rear frame" in f}, "statements stay"
    leaks = se.find_leaks(full / "_build", frags)
    assert set(leaks) == frags
    assert {"html/exercises.html", "html/_sources/exercises.ipynb"} <= set(
        leaks["a distinctive closing remark of the worked solution"]
    )
    assert set(se.verify(FIXTURE, full)) == frags | {"<a rendered solution admonition>"}
    # the command's report, on the full site as if it were the student build
    monkeypatch.setattr(se, "build", lambda src, out, reuse: 0)
    monkeypatch.setattr(se, "strip_site", lambda src, html_dir: [])
    assert se.main(["--src", str(FIXTURE), "--out", str(full)]) == 1
    report = capsys.readouterr().err
    assert "LEAK: the solution line 'a distinctive closing remark of the worked solution' is in " in report
    assert "html/_sources/exercises.ipynb" in report and "<a rendered solution admonition>" in report


def test_fixture_student_build_has_the_exercises_but_no_solution(fixture_builds):
    _, student = fixture_builds
    assert se.verify(FIXTURE, student) == {}
    exercises = {"compute the mass of the front assembly m a", "name the rear frame s symbol"}
    assert set(se.find_leaks(student / "_build", exercises)) == exercises
    html_dir = student / "_build" / "html"
    assert "after the solution stays" in se.site_text(html_dir / "intro.html")
    assert "exercises after the solution remain visible" in se.site_text(html_dir / "exercises.html")
    assert (
        "(student edition)" in (html_dir / "index.html").read_text() + (html_dir / "intro.html").read_text()
    )


@pytest.mark.slow
@pytest.mark.parametrize("edition", ["en", "pt_BR"])
def test_student_edition_of_the_book_leaks_no_solution(edition):
    """Build the real book's student edition, in each language, and search it for every solution.

    The Portuguese one is built from the Portuguese edition's sources of ``make book``
    (``_build/pt_BR/src``), reusing its executions.
    """
    from tests.browser.conftest import skip_or_fail

    src = ROOT if edition == "en" else ROOT / "_build" / edition / "src"
    if not (src / "_build" / ".doctrees").is_dir():
        skip_or_fail(f"the {edition} edition is not built in {src}: run `make book` first")
    default = ROOT / "_build" / "student" if edition == "en" else ROOT / "_build" / edition / "student"
    out = Path(os.environ.get("STUDENT_EDITION_OUT", default)) if edition == "en" else default
    assert se.main(["--src", str(src), "--out", str(out)]) == 0
    solutions, rest = se.solutions_and_rest(src)
    frags = se.distinctive_fragments(solutions, rest)
    assert frags or not solutions, "the solutions have distinctive lines to search for"
    assert se.find_leaks(out / "_build", frags) == {}
    # positive control: every exercise statement of the book is found in the student site
    html_dir = out / "_build" / "html"
    html_text = "\n".join(se.site_text(page) for page in html_dir.rglob("*.html"))
    unseen = []
    for notebook in toc_notebooks():
        for cell in nbformat.read(src / f"{notebook}.ipynb", as_version=4).cells:
            if cell.cell_type == "markdown" and exercise_labels(cell.source):
                pieces = [f for f in se.fragments(cell.source) if len(f) >= 16]
                if not any(f in html_text for f in pieces):
                    unseen += exercise_labels(cell.source)
    assert not unseen, f"exercises missing from the student site: {unseen}"
    for page in (html_dir / "_sources").rglob("*.ipynb"):
        nb = nbformat.read(page, as_version=4)
        assert not [c for c in nb.cells if "solution" in c.metadata.get("tags", [])], page
    _no_graded_answer_in(out / "_build")


#: Students whose graded answers the student site must not print (the synthetic class's first).
GRADED_IDS = ("S000", "S001", "S002", "S003", "20261234")


def _no_graded_answer_in(site: Path) -> None:
    """No answer of any graded set, for any of :data:`GRADED_IDS`, is printed anywhere in the
    student site (pages, sources, notebooks, doctests of the API pages), in any usual printed
    form; and the search sees the book's own numbers (the benchmark's answers) where they are."""
    from assignments import key
    from bikelib import benchmark

    pages = [p for p in sorted(site.rglob("*")) if p.is_file() and p.suffix in (".html", ".ipynb", ".txt")]
    # the text as a reader sees it (tags removed, entities decoded), with its decimal points
    text = "\n".join(html.unescape(re.sub(r"<[^>]+>", " ", p.read_text(errors="replace"))) for p in pages)
    found = {}
    for name in key.SETS:
        for student in GRADED_IDS:
            for variable, value in key.expected(name, student).items():
                if isinstance(value, (bool, int)):
                    continue
                hits = [
                    f for f in _precise_forms(value) if re.search(rf"(?<![\d.]){re.escape(f)}(?!\d)", text)
                ]
                if hits:
                    found[name, student, variable] = hits
    assert found == {}, found
    book = key.SETS["stability"][1](benchmark())
    shown = [f for f in _precise_forms(book["v_weave"]) if f in text]
    assert "4.2924" in shown, "positive control: the book prints its own weave speed, 4.2924 m/s"


def _precise_forms(value) -> set[str]:
    """How the numbers of an answer could be printed with 5 significant digits or more (fewer
    would not pass the grader's tolerances, and 3.5 MB of text holds most 3-digit numbers)."""
    forms = set()
    for x in np.ravel(np.asarray(value)):
        for part in {abs(float(x.real)), abs(float(x.imag))} - {0.0}:
            for f in (*(f"{part:.{n}g}" for n in (5, 6, 7, 8)), *(f"{part:.{n}f}" for n in (4, 5, 6))):
                if "e" not in f and len(f.replace(".", "").lstrip("0")) >= 5:
                    forms.add(f)
    return forms


def test_book_files_leave_out_tools_and_hidden_caches(tmp_path):
    """The copy holds the book's sources only: no library, tests, build or tool caches."""
    for name in [
        "_toc.yml",
        "notebooks/a.ipynb",
        ".ruff_cache/0.1/x",
        ".hypothesis/examples/y",
        ".git/HEAD",
        "bikelib/model.py",
        "tests/test_a.py",
        "_build/html/index.html",
        "book/.ipynb_checkpoints/b.md",
    ]:
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text("x")
    assert se.book_files(tmp_path) == [Path("_toc.yml"), Path("notebooks/a.ipynb")]


def test_the_student_notebooks_keep_the_numbering_and_lose_the_gates_with_the_solutions():
    """In the student edition a chapter keeps JupyterLab's numbering cell and its collapsed checks;
    each solution's gate goes with the solution (its headings would announce nothing)."""
    lab = jupyterlab_cells()
    nb = nbformat.read(ROOT / "notebooks" / "02_linear_model.ipynb", as_version=4)
    stripped, _ = se.strip_notebook(nb)
    sources = [c.source.strip() for c in stripped.cells]
    assert lab.GATE_OPEN in [c.source.strip() for c in nb.cells]
    assert lab.GATE_OPEN not in sources and lab.GATE_CLOSE not in sources
    assert stripped.cells[0].id == lab.NUMBERING_ID
    hidden = [
        c for c in stripped.cells if "remove-cell" in c.metadata.get("tags", []) and c.cell_type == "code"
    ]
    assert hidden and all(
        c.metadata["jupyter"] == {"source_hidden": True, "outputs_hidden": True} for c in hidden
    )
