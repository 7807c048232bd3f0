"""Natural vibration: modes, uncoupled groups, damped modes, sensitivities (SPEC A.4).

``(K - omega^2 M) phi = 0`` is solved group by group: the coordinates that M and K
leave uncoupled (paper eqs. 11-12) form independent blocks, so modes of different
groups never mix -- which keeps the symmetric vehicle's two equal chassis-pitch
frequencies as two clean single-chassis modes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse.csgraph import connected_components

from asymdyn.vehicle.assemble import System, assemble, assemble_batch
from asymdyn.vehicle.model import DOF_WORDS, Vehicle
from asymdyn.vehicle.parameters import Layout, Parameters

# Entries below this fraction of sqrt(A_ii A_jj) are taken as structural zeros.
COUPLING_TOL = 1e-12


@dataclass(frozen=True)
class Group:
    """A set of coordinates that M and K couple among themselves only."""

    name: str
    coordinates: tuple[str, ...]


@dataclass(frozen=True)
class DampedModes:
    """Complex modes of ``M q'' + C q' + K q = 0`` (state space), ascending in omega_n.

    ``eigenvalues`` are the ones with Im >= 0; an overdamped mode (two real
    eigenvalues) is paired from consecutive real eigenvalues and has zeta >= 1.
    """

    eigenvalues: np.ndarray
    omega_n: np.ndarray
    damping_ratio: np.ndarray
    damped_frequencies_hz: np.ndarray
    shapes: np.ndarray


@dataclass(frozen=True)
class Modes:
    """Undamped natural modes of a vehicle.

    Attributes
    ----------
    coordinates : tuple of str
    omega : ndarray (n,)
        Natural angular frequencies, rad/s, ascending.
    frequencies_hz : ndarray (n,)
        The same in Hz (``omega / 2 pi``).
    shapes : ndarray (n, n)
        Mass-normalised mode shapes, one per column (``shapes.T @ M @ shapes = E``),
        largest component positive.
    names : tuple of str
        "body bounce", "front chassis roll", ...: the dominant coordinate by kinetic
        energy, and the second one when it holds more than 25 %.
    groups : tuple of Group
        The uncoupled groups; ``group_of[i]`` is the group index of mode i.
    damped : DampedModes or None
        When the vehicle has dampers.
    """

    coordinates: tuple[str, ...]
    omega: np.ndarray
    shapes: np.ndarray
    names: tuple[str, ...]
    groups: tuple[Group, ...]
    group_of: np.ndarray
    damped: DampedModes | None

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies, Hz."""
        return self.omega / (2 * np.pi)

    def to_dict(self) -> dict:
        """The ``modes --json`` document (SPEC "Files and commands").

        Returns
        -------
        dict
            ``coordinates, frequencies_hz, omega_rad_s, modes, names, groups,
            group_names`` and, when damped, ``damping_ratio, damped_frequencies_hz``.
        """
        doc = {
            "coordinates": list(self.coordinates),
            "frequencies_hz": self.frequencies_hz.tolist(),
            "omega_rad_s": self.omega.tolist(),
            "modes": self.shapes.T.tolist(),
            "names": list(self.names),
            "groups": [list(g.coordinates) for g in self.groups],
            "group_names": [g.name for g in self.groups],
        }
        if self.damped is not None:
            doc["damping_ratio"] = self.damped.damping_ratio.tolist()
            doc["damped_frequencies_hz"] = self.damped.damped_frequencies_hz.tolist()
        return doc


def eigh_generalized(K: np.ndarray, M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Batched ``K phi = omega^2 M phi`` for symmetric K and positive definite M.

    Cholesky reduction to a standard symmetric problem, vectorised over any leading
    batch axes (numpy's LAPACK loops in C).

    Parameters
    ----------
    K : ndarray (..., n, n)
        Symmetric.
    M : ndarray (..., n, n)
        Symmetric positive definite.

    Returns
    -------
    omega2 : ndarray (..., n), ascending
    phi : ndarray (..., n, n), mass-normalised columns

    Examples
    --------
    >>> import numpy as np
    >>> w2, phi = eigh_generalized(np.array([[2.0, -1.0], [-1.0, 2.0]]), np.eye(2))
    >>> w2.round(12).tolist()
    [1.0, 3.0]
    """
    L = np.linalg.cholesky(M)
    Linv = np.linalg.inv(L)
    LinvT = np.swapaxes(Linv, -1, -2)
    A = Linv @ K @ LinvT
    w2, V = np.linalg.eigh(0.5 * (A + np.swapaxes(A, -1, -2)))
    return w2, LinvT @ V


def uncoupled_groups(system: System) -> tuple[Group, ...]:
    """The groups of coordinates that M and K leave uncoupled (block structure).

    Parameters
    ----------
    system : System

    Returns
    -------
    tuple of Group

    Examples
    --------
    >>> from asymdyn import preset, assemble
    >>> [g.name for g in uncoupled_groups(assemble(preset("paper-9dof")))]
    ['roll', 'bounce-pitch', 'front chassis pitch', 'rear chassis pitch']
    """
    return _groups(system.vehicle, system.coordinates, system.M, system.K)


def _linked(A: np.ndarray) -> np.ndarray:
    d = np.sqrt(np.abs(np.diag(A)))
    return np.abs(A) > COUPLING_TOL * np.outer(d, d)


def _groups(vehicle: Vehicle, coords, M, K) -> tuple[Group, ...]:
    adjacency = _linked(M) | _linked(K)
    count, label = connected_components(adjacency, directed=False)
    order = sorted(range(count), key=lambda g: np.nonzero(label == g)[0][0])
    return tuple(_group(vehicle, tuple(coords[i] for i in np.nonzero(label == g)[0])) for g in order)


def _group(vehicle: Vehicle, coords: tuple[str, ...]) -> Group:
    dofs = {c.split(".")[1] for c in coords}
    bodies = list(dict.fromkeys(c.split(".")[0] for c in coords))
    words = {
        frozenset({"phix"}): "roll",
        frozenset({"w"}): "bounce",
        frozenset({"phiy"}): "pitch",
        frozenset({"w", "phiy"}): "bounce-pitch",
        frozenset({"w", "phix"}): "bounce-roll",
        frozenset({"phix", "phiy"}): "roll-pitch",
    }
    word = words.get(frozenset(dofs), "bounce-roll-pitch")
    if len(bodies) == 1 and len(vehicle.bodies) > 1:
        word = f"{vehicle.body(bodies[0]).readable} {word}"
    return Group(word, coords)


def _mode_name(vehicle: Vehicle, coords, shape: np.ndarray, M: np.ndarray) -> str:
    energy = shape * (M @ shape)
    order = np.argsort(-energy)

    def word(i):
        body, dof = coords[i].split(".")
        return f"{vehicle.body(body).readable} {DOF_WORDS[dof]}"

    name = word(order[0])
    if len(order) > 1 and energy[order[1]] > 0.25 * energy.sum():
        a, b = order[0], order[1]
        phase = "in phase" if shape[a] * shape[b] > 0 else "anti-phase"
        name += f" + {word(b)} ({phase})"
    return name


def modes(system: System) -> Modes:
    """Undamped (and, with dampers, damped) natural modes of an assembled vehicle.

    Parameters
    ----------
    system : System

    Returns
    -------
    Modes

    Examples
    --------
    >>> from asymdyn import preset, assemble
    >>> m = modes(assemble(preset("paper-9dof")))
    >>> m.names[0], round(float(m.frequencies_hz[0]), 2)
    ('body roll', 0.81)
    """
    n = system.n
    groups = uncoupled_groups(system)
    omega = np.zeros(n)
    shapes = np.zeros((n, n))
    group_of = np.zeros(n, dtype=int)
    start = 0
    for gi, g in enumerate(groups):
        idx = [system.coordinates.index(c) for c in g.coordinates]
        w2, phi = eigh_generalized(system.K[np.ix_(idx, idx)], system.M[np.ix_(idx, idx)])
        cols = slice(start, start + len(idx))
        omega[cols] = np.sqrt(np.clip(w2, 0.0, None))
        shapes[np.ix_(idx, range(cols.start, cols.stop))] = phi
        group_of[cols] = gi
        start += len(idx)
    order = np.argsort(omega, kind="stable")
    omega, shapes, group_of = omega[order], shapes[:, order], group_of[order]
    biggest = np.argmax(np.abs(shapes), axis=0)
    shapes = shapes * np.sign(shapes[biggest, np.arange(n)])
    names = tuple(_mode_name(system.vehicle, system.coordinates, shapes[:, i], system.M) for i in range(n))
    damped = damped_modes(system) if system.damped else None
    return Modes(system.coordinates, omega, shapes, names, groups, group_of, damped)


def damped_modes(system: System) -> DampedModes:
    """Complex modes from the first-order form ``x' = A x``, x = (q, q').

    Parameters
    ----------
    system : System

    Returns
    -------
    DampedModes
    """
    n = system.n
    Minv = np.linalg.inv(system.M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ system.K, -Minv @ system.C]])
    lam, vec = np.linalg.eig(A)
    tol = 1e-9 * np.abs(lam).max()
    cplx = np.nonzero(lam.imag > tol)[0]
    real = np.sort(lam[np.abs(lam.imag) <= tol].real)
    eig = list(lam[cplx])
    shp = [vec[:n, i] for i in cplx]
    omega_n = list(np.abs(lam[cplx]))
    zeta = list(-lam[cplx].real / np.abs(lam[cplx]))
    for a, b in zip(real[0::2], real[1::2]):  # overdamped: (p - a)(p - b) = p^2 + 2 zeta wn p + wn^2
        wn = np.sqrt(a * b)
        eig.append(complex(a))
        shp.append(vec[:n, np.argmin(np.abs(lam - a))])
        omega_n.append(wn)
        zeta.append(-(a + b) / (2 * wn))
    order = np.argsort(omega_n)
    eigenvalues = np.array(eig)[order]
    return DampedModes(
        eigenvalues=eigenvalues,
        omega_n=np.array(omega_n)[order],
        damping_ratio=np.array(zeta)[order],
        damped_frequencies_hz=np.abs(eigenvalues.imag) / (2 * np.pi),
        shapes=np.array(shp).T[:, order],
    )


def natural_frequencies_batch(vehicle: Vehicle, values: np.ndarray) -> np.ndarray:
    """Natural angular frequencies (rad/s) of a batch of parameter variants, (B, n).

    Vectorised over the batch: assembly, Cholesky reduction and ``eigh`` each run
    once for all variants.

    Parameters
    ----------
    vehicle : Vehicle
    values : ndarray (B, P)
        Parameter values of each variant.

    Returns
    -------
    ndarray (B, n)
        rad/s, ascending.

    Examples
    --------
    >>> from asymdyn import preset
    >>> v = preset("paper-9dof")
    >>> p = Parameters.of(v)
    >>> natural_frequencies_batch(v, p.values[None]).shape
    (1, 9)
    """
    mats = assemble_batch(vehicle, values)
    w2, _ = eigh_generalized(mats.K, mats.M)
    return np.sqrt(np.clip(w2, 0.0, None))


def matrix_derivatives(vehicle: Vehicle, params: Parameters | None = None) -> tuple[np.ndarray, np.ndarray]:
    """dM/dp and dK/dp for every parameter, (P, n, n), exact by complex step.

    M and K are polynomials in the parameters, so ``Im M(p + i h) / h`` is their
    derivative to rounding, with no subtractive cancellation.

    Parameters
    ----------
    vehicle : Vehicle
    params : Parameters, optional

    Returns
    -------
    dM, dK : ndarray (P, n, n)
    """
    params = params or Parameters.of(vehicle)
    P = len(params.paths)
    h = 1e-30 * np.maximum(np.abs(params.values), 1.0)
    batch = np.repeat(params.values[None, :].astype(complex), P, axis=0)
    batch[np.arange(P), np.arange(P)] += 1j * h
    mats = assemble_batch(vehicle, batch, Layout.of(vehicle, params))
    return mats.M.imag / h[:, None, None], mats.K.imag / h[:, None, None]


@dataclass(frozen=True)
class Sensitivities:
    """d omega_i / d p for every mode i and parameter path p.

    ``d_omega[i, j]`` is in rad/s per SI unit of ``paths[j]``.
    For a repeated frequency the values are the one-sided derivatives of the sorted
    pair for an increase of p (the eigenvalues of the perturbation on the subspace).
    """

    paths: tuple[str, ...]
    values: np.ndarray
    d_omega: np.ndarray

    def of(self, path: str) -> np.ndarray:
        """d omega_i / d p of every mode for one parameter path, rad/s per SI unit.

        Parameters
        ----------
        path : str

        Returns
        -------
        ndarray (n,)
        """
        return self.d_omega[:, self.paths.index(path)]


def frequency_sensitivities(vehicle: Vehicle, result: Modes | None = None) -> Sensitivities:
    """Sensitivities of every natural frequency to every parameter, from the modes.

    ``d(omega^2) = phi^T (dK - omega^2 dM) phi`` for mass-normalised phi.

    Parameters
    ----------
    vehicle : Vehicle
    result : Modes, optional
        The modes, if already computed.

    Returns
    -------
    Sensitivities

    Examples
    --------
    >>> from asymdyn import preset
    >>> s = frequency_sensitivities(preset("paper-9dof-asymmetric"))
    >>> bool(s.of("bodies.body.mass")[0] < 0)     # a heavier body bounces slower
    True
    """
    params = Parameters.of(vehicle)
    result = result or modes(assemble(vehicle))
    dM, dK = matrix_derivatives(vehicle, params)
    phi, w2 = result.shapes, result.omega**2
    # G[p, i, j] = phi_i^T (dK_p - w_i^2 dM_p) phi_j; the diagonal is d(w_i^2)/dp
    GK = np.einsum("ai,pab,bj->pij", phi, dK, phi)
    GM = np.einsum("ai,pab,bj->pij", phi, dM, phi)
    d_w2 = np.einsum("pii->ip", GK) - w2[:, None] * np.einsum("pii->ip", GM)
    for cluster in _clusters(result.omega):
        c = np.array(cluster)
        sub = GK[:, c[:, None], c[None, :]] - w2[c[0]] * GM[:, c[:, None], c[None, :]]
        d_w2[c, :] = np.linalg.eigvalsh(sub).T
    d_omega = d_w2 / (2 * result.omega[:, None])
    return Sensitivities(params.paths, params.values, d_omega)


def _clusters(omega: np.ndarray, rtol: float = 1e-8) -> list[list[int]]:
    out, current = [], [0]
    for i in range(1, len(omega)):
        if omega[i] - omega[current[-1]] <= rtol * omega[i]:
            current.append(i)
        else:
            if len(current) > 1:
                out.append(current)
            current = [i]
    if len(current) > 1:
        out.append(current)
    return out


def group_coupling(vehicle: Vehicle, system: System | None = None) -> dict[str, list[tuple[str, str]]]:
    """Which parameter, when changed, couples which uncoupled groups.

    A parameter whose derivative dM/dp or dK/dp has an entry between two groups
    breaks that block structure as soon as it moves from its value -- that is the
    asymmetry that couples them (e.g. ``bodies.body.cog.y`` couples roll with
    bounce-pitch).

    Parameters
    ----------
    vehicle : Vehicle
    system : System, optional

    Returns
    -------
    dict
        parameter path -> list of (group name, group name), for the parameters that
        couple anything.

    Examples
    --------
    >>> from asymdyn import preset
    >>> c = group_coupling(preset("paper-9dof"))
    >>> c["bodies.body.cog.y"]
    [('roll', 'bounce-pitch')]
    >>> c["bodies.body.Dxy"]
    [('roll', 'bounce-pitch')]
    """
    system = system or assemble(vehicle)
    groups = uncoupled_groups(system)
    gid = np.empty(system.n, dtype=int)
    for gi, g in enumerate(groups):
        for c in g.coordinates:
            gid[system.coordinates.index(c)] = gi
    params = Parameters.of(vehicle)
    dM, dK = matrix_derivatives(vehicle, params)
    scale = np.maximum(np.abs(params.values), 1.0)[:, None, None]  # effect of a unit-order change
    dM, dK = dM * scale, dK * scale
    dm = np.sqrt(np.abs(np.diag(system.M)))
    dk = np.sqrt(np.abs(np.diag(system.K)))
    strong = (np.abs(dM) > 1e-9 * np.outer(dm, dm)) | (np.abs(dK) > 1e-9 * np.outer(dk, dk))
    report = {}
    for p, path in enumerate(params.paths):
        i, j = np.nonzero(strong[p])
        pairs = sorted({(min(gid[a], gid[b]), max(gid[a], gid[b])) for a, b in zip(i, j) if gid[a] != gid[b]})
        if pairs:
            report[path] = [(groups[a].name, groups[b].name) for a, b in pairs]
    return report
