"""The built site's HTML, read as files: offline, small, numbered, complete.

These need no browser, only the site that ``make book`` built (see
``conftest.py`` for where it is looked for and when the tests skip).
"""

from __future__ import annotations

import importlib
import inspect
import json
import pkgutil
import re
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest
import yaml

import bikelib
from tests.conftest import toc_notebooks

ROOT = Path(__file__).resolve().parents[2]

#: The whole built site may take at most this many bytes (15 MB).
MAX_SITE_BYTES = 15_000_000

#: Attributes through which a page makes the browser load something.
LOADING_ATTRIBUTES = {
    "script": ("src",),
    "link": ("href",),
    "img": ("src", "srcset"),
    "iframe": ("src",),
    "source": ("src", "srcset"),
    "video": ("src", "poster"),
    "audio": ("src",),
    "embed": ("src",),
    "object": ("data",),
    "input": ("src",),
}

_CSS_URL = re.compile(r"""url\(\s*['"]?([^'")\s]+)|@import\s+['"]([^'"]+)""")


def is_external(url: str) -> bool:
    """True for an address on another host (``http://``, ``https://``, ``//``)."""
    return bool(re.match(r"^\s*(https?:)?//", url, re.IGNORECASE))


class _LoadedURLs(HTMLParser):
    """Collects the URLs a page loads (not the ``<a href>`` it links to)."""

    def __init__(self) -> None:
        super().__init__()
        self.urls: list[str] = []
        self._in_style = False

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        values = dict(attrs)
        if tag == "link" and "preconnect" in (values.get("rel") or ""):
            self.urls.append(values.get("href") or "")
        for name in LOADING_ATTRIBUTES.get(tag, ()):
            for url in re.split(r",\s*", values.get(name) or ""):
                if url:
                    self.urls.append(url.split()[0])
        if values.get("style"):
            self.urls.extend(css_urls(values["style"]))
        self._in_style = tag == "style"

    def handle_endtag(self, tag: str) -> None:
        if tag == "style":
            self._in_style = False

    def handle_data(self, data: str) -> None:
        if self._in_style:
            self.urls.extend(css_urls(data))


def css_urls(css: str) -> list[str]:
    """The URLs that a stylesheet loads (``url(...)`` and ``@import``)."""
    return [a or b for a, b in _CSS_URL.findall(css)]


def loaded_urls(html: str) -> list[str]:
    """The URLs that an HTML page makes the browser load."""
    parser = _LoadedURLs()
    parser.feed(html)
    return parser.urls


def test_the_scanner_finds_cdn_scripts_styles_and_fonts():
    """The checks below are only as good as this scanner: it must see a CDN."""
    page = """<html><head>
      <script src="https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js"></script>
      <link rel="stylesheet" href="//fonts.googleapis.com/css?family=Lato">
      <style>@font-face { src: url('https://example.org/f.woff2'); }</style>
      <script src="_static/local.js"></script>
      </head><body><a href="https://doi.org/10.1098/rspa.2007.1857">paper</a></body></html>"""
    external = [u for u in loaded_urls(page) if is_external(u)]
    assert external == [
        "https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js",
        "//fonts.googleapis.com/css?family=Lato",
        "https://example.org/f.woff2",
    ]


def html_pages(site: Path) -> list[Path]:
    return sorted(site.rglob("*.html"))


def test_no_page_loads_anything_from_the_internet(site):
    found = {}
    for page in html_pages(site):
        external = [u for u in loaded_urls(page.read_text(encoding="utf-8")) if is_external(u)]
        if external:
            found[str(page.relative_to(site))] = external
    for css in sorted(site.rglob("*.css")):
        external = [u for u in css_urls(css.read_text(encoding="utf-8")) if is_external(u)]
        if external:
            found[str(css.relative_to(site))] = external
    assert not found, f"external scripts/styles/fonts: {found}"


#: What configures a service this book does not use: live code (thebe), Binder, a
#: kernel to request, a CDN's address in a script's text.
_SERVICE = re.compile(r"x-thebe-config|binderOptions|kernelName\s*=|mybinder\.org|unpkg\.com|THEBE_JS_URL")


def service_configurations(html: str) -> list[str]:
    """The configurations of outside services in a page (in ``<script>`` text too, which loads nothing)."""
    return sorted(set(_SERVICE.findall(html)))


def test_the_detector_of_service_configurations_sees_thebes():
    planted = """<div><script type="text/x-thebe-config">{ requestKernel: true, binderOptions: {
        repo: "binder-examples/jupyter-stacks-datascience" } }</script><script>kernelName = 'python3'</script></div>"""
    assert service_configurations(planted) == ["binderOptions", "kernelName =", "x-thebe-config"]
    assert service_configurations("<p>Binder is not mentioned as a service here.</p>") == []


def test_no_page_configures_a_service_the_book_does_not_use(site):
    """Was: twenty pages carried sphinx-thebe's configuration of an unrelated Binder repository."""
    found = {
        str(page.relative_to(site)): hits
        for page in html_pages(site)
        if (hits := service_configurations(page.read_text(encoding="utf-8")))
    }
    assert not found, f"configurations of outside services: {found}"


def test_mathjax_is_served_by_the_site(site):
    """Pages with mathematics load MathJax 3 from _static/, with its fonts."""
    math_pages = [p for p in html_pages(site) if 'class="math' in p.read_text(encoding="utf-8")]
    assert math_pages, "no page with mathematics: the check would be empty"
    for page in math_pages:
        srcs = [u for u in loaded_urls(page.read_text(encoding="utf-8")) if "mathjax" in u]
        assert srcs, f"{page.name}: has mathematics but loads no MathJax"
        for src in srcs:
            assert (page.parent / urlsplit(src).path).resolve().is_file(), (page, src)
    mathjax = site / "_static" / "mathjax"
    assert "MathJax" in (mathjax / "tex-mml-chtml.js").read_text(encoding="utf-8")
    assert list((mathjax / "output" / "chtml" / "fonts" / "woff-v2").glob("*.woff"))
    assert (mathjax / "LICENSE").is_file()


#: Files that a reader downloads on purpose, and their bounds [bytes]
DOWNLOADS = {"book.pdf": 20_000_000, "bicycle-book-notebooks.zip": 2_000_000}


def test_each_edition_of_the_site_is_at_most_15_MB(site):
    """The English edition (the root, with the theme's files both share) and the Portuguese one (pt/)."""
    editions = {"English": site, "Portuguese": site / "pt"}
    for edition, root in editions.items():
        files = [
            p
            for p in root.rglob("*")
            if p.is_file()
            and p.relative_to(root).name not in DOWNLOADS
            and not (root == site and p.relative_to(site).parts[0] == "pt")
        ]
        size = sum(p.stat().st_size for p in files)
        biggest = sorted(((p.stat().st_size, str(p.relative_to(site))) for p in files), reverse=True)[:5]
        assert size <= MAX_SITE_BYTES, (
            f"the {edition} edition is {size / 1e6:.1f} MB; largest files: {biggest}"
        )
        for name, bound in DOWNLOADS.items():
            if (root / name).is_file():
                assert (root / name).stat().st_size <= bound, (edition, name)
    assert (site / "pt" / "index.html").is_file(), "both editions are measured"


def toc() -> dict:
    return yaml.safe_load((ROOT / "_toc.yml").read_text())


def numbered_chapters() -> list[str]:
    """The chapters of the numbered parts of _toc.yml, in order."""
    return [
        c["file"] for part in toc().get("parts", []) if part.get("numbered") for c in part.get("chapters", [])
    ]


def test_chapters_are_numbered_in_order(site):
    chapters = numbered_chapters()
    assert chapters, "no numbered part in _toc.yml"
    numbers = []
    for chapter in chapters:
        html = (site / f"{chapter}.html").read_text(encoding="utf-8")
        article = html[html.index('<article class="bd-article"') :]
        title = re.search(r"<h1>(.*?)</h1>", article, re.S)
        assert title, f"{chapter}: no title"
        number = re.search(r'section-number">(\d+)\.\s*</span>', title.group(1))
        assert number, f"{chapter}: its title {title.group(1)[:80]!r} has no chapter number"
        numbers.append(int(number.group(1)))
    assert numbers == list(range(1, len(chapters) + 1)), dict(zip(chapters, numbers))


def test_figures_equations_and_tables_are_numbered_by_chapter(site):
    """``Fig. 3.2``, ``(3.1)``, ``Table 3.1``: numbered within their chapter."""
    counted = 0
    for n, chapter in enumerate(numbered_chapters(), start=1):
        html = (site / f"{chapter}.html").read_text(encoding="utf-8")
        figures = re.findall(r"<figure.*?</figure>", html, re.S)
        for fig in figures:
            assert re.search(rf'caption-number">Fig\. {n}\.\d+', fig), (
                f"{chapter}: an unnumbered figure: {fig[:200]}"
            )
        tables = re.findall(r"<table[^>]*>\s*<caption>.*?</caption>", html, re.S)
        for table in tables:
            assert re.search(rf'caption-number">Table {n}\.\d+', table), (chapter, table[:200])
        labelled = re.findall(r'<div class="math[^"]*" id="equation-[^"]+">\s*(.*?)</div>', html, re.S)
        for eq in labelled:
            assert re.search(rf'class="eqno">\({n}\.\d+\)', eq), (chapter, eq[:200])
        counted += len(figures) + len(tables) + len(labelled)
    assert counted, "no figure, table or labelled equation in the numbered chapters"


def test_figures_are_images_not_text(site):
    """A figure cell shows an image (a figure left as its text repr is a defect)."""
    for page in toc_notebooks():
        html = (site / f"{page}.html").read_text(encoding="utf-8")
        assert "&lt;Figure size" not in html, f"{page}: a matplotlib figure rendered as text, not as an image"
        for fig in re.findall(r"<figure.*?</figure>", html, re.S):
            images = re.findall(r'<img[^>]*src="([^"]+)"', fig)
            assert images, f"{page}: a figure without an image: {fig[:200]}"
            for src in images:
                if not src.startswith("data:"):
                    assert (site / page).parent.joinpath(unquote(src)).resolve().is_file(), src


@pytest.mark.parametrize("page", toc_notebooks())
def test_each_notebook_page_has_a_download_button(site, page):
    html = (site / f"{page}.html").read_text(encoding="utf-8")
    name = Path(page).name
    link = re.search(rf'href="([^"]*_sources/[^"]*{re.escape(name)}\.ipynb)"', html)
    assert link, f"{page}: no download button for {name}.ipynb"
    assert "btn-download-source-button" in html
    notebook = json.loads((site / page).parent.joinpath(link.group(1)).resolve().read_text())
    assert notebook["cells"], "the downloadable notebook is empty"


def bib_keys() -> list[str]:
    return re.findall(r"@\w+\{([^,\s]+),", (ROOT / "book" / "references.bib").read_text())


def test_bibliography_page_lists_every_reference_and_citations_link_to_it(site):
    html = (site / "book" / "references.html").read_text(encoding="utf-8")
    entries = re.findall(r'<div class="citation" id="([^"]+)"', html)
    assert len(entries) == len(bib_keys()), (entries, bib_keys())
    assert "Meijaard" in html and "Dias" in html
    cited = set()
    for page in html_pages(site):
        cited |= set(re.findall(r'href="[^"]*references\.html#(id\d+)"', page.read_text(encoding="utf-8")))
    assert cited and cited <= set(entries), (cited, entries)


def public_callables() -> list[str]:
    """``bikelib.<module>.<name>`` of every function and class in a module's ``__all__``."""
    names = []
    for info in pkgutil.walk_packages(bikelib.__path__, "bikelib."):
        if any(part.startswith("_") for part in info.name.split(".")):
            continue
        module = importlib.import_module(info.name)
        for name in getattr(module, "__all__", []):
            obj = getattr(module, name)
            if (inspect.isfunction(obj) or inspect.isclass(obj)) and getattr(
                obj, "__module__", ""
            ) == info.name:
                names.append(f"{info.name}.{name}")
    return names


def test_api_page_documents_every_public_function_with_its_doctests(site):
    """book/api.md: every public function and class, each doctest shown."""
    html = "\n".join(
        p.read_text(encoding="utf-8")
        for p in [site / "book" / "api.html", *sorted((site / "book" / "api").glob("*.html"))]
    )
    documented = set(re.findall(r'<dt class="sig sig-object py" id="([^"]+)"', html))
    missing = [n for n in public_callables() if n not in documented]
    assert not missing, f"add these to book/api.md (automodule): {missing}"
    # an object's part of the page runs to the next object that is not one of its members (the
    # attributes of a class's Attributes section come before its Examples)
    starts = [(m.start(), m[1]) for m in re.finditer(r'<dt class="sig sig-object py" id="([^"]+)"', html)]
    chunks = {}
    for k, (start, name) in enumerate(starts):
        ends = [pos for pos, other in starts[k + 1 :] if not other.startswith(f"{name}.")]
        chunks[name] = html[start : ends[0] if ends else len(html)]
    without = []
    for name in public_callables():
        module, _, attr = name.rpartition(".")
        doc = inspect.getdoc(getattr(importlib.import_module(module), attr)) or ""
        if ">>>" in doc and "&gt;&gt;&gt;" not in chunks.get(name, ""):
            without.append(name)
    assert not without, f"doctests not shown on the API page: {without}"
