"""How long the README's two commands' main job takes: `scripts/run.sh` (vbvfe-fly: sim_node
and mission_node fly config/scenarios/drone_lowering.yaml in lockstep, recorded), timed from
the command to its exit, three times in a row, after one untimed run that fills the numba
cache; and `vbvfe-analyze --no-reference` on its recording.  The wall times depend on what
else the machine runs: the table says how loaded it was (the 1-minute load average before
each run).

    python bench/bench_main_job.py [--out bench/results_main_job.md]
"""
import argparse
import datetime
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)

from common import write_report  # noqa: E402


def _timed(cmd, env):
    load = os.getloadavg()[0]
    w0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - w0
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed (rc {proc.returncode}):\n{proc.stderr}")
    return wall, load, proc.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(HERE, "results_main_job.md"))
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    env = dict(os.environ)
    tmp = tempfile.mkdtemp(prefix="vbvfe-main-job-")
    analyze = os.path.join(os.path.dirname(sys.executable), "vbvfe-analyze")
    try:
        _timed(["scripts/run.sh", "--out", os.path.join(tmp, "warm")], env)   # fills the cache
        rows = []
        for i in range(args.repeats):
            out = os.path.join(tmp, f"run{i}")
            wall, load, stdout = _timed(["scripts/run.sh", "--out", out], env)
            a_wall, a_load, _ = _timed([analyze, out, "--no-reference", "--out",
                                        os.path.join(tmp, f"analysis{i}")], env)
            rows.append((wall, load, a_wall, a_load))
            print(f"run {i}: main job {wall:.1f} s (load {load:.2f}), analysis {a_wall:.1f} s "
                  f"(load {a_load:.2f})", flush=True)
        summary = stdout.strip().splitlines()[-1] if stdout.strip() else ""
        summary = summary.replace(out, "OUT")            # not this machine's scratch path
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    walls = sorted(r[0] for r in rows)
    a_walls = sorted(r[2] for r in rows)
    lines = [
        "# The main job's wall time",
        "",
        f"`python bench/bench_main_job.py`, {datetime.date.today().isoformat()}, on "
        f"{platform.machine()}, Python {platform.python_version()}, {os.cpu_count()} cores "
        "(shared). `scripts/run.sh` from the command to its exit (the default scene, 41 s "
        "simulated, two nodes over DDS in lockstep, recorded), after one untimed run that "
        "fills the numba cache; then `vbvfe-analyze RECORDING --no-reference`.",
        "",
        "| run | main job (s) | load before | analysis (s) | load before |",
        "|---|---|---|---|---|",
    ]
    lines += [f"| {i + 1} | {w:.1f} | {ld:.2f} | {aw:.1f} | {ald:.2f} |"
              for i, (w, ld, aw, ald) in enumerate(rows)]
    lines += [
        "",
        f"Median: the main job {walls[len(walls) // 2]:.1f} s, the analysis "
        f"{a_walls[len(a_walls) // 2]:.1f} s. A first run on a fresh install also compiles "
        "the kernels (the node says so and how long it took).",
        "",
        f"The job's last line: `{summary}`",
        "",
    ]
    write_report(args.out, lines)


if __name__ == "__main__":
    main()
