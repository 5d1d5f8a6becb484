"""The Portuguese edition's catalogues are complete, up to date and faithful in form to the English.

``scripts/translation.py`` cuts the English prose into messages; ``locales/pt_BR`` holds their
translations. A changed English paragraph has no translation until a translator updates it
(``make translations`` marks the old one fuzzy), so these tests fail on a missing or outdated
translation, and on one that lost a computed value, a code or math piece, a cross-reference
target or a typed number. Each detector is proved on a planted defect.
"""

from __future__ import annotations

import re

import nbformat
import polib
import pytest

from tests.conftest import code_without_words, script

translation = script("translation")
LANGUAGE = "pt_BR"
CELL = """\
fig, axes = plt.subplot_mosaic([["amp", "phase"]])
axes["amp"].set_xlabel("speed v [m/s]")
axes["amp"].plot(v, s, label="weave", color="tab:blue")
axes["amp"].legend(loc="upper right")
print(f"stable from {lo:.3f} to {hi:.3f} m/s", modes["weave"], shown["steer torque"])
rows.append([name, ", ".join(roots) or "none"])
markdown_table(["parameter", "value"], rows)
header = ["$m_B$ [kg]", "boundary", "exact [m/s]"]


def shown(x):
    \"\"\"A docstring is code, not output.\"\"\"
    assert x > 0, f"x = {x} must be positive"
    return f"{x:.2f} kg" if x != "key" else ""
"""


def test_every_message_of_the_english_is_translated_in_form():
    problems = translation.problems(LANGUAGE)
    assert not problems, f"{len(problems)} message(s) to translate or fix:\n" + "\n".join(problems[:40])


def test_the_segments_put_back_unchanged_give_the_page_back():
    """Cutting and joining loses nothing: every page's Markdown, rebuilt from its segments, is itself."""
    for page in translation.pages():
        if page.suffix == ".ipynb":
            texts = [c.source for c in nbformat.read(page, as_version=4).cells if c.cell_type == "markdown"]
        elif page.suffix == ".md":
            texts = [page.read_text(encoding="utf-8")]
        else:
            continue
        for text in texts:
            assert translation.translate_markdown(text, lambda s: s) == text, page


def test_code_labels_fences_and_display_math_are_not_messages():
    text = "\n".join(
        [
            "(ch-x)=",
            "# A title",
            "",
            "```{exercise}",
            ":label: ex-a",
            "",
            "Say **why**.",
            "",
            ":::{hint}",
            ":class: dropdown",
            "Look at $v$.",
            ":::",
            "```",
            "",
            "$$",
            "x = \\text{speed}",
            "$$",
            "",
            "```python",
            "print('not prose')",
            "```",
            "```{figure} fig.svg",
            ":alt: A bicycle from the side",
            "```",
        ]
    )
    assert [s.text for s in translation.segments(text)] == [
        "# A title",
        "Say **why**.",
        "Look at $v$.",
        "A bicycle from the side",
    ]


@pytest.mark.parametrize(
    ("english", "portuguese", "lost"),
    [
        ("At {eval}`f'{v:.2f}'` m/s.", "A 4.29 m/s.", "{eval}"),  # a computed number typed by hand
        ("See {ref}`the chapter <ch-a>`.", "Veja {ref}`o capítulo <ch-b>`.", "{ref}ch-a"),
        ("The {term}`weave`.", "O {term}`*weave*`.", "{term}weave"),  # the target became *weave*
        ("Call `track_modes(p)`.", "Chame `track_modes`.", "`track_modes(p)`"),
        ("With $m_B$ = 85 kg.", "Com $m_b$ = 85 kg.", "$m_B$"),
        ("From 0 to 10 m/s.", "De 0 a 100 m/s.", "10"),
        ("[the paper](https://doi.org/10.1098/rspa.2007.1857)", "[o artigo](https://doi.org/x)", "]("),
    ],
)
def test_the_form_check_sees_what_a_translation_lost(english, portuguese, lost):
    """Positive controls of :func:`form`: each planted translation loses one protected piece."""
    missing = translation.form(english) - translation.form(portuguese)
    assert any(lost in key for key in missing), missing


def test_a_faithful_translation_keeps_its_form():
    english = "The {term}`weave` of {ref}`the benchmark <ch-benchmark>` at {eval}`v` m/s and $v$ = 5."
    portuguese = "O {term}`modo *weave* <weave>` da {ref}`bicicleta de referência <ch-benchmark>` a {eval}`v` m/s e $v$ = 5."
    assert translation.form(english) == translation.form(portuguese)


def _one_page_book(tmp_path, monkeypatch, english: str):
    """A book of one Markdown page in ``tmp_path``, with the translation module pointed at it."""
    (tmp_path / "page.md").write_text(english, encoding="utf-8")
    monkeypatch.setattr(translation, "ROOT", tmp_path)
    monkeypatch.setattr(translation, "LOCALES", tmp_path / "locales")
    monkeypatch.setattr(translation, "PAGE_GLOBS", ("*.md",))
    monkeypatch.setattr(translation, "pages", lambda: [tmp_path / "page.md"])  # and no library
    monkeypatch.setattr(translation, "book_pages", lambda: [tmp_path / "page.md"])
    return tmp_path / "page.md"


def test_a_changed_english_paragraph_makes_its_translation_outdated(tmp_path, monkeypatch):
    """The maintainer's path: translate, change the English, update: the check fails until re-translated."""
    page = _one_page_book(tmp_path, monkeypatch, "# Speed\n\nThe bicycle is self-stable above 4 m/s.\n")
    assert translation.update(LANGUAGE) == {"new": 2}
    assert len(translation.problems(LANGUAGE)) == 2  # planted: nothing translated yet
    path = translation.catalogue_path(LANGUAGE, page)
    po = polib.pofile(str(path), wrapwidth=0)
    for entry, text in zip(po, ["# Velocidade", "A bicicleta é autoestável acima de 4 m/s."]):
        entry.msgstr = text
    po.save(str(path))
    assert translation.problems(LANGUAGE) == []
    page.write_text("# Speed\n\nThe bicycle is self-stable above 4.3 m/s.\n", encoding="utf-8")
    assert translation.problems(LANGUAGE) == [
        "page.md: 'The bicycle is self-stable above 4.3 m/s.': not in the catalogue (run update)"
    ]
    assert translation.update(LANGUAGE) == {"fuzzy": 1, "obsolete": 1}
    entry = polib.pofile(str(path)).find("The bicycle is self-stable above 4.3 m/s.")
    assert entry.fuzzy and entry.previous_msgid == "The bicycle is self-stable above 4 m/s."
    assert entry.msgstr == "A bicicleta é autoestável acima de 4 m/s."  # kept, for the translator to update
    assert [p.split(": ", 2)[2] for p in translation.problems(LANGUAGE)] == [
        "outdated (fuzzy: the English changed since it was translated)"
    ]
    out = tmp_path / "out"
    translation.apply(LANGUAGE, out)  # a fuzzy translation is not used: the page shows the English
    assert (out / "page.md").read_text(encoding="utf-8") == page.read_text(encoding="utf-8").replace(
        "# Speed", "# Velocidade"
    )


def test_emphasis_inside_a_role_is_refused(tmp_path, monkeypatch):
    """MyST does not parse a role's text: {term}`*weave* <weave>` would show its asterisks."""
    page = _one_page_book(tmp_path, monkeypatch, "The {term}`weave` grows.\n")
    translation.update(LANGUAGE)
    path = translation.catalogue_path(LANGUAGE, page)
    po = polib.pofile(str(path), wrapwidth=0)
    po[0].msgstr = "O {term}`*weave* <weave>` cresce."
    po.save(str(path))
    assert [p.split(": ", 2)[2] for p in translation.problems(LANGUAGE)] == [
        "emphasis inside a role's text is shown as asterisks (MyST does not parse it)"
    ]
    po[0].msgstr = "O *{term}`weave <weave>`* cresce."
    po.save(str(path))
    assert translation.problems(LANGUAGE) == []


def test_the_words_a_code_cell_writes_are_its_messages_and_nothing_else():
    """print, titles, labels, table headers and assertion messages are messages; one-word
    mosaic and dictionary keys, ``loc=`` and ``color=``, one-word comparisons, a lone ``"none"``
    and docstrings are code."""
    assert [t.body for t in translation.code_texts(CELL)] == [
        "speed v [m/s]",
        "weave",
        "stable from {lo:.3f} to {hi:.3f} m/s",
        "steer torque",  # a key of several words is words, translated alike wherever it is
        "parameter",
        "value",
        "boundary",  # one word among labels of several: a table's header
        "exact [m/s]",
        "x = {x} must be positive",
        "{x:.2f} kg",
    ]


def test_the_translated_code_cells_are_the_english_code():
    """In every notebook of the book and the problem sets, each code cell of the Portuguese edition
    parses and is the English cell's code but for its words: same names, calls, format fields
    and numbers; only the string literals of :func:`code_texts` differ."""
    changed = 0
    for page in translation.pages():
        if page.suffix != ".ipynb":
            continue
        translate = translation.translator(LANGUAGE, page)
        for cell in nbformat.read(page, as_version=4).cells:
            if cell.cell_type != "code" or not translation.code_texts(cell.source):
                continue
            portuguese = translation.translate_code(cell.source, translate)
            assert code_without_words(portuguese) == code_without_words(cell.source), (page.name, cell.source)
            changed += portuguese != cell.source
    assert changed > 100, changed  # the check compared translated cells, not English ones


@pytest.mark.parametrize(
    ("english", "portuguese", "why"),
    [
        ("at {v:.3f} m/s", "a {v:.2f} m/s", "{v:.3f}"),  # a format spec changed: another number shown
        ("at {v:.3f} m/s", "a {velocidade:.3f} m/s", "{v:.3f}"),  # a field renamed: a NameError
        ("M before:\\n", "M antes:", "\\n"),  # an escape lost
        ("width {w:.1f} m at 5 m/s", "largura {w:.1f} m a 6 m/s", "5"),  # a typed number changed
        ("roll $\\phi$", "inclinação", "$\\phi$"),  # math lost
        ("the {name}", 'o "{name}"', None),  # the literal's own quote ends it: not one literal
    ],
)
def test_the_code_form_check_sees_what_a_translation_broke(english, portuguese, why):
    """Positive controls of :func:`code_form` on an f-string literal between double quotes."""
    before, after = translation.code_form("f", '"', english), translation.code_form("f", '"', portuguese)
    if why is None:
        assert after is None
    else:
        assert why in before - after, (before, after)


def test_a_broken_code_translation_fails_the_catalogue_check(tmp_path, monkeypatch):
    """The checker applies the code rules to a code cell's messages: a planted lost field is listed."""
    monkeypatch.setattr(translation, "ROOT", tmp_path)
    monkeypatch.setattr(translation, "LOCALES", tmp_path / "locales")
    page = tmp_path / "page.ipynb"
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell('print(f"stable from {lo:.3f} m/s")')]
    nbformat.write(nb, page)
    monkeypatch.setattr(translation, "pages", lambda: [page])
    assert translation.update(LANGUAGE) == {"new": 1}
    path = translation.catalogue_path(LANGUAGE, page)
    po = polib.pofile(str(path), wrapwidth=0)
    assert po[0].msgctxt == translation.CODE
    po[0].msgstr = "autoestável a partir de {lo:.2f} m/s"
    po.save(str(path))
    (problem,) = translation.problems(LANGUAGE)
    assert "changes the code's fields" in problem and "{lo:.3f}" in problem
    po[0].msgstr = "autoestável a partir de {lo:.3f} m/s"
    po.save(str(path))
    assert translation.problems(LANGUAGE) == []
    out = tmp_path / "out"
    translation.apply(LANGUAGE, out, [page])
    (cell,) = nbformat.read(out / "page.ipynb", as_version=4).cells
    assert cell.source == 'print(f"autoestável a partir de {lo:.3f} m/s")'


def test_a_key_the_prose_reads_is_translated_in_the_prose_too(tmp_path, monkeypatch):
    """A dictionary key of several words is translated in the code; the prose's ``{eval}`` that
    reads it (the same expression in both editions) gets the same translation, or it would fail
    in Portuguese. Planted: a page whose prose reads a translated key; its Portuguese runs."""
    monkeypatch.setattr(translation, "ROOT", tmp_path)
    monkeypatch.setattr(translation, "LOCALES", tmp_path / "locales")
    page = tmp_path / "page.ipynb"
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_code_cell('rel = {"below the range": 1.5}\nprint(*rel)'),
        nbformat.v4.new_markdown_cell("It is {eval}`f\"{rel['below the range']:.1f}\"` % below."),
    ]
    nbformat.write(nb, page)
    monkeypatch.setattr(translation, "pages", lambda: [page])
    translation.update(LANGUAGE)
    path = translation.catalogue_path(LANGUAGE, page)
    po = polib.pofile(str(path), wrapwidth=0)
    for entry in po:
        entry.msgstr = (
            "abaixo da faixa"
            if entry.msgctxt
            else entry.msgid.replace("It is", "É").replace("% below", "% abaixo")
        )
    po.save(str(path))
    assert translation.problems(LANGUAGE) == []
    translation.apply(LANGUAGE, tmp_path / "out", [page])
    code, prose = nbformat.read(tmp_path / "out" / "page.ipynb", as_version=4).cells
    assert code.source == 'rel = {"abaixo da faixa": 1.5}\nprint(*rel)'
    assert prose.source == "É {eval}`f\"{rel['abaixo da faixa']:.1f}\"` % abaixo."
    namespace: dict = {}
    exec(code.source.replace("print(*rel)", ""), namespace)
    assert eval(re.search(r"\{eval\}`(.*)`", prose.source).group(1), namespace) == "1.5"


def test_a_hidden_check_says_what_it_is_in_the_edition_s_language(tmp_path, monkeypatch):
    """JupyterLab shows a collapsed hidden check as its first line, a comment: the Portuguese
    notebook's says it in Portuguese, and a translation that is not a comment is refused."""
    monkeypatch.setattr(translation, "ROOT", tmp_path)
    monkeypatch.setattr(translation, "LOCALES", tmp_path / "locales")
    (tmp_path / "_config.yml").write_text("title: A book\nauthor: Someone\n", encoding="utf-8")
    (tmp_path / "_toc.yml").write_text("root: page\n", encoding="utf-8")
    page = tmp_path / "page.ipynb"
    nb = nbformat.v4.new_notebook()
    check = nbformat.v4.new_code_cell(
        f"{translation.check_header()}\nassert x == 1", metadata={"tags": ["remove-cell"]}
    )
    nb.cells = [nbformat.v4.new_code_cell("x = 1"), check]
    nbformat.write(nb, page)
    toc = tmp_path / "_toc.yml"
    monkeypatch.setattr(translation, "pages", lambda: [toc, page])
    monkeypatch.setattr(translation, "theme_words", lambda: [])
    translation.update(LANGUAGE)
    path = translation.catalogue_path(LANGUAGE, toc)
    po = polib.pofile(str(path), wrapwidth=0)
    for entry in po:
        entry.msgstr = "Um livro" if entry.msgctxt == translation.TITLE else "Alguém"
    header = po.find(translation.check_header(), msgctxt=translation.CHECK)
    header.msgstr = "Uma verificação dos números acima"  # planted: not a comment
    po.save(str(path))
    assert [p.split(": ", 2)[2] for p in translation.problems(LANGUAGE)] == [
        "the translation must stay a one-line comment (# ...)"
    ]
    header.msgstr = "# Uma verificação dos números acima (o site omite esta célula)"
    po.save(str(path))
    assert translation.problems(LANGUAGE) == []
    translation.apply(LANGUAGE, tmp_path / "out", [page])
    cells = nbformat.read(tmp_path / "out" / "page.ipynb", as_version=4).cells
    assert cells[1].source == "# Uma verificação dos números acima (o site omite esta célula)\nassert x == 1"
