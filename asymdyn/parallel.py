"""The one place that knows a Dask cluster: a client on a running scheduler (probed first,
under a hard time limit) or on a local cluster of worker processes. Sweeps and the Monte
Carlo estimate take their client from here."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

from asymdyn.errors import InputError


def dask_client(workers: int | None, scheduler: str | None):
    """A Dask client on an existing scheduler, or on a local cluster of `workers` processes.

    Parameters
    ----------
    workers : int, optional
        Local worker processes (one thread each).
    scheduler : str, optional
        Address of a running scheduler (probed first, with a hard 5 s limit).

    Returns
    -------
    client : distributed.Client
    cluster : distributed.LocalCluster or None
        To close after the client (None on an existing scheduler).

    Raises
    ------
    InputError
        `scheduler` unreachable or not Dask, `workers` < 1.
    """
    from distributed import Client, LocalCluster

    if scheduler:
        probe_scheduler(scheduler)
        import copy

        import dask

        before = copy.deepcopy(dask.config.config)  # a failed Client leaves its scheduler setting behind
        try:
            with dask.config.set({"distributed.comm.timeouts.connect": "5s"}):
                return Client(scheduler, timeout="5s"), None
        except (OSError, TimeoutError, ValueError, TypeError) as exc:  # went away since the probe
            dask.config.config.clear()
            dask.config.config.update(before)
            raise InputError(
                "scheduler", f"cannot reach a Dask scheduler at {scheduler!r} ({exc.__class__.__name__})"
            ) from None
    if workers is None or workers < 1:
        raise InputError("workers", f"must be >= 1, got {workers}")
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
    return Client(cluster), cluster


@contextlib.contextmanager
def dask_session(workers: int | None, scheduler: str | None) -> Iterator:
    """:func:`dask_client` as a context: the client, and its local cluster if one was
    started, closed on the way out (an interruption included).

    Parameters
    ----------
    workers : int, optional
    scheduler : str, optional

    Yields
    ------
    distributed.Client
    """
    client, cluster = dask_client(workers, scheduler)
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def probe_scheduler(address: str, timeout: float = 5.0) -> None:
    """Ask `address` who it is (Dask's ``identity`` call) with a hard time limit, before a
    Client is made: a server that accepts TCP and stays silent would hang the Client's
    handshake for ever, and one that speaks another protocol can crash it (a garbage frame
    size read as a 3 EiB allocation). The probe runs in a thread of its own, on its own
    event loop, so it works under a running loop (a notebook) too.

    Parameters
    ----------
    address : str
        The scheduler's address, ``tcp://host:port``.
    timeout : float
        s.

    Raises
    ------
    InputError
        When nothing answers as a Dask scheduler within `timeout`.
    """
    import asyncio
    from concurrent.futures import ThreadPoolExecutor

    from distributed.core import rpc

    async def ask():
        async with rpc(address, timeout=timeout) as r:
            return await asyncio.wait_for(r.identity(), timeout)

    pool = ThreadPoolExecutor(max_workers=1)
    try:
        who = pool.submit(asyncio.run, ask()).result(timeout=timeout + 1)
        ok = isinstance(who, dict) and who.get("type") == "Scheduler"
        reason = "" if ok else f"it answered as {who.get('type') if isinstance(who, dict) else type(who).__name__}"
    except TimeoutError:  # concurrent.futures' and asyncio's are the builtin one
        ok, reason = False, f"nothing answered as one within {timeout:g} s"
    except Exception as exc:  # noqa: BLE001  unreachable, not an address, or not Dask's protocol
        ok, reason = False, f"nothing answered as one within {timeout:g} s ({exc.__class__.__name__})"
    finally:
        pool.shutdown(wait=False, cancel_futures=True)
    if not ok:
        raise InputError("scheduler", f"cannot reach a Dask scheduler at {address!r}: {reason}")
