"""Permissible asymmetry (SPEC A.7): how far one or two asymmetries may go before the
vehicle stops being safe by a criterion (max dQ/Q0 <= limit and no loss of contact, by
default): the safe interval of one parameter (:func:`permissible_range`) and the safe
region of two (:func:`asymmetry_map`).

The parameters are the paths of :class:`~asymdyn.vehicle.search.variants.ParameterSpace`;
the variants are evaluated in batches by the criterion's route
(:func:`~asymdyn.vehicle.search.routes.evaluate`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from asymdyn.budget import check_memory
from asymdyn.defaults import Q0_REFERENCE, RANGE_POINTS
from asymdyn.errors import InputError
from asymdyn.vehicle.safety.criteria import Criterion, get_criterion, is_safe
from asymdyn.vehicle.search.routes import evaluate
from asymdyn.vehicle.search.variants import ParameterSpace, VariantTable

__all__ = [
    "AsymmetryMap",
    "ParameterSpace",
    "PermissibleRange",
    "VariantTable",
    "asymmetry_map",
    "evaluate",
    "map_grid",
    "permissible_range",
    "range_grid",
]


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
    points: int = RANGE_POINTS,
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
    criterion = get_criterion(criterion)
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
            criterion.reference,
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
        criterion.reference,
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
    criterion = get_criterion(criterion)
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
        criterion.reference,
        space.contact,
    )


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
        raise InputError("grid", f"must be >= 2, got {grid}")
    check_memory("grid", float(grid) ** 2 * 512, f"{grid} x {grid} = {grid**2:,} variants")
    A, Bg = np.meshgrid(np.linspace(ra[0], ra[1], grid), np.linspace(rb[0], rb[1], grid))
    return np.column_stack([A.ravel(), Bg.ravel()])


def range_grid(space: ParameterSpace, path: str, lo: float, hi: float, points: int = RANGE_POINTS) -> np.ndarray:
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
    check_memory("grid", float(points) * 512, f"{points:,} variants")
    if not lo < hi:
        raise InputError("range", f"expected LO < HI, got {lo:g} {hi:g}")
    if not lo <= x0 <= hi:
        raise InputError("range", f"[{lo:g}, {hi:g}] does not contain the current value {path} = {x0:g}")
    return np.unique(np.concatenate([np.linspace(lo, hi, points), [x0]]))
