"""Scenarios (SPEC A.5): the speed, the profiles under each side, the output points.

A scenario runs the vehicle at ``speed`` over a left and a right profile (shapes in
:mod:`asymdyn.vehicle.track.profiles`); the ground support at (X, Y) sees its side's
profile at ``s = speed * t + X`` (Y > 0 left, Y < 0 right, Y = 0 the mean of both),
so a rear axle meets a feature ``dX / speed`` later than the front one.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from pydantic import PrivateAttr, ValidationError, model_validator

from asymdyn.budget import check_memory
from asymdyn.defaults import RUN_OUT_M
from asymdyn.errors import InputError
from asymdyn.io import read_toml
from asymdyn.units import Duration, Length, Speed
from asymdyn.validation import Frozen, input_error
from asymdyn.vehicle.track.profiles import SHAPES, Profile


class Point(Frozen):
    """A point of a body whose vertical motion is recorded."""

    body: str
    at: tuple[Length, Length]


class Output(Frozen):
    """Extra points whose motion a response records."""

    points: tuple[Point, ...] = ()


def right_like(left):
    """The right profile of a scenario that gives only the left: the same profile -- for
    a random one, the other rail or wheel track of the same random surface.

    Parameters
    ----------
    left : Profile

    Returns
    -------
    Profile
    """
    return left.model_copy(update={"side": "right"}) if left.random else left


class Scenario(Frozen):
    """Speed, duration, output step, left and right profiles, extra output points.

    Examples
    --------
    >>> sc = scenario_from_dict({"speed": "108 km/h", "dt": 0.001, "duration": 2.0,
    ...     "left": {"shape": "cosine-bump", "start": 15, "length": 6, "height": 0.01}})
    >>> sc.speed, sc.right.shape        # right omitted: the same as the left
    (30.0, 'cosine-bump')
    """

    speed: Speed
    duration: Duration | None = None
    dt: Duration = 0.001
    left: Profile
    right: Profile | None = None
    output: Output = Output()

    _right_follows_left: bool = PrivateAttr(False)

    @model_validator(mode="after")
    def _right(self):
        if self.right is None:
            object.__setattr__(self, "right", right_like(self.left))
            self._right_follows_left = True
        return self

    @property
    def right_follows_left(self) -> bool:
        """True when the file gave no right profile: the right is "the same as the left"
        (SPEC), so a variant that changes the left changes the right with it."""
        return self._right_follows_left

    def describe(self) -> str:
        """Left and right shapes and the speed, in words.

        Returns
        -------
        str
        """
        right = self.right.shape if self.right is not None else self.left.shape
        return f"{self.left.shape} left / {right} right at {self.speed * 3.6:.0f} km/h"

    def profile_end(self) -> float:
        """Track position after which both profiles are flat, m (inf: never)."""
        assert self.right is not None  # set by the validator
        return max(self.left.end(), self.right.end())

    def times(self, x_min: float, speed: float | None = None) -> np.ndarray:
        """The output times: every ``dt`` over ``duration``, or, without one, until the
        rearmost support (at X = `x_min`) is :data:`~asymdyn.defaults.RUN_OUT_M` past the
        profiles' end.

        Parameters
        ----------
        x_min : float
            X of the rearmost ground support, m.
        speed : float, optional
            Speed that sets the run-out time (default the scenario's; a sweep over
            speeds passes its slowest).

        Returns
        -------
        ndarray (N,)
            s.
        """
        N = self.sample_count(x_min, speed)
        check_memory(
            "duration" if self.duration is not None else "speed",
            N * 8 * 64,
            f"{N - 1:,.0f} output steps (duration {(N - 1) * self.dt:g} s at dt = {self.dt:g} s)",
        )
        return np.arange(N) * self.dt

    def sample_count(self, x_min: float, speed: float | None = None) -> int:
        """How many output times :meth:`times` has (without forming them).

        Parameters
        ----------
        x_min : float
            X of the rearmost ground support, m.
        speed : float, optional
            Speed that sets the run-out time.

        Returns
        -------
        int
        """
        duration = self.duration
        if duration is None:
            end = self.profile_end()
            if not np.isfinite(end):
                raise InputError("duration", "is required for a profile with no end (harmonic or random)")
            duration = (end + RUN_OUT_M - x_min) / (speed or self.speed)
        steps = duration / self.dt
        if not steps >= 1:
            raise InputError("duration", f"{duration:g} s is shorter than one output step dt = {self.dt:g} s")
        if not steps < 1e12:
            raise InputError("duration", f"{steps:.3g} output steps are more than any run can take")
        return int(round(steps)) + 1


def scenario_from_dict(data: dict, base: str | Path = ".") -> Scenario:
    """Build a validated scenario; relative profile file paths are taken from `base`.

    Parameters
    ----------
    data : dict
        The parsed TOML mapping.
    base : path-like
        Folder of the scenario file.

    Returns
    -------
    Scenario
    """
    data = dict(data)
    for side in ("left", "right"):
        prof = data.get(side)
        if isinstance(prof, dict):
            shape = prof.get("shape")
            if not isinstance(shape, str) or shape not in SHAPES:
                raise InputError(f"{side}.shape", f"expected one of {list(SHAPES)}, got {prof.get('shape')!r}")
            if prof.get("shape") == "file":
                data[side] = {**prof, "base": str(base)}
    if "left" not in data:
        raise InputError("left", "a profile under the left wheels is required ([left] with shape = ...)")
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        raise input_error(exc, "the scenario file format", tuple(SHAPES)) from None


def level_track() -> Scenario:
    """A level track under both sides: the scenario of a static test (the twist test).

    Returns
    -------
    Scenario

    Examples
    --------
    >>> level_track().left.shape
    'flat'
    """
    return scenario_from_dict({"speed": 1.0, "duration": 1.0, "left": {"shape": "flat"}})


def load_scenario(path: str | Path) -> Scenario:
    """Read a scenario TOML file (SPEC "Scenario file").

    Parameters
    ----------
    path : path-like

    Returns
    -------
    Scenario
    """
    return scenario_from_dict(read_toml(path), base=Path(path).parent)


def with_extent(scenario: Scenario, lo: float, hi: float) -> Scenario:
    """The scenario with its random profiles generated over track positions [lo, hi].

    Parameters
    ----------
    scenario : Scenario
    lo, hi : float
        Track positions, m.

    Returns
    -------
    Scenario
    """
    update = {}
    for side in ("left", "right"):
        prof = getattr(scenario, side)
        if prof.random:
            update[side] = prof.model_copy(update={"extent": (lo, hi)})
    return scenario.model_copy(update=update) if update else scenario
