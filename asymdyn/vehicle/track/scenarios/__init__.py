"""Built-in scenarios (TOML files): ``bump-left`` (default of ``asymdyn run``), ``twist``."""

from __future__ import annotations

from asymdyn import resources
from asymdyn.defaults import DEFAULT_SCENARIO
from asymdyn.io import parse_toml

DEFAULT = DEFAULT_SCENARIO


def scenario_names() -> tuple[str, ...]:
    """Names of the built-in scenarios.

    Returns
    -------
    tuple of str
    """
    return resources.names(__name__)


def scenario_text(name: str) -> str:
    """The TOML text of a built-in scenario, comments included.

    Parameters
    ----------
    name : str

    Returns
    -------
    str
    """
    return resources.text(__name__, name, "scenario")


def builtin_scenario(name: str = DEFAULT):
    """A built-in scenario.

    Parameters
    ----------
    name : str

    Returns
    -------
    Scenario

    Examples
    --------
    >>> builtin_scenario().left.shape
    'cosine-bump'
    """
    from asymdyn.vehicle.track.scenario import scenario_from_dict

    return scenario_from_dict(parse_toml(scenario_text(name), name))


def fitted_to(scenario, vehicle):
    """A built-in scenario's output points made to fit a vehicle: they are the coach's
    (its carbody's corners and centre); on another vehicle, whose bodies they miss, they
    become the same three places of its own most-sprung body -- front left corner,
    centre, rear right corner of its springs' extent. Points that fit stay.

    Parameters
    ----------
    scenario : Scenario
        A built-in scenario.
    vehicle : Vehicle

    Returns
    -------
    Scenario
        `scenario`, or a copy with the points replaced.

    Examples
    --------
    >>> import asymdyn
    >>> sc = fitted_to(builtin_scenario(), asymdyn.preset("road-2axle"))
    >>> [tuple(round(x, 3) for x in p.at) for p in sc.output.points]
    [(1.35, 0.55), (0.0, 0.0), (-1.35, -0.55)]
    """
    from asymdyn.vehicle.geometry import body_extent, point_on_body

    names = {b.name for b in vehicle.bodies}
    if all(p.body in names and point_on_body(vehicle, p.body, p.at) for p in scenario.output.points):
        return scenario
    body = max(vehicle.bodies, key=lambda b: sum(s.upper == b.name for s in vehicle.springs)).name
    lo, hi = body_extent(vehicle, body)
    corners = [(hi[0], hi[1]), (0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])), (lo[0], lo[1])]
    points = tuple(
        p.model_copy(update={"body": body, "at": (float(x), float(y))})
        for p, (x, y) in zip(scenario.output.points, corners)
    )
    return scenario.model_copy(update={"output": scenario.output.model_copy(update={"points": points})})
