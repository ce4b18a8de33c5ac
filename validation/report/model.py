"""Records of the validation report: a section is data (checks, tables, figures, text).

The studies (``validation.studies``) compute, the checks (``validation.checks``) judge their
results, the sections (``validation.report.sections``) lay both out as these records, and the
HTML writer (``validation.report.html``) only renders them. A section that cannot be filled yet
says what is missing in ``missing`` and carries no numbers for it.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path

import pandas as pd

from validation.checks.record import Check, for_other_model


class Status(str, Enum):
    """How complete a section is."""
    COMPLETE = "complete"
    PARTIAL = "partial"
    UNAVAILABLE = "unavailable"


# sections whose non-gating checks state model limits (physical_fit: the 3 m/s targets the
# orifice law cannot all meet; stroke: the paper's laminar law against CFD along the stroke, and
# the orifice law where its correlation is extrapolated beyond its L/d range)
VALIDITY_SECTIONS = ("reynolds", "cfd54", "physical_fit", "stroke")

@dataclass(frozen=True)
class Table:
    """A titled table; written as ``<name>.csv`` beside index.html (units in column names)."""
    name: str
    title: str
    frame: pd.DataFrame = field(compare=False)


@dataclass(frozen=True)
class Figure:
    """A PNG figure with its caption (the path is absolute until the report is written)."""
    name: str
    path: Path
    caption: str


@dataclass(frozen=True)
class Section:
    """One section of the report.

    Attributes
    ----------
    key : str
        The HTML id (``<section id=key>``).
    title : str
    checks : tuple of Check
    tables, figures : tuple
    paragraphs : tuple of str
        Plain text (HTML-escaped when written).
    missing : tuple of str
        What this section would show but cannot yet, and why (no placeholder numbers).
    """
    key: str
    title: str
    checks: tuple[Check, ...] = ()
    tables: tuple[Table, ...] = ()
    figures: tuple[Figure, ...] = ()
    paragraphs: tuple[str, ...] = ()
    missing: tuple[str, ...] = ()

    @property
    def status(self) -> Status:
        """Complete when nothing is missing; unavailable when nothing at all could be shown."""
        if not self.missing:
            return Status.COMPLETE
        if self.checks or self.tables or self.figures:
            return Status.PARTIAL
        return Status.UNAVAILABLE

    @property
    def failed(self) -> tuple[Check, ...]:
        return tuple(c for c in self.checks if not c.passed)


@dataclass(frozen=True, eq=False)
class Outcome:
    """What one stage of the report produced: its study's result record and the checks judged
    from it (the input of the sections)."""
    result: object
    checks: tuple[Check, ...] = ()


@dataclass(frozen=True)
class StageTiming:
    """Wall-clock time of one stage, s."""
    key: str
    seconds: float
    error: str = ""


@dataclass(frozen=True)
class Report:
    """All sections, in order, with the options that produced them."""
    sections: tuple[Section, ...]
    options: dict = field(compare=False)
    timings: tuple[StageTiming, ...] = ()

    @property
    def checks(self) -> tuple[tuple[Section, Check], ...]:
        return tuple((s, c) for s in self.sections for c in s.checks)

    @property
    def gating_failures(self) -> tuple[tuple[Section, Check], ...]:
        return tuple((s, c) for s, c in self.checks if c.gating and not c.passed)

    @property
    def findings(self) -> tuple[tuple[Section, Check], ...]:
        """Failed non-gating checks: reported numbers that the paper's own data contradict, and
        the laminar model's validity limits (section ``reynolds``)."""
        return tuple((s, c) for s, c in self.checks if not c.gating and not c.passed)

    @property
    def contradictions(self) -> tuple[tuple[Section, Check], ...]:
        """Findings about the paper: its reported numbers that its own data contradict."""
        return tuple((s, c) for s, c in self.findings
                     if s.key not in VALIDITY_SECTIONS and not for_other_model(c))

    @property
    def validity_limits(self) -> tuple[tuple[Section, Check], ...]:
        """Findings about the model's range: where the laminar, quasi-steady law does not hold."""
        return tuple((s, c) for s, c in self.findings
                     if s.key in VALIDITY_SECTIONS and not for_other_model(c))

    @property
    def other_model(self) -> tuple[tuple[Section, Check], ...]:
        """Findings against another model's reference (the paper's laminar model, for a
        physical buffer; :func:`validation.checks.record.not_gating`)."""
        return tuple((s, c) for s, c in self.findings if for_other_model(c))

    def findings_phrase(self) -> str:
        """'N reported numbers contradicted by the paper itself, M limits of the model' (and,
        when there are any, 'K against the paper's laminar model, not this one')."""
        other = (f", {len(self.other_model)} against the paper's laminar model, not this one"
                 if self.other_model else "")
        return (f"{len(self.contradictions)} reported numbers contradicted by the paper itself, "
                f"{len(self.validity_limits)} limits of the lumped model's validity{other} "
                "(non-gating)")

    @property
    def passed(self) -> bool:
        return not self.gating_failures
