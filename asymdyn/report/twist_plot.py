"""The twist test drawn: each wheel's static and twisted load (draws only)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from asymdyn.report.figures import save_figure
from asymdyn.vehicle.analysis.twist import TwistTest


def plot_twist(result: TwistTest, path: str | Path) -> Path:
    """Bars of the static and the twisted wheel loads, the unloading ratio above each.

    Parameters
    ----------
    result : TwistTest
    path : path-like
        PNG file to write.

    Returns
    -------
    Path
        The file written.
    """
    names = [w.name for w in result.wheels]
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.bar(x - 0.2, [w.static_load_n / 1e3 for w in result.wheels], 0.4, label="level track")
    ax.bar(x + 0.2, [w.twisted_load_n / 1e3 for w in result.wheels], 0.4, label="twisted track (worst sign)")
    for i, w in enumerate(result.wheels):
        ax.annotate(f"{w.unloading_ratio:.2f}", (i + 0.2, w.twisted_load_n / 1e3), ha="center", va="bottom", fontsize=7)
    ax.set_xticks(x, names)
    ax.set_ylabel("wheel load (kN)")
    ax.set_title(result.describe(), fontsize=8)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return save_figure(fig, path, dpi=100)
