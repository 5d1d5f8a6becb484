"""Figures of the book: its style, the bicycle drawn to scale, eigenvalues and motion.

Plot helpers take ``ax=None`` (a new figure then), return the axes, never call
``plt.show()`` and do not change matplotlib's global state: the book style is
applied only inside ``with bikelib.plotting.style():``.

The package has one module per kind of figure, and this namespace exports them all:

- :mod:`bikelib.plotting.theme`: the style, the modes' colours and line styles,
  the top-view convention;
- :mod:`bikelib.plotting.bicycle`: the bicycle to scale, and its pose;
- :mod:`bikelib.plotting.eigenvalues`: eigenvalues against speed, stability maps,
  mode shapes, the notebook explorer's figure;
- :mod:`bikelib.plotting.motion`: manoeuvres and animations.

:mod:`bikelib.plotting.illustrations` holds diagrams that one chapter draws
once; they are not exported here.
"""

from .bicycle import draw_bicycle, draw_pose
from .eigenvalues import (
    EigenvalueExplorerFigure,
    plot_eigenvalues_vs_speed,
    plot_mode_shapes,
    plot_stability_map,
)
from .motion import animate_motion, animation_html, plot_manoeuvre
from .theme import MODE_COLORS, MODE_STYLES, SPEED_STYLES, STYLE, style, top_view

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
    "EigenvalueExplorerFigure",
]
