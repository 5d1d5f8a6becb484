"""The book's translations: gettext catalogues of its prose, one per page, kept in step with the English.

The English sources are the one source. Their prose is cut into *segments*, and each
segment is one message of the page's catalogue, ``locales/<language>/LC_MESSAGES/<page>.po``:

- a paragraph, a heading, a list, a table, or a directive's title or ``:alt:``;
- a figure's caption or alt text in a code cell's metadata (``msgctxt`` "caption" or "alt").

The segmenter works line by line in the Markdown of MyST. It cuts at blank lines. It leaves
as they are the labels, the fences of directives and their options, code, display math and
front matter. Code cells are never translated: both editions run the same code.

A translation is *complete* when every segment of the English has a translation, none of
them fuzzy. It is *faithful in form* when it keeps what must not change: every ``{eval}``,
inline code, inline math, link address and cross-reference target, and every number typed
in the English. ``tests/test_translation.py`` holds the catalogues to both rules.

    python scripts/translation.py update pt_BR   # catalogues in step with the English
    python scripts/translation.py check pt_BR    # what is missing, fuzzy or unfaithful
    python scripts/translation.py apply pt_BR OUT  # the translated sources into OUT
"""

from __future__ import annotations

import argparse
import dataclasses
import re
import sys
from collections import Counter
from collections.abc import Iterator
from pathlib import Path

import nbformat
import polib
import yaml

ROOT = Path(__file__).resolve().parents[1]
LOCALES = ROOT / "locales"
#: The pages whose prose is translated, as paths from the root (the API reference's own
#: pages are translated too; the docstrings they show stay in English, as the code does),
#: and ``_toc.yml``: the parts' captions and the book's title (of ``_config.yml``).
PAGE_GLOBS = ("notebooks/*.ipynb", "book/*.md", "book/api/*.md", "_toc.yml")
#: The contexts of the book's structure: its title, a part's caption.
TITLE, PART = "title", "part"
#: Directives whose argument is a title, translated as a segment of its own.
TITLED = frozenset(
    "admonition exercise hint note tip important warning seealso dropdown topic sidebar attention caution".split()
)
#: Directive options whose value is prose.
PROSE_OPTIONS = frozenset({"alt"})
#: The contexts of the figure texts in a code cell's metadata.
CAPTION, ALT = "caption", "alt"

_FENCE = re.compile(r"^(\s*)(`{3,}|:{3,})\s*(\{([\w:-]+)\})?\s*(.*)$")
_OPTION = re.compile(r"^\s*:([\w-]+):(.*)$")
_LABEL = re.compile(r"^\s*\([\w:.-]+\)=\s*$")
_HEADING = re.compile(r"^\s{0,3}#{1,6}\s")


@dataclasses.dataclass(frozen=True)
class Segment:
    """One translatable piece of a Markdown text: lines ``start`` to ``stop`` (or a part of one line)."""

    start: int
    stop: int
    text: str
    prefix: str = ""  # for a part of a line (a title, an option's value): what comes before it


def segments(markdown: str) -> list[Segment]:
    """The translatable segments of a MyST Markdown text, in order.

    Examples
    --------
    >>> text = "(lbl)=\\n# A title\\n\\nSome $x$ prose\\non two lines.\\n\\n```python\\nx = 1\\n```\\n"
    >>> [s.text for s in segments(text)]
    ['# A title', 'Some $x$ prose\\non two lines.']
    >>> [s.text for s in segments("```{admonition} Why it balances\\n:class: tip\\n\\nText.\\n```")]
    ['Why it balances', 'Text.']
    """
    lines = markdown.split("\n")
    out: list[Segment] = []
    block: list[int] = []
    fences: list[tuple[str, str | None]] = []  # the open fences: (marker, directive name or None for code)

    def flush() -> None:
        if block:
            text = "\n".join(lines[i] for i in block)
            if re.search(r"[A-Za-z]", _without_markup(text)):
                out.append(Segment(block[0], block[-1] + 1, text))
            block.clear()

    i = 0
    if lines and lines[0].strip() == "---":  # front matter
        end = next((k for k in range(1, len(lines)) if lines[k].strip() == "---"), None)
        if end is not None:
            i = end + 1
    while i < len(lines):
        line = lines[i]
        in_code = bool(fences) and fences[-1][1] is None
        fence = _FENCE.match(line)
        if in_code:
            if (
                fence
                and fence.group(2) == fences[-1][0]
                and not fence.group(3)
                and not fence.group(5).strip()
            ):
                fences.pop()
            i += 1
            continue
        if fence and fences and fence.group(2) == fences[-1][0] and not fence.group(3) and not fence.group(5):
            flush()
            fences.pop()  # a directive closes
            i += 1
            continue
        if fence and (fence.group(3) or fence.group(2).startswith("`")):
            flush()
            name = fence.group(4)
            code = name is None or name in ("code-cell", "code-block", "code", "eval-rst", "math", "mermaid")
            fences.append((fence.group(2), None if code else name))
            title = fence.group(5).strip()
            if name in TITLED and title:
                start = line.index(title, len(fence.group(1)) + len(fence.group(2)))
                out.append(Segment(i, i + 1, title, prefix=line[:start]))
            i += 1
            while not code and i < len(lines) and _OPTION.match(lines[i]):  # the directive's options
                key, value = _OPTION.match(lines[i]).groups()
                if key in PROSE_OPTIONS and value.strip():
                    start = lines[i].index(value.strip(), lines[i].index(f":{key}:") + len(key) + 2)
                    out.append(Segment(i, i + 1, value.strip(), prefix=lines[i][:start]))
                i += 1
            continue
        if not line.strip() or _LABEL.match(line) or line.strip().startswith("<!--"):
            flush()
        elif line.strip() == "$$" or (line.strip().startswith("$$") and not line.strip().endswith("$$")):
            flush()
            i += 1
            while i < len(lines) and "$$" not in lines[i]:
                i += 1
        elif line.strip().startswith("$$") and line.strip().endswith("$$") and len(line.strip()) > 2:
            flush()
        elif _HEADING.match(line):
            flush()
            block.append(i)
            flush()
        else:
            block.append(i)
        i += 1
    flush()
    return out


def translate_markdown(markdown: str, translate) -> str:
    """``markdown`` with each segment replaced by ``translate(text)`` (the same text if it has none)."""
    lines = markdown.split("\n")
    for seg in reversed(segments(markdown)):
        new = translate(seg.text)
        if seg.prefix:
            lines[seg.start] = seg.prefix + new
        else:
            lines[seg.start : seg.stop] = new.split("\n")
    return "\n".join(lines)


_PROTECTED = re.compile(
    r"\{eval\}`[^`]*`"  # computed values
    r"|\{[\w:-]+\}`[^`]*`"  # roles (their targets are compared below)
    r"|``[^`]+``|`[^`]+`"  # inline code (it may run over a line break)
    r"|\$\$.*?\$\$|\$[^$]+\$"  # math (inline math may run over a line break)
    r"|\]\([^)\s]+\)"  # link addresses
    r"|\{\w+\}"  # the placeholders of the library's messages ({v} m/s)
    r"|</?\w+>"  # HTML tags in the library's messages (I<sub>Ryy</sub>)
)
#: Markdown emphasis in a role's text ({term}`*weave* <weave>`): MyST shows it as asterisks.
_EMPHASIS_IN_ROLE = re.compile(r"\{(?!eval\})[\w:-]+\}`[^`]*\*[^`]*`")
_NUMBER = re.compile(r"(?<![\w.])\d+(?:\.\d+)?(?![\w])")


def _without_markup(text: str) -> str:
    """``text`` without its protected pieces (code, math, roles, links)."""
    return _PROTECTED.sub(" ", text)


def _role_key(token: str) -> str:
    """What must not change in a protected piece: a role's name and target, or the piece itself."""
    role = re.match(r"\{([\w:-]+)\}`(.*)`$", token, re.S)
    if not role or role.group(1) == "eval":
        return token
    name, body = role.groups()
    target = re.search(r"<([^<>]+)>\s*$", body)
    if name in ("term", "ref", "numref", "doc", "download", "eq") or name.startswith("py:"):
        return f"{{{name}}}" + (target.group(1) if target else body).strip()
    return f"{{{name}}}{body}"  # cite and the others: the whole body


def form(text: str) -> Counter:
    """What a translation must keep of ``text``: its protected pieces (by role target) and its numbers.

    Examples
    --------
    >>> form("At {eval}`f'{v:.2f}'` m/s, {term}`weave` and $v$ in 2 cases")
    Counter({"{eval}`f'{v:.2f}'`": 1, '{term}weave': 1, '$v$': 1, '2': 1})
    >>> form("A {term}`tecelagem <weave>` e $v$ em 2 casos") == form("{term}`weave`, $v$, 2")
    True
    """
    keys: Counter = Counter(_role_key(m.group(0)) for m in _PROTECTED.finditer(text))
    keys.update(_NUMBER.findall(_without_markup(text)))
    return keys


@dataclasses.dataclass(frozen=True)
class Message:
    """One message of a page's catalogue: the English, its context, and where it is."""

    msgid: str
    msgctxt: str | None
    where: str


def page_messages(path: Path) -> list[Message]:
    """The messages of one page (a notebook or a Markdown file), in order, without repeats."""
    rel = path.relative_to(ROOT).as_posix()
    found: list[Message] = []
    if path.is_dir():
        found = library_messages(path)
    elif path.suffix == ".ipynb":
        nb = nbformat.read(path, as_version=4)
        for k, cell in enumerate(nb.cells):
            if cell.cell_type == "markdown":
                found += [Message(s.text, None, f"{rel}:cell {k}") for s in segments(cell.source)]
            elif cell.cell_type == "code":
                meta = cell.metadata.get("mystnb", {})
                caption = meta.get("figure", {}).get("caption")
                alt = meta.get("image", {}).get("alt")
                found += [Message(caption, CAPTION, f"{rel}:cell {k}")] if caption else []
                found += [Message(alt, ALT, f"{rel}:cell {k}")] if alt else []
    elif path.name == "_toc.yml":
        title = yaml.safe_load((path.parent / "_config.yml").read_text(encoding="utf-8"))["title"]
        found = [Message(title, TITLE, "_config.yml")]
        found += [
            Message(part["caption"], PART, rel) for part in _toc(path).get("parts", []) if "caption" in part
        ]
    else:
        found = [Message(s.text, None, rel) for s in segments(path.read_text(encoding="utf-8"))]
    seen: set[tuple[str, str | None]] = set()
    unique = []
    for m in found:
        if (m.msgid, m.msgctxt) not in seen:
            seen.add((m.msgid, m.msgctxt))
            unique.append(m)
    return unique


def _toc(path: Path) -> dict:
    """The table of contents (``_toc.yml``) as a dict."""
    return yaml.safe_load(path.read_text(encoding="utf-8"))


def pages() -> list[Path]:
    """The translated pages of the book, in a fixed order, and last the library (its figures' words)."""
    return sorted(p for pattern in PAGE_GLOBS for p in ROOT.glob(pattern)) + [ROOT / "bikelib"]


def catalogue_path(language: str, page: Path) -> Path:
    """Where the catalogue of ``page`` lives: ``locales/<language>/LC_MESSAGES/<dir>/<name>.po``; the
    library's is in the package, ``bikelib/locales/<language>/LC_MESSAGES/bikelib.po`` (:mod:`bikelib.i18n`)."""
    if page.name == "bikelib" and page.is_dir():
        return page / "locales" / language / "LC_MESSAGES" / "bikelib.po"
    rel = page.relative_to(ROOT).with_suffix(".po")
    return LOCALES / language / "LC_MESSAGES" / rel


#: The site's scripts whose words are the library's (``t("...")`` in them; ``site_constants()["words"]``).
SITE_SCRIPTS = ("book/_static/explorer.js",)
_JS_MESSAGE = re.compile(r'\bt\(\s*"((?:[^"\\]|\\.)*)"')


def library_messages(package: Path) -> list[Message]:
    """The library's words: the literal first argument of every call of ``_`` or ``N_`` in its code,
    and of ``t`` in the site's scripts that show them (:data:`SITE_SCRIPTS`)."""
    import ast

    found = []
    for rel in SITE_SCRIPTS:
        script = package.parent / rel
        if script.is_file():
            text = script.read_text(encoding="utf-8")
            for match in _JS_MESSAGE.finditer(text):
                line = text.count("\n", 0, match.start()) + 1
                found.append(Message(match.group(1).replace('\\"', '"'), None, f"{rel}:{line}"))
    for path in sorted(package.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Name)
                and node.func.id in ("_", "N_")
                and node.args
                and isinstance(node.args[0], ast.Constant)
                and isinstance(node.args[0].value, str)
            ):
                found.append(
                    Message(node.args[0].value, None, f"{path.relative_to(ROOT).as_posix()}:{node.lineno}")
                )
    return found


def update(language: str) -> dict[str, int]:
    """Bring every catalogue in step with the English, as ``msgmerge`` does.

    A new segment gets an empty translation. A segment whose English changed gets its old
    translation back, marked fuzzy, with the old English as ``previous_msgid``: a translator
    sees what changed, and the catalogue counts as incomplete until they clear the flag.
    Segments that left the English are kept as obsolete entries.

    Returns
    -------
    dict
        The number of ``new``, ``fuzzy`` (changed) and ``obsolete`` messages.
    """
    import difflib

    counts = Counter()
    for page in pages():
        path = catalogue_path(language, page)
        old = polib.pofile(str(path)) if path.exists() else polib.POFile()
        known = {(e.msgid, e.msgctxt): e for e in old if not e.obsolete}
        new = polib.POFile(wrapwidth=0)
        new.metadata = {
            "Project-Id-Version": "bicycle-book",
            "Language": language,
            "MIME-Version": "1.0",
            "Content-Type": "text/plain; charset=UTF-8",
            "Content-Transfer-Encoding": "8bit",
        }
        messages = page_messages(page)
        wanted = {(m.msgid, m.msgctxt) for m in messages}
        spare = [e for key, e in known.items() if key not in wanted and e.msgstr]
        for m in messages:
            entry = polib.POEntry(msgid=m.msgid, msgctxt=m.msgctxt, msgstr="", occurrences=[(m.where, "")])
            if (m.msgid, m.msgctxt) in known:
                before = known[(m.msgid, m.msgctxt)]
                entry.msgstr, entry.flags = before.msgstr, list(before.flags)
                entry.previous_msgid = before.previous_msgid
            else:
                close = difflib.get_close_matches(
                    m.msgid, [e.msgid for e in spare if e.msgctxt == m.msgctxt], 1, 0.6
                )
                if close:
                    before = next(e for e in spare if e.msgid == close[0])
                    entry.msgstr, entry.flags, entry.previous_msgid = before.msgstr, ["fuzzy"], before.msgid
                    counts["fuzzy"] += 1
                else:
                    counts["new"] += 1
            new.append(entry)
        for key, e in known.items():
            if key not in wanted and e.msgstr:
                e.obsolete = True
                new.append(e)
                counts["obsolete"] += 1
        path.parent.mkdir(parents=True, exist_ok=True)
        new.save(str(path))
    return dict(counts)


def problems(language: str, only: str = "") -> list[str]:
    """Every message of the English whose translation is missing, fuzzy or unfaithful in form.

    ``only``: a substring of the pages' paths to look at (all pages if empty).
    """
    found = []
    for page in (p for p in pages() if only in p.relative_to(ROOT).as_posix()):
        path = catalogue_path(language, page)
        rel = page.relative_to(ROOT).as_posix()
        if not path.exists():
            found.append(
                f"{rel}: no catalogue {path.relative_to(ROOT)} (run: python scripts/translation.py update {language})"
            )
            continue
        entries = {(e.msgid, e.msgctxt): e for e in polib.pofile(str(path)) if not e.obsolete}
        for m in page_messages(page):
            e = entries.get((m.msgid, m.msgctxt))
            head = f"{m.where}: {m.msgid[:60]!r}"
            if e is None:
                found.append(f"{head}: not in the catalogue (run update)")
            elif not e.msgstr.strip():
                found.append(f"{head}: not translated")
            elif "fuzzy" in e.flags:
                found.append(f"{head}: outdated (fuzzy: the English changed since it was translated)")
            elif _EMPHASIS_IN_ROLE.search(e.msgstr) and not _EMPHASIS_IN_ROLE.search(e.msgid):
                found.append(
                    f"{head}: emphasis inside a role's text is shown as asterisks (MyST does not parse it)"
                )
            elif form(e.msgstr) != form(e.msgid):
                lost, added = form(e.msgid) - form(e.msgstr), form(e.msgstr) - form(e.msgid)
                found.append(
                    f"{head}: the translation changes its form: lost {dict(lost)}, added {dict(added)}"
                )
    return found


def translator(language: str, page: Path):
    """``translate(text, context=None)`` for one page: its catalogue's translation, or the text itself."""
    path = catalogue_path(language, page)
    entries = (
        {
            (e.msgid, e.msgctxt): e.msgstr
            for e in polib.pofile(str(path))
            if e.msgstr and not e.obsolete and "fuzzy" not in e.flags
        }
        if path.exists()
        else {}
    )
    return lambda text, context=None: entries.get((text, context), text)


def write_if_changed(path: Path, data: bytes) -> bool:
    """Write ``data`` to ``path`` unless it holds them already (its time stays: Sphinx reads it
    again only if it changed); whether it was written."""
    if path.is_file() and path.read_bytes() == data:
        return False
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)
    return True


def apply(language: str, out: Path) -> list[Path]:
    """Write the translated pages into ``out`` (same relative paths); returns the pages written."""
    written = []
    for page in pages():
        if page.is_dir():  # the library translates its own words (bikelib.i18n)
            continue
        translate = translator(language, page)
        target = out / page.relative_to(ROOT)
        if page.suffix == ".ipynb":
            nb = nbformat.read(page, as_version=4)
            for cell in nb.cells:
                if cell.cell_type == "markdown":
                    cell.source = translate_markdown(cell.source, translate)
                elif cell.cell_type == "code":
                    meta = cell.metadata.get("mystnb", {})
                    if "caption" in meta.get("figure", {}):
                        meta["figure"]["caption"] = translate(meta["figure"]["caption"], CAPTION)
                    if "alt" in meta.get("image", {}):
                        meta["image"]["alt"] = translate(meta["image"]["alt"], ALT)
            text = nbformat.writes(nb) + "\n"
        elif page.name == "_toc.yml":
            toc = _toc(page)
            for part in toc.get("parts", []):
                if "caption" in part:
                    part["caption"] = translate(part["caption"], PART)
            text = yaml.safe_dump(toc, sort_keys=False, allow_unicode=True)
        else:
            text = translate_markdown(page.read_text(encoding="utf-8"), translate)
        write_if_changed(target, text.encode("utf-8"))
        written.append(target)
    return written


def _iter_counts(language: str) -> Iterator[tuple[str, int, int]]:
    """``(page, messages, translated)`` for each page."""
    for page in pages():
        path = catalogue_path(language, page)
        entries = [e for e in polib.pofile(str(path)) if not e.obsolete] if path.exists() else []
        done = sum(1 for e in entries if e.msgstr and "fuzzy" not in e.flags)
        yield page.relative_to(ROOT).as_posix(), len(page_messages(page)), done


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("command", choices=["update", "check", "apply", "status"])
    parser.add_argument("language")
    parser.add_argument("out", nargs="?", type=Path)
    parser.add_argument("--only", default="", help="check: only the pages whose path contains this")
    args = parser.parse_args(argv)
    if args.command == "update":
        print(update(args.language))
    elif args.command == "check":
        found = problems(args.language, args.only)
        print("\n".join(found) if found else f"{args.language}: every message translated, in form")
        return 1 if found else 0
    elif args.command == "apply":
        if args.out is None:
            parser.error("apply needs OUT")
        print(f"{len(apply(args.language, args.out))} pages written into {args.out}")
    else:
        for page, n, done in _iter_counts(args.language):
            print(f"{page:45} {done:4}/{n}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
