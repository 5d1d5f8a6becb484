"""Sphinx extension: every page links to the same page in the book's other editions.

The English edition is at the site's root and the Portuguese one under ``pt/``
(``scripts/translated_edition.py``); both have the same pages. The configuration value
``edition_links`` lists the other editions as ``[name, language tag, path from this
edition's root to theirs]``. Each page then gets, at the top of its article, a link named in
the other edition's language (with ``hreflang`` and ``lang``), and a
``<link rel="alternate" hreflang=...>`` in its head, so that a browser or a screen reader
knows the page's other language. Everything is relative: the links work offline.
"""

from __future__ import annotations

import html
from typing import Any

from sphinx.application import Sphinx

#: The English edition's links when nothing else is configured: the Portuguese one under pt/.
DEFAULT_LINKS = [["Português", "pt-BR", "pt/"]]


def edition_href(pagename: str, prefix: str) -> str:
    """The address of page ``pagename`` in the edition at ``prefix``, relative to the page.

    >>> edition_href("notebooks/06_eigenvalues_vs_speed", "pt/")
    '../pt/notebooks/06_eigenvalues_vs_speed.html'
    >>> edition_href("book/intro", "../")
    '../../book/intro.html'
    """
    return "../" * pagename.count("/") + prefix + pagename + ".html"


def add_edition_links(
    app: Sphinx, pagename: str, templatename: str, context: dict[str, Any], doctree: Any
) -> None:
    """Put the links to the page's other editions into its head and at the top of its body."""
    if doctree is None or "body" not in context:  # search, genindex: no article to link from
        return
    links, heads = [], []
    for name, tag, prefix in app.config.edition_links:
        href = html.escape(edition_href(pagename, prefix))
        links.append(
            f'<a class="bk-edition-link" href="{href}" hreflang="{tag}" lang="{tag}">{html.escape(name)}</a>'
        )
        heads.append(f'<link rel="alternate" hreflang="{tag}" href="{href}" />')
    if links:
        context["metatags"] = context.get("metatags", "") + "\n".join(heads)
        context["body"] = f'<p class="bk-edition">{" · ".join(links)}</p>\n' + context["body"]


def setup(app: Sphinx) -> dict[str, Any]:
    app.add_config_value("edition_links", DEFAULT_LINKS, "html")
    app.connect("html-page-context", add_edition_links)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
