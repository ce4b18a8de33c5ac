"""ΔP along the stroke as checks: the physical model's orifice law (and its annulus law)
against CFD at the lumped model's own flows (gating within STROKE_TOLERANCE), the paper's
laminar law's error shown."""
from __future__ import annotations

from lumped.passages import LDM_LENGTH_OVER_DIAMETER_RANGE

from validation.checks.record import Check, make_check
from validation.studies.stroke import StrokePoint, StrokeResult

STROKE_TOLERANCE = 0.10
CFD_SOURCE = {"flow2d": "flow2d steady laminar CFD at the instant's flow",
              "openfoam": "stored OpenFOAM k-omega SST points, interpolated in ln Re",
              "held": "the last stored OpenFOAM point's C_d ratio, held beyond it",
              "transition": "between flow2d's reach and the first OpenFOAM point (interpolated)",
              "annulus_laminar": "stored OpenFOAM laminar run of the annulus at the instant",
              "annulus_sst": "stored OpenFOAM k-omega SST run of the annulus at the instant",
              "annulus_transition": "stored OpenFOAM k-omega SST run of the annulus at the "
                                    "instant, laminar-equivalent Re* < 2000 (transitional)"}
GATING_SOURCES = ("flow2d", "openfoam", "held")
ANNULUS_GATING_SOURCES = ("annulus_laminar", "annulus_sst")
ANNULUS_GATING_AREA_RATIO = 0.05
"""The annulus law's entrance and exit losses (K_in = 0.5, K_out = 1.0, Crane TP-410) are those
of a gap between chambers much larger than it. Between the bore's chambers the gap takes the
fraction s of the chamber's area, and the sudden expansion's loss is Borda-Carnot's (1 - s)^2
(K_out 0.90 at s = 0.05, 0.25 at s = 0.5). The law's premise, an exit into a large chamber
(K_out = 1), holds to the check's 10 % in its exit coefficient where (1 - s)^2 >= 0.90, s <=
0.05: the law is checked (gating) there, shown beyond it as a limit of its validity. (A bound
from the law's source and the tolerance; the gap law with the bore's own area-ratio losses,
lumped.passages.annulus_bore_pressure_drop_Pa, needs none.)"""


def checks(result: StrokeResult) -> tuple[Check, ...]:
    """Two checks per passage and instant with CFD: the physical law (gating where the CFD is a
    computation at or beside the instant's Re and the hole's L/d in the correlation's range;
    the transition's interpolation is shown only) and the paper's laminar law (never gating:
    it is the paper's)."""
    out = []
    for point in result.points:
        if point.source == "none":
            continue
        out.extend(annulus_point_checks(point) if point.passage == "annulus"
                   else point_checks(point))
    return tuple(out)


INLET_SPREAD_MAX = STROKE_TOLERANCE / 2
"""Largest inflow uncertainty of a k-omega SST reference (|ΔP_plug / ΔP_developed - 1|, the
stored inlet study): a reference must be known to half the tolerance it checks against, or a
10 % check cannot tell a law's error from the reference's (the GCI does not contain it)."""


def annulus_reference_reasons(point: StrokePoint) -> list[str]:
    """Why the stored run at ``point`` is not a reference (empty when it is): it did not
    settle; the Re is transitional (neither the steady laminar solve nor SST holds); an SST run
    whose inflow uncertainty exceeds INLET_SPREAD_MAX or was not measured."""
    reasons = []
    if point.source not in ANNULUS_GATING_SOURCES:
        reasons.append("transitional Re: neither the steady laminar solve (it diverges) nor "
                       "SST (fully turbulent) is a reference")
    elif point.source == "annulus_sst" and not point.inlet_spread <= INLET_SPREAD_MAX:
        reasons.append(
            "inflow uncertainty not measured (no plug-inlet run)" if point.inlet_spread
            != point.inlet_spread else
            f"inflow uncertainty {100 * point.inlet_spread:.1f} % > "
            f"{100 * INLET_SPREAD_MAX:g} % (a plug inlet instead of the bore's laminar profile "
            "moves ΔP_CFD that much: the 40-gap chamber does not make it forget its inlet)")
    if not point.converged:
        reasons.append("the run did not settle")
    return reasons


def annulus_point_checks(point: StrokePoint) -> list[Check]:
    """The annulus law's check gates where the stored run is a reference
    (:func:`annulus_reference_reasons`) and the gap's area ratio is at most
    ANNULUS_GATING_AREA_RATIO (the law's premise); otherwise it is shown with the reasons. The
    gap law with the bore's area-ratio losses (an option the physical file does not use) and
    the paper's exact
    laminar annulus are shown only."""
    tag = f"annulus_t{1e3 * point.time_s:.3f}ms"
    spread = ("" if point.inlet_spread != point.inlet_spread else
              f", inflow uncertainty {100 * point.inlet_spread:.1f} %")
    where = (f"t = {point.time_s:.5f} s, stroke {point.stroke_m:.4f} m, gap Re = "
             f"{point.reynolds:.4g}, L/D_h = {point.length_over_diameter:.3g}, gap/bore area "
             f"{point.area_ratio:.3f}; CFD: {point.source}{spread}")
    reference = annulus_reference_reasons(point)
    reasons = list(reference)
    if point.area_ratio > ANNULUS_GATING_AREA_RATIO:
        reasons.insert(0, f"gap/bore area {point.area_ratio:.3f} > "
                          f"{ANNULUS_GATING_AREA_RATIO:g}: the law's K_in + K_out = 1.5 of a gap "
                          "between large chambers does not hold (Borda-Carnot exit loss "
                          "(1 - s)^2)")
    note = where + ("; non-gating: " + "; ".join(reasons) if reasons else "")
    bore_note = (where + "; the gap law with the bore's area-ratio minor losses (Rennels & "
                 "Hudson 2012, eq. 13.13; the physical model's option [passages] "
                 "annulus_minor_losses = 'bore_area_ratio', not the physical file's): shown" +
                 ("; the reference: " + "; ".join(reference) if reference else ""))
    return [
        make_check(f"stroke_dp_physical_{tag}", "ΔP_CFD / ΔP_gap law, annulus",
                   point.ratio_physical, 1.0, CFD_SOURCE[point.source], STROKE_TOLERANCE,
                   note=note, gating=not reasons),
        make_check(f"stroke_dp_bore_{tag}", "ΔP_CFD / ΔP_gap law with bore area-ratio losses, "
                   "annulus", point.ratio_bore, 1.0, CFD_SOURCE[point.source],
                   STROKE_TOLERANCE, note=bore_note, gating=False),
        make_check(f"stroke_dp_laminar_{tag}", "ΔP_CFD / ΔP_laminar annulus, annulus",
                   point.ratio_laminar, 1.0, CFD_SOURCE[point.source], STROKE_TOLERANCE,
                   note=where + " (the paper's exact laminar annulus with Couette drag)",
                   gating=False),
    ]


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
