"""The self-contained HTML report of ``asymdyn run``: figures embedded as PNG data,
no file beside it needed. Draws the results it is given (jinja2 template)."""

from __future__ import annotations

import base64
import os
import tempfile
from pathlib import Path

import jinja2

from asymdyn.io import write_atomic
from asymdyn.report.figures import save_figure

STYLE = """body { font-family: system-ui, sans-serif; max-width: 1150px; margin: 1.5em auto; color: #222; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: right; } th { background: #f3f3f3; }
td.l, th.l { text-align: left; }
.verdict { font-size: 1.25em; padding: 0.6em 1em; border-radius: 6px; display: inline-block; }
.safe { background: #e3f5e1; border: 2px solid #3a8a35; } .unsafe { background: #fbe3e1; border: 2px solid #b3261e; }
img { max-width: 100%; border: 1px solid #ddd; margin: 0.4em 0; }
.note { color: #555; font-size: 0.9em; }
.modes { display: grid; grid-template-columns: repeat(3, 1fr); gap: 6px; }
.mode { border: 1px solid #ddd; }
"""
"""The reports' one style sheet (vehicle and carrier)."""

RENDER_SCRIPT = """<script>
window.addEventListener("load", function () {
  var ok = Array.prototype.filter.call(document.images, function (i) { return i.complete && i.naturalWidth > 0; });
  document.body.setAttribute("data-images-rendered", String(ok.length));
  // the interactive figures: how many drew, and each mode's frame as it plays
  var plots = document.querySelectorAll(".js-plotly-plot");
  Array.prototype.forEach.call(plots, function (gd) {
    if (gd.on) { gd.on("plotly_animatingframe", function (e) { gd.setAttribute("data-frame", e.name); }); }
  });
  setTimeout(function () {
    var drawn = Array.prototype.filter.call(plots, function (gd) { return gd._fullLayout && gd.querySelector(".main-svg"); });
    document.body.setAttribute("data-plots-rendered", String(drawn.length));
  }, 0);
});
</script>
"""
"""Marks on <body> how many images and plots drew, and on each animated plot its frame
(what the browser tests read)."""

TEMPLATE = """<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<title>asymdyn report: {{ vehicle }}</title>
<style>
{{ style }}</style>
{% if interactive %}<script>{{ plotly_js }}</script>{% endif %}</head>
<body>
<h1>asymdyn report: {{ vehicle }}</h1>
<p class="note">{{ n_bodies }} bodies, {{ n_coords }} coordinates, {{ n_springs }} springs, {{ n_dampers }} dampers.
Scenario: {{ scenario }}. Angles in the signs of <i>Analytic Solution of the Motion Equations of the Rolling Stock
Chassis Incorporating the Effect of Asymmetry and Kinematics Excitation</i> (+phix lowers the left side, +phiy raises the front).</p>

<h2>Safety verdict</h2>
<p id="verdict" class="verdict {{ 'safe' if safe else 'unsafe' }}">{{ verdict }}</p>
<table><tr><th class="l">wheel</th><th>Q0 (kN)</th><th>Qmin (kN)</th><th>Qmax (kN)</th><th>dQ/Q0</th>
<th>t worst (s)</th><th>s worst (m)</th><th class="l">contact</th></tr>
{% for w in wheels %}<tr><td class="l">{{ w.name }}</td><td>{{ '%.2f'|format(w.static_load_n/1e3) }}</td>
<td>{{ '%.2f'|format(w.min_load_n/1e3) }}</td><td>{{ '%.2f'|format(w.max_load_n/1e3) }}</td>
<td>{{ '%.3f'|format(w.max_unloading_ratio) }}</td><td>{{ '%.3f'|format(w.t_worst_s) }}</td>
<td>{{ '%.2f'|format(w.s_worst_m) }}</td><td class="l">{{ 'lost' if w.contact_lost else 'kept' }}</td></tr>
{% endfor %}</table>
{% if interactive %}{{ div_response }}{% else %}<img alt="wheel loads against time" src="data:image/png;base64,{{ fig_response }}">{% endif %}

<h2>Permissible asymmetry</h2>
<p class="note">Each asymmetry varied alone around its current value, the others as in the files; safe means
max dQ/Q0 &le; {{ limit }} and no loss of contact, with Q0 = {{ reference_text }}.</p>
<table><tr><th class="l">asymmetry</th><th>current</th><th>range searched</th><th>permissible</th>
<th class="l">critical wheel at the ends</th></tr>
{% for r in ranges %}<tr><td class="l">{{ r.param }}</td><td>{{ '%.4g'|format(r.value) }}</td>
<td>[{{ '%.4g'|format(r.range[0]) }}, {{ '%.4g'|format(r.range[1]) }}]</td>
<td>{{ r.text }}</td><td class="l">{{ r.critical }}</td></tr>{% endfor %}</table>
{% if interactive %}{{ div_ranges }}{% else %}<img alt="permissible ranges" src="data:image/png;base64,{{ fig_ranges }}">{% endif %}
<h3>Two asymmetries together</h3>
{% if interactive %}{{ div_map }}{% else %}<img alt="asymmetry map" src="data:image/png;base64,{{ fig_map }}">{% endif %}

{% if random %}<h2 id="random">Random track: the risk of reaching the unloading limit</h2>
<p class="note">The wheel loads as Gaussian processes from the response spectrum over {{ '%.3g'|format(random.length_m/1e3) }} km
at {{ '%.0f'|format(random.speed_m_s*3.6) }} km/h (band {{ '%.3g'|format(random.band_hz[0]) }} .. {{ '%.3g'|format(random.band_hz[1]) }} Hz):
Rice's rate of reaching dQ/Q0 = {{ random.limit }}, the probability over the length, Davenport's expected largest dQ/Q0.
Linear, Gaussian, stationary.</p>
<p class="verdict">{{ random.describe() }}</p>
<table><tr><th class="l">wheel</th><th>Q static (kN)</th><th>sigma (kN)</th><th>exceedances per km</th>
<th>P over the length</th><th>expected largest dQ/Q0</th><th>Q 99.85 % (kN)</th></tr>
{% for w in random.wheels %}<tr><td class="l">{{ w.name }}</td><td>{{ '%.2f'|format(w.static_load_n/1e3) }}</td>
<td>{{ '%.3f'|format(w.sigma_n/1e3) }}</td><td>{{ '%.3g'|format(w.exceedance_rate_per_km) }}</td>
<td>{{ '%.3g'|format(w.probability_over_length) }}</td><td>{{ '%.3f'|format(w.expected_max_unloading_ratio) }}</td>
<td>{{ '%.2f'|format(w.q_99_85_n/1e3) }}</td></tr>{% endfor %}</table>
<p class="note">Each asymmetry at a risk of {{ random_risk }} exceedances per km:</p>
<table><tr><th class="l">asymmetry</th><th>current</th><th>permissible</th><th class="l">critical wheel at the ends</th></tr>
{% for r in random_ranges %}<tr><td class="l">{{ r.param }}</td><td>{{ '%.4g'|format(r.value) }}</td><td>{{ r.text }}</td>
<td class="l">{{ r.critical }}</td></tr>{% endfor %}</table>
{% if interactive %}{{ div_random }}{% else %}<img alt="exceedance rate against each asymmetry" src="data:image/png;base64,{{ fig_random }}">{% endif %}{% endif %}

<h2>Twist test (EN 14363, standing on a twisted track)</h2>
<p id="twist" class="verdict {{ 'safe' if twist and twist.safe else 'unsafe' }}">{{ twist_verdict }}</p>
{% if twist %}<table><tr><th class="l">wheel</th><th>Q0 (kN)</th><th>Q twisted (kN)</th><th>dQ/Q0</th></tr>
{% for w in twist.wheels %}<tr><td class="l">{{ w.name }}</td><td>{{ '%.2f'|format(w.static_load_n/1e3) }}</td>
<td>{{ '%.2f'|format(w.twisted_load_n/1e3) }}</td><td>{{ '%.3f'|format(w.unloading_ratio) }}</td></tr>{% endfor %}</table>
<p class="note">Permissible centre-of-gravity offsets under the twist test:</p>
<table><tr><th class="l">asymmetry</th><th>current</th><th>permissible</th><th class="l">critical wheel at the ends</th></tr>
{% for r in twist_ranges %}<tr><td class="l">{{ r.param }}</td><td>{{ '%.4g'|format(r.value) }}</td><td>{{ r.text }}</td>
<td class="l">{{ r.critical }}</td></tr>{% endfor %}</table>
<p class="note">Limit twists from the bases as commonly quoted for EN 14363 (7 per mille below 4 m,
20/2a + 2 from 4 to 20 m, 3 above); not yet checked against the standard's text.</p>{% endif %}

<h2>Natural modes</h2>
<table><tr><th>#</th><th>f (Hz)</th><th>omega (rad/s)</th><th class="l">name</th>{% if damped %}<th>zeta</th>{% endif %}</tr>
{% for m in modes %}<tr><td>{{ loop.index }}</td><td>{{ '%.4f'|format(m.f) }}</td><td>{{ '%.3f'|format(m.w) }}</td>
<td class="l">{{ m.name }}</td>{% if damped %}<td>{{ '%.3f'|format(m.zeta) }}</td>{% endif %}</tr>{% endfor %}</table>
<p>Uncoupled groups: {% for g in groups %}<b>{{ g.name }}</b> ({{ g.coordinates|join(', ') }}){{ '; ' if not loop.last }}{% endfor %}</p>
{% if interactive %}<p class="note">Each mode moves through one period: press play, or drag the phase; drag a scene to turn it.</p>
<div class="modes">{% for d in div_modes %}<div class="mode">{{ d }}</div>{% endfor %}</div>
{% else %}<img alt="mode shapes" src="data:image/png;base64,{{ fig_modes }}">{% endif %}

<h2>Static wheel loads</h2>
<table><tr><th class="l">wheel</th><th>X (m)</th><th>Y (m)</th><th>Q0 (kN)</th></tr>
{% for w in static %}<tr><td class="l">{{ w.name }}</td><td>{{ '%.3f'|format(w.at[0]) }}</td><td>{{ '%.3f'|format(w.at[1]) }}</td>
<td>{{ '%.3f'|format(w.load_n/1e3) }}</td></tr>{% endfor %}</table>
<p class="note">Total weight {{ '%.2f'|format(total_weight/1e3) }} kN. asymdyn {{ version }}.</p>
{{ render_script }}
</body></html>
"""


def png_base64(draw, *args) -> str:
    """Run a plotting function that writes a PNG path and return the PNG as base64.

    Parameters
    ----------
    draw : callable
        ``draw(*args, path)`` writes a PNG.
    *args
        Its arguments before the path.

    Returns
    -------
    str
        The PNG, base64.
    """
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "fig.png"
        draw(*args, p)
        return base64.b64encode(p.read_bytes()).decode()


def write_report(directory: str | os.PathLike, context: dict, template: str = TEMPLATE) -> Path:
    """Render the report into `directory`/index.html (atomically).

    Parameters
    ----------
    directory : path-like
        Folder of ``index.html`` (made if missing).
    context : dict
        :func:`asymdyn.report.vehicle_html.report_context` (or the carrier's).
    template : str
        The jinja2 template: the vehicle report's, or
        :data:`asymdyn.report.carrier_html.TEMPLATE`.

    Returns
    -------
    Path
        ``index.html``.
    """
    from markupsafe import Markup

    html = (
        jinja2.Environment(autoescape=True)
        .from_string(template)
        .render(style=Markup(STYLE), render_script=Markup(RENDER_SCRIPT), **context)
    )
    return write_atomic(Path(directory) / "index.html", html)


def ranges_figure(results, path) -> Path:
    """Small multiples: worst dQ/Q0 across each asymmetry's range.

    Parameters
    ----------
    results : sequence of PermissibleRange
    path : path-like
        PNG file to write.

    Returns
    -------
    Path
        The file written.
    """
    import matplotlib.pyplot as plt

    n = len(results)
    cols = 3
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(13, 3.3 * rows), squeeze=False)
    for ax, r in zip(axes.ravel(), results):
        x, y = r.scan.values[:, 0], r.scan.worst_ratio
        ax.plot(x, y, ".-", ms=3)
        ax.axhline(r.limit, color="red", ls="--", lw=1)
        ax.axvline(r.value, color="black", lw=1)
        lo, hi = r.permissible
        ax.axvspan(
            lo if lo is not None else r.range[0], hi if hi is not None else r.range[1], color="green", alpha=0.12
        )
        ax.set_title(r.param, fontsize=9)
        ax.set_ylabel(f"max {r.label}", fontsize=8)
        if r.label != "dQ/Q0":  # a rate spanning decades (random track)
            ax.set_yscale("log")
        ax.tick_params(labelsize=7)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    fig.tight_layout()
    return save_figure(fig, path, dpi=90)
