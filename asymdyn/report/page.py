"""The frame both reports share (``asymdyn run``, ``asymdyn carrier run``): one style
sheet, the script that marks what drew, figures embedded as data (no file beside the
page needed), and the one atomic writer of a report from its jinja2 template and
context. The templates and contexts are the reports' own (:mod:`asymdyn.report.vehicle_html`,
:mod:`asymdyn.report.carrier_html`)."""

from __future__ import annotations

import base64
import os
import tempfile
from pathlib import Path

import jinja2

from asymdyn.io import write_atomic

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


def png_base64(draw, *args, **kwargs) -> str:
    """Run a plotting function, writing its PNG, and return the PNG as base64.

    Parameters
    ----------
    draw : callable
        A ``plot_*`` function: ``draw(*args, path=..., **kwargs)`` writes a PNG to the
        path (and closes the figure it made).
    *args
        Its arguments before the path.
    **kwargs
        Its keyword arguments (``title=...``).

    Returns
    -------
    str
        The PNG, base64.
    """
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "fig.png"
        draw(*args, path=p, **kwargs)
        return base64.b64encode(p.read_bytes()).decode()


def write_report(directory: str | os.PathLike, context: dict, template: str) -> Path:
    """Render the report into `directory`/index.html (atomically).

    Parameters
    ----------
    directory : path-like
        Folder of ``index.html`` (made if missing).
    context : dict
        :func:`asymdyn.report.vehicle_html.report_context` (or the carrier's).
    template : str
        The jinja2 template: :data:`asymdyn.report.vehicle_html.TEMPLATE` or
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
