"""Build the student edition of the book: the book without its solutions.

The book's own build writes the student edition: with the configuration value
``student_edition`` true, ``book/_ext/student_edition.py`` drops every sphinx-exercise
solution and every notebook cell tagged ``solution`` (a lint, run first, names every cell
of a solution left untagged) from each page as it is written, and the search index with
them. Given a copy of the ``.doctrees`` of ``make book``, Sphinx reads (executes) nothing
again: only pages whose sources changed since. The pages' ``_sources`` and the download's
notebooks are then replaced by the sources without solutions (nbconvert's
``TagRemovePreprocessor``, and markdown-it-py for the ``{solution}`` directives of the
Markdown). Last, the pages, ``_sources`` and notebooks are searched for every distinctive
line of every solution of the full book, and a line found fails the command.

    python scripts/student_edition.py          # build and verify (make student)
    python scripts/student_edition.py --check  # only lint the solution tags
"""

import argparse
import copy
import html
import importlib.util
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import nbformat
import yaml
from markdown_it import MarkdownIt
from mdit_py_plugins.colon_fence import colon_fence_plugin
from nbconvert.preprocessors import TagRemovePreprocessor
from sphinx_external_toc.parsing import parse_toc_yaml

ROOT = Path(__file__).resolve().parents[1]
TAG = "solution"
#: Entries of the repository that are not part of the book's sources (nor is any hidden one, such
#: as .git, .venv or a tool's cache).
NOT_BOOK = frozenset(
    "_build bikelib bikelib.egg-info tests benchmarks scripts assignments __pycache__ node_modules".split()
)
DEFAULT_OUT = ROOT / "_build" / "student"


def _extension_module(name: str):
    """``book/_ext/<name>.py``, one of the book's Sphinx extensions (a file of the book, not a
    package: loaded from its path)."""
    spec = importlib.util.spec_from_file_location(
        f"book_extension_{name}", ROOT / "book" / "_ext" / f"{name}.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


#: The copy of the HTML build's environment that book/_ext/student_edition.py keeps in the doctrees.
HTML_ENVIRONMENT = _extension_module("student_edition").HTML_ENVIRONMENT
#: The download of the site (book/_ext/site_download.py), whose notebooks lose their solutions too.
DOWNLOAD = "bicycle-book-notebooks.zip"
_MYST = MarkdownIt("commonmark").use(colon_fence_plugin)
_DIRECTIVE = re.compile(r"\{([\w:.-]+)\}\s*(\S*)")
_SKIP = re.compile(r"^\s*(`{3,}|~{3,}|:{3,}|:[\w-]+:)")  # fences and directive options
_HIDDEN = re.compile(r"\{[\w:.-]+\}`[^`]*`|\]\([^)]*\)|<[^>]+>")  # roles, link targets: rendered otherwise
_TEXT_SUFFIXES = {".html", ".txt", ".md", ".ipynb", ".js", ".json", ".py"}


def directives(text: str) -> list[tuple[str, str, int, int]]:
    """The fenced directives of a MyST text as ``(name, argument, first line, end line)``.

    Lines are markdown-it's ``map`` (from 0, end excluded); a fence in a fence is content, not a directive.

    >>> directives("a\\n````{exercise}\\n:label: ex-a\\n```python\\nx\\n```\\n````\\n:::{note} n\\n:::")
    [('exercise', '', 1, 7), ('note', 'n', 7, 9)]
    """
    return [
        (m[1], m[2], *tok.map)
        for tok in _MYST.parse(text)
        if tok.type in ("fence", "colon_fence") and (m := _DIRECTIVE.match(tok.info.strip()))
    ]


def strip_markdown(text: str) -> tuple[str, list[str]]:
    """Remove the solutions from a MyST text; return the new text and what was removed.

    A ``{solution}`` goes, and a ``{solution-start}`` with all to the end of the next ``{solution-end}``.

    >>> strip_markdown("Q\\n```{solution} ex-a\\nA\\n```\\n```{solution-start} ex-b\\n```\\nB\\n")
    ('Q', ['```{solution} ex-a\\nA\\n```', '```{solution-start} ex-b\\n```\\nB\\n'])
    """
    lines, ranges, start = text.split("\n"), [], None
    for name, _, first, end in directives(text):
        if start is None and name in ("solution", "solution-start"):
            ranges, start = (ranges + [(first, end)], None) if name == "solution" else (ranges, first)
        elif start is not None and name == "solution-end":
            ranges, start = ranges + [(start, end)], None
    ranges += [(start, len(lines))] if start is not None else []
    drop = {i for first, end in ranges for i in range(first, end)}
    kept = "\n".join(line for i, line in enumerate(lines) if i not in drop)
    return kept, ["\n".join(lines[first:end]) for first, end in ranges]


def solution_cells(nb: nbformat.NotebookNode) -> list[int]:
    """Indices of the cells that the student edition removes whole: those tagged ``solution``."""
    return [i for i, cell in enumerate(nb.cells) if TAG in cell.metadata.get("tags", [])]


def lint_notebook(nb: nbformat.NotebookNode, name: str = "notebook") -> list[str]:
    """Breaches of CONTRIBUTING.md's solution convention, each naming notebook and cell: a cell of a
    solution (a ``{solution}``, or ``{solution-start}`` to ``{solution-end}``) without the tag ``solution``,
    a tagged cell outside the solutions, an unclosed ``{solution-start}``. A markdown cell tagged
    ``remove-cell`` too (JupyterLab's gate around a solution, ``scripts/jupyterlab_cells.py``) never
    reaches the site and goes with the solution, so it may stand just outside one."""
    problems, open_at, tagged_cells = [], None, solution_cells(nb)
    for i, cell in enumerate(nb.cells):
        md = cell.cell_type == "markdown"
        names = [n for n, *_ in directives(cell.source) if md and n.startswith("solution")]
        gate = md and "remove-cell" in cell.metadata.get("tags", [])
        inside, tagged = bool(names) or open_at is not None or (gate and i in tagged_cells), i in tagged_cells
        if inside != tagged:
            where = "is part of a solution but is not tagged {!r}" if inside else "is tagged {!r} but is not"
            problems.append(f"{name}: cell {i} {where.format(TAG)}" + " inside a solution" * tagged)
        for n in names:
            open_at = i if n == "solution-start" else None if n == "solution-end" else open_at
    if open_at is not None:
        problems.append(f"{name}: the solution opened in cell {open_at} has no {{solution-end}}")
    return problems


def strip_notebook(nb: nbformat.NotebookNode) -> tuple[nbformat.NotebookNode, list[str]]:
    """A copy of ``nb`` without its solutions, and the sources that were removed: the cells tagged
    ``solution`` go (``TagRemovePreprocessor``); the other markdown cells lose their solution
    directives (:func:`strip_markdown`), and the empty ones go."""
    removed = [nb.cells[i].source for i in solution_cells(nb)]
    out, _ = TagRemovePreprocessor(remove_cell_tags={TAG}).preprocess(copy.deepcopy(nb), {})
    for cell in out.cells:
        if cell.cell_type == "markdown":
            cell.source, cut = strip_markdown(cell.source)
            removed += cut
    out.cells = [cell for cell in out.cells if cell.cell_type != "markdown" or cell.source.strip()]
    return out, removed


def book_files(src: Path = ROOT) -> list[Path]:
    """Every file of the book's sources below ``src`` (relative paths), sorted."""
    paths = (p.relative_to(src) for p in sorted(Path(src).rglob("*")) if p.is_file())
    return [p for p in paths if not NOT_BOOK.intersection(p.parts) and not any(d[0] == "." for d in p.parts)]


def toc_documents(src: Path = ROOT) -> list[Path]:
    """The documents of ``_toc.yml`` (sphinx-external-toc's parser), root first: relative paths with
    suffix, the ``.ipynb`` if both exist."""
    names, src = parse_toc_yaml(Path(src) / "_toc.yml"), Path(src)
    found = ([p for s in (".ipynb", ".md") if (src / (p := Path(f).with_suffix(s))).exists()] for f in names)
    return [docs[0] for docs in found if docs]


def student_version(path: Path) -> tuple[bytes, list[str]]:
    """The student edition of one source file (a notebook or a MyST page), and its solutions."""
    if path.suffix == ".ipynb":
        nb, removed = strip_notebook(nbformat.read(path, as_version=4))
        return nbformat.writes(nb).encode("utf-8") + b"\n", removed
    if path.suffix == ".md":
        text, removed = strip_markdown(path.read_text(encoding="utf-8"))
        return text.encode("utf-8"), removed
    return path.read_bytes(), []


def student_config(src: Path, out: Path) -> Path:
    """``out/_config.yml``: the book's configuration with ``student_edition`` on and the title
    naming the edition; its paths stay relative to the book's sources ``src`` (but the local
    extensions' folders, which become absolute)."""
    conf = yaml.safe_load((Path(src) / "_config.yml").read_text(encoding="utf-8"))
    conf["title"] = f"{conf.get('title', 'Book')} (student edition)"
    conf.setdefault("sphinx", {}).setdefault("config", {})["student_edition"] = True
    if "editions" in (conf["sphinx"].get("local_extensions") or {}):
        conf["sphinx"]["config"]["edition_links"] = []  # the student edition is English only, for now
    # Jupyter Book finds local extensions from the configuration file's folder, not the sources'
    local = conf["sphinx"].get("local_extensions") or {}
    conf["sphinx"]["local_extensions"] = {name: str((Path(src) / d).resolve()) for name, d in local.items()}
    path = Path(out) / "_config.yml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(conf, sort_keys=False, allow_unicode=True), encoding="utf-8")
    return path


def strip_site(src: Path, html_dir: Path) -> list[str]:
    """Replace the notebooks and pages of ``html_dir/_sources`` and of its download (the zip) by their
    student versions (of the sources ``src``); return what was replaced."""
    replaced, sources = [], Path(html_dir) / "_sources"
    for page in sorted(p for p in sources.rglob("*") if p.is_file()):
        rel = page.relative_to(sources)
        source = Path(src) / (rel.with_suffix("") if rel.suffix == ".txt" else rel)
        if source.suffix in (".ipynb", ".md") and source.is_file():
            page.write_bytes(student_version(source)[0])
            replaced.append(str(page.relative_to(html_dir)))
    download = Path(html_dir) / DOWNLOAD
    if download.is_file():
        with zipfile.ZipFile(download) as archive:
            entries = [(info, archive.read(info)) for info in archive.infolist()]
        with zipfile.ZipFile(download, "w", zipfile.ZIP_DEFLATED) as archive:
            for info, data in entries:
                if info.filename.endswith(".ipynb") and (Path(src) / info.filename).is_file():
                    data = student_version(Path(src) / info.filename)[0]
                    replaced.append(f"{DOWNLOAD}:{info.filename}")
                archive.writestr(info, data)
        _extension_module("site_download").write_checksum(download)  # the checksum of the new zip
    return replaced


def lint_book(src: Path = ROOT) -> list[str]:
    """:func:`lint_notebook` of every notebook of the book at ``src``."""
    notebooks = [rel for rel in book_files(src) if rel.suffix == ".ipynb"]
    return [msg for rel in notebooks for msg in lint_notebook(nbformat.read(Path(src) / rel, 4), str(rel))]


def normalise(text: str) -> str:
    """The lower-case words and numbers of ``text``, so a source line can be found in its rendering.

    >>> normalise("x = np.sqrt(2)  # see *below*")
    'x np sqrt 2 see below'
    """
    return " ".join(re.findall(r"[a-z0-9]+", text.lower()))


def fragments(source: str) -> list[str]:
    """Normalised pieces of a source that are rendered verbatim (fence and option lines skipped)."""
    lines = [line for line in source.split("\n") if not _SKIP.match(line)]
    return [words for line in lines for words in map(normalise, _HIDDEN.split(line)) if words]


def distinctive_fragments(
    solutions: list[str], elsewhere: str, min_chars: int = 16, min_words: int = 3
) -> set[str]:
    """Fragments of the solutions long enough and not in ``elsewhere``, the normalised rest of the book."""
    pieces = {words for source in solutions for words in fragments(source) if words not in elsewhere}
    return {words for words in pieces if len(words) >= min_chars and words.count(" ") + 1 >= min_words}


def site_text(path: Path) -> str:
    """The normalised text of one file of a built site (of HTML without its tags and escapes)."""
    raw = Path(path).read_text(encoding="utf-8", errors="replace")
    if path.suffix == ".html":
        raw = html.unescape(re.sub(r"<[^>]+>", " ", raw))
    elif path.suffix == ".ipynb":  # JSON: decode the escapes of its strings
        raw = raw.encode("utf-8").decode("unicode_escape", errors="replace")
    return normalise(raw)


def find_leaks(site: Path, frags: set[str]) -> dict[str, list[str]]:
    """``{fragment: [files]}``: where below ``site`` (in its text files, not ``_static``, ``.doctrees``
    nor ``jupyter_execute``: the build's own copies of the executed notebooks, which no reader gets)."""
    texts = {
        str(rel): site_text(site / rel)
        for rel in (p.relative_to(site) for p in sorted(Path(site).rglob("*")) if p.is_file())
        if rel.suffix in _TEXT_SUFFIXES
        and rel.parts[0] != "jupyter_execute"
        and not any(part == "_static" or part[0] == "." for part in rel.parts)
    }
    found = {frag: [name for name, text in texts.items() if frag in text] for frag in sorted(frags)}
    return {frag: where for frag, where in found.items() if where}


def _source_text(data: bytes, suffix: str) -> str:
    """The text of a page's source: a notebook's cells (not its JSON, whose escaped line breaks would
    join two lines' words with an ``n``), or the Markdown itself."""
    if suffix == ".ipynb":
        return "\n".join(cell.source for cell in nbformat.reads(data.decode("utf-8"), as_version=4).cells)
    return data.decode("utf-8")


def solutions_and_rest(src: Path = ROOT) -> tuple[list[str], str]:
    """Sources of every solution of the book's pages, and the normalised text of all the rest."""
    documents = toc_documents(src)
    versions = [student_version(Path(src) / rel) for rel in documents]
    rest = normalise("\n".join(_source_text(data, rel.suffix) for (data, _), rel in zip(versions, documents)))
    return [s for _, removed in versions for s in removed], rest


def verify(src: Path = ROOT, out: Path = DEFAULT_OUT) -> dict[str, list[str]]:
    """Search the built site ``out/_build`` for every distinctive fragment of every solution of ``src``."""
    site = Path(out) / "_build"
    leaks = find_leaks(site, distinctive_fragments(*solutions_and_rest(src)))
    pages = [p for p in sorted(site.rglob("*.html")) if "_static" not in p.parts]
    shown = [str(p.relative_to(site)) for p in pages if 'class="solution' in p.read_text("utf-8", "replace")]
    return leaks | ({"<a rendered solution admonition>": shown} if shown else {})


def build(
    src: Path = ROOT, out: Path = DEFAULT_OUT, *, student: bool = True, reuse: Path | None = None
) -> int:
    """Build the book at ``src`` into ``out/_build/html`` with the book's command (``jupyter-book build
    -W -n --keep-going``); its exit status.

    ``student``: as the student edition (:func:`student_config`). ``reuse``: the ``.doctrees`` of a
    build of the same sources, copied first, so that nothing is read or executed again but what
    changed since (by default the book's own, ``src/_build/.doctrees``).
    """
    src, out = Path(src), Path(out)
    reuse = src / "_build" / ".doctrees" if reuse is None else Path(reuse)
    doctrees = out / "_build" / ".doctrees"
    if student and (reuse / "environment.pickle").is_file():
        shutil.rmtree(doctrees, ignore_errors=True)
        shutil.copytree(reuse, doctrees)
        # the environment as the HTML build left it (make pdf pickles it with its own settings, which
        # an HTML build would take for a changed configuration, and read every page again)
        html_env = doctrees / HTML_ENVIRONMENT
        if html_env.is_file():
            os.replace(html_env, doctrees / "environment.pickle")
    command = ["build", str(src), "-W", "-n", "--keep-going", "--path-output", str(out)]
    if student:
        command += ["--config", str(student_config(src, out))]
    return jupyter_book(command)


def jupyter_book(arguments: list[str], **environment: str) -> int:
    """Run the ``jupyter-book`` of this Python's environment with ``arguments`` (and ``environment``
    added to the process's variables); its exit status."""
    path = f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"
    return subprocess.run(
        ["jupyter-book", *arguments], env={**os.environ, "PATH": path, **environment}
    ).returncode


def main(argv: list[str] | None = None) -> int:
    """The command line; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--src", type=Path, default=ROOT, help="the book's sources (default: the repository)")
    parser.add_argument(
        "--out", type=Path, default=DEFAULT_OUT, help="build output (HTML in OUT/_build/html)"
    )
    parser.add_argument(
        "--reuse",
        type=Path,
        default=None,
        help="the .doctrees of the book's build (default: SRC/_build/.doctrees)",
    )
    parser.add_argument("--check", action="store_true", help="only lint the solution tags")
    args = parser.parse_args(argv)
    if problems := lint_book(args.src):
        print("\n".join(f"solution convention: {problem}" for problem in problems), file=sys.stderr)
    if args.check or problems:
        return int(bool(problems))
    if status := build(args.src, args.out, reuse=args.reuse):
        print(f"student edition: the build of {args.src} failed (exit status {status})", file=sys.stderr)
        return status
    replaced = strip_site(args.src, Path(args.out) / "_build" / "html")
    print(f"student edition: {len(replaced)} source(s) of the site replaced by their student versions")
    for frag, where in (leaks := verify(args.src, args.out)).items():
        print(f"LEAK: the solution line {frag!r} is in {', '.join(where)}", file=sys.stderr)
    if not leaks:
        print(f"student edition: {Path(args.out) / '_build/html/index.html'} (no solution found in it)")
    return int(bool(leaks))


if __name__ == "__main__":
    sys.exit(main())
