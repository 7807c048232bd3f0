"""The accepted risk of the random criterion, as a rate per km.

The random criterion (:class:`~asymdyn.vehicle.safety.criteria.RandomUnloading`) is safe
while the rate of reaching the unloading level is at or below its ``limit``, in
exceedances per km. A risk is written either as that rate, ``"1e-4/km"``, or as the
probability of at least one exceedance over a run of some length, ``"1e-3/run"``: the
exceedances are a Poisson stream, so a probability ``P`` over ``L`` km is the rate
``-ln(1 - P) / L``.
"""

from __future__ import annotations

import math
import re

from asymdyn.errors import InputError

_GRAMMAR = re.compile(r"\s*([0-9.eE+-]+)\s*(?:/|per)\s*(km|run)\s*")


def risk_per_km(text: str, length_m: float) -> float:
    """A risk (``"1e-4/km"`` or ``"1e-3/run"``) as the rate of exceedances per km.

    Parameters
    ----------
    text : str
        A rate per km, ``"<number>/km"``, or a probability per run, ``"<number>/run"``
        (``per`` may stand for ``/``).
    length_m : float
        The run of a ``/run`` probability, m (not used for a rate per km).

    Returns
    -------
    float
        Exceedances per km.

    Raises
    ------
    InputError
        With field ``"risk"`` for text that is no risk, or ``"length_m"`` for a run
        that is no length > 0.

    Examples
    --------
    >>> risk_per_km("1e-4/km", 10e3)
    0.0001
    >>> round(risk_per_km("1e-3/run", 10e3), 10)   # -ln(1 - 1e-3) / 10 km
    0.00010005
    """
    m = _GRAMMAR.fullmatch(text)
    if not m:
        raise InputError(
            "risk", f"expected a rate per km ('1e-4/km') or a probability per run ('1e-3/run'), got {text!r}"
        )
    try:
        value = float(m.group(1))
    except ValueError:
        raise InputError("risk", f"{m.group(1)!r} is not a number") from None
    if not (math.isfinite(value) and value > 0):
        raise InputError("risk", f"must be > 0, got {text!r}")
    if m.group(2) == "km":
        return value
    if not value < 1:
        raise InputError("risk", f"a probability per run must be < 1, got {value:g}")
    km = length_m / 1e3
    if not (math.isfinite(km) and km > 0):
        raise InputError("length_m", f"must be a length > 0, got {length_m!r} m")
    return float(-math.log1p(-value) / km)
