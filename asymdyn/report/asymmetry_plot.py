"""Pictures of permissible asymmetry: the worst unloading ratio across one parameter's
range, small multiples of several ranges, and the safe region of a two-parameter map.
Draw results only (matplotlib; their interactive twins are in
:mod:`asymdyn.report.interactive`)."""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure, FigureBase

from asymdyn.report.figures import draw_one, draw_panels


def plot_range(result, path=None, *, ax: Axes | None = None) -> Figure:
    """Worst dQ/Q0 against the parameter, the limit, the current value, the permissible ends.

    Parameters
    ----------
    result : PermissibleRange
        From :func:`asymdyn.vehicle.search.asymmetry.permissible_range`.
    path : path-like, optional
        PNG file to write as well.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into (your own figure; its layout is left to you). By default a
        new figure, closed once written to `path`.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn (that of `ax` when given).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from asymdyn import preset
    >>> from asymdyn.vehicle.search.asymmetry import ParameterSpace, permissible_range
    >>> from asymdyn.vehicle.track.scenarios import builtin_scenario
    >>> space = ParameterSpace(preset("paper-9dof-asymmetric"), builtin_scenario("bump-left"))
    >>> result = permissible_range(space, "bodies.body.cog.y", -0.6, 0.6, points=5)
    >>> fig, ax = plt.subplots()
    >>> plot_range(result, ax=ax) is fig
    True
    >>> plt.close(fig)
    """
    return draw_one(lambda a: _range(a, result), ax, path, figsize=(7, 4))


def _range(ax, result) -> None:
    x = result.scan.values[:, 0]
    y = result.scan.worst_ratio
    ax.plot(x, y, "o-", ms=3, label="max dQ/Q0 over all wheels")
    ax.axhline(result.limit, color="red", ls="--", label=f"limit {result.limit:g}")
    ax.axvline(result.value, color="black", lw=1, label=f"current {result.value:g}")
    lo, hi = result.permissible
    left = lo if lo is not None else result.range[0]
    right = hi if hi is not None else result.range[1]
    ax.axvspan(left, right, color="green", alpha=0.12, label="permissible")
    ax.set_xlabel(result.param)
    ax.set_ylabel("max dQ/Q0")
    ax.set_title(f"permissible {result.param}: [{_fmt(lo)}, {_fmt(hi)}]")
    ax.legend(fontsize=8)


def _fmt(v):
    return "whole range" if v is None else f"{v:.4g}"


def plot_map(result, path=None, *, ax: Axes | None = None) -> Figure:
    """Filled contours of the worst dQ/Q0 over two parameters; the limit contour bounds the safe region.

    The colour bar takes its room from the axes drawn into.

    Parameters
    ----------
    result : AsymmetryMap
        From :func:`asymdyn.vehicle.search.asymmetry.asymmetry_map`.
    path : path-like, optional
        PNG file to write as well.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into (your own figure; its layout is left to you). By default a
        new figure, closed once written to `path`.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn (that of `ax` when given).

    Examples
    --------
    A map takes a sweep of many variants, so in prose: ``fig = plot_map(amap)`` returns
    the open figure, ``plot_map(amap, "map.png")`` writes it and closes it, and
    ``plot_map(amap, ax=axes[1])`` draws into a panel of your own figure.
    """
    return draw_one(lambda a: _map(a, result), ax, path, figsize=(7, 5.5))


def _map(ax, result) -> None:
    label = f"max {result.label}"
    values, limit = result.worst_ratio, result.limit
    if result.label != "dQ/Q0":  # a rate spanning decades (random track): drawn as its log10
        values, limit = np.log10(np.maximum(values, 1e-300)), np.log10(limit)
        label = f"log10 {label}"
    R = np.ma.masked_invalid(values)
    cs = ax.contourf(result.a, result.b, R, levels=20, cmap="viridis")
    ax.figure.colorbar(cs, ax=ax, label=label)
    if np.nanmin(values) < limit < np.nanmax(values):
        ax.contour(result.a, result.b, R, levels=[limit], colors="red", linewidths=2)
    ax.plot(*result.current, "w*", ms=14, mec="black", label="current vehicle")
    if result.contact_lost.any():
        A, B = np.meshgrid(result.a, result.b)
        ax.plot(A[result.contact_lost], B[result.contact_lost], "rx", ms=4, label="contact lost")
    ax.set_xlabel(result.params[0])
    ax.set_ylabel(result.params[1])
    ax.set_title(f"safe region: max {result.label} <= {result.limit:g} (red contour)", fontsize=9)
    ax.legend(fontsize=8, loc="upper right")


def plot_ranges(results, path=None, *, fig: FigureBase | None = None) -> Figure:
    """Small multiples: worst dQ/Q0 across each asymmetry's range, three to a row.

    Parameters
    ----------
    results : sequence of PermissibleRange
    path : path-like, optional
        PNG file to write as well.
    fig : matplotlib.figure.Figure or matplotlib.figure.SubFigure, optional
        An empty figure (or subfigure) to fill with the panels, one per range. By
        default a new figure, closed once written to `path`.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn (the top-level one of a subfigure).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from asymdyn import preset
    >>> from asymdyn.vehicle.search.asymmetry import ParameterSpace, permissible_range
    >>> from asymdyn.vehicle.track.scenarios import builtin_scenario
    >>> space = ParameterSpace(preset("paper-9dof-asymmetric"), builtin_scenario("bump-left"))
    >>> result = permissible_range(space, "bodies.body.cog.y", -0.6, 0.6, points=5)
    >>> fig = plot_ranges([result])
    >>> len(fig.axes)  # one panel shown, two hidden of the row
    3
    >>> plt.close(fig)
    """
    n = len(results)
    cols = 3
    rows = -(-n // cols)
    return draw_panels(lambda f: _ranges(f, results, rows, cols), fig, path, figsize=(13, 3.3 * rows), dpi=90)


def _ranges(fig, results, rows: int, cols: int) -> None:
    axes = fig.subplots(rows, cols, squeeze=False)
    for ax, r in zip(axes.ravel(), results):
        x, y = r.scan.values[:, 0], r.scan.worst_ratio
        ax.plot(x, y, ".-", ms=3)
        ax.axhline(r.limit, color="red", ls="--", lw=1)
        ax.axvline(r.value, color="black", lw=1)
        lo, hi = r.permissible
        ax.axvspan(
            lo if lo is not None else r.range[0], hi if hi is not None else r.range[1], color="green", alpha=0.12
        )
        ax.set_title(r.param, fontsize=9)
        ax.set_ylabel(f"max {r.label}", fontsize=8)
        if r.label != "dQ/Q0":  # a rate spanning decades (random track)
            ax.set_yscale("log")
        ax.tick_params(labelsize=7)
    for ax in axes.ravel()[len(results) :]:
        ax.set_visible(False)
