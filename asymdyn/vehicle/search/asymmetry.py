"""Permissible asymmetry (SPEC A.7): how far one or two asymmetries may go before the
vehicle stops being safe (max dQ/Q0 <= limit, no loss of contact).

Parameters are addressed by path:

- every number of the vehicle file (``bodies.body.cog.y``, ``bodies.body.Dxy``,
  ``springs.A111.k``, ...; see :class:`asymdyn.vehicle.parameters.Parameters`);
- the scenario's ``speed`` and the numbers of its profiles (``left.height``,
  ``right.length``, ...);
- three ratios applied on top of the files: ``secondary.lr_ratio`` and
  ``primary.lr_ratio`` (left/right stiffness ratio of the springs between bodies /
  to the ground, each side scaled by 2r/(1+r) and 2/(1+r): the mean is kept; current
  value 1) and ``excitation.lr_ratio`` (the right profile is the left one with its
  height or amplitude times r; current value from the files).

Variants are evaluated in batches (:mod:`asymdyn.vehicle.analysis.batch`).
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from asymdyn.defaults import BATCH_SUB, Q0_REFERENCE, SPECTRAL_BATCH
from asymdyn.errors import InputError
from asymdyn.validation import check_memory
from asymdyn.vehicle.analysis.batch import Topology, wheel_load_extremes
from asymdyn.vehicle.model import GROUND, Vehicle
from asymdyn.vehicle.safety.criteria import Criterion, Unloading, is_safe
from asymdyn.vehicle.track.inputs import support_accelerations, support_inputs
from asymdyn.vehicle.track.profiles import Flat
from asymdyn.vehicle.track.scenario import Scenario, right_like, with_extent

RATIOS = ("secondary.lr_ratio", "primary.lr_ratio", "excitation.lr_ratio")


class ParameterSpace:
    """The numbers that can be varied for one vehicle and scenario, and their values.

    Examples
    --------
    >>> from asymdyn import preset
    >>> from asymdyn.vehicle.track.scenarios import builtin_scenario
    >>> space = ParameterSpace(preset("paper-9dof"), builtin_scenario("bump-left"))
    >>> space.current("bodies.body.cog.y"), space.current("secondary.lr_ratio"), space.current("speed")
    (0.0, 1.0, 33.333333333333336)
    """

    def __init__(self, vehicle: Vehicle, scenario, unsprung: bool = True, contact: str = "bilateral"):
        if contact not in ("bilateral", "unilateral"):
            raise InputError("--contact", f"expected 'bilateral' or 'unilateral', got {contact!r}")
        self.vehicle = vehicle
        self.scenario = scenario
        self.unsprung = unsprung  # wheel loads include m_w h'' (SPEC A.6)
        # unilateral: the bilateral extremes with the loads held at zero or above -- exact
        # for the smallest load (WheelLoadExtremes.with_unilateral_contact), so the
        # permissible ranges (at dQ/Q0 = limit < 1, before any lift-off) are the same
        self.contact = contact
        self.top = Topology(vehicle)
        self.params = self.top.params
        self.scenario_paths = ("speed",) + tuple(
            f"{side}.{name}"
            for side in ("left", "right")
            for name in type(getattr(scenario, side)).numbers()
            if isinstance(getattr(getattr(scenario, side), name), (int, float))
        )
        s = vehicle.springs
        self._left = {
            kind: np.array([(x.lower == GROUND) == (kind == "primary") and x.at[1] > 0 for x in s])
            for kind in ("primary", "secondary")
        }
        self._right = {
            kind: np.array([(x.lower == GROUND) == (kind == "primary") and x.at[1] < 0 for x in s])
            for kind in ("primary", "secondary")
        }
        self._k_cols = np.array([self.params.index(f"springs.{x.name}.k") for x in s])

    @property
    def paths(self) -> tuple[str, ...]:
        """Every path that can be varied: vehicle numbers, scenario numbers, ratios."""
        return self.params.paths + self.scenario_paths + RATIOS

    def check(self, path: str) -> None:
        """Refuse a path that is not in :attr:`paths` (an InputError listing them).

        Parameters
        ----------
        path : str
        """
        if path not in self.paths:
            raise InputError("--param", f"no parameter {path!r}; valid paths are: {', '.join(self.paths)}")

    def current(self, path: str) -> float:
        """The value of `path` in the vehicle and scenario as given.

        Parameters
        ----------
        path : str

        Returns
        -------
        float
        """
        self.check(path)
        if path in self.params.paths:
            return float(self.params.values[self.params.index(path)])
        if path == "speed":
            return float(self.scenario.speed)
        if path in ("secondary.lr_ratio", "primary.lr_ratio"):
            return 1.0
        if path == "excitation.lr_ratio":
            return self._excitation_ratio()
        side, name = path.split(".")
        return float(getattr(getattr(self.scenario, side), name))

    def _excitation_ratio(self) -> float:
        left, right = self.scenario.left, self.scenario.right
        key = "height" if hasattr(left, "height") and getattr(left, "height", None) is not None else "amplitude"
        if not hasattr(left, key) or left.random:
            raise InputError("--param", "excitation.lr_ratio needs a left profile with a height or amplitude")
        if isinstance(right, Flat):
            return 0.0
        same = right.model_copy(update={key: getattr(left, key)}) == left
        if not same:
            raise InputError("--param", "excitation.lr_ratio needs the right profile flat or the left shape scaled")
        return float(getattr(right, key) / getattr(left, key))

    # -- building variants -----------------------------------------------------------
    def vehicle_values(self, paths, values: np.ndarray) -> np.ndarray:
        """(B, P) vehicle parameter arrays for variants given on `paths`."""
        B = values.shape[0]
        out = np.repeat(self.params.values[None], B, axis=0)
        for j, path in enumerate(paths):
            if path in self.params.paths:
                out[:, self.params.index(path)] = values[:, j]
            elif path in ("secondary.lr_ratio", "primary.lr_ratio"):
                kind = path.split(".")[0]
                r = values[:, j][:, None]
                cols = self._k_cols
                out[:, cols] *= np.where(self._left[kind], 2 * r / (1 + r), 1.0)
                out[:, cols] *= np.where(self._right[kind], 2 / (1 + r), 1.0)
        return out

    def scenario_for(self, paths, row) -> Scenario:
        """The scenario of one variant (only the scenario paths of `row` matter).

        A file with no right profile has the right "the same as the left" (SPEC): a
        variant of the left changes the right with it, unless the right is varied itself.
        ``excitation.lr_ratio`` scales the variant's own left.

        Parameters
        ----------
        paths : sequence of str
        row : sequence of float
            One variant's values of `paths`.

        Returns
        -------
        Scenario
        """
        sc = self.scenario
        upd: dict = {}
        ratio = None
        for path, value in zip(paths, row):
            if path == "speed":
                upd["speed"] = float(value)
            elif path == "excitation.lr_ratio":
                ratio = float(value)
            elif path in self.scenario_paths:
                side, name = path.split(".")
                prof = upd.get(side, getattr(sc, side))
                upd[side] = prof.model_copy(update={name: float(value)})
        if "left" in upd and "right" not in upd and sc.right_follows_left:
            upd["right"] = right_like(upd["left"])
        if ratio is not None:
            left = upd.get("left", sc.left)
            key = "height" if getattr(left, "height", None) is not None else "amplitude"
            upd["right"] = left.model_copy(update={key: getattr(left, key) * ratio})
        return sc.model_copy(update=upd) if upd else sc

    def invalid(self, vvals: np.ndarray, paths, values: np.ndarray) -> list[str]:
        """A reason per variant ('' when physically valid)."""
        p = self.params
        reasons = np.full(vvals.shape[0], "", dtype=object)
        for i, path in enumerate(p.paths):
            key = path.rsplit(".", 1)[-1]
            if key in ("k", "c", "Jx", "Jy") or (key == "mass" and path.startswith("bodies.")):
                bad = ~(vvals[:, i] > 0)
                reasons[bad & (reasons == "")] = f"{path} <= 0"
            if key == "mass" and path.startswith("wheels."):
                reasons[(vvals[:, i] < 0) & (reasons == "")] = f"{path} < 0"
        for b in self.vehicle.bodies:
            if "phix" in b.dofs and "phiy" in b.dofs:
                base = f"bodies.{b.name}"
                D, Jx, Jy = (vvals[:, p.index(f"{base}.{k}")] for k in ("Dxy", "Jx", "Jy"))
                bad = ~(np.abs(D) < np.sqrt(np.clip(Jx * Jy, 0, None)))
                reasons[bad & (reasons == "")] = f"{base}: |Dxy| >= sqrt(Jx Jy)"
        for j, path in enumerate(paths):
            if path in ("speed", *RATIOS) or path.endswith((".length", ".wavelength")):
                bad = ~(values[:, j] > 0) if path != "excitation.lr_ratio" else ~np.isfinite(values[:, j])
                if path in ("secondary.lr_ratio", "primary.lr_ratio", "speed") or path.endswith("length"):
                    reasons[bad & (reasons == "")] = f"{path} <= 0"
        return list(reasons)


@dataclass(frozen=True)
class VariantTable:
    """Figures of every variant: the columns of a sweep table."""

    paths: tuple[str, ...]
    values: np.ndarray  # (B, k)
    worst_ratio: np.ndarray
    worst_wheel: np.ndarray  # names
    min_load_n: np.ndarray
    t_worst_s: np.ndarray
    s_worst_m: np.ndarray
    contact_lost: np.ndarray
    invalid: np.ndarray  # reasons, '' when valid

    def columns(self) -> dict:
        """The table as named columns: the paths' values, then the figures.

        Returns
        -------
        dict of str to ndarray
        """
        cols = {p: self.values[:, j] for j, p in enumerate(self.paths)}
        cols.update(
            worst_ratio=self.worst_ratio,
            worst_wheel=self.worst_wheel,
            min_load_n=self.min_load_n,
            t_worst_s=self.t_worst_s,
            s_worst_m=self.s_worst_m,
            contact_lost=self.contact_lost,
            invalid=self.invalid,
        )
        return cols

    @classmethod
    def from_columns(cls, paths, cols: dict) -> VariantTable:
        """Rebuild a table from :meth:`columns` (e.g. read back from Parquet), by name.

        Parameters
        ----------
        paths : sequence of str
        cols : dict of str to array_like

        Returns
        -------
        VariantTable
        """
        invalid = np.asarray(cols["invalid"]).astype(object)
        return cls(
            tuple(paths),
            np.column_stack([np.asarray(cols[p], dtype=float) for p in paths]),
            np.asarray(cols["worst_ratio"], dtype=float),
            np.asarray(cols["worst_wheel"]).astype(object),
            np.asarray(cols["min_load_n"], dtype=float),
            np.asarray(cols["t_worst_s"], dtype=float),
            np.asarray(cols["s_worst_m"], dtype=float),
            np.asarray(cols["contact_lost"]).astype(bool),
            np.where(invalid.astype(str) == "None", "", invalid).astype(object),  # None: Parquet's null
        )

    def unsafe(self, limit: float) -> np.ndarray:
        """Variants that are invalid or not safe (:func:`~asymdyn.vehicle.safety.criteria.is_safe`).

        Parameters
        ----------
        limit : float

        Returns
        -------
        ndarray of bool
        """
        return (self.invalid != "") | ~is_safe(self.worst_ratio, limit, self.contact_lost)


def evaluate(
    space: ParameterSpace,
    paths,
    values,
    progress=None,
    criterion: Criterion | None = None,
    threads: int | None = None,
) -> VariantTable:
    """Worst figure of the criterion, worst wheel, its minimum load and contact of each variant.

    Parameters
    ----------
    space : ParameterSpace
    paths : sequence of str
    values : array_like (B, len(paths))
    progress : callable(int), optional
        Called with the number of variants just finished.
    criterion : Criterion, optional
        Default :class:`~asymdyn.vehicle.safety.criteria.Unloading` (dQ/Q0, the default Q0 reference).
    threads : int, optional
        Threads the passes run on (default: the cores this process may use; a Dask
        worker passes 1).

    Returns
    -------
    VariantTable
    """
    criterion = criterion or Unloading()
    threads = threads or len(os.sched_getaffinity(0))
    paths = tuple(paths)
    for p in paths:
        space.check(p)
    values = np.atleast_2d(np.asarray(values, dtype=float))
    B = values.shape[0]
    vvals = space.vehicle_values(paths, values)
    reasons = np.array(space.invalid(vvals, paths, values), dtype=object)
    sc_cols = [j for j, p in enumerate(paths) if p in space.scenario_paths or p == "excitation.lr_ratio"]
    top = space.top
    if hasattr(criterion, "static_extremes"):
        if sc_cols:
            raise InputError(
                "--param",
                f"{paths[sc_cols[0]]} belongs to the scenario; the {criterion.name} criterion "
                "is a static test with no scenario: vary the vehicle's numbers",
            )
        return _evaluate_static(space, paths, values, vvals, reasons, criterion, progress)
    if hasattr(criterion, "spectral_rates"):
        return _evaluate_random(space, paths, values, vvals, reasons, sc_cols, criterion, progress, threads)
    X = np.array([s.at[0] for s in top.supports])
    base = space.scenario
    speeds = values[:, paths.index("speed")] if "speed" in paths else np.array([base.speed])
    v_min = float(np.min(speeds[speeds > 0])) if np.any(speeds > 0) else float(base.speed)
    t = base.times(X.min(), v_min)
    rec = _Figures(B, progress, space.contact)
    valid = np.nonzero(reasons == "")[0]
    # where each support meets the track: at its first spring (moving a ground spring moves
    # the support; a ground damper follows its wheel's support)
    sup_cols = _support_position_columns(space)
    positions = vvals[:, sup_cols]  # (B, n_supports, 2)
    for (key, _), members in _input_groups(values, valid, sc_cols, positions).items():
        sc = space.scenario_for([paths[j] for j in sc_cols], key) if sc_cols else base
        sc = with_extent(sc, X.min() - 1.0, sc.speed * t[-1] + X.max() + 1.0)
        pos = positions[members[0]]
        supports = [s.__class__(s.name, (float(p[0]), float(p[1])), s.wheel) for s, p in zip(top.supports, pos)]
        h, hd, _ = support_inputs(sc, supports, t)
        hdd = support_accelerations(sc, supports, t)[None] if space.unsprung and top.vehicle.wheels else None
        members = np.array(members)
        batches = [members[k0 : k0 + BATCH_SUB] for k0 in range(0, len(members), BATCH_SUB)]

        def run(idx, h=h, hd=hd, hdd=hdd):
            return wheel_load_extremes(top, vvals[idx], h[None], hd[None], base.dt, hdd=hdd)

        # passes on as many threads as there are cores: LAPACK, BLAS and the compiled
        # recursion release the GIL; the figures are taken in order
        with ThreadPoolExecutor(max_workers=threads) as pool:
            for idx, ex in zip(batches, pool.map(run, batches)):
                rec.add(idx, ex, criterion, t, sc.speed)
    return rec.table(paths, values, reasons, len(valid))


def _input_groups(values, valid, sc_cols, positions) -> dict:
    """The valid variants grouped by scenario values and support positions (one set of
    inputs per group)."""
    groups: dict = {}
    for i in valid:
        key = (tuple(values[i, sc_cols]), positions[i].tobytes())
        groups.setdefault(key, []).append(i)
    return groups


def _evaluate_random(space, paths, values, vvals, reasons, sc_cols, criterion, progress, threads) -> VariantTable:
    """:func:`evaluate` for the random-track criterion: the exceedance rates through each
    variant's response spectrum, batched, no time simulation."""
    from asymdyn.vehicle.analysis.spectral import check_random, frequency_grid
    from asymdyn.vehicle.assemble import assemble

    top = space.top
    rec = _Figures(values.shape[0], progress, space.contact)
    valid = np.nonzero(reasons == "")[0]
    positions = vvals[:, _support_position_columns(space)]
    system = assemble(top.vehicle)
    for (key, _), members in _input_groups(values, valid, sc_cols, positions).items():
        sc = space.scenario_for([paths[j] for j in sc_cols], key) if sc_cols else space.scenario
        check_random(sc)
        f = frequency_grid(system, sc)
        x = positions[members[0]][:, 0]
        members = np.array(members)
        batches = [members[k0 : k0 + SPECTRAL_BATCH] for k0 in range(0, len(members), SPECTRAL_BATCH)]

        def run(idx, sc=sc, f=f, x=x):
            return criterion.spectral_rates(top, vvals[idx], sc, x, space.unsprung, f)

        with ThreadPoolExecutor(max_workers=threads) as pool:
            for idx, (rate, Qs) in zip(batches, pool.map(run, batches)):
                rec.add_figures(idx, rate, top.wheels, Qs)
    return rec.table(paths, values, reasons, len(valid))


def _evaluate_static(space: ParameterSpace, paths, values, vvals, reasons, criterion, progress) -> VariantTable:
    """:func:`evaluate` for a static criterion (the twist test): one static solve per variant."""
    rec = _Figures(values.shape[0], progress, space.contact)
    valid = np.nonzero(reasons == "")[0]
    for k0 in range(0, len(valid), 64 * BATCH_SUB):  # a static solve is light: larger passes
        idx = valid[k0 : k0 + 64 * BATCH_SUB]
        # standing still: time 0, the worst wheel's own place
        rec.add(idx, criterion.static_extremes(space.top, vvals[idx]), criterion, np.zeros(1), 0.0)
    return rec.table(paths, values, reasons, len(valid))


class _Figures:
    """The columns of a variant table, filled pass by pass (the worst wheel of each variant)."""

    def __init__(self, B: int, progress, contact: str = "bilateral"):
        self.B, self.progress = B, progress
        self.unilateral = contact == "unilateral"
        self.out = {k: np.full(B, np.nan) for k in ("ratio", "min", "t", "s")}
        self.wheel = np.full(B, "", dtype=object)
        self.lost = np.zeros(B, dtype=bool)

    def add(self, idx, ex, criterion, t: np.ndarray, speed: float) -> None:
        if self.unilateral:  # exact for the smallest loads, so for every worst figure
            ex = ex.with_unilateral_contact()
        value, where = criterion.per_wheel(ex)
        w = np.argmax(value, axis=1)
        rows = np.arange(len(idx))
        tw = t[where[rows, w]]
        self.out["ratio"][idx], self.out["min"][idx] = value[rows, w], ex.min_load[rows, w]
        self.out["t"][idx], self.out["s"][idx] = tw, speed * tw + ex.positions[w, 0]
        self.wheel[idx] = np.array(ex.wheels, dtype=object)[w]
        self.lost[idx] = np.any(ex.contact_lost, axis=1)
        if self.progress:
            self.progress(len(idx))

    def add_figures(self, idx, value: np.ndarray, wheels, loads: np.ndarray) -> None:
        """A pass of figures that come with no time history (the random criterion)."""
        w = np.argmax(value, axis=1)
        rows = np.arange(len(idx))
        self.out["ratio"][idx], self.out["min"][idx] = value[rows, w], loads[rows, w]
        self.wheel[idx] = np.array(wheels, dtype=object)[w]
        if self.progress:
            self.progress(len(idx))

    def table(self, paths, values, reasons, n_valid: int) -> VariantTable:
        if self.progress and n_valid < self.B:
            self.progress(self.B - n_valid)  # the invalid variants count as done
        o = self.out
        return VariantTable(tuple(paths), values, o["ratio"], self.wheel, o["min"], o["t"], o["s"], self.lost, reasons)


def _support_position_columns(space: ParameterSpace) -> np.ndarray:
    """(n_supports, 2) parameter columns of at.x, at.y of each support's first link."""
    from asymdyn.vehicle.assemble import ground_supports

    _, s_idx, d_idx = ground_supports(space.vehicle)
    cols = []
    for j in range(len(space.top.supports)):
        hit = np.nonzero(s_idx == j)[0]
        group, link = (
            ("springs", space.vehicle.springs[hit[0]])
            if hit.size
            else ("dampers", space.vehicle.dampers[np.nonzero(d_idx == j)[0][0]])
        )
        cols.append([space.params.index(f"{group}.{link.name}.at.{a}") for a in "xy"])
    return np.array(cols, dtype=int)


@dataclass(frozen=True)
class PermissibleRange:
    """The interval of one parameter, around its current value, in which the vehicle is safe.

    Attributes
    ----------
    param : str
    value : float
        The current value.
    range : (float, float)
        The range searched.
    permissible : (float or None, float or None)
        The last safe value found below and above (None: safe to the range's end).
    limit : float
    critical : (dict or None, dict or None)
        At each end: value, wheel, ratio, time and place of the worst case, first unsafe value.
    scan : VariantTable
        The batched scan.
    safe_now : bool
        Whether the current value is safe.
    label : str
        The criterion's figure (``"dQ/Q0"``).
    """

    param: str
    value: float
    range: tuple[float, float]
    permissible: tuple[float | None, float | None]
    limit: float
    critical: tuple[dict | None, dict | None]
    scan: VariantTable = field(repr=False)
    safe_now: bool = True
    label: str = "dQ/Q0"
    reference: str = Q0_REFERENCE
    contact: str = "bilateral"

    def to_dict(self) -> dict:
        """The ``asymmetry --json`` document of a range.

        Returns
        -------
        dict
        """
        doc = {
            "param": self.param,
            "value": self.value,
            "range": list(self.range),
            "permissible": list(self.permissible),
            "limit": self.limit,
            "critical": list(self.critical),
            "safe_at_current_value": self.safe_now,
            "reference": self.reference,
            "scan": {
                "values": self.scan.values[:, 0].tolist(),
                "worst_ratio": [None if np.isnan(x) else float(x) for x in self.scan.worst_ratio],
            },
        }
        if self.contact != "bilateral":  # as simulate: the key only where it is not the default
            doc["contact"] = self.contact
        return doc

    def summary(self) -> str:
        """The permissible interval in a few words (tables, the report).

        Returns
        -------
        str
        """
        if not self.safe_now:
            return "unsafe at the current value"
        (lo, hi), (r0, r1) = self.permissible, self.range
        if lo is None and hi is None:
            return f"safe over the whole range [{r0:.5g}, {r1:.5g}]"
        return (
            f"[{'below ' + format(r0, '.5g') if lo is None else format(lo, '.5g')}, "
            f"{'above ' + format(r1, '.5g') if hi is None else format(hi, '.5g')}]"
        )

    def critical_wheels(self) -> str:
        """The critical wheel at each end, ``"-"`` when none.

        Returns
        -------
        str
        """
        return ", ".join(f"{c['wheel']} at {c['value']:.5g}" for c in self.critical if c) or "-"

    def describe(self) -> str:
        """The interval, the range searched and the worst case at each end, in lines.

        Returns
        -------
        str
        """
        head = (
            f"{self.param}: current {self.value:g}, permissible {self.summary()} within the range "
            f"[{self.range[0]:g}, {self.range[1]:g}] (limit {self.label} <= {self.limit:g})"
        )
        if not self.safe_now:
            return head
        lines = [head]
        for end, c in zip(("lower", "upper"), self.critical):
            if c and not np.isfinite(c["t_worst_s"]):  # a figure with no time history (random track)
                lines.append(
                    f"  {end} end {c['value']:.5g}: wheel {c['wheel']}, {self.label} = {c['max_unloading_ratio']:.3g}"
                )
            elif c:
                lines.append(
                    f"  {end} end {c['value']:.5g}: wheel {c['wheel']}, {self.label} = "
                    f"{c['max_unloading_ratio']:.3f} at t = {c['t_worst_s']:.3f} s, s = {c['s_worst_m']:.2f} m"
                )
            else:
                lines.append(f"  {end} end: the whole range is safe")
        return "\n".join(lines)


def permissible_range(
    space: ParameterSpace,
    path: str,
    lo: float,
    hi: float,
    criterion: Criterion | None = None,
    points: int = 41,
    refine: int = 3,
    progress=None,
    scan: VariantTable | None = None,
) -> PermissibleRange:
    """Both ends of the safe interval of `path` inside [lo, hi] around its current value.

    A batched scan of `points` values, then, on each side, the first unsafe point
    from the current value brackets the end, refined `refine` times by 16 points
    in the bracket (each refinement one batch). The end reported is the last safe
    value found; ``None`` when the range's end is reached safely.

    Parameters
    ----------
    space : ParameterSpace
    path : str
        The parameter.
    lo, hi : float
        The range searched; it must hold the current value.
    criterion : Criterion, optional
        Default :class:`~asymdyn.vehicle.safety.criteria.Unloading`.
    points, refine : int
        Scan points and refinements.
    progress : callable(int), optional
    scan : VariantTable, optional
        A scan already computed (a stored sweep) of :func:`range_grid`.

    Returns
    -------
    PermissibleRange

    Examples
    --------
    >>> from asymdyn import preset
    >>> from asymdyn.vehicle.track.scenarios import builtin_scenario
    >>> space = ParameterSpace(preset("paper-9dof"), builtin_scenario("bump-left"))
    >>> permissible_range(space, "bodies.body.cog.x", -1.0, 1.0, points=5).summary()
    'safe over the whole range [-1, 1]'
    """
    criterion = criterion or Unloading()
    limit = criterion.limit
    x0 = space.current(path)
    grid = range_grid(space, path, lo, hi, points)
    if scan is None:
        scan = evaluate(space, [path], grid[:, None], progress, criterion)
    bad = scan.unsafe(limit)
    i0 = int(np.nonzero(grid == x0)[0][0])
    if bad[i0]:
        return PermissibleRange(
            path,
            x0,
            (lo, hi),
            (None, None),
            limit,
            (None, None),
            scan,
            False,
            criterion.label,
            _reference(criterion),
            space.contact,
        )
    ends: list[float | None] = []
    crit: list[dict | None] = []
    for direction in (-1, 1):
        idx = np.arange(i0, -1, -1) if direction < 0 else np.arange(i0, len(grid))
        first_bad = next((k for k in idx if bad[k]), None)
        if first_bad is None:
            ends.append(None)
            crit.append(None)
            continue
        safe_x, bad_x = grid[first_bad - direction], grid[first_bad]
        for _ in range(refine):
            inner = np.linspace(safe_x, bad_x, 18)[1:-1]
            b = evaluate(space, [path], inner[:, None], progress, criterion).unsafe(limit)
            k = int(np.argmax(b)) if b.any() else None
            if k is None:
                safe_x = inner[-1]
            else:
                bad_x = inner[k]
                safe_x = inner[k - 1] if k > 0 else safe_x
        at = evaluate(space, [path], np.array([[safe_x]]), criterion=criterion)
        ends.append(float(safe_x))
        crit.append(
            {
                "value": float(safe_x),
                "wheel": str(at.worst_wheel[0]),
                "max_unloading_ratio": float(at.worst_ratio[0]),
                "t_worst_s": float(at.t_worst_s[0]),
                "s_worst_m": float(at.s_worst_m[0]),
                "first_unsafe_value": float(bad_x),
            }
        )
    return PermissibleRange(
        path,
        x0,
        (lo, hi),
        (ends[0], ends[1]),
        limit,
        (crit[0], crit[1]),
        scan,
        True,
        criterion.label,
        _reference(criterion),
        space.contact,
    )


@dataclass(frozen=True)
class AsymmetryMap:
    """Worst figure of the criterion on a grid of two parameters.

    Attributes
    ----------
    params : (str, str)
    current : (float, float)
    a, b : ndarray
        The grid values of each parameter.
    worst_ratio, contact_lost : ndarray (len(b), len(a))
    limit : float
    table : VariantTable
    label : str
    """

    params: tuple[str, str]
    current: tuple[float, float]
    a: np.ndarray
    b: np.ndarray
    worst_ratio: np.ndarray  # (len(b), len(a))
    contact_lost: np.ndarray
    limit: float
    table: VariantTable = field(repr=False)
    label: str = "dQ/Q0"
    reference: str = Q0_REFERENCE
    contact: str = "bilateral"

    @property
    def safe(self) -> np.ndarray:
        """(len(b), len(a)) :func:`~asymdyn.vehicle.safety.criteria.is_safe` of every variant."""
        return is_safe(self.worst_ratio, self.limit, self.contact_lost)

    def to_dict(self) -> dict:
        """The ``asymmetry --json`` document of a map.

        Returns
        -------
        dict
        """
        doc = {
            "params": list(self.params),
            "current": list(self.current),
            "a": self.a.tolist(),
            "b": self.b.tolist(),
            "worst_ratio": [[None if np.isnan(x) else float(x) for x in row] for row in self.worst_ratio],
            "contact_lost": self.contact_lost.tolist(),
            "limit": self.limit,
            "invalid": self.table.invalid.reshape(self.worst_ratio.shape).tolist(),
            "safe_fraction": float(self.safe.mean()),
            "reference": self.reference,
        }
        if self.contact != "bilateral":
            doc["contact"] = self.contact
        return doc

    def describe(self) -> str:
        """One line: how much of the map is safe, and the worst figure.

        Returns
        -------
        str
        """
        n = self.safe.size
        return (
            f"{self.a.size} x {self.b.size} = {n} variants of {self.params[0]} and {self.params[1]}: "
            f"{100 * self.safe.mean():.1f} % safe (max {self.label} <= {self.limit:g}, contact kept); "
            f"worst {np.nanmax(self.worst_ratio):.3f}"
        )


def asymmetry_map(
    space: ParameterSpace,
    pa: str,
    ra,
    pb: str,
    rb,
    grid: int,
    criterion: Criterion | None = None,
    progress=None,
    table: VariantTable | None = None,
) -> AsymmetryMap:
    """Evaluate an N x N grid of two parameters (one batch).

    Parameters
    ----------
    space : ParameterSpace
    pa, pb : str
        The two parameters.
    ra, rb : (float, float)
        Their ranges.
    grid : int
        Points per parameter.
    criterion : Criterion, optional
    progress : callable(int), optional
    table : VariantTable, optional
        The variants already computed (a stored sweep) of :func:`map_grid`.

    Returns
    -------
    AsymmetryMap
    """
    criterion = criterion or Unloading()
    a = np.linspace(ra[0], ra[1], grid)
    b = np.linspace(rb[0], rb[1], grid)
    A, Bg = np.meshgrid(a, b)
    if table is None:
        table = evaluate(space, [pa, pb], map_grid(ra, rb, grid), progress, criterion)
    ratio = table.worst_ratio.reshape(A.shape)
    lost = table.contact_lost.reshape(A.shape)
    return AsymmetryMap(
        (pa, pb),
        (space.current(pa), space.current(pb)),
        a,
        b,
        ratio,
        lost,
        criterion.limit,
        table,
        criterion.label,
        _reference(criterion),
        space.contact,
    )


def _reference(criterion: Criterion) -> str:
    """The Q0 reference a criterion's ratios use (a criterion without one: the default)."""
    return str(getattr(criterion, "reference", Q0_REFERENCE))


def map_grid(ra, rb, grid: int) -> np.ndarray:
    """The (grid^2, 2) variants of a map, first parameter fastest.

    Parameters
    ----------
    ra, rb : (float, float)
        Ranges of the two parameters.
    grid : int
        Points per parameter, >= 2.

    Returns
    -------
    ndarray (grid^2, 2)
    """
    if grid < 2:
        raise InputError("--grid", f"must be >= 2, got {grid}")
    check_memory("--grid", float(grid) ** 2 * 512, f"{grid} x {grid} = {grid**2:,} variants")
    A, Bg = np.meshgrid(np.linspace(ra[0], ra[1], grid), np.linspace(rb[0], rb[1], grid))
    return np.column_stack([A.ravel(), Bg.ravel()])


def range_grid(space: ParameterSpace, path: str, lo: float, hi: float, points: int = 41) -> np.ndarray:
    """The scan of a permissible-range search: `points` values over [lo, hi] and the current one.

    Parameters
    ----------
    space : ParameterSpace
    path : str
    lo, hi : float
        The range, holding the current value.
    points : int

    Returns
    -------
    ndarray
        Sorted values, the current one among them.
    """
    x0 = space.current(path)
    check_memory("--grid", float(points) * 512, f"{points:,} variants")
    if not lo < hi:
        raise InputError("--range", f"expected LO < HI, got {lo:g} {hi:g}")
    if not lo <= x0 <= hi:
        raise InputError("--range", f"[{lo:g}, {hi:g}] does not contain the current value {path} = {x0:g}")
    return np.unique(np.concatenate([np.linspace(lo, hi, points), [x0]]))
