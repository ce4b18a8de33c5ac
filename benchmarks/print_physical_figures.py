"""The numbers of docs/model.md, "Physical model": the real gas at the paper's 0.203 m, the gas
column derived again from the paper's two reported pairs and the force's rise at touchdown with
compressible oil (the fidelity ladder at 3 and 5 m/s is the report's section ``ladder``,
validation/studies/ladder.py).

    .venv/bin/python benchmarks/print_physical_figures.py
"""
from __future__ import annotations

import math

import lumped
from lumped.chambers import specific_volume
from lumped.fit import PHYSICAL_FITTED
from lumped.gas import column_pressure
from lumped.integration import simulate
from lumped.plant import build_plant
from lumped.real_gas import (column_density_kg_m3, column_length_m, density_kg_m3,
                             isentrope_state, pressure_Pa)

PHYSICAL = lumped.DEFAULT_BUFFER_PATH.with_name("buffer_physical.toml")
POLYTROPE = {("gas", "model"): "polytropic", ("gas", "wall_temperature_K"): None,
             ("gas", "thermal_time_constant_s"): math.inf}
STATIC = (0.1661, 12.81e6)     # Sec. 3.3: static stroke and pressure
MAXIMUM = (0.203, 54.47e6)     # Sec. 3.3: maximum stroke and gas pressure


def gas_at_the_reported_stroke(paper, physical) -> None:
    gas, wall = paper.gas, physical.gas.wall_temperature_K
    ratio = gas.column_length_m / (gas.column_length_m - MAXIMUM[0])
    print(f"gas at x = {MAXIMUM[0]} m (l_a0 = {gas.column_length_m} m, volume ratio "
          f"{ratio:.4f}) against the paper's {MAXIMUM[1] / 1e6:.2f} MPa:")
    print(f"  polytrope n = {gas.polytropic_index}: "
          f"{column_pressure(gas.initial_pressure_Pa, gas.column_length_m, MAXIMUM[0], gas.polytropic_index) / 1e6:.2f} MPa")
    density = density_kg_m3(gas.initial_pressure_Pa, wall) * ratio
    pressure, temperature = isentrope_state(gas.initial_pressure_Pa, wall, density)
    print(f"  real gas, isentrope: {pressure / 1e6:.2f} MPa at {temperature:.0f} K")
    print(f"  real gas, isotherm: {pressure_Pa(density, wall) / 1e6:.2f} MPa at {wall:.2f} K")


def gas_column_from_the_pairs(paper, physical) -> None:
    gas, wall = paper.gas, physical.gas.wall_temperature_K
    print("gas column l_a0 from each reported pair (m):")
    for name, (stroke, pressure) in (("static", STATIC), ("maximum", MAXIMUM)):
        poly = stroke / (1 - (gas.initial_pressure_Pa / pressure) ** (1 / gas.polytropic_index))
        row = {"polytrope n = 1.35": poly}
        for process in ("isentrope", "isotherm"):
            row[f"real {process}"] = column_length_m(gas.initial_pressure_Pa, wall, stroke,
                                                     pressure, process)
            row[f"real {process} + oil"] = column_length_m(
                gas.initial_pressure_Pa, wall, stroke, pressure, process,
                _oil_compression_m3(physical, pressure), paper.cylinders.effective_area_m2)
        print(f"  {name:8s} " + ", ".join(f"{k}: {v:.4f}" for k, v in row.items()))
    print(f"  (the isentrope's density at {MAXIMUM[1] / 1e6} MPa: "
          f"{column_density_kg_m3(gas.initial_pressure_Pa, wall, MAXIMUM[1], 'isentrope'):.1f}"
          " kg/m^3)")


def _oil_compression_m3(physical, pressure) -> float:
    """The oil of the three chambers compressed from the preload to ``pressure``, m^3."""
    chambers = build_plant(physical).oil_chambers
    p0 = physical.gas.initial_pressure_Pa
    volume = (physical.chambers.lower_volume_m3 + physical.chambers.inner_volume_m3
              + physical.chambers.upper_oil_volume_m3)
    return volume * (1 - specific_volume(chambers, pressure) / specific_volume(chambers, p0))


def first_force_peak(history) -> tuple[float, float]:
    force, time = history["force_N"].to_numpy(), history["time_s"].to_numpy()
    i = next(i for i in range(1, len(force) - 1) if force[i - 1] <= force[i] > force[i + 1])
    return float(time[i]), float(force[i])


def paper_dimensions(paper) -> dict:
    """The paper model's values of the entries the physical fit frees."""
    return {key: getattr(getattr(paper, key[0]), key[1]) for key in PHYSICAL_FITTED}


def force_rise(paper, physical) -> None:
    base = physical.with_values({("passages", "law"): "laminar", **POLYTROPE,
                                 **paper_dimensions(paper)})
    print("force at touchdown with compressible oil (paper model otherwise), 3 m/s: "
          "the hydraulic peak (the paper's at 0.01 s)")
    for label, updates in (("data file", {}), ("no air", {("oil", "air_fraction"): 0.0}),
                           ("air 5 %", {("oil", "air_fraction"): 0.05}),
                           ("V_2 = 0.0042 m^3", {("chambers", "lower_volume_m3"): 0.0042}),
                           ("V_2 = 0.008 m^3", {("chambers", "lower_volume_m3"): 0.008}),
                           ("K = 1.4 GPa", {("oil", "bulk_modulus_Pa"): 1.4e9}),
                           ("K = 1.8 GPa", {("oil", "bulk_modulus_Pa"): 1.8e9})):
        result = simulate(base.with_values(updates) if updates else base, v0=3.0)
        t_peak, f_peak = first_force_peak(result.history)
        print(f"  {label:18s} peak {f_peak / 1e3:7.1f} kN at {t_peak * 1e3:6.2f} ms")


def main() -> None:
    paper, physical = lumped.load_buffer(), lumped.load_buffer(PHYSICAL)
    gas_at_the_reported_stroke(paper, physical)
    gas_column_from_the_pairs(paper, physical)
    force_rise(paper, physical)


if __name__ == "__main__":
    main()
