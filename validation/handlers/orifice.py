"""``hpbuffer orifice``: laminar flow through a chamber - hole - chamber orifice (flow2d)."""
from __future__ import annotations

import argparse
import math
import time

from flow2d.cases import case_resistance, orifice_case, run as run_case
from flow2d.cases.grading import cells_per_radius_at
from flow2d.continuation import sweep_in_flow
from flow2d.convergence import cell_size_m, grid_convergence_index
from flow2d.discharge import (DOWNSTREAM_LENGTH_TOLERANCE, LAMINAR_MAX_REYNOLDS,
                              OrificeGeometry, discharge_curve, downstream_length_study)
from flow2d.errors import CaseError, MeshSizeError, SolverError
from flow2d.output import plot_fields, write_vtk
from lumped.passages import hagen_poiseuille_resistance, hole_reynolds

from validation.commands import too_fine
from validation.handlers import oil_of, print_result
from validation.io.discharge import plot_discharge_curve, write_discharge_csv
from validation.io.outputs import (FIELD_SUFFIXES, FIGURE_SUFFIXES, TABLE_SUFFIXES,
                                   check_output_file)
from validation.references.formulas import sampson_poiseuille_resistance

# Coarser meshes of a GCI study: cells per hole radius divided by sqrt(2) and by 2.
GCI_COARSENING = (1.0, math.sqrt(2.0), 2.0)
# Up to this hole Re a single solve keeps the downstream chamber as given (default: the
# upstream chamber's length) and the default mesh: the flow is creeping, and doubling the
# chamber adds only its own Poiseuille loss (0.03 % of R at L/a = 2), far below
# DOWNSTREAM_LENGTH_TOLERANCE; above it the length is doubled until R settles, on the mesh
# graded for a jet (``orifice_case(..., jet_grading=True)``).
FIXED_LENGTH_MAX_REYNOLDS = 10.0


def _check_inputs(args) -> None:
    """One clear error naming the option: dimensions and flow rate must be positive."""
    for option in ("radius", "length", "chamber_radius", "chamber_length", "downstream_length",
                   "viscosity", "density", "flow_rate"):
        value = getattr(args, option)
        if value is not None and not (math.isfinite(value) and value > 0.0):
            raise CaseError(f"--{option.replace('_', '-')} must be a positive number, got {value!r}")
    if args.chamber_radius is not None and args.chamber_radius <= args.radius:
        raise CaseError(f"--chamber-radius ({args.chamber_radius}) must exceed --radius ({args.radius})")
    if args.refine < 0:
        raise CaseError(f"--refine must be >= 0, got {args.refine}")
    check_output_file(args.vtk, "--vtk", FIELD_SUFFIXES)
    check_output_file(args.plot, "--plot", FIGURE_SUFFIXES)
    check_output_file(args.csv, "--csv", TABLE_SUFFIXES)
    if args.reynolds is None:
        if args.csv is not None:
            raise CaseError("--csv needs --reynolds (it writes C_d(Re))")
    elif args.vtk is not None:
        raise CaseError("--vtk applies to one flow (--flow-rate), not to --reynolds")


def _reynolds_list(text: str) -> tuple[float, ...]:
    """The numbers of ``--reynolds`` (CaseError naming the option if one is not a number)."""
    try:
        return tuple(float(item) for item in text.split(",") if item.strip())
    except ValueError:
        raise CaseError(f"--reynolds must be comma-separated numbers, got {text!r}") from None


def _geometry(args) -> OrificeGeometry:
    return OrificeGeometry(args.radius, args.length, args.viscosity, args.density,
                           args.chamber_radius, args.chamber_length)


def _case(args, cells_per_radius=None, downstream_length_m=None, jet_grading=False):
    ld = args.downstream_length if downstream_length_m is None else downstream_length_m
    return orifice_case(args.radius, args.length, args.flow_rate, viscosity_Pa_s=args.viscosity,
                        density_kg_m3=args.density, chamber_radius_m=args.chamber_radius,
                        chamber_length_m=args.chamber_length, refine=args.refine,
                        cells_per_radius=cells_per_radius, downstream_length_m=ld,
                        jet_grading=jet_grading)


def _solve(case, reynolds: float):
    """Solution and resistance of ``case``: Newton from rest, else continuation in the flow
    (``flow2d.continuation.sweep_in_flow``) from Re 1 up to ``reynolds``."""
    try:
        return run_case(case)
    except SolverError:
        if reynolds <= 1.0:
            raise
    q = case.parameters["flow_rate_m3_s"]
    points = sweep_in_flow(case.problem, [q / reynolds, q], reynolds / q)
    return points[-1].solution, case_resistance(case, points[-1].solution)


def _gci(args, fine_case, fine_result, reynolds) -> dict:

    n_fine = fine_case.parameters["cells_per_radius"]
    ld = fine_case.parameters["downstream_length_m"]
    jet = fine_case.parameters["jet_grading"]
    results = [fine_result]
    for factor in GCI_COARSENING[1:]:
        results.append(_solve(_case(args, max(2, round(n_fine / factor)), ld, jet),
                              reynolds)[1])
    area = 1.0  # h ratios only need a common area
    h = [cell_size_m(area, r.cells) for r in results]
    phi = [r.resistance_Pa_s_per_m3 for r in results]
    g = grid_convergence_index(h, phi)
    return {"order": g.order, "extrapolated_Pa_s_per_m3": g.extrapolated, "gci_fine": g.gci_fine,
            "gci_coarse": g.gci_coarse, "asymptotic_ratio": g.asymptotic_ratio,
            "in_asymptotic_range": g.in_asymptotic_range(), "cells": [r.cells for r in results],
            "resistances_Pa_s_per_m3": phi, "refinement_ratios": [g.refinement_ratio_21,
                                                                   g.refinement_ratio_32]}


def _downstream_length(args, reynolds: float) -> tuple[float | None, dict]:
    """The downstream length to solve with (None: the case's default) and what the JSON says
    about it: given, default (creeping), or found by doubling (lengths and changes)."""
    if args.downstream_length is not None:
        return args.downstream_length, {"downstream_length_source": "given"}
    if reynolds <= FIXED_LENGTH_MAX_REYNOLDS:
        return None, {"downstream_length_source": "default (creeping flow)"}
    # continued from Re 1: Newton from rest does not reach Re ~ 1e3
    study = downstream_length_study(_geometry(args), (1.0, reynolds),
                                    cells_per_radius_at(args.refine))
    return study.downstream_length_m, _study_json(study)


def _study_json(study) -> dict:
    return {"downstream_length_source": "doubled until R changes by < "
                                        f"{DOWNSTREAM_LENGTH_TOLERANCE:.1%}",
            "downstream_lengths_tried_m": list(study.lengths_m),
            "downstream_length_changes": list(study.changes)}


def run(args: argparse.Namespace) -> int:
    """Solve the orifice (with --gci also two coarser meshes; with --reynolds the C_d(Re)
    sweep); print or --json the results."""
    viscosity, density = oil_of(args)
    args = argparse.Namespace(**{**vars(args), "viscosity": viscosity, "density": density})
    _check_inputs(args)
    if args.reynolds is not None:
        return _run_sweep(args)
    start = time.perf_counter()
    reynolds = hole_reynolds(args.flow_rate, 2.0 * args.radius, args.density, args.viscosity, 1)
    if reynolds > LAMINAR_MAX_REYNOLDS:
        raise SolverError(f"the hole runs at Re = rho V 2a / mu = {reynolds:.3g}, above the "
                          f"steady laminar range (Re up to {LAMINAR_MAX_REYNOLDS:g}); a lower "
                          "--flow-rate or a more viscous oil")
    try:   # a mesh too fine is counted from --refine before any array exists
        downstream, length_info = _downstream_length(args, reynolds)
        case = _case(args, downstream_length_m=downstream,
                     jet_grading=reynolds > FIXED_LENGTH_MAX_REYNOLDS)
    except MeshSizeError as error:
        raise too_fine("--refine", args.refine, error) from None
    try:
        solution, result = _solve(case, reynolds)
    except SolverError as error:
        raise SolverError(f"{error}; the hole runs at Re = rho V 2a / mu = {reynolds:.3g} "
                          "(a lower --flow-rate, a more viscous oil, or a longer "
                          "--downstream-length)") from None
    wall_s = time.perf_counter() - start
    p = case.parameters
    out = {"resistance_Pa_s_per_m3": result.resistance_Pa_s_per_m3, "dp_Pa": result.dp_Pa,
           "flow_rate_m3_s": result.flow_rate_m3_s,
           "hagen_poiseuille_Pa_s_per_m3": hagen_poiseuille_resistance(
               2.0 * p["radius_m"], p["length_m"], p["viscosity_Pa_s"]),
           "sampson_poiseuille_Pa_s_per_m3": sampson_poiseuille_resistance(
               p["radius_m"], p["length_m"], p["viscosity_Pa_s"]),
           "chambers_hagen_poiseuille_Pa_s_per_m3": hagen_poiseuille_resistance(
               2.0 * p["chamber_radius_m"], p["chamber_length_m"] + p["downstream_length_m"],
               p["viscosity_Pa_s"]),
           "reynolds": result.reynolds, "cells": result.cells, "wall_s": wall_s,
           "dp_planes_z_m": [result.upstream_z_m, result.downstream_z_m],
           "downstream_length_m": p["downstream_length_m"], **length_info}
    if args.gci:
        out["gci"] = _gci(args, case, result, reynolds)
    if args.vtk:
        write_vtk(solution, args.vtk)
    if args.plot:
        plot_fields(solution, args.plot, title=f"orifice a={p['radius_m']:g} m, L={p['length_m']:g} m")
    print_result(out, args.json)
    return 0


def _run_sweep(args) -> int:
    """``--reynolds``: C_d(Re) with its GCI per point; --csv, --plot, --json."""
    reynolds = _reynolds_list(args.reynolds)
    start = time.perf_counter()
    try:
        curve = discharge_curve(_geometry(args), reynolds, refine=args.refine,
                                downstream_length_m=args.downstream_length)
    except MeshSizeError as error:
        raise too_fine("--refine", args.refine, error) from None
    fine = curve.fine
    points = []
    for k, re in enumerate(fine.reynolds):
        g = curve.gci[k]
        points.append({"reynolds": re, "discharge_coefficient": fine.discharge_coefficient[k],
                       "gci_fine": None if g is None else g.gci_fine,
                       "extrapolated_discharge_coefficient": None if g is None else g.extrapolated,
                       "order": None if g is None else g.order,
                       "resistance_Pa_s_per_m3": fine.resistance_Pa_s_per_m3[k],
                       "dp_Pa": fine.dp_Pa[k],
                       "discharge_coefficients_fine_middle_coarse":
                           [s.discharge_coefficient[k] if k < len(s.reynolds) else None
                            for s in curve.sweeps],
                       "newton_iterations": fine.newton_iterations[k]})
    for re in reynolds[len(fine.reynolds):]:
        points.append({"reynolds": re, "discharge_coefficient": None, "gci_fine": None,
                       "extrapolated_discharge_coefficient": None, "order": None,
                       "resistance_Pa_s_per_m3": None, "dp_Pa": None, "error": fine.failure})
    out = {"radius_m": args.radius, "length_m": args.length,
           "length_over_diameter": args.length / (2.0 * args.radius),
           "downstream_length_m": fine.downstream_length_m,
           **({"downstream_length_source": "given"} if curve.length_study is None
              else _study_json(curve.length_study)),
           "cells": [s.cells for s in curve.sweeps], "points": points,
           "wall_s": time.perf_counter() - start}
    if args.csv:
        write_discharge_csv(args.csv, points)
    if args.plot:
        plot_discharge_curve(args.plot, [p for p in points if p["discharge_coefficient"]],
                             args.length / (2.0 * args.radius))
    print_result(out, args.json)
    if fine.failure is not None:
        raise SolverError(f"C_d(Re) stops at Re = {reynolds[len(fine.reynolds)]:g}: "
                          f"{fine.failure}")
    return 0
