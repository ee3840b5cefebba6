"""The kernels' on-disk cache after their sources change in place.

numba keys a function's cache on its own file's source, but a cached kernel holds the code of
every kernel it calls, from any file: after a callee in another file changes (an editable
install after a pull), its callers must not keep running the old callee.  A copy of the
package is compiled, a callee edited, and the caller run again in a fresh process, as a user's
next start would."""
import json
import os
import shutil
import subprocess
import sys

import vbvfe_ros

PROBE = r"""
import json, sys
sys.path.insert(0, sys.argv[1])
import numpy as np
from vbvfe_ros.model import kernels
from vbvfe_ros.model.kernels import _layout as L, _rhs
assert kernels.__file__.startswith(sys.argv[1]), kernels.__file__
q = np.zeros((4, 2)); v = np.zeros((4, 2))
P = np.zeros(L.NP_FLOAT); W = np.zeros(L.NW)
tr_t = np.array([0.0, 1.0]); tr_c = np.zeros((1, 4, 2)); tr_c[0, 0] = (1.5, -2.0)
_rhs._top_rows(0.25, q, v, P, W, tr_t, tr_c)     # _top_rows (_rhs) calls _top_motion (_inputs)
st = _rhs._top_rows.stats
print(json.dumps(dict(top=q[0].tolist(), hits=sum(st.cache_hits.values()),
                      misses=sum(st.cache_misses.values()), dropped=kernels.CACHE_DROPPED)))
"""

ORIGINAL = "out[off + c] = a0 + tau * (a1 + tau * (a2 + tau * a3))"
EDITED = "out[off + c] = 2.0 * a0 + tau * (a1 + tau * (a2 + tau * a3))"


def _probe(root):
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}
    out = subprocess.run([sys.executable, "-c", PROBE, str(root)], capture_output=True,
                         text=True, timeout=600, env=env)
    assert out.returncode == 0, out.stderr[-3000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_a_callee_edited_in_another_file_reaches_its_cached_caller(tmp_path):
    src = os.path.dirname(os.path.abspath(vbvfe_ros.__file__))
    shutil.copytree(src, tmp_path / "vbvfe_ros",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    inputs = tmp_path / "vbvfe_ros" / "model" / "kernels" / "_inputs.py"
    text = inputs.read_text()
    assert text.count(ORIGINAL) == 1

    first = _probe(tmp_path)                   # compiles and fills the cache
    assert first["top"] == [1.5, -2.0] and first["misses"] >= 1
    again = _probe(tmp_path)                   # nothing changed: the cache is used
    assert again["top"] == [1.5, -2.0]
    assert again["hits"] >= 1 and again["misses"] == 0 and again["dropped"] == 0

    inputs.write_text(text.replace(ORIGINAL, EDITED))   # the callee, not the caller's file
    edited = _probe(tmp_path)
    assert edited["dropped"] > 0
    assert edited["top"] == [3.0, -4.0], "a caller ran the callee it was cached with"
    assert edited["misses"] >= 1
    kept = _probe(tmp_path)                    # and the new cache is kept from then on
    assert kept["top"] == [3.0, -4.0] and kept["misses"] == 0 and kept["dropped"] == 0
