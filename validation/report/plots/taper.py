"""The figure of ``hpbuffer optimize-taper``: force against stroke of both tapers at the chosen
speeds, and the bore d(x) of both. Plotting only: every number comes in computed."""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from validation.report.plots.charts import plt, save

STYLES = {"linear": "--", "optimised": "-"}


def taper_figure(histories: dict[tuple[str, float], pd.DataFrame], bores: pd.DataFrame,
                 stroke_limit_m: float, path: Path) -> Path:
    """Two panels: force (kN) against stroke (m) per (taper, v0 in m/s) history, and the bore
    diameter d(x) (mm) of ``bores`` (columns ``stroke_m``, ``linear_diameter_m``,
    ``optimised_diameter_m``), with the allowed stroke ``stroke_limit_m`` marked."""
    fig, (left, right) = plt.subplots(1, 2, figsize=(11.0, 4.2))
    speeds = sorted({v0 for _, v0 in histories})
    colours = dict(zip(speeds, ("tab:blue", "tab:red", "tab:green", "tab:purple")))
    for (taper, v0), history in histories.items():
        compression = history[history["time_s"] <= _time_of_max_stroke(history)]
        left.plot(compression["stroke_m"], compression["force_N"] / 1e3, STYLES[taper],
                  color=colours[v0], label=f"{taper}, {v0:g} m/s")
    left.axvline(stroke_limit_m, color="k", lw=1, ls=":", label="allowed stroke")
    left.set_xlabel("stroke x (m)")
    left.set_ylabel("buffer force (kN)")
    left.set_title("Force against stroke (compression)")
    left.legend(fontsize=8)
    left.grid(True, alpha=0.3)
    for taper in ("linear", "optimised"):
        right.plot(bores["stroke_m"], bores[f"{taper}_diameter_m"] * 1e3, STYLES[taper],
                   color="k" if taper == "linear" else "tab:orange", label=taper)
    right.set_xlabel("stroke x (m)")
    right.set_ylabel("annular chamber bore d (mm)")
    right.set_title("Bore profile d(x)")
    right.legend(fontsize=8)
    right.grid(True, alpha=0.3)
    return save(fig, path)


def _time_of_max_stroke(history: pd.DataFrame) -> float:
    return float(history["time_s"].iloc[int(history["stroke_m"].to_numpy().argmax())])
