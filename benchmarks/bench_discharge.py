"""Cost of each Re point of the orifice's C_d(Re) sweep against the creeping solve on the same mesh.

Run:  .venv/bin/python benchmarks/bench_discharge.py [--repeats 3] [--length-over-diameter 2]
      [--cells-per-radius 16] [--downstream-radii 40] [--newton both|krylov|chord] [--json]

The mesh: ``flow2d.discharge.OrificeGeometry.case`` (the jet-graded orifice of
``hpbuffer orifice --reynolds``), a = 0.5 mm, the paper's oil. Measured in one run, alternating:
the creeping solve (Newton from rest at Re = 1e-3, ``flow2d.solver.solve_steady``) and the
sweep Re = 1, 10, 100, 300, 1000, 2000 (``flow2d.discharge.orifice_sweep``, each point by
continuation from the one before, its intermediate steps included), by Newton-Krylov on a
frozen factorisation (``krylov``: ``SolverSettings.frozen_krylov``, the default) and/or by the
factorised/chord Newton of each single solve (``chord``: the algorithm before it). Printed: the
median wall time of each and each point's median over the creeping median, with C_d against
the Lichtarowicz, Duggins & Markland (1965) correlation
(``lumped.passages.discharge_coefficient``); with ``both``, the largest relative difference of
C_d between the two algorithms. Not a test.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import time

from flow2d.discharge import OrificeGeometry, orifice_sweep
from flow2d.solver import SolverSettings, solve_steady
from lumped.passages import discharge_coefficient

RADIUS_m, MU_Pa_s, RHO_kg_m3 = 0.5e-3, 0.031, 890.0
REYNOLDS = (1.0, 10.0, 100.0, 300.0, 1000.0, 2000.0)
ALGORITHMS = {"krylov": SolverSettings(frozen_krylov=True),
              "chord": SolverSettings(frozen_krylov=False)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--length-over-diameter", type=float, default=2.0)
    parser.add_argument("--cells-per-radius", type=int, default=16)
    parser.add_argument("--downstream-radii", type=float, default=40.0)
    parser.add_argument("--newton", choices=("both", "krylov", "chord"), default="both")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    geometry = OrificeGeometry(RADIUS_m, 2.0 * args.length_over_diameter * RADIUS_m, MU_Pa_s,
                               RHO_kg_m3)
    downstream = args.downstream_radii * RADIUS_m
    names = list(ALGORITHMS) if args.newton == "both" else [args.newton]
    load_before = os.getloadavg()
    creeping, times, sweeps = [], {name: [] for name in names}, {}
    for _ in range(args.repeats):
        case = geometry.case(1e-3, args.cells_per_radius, downstream)
        started = time.perf_counter()
        solve_steady(case.problem)
        creeping.append(time.perf_counter() - started)
        for name in names:
            sweep = orifice_sweep(geometry, REYNOLDS, args.cells_per_radius, downstream,
                                  ALGORITHMS[name])
            if sweep.failure is not None:
                raise SystemExit(f"the {name} sweep failed: {sweep.failure}")
            times[name].append(sweep.wall_s)
            sweeps[name] = sweep
    creeping_s = statistics.median(creeping)
    out = {"cells": sweeps[names[0]].cells, "cells_per_radius": args.cells_per_radius,
           "length_over_diameter": args.length_over_diameter,
           "downstream_length_m": downstream, "repeats": args.repeats,
           "creeping_median_s": creeping_s, "reynolds": list(REYNOLDS),
           "lichtarowicz": [discharge_coefficient(re, args.length_over_diameter)
                            for re in REYNOLDS], "algorithms": {}}
    for name in names:
        per_point = [statistics.median(run[k] for run in times[name])
                     for k in range(len(REYNOLDS))]
        out["algorithms"][name] = {
            "point_median_s": per_point, "ratio_to_creeping": [t / creeping_s for t in per_point],
            "newton_evaluations": list(sweeps[name].newton_iterations),
            "discharge_coefficient": list(sweeps[name].discharge_coefficient)}
    if len(names) == 2:
        out["largest_relative_cd_difference"] = max(
            abs(a / b - 1.0) for a, b in zip(*(sweeps[n].discharge_coefficient for n in names)))
    out["load_average_before"], out["load_average_after"] = load_before, os.getloadavg()
    print(json.dumps(out, indent=1) if args.json else _text(args, out))
    return 0


def _text(args, out) -> str:
    lines = [f"orifice L/d = {args.length_over_diameter:g}, {out['cells']} cells "
             f"({args.cells_per_radius} per radius), downstream {args.downstream_radii:g} a; "
             f"creeping solve median {out['creeping_median_s']:.3f} s of {args.repeats}"]
    for name, res in out["algorithms"].items():
        lines.append(f" {name}:")
        for re, t, r, n, cd, ldm in zip(REYNOLDS, res["point_median_s"], res["ratio_to_creeping"],
                                        res["newton_evaluations"], res["discharge_coefficient"],
                                        out["lichtarowicz"]):
            lines.append(f"  Re {re:6g}: {t:.3f} s = {r:.2f} x creeping ({n} Newton residuals), "
                         f"C_d {cd:.6f}, Lichtarowicz et al. {ldm:.4f} ({cd / ldm - 1:+.1%})")
    if "largest_relative_cd_difference" in out:
        lines.append(f"largest relative C_d difference between the algorithms: "
                     f"{out['largest_relative_cd_difference']:.1e}")
    lines.append(f"load average before {out['load_average_before'][0]:.2f}, "
                 f"after {out['load_average_after'][0]:.2f}")
    return "\n".join(lines)


if __name__ == "__main__":
    raise SystemExit(main())
