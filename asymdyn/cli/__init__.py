"""The ``asymdyn`` command.

Exit status: 0 done, 2 bad input (one message on stderr, no traceback), 1 a bug.
"""

from __future__ import annotations

import contextlib
import json
import math
import sys
import tempfile
from pathlib import Path

import click
import numpy as np
from rich.console import Console

from asymdyn.defaults import CARRIER_ATOL, CARRIER_RTOL, Q0_REFERENCE, RANDOM_RISK_PER_KM, UNLOADING_LIMIT
from asymdyn.errors import InputError, NotSolved
from asymdyn.report import tables
from asymdyn.vehicle import presets
from asymdyn.vehicle.analysis.modal import group_coupling, modes
from asymdyn.vehicle.analysis.static import static_state
from asymdyn.vehicle.assemble import assemble
from asymdyn.vehicle.files import load_vehicle
from asymdyn.vehicle.safety.criteria import CRITERIA

out = Console(highlight=False)
out.width = max(out.width, 120)  # tables stay readable when piped (rich defaults to 80)
err = Console(stderr=True, highlight=False)


def _resolve(spec: str, what: str, builtin_names, builtin, load):
    """A file if one exists at `spec`, else the built-in of that name."""
    if Path(spec).exists():
        return load(spec)
    if spec in builtin_names():
        return builtin(spec)
    raise InputError(what, f"{spec!r}: no such file, nor a built-in one ({', '.join(builtin_names())})")


def _vehicle(spec: str):
    """A vehicle file, or the name of a preset."""
    return _resolve(spec, "VEHICLE", presets.preset_names, presets.preset, load_vehicle)


def _scenario(spec: str, vehicle=None):
    """A scenario file, or the name of a built-in scenario -- whose output points, the
    coach's, are moved onto `vehicle`'s body where they miss it (said on stderr)."""
    from asymdyn.vehicle.track import scenarios
    from asymdyn.vehicle.track.scenario import load_scenario

    sc = _resolve(spec, "SCENARIO", scenarios.scenario_names, scenarios.builtin_scenario, load_scenario)
    if vehicle is not None and not Path(spec).exists():
        fitted = scenarios.fitted_to(sc, vehicle)
        if fitted is not sc:
            where = ", ".join(f"{p.body}@{p.at[0]:g},{p.at[1]:g}" for p in fitted.output.points)
            err.print(
                f"the built-in scenario's output points are the coach's; on {vehicle.name}: {where}", markup=False
            )
        sc = fitted
    return sc


def _draw(path, draw) -> None:
    """Draw to `path` when one was asked for (`draw` takes the path) and say so on stderr."""
    if path:
        _file_backend()
        draw(path)
        err.print(f"wrote {path}")


def _file_backend() -> None:
    """The command line draws to files only: matplotlib's file backend. The library leaves
    the backend to its user, so that a notebook keeps its inline figures."""
    import matplotlib

    matplotlib.use("Agg")


def _flag(param) -> str:
    """The flag as the user typed it (``--bogie-twist``, not the parameter's name)."""
    return max(param.opts, key=len)


def _positive(ctx, param, value):
    """A finite number > 0 (NaN would print as invalid JSON, a negative tolerance means nothing)."""
    if value is not None and not (math.isfinite(value) and value > 0):
        raise InputError(_flag(param), f"must be a finite number > 0, got {value}")
    return value


def _limit(ctx, param, value):
    """An unloading-ratio limit: in (0, 1] (dQ/Q0 = 1 is the wheel's load gone; above it
    the limit could never be reached with the wheel on the rail)."""
    if value is not None and not (math.isfinite(value) and 0 < value <= 1):
        raise InputError(_flag(param), f"must be a ratio in (0, 1] (dQ/Q0; 1 = the load gone), got {value}")
    return value


def _at_least(n: int):
    def check(ctx, param, value):
        if value is not None and value < n:
            raise InputError(_flag(param), f"must be >= {n}, got {value}")
        return value

    return check


def _inverse_rtol(ctx, param, value):
    """The inverse's tolerance: from RTOL_FLOOR (rounding) up to 1, checked before any work."""
    from asymdyn.carrier.inverse import RTOL_FLOOR

    if not (RTOL_FLOOR <= value < 1):
        raise InputError("--rtol", f"expected a tolerance from {RTOL_FLOOR:g} to 1, got {value!r}")
    return value


def _finite(ctx, param, value):
    if value is not None and not math.isfinite(value):
        raise InputError(_flag(param), f"must be a finite number, got {value}")
    return value


FIGURE_SUFFIXES = (".png", ".pdf", ".svg", ".jpg", ".jpeg")


def _output(kind: str, suffixes: tuple[str, ...] = ()):
    """A callback that checks an output path before any work: its folder can be made and
    written, it is not a folder (or a file, for a folder), and its suffix fits."""

    def check(ctx, param, value):
        if value is None or value == "-":
            return value
        name = _flag(param)
        path = Path(value)
        if kind == "file" and path.is_dir():
            raise InputError(name, f"{value!r} is a folder; a file is expected")
        if kind == "folder" and path.exists() and not path.is_dir():
            raise InputError(name, f"{value!r} is a file; a folder is expected")
        if suffixes and path.suffix.lower() not in suffixes:
            raise InputError(name, f"{value!r}: expected a file ending in {', '.join(suffixes)}")
        folder = (path if kind == "folder" else path.parent).absolute()
        existing = next(p for p in (folder, *folder.parents) if p.exists())
        if not existing.is_dir():
            raise InputError(name, f"{value!r}: {str(existing)!r} is a file, so no folder can be made under it")
        _probe(folder, name, value)
        return value

    return check


def _probe(folder: Path, name: str, value: str) -> None:
    """Make sure a file can be written in `folder` (made if missing), leaving nothing behind:
    the missing folders and a temporary file are made and removed at once."""
    made: list[Path] = []
    try:
        for p in reversed([folder, *folder.parents]):
            if not p.exists():
                p.mkdir()
                made.append(p)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise InputError(name, f"{value!r} cannot be written ({exc.strerror or exc.__class__.__name__})") from None
    finally:
        for p in reversed(made):
            p.rmdir()


def _emit_json(doc: dict) -> None:
    click.echo(json.dumps(doc, indent=2))


_reference_option = click.option(
    "--reference",
    type=click.Choice(["axle", "wheel"]),
    default=Q0_REFERENCE,
    show_default=True,
    help="Q0 of dQ/Q0: the mean static load of the wheel's wheelset (EN 14363: static imbalance counts), "
    "or the wheel's own",
)


_unsprung_option = click.option(
    "--no-unsprung",
    "no_unsprung",
    is_flag=True,
    help="leave the wheels' inertia m_w h'' out of the wheel loads (kept whenever [[wheels]] give masses)",
)


_contact_option = click.option(
    "--contact",
    type=click.Choice(["bilateral", "unilateral"]),
    default="bilateral",
    show_default=True,
    help="unilateral: a wheel whose load reaches zero lifts off and lands again (flying as a body when it has a mass)",
)


# -- commands -------------------------------------------------------------------------
@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="asymdyn")
@click.option(
    "--max-memory",
    default=None,
    help="memory a request may use before it is refused ('2 GB', '512 MiB'; default 6 GiB)",
)
def cli(max_memory):
    """asymdyn: dynamics of asymmetric vehicles and carriers.

    VEHICLE is a vehicle TOML file or the name of a preset
    (paper-9dof, paper-9dof-asymmetric, road-2axle).
    """
    if max_memory is not None:
        from asymdyn.validation import memory_budget

        memory_budget(max_memory)


@cli.command("preset")
@click.argument("name", required=False)
@click.option("-o", "--output", callback=_output("file"), help="file to write (default NAME.toml; '-' for stdout)")
@click.option("--list", "list_", is_flag=True, help="list the presets")
def preset_cmd(name, output, list_):
    """Write a built-in vehicle as a TOML file to edit."""
    if list_ or not name:
        for p in presets.preset_names():
            click.echo(p)
        return
    text = presets.preset_text(name)
    if output == "-":
        click.echo(text, nl=False)
        return
    path = presets.write_preset(name, output or f"{name}.toml")
    err.print(f"wrote {path}")


@cli.command("modes")
@click.argument("vehicle")
@click.option("--json", "as_json", is_flag=True, help="print JSON (SPEC shape)")
@click.option("--plot", callback=_output("file", FIGURE_SUFFIXES), help="draw the mode shapes to a PNG file")
def modes_cmd(vehicle, as_json, plot):
    """Natural frequencies, mode shapes, names and uncoupled groups."""
    v = _vehicle(vehicle)
    system = assemble(v)
    m = modes(system)
    from asymdyn.report.modes_plot import plot_modes

    _draw(plot, lambda path: plot_modes(m, system, path))
    if as_json:
        _emit_json(m.to_dict())
        return
    out.print(tables.modes_table(m))
    out.print(tables.groups_table(m))


@cli.command("static")
@click.argument("vehicle")
@click.option("--json", "as_json", is_flag=True, help="print JSON (SPEC shape)")
def static_cmd(vehicle, as_json):
    """Static equilibrium: wheel loads and spring deflections."""
    v = _vehicle(vehicle)
    st = static_state(v)
    if as_json:
        _emit_json(st.to_dict())
        return
    out.print(tables.static_table(st))
    out.print(tables.spring_table(st))


@cli.command("equations")
@click.argument("vehicle")
@click.option("--latex", is_flag=True, help="print LaTeX instead of plain text")
@click.option("--numeric", is_flag=True, help="substitute every number (exact rationals)")
@click.option(
    "--symbolic",
    "symbolic",
    multiple=True,
    metavar="PATH",
    help="keep only these parameters symbolic (repeatable), e.g. bodies.body.cog.y",
)
@click.option("--notation", type=click.Choice(["paths", "paper"]), help="symbol names (default: the vehicle's)")
def equations_cmd(vehicle, latex, numeric, symbolic, notation):
    """Equations of motion derived symbolically (Lagrange, SymPy)."""
    from asymdyn.vehicle.lagrange import derive

    v = _vehicle(vehicle)
    which = () if numeric else (symbolic or "all")
    with err.status("deriving the equations of motion (SymPy) ..."):
        eq = derive(v, which, notation)
    click.echo(eq.text(latex=latex))


@cli.command("laplace")
@click.argument("vehicle")
@click.option("--json", "as_json", is_flag=True, help="print JSON")
def laplace_cmd(vehicle, as_json):
    """The paper's analytic route for the undamped vehicle: D(p) coefficients, natural
    frequencies with multiplicity, and the partial-fraction table L_ji,k (eqs. 15-26)."""
    from asymdyn.vehicle.analysis.laplace import laplace_route

    with err.status("exact characteristic polynomial and partial fractions (SymPy) ..."):
        route = laplace_route(_vehicle(vehicle))
    if as_json:
        _emit_json(route.to_dict())
        return
    for item in tables.laplace_tables(route):
        out.print(item)


@cli.command("frf")
@click.argument("vehicle")
@click.option(
    "--speed", type=str, default="30 m/s", show_default=True, help="running speed (number in m/s, or with units)"
)
@click.option(
    "--output",
    "names",
    multiple=True,
    metavar="NAME",
    help="outputs to show: a coordinate (body.w) or a wheel ('wheel 1L'); default body coordinates and wheels",
)
@click.option("--fmin", type=float, default=0.1, show_default=True, callback=_finite, help="Hz")
@click.option("--fmax", type=float, default=30.0, show_default=True, callback=_finite, help="Hz")
@click.option("--json", "as_json", is_flag=True, help="print JSON")
@click.option("--plot", callback=_output("file", FIGURE_SUFFIXES), help="draw |FRF| against frequency to a PNG")
def frf_cmd(vehicle, speed, names, fmin, fmax, as_json, plot):
    """Frequency response from the left and right profile at a speed."""
    from asymdyn import units
    from asymdyn.vehicle.analysis.frequency import profile_response

    v = _vehicle(vehicle)
    try:
        try:
            value = float(speed)
        except ValueError:
            value = speed  # a string with units
        vel = units.to_si(value, units.SPEED)
    except ValueError as exc:
        raise InputError("--speed", str(exc)) from None
    res = profile_response(assemble(v), vel, names, fmin, fmax)
    from asymdyn.report.frf_plot import plot_frf

    _draw(plot, lambda path: plot_frf(res, path, f"{v.name} at {vel * 3.6:.0f} km/h: response per metre of profile"))
    if as_json:
        _emit_json(res.to_dict())
        return
    out.print(tables.frf_peak_table(res))


@cli.command("asymmetry")
@click.argument("vehicle")
@click.argument("scenario", required=False)
@click.option(
    "--param",
    "params",
    multiple=True,
    required=True,
    metavar="PATH",
    help="parameter to vary (once: permissible range; twice: a map), e.g. bodies.body.cog.y",
)
@click.option(
    "--range",
    "ranges",
    multiple=True,
    nargs=2,
    type=float,
    required=True,
    metavar="LO HI",
    help="range of each --param, in SI units",
)
@click.option(
    "--grid",
    type=int,
    default=None,
    callback=_at_least(2),
    help="points per parameter (map default 15, range default 41)",
)
@click.option(
    "--criterion",
    type=click.Choice(sorted(CRITERIA)),
    default="unloading",
    show_default=True,
    help="safety criterion (unloading: EN 14363 dQ/Q0)",
)
@click.option(
    "--limit", type=float, default=UNLOADING_LIMIT, show_default=True, callback=_limit, help="limit of the criterion"
)
@_reference_option
@click.option("--json", "as_json", is_flag=True, help="print JSON")
@click.option("--plot", callback=_output("file", FIGURE_SUFFIXES), help="draw the result to a PNG")
@click.option("--out", "out_dir", callback=_output("folder"), help="store the variants' table (Parquet folder)")
@click.option("--resume", is_flag=True, help="continue an interrupted sweep stored in --out")
@click.option(
    "--workers", type=int, default=None, callback=_at_least(1), help="run on a local Dask cluster of N worker processes"
)
@click.option("--scheduler", default=None, help="run on an existing Dask cluster (scheduler address)")
@click.option(
    "--risk",
    default=None,
    help="with --criterion random: the accepted rate of reaching the --limit level, '1e-4/km', or a probability "
    "over --length, '1e-3/run'",
)
@click.option("--length", default="10 km", show_default=True, help="the run of a '/run' risk (a length with units)")
@_unsprung_option
@_contact_option
def asymmetry_cmd(
    vehicle,
    scenario,
    params,
    ranges,
    grid,
    criterion,
    limit,
    reference,
    as_json,
    plot,
    out_dir,
    resume,
    workers,
    scheduler,
    risk,
    length,
    no_unsprung,
    contact,
):
    """Permissible asymmetry: the safe interval of one parameter, or the safe region of two.

    SCENARIO is a scenario file or a built-in one; the twist criterion (a static test)
    needs none.
    """
    from asymdyn.vehicle.search.asymmetry import ParameterSpace, asymmetry_map, map_grid, permissible_range, range_grid
    from asymdyn.vehicle.search.sweep import run_sweep

    if resume and not out_dir:
        raise InputError("--resume", "needs --out: the store of the sweep to resume")
    if workers is not None and scheduler:
        raise InputError("--workers", "give --workers (a local cluster) or --scheduler (an existing one), not both")
    if len(params) != len(ranges):
        raise InputError("--range", f"give one --range per --param ({len(params)} params, {len(ranges)} ranges)")
    if len(params) > 2:
        raise InputError("--param", "at most two parameters (a range or a map)")
    if not 0 < limit:
        raise InputError("--limit", f"must be > 0, got {limit}")
    static = hasattr(CRITERIA[criterion], "static_extremes")
    if scenario is None and not static:
        raise InputError("SCENARIO", f"the {criterion} criterion runs the vehicle over a scenario: give one")
    from asymdyn.vehicle.track.scenario import level_track

    scenario_only = [p for p in params if p in ("speed", "excitation.lr_ratio") or p.startswith(("left.", "right."))]
    if static and scenario_only:
        raise InputError(
            "--param",
            f"{scenario_only[0]} belongs to the scenario; the {criterion} criterion is a "
            "static test with no scenario: vary the vehicle's numbers (bodies..., springs...)",
        )
    sc = _scenario(scenario) if scenario is not None else level_track()
    space = ParameterSpace(_vehicle(vehicle), sc, unsprung=not no_unsprung, contact=contact)
    for p in params:
        space.check(p)
    if criterion == "random":  # the risk is its limit; --limit the dQ/Q0 level counted
        criterion = CRITERIA[criterion](limit=_risk_per_km(risk, length), level=limit, reference=reference)
    elif risk is not None:
        raise InputError("--risk", f"belongs to --criterion random, not {criterion}")
    else:
        criterion = CRITERIA[criterion](limit=limit, reference=reference)
    kw = dict(
        store=out_dir, resume=resume, workers=workers, scheduler=scheduler, criterion=criterion, progress=not as_json
    )
    if len(params) == 1:
        (p,), ((lo, hi),) = params, ranges
        pts = range_grid(space, p, lo, hi, grid or 41)
        scan = run_sweep(space, [p], pts[:, None], **kw)
        res = permissible_range(space, p, lo, hi, criterion, points=grid or 41, scan=scan)
        from asymdyn.report.asymmetry_plot import plot_range

        _draw(plot, lambda path: plot_range(res, path))
        if as_json:
            _emit_json(res.to_dict())
            return
        out.print(res.describe(), markup=False)
        return
    n = grid or 15
    if n < 2:
        raise InputError("--grid", f"must be >= 2, got {n}")
    table = run_sweep(space, list(params), map_grid(ranges[0], ranges[1], n), **kw)
    res = asymmetry_map(space, params[0], ranges[0], params[1], ranges[1], n, criterion, table=table)
    from asymdyn.report.asymmetry_plot import plot_map

    _draw(plot, lambda path: plot_map(res, path))
    if as_json:
        _emit_json(res.to_dict())
        return
    out.print(res.describe(), markup=False)


def _report_option(default: str):
    """--report DIR: the folder of a report's index.html, checked before any work."""
    return click.option(
        "--report",
        "report_dir",
        callback=_output("folder"),
        default=default,
        show_default=True,
        help="folder of the HTML report (index.html)",
    )


_static_option = click.option(
    "--static", "static_figures", is_flag=True, help="PNG figures instead of interactive ones (plotly)"
)


def _inverse_options(f):
    """--initial-rates and --rtol of the inverse problem (carrier inverse, carrier run)."""
    f = click.option(
        "--rtol",
        type=float,
        default=1e-8,
        show_default=True,
        callback=_inverse_rtol,
        help="tolerance on the inverse's relative residual",
    )(f)
    return click.option(
        "--initial-rates",
        "initial_rates",
        default=None,
        help="phi'(0) of every flywheel, rad/s, comma-separated (default: the file's programmes at t = 0)",
    )(f)


@cli.group("carrier")
def carrier_group():
    """A carrier driven by unbalanced flywheels (seed 001): equations, forward motion, inverse problem."""


@carrier_group.command("equations")
@click.argument("carrier_file")
@click.option("--json", "as_json", is_flag=True, help="print JSON (SPEC shape)")
def carrier_equations_cmd(carrier_file, as_json):
    """K1, M1, I, J, F1, V and dV/dt (eq. 8) at the initial state."""
    from asymdyn import carrier

    doc = carrier.initial_equations(carrier.load_carrier(carrier_file)).to_dict()
    if as_json:
        _emit_json(doc)
        return
    np.set_printoptions(precision=5, suppress=False, linewidth=140)
    for key in ("K1", "M1", "I", "J", "F1", "V", "acceleration"):
        out.print(f"{key} =\n{np.array(doc[key])}", markup=False)


@carrier_group.command("simulate")
@click.argument("carrier_file")
@click.option("--duration", type=float, required=True, help="s")
@click.option("--dt", type=float, default=0.001, show_default=True, help="output step, s")
@click.option("--json", "as_json", is_flag=True, help="print a JSON summary")
@click.option("--out", "out_file", callback=_output("file", (".nc",)), help="write the time histories to netCDF")
@click.option("--plot", callback=_output("file", FIGURE_SUFFIXES), help="draw displacement, rotation, flywheel rates")
@click.option("--rtol", type=float, default=CARRIER_RTOL, show_default=True, callback=_positive, help="of DOP853")
@click.option("--atol", type=float, default=CARRIER_ATOL, show_default=True, callback=_positive, help="of DOP853")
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

    _draw(plot, lambda path: plot_carrier(run.dataset, path))
    if as_json:
        _emit_json(run.to_dict())
        return
    out.print(run.describe(), markup=False)


@carrier_group.command("inverse")
@click.argument("carrier_file")
@click.argument("motion_file")
@click.option("--json", "as_json", is_flag=True, help="print JSON (with the programme)")
@click.option("--plot", callback=_output("file", FIGURE_SUFFIXES), help="draw the forward check and the flywheel rates")
@click.option("--out", "out_file", callback=_output("file", (".nc",)), help="write the programme to netCDF")
@click.option(
    "--tables",
    "tables_dir",
    callback=_output("folder"),
    help="write one CSV per flywheel (t,phi,rate,acceleration) for spin = {kind = 'table'}",
)
@_inverse_options
@click.option(
    "--max-iterations", type=int, default=30, show_default=True, callback=_at_least(1), help="of the final solve"
)
@click.option(
    "--window",
    type=int,
    default=None,
    callback=_at_least(4),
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
    rates = _rates(initial_rates)
    with _fraction_progress("solving I phi'' + J phi' = P(t) over the horizon, then forward") as progress:
        sol = carrier.programmed_rotation(
            system,
            motion,
            rtol=rtol,
            initial_rates=rates,
            max_iterations=max_iterations,
            window=window,
            progress=progress,
        )
    if out_file:
        sol.to_netcdf(out_file)
        err.print(f"wrote {out_file}")
    if tables_dir:
        paths = sol.write_tables(tables_dir)
        err.print(f"wrote {len(paths)} tables to {tables_dir}")
    if sol.forward is not None:
        from asymdyn.report.carrier_plot import plot_carrier

        _draw(
            plot,
            lambda path: plot_carrier(
                sol.forward.dataset,
                path,
                prescribed=sol.prescribed,
                title="forward run of the programme found (prescribed dashed)",
            ),
        )
    if as_json:
        _emit_json(sol.to_dict())
    else:
        out.print(sol.describe(), markup=False)
    if not sol.solved:
        doc = sol.to_dict()
        raise NotSolved(f"{doc['stopped_because']} (worst at t = {doc['worst_residual_at_s']:.6g} s)")


@carrier_group.command("run")
@click.argument("carrier_file")
@click.argument("motion_file", required=False)
@_report_option("carrier-report")
@click.option(
    "--duration",
    type=float,
    default=None,
    callback=_positive,
    help="of the forward run, s (default: the motion's, else 1)",
)
@click.option(
    "--dt", type=float, default=None, callback=_positive, help="output step, s (default: the motion's, else 0.001)"
)
@_inverse_options
@_static_option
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
    rates = _rates(initial_rates)
    with _fraction_progress("forward motion" + (", the inverse and its check" if motion else "")) as progress:
        job = carrier_job(system, motion, duration, dt, rtol=rtol, initial_rates=rates, progress=progress)
    out.rule(f"asymdyn carrier run: {Path(carrier_file).name}")
    doc = job.summary()
    out.print(
        f"{doc['flywheels']} flywheels, {doc['mounts']} mounts, total mass {doc['total_mass_kg']:.6g} kg", markup=False
    )
    out.print("forward: " + job.forward.describe(), markup=False)
    if job.inverse is not None:
        out.print("inverse: " + job.inverse.describe(), markup=False)
    if static_figures:
        _file_backend()
    with err.status("drawing the report ..."):
        ctx = carrier_report_context(job, Path(carrier_file).name, interactive=not static_figures)
        path = write_report(report_dir, ctx, TEMPLATE)
    out.print(f"report: {path}")
    if not job.solved:
        d = doc["inverse"]
        raise NotSolved(f"{d['stopped_because']} (worst at t = {d['worst_residual_at_s']:.6g} s)")


@contextlib.contextmanager
def _fraction_progress(label: str):
    """A bar on stderr for work that reports the fraction done; yields its callback."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    with Progress(
        TextColumn(label),
        BarColumn(),
        TextColumn("{task.percentage:>3.0f}%"),
        TimeElapsedColumn(),
        console=err,
        transient=True,
    ) as bar:
        task = bar.add_task(label, total=1.0)
        yield lambda fraction: bar.update(task, completed=float(fraction))


def _rates(text: str | None) -> list[float] | None:
    """--initial-rates: comma-separated numbers, or None."""
    if text is None:
        return None
    try:
        return [float(x) for x in text.split(",")]
    except ValueError:
        raise InputError("--initial-rates", f"expected comma-separated numbers, got {text!r}") from None


@cli.command("simulate")
@click.argument("vehicle")
@click.argument("scenario")
@click.option("--json", "as_json", is_flag=True, help="print JSON (SPEC shape)")
@click.option("--out", "out_file", callback=_output("file", (".nc",)), help="write the time histories to netCDF")
@click.option(
    "--plot", callback=_output("file", FIGURE_SUFFIXES), help="draw profiles, wheel loads, accelerations to a PNG"
)
@click.option(
    "--limit", type=float, default=None, callback=_limit, help="unloading-ratio limit (default 0.6, EN 14363)"
)
@_reference_option
@_unsprung_option
@_contact_option
@click.option(
    "--stream/--no-stream",
    default=None,
    help="keep no histories, only extremes, exceedances, load histograms and comfort (default: stream "
    "when the histories would not fit --max-memory; --no-stream refuses instead)",
)
def simulate_cmd(vehicle, scenario, as_json, out_file, plot, limit, reference, no_unsprung, contact, stream):
    """Response to track or road irregularities: wheel loads and safety verdict.

    SCENARIO is a scenario TOML file or a built-in one (bump-left, twist).
    """
    if stream and plot:
        raise InputError("--plot", "a streamed run keeps no histories to draw (drop --stream)")
    if plot:  # the figure needs the histories: refused by the memory budget rather than streamed
        stream = False
    from asymdyn.vehicle.analysis.response import simulate
    from asymdyn.vehicle.outputs import FIGURE_OUTPUTS

    v = _vehicle(vehicle)
    sc = _scenario(scenario, v)
    outputs = "all" if out_file else FIGURE_OUTPUTS if plot else None  # the file has every history
    with err.status("simulating ..."):
        r = simulate(
            v,
            sc,
            limit=limit,
            reference=reference,
            unsprung=not no_unsprung,
            contact=contact,
            outputs=outputs,
            stream=stream,
        )
    if r.summary is not None and not stream:
        err.print(
            f"streamed: the histories of {r.summary.samples:,} samples would not fit the memory budget "
            "(--max-memory); the extremes and verdict are exact, --out holds the summary"
        )
    if out_file:
        r.to_netcdf(out_file)
        err.print(f"wrote {out_file}")
    from asymdyn.report.response_plot import plot_response

    _draw(plot, lambda path: plot_response(r, path))
    if as_json:
        _emit_json(r.to_dict())
        return
    out.print(tables.safety_table(r.assessment))
    out.print(r.assessment.verdict())
    if r.assessment.flights:
        out.print(tables.flights_table(r.assessment))
    if r.comfort:
        out.print(tables.comfort_table(r.comfort))


@cli.command("twist")
@click.argument("vehicle")
@click.option("--json", "as_json", is_flag=True, help="print JSON")
@click.option(
    "--plot", callback=_output("file", FIGURE_SUFFIXES), help="draw the static and twisted wheel loads to a PNG"
)
@click.option(
    "--limit", type=float, default=UNLOADING_LIMIT, show_default=True, callback=_limit, help="unloading-ratio limit"
)
@_reference_option
@click.option(
    "--body-twist",
    type=float,
    default=None,
    callback=_finite,
    help="car-body twist g*, per mille (default: the limit of 2a*)",
)
@click.option(
    "--bogie-twist",
    type=float,
    default=None,
    callback=_finite,
    help="bogie twist g+, per mille (default: the limit of 2a+)",
)
def twist_cmd(vehicle, as_json, plot, limit, reference, body_twist, bogie_twist):
    """The EN 14363 twist test: static wheel loads on a twisted track, dQ/Q0 against the limit."""
    from asymdyn.vehicle.analysis.twist import twist_test

    if not limit > 0:
        raise InputError("--limit", f"must be > 0, got {limit}")
    result = twist_test(_vehicle(vehicle), reference, limit, body_twist, bogie_twist)
    from asymdyn.report.twist_plot import plot_twist

    _draw(plot, lambda path: plot_twist(result, path))
    if as_json:
        _emit_json(result.to_dict())
        return
    out.print(tables.twist_table(result))
    out.print(result.describe())


def _risk_per_km(risk: str | None, length: str) -> float:
    """'1e-4/km' -> 1e-4; '1e-3/run' over --length -> the Poisson rate per km."""
    import re

    from asymdyn.units import LENGTH, to_si

    if risk is None:
        raise InputError("--risk", "is required with --criterion random: '1e-4/km' or '1e-3/run'")
    m = re.fullmatch(r"\s*([0-9.eE+-]+)\s*(?:/|per)\s*(km|run)\s*", risk)
    if not m:
        raise InputError(
            "--risk", f"expected a rate per km ('1e-4/km') or a probability per run ('1e-3/run'), got {risk!r}"
        )
    try:
        value = float(m.group(1))
    except ValueError:
        raise InputError("--risk", f"{m.group(1)!r} is not a number") from None
    if not (np.isfinite(value) and value > 0):
        raise InputError("--risk", f"must be > 0, got {risk!r}")
    if m.group(2) == "km":
        return value
    if not value < 1:
        raise InputError("--risk", f"a probability per run must be < 1, got {value:g}")
    try:
        km = to_si(length, LENGTH) / 1e3
    except ValueError as exc:
        raise InputError("--length", f"expected a length such as '10 km', got {length!r} ({exc})") from None
    if not (np.isfinite(km) and km > 0):
        raise InputError("--length", f"must be a length > 0, got {length!r}")
    return float(-np.log1p(-value) / km)


@cli.command("export")
@click.argument("vehicle")
@click.option("--statespace", "path", callback=_output("file", (".npz",)), help="write A, B, C, D and the names")
@click.option(
    "--fmu",
    "fmu_path",
    callback=_output("file", (".fmu",)),
    help="write an FMI 2 co-simulation FMU (needs the extra asymdyn[fmi])",
)
@click.option(
    "--output",
    "outputs",
    multiple=True,
    help="outputs of the model (repeat): q, qd, qdd, spring_deflection, spring_force, wheel_load, h, hd, hdd"
    " [default: wheel_load; with --fmu, wheel_load and qdd]",
)
@_unsprung_option
def export_cmd(vehicle, path, fmu_path, outputs, no_unsprung):
    """The vehicle as a state-space model: x = (q, q'), inputs (h, h', h'') of every support,
    outputs from the static equilibrium (python-control, MATLAB, Modelica read the .npz);
    or as an FMU for co-simulation (inputs h_<support>, hd_, hdd_; total wheel loads)."""
    from asymdyn.vehicle.export import FMU_OUTPUTS, to_fmu, to_statespace

    if path is None and fmu_path is None:
        raise InputError("--statespace", "give --statespace FILE.npz, --fmu FILE.fmu, or both")
    v = _vehicle(vehicle)
    if path is not None:
        model = to_statespace(v, outputs=tuple(outputs) or ("wheel_load",), unsprung=not no_unsprung)
        model.save(path)
        err.print(f"wrote {path}: {len(model.states)} states, {len(model.inputs)} inputs, {len(model.outputs)} outputs")
    if fmu_path is not None:
        to_fmu(v, fmu_path, outputs=tuple(outputs) or FMU_OUTPUTS, unsprung=not no_unsprung)
        err.print(f"wrote {fmu_path}: FMI 2 co-simulation (runs with Python 3, NumPy and SciPy)")


@cli.command("random")
@click.argument("vehicle")
@click.argument("scenario")
@click.option("--length", default="10 km", show_default=True, help="run length L (a length with units, or m)")
@click.option("--json", "as_json", is_flag=True, help="print JSON")
@click.option("--plot", callback=_output("file", FIGURE_SUFFIXES), help="draw the wheel loads' spectra to a PNG")
@click.option(
    "--limit", type=float, default=UNLOADING_LIMIT, show_default=True, callback=_limit, help="unloading-ratio limit"
)
@_reference_option
@_unsprung_option
@click.option(
    "--monte-carlo",
    "seeds",
    type=int,
    default=0,
    callback=_at_least(0),
    help="also run N random-profile seeds in time as the independent check",
)
@click.option("--seconds", type=float, default=60.0, show_default=True, help="simulated time per seed, s")
@click.option(
    "--workers", type=int, default=None, callback=_at_least(1), help="the seeds on a local Dask cluster of N processes"
)
@click.option("--scheduler", default=None, help="the seeds on an existing Dask cluster (scheduler address)")
def random_cmd(
    vehicle, scenario, length, as_json, plot, limit, reference, no_unsprung, seeds, seconds, workers, scheduler
):
    """Wheel loads on random track from the response spectrum: sigma, crossing rates,
    Rice's rate of reaching the unloading level, the risk over a length, the expected
    largest dQ/Q0 (Davenport) and the 99.85th percentile of Q.

    SCENARIO must have random profiles (iso8608, fra, ore-b176).
    """
    from asymdyn.units import LENGTH, to_si
    from asymdyn.vehicle.analysis.spectral import wheel_load_statistics

    try:
        length_m = to_si(length, LENGTH)
    except ValueError as exc:
        raise InputError("--length", f"expected a length such as '10 km', got {length!r} ({exc})") from None
    if not (np.isfinite(length_m) and length_m > 0):
        raise InputError("--length", f"must be a length > 0, got {length!r}")
    if not (np.isfinite(seconds) and seconds > 5.0):
        raise InputError("--seconds", f"must be > 5 s (the first 5 s of each run settle), got {seconds!r}")
    if workers is not None and scheduler:
        raise InputError("--workers", "give --workers (a local cluster) or --scheduler (an existing one), not both")
    v, sc = _vehicle(vehicle), _scenario(scenario)
    stats = wheel_load_statistics(v, sc, length_m, limit, reference, not no_unsprung)
    mc = None
    if seeds:
        from asymdyn.vehicle.search.monte_carlo import monte_carlo

        with err.status(f"Monte Carlo: {seeds} seeds x {seconds:g} s ..."):
            mc = monte_carlo(v, sc, range(seeds), seconds, 5.0, limit, reference, not no_unsprung, workers, scheduler)
    from asymdyn.report.random_plot import plot_random

    _draw(plot, lambda path: plot_random(stats, path))
    if as_json:
        _emit_json(stats.to_dict(mc, seeds))
        return
    out.print(tables.random_table(stats))
    out.print(stats.describe())
    out.print(
        f"band {stats.band_hz[0]:.3g} .. {stats.band_hz[1]:.3g} Hz (the profile's wavelengths at this speed), "
        f"{stats.frequencies} frequencies"
    )
    if mc is not None:
        out.print(f"Monte Carlo over {seeds} seeds, {mc.seconds:g} s (spectral in brackets):")
        for j, w in enumerate(stats.wheels):
            out.print(
                f"  {w.name}: sigma {mc.sigma_n[j] / 1e3:.3f} ({w.sigma_n / 1e3:.3f}) kN, up-crossings "
                f"{mc.upcrossing_rate_hz[j]:.2f} ({w.upcrossing_rate_hz:.2f}) Hz, Q 99.85 % "
                f"{mc.q_99_85_n[j] / 1e3:.2f} ({w.q_99_85_n / 1e3:.2f}) kN, {int(mc.exceedances[j])} exceedances"
            )


@cli.command("run")
@click.argument("vehicle", required=False, default=presets.DEFAULT)
@click.argument("scenario", required=False, default="bump-left")
@_report_option("report")
@click.option(
    "--limit", type=float, default=UNLOADING_LIMIT, show_default=True, callback=_limit, help="unloading-ratio limit"
)
@_reference_option
@_unsprung_option
@_static_option
def run_cmd(vehicle, scenario, report_dir, limit, reference, no_unsprung, static_figures):
    """The main job (default: the asymmetric 9-DOF coach over a bump under the left
    wheels): modes and groups, static wheel loads, the response and its safety
    verdict, the permissible range of each asymmetry and a two-asymmetry map,
    printed and written as a self-contained HTML report."""
    from asymdyn.report.page import write_report
    from asymdyn.report.vehicle_html import report_context
    from asymdyn.vehicle.job import main_job

    v = _vehicle(vehicle)
    sc = _scenario(scenario, v)
    with err.status("modes, response, permissible asymmetry (batched variants) ..."):
        job = main_job(v, sc, limit, reference=reference, unsprung=not no_unsprung)
    system, m, st, r = job.system, job.modes, job.static, job.response
    out.rule(f"asymdyn run: {v.name}")
    out.print(f"{len(v.bodies)} bodies, {system.n} coordinates, {len(v.springs)} springs, {len(v.dampers)} dampers")
    out.print(tables.modes_table(m))
    out.print(tables.groups_table(m))
    coupling = group_coupling(v, system)
    if len(m.groups) > 1 and coupling:
        out.print(tables.coupling_table(coupling))
    elif len(m.groups) == 1:
        out.print("All coordinates are coupled: the vehicle's asymmetries join every group.")
    out.print(tables.static_table(st))
    out.print(f"Response: {sc.describe()}")
    out.print(tables.safety_table(r.assessment))
    verdict = r.assessment.verdict()
    out.print(verdict)
    if r.comfort:
        out.print(tables.comfort_table(r.comfort))
    out.print(tables.ranges_table(job.ranges, job.reference))
    out.print(f"Map: {job.map.describe()}", markup=False)
    if job.twist is not None:
        out.print(tables.twist_table(job.twist))
        out.print(job.twist.describe())
        out.print(tables.ranges_table(job.twist_ranges, job.reference, "under the twist test"))
    else:
        out.print(f"no twist test: {job.twist_note}")
    if job.random is not None:
        out.print(tables.random_table(job.random))
        out.print(job.random.describe())
        out.print(
            tables.ranges_table(job.random_ranges, job.reference, f"at {RANDOM_RISK_PER_KM:g} exceedances per km")
        )
    if static_figures:
        _file_backend()
    with err.status("drawing the report ..."):
        path = write_report(report_dir, report_context(job, verdict, interactive=not static_figures))
    out.print(f"report: {path}")


def main(argv=None) -> None:
    """Entry point: bad input -> one line on stderr and exit 2.

    Parameters
    ----------
    argv : list of str, optional
        Arguments (default ``sys.argv[1:]``).
    """
    from asymdyn.validation import BUDGET

    token = BUDGET.set(None)  # --max-memory holds for this call only
    try:
        cli.main(args=argv, prog_name="asymdyn", standalone_mode=False)
    except InputError as exc:
        click.echo(f"asymdyn: error: {exc}", err=True)
        sys.exit(2)
    except NotSolved as exc:
        click.echo(f"asymdyn: not solved: {exc}", err=True)
        sys.exit(3)
    except (click.exceptions.Abort, KeyboardInterrupt):
        click.echo("asymdyn: interrupted", err=True)
        sys.exit(130)
    except click.ClickException as exc:
        exc.show()
        sys.exit(exc.exit_code)
    finally:
        BUDGET.reset(token)
    sys.exit(0)
