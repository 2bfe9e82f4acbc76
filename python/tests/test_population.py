"""kafo_population end to end: the cohort model, the Parquet schema, determinism across
serial / LocalCluster / separate-process clusters, resumption after a killed client, a
killed worker, error rows and bad arguments."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from conftest import FMU, GRID, KAFO, N, SEED, cohort_args, kafo_population
from kafo_population.cohort import AIS_C_WEAKNESS, D_AIS_C, F_MAX, sample_body, sample_patient
from kafo_population.localproc import ProcessCluster
from kafo_population.report import PLOTS
from kafo_population.store import NONDETERMINISTIC, SCHEMA

PY = sys.executable


def deterministic(table):
    return table.drop_columns(list(NONDETERMINISTIC))


def batches(out):
    return sorted((Path(out) / "batches").glob("batch-*.parquet"))


def wait_for(cond, timeout, what):
    deadline = time.monotonic() + timeout
    while not cond():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.2)


# --- the cohort model (no simulation) -------------------------------------------------


def test_patients_are_a_function_of_seed_and_index():
    a = [sample_patient(3, i) for i in range(50)]
    # Another order, another process state: the same patients.
    b = [sample_patient(3, i) for i in reversed(range(50))][::-1]
    assert a == b
    assert sample_patient(3, 10) != sample_patient(4, 10)
    # The paper's patients are the fixed members 0-2 of every cohort.
    for seed in (0, 1, 99):
        for i, (name, beta) in enumerate((("low", 0.1), ("fair", 0.5), ("high", 0.9))):
            p = sample_patient(seed, i)
            assert (p.preset, p.beta, p.weakness, p.body_mass) == (name, beta, AIS_C_WEAKNESS, 57.75)
            # Winter's subject: no height, no body options on the kafo command line.
            assert p.height is None and p.body_args() == []
            assert p.orthosis_max_torque == (100.0, 100.0, 100.0)


def test_cohort_distributions_match_the_documented_model():
    ps = [sample_patient(11, i) for i in range(3, 4003)]
    n = len(ps)
    share = {g: sum(p.ais_grade == g for p in ps) / n for g in "BCD"}
    # Binomial SD at n = 4000 is ≤ 0.008: 4 SD.
    for g, expected in (("B", 0.2), ("C", 0.5), ("D", 0.3)):
        assert abs(share[g] - expected) < 0.032, share
    for p in ps:
        assert all(0.0 <= w <= 1.0 for w in p.weakness)
        assert 1.45 <= p.height <= 2.05
        # mass = BMI·h² with BMI in [17, 35] (mass rounded to 0.1 kg).
        assert 17.0 - 0.05 / p.height**2 <= p.bmi <= 35.0 + 0.05 / p.height**2
        assert p.body_args() == ["--height", repr(p.height), "--body-mass", repr(p.body_mass)]
        assert 0.05 <= p.beta <= 0.95
        assert p.orthosis_max_torque[0] == p.orthosis_max_torque[2] == 100.0
        assert p.orthosis_max_torque[1] in (60.0, 80.0, 100.0)
    # Grade C's median weakness vector is the paper's AIS C vector (lognormal median);
    # the sample median of 2000 is within a few per cent of it.
    cs = [p for p in ps if p.ais_grade == "C"]
    for j, ref in enumerate(AIS_C_WEAKNESS):
        med = sorted(p.weakness[j] for p in cs)[len(cs) // 2]
        assert abs(med - ref) <= 0.06 * ref, (j, med, ref)
    # Weaker grades have larger disability and larger β on average.
    mean = lambda g, f: sum(f(p) for p in ps if p.ais_grade == g) / sum(p.ais_grade == g for p in ps)  # noqa: E731
    assert mean("B", lambda p: p.beta) > mean("C", lambda p: p.beta) > mean("D", lambda p: p.beta)
    # Height N(1.70, 0.09) and BMI N(24, 3.5), little clipped: sample means within 4 SE
    # (SE 0.0014 m, 0.055), SDs within 5 %; mass = BMI·h² has mean ≈ 24·(1.70² + 0.09²).
    hs = [p.height for p in ps]
    bmis = [p.bmi for p in ps]
    mean_sd = lambda xs: (sum(xs) / n, (sum(x * x for x in xs) / n - (sum(xs) / n) ** 2) ** 0.5)  # noqa: E731
    (mh, sh), (mb, sb) = mean_sd(hs), mean_sd(bmis)
    assert abs(mh - 1.70) < 0.006 and abs(sh - 0.09) < 0.0045, (mh, sh)
    assert abs(mb - 24.0) < 0.25 and abs(sb - 3.5) < 0.2, (mb, sb)
    masses = [p.body_mass for p in ps]
    assert abs(sum(masses) / n - 24.0 * (1.70**2 + 0.09**2)) < 1.5, sum(masses) / n
    # Taller patients are heavier (mass ∝ h² at a BMI independent of h).
    corr = sum((h - mh) * (m - sum(masses) / n) for h, m in zip(hs, masses)) / n
    corr /= sh * mean_sd(masses)[1]
    assert 0.3 < corr < 0.7, corr


def test_body_sampling_is_the_stated_distribution():
    import random

    # The clip bounds are reached and respected, the draws are the module's two normals.
    bodies = [sample_body(random.Random(f"body:{k}")) for k in range(20000)]
    hs = [h for h, _ in bodies]
    bmis = [b for _, b in bodies]
    assert min(hs) >= 1.45 and max(hs) <= 2.05 and min(bmis) >= 17.0 and max(bmis) <= 35.0
    # P(h < 1.45) = Φ(−2.78) ≈ 0.27 %, P(BMI > 35) = Φ(−3.14) ≈ 0.08 %: the clipped
    # shares match within a few SE.
    assert abs(sum(h == 1.45 for h in hs) / 20000 - 0.0027) < 0.0015
    assert abs(sum(b == 35.0 for b in bmis) / 20000 - 0.00084) < 0.0008
    # Heights are in mm.
    assert all(abs(h * 1000 - round(h * 1000)) < 1e-6 for h in hs)
    # The disability index is the F_max-weighted loss; β = 0.5 at the AIS C patient's.
    assert abs(D_AIS_C - (1 - sum(f * w for f, w in zip(F_MAX, AIS_C_WEAKNESS)) / sum(F_MAX))) < 1e-15


# --- runs -----------------------------------------------------------------------------


def test_parquet_schema_summary_and_plots(reference, tmp_path):
    assert reference.schema.equals(SCHEMA, check_metadata=False)
    rows = reference.to_pylist()
    assert [r["index"] for r in rows] == list(range(N))
    for r in rows:
        assert r["status"] == "ok", r
        assert r["kp"] > 0 and r["ki"] >= 0
        assert abs(r["cost"] - (r["cost_muscle"] + r["cost_tracking"])) <= 1e-12 * max(1.0, r["cost"])
        assert 0.0 <= r["orthosis_share"] <= 1.0
        assert r["peak_orthosis_knee_torque"] <= r["orthosis_max_torque_knee"] + 1e-9
        assert r["final_time_mise"] < 0.01 and 0.1 <= r["final_time"] <= 10.0
        assert r["simulations"] == r["tune_simulations"] + r["final_time_simulations"] > 0
        assert r["tune_grid"] == int(GRID)
        assert r["wall_time_s"] > 0 and r["cpu_time_s"] > 0 and r["worker"]
    # The paper's β ordering (SPEC §8): the high-disability preset gets lower k_p and a
    # longer final time than the low-disability one, and more orthosis share.
    low, _, high = rows[:3]
    assert high["kp"] < low["kp"] and high["final_time"] > low["final_time"]


def test_localcluster_gives_the_serial_rows(reference, tmp_path):
    out = tmp_path / "local"
    p = kafo_population(*cohort_args(out, "--workers", "2"))
    assert "LocalCluster with 2 workers" in p.stdout
    table = pq.read_table(out / "patients.parquet")
    assert deterministic(table).equals(deterministic(reference))
    for f in ("summary.md", *(f"plots/{p}" for p in PLOTS)):
        assert (out / f).stat().st_size > 0, f
    summary = (out / "summary.md").read_text()
    assert f"{N} patients, seed {SEED}" in summary and "| low | 0.1 |" in summary


def test_resume_after_the_client_is_killed(reference, tmp_path):
    out = tmp_path / "resume"
    args = [PY, "-m", "kafo_population", *cohort_args(out, "--serial", "--batch-size", "1"),
            "--kafo", str(KAFO), "--fmu", str(FMU), "--no-progress"]
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        wait_for(lambda: len(batches(out)) >= 2, 120, "two batches")
    finally:
        proc.kill()
        proc.wait()
    before = {r["index"]: r for b in batches(out) for r in pq.read_table(b).to_pylist()}
    assert 2 <= len(before) < N
    # No partial file is left as a batch (written to a temporary name, then renamed).
    assert all(pq.read_table(b).num_rows == 1 for b in batches(out))
    p = kafo_population(*cohort_args(out, "--serial", "--batch-size", "1"))
    assert f"resuming: {len(before)} of {N} patients" in p.stdout
    table = pq.read_table(out / "patients.parquet")
    assert table.column("index").to_pylist() == list(range(N))
    assert deterministic(table).equals(deterministic(reference))
    # The finished patients were not run again: their rows, wall time included, are the old ones.
    for r in table.to_pylist():
        if r["index"] in before:
            assert r == before[r["index"]]
    # A second resume has nothing to do; another seed in the same folder is refused.
    p = kafo_population(*cohort_args(out, "--serial"))
    assert f"resuming: {N} of {N}" in p.stdout
    p = kafo_population("run", "--patients", "2", "--seed", "8", "--grid", GRID, "--out", str(out), check=False)
    assert p.returncode != 0 and "other settings (seed differ)" in p.stderr


def test_scheduler_and_workers_as_processes_with_a_killed_worker(reference, tmp_path):
    """A scheduler and two `dask worker --nthreads 1` processes on 127.0.0.1, as on a real
    cluster; once a patient is written, worker w0 is SIGKILLed right after it takes a new
    patient. Dask re-runs that patient on w1; the output is complete, without duplicates,
    and has the serial rows."""
    from distributed import Client

    out = tmp_path / "cluster"
    # More patients than the reference, so that w0 still has patients to take after the
    # first one is written (the first N rows are compared with the reference).
    n = N + 3
    with ProcessCluster(2, log_dir=tmp_path / "logs") as cluster, Client(cluster.address) as c:
        w0 = next(a for a, w in c.scheduler_info()["workers"].items() if w["name"] == "w0")
        args = [PY, "-m", "kafo_population", *cohort_args(out, "--scheduler", cluster.address,
                                                          "--batch-size", "1", n=n),
                "--kafo", str(KAFO), "--fmu", str(FMU), "--no-progress"]
        proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            wait_for(lambda: len(batches(out)) >= 1, 120, "a batch")
            # Kill w0 just after it takes a new patient: a patient runs ≥ 0.5 s, so it cannot
            # finish before the kill and is lost mid-run.
            running = lambda: set(c.processing(workers=[w0]).get(w0, ()))  # noqa: E731
            old = running()
            deadline = time.monotonic() + 120
            while not (running() - old):
                assert time.monotonic() < deadline, "w0 took no new patient"
                time.sleep(0.02)
            lost = running() - old
            cluster.kill_worker(0)
            stdout, stderr = proc.communicate(timeout=240)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        assert proc.returncode == 0, stdout + stderr
    table = pq.read_table(out / "patients.parquet")
    idx = [r["index"] for b in batches(out) for r in pq.read_table(b).to_pylist()]
    assert sorted(idx) == list(range(n)), "every patient exactly once over all batches"
    assert deterministic(table).slice(0, N).equals(deterministic(reference))
    lost_rows = [r for r in table.to_pylist() if f"patient-{SEED}-{r['index']}" in lost]
    assert lost_rows and all(r["worker"] == "w1" for r in lost_rows), (lost, lost_rows)


def test_failing_patients_become_error_rows(tmp_path):
    # 1. An infeasible final time: with a 1e-4 rad² threshold the high-disability preset's
    #    soft tuned gains never track well enough up to 10 s; the tuning's numbers stay.
    out = tmp_path / "strict"
    kafo_population("run", "--patients", "3", "--seed", str(SEED), "--grid", GRID, "--serial",
                    "--threshold", "1e-4", "--out", str(out))
    rows = pq.read_table(out / "patients.parquet").to_pylist()
    assert rows[0]["status"] == "ok" and rows[0]["final_time_mise"] < 1e-4
    high = rows[2]
    assert high["status"] == "error" and high["error_stage"] == "final-time", high
    assert "no final time" in high["error"] and high["final_time"] is None
    assert high["kp"] > 0 and high["simulations"] == high["tune_simulations"]
    assert "Errors (1" in (out / "summary.md").read_text()



def fake_kafo(path, actions):
    """A kafo that misbehaves for chosen patients of cohort SEED (index → "crash": dies of
    SIGSEGV, "kill-worker": SIGKILLs the Dask worker that started it, "hang": sleeps,
    "garbage": prints no JSON) and is the real binary otherwise."""
    cases = "".join(
        f"        *'\"s{SEED}-p{i}\"'*|*'\"s{SEED}-p{i} ('*) {ACTIONS[a]};;\n" for i, a in actions.items()
    )
    path.write_text(
        "#!/bin/sh\n"
        "for a in \"$@\"; do case \"$a\" in *.json)\n"
        "    case \"$(cat \"$a\")\" in\n" + cases + "    esac;; esac; done\n"
        f"exec {KAFO} \"$@\"\n"
    )
    path.chmod(0o755)
    return path


ACTIONS = {
    "crash": "kill -SEGV $$",
    "kill-worker": "kill -KILL $PPID; sleep 30",
    "hang": "exec sleep 60",
    "garbage": "echo 'Segmentation fault (core dumped)'; exit 0",
}


def test_failing_tasks_become_error_rows_and_are_retried(reference, tmp_path):
    """Each failure kind is one patient's error row and the cohort completes: a kafo crash
    (SIGSEGV), a hang (--timeout), output that is no JSON, and a task that kills its Dask
    worker every time (KilledWorker after the scheduler's allowed failures, 1 here). A
    resume with --retry-errors runs exactly those four again (with a kafo that works) and
    keeps the ok row."""
    kafo = fake_kafo(tmp_path / "kafo", {1: "kill-worker", 2: "hang", 3: "garbage", 4: "crash"})
    out = tmp_path / "faults"
    env = dict(os.environ, DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES="1",
               # One task on a worker at a time: only the task that kills it is suspected.
               DASK_DISTRIBUTED__SCHEDULER__WORKER_SATURATION="1.0")
    # One worker with a nanny (LocalCluster), which restarts it after each kill.
    p = subprocess.run([PY, "-m", "kafo_population", *cohort_args(out, "--workers", "1", "--timeout", "20"),
                        "--kafo", str(kafo), "--fmu", str(FMU), "--no-progress"],
                       capture_output=True, text=True, env=env, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "5 patients (5 computed, 0 resumed, 4 errors)" in p.stdout, p.stdout
    rows = pq.read_table(out / "patients.parquet").to_pylist()
    assert [r["status"] for r in rows] == ["ok", "error", "error", "error", "error"]
    assert deterministic(pq.read_table(out / "patients.parquet")).slice(0, 1).equals(
        deterministic(reference).slice(0, 1))
    stage = {r["index"]: (r["error_stage"], r["error"]) for r in rows[1:]}
    assert stage[1][0] == "cluster" and "KilledWorker" in stage[1][1], stage[1]
    assert stage[2] == ("tune", "kafo tune timed out after 20 s"), stage[2]
    assert stage[3][0] == "tune" and "printed no JSON object" in stage[3][1], stage[3]
    assert stage[4][0] == "tune" and "killed by signal SIGSEGV" in stage[4][1], stage[4]
    for r in rows[1:]:
        assert r["kp"] is None and r["final_time"] is None and r["simulations"] == 0, r
    first = rows[0]

    # Resuming without --retry-errors keeps the error rows and runs nothing.
    p = kafo_population(*cohort_args(out, "--serial"))
    assert "resuming: 5 of 5 patients" in p.stdout, p.stdout
    assert sum(pq.read_table(b).num_rows for b in batches(out)) == N
    # With it, the four error rows (and only they) run again.
    p = kafo_population(*cohort_args(out, "--workers", "1", "--retry-errors"))
    assert "resuming: 1 of 5 patients already in" in p.stdout and "4 to run (4 error rows again)" in p.stdout, p.stdout
    table = pq.read_table(out / "patients.parquet")
    assert table.column("index").to_pylist() == list(range(N))
    assert deterministic(table).equals(deterministic(reference))
    assert table.to_pylist()[0] == first, "the ok row was kept, not run again"
    idx = sorted(r["index"] for b in batches(out) for r in pq.read_table(b).to_pylist())
    assert idx == [0, 1, 1, 2, 2, 3, 3, 4, 4], idx
    # A second retry has nothing to do.
    p = kafo_population(*cohort_args(out, "--serial", "--retry-errors"))
    assert "resuming: 5 of 5 patients" in p.stdout and "0 to run" in p.stdout, p.stdout


def test_bad_arguments_fail_with_a_message(tmp_path):
    a_file = tmp_path / "a-file"
    a_file.write_text("x")
    cases = [
        (["run", "--patients", "0", "--out", str(tmp_path / "o")], "--patients: needs an integer ≥ 1"),
        (["run", "--patients", "-3", "--out", str(tmp_path / "o")], "--patients"),
        (["run", "--patients", "2", "--out", str(a_file)], "is not a folder"),
        (["run", "--patients", "2", "--out", str(tmp_path / "o"), "--scheduler", "tcp://127.0.0.1:9",
          "--connect-timeout", "2"], "cannot reach the Dask scheduler tcp://127.0.0.1:9"),
        (["run", "--patients", "2", "--out", str(tmp_path / "o"), "--grid", "1"], "--grid"),
    ]
    for args, needle in cases:
        p = kafo_population(*args, check=False, timeout=120)
        assert p.returncode != 0, args
        assert needle in p.stderr, (args, p.stderr)
    p = subprocess.run([PY, "-m", "kafo_population", "run", "--patients", "2", "--out", str(tmp_path / "o"),
                        "--kafo", "/no/such/kafo", "--fmu", str(FMU)], capture_output=True, text=True)
    assert p.returncode != 0 and "/no/such/kafo is missing" in p.stderr


def test_scaling_command(tmp_path):
    out = tmp_path / "scaling"
    p = kafo_population("scaling", "--patients", "3", "--seed", str(SEED), "--grid", GRID,
                        "--workers", "1,2", "--out", str(out), timeout=300)
    text = (out / "scaling.md").read_text()
    assert "| 1 | 3 |" in text and "| 2 | 3 |" in text and "Projection for 10000" in text, p.stdout
