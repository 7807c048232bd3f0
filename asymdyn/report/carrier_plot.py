"""Carrier pictures: displacement and rotation against time, flywheel rates (draws only)."""

from __future__ import annotations

from matplotlib.figure import Figure, FigureBase

from asymdyn.report.figures import draw_panels


def plot_carrier(ds, path=None, *, fig: FigureBase | None = None, prescribed=None, title: str = "") -> Figure:
    """Three panels from a forward run's dataset; `prescribed` (N, 6) is drawn dashed.

    Parameters
    ----------
    ds : xarray.Dataset
        A carrier forward run's dataset (:class:`~asymdyn.carrier.CarrierResponse`).
    path : path-like, optional
        PNG file to write as well.
    fig : matplotlib.figure.Figure or matplotlib.figure.SubFigure, optional
        An empty figure (or subfigure) to fill with the three panels (displacement,
        angles, flywheel rates; one time axis). By default a new figure, closed once
        written to `path`.
    prescribed : ndarray (N, 6), optional
        The prescribed q1, drawn dashed (inverse problem).
    title : str
        Of the top panel (default: "carrier motion").

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn (the top-level one of a subfigure).

    Examples
    --------
    A run needs a carrier file, so in prose: ``fig = plot_carrier(run.dataset)`` returns
    the open figure of a :class:`~asymdyn.carrier.CarrierResponse` ``run``;
    ``plot_carrier(run.dataset, "carrier.png")`` writes it and closes it;
    ``plot_carrier(run.dataset, fig=subfigs[0])`` fills a subfigure of your own.
    """
    return draw_panels(lambda f: _carrier(f, ds, prescribed, title), fig, path, figsize=(9, 8))


def _carrier(fig, ds, prescribed, title: str) -> None:
    t = ds.time.values
    axes = fig.subplots(3, 1, sharex=True)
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
