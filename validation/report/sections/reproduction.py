"""Section ``reproduction``: the model against every number the paper reports, with the
paper's figures redrawn from the landings."""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from validation.checks.record import Check
from validation.report.model import Figure, Section, Table
from validation.report.plots.paper import paper_figures


def checks_table(checks) -> pd.DataFrame:
    """The reproduction table: quantity, paper, model, deviation, tolerance, pass."""
    rows = []
    for c in checks:
        rows.append({"check": c.name, "quantity": c.quantity, "paper": c.reference,
                     "model": c.value, "deviation": deviation(c), "tolerance": c.tolerance,
                     "kind": c.tolerance_kind, "unit": c.unit,
                     "pass": "yes" if c.passed else ("NO" if c.gating else "no (see note)"),
                     "source": c.reference_source, "note": c.note})
    return pd.DataFrame(rows)


def deviation(check: Check) -> float:
    """Model minus paper: absolute for an absolute tolerance, else relative to the paper."""
    if check.tolerance_kind == "absolute":
        return check.value - check.reference
    return (check.value - check.reference) / check.reference


def section(ctx, outcomes) -> Section:
    """The reproduction checks, their table and the paper's Figs. 5-9 and 11-12."""
    own = outcomes["reproduction"]
    paths = paper_figures(ctx.figure_dir / "paper", own.result.landings)
    figures = tuple(Figure(name, Path(path), name.replace("_", " "))
                    for name, path in paths.items())
    table = Table("reproduction", "Model against the paper", checks_table(own.checks))
    paras = ("Model against every number the paper reports (data/paper_reported.toml); "
             "Table 2 compares the variable damper with the two fixed ones.",)
    if ctx.calibration is not None:
        paras += (f"The landings use the calibration {ctx.calibration_path}.",)
    if ctx.physical:
        paras += ("This buffer is of the physical model: the paper's numbers are its laminar "
                  "model's landings, so they are shown without gating here (the physical "
                  "model's refit to them is section physical_fit's); the energy bound still "
                  "gates.",)
    return Section("reproduction", "Paper reproduction", own.checks, (table,), figures, paras)
