"""FRF magnitude against frequency with the natural frequencies marked (draws only)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from asymdyn.report.figures import save_figure
from asymdyn.vehicle.analysis.frequency import ProfileFRF


def plot_frf(result: ProfileFRF, path: str | Path, title: str = "") -> Path:
    """|H| of each output from the left and right profile, log-log, natural frequencies dotted.

    Parameters
    ----------
    result : ProfileFRF
        From :func:`asymdyn.vehicle.analysis.frequency.profile_response`.
    path : path-like
        PNG file.
    title : str

    Returns
    -------
    Path
    """
    f_hz, H, names, units, natural_hz = (
        result.frequencies_hz,
        result.H,
        result.outputs,
        result.units,
        result.natural_frequencies_hz,
    )
    n_out = H.shape[1]
    fig, axes = plt.subplots(n_out, 1, figsize=(9, 2.6 * n_out), sharex=True, squeeze=False)
    for i, ax in enumerate(axes[:, 0]):
        ax.loglog(f_hz, np.abs(H[:, i, 0]), label="from left profile")
        ax.loglog(f_hz, np.abs(H[:, i, 1]), ls="--", label="from right profile")
        for fn in natural_hz:
            ax.axvline(fn, color="0.6", lw=0.6, ls=":")
        ax.set_ylabel(f"|{names[i]}| / z\n({units[i]}/m)", fontsize=8)
        ax.grid(True, which="both", lw=0.3)
    axes[0, 0].legend(fontsize=8)
    axes[0, 0].set_title(title or "frequency response (natural frequencies dotted)")
    axes[-1, 0].set_xlabel("frequency (Hz)")
    fig.tight_layout()
    return save_figure(fig, path, dpi=100)
