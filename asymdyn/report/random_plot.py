"""The wheel loads' spectra on random track (draws only)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt

from asymdyn.report.figures import save_figure
from asymdyn.vehicle.analysis.spectral import RandomTrackStatistics


def plot_random(stats: RandomTrackStatistics, path: str | Path) -> Path:
    """The one-sided PSD of every wheel's dynamic load, sigma in the legend.

    Parameters
    ----------
    stats : RandomTrackStatistics
    path : path-like
        PNG file to write.

    Returns
    -------
    Path
        The file written.
    """
    assert stats.frequencies_hz is not None and stats.psd is not None
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for j, w in enumerate(stats.wheels):
        ax.loglog(stats.frequencies_hz, stats.psd[:, j], lw=1, label=f"{w.name}: sigma {w.sigma_n / 1e3:.2f} kN")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("PSD of Q - Q0 (N^2/Hz)")
    ax.set_title(stats.describe(), fontsize=7)
    ax.legend(fontsize=7, ncol=2)
    ax.grid(True, which="both", lw=0.3)
    return save_figure(fig, path)
