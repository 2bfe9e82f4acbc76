"""Shared fixtures: the kafo binary and FMU under test (KAFO_BIN, KAFO_FMU from
cli/tests/population.rs; else the repository's target/release/kafo and
fmu-out/KafoOrthosis.fmu), and one serial reference run of the test cohort."""

import os
import subprocess
import sys
from pathlib import Path

import pyarrow.parquet as pq
import pytest

ROOT = Path(__file__).resolve().parents[2]
KAFO = Path(os.environ.get("KAFO_BIN", ROOT / "target/release/kafo"))
FMU = Path(os.environ.get("KAFO_FMU", ROOT / "fmu-out/KafoOrthosis.fmu"))

# The test cohort: the three presets and three sampled patients, on a 3 × 3 tuning grid
# (a test-only speed choice; the default is the paper's 13 × 13).
SEED = 7
N = 5
GRID = "3"


def kafo_population(*args, check=True, **kw):
    """Runs `python -m kafo_population ARGS` with the binary and FMU under test."""
    cmd = [sys.executable, "-m", "kafo_population", *args]
    if args and args[0] in ("run", "scaling"):
        cmd += ["--kafo", str(KAFO), "--fmu", str(FMU), "--no-progress"]
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if check and p.returncode != 0:
        raise AssertionError(f"{cmd} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    return p


def cohort_args(out, *extra, n=N):
    return ["run", "--patients", str(n), "--seed", str(SEED), "--grid", GRID, "--out", str(out), *extra]


@pytest.fixture(scope="session", autouse=True)
def built():
    assert KAFO.is_file(), f"{KAFO} not built (cargo build --release --workspace)"
    assert FMU.is_file(), f"{FMU} not built (kafo build)"


@pytest.fixture(scope="session")
def reference(tmp_path_factory):
    """The test cohort run serially, in this process's order, without Dask."""
    out = tmp_path_factory.mktemp("serial")
    kafo_population(*cohort_args(out, "--serial"))
    return pq.read_table(out / "patients.parquet")
