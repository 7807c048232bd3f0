"""Pictures of permissible asymmetry: the worst unloading ratio across one parameter's
range, small multiples of several ranges, and the safe region of a two-parameter map.
Draw results only (matplotlib; their interactive twins are in
:mod:`asymdyn.report.interactive`)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from asymdyn.report.figures import save_figure


def plot_range(result, path) -> Path:
    """Worst dQ/Q0 against the parameter, the limit, the current value, the permissible ends.

    Parameters
    ----------
    result : PermissibleRange
    path : path-like
        PNG file to write.

    Returns
    -------
    Path
        The file written.
    """
    x = result.scan.values[:, 0]
    y = result.scan.worst_ratio
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(x, y, "o-", ms=3, label="max dQ/Q0 over all wheels")
    ax.axhline(result.limit, color="red", ls="--", label=f"limit {result.limit:g}")
    ax.axvline(result.value, color="black", lw=1, label=f"current {result.value:g}")
    lo, hi = result.permissible
    left = lo if lo is not None else result.range[0]
    right = hi if hi is not None else result.range[1]
    ax.axvspan(left, right, color="green", alpha=0.12, label="permissible")
    ax.set_xlabel(result.param)
    ax.set_ylabel("max dQ/Q0")
    ax.set_title(f"permissible {result.param}: [{_fmt(lo)}, {_fmt(hi)}]")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return save_figure(fig, path)


def _fmt(v):
    return "whole range" if v is None else f"{v:.4g}"


def plot_map(result, path) -> Path:
    """Filled contours of the worst dQ/Q0 over two parameters; the limit contour bounds the safe region.

    Parameters
    ----------
    result : AsymmetryMap
    path : path-like
        PNG file to write.

    Returns
    -------
    Path
        The file written.
    """
    fig, ax = plt.subplots(figsize=(7, 5.5))
    label = f"max {result.label}"
    values, limit = result.worst_ratio, result.limit
    if result.label != "dQ/Q0":  # a rate spanning decades (random track): drawn as its log10
        values, limit = np.log10(np.maximum(values, 1e-300)), np.log10(limit)
        label = f"log10 {label}"
    R = np.ma.masked_invalid(values)
    cs = ax.contourf(result.a, result.b, R, levels=20, cmap="viridis")
    fig.colorbar(cs, ax=ax, label=label)
    if np.nanmin(values) < limit < np.nanmax(values):
        ax.contour(result.a, result.b, R, levels=[limit], colors="red", linewidths=2)
    ax.plot(*result.current, "w*", ms=14, mec="black", label="current vehicle")
    if result.contact_lost.any():
        A, B = np.meshgrid(result.a, result.b)
        ax.plot(A[result.contact_lost], B[result.contact_lost], "rx", ms=4, label="contact lost")
    ax.set_xlabel(result.params[0])
    ax.set_ylabel(result.params[1])
    ax.set_title(f"safe region: max {result.label} <= {result.limit:g} (red contour)", fontsize=9)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    return save_figure(fig, path)


def plot_ranges(results, path) -> Path:
    """Small multiples: worst dQ/Q0 across each asymmetry's range.

    Parameters
    ----------
    results : sequence of PermissibleRange
    path : path-like
        PNG file to write.

    Returns
    -------
    Path
        The file written.
    """
    n = len(results)
    cols = 3
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(13, 3.3 * rows), squeeze=False)
    for ax, r in zip(axes.ravel(), results):
        x, y = r.scan.values[:, 0], r.scan.worst_ratio
        ax.plot(x, y, ".-", ms=3)
        ax.axhline(r.limit, color="red", ls="--", lw=1)
        ax.axvline(r.value, color="black", lw=1)
        lo, hi = r.permissible
        ax.axvspan(
            lo if lo is not None else r.range[0], hi if hi is not None else r.range[1], color="green", alpha=0.12
        )
        ax.set_title(r.param, fontsize=9)
        ax.set_ylabel(f"max {r.label}", fontsize=8)
        if r.label != "dQ/Q0":  # a rate spanning decades (random track)
            ax.set_yscale("log")
        ax.tick_params(labelsize=7)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    fig.tight_layout()
    return save_figure(fig, path, dpi=90)
