"""Regenerate the stored OpenFOAM RANS study of the physical buffer's holes (data/rans_buffer.json
and the force-peak hole's pressure field, data/rans_field_inner_holes.npz).

    .venv/bin/python benchmarks/rans_buffer_study.py [--params data/buffer_physical.toml]
        [--out-dir data] [--only inner_holes] [--keep-turbulent]

Runs every point of validation.calibration.rans.STUDY_POINTS at POINT_REFINE and the mesh study
(MESH_STUDY_REFINES) of MESH_STUDY_POINT: k-omega SST, simpleFoam, on the wall-resolved wedge
meshes; then the laminar points of LAMINAR_POINTS (LAMINAR_REFINE, flow2d's mesh family).
``--keep-turbulent`` keeps the stored turbulent points and mesh study and runs only the laminar
ones. Needs OpenFOAM (Debian: apt-get install openfoam). Each run takes 10 s to a few minutes
on this 2-core machine (shared); the whole study took about 20 minutes.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

import lumped
from flow2d.openfoam import Turbulence, find_openfoam
from lumped.datafile import shown_path
from validation.calibration import rans


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--params", default="data/buffer_physical.toml")
    parser.add_argument("--out-dir", default="data")
    parser.add_argument("--only", nargs="*", default=None, help="passages to run")
    parser.add_argument("--fresh", action="store_true",
                        help="run every point again (default: keep the points already stored)")
    parser.add_argument("--keep-turbulent", action="store_true",
                        help="keep the stored points, run the laminar ones not yet stored")
    args = parser.parse_args(argv)
    buffer = lumped.load_buffer(args.params)
    install = find_openfoam()
    if args.keep_turbulent:   # the stored points kept; laminar points already there not rerun
        stored = rans.load_study(Path(args.out_dir) / rans.STUDY_FILE)
        points = list(stored.points)
        mesh_study = list(stored.mesh_study)
    else:
        points, mesh_study = run_turbulent(args, buffer, install)
    for passage, reynolds_list in rans.LAMINAR_POINTS.items():
        if args.only and passage not in args.only:
            continue
        for reynolds in reynolds_list:
            if any(p.passage == passage and p.reynolds == reynolds and p.turbulence == "laminar"
                   for p in points):
                continue
            point = rans.run_point(buffer, passage, reynolds, rans.LAMINAR_REFINE,
                                   install=install, turbulence=Turbulence.LAMINAR,
                                   steady_only_iterations=rans.LAMINAR_MAX_ITERATIONS)
            _say(point)
            points.append(point)
            rans.write_study(Path(args.out_dir) / rans.STUDY_FILE, rans.RansStudy(
                shown_path(buffer.path), tuple(points), tuple(mesh_study), "partial"))
    study = rans.RansStudy(shown_path(buffer.path), tuple(points), tuple(mesh_study),
                           "benchmarks/rans_buffer_study.py " + " ".join(argv or sys.argv[1:]))
    path = rans.write_study(Path(args.out_dir) / rans.STUDY_FILE, study)
    print(f"wrote {path}")
    return 0


def run_turbulent(args, buffer, install):
    """The k-omega SST points and the mesh study (the force peak's field saved beside them);
    the study file is rewritten after every point, and a point already in it is kept (so an
    interrupted run resumes)."""
    out = Path(args.out_dir)
    done = {}
    if (out / rans.STUDY_FILE).is_file() and not args.fresh:
        stored = rans.load_study(out / rans.STUDY_FILE)
        done = {p.key: p for p in stored.points + stored.mesh_study}
    points, mesh_study = [], []
    study_passage, study_re = rans.MESH_STUDY_POINT

    def keep(point, into):
        _say(point)
        into.append(point)
        rans.write_study(out / rans.STUDY_FILE, rans.RansStudy(
            shown_path(buffer.path), tuple(points), tuple(mesh_study), "partial"))

    for passage, reynolds_list in rans.STUDY_POINTS.items():
        if args.only and passage not in args.only:
            continue
        for reynolds in reynolds_list:
            key = f"{passage}_re_{reynolds:.0f}_r{rans.POINT_REFINE}"
            if key in done:
                keep(done[key], points)
                continue
            with tempfile.TemporaryDirectory(prefix="hpbuffer-rans-") as scratch:
                point = rans.run_point(buffer, passage, reynolds, rans.POINT_REFINE,
                                       Path(scratch) / "case", install)
                if (passage, reynolds) == (study_passage, study_re):
                    field = rans.pressure_field(Path(scratch) / "case",
                                                buffer.oil.density_kg_m3, install)
                    np.savez_compressed(out / rans.FIELD_FILE,
                                        **{k: np.asarray(v) for k, v in field.items()},
                                        reynolds=reynolds, diameter_m=point.diameter_m,
                                        length_m=point.length_m, refine=point.refine)
            keep(point, points)
    if not args.only or study_passage in args.only:
        finest = max(rans.MESH_STUDY_REFINES)
        for refine in rans.MESH_STUDY_REFINES:
            key = f"{study_passage}_re_{study_re:.0f}_r{refine}"
            same = [p for p in points if p.key == key] or ([done[key]] if key in done else [])
            point = same[0] if same else rans.run_point(
                buffer, study_passage, study_re, refine, install=install,
                steady_only_iterations=(rans.STEADY_ONLY_ITERATIONS if refine == finest
                                        else None))
            keep(point, mesh_study)
    return points, mesh_study


def _say(point) -> None:
    print(f"{point.key}: C_d = {point.discharge_coefficient:.4f}, cells {point.cells}, "
          f"y+ hole wall {point.y_plus_hole_wall[2]:.2f} (max {point.y_plus_hole_wall[1]:.2f}), "
          f"{point.method}, R change {point.resistance_change:.1e}, {point.iterations} it, "
          f"{point.wall_time_s:.0f} s, converged {point.converged}", flush=True)


if __name__ == "__main__":
    sys.exit(main())
