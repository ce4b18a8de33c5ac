"""Independent references for flow2d's verification: each function names its source.

The Hagen-Poiseuille and annulus laws live in ``lumped.passages`` (the one copy); this module
holds the hole, entrance-length, start-up (Szymanski) and manufactured-solution
references.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

CREEPING_REYNOLDS = 0.1
"""A Reynolds number low enough for the creeping-flow references (Sampson, Dagan et al., the
exact annulus law): the passages are compared with them there."""


def sampson_resistance(radius_m: float, viscosity_Pa_s: float) -> float:
    """Creeping flow through a circular hole in an infinitely thin plate, R = 3 mu / a^3.

    Source: R. A. Sampson (1891), Phil. Trans. R. Soc. A 182, 449-518 (Q = a^3 dP / (3 mu)).
    """
    return 3.0 * viscosity_Pa_s / radius_m**3


def sampson_poiseuille_resistance(radius_m: float, length_m: float, viscosity_Pa_s: float) -> float:
    """Creeping flow through a hole of radius a and length L: R = (mu / a^3) (3 + 8 L / (pi a)).

    Sampson's thin-plate resistance plus Poiseuille's for the length L; Dagan, Weinbaum &
    Pfeffer (1982), J. Fluid Mech. 115, 505-523, find it within about 1 % of their exact
    solution for all L / a.
    """
    return viscosity_Pa_s / radius_m**3 * (3.0 + 8.0 * length_m / (math.pi * radius_m))


def durst_entrance_length_ratio(reynolds: float) -> float:
    """Development length of laminar pipe flow, L / D = [0.619^1.6 + (0.0567 Re)^1.6]^(1/1.6).

    Centreline velocity at 99 % of its developed value, uniform inlet profile. Source: Durst,
    Ray, Unsal & Bayoumi (2005), J. Fluids Eng. 127, 1154-1160, eq. (13). Re = rho U D / mu.
    """
    return (0.619**1.6 + (0.0567 * reynolds) ** 1.6) ** (1.0 / 1.6)


def low_reynolds_orifice_loss_coefficient(reynolds: float, length_to_diameter: float) -> float:
    """Creeping-flow loss coefficient of a hole, K = dP / (rho V^2 / 2) = (12 pi + 64 L/d) / Re.

    The Sampson + Poiseuille resistance written as a loss coefficient (Re = rho V d / mu);
    the excess (non-Poiseuille) part is 12 pi / Re.
    """
    return (12.0 * math.pi + 64.0 * length_to_diameter) / reynolds


def developing_flow_incremental_pressure_drop(reynolds: float) -> float:
    """Incremental pressure drop of developing laminar pipe flow, K(Re) = 1.20 + 38 / Re.

    Source: Chen (1973), Ind. Eng. Chem. Fundam. 12, 354 (quoted by Shah & London 1978,
    Laminar Flow Forced Convection in Ducts); K(infinity) about 1.2-1.33 depending on the inlet.
    """
    return 1.20 + 38.0 / reynolds



SZYMANSKI_TERMS = 200  # exp(-lambda_200^2 tau) < 1e-300 for tau >= 0.01; the tail is negligible


def szymanski_startup_velocity(r_m, time_s: float, radius_m: float, pressure_gradient_Pa_m: float,
                               viscosity_Pa_s: float, density_kg_m3: float,
                               terms: int = SZYMANSKI_TERMS) -> np.ndarray:
    """Axial velocity of pipe flow started from rest by a pressure gradient G applied at t = 0.

    u(r, t) = (G / 4 mu)(a^2 - r^2) - (2 G a^2 / mu) sum_n J0(l_n r / a) / (l_n^3 J1(l_n))
    exp(-l_n^2 nu t / a^2), l_n the zeros of J0, nu = mu / rho, G = -dp/dz (Pa/m).
    Source: P. Szymanski (1932), Quelques solutions exactes des equations de l'hydrodynamique
    de fluides visqueux dans le cas d'un tube cylindrique, J. Math. Pures Appl. (9) 11, 67;
    docs/references.md. At t = 0, 1 - x^2 = 8 sum J0(l_n x) / (l_n^3 J1(l_n)), so u = 0.

    Returns
    -------
    numpy.ndarray
        u in m/s at the radii ``r_m``.
    """

    from scipy.special import j0, j1, jn_zeros  # Bessel functions: loaded only by this series

    lam = jn_zeros(0, int(terms))
    x = np.asarray(r_m, dtype=float)[..., None] / radius_m
    tau = viscosity_Pa_s * time_s / (density_kg_m3 * radius_m**2)
    series = np.sum(j0(lam * x) / (lam**3 * j1(lam)) * np.exp(-lam**2 * tau), axis=-1)
    g = pressure_gradient_Pa_m
    return g / (4.0 * viscosity_Pa_s) * (radius_m**2 - (x[..., 0] * radius_m) ** 2) \
        - 2.0 * g * radius_m**2 / viscosity_Pa_s * series


def szymanski_startup_flow_rate(time_s: float, radius_m: float, pressure_gradient_Pa_m: float,
                                viscosity_Pa_s: float, density_kg_m3: float,
                                terms: int = SZYMANSKI_TERMS) -> float:
    """Flow rate of Szymanski's start-up flow, the integral of 2 pi r u dr (m^3/s).

    Q(t) = (pi G a^4 / 8 mu) - (4 pi G a^4 / mu) sum_n exp(-l_n^2 nu t / a^2) / l_n^4, using
    integral_0^1 x J0(l x) dx = J1(l) / l (and sum 1 / l_n^4 = 1/32, so Q(0) = 0).
    """

    from scipy.special import jn_zeros  # Bessel zeros: loaded only by this series

    lam = jn_zeros(0, int(terms))
    tau = viscosity_Pa_s * time_s / (density_kg_m3 * radius_m**2)
    a4 = radius_m**4 * pressure_gradient_Pa_m / viscosity_Pa_s
    return float(math.pi * a4 / 8.0 - 4.0 * math.pi * a4 * np.sum(np.exp(-lam**2 * tau) / lam**4))

@dataclass(frozen=True)
class ManufacturedSolution:
    """Callables (z_m, r_m, t_s) -> value of the manufactured fields and their source terms."""

    u_z: object
    u_r: object
    p: object
    source_z: object
    source_r: object


@lru_cache(maxsize=8)
def manufactured_solution(density_kg_m3: float, viscosity_Pa_s: float) -> ManufacturedSolution:
    """Axisymmetric divergence-free manufactured solution, regular on the axis, no-slip at r = 1.

    psi = r^2 (1 - r^2)^2 sin(pi z) cos(t) / 2, u_r = -(1/r) dpsi/dz, u_z = (1/r) dpsi/dr,
    p = cos(pi r^2) sin(pi z) cos(t). The momentum sources (per unit volume) are derived here
    symbolically with sympy:
    S_z = rho (du_z/dt + u . grad u_z) + dp/dz - mu lap(u_z),
    S_r = rho (du_r/dt + u . grad u_r) + dp/dr - mu (lap(u_r) - u_r / r^2).
    Method: Roache (2002), J. Fluids Eng. 124, 4; Salari & Knupp (2000), SAND2000-1444.
    """
    import sympy as s  # optional here: only the manufactured solution needs it (1 s to load)

    z, r, t = s.symbols("z r t", real=True)
    rho, mu = s.Float(density_kg_m3), s.Float(viscosity_Pa_s)
    psi = r**2 * (1 - r**2) ** 2 * s.sin(s.pi * z) * s.cos(t) / 2
    ur = s.simplify(-s.diff(psi, z) / r)
    uz = s.simplify(s.diff(psi, r) / r)
    p = s.cos(s.pi * r**2) * s.sin(s.pi * z) * s.cos(t)
    assert s.simplify(s.diff(r * ur, r) / r + s.diff(uz, z)) == 0

    def lap(f):
        return s.diff(r * s.diff(f, r), r) / r + s.diff(f, z, 2)

    def advect(f):
        return ur * s.diff(f, r) + uz * s.diff(f, z)

    sz = rho * (s.diff(uz, t) + advect(uz)) + s.diff(p, z) - mu * lap(uz)
    sr = rho * (s.diff(ur, t) + advect(ur)) + s.diff(p, r) - mu * (lap(ur) - ur / r**2)
    funcs = [s.lambdify((z, r, t), e, "numpy") for e in (uz, ur, p, sz, sr)]
    return ManufacturedSolution(*(_broadcasting(f) for f in funcs))


def _broadcasting(f):
    def g(z, r, t):
        z, r = np.broadcast_arrays(np.asarray(z, float), np.asarray(r, float))
        return np.broadcast_to(f(z, r, t), z.shape).astype(float)
    return g
