"""lumped.gas_table: the tabulated nitrogen against CoolProp itself (lumped.real_gas, Span et
al. 2000) at random off-grid states, and its edges: NaN outside, refused ranges."""
import math

import numpy as np
import pytest

from lumped import gas_table, real_gas
from lumped.errors import ParameterError

TABLE_ACCURACY = 1e-7
"""lumped.gas_table's bound on the interpolation error, relative to each quantity."""


@pytest.fixture(scope="module")
def bounds():
    """The table of data/buffer_physical.toml's charge (2 MPa at 293.15 K in A_eff x l_a0)
    over its rigid stroke to the end (0.215 m)."""
    area, column = 0.01915691, 0.2268783
    rho = real_gas.density_kg_m3(2.0e6, 293.15)
    return gas_table.charge_bounds(rho * area * column, area * column,
                                   area * (column - 0.215), 293.15, 2.0e6)


def test_table_matches_coolprop_between_its_nodes(bounds):
    table = gas_table.build_table(*bounds)
    rng = np.random.default_rng(31)
    for _ in range(1500):
        rho = math.exp(rng.uniform(math.log(bounds[0]), math.log(bounds[1])))
        temperature = rng.uniform(bounds[2], bounds[3])
        exact = real_gas.gas_properties(rho, temperature)
        for index, name in enumerate(gas_table.QUANTITIES):
            value = getattr(exact, name)
            # u is counted from CoolProp's reference state: its scale is c_v T
            scale = (abs(value) if name != "internal_energy_J_kg"
                     else exact.isochoric_heat_capacity_J_kg_K * temperature)
            got = gas_table.lookup_kernel(table, index, rho, temperature)
            assert abs(got - value) <= TABLE_ACCURACY * scale, (name, rho, temperature)


def test_table_is_exact_at_its_nodes(bounds):
    """At a node the patch returns CoolProp's value itself (to round-off of exp/log)."""
    table = gas_table.build_table(*bounds)
    rho = math.exp(table[gas_table.LN_RHO_LO] + 7 * table[gas_table.LN_RHO_STEP])
    temperature = math.exp(table[gas_table.LN_T_LO] + 5 * table[gas_table.LN_T_STEP])
    exact = real_gas.gas_properties(rho, temperature)
    assert gas_table.lookup_kernel(table, gas_table.PRESSURE, rho, temperature) == \
        pytest.approx(exact.pressure_Pa, rel=1e-12)


def test_outside_the_table_is_nan_not_extrapolated(bounds):
    table = gas_table.build_table(*bounds)
    rho_min, rho_max, t_min, t_max = bounds
    middle_rho, middle_t = math.sqrt(rho_min * rho_max), 0.5 * (t_min + t_max)
    for rho, temperature in ((rho_max * 1.001, middle_t), (rho_min * 0.999, middle_t),
                             (middle_rho, t_max * 1.001), (middle_rho, t_min * 0.999)):
        assert math.isnan(gas_table.lookup_kernel(table, gas_table.PRESSURE, rho, temperature))


def test_bounds_hold_the_isentrope_to_the_end_of_stroke(bounds):
    """The adiabatic gas at the end of stroke (the hottest state a landing can reach) and the
    touchdown state lie inside the table."""
    area, column = 0.01915691, 0.2268783
    rho_0 = real_gas.density_kg_m3(2.0e6, 293.15)
    rho_end = rho_0 * column / (column - 0.215)
    _, t_end = real_gas.isentrope_state(2.0e6, 293.15, rho_end)
    assert bounds[0] < rho_0 < rho_end < bounds[1]
    assert bounds[2] < 293.15 < t_end < bounds[3]


def test_bad_ranges_are_refused():
    with pytest.raises(ParameterError, match="table"):
        gas_table.build_table(50.0, 10.0, 250.0, 400.0)
    with pytest.raises(ParameterError, match="table"):
        gas_table.build_table(10.0, 50.0, 30.0, 400.0)      # below nitrogen's triple point
