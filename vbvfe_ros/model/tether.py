"""The tether model: a VB-VFE-ANCF tether (bodies A and B) or a conventional ANCF tether.

Pure numerics: plain numbers and arrays in, arrays out.  The model has d = 2 directions (the
planar model in the x–z plane: columns (x, z)) or d = 3 (the spatial model: (x, y, z)), z up, the
vertical always the last column (TetherParams.dimension).  A state is (t, q, v) with q (n, d) rows
[r_0, r'_0, r_1, r'_1, …] from the top node to the bottom node (see ``_kernels``).
"""
import dataclasses
from dataclasses import dataclass
import math

import numpy as np
import scipy.linalg
import scipy.optimize
from scipy.interpolate import CubicSpline

from . import _kernels as K
from . import element

#: the model's dimensions: the planar model (x, z) and the spatial one (x, y, z)
DIMENSIONS = (2, 3)

AXIAL_FORMS = {"mean-length": K.AXIAL_MEAN_LENGTH, "paper": K.AXIAL_PAPER}
#: bending energy: ½ EI ∫ |r''|² dx (linear in the coordinates) or ½ EI ∫ κ² dx on the material
#: curvature κ = (r' × r'')/|r'|² (Exudyn's ObjectANCFCable2D), over the unstretched length
BENDING_FORMS = {"linear": K.BENDING_LINEAR, "curvature": K.BENDING_CURVATURE}
BOTTOMS = {"free": K.BOTTOM_FREE, "pinned": K.BOTTOM_PINNED, "payload": K.BOTTOM_PAYLOAD}
STEPS = {"fixed": K.STEP_FIXED, "reanchored": K.STEP_REANCHORED, "global": K.STEP_GLOBAL,
         "courant": K.STEP_COURANT}
INTEGRATORS = {"rk4": K.RK4, "verlet": K.VERLET, "generalized-alpha": K.GALPHA}
VFE_FORMS = {"paper": K.VFE_PAPER, "ale": K.VFE_ALE}
#: stability limit ω_max Δt of each explicit integrator (RK4: 2√2 on the imaginary axis;
#: Verlet: 2); generalized-α is unconditionally stable
STABILITY = {"rk4": 2.0 * math.sqrt(2.0), "verlet": 2.0}
STATUS = {K.STATUS_OK: "ok", K.STATUS_DIVERGED: "diverged",
          K.STATUS_BODY_VANISHED: "body vanished", K.STATUS_NEWTON: "newton failed"}
#: what the physics guard found (K._unphysical), as the status names it
GUARDS = {K.GUARD_FINITE: "a coordinate not finite or beyond 1e6 L",
          K.GUARD_STRAIN: "strain", K.GUARD_SPEED: "speed",
          K.GUARD_ENERGY: "energy gained without work at the top"}
#: the physics guard's defaults: the largest element strain (no tether material survives
#: 100 %; the paper's model 0 reaches 35 %) and the fastest node, as a multiple of the axial
#: wave speed √(E/ρ) (nothing on a line moves as fast as the wave that loads it)
MAX_STRAIN = 1.0
MAX_SPEED_WAVES = 1.0
#: an _advance call takes at most this many element steps (steps × elements) before it hands
#: control back (a signal is seen, a slow model still answers): 2e5 is about 10–30 ms at
#: N = 40 and a few ms of Python around the calls over a whole run
STEP_BUDGET = 200_000
#: an explicit integrator checks its step against the stability limit of the state it steps
#: (power iteration, about 60 right-hand sides) every this many simulated seconds
STEP_CHECK = 1.0
#: the automatic step after the line first goes slack, × the step before (Tether._slack_margin)
SNAP_MARGIN = 0.75


@dataclass(frozen=True)
class TetherParams:
    """Everything the model needs.  Lengths in m, time in s, SI throughout.

    elements: (N_A, N_B) for VB-VFE, (N,) for the conventional ANCF (one body, α = 0).
    alpha: dL_A/dt in m/s, a number or a table [[t, alpha], ...] (piecewise constant).
    dimension: 2 (the planar model, points (x, z)) or 3 (the spatial one, points (x, y, z)).
    top: a point of `dimension` coordinates, or a trajectory [[t, *point], ...] (clamped cubic
    spline, at rest at the ends, held after the last row).
    step: 'fixed' (Δt = dt), 'reanchored' (constant Δt* = dt / T_R(0), re-anchored every step,
    DESIGN §2.3), 'global' (the one time map t = T_R0 t*/(1 − α_s* t*) from t = 0) or
    'courant' (Δt = dt × the shortest element now / the shortest element at t = 0: a constant
    Courant number, what the air–water bodies use when elements move between them).
    water_level: z of the water surface, a number or a table [[t, z], ...] (piecewise linear,
    held beyond its ends); None: no water.
    current: the water's velocity (m/s), a vector of `dimension` entries, or a depth table
    [[z, u], ...] (d = 2) / [[z, u, v], ...] (d = 3) of the horizontal velocity, piecewise
    linear in z and held beyond its ends (at most 16 rows); None: still water.
    wind: the air's velocity (m/s), a vector of `dimension` entries; None: still air.  Both
    act through the drag of the line and the payload (on the velocity relative to the fluid).
    """
    length: float
    diameter: float
    density: float
    youngs_modulus: float
    elements: tuple
    dt: float
    gravity: float = 9.81
    length_a: float | None = None
    alpha: object = 0.0
    axial: str = "mean-length"
    bending: str = "linear"           # "curvature": on the material curvature (BENDING_FORMS)
    top: object = (0.0, 0.0)
    dimension: int = 2
    bottom: str = "free"
    bottom_point: tuple | None = None
    payload_mass: float = 0.0
    step: str = "fixed"
    integrator: str = "rk4"
    rho_inf: float = 0.8              # generalized-α: spectral radius at infinite frequency
    newton_tol: float = 1e-10         # generalized-α: last correction, × L on positions
    vfe: str = "ale"                  # "paper": Eq. (16) as printed, without the convective terms
    # media (DESIGN §2.6): with a water level, body B is in water and body A in air
    water_level: object = None
    water_density: float = 1025.0
    water_drag_normal: float = 1.2
    water_drag_tangential: float = 0.008
    added_mass: float = 1.0
    air_density: float = 0.0          # 0: no air drag
    air_drag_normal: float = 1.2
    air_drag_tangential: float = 0.0
    current: object = None
    wind: object = None
    payload_volume: float = 0.0
    payload_drag_area: float = 0.0
    payload_drag_coefficient: float = 1.0
    # False: a line, no axial force while an element is shorter than its rest length;
    # True: the paper's elastic beam (its models 0–II), which pushes when compressed
    compression: bool = False
    # axial damping c (N s) on the mean strain rate of the line: N_v = c ε̄̇ (see
    # axial_damping for c from a damping ratio)
    damping: float = 0.0
    max_strain: float = MAX_STRAIN    # the physics guard (Tether.failure)
    max_speed: float | None = None    # m/s; None: the axial wave speed
    # explicit integrators: dt is `auto_step` × the stability limit (method.dt: auto) and
    # follows the state (a step the limit falls below shrinks); None: dt as given, and a run
    # whose state's limit falls below it stops
    auto_step: float | None = None
    # generalized-α: the local position error a step may leave, × the shortest element
    # (_ga_step); 0: no error control (only Newton's convergence)
    ga_error: float = 1e-3
    # the winch at the top: None (the drum locked: the length out is `length`) or the drum's
    # profile, rows [t, v, L] (model.winch.WinchDrive.plan): the payout speed v (m/s, > 0 pays
    # out) linear in t between rows, L the length out at each row's t, the last speed held
    # after the last row.  The top's material point moves at −v along the line (ALE form
    # only: the paper's VFE form has no material velocity to carry the line that enters)
    winch: object = None

    @property
    def area(self):
        return math.pi * self.diameter ** 2 / 4.0

    @property
    def mass_per_length(self):
        return self.density * self.area

    @property
    def axial_stiffness(self):
        return self.youngs_modulus * self.area

    @property
    def bending_stiffness(self):
        return self.youngs_modulus * math.pi * self.diameter ** 4 / 64.0

    @property
    def wave_speed(self):
        return math.sqrt(self.youngs_modulus / self.density)


def first_axial_frequency(axial_stiffness, length, mass_per_length, payload_mass=0.0,
                          bottom="payload"):
    """ω₁ (rad/s) of the first axial mode of a line held at the top: with a payload
    β tan β = ρAL/m (a rod with a tip mass), free β = π/2, pinned β = π; ω₁ = β c/L."""
    c = math.sqrt(axial_stiffness / mass_per_length)
    if bottom == "pinned":
        beta = math.pi
    elif bottom == "payload" and payload_mass > 0.0:
        ratio = mass_per_length * length / payload_mass
        beta = scipy.optimize.brentq(lambda b: b * math.tan(b) - ratio, 1e-12, math.pi / 2 - 1e-12)
    else:
        beta = math.pi / 2
    return beta * c / length


def axial_damping(ratio, axial_stiffness, length, mass_per_length, payload_mass=0.0,
                  bottom="payload"):
    """The damping coefficient c (N s) of TetherParams.damping that gives the line's first
    axial mode the damping ratio `ratio`: Kelvin–Voigt N = EA ε + c ε̇ on a uniform strain
    gives ζ = c ω₁ / (2 EA)."""
    if ratio == 0.0:
        return 0.0
    omega = first_axial_frequency(axial_stiffness, length, mass_per_length, payload_mass, bottom)
    return 2.0 * ratio * axial_stiffness / omega


def _alpha_schedule(p, la0):
    if np.ndim(p.alpha) == 0:
        tab = np.array([[0.0, float(p.alpha)]])
    else:
        tab = np.asarray(p.alpha, dtype=float).reshape(-1, 2)
    t, a = tab[:, 0].copy(), tab[:, 1].copy()
    la = np.empty_like(t)
    la[0] = la0
    for i in range(1, len(t)):
        la[i] = la[i - 1] + a[i - 1] * (t[i] - t[i - 1])
    return t, la, a


def trajectory_pieces(top, dimension=2):
    """(breaks, coefficients (m-1, 4, dimension)) of the top motion, ascending powers of
    τ = t - t_j: a point of `dimension` coordinates, or rows [t, *point]."""
    top = np.asarray(top, dtype=float)
    nd = int(dimension)
    if top.ndim == 1:
        if top.shape != (nd,):
            raise ValueError(f"top: a point of {nd} coordinates, got {top.tolist()}")
        c = np.zeros((1, 4, nd))
        c[0, 0, :] = top
        return np.array([0.0, 1.0]), c
    if top.ndim != 2 or top.shape[1] != 1 + nd:
        names = "x, z" if nd == 2 else "x, y, z"
        raise ValueError(f"top: rows [t, {names}] ({1 + nd} entries), got shape {top.shape}")
    spline = CubicSpline(top[:, 0], top[:, 1:1 + nd], bc_type="clamped", axis=0)
    c = np.ascontiguousarray(np.transpose(spline.c[::-1], (1, 0, 2)))
    return top[:, 0].copy(), c


class Tether:
    """One tether: parameters, state, preallocated work arrays and the stepping kernels."""

    def __init__(self, params: TetherParams):
        p = self.params = params
        els = tuple(int(n) for n in p.elements)
        if len(els) == 1:
            na, nb, la0 = els[0], 0, p.length
            if np.ndim(p.alpha) != 0 or float(p.alpha) != 0.0:
                raise ValueError("a single-body (ANCF) tether has no moving boundary: alpha must be 0")
        elif len(els) == 2:
            na, nb = els
            la0 = p.length / 2 if p.length_a is None else float(p.length_a)
            if not 0.0 < la0 < p.length:
                raise ValueError(f"length_a must lie in (0, length), got {la0}")
        else:
            raise ValueError(f"elements must be (N,) or (N_A, N_B), got {p.elements}")
        if min(els) < 1:
            raise ValueError(f"every body needs at least one element, got {p.elements}")
        if p.dimension not in DIMENSIONS:
            raise ValueError(f"dimension must be 2 or 3, got {p.dimension!r}")
        nd = self.dimension = int(p.dimension)
        if nd == 3 and p.bending == "curvature":
            raise ValueError("bending: curvature is planar (dimension 2) only; the spatial "
                             "model bends linearly")
        self.n_a, self.n_b = na, nb
        self.n_elements = na + nb
        self.n_nodes = na + nb + 1
        n = 2 * self.n_nodes

        self.P = np.zeros(K.NP_FLOAT)
        self.I = np.zeros(K.NP_INT, dtype=np.int64)
        P, I = self.P, self.I
        P[K.P_EA] = p.axial_stiffness
        P[K.P_EI] = p.bending_stiffness
        P[K.P_RHOA] = p.mass_per_length
        P[K.P_G] = p.gravity
        P[K.P_L] = p.length
        P[K.P_MP] = p.payload_mass if p.bottom == "payload" else 0.0
        if p.bottom == "pinned":
            point = np.asarray(p.bottom_point, dtype=float)
            if point.shape != (nd,):
                raise ValueError(f"bottom_point: {nd} coordinates, got {point.tolist()}")
            P[K.P_BX], P[K.P_BZ] = point[0], point[-1]
            P[K.P_BY] = point[1] if nd == 3 else 0.0
        P[K.P_TRF] = math.sqrt(p.density / p.youngs_modulus)
        P[K.P_DT0] = p.dt
        P[K.P_LA0] = la0
        P[K.P_DIAM] = p.diameter
        I[K.I_SLACK] = 0 if p.compression else 1
        if not p.damping >= 0.0:
            raise ValueError(f"damping must be >= 0, got {p.damping}")
        P[K.P_DAMP] = p.damping
        P[K.P_STRAIN_MAX] = p.max_strain
        P[K.P_SPEED_MAX] = MAX_SPEED_WAVES * p.wave_speed if p.max_speed is None else p.max_speed
        I[K.I_MAX_STEPS] = max(64, STEP_BUDGET // (na + nb))
        water = p.water_level is not None
        I[K.I_WATER] = (K.WATER_SPLIT if nb == 0 else K.WATER_BODY_B) if water else K.WATER_NONE
        P[K.P_RHOA_B] = p.mass_per_length + (p.added_mass * p.water_density * p.area if water else 0.0)
        P[K.P_RHOW] = p.water_density if water else 0.0
        self.set_water_level(p.water_level if water else 0.0)
        P[K.P_WCDN], P[K.P_WCDT] = p.water_drag_normal, p.water_drag_tangential
        P[K.P_AIR_RHO] = p.air_density
        P[K.P_ACDN], P[K.P_ACDT] = p.air_drag_normal, p.air_drag_tangential
        self.set_wind(p.wind)
        self.set_current(p.current)
        P[K.P_PVOL] = p.payload_volume if p.bottom == "payload" else 0.0
        P[K.P_PAREA] = p.payload_drag_area if p.bottom == "payload" else 0.0
        P[K.P_PCD] = p.payload_drag_coefficient
        I[K.I_NA], I[K.I_NB] = na, nb
        I[K.I_AXIAL] = AXIAL_FORMS[p.axial]
        if p.bending not in BENDING_FORMS:
            raise ValueError(f"bending must be one of {sorted(BENDING_FORMS)}, got {p.bending!r}")
        I[K.I_BENDING] = BENDING_FORMS[p.bending]
        I[K.I_BOTTOM] = BOTTOMS[p.bottom]
        I[K.I_STEP] = STEPS[p.step]
        I[K.I_INTEGRATOR] = INTEGRATORS[p.integrator]
        if not 0.0 <= p.rho_inf <= 1.0:
            raise ValueError(f"rho_inf must lie in [0, 1], got {p.rho_inf}")
        if not p.newton_tol > 0.0:
            raise ValueError(f"newton_tol must be > 0, got {p.newton_tol}")
        P[K.P_RHOINF] = p.rho_inf
        P[K.P_GA_TOL] = p.newton_tol
        if not p.ga_error >= 0.0:
            raise ValueError(f"ga_error must be >= 0, got {p.ga_error}")
        I[K.I_VFE] = VFE_FORMS[p.vfe]
        self.sch_t, self.sch_la, self.sch_alpha = _alpha_schedule(p, la0)
        if nb > 0:
            lb0 = p.length - la0
            alpha0 = self.sch_alpha[0]
            ls0, als0 = (la0, alpha0) if (la0 < lb0 or (la0 == lb0 and alpha0 < 0)) else (lb0, -alpha0)
            P[K.P_TR0] = ls0 * P[K.P_TRF]
            P[K.P_ALS0] = als0 * P[K.P_TRF]
            P[K.P_DTSTAR] = p.dt / P[K.P_TR0]   # Δt* from the initial dimensional step
        P[K.P_LC] = min(la0 / na, (p.length - la0) / nb) if nb else p.length / na
        P[K.P_GA_ERR] = p.ga_error * P[K.P_LC]
        self.set_top(p.top)
        self._winch_rows = None
        self._winch_until = math.inf      # the loaded window of the winch's rows ends here
        if p.winch is not None:
            self.t = 0.0
            self.set_winch(p.winch)

        self.t = 0.0
        self.q = np.zeros((n, nd))
        self.v = np.zeros((n, nd))
        self.W = np.zeros(K.NW)
        self.work = np.zeros((K.NW_ROWS, n))   # scratch of the force kernel
        self.mass = _mass_structures(self)
        self.tension = np.zeros(self.n_elements)
        self.react = np.zeros(nd)
        self._scratch = [np.zeros((n, nd)) for _ in range(5)]
        # generalized-α: (q̈_n, a_n, …) and Newton's band and factors; they belong to the
        # state (_ga_t, _ga_q, _ga_v) the kernel left (any other change of t, q or v starts
        # them afresh, and the energy guard's count too)
        # (the band's half-bandwidth 4d − 1: an element couples the 4d unknowns of its nodes)
        bw = 4 * nd - 1
        self._ga = np.zeros((9, n, nd))
        self._band = np.zeros((nd * n, bw + 1))
        self._fac = np.zeros((nd * n + 2 * bw, bw + 1))
        self._ga_t = None
        self._scratch_sample = Samples.empty(1, self.n_nodes, self.n_elements, nd)   # step_to's
        self._scratch_t = np.zeros(1)
        self._ga_q = np.zeros_like(self.q)
        self._ga_v = np.zeros_like(self.v)
        self._node_index = np.arange(max(na, nb) + 1, dtype=float)
        self.status = "ok"
        self.failure = ""                 # what went wrong, where and when (_failure)
        self.steps_taken = 0
        # the first step and shortest element: remesh.remeshed keeps their ratio
        self.courant_dt = p.dt
        self.courant_length = P[K.P_LC]
        self._next_check = 0.0            # when the explicit step is next checked (_check_step)
        if p.winch is not None:
            self._follow_elements()

    # --- inputs -------------------------------------------------------------------------
    def set_top(self, top):
        """A fixed point ((x, z), or (x, y, z) in 3D) or a trajectory [[t, *point], ...]."""
        self.tr_t, self.tr_c = trajectory_pieces(top, self.params.dimension)
        if hasattr(self, "W"):
            self.W[K.W_E_SET] = 0.0       # the energy guard counts afresh from the next step

    def set_water_level(self, level):
        """The water level from now on: a number, or a table [[t, z], ...] (piecewise linear in
        t, held beyond its ends).  Only a tether built with a water level has water."""
        if np.ndim(level) == 0:
            self.lv_t, self.lv_z = np.zeros(1), np.array([float(level)])
        else:
            tab = np.asarray(level, dtype=float).reshape(-1, 2)
            self.lv_t, self.lv_z = tab[:, 0].copy(), tab[:, 1].copy()
        h = self.water_level_at(getattr(self, "t", 0.0))
        if hasattr(self, "W"):             # the energy guard counts the move as the water's work
            K._set_level(self.q, self.P, self.I, self.W, h)
        else:
            self.P[K.P_HW] = h

    def set_wind(self, wind):
        """The air's velocity from now on (a vector of `dimension` entries; None: still)."""
        nd = self.params.dimension
        u = np.zeros(nd) if wind is None else np.asarray(wind, dtype=float)
        if u.shape != (nd,) or not np.all(np.isfinite(u)):
            raise ValueError(f"wind: {nd} finite entries (m/s), got {np.asarray(wind).tolist()}")
        self.P[K.P_WIND:K.P_WIND + 3] = 0.0
        self.P[K.P_WIND:K.P_WIND + nd] = u

    def set_current(self, current):
        """The water's velocity from now on: a vector of `dimension` entries, a depth table
        [[z, horizontal velocity (d − 1 entries)], ...] with z increasing, or None (still)."""
        nd = self.params.dimension
        P = self.P
        P[K.P_CUR:K.P_CUR + 3] = 0.0
        P[K.P_CUR_N] = 0.0
        if current is None:
            return
        c = np.asarray(current, dtype=float)
        if not np.all(np.isfinite(c)):
            raise ValueError(f"current: finite entries, got {c.tolist()}")
        if c.ndim == 1:
            if c.shape != (nd,):
                raise ValueError(f"current: {nd} entries (m/s), got {c.tolist()}")
            P[K.P_CUR:K.P_CUR + nd] = c
            return
        if (c.ndim != 2 or c.shape[1] != nd or not 1 <= len(c) <= K.CUR_ROWS_MAX
                or np.any(np.diff(c[:, 0]) <= 0.0)):
            raise ValueError(f"current: a depth table of 1 to {K.CUR_ROWS_MAX} rows [z, "
                             f"{'u' if nd == 2 else 'u, v'}] with z increasing, got "
                             f"{c.tolist()}")
        tab = np.zeros((len(c), K.CUR_ROW))
        tab[:, :nd] = c
        P[K.P_CUR_TAB:K.P_CUR_TAB + tab.size] = tab.ravel()
        P[K.P_CUR_N] = len(c)

    def set_winch(self, rows):
        """The drum's profile from now on: rows [t, v, L] (TetherParams.winch), or None (the
        drum locked at the length out now).  Rows before now are dropped, except the one the
        profile is in now.  More rows than the kernel holds (K.WINCH_ROWS_MAX) are loaded a
        window at a time (_load_winch)."""
        p = self.params
        if p.vfe != "ale":
            raise ValueError("winch: needs vfe 'ale' (the paper's VFE form has no material "
                             "velocity to carry the line that enters at the drum)")
        if p.bottom == "pinned":
            raise ValueError("winch: a line pinned at the bottom cannot be paid out")
        if rows is None:
            length, _ = self.length_out()
            self._winch_rows = np.array([[self.t, 0.0, length]])
        else:
            tab = np.asarray(rows, dtype=float)
            if tab.ndim != 2 or tab.shape[1] != 3 or len(tab) < 1 or not np.all(np.isfinite(tab)):
                raise ValueError(f"winch: rows [t, v, L], got shape {np.shape(tab)}")
            if np.any(np.diff(tab[:, 0]) <= 0.0):
                raise ValueError("winch: the rows' times must increase")
            if np.any(tab[:, 2] <= 0.0):
                raise ValueError("winch: the length out must stay > 0")
            self._winch_rows = tab.copy()
        self._load_winch()
        if hasattr(self, "W"):
            self.W[K.W_E_SET] = 0.0
            self._follow_elements()

    def _follow_elements(self):
        """A winch changes the element lengths: the step follows the shortest element from
        now on (step 'courant', at the step and shortest element of now), whatever the rule."""
        if self.I[K.I_STEP] == K.STEP_COURANT:
            return
        h = self.nominal_step()
        la, lb, _ = self.body_lengths()
        shortest = la / self.n_a if self.n_b == 0 else min(la / self.n_a, lb / self.n_b)
        self.P[K.P_DT0] = h
        self.P[K.P_LC] = shortest
        self.I[K.I_STEP] = K.STEP_COURANT
        self.courant_dt, self.courant_length = h, shortest

    def _load_winch(self):
        """The window of the winch's rows that starts at the row the profile is in now into
        P; the run must reload at _winch_until (the window's last row, while rows follow)."""
        rows = self._winch_rows
        if rows is None:
            return
        i0 = max(int(np.searchsorted(rows[:, 0], self.t, side="right")) - 1, 0)
        win = rows[i0:i0 + K.WINCH_ROWS_MAX]
        self.P[K.P_WINCH_TAB:K.P_WINCH_TAB + win.size] = win.ravel()
        self.P[K.P_WINCH_N] = len(win)
        self._winch_until = win[-1, 0] if i0 + len(win) < len(rows) else math.inf

    @property
    def has_winch(self):
        """Whether the drum has a profile (it may run); no copy of the rows."""
        return self._winch_rows is not None

    @property
    def winch_rows(self):
        """The drum's profile rows [t, v, L] (None: the drum locked since the start)."""
        return None if self._winch_rows is None else self._winch_rows.copy()

    def length_out(self, t=None):
        """(L, L̇): the length out (m) and the payout speed (m/s) at t (default now)."""
        length, pay, _ = K._winch_at(self.t if t is None else t, self.P)
        return float(length), float(pay)

    def water_level_at(self, t):
        return float(np.interp(t, self.lv_t, self.lv_z))

    def water_level_rate(self, t):
        """dh/dt of the water-level table at t (the slope of the piece that starts at or
        before t; 0 outside the table)."""
        if len(self.lv_t) < 2 or t < self.lv_t[0] or t >= self.lv_t[-1]:
            return 0.0
        j = int(np.searchsorted(self.lv_t, t, side="right")) - 1
        return float((self.lv_z[j + 1] - self.lv_z[j]) / (self.lv_t[j + 1] - self.lv_t[j]))

    def set_material_rest(self):
        """Node velocities of a material at rest: with α ≠ 0 the VFE nodes slide along the
        material, node k of a body at l̇ j_k along r' (j_k counted from the body's fixed end).
        The gradient rows are left at rest (exact for a straight line)."""
        if self.n_b == 0 and self.length_out()[1] == 0.0:
            return
        j = self._node_speeds(self.body_lengths()[2])
        self.v[0::2] = self.gradients * j[:, None]
        self.v[1::2] = 0.0

    def set_alpha(self, alpha, length_a=None, keep_material=True):
        """Boundary speed α from now on (the α schedule is re-anchored at the current time,
        at L_A = length_a if given, else at the current L_A).

        keep_material: the material keeps its velocity (DESIGN §2.2, ALE convention): node k
        slides along the material at ṡ_k = (l̇ j)_k, so when α changes by Δα its velocity
        changes by Δṡ_k r'_k and its gradient's rate by Δṡ_k r''_k (r'' the mean of the two
        elements' at the node).  Holding the node velocities instead would kick the material
        by −Δṡ r' at every change of α (a tracker changes α every control step)."""
        if self.n_b == 0:
            raise ValueError("a single-body tether has no moving boundary")
        la_now, lb_now, alpha_now = self.body_lengths()
        la = la_now if length_a is None else float(length_a)
        self.sch_t = np.array([self.t])
        self.sch_la = np.array([la])
        self.sch_alpha = np.array([float(alpha)])
        if keep_material and length_a is None and float(alpha) != alpha_now:
            current = self._ga_current()
            # node k slides by Δṡ_k: the same material velocities (K._slide)
            K._slide(self.q, self.v, self.I, la_now, lb_now, float(alpha) - alpha_now)
            if current:                  # the same material state: generalized-α goes on
                # (its accelerations belong to the old node velocities: under 0.5 m waves
                # that rings the hover pull by 0.84 %; a fresh start at every change gives
                # 0.44 % there but 2.5e-4 on a still hover, against 1e-4 going on)
                self._mark_ga_state()

    def _node_speeds(self, alpha):
        """ṡ of every node for the boundary speed α and the winch's payout speed now (−L̇ at
        the top, 0 at the bottom)."""
        rates = self.mesh_rates()
        if self.n_b == 0:
            return rates[2] + np.arange(self.n_a + 1) * rates[0]
        pay = self.length_out()[1]
        return np.r_[-pay + np.arange(self.n_a + 1) * (alpha / self.n_a),
                     (np.arange(1, self.n_b + 1) - self.n_b) * ((pay - alpha) / self.n_b)]

    def mesh_rates(self, t=None):
        """(l̇_A, l̇_B, ṡ_0): the bodies' element length rates and the top's material speed
        (−L̇, the winch) at t (default now); node j of A moves along the material at
        ṡ_0 + l̇_A j, node j of B (counted from the bottom, negative) at l̇_B j."""
        w = np.zeros(K.NW)
        K._body_lengths(self.t if t is None else t, self.P, self.I, self.sch_t, self.sch_la,
                        self.sch_alpha, w)
        return float(w[K.W_LDA]), float(w[K.W_LDB]), -float(w[K.W_PAY])

    def top_motion(self, t):
        out = np.zeros(12)
        nd = self.dimension
        K._top_motion(t, self.tr_t, self.tr_c, out, 0)
        return (out[0:nd].copy(), out[K.TOP_V:K.TOP_V + nd].copy(),
                out[K.TOP_A:K.TOP_A + nd].copy())

    def lifted(self):
        """This planar tether as a spatial one (dimension 3) in the same state: every model
        array gets a y column of zeros (between x and z), the top motion, the bottom point,
        the wind and the current likewise; everything that evolves (time, step rules, the
        guards, generalized-α's state, the energy count) carries over, so the run goes on
        without a jump in shape, velocity or force (the spatial model on a planar state is
        the planar model's sums: test_3d)."""
        if self.dimension == 3:
            return self
        p = self.params

        def up(a):
            a = np.asarray(a, dtype=float)
            return np.insert(a, a.shape[-1] - 1, 0.0, axis=-1)

        top = np.asarray(p.top, dtype=float)
        top = up(top) if top.ndim == 1 else np.insert(top, 2, 0.0, axis=1)
        current = p.current
        if current is not None:
            c = np.asarray(current, dtype=float)
            current = up(c) if c.ndim == 1 else np.column_stack((c, np.zeros(len(c))))
        new = Tether(dataclasses.replace(
            p, dimension=3, top=top, current=current,
            wind=None if p.wind is None else up(p.wind),
            bottom_point=None if p.bottom_point is None else up(p.bottom_point)))
        for name in ("P", "I", "W", "mass"):
            np.copyto(getattr(new, name), getattr(self, name))
        new.P[K.P_BY] = 0.0
        # the fluids' uniform velocities are model vectors: (u, w) -> (u, 0, w); a depth
        # table's rows (z, u) already read as (z, u, v = 0)
        for slot in (K.P_WIND, K.P_CUR):
            new.P[slot:slot + 3] = up(self.P[slot:slot + 2])
        new.W[K.W_GA_BP] = 0.0            # Newton's matrix anew (the band is d n wide now)
        for name in ("sch_t", "sch_la", "sch_alpha", "lv_t", "lv_z", "tr_t"):
            setattr(new, name, getattr(self, name).copy())
        new.tr_c = np.ascontiguousarray(up(self.tr_c))
        for name in ("q", "v", "react", "_ga_q", "_ga_v", "_ga"):
            np.copyto(getattr(new, name), up(getattr(self, name)))
        np.copyto(new.tension, self.tension)
        new._winch_rows = None if self._winch_rows is None else self._winch_rows.copy()
        new._winch_until = self._winch_until
        for name in ("t", "_ga_t", "status", "failure", "steps_taken", "courant_dt",
                     "courant_length", "_next_check"):
            setattr(new, name, getattr(self, name))
        return new

    # --- geometry -----------------------------------------------------------------------
    def body_lengths(self, t=None):
        """(L_A, L_B, alpha) at t (default: now)."""
        w = np.zeros(K.NW)
        K._body_lengths(self.t if t is None else t, self.P, self.I, self.sch_t, self.sch_la,
                        self.sch_alpha, w)
        return w[K.W_LEN_A], w[K.W_LEN_B], w[K.W_ALPHA]

    def node_arclength(self, t=None):
        """Unstretched arc length of every node from the top (material coordinate now)."""
        la, lb, _ = self.body_lengths(t)
        na, nb = self.n_a, self.n_b
        s = np.empty(self.n_nodes)
        s[:na + 1] = self._node_index[:na + 1] * (la / na)
        s[na] = la
        if nb:
            s[na + 1:] = la + self._node_index[1:nb + 1] * (lb / nb)
            s[-1] = la + lb
        return s

    @property
    def positions(self):
        return self.q[0::2]

    @property
    def gradients(self):
        return self.q[1::2]

    def set_shape(self, r, dr, v=None):
        """Set node positions r (n_nodes, d), gradients dr = ∂r/∂x and velocities (optional)."""
        self.q[0::2] = r
        self.q[1::2] = dr
        self.v[:] = 0.0 if v is None else v

    # --- stepping -----------------------------------------------------------------------
    def accel(self):
        """q̈ of the current state (also refreshes tension and the top reaction)."""
        a = np.zeros_like(self.q)
        K._accel(self.t, self.q, self.v, a, self.P, self.I, self.sch_t, self.sch_la,
                 self.sch_alpha, self.tr_t, self.tr_c, self.W, self.mass, self.work,
                 self.tension, self.react)
        return a

    def advance(self, sample_times):
        """Step through the given times (> now, increasing); return the samples as arrays.
        On divergence or a vanished body, stops and returns the samples reached so far."""
        ts = np.ascontiguousarray(sample_times, dtype=float)
        out = Samples.empty(len(ts), self.n_nodes, self.n_elements, self.dimension)
        done = self._step(ts, out)
        out.t = ts
        out.bodies[:] = (self.n_a, self.n_b)
        return out.head(done)

    def step_to(self, t_end):
        """Step to t_end without keeping a sample (a control point between samples); True
        while the status is ok."""
        self._scratch_t[0] = t_end
        self._step(self._scratch_t, self._scratch_sample)
        return self.status == "ok"

    def empty_samples(self):
        """No sample, in this tether's shape."""
        return Samples.empty(0, self.n_nodes, self.n_elements, self.dimension)

    @property
    def implicit(self):
        """True for generalized-α (no stability limit; Newton statistics)."""
        return self.I[K.I_INTEGRATOR] == K.GALPHA

    def _step(self, ts, out):
        """K._advance through ts into out's arrays; returns the samples written.  A winch
        profile longer than the kernel's window is stepped a window at a time."""
        done = 0
        while True:
            if self.status != "ok":
                return done               # a run that went wrong stays stopped where it was
            self._load_winch()
            until = self._winch_until
            stop = len(ts) if ts[-1] <= until else int(np.searchsorted(ts, until, side="right"))
            if stop == done:              # no sample before the window ends: step to it
                self._step_part(np.array([until]), self._scratch_sample, 0, 1)
                continue
            done = self._step_part(ts, out, done, stop)
            if done == len(ts) or self.status != "ok":
                return done

    def _step_part(self, ts, out, done, stop):
        """K._advance through ts[done:stop] into out's rows from done; returns the index
        after the last sample written."""
        if self.status != "ok":
            return done
        implicit = self.implicit
        if not self._ga_current():
            self.I[K.I_GA_VALID] = 0
            self.W[K.W_E_SET] = 0.0       # changed from outside: the energy guard afresh
        if not implicit and self.t >= self._next_check and not self._check_step():
            return done
        status = K.STATUS_YIELD
        while status == K.STATUS_YIELD:     # the kernel hands control back every so often
            status, t, k, nsteps = K._advance(
                self.t, self.q, self.v, self.P, self.I, self.sch_t, self.sch_la,
                self.sch_alpha, self.tr_t, self.tr_c, self.W, self.mass, self.work,
                self.tension, self.react, *self._scratch, ts[done:stop],
                out.positions[done:stop], out.gradients[done:stop], out.tension[done:stop],
                out.top_force[done:stop], out.boundary[done:stop], self.lv_t, self.lv_z,
                self._ga, self._band, self._fac)
            self.t = t
            done += k
            self.steps_taken += nsteps
            if self.P[K.P_SLACK_SEEN] == 1.0:
                self._slack_margin()
        self._mark_ga_state()
        self.status = STATUS[status]
        self.failure = self._failure(status)
        return done

    def _check_step(self):
        """The explicit step against the stability limit of the state now: with auto_step a
        step above auto_step × the limit shrinks to it (it never grows back: a slack line's
        limit is its bending one, and the next snap brings the axial waves back); a given
        step above the limit itself stops the run.  False when the run stops."""
        self._next_check = self.t + STEP_CHECK
        step = self.nominal_step()
        la, lb, _ = self.body_lengths()
        if not step > 0.0 or la <= 0.0 or (self.n_b and lb <= 0.0):
            return True                   # a vanished body: the kernel reports it
        omega = self.highest_frequency()
        if not omega > 0.0:
            return True                   # nothing to check against (the guard watches)
        limit = STABILITY[self.params.integrator] / omega
        if not self.P[K.P_HSTAB] > 0.0:
            self.P[K.P_HSTAB] = limit     # the damping's limit is taken at it (_damping_limit)
        safety = self.params.auto_step
        if safety is None:
            if step <= limit:
                return True
            self.status = "diverged"
            self.failure = (f"the step {step:.4g} s is above the stability limit {limit:.4g} s"
                            f" of the state at t = {self.t:.6g} s (method.dt)")
            return False
        if step > safety * limit:
            self.scale_step(safety * limit / step)
        return True

    def _slack_margin(self):
        """The line has gone slack (the kernel found an element without tension): a snap is
        to come, and its highest frequency is above the taut line's that the automatic step
        was set against.  As the line snaps taut its elements are curved, and a curved
        element's mean-length stiffness is up to λ_max(K̄)/2 = 1.21 × a straight one's;
        measured on the slack-then-snap flight (power iteration on the state), ω_max is
        1.23 × the hanging line's at the snap's onset, which put RK4 at 0.99 of its limit
        and Verlet beyond it.  An automatic step shrinks by SNAP_MARGIN from here on (once;
        it carries over every change of topology); a given step is the user's."""
        self.P[K.P_SLACK_SEEN] = 2.0
        if self.params.auto_step is not None and not self.implicit:
            self.scale_step(SNAP_MARGIN)

    def scale_step(self, factor):
        """Every step rule's step (fixed, dimensionless, Courant) times factor from now on."""
        self.P[K.P_DT0] *= factor
        self.P[K.P_DTSTAR] *= factor
        self.courant_dt *= factor

    def _failure(self, status):
        """What went wrong, where and when, for a status other than ok ('' for ok)."""
        if status == K.STATUS_OK:
            return ""
        where = f"at t = {self.t:.6g} s"
        if status == K.STATUS_DIVERGED:
            kind = int(self.W[K.W_GUARD])
            at, value = int(self.W[K.W_GUARD + 1]), self.W[K.W_GUARD + 2]
            if kind == K.GUARD_STRAIN:
                return (f"strain {value:.3g} in element {at} (limit {self.P[K.P_STRAIN_MAX]:.3g},"
                        f" tension {value * self.P[K.P_EA]:.4g} N) {where}")
            if kind == K.GUARD_SPEED:
                return (f"node {at} moves at {value:.4g} m/s (limit "
                        f"{self.P[K.P_SPEED_MAX]:.4g} m/s) {where}")
            if kind == K.GUARD_ENERGY:
                return (f"{GUARDS[kind]}: {value:.4g} J gained since "
                        f"t = {self.W[K.W_GUARD + 1]:.6g} s {where}")
            return f"{GUARDS[kind]} {where}"
        if status == K.STATUS_BODY_VANISHED:
            la, lb, alpha = self.body_lengths()
            return f"a body vanished (L_A = {la:.6g} m, L_B = {lb:.6g} m) {where}"
        return f"{STATUS[status]} {where}"

    def _ga_current(self):
        """Whether the generalized-α state belongs to the state now (nothing outside the
        stepper changed t, q or v since the last advance)."""
        return (self._ga_t == self.t and K.same_state(self._ga_q, self.q)
                and K.same_state(self._ga_v, self.v))

    def newton_stats(self):
        """Generalized-α since this tether was built: steps, Newton iterations a step and
        Newton matrices factored a step (zeros for an explicit integrator)."""
        steps = float(self.W[K.W_GA_STEPS])
        per = 1.0 / steps if steps else 0.0
        return {"steps": int(steps), "iterations_per_step": self.W[K.W_GA_ITERS] * per,
                "factored_per_step": self.W[K.W_GA_FACTORED] * per}

    def _mark_ga_state(self):
        """The state the kernel left (the generalized-α state and the energy guard's count
        belong to it) is the state now."""
        np.copyto(self._ga_q, self.q)
        np.copyto(self._ga_v, self.v)
        self._ga_t = self.t

    def run(self, duration, rate):
        """Samples at 0, 1/rate, …, duration (the first at the current time)."""
        n = int(round(duration * rate))
        first = self.sample_now()
        rest = self.advance(self.t + np.arange(1, n + 1) / rate)
        return Samples.concat([first, rest])

    def sample_now(self):
        """One sample of the current state without stepping."""
        return self.advance(np.array([self.t]))

    def nominal_step(self):
        """The step (s) the integrator takes from now (before it is fitted to the samples)."""
        w = np.zeros(K.NW)
        K._body_lengths(self.t, self.P, self.I, self.sch_t, self.sch_la, self.sch_alpha, w)
        return float(K._nominal_dt(self.t, self.P, self.I, w))

    def highest_frequency(self, iterations=60):
        """ω_max (rad/s) of the current state: power iteration on −∂q̈/∂q, by differences of
        the right-hand side (the prescribed rows drop out: the kernel resets them).  A slack
        line is taken taut: an element at or below its rest length has no axial stiffness
        now, and will have it again the moment it is pulled (an unstretched straight line
        would give the bending limit, 30 × too long a step)."""
        slack = self.I[K.I_SLACK]
        self.I[K.I_SLACK] = 0
        try:
            return self._power_iteration(iterations)
        finally:
            self.I[K.I_SLACK] = slack
            self.accel()

    def _power_iteration(self, iterations):
        a0 = self.accel()
        q0 = self.q.copy()
        # the start: the planar model's random field on x and z; the spatial model's y its
        # own, except on a planar state, whose out-of-plane modes (transverse only) are below
        # its in-plane axial ones: there the spatial model then gives the planar model's
        # estimate (60 iterations leave it ~1 % from ω_max, and the damping's limit is taken
        # at it)
        rng = np.random.default_rng(0)
        x = np.zeros_like(q0)
        x[:, [0, -1]] = rng.standard_normal((q0.shape[0], 2))
        if self.dimension == 3 and (np.any(q0[:, 1] != 0.0) or np.any(self.v[:, 1] != 0.0)):
            x[:, 1] = rng.standard_normal(q0.shape[0])
        lam = 0.0
        for _ in range(iterations):
            x /= np.linalg.norm(x)
            eps = 1e-7 * max(1.0, np.abs(q0).max())
            self.q[:] = q0 + eps * x
            y = -(self.accel() - a0) / eps
            self.q[:] = q0
            lam = float(np.dot(x.ravel(), y.ravel()))
            x = y
        return math.sqrt(max(lam, 0.0))

    def stable_step(self, safety=0.8):
        """safety × the explicit stability limit of this tether's integrator, now."""
        if self.params.integrator not in STABILITY:
            raise ValueError(f"{self.params.integrator} is implicit: it has no stability limit")
        return safety * STABILITY[self.params.integrator] / self.highest_frequency()

    def energy(self):
        """[kinetic, axial strain, bending, gravity potential] in J of the material in the
        domain at the state: the kinetic energy with the material velocity (a VFE node slides
        along the material at α ≠ 0; its own velocity is not the material's; in water with
        the added mass), the strain energies of the axial and bending forms in use, gravity
        and, in water, the potential of the buoyancy by position (K._energy)."""
        out = np.zeros(4)
        K._energy(self.t, self.q, self.v, self.P, self.I, self.sch_t, self.sch_la,
                  self.sch_alpha, np.zeros(K.NW), out)
        return out


def _unit_mass(n_el, rhoa):
    """Dense assembly of ρA M̄ over n_el elements at unit length (rows: r, r' per node)."""
    n = 2 * (n_el + 1)
    m = np.zeros((n, n))
    for k in range(n_el):
        m[2 * k:2 * k + 4, 2 * k:2 * k + 4] += rhoa * element.MASS
    return m


def _lower_band(m):
    """The lower band (half-bandwidth 3) of a dense matrix: band[i, j] = m[i, i - j]."""
    band = np.zeros((m.shape[0], 4))
    for j in range(4):
        idx = np.arange(j, m.shape[0])
        band[idx, j] = m[idx, idx - j]
    return band


def _mass_structures(tether):
    """The constant data of the mass solve (see _kernels._mass_solve): factors of each body's
    unit-length interior block, Z = M̄_ii⁻¹ M̄_ij, the payload column w = M̄_ii⁻¹ e, and the
    2x2 Schur parts S̄ = M̄_jj − M̄_ji Z in P[P_SA], P[P_SB]; I[I_JA] = first junction row (or -1).
    Two bodies without a payload: body B's factors bottom-up and, in place of Z, X = L⁻¹ M̄_ij
    on the two rows of each body next to the junction (_kernels._mass_solve_twisted)."""
    P, I = tether.P, tether.I
    na, nb = tether.n_a, tether.n_b
    n = 2 * tether.n_nodes
    rhoa = P[K.P_RHOA]
    pinned = I[K.I_BOTTOM] == K.BOTTOM_PINNED
    payload = I[K.I_BOTTOM] == K.BOTTOM_PAYLOAD
    ib = n - 2                                    # the bottom position row
    mass = np.zeros((n, K.M_COLS))                # [M_BAND:]: the assembled band (split water)
    ma = _unit_mass(na, rhoa)
    P[K.P_TOP_ROW:K.P_TOP_ROW + 4] = ma[0, :4]    # the top row before it becomes prescribed
    if nb == 0:
        blocks = [(0, n, ma, None)]
        I[K.I_JA] = -1
    else:
        ja = 2 * na
        I[K.I_JA] = ja
        mb = _unit_mass(nb, P[K.P_RHOA_B])         # with added mass when in water
        P[K.P_JB:K.P_JB + 8] = mb[:4, :2].ravel()   # junction columns (VFE terms)
        blocks = [(0, ja, ma[:ja, :ja], ma[:ja, ja:ja + 2]),
                  (ja + 2, n, mb[2:, 2:], mb[2:, :2])]
        jj = [ma[ja:ja + 2, ja:ja + 2], mb[:2, :2]]
    # without a payload the bodies are solved "twisted" (see _kernels._mass_solve_twisted):
    # A factored top-down, B bottom-up, so that both end at the junction
    twisted = nb > 0 and not payload
    for b, (r0, r1, mii, mij) in enumerate(blocks):
        mii = mii.copy()
        mij = None if mij is None else mij.copy()
        prescribed = [r0] if r0 == 0 else []
        if pinned and r1 == n:
            prescribed.append(ib)
        for p in prescribed:                      # identity rows, coupling moved right
            mii[p - r0, :] = 0.0
            mii[:, p - r0] = 0.0
            mii[p - r0, p - r0] = 1.0
            if mij is not None:
                mij[p - r0, :] = 0.0
        m = r1 - r0
        order = np.arange(m)[::-1] if (twisted and b == 1) else np.arange(m)
        fac = np.zeros((m, 7))
        K._factor(_lower_band(mii[np.ix_(order, order)]), fac, 0, m)
        mass[r0 + order, K.M_FAC:K.M_FAC + 7] = fac
        if payload and r1 == n:                   # (not twisted: the order is top-down)
            e = np.zeros(m)
            e[ib - r0] = 1.0
            w = np.linalg.solve(mii, e)
            mass[r0:r1, K.M_W] = w
            P[K.P_GAMMA] = w[ib - r0]
        if mij is None:
            continue
        z = np.linalg.solve(mii, mij)
        s = jj[b] - mij.T @ z
        ps = (K.P_SA, K.P_SB)[b]
        P[ps:ps + 3] = s[0, 0], s[0, 1], s[1, 1]
        if twisted:
            # X = L⁻¹ M̄_ij (unit lower L of the ordered block): nonzero on its last two
            # rows, the two next to the junction
            low = np.eye(m)
            for j in range(1, 4):
                idx = np.arange(j, m)
                low[idx, idx - j] = fac[idx, 2 + j]
            x = scipy.linalg.solve_triangular(low, mij[order], lower=True, unit_diagonal=True)
            mass[r0 + order[-2:], K.M_Z:K.M_Z + 2] = x[-2:]
            continue
        mass[r0:r1, K.M_Z:K.M_Z + 2] = z
        if payload and r1 == n:
            P[K.P_ZETA:K.P_ZETA + 2] = z[ib - r0]
    return mass


@dataclass
class Samples:
    """Output rows: t (ns,), positions and gradients (ns, n_nodes, d), tension (ns, n_el),
    top_force (ns, d): force of the tether on the top support (model coordinates: (x, z) in
    the planar model, (x, y, z) in the spatial one), boundary (ns, 8):
    [L_A, L_B, alpha, sigma_star, dt, junction_offset, length_out, payout_speed]
    (junction_offset: the junction's height above the water line, m; 0 with one body or
    without water; length_out the length out L = L_A + L_B, m; payout_speed L̇, m/s, > 0
    paying out).  With a winch the element count changes in a run: samples of several node
    counts are padded with NaN to the largest (n_nodes_of(i) says how many are sample i's)."""
    t: np.ndarray
    positions: np.ndarray
    gradients: np.ndarray
    tension: np.ndarray
    top_force: np.ndarray
    boundary: np.ndarray
    bodies: np.ndarray = None      # (ns, 2) int: (N_A, N_B) of the sample (see model.topology)

    BOUNDARY_LABELS = ("L_A", "L_B", "alpha", "sigma_star", "dt", "junction_offset",
                       "length_out", "payout_speed")

    @classmethod
    def empty(cls, ns, nn, ne, nd=2):
        return cls(np.zeros(ns), np.zeros((ns, nn, nd)), np.zeros((ns, nn, nd)),
                   np.zeros((ns, ne)), np.zeros((ns, nd)), np.zeros((ns, 8)),
                   np.zeros((ns, 2), dtype=np.int64))

    def head(self, n):
        return Samples(*(None if getattr(self, f) is None else getattr(self, f)[:n]
                         for f in self._fields()))

    @classmethod
    def concat(cls, parts):
        """The samples of parts one after the other; node and element arrays of different
        counts (a winch changed the element count) padded with NaN to the largest."""
        def cat(f):
            arrays = [getattr(p, f) for p in parts]
            if any(a is None for a in arrays):
                return None
            if f in ("positions", "gradients", "tension"):
                width = max(a.shape[1] for a in arrays)
                arrays = [a if a.shape[1] == width else np.concatenate(
                    [a, np.full((a.shape[0], width - a.shape[1]) + a.shape[2:], np.nan)],
                    axis=1) for a in arrays]
            return np.concatenate(arrays)
        return cls(*(cat(f) for f in cls._fields()))

    def n_nodes_of(self, i):
        """The node count of sample i (its elements + 1; the arrays may be padded beyond)."""
        if self.bodies is None:
            return self.positions.shape[1]
        return int(self.bodies[i].sum()) + 1

    @staticmethod
    def _fields():
        return ("t", "positions", "gradients", "tension", "top_force", "boundary", "bodies")

    def __len__(self):
        return len(self.t)
