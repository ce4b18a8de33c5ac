"""Figures of the stroke section (plotting only: every number comes in computed)."""
from __future__ import annotations

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.tri as mtri  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

from flow2d.output import wall_segments  # noqa: E402

from validation.report.plots.charts import save  # noqa: E402

MARKERS = {"flow2d": "o", "openfoam": "s", "held": "D", "transition": "x",
           "annulus_laminar": "^", "annulus_sst": "v", "annulus_transition": "+"}


def ratio_along_stroke(frame, tolerance: float, path: Path) -> Path:
    """ΔP_CFD / ΔP_lumped of each passage against time, both laws, the gating band shaded."""
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.0), sharey=False)
    for ax, column, title in ((axes[0], "ratio_physical",
                               "physical model's orifice law (annulus: its gap law)"),
                              (axes[1], "ratio_laminar",
                               "paper's laminar law (Hagen-Poiseuille; annulus: exact)")):
        for passage, rows in frame.groupby("passage"):
            line, = ax.plot(rows["time_s"] * 1e3, rows[column], "-", lw=1, label=passage)
            for source, part in rows.groupby("source"):
                ax.plot(part["time_s"] * 1e3, part[column], MARKERS.get(source, "."),
                        color=line.get_color(), ms=5)
        ax.axhspan(1 - tolerance, 1 + tolerance, color="g", alpha=0.12,
                   label=f"±{100 * tolerance:g} %")
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xlabel("time from touchdown (ms)")
        ax.set_ylabel("ΔP_CFD / ΔP_lumped")
        ax.set_yscale("log" if column == "ratio_laminar" else "linear")
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8, title="o flow2d  s OpenFOAM  D held  x transition\n"
                   "annulus (OpenFOAM): ^ laminar  v SST  + transitional", title_fontsize=7)
    fig.suptitle("CFD against the lumped laws along the 3 m/s compression (physical model)")
    return save(fig, path)


def hole_fields(panels, path: Path) -> Path:
    """Pressure fields beside each other: ``panels`` of (title, kind, data) with kind
    ``flow2d`` (a FlowSolution) or ``openfoam`` (dict of cell centres z_m, r_m and p_Pa)."""
    fig, axes = plt.subplots(len(panels), 1, figsize=(9.0, 2.9 * len(panels)), squeeze=False)
    for ax, (title, kind, data) in zip(axes[:, 0], panels):
        if kind == "flow2d":
            m = data.mesh
            zc, rc = np.meshgrid(m.zc_m, m.rc_m, indexing="ij")
            cs = ax.contourf(zc * 1e3, rc * 1e3, np.ma.masked_invalid(data.p_cells_Pa / 1e6),
                             levels=30, cmap="jet")
            ax.add_collection(LineCollection([s * 1e3 for s in wall_segments(data)],
                                             colors="k", linewidths=0.8))
        else:
            z, r, p = (np.asarray(data[k], dtype=float) for k in ("z_m", "r_m", "p_Pa"))
            triangulation = mtri.Triangulation(z * 1e3, r * 1e3)
            a, length = 0.5 * float(data["diameter_m"]), float(data["length_m"])
            zt, rt = z[triangulation.triangles].mean(axis=1), r[triangulation.triangles].mean(axis=1)
            solid = ((zt > 0.0) & (zt < length) & (rt > a)) | (
                np.ptp(z[triangulation.triangles], axis=1) > 0.25 * length)
            triangulation.set_mask(solid)
            cs = ax.tricontourf(triangulation, p / 1e6, levels=30, cmap="jet")
            ax.set_xlim(z.min() * 1e3, z.max() * 1e3)
        fig.colorbar(cs, ax=ax, label="p - p_outlet (MPa)")
        ax.set_title("\n".join(textwrap.wrap(title, 110)), fontsize=8)
        ax.set_ylabel("r (mm)")
    axes[-1, 0].set_xlabel("z (mm)")
    return save(fig, path)
