"""Mode-shape pictures: each mode drawn as the deformed plates and springs.

Plotting only draws results (:class:`asymdyn.vehicle.analysis.modal.Modes`); it computes
nothing but the picture's geometry.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure, FigureBase

from asymdyn.report.figures import draw_panels
from asymdyn.report.geometry import displacement, levels, outline
from asymdyn.vehicle.analysis.modal import Modes
from asymdyn.vehicle.assemble import System
from asymdyn.vehicle.model import GROUND


def plot_modes(modes: Modes, system: System, path=None, *, fig: FigureBase | None = None, columns: int = 3) -> Figure:
    """Draw every mode in 3D (undeformed grey, deformed in colour), a grid of panels.

    The vertical axis shows body levels (not to scale) with the mode displacement
    exaggerated; the title of each panel gives the frequency and the mode's name.

    Parameters
    ----------
    modes : Modes
    system : System
        The assembled vehicle (body outlines, spring points).
    path : path-like, optional
        PNG file to write as well.
    fig : matplotlib.figure.Figure or matplotlib.figure.SubFigure, optional
        An empty figure (or subfigure) to fill with the grid of 3D panels, one per
        mode, and the title. By default a new figure, closed once written to `path`.
    columns : int
        Panels per row.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn (the top-level one of a subfigure).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from asymdyn import assemble, modes, preset
    >>> system = assemble(preset("road-2axle"))
    >>> m = modes(system)
    >>> fig = plot_modes(m, system)
    >>> len(fig.axes) == len(m.omega)
    True
    >>> plt.close(fig)
    """
    rows = math.ceil(len(modes.omega) / columns)
    return draw_panels(
        lambda f: _modes(f, modes, system, rows, columns), fig, path, figsize=(5.2 * columns, 3.6 * rows), dpi=110
    )


def _modes(fig, modes: Modes, system: System, rows: int, columns: int) -> None:
    vehicle = system.vehicle
    level = levels(vehicle)
    outlines = {b.name: outline(vehicle, b) for b in vehicle.bodies}
    n = len(modes.omega)
    span = np.ptp(np.vstack(list(outlines.values())), axis=0)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i in range(n):
        ax = fig.add_subplot(rows, columns, i + 1, projection="3d")
        shape = modes.shapes[:, i]
        peak = max(np.abs(displacement(system, shape, b, outlines[b.name])).max() for b in vehicle.bodies) or 1.0
        scale = 0.35 / peak
        z = {}
        for bi, b in enumerate(vehicle.bodies):
            ring = outlines[b.name]
            base = level[b.name]
            ax.plot(ring[:, 0], ring[:, 1], np.full(len(ring), base), color="0.75", lw=0.8, ls="--")
            dz = base + scale * displacement(system, shape, b, ring)
            ax.plot(ring[:, 0], ring[:, 1], dz, color=colors[bi % len(colors)], lw=1.8, label=b.readable)
            z[b.name] = lambda p, b=b, base=base, scale=scale, shape=shape: (
                base + scale * displacement(system, shape, b, np.atleast_2d(p))[0]
            )
        for link in vehicle.springs:
            top = z[link.upper](link.at)
            bottom = 0.0 if link.lower == GROUND else z[link.lower](link.at)
            ax.plot([link.at[0]] * 2, [link.at[1]] * 2, [bottom, top], color="0.35", lw=0.9)
        ax.set_title(f"{i + 1}: {modes.frequencies_hz[i]:.3g} Hz, {modes.names[i]}", fontsize=9)
        ax.set_box_aspect((span[0], max(span[1], 0.25 * span[0]), 0.35 * span[0]))
        ax.set_zticks(range(max(level.values()) + 1))
        ax.set_xlabel("x (m)", fontsize=7)
        ax.set_ylabel("y (m)", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.view_init(elev=22, azim=-60)
        if i == 0:
            ax.legend(fontsize=6, loc="upper left")
    fig.suptitle(f"{vehicle.name}: natural modes (undeformed dashed)", fontsize=11)
