"""Integrate one landing: adaptive stiff integration with events, or the paper's fixed-step RK4.

The spool's stops make the system hybrid: the integration runs in segments, each in one
contact mode (:class:`lumped.dynamics.SpoolMode`), and an event (lift-off, landing on a stop)
ends a segment. With the Pn -> P1 group's inertance the bore profile's ends end a segment too
(the right-hand side jumps there; each segment holds one :class:`lumped.plant.BoreRegion`).
The compression -> recovery switch (the one-way valve opening) and the maximum stroke are
recorded as events too; reaching the end of stroke ends the landing, flagged.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from lumped.calibration import Calibration
from lumped.dynamics import SpoolMode, accelerations, impact, rhs, touchdown
from lumped.errors import IntegrationError, ParameterError
from lumped.events import EVENT_SAMPLES, Event, Segment, with_event_samples, with_peaks
from lumped.history import build_history
from lumped.metrics import LandingMetrics, compute_metrics, is_settled
from lumped.network import cached_network
from lumped.parameters import BufferParameters
from lumped.plant import (CHAMBER_INNER, CHAMBER_LOWER, GAS_TEMPERATURE, GAS_VOLUME,
                          HEAT_TO_WALL, BoreRegion, Plant, bore_ends_m, bore_region,
                          build_plant, has_inertance_slope_jumps)

ADAPTIVE_METHODS = ("LSODA", "Radau", "BDF", "RK45", "DOP853")
DEFAULT_RTOL = 1e-6
PHYSICAL_RTOL = 1e-7
"""The physical model's default relative tolerance: its further states carry energy (a kelvin
of the real gas is 73 J, the chambers' pressures hold the oil's compression energy), and at
1e-6 its energy residual reaches 2-4e-6 of the landing energy; at 1e-7 it stays below 1e-6
(docs/model.md, "Physical model")."""
METHODS = ADAPTIVE_METHODS + ("RK4",)
RK4_STEP_S = 1.0e-3
MAX_SEGMENTS = 5000
ATOL_SCALE = np.array([1e-3, 1e-3, 1e-4, 1e-3, 1.0])  # m, m/s, m, m/s, J
EXTRA_ATOL_SCALE = {GAS_TEMPERATURE: 1e-2, HEAT_TO_WALL: 1.0, CHAMBER_LOWER: 1e3,
                    CHAMBER_INNER: 1e3, GAS_VOLUME: 1e-7}   # K, J, Pa, Pa, m^3


def atol_scale(plant: Plant) -> np.ndarray:
    """The absolute tolerance per state divided by rtol (units of each state)."""
    if not plant.extra_state_names:
        return ATOL_SCALE
    return np.concatenate([ATOL_SCALE, [EXTRA_ATOL_SCALE[n] for n in plant.extra_state_names]])


def _dense_between(fun, method, rtol, atol, max_step, t0, y0, t1):
    """The solution from state ``y0`` at ``t0`` to ``t1`` as a callable of t (dense output)."""
    return solve_ivp(fun, (t0, t1), y0, method=method, rtol=rtol, atol=atol,
                     max_step=max_step, dense_output=True).sol


@dataclass(frozen=True)
class LandingResult:
    """One landing: its time history, its metrics and the events met, by name (the first
    of each: "max_stroke", "valve_opens", "bottom_out", "spool_leaves_seat", ...)."""
    history: pd.DataFrame
    metrics: LandingMetrics
    events: dict[str, Event]
    method: str
    bottomed_out: bool
    plant: Plant = field(repr=False)


def simulate(buffer: BufferParameters, v0: float = 3.0, mass: float | None = None,
             damper: str = "variable", t_end: float = 2.0, method: str = "LSODA",
             rtol: float | None = None, fixed_diameter_m: float | None = None,
             calibration: Calibration | None = None, max_step: float = 0.01,
             locate_peaks: bool = True,
             overrides: dict[tuple[str, str], float] | None = None) -> LandingResult:
    """Simulate one landing from touchdown.

    Parameters
    ----------
    buffer : BufferParameters
        From :func:`lumped.load_buffer`.
    v0 : float
        Touchdown speed in m/s (positive, downward).
    mass : float, optional
        Vehicle mass m_r in kg (default: the data file's).
    damper : {"variable", "fixed"}
        Tapered annular chamber (d_7 -> d_6) or a constant one (Table 2).
    t_end : float
        End time in s.
    method : str
        "LSODA" (default; switches to BDF when stiff), "Radau", "BDF", "RK45", "DOP853",
        or "RK4" (the paper's fixed 1 ms step).
    rtol : float, optional
        Relative tolerance of the adaptive methods (atol is scaled from it); default
        DEFAULT_RTOL for the paper's model, PHYSICAL_RTOL for the physical model.
    fixed_diameter_m : float, optional
        Chamber diameter of the fixed damper in m (default: Table 2's first).
    calibration : Calibration, optional
        Resistance factors from flow2d (and, optionally, the oil's inertance: the landing then
        starts with the inelastic start of the oil, :func:`lumped.dynamics.touchdown`).
    max_step : float
        Largest step of the adaptive methods in s (resolves the output).
    locate_peaks : bool
        Locate the peaks of lumped.events.PEAK_COLUMNS between the adaptive solver's steps
        (False: the steps alone, to measure what locating them changes).
    overrides : dict, optional
        ``{(section, key): value}`` of the parameter file replaced for this landing alone
        (:meth:`lumped.parameters.BufferParameters.with_values`, validated again), e.g.
        ``{("oil", "viscosity_Pa_s"): 0.02}``: a case column of
        :func:`lumped.batch.simulate_many` that varies the buffer per landing.

    Returns
    -------
    LandingResult
        Its history holds the solver's steps and, for the adaptive methods, a row at each
        recorded event (the maximum stroke, the valve's opening:
        :func:`lumped.events.with_event_samples`) and one more row at the located peak of each
        of lumped.events.PEAK_COLUMNS (:func:`lumped.events.with_peaks`);
        RK4's is its 1 ms steps.
    """
    if overrides:
        buffer = buffer.with_values(overrides)
    plant = build_plant(buffer, mass_kg=mass, damper=damper, fixed_diameter_m=fixed_diameter_m,
                        calibration=calibration)
    if rtol is None:
        rtol = PHYSICAL_RTOL if plant.is_physical else DEFAULT_RTOL
    check_inputs(v0, t_end, method, rtol)
    v_start, vh_start, loss = touchdown(plant, float(v0))
    y0 = np.array([0.0, v_start, 0.0, vh_start, loss, *plant.initial_extra()])
    if method == "RK4":
        t, y, modes, events = _integrate_rk4(plant, y0, t_end)
        history = build_history(plant, t, y, modes)
    else:
        t, y, modes, events, segments = _integrate_adaptive(plant, y0, t_end, method, rtol,
                                                            max_step)
        history = build_history(plant, t, y, modes)
        if locate_peaks:
            history = with_peaks(plant, history, segments)
    bottomed = "bottom_out" in events
    require_compression(plant, "max_stroke" in events, bottomed, y[:, -1], float(t[-1]), t_end)
    metrics = compute_metrics(plant, history, events, float(v0), bottomed)
    return LandingResult(history, metrics, events, method, bottomed, plant)


def require_compression(plant: Plant, reached_max_stroke: bool, bottomed: bool, last_state,
                        last_time_s: float, t_end: float) -> None:
    """Raise ParameterError when the landing ended (at ``last_time_s``, in ``last_state``)
    before its maximum stroke without bottoming out or settling: the metrics need the whole
    compression (an overdamped landing creeps to rest without turning back: settled, no
    event)."""
    if reached_max_stroke or bottomed or is_settled(plant, last_state, False):
        return
    raise ParameterError(
        f"t_end = {t_end:g} s ends before the maximum stroke (the buffer still moves at "
        f"{float(last_state[1]):.3g} m/s at {last_time_s:.4g} s); the metrics need the whole "
        "compression: raise t_end")


RTOL_RANGE = (1e-10, 1e-2)
"""Relative tolerances accepted: tighter than 1e-10 the steps fall towards round-off (scipy
raises its floor and the solve may not end), looser than 1e-2 the metrics are not converged."""


def check_inputs(v0, t_end, method, rtol):
    for name, value in (("v0", v0), ("t_end", t_end), ("rtol", rtol)):
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value) or value <= 0:
            raise ParameterError(f"{name} must be a positive number, got {value!r}")
    if not RTOL_RANGE[0] <= rtol <= RTOL_RANGE[1]:
        raise ParameterError(f"rtol must lie in [{RTOL_RANGE[0]:g}, {RTOL_RANGE[1]:g}], got "
                             f"{rtol!r}")
    if method not in METHODS:
        raise ParameterError(f"method must be one of {', '.join(METHODS)}, got {method!r}")


def _contact_reaction(plant, y, mode, evaluate=None, region=None):
    x, v, xh, vh = float(y[0]), float(y[1]), float(y[2]), float(y[3])
    extra = tuple(float(value) for value in y[5:])
    net = evaluate(x, v, xh, vh, extra) if evaluate else None
    return accelerations(plant, x, v, xh, vh, mode, net, extra, region).stop_reaction_N


def _recorded_events(plant: Plant, evaluate, mode: str):
    """Events recorded but not ending a segment, and the end of stroke (terminal).

    The one-way valve opens when the flow the Pn -> P1 passages must carry by pressure,
    Q_in - A_s v_h - Q_couette, turns negative; with the spool on a stop (v_h = 0) that is
    Q_in = A_eff v itself. The physical model records the same instant, deterministic where a
    drop near zero is round-off (a split's, or Pn - P1 = 0 of compressible oil at touchdown):
    its valve's law follows the drop's own sign, Pn < P1, which with compressible oil is not
    tied to the flow's reversal, and with the orifice law and a free spool lies within the
    annulus' minor losses of it."""
    def max_stroke(t, y):
        return y[1]
    max_stroke.direction = -1.0

    def valve_opens(t, y):  # compression -> recovery: Pn falls below P1
        extra = tuple(float(value) for value in y[5:])
        if mode != SpoolMode.FREE:
            return plant.area_m2 * y[1]
        return evaluate(float(y[0]), float(y[1]), float(y[2]), float(y[3]),
                        extra).driving_flow_m3_s
    valve_opens.direction = -1.0

    def bottom_out(t, y):
        return y[0] - plant.stroke_end_m
    bottom_out.terminal = True
    bottom_out.direction = 1.0
    return {"max_stroke": max_stroke, "valve_opens": valve_opens, "bottom_out": bottom_out}


EVENT_MEMORY = 64
"""Step ends whose event values an event remembers (:func:`consistent_event`)."""


def consistent_event(event):
    """``event`` that answers at an instant it has already been asked about with the value it
    gave then.

    solve_ivp detects a crossing from the event's values at two step ends and then brackets
    it by evaluating the event again on the dense output there, which reproduces the step's
    state only to round-off: an event that is zero to round-off at a step end (Pn - P1 of
    compressible oil at touchdown, a stop's reaction just after an impact, a split's drop)
    can change sign between the two and make the bracketing fail. Remembered values keep the
    bracket the detection saw; between the step ends the event is evaluated as it is.
    """
    memory: dict[float, float] = {}

    def remembered(t, y):
        if t not in memory:
            if len(memory) >= EVENT_MEMORY:
                memory.pop(next(iter(memory)))
            memory[t] = event(t, y)
        return memory[t]
    for attribute in ("terminal", "direction"):
        if hasattr(event, attribute):
            setattr(remembered, attribute, getattr(event, attribute))
    return remembered


CONTACT_MARGIN_M = 1e-12
"""How far past a stop the free spool's contact events lie (m): a free segment that starts on
the stop it has just left (zero relative speed) starts with its stop's event below zero, not
at zero, where round-off would find a crossing at the segment's very start and the spool would
switch modes for ever without time advancing; next_mode puts the spool back on the stop."""


def _mode_events(plant: Plant, mode: str, evaluate, region: BoreRegion | None = None):
    """Terminal events that end the current contact mode: {name: function} (``region``: the
    segment's, :func:`_bore_events`)."""
    if mode == SpoolMode.FREE:
        def seat(t, y):
            return y[2] + CONTACT_MARGIN_M
        seat.terminal, seat.direction = True, -1.0

        def top(t, y):
            return y[2] - plant.spool_travel_m - CONTACT_MARGIN_M
        top.terminal, top.direction = True, 1.0
        return {"spool_seats": seat, "spool_hits_top": top}

    def lift(t, y):
        return _contact_reaction(plant, y, mode, evaluate, region)
    lift.terminal, lift.direction = True, -1.0
    return {"spool_leaves_seat" if mode == SpoolMode.SEATED else "spool_leaves_top": lift}


def next_mode(plant: Plant, y: np.ndarray, event: str, region: BoreRegion | None = None
              ) -> tuple[str, np.ndarray]:
    """Mode after ``event`` and the state after the impact (if any); ``region``: the bore's
    region the next segment holds (:func:`_bore_events`)."""
    y = y.copy()
    if event in ("spool_seats", "spool_hits_top"):
        y[2] = 0.0 if event == "spool_seats" else plant.spool_travel_m
        y[1], loss = impact(plant, y[0], y[1], y[2], y[3])
        y[3], y[4] = 0.0, y[4] + loss
        mode = SpoolMode.SEATED if event == "spool_seats" else SpoolMode.AT_TOP
        return (mode, y) if _contact_reaction(plant, y, mode, region=region) > 0.0 \
            else (SpoolMode.FREE, y)
    return SpoolMode.FREE, y


def initial_mode(plant: Plant, y0: np.ndarray, region: BoreRegion | None = None) -> str:
    """Free when the oil's start lifts the spool (v_h > 0) or its seat does not hold it."""
    if y0[3] > 0.0:
        return SpoolMode.FREE
    return SpoolMode.SEATED if _contact_reaction(plant, y0, SpoolMode.SEATED,
                                                 region=region) > 0 else SpoolMode.FREE


BORE_CROSSINGS = {"enters_taper": BoreRegion.TAPER, "leaves_taper_back": BoreRegion.BEFORE,
                  "leaves_taper": BoreRegion.BEYOND, "returns_to_taper": BoreRegion.TAPER}
"""The terminal events at the ends of the bore's profile (:func:`_bore_events`) and the region
each one starts."""


def initial_region(plant: Plant, y0: np.ndarray) -> BoreRegion | None:
    """The bore's region of the first segment (entered by the motion at touchdown); None when
    the right-hand side has no jump at the profile's ends (no segment needs one)."""
    if not has_inertance_slope_jumps(plant):
        return None
    return bore_region(plant, float(y0[0]), float(y0[1]))


def _bore_events(plant: Plant, region: BoreRegion | None) -> dict:
    """Terminal events where the stroke leaves ``region`` through an end of the bore's profile.

    There the bore's slope jumps (the taper meets the constant bore), and with it dI_n1/dx of
    the Pn -> P1 group's inertance, its inertial pressure 1/2 (dI_n1/dt) D and both bodies'
    accelerations: the right-hand side is discontinuous across x = end. An integrator that
    steps over the jump cuts its step to reach it (LSODA's Adams mode cut it to ~5e-9 s, where
    the round-off of I_n1's central differences held it for the rest of the landing:
    docs/model.md, "Oil inertia (optional)"). Each segment therefore holds one region
    and its right-hand side the slope of that region, continued a round-off past the end
    (lumped.plant.bore_slope); the crossing is an event and the next segment takes the other
    side's law (a switched system crossed transversally: Hairer, Norsett & Wanner, Solving
    Ordinary Differential Equations I, sec. II.6; Gear & Osterby 1984). The event watches the
    direction that leaves the region only, so a segment that starts on the end it has just
    crossed does not find it again unless the motion turns back there."""
    if region is None:
        return {}
    start, end = bore_ends_m(plant)

    def crossing(at_m: float, direction: float):
        def event(t, y):
            return y[0] - at_m
        event.terminal, event.direction = True, direction
        return event
    if region == BoreRegion.BEFORE:
        return {"enters_taper": crossing(start, 1.0)}
    if region == BoreRegion.BEYOND:
        return {"returns_to_taper": crossing(end, -1.0)}
    return {"leaves_taper_back": crossing(start, -1.0), "leaves_taper": crossing(end, 1.0)}


def mode_after_crossing(plant: Plant, y: np.ndarray, mode: str, region: BoreRegion) -> str:
    """The contact mode once the stroke has crossed into ``region``: a stop whose reaction the
    other side's inertial pressure takes away lets the spool go."""
    if mode == SpoolMode.FREE or _contact_reaction(plant, y, mode, region=region) > 0.0:
        return mode
    return SpoolMode.FREE


def _integrate_adaptive(plant, y0, t_end, method, rtol, max_step):
    evaluate = cached_network(plant)
    t_parts, y_parts, mode_parts, found, segments = [], [], [], {}, []
    y, region = np.asarray(y0, dtype=float), initial_region(plant, y0)
    t0, mode = 0.0, initial_mode(plant, y0, region)
    for _ in range(MAX_SEGMENTS):
        ending = _mode_events(plant, mode, evaluate, region) | _bore_events(plant, region)
        watched = _recorded_events(plant, evaluate, mode) | ending
        if plant.is_physical:
            watched = {name: consistent_event(event) for name, event in watched.items()}
        fun = rhs(plant, mode, evaluate, region)
        sol = solve_ivp(fun, (t0, t_end), y, method=method, rtol=rtol,
                        atol=rtol * atol_scale(plant), max_step=max_step,
                        events=list(watched.values()))
        if sol.status < 0:
            raise IntegrationError(f"integration ({method}) failed at t = {sol.t[-1]:.6g} s "
                                   f"(spool {mode}): {sol.message}")
        # solve_ivp reports each event's instants and states in the order of ``events``
        met = {name: [Event.from_state(te, ye) for te, ye in zip(times, states)]
               for name, times, states in zip(watched, sol.t_events, sol.y_events)}
        sol_t, sol_y = with_event_samples(sol.t, sol.y, [
            event for name in EVENT_SAMPLES for event in met.get(name, [])])
        first = sum(len(part) for part in t_parts)
        segments.append(Segment(first, first + len(sol_t) - 1, mode, functools.partial(
            _dense_between, fun, method, rtol, rtol * atol_scale(plant), max_step), region))
        t_parts.append(sol_t)
        y_parts.append(sol_y)
        mode_parts.append([mode] * len(sol_t))
        for name, events in met.items():
            if events and name not in found:
                found[name] = events[0]
        if sol.status == 0 or met["bottom_out"]:  # reached t_end, or end of stroke
            break
        hit = next(name for name in ending if met[name])
        t0 = met[hit][-1].time_s
        if hit in BORE_CROSSINGS:
            region, y = BORE_CROSSINGS[hit], met[hit][-1].state
            mode = mode_after_crossing(plant, y, mode, region)
        else:
            mode, y = next_mode(plant, met[hit][-1].state, hit, region)
    else:
        raise IntegrationError(f"spool contact chatters: more than {MAX_SEGMENTS} contact "
                               f"changes before t = {t0:.6g} s")
    return (np.concatenate(t_parts), np.concatenate(y_parts, axis=1),
            sum(mode_parts, []), found, segments)


def _integrate_rk4(plant, y0, t_end):
    """Classical RK4 with the paper's 1 ms step; contacts and events checked at step ends."""
    h = RK4_STEP_S
    steps = int(round(t_end / h))
    t = np.arange(steps + 1) * h
    y = np.empty((len(y0), steps + 1))
    y[:, 0] = y0
    mode = initial_mode(plant, y0)
    modes, found = [mode], {}
    for i in range(steps):
        f = rhs(plant, mode)
        yi = y[:, i]
        with np.errstate(over="ignore", invalid="ignore"):  # a diverging step: the check below
            k1 = np.asarray(f(t[i], yi))
            k2 = np.asarray(f(t[i] + h / 2, yi + h / 2 * k1))
            k3 = np.asarray(f(t[i] + h / 2, yi + h / 2 * k2))
            k4 = np.asarray(f(t[i] + h, yi + h * k3))
            y_new = yi + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if not np.all(np.isfinite(y_new)) or not y_new[0] < plant.column_m:
            raise IntegrationError(f"RK4 (1 ms step) diverged at t = {t[i + 1]:.4f} s: the state "
                                   "left the physical range (step beyond the stability limit)")
        mode, y_new = _rk4_contact(plant, mode, y_new)
        y[:, i + 1] = y_new
        modes.append(mode)
        if "max_stroke" not in found and yi[1] > 0.0 >= y_new[1]:
            found["max_stroke"] = Event.from_state(t[i + 1], y_new)
        if y_new[0] >= plant.stroke_end_m:
            found["bottom_out"] = Event.from_state(t[i + 1], y_new)
            return t[: i + 2], y[:, : i + 2], modes, found
    return t, y, modes, found


def _rk4_contact(plant, mode, y):
    if mode == SpoolMode.FREE:
        if y[2] <= 0.0:
            return next_mode(plant, y, "spool_seats")
        if y[2] >= plant.spool_travel_m:
            return next_mode(plant, y, "spool_hits_top")
        return mode, y
    if _contact_reaction(plant, y, mode) <= 0.0:
        return SpoolMode.FREE, y
    return mode, y
