"""The vehicle description: bodies, springs, dampers, wheels (immutable, validated).

Conventions (SPEC A.1): vehicle frame with x forward, y to the left, z up, origin at
the geometric centre of the car body. Each body is a rigid plate with up to three
coordinates at its centre of gravity: heave ``w`` (up), roll ``phix``, pitch ``phiy``.
The vertical displacement of a point (X, Y) of body b is
``u = w - (Y - yb) * phix + (X - xb) * phiy`` -- the paper's signs: a positive
``phix`` lowers the left side, a positive ``phiy`` raises the front.

Everything is checked here, once, with messages naming the field; code further in
trusts a :class:`Vehicle`.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from asymdyn.units import Damping, Inertia, Length, Mass, MassOrZero, Product, Stiffness
from asymdyn.validation import FieldError, Frozen

GROUND = "ground"
Dof = Literal["w", "phix", "phiy"]
DOFS: tuple[Dof, ...] = ("w", "phix", "phiy")
DOF_WORDS = {"w": "bounce", "phix": "roll", "phiy": "pitch"}


Point = tuple[Length, Length]


class Body(Frozen):
    """A rigid plate: mass, inertia about its CoG, CoG position, coordinates.

    ``Jx``/``Jy`` are needed only when ``phix``/``phiy`` are coordinates. ``Dxy`` is
    the product of inertia (kinetic energy term ``-Dxy * phix' * phiy'``).
    """

    name: str
    mass: Mass
    Jx: Inertia | None = None
    Jy: Inertia | None = None
    Dxy: Product = 0.0
    cog: Point = (0.0, 0.0)
    dofs: tuple[Dof, ...] = DOFS
    label: str | None = Field(None, description="readable name used in mode names, e.g. 'front chassis'")
    symbol: str | None = Field(None, description="index in the paper's notation: '' for m, '1' for m1")

    @model_validator(mode="after")
    def _check(self):
        if len(set(self.dofs)) != len(self.dofs) or not self.dofs:
            raise ValueError(f"dofs: expected a non-empty subset of {list(DOFS)}, got {list(self.dofs)}")
        for dof, inertia in (("phix", "Jx"), ("phiy", "Jy")):
            if dof in self.dofs and getattr(self, inertia) is None:
                raise ValueError(f"{inertia} is required (> 0 kg*m^2) when {dof} is a coordinate")
        if self.Jx is not None and self.Jy is not None and abs(self.Dxy) >= math.sqrt(self.Jx * self.Jy):
            if "phix" in self.dofs and "phiy" in self.dofs:
                raise ValueError(
                    f"inertia not positive definite: |Dxy| = {abs(self.Dxy):g} must be < sqrt(Jx*Jy) = "
                    f"{math.sqrt(self.Jx * self.Jy):g} kg*m^2"
                )
        return self

    @property
    def readable(self) -> str:
        """The label when given, else the name."""
        return self.label or self.name

    def coordinates(self) -> tuple[str, ...]:
        """Coordinate names ``<body>.w`` ... in the canonical order w, phix, phiy."""
        return tuple(f"{self.name}.{d}" for d in DOFS if d in self.dofs)


class Link(Frozen):
    """What springs and dampers share: the two bodies they join, the point, the wheel."""

    name: str
    upper: str
    lower: str
    at: Point
    wheel: str | None = None

    @model_validator(mode="after")
    def _check_link(self):
        if self.upper == GROUND:
            raise ValueError("upper: must be a body (the ground is always the lower end)")
        if self.upper == self.lower:
            raise ValueError(f"lower: must differ from upper, both are {self.upper!r}")
        if self.wheel is not None and self.lower != GROUND:
            raise ValueError("wheel: only a link to the ground stands on a wheel")
        return self


class Spring(Link):
    """A linear coil spring between a point of `upper` and the same point of `lower`."""

    k: Stiffness


class Damper(Link):
    """A viscous damper; a ground damper joins the wheel named by `wheel`, else the
    wheel of the ground spring at its point."""

    c: Damping


class Wheel(Frozen):
    """Unsprung mass added to a wheel's static load."""

    name: str
    mass: MassOrZero = 0.0


class Vehicle(Frozen):
    """A vehicle: bodies on springs and dampers, some of them on the ground.

    Build it with :func:`asymdyn.vehicle_from_dict`, :func:`asymdyn.load_vehicle`
    or :func:`asymdyn.preset`.

    Examples
    --------
    >>> from asymdyn import preset
    >>> v = preset("paper-9dof")
    >>> v.coordinates[:3]
    ('body.phix', 'body.phiy', 'body.w')
    >>> len(v.springs)
    12
    """

    name: str = "vehicle"
    bodies: tuple[Body, ...]
    springs: tuple[Spring, ...]
    dampers: tuple[Damper, ...] = ()
    wheels: tuple[Wheel, ...] = ()
    order: tuple[str, ...] | None = Field(None, description="coordinate order; default per body w, phix, phiy")
    notation: Literal["paths", "paper"] = "paths"

    @model_validator(mode="after")
    def _check(self):
        names = [b.name for b in self.bodies]
        if not names:
            raise ValueError("bodies: at least one body is needed")
        if GROUND in names:
            raise ValueError(f"bodies: {GROUND!r} is reserved for the track or road")
        by_name = {b.name: b for b in self.bodies}
        for group, links in (("springs", self.springs), ("dampers", self.dampers)):
            seen = set()
            for i, link in enumerate(links):
                where = f"{group}[{i}] ({link.name})"
                if link.name in seen:
                    raise FieldError(f"{where}.name", f"duplicate name {link.name!r}")
                seen.add(link.name)
                for end in ("upper", "lower"):
                    target = getattr(link, end)
                    if target != GROUND and target not in by_name:
                        raise FieldError(
                            f"{where}.{end}", f"no body named {target!r}; bodies are {names} or {GROUND!r}"
                        )
        labels = {s.wheel for s in self.springs if s.wheel} | {
            s.name for s in self.springs if s.lower == GROUND and not s.wheel
        }
        for i, w in enumerate(self.wheels):
            if w.name not in labels:
                raise FieldError(
                    f"wheels[{i}].name", f"no ground spring stands on wheel {w.name!r}; wheels are {sorted(labels)}"
                )
        ground_points = {tuple(s.at) for s in self.springs if s.lower == GROUND}
        for i, d in enumerate(self.dampers):
            if d.lower == GROUND and d.wheel is None and tuple(d.at) not in ground_points:
                raise FieldError(
                    f"dampers[{i}] ({d.name}).at",
                    f"a ground damper needs a `wheel` label or a ground spring at the same point, none at {list(d.at)}",
                )
            if d.wheel is not None and d.wheel not in labels:
                raise FieldError(f"dampers[{i}] ({d.name}).wheel", f"no ground spring stands on wheel {d.wheel!r}")
        used = {s.upper for s in self.springs} | {s.lower for s in self.springs}
        for b in self.bodies:
            if b.name not in used:
                raise FieldError(
                    f"bodies.{b.name}",
                    f"no spring holds this body: free rigid-body motion in {', '.join(b.coordinates())}",
                )
        if self.order is not None:
            natural = [c for b in self.bodies for c in b.coordinates()]
            if sorted(self.order) != sorted(natural):
                raise FieldError("order", f"must list each coordinate once: {natural}, got {list(self.order)}")
        return self

    # -- derived views (cheap, no state) ---------------------------------------------
    @property
    def coordinates(self) -> tuple[str, ...]:
        """Coordinate names in the order of every matrix and result."""
        return self.order or tuple(c for b in self.bodies for c in b.coordinates())

    def body(self, name: str) -> Body:
        """The body named `name` (KeyError when none).

        Parameters
        ----------
        name : str

        Returns
        -------
        Body
        """
        for b in self.bodies:
            if b.name == name:
                return b
        raise KeyError(name)

    def undamped(self) -> Vehicle:
        """The same vehicle without dampers (the paper's undamped model)."""
        return self.model_copy(update={"dampers": ()})

    def wheel_of(self, link: Link) -> str | None:
        """Name of the wheel a ground link stands on, ``None`` for a link between bodies."""
        if link.lower != GROUND:
            return None
        if link.wheel:
            return link.wheel
        if isinstance(link, Spring):
            return link.name
        for s in self.springs:
            if s.lower == GROUND and tuple(s.at) == tuple(link.at):
                return self.wheel_of(s)
        raise AssertionError("validated: a ground damper stands on a wheel")
