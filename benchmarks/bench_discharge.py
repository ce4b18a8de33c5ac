"""Cost of each Re point of the orifice's C_d(Re) sweep against the creeping solve on the same mesh.

Run:  .venv/bin/python benchmarks/bench_discharge.py [--repeats 3] [--length-over-diameter 2]
      [--cells-per-radius 16] [--downstream-radii 40] [--newton both|krylov|chord]
      [--case orifice|annulus] [--json]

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
C_d between the two algorithms. ``--case annulus``: instead the annulus gap of
tests/flow2d/test_discharge.py (r_i = 2 mm, r_o = 2.5 mm, 100 mm long, 32 x 200 cells, the inner
wall sliding at 2 m/s) swept in Re = rho V 2 (r_o - r_i) / mu over the same list; the reference
is the creeping solve of that mesh with the wall at rest (with it sliding the flow is not
creeping at any inlet flow: its wall Re is 57), and its resistance between the developed planes
stands in for C_d. Not a test.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import time

import math

from flow2d.cases import annulus_case, case_resistance
from flow2d.continuation import sweep_in_flow
from flow2d.discharge import OrificeGeometry, orifice_sweep
from flow2d.solver import SolverSettings, solve_steady
from lumped.passages import discharge_coefficient

RADIUS_m, MU_Pa_s, RHO_kg_m3 = 0.5e-3, 0.031, 890.0
REYNOLDS = (1.0, 10.0, 100.0, 300.0, 1000.0, 2000.0)
ANNULUS = dict(inner_radius_m=2e-3, outer_radius_m=2.5e-3, length_m=100e-3,
               viscosity_Pa_s=MU_Pa_s, density_kg_m3=RHO_kg_m3, cells_across=32,
               cells_along=200)
ANNULUS_WALL_SPEED_m_s = 2.0
ALGORITHMS = {"krylov": SolverSettings(frozen_krylov=True),
              "chord": SolverSettings(frozen_krylov=False)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--length-over-diameter", type=float, default=2.0)
    parser.add_argument("--cells-per-radius", type=int, default=16)
    parser.add_argument("--downstream-radii", type=float, default=40.0)
    parser.add_argument("--newton", choices=("both", "krylov", "chord"), default="both")
    parser.add_argument("--case", choices=("orifice", "annulus"), default="orifice")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    creeping_problem, sweep, out = (_annulus(args) if args.case == "annulus"
                                    else _orifice(args))
    names = list(ALGORITHMS) if args.newton == "both" else [args.newton]
    load_before = os.getloadavg()
    creeping, times, sweeps = [], {name: [] for name in names}, {}
    for _ in range(args.repeats):
        problem = creeping_problem()
        started = time.perf_counter()
        solve_steady(problem)
        creeping.append(time.perf_counter() - started)
        for name in names:
            sweeps[name] = sweep(ALGORITHMS[name])
            times[name].append(sweeps[name]["wall_s"])
    creeping_s = statistics.median(creeping)
    out.update({"repeats": args.repeats, "creeping_median_s": creeping_s,
                "reynolds": list(REYNOLDS), "algorithms": {}})
    for name in names:
        per_point = [statistics.median(run[k] for run in times[name])
                     for k in range(len(REYNOLDS))]
        out["algorithms"][name] = {
            "point_median_s": per_point, "ratio_to_creeping": [t / creeping_s for t in per_point],
            "newton_evaluations": sweeps[name]["newton_evaluations"],
            out["value_name"]: sweeps[name]["values"]}
    if len(names) == 2:
        out["largest_relative_difference"] = max(
            abs(a / b - 1.0) for a, b in zip(*(sweeps[n]["values"] for n in names)))
    out["load_average_before"], out["load_average_after"] = load_before, os.getloadavg()
    print(json.dumps(out, indent=1) if args.json else _text(args, out))
    return 0


def _orifice(args):
    """(creeping problem maker, sweep of SolverSettings, the output's fixed entries)."""
    geometry = OrificeGeometry(RADIUS_m, 2.0 * args.length_over_diameter * RADIUS_m, MU_Pa_s,
                               RHO_kg_m3)
    downstream = args.downstream_radii * RADIUS_m
    case = geometry.case(1e-3, args.cells_per_radius, downstream)

    def sweep(settings):
        result = orifice_sweep(geometry, REYNOLDS, args.cells_per_radius, downstream, settings)
        if result.failure is not None:
            raise SystemExit(f"the sweep failed: {result.failure}")
        return {"wall_s": result.wall_s, "newton_evaluations": list(result.newton_iterations),
                "values": list(result.discharge_coefficient)}

    return (lambda: geometry.case(1e-3, args.cells_per_radius, downstream).problem, sweep,
            {"case": "orifice", "cells": case.problem.mesh.cell_count,
             "cells_per_radius": args.cells_per_radius,
             "length_over_diameter": args.length_over_diameter,
             "downstream_length_m": downstream, "value_name": "discharge_coefficient",
             "lichtarowicz": [discharge_coefficient(re, args.length_over_diameter)
                              for re in REYNOLDS]})


def _annulus_flow_m3_s(reynolds: float) -> float:
    """Q (m^3/s) at the gap's Re = rho V 2 (r_o - r_i) / mu."""
    ri, ro = ANNULUS["inner_radius_m"], ANNULUS["outer_radius_m"]
    return reynolds * MU_Pa_s * math.pi * (ro**2 - ri**2) / (RHO_kg_m3 * 2.0 * (ro - ri))


def _annulus(args):
    """As :func:`_orifice`, for the annulus gap with its inner wall sliding."""
    flows = [_annulus_flow_m3_s(re) for re in REYNOLDS]
    case = annulus_case(flow_rate_m3_s=flows[0], inner_wall_speed_m_s=ANNULUS_WALL_SPEED_m_s,
                        **ANNULUS)

    def sweep(settings):
        points = sweep_in_flow(case.problem, flows, 1.0 / flows[0], settings)
        return {"wall_s": [p.wall_s for p in points],
                "newton_evaluations": [p.newton_iterations for p in points],
                "values": [case_resistance(case, p.solution, "developed_start", "developed_end")
                           .resistance_Pa_s_per_m3 for p in points]}

    return (lambda: annulus_case(flow_rate_m3_s=_annulus_flow_m3_s(1e-3), **ANNULUS).problem,
            sweep, {"case": "annulus", "cells": case.problem.mesh.cell_count,
                    "wall_speed_m_s": ANNULUS_WALL_SPEED_m_s,
                    "value_name": "resistance_Pa_s_per_m3"})


def _text(args, out) -> str:
    if out["case"] == "orifice":
        lines = [f"orifice L/d = {args.length_over_diameter:g}, {out['cells']} cells "
                 f"({args.cells_per_radius} per radius), downstream {args.downstream_radii:g} a; "
                 f"creeping solve median {out['creeping_median_s']:.3f} s of {args.repeats}"]
    else:
        lines = [f"annulus gap, {out['cells']} cells, inner wall {out['wall_speed_m_s']:g} m/s; "
                 f"creeping solve (wall at rest) median {out['creeping_median_s']:.3f} s of "
                 f"{args.repeats}"]
    for name, res in out["algorithms"].items():
        lines.append(f" {name}:")
        for k, re in enumerate(REYNOLDS):
            value = res[out["value_name"]][k]
            text = (f"C_d {value:.6f}, Lichtarowicz et al. {out['lichtarowicz'][k]:.4f} "
                    f"({value / out['lichtarowicz'][k] - 1:+.1%})" if out["case"] == "orifice"
                    else f"R {value:.6e} Pa s/m3")
            lines.append(f"  Re {re:6g}: {res['point_median_s'][k]:.3f} s = "
                         f"{res['ratio_to_creeping'][k]:.2f} x creeping "
                         f"({res['newton_evaluations'][k]} Newton residuals), {text}")
    if "largest_relative_difference" in out:
        lines.append(f"largest relative difference of {out['value_name']} between the "
                     f"algorithms: {out['largest_relative_difference']:.1e}")
    lines.append(f"load average before {out['load_average_before'][0]:.2f}, "
                 f"after {out['load_average_after'][0]:.2f}")
    return "\n".join(lines)


if __name__ == "__main__":
    raise SystemExit(main())
