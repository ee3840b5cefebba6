"""The right-hand side: q̈ of a state (forces, VFE terms, mass solve) and the force on the top."""
from numba import literally, njit

from ._layout import (BOTTOM_PAYLOAD, BOTTOM_PINNED, FLUID_AIR, FLUID_WATER, I_BOTTOM, I_NA,
    I_NB, I_VFE, I_WATER, P_ACDN, P_ACDT, P_AIR_RHO, P_BX, P_BY, P_BZ, P_G, P_MP, P_RHOW,
    P_TOP_ROW, P_WCDN, P_WCDT, P_WINCH_N, VFE_ALE, WATER_BODY_B, WATER_SPLIT, W_LA, W_LB,
    W_LDA, W_LDB, W_COUNT, W_FLUID, W_PAY, W_TOP_A, W_TOP_R, W_TOP_ROW, W_TOP_V, _FAST)
from ._inputs import (_body_lengths, _top_motion)
from ._mass import (_mass_solve, _solve, _ybar)
from ._vfe import _vfe_velocity_terms
from ._internal import _line_forces
from ._media import (_drag, _medium_by_position, _payload_forces, _split_loads, _split_mass)

__all__ = ['_element_forces', '_pin_bottom', '_accel', '_accel_fixed', '_accel_fixed_line',
           '_accel_of', 'ACCEL_FIXED', 'ACCEL_ANY']


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _element_forces(q, v, P, I, lens, f, tension, w, ale):
    """f <- generalised forces of the right-hand side (one column a direction), without the
    VFE inertia terms (_vfe_velocity_terms); tension[k] <- axial tension of element k;
    w (NW_ROWS, n) is scratch.  Gravity (less buoyancy in water), axial (Eq. 17 as printed,
    or the mean length s), bending, drag and the payload; with ale the ALE terms too
    (_ale_rows).  The line's own forces come from _line_forces, compiled for the dimension
    of q; drag and the payload are added after.  lens[W_FLUID] <- the drag's power as the
    energy guard counts it (_drag_segment_d: the fluids' input and the drag's losses) if
    lens[W_COUNT] is set, else 0."""
    na = I[I_NA]
    ne = na + I[I_NB]
    water = I[I_WATER] == WATER_BODY_B
    # the drag of whole bodies (_drag) reads v's node arrays
    vel = I[I_WATER] != WATER_SPLIT and (P[P_AIR_RHO] > 0.0 or (water and ne > na))
    if q.shape[1] == 2:
        _line_forces(q, v, P, I, lens, f, tension, w, ale, vel, 2)
    else:
        _line_forces(q, v, P, I, lens, f, tension, w, ale, vel, 3)
    la = lens[W_LA]
    power = 0.0                                  # the drag's power as counted
    count = lens[W_COUNT] != 0.0
    if I[I_WATER] == WATER_SPLIT:
        power += _split_loads(q, v, P, I, lens, f, w, count)
    elif P[P_AIR_RHO] > 0.0:
        power += _drag(q, v, P, w, 0, na, la, lens[W_LDA], 0, -lens[W_PAY], P[P_AIR_RHO],
                       P[P_ACDN], P[P_ACDT], FLUID_AIR, f, count)
    if ne > na:
        lb = lens[W_LB]
        if water:
            power += _drag(q, v, P, w, na, ne, lb, lens[W_LDB], -ne, 0.0, P[P_RHOW],
                           P[P_WCDN], P[P_WCDT], FLUID_WATER, f, count)
            power += _medium_by_position(q, v, P, I, lens, f, count)
        elif P[P_AIR_RHO] > 0.0:
            power += _drag(q, v, P, w, na, ne, lb, lens[W_LDB], -ne, 0.0, P[P_AIR_RHO],
                           P[P_ACDN], P[P_ACDT], FLUID_AIR, f, count)
    if I[I_BOTTOM] == BOTTOM_PAYLOAD:
        f[2 * ne, q.shape[1] - 1] -= P[P_MP] * P[P_G]
        power += _payload_forces(q, v, P, I, f, count)
    lens[W_FLUID] = power


@njit(cache=True, **_FAST, error_model="numpy")
def _pin_bottom(q, v, P, ib):
    """The pinned bottom node's position (P_BX, P_BY in 3D, P_BZ) and rest, on row ib."""
    nd = q.shape[1]
    q[ib, 0] = P[P_BX]
    if nd == 3:
        q[ib, 1] = P[P_BY]
    q[ib, nd - 1] = P[P_BZ]
    for c in range(nd):
        v[ib, c] = 0.0


#: the forms of the right-hand side the explicit steppers take (_accel_of): a line that never
#: changes length and holds only at its top (_accel_fixed), and every other (_accel)
ACCEL_FIXED, ACCEL_ANY = 0, 1


@njit(cache=True, **_FAST, error_model="numpy")
def _top_rows(t, q, v, P, W, tr_t, tr_c):
    """The top's rows: its mass row [W_TOP_ROW:W_TOP_ROW + 4] (from l_A, W_LA), its motion
    (W_TOP_R, W_TOP_V, W_TOP_A) and the prescribed rows 0 of q and v."""
    la = W[W_LA]
    W[W_TOP_ROW] = la * P[P_TOP_ROW]                # M[0, 0:4] = l_A (D M̄_A D)[0, 0:4]
    W[W_TOP_ROW + 1] = la * la * P[P_TOP_ROW + 1]
    W[W_TOP_ROW + 2] = la * P[P_TOP_ROW + 2]
    W[W_TOP_ROW + 3] = la * la * P[P_TOP_ROW + 3]
    _top_motion(t, tr_t, tr_c, W, W_TOP_R)
    for c in range(q.shape[1]):
        q[0, c] = W[W_TOP_R + c]
        v[0, c] = W[W_TOP_V + c]


@njit(cache=True, **_FAST, error_model="numpy")
def _accel(t, q, v, a, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension,
           react):
    """a <- q̈ at time t; writes the prescribed rows of q and v (top, pinned bottom) and
    react <- the force the tether exerts on the top support.
    mass (n, 15): the constant mass-matrix structures (factors, Z or X, w; see _mass_solve);
    work (NW_ROWS, n) is scratch.  W: [W_LA:W_ALPHA + 1] body lengths (see _body_lengths),
    [W_TOP_ROW:W_TOP_ROW + 4] the mass row of the top position, W_TOP_R, W_TOP_V, W_TOP_A
    top position/velocity/acceleration, [W_JA:W_XJ + 4] junction scratch."""
    ne = I[I_NA] + I[I_NB]
    nd = q.shape[1]
    _body_lengths(t, P, I, sch_t, sch_la, sch_alpha, W)
    _top_rows(t, q, v, P, W, tr_t, tr_c)
    ib = 2 * ne
    pinned = I[I_BOTTOM] == BOTTOM_PINNED
    if pinned:
        _pin_bottom(q, v, P, ib)
    # the VFE terms (a body of changing length; one body never changes): the ALE rows in
    # the force pass, ȳ in the mass solve's passes (see _vfe_velocity_terms)
    vfe = W[W_LDA] != 0.0 or W[W_LDB] != 0.0 or W[W_PAY] != 0.0
    _element_forces(q, v, P, I, W, a, tension, work, vfe and I[I_VFE] == VFE_ALE)
    split = I[I_WATER] == WATER_SPLIT
    if split:
        _split_mass(P, I, W, work, mass, nd)
    ra = rb = 0.0
    if vfe:
        ra = W[W_LDA] / W[W_LA]
        rb = W[W_LDB] / W[W_LB] if I[I_NB] > 0 else 0.0
        _vfe_velocity_terms(q, v, P, I, W, a, ra, rb)
    for c in range(nd):
        # solved for z = q̈ + ȳ: prescribed rows hold a_p + ȳ_p
        ac = W[W_TOP_A + c] + _ybar(q, v, 0, c, ra)
        react[c] = a[0, c]                      # completed after the solve
        for j in range(1, 4):                   # prescribed top acceleration moved right
            a[j, c] -= W[W_TOP_ROW + j] * ac
        a[0, c] = ac
        if pinned:
            a[ib, c] = _ybar(q, v, ib, c, rb if I[I_NB] > 0 else ra)
    if split:
        _solve(mass, a, 0, a.shape[0], 1.0, 1.0, 1.0)
        if ra != 0.0:                           # the one body grows with the winch
            for c in range(nd):
                for i in range(a.shape[0]):
                    a[i, c] -= _ybar(q, v, i, c, ra)
    else:
        _mass_solve(a, P, I, W, mass, q, v, ra, rb)
    for c in range(nd):
        # F_0 − (M ȳ)_0 − Σ M[0, j] q̈_j = F_0 − Σ M[0, j] z_j, z = q̈ + ȳ (rows 0..3: body A)
        s = react[c]
        for j in range(4):
            s -= W[W_TOP_ROW + j] * (a[j, c] + _ybar(q, v, j, c, ra))
        react[c] = s


@njit(cache=True, **_FAST, error_model="numpy")
def _accel_fixed(P, I):
    """Whether the right-hand side may take the form _accel_fixed_line: one body without a
    winch (its elements never change length: no VFE terms), no pinned bottom, no split mass
    at the water line.  Fixed for a call of the time loop (its topology and winch hold)."""
    return (I[I_NB] == 0 and P[P_WINCH_N] == 0.0 and I[I_BOTTOM] != BOTTOM_PINNED
            and I[I_WATER] != WATER_SPLIT)


@njit(cache=True, **_FAST, error_model="numpy")
def _accel_fixed_line(t, q, v, a, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
                      tension, react):
    """_accel of a scene _accel_fixed admits, the same numbers (the VFE rates are 0 there),
    written without the paths such a scene never takes.  Through _accel, with those paths
    compiled in, a step of a payload line in air (N = 40) cost 1.2x this form's with RK4 and
    1.26x with Verlet (side by side; the README's line law's cost)."""
    nd = q.shape[1]
    _body_lengths(t, P, I, sch_t, sch_la, sch_alpha, W)
    _top_rows(t, q, v, P, W, tr_t, tr_c)
    _element_forces(q, v, P, I, W, a, tension, work, False)
    for c in range(nd):
        ac = W[W_TOP_A + c]
        react[c] = a[0, c]                      # completed after the solve
        for j in range(1, 4):                   # prescribed top acceleration moved right
            a[j, c] -= W[W_TOP_ROW + j] * ac
        a[0, c] = ac
    _mass_solve(a, P, I, W, mass, q, v, 0.0, 0.0)
    for c in range(nd):
        s = react[c]                            # F_0 − Σ M[0, j] q̈_j
        for j in range(4):
            s -= W[W_TOP_ROW + j] * a[j, c]
        react[c] = s


@njit(cache=True, **_FAST, error_model="numpy")
def _accel_of(t, q, v, a, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension,
              react, form):
    """_accel in the form given (a literal: ACCEL_FIXED, _accel_fixed_line; ACCEL_ANY,
    _accel): the explicit steppers' right-hand side, compiled apart for each form."""
    form = literally(form)
    if form == ACCEL_FIXED:
        _accel_fixed_line(t, q, v, a, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass,
                          work, tension, react)
    else:
        _accel(t, q, v, a, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension,
               react)
