"""Newton-Krylov on a frozen factorisation (flow2d.solver.newton_krylov, SteadySequence), the
default of the sweeps in the inlet flow, against independent references: the Jacobian
assembled term by term (System.jacobian) for its fixed-pattern assembly, a freshly assembled
system for the shared operators, and the factorised/chord Newton of each single solve
(SolverSettings(frozen_krylov=False), the algorithm before it) for the converged answer, which
both must reach to the residual target. The creeping and Lichtarowicz checks of
tests/flow2d/test_discharge.py run through it too."""
import numpy as np
import pytest

from flow2d.continuation import (SWEEP_KRYLOV_REYNOLDS_STEP, SWEEP_LINEAR_REYNOLDS,
                                 SWEEP_REYNOLDS_STEP, sweep_in_flow,
                                 sweep_steps, with_inlet_flow)
from flow2d.discharge import OrificeGeometry, orifice_sweep
from flow2d.discretisation import assemble
from flow2d.errors import SolverError
from flow2d.layout import build_layout
from flow2d.solver import SolverSettings, SteadySequence, System

A, MU, RHO = 0.5e-3, 0.031, 890.0
GEOMETRY = OrificeGeometry(A, 4 * A, MU, RHO)   # L/d = 2


def _system(problem):
    lay = build_layout(problem.mesh, problem.conditions)
    zero = np.zeros(lay.n_unknowns)
    return System(assemble(lay, problem.fluid), zero, zero), lay


def test_the_fixed_pattern_jacobian_equals_the_assembled_one_at_a_convective_state():
    """At a converged hole Re 300 field (convection dominant), to round-off."""
    case = GEOMETRY.case(1.0, 8, 20 * A)
    flows = [GEOMETRY.flow_rate_m3_s(re) for re in (1.0, 300.0)]
    state = sweep_in_flow(case.problem, flows, 1.0 / flows[0])[-1].solution.state
    system, _ = _system(with_inlet_flow(case.problem, flows[-1]))
    exact = system.jacobian(state)
    fast = system.pattern_jacobian(state)
    assert abs(fast - exact).max() <= 1e-13 * abs(exact).max()
    assert fast.shape == exact.shape


def test_a_system_with_new_known_values_equals_a_freshly_assembled_one():
    """System.with_known at another inlet flow: the residual of an assembled system there."""
    case = GEOMETRY.case(1.0, 8, 20 * A)
    system, _ = _system(case.problem)
    other = with_inlet_flow(case.problem, GEOMETRY.flow_rate_m3_s(500.0))
    fresh, layout = _system(other)
    shared = system.with_known(layout)
    x = np.random.default_rng(0).standard_normal(layout.n_unknowns) * 1e-2
    r_fresh, r_shared = fresh.residual(x), shared.residual(x)
    np.testing.assert_allclose(r_shared, r_fresh, rtol=0, atol=1e-12 * np.abs(r_fresh).max())
    assert shared.norm(x, r_shared) == pytest.approx(fresh.norm(x, r_fresh), rel=1e-12)


def test_a_layout_with_other_walls_does_not_share_the_operators():
    case = GEOMETRY.case(1.0, 8, 20 * A)
    system, layout = _system(case.problem)
    moved = case.problem.with_condition("hole_wall", type(case.problem.conditions["hole_wall"])(
        speed_z_m_s=0.1))
    assert system.with_known(build_layout(moved.mesh, moved.conditions)) is None
    assert system.with_known(layout) is not None


def _same_answer(length_over_diameter, reynolds, cells_per_radius):
    """Both algorithms converge to the residual target at every point, and their C_d agree to
    far below the effect of that residual (1e-8 relative)."""
    geometry = OrificeGeometry(A, 2 * length_over_diameter * A, MU, RHO)
    krylov = orifice_sweep(geometry, reynolds, cells_per_radius, 20 * A)
    chord = orifice_sweep(geometry, reynolds, cells_per_radius, 20 * A,
                          SolverSettings(frozen_krylov=False))
    assert krylov.failure is None and chord.failure is None
    np.testing.assert_allclose(krylov.discharge_coefficient, chord.discharge_coefficient,
                               rtol=1e-8)
    assert sum(krylov.newton_iterations) < sum(chord.newton_iterations)


def test_the_krylov_sweep_reaches_the_chord_newton_answer_to_re_300():
    """L/d = 2 on 8 cells per radius (both stall near Re 800 on it)."""
    _same_answer(2.0, (1.0, 100.0, 300.0), 8)


@pytest.mark.slow
def test_the_krylov_sweep_reaches_the_chord_newton_answer_to_re_1000():
    """L/d = 2 on 12 cells per radius (both reach Re 1347 and stall at 1400)."""
    _same_answer(2.0, (1.0, 100.0, 1000.0), 12)


@pytest.mark.slow
@pytest.mark.parametrize("length_over_diameter", [0.5, 5.0])
def test_the_krylov_sweep_reaches_the_chord_newton_answer_to_re_2000(length_over_diameter):
    """The default mesh (16 cells per radius); above Re 300 the Krylov sweep takes the long
    steps of SWEEP_KRYLOV_REYNOLDS_STEP (1000 -> 2000 in one)."""
    _same_answer(length_over_diameter, (1.0, 100.0, 1000.0, 2000.0), 16)


def test_the_sequence_converges_below_the_target_and_reuses_its_factorisation():
    case = GEOMETRY.case(1.0, 8, 20 * A)
    sequence = SteadySequence()
    first = sequence.solve(case.problem)
    second = sequence.solve(with_inlet_flow(case.problem, GEOMETRY.flow_rate_m3_s(1.5)), first)
    assert first.residual_history[-1] <= 1e-10 and second.residual_history[-1] <= 1e-10
    assert sequence.factors.factorisations == 1   # Re 1 -> 1.5 on the LU of the first Jacobian


def test_krylov_sweep_steps_above_the_linear_range_are_at_most_its_step():
    steps = sweep_steps([1.0, 300.0, 2000.0], 1.0, SWEEP_KRYLOV_REYNOLDS_STEP)
    assert 2000.0 in steps and 300.0 in steps
    assert all(b - a <= SWEEP_KRYLOV_REYNOLDS_STEP + 1e-9
               for a, b in zip(steps, steps[1:]) if a >= SWEEP_LINEAR_REYNOLDS)
    assert all(b / a <= 3.0 + 1e-12 for a, b in zip(steps, steps[1:]) if a >= 30.0)


def test_a_stalled_long_step_goes_on_in_the_short_steps(monkeypatch):
    """When a long Newton-Krylov step above SWEEP_LINEAR_REYNOLDS stalls (here: made to fail
    from both of its starts), the sweep goes on from the last solution in steps of at most
    SWEEP_REYNOLDS_STEP (split further where one stalls: on 8 cells per radius 500 -> 600
    does) and reaches the same converged answer as the chord Newton's sweep (its C_d to 1e-8,
    as the sweeps without a stall)."""
    reynolds = (1.0, 300.0, 600.0)
    geometry = OrificeGeometry(A, 4 * A, MU, RHO)
    per_flow = 1.0 / geometry.flow_rate_m3_s(1.0)
    attempts, original = [], SteadySequence.solve

    def solve(self, problem, initial=None):
        re = round(problem.conditions["inlet"].flow_rate_m3_s * per_flow, 6)
        if [a for a, _ in attempts].count(600.0) < 2 and re == 600.0:
            attempts.append((re, False))
            raise SolverError("solve stalled at residual 1e-1 (injected)", [1e-1])
        try:
            solution = original(self, problem, initial)
        except SolverError:
            attempts.append((re, False))
            raise
        attempts.append((re, True))
        return solution

    monkeypatch.setattr(SteadySequence, "solve", solve)
    krylov = orifice_sweep(geometry, reynolds, 8, 20 * A)
    monkeypatch.setattr(SteadySequence, "solve", original)
    chord = orifice_sweep(geometry, reynolds, 8, 20 * A, SolverSettings(frozen_krylov=False))
    assert krylov.failure is None and chord.failure is None
    after = attempts[attempts.index((300.0, True)) + 1:]
    assert after[:3] == [(600.0, False), (600.0, False), (300.0 + SWEEP_REYNOLDS_STEP, True)]
    solved = [300.0] + [re for re, ok in after if ok]
    assert solved[-1] == 600.0
    assert all(b - a <= SWEEP_REYNOLDS_STEP + 1e-9 for a, b in zip(solved, solved[1:]))
    np.testing.assert_allclose(krylov.discharge_coefficient, chord.discharge_coefficient,
                               rtol=1e-8)
