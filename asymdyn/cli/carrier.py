"""The ``asymdyn carrier`` commands: equations, simulate, inverse and the carrier's main
job, run. Each parses its flags, calls :mod:`asymdyn.carrier` and prints the result."""

from __future__ import annotations

from pathlib import Path

import click

from asymdyn.cli.console import draw, emit_json, err, file_backend, out, progress
from asymdyn.cli.options import (
    FIGURE_SUFFIXES,
    Group,
    at_least,
    inverse_options,
    output_path,
    parse_rates,
    positive,
    report_option,
    static_option,
)
from asymdyn.defaults import CARRIER_ATOL, CARRIER_RTOL
from asymdyn.errors import NotSolved


@click.group("carrier", cls=Group)
def carrier_group():
    """A carrier driven by unbalanced flywheels, after "Equations of Motion of a Carrier
    Supporting Dynamically Unbalanced and Asymmetric Flywheels in an Inertial Medium"
    (Prikl. Mat. Mekh. 51(5), 1987; the carrier paper): equations, forward motion,
    inverse problem."""


@carrier_group.command("equations")
@click.argument("carrier_file")
@click.option("--json", "as_json", is_flag=True, help="print JSON (the document of docs/commands.md)")
def carrier_equations_cmd(carrier_file, as_json):
    """K1, M1, I, J, F1, V and dV/dt (eq. 8 of the carrier paper) at the initial state."""
    import numpy as np

    from asymdyn import carrier

    doc = carrier.initial_equations(carrier.load_carrier(carrier_file)).to_dict()
    if as_json:
        emit_json(doc)
        return
    with np.printoptions(precision=5, suppress=False, linewidth=140):
        for key in ("K1", "M1", "I", "J", "F1", "V", "acceleration"):
            out.print(f"{key} =\n{np.array(doc[key])}", markup=False)


@carrier_group.command("simulate")
@click.argument("carrier_file")
@click.option("--duration", type=float, required=True, help="s")
@click.option("--dt", type=float, default=0.001, show_default=True, help="output step, s")
@click.option("--json", "as_json", is_flag=True, help="print a JSON summary")
@click.option("--out", "out_file", callback=output_path("file", (".nc",)), help="write the time histories to netCDF")
@click.option(
    "--plot", callback=output_path("file", FIGURE_SUFFIXES), help="draw displacement, rotation, flywheel rates"
)
@click.option("--rtol", type=float, default=CARRIER_RTOL, show_default=True, callback=positive, help="of DOP853")
@click.option("--atol", type=float, default=CARRIER_ATOL, show_default=True, callback=positive, help="of DOP853")
def carrier_simulate_cmd(carrier_file, duration, dt, as_json, out_file, plot, rtol, atol):
    """Forward motion for the flywheel programmes of the file."""
    from asymdyn import carrier

    system = carrier.load_carrier(carrier_file)
    with err.status("integrating the carrier ..."):
        run = carrier.simulate(system, duration, dt, rtol=rtol, atol=atol)
    if out_file:
        run.to_netcdf(out_file)
        err.print(f"wrote {out_file}")
    from asymdyn.report.carrier_plot import plot_carrier

    draw(plot, lambda path: plot_carrier(run.dataset, path))
    if as_json:
        emit_json(run.to_dict())
        return
    out.print(run.describe(), markup=False)


@carrier_group.command("inverse")
@click.argument("carrier_file")
@click.argument("motion_file")
@click.option("--json", "as_json", is_flag=True, help="print JSON (with the programme)")
@click.option(
    "--plot", callback=output_path("file", FIGURE_SUFFIXES), help="draw the forward check and the flywheel rates"
)
@click.option("--out", "out_file", callback=output_path("file", (".nc",)), help="write the programme to netCDF")
@click.option(
    "--tables",
    "tables_dir",
    callback=output_path("folder"),
    help="write one CSV per flywheel (t,phi,rate,acceleration) for spin = {kind = 'table'}",
)
@inverse_options
@click.option(
    "--max-iterations", type=int, default=30, show_default=True, callback=at_least(1), help="of the final solve"
)
@click.option(
    "--window",
    type=int,
    default=None,
    callback=at_least(4),
    help="samples marched between windowed solves (default 40; fewer for faster flywheels)",
)
def carrier_inverse_cmd(
    carrier_file, motion_file, as_json, plot, out_file, tables_dir, initial_rates, rtol, max_iterations, window
):
    """Programmed rotation: the flywheel programme that makes the carrier move as MOTION_FILE says.

    Exit status 0 when solved to --rtol, 3 when solved with a residual above it (the
    programme is written out all the same), 2 for bad input.
    """
    from asymdyn import carrier

    system = carrier.load_carrier(carrier_file)
    motion = carrier.load_motion(motion_file)
    rates = parse_rates(initial_rates)
    with progress("solving I phi'' + J phi' = P(t) over the horizon, then forward") as advance:
        sol = carrier.programmed_rotation(
            system,
            motion,
            rtol=rtol,
            initial_rates=rates,
            max_iterations=max_iterations,
            window=window,
            progress=advance,
        )
    if out_file:
        sol.to_netcdf(out_file)
        err.print(f"wrote {out_file}")
    if tables_dir:
        paths = sol.write_tables(tables_dir)
        err.print(f"wrote {len(paths)} tables to {tables_dir}")
    forward = sol.forward
    if forward is not None:
        from asymdyn.report.carrier_plot import plot_carrier

        draw(
            plot,
            lambda path: plot_carrier(
                forward.dataset,
                path,
                prescribed=sol.prescribed,
                title="forward run of the programme found (prescribed dashed)",
            ),
        )
    if as_json:
        emit_json(sol.to_dict())
    else:
        out.print(sol.describe(), markup=False)
    if not sol.solved:
        doc = sol.to_dict()
        raise NotSolved(f"{doc['stopped_because']} (worst at t = {doc['worst_residual_at_s']:.6g} s)")


@carrier_group.command("run")
@click.argument("carrier_file")
@click.argument("motion_file", required=False)
@report_option("carrier-report")
@click.option(
    "--duration",
    type=float,
    default=None,
    callback=positive,
    help="of the forward run, s (default: the motion's, else 1)",
)
@click.option(
    "--dt", type=float, default=None, callback=positive, help="output step, s (default: the motion's, else 0.001)"
)
@inverse_options
@static_option
def carrier_run_cmd(carrier_file, motion_file, report_dir, duration, dt, initial_rates, rtol, static_figures):
    """The carrier's main job: its description and equations, the forward motion of the
    file's programmes, and with MOTION_FILE the flywheel programme that makes the carrier
    move so (the inverse, checked forward) -- printed and written as an HTML report.

    Exit status 0; 3 when the inverse misses --rtol (the report is written all the same).
    """
    from asymdyn import carrier
    from asymdyn.carrier.job import carrier_job
    from asymdyn.report.carrier_html import TEMPLATE, carrier_report_context
    from asymdyn.report.page import write_report

    system = carrier.load_carrier(carrier_file)
    motion = carrier.load_motion(motion_file) if motion_file else None
    rates = parse_rates(initial_rates)
    with progress("forward motion" + (", the inverse and its check" if motion else "")) as advance:
        job = carrier_job(system, motion, duration, dt, rtol=rtol, initial_rates=rates, progress=advance)
    out.rule(f"asymdyn carrier run: {Path(carrier_file).name}")
    doc = job.summary()
    out.print(
        f"{doc['flywheels']} flywheels, {doc['mounts']} mounts, total mass {doc['total_mass_kg']:.6g} kg", markup=False
    )
    out.print("forward: " + job.forward.describe(), markup=False)
    if job.inverse is not None:
        out.print("inverse: " + job.inverse.describe(), markup=False)
    if static_figures:
        file_backend()
    with err.status("drawing the report ..."):
        ctx = carrier_report_context(job, Path(carrier_file).name, interactive=not static_figures)
        path = write_report(report_dir, ctx, TEMPLATE)
    out.print(f"report: {path}")
    if not job.solved:
        d = doc["inverse"]
        raise NotSolved(f"{d['stopped_because']} (worst at t = {d['worst_residual_at_s']:.6g} s)")
