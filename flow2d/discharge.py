"""The orifice's discharge coefficient against its Reynolds number, with a GCI per point.

C_d = Q / (pi a^2 sqrt(2 dP / rho)) with dP between the orifice case's inlet and outlet planes
(the chambers' own Poiseuille losses included: at L/a = 2 they are 0.06 % of the creeping R and
less at higher Re), Re = rho (Q / pi a^2) 2a / mu of the hole.

- ``discharge_coefficient_of``: C_d of one solved orifice.
- ``orifice_sweep``: C_d at an increasing list of Re on one mesh, by continuation in the flow
  (``flow2d.continuation.sweep_in_flow``).
- ``downstream_length_study``: the downstream chamber doubled until the resistance at every Re
  of the sweep changes by less than ``DOWNSTREAM_LENGTH_TOLERANCE`` (a jet at Re ~ 1e3 runs tens
  of hole radii before the chamber's pressure has recovered).
- ``discharge_curve``: the sweep on three meshes (cells per radius n, n / sqrt 2, n / 2) and
  Roache's GCI of C_d at each Re (``flow2d.convergence``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from flow2d.cases.base import case_resistance
from flow2d.cases.grading import cells_per_radius_at
from flow2d.cases.orifice import CHAMBER_SIZE_IN_HOLE_RADII, JET_AXIAL_GROWTH_PER_CELL, orifice_case
from flow2d.continuation import sweep_in_flow
from flow2d.convergence import GCIResult, grid_convergence_index
from flow2d.errors import CaseError, SolverError, require_positive
from flow2d.solver import SolverSettings

# Above this hole Re no steady laminar solve is attempted (pipe flow's laminar limit; the jet of
# a real orifice is unsteady well below it, which an axisymmetric steady solve cannot show).
LAMINAR_MAX_REYNOLDS = 2300.0
# The resistance must change by less than this when the downstream chamber is doubled.
DOWNSTREAM_LENGTH_TOLERANCE = 2e-3
# The longest downstream chamber tried, in hole radii.
MAX_DOWNSTREAM_LENGTH_IN_HOLE_RADII = 640.0
# Coarsenings of the GCI meshes: cells per hole radius divided by 1, sqrt(2) and 2.
GCI_COARSENING = (1.0, math.sqrt(2.0), 2.0)


@dataclass(frozen=True)
class OrificeGeometry:
    """Hole radius and length, chamber radius and lengths (m), and the fluid (Pa s, kg/m^3)."""

    radius_m: float
    length_m: float
    viscosity_Pa_s: float
    density_kg_m3: float
    chamber_radius_m: float | None = None
    chamber_length_m: float | None = None

    def flow_rate_m3_s(self, reynolds: float) -> float:
        """Q (m^3/s) at the hole Reynolds number rho (Q / pi a^2) 2a / mu."""
        return reynolds * math.pi * self.radius_m * self.viscosity_Pa_s / (2.0 * self.density_kg_m3)

    def case(self, reynolds: float, cells_per_radius: int, downstream_length_m: float | None,
             axial_growth: float | None = None):
        """The orifice case at ``reynolds`` on ``cells_per_radius`` cells per hole radius, with
        the chambers' axial cells graded for a jet (``orifice_case(..., jet_grading=True)``) or
        growing by ``axial_growth``."""
        return orifice_case(self.radius_m, self.length_m, self.flow_rate_m3_s(reynolds),
                            viscosity_Pa_s=self.viscosity_Pa_s, density_kg_m3=self.density_kg_m3,
                            chamber_radius_m=self.chamber_radius_m,
                            chamber_length_m=self.chamber_length_m,
                            cells_per_radius=cells_per_radius,
                            downstream_length_m=downstream_length_m, jet_grading=True,
                            axial_growth=axial_growth)


@dataclass(frozen=True)
class SweepResult:
    """One mesh's C_d(Re): per converged point Re, C_d, R (Pa s/m^3), dP (Pa), Newton work and
    wall time; ``failure`` is the message of the first point that did not converge (None when
    all did: the points after it are missing)."""

    cells_per_radius: int
    cells: int
    downstream_length_m: float
    reynolds: tuple
    discharge_coefficient: tuple
    resistance_Pa_s_per_m3: tuple
    dp_Pa: tuple
    newton_iterations: tuple
    wall_s: tuple
    failure: str | None = None


def discharge_coefficient_of(flow_rate_m3_s: float, dp_Pa: float, radius_m: float,
                             density_kg_m3: float) -> float:
    """C_d = Q / (pi a^2 sqrt(2 dP / rho)), dimensionless (CaseError if dP <= 0)."""
    if not dp_Pa > 0.0:
        raise CaseError(f"discharge coefficient: the pressure drop is {dp_Pa!r} Pa, not positive")
    return flow_rate_m3_s / (math.pi * radius_m**2 * math.sqrt(2.0 * dp_Pa / density_kg_m3))


def _checked_reynolds(reynolds) -> tuple[float, ...]:
    values = tuple(float(re) for re in reynolds)
    if not values or any(not (math.isfinite(re) and re > 0.0) for re in values):
        raise CaseError(f"reynolds must be positive finite numbers, got {reynolds!r}")
    if values[-1] > LAMINAR_MAX_REYNOLDS:
        raise CaseError(f"reynolds {values[-1]:.3g} lies above the steady laminar range "
                        f"(hole Re up to {LAMINAR_MAX_REYNOLDS:g})")
    if any(b <= a for a, b in zip(values, values[1:])):
        raise CaseError(f"reynolds must be increasing, got {reynolds!r}")
    return values


def orifice_sweep(geometry: OrificeGeometry, reynolds, cells_per_radius: int,
                  downstream_length_m: float | None = None,
                  settings: SolverSettings = SolverSettings(),
                  axial_growth: float | None = None) -> SweepResult:
    """C_d at each of the increasing ``reynolds`` on one mesh, by continuation in the flow
    (``flow2d.continuation.sweep_in_flow``); a point that does not converge ends the sweep and
    is named in ``failure`` (never a number)."""
    values = _checked_reynolds(reynolds)
    case = geometry.case(values[0], cells_per_radius, downstream_length_m, axial_growth)
    per_flow = values[0] / geometry.flow_rate_m3_s(values[0])
    failure = None
    try:
        points = sweep_in_flow(case.problem, [geometry.flow_rate_m3_s(re) for re in values],
                               per_flow, settings)
    except SolverError as error:
        points, failure = getattr(error, "points", []), str(error)
    results = [case_resistance(case, p.solution) for p in points]
    return SweepResult(
        case.parameters["cells_per_radius"], case.problem.mesh.cell_count,
        case.parameters["downstream_length_m"], values[:len(points)],
        tuple(discharge_coefficient_of(r.flow_rate_m3_s, r.dp_Pa, geometry.radius_m,
                                       geometry.density_kg_m3) for r in results),
        tuple(r.resistance_Pa_s_per_m3 for r in results), tuple(r.dp_Pa for r in results),
        tuple(p.newton_iterations for p in points), tuple(p.wall_s for p in points), failure)


def _largest_change(a: SweepResult, b: SweepResult) -> float:
    """Largest relative change of R over the points both sweeps reached (inf if none)."""
    pairs = list(zip(a.resistance_Pa_s_per_m3, b.resistance_Pa_s_per_m3))
    return max((abs(rb / ra - 1.0) for ra, rb in pairs), default=math.inf)


@dataclass(frozen=True)
class LengthStudy:
    """The downstream lengths tried (m), the largest relative change of R at each doubling, and
    the sweep at the length chosen (the shorter of the last pair)."""

    lengths_m: tuple
    changes: tuple
    sweep: SweepResult

    @property
    def downstream_length_m(self) -> float:
        return self.sweep.downstream_length_m


def downstream_length_study(geometry: OrificeGeometry, reynolds, cells_per_radius: int,
                            settings: SolverSettings = SolverSettings(),
                            tolerance: float = DOWNSTREAM_LENGTH_TOLERANCE) -> LengthStudy:
    """Double the downstream chamber (from the upstream chamber's length) until R at every Re
    changes by less than ``tolerance`` when it is doubled; returns the shorter of that pair.

    Raises
    ------
    CaseError
        No length up to MAX_DOWNSTREAM_LENGTH_IN_HOLE_RADII hole radii meets the tolerance.
    """
    a = geometry.radius_m
    length = (geometry.chamber_length_m if geometry.chamber_length_m is not None
              else CHAMBER_SIZE_IN_HOLE_RADII * a)
    lengths, changes = [length], []
    short = orifice_sweep(geometry, reynolds, cells_per_radius, length, settings)
    while 2.0 * length <= MAX_DOWNSTREAM_LENGTH_IN_HOLE_RADII * a * (1.0 + 1e-12):
        long = orifice_sweep(geometry, reynolds, cells_per_radius, 2.0 * length, settings)
        lengths.append(2.0 * length)
        changes.append(_largest_change(short, long))
        if changes[-1] < tolerance:
            return LengthStudy(tuple(lengths), tuple(changes), short)
        short, length = long, 2.0 * length
    raise CaseError(f"the resistance still changes by {changes[-1]:.2%} when the downstream "
                    f"chamber is doubled to {lengths[-1]:.4g} m "
                    f"({MAX_DOWNSTREAM_LENGTH_IN_HOLE_RADII:g} hole radii); give "
                    "--downstream-length")


@dataclass(frozen=True)
class DischargeCurve:
    """C_d(Re) on the finest mesh with Roache's GCI per point (``gci`` in Re order)."""

    sweeps: tuple
    gci: tuple
    length_study: LengthStudy | None

    @property
    def fine(self) -> SweepResult:
        return self.sweeps[0]


def discharge_curve(geometry: OrificeGeometry, reynolds, refine: int = 0,
                    cells_per_radius: int | None = None,
                    downstream_length_m: float | None = None,
                    settings: SolverSettings = SolverSettings(), gci: bool = True) -> DischargeCurve:
    """C_d at each of ``reynolds`` on the mesh of ``refine`` (or ``cells_per_radius``) and, with
    ``gci``, on two coarser ones (n / sqrt 2, n / 2) with the GCI of C_d per point (their
    chambers' axial cells grow by the finest mesh's ratio: with their own, 1 + 0.64 / n, the
    sweep on n = 8 stopped before Re 1000; with 1.04, at L/d = 2, n = 8 stalls at Re 1271 and
    n = 11 at 1897). The
    downstream chamber is ``downstream_length_m`` (m) if given, else found on the finest mesh
    by :func:`downstream_length_study`."""
    n = cells_per_radius_at(refine, cells_per_radius)
    study = None
    if downstream_length_m is None:
        study = downstream_length_study(geometry, reynolds, n, settings)
        fine = study.sweep
    else:
        fine = orifice_sweep(geometry, reynolds, n,
                             require_positive("downstream_length_m", downstream_length_m),
                             settings)
    sweeps = [fine]
    if gci:
        growth = 1.0 + JET_AXIAL_GROWTH_PER_CELL / n
        for factor in GCI_COARSENING[1:]:
            sweeps.append(orifice_sweep(geometry, reynolds, max(2, round(n / factor)),
                                        fine.downstream_length_m, settings, growth))
    return DischargeCurve(tuple(sweeps), tuple(_gci_per_point(sweeps)) if gci else (), study)


def _gci_per_point(sweeps) -> list[GCIResult | None]:
    """GCI of C_d at each Re the finest sweep reached, from three sweeps (fine first); None
    where a coarser sweep did not reach it or the three C_d do not differ. The cell size h is
    the hole's, a / n (the chambers of the three meshes share one axial growth, so their cell
    counts do not scale like the refinement: (A / N)^(1/2) would understate the ratios)."""
    h = [1.0 / s.cells_per_radius for s in sweeps]
    out = []
    for k in range(len(sweeps[0].reynolds)):
        if any(len(s.reynolds) <= k for s in sweeps):
            out.append(None)
            continue
        try:
            out.append(grid_convergence_index(h, [s.discharge_coefficient[k] for s in sweeps]))
        except CaseError:
            out.append(None)
    return out
