"""Illustrations drawn once, by one chapter each: not part of :mod:`bikelib.plotting`'s API.

They are kept here, documented and tested, so that a chapter's notebook stays
thin; they change with the chapter that draws them, and
:mod:`bikelib.plotting` does not export them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..geometry import bicycle_geometry
from ..i18n import translate as _  # the gettext convention: _("...") marks a message
from ..parameters import BenchmarkParameters
from .bicycle import com_marker, draw_bicycle, point_xy
from .theme import top_view

if TYPE_CHECKING:  # for the hints only: importing bikelib.plotting does not load matplotlib
    from matplotlib.axes import Axes

__all__ = [
    "draw_coordinates",
]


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
        FancyArrowPatch(
            point_xy(pts[-3]), point_xy(pts[-1]), arrowstyle="-|>", mutation_scale=10, color=color, lw=1
        )
    )
    mid = np.radians(0.5 * (start_deg + end_deg))
    ax.text(
        *point_xy(centre + label_radius * radius * np.array([np.cos(mid), np.sin(mid)])),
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
    language: str | None = None,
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

    language
        The language of the figure's words (:func:`bikelib.i18n.language`: by
        default ``$BIKELIB_LANGUAGE``, or English).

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
    side.annotate("", point_xy(ring[-1]), point_xy(ring[-3]), arrowprops={**arrow, "color": "tab:orange"})
    side.text(*point_xy(centre + 0.13 * normal), r"$\delta$", color="tab:orange", va="center")
    side.set_xlim(-0.35, p.w + p.c + 0.35)
    side.set_ylim(-0.45, None)
    side.set_xlabel(_("x, forward [m]", language))
    side.set_title(_("side view", language))
    # -- rear view: roll about the x axis (x into the page, y to the right)
    h = geo["com_T"][1]  # height of the whole bicycle's centre of mass
    com = h * np.array([np.sin(phi), np.cos(phi)])
    rear.plot([-0.45, 0.65], [0, 0], color="k", lw=1)
    rear.plot([0, 1.25 * com[0]], [0, 1.25 * com[1]], color="tab:purple", lw=3)
    rear.plot([0, 0], [0, 1.2 * h], ":", color="0.5", lw=1)
    com_marker(rear, com, "T", "tab:purple")
    rear.annotate("", point_xy(com - [0, 0.35]), point_xy(com), arrowprops=arrow)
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
    rear.set_xlabel(_("y, to the right [m]", language))
    rear.set_ylabel(_("height [m]", language))
    rear.set_title(_("from behind", language))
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
    top.set_ylabel(_("y, to the right [m]", language))
    top.set_title(_("from above", language))
    return axes
