"""Static equilibrium: Newton on the static equations (gravity, axial, bending, payload)."""
import numpy as np

from . import _kernels as K


def _free_rows(tether):
    rows = np.ones(2 * tether.n_nodes, dtype=bool)
    rows[0] = False                                        # top position is prescribed
    if tether.params.bottom == "pinned":
        rows[2 * tether.n_elements] = False
    return rows


def static_residual(tether, q):
    """Generalised static force on every row of q (zero at equilibrium), α and velocities 0."""
    lens = np.zeros(K.NW)
    K._body_lengths(tether.t, tether.P, tether.I, tether.sch_t, tether.sch_la, tether.sch_alpha,
                    lens)
    lens[K.W_LDA] = lens[K.W_LDB] = lens[K.W_PAY] = lens[K.W_PAYA] = 0.0   # at rest
    f = np.zeros_like(q)
    K._element_forces(q, np.zeros_like(q), tether.P, tether.I, lens, f, tether.tension,
                      tether.work, False)
    return f


def _fluid_slots(P):
    """The slots of P that hold the fluids' velocities (the wind, the uniform current, the
    velocity columns of the current's depth table)."""
    idx = list(range(K.P_WIND, K.P_WIND + 3)) + list(range(K.P_CUR, K.P_CUR + 3))
    for row in range(int(P[K.P_CUR_N])):
        base = K.P_CUR_TAB + K.CUR_ROW * row
        idx += [base + 1, base + 2]
    return np.array(idx)


def solve_equilibrium(tether, tol=1e-11, max_iter=100):
    """Newton with backtracking on the residual, from the current shape, prescribed rows as they
    are, with a central-difference Jacobian.  Sets the tether to the equilibrium at rest and
    returns the number of iterations.  Stops when the residual is below tol × weight or a step
    moves no coordinate by more than 1e-13 L (the round-off floor of EA × strain).
    In a current or a wind that Newton cannot meet from the shape given (a line swept 30° by
    0.5 m/s of water, from hanging straight down), it goes there by continuation: the fluids'
    velocities × 1/8, 2/8, …, 1, each solve starting from the last.
    Raises RuntimeError if it does not converge."""
    try:
        return _newton(tether, tol, max_iter)
    except RuntimeError:
        slots = _fluid_slots(tether.P)
        full = tether.P[slots].copy()
        if not np.any(full):
            raise
    q0 = tether.q.copy()
    tether.set_shape(q0[0::2], q0[1::2])
    its = 0
    try:
        for k in range(1, 9):
            tether.P[slots] = full * (k / 8.0)
            its += _newton(tether, tol, max_iter)
    finally:
        tether.P[slots] = full
    return its


def _newton(tether, tol, max_iter):
    rows = _free_rows(tether)
    q = tether.q.copy()
    g = max(tether.params.gravity, 1.0)
    scale = (tether.params.mass_per_length * tether.params.length + tether.params.payload_mass) * g

    def resid(x):
        qq = q.copy()
        qq[rows] = x.reshape(-1, q.shape[1])
        return static_residual(tether, qq)[rows].ravel()

    x = q[rows].ravel()
    r = resid(x)
    norm = np.linalg.norm(r)
    n = x.size
    floor = 1e-13 * tether.params.length
    for it in range(max_iter):
        if norm < tol * scale:
            break
        jac = np.empty((n, n))
        for j in range(n):
            h = 1e-7 * max(1.0, abs(x[j]))
            xp = x.copy()
            xp[j] += h
            xm = x.copy()
            xm[j] -= h
            jac[:, j] = (resid(xp) - resid(xm)) / (2 * h)
        dx = np.linalg.solve(jac, -r)
        if np.max(np.abs(dx)) < floor:
            break                                          # a Newton step at round-off
        lam = 1.0
        while True:                                        # backtracking on |residual|
            rn = resid(x + lam * dx)
            nn = np.linalg.norm(rn)
            if nn < (1.0 - 1e-4 * lam) * norm or lam * np.max(np.abs(dx)) < floor:
                break
            lam *= 0.5
        x, r, norm = x + lam * dx, rn, nn
    else:
        raise RuntimeError(f"static equilibrium: no convergence, |residual| = {norm:.3e}"
                           f" after {max_iter} iterations")
    q[rows] = x.reshape(-1, q.shape[1])
    tether.set_shape(q[0::2], q[1::2])
    return it
