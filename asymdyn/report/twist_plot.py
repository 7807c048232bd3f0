"""The twist test drawn: each wheel's static and twisted load (draws only)."""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from asymdyn.report.figures import draw_one
from asymdyn.vehicle.analysis.twist import TwistTest


def plot_twist(result: TwistTest, path=None, *, ax: Axes | None = None) -> Figure:
    """Bars of the static and the twisted wheel loads, the unloading ratio above each.

    Parameters
    ----------
    result : TwistTest
        From :func:`asymdyn.vehicle.analysis.twist.twist_test`.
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
    >>> from asymdyn.vehicle.analysis.twist import twist_test
    >>> fig, (left, right) = plt.subplots(1, 2)
    >>> plot_twist(twist_test(preset("paper-9dof-asymmetric")), ax=right) is fig
    True
    >>> plt.close(fig)
    """
    return draw_one(lambda a: _twist(a, result), ax, path, figsize=(9, 4))


def _twist(ax, result: TwistTest) -> None:
    names = [w.name for w in result.wheels]
    x = np.arange(len(names))
    ax.bar(x - 0.2, [w.static_load_n / 1e3 for w in result.wheels], 0.4, label="level track")
    ax.bar(x + 0.2, [w.twisted_load_n / 1e3 for w in result.wheels], 0.4, label="twisted track (worst sign)")
    for i, w in enumerate(result.wheels):
        ax.annotate(f"{w.unloading_ratio:.2f}", (i + 0.2, w.twisted_load_n / 1e3), ha="center", va="bottom", fontsize=7)
    ax.set_xticks(x, names)
    ax.set_ylabel("wheel load (kN)")
    ax.set_title(result.describe(), fontsize=8)
    ax.legend(fontsize=8)
