"""The wheel loads' spectra on random track (draws only)."""

from __future__ import annotations

from matplotlib.axes import Axes
from matplotlib.figure import Figure

from asymdyn.report.figures import draw_one
from asymdyn.vehicle.analysis.spectral import RandomTrackStatistics


def plot_random(stats: RandomTrackStatistics, path=None, *, ax: Axes | None = None) -> Figure:
    """The one-sided PSD of every wheel's dynamic load, sigma in the legend.

    Parameters
    ----------
    stats : RandomTrackStatistics
        From :func:`asymdyn.vehicle.analysis.spectral.wheel_load_statistics` (with its spectra).
    path : path-like, optional
        PNG file to write as well.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into (your own figure). By default a new figure, closed once
        written to `path`.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn (that of `ax` when given).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from asymdyn import preset, scenario_from_dict
    >>> from asymdyn.vehicle.analysis.spectral import wheel_load_statistics
    >>> track = scenario_from_dict({"speed": "160 km/h", "left": {"shape": "ore-b176", "level": "high"}})
    >>> fig = plot_random(wheel_load_statistics(preset("paper-9dof"), track))
    >>> fig.axes[0].get_xscale()
    'log'
    >>> plt.close(fig)
    """
    f_hz, psd = stats.frequencies_hz, stats.psd
    assert f_hz is not None and psd is not None
    return draw_one(lambda a: _random(a, stats, f_hz, psd), ax, path, figsize=(9, 4.5), tight=False)


def _random(ax, stats: RandomTrackStatistics, f_hz, psd) -> None:
    for j, w in enumerate(stats.wheels):
        ax.loglog(f_hz, psd[:, j], lw=1, label=f"{w.name}: sigma {w.sigma_n / 1e3:.2f} kN")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("PSD of Q - Q0 (N^2/Hz)")
    ax.set_title(stats.describe(), fontsize=7)
    ax.legend(fontsize=7, ncol=2)
    ax.grid(True, which="both", lw=0.3)
