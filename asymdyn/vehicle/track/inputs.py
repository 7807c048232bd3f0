"""Support inputs h(t), h'(t), h''(t) from a scenario (SPEC A.5): each ground support at
(X, Y) follows its side's profile at the track position ``s = speed t + X``; the checks
that the profiles cover every support over the whole run."""

from __future__ import annotations

import numpy as np

from asymdyn.errors import InputError
from asymdyn.vehicle.track.profiles import FileProfile, Sampled
from asymdyn.vehicle.track.scenario import Scenario


def support_inputs(scenario: Scenario, supports, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """h(t), h'(t) and track position s(t) of every ground support, each (N, n_supports).

    ``s = speed * t + X``; Y > 0 follows the left profile, Y < 0 the right one,
    Y = 0 their mean.

    Parameters
    ----------
    scenario : Scenario
    supports : sequence of Support
    t : ndarray (N,)
        s.

    Returns
    -------
    h, hd, s : ndarray (N, n_supports)
        m, m/s, m.
    """
    check_coverage(scenario, supports, t)
    h, hd, _ = support_motion(scenario, supports, t, accelerations=False)
    X = np.array([sup.at[0] for sup in supports], dtype=float)
    return h, hd, scenario.speed * t[:, None] + X[None, :]


def support_accelerations(scenario: Scenario, supports, t: np.ndarray) -> np.ndarray:
    """h''(t) of every ground support: what the unsprung mass on it follows.

    ``h'' = speed^2 z''(s)`` from the profile's own second derivative (its smooth part:
    cosine bump, half-sine, harmonic, the random profiles' harmonics), plus, where the
    slope jumps by ``g`` (the ends of a half-sine, ramp or twist, every point of a
    ``file`` profile, which is linear between its points), the impulse ``speed * g`` of
    the wheelset's vertical velocity. An impulse has no value at a sample: it is spread
    over the two samples around its instant (hat weights), which keeps its momentum and
    its time, and gives a peak ``~ speed * g / dt`` that depends on the output step -- for
    sampled profiles the unsprung load at wavelengths near ``speed * dt`` says more
    about the sampling than about the track. A ``step`` rises within one step with zero
    slope: it gives no unsprung term.

    Parameters
    ----------
    scenario : Scenario
    supports : sequence of Support
    t : ndarray (N,)
        Uniform times, s.

    Returns
    -------
    ndarray (N, n_supports)
        m/s^2.
    """
    return support_motion(scenario, supports, t)[2]


def check_coverage(scenario: Scenario, supports, t: np.ndarray) -> None:
    """Refuse a sampled profile that does not cover the track the supports run over.

    Parameters
    ----------
    scenario : Scenario
    supports : sequence of Support
    t : ndarray (N,)
        Increasing times, s.

    Raises
    ------
    InputError
        Naming the profile's side and both ranges.
    """
    X = np.array([sup.at[0] for sup in supports])
    Y = np.array([sup.at[1] for sup in supports])
    for side in ("left", "right"):
        prof = getattr(scenario, side)
        cols = (Y >= 0) if side == "left" else (Y <= 0)
        if not isinstance(prof, Sampled) or not cols.any():
            continue
        xs, _ = prof.samples()
        lo, hi = scenario.speed * t[0] + X[cols].min(), scenario.speed * t[-1] + X[cols].max()
        if lo < xs[0] - 1e-9 or hi > xs[-1] + 1e-9:
            raise InputError(
                f"{side}.path" if isinstance(prof, FileProfile) else side,
                f"the profile covers s = {xs[0]:g} .. {xs[-1]:g} m but the wheels run over s = {lo:g} .. {hi:g} m",
            )


def support_motion(
    scenario: Scenario, supports, t: np.ndarray, accelerations: bool = True
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """h, h' and h'' of every support, (N, n_supports) each, in one pass over each profile (see :func:`support_inputs`, :func:`support_accelerations`).

    `t` may be one chunk of a longer uniform record: an impulse between two chunks is
    split between them as it would be in one.

    Parameters
    ----------
    scenario : Scenario
    supports : sequence of Support
    t : ndarray (N,)
        Uniform times, s.
    accelerations : bool
        False: h'' is returned as zeros (not computed).

    Returns
    -------
    h, hd, hdd : ndarray (N, n_supports)
        m, m/s, m/s^2.
    """
    X = np.array([sup.at[0] for sup in supports], dtype=float)
    Y = np.array([sup.at[1] for sup in supports])
    v = scenario.speed
    wl = np.where(Y > 0, 1.0, np.where(Y < 0, 0.0, 0.5))
    assert scenario.right is not None  # set by the validator
    N = len(t)
    h, hd, hdd = (np.zeros((N, len(X))) for _ in range(3))
    dt = float(t[1] - t[0]) if N > 1 else 1.0
    for prof, weight in ((scenario.left, wl), (scenario.right, 1 - wl)):
        cols = np.nonzero(weight)[0]
        if not cols.size:
            continue
        prof.add_motion(t, v, X, weight, h, hd, hdd, accelerations)
        sk, jump = prof.kinks()
        if not accelerations or not sk.size or N < 2:
            continue
        w = weight[cols]
        # only the kinks the chunk runs over (and one step either side)
        lo, hi = np.searchsorted(sk, [v * t[0] + X[cols].min() - v * dt, v * t[-1] + X[cols].max() + v * dt])
        sk, jump = sk[lo:hi], jump[lo:hi]
        if not sk.size:
            continue
        pos = ((sk[:, None] - X[None, cols]) / v - t[0]) / dt  # (kinks, supports): when each meets each
        k0 = np.floor(pos).astype(int)
        frac = pos - k0
        col = np.broadcast_to(cols, k0.shape)
        area = w[None, :] * v * jump[:, None] / dt  # impulse / dt
        flat = hdd.reshape(-1)  # a view: the impulses go straight in
        for idx, wt in ((k0, 1 - frac), (k0 + 1, frac)):
            ok = (idx >= 0) & (idx < N)
            np.add.at(flat, (idx * len(X) + col)[ok], (area * wt)[ok])
    return h, hd, hdd
