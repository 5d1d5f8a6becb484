"""The book's look: its rcParams, the colours and line styles of the modes, and its axes conventions.

Every figure of the book is drawn inside :func:`style`, which applies
:data:`STYLE` for one ``with`` block only and shows figures as SVG in a
notebook. A mode has one colour and one line style everywhere
(:data:`MODE_STYLES`), and every top view has y down the page
(:func:`top_view`).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # for the hints only: importing bikelib.plotting does not load matplotlib
    from matplotlib.axes import Axes

__all__ = [
    "STYLE",
    "style",
    "MODE_COLORS",
    "MODE_STYLES",
    "SPEED_STYLES",
    "NOTEBOOK_FIGURE_FORMATS",
    "new_axes",
    "top_view",
]


#: rcParams of the book's figures, sized for the page. A figure at most
#: 7 in wide is drawn at the column's width (about 750 px at 1280 px), so
#: 11 pt text stays at least 9 px high there. The notebooks show
#: figures as SVG with real text (``svg.fonttype``), sharp on any screen;
#: raster parts (maps, animation frames) use ``figure.dpi``.
STYLE: dict[str, Any] = {
    "figure.figsize": (7.0, 4.0),
    "figure.dpi": 150,
    "savefig.dpi": 150,
    "svg.fonttype": "none",
    "font.size": 11,
    "axes.titlesize": 11,
    "axes.labelsize": 11,
    "xtick.labelsize": 10,
    "ytick.labelsize": 10,
    "legend.fontsize": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.frameon": False,
    "lines.linewidth": 1.8,
}
#: One colour per mode, used by every eigenvalue figure of the book.
MODE_COLORS = {"weave": "tab:red", "capsize": "tab:blue", "caster": "tab:green"}

#: Colour and line style per mode (told apart without colour too); plot a
#: mode with ``ax.plot(x, y, **MODE_STYLES["weave"])``.
MODE_STYLES: dict[str, dict[str, Any]] = {
    "weave": {"color": MODE_COLORS["weave"], "linestyle": "-"},
    "capsize": {"color": MODE_COLORS["capsize"], "linestyle": "--"},
    "caster": {"color": MODE_COLORS["caster"], "linestyle": "-."},
}

#: The two characteristic speeds in the colour and style of the mode that
#: crosses zero there: the weave speed (weave) and the capsize speed (capsize).
SPEED_STYLES: dict[str, dict[str, Any]] = {
    "v_weave": MODE_STYLES["weave"],
    "v_capsize": MODE_STYLES["capsize"],
}


#: What a notebook shows a figure as, inside :func:`style`: SVG, with real text.
NOTEBOOK_FIGURE_FORMATS = ("svg",)

#: The MIME types of IPython's figure formats, whose printers :func:`style` saves and restores.
_FIGURE_MIME_TYPES = ("image/png", "image/jpeg", "image/svg+xml", "application/pdf")


@contextlib.contextmanager
def _notebook_figure_formats() -> Iterator[None]:
    """Inside an IPython kernel, show figures as :data:`NOTEBOOK_FIGURE_FORMATS` while the block runs.

    This is what ``%config InlineBackend.figure_formats = ["svg"]`` does, for
    the block only: IPython's figure printers are saved first and put back
    when the block ends. Outside IPython it does nothing.
    """
    try:
        from IPython import get_ipython
    except ImportError:  # matplotlib without IPython: nothing to configure
        yield
        return
    shell = get_ipython()
    formatter = getattr(shell, "display_formatter", None)
    if formatter is None:  # plain Python, or an IPython without rich display
        yield
        return
    from IPython.core.pylabtools import select_figure_formats
    from matplotlib.figure import Figure

    printers = {
        mime: formatter.formatters[mime] for mime in _FIGURE_MIME_TYPES if mime in formatter.formatters
    }
    saved = {mime: printer.type_printers.get(Figure) for mime, printer in printers.items()}
    try:
        from matplotlib_inline.config import InlineBackend

        options = dict(InlineBackend.instance().print_figure_kwargs)
    except ImportError:  # no inline backend: matplotlib's defaults
        options = {}
    select_figure_formats(shell, set(NOTEBOOK_FIGURE_FORMATS), **options)
    try:
        yield
    finally:
        for mime, printer in printers.items():
            printer.type_printers.pop(Figure, None)
            if saved[mime] is not None:
                printer.for_type(Figure, saved[mime])


@contextlib.contextmanager
def style() -> Iterator[None]:
    """Apply the book style inside a ``with`` block only.

    The rcParams of :data:`STYLE` hold inside the block; matplotlib's own
    settings are restored when it ends (also on an error). In a notebook,
    figures shown inside the block (``plt.show()``) are SVG with real text,
    as on the site; IPython's own figure formats are restored after it.

    Yields
    ------
    None
        Nothing: the style is the effect, for the duration of the block.

    Examples
    --------
    >>> import matplotlib as mpl
    >>> before = mpl.rcParams["axes.grid"]
    >>> with style():
    ...     inside = mpl.rcParams["axes.grid"]
    >>> inside, mpl.rcParams["axes.grid"] == before
    (True, True)
    """
    import matplotlib.pyplot as plt

    with plt.rc_context(STYLE), _notebook_figure_formats():  # type: ignore[arg-type]  # matplotlib types the keys as literals
        yield


def new_axes(ax: Axes | None) -> Axes:
    """The given axes, or the axes of a new pyplot figure: how every plot helper starts.

    Parameters
    ----------
    ax
        Axes to draw into, or ``None`` for a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax`` itself when given, else the axes of a new figure.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> ax = new_axes(None)
    >>> new_axes(ax) is ax
    True
    >>> plt.close(ax.figure)
    """
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots()
    return ax


def top_view(ax: Axes) -> Axes:
    """Orient axes as a bird's-eye view in the benchmark's axes: x forward, y to the right.

    The benchmark's y axis points to the rider's right and z down, so seen
    from above with x to the right of the page, y points *down* the page.
    Every top view of the book (the coordinates figure, the manoeuvres) uses
    this one convention.

    Parameters
    ----------
    ax
        Axes with x [m] along the road and y [m] across it.

    Returns
    -------
    matplotlib.axes.Axes
        The same axes, y inverted once (calling it twice keeps y down).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = top_view(top_view(Figure().add_subplot()))
    >>> bool(ax.yaxis_inverted())
    True
    """
    if not ax.yaxis_inverted():
        ax.invert_yaxis()
    return ax
