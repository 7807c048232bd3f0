"""Built-in vehicles, kept as TOML files a user can copy and edit.

``paper-9dof`` is the paper's Fig. 1 model with passenger-coach data,
``paper-9dof-asymmetric`` the same coach with an off-centre load and unequal springs
(the default vehicle of ``asymdyn run``), ``road-2axle`` a light truck.
"""

from __future__ import annotations

import os
from pathlib import Path

from asymdyn import resources
from asymdyn.defaults import DEFAULT_PRESET
from asymdyn.io import parse_toml, write_atomic

DEFAULT = DEFAULT_PRESET


def preset_names() -> tuple[str, ...]:
    """Names of the built-in vehicles.

    Returns
    -------
    tuple of str

    Examples
    --------
    >>> preset_names()
    ('paper-9dof', 'paper-9dof-asymmetric', 'road-2axle')
    """
    return resources.names(__name__)


def preset_text(name: str) -> str:
    """The TOML text of a preset, comments included.

    Parameters
    ----------
    name : str

    Returns
    -------
    str
    """
    return resources.text(__name__, name, "preset")


def preset(name: str = DEFAULT):
    """A built-in vehicle.

    Parameters
    ----------
    name : str

    Returns
    -------
    Vehicle

    Examples
    --------
    >>> preset("road-2axle").coordinates
    ('body.w', 'body.phix', 'body.phiy', 'axle1.w', 'axle1.phix', 'axle2.w', 'axle2.phix')
    """
    from asymdyn.vehicle.files import vehicle_from_dict

    return vehicle_from_dict(parse_toml(preset_text(name), name), source=name)


def write_preset(name: str, path: str | os.PathLike) -> Path:
    """Write a preset's TOML file (atomically) for the user to edit.

    Parameters
    ----------
    name : str
    path : path-like

    Returns
    -------
    Path
    """
    return write_atomic(path, preset_text(name))
