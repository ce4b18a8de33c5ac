"""The table-valued C_d of the physical model's calibration (lumped.discharge): interpolation of
the table's ratio to the law in ln Re, its continuity, its inverse, and the landing with it."""
import math

import pytest

import lumped
from lumped.calibration import Calibration
from lumped.discharge import (PassageTable, corrected_gap_parts, corrected_hole_drop,
                              corrected_hole_flow, friction_correction, hole_correction)
from lumped.errors import ParameterError
from lumped.passages import (annulus_pressure_drop_parts_kernel, law_discharge_coefficient,
                             orifice_pressure_drop_kernel)

RHO, MU = 890.0, 0.031
D, L = 4.4e-3, 0.04
RATIO = L / D
TABLE_RE = (1.0, 30.0, 300.0, 3.0e3, 1.0e4, 3.0e4)


def flow_at(re):
    return re * math.pi * MU * D / (4.0 * RHO)


def table_of(cd):
    return PassageTable("inner_holes", TABLE_RE, tuple(cd))


def test_the_laws_own_values_give_the_law_back():
    correction = hole_correction(table_of(law_discharge_coefficient(r, RATIO)
                                          for r in TABLE_RE), RATIO)
    for re in (0.01, 0.5, 3.0, 17.0, 250.0, 2e3, 5e3, 2e4, 1e5):
        q = flow_at(re)
        law = orifice_pressure_drop_kernel(q, D, L, RHO, MU)
        tabled = corrected_hole_drop(q, D, L, RHO, MU, correction)
        assert tabled[0] == pytest.approx(law[0], rel=1e-13)
        assert tabled[1] == pytest.approx(law[1], rel=1e-12)


def test_a_constant_ratio_scales_the_drop_by_its_inverse_square_everywhere():
    # C_d = 0.9 C_d,law at every point: dP = dP_law / 0.81 inside and beyond the table.
    correction = hole_correction(table_of(0.9 * law_discharge_coefficient(r, RATIO)
                                          for r in TABLE_RE), RATIO)
    for re in (0.01, 3.0, 250.0, 2e4, 1e5):
        q = flow_at(re)
        assert corrected_hole_drop(q, D, L, RHO, MU, correction)[0] == pytest.approx(
            orifice_pressure_drop_kernel(q, D, L, RHO, MU)[0] / 0.81, rel=1e-13)


CFD_LIKE = (0.05, 0.32, 0.55, 0.71, 0.75, 0.76)   # a table of the shape CFD gives


def test_the_table_is_met_at_its_points_and_the_inverse_is_exact():
    correction = hole_correction(table_of(CFD_LIKE), RATIO)
    for re, cd in zip(TABLE_RE, CFD_LIKE):
        q = flow_at(re)
        dp = corrected_hole_drop(q, D, L, RHO, MU, correction)[0]
        area = math.pi * D * D / 4.0
        assert q / (area * math.sqrt(2.0 * dp / RHO)) == pytest.approx(cd, rel=1e-12)
    for re in (0.2, 1.0, 4.0, 30.0, 777.0, 3e3, 2.9e4, 2e5):
        q = flow_at(re)
        dp, slope = corrected_hole_drop(q, D, L, RHO, MU, correction)
        back, back_slope = corrected_hole_flow(dp, D, L, RHO, MU, correction)
        assert back == pytest.approx(q, rel=1e-12)
        assert back_slope * slope == pytest.approx(1.0, rel=1e-10)
        assert corrected_hole_flow(-dp, D, L, RHO, MU, correction)[0] == pytest.approx(-q)


@pytest.mark.parametrize("re", TABLE_RE)
def test_the_slope_is_continuous_at_the_nodes_and_matches_finite_differences(re):
    correction = hole_correction(table_of(CFD_LIKE), RATIO)
    q, h = flow_at(re), 1e-6 * flow_at(re)

    def drop(x):
        return corrected_hole_drop(x, D, L, RHO, MU, correction)[0]
    left = (drop(q) - drop(q - h)) / h
    right = (drop(q + h) - drop(q)) / h
    analytic = corrected_hole_drop(q, D, L, RHO, MU, correction)[1]
    assert left == pytest.approx(analytic, rel=1e-4)
    assert right == pytest.approx(analytic, rel=1e-4)


def test_a_table_that_makes_the_drop_fall_is_refused():
    steep = list(CFD_LIKE)
    steep[3] = 3.0   # C_d x4 between two points: dP would fall with Q
    with pytest.raises(ParameterError, match="inner_holes.*fall"):
        hole_correction(table_of(steep), RATIO)
    with pytest.raises(ParameterError, match="increasing"):
        hole_correction(PassageTable("inner_holes", (10.0, 5.0), (0.3, 0.2)), RATIO)


def test_the_annulus_friction_factor_multiplies_the_friction_part():
    r_i, r_o, length, u = 0.0395, 0.04, 0.06, 0.5
    correction = friction_correction(PassageTable("annulus", (1.0, 100.0), (1.05, 1.05)))
    for q in (1e-5, 1e-3, 5e-2):
        drop, slope, friction = annulus_pressure_drop_parts_kernel(q, r_i, r_o, length, RHO, MU, u)
        tabled = corrected_gap_parts(q, r_i, r_o, length, RHO, MU, u, correction)
        assert tabled[2] == pytest.approx(1.05 * friction, rel=1e-14)
        assert tabled[0] == pytest.approx(drop + 0.05 * friction, rel=1e-14)
        h = 1e-6 * q
        fd = (corrected_gap_parts(q + h, r_i, r_o, length, RHO, MU, u, correction)[0]
              - corrected_gap_parts(q - h, r_i, r_o, length, RHO, MU, u, correction)[0]) / (2 * h)
        assert tabled[1] == pytest.approx(fd, rel=1e-5)


def test_a_landing_with_the_laws_own_table_is_the_uncalibrated_landing():
    buffer = lumped.load_buffer("data/buffer_physical.toml")
    tables = []
    for name in ("inner_holes", "flow_hole", "spool_holes", "one_way_valve"):
        holes = getattr(buffer, name)
        length = buffer.inner_holes.length_m if name == "flow_hole" else holes.length_m
        tables.append(PassageTable(name, TABLE_RE, tuple(
            law_discharge_coefficient(r, length / holes.diameter_m) for r in TABLE_RE)))
    tables.append(PassageTable("annulus", (1.0, 1e4), (1.0, 1.0)))
    plain = lumped.simulate(buffer, v0=3.0, t_end=0.16)
    tabled = lumped.simulate(buffer, v0=3.0, t_end=0.16,
                             calibration=Calibration(discharge_tables=tuple(tables)))
    assert tabled.metrics.force_max_N == pytest.approx(plain.metrics.force_max_N, rel=1e-7)
    assert tabled.metrics.stroke_max_m == pytest.approx(plain.metrics.stroke_max_m, rel=1e-7)


def test_the_paper_model_refuses_discharge_tables():
    buffer = lumped.load_buffer("data/buffer.toml")
    table = PassageTable("inner_holes", (10.0,), (0.5,))
    with pytest.raises(ParameterError, match="law = 'orifice'"):
        lumped.simulate(buffer, v0=3.0, calibration=Calibration(discharge_tables=(table,)))
