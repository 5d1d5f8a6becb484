"""The Portuguese edition's catalogues are complete, up to date and faithful in form to the English.

``scripts/translation.py`` cuts the English prose into messages; ``locales/pt_BR`` holds their
translations. A changed English paragraph has no translation until a translator updates it
(``make translations`` marks the old one fuzzy), so these tests fail on a missing or outdated
translation, and on one that lost a computed value, a code or math piece, a cross-reference
target or a typed number. Each detector is proved on a planted defect.
"""

from __future__ import annotations

import nbformat
import polib
import pytest

from tests.conftest import script

translation = script("translation")
LANGUAGE = "pt_BR"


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
