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

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt

from asymdyn.defaults import Q0_REFERENCE, UNLOADING_LIMIT
from asymdyn.vehicle.safety.loads import Reference, WheelLoadExtremes, axle_groups, axle_mean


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
    (:mod:`asymdyn.vehicle.analysis.twist`), a static solve per variant -- no scenario.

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
        from asymdyn.vehicle.analysis.twist import twisted_extremes

        return twisted_extremes(top, values, self.body_per_mille, self.bogie_per_mille)


#: The criteria by name, for ``asymmetry --criterion``; each is built as ``cls(limit=..., reference=...)``.
#: One with a ``static_extremes(top, values)`` method is evaluated without a scenario.
@dataclass(frozen=True)
class RandomUnloading(Unloading):
    """The rate of reaching the unloading level on random track, per km: safe while at or
    below the risk (``limit``); through the response spectrum, no time simulation
    (:mod:`asymdyn.vehicle.analysis.spectral`).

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
        from asymdyn.vehicle.analysis.batch import wheel_load_spectra
        from asymdyn.vehicle.analysis.spectral import gaussian_figures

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
