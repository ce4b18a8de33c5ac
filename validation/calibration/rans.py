"""OpenFOAM RANS (k-omega SST) of the buffer's holes above flow2d's laminar reach, stored as data.

Each point is one hole of the physical buffer (``flow2d.cases.buffer.passage_geometry``) as the
wedge case of ``flow2d.openfoam.orifice_wedge_case`` (chambers of ten hole radii, developed
inlet, wall-resolved mesh family) at one hole Reynolds number, solved by simpleFoam with
k-omega SST and Spalding's wall function. A run gives C_d = Q / (A sqrt(2 dP / rho)) with its
convergence evidence; :func:`run_point` turns it into a flat record (:class:`RansPoint`) that the
stored study (data/rans_buffer.json, written by ``benchmarks/rans_buffer_study.py``) holds and
that ``hpbuffer calibrate --model physical`` copies into the calibration file, so that a machine
without OpenFOAM uses the numbers as data.
"""
from __future__ import annotations

import json
import math
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path

from flow2d.cases.buffer import passage_geometry
from flow2d.openfoam import (MeshFamily, Turbulence, find_openfoam, flow_rate_for_hole_reynolds,
                             orifice_wedge_case, run_case, write_case)
from flow2d.openfoam import read_result
from flow2d.openfoam.case import (DEFAULT_MAX_ITERATIONS, DEFAULT_RESISTANCE_TOLERANCE,
                                  DEFAULT_WEDGE_ANGLE_deg,
                                  INLET_MIXING_LENGTH_PER_DIAMETER, INLET_TURBULENCE_INTENSITY)
from flow2d.openfoam.reader import RUN_FILE, cell_fields
from flow2d.openfoam.runner import DEFAULT_TIMEOUT_s, run_application, run_steady
from lumped.datafile import write_text_atomic
from lumped.errors import ParameterError

STUDY_FILE = "rans_buffer.json"
RANS_PASSAGES = ("inner_holes", "flow_hole", "spool_holes", "one_way_valve")
POINT_REFINE = 1
"""Mesh level of the stored points (wall-resolved family, 4,656 cells at L/a = 2 and level 1)."""
MESH_STUDY_REFINES = (0, 1, 2)
STEADY_ONLY_ITERATIONS = 4000
"""The finest level of the mesh study is run steady only, capped at this many iterations: there R
kept oscillating (its range over the last 10 % of 4,000 iterations 1.1e-3, relative), and the
time-averaged fallback (pimpleFoam, Courant 0.5 on 1e-5 m cells at 240 m/s) would take about
2e5 steps. Its record says so: converged false, resistance_change that range."""
# What the calibration of the 3 m/s landing needs: each hole at 2-3 Re above the laminar reach,
# spanning the landing's range (inner holes up to 3.4e4, flow hole 1.9e4, spool holes 2e3 in
# compression; the one-way valve only on rebound, up to 4.8e3: at 5e3 its steady solve
# oscillated by 1e-4 in R past 4,600 iterations, so its points stop at 3e3).
STUDY_POINTS = {"inner_holes": (3.0e3, 1.0e4, 3.0e4), "flow_hole": (3.0e3, 1.0e4, 2.0e4),
                "spool_holes": (2.0e3, 4.0e3), "one_way_valve": (2.0e3, 3.0e3)}
MESH_STUDY_POINT = ("inner_holes", 3.0e4)
LAMINAR_POINTS = {"inner_holes": (1.0e3,), "flow_hole": (1.0e3,),
                  "spool_holes": (6.0e2, 1.1e3)}
"""Laminar OpenFOAM points (simpleFoam without a turbulence model, pimpleFoam time-averaged where
the steady solve oscillates) between flow2d's laminar reach (its steady Newton solve stalls
above Re ~300 in these long holes) and the turbulent points: the landing's spool holes run at Re
300-1100 over most of the compression, the flow hole passes 1000-2000 near its end."""
LAMINAR_REFINE = 1
"""Mesh level of the laminar points (flow2d's meridional mesh family: the matched one)."""
LAMINAR_MAX_ITERATIONS = 6000
"""The laminar points run steady only, capped: a jet that does not settle is recorded as not
converged (and left out of the tables) rather than time-averaged for hours."""
RERUN_RELATIVE_TOLERANCE = 2e-3
"""How closely a re-run of a stored point must give its stored C_d: the runs stop once R has
settled to 1e-4 over the last 10 % of the iterations, at an iteration that depends on the wall
clock (the monitors are polled), so two runs differ by up to about that settling."""


@dataclass(frozen=True)
class RansPoint:
    """One OpenFOAM RANS run of one hole set's single hole (SI units).

    Attributes
    ----------
    passage : str
    reynolds : float
        Hole Reynolds number rho V d / mu on the mean hole velocity.
    diameter_m, length_m : float
        The hole.
    refine : int
        Wall-resolved mesh level.
    cells : int
    discharge_coefficient : float
        Q / (A sqrt(2 dP / rho)).
    dp_Pa, flow_rate_m3_s : float
        The hole's drop and flow (one hole).
    y_plus_hole_wall, y_plus_wall : tuple of float
        (min, max, mean) y+ of the hole wall and of the plate and chamber walls.
    iterations : int
    resistance_change : float
        Relative range of R over the last 10 % of the iterations.
    converged : bool
    method : str
        simpleFoam or pimpleFoam-time-average.
    turbulence : str
        kOmegaSST (wall-resolved mesh family) or laminar (flow2d's mesh family).
    residuals : dict
        Each field's initial (normalised) residual at its last solve.
    openfoam_version : str
    wall_time_s : float
    settings : dict
        Turbulence model, mesh family, wedge angle, inlet profile and turbulence.
    """
    passage: str
    reynolds: float
    diameter_m: float
    length_m: float
    refine: int
    cells: int
    discharge_coefficient: float
    dp_Pa: float
    flow_rate_m3_s: float
    y_plus_hole_wall: tuple[float, float, float]
    y_plus_wall: tuple[float, float, float]
    iterations: int
    resistance_change: float
    converged: bool
    method: str
    turbulence: str = Turbulence.K_OMEGA_SST.value
    residuals: dict = field(default_factory=dict)
    openfoam_version: str = ""
    wall_time_s: float = math.nan
    settings: dict = field(default_factory=dict)

    @property
    def key(self) -> str:
        """``<passage>_re_<Re>_r<refine>`` (``_laminar`` appended for a laminar run), a
        TOML-safe name of the point."""
        suffix = "_laminar" if self.turbulence == Turbulence.LAMINAR.value else ""
        return f"{self.passage}_re_{self.reynolds:.0f}_r{self.refine}{suffix}"

    def as_dict(self) -> dict:
        out = asdict(self)
        out["y_plus_hole_wall"] = list(self.y_plus_hole_wall)
        out["y_plus_wall"] = list(self.y_plus_wall)
        return out


def case_settings(turbulence: Turbulence = Turbulence.K_OMEGA_SST) -> dict:
    """The settings shared by every stored run (what a reader needs to redo one)."""
    if turbulence is Turbulence.LAMINAR:
        return {"solver": "simpleFoam (SIMPLEC), laminar; pimpleFoam time average if the "
                          "steady solve oscillates",
                "mesh_family": MeshFamily.FLOW2D.value, "wedge_angle_deg": DEFAULT_WEDGE_ANGLE_deg,
                "inlet_profile": "developed",
                "chambers": "radius and length 10 hole radii (flow2d.cases.orifice_case)",
                "resistance_tolerance": DEFAULT_RESISTANCE_TOLERANCE}
    return {"solver": "simpleFoam (SIMPLEC), k-omega SST, nutUSpaldingWallFunction",
            "mesh_family": MeshFamily.WALL_RESOLVED.value,
            "wedge_angle_deg": DEFAULT_WEDGE_ANGLE_deg, "inlet_profile": "developed",
            "inlet_turbulence_intensity": INLET_TURBULENCE_INTENSITY,
            "inlet_mixing_length_per_chamber_diameter": INLET_MIXING_LENGTH_PER_DIAMETER,
            "chambers": "radius and length 10 hole radii (flow2d.cases.orifice_case)",
            "resistance_tolerance": DEFAULT_RESISTANCE_TOLERANCE}


def hole_of(buffer, passage: str) -> tuple[float, float]:
    """(diameter, length) in m of one hole of ``passage`` in ``buffer``."""
    if passage not in RANS_PASSAGES:
        raise ParameterError(f"RANS points are for the holes {', '.join(RANS_PASSAGES)}, "
                             f"got {passage!r}")
    geometry = passage_geometry(buffer, passage)
    return 2.0 * geometry.radius_m, geometry.length_m


def run_point(buffer, passage: str, reynolds: float, refine: int = POINT_REFINE,
              folder: str | Path | None = None, install=None,
              turbulence: Turbulence = Turbulence.K_OMEGA_SST,
              steady_only_iterations: int | None = None) -> RansPoint:
    """Write, run and read one OpenFOAM point of ``passage`` at the hole Reynolds number
    ``reynolds`` (k-omega SST on the wall-resolved mesh, or laminar on flow2d's mesh family; in
    ``folder``, default a temporary folder removed afterwards); needs OpenFOAM
    (``flow2d.openfoam.OpenFOAMError`` naming the install command otherwise).
    ``steady_only_iterations``: simpleFoam alone, at most that many iterations, no time-averaged
    fallback (the record's ``converged`` tells whether R settled)."""
    install = install or find_openfoam()
    d, length = hole_of(buffer, passage)
    mu, rho = buffer.oil.viscosity_Pa_s, buffer.oil.density_kg_m3
    case = orifice_wedge_case(d / 2.0, length, flow_rate_for_hole_reynolds(reynolds, d / 2.0, mu,
                                                                           rho),
                              viscosity_Pa_s=mu, density_kg_m3=rho, refine=refine,
                              turbulence=turbulence,
                              mesh_family=(MeshFamily.FLOW2D if turbulence is Turbulence.LAMINAR
                                           else MeshFamily.WALL_RESOLVED),
                              max_iterations=steady_only_iterations or DEFAULT_MAX_ITERATIONS)
    with tempfile.TemporaryDirectory(prefix="hpbuffer-rans-") as scratch:
        target = Path(folder) if folder is not None else Path(scratch) / "case"
        write_case(case, target)
        result = (run_case(target, install=install) if steady_only_iterations is None
                  else _run_steady_only(case, target, install))
    return RansPoint(passage, float(reynolds), d, length, refine, result.cells,
                     result.discharge_coefficient, result.dp_Pa, result.flow_rate_m3_s,
                     tuple(result.y_plus.get("hole_wall", (math.nan,) * 3)),
                     tuple(result.y_plus.get("wall", (math.nan,) * 3)), result.iterations,
                     result.resistance_change, bool(result.converged), result.method.value,
                     turbulence.value, dict(result.initial_residuals), install.version,
                     result.wall_time_s, case_settings(turbulence))


def _run_steady_only(case, folder: Path, install):
    """blockMesh, checkMesh and simpleFoam (up to the case's max_iterations), read back."""
    folder = Path(folder).resolve()
    wall = sum(run_application(install, folder, app, DEFAULT_TIMEOUT_s)
               for app in ("blockMesh", "checkMesh"))
    wall += run_steady(install, case, folder, DEFAULT_TIMEOUT_s)
    (folder / RUN_FILE).write_text(json.dumps({"method": "simpleFoam", "wall_time_s": wall,
                                               "openfoam_version": install.version}),
                                   encoding="utf-8")
    return read_result(folder)


@dataclass(frozen=True)
class RansStudy:
    """The stored RANS points of one buffer: the points of the calibration (at POINT_REFINE)
    and the mesh study of one of them (MESH_STUDY_REFINES)."""
    parameter_file: str
    points: tuple[RansPoint, ...]
    mesh_study: tuple[RansPoint, ...]
    command: str = ""

    def for_passage(self, passage: str) -> tuple[RansPoint, ...]:
        return tuple(sorted((p for p in self.points if p.passage == passage),
                            key=lambda p: p.reynolds))

    def coarsest_mesh_point(self) -> RansPoint:
        """The mesh study's coarsest run: the one CI re-runs."""
        return min(self.mesh_study, key=lambda p: p.refine)


def write_study(path: str | Path, study: RansStudy) -> Path:
    """Write ``study`` as JSON, atomically."""
    payload = {"parameter_file": study.parameter_file, "command": study.command,
               "points": [p.as_dict() for p in study.points],
               "mesh_study": [p.as_dict() for p in study.mesh_study]}
    write_text_atomic(path, json.dumps(payload, indent=1) + "\n")
    return Path(path)


def _point(row: dict, path: Path) -> RansPoint:
    try:
        row = dict(row, y_plus_hole_wall=tuple(row["y_plus_hole_wall"]),
                   y_plus_wall=tuple(row["y_plus_wall"]))
        point = RansPoint(**row)
    except (KeyError, TypeError) as error:
        raise ParameterError(f"{path}: a RANS point is malformed ({error})") from None
    if not (math.isfinite(point.discharge_coefficient) and 0.0 < point.discharge_coefficient < 1.0):
        raise ParameterError(f"{path}: {point.key} has discharge_coefficient "
                             f"{point.discharge_coefficient!r}, not in (0, 1)")
    return point


def load_study(path: str | Path) -> RansStudy:
    """Read a stored study (``write_study``); ParameterError naming the file if unreadable."""
    path = Path(path)
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as error:
        raise ParameterError(f"{path}: cannot read the stored RANS study ({error}); regenerate "
                             "it with benchmarks/rans_buffer_study.py") from None
    return RansStudy(raw.get("parameter_file", ""),
                     tuple(_point(r, path) for r in raw.get("points", [])),
                     tuple(_point(r, path) for r in raw.get("mesh_study", [])),
                     raw.get("command", ""))


FIELD_FILE = "rans_field_inner_holes.npz"
"""The pressure field of the mesh study's point at POINT_REFINE (the force peak's hole), stored
beside the study for the report's picture: cell centres (z, r) and p in SI units."""


def pressure_field(case_dir: str | Path, density_kg_m3: float, install=None) -> dict:
    """(z, r, p) of a run case's last time: cell centres in m (OpenFOAM's x is the axis) and the
    pressure in Pa relative to the outlet (``flow2d.openfoam.reader.cell_fields``)."""
    field = cell_fields(Path(case_dir), ("p",), install or find_openfoam())
    return {"z_m": [float(v) for v in field["z_m"]], "r_m": [float(v) for v in field["r_m"]],
            "p_Pa": [density_kg_m3 * float(v) for v in field["p"]]}
