"""The events of one landing (named records of the instant and the state there), the history
rows at the events, and the peaks located between the adaptive solver's steps."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy.optimize import minimize_scalar

from lumped.dynamics import accelerations, overload, resistant_force_N
from lumped.history import build_history, state_columns
from lumped.plant import BoreRegion, Plant

PEAK_COLUMNS = ("force_N", "overload_g", "spool_travel_m", "spool_velocity_m_s")
"""History columns whose largest value (of |spool_velocity_m_s|) is located between the
adaptive solver's steps and added to the history as a row of its own."""
PEAK_TIME_TOL_S = 1e-8
PEAK_MIN_SPACING_S = 1e-5
"""A located peak closer than this to a history row (or to another peak) is not added: the row
already reads the flat peak to ~1e-8, and rows this close would spoil differences such as
np.gradient of the flow rate (the re-run's state differs from the steps' by ~1e-6)."""


@dataclass(frozen=True)
class Event:
    """An instant the integration located (the maximum stroke, a spool contact, ...) and the
    state there (see :mod:`lumped.dynamics` for the state's meaning).

    Attributes
    ----------
    time_s : float
    stroke_m, velocity_m_s : float
        x and v of the inner cylinder (downward positive).
    spool_travel_m, spool_velocity_m_s : float
        x_h and v_h of the spool relative to the inner cylinder (upward positive).
    dissipated_J : float
        Energy dissipated from touchdown to this instant.
    extra : tuple of float
        The physical model's further states (lumped.plant.Plant.extra_state_names; empty in
        the paper's model).
    """
    time_s: float
    stroke_m: float
    velocity_m_s: float
    spool_travel_m: float
    spool_velocity_m_s: float
    dissipated_J: float
    extra: tuple[float, ...] = ()

    @classmethod
    def from_state(cls, time_s: float, state) -> Event:
        """The event at ``time_s`` of the integrator's state ``[x, v, x_h, v_h, e_diss, ...]``."""
        x, v, xh, vh, e_diss, *extra = (float(value) for value in state)
        return cls(float(time_s), x, v, xh, vh, e_diss, tuple(extra))

    @property
    def state(self) -> np.ndarray:
        """The integrator's state ``[x, v, x_h, v_h, e_diss, ...]`` at the event."""
        return np.array([self.stroke_m, self.velocity_m_s, self.spool_travel_m,
                         self.spool_velocity_m_s, self.dissipated_J, *self.extra])


def with_event_samples(t: np.ndarray, y: np.ndarray, events: list) -> tuple[np.ndarray,
                                                                           np.ndarray]:
    """One segment's samples with a sample at each recorded event inside it (the maximum
    stroke, the valve's opening), so that the history holds those instants themselves: the
    instant of the paper's 54 MPa check is the maximum stroke, where the flows vanish, and the
    solver's steps straddle it (about 1 ms apart there).

    Events are taken in the order given (the maximum stroke first). An event closer than
    PEAK_MIN_SPACING_S to a step replaces that step if it then keeps that spacing from the
    step's neighbours (rows this close would spoil differences along the history); it is left
    out, its nearest row standing for it within PEAK_MIN_SPACING_S, when it is that close to
    the segment's first or last sample (they bound the segment), to an earlier event's row, or
    when replacing would crowd a neighbour.

    Parameters
    ----------
    t : ndarray, shape (n,)
    y : ndarray, shape (5, n)
        The segment's sample instants (s) and states.
    events : list of Event
    """
    t, y = np.array(t, dtype=float), np.array(y, dtype=float)
    is_event = np.zeros(len(t), dtype=bool)
    for event in events:
        te, ye = event.time_s, event.state
        if len(t) < 2 or not t[0] + PEAK_MIN_SPACING_S <= te <= t[-1] - PEAK_MIN_SPACING_S:
            continue
        j = int(np.argmin(np.abs(t - te)))
        if abs(t[j] - te) < PEAK_MIN_SPACING_S:
            crowded = min(te - t[j - 1], t[j + 1] - te) < PEAK_MIN_SPACING_S \
                if 0 < j < len(t) - 1 else True
            if not (is_event[j] or crowded):
                t[j], y[:, j], is_event[j] = te, ye, True
            continue
        k = int(np.searchsorted(t, te))
        t, y = np.insert(t, k, te), np.insert(y, k, ye, axis=1)
        is_event = np.insert(is_event, k, True)
    return t, y


EVENT_SAMPLES = ("max_stroke", "valve_opens")
"""Recorded events that become history rows, in this order of precedence."""


@dataclass(frozen=True)
class Segment:
    """One contact mode's part of an adaptive solution: its rows in the concatenated samples
    (``first`` to ``last`` inclusive), ``dense(t0, y0, t1)``, the same integration re-run
    over [t0, t1] with its dense output (cheaper than keeping the dense output of all steps),
    and the bore's region its right-hand side held (lumped.plant.BoreRegion; None: the side
    each state lies on)."""
    first: int
    last: int
    mode: str
    dense: object = field(repr=False)
    region: BoreRegion | None = None


def _peak_value(plant: Plant, column: str, state: np.ndarray, mode: str,
                region: BoreRegion | None = None) -> float:
    """The value of a PEAK_COLUMNS column at one state (|v_h| for the spool's speed; ``region``:
    the segment's, :class:`Segment`)."""
    if column == "spool_travel_m":
        return float(state[2])
    if column == "spool_velocity_m_s":
        return abs(float(state[3]))
    acc = accelerations(plant, float(state[0]), float(state[1]), float(state[2]),
                        float(state[3]), mode,
                        extra=tuple(float(value) for value in state[5:]), region=region)
    if column == "force_N":
        return float(resistant_force_N(plant, acc.network.p_lower_Pa))
    return float(overload(plant, acc.acceleration_m_s2))


@dataclass(frozen=True, eq=False)
class LocatedPeak:
    """A peak of a PEAK_COLUMNS column located between the steps: its time (s), the state
    there ``[x, v, x_h, v_h, e_diss, ...]`` and the column's value."""
    time_s: float
    state: np.ndarray
    value: float


def refine_peak(plant: Plant, segment: Segment, t: np.ndarray, states: np.ndarray, i: int,
                column: str) -> LocatedPeak | None:
    """The largest value of ``column`` between the samples beside sample ``i``, on the dense
    output of ``segment`` re-run from the sample before (bounded Brent search, to
    PEAK_TIME_TOL_S; ``states``: the samples' states, one row each).

    Returns
    -------
    LocatedPeak or None
        None when the samples' maximum is not inside the bracket (a peak at a segment's end,
        such as touchdown or an impact).
    """
    lo, hi = max(i - 1, segment.first), min(i + 1, segment.last)
    if hi - lo < 2:
        return None
    dense = segment.dense(float(t[lo]), states[lo], float(t[hi]))
    result = minimize_scalar(
        lambda tau: -_peak_value(plant, column, dense(tau), segment.mode, segment.region),
        bounds=(float(t[lo]), float(t[hi])), method="bounded",
        options={"xatol": PEAK_TIME_TOL_S})
    return LocatedPeak(float(result.x), np.asarray(dense(result.x), dtype=float),
                       -float(result.fun))


def with_peaks(plant: Plant, history: pd.DataFrame, segments: list) -> pd.DataFrame:
    """The history with one more row at the located peak of each PEAK_COLUMNS column.

    The adaptive solver's steps are where its error control puts them, not at the peaks: a
    flat maximum sampled by its steps reads low and its time moves with the tolerance. The row
    is added only where the located peak beats the samples' maximum.
    """
    t = history["time_s"].to_numpy()
    states = history[list(state_columns(plant))].to_numpy(dtype=float)
    rows: list[tuple[LocatedPeak, str]] = []     # each peak with its segment's contact mode
    for column in PEAK_COLUMNS:
        values = history[column].to_numpy(dtype=float)
        values = np.abs(values) if column == "spool_velocity_m_s" else values
        i = int(np.argmax(values))
        segment = next(s for s in segments if s.first <= i <= s.last)
        peak = refine_peak(plant, segment, t, states, i, column)
        if peak is None or not peak.value > values[i]:
            continue
        taken = np.concatenate([t, [added.time_s for added, _ in rows]])
        if np.min(np.abs(taken - peak.time_s)) >= PEAK_MIN_SPACING_S:
            rows.append((peak, segment.mode))
    if not rows:
        return history
    extra = build_history(plant, np.array([peak.time_s for peak, _ in rows]),
                          np.array([peak.state for peak, _ in rows]).T,
                          [mode for _, mode in rows])
    return pd.concat([history, extra], ignore_index=True).sort_values(
        "time_s", kind="stable").reset_index(drop=True)
