"""Cost of each Re point of the orifice's C_d(Re) sweep against the creeping solve on the same mesh.

Run:  .venv/bin/python benchmarks/bench_discharge.py [--repeats 3] [--length-over-diameter 2]
      [--cells-per-radius 16] [--downstream-radii 40] [--json]

The mesh: ``flow2d.discharge.OrificeGeometry.case`` (the jet-graded orifice of
``hpbuffer orifice --reynolds``), a = 0.5 mm, the paper's oil. Measured in one run, alternating:
the creeping solve (Newton from rest at Re = 1e-3) and the sweep Re = 1, 10, 100, 300, 1000, 2000
(``flow2d.discharge.orifice_sweep``, each point by continuation from the one before, its
intermediate steps included). Printed: the median wall time of each and each point's median over
the creeping median, with C_d against the Lichtarowicz, Duggins & Markland (1965) correlation
(``lumped.passages.discharge_coefficient``). Not a test.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import time

from flow2d.discharge import OrificeGeometry, orifice_sweep
from flow2d.solver import solve_steady
from lumped.passages import discharge_coefficient

RADIUS_m, MU_Pa_s, RHO_kg_m3 = 0.5e-3, 0.031, 890.0
REYNOLDS = (1.0, 10.0, 100.0, 300.0, 1000.0, 2000.0)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--length-over-diameter", type=float, default=2.0)
    parser.add_argument("--cells-per-radius", type=int, default=16)
    parser.add_argument("--downstream-radii", type=float, default=40.0)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    geometry = OrificeGeometry(RADIUS_m, 2.0 * args.length_over_diameter * RADIUS_m, MU_Pa_s,
                               RHO_kg_m3)
    downstream = args.downstream_radii * RADIUS_m
    load_before = os.getloadavg()
    creeping, points, sweep = [], [], None
    for _ in range(args.repeats):
        case = geometry.case(1e-3, args.cells_per_radius, downstream)
        started = time.perf_counter()
        solve_steady(case.problem)
        creeping.append(time.perf_counter() - started)
        sweep = orifice_sweep(geometry, REYNOLDS, args.cells_per_radius, downstream)
        if sweep.failure is not None:
            raise SystemExit(f"the sweep failed: {sweep.failure}")
        points.append(sweep.wall_s)
    creeping_s = statistics.median(creeping)
    per_point = [statistics.median(run[k] for run in points) for k in range(len(REYNOLDS))]
    out = {"cells": sweep.cells, "cells_per_radius": args.cells_per_radius,
           "length_over_diameter": args.length_over_diameter,
           "downstream_length_m": downstream, "creeping_median_s": creeping_s,
           "reynolds": list(REYNOLDS), "point_median_s": per_point,
           "ratio_to_creeping": [t / creeping_s for t in per_point],
           "newton_evaluations": list(sweep.newton_iterations),
           "discharge_coefficient": list(sweep.discharge_coefficient),
           "lichtarowicz": [discharge_coefficient(re, args.length_over_diameter)
                            for re in REYNOLDS],
           "load_average_before": load_before, "load_average_after": os.getloadavg()}
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        print(f"orifice L/d = {args.length_over_diameter:g}, {sweep.cells} cells "
              f"({args.cells_per_radius} per radius), downstream {args.downstream_radii:g} a; "
              f"creeping solve median {creeping_s:.3f} s of {args.repeats}")
        for re, t, r, n, cd, ldm in zip(REYNOLDS, per_point, out["ratio_to_creeping"],
                                        sweep.newton_iterations, sweep.discharge_coefficient,
                                        out["lichtarowicz"]):
            print(f"  Re {re:6g}: {t:.3f} s = {r:.1f} x creeping ({n} Newton residuals), "
                  f"C_d {cd:.4f}, Lichtarowicz et al. {ldm:.4f} ({cd / ldm - 1:+.1%})")
        print(f"load average before {load_before[0]:.2f}, after {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
