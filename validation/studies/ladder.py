"""The fidelity ladder: from the paper's model to the physical one, one option switched on per
rung, each rung's landings at 3 and 5 m/s.

The rungs are defined here and nowhere else (:data:`RUNGS`): rung 0 is data/buffer.toml (the
paper model), and every further rung is the previous one with the entries of one option
taken from data/buffer_physical.toml, so the last rung is that file itself (a test keeps it
so). An option comes with the dimensions the physical refit sized for it: the orifice law with
the refit's holes (the paper model's 1.42 mm damping holes were fitted to the laminar law and
stop an orifice-law buffer within 46 mm, docs/model.md, "Physical model"), the real gas with
the refit's gas column (the paper's two reported pairs give no one column under the real gas).

Every rung integrates at the physical model's default tolerance
(:data:`lumped.integration.PHYSICAL_RTOL`), the paper model too, so that a rung's change is its
physics and not the tolerance, over :data:`LADDER_T_END_S` (the compression and the start of
the rebound: every headline metric is reached by then).

>>> result = run()                                      # doctest: +SKIP
>>> result.landing("thermal", 5.0).metrics.overload_max_g  # doctest: +SKIP
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lumped import BufferParameters, load_buffer
from lumped.datafile import DEFAULT_BUFFER_PATH, PHYSICAL_BUFFER_PATH
from lumped.integration import PHYSICAL_RTOL, simulate
from lumped.metrics import LandingMetrics, hole_velocity_over_bernoulli_max
from lumped.network import gas_state

SPEEDS_M_S = (3.0, 5.0)
"""Touchdown speeds of the ladder: the paper's design landing and its 5 m/s landing."""
LADDER_T_END_S = 0.5
LADDER_RTOL = PHYSICAL_RTOL
STIFF_OIL_FACTOR = 1.0e4
"""The rigid-oil limit: the compressible-oil rung with its bulk modulus times this (no air)."""
HEADLINE_METRICS = (
    ("stroke_max_m", "stroke max", "m"), ("force_max_N", "force max", "N"),
    ("p_lower_max_Pa", "p_lower max", "Pa"), ("p_gas_max_Pa", "p_gas max", "Pa"),
    ("overload_max_g", "overload max", "g"), ("efficiency", "efficiency", ""),
    ("bottomed_out", "bottomed out", ""),
)
"""(metric of lumped.metrics.LandingMetrics, label, unit) of the ladder's table."""
CHAMBER_KEYS = ("lower_volume_m3", "inner_volume_m3", "upper_oil_volume_m3")


@dataclass(frozen=True)
class Rung:
    """One rung: the previous rung with ``entries`` taken from data/buffer_physical.toml.

    Attributes
    ----------
    key : str
        Short name (check names, CSV).
    label : str
        As the report shows it.
    entries : tuple of (section, key)
        The data-file entries this rung switches on (and the dimensions fitted with them).
    what : str
        What switching them on means.
    """
    key: str
    label: str
    entries: tuple[tuple[str, str], ...]
    what: str


RUNGS = (
    Rung("paper", "paper model", (),
         "data/buffer.toml: Hagen-Poiseuille holes and the laminar annulus, rigid oil, the "
         "polytrope n = 1.35 (eq. 8)"),
    Rung("orifice", "+ orifice law",
         (("passages", "law"), ("inner_holes", "diameter_m"), ("flow_hole", "diameter_m"),
          ("spool_holes", "diameter_m")),
         "every hole by the orifice law with C_d(Re, L/d), the annulus over all Re; with the "
         "holes the physical refit sized for that law"),
    Rung("oil", "+ compressible oil",
         (("oil", "bulk_modulus_Pa"), ("oil", "air_fraction"))
         + tuple(("chambers", key) for key in CHAMBER_KEYS),
         "oil of finite bulk modulus with entrained air in three chambers of assumed volume: "
         "the chamber pressures become states"),
    Rung("real_gas", "+ real gas (tau = inf)",
         (("gas", "model"), ("gas", "wall_temperature_K"), ("gas", "column_length_m")),
         "CoolProp's nitrogen, adiabatic (no heat to the wall); with the refit's gas column"),
    Rung("thermal", "+ thermal tau",
         (("gas", "thermal_time_constant_s"),),
         "heat to the wall through the thermal time constant of data/buffer_physical.toml"),
)


def rungs_from(key: str) -> tuple[str, ...]:
    """The keys of the rung ``key`` and of every rung above it (those with its option on)."""
    keys = [rung.key for rung in RUNGS]
    return tuple(keys[keys.index(key):])


def rung_buffers(paper: BufferParameters | None = None,
                 physical: BufferParameters | None = None) -> tuple[BufferParameters, ...]:
    """The buffer of every rung of :data:`RUNGS`, in order (each validated)."""
    paper = paper or load_buffer(DEFAULT_BUFFER_PATH)
    physical = physical or load_buffer(PHYSICAL_BUFFER_PATH)
    buffers = [paper]
    for rung in RUNGS[1:]:
        values = {(section, key): getattr(getattr(physical, section), key)
                  for section, key in rung.entries}
        buffers.append(buffers[-1].with_values(values))
    return tuple(buffers)


@dataclass(frozen=True)
class GasAtMaxStroke:
    """The real gas at the maximum stroke of a landing (SI).

    Attributes
    ----------
    density_kg_m3, pressure_Pa, temperature_K : float
        Its state there (the pressure from the integrated temperature).
    heat_to_wall_J : float
        Heat it gave the wall from touchdown.
    temperature_max_K : float
        Its highest temperature up to there.
    mass_kg, initial_pressure_Pa, wall_temperature_K : float
        The charge and its state at touchdown.
    """
    density_kg_m3: float
    pressure_Pa: float
    temperature_K: float
    heat_to_wall_J: float
    temperature_max_K: float
    mass_kg: float
    initial_pressure_Pa: float
    wall_temperature_K: float


@dataclass(frozen=True, eq=False)
class RungLanding:
    """One rung's landing at one touchdown speed.

    Attributes
    ----------
    rung : str
        The rung's key.
    v0_m_s : float
    metrics : LandingMetrics
    bernoulli_ratio_max : float
        :func:`lumped.metrics.hole_velocity_over_bernoulli_max` of the landing.
    time_s, stroke_m, force_N, p_lower_Pa, velocity_m_s : numpy.ndarray
        The history's columns (the force-stroke curve, the force's rise).
    gas : GasAtMaxStroke or None
        The real gas at the maximum stroke (None for the polytrope).
    """
    rung: str
    v0_m_s: float
    metrics: LandingMetrics
    bernoulli_ratio_max: float
    time_s: np.ndarray = field(repr=False)
    stroke_m: np.ndarray = field(repr=False)
    force_N: np.ndarray = field(repr=False)
    p_lower_Pa: np.ndarray = field(repr=False)
    velocity_m_s: np.ndarray = field(repr=False)
    gas: GasAtMaxStroke | None = None


@dataclass(frozen=True, eq=False)
class LadderResult:
    """Every rung's landings, the rigid-oil limit and what the checks need of the buffers.

    Attributes
    ----------
    rungs : tuple of Rung
    landings : tuple of RungLanding
        Rung by rung, each at every speed of SPEEDS_M_S.
    stiff_oil : RungLanding
        The compressible-oil rung at 3 m/s with STIFF_OIL_FACTOR times its bulk modulus and no
        air (the rigid-oil limit).
    initial_pressure_Pa, effective_area_m2 : float
        P0 and A_eff (every rung's).
    lower_volume_m3, bulk_modulus_Pa : float
        The compressible-oil rung's lower chamber at touchdown and its oil's bulk modulus.
    stroke_end_m : float
        The end of stroke (every rung's).
    """
    rungs: tuple[Rung, ...]
    landings: tuple[RungLanding, ...]
    stiff_oil: RungLanding
    initial_pressure_Pa: float
    effective_area_m2: float
    lower_volume_m3: float
    bulk_modulus_Pa: float
    stroke_end_m: float

    def landing(self, rung: str, v0_m_s: float) -> RungLanding:
        """The landing of the rung ``rung`` (key) at ``v0_m_s``."""
        return next(r for r in self.landings if r.rung == rung and r.v0_m_s == v0_m_s)


def max_stroke_event(result):
    """The event that ends the compression: the maximum stroke, or the end of stroke."""
    return result.events.get("max_stroke") or result.events["bottom_out"]


def _gas_at_max_stroke(result) -> GasAtMaxStroke | None:
    plant = result.plant
    if plant.real_gas is None:
        return None
    event = max_stroke_event(result)
    gas = gas_state(plant, event.stroke_m, event.extra)
    history = result.history
    compression = history[history["time_s"] <= event.time_s]
    return GasAtMaxStroke(
        gas.density_kg_m3, gas.pressure_Pa, gas.temperature_K,
        plant.read_extra(event.extra).heat_to_wall_J,
        max(float(compression["gas_temperature_K"].max()), gas.temperature_K),
        plant.real_gas.mass_kg, plant.p0_Pa, plant.real_gas.wall_temperature_K)


def rung_landing(rung: str, buffer: BufferParameters, v0_m_s: float) -> RungLanding:
    """Simulate ``buffer`` at ``v0_m_s`` as the ladder does (LADDER_RTOL, LADDER_T_END_S)."""
    result = simulate(buffer, v0=v0_m_s, t_end=LADDER_T_END_S, rtol=LADDER_RTOL)
    history = result.history
    columns = {name: history[name].to_numpy(dtype=float)
               for name in ("time_s", "stroke_m", "force_N", "p_lower_Pa", "velocity_m_s")}
    return RungLanding(rung, float(v0_m_s), result.metrics,
                       hole_velocity_over_bernoulli_max(result.plant, history), **columns,
                       gas=_gas_at_max_stroke(result))


def run(paper: BufferParameters | None = None,
        physical: BufferParameters | None = None) -> LadderResult:
    """Every rung at every speed of SPEEDS_M_S, and the rigid-oil limit at 3 m/s."""
    buffers = rung_buffers(paper, physical)
    landings = tuple(rung_landing(rung.key, buffer, v0)
                     for rung, buffer in zip(RUNGS, buffers) for v0 in SPEEDS_M_S)
    oil = buffers[[r.key for r in RUNGS].index("oil")]
    stiff = oil.with_values({("oil", "bulk_modulus_Pa"): oil.oil.bulk_modulus_Pa
                             * STIFF_OIL_FACTOR, ("oil", "air_fraction"): 0.0})
    return LadderResult(RUNGS, landings, rung_landing("oil_stiff", stiff, SPEEDS_M_S[0]),
                        oil.gas.initial_pressure_Pa, oil.cylinders.effective_area_m2,
                        oil.chambers.lower_volume_m3, oil.oil.bulk_modulus_Pa,
                        oil.cylinders.stroke_end_m)


def relative_change(value: float, previous: float) -> float:
    """(value - previous) / |previous|, NaN when previous is 0."""
    return (value - previous) / abs(previous) if previous else float("nan")


def first_force_peak(landing: RungLanding) -> int:
    """Row of the first local maximum of the force (0: at touchdown, the force falls from
    there)."""
    force = landing.force_N
    falling = np.nonzero(np.diff(force) < 0.0)[0]
    return int(falling[0]) if falling.size else int(np.argmax(force))
