"""The touchdown speed at which each model bottoms out, against the vehicle's mass (the paper's
25 t +- 40 %), with the landings of two ``hpbuffer sweep`` runs over it: a figure and a table.
The bottoming speeds are the report's (validation.studies.predictions, section predictions),
bisected here to +- 0.01 m/s.

    hpbuffer sweep --count 120 --out /tmp/sweep_paper.csv
    hpbuffer sweep --params data/buffer_physical.toml --count 120 --out /tmp/sweep_physical.csv
    .venv/bin/python benchmarks/print_physical_sweep.py /tmp/sweep_paper.csv \
        /tmp/sweep_physical.csv --figure docs/figures/bottoming_speed.png
"""
from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib
import pandas as pd

import lumped
from lumped.datafile import PHYSICAL_BUFFER_PATH

from validation.studies.predictions import MASSES_KG, bottoming_speeds

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after the backend)

RESOLUTION_M_S = 0.01   # the bracket's half width: 0.02 m/s wide


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("sweeps", type=Path, nargs=2, metavar="CSV",
                        help="hpbuffer sweep output of the paper model, then the physical one")
    parser.add_argument("--figure", type=Path, default=None)
    args = parser.parse_args()
    models = {"paper model": lumped.load_buffer(),
              "physical model": lumped.load_buffer(PHYSICAL_BUFFER_PATH)}
    speeds = {name: [s.speed_m_s for s in bottoming_speeds(buffer, resolution_m_s=RESOLUTION_M_S)]
              for name, buffer in models.items()}
    print("touchdown speed (m/s) at which the landing bottoms out:")
    print("  mass (kg)      " + "  ".join(f"{m:8.0f}" for m in MASSES_KG))
    for name, values in speeds.items():
        print(f"  {name:14s} " + "  ".join(f"{v:8.3f}" for v in values))
    figure, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, (name, values), path in zip(axes, speeds.items(), args.sweeps):
        sweep = pd.read_csv(path)
        ok = sweep[sweep["error"].isna()]
        bottomed = ok["bottomed_out"].astype(bool)
        ax.scatter(ok["mass_kg"][~bottomed] / 1e3, ok["v0_m_s"][~bottomed], s=10, c="tab:blue",
                   label="stops within the stroke")
        ax.scatter(ok["mass_kg"][bottomed] / 1e3, ok["v0_m_s"][bottomed], s=10, c="tab:red",
                   label="bottoms out")
        ax.plot([m / 1e3 for m in MASSES_KG], values, "k-o", label="bottoming speed")
        ax.axhline(3.0, color="grey", lw=0.8, ls=":")
        ax.axhline(5.0, color="grey", lw=0.8, ls=":")
        ax.set_title(f"{name} ({len(ok)} landings, {len(sweep) - len(ok)} failed)")
        ax.set_xlabel("vehicle mass (t)")
    axes[0].set_ylabel("touchdown speed v0 (m/s)")
    axes[0].legend(loc="upper right", fontsize=8)
    figure.tight_layout()
    if args.figure:
        figure.savefig(args.figure, dpi=120)
        print(f"wrote {args.figure}")


if __name__ == "__main__":
    main()
