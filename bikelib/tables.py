"""Tables of the chapters: rows of values shown as a Markdown table.

A chapter computes its rows and :func:`markdown_table` writes them: the
header, the alignment row and one row per entry, each cell checked. The
result shows as a table in JupyterLab and on the site (its
``_repr_markdown_``), and its :attr:`MarkdownTable.text` is the Markdown
itself.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from .errors import ArgumentError, ArgumentTypeError
from .validation import short_repr

__all__ = ["ALIGNMENTS", "MarkdownTable", "markdown_table"]

#: The alignment row's cell for each letter of ``align``: left, right or centred.
ALIGNMENTS = {"l": "---", "r": "---:", "c": ":---:"}


@dataclass(frozen=True)
class MarkdownTable:
    """A table written in Markdown (the result of :func:`markdown_table`).

    Examples
    --------
    >>> table = markdown_table(["speed [m/s]", "stable"], [[4.0, "no"], [5.0, "yes"]], align="rl")
    >>> table._repr_markdown_() == table.text
    True
    """

    text: str
    """The table in Markdown, the header and the alignment row first, then one line per row."""

    def _repr_markdown_(self) -> str:
        """What IPython shows: the table as Markdown (``text/markdown``)."""
        return self.text

    def __str__(self) -> str:
        return self.text


def _cell(value: object, where: str) -> str:
    """One cell as text: a string as it is, anything else through ``str``; one line, no ``|``."""
    if isinstance(value, (bytes, bytearray)):
        raise ArgumentTypeError(f"{where} = {short_repr(value)}: a cell is text or a number, not bytes")
    text = value if isinstance(value, str) else str(value)
    for bad, why in (("|", "separates the cells"), ("\n", "ends the row")):
        if bad in text:
            raise ArgumentError(
                f"{where} = {short_repr(text)}: a cell cannot hold {bad!r}, which {why} of a table"
            )
    return text


def markdown_table(
    columns: Sequence[str], rows: Iterable[Sequence[object]], align: str = ""
) -> MarkdownTable:
    r"""Rows of values as a Markdown table, every row checked against the header.

    Parameters
    ----------
    columns
        The header's cells (text; inline math such as ``"$m_B$ [kg]"`` is kept).
    rows
        One sequence of cells per row, as many as ``columns``; a cell is text
        (written as it is, so format numbers first, e.g. ``f"{v:.3f}"``) or a
        number (written by ``str``).
    align
        One letter per column: ``l`` (left), ``r`` (right, for numbers) or
        ``c`` (centred); empty for every column left.

    Returns
    -------
    MarkdownTable
        The table; a notebook shows it as a table.

    Raises
    ------
    bikelib.errors.ArgumentError
        If a row has another number of cells than ``columns``, ``align``
        another length or another letter, or a cell holds ``|`` or a line
        break (naming the row and the cell).
    bikelib.errors.ArgumentTypeError
        If ``columns`` or a row is not a sequence of cells.

    Examples
    --------
    >>> print(markdown_table(["$m_B$ [kg]", "weave speed [m/s]"], [[85, "4.292"]], align="rr"))
    | $m_B$ [kg] | weave speed [m/s] |
    |---:|---:|
    | 85 | 4.292 |
    >>> markdown_table(["a", "b"], [[1, 2], [3]])
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: rows[1] has 1 cells: need 2, one per column of ['a', 'b']
    """
    if isinstance(columns, (str, bytes)) or not isinstance(columns, Sequence) or not columns:
        raise ArgumentTypeError(f"columns = {short_repr(columns)}: must be a non-empty list of column names")
    header = [_cell(c, f"columns[{j}]") for j, c in enumerate(columns)]
    n = len(header)
    letters = align or "l" * n
    if len(letters) != n or set(letters) - set(ALIGNMENTS):
        raise ArgumentError(
            f"align = {short_repr(align)}: must be {n} letters, one per column, each l, r or c"
        )
    if isinstance(rows, (str, bytes)):
        raise ArgumentTypeError(f"rows = {short_repr(rows)}: must be a list of rows, each a list of cells")
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(ALIGNMENTS[a] for a in letters) + "|"]
    for i, row in enumerate(rows):
        if isinstance(row, (str, bytes)) or not isinstance(row, Sequence):
            raise ArgumentTypeError(f"rows[{i}] = {short_repr(row)}: must be a list of cells")
        if len(row) != n:
            raise ArgumentError(
                f"rows[{i}] has {len(row)} cells: need {n}, one per column of {short_repr(header)}"
            )
        lines.append("| " + " | ".join(_cell(v, f"rows[{i}][{j}]") for j, v in enumerate(row)) + " |")
    return MarkdownTable("\n".join(lines))
