"""A Dask scheduler and workers as separate OS processes on 127.0.0.1: the same path as a
real cluster (`dask scheduler` on one host, `dask worker tcp://HOST:8786` on others), used by
the scaling measurement and the tests."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path


class ProcessCluster:
    """`dask scheduler` plus `workers` × `dask worker --nthreads 1 --no-nanny`.

    Without a nanny a killed worker process stays dead, as a crashed host would; the
    scheduler then re-runs its tasks elsewhere.
    """

    def __init__(self, workers: int, log_dir: Path | None = None, start_timeout: float = 60.0):
        self._tmp = tempfile.TemporaryDirectory(prefix="kafo-dask-")
        self.log_dir = Path(log_dir or self._tmp.name)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.scheduler_file = Path(self._tmp.name) / "scheduler.json"
        self.scheduler = self._spawn(
            "scheduler",
            ["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
             "--scheduler-file", str(self.scheduler_file)],
        )
        deadline = time.monotonic() + start_timeout
        while not self.scheduler_file.exists():
            if self.scheduler.poll() is not None or time.monotonic() > deadline:
                self.close()
                raise RuntimeError(f"dask scheduler did not start (log: {self.log_dir / 'scheduler.log'})")
            time.sleep(0.1)
        # The file is written in one go, but be tolerant of a partial read.
        while True:
            try:
                self.address = json.loads(self.scheduler_file.read_text())["address"]
                break
            except (json.JSONDecodeError, KeyError):
                time.sleep(0.1)
        self.workers = [self.add_worker(f"w{i}") for i in range(workers)]
        self.wait_for_workers(workers, start_timeout)

    def _spawn(self, name: str, args: list) -> subprocess.Popen:
        log = open(self.log_dir / f"{name}.log", "wb")
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        return subprocess.Popen([sys.executable, "-m", "dask", *args], stdout=log,
                                stderr=subprocess.STDOUT, env=env, start_new_session=True)

    def add_worker(self, name: str) -> subprocess.Popen:
        return self._spawn(
            f"worker-{name}",
            ["worker", self.address, "--name", name, "--nthreads", "1", "--no-nanny",
             "--host", "127.0.0.1", "--no-dashboard", "--death-timeout", "60"],
        )

    def wait_for_workers(self, n: int, timeout: float) -> None:
        from distributed import Client

        with Client(self.address, timeout="20s") as c:
            c.wait_for_workers(n, timeout=timeout)

    def kill_worker(self, i: int) -> int:
        """SIGKILL worker i (no clean shutdown: the scheduler sees a lost connection)."""
        p = self.workers[i]
        os.kill(p.pid, signal.SIGKILL)
        p.wait()
        return p.pid

    def close(self) -> None:
        procs = [*getattr(self, "workers", []), self.scheduler]
        for p in procs:
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        self._tmp.cleanup()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
