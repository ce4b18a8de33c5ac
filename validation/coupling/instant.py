"""The buffer's passages at the lumped landing's maximum compression: the state of each passage
(flow, its rate, pressures, geometry) at the ``max_stroke`` event, the groups of eq. 10 combined
from CFD conductances and inertances, and one damping hole marched through that instant."""
from __future__ import annotations

import math

from flow2d.cases.buffer import passage_geometry
from lumped.history import network_at, rate_at
from lumped.network import NetworkState, damping_hole_flow_m3_s
from lumped.passages import parallel_inertance, passage_inertance_kernel

from validation.coupling.hole_transient import (TRANSIENT_START_REYNOLDS, hole_transient,
                                                transient_start_s)
from validation.coupling.quasi_steady import InstantResult, InstantState, inertial_pressure_Pa
from validation.resolution import TRANSIENT_STEPS

UPSTREAM_GROUP = ("inner_holes", "flow_hole")            # P2 -> Pn
DOWNSTREAM_GROUP = ("spool_holes", "annulus", "one_way_valve")  # Pn -> P1
TRANSIENT_END_AFTER_S = 1.0e-4   # the damping-hole march ends this long after t_max


def passage_states(buffer, landing) -> tuple[dict[str, InstantState], NetworkState]:
    """Every passage's flow, pressures and geometry at the landing's max_stroke event, and the
    lumped network there (a lumped.network.NetworkState)."""
    event = landing.events["max_stroke"]
    net = network_at(landing, "max_stroke")
    q3, q21 = _damping_group_flows(landing.plant, net)
    flows = {"inner_holes": q3, "flow_hole": q21, "spool_holes": net.q_spool_holes_m3_s,
             "annulus": net.q_annulus_m3_s, "one_way_valve": net.q_one_way_valve_m3_s}
    rates = {name: rate_at(landing.history, f"q_{name}_m3_s", event.time_s) for name in flows}
    mu, rho = buffer.oil.viscosity_Pa_s, buffer.oil.density_kg_m3
    states = {}
    for name, q in flows.items():
        g = passage_geometry(buffer, name, 2 * net.bore_radius_m, net.annulus_length_m,
                             event.spool_velocity_m_s) if name == "annulus" \
            else passage_geometry(buffer, name)
        up, down = ((net.p_lower_Pa, net.p_inner_Pa) if name in UPSTREAM_GROUP
                    else (net.p_inner_Pa, net.p_upper_Pa))
        states[name] = InstantState(event.time_s, g, float(q), rates[name], up, down,
                                    g.reynolds(q, mu, rho))
    return states, net


def _damping_group_flows(plant, net: NetworkState) -> tuple[float, float]:
    """(damping holes, flow hole) flows, m^3/s: the displaced flow split by the laminar
    conductances in the paper's model; the network's own in the physical model (compressible
    oil: the lower chamber's outflow is not the displaced flow)."""
    if plant.is_physical:
        return net.q_inner_holes_m3_s, net.q_flow_hole_m3_s
    q_in = net.q_displaced_m3_s
    q3 = damping_hole_flow_m3_s(plant, q_in)
    return q3, q_in - q3


def group_dp(results: dict[str, InstantResult], names, driving_m3_s: float) -> float:
    """Pressure drop of passages in parallel from their CFD conductances: Q / sum(1 / R)."""
    conductance = sum(1.0 / results[n].resistance_Pa_s_m3 for n in names
                      if n in results and math.isfinite(results[n].resistance_Pa_s_m3))
    return driving_m3_s / conductance if conductance > 0 else 0.0


def group_inertial_dp(states: dict[str, InstantState], names, rho: float) -> float:
    """rho dQ/dt / sum(n A / L) of passages in parallel sharing one pressure drop, Pa."""
    carrying = [states[n] for n in names if states[n].flow_rate_m3_s != 0.0]
    if not carrying:
        return 0.0
    rate = sum(s.flow_rate_rate_m3_s2 for s in carrying)
    return rate * parallel_inertance(*(passage_inertance_kernel(
        s.geometry.flow_area_m2, s.geometry.length_m, rho, s.geometry.count) for s in carrying))


def inner_group_transient(buffer, landing, states, cells_per_radius: int | None,
                          steps: int = TRANSIENT_STEPS):
    """Transient CFD of one damping hole through maximum compression, and the P_2 -> P_n group
    dP it implies (scaled by the group's plug inertance over the hole's: the flow hole in
    parallel shares the pressure drop). Returns (trace, group dP at t_max in Pa)."""
    t_max = float(landing.events["max_stroke"].time_s)
    geometry = states["inner_holes"].geometry
    t0 = transient_start_s(landing.history, "inner_holes", t_max, TRANSIENT_START_REYNOLDS)
    t1 = t_max + TRANSIENT_END_AFTER_S
    trace = hole_transient(geometry, landing.history, t0, t1, (t1 - t0) / steps,
                           buffer.oil.viscosity_Pa_s, buffer.oil.density_kg_m3, cells_per_radius)
    rho = buffer.oil.density_kg_m3
    scale = group_inertial_dp(states, UPSTREAM_GROUP, rho) / inertial_pressure_Pa(
        geometry, states["inner_holes"].flow_rate_rate_m3_s2, rho)
    return trace, trace.dp_at(t_max) * scale
