"""blockMeshDict of the orifice (or the annulus between chambers) as a wedge: five blocks, named
patches, flow2d's node lines.

OpenFOAM's x is flow2d's z (axial) and the wedge opens about the x axis: a meridional point
(z, r) becomes (z, r cos(alpha/2), -r sin(alpha/2)) on the ``front`` patch and
(z, r cos(alpha/2), +r sin(alpha/2)) on ``back``. Points on the axis are one vertex for both,
so the cells beside the axis collapse to prisms and the ``axis`` patch has no faces (type
empty).

Blocks (z lines -Lc, 0, L, L + Lc; r lines 0, a, Rc): ``upstream_core`` and
``upstream_outer`` (the upstream chamber inside and outside r = a), ``hole``,
``downstream_core``, ``downstream_outer``. Each block edge is graded so that its nodes are
exactly the z and r node lines flow2d uses for the same case (blockMesh multi-grading: one
geometric section per run of constant growth ratio), so the two solvers share the mesh in
the meridional plane; or, for turbulent runs, the wall-resolved node lines of
``wall_resolved_nodes``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from flow2d.errors import CaseError
from flow2d.mesh import Interval, graded_points
from flow2d.openfoam.foamfile import ListLines

# Local hex faces in blockMesh's vertex numbering (v0-v3 front, v4-v7 back; x1 = z, x2 = r).
HEX_FACES = {"z_min": (0, 4, 7, 3), "z_max": (2, 6, 5, 1), "r_min": (1, 5, 4, 0),
             "r_max": (3, 7, 6, 2), "front": (0, 3, 2, 1), "back": (4, 5, 6, 7)}
# Block name -> (index of its lower z block line, index of its lower r block line).
BLOCKS = {"upstream_core": (0, 0), "upstream_outer": (0, 1), "hole": (1, 0),
          "downstream_core": (2, 0), "downstream_outer": (2, 1)}
# Patch name -> (OpenFOAM type, the block faces it is made of).
PATCHES = {
    "inlet": ("patch", (("upstream_core", "z_min"), ("upstream_outer", "z_min"))),
    "outlet": ("patch", (("downstream_core", "z_max"), ("downstream_outer", "z_max"))),
    "hole_wall": ("wall", (("hole", "r_max"),)),
    "wall": ("wall", (("upstream_outer", "z_max"), ("upstream_outer", "r_max"),
                      ("downstream_outer", "z_min"), ("downstream_outer", "r_max"))),
    "axis": ("empty", (("upstream_core", "r_min"), ("hole", "r_min"),
                       ("downstream_core", "r_min"))),
    "front": ("wedge", tuple((b, "front") for b in BLOCKS)),
    "back": ("wedge", tuple((b, "back") for b in BLOCKS)),
}
# The annulus between chambers (flow2d.cases.buffer.annulus_chambers_case): the same z and r
# block lines (-Lc, 0, L, L + Lc; 0, r_i, r_o), the spool r < r_i over 0 < z < L, the gap
# r_i < r < r_o beside it; the chambers span the bore from the axis.
ANNULUS_BLOCKS = {"upstream_core": (0, 0), "upstream_outer": (0, 1), "gap": (1, 1),
                  "downstream_core": (2, 0), "downstream_outer": (2, 1)}
ANNULUS_PATCHES = {
    "inlet": ("patch", (("upstream_core", "z_min"), ("upstream_outer", "z_min"))),
    "outlet": ("patch", (("downstream_core", "z_max"), ("downstream_outer", "z_max"))),
    "moving_wall": ("wall", (("gap", "r_min"),)),
    "wall": ("wall", (("upstream_core", "z_max"), ("downstream_core", "z_min"),
                      ("upstream_outer", "r_max"), ("gap", "r_max"),
                      ("downstream_outer", "r_max"))),
    "axis": ("empty", (("upstream_core", "r_min"), ("downstream_core", "r_min"))),
    "front": ("wedge", tuple((b, "front") for b in ANNULUS_BLOCKS)),
    "back": ("wedge", tuple((b, "back") for b in ANNULUS_BLOCKS)),
}
LAYOUTS = {"orifice": (BLOCKS, PATCHES), "annulus": (ANNULUS_BLOCKS, ANNULUS_PATCHES)}
"""Block layout name -> (blocks, patches): the orifice's and the annulus'."""
GROWTH_RTOL = 1e-9  # consecutive cells whose growth ratios agree this well form one section
# blockMesh's geometric division divides by (1 - ratio): a section whose ratio is 1 to round-off
# is written as exactly uniform (1), which is what it is (a floating-point exception otherwise).
UNIFORM_RTOL = 1e-9


@dataclass(frozen=True)
class WedgeMesh:
    """Node lines of the meridional mesh and the wedge's opening angle.

    Attributes
    ----------
    z_nodes_m, r_nodes_m : tuple of float
        Increasing node lines, m; they contain the block lines (z: -Lc, 0, L, L + Lc;
        r: 0, a, Rc).
    z_block_m, r_block_m : tuple of float
        The block lines, m.
    wedge_angle_deg : float
        Opening angle of the wedge, degrees.
    layout : str
        ``orifice`` (BLOCKS, PATCHES) or ``annulus`` (ANNULUS_BLOCKS, ANNULUS_PATCHES).
    """

    z_nodes_m: tuple
    r_nodes_m: tuple
    z_block_m: tuple
    r_block_m: tuple
    wedge_angle_deg: float
    layout: str = "orifice"

    @property
    def blocks(self) -> dict:
        """Block name -> (lower z block line, lower r block line) of the layout."""
        return LAYOUTS[self.layout][0]

    @property
    def patches(self) -> dict:
        """Patch name -> (OpenFOAM type, its block faces) of the layout."""
        return LAYOUTS[self.layout][1]

    def block_nodes(self, block: str) -> tuple[np.ndarray, np.ndarray]:
        """The z and r node lines of one block (its ends included), m."""
        iz, ir = self.blocks[block]
        return (_between(self.z_nodes_m, self.z_block_m[iz], self.z_block_m[iz + 1]),
                _between(self.r_nodes_m, self.r_block_m[ir], self.r_block_m[ir + 1]))

    @property
    def cells(self) -> int:
        """Cells of the wedge (one layer in the azimuth)."""
        return sum((len(z) - 1) * (len(r) - 1) for z, r in map(self.block_nodes, self.blocks))


def _between(nodes, start_m: float, end_m: float) -> np.ndarray:
    nodes = np.asarray(nodes, dtype=float)
    tol = 1e-12 * max(abs(nodes[0]), abs(nodes[-1]))
    keep = (nodes >= start_m - tol) & (nodes <= end_m + tol)
    out = nodes[keep]
    if len(out) < 2 or abs(out[0] - start_m) > tol or abs(out[-1] - end_m) > tol:
        raise CaseError(f"the node lines do not contain the block lines {start_m} and {end_m}")
    return out


def grading_sections(nodes_m: np.ndarray) -> list[tuple[float, int, float]]:
    """blockMesh multi-grading reproducing ``nodes_m``: (length m, cells, last/first size) each.

    Consecutive cells with a constant growth ratio make one section, so a uniform or geometric
    interval is one section and a tanh-clustered one has one section per cell.
    """
    sizes = np.diff(np.asarray(nodes_m, dtype=float))
    if (sizes <= 0.0).any():
        raise CaseError("node lines must increase")
    sections, start = [], 0
    while start < len(sizes):
        end = min(start + 2, len(sizes))
        while end < len(sizes) and math.isclose(sizes[end] / sizes[end - 1],
                                                 sizes[start + 1] / sizes[start],
                                                 rel_tol=GROWTH_RTOL):
            end += 1
        run = sizes[start:end]
        ratio = float(run[-1] / run[0])
        sections.append((float(run.sum()), len(run),
                         1.0 if math.isclose(ratio, 1.0, rel_tol=UNIFORM_RTOL) else ratio))
        start = end
    return sections


def _vertices(mesh: WedgeMesh) -> tuple[list[tuple], dict]:
    """The vertex list and a map (z line, r line, side) -> vertex index; axis vertices shared."""
    half = math.radians(mesh.wedge_angle_deg) / 2.0
    points, index = [], {}
    for iz, z in enumerate(mesh.z_block_m):
        for ir, r in enumerate(mesh.r_block_m):
            for side, sign in (("front", -1.0), ("back", 1.0)):
                if r == 0.0 and side == "back":
                    index[iz, ir, side] = index[iz, ir, "front"]
                    continue
                index[iz, ir, side] = len(points)
                points.append((float(z), r * math.cos(half), sign * r * math.sin(half)))
    return points, index


def _hex(block: str, index: dict, blocks: dict) -> tuple[int, ...]:
    iz, ir = blocks[block]
    corners = ((iz, ir), (iz + 1, ir), (iz + 1, ir + 1), (iz, ir + 1))
    return tuple(index[z, r, side] for side in ("front", "back") for z, r in corners)


def _grading_text(nodes_m: np.ndarray) -> str:
    sections = grading_sections(nodes_m)
    if len(sections) == 1:
        return repr(sections[0][2])
    return "(" + " ".join(f"({length!r} {cells} {ratio!r})"
                          for length, cells, ratio in sections) + ")"


def block_entries(mesh: WedgeMesh) -> dict:
    """The blockMeshDict entries (``vertices``, ``blocks``, ``boundary``) of the wedge mesh."""
    points, index = _vertices(mesh)
    hexes = {b: _hex(b, index, mesh.blocks) for b in mesh.blocks}
    blocks = []
    for name in mesh.blocks:
        z, r = mesh.block_nodes(name)
        blocks.append(f"hex {_seq(hexes[name])} {name} ({len(z) - 1} {len(r) - 1} 1) "
                      f"simpleGrading ({_grading_text(z)} {_grading_text(r)} 1)")
    boundary = {name: {"type": kind, "faces": [tuple(hexes[b][k] for k in HEX_FACES[face])
                                                for b, face in faces]}
                for name, (kind, faces) in mesh.patches.items()}
    return {"scale": 1, "vertices": points, "blocks": ListLines(blocks), "edges": (),
            "boundary": ListLines(_patch_text(name, spec) for name, spec in boundary.items()),
            "mergePatchPairs": ()}


def _seq(values) -> str:
    return "(" + " ".join(str(v) for v in values) + ")"


def _patch_text(name: str, spec: dict) -> str:
    faces = " ".join(_seq(f) for f in spec["faces"])
    return f"{name} {{ type {spec['type']}; faces ({faces}); }}"


# The wall-resolved family (for k-omega SST): level 0 puts its first cells a / 75 from the hole
# wall and both plate faces (y+ about 2 at hole Re 1e4) with these cell counts; each level
# divides the wall cell by sqrt(2) and multiplies every count by sqrt(2).
WALL_RESOLVED_FIRST_CELL_PER_RADIUS = 1.0 / 75.0
WALL_RESOLVED_CELLS = {"hole_radius": 20, "hole_half_length": 15, "chamber": 21}


def wall_resolved_nodes(radius_m: float, length_m: float, chamber_radius_m: float,
                        chamber_length_m: float, level: int) -> tuple[tuple, tuple]:
    """(z, r) node lines clustered geometrically onto the hole wall and the plate faces.

    The hole radius is graded toward r = a, the hole length toward both ends (z = 0, L), the
    chambers away from the plate (z) and from r = a (r), every first cell the same size
    h = a / (75 sqrt(2)^level); flow2d.mesh.graded_points solves each growth ratio.
    """
    scale = math.sqrt(2.0) ** level
    h = radius_m * WALL_RESOLVED_FIRST_CELL_PER_RADIUS / scale
    n = {name: max(2, round(count * scale)) for name, count in WALL_RESOLVED_CELLS.items()}
    a, length, rc, lc = radius_m, length_m, chamber_radius_m, chamber_length_m
    r = _joined(graded_points(0.0, a, Interval(n["hole_radius"], last_size_m=h)),
                graded_points(a, rc, Interval(n["chamber"], first_size_m=h)))
    z = _joined(graded_points(-lc, 0.0, Interval(n["chamber"], last_size_m=h)),
                graded_points(0.0, 0.5 * length, Interval(n["hole_half_length"], first_size_m=h)),
                graded_points(0.5 * length, length, Interval(n["hole_half_length"], last_size_m=h)),
                graded_points(length, length + lc, Interval(n["chamber"], first_size_m=h)))
    return z, r


def _joined(*pieces) -> tuple:
    """Consecutive node arrays sharing their end points, as one tuple of floats."""
    return tuple(float(x) for x in np.concatenate([pieces[0], *(p[1:] for p in pieces[1:])]))
