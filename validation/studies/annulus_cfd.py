"""OpenFOAM CFD of the buffer's annulus at the lumped landing's own instants, stored as data.

At each instant of the stroke comparison (:func:`validation.studies.stroke.instants`) the
annulus of the physical model's 3 m/s landing is one case of
``flow2d.openfoam.annulus_wedge_case``: the spool guide r_i, the bore r_o at the instant's stroke
(the taper; history column ``annulus_bore_diameter_m``), the length l_h0 + x_h
(``annulus_length_m``), the moving inner wall at the spool's speed (``spool_velocity_m_s``, as
the lumped law's Couette term) and the lumped annulus flow (``q_annulus_m3_s``), between chambers
spanning the bore (flow2d's annulus between chambers). Laminar simpleFoam where the gap Re is at
most ``LAMINAR_MAX_REYNOLDS``; above it k-omega SST (Spalding's wall function). flow2d's own
steady solve of this case stops at Re 27 (``flow2d.cases.buffer.ANNULUS_MAX_CFD_REYNOLDS``) and
the landing's annulus runs at Re 48-1e4 along the compression, so every instant is OpenFOAM's.

``benchmarks/annulus_stroke_study.py`` runs the points (``POINT_CELLS_ACROSS``) and two mesh
studies (``MESH_STUDIES``) and writes data/annulus_stroke.json; the report reads it.
"""
from __future__ import annotations

import json
import math
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path

from flow2d.cases.buffer import ANNULUS_CHAMBER_LENGTH_IN_GAPS, passage_geometry
from flow2d.convergence import GCIResult, cell_size_m, grid_convergence_index
from flow2d.errors import CaseError
from flow2d.openfoam import Turbulence, find_openfoam
from flow2d.openfoam.annulus import (DOWNSTREAM_PLANES, RECOVERY_CHAMBER_IN_BORE_RADII,
                                     UPSTREAM_PLANES, annulus_wedge_case, run_annulus_case,
                                     write_annulus_case)
from flow2d.openfoam.case import (DEFAULT_RESISTANCE_TOLERANCE, DEFAULT_WEDGE_ANGLE_deg,
                                  INLET_MIXING_LENGTH_PER_DIAMETER, INLET_TURBULENCE_INTENSITY,
                                  InletProfile)
from flow2d.openfoam.dictionaries import NUT_WALL_FUNCTION
from lumped.datafile import DATA_DIR, write_text_atomic
from lumped.errors import ParameterError
from lumped.passages import annulus_flow_area_m2

STUDY_FILE = DATA_DIR / "annulus_stroke.json"
LAMINAR_MAX_REYNOLDS = 1000.0
"""Gap Re up to which the case runs laminar. Above it k-omega SST: the laminar steady solve
diverged at the landing's Re 2,440 (t = 0.106 s, central convection, 7,272 iterations) and at
Re 2,430 (touchdown): there the jet into the chamber does not stay steady."""
TRANSITION_EQUIVALENT_REYNOLDS = 2000.0
"""Points whose laminar-equivalent Re* = Re 64 / (f Re)_laminar (Jones & Leung 1981, as the
lumped law) lies between LAMINAR_MAX_REYNOLDS-equivalent and this are transitional: run with
SST, which assumes a turbulent flow, they are flagged ``transition``."""
POINT_CELLS_ACROSS = 16
"""Cells across the gap of the stored points (flow2d's annulus mesh at refine 0)."""
MESH_STUDIES = {"laminar": (0.12712, (8, 11, 16)), "kOmegaSST": (0.01388, (16, 23, 32))}
"""Mesh studies: instant (s, rounded as :func:`validation.studies.stroke.instants`) and the
cells across the gap of the three meshes (refinement ratio about sqrt 2)."""
INLET_STUDY = "plug_inlet"
"""The inlet study: every k-omega SST point run again with a plug (uniform) inlet instead of the
bore's developed laminar profile. The chambers are 40 gaps long (3-13 bore radii at the wide
gaps), too short for the flow to forget its inlet at the bore's Re 4,000-17,000, so the
passage's drop depends on what arrives at the spool's face; the two profiles bracket it (a
developed turbulent profile lies between them). Their spread is the reference's inflow
uncertainty, which the GCI does not contain."""
MATCH_RTOL = 1e-6
"""A stored point matches the landing's instant when its flow, radii, length and wall speed
agree to this (relative); otherwise the landing changed and the study must be re-run."""


@dataclass(frozen=True)
class AnnulusPoint:
    """One OpenFOAM run of the annulus at one instant (SI units).

    Attributes
    ----------
    time_s, stroke_m : float
        The instant of the lumped landing.
    flow_rate_m3_s, inner_radius_m, outer_radius_m, length_m, wall_speed_m_s : float
        The lumped annulus flow and the gap at the instant.
    reynolds : float
        Gap Re rho V D_h / mu.
    turbulence : str
        ``laminar`` or ``kOmegaSST``.
    cells_across, cells, iterations : int
    dp_Pa : float
        Inlet minus outlet mean pressure (chambers included).
    dp_passage_Pa : float
        The passage's drop, chambers' pressure lines extrapolated to the gap's ends.
    resistance_change : float
        Relative range of ΔP/Q over the last 10 % of the iterations.
    converged : bool
    y_plus_moving_wall, y_plus_wall : tuple of float
        (min, max, mean) y+ (k-omega SST; NaN for laminar runs).
    residuals : dict
        Initial residual of each field at its last solve.
    continuity_error : float
    openfoam_version : str
    wall_time_s : float
    settings : dict
    """
    time_s: float
    stroke_m: float
    flow_rate_m3_s: float
    inner_radius_m: float
    outer_radius_m: float
    length_m: float
    wall_speed_m_s: float
    reynolds: float
    turbulence: str
    cells_across: int
    cells: int
    dp_Pa: float
    dp_passage_Pa: float
    iterations: int
    resistance_change: float
    converged: bool
    y_plus_moving_wall: tuple = (math.nan, math.nan, math.nan)
    y_plus_wall: tuple = (math.nan, math.nan, math.nan)
    residuals: dict = field(default_factory=dict)
    continuity_error: float = math.nan
    openfoam_version: str = ""
    wall_time_s: float = math.nan
    settings: dict = field(default_factory=dict)
    inlet_profile: str = InletProfile.DEVELOPED.value

    @property
    def key(self) -> str:
        suffix = "" if self.inlet_profile == InletProfile.DEVELOPED.value else (
            f"_{self.inlet_profile}")
        return f"annulus_t{1e3 * self.time_s:.3f}ms_n{self.cells_across}{suffix}"

    @property
    def area_ratio(self) -> float:
        """Gap area over the bore's chamber area, (r_o^2 - r_i^2) / r_o^2."""
        return annulus_flow_area_m2(self.inner_radius_m, self.outer_radius_m) / (
            math.pi * self.outer_radius_m**2)

    def matches(self, row) -> bool:
        """Whether this point is the landing's annulus at the history ``row``."""
        guide = self.inner_radius_m
        wanted = (float(row["q_annulus_m3_s"]), float(row["annulus_bore_diameter_m"]) / 2.0,
                  float(row["annulus_length_m"]), float(row["spool_velocity_m_s"]))
        stored = (self.flow_rate_m3_s, self.outer_radius_m, self.length_m, self.wall_speed_m_s)
        return guide > 0.0 and all(
            math.isclose(a, b, rel_tol=MATCH_RTOL, abs_tol=1e-12) for a, b in zip(wanted, stored))


def regime(reynolds: float) -> Turbulence:
    """Laminar up to LAMINAR_MAX_REYNOLDS, k-omega SST above."""
    return Turbulence.LAMINAR if reynolds <= LAMINAR_MAX_REYNOLDS else Turbulence.K_OMEGA_SST


def settings(turbulence: str, inlet_profile: str = InletProfile.DEVELOPED.value) -> dict:
    """The settings a point records with its numbers."""
    out = {"solver": "simpleFoam (SIMPLEC), " + (
               "laminar, central convection" if turbulence == "laminar" else
               f"k-omega SST, {NUT_WALL_FUNCTION}, linearUpwind"),
           "mesh": "flow2d.cases.buffer.annulus_chambers_case node lines (square cells of "
                   "gap/n at the gap's corners), blockMesh layout 'annulus'",
           "chambers": f"radius r_o (the bore); upstream {ANNULUS_CHAMBER_LENGTH_IN_GAPS:g} "
                       f"gaps, downstream {RECOVERY_CHAMBER_IN_BORE_RADII:g} bore radii",
           "inlet_profile": ("developed pipe profile of the bore"
                             if inlet_profile == InletProfile.DEVELOPED.value else
                             "plug (uniform) on the bore"),
           "wedge_angle_deg": DEFAULT_WEDGE_ANGLE_deg,
           "resistance_tolerance": DEFAULT_RESISTANCE_TOLERANCE,
           "passage_drop": f"chamber mean-pressure lines through z = -{UPSTREAM_PLANES} Lc and "
                           f"L + {DOWNSTREAM_PLANES} Ld extrapolated to z = 0 and L"}
    if turbulence != "laminar":
        out.update(inlet_turbulence_intensity=INLET_TURBULENCE_INTENSITY,
                   inlet_mixing_length_per_bore_diameter=INLET_MIXING_LENGTH_PER_DIAMETER)
    return out


def run_point(buffer, row, cells_across: int = POINT_CELLS_ACROSS, install=None,
              time_s: float | None = None,
              inlet_profile: str = InletProfile.DEVELOPED.value) -> AnnulusPoint:
    """The OpenFOAM run of the annulus at one history row of the landing (module docstring),
    with the bore's developed laminar profile on the inlet or a plug (``inlet_profile``)."""
    install = install or find_openfoam()
    mu, rho = buffer.oil.viscosity_Pa_s, buffer.oil.density_kg_m3
    q = float(row["q_annulus_m3_s"])
    geometry = passage_geometry(buffer, "annulus",
                                bore_diameter_m=float(row["annulus_bore_diameter_m"]),
                                annulus_length_m=float(row["annulus_length_m"]),
                                spool_speed_m_s=float(row["spool_velocity_m_s"]))
    if not q > 0.0:
        raise CaseError(f"the annulus flow at t = {float(row['time_s'])} s is {q!r} m^3/s; the "
                        "study runs the compression's positive flows")
    reynolds = geometry.reynolds(q, mu, rho)
    model = regime(reynolds)
    case = annulus_wedge_case(geometry, q, viscosity_Pa_s=mu, density_kg_m3=rho,
                              cells_across=cells_across, turbulence=model,
                              downstream_bore_radii=RECOVERY_CHAMBER_IN_BORE_RADII,
                              inlet_profile=inlet_profile)
    with tempfile.TemporaryDirectory(prefix="hpbuffer-annulus-") as scratch:
        folder = write_annulus_case(case, Path(scratch) / "case")
        result = run_annulus_case(case, folder, install)
    nan3 = (math.nan, math.nan, math.nan)
    return AnnulusPoint(
        float(row["time_s"]) if time_s is None else float(time_s), float(row["stroke_m"]), q,
        geometry.inner_radius_m, geometry.outer_radius_m, geometry.length_m,
        geometry.wall_speed_m_s, result.reynolds, model.value, cells_across, result.cells,
        result.dp_Pa, result.dp_passage_Pa, result.iterations, result.resistance_change,
        result.converged, tuple(result.y_plus.get("moving_wall", nan3)),
        tuple(result.y_plus.get("wall", nan3)), dict(result.initial_residuals),
        result.continuity_error, install.version, result.wall_time_s,
        settings(model.value, case.inlet_profile.value), case.inlet_profile.value)


@dataclass(frozen=True)
class AnnulusStudy:
    """The stored points, the mesh studies (name -> three points, coarse to fine), the command
    that wrote them and the inlet study (INLET_STUDY -> the SST points with a plug inlet)."""
    params: str
    points: tuple[AnnulusPoint, ...]
    mesh_studies: dict
    command: str = ""
    inlet_studies: dict = field(default_factory=dict)

    def point_at(self, time_s: float) -> AnnulusPoint | None:
        """The stored point of the instant ``time_s`` (to 1e-9 s), or None."""
        for point in self.points:
            if abs(point.time_s - time_s) <= 1e-9:
                return point
        return None

    def inlet_spread(self, point: AnnulusPoint) -> float:
        """|ΔP_plug / ΔP_developed - 1| of the inlet study at ``point``'s instant and mesh (NaN
        where the study has no such run: laminar points)."""
        for other in self.inlet_studies.get(INLET_STUDY, ()):
            if abs(other.time_s - point.time_s) <= 1e-9 and \
                    other.cells_across == point.cells_across:
                return abs(other.dp_passage_Pa / point.dp_passage_Pa - 1.0)
        return math.nan


def write_study(path: str | Path, study: AnnulusStudy) -> Path:
    """Write the study as JSON, atomically."""
    record = {"params": study.params, "command": study.command,
              "points": [_row(p) for p in study.points],
              "mesh_studies": {k: [_row(p) for p in v] for k, v in study.mesh_studies.items()},
              "inlet_studies": {k: [_row(p) for p in v]
                                for k, v in study.inlet_studies.items()}}
    write_text_atomic(path, json.dumps(record, indent=1) + "\n")
    return Path(path)


def _row(point: AnnulusPoint) -> dict:
    out = asdict(point)
    out["y_plus_moving_wall"] = list(point.y_plus_moving_wall)
    out["y_plus_wall"] = list(point.y_plus_wall)
    return out


def _point(row: dict, path: Path) -> AnnulusPoint:
    try:
        values = dict(row)
        values["y_plus_moving_wall"] = tuple(values["y_plus_moving_wall"])
        values["y_plus_wall"] = tuple(values["y_plus_wall"])
        return AnnulusPoint(**values)
    except (KeyError, TypeError) as error:
        raise ParameterError(f"{path}: a stored annulus point is malformed ({error})") from None


def load_study(path: str | Path = STUDY_FILE) -> AnnulusStudy:
    """The stored study (``ParameterError`` naming the file if it is missing or malformed)."""
    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"{path} is missing: run benchmarks/annulus_stroke_study.py")
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
        return AnnulusStudy(raw["params"], tuple(_point(r, path) for r in raw["points"]),
                            {k: tuple(_point(r, path) for r in v)
                             for k, v in raw["mesh_studies"].items()}, raw.get("command", ""),
                            {k: tuple(_point(r, path) for r in v)
                             for k, v in raw.get("inlet_studies", {}).items()})
    except (json.JSONDecodeError, KeyError) as error:
        raise ParameterError(f"{path}: not an annulus study file ({error})") from None


def mesh_study_gci(points: tuple[AnnulusPoint, ...]) -> GCIResult:
    """GCI (Celik et al. 2008) of the passage's ΔP on a mesh study's three meshes, h = (A/N)^½
    with A the meridional area of the case (the same on the three)."""
    ordered = sorted(points, key=lambda p: -p.cells)
    area = ordered[0].length_m * (ordered[0].outer_radius_m - ordered[0].inner_radius_m)
    return grid_convergence_index([cell_size_m(area, p.cells) for p in ordered],
                                  [p.dp_passage_Pa for p in ordered])


RERUN_RELATIVE_TOLERANCE = 2e-3
"""How closely a re-run of a stored point gives its stored ΔP: the runs stop once ΔP/Q has
settled to 1e-4 over the last 10 % of the iterations, at an iteration that depends on the wall
clock (the monitors are polled), as the hole RANS points (validation.calibration.rans)."""
