"""CPU seconds of each kafo call of a cohort patient (docs/population.md, "Scaling"):
`kafo tune` with the branch-and-bound grid and with --exhaustive-grid (asserting the same
gains and J), then `kafo final-time`, one thread each, for patients 0..N-1 of a seed.

    .venv/bin/python tools/patient-cpu.py [N [SEED]]     (default 6 patients, seed 11)
"""

import json
import os
import resource
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from kafo_population.cohort import sample_patient  # noqa: E402

KAFO = str(ROOT / "target/release/kafo")
FMU = str(ROOT / "fmu-out/KafoOrthosis.fmu")
ENV = dict(os.environ, RAYON_NUM_THREADS="1")


def cpu(args):
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run([KAFO, *args], capture_output=True, text=True, env=ENV, check=True).stdout
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime, json.loads(out)


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 6
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 11
    total = {"tune": 0.0, "tune --exhaustive-grid": 0.0, "final-time": 0.0}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(n):
            p = sample_patient(seed, i)
            path = os.path.join(tmp, f"p{i}.json")
            with open(path, "w") as f:
                json.dump(p.patient_json(), f)
            common = ["--patient", path, *p.body_args(), "--fmu", FMU, "--json"]
            cb, b = cpu(["tune", *common])
            ce, e = cpu(["tune", "--exhaustive-grid", *common])
            assert (b["kp"], b["ki"], b["cost"]) == (e["kp"], e["ki"], e["cost"]), (b, e)
            cf, f = cpu(["final-time", "--kp", repr(b["kp"]), "--ki", repr(b["ki"]), *common])
            for k, c in zip(total, (cb, ce, cf)):
                total[k] += c
            print(f"{p.name}: tune {cb:.2f} s ({b['simulations']} simulations, {b['grid_skipped']} grid "
                  f"points skipped), exhaustive {ce:.2f} s ({e['simulations']}), final-time {cf:.2f} s "
                  f"({f['simulations']})", flush=True)
    print("mean CPU s: " + ", ".join(f"{k} {v / n:.2f}" for k, v in total.items())
          + f"; load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
