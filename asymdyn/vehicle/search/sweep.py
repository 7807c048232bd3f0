"""Batched, resumable, optionally distributed sweeps over variants.

A sweep is a list of variants (values of some parameter paths). They are evaluated
in chunks -- in this process, or on a Dask cluster (a local one with ``workers``, an
existing one with ``scheduler``) -- and every finished chunk is written at once as
its own Parquet file in the store folder, with the inputs that produced it in the
file metadata. An interrupted sweep (Ctrl-C, kill) keeps every chunk already
written; ``resume=True`` recomputes none of them. The folder is a Parquet dataset any
tool reads (pyarrow, pandas, DuckDB: ``SELECT * FROM 'store/*.parquet'``).
"""

from __future__ import annotations

import hashlib
import json
import os
import pickle
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from asymdyn.defaults import SWEEP_CHUNK
from asymdyn.errors import InputError
from asymdyn.io import write_atomic
from asymdyn.parallel import dask_session
from asymdyn.vehicle.safety.criteria import Criterion, get_criterion
from asymdyn.vehicle.search.asymmetry import ParameterSpace, VariantTable, evaluate


def fingerprint(space: ParameterSpace, paths, values: np.ndarray, criterion: Criterion) -> str:
    """A hash of everything that determines the table: vehicle, scenario, variants, criterion.

    Parameters
    ----------
    space : ParameterSpace
    paths : sequence of str
    values : ndarray (B, len(paths))
    criterion : Criterion

    Returns
    -------
    str
        Hex SHA-256.
    """
    h = hashlib.sha256()
    h.update(space.vehicle.model_dump_json().encode())
    h.update(pickle.dumps(space.scenario.model_dump(mode="json")))
    key = [list(paths), *criterion.key(), space.unsprung]
    if space.contact != "bilateral":  # bilateral fingerprints stay those of earlier stores
        key.append(space.contact)
    h.update(json.dumps(key).encode())
    h.update(np.ascontiguousarray(values, dtype=float).tobytes())
    return h.hexdigest()


def _evaluate_chunk(vehicle, scenario, unsprung, contact, paths, values, criterion):
    """Worker entry point (top level, so that processes can import it); one thread, as
    the cluster has a worker per core."""
    space = ParameterSpace(vehicle, scenario, unsprung, contact)
    return evaluate(space, paths, values, criterion=criterion, threads=1).columns()


def _schema_table(ids: np.ndarray, cols: dict, meta: dict) -> pa.Table:
    data = {"variant": pa.array(ids, pa.int64())}
    for k, v in cols.items():
        v = np.asarray(v)
        data[k] = pa.array(v.astype(str) if v.dtype == object else v)
    return pa.table(data).replace_schema_metadata({k: json.dumps(v) for k, v in meta.items()})


def _write_part(store: Path, ids: np.ndarray, cols: dict, meta: dict) -> None:
    table = _schema_table(ids, cols, meta)
    # a chunk is either whole on disk or absent
    write_atomic(store / f"part-{int(ids[0]):08d}.parquet", lambda tmp: pq.write_table(table, tmp))


def _done(store: Path, fp: str) -> dict[int, pa.Table]:
    parts = {}
    for f in sorted(store.glob("part-*.parquet")):
        try:
            t = pq.read_table(f)
            int(t.column("variant")[0].as_py())
        except (pa.ArrowException, OSError, KeyError, IndexError) as exc:  # cut short, overwritten, not Parquet
            print(f"asymdyn: {f.name} is not a readable part ({exc.__class__.__name__}): recomputed", file=sys.stderr)
            f.unlink()
            continue
        meta = {k.decode(): json.loads(v) for k, v in (t.schema.metadata or {}).items()}
        if meta.get("fingerprint") != fp:
            raise InputError("resume", f"{f} was written for other inputs (vehicle, scenario or variants differ)")
        parts[int(t.column("variant")[0].as_py())] = t
    return parts


def run_sweep(
    space: ParameterSpace,
    paths,
    values,
    store: str | os.PathLike | None = None,
    resume: bool = False,
    workers: int | None = None,
    scheduler: str | None = None,
    criterion: Criterion | None = None,
    chunk: int = SWEEP_CHUNK,
    progress: Callable[[int, int], None] | None = None,
) -> VariantTable:
    """Evaluate every variant, chunk by chunk, storing each chunk as it finishes.

    Parameters
    ----------
    space : ParameterSpace
    paths : sequence of str
    values : array_like (B, len(paths))
    store : path, optional
        Folder for the Parquet parts; without it nothing is written.
    resume : bool
        Continue a sweep in `store`, recomputing nothing already stored.
    workers : int, optional
        Run on a local Dask cluster of that many worker processes.
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://host:8786``).
    criterion : Criterion, optional
        Default :class:`~asymdyn.vehicle.safety.criteria.Unloading`.
    chunk : int
        Variants per stored part.
    progress : callable(done, total), optional
        Called with the variants done so far (those of a resumed store included) and
        their total, at the start and after every chunk (the command line draws its bar
        from it).

    Returns
    -------
    VariantTable
    """
    criterion = get_criterion(criterion)
    paths = tuple(paths)
    for p in paths:
        space.check(p)
    values = np.atleast_2d(np.asarray(values, dtype=float))
    B = len(values)
    fp = fingerprint(space, paths, values, criterion)
    meta = {
        "fingerprint": fp,
        "paths": list(paths),
        "criterion": criterion.name,
        "reference": criterion.reference,
        "vehicle": space.vehicle.name,
        "unsprung_inertia": space.unsprung,
        "contact": space.contact,
        "variants": B,
    }
    stored: dict = {}
    if store is not None:
        store = Path(store)
        if store.exists() and any(store.glob("part-*.parquet")) and not resume:
            raise InputError("store", f"{store} already holds a sweep: add `resume` to continue it, or remove it")
        store.mkdir(parents=True, exist_ok=True)
        stored = _done(store, fp) if resume else {}
    starts = [k for k in range(0, B, chunk) if k not in stored]
    done_before = sum(t.num_rows for t in stored.values())
    results = {k: _table_columns(t) for k, t in stored.items()}

    done = done_before
    if progress:
        progress(done, B)
    try:
        for k, cols in _compute(space, paths, values, starts, chunk, workers, scheduler, criterion):
            ids = np.arange(k, min(k + chunk, B))
            if store is not None:
                _write_part(store, ids, cols, meta)
            results[k] = cols
            done += len(ids)
            if progress:
                progress(done, B)
    except KeyboardInterrupt:
        n = sum(len(c["worst_ratio"]) for c in results.values())
        raise InputError(
            "sweep",
            f"interrupted after {n} of {B} variants"
            + (f"; they are stored in {store}: rerun with `resume`" if store else ""),
        ) from None
    order = sorted(results)
    cols = {key: np.concatenate([np.asarray(results[k][key]) for k in order]) for key in results[order[0]]}
    return VariantTable.from_columns(paths, cols)


def _table_columns(t: pa.Table) -> dict:
    return {name: t.column(name).to_numpy(zero_copy_only=False) for name in t.column_names if name != "variant"}


def _compute(space, paths, values, starts, chunk, workers, scheduler, criterion):
    """Yield (first variant, columns) per chunk as chunks finish."""
    B = len(values)
    if not (workers or scheduler):
        for k in starts:
            yield k, evaluate(space, paths, values[k : k + chunk], criterion=criterion).columns()
        return
    from distributed import as_completed

    with dask_session(workers, scheduler) as client:
        vehicle, scenario = client.scatter([space.vehicle, space.scenario], broadcast=True)
        futures = {
            client.submit(
                _evaluate_chunk,
                vehicle,
                scenario,
                space.unsprung,
                space.contact,
                paths,
                values[k : min(k + chunk, B)],
                criterion,
                pure=False,
            ): k
            for k in starts
        }
        for fut in as_completed(futures):
            yield futures[fut], fut.result()
