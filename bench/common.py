"""What the benchmark scripts share: the paper's model I line, the results writer and the
package at a base revision."""
import os
import sys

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
