"""The stored OpenFOAM RANS study (data/rans_buffer.json): its convergence evidence, and one
stored point re-run (needs OpenFOAM; skipped without it unless HPBUFFER_REQUIRE_OPENFOAM=1)."""
import os

import pytest

import lumped
from flow2d.openfoam import openfoam_available
from lumped.datafile import DATA_DIR
from validation.calibration import rans

STUDY = DATA_DIR / rans.STUDY_FILE
REQUIRE = os.environ.get("HPBUFFER_REQUIRE_OPENFOAM") == "1"


def test_every_stored_point_carries_its_convergence_evidence():
    # Every turbulent point of the tables settled (R's range over the last 10 % of the
    # iterations <= 1e-4) with y+ stated; a laminar point that did not settle is kept, flagged,
    # and left out of the tables; the mesh study's finest level is steady-only and capped, its R
    # range stated (below 2e-3, i.e. C_d to 1e-3, under the 6e-3 change between the levels).
    study = rans.load_study(STUDY)
    assert {p.passage for p in study.points} >= set(rans.STUDY_POINTS)
    for point in study.points + study.mesh_study:
        assert point.method == "simpleFoam" and point.openfoam_version, point.key
        assert set(point.residuals) >= {"p", "Ux"} and point.cells > 0
        assert point.converged == (point.resistance_change <= 1e-4), point.key
        if point.turbulence == "kOmegaSST":
            assert point.y_plus_hole_wall[2] > 0.0 and set(point.residuals) >= {"k", "omega"}
    for point in study.points:
        assert point.converged or point.turbulence == "laminar", point.key
    assert max(p.resistance_change for p in study.mesh_study) < 2e-3


def test_the_mesh_study_has_three_levels_each_changing_c_d_by_less_than_one_percent():
    # The wall-resolved family at levels 0, 1, 2 (cells x2 per level): C_d changes by less than
    # 1 % per level (it does not show an asymptotic range: docs/validation.md gives the numbers).
    study = sorted(rans.load_study(STUDY).mesh_study, key=lambda p: p.refine)
    assert [p.refine for p in study] == list(rans.MESH_STUDY_REFINES)
    assert study[0].cells < study[1].cells < study[2].cells
    cd = [p.discharge_coefficient for p in study]
    for coarse, fine in zip(cd, cd[1:]):
        assert abs(fine - coarse) / fine < 0.01
    assert study[2].y_plus_hole_wall[2] < study[1].y_plus_hole_wall[2] < study[0].y_plus_hole_wall[2]


@pytest.mark.skipif(not (openfoam_available() or REQUIRE),
                    reason="OpenFOAM is not installed (HPBUFFER_REQUIRE_OPENFOAM=1 to require it)")
def test_a_stored_point_rerun_gives_its_stored_value():
    study = rans.load_study(STUDY)
    stored = study.coarsest_mesh_point()
    buffer = lumped.load_buffer(DATA_DIR / "buffer_physical.toml")
    # steady only: simpleFoam stops once R has settled (as the stored run did); no
    # time-averaged fallback, which at Re 3e4 would take ~2e5 pimpleFoam steps should the
    # settling test read the last iterations differently
    again = rans.run_point(buffer, stored.passage, stored.reynolds, stored.refine,
                           steady_only_iterations=rans.STEADY_ONLY_ITERATIONS)
    assert again.cells == stored.cells
    assert again.discharge_coefficient == pytest.approx(stored.discharge_coefficient,
                                                        rel=rans.RERUN_RELATIVE_TOLERANCE)
