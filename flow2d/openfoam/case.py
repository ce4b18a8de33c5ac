"""The orifice as a runnable OpenFOAM wedge case: parameters, then one writer.

``orifice_wedge_case`` takes the arguments of ``flow2d.cases.orifice_case`` (hole radius a,
length L, chamber radius Rc and length Lc, flow rate Q, oil, refine level or cells per
radius) and returns an :class:`OrificeWedgeCase`; ``write_case`` writes it as a complete case
folder (``system``, ``constant``, ``0``, and ``hpbuffer_case.json`` with the parameters the
reader needs). The meridional mesh is flow2d's own (same node lines), so the two solvers can
be compared on matched meshes.

What the case solves: steady incompressible flow (simpleFoam, SIMPLEC), laminar by default
or k-omega SST with wall functions; ``inlet`` (z = -Lc) carries Q with a fully developed
chamber profile (each face the exact mean of 2 U (1 - r^2/Rc^2) over its annulus, so the
faces carry Q exactly) or a uniform one; ``outlet`` (z = L + Lc) p = 0 with zero-gradient
velocity; ``hole_wall`` and ``wall`` no slip; ``front``/``back`` wedge; ``axis`` empty. The
area-averaged (kinematic) pressure of the inlet and outlet and the flux through both are
written at every iteration (surfaceFieldValue function objects) for the reader.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

from flow2d.cases import orifice_case
from flow2d.errors import CaseError
from flow2d.openfoam.blockmesh import WedgeMesh, wall_resolved_nodes
from lumped.passages import disc_area_m2

CASE_FILE = "hpbuffer_case.json"
DEFAULT_WEDGE_ANGLE_deg = 5.0
DEFAULT_MAX_ITERATIONS = 20000
DEFAULT_RESISTANCE_TOLERANCE = 1e-4
# Inlet turbulence of the k-omega SST case: intensity and mixing length / chamber diameter
# (the usual pipe-inlet estimate, l = 0.07 D); C_mu = 0.09.
INLET_TURBULENCE_INTENSITY = 0.05
INLET_MIXING_LENGTH_PER_DIAMETER = 0.07
C_MU = 0.09
# The functionObjects the reader reads (name -> patch, operation, field).
MONITORS = {"inlet_pressure": ("inlet", "areaAverage", "p"),
            "outlet_pressure": ("outlet", "areaAverage", "p"),
            "inlet_flux": ("inlet", "sum", "phi"),
            "outlet_flux": ("outlet", "sum", "phi")}


class Turbulence(str, Enum):
    """Flow model of the case."""

    LAMINAR = "laminar"
    K_OMEGA_SST = "kOmegaSST"


class MeshFamily(str, Enum):
    """Where the meridional node lines come from."""

    FLOW2D = "flow2d"                # flow2d's orifice mesh: the matched comparison
    WALL_RESOLVED = "wall_resolved"  # clustered onto the walls (blockmesh.wall_resolved_nodes)


class InletProfile(str, Enum):
    """Velocity profile on the inlet."""

    DEVELOPED = "developed"
    PLUG = "plug"


@dataclass(frozen=True)
class OrificeWedgeCase:
    """An orifice (chamber - hole - chamber) wedge case, SI units throughout.

    Attributes
    ----------
    radius_m, length_m : float
        Hole radius a and length L, m.
    chamber_radius_m, chamber_length_m : float
        Rc and Lc, m.
    flow_rate_m3_s : float
        Q through the whole (360 degree) orifice, m^3/s.
    viscosity_Pa_s, density_kg_m3 : float
        Fluid; OpenFOAM solves with nu = mu / rho and kinematic pressure p / rho.
    cells_per_radius : int
        Cells across the hole radius.
    mesh : WedgeMesh
        Node lines and wedge angle.
    turbulence : Turbulence
    inlet_profile : InletProfile
    mesh_family : MeshFamily
    max_iterations : int
        SIMPLE iterations at most.
    resistance_tolerance : float
        Largest relative change of R over the last 10 % of the iterations accepted as
        converged; the steady solve stops once R has settled to it.
    """

    radius_m: float
    length_m: float
    chamber_radius_m: float
    chamber_length_m: float
    flow_rate_m3_s: float
    viscosity_Pa_s: float
    density_kg_m3: float
    cells_per_radius: int
    mesh: WedgeMesh
    turbulence: Turbulence = Turbulence.LAMINAR
    inlet_profile: InletProfile = InletProfile.DEVELOPED
    mesh_family: MeshFamily = MeshFamily.FLOW2D
    max_iterations: int = DEFAULT_MAX_ITERATIONS
    resistance_tolerance: float = DEFAULT_RESISTANCE_TOLERANCE

    @property
    def kinematic_viscosity_m2_s(self) -> float:
        return self.viscosity_Pa_s / self.density_kg_m3

    @property
    def inlet_velocity_m_s(self) -> float:
        """Mean axial velocity on the inlet, Q / (pi Rc^2), m/s."""
        return self.flow_rate_m3_s / (math.pi * self.chamber_radius_m**2)

    @property
    def cells(self) -> int:
        return self.mesh.cells


def orifice_wedge_case(radius_m: float, length_m: float, flow_rate_m3_s: float, *,
                       viscosity_Pa_s: float, density_kg_m3: float,
                       chamber_radius_m: float | None = None,
                       chamber_length_m: float | None = None, refine: int = 0,
                       cells_per_radius: int | None = None,
                       turbulence: Turbulence | str = Turbulence.LAMINAR,
                       inlet_profile: InletProfile | str = InletProfile.DEVELOPED,
                       mesh_family: MeshFamily | str = MeshFamily.FLOW2D,
                       wedge_angle_deg: float = DEFAULT_WEDGE_ANGLE_deg,
                       max_iterations: int = DEFAULT_MAX_ITERATIONS,
                       resistance_tolerance: float = DEFAULT_RESISTANCE_TOLERANCE,
                       jet_grading: bool = False) -> OrificeWedgeCase:
    """The wedge case of ``flow2d.cases.orifice_case(...)`` with the same arguments.

    The geometry, defaults (chambers of 10 hole radii, the paper's oil) and the meridional
    mesh (``refine`` level or ``cells_per_radius``) are flow2d's, checked by it (a
    ``CaseError`` names a bad parameter). Extra: ``turbulence`` (``laminar`` or
    ``kOmegaSST``), ``mesh_family`` (``flow2d``, or ``wall_resolved``: node lines clustered
    onto the walls, level ``refine``), ``wedge_angle_deg`` (0 < angle <= 10),
    ``max_iterations`` and ``resistance_tolerance`` (see :class:`OrificeWedgeCase`);
    ``jet_grading`` takes flow2d's mesh graded for a jet (``orifice_case(..., jet_grading=True)``,
    the mesh of ``hpbuffer orifice --reynolds``).
    """
    flow2d_case = orifice_case(radius_m, length_m, flow_rate_m3_s,
                               chamber_radius_m=chamber_radius_m,
                               chamber_length_m=chamber_length_m, viscosity_Pa_s=viscosity_Pa_s,
                               density_kg_m3=density_kg_m3, refine=refine,
                               cells_per_radius=cells_per_radius, jet_grading=jet_grading)
    p = flow2d_case.parameters
    a, length, rc, lc = p["radius_m"], p["length_m"], p["chamber_radius_m"], p["chamber_length_m"]
    family = _choice(MeshFamily, "mesh_family", mesh_family)
    if family is MeshFamily.WALL_RESOLVED:
        z_nodes, r_nodes = wall_resolved_nodes(a, length, rc, lc, refine)
    else:
        z_nodes = tuple(map(float, flow2d_case.problem.mesh.z_nodes_m))
        r_nodes = tuple(map(float, flow2d_case.problem.mesh.r_nodes_m))
    mesh = WedgeMesh(z_nodes, r_nodes, (-lc, 0.0, length, length + lc), (0.0, a, rc),
                     _wedge_angle(wedge_angle_deg))
    cells_per_radius = sum(1 for r in r_nodes if 0.0 < r <= a * (1.0 + 1e-12))
    return OrificeWedgeCase(a, length, rc, lc, p["flow_rate_m3_s"], p["viscosity_Pa_s"],
                            p["density_kg_m3"], cells_per_radius, mesh,
                            _choice(Turbulence, "turbulence", turbulence),
                            _choice(InletProfile, "inlet_profile", inlet_profile), family,
                            _positive_int("max_iterations", max_iterations),
                            _tolerance(resistance_tolerance))


def flow_rate_for_hole_reynolds(reynolds: float, radius_m: float, viscosity_Pa_s: float,
                                density_kg_m3: float) -> float:
    """Q (m^3/s) that gives the hole Reynolds number rho (Q / A) 2a / mu, A = pi a^2 (the
    inverse of ``lumped.passages.hole_reynolds``)."""
    diameter = 2.0 * radius_m
    return reynolds * viscosity_Pa_s * disc_area_m2(diameter) / (density_kg_m3 * diameter)


def _choice(enum, name: str, value):
    try:
        return enum(value)
    except ValueError:
        raise CaseError(f"{name} must be one of {[e.value for e in enum]}, got {value!r}") from None


def _positive_int(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise CaseError(f"{name} must be a positive integer, got {value!r}")
    return value


def _wedge_angle(value) -> float:
    angle = float(value)
    if not (0.0 < angle <= 10.0):
        raise CaseError(f"wedge_angle_deg must lie in (0, 10], got {value!r}")
    return angle


def _tolerance(value) -> float:
    tol = float(value)
    if not (0.0 < tol < 1.0):
        raise CaseError(f"resistance_tolerance must lie in (0, 1), got {value!r}")
    return tol
