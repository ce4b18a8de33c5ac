"""Post-processing: flow rate and mean pressure on planes, resistance, Reynolds number, fields.

A plane is a z node line of the mesh (the line nearest the z asked for). Pressures on a plane
are interpolated linearly in z between the two cells beside it; on a boundary plane they are
extrapolated linearly from the two cells inside the fluid.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flow2d.errors import CaseError
from flow2d.layout import FaceKind
from flow2d.solver import FlowSolution


@dataclass(frozen=True)
class ResistanceResult:
    """Pressure drop, flow rate and resistance R = dP / Q between two planes.

    Attributes
    ----------
    dp_Pa : float
        Area-averaged pressure upstream minus downstream, Pa.
    flow_rate_m3_s : float
        Flow rate through the upstream plane, m^3/s.
    resistance_Pa_s_per_m3 : float
        dp_Pa / flow_rate_m3_s.
    reynolds : float
        Reynolds number of the case's reference passage (``rho V D_h / mu``).
    cells : int
        Fluid cells of the mesh.
    upstream_z_m, downstream_z_m : float
        The planes used (node lines), m.
    """

    dp_Pa: float
    flow_rate_m3_s: float
    resistance_Pa_s_per_m3: float
    reynolds: float
    cells: int
    upstream_z_m: float
    downstream_z_m: float


def plane_index(solution: FlowSolution, z_m: float) -> int:
    """Index of the z node line nearest ``z_m`` that carries fluid faces."""
    zn = solution.mesh.z_nodes_m
    if not (zn[0] - 1e-12 <= z_m <= zn[-1] + 1e-12):
        raise CaseError(f"plane z_m={z_m} lies outside the mesh [{zn[0]}, {zn[-1]}]")
    i = int(np.argmin(np.abs(zn - z_m)))
    if not (solution.layout.zkind[i] != FaceKind.ABSENT).any():
        raise CaseError(f"plane z_m={z_m} has no fluid faces")
    return i


def _plane_faces(solution, i):
    kind = solution.layout.zkind[i]
    return np.nonzero(kind != FaceKind.ABSENT)[0]


def flow_rate_m3_s(solution: FlowSolution, z_m: float, r_range_m: tuple | None = None) -> float:
    """Volume flow rate in +z through the plane nearest z_m, 2 pi sum(u_z A_z), m^3/s;
    with ``r_range_m = (r0, r1)`` only through the faces whose centre lies in r0 < r < r1
    (one of several passages cut by the plane)."""
    i = plane_index(solution, z_m)
    j = _plane_faces(solution, i)
    if r_range_m is not None:
        rc = solution.mesh.rc_m[j]
        j = j[(rc > r_range_m[0]) & (rc < r_range_m[1])]
    area = solution.mesh.zface_area_m2_per_rad[j]
    return float(2.0 * np.pi * np.sum(solution.uz_faces_m_s[i, j] * area))


def plane_pressures_Pa(solution: FlowSolution, i: int, j: np.ndarray) -> np.ndarray:
    """Pressure at the z-faces (i, j): interpolated between, or extrapolated from, cells."""
    m = solution.mesh
    p = np.pad(solution.p_cells_Pa, ((2, 2), (0, 0)), constant_values=np.nan)
    zc = np.pad(m.zc_m, 2, constant_values=np.nan)
    z = m.z_nodes_m[i]
    left, right = p[i + 1, j], p[i + 2, j]
    w = (z - zc[i + 1]) / (zc[i + 2] - zc[i + 1])
    both = np.isfinite(left) & np.isfinite(right)
    out = np.where(both, (1 - w) * left + w * right, np.nan)
    for near, far, zn_, zf_ in ((left, p[i, j], zc[i + 1], zc[i]),
                                (right, p[i + 3, j], zc[i + 2], zc[i + 3])):
        one = ~both & np.isfinite(near)
        slope = np.where(np.isfinite(far), (near - far) / (zn_ - zf_), 0.0)
        out = np.where(one, near + slope * (z - zn_), out)
    return out


def plane_pressure_Pa(solution: FlowSolution, z_m: float) -> float:
    """Area-averaged pressure on the plane nearest z_m, Pa."""
    i = plane_index(solution, z_m)
    j = _plane_faces(solution, i)
    area = solution.mesh.zface_area_m2_per_rad[j]
    return float(np.sum(plane_pressures_Pa(solution, i, j) * area) / np.sum(area))


def plane_reynolds(solution: FlowSolution, z_m: float) -> float:
    """Reynolds number rho V D_h / mu of the passage cut by the plane, D_h = 4 A / perimeter.

    The perimeter counts the walls bounding each radial run of fluid faces (not the axis):
    a round hole of radius a gives D_h = 2a, an annulus 2 (r_o - r_i).
    """
    i = plane_index(solution, z_m)
    j = _plane_faces(solution, i)
    rn = solution.mesh.r_nodes_m
    area = 2.0 * np.pi * np.sum(solution.mesh.zface_area_m2_per_rad[j])
    starts = j[np.concatenate([[True], np.diff(j) > 1])]
    ends = j[np.concatenate([np.diff(j) > 1, [True]])] + 1
    perimeter = 2.0 * np.pi * (np.sum(rn[ends]) + np.sum(rn[starts]))
    speed = abs(flow_rate_m3_s(solution, z_m)) / area
    fluid = solution.fluid
    return float(fluid.density_kg_m3 * speed * (4.0 * area / perimeter) / fluid.viscosity_Pa_s)


def resistance(solution: FlowSolution, upstream_z_m: float, downstream_z_m: float,
               reference_z_m: float | None = None) -> ResistanceResult:
    """R = (p_up - p_down) / Q between two planes; Re is taken on ``reference_z_m``."""
    q = flow_rate_m3_s(solution, upstream_z_m)
    if q == 0.0:
        raise CaseError("resistance: zero flow rate through the upstream plane")
    dp = plane_pressure_Pa(solution, upstream_z_m) - plane_pressure_Pa(solution, downstream_z_m)
    ref = upstream_z_m if reference_z_m is None else reference_z_m
    zn = solution.mesh.z_nodes_m
    return ResistanceResult(dp, q, dp / q, plane_reynolds(solution, ref), solution.mesh.cell_count,
                            float(zn[plane_index(solution, upstream_z_m)]),
                            float(zn[plane_index(solution, downstream_z_m)]))


def cell_velocities_m_s(solution: FlowSolution) -> tuple[np.ndarray, np.ndarray]:
    """(u_z, u_r) averaged from the faces to the cell centres (nan in solid cells)."""
    uz = 0.5 * (solution.uz_faces_m_s[:-1] + solution.uz_faces_m_s[1:])
    ur = 0.5 * (solution.ur_faces_m_s[:, :-1] + solution.ur_faces_m_s[:, 1:])
    solid = ~solution.mesh.active
    uz[solid] = np.nan
    ur[solid] = np.nan
    return uz, ur


def centreline_velocity_m_s(solution: FlowSolution) -> tuple[np.ndarray, np.ndarray]:
    """(z_m, u_z on the axis) on the z node lines, from the two cell rows next to the axis.

    Axial velocity is even in r near the axis, u = u_0 + c r^2, so the axis value is
    extrapolated from rows 0 and 1: u_0 = (u_a r_b^2 - u_b r_a^2) / (r_b^2 - r_a^2).
    """
    kind = solution.layout.zkind[:, :2]
    keep = (kind != FaceKind.ABSENT).all(axis=1)
    ra2, rb2 = solution.mesh.rc_m[:2] ** 2
    ua, ub = solution.uz_faces_m_s[keep, 0], solution.uz_faces_m_s[keep, 1]
    return solution.mesh.z_nodes_m[keep], (ua * rb2 - ub * ra2) / (rb2 - ra2)
