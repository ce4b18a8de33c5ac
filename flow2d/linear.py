"""Linear solves of the Newton Jacobian: sparse LU for small systems, block-preconditioned GMRES
for large ones.

The Jacobian of the MAC discretisation is a saddle-point matrix (unknowns numbered velocities
first, then pressures; ``flow2d.layout._number``)::

    J = [[A, G],
         [D, 0]]

with A the momentum block (viscous diffusion, hoop term, linearised convection, mass / dt), G
the pressure gradient and D the discrete divergence (D = G^T in creeping flow). A sparse LU
(SuperLU, COLAMD ordering) costs about N^1.5 in time on these 2-D meshes and dominates the
solve above ~10^4 cells; above ``DIRECT_MAX_UNKNOWNS`` unknowns the system is instead solved
by right-preconditioned GMRES with the block upper-triangular preconditioner (Elman, Silvester
& Wathen 2014, Finite Elements and Fast Iterative Solvers, ch. 4 and 9)::

    P = [[A_amg, G],
         [0,    -S]]      S = diag(D diag(A)^-1 G)  (about V / mu: a lumped pressure mass matrix)

where A_amg is one classical (Ruge-Stueben) AMG V-cycle on A (pyamg). GMRES needs 45-67
iterations per Newton step from 3.7 10^4 to 1.5 10^5 cells, so the cost grows about like N.
The GMRES residual is the plain 2-norm (weighting it by the Newton norm's row scales makes the
continuity rows dominate and stalls GMRES); the Newton iteration measures its own scaled
residual after every step. If GMRES does not reach its tolerance the LU takes over, so a hard
system (high Reynolds number, small time step) costs time, never accuracy.
"""
from __future__ import annotations

import contextlib
import math

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

# Below this many unknowns the LU is as fast as the Krylov solve and is used (about 20,000 cells).
DIRECT_MAX_UNKNOWNS = 60_000
# The LU of a nearly symmetric saddle-point Jacobian (weak convection: ||A - A^T||_F / ||A||_F
# at most this) is taken of the regularised, quasi-definite [[A, G], [D, -eps S]] with a
# symmetric minimum-degree ordering and no pivoting (``QuasiDefiniteSolver``): on the creeping
# 9,510-cell orifice 1.48 M nonzeros in L + U against 3.83 M with COLAMD.
QUASI_DEFINITE_MAX_ASYMMETRY = 1e-2
# eps, relative to the lumped Schur diagonal S = diag(D diag(A)^-1 G) of each pressure row.
QUASI_DEFINITE_REGULARISATION = 1e-8
# Iterative refinement of each solve against the exact matrix: the componentwise backward
# error max |b - J x| / (|J| |x| + |b|) (Oettli & Prager 1964) it must reach, and the
# refinement steps allowed before the plain LU takes over (9,510-cell creeping orifice:
# 3.5e-2, 8.3e-6, 2.0e-9, 4.8e-13 after 0-3 steps).
REFINEMENT_RTOL = 1e-12
REFINEMENT_MAX_STEPS = 8
# GMRES only while convection is weak: ||A - A^T||_F / ||A||_F of the momentum block at most
# this (hole Re 10 on 24 cells per radius: 6.5e-3, 98 iterations; Re 40: 6.2e-2, no
# convergence in 300, the lumped-mass Schur approximation ignores convection).
KRYLOV_MAX_ASYMMETRY = 1e-2
# ... and while the momentum block is a viscous (Laplacian-like) operator: the median over its
# rows of (|a_ii| - sum_j!=i |a_ij|) / |a_ii| at most this. A time step's mass rho V / dt
# raises it (orifice, 36,608 cells: 5e-6 steady, 3e-4 at dt = 1e-2 s, 1.1e-2 at 1e-4 s, where
# GMRES did not converge in 300 iterations: the Schur complement becomes a pressure Laplacian).
KRYLOV_MAX_DIAGONAL_EXCESS = 1e-3
# Relative tolerance (2-norm) of each GMRES solve, and its iteration budget.
KRYLOV_RTOL = 1e-8
KRYLOV_MAX_ITERATIONS = 300
# GMRES restart length: orthogonalisation costs ~restart^2 N per cycle, a restart loses the
# Krylov space (52 + 98 iterations at 199k cells with 60, 52 + 69 with 100).
KRYLOV_RESTART = 100
# One forward Gauss-Seidel sweep before and one backward after: a symmetric V-cycle at half the
# cost of pyamg's default (symmetric sweeps on both sides).
AMG_SMOOTHING = dict(presmoother=("gauss_seidel", {"sweep": "forward"}),
                     postsmoother=("gauss_seidel", {"sweep": "backward"}))
# Coarsest AMG level, solved exactly by a sparse LU (a dense pseudo-inverse costs an SVD).
AMG_MAX_COARSE = 500


def factorise(jac: sp.spmatrix):
    """A solver of ``jac @ x = rhs`` with a ``.solve(rhs)`` method.

    Raises
    ------
    RuntimeError
        From SuperLU when the matrix is singular.
    """
    jac = sp.csc_matrix(jac)
    n_velocity = saddle_point_split(jac)
    if jac.shape[0] <= DIRECT_MAX_UNKNOWNS or not _has_pyamg():
        if (n_velocity is not None
                and momentum_asymmetry(jac, n_velocity) <= QUASI_DEFINITE_MAX_ASYMMETRY):
            return QuasiDefiniteSolver(jac, n_velocity)
        return direct_factorise(jac)
    if (n_velocity is None or momentum_asymmetry(jac, n_velocity) > KRYLOV_MAX_ASYMMETRY
            or diagonal_excess(jac, n_velocity) > KRYLOV_MAX_DIAGONAL_EXCESS):
        return direct_factorise(jac)
    return BlockKrylovSolver(jac, n_velocity)


def direct_factorise(jac: sp.spmatrix):
    """SuperLU factors of ``jac`` (COLAMD column ordering, partial pivoting)."""
    return spla.splu(sp.csc_matrix(jac), permc_spec="COLAMD", options={"SymmetricMode": False})


def saddle_point_split(jac: sp.spmatrix) -> int | None:
    """Number of velocity unknowns n_v if ``jac`` has the form [[A, G], [D, 0]], else None.

    A must have a nonzero diagonal and the trailing (pressure) block must be empty: then the
    pressures are the trailing rows with zero diagonal. A system with a bordering multiplier
    (no outlet) or any other structure gets None, and with it the LU.
    """
    diag = jac.diagonal()
    zero = diag == 0.0
    if not zero.any():
        return None
    n_v = int(np.argmax(zero))
    if n_v == 0 or not zero[n_v:].all():
        return None
    if sp.csr_matrix(jac)[n_v:, n_v:].count_nonzero() != 0:
        return None
    return n_v


def momentum_asymmetry(jac: sp.spmatrix, n_velocity: int) -> float:
    """||A - A^T||_F / ||A||_F of the momentum block A: 0 in Stokes flow, grows with convection."""
    a = sp.csr_matrix(jac)[:n_velocity, :n_velocity]
    return float(spla.norm(a - a.T) / spla.norm(a))


def diagonal_excess(jac: sp.spmatrix, n_velocity: int) -> float:
    """Median over the momentum rows of (|a_ii| - sum_j!=i |a_ij|) / |a_ii| (0 where negative).

    Near 0 for a steady viscous operator (interior rows have zero row sums), near 1 when a
    mass term rho V / dt dominates the row.
    """
    a = sp.csr_matrix(jac)[:n_velocity, :n_velocity]
    diag = np.abs(a.diagonal())
    off = np.asarray(abs(a).sum(axis=1)).ravel() - diag
    return float(np.median(np.clip((diag - off) / diag, 0.0, None)))


def lumped_schur_diagonal(jac: sp.spmatrix, n_velocity: int) -> np.ndarray:
    """diag(D diag(A)^-1 G) of the saddle-point matrix [[A, G], [D, 0]] (1 where it is 0): a
    lumped pressure mass matrix, about V / mu per cell."""
    jac = sp.csr_matrix(jac)
    a_diag = jac[:n_velocity, :n_velocity].diagonal()
    grad = jac[:n_velocity, n_velocity:].tocsr()
    div = jac[n_velocity:, :n_velocity].tocsr()
    schur = np.asarray(div.multiply(grad.T.tocsr()) @ (1.0 / a_diag)).ravel()
    return np.where(schur != 0.0, schur, 1.0)


def regularised_lu(jac: sp.spmatrix, n_velocity: int,
                   regularisation: float = QUASI_DEFINITE_REGULARISATION):
    """SuperLU factors of the regularised [[A, G], [D, -eps S]] of the saddle-point ``jac``
    (S: :func:`lumped_schur_diagonal`, eps = ``regularisation``) with the minimum-degree
    ordering of J + J^T and diagonal pivots (no pivoting): see :class:`QuasiDefiniteSolver`.

    Raises
    ------
    RuntimeError
        From SuperLU when a pivot is zero.
    """
    shift = np.zeros(jac.shape[0])
    shift[n_velocity:] = -regularisation * lumped_schur_diagonal(jac, n_velocity)
    return spla.splu(sp.csc_matrix(jac + sp.diags(shift)), permc_spec="MMD_AT_PLUS_A",
                     diag_pivot_thresh=0.0, options={"SymmetricMode": True})


def preconditioner_of(jac: sp.spmatrix):
    """One factorisation of ``jac`` for preconditioning a Krylov solve (``.solve(rhs)``
    approximates jac^-1 rhs): :func:`regularised_lu` without refinement, whatever the
    convection (at hole Re 1000 on the 6,200-cell orifice its relative residual is 8e-3 and it
    holds a third of COLAMD's fill), or the plain LU where the matrix has no saddle-point form
    or a pivot vanishes. Raises SuperLU's RuntimeError if ``jac`` is singular.
    """
    jac = sp.csc_matrix(jac)
    n_velocity = saddle_point_split(jac)
    if n_velocity is not None:
        try:
            return regularised_lu(jac, n_velocity)
        except RuntimeError:
            pass
    return direct_factorise(jac)


def preconditioned_solve(jac: sp.spmatrix, preconditioner, rhs: np.ndarray, rtol: float,
                         max_iterations: int, row_weights: np.ndarray) -> tuple[np.ndarray, int,
                                                                                bool]:
    """GMRES on ``jac @ x = rhs`` right-preconditioned by ``preconditioner.solve`` (see
    :func:`preconditioner_of`), restarted every KRYLOV_RESTART iterations, its residual weighted
    row by row by ``row_weights`` (W): GMRES runs on W J with the preconditioner M^-1 W^-1, so
    W J M^-1 W^-1 is near the identity when M is near J. Returns x, the iterations used and
    whether |W (rhs - J x)| reached ``rtol`` |W rhs| (2-norm). Call it within
    :func:`single_threaded_blas` (entering that costs milliseconds: once per solve, not per
    call)."""
    weighted = row_weights * rhs
    x, iterations, residual = gmres(lambda v: row_weights * jac.dot(v),
                                    lambda v: preconditioner.solve(v / row_weights), weighted,
                                    rtol, min(KRYLOV_RESTART, max_iterations), max_iterations)
    return x, iterations, bool(np.isfinite(residual) and residual <= rtol * _norm(weighted))


class QuasiDefiniteSolver:
    """Sparse LU of a regularised saddle-point matrix, refined against the exact one.

    J = [[A, G], [D, 0]] with A nearly symmetric and D = G^T (weak convection) becomes
    J_eps = [[A, G], [D, -eps S]] (S: :func:`lumped_schur_diagonal`, its sign taken so that
    D A^-1 G + eps S keeps one sign), a quasi-definite matrix: every symmetric ordering has
    stable pivots (Vanderbei 1995, SIAM J. Optim. 5, 100), so SuperLU may take a minimum-degree
    ordering of J + J^T with diagonal pivots, which fills far less than COLAMD with partial
    pivoting. Each solve refines x against the exact J (x += J_eps^-1 (b - J x)) until the
    componentwise backward error max |b - J x| / (|J| |x| + |b|) is at most REFINEMENT_RTOL
    (eps = 1e-8: each step gains three to four digits). If
    the factorisation fails or the refinement stalls, the plain LU (``direct_factorise``) of
    J takes over, so the answer is always that of J.

    Attributes
    ----------
    fell_back : bool
        True once the plain LU took over.
    refinements : list of int
        Refinement steps of each solve.
    """

    def __init__(self, jac: sp.csc_matrix, n_velocity: int,
                 regularisation: float = QUASI_DEFINITE_REGULARISATION):
        self.jac = sp.csr_matrix(jac)
        self._abs_jac = abs(self.jac)
        self.refinements: list[int] = []
        self.fell_back = False
        self._lu = None
        try:
            self._qd = regularised_lu(jac, n_velocity, regularisation)
        except RuntimeError:
            self._fall_back()

    def _fall_back(self):
        self.fell_back = True
        self._qd = None
        self._lu = direct_factorise(self.jac)

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """x with ``jac @ x = rhs`` to the backward error REFINEMENT_RTOL (componentwise)."""
        if self._lu is not None:
            return self._lu.solve(rhs)
        x = self._qd.solve(rhs)
        for step in range(REFINEMENT_MAX_STEPS + 1):
            residual = rhs - self.jac @ x
            if not np.all(np.isfinite(residual)):
                break
            scale = self._abs_jac @ np.abs(x) + np.abs(rhs)
            if np.all(np.abs(residual) <= REFINEMENT_RTOL * scale):
                self.refinements.append(step)
                return x
            x = x + self._qd.solve(residual)
        self._fall_back()
        return self._lu.solve(rhs)


def _has_pyamg() -> bool:
    try:
        import pyamg  # noqa: F401
    except ImportError:
        return False
    return True


class BlockKrylovSolver:
    """GMRES with the block-triangular AMG / lumped-Schur preconditioner (see module docstring).

    Attributes
    ----------
    iterations : list of int
        GMRES iterations of each solve (for benchmarks and tests).
    fell_back : bool
        True once a solve did not converge and the LU took over.
    """

    def __init__(self, jac: sp.csc_matrix, n_velocity: int, rtol: float | None = None,
                 max_iterations: int | None = None):
        import pyamg

        self.jac = sp.csr_matrix(jac)
        self.n_v = n_velocity
        self.rtol = KRYLOV_RTOL if rtol is None else rtol
        self.max_iterations = KRYLOV_MAX_ITERATIONS if max_iterations is None else max_iterations
        a = self.jac[:n_velocity, :n_velocity].tocsr()
        self.grad = self.jac[:n_velocity, n_velocity:].tocsr()
        div = self.jac[n_velocity:, :n_velocity].tocsr()
        self.schur_diag = div.multiply(self.grad.T.tocsr()) @ (1.0 / a.diagonal())
        self.schur_diag = np.where(self.schur_diag != 0.0, self.schur_diag, 1.0)
        self.amg = pyamg.ruge_stuben_solver(a, max_coarse=AMG_MAX_COARSE, coarse_solver="splu",
                                            **AMG_SMOOTHING)
        self.iterations: list[int] = []
        self.fell_back = False
        self._lu = None

    def _precondition(self, r: np.ndarray) -> np.ndarray:
        """P^-1 r: pressure from the lumped Schur complement, then one V-cycle for velocity."""
        y_p = -r[self.n_v:] / self.schur_diag
        y_u = v_cycle(self.amg, r[:self.n_v] - self.grad @ y_p)
        return np.concatenate([y_u, y_p])

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """x with ``jac @ x = rhs`` to the relative residual ``rtol`` (2-norm)."""
        if self._lu is not None:
            return self._lu.solve(rhs)
        with single_threaded_blas():
            x, iterations, residual = gmres(self.jac.dot, self._precondition, rhs, self.rtol,
                                            min(KRYLOV_RESTART, self.max_iterations),
                                            self.max_iterations)
        self.iterations.append(iterations)
        if np.isfinite(residual) and residual <= 10.0 * self.rtol * _norm(rhs):
            return x
        self.fell_back = True
        self._lu = direct_factorise(self.jac)
        return self._lu.solve(rhs)


def single_threaded_blas():
    """One BLAS thread for the memory-bound vector work of GMRES.

    Threaded BLAS-1/2 calls gain little on vectors and spin-wait badly when the cores are
    shared (measured: a 36k-cell solve from 4 s to 17-31 s on the loaded 2-core machine).
    """
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return contextlib.nullcontext()
    return threadpool_limits(limits=1, user_api="blas")


def v_cycle(amg, b: np.ndarray, level: int = 0) -> np.ndarray:
    """One V-cycle of a pyamg hierarchy on A x = b from x = 0.

    pyamg's own ``aspreconditioner`` also computes residual norms on every call, which the
    preconditioner does not need.
    """
    lev = amg.levels[level]
    if level == len(amg.levels) - 1:
        return amg.coarse_solver(lev.A, b)
    x = np.zeros_like(b)
    lev.presmoother(lev.A, x, b)
    x += lev.P @ v_cycle(amg, lev.R @ (b - lev.A @ x), level + 1)
    lev.postsmoother(lev.A, x, b)
    return x


def _dot(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.dot(a, b))


def _norm(a: np.ndarray) -> float:
    return float(np.sqrt(_dot(a, a)))


def _orthogonalise(w: np.ndarray, basis: np.ndarray, coef: np.ndarray) -> float:
    """Make w orthogonal to the rows of basis in place (classical Gram-Schmidt, repeated once
    when it cancels most of w: "twice is enough", Giraud et al. 2005); add the projection
    coefficients to coef and return |w|."""
    before = _norm(w)
    for _ in range(2):
        c = basis @ w
        w -= c @ basis
        coef += c
        after = _norm(w)
        if after > 0.5 * before:
            break
        before = after
    return after


def gmres(matvec, precondition, rhs: np.ndarray, rtol: float, restart: int,
          max_iterations: int) -> tuple[np.ndarray, int, float]:
    """Right-preconditioned restarted GMRES (modified Gram-Schmidt, Givens rotations).

    Solves A x = rhs with A = ``matvec`` and the preconditioner ``precondition`` (x = M^-1 y,
    so the residual it minimises is the true one; Saad 2003, Algorithm 9.5). Returns x, the
    iterations used and the final true residual norm. Stops when the residual is at most
    ``rtol`` times |rhs| or after ``max_iterations`` iterations.
    """
    x = np.zeros_like(rhs)
    r = rhs.copy()
    target = rtol * _norm(rhs)
    iterations = 0
    beta = _norm(r)
    while beta > target and iterations < max_iterations:
        basis, y = _arnoldi_cycle(matvec, precondition, r, beta, target,
                                  min(restart, max_iterations - iterations))
        if y.size == 0:  # breakdown: a non-finite preconditioned vector
            return x, iterations, math.inf
        iterations += y.size
        x += precondition(y @ basis[:y.size])
        r = rhs - matvec(x)
        beta = _norm(r)
    return x, iterations, beta


def _arnoldi_cycle(matvec, precondition, r, beta, target, steps):
    """One GMRES cycle from residual r (norm beta): the Krylov basis and the least-squares y."""
    basis = np.empty((steps + 1, r.size))
    basis[0] = r / beta
    h = np.zeros((steps + 1, steps))
    cos, sin = np.zeros(steps), np.zeros(steps)
    g = np.zeros(steps + 1)
    g[0] = beta
    k = 0
    for k in range(steps):
        w = matvec(precondition(basis[k]))
        if not np.all(np.isfinite(w)):
            return basis, np.zeros(0)
        h[k + 1, k] = _orthogonalise(w, basis[:k + 1], h[:k + 1, k])
        if h[k + 1, k] > 0.0:
            basis[k + 1] = w / h[k + 1, k]
        for i in range(k):
            h[i, k], h[i + 1, k] = (cos[i] * h[i, k] + sin[i] * h[i + 1, k],
                                    -sin[i] * h[i, k] + cos[i] * h[i + 1, k])
        denom = np.hypot(h[k, k], h[k + 1, k])
        if denom == 0.0:
            return basis, np.zeros(0)
        cos[k], sin[k] = h[k, k] / denom, h[k + 1, k] / denom
        h[k, k], h[k + 1, k] = denom, 0.0
        g[k], g[k + 1] = cos[k] * g[k], -sin[k] * g[k]
        if abs(g[k + 1]) <= target:
            break
    m = k + 1
    y = np.zeros(m)
    for i in range(m - 1, -1, -1):  # back substitution with the triangular h[:m, :m]
        y[i] = (g[i] - h[i, i + 1:m] @ y[i + 1:m]) / h[i, i]
    return basis, y
