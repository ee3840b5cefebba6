"""The scene's inputs in time: the α schedule and the body lengths, the top motion, the water
level."""
from numba import njit

from ._layout import (I_NA, I_NB, P_L, TOP_A, TOP_V, W_ALPHA, W_LA, W_LB, W_LDA, W_LDB,
    W_LEN_A, W_LEN_B, _FAST)

__all__ = ['_length_a', '_top_motion', '_body_lengths', '_level_at']


@njit(cache=True, **_FAST, error_model="numpy")
def _length_a(t, sch_t, sch_la, sch_alpha):
    """L_A(t) and α(t) from a piecewise-constant α table (breakpoints sch_t, L_A there)."""
    j = 0
    for i in range(sch_t.shape[0]):
        if sch_t[i] <= t:
            j = i
    return sch_la[j] + sch_alpha[j] * (t - sch_t[j]), sch_alpha[j]


@njit(cache=True, **_FAST, error_model="numpy")
def _top_motion(t, tr_t, tr_c, out, off):
    """Top position, velocity, acceleration (one entry a direction, d of them) into
    out[off:off+d], [off+TOP_V:off+TOP_V+d], [off+TOP_A:off+TOP_A+d], from cubic pieces
    c0 + c1 τ + c2 τ² + c3 τ³.  Beyond the last break the top holds its last position at rest."""
    m = tr_t.shape[0]
    j = 0
    for i in range(m - 1):
        if tr_t[i] <= t:
            j = i
    held = t >= tr_t[m - 1]
    tau = tr_t[m - 1] - tr_t[m - 2] if held else t - tr_t[j]
    if held:
        j = m - 2
    for c in range(tr_c.shape[2]):
        a0, a1, a2, a3 = tr_c[j, 0, c], tr_c[j, 1, c], tr_c[j, 2, c], tr_c[j, 3, c]
        out[off + c] = a0 + tau * (a1 + tau * (a2 + tau * a3))
        out[off + TOP_V + c] = 0.0 if held else a1 + tau * (2.0 * a2 + 3.0 * tau * a3)
        out[off + TOP_A + c] = 0.0 if held else 2.0 * a2 + 6.0 * tau * a3


@njit(cache=True, **_FAST, error_model="numpy")
def _body_lengths(t, P, I, sch_t, sch_la, sch_alpha, out):
    """out = [l_A, l_B, ldot_A, ldot_B, L_A, L_B, alpha] (slots W_LA … W_ALPHA)."""
    na = I[I_NA]
    nb = I[I_NB]
    la, alpha = _length_a(t, sch_t, sch_la, sch_alpha)
    lb = P[P_L] - la
    out[W_LA] = la / na
    out[W_LDA] = alpha / na
    if nb > 0:
        out[W_LB] = lb / nb
        out[W_LDB] = -alpha / nb
    else:
        out[W_LB] = 0.0
        out[W_LDB] = 0.0
    out[W_LEN_A] = la
    out[W_LEN_B] = lb
    out[W_ALPHA] = alpha


@njit(cache=True, **_FAST, error_model="numpy")
def _level_at(t, lv_t, lv_z):
    """The water level at t from a table (piecewise linear, held beyond its ends)."""
    m = lv_t.shape[0]
    if t <= lv_t[0]:
        return lv_z[0]
    if t >= lv_t[m - 1]:
        return lv_z[m - 1]
    j = 0
    for i in range(m - 1):
        if lv_t[i] <= t:
            j = i
    u = (t - lv_t[j]) / (lv_t[j + 1] - lv_t[j])
    return lv_z[j] + u * (lv_z[j + 1] - lv_z[j])
