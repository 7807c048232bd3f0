"""The vehicle as an FMI 2 co-simulation unit (``asymdyn export VEHICLE --fmu coach.fmu``;
:func:`to_fmu`), built with pythonfmu around the state space of
:mod:`asymdyn.vehicle.export.statespace`; a step is taken by
:mod:`asymdyn.vehicle.export.fmu_slave`."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

from asymdyn.errors import InputError
from asymdyn.io import write_atomic
from asymdyn.vehicle.export.statespace import to_statespace
from asymdyn.vehicle.model import Vehicle

FMU_OUTPUTS = ("wheel_load", "qdd")


"""What an exported FMU gives by default: the wheel loads and the coordinates' accelerations."""


def to_fmu(
    vehicle: Vehicle,
    path: str | os.PathLike,
    outputs: Sequence[str] = FMU_OUTPUTS,
    points: Sequence = (),
    unsprung: bool = True,
) -> Path:
    """Write the vehicle as an FMI 2 co-simulation FMU (built with ``pythonfmu``, the
    optional extra ``asymdyn[fmi]``).

    Inputs ``h_<support>``, ``hd_<support>``, ``hdd_<support>`` (m, m/s, m/s^2; a
    master that leaves ``hdd`` at 0 drops the unsprung ``m_w h''``); outputs as
    :meth:`StateSpaceModel.fmi_outputs` names them, totals (wheel loads include Q0).
    How a step is taken: :mod:`asymdyn.vehicle.export.fmu_slave`. At run time the FMU needs a
    Python 3 with NumPy and SciPy (the FMI wrapper starts it; ``pythonfmu`` itself is
    inside the FMU).

    Parameters
    ----------
    vehicle : Vehicle
    path : path-like
        The ``.fmu`` file, written atomically.
    outputs, points, unsprung
        As :func:`to_statespace`.

    Returns
    -------
    Path

    Examples
    --------
    >>> import asymdyn, tempfile, os
    >>> p = to_fmu(asymdyn.preset("paper-9dof"), os.path.join(tempfile.mkdtemp(), "coach.fmu"))
    >>> p.name, p.stat().st_size > 10_000
    ('coach.fmu', True)
    """
    import shutil
    import tempfile

    try:
        from pythonfmu.builder import FmuBuilder
    except ImportError:
        raise InputError("fmu", "pythonfmu is not installed (pip install 'asymdyn[fmi]')") from None
    from asymdyn.vehicle.export import fmu_slave

    model = to_statespace(vehicle, outputs, points, unsprung)
    with tempfile.TemporaryDirectory(prefix="asymdyn-fmu-") as tmp:
        slave = Path(tmp) / "fmu_slave.py"
        shutil.copy2(fmu_slave.__file__, slave)
        model.save(Path(tmp) / "statespace.npz")
        built = FmuBuilder.build_FMU(slave, dest=Path(tmp) / "out", project_files=[Path(tmp) / "statespace.npz"])
        return write_atomic(path, Path(built).read_bytes())
