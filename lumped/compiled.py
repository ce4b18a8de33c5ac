"""Many landings of the paper model integrated by one compiled loop (numba): the batched engine
behind :func:`lumped.batch.simulate_many`.

Each landing is integrated as :func:`lumped.integration.simulate` does it, segment by segment
in the spool's contact modes, with the same events (the maximum stroke and the one-way valve's
opening recorded, the end of stroke terminal, the spool's lift-off and its landing on a stop
ending a segment with the same inelastic impact), but by an explicit Dormand-Prince 5(4) pair
with scipy's step control (the tableau and dense output of :class:`scipy.integrate.RK45`),
events located on its dense output, and the history's maxima kept as running maxima over the
samples (every step's end, the events, both sides of every contact change) instead of a
history table. The paper model is not stiff: RK45 and LSODA take about the same steps.
The physical model's real gas comes from a table of nitrogen built once per batch
(:mod:`lumped.gas_table`); its compressible oil is stiff and is integrated by RODAS
(:func:`_rosenbrock_step`) instead, whose cubic Hermite dense output feeds the same events.

One copy of each formula: the passages' kernels (:mod:`lumped.passages`) and the gas law
(:mod:`lumped.gas`) are compiled from their own code (:func:`compiled`); the network, the
bodies' equations and the impact, which the scalar code writes over a
:class:`lumped.plant.Plant`, are re-expressed here over a parameter vector
(:data:`PARAMETER_FIELDS`) and tested against the originals
(tests/lumped/test_batch_engine.py).

numba is imported with this module, which :mod:`lumped.batch` loads only when the compiled
engine runs (``import lumped`` and ``hpbuffer --help`` stay cheap); the compiled code is cached
on disk (numba's cache) so that only the first run on a machine compiles (20-25 s on a loaded
2-core machine; loading the cache about 1 s). numba keys its cache on this file alone, while
the compiled code holds the kernels of lumped.passages and lumped.gas too: the cache folder is
therefore named by a digest of all three sources (:func:`cache_folder`), so that a change to
any of them compiles afresh instead of loading stale code.
"""
from __future__ import annotations

import hashlib
import math
import os
import types
from collections import namedtuple
from pathlib import Path

import numba
import numpy as np
from scipy.integrate import RK45

from lumped import gas, gas_table, oil, passages, real_gas
from lumped.integration import CONTACT_MARGIN_M
from lumped.plant import Plant

PARAMETER_FIELDS = (
    "mass_body_kg", "mass_spool_kg", "gravity_m_s2", "area_m2", "p0_Pa", "polytropic_index",
    "column_m", "g_inner_m3_s_Pa", "g_damping_holes_m3_s_Pa", "r2_inner_Pa_s2_m6",
    "g_spool_m3_s_Pa", "g_valve_m3_s_Pa", "annulus_factor", "spool_area_m2", "guide_radius_m",
    "bore_large_m", "bore_small_m", "taper_m", "annulus_l0_m", "spring_N_m", "preload_m",
    "spool_travel_m", "viscosity_Pa_s", "density_kg_m3", "stroke_end_m",
    "damping_hole_diameter_m", "damping_hole_count", "flow_hole_diameter_m", "flow_hole_count",
    "spool_hole_diameter_m", "spool_hole_count", "valve_hole_diameter_m", "valve_hole_count")
"""The Plant fields of the parameter vector, in its order (SI); after them the orifice law's
entries (ORIFICE ...: a flag and the holes' lengths, from Plant.orifice) and the per-landing
slots of the splits' warm start (lumped.split.SplitMemory) and of a failed split."""
(MASS_BODY, MASS_SPOOL, GRAVITY, AREA, P0, POLY_N, COLUMN, G_INNER, G_DAMPING, R2_INNER,
 G_SPOOL, G_VALVE, ANNULUS_FACTOR, SPOOL_AREA, GUIDE_RADIUS, BORE_LARGE, BORE_SMALL, TAPER,
 ANNULUS_L0, SPRING, PRELOAD, TRAVEL, VISCOSITY, DENSITY, STROKE_END, D_DAMPING, N_DAMPING,
 D_FLOW, N_FLOW, D_SPOOL, N_SPOOL, D_VALVE, N_VALVE, ORIFICE, L_DAMPING, L_FLOW, L_SPOOL,
 L_VALVE, MEMORY_FLOW, MEMORY_DROP, MEMORY_EXPONENT, MEMORY_SHARE, SPLIT_FAILED,
 REAL_GAS, GAS_MASS, WALL_TEMPERATURE, TIME_CONSTANT, INTERNAL_ENERGY0, TABLE_FAILED,
 OIL, OIL_OFFSET, K_OIL, AIR_FRACTION, OIL_REFERENCE_PRESSURE, OIL_DENSITY, LOWER_VOLUME0,
 INNER_VOLUME0, UPPER_VOLUME0, OIL_P0, MEMORY_GAP) = range(len(PARAMETER_FIELDS) + 27)
PARAMETER_SIZE = MEMORY_GAP + 1
"""After SPLIT_FAILED: the real gas (REAL_GAS a flag, the charge's mass, the wall's
temperature, tau, u at touchdown; lumped.gas_spring.RealGasCharge), the slot of a state
outside the gas's table, and compressible oil (OIL a flag, the index of its first state P2,
lumped.chambers.OilChambers' fields), and the per-landing slot of the annulus' last flow
(:func:`_gap_flow`'s warm start; NaN: none yet). The integrator's vector is the landing's
parameter vector followed by the batch's table of nitrogen (:mod:`lumped.gas_table`; empty
without the real gas)."""
TABLE_START = PARAMETER_SIZE

# Spool contact modes (lumped.dynamics.SpoolMode) as codes.
SEATED, FREE, AT_TOP = 0, 1, 2
MODE_NAMES = ("seated", "free", "at_top")

# What one evaluation gives (:func:`evaluate`), by index.
(ACC, SPOOL_ACC, DISSIPATION, P_LOWER, P_INNER, P_UPPER, Q_IN, Q_SPOOL, Q_ANNULUS, Q_VALVE,
 Q_DAMPING, BORE, DRIVING, REACTION, WALL, GAS_DENSITY, GAS_PRESSURE_SLOPE,
 GAS_HEAT_CAPACITY, Q_FLOW, GAS_STIFFNESS, GAS_HEATING, MASS_LOWER_INNER, MASS_INNER_UPPER
 ) = range(23)
NET_SIZE = 23

# What a landing's run gives (:func:`integrate_many`), by index: status, the last instant and
# state, the first maximum stroke, the running maxima and quadratures of the samples (WORK,
# the buffer's work, up to the first maximum stroke only: lumped.batch takes the work at
# that event from its state and this quadrature only for a landing that has none).
(STATUS, T_LAST, X_LAST, V_LAST, XH_LAST, VH_LAST, E_LAST, MODE_LAST, MS_FOUND, MS_T, MS_X,
 MS_V, MS_XH, MS_VH, MS_E, FORCE_MAX, T_FORCE_MAX, P_GAS_MAX, P_LOWER_MAX, OVERLOAD_MAX,
 SPOOL_TRAVEL_MAX, SPOOL_SPEED_MAX, RE_DAMPING, RE_FLOW, RE_SPOOL, RE_ANNULUS, RE_VALVE,
 ENERGY_RESIDUAL, WORK, ENERGY0, STEPS, SAMPLES, VALVE_FOUND, VALVE_T, X_EXTRA, MS_EXTRA
 ) = (*range(34), 34, 34 + 5)
MAX_EXTRA = 5
"""Room for the physical model's states after the five (lumped.plant.Plant.extra_state_names):
the last state's at X_EXTRA, the maximum stroke's at MS_EXTRA."""
OUT_SIZE = MS_EXTRA + MAX_EXTRA
REYNOLDS_OUT = (RE_DAMPING, RE_FLOW, RE_SPOOL, RE_ANNULUS, RE_VALVE)
"""The Reynolds maxima in lumped.passages.PASSAGES' order."""

# Status codes of a landing's run.
(RUNNING, REACHED_END, BOTTOMED_OUT, STEP_TOO_SMALL, CHATTERS, NOT_FINITE,
 TOO_MANY_STEPS, SPLIT_FAILS, LEAVES_TABLE) = 0, 1, 2, -1, -2, -3, -4, -5, -6
MAX_SEGMENTS = 5000
MAX_STEPS = 10_000_000
EVENT_TOLERANCE = 4.0 * np.finfo(float).eps     # brentq's xtol and rtol in solve_ivp's events
EVENT_MAX_ITERATIONS = 200


def compiled(function, **callees):
    """``function`` compiled by numba from its own code, its named global callees replaced by
    their compiled versions (the scalar kernels keep one copy of their formula)."""
    scope = dict(function.__globals__)
    scope.update(callees)
    rebound = types.FunctionType(function.__code__, scope, function.__name__,
                                 function.__defaults__, function.__closure__)
    return numba.njit(cache=False)(rebound)


_annulus_conductance = compiled(passages.annulus_conductance_kernel)
_couette = compiled(passages.couette_flow_rate_kernel)
_wall_force = compiled(passages.annulus_inner_wall_force_kernel)
_disc_area = compiled(passages.disc_area_m2)
_hole_reynolds = compiled(passages.hole_reynolds, disc_area_m2=_disc_area)
_annulus_reynolds = compiled(passages.annulus_reynolds,
                             annulus_flow_area_m2=compiled(passages.annulus_flow_area_m2))
_polytropic_pressure = compiled(gas.polytropic_pressure)
_column_pressure = compiled(gas.column_pressure, polytropic_pressure=_polytropic_pressure)
_polytropic_energy = compiled(gas.polytropic_energy)
# The real gas from its table (lumped.gas_table) and lumped.real_gas's energy equation.
_lookup = compiled(gas_table.lookup_kernel, _hermite=compiled(gas_table._hermite))
_wall_cooling = compiled(real_gas.wall_cooling_rate_K_s)
_compression_heating = compiled(real_gas.compression_heating_rate_K_s)
_heat_flow = compiled(real_gas.heat_flow_kernel, wall_cooling_rate_K_s=_wall_cooling)
GasProperties = namedtuple("GasProperties", ("pressure_temperature_slope_Pa_K",
                                             "isochoric_heat_capacity_J_kg_K",
                                             "pressure_density_slope_Pa_m3_kg"))
_isentropic_slope = compiled(real_gas.isentropic_pressure_density_slope_Pa_m3_kg)
# Compressible oil's equation of state (lumped.oil's kernels).
_air_fraction = compiled(oil.air_volume_fraction_kernel)
_bulk_modulus = compiled(oil.effective_bulk_modulus_kernel,
                         air_volume_fraction_kernel=_air_fraction)
_specific_volume = compiled(oil.specific_volume_kernel)
_specific_enthalpy = compiled(oil.specific_enthalpy_kernel)
_compression_energy = compiled(oil.compression_energy_kernel,
                               specific_enthalpy_kernel=_specific_enthalpy,
                               specific_volume_kernel=_specific_volume)
"""What lumped.real_gas's kernels read of lumped.real_gas.GasProperties."""
# The orifice law and the gap law of the physical model, from their own code.
_ldm_constants = compiled(passages._ldm_constants)
_ldm_dip = compiled(passages._ldm_dip)
_creeping = compiled(passages.creeping_hole_coefficient)
_jet_reynolds = compiled(passages.jet_reynolds_kernel, _ldm_constants=_ldm_constants,
                         _ldm_dip=_ldm_dip)
_pressure_function = compiled(passages.orifice_pressure_function,
                              creeping_hole_coefficient=_creeping,
                              jet_reynolds_kernel=_jet_reynolds,
                              _smootherstep=compiled(passages._smootherstep))
_orifice_flow = compiled(
    passages.orifice_flow_rate_kernel, creeping_hole_coefficient=_creeping,
    _correlation_reynolds=compiled(passages._correlation_reynolds,
                                   _ldm_constants=_ldm_constants, _ldm_dip=_ldm_dip),
    _blend_reynolds=compiled(passages._blend_reynolds,
                             orifice_pressure_function=_pressure_function),
    orifice_pressure_function=_pressure_function)
_annulus_area = compiled(passages.annulus_flow_area_m2)
_gap_friction = compiled(
    passages.gap_friction_kernel, annulus_conductance_kernel=_annulus_conductance,
    annulus_flow_area_m2=_annulus_area,
    annulus_laminar_friction_constant_kernel=compiled(
        passages.annulus_laminar_friction_constant_kernel, annulus_flow_area_m2=_annulus_area,
        annulus_conductance_kernel=_annulus_conductance),
    churchill_friction_kernel=compiled(passages.churchill_friction_kernel))
_friction_drop = compiled(passages.annulus_friction_drop_kernel,
                          couette_flow_rate_kernel=_couette, gap_friction_kernel=_gap_friction)
_gap_drop = compiled(passages.annulus_pressure_drop_parts_kernel,
                     annulus_friction_drop_kernel=_friction_drop,
                     annulus_flow_area_m2=_annulus_area)

def cache_folder() -> Path:
    """Where numba caches this module's compiled code: a folder named by the digest of the
    sources compiled into it (this module, lumped.passages, lumped.gas, lumped.gas_table,
    lumped.real_gas, lumped.oil), in lumped's
    __pycache__ or, where that is not writable, in ~/.cache/hpbuffer."""
    digest = hashlib.sha256()
    for source in (__file__, passages.__file__, gas.__file__, gas_table.__file__,
                   real_gas.__file__, oil.__file__):
        digest.update(Path(source).read_bytes())
    name = f"numba-{digest.hexdigest()[:16]}"
    here = Path(__file__).resolve().parent / "__pycache__"
    if os.access(here if here.exists() else here.parent, os.W_OK):
        return here / name
    return Path.home() / ".cache" / "hpbuffer" / name


_NUMBA_CACHE_DIR = numba.config.CACHE_DIR
numba.config.CACHE_DIR = str(cache_folder())   # read by each cached function's definition
_jit = numba.njit(cache=True)


def parameter_vector(plant: Plant) -> np.ndarray:
    """The plant's PARAMETER_FIELDS, its orifice law's entries and fresh warm-start slots as
    one float array of PARAMETER_SIZE."""
    out = np.zeros(PARAMETER_SIZE)
    out[:len(PARAMETER_FIELDS)] = [float(getattr(plant, name)) for name in PARAMETER_FIELDS]
    holes = plant.orifice
    if holes is not None:
        out[ORIFICE] = 1.0
        for (d, n, length), hole_set in zip(
                ((D_DAMPING, N_DAMPING, L_DAMPING), (D_FLOW, N_FLOW, L_FLOW),
                 (D_SPOOL, N_SPOOL, L_SPOOL), (D_VALVE, N_VALVE, L_VALVE)),
                (holes.inner_holes, holes.flow_hole, holes.spool_holes, holes.one_way_valve)):
            out[d], out[n], out[length] = hole_set.diameter_m, hole_set.count, hole_set.length_m
    out[MEMORY_EXPONENT], out[MEMORY_SHARE] = 2.0, 0.5     # lumped.split.SplitMemory()
    out[MEMORY_GAP] = np.nan
    charge = plant.real_gas
    if charge is not None:
        out[REAL_GAS], out[GAS_MASS] = 1.0, charge.mass_kg
        out[WALL_TEMPERATURE], out[TIME_CONSTANT] = (charge.wall_temperature_K,
                                                     charge.time_constant_s)
        out[INTERNAL_ENERGY0] = charge.initial_internal_energy_J_kg
    chambers = plant.oil_chambers
    if chambers is not None:
        out[OIL], out[OIL_OFFSET] = 1.0, 5 + (2 if charge is not None else 0)
        (out[K_OIL], out[AIR_FRACTION], out[OIL_REFERENCE_PRESSURE], out[OIL_DENSITY],
         out[LOWER_VOLUME0], out[INNER_VOLUME0], out[UPPER_VOLUME0], out[OIL_P0]) = (
            chambers.bulk_modulus_Pa, chambers.air_fraction, chambers.reference_pressure_Pa,
            chambers.density_kg_m3, chambers.lower_volume0_m3, chambers.inner_volume0_m3,
            chambers.upper_volume0_m3, chambers.initial_pressure_Pa)
    return out


def supports(plant: Plant) -> str:
    """'' when this engine integrates the plant, else why not (an oil inertance, a spline
    taper)."""
    if plant.inertance_inner_kg_m4 != 0.0 or plant.annulus_inertance_factor != 0.0:
        return "an oil inertance"
    if plant.bore_profile is not None:
        return "a spline taper (the engine's bore is the linear taper)"
    if plant.annulus_bore_losses:
        return "the annulus' bore-ratio minor losses ([passages] annulus_minor_losses)"
    return ""


SPLIT_TOLERANCE = 1e-13          # lumped.split.SPLIT_TOLERANCE
SPLIT_MAX_ITERATIONS = 200       # lumped.split.SPLIT_MAX_ITERATIONS
SHARP_EDGE_DISCHARGE_COEFFICIENT = 0.6   # lumped.split: a first guess of the drop only
INNER, GROUP, GAP = 0, 1, 2      # the splits' residuals (:func:`_split_residual`)


@_jit
def _hole_flow(p, d, length, count, dp):
    """lumped.split.hole_set_flow: (Q, dQ/d(dP)) of ``count`` holes at the drop ``dp``."""
    q, slope = _orifice_flow(dp, p[d], p[length], p[DENSITY], p[VISCOSITY])
    return p[count] * q, p[count] * slope


@_jit
def _split_residual(p, kind, x, geometry, target, byproducts):
    """The residual and slope of lumped.split.inner_split (kind INNER, in x = ln |dP|; target
    ln |Q|) or of lumped.split.spool_group_split (kind GROUP, in the annulus' flow x; target
    the group's flow; ``geometry``: r_i, r_o, L, the wall's speed); its by-products at x into
    ``byproducts`` (inner: the drop, the damping holes' flow, dQ/d(dP); group: the drop, the
    valve's flow, the friction drop)."""
    if kind == INNER:
        drop = math.exp(x)
        q_damping, damping_slope = _hole_flow(p, D_DAMPING, L_DAMPING, N_DAMPING, drop)
        q_flow, flow_slope = _hole_flow(p, D_FLOW, L_FLOW, N_FLOW, drop)
        total, slope = q_damping + q_flow, damping_slope + flow_slope
        byproducts[0], byproducts[1], byproducts[2] = drop, q_damping, slope
        return math.log(total) - target, drop * slope / total
    drop, drop_slope, friction = _gap_drop(x, geometry[0], geometry[1], geometry[2],
                                           p[DENSITY], p[VISCOSITY], geometry[3])
    if kind == GAP:
        byproducts[0], byproducts[1], byproducts[2] = drop, 0.0, friction
        return drop - target, drop_slope
    q_spool, spool_slope = _hole_flow(p, D_SPOOL, L_SPOOL, N_SPOOL, drop)
    q_valve, valve_slope = 0.0, 0.0
    if drop < 0.0:                                    # lumped.split.valve_flow
        q_valve, valve_slope = _hole_flow(p, D_VALVE, L_VALVE, N_VALVE, drop)
    byproducts[0], byproducts[1], byproducts[2] = drop, q_valve, friction
    return x + q_spool + q_valve - target, 1.0 + (spool_slope + valve_slope) * drop_slope


@_jit
def _monotone_root(p, kind, geometry, target, lo, hi, guess, scale, byproducts):
    """lumped.split.monotone_root of :func:`_split_residual` (``scale`` <= 0: the root's own);
    a failure sets p[SPLIT_FAILED] and returns the last point."""
    ends_lo, ends_hi = lo, hi
    if lo == hi:
        _split_residual(p, kind, lo, geometry, target, byproducts)
        return lo
    x = min(max(guess, lo), hi)
    last_step = np.inf
    for _ in range(SPLIT_MAX_ITERATIONS):
        r, slope = _split_residual(p, kind, x, geometry, target, byproducts)
        if r == 0.0:
            return x
        if r < 0.0:
            lo = x
        else:
            hi = x
        if not slope > 0.0:
            p[SPLIT_FAILED] = 1.0
            return x
        new = x - r / slope
        if not lo <= new <= hi or (abs(2.0 * r) > abs(last_step * slope)
                                   and math.isfinite(hi - lo)):
            new = 0.5 * (lo + hi)
        last_step = new - x
        tolerance = SPLIT_TOLERANCE * (abs(new) if scale <= 0.0 else scale)
        if abs(new - x) <= tolerance:
            pinned = False
            for end, sign in ((ends_lo, -1.0), (ends_hi, 1.0)):
                if abs(x - end) <= 4.0 * tolerance:
                    pinned = True
                    if sign * _split_residual(p, kind, end, geometry, target, byproducts)[0] < 0.0:
                        p[SPLIT_FAILED] = 1.0
            if pinned:
                _split_residual(p, kind, x, geometry, target, byproducts)
            return x
        x = new
    p[SPLIT_FAILED] = 1.0
    return x


@_jit
def _inner_split(p, q_total, byproducts):
    """lumped.split.inner_split: (drop, damping holes' flow, flow hole's flow)."""
    if not math.isfinite(q_total):
        p[SPLIT_FAILED] = 1.0
        return 0.0, 0.0, 0.0
    if q_total == 0.0:
        return 0.0, 0.0, 0.0
    magnitude = abs(q_total)
    if p[MEMORY_FLOW] == 0.0:                       # SplitMemory.inner_guess
        area = 0.0
        for d, n in ((D_DAMPING, N_DAMPING), (D_FLOW, N_FLOW)):
            area += p[n] * math.pi * p[d] ** 2 / 4.0
        coefficient = p[DENSITY] / (2.0 * (SHARP_EDGE_DISCHARGE_COEFFICIENT * area) ** 2)
        guess = coefficient * magnitude * magnitude
    else:
        guess = p[MEMORY_DROP] * (magnitude / p[MEMORY_FLOW]) ** p[MEMORY_EXPONENT]
    geometry = np.zeros(4)
    _monotone_root(p, INNER, geometry, math.log(magnitude), -np.inf, np.inf, math.log(guess),
                   1.0, byproducts)
    drop = byproducts[0]
    p[MEMORY_FLOW], p[MEMORY_DROP] = magnitude, drop
    p[MEMORY_EXPONENT] = magnitude / (drop * byproducts[2])
    q_damping = math.copysign(byproducts[1], q_total)
    return math.copysign(drop, q_total), q_damping, q_total - q_damping


@_jit
def _group_split(p, geometry, q_total, couette, byproducts):
    """lumped.split.spool_group_split: (drop, spool holes', annulus', valve's flow, friction
    drop)."""
    if not math.isfinite(q_total + couette):
        p[SPLIT_FAILED] = 1.0
        return 0.0, 0.0, 0.0, 0.0, 0.0
    driven = q_total - couette
    q = _monotone_root(p, GROUP, geometry, q_total, min(q_total, 0.0, couette),
                       max(q_total, 0.0, couette), couette + p[MEMORY_SHARE] * driven,
                       max(abs(q_total), abs(couette)), byproducts)
    if driven != 0.0:
        p[MEMORY_SHARE] = min(max((q - couette) / driven, 0.0), 1.0)
    drop, q_valve, friction = byproducts[0], byproducts[1], byproducts[2]
    return drop, q_total - q - q_valve, q, q_valve, friction


@_jit
def evaluate(p, x, v, xh, vh, mode, out, temperature=0.0, p_lower_state=0.0,
             p_inner_state=0.0, gas_volume=0.0):
    """The network and the bodies' accelerations at one state in one contact mode into ``out``
    (the indices ACC ...): lumped.network.laminar_network below the polytrope of
    lumped.network.network, and lumped.dynamics.accelerations without an inertance; with the
    real gas (p[REAL_GAS]) the gas at ``temperature`` (K) from the table (:func:`_real_gas`);
    with compressible oil (p[OIL]) the chambers' pressures and the gas volume are the states
    ``p_lower_state``, ``p_inner_state`` (Pa), ``gas_volume`` (m^3) and every passage carries
    the flow of its own drop (:func:`_pressure_driven`)."""
    r_i = p[GUIDE_RADIUS]
    s = min(max(x / p[TAPER], 0.0), 1.0)
    r_o = p[BORE_LARGE] + (p[BORE_SMALL] - p[BORE_LARGE]) * s
    q_in = p[AREA] * v
    length = p[ANNULUS_L0] + max(xh, 0.0)
    mu = p[VISCOSITY]
    q_couette = _couette(r_i, r_o, vh)
    driving = q_in - p[SPOOL_AREA] * vh - q_couette
    volume = p[AREA] * (p[COLUMN] - x) if p[OIL] == 0.0 else gas_volume
    if p[REAL_GAS] != 0.0:
        p1 = _real_gas(p, volume, temperature, out)
    elif p[OIL] != 0.0:
        p1 = _polytropic_pressure(p[P0], p[AREA] * p[COLUMN], volume, p[POLY_N])
        out[GAS_STIFFNESS], out[GAS_HEATING] = p[POLY_N] * p1 / volume, 0.0
    elif p[ORIFICE] == 0.0:
        p1 = _column_pressure(p[P0], p[COLUMN], x, p[POLY_N])
    else:
        p1 = _polytropic_pressure(p[P0], p[AREA] * p[COLUMN], p[AREA] * (p[COLUMN] - x),
                                  p[POLY_N])
    if p[OIL] != 0.0:
        p_lower, p_inner = p_lower_state, p_inner_state
        dissipation, wall, q_damping, q_flow, q1, q4, q_valve = _pressure_driven(
            p, p_lower, p_inner, p1, r_i, r_o, length, vh, q_couette, out)
    elif p[ORIFICE] == 0.0:
        dp_2n = q_in / p[G_INNER] + p[R2_INNER] * q_in * abs(q_in)
        g_ann = _annulus_conductance(r_i, r_o, length, mu) / p[ANNULUS_FACTOR]
        g_valve = p[G_VALVE] if driving < 0.0 else 0.0
        dp_n1 = driving / (p[G_SPOOL] + g_ann + g_valve)
        q1 = p[G_SPOOL] * dp_n1
        q4 = g_ann * dp_n1 + q_couette
        q_valve = g_valve * dp_n1
        wall = _wall_force(r_i, r_o, length, mu, dp_n1, vh)
        q_damping = q_in * p[G_DAMPING] / p[G_INNER]
        q_flow = q_in - q_damping
        dissipation = dp_2n * q_in + dp_n1 * (q1 + q4 + q_valve) - wall * vh
    else:       # lumped.network.physical_network of rigid oil
        byproducts = np.empty(3)
        dp_2n, q_damping, q_flow = _inner_split(p, q_in, byproducts)
        geometry = np.array([r_i, r_o, length, vh])
        dp_n1, q1, q4, q_valve, friction = _group_split(p, geometry, q_in - p[SPOOL_AREA] * vh,
                                                        q_couette, byproducts)
        wall = _wall_force(r_i, r_o, length, mu, friction, vh)
        dissipation = dp_2n * (q_damping + q_flow) + dp_n1 * (q1 + q4 + q_valve) - wall * vh
    if p[OIL] == 0.0:
        p_inner = p1 + dp_n1
        p_lower = p_inner + dp_2n
    m, m_h, g = p[MASS_BODY], p[MASS_SPOOL], p[GRAVITY]
    f_body = (m + m_h) * g - p_lower * p[AREA]
    f_spool = ((p_inner - p1) * p[SPOOL_AREA] - m_h * g - p[SPRING] * (p[PRELOAD] + xh) + wall)
    m11, m12, m22 = m + m_h, -m_h, m_h
    if mode == FREE:
        det = m11 * m22 - m12 * m12
        a, ah, reaction = (m22 * f_body - m12 * f_spool) / det, (m11 * f_spool
                                                                 - m12 * f_body) / det, 0.0
    else:
        a, ah = f_body / m11, 0.0
        push = m12 * a - f_spool
        reaction = push if mode == SEATED else -push
    out[ACC], out[SPOOL_ACC] = a, ah
    out[DISSIPATION] = dissipation
    out[P_LOWER], out[P_INNER], out[P_UPPER] = p_lower, p_inner, p1
    out[Q_IN], out[Q_SPOOL], out[Q_ANNULUS], out[Q_VALVE] = q_in, q1, q4, q_valve
    out[Q_DAMPING], out[Q_FLOW] = q_damping, q_flow
    out[BORE], out[DRIVING], out[REACTION], out[WALL] = r_o, driving, reaction, wall


@_jit
def _oil_volume(p, pressure):
    """v(p) of the oil with its air, m^3/kg (lumped.chambers.specific_volume)."""
    return _specific_volume(pressure, p[K_OIL], p[AIR_FRACTION], p[OIL_REFERENCE_PRESSURE],
                            p[OIL_DENSITY])


@_jit
def _oil_modulus(p, pressure):
    """K_eff(p) of the oil with its air, Pa (lumped.chambers.bulk_modulus)."""
    return _bulk_modulus(pressure, p[K_OIL], p[AIR_FRACTION], p[OIL_REFERENCE_PRESSURE])


@_jit
def _oil_enthalpy(p, pressure):
    """h(p) - h(p_ref), J/kg (lumped.chambers.specific_enthalpy)."""
    return _specific_enthalpy(pressure, p[K_OIL], p[AIR_FRACTION], p[OIL_REFERENCE_PRESSURE],
                              p[OIL_DENSITY])


@_jit
def _mass_flow(p, q, p_from, p_to):
    """lumped.chambers.passage_mass_flow: rho(p_upstream) Q, kg/s."""
    return q / _oil_volume(p, p_from if q >= 0.0 else p_to)


@_jit
def _pressure_driven(p, p2, pn, p1, r_i, r_o, length, vh, q_couette, out):
    """lumped.network._pressure_driven_flows and _compressible_dissipation: each passage's
    flow at its own drop, the mass flows P2 -> Pn and Pn -> P1 into ``out`` and (dissipation,
    wall force, Q3, Q21, Q1, Q4, Q22)."""
    dp_2n, dp_n1 = p2 - pn, pn - p1
    if not (math.isfinite(dp_2n) and math.isfinite(dp_n1)):    # a wild stage: rejected
        out[MASS_LOWER_INNER], out[MASS_INNER_UPPER] = np.nan, np.nan
        return np.nan, np.nan, np.nan, np.nan, np.nan, np.nan, np.nan
    mu = p[VISCOSITY]
    g_ann = _annulus_conductance(r_i, r_o, length, mu)
    if p[ORIFICE] == 0.0:
        g_valve = p[G_VALVE] if dp_n1 < 0.0 else 0.0
        q_damping = p[G_DAMPING] * dp_2n
        q_flow = p[G_INNER] * dp_2n - q_damping
        q1, q4, q_valve = p[G_SPOOL] * dp_n1, g_ann * dp_n1 + q_couette, g_valve * dp_n1
        friction = dp_n1
    else:
        q_damping = _hole_flow(p, D_DAMPING, L_DAMPING, N_DAMPING, dp_2n)[0]
        q_flow = _hole_flow(p, D_FLOW, L_FLOW, N_FLOW, dp_2n)[0]
        q1 = _hole_flow(p, D_SPOOL, L_SPOOL, N_SPOOL, dp_n1)[0]
        q_valve = _hole_flow(p, D_VALVE, L_VALVE, N_VALVE, dp_n1)[0] if dp_n1 < 0.0 else 0.0
        q4 = _gap_flow(p, r_i, r_o, length, vh, dp_n1, q_couette, g_ann)
        friction = _friction_drop(q4, r_i, r_o, length, p[DENSITY], mu, vh)[0]
    wall = _wall_force(r_i, r_o, length, mu, friction, vh)
    m_2n = _mass_flow(p, q_damping + q_flow, p2, pn)
    m_n1 = _mass_flow(p, q1 + q_valve, pn, p1) + _mass_flow(p, q4, pn, p1)
    out[MASS_LOWER_INNER], out[MASS_INNER_UPPER] = m_2n, m_n1
    dissipation = (m_2n * (_oil_enthalpy(p, p2) - _oil_enthalpy(p, pn))
                   + m_n1 * (_oil_enthalpy(p, pn) - _oil_enthalpy(p, p1)) - wall * vh)
    return dissipation, wall, q_damping, q_flow, q1, q4, q_valve


@_jit
def _gap_flow(p, r_i, r_o, length, vh, dp, couette, conductance):
    """lumped.split.gap_flow: the annulus' flow (m^3/s) at the drop ``dp`` (Pa), the root of
    its drop law in the same bracket and to the same tolerance, started from the landing's last
    root (p[MEMORY_GAP]) where the bracket holds it, else from the laminar annulus' guess as
    lumped.split starts. The evaluations of a landing follow each other closely (a step's
    stages, the Jacobian's differences, the events' and peaks' searches), so the last root is
    within a few Newton steps, where the laminar guess lies 10-1000 times off in turbulent
    flow (seven halvings and more before Newton's quadratic convergence). The root is
    polished by one more Newton step (kept where it stays in the bracket): the root's
    tolerance (1e-13 of the bracket, up to 1e-11 of the flow) would otherwise differ between
    neighbouring evaluations started from different guesses, and the Jacobian's differences
    (1.5e-8 of a state) amplify that to 1e-3 (RODAS then took up to 50 % more steps)."""
    geometry = np.array([r_i, r_o, length, vh])
    byproducts = np.empty(3)
    lo = min(0.0, couette) + conductance * min(dp, 0.0)
    hi = max(0.0, couette) + conductance * max(dp, 0.0)
    guess = conductance * dp + couette
    if lo <= p[MEMORY_GAP] <= hi:       # False for NaN (none yet)
        guess = p[MEMORY_GAP]
    q = _monotone_root(p, GAP, geometry, dp, lo, hi, guess, hi - lo, byproducts)
    r, slope = _split_residual(p, GAP, q, geometry, dp, byproducts)
    polished = q - r / slope
    if lo <= polished <= hi:
        q = polished
    p[MEMORY_GAP] = q
    return q


@_jit
def _real_gas(p, volume, temperature, out):
    """The real gas's pressure (Pa) at ``volume`` (m^3) and ``temperature`` (K) from the table;
    its density, (dp/dT)_rho, c_v and, with compressible oil, its stiffness and heating (a, b
    of lumped.gas_spring) into ``out`` (lumped.gas_spring.real_state); outside the table NaN,
    flagged in p[TABLE_FAILED]."""
    table = p[TABLE_START:]
    rho = p[GAS_MASS] / volume
    pressure = _lookup(table, gas_table.PRESSURE, rho, temperature)
    out[GAS_DENSITY] = rho
    out[GAS_PRESSURE_SLOPE] = _lookup(table, gas_table.PRESSURE_TEMPERATURE_SLOPE, rho,
                                      temperature)
    out[GAS_HEAT_CAPACITY] = _lookup(table, gas_table.HEAT_CAPACITY, rho, temperature)
    if p[OIL] != 0.0:
        properties = GasProperties(out[GAS_PRESSURE_SLOPE], out[GAS_HEAT_CAPACITY],
                                   _lookup(table, gas_table.PRESSURE_DENSITY_SLOPE, rho,
                                           temperature))
        out[GAS_STIFFNESS] = rho * _isentropic_slope(properties, rho, temperature) / volume
        out[GAS_HEATING] = out[GAS_PRESSURE_SLOPE] * _wall_cooling(
            temperature, p[WALL_TEMPERATURE], p[TIME_CONSTANT])
    if math.isnan(pressure):
        p[TABLE_FAILED] = 1.0
    return pressure


@_jit
def _gas_temperature(y):
    """The real gas's temperature state (K), 0 for the five states of the polytrope."""
    return y[5] if y.shape[0] > 5 else 0.0


@_jit
def evaluate_state(p, y, mode, out):
    """:func:`evaluate` at the integrator's state ``y``."""
    if p[OIL] == 0.0:
        evaluate(p, y[0], y[1], y[2], y[3], mode, out, _gas_temperature(y))
        return
    o = int(p[OIL_OFFSET])
    evaluate(p, y[0], y[1], y[2], y[3], mode, out, _gas_temperature(y), y[o], y[o + 1],
             y[o + 2])


@_jit
def _rate(p, y, mode, net, dydt):
    """dy/dt into ``dydt`` (lumped.dynamics.rhs; with the real gas its temperature and heat to
    the wall, lumped.states.extra_rates of rigid oil), the evaluation into ``net``."""
    if not y[0] < p[COLUMN]:     # keeps the power real; the end-of-stroke event stops it
        dydt[:] = 0.0
        dydt[0], dydt[2] = y[1], y[3]
        return
    evaluate_state(p, y, mode, net)
    dydt[0], dydt[1], dydt[2] = y[1], net[ACC], y[3]
    dydt[3], dydt[4] = net[SPOOL_ACC], net[DISSIPATION]
    if p[OIL] != 0.0:
        volume_rate = _oil_rates(p, y, net, dydt) / y[int(p[OIL_OFFSET]) + 2]
    else:
        volume_rate = -y[1] / (p[COLUMN] - y[0])     # (dV/dt) / V of A_eff (l_a0 - x)
    if p[REAL_GAS] != 0.0:
        properties = GasProperties(net[GAS_PRESSURE_SLOPE], net[GAS_HEAT_CAPACITY], 0.0)
        temperature = y[5]
        dydt[5] = (_compression_heating(properties, net[GAS_DENSITY], temperature, volume_rate)
                   + _wall_cooling(temperature, p[WALL_TEMPERATURE], p[TIME_CONSTANT]))
        dydt[6] = _heat_flow(p[GAS_MASS], properties, temperature, p[WALL_TEMPERATURE],
                             p[TIME_CONSTANT])


@_jit
def _oil_rates(p, y, net, dydt):
    """lumped.states.extra_rates of compressible oil: dP2/dt, dPn/dt, dV_g/dt into ``dydt``
    (lumped.chambers.pressure_rate, gas_volume_rate); returns dV_g/dt (m^3/s)."""
    o = int(p[OIL_OFFSET])
    x, v, xh, vh = y[0], y[1], y[2], y[3]
    p2, pn, p1 = y[o], y[o + 1], net[P_UPPER]
    lower = p[LOWER_VOLUME0] - p[AREA] * x
    inner = p[INNER_VOLUME0] + p[SPOOL_AREA] * xh
    upper_oil = p[UPPER_VOLUME0] - p[SPOOL_AREA] * xh - y[o + 2]
    m_2n, m_n1 = net[MASS_LOWER_INNER], net[MASS_INNER_UPPER]
    dydt[o] = _oil_modulus(p, p2) / lower * (-m_2n * _oil_volume(p, p2) + p[AREA] * v)
    dydt[o + 1] = _oil_modulus(p, pn) / inner * ((m_2n - m_n1) * _oil_volume(p, pn)
                                                  - p[SPOOL_AREA] * vh)
    compliance = upper_oil / _oil_modulus(p, p1)
    dydt[o + 2] = ((-p[SPOOL_AREA] * vh - m_n1 * _oil_volume(p, p1)
                    + compliance * net[GAS_HEATING]) / (1.0 + net[GAS_STIFFNESS] * compliance))
    return dydt[o + 2]


@_jit
def mechanical_energy(p, x, v, xh, vh):
    """lumped.energy.mechanical_energy without an inertance, J."""
    m, m_h, g = p[MASS_BODY], p[MASS_SPOOL], p[GRAVITY]
    kinetic = 0.5 * m * v * v + 0.5 * m_h * (v - vh) ** 2
    potential = -(m + m_h) * g * x + m_h * g * xh
    return kinetic + potential + 0.5 * p[SPRING] * (p[PRELOAD] + xh) ** 2


@_jit
def stored_energy(p, x):
    """lumped.energy.gas_energy, J."""
    volume0 = p[AREA] * p[COLUMN]
    return _polytropic_energy(p[P0], volume0, p[AREA] * (p[COLUMN] - x), p[POLY_N])


@_jit
def stored_energy_state(p, y, p_upper):
    """lumped.energy.stored_energy_J at the integrator's state ``y`` (``p_upper``: the gas's
    pressure there, Pa), J: the polytrope's :func:`stored_energy`, or the real gas's
    m (u - u_0) plus the heat it gave the wall (lumped.gas_spring.real_gas_energy_J, u from
    the table); with compressible oil the gas at its volume state and the oil's compression
    energy (lumped.chambers.oil_energy_J)."""
    if p[OIL] == 0.0:
        if p[REAL_GAS] == 0.0:
            return stored_energy(p, y[0])
        volume = p[AREA] * (p[COLUMN] - y[0])
    else:
        volume = y[int(p[OIL_OFFSET]) + 2]
    if p[REAL_GAS] == 0.0:
        energy = _polytropic_energy(p[P0], p[AREA] * p[COLUMN], volume, p[POLY_N])
    else:
        u = _lookup(p[TABLE_START:], gas_table.INTERNAL_ENERGY, p[GAS_MASS] / volume, y[5])
        energy = p[GAS_MASS] * (u - p[INTERNAL_ENERGY0]) + y[6]
    if p[OIL] == 0.0:
        return energy
    o = int(p[OIL_OFFSET])
    volumes = (p[LOWER_VOLUME0] - p[AREA] * y[0], p[INNER_VOLUME0] + p[SPOOL_AREA] * y[2],
               p[UPPER_VOLUME0] - p[SPOOL_AREA] * y[2] - volume)
    pressures = (y[o], y[o + 1], p_upper)
    e0 = _compression_energy(p[OIL_P0], p[K_OIL], p[AIR_FRACTION], p[OIL_REFERENCE_PRESSURE],
                             p[OIL_DENSITY])
    for k in range(3):
        e = _compression_energy(pressures[k], p[K_OIL], p[AIR_FRACTION],
                                p[OIL_REFERENCE_PRESSURE], p[OIL_DENSITY])
        energy += volumes[k] / _oil_volume(p, pressures[k]) * (e - e0)
    return energy


@_jit
def impact(p, v, vh):
    """lumped.dynamics.impact without an inertance: (new body velocity m/s, energy lost J)."""
    m11, m12, m22 = p[MASS_BODY] + p[MASS_SPOOL], -p[MASS_SPOOL], p[MASS_SPOOL]
    return v + m12 * vh / m11, 0.5 * (m22 - m12 * m12 / m11) * vh * vh


@_jit
def _sample(p, t, y, net, out):
    """Fold one history sample (its evaluation ``net``) into the running maxima of ``out``."""
    force = net[P_LOWER] * p[AREA]
    if force > out[FORCE_MAX]:
        out[FORCE_MAX], out[T_FORCE_MAX] = force, t
    out[P_GAS_MAX] = max(out[P_GAS_MAX], net[P_UPPER])
    out[P_LOWER_MAX] = max(out[P_LOWER_MAX], net[P_LOWER])
    out[OVERLOAD_MAX] = max(out[OVERLOAD_MAX], 1.0 - net[ACC] / p[GRAVITY])
    out[SPOOL_TRAVEL_MAX] = max(out[SPOOL_TRAVEL_MAX], y[2])
    out[SPOOL_SPEED_MAX] = max(out[SPOOL_SPEED_MAX], abs(y[3]))
    rho, mu = p[DENSITY], p[VISCOSITY]
    q_flow_hole = net[Q_FLOW]
    reynolds = (_hole_reynolds(net[Q_DAMPING], p[D_DAMPING], rho, mu, p[N_DAMPING]),
                _hole_reynolds(q_flow_hole, p[D_FLOW], rho, mu, p[N_FLOW]),
                _hole_reynolds(net[Q_SPOOL], p[D_SPOOL], rho, mu, p[N_SPOOL]),
                _annulus_reynolds(net[Q_ANNULUS], p[GUIDE_RADIUS], net[BORE], rho, mu),
                _hole_reynolds(net[Q_VALVE], p[D_VALVE], rho, mu, p[N_VALVE]))
    for k in range(5):
        out[REYNOLDS_OUT[k]] = max(out[REYNOLDS_OUT[k]], reynolds[k])
    balance = (out[ENERGY0] - mechanical_energy(p, y[0], y[1], y[2], y[3])
               - stored_energy_state(p, y, net[P_UPPER]) - y[4])
    out[ENERGY_RESIDUAL] = max(out[ENERGY_RESIDUAL], abs(balance))
    out[SAMPLES] += 1.0


@_jit
def _sample_state(p, t, y, mode, net, out):
    """Evaluate the network at ``y`` in ``mode`` and fold the sample into ``out``."""
    evaluate_state(p, y, mode, net)
    _sample(p, t, y, net, out)


# Events: 0 maximum stroke, 1 valve opens (recorded), 2 end of stroke (terminal); free: 3 the
# spool seats, 4 it hits its top (terminal); on a stop: 5 it leaves (terminal).
MAX_STROKE, VALVE_OPENS, BOTTOM_OUT, SEATS, HITS_TOP, LEAVES = range(6)
EVENT_DIRECTIONS = np.array([-1.0, -1.0, 1.0, -1.0, 1.0, -1.0])


@_jit
def _event_value(p, k, y, mode, net):
    """Event ``k``'s function at ``y`` (``net``: its evaluation in ``mode``)."""
    if k == MAX_STROKE:
        return y[1]
    if k == VALVE_OPENS:
        return net[DRIVING] if mode == FREE else p[AREA] * y[1]
    if k == BOTTOM_OUT:
        return y[0] - p[STROKE_END]
    if k == SEATS:                 # past the stop by CONTACT_MARGIN_M, as lumped.integration's
        return y[2] + CONTACT_MARGIN_M
    if k == HITS_TOP:
        return y[2] - p[TRAVEL] - CONTACT_MARGIN_M
    return net[REACTION]


@_jit
def _watched(k, mode):
    if k <= BOTTOM_OUT:
        return True
    if mode == FREE:
        return k == SEATS or k == HITS_TOP
    return k == LEAVES


@_jit
def _dense(y_old, h, q, theta, y):
    """The step's dense output (scipy's RkDenseOutput) at the fraction ``theta`` into ``y``."""
    for i in range(y_old.shape[0]):
        acc = 0.0
        power = theta
        for j in range(4):
            acc += q[i, j] * power
            power *= theta
        y[i] = y_old[i] + h * acc


@_jit
def _event_at(p, k, mode, t_old, y_old, h, q, t, y, net):
    """Event ``k``'s function at instant ``t`` of the step (state into ``y``)."""
    _dense(y_old, h, q, (t - t_old) / h, y)
    if k == VALVE_OPENS or k == LEAVES:
        evaluate_state(p, y, mode, net)
    return _event_value(p, k, y, mode, net)


@_jit
def _locate(p, k, mode, t_old, y_old, h, q, a, b, fa, fb, y, net):
    """The root of event ``k`` between the step's instants ``a`` and ``b`` where its function
    is ``fa`` and ``fb`` (Illinois regula falsi, bisection safeguard, to solve_ivp's brentq
    tolerance 4 eps)."""
    side = 0
    for _ in range(EVENT_MAX_ITERATIONS):
        if fa == fb:
            c = 0.5 * (a + b)
        else:
            c = b - fb * (b - a) / (fb - fa)
            if not (min(a, b) < c < max(a, b)):
                c = 0.5 * (a + b)
        if abs(b - a) <= EVENT_TOLERANCE * (1.0 + abs(c)):
            return c
        fc = _event_at(p, k, mode, t_old, y_old, h, q, c, y, net)
        if fc == 0.0:
            return c
        if (fc > 0.0) == (fb > 0.0):
            b, fb = c, fc
            if side == -1:
                fa *= 0.5
            side = -1
        else:
            a, fa = c, fc
            if side == 1:
                fb *= 0.5
            side = 1
    return 0.5 * (a + b)


# Peaks located between the samples: those of lumped.events.PEAK_COLUMNS (the force, the
# overload, the spool's travel and |speed|) and the Reynolds numbers of the spool holes and the
# one-way valve (their flows spike at the spool's contacts and the valve's opening, which an
# explicit step at rtol 1e-6 samples 2 % low).
PEAK_COUNT = 6
PEAK_WINDOW = 1e-2
"""A step whose end sample lies within this fraction of a peak column's running maximum is
searched for an interior peak (the reference searches the two steps beside its largest
sample)."""
PEAK_TIME_TOL_S = 1e-8       # lumped.events.PEAK_TIME_TOL_S
GOLDEN = 0.5 * (3.0 - math.sqrt(5.0))


@_jit
def _peak_value(p, c, y, mode, net):
    """Peak column ``c``'s value at ``y`` (``net`` filled when it needs the network)."""
    if c == 2:
        return y[2]
    if c == 3:
        return abs(y[3])
    evaluate_state(p, y, mode, net)
    if c == 0:
        return net[P_LOWER] * p[AREA]
    if c == 1:
        return 1.0 - net[ACC] / p[GRAVITY]
    rho, mu = p[DENSITY], p[VISCOSITY]
    if c == 4:
        return _hole_reynolds(net[Q_SPOOL], p[D_SPOOL], rho, mu, p[N_SPOOL])
    return _hole_reynolds(net[Q_VALVE], p[D_VALVE], rho, mu, p[N_VALVE])


@_jit
def _peak_in_step(p, c, mode, t_old, y_old, h, q, theta_end, y, net):
    """The largest value of peak column ``c`` over the step's fraction [0, theta_end] by
    golden-section search on the dense output (to PEAK_TIME_TOL_S); returns (theta, value)."""
    lo, hi = 0.0, theta_end
    tol = PEAK_TIME_TOL_S / h
    x1 = lo + GOLDEN * (hi - lo)
    x2 = hi - GOLDEN * (hi - lo)
    _dense(y_old, h, q, x1, y)
    f1 = _peak_value(p, c, y, mode, net)
    _dense(y_old, h, q, x2, y)
    f2 = _peak_value(p, c, y, mode, net)
    for _ in range(200):
        if hi - lo <= tol:
            break
        if f1 >= f2:
            hi, x2, f2 = x2, x1, f1
            x1 = lo + GOLDEN * (hi - lo)
            _dense(y_old, h, q, x1, y)
            f1 = _peak_value(p, c, y, mode, net)
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = hi - GOLDEN * (hi - lo)
            _dense(y_old, h, q, x2, y)
            f2 = _peak_value(p, c, y, mode, net)
    return (x1, f1) if f1 >= f2 else (x2, f2)


PEAK_OUT = (FORCE_MAX, OVERLOAD_MAX, SPOOL_TRAVEL_MAX, SPOOL_SPEED_MAX, RE_SPOOL, RE_VALVE)


@_jit
def _turns_inside(p, c, mode, y_old, h, q, theta_end, start_value, end_value, y, net):
    """Whether peak column ``c`` rises out of the step's start and falls into its end (its
    values PEAK_TIME_TOL_S inside each end, on the dense output, against the end values
    ``start_value``, ``end_value``): only then does a column with at most one extremum in the
    step (what the golden section assumes) peak inside it above both ends. A column that
    rises or falls through the step, or is flat there (a closed valve's zero), peaks at an
    end, which the samples hold; two evaluations instead of the search's twenty-odd. A step
    no longer than twice PEAK_TIME_TOL_S has no interior to search."""
    theta = PEAK_TIME_TOL_S / h
    if 2.0 * theta >= theta_end:
        return False
    _dense(y_old, h, q, theta, y)
    if not _peak_value(p, c, y, mode, net) > start_value:
        return False
    _dense(y_old, h, q, theta_end - theta, y)
    return _peak_value(p, c, y, mode, net) > end_value


@_jit
def _locate_peaks(p, mode, t_old, y_old, h, q, theta_end, start, end, out, y, net):
    """Search the step (to ``theta_end``) for an interior peak of each peak column whose end
    values ``start``, ``end`` lie near its running maximum; fold a peak that beats both ends
    into the samples."""
    for c in range(PEAK_COUNT):
        if (c == 2 or c == 3) and mode != FREE:
            continue            # on a stop the spool's travel and speed are constant
        best = out[PEAK_OUT[c]]
        ends = max(start[c], end[c])
        if ends < best - PEAK_WINDOW * abs(best):
            continue
        if not _turns_inside(p, c, mode, y_old, h, q, theta_end, start[c], end[c], y, net):
            continue
        theta, value = _peak_in_step(p, c, mode, t_old, y_old, h, q, theta_end, y, net)
        if value > ends:
            _dense(y_old, h, q, theta, y)
            _sample_state(p, t_old + theta * h, y, mode, net, out)


@_jit
def _peak_values(p, y, mode, net, values):
    """The peak columns' values at ``y`` from its evaluation ``net``."""
    values[0] = net[P_LOWER] * p[AREA]
    values[1] = 1.0 - net[ACC] / p[GRAVITY]
    values[2] = y[2]
    values[3] = abs(y[3])
    rho, mu = p[DENSITY], p[VISCOSITY]
    values[4] = _hole_reynolds(net[Q_SPOOL], p[D_SPOOL], rho, mu, p[N_SPOOL])
    values[5] = _hole_reynolds(net[Q_VALVE], p[D_VALVE], rho, mu, p[N_VALVE])


@_jit
def _step_work(p, mode, y_old, h, q, theta_end, force_start, force_end, v_end, y, net):
    """The buffer's work F v dt over the step's fraction [0, theta_end], J (Simpson's rule on
    the dense output: the integral of F dx whose trapezoid over the samples the reference takes
    where a landing has no maximum stroke)."""
    _dense(y_old, h, q, 0.5 * theta_end, y)
    evaluate_state(p, y, mode, net)
    middle = net[P_LOWER] * p[AREA] * y[1]
    return theta_end * h / 6.0 * (force_start * y_old[1] + 4.0 * middle + force_end * v_end)


DIP_SAMPLES = 4
"""A terminal event whose function ends a step on the side it started, but near zero against
its change over the step, is sampled at DIP_SAMPLES - 1 inner instants: a crossing and its
return inside one step (the seat's reaction dipping below zero for a few ms) has no sign change
at the step's ends, and the step may be longer than the dip."""


@_jit
def _dip(p, k, mode, t_old, y_old, h, q, g_old, y, net):
    """The first crossing of terminal event ``k`` (in its direction) inside the step found by
    sampling it (DIP_SAMPLES), located between the samples; NaN when none."""
    t_a, g_a = t_old, g_old
    for j in range(1, DIP_SAMPLES):
        t_b = t_old + h * j / DIP_SAMPLES
        g_b = _event_at(p, k, mode, t_old, y_old, h, q, t_b, y, net)
        up = g_a <= 0.0 and g_b >= 0.0
        down = g_a >= 0.0 and g_b <= 0.0
        if (EVENT_DIRECTIONS[k] > 0.0 and up) or (EVENT_DIRECTIONS[k] < 0.0 and down):
            return _locate(p, k, mode, t_old, y_old, h, q, t_a, t_b, g_a, g_b, y, net)
        t_a, g_a = t_b, g_b
    return np.nan


@_jit
def _rms(values):
    return math.sqrt(np.mean(values * values))


@_jit
def _initial_step(p, t0, y0, f0, mode, t_bound, max_step, rtol, atol, net):
    """scipy.integrate's select_initial_step for order 4."""
    scale = atol + np.abs(y0) * rtol
    d0, d1 = _rms(y0 / scale), _rms(f0 / scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    interval = t_bound - t0
    h0 = min(h0, interval)
    y1 = y0 + h0 * f0
    f1 = np.empty(y0.shape[0])
    _rate(p, y1, mode, net, f1)
    d2 = _rms((f1 - f0) / scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** 0.2
    return min(100.0 * h0, h1, interval, max_step)


@_jit
def _next_mode(p, y, event, net):
    """lumped.integration.next_mode: the mode after a terminal contact event and the state
    after its impact (``y`` changed in place)."""
    if event == SEATS or event == HITS_TOP:
        y[2] = 0.0 if event == SEATS else p[TRAVEL]
        y[1], loss = impact(p, y[1], y[3])
        y[3] = 0.0
        y[4] += loss
        mode = SEATED if event == SEATS else AT_TOP
        evaluate_state(p, y, mode, net)
        return mode if net[REACTION] > 0.0 else FREE
    return FREE


# RODAS (Hairer & Wanner, Solving Ordinary Differential Equations II, 2nd ed. 1996, sec. IV.7,
# their code rodas.f, METH = 1): gamma, a_ij (stage arguments), c_ij (stage couplings, over h).
RODAS_GAMMA = 0.25
RODAS_A = ((1.544, 0.0, 0.0, 0.0),
           (0.9466785280815826, 0.2557011698983284, 0.0, 0.0),
           (3.314825187068521, 2.896124015972201, 0.9986419139977817, 0.0),
           (1.221224509226641, 6.019134481288629, 12.53708332932087, -0.6878860361058950))
RODAS_C = ((-5.6688, 0.0, 0.0, 0.0, 0.0),
           (-2.430093356833875, -0.2063599157091915, 0.0, 0.0, 0.0),
           (-0.1073529058151375, -9.594562251023355, -20.47028614809616, 0.0, 0.0),
           (7.496443313967647, -10.24680431464352, -33.99990352819905, 11.70890893206160, 0.0),
           (8.083246795921522, -7.981132988064893, -31.52159432874371, 16.31930543123136,
            -6.058818238834054))
RODAS_SAFETY, RODAS_GROWTH_MAX, RODAS_SHRINK_MAX = 0.9, 6.0, 5.0   # rodas.f's defaults
JACOBIAN_STEP = math.sqrt(np.finfo(float).eps)
TABLE_MISSES = 20
"""Attempts of one RODAS step whose stages leave the gas's table, each 5x shorter, before the
landing stops with LEAVES_TABLE (a stage of a long step may leave it where the solution does
not); so does a step shortened below round-off after such an attempt."""


@_jit
def _jacobian(p, y, f0, mode, atol, rtol, jac, y_shift, f_shift, net):
    """df/dy at ``y`` (``f0`` = f(y)) by forward differences into ``jac`` (column j: state j
    moved by sqrt(eps) of max(|y_j|, atol_j / rtol)); the quadratures (the dissipated energy,
    the heat given to the wall), which no rate depends on, have zero columns. The body's
    speed v enters only dx/dt = v and the lower chamber's dP2/dt = K_eff(P2) / V_2 (A v - ...)
    (:func:`_oil_rates`; the chambers' flows are pressure-driven), so its column is that
    formula's derivative, exact, without an evaluation."""
    n = y.shape[0]
    y_shift[:] = y
    for j in range(n):
        if j == 4 or (j == 6 and p[REAL_GAS] != 0.0):
            jac[:, j] = 0.0
            continue
        if j == 1:
            jac[:, j] = 0.0
            o = int(p[OIL_OFFSET])
            jac[0, j] = 1.0
            jac[o, j] = _oil_modulus(p, y[o]) / (p[LOWER_VOLUME0] - p[AREA] * y[0]) * p[AREA]
            continue
        delta = JACOBIAN_STEP * max(abs(y[j]), atol[j] / rtol)
        y_shift[j] = y[j] + delta
        delta = y_shift[j] - y[j]
        _rate(p, y_shift, mode, net, f_shift)
        for i in range(n):
            jac[i, j] = (f_shift[i] - f0[i]) / delta
        y_shift[j] = y[j]


@_jit
def _lu(a, pivots):
    """LU factorisation of ``a`` in place with partial pivoting; False when singular."""
    n = a.shape[0]
    for c in range(n):
        best = c
        for r in range(c + 1, n):
            if abs(a[r, c]) > abs(a[best, c]):
                best = r
        pivots[c] = best
        if a[best, c] == 0.0 or not math.isfinite(a[best, c]):
            return False
        if best != c:
            for j in range(n):
                a[c, j], a[best, j] = a[best, j], a[c, j]
        for r in range(c + 1, n):
            a[r, c] /= a[c, c]
            for j in range(c + 1, n):
                a[r, j] -= a[r, c] * a[c, j]
    return True


@_jit
def _lu_solve(a, pivots, b):
    """Solve a x = b in place (``a``, ``pivots`` from :func:`_lu`)."""
    n = a.shape[0]
    for c in range(n):                  # the row swaps first (they moved whole rows)
        b[c], b[pivots[c]] = b[pivots[c]], b[c]
    for c in range(n):
        for r in range(c + 1, n):
            b[r] -= a[r, c] * b[c]
    for r in range(n - 1, -1, -1):
        acc = b[r]
        for j in range(r + 1, n):
            acc -= a[r, j] * b[j]
        b[r] = acc / a[r, r]


@_jit
def _rosenbrock_step(p, y, f, mode, t, t_end, h_abs, min_step, rtol, atol, y_new, f_new, q,
                     work, pivots, stages, net):
    """One accepted step of RODAS (stiffly accurate, L-stable, order 4 with an embedded 3,
    rodas.f's step control) from (t, y), f = f(y), the Jacobian by differences once a step:
    (status, t_new, h, the next step's size); y_new, f_new = f(y_new) and the step's dense
    output ``q`` (the cubic Hermite interpolant of y and f at its ends, in :func:`_dense`'s
    form) filled."""
    n = y.shape[0]
    jac, lu, k = work[0], work[1], stages[:6]
    y_stage, f_stage = stages[6], stages[7]
    _jacobian(p, y, f, mode, atol, rtol, jac, y_stage, f_stage, net)
    if p[TABLE_FAILED] != 0.0:
        return LEAVES_TABLE, t, 0.0, h_abs
    rejected = False
    misses = 0
    while True:
        if h_abs < min_step:     # shortened to nothing: by the table's edge, or stuck
            return (LEAVES_TABLE if misses > 0 else STEP_TOO_SMALL), t, 0.0, h_abs
        t_new = min(t + h_abs, t_end)
        h = t_new - t
        for i in range(n):
            for j in range(n):
                lu[i, j] = -jac[i, j]
            lu[i, i] += 1.0 / (h * RODAS_GAMMA)
        solved = _lu(lu, pivots)
        if solved:
            k[0] = f
            _lu_solve(lu, pivots, k[0])
            for s in range(1, 6):
                for i in range(n):
                    acc = y[i]
                    if s < 5:
                        for j in range(s):
                            acc += RODAS_A[s - 1][j] * k[j, i]
                    else:
                        acc = y_new[i] + k[4, i]      # the fifth stage's argument plus k5
                    y_stage[i] = acc
                if s == 4:
                    y_new[:] = y_stage                 # kept for the sixth stage
                _rate(p, y_stage, mode, net, f_stage)
                if s == 5:
                    y_new[:] = y_stage
                for i in range(n):
                    acc = 0.0
                    for j in range(s):
                        acc += RODAS_C[s - 1][j] * k[j, i]
                    k[s, i] = f_stage[i] + acc / h
                _lu_solve(lu, pivots, k[s])
            norm = 0.0
            for i in range(n):
                y_new[i] += k[5, i]
                scale = atol[i] + max(abs(y[i]), abs(y_new[i])) * rtol
                norm += (k[5, i] / scale) ** 2
            norm = math.sqrt(norm / n)
        else:
            norm = np.inf
        if norm <= 1.0:
            _rate(p, y_new, mode, net, f_new)
            if not math.isfinite(f_new.sum()):
                norm = np.inf
        if p[TABLE_FAILED] != 0.0:       # a stage left the gas's table: a smaller step
            p[TABLE_FAILED] = 0.0
            norm = np.inf
            misses += 1
            if misses > TABLE_MISSES:
                return LEAVES_TABLE, t, 0.0, h_abs
        if norm <= 1.0:
            factor = max(1.0 / RODAS_GROWTH_MAX,
                         min(RODAS_SHRINK_MAX, norm ** 0.25 / RODAS_SAFETY))
            next_h = h / factor
            if rejected:
                next_h = min(next_h, h)
            for i in range(n):
                delta = (y_new[i] - y[i]) / h
                q[i, 0] = f[i]
                q[i, 1] = 3.0 * delta - 2.0 * f[i] - f_new[i]
                q[i, 2] = f[i] + f_new[i] - 2.0 * delta
                q[i, 3] = 0.0
            return RUNNING, t_new, h, next_h
        rejected = True
        if math.isfinite(norm):
            h_abs = h / max(1.0 / RODAS_GROWTH_MAX, min(RODAS_SHRINK_MAX,
                                                        norm ** 0.25 / RODAS_SAFETY))
        else:
            h_abs = h / RODAS_SHRINK_MAX


@_jit
def integrate_landing(p, y_start, mode, t_end, rtol, max_step, a_tab, b_tab, e_tab, p_tab,
                      atol_scale, out):
    """Integrate one landing from touchdown state ``y_start`` in ``mode`` to ``t_end`` (s) and
    fill ``out`` (the indices STATUS ...)."""
    out[:] = 0.0
    out[FORCE_MAX] = -np.inf
    for i in (P_GAS_MAX, P_LOWER_MAX, OVERLOAD_MAX, SPOOL_TRAVEL_MAX, SPOOL_SPEED_MAX):
        out[i] = -np.inf
    atol = rtol * atol_scale
    y = y_start.copy()
    n = y.shape[0]
    out[ENERGY0] = mechanical_energy(p, 0.0, y[1], y[2], 0.0)
    net = np.empty(NET_SIZE)
    scratch = np.empty(NET_SIZE)
    k = np.empty((7, n))
    y_new, y_event, f = np.empty(n), np.empty(n), np.empty(n)
    q = np.empty((n, 4))
    stiff = p[OIL] != 0.0
    work, pivots = np.empty((3, n, n)), np.empty(n, dtype=np.int64)
    stages = np.empty((8, n))
    g_old, g_new, roots = np.empty(6), np.empty(6), np.empty(6)
    start, end = np.empty(PEAK_COUNT), np.empty(PEAK_COUNT)
    t = 0.0
    status = RUNNING
    for _segment in range(MAX_SEGMENTS):
        _sample_state(p, t, y, mode, net, out)
        _rate(p, y, mode, net, f)
        _peak_values(p, y, mode, net, start)
        for e in range(6):
            g_old[e] = _event_value(p, e, y, mode, net)
        h_abs = _initial_step(p, t, y, f, mode, t_end, max_step, rtol, atol, scratch)
        ended = -1
        while status == RUNNING:
            min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
            h_abs = min(h_abs, max_step)
            h_abs = max(h_abs, min_step)
            if stiff:
                status, t_new, h, h_abs = _rosenbrock_step(
                    p, y, f, mode, t, t_end, h_abs, min_step, rtol, atol, y_new, k[6], q,
                    work, pivots, stages, net)
            else:
                rejected = False
                while True:
                    if h_abs < min_step:
                        status = STEP_TOO_SMALL
                        break
                    t_new = min(t + h_abs, t_end)
                    h = t_new - t
                    k[0] = f
                    for s in range(1, 6):
                        for i in range(n):
                            acc = 0.0
                            for j in range(s):
                                acc += a_tab[s, j] * k[j, i]
                            y_new[i] = y[i] + h * acc
                        _rate(p, y_new, mode, net, k[s])
                    for i in range(n):
                        acc = 0.0
                        for j in range(6):
                            acc += b_tab[j] * k[j, i]
                        y_new[i] = y[i] + h * acc
                    _rate(p, y_new, mode, net, k[6])
                    norm = 0.0
                    for i in range(n):
                        err = 0.0
                        for j in range(7):
                            err += e_tab[j] * k[j, i]
                        scale = atol[i] + max(abs(y[i]), abs(y_new[i])) * rtol
                        norm += (h * err / scale) ** 2
                    norm = math.sqrt(norm / n)
                    if p[TABLE_FAILED] != 0.0:
                        status = LEAVES_TABLE
                        break
                    if norm < 1.0:
                        factor = 10.0 if norm == 0.0 else min(10.0, 0.9 * norm ** -0.2)
                        if rejected:
                            factor = min(1.0, factor)
                        h_abs *= factor
                        break
                    h_abs *= max(0.2, 0.9 * norm ** -0.2)
                    rejected = True
            if status != RUNNING:
                break
            out[STEPS] += 1.0
            for i in range(n):
                if not math.isfinite(y_new[i]):
                    status = NOT_FINITE
            if p[SPLIT_FAILED] != 0.0:
                status = SPLIT_FAILS
            if status != RUNNING:
                break
            # dense output of the step: Q = K^T P (the stiff step's is its own, filled)
            for i in range(n if not stiff else 0):
                for j in range(4):
                    acc = 0.0
                    for s in range(7):
                        acc += k[s, i] * p_tab[s, j]
                    q[i, j] = acc
            # the events whose functions changed sign over the step (solve_ivp's rule)
            first_terminal, t_terminal = -1, np.inf
            for e in range(6):
                g_new[e] = _event_value(p, e, y_new, mode, net)
                roots[e] = np.nan
                if not _watched(e, mode):
                    continue
                up = g_old[e] <= 0.0 and g_new[e] >= 0.0
                down = g_old[e] >= 0.0 and g_new[e] <= 0.0
                if (EVENT_DIRECTIONS[e] > 0.0 and up) or (EVENT_DIRECTIONS[e] < 0.0 and down):
                    roots[e] = _locate(p, e, mode, t, y, h, q, t, t_new, g_old[e], g_new[e],
                                       y_event, scratch)
                elif e >= BOTTOM_OUT and (min(abs(g_old[e]), abs(g_new[e]))
                                          < abs(g_new[e] - g_old[e])):
                    roots[e] = _dip(p, e, mode, t, y, h, q, g_old[e], y_event, scratch)
            if not math.isnan(roots[MAX_STROKE]) and math.isnan(roots[BOTTOM_OUT]):
                # the stroke may pass the end and turn back inside one step: no sign change of
                # the end's event at the step's ends, but the maximum stroke lies beyond it
                _dense(y, h, q, (roots[MAX_STROKE] - t) / h, y_event)
                g_turn = _event_value(p, BOTTOM_OUT, y_event, mode, scratch)
                if g_turn >= 0.0 and g_old[BOTTOM_OUT] <= 0.0:
                    roots[BOTTOM_OUT] = _locate(p, BOTTOM_OUT, mode, t, y, h, q, t,
                                                roots[MAX_STROKE], g_old[BOTTOM_OUT], g_turn,
                                                y_event, scratch)
            for e in range(BOTTOM_OUT, 6):
                if not math.isnan(roots[e]) and roots[e] < t_terminal:
                    first_terminal, t_terminal = e, roots[e]
            for e in range(2):      # recorded events up to the first terminal one
                if math.isnan(roots[e]) or roots[e] > t_terminal:
                    continue
                _dense(y, h, q, (roots[e] - t) / h, y_event)
                if e == MAX_STROKE and out[MS_FOUND] == 0.0:
                    out[MS_FOUND], out[MS_T] = 1.0, roots[e]
                    _store_state(y_event, out, MS_X, MS_EXTRA)
                if e == VALVE_OPENS and out[VALVE_FOUND] == 0.0:
                    out[VALVE_FOUND], out[VALVE_T] = 1.0, roots[e]
                _sample_state(p, roots[e], y_event, mode, scratch, out)
            if first_terminal >= 0:
                theta_end = (t_terminal - t) / h
                _dense(y, h, q, theta_end, y_new)
                evaluate_state(p, y_new, mode, net)
                _peak_values(p, y_new, mode, net, end)
                _locate_peaks(p, mode, t, y, h, q, theta_end, start, end, out, y_event,
                              scratch)
                if out[MS_FOUND] == 0.0:     # the work is needed only without one
                    out[WORK] += _step_work(p, mode, y, h, q, theta_end, start[0], end[0],
                                            y_new[1], y_event, scratch)
                t = t_terminal
                y[:] = y_new
                _sample_state(p, t, y, mode, net, out)
                ended = first_terminal
                if ended == BOTTOM_OUT:
                    status = BOTTOMED_OUT
                break
            _peak_values(p, y_new, mode, net, end)
            _locate_peaks(p, mode, t, y, h, q, 1.0, start, end, out, y_event, scratch)
            if out[MS_FOUND] == 0.0:
                out[WORK] += _step_work(p, mode, y, h, q, 1.0, start[0], end[0], y_new[1],
                                        y_event, scratch)
            _sample(p, t_new, y_new, net, out)
            start[:] = end
            t = t_new
            y[:] = y_new
            f[:] = k[6]
            g_old[:] = g_new
            if t >= t_end:
                status = REACHED_END
            if out[STEPS] > MAX_STEPS:
                status = TOO_MANY_STEPS
        if status != RUNNING:
            break
        mode = _next_mode(p, y, ended, scratch)
    else:
        status = CHATTERS
    out[STATUS], out[T_LAST], out[MODE_LAST] = status, t, mode
    _store_state(y, out, X_LAST, X_EXTRA)


@_jit
def _store_state(y, out, first, first_extra):
    """State ``y`` into ``out``: its five at ``first``, the physical model's at
    ``first_extra``."""
    for i in range(5):
        out[first + i] = y[i]
    for i in range(5, y.shape[0]):
        out[first_extra + i - 5] = y[i]


@_jit
def integrate_many(params, table, y_start, modes, t_end, rtol, max_step, a_tab, b_tab, e_tab,
                   p_tab, atol_scale):
    """Every landing of the batch (one row of ``params`` and ``y_start`` each, the same state
    size; ``table``: the real gas's, :mod:`lumped.gas_table`, or empty); the OUT_SIZE results
    of each, one row per landing."""
    n = params.shape[0]
    out = np.empty((n, OUT_SIZE))
    for i in range(n):
        p = np.concatenate((params[i], table))
        integrate_landing(p, y_start[i], modes[i], t_end[i], rtol[i], max_step[i],
                          a_tab, b_tab, e_tab, p_tab, atol_scale, out[i])
    return out


def tableau() -> tuple[np.ndarray, ...]:
    """Dormand-Prince 5(4) as scipy's RK45 holds it: A (6 x 6, padded), B, E, P (the nodes C
    are not needed: the equations do not depend on time)."""
    a = np.zeros((6, 6))
    a[:, :5] = RK45.A
    return (a, np.asarray(RK45.B, float), np.asarray(RK45.E, float), np.asarray(RK45.P, float))


numba.config.CACHE_DIR = _NUMBA_CACHE_DIR      # the cached functions above keep their folder
