"""The bicycle drawn to scale: a side view from its parameters, and its pose from behind and above.

The points come from :func:`bikelib.geometry.bicycle_geometry`; nothing is
computed here that the geometry does not give.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..geometry import bicycle_geometry
from ..i18n import translate as _  # the gettext convention: _("...") marks a message
from ..parameters import BenchmarkParameters
from .theme import new_axes, top_view

if TYPE_CHECKING:  # for the hints only: importing bikelib.plotting does not load matplotlib
    from matplotlib.axes import Axes

__all__ = [
    "draw_bicycle",
    "draw_pose",
    "point_xy",
    "com_marker",
]


def point_xy(point: np.ndarray) -> tuple[float, float]:
    """A point ``(2,)`` as the pair of floats that matplotlib's patches and annotations take.

    Parameters
    ----------
    point
        A point of the side view or of a top view, ``(x, y)`` [m].

    Returns
    -------
    tuple of float
        ``(x, y)`` as Python floats [m].

    Examples
    --------
    >>> import numpy as np
    >>> point_xy(np.array([0.5, -0.25]))
    (0.5, -0.25)
    """
    return float(point[0]), float(point[1])


def com_marker(
    ax: Axes, xy: np.ndarray, label: str, color: str, offset: tuple[float, float] = (8, 6)
) -> None:
    """Mark a centre of mass with the quartered-disc symbol, labelled ``offset`` points away.

    Parameters
    ----------
    ax
        Axes at equal scale, in metres.
    xy
        The centre of mass ``(x, y)`` [m].
    label
        Its label, for example ``"B"`` for the rear frame.
    color
        The colour of the symbol and of the label.
    offset
        Where the label sits from the centre [points]; its sign sets the
        alignment, so the label grows away from the symbol.

    Returns
    -------
    None
        The symbol (four wedges) and its label are added to ``ax``.

    Examples
    --------
    >>> import numpy as np
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> com_marker(ax, np.array([0.3, 0.9]), "B", "tab:purple")
    >>> len(ax.patches), ax.texts[0].get_text()
    (4, 'B')
    """
    from matplotlib.patches import Wedge

    r = 0.035
    for k in range(4):
        ax.add_patch(
            Wedge(
                point_xy(xy),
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
        point_xy(xy),
        xytext=offset,
        textcoords="offset points",
        color=color,
        ha="left" if offset[0] >= 0 else "right",
        va="bottom" if offset[1] >= 0 else "top",
    )


def draw_bicycle(
    p: BenchmarkParameters, ax: Axes | None = None, annotate: bool = True, language: str | None = None
) -> Axes:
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

    language
        The language of the figure's words (:func:`bikelib.i18n.language`: by
        default ``$BIKELIB_LANGUAGE``, or English).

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

    ax = new_axes(ax)
    geo = bicycle_geometry(p)
    for hub, r in ((geo["rear_hub"], p.rR), (geo["front_hub"], p.rF)):
        ax.add_patch(Circle(point_xy(hub), r, fill=False, lw=2, color="0.25"))
        ax.plot(*hub, "o", color="0.25", ms=3)
    # steer axis (dash-dot) from the ground to above the fork
    axis = np.array([geo["axis_ground"], geo["axis_top"]])
    ax.plot(axis[:, 0], axis[:, 1], "-.", color="0.5", lw=1, label=_("steer axis", language))
    # the fork: from the front hub to the steer axis, then up the axis
    u = geo["steer_dir"]
    along = np.dot(geo["front_hub"] - geo["axis_ground"], u)
    foot = geo["axis_ground"] + along * u
    head_bottom = geo["axis_ground"] + (along + 0.25) * u
    head_top = geo["axis_ground"] + (along + 0.45) * u
    fork = np.array([geo["front_hub"], foot, head_top])
    ax.plot(fork[:, 0], fork[:, 1], color="tab:orange", lw=3, label=_("front frame H", language))
    frame = np.array([geo["rear_hub"], head_bottom, geo["com_B"], geo["rear_hub"]])
    ax.plot(frame[:, 0], frame[:, 1], color="tab:purple", lw=3, label=_("rear frame B", language))
    ax.plot([-0.15, p.w + p.c + 0.3], [0, 0], color="k", lw=1)
    com_marker(ax, geo["com_B"], "B", "tab:purple", offset=(-8, 4))
    com_marker(ax, geo["com_H"], "H", "tab:orange", offset=(8, 4))
    # the wheels' labels below their hubs, clear of the frame and the fork
    com_marker(ax, geo["rear_hub"], "R", "0.25", offset=(-6, -8))
    com_marker(ax, geo["front_hub"], "F", "0.25", offset=(8, -8))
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
        ax.add_patch(
            Arc(point_xy(geo["axis_ground"]), 0.8, 0.8, theta1=90, theta2=90 + np.degrees(p.lam), lw=1)
        )
        mid = np.pi / 2 + p.lam / 2  # label between the vertical and the steer axis
        ax.text(
            *point_xy(geo["axis_ground"] + 0.5 * np.array([np.cos(mid), np.sin(mid)])),
            r"$\lambda$",
            ha="center",
            va="center",
        )
    ax.set_aspect("equal")
    ax.set_xlabel(_("x, forward from the rear contact [m]", language))
    ax.set_ylabel(_("height [m]", language))
    ax.set_xlim(-0.5, p.w + p.c + 0.5)
    ax.set_ylim(-0.25, max(-p.zB, geo["axis_top"][1]) + 0.25)
    ax.legend(loc="upper right")
    return ax


def draw_pose(
    p: BenchmarkParameters,
    phi: float,
    delta: float,
    axes: Sequence[Axes] | np.ndarray,
    language: str | None = None,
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

    language
        The language of the figure's words (:func:`bikelib.i18n.language`: by
        default ``$BIKELIB_LANGUAGE``, or English).

    Returns
    -------
    sequence of matplotlib.axes.Axes
        ``axes`` itself; the top view is a :func:`~bikelib.plotting.theme.top_view` (y down the page).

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
    rear.set_title(_("from behind: roll", language))
    rear.set_xlabel(_("lateral [m]", language))
    rear.set_ylabel(_("height [m]", language))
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
    top.set_title(_("from above: steer", language))
    top.set_xlabel(_("forward [m]", language))
    top.set_ylabel(_("lateral [m]", language))
    return axes
