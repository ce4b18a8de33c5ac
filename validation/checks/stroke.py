"""ΔP along the stroke as checks: the physical model's orifice law against CFD at the lumped
model's own flows (gating within STROKE_TOLERANCE), the paper's laminar law's error shown."""
from __future__ import annotations

from lumped.passages import LDM_LENGTH_OVER_DIAMETER_RANGE

from validation.checks.record import Check, make_check
from validation.studies.stroke import StrokePoint, StrokeResult

STROKE_TOLERANCE = 0.10
CFD_SOURCE = {"flow2d": "flow2d steady laminar CFD at the instant's flow",
              "openfoam": "stored OpenFOAM k-omega SST points, interpolated in ln Re",
              "held": "the last stored OpenFOAM point's C_d ratio, held beyond it",
              "transition": "between flow2d's reach and the first OpenFOAM point (interpolated)"}
GATING_SOURCES = ("flow2d", "openfoam", "held")


def checks(result: StrokeResult) -> tuple[Check, ...]:
    """Two checks per passage and instant with CFD: the physical law (gating where the CFD is a
    computation at or beside the instant's Re and the hole's L/d in the correlation's range;
    the transition's interpolation is shown only) and the paper's laminar law (never gating:
    it is the paper's)."""
    out = []
    for point in result.points:
        if point.source == "none":
            continue
        out.extend(point_checks(point))
    return tuple(out)


def within_correlation_range(point: StrokePoint) -> bool:
    """Whether the hole's L/d lies in the range quoted for the orifice law's correlation
    (Lichtarowicz, Duggins & Markland 1965: 2-10); outside it the law is an extrapolation."""
    low, high = LDM_LENGTH_OVER_DIAMETER_RANGE
    return low <= point.length_over_diameter <= high


def point_checks(point: StrokePoint) -> list[Check]:
    """The physical law's check gates where the CFD is a computation at or beside the
    instant's Re and the hole lies in the correlation's L/d range; beyond that range it is a
    limit of the law's validity, shown with its number (non-gating)."""
    tag = f"{point.passage}_t{1e3 * point.time_s:.3f}ms"
    where = (f"t = {point.time_s:.5f} s, stroke {point.stroke_m:.4f} m, Re = "
             f"{point.reynolds:.4g}, L/d = {point.length_over_diameter:.3g}; CFD: {point.source}")
    in_range = within_correlation_range(point)
    physical_note = where if in_range else (
        where + f"; L/d beyond the correlation's quoted {LDM_LENGTH_OVER_DIAMETER_RANGE[0]:g}-"
        f"{LDM_LENGTH_OVER_DIAMETER_RANGE[1]:g}: the law is extrapolated (non-gating)")
    return [
        make_check(f"stroke_dp_physical_{tag}", f"ΔP_CFD / ΔP_orifice law, {point.passage}",
                   point.ratio_physical, 1.0, CFD_SOURCE[point.source], STROKE_TOLERANCE,
                   note=physical_note, gating=point.source in GATING_SOURCES and in_range),
        make_check(f"stroke_dp_laminar_{tag}", f"ΔP_CFD / ΔP_Hagen-Poiseuille, {point.passage}",
                   point.ratio_laminar, 1.0, CFD_SOURCE[point.source], STROKE_TOLERANCE,
                   note=where + " (the paper's laminar law, eq. 7)", gating=False),
    ]
