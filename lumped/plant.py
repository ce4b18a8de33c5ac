"""The plant: the constants of one buffer configuration (masses, areas, conductances, the gas,
the annular chamber's taper) precomputed for a fast right-hand side, and the oil inertance
of the passage groups.

Optional oil inertia (a calibration's inertance factors, default off), one group at a time:

* P2 -> Pn (inner-cylinder holes): I dQ_in/dt = I A_eff x'' on P2 - Pn, with
  I = rho / sum(n A / (c L)) over its holes. Since Q_in = A_eff v, it is an added mass
  m_a = I A_eff^2 on the body.
* Pn -> P1 (spool holes in parallel with the annulus): the two R-I branches in their
  slow-change limit, I_n1(x, x_h) = (R_a^2 I_s + R_s^2 I_a) / (R_s + R_a)^2, on the flow
  D = A_eff v - A_s v_h that the spool's motion leaves to them (the Couette part is left
  quasi-steady). It depends on the stroke (taper) and the spool travel (annulus length)
  (:mod:`lumped.dynamics` applies its inertial pressure).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum

from lumped.calibration import Calibration, require_whole_inertance_group
from lumped.chambers import OilChambers
from lumped.discharge import friction_correction, hole_correction
from lumped.errors import GeometryError, ParameterError
from lumped.gas_spring import RealGasCharge, real_gas_charge
from lumped.oil import ATMOSPHERIC_PRESSURE_Pa
from lumped.parameters import BufferParameters
from lumped.passages import (INERTANCE_PASSAGES, SPOOL_INERTANCE_PASSAGES,
                             annulus_conductance_kernel, annulus_inertance_kernel, disc_area_m2,
                             hagen_poiseuille_kernel, parallel_inertance, slow_change_inertance,
                             tube_inertance_kernel)
from lumped.split import HoleSet, SplitMemory
from lumped.taper import BoreProfile, spline_profile

DAMPERS = ("variable", "fixed")
INERTANCE_SLOPE_STEP_M = 1.0e-8   # central-difference step in bore radius and length, m

# The physical model's states beyond [x, v, x_h, v_h, e_diss], by name (also history columns).
GAS_TEMPERATURE = "gas_temperature_K"
HEAT_TO_WALL = "heat_to_wall_J"
CHAMBER_LOWER = "chamber_lower_Pa"
CHAMBER_INNER = "chamber_inner_Pa"
GAS_VOLUME = "gas_volume_m3"
REAL_GAS_STATES = (GAS_TEMPERATURE, HEAT_TO_WALL)
COMPRESSIBLE_OIL_STATES = (CHAMBER_LOWER, CHAMBER_INNER, GAS_VOLUME)


@dataclass(frozen=True)
class OrificePassages:
    """Every hole of the buffer as a set of identical holes for the orifice law."""
    inner_holes: HoleSet
    flow_hole: HoleSet
    spool_holes: HoleSet
    one_way_valve: HoleSet


@dataclass(frozen=True, slots=True)
class PhysicalState:
    """The physical model's extra states at one instant, by name (NaN where a state is not
    part of the plant: the polytrope has no temperature, rigid oil no chamber pressures)."""
    gas_temperature_K: float = math.nan
    heat_to_wall_J: float = 0.0
    chamber_lower_Pa: float = math.nan
    chamber_inner_Pa: float = math.nan
    gas_volume_m3: float = math.nan


@dataclass(frozen=True)
class Plant:
    """Plain-float constants of the equations, precomputed for a fast right-hand side (SI)."""
    mass_body_kg: float
    mass_spool_kg: float
    gravity_m_s2: float
    area_m2: float
    p0_Pa: float
    polytropic_index: float
    column_m: float
    g_inner_m3_s_Pa: float
    g_damping_holes_m3_s_Pa: float
    damping_hole_diameter_m: float
    damping_hole_count: int
    flow_hole_diameter_m: float
    flow_hole_count: int
    spool_hole_diameter_m: float
    spool_hole_count: int
    valve_hole_diameter_m: float
    valve_hole_count: int
    r2_inner_Pa_s2_m6: float
    g_spool_m3_s_Pa: float
    g_valve_m3_s_Pa: float
    annulus_factor: float
    spool_area_m2: float
    guide_radius_m: float
    bore_large_m: float
    bore_small_m: float
    taper_m: float
    annulus_l0_m: float
    spring_N_m: float
    preload_m: float
    spool_travel_m: float
    viscosity_Pa_s: float
    density_kg_m3: float
    stroke_end_m: float
    inertance_inner_kg_m4: float = 0.0
    inertance_spool_holes_kg_m4: float = 0.0
    annulus_inertance_factor: float = 0.0
    orifice: OrificePassages | None = None
    annulus_friction_correction: object = None   # lumped.discharge.friction_correction
    annulus_bore_losses: bool = False
    """[passages] annulus_minor_losses = "bore_area_ratio": the annulus by
    lumped.passages.annulus_bore_pressure_drop_Pa (the Python engine only)."""
    real_gas: RealGasCharge | None = None
    oil_chambers: OilChambers | None = None
    bore_profile: BoreProfile | None = None
    """The variable damper's spline taper ([annulus] taper_profile = "spline"); None: the
    linear taper bore_large_m -> bore_small_m over taper_m (the paper's), or the fixed damper."""
    split_memory: SplitMemory = field(default_factory=SplitMemory, compare=False, repr=False)

    @property
    def gas_volume0_m3(self) -> float:
        return self.area_m2 * self.column_m

    @property
    def is_physical(self) -> bool:
        """Whether any option of the physical model is on (else the paper's equations)."""
        return not (self.orifice is None and self.real_gas is None and self.oil_chambers is None)

    @property
    def extra_state_names(self) -> tuple[str, ...]:
        """The states after [x, v, x_h, v_h, e_diss], in the integrator's order."""
        return ((REAL_GAS_STATES if self.real_gas else ())
                + (COMPRESSIBLE_OIL_STATES if self.oil_chambers else ()))

    def read_extra(self, extra) -> PhysicalState:
        """The extra states (in :attr:`extra_state_names` order) as a named record."""
        return PhysicalState(**{name: float(value)
                                for name, value in zip(self.extra_state_names, extra)})

    def initial_extra(self) -> tuple[float, ...]:
        """The extra states at touchdown: the gas at the wall's temperature with no heat given,
        every chamber at the gas preload P0 and the gas at its volume A_eff l_a0."""
        start = {GAS_TEMPERATURE: self.real_gas.wall_temperature_K if self.real_gas else None,
                 HEAT_TO_WALL: 0.0, CHAMBER_LOWER: self.p0_Pa, CHAMBER_INNER: self.p0_Pa,
                 GAS_VOLUME: self.gas_volume0_m3}
        return tuple(start[name] for name in self.extra_state_names)

    @property
    def added_mass_kg(self) -> float:
        """m_a = I A_eff^2: the P2 -> Pn group's oil inertia seen by the body (0 when off)."""
        return self.inertance_inner_kg_m4 * self.area_m2 * self.area_m2


def min_landing_mass_kg(buffer: BufferParameters) -> float:
    """Vehicle mass m_r in kg whose weight, with the inner cylinder and the spool, equals the gas
    preload P0 A_eff: a lighter vehicle would not compress the buffer at rest."""
    v = buffer.vehicle
    return (buffer.gas.initial_pressure_Pa * buffer.cylinders.effective_area_m2
            / v.gravity_m_s2 - v.inner_cylinder_mass_kg - v.spool_mass_kg)


def build_plant(buffer: BufferParameters, mass_kg: float | None = None, damper: str = "variable",
                fixed_diameter_m: float | None = None,
                calibration: Calibration | None = None) -> Plant:
    """Precompute the constants of the equations for one configuration.

    Parameters
    ----------
    buffer : BufferParameters
        Validated parameters.
    mass_kg : float, optional
        Landing mass m_r in kg (default: the data file's vehicle mass).
    damper : {"variable", "fixed"}
        Variable: the annular chamber tapers from d_7 to d_6 along the stroke ([annulus]
        taper_profile: linearly, or through the spline's knots). Fixed: a constant chamber
        diameter, ``fixed_diameter_m`` or the first of Table 2's.
    calibration : Calibration, optional
        Resistance factors from flow2d (default: pure Hagen-Poiseuille).
    """
    if damper not in DAMPERS:
        raise ParameterError(f"damper must be one of {DAMPERS}, got {damper!r}")
    mass = buffer.vehicle.vehicle_mass_kg if mass_kg is None else float(mass_kg)
    if not math.isfinite(mass) or mass <= 0.0:
        raise ParameterError(f"mass must be positive, got {mass_kg!r}")
    lightest = min_landing_mass_kg(buffer)
    if not mass > lightest:
        raise ParameterError(
            f"mass: m_r = {mass:g} kg is not above {lightest:.0f} kg, whose weight with the "
            f"inner cylinder and spool equals the gas preload P0 A_eff ({buffer.path}: [gas] "
            "initial_pressure_Pa x [cylinders] effective_area_m2): the buffer would not "
            "compress at rest, and the model has no top stop")
    calibration = calibration or Calibration()
    require_whole_inertance_group(name for name, _ in calibration.inertance_factors)
    oil, ann = buffer.oil, buffer.annulus
    large, small = ann.chamber_large_diameter_m, ann.chamber_small_diameter_m
    profile = (spline_profile(ann.taper_knot_stroke_m, ann.taper_knot_diameter_m)
               if damper == "variable" and ann.taper_profile == "spline" else None)
    if damper == "fixed":
        large = small = (ann.fixed_chamber_diameters_m[0] if fixed_diameter_m is None
                         else float(fixed_diameter_m))
        if not large > ann.spool_guide_diameter_m:
            raise GeometryError(f"fixed chamber diameter {large} m is not larger than the spool "
                                f"guide ({ann.spool_guide_diameter_m} m)")
    return Plant(
        mass_body_kg=mass + buffer.vehicle.inner_cylinder_mass_kg,
        mass_spool_kg=buffer.vehicle.spool_mass_kg,
        gravity_m_s2=buffer.vehicle.gravity_m_s2,
        area_m2=buffer.cylinders.effective_area_m2,
        p0_Pa=buffer.gas.initial_pressure_Pa,
        polytropic_index=buffer.gas.polytropic_index,
        column_m=buffer.gas.column_length_m,
        g_inner_m3_s_Pa=_inner_conductance(buffer, calibration),
        g_damping_holes_m3_s_Pa=_hole_conductance(buffer.inner_holes, oil.viscosity_Pa_s,
                                                  calibration.factor("inner_holes")),
        damping_hole_diameter_m=buffer.inner_holes.diameter_m,
        damping_hole_count=buffer.inner_holes.count,
        flow_hole_diameter_m=buffer.flow_hole.diameter_m,
        flow_hole_count=buffer.flow_hole.count,
        spool_hole_diameter_m=buffer.spool_holes.diameter_m,
        spool_hole_count=buffer.spool_holes.count,
        valve_hole_diameter_m=buffer.one_way_valve.diameter_m,
        valve_hole_count=buffer.one_way_valve.count,
        r2_inner_Pa_s2_m6=calibration.inner_holes_quadratic_Pa_s2_m6,
        g_spool_m3_s_Pa=_hole_conductance(buffer.spool_holes, oil.viscosity_Pa_s,
                                          calibration.factor("spool_holes")),
        g_valve_m3_s_Pa=_hole_conductance(buffer.one_way_valve, oil.viscosity_Pa_s,
                                          calibration.factor("one_way_valve")),
        annulus_factor=calibration.factor("annulus"),
        spool_area_m2=disc_area_m2(buffer.spool.upper_end_diameter_m),
        guide_radius_m=ann.spool_guide_diameter_m / 2.0,
        bore_large_m=large / 2.0,
        bore_small_m=small / 2.0,
        taper_m=ann.taper_length_m,
        annulus_l0_m=ann.initial_length_m,
        spring_N_m=buffer.spool.spring_stiffness_N_m,
        preload_m=buffer.spool.spring_preload_m,
        spool_travel_m=buffer.spool.travel_max_m,
        viscosity_Pa_s=oil.viscosity_Pa_s,
        density_kg_m3=oil.density_kg_m3,
        stroke_end_m=buffer.cylinders.stroke_end_m,
        inertance_inner_kg_m4=inner_inertance(buffer, calibration),
        bore_profile=profile,
        **_spool_group_inertance_constants(buffer, calibration),
        **_physical_options(buffer, calibration),
    )


def _physical_options(buffer: BufferParameters, calibration: Calibration) -> dict:
    """Plant fields of the physical model's options (none for the paper's model).

    Raises
    ------
    ParameterError
        A calibration with a physical option: its factors scale the laminar laws of rigid oil.
    """
    if calibration.discharge_tables and buffer.passages.law != "orifice":
        raise ParameterError(f"{buffer.path}: a calibration's [discharge.<passage>] tables "
                             "calibrate the orifice law; they need [passages] law = 'orifice'")
    if buffer.is_paper_model:
        return {}
    if calibration.is_laminar:
        raise ParameterError(f"{buffer.path}: a calibration's factors and inertances belong to "
                             "the paper's laminar model of rigid oil; [passages] law, [oil] "
                             "bulk_modulus_Pa and [gas] model = 'real' take none (the physical "
                             "model's calibration: hpbuffer calibrate --model physical)")
    options = {}
    if buffer.passages.law == "orifice":
        length = buffer.inner_holes.length_m
        options["orifice"] = OrificePassages(
            *(_hole_set(getattr(buffer, name), calibration, name,
                        length if name == "flow_hole" else None)
              for name in ("inner_holes", "flow_hole", "spool_holes", "one_way_valve")))
        table = calibration.table("annulus")
        options["annulus_friction_correction"] = (None if table is None
                                                  else friction_correction(table))
        if buffer.passages.annulus_minor_losses == "bore_area_ratio":
            if table is not None:
                raise ParameterError(
                    f"{buffer.path}: a calibration's [discharge.annulus] table corrects the gap "
                    "law of large chambers; [passages] annulus_minor_losses = "
                    "'bore_area_ratio' takes none")
            options["annulus_bore_losses"] = True
    gas = buffer.gas
    volume = buffer.cylinders.effective_area_m2 * gas.column_length_m
    if gas.model == "real":
        options["real_gas"] = real_gas_charge(volume, gas.initial_pressure_Pa,
                                              gas.wall_temperature_K,
                                              gas.thermal_time_constant_s, buffer.path)
    if buffer.oil.bulk_modulus_Pa is not None:
        chambers = buffer.chambers
        options["oil_chambers"] = OilChambers(
            buffer.oil.bulk_modulus_Pa, buffer.oil.air_fraction, ATMOSPHERIC_PRESSURE_Pa,
            buffer.oil.density_kg_m3, chambers.lower_volume_m3, chambers.inner_volume_m3,
            chambers.upper_oil_volume_m3 + volume, gas.initial_pressure_Pa)
    return options


def _hole_set(holes, calibration: Calibration, name: str,
              length_m: float | None = None) -> HoleSet:
    """The hole set of the data file's section ``name`` (``holes``; the flow hole takes l_5,
    ``length_m``), with the C_d correction of the calibration's table of it, if any."""
    length = holes.length_m if length_m is None else length_m
    table = calibration.table(name)
    correction = None if table is None else hole_correction(table, length / holes.diameter_m)
    return HoleSet(holes.diameter_m, length, holes.count, correction)


def inner_inertance(buffer: BufferParameters, calibration: Calibration) -> float:
    """Inertance I of the P2 -> Pn group (damping holes and flow hole, both of length l_5, in
    parallel), in Pa s^2 m^-3; 0 without inertance factors.

    Raises
    ------
    ParameterError
        Only some of the group's passages have a factor.
    """
    factors = [calibration.inertance_factor(n) for n in INERTANCE_PASSAGES]
    if all(c is None for c in factors):
        return 0.0
    rho, length = buffer.oil.density_kg_m3, buffer.inner_holes.length_m
    holes = (buffer.inner_holes, buffer.flow_hole)
    return parallel_inertance(*(tube_inertance_kernel(h.diameter_m, length, rho, h.count, c)
                                for h, c in zip(holes, factors)))


def _spool_group_inertance_constants(buffer: BufferParameters, calibration: Calibration) -> dict:
    """Plant fields of the Pn -> P1 group's inertance: the spool holes' I_s = c rho l_3 / (n A)
    (Pa s^2 m^-3) and the annulus' factor c_a (its I_a = c_a rho L / A_ann follows the state);
    zeros when off."""
    factors = [calibration.inertance_factor(n) for n in SPOOL_INERTANCE_PASSAGES]
    if all(c is None for c in factors):
        return {}
    holes = buffer.spool_holes
    return {"inertance_spool_holes_kg_m4": tube_inertance_kernel(
                holes.diameter_m, holes.length_m, buffer.oil.density_kg_m3, holes.count,
                factors[0]),
            "annulus_inertance_factor": factors[1]}


def _hole_conductance(holes, viscosity, factor=1.0, length_m=None):
    length = holes.length_m if length_m is None else length_m
    return 1.0 / (factor * hagen_poiseuille_kernel(holes.diameter_m, length, viscosity,
                                                   holes.count))


def _inner_conductance(buffer, calibration):
    """Q3 and Q21 in parallel; the flow hole has the damping holes' length l_5 (eq. 10)."""
    mu = buffer.oil.viscosity_Pa_s
    damping = _hole_conductance(buffer.inner_holes, mu, calibration.factor("inner_holes"))
    flow = 1.0 / (calibration.factor("flow_hole") * hagen_poiseuille_kernel(
        buffer.flow_hole.diameter_m, buffer.inner_holes.length_m, mu, buffer.flow_hole.count))
    return damping + flow


def bore_radius(plant: Plant, x: float) -> float:
    """Radius of the annular chamber at stroke x (m): linear taper d_7 -> d_6 over taper_m,
    or the spline of :attr:`Plant.bore_profile`, in m."""
    if plant.bore_profile is not None:
        return plant.bore_profile.radius_m(x)
    s = min(max(x / plant.taper_m, 0.0), 1.0)
    return plant.bore_large_m + (plant.bore_small_m - plant.bore_large_m) * s


@dataclass(frozen=True)
class SpoolGroupBranches:
    """The Pn -> P1 group's two parallel R-I branches at one bore radius and annulus length:
    the spool holes (R_s, I_s) and the annulus' pressure-driven flow (R_a, I_a = c_a rho L /
    A_ann); resistances in Pa s m^-3, inertances in Pa s^2 m^-3."""
    spool_holes_resistance_Pa_s_m3: float
    spool_holes_inertance_kg_m4: float
    annulus_resistance_Pa_s_m3: float
    annulus_inertance_kg_m4: float

    @property
    def slow_change_inertance_kg_m4(self) -> float:
        """I_n1 of the two branches for slow changes (lumped.passages.slow_change_inertance)."""
        return slow_change_inertance(self.spool_holes_resistance_Pa_s_m3,
                                     self.spool_holes_inertance_kg_m4,
                                     self.annulus_resistance_Pa_s_m3,
                                     self.annulus_inertance_kg_m4)


def spool_group_branches(plant: Plant, bore_m: float, length_m: float) -> SpoolGroupBranches:
    """The Pn -> P1 group's branches for a bore radius and an annulus length in m."""
    r_i = plant.guide_radius_m
    r_annulus = plant.annulus_factor / annulus_conductance_kernel(r_i, bore_m, length_m,
                                                                  plant.viscosity_Pa_s)
    i_annulus = annulus_inertance_kernel(r_i, bore_m, length_m, plant.density_kg_m3,
                                         plant.annulus_inertance_factor)
    return SpoolGroupBranches(1.0 / plant.g_spool_m3_s_Pa, plant.inertance_spool_holes_kg_m4,
                              r_annulus, i_annulus)


def _group_inertance(plant: Plant, bore_m: float, length_m: float) -> float:
    return spool_group_branches(plant, bore_m, length_m).slow_change_inertance_kg_m4


def spool_group_inertance(plant: Plant, x: float, xh: float) -> float:
    """I_n1 of the Pn -> P1 group at stroke x and spool travel x_h (m), Pa s^2 m^-3; 0 when off.

    The spool holes (R_s, I_s) and the annulus' pressure-driven flow (R_a, I_a = c_a rho L /
    A_ann, L = l_h0 + x_h) are two parallel R-I branches; for changes slow against their
    circulation's time constant (I_s + I_a) / (R_s + R_a) they act as one passage of
    inertance lumped.passages.slow_change_inertance.
    """
    if plant.annulus_inertance_factor == 0.0:
        return 0.0
    return _group_inertance(plant, bore_radius(plant, x), plant.annulus_l0_m + max(xh, 0.0))


class BoreRegion(StrEnum):
    """Where the stroke lies against the bore's profile: before it, along it (the bore's slope
    is the taper's) or beyond it (a constant bore). At the profile's ends the slope jumps, and
    with it the Pn -> P1 group's dI_n1/dx (:func:`spool_group_inertance_slopes`)."""
    BEFORE = "before_taper"
    TAPER = "taper"
    BEYOND = "beyond_taper"


def bore_ends_m(plant: Plant) -> tuple[float, float]:
    """The strokes where the bore's profile starts and ends (m): 0 and taper_m, or the spline's
    first and last knots."""
    if plant.bore_profile is not None:
        return plant.bore_profile.breakpoints_m[0], plant.bore_profile.breakpoints_m[-1]
    return 0.0, plant.taper_m


def bore_region(plant: Plant, x: float, v: float = 0.0) -> BoreRegion:
    """The region of stroke ``x`` (m), [start, end) the taper's as :func:`bore_slope` has it; on
    an end, the region that the motion at ``v`` (m/s) enters."""
    start, end = bore_ends_m(plant)
    if x == start and v < 0.0 or x == end and v > 0.0:
        return BoreRegion.BEFORE if x == start else BoreRegion.BEYOND
    if x < start:
        return BoreRegion.BEFORE
    return BoreRegion.TAPER if x < end else BoreRegion.BEYOND


def bore_slope(plant: Plant, x: float, region: BoreRegion | None = None) -> float:
    """dr_o/dx of :func:`bore_radius` (dimensionless): the taper's inside [0, taper_m), 0 beyond
    (the right-hand derivative at the ends, the direction the compression stroke goes); the
    spline's derivative inside its knots, 0 outside.

    ``region`` (optional) fixes the side of the profile's ends: the slope of that region,
    continued a round-off past its ends (:class:`BoreRegion`; an integration segment holds
    one region, so that its right-hand side has no jump, lumped.integration)."""
    if region is None:
        region = bore_region(plant, x)
    if region != BoreRegion.TAPER:
        return 0.0
    if plant.bore_profile is not None:
        return plant.bore_profile.continued_slope(x)
    return (plant.bore_small_m - plant.bore_large_m) / plant.taper_m


def has_inertance_slope_jumps(plant: Plant) -> bool:
    """Whether dI_n1/dx of the Pn -> P1 group jumps at an end of the bore's profile (the group's
    inertance on and the taper's slope there not zero)."""
    if plant.annulus_inertance_factor == 0.0:
        return False
    return any(bore_slope(plant, end, BoreRegion.TAPER) != 0.0 for end in bore_ends_m(plant))


def spool_group_inertance_slopes(plant: Plant, x: float, xh: float,
                                 region: BoreRegion | None = None
                                 ) -> tuple[float, float, float]:
    """(I_n1, dI_n1/dx, dI_n1/dx_h) at (x, x_h): Pa s^2 m^-3 and Pa s^2 m^-4; zeros when off.

    I_n1 is smooth in the bore radius and the annulus length; the kinks are those of the
    taper's ends and of the seat, taken analytically (:func:`bore_slope`, in ``region`` when
    given; dL/dx_h = 1 from the seat up), so central differences of step
    INERTANCE_SLOPE_STEP_M never straddle them.
    """
    if plant.annulus_inertance_factor == 0.0:
        return 0.0, 0.0, 0.0
    h = INERTANCE_SLOPE_STEP_M
    bore, length = bore_radius(plant, x), plant.annulus_l0_m + max(xh, 0.0)
    inertance = _group_inertance(plant, bore, length)
    slope = bore_slope(plant, x, region)
    d_x = 0.0 if slope == 0.0 else slope * (_group_inertance(plant, bore + h, length)
                                            - _group_inertance(plant, bore - h, length)) / (2 * h)
    d_xh = (_group_inertance(plant, bore, length + h)
            - _group_inertance(plant, bore, length - h)) / (2 * h)
    return inertance, d_x, d_xh
