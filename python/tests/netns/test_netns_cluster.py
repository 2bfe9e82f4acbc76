"""A cohort across hosts: the Dask scheduler, two workers and the client each in a network
namespace of its own (made here, addresses only inside them, joined by a bridge in a fifth
namespace), set up as docs/population.md "On a real cluster" says: `dask scheduler`,
`dask worker tcp://SCHEDULER:8786 --nthreads 1 --nworkers 1` and the client with
`--scheduler`, the kafo binary and the FMU copied to the same path on every host (a tmpfs
private to each host's mount namespace, so that no host sees another's copy). Mid-run every
process of worker w0's namespace is SIGKILLed, as a host that loses power. Needs root and
`ip` (iproute2); it fails, not skips, without them. Run by cli/tests/population.rs."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from conftest import FMU, GRID, KAFO, N, SEED, cohort_args

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from test_population import batches, deterministic, wait_for  # noqa: E402

PY = sys.executable
PREFIX = f"kafo{os.getpid() % 100000}"
SUBNET = "10.231.17"
HOSTS = {"sched": 1, "w0": 2, "w1": 3, "client": 4}


def sh(*args, check=True):
    p = subprocess.run(args, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"{' '.join(args)} failed ({p.returncode}): {p.stderr.strip()}")
    return p


def ns(host):
    return f"{PREFIX}-{host}"


def pids(host):
    p = sh("ip", "netns", "pids", ns(host), check=False)
    return [int(x) for x in p.stdout.split()] if p.returncode == 0 else []


def kill_namespace(host):
    """SIGKILL every process in the namespace (until none is left)."""
    for _ in range(50):
        live = pids(host)
        if not live:
            return
        for pid in live:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        time.sleep(0.1)
    raise AssertionError(f"processes left in {ns(host)}: {pids(host)}")


@pytest.fixture
def network():
    assert os.geteuid() == 0, "needs root (ip netns add)"
    assert shutil.which("ip"), "needs ip (iproute2)"
    hub = ns("hub")
    made = []
    try:
        for name in [hub, *(ns(h) for h in HOSTS)]:
            sh("ip", "netns", "add", name)
            made.append(name)
            sh("ip", "-n", name, "link", "set", "lo", "up")
        sh("ip", "-n", hub, "link", "add", "br0", "type", "bridge")
        sh("ip", "-n", hub, "link", "set", "br0", "up")
        for h, last in HOSTS.items():
            # Made in the hub, one end moved into the host as eth0.
            sh("ip", "-n", hub, "link", "add", f"v-{h}", "type", "veth", "peer", "name", "eth0",
               "netns", ns(h))
            sh("ip", "-n", hub, "link", "set", f"v-{h}", "master", "br0", "up")
            sh("ip", "-n", ns(h), "addr", "add", f"{SUBNET}.{last}/24", "dev", "eth0")
            sh("ip", "-n", ns(h), "link", "set", "eth0", "up")
        yield {h: f"{SUBNET}.{last}" for h, last in HOSTS.items()}
    finally:
        for h in HOSTS:
            if ns(h) in made:
                try:
                    kill_namespace(h)
                except AssertionError:
                    pass
        for name in reversed(made):
            sh("ip", "netns", "del", name, check=False)
        left = [n for n in sh("ip", "netns", "list", check=False).stdout.split() if n.startswith(PREFIX)]
        assert not left, f"namespaces left: {left}"


def on_host(host, script, log, mount):
    """`script` (sh) on `host`: in its network namespace, with a private tmpfs at `mount`
    holding that host's copy of kafo and the FMU."""
    setup = (f"mount -t tmpfs kafo {mount} && cp {KAFO} {mount}/kafo && "
             f"cp {FMU} {mount}/KafoOrthosis.fmu && exec {script}")
    return subprocess.Popen(["ip", "netns", "exec", ns(host), "sh", "-c", setup], stdout=log,
                            stderr=subprocess.STDOUT, env=dict(os.environ, PYTHONUNBUFFERED="1"),
                            text=True)


def test_cohort_across_network_namespaces_with_a_host_killed(network, reference, tmp_path):
    mount = tmp_path / "opt-kafo"  # the same path on every host, a different tmpfs on each
    mount.mkdir()
    logs = tmp_path / "logs"
    logs.mkdir()
    out = tmp_path / "cohort"
    sched = f"tcp://{network['sched']}:8786"
    procs = {}
    files = {}

    def start(host, script):
        files[host] = open(logs / f"{host}.log", "w")
        procs[host] = on_host(host, script, files[host], mount)

    def log(host):
        return (logs / f"{host}.log").read_text()

    try:
        start("sched", f"{PY} -m dask scheduler --host {network['sched']} --no-dashboard")
        wait_for(lambda: "Scheduler at:" in log("sched"), 60, "the scheduler")
        for w in ("w0", "w1"):
            start(w, f"{PY} -m dask worker {sched} --nthreads 1 --nworkers 1 --name {w} "
                     f"--host {network[w]} --no-dashboard")
        wait_for(lambda: all("Registered to:" in log(w) for w in ("w0", "w1")), 90, "two workers")
        # The tmpfs copies are private to each host: the test's own namespace sees none.
        assert not any(mount.iterdir())
        n = N + 3
        start("client", f"{PY} -m kafo_population " + " ".join(
            cohort_args(out, "--scheduler", sched, "--batch-size", "1", n=n))
            + f" --kafo {mount}/kafo --fmu {mount}/KafoOrthosis.fmu --no-progress")

        def kafo_on_w0():
            for pid in pids("w0"):
                try:
                    cmd = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
                except OSError:
                    continue
                if cmd[0] == f"{mount}/kafo".encode():
                    return cmd
            return None

        wait_for(lambda: len(batches(out)) >= 1, 180, "a batch")
        wait_for(lambda: kafo_on_w0() is not None, 180, "a patient on w0")
        cmd = kafo_on_w0()
        patient_file = cmd[cmd.index(b"--patient") + 1].decode()
        try:
            lost = json.loads(Path(patient_file).read_text())["name"]
        except (OSError, ValueError):
            lost = None  # finished in between; the kill then hits w0's next patient or none
        kill_namespace("w0")
        assert procs["client"].wait(timeout=600) == 0, log("client")
    finally:
        for h in ("client", "w1", "w0", "sched"):
            if h in procs and procs[h].poll() is None:
                kill_namespace(h)
                procs[h].wait()
        for f in files.values():
            f.close()
    text = log("client")
    assert f"{n} patients ({n} computed, 0 resumed, 0 errors)" in text, text
    assert f"on scheduler {sched} (2 workers)" in text, text
    table = pq.read_table(out / "patients.parquet")
    idx = sorted(r["index"] for b in batches(out) for r in pq.read_table(b).to_pylist())
    assert idx == list(range(n)), "every patient exactly once over all batches"
    assert table.column("index").to_pylist() == list(range(n))
    # The single-host run of the same seed gives the same rows.
    assert deterministic(table).slice(0, N).equals(deterministic(reference))
    rows = table.to_pylist()
    # w0 ran kafo from its own copy (seen above in its namespace); under load it may be
    # killed before it finished a patient, so only w1 need appear in the rows.
    workers = {r["worker"] for r in rows}
    assert "w1" in workers and workers <= {"w0", "w1"}, workers
    assert lost is not None, "w0 was killed between two patients (no patient lost mid-run)"
    row = next(r for r in rows if r["name"] == lost)
    assert row["worker"] == "w1" and row["status"] == "ok", row
