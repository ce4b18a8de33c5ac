"""The validation report: run every stage, write index.html, summary.json and the CSV tables.

A stage (:class:`Stage`) is a study (``validation.studies``: the physics, run once, one result
record), its checks (``validation.checks``: pure functions of that record) and its section
(``validation.report.sections``: tables, figures and text of the result and checks).
``build_report`` runs every study in order, judges every result, then lays out every section from the outcomes
(:class:`~validation.report.model.Outcome`) of all stages; ``write_report`` writes them into a
temporary folder beside the target and swaps it in only when everything is written, so a failing
or interrupted run leaves the previous report intact. One line per stage, with its time, goes to
stderr.

>>> report, out = run_report("report", quick=True)      # doctest: +SKIP
>>> report.passed, out / "index.html"                   # doctest: +SKIP
"""
from __future__ import annotations

import dataclasses
import json
import sys
import time
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from types import MappingProxyType
from typing import Callable

import pandas as pd

import lumped
from lumped.calibration import load_calibration
from lumped.reported import load_reported

from validation.checks import (calibration as calibration_checks, cfd54 as cfd54_checks,
                               consistency as consistency_checks, passages as passages_checks,
                               physical as physical_checks,
                               regression as regression_checks,
                               reproduction as reproduction_checks, reynolds as reynolds_checks,
                               solver as solver_checks, stroke as stroke_checks,
                               valve as valve_checks)
from validation.checks.record import Check
from validation.io import regression_store
from validation.io.outputs import staged_directory, to_jsonable
from validation.io.paths import file_sha256, project_version
from validation.report.context import ReportContext
from validation.report.html import render
from validation.report.model import Outcome, Report, Section, StageTiming
from validation.report.sections import (assumptions, buffer, cfd54, consistency, ladder,
                                        passages, physical_fit, predictions, regression,
                                        reproduction, reynolds, solver, stroke)
from validation.resolution import Resolution
from validation.studies import cfd54 as cfd54_study
from validation.studies import cfd54_physical as cfd54_physical_study
from validation.studies import consistency as consistency_study
from validation.studies import ladder as ladder_study
from validation.studies import passages as passages_study
from validation.studies import physical_fit as physical_fit_study
from validation.studies import predictions as predictions_study
from validation.studies import reproduction as reproduction_study
from validation.studies import reynolds as reynolds_study
from validation.studies import solver_verification
from validation.studies import stroke as stroke_study

NO_CALIBRATION_LABEL = ("none given: the landings are Hagen-Poiseuille; section cfd54 uses "
                        "data/calibration.toml")
NO_PHYSICAL_CALIBRATION_LABEL = (
    "none given: the landings and section cfd54 use the data file's own laws (the orifice law's "
    "C_d(Re, L/d), the annulus over all Re); the paper's laminar calibration does not apply to "
    "the physical model")
SUMMARY_KEYS = ("name", "quantity", "value", "reference", "reference_source", "tolerance", "passed")


def no_checks(result) -> tuple[Check, ...]:
    """The checks of a stage without a study of its own (none)."""
    return ()


@dataclass(frozen=True)
class Stage:
    """One section of the report and what fills it.

    Attributes
    ----------
    key : str
        The section's key (its HTML id), also the key of its outcome.
    section : callable
        ``section(ctx, outcomes) -> Section``: lays out the stage's outcome (and, for a summary
        such as ``assumptions``, the other stages' outcomes it reads); computes no physics.
    study : callable or None
        ``study(ctx, *results of needs) -> result``: the physics, run once (None: no study).
    checks : callable
        ``checks(result) -> tuple of Check``: a pure function of the study's result.
    needs : tuple of str
        Keys of earlier stages whose results the study takes.
    own_files : str
        Which data files the study runs on whatever ``--params`` is ("": ctx.buffer); said in
        the section of a report of another file.
    """
    key: str
    section: Callable[[ReportContext, MappingProxyType], Section]
    study: Callable[..., object] | None = None
    checks: Callable[[object], tuple[Check, ...]] = no_checks
    needs: tuple[str, ...] = ()
    own_files: str = ""


def _reproduction(ctx: ReportContext):
    return reproduction_study.run(ctx.buffer, ctx.landings)


def _consistency(ctx: ReportContext, reproduction_result):
    return consistency_study.run(ctx.buffer, reproduction_result)


def _solver(ctx: ReportContext):
    oil = ctx.buffer.oil  # the buffer's oil; any fluid would do for these checks
    return solver_verification.run(ctx.resolution, oil.viscosity_Pa_s, oil.density_kg_m3)


def _passages(ctx: ReportContext):
    reynolds_max = ctx.landings.variable_3ms.metrics.as_nested_dict()["reynolds_max"]
    return passages_study.run(ctx.buffer, ctx.resolution.passages, reynolds_max)


def _cfd54(ctx: ReportContext):
    """The paper model's 54 MPa study (its laminar calibration, default data/calibration.toml);
    for a physical buffer its own 3 m/s landing at maximum compression (ctx.calibration, a
    physical one or none; never the laminar factors)."""
    if ctx.physical:
        return cfd54_physical_study.run(ctx.buffer, ctx.landings.variable_3ms,
                                        physical_calibration_label(ctx.calibration_path))
    return cfd54_study.run(ctx.buffer, ctx.calibration_path or None, ctx.resolution)


def physical_calibration_label(calibration_path: str) -> str:
    """What the physical buffer's landings ran with (the options' and section cfd54's label)."""
    if not calibration_path:
        return NO_PHYSICAL_CALIBRATION_LABEL
    return (f"{calibration_path} (the physical model's [discharge.<passage>] tables: C_d and the "
            "annulus' friction against Re, lumped.discharge)")


def _cfd54_checks(result) -> tuple[Check, ...]:
    if isinstance(result, cfd54_physical_study.PhysicalCfd54Result):
        return cfd54_checks.physical_checks(result)
    return (cfd54_checks.checks(result) + valve_checks.checks(result)
            + calibration_checks.checks(result.calibration_rows))


def _stroke(ctx: ReportContext):
    """ΔP along the physical model's 3 m/s compression: of ctx.buffer when it is a physical one
    (uncalibrated, as the study takes it), else of data/buffer_physical.toml."""
    return stroke_study.run(ctx.buffer) if ctx.physical else stroke_study.run()


def _reynolds(ctx: ReportContext):
    return reynolds_study.run(ctx.landings, ctx.resolution.reynolds_landings)


def _ladder(ctx: ReportContext):
    """The ladder between the project's two data files (data/buffer.toml to
    data/buffer_physical.toml), whatever ``--params`` is."""
    return ladder_study.run()


def _physical_fit(ctx: ReportContext, ladder_result):
    return physical_fit_study.run(ladder_result, load_reported(with_sources=True))


def _predictions(ctx: ReportContext, ladder_result):
    landing_5ms = {predictions_study.PAPER: ladder_result.landing("paper", 5.0).metrics,
                   predictions_study.PHYSICAL: ladder_result.landing("thermal", 5.0).metrics}
    return predictions_study.run(landing_5ms,
                                 load_reported(with_sources=True)["landing_5ms_variable"],
                                 masses=ctx.resolution.bottoming_masses_kg)


def _regression(ctx: ReportContext, passages_result):
    """The stored references against today; the passages of the report reused when they are
    on the stored set's meshes (a quick report), solved on them otherwise."""
    def passages_on_stored_meshes():
        if passages_result.meshes == regression_store.REGRESSION_MESHES:
            return passages_result
        return passages_study.run(ctx.buffer, regression_store.REGRESSION_MESHES)
    return regression_store.collect(ctx.buffer, ctx.calibration, ctx.landings,
                                    passages_on_stored_meshes)


LADDER_FILES = ("the project's two data files, data/buffer.toml (the paper's model) and "
                "data/buffer_physical.toml (every physical option), and the rungs between them")

STAGES = (
    Stage("buffer", buffer.section),
    Stage("reproduction", reproduction.section, _reproduction, reproduction_checks.paper_checks),
    Stage("consistency", consistency.section, _consistency, consistency_checks.checks,
          ("reproduction",)),
    Stage("solver", solver.section, _solver, solver_checks.checks),
    Stage("passages", passages.section, _passages, passages_checks.checks),
    Stage("cfd54", cfd54.section, _cfd54, _cfd54_checks),
    Stage("stroke", stroke.section, _stroke, stroke_checks.checks),
    Stage("reynolds", reynolds.section, _reynolds, reynolds_checks.checks),
    Stage("ladder", ladder.section, _ladder, physical_checks.ladder_checks,
          own_files=LADDER_FILES),
    Stage("physical_fit", physical_fit.section, _physical_fit,
          physical_checks.physical_fit_checks, ("ladder",), LADDER_FILES),
    Stage("predictions", predictions.section, _predictions, physical_checks.predictions_checks,
          ("ladder",), LADDER_FILES),
    Stage("regression", regression.section, _regression, regression_checks.checks,
          ("passages",)),
    Stage("assumptions", assumptions.section),
)
LAYOUT = "layout"  # the timing key of laying out every section (tables, figures, text)


def _progress(i: int, total: int, key: str, seconds: float, stream) -> None:
    print(f"[{i:2d}/{total}] {key:<13s} {seconds:6.1f} s", file=stream, flush=True)


def scoped(stage: Stage, section: Section, buffer_) -> Section:
    """The section, with a sentence naming the files its study runs on when the report's
    parameter file is not the project's default (whose section says so itself)."""
    if not stage.own_files or Path(buffer_.path).resolve() == lumped.DEFAULT_BUFFER_PATH.resolve():
        return section
    text = (f"This section's study runs on {stage.own_files}, whatever --params is: it does not "
            f"study {Path(buffer_.path).name}.")
    return dataclasses.replace(section, paragraphs=(text,) + section.paragraphs)


def build_report(figure_dir: Path, quick: bool = False, params: str | Path | None = None,
                 calibration: str | Path | None = None, stream=sys.stderr) -> Report:
    """Run every stage and return the Report (figures are written into ``figure_dir``).

    Parameters
    ----------
    figure_dir : Path
        Folder for the PNGs (inside the temporary report folder).
    quick : bool
        ``Resolution.quick()`` instead of ``Resolution.full()`` (<= 1 min).
    params : path, optional
        Buffer data file (default data/buffer.toml).
    calibration : path, optional
        Resistance calibration file (lumped.calibration format).
    stream : file
        Where the progress lines go.
    """
    start = time.perf_counter()
    buffer_ = lumped.load_buffer(params) if params else lumped.load_buffer()
    cal = load_calibration(calibration) if calibration else None
    ctx = ReportContext(buffer_, Resolution.of(quick), Path(figure_dir), cal,
                        str(calibration or ""), reproduction_study.paper_landings(buffer_, cal))
    total = len(STAGES) + 2
    timings = [StageTiming("landings", time.perf_counter() - start)]
    _progress(1, total, "landings", timings[0].seconds, stream)
    results = {}
    for i, stage in enumerate(STAGES, start=2):
        t0 = time.perf_counter()
        results[stage.key] = (None if stage.study is None
                              else stage.study(ctx, *(results[k] for k in stage.needs)))
        timings.append(StageTiming(stage.key, time.perf_counter() - t0))
        _progress(i, total, stage.key, timings[-1].seconds, stream)
    t0 = time.perf_counter()
    outcomes = MappingProxyType({s.key: Outcome(results[s.key], tuple(s.checks(results[s.key])))
                                 for s in STAGES})
    sections = tuple(scoped(stage, stage.section(ctx, outcomes), buffer_)
                     for stage in STAGES)
    timings.append(StageTiming(LAYOUT, time.perf_counter() - t0))
    _progress(total, total, LAYOUT, timings[-1].seconds, stream)
    options = {"quick": quick, "resolution": ctx.resolution.name, "params": buffer_.path,
               "params_sha256": file_sha256(buffer_.path),
               "calibration": calibration_label(ctx),
               "project_version": project_version()}
    return Report(sections, options, tuple(timings))


def calibration_label(ctx: ReportContext) -> str:
    """The options' calibration entry: the file given, or what the landings ran without one."""
    if ctx.physical:
        return physical_calibration_label(ctx.calibration_path)
    return ctx.calibration_path or NO_CALIBRATION_LABEL


def summary(report: Report) -> dict:
    """summary.json: the verdict and one entry per check (the SUMMARY_KEYS and more)."""
    checks = []
    for section, check in report.checks:
        entry = {k: v for k, v in check.to_dict().items()}
        entry["section"] = section.key
        checks.append(entry)
    return {
        "passed": report.passed,
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "options": report.options,
        "counts": {"checks": len(checks), "failed": len(report.gating_failures),
                   "findings": len(report.findings)},
        "failed": [c.name for _, c in report.gating_failures],
        "sections": [{"key": s.key, "title": s.title, "status": s.status.value,
                      "missing": list(s.missing), "checks": [c.name for c in s.checks]}
                     for s in report.sections],
        "timings_s": {t.key: round(t.seconds, 3) for t in report.timings},
        "checks": checks,
    }


def write_tables(report: Report, folder: Path) -> None:
    """Every table as ``<name>.csv`` and all checks as ``checks.csv``."""
    for section in report.sections:
        for table in section.tables:
            table.frame.to_csv(folder / f"{table.name}.csv", index=False)
    rows = [dict(c.to_dict(), section=s.key) for s, c in report.checks]
    pd.DataFrame(rows).to_csv(folder / "checks.csv", index=False)


def write_files(report: Report, folder: Path) -> None:
    """index.html, summary.json and the CSVs into ``folder`` (figures are already there)."""
    sources = {f.name: f.path.resolve().relative_to(folder.resolve()).as_posix()
               for s in report.sections for f in s.figures}
    (folder / "index.html").write_text(render(report, sources), encoding="utf-8")
    (folder / "summary.json").write_text(json.dumps(to_jsonable(summary(report)), indent=2),
                                         encoding="utf-8")
    write_tables(report, folder)


def run_report(out_dir: str | Path = "report", quick: bool = False,
               params: str | Path | None = None, calibration: str | Path | None = None,
               stream=sys.stderr) -> tuple[Report, Path]:
    """Build and write the report into ``out_dir`` atomically; returns (report, out_dir)."""
    out = Path(out_dir)
    with staged_directory(out, (params, calibration)) as tmp:
        report = build_report(tmp / "figures", quick, params, calibration, stream)
        write_files(report, tmp)
    return report, out
