"""The matrix ("screw") equations of the carrier (SPEC B.2): eqs. 2-11 of *Equations of
Motion of a Carrier Supporting Dynamically Unbalanced and Asymmetric Flywheels in an
Inertial Medium* (Prikl. Mat. Mekh. 51(5), 1987), "the carrier paper".

    K1 = Theta1 + sum_p Lp Theta_p Lp^T + sum_s Ls Theta_s Ls^T + Lambda
    Z1 = K1 V + sum_s Ls Theta_s f_s phi_s',           f_s = (0, e1)
    K1 V' + M1 V + sum_s (I_s phi_s'' + J_s phi_s') = F1
    M1 = Phi K1 + K1*,  K1* = sum_s Ls ([<e1>] Theta_s - Theta_s [<e1>]) Ls^T phi_s'
    I_s = Ls Theta_s f_s,  J_s = (Phi Ls + Ls [<e1>] phi_s') Theta_s f_s

V = (v, omega) of O1 with components in E1, linear first; ``'`` of a vector is the
derivative of its E1 components. In generalized coordinates q1 = (O1 in E0, angles):
``I1 q1'' + J1 q1' + I q'' + J q' = F1`` with ``I1 = K1 A``, ``J1 = K1 D + M1 A``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from asymdyn.carrier.added_mass import added_mass_matrix
from asymdyn.carrier.model import Carrier
from asymdyn.carrier.programme import Programme
from asymdyn.records import as_record
from asymdyn.rigid.inertia import mises_inertia
from asymdyn.rigid.rotation import elementary, kinematic_matrices, orientation
from asymdyn.rigid.spatial import block_skew, cross, force_cross, matvec, screw_transform
from asymdyn.validation import check_spread

F_SPIN = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0])  # f_s = (0, e1)
E1_BLOCK = block_skew([1.0, 0.0, 0.0])  # [<e1>]


@dataclass(frozen=True, eq=False)
class CarrierSystem:
    """What does not change during a motion: inertias in E1, flywheel placements, forces."""

    carrier: Carrier
    Theta_fixed: np.ndarray  # carrier + instruments about O1 in E1
    Lambda: np.ndarray  # added masses about O1 in E1
    fw_origin: np.ndarray  # (m, 3)
    fw_axis: np.ndarray  # (m, 3, 3): C3(psi_s) C2(theta_s)
    fw_theta: np.ndarray  # (m, 6, 6) about O_s in Es
    fw_mass: np.ndarray
    fw_cog: np.ndarray  # (m, 3) in Es
    fixed_masses: np.ndarray  # (k,)
    fixed_cogs: np.ndarray  # (k, 3) in E1
    buoyancy: float  # rho V
    buoyancy_center: np.ndarray
    mounts_at: np.ndarray  # (j, 3)
    mounts_k: np.ndarray
    mounts_c: np.ndarray
    gravity: np.ndarray

    @property
    def m(self) -> int:
        """The number of flywheels."""
        return len(self.fw_mass)


def assemble(carrier: Carrier) -> CarrierSystem:
    """The carrier assembled: the constant parts of its equations.

    The carrier's and instruments' Mises inertias about O1, the added masses, the
    flywheels' inertias in their own frames, the mounts and gravity.

    Parameters
    ----------
    carrier : Carrier
        The description (:func:`asymdyn.carrier.load_carrier`).

    Returns
    -------
    CarrierSystem

    Examples
    --------
    >>> from asymdyn.carrier import carrier_from_dict
    >>> c = carrier_from_dict({"carrier": {"mass": 100, "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}})
    >>> float(assemble(c).Theta_fixed[0, 0])
    100.0
    """
    c = carrier.carrier
    # masses (and principal inertias) the solve can resolve together, named when not
    masses = [("carrier.mass", c.mass)] + [
        (f"instruments[{i}].mass", x.mass) for i, x in enumerate(carrier.instruments)
    ]
    masses += [(f"flywheels[{i}].mass", f.mass) for i, f in enumerate(carrier.flywheels)]
    check_spread(masses)
    check_spread([(f"mounts[{i}].k", max(mt.k)) for i, mt in enumerate(carrier.mounts)])
    Theta = mises_inertia(c.mass, c.cog, c.inertia)
    masses, cogs = [c.mass], [np.array(c.cog)]
    for ins in carrier.instruments:
        C = orientation(carrier.angles, ins.orientation)
        L = screw_transform(ins.at, C)
        Theta = Theta + L @ mises_inertia(ins.mass, ins.cog, ins.inertia) @ L.T
        masses.append(ins.mass)
        cogs.append(np.array(ins.at) + C @ np.array(ins.cog))
    fl = carrier.flywheels
    Lam = added_mass_matrix(carrier.fluid) if carrier.fluid is not None else np.zeros((6, 6))
    rhoV = carrier.fluid.density * carrier.fluid.volume if carrier.fluid is not None else 0.0
    return CarrierSystem(
        carrier=carrier,
        Theta_fixed=Theta,
        Lambda=Lam,
        fw_origin=np.array([f.at for f in fl], dtype=float).reshape(-1, 3),
        fw_axis=np.array([elementary(3, f.axis[0]) @ elementary(2, f.axis[1]) for f in fl]).reshape(-1, 3, 3),
        fw_theta=np.array([mises_inertia(f.mass, f.cog, f.inertia) for f in fl]).reshape(-1, 6, 6),
        fw_mass=np.array([f.mass for f in fl], dtype=float),
        fw_cog=np.array([f.cog for f in fl], dtype=float).reshape(-1, 3),
        fixed_masses=np.array(masses),
        fixed_cogs=np.array(cogs),
        buoyancy=rhoV,
        buoyancy_center=np.array(carrier.fluid.center if carrier.fluid is not None else (0.0, 0.0, 0.0)),
        mounts_at=np.array([mt.at for mt in carrier.mounts], dtype=float).reshape(-1, 3),
        mounts_k=np.array([mt.k for mt in carrier.mounts], dtype=float).reshape(-1, 3),
        mounts_c=np.array([mt.c for mt in carrier.mounts], dtype=float).reshape(-1, 3),
        gravity=np.array(carrier.gravity, dtype=float),
    )


def flywheel_frames(system: CarrierSystem, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """C_s = C3(psi_s) C2(theta_s) C1(phi_s) in E1 and L_s = T [C_s]: (..., m, 3, 3), (..., m, 6, 6).

    Parameters
    ----------
    system : CarrierSystem
    phi : array_like (..., m)
        Spin angles, rad.

    Returns
    -------
    Cs : ndarray (..., m, 3, 3)
        Orientation of each flywheel frame in E1.
    Ls : ndarray (..., m, 6, 6)
        Its screw transform to E1.
    """
    Cs = system.fw_axis @ elementary(1, phi)  # float, or complex for complex-step derivatives
    return Cs, screw_transform(system.fw_origin, Cs)


@dataclass(frozen=True)
class Equations:
    """The carrier paper's matrices at one state, or at a stack of states (leading axes)."""

    K1: np.ndarray
    M1: np.ndarray
    I: np.ndarray  # (..., 6, m)
    J: np.ndarray  # (..., 6, m)
    F1: np.ndarray
    V: np.ndarray
    K1_star: np.ndarray
    Z1: np.ndarray

    def acceleration(self, phidd: np.ndarray, phid: np.ndarray) -> np.ndarray:
        """dV/dt from eq. 8 for given flywheel accelerations and rates."""
        rhs = self.F1 - matvec(self.M1, self.V) - matvec(self.I, phidd) - matvec(self.J, phid)
        return np.linalg.solve(self.K1, rhs[..., None])[..., 0]


@dataclass(frozen=True)
class StateEquations:
    """The equations at one state with the flywheels' rates and accelerations there.

    Attributes
    ----------
    equations : Equations
    phi_rate, phi_acc : ndarray (m,)
        phi_s' and phi_s'' (programmed, or the free flywheels' initial rates).
    """

    equations: Equations
    phi_rate: np.ndarray
    phi_acc: np.ndarray

    @property
    def acceleration(self) -> np.ndarray:
        """dV/dt (components in E1, linear first) from eq. 8."""
        return self.equations.acceleration(self.phi_acc, self.phi_rate)

    def to_dict(self) -> dict:
        """The ``carrier equations --json`` document (SPEC "Files and commands").

        Returns
        -------
        dict
            ``K1, M1, I, J, F1, V, acceleration``.
        """
        doc = as_record(self.equations, drop=("K1_star", "Z1"))
        doc["acceleration"] = self.acceleration.tolist()
        return doc


@dataclass(frozen=True)
class GeneralizedForm:
    """Eq. 11 in q1 = (O1 in E0, three angles): ``I1 q1'' + J1 q1' + I phi'' + J phi' = F1``.

    Attributes
    ----------
    I1, J1 : ndarray (..., 6, 6)
        ``K1 A`` and ``K1 D + M1 A``.
    A, D : ndarray (..., 6, 6)
        Kinematic matrices: ``V = A q1'``, ``V' = A q1'' + D q1'``.
    equations : Equations
        The screw equations at the same state(s).
    """

    I1: np.ndarray
    J1: np.ndarray
    A: np.ndarray
    D: np.ndarray
    equations: Equations


def external_screw(system: CarrierSystem, position, C1, V, phi, Cs=None) -> np.ndarray:
    """F1: weights, buoyancy and mount forces as one screw about O1 in E1 (stacks over states).

    Parameters
    ----------
    system : CarrierSystem
    position : array_like (..., 3)
        O1 in E0, m.
    C1 : array_like (..., 3, 3)
        Orientation of E1 in E0.
    V : array_like (..., 6)
        Twist of O1 in E1 (mount damping).
    phi : array_like (..., m)
        Spin angles (the flywheels' centres of mass move with them).
    Cs : ndarray, optional
        Flywheel frames already computed (:func:`flywheel_frames`).

    Returns
    -------
    ndarray (..., 6)
        F1 = (force, moment about O1), components in E1.
    """
    C1 = np.asarray(C1, dtype=float)
    V = np.asarray(V, dtype=float)
    g1 = np.swapaxes(C1, -1, -2) @ system.gravity  # (..., 3)
    if Cs is None:
        Cs, _ = flywheel_frames(system, phi)
    fw_cogs = system.fw_origin + (Cs @ system.fw_cog[..., None])[..., 0]  # (..., m, 3)
    fixed = np.broadcast_to(system.fixed_cogs, fw_cogs.shape[:-2] + system.fixed_cogs.shape)
    cogs = np.concatenate([fixed, fw_cogs], axis=-2)
    masses = np.concatenate([system.fixed_masses, system.fw_mass])
    weight = g1[..., None, :] * masses[:, None]
    f = masses.sum() * g1
    n = cross(cogs, weight).sum(axis=-2)
    if system.buoyancy:
        fb = -system.buoyancy * g1
        f, n = f + fb, n + cross(system.buoyancy_center, fb)
    if len(system.mounts_at):
        f1 = mount_forces(system, position, C1, V) @ C1  # components in E1
        f, n = f + f1.sum(axis=-2), n + cross(system.mounts_at, f1).sum(axis=-2)
    return np.concatenate([f, n], axis=-1)


def mount_forces(system: CarrierSystem, position, C1, V) -> np.ndarray:
    """The force of every mount on the carrier, components in E0.

    A mount is unstressed at the reference pose; its spring acts on the displacement
    of its carrier point, its damper on that point's velocity, both along E0's axes.

    Parameters
    ----------
    system : CarrierSystem
    position : array_like (..., 3)
        O1 in E0, m.
    C1 : array_like (..., 3, 3)
        Orientation of E1 in E0.
    V : array_like (..., 6)
        Twist of O1 in E1.

    Returns
    -------
    ndarray (..., n_mounts, 3)
        N.
    """
    a = system.mounts_at
    C1T = np.swapaxes(np.asarray(C1, dtype=float), -1, -2)
    V = np.asarray(V, dtype=float)
    moved = np.asarray(position, dtype=float)[..., None, :] + a @ C1T - a
    vel = (V[..., None, :3] + cross(V[..., None, 3:], a)) @ C1T
    return -system.mounts_k * moved - system.mounts_c * vel


def screw_equations(system: CarrierSystem, position, C1, V, phi, phid) -> Equations:
    """K1, M1, I, J, F1 (the paper's eqs. 2-9) at one state, or at a stack of states at once.

    Parameters
    ----------
    system : CarrierSystem
    position : array_like (..., 3)
        O1 in E0, m.
    C1 : array_like (..., 3, 3)
        Orientation of E1 in E0.
    V : array_like (..., 6)
        Twist (v, omega) of O1 in E1.
    phi, phid : array_like (..., m)
        Spin angles and rates.

    Returns
    -------
    Equations
    """
    V = np.asarray(V, dtype=float)
    phid = np.asarray(phid, dtype=float)
    Cs, Ls = flywheel_frames(system, phi)
    LsT = np.swapaxes(Ls, -1, -2)
    Th = system.fw_theta
    K1 = system.Theta_fixed + system.Lambda + (Ls @ Th @ LsT).sum(axis=-3)
    comm = E1_BLOCK @ Th - Th @ E1_BLOCK
    K1s = (Ls @ comm @ LsT * phid[..., None, None]).sum(axis=-3)
    Phi = force_cross(V)
    M1 = Phi @ K1 + K1s
    ThF = Th @ F_SPIN  # (m, 6)
    LThF = (Ls @ ThF[..., None])[..., 0]  # (..., m, 6): I_s as rows
    I = np.swapaxes(LThF, -1, -2)
    dI = (Ls @ (E1_BLOCK @ ThF[..., None]))[..., 0] * phid[..., None]  # L_s [<e1>] Theta_s f_s phi_s'
    J = Phi @ I + np.swapaxes(dI, -1, -2)
    F1 = external_screw(system, position, C1, V, phi, Cs)
    Z1 = matvec(K1, V) + matvec(I, phid)
    return Equations(K1, M1, I, J, F1, V, K1s, Z1)


def generalized_form(system: CarrierSystem, q1, q1d, phi, phid) -> GeneralizedForm:
    """Eq. 11 in q1 = (O1 in E0, three angles) at one state, or a stack of states.

    Parameters
    ----------
    system : CarrierSystem
    q1, q1d : array_like (..., 6)
        Position and angles, and their rates.
    phi, phid : array_like (..., m)
        Flywheel angles and rates.

    Returns
    -------
    GeneralizedForm
    """
    name = system.carrier.angles
    q1, q1d = np.asarray(q1, dtype=float), np.asarray(q1d, dtype=float)
    A, D = kinematic_matrices(name, q1, q1d)
    C1 = orientation(name, q1[..., 3:])
    eq = screw_equations(system, q1[..., :3], C1, matvec(A, q1d), phi, phid)
    return GeneralizedForm(eq.K1 @ A, eq.K1 @ D + eq.M1 @ A, A, D, eq)


def momentum_in_inertial(system: CarrierSystem, position, C1, Z1) -> np.ndarray:
    """The total momentum screw about the inertial origin in E0: Z0 = L1 Z1.

    Parameters
    ----------
    system : CarrierSystem
    position : array_like (..., 3)
        O1 in E0, m.
    C1 : array_like (..., 3, 3)
        Orientation of E1 in E0.
    Z1 : array_like (..., 6)
        Momentum screw about O1 in E1.

    Returns
    -------
    ndarray (..., 6)
        Z0, about the origin of E0, components in E0.
    """
    return matvec(screw_transform(position, C1), Z1)


def static_equilibrium(system: CarrierSystem, phi=None) -> np.ndarray:
    """The pose q1 = (O1 in E0, angles) where the external screw vanishes at rest
    (weights and buoyancy held by the mounts), flywheels at angles `phi` (default the file's).

    Parameters
    ----------
    system : CarrierSystem
    phi : array_like (m,), optional
        Flywheel angles.

    Returns
    -------
    ndarray (6,)
        q1 at equilibrium.
    """
    from scipy.optimize import least_squares

    from asymdyn.errors import InputError

    phi = system.carrier.spin_angle0 if phi is None else np.asarray(phi, dtype=float)
    name = system.carrier.angles
    Cs, _ = flywheel_frames(system, phi)

    def residual(q):
        return external_screw(system, q[:3], orientation(name, q[3:]), np.zeros(6), phi, Cs)

    q0 = np.concatenate([system.carrier.initial.position, system.carrier.initial.angles])
    sol = least_squares(residual, q0, xtol=1e-15, ftol=1e-15, gtol=1e-15)
    if np.abs(sol.fun).max() > 1e-6 * max(1.0, np.abs(residual(q0)).max()):
        raise InputError("mounts", "no static equilibrium: the mounts do not hold the carrier in every direction")
    return sol.x


def initial_equations(carrier: Carrier) -> StateEquations:
    """The carrier paper's matrices at the file's initial state, with each flywheel's programmed
    phi' and phi'' at t = 0 (a free flywheel: its initial rate, no acceleration).

    Parameters
    ----------
    carrier : Carrier

    Returns
    -------
    StateEquations
        ``.to_dict()`` is the ``carrier equations --json`` document.

    Examples
    --------
    >>> from asymdyn.carrier import carrier_from_dict
    >>> c = carrier_from_dict({"carrier": {"mass": 100, "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}})
    >>> initial_equations(c).acceleration.round(5).tolist()   # free fall in standard gravity
    [0.0, 0.0, -9.80665, 0.0, 0.0, 0.0]
    """
    system = assemble(carrier)
    _, phid, phidd = Programme(carrier)(0.0)
    rates = np.array([fw.spin.rate if fw.spin.kind == "free" else phid[i] for i, fw in enumerate(carrier.flywheels)])
    init = carrier.initial
    eq = screw_equations(
        system, init.position, orientation(carrier.angles, init.angles), init.velocity, carrier.spin_angle0, rates
    )
    return StateEquations(eq, rates, phidd)
