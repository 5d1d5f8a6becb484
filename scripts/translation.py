"""The book's translations: gettext catalogues of its prose, one per page, kept in step with the English.

The English sources are the one source. Their prose is cut into *segments*, and each
segment is one message of the page's catalogue, ``locales/<language>/LC_MESSAGES/<page>.po``:

- a paragraph, a heading, a list, a table, or a directive's title or ``:alt:``;
- a figure's caption or alt text in a code cell's metadata (``msgctxt`` "caption" or "alt");
- the words that a code cell writes for its reader (``msgctxt`` "code", :func:`code_texts`):
  the string literals it prints, puts on a figure (titles, labels, legends) or in a table, and
  the messages of its assertions (a problem set's feedback);
- a problem set's hand-in instructions (``msgctxt`` "instructions").

The segmenter works line by line in the Markdown of MyST. It cuts at blank lines. It leaves
as they are the labels, the fences of directives and their options, code, display math and
front matter. The code of a cell is the same in both editions (its names, calls, numbers,
comments and docstrings): only the words it writes are translated, and a test compares the
two cells' syntax trees with their strings left out. A translated notebook also sets the
library's language in its first cell (:func:`with_language`), for its figures and feedback.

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
import ast
import dataclasses
import re
import sys
import warnings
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
#: The graded problem sets (``assignments/build.py --language``): each master notebook, the
#: instructions handed out beside it, and the words that Otter writes into a student notebook.
ASSIGNMENT_GLOBS = ("assignments/*/*.ipynb", "assignments/HANDOUT.md", "assignments/OTTER.md")
#: The contexts of the book's structure: its title, author and a part's caption, and the words of
#: the site's theme (pydata-sphinx-theme has no Portuguese; its words go into the edition's
#: ``sphinx.po``, scripts/translated_edition.py).
TITLE, AUTHOR, PART, THEME = "title", "author", "part", "theme"
#: The first line of a hidden check (scripts/jupyterlab_cells.py), a comment that JupyterLab shows
#: of the collapsed cell: translated as a message of ``_toc.yml``'s catalogue, and kept a comment.
CHECK = "check"


def _sibling(name: str):
    """The script ``name`` beside this one, as a module (the scripts are not a package)."""
    import importlib.util

    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, Path(__file__).with_name(f"{name}.py"))
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    return sys.modules[name]


def check_header() -> str:
    """The first line of a hidden check, from scripts/jupyterlab_cells.py (read when needed)."""
    return _sibling("jupyterlab_cells").CHECK_HEADER


#: Where the theme's words are: its message template, and the search box's text that Jupyter Book sets.
THEME_TEMPLATE = "pydata_sphinx_theme/locale/sphinx.pot"
SEARCH_BAR = "Search this book..."
#: Directives whose argument is a title, translated as a segment of its own.
TITLED = frozenset(
    "admonition exercise hint note tip important warning seealso dropdown topic sidebar attention caution".split()
)
#: Directive options whose value is prose.
PROSE_OPTIONS = frozenset({"alt"})
#: The contexts of the figure texts in a code cell's metadata.
CAPTION, ALT = "caption", "alt"
#: The context of a problem set's instructions for handing it in (Otter's ``export_cell``).
INSTRUCTIONS = "instructions"
_INSTRUCTIONS = re.compile(r'^(\s+instructions:\s*)"((?:[^"\\]|\\.)*)"\s*$', re.M)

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
    r"|%\(\w+\)s"  # the theme's placeholders (%(copyright)s)
    r'|\bhref="[^"]*"'  # the theme's link addresses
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


#: The context of the words that a code cell writes for its reader: what it prints, a figure's
#: titles, labels and legends. The code itself (names, comments, docstrings) is the same in both
#: editions; only these string literals are translated.
CODE = "code"
#: Keyword arguments whose value is words for the reader; any other keyword's value is code
#: (``loc="upper right"``, ``color="k"``) and stays as it is.
TEXT_KEYWORDS = frozenset({"label", "labels", "title", "xlabel", "ylabel", "alt"})
#: Calls whose arguments are words for the reader (a one-word literal counts only there, or as
#: one of :data:`TEXT_KEYWORDS`: elsewhere ``"weave"`` or ``"real"`` is a name in the code).
TEXT_CALLS = frozenset(
    "print set_title set_xlabel set_ylabel suptitle supxlabel supylabel text annotate figtext "
    "set_label legend markdown_table Markdown HTML".split()
)
_STRING = re.compile(r"^([rRbBuUfF]{0,2})('''|\"\"\"|'|\")(.*)\2$", re.S)
#: What is not words in a literal: format fields, math, LaTeX commands, HTML tags, units.
_NOT_WORDS = re.compile(r"\{[^{}]*\}|\$[^$]*\$|\\[A-Za-z]+|<[^<>]*>|\[[^\[\]]*\]")


@dataclasses.dataclass(frozen=True)
class CodeText:
    """One string literal of a code cell that is words for the reader: ``source[start:stop]`` is
    its ``body``, between its prefix and quotes (``f`` and ``"`` in ``f"at {v} m/s"``)."""

    start: int
    stop: int
    body: str
    prefix: str
    quote: str


def _is_words(body: str) -> bool:
    """Whether a literal's body has a word of two letters or more outside its fields and math."""
    return bool(re.search(r"[A-Za-z]{2,}", _NOT_WORDS.sub(" ", body)))


def _is_code_context(node: ast.AST, parents: dict, multiword: bool) -> bool:
    """Whether a literal is code by where it stands: a docstring, or a keyword argument that is
    not :data:`TEXT_KEYWORDS` (``loc="upper right"``); and for a one-word literal also an index,
    a comparison, an assertion's test or a dictionary key. A literal of several words is words
    even there: it is translated alike wherever it stands in the page, hidden checks included,
    so that a dictionary keyed by it still finds its keys."""
    child, parent = node, parents.get(node)
    if isinstance(parent, ast.Expr):
        return True  # a docstring, or a string as a statement
    while parent is not None and not isinstance(parent, ast.stmt):
        if isinstance(parent, ast.keyword) and parent.arg not in TEXT_KEYWORDS:
            return True
        if not multiword and (
            isinstance(parent, (ast.Compare, ast.Subscript))
            or (isinstance(parent, ast.Dict) and child in parent.keys)
        ):
            return True
        child, parent = parent, parents.get(parent)
    # an assertion's message is words (a problem set's feedback); its test is code
    return not multiword and isinstance(parent, ast.Assert) and child is not parent.msg


def _in_text_position(node: ast.AST, parents: dict) -> bool:
    """Whether a literal is (inside) an argument of one of :data:`TEXT_CALLS`, the value of one of
    :data:`TEXT_KEYWORDS`, or an item of a list or tuple of labels: of strings only, one of them of
    several words (a table's header; not a record such as ``("placement", "pole placement", K)``)."""
    child, parent = node, parents.get(node)
    if (
        isinstance(parent, (ast.List, ast.Tuple))
        and all(isinstance(e, (ast.Constant, ast.JoinedStr, ast.Starred)) for e in parent.elts)
        and any(isinstance(e, ast.Constant) and re.search(r"\s", str(e.value)) for e in parent.elts)
    ):
        return True
    while parent is not None and not isinstance(parent, ast.stmt):
        if isinstance(parent, ast.keyword) and parent.arg in TEXT_KEYWORDS:
            return True
        if isinstance(parent, ast.Call) and child in parent.args:
            name = getattr(parent.func, "attr", getattr(parent.func, "id", ""))
            if name in TEXT_CALLS:
                return True
        child, parent = parent, parents.get(parent)
    return False


def translate_evals(markdown: str, translate) -> str:
    """``markdown`` with each quoted literal of several words in its ``{eval}`` expressions replaced
    by its translation as a code text (``translate(text, CODE)``): the prose reads the code's
    dictionaries by their keys, and a key of several words is translated in the code.

    >>> translate = {("below the range", CODE): "abaixo da faixa"}.get
    >>> translate_evals("At {eval}`rel['below the range']` %.", lambda t, c: translate((t, c), t))
    "At {eval}`rel['abaixo da faixa']` %."
    """

    def literal(match: re.Match[str]) -> str:
        quote, text = match.group(1), match.group(2)
        new = translate(text, CODE) if re.search(r"\s", text) else text
        return quote + (text if quote in new or "`" in new else new) + quote

    def expression(match: re.Match[str]) -> str:
        # single quotes first: a key inside an f-string between double quotes (f"{rel['a b']}")
        inner = re.sub(r"(')([^'`]*)'", literal, match.group(1))
        return "{eval}`" + re.sub(r'(")([^"`]*)"', literal, inner) + "`"

    return re.sub(r"\{eval\}`([^`]*)`", expression, markdown)


def code_texts(source: str) -> list[CodeText]:
    """The string literals of a code cell's ``source`` that are words for its reader, in order.

    Examples
    --------
    >>> cell = 'ax.set_xlabel("speed v [m/s]")\\nax.legend(loc="upper right")\\nprint(f"at {v:.1f} m/s", d["key"])'
    >>> [t.body for t in code_texts(cell)]
    ['speed v [m/s]', 'at {v:.1f} m/s']
    >>> code_texts("%matplotlib inline")  # not Python: nothing to translate
    []
    """
    import io
    import tokenize

    try:
        tree = ast.parse(source)
        tokens = list(tokenize.generate_tokens(io.StringIO(source).readline))
    except (SyntaxError, tokenize.TokenError):
        return []
    lines = source.splitlines(keepends=True)
    starts = [0]
    for line in lines:
        starts.append(starts[-1] + len(line))

    def offset(row: int, col: int, byte_col: bool = False) -> int:
        text = lines[row - 1] if row - 1 < len(lines) else ""
        return starts[row - 1] + (len(text.encode()[:col].decode(errors="ignore")) if byte_col else col)

    parents = {child: node for node in ast.walk(tree) for child in ast.iter_child_nodes(node)}
    spans = [
        (offset(n.lineno, n.col_offset, True), offset(n.end_lineno, n.end_col_offset, True))
        for n in ast.walk(tree)
        if (isinstance(n, ast.JoinedStr) or (isinstance(n, ast.Constant) and isinstance(n.value, str)))
        and not isinstance(parents.get(n), (ast.JoinedStr, ast.FormattedValue))
        and (
            not _is_code_context(n, parents, multiword=True)
            if re.search(r"\s", ast.get_source_segment(source, n) or "")
            else not _is_code_context(n, parents, multiword=False) and _in_text_position(n, parents)
        )
    ]
    found = []
    for tok in tokens:
        if tok.type != tokenize.STRING:
            continue
        start = offset(*tok.start)
        literal = _STRING.match(tok.string)
        if not literal or "b" in literal.group(1).lower() or not any(a <= start < b for a, b in spans):
            continue
        prefix, quote, body = literal.groups()
        if _is_words(body):
            head = start + len(prefix) + len(quote)
            found.append(CodeText(head, head + len(body), body, prefix, quote))
    return found


def _translate_instructions(source: str, translate) -> str:
    """A problem set's configuration (a raw cell) with its hand-in instructions translated."""
    return _INSTRUCTIONS.sub(lambda m: f'{m.group(1)}"{translate(m.group(2), INSTRUCTIONS)}"', source)


def _hidden(cell) -> bool:
    """Whether a cell is left out of every page (``remove-cell``): a check, whose words no reader sees."""
    return "remove-cell" in cell.get("metadata", {}).get("tags", [])


def code_form(prefix: str, quote: str, body: str) -> Counter | None:
    """What a code text's translation must keep: its format fields (as code), escapes, math and
    numbers; ``None`` if ``body`` between ``prefix`` and ``quote`` is not one string literal.

    Examples
    --------
    >>> code_form("f", '"', "at {v:.1f} m/s\\n") == code_form("f", '"', "a {v:.1f} m/s\\n")
    True
    >>> code_form("f", '"', 'a "{v}"') is None  # the quote ends the literal
    True
    """
    try:
        with warnings.catch_warnings():  # an invalid escape is the English's own (a warning in it too)
            warnings.simplefilter("ignore", (SyntaxWarning, DeprecationWarning))
            tree = ast.parse(prefix + quote + body + quote, mode="eval").body
    except SyntaxError:
        return None
    if not isinstance(tree, (ast.Constant, ast.JoinedStr)) or not isinstance(getattr(tree, "value", ""), str):
        return None
    keys: Counter = Counter()
    words = body
    if isinstance(tree, ast.JoinedStr):
        keys.update(ast.unparse(v) for v in tree.values if isinstance(v, ast.FormattedValue))
        words = " ".join(v.value for v in tree.values if isinstance(v, ast.Constant))
    keys.update(re.findall(r"\\.|\$[^$]*\$", body))
    keys.update(_NUMBER.findall(re.sub(r"\$[^$]*\$", " ", words)))
    return keys


def with_language(source: str, language: str) -> str:
    """``source``, a notebook's first cell that imports bikelib, with the library's language set to
    ``language`` after its imports (:func:`bikelib.i18n.set_language`): the edition's notebooks
    speak their language in JupyterLab too, where no build sets ``$BIKELIB_LANGUAGE``.

    >>> cell = "import numpy as np\\nimport bikelib\\n\\np = bikelib.benchmark()"
    >>> print(with_language(cell, "pt_BR"))
    import numpy as np
    import bikelib
    from bikelib.i18n import set_language
    <BLANKLINE>
    set_language("pt_BR")
    <BLANKLINE>
    p = bikelib.benchmark()
    """
    body = ast.parse(source).body
    imports = 0
    while imports < len(body) and isinstance(body[imports], (ast.Import, ast.ImportFrom)):
        imports += 1
    lines = source.split("\n")
    end = body[imports - 1].end_lineno if imports else 0
    setting = ["from bikelib.i18n import set_language", "", f"set_language({language!r})".replace("'", '"')]
    rest = lines[end:]
    return "\n".join([*lines[:end], *setting, *([""] if rest and rest[0].strip() else []), *rest])


def _imports_bikelib(source: str) -> bool:
    return bool(re.search(r"^(import|from) bikelib\b", source, re.M))


def translate_code(source: str, translate) -> str:
    """``source`` with the body of each of its :func:`code_texts` replaced by ``translate(body, CODE)``."""
    for text in reversed(code_texts(source)):
        source = source[: text.start] + translate(text.body, CODE) + source[text.stop :]
    return source


@dataclasses.dataclass(frozen=True)
class Message:
    """One message of a page's catalogue: the English, its context, and where it is."""

    msgid: str
    msgctxt: str | None
    where: str
    #: a code text's prefix and quote (``("f", '"')``), which its translation must fit between
    literal: tuple[str, str] = ("", "")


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
            elif cell.cell_type == "raw":
                found += [
                    Message(m.group(2), INSTRUCTIONS, f"{rel}:cell {k}")
                    for m in _INSTRUCTIONS.finditer(cell.source)
                ]
            elif cell.cell_type == "code":
                meta = cell.metadata.get("mystnb", {})
                caption = meta.get("figure", {}).get("caption")
                alt = meta.get("image", {}).get("alt")
                found += [Message(caption, CAPTION, f"{rel}:cell {k}")] if caption else []
                found += [Message(alt, ALT, f"{rel}:cell {k}")] if alt else []
                if not _hidden(cell):
                    found += [
                        Message(t.body, CODE, f"{rel}:cell {k}", (t.prefix, t.quote))
                        for t in code_texts(cell.source)
                    ]
    elif path.name == "_toc.yml":
        config = yaml.safe_load((path.parent / "_config.yml").read_text(encoding="utf-8"))
        found = [
            Message(config["title"], TITLE, "_config.yml"),
            Message(config["author"], AUTHOR, "_config.yml"),
        ]
        found += [
            Message(part["caption"], PART, rel) for part in _toc(path).get("parts", []) if "caption" in part
        ]
        found += [Message(text, THEME, where) for text, where in theme_words()]
        found.append(Message(check_header(), CHECK, "scripts/jupyterlab_cells.py"))
    else:
        found = [Message(s.text, None, rel) for s in segments(path.read_text(encoding="utf-8"))]
    seen: set[tuple[str, str | None]] = set()
    unique = []
    for m in found:
        if (m.msgid, m.msgctxt) not in seen:
            seen.add((m.msgid, m.msgctxt))
            unique.append(m)
    return unique


def theme_words() -> list[tuple[str, str]]:
    """``(English, where)`` for each word of the site's theme that a page shows: the messages of
    :data:`THEME_TEMPLATE` (in the installed theme), and :data:`SEARCH_BAR`."""
    import importlib.util

    spec = importlib.util.find_spec(THEME_TEMPLATE.split("/")[0])
    template = Path(spec.origin).parent.parent / THEME_TEMPLATE if spec and spec.origin else None
    found = [(SEARCH_BAR, "jupyter_book/config.py")]
    if template is not None and template.is_file():
        found += [(e.msgid, THEME_TEMPLATE) for e in polib.pofile(str(template)) if e.msgid]
    return found


def _toc(path: Path) -> dict:
    """The table of contents (``_toc.yml``) as a dict."""
    return yaml.safe_load(path.read_text(encoding="utf-8"))


def pages() -> list[Path]:
    """The translated pages, in a fixed order: the book's, the problem sets' and last the library
    (its figures' words)."""
    return book_pages() + assignment_pages() + [ROOT / "bikelib"]


def book_pages() -> list[Path]:
    """The book's translated pages (:data:`PAGE_GLOBS`)."""
    return sorted(p for pattern in PAGE_GLOBS for p in ROOT.glob(pattern))


def assignment_pages() -> list[Path]:
    """The problem sets' translated pages (:data:`ASSIGNMENT_GLOBS`)."""
    return sorted(p for pattern in ASSIGNMENT_GLOBS for p in ROOT.glob(pattern))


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


#: The library's data files of words: the exercises' hints (written by ``python -m answers``).
HINTS = "bikelib/exercises/answers.json"


def library_messages(package: Path) -> list[Message]:
    """The library's words: the literal first argument of every call of ``_`` or ``N_`` in its code,
    of ``t`` in the site's scripts that show them (:data:`SITE_SCRIPTS`), and the exercises' hints
    (:data:`HINTS`, which :func:`bikelib.exercises.check` translates)."""
    import json

    found = []
    hints = package.parent / HINTS
    if hints.is_file():
        for label, entry in sorted(json.loads(hints.read_text(encoding="utf-8")).items()):
            found.append(Message(entry["hint"], None, f"{HINTS}:{label}"))
            if re.fullmatch(r"[a-z]{4,}", entry.get("unit", "")):  # a unit that is a word: "parameters"
                found.append(Message(entry["unit"], None, f"{HINTS}:{label}"))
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
            elif m.msgctxt == CHECK and not re.fullmatch(r"# [^\n]+", e.msgstr):
                found.append(f"{head}: the translation must stay a one-line comment (# ...)")
            elif m.msgctxt == CODE and code_form(*m.literal, e.msgstr) is None:
                found.append(f"{head}: the translation is not a string literal between {m.literal}")
            elif m.msgctxt == CODE and code_form(*m.literal, e.msgstr) != code_form(*m.literal, m.msgid):
                before, after = code_form(*m.literal, m.msgid), code_form(*m.literal, e.msgstr)
                found.append(
                    f"{head}: the translation changes the code's fields, escapes or numbers: "
                    f"lost {dict(before - after)}, added {dict(after - before)}"
                )
            elif m.msgctxt != CODE and form(e.msgstr) != form(e.msgid):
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
    again only if it changed); whether it was written. The file is replaced whole (written beside
    it, then renamed), so that a process reading it meanwhile sees the old or the new one."""
    import os
    import tempfile

    if path.is_file() and path.read_bytes() == data:
        return False
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(handle, "wb") as file:
        file.write(data)
    os.chmod(temporary, 0o644)  # as a file written the usual way (mkstemp makes it private)
    os.replace(temporary, path)
    return True


def apply(language: str, out: Path, which: list[Path] | None = None) -> list[Path]:
    """Write the translated pages into ``out`` (same relative paths): ``which`` of :func:`pages`
    (by default the book's, :func:`book_pages`); returns the pages written."""
    written = []
    english = check_header()
    header = translator(language, ROOT / "_toc.yml")(english, CHECK)  # a hidden check's first line
    for page in book_pages() if which is None else which:
        if page.is_dir():  # the library translates its own words (bikelib.i18n)
            continue
        translate = translator(language, page)
        target = out / page.relative_to(ROOT)
        if page.suffix == ".ipynb":
            nb = nbformat.read(page, as_version=4)
            first = next(
                (
                    c
                    for c in nb.cells
                    if c.cell_type == "code" and not _hidden(c) and _imports_bikelib(c.source)
                ),
                None,
            )
            if first is not None:
                first.source = with_language(first.source, language)
            for cell in nb.cells:
                if cell.cell_type == "markdown":
                    cell.source = translate_evals(translate_markdown(cell.source, translate), translate)
                elif cell.cell_type == "raw":
                    cell.source = _translate_instructions(cell.source, translate)
                elif cell.cell_type == "code":
                    meta = cell.metadata.get("mystnb", {})
                    if "caption" in meta.get("figure", {}):
                        meta["figure"]["caption"] = translate(meta["figure"]["caption"], CAPTION)
                    if "alt" in meta.get("image", {}):
                        meta["image"]["alt"] = translate(meta["image"]["alt"], ALT)
                    # every cell, hidden checks too: a literal of the visible code means the same there
                    cell.source = translate_code(cell.source, translate)
                    if _hidden(cell) and cell.source.startswith(english + "\n"):
                        cell.source = header + cell.source[len(english) :]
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
