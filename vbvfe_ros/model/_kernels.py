"""Hot kernels of the tether model (numba, no allocation in the step).

Global coordinates, one column per direction: (x, z) in the planar model (d = 2), (x, y, z) in
the spatial one (d = 3); the vertical is always the last column.  Node k has row 2k (position
r) and row 2k+1 (the true gradient r' = ∂r/∂x).  An element of length l sees e = [r_k, l r'_k, r_k+1, l r'_k+1] (Eq. 4),
so with one r' per node the junction of bodies A and B keeps r and r' continuous (DESIGN §2.4)
while l_A ≠ l_B; elements k < N_A belong to body A, the rest to body B.

Element equation (Eq. 16, multiplied by m = ρ A l):
    m M̄ ë + ṁ M̄ ė + (EA/l) c_ax K̄_l e + (EI/l³) K̄_t e + m g ∫S = 0,
with e = T q, T = diag(1, l, 1, l): ë = T q̈ + 2 Ṫ q̇.  Assembly by virtual work (Tᵀ on the left).
The scalar mass matrix Σ m Tᵀ M̄ T (+ payload) is banded (half-bandwidth 3) and shared by the
directions.  Per body it is l_i D M̄_i D with a constant M̄_i, so each body's block is factored
once and the bodies are coupled through a 2x2 Schur complement at the junction
(_mass_solve; without a payload A is factored top-down and B bottom-up, _mass_solve_twisted);
the VFE terms become a mass-matrix product (_vfe_velocity_terms).  Only the conventional
reference across the water line refactorises, at every evaluation (_split_mass).  Prescribed
rows (top position, pinned bottom) are replaced by identity rows.

Every kernel is compiled without numba's reference-counting runtime (_nrt=False): nothing
here allocates, every array is the caller's (borrowed for the call), and the atomic
increments and decrements of the array arguments and views at every kernel call cost about
0.4 µs a right-hand side at N = 40, a third of an RK4 step.
"""
import numpy as np
from numba import literally, njit


def _without_refcounts():
    """The options that switch numba's reference-counting runtime off, if this numba takes
    them (`_nrt` is not a documented option: a numba without it compiles the kernels with the
    runtime, slower but the same numbers)."""
    try:
        njit(_nrt=False)(lambda x: x + 1.0)(1.0)
        return {"_nrt": False}
    except Exception:                     # noqa: BLE001 - any refusal: go without
        return {}


_FAST = _without_refcounts()


# float parameter slots
P_EA, P_EI, P_RHOA, P_G, P_L, P_MP, P_BX, P_BZ, P_TRF, P_DTSTAR, P_DT0, P_TR0, P_ALS0, P_LA0 = range(14)
# the shortest element length at which the step is P_DT0 (STEP_COURANT)
P_LC = 14
# P[P_J:P_J+13]: unit-length junction data of _mass_solve: S̄_A (00, 01, 11), S̄_B (00, 01, 11),
# γ = eᵀM̄⁻¹e, ζ = eᵀZ (2), the top-position row of M̄_A (4)
P_J = 16
P_SA = P_J             # P[P_SA:P_SA + 3]: S̄_A (00, 01, 11) of body A (Tether's mass structures)
P_SB = P_J + 3         # P[P_SB:P_SB + 3]: S̄_B (00, 01, 11) of body B, without the payload
P_GAMMA = P_J + 6      # γ = eᵀM̄⁻¹e of the body that holds the payload (mass structures)
P_ZETA = P_J + 7       # P[P_ZETA:P_ZETA + 2]: ζ = eᵀZ_B, the payload row of Z (mass structures)
P_TOP_ROW = P_J + 9    # P[P_TOP_ROW:P_TOP_ROW + 4]: the top-position row of M̄_A (mass structures)
# the pinned bottom point's y (d = 3; its x and z are P_BX, P_BZ)
P_BY = 29
# media (DESIGN §2.6): water per I[I_WATER] (WATER_*); inertia per length of body B (with
# added mass), water and air properties, payload volume and drag, line diameter
(P_RHOA_B, P_RHOW, P_WCDN, P_WCDT, P_HW, P_AIR_RHO, P_ACDN, P_ACDT, P_PVOL, P_PAREA, P_PCD,
 P_DIAM) = range(32, 44)
# P[P_JB:P_JB+8]: the junction columns of body B's unit mass matrix, rows ja..ja+3 (VFE term)
P_JB = 44
# generalized-α: the spectral radius ρ∞ and Newton's tolerance (× L on positions)
P_RHOINF, P_GA_TOL = 56, 57
# an element of a line is taut while longer than TAUT × its rest length: a line unstretched
# to round-off counts as taut, not as a pattern of slack and taut elements set by the last
# bit (with damping that pattern made a stiff, unstable dashpot of the taut ones)
TAUT = 1.0 - 1e-9
# the line's axial damping c (N s): Kelvin–Voigt on its mean strain rate, N_v = c ε̄̇
# (_element_forces); the largest strain and node speed the physics guard accepts (_unphysical)
P_DAMP, P_STRAIN_MAX, P_SPEED_MAX = 58, 59, 60
# generalized-α: the local error a step may leave (m, on positions; _ga_step)
P_GA_ERR = 61
# the explicit integrator's stability limit of the line taut (s; 0: not known yet), the step
# the damping's limit is taken at (_damping_limit), so that it is the same at every step size
P_HSTAB = 62
# 0 until an explicit run of a line (I_SLACK) meets a slack element; the kernel then sets 1
# and hands control back (STATUS_YIELD), and the caller takes the snap margin and sets 2
# (Tether._slack_margin)
P_SLACK_SEEN = 63
# the air's velocity (wind) and the water's (current), one entry a direction (d of them);
# with P[P_CUR_N] > 0 the current is a depth table instead: rows (z, horizontal velocity:
# d − 1 entries) at P[P_CUR_TAB + CUR_ROW × row], z increasing, piecewise linear in z and
# held beyond its ends (_fluid_velocity)
P_WIND = 64
P_CUR = 67
P_CUR_N = 70
P_CUR_TAB = 72
CUR_ROW = 3
CUR_ROWS_MAX = 16
NP_FLOAT = P_CUR_TAB + CUR_ROW * CUR_ROWS_MAX
# int parameter slots
I_NA, I_NB, I_AXIAL, I_BOTTOM, I_STEP, I_JA, I_WATER, I_INTEGRATOR, I_VFE = range(9)
# 1 while the generalized-α state (q̈_n, a_n) belongs to (t, q, v); the caller clears it
I_GA_VALID = 9
# 1: a line that goes slack (no axial force in compression); 0: the paper's elastic beam
I_SLACK = 10
# at most this many steps an _advance call (then it returns STATUS_YIELD: the caller checks
# its signals and calls again); 0: no limit
I_MAX_STEPS = 11
# bending: linear in r'' (BENDING_LINEAR) or on the material curvature (BENDING_CURVATURE)
I_BENDING = 12
NP_INT = 13
AXIAL_MEAN_LENGTH, AXIAL_PAPER = 0, 1
BOTTOM_FREE, BOTTOM_PINNED, BOTTOM_PAYLOAD = 0, 1, 2
STEP_FIXED, STEP_REANCHORED, STEP_GLOBAL, STEP_COURANT = 0, 1, 2, 3
RK4, VERLET, GALPHA = 0, 1, 2
# VFE kinetic energy: the paper's ½ m ėᵀM̄ė, or the material's (ALE: nodes slide along it)
VFE_PAPER, VFE_ALE = 0, 1
STATUS_OK, STATUS_DIVERGED, STATUS_BODY_VANISHED, STATUS_NEWTON = 0, 1, 2, 3
# the step budget of one call is spent (not a failure: call again)
STATUS_YIELD = 4
# W slots of the physics guard (_unphysical; a trip is STATUS_DIVERGED): the check that
# tripped (GUARD_*), the element or node, its value
W_GUARD = 56
GUARD_NONE, GUARD_FINITE, GUARD_STRAIN, GUARD_SPEED = 0, 1, 2, 3
# the energy guard (_energy_gained): energy gained without work at the top (GUARD_ENERGY;
# W[W_GUARD + 1] the time it is counted from, W[W_GUARD + 2] the energy gained).  In air only,
# where the line's energy (_energy) and the work at the top are all there is: drag and the
# material damping only take energy out.  In water the level, the payload's buoyancy and the
# added mass crossing the junction do work it does not count, so it does not watch there.
GUARD_ENERGY = 4
# W slots: the energy the gain is counted from, the work done at the top since, the largest
# kinetic + strain + bending energy seen since, the power at the top at the last step, 1.0
# once counting (0.0: start again at the next step: the caller changed the state or the
# scene), steps since the last look, the time counted from
W_E_REF, W_E_WORK, W_E_MAX, W_E_POWER, W_E_SET, W_E_STEPS, W_E_T0 = range(9, 16)
# W[W_E_OUT:W_E_OUT + 4]: _energy's output
W_E_OUT = 20
# the guard looks every ENERGY_EVERY explicit steps (_energy costs ~10 axial passes: every 256
# it was 2–6 % of a Verlet step at N = 40, every 1024 it is within the noise) or
# ENERGY_EVERY_GA generalized-α steps, and trips at a gain above ENERGY_GAIN_MAX × (the
# weight of line and payload × L + the largest kinetic, strain and bending energy seen + the
# work at the top): a scale of the line's own, so that a weightless line released from a
# deflection (the paper's model II) is held to its own energy, not to round-off (1e-9 J
# tripped it at t = 0.17 s)
ENERGY_EVERY, ENERGY_EVERY_GA = 1024, 16
ENERGY_GAIN_MAX = 0.05
# W slot: the explicit step being taken (0: implicit, or none), for the damping's limit
W_STEP = 59
# W slot: the damping coefficient the explicit step in hand takes (_damping_limit)
W_DAMP = 8
# W slots of the body lengths, written by _body_lengths (at every right-hand side):
W_LA = 0               # l_A, the element length of body A
W_LB = 1               # l_B, the element length of body B (0 without one)
W_LDA = 2              # l̇_A = α / N_A
W_LDB = 3              # l̇_B = −α / N_B (0 without body B)
W_LEN_A = 4            # L_A(t), the length of body A
W_LEN_B = 5            # L_B(t) = L − L_A(t)
W_ALPHA = 6            # α(t) = dL_A/dt
# W[W_TOP_ROW:W_TOP_ROW + 4]: the mass matrix's top-position row M[0, 0:4] before it becomes
# an identity row (_accel, from P_TOP_ROW; _split_mass across the water line)
W_TOP_ROW = 16
# _top_motion's output at off: position (x, z) at off, velocity at off + TOP_V, acceleration
# at off + TOP_A
TOP_V, TOP_A = 4, 8
W_TOP_R = 24           # W[W_TOP_R + c]: the top's position now (_top_motion from _accel)
W_TOP_V = W_TOP_R + TOP_V   # W[W_TOP_V + c]: its velocity (likewise)
W_TOP_A = W_TOP_R + TOP_A   # W[W_TOP_A + c]: its acceleration (likewise)
# junction scratch of _mass_solve (two bodies and a payload), direction c at + 3c (+ 2c for x_J)
W_JA = 64              # W[W_JA + 3c : +2]: M̄_ji y_A, body A's interior coupled into the junction
W_JB = 73              # W[W_JB + 3c : +2]: the same of body B; W[W_JB + 2 + 3c]: y_B at payload
W_XJ = 82              # W[W_XJ + 2c : +2]: the junction's solution x_J (position, slope row)
NW = 96                # the length of W
# rows of the force kernel's scratch w (NW_ROWS, n), a column a node or an element.  The rows
# are laid out for the dimension d (the row functions below: d a literal in the element
# loops, so they fold to constants there); the ROW_* names are the planar model's (d = 2).
# w[ROW_Q:ROW_Q + 2d]: the node arrays of q, positions then slopes (_node_arrays, from
# _element_forces and _damping_limit); direction c's position row is c, its slope row d + c
ROW_Q = 0
ROW_X, ROW_Z, ROW_XS, ROW_ZS = ROW_Q, ROW_Q + 1, ROW_Q + 2, ROW_Q + 3
# w[2d:5d + 1]: each element's rows r0 (d), r1 (d), r3 (d), then r2 of the vertical
# (_axial_rows, _curvature_rows; gathered by _gather_rows, _gather_rows_ale); r2 = −r0 on the
# other directions.  d = 2: (r0x, r0z, r1x, r1z, r3x, r3z, r2z)
ROW_EL = 4
ROW_R0X, ROW_R0Z, ROW_R1X, ROW_R1Z, ROW_R3X, ROW_R3Z, ROW_R2Z = range(ROW_EL, ROW_EL + 7)
# row 5d + 1: each element's length measure s (_axial_lengths)
ROW_S = 11
# w[row_v(d):row_v(d) + 2d]: the node arrays of v (_node_arrays from _element_forces, with
# ALE terms or damping), rows as those of q
ROW_V = 16
ROW_VX, ROW_VZ, ROW_VXS, ROW_VZS = ROW_V, ROW_V + 1, ROW_V + 2, ROW_V + 3
# w[row_wet(d):row_wet(d) + 2]: each element's wet part [a, b] of [0, 1] (_split_loads; read
# by _split_mass and _ga_matrix)
ROW_WET = 20
ROW_WET_FROM, ROW_WET_TO = ROW_WET, ROW_WET + 1
# w[row_ale(d) + 4c : +4]: the ALE rows of direction c, on node k's position and slope rows,
# then node k + 1's (_ale_rows; gathered by _gather_rows_ale)
ROW_ALE = 22
ROW_ALE_X, ROW_ALE_Z = ROW_ALE, ROW_ALE + 4
# w[row_grad(d) + 3c : +3]: ∂s/∂e of each taut element on r0, a = l r'_0, b = l r'_1 of
# direction c (∂s/∂r1 = −∂s/∂r0) (_length_gradients; read by _damping_mobility)
ROW_GRAD = 30
ROW_G_R0X, ROW_G_AX, ROW_G_BX, ROW_G_R0Z, ROW_G_AZ, ROW_G_BZ = range(ROW_GRAD, ROW_GRAD + 6)
NW_ROWS = 46           # the rows of w (d = 3's layout; d = 2 uses the first 36)
# columns of the mass structures (n, M_COLS), set once by Tether's _mass_structures (M_BAND:
# by _split_mass at every right-hand side across the water line):
M_FAC = 0              # mass[:, M_FAC:M_FAC + 7]: each body's unit-length factors (_factor's band)
M_DINV = M_FAC + 6     # mass[:, M_DINV]: their 1/D
M_Z = 8                # mass[:, M_Z:M_Z + 2]: Z = M̄_ii⁻¹ M̄_ij (twisted: X = L⁻¹ M̄_ij)
M_W = 10               # mass[:, M_W]: the payload column w = M̄⁻¹ e
M_BAND = 11            # mass[:, M_BAND:M_BAND + 4]: the split mass's lower band (_split_mass)
M_COLS = 15            # the columns of the mass structures
# the line's dashpot is held to h (c/L) gᵀM⁻¹g ≤ DAMP_CFL (_damping_limit), found again
# every DAMP_EVERY explicit steps (every 16 let a 50 kg payload dropped on its unstretched
# line diverge within 64 steps at half the step limit; every 4 holds it)
DAMP_CFL = 1.0
DAMP_EVERY = 4
# the fluid a drag is taken against (_fluid_at)
FLUID_AIR, FLUID_WATER = 0, 1
# water: none; body B in water (VB-VFE); or the conventional split at the crossing (one body)
WATER_NONE, WATER_BODY_B, WATER_SPLIT = 0, 1, 2
# bending energy: ½ EI ∫ |r''|² dx (linear in e: (EI/l³) K̄_t e), or ½ EI ∫ κ² dx on the
# material curvature κ = (r' × r'')/|r'|² (_curvature_rows)
BENDING_LINEAR, BENDING_CURVATURE = 0, 1



@njit(cache=True, **_FAST, inline="always")
def row_el(d):
    """The first element row of w (r0 of direction 0)."""
    return 2 * d


@njit(cache=True, **_FAST, inline="always")
def row_s(d):
    """The row of w of each element's length measure s."""
    return 5 * d + 1


@njit(cache=True, **_FAST, inline="always")
def row_v(d):
    """The first row of v's node arrays in w."""
    return 14 + d


@njit(cache=True, **_FAST, inline="always")
def row_wet(d):
    """The first of the two rows of each element's wet part in w."""
    return 14 + 3 * d


@njit(cache=True, **_FAST, inline="always")
def row_ale(d):
    """The first ALE row in w (4 a direction)."""
    return 16 + 3 * d


@njit(cache=True, **_FAST, inline="always")
def row_grad(d):
    """The first length-gradient row in w (3 a direction)."""
    return 16 + 7 * d


_M = np.array([[156.0, 22.0, 54.0, -13.0], [22.0, 4.0, 13.0, -3.0],
               [54.0, 13.0, 156.0, -22.0], [-13.0, -3.0, -22.0, 4.0]]) / 420.0
# 3-point Gauss–Legendre on [0, 1] (drag)
_GX = np.array([0.5 - 0.5 * np.sqrt(0.6), 0.5, 0.5 + 0.5 * np.sqrt(0.6)])
_GW = np.array([5.0, 8.0, 5.0]) / 18.0
# 4-point Gauss–Legendre on [0, 1] (exact for the degree-6 products of the added mass)
_G4X = 0.5 * (np.polynomial.legendre.leggauss(4)[0] + 1.0)
_G4W = 0.5 * np.polynomial.legendre.leggauss(4)[1]
# the curvature's quadrature (_curvature_rows): 3-point Gauss–Legendre on [0, 1], Exudyn's
# order 5 for the bending of its ObjectANCFCable2D.  Per point: the weight, and the
# coefficients of u = e_ξ = p_Δ Δ + p_a a + p_b b and w = e_ξξ = h_Δ Δ + h_a a + h_b b
# (Δ = r_1 − r_0, a = l r'_0, b = l r'_1), s2' = −s1' and s3'' = −s1'' (translation invariance)
_BQ = _GW.copy()
_BU = np.stack([6.0 * _GX - 6.0 * _GX**2, 1.0 - 4.0 * _GX + 3.0 * _GX**2,
                -2.0 * _GX + 3.0 * _GX**2], axis=1)
_BW = np.stack([6.0 - 12.0 * _GX, -4.0 + 6.0 * _GX, -2.0 + 6.0 * _GX], axis=1)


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


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _factor(mband, band, r0, r1):
    """LDLᵀ of the banded SPD block rows [r0, r1) of a matrix given by its lower band
    (mband[i, j] = M[i, i-j], entries reaching before r0 ignored), into band:
    band[i, 0:3] = L[i+1, i], L[i+2, i], L[i+3, i] (read by the backward sweep),
    band[i, 3:6] = L[i, i-1], L[i, i-2], L[i, i-3] (forward sweep), band[i, 6] = 1 / D[i].
    Written out for the half-bandwidth 3 with one division a row."""
    e1 = e2 = e3 = 1.0       # 1/D[i-1], 1/D[i-2], 1/D[i-3]
    d1 = d2 = d3 = 1.0       # D[i-1], D[i-2], D[i-3]
    p11 = p12 = 0.0          # L[i-1, i-2], L[i-1, i-3]
    p21 = 0.0                # L[i-2, i-3]
    for i in range(r0, r1):
        m3 = mband[i, 3] if i >= r0 + 3 else 0.0
        m2 = mband[i, 2] if i >= r0 + 2 else 0.0
        m1 = mband[i, 1] if i >= r0 + 1 else 0.0
        l3 = m3 * e3
        l2 = (m2 - l3 * p21 * d3) * e2
        l1 = (m1 - l3 * p12 * d3 - l2 * p11 * d2) * e1
        d = mband[i, 0] - l3 * l3 * d3 - l2 * l2 * d2 - l1 * l1 * d1
        e = 1.0 / d
        band[i, 3] = l1
        band[i, 4] = l2
        band[i, 5] = l3
        band[i, 6] = e
        band[i, 0] = band[i, 1] = band[i, 2] = 0.0
        if i >= r0 + 1:
            band[i - 1, 0] = l1
        if i >= r0 + 2:
            band[i - 2, 1] = l2
        if i >= r0 + 3:
            band[i - 3, 2] = l3
        d3, d2, d1 = d2, d1, d
        e3, e2, e1 = e2, e1, e
        p21 = p11
        p11, p12 = l1, l2


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _solve(band, x, r0, r1, s_in, s_even, s_odd):
    """In place on the rows [r0, r1) (r0 even): x <- S_out M⁻¹ S_in x for every column of x
    (the directions), from the factors of that block in band (see _factor); S_in scales the
    odd (slope) rows by s_in, S_out the even rows by s_even and the odd by s_odd (1.0: no
    scaling, exactly), so the scaling passes of the mass solve ride in the sweeps.  The last
    three values ride in registers (unscaled) and the columns are interleaved (the third,
    y, under a test on the array's shape that the compiler takes out of the loop);
    contraction to FMA without reassociation keeps the recurrence at one FMA a term
    (generic loops 1.7 µs, with reassociating fastmath 0.9 µs, this 0.25 µs at N = 40)."""
    three = x.shape[1] == 3
    a1 = x[r0, 0]
    b1 = x[r0, 1]
    c1 = x[r0, 2] if three else 0.0
    a2 = b2 = a3 = b3 = c2 = c3 = 0.0
    x[r0, 0] = a1 * band[r0, 6]
    x[r0, 1] = b1 * band[r0, 6]
    if three:
        x[r0, 2] = c1 * band[r0, 6]
    for i in range(r0 + 1, r1):
        l1 = band[i, 3]
        l2 = band[i, 4]
        l3 = band[i, 5]
        sc = s_in if (i & 1) else 1.0
        dinv = band[i, 6]
        ya = x[i, 0] * sc - l3 * a3 - l2 * a2 - l1 * a1
        yb = x[i, 1] * sc - l3 * b3 - l2 * b2 - l1 * b1
        a3, a2, a1 = a2, a1, ya
        b3, b2, b1 = b2, b1, yb
        x[i, 0] = ya * dinv
        x[i, 1] = yb * dinv
        if three:
            yc = x[i, 2] * sc - l3 * c3 - l2 * c2 - l1 * c1
            c3, c2, c1 = c2, c1, yc
            x[i, 2] = yc * dinv
    a1 = x[r1 - 1, 0]
    b1 = x[r1 - 1, 1]
    c1 = x[r1 - 1, 2] if three else 0.0
    a2 = b2 = a3 = b3 = c2 = c3 = 0.0
    x[r1 - 1, 0] = a1 * s_odd
    x[r1 - 1, 1] = b1 * s_odd
    if three:
        x[r1 - 1, 2] = c1 * s_odd
    for i in range(r1 - 2, r0 - 1, -1):
        u1 = band[i, 0]
        u2 = band[i, 1]
        u3 = band[i, 2]
        so = s_odd if (i & 1) else s_even
        ya = x[i, 0] - u3 * a3 - u2 * a2 - u1 * a1
        yb = x[i, 1] - u3 * b3 - u2 * b2 - u1 * b1
        a3, a2, a1 = a2, a1, ya
        b3, b2, b1 = b2, b1, yb
        x[i, 0] = ya * so
        x[i, 1] = yb * so
        if three:
            yc = x[i, 2] - u3 * c3 - u2 * c2 - u1 * c1
            c3, c2, c1 = c2, c1, yc
            x[i, 2] = yc * so


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _ybar(q, v, i, c, r):
    """ȳ of row i, direction c, for a body of rate r = l̇/l (the VFE term of
    _vfe_velocity_terms): r v on a position row, 3 r v + r² q on a gradient row."""
    return 3.0 * r * v[i, c] + r * r * q[i, c] if (i & 1) else r * v[i, c]


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _forward(band, x, node0, count, step, s_in, d):
    """x <- D⁻¹ L⁻¹ S_in x on the rows of the nodes node0, node0 + step, … (count of them)
    of a block factored in that order (band as in _factor): a node's position row first
    going down the line (step 1), its gradient row first going up (step −1); S_in scales
    the gradient rows by s_in.  Every column (the third under a shape test, see _solve),
    the last three values of the chain in registers (see _solve), a node an iteration; step
    and the dimension d are compiled in (literals), so the row parities, the unscaled rows'
    factor 1 and the columns are fixed in the code."""
    step = literally(step)
    d = literally(d)
    three = d == 3
    o = 0 if step > 0 else 1                     # the first row's offset in its node
    s1 = 1.0 if step > 0 else s_in
    s2 = s_in if step > 0 else 1.0
    a1 = a2 = a3 = b1 = b2 = b3 = c1 = c2 = c3 = 0.0
    for k in range(count):
        i = 2 * (node0 + step * k) + o
        for i, sc in ((i, s1), (i + 1 - 2 * o, s2)):          # the node's two rows
            l1 = band[i, 3]
            l2 = band[i, 4]
            l3 = band[i, 5]
            d = band[i, 6]
            ya = x[i, 0] * sc - l3 * a3 - l2 * a2 - l1 * a1
            yb = x[i, 1] * sc - l3 * b3 - l2 * b2 - l1 * b1
            a3, a2, a1 = a2, a1, ya
            b3, b2, b1 = b2, b1, yb
            x[i, 0] = ya * d
            x[i, 1] = yb * d
            if three:
                yc = x[i, 2] * sc - l3 * c3 - l2 * c2 - l1 * c1
                c3, c2, c1 = c2, c1, yc
                x[i, 2] = yc * d


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _backward(band, x, node0, count, step, s_even, s_odd, r, q, v, d):
    """x <- S_out L⁻ᵀ x − ȳ on the same rows as _forward, run from its last node back
    (node0 here is _forward's last node, step the opposite); S_out scales the position
    rows by s_even, the gradient rows by s_odd, and ȳ = r v (position rows), 3 r v + r² q
    (gradient rows) is the VFE term of _vfe_velocity_terms (r = 0: none); step and d are
    compiled in (see _forward)."""
    step = literally(step)
    d = literally(d)
    three = d == 3
    up = step > 0                                # the first row of a node: its position row
    o = 0 if up else 1
    s1 = s_even if up else s_odd
    s2 = s_odd if up else s_even
    kv1 = r if up else 3.0 * r
    kv2 = 3.0 * r if up else r
    rr = r * r
    a1 = a2 = a3 = b1 = b2 = b3 = c1 = c2 = c3 = 0.0
    for k in range(count):
        i = 2 * (node0 + step * k) + o
        # the node's two rows: (row, S_out, ȳ's factor of v, whether ȳ has r² q)
        for i, so, kv, grad in ((i, s1, kv1, not up), (i + 1 - 2 * o, s2, kv2, up)):
            u1 = band[i, 0]
            u2 = band[i, 1]
            u3 = band[i, 2]
            ya = x[i, 0] - u3 * a3 - u2 * a2 - u1 * a1
            yb = x[i, 1] - u3 * b3 - u2 * b2 - u1 * b1
            a3, a2, a1 = a2, a1, ya
            b3, b2, b1 = b2, b1, yb
            x[i, 0] = ya * so - (kv * v[i, 0] + rr * q[i, 0] if grad else kv * v[i, 0])
            x[i, 1] = yb * so - (kv * v[i, 1] + rr * q[i, 1] if grad else kv * v[i, 1])
            if three:
                yc = x[i, 2] - u3 * c3 - u2 * c2 - u1 * c1
                c3, c2, c1 = c2, c1, yc
                x[i, 2] = yc * so - (kv * v[i, 2] + rr * q[i, 2] if grad else kv * v[i, 2])


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _mass_solve_twisted(a, P, I, W, mass, q, v, ra, rb):
    """_mass_solve of two bodies without a payload (row 0 already scaled), with one forward
    and one backward sweep a body and no pass over Z: body A's interior is factored
    top-down and body B's bottom-up, so both eliminations end next to the junction.
    With L D Lᵀ the unit-length interior block of a body in its order and X = L⁻¹ M̄_ij
    (nonzero on its last two rows, mass[:, M_Z:M_Z + 2]): u = D⁻¹ L⁻¹ D⁻¹ a_i (forward), the
    junction's right-hand side takes D_j Xᵀ u of each body, and the interior is
    x_i = (1/l_i) D⁻¹ L⁻ᵀ (u − l_i D⁻¹ X D_j x_J) (backward, ȳ taken off in it); the Schur
    complement of the junction is that of _mass_solve."""
    n = a.shape[0]
    nd = a.shape[1]
    ja = I[I_JA]
    la = W[W_LA]
    lb = W[W_LB]
    ila = 1.0 / la
    ilb = 1.0 / lb
    na = ja // 2
    nn = n // 2
    if nd == 2:
        _forward(mass, a, 0, na, 1, ila, 2)
        _forward(mass, a, nn - 1, nn - na - 1, -1, ilb, 2)
    else:
        _forward(mass, a, 0, na, 1, ila, 3)
        _forward(mass, a, nn - 1, nn - na - 1, -1, ilb, 3)
    s00 = la * P[P_SA] + lb * P[P_SB]                   # the Schur complement of _mass_solve
    s01 = la * la * P[P_SA + 1] + lb * lb * P[P_SB + 1]
    s11 = la * la * la * P[P_SA + 2] + lb * lb * lb * P[P_SB + 2]
    det = s00 * s11 - s01 * s01
    i0, i1, k0, k1 = ja - 2, ja - 1, ja + 2, ja + 3      # the rows next to the junction
    for c in range(nd):
        ta0 = mass[i0, M_Z] * a[i0, c] + mass[i1, M_Z] * a[i1, c]
        ta1 = mass[i0, M_Z + 1] * a[i0, c] + mass[i1, M_Z + 1] * a[i1, c]
        tb0 = mass[k0, M_Z] * a[k0, c] + mass[k1, M_Z] * a[k1, c]
        tb1 = mass[k0, M_Z + 1] * a[k0, c] + mass[k1, M_Z + 1] * a[k1, c]
        r0 = a[ja, c] - ta0 - tb0
        r1 = a[ja + 1, c] - la * ta1 - lb * tb1
        x0 = (s11 * r0 - s01 * r1) / det
        x1 = (s00 * r1 - s01 * r0) / det
        xa1 = la * x1
        xb1 = lb * x1
        a[i0, c] -= la * mass[i0, M_DINV] * (mass[i0, M_Z] * x0 + mass[i0, M_Z + 1] * xa1)
        a[i1, c] -= la * mass[i1, M_DINV] * (mass[i1, M_Z] * x0 + mass[i1, M_Z + 1] * xa1)
        a[k0, c] -= lb * mass[k0, M_DINV] * (mass[k0, M_Z] * x0 + mass[k0, M_Z + 1] * xb1)
        a[k1, c] -= lb * mass[k1, M_DINV] * (mass[k1, M_Z] * x0 + mass[k1, M_Z + 1] * xb1)
        a[ja, c] = x0 - _ybar(q, v, ja, c, ra)          # body A owns the junction
        a[ja + 1, c] = x1 - _ybar(q, v, ja + 1, c, ra)
    if nd == 2:
        _backward(mass, a, na - 1, na, -1, ila, ila * ila, ra, q, v, 2)
        _backward(mass, a, na + 1, nn - na - 1, 1, ilb, ilb * ilb, rb, q, v, 2)
    else:
        _backward(mass, a, na - 1, na, -1, ila, ila * ila, ra, q, v, 3)
        _backward(mass, a, na + 1, nn - na - 1, 1, ilb, ilb * ilb, rb, q, v, 3)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _mass_solve(a, P, I, W, mass, q, v, ra, rb):
    """a <- M(t)⁻¹ a − ȳ without refactorising (DESIGN §4: per body, the mass matrix is constant).
    Body i's block is l_i D M̄_i D with M̄_i the assembly of ρA M̄ at unit length and
    D = diag(1, l_i, …) on (position, gradient) rows; the payload adds m_p e eᵀ to the body
    that holds the bottom node (Sherman–Morrison: w = M̄⁻¹ e, e at the bottom position row).
    The two bodies meet at the junction rows [ja, ja+2) and are coupled through a 2x2 Schur
    complement: with Z = M̄_ii⁻¹ M̄_ij, S̄ = M̄_jj − M̄_ji Z (unit length, precomputed),
    S_i = l_i D_j S̄_i D_j, D_j = diag(1, l_i).  Prescribed rows carry identity rows in M̄
    and hold the prescribed acceleration on entry.  The D⁻¹ scalings ride in the sweeps of
    _solve and in the final per-body loops (one pass a body for both columns), and so does
    ȳ, the VFE terms of _vfe_velocity_terms (body i: r_i v on position rows, 3 r_i v' +
    r_i² q' on gradient rows, r_i = l̇_i / l_i; ra = rb = 0: none).  One body: no ȳ.
    Two bodies without a payload: _mass_solve_twisted (no Z, no final per-body loops)."""
    n = a.shape[0]
    nd = a.shape[1]
    ja = I[I_JA]
    la = W[W_LA]
    lb = W[W_LB]
    pay = I[I_BOTTOM] == BOTTOM_PAYLOAD
    ib = 2 * (I[I_NA] + I[I_NB]) if pay else -1
    for c in range(nd):
        a[0, c] *= la                              # prescribed: u_p = l a_p (see docstring)
    if ja < 0:                                     # one body: x = D⁻¹ (M̄ + μ e eᵀ)⁻¹ D⁻¹ a / l
        mu = P[P_MP] / la if pay else 0.0
        mu = mu / (1.0 + mu * P[P_GAMMA])
        il = 1.0 / la
        if ib >= 0 and mu != 0.0:
            _solve(mass, a, 0, n, il, 1.0, 1.0)
            for c in range(nd):
                y = mu * a[ib, c]
                for i in range(n):
                    f = il * il if (i & 1) else il
                    a[i, c] = (a[i, c] - y * mass[i, M_W]) * f
        else:
            _solve(mass, a, 0, n, il, il, il * il)
        return
    if not pay:
        _mass_solve_twisted(a, P, I, W, mass, q, v, ra, rb)
        return
    # two bodies and the payload at the bottom of B
    mu = P[P_MP] / lb
    mu = mu / (1.0 + mu * P[P_GAMMA])                    # μ / (1 + μ γ)
    ila = 1.0 / la
    ilb = 1.0 / lb
    # y_i = M̄_ii⁻¹ D⁻¹ a_i (body B without the payload term: applied below)
    _solve(mass, a, 0, ja, ila, 1.0, 1.0)
    _solve(mass, a, ja + 2, n, ilb, 1.0, 1.0)
    # the coupling of each interior right-hand side into the junction, from the solutions:
    # Zᵀ D⁻¹ a_i = M̄_ji y_i (M̄ symmetric), nonzero on the node next to the junction only
    # (element N_A − 1 of A, element N_A of B; none from a prescribed row), and
    # wᵀ D⁻¹ a_B = eᵀ y_B = y_B at the payload row
    ca = P[P_RHOA]
    cb = P[P_RHOA_B]
    fa = 1.0 if I[I_NA] > 1 else 0.0              # row ja − 2 is the prescribed top
    for c in range(nd):
        ya0 = fa * a[ja - 2, c]
        ya1 = a[ja - 1, c]
        yb0 = a[ja + 2, c]
        yb1 = a[ja + 3, c]
        W[W_JA + 3 * c] = ca * (_M[0, 2] * ya0 + _M[1, 2] * ya1)
        W[W_JA + 1 + 3 * c] = ca * (_M[0, 3] * ya0 + _M[1, 3] * ya1)
        W[W_JB + 3 * c] = cb * (_M[2, 0] * yb0 + _M[3, 0] * yb1)
        W[W_JB + 1 + 3 * c] = cb * (_M[2, 1] * yb0 + _M[3, 1] * yb1)
        W[W_JB + 2 + 3 * c] = a[ib, c]
    # Schur complement of the junction, S = S_A + S_B(t), S̄_B(t) = S̄_B + μ' ζᵀζ
    z0 = P[P_ZETA]
    z1 = P[P_ZETA + 1]
    sb00 = P[P_SB] + mu * z0 * z0
    sb01 = P[P_SB + 1] + mu * z0 * z1
    sb11 = P[P_SB + 2] + mu * z1 * z1
    s00 = la * P[P_SA] + lb * sb00
    s01 = la * la * P[P_SA + 1] + lb * lb * sb01
    s11 = la * la * la * P[P_SA + 2] + lb * lb * lb * sb11
    det = s00 * s11 - s01 * s01
    for c in range(nd):
        # r_J = b_J − D_jA Z_Aᵀ u_A − D_jB Z_B(t)ᵀ u_B,  Z_B(t)ᵀ u = Z_Bᵀ u − μ' ζᵀ (wᵀ u)
        oa = W_JA + 3 * c
        ob = W_JB + 3 * c
        r0 = a[ja, c] - W[oa] - (W[ob] - mu * z0 * W[ob + 2])
        r1 = a[ja + 1, c] - la * W[oa + 1] - lb * (W[ob + 1] - mu * z1 * W[ob + 2])
        x0 = (s11 * r0 - s01 * r1) / det
        x1 = (s00 * r1 - s01 * r0) / det
        W[W_XJ + 2 * c] = x0
        W[W_XJ + 1 + 2 * c] = x1
        a[ja, c] = x0 - _ybar(q, v, ja, c, ra)          # body A owns the junction
        a[ja + 1, c] = x1 - _ybar(q, v, ja + 1, c, ra)
    # interiors: x_i = D⁻¹ [ y'_i / l_i − Z_i(t) D_j x_J ] with y'_i = y_i − μ' w (wᵀ-row of
    # y at ib) the payload's Sherman–Morrison term and Z_B(t) v = Z_B v − μ' w (ζ·v); one
    # pass a body for both columns, the slope rows scaled by 1/l_i and ȳ taken off in it
    for c in range(nd):
        v0 = W[W_XJ + 2 * c]
        v1 = la * W[W_XJ + 1 + 2 * c]
        for i in range(0, ja):
            so = ila if (i & 1) else 1.0
            a[i, c] = ((a[i, c] * ila - mass[i, M_Z] * v0 - mass[i, M_Z + 1] * v1) * so
                       - _ybar(q, v, i, c, ra))
    # (μ' = 0, a payload of no mass: the same numbers as without the terms)
    for c in range(nd):
        v0 = W[W_XJ + 2 * c]
        v1 = lb * W[W_XJ + 1 + 2 * c]
        y = mu * a[ib, c]
        zv = mu * (z0 * v0 + z1 * v1)
        for i in range(ja + 2, n):
            so = ilb if (i & 1) else 1.0
            wi = mass[i, M_W]
            a[i, c] = (((a[i, c] - y * wi) * ilb - mass[i, M_Z] * v0 - mass[i, M_Z + 1] * v1
                        + zv * wi) * so - _ybar(q, v, i, c, rb))


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _axial_lengths(w, k0, k1, l, paper, d):
    """Each element's length measure s of the elements [k0, k1) of one body into
    w[row_s(d), k], from the node arrays w[0:2d]: the mean length, s² = eᵀ K̄_l e with
    K̄_l = (1/30)[[36,3,-36,3],[3,4,-3,-1],[-36,-3,36,-3],[3,-1,-3,4]] on every direction, or
    the chord d of Eq. (17) with paper: the squares blended, one square root (a root costs as
    much as the rest of the element).  The first of the loops of the axial pass
    (_axial_rows the others): split so, each loop vectorises from fewer elements a body and
    with fewer alias checks, and the damped pass takes s from its rate loop (_stretch_rate)
    instead.  d (the dimension) is a literal: the loop over the directions is unrolled."""
    d = literally(d)
    rs = row_s(d)
    pf = 1.0 if paper else 0.0                   # a blend, not a branch: the loop vectorises
    for kk in range(k0, k1):
        k = np.uint64(kk)
        k1u = k + np.uint64(1)
        dd = dab = aabb = ab = -0.0              # -0.0 + x is x: the first term is not an add
        for c in range(d):
            dx = w[c, k1u] - w[c, k]
            ax = l * w[d + c, k]
            bx = l * w[d + c, k1u]
            dd += dx * dx
            dab += dx * (ax + bx)
            aabb += ax * ax + bx * bx
            ab += ax * bx
        s2 = (36.0 * dd - 6.0 * dab + 4.0 * aabb - 2.0 * ab) * (1.0 / 30.0)
        w[rs, k] = np.sqrt(pf * dd + (1.0 - pf) * s2)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _axial_rows(w, k0, k1, l, ea, ei, mg, tension, nv, slack, d):
    """Element rows of cax K̄_l e + cb K̄_t e + m g ∫S (gravity on the vertical, the last
    direction) for the elements [k0, k1) of one body, from the node arrays w[0:2d] and the
    length measures s in w[row_s(d)] (_axial_lengths or _stretch_rate) into
    w[2d:5d + 1] = (r0 (d), r1 (d), r3 (d), r2 of the vertical); r2 = −r0 on the other
    directions.  The axial force is N = EA (s − l)/l + nv (nv: the line's damping force,
    _element_forces) and cax = N/s; with slack (1.0) an element carries N only while it is
    longer than its rest length and N > 0 (a line does not push); with 0.0 it is the paper's
    elastic beam.  Three kinds of loop, each unit-stride and branch-free so that it
    vectorises (the unsigned index spares the wraparound select that keeps the compiler from
    it): cax over the elements (in place of s), then the rows of each horizontal direction,
    then those of the vertical.  d is a literal (bench/results_dimension.md: this split shape
    keeps the planar pass's speed, and vectorises at d = 3 where one loop does not)."""
    d = literally(d)
    rs = row_s(d)
    r0r = row_el(d)
    r1r = r0r + d
    r3r = r0r + 2 * d
    r2r = r0r + 3 * d
    eal = ea / l
    cb = ei / (l * l * l)
    for kk in range(k0, k1):
        k = np.uint64(kk)
        s = w[rs, k]
        n = eal * (s - l) + nv
        taut = 1.0 if s > TAUT * l else 0.0
        n = slack * (taut * max(n, 0.0)) + (1.0 - slack) * n
        tension[k] = n
        w[rs, k] = n / s                         # cax: (EA/l)(s - l)/s without damping
    # r0 = A Δ + B (a + b), r1 = C Δ + D a + E b, r3 = C Δ + E a + D b; ∫S = [½, 1/12, ½, −1/12]
    for c in range(d - 1):
        for kk in range(k0, k1):
            k = np.uint64(kk)
            k1u = k + np.uint64(1)
            cax = w[rs, k]
            ca = -1.2 * cax - 12.0 * cb
            cbb = 0.1 * cax + 6.0 * cb
            cc = -0.1 * cax - 6.0 * cb
            cd = (4.0 / 30.0) * cax + 4.0 * cb
            ce = (-1.0 / 30.0) * cax + 2.0 * cb
            dx = w[c, k1u] - w[c, k]
            ax = l * w[d + c, k]
            bx = l * w[d + c, k1u]
            w[r0r + c, k] = ca * dx + cbb * (ax + bx)
            w[r1r + c, k] = l * (cc * dx + cd * ax + ce * bx)
            w[r3r + c, k] = l * (cc * dx + ce * ax + cd * bx)
    c = d - 1
    for kk in range(k0, k1):
        k = np.uint64(kk)
        k1u = k + np.uint64(1)
        cax = w[rs, k]
        ca = -1.2 * cax - 12.0 * cb
        cbb = 0.1 * cax + 6.0 * cb
        cc = -0.1 * cax - 6.0 * cb
        cd = (4.0 / 30.0) * cax + 4.0 * cb
        ce = (-1.0 / 30.0) * cax + 2.0 * cb
        dz = w[c, k1u] - w[c, k]
        az = l * w[d + c, k]
        bz = l * w[d + c, k1u]
        r0z = ca * dz + cbb * (az + bz) + 0.5 * mg
        w[r0r + c, k] = r0z
        w[r2r, k] = r0z - mg
        w[r1r + c, k] = l * (cc * dz + cd * az + ce * bz + mg * (1.0 / 12.0))
        w[r3r + c, k] = l * (cc * dz + ce * az + cd * bz - mg * (1.0 / 12.0))


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _curvature_rows(w, k0, k1, l, ei):
    """Adds the bending rows of the material curvature to the element rows w[ROW_EL:] of
    _axial_rows (called there with EI = 0) for the elements [k0, k1) of one body, from the
    node arrays w[ROW_Q:ROW_Q + 4].  With u = e_ξ = l r', w = e_ξξ = l² r'' the material
    curvature is κ = (r' × r'')/|r'|² = κ̂/l, κ̂ = (u × w)/|u|², and the element's energy
    U = ½ EI ∫₀ˡ κ² dx = (EI/2l) ∫₀¹ κ̂² dξ (3-point Gauss, _BQ), whose gradient is
    ∂U/∂e = (EI/l) Σ_g W_g κ̂ (S_ξᵀ ∂κ̂/∂u + S_ξξᵀ ∂κ̂/∂w), ∂κ̂/∂u = ((w_z, −w_x) − 2 κ̂ u)/|u|²,
    ∂κ̂/∂w = (−u_z, u_x)/|u|².  The rows of r_0 are minus those of r_1 (κ does not change under a
    translation), so the gather's r2x = −r0x, r2z = r0z − m g stay true.  Unit-stride and
    branch-free, the Gauss loop unrolled: the element loop vectorises."""
    c0 = ei / l
    il2 = 1.0 / (l * l)
    for kk in range(k0, k1):
        k = np.uint64(kk)
        k1u = k + np.uint64(1)
        dx = w[ROW_X, k1u] - w[ROW_X, k]
        dz = w[ROW_Z, k1u] - w[ROW_Z, k]
        ax = l * w[ROW_XS, k]
        az = l * w[ROW_ZS, k]
        bx = l * w[ROW_XS, k1u]
        bz = l * w[ROW_ZS, k1u]
        f2x = f2z = f1x = f1z = f3x = f3z = 0.0
        for g in range(3):
            pd, pa, pb = _BU[g, 0], _BU[g, 1], _BU[g, 2]
            hd, ha, hb = _BW[g, 0], _BW[g, 1], _BW[g, 2]
            ux = pd * dx + pa * ax + pb * bx
            uz = pd * dz + pa * az + pb * bz
            vx = hd * dx + ha * ax + hb * bx
            vz = hd * dz + ha * az + hb * bz
            ig = 1.0 / (ux * ux + uz * uz)
            kap = (ux * vz - uz * vx) * ig
            c = _BQ[g] * c0 * kap * ig
            pux = c * (vz - 2.0 * kap * ux)          # W (EI/l) κ̂ ∂κ̂/∂u
            puz = c * (-vx - 2.0 * kap * uz)
            pwx = -c * uz                            # W (EI/l) κ̂ ∂κ̂/∂w
            pwz = c * ux
            # the stretch gradient, p = u·w: W (EI/l) ∂/∂(u, w) of ½ p²/(l² |u|²)
            pt = ux * vx + uz * vz
            ct = _BQ[g] * c0 * pt * ig * il2
            pux += ct * (vx - pt * ig * ux)
            puz += ct * (vz - pt * ig * uz)
            pwx += ct * ux
            pwz += ct * uz
            f2x += pd * pux + hd * pwx
            f2z += pd * puz + hd * pwz
            f1x += pa * pux + ha * pwx
            f1z += pa * puz + ha * pwz
            f3x += pb * pux + hb * pwx
            f3z += pb * puz + hb * pwz
        w[ROW_R0X, k] -= f2x
        w[ROW_R0Z, k] -= f2z
        w[ROW_R2Z, k] -= f2z
        w[ROW_R1X, k] += l * f1x
        w[ROW_R1Z, k] += l * f1z
        w[ROW_R3X, k] += l * f3x
        w[ROW_R3Z, k] += l * f3z


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _curvature_energy(dx, dz, ax, az, bx, bz, l, ei):
    """(EI/2l) Σ_g W_g κ̂_g² of one element (see _curvature_rows)."""
    acc = 0.0
    for g in range(3):
        ux = _BU[g, 0] * dx + _BU[g, 1] * ax + _BU[g, 2] * bx
        uz = _BU[g, 0] * dz + _BU[g, 1] * az + _BU[g, 2] * bz
        vx = _BW[g, 0] * dx + _BW[g, 1] * ax + _BW[g, 2] * bx
        vz = _BW[g, 0] * dz + _BW[g, 1] * az + _BW[g, 2] * bz
        gg = ux * ux + uz * uz
        kap = (ux * vz - uz * vx) / gg
        pt = ux * vx + uz * vz
        acc += _BQ[g] * (kap * kap + pt * pt / (gg * l * l))
    return 0.5 * ei / l * acc


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _curvature_tangent(band, k, l, ei, bp, ex, ez):
    """band += β' ∂²U/∂q² of element k's curvature energy (_curvature_rows), exact:
    per Gauss point, in z = (u_x, u_z, w_x, w_z), H = (EI/l) W (∇κ̂ ∇κ̂ᵀ + κ̂ ∇²κ̂) with
    ∇²κ̂ = ∇²f/g − (∇f ∇gᵀ + ∇g ∇fᵀ)/g² + 2 κ̂ ∇g ∇gᵀ/g² − κ̂ ∇²g/g (f = u × w, g = |u|²),
    mapped by z = (S_ξ e_x, S_ξ e_z, S_ξξ e_x, S_ξξ e_z) and e = D q into the interleaved
    band of _ga_matrix.  ex, ez: the element's e per direction (slopes × l)."""
    for g in range(3):
        sp = (-_BU[g, 0], _BU[g, 1], _BU[g, 0], _BU[g, 2])
        sh = (-_BW[g, 0], _BW[g, 1], _BW[g, 0], _BW[g, 2])
        ux = sp[0] * ex[0] + sp[1] * ex[1] + sp[2] * ex[2] + sp[3] * ex[3]
        uz = sp[0] * ez[0] + sp[1] * ez[1] + sp[2] * ez[2] + sp[3] * ez[3]
        vx = sh[0] * ex[0] + sh[1] * ex[1] + sh[2] * ex[2] + sh[3] * ex[3]
        vz = sh[0] * ez[0] + sh[1] * ez[1] + sh[2] * ez[2] + sh[3] * ez[3]
        ig = 1.0 / (ux * ux + uz * uz)
        ig2 = ig * ig
        kap = (ux * vz - uz * vx) * ig
        # ∇f = (w_z, −w_x, −u_z, u_x), ∇g = (2u_x, 2u_z, 0, 0)
        f0, f1, f2, f3 = vz, -vx, -uz, ux
        g0, g1 = 2.0 * ux, 2.0 * uz
        k0, k1, k2, k3 = (f0 - kap * g0) * ig, (f1 - kap * g1) * ig, f2 * ig, f3 * ig
        c = bp * _BQ[g] * ei / l
        h00 = c * (k0 * k0 + kap * (-2.0 * f0 * g0 * ig2 + 2.0 * kap * g0 * g0 * ig2
                                     - 2.0 * kap * ig))
        h11 = c * (k1 * k1 + kap * (-2.0 * f1 * g1 * ig2 + 2.0 * kap * g1 * g1 * ig2
                                     - 2.0 * kap * ig))
        h01 = c * (k0 * k1 + kap * (-(f0 * g1 + g0 * f1) * ig2 + 2.0 * kap * g0 * g1 * ig2))
        h02 = c * (k0 * k2 - kap * g0 * f2 * ig2)
        h03 = c * (k0 * k3 + kap * (ig - g0 * f3 * ig2))
        h12 = c * (k1 * k2 + kap * (-ig - g1 * f2 * ig2))
        h13 = c * (k1 * k3 - kap * g1 * f3 * ig2)
        h22 = c * k2 * k2
        h23 = c * k2 * k3
        h33 = c * k3 * k3
        # the stretch gradient ½ p²/(l² g), p = u·w: ∇p = (w_x, w_z, u_x, u_z), ∇²p = 1 at
        # (u_x, w_x), (u_z, w_z); ½ ∇²(p²/g) = ∇p∇pᵀ/g + p ∇²p/g − p (∇p∇gᵀ + ∇g∇pᵀ)/g²
        # + p² ∇g∇gᵀ/g³ − ½ p² ∇²g/g²
        pt = ux * vx + uz * vz
        p0, p1, p2, p3 = vx, vz, ux, uz
        ct = c / (l * l)
        pp2 = pt * pt * ig2
        h00 += ct * (p0 * p0 * ig - 2.0 * pt * p0 * g0 * ig2 + pp2 * g0 * g0 * ig - pp2)
        h11 += ct * (p1 * p1 * ig - 2.0 * pt * p1 * g1 * ig2 + pp2 * g1 * g1 * ig - pp2)
        h01 += ct * (p0 * p1 * ig - pt * (p0 * g1 + g0 * p1) * ig2 + pp2 * g0 * g1 * ig)
        h02 += ct * (p0 * p2 * ig + pt * ig - pt * g0 * p2 * ig2)
        h03 += ct * (p0 * p3 * ig - pt * g0 * p3 * ig2)
        h12 += ct * (p1 * p2 * ig - pt * g1 * p2 * ig2)
        h13 += ct * (p1 * p3 * ig + pt * ig - pt * g1 * p3 * ig2)
        h22 += ct * p2 * p2 * ig
        h23 += ct * p2 * p3 * ig
        h33 += ct * p3 * p3 * ig
        for a in range(4):
            da = l if (a & 1) else 1.0
            ix = 4 * k + 2 * a
            for b in range(a + 1):
                db = l if (b & 1) else 1.0
                pp = da * db * sp[a] * sp[b]
                ph = da * db * sp[a] * sh[b]
                hp = da * db * sh[a] * sp[b]
                hh = da * db * sh[a] * sh[b]
                off = 2 * (a - b)
                band[ix, off] += pp * h00 + ph * h02 + hp * h02 + hh * h22        # (x_a, x_b)
                band[ix + 1, off] += pp * h11 + ph * h13 + hp * h13 + hh * h33    # (z_a, z_b)
                band[ix + 1, off + 1] += pp * h01 + ph * h12 + hp * h03 + hh * h23  # (z_a, x_b)
                if b < a:
                    band[ix, off - 1] += pp * h01 + ph * h03 + hp * h12 + hh * h23  # (x_a, z_b)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _stretch_rate(w, k0, k1, l, ld, paper, slack, d):
    """Σ ṡ_k over the elements [k0, k1) of one body that carry axial force (with slack,
    those longer than TAUT × their rest length l; else all): ṡ the rate of the element's
    length measure s (the mean length √(eᵀK̄_l e), or the chord with paper), from the node
    arrays of q in w[0:2d] and of v in w[row_v(d):row_v(d) + 2d];
    ė = (v_k, l̇ r'_k + l v'_k, …); s into w[row_s(d), k] on the way (_axial_rows takes it
    from there).  Unit-stride and branch-free; each element's ṡ goes to the row of r2
    (free until _axial_rows) and is summed in a loop of its own (_row_sum), so the order of
    the sum does not depend on d (the planar line in the spatial model gives the planar
    model's numbers to the bit).  d is a literal."""
    d = literally(d)
    rs = row_s(d)
    rv = row_v(d)
    rr = row_el(d) + 3 * d
    pf = 1.0 if paper else 0.0
    for kk in range(k0, k1):
        k = np.uint64(kk)
        k1u = k + np.uint64(1)
        d2 = dab = aabb = ab = -0.0
        dd = ddab = dabd = aadd = abd = -0.0
        for c in range(d):
            dx = w[c, k1u] - w[c, k]
            ax = l * w[d + c, k]
            bx = l * w[d + c, k1u]
            ddx = w[rv + c, k1u] - w[rv + c, k]
            dax = ld * w[d + c, k] + l * w[rv + d + c, k]
            dbx = ld * w[d + c, k1u] + l * w[rv + d + c, k1u]
            d2 += dx * dx
            dab += dx * (ax + bx)
            aabb += ax * ax + bx * bx
            ab += ax * bx
            dd += dx * ddx
            ddab += ddx * (ax + bx) + dx * (dax + dbx)
            aadd += ax * dax + bx * dbx
            abd += dax * bx + ax * dbx
        s2 = (36.0 * d2 - 6.0 * dab + 4.0 * aabb - 2.0 * ab) * (1.0 / 30.0)
        # s ṡ = ½ d(s²)/dt
        ds2 = (36.0 * dd - 3.0 * ddab + 4.0 * aadd - abd) * (1.0 / 30.0)
        s = np.sqrt(pf * d2 + (1.0 - pf) * s2)
        w[rs, k] = s                             # for _axial_rows
        on = 1.0 - slack * (0.0 if s > TAUT * l else 1.0)
        w[rr, k] = on * (pf * dd + (1.0 - pf) * ds2) / s
    return _row_sum(w, rr, k0, k1)


@njit(cache=True, **_FAST, fastmath={"contract", "reassoc"}, error_model="numpy")
def _row_sum(w, row, k0, k1):
    """Σ w[row, k0:k1] (vectorised: with reassociation; 0.93 µs for 40 elements summed in
    order, 0.1 µs so)."""
    out = 0.0
    for kk in range(k0, k1):
        out += w[row, np.uint64(kk)]
    return out


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _length_gradients(w, k0, k1, l, paper, slack, d):
    """∂s/∂e of each taut element of [k0, k1) (rows r0, a, r1, b of each direction in turn;
    0 for a slack one) into w[row_grad(d):row_grad(d) + 3d], from the node arrays of q in
    w[0:2d]: the chord's (paper) or the mean length's (K̄_l e)/s.  d is a literal."""
    d = literally(d)
    rg = row_grad(d)
    pf = 1.0 if paper else 0.0
    mb = 1.0 - pf
    for kk in range(k0, k1):
        k = np.uint64(kk)
        k1u = k + np.uint64(1)
        d2 = dab = aabb = ab = -0.0
        for c in range(d):
            dx = w[c, k1u] - w[c, k]
            ax = l * w[d + c, k]
            bx = l * w[d + c, k1u]
            d2 += dx * dx
            dab += dx * (ax + bx)
            aabb += ax * ax + bx * bx
            ab += ax * bx
        s2 = (36.0 * d2 - 6.0 * dab + 4.0 * aabb - 2.0 * ab) * (1.0 / 30.0)
        s = np.sqrt(pf * d2 + mb * s2)
        cf = (1.0 - slack * (0.0 if s > TAUT * l else 1.0)) / s
        for c in range(d):
            dx = w[c, k1u] - w[c, k]
            ax = l * w[d + c, k]
            bx = l * w[d + c, k1u]
            w[rg + 3 * c, k] = cf * (-pf * dx + mb * (-36.0 * dx + 3.0 * (ax + bx)) * (1.0 / 30.0))
            w[rg + 3 * c + 1, k] = cf * mb * (-3.0 * dx + 4.0 * ax - bx) * (1.0 / 30.0)
            w[rg + 3 * c + 2, k] = cf * mb * (-3.0 * dx - ax + 4.0 * bx) * (1.0 / 30.0)


@njit(cache=True, **_FAST, fastmath={"contract", "reassoc"}, error_model="numpy")
def _mobility_interior(w, k0, k1, l, m, d):
    """Σ over the nodes k0+1 … k1−1 inside one body (element mass m, length l) of
    |g_pos|²/m_pos + |g_slope|²/m_slope, g the sum of the two elements' ∂s/∂q at the node
    (w[row_grad(d):], _length_gradients); lumped masses 2 × 156/420 m and 2 × 4/420 m l².
    Unit-stride and branch-free: the loop is vectorised.  d is a literal."""
    d = literally(d)
    rg = row_grad(d)
    ip = 420.0 / (2.0 * 156.0 * m)
    isl = 420.0 / (2.0 * 4.0 * m * l * l)
    out = 0.0
    for kk in range(k0 + 1, k1):
        k = np.uint64(kk)
        p = k - np.uint64(1)
        for c in range(d):
            gx = w[rg + 3 * c, p] - w[rg + 3 * c, k]
            hx = l * (w[rg + 3 * c + 2, p] + w[rg + 3 * c + 1, k])
            out += gx * gx * ip + hx * hx * isl
    return out


@njit(cache=True, **_FAST, error_model="numpy")
def _damping_mobility(w, P, I, lens, d):
    """gᵀ M⁻¹ g (lumped M) of the line's damping, g = ∂S/∂q the gradient of the taut
    elements' total length (from w[row_grad(d):], _length_gradients): the line's dashpot
    c/L acts at the rate (c/L) gᵀM⁻¹g.  Along a straight or smoothly curved taut line g
    telescopes to the payload's row (a rate 2ζω₁); where taut and slack elements alternate
    it does not, and the dashpot becomes one of each taut element's light nodes
    (_element_forces limits it).  The top node is prescribed; the junction and the bottom
    node are taken on their own.  d is a literal."""
    d = literally(d)
    rg = row_grad(d)
    na = I[I_NA]
    ne = na + I[I_NB]
    la = lens[W_LA]
    ma = P[P_RHOA] * la
    out = _mobility_interior(w, 0, na, la, ma, d)
    if ne > na:
        lb = lens[W_LB]
        mb = P[P_RHOA_B] * lb
        out += _mobility_interior(w, na, ne, lb, mb, d)
        # the junction: A's last element ends there, B's first starts there
        k, p = na, na - 1
        gg = hh = 0.0
        for c in range(d):
            gx = w[rg + 3 * c, p] - w[rg + 3 * c, k]
            hx = la * w[rg + 3 * c + 2, p] + lb * w[rg + 3 * c + 1, k]
            gg += gx * gx
            hh += hx * hx
        out += (gg * 420.0 / (156.0 * (ma + mb))
                + hh * 420.0 / (4.0 * (ma * la * la + mb * lb * lb)))
        lend, mend = lb, mb
    else:
        lend, mend = la, ma
    # the bottom node: the last element's end (and the payload)
    p = ne - 1
    mass = mend * (156.0 / 420.0) + (P[P_MP] if I[I_BOTTOM] == BOTTOM_PAYLOAD else 0.0)
    gg = hh = 0.0
    for c in range(d):
        gx = w[rg + 3 * c, p]
        hx = lend * w[rg + 3 * c + 2, p]
        gg += gx * gx
        hh += hx * hx
    out += gg / mass + hh * 420.0 / (4.0 * mend * lend * lend)
    return out


@njit(cache=True, **_FAST, error_model="numpy")
def _damping_limit(q, P, I, W, w, h):
    """The line's damping coefficient for an explicit step from the state q (its body
    lengths in W[W_LA:W_ALPHA + 1]): P[P_DAMP], held to h (c/L) gᵀM⁻¹g ≤ DAMP_CFL (the dashpot
    rate at which RK4 and Verlet stay stable with a margin; only where taut and slack
    elements alternate does it bind), h the integrator's stability limit of the taut line
    (P[P_HSTAB]; the step h in hand until that is known), so the damping does not change
    with the step a run takes.  Once a step, not once a right-hand side (the gradients and
    the mobility cost as much as the axial pass)."""
    if q.shape[1] == 2:
        mob = _damping_rate(q, P, I, W, w, 2)
    else:
        mob = _damping_rate(q, P, I, W, w, 3)
    if P[P_HSTAB] > 0.0:
        h = P[P_HSTAB]
    damp = P[P_DAMP]
    if h * damp * mob > DAMP_CFL * P[P_L]:
        damp = DAMP_CFL * P[P_L] / (h * mob)
    return damp


@njit(cache=True, **_FAST, error_model="numpy")
def _damping_rate(q, P, I, W, w, d):
    """gᵀM⁻¹g of the state q (_damping_mobility), d a literal."""
    d = literally(d)
    na = I[I_NA]
    ne = na + I[I_NB]
    paper = I[I_AXIAL] == AXIAL_PAPER
    slack = 1.0 if I[I_SLACK] else 0.0
    _node_arrays(q, w, 0, ne + 1, d)
    _length_gradients(w, 0, na, W[W_LA], paper, slack, d)
    if ne > na:
        _length_gradients(w, na, ne, W[W_LB], paper, slack, d)
    return _damping_mobility(w, P, I, W, d)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _gather_rows(f, w, ne, d):
    """f <- −(Tᵀ-assembled element rows) of all ne elements (_axial_rows), every row of f
    written: node i takes element i's rows 0, 1 and element i − 1's rows 2, 3, so there is
    no zeroing pass and no read-modify-write chain between neighbouring elements.  d is a
    literal."""
    d = literally(d)
    r0r = row_el(d)
    r1r = r0r + d
    r3r = r0r + 2 * d
    r2r = r0r + 3 * d
    z = d - 1
    for c in range(d):
        f[0, c] = -w[r0r + c, 0]
        f[1, c] = -w[r1r + c, 0]
    for ii in range(1, ne):
        i = np.uint64(ii)
        p = i - np.uint64(1)
        for c in range(z):
            f[2 * i, c] = w[r0r + c, p] - w[r0r + c, i]
        f[2 * i, z] = w[r2r, p] - w[r0r + z, i]
        for c in range(d):
            f[2 * i + 1, c] = -w[r3r + c, p] - w[r1r + c, i]
    e = ne - 1
    for c in range(z):
        f[2 * ne, c] = w[r0r + c, e]
    f[2 * ne, z] = w[r2r, e]
    for c in range(d):
        f[2 * ne + 1, c] = -w[r3r + c, e]


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _gather_rows_ale(f, w, ne, d):
    """_gather_rows with the ALE rows of _ale_rows (w[row_ale(d):row_ale(d) + 4d]) added in
    the same pass.  d is a literal."""
    d = literally(d)
    r0r = row_el(d)
    r1r = r0r + d
    r3r = r0r + 2 * d
    r2r = r0r + 3 * d
    ra = row_ale(d)
    z = d - 1
    for c in range(d):
        f[0, c] = w[ra + 4 * c, 0] - w[r0r + c, 0]
        f[1, c] = w[ra + 4 * c + 1, 0] - w[r1r + c, 0]
    for ii in range(1, ne):
        i = np.uint64(ii)
        p = i - np.uint64(1)
        for c in range(z):
            f[2 * i, c] = ((w[r0r + c, p] - w[r0r + c, i])
                           + (w[ra + 4 * c, i] + w[ra + 4 * c + 2, p]))
        f[2 * i, z] = (w[r2r, p] - w[r0r + z, i]) + (w[ra + 4 * z, i] + w[ra + 4 * z + 2, p])
        for c in range(d):
            f[2 * i + 1, c] = ((-w[r3r + c, p] - w[r1r + c, i])
                               + (w[ra + 4 * c + 1, i] + w[ra + 4 * c + 3, p]))
    e = ne - 1
    for c in range(z):
        f[2 * ne, c] = w[r0r + c, e] + w[ra + 4 * c + 2, e]
    f[2 * ne, z] = w[r2r, e] + w[ra + 4 * z + 2, e]
    for c in range(d):
        f[2 * ne + 1, c] = w[ra + 4 * c + 3, e] - w[r3r + c, e]


@njit(cache=True, **_FAST, error_model="numpy")
def _shape4(x):
    return 1 - 3 * x * x + 2 * x**3, x - 2 * x * x + x**3, 3 * x * x - 2 * x**3, -x * x + x**3


@njit(cache=True, **_FAST, error_model="numpy")
def _dshape4(x):
    return -6 * x + 6 * x * x, 1 - 4 * x + 3 * x * x, 6 * x - 6 * x * x, -2 * x + 3 * x * x


@njit(cache=True, **_FAST, error_model="numpy")
def _fluid_at(P, fluid, z, c, nd):
    """Direction c of the velocity of the fluid (FLUID_AIR: the wind, FLUID_WATER: the
    current) at height z: uniform (P[P_WIND:], P[P_CUR:]), or from the current's depth table
    (rows (z, horizontal velocity), piecewise linear in z, held beyond its ends; no vertical
    part)."""
    if fluid == FLUID_AIR:
        return P[P_WIND + c]
    m = int(P[P_CUR_N])
    if m == 0:
        return P[P_CUR + c]
    if c == nd - 1:
        return 0.0
    t0 = P_CUR_TAB
    if m == 1 or z <= P[t0]:
        return P[t0 + 1 + c]
    last = t0 + CUR_ROW * (m - 1)
    if z >= P[last]:
        return P[last + 1 + c]
    j = t0
    while P[j + CUR_ROW] < z:
        j += CUR_ROW
    u = (z - P[j]) / (P[j + CUR_ROW] - P[j])
    return P[j + 1 + c] + u * (P[j + CUR_ROW + 1 + c] - P[j + 1 + c])


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy", inline="always")
def _element_rates(q, v, i0, l, ld, c):
    """(e, ė) of direction c of the element whose first row is i0: e = T q,
    ė = Ṫ q + T q̇."""
    e = (q[i0, c], l * q[i0 + 1, c], q[i0 + 2, c], l * q[i0 + 3, c])
    ed = (v[i0, c], ld * q[i0 + 1, c] + l * v[i0 + 1, c], v[i0 + 2, c],
          ld * q[i0 + 3, c] + l * v[i0 + 3, c])
    return e, ed


@njit(cache=True, **_FAST, error_model="numpy")
def _drag_segment(q, v, P, k, l, ld, joff, xa, xb, rho, cdn, cdt, fluid, f):
    """_drag_segment_d for the dimension of q."""
    if q.shape[1] == 2:
        _drag_segment_d(q, v, P, k, l, ld, joff, xa, xb, rho, cdn, cdt, fluid, f, 2)
    else:
        _drag_segment_d(q, v, P, k, l, ld, joff, xa, xb, rho, cdn, cdt, fluid, f, 3)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _drag_segment_d(q, v, P, k, l, ld, joff, xa, xb, rho, cdn, cdt, fluid, f, d):
    """Morison drag per unit length, −½ρD C_dn |u_n| u_n − ½ρπD C_dt |u_t| u_t, on the part
    ξ ∈ [xa, xb] of element k, u = the material's velocity relative to the fluid (the wind or
    the current, _fluid_at) split into its parts normal and tangential to the line, by
    3-point Gauss quadrature; the material's velocity is S ė − c(ξ) S_ξ e
    (ė = Ṫ q + T q̇; c = (l̇/l)(j + ξ), j = k + joff the element's index from its body's fixed
    end, as in _ale_rows): the nodes of a body whose length changes slide along the
    material, and a drag on the mesh point's velocity would pull on a line at rest (0.08 N,
    2.5 % of a hovering pull, under 0.5 m waves).  Every direction of q: the columns a, b, c
    are (x, z, −) in the planar model and (x, y, z) in the spatial one (the missing one
    zero); the fluid's velocity at the height of each Gauss point with a depth table, else
    once.  d (the dimension of q) is a literal: the planar model computes nothing of the
    third direction (zeros carried through cost it 35 % of the drag)."""
    d = literally(d)
    nd = d
    three = d == 3
    diameter = P[P_DIAM]
    cn = 0.5 * rho * diameter * cdn
    ct = 0.5 * rho * np.pi * diameter * cdt
    table = fluid == FLUID_WATER and P[P_CUR_N] > 0.0
    i0 = 2 * k
    ea, eda = _element_rates(q, v, i0, l, ld, 0)
    eb, edb = _element_rates(q, v, i0, l, ld, 1)
    # the uniform velocity (0 with a depth table: then at each Gauss point)
    base = P_WIND if fluid == FLUID_AIR else P_CUR
    ua = P[base]
    ub = P[base + 1]
    uc = P[base + 2] if three else 0.0
    zc = 2 if three else 1                       # the vertical's column (depth table)
    span = xb - xa
    for gp in range(3):
        x = xa + span * _GX[gp]
        s = _shape4(x)
        sd = _dshape4(x)
        cm = (ld / l) * (k + joff + x)
        ta = sd[0] * ea[0] + sd[1] * ea[1] + sd[2] * ea[2] + sd[3] * ea[3]
        tb = sd[0] * eb[0] + sd[1] * eb[1] + sd[2] * eb[2] + sd[3] * eb[3]
        va = s[0] * eda[0] + s[1] * eda[1] + s[2] * eda[2] + s[3] * eda[3] - cm * ta
        vb = s[0] * edb[0] + s[1] * edb[1] + s[2] * edb[2] + s[3] * edb[3] - cm * tb
        tc = vc = 0.0
        if three:           # the third direction from q and v here: in the planar model
            ec, edc = _element_rates(q, v, i0, l, ld, 2)     # nothing more is live
            tc = sd[0] * ec[0] + sd[1] * ec[1] + sd[2] * ec[2] + sd[3] * ec[3]
            vc = s[0] * edc[0] + s[1] * edc[1] + s[2] * edc[2] + s[3] * edc[3] - cm * tc
        if table:
            zp = (s[0] * q[i0, zc] + s[1] * l * q[i0 + 1, zc] + s[2] * q[i0 + 2, zc]
                  + s[3] * l * q[i0 + 3, zc])
            ua = _fluid_at(P, fluid, zp, 0, nd)
            ub = _fluid_at(P, fluid, zp, 1, nd)
            uc = _fluid_at(P, fluid, zp, 2, nd) if three else 0.0
        # (every term of the third direction under `three`: IEEE arithmetic keeps x + 0·y,
        # so zeros carried through would cost the planar model their flops)
        va -= ua
        vb -= ub
        tn2 = ta * ta + tb * tb
        if three:
            vc -= uc
            tn2 += tc * tc
        it = 1.0 / np.sqrt(tn2)
        ta *= it
        tb *= it
        vt = va * ta + vb * tb
        if three:
            tc *= it
            vt += vc * tc
        na = va - vt * ta
        nb = vb - vt * tb
        vn2 = na * na + nb * nb
        nc = 0.0
        if three:
            nc = vc - vt * tc
            vn2 += nc * nc
        tt = ct * abs(vt) * vt
        cv = cn * np.sqrt(vn2)
        fa = -cv * na - tt * ta
        fb = -cv * nb - tt * tb
        fc = -cv * nc - tt * tc
        wl = _GW[gp] * span * l
        for r in range(4):
            sa = wl * s[r] * (l if (r & 1) else 1.0)          # Tᵀ: slope rows × l
            f[i0 + r, 0] += sa * fa
            f[i0 + r, 1] += sa * fb
            if three:
                f[i0 + r, 2] += sa * fc


@njit(cache=True, **_FAST, error_model="numpy")
def _drag(q, v, P, k0, k1, l, ld, joff, rho, cdn, cdt, fluid, f):
    """Drag on the whole of the elements [k0, k1) (see _drag_segment)."""
    if q.shape[1] == 2:
        for k in range(k0, k1):
            _drag_segment_d(q, v, P, k, l, ld, joff, 0.0, 1.0, rho, cdn, cdt, fluid, f, 2)
    else:
        for k in range(k0, k1):
            _drag_segment_d(q, v, P, k, l, ld, joff, 0.0, 1.0, rho, cdn, cdt, fluid, f, 3)


@njit(cache=True, **_FAST, error_model="numpy")
def _submerged_interval(q, k, l, level):
    """The part [a, b] ⊂ [0, 1] of element k below the water line (a = b: none), from the
    sign of z − level at its ends and a bisection of the cubic z(ξ) in between.  One crossing
    an element at most: an element dipping under the surface between two dry ends counts as
    dry."""
    i0 = 2 * k
    z = q.shape[1] - 1
    e = (q[i0, z] - level, l * q[i0 + 1, z], q[i0 + 2, z] - level, l * q[i0 + 3, z])
    if e[0] < 0.0 and e[2] < 0.0:
        return 0.0, 1.0
    if e[0] >= 0.0 and e[2] >= 0.0:
        return 0.0, 0.0
    lo, hi = 0.0, 1.0
    wet_lo = e[0] < 0.0
    for _ in range(52):
        mid = 0.5 * (lo + hi)
        s = _shape4(mid)
        z = s[0] * e[0] + s[1] * e[1] + s[2] * e[2] + s[3] * e[3]
        if (z < 0.0) == wet_lo:
            lo = mid
        else:
            hi = mid
    xc = 0.5 * (lo + hi)
    return (0.0, xc) if wet_lo else (xc, 1.0)


@njit(cache=True, **_FAST, error_model="numpy")
def _crossing_xi(q, k, l, level):
    """(wet from, wet to) ⊂ [0, 1] of element k as _submerged_interval, by Newton on the cubic
    z(ξ) − level from the chord's root (4 iterations, kept in [0, 1]): a handful of
    operations where the bisection takes 52 steps, for the elements at the junction, which
    _medium_by_position looks at on every right-hand side."""
    i0 = 2 * k
    z = q.shape[1] - 1
    e0 = q[i0, z] - level
    e1 = l * q[i0 + 1, z]
    e2 = q[i0 + 2, z] - level
    e3 = l * q[i0 + 3, z]
    if e0 < 0.0 and e2 < 0.0:
        return 0.0, 1.0
    if e0 >= 0.0 and e2 >= 0.0:
        return 0.0, 0.0
    x = e0 / (e0 - e2)
    for _ in range(4):
        s = _shape4(x)
        d = _dshape4(x)
        z = s[0] * e0 + s[1] * e1 + s[2] * e2 + s[3] * e3
        dz = d[0] * e0 + d[1] * e1 + d[2] * e2 + d[3] * e3
        if dz != 0.0:
            x = min(max(x - z / dz, 0.0), 1.0)
    return (0.0, x) if e0 < 0.0 else (x, 1.0)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _buoyancy_segment(q, k, l, xa, xb, c, f):
    """c ∫_xa^xb S dξ on the vertical rows of element k (c: the upward force over the whole
    element; 4-point Gauss, exact for the cubic shape functions)."""
    i0 = 2 * k
    z = q.shape[1] - 1
    span = xb - xa
    if span <= 0.0:
        return
    for gp in range(4):
        s = _shape4(xa + span * _G4X[gp])
        w = c * span * _G4W[gp]
        f[i0, z] += w * s[0]
        f[i0 + 1, z] += w * l * s[1]
        f[i0 + 2, z] += w * s[2]
        f[i0 + 3, z] += w * l * s[3]


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _split_element_loads(q, v, P, k, l, ld, joff, a, b, f):
    """The loads of element k split at the water line (DESIGN §2.5): buoyancy and water drag
    on its wet part [a, b], air drag on the rest."""
    if b > a:
        _buoyancy_segment(q, k, l, a, b, P[P_RHOW] * np.pi * P[P_DIAM] ** 2 / 4.0 * P[P_G] * l,
                          f)
        _drag_segment(q, v, P, k, l, ld, joff, a, b, P[P_RHOW], P[P_WCDN], P[P_WCDT],
                      FLUID_WATER, f)
    if P[P_AIR_RHO] > 0.0:
        if a > 0.0:
            _drag_segment(q, v, P, k, l, ld, joff, 0.0, a, P[P_AIR_RHO], P[P_ACDN],
                          P[P_ACDT], FLUID_AIR, f)
        if b < 1.0:
            _drag_segment(q, v, P, k, l, ld, joff, max(a, b), 1.0, P[P_AIR_RHO], P[P_ACDN],
                          P[P_ACDT], FLUID_AIR, f)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _medium_by_position(q, v, P, I, lens, f):
    """VB-VFE with body B in water (WATER_BODY_B): the bodies are a mesh device, the media
    follow the water line.  Where the junction is not on it (a crossing faster than the
    tracker, waves), an element of body B above the water, or of body A below it, gets the
    loads of the conventional split at the crossing (_split_element_loads) in place of its
    body's (taken off again by the same quadrature, so the two agree to round-off).  Walks
    from the junction outwards and stops at the first element wholly in its body's own
    medium, so on the line it looks at one element a body.  The added mass stays with body
    B (its mass matrix is constant: that is the method)."""
    na = I[I_NA]
    ne = na + I[I_NB]
    h = P[P_HW]
    rair = P[P_AIR_RHO]
    for k in range(na, ne):                     # body B, down from the junction
        l = lens[W_LB]
        a, b = _crossing_xi(q, k, l, h)
        if a == 0.0 and b == 1.0:
            break
        # off: the buoyancy folded into its weight and the water drag of _drag
        _buoyancy_segment(q, k, l, 0.0, 1.0, -P[P_RHOW] * np.pi * P[P_DIAM] ** 2 / 4.0
                          * P[P_G] * l, f)
        _drag_segment(q, v, P, k, l, lens[W_LDB], -ne, 0.0, 1.0, -P[P_RHOW], P[P_WCDN],
                      P[P_WCDT], FLUID_WATER, f)
        _split_element_loads(q, v, P, k, l, lens[W_LDB], -ne, a, b, f)
    for kk in range(na):                        # body A, up from the junction
        k = na - 1 - kk
        l = lens[W_LA]
        a, b = _crossing_xi(q, k, l, h)
        if b <= a:
            break
        if rair > 0.0:                          # off: the air drag of _drag
            _drag_segment(q, v, P, k, l, lens[W_LDA], 0, 0.0, 1.0, -rair, P[P_ACDN],
                          P[P_ACDT], FLUID_AIR, f)
        _split_element_loads(q, v, P, k, l, lens[W_LDA], 0, a, b, f)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _split_loads(q, v, P, I, lens, f, w):
    """Conventional reference (one body, fixed mesh; DESIGN §2.5): buoyancy and water drag on
    the part of each element below the water line, air drag on the rest, by quadrature split
    at the crossing.  The parts go to w[ROW_WET_FROM, k], w[ROW_WET_TO, k] for the added mass of
    _split_mass."""
    ne = I[I_NA]
    l = lens[W_LA]
    h = P[P_HW]
    rw = row_wet(q.shape[1])
    for k in range(ne):
        a, b = _submerged_interval(q, k, l, h)
        w[rw, k] = a
        w[rw + 1, k] = b
        _split_element_loads(q, v, P, k, l, 0.0, 0, a, b, f)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _split_mass(P, I, W, w, mass, nd):
    """Conventional reference: M(t) = Σ m Tᵀ (M̄ + C_a (ρ_w/ρ) ∫_a^b SᵀS dξ) T + payload, with
    the wet part [a, b] of each element from _split_loads; refactorised at every evaluation
    (the cost the VB-VFE split avoids).  Keeps the original top row in
    W[W_TOP_ROW:W_TOP_ROW + 4].  nd: the dimension (the layout of w)."""
    ne = I[I_NA]
    n = 2 * (ne + 1)
    l = W[W_LA]
    m = P[P_RHOA] * l
    ratio = (P[P_RHOA_B] - P[P_RHOA]) / P[P_RHOA]       # C_a ρ_w A / (ρ A)
    mb = mass[:, M_BAND:M_BAND + 4]
    for i in range(n):
        for j in range(4):
            mb[i, j] = 0.0
    rw = row_wet(nd)
    for k in range(ne):
        a = w[rw, k]
        b = w[rw + 1, k]
        i0 = 2 * k
        for r in range(4):
            tr = l if (r & 1) else 1.0
            for c in range(r + 1):
                tc = l if (c & 1) else 1.0
                mb[i0 + r, r - c] += m * tr * _M[r, c] * tc
        if b > a and ratio != 0.0:
            span = b - a
            for gp in range(4):
                s = _shape4(a + span * _G4X[gp])
                c0 = m * ratio * span * _G4W[gp]
                for r in range(4):
                    tr = l if (r & 1) else 1.0
                    for c in range(r + 1):
                        tc = l if (c & 1) else 1.0
                        mb[i0 + r, r - c] += c0 * tr * s[r] * s[c] * tc
    ib = 2 * ne
    if I[I_BOTTOM] == BOTTOM_PAYLOAD:
        mb[ib, 0] += P[P_MP]
    for j in range(4):
        W[W_TOP_ROW + j] = mb[j, j]              # M[0, j] = M[j, 0]
    mb[0, 0] = 1.0
    for j in range(1, 4):
        mb[j, j] = 0.0
    if I[I_BOTTOM] == BOTTOM_PINNED:
        mb[ib, 0] = 1.0
        for j in range(1, 4):
            mb[ib, j] = 0.0
        mb[ib + 1, 1] = 0.0
    _factor(mb, mass, 0, n)


@njit(cache=True, **_FAST, error_model="numpy")
def submerged_fraction(depth, size):
    """Share of a payload of the given size under water when its centre is `depth` below
    the surface: a C¹ smooth step over one size (0 above, 1 below)."""
    if size <= 0.0:
        return 1.0 if depth > 0.0 else (0.5 if depth == 0.0 else 0.0)
    x = depth / size + 0.5
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    return x * x * (3.0 - 2.0 * x)


@njit(cache=True, **_FAST, error_model="numpy")
def _payload_forces(q, v, P, I, f):
    """Buoyancy ρ_w V g φ and drag −½ ρ C_d A |v| v on the payload at the bottom node, with
    φ the submerged fraction (smooth over the payload's size, a sphere of volume V) and
    ρ = φ ρ_w + (1 − φ) ρ_air."""
    ib = 2 * (I[I_NA] + I[I_NB])
    nd = q.shape[1]
    z = nd - 1
    phi = 0.0
    if I[I_WATER] != WATER_NONE:
        vol = P[P_PVOL]
        size = (6.0 * vol / np.pi) ** (1.0 / 3.0)
        phi = submerged_fraction(P[P_HW] - q[ib, z], size)
        f[ib, z] += P[P_RHOW] * vol * P[P_G] * phi
    rho = phi * P[P_RHOW] + (1.0 - phi) * P[P_AIR_RHO]
    c = 0.5 * rho * P[P_PCD] * P[P_PAREA]
    if c != 0.0:
        # the velocity relative to the fluid around it: the current's and the wind's,
        # weighted by their densities' shares of ρ (what the two parts of the drag add to)
        wr = phi * P[P_RHOW] / rho if rho > 0.0 else 0.0
        zp = q[ib, z]
        u0 = v[ib, 0] - (wr * _fluid_at(P, FLUID_WATER, zp, 0, nd)
                         + (1.0 - wr) * _fluid_at(P, FLUID_AIR, zp, 0, nd))
        u1 = v[ib, 1] - (wr * _fluid_at(P, FLUID_WATER, zp, 1, nd)
                         + (1.0 - wr) * _fluid_at(P, FLUID_AIR, zp, 1, nd))
        u2 = 0.0
        if nd == 3:
            u2 = v[ib, 2] - (wr * _fluid_at(P, FLUID_WATER, zp, 2, nd)
                             + (1.0 - wr) * _fluid_at(P, FLUID_AIR, zp, 2, nd))
        cs = c * np.sqrt(u0 * u0 + u1 * u1 + u2 * u2)
        f[ib, 0] -= cs * u0
        f[ib, 1] -= cs * u1
        if nd == 3:
            f[ib, 2] -= cs * u2


@njit(cache=True, **_FAST, error_model="numpy")
def _node_arrays(x, w, r0, nn, d):
    """w[r0:r0 + 2d, :nn] <- the node arrays of the state rows x (n, d): the positions of
    each direction, then its slopes.  d is a literal."""
    d = literally(d)
    for ii in range(nn):
        i = np.uint64(ii)
        for c in range(d):
            w[r0 + c, i] = x[2 * i, c]
            w[r0 + d + c, i] = x[2 * i + 1, c]


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _element_forces(q, v, P, I, lens, f, tension, w, ale):
    """f <- generalised forces of the right-hand side (one column a direction), without the
    VFE inertia terms (_vfe_velocity_terms); tension[k] <- axial tension of element k;
    w (NW_ROWS, n) is scratch.  Gravity (less buoyancy in water), axial (Eq. 17 as printed,
    or the mean length s), bending, drag and the payload; with ale the ALE terms too
    (_ale_rows).  The line's own forces come from _line_forces, compiled for the dimension
    of q; drag and the payload are added after."""
    if q.shape[1] == 2:
        _line_forces(q, v, P, I, lens, f, tension, w, ale, 2)
    else:
        _line_forces(q, v, P, I, lens, f, tension, w, ale, 3)
    na = I[I_NA]
    ne = na + I[I_NB]
    la = lens[W_LA]
    water = I[I_WATER] == WATER_BODY_B
    if I[I_WATER] == WATER_SPLIT:
        _split_loads(q, v, P, I, lens, f, w)
    elif P[P_AIR_RHO] > 0.0:
        _drag(q, v, P, 0, na, la, lens[W_LDA], 0, P[P_AIR_RHO], P[P_ACDN], P[P_ACDT],
              FLUID_AIR, f)
    if ne > na:
        lb = lens[W_LB]
        if water:
            _drag(q, v, P, na, ne, lb, lens[W_LDB], -ne, P[P_RHOW], P[P_WCDN], P[P_WCDT],
                  FLUID_WATER, f)
            _medium_by_position(q, v, P, I, lens, f)
        elif P[P_AIR_RHO] > 0.0:
            _drag(q, v, P, na, ne, lb, lens[W_LDB], -ne, P[P_AIR_RHO], P[P_ACDN], P[P_ACDT],
                  FLUID_AIR, f)
    if I[I_BOTTOM] == BOTTOM_PAYLOAD:
        f[2 * ne, q.shape[1] - 1] -= P[P_MP] * P[P_G]
        _payload_forces(q, v, P, I, f)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _line_forces(q, v, P, I, lens, f, tension, w, ale, d):
    """The line's own forces into f (every row written): gravity (less buoyancy in body B in
    water), axial, bending, the line's damping and, with ale, the ALE terms.  The state is
    copied to node arrays, the element rows computed in vectorised loops (_axial_rows,
    _ale_rows), then gathered into f per node in one pass (_gather_rows, _gather_rows_ale).
    Straight-line calls, one per body: with a loop over the bodies around them the compiler
    stopped vectorising (0.67 µs -> 0.32 µs at N = 40).  d is a literal (2 or 3): every loop
    over the directions is unrolled."""
    d = literally(d)
    na = I[I_NA]
    ne = na + I[I_NB]
    rhoa = P[P_RHOA]
    g = P[P_G]
    ea = P[P_EA]
    ei = P[P_EI]
    curv = I[I_BENDING] == BENDING_CURVATURE
    eil = 0.0 if curv else ei                    # the linear bending of _axial_rows
    paper = I[I_AXIAL] == AXIAL_PAPER
    slack = 1.0 if I[I_SLACK] else 0.0
    damp = P[P_DAMP]
    _node_arrays(q, w, 0, ne + 1, d)
    if ale or damp > 0.0:                        # v's node arrays: ALE terms and damping
        _node_arrays(v, w, row_v(d), ne + 1, d)
    water = I[I_WATER] == WATER_BODY_B
    la = lens[W_LA]
    nv = 0.0
    if damp > 0.0:
        # Kelvin–Voigt on the mean strain rate of the line, ε̄̇ = Σ ṡ / L over its taut
        # elements (DESIGN §2.6): the slow axial modes (a payload bouncing on the line) are
        # damped as a material would damp them, the element-scale waves are not (they would
        # set the explicit step).  Over L, not over the taut length: one element taut in a
        # slack line is then damped by c/L, not as a dashpot c/l of its own (that is a
        # 4c/(ρA l²) rate, 20× above RK4's step on the snap)
        rate = _stretch_rate(w, 0, na, la, lens[W_LDA], paper, slack, d)
        if ne > na:
            rate += _stretch_rate(w, na, ne, lens[W_LB], lens[W_LDB], paper, slack, d)
        # an explicit step holds c to what it can take (_damping_limit, once a step)
        if lens[W_STEP] > 0.0:
            damp = lens[W_DAMP]
        nv = damp * rate / P[P_L]
    else:
        _axial_lengths(w, 0, na, la, paper, d)
        if ne > na:
            _axial_lengths(w, na, ne, lens[W_LB], paper, d)
    _axial_rows(w, 0, na, la, ea, eil, rhoa * la * g, tension, nv, slack, d)
    if d == 2 and curv:                          # planar only (Tether refuses it in 3D)
        _curvature_rows(w, 0, na, la, ei)
    if ne > na:
        lb = lens[W_LB]
        # body B in water: buoyancy ρ_w A g folded into its weight
        area = np.pi * P[P_DIAM] ** 2 / 4.0
        mgb = lb * g * (rhoa - (P[P_RHOW] * area if water else 0.0))
        _axial_rows(w, na, ne, lb, ea, eil, mgb, tension, nv, slack, d)
        if d == 2 and curv:
            _curvature_rows(w, na, ne, lb, ei)
    if ale:
        # a body at rest (l̇ = 0) gives r = 0: zero rows
        # (one call a direction, written out: a loop over them around the calls cost 5 %
        # of a VB-VFE step)
        ma = rhoa * la
        _ale_rows(w, 0, 0, na, 0, la, lens[W_LDA], ma, d)
        _ale_rows(w, 1, 0, na, 0, la, lens[W_LDA], ma, d)
        if d == 3:
            _ale_rows(w, 2, 0, na, 0, la, lens[W_LDA], ma, d)
        if ne > na:
            mb = P[P_RHOA_B] * lens[W_LB]
            _ale_rows(w, 0, na, ne, na - ne, lens[W_LB], lens[W_LDB], mb, d)
            _ale_rows(w, 1, na, ne, na - ne, lens[W_LB], lens[W_LDB], mb, d)
            if d == 3:
                _ale_rows(w, 2, na, ne, na - ne, lens[W_LB], lens[W_LDB], mb, d)
        _gather_rows_ale(f, w, ne, d)
    else:
        _gather_rows(f, w, ne, d)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _vfe_velocity_terms(q, v, P, I, lens, f, ra, rb):
    """The VFE inertia terms of Eq. (16) (ṁ M̄ ė, and 2 m M̄ Ṫ q̇ from ë = T q̈ + 2 Ṫ q̇) as a
    mass-matrix product: per element they are m Tᵀ M̄ T ŷ with ŷ = (r v, 3 r v' + r² q') on
    (position, gradient) rows and r = l̇/l of the element's body.  So M q̈ = F − Σ_i M_i ŷ_i,
    and with ȳ = ŷ of the body that owns each row (A owns the junction) q̈ = M⁻¹ F' − ȳ, where
    F' = F − M_B[:, J] (ŷ_B − ŷ_A)_J + m_p ȳ_bottom e (the payload is no element).
    f <- F' here; ȳ is taken off in the passes of _mass_solve.  No M̄ products per element:
    the terms cost O(1) here and O(n) scalar work there.  ra, rb: l̇/l of A and B."""
    na = I[I_NA]
    ne = na + I[I_NB]
    ja = 2 * na
    if ne > na and ra != rb:
        lb = lens[W_LB]
        for c in range(q.shape[1]):
            d0 = (rb - ra) * v[ja, c]
            d1 = 3.0 * (rb - ra) * v[ja + 1, c] + (rb * rb - ra * ra) * q[ja + 1, c]
            d1 *= lb                               # D_J of body B
            for r in range(4):
                dr = lb if (r & 1) else 1.0
                f[ja + r, c] -= lb * dr * (P[P_JB + 2 * r] * d0 + P[P_JB + 2 * r + 1] * d1)
    if I[I_BOTTOM] == BOTTOM_PAYLOAD:
        ib = 2 * ne
        r = rb if ne > na else ra                  # the body that holds the bottom
        for c in range(q.shape[1]):
            f[ib, c] += P[P_MP] * (r * v[ib, c])


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _ale_rows(w, c, k0, k1, j0, l, ld, m, d):
    """The terms that the material's kinetic energy adds to Eq. (16) when the nodes slide
    along the material (vfe: ale): the material velocity is v = S ė − c(ξ) S_ξ e with
    c = (l̇/l)(j + ξ), j the element's index counted from the body's fixed end (the top for
    A, the bottom for B, negative there).  T = ½ m ∫|v|² dξ gives, on the right-hand side,
    m (C1 − C1ᵀ) ė + m C2 e with C1 = ∫ c Sᵀ S_ξ, C2 = ∫ c² S_ξᵀ S_ξ (the terms in ṁ and Ċ1
    cancel for a constant α).
    Here: the rows of direction c of the elements [k0, k1) of one body into
    w[row_ale(d) + 4c:+4] (the slope rows already × l; gathered by _gather_rows_ale), from
    the node arrays of q in w[0:2d] and of v in w[row_v(d):+2d] (d a literal);
    j = j0 + (k − k0).  Per element the matrices
    r (j CA0 + CA1) (antisymmetric: 6 entries, a..) and r² (j² CB0 + 2 j CB1 + CB2) (b..) are
    formed from their integer entries (420 × the matrices of element.CONV_A, CONV_B: the
    equivalence test checks them); rows 0 and 2 of the CB matrices are opposite, so their
    product depends on e through (e0 − e2, e1, e3) only.  Unit-stride, branch-free: the loop
    is vectorised over the elements (one direction a call: with both in one loop the
    compiler gives up on the many runtime alias checks; 0.49 µs -> 0.15 µs for 20+20)."""
    d = literally(d)
    rv = row_v(d)
    ra = row_ale(d) + 4 * c
    r = ld / l
    ca = m * r / 420.0                    # the matrices below are 420 × CA, 420 × CB
    cb = m * r * r / 420.0
    for kk in range(k0, k1):
        k = np.uint64(kk)                 # unsigned: no wraparound select, the loop vectorises
        k1u = k + np.uint64(1)
        j = float(j0 + (kk - k0))
        jj = j * j
        a01 = ca * (84.0 * j + 14.0)
        a02 = ca * (420.0 * j + 210.0)
        a03 = ca * (-84.0 * j - 35.0)
        a12 = ca * (84.0 * j + 49.0)
        a13 = ca * (-14.0 * j - 7.0)
        a23 = ca * (84.0 * j + 70.0)
        b00 = cb * (504.0 * jj + 504.0 * j + 144.0)
        b01 = cb * (42.0 * jj + 84.0 * j + 30.0)
        b03 = cb * (42.0 * jj - 12.0)
        b11 = cb * (56.0 * jj + 28.0 * j + 8.0)
        b13 = cb * (-14.0 * jj - 14.0 * j - 6.0)
        b33 = cb * (56.0 * jj + 84.0 * j + 36.0)
        # e = (r_k, l r'_k, r_k+1, l r'_k+1), ė = (v_k, l̇ r'_k + l v'_k, …) of direction c
        e1 = l * w[d + c, k]
        e3 = l * w[d + c, k1u]
        s = w[c, k] - w[c, k1u]
        d0 = w[rv + c, k]
        d1 = ld * w[d + c, k] + l * w[rv + d + c, k]
        d2 = w[rv + c, k1u]
        d3 = ld * w[d + c, k1u] + l * w[rv + d + c, k1u]
        g0 = a01 * d1 + a02 * d2 + a03 * d3 + (b00 * s + b01 * e1 + b03 * e3)
        g1 = -a01 * d0 + a12 * d2 + a13 * d3 + (b01 * s + b11 * e1 + b13 * e3)
        g2 = -a02 * d0 - a12 * d1 + a23 * d3 - (b00 * s + b01 * e1 + b03 * e3)
        g3 = -a03 * d0 - a13 * d1 - a23 * d2 + (b03 * s + b13 * e1 + b33 * e3)
        w[ra, k] = g0
        w[ra + 1, k] = l * g1
        w[ra + 2, k] = g2
        w[ra + 3, k] = l * g3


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
    la = W[W_LA]
    W[W_TOP_ROW] = la * P[P_TOP_ROW]                # M[0, 0:4] = l_A (D M̄_A D)[0, 0:4]
    W[W_TOP_ROW + 1] = la * la * P[P_TOP_ROW + 1]
    W[W_TOP_ROW + 2] = la * P[P_TOP_ROW + 2]
    W[W_TOP_ROW + 3] = la * la * P[P_TOP_ROW + 3]
    _top_motion(t, tr_t, tr_c, W, W_TOP_R)
    ib = 2 * ne
    for c in range(nd):
        q[0, c] = W[W_TOP_R + c]
        v[0, c] = W[W_TOP_V + c]
    pinned = I[I_BOTTOM] == BOTTOM_PINNED
    if pinned:
        _pin_bottom(q, v, P, ib)
    # the VFE terms (a body of changing length; one body never changes): the ALE rows in
    # the force pass, ȳ in the mass solve's passes (see _vfe_velocity_terms)
    vfe = W[W_LDA] != 0.0 or W[W_LDB] != 0.0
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
            a[ib, c] = _ybar(q, v, ib, c, rb)
    if split:
        _solve(mass, a, 0, a.shape[0], 1.0, 1.0, 1.0)
    else:
        _mass_solve(a, P, I, W, mass, q, v, ra, rb)
    for c in range(nd):
        # F_0 − (M ȳ)_0 − Σ M[0, j] q̈_j = F_0 − Σ M[0, j] z_j, z = q̈ + ȳ (rows 0..3: body A)
        s = react[c]
        for j in range(4):
            s -= W[W_TOP_ROW + j] * (a[j, c] + _ybar(q, v, j, c, ra))
        react[c] = s


@njit(cache=True, **_FAST, error_model="numpy")
def _nominal_dt(t, P, I, W):
    """Dimensional step at time t: fixed, or Δt* under the time map t = T_R t* (DESIGN §2.3)."""
    mode = I[I_STEP]
    if mode == STEP_FIXED or I[I_NB] == 0:
        return P[P_DT0]
    if mode == STEP_COURANT:
        # a constant Courant number: the step follows the shortest element of either body
        return P[P_DT0] * min(W[W_LA], W[W_LB]) / P[P_LC]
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
              react, wq, wv, ka, sq, sa):
    """One classical RK4 step of (q, v) in place; wq, wv (the stage states) and sq, sa, ka
    (k1, k2, then k3 and k4) are scratch arrays.  For q̇ = v, v̇ = a the step is
    q + h v + (h²/6)(k1 + k2 + k3), v + (h/6)(k1 + 2 (k2 + k3) + k4): the stages keep their
    k and only the stage states are written between them (k2 + k3 folded into sa before
    ka takes k4), 9 stores an entry a step instead of 14.  The vector updates are
    branch-free loops over flat views (the same loops over the (n, 2) arrays: 0.72 µs a
    step at N = 40, flat: 0.28 µs; with the stage logic inside them: +3 µs), and the
    stages are written out (a loop over them: +4 µs a step for VB-VFE 20+20)."""
    n = q.size
    qf = q.reshape(n)
    vf = v.reshape(n)
    wqf = wq.reshape(n)
    wvf = wv.reshape(n)
    kf = ka.reshape(n)
    k1 = sq.reshape(n)
    k2 = sa.reshape(n)
    hh = 0.5 * h
    _accel(t, q, v, sq, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension, react)
    for i in range(n):
        wqf[i] = qf[i] + hh * vf[i]
        wvf[i] = vf[i] + hh * k1[i]
    _accel(t + hh, wq, wv, sa, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
           tension, react)
    for i in range(n):
        wqf[i] = qf[i] + hh * wvf[i]
        wvf[i] = vf[i] + hh * k2[i]
    _accel(t + hh, wq, wv, ka, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
           tension, react)
    for i in range(n):
        wqf[i] = qf[i] + h * wvf[i]
        wvf[i] = vf[i] + h * kf[i]
        k2[i] += kf[i]
    _accel(t + h, wq, wv, ka, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
           tension, react)
    h6 = h / 6.0
    hh6 = h * h6
    for i in range(n):
        qf[i] += h * vf[i] + hh6 * (k1[i] + k2[i])
        vf[i] += h6 * (k1[i] + 2.0 * k2[i] + kf[i])


@njit(cache=True, **_FAST, error_model="numpy")
def _verlet_step(t, h, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension,
                 react, ka, vh, vp):
    """One velocity-Verlet (Störmer–Verlet) step, one force evaluation: ka holds a(t, q, v) on
    entry and a(t + h) on exit.  The velocity-dependent forces (VFE terms, drag) see the
    predicted v + h a_n at the end of the step, which keeps the scheme second order; with
    forces of position only it is the symplectic Störmer–Verlet."""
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
    _accel(t + h, q, vp, ka, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension,
           react)
    for i in range(n):
        vf[i] = vhf[i] + hh * kf[i]


@njit(cache=True, **_FAST, error_model="numpy")
def _sigma_star(P, I, W):
    """Eq. (26), σ* = (α_s/√(L g))(α_s t/L_s), with α_s t written as L_s(t) - L_s(0) so that a
    time table of α is covered; s is the body that is shorter now."""
    if I[I_NB] == 0:
        return 0.0
    g = P[P_G]
    if g <= 0.0:
        return np.nan
    la, lb, alpha = W[W_LEN_A], W[W_LEN_B], W[W_ALPHA]
    if la <= lb:
        ls, ls0, als = la, P[P_LA0], alpha
    else:
        ls, ls0, als = lb, P[P_L] - P[P_LA0], -alpha
    return abs(als) * abs(ls - ls0) / (np.sqrt(P[P_L] * g) * ls)


@njit(cache=True, **_FAST, error_model="numpy")
def _diverged(q, limit):
    for i in range(q.shape[0]):
        for c in range(q.shape[1]):
            x = q[i, c]
            if not (abs(x) < limit):          # also catches NaN
                return True
    return False


@njit(cache=True, **_FAST, error_model="numpy")
def _unphysical(q, v, P, I, W, tension, limit):
    """The physics guard: GUARD_NONE, or the first check the state fails, with the element
    or node and the value in W[W_GUARD:W_GUARD+3]: a coordinate not finite or beyond limit
    (GUARD_FINITE), an element strain (its tension / EA, of the last right-hand side) above
    P_STRAIN_MAX (GUARD_STRAIN), the material at a node faster than P_SPEED_MAX
    (GUARD_SPEED)."""
    if _diverged(q, limit) or _diverged(v, limit * 1e3):
        W[W_GUARD] = GUARD_FINITE
        W[W_GUARD + 1] = -1.0
        W[W_GUARD + 2] = np.nan
        return GUARD_FINITE
    ne = I[I_NA] + I[I_NB]
    ea = P[P_EA]
    worst = 0.0
    at = 0
    for k in range(ne):
        e = tension[k] / ea
        if not (e <= worst):
            worst = e
            at = k
    if not (worst <= P[P_STRAIN_MAX]):
        W[W_GUARD] = GUARD_STRAIN
        W[W_GUARD + 1] = at
        W[W_GUARD + 2] = worst
        return GUARD_STRAIN
    nd = q.shape[1]
    na = I[I_NA]
    worst = 0.0
    for k in range(ne + 1):
        # the material's speed: a VFE node slides along it at ṡ = l̇ j (j from the body's
        # fixed end; W[W_LDA], W[W_LDB] the bodies' l̇ of the last right-hand side)
        slide = W[W_LDA] * k if k <= na else W[W_LDB] * (k - ne)
        sp = 0.0
        for c in range(nd):
            u = v[2 * k, c] - slide * q[2 * k + 1, c]
            sp += u * u
        if sp > worst:
            worst = sp
            at = k
    worst = np.sqrt(worst)
    if not (worst <= P[P_SPEED_MAX]):
        W[W_GUARD] = GUARD_SPEED
        W[W_GUARD + 1] = at
        W[W_GUARD + 2] = worst
        return GUARD_SPEED
    return GUARD_NONE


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


@njit(cache=True, **_FAST, error_model="numpy")
def _slack_first_seen(P, I, tension, ne):
    """True (and P[P_SLACK_SEEN] = 1) the first time an explicit run of a line that goes slack
    has an element without tension (of the last right-hand side): a snap is to come, and the
    caller takes its margin (Tether._slack_margin)."""
    if P[P_SLACK_SEEN] != 0.0 or I[I_SLACK] != 1:
        return False
    for k in range(ne):
        if tension[k] <= 0.0:
            P[P_SLACK_SEEN] = 1.0
            return True
    return False


@njit(cache=True, **_FAST, error_model="numpy")
def _energy_watched(P, I):
    """Whether the energy guard watches this line: in air (no water), with the mean-length
    axial force (the chord of Eq. (17) as printed has no energy of its own) and one body or
    the ALE form of the VFE terms (the paper's Eq. (16) does not keep the material's energy)."""
    return (I[I_WATER] == WATER_NONE and I[I_AXIAL] == AXIAL_MEAN_LENGTH
            and (I[I_NB] == 0 or I[I_VFE] == VFE_ALE))


@njit(cache=True, **_FAST, error_model="numpy")
def _top_power(react, W, nd):
    """The power the top puts into the line: −(the line's pull on the top) · the top's
    velocity, both of the last right-hand side."""
    pw = 0.0
    for c in range(nd):
        pw -= react[c] * W[W_TOP_V + c]
    return pw


@njit(cache=True, **_FAST, error_model="numpy")
def _energy_gained(t, q, v, P, I, sch_t, sch_la, sch_alpha, W, react):
    """The energy guard: True (and the guard's slots set) when the line's energy has grown
    by more than ENERGY_GAIN_MAX × (its scale + |work at the top|) beyond the work done at the
    top since W[W_E_T0]; with W[W_E_SET] = 0 it starts counting from the state now.  The
    scale: the weight of line and payload × L, and the largest kinetic, strain and bending
    energy seen since then (W[W_E_MAX])."""
    _energy(t, q, v, P, I, sch_t, sch_la, sch_alpha, W, W[W_E_OUT:W_E_OUT + 4])
    enp = W[W_E_OUT] + W[W_E_OUT + 1] + W[W_E_OUT + 2]      # kinetic, strain, bending
    e = enp + W[W_E_OUT + 3]
    if W[W_E_SET] == 0.0:
        W[W_E_MAX] = enp
        W[W_E_REF] = e
        W[W_E_WORK] = 0.0
        W[W_E_POWER] = _top_power(react, W, q.shape[1])
        W[W_E_T0] = t
        W[W_E_SET] = 1.0
        return False
    mp = P[P_MP] if I[I_BOTTOM] == BOTTOM_PAYLOAD else 0.0
    W[W_E_MAX] = max(W[W_E_MAX], enp)
    scale = (P[P_RHOA] * P[P_L] + mp) * P[P_G] * P[P_L] + W[W_E_MAX]
    gain = e - W[W_E_REF] - W[W_E_WORK]
    # and round-off: the energy's terms are summed from |E| down, and a line at rest without
    # weight has none to speak of (2e-23 J tripped one): the strain energy of a 1e-6 strain
    limit = (ENERGY_GAIN_MAX * (scale + abs(W[W_E_WORK])) + 1e-12 * abs(W[W_E_REF])
             + 0.5e-12 * P[P_EA] * P[P_L])
    if gain > limit:
        W[W_GUARD] = GUARD_ENERGY
        W[W_GUARD + 1] = W[W_E_T0]
        W[W_GUARD + 2] = gain
        return True
    return False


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
    watch = _energy_watched(P, I)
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
                if _energy_gained(t, q, v, P, I, sch_t, sch_la, sch_alpha, W, react):
                    return STATUS_DIVERGED, t, s, nsteps
            if table:
                P[P_HW] = _level_at(t, lv_t, lv_z)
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
            elif verlet:
                _verlet_step(t, h, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass,
                             work, tension, react, ka, wv, wq)
            else:
                _rk4_step(t, h, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass,
                          work, tension, react, wq, wv, ka, sq, sa)
            t = ts if h == rem else t + h
            nsteps += 1
            if watch:                              # the work at the top: trapezoids
                pw = _top_power(react, W, nd)
                W[W_E_WORK] += 0.5 * h * (W[W_E_POWER] + pw)
                W[W_E_POWER] = pw
                W[W_E_STEPS] += 1.0
        if table:
            P[P_HW] = _level_at(t, lv_t, lv_z)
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
        # at every sample too: a caller that steps a few steps a call (the node's real-time
        # loop) never reaches the 64 steps of the check above, and Verlet met the snap
        # without its margin (diverged at t = 1.86 s stepped at 1 kHz)
        if not galpha and _slack_first_seen(P, I, tension, ne):
            return STATUS_YIELD, t, s + 1, nsteps
    return STATUS_OK, t, sample_t.shape[0], nsteps


@njit(cache=True, **_FAST, error_model="numpy")
def _energy(t, q, v, P, I, sch_t, sch_la, sch_alpha, W, out):
    """out <- [kinetic, axial strain, bending, gravity potential] of the material in the
    domain at the state (in water with added mass, and the weight less the line's buoyancy;
    the payload's buoyancy is left out).  The kinetic energy is the material's,
    ½ m ∫₀¹ |ṙ|² dξ with the material velocity ṙ = S ė − c(ξ) S_ξ e, c = (l̇/l)(j + ξ) (j the
    element's index from its body's fixed end, _ale_rows), not the mesh points' S ė: a VFE
    node slides along the material (4-point Gauss, exact for the degree-6 integrand).
    Bending: ½ (EI/l³) eᵀK̄_t e, or the curvature's energy (_curvature_energy)."""
    _body_lengths(t, P, I, sch_t, sch_la, sch_alpha, W)
    na = I[I_NA]
    ne = na + I[I_NB]
    nd = q.shape[1]
    ea, ei, rhoa, g = P[P_EA], P[P_EI], P[P_RHOA], P[P_G]
    curv = I[I_BENDING] == BENDING_CURVATURE and nd == 2     # planar only (Tether)
    ke = 0.0
    ua = 0.0
    ub = 0.0
    ug = 0.0
    water = I[I_WATER] == WATER_BODY_B
    buoy = P[P_RHOW] * np.pi * P[P_DIAM] ** 2 / 4.0 if water else 0.0
    for k in range(ne):
        l = W[W_LA] if k < na else W[W_LB]
        ld = W[W_LDA] if k < na else W[W_LDB]
        m = rhoa * l if k < na else P[P_RHOA_B] * l         # inertia, with added mass in B
        mw = rhoa * l if k < na else (rhoa - buoy) * l      # weight, less buoyancy in B
        j = float(k if k < na else k - ne)
        i0 = 2 * k
        s2 = 0.0
        for c in range(nd):
            e = (q[i0, c], l * q[i0 + 1, c], q[i0 + 2, c], l * q[i0 + 3, c])
            ed = (v[i0, c], ld * q[i0 + 1, c] + l * v[i0 + 1, c], v[i0 + 2, c],
                  ld * q[i0 + 3, c] + l * v[i0 + 3, c])
            for gp in range(4):
                x = _G4X[gp]
                s0, s1, s2_, s3 = 1 - 3 * x * x + 2 * x ** 3, x - 2 * x * x + x ** 3, \
                    3 * x * x - 2 * x ** 3, -x * x + x ** 3
                d0, d1, d2, d3 = -6 * x + 6 * x * x, 1 - 4 * x + 3 * x * x, 6 * x - 6 * x * x, \
                    -2 * x + 3 * x * x
                vm = (s0 * ed[0] + s1 * ed[1] + s2_ * ed[2] + s3 * ed[3]
                      - (ld / l) * (j + x) * (d0 * e[0] + d1 * e[1] + d2 * e[2] + d3 * e[3]))
                ke += 0.5 * m * _G4W[gp] * vm * vm
            dl = e[2] - e[0]
            s2 += (36.0 * dl * dl - 6.0 * dl * (e[1] + e[3]) + 4.0 * (e[1] * e[1] + e[3] * e[3])
                   - 2.0 * e[1] * e[3]) / 30.0
            if not curv:
                kt = (12.0 * dl * dl - 12.0 * dl * (e[1] + e[3])
                      + 4.0 * (e[1] * e[1] + e[3] * e[3]) + 4.0 * e[1] * e[3])
                ub += 0.5 * ei / (l * l * l) * kt
            if c == nd - 1:
                ug += mw * g * (0.5 * e[0] + e[1] / 12.0 + 0.5 * e[2] - e[3] / 12.0)
        if curv:
            ub += _curvature_energy(q[i0 + 2, 0] - q[i0, 0], q[i0 + 2, 1] - q[i0, 1],
                                    l * q[i0 + 1, 0], l * q[i0 + 1, 1], l * q[i0 + 3, 0],
                                    l * q[i0 + 3, 1], l, ei)
        stretch = np.sqrt(s2) - l
        if stretch > 0.0 or I[I_SLACK] == 0:             # a slack line stores nothing shortened
            ua += 0.5 * ea / l * stretch ** 2
    if I[I_BOTTOM] == BOTTOM_PAYLOAD:
        ib = 2 * ne
        for c in range(nd):
            ke += 0.5 * P[P_MP] * v[ib, c] ** 2
        ug += P[P_MP] * g * q[ib, nd - 1]
    out[0] = ke
    out[1] = ua
    out[2] = ub
    out[3] = ug


# --- generalized-α (implicit) ---------------------------------------------------------------
# Chung & Hulbert's generalized-α in the form of Arnold & Brüls (2007): with an algorithmic
# acceleration a,
#     q_n+1 = q_n + h v_n + h² (½ − β) a_n + h² β a_n+1,   v_n+1 = v_n + h (1 − γ) a_n + h γ a_n+1,
#     (1 − α_m) a_n+1 + α_m a_n = (1 − α_f) q̈_n+1 + α_f q̈_n,   q̈_n+1 = M⁻¹ f(t_n+1, q_n+1, v_n+1),
# second order, unconditionally stable, the highest frequencies damped to the spectral radius
# ρ∞.  The unknown is x = q̈_n+1: ∂q/∂x = β' = h² β (1 − α_f)/(1 − α_m), ∂v/∂x = γ' = h γ (1 − α_f)/(1 − α_m).
# The residual is g(x) = x − _accel(t_n+1, q(x), v(x)): the same right-hand side as the explicit
# steppers (every medium, the VFE and ALE terms, the junction, the prescribed rows).  Newton's
# matrix is J̃ = M̃⁻¹ (M̃ + β' K + γ' C), so a correction solves (M̃ + β' K + γ' C) Δ = M̃ g:
# M̃ the consistent mass (across the water line the split mass of the last right-hand side),
# K the analytic tangent of the axial (mean length) and bending forces (linear, or the exact
# Hessian of the curvature's energy, _curvature_tangent; without the negative geometric stiffness of a compressed element), C a lumped drag damping; the VFE/ALE terms (of
# order l̇/l) and the buoyancy that moves with the crossing are left out of J̃, which changes
# how fast Newton converges, not what it converges to.
# In interleaved unknowns d = 2 × row + direction the matrix is banded, half-bandwidth 7
# (an element couples the 8 unknowns of its two nodes), and factored as LDLᵀ in the band.
GA_BW = 7
# W slots: Newton iterations and generalized-α steps taken, in all (statistics)
W_GA_ITERS, W_GA_STEPS = 60, 61
# W slots: β' of Newton's matrix now factored (0: none; the next step reuses it when its own
# β' is within GA_REUSE of it and the state was not changed from outside), and the matrices
# factored, in all
W_GA_BP, W_GA_FACTORED = 62, 63
GA_REUSE = 0.2
GA_MAX_ITER = 15
GA_MAX_HALVINGS = 16
# a correction that is not this much smaller than the one before refreshes Newton's matrix
GA_CONTRACTION = 0.3
# ga (9, n, 2) rows: q̈_n, a_n, q_n, v_n, x, the residual, M̃ g / Δ, q and v at x = 0
GA_QDD, GA_A, GA_Q, GA_V, GA_X, GA_G, GA_R, GA_BQ, GA_BV = range(9)
_KL = np.array([[36.0, 3.0, -36.0, 3.0], [3.0, 4.0, -3.0, -1.0],
                [-36.0, -3.0, 36.0, -3.0], [3.0, -1.0, -3.0, 4.0]]) / 30.0
_KT = np.array([[12.0, 6.0, -12.0, 6.0], [6.0, 4.0, -6.0, 2.0],
                [-12.0, -6.0, 12.0, -6.0], [6.0, 2.0, -6.0, 4.0]])


@njit(cache=True, **_FAST, error_model="numpy")
def ga_coefficients(rho_inf):
    """(α_m, α_f, γ, β) of generalized-α for the spectral radius ρ∞ at infinite frequency."""
    am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
    af = rho_inf / (rho_inf + 1.0)
    gam = 0.5 - am + af
    bet = 0.25 * (1.0 - am + af) ** 2
    return am, af, gam, bet


@njit(cache=True, **_FAST, error_model="numpy")
def _split_mass_band(band, mass):
    """band += the mass matrix of the conventional reference across the water line, as the
    last right-hand side assembled it (_split_mass: mass[:, M_BAND:M_BAND + 4], the scalar
    lower band with the prescribed rows' couplings removed, payload included), per direction."""
    n = mass.shape[0]
    nd = band.shape[0] // n
    for i in range(n):
        for j in range(min(i, 3) + 1):
            for c in range(nd):
                band[nd * i + c, nd * j] += mass[i, M_BAND + j]


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy", inline="always")
def _kl_row(q, i0, l, a, c):
    """(K̄_l e)[a] of direction c of the element whose first row is i0 (e = D q)."""
    return (_KL[a, 0] * q[i0, c] + _KL[a, 1] * l * q[i0 + 1, c] + _KL[a, 2] * q[i0 + 2, c]
            + _KL[a, 3] * l * q[i0 + 3, c])


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _ga_matrix(q, v, P, I, W, work, mass, bp, gp, band):
    """band (d n, 4d) <- the lower band of M̃ + β' K + γ' C (see above) at (q, v), with
    identity rows and columns for the prescribed unknowns; unknown d × row + direction.
    W[W_LA:W_LDB + 1] the body lengths and rates; work and mass as the last right-hand side
    left them (the wet intervals, the split mass)."""
    nu = band.shape[0]
    nd = q.shape[1]
    bw = band.shape[1] - 1
    na = I[I_NA]
    ne = na + I[I_NB]
    for i in range(nu):
        for j in range(bw + 1):
            band[i, j] = 0.0
    ea = P[P_EA]
    ei = P[P_EI]
    curv = I[I_BENDING] == BENDING_CURVATURE and nd == 2
    water = I[I_WATER] == WATER_BODY_B
    split = I[I_WATER] == WATER_SPLIT
    rw = row_wet(nd)
    for k in range(ne):
        l = W[W_LA] if k < na else W[W_LB]
        m = 0.0 if split else (P[P_RHOA] if k < na else P[P_RHOA_B]) * l
        i0 = 2 * k
        # e = D q per direction, u = K̄_l e, s² = Σ eᵀ K̄_l e
        s2 = 0.0
        for c in range(nd):
            for a in range(4):
                da = l if (a & 1) else 1.0
                s2 += da * q[i0 + a, c] * _kl_row(q, i0, l, a, c)
        s = np.sqrt(s2)
        geo = max(ea / l - ea / s, 0.0)            # compressive geometric stiffness left out
        rank = ea / (s * s * s)                    # (EA/l)(l/s³)
        if I[I_SLACK] and s <= l:
            rank = 0.0                             # a slack element has no axial stiffness
        cb = 0.0 if curv else ei / (l * l * l)
        if curv:
            ex = (q[i0, 0], l * q[i0 + 1, 0], q[i0 + 2, 0], l * q[i0 + 3, 0])
            ez = (q[i0, 1], l * q[i0 + 1, 1], q[i0 + 2, 1], l * q[i0 + 3, 1])
            _curvature_tangent(band, k, l, ei, bp, ex, ez)
        # lumped drag damping: ρ C_dn D l |v| shared by the two nodes' positions
        wet = 1.0 if (water and k >= na) else 0.0
        if I[I_WATER] == WATER_SPLIT:
            wet = max(work[rw + 1, k] - work[rw, k], 0.0)
        cdn = wet * P[P_RHOW] * P[P_WCDN] + (1.0 - wet) * P[P_AIR_RHO] * P[P_ACDN]
        sp = 0.0
        for c in range(nd):
            sp += (0.5 * (v[2 * k, c] + v[2 * k + 2, c])) ** 2
        cdrag = 0.5 * cdn * P[P_DIAM] * l * np.sqrt(sp)
        # K = (EA/l)[(1 − l/s) K̄_l ⊗ I + (l/s³) (K̄_l e)(K̄_l e)ᵀ] + (EI/l³) K̄_t ⊗ I, and with
        # e = D q the blocks are D (·) D: per pair (a, b) of the element's rows a scalar part
        # S (mass, geometric, bending) on every direction and the rank-one part w wᵀ
        sr = np.sqrt(bp * rank)
        for a in range(4):
            da = l if (a & 1) else 1.0
            ix = nd * (i0 + a)
            for b in range(a + 1):
                db = l if (b & 1) else 1.0
                sab = da * db * (m * _M[a, b] + bp * (geo * _KL[a, b] + cb * _KT[a, b]))
                for c in range(nd):
                    wa = sr * da * _kl_row(q, i0, l, a, c)
                    for c2 in range(nd):
                        if a == b and c2 > c:
                            continue
                        wb = sr * db * _kl_row(q, i0, l, b, c2)
                        off = nd * (a - b) + c - c2
                        band[ix + c, off] += (sab if c == c2 else 0.0) + wa * wb
            if (a & 1) == 0:                                    # drag on the positions
                for c in range(nd):
                    band[ix + c, 0] += gp * cdrag
    if split:
        _split_mass_band(band, mass)
    if I[I_BOTTOM] == BOTTOM_PAYLOAD:
        ib = nd * 2 * ne
        phi = 0.0
        if I[I_WATER] != WATER_NONE:
            vol = P[P_PVOL]
            size = (6.0 * vol / np.pi) ** (1.0 / 3.0)
            phi = submerged_fraction(P[P_HW] - q[2 * ne, nd - 1], size)
        rho = phi * P[P_RHOW] + (1.0 - phi) * P[P_AIR_RHO]
        sp = 0.0
        for c in range(nd):
            sp += v[2 * ne, c] ** 2
        cp = rho * P[P_PCD] * P[P_PAREA] * np.sqrt(sp)
        for c in range(nd):
            band[ib + c, 0] += (0.0 if split else P[P_MP]) + gp * cp
    for c in range(nd):
        _ga_prescribe(band, c, nu)
        if I[I_BOTTOM] == BOTTOM_PINNED:
            _ga_prescribe(band, nd * 2 * ne + c, nu)


@njit(cache=True, **_FAST, error_model="numpy")
def _ga_prescribe(band, p, nd):
    """Identity row and column p in the lower band."""
    for j in range(1, band.shape[1]):
        band[p, j] = 0.0
        if p + j < nd:
            band[p + j, j] = 0.0
    band[p, 0] = 1.0


@njit(cache=True, **_FAST, fastmath={"contract", "reassoc"}, error_model="numpy")
def _band_ldl(band, fac):
    """LDLᵀ of the symmetric matrix of lower band `band` (nd, GA_BW + 1), no pivoting (the
    matrix is M̃ + β' K + γ' C with K ≥ 0).  fac (nd + 2 GA_BW, GA_BW + 1) is padded by
    GA_BW rows before and after (1/D = 1, L = 0) so that every loop has the constant trip
    count of the band: row p + i holds 1/D_i in column 0 and L[i, i − j] in column j.
    Written out for the half-bandwidth 7 (t_j = L[i, i−j] D_i−j in registers, one division
    a row): 9 µs with loops over the band, 2.4 µs written out, at N = 40.
    Returns False if a pivot is not positive (or not finite).  Another half-bandwidth (the
    spatial model's 4d − 1 = 11): _band_ldl_loops."""
    if band.shape[1] != GA_BW + 1:
        return _band_ldl_loops(band, fac)
    nd = band.shape[0]
    p = GA_BW
    for i in range(p):
        for j in range(p + 1):
            fac[i, j] = 0.0
            fac[nd + p + i, j] = 0.0
        fac[i, 0] = 1.0
        fac[nd + p + i, 0] = 1.0
    for i in range(nd):
        r = i + p
        t7 = band[i, 7]
        t6 = band[i, 6] - t7 * fac[r - 6, 1]
        t5 = band[i, 5] - t6 * fac[r - 5, 1] - t7 * fac[r - 5, 2]
        t4 = band[i, 4] - t5 * fac[r - 4, 1] - t6 * fac[r - 4, 2] - t7 * fac[r - 4, 3]
        t3 = (band[i, 3] - t4 * fac[r - 3, 1] - t5 * fac[r - 3, 2] - t6 * fac[r - 3, 3]
              - t7 * fac[r - 3, 4])
        t2 = (band[i, 2] - t3 * fac[r - 2, 1] - t4 * fac[r - 2, 2] - t5 * fac[r - 2, 3]
              - t6 * fac[r - 2, 4] - t7 * fac[r - 2, 5])
        t1 = (band[i, 1] - t2 * fac[r - 1, 1] - t3 * fac[r - 1, 2] - t4 * fac[r - 1, 3]
              - t5 * fac[r - 1, 4] - t6 * fac[r - 1, 5] - t7 * fac[r - 1, 6])
        l1 = t1 * fac[r - 1, 0]
        l2 = t2 * fac[r - 2, 0]
        l3 = t3 * fac[r - 3, 0]
        l4 = t4 * fac[r - 4, 0]
        l5 = t5 * fac[r - 5, 0]
        l6 = t6 * fac[r - 6, 0]
        l7 = t7 * fac[r - 7, 0]
        dsum = band[i, 0] - (l1 * t1 + l2 * t2 + l3 * t3 + l4 * t4 + l5 * t5 + l6 * t6
                             + l7 * t7)
        if not (dsum > 0.0):
            return False
        fac[r, 0] = 1.0 / dsum
        fac[r, 1] = l1
        fac[r, 2] = l2
        fac[r, 3] = l3
        fac[r, 4] = l4
        fac[r, 5] = l5
        fac[r, 6] = l6
        fac[r, 7] = l7
    return True


@njit(cache=True, **_FAST, fastmath={"contract", "reassoc"}, error_model="numpy")
def _band_ldl_loops(band, fac):
    """_band_ldl for any half-bandwidth p = band.shape[1] − 1, in loops over the band (the
    t_j ride in row r of fac until the row's L is formed)."""
    nu = band.shape[0]
    p = band.shape[1] - 1
    for i in range(p):
        for j in range(p + 1):
            fac[i, j] = 0.0
            fac[nu + p + i, j] = 0.0
        fac[i, 0] = 1.0
        fac[nu + p + i, 0] = 1.0
    for i in range(nu):
        r = i + p
        for j in range(p, 0, -1):                 # t_j = L[i, i−j] D[i−j]
            t = band[i, j]
            for mm in range(j + 1, p + 1):
                t -= fac[r, mm] * fac[r - j, mm - j]
            fac[r, j] = t
        dsum = band[i, 0]
        for j in range(1, p + 1):
            lj = fac[r, j] * fac[r - j, 0]
            dsum -= lj * fac[r, j]
            fac[r, j] = lj
        if not (dsum > 0.0):
            return False
        fac[r, 0] = 1.0 / dsum
    return True


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _band_solve(fac, x):
    """x <- (L D Lᵀ)⁻¹ x in place (factors of _band_ldl), x the (n, 2) array read as the
    interleaved vector.  Written out for the half-bandwidth 7: the last seven values ride in
    registers and the newest enters last, so a row waits on one FMA, not on memory
    (3.4 µs -> 1 µs at N = 40).  Another half-bandwidth: in loops over the band."""
    p = fac.shape[1] - 1
    nd = fac.shape[0] - 2 * p
    xf = x.reshape(nd)
    if p != GA_BW:
        for i in range(nd):
            r = i + p
            s = xf[i]
            for j in range(1, min(i, p) + 1):
                s -= fac[r, j] * xf[i - j]
            xf[i] = s
        for i in range(nd):
            xf[i] *= fac[i + p, 0]
        for i in range(nd - 1, -1, -1):
            r = i + p
            s = xf[i]
            for j in range(1, min(nd - 1 - i, p) + 1):
                s -= fac[r + j, j] * xf[i + j]
            xf[i] = s
        return
    y1 = y2 = y3 = y4 = y5 = y6 = y7 = 0.0
    for i in range(nd):
        r = i + p
        s = (xf[i] - fac[r, 7] * y7 - fac[r, 6] * y6 - fac[r, 5] * y5 - fac[r, 4] * y4
             - fac[r, 3] * y3 - fac[r, 2] * y2)
        s -= fac[r, 1] * y1
        y7, y6, y5, y4, y3, y2, y1 = y6, y5, y4, y3, y2, y1, s
        xf[i] = s * fac[r, 0]
    y1 = y2 = y3 = y4 = y5 = y6 = y7 = 0.0
    for i in range(nd - 1, -1, -1):
        r = i + p
        s = (xf[i] - fac[r + 7, 7] * y7 - fac[r + 6, 6] * y6 - fac[r + 5, 5] * y5
             - fac[r + 4, 4] * y4 - fac[r + 3, 3] * y3 - fac[r + 2, 2] * y2)
        s -= fac[r + 1, 1] * y1
        y7, y6, y5, y4, y3, y2, y1 = y6, y5, y4, y3, y2, y1, s
        xf[i] = s


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _mass_product(P, I, W, mass, g, r):
    """r <- M̃ g (the consistent mass of _ga_matrix, payload included) per direction; g is
    zero on the prescribed rows."""
    na = I[I_NA]
    ne = na + I[I_NB]
    n = g.shape[0]
    nd = g.shape[1]
    for i in range(n):
        for c in range(nd):
            r[i, c] = 0.0
    if I[I_WATER] == WATER_SPLIT:             # the split band (payload in it)
        for i in range(n):
            for j in range(min(i, 3) + 1):
                mij = mass[i, M_BAND + j]
                for c in range(nd):
                    r[i, c] += mij * g[i - j, c]
                    if j > 0:
                        r[i - j, c] += mij * g[i, c]
        return
    for k in range(ne):
        l = W[W_LA] if k < na else W[W_LB]
        m = (P[P_RHOA] if k < na else P[P_RHOA_B]) * l
        i0 = 2 * k
        for a in range(4):
            da = l if (a & 1) else 1.0
            for b in range(4):
                db = l if (b & 1) else 1.0
                mc = m * da * db * _M[a, b]
                for c in range(nd):
                    r[i0 + a, c] += mc * g[i0 + b, c]
    if I[I_BOTTOM] == BOTTOM_PAYLOAD:
        ib = 2 * ne
        for c in range(nd):
            r[ib, c] += P[P_MP] * g[ib, c]


@njit(cache=True, **_FAST, error_model="numpy")
def _ga_start(t, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension,
              react, ga):
    """The algorithmic state at a fresh start: a_0 = q̈_0.  (a_0 = q̈(t + (α_m − α_f) h) by a
    difference of the right-hand side, which Arnold & Brüls 2007 recommend, made the start of
    a tracked hover ring 2–20× more here: the steps that follow are not of one length.)"""
    _accel(t, q, v, ga[GA_QDD], P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
           tension, react)
    W[W_GA_BP] = 0.0
    for i in range(q.shape[0]):
        for c in range(q.shape[1]):
            ga[GA_A, i, c] = ga[GA_QDD, i, c]


@njit(cache=True, **_FAST, error_model="numpy")
def _ga_step(t, h, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work, tension,
             react, ga, band, fac):
    """One generalized-α step of (q, v, q̈, a) from t to t + h (see above).  Returns the
    Newton iterations taken, −1 if Newton did not converge, −2 if the step's local error is
    above P[P_GA_ERR] (the state is then as on entry).  Converged when the last correction moves no point of the line by more than
    P[P_GA_TOL] × L (a position by that, a gradient by that / l)."""
    n = q.shape[0]
    nd = q.shape[1]
    am, af, gam, bet = ga_coefficients(P[P_RHOINF])
    bp = h * h * bet * (1.0 - af) / (1.0 - am)
    gp = h * gam * (1.0 - af) / (1.0 - am)
    # the largest correction allowed: a position moves by Δ, a gradient row moves the
    # points of its elements by l Δr'; rows below ja are body A's (the junction's included)
    tolx = P[P_GA_TOL] * P[P_L]
    ja = 2 * I[I_NA] + 2
    qdd = ga[GA_QDD]
    an = ga[GA_A]
    x = ga[GA_X]
    g = ga[GA_G]
    r = ga[GA_R]
    bq = ga[GA_BQ]
    bv = ga[GA_BV]
    for i in range(n):
        for c in range(nd):
            ga[GA_Q, i, c] = q[i, c]
            ga[GA_V, i, c] = v[i, c]
            # the part of a_n+1 that does not depend on x, into q and v
            a0 = (af * qdd[i, c] - am * an[i, c]) / (1.0 - am)
            bq[i, c] = q[i, c] + h * v[i, c] + h * h * ((0.5 - bet) * an[i, c] + bet * a0)
            bv[i, c] = v[i, c] + h * ((1.0 - gam) * an[i, c] + gam * a0)
            x[i, c] = qdd[i, c]                   # predictor: q̈_n+1 = q̈_n
    t1 = t + h
    ne = I[I_NA] + I[I_NB]
    pinned = I[I_BOTTOM] == BOTTOM_PINNED
    ib = 2 * ne
    iters = -1
    last = np.inf
    have = W[W_GA_BP] > 0.0 and abs(bp / W[W_GA_BP] - 1.0) < GA_REUSE
    for it in range(GA_MAX_ITER):
        for i in range(n):
            for c in range(nd):
                q[i, c] = bq[i, c] + bp * x[i, c]
                v[i, c] = bv[i, c] + gp * x[i, c]
        _accel(t1, q, v, g, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
               tension, react)
        if not have:                      # Newton's matrix anew at this iterate
            _ga_matrix(q, v, P, I, W, work, mass, bp, gp, band)
            W[W_GA_BP] = 0.0
            if not _band_ldl(band, fac):
                break
            W[W_GA_BP] = bp
            W[W_GA_FACTORED] += 1.0
            have = True
        for i in range(n):
            for c in range(nd):
                g[i, c] = x[i, c] - g[i, c]
        # prescribed rows: identity rows, so x takes the prescribed acceleration at once
        # (their residuals wait in the junction scratch of W, which only _mass_solve uses)
        for c in range(nd):
            W[W_JA + c] = g[0, c]
            g[0, c] = 0.0
            if pinned:
                W[W_JA + 3 + c] = g[ib, c]
                g[ib, c] = 0.0
        _mass_product(P, I, W, mass, g, r)
        for c in range(nd):
            r[0, c] = W[W_JA + c]
            if pinned:
                r[ib, c] = W[W_JA + 3 + c]
        _band_solve(fac, r)
        err = 0.0
        lim_a = tolx / W[W_LA]                    # the body lengths at t + h (_accel)
        lim_b = tolx / W[W_LB]
        for i in range(n):
            lim = (lim_a if i < ja else lim_b) if (i & 1) else tolx
            for c in range(nd):
                dx = r[i, c]
                x[i, c] -= dx
                e = abs(bp * dx) / lim
                if e > err:
                    err = e
                elif e != e:                      # NaN
                    err = np.inf
        if not (err < np.inf):
            break
        # converged: this correction, or the error it leaves, θ/(1 − θ) × it at the
        # contraction θ of the last two (Hairer & Wanner's stopping rule for Newton)
        theta = err / last
        if err <= 1.0 or (it > 0 and theta < 1.0 and theta * err <= 1.0 - theta):
            iters = it + 1
            break
        if err > GA_CONTRACTION * last:   # converging too slowly: a new matrix
            have = False
        last = err
    if iters >= 0 and P[P_GA_ERR] > 0.0:
        # the local error of the step, |β − 1/6| h² |q̈_n+1 − q̈_n| on the positions (the
        # Newmark family's leading term): a step that does not resolve what happens (a line
        # snapping taut) is rolled back and halved like one whose Newton fails
        est = 0.0
        for i in range(0, n, 2):
            for c in range(nd):
                est = max(est, abs(x[i, c] - qdd[i, c]))
        if not (abs(bet - 1.0 / 6.0) * h * h * est <= P[P_GA_ERR]):
            iters = -2
    if iters < 0:
        for i in range(n):
            for c in range(nd):
                q[i, c] = ga[GA_Q, i, c]
                v[i, c] = ga[GA_V, i, c]
        return iters
    for i in range(n):
        for c in range(nd):
            q[i, c] = bq[i, c] + bp * x[i, c]
            v[i, c] = bv[i, c] + gp * x[i, c]
            anew = ((1.0 - af) * x[i, c] + af * qdd[i, c] - am * an[i, c]) / (1.0 - am)
            an[i, c] = anew
            qdd[i, c] = x[i, c]
    for c in range(nd):                            # the prescribed rows exactly
        q[0, c] = W[W_TOP_R + c]
        v[0, c] = W[W_TOP_V + c]
    if pinned:
        _pin_bottom(q, v, P, ib)
    return iters


@njit(cache=True, **_FAST, error_model="numpy")
def _ga_interval(t, h, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass, work,
                 tension, react, ga, band, fac):
    """Cover [t, t + h] with generalized-α steps: h, or on a Newton failure or a local error
    above the tolerance halves of the failed step (the state rolled back), at most
    GA_MAX_HALVINGS deep; after a success the step grows back by doubling.  Returns (ok, steps, Newton iterations, time covered)."""
    done = 0.0
    hs = h
    steps = 0
    iters = 0
    depth = 0
    while h - done > 1e-12 * h:
        hs = min(hs, h - done)
        k = _ga_step(t + done, hs, q, v, P, I, sch_t, sch_la, sch_alpha, tr_t, tr_c, W, mass,
                     work, tension, react, ga, band, fac)
        if k < 0:
            depth += 1
            if depth > GA_MAX_HALVINGS:
                return False, steps, iters, done
            hs *= 0.5
            continue
        done += hs
        steps += 1
        iters += k
        if depth > 0:
            depth -= 1
            hs *= 2.0
    return True, steps, iters, h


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
