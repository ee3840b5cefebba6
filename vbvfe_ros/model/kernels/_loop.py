"""The time loop: steps through the sample times, guards, hands control back."""
import numpy as np
from numba import njit

from ._layout import (DAMP_EVERY, ENERGY_EVERY, ENERGY_EVERY_GA, GALPHA, GUARD_NONE,
    I_GA_VALID, I_INTEGRATOR, I_MAX_STEPS, I_NA, I_NB, I_WATER, P_DAMP, P_HW, P_L,
    STATUS_BODY_VANISHED, STATUS_DIVERGED, STATUS_NEWTON, STATUS_OK, STATUS_YIELD, VERLET,
    WATER_BODY_B, W_ALPHA, W_COUNT, W_DAMP, W_E_POWER, W_E_SET, W_E_STEPS, W_E_WORK, W_LEN,
    W_LEN_A, W_LEN_B, W_PAY, W_STEP, _FAST)
from ._inputs import (_body_lengths, _level_at)
from ._internal import _damping_limit
from ._rhs import (ACCEL_ANY, ACCEL_FIXED, _accel, _accel_fixed)
from ._explicit import (_nominal_dt, _rk4_step, _verlet_step)
from ._galpha import (W_GA_ITERS, W_GA_STEPS, _ga_interval, _ga_start)
from ._diagnostics import (_energy_gained, _energy_watched, _set_level, _sigma_star,
    _input_power, _slack_first_seen, _unphysical)

__all__ = ['_advance']


@njit(cache=True, **_FAST, error_model="numpy")
def _advance(t, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension,
             react, wq, wv, ka, sq, sa, sample_t, out_pos, out_tan, out_ten, out_top, out_bnd,
             lv_t, lv_z, ga, band, fac):
    """Step from t through every time in sample_t (increasing, > t), writing one output row per
    sample.  Returns (status, t, samples written, steps taken).  With a water-level table
    (lv_t, lv_z of more than one row) P[P_HW] is set from it at the start of every step and
    at every sample (the level is held over a step).  ga, band, fac: the generalized-α
    state and Newton's matrix (see _ga_step); its state is started afresh unless
    I[I_GA_VALID]; a step whose Newton fails is halved (_ga_interval)."""
    table = lv_t.shape[0] > 1
    ne = I[I_NA] + I[I_NB]
    nd = q.shape[1]
    limit = 1.0e6 * (P[P_L] + 1.0)
    nsteps = 0
    budget = I[I_MAX_STEPS]
    check = 64
    damp_check = 0
    h = 0.0
    verlet = I[I_INTEGRATOR] == VERLET
    galpha = I[I_INTEGRATOR] == GALPHA
    fixed = _accel_fixed(P, I)                     # the steppers' form of the right-hand side
    watch = _energy_watched(I)
    W[W_COUNT] = 1.0 if watch else 0.0             # the drag's power (_rk4_step: last stage)
    if not watch:
        W[W_E_SET] = 0.0                           # counted afresh once watched again
    every = ENERGY_EVERY_GA if galpha else ENERGY_EVERY
    if verlet:                                     # a(t, q, v) for the first half kick
        _accel(t, q, v, ka, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
               tension, react)
    if galpha and I[I_GA_VALID] == 0:
        _ga_start(t, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension,
                  react, ga)
        I[I_GA_VALID] = 1
    for s in range(sample_t.shape[0]):
        ts = sample_t[s]
        while ts - t > 1e-12 * (1.0 + abs(ts)):
            _body_lengths(t, P, I, sch_t, sch_la, sch_alpha, W)
            if W[W_LEN_A] <= 0.0 or (I[I_NB] > 0 and W[W_LEN_B] <= 0.0):
                return STATUS_BODY_VANISHED, t, s, nsteps
            # every 64 steps and at every sample (below): a blow-up grows by orders of
            # magnitude in far fewer steps than it takes to overflow, and a check every step
            # was 8 % of a Verlet step at N = 40
            if nsteps >= check:
                check = nsteps + 64
                if _unphysical(q, v, P, I, W, tension, limit) != GUARD_NONE:
                    return STATUS_DIVERGED, t, s, nsteps
                if not galpha and _slack_first_seen(P, I, tension, ne):
                    return STATUS_YIELD, t, s, nsteps      # a snap to come
                if budget > 0 and nsteps >= budget:
                    return STATUS_YIELD, t, s, nsteps      # the caller calls again
            if watch and (W[W_E_SET] == 0.0 or W[W_E_STEPS] >= every):
                W[W_E_STEPS] = 0.0
                if W[W_E_SET] == 0.0:
                    # counted from the state as the right-hand side sees it: the prescribed
                    # rows of a top moved from outside (a new trajectory that starts elsewhere
                    # moves it at once), its pull and power (ka: a(t) for Verlet's first kick)
                    _accel(t, q, v, ka, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass,
                           work, tension, react)
                if _energy_gained(t, q, v, P, I, sch_t, sch_la, sch_alpha, W, react,
                                  tension):
                    return STATUS_DIVERGED, t, s, nsteps
            if table:
                _set_level(q, P, I, W, _level_at(t, lv_t, lv_z))
            hn = _nominal_dt(t, P, I, W)
            if hn <= 0.0:
                return STATUS_BODY_VANISHED, t, s, nsteps
            rem = ts - t
            if rem <= hn * (1.0 + 1e-9):
                h = rem
            else:
                h = rem / np.ceil(rem / hn - 1e-9)
            W[W_STEP] = 0.0 if galpha else h
            if not galpha and P[P_DAMP] > 0.0 and nsteps >= damp_check:
                # every DAMP_EVERY steps (0.4 µs, more than the axial pass)
                damp_check = nsteps + DAMP_EVERY
                W[W_DAMP] = _damping_limit(q, P, I, W, work, h)
            if galpha:
                ok, k, its, done = _ga_interval(t, h, q, v, P, I, sch_t, sch_la, sch_alpha,
                                                tr_t, tr_c, W, mass, work, tension, react, ga,
                                                band, fac)
                W[W_GA_ITERS] += its
                W[W_GA_STEPS] += k
                if not ok:
                    I[I_GA_VALID] = 0
                    return STATUS_NEWTON, t + done, s, nsteps + k
                nsteps += k - 1                   # (+1 below)
            elif verlet and fixed:
                _verlet_step(t, h, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass,
                             work, tension, react, ka, wv, wq, ACCEL_FIXED)
            elif verlet:
                _verlet_step(t, h, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass,
                             work, tension, react, ka, wv, wq, ACCEL_ANY)
            elif fixed:
                _rk4_step(t, h, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass,
                          work, tension, react, wq, wv, ka, sq, sa, ACCEL_FIXED)
            else:
                _rk4_step(t, h, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass,
                          work, tension, react, wq, wv, ka, sq, sa, ACCEL_ANY)
            t = ts if h == rem else t + h
            nsteps += 1
            if watch:                              # the work put in: trapezoids
                pw = _input_power(q, P, react, tension, W, nd)
                W[W_E_WORK] += 0.5 * h * (W[W_E_POWER] + pw)
                W[W_E_POWER] = pw
                W[W_E_STEPS] += 1.0
        if table:
            _set_level(q, P, I, W, _level_at(t, lv_t, lv_z))
        _accel(t, q, v, ka, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
               tension, react)
        if _unphysical(q, v, P, I, W, tension, limit) != GUARD_NONE:
            return STATUS_DIVERGED, t, s, nsteps
        for k in range(ne + 1):
            for c in range(nd):
                out_pos[s, k, c] = q[2 * k, c]
                out_tan[s, k, c] = q[2 * k + 1, c]
        for k in range(ne):
            out_ten[s, k] = tension[k]
        for c in range(nd):
            out_top[s, c] = react[c]
        out_bnd[s, 0] = W[W_LEN_A]
        out_bnd[s, 1] = W[W_LEN_B]
        out_bnd[s, 2] = W[W_ALPHA]
        out_bnd[s, 3] = _sigma_star(P, I, W)
        out_bnd[s, 4] = h
        # the junction's height above the water line: where the model's media part (0 with
        # one body, whose loads are split at the crossing itself, and without water)
        out_bnd[s, 5] = (q[2 * I[I_NA], nd - 1] - P[P_HW]) if (
            I[I_NB] > 0 and I[I_WATER] == WATER_BODY_B) else 0.0
        out_bnd[s, 6] = W[W_LEN]
        out_bnd[s, 7] = W[W_PAY]
        # at every sample too: a caller that steps a few steps a call (the node's real-time
        # loop) never reaches the 64 steps of the check above, and Verlet met the snap
        # without its margin (diverged at t = 1.86 s stepped at 1 kHz)
        if not galpha and _slack_first_seen(P, I, tension, ne):
            return STATUS_YIELD, t, s + 1, nsteps
    return STATUS_OK, t, sample_t.shape[0], nsteps
