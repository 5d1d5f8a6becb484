"""Sphinx extension of the book's site: served offline, with real figures.

Registered in ``_config.yml`` (``sphinx.local_extensions``). It

- stops the build early, with the command to run, when the site's own copy
  of MathJax (``make mathjax``) is missing, instead of a bare warning about
  ``html_static_path``;
- re-executes every notebook when the library or the pinned requirements
  change: notebooks execute inline as Sphinx reads them, and Sphinx by itself
  reads again only the pages whose source changed, so without this a change
  to ``bikelib`` would leave the site showing the old library's numbers;
- writes (without reading) the root page again when a static file (``html_static_path``:
  the explorer's scripts, the stylesheets) differs from its copy in the
  site: Sphinx copies the static files only when it writes some page, so a
  change to a script alone left the site serving the old one;
- removes thebe (live code, off in this book: ``launch_buttons.thebe``) from
  every page: Jupyter Book always loads sphinx-thebe, whose loader declares
  ``THEBE_JS_URL`` (an unpkg address) twice, a JavaScript error on every page,
  and which appends to every page a thebe configuration naming a Binder
  repository that has nothing to do with this book (and a ``kernelName`` script);
- removes the themes' JavaScript/CSS source maps (``*.map``, a third of the
  site's size) from the HTML output: readers never load them;
- removes the figures of earlier builds from ``_images``: an SVG figure
  carries its creation date, so each execution writes it under a new name,
  and Sphinx never deletes an output file (after ten rebuilds the site held
  ten copies of every figure).
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

from sphinx.application import Sphinx
from sphinx.config import Config
from sphinx.errors import ConfigError

#: What the notebooks' results depend on besides their own source.
#: what the notebooks' outputs depend on: the code, its data (the exercises' answers) and catalogues (the words
#: of the Portuguese edition's figures and feedback), and the pinned requirements
LIBRARY_SOURCES = (
    "bikelib/**/*.py",
    "bikelib/**/*.json",
    "bikelib/**/*.po",
    "requirements.txt",
    "pyproject.toml",
)


def check_mathjax(app: Sphinx, config: Config) -> None:
    """Fail with a clear message if ``mathjax_path`` is not a local file."""
    path = config.mathjax_path
    if "://" in path or path.startswith("//"):
        raise ConfigError(f"mathjax_path = {path!r}: the site must serve MathJax itself, not from the web")
    candidates = [Path(app.confdir, d, path) for d in config.html_static_path]
    if not any(c.is_file() for c in candidates):
        raise ConfigError(
            f"mathjax_path = {path!r} is not in html_static_path "
            f"{list(config.html_static_path)}: run `make mathjax` (make book does it) "
            "to copy the site's own MathJax (from the requirements) into place"
        )


def library_fingerprint(root: Path) -> str:
    """SHA-256 of the library's sources and the pinned requirements under ``root``."""
    digest = hashlib.sha256()
    for pattern in LIBRARY_SOURCES:
        for path in sorted(root.glob(pattern)):
            digest.update(str(path.relative_to(root)).encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()


def outdated_notebooks(
    app: Sphinx, env: Any, added: set[str], changed: set[str], removed: set[str]
) -> list[str]:
    """All notebook pages, when the library changed since the last build."""
    fingerprint = library_fingerprint(Path(app.confdir))
    previous = getattr(env, "bikelib_fingerprint", None)
    env.bikelib_fingerprint = fingerprint
    if previous is None or previous == fingerprint:
        return []
    return [doc for doc in env.found_docs if str(env.doc2path(doc)).endswith(".ipynb")]


def changed_static_files(app: Sphinx) -> list[str]:
    """The book's own static files (the relative folders of ``html_static_path``) whose copy in the
    HTML output is missing or differs. Extensions add absolute folders of theirs, with templates
    (``*_t``) that are rendered, not copied: they are not the book's."""
    if app.builder.format != "html":
        return []
    out = Path(app.outdir, "_static")
    changed = []
    for folder in app.config.html_static_path:
        if Path(folder).is_absolute():
            continue
        source = Path(app.confdir, folder)
        for path in sorted(source.rglob("*")):
            if not path.is_file() or path.name.endswith("_t"):
                continue
            copy = out / path.relative_to(source)
            if not copy.is_file() or copy.stat().st_size != path.stat().st_size:
                changed.append(str(path))
            elif path.stat().st_mtime > copy.stat().st_mtime and copy.read_bytes() != path.read_bytes():
                changed.append(str(path))
    return changed


def write_for_static_files(app: Sphinx, env: Any) -> list[str]:
    """The root page, to be written again (not read: nothing executes) when a static file changed."""
    return [app.config.root_doc] if changed_static_files(app) else []


def _is_thebe(asset: Any) -> bool:
    """True for sphinx-thebe's script, inline configuration or stylesheet."""
    name = getattr(asset, "filename", None) or str(asset)
    body = getattr(asset, "attributes", {}).get("body", "") or ""
    return "sphinx-thebe" in name or "THEBE_JS_URL" in body


def drop_thebe(app: Sphinx, pagename: str, templatename: str, context: dict[str, Any], doctree: Any) -> None:
    """Remove thebe's assets from a page's ``<head>`` (thebe is off)."""
    for key in ("script_files", "css_files"):
        if key in context:
            context[key] = [a for a in context[key] if not _is_thebe(a)]


def drop_thebe_configuration(app: Sphinx, doctree: Any, docname: str) -> None:
    """Remove the thebe configuration that sphinx-thebe appends to a page's body (thebe is off)."""
    from docutils import nodes

    for node in list(doctree.findall(nodes.raw)):
        if "x-thebe-config" in node.astext() or "kernelName = " in node.astext():
            node.parent.remove(node)


def drop_source_maps(app: Sphinx, exception: Exception | None) -> None:
    """Delete ``*.map`` files from the HTML output's ``_static``."""
    if exception is not None or app.builder.format != "html":
        return
    for path in Path(app.outdir, "_static").rglob("*.map"):
        path.unlink()


def drop_stale_images(app: Sphinx, exception: Exception | None) -> None:
    """Delete the files of the HTML output's ``_images`` that no page refers to any more."""
    images = Path(app.outdir, "_images")
    if exception is not None or app.builder.format != "html" or not images.is_dir():
        return
    pages = "\n".join(
        p.read_text(encoding="utf-8", errors="replace") for p in Path(app.outdir).rglob("*.html")
    )
    for path in images.iterdir():
        if path.is_file() and f"_images/{path.name}" not in pages:
            path.unlink()


def setup(app: Sphinx) -> dict[str, Any]:
    app.connect("config-inited", check_mathjax)
    app.connect("env-get-outdated", outdated_notebooks)
    app.connect("env-updated", write_for_static_files)
    app.connect("html-page-context", drop_thebe, priority=900)
    app.connect("doctree-resolved", drop_thebe_configuration, priority=900)  # after sphinx-thebe's (500)
    app.connect("build-finished", drop_source_maps)
    app.connect("build-finished", drop_stale_images)
    # env_version: raise it when a change here alters pages already written (Sphinx then reads
    # and writes every page again); 2: the thebe configuration left the pages
    return {"env_version": 2, "parallel_read_safe": True, "parallel_write_safe": True}
