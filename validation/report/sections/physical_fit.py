"""Section ``physical_fit``: the physical model's reproduction at 3 m/s beside the paper
model's, on the targets of both fits, with the residuals the physical fit stored and the
reason for the targets it cannot meet."""
from __future__ import annotations

import pandas as pd

from validation.report.model import Section, Table
from validation.studies.physical_fit import PhysicalFitResult

TITLE = "Physical model: reproduction at 3 m/s (the refit)"


def targets_frame(result: PhysicalFitResult) -> pd.DataFrame:
    """Target, paper, both models, tolerance and the physical model's residuals (today's and
    the stored fit's), in tolerances."""
    return pd.DataFrame([{
        "target": row.metric, "paper": row.paper, "where": row.where,
        "paper model": row.paper_model, "physical model": row.physical_model,
        "paper model deviation (%)": 100.0 * (row.paper_model / row.paper - 1.0),
        "physical model deviation (%)": 100.0 * (row.physical_model / row.paper - 1.0),
        "tolerance (%)": 100.0 * row.tolerance,
        "physical residual (tolerances)": row.residual,
        "stored fit residual (tolerances)": row.residual_stored,
        "met": "yes" if abs(row.residual) <= 1.0 else "no"} for row in result.rows])


def unmet_sentence(result: PhysicalFitResult) -> str:
    """The targets the refit does not meet, with their numbers, and why."""
    unmet = [row for row in result.rows if abs(row.residual) > 1.0]
    if not unmet:
        return "The physical model meets every target within its tolerance."
    listed = "; ".join(f"{row.metric} {row.physical_model:.4g} against {row.paper:.4g} "
                       f"({row.residual:+.2f} tolerances)" for row in unmet)
    same_sign = len({row.residual > 0 for row in unmet}) == 1
    return (f"Not met: {listed}. " + ("All residuals have one sign: the physical buffer "
            "strokes further and pushes harder than the paper's. " if same_sign else "")
            + f"The reason is its efficiency: the paper's own stroke and force need "
            f"eta >= {result.efficiency_needed:.3f} (the energy bound (1/2 m v0^2 + m g s) / "
            f"(F s) at the paper's s and F), and the physical model reaches "
            f"{result.physical.efficiency:.3f}: a fixed orifice's force goes with v^2, so it "
            "peaks at touchdown and falls as the buffer slows, while the nearly adiabatic real "
            "gas stiffens only at the end, and the force curve sags between its two peaks.")


def section(ctx, outcomes) -> Section:
    """The targets table, the stored fit's summary and the non-gating checks."""
    own = outcomes["physical_fit"]
    result: PhysicalFitResult = own.result
    report = result.fit_report
    values = ", ".join(f"{key} = {value:.6g}" for key, value in report.get("values", {}).items())
    paragraphs = (
        "The physical model is data/buffer_physical.toml (every option on) with its holes and "
        "gas column refitted by `hpbuffer fit --model physical --write` to the same five 3 m/s "
        f"targets as the paper model's fit ({result.fit_report_path}: {values}; cost "
        f"{report.get('cost', float('nan')):.4g}). Its landing here is the ladder's last rung, "
        "the paper model's its first (both at rtol 1e-7).",
        unmet_sentence(result),
        f"It is physically consistent: its largest passage velocity is "
        f"{result.bernoulli_ratio_max:.3f} of the Bernoulli speed sqrt(2 dP / rho) (the fit "
        f"stored {report.get('hole_velocity_over_bernoulli_max', float('nan')):.3f}; the paper "
        f"model's laminar passages reach {result.paper_bernoulli_ratio_max:.1f} times it). The "
        "comparisons with the paper do not gate: what the orifice law cannot meet is a limit "
        "of the model.",
    )
    table = Table("physical_fit_targets", "The 3 m/s targets: paper, paper model, physical model",
                  targets_frame(result))
    return Section("physical_fit", TITLE, own.checks, (table,), (), paragraphs)
