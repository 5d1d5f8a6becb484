"""Write and build the student edition of the book: the book without its solutions.

The student edition is a copy of the book's sources in which

- every notebook cell tagged ``solution`` is removed, and so is every cell of
  a gated solution (from the cell holding ``{solution-start}`` to the cell
  holding ``{solution-end}``, inclusive) even if a tag was forgotten;
- every ``{solution}`` directive and every ``{solution-start}`` ...
  ``{solution-end}`` range is removed from markdown (``.md`` files and the
  remaining markdown cells).

The copy is built with the book's own command (``jupyter-book build -W -n
--keep-going``), so the pages, the page sources (``_sources``) and the
downloadable notebooks all come from the stripped copy. After the build the
student site is searched for every distinctive line of every solution of the
full book; a line found there is a leak and fails the command.

Usage (from the repository root; ``make student`` runs the first line)::

    python scripts/student_edition.py            # write, build, verify
    python scripts/student_edition.py --no-build # only write the stripped copy
    python scripts/student_edition.py --check    # only lint the solution tags

Files are written only when their content changes, and the build keeps its
execution cache (``<out>/_build/.jupyter_cache``), so a second run with
nothing changed does not execute the notebooks again.
"""

from __future__ import annotations

import argparse
import copy
import html
import json
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]
SOLUTION_TAG = "solution"
#: Top-level entries of the repository that are not part of the book's sources.
NOT_BOOK = frozenset({
    ".git", ".venv", "_build", "bikelib", "bikelib.egg-info", "tests", "benchmarks",
    "scripts", ".ci", "__pycache__", ".ipynb_checkpoints", ".pytest_cache", "node_modules",
})
DEFAULT_COPY = ROOT / "_build" / "student-src"
DEFAULT_OUT = ROOT / "_build" / "student"

_OPEN = re.compile(r"^(?P<indent> {0,3})(?P<fence>`{3,}|~{3,}|:{3,})(?P<info>.*)$")
_DIRECTIVE = re.compile(r"^\s*\{(?P<name>[\w:.-]+)\}\s*(?P<arg>\S*)")
_EXERCISE_LABEL = re.compile(r"^:label:\s*(?P<label>\S+)\s*$", re.M)


# -- markdown ---------------------------------------------------------------------
@dataclass(frozen=True)
class Block:
    """A top-level fenced block of MyST markdown, lines ``start`` to ``end`` inclusive."""

    name: str  # the directive's name ("solution-start"), or "" for a plain code fence
    arg: str  # the directive's argument (the exercise label of a solution)
    start: int
    end: int


def fenced_blocks(text: str) -> list[Block]:
    """The top-level fenced blocks (``` ``` ```, ``~~~``, ``:::``) of a MyST text.

    An unclosed fence runs to the end of the text, as in CommonMark.

    >>> [b.name for b in fenced_blocks("a\\n```{note}\\nb\\n```\\n```python\\nx\\n```")]
    ['note', '']
    """
    lines = text.split("\n")
    blocks, i = [], 0
    while i < len(lines):
        opening = _OPEN.match(lines[i])
        if not opening:
            i += 1
            continue
        fence = opening["fence"]
        close = re.compile(rf"^ {{0,3}}{re.escape(fence[0])}{{{len(fence)},}}\s*$")
        end = next((j for j in range(i + 1, len(lines)) if close.match(lines[j])), len(lines) - 1)
        directive = _DIRECTIVE.match(opening["info"])
        name, arg = (directive["name"], directive["arg"]) if directive else ("", "")
        blocks.append(Block(name, arg, i, end))
        i = end + 1
    return blocks


def solution_ranges(text: str, inside: bool = False) -> tuple[list[tuple[int, int]], bool]:
    """Line ranges (inclusive) of the solutions in a MyST text, and whether one is still open.

    A ``{solution}`` block is one range; a ``{solution-start}`` block runs to
    the end of the next ``{solution-end}`` block, or, if there is none, to the
    end of the text and the solution is still open (in a notebook it ends in a
    later cell). ``inside=True`` means the text starts inside an open solution.

    >>> solution_ranges("x\\n```{solution-start} ex-a\\n```\\ny\\n```{solution-end}\\n```\\nz")
    ([(1, 5)], False)
    >>> solution_ranges("end\\n```{solution-end}\\n```\\nnext", inside=True)
    ([(0, 2)], False)
    """
    ranges, start = [], 0 if inside else None
    for block in fenced_blocks(text):
        if block.name == "solution" and start is None:
            ranges.append((block.start, block.end))
        elif block.name == "solution-start" and start is None:
            start = block.start
        elif block.name == "solution-end" and start is not None:
            ranges.append((start, block.end))
            start = None
    if start is not None:
        ranges.append((start, text.count("\n")))
    return ranges, start is not None


def strip_markdown(text: str, inside: bool = False) -> tuple[str, list[str]]:
    """Remove the solutions from a MyST text; return the new text and what was removed.

    >>> new, removed = strip_markdown("Q\\n```{solution} ex-a\\nthe answer\\n```\\nEnd")
    >>> new, removed
    ('Q\\nEnd', ['```{solution} ex-a\\nthe answer\\n```'])
    """
    new, removed, _ = _strip_markdown(text, inside)
    return new, removed


def _strip_markdown(text: str, inside: bool) -> tuple[str, list[str], bool]:
    """:func:`strip_markdown`, and whether a solution is still open at the end of ``text``."""
    lines = text.split("\n")
    ranges, still_open = solution_ranges(text, inside)
    removed = ["\n".join(lines[a:b + 1]) for a, b in ranges]
    drop = {i for a, b in ranges for i in range(a, b + 1)}
    return "\n".join(line for i, line in enumerate(lines) if i not in drop), removed, still_open


def exercise_labels(text: str) -> list[str]:
    """Labels of the ``{exercise}`` directives of a MyST text.

    >>> exercise_labels("```{exercise}\\n:label: ex-a\\n\\nDo it.\\n```")
    ['ex-a']
    """
    lines = text.split("\n")
    found = []
    for block in fenced_blocks(text):
        if block.name in ("exercise", "exercise-start"):
            body = "\n".join(lines[block.start + 1:block.end])
            found += [m["label"] for m in _EXERCISE_LABEL.finditer(body)]
    return found


# -- notebooks ----------------------------------------------------------------------
def _tags(cell: dict) -> list[str]:
    return list(cell.get("metadata", {}).get("tags", []))


def _directive_names(cell: dict) -> list[str]:
    if cell["cell_type"] != "markdown":
        return []
    return [b.name for b in fenced_blocks(cell["source"])]


@dataclass(frozen=True)
class CellVerdict:
    """What the student edition does with one cell of a notebook."""

    index: int
    tagged: bool  # carries the tag ``solution``
    inside: bool  # starts inside an open gated solution
    kept: str | None  # the source that stays (None: the cell is dropped)
    removed: tuple[str, ...]  # the solution sources cut from it


def cell_verdicts(nb: nbformat.NotebookNode) -> Iterator[CellVerdict]:
    """Walk a notebook and decide, cell by cell, what belongs to a solution.

    A cell tagged ``solution`` is dropped whole. A code cell between a
    ``{solution-start}`` and its ``{solution-end}`` is dropped even if a tag
    was forgotten, and from a markdown cell the solution directives and
    everything of an open gated solution are cut.
    """
    inside = False
    for i, cell in enumerate(nb.cells):
        tagged = SOLUTION_TAG in _tags(cell)
        source = cell["source"]
        if cell["cell_type"] == "markdown":
            kept, removed, after = _strip_markdown(source, inside)
        else:
            kept, removed, after = (None, [source], inside) if inside else (source, [], inside)
        if tagged:
            kept, removed = None, [source]
        elif kept is not None and not kept.strip() and removed:
            kept = None  # nothing but a solution was in it
        yield CellVerdict(i, tagged, inside, kept, tuple(removed))
        inside = after


def solution_cells(nb: nbformat.NotebookNode) -> list[int]:
    """Indices of the cells that the student edition drops or cuts."""
    return [v.index for v in cell_verdicts(nb) if v.removed]


def strip_notebook(nb: nbformat.NotebookNode) -> tuple[nbformat.NotebookNode, list[str]]:
    """A copy of ``nb`` without its solutions, and the sources that were removed.

    See :func:`cell_verdicts`. Outputs of the remaining cells are kept as they
    are (the book's notebooks are committed without outputs).
    """
    out = copy.deepcopy(nb)
    cells, removed = [], []
    for verdict, cell in zip(cell_verdicts(nb), out.cells):
        removed += verdict.removed
        if verdict.kept is not None:
            cell["source"] = verdict.kept
            cells.append(cell)
    out.cells = cells
    return out, removed


def lint_notebook(nb: nbformat.NotebookNode, name: str = "notebook") -> list[str]:
    """Problems with the solution convention of CONTRIBUTING.md, as messages.

    Every cell of a solution must carry the tag ``solution`` (so the edition
    drops whole cells, never parts of them); a ``{solution-start}`` needs a
    ``{solution-end}`` after it, and solutions do not nest; a cell tagged
    ``solution`` must lie inside a solution.
    """
    problems = []
    open_at = None
    for verdict in cell_verdicts(nb):
        i = verdict.index
        names = _directive_names(nb.cells[i])
        for directive in names:
            if directive == "solution-start":
                if open_at is not None:
                    problems.append(f"{name}: cell {i} opens a solution inside the one opened in cell {open_at}")
                open_at = i
            elif directive == "solution-end":
                if open_at is None:
                    problems.append(f"{name}: cell {i} closes a solution that was never opened")
                open_at = None
        if verdict.removed and not verdict.tagged:
            problems.append(f"{name}: cell {i} is part of a solution but is not tagged {SOLUTION_TAG!r}")
        in_any = verdict.inside or any(n.startswith("solution") for n in names)
        if verdict.tagged and not in_any:
            problems.append(f"{name}: cell {i} is tagged {SOLUTION_TAG!r} but is not inside a solution")
    if open_at is not None:
        problems.append(f"{name}: the solution opened in cell {open_at} has no {{solution-end}}")
    return problems


# -- the book's sources ----------------------------------------------------------------
def book_files(src: Path = ROOT) -> Iterator[Path]:
    """Every file of the book's sources below ``src`` (relative paths), sorted."""
    for path in sorted(src.rglob("*")):
        rel = path.relative_to(src)
        if any(p in NOT_BOOK for p in rel.parts):
            continue
        if path.is_file():
            yield rel


def _toc_entries(entries: list) -> Iterator[str]:
    for entry in entries:
        if "file" in entry:
            yield entry["file"]
        for key in ("parts", "chapters", "sections"):
            yield from _toc_entries(entry.get(key, []))


def toc_files(src: Path = ROOT) -> list[str]:
    """Every ``file`` of the book's ``_toc.yml`` as written there, in order.

    The root first, then every part's, chapter's and section's file.
    """
    import yaml

    toc = yaml.safe_load((Path(src) / "_toc.yml").read_text(encoding="utf-8"))
    return [toc["root"], *_toc_entries(toc.get("parts", []) + toc.get("chapters", []))]


def toc_documents(src: Path = ROOT) -> list[Path]:
    """The documents of the book's ``_toc.yml`` (relative paths with suffix), in order.

    These are the pages that are built, so the ones searched for leaks.
    """
    docs = []
    for name in toc_files(src):
        found = [Path(name).with_suffix(sfx) for sfx in (".ipynb", ".md")
                 if (Path(src) / name).with_suffix(sfx).exists()]
        docs += found[:1]
    return docs


def student_version(path: Path) -> tuple[bytes, list[str]]:
    """The student edition's bytes of one source file, and the solution sources it drops."""
    data = path.read_bytes()
    if path.suffix == ".ipynb":
        nb = nbformat.reads(data.decode("utf-8"), as_version=4)
        stripped, removed = strip_notebook(nb)
        return nbformat.writes(stripped).encode("utf-8") + b"\n", removed
    if path.suffix == ".md":
        text, removed = strip_markdown(data.decode("utf-8"))
        return text.encode("utf-8"), removed
    if path.name == "_config.yml":
        text = re.sub(r"^(title:\s*)(.*?)\s*$", r"\1\2 (student edition)", data.decode("utf-8"),
                      count=1, flags=re.M)
        return text.encode("utf-8"), []
    return data, []


@dataclass
class Edition:
    """What :func:`write_student_sources` did."""

    written: list[str] = field(default_factory=list)  # files whose content changed
    deleted: list[str] = field(default_factory=list)  # stale files removed from the copy
    removed: dict[str, list[str]] = field(default_factory=dict)  # file -> solution sources dropped


def write_student_sources(src: Path = ROOT, dest: Path = DEFAULT_COPY) -> Edition:
    """Write the student edition's sources of the book at ``src`` into ``dest``.

    Only files whose content changes are written (their modification times
    stay otherwise, so Sphinx's incremental build and the execution cache
    keep working); files of ``dest`` that are no longer sources are deleted.
    ``dest`` must not be inside the book's sources (``_build/`` is fine).
    """
    src, dest = Path(src).resolve(), Path(dest).resolve()
    rel_dest = dest.relative_to(src) if dest.is_relative_to(src) else None
    if dest == src or (rel_dest is not None and rel_dest.parts[0] not in NOT_BOOK):
        raise ValueError(f"dest = {str(dest)!r}: must lie outside the book's sources (e.g. in _build/)")
    edition = Edition()
    wanted = set()
    for rel in book_files(src):
        data, removed = student_version(src / rel)
        if removed:
            edition.removed[str(rel)] = removed
        target = dest / rel
        wanted.add(target)
        if target.exists() and target.read_bytes() == data:
            continue
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(data)
        edition.written.append(str(rel))
    if dest.exists():
        for path in sorted(dest.rglob("*")):
            rel = path.relative_to(dest)
            if path.is_file() and rel.parts[0] != "_build" and path not in wanted:
                path.unlink()
                edition.deleted.append(str(rel))
    return edition


def lint_book(src: Path = ROOT) -> list[str]:
    """Solution-convention problems of every notebook of the book at ``src``.

    Besides :func:`lint_notebook`, every solution must name an exercise label
    that exists somewhere in the book.
    """
    problems, exercises, solved = [], set(), []
    for rel in book_files(src):
        path = Path(src) / rel
        if rel.suffix == ".ipynb":
            nb = nbformat.read(path, as_version=4)
            problems += lint_notebook(nb, str(rel))
            texts = [c["source"] for c in nb.cells if c["cell_type"] == "markdown"]
        elif rel.suffix == ".md":
            texts = [path.read_text(encoding="utf-8")]
        else:
            continue
        for text in texts:
            exercises.update(exercise_labels(text))
            solved += [(str(rel), b.arg) for b in fenced_blocks(text)
                       if b.name in ("solution", "solution-start")]
    for rel, label in solved:
        if label not in exercises:
            problems.append(f"{rel}: a solution names exercise {label!r}, which is not in the book")
    return problems


# -- leak search --------------------------------------------------------------------------
_ROLE = re.compile(r"\{[\w:.-]+\}`[^`]*`")  # {py:func}`...`, {glue:text}`...`: rendered otherwise
_LINK_TARGET = re.compile(r"\]\([^)]*\)|<[^>]+>")
_OPTION = re.compile(r"^\s*:[\w-]+:")


def normalise(text: str) -> str:
    """Lower-case words and numbers of ``text`` separated by single spaces.

    Markup, punctuation, HTML escapes and line breaks all become one space,
    so a line of a source can be found in its rendering.

    >>> normalise("x = np.sqrt(2)  # see *below*")
    'x np sqrt 2 see below'
    """
    return " ".join(re.findall(r"[a-z0-9]+", text.lower()))


def fragments(source: str) -> Iterator[str]:
    """Normalised pieces of a source that are rendered verbatim (directive lines skipped)."""
    for line in source.split("\n"):
        if _OPEN.match(line) or _OPTION.match(line):
            continue
        for piece in _LINK_TARGET.split(_ROLE.sub("<x>", line)):
            words = normalise(piece)
            if words:
                yield words


def distinctive_fragments(solutions: Iterable[str], elsewhere: str,
                          min_chars: int = 16, min_words: int = 3) -> set[str]:
    """Fragments of the solutions long enough and found nowhere else in the book.

    ``elsewhere`` is the normalised text of everything that is *not* a
    solution (exercise statements, chapters); a fragment found there (an
    ``import`` line, a call used in the chapter too) proves nothing.
    """
    found = set()
    for source in solutions:
        for words in fragments(source):
            if len(words) >= min_chars and words.count(" ") + 1 >= min_words and words not in elsewhere:
                found.add(words)
    return found


def _strings(obj: object) -> Iterator[str]:
    if isinstance(obj, str):
        yield obj
    elif isinstance(obj, dict):
        for value in obj.values():
            yield from _strings(value)
    elif isinstance(obj, list):
        for value in obj:
            yield from _strings(value)


def site_text(path: Path) -> str:
    """The normalised text of one file of a built site (HTML, notebook, source, index)."""
    return _normalised_site_text(path.suffix, path.read_text(encoding="utf-8", errors="replace"))


def _normalised_site_text(suffix: str, raw: str) -> str:
    if suffix == ".ipynb":
        try:
            raw = "\n".join(_strings(json.loads(raw)))
        except json.JSONDecodeError:
            pass
    elif suffix == ".html":
        raw = html.unescape(re.sub(r"<[^>]+>", " ", raw))
    return normalise(raw)


TEXT_SUFFIXES = frozenset({".html", ".txt", ".md", ".ipynb", ".js", ".json", ".py"})


def _published(rel: Path) -> bool:
    """False for theme assets (``_static``) and the build's private state (``.doctrees``, ...)."""
    return not any(part == "_static" or part.startswith(".") for part in rel.parts)


def _site_files(site: Path) -> dict[str, str]:
    """The raw text of the published text files and of every HTML file below ``site``, by path."""
    return {str(p.relative_to(site)): p.read_text(encoding="utf-8", errors="replace")
            for p in sorted(Path(site).rglob("*"))
            if p.is_file() and p.suffix in TEXT_SUFFIXES
            and (_published(p.relative_to(site)) or p.suffix == ".html")}


def find_leaks(site: Path, fragments_: Iterable[str]) -> dict[str, list[str]]:
    """Which fragments occur in which text file below ``site``: ``{fragment: [files]}``.

    Searched are the published files: theme assets (``_static``) and the
    build's private state (``.doctrees``, ``.jupyter_cache``) are not.
    """
    return _find_leaks(_site_files(site), fragments_)


def _find_leaks(files: dict[str, str], fragments_: Iterable[str]) -> dict[str, list[str]]:
    """:func:`find_leaks` in the files read by :func:`_site_files`."""
    texts = {name: _normalised_site_text(Path(name).suffix, raw) for name, raw in files.items()
             if _published(Path(name))}
    leaks = {}
    for frag in sorted(fragments_):
        where = [name for name, text in texts.items() if frag in text]
        if where:
            leaks[frag] = where
    return leaks


def solutions_and_rest(src: Path = ROOT) -> tuple[list[str], str]:
    """Sources of every solution of the book's pages, and the normalised text of all the rest."""
    solutions, rest = [], []
    for rel in toc_documents(src):
        path = Path(src) / rel
        data, removed = student_version(path)
        solutions += removed
        rest.append(data.decode("utf-8"))
    return solutions, normalise("\n".join(rest))


# -- build ----------------------------------------------------------------------------------
def html_dir(out: Path) -> Path:
    """Where ``jupyter-book build --path-output out`` writes the HTML site."""
    return Path(out) / "_build" / "html"


def build(copy_dir: Path = DEFAULT_COPY, out: Path = DEFAULT_OUT) -> int:
    """Build the student sources with the book's command; return its exit status."""
    jb = Path(sys.executable).with_name("jupyter-book")
    command = [str(jb) if jb.exists() else "jupyter-book", "build", str(copy_dir),
               "-W", "-n", "--keep-going", "--path-output", str(out)]
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    return subprocess.run(command, env=env).returncode


def verify(src: Path = ROOT, out: Path = DEFAULT_OUT) -> dict[str, list[str]]:
    """Search the built student site for every distinctive fragment of every solution."""
    solutions, rest = solutions_and_rest(src)
    files = _site_files(Path(out) / "_build")
    leaks = _find_leaks(files, distinctive_fragments(solutions, rest))
    for name, raw in files.items():
        if name.endswith(".html") and 'class="solution' in raw:
            leaks.setdefault("<a rendered solution admonition>", []).append(name)
    return leaks


def main(argv: list[str] | None = None) -> int:
    """The command line; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--src", type=Path, default=ROOT, help="the book's sources (default: the repository)")
    parser.add_argument("--copy", type=Path, default=DEFAULT_COPY, help="where to write the student sources")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="build output (HTML in OUT/_build/html)")
    parser.add_argument("--no-build", action="store_true", help="only write the stripped copy")
    parser.add_argument("--check", action="store_true", help="only lint the solution tags and labels")
    args = parser.parse_args(argv)
    problems = lint_book(args.src)
    for problem in problems:
        print(f"solution convention: {problem}", file=sys.stderr)
    if args.check or problems:
        return 1 if problems else 0
    edition = write_student_sources(args.src, args.copy)
    n_removed = sum(map(len, edition.removed.values()))
    print(f"student sources in {args.copy}: {n_removed} solution piece(s) removed from "
          f"{len(edition.removed)} file(s); {len(edition.written)} file(s) written, "
          f"{len(edition.deleted)} stale file(s) deleted")
    if args.no_build:
        return 0
    status = build(args.copy, args.out)
    if status:
        print(f"student edition: the build of {args.copy} failed (exit status {status})", file=sys.stderr)
        return status
    leaks = verify(args.src, args.out)
    for frag, where in leaks.items():
        print(f"LEAK: {frag!r} in {', '.join(where)}", file=sys.stderr)
    if leaks:
        return 1
    print(f"student edition: {html_dir(args.out) / 'index.html'} (no solution found in it)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
