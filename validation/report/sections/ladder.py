"""Section ``ladder``: the fidelity ladder from the paper's model to the physical one, one
option per rung, every headline metric at 3 and 5 m/s with each rung's change."""
from __future__ import annotations

import math

import pandas as pd

from validation.report.model import Figure, Section, Table
from validation.report.plots.physical import ladder_force_stroke
from validation.studies.ladder import (HEADLINE_METRICS, LADDER_RTOL, LADDER_T_END_S, SPEEDS_M_S,
                                       LadderResult, relative_change)

TITLE = "Physical model: fidelity ladder"
SCALE = {"N": (1e-3, "kN"), "Pa": (1e-6, "MPa")}


def rungs_frame(result: LadderResult) -> pd.DataFrame:
    """Each rung: what it switches on and the data-file entries it takes."""
    return pd.DataFrame([{"rung": r.label, "switches on": r.what,
                          "entries from data/buffer_physical.toml":
                              ", ".join(f"[{s}] {k}" for s, k in r.entries) or "(none)"}
                         for r in result.rungs])


def _column(label: str, unit: str) -> tuple[str, float]:
    factor, shown = SCALE.get(unit, (1.0, unit))
    return (f"{label} ({shown})" if shown else label), factor


def speed_frame(result: LadderResult, v0_m_s: float) -> pd.DataFrame:
    """Every headline metric of each rung at ``v0_m_s`` and its change from the rung below (%),
    with the Bernoulli ratio and the energy residual."""
    rows, previous = [], None
    for rung in result.rungs:
        landing = result.landing(rung.key, v0_m_s)
        row = {"rung": rung.label}
        for metric, label, unit in HEADLINE_METRICS:
            value = getattr(landing.metrics, metric)
            if metric == "bottomed_out":
                row[label] = "yes" if value else "no"
                continue
            name, factor = _column(label, unit)
            row[name] = value * factor
            row[f"{label} change (%)"] = (
                math.nan if previous is None
                else 100.0 * relative_change(value, getattr(previous.metrics, metric)))
        row["t_force_max (s)"] = landing.metrics.t_force_max_s
        row["v / v_Bernoulli max"] = landing.bernoulli_ratio_max
        row["energy residual"] = landing.metrics.energy_residual
        rows.append(row)
        previous = landing
    return pd.DataFrame(rows)


def _largest_changes(frame: pd.DataFrame) -> list[str]:
    """Per rung above the first: the metric it changes most, in words."""
    changes = [c for c in frame.columns if c.endswith("change (%)")]
    out = []
    for _, row in frame.iloc[1:].iterrows():
        values = row[changes].astype(float)
        column = values.abs().idxmax()
        out.append(f"{row['rung']}: {column.removesuffix(' change (%)')} "
                   f"{values[column]:+.1f} %")
    return out


def section(ctx, outcomes) -> Section:
    """The rungs, a table per speed, the force-stroke figure and the ladder's checks."""
    own = outcomes["ladder"]
    result: LadderResult = own.result
    tables = [Table("ladder_rungs", "The rungs: each one the previous plus one option",
                    rungs_frame(result))]
    paragraphs = [
        "Each rung is the one before with one option of the physical model switched on, its "
        "entries taken from data/buffer_physical.toml, so the last rung is that file and the "
        "first data/buffer.toml. An option comes with the dimensions the physical refit sized "
        "for it: the orifice law with the refit's holes (the paper model's 1.42 mm damping "
        "holes were fitted to the laminar law and stop an orifice-law buffer within 46 mm), the "
        "real gas with the refit's gas column. Every rung integrates at rtol "
        f"{LADDER_RTOL:g} (the paper model too, so that a change is physics, not the "
        f"tolerance) over {LADDER_T_END_S:g} s, 25 t. Changes are relative to the rung above "
        "in the table; a landing that bottoms out has its stroke clamped at the end of stroke.",
    ]
    curves = {}
    for v0 in SPEEDS_M_S:
        frame = speed_frame(result, v0)
        tables.append(Table(f"ladder_{v0:g}ms", f"Headline metrics at {v0:g} m/s", frame))
        paragraphs.append(f"At {v0:g} m/s the largest change of each rung: "
                          + "; ".join(_largest_changes(frame)) + ".")
        curves[v0] = [(rung.label, result.landing(rung.key, v0).stroke_m,
                       result.landing(rung.key, v0).force_N) for rung in result.rungs]
    path = ladder_force_stroke(curves, result.stroke_end_m,
                               ctx.figure_dir / "ladder_force_stroke.png")
    figures = (Figure("ladder_force_stroke", path,
                      "Force against stroke of every rung at 3 and 5 m/s"),)
    paragraphs.append(
        "Gating checks, each against an independent reference: every landing's energy "
        "balance; the Bernoulli bound of every passage once the orifice law is on; with rigid "
        "oil the force peaks at touchdown, with compressible oil it starts at P0 A_eff and "
        "peaks no earlier than mass conservation lets the lower chamber's pressure rise; the "
        "stiff-oil limit reproduces the rigid rung; the adiabatic real gas sits on CoolProp's "
        "isentrope at its density and, with heat to the wall, inside the second law's bracket.")
    return Section("ladder", TITLE, own.checks, tuple(tables), figures, tuple(paragraphs))
