"""How a flow divides between parallel passages with nonlinear laws (the physical model's
network): one monotone scalar root per group and evaluation, bracketed, never a silent failure.

A group of parallel passages shares one pressure drop dP and carries a given total flow Q.
With the orifice law a hole set's flow at a given dP is explicit
(:func:`lumped.passages.orifice_flow_rate_kernel`), the annulus' drop at a given flow is explicit
(:func:`lumped.passages.annulus_pressure_drop_kernel`). So

* the P2 -> Pn holes (damping holes and flow hole) are solved in the common drop itself:
  r = ln(Q3(dP) + Q21(dP)) - ln Q, increasing in ln dP (:func:`inner_split`);
* the Pn -> P1 group is solved in the annulus' flow q, which fixes the common drop
  dP = dP_annulus(q) (a monotone map): r(q) = q + Q1(dP) + Q22(dP) - Q, increasing with
  dr/dq >= 1, its bracket from the signs of the laws (:func:`spool_group_split`).

Newton steps with the analytic slopes, replaced by bisection whenever one leaves the shrinking
bracket or is not half the one before (the safeguard of Numerical Recipes' rtsafe, which ends
Newton's cycling about a kink of the laws, such as the one-way valve's opening at zero drop)
(:func:`monotone_root`), converge to SPLIT_TOLERANCE. Each root starts from the last
split of the same plant (:class:`SplitMemory`, a warm start: consecutive evaluations of the
integrator lie close), which changes the result only below that tolerance.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from lumped.discharge import corrected_gap_parts, corrected_hole_drop, corrected_hole_flow
from lumped.errors import IntegrationError
from lumped.passages import (annulus_bore_pressure_drop_parts_kernel,
                             annulus_friction_drop_kernel, annulus_pressure_drop_parts_kernel,
                             orifice_flow_rate_kernel, orifice_pressure_drop_kernel)

SPLIT_TOLERANCE = 1e-13
"""Newton stops once a step is below this fraction of the root's scale (the drop itself, or
the flows of the group)."""
SPLIT_MAX_ITERATIONS = 200


class SplitError(IntegrationError):
    """A group's split did not converge inside its bracket (names the group and the state)."""


@dataclass(frozen=True)
class HoleSet:
    """``count`` identical round holes in parallel (m), with an optional C_d correction of a
    calibration (:func:`lumped.discharge.hole_correction`; None: the orifice law itself)."""
    diameter_m: float
    length_m: float
    count: int
    correction: object = None


class GapGeometry(NamedTuple):
    """The annular gap at one state: radii and length in m, the inner wall's speed in m/s
    (positive along the flow; a named tuple: built at every evaluation)."""
    inner_radius_m: float
    outer_radius_m: float
    length_m: float
    wall_speed_m_s: float


class BoreGap(NamedTuple):
    """:class:`GapGeometry` of a gap between chambers spanning its bore: its drop by
    :func:`lumped.passages.annulus_bore_pressure_drop_Pa` (area-ratio minor losses)."""
    inner_radius_m: float
    outer_radius_m: float
    length_m: float
    wall_speed_m_s: float


class CalibratedGap(NamedTuple):
    """:class:`GapGeometry` with a calibration's friction multiplier
    (:func:`lumped.discharge.friction_correction`): the same four fields, then the correction
    (a type of its own, so that GapGeometry stays four floats)."""
    inner_radius_m: float
    outer_radius_m: float
    length_m: float
    wall_speed_m_s: float
    friction_correction: object


def hole_set_drop(holes: HoleSet, q: float, rho: float, mu: float) -> tuple[float, float]:
    """(dP in Pa, d(dP)/dQ in Pa s m^-3) of a hole set carrying the total flow ``q`` (m^3/s)."""
    if holes.correction is None:
        drop, slope = orifice_pressure_drop_kernel(q / holes.count, holes.diameter_m,
                                                   holes.length_m, rho, mu)
    else:
        drop, slope = corrected_hole_drop(q / holes.count, holes.diameter_m, holes.length_m,
                                          rho, mu, holes.correction)
    return drop, slope / holes.count


def hole_set_flow(holes: HoleSet, dp: float, rho: float, mu: float) -> tuple[float, float]:
    """(Q in m^3/s, dQ/d(dP) in m^3 s^-1 Pa^-1) of a hole set at the drop ``dp`` (Pa)."""
    if holes.correction is None:
        q, slope = orifice_flow_rate_kernel(dp, holes.diameter_m, holes.length_m, rho, mu)
    else:
        q, slope = corrected_hole_flow(dp, holes.diameter_m, holes.length_m, rho, mu,
                                       holes.correction)
    return holes.count * q, holes.count * slope


def gap_drop(gap: GapGeometry, q: float, rho: float, mu: float) -> tuple[float, float, float]:
    """(dP in Pa, d(dP)/dQ, its friction part in Pa) of the annulus carrying ``q`` (m^3/s,
    with its dragged flow)."""
    if isinstance(gap, CalibratedGap):
        return corrected_gap_parts(q, gap.inner_radius_m, gap.outer_radius_m, gap.length_m,
                                   rho, mu, gap.wall_speed_m_s, gap.friction_correction)
    if isinstance(gap, BoreGap):
        return annulus_bore_pressure_drop_parts_kernel(q, *gap[:3], rho, mu, gap.wall_speed_m_s)
    return annulus_pressure_drop_parts_kernel(q, gap.inner_radius_m, gap.outer_radius_m,
                                              gap.length_m, rho, mu, gap.wall_speed_m_s)


def gap_friction_drop(gap: GapGeometry, q: float, rho: float, mu: float) -> float:
    """The friction part of :func:`gap_drop` in Pa (the drop along the gap's walls)."""
    if isinstance(gap, (CalibratedGap, BoreGap)):
        return gap_drop(gap, q, rho, mu)[2]
    return annulus_friction_drop_kernel(q, gap.inner_radius_m, gap.outer_radius_m,
                                        gap.length_m, rho, mu, gap.wall_speed_m_s)[0]


def monotone_root(residual, lo: float, hi: float, guess: float, scale: float | None,
                  what) -> float:
    """The root in [lo, hi] of an increasing ``residual(x) -> (r, dr/dx)`` with r(lo) <= 0 <=
    r(hi) (``hi`` may be inf): Newton from ``guess``, bisection whenever a step leaves the
    shrinking bracket or (the bracket finite) is not half the step before; it stops when the next step would be below SPLIT_TOLERANCE of ``scale``
    (None: of the root itself) and returns the last point evaluated (so that the residual's
    by-products there are the root's).

    Raises
    ------
    SplitError
        No convergence in SPLIT_MAX_ITERATIONS, a slope that is not positive, or a root pinned
        at an end of the bracket whose residual has the wrong sign there (the bracket did not
        hold); the message names ``what()`` (built only then).
    """
    ends = (lo, hi)
    if lo == hi:
        residual(lo)
        return lo
    x = min(max(guess, lo), hi)
    last_step = math.inf
    for _ in range(SPLIT_MAX_ITERATIONS):
        r, slope = residual(x)
        if r == 0.0:
            return x
        if r < 0.0:
            lo = x
        else:
            hi = x
        if not slope > 0.0:
            raise SplitError(f"{what()}: the law's slope {slope!r} at {x!r} is not positive")
        new = x - r / slope
        if not lo <= new <= hi or (abs(2.0 * r) > abs(last_step * slope)
                                   and math.isfinite(hi - lo)):
            new = 0.5 * (lo + hi)      # Newton left the bracket or did not halve the step
        last_step = new - x
        tolerance = SPLIT_TOLERANCE * (abs(new) if scale is None else scale)
        if abs(new - x) <= tolerance:
            _check_not_pinned(residual, x, ends, tolerance, what)
            return x
        x = new
    raise SplitError(f"{what()}: the split between parallel passages did not converge in "
                     f"{SPLIT_MAX_ITERATIONS} iterations (bracket [{lo!r}, {hi!r}])")


def _check_not_pinned(residual, x: float, ends: tuple[float, float], tolerance: float,
                      what) -> None:
    """Raise if ``x`` sits at an end of the bracket (within the last steps' size) whose
    residual has the wrong sign."""
    for end, sign in zip(ends, (-1.0, 1.0)):
        if abs(x - end) <= 4.0 * tolerance:
            if sign * residual(end)[0] < 0.0:
                raise SplitError(f"{what()}: the bracket [{ends[0]!r}, {ends[1]!r}] holds no "
                                 f"root (residual {residual(end)[0]!r} at {end!r})")
            residual(x)   # the caller reads the residual's by-products at x


@dataclass
class SplitMemory:
    """The last split of a plant's groups, to start the next root from (a warm start): the
    P2 -> Pn holes' |Q| (m^3/s; 0: none yet), |dP| (Pa) and d ln dP / d ln Q there, and the
    annulus' share (q - Q_U) / (Q - Q_U) of the pressure-driven flow of the Pn -> P1 group."""
    inner_flow_m3_s: float = 0.0
    inner_drop_Pa: float = 0.0
    inner_exponent: float = 2.0
    annulus_share: float = 0.5

    def inner_guess(self, flow_m3_s: float, sets, rho: float) -> float:
        """|dP| at |Q| = ``flow_m3_s``: the last root's power law dP ~ Q^k, or without one the
        holes' areas at a square-edged C_d."""
        if self.inner_flow_m3_s == 0.0:
            return _sharp_edged_coefficient(sets, rho) * flow_m3_s * flow_m3_s
        return self.inner_drop_Pa * (flow_m3_s / self.inner_flow_m3_s) ** self.inner_exponent


@dataclass(frozen=True, slots=True)
class InnerSplit:
    """The P2 -> Pn group at one state: drop (Pa) and the flows (m^3/s) of its hole sets."""
    pressure_drop_Pa: float
    q_inner_holes_m3_s: float
    q_flow_hole_m3_s: float


def _require_finite_flow(q: float, what) -> None:
    if not math.isfinite(q):
        raise SplitError(f"{what()}: the flow to split is {q!r}")


def state_label(state) -> str:
    """The state (x, v, x_h, v_h) of an error message."""
    x, v, xh, vh = state
    return f"x = {x!r} m, v = {v!r} m/s, x_h = {xh!r} m, v_h = {vh!r} m/s"


def inner_split(damping: HoleSet, flow: HoleSet, q_total: float, rho: float, mu: float,
                state: tuple, memory: SplitMemory) -> InnerSplit:
    """Split ``q_total`` (m^3/s) between the damping holes and the flow hole (orifice law).

    The root in the common drop's magnitude p of ln(Q3(p) + Q21(p)) - ln |Q| (the laws are
    odd), increasing in ln p over the whole line, nearly linear there (slope 1 creeping, 1/2
    turbulent); started from ``memory``'s last root (:meth:`SplitMemory.inner_guess`).
    """
    def what():
        return f"[inner_holes] || [flow_hole] at {state_label(state)}"
    _require_finite_flow(q_total, what)
    if q_total == 0.0:
        return InnerSplit(0.0, 0.0, 0.0)
    magnitude = abs(q_total)
    log_flow = math.log(magnitude)
    at_root = [0.0, 0.0, 0.0]   # the drop, the damping holes' flow, the group's dQ/d(dP)

    def residual(u):   # in u = ln |dP|: ln Q(dP) is nearly linear in u (slope 1/2 to 1)
        p = math.exp(u)
        q_damping, damping_slope = hole_set_flow(damping, p, rho, mu)
        q_flow, flow_slope = hole_set_flow(flow, p, rho, mu)
        total, slope = q_damping + q_flow, damping_slope + flow_slope
        at_root[:] = p, q_damping, slope
        return math.log(total) - log_flow, p * slope / total

    guess = math.log(memory.inner_guess(magnitude, (damping, flow), rho))
    monotone_root(residual, -math.inf, math.inf, guess, 1.0, what)
    drop = at_root[0]
    memory.inner_flow_m3_s, memory.inner_drop_Pa = magnitude, drop
    memory.inner_exponent = magnitude / (drop * at_root[2])
    q_damping = math.copysign(at_root[1], q_total)
    return InnerSplit(math.copysign(drop, q_total), q_damping, q_total - q_damping)


SHARP_EDGE_DISCHARGE_COEFFICIENT = 0.6   # a first guess of the drop only


def _sharp_edged_coefficient(sets, rho: float) -> float:
    """rho / (2 (C_d A)^2) of hole sets in parallel at C_d = 0.6, Pa s^2 m^-6."""
    area = sum(h.count * math.pi * h.diameter_m**2 / 4.0 for h in sets)
    return rho / (2.0 * (SHARP_EDGE_DISCHARGE_COEFFICIENT * area) ** 2)


@dataclass(frozen=True, slots=True)
class SpoolGroupSplit:
    """The Pn -> P1 group at one state: drop (Pa), flows (m^3/s) and the annulus' friction
    drop along its walls (Pa)."""
    pressure_drop_Pa: float
    q_spool_holes_m3_s: float
    q_annulus_m3_s: float
    q_one_way_valve_m3_s: float
    annulus_friction_drop_Pa: float


def valve_flow(valve: HoleSet, dp: float, rho: float, mu: float) -> tuple[float, float]:
    """The one-way valve: closed while Pn >= P1 (dp >= 0), the orifice law when Pn < P1."""
    return hole_set_flow(valve, dp, rho, mu) if dp < 0.0 else (0.0, 0.0)


def spool_group_split(spool: HoleSet, valve: HoleSet, gap: GapGeometry, q_total: float,
                      couette_m3_s: float, rho: float, mu: float, state: tuple,
                      memory: SplitMemory) -> SpoolGroupSplit:
    """Split ``q_total`` (m^3/s, Q_in - A_s v_h) between the spool holes, the annulus (with the
    flow ``couette_m3_s`` its moving wall drags) and the one-way valve.

    Pivot: the annulus' flow q. Its drop is >= 0 for q >= max(0, Q_U) and <= 0 for
    q <= min(0, Q_U), and the holes follow the drop's sign, so the residual is >= 0 at
    max(Q, 0, Q_U) and <= 0 at min(Q, 0, Q_U): that is the bracket. Started from ``memory``'s
    share of the pressure-driven flow.
    """
    at_root = [0.0, 0.0, 0.0]   # drop, valve flow, friction drop

    def residual(q):
        drop, drop_slope, friction = gap_drop(gap, q, rho, mu)
        q_spool, spool_slope = hole_set_flow(spool, drop, rho, mu)
        q_valve, valve_slope = valve_flow(valve, drop, rho, mu)
        at_root[:] = drop, q_valve, friction
        return q + q_spool + q_valve - q_total, 1.0 + (spool_slope + valve_slope) * drop_slope

    def what():
        return f"[spool_holes] || [annulus] || [one_way_valve] at {state_label(state)}"
    _require_finite_flow(q_total + couette_m3_s, what)
    ends = (q_total, 0.0, couette_m3_s)
    driven = q_total - couette_m3_s
    q = monotone_root(residual, min(ends), max(ends),
                      couette_m3_s + memory.annulus_share * driven,
                      max(abs(q_total), abs(couette_m3_s)), what)
    if driven != 0.0:
        memory.annulus_share = min(max((q - couette_m3_s) / driven, 0.0), 1.0)
    drop, q_valve, friction = at_root
    return SpoolGroupSplit(drop, q_total - q - q_valve, q, q_valve, friction)


def gap_flow(gap: GapGeometry, dp: float, couette_m3_s: float, conductance_m3_s_Pa: float,
             rho: float, mu: float, state: tuple) -> float:
    """The annulus' flow (m^3/s) at a given drop ``dp`` (Pa): the root of gap_drop(q) = dp.

    Bracket: Churchill's friction is never below the laminar annulus' (conductance G, m^3/s/Pa)
    and the minor losses take the sign of q, so for dp > 0 the drop is >= dp at
    max(0, Q_U) + G dp and <= 0 at min(0, Q_U) (mirrored for dp < 0). Started from the laminar
    annulus, G dp + Q_U. A calibration's friction multiplier F widens G to G / min F (a
    :class:`BoreGap` has the same friction, other minor losses of q's sign: the same bracket).
    """
    def residual(q):
        drop, slope, _ = gap_drop(gap, q, rho, mu)
        return drop - dp, slope

    if isinstance(gap, CalibratedGap):
        conductance_m3_s_Pa /= math.exp(gap.friction_correction.bounds()[0])

    lo = min(0.0, couette_m3_s) + conductance_m3_s_Pa * min(dp, 0.0)
    hi = max(0.0, couette_m3_s) + conductance_m3_s_Pa * max(dp, 0.0)
    return monotone_root(residual, lo, hi, conductance_m3_s_Pa * dp + couette_m3_s, hi - lo,
                         lambda: f"[annulus] at dP = {dp!r} Pa, {state_label(state)}")
