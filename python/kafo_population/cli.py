"""python -m kafo_population {run,scaling,sample}: see docs/population.md."""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

from .cohort import sample_patient


def repository_root() -> Path:
    """The kafo repository this package sits in (python/kafo_population/), else the
    current folder."""
    here = Path(__file__).resolve().parents[2]
    return here if (here / "Cargo.toml").is_file() else Path.cwd()


def _positive_int(s: str) -> int:
    try:
        v = int(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"needs an integer, got '{s}'")
    if v <= 0:
        raise argparse.ArgumentTypeError(f"needs an integer ≥ 1, got {v}")
    return v


def _grid(s: str) -> int:
    v = _positive_int(s)
    if not 2 <= v <= 100:
        raise argparse.ArgumentTypeError(f"needs an integer in 2..=100, got {v}")
    return v


def _positive_float(s: str) -> float:
    try:
        v = float(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"needs a number, got '{s}'")
    if not (v > 0 and v < float("inf")):
        raise argparse.ArgumentTypeError(f"needs a positive finite number, got {s}")
    return v


def _worker_counts(s: str) -> list:
    try:
        v = [int(x) for x in s.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"needs comma-separated integers, got '{s}'")
    if not v or any(k <= 0 for k in v):
        raise argparse.ArgumentTypeError(f"worker counts must be ≥ 1, got '{s}'")
    return v


def _add_task_options(p: argparse.ArgumentParser) -> None:
    root = repository_root()
    p.add_argument("--kafo", type=Path, default=root / "target/release/kafo",
                   help="the kafo binary (default: %(default)s); on a cluster: the same path on every worker")
    p.add_argument("--fmu", type=Path, default=root / "fmu-out/KafoOrthosis.fmu",
                   help="KafoOrthosis.fmu (default: %(default)s); on a cluster: the same path on every worker")
    p.add_argument("--grid", type=_grid, default=None,
                   help="tuning grid points per gain (kafo tune --grid; default: the paper's "
                        "settings, 13). Smaller is a test-only speed choice")
    p.add_argument("--threshold", type=_positive_float, default=0.01,
                   help="MISE threshold of the final time [rad²] (default 0.01)")
    p.add_argument("--kafo-threads", type=_positive_int, default=1,
                   help="threads of each kafo process (default 1: parallelism is across patients)")
    p.add_argument("--timeout", type=_positive_float, default=900.0,
                   help="seconds one kafo call may take before the patient is an error row (default 900)")
    p.add_argument("--batch-size", type=_positive_int, default=50,
                   help="patients per result batch written (default 50; also every 30 s)")
    p.add_argument("--connect-timeout", type=_positive_float, default=10.0,
                   help="seconds to reach the scheduler (default 10)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def _task_config(a):
    from .task import TaskConfig

    return TaskConfig(kafo=str(a.kafo.resolve()), fmu=str(a.fmu.resolve()), grid=a.grid,
                      threshold=a.threshold, kafo_threads=a.kafo_threads, timeout=a.timeout)


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m kafo_population",
                                 description="Virtual SCI cohorts tuned with kafo on a Dask cluster.")
    sub = ap.add_subparsers(dest="command", required=True)

    run = sub.add_parser("run", help="tune a cohort and write DIR/patients.parquet, summary.md, plots/")
    run.add_argument("--patients", type=_positive_int, required=True, help="cohort size N (patients 0..N-1)")
    run.add_argument("--seed", type=int, default=1, help="cohort seed S (default 1)")
    run.add_argument("--out", type=Path, required=True, help="output folder (resumed if it holds a run)")
    where = run.add_mutually_exclusive_group()
    where.add_argument("--scheduler", help="a running Dask scheduler, e.g. tcp://HOST:8786")
    where.add_argument("--serial", action="store_true", help="no Dask: every patient in this process, in order")
    run.add_argument("--workers", type=_positive_int, default=None,
                     help="workers of the LocalCluster (default: one per core); not with --scheduler")
    run.add_argument("--retry-errors", action="store_true",
                     help="on resume, run the patients whose rows are errors again (ok rows are kept)")
    _add_task_options(run)

    sc = sub.add_parser("scaling", help="patients/min with 1, 2, ... workers as separate processes on 127.0.0.1")
    sc.add_argument("--patients", type=_positive_int, default=12)
    sc.add_argument("--seed", type=int, default=1)
    sc.add_argument("--workers", type=_worker_counts, default=[1, 2], help="worker counts (default 1,2)")
    sc.add_argument("--out", type=Path, required=True, help="folder of the runs and scaling.md")
    sc.add_argument("--project", type=_positive_int, default=10_000, help="cohort size to project (default 10000)")
    _add_task_options(sc)

    sa = sub.add_parser("sample", help="print patients as JSON lines (the sampled inputs)")
    sa.add_argument("--patients", type=_positive_int, required=True)
    sa.add_argument("--seed", type=int, default=1)
    return ap


def main(argv=None) -> int:
    a = parser().parse_args(argv)
    from .runner import RunError
    from .store import OutputError

    try:
        if a.command == "sample":
            for i in range(a.patients):
                print(json.dumps(sample_patient(a.seed, i).inputs()))
            return 0
        if a.command == "run":
            if a.scheduler and a.workers:
                raise RunError("--workers sizes the LocalCluster; with --scheduler the cluster has its own workers")
            return _run(a)
        return _scaling(a)
    except (RunError, OutputError) as e:
        print(f"kafo_population: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("kafo_population: interrupted (finished patients are saved; run again to resume)", file=sys.stderr)
        return 130


def _run(a) -> int:
    from .report import write_report
    from .runner import RunOptions, run_cohort

    opts = RunOptions(patients=a.patients, seed=a.seed, out=a.out, task=_task_config(a),
                      scheduler=a.scheduler, workers=a.workers, serial=a.serial,
                      batch_size=a.batch_size, connect_timeout=a.connect_timeout,
                      progress=not a.no_progress, retry_errors=a.retry_errors)
    stats = run_cohort(opts)
    import pyarrow.parquet as pq

    table = pq.read_table(a.out / "patients.parquet")
    files = write_report(table, a.out, stats)
    print(f"{stats.patients} patients ({stats.computed} computed, {stats.skipped} resumed, "
          f"{table.column('status').to_pylist().count('error')} errors) in {stats.wall_time_s:.1f} s "
          f"on {stats.mode}: {stats.patients_per_minute:.1f} patients/min")
    print(f"written: {a.out / 'patients.parquet'}, " + ", ".join(str(f) for f in files))
    return 0


def _scaling(a) -> int:
    from .localproc import ProcessCluster
    from .runner import RunError, RunOptions, run_cohort
    from .store import NONDETERMINISTIC

    import pyarrow.parquet as pq

    a.out.mkdir(parents=True, exist_ok=True)
    load = os.getloadavg()
    results = []
    reference = None
    for k in a.workers:
        out = a.out / f"workers-{k}"
        if out.exists():
            raise RunError(f"{out} exists: scaling needs fresh runs (remove it or use another --out)")
        with ProcessCluster(k, log_dir=a.out / f"logs-{k}") as cluster:
            opts = RunOptions(patients=a.patients, seed=a.seed, out=out, task=_task_config(a),
                              scheduler=cluster.address, batch_size=a.batch_size,
                              connect_timeout=a.connect_timeout, progress=not a.no_progress)
            t0 = time.perf_counter()
            stats = run_cohort(opts)
            wall = time.perf_counter() - t0
        table = pq.read_table(out / "patients.parquet").drop_columns(list(NONDETERMINISTIC))
        if reference is None:
            reference = table
        elif not table.equals(reference):
            raise RunError(f"the rows with {k} workers differ from those with {a.workers[0]}")
        cpu = sum(pq.read_table(out / "patients.parquet").column("cpu_time_s").to_pylist())
        results.append((k, stats.computed, wall, 60.0 * stats.computed / wall, cpu / stats.computed))
    base_k, _, _, base_rate, _ = results[0]
    per_worker = base_rate / base_k
    lines = [
        "# Scaling: scheduler and workers as separate processes on 127.0.0.1",
        "",
        f"{a.patients} patients, seed {a.seed}, tuning grid {a.grid or 13}; "
        f"{os.cpu_count()} cores, load average before the runs {load[0]:.2f} / {load[1]:.2f} / {load[2]:.2f}.",
        "Wall time includes connecting and the workers' path check, not starting the processes.",
        "",
        "| workers | patients | wall time [s] | patients/min | efficiency | kafo CPU s/patient |",
        "|---|---|---|---|---|---|",
    ]
    effs = []
    for k, n, wall, rate, cpu in results:
        eff = rate / (k * per_worker)
        effs.append((k, eff))
        lines.append(f"| {k} | {n} | {wall:.1f} | {rate:.1f} | {100 * eff:.0f} % | {cpu:.2f} |")
    eff_max = effs[-1][1]
    cpu_per_patient = min(r[4] for r in results)
    lines += [
        "",
        f"Efficiency = rate / (workers × rate per worker with {base_k}). Identical rows with every "
        "worker count (wall time and worker columns aside).",
        "",
        f"Projection for {a.project} patients at this grid, one worker per core: from the measured "
        f"rate per worker and the efficiency measured with {effs[-1][0]} workers "
        f"({100 * eff_max:.0f} %), and from the kafo CPU time per patient ({cpu_per_patient:.2f} s) "
        "on unloaded cores (ideal):",
        "",
        "| workers | hours (measured rate) | hours (CPU time, ideal) |",
        "|---|---|---|",
    ]
    for n in (1, 2, 8, 32, 128):
        eff = 1.0 if n == base_k else eff_max
        measured = a.project / (per_worker * n * eff) / 60.0
        ideal = a.project * cpu_per_patient / n / 3600.0
        lines.append(f"| {n} | {measured:.2f} | {ideal:.2f} |")
    text = "\n".join(lines) + "\n"
    (a.out / "scaling.md").write_text(text)
    print(text)
    return 0
