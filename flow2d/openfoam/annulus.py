"""The buffer's annulus between chambers as an OpenFOAM wedge case: write, run, read.

The geometry and the meridional mesh are flow2d's own
(``flow2d.cases.buffer.annulus_chambers_case``): the spool r < r_i over 0 < z < L in its bore r_o,
chambers spanning the bore from the axis, ``ANNULUS_CHAMBER_LENGTH_IN_GAPS`` gap widths long,
either side (the downstream one optionally lengthened, ``downstream_bore_radii``); square cells of
gap/n at the gap's corners (n cells across the gap). The meridional plane is revolved into a
5-degree wedge (blockmesh ``annulus`` layout). Patches: ``inlet`` (z = -Lc, the developed pipe
profile of the bore, each face the exact mean of 2 U (1 - r^2 / r_o^2)), ``outlet`` (z = L + Ld, p
= 0), ``moving_wall`` (the spool's side, axial speed = the passage's wall speed), ``wall`` (the
spool's end faces and the bore, at rest), ``axis``, ``front``/``back``. Laminar or k-omega SST
(Spalding's wall function on both walls), simpleFoam with the orifice case's numerics
(flow2d.openfoam.dictionaries), run steady until R has settled to the tolerance or
``max_iterations`` (an unsettled run is recorded as not converged: no time-averaged fallback here).

The passage's pressure drop (:attr:`AnnulusResult.dp_passage_Pa`) is the difference of the
chambers' cross-section mean pressure lines extrapolated to the gap's ends (z = 0 and L) from the
planes ``UPSTREAM_PLANES`` and ``DOWNSTREAM_PLANES``: the usual definition of a passage's loss
between two pipes, which leaves out the chambers' own wall friction (the bore's chambers have
1.8-40 times the gap's area, so at wide gaps their friction is a few % of the drop).
"""
from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from types import MappingProxyType

import numpy as np

from flow2d.cases.buffer import ANNULUS_BASE_CELLS_ACROSS, PassageGeometry, passage_case
from flow2d.errors import CaseError
from flow2d.openfoam.blockmesh import WedgeMesh
from flow2d.openfoam.case import (CASE_FILE, DEFAULT_RESISTANCE_TOLERANCE,
                                  DEFAULT_WEDGE_ANGLE_deg, InletProfile, Turbulence)
from flow2d.openfoam.dictionaries import (NUT_WALL_FUNCTION, boundary_field,
                                          inlet_face_velocities_m_s, inlet_turbulence)
from flow2d.openfoam.environment import OpenFOAMError, OpenFOAMInstall, find_openfoam
from flow2d.openfoam.foamfile import write_foam_file
from flow2d.openfoam.writer import write_system_and_constant
from flow2d.openfoam.reader import (cell_fields, full_flow_rate_m3_s, read_history, read_log,
                                    read_y_plus, resistance_history, steady_change)
from flow2d.openfoam.runner import DEFAULT_TIMEOUT_s, run_application, run_steady
from lumped.passages import annulus_reynolds

ANNULUS_CASE_KIND = "annulus_chambers"
ANNULUS_MAX_ITERATIONS = 8000
UPSTREAM_PLANES = (0.9, 0.5)
"""Planes of the upstream pressure line, in chamber lengths before the gap (z = -f Lc)."""
DOWNSTREAM_PLANES = (0.5, 0.9)
"""Planes of the downstream pressure line, in downstream chamber lengths after the gap
(z = L + f Ld)."""
RECOVERY_CHAMBER_IN_BORE_RADII = 20.0
"""Downstream chamber length (``downstream_bore_radii``) of the stored runs, in bore radii:
the annular jet leaves a recirculation behind the spool's end face (radius r_i) and the
pressure recovers over several r_i; with flow2d's 40 gaps (3-13 r_o at the landing's wide gaps)
the pressure line's planes lay inside that recovery (t = 70.6 ms: the line's ΔP 30 % above the
inlet-outlet one)."""
MAX_EXTENSION_CELL_IN_BORE_RADII = 0.25
FLUX_RTOL = 1e-6


@dataclass(frozen=True)
class AnnulusWedgeCase:
    """The annulus between chambers as a wedge case (SI units).

    Attributes
    ----------
    inner_radius_m, outer_radius_m, length_m : float
        The spool guide r_i, the bore r_o and the gap's length L, m.
    chamber_length_m : float
        Lc of the upstream chamber (radius r_o), m.
    downstream_length_m : float
        Ld of the downstream chamber (flow2d's Lc, or longer), m.
    flow_rate_m3_s : float
        Q through the whole annulus, m^3/s (> 0).
    inner_wall_speed_m_s : float
        Axial speed of the spool's side along the flow, m/s.
    viscosity_Pa_s, density_kg_m3 : float
    cells_across : int
        Cells across the gap (flow2d's mesh, square cells of gap/n at its corners).
    mesh : WedgeMesh
    turbulence : Turbulence
    max_iterations : int
    resistance_tolerance : float
        The steady solve stops once R = ΔP/Q has settled to it over the last 10 % of the
        iterations.
    """

    inner_radius_m: float
    outer_radius_m: float
    length_m: float
    chamber_length_m: float
    downstream_length_m: float
    flow_rate_m3_s: float
    inner_wall_speed_m_s: float
    viscosity_Pa_s: float
    density_kg_m3: float
    cells_across: int
    mesh: WedgeMesh
    turbulence: Turbulence = Turbulence.LAMINAR
    max_iterations: int = ANNULUS_MAX_ITERATIONS
    resistance_tolerance: float = DEFAULT_RESISTANCE_TOLERANCE
    inlet_profile: InletProfile = InletProfile.DEVELOPED

    @property
    def kinematic_viscosity_m2_s(self) -> float:
        return self.viscosity_Pa_s / self.density_kg_m3

    @property
    def chamber_radius_m(self) -> float:
        """The chambers span the bore: r_o, m."""
        return self.outer_radius_m

    @property
    def inlet_velocity_m_s(self) -> float:
        """Mean axial velocity on the inlet, Q / (pi r_o^2), m/s."""
        return self.flow_rate_m3_s / (math.pi * self.outer_radius_m**2)

    @property
    def reynolds(self) -> float:
        """Gap Reynolds number rho V D_h / mu, D_h = 2 (r_o - r_i)."""
        return annulus_reynolds(self.flow_rate_m3_s, self.inner_radius_m, self.outer_radius_m,
                                self.density_kg_m3, self.viscosity_Pa_s)

    @property
    def cells(self) -> int:
        return self.mesh.cells


def annulus_wedge_case(geometry: PassageGeometry, flow_rate_m3_s: float, *,
                       viscosity_Pa_s: float, density_kg_m3: float, refine: int = 0,
                       cells_across: int | None = None,
                       turbulence: Turbulence | str = Turbulence.LAMINAR,
                       wedge_angle_deg: float = DEFAULT_WEDGE_ANGLE_deg,
                       max_iterations: int = ANNULUS_MAX_ITERATIONS,
                       resistance_tolerance: float = DEFAULT_RESISTANCE_TOLERANCE,
                       downstream_bore_radii: float | None = None,
                       inlet_profile: InletProfile | str = InletProfile.DEVELOPED,
                       upstream_bore_radii: float | None = None) -> AnnulusWedgeCase:
    """The wedge case of flow2d's annulus between chambers for ``geometry`` (an annulus
    ``PassageGeometry``: r_i, r_o, L, wall speed) at ``flow_rate_m3_s`` (> 0), on flow2d's mesh
    at ``refine`` (or ``cells_across``); a ``CaseError`` names a bad parameter.

    ``downstream_bore_radii``: the downstream chamber lengthened to this many bore radii (its
    cells continue flow2d's growth up to MAX_EXTENSION_CELL_IN_BORE_RADII r_o at flow2d's 16
    cells across, in proportion to the cell size elsewhere); None keeps flow2d's (the matched
    mesh). ``upstream_bore_radii``: the upstream chamber lengthened likewise (the inlet moved
    upstream; its pressure line's planes stay at the same fractions of it). ``inlet_profile``:
    ``developed`` (the laminar pipe profile of the bore) or ``plug``."""
    if not geometry.is_annulus:
        raise CaseError(f"annulus_wedge_case needs the annulus, got passage {geometry.name!r}")
    if not flow_rate_m3_s > 0.0:
        raise CaseError(f"flow_rate_m3_s must be positive, got {flow_rate_m3_s!r}")
    angle = float(wedge_angle_deg)
    if not 0.0 < angle <= 10.0:
        raise CaseError(f"wedge_angle_deg must lie in (0, 10], got {wedge_angle_deg!r}")
    if not 0.0 < float(resistance_tolerance) < 1.0:
        raise CaseError(f"resistance_tolerance must lie in (0, 1), got {resistance_tolerance!r}")
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, int) \
            or max_iterations < 1:
        raise CaseError(f"max_iterations must be a positive integer, got {max_iterations!r}")
    try:
        model = Turbulence(turbulence)
    except ValueError:
        raise CaseError(f"turbulence must be one of {[t.value for t in Turbulence]}, got "
                        f"{turbulence!r}") from None
    try:
        profile = InletProfile(inlet_profile)
    except ValueError:
        raise CaseError(f"inlet_profile must be one of {[t.value for t in InletProfile]}, got "
                        f"{inlet_profile!r}") from None
    flow2d_case = passage_case(geometry, flow_rate_m3_s, viscosity_Pa_s, density_kg_m3, refine,
                               cells_across)
    p = flow2d_case.parameters
    ri, ro, length, lc = (p["inner_radius_m"], p["outer_radius_m"], p["length_m"],
                          p["chamber_length_m"])
    mesh = flow2d_case.problem.mesh
    z_nodes = tuple(map(float, mesh.z_nodes_m))
    downstream = lc
    if downstream_bore_radii is not None:
        downstream = max(lc, float(downstream_bore_radii) * ro)
        cap = (MAX_EXTENSION_CELL_IN_BORE_RADII * ro * ANNULUS_BASE_CELLS_ACROSS
               / p["cells_across"])   # refined with the rest of the mesh
        z_nodes = _extended(z_nodes, length + downstream, cap)
    upstream = lc
    if upstream_bore_radii is not None and float(upstream_bore_radii) * ro > lc:
        upstream = float(upstream_bore_radii) * ro
        cap = (MAX_EXTENSION_CELL_IN_BORE_RADII * ro * ANNULUS_BASE_CELLS_ACROSS
               / p["cells_across"])
        z_nodes = tuple(-z for z in reversed(_extended(tuple(-z for z in reversed(z_nodes)),
                                                       upstream, cap)))
    wedge = WedgeMesh(z_nodes, tuple(map(float, mesh.r_nodes_m)),
                      (-upstream, 0.0, length, length + downstream), (0.0, ri, ro), angle,
                      "annulus")
    return AnnulusWedgeCase(ri, ro, length, upstream, downstream, float(flow_rate_m3_s),
                            float(geometry.wall_speed_m_s), float(viscosity_Pa_s),
                            float(density_kg_m3), int(p["cells_across"]), wedge, model,
                            max_iterations, float(resistance_tolerance), profile)


def _extended(nodes: tuple, end_m: float, max_cell_m: float) -> tuple:
    """``nodes`` continued to ``end_m``: each cell the last growth ratio times the one before,
    at most ``max_cell_m``, the last ones stretched evenly to end exactly at ``end_m``."""
    z = list(nodes)
    growth = max(1.0, (z[-1] - z[-2]) / (z[-2] - z[-3]))
    size = z[-1] - z[-2]
    while z[-1] < end_m:
        size = min(size * growth, max_cell_m)
        z.append(z[-1] + size)
    start = len(nodes) - 1
    scale = (end_m - z[start]) / (z[-1] - z[start])
    return tuple(z[:start + 1]) + tuple(z[start] + scale * (x - z[start]) for x in z[start + 1:])


def _fields(case: AnnulusWedgeCase) -> dict[str, tuple[str, dict]]:
    """The 0/ fields: name -> (class, dictionary)."""
    patches = case.mesh.patches
    laminar = case.turbulence is Turbulence.LAMINAR
    values = inlet_face_velocities_m_s(case)
    inlet = {"type": "fixedValue", "value": f"nonuniform List<vector> {len(values)} (" +
             " ".join(f"({float(u)!r} 0 0)" for u in values) + ")"}
    outlet = ({"type": "zeroGradient"} if laminar else
              {"type": "inletOutlet", "inletValue": "uniform (0 0 0)", "value": "uniform (0 0 0)"})
    moving = {"type": "fixedValue", "value": f"uniform ({case.inner_wall_speed_m_s!r} 0 0)"}
    fields = {"U": ("volVectorField", {
        "dimensions": "[0 1 -1 0 0 0 0]", "internalField": "uniform (0 0 0)",
        "boundaryField": boundary_field({"inlet": inlet, "outlet": outlet, "moving_wall": moving,
                                         "wall": {"type": "noSlip"}}, patches)})}
    zero_gradient = {"type": "zeroGradient"}
    fields["p"] = ("volScalarField", {
        "dimensions": "[0 2 -2 0 0 0 0]", "internalField": "uniform 0",
        "boundaryField": boundary_field({
            "inlet": zero_gradient, "outlet": {"type": "fixedValue", "value": "uniform 0"},
            "moving_wall": zero_gradient, "wall": zero_gradient}, patches)})
    if laminar:
        return fields
    k, omega = inlet_turbulence(case)
    for name, value, wall, dims in (("k", k, "kqRWallFunction", "[0 2 -2 0 0 0 0]"),
                                    ("omega", omega, "omegaWallFunction", "[0 0 -1 0 0 0 0]")):
        uniform = f"uniform {value!r}"
        on_wall = {"type": wall, "value": uniform}
        fields[name] = ("volScalarField", {
            "dimensions": dims, "internalField": uniform,
            "boundaryField": boundary_field({
                "inlet": {"type": "fixedValue", "value": uniform},
                "outlet": {"type": "inletOutlet", "inletValue": uniform, "value": uniform},
                "moving_wall": on_wall, "wall": on_wall}, patches)})
    calculated = {"type": "calculated", "value": "uniform 0"}
    wall_nut = {"type": NUT_WALL_FUNCTION, "value": "uniform 0"}
    fields["nut"] = ("volScalarField", {
        "dimensions": "[0 2 -1 0 0 0 0]", "internalField": "uniform 0",
        "boundaryField": boundary_field({"inlet": calculated, "outlet": calculated,
                                         "moving_wall": wall_nut, "wall": wall_nut}, patches)})
    return fields


def write_annulus_case(case: AnnulusWedgeCase, folder: Path) -> Path:
    """Write the complete case into ``folder`` (use a fresh folder per run)."""
    folder = Path(folder)
    write_system_and_constant(case, folder)
    for name, (kind, field) in _fields(case).items():
        write_foam_file(folder / "0" / name, kind, field)
    record = asdict(case) | {"kind": ANNULUS_CASE_KIND, "turbulence": case.turbulence.value,
                             "inlet_profile": case.inlet_profile.value, "cells": case.cells}
    (folder / CASE_FILE).write_text(json.dumps(record, indent=1), encoding="utf-8")
    return folder


@dataclass(frozen=True)
class AnnulusResult:
    """One run of the annulus between chambers (SI units, the whole annulus).

    Attributes
    ----------
    case_dir : str
    turbulence : str
    flow_rate_m3_s : float
        Q through the inlet (checked against the case's to 1e-6).
    dp_Pa : float
        Area-mean pressure of the inlet minus the outlet's (chambers included).
    dp_passage_Pa : float
        The passage's drop: the chambers' mean-pressure lines extrapolated to z = 0 and L.
    reynolds : float
        Gap Re rho V D_h / mu.
    cells, iterations : int
    wall_time_s : float
    resistance_change : float
        Relative range of ΔP/Q over the last 10 % of the iterations.
    tolerance : float
    converged : bool
        The range within the tolerance (the steady solve settled).
    initial_residuals : Mapping[str, float]
        Each field's initial residual at its last solve.
    continuity_error : float
    y_plus : Mapping[str, tuple[float, float, float]]
        (min, max, mean) y+ per wall patch (k-omega SST runs).
    """

    case_dir: str
    turbulence: str
    flow_rate_m3_s: float
    dp_Pa: float
    dp_passage_Pa: float
    reynolds: float
    cells: int
    iterations: int
    wall_time_s: float
    resistance_change: float
    tolerance: float
    converged: bool
    initial_residuals: MappingProxyType
    continuity_error: float
    y_plus: MappingProxyType


def run_annulus_case(case: AnnulusWedgeCase, case_dir: Path,
                     install: OpenFOAMInstall | None = None,
                     timeout_s: float = DEFAULT_TIMEOUT_s) -> AnnulusResult:
    """blockMesh, checkMesh and simpleFoam on a case written by :func:`write_annulus_case`;
    the result read back (the fields of the last iteration with their cell centres)."""
    case_dir = Path(case_dir).resolve()
    install = install or find_openfoam()
    wall = run_application(install, case_dir, "blockMesh", timeout_s)
    wall += run_application(install, case_dir, "checkMesh", timeout_s)
    log = (case_dir / "log.checkMesh").read_text(encoding="utf-8", errors="replace")
    if "Mesh OK." not in log:
        raise OpenFOAMError(f"checkMesh found problems with the mesh; see {case_dir}/log.checkMesh")
    wall += run_steady(install, case, case_dir, timeout_s)
    return read_annulus_result(case, case_dir, wall, install)


def read_annulus_result(case: AnnulusWedgeCase, case_dir: Path, wall_time_s: float,
                        install: OpenFOAMInstall) -> AnnulusResult:
    """The result of a run annulus case (module docstring)."""
    history = read_history(case_dir, "0")
    resistance = resistance_history(case, history)
    q = float(full_flow_rate_m3_s(case, history.inlet_flux[-1]))
    if not math.isclose(q, case.flow_rate_m3_s, rel_tol=FLUX_RTOL):
        raise OpenFOAMError(f"{case_dir}: the inlet carries Q = {q!r} m^3/s, not the case's "
                            f"{case.flow_rate_m3_s!r}")
    change = steady_change(resistance)
    log = read_log(Path(case_dir) / "log.simpleFoam")
    field = cell_fields(case_dir, ("p",), install)
    return AnnulusResult(str(case_dir), case.turbulence.value, q, float(resistance[-1]) * q,
                         passage_drop_Pa(case, field), case.reynolds, case.cells,
                         len(history.time), float(wall_time_s), change,
                         case.resistance_tolerance, bool(change <= case.resistance_tolerance),
                         log.initial_residuals, log.continuity_error, read_y_plus(case_dir, "0"))


def section_mean_pressure_Pa(case: AnnulusWedgeCase, field: dict,
                             z_m: float) -> tuple[float, float]:
    """(z of the cell column whose centres lie nearest z_m, m; its volume-weighted mean
    pressure, Pa)."""
    z = np.asarray(field["z_m"])
    nearest = float(z[np.argmin(np.abs(z - z_m))])
    column = np.abs(z - nearest) <= 1e-9 * max(1.0, abs(nearest))
    weights = np.asarray(field["V_m3"])[column]
    return nearest, case.density_kg_m3 * float(np.sum(np.asarray(field["p"])[column] * weights)
                                               / np.sum(weights))


def passage_drop_Pa(case: AnnulusWedgeCase, field: dict) -> float:
    """The chambers' mean-pressure lines through UPSTREAM_PLANES and DOWNSTREAM_PLANES,
    extrapolated to the gap's ends: p_up(0) - p_down(L), Pa."""
    lc, ld, length = case.chamber_length_m, case.downstream_length_m, case.length_m
    up = [section_mean_pressure_Pa(case, field, -f * lc) for f in UPSTREAM_PLANES]
    down = [section_mean_pressure_Pa(case, field, length + f * ld) for f in DOWNSTREAM_PLANES]
    return _line_at(up, 0.0) - _line_at(down, length)


def _line_at(points, z_m: float) -> float:
    (z0, p0), (z1, p1) = points
    return p0 + (p1 - p0) * (z_m - z0) / (z1 - z0)
