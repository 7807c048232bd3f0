"""Result objects as JSON documents: a dataclass's fields, where they already are the
keys of the command line's ``--json``, become the document (``dataclasses.asdict``),
with a few renames -- instead of copying every field by hand.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np


def plain(value: Any) -> Any:
    """A value as JSON has it: tuples and arrays as lists, NumPy scalars as Python numbers.

    Parameters
    ----------
    value : object

    Returns
    -------
    object

    Examples
    --------
    >>> plain({"at": (1.0, np.float64(2.5)), "k": np.array([1, 2])})
    {'at': [1.0, 2.5], 'k': [1, 2]}
    """
    if isinstance(value, Mapping):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, (tuple, list)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


def as_record(obj: Any, rename: Mapping[str, str] | None = None, drop: tuple[str, ...] = ()) -> dict:
    """A dataclass instance as a JSON document: its fields in order, `rename` applied,
    `drop` left out (:func:`plain` values).

    Parameters
    ----------
    obj : dataclass instance
    rename : mapping of str to str, optional
        Field name -> key.
    drop : tuple of str
        Fields that are not part of the document.

    Returns
    -------
    dict

    Examples
    --------
    >>> @dataclasses.dataclass
    ... class Wheel:
    ...     name: str
    ...     at: tuple
    ...     load: float
    >>> as_record(Wheel("1L", (10.75, 1.0), 6e4), rename={"load": "load_n"})
    {'name': '1L', 'at': [10.75, 1.0], 'load_n': 60000.0}
    """
    rename = rename or {}
    return {
        rename.get(f.name, f.name): plain(getattr(obj, f.name)) for f in dataclasses.fields(obj) if f.name not in drop
    }


def json_safe(value: Any) -> Any:
    """A document JSON can hold: NaN and infinities (a figure that could not be evaluated,
    an instant that does not exist) become ``null``; everything else as :func:`plain`.

    Parameters
    ----------
    value : object

    Returns
    -------
    object

    Examples
    --------
    >>> json_safe({"t_worst_s": float("nan"), "rate": [1.0, float("inf")], "name": "1L"})
    {'t_worst_s': None, 'rate': [1.0, None], 'name': '1L'}
    """
    value = plain(value)
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list):
        return [json_safe(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
