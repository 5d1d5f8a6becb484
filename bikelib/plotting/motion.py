"""Figures of motion: a manoeuvre's path and inputs, and an animation of the bicycle.

:func:`animation_html` turns a matplotlib animation into HTML that works
offline, with plain characters for its buttons.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import ArgumentError
from ..i18n import translate as _  # the gettext convention: _("...") marks a message
from ..parameters import BenchmarkParameters
from .bicycle import draw_pose
from .theme import STYLE, style, top_view

if TYPE_CHECKING:  # for the hints only: importing bikelib.plotting does not load matplotlib
    from matplotlib.animation import Animation, FuncAnimation
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.typing import ColorType

__all__ = [
    "plot_manoeuvre",
    "animate_motion",
    "animation_html",
]


def plot_manoeuvre(
    t: np.ndarray,
    x: np.ndarray,
    u: np.ndarray,
    v: float,
    axes: Sequence[Axes] | np.ndarray | None = None,
    label: str | None = None,
    reference: np.ndarray | None = None,
    color: ColorType | np.ndarray | None = None,
    language: str | None = None,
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

    language
        The language of the figure's words (:func:`bikelib.i18n.language`: by
        default ``$BIKELIB_LANGUAGE``, or English).

    Returns
    -------
    numpy.ndarray
        The four axes. The bird's-eye view (the fourth) is a
        :func:`~bikelib.plotting.theme.top_view`: y, to the rider's right, points down the page.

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
    from ..simulation import PATH_STATE

    if axes is None:
        import matplotlib.pyplot as plt

        _fig, axes = plt.subplots(2, 2, figsize=(7.0, 5.5), constrained_layout=True)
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
        axes,
        (
            _("roll angle [deg]", language),
            _("steer angle [deg]", language),
            _("steer torque [N m]", language),
            _("y, to the right [m]", language),
        ),
    ):
        ax.set_ylabel(ylabel)
    for ax in axes[:3]:
        ax.set_xlabel(_("time [s]", language))
    axes[3].set_xlabel(_("x, forward [m]", language))
    axes[3].set_title(_("from above", language), fontsize=STYLE["axes.titlesize"])
    if label is not None:
        fig = axes[0].figure
        for old in list(fig.legends):
            old.remove()
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside lower center", ncols=min(len(labels), 4))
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
    """An animation of the bicycle following roll and steer histories (see :func:`~bikelib.plotting.bicycle.draw_pose`).

    Every frame is drawn in the book style (:func:`~bikelib.plotting.theme.style`). The new figure is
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
