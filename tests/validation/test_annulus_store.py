"""The stored OpenFOAM runs of the annulus along the landing (data/annulus_stroke.json): their
convergence evidence and mesh studies, the ΔP-along-the-stroke annulus rows built from them,
and one stored point re-run (needs OpenFOAM; skipped without it unless
HPBUFFER_REQUIRE_OPENFOAM=1)."""
import math
import os

import pytest

import lumped
from flow2d.openfoam import openfoam_available
from lumped.datafile import DATA_DIR
from lumped.passages import annulus_conductance_kernel, couette_flow_rate_kernel
from validation.calibration.factors import history_row
from validation.checks.stroke import ANNULUS_GATING_AREA_RATIO, annulus_point_checks
from validation.studies import annulus_cfd, stroke

REQUIRE = os.environ.get("HPBUFFER_REQUIRE_OPENFOAM") == "1"
MU_Pa_s, RHO_kg_m3 = 0.031, 890.0


@pytest.fixture(scope="module")
def study():
    return annulus_cfd.load_study()


@pytest.fixture(scope="module")
def landing():
    buffer = lumped.load_buffer(DATA_DIR / "buffer_physical.toml")
    return buffer, lumped.simulate(buffer, v0=buffer.vehicle.landing_speed_m_s)


def test_one_point_per_instant_with_its_provenance_and_settling(study, landing):
    buffer, result = landing
    times = stroke.instants(result.metrics)
    for t in times:
        point = study.point_at(t)
        assert point is not None and point.matches(history_row(result.history, t)), t
    for point in study.points + tuple(p for v in study.mesh_studies.values() for p in v):
        # settled to 1e-4, or (an SST run that drifts on past 8,000 iterations) to 1e-3 and
        # recorded as not converged: the report shows such a point, never gates it
        assert point.converged == (point.resistance_change <= 1e-4), point.key
        assert point.resistance_change < 1e-3, point.key
        assert point.openfoam_version and set(point.residuals) >= {"p", "Ux"}, point.key
        assert point.turbulence == annulus_cfd.regime(point.reynolds).value, point.key
        if point.turbulence == "kOmegaSST":
            assert 0.0 < point.y_plus_moving_wall[2] and set(point.residuals) >= {"k", "omega"}


def test_each_mesh_study_has_three_meshes_and_a_gci(study):
    assert set(study.mesh_studies) == set(annulus_cfd.MESH_STUDIES)
    for name, points in study.mesh_studies.items():
        assert [p.cells_across for p in points] == list(annulus_cfd.MESH_STUDIES[name][1])
        assert points[0].cells < points[1].cells < points[2].cells
        gci = annulus_cfd.mesh_study_gci(points)
        assert math.isfinite(gci.extrapolated) and gci.gci_fine < 0.05, name
        if name == "kOmegaSST":
            y = [p.y_plus_moving_wall[2] for p in points]
            assert y[0] > y[1] > y[2]


def test_the_laminar_narrow_gap_is_the_exact_couette_poiseuille_annulus_plus_its_ends(study):
    """Near the end of the stroke the 0.5 mm gap is 320 gap widths long at Re 83 with the spool
    moving at 2.7 m/s: the laminar mesh study's extrapolated drop lies above the exact developed
    Couette-Poiseuille drop (Q - Q_U) / G (BSL 2B.7; the ends only add losses) by no more than
    the entrance and exit losses of Crane's K_in + K_out = 1.5 plus its GCI. Measured: +1.8 %
    against 1.5 % + 1.0 %."""
    points = study.mesh_studies["laminar"]
    p = points[-1]
    ri, ro, q = p.inner_radius_m, p.outer_radius_m, p.flow_rate_m3_s
    exact = (q - couette_flow_rate_kernel(ri, ro, p.wall_speed_m_s)) / \
        annulus_conductance_kernel(ri, ro, p.length_m, MU_Pa_s)
    area = math.pi * (ro * ro - ri * ri)
    minor = 1.5 * RHO_kg_m3 * q * q / (2.0 * area * area)
    gci = annulus_cfd.mesh_study_gci(points)
    assert gci.in_asymptotic_range()
    assert exact < gci.extrapolated < (exact + minor) * (1.0 + gci.gci_fine)


def test_the_gap_law_gates_only_where_its_minor_losses_apply():
    point = stroke.StrokePoint(0.1, 0.2, "annulus", 1e-3, 60.0, "annulus_laminar", 1.2e5,
                               1.0e5, 1.0e5, 300.0, ANNULUS_GATING_AREA_RATIO / 2)
    assert annulus_point_checks(point)[0].gating and not annulus_point_checks(point)[0].passed
    wide = stroke.StrokePoint(0.01, 0.05, "annulus", 1e-2, 6e3, "annulus_sst", 0.5e5, 1.0e5,
                              1.0e3, 3.0, 0.3)
    check = annulus_point_checks(wide)[0]
    assert not check.gating and "Borda-Carnot" in check.note
    assert not any(c.gating for c in annulus_point_checks(point)[1:])


@pytest.mark.skipif(not (openfoam_available() or REQUIRE),
                    reason="OpenFOAM is not installed (HPBUFFER_REQUIRE_OPENFOAM=1 to require it)")
def test_a_stored_point_rerun_gives_its_stored_value(study, landing):
    buffer, result = landing
    stored = min(study.points, key=lambda p: p.wall_time_s)
    again = annulus_cfd.run_point(buffer, history_row(result.history, stored.time_s),
                                  stored.cells_across, time_s=stored.time_s)
    assert again.cells == stored.cells
    assert again.dp_passage_Pa == pytest.approx(stored.dp_passage_Pa,
                                                rel=annulus_cfd.RERUN_RELATIVE_TOLERANCE)
