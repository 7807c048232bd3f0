"""Read and write vehicle TOML files (SPEC "Files and commands").

All errors come out as :class:`asymdyn.InputError` naming the field, e.g.
``bodies.bogie1.mass: must be > 0 kg, got -2900``.
"""

from __future__ import annotations

import os
import tempfile
import tomllib
from pathlib import Path

import tomli_w
from pydantic import ValidationError

from asymdyn.errors import InputError
from asymdyn.vehicle.model import Vehicle


def read_toml(path: str | os.PathLike) -> dict:
    """Parse a TOML file, turning a missing or malformed file into an InputError."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(str(path), "no such file") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError) as exc:
        raise InputError(str(path), f"cannot be read as a text file ({exc.__class__.__name__})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(str(path), f"is not valid TOML: {exc}") from None


def load_vehicle(path: str | os.PathLike) -> Vehicle:
    """Read a vehicle file.

    Parameters
    ----------
    path : path-like
        A TOML file in the format of SPEC.md "Vehicle file".

    Returns
    -------
    Vehicle

    Examples
    --------
    >>> import asymdyn, tempfile, os
    >>> d = tempfile.mkdtemp()
    >>> p = asymdyn.vehicle.presets.write_preset("paper-9dof", os.path.join(d, "v.toml"))
    >>> asymdyn.load_vehicle(p).name
    'paper-9dof'
    """
    return vehicle_from_dict(read_toml(path), source=str(path))


def _named(items, what: str, field: str) -> list:
    if not isinstance(items, list) or not all(isinstance(x, dict) for x in items):
        raise InputError(field, f"expected an array of tables ([[{field}]]), got {type(items).__name__}")
    return [{"name": f"{what}{i + 1}", **x} for i, x in enumerate(items)]


def vehicle_from_dict(data: dict, source: str = "") -> Vehicle:
    """Build a validated :class:`Vehicle` from the parsed TOML mapping.

    Examples
    --------
    >>> v = vehicle_from_dict({"bodies": {"box": {"mass": "1 t", "dofs": ["w"]}},
    ...     "springs": [{"upper": "box", "lower": "ground", "at": [0, 0], "k": "1 MN/m"}]})
    >>> v.springs[0].k, v.springs[0].name
    (1000000.0, 'spring1')
    """
    data = dict(data)
    bodies = data.get("bodies", {})
    if not isinstance(bodies, dict):
        raise InputError("bodies", "expected tables [bodies.NAME]")
    body_names = list(bodies)
    for name, body in bodies.items():
        if not isinstance(body, dict):
            raise InputError(f"bodies.{name}", "expected a table with mass, Jx, Jy, cog")
    data["bodies"] = [{"name": name, **body} for name, body in bodies.items()]
    lists = {}
    for key, what in (("springs", "spring"), ("dampers", "damper"), ("wheels", "wheel")):
        if key in data:
            data[key] = lists[key] = _named(data[key], what, key)
    if "springs" not in data:
        raise InputError("springs", "at least one spring is needed ([[springs]] with upper, lower, at, k)")
    try:
        return Vehicle.model_validate(data)
    except ValidationError as exc:
        raise _input_error(exc, body_names, lists) from None


def _input_error(exc: ValidationError, body_names: list, lists: dict) -> InputError:
    """The first pydantic error, as one message naming the field the way the file does."""
    err = exc.errors()[0]
    loc = list(err["loc"])
    parts = []
    if loc and loc[0] == "bodies" and len(loc) > 1 and isinstance(loc[1], int):
        parts = ["bodies", str(body_names[loc[1]])]
        loc = loc[2:]
    elif loc and loc[0] in lists and len(loc) > 1 and isinstance(loc[1], int):
        parts = [f"{loc[0]}[{loc[1]}] ({lists[loc[0]][loc[1]].get('name')})"]
        loc = loc[2:]
    shape_error = err["type"] in ("missing", "tuple_type", "too_short", "too_long")
    if loc and loc[0] in ("cog", "at") and len(loc) > 1 and isinstance(loc[1], int):
        loc = [loc[0]] if shape_error else [f"{loc[0]}[{loc[1]}]", *loc[2:]]
    parts += [str(x) for x in loc]
    field = ".".join(parts)
    msg = err["msg"].removeprefix("Value error, ")
    ctx_error = err.get("ctx", {}).get("error")
    if getattr(ctx_error, "field", None):  # raised by a whole-vehicle check for another field
        return InputError(ctx_error.field, ctx_error.message)
    if err["type"] == "extra_forbidden":
        msg = "unknown key (not part of the vehicle file format)"
    elif shape_error and parts[-1:] in (["at"], ["cog"]):
        msg = "expected [X, Y] in metres"
    elif err["type"] == "missing":
        msg = "is required"
    elif err["type"] == "literal_error" or err["type"].startswith(("string", "float", "tuple")):
        msg = f"{msg}, got {err.get('input')!r}"
    return InputError(field, msg)


def write_vehicle(vehicle: Vehicle, path: str | os.PathLike) -> Path:
    """Write a vehicle as a TOML file that :func:`load_vehicle` reads back.

    Written atomically: a failure leaves no half-written file.
    """
    doc: dict = {"name": vehicle.name}
    if vehicle.order:
        doc["order"] = list(vehicle.order)
    if vehicle.notation != "paths":
        doc["notation"] = vehicle.notation
    doc["bodies"] = {
        b.name: b.model_dump(exclude={"name"}, exclude_none=True, mode="json") for b in vehicle.bodies
    }
    for key in ("springs", "dampers", "wheels"):
        items = getattr(vehicle, key)
        if items:
            doc[key] = [x.model_dump(exclude_none=True, mode="json") for x in items]
    return write_text_atomic(path, tomli_w.dumps(doc))


def write_atomic(path: str | os.PathLike, write) -> Path:
    """Call ``write(tmp_path)`` and rename the result onto `path`: a failure or an
    interruption leaves no half-written file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    """Write `text` to `path` through a temporary file and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)  # mkstemp makes it private; a written file is the user's to share
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
    return path
