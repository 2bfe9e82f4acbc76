"""Running a cohort: on a Dask cluster (a LocalCluster by default, or a scheduler address),
or serially in this process; finished patients go to the ResultStore in batches.

Each patient is one task, `task.run_index(seed, index, cfg)`: the worker samples the
patient itself from (seed, index), so a task's arguments are three small values. Dask
re-runs the tasks of a worker that dies (the scheduler's `allowed-failures`, default 3); a
result reaches the client once per task key (`patient-<seed>-<index>`), so retried tasks
give no duplicate rows. A task that still fails (KilledWorker: it took down more workers
than allowed) becomes the patient's error row (stage "cluster") and the run goes on;
`retry_errors` runs the error rows of a resumed folder again.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional

from .cohort import MODEL_VERSION, sample_patient
from .store import ResultStore
from .task import TaskConfig, check_paths, error_row, run_index


class RunError(Exception):
    """A run that cannot start or finish (message for the user)."""


@dataclass
class RunOptions:
    patients: int
    seed: int
    out: Path
    task: TaskConfig
    scheduler: Optional[str] = None
    workers: Optional[int] = None
    serial: bool = False
    batch_size: int = 50
    batch_seconds: float = 30.0
    connect_timeout: float = 10.0
    progress: bool = True
    retry_errors: bool = False


@dataclass
class RunStats:
    patients: int
    computed: int
    skipped: int
    errors: int
    wall_time_s: float
    workers: int
    mode: str
    batches: list = field(default_factory=list)

    @property
    def patients_per_minute(self) -> float:
        return 60.0 * self.computed / self.wall_time_s if self.wall_time_s > 0 else 0.0


def _sha256(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def kafo_version(kafo: str) -> str:
    try:
        p = subprocess.run([kafo, "--version"], capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired) as e:
        raise RunError(f"cannot run the kafo binary {kafo}: {e}") from e
    if p.returncode != 0:
        raise RunError(f"{kafo} --version failed: {p.stderr.strip()}")
    return p.stdout.strip()


def run_config(opts: RunOptions) -> dict:
    """What the rows depend on; a resumed run must match it (not N, not the cluster)."""
    t = opts.task
    return {
        "cohort_model": MODEL_VERSION,
        "seed": opts.seed,
        "grid": t.grid,
        "threshold": t.threshold,
        "kafo_threads": t.kafo_threads,
        "kafo_version": kafo_version(t.kafo),
        "fmu_sha256": _sha256(t.fmu),
    }


def _connect(opts: RunOptions):
    """(client, cluster or None, mode)."""
    from distributed import Client, LocalCluster

    if opts.scheduler:
        try:
            client = Client(opts.scheduler, timeout=f"{opts.connect_timeout}s")
        except (OSError, TimeoutError) as e:
            raise RunError(f"cannot reach the Dask scheduler {opts.scheduler}: {e}") from e
        return client, None, f"scheduler {opts.scheduler}"
    n = opts.workers or os.cpu_count() or 1
    # Processes, one thread each: a task is a blocking subprocess, and each worker runs one
    # patient at a time (kafo itself runs with kafo_threads threads).
    cluster = LocalCluster(
        n_workers=n,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
    )
    return Client(cluster), cluster, f"LocalCluster with {n} workers"


def _wait_for_workers(client, timeout: float) -> int:
    try:
        client.wait_for_workers(1, timeout=timeout)
    except (TimeoutError, OSError) as e:
        raise RunError(f"the Dask cluster has no workers after {timeout:g} s: {e}") from e
    return len(client.scheduler_info().get("workers", {}))


def run_cohort(opts: RunOptions, log: Callable[[str], None] = print) -> RunStats:
    """Runs the missing patients of 0..N-1 and writes DIR/patients.parquet."""
    if opts.patients <= 0:
        raise RunError(f"--patients must be ≥ 1, got {opts.patients}")
    problem = check_paths(opts.task.kafo, opts.task.fmu)
    if problem:
        raise RunError(problem + " (build it: cargo build --release --workspace && kafo build; "
                       "or pass --kafo / --fmu)")
    store = ResultStore(opts.out, run_config(opts))
    done = store.finished_rows()
    # With retry_errors, the error rows run again (their new rows supersede them).
    retried = [i for i in range(opts.patients)
               if opts.retry_errors and i in done and done[i]["status"] != "ok"]
    todo = sorted([i for i in range(opts.patients) if i not in done] + retried)
    skipped = opts.patients - len(todo)
    if skipped or retried:
        log(f"resuming: {skipped} of {opts.patients} patients already in {opts.out}, {len(todo)} to run"
            + (f" ({len(retried)} error rows again)" if retried else ""))
    started = time.perf_counter()
    stats = RunStats(opts.patients, 0, skipped, 0, 0.0, 1, "serial")
    buffer: list = []
    last_flush = time.monotonic()

    def take(row: dict) -> None:
        nonlocal last_flush
        buffer.append(row)
        stats.computed += 1
        stats.errors += row["status"] != "ok"
        if len(buffer) >= opts.batch_size or time.monotonic() - last_flush >= opts.batch_seconds:
            flush()

    def flush() -> None:
        nonlocal last_flush
        if buffer:
            stats.batches.append(store.write_batch(buffer))
            buffer.clear()
        last_flush = time.monotonic()

    bar = _progress(len(todo), opts.progress)
    try:
        if todo and opts.serial:
            for i in todo:
                take(run_index(opts.seed, i, opts.task))
                bar.update(1)
        elif todo:
            client, cluster, mode = _connect(opts)
            stats.mode = mode
            try:
                stats.workers = _wait_for_workers(client, max(opts.connect_timeout, 60.0))
                problems = [p for p in client.run(check_paths, opts.task.kafo, opts.task.fmu).values() if p]
                if problems:
                    raise RunError("; ".join(problems) + " (on a cluster the kafo binary and the FMU must "
                                   "be at the same path on every worker: docs/population.md)")
                log(f"{len(todo)} patients on {mode} ({stats.workers} workers)")
                _run_on_cluster(client, opts, todo, take, bar)
            finally:
                client.close()
                if cluster is not None:
                    cluster.close()
    finally:
        bar.close()
        flush()
    stats.wall_time_s = time.perf_counter() - started
    store.write_cohort(opts.patients)
    return stats


def _run_on_cluster(client, opts: RunOptions, todo, take, bar) -> None:
    from distributed import as_completed

    futures = [
        client.submit(run_index, opts.seed, i, opts.task, key=f"patient-{opts.seed}-{i}", pure=False)
        for i in todo
    ]
    index = {f.key: i for f, i in zip(futures, todo)}
    seen = set()
    for fut in as_completed(futures):
        try:
            row = fut.result()
        except Exception as e:  # the task failed after Dask's retries (e.g. KilledWorker)
            last = getattr(e, "last_worker", None)
            worker = str(getattr(last, "name", None) or getattr(last, "address", None) or "")
            row = error_row(sample_patient(opts.seed, index[fut.key]), "cluster",
                            f"task {fut.key} failed on the cluster: {type(e).__name__}: {e}", worker)
        if row["index"] in seen:  # cannot happen with one future per key; keep rows unique
            continue
        seen.add(row["index"])
        take(row)
        bar.update(1)
        fut.release()


def _progress(total: int, enabled: bool):
    from tqdm import tqdm

    return tqdm(total=total, unit="patient", disable=not enabled, file=sys.stderr, smoothing=0.1)
