"""Plot helpers: they draw what they are given and leave pyplot alone."""

import matplotlib
import matplotlib.pyplot as plt
import numpy as np

import bikelib
from bikelib.modes import track_modes
from bikelib.plotting import EigenvalueExplorerFigure, draw_bicycle, plot_eigenvalues_vs_speed, style

SPEEDS = np.linspace(0.0, 10.0, 101)


def explorer_state(p, speeds):
    """What the explorer shows of a bicycle: its tracked modes and stable range."""
    return track_modes(p, speeds), bikelib.stable_speed_range(p)


def test_explorer_figure_update_shows_the_new_bicycle():
    p = bikelib.benchmark()
    figures_before = plt.get_fignums()
    view = EigenvalueExplorerFigure(*explorer_state(p, SPEEDS), 5.0, "benchmark")
    assert plt.get_fignums() == figures_before  # no pyplot figure was created
    light = p.replace(mB=50.0)
    modes, rng = explorer_state(light, SPEEDS)
    view.update(modes, rng, 3.0, "light")
    for line, column in zip(view.ax_re.lines[:4], modes.eigenvalues.real.T):
        np.testing.assert_array_equal(line.get_ydata(), column)
    assert view.band.get_x() == rng.v_weave
    assert view.band.get_width() == rng.v_capsize - rng.v_weave
    assert view._title.get_text() == "light"
    # a bicycle with no stable speed: no band
    view.update(*explorer_state(p.replace(c=-0.08), SPEEDS), 3.0, "negative trail")
    assert view.band.get_width() == 0.0
    assert view.png()[:8] == b"\x89PNG\r\n\x1a\n"


def test_style_and_draw_bicycle_leave_global_state_alone():
    before = dict(matplotlib.rcParams)
    with style():
        fig, ax = plt.subplots()
        assert draw_bicycle(bikelib.benchmark(), ax=ax) is ax
    plt.close(fig)
    assert dict(matplotlib.rcParams) == before


def test_eigenvalue_plot_shades_a_band_that_never_ends():
    """A bicycle stable at every higher speed has v_capsize = inf: still shaded."""
    p = bikelib.benchmark()
    modes, _ = explorer_state(p, SPEEDS)
    fig, ax = plt.subplots()
    plot_eigenvalues_vs_speed(modes, "real", bikelib.StableSpeedRange(4.0, np.inf), ax=ax)
    (band,) = ax.patches
    assert band.get_x() == 4.0 and band.get_x() + band.get_width() == SPEEDS[-1]
    plt.close(fig)


def test_style_shows_figures_as_svg_in_ipython_and_restores_the_formats():
    """In a notebook the style shows figures as SVG (no ``%config`` cell), for its block only."""
    from IPython.core.interactiveshell import InteractiveShell
    from matplotlib.figure import Figure

    shell = InteractiveShell.instance()
    formatters = shell.display_formatter.formatters
    try:
        from IPython.core.pylabtools import select_figure_formats

        select_figure_formats(shell, {"png"})
        with style():
            fig = Figure()
            fig.add_subplot().plot([0, 1])
            data, _ = shell.display_formatter.format(fig)
        assert "image/svg+xml" in data and "image/png" not in data
        assert "<text" in data["image/svg+xml"]  # real text (svg.fonttype none), not paths
        data, _ = shell.display_formatter.format(fig)
        assert "image/png" in data and "image/svg+xml" not in data, "the formats before the block come back"
        assert Figure not in formatters["image/svg+xml"].type_printers
    finally:
        InteractiveShell.clear_instance()
