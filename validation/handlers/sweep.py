"""``hpbuffer sweep``: many landings over touchdown speed and mass, in parallel, as CSV."""
from __future__ import annotations

import argparse
import math
import os
import sys
import time

import numpy as np
import pandas as pd
from scipy.stats import qmc

from lumped import ParameterError, load_buffer
from lumped.plant import min_landing_mass_kg

from validation.io.cluster import (DEFAULT_BATCH_SIZE, LOCAL, check_scheduler, run_batches,
                                   split_cases)
from validation.io.outputs import check_output_file

SWEEP_COLUMNS = ("v0_m_s", "mass_kg", "error")
"""The first columns of the CSV: the landing's touchdown speed and mass, and its error."""


def design(count: int, v0_range, mass_range, seed: int = 0) -> np.ndarray:
    """(count, 2) array of (v0 in m/s, mass in kg) on a scrambled Halton sequence."""
    for name, (low, high) in (("--v0-range", v0_range), ("--mass-range", mass_range)):
        if not (math.isfinite(low) and math.isfinite(high) and 0 < low < high):
            raise ParameterError(f"{name} must be two finite positive numbers MIN < MAX, got "
                                 f"{low!r} {high!r}")
    if count < 1:
        raise ParameterError("--count must be at least 1")
    if seed < 0:
        raise ParameterError(f"--seed must be a whole number >= 0, got {seed!r}")
    unit = qmc.Halton(d=2, seed=seed).random(count)
    return qmc.scale(unit, [v0_range[0], mass_range[0]], [v0_range[1], mass_range[1]])


def sweep_cases(points: np.ndarray, damper: str, t_end: float) -> pd.DataFrame:
    """The case table of lumped.simulate_many: one row per (v0, mass) of ``points``."""
    return pd.DataFrame({"v0": points[:, 0].astype(float), "mass": points[:, 1].astype(float),
                         "damper": damper, "t_end": float(t_end)})


def run_sweep(buffer, points: np.ndarray, damper: str, t_end: float, jobs: int,
              progress: bool = True, scheduler: str = LOCAL,
              batch_size: int = DEFAULT_BATCH_SIZE) -> pd.DataFrame:
    """Simulate every (v0, mass) of ``points`` on ``scheduler`` (validation.io.cluster); rows
    in the order of ``points``: v0_m_s, mass_kg, error, then the flat metrics (empty for a
    landing that failed, its message in ``error``)."""
    cases = sweep_cases(points, damper, t_end)
    metrics = run_batches(buffer, split_cases(cases, batch_size), scheduler, jobs, progress)
    table = pd.concat([pd.DataFrame({"v0_m_s": cases["v0"], "mass_kg": cases["mass"]}),
                       metrics], axis=1)
    first = list(SWEEP_COLUMNS)
    return table[first + [c for c in table.columns if c not in first]].reset_index(drop=True)


def run(args: argparse.Namespace) -> int:
    buffer = load_buffer(args.params)  # one clear error before any worker starts
    if args.jobs < 1:
        raise ParameterError(f"--jobs must be at least 1, got {args.jobs}")
    check_scheduler(args.scheduler)
    if args.batch_size < 1:
        raise ParameterError(f"--batch-size must be at least 1, got {args.batch_size}")
    check_output_file(args.out, "--out", (".csv",))
    lightest = min_landing_mass_kg(buffer)
    if args.mass_range[0] <= lightest:
        raise ParameterError(f"--mass-range starts at {args.mass_range[0]:g} kg, not above "
                             f"{lightest:.0f} kg, the vehicle mass whose weight equals the gas "
                             f"preload P0 A_eff ({args.params}): the buffer would not compress")
    points = design(args.count, args.v0_range, args.mass_range, args.seed)
    start = time.perf_counter()
    table = run_sweep(buffer, points, args.damper, args.t_end, args.jobs,
                      progress=not args.no_progress, scheduler=args.scheduler,
                      batch_size=args.batch_size)
    wall = time.perf_counter() - start
    tmp = args.out.with_name(f".{args.out.name}.tmp")
    table.to_csv(tmp, index=False)
    os.replace(tmp, args.out)
    failed = table["error"] != ""
    done = table[~failed]
    bottomed = int(done["bottomed_out"].astype(bool).sum())
    unsettled = int((~done["settled"].astype(bool) & ~done["bottomed_out"].astype(bool)).sum())
    print(f"{len(table)} landings in {wall:.1f} s ({_where(args)}); {bottomed} bottomed out "
          f"and {unsettled} not settled by --t-end (static columns empty for both); "
          f"wrote {args.out}")
    if failed.any():
        first = table[failed].iloc[0]
        print(f"WARNING: {int(failed.sum())} landings failed (column 'error'; empty metrics), "
              f"first at v0 = {first['v0_m_s']:.4g} m/s, mass = {first['mass_kg']:.6g} kg: "
              f"{first['error']}", file=sys.stderr)
        return 1
    return 0


def _where(args) -> str:
    if args.scheduler != LOCAL:
        return f"on {args.scheduler}"
    return "in this process" if args.jobs == 1 else f"{args.jobs} local workers"
