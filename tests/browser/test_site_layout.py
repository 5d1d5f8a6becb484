"""The chapters as a reader sees them on a desktop (1280x900) and a phone (390x844).

Each page of ``_toc.yml`` is opened at both sizes in headless Chromium; a
script measures, after MathJax has typeset, what would hide content from the
reader:

- display equations: at 1280 px each fits its column and its number sits
  beside it, not on it; at 390 px an equation wider than the column scrolls
  sideways instead of being clipped;
- tables: no Markdown table left as pipe text;
- printed outputs: none runs out of its box (cut off at the column);
- figures: alt text in words; SVG, or PNG with at least twice the pixels it
  is shown with; the smallest text of each SVG figure at least 9 px at
  1280 px; the animation as wide as the column.

Full-page screenshots (JPEG) go to ``_build/screenshots/<width>/``.
"""

from __future__ import annotations

import re

import pytest

from tests.conftest import toc_files

WIDTHS = {"desktop": (1280, 900), "phone": (390, 844)}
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
  // a box that scrolls says so: scroll_hint.js marks it and writes a line under it (once MathJax
  // and the page's load have settled)
  await new Promise(r => setTimeout(r, 400));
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


@pytest.fixture(scope="session")
def layout(site, site_url, browser_context):
    """``{(width name, page): measurements}`` for every page of ``_toc.yml``."""
    out = site.parent / "screenshots"
    results = {}
    for name, (w, h) in WIDTHS.items():
        (out / str(w)).mkdir(parents=True, exist_ok=True)
        page = browser_context.new_page()
        page.set_viewport_size({"width": w, "height": h})
        page.route(
            "**/*",
            lambda r: (
                r.continue_()
                if r.request.url.startswith(site_url) or r.request.url.startswith("data:")
                else r.abort()
            ),
        )
        try:
            for doc in toc_files():
                page.goto(f"{site_url}{doc}.html", wait_until="load")
                results[name, doc] = page.evaluate(MEASURE)
                page.screenshot(  # JPEG: a long page's PNG takes half as long again to encode
                    path=str(out / str(w) / (doc.replace("/", "__") + ".jpg")),
                    full_page=True,
                    type="jpeg",
                    quality=85,
                    timeout=180_000,
                )
        finally:
            page.close()
    return results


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
