"""Sweeps: resumable Parquet tables, the Dask path, the CLI."""

import json
import signal
import subprocess
import sys
import time

import numpy as np
import pyarrow.parquet as pq
import pytest

from asymdyn import preset
from asymdyn.errors import InputError
from asymdyn.vehicle.search.asymmetry import ParameterSpace, map_grid
from asymdyn.vehicle.search.sweep import run_sweep
from asymdyn.vehicle.track.scenarios import builtin_scenario

PATHS = ["bodies.body.cog.y", "secondary.lr_ratio"]


@pytest.fixture(scope="module")
def space():
    sc = builtin_scenario("bump-left").model_copy(update={"duration": 1.5})
    return ParameterSpace(preset("paper-9dof-asymmetric"), sc)


def test_resume_recomputes_nothing_and_gives_the_identical_table(space, tmp_path, monkeypatch):
    values = map_grid((-0.3, 0.3), (0.5, 2.0), 6)
    full = run_sweep(space, PATHS, values, store=tmp_path / "a", chunk=8, progress=False)
    # an interrupted sweep: only some chunks made it to disk
    run_sweep(space, PATHS, values, store=tmp_path / "b", chunk=8, progress=False)
    parts = sorted((tmp_path / "b").glob("part-*.parquet"))
    for p in parts[1::2]:
        p.unlink()
    import asymdyn.vehicle.search.sweep as sweep

    calls = []
    real = sweep.evaluate
    monkeypatch.setattr(sweep, "evaluate", lambda *a, **k: calls.append(len(a[2])) or real(*a, **k))
    again = run_sweep(space, PATHS, values, store=tmp_path / "b", resume=True, chunk=8, progress=False)
    assert sum(calls) == 8 * len(parts[1::2]) - (8 - len(values) % 8) * (parts[-1] in parts[1::2])
    for name in ("worst_ratio", "min_load_n", "t_worst_s", "contact_lost"):
        np.testing.assert_array_equal(getattr(again, name), getattr(full, name))
    np.testing.assert_array_equal(again.worst_wheel, full.worst_wheel)
    table = pq.read_table(tmp_path / "b")  # one dataset any Parquet reader can query
    assert table.num_rows == len(values) and set(PATHS) <= set(table.column_names)


def test_a_corrupt_part_is_named_and_recomputed(space, tmp_path, capsys):
    """A part cut short (a disk full, a copy interrupted) is not a reason to fail the
    resume: it is named on stderr and computed again; the table equals the clean one."""
    values = map_grid((-0.3, 0.3), (0.5, 2.0), 4)
    full = run_sweep(space, PATHS, values, store=tmp_path / "a", chunk=4, progress=False)
    parts = sorted((tmp_path / "a").glob("part-*.parquet"))
    parts[1].write_bytes(parts[1].read_bytes()[:100])  # truncated
    capsys.readouterr()
    again = run_sweep(space, PATHS, values, store=tmp_path / "a", resume=True, chunk=4, progress=False)
    assert f"{parts[1].name} is not a readable part" in capsys.readouterr().err
    np.testing.assert_array_equal(again.worst_ratio, full.worst_ratio)
    assert pq.read_table(tmp_path / "a").num_rows == len(values)


def test_store_guards(space, tmp_path):
    values = map_grid((-0.1, 0.1), (0.9, 1.1), 2)
    run_sweep(space, PATHS, values, store=tmp_path / "s", progress=False)
    with pytest.raises(InputError, match="already holds a sweep"):
        run_sweep(space, PATHS, values, store=tmp_path / "s", progress=False)
    with pytest.raises(InputError, match="written for other inputs"):
        run_sweep(space, PATHS, values * 1.01, store=tmp_path / "s", resume=True, progress=False)


def test_dask_local_cluster_equals_serial(space):
    values = map_grid((-0.3, 0.3), (0.5, 2.0), 5)
    serial = run_sweep(space, PATHS, values, chunk=5, progress=False)
    dask = run_sweep(space, PATHS, values, chunk=5, workers=2, progress=False)
    np.testing.assert_array_equal(serial.worst_ratio, dask.worst_ratio)
    np.testing.assert_array_equal(serial.worst_wheel, dask.worst_wheel)


def test_a_running_scheduler_is_reached_by_its_address(space):
    """--scheduler against a real Dask scheduler (a local cluster's address): the same
    results as in one process."""
    from distributed import LocalCluster

    values = map_grid((-0.3, 0.3), (0.5, 2.0), 3)
    serial = run_sweep(space, PATHS, values, chunk=5, progress=False)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        remote = run_sweep(space, PATHS, values, chunk=5, scheduler=cluster.scheduler_address, progress=False)
    np.testing.assert_array_equal(serial.worst_ratio, remote.worst_ratio)


def test_unreachable_scheduler_is_a_clear_error(space):
    t0 = time.perf_counter()
    with pytest.raises(InputError, match="cannot reach a Dask scheduler"):
        run_sweep(space, PATHS, map_grid((-0.1, 0.1), (0.9, 1.1), 2), scheduler="tcp://127.0.0.1:9", progress=False)
    assert time.perf_counter() - t0 < 30


def test_killed_cli_sweep_resumes_to_the_same_table(tmp_path):
    args = [
        sys.executable,
        "-m",
        "asymdyn.cli",
        "asymmetry",
        "paper-9dof-asymmetric",
        "bump-left",
        "--param",
        "bodies.body.cog.y",
        "--range",
        "-0.5",
        "0.5",
        "--param",
        "left.height",
        "--range",
        "0",
        "0.06",
        "--grid",
        "30",
        "--json",
    ]
    proc = subprocess.Popen(args + ["--out", str(tmp_path / "k")], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.time() + 60
    while time.time() < deadline and len(list((tmp_path / "k").glob("part-*.parquet"))) < 2:
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    done = len(list((tmp_path / "k").glob("part-*.parquet")))
    assert 0 < done < 15 or proc.returncode == 0
    if proc.returncode != 0:
        assert proc.returncode == 2 and b"rerun with --resume" in err and b"Traceback" not in err
    resumed = subprocess.run(args + ["--out", str(tmp_path / "k"), "--resume"], capture_output=True, check=True)
    clean = subprocess.run(args, capture_output=True, check=True)
    assert json.loads(resumed.stdout) == json.loads(clean.stdout)


@pytest.mark.parametrize("greeting", [b"", b"HTTP/1.1 200 OK\r\n\r\nhello"], ids=["silent", "http"])
def test_a_tcp_server_that_is_not_dask_is_a_clear_error(space, greeting):
    """A server that accepts TCP but stays silent used to hang the handshake; one that
    answers with something else crashed with a 3 EiB allocation (a garbage frame size)."""
    import socket
    import threading

    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(4)
    port = srv.getsockname()[1]
    conns = []

    def serve():
        srv.settimeout(0.2)
        while not stop.is_set():
            try:
                c, _ = srv.accept()
            except OSError:
                continue
            if greeting:
                c.sendall(greeting)
            conns.append(c)

    stop = threading.Event()
    th = threading.Thread(target=serve, daemon=True)
    th.start()
    t0 = time.perf_counter()
    try:
        with pytest.raises(InputError, match="^scheduler: "):
            run_sweep(
                space, PATHS, map_grid((-0.1, 0.1), (0.9, 1.1), 2), scheduler=f"tcp://127.0.0.1:{port}", progress=False
            )
    finally:
        stop.set()
        th.join()
        srv.close()
        for c in conns:
            c.close()
    assert time.perf_counter() - t0 < 30
