"""Section ``reynolds``: is each passage laminar over the stroke, as eq. 7 assumes?"""
from __future__ import annotations

import pandas as pd

from validation.report.model import Figure, Section, Table
from validation.report.plots.charts import reynolds_over_stroke

TITLE = "Reynolds validity over the stroke"


def section(ctx, outcomes) -> Section:
    """The Reynolds frame, validity rows and figure of each landing studied, with its checks."""
    own = outcomes["reynolds"]
    result = own.result
    tables, figures = [], []
    for landing in result.landings:
        tables.append(Table(f"reynolds_{landing.name}",
                            f"Reynolds numbers over the compression, {landing.name}",
                            landing.frame))
        figures.append(Figure(f"reynolds_{landing.name}", reynolds_over_stroke(
            landing.frame, result.limit, ctx.figure_dir / f"reynolds_{landing.name}.png"),
            f"Reynolds number of each passage against the stroke, landing {landing.name}"))
    validity = pd.DataFrame(list(result.rows))
    paras = ["Eq. 7 of the paper (Hagen-Poiseuille) holds only for laminar, developed flow. "
             "Each passage's Reynolds number rho V D_h / mu is taken from the lumped model's flows "
             f"over the compression stroke and compared with {result.limit:g}. A passage "
             "above the limit is outside the model's validity for that part of the stroke "
             "(non-gating findings); at the maximum stroke, where the paper's 54 MPa check sits, "
             "every passage must be laminar (gating checks)."]
    if not result.laminar_law:
        paras.append("This buffer's passages follow the orifice law, which holds over all Re: "
                     "the laminar limit is the paper's law's, not this model's, so none of these "
                     "checks gates here (the maximum compression is checked against the CFD in "
                     "section cfd54).")
    paras += [validity_sentence(validity[validity["landing"] == name])
              for name in validity["landing"].unique()]
    return Section("reynolds", TITLE, own.checks,
                   (Table("reynolds_validity", "Where the laminar law holds, per passage",
                          validity),) + tuple(tables), tuple(figures), tuple(paras))


def validity_sentence(rows: pd.DataFrame) -> str:
    """One sentence: from when on the whole network is laminar (how long before the maximum
    stroke), and Re at the maximum stroke."""
    name = rows["landing"].iloc[0]
    worst = rows.loc[rows["laminar_after_t_s"].idxmax()]
    peak = rows.loc[rows["re_max"].idxmax()]
    at_end = rows.loc[rows["re_at_stroke_max"].idxmax()]
    head = (f"Landing {name}: Re peaks at {peak['re_max']:.3g} ({peak['passage']}, "
            f"t = {peak['t_re_max_s']:.4f} s); ")
    t_max = worst["t_stroke_max_s"]
    if at_end["re_at_stroke_max"] > at_end["limit"]:
        return head + (f"the compression ends at t = {t_max:.5f} s with {at_end['passage']} "
                       f"still at Re = {at_end['re_at_stroke_max']:.3g}: the network is never "
                       "laminar as a whole.")
    return head + (f"every passage is laminar only after t = {worst['laminar_after_t_s']:.5f} s "
                   f"(last: {worst['passage']}, stroke {worst['laminar_after_stroke_m']:.4f} m), "
                   f"i.e. during the last {1e3 * (t_max - worst['laminar_after_t_s']):.2f} ms "
                   f"before the maximum stroke at t = {t_max:.5f} s, where the largest Re is "
                   f"{at_end['re_at_stroke_max']:.2g} ({at_end['passage']}).")
