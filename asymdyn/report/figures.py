"""The plots' common frame (python-control's ``*_plot`` manner): draw into the axes or
the figure the user gives, or into a new figure; write the PNG when a path is given
(atomically, so an interrupted run never leaves half a PNG) and then close a figure the
plot made itself (a command line leaks none); return the figure."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from matplotlib.axes import Axes
from matplotlib.figure import Figure, FigureBase

from asymdyn.io import write_atomic


def save_figure(fig, path, dpi: int = 100, close: bool = True) -> Path:
    """Write a matplotlib figure to `path` (through a temporary file), then close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : path-like
        PNG file to write.
    dpi : int
    close : bool
        Close the figure after writing (False: a figure that is the user's stays open).

    Returns
    -------
    Path
        The file written.
    """
    import matplotlib.pyplot as plt

    try:
        return write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=dpi))
    finally:
        if close:
            plt.close(fig)


def root_figure(artist: Any) -> Figure:
    """The top-level figure of axes, a subfigure or a figure (the one to save or show).

    Parameters
    ----------
    artist : matplotlib.axes.Axes or matplotlib.figure.FigureBase

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> fig = Figure()
    >>> root_figure(fig.subfigures(1, 2)[0].subplots()) is fig
    True
    """
    fig = artist
    while not isinstance(fig, Figure):  # axes -> (sub)figure -> ... -> the figure
        fig = fig.figure
    return fig


def draw_one(
    draw: Callable[[Axes], object],
    ax: Axes | None,
    path,
    figsize: tuple[float, float],
    dpi: int = 100,
    tight: bool = True,
) -> Figure:
    """Run a one-panel drawing into `ax`, or into new axes of a new figure; save; return the figure.

    A new figure is laid out (``tight_layout``, when `tight`) and, once written to
    `path`, closed; given axes leave their figure's layout to its owner and stay open.

    Parameters
    ----------
    draw : callable
        ``draw(ax)`` draws the plot.
    ax : matplotlib.axes.Axes or None
        Where to draw; None makes a figure of `figsize`.
    path : path-like or None
        PNG file to write (the whole figure of `ax`), or None.
    figsize : (float, float)
        Of a new figure, inches.
    dpi : int
        Of the PNG.
    tight : bool
        Lay a new figure out with ``tight_layout``.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn (closed when made here and written).
    """
    import matplotlib.pyplot as plt

    created = ax is None
    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    else:
        fig = root_figure(ax)
    try:
        draw(ax)
        if created and tight:
            fig.tight_layout()
        if path is not None:
            save_figure(fig, path, dpi=dpi, close=created)
    except BaseException:
        if created:
            plt.close(fig)
        raise
    return fig


def draw_panels(
    draw: Callable[[FigureBase], object],
    fig: FigureBase | None,
    path,
    figsize: tuple[float, float],
    dpi: int = 100,
) -> Figure:
    """Run a drawing of several panels into `fig`, or into a new figure; save; return the figure.

    `draw` adds its panels to the figure (``fig.subplots``, ``fig.add_subplot``): a
    given figure (or subfigure) should be empty. The result is laid out with
    ``tight_layout`` unless the figure given is a subfigure or has a layout engine of
    its own (``layout="constrained"``). A new figure, once written to `path`, is closed;
    a given one stays open.

    Parameters
    ----------
    draw : callable
        ``draw(fig)`` adds the panels and draws them.
    fig : matplotlib.figure.Figure or matplotlib.figure.SubFigure or None
        Where to draw; None makes a figure of `figsize`.
    path : path-like or None
        PNG file to write (the whole figure), or None.
    figsize : (float, float)
        Of a new figure, inches.
    dpi : int
        Of the PNG.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn, the top-level one of a subfigure (closed when made here and written).
    """
    import matplotlib.pyplot as plt

    created = fig is None
    if fig is None:
        fig = plt.figure(figsize=figsize)
    root = root_figure(fig)
    try:
        draw(fig)
        if isinstance(fig, Figure) and (created or fig.get_layout_engine() is None):
            fig.tight_layout()
        if path is not None:
            save_figure(root, path, dpi=dpi, close=created)
    except BaseException:
        if created:
            plt.close(root)
        raise
    return root
