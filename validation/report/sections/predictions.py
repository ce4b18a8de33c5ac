"""Section ``predictions``: what the physical model predicts that nobody fitted: the touchdown
speed at which each model bottoms out against the vehicle's mass, and the 5 m/s landing."""
from __future__ import annotations

import pandas as pd

from validation.report.model import Figure, Section, Table
from validation.report.plots.physical import bottoming_speed
from validation.studies.predictions import (ALL_IN_RANGE, BISECTION_RTOL, BRACKETED,
                                            SPEED_RANGE_M_S, SPEED_RESOLUTION_M_S,
                                            PredictionsResult)

TITLE = "Physical model: predictions nobody fitted"
FIVE_MS_METRICS = (("stroke_max_m", "stroke max (m)", 1.0), ("force_max_N", "force max (kN)", 1e-3),
                   ("p_lower_max_Pa", "p_lower max (MPa)", 1e-6),
                   ("p_gas_max_Pa", "p_gas max (MPa)", 1e-6),
                   ("overload_max_g", "overload max (g)", 1.0), ("efficiency", "efficiency", 1.0),
                   ("final_speed_m_s", "speed at the end (m/s)", 1.0))
REPORTED_5MS = {"p_lower_max_Pa": "p_oil_max_Pa", "overload_max_g": "overload_max_g"}


def shown_speed(speed) -> str:
    """A bottoming speed as text: the bracket's midpoint +- its half width, or what the range
    says."""
    low, high = SPEED_RANGE_M_S
    if speed.error:
        return f"failed: {speed.error}"
    if speed.status == BRACKETED:
        return f"{speed.speed_m_s:.2f} +- {0.5 * (speed.high_m_s - speed.low_m_s):.2f}"
    return f"<= {low:g} (all in range)" if speed.status == ALL_IN_RANGE else f"none up to {high:g}"


def bottoming_frame(result: PredictionsResult) -> pd.DataFrame:
    models = list(result.bottoming)
    rows = []
    for i, speed in enumerate(result.bottoming[models[0]]):
        row = {"mass (kg)": speed.mass_kg}
        for model in models:
            row[f"{model} (m/s)"] = shown_speed(result.bottoming[model][i])
        rows.append(row)
    return pd.DataFrame(rows)


def five_ms_frame(result: PredictionsResult) -> pd.DataFrame:
    rows = []
    for metric, label, factor in FIVE_MS_METRICS:
        row = {"metric": label}
        reported = REPORTED_5MS.get(metric)
        row["paper"] = (result.reported[reported][0] * factor if reported else float("nan"))
        for model, metrics in result.landing_5ms.items():
            row[model] = getattr(metrics, metric) * factor
        rows.append(row)
    rows.append({"metric": "bottomed out", "paper": "",
                 **{model: "yes" if m.bottomed_out else "no"
                    for model, m in result.landing_5ms.items()}})
    return pd.DataFrame(rows)


def section(ctx, outcomes) -> Section:
    own = outcomes["predictions"]
    result: PredictionsResult = own.result
    series = {model: ([s.mass_kg for s in speeds], [s.speed_m_s for s in speeds],
                      [0.5 * (s.high_m_s - s.low_m_s) for s in speeds])
              for model, speeds in result.bottoming.items()}
    path = bottoming_speed(series, ctx.figure_dir / "bottoming_speed.png", SPEED_RANGE_M_S)
    figure = Figure("bottoming_speed", path,
                    "Touchdown speed at which each model bottoms out, against the vehicle mass")
    five = {model: m for model, m in result.landing_5ms.items()}
    paragraphs = (
        "The touchdown speed at which a landing reaches the end of stroke, by bisection per mass "
        f"over {SPEED_RANGE_M_S[0]:g}-{SPEED_RANGE_M_S[1]:g} m/s to +- "
        f"{SPEED_RESOLUTION_M_S:g} m/s (rtol {BISECTION_RTOL:g}); `hpbuffer sweep` maps the whole "
        "(v0, mass) plane (benchmarks/print_physical_sweep.py draws both).",
        "At 5 m/s and 25 t: " + "; ".join(
            f"the {model} {'bottoms out' if m.bottomed_out else 'stops within the stroke'} with "
            f"p_lower {m.p_lower_max_Pa / 1e6:.1f} MPa, {m.overload_max_g:.1f} g"
            for model, m in five.items())
        + ". The paper reports about 100 MPa and about 10 g, two numbers that disagree with "
        "each other (docs/model.md, section 5); the comparisons do not gate.",
    )
    tables = (Table("bottoming_speed", "Touchdown speed that bottoms out", bottoming_frame(result)),
              Table("predictions_5ms", "The 5 m/s landing at 25 t", five_ms_frame(result)))
    return Section("predictions", TITLE, own.checks, tables, (figure,), paragraphs)
