"""Figures of the book: a consistent style and a drawing of the bicycle.

Plot helpers take ``ax=None`` (a new figure then), return the axes, never call
``plt.show()`` and do not change matplotlib's global state: the book style is
applied only inside ``with bikelib.plotting.style():``.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from .errors import ArgumentError
from .geometry import bicycle_geometry
from .modes import MODE_LABELS, TrackedModes
from .parameters import BenchmarkParameters

if TYPE_CHECKING:  # for the hints only: importing bikelib.plotting does not load matplotlib
    from matplotlib.animation import Animation, FuncAnimation
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.typing import ColorType, LegendLocType

__all__ = [
    "STYLE",
    "style",
    "draw_bicycle",
    "MODE_COLORS",
    "MODE_STYLES",
    "SPEED_STYLES",
    "top_view",
    "plot_manoeuvre",
    "plot_eigenvalues_vs_speed",
    "plot_stability_map",
    "plot_mode_shapes",
    "draw_pose",
    "animate_motion",
    "animation_html",
    "draw_coordinates",
    "EigenvalueExplorerFigure",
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

#: Columns of :class:`bikelib.modes.TrackedModes` drawn per panel: the
#: imaginary panel shows the weave once (its non-negative member), then
#: capsize and caster.
_PANEL_COLUMNS = {"real": (0, 1, 2, 3), "imag": (0, 2, 3)}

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


def _new_axes(ax: Axes | None) -> Axes:
    """The given axes, or the axes of a new figure."""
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


def _xy(point: np.ndarray) -> tuple[float, float]:
    """A point ``(2,)`` as the pair of floats that matplotlib's patches and annotations take."""
    return float(point[0]), float(point[1])


def _com_marker(
    ax: Axes, xy: np.ndarray, label: str, color: str, offset: tuple[float, float] = (8, 6)
) -> None:
    """The quartered-disc symbol for a centre of mass, labelled ``offset`` points away."""
    from matplotlib.patches import Wedge

    r = 0.035
    for k in range(4):
        ax.add_patch(
            Wedge(
                _xy(xy),
                r,
                90 * k,
                90 * (k + 1),
                facecolor=color if k % 2 == 0 else "white",
                edgecolor=color,
                lw=1,
                zorder=5,
            )
        )
    ax.annotate(
        label,
        _xy(xy),
        xytext=offset,
        textcoords="offset points",
        color=color,
        ha="left" if offset[0] >= 0 else "right",
        va="bottom" if offset[1] >= 0 else "top",
    )


def draw_bicycle(p: BenchmarkParameters, ax: Axes | None = None, annotate: bool = True) -> Axes:
    """Draw the bicycle to scale from its parameters (side view).

    Wheels, rear frame, front fork along the steer axis (tilted by ``lam``
    from the vertical), the centres of mass of the rear frame B, the front
    frame H and the wheels, and, with ``annotate``, the wheelbase ``w``, the
    trail ``c`` and the angle ``lam``.

    Parameters
    ----------
    p
        The bicycle.
    ax
        Axes to draw into; a new figure if ``None``.
    annotate
        Draw the dimension lines of ``w``, ``c`` and ``lam``.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into, at equal scale in x and height [m], with a
        legend of the steer axis and the two frames.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from bikelib import benchmark
    >>> ax = draw_bicycle(benchmark())
    >>> ax.get_legend_handles_labels()[1], float(ax.get_aspect())
    (['steer axis', 'front frame H', 'rear frame B'], 1.0)
    >>> plt.close(ax.figure)
    """
    from matplotlib.patches import Arc, Circle

    ax = _new_axes(ax)
    geo = bicycle_geometry(p)
    for hub, r in ((geo["rear_hub"], p.rR), (geo["front_hub"], p.rF)):
        ax.add_patch(Circle(_xy(hub), r, fill=False, lw=2, color="0.25"))
        ax.plot(*hub, "o", color="0.25", ms=3)
    # steer axis (dash-dot) from the ground to above the fork
    axis = np.array([geo["axis_ground"], geo["axis_top"]])
    ax.plot(axis[:, 0], axis[:, 1], "-.", color="0.5", lw=1, label="steer axis")
    # the fork: from the front hub to the steer axis, then up the axis
    u = geo["steer_dir"]
    along = np.dot(geo["front_hub"] - geo["axis_ground"], u)
    foot = geo["axis_ground"] + along * u
    head_bottom = geo["axis_ground"] + (along + 0.25) * u
    head_top = geo["axis_ground"] + (along + 0.45) * u
    fork = np.array([geo["front_hub"], foot, head_top])
    ax.plot(fork[:, 0], fork[:, 1], color="tab:orange", lw=3, label="front frame H")
    frame = np.array([geo["rear_hub"], head_bottom, geo["com_B"], geo["rear_hub"]])
    ax.plot(frame[:, 0], frame[:, 1], color="tab:purple", lw=3, label="rear frame B")
    ax.plot([-0.15, p.w + p.c + 0.3], [0, 0], color="k", lw=1)
    _com_marker(ax, geo["com_B"], "B", "tab:purple", offset=(-8, 4))
    _com_marker(ax, geo["com_H"], "H", "tab:orange", offset=(8, 4))
    # the wheels' labels below their hubs, clear of the frame and the fork
    _com_marker(ax, geo["rear_hub"], "R", "0.25", offset=(-6, -8))
    _com_marker(ax, geo["front_hub"], "F", "0.25", offset=(8, -8))
    if annotate:
        y = -0.1
        ax.annotate("", (0, y), (p.w, y), arrowprops={"arrowstyle": "<->", "lw": 1})
        ax.text(p.w / 2, y - 0.02, "$w$", ha="center", va="top")
        y = -0.05
        ax.annotate(
            "",
            (p.w, y),
            (p.w + p.c, y),
            arrowprops={"arrowstyle": "<->", "lw": 1, "shrinkA": 0, "shrinkB": 0},
        )
        ax.text(p.w + p.c + 0.03, y, "$c$", ha="left", va="center")
        ax.plot([geo["axis_ground"][0]] * 2, [0, 0.6 * np.cos(p.lam) + 0.05], ":", color="0.5", lw=1)
        ax.add_patch(Arc(_xy(geo["axis_ground"]), 0.8, 0.8, theta1=90, theta2=90 + np.degrees(p.lam), lw=1))
        mid = np.pi / 2 + p.lam / 2  # label between the vertical and the steer axis
        ax.text(
            *_xy(geo["axis_ground"] + 0.5 * np.array([np.cos(mid), np.sin(mid)])),
            r"$\lambda$",
            ha="center",
            va="center",
        )
    ax.set_aspect("equal")
    ax.set_xlabel("x, forward from the rear contact [m]")
    ax.set_ylabel("height [m]")
    ax.set_xlim(-0.5, p.w + p.c + 0.5)
    ax.set_ylim(-0.25, max(-p.zB, geo["axis_top"][1]) + 0.25)
    ax.legend(loc="upper right")
    return ax


def plot_manoeuvre(
    t: np.ndarray,
    x: np.ndarray,
    u: np.ndarray,
    v: float,
    axes: Sequence[Axes] | np.ndarray | None = None,
    label: str | None = None,
    reference: np.ndarray | None = None,
    color: ColorType | np.ndarray | None = None,
) -> np.ndarray:
    """Roll and steer angle, steer torque and a bird's-eye view of a manoeuvre.

    Parameters
    ----------
    t, x, u
        Times [s], states ``(len(t), k)`` in the order of
        ``bikelib.simulation.PATH_STATE_NAMES`` (the bird's-eye view needs
        ``k = 6``, with the lateral position) and steer torque ``(len(t),)``
        or ``(len(t), 1)`` [N m], as returned by ``bikelib.simulation.simulate``.
    v
        Forward speed [m/s]; the rear contact point travels ``x = v t``.
    axes
        Four axes (roll, steer, torque, path); a new 2x2 figure if ``None``.
    label
        Legend label of this run (to overlay several runs on the same axes).
        The legend of all labelled runs is drawn below the four axes, off the
        data (a figure legend, replaced at each call).
    reference
        Reference lateral position ``(len(t),)`` [m], drawn dashed.
    color
        Colour of this run (e.g. from a sequential colour map when the runs
        differ in speed); the next colour of the axes' cycle if ``None``.

    Returns
    -------
    numpy.ndarray
        The four axes. The bird's-eye view (the fourth) is a
        :func:`top_view`: y, to the rider's right, points down the page.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> t = np.linspace(0.0, 1.0, 11)
    >>> x = np.zeros((t.size, 6))
    >>> axes = plot_manoeuvre(t, x, np.zeros(t.size), 5.0, label="5 m/s")
    >>> bool(axes[3].yaxis_inverted()), len(axes[0].figure.legends), axes[0].get_legend()
    (True, 1, None)
    >>> import matplotlib.pyplot as plt
    >>> plt.close(axes[0].figure)
    """
    from .simulation import PATH_STATE

    if axes is None:
        import matplotlib.pyplot as plt

        _, axes = plt.subplots(2, 2, figsize=(7.0, 5.5), constrained_layout=True)
    axes = np.asarray(axes).ravel()
    line = axes[0].plot(t, np.degrees(x[:, PATH_STATE["phi"]]), label=label, color=color)[0]
    axes[1].plot(t, np.degrees(x[:, PATH_STATE["delta"]]), color=line.get_color())
    axes[2].plot(t, np.ravel(u), color=line.get_color())
    if x.shape[1] > PATH_STATE["y"]:
        axes[3].plot(v * t, x[:, PATH_STATE["y"]], color=line.get_color())
    if reference is not None:
        axes[3].plot(v * t, reference, "--", color="0.5", lw=1)
    top_view(axes[3])
    for ax, ylabel in zip(
        axes, ("roll angle [deg]", "steer angle [deg]", "steer torque [N m]", "y, to the right [m]")
    ):
        ax.set_ylabel(ylabel)
    for ax in axes[:3]:
        ax.set_xlabel("time [s]")
    axes[3].set_xlabel("x, forward [m]")
    axes[3].set_title("from above", fontsize=STYLE["axes.titlesize"])
    if label is not None:
        fig = axes[0].figure
        for old in list(fig.legends):
            old.remove()
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside lower center", ncols=min(len(labels), 4))
    return axes


def plot_eigenvalues_vs_speed(
    modes: TrackedModes,
    part: str = "real",
    stable: tuple[float, float] | None = None,
    ax: Axes | None = None,
    legend: LegendLocType | None = "best",
) -> Axes:
    """Real or imaginary parts of the tracked eigenvalues against speed, by mode.

    Parameters
    ----------
    modes
        A :class:`bikelib.modes.TrackedModes` (columns named by
        :data:`bikelib.modes.MODE_LABELS`), drawn in :data:`MODE_STYLES`.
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
    ax = _new_axes(ax)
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
        ax.axvspan(stable[0], min(stable[1], modes.speeds[-1]), color="0.85", zorder=0, label="self-stable")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel("speed v [m/s]")
    ax.set_ylabel("Re(s) [1/s]" if part == "real" else "Im(s) [rad/s]")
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

    ax = _new_axes(ax)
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
    ax.plot([], [], color="k", lw=1.0, ls=":", label="zero contour")
    cbar = ax.figure.colorbar(mesh, ax=ax, label="largest Re(s) [1/s]")
    cbar.set_ticks([t for t in (-2.0, -1.0, -0.5, -0.2, 0.0, 0.1, 0.5, 1.0, 2.0) if low <= t <= limit])
    ax.set_xlabel("speed v [m/s]")
    ax.set_ylabel(ylabel)
    ax.grid(False)
    return ax


def plot_mode_shapes(ratios: dict[str, complex], ax: Axes | None = None) -> Axes:
    """Phasors of mode shapes: roll (length 1) and steer ``delta/phi`` per mode.

    Phasors of different modes often point almost the same way (at the
    benchmark's 5 m/s all lie within a few degrees of the roll), so they are
    named in a legend placed off them, never by text at their tips, and each
    mode keeps its :data:`MODE_STYLES` line style, which tells apart phasors
    that lie on top of each other.

    Parameters
    ----------
    ratios
        Name of the mode (a key of :data:`MODE_STYLES`, optionally followed
        by text, e.g. ``"weave, 5 m/s"``) to its complex steer/roll ratio.
    ax
        Axes to draw into; a new figure if ``None``.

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

    ax = _new_axes(ax)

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
    handles = [Line2D([], [], lw=1.2, label=r"roll $\phi$", **roll)]
    tips = [1.0 + 0.0j]
    for k, (name, r) in enumerate(ratios.items()):
        line = MODE_STYLES.get(name.split(",")[0].strip(), {"color": "0.3", "linestyle": ":"})
        phasor(complex(r), line, 2.5, 3 + k)
        handles.append(Line2D([], [], lw=2.5, label=rf"steer $\delta$, {name}", **line))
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
    ax.set_xlabel("in phase with the roll [rad/rad]")
    ax.set_ylabel("90° ahead [rad/rad]")
    # "best" keeps the legend off the drawn phasors (they are lines)
    ax.legend(handles=handles, loc="best")
    return ax


def draw_pose(
    p: BenchmarkParameters, phi: float, delta: float, axes: Sequence[Axes] | np.ndarray
) -> Sequence[Axes] | np.ndarray:
    """The bicycle at roll ``phi`` and steer ``delta`` [rad], seen from behind and from above.

    Parameters
    ----------
    p
        The bicycle (its wheelbase, wheel radius and rear frame height).
    phi, delta
        Roll (to the right positive) and steer angle [rad].
    axes
        Two axes: rear view and top view (they are cleared first).

    Returns
    -------
    sequence of matplotlib.axes.Axes
        ``axes`` itself; the top view is a :func:`top_view` (y down the page).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from bikelib import benchmark
    >>> fig, axes = plt.subplots(1, 2)
    >>> rear, top = draw_pose(benchmark(), 0.1, 0.2, axes)
    >>> rear.get_title(), top.get_title(), bool(top.yaxis_inverted())
    ('from behind: roll', 'from above: steer', True)
    >>> plt.close(fig)
    """
    rear, top = axes
    for ax in axes:
        ax.cla()
    h = -p.zB
    rear.plot([-0.8, 0.8], [0, 0], color="k", lw=1)
    rear.plot([0, h * np.sin(phi)], [0, h * np.cos(phi)], color="tab:purple", lw=4)
    rear.plot(h * np.sin(phi), h * np.cos(phi), "o", color="tab:purple", ms=10)
    rear.set_xlim(-0.8, 0.8)
    rear.set_ylim(-0.05, 1.3)
    rear.set_aspect("equal")
    rear.set_title("from behind: roll")
    rear.set_xlabel("lateral [m]")
    rear.set_ylabel("height [m]")
    r = p.rF
    top.plot([0.0, p.w], [0.0, 0.0], color="tab:purple", lw=4)
    top.plot([-p.rR, p.rR], [0.0, 0.0], color="0.25", lw=6)
    d = np.array([np.cos(delta), np.sin(delta)])
    top.plot(p.w + r * np.array([-d[0], d[0]]), r * np.array([-d[1], d[1]]), color="0.25", lw=6)
    bar = np.array([-d[1], d[0]]) * 0.3
    top.plot(p.w + np.array([-bar[0], bar[0]]), np.array([-bar[1], bar[1]]), color="tab:orange", lw=3)
    top.set_xlim(-0.5, p.w + 0.6)
    top.set_ylim(-0.55, 0.55)
    top_view(top)
    top.set_aspect("equal")
    top.set_title("from above: steer")
    top.set_xlabel("forward [m]")
    top.set_ylabel("lateral [m]")
    return axes


def animate_motion(
    p: BenchmarkParameters,
    t: np.ndarray,
    phi: np.ndarray,
    delta: np.ndarray,
    fig: Figure | None = None,
    interval_ms: float = 100.0,
    figsize: tuple[float, float] = (7.0, 3.0),
    dpi: float = 100.0,
) -> FuncAnimation:
    """An animation of the bicycle following roll and steer histories (see :func:`draw_pose`).

    Every frame is drawn in the book style (:func:`style`). The new figure is
    a :class:`matplotlib.figure.Figure` outside pyplot, so a notebook shows
    only the animation, not also a still of its figure.

    Parameters
    ----------
    p
        The bicycle.
    t, phi, delta
        Times [s] and the roll and steer angles [rad] at those times (one
        frame each: keep them few for a small page).
    fig
        Figure to draw into; a new one of ``figsize`` [in] and ``dpi`` if ``None``.
    interval_ms
        Delay between frames [ms].
    figsize, dpi
        Size of a new figure; the frames of :func:`animation_html` have
        ``figsize * dpi`` pixels (the default, 700 x 300, fills the book's
        column at the book's 11 pt text).

    Returns
    -------
    matplotlib.animation.FuncAnimation
        Embed it with :func:`animation_html` for a page without a kernel.

    Raises
    ------
    ValueError
        If ``t``, ``phi`` and ``delta`` differ in length.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> t = np.linspace(0.0, 0.2, 3)
    >>> anim = animate_motion(benchmark(), t, 0.1 * t, 0.2 * t, figsize=(3.5, 1.5), dpi=50)
    >>> animation_html(anim, alt="the bicycle weaving, from behind").count("data:image/png")  # one frame per time
    3
    """
    if not (len(t) == len(phi) == len(delta)):
        raise ArgumentError(
            f"len(t) = {len(t)}, len(phi) = {len(phi)}, len(delta) = {len(delta)}: must be equal"
        )
    from matplotlib.animation import FuncAnimation
    from matplotlib.figure import Figure

    with style():
        if fig is None:
            fig = Figure(figsize=figsize, dpi=dpi, layout="constrained")
        # the two views as wide as their drawings: 1.6 m and w + 1.1 m (draw_pose)
        axes = fig.subplots(1, 2, width_ratios=(1.6, p.w + 1.1))

    def frame(k: int) -> np.ndarray:
        with style():
            draw_pose(p, float(phi[k]), float(delta[k]), axes)
            fig.suptitle(f"t = {t[k]:.2f} s")
        return axes

    return FuncAnimation(fig, frame, frames=len(t), interval=interval_ms)


#: Plain characters for the animation controls, instead of an icon font from
#: a CDN: only Basic Latin and the triangles of Geometric Shapes (U+25B6,
#: U+25C0), which every common text font has, so no button is an empty box.
_CONTROL_SYMBOLS = {
    "fa-minus": "&minus;",
    "fa-plus": "+",
    "fa-fast-backward": "|&#x25C0;",
    "fa-step-backward": "&#x25C0;|",
    "fa-play fa-flip-horizontal": "&#x25C0;",
    "fa-pause": "||",
    "fa-play": "&#x25B6;",
    "fa-step-forward": "|&#x25B6;",
    "fa-fast-forward": "&#x25B6;|",
}


def animation_html(anim: Animation, *, alt: str, **options: Any) -> str:
    """An animation as self-contained HTML: ``anim.to_jshtml()`` without any web fetch.

    Matplotlib's player links an icon font from a CDN; this replaces the link
    and the icons by plain characters, so that the page works offline. The
    frames are PNG images at the figure's own dpi (not ``savefig.dpi``), so
    their size in pixels is the one chosen in :func:`animate_motion`. The
    frame's image carries ``alt`` as its text alternative.

    Parameters
    ----------
    anim
        A :class:`matplotlib.animation.Animation`, e.g. from :func:`animate_motion`.
    alt
        What the animation shows, in words (the frame image's alt text).
    **options
        Passed on to ``to_jshtml`` (e.g. ``default_mode="loop"``).

    Returns
    -------
    str
        HTML with the frames embedded.

    Raises
    ------
    ValueError
        If ``alt`` is not a description in words.

    Examples
    --------
    >>> from bikelib import benchmark
    >>> t = np.linspace(0.0, 0.1, 2)
    >>> anim = animate_motion(benchmark(), t, 0.1 * t, 0.2 * t, figsize=(3.5, 1.5), dpi=50)
    >>> html = animation_html(anim, alt="The bicycle from behind, leaning", default_mode="loop")
    >>> "font-awesome" in html, "&#x25B6;" in html  # no icon font, plain triangles
    (False, True)
    >>> 'alt="The bicycle from behind, leaning"' in html
    True
    """
    import html as html_text
    import re

    import matplotlib as mpl

    with mpl.rc_context({"savefig.dpi": "figure"}):
        jshtml = anim.to_jshtml(**options)
    if not isinstance(alt, str) or len(alt.split()) < 3:
        raise ArgumentError(f"alt = {alt!r}: say in words what the animation shows (at least three words)")
    html = re.sub(r"<link[^>]*font-awesome[^>]*>", "", jshtml)
    html = re.sub(r"<img id=", f'<img alt="{html_text.escape(alt)}" id=', html, count=1)
    return re.sub(
        r'<i class="fa (fa-[a-z-]+(?: fa-flip-horizontal)?)"></i>',
        lambda m: _CONTROL_SYMBOLS.get(m.group(1), "?"),
        html,
    )


def _angle_mark(
    ax: Axes,
    centre: np.ndarray,
    radius: float,
    start_deg: float,
    end_deg: float,
    label: str,
    color: str = "k",
    label_radius: float = 1.35,
    **text: Any,
) -> None:
    """An arc with an arrow head from ``start_deg`` to ``end_deg``, labelled at its middle.

    The label sits ``label_radius`` times the radius from the centre; ``text``
    passes alignment to :meth:`matplotlib.axes.Axes.text`.
    """
    from matplotlib.patches import FancyArrowPatch

    t = np.radians(np.linspace(start_deg, end_deg, 30))
    pts = centre + radius * np.c_[np.cos(t), np.sin(t)]
    ax.plot(pts[:-1, 0], pts[:-1, 1], color=color, lw=1)
    ax.add_patch(
        FancyArrowPatch(_xy(pts[-3]), _xy(pts[-1]), arrowstyle="-|>", mutation_scale=10, color=color, lw=1)
    )
    mid = np.radians(0.5 * (start_deg + end_deg))
    ax.text(
        *_xy(centre + label_radius * radius * np.array([np.cos(mid), np.sin(mid)])),
        label,
        color=color,
        **{"ha": "center", "va": "center", **text},
    )


def draw_coordinates(
    p: BenchmarkParameters,
    axes: Sequence[Axes] | np.ndarray | None = None,
    phi: float = 0.25,
    delta: float = 0.4,
    psi: float = 0.3,
) -> Sequence[Axes] | np.ndarray:
    r"""The coordinates of the Carvallo-Whipple model, in three views.

    Side view: the benchmark's axes (x forward, z down, y into the page) at
    the rear contact point P, and the steer angle :math:`\delta` about the
    steer axis. Rear view: the roll angle :math:`\phi` of the rear frame about
    the x axis, with the whole bicycle's centre of mass T. Top view: the rear
    contact point :math:`(x_P, y_P)` in the ground's axes, the yaw angle
    :math:`\psi` of the rear frame and the steer angle, whose effect on the
    ground is the front wheel's heading :math:`\delta\cos\lambda` (to first
    order). The angles are drawn exaggerated (``phi``, ``delta``, ``psi``
    [rad]) to be visible.

    Parameters
    ----------
    p
        The bicycle (its geometry sets the proportions).
    axes
        Three axes (side, rear, top); if ``None``, a new figure 7 in wide
        (the page's column): the side and the rear view above, the top view
        below.
    phi, delta, psi
        Roll, steer and yaw angles drawn [rad].

    Returns
    -------
    list of matplotlib.axes.Axes
        The three axes (``axes`` itself if given).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from bikelib import benchmark
    >>> axes = draw_coordinates(benchmark())
    >>> [ax.get_title() for ax in axes], float(axes[0].figure.get_figwidth())
    (['side view', 'from behind', 'from above'], 7.0)
    >>> import matplotlib.pyplot as plt
    >>> plt.close(axes[0].figure)
    """
    import matplotlib.pyplot as plt

    if axes is None:
        fig = plt.figure(figsize=(7.0, 6.6), layout="constrained")
        views = fig.subplot_mosaic(
            [["side", "rear"], ["top", "top"]], width_ratios=[1.75, 1.0], height_ratios=[1.25, 1.0]
        )
        axes = [views["side"], views["rear"], views["top"]]
    side, rear, top = axes
    geo = bicycle_geometry(p)
    arrow = {"arrowstyle": "-|>", "lw": 1.2, "color": "k", "shrinkA": 0, "shrinkB": 0}
    # -- side view: the bicycle, the axes at P, the steer rotation about the axis
    draw_bicycle(p, ax=side, annotate=False)
    legend = side.get_legend()
    if legend is not None:
        legend.remove()
    side.annotate("", (0.45, 0.0), (0.0, 0.0), arrowprops=arrow)
    side.annotate("", (0.0, -0.35), (0.0, 0.0), arrowprops=arrow)
    side.text(0.47, 0.02, "$x$", va="bottom")
    side.text(0.05, -0.35, "$z$", va="center")
    side.plot(0.0, 0.0, "ko", ms=4)
    side.text(-0.06, -0.04, "P", ha="right", va="top")
    u = geo["steer_dir"]
    centre = geo["axis_ground"] + (np.dot(geo["front_hub"] - geo["axis_ground"], u) + 0.62) * u
    ellipse_t = np.linspace(0.15, 1.85 * np.pi, 40)
    normal = np.array([u[1], -u[0]])
    ring = centre + 0.09 * np.outer(np.cos(ellipse_t), normal) + 0.025 * np.outer(np.sin(ellipse_t), u)
    side.plot(ring[:, 0], ring[:, 1], color="tab:orange", lw=1)
    side.annotate("", _xy(ring[-1]), _xy(ring[-3]), arrowprops={**arrow, "color": "tab:orange"})
    side.text(*_xy(centre + 0.13 * normal), r"$\delta$", color="tab:orange", va="center")
    side.set_xlim(-0.35, p.w + p.c + 0.35)
    side.set_ylim(-0.45, None)
    side.set_xlabel("x, forward [m]")
    side.set_title("side view")
    # -- rear view: roll about the x axis (x into the page, y to the right)
    h = geo["com_T"][1]  # height of the whole bicycle's centre of mass
    com = h * np.array([np.sin(phi), np.cos(phi)])
    rear.plot([-0.45, 0.65], [0, 0], color="k", lw=1)
    rear.plot([0, 1.25 * com[0]], [0, 1.25 * com[1]], color="tab:purple", lw=3)
    rear.plot([0, 0], [0, 1.2 * h], ":", color="0.5", lw=1)
    _com_marker(rear, com, "T", "tab:purple")
    rear.annotate("", _xy(com - [0, 0.35]), _xy(com), arrowprops=arrow)
    rear.text(com[0] + 0.04, com[1] - 0.3, "$m_T g$")
    _angle_mark(
        rear,
        np.zeros(2),
        0.45,
        90,
        90 - np.degrees(phi),
        r"$\phi$",
        label_radius=1.25,
        ha="left",
        va="bottom",
    )
    rear.annotate("", (0.4, 0.0), (0.0, 0.0), arrowprops=arrow)
    rear.text(0.42, 0.0, "$y$", va="center")
    rear.set_aspect("equal")
    rear.set_xlim(-0.45, 0.65)
    rear.set_ylim(-0.1, 1.25 * h + 0.05)
    rear.set_xlabel("y, to the right [m]")
    rear.set_ylabel("height [m]")
    rear.set_title("from behind")
    # -- top view: P in the ground's axes, yaw psi, steer on the ground delta cos(lam)
    heading = np.array([np.cos(psi), np.sin(psi)])
    P = np.array([0.35, 0.3])
    Q = P + p.w * heading
    top.annotate("", (2.1, 0.0), (0.0, 0.0), arrowprops=arrow)
    top.annotate("", (0.0, 0.85), (0.0, 0.0), arrowprops=arrow)
    top.text(2.12, 0.0, "$x$", va="center")
    top.text(0.0, 0.88, "$y$", ha="center", va="top")
    top.plot([P[0], P[0]], [0.0, P[1]], ":", color="0.5", lw=1)
    top.plot([0.0, P[0]], [P[1], P[1]], ":", color="0.5", lw=1)
    top.text(P[0], -0.03, "$x_P$", ha="center", va="bottom")
    top.text(-0.03, P[1], "$y_P$", ha="right", va="center")
    top.plot([P[0], Q[0]], [P[1], Q[1]], color="tab:purple", lw=3)
    top.plot(*np.c_[P - p.rR * heading, P + p.rR * heading], color="0.25", lw=5)
    front_heading = psi + delta * np.cos(p.lam)  # the front wheel's heading on the ground
    front = np.array([np.cos(front_heading), np.sin(front_heading)])
    top.plot(*np.c_[Q - p.rF * front, Q + p.rF * front], color="0.25", lw=5)
    top.plot(*np.c_[Q, Q + 0.6 * heading], ":", color="0.5", lw=1)
    top.plot(*np.c_[P, P + 0.6 * np.array([1.0, 0.0])], ":", color="0.5", lw=1)
    _angle_mark(top, P, 0.5, 0, np.degrees(psi), r"$\psi$", label_radius=1.12, ha="left")
    _angle_mark(
        top,
        Q,
        0.5,
        np.degrees(psi),
        np.degrees(front_heading),
        r"$\delta\cos\lambda$",
        color="tab:orange",
        label_radius=1.1,
        ha="left",
    )
    for pt, name in ((P, "P"), (Q, "Q")):
        top.plot(*pt, "ko", ms=4)
        top.text(pt[0] - 0.04, pt[1] + 0.05, name, ha="right", va="top")
    top.set_aspect("equal")
    top.set_xlim(-0.3, 2.45)
    top.set_ylim(-0.15, 1.0)
    top_view(top)  # y (to the right of the rider) points down the page seen from above
    top.set_xlabel("x [m]")
    top.set_ylabel("y, to the right [m]")
    top.set_title("from above")
    return axes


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
