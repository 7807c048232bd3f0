"""Ride comfort from body accelerations: ISO 2631-1 / ISO 8041 frequency weightings,
weighted RMS, and the Sperling ride index Wz (SPEC A.6).

The weightings are the standards' analogue filters, a cascade of
band-limiting high-pass (f1) and low-pass (f2), acceleration-velocity transition
(f3, f4, Q4) and upward step (f5, Q5, f6, Q6), gain K:

    H_h = 1 / (1 + sqrt2 w1/s + (w1/s)^2)         H_l = 1 / (1 + sqrt2 s/w2 + (s/w2)^2)
    H_t = (1 + s/w3) / (1 + s/(Q4 w4) + (s/w4)^2)
    H_s = (1 + s/(Q5 w5) + (s/w5)^2) / (1 + s/(Q6 w6) + (s/w6)^2) * (w5/w6)^2

They are applied in the frequency domain (exact magnitude and phase at every FFT
line), so no discretisation of the filters enters the weighted RMS.
``phonometry`` implements the same filters but needs Python >= 3.13; the tests check
these against the published table of ISO 2631-1 instead.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from asymdyn.records import as_record


@dataclass(frozen=True)
class Weighting:
    """Parameters of one ISO 8041 weighting (Hz; None: stage absent)."""

    name: str
    f1: float
    f2: float
    f3: float | None
    f4: float | None
    Q4: float | None
    f5: float | None = None
    Q5: float | None = None
    f6: float | None = None
    Q6: float | None = None
    K: float = 1.0

    def response(self, f: np.ndarray) -> np.ndarray:
        """Complex weighting H(j 2 pi f).

        Parameters
        ----------
        f : ndarray
            Frequency, Hz.

        Returns
        -------
        ndarray (complex)
            H(i 2 pi f), gain K included.

        Examples
        --------
        >>> round(float(abs(WEIGHTINGS["Wk"].response(np.array([1.0]))[0])), 3)   # ISO 2631-1 Table 3
        0.482
        """
        f = np.asarray(f, dtype=float)
        dc = f == 0
        s = 2j * np.pi * np.where(dc, 1.0, f)  # the high-pass is zero at f = 0, set below
        w = lambda x: 2 * np.pi * x  # noqa: E731
        H = 1 / (1 + np.sqrt(2) * w(self.f1) / s + (w(self.f1) / s) ** 2)
        H = H / (1 + np.sqrt(2) * s / w(self.f2) + (s / w(self.f2)) ** 2)
        if self.f4 is not None:
            num = 1 + s / w(self.f3) if self.f3 is not None else 1.0
            H = H * num / (1 + s / (self.Q4 * w(self.f4)) + (s / w(self.f4)) ** 2)
        if self.f5 is not None and self.f6 is not None and self.Q5 is not None and self.Q6 is not None:
            H = (
                H
                * (1 + s / (self.Q5 * w(self.f5)) + (s / w(self.f5)) ** 2)
                / (1 + s / (self.Q6 * w(self.f6)) + (s / w(self.f6)) ** 2)
                * (self.f5 / self.f6) ** 2
            )
        return np.where(dc, 0.0, self.K * H)


WEIGHTINGS = {
    # ISO 2631-1: vertical, seated (Wk); horizontal (Wd)
    "Wk": Weighting("Wk", 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0),
    "Wd": Weighting("Wd", 0.4, 100.0, 2.0, 2.0, 0.63),
    # EN 12299 / ISO 2631-4: vertical on rail vehicles (Wb), as in ISO 8041
    "Wb": Weighting("Wb", 0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024),
}


def weighted_acceleration(a: np.ndarray, dt: float, weighting: str = "Wk") -> np.ndarray:
    """The frequency-weighted acceleration history (FFT, exact weighting at each line).

    Parameters
    ----------
    a : ndarray (N,) or (N, k)
        Acceleration, m/s^2, time along axis 0.
    dt : float
        Sample step, s.
    weighting : {"Wk", "Wd", "Wb"}

    Returns
    -------
    ndarray
        Same shape as `a`.
    """
    if weighting not in WEIGHTINGS:
        from asymdyn.errors import InputError

        raise InputError("weighting", f"expected one of {list(WEIGHTINGS)}, got {weighting!r}")
    a = np.asarray(a, dtype=float)
    N = a.shape[0]
    f = np.fft.rfftfreq(N, dt)
    H = WEIGHTINGS[weighting].response(f)
    H[0] = 0.0  # the high-pass removes the mean
    shape = (-1,) + (1,) * (a.ndim - 1)
    return np.fft.irfft(np.fft.rfft(a, axis=0) * H.reshape(shape), n=N, axis=0)


def weighted_rms(a: np.ndarray, dt: float, weighting: str = "Wk") -> np.ndarray:
    """ISO 2631-1 weighted RMS acceleration a_w, m/s^2 (per column).

    Parameters
    ----------
    a : ndarray (N,) or (N, k)
        Acceleration, m/s^2, time along axis 0.
    dt : float
        Sample step, s.
    weighting : {"Wk", "Wd", "Wb"}

    Returns
    -------
    float or ndarray (k,)
        m/s^2.

    Examples
    --------
    >>> t = np.arange(0, 100, 0.001)
    >>> a = np.sin(2 * np.pi * 4.0 * t)                  # 1 m/s^2 amplitude at 4 Hz
    >>> round(float(weighted_rms(a, 0.001, "Wk")), 3)    # = 0.967 / sqrt(2)
    0.684
    """
    aw = weighted_acceleration(a, dt, weighting)
    return np.sqrt(np.mean(aw**2, axis=0))


def sperling_factor(f: np.ndarray, direction: str = "vertical") -> np.ndarray:
    """Sperling's frequency correction F(f): vertical 0.325 f^2 (f < 5.9 Hz),
    400/f^2 (5.9-20 Hz), 1 above 20 Hz; lateral 0.8 f^2 (f < 5.4 Hz), 650/f^2
    (5.4-26 Hz), 1 above.

    Each direction's breaks are where its pieces meet (``docs/references.md``):
    0.325 f^2 = 400/f^2 at 5.92 Hz and 400/f^2 = 1 at 20 Hz; 0.8 f^2 = 650/f^2 at
    5.34 Hz and 650/f^2 = 1 at 25.5 Hz -- the lateral ones are not the vertical ones.

    Parameters
    ----------
    f : ndarray
        Hz.
    direction : {"vertical", "lateral"}

    Returns
    -------
    ndarray
    """
    f = np.asarray(f, dtype=float)
    lo, hi = (0.325, 400.0) if direction == "vertical" else (0.8, 650.0)
    f1, f2 = (5.9, 20.0) if direction == "vertical" else (float((hi / lo) ** 0.25), float(np.sqrt(hi)))
    return np.where(f < f1, lo * f**2, np.where(f <= f2, hi / f**2, 1.0))


def sperling_index(
    a: np.ndarray, dt: float, direction: str = "vertical", f_min: float = 0.5, f_max: float = 30.0
) -> np.ndarray:
    """Sperling ride index Wz of an acceleration history (per column).

    Each spectral line of amplitude b_i (cm/s^2) at f_i contributes
    ``Wz_i = 0.896 (b_i^3 F(f_i) / f_i)^(1/10)`` and ``Wz = (sum Wz_i^10)^(1/10)``
    (scale: 1 just noticeable, 2.5 pronounced but not unpleasant, 3 strong,
    tolerable, 4 extremely unpleasant).

    Parameters
    ----------
    a : ndarray (N,) or (N, k)
        Acceleration, m/s^2.
    dt : float
        s.
    direction : {"vertical", "lateral"}
    f_min, f_max : float
        Band of the FFT lines summed, Hz.

    Returns
    -------
    float or ndarray (k,)
        Wz.

    Examples
    --------
    >>> t = np.arange(0, 20, 0.001)
    >>> a = 0.1 * np.sin(2 * np.pi * 1.0 * t)        # 10 cm/s^2 at 1 Hz
    >>> round(float(sperling_index(a, 0.001)), 3)    # 0.896 (10^3 * 0.325 / 1)^0.1
    1.598
    """
    a = np.asarray(a, dtype=float)
    N = a.shape[0]
    f = np.fft.rfftfreq(N, dt)
    spec = np.fft.rfft(a, axis=0)
    b = 2 * np.abs(spec) / N * 100.0  # one-sided amplitude, cm/s^2
    band = (f >= f_min) & (f <= f_max)
    shape = (-1,) + (1,) * (a.ndim - 1)
    F = sperling_factor(np.where(band, f, 1.0), direction).reshape(shape)
    fs = np.where(band, f, 1.0).reshape(shape)
    terms = np.where(band.reshape(shape), 0.896**10 * b**3 * F / fs, 0.0)
    return np.sum(terms, axis=0) ** 0.1


def sperling_weighting(f: np.ndarray, direction: str = "vertical") -> np.ndarray:
    """Sperling's frequency weighting B(f) of the spectral (RMS) form of Wz.

    ``B(f) = 0.588 sqrt[(1.911 f^2 + (0.25 f^2)^2) / ((1 - 0.277 f^2)^2 + (1.563 f - 0.0368 f^3)^2)]``,
    lateral 1.25 times the vertical (source: ``docs/references.md``, "Sperling Wz", as
    in the public codes comfpy ``calculate_Wz`` and janiex/SimulinkMatlab; not yet checked
    against the text of EN 12299 / UIC 513).

    Parameters
    ----------
    f : ndarray
        Hz.
    direction : {"vertical", "lateral"}

    Returns
    -------
    ndarray

    Examples
    --------
    >>> round(float(sperling_weighting(np.array([1.0]))[0]), 3)
    0.489
    """
    f = np.asarray(f, dtype=float)
    B = 0.588 * np.sqrt(
        (1.911 * f**2 + (0.25 * f**2) ** 2) / ((1 - 0.277 * f**2) ** 2 + (1.563 * f - 0.0368 * f**3) ** 2)
    )
    return B * (1.25 if direction == "lateral" else 1.0)


def sperling_spectral(f: np.ndarray, G: np.ndarray, direction: str = "vertical") -> np.ndarray:
    """Sperling Wz of a stationary random signal from its one-sided PSD (the spectral form).

    ``Wz = (2 integral B(f)^2 G_a(f) df)^0.15`` with G_a in (cm/s^2)^2/Hz: the 2 turns the
    RMS into the peak amplitude of the classic formula (:func:`sperling_index`), whose
    per-line sum holds for discrete harmonics only.

    Parameters
    ----------
    f : ndarray (F,)
        Evenly spaced, Hz.
    G : ndarray (F,) or (F, k)
        One-sided PSD of the acceleration, (m/s^2)^2/Hz.
    direction : {"vertical", "lateral"}

    Returns
    -------
    float or ndarray (k,)
    """
    f = np.asarray(f, dtype=float)
    G = np.asarray(G, dtype=float)
    df = f[1] - f[0] if len(f) > 1 else 1.0
    B2 = sperling_weighting(f, direction) ** 2
    shape = (-1,) + (1,) * (G.ndim - 1)
    return (2.0 * np.sum(B2.reshape(shape) * G * 1e4, axis=0) * df) ** 0.15


@dataclass(frozen=True)
class PointComfort:
    """Comfort figures at one body point from its vertical acceleration."""

    point: str
    a_rms: float
    a_wk: float
    a_wb: float
    sperling_wz: float
    sperling_method: str = "classic"  # or "spectral" (random signals)

    def to_dict(self) -> dict:
        """The point's entry in ``simulate --json``'s ``comfort`` list.

        Returns
        -------
        dict
        """
        return as_record(self, rename={"a_rms": "a_rms_m_s2", "a_wk": "a_wk_m_s2", "a_wb": "a_wb_m_s2"})


def comfort_figures(names, a: np.ndarray, dt: float, random: bool = False) -> tuple[PointComfort, ...]:
    """Unweighted, Wk- and Wb-weighted RMS and Sperling Wz of each column of `a`.

    Parameters
    ----------
    names : sequence of str
        Point names.
    a : ndarray (N, k)
        Vertical accelerations of the points, m/s^2.
    dt : float
        s.
    random : bool
        The record is a stationary random signal: Wz in the spectral form
        (:func:`sperling_spectral`, on the whole record's periodogram), which does not
        depend on the record's length; otherwise the classic per-line sum
        (:func:`sperling_index`), right for discrete harmonics.

    Returns
    -------
    tuple of PointComfort
    """
    if a.shape[1] == 0:
        return ()
    rms = np.sqrt(np.mean((a - a.mean(axis=0)) ** 2, axis=0))
    wk, wb = weighted_rms(a, dt, "Wk"), weighted_rms(a, dt, "Wb")
    if random:
        N = a.shape[0]
        G = 2.0 * np.abs(np.fft.rfft(a - a.mean(axis=0), axis=0)) ** 2 * dt / N  # one-sided periodogram
        wz = sperling_spectral(np.fft.rfftfreq(N, dt), G)
    else:
        wz = sperling_index(a, dt)
    method = "spectral" if random else "classic"
    return tuple(
        PointComfort(str(n), float(r), float(k), float(b), float(z), method)
        for n, r, k, b, z in zip(names, rms, wk, wb, wz)
    )
