"""The C_d(Re) table and figure of ``hpbuffer orifice --reynolds`` (written atomically)."""
from __future__ import annotations

import csv
from pathlib import Path

from lumped.passages import creeping_hole_coefficient, discharge_coefficient

from validation.io.outputs import atomic_file

CSV_COLUMNS = ("reynolds", "discharge_coefficient", "gci_fine",
               "extrapolated_discharge_coefficient", "order", "resistance_Pa_s_per_m3", "dp_Pa")


def write_discharge_csv(path: str | Path, points: list[dict]) -> None:
    """One row per Re point with the columns CSV_COLUMNS (empty where a GCI has no value)."""
    with atomic_file(path) as tmp, open(tmp, "w", newline="", encoding="utf-8") as stream:
        writer = csv.writer(stream)
        writer.writerow(CSV_COLUMNS)
        for point in points:
            writer.writerow(["" if point[c] is None else repr(point[c]) for c in CSV_COLUMNS])


def creeping_discharge_coefficient(reynolds: float, length_over_diameter: float) -> float:
    """C_d of the creeping hole (Sampson + Poiseuille): dP = c mu V / (2 d) with
    c = 12 pi + 64 L/d (``lumped.passages.creeping_hole_coefficient``), so
    C_d = V / sqrt(2 dP / rho) = sqrt(Re / c)."""
    return (reynolds / creeping_hole_coefficient(length_over_diameter)) ** 0.5


def plot_discharge_curve(path: str | Path, points: list[dict], length_over_diameter: float) -> None:
    """C_d against Re (log axis) with the GCI as error bars, the creeping limit and the
    Lichtarowicz, Duggins & Markland (1965) correlation (quoted for L/d 2-10)."""
    import matplotlib  # plotting backend: loaded only when the figure is drawn
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # plotting backend: as above

    re = [p["reynolds"] for p in points]
    cd = [p["discharge_coefficient"] for p in points]
    err = [0.0 if p["gci_fine"] is None else p["gci_fine"] * p["discharge_coefficient"]
           for p in points]
    grid = [min(re) * (max(re) / min(re)) ** (k / 99) for k in range(100)]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.errorbar(re, cd, yerr=err, fmt="o", capsize=3, label="flow2d (GCI of the finest mesh)")
    ax.plot(grid, [creeping_discharge_coefficient(x, length_over_diameter) for x in grid], ":",
            label="creeping: Sampson + Poiseuille")
    ldm = "Lichtarowicz et al. (1965)" + ("" if 2.0 <= length_over_diameter <= 10.0
                                          else ", extrapolated")
    ax.plot(grid, [discharge_coefficient(x, length_over_diameter) for x in grid], "--", label=ldm)
    ax.set_xscale("log")
    ax.set_ylim(0.0, 1.0)
    ax.set_xlabel("hole Reynolds number rho V 2a / mu")
    ax.set_ylabel("discharge coefficient C_d")
    ax.set_title(f"orifice L/d = {length_over_diameter:g}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    with atomic_file(path) as tmp:
        fig.savefig(tmp, dpi=120, format=Path(path).suffix.lstrip(".").lower())
    plt.close(fig)
