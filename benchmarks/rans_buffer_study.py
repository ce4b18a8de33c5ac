"""Regenerate the stored OpenFOAM RANS study of the physical buffer's holes (data/rans_buffer.json
and the force-peak hole's pressure field, data/rans_field_inner_holes.npz).

    .venv/bin/python benchmarks/rans_buffer_study.py [--params data/buffer_physical.toml]
        [--out-dir data] [--only inner_holes]

Runs every point of validation.calibration.rans.STUDY_POINTS at POINT_REFINE and the mesh study
(MESH_STUDY_REFINES) of MESH_STUDY_POINT: k-omega SST, simpleFoam, on the wall-resolved wedge
meshes. Needs OpenFOAM (Debian: apt-get install openfoam). Each run takes 10 s to a few minutes
on this 2-core machine; the whole study about 15 minutes.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

import lumped
from flow2d.openfoam import find_openfoam
from lumped.datafile import shown_path
from validation.calibration import rans


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--params", default="data/buffer_physical.toml")
    parser.add_argument("--out-dir", default="data")
    parser.add_argument("--only", nargs="*", default=None, help="passages to run")
    args = parser.parse_args(argv)
    buffer = lumped.load_buffer(args.params)
    install = find_openfoam()
    points, mesh_study = [], []
    study_passage, study_re = rans.MESH_STUDY_POINT
    for passage, reynolds_list in rans.STUDY_POINTS.items():
        if args.only and passage not in args.only:
            continue
        for reynolds in reynolds_list:
            with tempfile.TemporaryDirectory(prefix="hpbuffer-rans-") as scratch:
                point = rans.run_point(buffer, passage, reynolds, rans.POINT_REFINE,
                                       Path(scratch) / "case", install)
                if (passage, reynolds) == (study_passage, study_re):
                    field = rans.pressure_field(Path(scratch) / "case",
                                                buffer.oil.density_kg_m3, install)
                    np.savez_compressed(Path(args.out_dir) / rans.FIELD_FILE,
                                        **{k: np.asarray(v) for k, v in field.items()},
                                        reynolds=reynolds, diameter_m=point.diameter_m,
                                        length_m=point.length_m, refine=point.refine)
            _say(point)
            points.append(point)
    if not args.only or study_passage in args.only:
        for refine in rans.MESH_STUDY_REFINES:
            same = [p for p in points if p.passage == study_passage and p.reynolds == study_re
                    and p.refine == refine]
            point = same[0] if same else rans.run_point(buffer, study_passage, study_re, refine,
                                                        install=install)
            _say(point)
            mesh_study.append(point)
    study = rans.RansStudy(shown_path(buffer.path), tuple(points), tuple(mesh_study),
                           "benchmarks/rans_buffer_study.py " + " ".join(argv or sys.argv[1:]))
    path = rans.write_study(Path(args.out_dir) / rans.STUDY_FILE, study)
    print(f"wrote {path}")
    return 0


def _say(point) -> None:
    print(f"{point.key}: C_d = {point.discharge_coefficient:.4f}, cells {point.cells}, "
          f"y+ hole wall {point.y_plus_hole_wall[2]:.2f} (max {point.y_plus_hole_wall[1]:.2f}), "
          f"R change {point.resistance_change:.1e}, {point.iterations} it, "
          f"{point.wall_time_s:.0f} s, converged {point.converged}", flush=True)


if __name__ == "__main__":
    sys.exit(main())
