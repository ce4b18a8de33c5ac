"""Figures of an envelope (plotting only: every number comes in computed): histograms of the
reported metrics with their P50 and P99, and a map of overload and bottoming over landing speed
x mass."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from validation.envelope.statistics import QUANTILE_METRICS, Quantile

LABELS = {"overload_max_g": "peak overload (g)", "p_lower_max_Pa": "peak pressure (MPa)",
          "stroke_max_m": "maximum stroke (mm)"}
SCALES = {"overload_max_g": 1.0, "p_lower_max_Pa": 1e-6, "stroke_max_m": 1e3}
MAP_CELLS = 24


def _pyplot():
    import matplotlib  # plotting backend: loaded only by the functions that draw
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # plotting backend, as above
    return plt


def histograms(landings: pd.DataFrame, quantiles: dict[str, dict[str, Quantile]],
               path: Path) -> Path:
    """One histogram per QUANTILE_METRICS with its P50 and P99 marked; written to ``path``."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(QUANTILE_METRICS), figsize=(12, 3.6))
    for ax, metric in zip(axes, QUANTILE_METRICS):
        scale = SCALES[metric]
        ax.hist(landings[metric].dropna() * scale, bins=40, color="0.6")
        for name, q in quantiles[metric].items():
            ax.axvline(q.value * scale, color="C3" if name == "P99" else "C0",
                       label=f"{name} {q.value * scale:.4g}")
        ax.set_xlabel(LABELS[metric])
        ax.legend(fontsize=8)
    axes[0].set_ylabel("landings")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def speed_mass_map(landings: pd.DataFrame, path: Path) -> Path:
    """Mean peak overload and the fraction that bottomed out, on a grid of landing speed x
    mass; written to ``path``."""
    plt = _pyplot()
    speed, mass = landings["landing_speed_m_s"], landings["mass_kg"] / 1e3
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    panels = ((landings["overload_max_g"], "mean peak overload (g)", "viridis"),
              (landings["bottomed_out"].astype(float), "fraction bottomed out", "Reds"))
    for ax, (values, title, cmap) in zip(axes, panels):
        cells = ax.hexbin(speed, mass, C=values, gridsize=MAP_CELLS, reduce_C_function=np.mean,
                          cmap=cmap)
        fig.colorbar(cells, ax=ax, label=title)
        ax.set_xlabel("landing speed (m/s)")
        ax.set_ylabel("mass (t)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
