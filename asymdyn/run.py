"""The main job (``asymdyn run``): everything the tool knows about one vehicle on one
scenario -- modes and groups, static wheel loads, the response with its safety
verdict, the permissible range of each asymmetry and one two-asymmetry map -- and
the self-contained HTML report of it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from asymdyn.defaults import Q0_REFERENCE, RANDOM_RISK_PER_KM, UNLOADING_LIMIT
from asymdyn.errors import InputError
from asymdyn.vehicle.assemble import System, assemble
from asymdyn.vehicle.asymmetry import AsymmetryMap, ParameterSpace, PermissibleRange, asymmetry_map, permissible_range
from asymdyn.vehicle.criteria import RandomUnloading, Reference, TwistUnloading, Unloading
from asymdyn.vehicle.excitation import Scenario
from asymdyn.vehicle.modal import Modes, modes
from asymdyn.vehicle.model import GROUND, Vehicle
from asymdyn.vehicle.outputs import FIGURE_OUTPUTS
from asymdyn.vehicle.random_track import RandomTrackStatistics, wheel_load_statistics
from asymdyn.vehicle.response import Response, simulate
from asymdyn.vehicle.static import StaticState, static_state
from asymdyn.vehicle.twist import TwistTest, twist_test


@dataclass(frozen=True, eq=False)
class MainJob:
    """Everything ``asymdyn run`` computed for one vehicle and scenario."""

    vehicle: Vehicle
    scenario: Scenario
    system: System
    modes: Modes
    static: StaticState
    response: Response
    ranges: tuple[PermissibleRange, ...]
    map: AsymmetryMap
    reference: Reference = Q0_REFERENCE
    twist: TwistTest | None = None
    twist_ranges: tuple[PermissibleRange, ...] = ()
    twist_note: str = ""
    random: RandomTrackStatistics | None = None  # a random scenario: the wheel loads' statistics
    random_ranges: tuple[PermissibleRange, ...] = ()  # each asymmetry at RANDOM_RISK_PER_KM


def asymmetry_ranges(vehicle: Vehicle, space: ParameterSpace) -> list[tuple[str, float, float]]:
    """The asymmetries the main job studies, each with a search range around its value.

    Parameters
    ----------
    vehicle : Vehicle
    space : ParameterSpace

    Returns
    -------
    list of (path, lo, hi)
    """
    body = max(vehicle.bodies, key=lambda b: sum(s.upper == b.name for s in vehicle.springs))
    pts = np.array([s.at for s in vehicle.springs if body.name in (s.upper, s.lower)])
    half_length, half_width = np.abs(pts[:, 0]).max(), np.abs(pts[:, 1]).max()
    x0, y0 = body.cog
    out = [
        (f"bodies.{body.name}.cog.x", x0 - 0.3 * half_length, x0 + 0.3 * half_length),
        (f"bodies.{body.name}.cog.y", y0 - 0.75 * half_width, y0 + 0.75 * half_width),
    ]
    if "phix" in body.dofs and "phiy" in body.dofs:
        assert body.Jx is not None and body.Jy is not None  # validated with phix and phiy
        d = 0.9 * np.sqrt(body.Jx * body.Jy)
        out.append((f"bodies.{body.name}.Dxy", -d, d))
    if any(s.lower != GROUND and s.at[1] != 0 for s in vehicle.springs):
        out.append(("secondary.lr_ratio", 0.25, 4.0))
    if any(s.lower == GROUND and s.at[1] != 0 for s in vehicle.springs):
        out.append(("primary.lr_ratio", 0.25, 4.0))
    try:
        r = space.current("excitation.lr_ratio")
        out.append(("excitation.lr_ratio", min(-1.0, r), max(2.0, r)))
    except InputError:  # a profile without height/amplitude: that ratio is not defined
        pass
    return out


def main_job(
    vehicle: Vehicle,
    scenario: Scenario,
    limit: float = UNLOADING_LIMIT,
    progress=None,
    reference: Reference = Q0_REFERENCE,
    unsprung: bool = True,
) -> MainJob:
    """Run the whole study (a few thousand batched variants: seconds).

    Parameters
    ----------
    vehicle : Vehicle
    scenario : Scenario
    limit : float
        Unloading-ratio limit.
    progress : callable(int), optional
    reference : {"axle", "wheel"}
        Q0 of dQ/Q0, for the response and the asymmetry study alike.
    unsprung : bool
        Wheel loads with the unsprung inertia m_w h''.

    Returns
    -------
    MainJob
    """
    system = assemble(vehicle)
    m = modes(system)
    st = static_state(vehicle, system)
    response = simulate(vehicle, scenario, limit=limit, reference=reference, unsprung=unsprung, outputs=FIGURE_OUTPUTS)
    space = ParameterSpace(vehicle, scenario, unsprung)
    criterion = Unloading(limit=limit, reference=reference)
    ranges = tuple(
        permissible_range(space, p, lo, hi, criterion, progress=progress)
        for p, lo, hi in asymmetry_ranges(vehicle, space)
    )
    cog_y = next(r for r in ranges if r.param.endswith("cog.y"))
    if "left.height" in space.scenario_paths:
        h = space.current("left.height")
        second = ("left.height", (0.0, max(4 * abs(h), 0.02) * np.sign(h or 1.0)))
    else:
        second = ("secondary.lr_ratio", (0.25, 4.0))
    lo2, hi2 = sorted(second[1])
    amap = asymmetry_map(space, cog_y.param, cog_y.range, second[0], (lo2, hi2), 15, criterion, progress=progress)
    random: RandomTrackStatistics | None = None
    random_ranges: tuple[PermissibleRange, ...] = ()
    if scenario.left.random and scenario.right is not None and scenario.right.random:
        # over the scenario's own length; the permissible range of each asymmetry at a risk
        length = scenario.speed * (response.dataset.time.values[-1] if scenario.duration else 0.0) or 10e3
        random = wheel_load_statistics(vehicle, scenario, length, limit, reference, unsprung)
        risk = RandomUnloading(limit=RANDOM_RISK_PER_KM, level=limit, reference=reference)
        random_ranges = tuple(permissible_range(space, r.param, *r.range, risk, progress=progress) for r in ranges)
    # the standard's static test beside the dynamic one, and the CoG offsets it permits
    twist: TwistTest | None = None
    twist_ranges: tuple[PermissibleRange, ...] = ()
    twist_note = ""
    try:
        twist = twist_test(vehicle, reference, limit)
    except InputError as exc:  # no wheelsets to twist (a road vehicle on one axle, say)
        twist_note = exc.message
    if twist is not None:
        twisted = TwistUnloading(limit=limit, reference=reference)
        cog = [r for r in ranges if r.param.endswith((".cog.x", ".cog.y"))]
        twist_ranges = tuple(permissible_range(space, r.param, *r.range, twisted, progress=progress) for r in cog)
    return MainJob(
        vehicle,
        scenario,
        system,
        m,
        st,
        response,
        ranges,
        amap,
        reference,
        twist,
        twist_ranges,
        twist_note,
        random,
        random_ranges,
    )


def report_context(job: MainJob, verdict: str, interactive: bool = True) -> dict:
    """What the HTML template shows, with the figures drawn and embedded.

    Parameters
    ----------
    job : MainJob
    verdict : str
        The one-line safety verdict.
    interactive : bool
        plotly figures (animated modes, hover values; plotly.js embedded), else PNGs.

    Returns
    -------
    dict
    """
    from asymdyn import __version__

    m, a = job.modes, job.response.assessment
    sc = job.scenario

    return {
        "vehicle": job.vehicle.name,
        "n_bodies": len(job.vehicle.bodies),
        "n_coords": job.system.n,
        "n_springs": len(job.vehicle.springs),
        "n_dampers": len(job.vehicle.dampers),
        "scenario": sc.describe(),
        "safe": a.safe,
        "verdict": verdict,
        "wheels": a.wheels,
        "limit": a.limit,
        "reference_text": "the mean static load of the wheel's axle"
        if job.reference == "axle"
        else "the wheel's static load",
        "ranges": [
            {"param": r.param, "value": r.value, "range": r.range, "text": r.summary(), "critical": r.critical_wheels()}
            for r in job.ranges
        ],
        "modes": [
            {"f": f, "w": w, "name": n, "zeta": (m.damped.damping_ratio[i] if m.damped is not None else 0.0)}
            for i, (f, w, n) in enumerate(zip(m.frequencies_hz, m.omega, m.names))
        ],
        "damped": m.damped is not None,
        "groups": m.groups,
        "static": job.static.wheels,
        "total_weight": job.static.total_weight_n,
        "twist": job.twist,
        "twist_verdict": job.twist.describe() if job.twist else f"no twist test: {job.twist_note}",
        "twist_ranges": [
            {"param": r.param, "value": r.value, "text": r.summary(), "critical": r.critical_wheels()}
            for r in job.twist_ranges
        ],
        "version": __version__,
        "random": job.random,
        "random_ranges": [
            {"param": r.param, "value": r.value, "text": r.summary(), "critical": r.critical_wheels()}
            for r in job.random_ranges
        ],
        "random_risk": RANDOM_RISK_PER_KM,
        "interactive": interactive,
        **(interactive_figures(job) if interactive else static_figures(job)),
    }


def static_figures(job: MainJob) -> dict:
    """The report's figures as base64 PNGs (``asymdyn run --static``).

    Parameters
    ----------
    job : MainJob

    Returns
    -------
    dict
    """
    from asymdyn.report.asymmetry_plot import plot_map
    from asymdyn.report.html import png_base64, ranges_figure
    from asymdyn.report.modes_plot import plot_modes
    from asymdyn.report.response_plot import plot_response

    return {
        "fig_response": png_base64(plot_response, job.response),
        "fig_ranges": png_base64(ranges_figure, list(job.ranges)),
        "fig_map": png_base64(plot_map, job.map),
        "fig_modes": png_base64(lambda mm, s, p: plot_modes(mm, s, p), job.modes, job.system),
        "fig_random": png_base64(ranges_figure, list(job.random_ranges)) if job.random_ranges else "",
    }


def interactive_figures(job: MainJob) -> dict:
    """The report's figures as plotly ``<div>``s, and plotly.js to embed once.

    Parameters
    ----------
    job : MainJob

    Returns
    -------
    dict
    """
    from markupsafe import Markup

    from asymdyn.report import interactive as ia

    def div(fig, name):
        return Markup(ia.figure_div(fig, name))

    return {
        "plotly_js": Markup(ia.plotly_js()),
        "div_response": div(ia.wheel_loads_figure(job.response), "fig-response"),
        "div_ranges": div(ia.ranges_figure(list(job.ranges)), "fig-ranges"),
        "div_map": div(ia.map_figure(job.map), "fig-map"),
        "div_modes": [
            div(ia.mode_animation(job.modes, job.system, i), f"fig-mode-{i + 1}") for i in range(len(job.modes.omega))
        ],
        "div_random": div(ia.ranges_figure(list(job.random_ranges)), "fig-random") if job.random_ranges else "",
    }
