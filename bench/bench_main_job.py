"""How long the README's two commands' main job takes: `scripts/run.sh` (vbvfe-fly: sim_node
and mission_node fly the default mission, config/scenarios/winch_sampling.yaml, in lockstep,
recorded), timed from the command to its exit: once with an empty numba cache of its own
(a first start on a fresh install: the kernels compile), then three times in a row on that
cache; and `vbvfe-analyze --no-reference` on each recording.  The wall times depend on what
else the machine runs: the table says how loaded it was (the 1-minute load average before
each run).

    python bench/bench_main_job.py [--out bench/results_main_job.md]
"""
import argparse
import datetime
import os
import platform
import re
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
    return wall, load, proc.stdout, proc.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(HERE, "results_main_job.md"))
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="vbvfe-main-job-")
    # a numba cache of the runs' own, empty at the first: that run is a first start
    env = dict(os.environ, NUMBA_CACHE_DIR=os.path.join(tmp, "numba-cache"))
    analyze = os.path.join(os.path.dirname(sys.executable), "vbvfe-analyze")
    try:
        first, first_load, log_out, log_err = _timed(
            ["scripts/run.sh", "--out", os.path.join(tmp, "first")], env)
        compiled = re.search(r"numba kernels compiled in ([0-9.]+) s", log_err + log_out)
        compiled = f"{float(compiled.group(1)):.1f} s" if compiled else "not reported"
        print(f"first run: {first:.1f} s (load {first_load:.2f}), compile {compiled}", flush=True)
        rows = []
        for i in range(args.repeats):
            out = os.path.join(tmp, f"run{i}")
            wall, load, stdout, _ = _timed(["scripts/run.sh", "--out", out], env)
            a_wall, a_load, _, _ = _timed([analyze, out, "--no-reference", "--out",
                                           os.path.join(tmp, f"analysis{i}")], env)
            rows.append((wall, load, a_wall, a_load))
            print(f"run {i}: main job {wall:.1f} s (load {load:.2f}), analysis {a_wall:.1f} s "
                  f"(load {a_load:.2f})", flush=True)
        # the job's two closing lines (the run, the line), not this machine's scratch path
        summary = [ln.replace(out, "OUT") for ln in stdout.strip().splitlines()[-2:]]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    walls = sorted(r[0] for r in rows)
    a_walls = sorted(r[2] for r in rows)
    lines = [
        "# The main job's wall time",
        "",
        f"`python bench/bench_main_job.py`, {datetime.date.today().isoformat()}, on "
        f"{platform.machine()}, Python {platform.python_version()}, {os.cpu_count()} cores "
        "(shared). `scripts/run.sh` from the command to its exit (the default mission, "
        "`winch_sampling`: two nodes over DDS in lockstep, recorded), on a numba cache of the "
        "runs' own, after a first run that finds it empty and compiles the kernels; then "
        "`vbvfe-analyze RECORDING --no-reference`.",
        "",
        f"First run (empty cache): {first:.1f} s, load before {first_load:.2f}; the kernels' "
        f"compilation, as the node reports it: {compiled}.",
        "",
        "| run | main job (s) | load before | analysis (s) | load before |",
        "|---|---|---|---|---|",
    ]
    lines += [f"| {i + 1} | {w:.1f} | {ld:.2f} | {aw:.1f} | {ald:.2f} |"
              for i, (w, ld, aw, ald) in enumerate(rows)]
    lines += [
        "",
        f"Median: the main job {walls[len(walls) // 2]:.1f} s, the analysis "
        f"{a_walls[len(a_walls) // 2]:.1f} s.",
        "",
        "The job's last lines (the last run):",
        "",
    ] + [f"    {ln}" for ln in summary] + [
        "",
    ]
    write_report(args.out, lines)


if __name__ == "__main__":
    main()
