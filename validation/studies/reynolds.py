"""Reynolds validity study: where each passage is laminar over each landing's compression.

Eq. 7 of the paper (Hagen-Poiseuille) holds only for laminar, developed flow. Each passage's
Reynolds number comes from the lumped model's flows; the crossings of the laminar limit are
located between the samples (:func:`lumped.reynolds.turbulent_spans`).
"""
from __future__ import annotations

from dataclasses import dataclass

import pandas as pd

from lumped.reynolds import LAMINAR_LIMIT_HOLE, turbulent_spans


@dataclass(frozen=True, eq=False)
class LandingReynolds:
    """One landing's compression: its Reynolds frame and one validity row per passage.

    Attributes
    ----------
    name : str
    frame : pandas.DataFrame
        time, stroke, velocity and every ``re_*`` column up to the maximum stroke.
    rows : tuple of dict
        :func:`reynolds_validity_rows` of the frame.
    """
    name: str
    frame: pd.DataFrame
    rows: tuple[dict, ...]


@dataclass(frozen=True, eq=False)
class ReynoldsResult:
    """The landings studied and the laminar limit they are held against; ``laminar_law``:
    whether the model's passages follow Hagen-Poiseuille (the paper's eq. 7), whose validity the
    limit bounds (False: the physical model's orifice law, valid over all Re)."""
    landings: tuple[LandingReynolds, ...]
    limit: float
    laminar_law: bool = True

    @property
    def rows(self) -> tuple[dict, ...]:
        return tuple(row for landing in self.landings for row in landing.rows)


def compression_part(history: pd.DataFrame, t_stroke_max_s: float) -> pd.DataFrame:
    """Rows of a history up to the end of the compression stroke."""
    return history[history["time_s"] <= t_stroke_max_s + 1e-12]


def reynolds_frame(history: pd.DataFrame) -> pd.DataFrame:
    """time, stroke, the stroke's velocity and every ``re_*`` column of a history."""
    cols = ["time_s", "stroke_m", "velocity_m_s"] + [c for c in history.columns
                                                     if c.startswith("re_")]
    return history[cols].reset_index(drop=True)


def reynolds_validity_rows(name: str, frame: pd.DataFrame, limit: float,
                           bottomed_out: bool = False) -> list[dict]:
    """Per passage: largest Re, where the laminar law stops holding, and Re at maximum stroke.

    ``frame`` is the compression part of a landing (it ends at the maximum stroke, the instant
    of the paper's 54 MPa Fluent check). The crossings of ``limit`` are located between the
    samples (:func:`lumped.reynolds.turbulent_spans`).
    """
    rows, end = [], frame.iloc[-1]
    span_s = float(frame["time_s"].iloc[-1] - frame["time_s"].iloc[0])
    for column in [c for c in frame.columns if c.startswith("re_")]:
        spans = turbulent_spans(frame["time_s"], frame[column], frame["stroke_m"], limit,
                                frame["velocity_m_s"])
        rows.append({
            "landing": name, "passage": column[3:],
            "re_max": float(frame[column].max()),
            "t_re_max_s": float(frame["time_s"].iloc[int(frame[column].to_numpy().argmax())]),
            "laminar_fraction_of_time": 1.0 - spans.time_above_s / span_s if span_s > 0 else 1.0,
            "laminar_after_t_s": spans.laminar_after_s,
            "laminar_after_stroke_m": spans.laminar_after_stroke_m,
            "re_at_stroke_max": float(end[column]), "t_stroke_max_s": float(end["time_s"]),
            "bottomed_out": bool(bottomed_out), "limit": float(limit),
        })
    return rows


def run(landings, shown: tuple[str, ...] | None = None,
        limit: float = LAMINAR_LIMIT_HOLE) -> ReynoldsResult:
    """Each landing's compression (only those named in ``shown``; None: all) against ``limit``."""
    out, laminar = [], True
    for name, result in landings.items():
        laminar = laminar and result.plant.orifice is None
        if shown is not None and name not in shown:
            continue
        frame = reynolds_frame(compression_part(result.history, result.metrics.t_stroke_max_s))
        out.append(LandingReynolds(name, frame, tuple(reynolds_validity_rows(
            name, frame, limit, bool(result.metrics.bottomed_out)))))
    return ReynoldsResult(tuple(out), float(limit), laminar)
