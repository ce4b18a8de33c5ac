"""The orifice's C_d(Re) (flow2d.discharge, flow2d.continuation.sweep_in_flow) and the
quasi-definite LU (flow2d.linear.QuasiDefiniteSolver), against independent references.

References: the creeping hole (Sampson's thin orifice 3 mu Q / a^3 plus Poiseuille, Dagan,
Weinbaum & Pfeffer 1982), the Lichtarowicz, Duggins & Markland (1965) correlation of long
square-edged holes (lumped.passages.discharge_coefficient, quoted for L/d 2-10; the band of
8 % is the issue's, docs/references.md says what is known of the source's scatter), and SuperLU
with partial pivoting (an independent factorisation of the same matrix).
"""
import dataclasses
import json
import math

import numpy as np
import pytest

import flow2d.linear as linear
from flow2d.cases import annulus_case, case_resistance, orifice_case
from flow2d.continuation import SWEEP_REYNOLDS_STEP, sweep_in_flow, sweep_steps
from flow2d.discharge import OrificeGeometry, discharge_coefficient_of, orifice_sweep
from flow2d.discretisation import assemble
from flow2d.errors import CaseError
from flow2d.layout import build_layout
from flow2d.post import flow_rate_m3_s
from flow2d.solver import System
from lumped.passages import (couette_poiseuille_flow_rate, creeping_hole_coefficient,
                             discharge_coefficient)
from validation.cli import main as cli_main

A, MU, RHO = 0.5e-3, 0.031, 890.0
OIL = {"viscosity_Pa_s": MU, "density_kg_m3": RHO}


def _jacobian(case):
    lay = build_layout(case.problem.mesh, case.problem.conditions)
    zero = np.zeros(lay.n_unknowns)
    system = System(assemble(lay, case.problem.fluid), zero, zero)
    return system.jacobian(zero), system.residual(zero)


@pytest.mark.parametrize("flow_rate_m3_s", [1e-10, 1e-6])  # hole Re ~ 4e-3 and ~ 40
def test_quasi_definite_solve_matches_the_partial_pivoting_lu(flow_rate_m3_s):
    jac, r = _jacobian(orifice_case(A, 2 * A, flow_rate_m3_s, cells_per_radius=12, **OIL))
    solver = linear.QuasiDefiniteSolver(jac.tocsc(), linear.saddle_point_split(jac))
    x = solver.solve(-r)
    exact = linear.direct_factorise(jac).solve(-r)
    assert not solver.fell_back
    np.testing.assert_allclose(x, exact, rtol=0, atol=1e-9 * np.abs(exact).max())


def test_the_weakly_convective_jacobian_takes_the_quasi_definite_path():
    jac, _ = _jacobian(orifice_case(A, 2 * A, 1e-10, cells_per_radius=8, **OIL))
    assert isinstance(linear.factorise(jac), linear.QuasiDefiniteSolver)


def test_sweep_steps_are_short_and_end_on_every_flow_asked():
    per_flow = 1.0   # Re = Q here
    steps = sweep_steps([1.0, 10.0, 100.0, 300.0, 1000.0, 2000.0], per_flow)
    for wanted in (1.0, 10.0, 100.0, 300.0, 1000.0, 2000.0):
        assert wanted in steps
    ratios = [b / a for a, b in zip(steps, steps[1:])]
    assert all(r > 1.0 for r in ratios) and max(ratios) <= 10.0 + 1e-12
    assert all(b - a <= SWEEP_REYNOLDS_STEP + 1e-9 for a, b in zip(steps, steps[1:]) if a >= 300)


def test_discharge_coefficient_needs_a_positive_pressure_drop():
    assert discharge_coefficient_of(1e-6, 2.0, 1e-3, 1000.0) == pytest.approx(
        1e-6 / (math.pi * 1e-6 * math.sqrt(2.0 * 2.0 / 1000.0)))
    with pytest.raises(CaseError, match="pressure drop"):
        discharge_coefficient_of(1e-6, 0.0, 1e-3, 1000.0)


@pytest.mark.parametrize("length_over_diameter", [1.0, 2.5])
def test_creeping_discharge_coefficient_matches_sampson_poiseuille_within_2_percent(
        length_over_diameter):
    """C_d = sqrt(Re / (12 pi + 64 L/d)) of the creeping hole at Re = 0.1 (jet-graded mesh)."""
    geometry = OrificeGeometry(A, 2 * length_over_diameter * A, MU, RHO)
    sweep = orifice_sweep(geometry, (0.1,), 16)
    assert sweep.failure is None
    creeping = math.sqrt(0.1 / creeping_hole_coefficient(length_over_diameter))
    assert sweep.discharge_coefficient[0] == pytest.approx(creeping, rel=0.02)


@pytest.mark.slow
@pytest.mark.parametrize("length_over_diameter", [2.0, 5.0])
def test_discharge_coefficient_within_8_percent_of_lichtarowicz_re_100_to_2000(
        length_over_diameter):
    """flow2d's laminar C_d against the correlation of Lichtarowicz, Duggins & Markland (1965)
    from Re 100 to 2000 on the default mesh (16 cells per radius), downstream chamber 40 a."""
    geometry = OrificeGeometry(A, 2 * length_over_diameter * A, MU, RHO)
    reynolds = (1.0, 100.0, 300.0, 1000.0, 2000.0)   # continued from Re 1
    sweep = orifice_sweep(geometry, reynolds, 16, 40 * A)
    assert sweep.failure is None and sweep.reynolds == reynolds
    for re, cd in zip(reynolds[1:], sweep.discharge_coefficient[1:]):
        assert cd == pytest.approx(discharge_coefficient(re, length_over_diameter), rel=0.08)


def test_cli_writes_the_discharge_curve_with_a_gci_per_point(tmp_path, capsys):
    csv_path, png_path = tmp_path / "cd.csv", tmp_path / "cd.png"
    status = cli_main(["orifice", "--radius", "5e-4", "--length", "2e-3", "--reynolds", "0.1,1",
                       "--downstream-length", "5e-3", "--csv", str(csv_path), "--plot",
                       str(png_path), "--json"])
    assert status == 0
    out = json.loads(capsys.readouterr().out)
    assert out["downstream_length_m"] == 5e-3 and out["downstream_length_source"] == "given"
    assert [p["reynolds"] for p in out["points"]] == [0.1, 1.0]
    creeping = math.sqrt(0.1 / creeping_hole_coefficient(2.0))
    first = out["points"][0]
    assert first["discharge_coefficient"] == pytest.approx(creeping, rel=0.02)
    assert 0.0 < first["gci_fine"] < 0.05
    # the extrapolated value lies within its own band of the creeping reference
    assert abs(first["extrapolated_discharge_coefficient"] / creeping - 1.0) < 0.01 + \
        first["gci_fine"]
    rows = csv_path.read_text().splitlines()
    assert rows[0].startswith("reynolds,discharge_coefficient,gci_fine") and len(rows) == 3
    assert png_path.stat().st_size > 0


@pytest.mark.parametrize("argv, words", [
    (["--reynolds", "1,x"], "--reynolds must be comma-separated numbers"),
    (["--reynolds", "10,1"], "reynolds must be increasing"),
    (["--reynolds", "1,1e5"], "above the steady laminar range"),
    (["--flow-rate", "1e-9", "--csv", "x.csv"], "--csv needs --reynolds"),
    (["--reynolds", "1", "--downstream-length", "-1"], "--downstream-length must be a positive"),
])
def test_cli_bad_sweep_input_is_one_error_line(argv, words, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert cli_main(["orifice", "--radius", "5e-4", "--length", "1e-3", *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0]


def _annulus_flow_for(reynolds, ri, ro):
    """Q (m^3/s) at Re = rho V 2 (r_o - r_i) / mu of the gap."""
    return reynolds * MU * math.pi * (ro**2 - ri**2) / (RHO * 2.0 * (ro - ri))


def test_annulus_gap_at_re_2000_keeps_the_exact_developed_flow():
    """With the developed inlet profile and the walls at rest, Poiseuille annulus flow is an
    exact solution of the Navier-Stokes equations at any Re (the convective term vanishes): the
    continuation to Re = 2000 must reproduce its pressure drop between the developed planes."""
    ri, ro, length = 2e-3, 2.5e-3, 100e-3
    case = annulus_case(ri, ro, length, _annulus_flow_for(1.0, ri, ro), **OIL, cells_across=32,
                        cells_along=200)
    flows = [_annulus_flow_for(re, ri, ro) for re in (1.0, 2000.0)]
    points = sweep_in_flow(case.problem, flows, 1.0 / flows[0])
    errors = []
    for flow, point in zip(flows, points):
        res = case_resistance(case, point.solution, "developed_start", "developed_end")
        dz = res.downstream_z_m - res.upstream_z_m
        errors.append(couette_poiseuille_flow_rate(ri, ro, dz, MU, res.dp_Pa, 0.0) / flow - 1.0)
    assert res.reynolds == pytest.approx(2000.0, rel=1e-9)
    assert abs(errors[1]) < 3e-3                 # the mesh's own error (32 cells across)
    assert errors[1] == pytest.approx(errors[0], abs=1e-4)   # and no error from inertia


@pytest.mark.parametrize("wall_speed_m_s", [2.0, -2.0])
def test_annulus_gap_with_a_moving_wall_reaches_re_2000_and_develops_couette_poiseuille(
        wall_speed_m_s):
    """A sliding inner wall (about a third of the mean speed at Re = 2000): the inlet profile
    is the wall-at-rest shape, so the flow develops; over the last tenth of a gap 200 widths
    long it is Couette-Poiseuille flow (Bird, Stewart & Lightfoot), checked through Q(dP)."""
    ri, ro, length = 2e-3, 2.5e-3, 100e-3
    case = annulus_case(ri, ro, length, _annulus_flow_for(1.0, ri, ro), wall_speed_m_s, **OIL,
                        cells_across=32, cells_along=200)
    flows = [_annulus_flow_for(re, ri, ro) for re in (1.0, 100.0, 2000.0)]
    points = sweep_in_flow(case.problem, flows, 1.0 / flows[0])
    solution = points[-1].solution
    zn = solution.mesh.z_nodes_m
    planes = dict(case.planes_z_m, tail_start=float(zn[-21]), tail_end=float(zn[-2]))
    tail = dataclasses.replace(case, planes_z_m=planes)
    res = case_resistance(tail, solution, "tail_start", "tail_end")
    dz = res.downstream_z_m - res.upstream_z_m
    exact_q = couette_poiseuille_flow_rate(ri, ro, dz, MU, res.dp_Pa, wall_speed_m_s)
    assert exact_q == pytest.approx(flows[-1], rel=3e-3)   # 32 cells across: -1.9e-3 at rest


@pytest.mark.slow
@pytest.mark.parametrize("length_over_diameter, cells_per_radius", [(0.5, 16), (2.0, 23)])
def test_the_sweep_reaches_re_2000_and_conserves_the_flow(length_over_diameter,
                                                          cells_per_radius):
    """L/d = 0.5 (outside the correlation's range) on the default mesh and L/d = 2 on refine
    level 1: the continuation reaches Re = 2000 to the residual target, and the converged field
    carries the inlet's Q through the hole and the outlet (continuity, to round-off)."""
    geometry = OrificeGeometry(A, 2 * length_over_diameter * A, MU, RHO)
    case = geometry.case(1.0, cells_per_radius, 40 * A)
    flows = [geometry.flow_rate_m3_s(re) for re in (1.0, 2000.0)]
    points = sweep_in_flow(case.problem, flows, 1.0 / flows[0])
    solution = points[-1].solution
    assert solution.residual_history[-1] <= 1e-10
    for plane in ("hole_mid", "outlet_plane"):
        assert flow_rate_m3_s(solution, case.planes_z_m[plane]) == pytest.approx(flows[-1],
                                                                                 rel=1e-9)
