"""Chamber - hole - chamber: a round hole between two coaxial chambers (``orifice_case``)."""
from __future__ import annotations

import math
from types import MappingProxyType

from flow2d.boundary import Axis, Inlet, InletProfile, Outlet, Wall
from flow2d.cases.base import Case, checked_fluid
from flow2d.cases.grading import cells_per_radius_at, geometric_cells, nearest_node_line
from flow2d.errors import CaseError, require_positive
from flow2d.geometry import Block, Profile, Segment
from flow2d.mesh import (Cluster, Interval, build_mesh, check_mesh_size, graded_points,
                         interval_cells)
from flow2d.solver import Problem

# Chambers of the orifice case, in hole radii, when not given.
CHAMBER_SIZE_IN_HOLE_RADII = 10.0
# Axial growth of the chambers' cells away from the hole: 1 + AXIAL_GROWTH_PER_CELL / n (n cells
# per hole radius), and the gentler growth a jet needs (``jet_grading``): at hole Re ~ 900 the
# default growth (1.125 at n = 16) stalls Newton on the axis two radii upstream of the hole,
# where central differences see the accelerating flow on coarse cells; 1.04 at n = 16 reaches
# Re = 2000 in 7-11 Newton steps per continuation step.
AXIAL_GROWTH_PER_CELL = 2.0
JET_AXIAL_GROWTH_PER_CELL = 0.64
# Largest axial cell of the downstream chamber, in cells across the hole radius: its cells grow
# geometrically from the hole's exit up to this size (a/n each) and stay uniform beyond, so a
# jet keeps a resolution that scales with the mesh (never reached within ten hole radii, the
# default chamber: there the growth ends at about 20 a/n).
DOWNSTREAM_MAX_CELL_IN_HOLE_CELLS = 32.0


def orifice_case(radius_m: float, length_m: float, flow_rate_m3_s: float, *,
                 viscosity_Pa_s: float, density_kg_m3: float,
                 chamber_radius_m: float | None = None, chamber_length_m: float | None = None,
                 refine: int = 0, cells_per_radius: int | None = None,
                 inlet_profile: InletProfile = InletProfile.DEVELOPED,
                 downstream_length_m: float | None = None, jet_grading: bool = False,
                 axial_growth: float | None = None) -> Case:
    """Chamber - hole - chamber: a round hole of radius a and length L between two chambers.

    The upstream chamber spans z in [-Lc, 0], the hole [0, L], the downstream chamber
    [L, L + Ld] (Ld = Lc unless given), all from the axis; chambers have radius Rc > a. Boundaries: ``inlet``
    (z = -Lc, given flow rate), ``outlet`` (z = L + Lc, p = 0), ``hole_wall`` (r = a),
    ``wall`` (plate faces and chamber walls), ``axis``. Planes: ``inlet_plane``,
    ``outlet_plane``, ``hole_inlet``, ``hole_outlet``, ``hole_mid`` (the Re reference).

    Parameters
    ----------
    radius_m, length_m : float
        Hole radius a and length L, m.
    flow_rate_m3_s : float
        Flow rate Q, m^3/s (> 0).
    viscosity_Pa_s, density_kg_m3 : float
        Fluid properties (Pa s, kg/m^3).
    chamber_radius_m, chamber_length_m : float, optional
        Rc and Lc in m; default 10 hole radii each.
    refine : int
        Refinement level; each level multiplies the cell counts by sqrt(2) in each direction.
    cells_per_radius : int, optional
        Cells across the hole radius (overrides ``refine``).
    inlet_profile : InletProfile
        ``developed`` (default) or ``plug``.
    downstream_length_m : float, optional
        Ld, the downstream chamber's length in m (default Lc): a jet at hole Re ~ 1e3 needs
        tens of hole radii (``flow2d.continuation.solve_with_downstream_length`` finds it).
        Its axial cells grow from the hole's exit up to DOWNSTREAM_MAX_CELL_IN_HOLE_CELLS
        hole cells and stay uniform beyond.
    jet_grading : bool
        Axial cells in the chambers grow by 1 + JET_AXIAL_GROWTH_PER_CELL / n instead of
        1 + AXIAL_GROWTH_PER_CELL / n: the mesh of hole Re ~ 1e2 to 2e3 (more cells).
    axial_growth : float, optional
        The chambers' axial growth ratio itself (> 1), overriding both: the coarser meshes of a
        GCI study at high Re keep the finest mesh's (``flow2d.discharge``).
    """
    a = require_positive("radius_m", radius_m)
    length = require_positive("length_m", length_m)
    q = require_positive("flow_rate_m3_s", flow_rate_m3_s)
    rc = require_positive("chamber_radius_m", chamber_radius_m if chamber_radius_m is not None
                          else CHAMBER_SIZE_IN_HOLE_RADII * a)
    lc = require_positive("chamber_length_m", chamber_length_m if chamber_length_m is not None
                          else CHAMBER_SIZE_IN_HOLE_RADII * a)
    ld = require_positive("downstream_length_m", downstream_length_m
                          if downstream_length_m is not None else lc)
    if rc <= a:
        raise CaseError(f"chamber_radius_m={rc} must exceed the hole radius radius_m={a}")
    fluid = checked_fluid(viscosity_Pa_s, density_kg_m3)
    n = cells_per_radius_at(refine, cells_per_radius)
    if axial_growth is not None and not (math.isfinite(axial_growth) and axial_growth > 1.0):
        raise CaseError(f"axial_growth must be a number above 1, got {axial_growth!r}")
    z_iv, r_iv, breaks = orifice_intervals(a, length, rc, lc, n, ld, with_breaks=True,
                                           jet_grading=jet_grading, axial_growth=axial_growth)
    end = length + ld
    profile = Profile(
        blocks=(Block(-lc, 0.0, 0.0, rc), Block(0.0, length, 0.0, a), Block(length, end, 0.0, rc)),
        segments=(Segment("inlet", -lc, 0.0, -lc, rc), Segment("outlet", end, 0.0, end, rc),
                  Segment("hole_wall", 0.0, a, length, a)),
        breaks_z_m=breaks)
    mesh = build_mesh(profile, z_iv, r_iv)
    conditions = {"inlet": Inlet(q, InletProfile(inlet_profile)), "outlet": Outlet(0.0),
                  "wall": Wall(), "hole_wall": Wall(), "axis": Axis()}
    planes = {"inlet_plane": -lc, "outlet_plane": end, "hole_inlet": 0.0,
              "hole_outlet": length, "hole_mid": nearest_node_line(mesh.z_nodes_m, 0.5 * length)}
    params = dict(radius_m=a, length_m=length, flow_rate_m3_s=q, chamber_radius_m=rc,
                  chamber_length_m=lc, viscosity_Pa_s=fluid.viscosity_Pa_s,
                  density_kg_m3=fluid.density_kg_m3, cells_per_radius=n,
                  downstream_length_m=ld, jet_grading=bool(jet_grading),
                  axial_growth=axial_growth)
    return Case("orifice", Problem(mesh, conditions, fluid), MappingProxyType(planes), "hole_mid",
                MappingProxyType(params), profile)


def orifice_intervals(a: float, length: float, rc: float, lc: float, n: int,
                      ld: float | None = None, with_breaks: bool = False,
                      jet_grading: bool = False, axial_growth: float | None = None):
    """(z intervals, r intervals) of the orifice mesh of hole radius ``a``, length ``length``,
    chambers ``rc`` x ``lc`` (m), a downstream chamber ``ld`` long (m, default ``lc``) and ``n``
    cells across the hole radius: near-uniform cells in the hole, geometric growth away (in
    the downstream chamber up to DOWNSTREAM_MAX_CELL_IN_HOLE_CELLS a / n, uniform beyond: the
    extra z line between the two parts is returned third with ``with_breaks``); with
    ``jet_grading`` the chambers' axial cells grow by 1 + JET_AXIAL_GROWTH_PER_CELL / n, with
    ``axial_growth`` by that ratio.

    The re-entrant corners make the resistance converge at first order whatever the grading
    (Stokes corner flow u ~ rho^0.54, Moffatt 1964), so cells are spent evenly over the hole,
    where the dissipation is, and the chambers grow from the hole's cell size. The hole's own
    n_len x n cells are checked against MAX_MESH_CELLS (MeshSizeError) before any array exists.
    """
    growth = 1.0 + AXIAL_GROWTH_PER_CELL / n
    r_hole = Interval(n)
    n_len = max(4, math.ceil(0.6 * n * length / a))
    check_mesh_size(n_len, n, "the hole alone", f" ({n:,} cells across its radius)")
    pts = graded_points(0.0, a, r_hole)
    h_wall = pts[-1] - pts[-2]
    z_hole = Interval(n_len, Cluster.BOTH, 1.0) if n_len >= 8 else Interval(n_len)
    pts = graded_points(0.0, length, z_hole)
    h_end = min(pts[1] - pts[0], h_wall)
    axial = 1.0 + (JET_AXIAL_GROWTH_PER_CELL if jet_grading else AXIAL_GROWTH_PER_CELL) / n
    if axial_growth is not None:
        axial = float(axial_growth)
    n_up = geometric_cells(lc, h_end, axial)
    n_out = geometric_cells(rc - a, h_wall, growth)
    down, breaks = _downstream_intervals(lc if ld is None else ld, h_end, axial,
                                         DOWNSTREAM_MAX_CELL_IN_HOLE_CELLS * a / n)
    z_iv = [Interval(n_up, last_size_m=h_end), z_hole, *down]
    r_iv = [r_hole, Interval(n_out, first_size_m=h_wall)]
    if with_breaks:
        return z_iv, r_iv, tuple(length + b for b in breaks)
    return z_iv, r_iv


def _downstream_intervals(ld: float, first_m: float, growth: float, max_cell_m: float):
    """Intervals of a downstream chamber ``ld`` long (m): a geometric progression from
    ``first_m`` by ``growth``; where it would pass ``max_cell_m`` it stops at the last cell
    below that size and uniform cells of at most ``max_cell_m`` fill the rest. Returns the
    intervals and the break (m from the chamber's start) between the two parts, if any."""
    grown = math.floor(1.0 + math.log(max_cell_m / first_m) / math.log(growth))
    grown_m = first_m * (growth**grown - 1.0) / (growth - 1.0)
    if grown < 2 or grown_m >= ld - max_cell_m:
        return [Interval(geometric_cells(ld, first_m, growth), first_size_m=first_m)], ()
    return [Interval(grown, first_size_m=first_m),
            Interval(math.ceil((ld - grown_m) / max_cell_m - 1e-9))], (grown_m,)


def orifice_cells(radius_m: float, length_m: float, cells_per_radius: int,
                  chamber_radius_m: float | None = None,
                  chamber_length_m: float | None = None,
                  downstream_length_m: float | None = None) -> int:
    """Cells (active and blocked) of the mesh :func:`orifice_case` builds, counted from its
    intervals before any mesh array exists; chambers default to ten hole radii, the
    downstream one to the upstream one's length.

    Raises
    ------
    MeshSizeError
        More than ``flow2d.mesh.MAX_MESH_CELLS``.
    """
    a = require_positive("radius_m", radius_m)
    rc = CHAMBER_SIZE_IN_HOLE_RADII * a if chamber_radius_m is None else chamber_radius_m
    lc = CHAMBER_SIZE_IN_HOLE_RADII * a if chamber_length_m is None else chamber_length_m
    z_iv, r_iv = orifice_intervals(a, require_positive("length_m", length_m),
                                    require_positive("chamber_radius_m", rc),
                                    require_positive("chamber_length_m", lc),
                                    cells_per_radius_at(0, cells_per_radius),
                                    None if downstream_length_m is None else
                                    require_positive("downstream_length_m", downstream_length_m))
    return check_mesh_size(interval_cells(z_iv), interval_cells(r_iv))
