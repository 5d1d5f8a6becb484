"""Figures of the eigenvalues: against speed, over a map of two parameters, and as mode shapes.

:class:`EigenvalueExplorerFigure` is the notebook explorer's figure, which
redraws its lines in place when a slider moves.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ArgumentError
from ..i18n import translate as _  # the gettext convention: _("...") marks a message
from ..modes import MODE_LABELS, TrackedModes
from .theme import MODE_STYLES, new_axes, style

if TYPE_CHECKING:  # for the hints only: importing bikelib.plotting does not load matplotlib
    from matplotlib.axes import Axes
    from matplotlib.typing import LegendLocType

__all__ = [
    "plot_eigenvalues_vs_speed",
    "plot_stability_map",
    "plot_mode_shapes",
    "EigenvalueExplorerFigure",
]


#: Columns of :class:`bikelib.modes.TrackedModes` drawn per panel: the
#: imaginary panel shows the weave once (its non-negative member), then
#: capsize and caster.
_PANEL_COLUMNS = {"real": (0, 1, 2, 3), "imag": (0, 2, 3)}


def plot_eigenvalues_vs_speed(
    modes: TrackedModes,
    part: str = "real",
    stable: tuple[float, float] | None = None,
    ax: Axes | None = None,
    legend: LegendLocType | None = "best",
    language: str | None = None,
) -> Axes:
    """Real or imaginary parts of the tracked eigenvalues against speed, by mode.

    Parameters
    ----------
    modes
        A :class:`bikelib.modes.TrackedModes` (columns named by
        :data:`bikelib.modes.MODE_LABELS`), drawn in :data:`~bikelib.plotting.theme.MODE_STYLES`.
    part
        ``"real"`` or ``"imag"`` (the imaginary part is drawn for the weave
        only, the one oscillatory mode, as its non-negative member: the
        weave's frequency).
    stable
        ``(v_weave, v_capsize)`` [m/s] to shade as the self-stable band, or
        ``None``.
    ax
        Axes to draw into; a new figure if ``None``.
    legend
        Where the legend goes (a ``loc`` of matplotlib's ``Axes.legend``), or
        ``None`` for none (e.g. one ``fig.legend`` for several panels).

    language
        The language of the figure's words (:func:`bikelib.i18n.language`: by
        default ``$BIKELIB_LANGUAGE``, or English).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into, over the speeds of ``modes``.

    Raises
    ------
    ValueError
        If ``part`` is neither ``"real"`` nor ``"imag"``.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from bikelib import benchmark, stable_speed_range
    >>> from bikelib.modes import track_modes
    >>> p = benchmark()
    >>> modes = track_modes(p, np.linspace(0.0, 10.0, 51))
    >>> ax = plot_eigenvalues_vs_speed(modes, "real", stable_speed_range(p))
    >>> ax.get_legend_handles_labels()[1], ax.get_xlim()
    (['weave', 'capsize', 'caster', 'self-stable'], (np.float64(0.0), np.float64(10.0)))
    >>> plt.close(ax.figure)
    """

    if part not in ("real", "imag"):
        raise ArgumentError(f"part = {part!r}: must be 'real' or 'imag'")
    ax = new_axes(ax)
    values = modes.eigenvalues.real if part == "real" else np.abs(modes.eigenvalues.imag)
    seen = set()
    # the imaginary panel: only the weave, the one oscillatory mode (capsize and
    # caster are real, and would lie on Im = 0 on top of each other and the axis)
    columns = _PANEL_COLUMNS[part] if part == "real" else (0,)
    for i in columns:
        label = MODE_LABELS[i]
        line = MODE_STYLES[label]
        ax.plot(modes.speeds, values[:, i], **line, label=None if label in seen else label)
        seen.add(label)
    if stable is not None and np.isfinite(stable[0]):
        # v_capsize may be inf (stable at every higher speed): shade to the end
        ax.axvspan(
            stable[0],
            min(stable[1], modes.speeds[-1]),
            color="0.85",
            zorder=0,
            label=_("self-stable", language),
        )
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel(_("speed v [m/s]", language))
    ax.set_ylabel(_("Re(s) [1/s]", language) if part == "real" else _("Im(s) [rad/s]", language))
    ax.set_xlim(modes.speeds[0], modes.speeds[-1])
    if legend is not None:
        ax.legend(loc=legend)
    return ax


def plot_stability_map(
    speeds: np.ndarray,
    values: np.ndarray,
    max_real: np.ndarray,
    ylabel: str,
    ax: Axes | None = None,
    limit: float = 2.0,
    language: str | None = None,
) -> Axes:
    """A map of the largest real part over speed times a design parameter.

    Blue where self-stable (negative), red where unstable, each half of the
    colour scale on a square-root scale so that small real parts show, with
    the zero contour (black, dotted, drawn on top; labelled for a legend).

    Parameters
    ----------
    speeds, values
        Grid axes: speeds [m/s] (``n``) and parameter values (``m``).
    max_real
        Largest real part [1/s], shape ``(m, n)``.
    ylabel
        Label of the parameter axis, with unit.
    ax
        Axes to draw into; a new figure if ``None``.
    limit
        The red half of the colour scale ends at ``limit`` [1/s]; the blue
        half at the most negative value of the map, or at ``-limit`` if that
        is nearer zero. A stable band is much less negative than an unstable
        region is positive, so it gets the whole blue half of the scale.

    language
        The language of the figure's words (:func:`bikelib.i18n.language`: by
        default ``$BIKELIB_LANGUAGE``, or English).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into; the colour bar is a new axes of the same figure.

    Examples
    --------
    A made-up map, stable above the speed ``5 * value``:

    >>> import matplotlib.pyplot as plt
    >>> speeds, values = np.linspace(0.0, 10.0, 21), np.linspace(0.5, 1.5, 5)
    >>> max_real = np.subtract.outer(values, speeds / 5.0)
    >>> ax = plot_stability_map(speeds, values, max_real, "value [-]")
    >>> ax.get_ylabel(), ax.get_legend_handles_labels()[1], len(ax.figure.axes)
    ('value [-]', ['zero contour'], 2)
    >>> plt.close(ax.figure)
    """
    from matplotlib.colors import FuncNorm

    ax = new_axes(ax)
    low = max(-limit, min(float(np.min(max_real)), -1e-6))

    # centred at 0, each half on a square-root scale: the small positive real
    # parts of the capsize (a few 0.01 1/s) are a clear red, not near white
    def forward(x: ArrayLike) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        return np.where(x >= 0, np.sqrt(np.abs(x) / limit), -np.sqrt(np.abs(x / low)))

    def inverse(y: ArrayLike) -> np.ndarray:
        y = np.asarray(y, dtype=float)
        return np.where(y >= 0, limit * y**2, low * y**2)

    mesh = ax.pcolormesh(
        speeds,
        values,
        np.clip(max_real, low, limit),
        cmap="RdBu_r",
        norm=FuncNorm((forward, inverse), low, limit),
        shading="auto",
        rasterized=True,
    )
    # thin and dotted on top of any exact boundary curves drawn later, and in the legend
    ax.contour(speeds, values, max_real, levels=[0.0], colors="k", linewidths=1.0, linestyles=":", zorder=5)
    ax.plot([], [], color="k", lw=1.0, ls=":", label=_("zero contour", language))
    cbar = ax.figure.colorbar(mesh, ax=ax, label=_("largest Re(s) [1/s]", language))
    cbar.set_ticks([t for t in (-2.0, -1.0, -0.5, -0.2, 0.0, 0.1, 0.5, 1.0, 2.0) if low <= t <= limit])
    ax.set_xlabel(_("speed v [m/s]", language))
    ax.set_ylabel(ylabel)
    ax.grid(False)
    return ax


def plot_mode_shapes(ratios: dict[str, complex], ax: Axes | None = None, language: str | None = None) -> Axes:
    """Phasors of mode shapes: roll (length 1) and steer ``delta/phi`` per mode.

    Phasors of different modes often point almost the same way (at the
    benchmark's 5 m/s all lie within a few degrees of the roll), so they are
    named in a legend placed off them, never by text at their tips, and each
    mode keeps its :data:`~bikelib.plotting.theme.MODE_STYLES` line style, which tells apart phasors
    that lie on top of each other.

    Parameters
    ----------
    ratios
        Name of the mode (a key of :data:`~bikelib.plotting.theme.MODE_STYLES`, optionally followed
        by text, e.g. ``"weave, 5 m/s"``) to its complex steer/roll ratio.
    ax
        Axes to draw into; a new figure if ``None``.

    language
        The language of the figure's words (:func:`bikelib.i18n.language`: by
        default ``$BIKELIB_LANGUAGE``, or English).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into, at equal scale, with a legend of the roll and
        of each mode's steer.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> ax = plot_mode_shapes({"weave, 5 m/s": 0.5 + 0.8j, "capsize": 0.1})
    >>> [text.get_text().rsplit("$, ")[-1] for text in ax.get_legend().get_texts()[1:]]
    ['weave, 5 m/s', 'capsize']
    >>> plt.close(ax.figure)
    """
    from matplotlib.lines import Line2D

    ax = new_axes(ax)

    def phasor(z: complex, line: dict[str, Any], lw: float, zorder: float) -> None:
        ax.plot([0.0, z.real], [0.0, z.imag], lw=lw, zorder=zorder, solid_capstyle="butt", **line)
        # a solid head, also on a dashed shaft
        ax.annotate(
            "",
            (z.real, z.imag),
            (0.96 * z.real, 0.96 * z.imag),
            zorder=zorder,
            arrowprops={
                "arrowstyle": "-|>",
                "color": line["color"],
                "lw": lw,
                "mutation_scale": 16,
                "shrinkA": 0,
                "shrinkB": 0,
            },
        )

    # the roll reference thin and behind: a mode phasor along it (the capsize's
    # is real) is drawn wider on top and stays visible along its whole length
    roll: dict[str, Any] = {"color": "k", "linestyle": "-"}
    phasor(1.0 + 0.0j, roll, 1.2, 2)
    handles = [Line2D([], [], lw=1.2, label=_(r"roll $\phi$", language), **roll)]
    tips = [1.0 + 0.0j]
    for k, (name, r) in enumerate(ratios.items()):
        line = MODE_STYLES.get(name.split(",")[0].strip(), {"color": "0.3", "linestyle": ":"})
        phasor(complex(r), line, 2.5, 3 + k)
        handles.append(Line2D([], [], lw=2.5, label=_("steer", language) + rf" $\delta$, {name}", **line))
        tips.append(complex(r))
    re = [0.0] + [z.real for z in tips]
    im = [0.0] + [z.imag for z in tips]
    pad = 0.15 * max(abs(z) for z in tips)
    x0, x1 = min(re) - pad, max(re) + pad
    y0, y1 = min(im) - pad, max(im) + pad
    # room for the legend above the phasors: the drawing at least half as tall as wide
    y1 = max(y1, y0 + 0.5 * (x1 - x0))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="0.6", lw=0.8, zorder=1)
    ax.axvline(0.0, color="0.6", lw=0.8, zorder=1)
    ax.set_xlabel(_("in phase with the roll [rad/rad]", language))
    ax.set_ylabel(_("90° ahead [rad/rad]", language))
    # "best" keeps the legend off the drawn phasors (they are lines)
    ax.legend(handles=handles, loc="best")
    return ax


class EigenvalueExplorerFigure:
    """Eigenvalues against speed (real and imaginary panels) that redraw fast.

    The figure is drawn once by :func:`plot_eigenvalues_vs_speed`; an
    :meth:`update` only replaces the data of its lines, of the shaded
    self-stable band and of the marker of the current speed, which is what
    keeps an interactive explorer's redraw fast (``make bench`` times it).
    It uses a :class:`matplotlib.figure.Figure` directly, so it leaves
    pyplot's state alone. In a notebook it shows as SVG (:meth:`svg`); an
    explorer shows :meth:`png` in an image widget.

    Parameters
    ----------
    modes
        A :class:`bikelib.modes.TrackedModes` for the first picture.
    stable
        ``(v_weave, v_capsize)`` [m/s] to shade, or ``None``.
    v
        The speed to mark [m/s].
    title
        The figure's title.

    Examples
    --------
    >>> import numpy as np
    >>> from bikelib import benchmark
    >>> from bikelib import stable_speed_range
    >>> from bikelib.modes import track_modes
    >>> speeds = np.linspace(0, 10, 51)
    >>> view = EigenvalueExplorerFigure(track_modes(benchmark(), speeds),
    ...                                 stable_speed_range(benchmark()), 5.0, "benchmark")
    >>> light = benchmark().replace(mB=50.0)
    >>> rng2 = stable_speed_range(light)
    >>> view.update(track_modes(light, speeds), rng2, 4.0, "light frame")
    >>> view.band.get_x() == rng2.v_weave, len(view.png()) > 1000, "<text" in view.svg()
    (True, True, True)
    """

    def __init__(
        self, modes: TrackedModes, stable: tuple[float, float] | None, v: float, title: str = ""
    ) -> None:
        from matplotlib.figure import Figure

        with style():
            # a fixed layout and a fixed legend place: no layout search per redraw;
            # at most 7 in wide, the width of the book's column
            self.figure = Figure(figsize=(7.0, 3.8))
            self.figure.subplots_adjust(left=0.1, right=0.98, bottom=0.25, top=0.88, wspace=0.3)
            self.ax_re, self.ax_im = self.figure.subplots(1, 2)
            plot_eigenvalues_vs_speed(modes, "real", None, ax=self.ax_re, legend=None)
            plot_eigenvalues_vs_speed(modes, "imag", None, ax=self.ax_im, legend=None)
            # plot_eigenvalues_vs_speed draws the mode lines first, in mode order
            self._lines = {
                part: ax.lines[: len(_PANEL_COLUMNS[part])]
                for part, ax in (("real", self.ax_re), ("imag", self.ax_im))
            }
            self.band = self.ax_re.axvspan(0.0, 0.0, color="0.85", zorder=0, label="self-stable")
            self._band_im = self.ax_im.axvspan(0.0, 0.0, color="0.85", zorder=0)
            self._marks = [ax.axvline(v, color="k", ls=":", lw=1.2) for ax in (self.ax_re, self.ax_im)]
            # one legend for both panels (the same modes), below them, off the data
            self.figure.legend(
                *self.ax_re.get_legend_handles_labels(),
                loc="lower center",
                ncols=4,
                bbox_to_anchor=(0.5, 0.0),
            )
            self._title = self.figure.suptitle(title)
        self.update(modes, stable, v, title)

    def update(
        self, modes: TrackedModes, stable: tuple[float, float] | None, v: float, title: str = ""
    ) -> None:
        """Show new tracked modes, stable band, speed and title, redrawing only the data.

        Parameters
        ----------
        modes
            A :class:`bikelib.modes.TrackedModes` over the same speeds as
            the first picture's or others (the x limits stay).
        stable
            ``(v_weave, v_capsize)`` [m/s] to shade, or ``None`` for no band.
        v
            The speed to mark [m/s].
        title
            The figure's title.

        Examples
        --------
        >>> from bikelib import benchmark
        >>> from bikelib.modes import track_modes
        >>> modes = track_modes(benchmark(), np.linspace(0.0, 10.0, 21))
        >>> view = EigenvalueExplorerFigure(modes, (4.0, 6.0), 5.0, "before")
        >>> view.update(modes, None, 3.0, "no band")
        >>> view.band.get_width(), view.figure.texts[0].get_text()
        (0.0, 'no band')
        """
        im = np.abs(modes.eigenvalues.imag)
        re = modes.eigenvalues.real
        for part, values in (("real", re), ("imag", im)):
            for line, i in zip(self._lines[part], _PANEL_COLUMNS[part]):
                line.set_data(modes.speeds, values[:, i])
        # limits that show every curve (the caster falls fast with speed)
        self.ax_re.set_ylim(min(-1.0, 1.05 * float(re.min())), max(1.0, 1.3 * float(re.max())))
        self.ax_im.set_ylim(-0.5, max(1.0, 1.1 * float(im.max())))
        lo, hi = (0.0, 0.0) if stable is None else (stable[0], min(stable[1], modes.speeds[-1]))
        for band in (self.band, self._band_im):
            band.set_x(lo)
            band.set_width(hi - lo)
        for mark in self._marks:
            mark.set_xdata([v, v])
        self._title.set_text(title)

    def png(self) -> bytes:
        """The figure rendered as PNG (what a notebook displays).

        Returns
        -------
        bytes
            The PNG file's content, at the figure's dpi.

        Examples
        --------
        >>> from bikelib import benchmark
        >>> from bikelib.modes import track_modes
        >>> view = EigenvalueExplorerFigure(track_modes(benchmark(), [0.0, 5.0]), None, 5.0)
        >>> view.png()[:4]
        b'\\x89PNG'
        """
        import io

        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png")
        return buffer.getvalue()

    def svg(self) -> str:
        """The figure rendered as SVG with real text (what the static page shows).

        Returns
        -------
        str
            The SVG document, drawn in the book style (text as ``<text>``).

        Examples
        --------
        >>> from bikelib import benchmark
        >>> from bikelib.modes import track_modes
        >>> view = EigenvalueExplorerFigure(track_modes(benchmark(), [0.0, 5.0]), None, 5.0)
        >>> svg = view.svg()
        >>> svg.lstrip().startswith("<?xml"), "<text" in svg
        (True, True)
        """
        import io

        buffer = io.StringIO()
        with style():
            self.figure.savefig(buffer, format="svg")
        return buffer.getvalue()

    def _repr_png_(self) -> bytes:
        return self.png()

    def _repr_svg_(self) -> str:
        return self.svg()
