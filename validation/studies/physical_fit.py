"""The physical refit's reproduction at 3 m/s: the physical model (data/buffer_physical.toml,
the ladder's last rung) beside the paper model on the five targets of both fits, with the
residuals `hpbuffer fit --model physical` stored (data/buffer_physical_fit.json), and what the
paper's own stroke and force demand of a buffer's efficiency (the reason the refit cannot meet
them all).
"""
from __future__ import annotations

import json
from dataclasses import dataclass

from lumped.datafile import PHYSICAL_BUFFER_PATH
from lumped.parameters import load_buffer
from lumped.plant import build_plant
from lumped.errors import ParameterError
from lumped.fit import TARGETS, fit_report_path
from lumped.metrics import LandingMetrics, efficiency_bound

from validation.studies.ladder import LadderResult

PHYSICAL_RUNG = "thermal"        # the ladder's last rung: data/buffer_physical.toml itself
PAPER_RUNG = "paper"
TARGET_LANDING = "landing_3ms_variable"
TOUCHDOWN_SPEED_M_S = 3.0


@dataclass(frozen=True)
class TargetRow:
    """One target of the fits at 3 m/s (SI).

    Attributes
    ----------
    metric : str
    tolerance : float
        The fit's relative tolerance.
    paper, where : float, str
        The reported value and where the paper reports it.
    paper_model, physical_model : float
        Each model's value (the ladder's first and last rungs).
    residual_stored : float
        (physical - paper) / (tolerance paper) as the fit stored it.
    """
    metric: str
    tolerance: float
    paper: float
    where: str
    paper_model: float
    physical_model: float
    residual_stored: float

    @property
    def residual(self) -> float:
        """(physical - paper) / (tolerance paper) of today's landing."""
        return (self.physical_model - self.paper) / (self.tolerance * self.paper)


@dataclass(frozen=True, eq=False)
class PhysicalFitResult:
    """The physical model's reproduction at 3 m/s.

    Attributes
    ----------
    rows : tuple of TargetRow
    fit_report : dict
        data/buffer_physical_fit.json.
    fit_report_path : str
    physical : LandingMetrics
        The physical model's 3 m/s landing (the ladder's).
    bernoulli_ratio_max, paper_bernoulli_ratio_max : float
        Its and the paper model's largest passage velocity over the Bernoulli speed.
    efficiency_needed : float
        The efficiency bound at the paper's own stroke and force, (1/2 m v0^2 + m g s) / (F s)
        (lumped.metrics.efficiency_bound): the least efficiency a buffer needs to meet both.
    """
    rows: tuple[TargetRow, ...]
    fit_report: dict
    fit_report_path: str
    physical: LandingMetrics
    bernoulli_ratio_max: float
    paper_bernoulli_ratio_max: float
    efficiency_needed: float


def load_fit_report(path=None) -> dict:
    """The physical fit's report (default data/buffer_physical_fit.json).

    Raises
    ------
    ParameterError
        The file is missing or not JSON (names the file).
    """
    path = path or fit_report_path(PHYSICAL_BUFFER_PATH)
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as error:
        raise ParameterError(f"{path}: the physical fit's report cannot be read "
                             f"({type(error).__name__}: {error}); run hpbuffer fit --model "
                             "physical --write") from None


def run(ladder: LadderResult, reported: dict) -> PhysicalFitResult:
    """The targets' rows from the ladder's 3 m/s landings (its last rung: the physical model,
    its first: the paper model); ``reported``: data/paper_reported.toml with sources."""
    path = fit_report_path(PHYSICAL_BUFFER_PATH)
    report = load_fit_report(path)
    stored = report.get("residuals_in_tolerances", {})
    landing = ladder.landing(PHYSICAL_RUNG, TOUCHDOWN_SPEED_M_S)
    paper = ladder.landing(PAPER_RUNG, TOUCHDOWN_SPEED_M_S)
    paper_model = paper.metrics
    plant = build_plant(load_buffer(PHYSICAL_BUFFER_PATH))   # its masses and g
    targets = reported[TARGET_LANDING]
    rows = []
    for name, metric, tolerance in TARGETS:
        if name != TARGET_LANDING:
            continue
        value, where = targets[metric]
        rows.append(TargetRow(metric, tolerance, value, where, getattr(paper_model, metric),
                              getattr(landing.metrics, metric),
                              float(stored.get(f"{name}.{metric}", float("nan")))))
    needed = efficiency_bound(plant, TOUCHDOWN_SPEED_M_S, targets["stroke_max_m"][0],
                              targets["force_max_N"][0])
    return PhysicalFitResult(tuple(rows), report, str(path), landing.metrics,
                             landing.bernoulli_ratio_max, paper.bernoulli_ratio_max, needed)
