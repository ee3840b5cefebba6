"""The line's own forces, dimension-generic: node arrays, axial rows (and the line's damping),
bending, the gather into the generalised forces."""
import numpy as np
from numba import literally, njit

from ._layout import (AXIAL_PAPER, BENDING_CURVATURE, BOTTOM_PAYLOAD, DAMP_CFL, I_AXIAL,
    I_BENDING, I_BOTTOM, I_NA, I_NB, I_SLACK, I_WATER, P_DAMP, P_DIAM, P_EA, P_EI, P_G,
    P_HSTAB, P_MP, P_RHOA, P_RHOA_B, P_RHOW, ROW_R0X, ROW_R0Z, ROW_R1X, ROW_R1Z, ROW_R2Z,
    ROW_R3X, ROW_R3Z, ROW_X, ROW_XS, ROW_Z, ROW_ZS, TAUT, WATER_BODY_B, W_DAMP, W_LA, W_LB,
    W_LDA, W_LDB, W_LDDA, W_LDDB, W_LEN, W_PAY, W_PAYA, W_STEP, _BQ, _BU, _BW, _FAST, row_ale,
    row_el, row_grad, row_s, row_v)
from ._vfe import (_ale_accel_rows, _ale_coefficients, _ale_rows)

__all__ = ['_chord_and_mean_sq', '_axial_lengths', '_row_factors', '_axial_rows', '_curvature_rows',
           '_curvature_energy', '_curvature_tangent', '_stretch_rate', '_row_sum',
           '_length_gradients', '_mobility_interior', '_damping_mobility', '_damping_limit',
           '_damping_rate',
           '_gather_rows', '_gather_rows_ale', '_node_arrays', '_line_forces']


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy", inline="always")
def _chord_and_mean_sq(w, k, k1u, l, d):
    """(d², s²) of the element between nodes k and k1u from the node arrays w[0:2d]: the chord
    squared and the mean length squared s² = eᵀ K̄_l e, K̄_l = (1/30)[[36,3,-36,3],[3,4,-3,-1],
    [-36,-3,36,-3],[3,-1,-3,4]] on every direction (inlined into the vectorised loops; d a
    literal of the caller)."""
    dd = dab = aabb = ab = -0.0              # -0.0 + x is x: the first term is not an add
    for c in range(d):
        dx = w[c, k1u] - w[c, k]
        ax = l * w[d + c, k]
        bx = l * w[d + c, k1u]
        dd += dx * dx
        dab += dx * (ax + bx)
        aabb += ax * ax + bx * bx
        ab += ax * bx
    return dd, (36.0 * dd - 6.0 * dab + 4.0 * aabb - 2.0 * ab) * (1.0 / 30.0)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _axial_lengths(w, na, ne, la, lb, paper, d):
    """Each element's length measure s of the elements [0, ne) of the line (those below na
    of body A, rest length la; the others of body B, lb) into w[row_s(d), k], from the node
    arrays w[0:2d]: the mean length, s² = eᵀ K̄_l e with
    K̄_l = (1/30)[[36,3,-36,3],[3,4,-3,-1],[-36,-3,36,-3],[3,-1,-3,4]] on every direction, or
    the chord d of Eq. (17) with paper: the squares blended, one square root (a root costs as
    much as the rest of the element).  The first of the loops of the axial pass
    (_axial_rows the others): split so, each loop vectorises with fewer alias checks, and
    the damped pass takes s from its rate loop (_stretch_rate) instead.  One loop over both
    bodies, each element's l a select (see _axial_rows).  d (the dimension) is a literal:
    the loop over the directions is unrolled."""
    d = literally(d)
    rs = row_s(d)
    pf = 1.0 if paper else 0.0                   # a blend, not a branch: the loop vectorises
    for kk in range(ne):
        k = np.uint64(kk)
        k1u = k + np.uint64(1)
        l = la if kk < na else lb
        dd, s2 = _chord_and_mean_sq(w, k, k1u, l, d)
        w[rs, k] = np.sqrt(pf * dd + (1.0 - pf) * s2)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy", inline="always")
def _row_factors(cax, cb):
    """(A, B, C, D, E) of the element rows of _axial_rows: cax K̄_l + cb K̄_t on
    (Δ, a, b) = (r1 − r0, l r'_0, l r'_1)."""
    return (-1.2 * cax - 12.0 * cb, 0.1 * cax + 6.0 * cb, -0.1 * cax - 6.0 * cb,
            (4.0 / 30.0) * cax + 4.0 * cb, (-1.0 / 30.0) * cax + 2.0 * cb)


@njit(cache=True, **_FAST, fastmath={"contract"}, error_model="numpy")
def _axial_rows(w, na, ne, la, lb, ea, ei, mga, mgb, tension, nv, slack, d):
    """Element rows of cax K̄_l e + cb K̄_t e + m g ∫S (gravity on the vertical, the last
    direction) for the elements [0, ne) of the line (those below na of body A: rest length
    la, weight mga; the others of body B: lb, mgb), from the node arrays w[0:2d] and the
    length measures s in w[row_s(d)] (_axial_lengths or _stretch_rate) into
    w[2d:5d + 1] = (r0 (d), r1 (d), r3 (d), r2 of the vertical); r2 = −r0 on the other
    directions.  The axial force is N = EA (s − l)/l + nv (nv: the line's damping force,
    _element_forces) and cax = N/s; with slack (1.0) an element carries N only while it is
    longer than its rest length and N > 0 (a line does not push); with 0.0 it is the paper's
    elastic beam.  Three kinds of loop, each unit-stride and branch-free so that it
    vectorises (the unsigned index spares the wraparound select that keeps the compiler from
    it): cax over the elements (in place of s), then the rows of each horizontal direction,
    then those of the vertical.  Each loop runs over both bodies, an element's body
    constants a select on its index: a loop a body left each its own scalar remainder (20
    elements a body are two 8-wide vector iterations and four scalar ones), and VB-VFE 20+20
    cost 1.2x VB-VFE 24+24 (bench/results_vbvfe_step.md).  d is a literal
    (bench/results_dimension.md: this split shape keeps the planar pass's speed, and
    vectorises at d = 3 where one loop does not)."""
    d = literally(d)
    rs = row_s(d)
    r0r = row_el(d)
    r1r = r0r + d
    r3r = r0r + 2 * d
    r2r = r0r + 3 * d
    eala = ea / la
    ealb = ea / lb
    cba = ei / (la * la * la)
    cbb = ei / (lb * lb * lb)
    for kk in range(ne):
        k = np.uint64(kk)
        a = kk < na
        l = la if a else lb
        eal = eala if a else ealb
        s = w[rs, k]
        n = eal * (s - l) + nv
        taut = 1.0 if s > TAUT * l else 0.0
        n = slack * (taut * max(n, 0.0)) + (1.0 - slack) * n
        tension[k] = n
        w[rs, k] = n / s                         # cax: (EA/l)(s - l)/s without damping
    # r0 = A Δ + B (a + b), r1 = C Δ + D a + E b, r3 = C Δ + E a + D b; ∫S = [½, 1/12, ½, −1/12]
    for c in range(d - 1):
        for kk in range(ne):
            k = np.uint64(kk)
            k1u = k + np.uint64(1)
            a = kk < na
            l = la if a else lb
            ca, cbe, cc, cd, ce = _row_factors(w[rs, k], cba if a else cbb)
            dx = w[c, k1u] - w[c, k]
            ax = l * w[d + c, k]
            bx = l * w[d + c, k1u]
            w[r0r + c, k] = ca * dx + cbe * (ax + bx)
            w[r1r + c, k] = l * (cc * dx + cd * ax + ce * bx)
            w[r3r + c, k] = l * (cc * dx + ce * ax + cd * bx)
    c = d - 1
    for kk in range(ne):
        k = np.uint64(kk)
        k1u = k + np.uint64(1)
        a = kk < na
        l = la if a else lb
        mg = mga if a else mgb
        ca, cbe, cc, cd, ce = _row_factors(w[rs, k], cba if a else cbb)
        dz = w[c, k1u] - w[c, k]
        az = l * w[d + c, k]
        bz = l * w[d + c, k1u]
        r0z = ca * dz + cbe * (az + bz) + 0.5 * mg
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
def _stretch_rate(w, na, ne, la, lb, lda, ldb, paper, slack, d):
    """Σ ṡ_k over the elements [0, ne) of the line (below na of body A: l = la, l̇ = lda; the
    others of body B: lb, ldb; one loop, see _axial_rows) that carry axial force (with slack, those
    longer than TAUT × their rest length l; else all): ṡ the rate of
    the element's length measure s (the mean length √(eᵀK̄_l e), or the chord with paper), from
    the node arrays of q in w[0:2d] and of v in w[row_v(d):row_v(d) + 2d];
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
    for kk in range(ne):
        k = np.uint64(kk)
        k1u = k + np.uint64(1)
        a = kk < na
        l = la if a else lb
        ld = lda if a else ldb
        d2 = dab = aabb = ab = -0.0
        dd = ddab = aadd = abd = -0.0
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
    out = _row_sum(w, rr, 0, na)                 # a sum a body: the same bits as before
    if ne > na:
        out += _row_sum(w, rr, na, ne)
    return out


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
        d2, s2 = _chord_and_mean_sq(w, k, k1u, l, d)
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
    if h * damp * mob > DAMP_CFL * W[W_LEN]:
        damp = DAMP_CFL * W[W_LEN] / (h * mob)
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
def _line_forces(q, v, P, I, lens, f, tension, w, ale, vel, d):
    """The line's own forces into f (every row written): gravity (less buoyancy in body B in
    water), axial, bending, the line's damping and, with ale, the ALE terms; v's node arrays
    are left in w with ale, damping or vel (the drag's, _drag).  The state is copied to node
    arrays, the element rows computed in vectorised loops over the whole line (_axial_rows,
    _ale_rows: each element's body constants a select), then gathered into f per node in
    one pass (_gather_rows, _gather_rows_ale).  Straight-line calls: with a loop over the
    bodies around them the compiler stopped vectorising (0.67 µs -> 0.32 µs at N = 40).  d
    is a literal (2 or 3): every loop over the directions is unrolled."""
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
    if ale or vel or damp > 0.0:                 # v's node arrays: ALE, damping, drag (vel)
        _node_arrays(v, w, row_v(d), ne + 1, d)
    water = I[I_WATER] == WATER_BODY_B
    la = lens[W_LA]
    lb = lens[W_LB]
    nv = 0.0
    if damp > 0.0:
        # Kelvin–Voigt on the mean strain rate of the line, ε̄̇ = Σ ṡ / L over its taut
        # elements (DESIGN §2.6): the slow axial modes (a payload bouncing on the line) are
        # damped as a material would damp them, the element-scale waves are not (they would
        # set the explicit step).  Over L, not over the taut length: one element taut in a
        # slack line is then damped by c/L, not as a dashpot c/l of its own (that is a
        # 4c/(ρA l²) rate, 20× above RK4's step on the snap)
        rate = _stretch_rate(w, na, ne, la, lb, lens[W_LDA], lens[W_LDB], paper, slack, d)
        # Σ ṡ is the growth of the line's arc length; the material's share of it is that less
        # what the drum pays out, L̇ at the top's stretch s_0/l (a winch paying out read as a
        # stretch rate was a dashpot force c L̇ / L, the whole pull of a payload at ζ = 0.3 and
        # 0.5 m/s).  Per element, s_k l̇/l taken off each body instead, the junction sliding
        # over a line strained unevenly (a hanging one) reads as a stretch of its own
        pay = lens[W_PAY]
        if pay != 0.0:
            ltop = la if na > 0 else lb
            s0 = w[row_s(d), 0]
            if slack == 0.0 or s0 > TAUT * ltop:
                rate -= s0 / ltop * pay
        # an explicit step holds c to what it can take (_damping_limit, once a step)
        if lens[W_STEP] > 0.0:
            damp = lens[W_DAMP]
        nv = damp * rate / lens[W_LEN]
    else:
        _axial_lengths(w, na, ne, la, lb, paper, d)
    # body B in water: buoyancy ρ_w A g folded into its weight
    area = np.pi * P[P_DIAM] ** 2 / 4.0
    mgb = lb * g * (rhoa - (P[P_RHOW] * area if water else 0.0))
    _axial_rows(w, na, ne, la, lb, ea, eil, rhoa * la * g, mgb, tension, nv, slack, d)
    if d == 2 and curv:                          # planar only (Tether refuses it in 3D)
        _curvature_rows(w, 0, na, la, ei)
        if ne > na:
            _curvature_rows(w, na, ne, lb, ei)
    if ale:
        # a body at rest (l̇ = 0, its ends fixed in the material) gives zero rows
        # (one call a direction, written out: a loop over them around the calls cost 5 %
        # of a VB-VFE step).  The top of A moves in the material at the winch's −L̇.
        ma = rhoa * la
        ua = -lens[W_PAY] / la
        mb = P[P_RHOA_B] * lb
        lda = lens[W_LDA]
        ldb = lens[W_LDB]
        _ale_coefficients(w, na, ne, la, lb, lda, ldb, ua, ma, mb)
        _ale_rows(w, 0, na, ne, la, lb, lda, ldb, d)
        _ale_rows(w, 1, na, ne, la, lb, lda, ldb, d)
        if d == 3:
            _ale_rows(w, 2, na, ne, la, lb, lda, ldb, d)
        if lens[W_PAYA] != 0.0:
            uaa = -lens[W_PAYA] / la
            for c in range(d):
                _ale_accel_rows(w, c, 0, na, 0, la, lens[W_LDDA], uaa, ma, d)
            if ne > na:
                for c in range(d):
                    _ale_accel_rows(w, c, na, ne, na - ne, lb, lens[W_LDDB], 0.0, mb, d)
        _gather_rows_ale(f, w, ne, d)
    else:
        _gather_rows(f, w, ne, d)
