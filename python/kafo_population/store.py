"""Results on disk: the Parquet schema, batches written atomically, resumption.

Layout of an output folder DIR::

    DIR/run.json                 the run's configuration (seed, cohort model, kafo settings)
    DIR/batches/batch-NNNNNN.parquet   finished patients, written as they come in
    DIR/patients.parquet         every patient, sorted by index (rewritten at the end)
    DIR/summary.md, DIR/plots/*.png

A batch is written to a temporary file in the same folder and renamed into place
(os.replace is atomic on POSIX), so a killed client leaves whole batches only. On restart
the finished indices are read from the batches and skipped; a patient found in several
batches keeps its first ok row (a client killed between writing a batch and noting it), else
its last error row (the latest attempt: error rows run again with --retry-errors).
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from .cohort import MODEL_VERSION

# One row per patient. Nullable where a failing patient has no value.
SCHEMA = pa.schema(
    [
        pa.field("index", pa.int64(), nullable=False),
        pa.field("seed", pa.int64(), nullable=False),
        pa.field("name", pa.string(), nullable=False),
        pa.field("preset", pa.string()),
        pa.field("ais_grade", pa.string(), nullable=False),
        *[pa.field(f"weakness_{j}", pa.float64(), nullable=False) for j in range(1, 9)],
        pa.field("mean_weakness", pa.float64(), nullable=False),
        pa.field("disability_index", pa.float64(), nullable=False),
        pa.field("body_mass", pa.float64(), nullable=False),
        pa.field("height", pa.float64()),
        pa.field("beta", pa.float64(), nullable=False),
        pa.field("orthosis_max_torque_hip", pa.float64(), nullable=False),
        pa.field("orthosis_max_torque_knee", pa.float64(), nullable=False),
        pa.field("orthosis_max_torque_ankle", pa.float64(), nullable=False),
        pa.field("kp", pa.float64()),
        pa.field("ki", pa.float64()),
        pa.field("cost", pa.float64()),
        pa.field("cost_muscle", pa.float64()),
        pa.field("cost_tracking", pa.float64()),
        pa.field("mise", pa.float64()),
        pa.field("orthosis_share", pa.float64()),
        pa.field("orthosis_knee_impulse", pa.float64()),
        pa.field("muscle_knee_impulse", pa.float64()),
        pa.field("peak_muscle_power", pa.float64()),
        pa.field("peak_orthosis_knee_torque", pa.float64()),
        pa.field("max_residual", pa.float64()),
        pa.field("tune_evaluations", pa.int64()),
        pa.field("tune_infeasible", pa.int64()),
        pa.field("tune_grid", pa.int64()),
        pa.field("final_time", pa.float64()),
        pa.field("final_time_mise", pa.float64()),
        pa.field("final_time_at_range_start", pa.bool_()),
        pa.field("tune_simulations", pa.int64()),
        pa.field("final_time_simulations", pa.int64()),
        pa.field("simulations", pa.int64(), nullable=False),
        pa.field("status", pa.string(), nullable=False),
        pa.field("error_stage", pa.string()),
        pa.field("error", pa.string()),
        pa.field("wall_time_s", pa.float64(), nullable=False),
        pa.field("cpu_time_s", pa.float64(), nullable=False),
        pa.field("worker", pa.string(), nullable=False),
    ],
    metadata={"kafo_population.cohort_model": MODEL_VERSION},
)

# Columns that legitimately differ between two runs of the same cohort.
NONDETERMINISTIC = ("wall_time_s", "cpu_time_s", "worker")


class OutputError(Exception):
    """A bad output folder or a run that does not match it (message for the user)."""


def rows_table(rows) -> pa.Table:
    return pa.Table.from_pylist(list(rows), schema=SCHEMA)


def write_atomic(table: pa.Table, path: Path) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        pq.write_table(table, tmp)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class ResultStore:
    """The output folder of one cohort (see the module documentation)."""

    def __init__(self, out: Path, config: dict):
        self.out = Path(out)
        if self.out.exists() and not self.out.is_dir():
            raise OutputError(f"output folder {self.out} exists and is not a folder")
        try:
            self.batches = self.out / "batches"
            self.batches.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise OutputError(f"cannot create output folder {self.out}: {e}") from e
        self._check_config(config)
        self._next = 1 + max((self._seq(p) for p in self._batch_files()), default=0)

    def _check_config(self, config: dict) -> None:
        path = self.out / "run.json"
        if path.exists():
            try:
                old = json.loads(path.read_text())
            except (OSError, json.JSONDecodeError) as e:
                raise OutputError(f"{path} is unreadable ({e}); use another --out") from e
            if old != config:
                diff = sorted(k for k in set(old) | set(config) if old.get(k) != config.get(k))
                raise OutputError(
                    f"{self.out} holds a cohort run with other settings ({', '.join(diff)} "
                    "differ): resume with the same settings or use another --out"
                )
            return
        tmp = path.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(config, indent=2, sort_keys=True) + "\n")
        os.replace(tmp, path)

    @staticmethod
    def _seq(p: Path) -> int:
        return int(p.stem.split("-")[1])

    def _batch_files(self):
        return sorted(self.batches.glob("batch-*.parquet"), key=self._seq)

    def finished_rows(self) -> dict:
        """index → row of every patient already written: the first ok row, else the last
        error row."""
        rows = {}
        for p in self._batch_files():
            for r in pq.read_table(p).to_pylist():
                old = rows.get(r["index"])
                if old is None or old["status"] != "ok":
                    rows[r["index"]] = r
        return rows

    def write_batch(self, rows: list) -> Path:
        path = self.batches / f"batch-{self._next:06d}.parquet"
        write_atomic(rows_table(rows), path)
        self._next += 1
        return path

    def write_cohort(self, n: int) -> pa.Table:
        """patients.parquet: rows 0..n-1 sorted by index (all must be finished)."""
        rows = self.finished_rows()
        missing = [i for i in range(n) if i not in rows]
        if missing:
            raise OutputError(f"{len(missing)} patients have no result (first: {missing[:5]})")
        table = rows_table(rows[i] for i in range(n))
        write_atomic(table, self.out / "patients.parquet")
        return table
