"""Structured multi-block quadrilateral mesh of a meridional profile, with axisymmetric metrics.

The mesh is a tensor product of z node lines and r node lines that contains every block edge
of the profile; each rectangle between consecutive block lines is one structured block, and the
cells of the rectangles outside the fluid are inactive. Every geometric quantity (cell volume
per radian, face area per radian, centres) is recomputed from the node positions, so a moved
mesh (``Mesh.moved``) is a new mesh with the same topology; ``face_swept_volumes`` gives the
volume each face sweeps between two node positions (geometric conservation for ALE).

Per radian: cell volume V = integral of r dz dr; z-face area A_z = (r_n^2 - r_s^2) / 2;
r-face area A_r = r dz (zero on the axis); the control volume of each staggered velocity is
half of each of the two cells its face joins (``Mesh.uz_control_volumes_m3_per_rad``,
``Mesh.ur_control_volumes_m3_per_rad``: the one definition, for fixed and moving meshes).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from enum import Enum

import numpy as np

from flow2d.errors import MeshError, MeshSizeError
from flow2d.geometry import Profile

MAX_MESH_CELLS = 1_000_000
"""Largest structured mesh (active and blocked cells) that build_mesh makes: beyond it the
direct sparse solves need tens of GB."""


class Cluster(str, Enum):
    """Where a graded interval puts its smallest cells."""

    NONE = "none"
    START = "start"
    END = "end"
    BOTH = "both"


@dataclass(frozen=True)
class Interval:
    """Cell count and grading of one interval between two consecutive grid lines."""

    cells: int
    cluster: Cluster = Cluster.NONE
    strength: float = 2.0
    first_size_m: float | None = None
    last_size_m: float | None = None


def _geometric_ratio(cells: int, length_m: float, first_m: float) -> float:
    """Growth ratio q with first_m (q^n - 1) / (q - 1) = length_m."""
    if abs(first_m * cells - length_m) <= 1e-12 * length_m:
        return 1.0

    def excess(q):
        return first_m * cells - length_m if abs(q - 1.0) < 1e-12 else \
            first_m * (q**cells - 1.0) / (q - 1.0) - length_m

    q_max = max(length_m / first_m, 1.0 + 1e-9) ** (1.0 / max(cells - 1, 1)) + 1e-9
    return _bisect(excess, 1e-6, q_max, 1e-14)


def _bisect(function, low: float, high: float, tolerance: float) -> float:
    """A root of ``function`` in [low, high] (opposite signs at the ends) by bisection, to
    ``tolerance`` in the argument (scipy.optimize is not loaded for it: it costs a tenth of a
    second at every start of ``hpbuffer orifice``)."""
    f_low = function(low)
    while high - low > tolerance:
        middle = 0.5 * (low + high)
        f_middle = function(middle)
        if f_middle == 0.0:
            return middle
        if (f_middle < 0.0) == (f_low < 0.0):
            low, f_low = middle, f_middle
        else:
            high = middle
    return 0.5 * (low + high)


def graded_points(start_m: float, end_m: float, interval: Interval) -> np.ndarray:
    """Node positions from start_m to end_m with tanh clustering (smooth cell-size growth).

    Parameters
    ----------
    start_m, end_m : float
        Interval ends in m.
    interval : Interval
        Number of cells, which end(s) get the small cells, and the tanh strength (0: uniform);
        or a first (or last) cell size in m, which gives a geometric progression instead.

    Returns
    -------
    numpy.ndarray
        ``interval.cells + 1`` increasing positions in m.
    """
    n = int(interval.cells)
    if n < 1:
        raise MeshError(f"an interval needs at least one cell, got cells={n}")
    length = end_m - start_m
    if interval.first_size_m is not None or interval.last_size_m is not None:
        first = interval.first_size_m if interval.first_size_m is not None else interval.last_size_m
        q = _geometric_ratio(n, length, float(first))
        sizes = first * q ** np.arange(n)
        if interval.first_size_m is None:
            sizes = sizes[::-1]
        pts = start_m + np.concatenate([[0.0], np.cumsum(sizes)])
        pts[-1] = end_m
        return pts
    s = np.linspace(0.0, 1.0, n + 1)
    d = float(interval.strength)
    cluster = Cluster(interval.cluster)
    if d > 0.0 and cluster is Cluster.BOTH:
        s = 0.5 * (1.0 + np.tanh(d * (s - 0.5)) / np.tanh(0.5 * d))
    elif d > 0.0 and cluster is Cluster.END:
        s = 1.0 + np.tanh(d * (s - 1.0)) / np.tanh(d)
    elif d > 0.0 and cluster is Cluster.START:
        s = np.tanh(d * s) / np.tanh(d)
    s[0], s[-1] = 0.0, 1.0
    return start_m + (end_m - start_m) * s


def node_lines(lines_m: np.ndarray, intervals) -> np.ndarray:
    """Concatenate graded node positions over consecutive grid lines (m)."""
    if len(intervals) != len(lines_m) - 1:
        raise MeshError(f"need {len(lines_m) - 1} intervals for the grid lines, got {len(intervals)}")
    parts = [graded_points(a, b, iv)[:-1] for a, b, iv in zip(lines_m[:-1], lines_m[1:], intervals)]
    return np.concatenate(parts + [np.array([lines_m[-1]])])


@dataclass(frozen=True)
class MeshQuality:
    """Result of the mesh quality check."""

    cells: int
    min_volume_m3_per_rad: float
    max_aspect_ratio: float
    max_skewness: float


@dataclass(frozen=True, eq=False)
class Mesh:
    """Tensor-product multi-block mesh in (z, r); arrays are indexed [i (z), j (r)].

    Attributes
    ----------
    z_nodes_m, r_nodes_m : numpy.ndarray
        Node lines (Nz + 1 and Nr + 1 values, m); they may change in time (``moved``).
    active : numpy.ndarray of bool, shape (Nz, Nr)
        Fluid cells.
    zface_names, rface_names : numpy.ndarray of object
        Boundary name of each z-face (Nz + 1, Nr) and r-face (Nz, Nr + 1); '' where the face
        is interior or not a fluid face.
    block_ranges : tuple of (i0, i1, j0, j1)
        Cell index ranges of the structured blocks that hold fluid.
    """

    z_nodes_m: np.ndarray
    r_nodes_m: np.ndarray
    active: np.ndarray
    zface_names: np.ndarray
    rface_names: np.ndarray
    block_ranges: tuple

    @property
    def shape(self) -> tuple[int, int]:
        """(Nz, Nr): cells along z and r, active or not."""
        return self.active.shape

    @property
    def cell_count(self) -> int:
        """Number of fluid cells."""
        return int(self.active.sum())

    @property
    def dz_m(self) -> np.ndarray:
        return np.diff(self.z_nodes_m)

    @property
    def dr_m(self) -> np.ndarray:
        return np.diff(self.r_nodes_m)

    @property
    def zc_m(self) -> np.ndarray:
        """Cell-centre z (m), length Nz."""
        return 0.5 * (self.z_nodes_m[:-1] + self.z_nodes_m[1:])

    @property
    def rc_m(self) -> np.ndarray:
        """Cell-centre r (m), length Nr (midpoints, where u_z and p live)."""
        return 0.5 * (self.r_nodes_m[:-1] + self.r_nodes_m[1:])

    @property
    def zface_area_m2_per_rad(self) -> np.ndarray:
        """Area per radian of the z-faces of each row, (r_{j+1}^2 - r_j^2) / 2, length Nr."""
        return 0.5 * np.diff(self.r_nodes_m**2)

    def rface_area_m2_per_rad(self) -> np.ndarray:
        """Area per radian r_j dz_i of each r-face, shape (Nz, Nr + 1); zero on the axis."""
        return np.outer(self.dz_m, self.r_nodes_m)

    def cell_volume_m3_per_rad(self) -> np.ndarray:
        """Volume per radian, dz (r_n^2 - r_s^2) / 2, of every cell, shape (Nz, Nr)."""
        return np.outer(self.dz_m, self.zface_area_m2_per_rad)

    def uz_control_volumes_m3_per_rad(self) -> np.ndarray:
        """Control volume per radian of the u_z unknown of every z-face, shape (Nz + 1, Nr).

        Half of each fluid cell the face joins: (V_{i-1,j} + V_{i,j}) / 2, with
        V = dz (r_n^2 - r_s^2) / 2 = integral of r dz dr (Pappus: area times centroid radius);
        a boundary face gets the half of its one fluid cell, an absent face 0. The r-weighting
        of a row is the same in both cells, so this equals the region between the two cell
        centres, (z_c,i - z_c,i-1) (r_n^2 - r_s^2) / 2. See
        :meth:`ur_control_volumes_m3_per_rad` for why the half-cells are the definition.
        """
        fluid = np.pad(np.where(self.active, self.cell_volume_m3_per_rad(), 0.0),
                       ((1, 1), (0, 0)))
        return 0.5 * (fluid[:-1] + fluid[1:])

    def ur_control_volumes_m3_per_rad(self) -> np.ndarray:
        """Control volume per radian of the u_r unknown of every r-face, shape (Nz, Nr + 1).

        Half of each fluid cell the face joins: (V_{i,j-1} + V_{i,j}) / 2
        = dz (r_{j+1}^2 - r_{j-1}^2) / 4 between two fluid cells, with V = integral of r dz dr
        (Pappus); a boundary face gets the half of its one fluid cell, an absent face 0.

        Why half-cells, not the r-weighted region between the two cell centres,
        dz (r_c,j^2 - r_c,j-1^2) / 2: the convective mass flux through each face of a momentum
        control volume is the half-sum of the continuity fluxes of its two cells
        (``flow2d.discretisation``), so on a moving mesh its grid volume fluxes add up to half
        the change of each cell, a0 V^{n+1} - a1 V^n - a2 V^{n-1} = dt sum_f G_f, exactly
        (the discrete geometric conservation law, ``flow2d.ale``) only for half-cells. The two
        agree on a uniform radial mesh and differ on a graded one (by 17.6 % next to the axis
        of a pipe of 6 cells graded towards its wall). The fixed-mesh and the moving-mesh solves both
        take their inertia rho V du/dt from here.
        """
        fluid = np.pad(np.where(self.active, self.cell_volume_m3_per_rad(), 0.0),
                       ((0, 0), (1, 1)))
        return 0.5 * (fluid[:, :-1] + fluid[:, 1:])

    def total_volume_m3(self) -> float:
        """Fluid volume 2 pi sum(r dA) in m^3."""
        return float(2.0 * np.pi * self.cell_volume_m3_per_rad()[self.active].sum())

    def moved(self, z_nodes_m: np.ndarray, r_nodes_m: np.ndarray) -> "Mesh":
        """The same mesh with new node lines (same counts, still increasing)."""
        z_new = np.asarray(z_nodes_m, dtype=float)
        r_new = np.asarray(r_nodes_m, dtype=float)
        if z_new.shape != self.z_nodes_m.shape or r_new.shape != self.r_nodes_m.shape:
            raise MeshError("moved(): node line counts must not change")
        out = replace(self, z_nodes_m=z_new, r_nodes_m=r_new)
        check_quality(out)
        return out

    def quality(self) -> MeshQuality:
        """Quality figures of the fluid cells (see ``check_quality``)."""
        return check_quality(self)


def check_quality(mesh: Mesh) -> MeshQuality:
    """Reject zero or negative cell volumes; report worst aspect ratio and skewness.

    Skewness is the equiangle skewness max(|theta - 90 deg|) / 90 deg of the cell corners,
    computed from the node positions (zero for the rectangles of this mesh).

    Raises
    ------
    MeshError
        If any fluid cell has a volume <= 0, naming the first such cell (i, j).
    """
    dz, dr = np.meshgrid(mesh.dz_m, mesh.dr_m, indexing="ij")
    vol = mesh.cell_volume_m3_per_rad()
    bad = mesh.active & ~(vol > 0.0) | mesh.active & ~((dz > 0) & (dr > 0))
    if bad.any():
        i, j = (int(k[0]) for k in np.nonzero(bad))
        raise MeshError(f"cell (i={i}, j={j}) has a zero or negative volume {vol[i, j]!r} m^3/rad")
    aspect = np.maximum(dz / dr, dr / dz)[mesh.active]
    return MeshQuality(cells=mesh.cell_count, min_volume_m3_per_rad=float(vol[mesh.active].min()),
                       max_aspect_ratio=float(aspect.max()), max_skewness=_skewness(mesh))


def _skewness(mesh: Mesh) -> float:
    """Equiangle skewness of the active cells from their corner nodes."""
    i, j = np.nonzero(mesh.active)
    z, r = mesh.z_nodes_m, mesh.r_nodes_m
    corners = np.stack([np.stack([z[i], r[j]], -1), np.stack([z[i + 1], r[j]], -1),
                        np.stack([z[i + 1], r[j + 1]], -1), np.stack([z[i], r[j + 1]], -1)], 1)
    worst = 0.0
    for k in range(4):
        a = corners[:, k - 1] - corners[:, k]
        b = corners[:, (k + 1) % 4] - corners[:, k]
        cos = np.sum(a * b, -1) / (np.linalg.norm(a, axis=-1) * np.linalg.norm(b, axis=-1))
        angle = np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))
        worst = max(worst, float(np.max(np.abs(angle - 90.0)) / 90.0))
    return worst


def interval_cells(intervals) -> int:
    """Cells along one direction of a mesh: the sum of its intervals' cell counts."""
    return sum(int(interval.cells) for interval in intervals)


def check_mesh_size(cells_z: int, cells_r: int, what: str = "the mesh", note: str = "") -> int:
    """``cells_z * cells_r``, or MeshSizeError above ``MAX_MESH_CELLS`` (from counts alone: call
    it before any array of the mesh is made).

    Parameters
    ----------
    cells_z, cells_r : int
        Cells along z and along r (active and blocked).
    what : str
        What is counted, for the message (``the hole alone`` for a lower bound).
    note : str
        Appended to the message.
    """
    cells = int(cells_z) * int(cells_r)
    if cells > MAX_MESH_CELLS:
        raise MeshSizeError(f"{what} would have {int(cells_z):,} x {int(cells_r):,} = {cells:,} "
                            f"cells, more than {MAX_MESH_CELLS:,}{note}", cells)
    return cells


def build_mesh(profile: Profile, z_intervals, r_intervals) -> Mesh:
    """Mesh a profile: one ``Interval`` per gap between consecutive grid lines in z and in r.

    Parameters
    ----------
    profile : Profile
        The meridional profile.
    z_intervals, r_intervals : sequence of Interval
        Cell counts and grading, in the order of ``profile.grid_lines()``.

    Returns
    -------
    Mesh
        The checked mesh (``check_quality`` has passed).

    Raises
    ------
    MeshSizeError
        More than ``MAX_MESH_CELLS`` cells, before any node array is made.
    """
    z_lines, r_lines = profile.grid_lines()
    check_mesh_size(interval_cells(z_intervals), interval_cells(r_intervals),
                    note=f" (the domain spans {z_lines[-1] - z_lines[0]:.4g} m in z and "
                         f"{r_lines[-1] - r_lines[0]:.4g} m in r at the requested resolution); "
                         "shorten the passage or coarsen the mesh")
    zn = node_lines(z_lines, z_intervals)
    rn = node_lines(r_lines, r_intervals)
    zc, rc = 0.5 * (zn[:-1] + zn[1:]), 0.5 * (rn[:-1] + rn[1:])
    active = profile.contains(*np.meshgrid(zc, rc, indexing="ij"))
    zfn, rfn = _boundary_names(profile, active, zn, rn, zc, rc)
    mesh = Mesh(zn, rn, active, zfn, rfn, _block_ranges(z_lines, r_lines, zn, rn, active))
    check_quality(mesh)
    return mesh


def _boundary_names(profile, active, zn, rn, zc, rc):
    """Names of the z- and r-faces that have fluid on exactly one side."""
    pad_z = np.pad(active, ((1, 1), (0, 0)))
    zb = pad_z[:-1] ^ pad_z[1:]
    zz, rr = np.meshgrid(zn, rc, indexing="ij")
    zfn = np.full(zb.shape, "", dtype=object)
    zfn[zb] = profile.boundary_name(zz[zb], rr[zb])
    pad_r = np.pad(active, ((0, 0), (1, 1)))
    rb = pad_r[:, :-1] ^ pad_r[:, 1:]
    zz, rr = np.meshgrid(zc, rn, indexing="ij")
    rfn = np.full(rb.shape, "", dtype=object)
    rfn[rb] = profile.boundary_name(zz[rb], rr[rb])
    return zfn, rfn


def _block_ranges(z_lines, r_lines, zn, rn, active):
    """Cell index ranges (i0, i1, j0, j1) of the fluid blocks between grid lines."""
    iz = np.searchsorted(zn, z_lines)
    jr = np.searchsorted(rn, r_lines)
    ranges = []
    for a in range(len(iz) - 1):
        for b in range(len(jr) - 1):
            if active[iz[a]:iz[a + 1], jr[b]:jr[b + 1]].all():
                ranges.append((int(iz[a]), int(iz[a + 1]), int(jr[b]), int(jr[b + 1])))
    return tuple(ranges)


def polygon_r_moment(z_m: np.ndarray, r_m: np.ndarray) -> np.ndarray:
    """Signed integral of r dz dr over polygons (vertices along the last axis), m^3 per radian.

    Green's theorem: integral r dA = -(1/2) closed-integral r^2 dz, exact for straight edges.
    Positive for vertices counter-clockwise in the (z, r) plane.
    """
    z1, r1 = np.roll(z_m, -1, axis=-1), np.roll(r_m, -1, axis=-1)
    return -np.sum((z1 - z_m) * (r_m**2 + r_m * r1 + r1**2), axis=-1) / 6.0


def face_swept_volumes(old: Mesh, new: Mesh) -> tuple[np.ndarray, np.ndarray]:
    """Volume per radian swept by each face between two node positions of the same mesh.

    The swept region of a face is the quadrilateral between its old and new positions; its
    volume is its area times the radius of its centroid (Pappus), i.e. integral r dA. Signs:
    positive when a z-face moves toward +z, an r-face toward +r. Then for every cell
    V_new - V_old = sum of its faces' swept volumes with outward signs (geometric conservation).

    Returns
    -------
    (zface, rface) : tuple of numpy.ndarray
        Shapes (Nz + 1, Nr) and (Nz, Nr + 1), m^3 per radian.
    """
    zo, ro, zn, rn = old.z_nodes_m, old.r_nodes_m, new.z_nodes_m, new.r_nodes_m
    zq = np.stack(np.broadcast_arrays(zo[:, None], zo[:, None], zn[:, None], zn[:, None]), -1)
    rq = np.stack(np.broadcast_arrays(ro[None, :-1], ro[None, 1:], rn[None, 1:], rn[None, :-1]), -1)
    zface = -polygon_r_moment(*np.broadcast_arrays(zq, rq))
    zq = np.stack(np.broadcast_arrays(zo[:-1, None], zo[1:, None], zn[1:, None], zn[:-1, None]), -1)
    rq = np.stack(np.broadcast_arrays(ro[None, :], ro[None, :], rn[None, :], rn[None, :]), -1)
    rface = polygon_r_moment(*np.broadcast_arrays(zq, rq))
    return zface, rface
