"""Running-safety criteria behind one small protocol (SPEC A.6).

A criterion has a ``name``, a ``limit`` and a per-wheel evaluation over
:class:`WheelLoadExtremes` -- the static, smallest and largest wheel loads of one
response or of a batch of variants, with the sample where each extreme occurs. The
verdict is one rule for every user (``simulate``, the batched engine, the asymmetry
search, sweeps, the report): :func:`is_safe` -- every criterion at or below its
limit, and every wheel in contact (Q > 0; past that the linear model is not valid).

The first criterion is EN 14363's wheel unloading ``dQ/Q0 = (Q0 - Qmin)/Q0 <= 0.6``
(:class:`Unloading`); a new one is a class here with the same members (``name``,
``label``, ``limit``, ``per_wheel``; built as ``cls(limit=..., reference=...)``), added
to :data:`CRITERIA` -- the command line, the batched search, sweeps and reports take it
from there.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal, Protocol

import numpy as np
import numpy.typing as npt

from asymdyn.defaults import Q0_REFERENCE, UNLOADING_LIMIT

Reference = Literal["wheel", "axle"]


def axle_groups(positions: np.ndarray) -> np.ndarray:
    """Axle index of each wheel: wheels at the same X (to 1 mm) share an axle.

    Parameters
    ----------
    positions : ndarray (n_wheels, 2)

    Returns
    -------
    ndarray of int (n_wheels,)

    Examples
    --------
    >>> axle_groups(np.array([[10.75, 1.0], [10.75, -1.0], [8.25, 1.0]])).tolist()
    [1, 1, 0]
    """
    keys = np.round(np.asarray(positions)[:, 0], 3)
    _, idx = np.unique(keys, return_inverse=True)
    return idx


def axle_mean(Q0: np.ndarray, axle: np.ndarray) -> np.ndarray:
    """Mean static load of each wheel's axle, broadcast back to the wheels.

    Parameters
    ----------
    Q0 : ndarray (..., n_wheels)
    axle : ndarray of int (n_wheels,)

    Returns
    -------
    ndarray (..., n_wheels)

    Examples
    --------
    >>> axle_mean(np.array([40e3, 60e3, 50e3]), np.array([0, 0, 1])).tolist()
    [50000.0, 50000.0, 50000.0]
    """
    n = axle.max() + 1
    onehot = np.eye(n)[axle]  # (nw, n_axles)
    return (Q0 @ onehot / onehot.sum(axis=0)) @ onehot.T


@dataclass(frozen=True)
class WheelLoadExtremes:
    """Per variant (leading axis, B = 1 for one response) and wheel: the static load Q0,
    the smallest and largest load Q(t), and the sample index of each.

    Attributes
    ----------
    wheels : tuple of str
    positions : ndarray (n_wheels, 2)
    static_load, min_load, max_load : ndarray (B, n_wheels)
        N.
    argmin, argmax : ndarray of int (B, n_wheels)
        Sample indices of the extremes.
    """

    wheels: tuple[str, ...]
    positions: np.ndarray
    static_load: np.ndarray
    min_load: np.ndarray
    max_load: np.ndarray
    argmin: np.ndarray
    argmax: np.ndarray

    @classmethod
    def from_history(
        cls, loads: np.ndarray, static: np.ndarray, wheels: Sequence[str], positions: np.ndarray
    ) -> WheelLoadExtremes:
        """The extremes of one load history.

        Parameters
        ----------
        loads : ndarray (N, n_wheels)
            Q(t), N.
        static : ndarray (n_wheels,)
            Q0, N.
        wheels : sequence of str
        positions : array_like (n_wheels, 2)

        Returns
        -------
        WheelLoadExtremes
            With B = 1.
        """
        return cls(
            tuple(wheels),
            np.asarray(positions, dtype=float).reshape(-1, 2),
            np.asarray(static)[None],
            loads.min(axis=0)[None],
            loads.max(axis=0)[None],
            loads.argmin(axis=0)[None],
            loads.argmax(axis=0)[None],
        )

    def reference_load(self, reference: Reference) -> np.ndarray:
        """Q0 of a ratio: the wheel's own static load, or the mean of its axle's wheels.

        Parameters
        ----------
        reference : {"wheel", "axle"}

        Returns
        -------
        ndarray (B, n_wheels)
        """
        if reference == "wheel":
            return self.static_load
        return axle_mean(self.static_load, axle_groups(self.positions))

    @property
    def contact_lost(self) -> np.ndarray:
        """(B, n_wheels): the load reached zero somewhere."""
        return self.min_load <= 0

    def with_unilateral_contact(self) -> WheelLoadExtremes:
        """The extremes of the same runs with unilateral contact, from the bilateral ones.

        Exact for the smallest load: up to the first instant a load reaches zero the two
        models are the same system, so a run whose loads stay positive is unchanged, and a
        run where one reaches zero lifts off there, and with unilateral contact no load
        is ever below zero -- its smallest load is 0, ``dQ/Q0 = 1`` against its own Q0.
        Only the sample of that minimum is the bilateral model's deepest unloading, not
        the lift-off instant; and the largest loads after a lift-off (the landing) are
        not those of the unilateral run, so they are only as good as the bilateral model.

        Returns
        -------
        WheelLoadExtremes

        Examples
        --------
        >>> import numpy as np
        >>> ex = WheelLoadExtremes.from_history(np.array([[5e4], [-1e3]]), np.array([5e4]), ["1L"], [[0, 1]])
        >>> float(ex.with_unilateral_contact().min_load[0, 0])
        0.0
        """
        return dataclasses.replace(self, min_load=np.maximum(self.min_load, 0.0))


class LoadTracker:
    """The extremes of a load history seen chunk by chunk (a streaming run, or the
    chunks of one): smallest and largest Q of every wheel with their sample, and the
    first sample where it reached zero.

    Parameters
    ----------
    n_wheels : int

    Examples
    --------
    >>> tr = LoadTracker(1)
    >>> tr.update(0, np.array([[5e4], [3e4]]))
    >>> tr.update(2, np.array([[-1e3], [6e4]]))
    >>> tr.min_load.tolist(), tr.argmin.tolist(), tr.argmax.tolist(), tr.first_lost.tolist()
    ([-1000.0], [2], [3], [2])
    """

    def __init__(self, n_wheels: int):
        self.min_load = np.full(n_wheels, np.inf)
        self.max_load = np.full(n_wheels, -np.inf)
        self.argmin = np.zeros(n_wheels, dtype=int)
        self.argmax = np.zeros(n_wheels, dtype=int)
        self.first_lost = np.full(n_wheels, -1)

    def update(self, k0: int, loads: np.ndarray) -> None:
        """Take in the loads of samples k0, k0 + 1, ...

        Parameters
        ----------
        k0 : int
            Index of the chunk's first sample.
        loads : ndarray (L, n_wheels)
            N.
        """
        cols = np.arange(loads.shape[1])
        i, j = loads.argmin(axis=0), loads.argmax(axis=0)
        lo, hi = loads[i, cols], loads[j, cols]
        better = lo < self.min_load  # strict: the first sample of a tie, as argmin over the whole
        self.min_load = np.where(better, lo, self.min_load)
        self.argmin = np.where(better, k0 + i, self.argmin)
        better = hi > self.max_load
        self.max_load = np.where(better, hi, self.max_load)
        self.argmax = np.where(better, k0 + j, self.argmax)
        if np.any(lo <= 0):
            lost = loads <= 0
            first = np.where(lost.any(axis=0), k0 + lost.argmax(axis=0), -1)
            self.first_lost = np.where(self.first_lost < 0, first, self.first_lost)

    def extremes(self, static: np.ndarray, wheels: Sequence[str], positions) -> WheelLoadExtremes:
        """The extremes so far as :class:`WheelLoadExtremes` (B = 1).

        Parameters
        ----------
        static : ndarray (n_wheels,)
            Q0, N.
        wheels : sequence of str
        positions : array_like (n_wheels, 2)

        Returns
        -------
        WheelLoadExtremes
        """
        return WheelLoadExtremes(
            tuple(wheels),
            np.asarray(positions, dtype=float).reshape(-1, 2),
            np.asarray(static, dtype=float)[None],
            self.min_load[None],
            self.max_load[None],
            self.argmin[None],
            self.argmax[None],
        )


class Criterion(Protocol):
    """What a safety criterion is: a name, a limit, and a figure per wheel (larger is worse).

    A dataclass with the fields ``name``, ``label`` and ``limit`` and the method
    :meth:`per_wheel` satisfies it (:class:`Unloading`).
    """

    @property
    def name(self) -> str:
        """The criterion's name (``"unloading"``)."""
        ...

    @property
    def label(self) -> str:
        """How tables and plots name its figure (``"dQ/Q0"``)."""
        ...

    @property
    def limit(self) -> float:
        """Safe while the figure is at or below it."""
        ...

    def per_wheel(self, extremes: WheelLoadExtremes) -> tuple[np.ndarray, np.ndarray]:
        """The figure of every variant and wheel, and the sample index of its worst case.

        Parameters
        ----------
        extremes : WheelLoadExtremes

        Returns
        -------
        value : ndarray (B, n_wheels)
        where : ndarray of int (B, n_wheels)
        """
        ...


@dataclass(frozen=True)
class Unloading:
    """EN 14363 wheel unloading ``dQ/Q0 = (Q0 - Qmin)/Q0``, limit 0.6.

    Parameters
    ----------
    limit : float
        The largest permissible ratio.
    reference : {"axle", "wheel"}
        Q0: the mean static load of the wheel's wheelset (EN 14363; the static
        imbalance of an off-centre load counts as unloading), or the wheel's own.

    Examples
    --------
    >>> ex = WheelLoadExtremes(("1L", "1R"), np.array([[0.0, 0.75], [0.0, -0.75]]),
    ...     np.array([[40e3, 60e3]]), np.array([[20e3, 30e3]]), np.array([[50e3, 70e3]]),
    ...     np.array([[3, 4]]), np.array([[1, 2]]))
    >>> Unloading(reference="wheel").per_wheel(ex)[0].tolist()
    [[0.5, 0.5]]
    >>> Unloading().per_wheel(ex)[0].tolist()      # the wheelset mean, 50 kN
    [[0.6, 0.4]]
    """

    limit: float = UNLOADING_LIMIT
    reference: Reference = Q0_REFERENCE
    name: str = "unloading"
    label: str = "dQ/Q0"

    def per_wheel(self, extremes: WheelLoadExtremes) -> tuple[np.ndarray, np.ndarray]:
        """dQ/Q0 of every wheel, at the time of its smallest load.

        Parameters
        ----------
        extremes : WheelLoadExtremes

        Returns
        -------
        value, where : ndarray (B, n_wheels)
        """
        Q0 = self.reference_load(extremes)
        return (Q0 - extremes.min_load) / Q0, extremes.argmin

    def reference_load(self, extremes: WheelLoadExtremes) -> np.ndarray:
        """Q0 of the ratio, (B, n_wheels).

        Parameters
        ----------
        extremes : WheelLoadExtremes

        Returns
        -------
        ndarray
        """
        return extremes.reference_load(self.reference)


@dataclass(frozen=True)
class TwistUnloading(Unloading):
    """dQ/Q0 in the EN 14363 twist test: the vehicle standing on a twisted track
    (:mod:`asymdyn.vehicle.twist`), a static solve per variant -- no scenario.

    Parameters
    ----------
    limit : float
    reference : {"axle", "wheel"}
    body_per_mille, bogie_per_mille : float, optional
        The twists; default the limit twists of the vehicle's bases.
    """

    name: str = "twist"
    label: str = "dQ/Q0 (twist test)"
    body_per_mille: float | None = None
    bogie_per_mille: float | None = None

    def static_extremes(self, top, values: np.ndarray) -> WheelLoadExtremes:
        """The level and twisted static loads of a batch of variants.

        Parameters
        ----------
        top : Topology
        values : ndarray (B, P)

        Returns
        -------
        WheelLoadExtremes
        """
        from asymdyn.vehicle.twist import twisted_extremes

        return twisted_extremes(top, values, self.body_per_mille, self.bogie_per_mille)


#: The criteria by name, for ``asymmetry --criterion``; each is built as ``cls(limit=..., reference=...)``.
#: One with a ``static_extremes(top, values)`` method is evaluated without a scenario.
@dataclass(frozen=True)
class RandomUnloading(Unloading):
    """The rate of reaching the unloading level on random track, per km: safe while at or
    below the risk (``limit``); through the response spectrum, no time simulation
    (:mod:`asymdyn.vehicle.random_track`).

    Parameters
    ----------
    limit : float
        The risk: exceedances of the level per km.
    level : float
        The dQ/Q0 whose exceedance is counted (EN 14363's 0.6).
    reference : {"axle", "wheel"}
    """

    name: str = "random"
    label: str = "exceedances of the unloading level per km"
    level: float = UNLOADING_LIMIT

    def spectral_rates(self, top, values: np.ndarray, scenario, supports_x: np.ndarray, unsprung: bool, f):
        """The exceedance rate per km of every variant's wheels, and their static loads.

        Parameters
        ----------
        top : Topology
        values : ndarray (B, P)
        scenario : Scenario
            Random profiles.
        supports_x : ndarray (n_supports,)
        unsprung : bool
        f : ndarray (F,)
            The frequency grid, Hz.

        Returns
        -------
        rate, static : ndarray (B, n_wheels)
            Per km; N.
        """
        from asymdyn.vehicle.batch import wheel_load_spectra
        from asymdyn.vehicle.random_track import gaussian_figures

        Qs, G = wheel_load_spectra(top, values, supports_x, scenario.speed, f, scenario.left.cross_spectrum, unsprung)
        Q0 = axle_mean(Qs, axle_groups(top.positions)) if self.reference == "axle" else Qs
        g = gaussian_figures(f, G, Qs, Q0, self.level, scenario.speed, 1e3)
        return g["rate"] / scenario.speed * 1e3, Qs


CRITERIA: dict[str, type] = {"unloading": Unloading, "twist": TwistUnloading, "random": RandomUnloading}


def is_safe(value: npt.ArrayLike, limit: float, contact_lost: npt.ArrayLike) -> np.ndarray:
    """The one verdict: a figure at or below its limit with every wheel in contact.

    NaN (a variant that could not be evaluated) is never safe.

    Parameters
    ----------
    value : array_like
        The criterion's worst figure.
    limit : float
    contact_lost : array_like of bool

    Returns
    -------
    ndarray of bool

    Examples
    --------
    >>> is_safe(np.array([0.3, 0.7, np.nan, 0.2]), 0.6, np.array([False, False, False, True])).tolist()
    [True, False, False, False]
    """
    value = np.asarray(value, dtype=float)
    return (value <= limit) & ~np.asarray(contact_lost, dtype=bool)


@dataclass(frozen=True)
class WheelAssessment:
    """One wheel's figures over a response (SPEC ``simulate --json``, per wheel)."""

    name: str
    at: tuple[float, float]
    static_load_n: float
    min_load_n: float
    max_load_n: float
    max_unloading_ratio: float
    t_worst_s: float
    s_worst_m: float
    contact_lost: bool
    t_contact_lost_s: float | None
    reference_load_n: float


@dataclass(frozen=True)
class Assessment:
    """Per-wheel figures and the verdict of one response.

    ``safe`` is :func:`is_safe` of the worst ratio. ``valid_until_s`` is the first
    time of loss of contact (the linear model's validity ends there), None when
    contact holds.
    """

    wheels: tuple[WheelAssessment, ...]
    limit: float
    reference: str = Q0_REFERENCE
    flights: tuple[Any, ...] | None = None  # unilateral contact: every lift-off (asymdyn.vehicle.contact.Flight)
    speed: float = 0.0

    @property
    def max_unloading_ratio(self) -> float:
        """The worst dQ/Q0 over the wheels."""
        return max(w.max_unloading_ratio for w in self.wheels)

    @property
    def contact_lost(self) -> bool:
        """Whether any wheel lost contact."""
        if self.flights is not None:
            return bool(self.flights)
        return any(w.contact_lost for w in self.wheels)

    @property
    def valid_until_s(self) -> float | None:
        """First time of loss of contact, s, where the linear model stops being valid (None:
        contact held, or unilateral contact followed the lift-off)."""
        if self.flights is not None:
            return None
        times = [w.t_contact_lost_s for w in self.wheels if w.t_contact_lost_s is not None]
        return min(times) if times else None

    @property
    def safe(self) -> bool:
        """The verdict (:func:`is_safe`)."""
        return bool(is_safe(self.max_unloading_ratio, self.limit, self.contact_lost))

    @property
    def critical(self) -> WheelAssessment:
        """The wheel with the worst ratio."""
        return max(self.wheels, key=lambda w: w.max_unloading_ratio)

    def verdict(self) -> str:
        """The verdict in one line: worst ratio, where and when, SAFE or UNSAFE.

        Returns
        -------
        str
        """
        worst = self.critical
        text = (
            f"max dQ/Q0 = {self.max_unloading_ratio:.3f} at wheel {worst.name} "
            f"(t = {worst.t_worst_s:.3f} s, s = {worst.s_worst_m:.2f} m), limit {self.limit:g}: "
        )
        if self.flights:
            return text + f"UNSAFE, {len(self.flights)} lift-off(s) (unilateral contact followed)"
        if self.contact_lost:
            return text + f"UNSAFE, wheel contact lost (linear model not valid after {self.valid_until_s:.3f} s)"
        return text + ("SAFE" if self.safe else "UNSAFE")

    def to_dict(self) -> dict:
        """The ``simulate --json`` shape of SPEC "Files and commands".

        Returns
        -------
        dict
        """
        doc: dict[str, Any] = {
            "wheels": [
                {
                    "name": w.name,
                    "at": list(w.at),
                    "static_load_n": w.static_load_n,
                    "min_load_n": w.min_load_n,
                    "max_load_n": w.max_load_n,
                    "max_unloading_ratio": w.max_unloading_ratio,
                    "t_worst_s": w.t_worst_s,
                    "s_worst_m": w.s_worst_m,
                    "contact_lost": w.contact_lost,
                    "t_contact_lost_s": w.t_contact_lost_s,
                    "reference_load_n": w.reference_load_n,
                }
                for w in self.wheels
            ],
            "contact_lost": self.contact_lost,
            "max_unloading_ratio": self.max_unloading_ratio,
            "limit": self.limit,
            "reference": self.reference,
            "safe": self.safe,
            "valid_until_s": self.valid_until_s,
        }
        if self.flights is not None:  # unilateral contact: what each wheel did in the air
            doc["contact"] = "unilateral"
            doc["flights"] = [
                {
                    "wheel": f.wheel,
                    "t_off_s": f.t_off_s,
                    "t_on_s": f.t_on_s,
                    "max_lift_m": f.max_lift_m,
                    "t_max_lift_s": f.t_max_lift_s,
                    "s_max_lift_m": self.speed * f.t_max_lift_s + w.at[0],
                    "landing_speed_m_s": f.landing_speed_m_s,
                }
                for f in self.flights
                for w in self.wheels
                if w.name == f.wheel
            ]
            for entry in doc["wheels"]:
                mine = [f for f in self.flights if f.wheel == entry["name"]]
                entry["lift_offs"] = [[f.t_off_s, f.t_on_s] for f in mine]
                best = max(mine, key=lambda f: f.max_lift_m, default=None)
                entry["max_lift_m"] = best.max_lift_m if best else 0.0
                entry["s_max_lift_m"] = self.speed * best.t_max_lift_s + entry["at"][0] if best else None
        return doc


def with_flights(assessment: Assessment, flights: tuple, speed: float) -> Assessment:
    """The assessment of a response with unilateral contact: its flights attached.

    Parameters
    ----------
    assessment : Assessment
    flights : tuple of Flight
    speed : float
        m/s, for the track positions of the largest lifts.

    Returns
    -------
    Assessment
    """
    return dataclasses.replace(assessment, flights=tuple(flights), speed=float(speed))


def assess_wheel_loads(
    t: np.ndarray,
    loads: np.ndarray,
    static: np.ndarray,
    names: Sequence[str],
    positions: Sequence,
    speed: float,
    criterion: Unloading | None = None,
) -> Assessment:
    """Unloading ratio and contact of every wheel from its load history.

    Parameters
    ----------
    t : ndarray (N,)
    loads : ndarray (N, n_wheels)
        Q(t), N.
    static : ndarray (n_wheels,)
        Q0, N.
    names, positions : sequences
        Wheel names and (X, Y).
    speed : float
        m/s: the worst case's track position is ``speed * t + X``.
    criterion : Unloading, optional
        Default: EN 14363's limit 0.6, Q0 of the default reference.

    Returns
    -------
    Assessment

    Examples
    --------
    >>> t = np.linspace(0, 1, 11)
    >>> Q = 50e3 + 30e3 * np.sin(2 * np.pi * t)[:, None]
    >>> a = assess_wheel_loads(t, Q, np.array([50e3]), ["1L"], [(0.0, 0.75)], speed=10.0)
    >>> round(a.max_unloading_ratio, 3), a.safe, a.wheels[0].s_worst_m
    (0.571, True, 8.0)
    """
    tracker = LoadTracker(loads.shape[1])
    tracker.update(0, loads)
    dt = float(t[1] - t[0]) if len(t) > 1 else 0.0
    return assess_tracked(dt, tracker, static, names, positions, speed, criterion, float(t[0]))


def assess_tracked(
    dt: float,
    tracker: LoadTracker,
    static: np.ndarray,
    names: Sequence[str],
    positions: Sequence,
    speed: float,
    criterion: Unloading | None = None,
    t0: float = 0.0,
) -> Assessment:
    """:func:`assess_wheel_loads` from the extremes a :class:`LoadTracker` kept.

    Parameters
    ----------
    dt : float
        Sample step, s: sample k is at ``t0 + k dt``.
    tracker : LoadTracker
    static : ndarray (n_wheels,)
        Q0, N.
    names, positions : sequences
        Wheel names and (X, Y).
    speed : float
        m/s.
    criterion : Unloading, optional
    t0 : float
        Time of sample 0, s.

    Returns
    -------
    Assessment
    """
    criterion = criterion or Unloading()
    t = lambda k: t0 + k * dt  # noqa: E731  (uniform samples: no time array needed)
    ex = tracker.extremes(static, names, positions)
    ratio, where = (x[0] for x in criterion.per_wheel(ex))
    Q0 = criterion.reference_load(ex)[0]
    out = []
    for j, name in enumerate(names):
        k = int(where[j])
        first_lost = int(tracker.first_lost[j])
        out.append(
            WheelAssessment(
                name=name,
                at=(float(ex.positions[j, 0]), float(ex.positions[j, 1])),
                static_load_n=float(ex.static_load[0, j]),
                min_load_n=float(ex.min_load[0, j]),
                max_load_n=float(ex.max_load[0, j]),
                max_unloading_ratio=float(ratio[j]),
                t_worst_s=float(t(k)),
                s_worst_m=float(speed * t(k) + ex.positions[j, 0]),
                contact_lost=first_lost >= 0,
                t_contact_lost_s=None if first_lost < 0 else float(t(first_lost)),
                reference_load_n=float(Q0[j]),
            )
        )
    return Assessment(tuple(out), float(criterion.limit), criterion.reference)
