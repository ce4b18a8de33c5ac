"""The hydraulic network at one state (incompressible oil, quasi-steady laminar passages).

Flows are relative to the walls they pass through:

* lower chamber P2 -> inner chamber Pn: inner-cylinder damping holes (Q3) and flow hole (Q21)
  in parallel carry exactly the displaced flow Q_in = A_eff v;
* inner chamber Pn -> upper chamber P1: spool-valve holes (Q1), the annular passage (Q4,
  pressure part plus the spool wall's Couette drag) and, when P1 > Pn, the one-way valve (Q22)
  together carry Q_in - A_s v_h (the spool's own volume sweeps A_s v_h);
* P1 = Pa, the polytropic gas of volume A_eff (l_a0 - x).

Because Q_in is fixed by the kinematics, the network is explicit (no solve).

The physical model (:attr:`lumped.plant.Plant.is_physical`) changes three things, each an
option of the data file: with the orifice law the split of each group's flow is a monotone
root (:mod:`lumped.split`); P1 is the gas charge's pressure (:mod:`lumped.gas_spring`, the
real gas with its temperature state); with compressible oil P2 and Pn are states and every
passage's flow follows from its own pressure drop (:mod:`lumped.chambers`).
"""
from __future__ import annotations

import math
from typing import NamedTuple

from lumped import chambers as oil_chambers
from lumped.errors import IntegrationError
from lumped.gas_spring import GasState, polytropic_state, real_state
from lumped.passages import (annulus_conductance_kernel, annulus_inner_wall_force_kernel,
                             couette_flow_rate_kernel)
from lumped.plant import Plant, bore_radius
from lumped.split import (BoreGap, CalibratedGap, GapGeometry, gap_flow, gap_friction_drop,
                          hole_set_flow, inner_split, spool_group_split, valve_flow)


class PhysicalFlows(NamedTuple):
    """What the physical model's network adds: the gas charge at this state and, with
    compressible oil, the mass flows P2 -> Pn and Pn -> P1 in kg/s (NaN with rigid oil)."""
    gas: GasState
    mass_flow_lower_inner_kg_s: float = math.nan
    mass_flow_inner_upper_kg_s: float = math.nan


class NetworkState(NamedTuple):
    """The hydraulic network at one state (incompressible oil, quasi-steady passages); an
    immutable record (a named tuple: built at every right-hand side, where a frozen
    dataclass's field-by-field __init__ cost a tenth of a landing; copy with ``_replace``).

    Attributes
    ----------
    p_lower_Pa, p_inner_Pa, p_upper_Pa : float
        P2 (lower chamber), Pn (inner chamber) and P1 (upper chamber = the gas), Pa.
    q_displaced_m3_s : float
        Q_in = A_eff v, the flow displaced by the stroke through the P2 -> Pn holes, m^3/s.
    q_spool_holes_m3_s, q_annulus_m3_s, q_one_way_valve_m3_s : float
        Q1, Q4 (pressure part plus the spool wall's Couette drag) and Q22, m^3/s.
    spool_wall_force_N : float
        The annulus' viscous force on the spool, N (up positive).
    dissipation_W : float
        Power dissipated in the passages, W.
    bore_radius_m, annulus_length_m : float
        The annular chamber's radius r_o at this stroke and the annulus length, m.
    driving_flow_m3_s : float
        Q_in - A_s v_h - Q_couette: the flow that the Pn -> P1 passages must carry by pressure
        (negative: the one-way valve is open), m^3/s (with compressible oil the flow the
        kinematics would displace; the valve there follows Pn < P1).
    q_inner_holes_m3_s, q_flow_hole_m3_s : float
        Q3 and Q21, the damping holes' and the flow hole's shares of the P2 -> Pn flow, m^3/s.
    physical : PhysicalFlows or None
        The physical model's gas charge and mass flows (None in the paper's model).
    """
    p_lower_Pa: float
    p_inner_Pa: float
    p_upper_Pa: float
    q_displaced_m3_s: float
    q_spool_holes_m3_s: float
    q_annulus_m3_s: float
    q_one_way_valve_m3_s: float
    spool_wall_force_N: float
    dissipation_W: float
    bore_radius_m: float
    annulus_length_m: float
    driving_flow_m3_s: float
    q_inner_holes_m3_s: float
    q_flow_hole_m3_s: float
    physical: PhysicalFlows | None = None


def network(plant: Plant, x: float, v: float, xh: float, vh: float,
            extra: tuple = ()) -> NetworkState:
    """Pressures (Pa), flows (m^3/s) and the spool's wall force (N) at one state (x, v in m,
    m/s; x_h, v_h the spool's travel and speed, m, m/s; ``extra``: the physical model's states
    after them, :attr:`lumped.plant.Plant.extra_state_names`)."""
    if plant.is_physical:
        return physical_network(plant, x, v, xh, vh, extra)
    volume_ratio = plant.column_m / (plant.column_m - x)
    return laminar_network(plant, plant.p0_Pa * volume_ratio**plant.polytropic_index, x, v, xh,
                           vh)


def laminar_network(plant: Plant, p1: float, x: float, v: float, xh: float, vh: float,
                    physical: PhysicalFlows | None = None) -> NetworkState:
    """The paper's network of rigid oil and laminar passages (eq. 10, with a calibration's
    factors) below the upper chamber's pressure ``p1`` (Pa)."""
    area = plant.area_m2
    q_in = area * v
    dp_2n = q_in / plant.g_inner_m3_s_Pa + plant.r2_inner_Pa_s2_m6 * q_in * abs(q_in)
    r_o = bore_radius(plant, x)
    r_i = plant.guide_radius_m
    length = plant.annulus_l0_m + max(xh, 0.0)
    g_ann = annulus_conductance_kernel(r_i, r_o, length, plant.viscosity_Pa_s) / plant.annulus_factor
    q_couette = couette_flow_rate_kernel(r_i, r_o, vh)
    driving = q_in - plant.spool_area_m2 * vh - q_couette
    g_valve = plant.g_valve_m3_s_Pa if driving < 0.0 else 0.0
    dp_n1 = driving / (plant.g_spool_m3_s_Pa + g_ann + g_valve)
    q1 = plant.g_spool_m3_s_Pa * dp_n1
    q4 = g_ann * dp_n1 + q_couette
    q_valve = g_valve * dp_n1
    wall = annulus_inner_wall_force_kernel(r_i, r_o, length, plant.viscosity_Pa_s, dp_n1, vh)
    dissipation = dp_2n * q_in + dp_n1 * (q1 + q4 + q_valve) - wall * vh
    q3 = damping_hole_flow_m3_s(plant, q_in)
    return NetworkState(p1 + dp_n1 + dp_2n, p1 + dp_n1, p1, q_in, q1, q4, q_valve, wall,
                        dissipation, r_o, length, driving, q3, q_in - q3, physical)


def damping_hole_flow_m3_s(plant: Plant, q_displaced_m3_s):
    """Q3, the share of Q_in through the damping holes (the flow hole in parallel takes the
    rest, Q21 = Q_in - Q3), m^3/s; scalars or arrays."""
    return q_displaced_m3_s * plant.g_damping_holes_m3_s_Pa / plant.g_inner_m3_s_Pa


def cached_network(plant: Plant):
    """``network`` with a one-entry memory: the integrator's events are evaluated at the state
    of its last right-hand-side call, so most event evaluations cost nothing."""
    last = [None, None]

    def evaluate(x, v, xh, vh, extra=()):
        key = (x, v, xh, vh, *extra)
        if key != last[0]:
            last[0], last[1] = key, network(plant, x, v, xh, vh, extra)
        return last[1]
    return evaluate


def gas_state(plant: Plant, x: float, extra: tuple) -> GasState:
    """The gas charge at stroke ``x`` (m) and the extra states: its volume A_eff (l_a0 - x)
    with rigid oil, the state's with compressible oil; the polytrope, or the real gas at the
    temperature state."""
    state = plant.read_extra(extra)
    volume = (plant.area_m2 * (plant.column_m - x) if plant.oil_chambers is None
              else state.gas_volume_m3)
    if not volume > 0.0:
        raise IntegrationError(f"the gas volume {volume!r} m^3 is not positive at x = {x!r} m")
    if plant.real_gas is None:
        return polytropic_state(plant.p0_Pa, plant.gas_volume0_m3, volume,
                                plant.polytropic_index)
    return real_state(plant.real_gas, volume, state.gas_temperature_K)


def physical_network(plant: Plant, x: float, v: float, xh: float, vh: float,
                     extra: tuple) -> NetworkState:
    """:func:`network` of the physical model (the module docstring)."""
    gas = gas_state(plant, x, extra)
    if plant.oil_chambers is None and plant.orifice is None:
        return laminar_network(plant, gas.pressure_Pa, x, v, xh, vh, PhysicalFlows(gas))
    r_o, r_i = bore_radius(plant, x), plant.guide_radius_m
    length = plant.annulus_l0_m + max(xh, 0.0)
    q_couette = couette_flow_rate_kernel(r_i, r_o, vh)
    if plant.annulus_friction_correction is not None:
        gap = CalibratedGap(r_i, r_o, length, vh, plant.annulus_friction_correction)
    elif plant.annulus_bore_losses:
        gap = BoreGap(r_i, r_o, length, vh)
    else:
        gap = GapGeometry(r_i, r_o, length, vh)
    state = (x, v, xh, vh)
    if plant.oil_chambers is None:
        flows = _orifice_split(plant, plant.area_m2 * v, gap, q_couette, state)
        p_inner = gas.pressure_Pa + flows.dp_n1
        p_lower = p_inner + flows.dp_2n
    else:
        chambers = plant.read_extra(extra)
        p_lower, p_inner = chambers.chamber_lower_Pa, chambers.chamber_inner_Pa
        flows = _pressure_driven_flows(plant, p_lower - p_inner, p_inner - gas.pressure_Pa, gap,
                                       q_couette, state)
    wall = annulus_inner_wall_force_kernel(r_i, r_o, length, plant.viscosity_Pa_s,
                                           flows.annulus_friction_Pa, vh)
    q_n1 = flows.q1 + flows.q4 + flows.qv
    common = (p_lower, p_inner, gas.pressure_Pa, plant.area_m2 * v, flows.q1, flows.q4,
              flows.qv, wall)
    rigid = plant.oil_chambers is None
    driving = plant.area_m2 * v - plant.spool_area_m2 * vh - q_couette
    rest = (r_o, length, driving, flows.q3, flows.q21)
    if rigid:
        dissipation = flows.dp_2n * (flows.q3 + flows.q21) + flows.dp_n1 * q_n1 - wall * vh
        return NetworkState(*common, dissipation, *rest, PhysicalFlows(gas))
    m_2n, m_n1, dissipation = _compressible_dissipation(plant.oil_chambers, flows, p_lower,
                                                        p_inner, gas.pressure_Pa, wall * vh)
    return NetworkState(*common, dissipation, *rest, PhysicalFlows(gas, m_2n, m_n1))


class _Flows(NamedTuple):
    """The passages' drops (Pa), flows (m^3/s) and the annulus' friction drop (Pa) (a named
    tuple: built at every evaluation)."""
    dp_2n: float
    dp_n1: float
    q3: float
    q21: float
    q1: float
    q4: float
    qv: float
    annulus_friction_Pa: float


def _orifice_split(plant: Plant, q_in: float, gap: GapGeometry, q_couette: float,
                   state: tuple) -> _Flows:
    """Rigid oil, orifice law: Q_in through P2 -> Pn and Q_in - A_s v_h through Pn -> P1, each
    split by its root (:mod:`lumped.split`; ``state``: (x, v, x_h, v_h) for an error)."""
    holes, rho, mu = plant.orifice, plant.density_kg_m3, plant.viscosity_Pa_s
    q_spool_group = q_in - plant.spool_area_m2 * gap.wall_speed_m_s
    inner = inner_split(holes.inner_holes, holes.flow_hole, q_in, rho, mu, state,
                        plant.split_memory)
    group = spool_group_split(holes.spool_holes, holes.one_way_valve, gap, q_spool_group,
                              q_couette, rho, mu, state, plant.split_memory)
    return _Flows(inner.pressure_drop_Pa, group.pressure_drop_Pa, inner.q_inner_holes_m3_s,
                  inner.q_flow_hole_m3_s, group.q_spool_holes_m3_s, group.q_annulus_m3_s,
                  group.q_one_way_valve_m3_s, group.annulus_friction_drop_Pa)


def _pressure_driven_flows(plant: Plant, dp_2n: float, dp_n1: float, gap: GapGeometry,
                           q_couette: float, state) -> _Flows:
    """Compressible oil: each passage's flow at its own drop, by the law."""
    g_ann = annulus_conductance_kernel(gap.inner_radius_m, gap.outer_radius_m, gap.length_m,
                                       plant.viscosity_Pa_s)
    if plant.orifice is None:
        g_valve = plant.g_valve_m3_s_Pa if dp_n1 < 0.0 else 0.0
        q3 = plant.g_damping_holes_m3_s_Pa * dp_2n
        return _Flows(dp_2n, dp_n1, q3, plant.g_inner_m3_s_Pa * dp_2n - q3,
                      plant.g_spool_m3_s_Pa * dp_n1, g_ann * dp_n1 + q_couette,
                      g_valve * dp_n1, dp_n1)
    holes, rho, mu = plant.orifice, plant.density_kg_m3, plant.viscosity_Pa_s
    q4 = gap_flow(gap, dp_n1, q_couette, g_ann, rho, mu, state)
    return _Flows(dp_2n, dp_n1, hole_set_flow(holes.inner_holes, dp_2n, rho, mu)[0],
                  hole_set_flow(holes.flow_hole, dp_2n, rho, mu)[0],
                  hole_set_flow(holes.spool_holes, dp_n1, rho, mu)[0], q4,
                  valve_flow(holes.one_way_valve, dp_n1, rho, mu)[0],
                  gap_friction_drop(gap, q4, rho, mu))


def _compressible_dissipation(chambers, flows: _Flows, p2: float, pn: float, p1: float,
                              wall_power_W: float) -> tuple[float, float, float]:
    """Compressible oil: the mass flows P2 -> Pn and Pn -> P1 at the upstream density (kg/s)
    and the passages' dissipation m' (h_from - h_to) less the spool wall's power (W;
    :mod:`lumped.chambers`)."""
    m_2n = oil_chambers.passage_mass_flow(chambers, flows.q3 + flows.q21, p2, pn)
    m_n1 = (oil_chambers.passage_mass_flow(chambers, flows.q1 + flows.qv, pn, p1)
            + oil_chambers.passage_mass_flow(chambers, flows.q4, pn, p1))
    h2, hn, h1 = (oil_chambers.specific_enthalpy(chambers, p) for p in (p2, pn, p1))
    return m_2n, m_n1, m_2n * (h2 - hn) + m_n1 * (hn - h1) - wall_power_W
