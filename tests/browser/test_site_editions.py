"""The Portuguese edition of the site (``_build/html/pt``, ``make book-pt``) against the English one.

- Both editions have the same pages, and every page links to the same page of the other
  edition, both ways, with its language named.
- The Portuguese pages declare their language and leave no English paragraph in their main
  text (by the share of English function words, code and math left out); the detector is
  proved on English pages and on a planted paragraph.
- Numbers are computed, not translated: the numbers of each page's main text are the same in
  both editions, page by page.
"""

from __future__ import annotations

import re
from collections import Counter
from pathlib import Path
from urllib.parse import urljoin

import pytest
from bs4 import BeautifulSoup

from bikelib import PARAMETER_NAMES
from bikelib.model import QUANTITY_NAMES
from tests.browser.conftest import skip_or_fail
from tests.conftest import code_without_words

PREFIX = "pt"
#: English words that Portuguese prose does not use; a paragraph mostly of other words is not English.
ENGLISH_WORDS = frozenset(
    "the of and is to in that with for are by which this at on from its it be an or not "
    "their has have was were when where into than then these those there".split()
)
#: Share of English function words above which a paragraph of enough words reads as English.
ENGLISH_SHARE = 0.12
MIN_WORDS = 8


@pytest.fixture(scope="module")
def pt_site(site: Path) -> Path:
    path = site / PREFIX
    if not (path / "index.html").is_file():
        skip_or_fail(f"the Portuguese edition is not built in {path}: run `make book-pt` after `make book`")
    return path


def book_pages(root: Path) -> set[str]:
    """The pages of an edition (relative paths), without the other edition's, search and index."""
    return {
        p.relative_to(root).as_posix()
        for p in root.rglob("*.html")
        if p.relative_to(root).parts[0] not in ("_static", PREFIX, "_sources", "_images")
        and p.name not in ("search.html", "genindex.html", "py-modindex.html")
        and p.relative_to(root).as_posix() != "index.html"  # the redirect to the introduction
    }


def soup(path: Path) -> BeautifulSoup:
    return BeautifulSoup(path.read_text(encoding="utf-8"), "html.parser")


def main_text_blocks(page: BeautifulSoup) -> list[str]:
    """The prose of a page's article: paragraphs, list items, headings, captions, table cells.

    Left out: code, math, cell outputs, the edition link, quotations (a quoted reference keeps
    its title), and the library's docstrings on the API pages (its module docstrings and
    members, English as the code is): a module's docstring starts at its ``module-`` target,
    and runs to the next heading.
    """
    article = page.find("article") or page
    for target in article.select('[id^="module-"]'):
        for tag in [target, *target.find_next_siblings()]:
            if tag.name in ("h1", "h2", "h3", "h4", "section"):
                break
            tag.decompose()
    for tag in article.select(
        "pre, code, .math, .MathJax, mjx-container, div.cell_output, div.output, dl.py, "
        "p.bk-edition, .headerlink, span.eqno, .citation, .bibliography, div.highlight, blockquote"
    ):
        tag.decompose()
    blocks = []
    for tag in article.find_all(["p", "li", "h1", "h2", "h3", "h4", "figcaption", "td", "th", "dt", "dd"]):
        if tag.find(["p", "li"]):  # its paragraphs are counted on their own
            continue
        text = " ".join(tag.get_text(" ").split())
        text = re.sub(r"\$[^$]*\$|\\\(.*?\\\)", " ", text)
        if text:
            blocks.append(text)
    return blocks


def english_blocks(blocks: list[str]) -> list[str]:
    """The blocks that read as English: enough words, and a high share of English function words."""
    found = []
    for text in blocks:
        words = re.findall(r"[a-zA-Zà-úÀ-Ú]+", text.lower())
        if len(words) >= MIN_WORDS and sum(w in ENGLISH_WORDS for w in words) / len(words) > ENGLISH_SHARE:
            found.append(text)
    return found


def numbers(blocks: list[str]) -> Counter:
    """The numbers written in a page's main text."""
    return Counter(n for text in blocks for n in re.findall(r"(?<![\w.])\d+(?:\.\d+)?", text))


def test_both_editions_have_the_same_pages(site, pt_site):
    english, portuguese = book_pages(site), book_pages(pt_site)
    assert len(english) > 30
    assert english == portuguese


def test_every_page_links_to_the_same_page_in_the_other_language(site, pt_site):
    for rel in sorted(book_pages(site)):
        for root, tag, other_root in ((site, "pt-BR", pt_site), (pt_site, "en", site)):
            page = soup(root / rel)
            links = page.select("a.bk-edition-link")
            assert [a["hreflang"] for a in links] == [tag], rel
            target = (root / rel).parent / links[0]["href"]
            assert target.resolve() == (other_root / rel).resolve(), (rel, links[0]["href"])
            assert page.select_one(f'link[rel="alternate"][hreflang="{tag}"]'), rel
            assert urljoin("x/", links[0]["href"])  # a relative address: works offline


def test_the_portuguese_pages_say_their_language(pt_site, site):
    assert soup(pt_site / "book" / "intro.html").html["lang"] in ("pt-BR", "pt_BR", "pt")
    assert soup(site / "book" / "intro.html").html["lang"] == "en"


def test_the_english_detector_sees_english_pages_and_a_planted_paragraph(site):
    """Positive control: the English chapters read as English, and so does a planted paragraph."""
    english = english_blocks(main_text_blocks(soup(site / "notebooks" / "06_eigenvalues_vs_speed.html")))
    assert len(english) >= 10
    planted = (
        "A bicicleta é autoestável. The bicycle is self-stable between the weave and the capsize speeds."
    )
    portuguese = "A bicicleta é autoestável entre as velocidades de weave e de capsize, como mostra a figura."
    assert english_blocks([planted, portuguese]) == [planted]


def test_no_english_paragraph_is_left_in_the_portuguese_edition(pt_site):
    left = {}
    for rel in sorted(book_pages(pt_site)):
        found = english_blocks(main_text_blocks(soup(pt_site / rel)))
        if found:
            left[rel] = [text[:100] for text in found]
    assert not left, f"English left in {len(left)} page(s): {left}"


def test_the_number_check_sees_a_number_typed_differently():
    """Positive control: a value retyped (4.29 for 4.30) or dropped is a difference."""
    assert numbers(["a velocidade é 4.30 m/s em 2 casos"]) == numbers(["the speed is 4.30 m/s in 2 cases"])
    assert numbers(["a velocidade é 4.29 m/s em 2 casos"]) != numbers(["the speed is 4.30 m/s in 2 cases"])
    assert numbers(["a velocidade é de alguns m/s"]) != numbers(["the speed is 4.30 m/s"])


def test_every_page_shows_the_same_numbers_in_both_editions(site, pt_site):
    differ = {}
    for rel in sorted(book_pages(site)):
        en, pt = numbers(main_text_blocks(soup(site / rel))), numbers(main_text_blocks(soup(pt_site / rel)))
        if en != pt:
            differ[rel] = {"only English": dict(en - pt), "only Portuguese": dict(pt - en)}
    assert not differ, differ


#: Words that both editions write in what code shows: units, symbols, the code's names (the
#: library's functions and parameters, variables printed beside their values), the modes' field
#: names, and words that Portuguese writes as English does.
SAME_WORDS = frozenset(
    """
    kg rad deg sec fig
    phi delta psi lambda lam sigma omega beta det min max sqrt asinh tan cos sin log
    weave capsize caster benchmark lqr pbh tms bikelib float control riccati routh hurwitz
    carvallo whipple true false
    real linear zero zeros lateral final total vertical normal singular torque torques rel
    angular laplace encoder
    """.split()
) | {name.lower() for name in (*PARAMETER_NAMES, *QUANTITY_NAMES)}
#: What code writes in English in both editions, on purpose: names of models and exercises,
#: display math, and the library's refusals (its errors are English, as Python's are).
NOT_WORDS = re.compile(
    r"\bex-[\w-]+|two-mass-skate|\\\[.*?\\\]|\\begin\{\w+\}|\\end\{\w+\}"
    r"|[^.]*break the triangle inequality.*"
    r"|\bOnce Loop Reflect\b",  # matplotlib's animation buttons
    re.S,
)


def output_blocks(page: BeautifulSoup) -> list[str]:
    """The text of each cell output of a page's article, in order (printed lines, tables, feedback)."""
    article = page.find("article") or page
    for name in article.select("div.cell_output code"):  # the library's names in a table it writes
        name.decompose()
    return [" ".join(out.get_text(" ").split()) for out in article.select("div.cell_output")]


def figure_blocks(page: BeautifulSoup, path: Path) -> list[str]:
    """The words of each SVG figure of a page's article, in order: its titles, labels, legends and
    annotations. Tick labels are left out: where the axes fall depends on how long the words
    around them are, and so which round numbers label them."""
    import xml.etree.ElementTree as ET

    def texts(element, in_ticks: bool = False) -> list[str]:
        in_ticks = in_ticks or re.match(r"[xy]tick_\d", element.get("id", "")) is not None
        if element.tag.rsplit("}", 1)[-1] == "text":
            # mathtext writes a glyph per tspan, its spaces too; its italic glyphs are symbols
            glyphs = [
                t.text or ""
                for t in element
                if t.tag.rsplit("}", 1)[-1] == "tspan" and "oblique" not in t.get("style", "")
            ]
            text = "".join(glyphs) if len(element) else element.text or ""
            return [] if in_ticks else [text.replace("\xa0", " ").strip()]
        return [t for child in element for t in texts(child, in_ticks)]

    article = page.find("article") or page
    blocks = []
    for img in article.find_all("img"):
        src = img.get("src", "")
        if src.endswith(".svg"):
            found = texts(ET.parse((path.parent / src).resolve()).getroot())
            blocks.append(" | ".join(t for t in found if t))
    return blocks


def words(text: str) -> set[str]:
    """The words of three letters or more of ``text``, lower case, math and :data:`NOT_WORDS` left out."""
    text = NOT_WORDS.sub(" ", re.sub(r"\$[^$]*\$|\\\(.*?\\\)", " ", text))
    return {w.lower() for w in re.findall(r"(?<![\w\\])[A-Za-z]{3,}(?![\w])", text)}


def english_left(english: list[str], portuguese: list[str]) -> list[tuple[int, list[str]]]:
    """``(block, words)`` for each pair of blocks (the same output or figure in both editions) whose
    Portuguese keeps English words other than :data:`SAME_WORDS`."""
    return [
        (k, sorted((words(en) & words(pt)) - SAME_WORDS))
        for k, (en, pt) in enumerate(zip(english, portuguese))
        if (words(en) & words(pt)) - SAME_WORDS
    ]


def code_written(root: Path, rel: str) -> list[str]:
    """What the code of a page writes: each cell output, then each figure."""
    page = soup(root / rel)
    return output_blocks(page) + figure_blocks(page, root / rel)


def test_the_detector_of_english_in_outputs_sees_a_label_left_english(site):
    """Positive control: an untranslated axis label and a printed line are found; units, symbols
    and the modes' names are not English."""
    english = ["speed v [m/s] | 0.0 | 2.5", "self-stable from 4.2924 to 6.0243 m/s", "weave 0.5 kg rad"]
    portuguese = ["speed v [m/s] | 0.0 | 2.5", "autoestável de 4.2924 a 6.0243 m/s", "weave 0.5 kg rad"]
    assert english_left(english, portuguese) == [(0, ["speed"])]
    page = site / "notebooks" / "06_eigenvalues_vs_speed.html"  # a mathtext title is read whole
    assert " = 50 kg: real parts" in " | ".join(figure_blocks(soup(page), page))
    assert english_left(english[1:], ["self-stable de 4.2924 a 6.0243 m/s"]) == [(0, ["self", "stable"])]


def test_the_code_of_the_portuguese_edition_writes_portuguese_and_the_same_numbers(site, pt_site):
    """Every cell output and figure of the Portuguese pages: no English word left (but names and
    symbols), and exactly the numbers of the English edition's same output or figure."""
    left, differ, compared = {}, {}, 0
    for rel in sorted(book_pages(site)):
        english, portuguese = code_written(site, rel), code_written(pt_site, rel)
        assert len(english) == len(portuguese), rel
        compared += len(english)
        if found := english_left(english, portuguese):
            left[rel] = [(k, w, portuguese[k][:90]) for k, w in found]
        for k, (en, pt) in enumerate(zip(english, portuguese)):
            if numbers([en]) != numbers([pt]):
                differ.setdefault(rel, []).append((k, dict(numbers([en]) - numbers([pt])), pt[:90]))
    assert compared > 150, compared
    assert not left, f"English left in the outputs of {len(left)} page(s): {left}"
    assert not differ, differ


def chrome_words(page: BeautifulSoup) -> set[str]:
    """What a page shows around its article: the theme's texts, tooltips, labels and placeholders."""
    for tag in page(["script", "style", "article"]):
        tag.decompose()
    shown = {" ".join(t.split()) for t in page.find_all(string=True) if t.strip()}
    for tag in page.find_all(True):
        shown |= {tag[a] for a in ("title", "aria-label", "placeholder") if tag.get(a)}
    return shown


def theme_words_in_english() -> set[str]:
    """The theme's words that the Portuguese edition translates (``msgctxt "theme"``), in English."""
    from tests.conftest import script

    return {text for text, _ in script("translation").theme_words()}


def test_the_theme_speaks_the_edition_s_language(site, pt_site):
    """Around the article (skip link, search box, page navigation, colour modes) the Portuguese
    pages show none of the theme's English words; the English pages show them (positive control)."""
    english = theme_words_in_english()
    on_english = chrome_words(soup(site / "notebooks" / "06_eigenvalues_vs_speed.html")) & english
    assert {"Skip to main content", "Back to top", "Search this book...", "On this page"} <= on_english
    left = {}
    for rel in sorted(book_pages(pt_site)):
        if found := chrome_words(soup(pt_site / rel)) & english:
            left[rel] = sorted(found)
    assert not left, left


EXPLORER_PAGE = "notebooks/08_design_and_explorer.html"


def explorer_words(browser_context, url: str) -> dict[str, str]:
    """What the explorer on ``url`` says: its result, first slider's label, reset button and plot title."""
    page = browser_context.new_page()
    page.goto(url, wait_until="load")
    page.wait_for_function("window.bikelib && document.querySelector('#bx-result')?.textContent")
    words = page.evaluate(
        """() => ({
          result: document.querySelector('#bx-result').textContent,
          label: document.querySelector('#bx-mB-label').textContent,
          reset: document.querySelector('#bx-reset').textContent,
          plot: document.querySelector('#bx-real-title').textContent,
          vWeave: document.querySelector('#bx-result').dataset.vWeave,
        })"""
    )
    page.close()
    return words


def test_the_explorer_speaks_the_edition_s_language_and_computes_the_same(site_url, pt_site, browser_context):
    """The explorer's words come from the library's catalogue for the edition; its numbers do not change."""
    en = explorer_words(browser_context, site_url + EXPLORER_PAGE)
    pt = explorer_words(browser_context, site_url + f"{PREFIX}/" + EXPLORER_PAGE)
    assert en["result"].startswith("Self-stable from v_weave = ") and en["reset"] == "Reset: benchmark"
    assert (
        pt["result"].startswith("Autoestável de v_weave = ")
        and pt["reset"] == "Restaurar: bicicleta de referência"
    )
    assert pt["label"].startswith("massa do quadro") and pt["plot"].startswith("Partes reais dos autovalores")
    assert pt["vWeave"] == en["vWeave"] and numbers([pt["result"]]) == numbers([en["result"]])
    assert english_blocks([pt["result"], pt["plot"]]) == []


def test_the_portuguese_pdf_is_the_portuguese_book(site, pt_site):
    """make pdf builds both editions' PDFs; the Portuguese one has the Portuguese chapters."""
    from pypdf import PdfReader

    for root in (site, pt_site):
        if not (root / "book.pdf").is_file():
            skip_or_fail(f"{root / 'book.pdf'} is missing: run `make pdf` after `make book`")
    english, portuguese = PdfReader(site / "book.pdf"), PdfReader(pt_site / "book.pdf")
    pt_text = " ".join(page.extract_text() for page in portuguese.pages[:20])
    en_text = " ".join(page.extract_text() for page in english.pages[:20])
    assert "CAPÍTULO" in pt_text and "bicicleta de referência" in pt_text
    assert "CAPÍTULO" not in en_text and "benchmark bicycle" in en_text
    assert abs(len(portuguese.pages) - len(english.pages)) < 0.2 * len(english.pages)


def search_results(browser_context, url: str) -> list[str]:
    """The addresses of the pages that the site's search page lists for its query."""
    page = browser_context.new_page()
    page.goto(url, wait_until="load")
    page.wait_for_function(
        "document.querySelector('#search-results p.search-summary')?.textContent", timeout=30_000
    )
    found = page.evaluate(
        "() => [...document.querySelectorAll('#search-results ul.search li a')].map((a) => a.href)"
    )
    page.close()
    return found


def test_search_works_within_each_language(site_url, pt_site, browser_context):
    """A Portuguese word finds Portuguese pages in the Portuguese edition and nothing in the English one."""
    portuguese = search_results(browser_context, site_url + f"{PREFIX}/search.html?q=autovalores")
    assert len(portuguese) >= 5 and all(f"/{PREFIX}/" in url for url in portuguese), portuguese[:5]
    assert search_results(browser_context, site_url + "search.html?q=autovalores") == []
    english = search_results(browser_context, site_url + "search.html?q=eigenvalues")
    assert len(english) >= 5 and not any(f"/{PREFIX}/" in url for url in english)


def test_the_portuguese_download_has_the_same_code_and_translated_prose(site, pt_site):
    """Each edition's zip holds its notebooks: the same code in both (but the words it writes, and
    the Portuguese notebook's setting of the library's language in its first cell), prose in the
    edition's language."""
    import json
    import zipfile

    def notebooks(root: Path) -> dict[str, dict]:
        with zipfile.ZipFile(root / "bicycle-book-notebooks.zip") as archive:
            return {n: json.loads(archive.read(n)) for n in archive.namelist() if n.endswith(".ipynb")}

    english, portuguese = notebooks(site), notebooks(pt_site)
    assert english.keys() == portuguese.keys() and len(english) >= 15
    changed = 0
    for name in english:
        cells = [(c["cell_type"], "".join(c["source"])) for c in english[name]["cells"]]
        translated = [(c["cell_type"], "".join(c["source"])) for c in portuguese[name]["cells"]]
        assert [kind for kind, _ in cells] == [kind for kind, _ in translated], name
        code_en = [s for k, s in cells if k == "code"]
        code_pt = [s for k, s in translated if k == "code"]
        assert [code_without_words(s) for s in code_en] == [code_without_words(s) for s in code_pt], name
        assert sum('set_language("pt_BR")' in s for s in code_pt) == 1, name
        changed += sum(e != p for e, p in zip(code_en, code_pt))
        prose = [s for k, s in translated if k == "markdown" and len(s.split()) >= MIN_WORDS]
        assert prose and not english_blocks(prose), (name, english_blocks(prose)[:2])
    assert changed > 100, changed  # the words the code writes are Portuguese


#: Markdown emphasis left as asterisks in rendered text (MyST does not parse a role's text: a
#: translation once wrote {term}`*weave* <weave>`, which showed "*weave*").
_LITERAL_EMPHASIS = re.compile(r"(?<![\w*\\])\*[^\s*][^*]{0,60}\*(?![\w*])")


def literal_emphasis(blocks: list[str]) -> list[str]:
    """The pieces of ``blocks`` that are Markdown emphasis shown as asterisks."""
    return [hit for text in blocks for hit in _LITERAL_EMPHASIS.findall(text)]


def test_the_emphasis_detector_sees_asterisks_left_in_a_page():
    """Positive control: a planted term link with asterisks is seen; multiplication is not."""
    page = BeautifulSoup(
        "<article><p>O modo <a><span>*weave*</span></a> oscila; 2 * 3 = 6.</p></article>", "html.parser"
    )
    assert literal_emphasis(main_text_blocks(page)) == ["*weave*"]


def test_no_page_of_either_edition_shows_markdown_emphasis_as_asterisks(site, pt_site):
    shown = {}
    for root in (site, pt_site):
        for rel in sorted(book_pages(root)):
            if found := literal_emphasis(main_text_blocks(soup(root / rel))):
                shown[str((root / rel).relative_to(site))] = found[:5]
    assert not shown, shown
