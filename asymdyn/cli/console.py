"""Where the command line writes: results on stdout (:data:`out`), notes, spinners and
the one progress bar on stderr (:data:`err`), JSON documents, figures to files."""

from __future__ import annotations

import contextlib
import json
from collections.abc import Callable, Iterator

import click
from rich.console import Console
from rich.progress import ProgressColumn, Task
from rich.text import Text

out = Console(highlight=False)
out.width = max(out.width, 120)  # tables stay readable when piped (rich defaults to 80)
"""Results: tables and text, on stdout."""

err = Console(stderr=True, highlight=False)
"""Notes, spinners and progress, on stderr."""


def emit_json(doc: dict) -> None:
    """Print a result's document as indented JSON on stdout -- always valid JSON: a NaN
    or an infinity (a figure that does not exist) is written ``null``
    (:func:`asymdyn.records.json_safe`).

    Parameters
    ----------
    doc : dict
        A result's ``to_dict()``.

    Examples
    --------
    >>> emit_json({"a": 1})
    {
      "a": 1
    }
    """
    from asymdyn.records import json_safe

    click.echo(json.dumps(json_safe(doc), indent=2, allow_nan=False))


def file_backend() -> None:
    """Make matplotlib draw to files (the Agg backend): the command line draws to files
    only, while the library leaves the backend to its user (a notebook keeps its inline
    figures).

    Examples
    --------
    >>> file_backend()
    """
    import matplotlib

    matplotlib.use("Agg")


def draw(path: str | None, drawing: Callable[[str], object]) -> None:
    """Draw to `path` when one was asked for, and say so on stderr.

    The figure the drawing returns is closed (a command line leaves none open).

    Parameters
    ----------
    path : str or None
        The figure file; None draws nothing.
    drawing : callable
        Takes the path and writes the figure there: a ``plot_*`` function's
        ``lambda path: plot_x(result, path)``, returning its matplotlib Figure.

    Examples
    --------
    >>> draw(None, print)   # no file asked for: nothing drawn
    """
    if path:
        file_backend()
        import matplotlib.pyplot as plt
        from matplotlib.figure import Figure

        fig = drawing(path)
        if isinstance(fig, Figure):
            plt.close(fig)
        err.print(f"wrote {path}")


class _Rate(ProgressColumn):
    """Items per second, as rich measures them from the updates."""

    def render(self, task: Task) -> Text:
        return Text(f"{task.speed:,.0f}/s" if task.speed else "")


@contextlib.contextmanager
def progress(label: str, count: bool = False) -> Iterator[Callable[..., None]]:
    """The command line's one progress bar, on stderr (a terminal), gone when the work ends.

    Work that reports the fraction done (the carrier's inverse and main job) shows a
    percentage and the time elapsed; work that counts items (a sweep's variants:
    :func:`~asymdyn.vehicle.search.sweep.run_sweep`) shows done of total, the rate and
    the time left.

    Parameters
    ----------
    label : str
        What is being done (``"variants"``).
    count : bool
        Items counted, not a fraction.

    Yields
    ------
    callable
        ``advance(done, total=None)``: the fraction done, or the items done so far and
        (when known) their total.

    Examples
    --------
    >>> with progress("solving") as advance:
    ...     advance(0.5)
    >>> with progress("variants", count=True) as advance:
    ...     advance(100, 441)
    """
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    if not err.is_terminal:  # no bar into a file or a pipe (rich would leave a blank line there)
        yield lambda done, total=None: None
        return
    columns: list[str | ProgressColumn]
    if count:
        columns = [TextColumn(label), BarColumn(), MofNCompleteColumn(), _Rate(), TimeRemainingColumn()]
    else:
        columns = [TextColumn(label), BarColumn(), TextColumn("{task.percentage:>3.0f}%"), TimeElapsedColumn()]
    with Progress(*columns, console=err, transient=True) as bar:
        task = bar.add_task(label, total=None if count else 1.0)

        def advance(done: float, total: float | None = None) -> None:
            bar.update(task, completed=float(done), total=total)

        yield advance
