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
from validation.checks.stroke import (ANNULUS_GATING_AREA_RATIO, INLET_SPREAD_MAX,
                                      annulus_point_checks)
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


def sst_point(spread):
    """A narrow-gap SST point (the law's premise holds) with the given inflow uncertainty."""
    return stroke.StrokePoint(0.05, 0.1, "annulus", 1e-2, 6e3, "annulus_sst", 1.0e5, 1.0e5,
                              1.0e3, 30.0, ANNULUS_GATING_AREA_RATIO / 2, True, 1.1e5, spread)


def test_an_sst_reference_must_know_its_inflow_to_half_the_tolerance():
    """The gate is the reference's own validity, fixed before any ratio is seen: an SST run whose
    drop moves by more than INLET_SPREAD_MAX with the inlet profile, or whose inlet study is
    missing, checks nothing (shown, with the reason); the bore-ratio law is always shown."""
    assert annulus_point_checks(sst_point(INLET_SPREAD_MAX / 2))[0].gating
    for spread, words in ((2 * INLET_SPREAD_MAX, "inflow uncertainty"),
                          (math.nan, "not measured")):
        check = annulus_point_checks(sst_point(spread))[0]
        assert not check.gating and words in check.note
    for spread in (0.0, 0.3):
        bore = [c for c in annulus_point_checks(sst_point(spread))
                if c.name.startswith("stroke_dp_bore_")]
        assert len(bore) == 1 and not bore[0].gating
        assert bore[0].value == pytest.approx(1.0e5 / 1.1e5)


def test_every_sst_point_has_its_plug_inlet_run(study, landing):
    """The inlet study (annulus_cfd.INLET_STUDY): each stored SST point run again at the same
    instant, mesh and flow with a plug inlet, settled, with its spread against the stored one."""
    _, result = landing
    plug = study.inlet_studies[annulus_cfd.INLET_STUDY]
    sst = [p for p in study.points if p.turbulence == "kOmegaSST"]
    assert sst and len(plug) == len(sst)
    for point in sst:
        twin = [q for q in plug if abs(q.time_s - point.time_s) <= 1e-9]
        assert len(twin) == 1, point.key
        q = twin[0]
        assert q.inlet_profile == "plug" and q.key == point.key + "_plug"
        assert q.cells == point.cells and q.matches(history_row(result.history, q.time_s))
        assert q.converged == (q.resistance_change <= 1e-4), q.key
        assert study.inlet_spread(point) == pytest.approx(
            abs(q.dp_passage_Pa / point.dp_passage_Pa - 1.0), rel=1e-12)
    laminar = [p for p in study.points if p.turbulence == "laminar"]
    assert laminar and all(math.isnan(study.inlet_spread(p)) for p in laminar)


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
