"""The carrier's self-contained HTML report (``asymdyn carrier run``): its description,
the equations at the initial state, the forward motion, and the programme the inverse
problem found. Draws a :class:`asymdyn.carrier.job.CarrierJob`, computes nothing."""

from __future__ import annotations

import numpy as np

TEMPLATE = """<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<title>asymdyn carrier report: {{ name }}</title>
<style>
{{ style }}</style>
{% if interactive %}<script>{{ plotly_js }}</script>{% endif %}</head>
<body>
<h1>asymdyn carrier report: {{ name }}</h1>
<p class="note">{{ n_flywheels }} flywheels, {{ n_instruments }} instruments, {{ n_mounts }} mounts{{ ', in an ideal fluid' if fluid }};
total mass {{ '%.4g'|format(total_mass) }} kg; angles of the {{ angles }} sequence; gravity {{ gravity }} m/s^2 in E0.</p>

{% if inverse %}<p id="verdict" class="verdict {{ 'safe' if inverse.solved else 'unsafe' }}">programmed rotation {{ 'SOLVED' if inverse.solved else 'NOT SOLVED' }}:
relative residual {{ '%.3g'|format(inverse_doc.max_relative_residual) }} (tolerance {{ '%g'|format(inverse_doc.rtol) }}),
forward re-run within {{ '%.3g'|format(inverse_doc.forward_error_position_m) }} m and {{ '%.3g'|format(inverse_doc.forward_error_angles_rad) }} rad</p>{% endif %}

<h2>Description</h2>
<table><tr><th class="l">body</th><th>mass (kg)</th><th class="l">at, in E1 (m)</th><th class="l">CoG (m)</th><th class="l">inertia diagonal (kg m^2)</th></tr>
<tr><td class="l">carrier</td><td>{{ '%.4g'|format(carrier.carrier.mass) }}</td><td class="l">O1</td>
<td class="l">{{ fmt(carrier.carrier.cog) }}</td><td class="l">{{ fmt(diag(carrier.carrier.inertia)) }}</td></tr>
{% for i in carrier.instruments %}<tr><td class="l">instrument {{ loop.index }}</td><td>{{ '%.4g'|format(i.mass) }}</td>
<td class="l">{{ fmt(i.at) }}</td><td class="l">{{ fmt(i.cog) }}</td><td class="l">{{ fmt(diag(i.inertia)) }}</td></tr>{% endfor %}
</table>
{% if flywheels %}<table><tr><th class="l">flywheel</th><th>mass (kg)</th><th class="l">at, in E1 (m)</th><th class="l">axis (psi_s, theta_s)</th>
<th>static imbalance (kg m)</th><th>dynamic imbalance (kg m^2)</th><th class="l">spin programme</th></tr>
{% for f in flywheels %}<tr><td class="l">{{ f.n }}</td><td>{{ '%.4g'|format(f.mass) }}</td><td class="l">{{ f.at }}</td><td class="l">{{ f.axis }}</td>
<td>{{ '%.4g'|format(f.static) }}</td><td>{{ '%.4g'|format(f.dynamic) }}</td><td class="l">{{ f.spin }}</td></tr>{% endfor %}</table>
<p class="note">Static imbalance m e (e: the CoG's distance from the spin axis, E_s x); dynamic imbalance: the products of
inertia with the spin axis, (J_xy^2 + J_xz^2)^1/2 about O_s.</p>{% endif %}
{% if carrier.mounts %}<table><tr><th class="l">mount</th><th class="l">at, in E1 (m)</th><th class="l">k (N/m)</th><th class="l">c (N s/m)</th></tr>
{% for m in carrier.mounts %}<tr><td class="l">{{ loop.index }}</td><td class="l">{{ fmt(m.at) }}</td><td class="l">{{ fmt(m.k) }}</td>
<td class="l">{{ fmt(m.c) }}</td></tr>{% endfor %}</table>{% endif %}
{% if fluid %}<p>Ideal fluid: {{ fluid }}.</p>{% endif %}

<h3>Equations at the initial state (eq. 8)</h3>
<p class="note">Eq. 8 of <i>Equations of Motion of a Carrier Supporting Dynamically Unbalanced and Asymmetric Flywheels
in an Inertial Medium</i> (Prikl. Mat. Mekh. 51(5), 1987).</p>
<p class="note">K1: the carrier's generalized inertia about O1 in E1 (flywheels, instruments and added masses included),
rows and columns (v_x, v_y, v_z, w_x, w_y, w_z); dV/dt the initial acceleration.</p>
<table><tr><th class="l">K1</th>{% for c in screw %}<th>{{ c }}</th>{% endfor %}</tr>
{% for row in K1 %}<tr><th class="l">{{ screw[loop.index0] }}</th>{% for x in row %}<td>{{ '%.5g'|format(x) }}</td>{% endfor %}</tr>{% endfor %}
<tr><th class="l">dV/dt</th>{% for x in acceleration %}<td>{{ '%.5g'|format(x) }}</td>{% endfor %}</tr></table>
<h2>Forward motion of the file's programmes</h2>
<p class="note">{{ forward_text }}</p>
<table><tr><th>max |position| (mm)</th><th>max |angle| (mrad)</th><th>max |mount force| (kN)</th><th>duration (s)</th></tr>
<tr><td>{{ '%.4g'|format(1e3 * summary.max_position_m) }}</td><td>{{ '%.4g'|format(1e3 * summary.max_angle_rad) }}</td>
<td>{{ '%.4g'|format(summary.max_mount_force_n / 1e3) }}</td><td>{{ '%g'|format(duration) }}</td></tr></table>
{% if interactive %}{{ div_forward }}{% else %}<img alt="forward motion" src="data:image/png;base64,{{ fig_forward }}">{% endif %}

{% if inverse %}<h2>Programmed rotation</h2>
<p class="note">The flywheel programme that makes the carrier move as {{ motion_text }} prescribes, found from a neutral start
(Gauss collocation over the horizon), then run forward as the check.</p>
<pre>{{ inverse.describe() }}</pre>
<table><tr><th class="l">flywheel</th><th>phi'(0) given (rad/s)</th><th>phi'(0) found (rad/s)</th><th>max |phi'| (rad/s)</th><th>max |phi''| (rad/s^2)</th></tr>
{% for f in programme %}<tr><td class="l">{{ f.n }}</td><td>{{ f.given }}</td><td>{{ '%.9g'|format(f.found) }}</td>
<td>{{ '%.6g'|format(f.max_rate) }}</td><td>{{ '%.6g'|format(f.max_acc) }}</td></tr>{% endfor %}</table>
<p class="note">det I changes sign {{ inverse_doc.singular_times|length }} times{{ ' (first 50 listed in the JSON)' if inverse_doc.singular_times|length >= 50 }};
the programme passes through. Solved until {{ '%.6g'|format(inverse_doc.solved_until_s) }} s of {{ '%.6g'|format(inverse_doc.duration) }} s.</p>
{% if interactive %}{{ div_programme }}{{ div_check }}{% else %}<img alt="forward run of the programme found" src="data:image/png;base64,{{ fig_check }}">{% endif %}
{% endif %}

<p class="note">asymdyn {{ version }}.</p>
{{ render_script }}
</body></html>
"""


def _vec(x) -> str:
    return "(" + ", ".join(f"{v:.4g}" for v in np.ravel(x)) + ")"


def _spin_text(spin) -> str:
    return ", ".join(f"{k} {v}" for k, v in spin.model_dump().items())


def carrier_report_context(job, name: str, interactive: bool = True) -> dict:
    """What the carrier template shows, figures drawn and embedded.

    Parameters
    ----------
    job : CarrierJob
    name : str
        The report's title (the carrier file's name).
    interactive : bool
        plotly figures (plotly.js embedded), else PNGs.

    Returns
    -------
    dict
    """
    from asymdyn import __version__

    c, summary = job.carrier, job.summary()
    eq = job.equations.to_dict()
    K1 = np.asarray(eq["K1"])
    flywheels = []
    for k, f in enumerate(c.flywheels):
        J = np.asarray(f.inertia, dtype=float)
        flywheels.append(
            {
                "n": k + 1,
                "mass": f.mass,
                "at": _vec(f.at),
                "axis": _vec(f.axis),
                "static": f.mass * float(np.hypot(f.cog[1], f.cog[2])),
                "dynamic": float(np.hypot(J[0, 1], J[0, 2])),
                "spin": _spin_text(f.spin),
            }
        )
    fluid = ""
    if c.fluid is not None:
        fl = c.fluid
        fluid = (
            f"{fl.shape}, semi-axes {_vec(fl.semi_axes)} m, density {fl.density:g} kg/m^3"
            if fl.shape
            else "added-mass matrix as given"
        )
    ctx: dict = {
        "name": name,
        "carrier": c,
        "n_flywheels": len(c.flywheels),
        "n_instruments": len(c.instruments),
        "n_mounts": len(c.mounts),
        "fluid": fluid,
        "total_mass": summary["total_mass_kg"],
        "angles": c.angles,
        "gravity": _vec(c.gravity),
        "flywheels": flywheels,
        "summary": summary,
        "duration": job.forward.duration,
        "forward_text": job.forward.describe(),
        "K1": np.where(np.abs(K1) < 1e-12 * np.abs(K1).max(), 0.0, K1).tolist(),  # rounding noise shown as 0
        "acceleration": eq["acceleration"],
        "screw": ["v_x", "v_y", "v_z", "w_x", "w_y", "w_z"],
        "fmt": _vec,
        "diag": lambda m: np.diag(np.asarray(m, dtype=float)),
        "inverse": job.inverse,
        "version": __version__,
        "interactive": interactive,
    }
    if job.inverse is not None:
        doc = summary["inverse"]
        given = doc["initial_rates"]
        ctx["inverse_doc"] = doc
        ctx["motion_text"] = f"the {job.motion.kind} motion" if job.motion is not None else "the motion"
        ctx["programme"] = [
            {
                "n": s + 1,
                "given": "-" if given is None else f"{given[s]:.6g}",
                "found": doc["found_initial_rates"][s],
                "max_rate": doc["max_rate_rad_s"][s],
                "max_acc": doc["max_acceleration_rad_s2"][s],
            }
            for s in range(doc["flywheels"])
        ]
    ctx.update(_interactive(job) if interactive else _static(job))
    return ctx


def _interactive(job) -> dict:
    from markupsafe import Markup

    from asymdyn.report import interactive as ia

    out = {
        "plotly_js": Markup(ia.plotly_js()),
        "div_forward": Markup(
            ia.figure_div(ia.carrier_motion_figure(job.forward.dataset, title="the file's programmes"), "fig-forward")
        ),
    }
    sol = job.inverse
    if sol is not None:
        out["div_programme"] = Markup(ia.figure_div(ia.programme_figure(sol), "fig-programme"))
        if sol.forward is not None:
            fig = ia.carrier_motion_figure(
                sol.forward.dataset, sol.prescribed, "forward run of the programme found (prescribed dashed)"
            )
            out["div_check"] = Markup(ia.figure_div(fig, "fig-check"))
        else:
            out["div_check"] = Markup("")
    return out


def _static(job) -> dict:
    from asymdyn.report.carrier_plot import plot_carrier
    from asymdyn.report.page import png_base64

    out = {"fig_forward": png_base64(plot_carrier, job.forward.dataset, title="the file's programmes")}
    sol = job.inverse
    if sol is not None and sol.forward is not None:
        out["fig_check"] = png_base64(
            plot_carrier, sol.forward.dataset, prescribed=sol.prescribed, title="forward run (prescribed dashed)"
        )
    return out
