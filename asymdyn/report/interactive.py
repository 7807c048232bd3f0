"""Interactive figures of the report (plotly): animated 3D mode shapes, wheel loads with
hover values, the permissible ranges and the asymmetry map. Draw results only.

The report embeds plotly's JavaScript once (:func:`plotly_js`), so the file stays
self-contained and works offline; each figure is a ``<div>`` (:func:`figure_div`).
"""

from __future__ import annotations

import numpy as np

from asymdyn.report.geometry import displacement, levels, outline
from asymdyn.vehicle.model import GROUND

MODE_FRAMES = 24  # frames per period of a mode's animation
FRAME_MS = 60  # one frame's duration when playing, ms
CONFIG = {"displaylogo": False, "responsive": True}  # no link out of the page


def plotly_js() -> str:
    """plotly.js itself, to embed once in a ``<script>`` (no CDN: the report works offline).

    Returns
    -------
    str

    Examples
    --------
    >>> len(plotly_js()) > 1_000_000
    True
    """
    from plotly.offline import get_plotlyjs

    return get_plotlyjs()


def figure_div(fig, div_id: str) -> str:
    """One figure as a ``<div>`` and the script that draws it (plotly.js not included).

    Parameters
    ----------
    fig : plotly.graph_objects.Figure
    div_id : str
        The element's id.

    Returns
    -------
    str

    Examples
    --------
    >>> import plotly.graph_objects as go
    >>> 'id="f1"' in figure_div(go.Figure(), "f1")
    True
    """
    import plotly.io as pio

    return pio.to_html(fig, full_html=False, include_plotlyjs=False, div_id=div_id, config=CONFIG, auto_play=False)


def mode_animation(modes, system, i: int, frames: int = MODE_FRAMES):
    """Mode `i` in 3D, moving through one period (play button and slider): each body's
    plate and the springs between them, the undeformed plates dashed; the heights are
    body levels (not to scale) with the mode exaggerated, as in the static picture.

    Parameters
    ----------
    modes : Modes
    system : System
    i : int
        Mode index (0 = lowest).
    frames : int
        Frames per period.

    Returns
    -------
    plotly.graph_objects.Figure

    Examples
    --------
    >>> import asymdyn
    >>> s = asymdyn.assemble(asymdyn.preset("paper-9dof"))
    >>> fig = mode_animation(asymdyn.modes(s), s, 0, frames=8)
    >>> len(fig.frames), fig.layout.sliders[0].steps[3].label
    (8, '135°')
    """
    import plotly.graph_objects as go

    vehicle = system.vehicle
    level = levels(vehicle)
    rings = {b.name: outline(vehicle, b) for b in vehicle.bodies}
    shape = modes.shapes[:, i]
    peak = max(np.abs(displacement(system, shape, b, rings[b.name])).max() for b in vehicle.bodies) or 1.0
    scale = 0.35 / peak
    colors = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2"]

    def lift(body_name, pts):
        b = next(b for b in vehicle.bodies if b.name == body_name)
        return scale * displacement(system, shape, b, pts)

    ring_dz = {n: lift(n, r) for n, r in rings.items()}
    springs = list(vehicle.springs)
    top_dz = np.array([lift(s.upper, np.array([s.at]))[0] for s in springs])
    bottom_dz = np.array([0.0 if s.lower == GROUND else lift(s.lower, np.array([s.at]))[0] for s in springs])
    base_top = np.array([level[s.upper] for s in springs], dtype=float)
    base_bottom = np.array([0.0 if s.lower == GROUND else level[s.lower] for s in springs])
    sx = np.array([[s.at[0]] * 2 + [None] for s in springs], dtype=object).ravel()
    sy = np.array([[s.at[1]] * 2 + [None] for s in springs], dtype=object).ravel()

    def moving(a: float) -> list:
        """The traces that move, at amplitude a (cos of the phase: 0 degrees is the
        mode's extreme, as the static picture shows it)."""
        out = [
            go.Scatter3d(
                x=r[:, 0],
                y=r[:, 1],
                z=level[n] + a * ring_dz[n],
                mode="lines",
                line={"width": 6, "color": colors[k % len(colors)]},
                name=next(b.readable for b in vehicle.bodies if b.name == n),
                hovertemplate="x %{x:.2f} m, y %{y:.2f} m<extra>%{fullData.name}</extra>",
            )
            for k, (n, r) in enumerate(rings.items())
        ]
        z = np.column_stack([base_bottom + a * bottom_dz, base_top + a * top_dz, np.full(len(springs), np.nan)])
        zs = [None if not np.isfinite(v) else float(v) for v in z.ravel()]
        out.append(
            go.Scatter3d(
                x=sx, y=sy, z=zs, mode="lines", line={"width": 3, "color": "#555"}, name="springs", hoverinfo="skip"
            )
        )
        return out

    still = [
        go.Scatter3d(
            x=r[:, 0],
            y=r[:, 1],
            z=np.full(len(r), float(level[n])),
            mode="lines",
            line={"width": 2, "color": "#bbb", "dash": "dash"},
            showlegend=False,
            hoverinfo="skip",
        )
        for n, r in rings.items()
    ]
    phases = np.arange(frames) / frames
    names = [f"{360 * p:.0f}°" for p in phases]
    animated = list(range(len(still), len(still) + len(rings) + 1))
    fig = go.Figure(
        data=still + moving(1.0),
        frames=[
            go.Frame(data=moving(float(np.cos(2 * np.pi * p))), traces=animated, name=nm)
            for p, nm in zip(phases, names)
        ],
    )
    span = np.ptp(np.vstack(list(rings.values())), axis=0)
    play = {"frame": {"duration": FRAME_MS, "redraw": True}, "transition": {"duration": 0}, "mode": "immediate"}
    fig.update_layout(
        title={"text": f"{i + 1}: {modes.frequencies_hz[i]:.3g} Hz, {modes.names[i]}", "font": {"size": 13}},
        height=380,
        margin={"l": 0, "r": 0, "t": 40, "b": 0},
        showlegend=i == 0,
        legend={"font": {"size": 9}, "orientation": "h", "x": 0, "y": 1.0, "yanchor": "bottom"},
        scene={
            "aspectmode": "manual",
            "aspectratio": {"x": 1.6, "y": 1.6 * max(span[1], 0.25 * span[0]) / span[0], "z": 0.6},
            "xaxis": {"title": {"text": "x (m)"}},
            "yaxis": {"title": {"text": "y (m)"}},
            "zaxis": {"title": {"text": "level"}, "tickvals": list(range(max(level.values()) + 1))},
            "camera": {"eye": {"x": -1.1, "y": -1.9, "z": 0.9}},
        },
        updatemenus=[
            {
                "type": "buttons",
                "direction": "left",
                "x": 0.0,
                "y": 0.0,
                "xanchor": "left",
                "yanchor": "top",
                "pad": {"t": 4, "r": 8},
                "buttons": [
                    {"label": "▶", "method": "animate", "args": [None, {**play, "fromcurrent": True}]},
                    {"label": "❚❚", "method": "animate", "args": [[None], {**play, "frame": {"duration": 0}}]},
                ],
            }
        ],
        sliders=[
            {
                "x": 0.3,
                "len": 0.7,
                "y": 0.0,
                "yanchor": "top",
                "currentvalue": {"prefix": "phase ", "font": {"size": 10}},
                "pad": {"t": 4},
                "steps": [{"label": nm, "method": "animate", "args": [[nm], play]} for nm in names],
            }
        ],
    )
    return fig


def wheel_loads_figure(response):
    """Each wheel's load against time (or, by the buttons, against its own track
    position), hover values with both, each wheel's Q0 and the unloading limit.

    Parameters
    ----------
    response : Response

    Returns
    -------
    plotly.graph_objects.Figure

    Examples
    --------
    >>> import asymdyn
    >>> from asymdyn.vehicle.track.scenarios import builtin_scenario
    >>> r = asymdyn.simulate(asymdyn.preset("paper-9dof"), builtin_scenario())
    >>> fig = wheel_loads_figure(r)
    >>> [b.label for b in fig.layout.updatemenus[0].buttons]
    ['against time', 'against track position']
    """
    import plotly.graph_objects as go

    ds, a = response.dataset, response.assessment
    t = ds.time.values
    v = float(ds.attrs["speed_m_s"])
    wheels = [str(w) for w in ds.wheel.values]
    s = v * t[:, None] + ds.wheel_x.values[None, :]  # each wheel's place on the track
    Q = ds.wheel_load.values / 1e3
    fig = go.Figure()
    for j, w in enumerate(wheels):
        fig.add_trace(
            go.Scatter(
                x=t,
                y=Q[:, j],
                customdata=np.column_stack([t, s[:, j]]),
                name=w,
                mode="lines",
                line={"width": 1.3},
                hovertemplate="%{y:.2f} kN at t %{customdata[0]:.3f} s, s %{customdata[1]:.2f} m<extra>%{fullData.name}</extra>",
            )
        )
    Qmin = min(x.static_load_n for x in a.wheels)
    level = (1 - a.limit) * Qmin / 1e3
    fig.add_hline(
        y=level,
        line={"color": "red", "dash": "dash"},
        annotation_text=f"dQ/Q0 = {a.limit:g} (lowest Q0): {level:.1f} kN",
        annotation_position="bottom right",
    )
    fig.add_hline(y=0, line={"color": "black", "width": 1})
    verdict = "safe" if a.safe else ("CONTACT LOST" if a.contact_lost else "UNSAFE")
    fig.update_layout(
        title={
            "text": f"wheel loads: max dQ/Q0 = {a.max_unloading_ratio:.3f} at {a.critical.name} (limit {a.limit:g}): {verdict}",
            "font": {"size": 13},
        },
        xaxis_title="time (s)",
        yaxis_title="Q (kN)",
        hovermode="x unified",
        height=440,
        margin={"t": 70},
        updatemenus=[
            {
                "type": "buttons",
                "direction": "left",
                "x": 1.0,
                "xanchor": "right",
                "y": 1.12,
                "buttons": [
                    {
                        "label": "against time",
                        "method": "update",
                        "args": [{"x": [t] * len(wheels)}, {"xaxis.title.text": "time (s)"}],
                    },
                    {
                        "label": "against track position",
                        "method": "update",
                        "args": [
                            {"x": [s[:, j] for j in range(len(wheels))]},
                            {"xaxis.title.text": "track position s (m)"},
                        ],
                    },
                ],
            }
        ],
    )
    return fig


def ranges_figure(results):
    """Worst criterion figure across each asymmetry's range, one panel each: the limit,
    the current value, the permissible interval shaded, hover values (a rate on a log scale).

    Parameters
    ----------
    results : sequence of PermissibleRange

    Returns
    -------
    plotly.graph_objects.Figure
    """
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    n = len(results)
    cols = 3
    rows = -(-n // cols)
    fig = make_subplots(rows=rows, cols=cols, subplot_titles=[r.param for r in results], vertical_spacing=0.16)
    for k, r in enumerate(results):
        row, col = k // cols + 1, k % cols + 1
        x, y = r.scan.values[:, 0], r.scan.worst_ratio
        fig.add_trace(
            go.Scatter(
                x=x,
                y=y,
                mode="lines+markers",
                marker={"size": 4},
                line={"color": "#1f77b4"},
                showlegend=False,
                name=r.param,
                hovertemplate=f"{r.param} = %{{x:.4g}}<br>max {r.label} = %{{y:.4g}}<extra></extra>",
            ),
            row=row,
            col=col,
        )
        fig.add_hline(y=r.limit, line={"color": "red", "dash": "dash", "width": 1}, row=row, col=col)
        fig.add_vline(x=r.value, line={"color": "black", "width": 1}, row=row, col=col)
        lo, hi = r.permissible
        fig.add_vrect(
            x0=lo if lo is not None else r.range[0],
            x1=hi if hi is not None else r.range[1],
            fillcolor="green",
            opacity=0.12,
            line_width=0,
            row=row,
            col=col,
        )
        if r.label != "dQ/Q0":  # a rate spanning decades (random track)
            fig.update_yaxes(type="log", row=row, col=col)
        fig.update_yaxes(title={"text": f"max {r.label}", "font": {"size": 10}}, row=row, col=col)
    fig.update_annotations(font_size=11)
    fig.update_layout(height=300 * rows, margin={"t": 40}, hovermode="closest")
    return fig


def map_figure(result):
    """The worst criterion figure over two asymmetries (a rate as its log10) with hover,
    the limit's contour and the current vehicle.

    Parameters
    ----------
    result : AsymmetryMap

    Returns
    -------
    plotly.graph_objects.Figure
    """
    import plotly.graph_objects as go

    values, limit, label = result.worst_ratio, result.limit, f"max {result.label}"
    if result.label != "dQ/Q0":
        values, limit, label = np.log10(np.maximum(values, 1e-300)), np.log10(limit), f"log10 {label}"
    fig = go.Figure(
        go.Heatmap(
            x=result.a,
            y=result.b,
            z=values,
            colorscale="Viridis",
            colorbar={"title": {"text": label}},
            hovertemplate=f"{result.params[0]} = %{{x:.4g}}<br>{result.params[1]} = %{{y:.4g}}<br>{label} = %{{z:.4g}}<extra></extra>",
        )
    )
    if np.nanmin(values) < limit < np.nanmax(values):
        fig.add_trace(
            go.Contour(
                x=result.a,
                y=result.b,
                z=values,
                contours={"start": limit, "end": limit, "size": 1, "coloring": "none"},
                line={"color": "red", "width": 3},
                showscale=False,
                hoverinfo="skip",
                name=f"limit {result.limit:g}",
                showlegend=True,
            )
        )
    fig.add_trace(
        go.Scatter(
            x=[result.current[0]],
            y=[result.current[1]],
            mode="markers",
            marker={"symbol": "star", "size": 16, "color": "white", "line": {"color": "black", "width": 1}},
            name="current vehicle",
        )
    )
    fig.update_layout(
        title={"text": f"safe region: max {result.label} <= {result.limit:g} (red contour)", "font": {"size": 13}},
        xaxis_title=result.params[0],
        yaxis_title=result.params[1],
        height=520,
        legend={"x": 0, "y": 1.08, "orientation": "h"},
    )
    return fig


def carrier_motion_figure(ds, prescribed=None, title: str = "carrier motion"):
    """A carrier run against time, panels sharing the time axis: O1's position, the
    angles, the mount forces (when there are mounts) and the flywheels' spin rates;
    `prescribed` (N, 6) dashed. Hover gives the values.

    Parameters
    ----------
    ds : xarray.Dataset
        A carrier forward run's dataset (:class:`~asymdyn.carrier.CarrierResponse`).
    prescribed : ndarray (N, 6), optional
    title : str

    Returns
    -------
    plotly.graph_objects.Figure
    """
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    t = ds.time.values
    mounts = ds.sizes.get("mount", 0)
    rows = 4 if mounts else 3
    labels = ["O1 in E0 (mm)", f"angles, {ds.attrs['angles']} (mrad)"] + (["mount forces (kN)"] if mounts else [])
    labels.append("spin rate (rad/s)")
    fig = make_subplots(rows=rows, cols=1, shared_xaxes=True, vertical_spacing=0.04)
    palette = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"]

    def line(y, name, row, k, dash=None, group=None):
        fig.add_trace(
            go.Scatter(
                x=t,
                y=y,
                name=name,
                mode="lines",
                legendgroup=group or name,
                showlegend=dash is None,
                line={"width": 1.2 if dash is None else 1.0, "dash": dash, "color": palette[k % len(palette)]},
                hovertemplate=f"{name}: %{{y:.5g}}<extra></extra>",
            ),
            row=row,
            col=1,
        )

    for i, a in enumerate(("x", "y", "z")):
        line(1e3 * ds.position.values[:, i], a, 1, i)
        if prescribed is not None:
            line(1e3 * prescribed[:, i], f"{a} prescribed", 1, i, dash="dash", group=a)
    for i, a in enumerate(ds.angle.values):
        line(1e3 * ds.angles.values[:, i], str(a), 2, 3 + i)
        if prescribed is not None:
            line(1e3 * prescribed[:, 3 + i], f"{a} prescribed", 2, 3 + i, dash="dash", group=str(a))
    if mounts:
        for j in range(mounts):
            for i, a in enumerate(("x", "y", "z")):
                line(ds.mount_force.values[:, j, i] / 1e3, f"mount {j + 1} F{a}", 3, 3 * j + i)
    for s in range(ds.sizes["flywheel"]):
        line(ds.phi_rate.values[:, s], f"flywheel {s + 1}", rows, s)
    for r, lab in enumerate(labels, start=1):
        fig.update_yaxes(title={"text": lab, "font": {"size": 10}}, row=r, col=1)
    fig.update_xaxes(title={"text": "time (s)"}, row=rows, col=1)
    fig.update_layout(
        title={"text": title, "font": {"size": 13}},
        height=250 * rows,
        hovermode="x unified",
        legend={"font": {"size": 9}},
    )
    return fig


def programme_figure(solution):
    """The flywheel programme an inverse found: each flywheel's rate and acceleration
    against time, and the relative residual of the equations (log scale) with the
    tolerance and the instants where det I changes sign.

    Parameters
    ----------
    solution : InverseSolution

    Returns
    -------
    plotly.graph_objects.Figure
    """
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    t = solution.t
    fig = make_subplots(rows=3, cols=1, shared_xaxes=True, vertical_spacing=0.05)
    for s in range(solution.phi.shape[1]):
        for row, y in ((1, solution.phi_rate[:, s]), (2, solution.phi_acc[:, s])):
            fig.add_trace(
                go.Scatter(
                    x=t,
                    y=y,
                    name=f"flywheel {s + 1}",
                    legendgroup=str(s),
                    showlegend=row == 1,
                    mode="lines",
                    hovertemplate=f"flywheel {s + 1}: %{{y:.6g}}<extra></extra>",
                ),
                row=row,
                col=1,
            )
    rel = np.maximum(solution.relative_residual, 1e-300)
    fig.add_trace(go.Scatter(x=t, y=rel, name="relative residual", mode="lines", line={"color": "black"}), row=3, col=1)
    fig.add_hline(y=solution.rtol, line={"color": "red", "dash": "dash"}, row=3, col=1)
    for ts in solution.singular_times[:200]:
        fig.add_vline(x=float(ts), line={"color": "orange", "width": 0.5}, row=3, col=1)
    fig.update_yaxes(type="log", row=3, col=1)
    for r, lab in enumerate(("phi' (rad/s)", "phi'' (rad/s^2)", "|R| / max |P|"), start=1):
        fig.update_yaxes(title={"text": lab, "font": {"size": 10}}, row=r, col=1)
    fig.update_xaxes(title={"text": "time (s)"}, row=3, col=1)
    fig.update_layout(
        title={"text": "the programme found (det I changes sign at the orange lines)", "font": {"size": 13}},
        height=720,
        hovermode="x unified",
        legend={"font": {"size": 9}},
    )
    return fig
