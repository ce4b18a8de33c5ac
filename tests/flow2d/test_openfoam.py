"""flow2d.openfoam: the OpenFOAM wedge case of the orifice against flow2d and Sampson + Poiseuille.

The tests that run OpenFOAM skip (naming the install command) when it is not installed, and
fail instead when HPBUFFER_REQUIRE_OPENFOAM=1 (CI installs it). Meshes: flow2d's orifice mesh
at 8, 11, 16 and 23 cells per hole radius (696, 1,256, 2,452 and 5,010 cells), the same node
lines in both solvers (the wedge is one cell thick); L/a = 2, a = 0.5 mm, chambers 10 a, the
paper's oil.
"""
import csv
import json
import math
import re

import numpy as np
import pytest

from flow2d.cases import orifice_case, run
from flow2d.discharge import OrificeGeometry, orifice_sweep
from flow2d.errors import CaseError
from flow2d.openfoam import (INSTALL_COMMAND, MeshFamily, OpenFOAMError, SolveMethod, Turbulence,
                             find_openfoam,
                             flow_rate_for_hole_reynolds, orifice_wedge_case, read_case,
                             run_case, write_case)
from flow2d.openfoam import environment
from flow2d.openfoam.blockmesh import PATCHES, grading_sections
from flow2d.openfoam.dictionaries import inlet_face_velocities_m_s
from flow2d.openfoam.foamfile import foam_value
from flow2d.openfoam.reader import steady_change, time_average
from flow2d.convergence import cell_size_m, grid_convergence_index
from lumped.passages import discharge_coefficient, hagen_poiseuille_resistance, hole_reynolds
from validation.cli import main as cli_main
from validation.commands.openfoam import MESH_FAMILIES, TURBULENCE_MODELS
from validation.references.formulas import sampson_poiseuille_resistance

RADIUS_m = 0.5e-3
LENGTH_m = 2.0 * RADIUS_m
MU_Pa_s, RHO_kg_m3 = 0.031, 890.0
STUDY_CELLS_PER_RADIUS = (11, 16, 23)  # refinement ratios 1.45, 1.44 in h = (A / N)^(1/2)
MATCHED_CELLS_PER_RADIUS = 16


def flow_rate_for(reynolds: float) -> float:
    return flow_rate_for_hole_reynolds(reynolds, RADIUS_m, MU_Pa_s, RHO_kg_m3)


def wedge(reynolds: float, cells_per_radius: int, **options):
    return orifice_wedge_case(RADIUS_m, LENGTH_m, flow_rate_for(reynolds),
                              viscosity_Pa_s=MU_Pa_s, density_kg_m3=RHO_kg_m3,
                              cells_per_radius=cells_per_radius, **options)


@pytest.fixture(scope="module")
def study(openfoam, tmp_path_factory):
    """OpenFOAM and flow2d resistances at Re 0.05 and 50 on the study's meshes (cached)."""
    runs = {}

    def solve(reynolds: float, cells_per_radius: int):
        key = (reynolds, cells_per_radius)
        if key not in runs:
            folder = tmp_path_factory.mktemp(f"re{reynolds}_n{cells_per_radius}")
            foam = run_case(write_case(wedge(reynolds, cells_per_radius), folder))
            _, flow2d = run(orifice_case(RADIUS_m, LENGTH_m, flow_rate_for(reynolds),
                                         viscosity_Pa_s=MU_Pa_s, density_kg_m3=RHO_kg_m3,
                                         cells_per_radius=cells_per_radius))
            runs[key] = (foam, flow2d)
        return runs[key]
    return solve


def chambers_resistance(case) -> float:
    """The two chambers' fully developed (Hagen-Poiseuille) losses, Pa s/m^3."""
    return 2.0 * hagen_poiseuille_resistance(2.0 * case.chamber_radius_m, case.chamber_length_m,
                                             case.viscosity_Pa_s)


def extrapolated(cells, resistances):
    """Roache's GCI (Celik et al. 2008) from three meshes given coarse to fine."""
    h = [cell_size_m(1.0, n) for n in cells][::-1]
    return grid_convergence_index(h, list(resistances)[::-1])


# --- the case writer (no OpenFOAM needed) ----------------------------------------------------

def test_grading_sections_reproduce_the_node_lines_with_blockmesh_division():
    """blockMesh divides a section of n cells and expansion E geometrically,
    sizes proportional to E^(i/(n-1)); rebuilding the nodes that way gives flow2d's back."""
    mesh = wedge(50.0, 16).mesh
    for name in ("upstream_core", "upstream_outer", "hole", "downstream_outer"):
        for nodes in mesh.block_nodes(name):
            rebuilt = [nodes[0]]
            for length, cells, ratio in grading_sections(nodes):
                sizes = ratio ** (np.arange(cells) / max(cells - 1, 1))
                rebuilt += list(rebuilt[-1] + length * np.cumsum(sizes) / sizes.sum())
            assert np.allclose(rebuilt, nodes, rtol=0.0, atol=1e-12 * abs(nodes).max())
    assert len(grading_sections(mesh.block_nodes("upstream_outer")[1])) == 1  # geometric


def test_inlet_faces_carry_q_exactly_with_the_developed_profile():
    case = wedge(50.0, 11)
    r = np.array([x for x in case.mesh.r_nodes_m if x <= case.chamber_radius_m])
    u = np.array(inlet_face_velocities_m_s(case))
    flux = np.sum(u * math.pi * np.diff(r**2))
    assert flux == pytest.approx(case.flow_rate_m3_s, rel=1e-13)
    centre = 0.5 * (r[1:] + r[:-1])
    parabola = 2.0 * case.inlet_velocity_m_s * (1.0 - (centre / case.chamber_radius_m) ** 2)
    assert np.abs(u - parabola).max() < 0.01 * case.inlet_velocity_m_s * 2.0


def test_the_written_case_reads_back_and_names_every_patch(tmp_path):
    case = wedge(50.0, 8, turbulence="kOmegaSST")
    write_case(case, tmp_path)
    assert read_case(tmp_path) == case
    for field in ("U", "p", "k", "omega", "nut"):
        text = (tmp_path / "0" / field).read_text()
        assert all(re.search(rf"^    {name}$", text, re.MULTILINE) for name in PATCHES), field
    assert "kOmegaSST" in (tmp_path / "constant" / "turbulenceProperties").read_text()
    assert "omegaWallFunction" in (tmp_path / "0" / "omega").read_text()


@pytest.mark.parametrize("options, parameter", [
    ({"turbulence": "kEpsilon"}, "turbulence"), ({"wedge_angle_deg": 45.0}, "wedge_angle_deg"),
    ({"max_iterations": 0}, "max_iterations"), ({"resistance_tolerance": 0.0},
                                                 "resistance_tolerance"),
    ({"chamber_radius_m": 0.4e-3}, "chamber_radius_m"),
    ({"inlet_profile": "parabolic"}, "inlet_profile")])
def test_bad_case_parameters_are_one_error_naming_the_parameter(options, parameter):
    with pytest.raises(CaseError, match=parameter):
        wedge(50.0, 8, **options)


def test_flow_rate_gives_the_hole_reynolds_number_of_lumped():
    for reynolds in (0.05, 50.0, 1e4):
        q = flow_rate_for(reynolds)
        assert hole_reynolds(q, 2.0 * RADIUS_m, RHO_kg_m3, MU_Pa_s) == pytest.approx(reynolds,
                                                                                    rel=1e-14)


def test_a_non_finite_dictionary_value_is_refused():
    with pytest.raises(CaseError, match="finite"):
        foam_value(float("nan"))


def test_missing_openfoam_is_one_error_naming_the_install_command(monkeypatch, tmp_path):
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.setattr(environment, "KNOWN_BIN_DIRS", (str(tmp_path),))
    with pytest.raises(OpenFOAMError, match=re.escape(INSTALL_COMMAND)):
        find_openfoam()


def test_convergence_measures_on_known_histories():
    steady = 1.0 + np.exp(-np.arange(1000) / 50.0)   # last 100 iterations: e^-18 (1 - e^-2)
    assert steady_change(steady) == pytest.approx(np.exp(-999 / 50.0) * (np.exp(99 / 50.0) - 1),
                                                  rel=1e-9)
    assert steady_change(steady[:99]) == math.inf
    t = np.linspace(0.0, 8.0, 80001)                  # four periods in the averaging window
    mean, change = time_average(t, 3.0 + np.sin(2.0 * math.pi * t))
    assert mean == pytest.approx(3.0, abs=1e-8) and change < 1e-8


# --- OpenFOAM runs ---------------------------------------------------------------------------

@pytest.mark.slow   # runs OpenFOAM
def test_mesh_is_flow2ds_and_passes_checkmesh(openfoam, study):
    foam, flow2d = study(50.0, MATCHED_CELLS_PER_RADIUS)
    assert foam.cells == flow2d.cells == 2452
    folder = foam.case_dir
    assert "Mesh OK." in open(f"{folder}/log.checkMesh").read()
    points = _polymesh_points(f"{folder}/constant/polyMesh/points")
    case = read_case(folder)
    z = np.unique(np.round(points[:, 0], 15))
    r = np.unique(np.round(np.hypot(points[:, 1], points[:, 2]), 15))
    assert np.allclose(z, case.mesh.z_nodes_m, atol=1e-15)
    assert np.allclose(r, case.mesh.r_nodes_m, atol=1e-15)


def _polymesh_points(path) -> np.ndarray:
    text = open(path).read()
    body = text[text.index("(", text.index("\n//")):]
    return np.array(re.findall(r"\(([-+\deE.]+) ([-+\deE.]+) ([-+\deE.]+)\)", body), dtype=float)


@pytest.mark.slow   # runs OpenFOAM
def test_matched_mesh_resistance_within_1p5_percent_of_flow2d_at_re_50(study):
    foam, flow2d = study(50.0, MATCHED_CELLS_PER_RADIUS)
    assert foam.converged and foam.method is SolveMethod.STEADY
    assert foam.reynolds == pytest.approx(50.0, rel=1e-6)
    assert foam.flow_rate_m3_s == pytest.approx(flow_rate_for(50.0), rel=1e-6)
    assert foam.resistance_Pa_s_per_m3 == pytest.approx(flow2d.resistance_Pa_s_per_m3, rel=0.015)
    assert foam.discharge_coefficient == pytest.approx(
        flow_rate_for(50.0) / (math.pi * RADIUS_m**2 * math.sqrt(2.0 * foam.dp_Pa / RHO_kg_m3)))


@pytest.mark.slow
def test_extrapolated_resistances_agree_within_their_gcis_at_re_50(study):
    runs = [study(50.0, n) for n in STUDY_CELLS_PER_RADIUS]
    cells = [f.cells for _, f in runs]
    foam = extrapolated(cells, [o.resistance_Pa_s_per_m3 for o, _ in runs])
    ours = extrapolated(cells, [f.resistance_Pa_s_per_m3 for _, f in runs])
    band = foam.gci_fine * foam.extrapolated + ours.gci_fine * ours.extrapolated
    assert abs(foam.extrapolated - ours.extrapolated) <= band
    assert foam.in_asymptotic_range() and ours.in_asymptotic_range()


@pytest.mark.slow
def test_creeping_orifice_matches_sampson_poiseuille_within_2_percent(study):
    runs = [study(0.05, n) for n in STUDY_CELLS_PER_RADIUS]
    case = read_case(runs[-1][0].case_dir)
    reference = sampson_poiseuille_resistance(RADIUS_m, LENGTH_m, MU_Pa_s)
    gci = extrapolated([f.cells for _, f in runs], [o.resistance_Pa_s_per_m3 for o, _ in runs])
    assert gci.extrapolated - chambers_resistance(case) == pytest.approx(reference, rel=0.02)
    assert gci.gci_fine < 0.02 and gci.in_asymptotic_range()
    finest = runs[-1][0].resistance_Pa_s_per_m3 - chambers_resistance(case)
    assert finest == pytest.approx(reference, rel=0.02)
    assert runs[-1][0].resistance_Pa_s_per_m3 == pytest.approx(
        runs[-1][1].resistance_Pa_s_per_m3, rel=0.015)


@pytest.mark.slow   # runs OpenFOAM
def test_an_unsettled_steady_solve_is_time_averaged_with_pimplefoam(openfoam, study, tmp_path):
    steady, _ = study(50.0, 8)
    averaged = run_case(write_case(wedge(50.0, 8, max_iterations=60), tmp_path))
    assert averaged.method is SolveMethod.TIME_AVERAGED and averaged.converged
    assert averaged.iterations > 60
    assert averaged.resistance_Pa_s_per_m3 == pytest.approx(steady.resistance_Pa_s_per_m3,
                                                            rel=1e-3)


@pytest.mark.slow   # runs OpenFOAM
def test_a_failing_step_names_the_application_and_its_log(openfoam, tmp_path):
    write_case(wedge(50.0, 8), tmp_path)
    (tmp_path / "system" / "blockMeshDict").write_text("FoamFile {}\n")
    with pytest.raises(OpenFOAMError, match=r"blockMesh failed .*log\.blockMesh"):
        run_case(tmp_path)



FREE_JET_CONTRACTION = math.pi / (math.pi + 2.0)  # Kirchhoff's free-streamline C_c, 0.611
TURBULENT_LEVELS = (0, 1, 2)   # wall-resolved: 2,322 / 4,656 / 9,288 cells
TURBULENT_TOLERANCE = 2e-3     # SIMPLE with SST keeps a limit cycle of about 1.5e-3 in R


@pytest.mark.slow
def test_k_omega_sst_mesh_study_at_re_1e4_against_lichtarowicz(openfoam, tmp_path):
    """Wall-resolved meshes (first cell a / (75 sqrt(2)^level)): C_d converges (GCI) to a value
    that lies, with its GCI band, between the free jet's contraction and the correlation's
    reattached long-orifice value. Measured: 0.7155, 0.7273, 0.7343 (hole-wall y+ mean 1.9,
    1.3, 0.9, max 3.9, 3.1, 2.5); extrapolated 0.745 (p = 1.46, GCI 1.8 %), 8.8 % below
    Lichtarowicz's 0.817; levels 1-3 give 0.740 (GCI 0.5 %) (docs/openfoam.md)."""
    results = [run_case(write_case(wedge(1e4, None, refine=level, turbulence="kOmegaSST",
                                         mesh_family="wall_resolved",
                                         resistance_tolerance=TURBULENT_TOLERANCE),
                                   tmp_path / f"level{level}")) for level in TURBULENT_LEVELS]
    assert all(r.converged and r.method is SolveMethod.STEADY for r in results)
    assert results[-1].y_plus["hole_wall"][2] < 1.0 and results[-1].y_plus["hole_wall"][1] < 3.0
    gci = extrapolated([r.cells for r in results], [r.discharge_coefficient for r in results])
    assert gci.in_asymptotic_range()
    reference = discharge_coefficient(1e4, LENGTH_m / (2.0 * RADIUS_m))  # Lichtarowicz et al.
    band = gci.gci_fine * gci.extrapolated
    assert FREE_JET_CONTRACTION < gci.extrapolated - band < gci.extrapolated + band < reference

# --- the command -----------------------------------------------------------------------------

def test_command_choices_are_the_case_options():
    assert TURBULENCE_MODELS == tuple(t.value for t in Turbulence)
    assert MESH_FAMILIES == tuple(m.value for m in MeshFamily)


def test_command_writes_one_case_per_reynolds_number_without_openfoam(tmp_path, capsys):
    out = tmp_path / "cases"
    status = cli_main(["openfoam", "--radius", "5e-4", "--length", "1e-3", "--reynolds", "50,5",
                       "0.5", "--out", str(out), "--json"])
    assert status == 0
    printed = json.loads(capsys.readouterr().out)
    assert sorted(printed["cases"]) == ["re_0p5", "re_5", "re_50"]
    for name, reynolds in (("re_0p5", 0.5), ("re_5", 5.0), ("re_50", 50.0)):
        case = read_case(out / name)
        assert hole_reynolds(case.flow_rate_m3_s, 2.0 * case.radius_m, case.density_kg_m3,
                             case.viscosity_Pa_s) == pytest.approx(reynolds, rel=1e-12)
        assert case.cells == orifice_case(
            5e-4, 1e-3, case.flow_rate_m3_s, viscosity_Pa_s=case.viscosity_Pa_s,
            density_kg_m3=case.density_kg_m3).problem.mesh.cell_count


@pytest.mark.parametrize("options, message", [
    (["--radius=-5e-4"], "--radius must be a positive number"),
    (["--radius", "5e-4", "--chamber-radius", "4e-4"], "--chamber-radius"),
    (["--radius", "5e-4", "--refine", "-1"], "--refine")])
def test_command_bad_option_is_one_error_naming_it(options, message, tmp_path, capsys):
    status = cli_main(["openfoam", *options, "--length", "1e-3", "--reynolds", "50",
                       "--out", str(tmp_path / "cases")])
    assert status == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "cases").exists()


@pytest.mark.slow   # runs OpenFOAM
def test_command_runs_and_reports_the_resistance_and_its_evidence(openfoam, study, tmp_path):
    out = tmp_path / "cases"
    assert cli_main(["openfoam", "--radius", str(RADIUS_m), "--length", str(LENGTH_m),
                     "--viscosity", str(MU_Pa_s), "--density", str(RHO_kg_m3), "--reynolds",
                     "50", "--out", str(out), "--run"]) == 0
    rows = list(csv.DictReader(open(out / "results.csv")))
    foam, _ = study(50.0, MATCHED_CELLS_PER_RADIUS)
    assert [r["case"] for r in rows] == ["re_50"] and rows[0]["converged"] == "True"
    assert float(rows[0]["resistance_Pa_s_per_m3"]) == pytest.approx(
        foam.resistance_Pa_s_per_m3, rel=2e-4)  # the same case, stopped within the tolerance
    assert json.loads((out / "results.json").read_text())["results"][0]["method"] == "simpleFoam"
    assert (out / "re_50" / "log.simpleFoam").is_file()


@pytest.mark.slow   # runs OpenFOAM
def test_discharge_coefficient_at_re_100_matches_openfoam_on_the_matched_jet_mesh(openfoam,
                                                                                   tmp_path):
    """Point 2 of the C_d(Re) product against independent laminar CFD: L/d = 2, Re = 100, the
    jet-graded mesh of ``hpbuffer orifice --reynolds`` (16 cells per radius) for both; C_d by
    flow2d's continuation sweep (flow2d.discharge) and by simpleFoam within 1.5 %."""
    length = 4.0 * RADIUS_m
    case = orifice_wedge_case(RADIUS_m, length, flow_rate_for(100.0), viscosity_Pa_s=MU_Pa_s,
                              density_kg_m3=RHO_kg_m3, cells_per_radius=16, jet_grading=True)
    foam = run_case(write_case(case, tmp_path))
    sweep = orifice_sweep(OrificeGeometry(RADIUS_m, length, MU_Pa_s, RHO_kg_m3), (1.0, 100.0), 16)
    assert foam.converged and foam.cells == sweep.cells
    assert foam.reynolds == pytest.approx(100.0, rel=1e-6)
    assert foam.discharge_coefficient == pytest.approx(sweep.discharge_coefficient[-1], rel=0.015)
