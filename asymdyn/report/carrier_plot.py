"""Carrier pictures: displacement and rotation against time, flywheel rates (draws only)."""

from __future__ import annotations

import matplotlib.pyplot as plt

from asymdyn.report.figures import save_figure


def plot_carrier(ds, path, prescribed=None, title: str = ""):
    """Three panels from a forward run's dataset; `prescribed` (N, 6) is drawn dashed.

    Parameters
    ----------
    ds : xarray.Dataset
        A carrier forward run's dataset (:class:`~asymdyn.carrier.CarrierResponse`).
    path : path-like
        PNG file to write.
    prescribed : ndarray (N, 6), optional
        The prescribed q1, drawn dashed (inverse problem).
    title : str

    Returns
    -------
    Path
        The file written.
    """
    t = ds.time.values
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for i, a in enumerate(("x", "y", "z")):
        axes[0].plot(t, 1e3 * ds.position.values[:, i], label=a)
        if prescribed is not None:
            axes[0].plot(t, 1e3 * prescribed[:, i], "k--", lw=0.8)
    axes[0].set_ylabel("O1 in E0 (mm)")
    for i, a in enumerate(ds.angle.values):
        axes[1].plot(t, 1e3 * ds.angles.values[:, i], label=str(a))
        if prescribed is not None:
            axes[1].plot(t, 1e3 * prescribed[:, 3 + i], "k--", lw=0.8)
    axes[1].set_ylabel(f"angles, {ds.attrs['angles']} (mrad)")
    for s in range(ds.sizes["flywheel"]):
        axes[2].plot(t, ds.phi_rate.values[:, s], label=f"flywheel {s + 1}")
    axes[2].set_ylabel("spin rate (rad/s)")
    axes[2].set_xlabel("time (s)")
    for ax in axes:
        ax.legend(fontsize=7, ncol=3)
        ax.grid(True, lw=0.3)
    axes[0].set_title(title or "carrier motion" + (" (prescribed dashed)" if prescribed is not None else ""))
    fig.tight_layout()
    return save_figure(fig, path)
