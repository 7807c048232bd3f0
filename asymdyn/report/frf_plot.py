"""FRF magnitude against frequency with the natural frequencies marked (draws only)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure, FigureBase

from asymdyn.report.figures import draw_panels
from asymdyn.vehicle.analysis.frequency import ProfileFRF


def plot_frf(result: ProfileFRF, path=None, *, fig: FigureBase | None = None, title: str = "") -> Figure:
    """|H| of each output from the left and right profile, log-log, natural frequencies dotted.

    Parameters
    ----------
    result : ProfileFRF
        From :func:`asymdyn.vehicle.analysis.frequency.profile_response`.
    path : path-like, optional
        PNG file to write as well.
    fig : matplotlib.figure.Figure or matplotlib.figure.SubFigure, optional
        An empty figure (or subfigure) to fill with the panels, one per output, over
        one frequency axis. By default a new figure, closed once written to `path`.
    title : str
        Of the top panel.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn (the top-level one of a subfigure).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from asymdyn import assemble, preset
    >>> from asymdyn.vehicle.analysis.frequency import profile_response
    >>> frf = profile_response(assemble(preset("paper-9dof")), 30.0, names=("body.w",), points=50)
    >>> fig = plot_frf(frf)
    >>> len(fig.axes)
    1
    >>> plt.close(fig)
    """
    return draw_panels(lambda f: _frf(f, result, title), fig, path, figsize=(9, 2.6 * result.H.shape[1]))


def _frf(fig, result: ProfileFRF, title: str) -> None:
    f_hz, H, names, units, natural_hz = (
        result.frequencies_hz,
        result.H,
        result.outputs,
        result.units,
        result.natural_frequencies_hz,
    )
    n_out = H.shape[1]
    axes = fig.subplots(n_out, 1, sharex=True, squeeze=False)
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
