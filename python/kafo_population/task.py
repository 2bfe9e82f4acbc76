"""One Dask task = one patient: `kafo tune --json` then `kafo final-time --json` in
subprocesses, combined into one result row.

Why the CLI in a subprocess and not a PyO3 binding (docs/population.md): a crash or a hang
in one patient's simulation cannot take the worker down (the row records it and the worker
moves on), there is no maturin/Rust toolchain on the workers, and the numbers come from the
same binary and code path as the paper studies (`kafo tune`, `kafo final-time`). The process
start costs a few milliseconds against seconds of simulation.

Each kafo process runs with RAYON_NUM_THREADS = `kafo_threads` (default 1): the cluster's
parallelism is across patients, and the tuning's simulation count and the final-time
search's k-section depend on the thread count, so a fixed count keeps the rows identical
whatever the cluster looks like.
"""

from __future__ import annotations

import json
import os
import platform
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass, asdict
from typing import Optional

from .cohort import VirtualPatient, sample_patient


@dataclass(frozen=True)
class TaskConfig:
    kafo: str
    fmu: str
    # None: the CLI's defaults (the paper's settings: 13 × 13 grid).
    grid: Optional[int] = None
    threshold: float = 0.01
    kafo_threads: int = 1
    timeout: float = 900.0

    def as_dict(self) -> dict:
        return asdict(self)


class _StageError(Exception):
    def __init__(self, stage: str, message: str):
        super().__init__(message)
        self.stage = stage
        self.message = message


def _run_kafo(args: list, cfg: TaskConfig, stage: str) -> dict:
    env = dict(os.environ, RAYON_NUM_THREADS=str(cfg.kafo_threads))
    try:
        # Its own session, so that a timeout kills kafo and anything it started (a wrapper
        # script's children would otherwise keep the pipes open and the worker waiting).
        proc = subprocess.Popen(
            [cfg.kafo, *args],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=env,
            start_new_session=True,
        )
    except OSError as e:
        raise _StageError(stage, f"cannot run {cfg.kafo} on {platform.node()}: {e}")
    try:
        stdout, stderr = proc.communicate(timeout=cfg.timeout)
    except subprocess.TimeoutExpired:
        _kill_group(proc)
        raise _StageError(stage, f"kafo {stage} timed out after {cfg.timeout:g} s")
    except BaseException:
        _kill_group(proc)
        raise
    p = subprocess.CompletedProcess(proc.args, proc.returncode, stdout, stderr)
    if p.returncode != 0:
        if p.returncode < 0:
            try:
                sig = signal.Signals(-p.returncode).name
            except ValueError:
                sig = str(-p.returncode)
            msg = f"kafo {stage} was killed by signal {sig}"
        else:
            msg = f"kafo {stage} exited with status {p.returncode}"
        detail = p.stderr.strip().splitlines()
        if detail:
            msg += ": " + detail[-1].removeprefix("kafo: ")
        raise _StageError(stage, msg)
    try:
        out = json.loads(p.stdout)
    except json.JSONDecodeError as e:
        raise _StageError(stage, f"kafo {stage} printed no JSON object ({e}): {p.stdout[:200]!r}")
    if not isinstance(out, dict):
        raise _StageError(stage, f"kafo {stage} printed {type(out).__name__}, not an object")
    return out


def _kill_group(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.communicate()


def _worker_name() -> str:
    try:
        from distributed import get_worker

        w = get_worker()
        return str(w.name)
    except (ImportError, ValueError):
        return f"local-{platform.node()}-{os.getpid()}"


# Result columns filled from kafo tune --json (row name, JSON key).
_TUNE_FIELDS = (
    ("kp", "kp"),
    ("ki", "ki"),
    ("cost", "cost"),
    ("cost_muscle", "cost_muscle"),
    ("cost_tracking", "cost_tracking"),
    ("mise", "mise"),
    ("orthosis_share", "orthosis_share"),
    ("orthosis_knee_impulse", "orthosis_knee_impulse"),
    ("muscle_knee_impulse", "muscle_knee_impulse"),
    ("peak_muscle_power", "peak_muscle_power"),
    ("peak_orthosis_knee_torque", "peak_orthosis_knee_torque"),
    ("max_residual", "max_residual"),
    ("tune_evaluations", "evaluations"),
    ("tune_infeasible", "infeasible"),
    ("tune_grid", "grid"),
)


def _empty_row(patient: VirtualPatient) -> dict:
    row = patient.inputs()
    row.update({k: None for k, _ in _TUNE_FIELDS})
    row.update(
        final_time=None,
        final_time_mise=None,
        final_time_at_range_start=None,
        tune_simulations=None,
        final_time_simulations=None,
        simulations=None,
        status="ok",
        error_stage=None,
        error=None,
    )
    return row


def error_row(patient: VirtualPatient, stage: str, message: str, worker: str = "") -> dict:
    """The row of a patient whose task did not return (stage "cluster": e.g. it killed its
    worker more often than the scheduler's allowed-failures)."""
    row = _empty_row(patient)
    row.update(status="error", error_stage=stage, error=message, simulations=0,
               wall_time_s=0.0, cpu_time_s=0.0, worker=worker)
    return row


def run_patient(patient: VirtualPatient, cfg: TaskConfig) -> dict:
    """The result row of one patient. Never raises for a failing patient: the row then has
    status "error", the failing stage and kafo's message (what was computed before stays)."""
    started = time.perf_counter()
    # CPU time of the kafo processes (waited-for children of this worker process; one task
    # runs at a time per single-threaded worker): a load-independent cost per patient.
    cpu0 = os.times()
    row = _empty_row(patient)
    simulations = 0
    try:
        with tempfile.TemporaryDirectory(prefix="kafo-patient-") as tmp:
            path = os.path.join(tmp, "patient.json")
            with open(path, "w") as f:
                json.dump(patient.patient_json(), f)
            common = ["--patient", path, *patient.body_args(), "--fmu", cfg.fmu, "--json"]
            tune_args = ["tune", *common]
            if cfg.grid is not None:
                tune_args += ["--grid", str(cfg.grid)]
            t = _run_kafo(tune_args, cfg, "tune")
            for col, key in _TUNE_FIELDS:
                row[col] = t.get(key)
            row["tune_simulations"] = int(t["simulations"]) + int(t.get("summary_simulations", 0))
            simulations += row["tune_simulations"]
            # repr() of a float is its shortest round-trip form: kafo parses the same gains.
            f = _run_kafo(
                [
                    "final-time",
                    "--kp",
                    repr(float(t["kp"])),
                    "--ki",
                    repr(float(t["ki"])),
                    "--threshold",
                    repr(cfg.threshold),
                    *common,
                ],
                cfg,
                "final-time",
            )
            row["final_time"] = f["final_time"]
            row["final_time_mise"] = f["mise"]
            row["final_time_at_range_start"] = bool(f["at_range_start"])
            row["final_time_simulations"] = int(f["simulations"])
            simulations += row["final_time_simulations"]
    except _StageError as e:
        row.update(status="error", error_stage=e.stage, error=e.message)
    except (KeyError, TypeError, ValueError) as e:
        row.update(status="error", error_stage="result", error=f"unexpected kafo output: {e!r}")
    row["simulations"] = simulations
    row["wall_time_s"] = time.perf_counter() - started
    cpu1 = os.times()
    row["cpu_time_s"] = (cpu1.children_user - cpu0.children_user) + (
        cpu1.children_system - cpu0.children_system
    )
    row["worker"] = _worker_name()
    return row


def run_index(seed: int, index: int, cfg: TaskConfig) -> dict:
    """The Dask task: sample patient `index` of cohort `seed` on the worker and run it."""
    return run_patient(sample_patient(seed, index), cfg)


def check_paths(kafo: str, fmu: str) -> Optional[str]:
    """None if this host can run `kafo` and read `fmu`, else why not (run on every worker
    before a cohort starts)."""
    host = platform.node()
    if not os.path.isfile(kafo) or not os.access(kafo, os.X_OK):
        return f"{host}: kafo binary {kafo} is missing or not executable"
    if not os.path.isfile(fmu):
        return f"{host}: FMU {fmu} is missing"
    return None
