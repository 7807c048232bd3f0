"""pydantic's first validation error as one InputError naming the field the way the file does."""

from __future__ import annotations

from pydantic import ValidationError

from asymdyn.errors import InputError


def input_error(exc: ValidationError, what: str, tags=()) -> InputError:
    """``section[i].key: message`` from a pydantic error.

    Parameters
    ----------
    what : str
        The kind of file, for unknown keys ("the scenario file format").
    tags : iterable of str
        Discriminator values pydantic puts in the location (left out of the field name).
    """
    e = exc.errors()[0]
    loc: list[str] = []
    for x in e["loc"]:
        if isinstance(x, int) and loc:
            loc[-1] = f"{loc[-1]}[{x}]"
        elif str(x) not in tags:
            loc.append(str(x))
    msg = e["msg"].removeprefix("Value error, ")
    kind = e["type"]
    if kind == "extra_forbidden":
        msg = f"unknown key (not part of {what})"
    elif kind == "missing":
        msg = "is required"
    elif kind == "union_tag_invalid":
        msg = f"{msg}, got {e.get('input')!r}"
    elif "input" in e and kind != "value_error":
        msg = f"{msg}, got {e['input']!r}"
    return InputError(".".join(loc), msg)
