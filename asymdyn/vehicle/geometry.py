"""Where things are on a vehicle's plates: a body's extent (its springs', dampers' and
CoG's box) and whether a point lies on it -- for output points of scenarios and runs."""

from __future__ import annotations

import numpy as np

from asymdyn.errors import InputError


def body_extent(vehicle, body: str) -> tuple[np.ndarray, np.ndarray]:
    """The (X, Y) box of a body's plate: its springs', dampers' and CoG's extent.

    Parameters
    ----------
    vehicle : Vehicle
    body : str

    Returns
    -------
    lo, hi : ndarray (2,)

    Examples
    --------
    >>> import asymdyn
    >>> lo, hi = body_extent(asymdyn.preset("paper-9dof"), "body")
    >>> hi.tolist()
    [9.5, 1.0]
    """
    b = vehicle.body(body)
    pts = np.array([l.at for l in (*vehicle.springs, *vehicle.dampers) if body in (l.upper, l.lower)] + [b.cog])
    return pts.min(axis=0), pts.max(axis=0)


def point_on_body(vehicle, body: str, at) -> bool:
    """Whether a point lies on its body's plate (within :func:`body_extent`, padded by a
    quarter of it, at least 1 m).

    Parameters
    ----------
    vehicle : Vehicle
    body : str
    at : (X, Y)

    Returns
    -------
    bool
    """
    lo, hi = body_extent(vehicle, body)
    pad = np.maximum(0.25 * (hi - lo), 1.0)
    return not (np.any(np.asarray(at) < lo - pad) or np.any(np.asarray(at) > hi + pad))


def check_on_body(vehicle, i: int, body: str, at) -> None:
    """An output point must lie on its body's plate (within its springs' extent, padded).

    Parameters
    ----------
    vehicle : Vehicle
    i : int
        The point's index in ``output.points`` (for the message).
    body : str
    at : (X, Y)

    Raises
    ------
    InputError
        Naming ``output.points[i].at`` and the body's extent.
    """
    if not point_on_body(vehicle, body, at):
        lo, hi = body_extent(vehicle, body)
        raise InputError(
            f"output.points[{i}].at",
            f"{list(at)} lies outside body {body!r} (its springs span x {lo[0]:g}..{hi[0]:g}, y {lo[1]:g}..{hi[1]:g} m)",
        )
