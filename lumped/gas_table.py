"""Real-gas nitrogen tabulated for compiled code: the properties :mod:`lumped.real_gas` takes
from CoolProp (Span et al. 2000), on a grid in (ln rho, ln T), interpolated by bicubic Hermite
patches whose node derivatives are CoolProp's own.

CoolProp cannot be called from numba; the batched engine (:mod:`lumped.compiled`) reads the
gas from this table instead. Tabulated (:data:`QUANTITIES`): the pressure p, its temperature
slope (dp/dT)_rho, the isochoric heat capacity c_v, the internal energy u and the isothermal
slope (dp/drho)_T (for the isentropic stiffness of compressible oil's gas), each with its
derivatives in ln rho and ln T at the nodes (CoolProp's analytic first derivatives; the cross
derivative by a central difference of the analytic ln rho-derivative in T). The bicubic
Hermite patch is exact for bicubics and its error falls as the fourth power of the spacing:
at :data:`DEFAULT_NODES` it stays below 1e-7 of each quantity over the table (4e-8 seen)
(tests/lumped/test_gas_table.py, against CoolProp at off-grid points).

A table covers a rectangle in (rho, T) (:func:`charge_bounds` derives it from the charge and
the stroke with margins); outside it :func:`lookup_kernel` returns NaN, which the engine turns
into a clear error, never an extrapolation.

Layout of the flat table array: HEADER_SIZE entries (ln rho of the first node, its spacing,
the node count; the same for ln T), then for each quantity, node (i in ln rho, j in T) the four
numbers f, f_s, f_t, f_st of the unit cell (derivatives times the spacings).
"""
from __future__ import annotations

import functools
import math

import numpy as np

from lumped import real_gas
from lumped.errors import ParameterError

(PRESSURE, PRESSURE_TEMPERATURE_SLOPE, HEAT_CAPACITY, INTERNAL_ENERGY,
 PRESSURE_DENSITY_SLOPE) = range(5)
QUANTITIES = ("pressure_Pa", "pressure_temperature_slope_Pa_K",
              "isochoric_heat_capacity_J_kg_K", "internal_energy_J_kg",
              "pressure_density_slope_Pa_m3_kg")
"""What the table holds, by index (:class:`lumped.real_gas.GasProperties`' names)."""
LN_RHO_LO, LN_RHO_STEP, N_RHO, LN_T_LO, LN_T_STEP, N_T = range(6)
HEADER_SIZE = 6
DEFAULT_NODES = (241, 81)
"""Nodes in ln rho and in ln T."""
CROSS_STEP_K = 1e-3
"""Temperature step of the cross derivative's central difference, K (its truncation error
is 1e-7 K^2 of the third derivative; its round-off 1e-13 of the quantity over 1e-3)."""

# Margins of :func:`charge_bounds` around a landing's (rho, T).
DENSITY_LOW_FACTOR = 0.6
"""rho_min = this x the touchdown density (the rebound expands the gas past touchdown)."""
END_VOLUME_FACTOR = 0.7
"""The smallest gas volume tabulated, as a fraction of the one at the end of stroke (a
Runge-Kutta stage may look past the end of stroke before the event stops the landing)."""
TEMPERATURE_LOW_FACTOR = 0.7
"""T_min = this x the wall's temperature (the expansion after heat loss cools the gas below
the wall)."""
TEMPERATURE_HIGH_FACTOR = 1.25
"""T_max = this x the isentrope's temperature at rho_max (heat loss only cools it)."""


def _cell_values(state, constants, quantity: int) -> tuple[float, float, float]:
    """(f, df/drho at T, df/dT at rho) of ``quantity`` at CoolProp's current state."""
    c = constants
    if quantity == PRESSURE:
        return (state.p(), state.first_partial_deriv(c.iP, c.iDmass, c.iT),
                state.first_partial_deriv(c.iP, c.iT, c.iDmass))
    if quantity == PRESSURE_TEMPERATURE_SLOPE:
        return (state.first_partial_deriv(c.iP, c.iT, c.iDmass),
                state.second_partial_deriv(c.iP, c.iT, c.iDmass, c.iDmass, c.iT),
                state.second_partial_deriv(c.iP, c.iT, c.iDmass, c.iT, c.iDmass))
    if quantity == HEAT_CAPACITY:
        return (state.cvmass(), state.first_partial_deriv(c.iCvmass, c.iDmass, c.iT),
                state.first_partial_deriv(c.iCvmass, c.iT, c.iDmass))
    if quantity == INTERNAL_ENERGY:
        return (state.umass(), state.first_partial_deriv(c.iUmass, c.iDmass, c.iT),
                state.first_partial_deriv(c.iUmass, c.iT, c.iDmass))
    return (state.first_partial_deriv(c.iP, c.iDmass, c.iT),
            state.second_partial_deriv(c.iP, c.iDmass, c.iT, c.iDmass, c.iT),
            state.second_partial_deriv(c.iP, c.iDmass, c.iT, c.iT, c.iDmass))


def _node(state, constants, rho: float, temperature: float) -> np.ndarray:
    """(quantity, 4) of one node: f and its derivatives in ln rho, ln T and both (rho f_rho,
    T f_T, rho T f_rhoT)."""
    out = np.empty((len(QUANTITIES), 4))
    slopes = []
    for dt in (-CROSS_STEP_K, CROSS_STEP_K):
        state.update(constants.DmassT_INPUTS, rho, temperature + dt)
        slopes.append([_cell_values(state, constants, q)[1] for q in range(len(QUANTITIES))])
    state.update(constants.DmassT_INPUTS, rho, temperature)
    for q in range(len(QUANTITIES)):
        f, f_rho, f_t = _cell_values(state, constants, q)
        cross = (slopes[1][q] - slopes[0][q]) / (2.0 * CROSS_STEP_K)
        out[q] = (f, rho * f_rho, temperature * f_t, rho * temperature * cross)
    return out


@functools.lru_cache(maxsize=8)
def build_table(density_min_kg_m3: float, density_max_kg_m3: float, temperature_min_K: float,
                temperature_max_K: float, nodes: tuple[int, int] = DEFAULT_NODES
                ) -> np.ndarray:
    """The flat table (module docstring) over [rho_min, rho_max] x [T_min, T_max] (kg/m^3, K)
    with ``nodes`` nodes in ln rho and T (cached: a batch builds each table once).

    Raises
    ------
    ParameterError
        The rectangle is empty or leaves the equation of state's range
        (:mod:`lumped.real_gas`).
    """
    if not 0.0 < density_min_kg_m3 < density_max_kg_m3 or not (
            real_gas.TEMPERATURE_MIN_K <= temperature_min_K < temperature_max_K
            <= real_gas.TEMPERATURE_MAX_K):
        raise ParameterError(
            f"the real-gas table's range rho = [{density_min_kg_m3:g}, {density_max_kg_m3:g}] "
            f"kg/m^3, T = [{temperature_min_K:g}, {temperature_max_K:g}] K is empty or leaves "
            f"nitrogen's equation of state ([{real_gas.TEMPERATURE_MIN_K}, "
            f"{real_gas.TEMPERATURE_MAX_K}] K)")
    n_rho, n_t = (int(n) for n in nodes)
    ln_lo, ln_hi = math.log(density_min_kg_m3), math.log(density_max_kg_m3)
    ln_t_lo, ln_t_hi = math.log(temperature_min_K), math.log(temperature_max_K)
    ln_step, t_step = (ln_hi - ln_lo) / (n_rho - 1), (ln_t_hi - ln_t_lo) / (n_t - 1)
    # the corner of the highest density and temperature has the highest pressure
    real_gas.pressure_Pa(density_max_kg_m3, temperature_max_K)   # checks it lies in range
    constants, state = _state()
    data = np.empty((len(QUANTITIES), n_rho, n_t, 4))
    for i in range(n_rho):
        rho = math.exp(ln_lo + i * ln_step)
        for j in range(n_t):
            data[:, i, j] = _node(state, constants, rho, math.exp(ln_t_lo + j * t_step))
    data[:, :, :, 1] *= ln_step
    data[:, :, :, 2] *= t_step
    data[:, :, :, 3] *= ln_step * t_step
    header = np.array([ln_lo, ln_step, n_rho, ln_t_lo, t_step, n_t], dtype=float)
    table = np.concatenate([header, data.ravel()])
    table.flags.writeable = False
    return table


def _state():
    """CoolProp's constants and a nitrogen state of this module's own (not real_gas's shared
    one, whose state the table's sweep would move)."""
    import CoolProp
    from CoolProp import CoolProp as constants
    return constants, CoolProp.AbstractState(real_gas.BACKEND, real_gas.FLUID)


def _hermite(s: float) -> tuple[float, float, float, float]:
    """The cubic Hermite basis on [0, 1] at ``s``: value at 0, slope at 0, value at 1, slope
    at 1."""
    s2 = s * s
    s3 = s2 * s
    return 2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, 3.0 * s2 - 2.0 * s3, s3 - s2


def lookup_kernel(table, quantity: int, density_kg_m3: float, temperature_K: float) -> float:
    """``quantity`` (:data:`QUANTITIES`' index) of nitrogen at (rho, T) by the table's bicubic
    Hermite patch, SI; NaN outside the table (unchecked kernel, compiled by lumped.compiled)."""
    n_rho, n_t = int(table[N_RHO]), int(table[N_T])
    u = (math.log(density_kg_m3) - table[LN_RHO_LO]) / table[LN_RHO_STEP]
    w = (math.log(temperature_K) - table[LN_T_LO]) / table[LN_T_STEP]
    if not (0.0 <= u <= n_rho - 1.0 and 0.0 <= w <= n_t - 1.0):
        return math.nan
    i = min(int(u), n_rho - 2)
    j = min(int(w), n_t - 2)
    s, t = u - i, w - j
    hs0, hs1, hs2, hs3 = _hermite(s)
    ht0, ht1, ht2, ht3 = _hermite(t)
    value = 0.0
    for a in range(2):
        ws0, ws1 = (hs0, hs1) if a == 0 else (hs2, hs3)
        for b in range(2):
            wt0, wt1 = (ht0, ht1) if b == 0 else (ht2, ht3)
            k = HEADER_SIZE + (((quantity * n_rho) + i + a) * n_t + j + b) * 4
            value += (ws0 * wt0 * table[k] + ws1 * wt0 * table[k + 1]
                      + ws0 * wt1 * table[k + 2] + ws1 * wt1 * table[k + 3])
    return value


def charge_bounds(mass_kg: float, volume0_m3: float, volume_end_m3: float,
                  wall_temperature_K: float, initial_pressure_Pa: float
                  ) -> tuple[float, float, float, float]:
    """(rho_min, rho_max, T_min, T_max) of a table for a charge of ``mass_kg`` filling
    ``volume0_m3`` at touchdown and ``volume_end_m3`` at the end of stroke (m^3), at the wall's
    temperature and ``initial_pressure_Pa`` at touchdown, with this module's margins."""
    rho_0 = mass_kg / volume0_m3
    rho_max = mass_kg / (END_VOLUME_FACTOR * volume_end_m3)
    _, t_isentrope = real_gas.isentrope_state(initial_pressure_Pa, wall_temperature_K, rho_max)
    return (DENSITY_LOW_FACTOR * rho_0, rho_max,
            max(TEMPERATURE_LOW_FACTOR * wall_temperature_K, real_gas.TEMPERATURE_MIN_K),
            min(TEMPERATURE_HIGH_FACTOR * t_isentrope, real_gas.TEMPERATURE_MAX_K))


def union_bounds(bounds) -> tuple[float, float, float, float]:
    """The smallest rectangle holding every (rho_min, rho_max, T_min, T_max) of ``bounds``."""
    bounds = np.asarray(list(bounds), dtype=float)
    return (float(bounds[:, 0].min()), float(bounds[:, 1].max()), float(bounds[:, 2].min()),
            float(bounds[:, 3].max()))
