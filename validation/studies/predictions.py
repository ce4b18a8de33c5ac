"""Predictions nobody fitted: the touchdown speed at which each model bottoms out, against the
vehicle's mass (the paper's 25 t +- 40 %), and the 5 m/s landing of the physical model against
the paper's about 100 MPa and 10 g and against the paper model.

The bottoming speed is found by bisection per mass over SPEED_RANGE_M_S, all masses of a model
in one :func:`lumped.simulate_many` call per step, so a faster batched engine speeds it up
unchanged; a landing "bottoms out" when it reaches the end of stroke (``bottomed_out``).
``hpbuffer sweep`` maps the whole (v0, mass) plane instead (benchmarks/print_physical_sweep.py
draws both).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import pandas as pd

import lumped
from lumped import BufferParameters, load_buffer
from lumped.batch import ERROR_COLUMN
from lumped.datafile import DEFAULT_BUFFER_PATH, PHYSICAL_BUFFER_PATH

from validation.resolution import Resolution

MASSES_KG = Resolution.full().bottoming_masses_kg
"""The paper's 25 t (Table 1) and +- 20 %, +- 40 %."""
SPEED_RANGE_M_S = (1.0, 6.0)
SPEED_RESOLUTION_M_S = 0.1
"""Bisection ends once the bracket is at most twice this wide: its midpoint is within this of
the bottoming speed."""
BISECTION_RTOL = 1.0e-6
"""The bisection's tolerance (both models): it decides only whether a landing reaches the end
of stroke, and at 1e-6 the physical model's stroke lies within 1e-7 m of its stroke at the
default 1e-7 (a test keeps the verdicts equal); at 1e-5 its spool chatters numerically on its
seat (more than 5000 contacts at 1.47 m/s, 30 t)."""
COMPRESSION_TIME_FACTOR = 4.0
"""A landing runs to this times stroke_end / v0 (the compression ends well before: the
recovery after it costs but decides nothing); one that fails (most often: not turned by then)
runs again to RETRY_FACTOR times that at the model's default tolerance."""
RETRY_FACTOR = 4.0
NONE_IN_RANGE = "none in range"      # no landing of the range bottoms out
ALL_IN_RANGE = "all in range"        # even the slowest landing of the range bottoms out
BRACKETED = "bracketed"


@dataclass(frozen=True)
class BottomingSpeed:
    """The lowest touchdown speed at which a model's landing reaches the end of stroke.

    Attributes
    ----------
    mass_kg : float
    low_m_s, high_m_s : float
        The final bracket: the landing at ``low_m_s`` stops within the stroke, the one at
        ``high_m_s`` bottoms out (NaN where the range holds no such speed).
    status : str
        BRACKETED, NONE_IN_RANGE or ALL_IN_RANGE.
    error : str
        A landing's error ('' when every landing ran).
    """
    mass_kg: float
    low_m_s: float
    high_m_s: float
    status: str
    error: str = ""

    @property
    def speed_m_s(self) -> float:
        """The bracket's midpoint (NaN unless bracketed)."""
        return 0.5 * (self.low_m_s + self.high_m_s) if self.status == BRACKETED else math.nan


def _bottoms_out(buffer: BufferParameters, speeds: list[float], masses: list[float],
                 rtol: float) -> tuple[list[bool], list[str]]:
    """Whether each (v0, mass) landing bottoms out, and its error ('' if it ran): one
    simulate_many call, the landings that failed (most often: not turned by their t_end) once
    more with a longer t_end at the model's default tolerance."""
    stroke_end = buffer.cylinders.stroke_end_m
    t_end = [COMPRESSION_TIME_FACTOR * stroke_end / v for v in speeds]
    verdicts = _verdicts(_landings(buffer, speeds, masses, t_end, rtol))
    failed = [i for i, (_, error) in enumerate(verdicts) if error]
    if failed:
        again = _verdicts(_landings(buffer, [speeds[i] for i in failed],
                                    [masses[i] for i in failed],
                                    [RETRY_FACTOR * t_end[i] for i in failed], math.nan))
        for i, verdict in zip(failed, again):
            verdicts[i] = verdict
    return [b for b, _ in verdicts], [e for _, e in verdicts]


def _landings(buffer, speeds, masses, t_end, rtol) -> pd.DataFrame:
    """simulate_many of the (v0, mass, t_end) cases at ``rtol`` (NaN: the model's default)."""
    cases = pd.DataFrame({"v0": speeds, "mass": masses, "t_end": t_end, "rtol": rtol})
    return lumped.simulate_many(buffer, cases)


def _verdicts(rows: pd.DataFrame) -> list[tuple[bool, str]]:
    """(bottomed out, error) of each row of simulate_many (a failed row has only its error;
    a table of failed rows has no metric columns at all)."""
    errors = [str(e) if isinstance(e, str) else "" for e in rows[ERROR_COLUMN]]
    bottomed = rows["bottomed_out"] if "bottomed_out" in rows else [False] * len(rows)
    return [(bool(b) and not e, e) for b, e in zip(bottomed, errors)]


def bottoming_speeds(buffer: BufferParameters, masses=MASSES_KG, speed_range=SPEED_RANGE_M_S,
                     resolution_m_s: float = SPEED_RESOLUTION_M_S,
                     rtol: float = BISECTION_RTOL) -> tuple[BottomingSpeed, ...]:
    """The bottoming speed of ``buffer`` at each of ``masses`` (kg), by bisection over
    ``speed_range`` (m/s) to ``resolution_m_s``, every mass one case per step."""
    low, high = (float(v) for v in speed_range)
    masses = [float(m) for m in masses]
    top, errors = _bottoms_out(buffer, [high] * len(masses), masses, rtol)
    brackets = {i: [low, high] for i, bottomed in enumerate(top) if bottomed}
    bottom, bottom_errors = _bottoms_out(buffer, [low] * len(brackets),
                                         [masses[i] for i in brackets], rtol)
    for i, bottomed, error in zip(list(brackets), bottom, bottom_errors):
        errors[i] = errors[i] or error
        if bottomed:
            del brackets[i]
    status = {i: (BRACKETED if i in brackets else ALL_IN_RANGE if top[i] else NONE_IN_RANGE)
              for i in range(len(masses))}
    width = high - low      # every bracket's: all start as the range and halve together
    while brackets and width > 2.0 * resolution_m_s:
        order = list(brackets)
        middles = [0.5 * sum(brackets[i]) for i in order]
        bottomed, step_errors = _bottoms_out(buffer, middles, [masses[i] for i in order], rtol)
        for i, middle, hit, error in zip(order, middles, bottomed, step_errors):
            errors[i] = errors[i] or error
            brackets[i][1 if hit else 0] = middle
        width *= 0.5
    return tuple(BottomingSpeed(m, *(brackets[i] if i in brackets else (math.nan, math.nan)),
                                status[i], errors[i]) for i, m in enumerate(masses))


@dataclass(frozen=True, eq=False)
class PredictionsResult:
    """The bottoming speeds of both models and their 5 m/s landings.

    Attributes
    ----------
    bottoming : dict
        ``{model label: tuple of BottomingSpeed}`` ("paper model", "physical model").
    landing_5ms : dict
        ``{model label: LandingMetrics}`` at 5 m/s, 25 t (the ladder's first and last rungs).
    reported : dict
        The paper's 5 m/s results with where it reports them (``{metric: (value, where)}``).
    """
    bottoming: dict
    landing_5ms: dict
    reported: dict


PAPER, PHYSICAL = "paper model", "physical model"


def run(landing_5ms: dict, reported: dict, paper: BufferParameters | None = None,
        physical: BufferParameters | None = None, masses=MASSES_KG) -> PredictionsResult:
    """Bisect both models' bottoming speeds (the physical file's and the paper's) at each of
    ``masses`` (kg) and keep their 5 m/s landings."""
    buffers = {PAPER: paper or load_buffer(DEFAULT_BUFFER_PATH),
               PHYSICAL: physical or load_buffer(PHYSICAL_BUFFER_PATH)}
    return PredictionsResult({name: bottoming_speeds(b, masses) for name, b in buffers.items()},
                             landing_5ms, reported)
