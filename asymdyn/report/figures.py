"""Saving figures: atomically, so an interrupted run never leaves half a PNG."""

from __future__ import annotations

from pathlib import Path


def save_figure(fig, path, dpi: int = 100) -> Path:
    """Write a matplotlib figure to `path` (through a temporary file) and close it."""
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.tmp{path.suffix}")
    fig.savefig(tmp, dpi=dpi)
    plt.close(fig)
    tmp.replace(path)
    return path
