"""Section ``cfd54``: the 54 MPa check (Fig. 10), the oil's inertia, the one-piece valve and the
calibration table, laid out from the study's result and its checks."""
from __future__ import annotations

import math

import pandas as pd

from validation.checks.cfd54 import factors_text
from validation.coupling.hole_transient import TRANSIENT_START_REYNOLDS
from validation.report.model import Figure, Section, Table
from validation.report.plots.cfd54 import fig10_pressure, transient_plot
from validation.report.plots.valve import valve_history_figure, valve_pressure_figure
from validation.report.sections import cfd54_physical
from validation.report.sections.valve import valve_frame, valve_paragraph
from validation.studies.cfd54 import Cfd54Result

TITLE = "The 54 MPa check, its pressure field and the passage calibration"


def section(ctx, outcomes) -> Section:
    """The checks of the 54 MPa study with its tables, figures and text (a physical buffer's:
    :mod:`validation.report.sections.cfd54_physical`)."""
    own = outcomes["cfd54"]
    r = own.result
    if not isinstance(r, Cfd54Result):
        return cfd54_physical.section(ctx, own)
    figures = (Figure("fig10_pressure",
                      fig10_pressure(r.passage_fields, r.time_s,
                                     ctx.figure_dir / "fig10_pressure.png"),
                      f"Pressure of each passage carrying flow at maximum compression, t = "
                      f"{r.time_s:.4f} s (quasi-steady, absolute, MPa), cf. the paper's "
                      "Fig. 10: the hydrostatic consistency check (at maximum compression the "
                      "flows vanish, so CFD and lumped model both give the gas pressure plus "
                      "the oil's deceleration; the fields where the flow is substantial are in "
                      "section stroke)"),)
    if r.transient_curves is not None:
        figures += (Figure("transient_dp", transient_plot(r.transient_curves, r.time_s,
                                                          ctx.figure_dir / "transient_dp.png"),
                           "Pressure drop of one damping hole through maximum compression: "
                           "transient CFD against the quasi-steady law and the inertia bounds"),)
    tables = (Table("cfd54_pressures", "Lower-chamber pressure at maximum compression",
                    summary_frame(r)),
              Table("cfd54_passages", "Each passage at maximum compression (quasi-steady CFD)",
                    passages_frame(r)),
              Table("calibration_factors", "R_eff / R_HP per passage with its GCI, Re and cause",
                    pd.DataFrame([row.as_dict() for row in r.calibration_rows])),
              Table("reynolds_flags", "Where each passage leaves the laminar range during the "
                    "compression (calibrated landing)", reynolds_flags_frame(r)))
    valve_figures, valve_tables, valve_text = valve_parts(ctx, r)
    return Section("cfd54", TITLE, own.checks, tables + valve_tables, valve_figures + figures,
                   paragraphs(r) + valve_text, r.missing)


def valve_parts(ctx, r: Cfd54Result) -> tuple[tuple, tuple, tuple]:
    """Figures, tables and text of the one-piece valve (none when it did not run)."""
    if r.valve is None:
        return (), (), ()
    frame = valve_frame(r.valve)
    figures = (
        Figure("valve_pressure", valve_pressure_figure(r.valve, ctx.figure_dir /
                                                       "valve_pressure.png"),
               "The one-way damping valve as one domain at maximum compression: pressure "
               "(absolute, MPa) from the transient CFD, cf. the paper's Fig. 10"),
        Figure("valve_history", valve_history_figure(frame, r.inertial, ctx.figure_dir /
                                                     "valve_history.png"),
               "P_2, P_n and the spool branches through maximum compression: one-piece valve "
               "CFD, lumped model, and two parallel R-I branches"),)
    tables = (Table("valve_transient", "One-piece damping valve through maximum compression "
                    "(CFD against the lumped model)", frame),)
    return figures, tables, (valve_paragraph(r.valve, r.inertial),)


def reynolds_flags_frame(r: Cfd54Result) -> pd.DataFrame:
    """Per passage, the times and strokes of the compression where Re > 2000: there
    Hagen-Poiseuille (and the creeping-flow factor) does not describe the passage."""
    return pd.DataFrame([{"passage": x.passage, "reynolds_max": x.reynolds_max,
                          "hagen_poiseuille_flagged": x.flagged,
                          "time_above_limit_s": x.spans.time_above_s,
                          "first_s": x.spans.first_above_s, "last_s": x.spans.last_above_s,
                          "stroke_from_m": x.spans.stroke_at_first_m,
                          "stroke_to_m": x.spans.stroke_at_last_m, "limit": x.spans.limit}
                         for x in r.reynolds_flags])


def summary_frame(r: Cfd54Result) -> pd.DataFrame:
    """One row per pressure of the comparison, MPa and relative to the paper's 54 MPa."""
    rows = [("lumped p_lower, calibrated", r.lumped_p_lower_Pa),
            ("CFD p_lower = P1 + dP(Pn->P1) + dP(P2->Pn)", r.cfd_p_lower_Pa),
            ("CFD p_lower + oil inertia rho L/A dQ/dt (plug estimate)",
             r.transient_estimate_p_lower_Pa),
            ("transient CFD p_lower (damping hole marched through t_max)",
             r.transient_p_lower_Pa),
            ("lumped p_lower with the calibrated oil inertance (at its own t_max)",
             r.inertial.p_lower_Pa if r.inertial else math.nan),
            ("lumped p_lower, Hagen-Poiseuille", r.uncalibrated_p_lower_Pa),
            ("lumped p_lower, raw CFD factors (d_5 not re-fitted)", r.raw_factor_p_lower_Pa),
            ("P1 = Pa (gas, lumped)", r.p_upper_Pa)]
    own_time = {rows[4][0]: r.inertial.time_s} if r.inertial else {}
    return pd.DataFrame([{"quantity": q, "time_s": own_time.get(q, r.time_s), "p_MPa": p / 1e6,
                          "deviation_from_paper": p / r.paper_Pa - 1.0} for q, p in rows])


def passages_frame(r: Cfd54Result) -> pd.DataFrame:
    """One row per passage solved at maximum compression (quasi-steady CFD)."""
    return pd.DataFrame([{"passage": x.state.geometry.name, **x.row()} for x in r.passages])


def paragraphs(r: Cfd54Result) -> tuple[str, ...]:
    """The section's text: what is compared, what the oil's inertia adds, the raw factors."""
    inertia = r.inertial_dp_upstream_Pa + r.inertial_dp_downstream_Pa
    wo = ", ".join(f"{x.state.geometry.name} {x.womersley:.2g}" for x in r.passages)
    return (
        f"Calibration: {r.calibration_source}. At the calibrated lumped landing's maximum stroke "
        f"(t = {r.time_s:.5f} s) every passage is solved quasi-steadily by flow2d with the lumped "
        "flow and geometry of that instant; the CFD lower-chamber pressure is P1 (gas) plus the "
        "CFD pressure drops of the P_n -> P_1 and P_2 -> P_n groups, combined from the passages' "
        "CFD conductances as eq. 10 combines them.",
        "At maximum compression the stroke velocity is zero, so every flow vanishes and both "
        "pressures equal the gas pressure: the 1 % agreement there is a hydrostatic consistency "
        "check, not a CFD validation (non-gating cfd54.hydrostatic_consistency; "
        "cfd54.hydrostatic_cfd_vs_paper, the same number against the paper, repeats "
        "cfd54.lumped_vs_paper and does not gate either), and the gating 3 % check "
        "cfd54.lumped_vs_paper tests the maximum stroke that the "
        f"calibrated lumped model reaches. The Womersley numbers ({wo}) are of order 1, "
        f"but the oil's deceleration at that instant needs {inertia / 1e6:+.3f} MPa "
        f"(rho L / A dQ/dt of both groups), {100 * inertia / r.lumped_p_lower_Pa:+.2f} % of "
        "p_lower (plug-flow estimate): neither eq. 7 nor a quasi-steady solve contains it. "
        "A transient CFD of one damping hole (fixed mesh: the hole moves with its wall; inlet "
        "flow q(t) from the lumped history; BDF2) marched from Re = "
        f"{TRANSIENT_START_REYNOLDS:g} through maximum compression gives "
        f"{transient_text(r)}; with it the lower-chamber pressure is "
        f"{r.transient_p_lower_Pa / 1e6:.3f} MPa, "
        f"{100 * (r.transient_p_lower_Pa / r.paper_Pa - 1):+.2f} % from the paper's 54 MPa and "
        f"{100 * (r.transient_p_lower_Pa / r.lumped_p_lower_Pa - 1):+.2f} % from the lumped "
        "model (non-gating finding cfd54.oil_inertia). The march starts from a steady profile "
        "a fraction of a millisecond before t_max, while the hole's viscous time a^2/nu is "
        "about 15 ms: its value lies between the plug-flow (rho L/A) and developed-flow "
        "(4/3 rho L/A) inertances and tends to the latter.",
        *inertia_paragraph(r),
        f"Applying the raw CFD factors to the data file's d_5 (fitted under Hagen-Poiseuille) "
        f"would give {r.raw_factor_p_lower_Pa / 1e6:.3f} MPa: the gas pressure at maximum "
        "compression rises as (l_a0 / (l_a0 - x))^n, so a 2 % stiffer damper that shortens the "
        "stroke by a fraction of a millimetre lowers it by several per cent. The calibration "
        "therefore keeps the fitted conductance and folds the CFD factor into an implied d_5 "
        "(data/calibration.toml, provenance).",
    )


def inertia_paragraph(r: Cfd54Result) -> tuple[str, ...]:
    """What the lumped model with the fitted oil inertance gives, why its check is a fit
    residual, and the bound that is independent of the fit."""
    i = r.inertial
    if i is None:
        return ()
    return (
        "With the optional oil inertance (dP = R Q + I dQ/dt on the P_2 -> P_n holes, "
        f"I = c rho L / (n A), an added mass of {i.added_mass_kg:.0f} kg on the landing body; on "
        "the P_n -> P_1 group the slow-change limit of its two R-I branches, spool holes and "
        f"annulus, I_n1 = {i.spool_group_inertance_kg_m4:.4g} Pa s2/m3 at maximum compression; "
        "docs/model.md, 'Oil inertia (optional)') the lumped model reaches its maximum "
        f"compression at t = {i.time_s:.5f} s with p_lower = {i.p_lower_Pa / 1e6:.3f} MPa "
        f"(inertial part {i.inertial_dp_Pa / 1e6:+.3f} MPa, of which "
        f"{i.spool_group_dp_Pa / 1e6:+.3f} MPa the P_n -> P_1 group's), "
        f"{100 * (r.transient_p_lower_Pa / i.p_lower_Pa - 1):+.2f} % from the transient CFD "
        "(gating check cfd54.inertance_fit_residual, 1 %: a fit residual). c is calibrated "
        "from the same transient CFD, so the split matters: c is fitted over the instants "
        f"{i.fit.window_s[0]:.6f}-{i.fit.window_s[1]:.6f} s before maximum compression (the "
        "march's first two instants, its steady start and first step, and the step just "
        f"before t_max are left out) and checked at t_max = {r.time_s:.6f} s, where the flow is zero "
        "and the whole drop is inertial; the fit gives "
        f"c = {i.fit.factor:.4f} (pointwise {min(i.fit.pointwise_factors):.3f}-"
        f"{max(i.fit.pointwise_factors):.3f}); the lumped holes ran {factors_text(i)}, from "
        f"{i.source}. The check is "
        "therefore an extrapolation of the law by a few time steps, not an independent "
        "measurement; what is independent of the fit is the bound the fitted c must respect, "
        "between the plug-flow (1) and developed-flow (4/3) inertances of a round pipe (gating "
        "check cfd54.inertance_factor_bounds). c grows through the march (from plug flow towards "
        "4/3 as the profile "
        "develops from its steady start), so the fitted c lies below the pointwise c at t_max "
        "and depends on when the march starts. The lumped side compares at its own maximum "
        "compression, which the added mass delays; on the CFD side of this check the "
        f"P_n -> P_1 group is the plug estimate ({r.inertial_dp_downstream_Pa / 1e6:+.3f} MPa), "
        "which the one-piece valve below replaces by a CFD of its own.",
    )


def transient_text(r: Cfd54Result) -> str:
    """What the damping-hole transient gave across the P_2 -> P_n group at t_max."""
    if r.transient is None:
        return "nothing (not run)"
    return (f"{r.transient_group_dp_Pa / 1e6:+.3f} MPa across the P_2 -> P_n group at t_max "
            f"({r.transient.cells} cells, dt = {1e6 * r.transient.dt_s:.3g} us)")
