"""The ``asymdyn`` command.

Exit status: 0 done, 2 bad input (one message on stderr, no traceback), 1 a bug.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click
import numpy as np
from rich.console import Console
from rich.table import Table

from asymdyn.errors import InputError
from asymdyn.vehicle import presets
from asymdyn.vehicle.assemble import assemble
from asymdyn.vehicle.files import load_vehicle
from asymdyn.vehicle.modal import Modes, group_coupling, modes
from asymdyn.vehicle.static import StaticState, static_state

out = console = Console(highlight=False)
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


def _scenario(spec: str):
    """A scenario file, or the name of a built-in scenario."""
    from asymdyn.vehicle import scenarios
    from asymdyn.vehicle.excitation import load_scenario

    return _resolve(spec, "SCENARIO", scenarios.scenario_names, scenarios.builtin_scenario, load_scenario)


def _draw(path, draw) -> None:
    """Draw to `path` when one was asked for (`draw` takes the path) and say so on stderr."""
    if path:
        draw(path)
        err.print(f"wrote {path}")


def _emit_json(doc: dict) -> None:
    click.echo(json.dumps(doc, indent=2))


# -- documents (the JSON contract of SPEC "Files and commands") -----------------------
def modes_document(m: Modes) -> dict:
    doc = {
        "coordinates": list(m.coordinates),
        "frequencies_hz": m.frequencies_hz.tolist(),
        "omega_rad_s": m.omega.tolist(),
        "modes": m.shapes.T.tolist(),
        "names": list(m.names),
        "groups": [list(g.coordinates) for g in m.groups],
        "group_names": [g.name for g in m.groups],
    }
    if m.damped is not None:
        doc["damping_ratio"] = m.damped.damping_ratio.tolist()
        doc["damped_frequencies_hz"] = m.damped.damped_frequencies_hz.tolist()
    return doc


def static_document(st: StaticState) -> dict:
    return {
        "wheels": [{"name": w.name, "at": list(w.at), "load_n": w.load_n} for w in st.wheels],
        "deflections": st.deflections,
        "spring_forces_n": st.spring_forces,
        "total_weight_n": st.total_weight_n,
    }


# -- tables ---------------------------------------------------------------------------
def _modes_table(m: Modes) -> Table:
    table = Table(title="Natural modes (undamped; angles in the paper's signs: +phix lowers the left side)")
    for col in ("#", "f (Hz)", "omega (rad/s)", "name", "group"):
        table.add_column(col, justify="right" if col not in ("name", "group") else "left", no_wrap=col in ("name", "group"))
    if m.damped is not None:
        table.add_column("damped f (Hz)", justify="right")
        table.add_column("zeta", justify="right")
    for i, (f, w, name) in enumerate(zip(m.frequencies_hz, m.omega, m.names)):
        row = [str(i + 1), f"{f:.4f}", f"{w:.3f}", name, m.groups[m.group_of[i]].name]
        if m.damped is not None:
            row += [f"{m.damped.damped_frequencies_hz[i]:.4f}", f"{m.damped.damping_ratio[i]:.3f}"]
        table.add_row(*row)
    return table


def _groups_table(m: Modes) -> Table:
    table = Table(title="Uncoupled groups of coordinates (block structure of M and K)")
    table.add_column("group")
    table.add_column("coordinates")
    for g in m.groups:
        table.add_row(g.name, ", ".join(g.coordinates))
    return table


def _coupling_table(coupling: dict) -> Table:
    table = Table(title="Asymmetries that would couple the groups (a change of this number breaks the blocks)")
    table.add_column("groups coupled")
    table.add_column("by changing")
    by_pair: dict = {}
    for path, pairs in coupling.items():
        for pair in pairs:
            by_pair.setdefault(pair, []).append(path)
    for (a, b), paths in by_pair.items():
        shown = ", ".join(paths[:6]) + (f", ... ({len(paths)} in all)" if len(paths) > 6 else "")
        table.add_row(f"{a} <-> {b}", shown)
    return table


def _static_table(st: StaticState) -> Table:
    table = Table(title=f"Static wheel loads (total weight {st.total_weight_n / 1e3:.2f} kN)")
    for col in ("wheel", "X (m)", "Y (m)", "Q0 (kN)", "share (%)"):
        table.add_column(col, justify="left" if col == "wheel" else "right")
    for w in st.wheels:
        table.add_row(w.name, f"{w.at[0]:.3f}", f"{w.at[1]:.3f}", f"{w.load_n / 1e3:.3f}",
                      f"{100 * w.load_n / st.total_weight_n:.2f}")
    return table


# -- commands -------------------------------------------------------------------------
@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="asymdyn")
def cli():
    """asymdyn: dynamics of asymmetric vehicles and carriers.

    VEHICLE is a vehicle TOML file or the name of a preset
    (paper-9dof, paper-9dof-asymmetric, road-2axle).
    """


@cli.command("preset")
@click.argument("name", required=False)
@click.option("-o", "--output", type=click.Path(dir_okay=False), help="file to write (default NAME.toml; '-' for stdout)")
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
@click.option("--plot", type=click.Path(dir_okay=False), help="draw the mode shapes to a PNG file")
def modes_cmd(vehicle, as_json, plot):
    """Natural frequencies, mode shapes, names and uncoupled groups."""
    v = _vehicle(vehicle)
    system = assemble(v)
    m = modes(system)
    from asymdyn.report.modes_plot import plot_modes

    _draw(plot, lambda path: plot_modes(m, system, path))
    if as_json:
        _emit_json(modes_document(m))
        return
    out.print(_modes_table(m))
    out.print(_groups_table(m))


@cli.command("static")
@click.argument("vehicle")
@click.option("--json", "as_json", is_flag=True, help="print JSON (SPEC shape)")
def static_cmd(vehicle, as_json):
    """Static equilibrium: wheel loads and spring deflections."""
    v = _vehicle(vehicle)
    st = static_state(v)
    if as_json:
        _emit_json(static_document(st))
        return
    out.print(_static_table(st))
    table = Table(title="Static spring deflections (negative = compressed)")
    for col in ("spring", "deflection (mm)", "force (kN)"):
        table.add_column(col, justify="left" if col == "spring" else "right")
    for name, d in st.deflections.items():
        table.add_row(name, f"{1e3 * d:.3f}", f"{st.spring_forces[name] / 1e3:.3f}")
    out.print(table)


@cli.command("equations")
@click.argument("vehicle")
@click.option("--latex", is_flag=True, help="print LaTeX instead of plain text")
@click.option("--numeric", is_flag=True, help="substitute every number (exact rationals)")
@click.option("--symbolic", "symbolic", multiple=True, metavar="PATH",
              help="keep only these parameters symbolic (repeatable), e.g. bodies.body.cog.y")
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
    from asymdyn.vehicle.laplace import characteristic_polynomial, partial_fractions

    v = _vehicle(vehicle).undamped()
    with err.status("exact characteristic polynomial and partial fractions (SymPy) ..."):
        cp = characteristic_polynomial(v)
        pf = partial_fractions(v)
    rows = pf.table()
    if as_json:
        _emit_json({
            "coordinates": list(pf.coordinates),
            "C_A": str(cp.C_A),
            "coefficients_p2": [str(c) for c in cp.coefficients],
            "omega_rad_s": pf.omega.tolist(),
            "multiplicity": pf.multiplicity.tolist(),
            "L": [{"j": j, "i": i, "k": k, "omega_rad_s": w, "L": L} for j, i, k, w, L in rows],
        })
        return
    out.print(f"D(p) = C_A * sum A_2(n-i) p^2(n-i), C_A = det(E + S) = {cp.C_A} = {float(cp.C_A):.12g}")
    table = Table(title="Coefficients A_2(n-i) of D(p)/C_A (exact; highest power first)")
    table.add_column("power of p", justify="right")
    table.add_column("A (float)", justify="right")
    n = len(cp.coefficients) - 1
    for i, a in enumerate(cp.coefficients):
        table.add_row(f"p^{2 * (n - i)}", f"{float(a):.12e}")
    out.print(table)
    table = Table(title="Natural frequencies: roots of the frequency equation (eq. 19)")
    for col in ("k", "omega_k (rad/s)", "f (Hz)", "multiplicity"):
        table.add_column(col, justify="right")
    for k, (w, m) in enumerate(zip(pf.omega, pf.multiplicity)):
        table.add_row(str(k + 1), f"{w:.10f}", f"{w / (2 * np.pi):.10f}", str(m))
    out.print(table)
    table = Table(title="Partial fractions D_ji/D = sum_k L_ji,k / (p^2 + omega_k^2), non-zero L (eq. 20)")
    for col in ("j (response)", "i (force)", "k", "L_ji,k"):
        table.add_column(col, justify="left" if col.startswith(("j", "i")) else "right")
    for j, i, k, w, L in rows:
        table.add_row(j, i, str(k), f"{L:.9e}")
    out.print(table)


@cli.command("frf")
@click.argument("vehicle")
@click.option("--speed", type=str, default="30 m/s", show_default=True, help="running speed (number in m/s, or with units)")
@click.option("--output", "names", multiple=True, metavar="NAME",
              help="outputs to show: a coordinate (body.w) or a wheel ('wheel 1L'); default body coordinates and wheels")
@click.option("--fmin", type=float, default=0.1, show_default=True, help="Hz")
@click.option("--fmax", type=float, default=30.0, show_default=True, help="Hz")
@click.option("--json", "as_json", is_flag=True, help="print JSON")
@click.option("--plot", type=click.Path(dir_okay=False), help="draw |FRF| against frequency to a PNG")
def frf_cmd(vehicle, speed, names, fmin, fmax, as_json, plot):
    """Frequency response from the left and right profile at a speed."""
    from asymdyn import units
    from asymdyn.vehicle.frequency import outputs, profile_frf

    v = _vehicle(vehicle)
    try:
        try:
            value = float(speed)
        except ValueError:
            value = speed  # a string with units
        vel = units.to_si(value, units.SPEED)
    except ValueError as exc:
        raise InputError("--speed", str(exc)) from None
    if not vel > 0:
        raise InputError("--speed", f"must be > 0 m/s, got {speed!r}")
    if not 0 < fmin < fmax:
        raise InputError("--fmin", f"expected 0 < fmin < fmax, got {fmin}, {fmax}")
    system = assemble(v)
    out_all = outputs(system)
    wanted = list(names) or [c for c in out_all.names if c.startswith(system.coordinates[0].split(".")[0] + ".")
                             or c.startswith("wheel")]
    missing = [x for x in wanted if x not in out_all.names]
    if missing:
        raise InputError("--output", f"no output {missing[0]!r}; outputs are {list(out_all.names)}")
    idx = [out_all.names.index(x) for x in wanted]
    f = np.geomspace(fmin, fmax, 600)
    H = profile_frf(system, vel, 2 * np.pi * f / vel)[:, idx]
    m = modes(system)
    from asymdyn.report.frf_plot import plot_frf

    _draw(plot, lambda path: plot_frf(f, H, wanted, [out_all.units[i] for i in idx], m.frequencies_hz, path,
                 f"{v.name} at {vel * 3.6:.0f} km/h: response per metre of profile"))
    if as_json:
        _emit_json({"speed_m_s": vel, "frequencies_hz": f.tolist(), "outputs": wanted,
                    "natural_frequencies_hz": m.frequencies_hz.tolist(),
                    "left_abs": np.abs(H[:, :, 0]).T.tolist(), "right_abs": np.abs(H[:, :, 1]).T.tolist()})
        return
    table = Table(title=f"Peak |FRF| per metre of profile at {vel * 3.6:.0f} km/h")
    for col in ("output", "peak from left", "at (Hz)", "peak from right", "at (Hz)"):
        table.add_column(col, justify="left" if col == "output" else "right")
    for j, name in enumerate(wanted):
        a, b = np.abs(H[:, j, 0]), np.abs(H[:, j, 1])
        table.add_row(name, f"{a.max():.4g}", f"{f[a.argmax()]:.3f}", f"{b.max():.4g}", f"{f[b.argmax()]:.3f}")
    out.print(table)


@cli.command("asymmetry")
@click.argument("vehicle")
@click.argument("scenario")
@click.option("--param", "params", multiple=True, required=True, metavar="PATH",
              help="parameter to vary (once: permissible range; twice: a map), e.g. bodies.body.cog.y")
@click.option("--range", "ranges", multiple=True, nargs=2, type=float, required=True, metavar="LO HI",
              help="range of each --param, in SI units")
@click.option("--grid", type=int, default=None, help="points per parameter (map default 15, range default 41)")
@click.option("--limit", type=float, default=0.6, show_default=True, help="unloading-ratio limit")
@click.option("--reference", type=click.Choice(["wheel", "axle"]), default="wheel", show_default=True,
              help="Q0 of dQ/Q0: the wheel's own static load, or its axle's mean (static imbalance counts)")
@click.option("--json", "as_json", is_flag=True, help="print JSON")
@click.option("--plot", type=click.Path(dir_okay=False), help="draw the result to a PNG")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), help="store the variants' table (Parquet folder)")
@click.option("--resume", is_flag=True, help="continue an interrupted sweep stored in --out")
@click.option("--workers", type=int, default=None, help="run on a local Dask cluster of N worker processes")
@click.option("--scheduler", default=None, help="run on an existing Dask cluster (scheduler address)")
def asymmetry_cmd(vehicle, scenario, params, ranges, grid, limit, reference, as_json, plot, out_dir, resume,
                  workers, scheduler):
    """Permissible asymmetry: the safe interval of one parameter, or the safe region of two."""
    from asymdyn.sweep import run_sweep
    from asymdyn.vehicle.asymmetry import ParameterSpace, asymmetry_map, map_grid, permissible_range, range_grid

    if len(params) != len(ranges):
        raise InputError("--range", f"give one --range per --param ({len(params)} params, {len(ranges)} ranges)")
    if len(params) > 2:
        raise InputError("--param", "at most two parameters (a range or a map)")
    if not 0 < limit:
        raise InputError("--limit", f"must be > 0, got {limit}")
    space = ParameterSpace(_vehicle(vehicle), _scenario(scenario))
    for p in params:
        space.check(p)
    kw = dict(store=out_dir, resume=resume, workers=workers, scheduler=scheduler, reference=reference,
              progress=not as_json)
    if len(params) == 1:
        (p,), ((lo, hi),) = params, ranges
        pts = range_grid(space, p, lo, hi, grid or 41)
        scan = run_sweep(space, [p], pts[:, None], **kw)
        res = permissible_range(space, p, lo, hi, limit, points=grid or 41, reference=reference, scan=scan)
        from asymdyn.report.asymmetry_plot import plot_range

        _draw(plot, lambda path: plot_range(res, path))
        if as_json:
            _emit_json(res.document())
            return
        out.print(_range_text(res))
        return
    n = grid or 15
    if n < 2:
        raise InputError("--grid", f"must be >= 2, got {n}")
    table = run_sweep(space, list(params), map_grid(ranges[0], ranges[1], n), **kw)
    res = asymmetry_map(space, params[0], ranges[0], params[1], ranges[1], n, limit, reference=reference, table=table)
    from asymdyn.report.asymmetry_plot import plot_map

    _draw(plot, lambda path: plot_map(res, path))
    safe = (res.worst_ratio <= limit) & ~res.contact_lost
    if as_json:
        _emit_json({"params": list(res.params), "current": list(res.current), "a": res.a.tolist(), "b": res.b.tolist(),
                    "worst_ratio": [[None if np.isnan(x) else float(x) for x in row] for row in res.worst_ratio],
                    "contact_lost": res.contact_lost.tolist(), "limit": limit,
                    "invalid": res.table.invalid.reshape(res.worst_ratio.shape).tolist(),
                    "safe_fraction": float(safe.mean())})
        return
    out.print(f"{n} x {n} variants of {params[0]} and {params[1]}: {100 * safe.mean():.1f} % safe "
              f"(max dQ/Q0 <= {limit:g}, contact kept); worst {np.nanmax(res.worst_ratio):.3f}")


def _range_text(res) -> str:
    lo, hi = res.permissible
    if not res.safe_now:
        return f"{res.param} = {res.value:g} is already unsafe (dQ/Q0 > {res.limit:g} or contact lost)"
    lines = [f"{res.param}: current {res.value:g}, permissible "
             f"[{'below ' + format(res.range[0], 'g') if lo is None else format(lo, '.6g')}, "
             f"{'above ' + format(res.range[1], 'g') if hi is None else format(hi, '.6g')}] "
             f"within the range [{res.range[0]:g}, {res.range[1]:g}] (limit dQ/Q0 <= {res.limit:g})"]
    for end, c in zip(("lower", "upper"), res.critical):
        if c:
            lines.append(f"  {end} end {c['value']:.6g}: wheel {c['wheel']}, dQ/Q0 = {c['max_unloading_ratio']:.3f} "
                         f"at t = {c['t_worst_s']:.3f} s, s = {c['s_worst_m']:.2f} m")
        else:
            lines.append(f"  {end} end: the whole range is safe")
    return "\n".join(lines)


@cli.group("carrier")
def carrier_group():
    """A carrier driven by unbalanced flywheels (seed 001): equations, forward motion, inverse problem."""


@carrier_group.command("equations")
@click.argument("carrier_file")
@click.option("--json", "as_json", is_flag=True, help="print JSON (SPEC shape)")
def carrier_equations_cmd(carrier_file, as_json):
    """K1, M1, I, J, F1, V and dV/dt (eq. 8) at the initial state."""
    from asymdyn.carrier.equations import assemble_carrier, screw_equations
    from asymdyn.carrier.forward import Programme
    from asymdyn.carrier.model import load_carrier
    from asymdyn.rigid.rotation import orientation

    system = load_carrier(carrier_file)
    asm = assemble_carrier(system)
    p = Programme(system)(0.0)
    rates = np.array([getattr(f.spin, "rate", 0.0) if f.spin.kind == "free" else p[1][i]
                      for i, f in enumerate(system.flywheels)])
    init = system.initial
    eq = screw_equations(asm, init.position, orientation(system.angles, init.angles), init.velocity,
                         system.spin_angle0, rates)
    doc = eq.document(p[2], rates)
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
@click.option("--out", "out_file", type=click.Path(dir_okay=False), help="write the time histories to netCDF")
@click.option("--plot", type=click.Path(dir_okay=False), help="draw displacement, rotation, flywheel rates")
def carrier_simulate_cmd(carrier_file, duration, dt, as_json, out_file, plot):
    """Forward motion for the flywheel programmes of the file."""
    from asymdyn.carrier.forward import simulate_carrier
    from asymdyn.carrier.model import load_carrier

    system = load_carrier(carrier_file)
    with err.status("integrating the carrier ..."):
        run = simulate_carrier(system, duration, dt)
    ds = run.dataset
    if out_file:
        run.to_netcdf(out_file)
        err.print(f"wrote {out_file}")
    from asymdyn.report.carrier_plot import plot_carrier

    _draw(plot, lambda path: plot_carrier(ds, path))
    Z = ds.momentum_E0.values
    doc = {"duration": duration, "angles": system.angles,
           "final": {"position": ds.position.values[-1].tolist(), "angles": ds.angles.values[-1].tolist(),
                     "V": ds.V.values[-1].tolist(), "spin_rate": ds.phi_rate.values[-1].tolist()},
           "max_abs": {"position": np.abs(ds.position.values).max(axis=0).tolist(),
                       "angles": np.abs(ds.angles.values).max(axis=0).tolist(),
                       "mount_force": np.abs(ds.mount_force.values).max(axis=(0, 1)).tolist()
                       if ds.sizes["mount"] else [0.0, 0.0, 0.0]},
           "momentum_E0_change": np.abs(Z - Z[0]).max(axis=0).tolist()}
    if as_json:
        _emit_json(doc)
        return
    out.print(f"{duration:g} s of motion ({system.angles} angles); final position {np.round(doc['final']['position'], 6)} m, "
              f"angles {np.round(doc['final']['angles'], 6)} rad; max |position| {np.round(doc['max_abs']['position'], 6)} m")


@carrier_group.command("inverse")
@click.argument("carrier_file")
@click.argument("motion_file")
@click.option("--json", "as_json", is_flag=True, help="print JSON")
@click.option("--plot", type=click.Path(dir_okay=False), help="draw the forward check and the flywheel rates")
def carrier_inverse_cmd(carrier_file, motion_file, as_json, plot):
    """Programmed rotation: the flywheel programme that makes the carrier move as MOTION_FILE says."""
    from asymdyn.carrier.inverse import load_motion, programmed_rotation
    from asymdyn.carrier.model import load_carrier

    system = load_carrier(carrier_file)
    motion = load_motion(motion_file)
    with err.status("solving I phi'' + J phi' = P(t) by collocation, then checking it forward ..."):
        sol = programmed_rotation(system, motion)
    if sol.forward is not None:
        from asymdyn.report.carrier_plot import plot_carrier

        _draw(plot, lambda path: plot_carrier(sol.forward.dataset, path, prescribed=sol.prescribed,
                                              title="forward run of the programme found (prescribed dashed)"))
    doc = sol.document()
    if as_json:
        _emit_json(doc)
        return
    note = {"exact": "6 flywheels: the unique solution", "least-squares": "fewer than 6 flywheels: no exact "
            "solution in general; least-squares programme", "least-effort": "more than 6 flywheels: least control effort"}
    out.print(f"{note[sol.kind]}; max residual {doc['max_residual']:.3g} (relative {doc['max_relative_residual']:.3g}); "
              f"forward check: position error {doc['forward_error_position_m']:.3g} m, "
              f"angle error {doc['forward_error_angles_rad']:.3g} rad")
    if doc["singular_times"]:
        out.print(f"I is singular at t = {doc['singular_times'][:5]} s")
    if doc["stopped_because"]:
        out.print(f"note: {doc['stopped_because']}")


def _safety_table(a) -> Table:
    table = Table(title=f"Running safety (EN 14363 unloading limit dQ/Q0 <= {a.limit:g})")
    for col in ("wheel", "Q0 (kN)", "Qmin (kN)", "Qmax (kN)", "dQ/Q0", "t worst (s)", "s worst (m)", "contact"):
        table.add_column(col, justify="left" if col == "wheel" else "right")
    for w in a.wheels:
        contact = f"lost at {w.t_contact_lost_s:.3f} s" if w.contact_lost else "kept"
        table.add_row(w.name, f"{w.static_load_n / 1e3:.2f}", f"{w.min_load_n / 1e3:.2f}", f"{w.max_load_n / 1e3:.2f}",
                      f"{w.max_unloading_ratio:.3f}", f"{w.t_worst_s:.3f}", f"{w.s_worst_m:.2f}", contact)
    return table


def _comfort_table(comfort) -> Table:
    table = Table(title="Comfort at the output points (vertical)")
    for col in ("point", "a rms (m/s^2)", "a_w Wk (m/s^2)", "a_w Wb (m/s^2)", "Sperling Wz"):
        table.add_column(col, justify="left" if col == "point" else "right")
    for c in comfort:
        table.add_row(c.point, f"{c.a_rms:.4f}", f"{c.a_wk:.4f}", f"{c.a_wb:.4f}", f"{c.sperling_wz:.2f}")
    return table


def _verdict(a) -> str:
    worst = a.critical
    text = (f"max dQ/Q0 = {a.max_unloading_ratio:.3f} at wheel {worst.name} "
            f"(t = {worst.t_worst_s:.3f} s, s = {worst.s_worst_m:.2f} m), limit {a.limit:g}: ")
    if a.contact_lost:
        return text + f"UNSAFE, wheel contact lost (linear model not valid after {a.valid_until_s:.3f} s)"
    return text + ("SAFE" if a.safe else "UNSAFE")


@cli.command("simulate")
@click.argument("vehicle")
@click.argument("scenario")
@click.option("--json", "as_json", is_flag=True, help="print JSON (SPEC shape)")
@click.option("--out", "out_file", type=click.Path(dir_okay=False), help="write the time histories to netCDF")
@click.option("--plot", type=click.Path(dir_okay=False), help="draw profiles, wheel loads, accelerations to a PNG")
@click.option("--limit", type=float, default=None, help="unloading-ratio limit (default 0.6, EN 14363)")
def simulate_cmd(vehicle, scenario, as_json, out_file, plot, limit):
    """Response to track or road irregularities: wheel loads and safety verdict.

    SCENARIO is a scenario TOML file or a built-in one (bump-left, twist).
    """
    from asymdyn.vehicle.response import simulate

    v = _vehicle(vehicle)
    sc = _scenario(scenario)
    with err.status("simulating ..."):
        r = simulate(v, sc, limit=limit)
    if out_file:
        r.to_netcdf(out_file)
        err.print(f"wrote {out_file}")
    from asymdyn.report.response_plot import plot_response

    _draw(plot, lambda path: plot_response(r, path))
    if as_json:
        _emit_json(r.document())
        return
    console.print(_safety_table(r.assessment))
    console.print(_verdict(r.assessment))
    if r.comfort:
        console.print(_comfort_table(r.comfort))


@cli.command("run")
@click.argument("vehicle", required=False, default=presets.DEFAULT)
@click.argument("scenario", required=False, default="bump-left")
@click.option("--report", "report_dir", type=click.Path(file_okay=False), default="report", show_default=True,
              help="folder of the HTML report (index.html)")
@click.option("--limit", type=float, default=0.6, show_default=True, help="unloading-ratio limit")
def run_cmd(vehicle, scenario, report_dir, limit):
    """The main job (default: the asymmetric 9-DOF coach over a bump under the left
    wheels): modes and groups, static wheel loads, the response and its safety
    verdict, the permissible range of each asymmetry and a two-asymmetry map,
    printed and written as a self-contained HTML report."""
    from asymdyn.report.html import write_report
    from asymdyn.run import main_job, report_context

    v = _vehicle(vehicle)
    sc = _scenario(scenario)
    with err.status("modes, response, permissible asymmetry (batched variants) ..."):
        job = main_job(v, sc, limit)
    system, m, st, r = job.system, job.modes, job.static, job.response
    out.rule(f"asymdyn run: {v.name}")
    out.print(f"{len(v.bodies)} bodies, {system.n} coordinates, {len(v.springs)} springs, {len(v.dampers)} dampers")
    out.print(_modes_table(m))
    out.print(_groups_table(m))
    coupling = group_coupling(v, system)
    if len(m.groups) > 1 and coupling:
        out.print(_coupling_table(coupling))
    elif len(m.groups) == 1:
        out.print("All coordinates are coupled: the vehicle's asymmetries join every group.")
    out.print(_static_table(st))
    out.print(f"Response: {sc.left.shape} left / {sc.right.shape} right at {sc.speed * 3.6:.0f} km/h")
    out.print(_safety_table(r.assessment))
    verdict = _verdict(r.assessment)
    out.print(verdict)
    if r.comfort:
        out.print(_comfort_table(r.comfort))
    table = Table(title="Permissible asymmetry (each alone; Q0 = axle mean static load, so static imbalance counts)")
    for col in ("asymmetry", "current", "permissible", "critical wheel at the ends"):
        table.add_column(col, justify="left" if col in ("asymmetry", "critical wheel at the ends") else "right")
    for res in job.ranges:
        lo, hi = res.permissible
        span = ("unsafe now" if not res.safe_now else
                f"whole range [{res.range[0]:.4g}, {res.range[1]:.4g}] safe" if lo is None and hi is None else
                f"[{'below ' + format(res.range[0], '.4g') if lo is None else format(lo, '.4g')}, "
                f"{'above ' + format(res.range[1], '.4g') if hi is None else format(hi, '.4g')}]")
        crit = ", ".join(f"{c['wheel']} at {c['value']:.4g}" for c in res.critical if c) or "-"
        table.add_row(res.param, f"{res.value:.4g}", span, crit)
    out.print(table)
    safe = (job.map.worst_ratio <= limit) & ~job.map.contact_lost
    out.print(f"Map {job.map.params[0]} x {job.map.params[1]}: {100 * safe.mean():.0f} % of "
              f"{safe.size} variants safe")
    path = write_report(report_dir, report_context(job, verdict))
    out.print(f"report: {path}")


def main(argv=None) -> None:
    """Entry point: bad input -> one line on stderr and exit 2."""
    try:
        cli.main(args=argv, prog_name="asymdyn", standalone_mode=False)
    except InputError as exc:
        click.echo(f"asymdyn: error: {exc}", err=True)
        sys.exit(2)
    except (click.exceptions.Abort, KeyboardInterrupt):
        click.echo("asymdyn: interrupted", err=True)
        sys.exit(130)
    except click.ClickException as exc:
        exc.show()
        sys.exit(exc.exit_code)
    sys.exit(0)


if __name__ == "__main__":
    main()
