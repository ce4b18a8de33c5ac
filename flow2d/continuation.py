"""Starting a steady solve where Newton from rest does not converge: continuation in the inlet
flow, and creeping (Stokes) starts.

- ``reynolds_ladder``: the continuation steps 1, 3, 9, ... up to a target Reynolds number.
- ``continue_in_flow``: the steady solution at an inlet flow Q reached through fractions of it
  (one per step of the ladder), each solve starting from the last; a step whose Newton solve
  stalls is split at the geometric mean of the last flow reached and its own.
- ``creeping_start``: the creeping field of a flow Q, solved at a small fraction of Q (where the
  convective terms are negligible) and scaled up: Stokes flow is linear in Q.
- ``sweep_in_flow``: the steady solutions at an increasing list of inlet flows (a C_d(Re)
  curve), each Newton solve started from a secant predictor through the two solutions before
  it (else from the last one); steps longer than MAX_SWEEP_STEP_RATIO (or that stall) are split.

The problem's inlet is the boundary named ``inlet`` carrying a steady ``flow2d.boundary.Inlet``.
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass

from flow2d.boundary import Inlet
from flow2d.errors import CaseError, SolverError
from flow2d.solver import (FlowSolution, Problem, SolverSettings, SteadySequence, scaled_solution,
                           solve_steady)

CONTINUATION_FACTOR = 3.0
# Longest step of a sweep, as a ratio of flows: MAX_SWEEP_STEP_RATIO below Re =
# SWEEP_INERTIAL_REYNOLDS, CONTINUATION_FACTOR above it; above SWEEP_LINEAR_REYNOLDS the steps
# are at most SWEEP_REYNOLDS_STEP in Re (orifice L/d = 2, 20 cells per radius: 1000 -> 1250
# converges from the secant predictor in 10 Newton steps, 1250 -> 1500 stalls).
MAX_SWEEP_STEP_RATIO = 10.0
SWEEP_INERTIAL_REYNOLDS = 30.0
SWEEP_LINEAR_REYNOLDS = 300.0
SWEEP_REYNOLDS_STEP = 200.0
# ... and with Newton-Krylov on a frozen factorisation (``SolverSettings.frozen_krylov``), which
# does not stall there (1000 -> 2000 in one step: 6 Newton steps, L/d = 2, 16 cells per radius),
# SWEEP_KRYLOV_REYNOLDS_STEP.
SWEEP_KRYLOV_REYNOLDS_STEP = 1000.0
# Times a stalled continuation step may be split at its geometric mean.
CONTINUATION_SPLITS = 6
INLET = "inlet"


def reynolds_ladder(reynolds: float, factor: float = CONTINUATION_FACTOR) -> tuple[float, ...]:
    """Continuation steps 1, factor, factor^2, ... below ``reynolds``, then ``reynolds`` itself."""
    steps, re = [], 1.0
    while re < reynolds:
        steps.append(re)
        re *= factor
    return tuple(steps) + (float(reynolds),)


def with_inlet_flow(problem: Problem, flow_rate_m3_s: float) -> Problem:
    """``problem`` with the flow rate of its ``inlet`` (a steady ``Inlet``) replaced, m^3/s."""
    inlet = problem.conditions.get(INLET)
    if not isinstance(inlet, Inlet):
        raise CaseError(f"continuation needs a steady Inlet named {INLET!r}, got {inlet!r}")
    return problem.with_condition(INLET, dataclasses.replace(inlet, flow_rate_m3_s=flow_rate_m3_s))


def continue_in_flow(problem: Problem, flow_rate_m3_s: float, reynolds: float,
                     settings: SolverSettings = SolverSettings(),
                     splits: int = CONTINUATION_SPLITS) -> FlowSolution:
    """Steady solution at ``flow_rate_m3_s`` by continuation in the inlet flow.

    Parameters
    ----------
    problem : Problem
        Its ``inlet`` is a steady Inlet (its own flow rate is replaced).
    flow_rate_m3_s : float
        The inlet flow to reach, m^3/s.
    reynolds : float
        The Reynolds number at that flow (of whatever passage sets the difficulty): the solves
        run at the fractions re / reynolds of the flow for re in ``reynolds_ladder(reynolds)``.
    settings : SolverSettings
        Newton settings of each solve.
    splits : int
        Times a stalled step may be split at the geometric mean of the last fraction reached
        and its own.

    Raises
    ------
    SolverError
        The continuation stalls even with split steps, naming the flow asked and the flow
        reached.
    """
    targets = [re / reynolds for re in reynolds_ladder(reynolds)]
    solution, reached, split = None, 0.0, 0
    while targets:
        fraction = targets[0]
        try:
            solution = solve_steady(with_inlet_flow(problem, fraction * flow_rate_m3_s),
                                    settings, initial=solution)
        except SolverError as error:
            split += 1
            if reached == 0.0 or split > splits:
                raise SolverError(f"the continuation in the inlet flow stalls at Q = "
                                  f"{fraction * flow_rate_m3_s:.4g} m3/s (reached "
                                  f"{reached * flow_rate_m3_s:.4g} m3/s; {error})",
                                  error.residual_history) from None
            targets.insert(0, math.sqrt(reached * fraction))
            continue
        reached = targets.pop(0)
    return solution


def creeping_start(problem: Problem, flow_rate_m3_s: float, fraction: float,
                   settings: SolverSettings = SolverSettings(),
                   time_s: float | None = None) -> FlowSolution:
    """The creeping (Stokes) field of ``flow_rate_m3_s``: solved at ``fraction`` of it and
    scaled by ``flow_rate_m3_s / (fraction flow_rate_m3_s)``.

    Parameters
    ----------
    problem : Problem
        Its ``inlet`` is a steady Inlet; the walls as the start should have them.
    flow_rate_m3_s : float
        Flow of the field returned, m^3/s.
    fraction : float
        Fraction of it solved (0 < fraction <= 1; small enough that Re ~ fraction Re is
        creeping).
    settings : SolverSettings
        Newton settings of the small solve.
    time_s : float, optional
        Time (s) the returned field is labelled with.
    """
    if not 0.0 < fraction <= 1.0:
        raise CaseError(f"fraction must lie in (0, 1], got {fraction!r}")
    small = fraction * flow_rate_m3_s
    solution = solve_steady(with_inlet_flow(problem, small), settings)
    return scaled_solution(solution, flow_rate_m3_s / small, time_s)


@dataclass(frozen=True, eq=False)
class SweepPoint:
    """One converged point of :func:`sweep_in_flow`.

    Attributes
    ----------
    flow_rate_m3_s : float
        The inlet flow, m^3/s.
    solution : FlowSolution
    steps : int
        Continuation solves it took (1, or more where the step to it was split).
    newton_iterations : int
        Newton residual evaluations of those solves, all together.
    wall_s : float
        Wall-clock time of those solves, s.
    """

    flow_rate_m3_s: float
    solution: FlowSolution
    steps: int
    newton_iterations: int
    wall_s: float


def sweep_steps(flows_m3_s, reynolds_per_flow: float,
                reynolds_step: float = SWEEP_REYNOLDS_STEP) -> list[float]:
    """The flows a sweep solves to reach each of ``flows_m3_s`` (increasing, m^3/s): the flows
    themselves and, between two of them, intermediate flows so that no step is longer than
    MAX_SWEEP_STEP_RATIO (CONTINUATION_FACTOR above SWEEP_INERTIAL_REYNOLDS) nor, above
    SWEEP_LINEAR_REYNOLDS, longer than ``reynolds_step`` in Re
    (``reynolds_per_flow``: Re per m^3/s of the passage that sets the difficulty)."""
    out, last = [], 0.0
    for flow in flows_m3_s:
        while last > 0.0:
            re_last = last * reynolds_per_flow
            step = (reynolds_step / reynolds_per_flow if re_last >= SWEEP_LINEAR_REYNOLDS
                    else math.inf)
            ratio = (MAX_SWEEP_STEP_RATIO if re_last < SWEEP_INERTIAL_REYNOLDS
                     else CONTINUATION_FACTOR)
            nxt = min(last * ratio, last + step)
            if nxt >= flow * (1.0 - 1e-12):
                break
            out.append(nxt)
            last = nxt
        out.append(float(flow))
        last = float(flow)
    return out


def sweep_in_flow(problem: Problem, flows_m3_s, reynolds_per_flow: float,
                  settings: SolverSettings = SolverSettings(),
                  splits: int = CONTINUATION_SPLITS, on_point=None) -> list[SweepPoint]:
    """Steady solutions at the increasing inlet flows ``flows_m3_s`` (m^3/s) by continuation.

    Each solve starts from the secant predictor x1 + (q - q1) / (q1 - q0) (x1 - x0) through the
    two flows solved last (from the last solution when there is one, from rest at first); if
    Newton stalls from the predictor it is restarted from the last solution, and if that stalls
    too the step is split at the geometric mean (at most ``splits`` times per point).
    Intermediate flows (:func:`sweep_steps`) keep every step short: above
    SWEEP_LINEAR_REYNOLDS at most SWEEP_KRYLOV_REYNOLDS_STEP in Re with
    ``settings.frozen_krylov`` (Newton-Krylov on a frozen factorisation,
    ``flow2d.solver.SteadySequence``) until a step stalls, SWEEP_REYNOLDS_STEP from then on and
    without it (the factorised/chord Newton of each single solve).

    Parameters
    ----------
    problem : Problem
        Its ``inlet`` is a steady Inlet (its flow rate is replaced).
    flows_m3_s : sequence of float
        Increasing positive flows, m^3/s.
    reynolds_per_flow : float
        Reynolds number per unit flow (s/m^3) of the passage that sets the difficulty.
    settings : SolverSettings
    splits : int
    on_point : callable, optional
        Called with each SweepPoint as it converges.

    Raises
    ------
    SolverError
        A point that does not converge even with split steps, naming its flow and the flow
        reached; the points before it are in ``error.points``.
    """
    flows = [float(q) for q in flows_m3_s]
    if not flows or any(q <= 0.0 for q in flows) or any(b <= a for a, b in zip(flows, flows[1:])):
        raise CaseError(f"sweep flows must be positive and increasing, got {flows_m3_s!r}")
    wanted = set(flows)
    sequence = SteadySequence(settings)
    reynolds_step = SWEEP_KRYLOV_REYNOLDS_STEP if settings.frozen_krylov else SWEEP_REYNOLDS_STEP
    pending = sweep_steps(flows, reynolds_per_flow, reynolds_step)
    solved: list[tuple[float, FlowSolution]] = []
    points: list[SweepPoint] = []
    steps, iterations, wall, split = 0, 0, 0.0, 0
    while pending:
        flow = pending[0]
        target = with_inlet_flow(problem, flow)
        solution, used = _solve_from_predictor(target, flow, solved, sequence)
        steps += 1
        iterations += used[0]
        wall += used[1]
        if (solution is None and solved and reynolds_step > SWEEP_REYNOLDS_STEP
                and solved[-1][0] * reynolds_per_flow >= SWEEP_LINEAR_REYNOLDS):
            reynolds_step = SWEEP_REYNOLDS_STEP   # the short steps from here on
            remaining = [q for q in pending if q in wanted]
            pending = sweep_steps([solved[-1][0]] + remaining, reynolds_per_flow,
                                  reynolds_step)[1:]
            continue
        if solution is None:
            split += 1
            if not solved or split > splits:
                error = SolverError(
                    f"the sweep in the inlet flow stalls at Q = {flow:.4g} m3/s (Re = "
                    f"{flow * reynolds_per_flow:.4g}; reached Q = "
                    f"{solved[-1][0] if solved else 0.0:.4g} m3/s)", used[2])
                error.points = points
                raise error
            pending.insert(0, math.sqrt(solved[-1][0] * flow))
            continue
        pending.pop(0)
        solved.append((flow, solution))
        if flow in wanted:
            point = SweepPoint(flow, solution, steps, iterations, wall)
            points.append(point)
            if on_point is not None:
                on_point(point)
            steps, iterations, wall, split = 0, 0, 0.0, 0
    return points


def _solve_from_predictor(problem: Problem, flow: float, solved, sequence: SteadySequence):
    """(solution or None, (residual evaluations, wall s, last residual history)): Newton
    (``sequence.solve``) from the secant predictor, then from the last solution, then (first
    point) from rest."""
    starts = []
    if len(solved) >= 2:
        (q0, s0), (q1, s1) = solved[-2], solved[-1]
        starts.append(dataclasses.replace(
            s1, state=s1.state + (flow - q1) / (q1 - q0) * (s1.state - s0.state)))
    starts.append(solved[-1][1] if solved else None)
    evaluations, history = 0, []
    started = time.perf_counter()
    for start in starts:
        try:
            solution = sequence.solve(problem, start)
        except SolverError as error:
            evaluations += len(error.residual_history)
            history = error.residual_history
            continue
        return solution, (evaluations + len(solution.residual_history),
                          time.perf_counter() - started, solution.residual_history)
    return None, (evaluations, time.perf_counter() - started, history)
