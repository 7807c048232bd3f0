"""Built-in scenarios (TOML files): ``bump-left`` (default of ``asymdyn run``), ``twist``."""

from __future__ import annotations

from importlib import resources

from asymdyn.errors import InputError

DEFAULT = "bump-left"


def scenario_names() -> tuple[str, ...]:
    files = resources.files(__name__).iterdir()
    return tuple(sorted(f.name.removesuffix(".toml") for f in files if f.name.endswith(".toml")))


def scenario_text(name: str) -> str:
    if name not in scenario_names():
        raise InputError("scenario", f"unknown scenario {name!r}; built-in scenarios are {list(scenario_names())}")
    return resources.files(__name__).joinpath(f"{name}.toml").read_text(encoding="utf-8")


def builtin_scenario(name: str = DEFAULT):
    """A built-in scenario.

    Examples
    --------
    >>> builtin_scenario().left.shape
    'cosine-bump'
    """
    import tomllib

    from asymdyn.vehicle.excitation import scenario_from_dict

    return scenario_from_dict(tomllib.loads(scenario_text(name)))
