"""Section ``stroke``: ΔP along the stroke, CFD against both lumped laws, and the pressure
fields where the flow is substantial."""
from __future__ import annotations

import pandas as pd

from validation.checks.stroke import (ANNULUS_GATING_AREA_RATIO, INLET_SPREAD_MAX,
                                      STROKE_TOLERANCE, annulus_reference_reasons)
from validation.report.model import Figure, Section, Table
from validation.report.plots.stroke import hole_fields, ratio_along_stroke
from validation.studies.annulus_cfd import mesh_study_gci
from validation.studies.stroke import StrokeResult

TITLE = "ΔP along the stroke: CFD against the lumped laws where the flow is"


def frame(result: StrokeResult) -> pd.DataFrame:
    """One row per passage and instant (SI, MPa for the drops)."""
    return pd.DataFrame([{
        "time_s": p.time_s, "stroke_m": p.stroke_m, "passage": p.passage,
        "flow_rate_m3_s": p.flow_rate_m3_s, "reynolds": p.reynolds, "source": p.source,
        "dp_cfd_MPa": p.dp_cfd_Pa / 1e6, "dp_physical_MPa": p.dp_physical_Pa / 1e6,
        "dp_laminar_MPa": p.dp_laminar_Pa / 1e6, "ratio_physical": p.ratio_physical,
        "ratio_laminar": p.ratio_laminar, "area_ratio": p.area_ratio,
        "converged": p.converged, "dp_bore_MPa": p.dp_bore_Pa / 1e6, "ratio_bore": p.ratio_bore,
        "inlet_spread": p.inlet_spread} for p in result.points])


def section(ctx, outcomes) -> Section:
    own = outcomes["stroke"]
    r: StrokeResult = own.result
    if not r.points:
        return Section("stroke", TITLE, own.checks, missing=r.missing)
    table = frame(r)
    figures = [Figure("stroke_dp_ratio", ratio_along_stroke(
        table, STROKE_TOLERANCE, ctx.figure_dir / "stroke_dp_ratio.png"),
        "ΔP_CFD / ΔP_lumped of each hole set and the annulus along the compression of the 3 m/s "
        "landing "
        "(physical model): left the physical model's orifice law (gating ±10 %), right the "
        "paper's laminar law (log scale, shown only)")]
    if r.pictures:
        figures.append(Figure("stroke_fields", hole_fields(
            [(p.title, p.kind, p.data) for p in r.pictures], ctx.figure_dir / "stroke_fields.png"),
            "Pressure where the flow is substantial: a spool hole at flow2d's laminar reach and "
            "an inner-cylinder hole at the force peak (stored RANS), relative to the outlet. "
            "The 54 MPa picture of section cfd54 is the hydrostatic consistency check: at "
            "maximum compression the flows vanish and the field is uniform."))
    holes = table[table["passage"] != "annulus"]
    worst = holes.loc[(holes["ratio_physical"] - 1).abs().idxmax()]
    laminar_worst = holes.loc[(holes["ratio_laminar"] - 1).abs().idxmax()]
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
        *annulus_paragraphs(r, table),
        "Not compared: the one-way valve (closed during compression).")
    return Section("stroke", TITLE, own.checks,
                   (Table("stroke_dp", "Each hole set and the annulus along the compression: CFD "
                          "and both lumped laws", table),), tuple(figures), paragraphs, r.missing)


def annulus_paragraphs(r: StrokeResult, table: pd.DataFrame) -> tuple[str, ...]:
    """What the annulus rows show: the ratios, where the law is checked and why not elsewhere,
    and the mesh studies of the stored runs."""
    rows = table[table["passage"] == "annulus"]
    if rows.empty:
        return ("The annulus: no stored OpenFOAM run matches the landing (see missing).",)
    ratios = ", ".join(f"{t * 1e3:.1f} ms {x:.3f}" for t, x in
                       zip(rows["time_s"], rows["ratio_physical"]))
    text = [
        "The annulus (Re 48-1e4 along the compression, beyond flow2d's steady reach of Re 27 "
        "for the gap between chambers): stored OpenFOAM runs at each instant's own gap (bore "
        "from the taper, guide, length l_h0 + x_h), spool speed (moving inner wall) and lumped "
        "flow, between chambers spanning the bore, laminar to gap Re 1000 and k-omega SST "
        "above (data/annulus_stroke.json, benchmarks/annulus_stroke_study.py). ΔP_CFD is the "
        "drop between the chambers' pressure lines extrapolated to the gap's ends. "
        f"ΔP_CFD / ΔP_gap law: {ratios}.",
        "The gap law is gating where its entrance and exit losses apply, a gap between chambers "
        f"much larger than it (gap/bore area <= {ANNULUS_GATING_AREA_RATIO:g}), and the run is "
        "a reference: settled, laminar or turbulent (not transitional) and, for SST, with an "
        f"inflow uncertainty of at most {100 * INLET_SPREAD_MAX:g} % (the plug-inlet run of the "
        "inlet study against the stored developed-profile run)" + _gated_sentence(r, rows) +
        _wide_gap_sentence(rows), _bore_sentence(r, rows)]
    study = r.annulus_study
    if study is not None:
        for name, points in study.mesh_studies.items():
            gci = mesh_study_gci(points)
            cells = ", ".join(str(p.cells) for p in points)
            y_plus = ("" if points[0].turbulence == "laminar" else
                      "; moving-wall mean y+ " + ", ".join(
                          f"{p.y_plus_moving_wall[2]:.2f}" for p in points))
            text.append(
                f"Mesh study ({name}, t = {points[0].time_s:.5f} s, Re {points[0].reynolds:.3g};"
                f" {cells} cells{y_plus}): apparent order {gci.order:.2f}, extrapolated ΔP "
                f"{gci.extrapolated:.5g} Pa, GCI_fine {100 * gci.gci_fine:.2f} % "
                f"(Celik et al. 2008).")
    return tuple(text)


def _reference_rows(r: StrokeResult, rows: pd.DataFrame) -> pd.Series:
    """Which annulus rows' stored runs are references (``annulus_reference_reasons``)."""
    good = {p.time_s for p in r.points if p.passage == "annulus"
            and not annulus_reference_reasons(p)}
    return rows["time_s"].isin(good)


def _bore_sentence(r: StrokeResult, rows: pd.DataFrame) -> str:
    """The gap law with the bore's area-ratio losses (shown) and the inflow uncertainty."""
    ratios = ", ".join(f"{t * 1e3:.1f} ms {x:.3f}" for t, x in
                       zip(rows["time_s"], rows["ratio_bore"]))
    spread = rows[rows["inlet_spread"] == rows["inlet_spread"]]
    spreads = ", ".join(f"{t * 1e3:.1f} ms {100 * x:.0f} %" for t, x in
                        zip(spread["time_s"], spread["inlet_spread"]))
    inside = rows[_reference_rows(r, rows) & ((rows["ratio_bore"] - 1).abs() <= STROKE_TOLERANCE)]
    return ("Shown beside it: the same gap law with the minor losses of a square-edged orifice "
            "of the gap's D_h and length in a pipe of the bore's area (Rennels & Hudson 2012, "
            "eq. 13.13: the contraction, the jet's expansion from its vena contracta while "
            "unattached, L/D_h < 1.4, Borda-Carnot's (1 - s)^2 once attached; "
            "lumped.passages.annulus_bore_pressure_drop_Pa, the physical model's option [passages] "
            "annulus_minor_losses = 'bore_area_ratio', not the physical file's). ΔP_CFD / "
            f"ΔP_bore law: {ratios}; within 10 % at a reference: {len(inside)} of {len(rows)}. "
            "The inflow uncertainty of the SST runs (|ΔP_plug inlet / ΔP_developed - 1|): "
            f"{spreads or 'not measured'}.")


def _gated_sentence(r: StrokeResult, rows: pd.DataFrame) -> str:
    """How many instants the gap law is checked at, and their ratios."""
    gated = rows[(rows["area_ratio"] <= ANNULUS_GATING_AREA_RATIO) & _reference_rows(r, rows)]
    if gated.empty:
        return ": at no instant of this landing."
    return (f": {len(gated)} of {len(rows)} instants, ΔP_CFD / ΔP_gap law "
            f"{gated['ratio_physical'].min():.3f}-{gated['ratio_physical'].max():.3f}.")


def _wide_gap_sentence(rows: pd.DataFrame) -> str:
    """The non-gating instants: the wide gaps (beyond the gating area ratio) and the
    transitional Re, each with its range of ratios and why."""
    transitional = rows["source"] == "annulus_transition"
    wide = rows[(rows["area_ratio"] > ANNULUS_GATING_AREA_RATIO) & ~transitional]
    text = ""
    if not wide.empty:
        text += (f" At {len(wide)} instants ({1e3 * wide['time_s'].min():.1f}-"
                 f"{1e3 * wide['time_s'].max():.1f} ms) the taper leaves a gap of "
                 f"{wide['area_ratio'].min():.2f}-{wide['area_ratio'].max():.2f} of the bore's "
                 "area and the drop is mostly the minor losses: CFD gives "
                 f"{wide['ratio_physical'].min():.2f}-{wide['ratio_physical'].max():.2f} of the "
                 "law's drop, whose K_in + K_out = 1.5 are the large-chamber limits (a sudden "
                 "expansion into the bore loses (1 - s)^2 of the jet's head, Borda-Carnot): a "
                 "limit of the law's validity, shown, not gated.")
    if transitional.any():
        shown = ", ".join(f"{1e3 * t:.1f} ms {x:.3f}" for t, x in
                          zip(rows.loc[transitional, "time_s"],
                              rows.loc[transitional, "ratio_physical"]))
        text += (f" Transitional gap Re (laminar-equivalent Re* < 2000; the steady laminar "
                 f"solve diverges there, SST assumes a turbulent flow): {shown}, shown only.")
    return text
