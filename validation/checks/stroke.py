"""ΔP along the stroke as checks: the physical model's orifice law against CFD at the lumped
model's own flows (gating within STROKE_TOLERANCE), the paper's laminar law's error shown."""
from __future__ import annotations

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
    computation at or beside the instant's Re; the transition's interpolation is shown only)
    and the paper's laminar law (never gating: it is the paper's)."""
    out = []
    for point in result.points:
        if point.source == "none":
            continue
        out.extend(point_checks(point))
    return tuple(out)


def point_checks(point: StrokePoint) -> list[Check]:
    tag = f"{point.passage}_t{1e3 * point.time_s:.3f}ms"
    where = (f"t = {point.time_s:.5f} s, stroke {point.stroke_m:.4f} m, Re = "
             f"{point.reynolds:.4g}; CFD: {point.source}")
    return [
        make_check(f"stroke_dp_physical_{tag}", f"ΔP_CFD / ΔP_orifice law, {point.passage}",
                   point.ratio_physical, 1.0, CFD_SOURCE[point.source], STROKE_TOLERANCE,
                   note=where, gating=point.source in GATING_SOURCES),
        make_check(f"stroke_dp_laminar_{tag}", f"ΔP_CFD / ΔP_Hagen-Poiseuille, {point.passage}",
                   point.ratio_laminar, 1.0, CFD_SOURCE[point.source], STROKE_TOLERANCE,
                   note=where + " (the paper's laminar law, eq. 7)", gating=False),
    ]
