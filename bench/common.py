"""What the benchmark scripts share: the paper's model I line, the results writer, the
package at a base revision and the interleaved timing of a step."""
import os
import sys
import time

import numpy as np

#: model I (fluorocarbon line, L = 10 m): the paper's flexible pendulum, an elastic beam that
#: pushes when compressed (a tether's default is a line that goes slack)
MODEL_ONE_LINE = dict(length=10.0, diameter=1e-3, density=1780.0, youngs_modulus=1.3e9,
                      compression=True)


def write_report(path, lines):
    """Write a results table (Markdown lines) and echo it."""
    text = "\n".join(lines)
    with open(path, "w") as f:
        f.write(text)
    print(text)


#: the last revision before the spatial model's kernels (the planar kernels' benches compare
#: against it: bench_dimension.py, bench_dimension_step.py)
PLANAR_BASE = "3be7129"


def base_package(rev=PLANAR_BASE):
    """The package at the git revision rev, importable beside this one as vbvfe_ros_base (its
    modules import each other relatively): `base_package().model` is its model."""
    import importlib
    import subprocess
    import tempfile
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    out = tempfile.mkdtemp(prefix="vbvfe-base-")
    tar = subprocess.run(["git", "-C", root, "archive", rev, "vbvfe_ros"], check=True,
                         capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", out], input=tar, check=True)
    os.rename(os.path.join(out, "vbvfe_ros"), os.path.join(out, "vbvfe_ros_base"))
    sys.path.insert(0, out)
    return importlib.import_module("vbvfe_ros_base")


def step_time(t, duration):
    """Process CPU µs per step of a run of `duration` (samples at 100 Hz) of tether t."""
    n0 = t.steps_taken
    c0 = time.process_time()
    t.advance(t.t + np.arange(1, int(round(duration * 100)) + 1) / 100.0)
    c1 = time.process_time()
    assert t.status == "ok"
    return 1e6 * (c1 - c0) / (t.steps_taken - n0)


def interleaved_step_times(variants, repeats, duration):
    """{name: µs per step of each repeat} of the variants (name -> a function that builds a
    fresh tether), each compiled and warm first, interleaved within each repeat and the
    order turned every repeat (so a slow spell of a shared machine falls on all of them)."""
    names = list(variants)
    for make in variants.values():
        step_time(make(), 0.01)
    times = {n: [] for n in names}
    for rep in range(repeats):
        for n in (names if rep % 2 == 0 else names[::-1]):
            times[n].append(step_time(variants[n](), duration))
    return {n: np.array(v) for n, v in times.items()}


def median_range(a):
    """'median (25th–75th percentile)' of a."""
    q1, q2, q3 = np.percentile(a, [25, 50, 75])
    return f"{q2:.3f} ({q1:.3f}–{q3:.3f})"
