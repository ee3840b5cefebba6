"""Measure first: the element pass (node arrays, mean-length axial force, linear bending,
gravity, gathered per node) with the dimension d a compile-time constant of one source, for
d = 2 and d = 3, against today's planar kernels; a loop over the bodies against one
straight-line call per body.

    python bench/bench_dimension.py [--quick] [--out bench/results_dimension.md]

The d-generic node arrays w hold the rows [x_0..x_{d-1}, x'_0..x'_{d-1}], the element rows
[r0 (d), r1 (d), r3 (d), -r2 of the last axis] (for d = 2 today's layout, w[4:11]), and the
split shapes one scratch row more (cax); gravity acts on the last axis (z up).  The shapes:

- today: _kernels._node_arrays, _axial_lengths and _axial_rows (one call each per body: the
  axial pass's two loops), _gather_rows (d = 2); and
  _kernels._element_forces itself with no drag, payload or damping, which is that pass;
- factory: make_element_pass(d) builds @njit functions that close over the integer D (numba
  freezes a closure's integers as constants), inner loops `for a in range(D)`, the element
  rows either in one loop over the elements (as today's) or split: one loop for the axial
  force (the dot products over the axes; cax into a scratch row), then one loop per axis
  for its rows; the split rows also compiled into the pass (inline="always");
- literal: module-level functions taking d as an argument made literal (numba.literally, the
  pattern of _kernels._forward), the split rows: one cacheable source compiled per d;
- written out: d = 3 by hand in one element loop, like today's d = 2;
- loop over the bodies: `for b in range(2 if ne > na else 1)` around the element rows
  instead of two straight-line calls.

Every figure is measured in this run: µs of process CPU time per call of the pass (many calls
inside one compiled loop per timing, so the Python call is not in it), the median over the
repeats with the lowest–highest, the variants interleaved within each repeat, each repeat at
its own random layout of the arrays modulo 4 KiB; the ratios are taken per repeat, then their
median.  Before the timing every d = 2 pass is checked against today's kernels to round-off,
and every d = 3 pass on a planar state (y = 0: the d = 2 forces in x, z, zero in y) and on
that state turned about the vertical (the forces turn with it).  The vectoriser's view of each
element-row kernel (the trip counts its vector loops start at, its runtime alias checks, its
remarks from a second process) is in the second table.
"""
import argparse
import collections
import importlib
import os
import platform
import re
import subprocess
import sys
import time

import numba
import numpy as np
from numba import literally, njit

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

from common import MODEL_ONE_LINE, base_package, write_report  # noqa: E402

# "today" is the planar kernels this measurement was made against: the package before the
# spatial model (common.PLANAR_BASE), beside this one
K = importlib.import_module(base_package().__name__ + ".model._kernels")

# the options of today's element kernels
OPTS = dict(**K._FAST, fastmath={"contract"}, error_model="numpy")
TAUT = K.TAUT


# --- shape (a): a factory closing over D ------------------------------------------------------
def make_element_pass(d, split=True, inline=False, init=-0.0):
    """The d-generic node arrays, element rows and gather, compiled for the dimension d (a
    constant of the code: a closure integer, inner loops `for a in range(D)` that the
    compiler unrolls).  The element rows either in one loop over the elements (split=False:
    the axis loop that forms the rows reloads the node arrays after the first stores) or split
    (split=True): one loop over the elements for the axial force (the dot products over the
    axes, cax into the scratch row w[5d+1]), then per axis one loop over the elements for its
    rows.  inline: the element rows compiled into the pass (numba's inline="always").
    `init` starts the dot products' sums (-0.0: x + -0.0 folds to x, +0.0 does not).
    Returns the compiled functions: node_arrays, axial_rows, gather_rows, element_pass (one
    straight-line call per body) and element_pass_loop (a loop over the bodies)."""
    D = int(d)
    LAST = D - 1                      # gravity acts on the last axis (z up)
    R0, R1, R3, R2 = 2 * D, 3 * D, 4 * D, 5 * D     # element rows r0, r1, r3; -r2 of the last
    CAX = 5 * D + 1                   # the split rows' cax per element
    Z0 = float(init)
    rows_opts = dict(OPTS, inline="always") if inline else OPTS

    @njit(**OPTS)
    def node_arrays(x, w, nn):
        for ii in range(nn):
            i = np.uint64(ii)
            for a in range(D):
                w[a, i] = x[2 * i, a]
                w[D + a, i] = x[2 * i + 1, a]

    @njit(**rows_opts)
    def axial_rows_fused(w, k0, k1, l, ea, ei, mg, paper, tension, nv, slack):
        eal = ea / l
        cb = ei / (l * l * l)
        pf = 1.0 if paper else 0.0
        for kk in range(k0, k1):
            k = np.uint64(kk)
            k1u = k + np.uint64(1)
            # the element's dot products: |Δ|², Δ·(a + b), |a|² + |b|², a·b
            dd = Z0
            dab = Z0
            aabb = Z0
            ab = Z0
            for a in range(D):
                dx = w[a, k1u] - w[a, k]
                ax = l * w[D + a, k]
                bx = l * w[D + a, k1u]
                dd += dx * dx
                dab += dx * (ax + bx)
                aabb += ax * ax + bx * bx
                ab += ax * bx
            s2 = (36.0 * dd - 6.0 * dab + 4.0 * aabb - 2.0 * ab) * (1.0 / 30.0)
            s = np.sqrt(pf * dd + (1.0 - pf) * s2)
            n = eal * (s - l) + nv
            taut = 1.0 if s > TAUT * l else 0.0
            n = slack * (taut * max(n, 0.0)) + (1.0 - slack) * n
            cax = n / s
            tension[k] = n
            ca = -1.2 * cax - 12.0 * cb
            cbb = 0.1 * cax + 6.0 * cb
            cc = -0.1 * cax - 6.0 * cb
            cd = (4.0 / 30.0) * cax + 4.0 * cb
            ce = (-1.0 / 30.0) * cax + 2.0 * cb
            for a in range(D):
                dx = w[a, k1u] - w[a, k]
                ax = l * w[D + a, k]
                bx = l * w[D + a, k1u]
                if a == LAST:                # a constant once the loop is unrolled
                    r0 = ca * dx + cbb * (ax + bx) + 0.5 * mg
                    w[R0 + a, k] = r0
                    w[R2, k] = r0 - mg
                    w[R1 + a, k] = l * (cc * dx + cd * ax + ce * bx + mg * (1.0 / 12.0))
                    w[R3 + a, k] = l * (cc * dx + ce * ax + cd * bx - mg * (1.0 / 12.0))
                else:
                    w[R0 + a, k] = ca * dx + cbb * (ax + bx)
                    w[R1 + a, k] = l * (cc * dx + cd * ax + ce * bx)
                    w[R3 + a, k] = l * (cc * dx + ce * ax + cd * bx)

    @njit(**rows_opts)
    def axial_rows_split(w, k0, k1, l, ea, ei, mg, paper, tension, nv, slack):
        eal = ea / l
        cb = ei / (l * l * l)
        pf = 1.0 if paper else 0.0
        for kk in range(k0, k1):             # the axial force: loads, then two stores
            k = np.uint64(kk)
            k1u = k + np.uint64(1)
            dd = Z0
            dab = Z0
            aabb = Z0
            ab = Z0
            for a in range(D):
                dx = w[a, k1u] - w[a, k]
                ax = l * w[D + a, k]
                bx = l * w[D + a, k1u]
                dd += dx * dx
                dab += dx * (ax + bx)
                aabb += ax * ax + bx * bx
                ab += ax * bx
            s2 = (36.0 * dd - 6.0 * dab + 4.0 * aabb - 2.0 * ab) * (1.0 / 30.0)
            s = np.sqrt(pf * dd + (1.0 - pf) * s2)
            n = eal * (s - l) + nv
            taut = 1.0 if s > TAUT * l else 0.0
            n = slack * (taut * max(n, 0.0)) + (1.0 - slack) * n
            w[CAX, k] = n / s
            tension[k] = n
        for a in range(D):                   # per axis (unrolled): its rows
            for kk in range(k0, k1):
                k = np.uint64(kk)
                k1u = k + np.uint64(1)
                cax = w[CAX, k]
                ca = -1.2 * cax - 12.0 * cb
                cbb = 0.1 * cax + 6.0 * cb
                cc = -0.1 * cax - 6.0 * cb
                cd = (4.0 / 30.0) * cax + 4.0 * cb
                ce = (-1.0 / 30.0) * cax + 2.0 * cb
                dx = w[a, k1u] - w[a, k]
                ax = l * w[D + a, k]
                bx = l * w[D + a, k1u]
                if a == LAST:
                    r0 = ca * dx + cbb * (ax + bx) + 0.5 * mg
                    w[R0 + a, k] = r0
                    w[R2, k] = r0 - mg
                    w[R1 + a, k] = l * (cc * dx + cd * ax + ce * bx + mg * (1.0 / 12.0))
                    w[R3 + a, k] = l * (cc * dx + ce * ax + cd * bx - mg * (1.0 / 12.0))
                else:
                    w[R0 + a, k] = ca * dx + cbb * (ax + bx)
                    w[R1 + a, k] = l * (cc * dx + cd * ax + ce * bx)
                    w[R3 + a, k] = l * (cc * dx + ce * ax + cd * bx)

    axial_rows = axial_rows_split if split else axial_rows_fused

    @njit(**OPTS)
    def gather_rows(f, w, ne):
        for a in range(D):
            f[0, a] = -w[R0 + a, 0]
            f[1, a] = -w[R1 + a, 0]
        for ii in range(1, ne):
            i = np.uint64(ii)
            p = i - np.uint64(1)
            for a in range(D):
                if a == LAST:
                    f[2 * i, a] = w[R2, p] - w[R0 + a, i]
                else:
                    f[2 * i, a] = w[R0 + a, p] - w[R0 + a, i]
                f[2 * i + 1, a] = -w[R3 + a, p] - w[R1 + a, i]
        e = ne - 1
        for a in range(D):
            f[2 * ne, a] = w[R2, e] if a == LAST else w[R0 + a, e]
            f[2 * ne + 1, a] = -w[R3 + a, e]

    @njit(**OPTS)
    def element_pass(q, w, f, tension, prm, nb):
        na = nb[0]
        ne = nb[1]
        node_arrays(q, w, ne + 1)
        axial_rows(w, 0, na, prm[0], prm[2], prm[3], prm[4], prm[6] > 0.0, tension, prm[8],
                   prm[7])
        if ne > na:
            axial_rows(w, na, ne, prm[1], prm[2], prm[3], prm[5], prm[6] > 0.0, tension,
                       prm[8], prm[7])
        gather_rows(f, w, ne)

    @njit(**OPTS)
    def element_pass_loop(q, w, f, tension, prm, nb):
        na = nb[0]
        ne = nb[1]
        node_arrays(q, w, ne + 1)
        for b in range(2 if ne > na else 1):          # a trip count the compiler cannot see
            k0 = 0 if b == 0 else na
            k1 = na if b == 0 else ne
            axial_rows(w, k0, k1, prm[b], prm[2], prm[3], prm[4 + b], prm[6] > 0.0,
                       tension, prm[8], prm[7])
        gather_rows(f, w, ne)

    return dict(node_arrays=node_arrays, axial_rows=axial_rows, gather_rows=gather_rows,
                element_pass=element_pass, element_pass_loop=element_pass_loop)


# --- shape (c): d a literal argument (cacheable, one source), the element rows split --------
@njit(cache=True, **OPTS)
def lit_node_arrays(x, w, nn, d):
    d = literally(d)
    for ii in range(nn):
        i = np.uint64(ii)
        for a in range(d):
            w[a, i] = x[2 * i, a]
            w[d + a, i] = x[2 * i + 1, a]


@njit(cache=True, **OPTS)
def lit_axial_rows(w, k0, k1, l, ea, ei, mg, paper, tension, nv, slack, d):
    d = literally(d)
    last = d - 1
    r0r, r1r, r3r, r2r, caxr = 2 * d, 3 * d, 4 * d, 5 * d, 5 * d + 1
    eal = ea / l
    cb = ei / (l * l * l)
    pf = 1.0 if paper else 0.0
    for kk in range(k0, k1):
        k = np.uint64(kk)
        k1u = k + np.uint64(1)
        dd = -0.0
        dab = -0.0
        aabb = -0.0
        ab = -0.0
        for a in range(d):
            dx = w[a, k1u] - w[a, k]
            ax = l * w[d + a, k]
            bx = l * w[d + a, k1u]
            dd += dx * dx
            dab += dx * (ax + bx)
            aabb += ax * ax + bx * bx
            ab += ax * bx
        s2 = (36.0 * dd - 6.0 * dab + 4.0 * aabb - 2.0 * ab) * (1.0 / 30.0)
        s = np.sqrt(pf * dd + (1.0 - pf) * s2)
        n = eal * (s - l) + nv
        taut = 1.0 if s > TAUT * l else 0.0
        n = slack * (taut * max(n, 0.0)) + (1.0 - slack) * n
        w[caxr, k] = n / s
        tension[k] = n
    for a in range(d):
        for kk in range(k0, k1):
            k = np.uint64(kk)
            k1u = k + np.uint64(1)
            cax = w[caxr, k]
            ca = -1.2 * cax - 12.0 * cb
            cbb = 0.1 * cax + 6.0 * cb
            cc = -0.1 * cax - 6.0 * cb
            cd = (4.0 / 30.0) * cax + 4.0 * cb
            ce = (-1.0 / 30.0) * cax + 2.0 * cb
            dx = w[a, k1u] - w[a, k]
            ax = l * w[d + a, k]
            bx = l * w[d + a, k1u]
            if a == last:
                r0 = ca * dx + cbb * (ax + bx) + 0.5 * mg
                w[r0r + a, k] = r0
                w[r2r, k] = r0 - mg
                w[r1r + a, k] = l * (cc * dx + cd * ax + ce * bx + mg * (1.0 / 12.0))
                w[r3r + a, k] = l * (cc * dx + ce * ax + cd * bx - mg * (1.0 / 12.0))
            else:
                w[r0r + a, k] = ca * dx + cbb * (ax + bx)
                w[r1r + a, k] = l * (cc * dx + cd * ax + ce * bx)
                w[r3r + a, k] = l * (cc * dx + ce * ax + cd * bx)


@njit(cache=True, **OPTS)
def lit_gather_rows(f, w, ne, d):
    d = literally(d)
    last = d - 1
    r0r, r1r, r3r, r2r = 2 * d, 3 * d, 4 * d, 5 * d
    for a in range(d):
        f[0, a] = -w[r0r + a, 0]
        f[1, a] = -w[r1r + a, 0]
    for ii in range(1, ne):
        i = np.uint64(ii)
        p = i - np.uint64(1)
        for a in range(d):
            if a == last:
                f[2 * i, a] = w[r2r, p] - w[r0r + a, i]
            else:
                f[2 * i, a] = w[r0r + a, p] - w[r0r + a, i]
            f[2 * i + 1, a] = -w[r3r + a, p] - w[r1r + a, i]
    e = ne - 1
    for a in range(d):
        f[2 * ne, a] = w[r2r, e] if a == last else w[r0r + a, e]
        f[2 * ne + 1, a] = -w[r3r + a, e]


@njit(cache=True, **OPTS)
def lit_element_pass(q, w, f, tension, prm, nb, d):
    d = literally(d)
    na = nb[0]
    ne = nb[1]
    lit_node_arrays(q, w, ne + 1, d)
    lit_axial_rows(w, 0, na, prm[0], prm[2], prm[3], prm[4], prm[6] > 0.0, tension, prm[8],
                   prm[7], d)
    if ne > na:
        lit_axial_rows(w, na, ne, prm[1], prm[2], prm[3], prm[5], prm[6] > 0.0, tension,
                       prm[8], prm[7], d)
    lit_gather_rows(f, w, ne, d)


# --- today's planar kernels, and shape (b): d = 3 written out ---------------------------------
@njit(cache=True, **OPTS)
def today_rows(w, k0, k1, l, ea, ei, mg, paper, tension, nv, slack):
    """Today's axial pass of one body: its two loops, the length measures
    (_kernels._axial_lengths), then the rows (_kernels._axial_rows)."""
    K._axial_lengths(w, k0, k1, l, paper)
    K._axial_rows(w, k0, k1, l, ea, ei, mg, tension, nv, slack)


@njit(cache=True, **OPTS)
def today_pass(q, w, f, tension, prm, nb):
    na = nb[0]
    ne = nb[1]
    K._node_arrays(q, w, 0, ne + 1)
    today_rows(w, 0, na, prm[0], prm[2], prm[3], prm[4], prm[6] > 0.0, tension, prm[8],
               prm[7])
    if ne > na:
        today_rows(w, na, ne, prm[1], prm[2], prm[3], prm[5], prm[6] > 0.0, tension,
                   prm[8], prm[7])
    K._gather_rows(f, w, ne)


@njit(cache=True, **OPTS)
def today_pass_loop(q, w, f, tension, prm, nb):
    na = nb[0]
    ne = nb[1]
    K._node_arrays(q, w, 0, ne + 1)
    for b in range(2 if ne > na else 1):
        k0 = 0 if b == 0 else na
        k1 = na if b == 0 else ne
        today_rows(w, k0, k1, prm[b], prm[2], prm[3], prm[4 + b], prm[6] > 0.0, tension,
                   prm[8], prm[7])
    K._gather_rows(f, w, ne)


@njit(cache=True, **OPTS)
def _node_arrays3(x, w, nn):
    for ii in range(nn):
        i = np.uint64(ii)
        w[0, i] = x[2 * i, 0]
        w[1, i] = x[2 * i, 1]
        w[2, i] = x[2 * i, 2]
        w[3, i] = x[2 * i + 1, 0]
        w[4, i] = x[2 * i + 1, 1]
        w[5, i] = x[2 * i + 1, 2]


@njit(cache=True, **OPTS)
def _axial_rows3(w, k0, k1, l, ea, ei, mg, paper, tension, nv, slack):
    eal = ea / l
    cb = ei / (l * l * l)
    pf = 1.0 if paper else 0.0
    for kk in range(k0, k1):
        k = np.uint64(kk)
        k1u = k + np.uint64(1)
        dx = w[0, k1u] - w[0, k]
        dy = w[1, k1u] - w[1, k]
        dz = w[2, k1u] - w[2, k]
        ax = l * w[3, k]
        ay = l * w[4, k]
        az = l * w[5, k]
        bx = l * w[3, k1u]
        by = l * w[4, k1u]
        bz = l * w[5, k1u]
        d2 = dx * dx + dy * dy + dz * dz
        s2 = (36.0 * d2 - 6.0 * (dx * (ax + bx) + dy * (ay + by) + dz * (az + bz))
              + 4.0 * (ax * ax + ay * ay + az * az + bx * bx + by * by + bz * bz)
              - 2.0 * (ax * bx + ay * by + az * bz)) * (1.0 / 30.0)
        s = np.sqrt(pf * d2 + (1.0 - pf) * s2)
        n = eal * (s - l) + nv
        taut = 1.0 if s > TAUT * l else 0.0
        n = slack * (taut * max(n, 0.0)) + (1.0 - slack) * n
        cax = n / s
        tension[k] = n
        ca = -1.2 * cax - 12.0 * cb
        cbb = 0.1 * cax + 6.0 * cb
        cc = -0.1 * cax - 6.0 * cb
        cd = (4.0 / 30.0) * cax + 4.0 * cb
        ce = (-1.0 / 30.0) * cax + 2.0 * cb
        w[6, k] = ca * dx + cbb * (ax + bx)
        w[7, k] = ca * dy + cbb * (ay + by)
        r0z = ca * dz + cbb * (az + bz) + 0.5 * mg
        w[8, k] = r0z
        w[15, k] = r0z - mg
        w[9, k] = l * (cc * dx + cd * ax + ce * bx)
        w[10, k] = l * (cc * dy + cd * ay + ce * by)
        w[11, k] = l * (cc * dz + cd * az + ce * bz + mg * (1.0 / 12.0))
        w[12, k] = l * (cc * dx + ce * ax + cd * bx)
        w[13, k] = l * (cc * dy + ce * ay + cd * by)
        w[14, k] = l * (cc * dz + ce * az + cd * bz - mg * (1.0 / 12.0))


@njit(cache=True, **OPTS)
def _gather_rows3(f, w, ne):
    f[0, 0] = -w[6, 0]
    f[0, 1] = -w[7, 0]
    f[0, 2] = -w[8, 0]
    f[1, 0] = -w[9, 0]
    f[1, 1] = -w[10, 0]
    f[1, 2] = -w[11, 0]
    for ii in range(1, ne):
        i = np.uint64(ii)
        p = i - np.uint64(1)
        f[2 * i, 0] = w[6, p] - w[6, i]
        f[2 * i, 1] = w[7, p] - w[7, i]
        f[2 * i, 2] = w[15, p] - w[8, i]
        f[2 * i + 1, 0] = -w[12, p] - w[9, i]
        f[2 * i + 1, 1] = -w[13, p] - w[10, i]
        f[2 * i + 1, 2] = -w[14, p] - w[11, i]
    e = ne - 1
    f[2 * ne, 0] = w[6, e]
    f[2 * ne, 1] = w[7, e]
    f[2 * ne, 2] = w[15, e]
    f[2 * ne + 1, 0] = -w[12, e]
    f[2 * ne + 1, 1] = -w[13, e]
    f[2 * ne + 1, 2] = -w[14, e]


@njit(cache=True, **OPTS)
def unrolled3_pass(q, w, f, tension, prm, nb):
    na = nb[0]
    ne = nb[1]
    _node_arrays3(q, w, ne + 1)
    _axial_rows3(w, 0, na, prm[0], prm[2], prm[3], prm[4], prm[6] > 0.0, tension, prm[8],
                 prm[7])
    if ne > na:
        _axial_rows3(w, na, ne, prm[1], prm[2], prm[3], prm[5], prm[6] > 0.0, tension,
                     prm[8], prm[7])
    _gather_rows3(f, w, ne)


# --- timing loops (compiled: the Python call is not in the timing) ----------------------------
def make_timer(fn, d=0):
    """A compiled loop of `reps` calls of the pass fn (d > 0: fn takes d as a literal)."""
    if d:
        @njit(**OPTS)
        def run(reps, q, w, f, tension, prm, nb):
            for _ in range(reps):
                fn(q, w, f, tension, prm, nb, d)
            return f[0, 0]
    else:
        @njit(**OPTS)
        def run(reps, q, w, f, tension, prm, nb):
            for _ in range(reps):
                fn(q, w, f, tension, prm, nb)
            return f[0, 0]
    return run


@njit(**OPTS)
def time_element_forces(reps, q, v, P, I, lens, f, tension, w):
    for _ in range(reps):
        K._element_forces(q, v, P, I, lens, f, tension, w, False)
    return f[0, 0]


# --- the line and its state ------------------------------------------------------------------
def line_params(n):
    """Model I's line (L = 10 m) as two bodies of n/2 elements each, slack line, mean length."""
    line = MODEL_ONE_LINE
    area = np.pi * line["diameter"] ** 2 / 4.0
    ea = line["youngs_modulus"] * area
    ei = line["youngs_modulus"] * np.pi * line["diameter"] ** 4 / 64.0
    rhoa = line["density"] * area
    na = n // 2
    la = 4.0 / na
    lb = (line["length"] - 4.0) / (n - na)
    g = 9.81
    # la, lb, EA, EI, m_A g, m_B g, paper, slack, damping force
    # (the weights formed as _element_forces forms them, so its forces are equal to the bit)
    prm = np.array([la, lb, ea, ei, rhoa * la * g, lb * g * rhoa, 0.0, 1.0, 0.0])
    return prm, np.array([na, n], dtype=np.int64), dict(ea=ea, ei=ei, rhoa=rhoa, g=g,
                                                        length=line["length"])


def planar_state(prm, nb, seed=1):
    """A bent line, 3 % shorter along its length than at rest, with its nodes' gradients
    perturbed: where it bends most its elements are taut, elsewhere slack. (2(N+1), 2)."""
    na, ne = nb
    s = np.concatenate([prm[0] * np.arange(na), prm[0] * na + prm[1] * np.arange(ne - na + 1)])
    u = 0.97 * s
    rng = np.random.default_rng(seed)
    q = np.zeros((2 * (ne + 1), 2))
    q[0::2, 0] = 0.3 * np.sin(u)
    q[0::2, 1] = -u
    q[1::2] = (0.97 * np.c_[0.3 * np.cos(u), -np.ones_like(u)]
               + 0.01 * rng.standard_normal((ne + 1, 2)))
    return q


def to_3d(x2, phi):
    """A planar (x, z) array turned about the vertical by phi into (x, y, z)."""
    x3 = np.zeros((x2.shape[0], 3))
    x3[:, 0] = np.cos(phi) * x2[:, 0]
    x3[:, 1] = np.sin(phi) * x2[:, 0]
    x3[:, 2] = x2[:, 1]
    return x3


def rows(d):
    """Scratch rows of a d-generic pass: node arrays (2d), element rows (3d + 1), cax."""
    return 5 * d + 2


def run_pass(fn, q, prm, nb, d, *extra):
    ne = nb[1]
    w = np.zeros((rows(d), ne + 1))
    f = np.full(q.shape, np.nan)                  # every row must be written
    tension = np.full(ne, np.nan)
    fn(q, w, f, tension, prm, nb, *extra)
    return f, tension


def check(variants, n):
    """Every pass against today's kernels (d = 2), or on the planar state and on it turned
    about the vertical (d = 3); raises if one is off.  Returns the largest relative error."""
    prm, nb, line = line_params(n)
    out = {}
    for paper, slack in ((0.0, 1.0), (1.0, 1.0), (0.0, 0.0), (1.0, 0.0)):
        p = prm.copy()
        p[6] = paper
        p[7] = slack
        q2 = planar_state(p, nb)
        f0, t0 = run_pass(today_pass, q2, p, nb, 2)
        # _element_forces itself on the same line (no drag, payload or damping)
        P, I, lens = element_forces_inputs(p, nb, line)
        f1 = np.zeros_like(q2)
        t1 = np.zeros(nb[1])
        K._element_forces(q2, np.zeros_like(q2), P, I, lens, f1, t1, np.zeros((36, nb[1] + 1)),
                          False)
        assert np.array_equal(f0, f1) and np.array_equal(t0, t1), "today_pass != _element_forces"
        scale = np.abs(f0).max()
        for v in variants:
            if v["kind"] != "pass":
                continue
            name, fn, extra = v["name"], v["fn"], v["extra"]
            if v["d"] == 2:
                f, t = run_pass(fn, q2, p, nb, 2, *extra)
                err = np.abs(f - f0).max() / scale
                assert err < 1e-9 and np.allclose(t, t0, rtol=1e-12, atol=0), (name, err)
            else:
                f, t = run_pass(fn, to_3d(q2, 0.0), p, nb, 3, *extra)
                err = np.abs(f[:, [0, 2]] - f0).max() / scale
                assert err < 1e-9 and np.all(f[:, 1] == 0.0), (name, "planar", err)
                assert np.allclose(t, t0, rtol=1e-12, atol=0), name
                phi = 0.7
                f, t = run_pass(fn, to_3d(q2, phi), p, nb, 3, *extra)
                err_r = np.abs(f - to_3d(f0, phi)).max() / scale
                assert err_r < 1e-9 and np.allclose(t, t0, rtol=1e-12, atol=0), (name, err_r)
                err = max(err, err_r)
            out[name] = max(out.get(name, 0.0), err)
    return out


def element_forces_inputs(prm, nb, line):
    """P, I and the body lengths of _kernels._element_forces for the line of prm."""
    P = np.zeros(K.NP_FLOAT)
    I = np.zeros(K.NP_INT, dtype=np.int64)
    na, ne = nb
    I[K.I_NA] = na
    I[K.I_NB] = ne - na
    I[K.I_AXIAL] = K.AXIAL_PAPER if prm[6] > 0 else K.AXIAL_MEAN_LENGTH
    I[K.I_SLACK] = 1 if prm[7] > 0 else 0
    I[K.I_BENDING] = K.BENDING_LINEAR
    P[K.P_EA] = line["ea"]
    P[K.P_EI] = line["ei"]
    P[K.P_RHOA] = line["rhoa"]
    P[K.P_RHOA_B] = line["rhoa"]
    P[K.P_G] = line["g"]
    P[K.P_L] = line["length"]
    P[K.P_DIAM] = MODEL_ONE_LINE["diameter"]
    lens = np.zeros(64)
    lens[0] = prm[0]
    lens[1] = prm[1]
    return P, I, lens


# --- where the arrays lie: one layout per repeat, the same for every variant -----------------
PAGE = 4096
SLOT = 1 << 16                      # bytes per array slot (the largest array is 36 KB)


class Arena:
    """The arrays of a timing carved out of one buffer, each at the start of its own slot
    plus an offset: their addresses modulo 4 KiB (which decide whether a store and a later
    load of another array collide in the store buffer) are the layout's, not the allocator's."""

    def __init__(self, nslots):
        self.buf = np.zeros((nslots * SLOT + PAGE) // 8)
        self.base = (-self.buf.ctypes.data % PAGE) // 8        # first page boundary

    def view(self, slot, offset, shape):
        i = self.base + (slot * SLOT + offset) // 8
        return self.buf[i:i + int(np.prod(shape))].reshape(shape)


def timing_arrays(arena, offsets, v, q, n, prm, nb, line):
    """The arguments of variant v's timer at the layout `offsets` (bytes, one per slot)."""
    d = v["d"]
    qv = arena.view(0, offsets[0], q.shape)
    qv[:] = q
    f = arena.view(2, offsets[2], q.shape)
    tension = arena.view(3, offsets[3], (n,))
    if v["kind"] == "pass":
        w = arena.view(1, offsets[1], (rows(d), n + 1))
        return (qv, w, f, tension, prm, nb)
    P, I, lens = element_forces_inputs(prm, nb, line)
    w = arena.view(1, offsets[1], (36, n + 1))
    vv = arena.view(4, 0, q.shape)
    vv[:] = 0.0
    return (qv, vv, P, I, lens, f, tension, w)


def vector_loops(fn, d):
    """The trip counts from which the element loops of fn (compiled once; for a literal d,
    its signature for d) take their vector code (the compiler's minimum-iterations checks;
    none: no vector loop)."""
    sig = [s for s in fn.signatures if f"Literal[int]({d})" in str(s)] or fn.signatures
    ir = fn.inspect_llvm(sig[0])
    pattern = r"%min\.iters\.check\S* = icmp (?:samesign )?[us]lt i64 %\S+, (\d+)"
    return [int(m) for m in re.findall(pattern, ir)]


def row_kernels():
    """The element-row kernels as fresh, uncached copies (their code can be read):
    (label, d, dispatcher, whether d is a literal argument)."""
    out = [("today's _axial_lengths and _axial_rows", 2, njit(**OPTS)(today_rows.py_func),
            False),
           ("written out, one element loop", 3, njit(**OPTS)(_axial_rows3.py_func), False)]
    for d in (2, 3):
        out.append(("factory, one element loop", d,
                    make_element_pass(d, split=False)["axial_rows"], False))
    for d in (2, 3):
        out.append(("factory, split", d, make_element_pass(d)["axial_rows"], False))
    lit = njit(**OPTS)(lit_axial_rows.py_func)
    for d in (2, 3):
        out.append(("literal d, split", d, lit, True))
    return out


def compile_row_kernel(fn, d, literal):
    prm, _, _ = line_params(40)
    call = (np.zeros((rows(d), 41)), 0, 20, prm[0], prm[2], prm[3], prm[4], False,
            np.zeros(40), 0.0, 1.0)
    fn(*call, d) if literal else fn(*call)


def inspect_row_kernel(fn, d, literal):
    """(vector loops' minimum trip counts, range-overlap checks, distance checks)."""
    compile_row_kernel(fn, d, literal)
    sig = [s for s in fn.signatures if f"Literal[int]({d})" in str(s)] or fn.signatures
    ir = fn.inspect_llvm(sig[0])
    return (vector_loops(fn, d), len(re.findall(r"%bound0\d* = icmp", ir)),
            len(re.findall(r"%diff\.check\d* = icmp", ir)))


def print_remarks():
    """(--remarks) Compile the element-row kernels with the loop vectoriser's remarks on,
    each after a marker line on stderr."""
    import llvmlite.binding as llvm
    for kind in ("", "-missed", "-analysis"):
        llvm.set_option("", f"-pass-remarks{kind}=loop-vectorize")
    for label, d, fn, lit in row_kernels():
        print(f"@@ {label} @@ {d}", file=sys.stderr, flush=True)
        compile_row_kernel(fn, d, lit)
        sys.stderr.flush()


def compiler_remarks():
    """{(label, d): the vectoriser's remarks on the kernel's loops}, from a second process."""
    out = subprocess.run([sys.executable, os.path.abspath(__file__), "--remarks"],
                         capture_output=True, text=True, check=True).stderr
    notes = {}
    key = None
    for line in out.splitlines():
        if line.startswith("@@ "):
            label, d = line[3:].split(" @@ ")
            key = (label, int(d))
            notes[key] = collections.Counter()
        elif key and "remark:" in line and "interleaving is not beneficial" not in line:
            notes[key][line.split("remark:", 1)[1].split(":0:0:", 1)[-1].strip()] += 1
    return {k: "; ".join(f"{n} × {text}" for text, n in v.items()) for k, v in notes.items()}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer repeats and calls, N = 40 only")
    ap.add_argument("--out", default=os.path.join(HERE, "results_dimension.md"))
    ap.add_argument("--remarks", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.remarks:
        print_remarks()
        return
    sizes = (40,) if args.quick else (40, 120)
    repeats, calls = (15, 1000) if args.quick else (101, 5000)
    cpu0 = time.process_time()

    shapes = {}
    for d in (2, 3):
        shapes["fused", d] = make_element_pass(d, split=False)
        shapes["split", d] = make_element_pass(d)
        shapes["split +0.0", d] = make_element_pass(d, init=0.0)
        shapes["split inlined", d] = make_element_pass(d, inline=True)

    def var(name, d, fn, extra=(), kind="pass"):
        return dict(name=name, d=d, fn=fn, extra=extra, kind=kind)

    variants = [
        var("today: _node_arrays, _axial_lengths and _axial_rows per body, _gather_rows", 2, today_pass),
        var("today, loop over the bodies", 2, today_pass_loop),
        var("today: _element_forces (no drag, payload, damping)", 2, None, kind="ef")]
    for d in (2, 3):
        variants += [
            var(f"factory, one element loop, d = {d}", d, shapes["fused", d]["element_pass"]),
            var(f"factory, split, d = {d}", d, shapes["split", d]["element_pass"]),
            var(f"factory, split, sums from +0.0, d = {d}", d,
                shapes["split +0.0", d]["element_pass"]),
            var(f"factory, split, loop over the bodies, d = {d}", d,
                shapes["split", d]["element_pass_loop"]),
            var(f"factory, split, rows inlined, d = {d}", d,
                shapes["split inlined", d]["element_pass"]),
            var(f"factory, split, rows inlined, loop over the bodies, d = {d}", d,
                shapes["split inlined", d]["element_pass_loop"]),
            var(f"literal d, split, d = {d}", d, lit_element_pass, (d,))]
    variants.append(var("written out, one element loop, d = 3", 3, unrolled3_pass))
    variants[-1]["twin"] = variants[0]["name"]       # today's is d = 2 written out

    errors = check(variants, 40)
    for name, e in errors.items():
        print(f"check {name:62s} max |Δf| / max |f| = {e:.1e}")
    for v in variants:
        if v["kind"] == "pass":
            v["run"] = make_timer(v["fn"], v["extra"][0] if v["extra"] else 0)
        else:
            v["run"] = time_element_forces

    # the vector loops the element-row kernels compile to (fresh copies, to read their code),
    # and what the compiler says of each loop (a second process, its remarks on stderr)
    loops = [(label, d, *inspect_row_kernel(fn, d, lit)) for label, d, fn, lit in row_kernels()]
    notes = compiler_remarks()
    for label, d, counts, overlap, distance in loops:
        print(f"{label}, d = {d}: vector code from {counts} elements, {overlap} overlap and "
              f"{distance} distance checks; {notes.get((label, d), '')}")
    compile_s = time.process_time() - cpu0
    print(f"compiled and checked in {compile_s:.1f} s CPU", flush=True)

    rng = np.random.default_rng(2024)
    arena = Arena(5)
    results = []
    for n in sizes:
        prm, nb, line = line_params(n)
        q2 = planar_state(prm, nb)
        q3 = to_3d(q2, 0.7)
        times = {v["name"]: [] for v in variants}
        for v in variants:                                    # warm (compile) outside
            v["run"](10, *timing_arrays(arena, [0] * 5, v, q2 if v["d"] == 2 else q3, n, prm,
                                        nb, line))
        for _ in range(repeats):
            offsets = [64 * int(o) for o in rng.integers(0, PAGE // 64, size=5)]
            for v in variants:                                # interleaved, one layout
                a = timing_arrays(arena, offsets, v, q2 if v["d"] == 2 else q3, n, prm, nb,
                                  line)
                c0 = time.process_time()
                v["run"](calls, *a)
                times[v["name"]].append(1e6 * (time.process_time() - c0) / calls)
        # ratios per repeat (the same layout, the same load), then their median
        today = np.array(times[variants[0]["name"]])
        for v in variants:
            t = np.array(times[v["name"]])
            rt = t / today
            twin = (v.get("twin") or v["name"].replace("d = 3", "d = 2")) if v["d"] == 3 else None
            r3 = t / np.array(times[twin]) if twin in times else None
            results.append((n, v["name"], np.median(t), t.min(), t.max(), rt, r3))
            print(f"N = {n:3d}  {v['name']:62s} {np.median(t):6.3f} us  "
                  f"x{np.median(rt):.3f} today" + (f"  d3/d2 x{np.median(r3):.3f}"
                                                     if r3 is not None else ""), flush=True)
    # the layout's effect alone: today's pass at N = 40, every array fixed but the tension
    # array, which steps through the offsets modulo 4 KiB
    prm, nb, line = line_params(40)
    q2 = planar_state(prm, nb)
    sweep = []
    for off in range(0, PAGE, 64):
        a = timing_arrays(arena, [0, 0, 2048, off, 0], variants[0], q2, 40, prm, nb, line)
        t = []
        for _ in range(3):
            c0 = time.process_time()
            variants[0]["run"](calls // 2, *a)
            t.append(1e6 * (time.process_time() - c0) / (calls // 2))
        sweep.append(float(np.median(t)))
    sweep = np.array(sweep)
    print(f"layout sweep (today, N = 40): {sweep.min():.3f}-{sweep.max():.3f} us, "
          f"median {np.median(sweep):.3f}")
    total_s = time.process_time() - cpu0

    lines = [
        "# The element pass for d in {2, 3}",
        "",
        f"`python bench/bench_dimension.py{' --quick' if args.quick else ''}`, "
        f"{time.strftime('%Y-%m-%d')}, on {platform.processor() or platform.machine()}, "
        f"Python {platform.python_version()}, numba {numba.__version__}, one core; "
        f"{total_s:.0f} s of CPU in all ({compile_s:.0f} s of it compiling and checking).",
        "",
        "What is timed: one call of the element pass of model I's line (L = 10 m, two bodies "
        "of N/2 elements, a line that goes slack, mean-length axial force, linear bending, "
        "gravity; no drag, payload or damping; the line bent and 3 % short of its rest "
        "length, so that some elements are taut and the rest slack): the state copied to the node arrays, the "
        "element rows of both bodies, the rows gathered into f.  µs of process CPU time per "
        f"call, {calls} calls inside one compiled loop per timing, the median of {repeats} "
        "repeats (spread: lowest–highest), the variants interleaved within a repeat, so a "
        "load on the machine weighs on all of them alike (it moves the µs, not the ratios).  "
        "Each repeat places the arrays (q, w, f, tension) at a new random layout modulo "
        "4 KiB, the same for every variant of the repeat: where the arrays lie moves a "
        "kernel's time (a store and a later load 4 KiB apart collide; the tension array's "
        "offset alone, every other array fixed, moves today's pass at N = 40 from "
        f"{sweep.min():.3f} to {sweep.max():.3f} µs over {sweep.size} offsets in steps of "
        "64 bytes), and no variant is to have a lucky layout of its own.",
        "",
        "Checked before the timing (the run stops if not): every d = 2 pass gives today's "
        "forces and tensions to round-off, and today's pass is _element_forces to the bit; "
        "every d = 3 pass gives, on the planar state (y = 0), the d = 2 forces in x, z and "
        "y forces of exactly zero, and on that state turned by 0.7 rad about the vertical the "
        "turned forces (largest error over the forces' largest, the mean length and the "
        "chord, a line that goes slack and the elastic beam: "
        f"{max(errors.values()):.0e}).",
        "",
        "The ratios are taken repeat by repeat (a variant against today's pass, a d = 3 "
        "pass against its d = 2 twin, in the same layout and under the same load) and given "
        "as their median (the middle half of them: 25th–75th percentile); the written-out "
        "d = 3 rows' twin is today's.",
        "",
        "| N | variant | µs per call (median) | spread | against today | d = 3 against d = 2 |",
        "|---|---|---|---|---|---|",
    ]

    def ratio(r):
        if r is None:
            return ""
        lo, hi = np.percentile(r, [25, 75])
        return f"{np.median(r):.3f} ({lo:.3f}–{hi:.3f})"

    for n, name, m, lo, hi, rt, r3 in results:
        lines.append(f"| {n} | {name} | {m:.3f} | {lo:.3f}–{hi:.3f} | {ratio(rt)} | "
                     f"{ratio(r3)} |")
    # what the table says, from its medians: the d = 2 passes within 5 % of today's at every
    # N, and the d = 3 passes within 1.6x of today's and of their d = 2 twin at every N
    held = [v["name"] for v in variants if v["d"] == 2 and v["kind"] == "pass"
            and v["name"] != variants[0]["name"]
            and all(np.median(rt) <= 1.05 for _, nm, _, _, _, rt, _ in results
                    if nm == v["name"])]
    within = [v["name"] for v in variants if v["d"] == 3
              and all(np.median(rt) <= 1.6 and np.median(r3) <= 1.6
                      for _, nm, _, _, _, rt, r3 in results if nm == v["name"])]
    lines += ["", f"Within 5 % of today's pass (d = 2, median ratio ≤ 1.05 at N = "
              f"{', '.join(str(n) for n in sizes)}): " + "; ".join(held) + ".", "",
              "d = 3 within 1.6x of today's d = 2 pass and of its own d = 2 twin (median "
              "ratios ≤ 1.6 at every N): "
              + "; ".join(within) + "."]
    lines += [
        "",
        "The vector loops of the element rows (each kernel compiled afresh and its code "
        "read): the body length in elements from which each loop over the elements runs its "
        "vector code (the minimum-iterations check; a shorter body runs the scalar loop), "
        "the runtime alias checks that guard the vector code (range-overlap checks, "
        "distance checks), and the loop vectoriser's remarks (a second process).  A loop "
        "that reads the node arrays again after its first stores (the one-loop generic "
        "shape, in its axis loop that forms the rows) is guarded by range-overlap checks, "
        "and those raise the trip count its vector code pays off from; with more axes the "
        "checks pass the vectoriser's limit and the loop stays scalar, written out or not.",
        "",
        "| element rows | d | vector code from (elements of a body) | runtime checks: "
        "overlap, distance | the compiler's remarks |",
        "|---|---|---|---|---|",
    ]
    for label, d, counts, overlap, distance in loops:
        lines.append(f"| {label} | {d} | "
                     + (", ".join(str(c) for c in counts) if counts else "no vector loop")
                     + f" | {overlap}, {distance} | {notes.get((label, d), '')} |")
    write_report(args.out, lines + [""])


if __name__ == "__main__":
    main()
