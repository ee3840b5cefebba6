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

The modules, in the order they build on each other: _layout, _inputs, _mass, _vfe,
_internal, _media, _rhs, _explicit, _galpha, _diagnostics, _loop, _helpers; ``model._kernels``
re-exports every name (the rest of the package reads the kernels as ``_kernels``).  Importing
the package imports them all and drops their on-disk cache if any of their sources changed
since it was built (_cache_guard: numba sees only a function's own file)."""
from . import (_layout, _inputs, _mass, _vfe, _internal, _media, _rhs, _explicit, _galpha,
               _diagnostics, _loop, _helpers)
from ._cache_guard import refresh

#: how many kernels' cache entries this process found stale and dropped at import
CACHE_DROPPED = refresh((_layout, _inputs, _mass, _vfe, _internal, _media, _rhs, _explicit,
                         _galpha, _diagnostics, _loop, _helpers))
