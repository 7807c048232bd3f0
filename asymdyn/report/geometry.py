"""The geometry of a vehicle drawing, shared by the static and the interactive mode
pictures: drawing levels, plate outlines and the vertical displacement of points."""

from __future__ import annotations

import numpy as np

from asymdyn.vehicle.assemble import System, point_rows
from asymdyn.vehicle.model import GROUND


def levels(vehicle) -> dict[str, int]:
    """Drawing level of each body: 1 above the ground, one more per body below it.

    Parameters
    ----------
    vehicle : Vehicle

    Returns
    -------
    dict of str to int

    Examples
    --------
    >>> import asymdyn
    >>> levels(asymdyn.preset("paper-9dof"))["body"]
    2
    """
    level = {GROUND: 0}
    for _ in vehicle.bodies:
        for link in vehicle.springs:
            if link.lower in level:
                level[link.upper] = max(level.get(link.upper, 0), level[link.lower] + 1)
    return level


def outline(vehicle, body) -> np.ndarray:
    """A body's plate: the rectangle round its links' points and its CoG, padded.

    Parameters
    ----------
    vehicle : Vehicle
    body : Body

    Returns
    -------
    ndarray (5, 2)
        The closed ring (X, Y).

    Examples
    --------
    >>> import asymdyn
    >>> v = asymdyn.preset("paper-9dof")
    >>> outline(v, v.bodies[0]).shape
    (5, 2)
    """
    at = [link.at for link in (*vehicle.springs, *vehicle.dampers) if body.name in (link.upper, link.lower)]
    pts = np.array([*at, body.cog])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = np.maximum(0.12 * (hi - lo), 0.25)
    (x0, y0), (x1, y1) = lo - pad, hi + pad
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]])


def displacement(system: System, shape: np.ndarray, body, pts: np.ndarray) -> np.ndarray:
    """Vertical displacement of points of a body for a coordinate vector.

    Parameters
    ----------
    system : System
    shape : ndarray (n,)
    body : Body
    pts : ndarray (k, 2)

    Returns
    -------
    ndarray (k,)

    Examples
    --------
    >>> import asymdyn, numpy as np
    >>> s = asymdyn.assemble(asymdyn.preset("paper-9dof"))
    >>> q = np.zeros(s.n); q[list(s.coordinates).index("body.w")] = 0.01
    >>> displacement(s, q, s.vehicle.bodies[0], np.array([[1.0, 0.5]]))
    array([0.01])
    """
    return point_rows(system, [(body.name, p) for p in np.atleast_2d(pts)]) @ shape
