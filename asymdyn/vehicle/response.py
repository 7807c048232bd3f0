"""Time response to kinematic excitation, exact for piecewise-linear input (SPEC A.5).

``M q'' + C q' + K q = B_k h + B_c h'`` is written in first order without h' by the
state ``x = (q, p)``, ``p = M q' - B_c h``:

    q' = M^-1 p + M^-1 B_c h
    p' = -K q - C M^-1 p + (B_k - C M^-1 B_c) h

so an input h that is linear between samples (first-order hold) is integrated
exactly. The state matrix is diagonalised (complex modes: undamped, proportionally
or non-proportionally damped alike) block by block over the groups M, C and K leave
uncoupled, and each complex mode follows the exact one-step recursion

    z[k+1] = e^(lambda dt) z[k] + dt (phi1 - phi2)(lambda dt) r[k] + dt phi2(lambda dt) r[k+1]

run over all time steps at once as a first-order IIR filter (``scipy.signal.lfilter``,
compiled): no Python loop over time steps.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.signal
from scipy.sparse.csgraph import connected_components

from asymdyn.errors import InputError
from asymdyn.vehicle.assemble import System


def _phi(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """phi1 = (e^x - 1)/x and phi2 = (e^x - 1 - x)/x^2, accurate for small |x| too."""
    x = np.asarray(x, dtype=complex)
    small = np.abs(x) < 0.1
    xs = np.where(small, 0.1, x)
    phi1 = np.expm1(xs) / xs
    phi2 = (np.expm1(xs) - xs) / xs**2
    # Taylor series: phi1 = sum x^k/(k+1)!, phi2 = sum x^k/(k+2)!  (|x| < 0.1: 12 terms ~ 1e-28)
    s1 = np.zeros_like(x)
    s2 = np.zeros_like(x)
    term1 = np.ones_like(x)
    term2 = np.full_like(x, 0.5)
    for k in range(12):
        s1 += term1
        s2 += term2
        term1 = term1 * x / (k + 2)
        term2 = term2 * x / (k + 3)
    return np.where(small, s1, phi1), np.where(small, s2, phi2)


def _blocks(system: System) -> list[np.ndarray]:
    """Index sets of the coordinates that M, C and K leave uncoupled."""
    A = (system.M != 0) | (system.C != 0) | (system.K != 0)
    count, label = connected_components(A, directed=False)
    return [np.nonzero(label == g)[0] for g in range(count)]


@dataclass(frozen=True)
class StateResponse:
    """Coordinates, velocities and accelerations at the sample times, (N, n) each."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray


def foh_response(system: System, t: np.ndarray, h: np.ndarray, hd: np.ndarray,
                 q0: np.ndarray | None = None, qd0: np.ndarray | None = None) -> StateResponse:
    """Exact response to support displacements h linear between the samples.

    Parameters
    ----------
    system : System
    t : ndarray (N,)
        Uniformly spaced sample times.
    h, hd : ndarray (N, n_supports)
        Support displacements and velocities at t (hd enters the accelerations only;
        the state recursion needs just h, through the change of variable above).
    q0, qd0 : ndarray (n,), optional
        Initial displacements and velocities (default 0, the static equilibrium).

    Examples
    --------
    >>> import numpy as np
    >>> from asymdyn import vehicle_from_dict, assemble
    >>> v = vehicle_from_dict({"bodies": {"box": {"mass": 1, "dofs": ["w"]}},
    ...     "springs": [{"upper": "box", "lower": "ground", "at": [0, 0], "k": 1}]})
    >>> t = np.linspace(0, np.pi, 101)
    >>> r = foh_response(assemble(v), t, np.ones((101, 1)), np.zeros((101, 1)))
    >>> round(float(r.q[-1, 0]), 12)           # 1 - cos(pi): a step on a unit oscillator
    2.0
    """
    n = system.n
    N = len(t)
    dt = float(t[1] - t[0]) if N > 1 else 1.0
    q0 = np.zeros(n) if q0 is None else np.asarray(q0, dtype=float)
    qd0 = np.zeros(n) if qd0 is None else np.asarray(qd0, dtype=float)
    blocks = []
    for idx in _blocks(system):
        M = system.M[np.ix_(idx, idx)]
        C = system.C[np.ix_(idx, idx)]
        K = system.K[np.ix_(idx, idx)]
        Bk, Bc = system.B_k[idx], system.B_c[idx]
        m = len(idx)
        Mi = np.linalg.inv(M)
        A = np.block([[np.zeros((m, m)), Mi], [-K, -C @ Mi]])
        B = np.vstack([Mi @ Bc, Bk - C @ Mi @ Bc])
        x0 = np.concatenate([q0[idx], M @ qd0[idx] - Bc @ h[0]])
        blocks.append((idx, m, Mi, Bc, _ModalFilter(A, B, x0, h[0], dt)))
    Minv = np.linalg.inv(system.M)
    # coordinate-major storage: each chunk is written as contiguous rows; returned as .T views
    q, qd, qdd = (np.empty((n, N)) for _ in range(3))
    for k0 in range(0, N, CHUNK):  # chunks of time, not time steps: each pass is vectorised
        hc = np.ascontiguousarray(h[k0:k0 + CHUNK].T)
        qc, qdc = np.empty((n, hc.shape[1])), np.empty((n, hc.shape[1]))
        for idx, m, Mi, Bc, filt in blocks:
            x = filt.run(hc)
            qc[idx] = x[:m]
            qdc[idx] = Mi @ (x[m:] + Bc @ hc)
        q[:, k0:k0 + CHUNK] = qc
        qd[:, k0:k0 + CHUNK] = qdc
        forces = system.B_k @ hc + system.B_c @ hd[k0:k0 + CHUNK].T - system.C @ qdc - system.K @ qc
        qdd[:, k0:k0 + CHUNK] = Minv @ forces
    return StateResponse(t, q.T, qd.T, qdd.T)


class _ModalFilter:
    """x' = A x + B h, h linear between samples, integrated exactly chunk by chunk.

    Complex modes come in conjugate pairs: only the upper one of each pair is run, in
    real arithmetic -- ``z = (b_now + b_prev q^-1) / (1 - E q^-1) r`` is rewritten with
    the real denominator ``(1 - E q^-1)(1 - conj(E) q^-1)`` and the numerator
    ``P = (b_now + b_prev q^-1)(1 - conj(E) q^-1)``, so that each mode costs two real
    ``lfilter`` passes; real eigenvalues (overdamped modes) take one. The initial
    state is the filters' past: ``z[-1] = (z0 - b_now r[0]) / E``, inputs at rest.
    Time runs in chunks (filter states carried over) so that every temporary array
    stays small: the work is bound by memory traffic, not arithmetic.
    """

    def __init__(self, A: np.ndarray, B: np.ndarray, x0: np.ndarray, h0: np.ndarray, dt: float):
        lam, V = np.linalg.eig(A)
        W = np.linalg.inv(V)
        z0 = W @ x0
        tol = 1e-9 * np.abs(lam).max()
        self.pair = np.nonzero(lam.imag > tol)[0]
        self.real = np.nonzero(np.abs(lam.imag) <= tol)[0]
        E = np.exp(lam * dt)
        p1, p2 = _phi(lam * dt)
        bn, bp = dt * p2, dt * (p1 - p2)  # weights of r[k+1] and r[k]
        WB = W @ B
        z_past = (z0 - bn * (WB @ h0)) / E
        pr = self.pair
        self.Wr, self.Wi = np.ascontiguousarray(WB[pr].real), np.ascontiguousarray(WB[pr].imag)
        self.V2r, self.V2i = np.ascontiguousarray(2 * V[:, pr].real), np.ascontiguousarray(2 * V[:, pr].imag)
        self.den, self.state = [], []
        num = np.zeros((len(pr), 3), dtype=complex)
        for j, i in enumerate(pr):
            den = np.array([1.0, -2 * E[i].real, abs(E[i]) ** 2])
            num[j] = [bn[i], bp[i] - np.conj(E[i]) * bn[i], -np.conj(E[i]) * bp[i]]
            past = [z_past[i], z_past[i] / E[i]]  # the free response: past outputs, inputs at rest
            self.den.append(den)
            self.state.append(np.stack([scipy.signal.lfiltic([1.0], den, [x.real for x in past]),
                                        scipy.signal.lfiltic([1.0], den, [x.imag for x in past])]))
        self.num_r, self.num_i = num.real[:, :, None], num.imag[:, :, None]
        self.history = np.zeros((2, len(pr), 2))  # last two samples of (Re r, Im r)
        rl = self.real
        self.Wx = np.ascontiguousarray(WB[rl].real)
        self.Vx = np.ascontiguousarray(V[:, rl].real)
        self.real_filters = [(np.array([bn[i].real, bp[i].real]), np.array([1.0, -E[i].real])) for i in rl]
        self.real_states = [scipy.signal.lfiltic(b, a, [z_past[i].real]) for (b, a), i in zip(self.real_filters, rl)]

    def run(self, hc: np.ndarray) -> np.ndarray:
        """The state over one chunk of inputs hc (n_supports x L), as (2m x L)."""
        out = np.zeros((self.V2r.shape[0] if len(self.pair) else self.Vx.shape[0], hc.shape[1]))
        if len(self.pair):
            L = hc.shape[1]
            Gr = np.concatenate([self.history[0], self.Wr @ hc], axis=1)  # with the two samples before
            Gi = np.concatenate([self.history[1], self.Wi @ hc], axis=1)
            self.history = np.stack([Gr[:, -2:], Gi[:, -2:]])
            # the numerator P (3 taps, complex) for all modes at once, in real arithmetic
            U = np.zeros((len(self.pair), 2, L))
            for tap in range(3):
                gr, gi = Gr[:, 2 - tap:2 - tap + L], Gi[:, 2 - tap:2 - tap + L]
                pr, pi = self.num_r[:, tap], self.num_i[:, tap]
                U[:, 0] += pr * gr - pi * gi
                U[:, 1] += pr * gi + pi * gr
            for j in range(len(self.pair)):  # the real denominator, one compiled pass a mode
                U[j], self.state[j] = scipy.signal.lfilter([1.0], self.den[j], U[j], axis=1, zi=self.state[j])
            out += self.V2r @ U[:, 0] - self.V2i @ U[:, 1]  # x = 2 Re(V z)
        if len(self.real):
            G = self.Wx @ hc
            for j, (b, a) in enumerate(self.real_filters):
                G[j], self.real_states[j] = scipy.signal.lfilter(b, a, G[j], zi=self.real_states[j])
            out += self.Vx @ G
        return out


CHUNK = 8192  # time samples per pass: temporaries of ~9 x 8192 doubles stay in cache


def check_time_step(system: System, dt: float, samples_per_period: int = 8) -> None:
    """Refuse an output step too coarse for the highest natural frequency."""
    import scipy.linalg

    if not dt > 0:
        raise InputError("dt", f"must be > 0 s, got {dt!r}")
    w2 = scipy.linalg.eigh(system.K, system.M, eigvals_only=True)
    f_max = float(np.sqrt(w2.max()) / (2 * np.pi))
    limit = 1.0 / (samples_per_period * f_max)
    if dt > limit:
        raise InputError(
            "dt",
            f"{dt:g} s does not resolve the highest natural frequency {f_max:.3g} Hz "
            f"({samples_per_period} samples a period need dt <= {limit:.3g} s)",
        )


@dataclass(frozen=True, eq=False)
class Response:
    """The response of a vehicle to a scenario.

    Attributes
    ----------
    dataset : xarray.Dataset
        Time histories labelled by time and coordinate / support / spring / wheel /
        point, units in the attributes: ``q, qd, qdd, h, hd, s_support,
        spring_deflection, spring_force, wheel_load, point_displacement,
        point_acceleration``.
    assessment : Assessment
        Unloading ratios, contact, verdict.
    """

    system: System
    scenario: object
    dataset: object
    assessment: object
    comfort: tuple = ()

    def document(self) -> dict:
        """The ``simulate --json`` document: the assessment, and comfort at the output points."""
        doc = self.assessment.document()
        doc["comfort"] = [c.document() for c in self.comfort]
        return doc

    @property
    def wheel_loads(self):
        """Q(t) of every wheel, N (an xarray DataArray, time x wheel)."""
        return self.dataset["wheel_load"]

    def to_netcdf(self, path) -> None:
        """Write the time histories to netCDF, atomically."""
        from asymdyn.vehicle.files import write_atomic

        write_atomic(path, self.dataset.to_netcdf)


def _wheel_matrices(system: System):
    """Which springs and dampers stand on which wheel, weighted by their k and c."""
    from asymdyn.vehicle.assemble import wheel_membership

    v = system.vehicle
    names, Ws, Wd, _ = wheel_membership(v)
    return list(names), Ws * np.array([s.k for s in v.springs]), Wd * np.array([d.c for d in v.dampers])


def simulate(vehicle, scenario, q0=None, qd0=None, limit: float | None = None) -> Response:
    """Run a vehicle over a scenario: time response, wheel loads, safety verdict.

    Parameters
    ----------
    vehicle : Vehicle
    scenario : Scenario
    q0, qd0 : array_like (n,), optional
        Initial displacement and velocity from the static equilibrium.
    limit : float, optional
        Unloading-ratio limit (EN 14363: 0.6).

    Examples
    --------
    >>> import asymdyn
    >>> from asymdyn.vehicle.excitation import scenario_from_dict
    >>> sc = scenario_from_dict({"speed": 30, "dt": 0.002, "duration": 2.0,
    ...     "left": {"shape": "cosine-bump", "start": 15, "length": 6, "height": 0.01},
    ...     "right": {"shape": "flat"}})
    >>> r = simulate(asymdyn.preset("paper-9dof"), sc)
    >>> r.assessment.safe, r.wheel_loads.dims
    (True, ('time', 'wheel'))
    """
    import xarray as xr

    from asymdyn.vehicle.assemble import assemble, point_rows, support_selection
    from asymdyn.vehicle.assess import EN14363_LIMIT, assess_wheel_loads
    from asymdyn.vehicle.excitation import support_inputs, with_extent
    from asymdyn.vehicle.static import static_state

    system = assemble(vehicle)
    check_time_step(system, scenario.dt)
    X = np.array([s.at[0] for s in system.supports]) if system.supports else np.zeros(1)
    duration = scenario.duration
    if duration is None:
        end = scenario.profile_end()
        if not np.isfinite(end):
            raise InputError("duration", "is required for a profile with no end (harmonic or random)")
        duration = (end + 50.0 - X.min()) / scenario.speed
    t = np.arange(int(round(duration / scenario.dt)) + 1) * scenario.dt
    scenario = with_extent(scenario, X.min() - 1.0, scenario.speed * t[-1] + X.max() + 1.0)
    h, hd, s_sup = support_inputs(scenario, system.supports, t)
    if not (np.all(np.isfinite(h)) and np.all(np.isfinite(hd))):
        raise InputError("left", "the profile gives NaN or infinite heights")
    r = foh_response(system, t, h, hd, q0, qd0)
    st = static_state(vehicle, system)

    v = vehicle
    Ss = support_selection(system.spring_support, len(system.supports))
    Sd = support_selection(system.damper_support, len(system.supports))
    defl = r.q @ system.spring_influence.T - h @ Ss.T
    defl_rate = r.qd @ system.damper_influence.T - hd @ Sd.T
    k = np.array([s.k for s in v.springs])
    static_force = np.array([st.spring_forces[s.name] for s in v.springs])
    names, Wk, Wc = _wheel_matrices(system)
    Q0 = np.array([st.wheel_load(w) for w in names])
    loads = Q0 - defl @ Wk.T - defl_rate @ Wc.T
    positions = [next(w.at for w in st.wheels if w.name == name) for name in names]

    points = [(p.body, tuple(p.at)) for p in scenario.output.points]
    E = point_rows(system, points) if points else np.zeros((0, system.n))
    for i, (body, at) in enumerate(points):
        _check_on_body(v, i, body, at)
    coords = list(system.coordinates)
    sup_names = [s.name for s in system.supports]
    spring_names = [s.name for s in v.springs]
    point_names = [f"{b}@{a[0]:g},{a[1]:g}" for b, a in points]
    ds = xr.Dataset(
        {
            "q": (("time", "coordinate"), r.q, {"units": "m or rad", "long_name": "displacement from static equilibrium"}),
            "qd": (("time", "coordinate"), r.qd, {"units": "m/s or rad/s"}),
            "qdd": (("time", "coordinate"), r.qdd, {"units": "m/s^2 or rad/s^2"}),
            "h": (("time", "support"), h, {"units": "m", "long_name": "support displacement (track)"}),
            "hd": (("time", "support"), hd, {"units": "m/s"}),
            "s_support": (("time", "support"), s_sup, {"units": "m", "long_name": "track position"}),
            "spring_deflection": (("time", "spring"), defl, {"units": "m", "long_name": "dynamic deflection (negative: compressed)"}),
            "spring_force": (("time", "spring"), static_force - k * defl, {"units": "N", "long_name": "total force (positive: compression)"}),
            "wheel_load": (("time", "wheel"), loads, {"units": "N", "long_name": "wheel load Q(t)"}),
            "static_wheel_load": (("wheel",), Q0, {"units": "N"}),
            "point_displacement": (("time", "point"), r.q @ E.T, {"units": "m"}),
            "point_acceleration": (("time", "point"), r.qdd @ E.T, {"units": "m/s^2"}),
        },
        coords={"time": ("time", t, {"units": "s"}), "coordinate": coords, "support": sup_names,
                "spring": spring_names, "wheel": names, "point": point_names,
                "wheel_x": ("wheel", [p[0] for p in positions], {"units": "m"}),
                "wheel_y": ("wheel", [p[1] for p in positions], {"units": "m"})},
        attrs={"vehicle": v.name, "speed_m_s": scenario.speed, "dt_s": scenario.dt,
               "angles": "paper's signs: +phix lowers the left side, +phiy raises the front"},
    )
    assessment = assess_wheel_loads(t, loads, Q0, names, positions, scenario.speed,
                                    EN14363_LIMIT if limit is None else limit)
    ds.attrs["valid_until_s"] = -1.0 if assessment.valid_until_s is None else assessment.valid_until_s
    from asymdyn.vehicle.comfort import comfort_figures

    comfort = comfort_figures(point_names, ds.point_acceleration.values, scenario.dt)
    return Response(system, scenario, ds, assessment, comfort)


def _check_on_body(vehicle, i: int, body: str, at) -> None:
    """An output point must lie on its body's plate (within its springs' extent, padded)."""
    b = vehicle.body(body)
    pts = np.array([l.at for l in (*vehicle.springs, *vehicle.dampers) if body in (l.upper, l.lower)] + [b.cog])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = np.maximum(0.25 * (hi - lo), 1.0)
    if np.any(np.asarray(at) < lo - pad) or np.any(np.asarray(at) > hi + pad):
        raise InputError(
            f"output.points[{i}].at",
            f"{list(at)} lies outside body {body!r} (its springs span x {lo[0]:g}..{hi[0]:g}, y {lo[1]:g}..{hi[1]:g} m)",
        )
