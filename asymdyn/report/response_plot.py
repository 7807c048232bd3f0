"""Response pictures: profiles under each side, wheel loads with Q0 and the limit, body
accelerations. Draws a :class:`asymdyn.vehicle.analysis.response.Response`, computes nothing."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure, FigureBase

from asymdyn.report.figures import draw_panels


def plot_response(response, path=None, *, fig: FigureBase | None = None) -> Figure:
    """Three panels: track profiles, wheel loads against time, body accelerations.

    Parameters
    ----------
    response : Response
        From :func:`asymdyn.simulate` with the figure's histories
        (``outputs=asymdyn.vehicle.outputs.FIGURE_OUTPUTS``, or ``"all"``).
    path : path-like, optional
        PNG file to write as well.
    fig : matplotlib.figure.Figure or matplotlib.figure.SubFigure, optional
        An empty figure (or subfigure) to fill with the three panels, one above the
        other. By default a new figure, closed once written to `path`.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn (the top-level one of a subfigure).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from asymdyn import preset, simulate
    >>> from asymdyn.vehicle.outputs import FIGURE_OUTPUTS
    >>> from asymdyn.vehicle.track.scenarios import builtin_scenario
    >>> r = simulate(preset("paper-9dof"), builtin_scenario("bump-left"), outputs=FIGURE_OUTPUTS)
    >>> fig = plt.figure(figsize=(10, 10), layout="constrained")
    >>> plot_response(r, fig=fig) is fig
    True
    >>> plt.close(fig)
    """
    return draw_panels(lambda f: _response(f, response), fig, path, figsize=(10, 10))


def _response(fig, response) -> None:
    ds = response.dataset
    sc = response.scenario
    a = response.assessment
    axes = fig.subplots(3, 1)
    s = np.linspace(float(ds.s_support.min()), float(ds.s_support.max()), 4000)
    ax = axes[0]
    ax.plot(s, 1e3 * sc.left.elevation(s), label="left (Y > 0)")
    ax.plot(s, 1e3 * sc.right.elevation(s), label="right (Y < 0)", ls="--")
    ax.set_xlabel("track position s (m)")
    ax.set_ylabel("profile z (mm)")
    ax.set_title(f"{ds.attrs['vehicle']} at {sc.speed * 3.6:.0f} km/h")
    ax.legend(fontsize=8)
    ax = axes[1]
    t = ds.time.values
    for j, name in enumerate(ds.wheel.values):
        (line,) = ax.plot(t, ds.wheel_load.values[:, j] / 1e3, lw=1, label=str(name))
        Q0 = float(ds.static_wheel_load.values[j])
        ax.axhline(Q0 / 1e3, color=line.get_color(), lw=0.5, ls=":")
    Qmin = min(w.static_load_n for w in a.wheels)
    ax.axhline((1 - a.limit) * Qmin / 1e3, color="red", lw=1.2, ls="--", label=f"dQ/Q0 = {a.limit:g} (lowest Q0)")
    ax.axhline(0, color="black", lw=0.8)
    verdict = "safe" if a.safe else ("CONTACT LOST" if a.contact_lost else "UNSAFE")
    ax.set_title(
        f"wheel loads: max dQ/Q0 = {a.max_unloading_ratio:.3f} at {a.critical.name} (limit {a.limit:g}): {verdict}"
    )
    ax.set_xlabel("time (s)")
    ax.set_ylabel("Q (kN)")
    ax.legend(fontsize=7, ncol=5)
    ax = axes[2]
    if ds.sizes["point"]:
        for p in ds.point.values:
            ax.plot(t, ds.point_acceleration.sel(point=p).values, lw=1, label=str(p))
        ax.set_ylabel("vertical acceleration (m/s^2)")
    else:
        for c in ds.coordinate.values:
            if str(c).endswith(".w"):
                ax.plot(t, ds.qdd.sel(coordinate=c).values, lw=1, label=str(c))
        ax.set_ylabel("heave acceleration (m/s^2)")
    ax.set_xlabel("time (s)")
    ax.set_title("body accelerations")
    ax.legend(fontsize=8)
