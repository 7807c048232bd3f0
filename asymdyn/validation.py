"""Validation at the door, shared by every file format: the frozen base model and the
one translator of pydantic's errors into an :class:`asymdyn.InputError` that names
the field the way the file does (``bodies.bogie1.mass``, ``springs[2] (A111).k``,
``flywheels[0].spin.rate``)."""

from __future__ import annotations

from collections.abc import Callable, Collection, Mapping

import numpy as np
from pydantic import BaseModel, ConfigDict, ValidationError, field_validator

from asymdyn.errors import InputError

FLOAT_RANGE = (1e-15, 1e15)  # |x| of any float in a file (0 allowed)


class Frozen(BaseModel):
    """Base of every description: immutable, unknown keys refused.

    Examples
    --------
    >>> class Box(Frozen):
    ...     mass: float
    >>> Box(mass=1.0).mass
    1.0
    """

    # no NaN or infinity in any float of any file: a rate of inf would hang an integrator
    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True, allow_inf_nan=False)

    @field_validator("*", mode="after")
    @classmethod
    def _representable(cls, value):
        """Every float of a file within 1e-15 <= |x| <= 1e15 (or 0): beyond, sums and
        products in the solve overflow or lose every digit (a speed of 1e308 m/s, a bump
        1e-300 m long)."""
        for x in value if isinstance(value, (tuple, list)) else (value,):
            if isinstance(x, float) and x != 0 and not (FLOAT_RANGE[0] <= abs(x) <= FLOAT_RANGE[1]):
                raise ValueError(
                    f"{x:g} is outside the range the solve can carry ({FLOAT_RANGE[0]:g} <= |x| <= "
                    f"{FLOAT_RANGE[1]:g}, or 0)"
                )
        return value


class FieldError(ValueError):
    """Raised inside a validator of a whole model when the culprit is another field.

    Parameters
    ----------
    field : str
        Dotted path of the offending field as the file names it.
    message : str
        What was expected and what was found.
    """

    def __init__(self, field: str, message: str):
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}")


def input_error(
    exc: ValidationError,
    what: str,
    tags: Collection[str] = (),
    items: Mapping[str, Callable[[int], str]] | None = None,
    points: Collection[str] = (),
) -> InputError:
    """The first pydantic error as one :class:`InputError` naming the field.

    Parameters
    ----------
    exc : pydantic.ValidationError
        The error.
    what : str
        The kind of file, for unknown keys (``"the scenario file format"``).
    tags : collection of str
        Discriminator values pydantic puts in the location (left out of the name).
    items : mapping of str to callable, optional
        For a top-level list, how the file names its i-th element, e.g.
        ``{"bodies": lambda i: f"bodies.{names[i]}"}``; default ``key[i]``.
    points : collection of str
        Keys holding an ``[X, Y]`` pair: a wrong shape names the whole pair.

    Returns
    -------
    InputError

    Examples
    --------
    >>> from pydantic import Field
    >>> class Box(Frozen):
    ...     mass: float = Field(gt=0)
    >>> try:
    ...     Box(mass=-1)
    ... except ValidationError as exc:
    ...     print(input_error(exc, "the box format"))
    mass: Input should be greater than 0, got -1
    """
    err = exc.errors()[0]
    ctx_error = err.get("ctx", {}).get("error")
    if isinstance(ctx_error, FieldError):  # a whole-model check blaming another field
        return InputError(ctx_error.field, ctx_error.message)
    loc = list(err["loc"])
    kind = err["type"]
    parts: list[str] = []
    if items and len(loc) > 1 and loc[0] in items and isinstance(loc[1], int):
        parts = [items[str(loc[0])](loc[1])]
        loc = loc[2:]
    shape_error = kind in ("missing", "tuple_type", "too_short", "too_long")
    if loc and loc[0] in points and len(loc) > 1 and isinstance(loc[1], int):
        loc = [loc[0]] if shape_error else [f"{loc[0]}[{loc[1]}]", *loc[2:]]
    for x in loc:
        if isinstance(x, int) and parts:
            parts[-1] = f"{parts[-1]}[{x}]"
        elif str(x) not in tags:
            parts.append(str(x))
    msg = err["msg"].removeprefix("Value error, ")
    if kind == "extra_forbidden":
        msg = f"unknown key (not part of {what})"
    elif shape_error and parts[-1:] and parts[-1] in points:
        msg = "expected [X, Y] in metres"
    elif kind == "missing":
        msg = "is required"
    elif "input" in err and kind != "value_error":
        msg = f"{msg}, got {err['input']!r}"
    return InputError(".".join(parts), msg)


SCALE_SPREAD = 1e12  # numbers further apart than this leave no digit for the smaller in one solve


def check_spread(values, spread: float = SCALE_SPREAD) -> None:
    """Refuse a number that is more than `spread` times above or below the others of its
    kind (masses, stiffnesses): double precision keeps ~16 digits, and solved together
    with the rest its effect would be rounding noise (a model that looks free or singular).

    Parameters
    ----------
    values : sequence of (str, float)
        Field paths and their positive values.
    spread : float

    Raises
    ------
    InputError
        Naming the field furthest from the median (in log scale).

    Examples
    --------
    >>> check_spread([("a.mass", 1.0), ("b.mass", 2.0)])   # fine: nothing raised
    """
    vals = [(p, float(v)) for p, v in values if v and v > 0]
    if len(vals) < 2:
        return
    logs = np.log10([v for _, v in vals])
    mid = float(np.median(logs))
    worst = int(np.argmax(np.abs(logs - mid)))
    if abs(logs[worst] - mid) > np.log10(spread):
        path, v = vals[worst]
        raise InputError(
            path,
            f"{v:g} is 1e{abs(logs[worst] - mid):.0f} times {'above' if logs[worst] > mid else 'below'} the "
            f"model's typical value ({10**mid:.3g}): further apart than {spread:.0e}, one solve cannot resolve "
            "both (check the units)",
        )
