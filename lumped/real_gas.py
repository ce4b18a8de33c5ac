"""Real-gas nitrogen and its heat exchange with the wall: the physical model's gas spring.

Nitrogen's properties come from the reference equation of state of Span, Lemmon, Jacobsen,
Wagner & Yokozeki (2000), J. Phys. Chem. Ref. Data 29, 1361, as CoolProp implements it (fluid
"Nitrogen", backend "HEOS"), through one reused low-level ``AbstractState`` (about 5 us per
state instead of about 80 us for ``PropsSI``).

The gas state is (density, temperature); a closed charge of mass m in a volume V(t) has
density m / V, and its temperature obeys the energy equation of the thermal time-constant model
of Pourmovahed & Otis (1990), J. Dyn. Sys. Meas. Control 112, 115:

    m c_v dT/dt = -T (dp/dT)_v dV/dt + (m c_v / tau) (T_w - T).

Derivation: the first law for the closed charge, dU = dQ - p dV, with U = m u(T, v), v = V / m,
and du = c_v dT + (du/dv)_T dv where (du/dv)_T = T (dp/dT)_v - p (from the Maxwell relation
(ds/dv)_T = (dp/dT)_v), gives m c_v dT + [T (dp/dT)_v - p] dV = dQ - p dV; the p dV terms cancel.
The wall heat flow is dQ/dt = h A (T_w - T), written with the thermal time constant
tau = m c_v / (h A). Both c_v and (dp/dT)_v are the real gas's at (rho, T); tau -> infinity is
the isentrope, tau -> 0 the isotherm at T_w.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

from lumped.errors import ParameterError

FLUID = "Nitrogen"
BACKEND = "HEOS"
# The range of Span et al. (2000)'s equation of state for nitrogen (the triple point to 2000 K,
# up to 2.2 GPa), as CoolProp states it (Tmin, Tmax, pmax; a test keeps them equal).
TEMPERATURE_MIN_K = 63.151
TEMPERATURE_MAX_K = 2000.0
PRESSURE_MAX_Pa = 2.2e9


@functools.cache
def _coolprop():
    """CoolProp's constants and one nitrogen state object, reused (building one costs
    milliseconds, updating it microseconds), loaded on first use."""
    # CoolProp takes about 2.5 s to import: only a real-gas model loads it
    import CoolProp
    from CoolProp import CoolProp as constants
    return constants, CoolProp.AbstractState(BACKEND, FLUID)


def _nitrogen():
    return _coolprop()[1]


def _constants():
    return _coolprop()[0]


@dataclass(frozen=True)
class GasProperties:
    """Nitrogen at one (density, temperature) state, SI units.

    Attributes
    ----------
    pressure_Pa : float
        p in Pa.
    pressure_temperature_slope_Pa_K : float
        (dp/dT) at constant density in Pa/K.
    isochoric_heat_capacity_J_kg_K : float
        c_v in J/(kg K).
    internal_energy_J_kg : float
        u in J/kg (CoolProp's reference state).
    pressure_density_slope_Pa_m3_kg : float
        (dp/drho) at constant temperature in Pa m^3/kg.
    """

    pressure_Pa: float
    pressure_temperature_slope_Pa_K: float
    isochoric_heat_capacity_J_kg_K: float
    internal_energy_J_kg: float
    pressure_density_slope_Pa_m3_kg: float


def _require_positive(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ParameterError(f"{name} must be a positive finite number, got {value!r}")
    return value


def _require_time_constant(value: float) -> float:
    """tau in s: positive, ``math.inf`` allowed (adiabatic)."""
    tau = float(value)
    if math.isnan(tau) or tau <= 0.0:
        raise ParameterError(f"time_constant_s must be positive (inf: adiabatic), got {tau!r}")
    return tau


def _update(density_kg_m3: float, temperature_K: float) -> None:
    """Set the shared state to (rho, T), refusing states outside the equation of state's range
    (CoolProp itself returns numbers there, not errors)."""
    rho = _require_positive("density_kg_m3", density_kg_m3)
    temperature = _require_positive("temperature_K", temperature_K)
    if not TEMPERATURE_MIN_K <= temperature <= TEMPERATURE_MAX_K:
        raise ParameterError(f"temperature_K must lie in [{TEMPERATURE_MIN_K}, "
                             f"{TEMPERATURE_MAX_K}] K for {FLUID}, got {temperature!r}")
    _nitrogen().update(_constants().DmassT_INPUTS, rho, temperature)
    if not 0.0 < _nitrogen().p() <= PRESSURE_MAX_Pa:
        raise ParameterError(f"density_kg_m3={rho!r} at temperature_K={temperature!r} gives a "
                             f"pressure outside (0, {PRESSURE_MAX_Pa:.3g}] Pa for {FLUID}")


def pressure_Pa(density_kg_m3: float, temperature_K: float) -> float:
    """Pressure of nitrogen at density ``density_kg_m3`` (kg/m^3) and temperature
    ``temperature_K`` (K), in Pa (Span et al. 2000 via CoolProp)."""
    _update(density_kg_m3, temperature_K)
    return _nitrogen().p()


def gas_properties(density_kg_m3: float, temperature_K: float) -> GasProperties:
    """Pressure, (dp/dT)_rho, c_v and u of nitrogen at (rho in kg/m^3, T in K)."""
    _update(density_kg_m3, temperature_K)
    return GasProperties(
        pressure_Pa=_nitrogen().p(),
        pressure_temperature_slope_Pa_K=_nitrogen().first_partial_deriv(
            _constants().iP, _constants().iT, _constants().iDmass),
        isochoric_heat_capacity_J_kg_K=_nitrogen().cvmass(),
        internal_energy_J_kg=_nitrogen().umass(),
        pressure_density_slope_Pa_m3_kg=_nitrogen().first_partial_deriv(
            _constants().iP, _constants().iDmass, _constants().iT))


def density_kg_m3(pressure_Pa: float, temperature_K: float) -> float:
    """Density of nitrogen at ``pressure_Pa`` (Pa) and ``temperature_K`` (K), in kg/m^3."""
    p = _require_positive("pressure_Pa", pressure_Pa)
    temperature = _require_positive("temperature_K", temperature_K)
    if not TEMPERATURE_MIN_K <= temperature <= TEMPERATURE_MAX_K or p > PRESSURE_MAX_Pa:
        raise ParameterError(f"nitrogen at pressure_Pa={p!r}, temperature_K={temperature!r} lies "
                             "outside the equation of state's range")
    _nitrogen().update(_constants().PT_INPUTS, p, temperature)
    return _nitrogen().rhomass()


def isentropic_pressure_density_slope_Pa_m3_kg(properties: GasProperties, density_kg_m3: float,
                                               temperature_K: float) -> float:
    """(dp/drho) at constant entropy (the speed of sound squared), in Pa m^3/kg:
    (dp/drho)_T + T (dp/dT)_rho^2 / (rho^2 c_v), from ds = (c_v / T) dT - (dp/dT)_rho drho /
    rho^2 = 0."""
    slope_t = properties.pressure_temperature_slope_Pa_K
    return (properties.pressure_density_slope_Pa_m3_kg + temperature_K * slope_t * slope_t
            / (density_kg_m3 * density_kg_m3 * properties.isochoric_heat_capacity_J_kg_K))


def compression_heating_rate_K_s(properties: GasProperties, density_kg_m3: float,
                                 temperature_K: float, volume_rate_per_volume_1_s: float) -> float:
    """Temperature rate of the work term, -T (dp/dT)_v (dV/dt / V) / (rho c_v), in K/s."""
    return (-temperature_K * properties.pressure_temperature_slope_Pa_K
            * volume_rate_per_volume_1_s
            / (density_kg_m3 * properties.isochoric_heat_capacity_J_kg_K))


def wall_cooling_rate_K_s(temperature_K: float, wall_temperature_K: float,
                          time_constant_s: float) -> float:
    """Temperature rate of the heat to the wall, (T_w - T) / tau, in K/s (0 for tau = inf)."""
    return (wall_temperature_K - temperature_K) / time_constant_s


def temperature_rate_K_s(density_kg_m3: float, temperature_K: float,
                         volume_rate_per_volume_1_s: float, wall_temperature_K: float,
                         time_constant_s: float) -> float:
    """Right-hand side dT/dt of the gas energy equation (Pourmovahed & Otis 1990).

    dT/dt = -T (dp/dT)_v (dV/dt / V) / (rho c_v) + (T_w - T) / tau, the module's energy
    equation divided by m c_v with m = rho V; the density follows d rho/dt = -rho (dV/dt) / V.

    Parameters
    ----------
    density_kg_m3, temperature_K : float
        Gas state: density in kg/m^3, temperature in K.
    volume_rate_per_volume_1_s : float
        (dV/dt) / V in 1/s (negative while compressed).
    wall_temperature_K : float
        Wall temperature T_w in K.
    time_constant_s : float
        Thermal time constant tau = m c_v / (h A) in s; ``math.inf`` for an adiabatic gas.

    Returns
    -------
    float
        dT/dt in K/s.
    """
    rate = float(volume_rate_per_volume_1_s)
    if not math.isfinite(rate):
        raise ParameterError(f"volume_rate_per_volume_1_s must be finite, got {rate!r}")
    wall = _require_positive("wall_temperature_K", wall_temperature_K)
    tau = _require_time_constant(time_constant_s)
    properties = gas_properties(density_kg_m3, temperature_K)
    return (compression_heating_rate_K_s(properties, density_kg_m3, temperature_K, rate)
            + wall_cooling_rate_K_s(temperature_K, wall, tau))


def heat_to_wall_W(mass_kg: float, temperature_K: float, density_kg_m3: float,
                   wall_temperature_K: float, time_constant_s: float) -> float:
    """Heat flow from the gas to the wall, m c_v (T - T_w) / tau, in W (c_v at (rho, T); zero for
    tau = inf)."""
    properties = gas_properties(density_kg_m3, temperature_K)
    return heat_flow_kernel(_require_positive("mass_kg", mass_kg), properties, temperature_K,
                            _require_positive("wall_temperature_K", wall_temperature_K),
                            _require_time_constant(time_constant_s))


def heat_flow_kernel(mass_kg: float, properties: GasProperties, temperature_K: float,
                     wall_temperature_K: float, time_constant_s: float) -> float:
    """Unchecked kernel of :func:`heat_to_wall_W`: -m c_v (T_w - T) / tau, in W."""
    return (-mass_kg * properties.isochoric_heat_capacity_J_kg_K
            * wall_cooling_rate_K_s(temperature_K, wall_temperature_K, time_constant_s))


PROCESSES = ("isentrope", "isotherm")


def column_density_kg_m3(initial_pressure_Pa: float, temperature_K: float, pressure_Pa: float,
                         process: str) -> float:
    """Density of a charge of nitrogen at (``initial_pressure_Pa``, ``temperature_K``) brought to
    ``pressure_Pa`` along ``process``: "isentrope" (adiabatic, reversible) or "isotherm" (at
    the initial temperature), kg/m^3."""
    if process not in PROCESSES:
        raise ParameterError(f"process must be one of {', '.join(PROCESSES)}, got {process!r}")
    p0 = _require_positive("initial_pressure_Pa", initial_pressure_Pa)
    p = _require_positive("pressure_Pa", pressure_Pa)
    if process == "isotherm":
        return density_kg_m3(p, temperature_K)
    density_kg_m3(p0, temperature_K)                      # checks the initial state's range
    entropy = _nitrogen().smass()
    _nitrogen().update(_constants().PSmass_INPUTS, p, entropy)
    return _nitrogen().rhomass()


def column_length_m(initial_pressure_Pa: float, temperature_K: float, stroke_m: float,
                    pressure_Pa: float, process: str, oil_volume_change_m3: float = 0.0,
                    area_m2: float = 1.0) -> float:
    """Gas column l_a0 in m of a constant-area charge that reaches ``pressure_Pa`` at the stroke
    ``stroke_m`` (m) along ``process`` (:func:`column_density_kg_m3`).

    The stroke displaces the gas's volume change and, with compressible oil, the oil's own
    compression ``oil_volume_change_m3`` (m^3, on ``area_m2``): A x = A l (1 - rho_0 / rho) +
    dV_oil, so l = (x - dV_oil / A) / (1 - rho_0 / rho) (the ideal isotherm: x / (1 - P0/p)).
    """
    x = _require_positive("stroke_m", stroke_m)
    rho_0 = density_kg_m3(initial_pressure_Pa, temperature_K)
    rho = column_density_kg_m3(initial_pressure_Pa, temperature_K, pressure_Pa, process)
    return (x - float(oil_volume_change_m3) / _require_positive("area_m2", area_m2)) / (
        1.0 - rho_0 / rho)



def isentrope_state(initial_pressure_Pa: float, temperature_K: float,
                    density: float, entropy_drop_J_kg_K: float = 0.0) -> tuple[float, float]:
    """(pressure in Pa, temperature in K) of nitrogen compressed from (``initial_pressure_Pa``,
    ``temperature_K``) along its isentrope to ``density`` (kg/m^3); with
    ``entropy_drop_J_kg_K`` the state at that density whose specific entropy lies that much
    below the start's (a gas that gave heat q to a wall at temperatures T: ds = -dq / T)."""
    density_kg_m3(initial_pressure_Pa, temperature_K)      # sets (and checks) the start
    entropy = _nitrogen().smass() - float(entropy_drop_J_kg_K)
    _nitrogen().update(_constants().DmassSmass_INPUTS,
                     _require_positive("density", density), entropy)
    return _nitrogen().p(), _nitrogen().T()
