"""ΔP along the stroke (validation.studies.stroke): CFD at the lumped model's own flows against
both lumped laws, at >= 6 instants of the physical model's 3 m/s compression."""
import math

import pytest

from validation.checks.stroke import GATING_SOURCES, STROKE_TOLERANCE, checks, point_checks
from validation.studies import stroke


@pytest.fixture(scope="module")
def result():
    return stroke.run()


def test_at_least_six_instants_from_touchdown_to_maximum_compression(result):
    assert len(result.instants_s) >= 6
    assert result.instants_s[0] < 0.01 * result.t_stroke_max_s
    assert result.instants_s[-1] == pytest.approx(result.t_stroke_max_s, abs=1e-6)
    assert min(abs(t - result.t_force_max_s) for t in result.instants_s) < 1e-6


def test_the_laminar_points_are_flow2d_at_the_instants_own_flow(result):
    # Creeping limit: at maximum compression the inner holes run at Re ~ 2, where the orifice
    # law is the Sampson + Poiseuille creeping law (Dagan et al. 1982, ~1 %) and flow2d agrees.
    low = [p for p in result.points if p.source == "flow2d" and p.reynolds < 1.0]
    assert low
    for p in low:
        assert p.ratio_physical == pytest.approx(1.0, abs=0.02)


def test_the_checks_gate_the_orifice_law_and_show_the_laminar_law(result):
    made = checks(result)
    physical = [c for c in made if c.name.startswith("stroke_dp_physical_")]
    laminar = [c for c in made if c.name.startswith("stroke_dp_laminar_")]
    assert len(physical) == len(laminar) >= 6
    assert not any(c.gating for c in laminar)
    for point in result.points:
        if point.source in GATING_SOURCES:
            assert math.isfinite(point.dp_cfd_Pa)
    assert all(c.tolerance == STROKE_TOLERANCE for c in physical)


@pytest.mark.parametrize("length_over_diameter, gating", [(2.0, True), (5.0, True), (10.0, True),
                                                          (1.5, False), (14.8, False)])
def test_the_orifice_law_gates_only_inside_its_correlations_l_over_d_range(
        length_over_diameter, gating):
    """Lichtarowicz, Duggins & Markland (1965) is quoted for 2 <= L/d <= 10: a CFD point beyond
    it still shows its ratio (here 1.13, a failure either way) but as a limit of the law's
    validity, not a gating failure; inside it a 13 % miss fails the report."""
    point = stroke.StrokePoint(1e-3, 1e-3, "spool_holes", 1e-4, 25.0, "flow2d", 1.13e5, 1.0e5,
                               2.0e5, length_over_diameter)
    physical = [c for c in point_checks(point) if c.name.startswith("stroke_dp_physical_")]
    assert len(physical) == 1
    assert not physical[0].passed
    assert physical[0].gating is gating
    assert ("extrapolated" in physical[0].note) is not gating
