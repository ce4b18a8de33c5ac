"""The Saltelli sample of an envelope and its landings as lumped.simulate_many cases.

SALib's Sobol' sampler (``SALib.sample.sobol.sample``, first and total order) draws N base
points on the unit cube of the D inputs and returns N (D + 2) rows, per base point: A, the D
rows AB_i (A with input i from B), and B. Each input's column goes through its inverse CDF
(:meth:`validation.envelope.distributions.Distribution.ppf`).
"""
from __future__ import annotations

import sys
import warnings

import numpy as np
import pandas as pd
from SALib.sample import sobol as sobol_sample

from lumped.errors import ParameterError
from lumped.parameters import BufferParameters

from validation.envelope.distributions import Distribution
from validation.envelope.spec import HOLES, SI_NAMES, EnvelopeSpec

BLOCK_COLUMN = "block"
"""landings.csv's column naming each row's Saltelli block: A, B or AB_<input>."""


def problem(distributions: tuple[Distribution, ...]) -> dict:
    """SALib's problem: the inputs on the unit cube (the distributions map it)."""
    return {"num_vars": len(distributions), "names": [d.name for d in distributions],
            "bounds": [[0.0, 1.0]] * len(distributions)}


POWER_OF_TWO_NOTE = ("hpbuffer envelope: --samples {n} is not a power of 2; Sobol' points keep "
                     "their balance (and the indices their accuracy) at powers of 2, e.g. "
                     "{below} or {above}")


def saltelli_sample(distributions: tuple[Distribution, ...], base_samples: int,
                    seed: int) -> tuple[np.ndarray, list[str]]:
    """(values, blocks): N (D + 2) rows of the inputs' values (SI) and each row's block."""
    if base_samples < 2:
        raise ParameterError(f"--samples must be at least 2, got {base_samples}")
    if seed < 0:
        raise ParameterError(f"--seed must be a whole number >= 0, got {seed}")
    with warnings.catch_warnings():   # said once in our words instead (POWER_OF_TWO_NOTE)
        warnings.filterwarnings("ignore", message="The balance properties of Sobol",
                                category=UserWarning)
        unit = sobol_sample.sample(problem(distributions), base_samples,
                                   calc_second_order=False, scramble=True, seed=seed)
    if base_samples & (base_samples - 1):
        print(POWER_OF_TWO_NOTE.format(n=base_samples, below=1 << (base_samples.bit_length() - 1),
                                       above=1 << base_samples.bit_length()), file=sys.stderr)
    values = np.column_stack([d.ppf(unit[:, i]) for i, d in enumerate(distributions)])
    names = [d.name for d in distributions]
    blocks = ["A"] + [f"AB_{name}" for name in names] + ["B"]
    return values, blocks * base_samples


def monte_carlo_rows(blocks) -> np.ndarray:
    """Mask of the A and B rows: 2N independent base points, for the statistics."""
    blocks = np.asarray(blocks)
    return (blocks == "A") | (blocks == "B")


def input_table(spec: EnvelopeSpec, values: np.ndarray, blocks) -> pd.DataFrame:
    """The sampled inputs, one column per input (SI_NAMES), with each row's block."""
    table = pd.DataFrame({SI_NAMES[name]: values[:, i] for i, name in enumerate(spec.names)})
    table.insert(0, BLOCK_COLUMN, list(blocks))
    return table


def landing_cases(spec: EnvelopeSpec, buffer: BufferParameters,
                  inputs: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(cases, derived): the simulate_many cases (v0, mass, damper, t_end, and overrides
    where the buffer changes), and the buffer values derived per landing (viscosity, density,
    P0, hole diameters; SI)."""
    n = len(inputs)
    column = {name: inputs[SI_NAMES[name]].to_numpy() for name in spec.names}
    derived = {}
    if "oil_temperature" in column:
        temperatures = column["oil_temperature"]
        derived["oil_viscosity_Pa_s"] = np.array([spec.oil.viscosity_Pa_s(t)
                                                 for t in temperatures])
        derived["oil_density_kg_m3"] = np.array([spec.oil.density_kg_m3(t)
                                                for t in temperatures])
    if "gas_precharge_pressure" in column or "gas_temperature" in column:
        p_charge = column.get("gas_precharge_pressure",
                              np.full(n, buffer.gas.initial_pressure_Pa))
        ratio = (column["gas_temperature"] / spec.gas_charge_temperature_K
                 if "gas_temperature" in column else 1.0)
        derived["gas_initial_pressure_Pa"] = p_charge * ratio
    for hole in HOLES:
        name = f"{hole}_diameter_deviation"
        if name in column:
            derived[f"{hole}_diameter_m"] = getattr(buffer, hole).diameter_m + column[name]
    derived = pd.DataFrame(derived, index=inputs.index)
    cases = pd.DataFrame({
        "v0": column.get("landing_speed", np.full(n, buffer.vehicle.landing_speed_m_s)),
        "mass": column.get("mass", np.full(n, buffer.vehicle.vehicle_mass_kg)),
        "damper": spec.damper, "t_end": spec.t_end_s}, index=inputs.index)
    if len(derived.columns):
        cases["overrides"] = _overrides(spec, buffer, derived, column)
    return cases, derived


def _overrides(spec, buffer, derived, column) -> list[dict]:
    """Per landing, {(section, key): value} of the buffer that the inputs change."""
    keys = {"oil_viscosity_Pa_s": ("oil", "viscosity_Pa_s"),
            "oil_density_kg_m3": ("oil", "density_kg_m3"),
            "gas_initial_pressure_Pa": ("gas", "initial_pressure_Pa"),
            **{f"{hole}_diameter_m": (hole, "diameter_m") for hole in HOLES}}
    wall = buffer.gas.model == "real" and "gas_temperature" in column
    rows = []
    for i, values in enumerate(derived.itertuples(index=False)):
        row = {keys[name]: float(value) for name, value in zip(derived.columns, values)}
        if wall:  # the real gas starts at its wall's temperature
            row[("gas", "wall_temperature_K")] = float(column["gas_temperature"][i])
        rows.append(row)
    return rows
