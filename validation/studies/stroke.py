"""ΔP along the stroke: each passage's pressure drop from CFD at the lumped model's own flow,
at instants from touchdown to the maximum compression of the 3 m/s landing (physical model),
against both lumped laws (the physical model's orifice law, the paper's laminar law).

The landing is the physical model's own, uncalibrated (data/buffer_physical.toml: every hole by
the Lichtarowicz et al. correlation), so the comparison checks the law, not a fit to the CFD.
At each instant (:data:`INSTANT_FRACTIONS` of t_max, and the force peak) and each hole set
carrying flow:

* hole Re up to flow2d's laminar reach (``flow2d.cases.buffer.MAX_CFD_REYNOLDS``): flow2d run at
  the instant's own flow (``solve_passage``, continuation in Re);
* above it: the stored OpenFOAM k-omega SST points of the physical calibration file
  (data/calibration_physical.toml, ``hpbuffer calibrate --model physical``), interpolated in
  ln Re as the lumped model interpolates a table (``lumped.discharge``: the ratio to the law's
  C_d, monotone cubic Hermite) over the CFD points only (flow2d and OpenFOAM, no correlation
  point); a direct RANS run per instant would cost minutes each, so the report uses stored data.
  Re between flow2d's reach and the first RANS point is the transition, bridged by that
  interpolation (flagged ``transition``), and beyond the last RANS point the ratio is held
  (flagged ``held``).

The annulus (Re 48-1e4 along the compression; flow2d's steady solve of the gap between chambers
stops at Re 27, ``flow2d.cases.buffer.ANNULUS_MAX_CFD_REYNOLDS``): the stored OpenFOAM runs of
data/annulus_stroke.json (:mod:`validation.studies.annulus_cfd`, one per instant at the
instant's own gap, wall speed and lumped flow; laminar to gap Re 1000, k-omega SST above,
``annulus_transition`` where the laminar-equivalent Re* is below 2000), against the physical
model's gap law (exact laminar annulus with Couette drag joined to Churchill's friction, K_in +
K_out = 1.5) and the paper's exact laminar annulus; beside them (shown) the same gap law with
the area-ratio minor losses of a square-edged orifice in a pipe of the bore's area
(``lumped.passages.annulus_bore_pressure_drop_Pa``, Rennels & Hudson 2012), and the stored
run's inflow uncertainty (the plug-inlet run of ``annulus_cfd.INLET_STUDY``). A stored point
whose flow or gap no longer matches the landing is left out (named in ``missing``). The one-way valve is closed during
compression.

Pictures (:func:`pictures`): the pressure field of a spool hole at flow2d's laminar reach (the
instant the landing's spool holes pass it) and the stored RANS field of an inner-cylinder hole at
the force peak's Re, beside the 54 MPa instant of section cfd54 (the hydrostatic consistency
check: at maximum compression the flows vanish).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import lumped
from flow2d.cases.buffer import (MAX_CFD_REYNOLDS, flow_for_reynolds, passage_geometry,
                                 solve_passage)
from lumped.calibration import load_calibration
from lumped.datafile import DATA_DIR, read_toml
from lumped.discharge import PassageTable, hole_correction
from lumped.errors import ParameterError
from lumped.passages import (PIPE_LAMINAR_FRICTION_CONSTANT, annulus_conductance_kernel,
                             annulus_bore_pressure_drop_parts_kernel,
                             annulus_laminar_friction_constant, annulus_pressure_drop_parts_kernel,
                             couette_flow_rate_kernel, hagen_poiseuille_kernel,
                             law_discharge_coefficient, orifice_pressure_drop_kernel)

from validation.calibration.factors import history_row
from validation.studies import annulus_cfd

PHYSICAL_CALIBRATION = DATA_DIR / "calibration_physical.toml"
INSTANT_FRACTIONS = (0.002, 0.03, 0.25, 0.5, 0.75, 0.9, 0.97, 1.0)
"""Instants as fractions of t_max (the force peak is added)."""
STROKE_HOLES = ("inner_holes", "flow_hole", "spool_holes")
"""The hole sets that carry flow during the compression (the one-way valve is closed)."""
FLOW2D_REFINE = 0
MIN_REYNOLDS = 0.1   # below it a passage is taken as carrying no flow at the instant
CFD_SOURCES = ("flow2d", "openfoam")


@dataclass(frozen=True)
class StrokePoint:
    """One passage at one instant (SI): its lumped flow, Re, ΔP of CFD and of both laws.

    Attributes
    ----------
    time_s, stroke_m : float
    passage : str
    flow_rate_m3_s : float
        Flow of the whole set, from the lumped landing.
    reynolds : float
        Hole Re on the mean velocity.
    source : str
        ``flow2d`` (run at the instant), ``openfoam`` (the stored RANS table),
        ``transition`` (between flow2d's reach and the first RANS point), ``held`` (beyond
        the last RANS point), or ``none``.
    dp_cfd_Pa, dp_physical_Pa, dp_laminar_Pa : float
    length_over_diameter : float
        L/d of the hole (the orifice law's correlation is quoted for 2-10); L/D_h of the
        annulus.
    area_ratio : float
        The annulus only: gap area over the bore's chamber area (NaN for holes).
    converged : bool
        Whether the CFD run settled (stored annulus runs; True for the holes' sources).
    dp_bore_Pa : float
        The annulus only: the gap law with the bore's area-ratio minor losses
        (``annulus_bore_pressure_drop_Pa``); NaN for holes.
    inlet_spread : float
        The annulus only: |ΔP_CFD with a plug inlet / ΔP_CFD - 1| (the stored inlet study; NaN
        where it has no run, as for the laminar points).
    """
    time_s: float
    stroke_m: float
    passage: str
    flow_rate_m3_s: float
    reynolds: float
    source: str
    dp_cfd_Pa: float
    dp_physical_Pa: float
    dp_laminar_Pa: float
    length_over_diameter: float
    area_ratio: float = math.nan
    converged: bool = True
    dp_bore_Pa: float = math.nan
    inlet_spread: float = math.nan

    @property
    def ratio_physical(self) -> float:
        return self.dp_cfd_Pa / self.dp_physical_Pa

    @property
    def ratio_bore(self) -> float:
        return self.dp_cfd_Pa / self.dp_bore_Pa

    @property
    def ratio_laminar(self) -> float:
        return self.dp_cfd_Pa / self.dp_laminar_Pa


@dataclass(frozen=True)
class Picture:
    """One pressure field: its title, ``flow2d`` (a FlowSolution) or ``openfoam`` (a dict of
    cell centres and p, with the hole's diameter_m and length_m)."""
    title: str
    kind: str
    data: object


@dataclass(frozen=True)
class StrokeResult:
    """The points, the instants, the landing's t_max and force peak, the table's file, the
    pictures and the stored annulus study (``annulus_cfd.AnnulusStudy``, its mesh studies)."""
    points: tuple[StrokePoint, ...]
    instants_s: tuple[float, ...]
    t_stroke_max_s: float
    t_force_max_s: float
    calibration_file: str
    rans_range: dict
    landing: object = None
    missing: tuple[str, ...] = ()
    pictures: tuple[Picture, ...] = ()
    annulus_study: object = None


def instants(metrics) -> tuple[float, ...]:
    """The instants of the comparison: INSTANT_FRACTIONS of t_max and the force peak."""
    times = {round(f * metrics.t_stroke_max_s, 9) for f in INSTANT_FRACTIONS}
    times.add(round(metrics.t_force_max_s, 9))
    return tuple(sorted(times))


def cfd_tables(path: Path) -> dict[str, PassageTable]:
    """Each hole set's CFD points (flow2d and OpenFOAM) of the physical calibration file."""
    raw = read_toml(path, "physical calibration file").get("discharge", {})
    load_calibration(path)   # the file's own checks
    tables = {}
    for name, table in raw.items():
        rows = [(r, c) for r, c, s in zip(table["reynolds"], table.get("discharge_coefficient", []),
                                          table["source"]) if s in CFD_SOURCES]
        if rows:
            tables[name] = PassageTable(name, tuple(r for r, _ in rows), tuple(c for _, c in rows))
    return tables


def rans_range(path: Path) -> dict[str, tuple[float, float, float]]:
    """Per hole set: (flow2d's last Re, first and last OpenFOAM Re) of the calibration file."""
    raw = read_toml(path, "physical calibration file").get("discharge", {})
    out = {}
    for name, table in raw.items():
        laminar = [r for r, s in zip(table["reynolds"], table["source"]) if s == "flow2d"]
        rans = [r for r, s in zip(table["reynolds"], table["source"]) if s == "openfoam"]
        if laminar and rans:
            out[name] = (max(laminar), min(rans), max(rans))
    return out


def _source(reynolds: float, limits) -> str:
    if reynolds <= MAX_CFD_REYNOLDS:
        return "flow2d"
    if limits is None:
        return "none"
    if reynolds < limits[1]:
        return "transition"
    return "held" if reynolds > limits[2] else "openfoam"


def hole_point(buffer, passage: str, row, tables, limits) -> StrokePoint | None:
    """One hole set at one history row (None when it carries no flow)."""
    mu, rho = buffer.oil.viscosity_Pa_s, buffer.oil.density_kg_m3
    geometry = passage_geometry(buffer, passage)
    q = abs(float(row[f"q_{passage}_m3_s"]))
    re = geometry.reynolds(q, mu, rho)
    if re < MIN_REYNOLDS:
        return None
    d, length, n = 2.0 * geometry.radius_m, geometry.length_m, geometry.count
    physical = orifice_pressure_drop_kernel(q / n, d, length, rho, mu)[0]
    laminar = hagen_poiseuille_kernel(d, length, mu, n) * q
    source = _source(re, limits.get(passage))
    if source == "flow2d":
        cfd = abs(solve_passage(geometry, q, mu, rho, refine=FLOW2D_REFINE).dp_Pa)
    elif source == "none" or passage not in tables:
        cfd, source = math.nan, "none"
    else:
        cd = (law_discharge_coefficient(re, length / d)
              * math.exp(hole_correction(tables[passage], length / d).log_ratio(math.log(re))[0]))
        area = n * math.pi * d * d / 4.0
        cfd = rho * q * q / (2.0 * cd * cd * area * area)
    return StrokePoint(float(row["time_s"]), float(row["stroke_m"]), passage, q, re, source, cfd,
                       physical, laminar, length / d)


def run(buffer=None, calibration_path: str | Path = PHYSICAL_CALIBRATION,
        landing=None, annulus_path: str | Path = annulus_cfd.STUDY_FILE) -> StrokeResult:
    """The comparison along the 3 m/s landing of the physical model (module docstring)."""
    buffer = buffer or lumped.load_buffer(DATA_DIR / "buffer_physical.toml")
    landing = landing or lumped.simulate(buffer, v0=buffer.vehicle.landing_speed_m_s)
    path = Path(calibration_path)
    if not path.is_file():
        return StrokeResult((), (), landing.metrics.t_stroke_max_s, landing.metrics.t_force_max_s,
                            str(path), {}, landing,
                            (f"{path} is missing: run hpbuffer calibrate --model physical",))
    tables, limits = cfd_tables(path), rans_range(path)
    times = instants(landing.metrics)
    study, missing = _annulus_study(annulus_path)
    points = []
    for t in times:
        row = history_row(landing.history, t)
        for passage in STROKE_HOLES:
            point = hole_point(buffer, passage, row, tables, limits)
            if point is not None:
                points.append(point)
        if study is not None:
            point = annulus_point(buffer, row, study, t)
            if point is None:
                missing.append(f"{annulus_path}: no stored annulus run matches the landing at "
                               f"t = {t:.5f} s: run benchmarks/annulus_stroke_study.py")
            else:
                points.append(point)
    shown, pictures_missing = pictures(buffer, landing)
    return StrokeResult(tuple(points), times, landing.metrics.t_stroke_max_s,
                        landing.metrics.t_force_max_s, str(path), limits, landing,
                        tuple(missing) + pictures_missing, shown, study)


def _annulus_study(path: Path):
    """The stored annulus study and the list of what is missing (its absence)."""
    try:
        return annulus_cfd.load_study(path), []
    except ParameterError as error:
        return None, [str(error)]


def annulus_point(buffer, row, study, time_s: float) -> StrokePoint | None:
    """The annulus at one instant: the stored OpenFOAM run (None when none matches the row)."""
    stored = study.point_at(time_s)
    if stored is None or not stored.matches(row):
        return None
    mu, rho = buffer.oil.viscosity_Pa_s, buffer.oil.density_kg_m3
    q, ri, ro = stored.flow_rate_m3_s, stored.inner_radius_m, stored.outer_radius_m
    length, u = stored.length_m, stored.wall_speed_m_s
    physical = annulus_pressure_drop_parts_kernel(q, ri, ro, length, rho, mu, u)[0]
    bore = annulus_bore_pressure_drop_parts_kernel(q, ri, ro, length, rho, mu, u)[0]
    laminar = (q - couette_flow_rate_kernel(ri, ro, u)) / annulus_conductance_kernel(
        ri, ro, length, mu)
    return StrokePoint(float(row["time_s"]), float(row["stroke_m"]), "annulus", q,
                       stored.reynolds, annulus_source(stored), stored.dp_passage_Pa, physical,
                       laminar, length / (2.0 * (ro - ri)), stored.area_ratio, stored.converged,
                       bore, study.inlet_spread(stored))


def annulus_source(point) -> str:
    """``annulus_laminar``, ``annulus_sst`` or ``annulus_transition`` (an SST run whose
    laminar-equivalent Re* is below TRANSITION_EQUIVALENT_REYNOLDS)."""
    if point.turbulence == "laminar":
        return "annulus_laminar"
    equivalent = point.reynolds * PIPE_LAMINAR_FRICTION_CONSTANT / (
        annulus_laminar_friction_constant(point.inner_radius_m, point.outer_radius_m))
    return ("annulus_transition" if equivalent < annulus_cfd.TRANSITION_EQUIVALENT_REYNOLDS
            else "annulus_sst")


LAMINAR_PICTURE_PASSAGE = "spool_holes"
RANS_FIELD = DATA_DIR / "rans_field_inner_holes.npz"   # validation.calibration.rans.FIELD_FILE


def pictures(buffer, landing) -> tuple[tuple[Picture, ...], tuple[str, ...]]:
    """The laminar-limit and force-peak pressure fields (module docstring), and what is missing."""
    mu, rho = buffer.oil.viscosity_Pa_s, buffer.oil.density_kg_m3
    history = landing.history
    compression = history[history["time_s"] <= landing.metrics.t_stroke_max_s]
    column = f"re_{LAMINAR_PICTURE_PASSAGE}"
    above = compression[compression[column] >= MAX_CFD_REYNOLDS]
    shown, missing = [], []
    if len(above):
        row = above.iloc[0]
        geometry = passage_geometry(buffer, LAMINAR_PICTURE_PASSAGE)
        q = flow_for_reynolds(geometry, MAX_CFD_REYNOLDS, mu, rho)   # the saved row's Re is
        flow = solve_passage(geometry, q, mu, rho, refine=FLOW2D_REFINE)   # just above it
        shown.append(Picture(
            f"{LAMINAR_PICTURE_PASSAGE} (one of {geometry.count}) at flow2d's laminar reach, "
            f"Re = {flow.reynolds:.0f}, t = {float(row['time_s']):.5f} s (stroke "
            f"{float(row['stroke_m']):.4f} m): flow2d, ΔP = {flow.dp_Pa / 1e6:.4f} MPa",
            "flow2d", flow.solution))
    if RANS_FIELD.is_file():
        data = dict(np.load(RANS_FIELD))
        row = history_row(history, landing.metrics.t_force_max_s)
        shown.append(Picture(
            f"inner_holes (one of {buffer.inner_holes.count}) at the force peak, t = "
            f"{float(row['time_s']):.5f} s, where the landing's Re is "
            f"{float(row['re_inner_holes']):.3g}: stored OpenFOAM k-omega SST field at Re "
            f"{float(data['reynolds']):.3g}; at the vena contracta p falls "
            f"{-float(np.min(data['p_Pa'])) / 1e6:.1f} MPa below the outlet (single-phase "
            "incompressible: the cavitation this implies is not modelled)", "openfoam", data))
    else:
        missing.append(f"{RANS_FIELD.name} is missing: run benchmarks/rans_buffer_study.py")
    return tuple(shown), tuple(missing)
