"""The vehicle's report (``asymdyn run``): the main job's results
(:class:`asymdyn.vehicle.job.MainJob`) as the context of the self-contained HTML page,
figures drawn and embedded -- interactive (plotly) or static (PNG)."""

from __future__ import annotations

from asymdyn.defaults import RANDOM_RISK_PER_KM
from asymdyn.vehicle.job import MainJob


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
    from asymdyn.report.modes_plot import plot_modes
    from asymdyn.report.page import png_base64, ranges_figure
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
