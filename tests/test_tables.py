"""The chapters' tables (bikelib.tables): what they write and what they refuse."""

import pytest

from bikelib.errors import ArgumentError, ArgumentTypeError
from bikelib.tables import markdown_table


def test_a_table_has_its_header_alignment_and_rows():
    table = markdown_table(["$v$ [m/s]", "mode", "Re(s) [1/s]"], [[5, "weave", "-0.775"]], align="rlr")
    assert table.text.splitlines() == [
        "| $v$ [m/s] | mode | Re(s) [1/s] |",
        "|---:|---|---:|",
        "| 5 | weave | -0.775 |",
    ]
    assert table._repr_markdown_() == str(table) == table.text
    assert markdown_table(["a"], []).text.splitlines()[1] == "|---|", "left by default"


@pytest.mark.parametrize(
    ("columns", "rows", "align", "error", "message"),
    [
        (["a", "b"], [[1, 2], [3]], "", ArgumentError, r"rows\[1\] has 1 cells: need 2"),
        (["a", "b"], [[1, "x|y"]], "", ArgumentError, r"rows\[0\]\[1\] = 'x\|y': a cell cannot hold '\|'"),
        (["a"], [["two\nlines"]], "", ArgumentError, r"rows\[0\]\[0\] = .*cannot hold '\\n'"),
        (["a", "b"], [[1, 2]], "lx", ArgumentError, r"align = 'lx': must be 2 letters"),
        (["a", "b"], [[1, 2]], "l", ArgumentError, r"align = 'l': must be 2 letters"),
        ("ab", [], "", ArgumentTypeError, r"columns = 'ab': must be a non-empty list"),
        ([], [], "", ArgumentTypeError, r"columns = \[\]: must be a non-empty list"),
        (["a"], "rows", "", ArgumentTypeError, r"rows = 'rows': must be a list of rows"),
        (["a"], [5], "", ArgumentTypeError, r"rows\[0\] = 5: must be a list of cells"),
        (["a"], [[b"x"]], "", ArgumentTypeError, r"rows\[0\]\[0\] = b'x': a cell is text or a number"),
    ],
)
def test_a_bad_table_is_refused_by_name(columns, rows, align, error, message):
    with pytest.raises(error, match=message):
        markdown_table(columns, rows, align)


def test_a_huge_cell_is_named_in_a_short_message():
    with pytest.raises(ArgumentError) as caught:
        markdown_table(["a"], [["|" * 10**6]])
    assert len(str(caught.value)) < 300
