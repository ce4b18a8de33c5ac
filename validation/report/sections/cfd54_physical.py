"""Section ``cfd54`` of a physical buffer: its own maximum compression against the CFD and the
hydrostatic value, laid out from :class:`validation.studies.cfd54_physical.PhysicalCfd54Result`."""
from __future__ import annotations

import pandas as pd

from validation.report.model import Section, Table
from validation.studies.cfd54_physical import PhysicalCfd54Result

TITLE = "The maximum-compression check of the physical model (the paper's 54 MPa instant)"


def section(ctx, own) -> Section:
    """Tables and text of the physical buffer's maximum compression, with its checks."""
    r = own.result
    tables = (Table("cfd54_pressures", "Lower-chamber pressure at the physical landing's "
                    "maximum compression", pressures_frame(r)),
              Table("cfd54_passages", "Each group's pressure drop at maximum compression: "
                    "lumped and CFD at the lumped flow", groups_frame(r)))
    return Section("cfd54", TITLE, own.checks, tables, (), paragraphs(r), r.missing)


def pressures_frame(r: PhysicalCfd54Result) -> pd.DataFrame:
    """One row per lower-chamber pressure compared, MPa."""
    rows = (("lumped p_lower (physical model)", r.lumped_p_lower_Pa),
            ("CFD p_lower = P1 + dP(Pn->P1) + dP(P2->Pn) at the lumped flows", r.cfd_p_lower_Pa),
            ("hydrostatic: P_n + oil deceleration rho L/A dQ/dt of P2->Pn (plug)",
             r.hydrostatic_p_lower_Pa),
            ("P_n (lumped)", r.p_inner_Pa),
            ("P1 = gas (lumped)", r.p_gas_Pa),
            ("paper's Fluent peak (its laminar model's landing)", r.paper_Pa))
    return pd.DataFrame([{"quantity": q, "time_s": r.time_s, "p_MPa": p / 1e6}
                         for q, p in rows])


def groups_frame(r: PhysicalCfd54Result) -> pd.DataFrame:
    """One row per group: the hole set whose CFD gives its drop, its flow, Re and source."""
    rows = []
    for g in r.groups:
        p = g.point
        rows.append({"group": g.group, "passage": g.passage,
                     "flow_rate_m3_s": g.flow_m3_s,
                     "reynolds": p.reynolds if p else 0.0,
                     "cfd_source": p.source if p else "no flow",
                     "dp_lumped_Pa": g.lumped_dp_Pa, "dp_cfd_Pa": g.cfd_dp_Pa,
                     "dp_orifice_law_uncalibrated_Pa": p.dp_physical_Pa if p else 0.0})
    return pd.DataFrame(rows)


def paragraphs(r: PhysicalCfd54Result) -> tuple[str, ...]:
    """What is compared, with which calibration and why, and what the instant is."""
    flows = ", ".join(f"{name} {q:.3g}" for name, q in r.flows_m3_s)
    return (
        "This buffer is of the physical model, so this section is not the paper's 54 MPa loop: "
        "the paper's laminar calibration (data/calibration.toml: factors on Hagen-Poiseuille, an "
        "implied d_5, a fitted oil inertance) belongs to the laminar model of rigid oil and is "
        "never applied here. Calibration of the landing: "
        f"{r.calibration_source}. Without --calibration the check tests the data file's own laws "
        "against the CFD; with the physical calibration (data/calibration_physical.toml, "
        "`hpbuffer calibrate --model physical`) its C_d tables come from the same flow2d and "
        "OpenFOAM points as this comparison's, so the check is then partly a fit residual.",
        f"At the landing's maximum compression (t = {r.time_s:.5f} s, stroke {r.stroke_m:.4f} m) "
        "the body's speed is zero, but the compressible oil still flows and the spool still "
        f"moves ({r.spool_velocity_m_s:+.4f} m/s), driving flow through P_n -> P_1 (lumped flows, "
        f"m^3/s: {flows}). Each group's pressure drop is set against the CFD at its lumped flow "
        "(flow2d up to its laminar reach, above it the stored OpenFOAM points of "
        f"{r.cfd_table_file}, as section stroke takes them; the annulus shares the spool holes' "
        "drop and the flow hole the damping holes'): gating check "
        "cfd54.max_compression_cfd_vs_lumped (1 %); each hole set's drop at this instant is "
        "checked against the CFD in section stroke (its 100 % instant, 10 %, gating inside the "
        "orifice law's L/d range), and counted there. With the body at "
        "rest the lower chamber is hydrostatic with P_n: the damping holes carry only the "
        "compressible oil's flow, and the oil decelerating in them takes "
        f"{r.inertial_dp_upstream_Pa / 1e6:+.4f} MPa (plug flow; the quasi-steady physical "
        "model carries none): gating check cfd54.max_compression_hydrostatic (1 %). Unlike the "
        "paper model, whose spool is seated at that instant, P_n is not the gas pressure: the "
        f"returning spool's flow takes {(r.p_inner_Pa - r.p_gas_Pa) / 1e6:+.4f} MPa through "
        "P_n -> P_1. The paper's 54 MPa is its laminar model's maximum compression, shown "
        "without gating (cfd54.max_compression_vs_paper).",
        "Not run for this model: the damping-hole transient, the one-piece valve and the "
        "laminar calibration table (R_eff / R_HP factors) of the paper model's section: they "
        "drive and fit the laminar model's inertance and factors.",
    )
