"""Laminar passage laws: the one copy of each resistance formula in the project.

Every law returns SI quantities. Resistances are R = dP / Q in Pa s m^-3; a flow
rate Q in m^3/s is counted positive in the passage's nominal direction.

References
----------
Hagen-Poiseuille: R = 128 mu L / (pi D^4).
Concentric annulus (Bird, Stewart & Lightfoot, Transport Phenomena, sec. 2.4):
    Q = (pi G / 8 mu) [r_o^4 - r_i^4 - (r_o^2 - r_i^2)^2 / ln(r_o / r_i)],  G = dP / L.
Annulus with the inner wall moving axially at U (BSL problem 2B.7):
    Q = Q_P + pi U [(r_o^2 - r_i^2) / (2 ln(r_o / r_i)) - r_i^2].
Inertance of a tube, dP = I dQ/dt: I = c rho L / (n A), c = 1 for plug flow, 4/3 for the
developed Poiseuille profile (its kinetic energy is 4/3 of the plug flow's), e.g. Womersley
(1955) at low frequency; for the developed annulus profile c = A int(u^2 dA) / Q^2, which runs
from 6/5 (plane Poiseuille, a thin gap) towards 4/3.
"""
from __future__ import annotations

import math

from lumped.errors import GeometryError, ParameterError

PASSAGES = ("inner_holes", "flow_hole", "spool_holes", "annulus", "one_way_valve")
"""The buffer's five passages by name: P2 -> Pn the damping holes and the flow hole, Pn -> P1
the spool holes, the annulus and the one-way valve (eq. 10)."""
INERTANCE_PASSAGES = ("inner_holes", "flow_hole")   # the P2 -> Pn group, driven by Q_in = A v
SPOOL_INERTANCE_PASSAGES = ("spool_holes", "annulus")  # the Pn -> P1 group, driven by D
INERTANCE_GROUPS = (INERTANCE_PASSAGES, SPOOL_INERTANCE_PASSAGES)
"""The groups that can take an oil inertance: the passages of a group share one pressure drop,
so a calibration gives inertance factors to all of a group's passages or to none."""


def disc_area_m2(diameter_m: float) -> float:
    """Area of a circle of diameter ``diameter_m``, pi d^2 / 4, in m^2 (a hole, a bore)."""
    return math.pi * diameter_m * diameter_m / 4.0


def _require_positive(name: str, value: float) -> float:
    """Return ``value`` as float, or raise ParameterError naming ``name``."""
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ParameterError(f"{name} must be a positive finite number, got {value!r}")
    return value


def hagen_poiseuille_resistance(diameter_m: float, length_m: float, viscosity_Pa_s: float,
                                count: int = 1) -> float:
    """Resistance of ``count`` identical round tubes in parallel (eq. 7 of the paper).

    Parameters
    ----------
    diameter_m : float
        Tube diameter D in m.
    length_m : float
        Tube length L in m.
    viscosity_Pa_s : float
        Dynamic viscosity mu in Pa s.
    count : int
        Number of identical tubes in parallel.

    Returns
    -------
    float
        R = 128 mu L / (pi D^4 count) in Pa s m^-3.
    """
    d = _require_positive("diameter_m", diameter_m)
    length = _require_positive("length_m", length_m)
    mu = _require_positive("viscosity_Pa_s", viscosity_Pa_s)
    n = _require_positive("count", count)
    return hagen_poiseuille_kernel(d, length, mu, n)


def hagen_poiseuille_kernel(d: float, length: float, mu: float, count: float = 1.0) -> float:
    """Unchecked kernel of :func:`hagen_poiseuille_resistance`: 128 mu L / (pi D^4 n)."""
    return 128.0 * mu * length / (math.pi * d**4 * count)


def tube_inertance(diameter_m: float, length_m: float, density_kg_m3: float, count: int = 1,
                   factor: float = 1.0) -> float:
    """Inertance of ``count`` identical round tubes in parallel, dP = I dQ/dt.

    Parameters
    ----------
    diameter_m, length_m : float
        Tube diameter D and length L in m.
    density_kg_m3 : float
        Oil density rho in kg/m^3.
    count : int
        Number of identical tubes in parallel.
    factor : float
        c: 1 for plug flow, 4/3 for the developed Poiseuille profile (calibrated by CFD).

    Returns
    -------
    float
        I = c rho L / (n pi D^2 / 4) in Pa s^2 m^-3 (= kg m^-4); the oil stores 1/2 I Q^2.
    """
    d = _require_positive("diameter_m", diameter_m)
    length = _require_positive("length_m", length_m)
    rho = _require_positive("density_kg_m3", density_kg_m3)
    n = _require_positive("count", count)
    return tube_inertance_kernel(d, length, rho, n, _require_positive("factor", factor))


def tube_inertance_kernel(d: float, length: float, rho: float, count: float = 1.0,
                          factor: float = 1.0) -> float:
    """Unchecked kernel of :func:`tube_inertance`: c rho L / (n pi D^2 / 4)."""
    return passage_inertance_kernel(disc_area_m2(d), length, rho, count, factor)


def passage_inertance_kernel(flow_area_m2: float, length: float, rho: float,
                             count: float = 1.0, factor: float = 1.0) -> float:
    """Inertance c rho L / (n A) of ``count`` passages of flow area A (m^2) and length L (m),
    Pa s^2 m^-3, for any cross-section (plug flow for c = 1); unchecked."""
    return factor * rho * length / (count * flow_area_m2)


def parallel_inertance(*inertances: float) -> float:
    """Inertance of passages in parallel sharing one pressure drop: 1 / sum(1 / I_i)."""
    return 1.0 / sum(1.0 / i for i in inertances)


def slow_change_inertance(r1: float, i1: float, r2: float, i2: float) -> float:
    """Inertance of two parallel R-I branches for changes slow against their circulation's
    time constant (I_1 + I_2) / (R_1 + R_2), Pa s^2 m^-3:
    dP = R_eq Q + I_eff dQ/dt with I_eff = (R_2^2 I_1 + R_1^2 I_2) / (R_1 + R_2)^2
    (each branch's inertance weighted by the square of its share of the flow)."""
    return (r2 * r2 * i1 + r1 * r1 * i2) / (r1 + r2) ** 2


def _annulus_radii(inner_radius_m: float, outer_radius_m: float) -> tuple[float, float]:
    r_i = _require_positive("inner_radius_m", inner_radius_m)
    r_o = _require_positive("outer_radius_m", outer_radius_m)
    if r_o <= r_i:
        raise GeometryError(
            f"annulus gap must be positive: outer_radius_m={r_o} <= inner_radius_m={r_i}")
    return r_i, r_o


def annulus_conductance(inner_radius_m: float, outer_radius_m: float, length_m: float,
                        viscosity_Pa_s: float) -> float:
    """Pressure-driven conductance Q / dP of a concentric annulus, exact (BSL sec. 2.4).

    Parameters
    ----------
    inner_radius_m, outer_radius_m : float
        Radii r_i < r_o of the annular gap in m.
    length_m : float
        Axial length L in m.
    viscosity_Pa_s : float
        Dynamic viscosity mu in Pa s.

    Returns
    -------
    float
        Conductance in m^3 s^-1 Pa^-1 (the inverse of the resistance).
    """
    r_i, r_o = _annulus_radii(inner_radius_m, outer_radius_m)
    length = _require_positive("length_m", length_m)
    mu = _require_positive("viscosity_Pa_s", viscosity_Pa_s)
    return annulus_conductance_kernel(r_i, r_o, length, mu)


def annulus_conductance_kernel(r_i: float, r_o: float, length: float, mu: float) -> float:
    """Unchecked kernel of :func:`annulus_conductance` for the ODE right-hand side (SI units)."""
    a2 = r_o * r_o - r_i * r_i
    bracket = r_o**4 - r_i**4 - a2 * a2 / math.log(r_o / r_i)
    return math.pi * bracket / (8.0 * mu * length)


def annulus_resistance(inner_radius_m: float, outer_radius_m: float, length_m: float,
                       viscosity_Pa_s: float) -> float:
    """Resistance dP / Q of a concentric annulus in Pa s m^-3 (inverse of the conductance)."""
    return 1.0 / annulus_conductance(inner_radius_m, outer_radius_m, length_m, viscosity_Pa_s)


ENERGY_FACTOR_QUADRATURE_POINTS = 64
# Developed Poiseuille profile in a round tube: kinetic energy 4/3 of the plug flow's.
DEVELOPED_PIPE_ENERGY_FACTOR = 4.0 / 3.0


def annulus_flow_area_m2(r_i: float, r_o: float) -> float:
    """Flow area pi (r_o^2 - r_i^2) of an annular gap, m^2 (unchecked, SI)."""
    return math.pi * (r_o * r_o - r_i * r_i)


def annulus_inertance_kernel(r_i: float, r_o: float, length: float, rho: float,
                             factor: float = 1.0) -> float:
    """Inertance c rho L / (pi (r_o^2 - r_i^2)) of an annular gap, Pa s^2 m^-3 (unchecked, SI;
    c = 1 plug flow, :func:`annulus_energy_factor` for the developed profile)."""
    return passage_inertance_kernel(annulus_flow_area_m2(r_i, r_o), length, rho, 1.0, factor)


def annulus_energy_factor(inner_radius_m: float, outer_radius_m: float) -> float:
    """Kinetic-energy factor c of the developed annulus profile: I = c rho L / A.

    Parameters
    ----------
    inner_radius_m, outer_radius_m : float
        Radii r_i < r_o of the gap in m.

    Returns
    -------
    float
        c = A int(u^2 dA) / Q^2 (dimensionless) for u(r) proportional to
        (r_o^2 - r^2) - (r_o^2 - r_i^2) ln(r_o / r) / ln(r_o / r_i) (BSL sec. 2.4), by
        Gauss-Legendre quadrature (exact to round-off: the integrand is smooth on [r_i, r_o]).
        6/5 in the thin-gap limit (plane Poiseuille).
    """
    import numpy as np

    r_i, r_o = _annulus_radii(inner_radius_m, outer_radius_m)
    x, w = np.polynomial.legendre.leggauss(ENERGY_FACTOR_QUADRATURE_POINTS)
    r = r_i + 0.5 * (r_o - r_i) * (x + 1.0)
    weights = 0.5 * (r_o - r_i) * w * 2.0 * math.pi * r
    b = (r_o * r_o - r_i * r_i) / math.log(r_o / r_i)
    u = (r_o * r_o - r * r) - b * np.log(r_o / r)
    q = float(np.sum(weights * u))
    return float(annulus_flow_area_m2(r_i, r_o) * np.sum(weights * u * u) / (q * q))


def couette_flow_rate(inner_radius_m: float, outer_radius_m: float,
                      inner_wall_speed_m_s: float) -> float:
    """Flow rate dragged through an annulus by its inner wall moving axially (no pressure drop).

    Parameters
    ----------
    inner_radius_m, outer_radius_m : float
        Radii of the gap in m; the outer wall is at rest.
    inner_wall_speed_m_s : float
        Axial speed U of the inner wall in m/s (sign gives the direction).

    Returns
    -------
    float
        Q_U = pi U [(r_o^2 - r_i^2) / (2 ln(r_o / r_i)) - r_i^2] in m^3/s (BSL 2B.7).
    """
    r_i, r_o = _annulus_radii(inner_radius_m, outer_radius_m)
    return couette_flow_rate_kernel(r_i, r_o, float(inner_wall_speed_m_s))


def couette_flow_rate_kernel(r_i: float, r_o: float, u: float) -> float:
    """Unchecked kernel of :func:`couette_flow_rate` (SI units)."""
    return math.pi * u * ((r_o * r_o - r_i * r_i) / (2.0 * math.log(r_o / r_i)) - r_i * r_i)


def couette_poiseuille_flow_rate(inner_radius_m: float, outer_radius_m: float, length_m: float,
                                 viscosity_Pa_s: float, pressure_drop_Pa: float,
                                 inner_wall_speed_m_s: float) -> float:
    """Flow rate of an annulus with a pressure drop and an axially moving inner wall (exact).

    Parameters
    ----------
    inner_radius_m, outer_radius_m, length_m, viscosity_Pa_s : float
        Geometry in m and viscosity in Pa s.
    pressure_drop_Pa : float
        Pressure drop along the positive flow direction over ``length_m``, in Pa.
    inner_wall_speed_m_s : float
        Inner wall speed in m/s, positive along the flow direction.

    Returns
    -------
    float
        Q in m^3/s.
    """
    conductance = annulus_conductance(inner_radius_m, outer_radius_m, length_m, viscosity_Pa_s)
    return conductance * float(pressure_drop_Pa) + couette_flow_rate(
        inner_radius_m, outer_radius_m, inner_wall_speed_m_s)


def annulus_inner_wall_force(inner_radius_m: float, outer_radius_m: float, length_m: float,
                             viscosity_Pa_s: float, pressure_drop_Pa: float,
                             inner_wall_speed_m_s: float) -> float:
    """Axial viscous force of the fluid on the inner wall of a Couette-Poiseuille annulus.

    From the exact profile u(r) = (G/4 mu)[r_o^2 - r^2 + (r_o^2 - r_i^2) ln(r/r_o)/ln(r_o/r_i)]
    + U ln(r_o/r)/ln(r_o/r_i), the force is F = 2 pi r_i L mu du/dr(r_i).

    Returns
    -------
    float
        Force in N, positive along the flow direction.
    """
    r_i, r_o = _annulus_radii(inner_radius_m, outer_radius_m)
    length = _require_positive("length_m", length_m)
    mu = _require_positive("viscosity_Pa_s", viscosity_Pa_s)
    return annulus_inner_wall_force_kernel(r_i, r_o, length, mu, float(pressure_drop_Pa),
                                           float(inner_wall_speed_m_s))


def annulus_inner_wall_force_kernel(r_i: float, r_o: float, length: float, mu: float,
                                    dp: float, u: float) -> float:
    """Unchecked kernel of :func:`annulus_inner_wall_force` (SI units)."""
    log_ratio = math.log(r_o / r_i)
    pressure_part = 0.25 * (dp / length) * (-2.0 * r_i * r_i + (r_o * r_o - r_i * r_i) / log_ratio)
    return 2.0 * math.pi * length * (pressure_part - mu * u / log_ratio)


def hole_reynolds(flow_rate_m3_s: float, diameter_m: float, density_kg_m3: float,
                  viscosity_Pa_s: float, count: int = 1) -> float:
    """Reynolds number rho V D / mu of one of ``count`` parallel round holes sharing Q."""
    area = disc_area_m2(diameter_m)
    speed = abs(flow_rate_m3_s) / (count * area)
    return density_kg_m3 * speed * diameter_m / viscosity_Pa_s


def annulus_reynolds(flow_rate_m3_s: float, inner_radius_m: float, outer_radius_m: float,
                     density_kg_m3: float, viscosity_Pa_s: float) -> float:
    """Reynolds number rho V D_h / mu of an annulus, D_h = 2 (r_o - r_i)."""
    area = annulus_flow_area_m2(inner_radius_m, outer_radius_m)
    speed = abs(flow_rate_m3_s) / area
    return density_kg_m3 * speed * 2.0 * (outer_radius_m - inner_radius_m) / viscosity_Pa_s


# Beyond laminar: the hole and gap laws over all Reynolds numbers (the physical model's passages).
#
# References
# ----------
# Lichtarowicz, Duggins & Markland (1965), "Discharge coefficients for incompressible
#     non-cavitating flow through long orifices", J. Mech. Eng. Sci. 7(2) 210-219: C_d of a
#     square-edged hole against L/d and the Reynolds number of the ideal jet velocity.
# Dagan, Weinbaum & Pfeffer (1982), J. Fluid Mech. 115, 505: creeping flow through a hole of
#     finite length, dP = mu Q (3 / a^3 + 8 L / (pi a^4)) (Sampson's thin orifice plus Poiseuille).
# Churchill (1977), "Friction-factor equation spans all fluid-flow regimes", Chem. Eng. 84(24) 91:
#     one smooth friction factor for laminar, transitional and turbulent pipe flow.
# Jones & Leung (1981), "An improvement in the calculation of turbulent friction in smooth
#     concentric annuli", J. Fluids Eng. 103, 615: the laminar-equivalent Reynolds number.
# Crane Technical Paper 410: loss coefficients of a square-edged entrance (0.5) and an exit (1.0).

LDM_LENGTH_OVER_DIAMETER_RANGE = (2.0, 10.0)
"""The L/d range its users quote for the correlation (an extrapolation outside it)."""
LDM_UNIT_COEFFICIENT = 0.827          # C_du = 0.827 - 0.0085 L/d
LDM_UNIT_SLOPE = 0.0085
LDM_VISCOUS_COEFFICIENT = 20.0        # 20 (1 + 2.25 L/d) / Re_i
LDM_VISCOUS_LENGTH_FACTOR = 2.25
LDM_DIP_COEFFICIENT = 0.005           # 0.005 (L/d) / (1 + 7.5 [log10(0.00015 Re_i)]^2)
LDM_DIP_WIDTH = 7.5
LDM_DIP_REYNOLDS_SCALE = 0.00015
# Newton on the jet Reynolds number: stop once a step is below this fraction of the root.
JET_REYNOLDS_STEP_TOLERANCE = 1e-12
JET_REYNOLDS_MAX_ITERATIONS = 50
# Hole Reynolds numbers (mean velocity) between which the creeping law hands over to the
# correlation: exactly creeping at and below the first, exactly the correlation at and above
# the second (whose lower end of validity is Re ~ 10).
ORIFICE_BLEND_REYNOLDS = (1.0, 10.0)


def _require_finite(name: str, value: float) -> float:
    """Return ``value`` as float, or raise ParameterError naming ``name`` (NaN, inf)."""
    value = float(value)
    if not math.isfinite(value):
        raise ParameterError(f"{name} must be a finite number, got {value!r}")
    return value


def _require_length_over_diameter(value: float, name: str = "length_over_diameter") -> float:
    """L/d in (0, 0.827 / 0.0085): the correlation's C_du stays positive."""
    ratio = _require_positive(name, value)
    if LDM_UNIT_COEFFICIENT - LDM_UNIT_SLOPE * ratio <= 0.0:
        raise ParameterError(
            f"{name} must be below {LDM_UNIT_COEFFICIENT / LDM_UNIT_SLOPE:.4g} "
            f"(where C_du = 0.827 - 0.0085 L/d vanishes), got {ratio!r}")
    return ratio


def _ldm_constants(ratio: float) -> tuple[float, float]:
    """1/C_du and the viscous coefficient A = 20 (1 + 2.25 L/d) of the correlation (unchecked)."""
    return (1.0 / (LDM_UNIT_COEFFICIENT - LDM_UNIT_SLOPE * ratio),
            LDM_VISCOUS_COEFFICIENT * (1.0 + LDM_VISCOUS_LENGTH_FACTOR * ratio))


def _ldm_dip(jet_reynolds: float, ratio: float) -> tuple[float, float]:
    """The correlation's dip term 0.005 (L/d) / (1 + 7.5 y^2), y = log10(0.00015 Re_i), and its
    derivative with respect to Re_i (unchecked)."""
    y = math.log10(LDM_DIP_REYNOLDS_SCALE * jet_reynolds)
    denominator = 1.0 + LDM_DIP_WIDTH * y * y
    dip = LDM_DIP_COEFFICIENT * ratio / denominator
    return dip, -dip * 2.0 * LDM_DIP_WIDTH * y / (denominator * jet_reynolds * math.log(10.0))


def discharge_coefficient_at_jet_reynolds(jet_reynolds: float,
                                          length_over_diameter: float) -> float:
    """Discharge coefficient of a long square-edged hole, Lichtarowicz et al. (1965), explicit form.

    Parameters
    ----------
    jet_reynolds : float
        Re_i = rho V_i d / mu on the ideal jet velocity V_i = sqrt(2 dP / rho) (the source's
        Reynolds number), dimensionless, positive.
    length_over_diameter : float
        L/d of the hole, dimensionless. The range its users quote for it is 2 <= L/d <= 10 and
        Re ~ 10 to 2e4 (CalculiX's long-orifice element warns above 2e4; some quote 2e5);
        outside that the formula is an extrapolation.

    Returns
    -------
    float
        C_d from 1/C_d = 1/C_du + 20 (1 + 2.25 L/d) / Re_i - 0.005 (L/d) / (1 + 7.5
        [log10(0.00015 Re_i)]^2), C_du = 0.827 - 0.0085 L/d.
    """
    re_i = _require_positive("jet_reynolds", jet_reynolds)
    ratio = _require_length_over_diameter(length_over_diameter)
    inverse_unit, viscous = _ldm_constants(ratio)
    return 1.0 / (inverse_unit + viscous / re_i - _ldm_dip(re_i, ratio)[0])


def jet_reynolds_kernel(reynolds: float, ratio: float) -> tuple[float, float]:
    """Jet Reynolds number Re_i = Re / C_d of the correlation at the mean-velocity Re, and
    dRe_i/dRe (unchecked, Re > 0).

    Newton on F(x) = x - Re/C_du - A Re/x + Re dip(x) = 0 (the correlation times Re, x = Re_i),
    started from its root without the dip term; F' = 1 + A Re/x^2 + Re dip'(x) > 0. The
    derivative follows from F = 0: dx/dRe = (x / Re) / F'(x).
    """
    inverse_unit, viscous = _ldm_constants(ratio)
    b = reynolds * inverse_unit
    x = 0.5 * (b + math.sqrt(b * b + 4.0 * viscous * reynolds))
    for _ in range(JET_REYNOLDS_MAX_ITERATIONS):
        dip, dip_slope = _ldm_dip(x, ratio)
        step = (x - b - viscous * reynolds / x + reynolds * dip) / (
            1.0 + viscous * reynolds / (x * x) + reynolds * dip_slope)
        x -= step
        if abs(step) <= JET_REYNOLDS_STEP_TOLERANCE * x:
            slope = 1.0 + viscous * reynolds / (x * x) + reynolds * _ldm_dip(x, ratio)[1]
            return x, (x / reynolds) / slope
    raise ParameterError(f"discharge coefficient: no convergence at reynolds={reynolds}, "
                         f"length_over_diameter={ratio}")   # (no !r: numba compiles this too)


def discharge_coefficient(reynolds: float, length_over_diameter: float) -> float:
    """Discharge coefficient of a long square-edged hole at its mean-velocity Reynolds number.

    Lichtarowicz, Duggins & Markland (1965) state their correlation at the Reynolds number of
    the ideal jet velocity, Re_i = Re / C_d (:func:`discharge_coefficient_at_jet_reynolds`); here
    it is solved for C_d at the hole's Re = rho V d / mu on the mean velocity V = Q / A
    (:func:`hole_reynolds`), to round-off (Newton, :func:`jet_reynolds_kernel`). At L/d = 2 it
    gives 0.25, 0.55, 0.76, 0.81 at Re = 10, 100, 1e3, 1e4; above Re ~ 1e5 it tends to C_du.

    Parameters
    ----------
    reynolds : float
        Hole Reynolds number on the mean velocity, dimensionless, positive.
    length_over_diameter : float
        L/d, dimensionless (quoted range 2-10, an extrapolation outside).

    Returns
    -------
    float
        C_d = Q / (A sqrt(2 dP / rho)), dimensionless.
    """
    re = _require_positive("reynolds", reynolds)
    ratio = _require_length_over_diameter(length_over_diameter)
    jet_reynolds, _ = jet_reynolds_kernel(re, ratio)
    return re / jet_reynolds


def _smootherstep(t: float) -> tuple[float, float]:
    """w = 6t^5 - 15t^4 + 10t^3 on [0, 1] (0 below, 1 above) and dw/dt: w' = w'' = 0 at both
    ends, so a blend with it keeps two continuous derivatives."""
    if t <= 0.0:
        return 0.0, 0.0
    if t >= 1.0:
        return 1.0, 0.0
    return t * t * t * (10.0 + t * (-15.0 + 6.0 * t)), 30.0 * t * t * (1.0 - t) ** 2


def creeping_hole_coefficient(ratio: float) -> float:
    """c = 12 pi + 64 L/d of the creeping hole, dP = c mu V / (2 d) with V = Q / A, i.e.
    Phi = K Re^2 = c Re for K = dP / (rho V^2 / 2): Sampson's thin orifice 3 mu Q / a^3 (12 pi)
    plus Poiseuille 8 mu L Q / (pi a^4) (64 L/d), a = d / 2."""
    return 12.0 * math.pi + 64.0 * ratio


def orifice_pressure_function(reynolds: float, ratio: float) -> tuple[float, float]:
    """Phi(Re) = K Re^2 of a hole, K = dP / (rho V^2 / 2), and dPhi/dRe (unchecked, Re >= 0).

    Phi = Re_i^2 (the correlation, dP = rho Q^2 / (2 C_d^2 A^2)) for Re >= 10, Phi =
    (12 pi + 64 L/d) Re (creeping) for Re <= 1, and between them (1 - w) Phi_creeping +
    w Phi_correlation with w the smootherstep in log10(Re) over [0, 1].
    """
    creeping = creeping_hole_coefficient(ratio)
    low, high = ORIFICE_BLEND_REYNOLDS
    if reynolds <= low:
        return creeping * reynolds, creeping
    jet_reynolds, jet_slope = jet_reynolds_kernel(reynolds, ratio)
    phi_jet, phi_jet_slope = jet_reynolds * jet_reynolds, 2.0 * jet_reynolds * jet_slope
    if reynolds >= high:
        return phi_jet, phi_jet_slope
    span = math.log10(high / low)
    w, w_t = _smootherstep(math.log10(reynolds / low) / span)
    w_re = w_t / (span * reynolds * math.log(10.0))
    phi_creeping = creeping * reynolds
    return ((1.0 - w) * phi_creeping + w * phi_jet,
            (1.0 - w) * creeping + w * phi_jet_slope + w_re * (phi_jet - phi_creeping))


def law_discharge_coefficient(reynolds: float, length_over_diameter: float) -> float:
    """C_d = Re / sqrt(Phi(Re)) of the orifice law at the hole Reynolds number ``reynolds`` (> 0)
    over all Re: :func:`discharge_coefficient` at Re >= 10, the creeping law's
    sqrt(Re / (12 pi + 64 L/d)) at Re <= 1, the blend between (dimensionless)."""
    re = _require_positive("reynolds", reynolds)
    ratio = _require_length_over_diameter(length_over_diameter)
    return re / math.sqrt(orifice_pressure_function(re, ratio)[0])


def orifice_pressure_drop_kernel(q: float, d: float, length: float, rho: float,
                                 mu: float) -> tuple[float, float]:
    """Unchecked kernel of :func:`orifice_pressure_drop_Pa`: (dP in Pa, d(dP)/dQ in Pa s m^-3).

    With Re = 4 rho |Q| / (pi mu d): dP = sign(Q) mu^2 Phi(Re) / (2 rho d^2) and
    d(dP)/dQ = 2 mu Phi'(Re) / (pi d^3) (:func:`orifice_pressure_function`).
    """
    reynolds = 4.0 * rho * abs(q) / (math.pi * mu * d)
    phi, phi_slope = orifice_pressure_function(reynolds, length / d)
    return (math.copysign(mu * mu * phi / (2.0 * rho * d * d), q),
            2.0 * mu * phi_slope / (math.pi * d**3))


# Newton on the hole Reynolds number inside the blend (1 < Re < 10), bracketed by its ends.
ORIFICE_INVERSE_TOLERANCE = 1e-14
ORIFICE_INVERSE_MAX_ITERATIONS = 60


def _correlation_reynolds(jet_reynolds: float, ratio: float) -> tuple[float, float]:
    """Mean-velocity Re = C_d Re_i of the correlation at the jet Reynolds number Re_i (explicit:
    the source's own form) and dRe/dRe_i (unchecked)."""
    inverse_unit, viscous = _ldm_constants(ratio)
    dip, dip_slope = _ldm_dip(jet_reynolds, ratio)
    inverse_cd = inverse_unit + viscous / jet_reynolds - dip
    slope = (inverse_cd + viscous / jet_reynolds + jet_reynolds * dip_slope) / inverse_cd**2
    return jet_reynolds / inverse_cd, slope


def _blend_reynolds(target: float, ratio: float, ends: tuple[float, float]) -> float:
    """The Re in the blend where Phi(Re) = target (safeguarded Newton; Phi increases). Phi lies
    between the creeping law and the correlation there, so the root lies between the Re at
    which each alone reaches the target (``ends``), within the blend's [1, 10]."""
    low, high = ORIFICE_BLEND_REYNOLDS
    lo, hi = max(min(ends), low), min(max(ends), high)
    re = 0.5 * (lo + hi)
    for _ in range(ORIFICE_INVERSE_MAX_ITERATIONS):
        phi, slope = orifice_pressure_function(re, ratio)
        lo, hi = (re, hi) if phi < target else (lo, re)
        step = (phi - target) / slope
        if abs(step) <= ORIFICE_INVERSE_TOLERANCE * re:
            return re - step
        re = re - step if lo < re - step < hi else 0.5 * (lo + hi)
    raise ParameterError(f"orifice law: no inverse in the blend at Phi={target}, "
                         f"length_over_diameter={ratio}")   # (no !r: numba compiles this too)


def orifice_flow_rate_kernel(dp: float, d: float, length: float, rho: float,
                             mu: float) -> tuple[float, float]:
    """Unchecked inverse of :func:`orifice_pressure_drop_kernel`: the flow Q (m^3/s) of one hole
    at the signed drop ``dp`` (Pa), and dQ/d(dP) (m^3 s^-1 Pa^-1).

    dP fixes Phi = 2 rho d^2 |dP| / mu^2 = Re_i^2, the jet Reynolds number squared, so that
    where the correlation holds (Re >= 10) Re = C_d(Re_i) Re_i is explicit, as the source states
    it; in the creeping range (Re <= 1) Re = Phi / (12 pi + 64 L/d); in the blend between them
    a bracketed Newton (:func:`_blend_reynolds`).
    """
    ratio = length / d
    target = 2.0 * rho * d * d * abs(dp) / (mu * mu)
    creeping = creeping_hole_coefficient(ratio)
    low, high = ORIFICE_BLEND_REYNOLDS
    if target <= creeping * low:
        reynolds, phi_slope = target / creeping, creeping
    else:
        jet = math.sqrt(target)
        reynolds, reynolds_slope = _correlation_reynolds(jet, ratio)
        if reynolds >= high:
            phi_slope = 2.0 * jet / reynolds_slope
        else:
            reynolds = _blend_reynolds(target, ratio, (reynolds, target / creeping))
            phi_slope = orifice_pressure_function(reynolds, ratio)[1]
    return (math.copysign(reynolds * math.pi * mu * d / (4.0 * rho), dp),
            math.pi * d**3 / (2.0 * mu * phi_slope))


def orifice_flow_rate_m3_s(pressure_drop_Pa: float, diameter_m: float, length_m: float,
                           density_kg_m3: float, viscosity_Pa_s: float) -> float:
    """Flow of one round square-edged hole at a given pressure drop: the inverse of
    :func:`orifice_pressure_drop_Pa` (to round-off), signed.

    Parameters
    ----------
    pressure_drop_Pa : float
        dP across the hole in Pa, positive in the passage's nominal direction.
    diameter_m, length_m, density_kg_m3, viscosity_Pa_s : float
        As in :func:`orifice_pressure_drop_Pa`.

    Returns
    -------
    float
        Q in m^3/s with the sign of dP.
    """
    return orifice_flow_rate_kernel(*_checked_hole(
        pressure_drop_Pa, diameter_m, length_m, density_kg_m3, viscosity_Pa_s))[0]


def _checked_hole(flow_rate_m3_s: float, diameter_m: float, length_m: float,
                  density_kg_m3: float, viscosity_Pa_s: float) -> tuple[float, ...]:
    q = _require_finite("flow_rate_m3_s", flow_rate_m3_s)
    d = _require_positive("diameter_m", diameter_m)
    length = _require_positive("length_m", length_m)
    _require_length_over_diameter(length / d, "length_m / diameter_m")
    return (q, d, length, _require_positive("density_kg_m3", density_kg_m3),
            _require_positive("viscosity_Pa_s", viscosity_Pa_s))


def orifice_pressure_drop_Pa(flow_rate_m3_s: float, diameter_m: float, length_m: float,
                             density_kg_m3: float, viscosity_Pa_s: float) -> float:
    """Pressure drop of one round square-edged hole over all Reynolds numbers, signed.

    The orifice law dP = rho Q |Q| / (2 C_d^2 A^2) with the Lichtarowicz et al. (1965) C_d at
    hole Re >= 10 (:func:`discharge_coefficient`); the creeping limit dP = mu Q (3 / a^3 +
    8 L / (pi a^4)) (Dagan, Weinbaum & Pfeffer 1982) at Re <= 1; a smootherstep in log10(Re)
    between them (:func:`orifice_pressure_function`). dP(Q) is odd, strictly increasing and has
    two continuous derivatives. In the blend (1 < Re < 10) it lies between the two laws, which
    differ there by up to 27 % (at Re = 1, the correlation below the creeping law, for L/d 1 to
    28; at Re = 10 by 3 % at L/d = 1 to 16 % at L/d = 10).

    Parameters
    ----------
    flow_rate_m3_s : float
        Q through the hole in m^3/s, positive in the passage's nominal direction.
    diameter_m, length_m : float
        Hole diameter d and length L in m (L/d below 97.3, where C_du vanishes).
    density_kg_m3, viscosity_Pa_s : float
        Oil density rho in kg/m^3 and dynamic viscosity mu in Pa s.

    Returns
    -------
    float
        dP in Pa, with the sign of Q.
    """
    return orifice_pressure_drop_kernel(*_checked_hole(
        flow_rate_m3_s, diameter_m, length_m, density_kg_m3, viscosity_Pa_s))[0]


def orifice_pressure_drop_slope_Pa_s_m3(flow_rate_m3_s: float, diameter_m: float,
                                        length_m: float, density_kg_m3: float,
                                        viscosity_Pa_s: float) -> float:
    """d(dP)/dQ of :func:`orifice_pressure_drop_Pa` in Pa s m^-3 (analytic; positive; at Q = 0
    the creeping slope mu (3 / a^3 + 8 L / (pi a^4)))."""
    return orifice_pressure_drop_kernel(*_checked_hole(
        flow_rate_m3_s, diameter_m, length_m, density_kg_m3, viscosity_Pa_s))[1]


# Churchill (1977), smooth wall: f = 8 [(8/Re)^12 + (A + B)^(-3/2)]^(1/12),
# A = [2.457 ln((Re/7)^0.9)]^16, B = (37530/Re)^16; Darcy friction factor on D_h.
CHURCHILL_LOG_COEFFICIENT = 2.457
CHURCHILL_LOG_EXPONENT = 0.9
CHURCHILL_LOG_REYNOLDS = 7.0
CHURCHILL_TRANSITION_REYNOLDS = 37530.0
# Below this Reynolds number Churchill's correction to 64/Re is below 1e-45 (round-off): the
# laminar law is returned as it is.
CHURCHILL_LAMINAR_REYNOLDS = 100.0
PIPE_LAMINAR_FRICTION_CONSTANT = 64.0
# Minor losses of a gap fed from and discharging into a chamber, on the mean gap velocity
# (Crane Technical Paper 410: square-edged inlet K = 0.5, exit K = 1.0).
GAP_ENTRANCE_LOSS_COEFFICIENT = 0.5
GAP_EXIT_LOSS_COEFFICIENT = 1.0


def churchill_friction_kernel(reynolds: float) -> tuple[float, float]:
    """Churchill's (1977) smooth-wall Darcy friction factor f and d ln f / d ln Re (unchecked,
    Re > 0). Written as f = (64/Re) (1 + g)^(1/12), g = (Re/8)^12 (A + B)^(-3/2), in logarithms
    so that no power overflows."""
    if reynolds <= CHURCHILL_LAMINAR_REYNOLDS:
        return PIPE_LAMINAR_FRICTION_CONSTANT / reynolds, -1.0
    log_re = math.log(reynolds)
    a = CHURCHILL_LOG_COEFFICIENT * CHURCHILL_LOG_EXPONENT * (log_re
                                                               - math.log(CHURCHILL_LOG_REYNOLDS))
    log_a16 = 16.0 * math.log(a)
    log_b16 = 16.0 * (math.log(CHURCHILL_TRANSITION_REYNOLDS) - log_re)
    log_ab = max(log_a16, log_b16) + math.log1p(math.exp(-abs(log_a16 - log_b16)))
    log_g = 12.0 * (log_re - math.log(8.0)) - 1.5 * log_ab
    weight_a = math.exp(log_a16 - log_ab)
    dlog_ab = 16.0 * (weight_a * CHURCHILL_LOG_COEFFICIENT * CHURCHILL_LOG_EXPONENT / a
                      - (1.0 - weight_a))
    log_one_plus_g = max(log_g, 0.0) + math.log1p(math.exp(-abs(log_g)))
    share_g = 1.0 / (1.0 + math.exp(-log_g))
    f = math.exp(math.log(PIPE_LAMINAR_FRICTION_CONSTANT) - log_re + log_one_plus_g / 12.0)
    return f, -1.0 + share_g * (12.0 - 1.5 * dlog_ab) / 12.0


def churchill_friction_factor(reynolds: float) -> float:
    """Darcy friction factor of a smooth pipe over all regimes, Churchill (1977).

    Parameters
    ----------
    reynolds : float
        Reynolds number on the (hydraulic) diameter, dimensionless, positive.

    Returns
    -------
    float
        f = 8 [(8/Re)^12 + (A + B)^(-3/2)]^(1/12), A = [2.457 ln((Re/7)^0.9)]^16,
        B = (37530/Re)^16 (smooth wall): 64/Re in laminar flow, the smooth-pipe turbulent law
        above Re ~ 4000, a smooth rise between (dP = f (L/D) rho V^2 / 2).
    """
    return churchill_friction_kernel(_require_positive("reynolds", reynolds))[0]


def annulus_laminar_friction_constant(inner_radius_m: float, outer_radius_m: float) -> float:
    """(f Re)_laminar of the exact concentric annulus on D_h = 2 (r_o - r_i), dimensionless.

    From dP = Q / G (:func:`annulus_conductance`): f Re = 2 D_h^2 A / (L mu G); 96 for a thin gap
    (plane Poiseuille), towards 64 as the core vanishes.
    """
    r_i, r_o = _annulus_radii(inner_radius_m, outer_radius_m)
    return annulus_laminar_friction_constant_kernel(r_i, r_o)


def annulus_laminar_friction_constant_kernel(r_i: float, r_o: float) -> float:
    """Unchecked kernel of :func:`annulus_laminar_friction_constant`."""
    d_h = 2.0 * (r_o - r_i)
    return (2.0 * d_h * d_h * annulus_flow_area_m2(r_i, r_o)
            / annulus_conductance_kernel(r_i, r_o, 1.0, 1.0))


def gap_friction_kernel(q: float, r_i: float, r_o: float, length: float, rho: float,
                        mu: float) -> tuple[float, float]:
    """Wall-friction pressure drop of a concentric annulus at the pressure-driven flow q >= 0,
    and its derivative (Pa, Pa s m^-3; unchecked).

    Churchill's friction factor at the laminar-equivalent Reynolds number Re* = Re 64 /
    (f Re)_laminar (Jones & Leung 1981), Re = rho V D_h / mu: exactly the laminar annulus q / G
    while Re* <= 100, the smooth-pipe turbulent law at Re* in turbulent flow.
    """
    conductance = annulus_conductance_kernel(r_i, r_o, length, mu)
    area = annulus_flow_area_m2(r_i, r_o)
    d_h = 2.0 * (r_o - r_i)
    equivalent = (rho * q * d_h / (area * mu) * PIPE_LAMINAR_FRICTION_CONSTANT
                  / annulus_laminar_friction_constant_kernel(r_i, r_o))
    if equivalent <= CHURCHILL_LAMINAR_REYNOLDS:
        return q / conductance, 1.0 / conductance
    f, log_slope = churchill_friction_kernel(equivalent)
    drop = f * length / d_h * rho * q * q / (2.0 * area * area)
    return drop, drop / q * (2.0 + log_slope)


def annulus_friction_drop_kernel(q: float, r_i: float, r_o: float, length: float, rho: float,
                                 mu: float, u: float = 0.0) -> tuple[float, float]:
    """The wall-friction part sign(Q_p) dP_f(|Q_p|) of :func:`annulus_pressure_drop_Pa` and its
    derivative with respect to Q (Pa, Pa s m^-3; unchecked): the drop along the gap that drives
    its profile (the minor losses sit at its ends)."""
    pressure_driven = q - couette_flow_rate_kernel(r_i, r_o, u)
    friction, friction_slope = gap_friction_kernel(abs(pressure_driven), r_i, r_o, length,
                                                   rho, mu)
    return math.copysign(friction, pressure_driven), friction_slope


def annulus_pressure_drop_parts_kernel(q: float, r_i: float, r_o: float, length: float,
                                       rho: float, mu: float, u: float = 0.0
                                       ) -> tuple[float, float, float]:
    """(dP, d(dP)/dQ, the friction part of dP) of :func:`annulus_pressure_drop_Pa` (Pa,
    Pa s m^-3, Pa; unchecked): friction plus the entrance and exit losses."""
    friction, friction_slope = annulus_friction_drop_kernel(q, r_i, r_o, length, rho, mu, u)
    area = annulus_flow_area_m2(r_i, r_o)
    minor = (GAP_ENTRANCE_LOSS_COEFFICIENT + GAP_EXIT_LOSS_COEFFICIENT) * rho / (area * area)
    return friction + 0.5 * minor * q * abs(q), friction_slope + minor * abs(q), friction


def annulus_pressure_drop_kernel(q: float, r_i: float, r_o: float, length: float, rho: float,
                                 mu: float, u: float = 0.0) -> tuple[float, float]:
    """Unchecked kernel of :func:`annulus_pressure_drop_Pa`: (dP in Pa, d(dP)/dQ in Pa s m^-3)."""
    return annulus_pressure_drop_parts_kernel(q, r_i, r_o, length, rho, mu, u)[:2]


def _checked_annulus(flow_rate_m3_s: float, inner_radius_m: float, outer_radius_m: float,
                     length_m: float, density_kg_m3: float, viscosity_Pa_s: float,
                     inner_wall_speed_m_s: float) -> tuple[float, ...]:
    q = _require_finite("flow_rate_m3_s", flow_rate_m3_s)
    r_i, r_o = _annulus_radii(inner_radius_m, outer_radius_m)
    return (q, r_i, r_o, _require_positive("length_m", length_m),
            _require_positive("density_kg_m3", density_kg_m3),
            _require_positive("viscosity_Pa_s", viscosity_Pa_s),
            _require_finite("inner_wall_speed_m_s", inner_wall_speed_m_s))


def annulus_pressure_drop_Pa(flow_rate_m3_s: float, inner_radius_m: float,
                             outer_radius_m: float, length_m: float, density_kg_m3: float,
                             viscosity_Pa_s: float, inner_wall_speed_m_s: float = 0.0) -> float:
    """Pressure drop of a concentric annular gap with a moving inner wall over all Reynolds numbers.

    dP = sign(Q_p) dP_f(|Q_p|) + (K_in + K_out) rho Q |Q| / (2 A^2), Q_p = Q - Q_U: the wall
    friction acts on the pressure-driven flow Q_p, the flow beyond the Couette flow Q_U dragged
    by the inner wall (:func:`couette_flow_rate`). dP_f is today's exact laminar annulus Q_p / G
    (BSL sec. 2.4, 2B.7) at low Reynolds number, joined smoothly to turbulent gap friction by
    Churchill's (1977) all-regime friction factor at the laminar-equivalent Reynolds number
    Re* = Re 64 / (f Re)_laminar of Jones & Leung (1981) (:func:`gap_friction_kernel`). K_in = 0.5
    (square-edged inlet) and K_out = 1.0 (exit into a chamber), Crane TP-410. dP(Q) is strictly
    increasing with a continuous derivative.

    Superposing the dragged flow is exact in laminar flow and an approximation in turbulent flow;
    the transitional range (Re* ~ 2000-4000, Churchill's for pipes) is the least certain part.

    Parameters
    ----------
    flow_rate_m3_s : float
        Q through the gap in m^3/s, positive along the passage's nominal direction.
    inner_radius_m, outer_radius_m, length_m : float
        Radii r_i < r_o and length L of the gap in m.
    density_kg_m3, viscosity_Pa_s : float
        Oil density in kg/m^3 and dynamic viscosity in Pa s.
    inner_wall_speed_m_s : float
        Axial speed of the inner wall in m/s, positive along the flow direction.

    Returns
    -------
    float
        dP in Pa along the nominal direction.
    """
    return annulus_pressure_drop_kernel(*_checked_annulus(
        flow_rate_m3_s, inner_radius_m, outer_radius_m, length_m, density_kg_m3,
        viscosity_Pa_s, inner_wall_speed_m_s))[0]


def annulus_pressure_drop_slope_Pa_s_m3(flow_rate_m3_s: float, inner_radius_m: float,
                                        outer_radius_m: float, length_m: float,
                                        density_kg_m3: float, viscosity_Pa_s: float,
                                        inner_wall_speed_m_s: float = 0.0) -> float:
    """d(dP)/dQ of :func:`annulus_pressure_drop_Pa` in Pa s m^-3 (analytic, positive)."""
    return annulus_pressure_drop_kernel(*_checked_annulus(
        flow_rate_m3_s, inner_radius_m, outer_radius_m, length_m, density_kg_m3,
        viscosity_Pa_s, inner_wall_speed_m_s))[1]


# The gap between chambers of the bore's own diameter: area-ratio minor losses.
#
# Rennels & Hudson (2012), "Pipe Flow: A Practical and Comprehensive Guide", Wiley, ch. 13: the
# loss coefficient of a square-edged orifice of diameter d0 and thickness t between an upstream
# pipe d1 and a downstream pipe d2, on the orifice's velocity head (eq. 13.13, thick-edged; with
# t = 0 the thin orifice of eq. 13.5), beta = d0/d1:
#   lambda = 1 + 0.622 (1 - 0.215 beta^2 - 0.785 beta^5)       (jet contraction ratio, 1 / C_c)
#   K = 0.0696 (1 - beta^5) lambda^2 + C_th (lambda - e)^2 + (1 - C_th) [(lambda - 1)^2 + (1 - e)^2]
#   C_th = [1 - 0.5 (t / 1.4 d0)^2.5 - 0.5 (t / 1.4 d0)^3]^4.5, e = (d0/d2)^2, for t/d0 <= 1.4;
#   beyond it K = 0.0696 (1 - beta^5) lambda^2 + (lambda - 1)^2 + (1 - e)^2 + f (t/d0 - 1.4).
# C_th = 1 (thin): the jet leaves the orifice contracted and expands from its vena contracta;
# C_th = 0 (t/d0 >= 1.4): it has reattached, the contraction's loss plus Borda-Carnot's (1 - e)^2.
RH_CONTRACTION_COEFFICIENT = 0.622
RH_CONTRACTION_BETA2 = 0.215
RH_CONTRACTION_BETA5 = 0.785
RH_INLET_MIXING_COEFFICIENT = 0.0696
RH_REATTACHED_LENGTH_OVER_DIAMETER = 1.4
"""t/d0 from which the jet has reattached (C_th = 0); the source's friction acts beyond it."""


def rennels_hudson_orifice_loss_kernel(upstream_area_ratio: float, downstream_area_ratio: float,
                                       length_over_diameter: float) -> float:
    """Unchecked kernel of :func:`rennels_hudson_orifice_loss_coefficient`."""
    b2, e = upstream_area_ratio, downstream_area_ratio
    b5 = b2 * b2 * math.sqrt(b2)
    contraction = 1.0 + RH_CONTRACTION_COEFFICIENT * (1.0 - RH_CONTRACTION_BETA2 * b2
                                                      - RH_CONTRACTION_BETA5 * b5)
    mixing = RH_INLET_MIXING_COEFFICIENT * (1.0 - b5) * contraction * contraction
    reattached = (contraction - 1.0) ** 2 + (1.0 - e) ** 2
    x = length_over_diameter / RH_REATTACHED_LENGTH_OVER_DIAMETER
    if x >= 1.0:
        return mixing + reattached
    thin = (1.0 - 0.5 * x ** 2.5 - 0.5 * x ** 3) ** 4.5
    return mixing + thin * (contraction - e) ** 2 + (1.0 - thin) * reattached


def rennels_hudson_orifice_loss_coefficient(upstream_area_ratio: float,
                                            downstream_area_ratio: float,
                                            length_over_diameter: float) -> float:
    """Loss coefficient of a square-edged orifice between two pipes, Rennels & Hudson (2012).

    Parameters
    ----------
    upstream_area_ratio : float
        beta^2 = (d0/d1)^2, the orifice's area over the upstream pipe's, in (0, 1].
    downstream_area_ratio : float
        (d0/d2)^2, the orifice's area over the downstream pipe's, in (0, 1].
    length_over_diameter : float
        t/d0, the orifice's thickness over its (hydraulic) diameter, >= 0.

    Returns
    -------
    float
        K on the orifice's velocity head, dP = K rho V0^2 / 2 (eq. 13.13; module comment above
        :data:`RH_CONTRACTION_COEFFICIENT`), without the wall friction beyond
        t/d0 = RH_REATTACHED_LENGTH_OVER_DIAMETER (the caller adds it). For turbulent flow.
    """
    for name, value in (("upstream_area_ratio", upstream_area_ratio),
                        ("downstream_area_ratio", downstream_area_ratio)):
        if not 0.0 < _require_finite(name, value) <= 1.0:
            raise ParameterError(f"{name} must lie in (0, 1], got {value!r}")
    ratio = _require_finite("length_over_diameter", length_over_diameter)
    if ratio < 0.0:
        raise ParameterError(f"length_over_diameter must be >= 0, got {length_over_diameter!r}")
    return rennels_hudson_orifice_loss_kernel(float(upstream_area_ratio),
                                              float(downstream_area_ratio), ratio)


def annulus_bore_area_ratio(r_i: float, r_o: float) -> float:
    """Gap area over the area of a chamber spanning the bore r_o, (r_o^2 - r_i^2) / r_o^2."""
    return annulus_flow_area_m2(r_i, r_o) / (math.pi * r_o * r_o)


def annulus_bore_pressure_drop_parts_kernel(q: float, r_i: float, r_o: float, length: float,
                                            rho: float, mu: float, u: float = 0.0
                                            ) -> tuple[float, float, float]:
    """(dP, d(dP)/dQ, the friction part of dP) of :func:`annulus_bore_pressure_drop_Pa` (Pa,
    Pa s m^-3, Pa; unchecked)."""
    friction, friction_slope = annulus_friction_drop_kernel(q, r_i, r_o, length, rho, mu, u)
    s = annulus_bore_area_ratio(r_i, r_o)
    area = annulus_flow_area_m2(r_i, r_o)
    minor = (rennels_hudson_orifice_loss_kernel(s, s, length / (2.0 * (r_o - r_i)))
             * rho / (area * area))
    return friction + 0.5 * minor * q * abs(q), friction_slope + minor * abs(q), friction


def annulus_bore_pressure_drop_Pa(flow_rate_m3_s: float, inner_radius_m: float,
                                  outer_radius_m: float, length_m: float, density_kg_m3: float,
                                  viscosity_Pa_s: float, inner_wall_speed_m_s: float = 0.0
                                  ) -> float:
    """Pressure drop of the annular gap between chambers that span its bore (area-ratio losses).

    The gap law of :func:`annulus_pressure_drop_Pa` with its minor losses K_in + K_out = 1.5 (a
    gap between chambers much larger than it) replaced by those of a square-edged orifice of the
    gap's hydraulic diameter D_h = 2 (r_o - r_i) and length L in a straight pipe of the bore's
    area (Rennels & Hudson 2012, eq. 13.13, :func:`rennels_hudson_orifice_loss_coefficient`, both
    area ratios s = (r_o^2 - r_i^2) / r_o^2): the contraction into the gap, the jet's expansion
    from its vena contracta while it has not reattached (L/D_h < 1.4) and Borda-Carnot's
    (1 - s)^2 once it has. The wall friction is the default law's (laminar to turbulent, with the
    Couette drag) over the whole length, as Idelchik's Handbook of Hydraulic Resistance adds
    lambda l / D_h to a thick orifice's coefficient: the source's own split (friction only
    beyond 1.4 D_h) would leave a short gap without a viscous term at low Re, where the
    turbulent coefficient does not hold anyway; it counts the friction of the first 1.4 D_h
    twice, at most 1.4 f of the gap's head (about 0.05 in turbulent flow). dP(Q) is strictly
    increasing with a continuous derivative, as the default law. In the limit s -> 0 of a long
    gap the minor losses are 1.570 (the source's 0.183 + 0.387 + 1) against the default 1.5.

    Parameters and return as :func:`annulus_pressure_drop_Pa` (SI units; dP in Pa).
    """
    return annulus_bore_pressure_drop_parts_kernel(*_checked_annulus(
        flow_rate_m3_s, inner_radius_m, outer_radius_m, length_m, density_kg_m3,
        viscosity_Pa_s, inner_wall_speed_m_s))[0]
