"""Build the book in another language, from the English sources and the language's catalogues.

The book's sources are copied to ``_build/<language>/src``, every page's prose and the
words its code writes replaced by their translations (``scripts/translation.py``: the code
is the English one), and built there with the book's command, Sphinx's ``language`` set, so that
the theme's own words (search, contents, next page) are in the language too. The site
goes into ``_build/html/<prefix>`` beside the English one, with its own search index,
and ``book/_ext/editions.py`` links every page to the same page in the other edition.

    python scripts/translated_edition.py pt_BR   # make book-pt
"""

from __future__ import annotations

import argparse
import re
import shutil
import sys
from pathlib import Path

import polib
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the scripts beside this one
import translation  # noqa: E402
from student_edition import book_files, jupyter_book  # noqa: E402

ROOT = translation.ROOT
#: Where each edition lives in the site, from its root: English at the root.
PREFIXES = {"en": "", "pt_BR": "pt/"}
#: How each edition names itself in the link to it, and its language tag.
NAMES = {"en": ("English", "en"), "pt_BR": ("Português", "pt-BR")}


def edition_links(language: str) -> list[list[str]]:
    """The other editions as ``[name, language tag, path from this edition's root to theirs]``.

    >>> edition_links("en")
    [['Português', 'pt-BR', 'pt/']]
    >>> edition_links("pt_BR")
    [['English', 'en', '../']]
    """
    up = "../" * PREFIXES[language].count("/")
    return [[*NAMES[other], up + prefix] for other, prefix in PREFIXES.items() if other != language]


def copy_sources(language: str, out: Path) -> Path:
    """The book's sources in ``out``, their prose translated, and the library beside them (the
    site's download builds its wheel from there).

    Only files whose content changed are written, so that Sphinx reads (and executes) again
    only the pages that changed since the edition's last build.
    """
    library = (
        p.relative_to(ROOT)
        for p in sorted((ROOT / "bikelib").rglob("*"))
        if p.suffix in (".py", ".po", ".json")
    )
    # not the catalogues (locales/): the edition is built from translated sources, and Sphinx
    # would translate them again from catalogues it finds there
    files = [*(rel for rel in book_files(ROOT) if rel.parts[0] != "locales"), *library]
    for rel in files:
        translation.write_if_changed(out / rel, (ROOT / rel).read_bytes())
    translation.apply(language, out)
    return out


def edition_config(language: str, out: Path) -> Path:
    """``out/_config.yml``: the book's, with its title translated, Sphinx's ``language`` and the
    links to the other editions."""
    conf = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))
    translate = translation.translator(language, ROOT / "_toc.yml")
    conf["title"] = translate(conf["title"], translation.TITLE)
    conf["author"] = translate(conf["author"], translation.AUTHOR)
    config = conf.setdefault("sphinx", {}).setdefault("config", {})
    config["language"] = language
    # the prose is translated already: the edition's own catalogue holds only the theme's words
    # (Sphinx's own words come with Sphinx, which reads its catalogue first)
    config["locale_dirs"] = [theme_catalogue(language, out).parents[2].name]
    options = config.setdefault("html_theme_options", {})
    options["search_bar_text"] = translate(translation.SEARCH_BAR, translation.THEME)
    config["edition_links"] = edition_links(language)
    path = out / "_config.yml"
    path.write_text(yaml.safe_dump(conf, sort_keys=False, allow_unicode=True), encoding="utf-8")
    return path


def theme_catalogue(language: str, out: Path) -> Path:
    """``out/_locales/<language>/LC_MESSAGES/sphinx.po``: the theme's words (``msgctxt "theme"`` of
    the ``_toc.yml`` catalogue), where Sphinx reads a theme's translations; Sphinx compiles it."""
    source = translation.catalogue_path(language, ROOT / "_toc.yml")
    words = polib.POFile(wrapwidth=0)
    words.metadata = {"Language": language, "Content-Type": "text/plain; charset=UTF-8"}
    for entry in polib.pofile(str(source)):
        if (
            entry.msgctxt == translation.THEME
            and entry.msgstr
            and not entry.obsolete
            and "fuzzy" not in entry.flags
        ):
            words.append(polib.POEntry(msgid=entry.msgid, msgstr=entry.msgstr))
    path = out / "_locales" / language / "LC_MESSAGES" / "sphinx.po"
    translation.write_if_changed(path, str(words).encode("utf-8"))
    return path


def build(language: str, out: Path) -> int:
    """Build the edition in ``out`` (HTML in ``out/_build/html``); the exit status of ``jupyter-book``."""
    copy_sources(language, out)
    edition_config(language, out)
    # BIKELIB_LANGUAGE: the library's words (its notebooks also set it in their first cell)
    return jupyter_book(["build", str(out), "-W", "-n", "--keep-going"], BIKELIB_LANGUAGE=language)


def build_pdf(language: str, out: Path, site: Path) -> int:
    """The edition's PDF (after its HTML build: the same doctrees, nothing executed again), copied to
    ``book.pdf`` in its part of the site; the exit status of ``jupyter-book``."""
    status = jupyter_book(
        ["build", str(out), "--builder", "pdflatex", "-W", "-n", "--keep-going"], BIKELIB_LANGUAGE=language
    )
    if status == 0 and (site / PREFIXES[language]).is_dir():
        shutil.copy2(out / "_build" / "latex" / "book.pdf", site / PREFIXES[language] / "book.pdf")
    return status


def publish(language: str, out: Path, site: Path) -> Path:
    """Copy the edition's HTML into the site, at its prefix; returns where.

    The theme's files that are the same in both editions (``_static``: scripts, styles,
    fonts, MathJax) are served once, from the English edition's ``_static``: the edition's
    pages point there (:func:`share_static`).
    """
    target = site / PREFIXES[language]
    shutil.rmtree(target, ignore_errors=True)
    shutil.copytree(out / "_build" / "html", target)
    share_static(site / "_static", target)
    return target


_STATIC_REF = re.compile(r'((?:src|href)=")((?:\.\./)*)_static/([^"?#]+)')


def share_static(shared: Path, edition: Path) -> list[str]:
    """Remove from ``edition/_static`` the files identical to those of ``shared``, and point the
    edition's pages at the shared ones; returns the files removed (relative to ``_static``)."""
    own = edition / "_static"
    removed = {
        path.relative_to(own).as_posix()
        for path in sorted(own.rglob("*"))
        if path.is_file()
        and (shared / path.relative_to(own)).is_file()
        and path.read_bytes() == (shared / path.relative_to(own)).read_bytes()
    }
    for rel in removed:
        (own / rel).unlink()
    for folder in sorted((p for p in own.rglob("*") if p.is_dir()), key=lambda p: -len(p.parts)):
        if not any(folder.iterdir()):
            folder.rmdir()
    up = "../" * (len(edition.relative_to(shared.parent).parts))

    def repoint(match: re.Match[str]) -> str:
        return (
            match.group(0)
            if match.group(3) not in removed
            else f"{match.group(1)}{match.group(2)}{up}_static/{match.group(3)}"
        )

    for page in edition.rglob("*.html"):
        text = page.read_text(encoding="utf-8")
        new = _STATIC_REF.sub(repoint, text)
        if new != text:
            page.write_text(new, encoding="utf-8")
    return sorted(removed)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("language", choices=[k for k in PREFIXES if k != "en"])
    parser.add_argument("--site", type=Path, default=ROOT / "_build" / "html", help="the English site")
    parser.add_argument("--pdf", action="store_true", help="the edition's PDF (after its HTML build)")
    args = parser.parse_args(argv)
    out = ROOT / "_build" / args.language / "src"
    if args.pdf:
        if not (out / "_build" / ".doctrees").is_dir():
            print(f"{args.language} edition: build its site first (make book)", file=sys.stderr)
            return 2
        status = build_pdf(args.language, out, args.site)
        print(
            f"{args.language} edition: the PDF "
            + ("failed" if status else f"is {args.site / PREFIXES[args.language] / 'book.pdf'}")
        )
        return status
    if problems := translation.problems(args.language):
        print(
            f"{len(problems)} message(s) not ready, shown in English:",
            *problems[:20],
            sep="\n  ",
            file=sys.stderr,
        )
    if status := build(args.language, out):
        print(f"{args.language} edition: the build failed (exit status {status})", file=sys.stderr)
        return status
    print(f"{args.language} edition: {publish(args.language, out, args.site)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
