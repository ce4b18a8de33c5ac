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


def test_every_stored_point_is_converged_with_its_evidence():
    study = rans.load_study(STUDY)
    assert {p.passage for p in study.points} == set(rans.STUDY_POINTS)
    for point in study.points + study.mesh_study:
        assert point.converged and point.resistance_change <= 1e-4, point.key
        assert point.method == "simpleFoam" and point.openfoam_version
        assert point.y_plus_hole_wall[2] > 0.0 and point.cells > 0
        assert set(point.residuals) >= {"p", "k", "omega"}


def test_the_mesh_study_has_three_levels_and_settles():
    # The change of C_d between the two finest levels is below that between the two coarsest
    # (the sequence converges) and below 1 %.
    study = sorted(rans.load_study(STUDY).mesh_study, key=lambda p: p.refine)
    assert [p.refine for p in study] == list(rans.MESH_STUDY_REFINES)
    cd = [p.discharge_coefficient for p in study]
    assert study[0].cells < study[1].cells < study[2].cells
    assert abs(cd[2] - cd[1]) < abs(cd[1] - cd[0]) or abs(cd[2] - cd[1]) < 1e-3
    assert abs(cd[2] - cd[1]) / cd[2] < 0.01


@pytest.mark.skipif(not (openfoam_available() or REQUIRE),
                    reason="OpenFOAM is not installed (HPBUFFER_REQUIRE_OPENFOAM=1 to require it)")
def test_a_stored_point_rerun_gives_its_stored_value():
    study = rans.load_study(STUDY)
    stored = study.coarsest_mesh_point()
    buffer = lumped.load_buffer(DATA_DIR / "buffer_physical.toml")
    again = rans.run_point(buffer, stored.passage, stored.reynolds, stored.refine)
    assert again.cells == stored.cells
    assert again.discharge_coefficient == pytest.approx(stored.discharge_coefficient,
                                                        rel=rans.RERUN_RELATIVE_TOLERANCE)
