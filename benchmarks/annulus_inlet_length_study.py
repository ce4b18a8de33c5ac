"""How far the annulus CFD's passage drop depends on its inlet: the stored runs' setting (the
upstream chamber 40 gaps long) against an upstream chamber of UPSTREAM_BORE_RADII bore radii,
each with the bore's developed laminar profile and with a plug on the inlet, at the instants of
INSTANTS of the physical model's 3 m/s landing (docs/validation.md, "The annulus along the
stroke").

    .venv/bin/python benchmarks/annulus_inlet_length_study.py

The long-chamber runs stop once ΔP/Q has settled to RESISTANCE_TOLERANCE (1e-3, not the stored
runs' 1e-4: on 11,000-12,000 cells the last 1e-4 takes thousands of iterations); the 40-gap
ones are read from data/annulus_stroke.json (the stored point and its inlet-study twin). Needs
OpenFOAM; about 3 minutes here.
"""
from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import lumped
from flow2d.cases.buffer import ANNULUS_CHAMBER_LENGTH_IN_GAPS, passage_geometry
from flow2d.openfoam import find_openfoam
from flow2d.openfoam.annulus import (RECOVERY_CHAMBER_IN_BORE_RADII, annulus_wedge_case,
                                     run_annulus_case, write_annulus_case)
from validation.calibration.factors import history_row
from validation.studies import annulus_cfd

INSTANTS = (0.000282489, 0.013879813)   # touchdown and the force peak, s
UPSTREAM_BORE_RADII = 80.0
RESISTANCE_TOLERANCE = 1e-3
MAX_ITERATIONS = 1500


def long_chamber_drop(buffer, row, profile: str, install) -> float:
    """ΔP_passage (Pa) with the upstream chamber UPSTREAM_BORE_RADII bore radii long."""
    geometry = passage_geometry(buffer, "annulus",
                                bore_diameter_m=float(row["annulus_bore_diameter_m"]),
                                annulus_length_m=float(row["annulus_length_m"]),
                                spool_speed_m_s=float(row["spool_velocity_m_s"]))
    q = float(row["q_annulus_m3_s"])
    case = annulus_wedge_case(
        geometry, q, viscosity_Pa_s=buffer.oil.viscosity_Pa_s,
        density_kg_m3=buffer.oil.density_kg_m3, cells_across=annulus_cfd.POINT_CELLS_ACROSS,
        turbulence=annulus_cfd.regime(geometry.reynolds(q, buffer.oil.viscosity_Pa_s,
                                                        buffer.oil.density_kg_m3)),
        downstream_bore_radii=RECOVERY_CHAMBER_IN_BORE_RADII, inlet_profile=profile,
        upstream_bore_radii=UPSTREAM_BORE_RADII, max_iterations=MAX_ITERATIONS,
        resistance_tolerance=RESISTANCE_TOLERANCE)
    with tempfile.TemporaryDirectory(prefix="hpbuffer-annulus-inlet-") as scratch:
        result = run_annulus_case(case, write_annulus_case(case, Path(scratch) / "case"),
                                  install)
    if not result.converged:
        print(f"  (not settled to {RESISTANCE_TOLERANCE:g} in {result.iterations} iterations)")
    return result.dp_passage_Pa


def main() -> int:
    buffer = lumped.load_buffer("data/buffer_physical.toml")
    landing = lumped.simulate(buffer, v0=buffer.vehicle.landing_speed_m_s)
    study = annulus_cfd.load_study()
    install = find_openfoam()
    plug = {p.time_s: p for p in study.inlet_studies.get(annulus_cfd.INLET_STUDY, ())}
    for t in INSTANTS:
        stored = study.point_at(t)
        row = history_row(landing.history, t)
        long = {profile: long_chamber_drop(buffer, row, profile, install)
                for profile in ("developed", "plug")}
        short = (stored.dp_passage_Pa, plug[stored.time_s].dp_passage_Pa)
        radii = (ANNULUS_CHAMBER_LENGTH_IN_GAPS * (stored.outer_radius_m - stored.inner_radius_m)
                 / stored.outer_radius_m)
        print(f"t = {t:.5f} s, gap Re {stored.reynolds:.4g}: 40 gaps ({radii:.1f} bore radii) "
              f"developed {short[0]:.6g} Pa, plug "
              f"{short[1]:.6g} Pa ({100 * (short[1] / short[0] - 1):+.1f} %); "
              f"{UPSTREAM_BORE_RADII:g} bore radii developed {long['developed']:.6g} Pa, plug "
              f"{long['plug']:.6g} Pa ({100 * (long['plug'] / long['developed'] - 1):+.1f} %)",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
