"""Coupled Newton solve of the discrete Navier-Stokes equations, steady and implicit in time.

All unknowns (u_z, u_r, p) are solved together: each Newton step factorises the exact Jacobian
of the discrete residual (``flow2d.linear.factorise``: sparse LU for small systems, AMG
block-preconditioned GMRES for large ones) and reuses the factors (or the preconditioner) while
the residual keeps falling fast (chord steps), so creeping flow costs one factorisation. A
backtracking line search keeps Newton steps from overshooting at high Re.
Sequences of steady solves (``SteadySequence``: the sweeps in the inlet flow) instead take
Newton-Krylov steps (``newton_krylov``): GMRES on the current Jacobian, assembled on its fixed
sparsity pattern (``JacobianPattern``), preconditioned by the LU of an earlier one.
Convergence is measured by a scaled residual in velocity units (each row divided by its
diagonal scale) relative to the largest velocity; a solve that stalls or diverges raises
``SolverError`` with the residual history, never returns a number.
"""
from __future__ import annotations

import copy
import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from flow2d.discretisation import Fluid, Operators, assemble
from flow2d.errors import CaseError, SolverError
from flow2d.layout import Layout, build_layout, same_operators
from flow2d.linear import (factorise, preconditioned_solve, preconditioner_of,
                           single_threaded_blas)
from flow2d.mesh import Mesh


@dataclass(frozen=True)
class SolverSettings:
    """Convergence control.

    Attributes
    ----------
    residual_target : float
        Scaled residual (velocity units / largest velocity) at which the solve stops.
    max_iterations : int
        Newton iterations (factorised or chord) before the solve is declared stalled.
    chord_rate : float
        Reuse the factors while each step reduces the residual at least by this factor.
    frozen_krylov : bool
        Sequences of solves (``SteadySequence``: the sweeps of ``flow2d.continuation``) by
        Newton-Krylov on a frozen factorisation (``newton_krylov``); False: each by ``newton``.
    """

    residual_target: float = 1e-10
    max_iterations: int = 60
    chord_rate: float = 0.2
    frozen_krylov: bool = True


@dataclass(frozen=True, eq=False)
class FlowSolution:
    """A converged flow field.

    Attributes
    ----------
    mesh : Mesh
    layout : Layout
    fluid : Fluid
    uz_faces_m_s : numpy.ndarray, shape (Nz + 1, Nr)
        Axial velocity on the z-faces (0 on absent faces).
    ur_faces_m_s : numpy.ndarray, shape (Nz, Nr + 1)
        Radial velocity on the r-faces.
    p_cells_Pa : numpy.ndarray, shape (Nz, Nr)
        Pressure in the cells (nan in solid cells).
    residual_history : tuple of float
    time_s : float
    wall_s : float
        Wall-clock time of the solve in s.
    """

    mesh: Mesh
    layout: Layout
    fluid: Fluid
    uz_faces_m_s: np.ndarray
    ur_faces_m_s: np.ndarray
    p_cells_Pa: np.ndarray
    residual_history: tuple
    time_s: float = 0.0
    wall_s: float = 0.0
    state: np.ndarray = field(default=None, repr=False)


def scaled_solution(solution: FlowSolution, factor: float,
                    time_s: float | None = None) -> FlowSolution:
    """``solution`` with its velocities, (gauge) pressures and state multiplied by ``factor``:
    a creeping (Stokes) field is linear in its flow, so a field solved at a small flow, scaled,
    is the creeping field of the larger one. ``time_s`` (s) relabels it if given."""
    return dataclasses.replace(
        solution, uz_faces_m_s=solution.uz_faces_m_s * factor,
        ur_faces_m_s=solution.ur_faces_m_s * factor, p_cells_Pa=solution.p_cells_Pa * factor,
        state=None if solution.state is None else solution.state * factor,
        time_s=solution.time_s if time_s is None else float(time_s))


@dataclass(frozen=True)
class Problem:
    """A mesh with named boundary conditions, a fluid and an optional momentum source."""

    mesh: Mesh
    conditions: dict
    fluid: Fluid
    source: object = None

    def with_condition(self, name: str, condition) -> "Problem":
        """This problem with the condition of boundary ``name`` replaced by ``condition``."""
        if name not in self.conditions:
            raise CaseError(f"no boundary {name!r} to replace; the problem has "
                            f"{sorted(self.conditions)}")
        return dataclasses.replace(self, conditions={**self.conditions, name: condition})


class System:
    """Residual and Jacobian of one time level (or of the steady problem), for ``newton``.

    residual(x) = A f + c + S[(M f - M w) * (P f + phi0)] - source + inertia_rate x - history
    with f = E x + known (``flow2d.discretisation``): the steady operators plus the implicit
    time derivative (a0 rho V / dt on the diagonal, the earlier levels in ``history_term``).

    Parameters
    ----------
    ops : Operators
        The assembled operators of the level.
    inertia_rate : numpy.ndarray
        a0 rho V / dt of every unknown (zeros for a steady solve), kg/s per radian.
    history_term : numpy.ndarray
        (a1 rho V^n u^n + a2 rho V^{n-1} u^{n-1}) / dt of every unknown (zeros when steady).
    grid_velocity_full : numpy.ndarray, optional
        Face-normal grid velocities of a moving mesh as a full vector (``flow2d.ale``): the
        convective mass fluxes become relative to the moving faces, m = M (f - w).
    """

    def __init__(self, ops: Operators, inertia_rate: np.ndarray, history_term: np.ndarray,
                 grid_velocity_full: np.ndarray | None = None):
        self.ops = ops
        lay = ops.layout
        self.E = lay.extension()
        self.k = lay.known_full()
        self.linear = (ops.linear @ self.E + ops.bordering + sp.diags(inertia_rate)).tocsr()
        self.const = ops.linear @ self.k + ops.constant - ops.source - history_term
        self.me = (ops.conv_m @ self.E).tocsr()
        self.pe = (ops.conv_p @ self.E).tocsr()
        self.mk = ops.conv_m @ self.k
        if grid_velocity_full is not None:
            self.mk = self.mk - ops.conv_m @ grid_velocity_full
        self.pk = ops.conv_p @ self.k + ops.conv_phi0
        self.row_scale = _row_scale(self.linear)
        self.n_vel = int((lay.uz_id >= 0).sum() + (lay.ur_id >= 0).sum())
        self.u_ref = max(float(np.max(np.abs(self.k))) if self.k.size else 0.0, 1e-300)
        self._steady = (grid_velocity_full is None and not np.any(inertia_rate)
                        and not np.any(history_term))
        self._pattern = None

    def with_known(self, layout: Layout) -> "System | None":
        """This steady system with the known (Dirichlet) face values of ``layout`` (an inlet's
        flow changed), sharing the operators and matrices; None where ``layout`` differs in
        anything the operators depend on (``flow2d.layout.same_operators``) or the system is
        not steady."""
        if not (self._steady and same_operators(self.ops.layout, layout)):
            return None
        other = copy.copy(self)
        other.ops = dataclasses.replace(self.ops, layout=layout)
        other.k = layout.known_full()
        other.const = self.ops.linear @ other.k + self.ops.constant - self.ops.source
        other.mk = self.ops.conv_m @ other.k
        other.pk = self.ops.conv_p @ other.k + self.ops.conv_phi0
        other.u_ref = max(float(np.max(np.abs(other.k))) if other.k.size else 0.0, 1e-300)
        return other

    def residual(self, x):
        m = self.me @ x + self.mk
        phi = self.pe @ x + self.pk
        return self.linear @ x + self.const + self.ops.conv_scatter @ (m * phi)

    def jacobian(self, x):
        m = self.me @ x + self.mk
        phi = self.pe @ x + self.pk
        conv = self.ops.conv_scatter @ (sp.diags(m) @ self.pe + sp.diags(phi) @ self.me)
        return (self.linear + conv).tocsc()

    def pattern_jacobian(self, x):
        """The Jacobian of :meth:`jacobian`, assembled on its fixed sparsity pattern
        (``JacobianPattern``, built on the first call and shared by :meth:`with_known`):
        equal to it up to the order of summation, in a fraction of the time."""
        if self._pattern is None:
            self._pattern = JacobianPattern(self.linear, self.ops.conv_scatter, self.pe, self.me)
        m = self.me @ x + self.mk
        phi = self.pe @ x + self.pk
        return self._pattern.matrix(m, phi)

    def norm(self, x, r):
        u_ref = max(self.u_ref, float(np.max(np.abs(x[:self.n_vel]))) if self.n_vel else 0.0)
        return float(np.max(np.abs(r / self.row_scale))) / u_ref


class JacobianPattern:
    """The Jacobian L + S diag(m) P + S diag(phi) M of ``System`` on a fixed sparsity pattern.

    Each product S diag(w) A contributes s_it a_tc w_t to entry (i, c) for every pair of
    nonzeros s_it of S and a_tc of A; the pairs are enumerated once, and the matrix values are
    then data = L_data + B_m m + B_phi phi with two sparse matrices B mapping the terms' m and
    phi onto the pattern's entries (compressed columns: ready for SuperLU).

    Parameters
    ----------
    linear : scipy.sparse matrix, (n, n)
    scatter : scipy.sparse matrix, (n, T)
        S, the convective terms' rows.
    conv_p, conv_m : scipy.sparse matrix, (T, n)
        P and M, the terms' transported values and mass fluxes as functions of x.
    """

    def __init__(self, linear, scatter, conv_p, conv_m):
        n = linear.shape[0]
        lin = sp.coo_matrix(linear)
        parts = [(lin.row, lin.col, lin.data, None)]
        for matrix in (conv_p, conv_m):
            parts.append(_product_entries(scatter, matrix))
        rows = np.concatenate([p[0] for p in parts])
        cols = np.concatenate([p[1] for p in parts])
        keys, position = np.unique(cols.astype(np.int64) * n + rows, return_inverse=True)
        self.shape = (n, n)
        self.indices = (keys % n).astype(np.int32)
        self.indptr = np.searchsorted(keys // n, np.arange(n + 1)).astype(np.int32)
        size = keys.size
        offsets = np.cumsum([0] + [p[0].size for p in parts])
        self.base = np.bincount(position[:offsets[1]], weights=lin.data, minlength=size)
        self.by_term = [sp.csr_matrix((p[2], (position[a:b], p[3])), shape=(size, scatter.shape[1]))
                        for p, a, b in zip(parts[1:], offsets[1:-1], offsets[2:])]

    def matrix(self, m: np.ndarray, phi: np.ndarray) -> sp.csc_matrix:
        """The Jacobian (CSC) at the terms' mass fluxes ``m`` and transported values ``phi``."""
        data = self.base + self.by_term[0] @ m + self.by_term[1] @ phi
        return sp.csc_matrix((data, self.indices, self.indptr), shape=self.shape)


def _product_entries(scatter, matrix):
    """(rows, cols, values, terms) of S diag(w) A by pairs of nonzeros: entry (i, c) gets
    value * w[term] for each pair s_it, a_tc."""
    s = sp.coo_matrix(scatter)
    a = sp.csr_matrix(matrix)
    a.sum_duplicates()
    counts = np.diff(a.indptr)[s.col]
    first = np.repeat(a.indptr[s.col], counts)
    within = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    where = first + within
    return (np.repeat(s.row, counts), a.indices[where], np.repeat(s.data, counts) * a.data[where],
            np.repeat(s.col, counts))


def _row_scale(matrix: sp.csr_matrix) -> np.ndarray:
    """Largest absolute coefficient of each row (never zero)."""
    scale = abs(matrix).max(axis=1).toarray().ravel()
    return np.where(scale > 0, scale, 1.0)


def _factorise(jac):
    try:
        return factorise(jac)
    except RuntimeError as err:  # singular factor
        raise SolverError(f"linear solve failed: {err}") from err


def newton(system: System, x0: np.ndarray, settings: SolverSettings) -> tuple[np.ndarray, list]:
    """Damped Newton with chord steps; returns the solution and the residual history.

    Raises
    ------
    SolverError
        If the residual becomes non-finite, stops falling, or the iteration limit is reached.
    """
    x = x0.copy()
    r = system.residual(x)
    history = [system.norm(x, r)]
    lu = None
    for _ in range(settings.max_iterations):
        if history[-1] <= settings.residual_target:
            return x, history
        if lu is None:
            lu = _factorise(system.jacobian(x))
        x_new, r_new, res, _ = _line_search(system, x, r, lu.solve(-r), history[-1])
        _check_finite(res, history)
        if res > settings.chord_rate * history[-1]:
            lu = None  # slow: refactorise at the new iterate
        _check_falling(res, history, lu is None)
        x, r = x_new, r_new
        history.append(res)
    return _finished(x, history, settings)


def _check_finite(res: float, history: list):
    """SolverError ("diverged") if the new scaled residual ``res`` is not finite."""
    if not np.isfinite(res):
        raise SolverError(f"solve diverged: residual {res!r}", history)


def _check_falling(res: float, history: list, fresh: bool):
    """SolverError ("stalled") if the residual ``res`` after a step with ``fresh`` factors did
    not fall, nor did it at the step before."""
    if res >= history[-1] and fresh and len(history) > 1 and history[-2] <= history[-1]:
        raise SolverError(f"solve stalled at residual {res:.3e}", history + [res])


def _finished(x: np.ndarray, history: list, settings: SolverSettings):
    """(x, history) if the last residual meets the target, else SolverError (iteration limit)."""
    if history[-1] <= settings.residual_target:
        return x, history
    raise SolverError(f"solve did not reach the residual target {settings.residual_target:.1e} "
                      f"in {settings.max_iterations} iterations (residual {history[-1]:.3e})",
                      history)


def _line_search(system, x, r, dx, res0):
    """Halve the step until the scaled residual falls (at most 6 halvings); returns the new
    iterate, its residual vector and scaled residual, and the step taken (1 = Newton's)."""
    step = 1.0
    for _ in range(7):
        x_new = x + step * dx
        r_new = system.residual(x_new)
        res = system.norm(x_new, r_new)
        if res < res0 or not np.isfinite(res0):
            break
        step *= 0.5
    return x_new, r_new, res, step


# Newton-Krylov on a frozen factorisation (``newton_krylov``): each Newton correction by GMRES on
# the current Jacobian to the relative residual (2-norm) eta = the scaled Newton residual itself,
# clipped to [KRYLOV_NEWTON_RTOL_MIN, KRYLOV_NEWTON_RTOL_MAX]: the linear error eta |r| is then
# of the order of the quadratic one and Newton's convergence stays quadratic (Dembo, Eisenstat
# & Steihaug 1982; Eisenstat & Walker 1996: docs/references.md) ...
KRYLOV_NEWTON_RTOL_MIN = 1e-8
KRYLOV_NEWTON_RTOL_MAX = 1e-2
# ... in at most this many iterations (then the factorisation is renewed at the current
# Jacobian, and if GMRES fails with that too, the correction is solved exactly) ...
KRYLOV_NEWTON_MAX_ITERATIONS = 25
# ... and the factorisation is renewed at the next iterate once a solve takes more than this
# (one regularised LU of the 6,200-cell orifice costs about 20 GMRES iterations).
KRYLOV_NEWTON_REFACTOR_ITERATIONS = 15
# A solve whose residual has not fallen tenfold over this many Newton steps is stalled (near a
# fold of a coarse mesh's branch, damped steps crawl at a constant residual for 60 steps).
KRYLOV_NEWTON_PROGRESS_STEPS = 12


class FrozenFactors:
    """The factorisation ``newton_krylov`` preconditions with, kept from solve to solve.

    Attributes
    ----------
    preconditioner : object or None
        ``flow2d.linear.preconditioner_of`` of an earlier Jacobian.
    factorisations : int
        Factorisations made so far.
    krylov_iterations : list of int
        GMRES iterations of each Newton correction.
    stale : bool
        Renew the factorisation at the next Jacobian (none yet, or the last correction took more
        than KRYLOV_NEWTON_REFACTOR_ITERATIONS).
    """

    def __init__(self):
        self.preconditioner = None
        self.factorisations = 0
        self.krylov_iterations: list[int] = []
        self.stale = True

    def renew(self, jac: sp.spmatrix):
        """Factorise ``jac`` and precondition with it from now on."""
        try:
            self.preconditioner = preconditioner_of(jac)
        except RuntimeError as err:  # singular factor
            raise SolverError(f"linear solve failed: {err}") from err
        self.factorisations += 1
        self.stale = False


def newton_krylov(system: System, x0: np.ndarray, settings: SolverSettings,
                  factors: FrozenFactors) -> tuple[np.ndarray, list]:
    """Damped inexact Newton: each correction by GMRES on the exact Jacobian, preconditioned by
    the factorisation in ``factors`` (of an earlier Jacobian, possibly of an earlier solve;
    renewed when GMRES needs many iterations), with ``newton``'s line search and stopping
    rules (and one more: no tenfold fall in KRYLOV_NEWTON_PROGRESS_STEPS steps is a stall).
    Returns the solution and the residual history; raises SolverError as ``newton`` does.
    """
    x, r = x0.copy(), system.residual(x0)
    history = [system.norm(x, r)]
    for _ in range(settings.max_iterations):
        if history[-1] <= settings.residual_target:
            return x, history
        rtol = min(max(history[-1], KRYLOV_NEWTON_RTOL_MIN), KRYLOV_NEWTON_RTOL_MAX)
        dx = _krylov_correction(system.pattern_jacobian(x), -r, rtol, factors,
                                1.0 / system.row_scale)
        x_new, r_new, res, step = _line_search(system, x, r, dx, history[-1])
        _check_finite(res, history)
        _check_falling(res, history, True)
        if step < 1.0:   # far from the solution: the Jacobian changes fast from step to step
            factors.stale = True
        x, r = x_new, r_new
        history.append(res)
        if (len(history) > KRYLOV_NEWTON_PROGRESS_STEPS
                and res > 0.1 * history[-1 - KRYLOV_NEWTON_PROGRESS_STEPS]):
            raise SolverError(f"solve stalled at residual {res:.3e} (not a tenfold fall in "
                              f"{KRYLOV_NEWTON_PROGRESS_STEPS} steps)", history)
    return _finished(x, history, settings)


def _krylov_correction(jac, rhs, rtol: float, factors: FrozenFactors,
                       row_weights: np.ndarray) -> np.ndarray:
    """dx with jac dx = rhs to the relative residual ``rtol`` (each row weighted by
    ``row_weights``, as the Newton norm weighs it: the continuity rows count as much as the
    momentum rows, whose force units would otherwise swamp them): GMRES preconditioned by
    ``factors`` (renewed at ``jac`` first if stale, or once GMRES fails with the old ones); the
    exact solve of ``_factorise`` if GMRES fails on fresh factors. Marks the factors stale
    after a solve of more than KRYLOV_NEWTON_REFACTOR_ITERATIONS."""
    fresh = factors.stale
    if fresh:
        factors.renew(jac)
    dx, iterations, converged = preconditioned_solve(
        jac, factors.preconditioner, rhs, rtol, KRYLOV_NEWTON_MAX_ITERATIONS, row_weights)
    factors.krylov_iterations.append(iterations)
    if not converged and not fresh:
        factors.stale = True
        return _krylov_correction(jac, rhs, rtol, factors, row_weights)
    factors.stale = not converged or iterations > KRYLOV_NEWTON_REFACTOR_ITERATIONS
    return _factorise(jac).solve(rhs) if not converged else dx


class SteadySequence:
    """Steady solves of one problem under changing boundary values (a sweep in the inlet flow),
    sharing what they can: the assembled operators while only known face values change
    (``System.with_known``) and, with ``settings.frozen_krylov``, the factorisation of
    ``newton_krylov`` (``factors``); without it each solve is ``solve_steady``'s.

    Parameters
    ----------
    settings : SolverSettings
    """

    def __init__(self, settings: SolverSettings = SolverSettings()):
        self.settings = settings
        self.factors = FrozenFactors()
        self._last = None  # (problem, system)

    def solve(self, problem: Problem, initial: FlowSolution | None = None) -> FlowSolution:
        """The steady solution of ``problem`` from ``initial`` (rest if None); raises
        SolverError as ``solve_steady`` does (and then forgets the factorisation, which may
        belong to a diverging iterate)."""
        if not self.settings.frozen_krylov:
            return solve_steady(problem, self.settings, initial)
        start = time.perf_counter()
        layout = build_layout(problem.mesh, problem.conditions)
        system = self._system(problem, layout)
        x0 = (initial.state if initial is not None and initial.state is not None
              else np.zeros(layout.n_unknowns))
        try:
            with single_threaded_blas():  # GMRES's vector work (see flow2d.linear)
                x, history = newton_krylov(system, x0, self.settings, self.factors)
        except SolverError:
            self.factors.stale = True
            raise
        return solution_of(problem, layout, system, x, history, 0.0, time.perf_counter() - start)

    def _system(self, problem: Problem, layout: Layout) -> System:
        system = None
        if self._last is not None:
            last_problem, last_system = self._last
            if (last_problem.mesh is problem.mesh and last_problem.fluid == problem.fluid
                    and last_problem.source is problem.source):
                system = last_system.with_known(layout)
        if system is None:
            zero = np.zeros(layout.n_unknowns)
            system = System(assemble(layout, problem.fluid, problem.source), zero, zero)
        self._last = (problem, system)
        return system


def solve_steady(problem: Problem, settings: SolverSettings = SolverSettings(),
                 initial: FlowSolution | None = None) -> FlowSolution:
    """Solve the steady equations; returns a converged FlowSolution or raises SolverError."""
    start = time.perf_counter()
    layout = build_layout(problem.mesh, problem.conditions)
    ops = assemble(layout, problem.fluid, problem.source)
    zero = np.zeros(layout.n_unknowns)
    system = System(ops, zero, zero)
    x0 = initial.state if initial is not None and initial.state is not None else zero
    x, history = newton(system, x0, settings)
    return solution_of(problem, layout, system, x, history, 0.0, time.perf_counter() - start)


@dataclass(frozen=True)
class TimeScheme:
    """Backward differencing coefficients: du/dt ~ (a0 u^{n+1} - a1 u^n - a2 u^{n-1}) / dt."""

    a0: float
    a1: float
    a2: float


BDF1 = TimeScheme(1.0, 1.0, 0.0)
BDF2 = TimeScheme(1.5, 2.0, -0.5)


def solve_transient(problem: Problem, dt_s: float, steps: int, scheme: TimeScheme = BDF2,
                    initial: FlowSolution | None = None, settings: SolverSettings = SolverSettings(),
                    callback=None) -> FlowSolution:
    """March the unsteady equations implicitly from ``initial`` (rest if None).

    Boundary values and the source are evaluated at each new time level; the first step of
    BDF2 is taken with BDF1. ``callback(solution)`` is called after every step.
    """
    start = time.perf_counter()
    t = initial.time_s if initial is not None else 0.0
    layout = build_layout(problem.mesh, problem.conditions, t)
    x_now = initial.state if initial is not None else np.zeros(layout.n_unknowns)
    x_old = x_now
    sol = None
    for n in range(steps):
        t += dt_s
        sch = BDF1 if n == 0 else scheme
        layout = build_layout(problem.mesh, problem.conditions, t)
        ops = assemble(layout, problem.fluid, problem.source, t)
        rate = ops.mass_kg * sch.a0 / dt_s
        history_term = ops.mass_kg * (sch.a1 * x_now + sch.a2 * x_old) / dt_s
        system = System(ops, rate, history_term)
        x_new, hist = newton(system, x_now, settings)
        x_old, x_now = x_now, x_new
        sol = solution_of(problem, layout, system, x_now, hist, t, time.perf_counter() - start)
        if callback is not None:
            callback(sol)
    return sol


def solution_of(problem: Problem, layout: Layout, system: System, x: np.ndarray, history,
                time_s: float, wall_s: float) -> FlowSolution:
    """The FlowSolution of the unknowns ``x`` of ``system`` on ``layout``: x unpacked into face
    and cell arrays (pressure nan in solid cells), with the residual ``history``, the time
    ``time_s`` and the wall-clock time ``wall_s`` (s) of the solve."""
    t = time_s
    f = system.E @ x + system.k
    m = problem.mesh
    nz, nr = m.shape
    nzf, nrf = (nz + 1) * nr, nz * (nr + 1)
    p = f[nzf + nrf:].reshape(nz, nr).copy()
    p[~m.active] = np.nan
    return FlowSolution(m, layout, problem.fluid, f[:nzf].reshape(nz + 1, nr).copy(),
                        f[nzf:nzf + nrf].reshape(nz, nr + 1).copy(), p, tuple(history), t,
                        wall_s, x)
