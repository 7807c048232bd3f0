"""Running safety from the wheel loads: unloading ratio, loss of contact (SPEC A.6).

EN 14363 limits the wheel unloading ``dQ/Q0 = (Q0 - Qmin)/Q0`` to 0.6. A wheel
whose load reaches zero has lost contact: the linear model is no longer valid from
that time on, and the result says so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

EN14363_LIMIT = 0.6


@dataclass(frozen=True)
class WheelAssessment:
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


@dataclass(frozen=True)
class Assessment:
    """Per-wheel figures and the verdict.

    ``safe`` is True when every wheel keeps contact and its unloading ratio stays at
    or below ``limit``. ``valid_until_s`` is the first time of loss of contact (the
    linear model's validity ends there), None when contact holds.
    """

    wheels: tuple[WheelAssessment, ...]
    limit: float

    @property
    def max_unloading_ratio(self) -> float:
        return max(w.max_unloading_ratio for w in self.wheels)

    @property
    def contact_lost(self) -> bool:
        return any(w.contact_lost for w in self.wheels)

    @property
    def valid_until_s(self) -> float | None:
        times = [w.t_contact_lost_s for w in self.wheels if w.contact_lost]
        return min(times) if times else None

    @property
    def safe(self) -> bool:
        return not self.contact_lost and self.max_unloading_ratio <= self.limit

    @property
    def critical(self) -> WheelAssessment:
        return max(self.wheels, key=lambda w: w.max_unloading_ratio)

    def document(self) -> dict:
        """The ``simulate --json`` shape of SPEC "Files and commands"."""
        return {
            "wheels": [
                {"name": w.name, "at": list(w.at), "static_load_n": w.static_load_n, "min_load_n": w.min_load_n,
                 "max_load_n": w.max_load_n, "max_unloading_ratio": w.max_unloading_ratio,
                 "t_worst_s": w.t_worst_s, "s_worst_m": w.s_worst_m, "contact_lost": w.contact_lost,
                 "t_contact_lost_s": w.t_contact_lost_s}
                for w in self.wheels
            ],
            "contact_lost": self.contact_lost,
            "max_unloading_ratio": self.max_unloading_ratio,
            "limit": self.limit,
            "safe": self.safe,
            "valid_until_s": self.valid_until_s,
        }


def assess_wheel_loads(t: np.ndarray, loads: np.ndarray, static: np.ndarray, names, positions,
                       speed: float, limit: float = EN14363_LIMIT) -> Assessment:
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

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 1, 11)
    >>> Q = 50e3 + 30e3 * np.sin(2 * np.pi * t)[:, None]
    >>> a = assess_wheel_loads(t, Q, np.array([50e3]), ["1L"], [(0.0, 0.75)], speed=10.0)
    >>> round(a.max_unloading_ratio, 3), a.safe, a.wheels[0].s_worst_m
    (0.571, True, 8.0)
    """
    out = []
    for j, name in enumerate(names):
        Q, Q0 = loads[:, j], float(static[j])
        k = int(np.argmin(Q))
        lost = np.nonzero(Q <= 0)[0]
        out.append(WheelAssessment(
            name=name,
            at=tuple(float(x) for x in positions[j]),
            static_load_n=Q0,
            min_load_n=float(Q[k]),
            max_load_n=float(Q.max()),
            max_unloading_ratio=float((Q0 - Q[k]) / Q0),
            t_worst_s=float(t[k]),
            s_worst_m=float(speed * t[k] + positions[j][0]),
            contact_lost=bool(lost.size),
            t_contact_lost_s=float(t[lost[0]]) if lost.size else None,
        ))
    return Assessment(tuple(out), float(limit))
