"""The explicit steppers (RK4, velocity Verlet) and the step rules."""
from numba import literally, njit

from ._layout import (I_NB, I_STEP, P_ALS0, P_DT0, P_DTSTAR, P_LC, P_TR0, P_TRF, STEP_COURANT,
    STEP_FIXED, STEP_REANCHORED, W_ALPHA, W_COUNT, W_LA, W_LB, W_LEN_A, W_LEN_B, _FAST)
from ._rhs import _accel_of

__all__ = ['_nominal_dt', '_rk4_step', '_verlet_step']


@njit(cache=True, **_FAST, error_model="numpy")
def _nominal_dt(t, P, I, W):
    """Dimensional step at time t: fixed, or Δt* under the time map t = T_R t* (DESIGN §2.3)."""
    mode = I[I_STEP]
    if mode == STEP_COURANT:
        # a constant Courant number: the step follows the shortest element of either body
        # (of the one body too: its elements change with the length out, the winch)
        shortest = W[W_LA] if I[I_NB] == 0 else min(W[W_LA], W[W_LB])
        return P[P_DT0] * shortest / P[P_LC]
    if mode == STEP_FIXED or I[I_NB] == 0:
        return P[P_DT0]
    la = W[W_LEN_A]
    lb = W[W_LEN_B]
    alpha = W[W_ALPHA]
    dts = P[P_DTSTAR]
    trf = P[P_TRF]
    if mode == STEP_REANCHORED:
        if la <= lb:
            ls = la
            als = alpha * trf
        else:
            ls = lb
            als = -alpha * trf
        # re-anchored at t: T_R0 = L_s(t) sqrt(rho/E), mu = 1 at the start of the step
        return ls * trf * dts / (1.0 - als * dts)
    # one global map from t = 0 with the initial short body and its initial speed
    tr0 = P[P_TR0]
    als = P[P_ALS0]
    ts = t / (tr0 + als * t)
    den = 1.0 - als * (ts + dts)
    if den <= 0.0:
        return -1.0
    return tr0 * (ts + dts) / den - t


@njit(cache=True, **_FAST, error_model="numpy")
def _rk4_step(t, h, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension,
              react, wq, wv, ka, sq, sa, form):
    """One classical RK4 step of (q, v) in place; wq, wv (the stage states) and sq, sa, ka
    (k1, k2, then k3 and k4) are scratch arrays.  For q̇ = v, v̇ = a the step is
    q + h v + (h²/6)(k1 + k2 + k3), v + (h/6)(k1 + 2 (k2 + k3) + k4): the stages keep their
    k and only the stage states are written between them (k2 + k3 folded into sa before
    ka takes k4), 9 stores an entry a step instead of 14.  The vector updates are
    branch-free loops over flat views (the same loops over the (n, 2) arrays: 0.72 µs a
    step at N = 40, flat: 0.28 µs; with the stage logic inside them: +3 µs), and the
    stages are written out (a loop over them: +4 µs a step for VB-VFE 20+20).  form: the
    right-hand side's form, a literal (_accel_of)."""
    form = literally(form)
    n = q.size
    qf = q.reshape(n)
    vf = v.reshape(n)
    wqf = wq.reshape(n)
    wvf = wv.reshape(n)
    kf = ka.reshape(n)
    k1 = sq.reshape(n)
    k2 = sa.reshape(n)
    hh = 0.5 * h
    count = W[W_COUNT]                          # the drag's power: of the last stage only
    W[W_COUNT] = 0.0
    _accel_of(t, q, v, sq, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension,
              react, form)
    for i in range(n):
        wqf[i] = qf[i] + hh * vf[i]
        wvf[i] = vf[i] + hh * k1[i]
    _accel_of(t + hh, wq, wv, sa, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
              tension, react, form)
    for i in range(n):
        wqf[i] = qf[i] + hh * wvf[i]
        wvf[i] = vf[i] + hh * k2[i]
    _accel_of(t + hh, wq, wv, ka, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
              tension, react, form)
    for i in range(n):
        wqf[i] = qf[i] + h * wvf[i]
        wvf[i] = vf[i] + h * kf[i]
        k2[i] += kf[i]
    W[W_COUNT] = count
    _accel_of(t + h, wq, wv, ka, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
              tension, react, form)
    h6 = h / 6.0
    hh6 = h * h6
    for i in range(n):
        qf[i] += h * vf[i] + hh6 * (k1[i] + k2[i])
        vf[i] += h6 * (k1[i] + 2.0 * k2[i] + kf[i])


@njit(cache=True, **_FAST, error_model="numpy")
def _verlet_step(t, h, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension,
                 react, ka, vh, vp, form):
    """One velocity-Verlet (Störmer–Verlet) step, one force evaluation: ka holds a(t, q, v) on
    entry and a(t + h) on exit.  The velocity-dependent forces (VFE terms, drag) see the
    predicted v + h a_n at the end of the step, which keeps the scheme second order; with
    forces of position only it is the symplectic Störmer–Verlet.  form: as _rk4_step's."""
    form = literally(form)
    n = q.size
    qf = q.reshape(n)
    vf = v.reshape(n)
    kf = ka.reshape(n)
    vhf = vh.reshape(n)
    vpf = vp.reshape(n)
    hh = 0.5 * h
    for i in range(n):
        vhf[i] = vf[i] + hh * kf[i]
        qf[i] += h * vhf[i]
        vpf[i] = vhf[i] + hh * kf[i]
    _accel_of(t + h, q, vp, ka, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
              tension, react, form)
    for i in range(n):
        vf[i] = vhf[i] + hh * kf[i]
