"""Small helpers of the Python control loop (tracking, α changes, state keys)."""
from numba import njit

from ._layout import (I_NA, I_NB, _FAST)

__all__ = ['_slide', 'same_state', 'crossing']


# --- small helpers of the Python control loop (tracking, α changes, state keys) -------------
@njit(cache=True, **_FAST, error_model="numpy")
def _slide(q, v, I, la, lb, dalpha):
    """Node velocities for a change dalpha of α at the same material velocities (see
    Tether.set_alpha): node k slides by Δṡ_k = Δl̇ j_k, so v_k += Δṡ_k r'_k and
    v'_k += Δṡ_k r''_k, with r''_k the mean of its elements' (cubic Hermite) at the node."""
    na = I[I_NA]
    nb = I[I_NB]
    n = na + nb
    for c in range(q.shape[1]):
        prev = 0.0                                   # r'' at the end of the element before
        for k in range(n + 1):
            ds = k * dalpha / na if k <= na else (na + nb - k) * dalpha / nb
            if k < n:
                l = la / na if k < na else lb / nb
                dr = q[2 * k + 2, c] - q[2 * k, c]
                g0 = q[2 * k + 1, c]
                g1 = q[2 * k + 3, c]
                c0 = (6.0 * dr - l * (4.0 * g0 + 2.0 * g1)) / (l * l)
                c1 = (-6.0 * dr + l * (2.0 * g0 + 4.0 * g1)) / (l * l)
                rss = c0 if k == 0 else 0.5 * (prev + c0)
                prev = c1
            else:
                rss = prev
            v[2 * k, c] += ds * q[2 * k + 1, c]
            v[2 * k + 1, c] += ds * rss


@njit(cache=True, **_FAST, error_model="numpy")
def same_state(a, b):
    """a == b elementwise (two arrays of one shape), without a temporary."""
    af = a.reshape(a.size)
    bf = b.reshape(b.size)
    for i in range(af.size):
        if af[i] != bf[i]:
            return False
    return True


@njit(cache=True, **_FAST, error_model="numpy")
def crossing(z, s, level):
    """Arc length of the first downward crossing of z = level along the nodes (linear between
    them): s[0] if the first node is under water, s[-1] if none is."""
    if z[0] - level <= 0.0:
        return s[0]
    for k in range(1, z.shape[0]):
        zk = z[k] - level
        if zk <= 0.0:
            zp = z[k - 1] - level
            return s[k - 1] + zp / (zp - zk) * (s[k] - s[k - 1])
    return s[z.shape[0] - 1]
