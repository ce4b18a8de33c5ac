"""An envelope spec (TOML): which inputs vary and how, checked against the buffer before any
landing runs.

::

    [envelope]                      # all optional but `oil` with oil_temperature and
    damper = "variable"             # gas_charge_temperature with gas_temperature
    t_end_s = 2.0
    confidence = 0.95
    oil = "light_machine_oil"       # an oil of data/oils.toml (lumped.oil_temperature)
    gas_charge_temperature = { value = 20.0, unit = "degC" }

    [inputs.landing_speed]
    distribution = "uniform"        # uniform (low, high), normal (mean, std),
    low = 2.0                       # truncnormal (mean, std, low, high)
    high = 5.0
    unit = "m/s"

INPUTS names every input and its quantity. An input left out keeps the parameter file's value.
The gas precharge pressure is the charge's at ``gas_charge_temperature``; at the landing's gas
temperature the closed, full-length column holds P0 = p_charge T / T_charge (ideal gas at constant
volume; from 2 MPa at 20 degC real nitrogen's isochore lies 1.3 % below it at -40 degC and
0.8 % above at 80 degC, tests/validation/test_envelope.py). A hole's input is the
deviation of its diameter from the parameter file's.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from lumped.datafile import read_toml
from lumped.errors import ParameterError
from lumped.oil_temperature import CELSIUS_K, OilLaw, load_oil
from lumped.parameters import BufferParameters
from lumped.plant import DAMPERS, min_landing_mass_kg

from validation.envelope.distributions import Distribution, parse_distribution

UNITS = {
    "speed": {"m/s": (1.0, 0.0), "km/h": (1 / 3.6, 0.0), "ft/s": (0.3048, 0.0)},
    "mass": {"kg": (1.0, 0.0), "t": (1000.0, 0.0), "lb": (0.45359237, 0.0)},
    "temperature": {"K": (1.0, 0.0), "degC": (1.0, CELSIUS_K)},
    "pressure": {"Pa": (1.0, 0.0), "kPa": (1e3, 0.0), "MPa": (1e6, 0.0), "bar": (1e5, 0.0),
                 "psi": (6894.757293168361, 0.0)},
    "length": {"m": (1.0, 0.0), "mm": (1e-3, 0.0), "um": (1e-6, 0.0)},
}
"""{quantity: {unit: (scale, offset)}}: SI = value x scale + offset (a spread: x scale)."""
HOLES = ("inner_holes", "flow_hole", "spool_holes", "one_way_valve")
INPUTS = {"landing_speed": "speed", "mass": "mass", "oil_temperature": "temperature",
          "gas_precharge_pressure": "pressure", "gas_temperature": "temperature",
          **{f"{hole}_diameter_deviation": "length" for hole in HOLES}}
"""Every input a spec may vary, and its quantity (UNITS)."""
SI_NAMES = {"landing_speed": "landing_speed_m_s", "mass": "mass_kg",
            "oil_temperature": "oil_temperature_K",
            "gas_precharge_pressure": "gas_precharge_pressure_Pa",
            "gas_temperature": "gas_temperature_K",
            **{f"{hole}_diameter_deviation": f"{hole}_diameter_deviation_m" for hole in HOLES}}
"""The column of each input in landings.csv (its SI unit in the name)."""
ENVELOPE_KEYS = ("damper", "t_end_s", "confidence", "oil", "gas_charge_temperature")


@dataclass(frozen=True)
class EnvelopeSpec:
    """A checked spec: the distributions (in the spec's order) and the settings."""
    path: str
    inputs: tuple[Distribution, ...]
    damper: str = "variable"
    t_end_s: float = 2.0
    confidence: float = 0.95
    oil: Optional[OilLaw] = None
    gas_charge_temperature_K: Optional[float] = None

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(d.name for d in self.inputs)

    def get(self, name: str) -> Optional[Distribution]:
        return next((d for d in self.inputs if d.name == name), None)


def load_spec(path: str | Path, buffer: BufferParameters) -> EnvelopeSpec:
    """Read and check the spec at ``path`` against ``buffer``.

    Raises
    ------
    ParameterError
        One message naming the file and the entry: an unknown section, input, distribution or
        unit, a missing or non-finite number, a bound outside what the input can be (a negative
        speed, pressure or absolute temperature, a hole closed by its deviation, an oil
        temperature outside the oil's range, masses whose weight the gas preload would carry).
    """
    raw = read_toml(Path(path), "envelope spec")
    label = f"{path}:"
    unknown = sorted(set(raw) - {"envelope", "inputs"})
    if unknown:
        raise ParameterError(f"{label} unknown section [{unknown[0]}] (known: [envelope], "
                             "[inputs.NAME])")
    settings = _settings(raw.get("envelope", {}), label)
    inputs = raw.get("inputs")
    if not isinstance(inputs, dict) or not inputs:
        raise ParameterError(f"{label} no [inputs.NAME] entry; known inputs: "
                             f"{', '.join(INPUTS)}")
    distributions = tuple(_input(name, entry, label) for name, entry in inputs.items())
    spec = EnvelopeSpec(str(path), distributions, **settings)
    _check_needs(spec, label)
    _check_bounds(spec, buffer, label)
    return spec


def _settings(table, label) -> dict:
    if not isinstance(table, dict):
        raise ParameterError(f"{label} [envelope] must be a table")
    unknown = sorted(set(table) - set(ENVELOPE_KEYS))
    if unknown:
        raise ParameterError(f"{label} unknown key [envelope] {unknown[0]} (known: "
                             f"{', '.join(ENVELOPE_KEYS)})")
    out = {}
    if "damper" in table:
        if table["damper"] not in DAMPERS:
            raise ParameterError(f"{label} [envelope] damper must be one of {DAMPERS}, got "
                                 f"{table['damper']!r}")
        out["damper"] = table["damper"]
    if "t_end_s" in table:
        out["t_end_s"] = _number(table["t_end_s"], f"{label} [envelope] t_end_s", low=0.0)
    if "confidence" in table:
        value = _number(table["confidence"], f"{label} [envelope] confidence", low=0.0)
        if not value < 1.0:
            raise ParameterError(f"{label} [envelope] confidence must lie in (0, 1), got "
                                 f"{value!r}")
        out["confidence"] = value
    if "oil" in table:
        out["oil"] = load_oil(str(table["oil"]))
    if "gas_charge_temperature" in table:
        entry = table["gas_charge_temperature"]
        where = f"{label} [envelope] gas_charge_temperature"
        if not isinstance(entry, dict) or set(entry) != {"value", "unit"}:
            raise ParameterError(f"{where} must be {{ value = ..., unit = \"degC\" or \"K\" }}")
        scale, offset = _unit("temperature", entry["unit"], where)
        out["gas_charge_temperature_K"] = _number(entry["value"], where) * scale + offset
        if out["gas_charge_temperature_K"] <= 0:
            raise ParameterError(f"{where} is not above absolute zero")
    return out


def _input(name: str, entry, label: str) -> Distribution:
    where = f"{label} [inputs.{name}]"
    if name not in INPUTS:
        raise ParameterError(f"{where}: unknown input; known: {', '.join(INPUTS)}")
    quantity = INPUTS[name]
    if not isinstance(entry, dict) or "unit" not in entry:
        raise ParameterError(f"{where}: needs 'unit' (one of {', '.join(UNITS[quantity])})")
    scale, offset = _unit(quantity, entry["unit"], where)
    return parse_distribution(name, entry,
                              lambda v, spread: v * scale + (0.0 if spread else offset), where)


def _unit(quantity: str, unit, where: str) -> tuple[float, float]:
    if unit not in UNITS[quantity]:
        raise ParameterError(f"{where}: unknown unit {unit!r} for a {quantity}; known: "
                             f"{', '.join(UNITS[quantity])}")
    return UNITS[quantity][unit]


def _number(value, where: str, low: float | None = None) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ParameterError(f"{where} must be a finite number, got {value!r}")
    if low is not None and not value > low:
        raise ParameterError(f"{where} must be above {low:g}, got {value!r}")
    return float(value)


def _check_needs(spec: EnvelopeSpec, label: str) -> None:
    if spec.get("oil_temperature") and spec.oil is None:
        raise ParameterError(f"{label} [inputs.oil_temperature] needs [envelope] oil = NAME "
                             "(an oil of data/oils.toml, its viscosity law)")
    if spec.get("gas_temperature") and spec.gas_charge_temperature_K is None:
        raise ParameterError(f"{label} [inputs.gas_temperature] needs [envelope] "
                             "gas_charge_temperature (the temperature the precharge is given at)")


def _check_bounds(spec: EnvelopeSpec, buffer: BufferParameters, label: str) -> None:
    """Each input's support against what it can physically be (one error naming the entry)."""
    for dist in spec.inputs:
        low, high = dist.support()
        where = f"{label} [inputs.{dist.name}]"
        quantity = INPUTS[dist.name]
        if quantity in ("speed", "pressure", "temperature", "mass") and low <= 0:
            raise ParameterError(f"{where}: its bounds reach {low:.6g} (SI), not above zero; a "
                                 f"{quantity} must stay positive (use a truncnormal with low > 0"
                                 " for a normal that reaches it)")
        if dist.name.endswith("_diameter_deviation"):
            hole = dist.name.removesuffix("_diameter_deviation")
            nominal = getattr(buffer, hole).diameter_m
            if nominal + low <= 0:
                raise ParameterError(f"{where}: a deviation of {low * 1e3:.4g} mm closes the "
                                     f"{nominal * 1e3:.4g} mm hole ([{hole}] diameter_m)")
        if dist.name == "oil_temperature":
            oil_low, oil_high = spec.oil.valid_range_K
            if low < oil_low or high > oil_high:
                raise ParameterError(f"{where}: bounds {low:.2f}-{high:.2f} K leave oil "
                                     f"{spec.oil.key!r}'s valid range {oil_low:.2f}-"
                                     f"{oil_high:.2f} K")
    _check_masses(spec, buffer, label)


def highest_preload_pressure_Pa(spec: EnvelopeSpec, buffer: BufferParameters) -> float:
    """The largest gas pressure at touchdown the spec allows, in Pa."""
    charge = spec.get("gas_precharge_pressure")
    p_charge = charge.support()[1] if charge else buffer.gas.initial_pressure_Pa
    gas_t = spec.get("gas_temperature")
    return p_charge * (gas_t.support()[1] / spec.gas_charge_temperature_K if gas_t else 1.0)


def _check_masses(spec: EnvelopeSpec, buffer: BufferParameters, label: str) -> None:
    mass = spec.get("mass")
    lightest_mass = mass.support()[0] if mass else buffer.vehicle.vehicle_mass_kg
    p0 = highest_preload_pressure_Pa(spec, buffer)
    preloaded = buffer.with_values({("gas", "initial_pressure_Pa"): p0})
    lightest_allowed = min_landing_mass_kg(preloaded)
    if lightest_mass <= lightest_allowed:
        where = f"{label} [inputs.mass]" if mass else f"{label} the parameter file's mass"
        raise ParameterError(f"{where}: masses down to {lightest_mass:.6g} kg, not above "
                             f"{lightest_allowed:.0f} kg, the vehicle mass whose weight equals "
                             f"the gas preload P0 A_eff at the spec's highest P0 = "
                             f"{p0 / 1e6:.4g} MPa: the buffer would not compress")
