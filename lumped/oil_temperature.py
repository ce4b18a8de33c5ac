"""The oil's viscosity and density against its temperature: the Walther law of ASTM D341 and a
linear thermal expansion, with an oil's data from ``data/oils.toml``.

Walther (ASTM D341): ``log10 log10(nu + 0.7) = A - B log10(T)``, kinematic viscosity nu in
mm^2/s and temperature T in K; its two constants follow from the oil's viscosity at two
temperatures (:func:`walther_constants`). Density: the oil's volume grows linearly with
temperature, ``rho(T) = rho_ref / (1 + beta (T - T_ref))``. The dynamic viscosity of the model
(``[oil] viscosity_Pa_s``) is ``mu = rho nu``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from lumped.datafile import DATA_DIR, read_toml
from lumped.errors import ParameterError

DEFAULT_OILS_PATH = DATA_DIR / "oils.toml"
WALTHER_OFFSET_MM2_S = 0.7
"""ASTM D341's constant added to nu (mm^2/s) before the double logarithm (valid for nu >= 2
mm^2/s; below that the standard adds further terms, not needed for hydraulic oils here)."""
CELSIUS_K = 273.15
VISCOSITY_LAWS = ("walther",)
DENSITY_LAWS = ("linear_expansion",)


def walther_constants(t1_K: float, nu1_mm2_s: float, t2_K: float,
                      nu2_mm2_s: float) -> tuple[float, float]:
    """(A, B) of ASTM D341 through two points (temperature in K, kinematic viscosity in
    mm^2/s)."""
    if t1_K == t2_K:
        raise ParameterError("the Walther law needs viscosities at two different temperatures")
    z1 = math.log10(math.log10(nu1_mm2_s + WALTHER_OFFSET_MM2_S))
    z2 = math.log10(math.log10(nu2_mm2_s + WALTHER_OFFSET_MM2_S))
    b = (z1 - z2) / (math.log10(t2_K) - math.log10(t1_K))
    return z1 + b * math.log10(t1_K), b


def walther_viscosity_mm2_s(temperature_K: float, a: float, b: float) -> float:
    """Kinematic viscosity in mm^2/s at ``temperature_K`` by ASTM D341's (A, B)."""
    return 10.0 ** (10.0 ** (a - b * math.log10(temperature_K))) - WALTHER_OFFSET_MM2_S


def expanded_density_kg_m3(temperature_K: float, density_ref_kg_m3: float,
                           reference_K: float, expansion_1_K: float) -> float:
    """Density in kg/m^3 at ``temperature_K``: the volume grows by ``expansion_1_K`` per K from
    ``reference_K``, rho = rho_ref / (1 + beta (T - T_ref))."""
    return density_ref_kg_m3 / (1.0 + expansion_1_K * (temperature_K - reference_K))


@dataclass(frozen=True)
class OilLaw:
    """One oil's viscosity and density against temperature (SI; the Walther constants for nu
    in mm^2/s and T in K)."""
    key: str
    name: str
    walther_a: float
    walther_b: float
    density_ref_kg_m3: float
    density_reference_K: float
    expansion_1_K: float
    valid_range_K: tuple[float, float]
    source: str

    def density_kg_m3(self, temperature_K: float) -> float:
        """Density in kg/m^3 at ``temperature_K``."""
        return expanded_density_kg_m3(self._checked(temperature_K), self.density_ref_kg_m3,
                                      self.density_reference_K, self.expansion_1_K)

    def kinematic_viscosity_mm2_s(self, temperature_K: float) -> float:
        """Kinematic viscosity in mm^2/s at ``temperature_K``."""
        return walther_viscosity_mm2_s(self._checked(temperature_K), self.walther_a,
                                       self.walther_b)

    def viscosity_Pa_s(self, temperature_K: float) -> float:
        """Dynamic viscosity in Pa s at ``temperature_K`` (rho nu)."""
        return self.density_kg_m3(temperature_K) * self.kinematic_viscosity_mm2_s(
            temperature_K) * 1e-6

    def _checked(self, temperature_K: float) -> float:
        low, high = self.valid_range_K
        if not (math.isfinite(temperature_K) and low <= temperature_K <= high):
            raise ParameterError(f"oil {self.key!r}: temperature {temperature_K:.6g} K lies "
                                 f"outside its valid range {low:.2f}-{high:.2f} K")
        return float(temperature_K)


def load_oil(key: str, path: str | Path = DEFAULT_OILS_PATH) -> OilLaw:
    """The oil ``key`` of an oils file (data/oils.toml), its Walther constants fitted through
    the entry's ``fit_temperatures_C``.

    Raises
    ------
    ParameterError
        An unknown oil, law or missing entry (the message names the oil, the key and the file).
    """
    oils = read_toml(Path(path), "oils file")
    if key not in oils:
        raise ParameterError(f"{path}: no oil {key!r}; known: {', '.join(sorted(oils))}")
    entry = oils[key]
    label = f"{path}: [{key}]"
    try:
        laws = entry["viscosity_law"], entry["density_law"]
        table = dict(zip(entry["viscosity_temperatures_C"], entry["dynamic_viscosities_mPa_s"]))
        fit = entry["fit_temperatures_C"]
        density = entry["density_kg_m3"]["value"]
        reference_K = entry["density_reference_temperature_C"]["value"] + CELSIUS_K
        beta = entry["expansion_coefficient_1_K"]["value"]
        low_C, high_C = entry["valid_range_C"]
        source = entry["viscosity_source"]
    except (KeyError, TypeError, ValueError) as error:
        raise ParameterError(f"{label}: missing or malformed entry ({error})") from None
    if laws[0] not in VISCOSITY_LAWS or laws[1] not in DENSITY_LAWS:
        raise ParameterError(f"{label}: laws {laws} unknown; known: {VISCOSITY_LAWS}, "
                             f"{DENSITY_LAWS}")
    if len(fit) != 2 or any(t not in table for t in fit):
        raise ParameterError(f"{label}: fit_temperatures_C must name two tabulated temperatures")
    points = []
    for t_C in fit:
        t_K = t_C + CELSIUS_K
        rho = expanded_density_kg_m3(t_K, density, reference_K, beta)
        points += [t_K, table[t_C] * 1e-3 / rho * 1e6]
    a, b = walther_constants(*points)
    return OilLaw(key, entry.get("name", key), a, b, float(density), float(reference_K),
                  float(beta), (low_C + CELSIUS_K, high_C + CELSIUS_K), source)


def tabulated_viscosities(key: str, path: str | Path = DEFAULT_OILS_PATH
                          ) -> list[tuple[float, float]]:
    """The source's ``(temperature in K, dynamic viscosity in Pa s)`` points of oil ``key``."""
    entry = read_toml(Path(path), "oils file")[key]
    return [(t + CELSIUS_K, mu * 1e-3) for t, mu in
            zip(entry["viscosity_temperatures_C"], entry["dynamic_viscosities_mPa_s"])]
