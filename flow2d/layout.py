"""Unknowns of the staggered (MAC) discretisation and their boundary values.

u_z lives on the z-faces, u_r on the r-faces and p in the cells. A face value is either an
unknown, a known (Dirichlet) value, or absent (not a fluid face). The "full" vector stacks every
z-face, every r-face and every cell; ``full = E @ x + known`` maps the unknown vector x to it.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np
import scipy.sparse as sp

from flow2d.boundary import (Axis, Inlet, InletProfile, Outlet, UnsteadyInlet, Velocity, Wall,
                             check_conditions, developed_shape)
from flow2d.errors import CaseError
from flow2d.mesh import Mesh


class FaceKind(IntEnum):
    """What a face holds."""

    ABSENT = 0
    UNKNOWN = 1
    KNOWN = 2


@dataclass(frozen=True, eq=False)
class Layout:
    """Face kinds, known values and the numbering of the unknowns.

    Attributes
    ----------
    zkind, rkind : numpy.ndarray of FaceKind values, shapes (Nz + 1, Nr), (Nz, Nr + 1)
    zknown_m_s, rknown_m_s : numpy.ndarray
        Known face velocities (m/s) where the kind is KNOWN, else 0.
    zwall_m_s, rwall_m_s : numpy.ndarray
        Tangential wall velocity on boundary faces: u_r on z-faces, u_z on r-faces (m/s).
    zoutlet, routlet : numpy.ndarray of bool
        Faces of an outlet; ``outlet_pressure_Pa`` holds the pressure given there.
    uz_id, ur_id, p_id : numpy.ndarray of int
        Unknown number of each face / cell, -1 where not an unknown.
    n_unknowns : int
        Size of x, including the mean-pressure multiplier when there is no outlet.
    has_outlet : bool
    """

    mesh: Mesh
    zkind: np.ndarray
    rkind: np.ndarray
    zknown_m_s: np.ndarray
    rknown_m_s: np.ndarray
    zwall_m_s: np.ndarray
    rwall_m_s: np.ndarray
    zoutlet: np.ndarray
    outlet_pressure_Pa: np.ndarray
    uz_id: np.ndarray
    ur_id: np.ndarray
    p_id: np.ndarray
    n_unknowns: int
    has_outlet: bool

    @property
    def n_full(self) -> int:
        nz, nr = self.mesh.shape
        return (nz + 1) * nr + nz * (nr + 1) + nz * nr

    def fz(self, i, j):
        """Full index of z-face (i, j)."""
        return np.asarray(i) * self.mesh.shape[1] + np.asarray(j)

    def fr(self, i, j):
        """Full index of r-face (i, j)."""
        nz, nr = self.mesh.shape
        return (nz + 1) * nr + np.asarray(i) * (nr + 1) + np.asarray(j)

    def fp(self, i, j):
        """Full index of cell (i, j)."""
        nz, nr = self.mesh.shape
        return (nz + 1) * nr + nz * (nr + 1) + np.asarray(i) * nr + np.asarray(j)

    def extension(self) -> sp.csr_matrix:
        """E, the (n_full, n_unknowns) matrix that places x into the full vector."""
        full = np.concatenate([self.fz(*np.nonzero(self.uz_id >= 0)),
                               self.fr(*np.nonzero(self.ur_id >= 0)),
                               self.fp(*np.nonzero(self.p_id >= 0))])
        ids = np.concatenate([self.uz_id[self.uz_id >= 0], self.ur_id[self.ur_id >= 0],
                              self.p_id[self.p_id >= 0]])
        return sp.csr_matrix((np.ones(full.size), (full, ids)), shape=(self.n_full, self.n_unknowns))

    def known_full(self) -> np.ndarray:
        """The full vector of the known values (zero at unknowns and absent faces)."""
        return np.concatenate([self.zknown_m_s.ravel(), self.rknown_m_s.ravel(),
                               np.zeros(self.mesh.active.size)])


def same_operators(a: Layout, b: Layout) -> bool:
    """Whether ``flow2d.discretisation.assemble`` gives the same operators on layouts ``a`` and
    ``b``: one mesh, the same face kinds, wall velocities and outlets (they may differ in the
    known face values, which enter only through ``Layout.known_full``)."""
    return (a.mesh is b.mesh and a.n_unknowns == b.n_unknowns
            and all(np.array_equal(getattr(a, name), getattr(b, name))
                    for name in ("zkind", "rkind", "zwall_m_s", "rwall_m_s", "zoutlet",
                                 "outlet_pressure_Pa")))


def build_layout(mesh: Mesh, conditions: dict, time_s: float = 0.0) -> Layout:
    """Classify the faces, evaluate the boundary values at ``time_s`` and number the unknowns."""
    zn = mesh.zface_names
    rn = mesh.rface_names
    check_conditions(conditions, set(zn[zn != ""]) | set(rn[rn != ""]))
    pad = np.pad(mesh.active, ((1, 1), (0, 0)))
    zleft, zright = pad[:-1], pad[1:]
    pad = np.pad(mesh.active, ((0, 0), (1, 1)))
    rlow, rup = pad[:, :-1], pad[:, 1:]
    zkind = np.where(zleft & zright, FaceKind.UNKNOWN, FaceKind.ABSENT).astype(int)
    rkind = np.where(rlow & rup, FaceKind.UNKNOWN, FaceKind.ABSENT).astype(int)
    zval, rval = np.zeros(zkind.shape), np.zeros(rkind.shape)
    zwall, rwall = np.zeros(zkind.shape), np.zeros(rkind.shape)
    zout, pout = np.zeros(zkind.shape, dtype=bool), np.zeros(zkind.shape)
    for name, cond in conditions.items():
        zsel, rsel = zn == name, rn == name
        _apply_z(mesh, name, cond, zsel, zright, zkind, zval, zwall, zout, pout, time_s)
        _apply_r(mesh, name, cond, rsel, rkind, rval, rwall, time_s)
    uz_id, ur_id, p_id, n = _number(zkind, rkind, mesh.active)
    has_outlet = bool(zout.any())
    return Layout(mesh, zkind, rkind, zval, rval, zwall, rwall, zout, pout, uz_id, ur_id, p_id,
                  n + (0 if has_outlet else 1), has_outlet)


def _apply_z(mesh, name, cond, sel, fluid_right, kind, val, wall, outlet, pout, time_s):
    """Set kinds and values of the z-faces of one named boundary."""
    if not sel.any():
        return
    i, j = np.nonzero(sel)
    inward = np.where(fluid_right[i, j], 1.0, -1.0)  # +z points into the fluid
    if isinstance(cond, Outlet):
        kind[i, j] = FaceKind.UNKNOWN
        outlet[i, j] = True
        pout[i, j] = float(cond.pressure_Pa)
        return
    kind[i, j] = FaceKind.KNOWN
    if isinstance(cond, Inlet):
        val[i, j] = inward * _inlet_speeds(mesh, cond.profile, cond.flow_rate_m3_s, j)
    elif isinstance(cond, UnsteadyInlet):
        val[i, j] = inward * _inlet_speeds(mesh, cond.profile, cond.flow_rate_at(time_s), j)
    elif isinstance(cond, Wall):
        val[i, j] = cond.speed_z_m_s
    elif isinstance(cond, Velocity):
        uz, ur = cond.function(mesh.z_nodes_m[i], mesh.rc_m[j], time_s)
        val[i, j], wall[i, j] = uz, ur
    else:
        raise CaseError(f"boundary {name!r}: {type(cond).__name__} cannot lie on a face of constant z")


def _apply_r(mesh, name, cond, sel, kind, val, wall, time_s):
    """Set kinds and values of the r-faces of one named boundary."""
    if not sel.any():
        return
    i, j = np.nonzero(sel)
    kind[i, j] = FaceKind.KNOWN
    if isinstance(cond, Wall):
        wall[i, j] = cond.speed_z_m_s
    elif isinstance(cond, Velocity):
        uz, ur = cond.function(mesh.zc_m[i], mesh.r_nodes_m[j], time_s)
        val[i, j], wall[i, j] = ur, uz
    elif not isinstance(cond, Axis):
        raise CaseError(f"boundary {name!r}: {type(cond).__name__} must lie on a face of constant z")


def _inlet_speeds(mesh: Mesh, profile: InletProfile, flow_rate_m3_s: float,
                  j: np.ndarray) -> np.ndarray:
    """Face speeds of an inlet, scaled so that 2 pi sum(u A_z) equals the flow rate exactly."""
    area = mesh.zface_area_m2_per_rad[j]
    rc = mesh.rc_m[j]
    if InletProfile(profile) is InletProfile.PLUG:
        shape = np.ones_like(rc)
    else:
        r_in, r_out = mesh.r_nodes_m[j.min()], mesh.r_nodes_m[j.max() + 1]
        shape = developed_shape(rc, r_in, r_out)
    return shape * flow_rate_m3_s / (2.0 * np.pi * np.sum(shape * area))


def _number(zkind, rkind, active):
    """Number the unknowns: all u_z, then all u_r, then all p."""
    uz_id = np.full(zkind.shape, -1)
    ur_id = np.full(rkind.shape, -1)
    p_id = np.full(active.shape, -1)
    nz_u = int((zkind == FaceKind.UNKNOWN).sum())
    nr_u = int((rkind == FaceKind.UNKNOWN).sum())
    uz_id[zkind == FaceKind.UNKNOWN] = np.arange(nz_u)
    ur_id[rkind == FaceKind.UNKNOWN] = nz_u + np.arange(nr_u)
    p_id[active] = nz_u + nr_u + np.arange(int(active.sum()))
    return uz_id, ur_id, p_id, nz_u + nr_u + int(active.sum())
