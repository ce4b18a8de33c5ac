"""Calibration of the physical model by regime: each passage's C_d(Re) table on the buffer's own
geometry (``hpbuffer calibrate --model physical``).

* Holes (inner-cylinder holes, flow hole, spool holes, one-way valve): C_d from flow2d's steady
  laminar solve (``flow2d.cases.buffer``, continuation in Re) at LAMINAR_REYNOLDS up to its
  reach (``flow2d.cases.buffer.MAX_CFD_REYNOLDS``), on two meshes (the fine one's value in the
  table, the coarse one's kept beside it); above it the stored OpenFOAM k-omega SST points of
  ``validation.calibration.rans`` (data/rans_buffer.json) where they were run on this geometry,
  else the Lichtarowicz et al. correlation of the orifice law itself, flagged ``correlation``.
* The annulus: a multiplier F of its wall-friction drop, (dP_CFD - dP_minor) / dP_friction of
  ``lumped.passages.annulus_pressure_drop_parts_kernel``, from flow2d's chamber - gap - chamber
  case at the landing's maximum compression up to its laminar reach; above it the law itself
  (F = 1, flagged ``correlation``: no RANS case of the gap exists).

Between the last flow2d point and the first point above it the table interpolates (the
transition, which neither laminar CFD nor RANS covers). The loop (:func:`physical_loop`)
simulates, tabulates (the annulus at the last landing's maximum compression), simulates again
until the peak lower-chamber pressure changes by less than the tolerance.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from datetime import datetime, timezone
from functools import lru_cache
from pathlib import Path

import lumped
from flow2d.cases.buffer import (ANNULUS, ANNULUS_MAX_CFD_REYNOLDS, HOLE_PASSAGES,
                                 MAX_CFD_REYNOLDS, PassageGeometry, passage_geometry,
                                 solve_passage_sweep)
from lumped.calibration import Calibration, write_calibration_file
from lumped.datafile import shown_path
from lumped.discharge import PassageTable
from lumped.passages import (annulus_pressure_drop_parts_kernel, couette_flow_rate_kernel,
                             law_discharge_coefficient)

from validation.calibration.factors import annulus_at_stroke_max
from validation.calibration.rans import RansStudy, hole_of
from validation.io.paths import file_sha256

LAMINAR_REYNOLDS = (0.1, 1.0, 10.0, 30.0, 100.0, 300.0, 1000.0, 2000.0)
"""Candidate flow2d points of a hole (those up to the solver's reach are run)."""
ANNULUS_LAMINAR_REYNOLDS = (0.1, 1.0, 10.0)
"""flow2d points of the gap (Re of the whole flow; at the maximum compression's 180 mm gap with
the spool moving, the steady solve at Re 27 stopped at residual 8e-4)."""
CORRELATION_REYNOLDS = (1.0e3, 3.0e3, 1.0e4, 3.0e4, 1.0e5)
"""Points of a hole without RANS above flow2d's reach: the correlation, flagged."""
ANNULUS_CORRELATION_REYNOLDS = (1.0e3, 1.0e4)
FINE_REFINE, COARSE_REFINE = 1, 0
QUICK_FINE_REFINE, QUICK_COARSE_REFINE = 0, 0
GEOMETRY_RTOL = 1e-9
FLOW2D, OPENFOAM, CORRELATION = "flow2d", "openfoam", "correlation"


@dataclass(frozen=True)
class PassageCalibration:
    """One passage's table: Re, the value (C_d, or the annulus' F), its source per point, the
    law's own value at each Re, and the coarse mesh's value at the flow2d points (nan else)."""
    passage: str
    reynolds: tuple[float, ...]
    values: tuple[float, ...]
    sources: tuple[str, ...]
    law_values: tuple[float, ...]
    coarse_values: tuple[float, ...]
    geometry: PassageGeometry
    rans_keys: tuple[str, ...] = ()

    @property
    def table(self) -> PassageTable:
        return PassageTable(self.passage, self.reynolds, self.values)

    @property
    def value_key(self) -> str:
        return "friction_factor" if self.passage == ANNULUS else "discharge_coefficient"


def _hole_cd(geometry: PassageGeometry, flow) -> float:
    """C_d = Q / (n A sqrt(2 dP / rho)) of a hole set's solved flow (rho from the caller)."""
    return flow[0] / (geometry.count * geometry.flow_area_m2 * math.sqrt(2.0 * flow[1] / flow[2]))


@lru_cache(maxsize=32)
def _flow2d_sweep(geometry: PassageGeometry, reynolds: tuple, mu: float, rho: float,
                  refine: int) -> tuple[tuple[float, float, float], ...]:
    """(Q of the set, dP, rho) at each Re, flow2d, continuation in Re (cached by geometry)."""
    flows = solve_passage_sweep(geometry, reynolds, mu, rho, refine=refine)
    return tuple((f.flow_rate_m3_s, f.dp_Pa, rho) for f in flows)


def hole_calibration(buffer, passage: str, study: RansStudy | None, quick: bool = False
                     ) -> PassageCalibration:
    """The C_d table of one hole set (module docstring)."""
    mu, rho = buffer.oil.viscosity_Pa_s, buffer.oil.density_kg_m3
    geometry = passage_geometry(buffer, passage)
    ratio = geometry.length_m / (2.0 * geometry.radius_m)
    laminar = tuple(r for r in LAMINAR_REYNOLDS if r <= MAX_CFD_REYNOLDS)
    fine, coarse = (QUICK_FINE_REFINE, QUICK_COARSE_REFINE) if quick else (FINE_REFINE,
                                                                            COARSE_REFINE)
    cd_fine = [_hole_cd(geometry, f) for f in _flow2d_sweep(geometry, laminar, mu, rho, fine)]
    cd_coarse = [_hole_cd(geometry, f) for f in _flow2d_sweep(geometry, laminar, mu, rho, coarse)]
    points = matching_rans_points(buffer, passage, study)
    if points:
        above = [(p.reynolds, p.discharge_coefficient, OPENFOAM) for p in points]
    else:
        above = [(r, law_discharge_coefficient(r, ratio), CORRELATION)
                 for r in CORRELATION_REYNOLDS]
    above = [a for a in above if a[0] > laminar[-1]]
    rows = [(r, c, FLOW2D) for r, c in zip(laminar, cd_fine)] + above
    return PassageCalibration(
        passage, tuple(r for r, _, _ in rows), tuple(c for _, c, _ in rows),
        tuple(s for _, _, s in rows), tuple(law_discharge_coefficient(r, ratio) for r, _, _ in rows),
        tuple(cd_coarse) + (math.nan,) * len(above), geometry, tuple(p.key for p in points))


def matching_rans_points(buffer, passage: str, study: RansStudy | None) -> tuple:
    """The stored OpenFOAM points of ``passage`` run on this buffer's hole (d and L equal) whose R
    settled (an unconverged run stays in the study file, out of the table)."""
    if study is None:
        return ()
    d, length = hole_of(buffer, passage)
    return tuple(p for p in study.for_passage(passage) if p.converged
                 and math.isclose(p.diameter_m, d, rel_tol=GEOMETRY_RTOL)
                 and math.isclose(p.length_m, length, rel_tol=GEOMETRY_RTOL))


def friction_factor(geometry: PassageGeometry, q: float, dp_Pa: float, rho: float,
                    mu: float) -> float:
    """F = (dP_CFD - the law's minor losses) / the law's friction drop at the set's flow ``q``."""
    drop, _, friction = annulus_pressure_drop_parts_kernel(
        q, geometry.inner_radius_m, geometry.outer_radius_m, geometry.length_m, rho, mu,
        geometry.wall_speed_m_s)
    return (dp_Pa - (drop - friction)) / friction


def pressure_driven_reynolds(geometry: PassageGeometry, q: float, rho: float, mu: float) -> float:
    """rho |Q - Q_U| D_h / (A mu): the Re at which the lumped law reads the friction factor."""
    dragged = couette_flow_rate_kernel(geometry.inner_radius_m, geometry.outer_radius_m,
                                       geometry.wall_speed_m_s)
    return (rho * abs(q - dragged) * geometry.hydraulic_diameter_m
            / (geometry.flow_area_m2 * mu))


def annulus_calibration(buffer, landing, quick: bool = False) -> PassageCalibration:
    """The annulus' friction multiplier at the landing's maximum compression (module docstring).
    The gap's Re is that of its pressure-driven flow, as the lumped law reads it; flow2d's
    sweep is in the Re of the whole flow, which at maximum compression (spool nearly at rest)
    is the same to well within the table's resolution."""
    mu, rho = buffer.oil.viscosity_Pa_s, buffer.oil.density_kg_m3
    geometry = annulus_at_stroke_max(buffer, landing)
    laminar = tuple(r for r in ANNULUS_LAMINAR_REYNOLDS if r <= ANNULUS_MAX_CFD_REYNOLDS)
    fine, coarse = (QUICK_FINE_REFINE, QUICK_COARSE_REFINE) if quick else (FINE_REFINE,
                                                                            COARSE_REFINE)
    values = {}
    for level in (fine, coarse):
        flows = _flow2d_sweep(geometry, laminar, mu, rho, level)
        values[level] = [friction_factor(geometry, q, dp, rho, mu) for q, dp, _ in flows]
    driven = [pressure_driven_reynolds(geometry, q, rho, mu)
              for q, _, _ in _flow2d_sweep(geometry, laminar, mu, rho, fine)]
    order = sorted(range(len(laminar)), key=lambda k: driven[k])
    values = {level: [v[k] for k in order] for level, v in values.items()}
    rows = ([(driven[k], f, FLOW2D) for k, f in zip(order, values[fine])]
            + [(r, 1.0, CORRELATION) for r in ANNULUS_CORRELATION_REYNOLDS])
    return PassageCalibration(ANNULUS, tuple(r for r, _, _ in rows), tuple(v for _, v, _ in rows),
                              tuple(s for _, _, s in rows), (1.0,) * len(rows),
                              tuple(values[coarse]) + (math.nan,) * len(
                                  ANNULUS_CORRELATION_REYNOLDS), geometry)


@dataclass(frozen=True)
class PhysicalPass:
    index: int
    p_lower_max_Pa: float
    relative_change: float


@dataclass(frozen=True)
class PhysicalLoop:
    """The converged loop: passes, the last tables, their calibration and the last landing."""
    passes: tuple[PhysicalPass, ...]
    passages: tuple[PassageCalibration, ...]
    calibration: Calibration
    landing: object = field(repr=False)
    converged: bool
    tolerance: float
    quick: bool


def physical_loop(buffer, study: RansStudy | None, tolerance: float = 1e-3,
                  quick: bool = False, max_passes: int = 6, report=print) -> PhysicalLoop:
    """simulate -> tables -> simulate until the peak p_lower changes by < ``tolerance``."""
    v0 = buffer.vehicle.landing_speed_m_s
    holes = tuple(hole_calibration(buffer, name, study, quick) for name in HOLE_PASSAGES)
    landing = lumped.simulate(buffer, v0=v0)
    passes = [PhysicalPass(0, float(landing.metrics.p_lower_max_Pa), math.nan)]
    report(f"pass 0: peak p_lower = {passes[0].p_lower_max_Pa / 1e6:.4f} MPa (the correlation)")
    for index in range(1, max_passes + 1):
        passages = holes + (annulus_calibration(buffer, landing, quick),)
        calibration = Calibration(discharge_tables=tuple(p.table for p in passages))
        landing = lumped.simulate(buffer, v0=v0, calibration=calibration)
        peak = float(landing.metrics.p_lower_max_Pa)
        change = abs(peak - passes[-1].p_lower_max_Pa) / passes[-1].p_lower_max_Pa
        passes.append(PhysicalPass(index, peak, change))
        report(f"pass {index}: peak p_lower = {peak / 1e6:.4f} MPa, change "
               f"{100 * change:.4f} %")
        if change < tolerance:
            break
    return PhysicalLoop(tuple(passes), passages, calibration, landing,
                        passes[-1].relative_change < tolerance, tolerance, quick)


def _rans_entries(point) -> dict:
    """A RANS point as a flat TOML table (its residuals and settings as keys of their own)."""
    entries = point.as_dict()
    residuals, settings = entries.pop("residuals"), entries.pop("settings")
    entries.update({f"residual_{k}": v for k, v in residuals.items()})
    entries.update({f"setting_{k}": v for k, v in settings.items()})
    return entries


def write_physical_calibration(path: str | Path, loop: PhysicalLoop, buffer,
                               study: RansStudy | None, study_path: str | Path | None,
                               version: str, command: str) -> Path:
    """Write the physical model's calibration file (``[discharge.<passage>]`` tables read by
    the lumped model, the stored RANS points of the tables and of the mesh study as
    ``[rans.<point>]`` provenance) atomically."""
    provenance = {
        "command": command, "project_version": version,
        "date_utc": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "parameter_file": shown_path(buffer.path),
        "parameter_file_sha256": file_sha256(buffer.path),
        "model": "physical",
        "laminar_solver": ("flow2d steady laminar finite volume (MAC, Newton), continuation in "
                           f"Re, up to Re {MAX_CFD_REYNOLDS:g} (holes) and "
                           f"{max(ANNULUS_LAMINAR_REYNOLDS):g} (annulus, whole flow); refine levels "
                           f"{QUICK_FINE_REFINE if loop.quick else FINE_REFINE} (table) and "
                           f"{QUICK_COARSE_REFINE if loop.quick else COARSE_REFINE} "
                           "(coarse_values)"),
        "rans_study": shown_path(study_path) if study is not None and study_path else "none",
        "interpolation": ("ln(value / law value) against ln Re, monotone cubic Hermite, held "
                          "beyond the table (lumped.discharge)"),
        "loop_tolerance": loop.tolerance, "loop_converged": loop.converged,
        "loop_p_lower_max_Pa": [p.p_lower_max_Pa for p in loop.passes],
        "quick": loop.quick,
    }
    discharge = {}
    for p in loop.passages:
        discharge[p.passage] = {
            "reynolds": list(p.reynolds), p.value_key: list(p.values), "source": list(p.sources),
            ("law_friction_factor" if p.passage == ANNULUS else "law_discharge_coefficient"):
                list(p.law_values),
            "coarse_mesh_values": list(p.coarse_values),
            "rans_points": list(p.rans_keys)}
    rans = {}
    if study is not None:
        used = {k for p in loop.passages for k in p.rans_keys}
        rans.update({pt.key: _rans_entries(pt) for pt in study.points if pt.key in used})
        rans.update({"mesh_study_" + pt.key: _rans_entries(pt) for pt in study.mesh_study})
    return write_calibration_file(path, provenance, {}, None, None, discharge, rans)
