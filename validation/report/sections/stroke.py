"""Section ``stroke``: ΔP along the stroke, CFD against both lumped laws, and the pressure
fields where the flow is substantial."""
from __future__ import annotations

import pandas as pd

from validation.checks.stroke import STROKE_TOLERANCE
from validation.report.model import Figure, Section, Table
from validation.report.plots.stroke import hole_fields, ratio_along_stroke
from validation.studies.stroke import StrokeResult

TITLE = "ΔP along the stroke: CFD against the lumped laws where the flow is"


def frame(result: StrokeResult) -> pd.DataFrame:
    """One row per passage and instant (SI, MPa for the drops)."""
    return pd.DataFrame([{
        "time_s": p.time_s, "stroke_m": p.stroke_m, "passage": p.passage,
        "flow_rate_m3_s": p.flow_rate_m3_s, "reynolds": p.reynolds, "source": p.source,
        "dp_cfd_MPa": p.dp_cfd_Pa / 1e6, "dp_physical_MPa": p.dp_physical_Pa / 1e6,
        "dp_laminar_MPa": p.dp_laminar_Pa / 1e6, "ratio_physical": p.ratio_physical,
        "ratio_laminar": p.ratio_laminar} for p in result.points])


def section(ctx, outcomes) -> Section:
    own = outcomes["stroke"]
    r: StrokeResult = own.result
    if not r.points:
        return Section("stroke", TITLE, own.checks, missing=r.missing)
    table = frame(r)
    figures = [Figure("stroke_dp_ratio", ratio_along_stroke(
        table, STROKE_TOLERANCE, ctx.figure_dir / "stroke_dp_ratio.png"),
        "ΔP_CFD / ΔP_lumped of each hole set along the compression of the 3 m/s landing "
        "(physical model): left the physical model's orifice law (gating ±10 %), right the "
        "paper's laminar law (log scale, shown only)")]
    if r.pictures:
        figures.append(Figure("stroke_fields", hole_fields(
            [(p.title, p.kind, p.data) for p in r.pictures], ctx.figure_dir / "stroke_fields.png"),
            "Pressure where the flow is substantial: a spool hole at flow2d's laminar reach and "
            "an inner-cylinder hole at the force peak (stored RANS), relative to the outlet. "
            "The 54 MPa picture of section cfd54 is the hydrostatic consistency check: at "
            "maximum compression the flows vanish and the field is uniform."))
    worst = table.loc[(table["ratio_physical"] - 1).abs().idxmax()]
    laminar_worst = table.loc[(table["ratio_laminar"] - 1).abs().idxmax()]
    paragraphs = (
        f"At {len(r.instants_s)} instants from touchdown to the maximum compression "
        f"(t_max = {r.t_stroke_max_s:.4f} s, the force peak at {r.t_force_max_s:.4f} s), each "
        "hole set's pressure drop from CFD at the lumped model's own flow is compared with the "
        "physical model's orifice law (Lichtarowicz et al. C_d, uncalibrated) and the paper's "
        "laminar law. CFD: flow2d run at the instant's flow up to its laminar reach; above it "
        f"the stored OpenFOAM k-omega SST points of {r.calibration_file} interpolated in ln Re "
        "(a RANS run per instant costs minutes; the table is read instead). 'transition' "
        "marks Re between flow2d's reach and the first RANS point (interpolation, not "
        "gating); 'held' Re beyond the last RANS point (its C_d ratio held).",
        f"Largest deviation of the orifice law: {100 * (worst['ratio_physical'] - 1):+.1f} % "
        f"({worst['passage']}, t = {worst['time_s']:.5f} s, Re {worst['reynolds']:.3g}, "
        f"{worst['source']}); of the laminar law: ΔP_CFD / ΔP_HP = "
        f"{laminar_worst['ratio_laminar']:.3g} ({laminar_worst['passage']}, Re "
        f"{laminar_worst['reynolds']:.3g}).",
        "Not compared: the annulus (Re 50-1e4 along the compression; flow2d's steady solve of "
        "the gap reaches Re 10 and no RANS case of the gap exists) and the one-way valve "
        "(closed during compression).")
    return Section("stroke", TITLE, own.checks,
                   (Table("stroke_dp", "Each hole set along the compression: CFD and both "
                          "lumped laws", table),), tuple(figures), paragraphs, r.missing)
