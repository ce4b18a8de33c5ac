"""The bodies' equations of motion (paper eqs. 1-10, in the self-consistent reading), the
spool's contacts, the right-hand side for the integrator, impacts and touchdown.

State ``y = [x, v, x_h, v_h, e_diss]``:

* ``x`` (m), ``v`` (m/s): stroke of the inner cylinder with the vehicle, downward positive;
* ``x_h`` (m), ``v_h`` (m/s): spool-valve travel relative to the inner cylinder, upward positive;
* ``e_diss`` (J): energy dissipated so far (a quadrature carried for the energy check).

Bodies (see docs/model.md for the derivation; the two equations conserve energy exactly):

    (M + m_h) x'' - m_h x_h'' = (M + m_h) g - P2 A_eff
    m_h (x_h'' - x'') = (Pn - P1) A_s - m_h g - k (x0 + x_h) + N_stops + F_wall

with M = m_r + m_n and F_wall the annulus' viscous force on the spool (the network:
:mod:`lumped.network`). With an oil inertance (:mod:`lumped.plant`) its inertial pressure
I_n1 D' + 1/2 (dI_n1/dt) D (the circuit's, not Lagrange's) acts on both bodies, so the
accelerations solve a 2 x 2 mass matrix; the oil's kinetic energy enters the mechanical energy
(:mod:`lumped.energy`; docs/model.md, "Oil inertia (optional)").

The spool's stops are contacts (seat at x_h = 0, upper stop at the travel maximum): on a stop
the spool moves with the inner cylinder; it leaves when the stop's reaction falls to zero and
lands with a perfectly inelastic impact (events of the integrator).
"""
from __future__ import annotations

from enum import StrEnum
from typing import NamedTuple

from lumped.energy import kinetic_energy
from lumped.network import NetworkState, network
from lumped.plant import (BoreRegion, Plant, spool_group_inertance,
                          spool_group_inertance_slopes)
from lumped.states import extra_rates


class SpoolMode(StrEnum):
    """Contact state of the spool (its value is the name stored in the history)."""
    SEATED = "seated"      # on its seat, x_h = 0, moving with the inner cylinder
    FREE = "free"          # between its stops
    AT_TOP = "at_top"      # on its upper travel stop, x_h = travel max


def spool_free_force(plant: Plant, net: NetworkState, x_h: float) -> float:
    """Net upward force on the spool without its stop reaction, in N:
    (Pn - P1) A_s - m_h g - k (x0 + x_h) + F_wall."""
    return ((net.p_inner_Pa - net.p_upper_Pa) * plant.spool_area_m2
            - plant.mass_spool_kg * plant.gravity_m_s2
            - plant.spring_N_m * (plant.preload_m + x_h) + net.spool_wall_force_N)


class Accelerations(NamedTuple):
    """The bodies' accelerations at one state and the network that drives them (an immutable
    record: a named tuple, built at every right-hand side).

    Attributes
    ----------
    acceleration_m_s2 : float
        x'', the inner cylinder's (and vehicle's), downward positive.
    spool_acceleration_m_s2 : float
        x_h'', the spool's relative to the inner cylinder, upward positive (0 on a stop).
    network : NetworkState
        With the oil's inertial pressures when an inertance is on.
    stop_reaction_N : float
        On a stop, the stop's reaction (the spool leaves the stop when it falls to zero);
        0 when free.
    """
    acceleration_m_s2: float
    spool_acceleration_m_s2: float
    network: NetworkState
    stop_reaction_N: float


def accelerations(plant: Plant, x: float, v: float, xh: float, vh: float,
                  mode: str = SpoolMode.SEATED, net: NetworkState | None = None,
                  extra: tuple = (), region: BoreRegion | None = None) -> Accelerations:
    """Accelerations (m/s^2) of the inner cylinder and of the spool (relative), and the network.

    With an oil inertance the network's pressures are raised by their inertial parts: P2 by
    I A_eff x'' of the P2 -> Pn group, P2 and Pn by the Pn -> P1 group's
    p_I = I_n1 D' + 1/2 (dI_n1/dt) D, D = A_eff v - A_s v_h (the slow-change limit of the
    two R-I branches whose shares change with the state; p_I D = d/dt (1/2 I_n1 D^2)).
    Both act on the bodies, P2 on A_eff and Pn on A_s, so the accelerations solve a 2 x 2
    mass matrix (:func:`body_mass_matrix`) and the oil stores 1/2 m_a v^2 + 1/2 I_n1 D^2.
    ``extra``: the physical model's states (:attr:`lumped.plant.Plant.extra_state_names`);
    ``region``: the side of the bore profile's ends whose dI_n1/dx to take
    (:func:`lumped.plant.bore_slope`; default: the side ``x`` lies on).
    """
    net = network(plant, x, v, xh, vh, extra) if net is None else net
    area, a_s = plant.area_m2, plant.spool_area_m2
    inertia, slope_x, slope_xh = spool_group_inertance_slopes(plant, x, xh, region)
    flow = area * v - a_s * vh
    half_rate = 0.5 * (slope_x * v + slope_xh * vh) * flow      # 1/2 (dI_n1/dt) D, Pa
    f_body = (plant.mass_body_kg + plant.mass_spool_kg) * plant.gravity_m_s2 \
        - (net.p_lower_Pa + half_rate) * area
    f_spool = spool_free_force(plant, net, xh) + half_rate * a_s
    m11, m12, m22 = _mass_matrix(plant, inertia)
    if mode == SpoolMode.FREE:
        (a, ah), reaction = _solve_mass_matrix((m11, m12, m22), f_body, f_spool), 0.0
    else:
        a, ah = f_body / m11, 0.0
        push = m12 * a - f_spool       # the stop's force on the spool along x_h (up positive)
        reaction = push if mode == SpoolMode.SEATED else -push
    return Accelerations(a, ah, _with_inertia(plant, net, a, inertia * (area * a - a_s * ah)
                                              + half_rate), reaction)


def _with_inertia(plant: Plant, net: NetworkState, a: float, group_dp: float) -> NetworkState:
    """The network with the oil's inertial pressures: P2 raised by I A_eff x'' of the P2 -> Pn
    group and by the Pn -> P1 group's ``group_dp`` (Pa), Pn by ``group_dp``."""
    if plant.inertance_inner_kg_m4 == 0.0 and group_dp == 0.0:
        return net
    return net._replace(
        p_lower_Pa=net.p_lower_Pa + plant.inertance_inner_kg_m4 * plant.area_m2 * a
        + group_dp, p_inner_Pa=net.p_inner_Pa + group_dp)


def rhs(plant: Plant, mode: str = SpoolMode.SEATED, evaluate=None,
        region: BoreRegion | None = None):
    """Right-hand side f(t, y) for scipy.integrate.solve_ivp, closed over ``plant``, the
    spool's contact ``mode`` and, optionally, the bore's ``region`` whose dI_n1/dx it takes
    (:func:`accelerations`; ``evaluate``: a cached network, see :func:`cached_network`);
    the physical model's states follow the first five (:func:`lumped.states.extra_rates`)."""
    evaluate = evaluate or (lambda x, v, xh, vh, extra=(): network(plant, x, v, xh, vh, extra))
    if plant.extra_state_names:
        return _physical_rhs(plant, mode, evaluate, region)

    def f(t, y):
        x, v, xh, vh = float(y[0]), float(y[1]), float(y[2]), float(y[3])
        if not x < plant.column_m:
            return [v, 0.0, vh, 0.0, 0.0]  # keeps the solver from a complex power; event stops it
        acc = accelerations(plant, x, v, xh, vh, mode, evaluate(x, v, xh, vh), region=region)
        return [v, acc.acceleration_m_s2, vh, acc.spool_acceleration_m_s2,
                acc.network.dissipation_W]
    return f


def _physical_rhs(plant: Plant, mode: str, evaluate, region: BoreRegion | None):
    count = len(plant.extra_state_names)

    def f(t, y):
        x, v, xh, vh = float(y[0]), float(y[1]), float(y[2]), float(y[3])
        if not x < plant.column_m:
            return [v, 0.0, vh, 0.0, 0.0] + [0.0] * count   # the end-of-stroke event stops it
        extra = tuple(float(value) for value in y[5:])
        acc = accelerations(plant, x, v, xh, vh, mode, evaluate(x, v, xh, vh, extra), extra,
                            region)
        return [v, acc.acceleration_m_s2, vh, acc.spool_acceleration_m_s2,
                acc.network.dissipation_W] + extra_rates(plant, x, v, xh, vh, acc.network)
    return f


def body_mass_matrix(plant: Plant, x: float, xh: float) -> tuple[float, float, float]:
    """(M_11, M_12, M_22) of the kinetic energy in (v, v_h), kg: bodies, the P2 -> Pn oil's
    added mass and the Pn -> P1 group's I_n1 (x, x_h) on D = A_eff v - A_s v_h."""
    return _mass_matrix(plant, spool_group_inertance(plant, x, xh))


def _solve_mass_matrix(matrix: tuple[float, float, float], b1: float, b2: float
                       ) -> tuple[float, float]:
    """Solve [[M_11, M_12], [M_12, M_22]] (u, u_h) = (b1, b2) (Cramer's rule)."""
    m11, m12, m22 = matrix
    det = m11 * m22 - m12 * m12
    return (m22 * b1 - m12 * b2) / det, (m11 * b2 - m12 * b1) / det


def _mass_matrix(plant: Plant, inertia: float) -> tuple[float, float, float]:
    area, a_s, m_h = plant.area_m2, plant.spool_area_m2, plant.mass_spool_kg
    return (plant.mass_body_kg + m_h + plant.added_mass_kg + inertia * area * area,
            -m_h - inertia * area * a_s, m_h + inertia * a_s * a_s)


def impact(plant: Plant, x: float, v: float, xh: float, vh: float) -> tuple[float, float]:
    """Perfectly inelastic spool-stop impact at (x, x_h): the stop's impulse acts along x_h
    only, so the generalized momentum M_11 v + M_12 v_h (bodies and oil) is kept and v_h is
    lost. Returns (new body velocity in m/s, energy dissipated in J)."""
    m11, m12, m22 = body_mass_matrix(plant, x, xh)
    return v + m12 * vh / m11, 0.5 * (m22 - m12 * m12 / m11) * vh * vh


def touchdown(plant: Plant, v0: float) -> tuple[float, float, float]:
    """Body and spool velocities just after touchdown (m/s) and the energy lost there (J).

    The oil in the passages is at rest when the outer cylinder meets the ground and,
    incompressible, must take the flow at once: a perfectly inelastic start. Its impulse acts
    on the body and on the spool, so both generalized momenta of the bodies moving at v0,
    ((M + m_h) v0, -m_h v0), are kept, M (v, v_h) = that, unless the spool would then move into
    its seat (v_h < 0): the seat's impulse then holds it, v_h = 0 and (M + m_h) v0 = M_11 v.
    Without an inertance, (v0, 0, 0) exactly.

    Returns
    -------
    tuple
        (v, v_h, loss): v_h > 0 means the start's impulse lifts the spool off its seat.
    """
    m11, m12, m22 = body_mass_matrix(plant, 0.0, 0.0)
    m = plant.mass_body_kg + plant.mass_spool_kg
    if m11 == m:
        return v0, 0.0, 0.0
    p_body, p_spool = m * v0, -plant.mass_spool_kg * v0
    v, vh = _solve_mass_matrix((m11, m12, m22), p_body, p_spool)
    if vh < 0.0:
        v, vh = p_body / m11, 0.0
    return v, vh, 0.5 * m * v0 * v0 - kinetic_energy(plant, 0.0, v, 0.0, vh)


def resistant_force_N(plant: Plant, p_lower_Pa):
    """The buffer's force on the vehicle, F = P2 A_eff (reading R11), in N."""
    return p_lower_Pa * plant.area_m2


def overload(plant: Plant, acceleration_m_s2):
    """What an accelerometer on the vehicle reads, 1 - x''/g, in g (reading R11)."""
    return 1.0 - acceleration_m_s2 / plant.gravity_m_s2
