"""Every page of the built site, opened in headless Chromium as a reader would, at two widths.

One pass (a session fixture) serves ``_build/html`` on localhost and opens each
HTML page at 1280x900, and each page of ``_toc.yml`` again at 390x844 (a phone),
each in one browser tab that goes from page to page. After MathJax has typeset a
page it records what went wrong (console errors, failed or external requests,
TeX left unrendered, broken images and links) and, for the chapters, measures
what would hide content from the reader:

- display equations: at 1280 px each fits its column and its number sits
  beside it, not on it; at 390 px an equation wider than the column scrolls
  sideways instead of being clipped, and says so;
- tables: no Markdown table left as pipe text;
- printed outputs: none runs out of its box (cut off at the column);
- figures: alt text in words; SVG, or PNG with at least twice the pixels it
  is shown with; the smallest text of each SVG figure at least 9 px at
  1280 px; the animation as wide as the column.

The tests below each assert one kind of defect away. Screenshots go next to the
site: each chapter's first screen to ``_build/screenshots/`` (PNG), and with
``make screenshots`` whole pages to ``_build/screenshots/<width>/`` (JPEG).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

from tests.browser.conftest import under_ci
from tests.conftest import toc_files

# After load: wait for MathJax's first typeset, then report what the reader got.
INSPECT_PAGE = """async () => {
  if (document.querySelector('script[src*="mathjax"]')) {
    const t0 = Date.now();
    while (!(window.MathJax && MathJax.startup && MathJax.startup.promise)) {
      if (Date.now() - t0 > 20000) return {mathjax: "MathJax did not start"};
      await new Promise(r => setTimeout(r, 50));
    }
    await MathJax.startup.promise;
  }
  const main = (document.querySelector('main') || document.body).cloneNode(true);
  main.querySelectorAll('pre, code, script, style, textarea, mjx-container, .highlight')
      .forEach(e => e.remove());
  const text = main.textContent;
  const tex = ['$$', '\\\\(', '\\\\[', '\\\\begin{'].filter(s => text.includes(s))
      .map(s => { const i = text.indexOf(s); return text.slice(Math.max(0, i - 40), i + 40); });
  return {
    mathjax: null,
    formulas: document.querySelectorAll('mjx-container').length,
    tex,
    mathErrors: [...document.querySelectorAll(
        'mjx-merror, mjx-container mjx-mtext[style*="color: red"]')].map(e => e.textContent),
    brokenImages: [...document.images]
        .filter(i => !i.complete || i.naturalWidth === 0).map(i => i.getAttribute('src')),
    links: [...document.querySelectorAll('a[href]')].map(a => a.href),
    ids: [...document.querySelectorAll('[id], a[name]')].map(e => e.id || e.getAttribute('name')),
  };
}"""


WIDTHS = {"desktop": (1280, 900), "phone": (390, 844)}
#: Whole pages as JPEG too, for a person to look at (``make screenshots``); the tests measure the
#: pages themselves, so ``make test`` takes only each chapter's first screen.
FULL_PAGES = bool(os.environ.get("BIKELIB_FULL_SCREENSHOTS"))
MIN_TEXT_PX = 9.0

MEASURE = """async () => {
  if (document.querySelector('script[src*="mathjax"]')) {
    const t0 = Date.now();
    while (!(window.MathJax && MathJax.startup && MathJax.startup.promise)) {
      if (Date.now() - t0 > 20000) break;
      await new Promise(r => setTimeout(r, 50));
    }
    if (window.MathJax && MathJax.startup) await MathJax.startup.promise;
  }
  const article = document.querySelector('article') || document.querySelector('main') || document.body;
  const clip = (a, b) => ({left: Math.max(a.left, b.left), right: Math.min(a.right, b.right),
                            top: Math.max(a.top, b.top), bottom: Math.min(a.bottom, b.bottom)});
  const hit = (a, b) => a.left < b.right - 1 && b.left < a.right - 1 && a.top < b.bottom - 1 && b.top < a.bottom - 1;
  const equations = [...article.querySelectorAll('div.math')].map(d => {
    const box = d.querySelector('mjx-container') || d;
    const inner = d.querySelector('mjx-container > mjx-math') || box;
    const number = d.querySelector('.eqno');
    const style = getComputedStyle(box), outer = getComputedStyle(d);
    return {
      id: d.id || (d.textContent || '').trim().slice(0, 50),
      width: inner.getBoundingClientRect().width,
      room: box.clientWidth,
      scrolls: ['auto', 'scroll'].includes(style.overflowX) || ['auto', 'scroll'].includes(outer.overflowX),
      // what of the equation is visible: the part inside its (scrolling) box
      covered: !!number && hit(number.getBoundingClientRect(), clip(inner.getBoundingClientRect(), box.getBoundingClientRect())),
    };
  });
  // a box that scrolls says so: scroll_hint.js marks it and writes a line under it, and says
  // when it has (once MathJax and the page's load have settled)
  for (const t0 = Date.now(); document.documentElement.dataset.bkScrollHints !== 'ready' && Date.now() - t0 < 5000;)
    await new Promise(r => setTimeout(r, 20));
  for (const e of equations) {
    const d = [...article.querySelectorAll('div.math')].find(x => (x.id || (x.textContent || '').trim().slice(0, 50)) === e.id);
    const box = d && (d.querySelector('mjx-container') || d);
    if (box) e.hinted = box.classList.contains('bk-scrolls') && !!d.nextElementSibling?.classList.contains('bk-scroll-hint');
  }
  const tables = [...article.querySelectorAll('table')].filter(t => t.scrollWidth > t.clientWidth + 1).map(t => ({
    text: (t.textContent || '').trim().slice(0, 60),
    hinted: t.classList.contains('bk-scrolls') && !!t.nextElementSibling?.classList.contains('bk-scroll-hint'),
  }));
  const copy = article.cloneNode(true);
  copy.querySelectorAll('pre, code, script, style, .highlight').forEach(e => e.remove());
  const rawTables = (copy.textContent.match(/\\|\\s*:?-{3,}:?\\s*\\|[^\\n]{0,60}/g) || []);
  const clipped = [...article.querySelectorAll('div.cell_output pre, div.output pre')]
    .filter(p => p.scrollWidth > p.clientWidth + 1).map(p => p.textContent.slice(0, 80));
  const figures = [];
  for (const img of article.querySelectorAll('img')) {
    const src = img.getAttribute('src') || '';
    const shown = img.getBoundingClientRect().width;
    const f = {src: src.startsWith('data:') ? 'data:' + src.slice(5, 20) : src, alt: img.getAttribute('alt') || '',
               shown, natural: img.naturalWidth, animation: !!img.closest('.animation'), minText: null};
    if (src.endsWith('.svg')) {
      const svg = await (await fetch(img.src)).text();
      const view = svg.match(/viewBox="[\\d.\\-]+ [\\d.\\-]+ ([\\d.]+) /);
      const sizes = [...svg.matchAll(/font(?:-size)?:[^;"]*?([\\d.]+)px/g)].map(m => parseFloat(m[1]));
      if (view && sizes.length) f.minText = Math.min(...sizes) * shown / parseFloat(view[1]);
    }
    figures.push(f);
  }
  const buttons = [...article.querySelectorAll('.animation button')].map(b => b.textContent.trim());
  const pageWidth = document.documentElement.scrollWidth;
  return {column: article.clientWidth, equations, tables, rawTables, clipped, figures, buttons, pageWidth,
          viewport: window.innerWidth};
}"""


@dataclass
class PageReport:
    """What one page did in the browser."""

    path: str
    console_errors: list[str] = field(default_factory=list)
    failed_requests: list[str] = field(default_factory=list)
    external_requests: list[str] = field(default_factory=list)
    unrendered_tex: list[str] = field(default_factory=list)
    math_errors: list[str] = field(default_factory=list)
    broken_images: list[str] = field(default_factory=list)
    formulas: int = 0
    links: list[str] = field(default_factory=list)
    ids: set[str] = field(default_factory=set)
    layout: dict | None = None  # MEASURE's result, for the pages of _toc.yml


def visit_site(site: Path, base: str, context, screenshots: Path) -> dict[str, dict[str, PageReport]]:
    """``{width name: {path: report}}``: every page at 1280 px, the chapters again at 390 px.

    One tab per width goes from page to page (a new tab for each page cost as much again); what
    it logs is filed under the page it is on. A redirect page (``index.html``) is followed.
    """
    chapters = {f"{p}.html" for p in toc_files()}
    chapters |= {f"pt/{c}" for c in chapters if (site / "pt" / c).is_file()}  # the Portuguese edition too
    every = sorted(
        str(p.relative_to(site))
        for p in site.rglob("*.html")
        if not p.relative_to(site).parts[0].startswith("_")
    )
    reports: dict[str, dict[str, PageReport]] = {}
    now = [PageReport("")]  # the page the tab is on
    for name, (w, h) in WIDTHS.items():
        (screenshots / str(w)).mkdir(parents=True, exist_ok=True)
        reports[name] = {}
        page = context.new_page()
        page.set_viewport_size({"width": w, "height": h})
        page.on(
            "console",
            lambda m: (
                m.type == "error" and now[0].console_errors.append(f"{m.text} ({m.location.get('url', '')})")
            ),
        )
        page.on("pageerror", lambda e: now[0].console_errors.append(f"uncaught: {e}"))
        page.on(  # not ERR_ABORTED: a lazy image still loading when the tab goes on to the next page
            "requestfailed",
            lambda r: (
                r.url.startswith(base)
                and r.failure != "net::ERR_ABORTED"
                and now[0].failed_requests.append(f"{r.url}: {r.failure}")
            ),
        )
        page.on(
            "response",
            lambda r: r.status >= 400 and now[0].failed_requests.append(f"{r.url}: HTTP {r.status}"),
        )

        def offline(route):
            if route.request.url.startswith(base) or route.request.url.startswith("data:"):
                route.continue_()
            else:
                now[0].external_requests.append(route.request.url)
                route.abort()

        page.route("**/*", offline)
        try:
            for path in every if name == "desktop" else sorted(chapters):
                report = now[0] = reports[name][path] = PageReport(path)
                page.goto(base + path, wait_until="load")
                if 'http-equiv="Refresh"' in (site / path).read_text():
                    page.wait_for_url(lambda url, path=path: not url.endswith(path))
                    page.wait_for_load_state("load")
                if path in chapters:
                    report.layout = page.evaluate(MEASURE)
                result = page.evaluate(INSPECT_PAGE)
                if result["mathjax"]:
                    report.console_errors.append(result["mathjax"])
                else:
                    report.unrendered_tex = result["tex"]
                    report.math_errors = result["mathErrors"]
                    report.formulas = result["formulas"]
                    report.broken_images = result["brokenImages"]
                    report.links = result["links"]
                    report.ids = set(result["ids"])
                if path in chapters:
                    stem = path[:-5].replace("/", "__")
                    if name == "desktop":
                        page.screenshot(path=str(screenshots / f"{stem}.png"))
                    if FULL_PAGES:
                        page.screenshot(  # JPEG: a long page's PNG takes half as long again to encode
                            path=str(screenshots / str(w) / f"{stem}.jpg"),
                            full_page=True,
                            type="jpeg",
                            quality=85,
                            timeout=180_000,
                        )
        finally:
            page.close()
    return reports


@pytest.fixture(scope="session")
def screenshots(site: Path) -> Path:
    """``_build/screenshots`` (next to the site), emptied."""
    out = site.parent / "screenshots"
    out.mkdir(exist_ok=True)
    for old in out.glob("*.png"):
        old.unlink()
    return out


@pytest.fixture(scope="session")
def site_visits(
    site: Path, site_url: str, browser_context, screenshots: Path
) -> dict[str, dict[str, PageReport]]:
    return visit_site(site, site_url, browser_context, screenshots)


@pytest.fixture(scope="session")
def crawl(site_visits) -> dict[str, PageReport]:
    """Every HTML page of the site at 1280 px, and the chapters at 390 px (``"390/<path>"``)."""
    phone = {f"390/{path}": r for path, r in site_visits["phone"].items()}
    return site_visits["desktop"] | phone


@pytest.fixture(scope="session")
def layout(site_visits) -> dict[tuple[str, str], dict]:
    """``{(width name, page): measurements}`` for every page of ``_toc.yml``."""
    return {
        (name, path[:-5]): r.layout
        for name, reports in site_visits.items()
        for path, r in reports.items()
        if r.layout is not None
    }


def _problems(crawl: dict[str, PageReport], attr: str) -> dict[str, list[str]]:
    return {path: getattr(r, attr) for path, r in crawl.items() if getattr(r, attr)}


def test_every_chapter_is_in_the_crawl(crawl):
    missing = [p for p in toc_files() if f"{p}.html" not in crawl]
    assert not missing, f"pages of _toc.yml not built: {missing}"
    assert "search.html" in crawl and "genindex.html" in crawl


def test_no_console_errors(crawl):
    assert not _problems(crawl, "console_errors")


def test_no_failed_requests(crawl):
    assert not _problems(crawl, "failed_requests")


def test_nothing_is_fetched_from_the_internet(crawl):
    assert not _problems(crawl, "external_requests")


def test_all_tex_is_rendered_by_mathjax(crawl):
    assert not _problems(crawl, "unrendered_tex")
    assert not _problems(crawl, "math_errors")
    # the check is real: MathJax typeset the chapters' formulas
    typeset = {p: r.formulas for p, r in crawl.items() if r.formulas}
    assert "notebooks/01_benchmark_bicycle.html" in typeset, typeset


def test_no_broken_images(crawl):
    assert not _problems(crawl, "broken_images")


def _target(site: Path, path: str) -> Path:
    target = site / unquote(path).lstrip("/")
    return target / "index.html" if target.is_dir() else target


def test_no_broken_internal_links(crawl, site, site_url):
    broken = {}
    for page, report in crawl.items():
        bad = []
        for href in report.links:
            if not href.startswith(site_url):
                continue  # papers' DOIs and other external links are fine
            url = urlsplit(href)
            target = _target(site, url.path)
            if target.name == "book.pdf" and not target.is_file() and not under_ci():
                continue  # `make pdf` (it needs TeX) has not been run; CI runs it
            if not target.is_file():
                bad.append(f"{href}: no such file")
                continue
            rel = str(target.relative_to(site))
            if url.fragment and rel in crawl and unquote(url.fragment) not in crawl[rel].ids:
                bad.append(f"{href}: no element with id {url.fragment!r}")
        if bad:
            broken[page] = bad
    assert not broken
    # the check is real: cross-references between pages were followed
    assert sum(len(r.links) for r in crawl.values()) > 100


def test_a_screenshot_of_each_chapter(crawl, screenshots):
    shots = {p.name: p.stat().st_size for p in screenshots.glob("*.png")}
    expected = {p.replace("/", "__") + ".png" for p in toc_files()}
    assert expected <= set(shots), expected - set(shots)
    assert all(size > 10_000 for size in shots.values()), shots


def test_search_box_finds_a_chapter(browser_context, site_url, screenshots):
    """Type into the theme's search box (Ctrl+K) and get a chapter as result."""
    page = browser_context.new_page()
    try:
        page.goto(site_url + "book/intro.html", wait_until="load")
        page.keyboard.press("Control+k")
        box = page.locator("#pst-search-dialog input[name=q]")
        box.wait_for(state="visible")
        box.fill("benchmark")
        box.press("Enter")
        page.wait_for_url(re.compile(r"search\.html\?q=benchmark"))
        page.locator("#search-results ul.search li a").first.wait_for(state="visible")
        found = page.locator("#search-results ul.search li a").evaluate_all(
            "links => links.map(a => a.getAttribute('href'))"
        )
        page.screenshot(path=str(screenshots / "search.png"))
    finally:
        page.close()
    assert any("notebooks/01_benchmark_bicycle" in href for href in found), found


def _collect(layout, width, pick):
    found = {doc: pick(m) for (name, doc), m in layout.items() if name == width}
    return {doc: items for doc, items in found.items() if items}


def test_equations_fit_the_column_on_a_desktop(layout):
    wide = _collect(
        layout,
        "desktop",
        lambda m: [
            f"{e['id']}: {e['width']:.0f} px in {e['room']:.0f} px"
            for e in m["equations"]
            if e["width"] > e["room"] + 1
        ],
    )
    assert not wide, f"display equations wider than the column at 1280 px: {wide}"


def test_equation_numbers_never_cover_equations(layout):
    for width in WIDTHS:
        covered = _collect(layout, width, lambda m: [e["id"] for e in m["equations"] if e["covered"]])
        assert not covered, f"{width}: equation numbers on top of equations: {covered}"


def test_wide_equations_scroll_on_a_phone(layout):
    clipped = _collect(
        layout,
        "phone",
        lambda m: [e["id"] for e in m["equations"] if e["width"] > e["room"] + 1 and not e["scrolls"]],
    )
    assert not clipped, f"equations clipped at 390 px (neither fit nor scroll): {clipped}"


def test_what_scrolls_on_a_phone_says_so(layout):
    """A phone shows no scroll bar until touched: a wide equation or table gets a shadow at its
    edge and a line under it (book/_static/scroll_hint.js)."""
    silent = _collect(
        layout,
        "phone",
        lambda m: (
            [e["id"] for e in m["equations"] if e["width"] > e["room"] + 1 and not e["hinted"]]
            + [t["text"] for t in m["tables"] if not t["hinted"]]
        ),
    )
    assert not silent, f"wide equations or tables at 390 px that do not say they scroll: {silent}"
    assert any(
        (e["width"] > e["room"] + 1)
        for (name, _), m in layout.items()
        if name == "phone"
        for e in m["equations"]
    ) or any(m["tables"] for (name, _), m in layout.items() if name == "phone"), (
        "nothing scrolls: the test sees nothing"
    )


def test_no_table_is_left_as_pipe_text(layout):
    raw = _collect(layout, "desktop", lambda m: m["rawTables"])
    assert not raw, f"Markdown tables shown as text: {raw}"


def test_no_printed_output_is_cut_off(layout):
    for width in WIDTHS:
        clipped = _collect(layout, width, lambda m: m["clipped"])
        assert not clipped, f"{width}: outputs wider than their box: {clipped}"


def test_figures_have_alt_text_in_words(layout):
    bad = _collect(
        layout,
        "desktop",
        lambda m: [
            f"{f['src']}: alt={f['alt']!r}"
            for f in m["figures"]
            if not f["animation"]
            and (len(f["alt"].split()) < 3 or re.search(r"\.(png|svg|jpe?g)\b|_images/", f["alt"]))
        ],
    )
    assert not bad, f"figures whose alt text does not say what they show: {bad}"


def test_figures_are_sharp_on_high_density_screens(layout):
    blurry = _collect(
        layout,
        "desktop",
        lambda m: [
            f"{f['src']}: {f['natural']} px shown at {f['shown']:.0f} px"
            for f in m["figures"]
            if not f["animation"] and not f["src"].endswith(".svg") and f["natural"] < 2 * f["shown"] - 1
        ],
    )
    assert not blurry, f"raster figures under 2x: {blurry}"


def test_figure_text_is_at_least_9_px_on_a_desktop(layout):
    small = _collect(
        layout,
        "desktop",
        lambda m: [
            f"{f['src']}: {f['minText']:.1f} px"
            for f in m["figures"]
            if f["minText"] is not None and f["minText"] < MIN_TEXT_PX
        ],
    )
    assert not small, f"figure text under {MIN_TEXT_PX} px at 1280 px: {small}"


def test_every_svg_figure_has_measurable_text(layout):
    """The text-size test reads real text: figures are SVG with svg.fonttype 'none'."""
    unmeasured = _collect(
        layout,
        "desktop",
        lambda m: [f["src"] for f in m["figures"] if f["src"].endswith(".svg") and f["minText"] is None],
    )
    assert not unmeasured, f"SVG figures without text elements: {unmeasured}"


def test_the_animation_is_as_wide_as_the_column(layout):
    frames = [
        (doc, f, m["column"])
        for (name, doc), m in layout.items()
        if name == "desktop"
        for f in m["figures"]
        if f["animation"]
    ]
    assert frames, "no animation found on the site"
    narrow = [f"{doc}: {f['shown']:.0f} px of {col:.0f}" for doc, f, col in frames if f["shown"] < 0.8 * col]
    assert not narrow, f"animations narrower than the column: {narrow}"


#: What an animation button may show: characters every common text font has.
SAFE_GLYPHS = re.compile(r"^[\x20-\x7e\u2212\u25b6\u25c0]+$")


def test_animation_buttons_use_common_glyphs(layout):
    buttons = [b for (name, _), m in layout.items() if name == "desktop" for b in m["buttons"]]
    assert len(buttons) >= 9, f"the animation has {len(buttons)} buttons"
    odd = [b for b in buttons if not SAFE_GLYPHS.match(b)]
    assert not odd, f"buttons with glyphs a local font may lack: {odd}"


def test_no_page_scrolls_sideways(layout):
    """Wide content scrolls in its own box; the page itself never wider than the screen."""
    for width in WIDTHS:
        wide = _collect(
            layout,
            width,
            lambda m: m["pageWidth"] > m["viewport"] + 1 and [f"{m['pageWidth']} px in {m['viewport']} px"],
        )
        assert not wide, f"{width}: pages wider than the screen: {wide}"
