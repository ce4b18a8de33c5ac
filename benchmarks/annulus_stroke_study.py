"""Regenerate the stored OpenFOAM CFD of the annulus along the 3 m/s landing
(data/annulus_stroke.json), read by the report's stroke section.

    .venv/bin/python benchmarks/annulus_stroke_study.py [--params data/buffer_physical.toml]
        [--out data/annulus_stroke.json] [--fresh]

Runs validation.studies.annulus_cfd.run_point at every instant of
validation.studies.stroke.instants (the physical model's own landing) on POINT_CELLS_ACROSS
cells across the gap, then the mesh studies of MESH_STUDIES, then the inlet study (INLET_STUDY:
each k-omega SST point again with a plug inlet); a point already stored that still matches the
landing is kept unless --fresh. Needs OpenFOAM (Debian: apt-get install openfoam).
The file is rewritten after every point, so an interrupted run resumes.
"""
from __future__ import annotations

import argparse
import sys

import lumped
from flow2d.openfoam import find_openfoam
from lumped.datafile import shown_path
from validation.calibration.factors import history_row
from validation.studies import annulus_cfd
from validation.studies.stroke import instants


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--params", default="data/buffer_physical.toml")
    parser.add_argument("--out", default=str(annulus_cfd.STUDY_FILE))
    parser.add_argument("--fresh", action="store_true", help="run every point again")
    args = parser.parse_args(argv)
    buffer = lumped.load_buffer(args.params)
    landing = lumped.simulate(buffer, v0=buffer.vehicle.landing_speed_m_s)
    install = find_openfoam()
    stored = {}
    if not args.fresh:
        try:
            old = annulus_cfd.load_study(args.out)
            stored = {p.key: p for p in old.points + tuple(
                q for v in old.mesh_studies.values() for q in v) + tuple(
                q for v in old.inlet_studies.values() for q in v)}
        except lumped.ParameterError:
            stored = {}
    points, studies, inlets = [], {}, {}
    command = "benchmarks/annulus_stroke_study.py " + " ".join(argv or sys.argv[1:])

    def save(final=False):
        annulus_cfd.write_study(args.out, annulus_cfd.AnnulusStudy(
            shown_path(buffer.path), tuple(points), dict(studies),
            command if final else "partial", dict(inlets)))

    def point(t, across, profile="developed"):
        row = history_row(landing.history, t)
        key = f"annulus_t{1e3 * t:.3f}ms_n{across}" + ("" if profile == "developed"
                                                      else f"_{profile}")
        if key in stored and stored[key].matches(row):
            return stored[key]
        for p in points + [q for v in studies.values() for q in v]:
            if p.key == key:
                return p
        new = annulus_cfd.run_point(buffer, row, across, install, time_s=t,
                                    inlet_profile=profile)
        _say(new)
        return new

    times = instants(landing.metrics)
    for t in times:
        points.append(point(t, annulus_cfd.POINT_CELLS_ACROSS))
        save()
    for name, (t_study, levels) in annulus_cfd.MESH_STUDIES.items():
        t = min(times, key=lambda s: abs(s - t_study))
        studies[name] = tuple(point(t, n) for n in levels)
        save()
    plug = []
    for p in list(points):
        if p.turbulence != "laminar":
            plug.append(point(p.time_s, p.cells_across, "plug"))
            inlets[annulus_cfd.INLET_STUDY] = tuple(plug)
            save()
    save(final=True)
    for name, study in studies.items():
        gci = annulus_cfd.mesh_study_gci(study)
        print(f"mesh study {name}: p = {gci.order:.2f}, dP_ext = {gci.extrapolated:.6g} Pa, "
              f"GCI_fine = {100 * gci.gci_fine:.2f} %, asymptotic {gci.asymptotic_ratio:.3f}")
    study = annulus_cfd.load_study(args.out)
    for p in study.points:
        spread = study.inlet_spread(p)
        if spread == spread:
            print(f"inlet study t = {p.time_s:.5f} s: plug / developed ΔP - 1 = "
                  f"{100 * spread:.1f} % (magnitude)")
    print(f"wrote {args.out}")
    return 0


def _say(p) -> None:
    print(f"{p.key}: Re {p.reynolds:.4g} {p.turbulence}, dP {p.dp_passage_Pa:.6g} Pa "
          f"(inlet-outlet {p.dp_Pa:.6g}), cells {p.cells}, y+ moving wall "
          f"{p.y_plus_moving_wall[2]:.2f} (max {p.y_plus_moving_wall[1]:.2f}), R change "
          f"{p.resistance_change:.1e}, {p.iterations} it, {p.wall_time_s:.0f} s, converged "
          f"{p.converged}", flush=True)


if __name__ == "__main__":
    sys.exit(main())
