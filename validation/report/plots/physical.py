"""Figures of the physical model's sections: the ladder's force-stroke curves and the touchdown
speed at which each model bottoms out. Plotting only: every number comes in computed."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from validation.report.plots.charts import plt, save


def ladder_force_stroke(curves: dict, stroke_end_m: float, path: Path) -> Path:
    """Force against stroke of every rung, one panel per touchdown speed.

    Parameters
    ----------
    curves : dict
        ``{v0 in m/s: [(rung label, stroke in m, force in N), ...]}``, rungs in order.
    stroke_end_m : float
        The end of stroke (a vertical line).
    path : Path
    """
    fig, axes = plt.subplots(1, len(curves), figsize=(6.0 * len(curves), 4.4), squeeze=False)
    for ax, (v0, rungs) in zip(axes[0], curves.items()):
        for label, stroke, force in rungs:
            ax.plot(np.asarray(stroke) * 1e3, np.asarray(force) / 1e3, lw=1.2, label=label)
        ax.axvline(stroke_end_m * 1e3, color="k", ls=":", lw=0.8, label="end of stroke")
        ax.set_title(f"{v0:g} m/s, 25 t")
        ax.set_xlabel("stroke x (mm)")
        ax.set_ylabel("buffer force F (kN)")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=8, loc="upper left")
    return save(fig, path)


def bottoming_speed(series: dict, path: Path, speed_range) -> Path:
    """Touchdown speed at which each model bottoms out against the vehicle's mass.

    Parameters
    ----------
    series : dict
        ``{model: (masses in kg, speeds in m/s, bracket half-widths in m/s)}``; NaN where the
        range holds no bottoming speed.
    path : Path
    speed_range : (float, float)
        The bisection's range (its ends drawn as lines).
    """
    fig, ax = plt.subplots(figsize=(7.0, 4.2))
    for model, (masses, speeds, half) in series.items():
        ax.errorbar(np.asarray(masses) / 1e3, speeds, yerr=half, marker="o", capsize=3,
                    label=model)
    for speed in speed_range:
        ax.axhline(speed, color="grey", lw=0.8, ls=":")
    ax.axvline(25.0, color="grey", lw=0.8, ls="--", label="the paper's 25 t")
    ax.set_xlabel("vehicle mass m_r (t)")
    ax.set_ylabel("touchdown speed that bottoms out (m/s)")
    ax.set_title("Landings faster than the curve reach the end of stroke")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return save(fig, path)
