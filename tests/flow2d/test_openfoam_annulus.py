"""flow2d.openfoam.annulus: the buffer's annulus between chambers as an OpenFOAM wedge case,
against the exact laminar annulus with Couette drag (Bird, Stewart & Lightfoot, sec. 2.4 and
problem 2B.7) and against flow2d on the same meridional mesh.

The tests that run OpenFOAM skip (naming the install command) when it is not installed, and
fail instead when HPBUFFER_REQUIRE_OPENFOAM=1 (CI installs it). Geometry: the buffer's spool
guide r_i = 39.5 mm, a 0.5 mm gap (the bore at maximum compression), the paper's oil.
"""

import numpy as np
import pytest

from flow2d.cases.buffer import (ANNULUS_MAX_CFD_REYNOLDS, PassageGeometry, flow_for_reynolds,
                                 passage_case, solve_passage)
from flow2d.errors import CaseError
from flow2d.openfoam.annulus import (annulus_wedge_case, run_annulus_case,
                                     write_annulus_case)
from flow2d.openfoam.blockmesh import ANNULUS_PATCHES, block_entries
from lumped.passages import annulus_conductance, couette_flow_rate

MU_Pa_s, RHO_kg_m3 = 0.031, 890.0
R_I_m, GAP_m = 0.0395, 0.5e-3


def geometry(length_m: float, wall_speed_m_s: float = 0.0) -> PassageGeometry:
    return PassageGeometry("annulus", 1, length_m, inner_radius_m=R_I_m,
                           outer_radius_m=R_I_m + GAP_m, wall_speed_m_s=wall_speed_m_s)


def run(openfoam, tmp_path, g, reynolds, cells_across, **options):
    q = flow_for_reynolds(g, reynolds, MU_Pa_s, RHO_kg_m3)
    case = annulus_wedge_case(g, q, viscosity_Pa_s=MU_Pa_s, density_kg_m3=RHO_kg_m3,
                              cells_across=cells_across, **options)
    folder = write_annulus_case(case, tmp_path / f"L{g.length_m:g}_u{g.wall_speed_m_s:g}")
    return q, run_annulus_case(case, folder, openfoam)


def test_the_wedge_mesh_is_flow2ds_with_the_annulus_patches():
    # The meridional node lines are flow2d's annulus between chambers (the spool's cells are
    # left out: flow2d blocks them), so the active cell counts agree exactly.
    g = geometry(0.02, 1.0)
    case = annulus_wedge_case(g, 1e-5, viscosity_Pa_s=MU_Pa_s, density_kg_m3=RHO_kg_m3,
                              cells_across=8)
    mesh = passage_case(g, 1e-5, MU_Pa_s, RHO_kg_m3, cells_per_radius=8).problem.mesh
    assert case.mesh.z_nodes_m == tuple(mesh.z_nodes_m)
    assert case.mesh.r_nodes_m == tuple(mesh.r_nodes_m)
    assert case.cells == int(np.count_nonzero(mesh.active))
    text = str(block_entries(case.mesh)["boundary"])
    assert all(name in text for name in ANNULUS_PATCHES)


def test_a_longer_upstream_chamber_keeps_flow2ds_nodes_downstream_of_its_start():
    """``upstream_bore_radii`` moves the inlet upstream (nodes continued with flow2d's growth
    and capped, as the downstream extension); the mesh from flow2d's chamber start on is
    unchanged; a length within flow2d's chamber changes nothing; the inlet profile is a
    choice."""
    g = geometry(0.02)
    base = annulus_wedge_case(g, 1e-5, viscosity_Pa_s=MU_Pa_s, density_kg_m3=RHO_kg_m3,
                              cells_across=8)
    long = annulus_wedge_case(g, 1e-5, viscosity_Pa_s=MU_Pa_s, density_kg_m3=RHO_kg_m3,
                              cells_across=8, upstream_bore_radii=80.0, inlet_profile="plug")
    r_o = R_I_m + GAP_m
    assert long.chamber_length_m == pytest.approx(80.0 * r_o, rel=1e-12)
    assert long.mesh.z_nodes_m[0] == pytest.approx(-80.0 * r_o, rel=1e-12)
    assert long.mesh.z_block_m[0] == long.mesh.z_nodes_m[0]
    assert long.mesh.z_nodes_m[-len(base.mesh.z_nodes_m):] == base.mesh.z_nodes_m
    assert np.all(np.diff(long.mesh.z_nodes_m) > 0.0)
    assert long.inlet_profile.value == "plug" and base.inlet_profile.value == "developed"
    short = annulus_wedge_case(g, 1e-5, viscosity_Pa_s=MU_Pa_s, density_kg_m3=RHO_kg_m3,
                               cells_across=8, upstream_bore_radii=1e-3)
    assert short.mesh == base.mesh and short.chamber_length_m == base.chamber_length_m
    with pytest.raises(CaseError, match="inlet_profile"):
        annulus_wedge_case(g, 1e-5, viscosity_Pa_s=MU_Pa_s, density_kg_m3=RHO_kg_m3,
                           inlet_profile="parabolic")


def test_bad_input_is_one_error_naming_the_parameter():
    with pytest.raises(CaseError, match="flow_rate_m3_s"):
        annulus_wedge_case(geometry(0.02), -1.0, viscosity_Pa_s=MU_Pa_s,
                           density_kg_m3=RHO_kg_m3)
    with pytest.raises(CaseError, match="turbulence"):
        annulus_wedge_case(geometry(0.02), 1e-5, viscosity_Pa_s=MU_Pa_s,
                           density_kg_m3=RHO_kg_m3, turbulence="kEpsilon")
    with pytest.raises(CaseError, match="annulus"):
        annulus_wedge_case(PassageGeometry("spool_holes", 4, 0.03, radius_m=1e-3), 1e-5,
                           viscosity_Pa_s=MU_Pa_s, density_kg_m3=RHO_kg_m3)


@pytest.mark.slow   # four gap runs on 24 cells across: 77 s on this shared machine
def test_the_developed_gradient_is_the_exact_couette_poiseuille_annulus(openfoam, tmp_path):
    """Two gaps, 50 and 100 gap widths long, at Re 1 with the spool moving at 0.5 m/s (it drags
    5.8 times the flow, so ΔP < 0): the difference of their passage drops cancels the ends and
    is the exact developed drop (Q - Q_U) / G over the extra length (BSL 2B.7). Measured: -1.18 %
    on 12 cells across (without the wall's drag), -0.16 % on 24 (this test), second order."""
    speed = 0.5
    drops = []
    for gaps in (50, 100):
        q, result = run(openfoam, tmp_path, geometry(gaps * GAP_m, speed), 1.0, 24)
        assert result.converged
        drops.append(result.dp_passage_Pa)
    extra = 50 * GAP_m
    exact = (q - couette_flow_rate(R_I_m, R_I_m + GAP_m, speed)) / annulus_conductance(
        R_I_m, R_I_m + GAP_m, extra, MU_Pa_s)
    assert exact < 0.0
    assert (drops[1] - drops[0]) / exact == pytest.approx(1.0, abs=0.005)


def test_openfoam_matches_flow2d_on_the_same_mesh_below_flow2ds_reach(openfoam, tmp_path):
    """At gap Re 20 (flow2d's steady solve reaches 27) with the spool moving: the inlet-outlet
    drops of both solvers on the same meridional mesh (8 cells across) within 1 % (the two
    discretisations differ at the re-entrant corners; measured: see the assertion's message)."""
    assert 20.0 < ANNULUS_MAX_CFD_REYNOLDS
    g = geometry(40 * GAP_m, 1.0)
    q, result = run(openfoam, tmp_path, g, 20.0, 8)
    flow2d = solve_passage(g, q, MU_Pa_s, RHO_kg_m3, cells_per_radius=8)
    assert result.converged
    ratio = result.dp_Pa / flow2d.dp_Pa
    assert ratio == pytest.approx(1.0, abs=0.01), f"OpenFOAM / flow2d = {ratio:.5f}"
