"""Landing metrics from a history (pure functions, SI units)."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pandas as pd

from lumped.chambers import specific_volume
from lumped.events import Event
from lumped.gas import column_stroke
from lumped.energy import landing_energy_J, mechanical_energy, oil_kinetic_energy, stored_energy_J
from lumped.history import state_columns
from lumped.passages import PASSAGES, couette_flow_rate_kernel, disc_area_m2
from lumped.plant import Plant

SETTLED_TOLERANCE = 1e-3
"""Largest relative distance of the last stroke from the exact static stroke for a landing to
count as settled (its static metrics are NaN otherwise, with ``settled`` False)."""
STATIC_KEYS = ("stroke_static_m", "force_static_N", "p_static_Pa")

REYNOLDS_COLUMNS = tuple(f"re_{name}" for name in PASSAGES)   # the history's Re columns


@dataclass(frozen=True)
class ReynoldsMax:
    """The largest Reynolds number of each passage along a landing (rho V D / mu)."""
    inner_holes: float
    flow_hole: float
    spool_holes: float
    annulus: float
    one_way_valve: float

    def of(self, passage: str) -> float:
        """The largest Re of the passage named ``passage`` (a name of lumped.passages.PASSAGES)."""
        if passage not in PASSAGES:
            raise KeyError(f"no passage {passage!r}; known: {', '.join(PASSAGES)}")
        return getattr(self, passage)


@dataclass(frozen=True)
class LandingMetrics:
    """All metrics of one landing (SI; names carry their units).

    The static values (``stroke_static_m``, ``force_static_N``, ``p_static_Pa``) are those at
    the end of the history when it has settled, NaN otherwise (``settled`` False).
    """
    stroke_max_m: float
    t_stroke_max_s: float
    stroke_static_m: float
    force_max_N: float
    t_force_max_s: float
    force_static_N: float
    p_gas_max_Pa: float
    p_lower_max_Pa: float
    p_static_Pa: float
    overload_max_g: float
    efficiency: float
    efficiency_bound: float
    spool_stroke_max_m: float
    spool_speed_max_m_s: float
    reynolds_max: ReynoldsMax
    energy_residual: float
    bottomed_out: bool
    final_speed_m_s: float
    settled: bool

    def as_dict(self, separator: str = ".") -> dict:
        """The metrics as one level ``{name: value}`` (a CSV row): the per-passage
        ``reynolds_max`` gives ``reynolds_max<separator><passage>``; flags and numbers as they
        are, in the fields' order."""
        out = {}
        for key, value in self.as_nested_dict().items():
            if isinstance(value, dict):
                out.update({f"{key}{separator}{k}": v for k, v in value.items()})
            else:
                out[key] = value
        return out

    def as_nested_dict(self) -> dict:
        """The metrics as written to metrics.json: ``reynolds_max`` a dict per passage."""
        return dataclasses.asdict(self)


def compute_metrics(plant: Plant, history: pd.DataFrame, events: dict[str, Event], v0: float,
                    bottomed_out: bool) -> LandingMetrics:
    """All metrics of one landing.

    The compression stroke ends at the ``max_stroke`` event (v = 0); static values are those
    at the end of the history when it has settled (``settled``: the last stroke within
    SETTLED_TOLERANCE of :func:`static_stroke_m`, not bottomed out); otherwise they are NaN.
    """
    t = history["time_s"].to_numpy()
    x = history["stroke_m"].to_numpy()
    force = history["force_N"].to_numpy()
    if "max_stroke" in events:
        t_max, stroke_max = events["max_stroke"].time_s, events["max_stroke"].stroke_m
    else:
        i = int(np.argmax(x))
        t_max, stroke_max = float(t[i]), float(x[i])
    i_force = int(np.argmax(force))
    settled = is_settled(plant, history[list(state_columns(plant))].iloc[-1].to_numpy(),
                         bottomed_out)
    nan = float("nan")
    return LandingMetrics(
        stroke_max_m=stroke_max,
        t_stroke_max_s=float(t_max),
        stroke_static_m=float(x[-1]) if settled else nan,
        force_max_N=float(force[i_force]),
        t_force_max_s=float(t[i_force]),
        force_static_N=float(force[-1]) if settled else nan,
        p_gas_max_Pa=float(history["p_gas_Pa"].max()),
        p_lower_max_Pa=float(history["p_lower_Pa"].max()),
        p_static_Pa=float(history["p_lower_Pa"].iloc[-1]) if settled else nan,
        overload_max_g=float(history["overload_g"].max()),
        efficiency=efficiency(plant, events, history, stroke_max, float(force[i_force])),
        efficiency_bound=efficiency_bound(plant, v0, stroke_max, float(force[i_force])),
        spool_stroke_max_m=float(history["spool_travel_m"].max()),
        spool_speed_max_m_s=float(history["spool_velocity_m_s"].abs().max()),
        reynolds_max=ReynoldsMax(**{name: float(history[f"re_{name}"].max())
                                    for name in PASSAGES}),
        energy_residual=energy_residual(plant, history, v0, stroke_max),
        bottomed_out=bool(bottomed_out),
        final_speed_m_s=float(abs(history["velocity_m_s"].iloc[-1])),
        settled=settled,
    )


def is_settled(plant: Plant, last_state, bottomed_out: bool) -> bool:
    """Whether a landing has come to rest: not bottomed out and its last stroke within
    SETTLED_TOLERANCE of :func:`static_stroke_m` (``last_state``: the integrator's last state
    ``[x, v, x_h, v_h, e_diss, ...]``)."""
    rest = static_stroke_m(plant, last_state)
    return (not bottomed_out) and abs(float(last_state[0]) - rest) <= SETTLED_TOLERANCE * rest


def static_stroke_m(plant: Plant, state=None) -> float:
    """Exact stroke at rest, in m: every chamber at the gas pressure W / A_eff that carries the
    weight W = (m_r + m_n + m_h) g (eq. 8 inverted).

    In the physical model the real gas rests at that pressure and the temperature of
    ``state`` (the integrator's state; at rest the gas keeps cooling towards the wall over its
    time constant), and compressible oil holds its mass M at that pressure: the stroke is
    (V_2,0 + V_n,0 + V_U,0 - V_g - M v(p)) / A_eff, whatever the spool's travel.
    """
    weight = (plant.mass_body_kg + plant.mass_spool_kg) * plant.gravity_m_s2
    pressure = weight / plant.area_m2
    if plant.real_gas is None and plant.oil_chambers is None:
        return column_stroke(plant.p0_Pa, plant.column_m, pressure, plant.polytropic_index)
    gas_volume = _rest_gas_volume_m3(plant, pressure, state)
    chambers = plant.oil_chambers
    if chambers is None:
        return plant.column_m - gas_volume / plant.area_m2
    total = chambers.lower_volume0_m3 + chambers.inner_volume0_m3 + chambers.upper_volume0_m3
    mass = (total - plant.gas_volume0_m3) / specific_volume(chambers, plant.p0_Pa)
    return (total - gas_volume - mass * specific_volume(chambers, pressure)) / plant.area_m2


def _rest_gas_volume_m3(plant: Plant, pressure_Pa: float, state) -> float:
    """The gas's volume at ``pressure_Pa``: the polytrope's, or the real gas's at the
    temperature of ``state``."""
    if plant.real_gas is None:
        return plant.area_m2 * (plant.column_m - column_stroke(
            plant.p0_Pa, plant.column_m, pressure_Pa, plant.polytropic_index))
    temperature = plant.read_extra(state[5:]).gas_temperature_K
    return plant.real_gas.mass_kg / plant.real_gas.model.density_kg_m3(pressure_Pa, temperature)


def efficiency(plant: Plant, events: dict[str, Event], history: pd.DataFrame, stroke_max_m: float,
               force_max_N: float) -> float:
    """Shock-absorber efficiency: integral F ds over the compression / (F_max s_max).

    The work of the buffer's force over the compression is what the gas stored plus what the
    passages dissipated up to the maximum stroke (both integrated with the state), so that the
    quadrature of a sampled F(s) adds no error.
    """
    if "max_stroke" in events:
        work = compression_work_J(plant, events["max_stroke"])
    else:
        x = history["stroke_m"].to_numpy()
        work = float(np.trapezoid(history["force_N"].to_numpy(), x))
    return efficiency_of_work(work, stroke_max_m, force_max_N)


def compression_work_J(plant: Plant, max_stroke: Event) -> float:
    """The buffer's work over the compression, J: the stored energy at the maximum stroke
    plus what the passages dissipated up to it (``max_stroke``: its event)."""
    return stored_energy_J(plant, max_stroke.state) + max_stroke.dissipated_J


def efficiency_of_work(work_J: float, stroke_max_m: float, force_max_N: float) -> float:
    """Shock-absorber efficiency of the compression work ``work_J`` (J): W / (F_max s_max)."""
    return work_J / (force_max_N * stroke_max_m)


def efficiency_bound(plant: Plant, v0: float, stroke_max_m: float, force_max_N: float) -> float:
    """Upper bound set by energy: (1/2 m v0^2 + m g s_max) / (F_max s_max): by energy
    conservation the buffer cannot do more work over the stroke than the landing energy
    (docs/references.md)."""
    energy = landing_energy_J(plant.mass_body_kg + plant.mass_spool_kg, v0, stroke_max_m,
                              plant.gravity_m_s2)
    return energy / (force_max_N * stroke_max_m)


def energy_residual(plant: Plant, history: pd.DataFrame, v0: float, stroke_max_m: float) -> float:
    """Largest |landing energy - stored energy - dissipated - mechanical energy| / landing
    energy.

    Mechanical energy counts kinetic energy (with the oil's in the holes, 1/2 I Q^2, when an
    inertance is on), the springs and stops, and the gravity potential released; at touchdown
    the oil is at rest (its start is booked as dissipated). The stored energy is the gas's
    (with the real gas: its internal energy's rise from CoolProp and the heat it gave the wall)
    and the compressed oil's (:func:`lumped.energy.stored_energy_J`). The landing energy is
    1/2 m v0^2 + m g s_max.
    """
    cols = [history[c].to_numpy() for c in ("stroke_m", "velocity_m_s", "spool_travel_m",
                                             "spool_velocity_m_s")]
    states = history[list(state_columns(plant))].to_numpy(dtype=float)
    e0 = mechanical_energy(plant, 0.0, v0, cols[2][0], 0.0) \
        - oil_kinetic_energy(plant, 0.0, v0, cols[2][0], 0.0)
    balance = np.array([
        e0 - mechanical_energy(plant, x, v, xh, vh) - stored_energy_J(plant, state)
        for x, v, xh, vh, state in zip(*cols, states)
    ]) - history["dissipated_J"].to_numpy()
    landing = landing_energy_J(plant.mass_body_kg + plant.mass_spool_kg, v0, stroke_max_m,
                               plant.gravity_m_s2)
    return float(np.max(np.abs(balance)) / landing)


# Each passage of the Bernoulli ratio: its flow column, the chambers its drop lies between, and
# its hole set (None: the annulus).
BERNOULLI_PASSAGES = {
    "inner_holes": ("q_inner_holes_m3_s", "p_lower_Pa", "p_inner_Pa"),
    "flow_hole": ("q_flow_hole_m3_s", "p_lower_Pa", "p_inner_Pa"),
    "spool_holes": ("q_spool_holes_m3_s", "p_inner_Pa", "p_upper_Pa"),
    "one_way_valve": ("q_one_way_valve_m3_s", "p_inner_Pa", "p_upper_Pa"),
    "annulus": ("q_annulus_m3_s", "p_inner_Pa", "p_upper_Pa"),
}


def passage_flow_areas_m2(plant: Plant, history: pd.DataFrame) -> dict:
    """Flow area of each passage at every row, m^2 (a hole set's n A; the annulus' gap)."""
    r_i = plant.guide_radius_m
    r_o = history["annulus_bore_diameter_m"].to_numpy() / 2.0
    return {
        "inner_holes": plant.damping_hole_count * disc_area_m2(plant.damping_hole_diameter_m),
        "flow_hole": plant.flow_hole_count * disc_area_m2(plant.flow_hole_diameter_m),
        "spool_holes": plant.spool_hole_count * disc_area_m2(plant.spool_hole_diameter_m),
        "one_way_valve": plant.valve_hole_count * disc_area_m2(plant.valve_hole_diameter_m),
        "annulus": np.pi * (r_o * r_o - r_i * r_i),
    }


def velocity_over_bernoulli(plant: Plant, history: pd.DataFrame) -> dict:
    """Each passage's mean velocity over the Bernoulli speed sqrt(2 |dP| / rho) of its drop at
    every row (NaN where the drop is zero): an ideal jet converts the whole drop into speed, so
    a passage whose flow is carried by its drop cannot exceed 1 (the annulus: its flow beyond
    the Couette flow the spool drags, which needs no drop)."""
    areas = passage_flow_areas_m2(plant, history)
    r_o = history["annulus_bore_diameter_m"].to_numpy() / 2.0
    dragged = np.array([couette_flow_rate_kernel(plant.guide_radius_m, r, u) for r, u in
                        zip(r_o, history["spool_velocity_m_s"].to_numpy())])
    out = {}
    for name, (flow, upstream, downstream) in BERNOULLI_PASSAGES.items():
        q = history[flow].to_numpy() - (dragged if name == "annulus" else 0.0)
        drop = np.abs(history[upstream].to_numpy() - history[downstream].to_numpy())
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.abs(q) / areas[name] / np.sqrt(2.0 * drop / plant.density_kg_m3)
        out[name] = np.where(drop > 0.0, ratio, np.nan)
    return out


def hole_velocity_over_bernoulli_max(plant: Plant, history: pd.DataFrame) -> float:
    """The largest mean passage velocity over sqrt(2 dP / rho), over all passages and the whole
    landing (:func:`velocity_over_bernoulli`): at most 1 for a physically consistent model;
    at 3 m/s the paper model's laminar damping holes reach 7.8 and its one-way valve 13.1."""
    return float(max(np.nanmax(ratio, initial=0.0)
                     for ratio in velocity_over_bernoulli(plant, history).values()))
