"""The kernels' layout: every slot of the parameter arrays (P, I), of the work vector W, of the
scratch rows w and of the mass structures, the status and guard codes, the dimension's row
functions and the element's quadrature constants.  Nothing here computes."""
import numpy as np
from numba import njit

__all__ = ['_without_refcounts', '_FAST', 'P_EA', 'P_EI', 'P_RHOA', 'P_G', 'P_L', 'P_MP',
           'P_BX', 'P_BZ', 'P_TRF', 'P_DTSTAR', 'P_DT0', 'P_TR0', 'P_ALS0', 'P_LA0', 'P_LC',
           'P_J', 'P_SA', 'P_SB', 'P_GAMMA', 'P_ZETA', 'P_TOP_ROW', 'P_BY', 'P_RHOA_B',
           'P_RHOW', 'P_WCDN', 'P_WCDT', 'P_HW', 'P_AIR_RHO', 'P_ACDN', 'P_ACDT', 'P_PVOL',
           'P_PAREA', 'P_PCD', 'P_DIAM', 'P_JB', 'P_RHOINF', 'P_GA_TOL', 'TAUT', 'P_DAMP',
           'P_STRAIN_MAX', 'P_SPEED_MAX', 'P_GA_ERR', 'P_HSTAB', 'P_SLACK_SEEN', 'P_WIND',
           'P_CUR', 'P_CUR_N', 'P_CUR_TAB', 'CUR_ROW', 'CUR_ROWS_MAX', 'P_WINCH_N', 'P_WINCH_TAB',
           'WINCH_ROW', 'WINCH_ROWS_MAX', 'NP_FLOAT', 'I_NA',
           'I_NB', 'I_AXIAL', 'I_BOTTOM', 'I_STEP', 'I_JA', 'I_WATER', 'I_INTEGRATOR', 'I_VFE',
           'I_GA_VALID', 'I_SLACK', 'I_MAX_STEPS', 'I_BENDING', 'NP_INT', 'AXIAL_MEAN_LENGTH',
           'AXIAL_PAPER', 'BOTTOM_FREE', 'BOTTOM_PINNED', 'BOTTOM_PAYLOAD', 'STEP_FIXED',
           'STEP_REANCHORED', 'STEP_GLOBAL', 'STEP_COURANT', 'RK4', 'VERLET', 'GALPHA',
           'VFE_PAPER', 'VFE_ALE', 'STATUS_OK', 'STATUS_DIVERGED', 'STATUS_BODY_VANISHED',
           'STATUS_NEWTON', 'STATUS_YIELD', 'W_GUARD', 'GUARD_NONE', 'GUARD_FINITE',
           'GUARD_STRAIN', 'GUARD_SPEED', 'GUARD_ENERGY', 'W_E_REF', 'W_E_WORK', 'W_E_MAX',
           'W_E_POWER', 'W_E_SET', 'W_E_STEPS', 'W_E_T0', 'W_E_OUT', 'W_FLUID', 'W_COUNT',
           'ENERGY_EVERY', 'ENERGY_EVERY_GA', 'ENERGY_GAIN_MAX', 'W_STEP', 'W_DAMP', 'W_LA',
           'W_LB', 'W_LDA', 'W_LDB', 'W_LEN_A', 'W_LEN_B', 'W_ALPHA', 'W_LEN', 'W_PAY',
           'W_PAYA', 'W_LDDA', 'W_LDDB', 'W_TOP_ROW', 'TOP_V', 'TOP_A', 'W_TOP_R',
           'W_TOP_V', 'W_TOP_A', 'W_JA', 'W_JB', 'W_XJ', 'NW', 'ROW_Q', 'ROW_X', 'ROW_Z',
           'ROW_XS', 'ROW_ZS', 'ROW_EL', 'ROW_R0X', 'ROW_R0Z', 'ROW_R1X', 'ROW_R1Z', 'ROW_R3X',
           'ROW_R3Z', 'ROW_R2Z', 'ROW_S', 'ROW_V', 'ROW_VX', 'ROW_VZ', 'ROW_VXS', 'ROW_VZS',
           'ROW_WET', 'ROW_WET_FROM', 'ROW_WET_TO', 'ROW_ALE', 'ROW_ALE_X', 'ROW_ALE_Z',
           'ROW_GRAD', 'ROW_G_R0X', 'ROW_G_AX', 'ROW_G_BX', 'ROW_G_R0Z', 'ROW_G_AZ',
           'ROW_G_BZ', 'ROW_ALEC', 'NW_ROWS', 'M_FAC', 'M_DINV', 'M_Z', 'M_W', 'M_BAND', 'M_COLS',
           'DAMP_CFL', 'DAMP_EVERY', 'FLUID_AIR', 'FLUID_WATER', 'WATER_NONE', 'WATER_BODY_B',
           'WATER_SPLIT', 'BENDING_LINEAR', 'BENDING_CURVATURE', 'row_el', 'row_s', 'row_v',
           'row_wet', 'row_ale', 'row_grad', '_M', '_GX', '_GW', '_G4X', '_G4W', '_BQ', '_BU',
           '_BW']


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
# the winch (a drum at the top that pays the line out, v > 0, or reels it in): with
# P[P_WINCH_N] > 0 rows (t, v, L) at P[P_WINCH_TAB + WINCH_ROW × row], t increasing: the
# payout speed v linear in t between rows, L the length out at the row's t (its integral),
# the last row's speed held after it (_winch_at); 0 rows: the drum locked, L = P[P_L]
P_WINCH_N = P_CUR_TAB + CUR_ROW * CUR_ROWS_MAX
P_WINCH_TAB = P_WINCH_N + 1
WINCH_ROW = 3
WINCH_ROWS_MAX = 64
NP_FLOAT = P_WINCH_TAB + WINCH_ROW * WINCH_ROWS_MAX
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
# W[W_GUARD + 1] the time it is counted from, W[W_GUARD + 2] the energy gained).  The line's
# energy (_energy: in water with the added mass and the buoyancy's potential by position) and
# the work at the top, of the level (_set_level) and of the drag (W_FLUID: the fluids' input
# f · u and the drag's losses; a drag that would gain through the relative velocity is not
# counted) are all there is: the material damping only takes energy out.
GUARD_ENERGY = 4
# W slots: the energy the gain is counted from, the work put in since (_input_power, the
# level's), the largest kinetic + strain + bending energy seen since, the power put in at the
# last step, 1.0
# once counting (0.0: start again at the next step: the caller changed the state or the
# scene), steps since the last look, the time counted from
W_E_REF, W_E_WORK, W_E_MAX, W_E_POWER, W_E_SET, W_E_STEPS, W_E_T0 = range(9, 16)
# W[W_E_OUT:W_E_OUT + 4]: _energy's output
W_E_OUT = 20
# W slot: the drag's power of the last right-hand side as the energy guard counts it: the
# wind's and the current's input f · u and the losses f · (ṙ − u) ≤ 0 over the drag's
# quadrature (_drag_segment_d, _payload_forces; summed in _element_forces)
W_FLUID = 41
# W slot: 1.0 while the right-hand sides count the drag's power (the energy guard watches and
# takes the power of that one: Verlet's, RK4's last stage, generalized-α's), else 0.0
W_COUNT = 42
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
W_ALPHA = 6            # α(t) = dL_A/dt (0 with one body)
# the length out L(t) = L_A + L_B, its rate L̇ (the payout speed: the top's material point
# moves at ṡ_0 = −L̇ in s from the top) and L̈; l̈ of the bodies (A: L̈/N_A with one body, 0
# with two, whose α is piecewise constant; B: L̈/N_B)
W_LEN, W_PAY, W_PAYA, W_LDDA, W_LDDB = 36, 37, 38, 39, 40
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
# w[ROW_ALEC:ROW_ALEC + 12]: each element's coefficients of the ALE rows, the same for every
# direction (_ale_coefficients; read by _ale_rows), after d = 3's layout in either dimension
ROW_ALEC = 46
NW_ROWS = 58           # the rows of w (d = 3's layout, 46 rows; d = 2 uses the first 36; ROW_ALEC)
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
# line diverge within 64 steps at half the step limit; every 4 holds it).  At 1.0 Verlet at
# dt: auto (0.6 of the limit) diverged on a line bounced slack by a drone that starts to bob
# (strain 1.21 at t = 0.41 s); at 0.5 it agrees with RK4 to 1e-6 m
DAMP_CFL = 0.5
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
