"""Check records: every verification or reproduction result is one immutable Check."""
from __future__ import annotations

import math
import dataclasses
from dataclasses import asdict, dataclass


@dataclass(frozen=True)
class Check:
    """One check: a computed value against a reference, with its tolerance and verdict.

    ``tolerance`` is relative (a fraction of ``reference``) unless ``tolerance_kind`` says
    "absolute" (same unit as the value) or "bound" (value must not exceed reference) or
    "minimum" (value must reach reference). A check with ``gating=False`` is shown but does not
    fail the run: it compares with a reported number that the paper's own data contradict.
    """
    name: str
    quantity: str
    value: float
    reference: float
    reference_source: str
    tolerance: float
    passed: bool
    unit: str = ""
    tolerance_kind: str = "relative"
    note: str = ""
    gating: bool = True

    def to_dict(self) -> dict:
        """JSON-ready dict; non-finite numbers become None."""
        out = asdict(self)
        for key in ("value", "reference", "tolerance"):
            if isinstance(out[key], float) and not math.isfinite(out[key]):
                out[key] = None
        return out


def judge(value: float, reference: float, tolerance: float, kind: str = "relative") -> bool:
    """Verdict of a check; a non-finite value never passes."""
    if not math.isfinite(value):
        return False
    if kind == "relative":
        return abs(value - reference) <= tolerance * abs(reference)
    if kind == "absolute":
        return abs(value - reference) <= tolerance
    if kind == "bound":
        return value <= reference * (1.0 + tolerance)
    if kind == "minimum":
        return value >= reference * (1.0 - tolerance)
    raise ValueError(f"unknown tolerance kind {kind!r}")


def make_check(name: str, quantity: str, value: float, reference: float, reference_source: str,
               tolerance: float, kind: str = "relative", unit: str = "", note: str = "",
               gating: bool = True) -> Check:
    """Build a Check and judge it."""
    value, reference = float(value), float(reference)
    return Check(name, quantity, value, reference, reference_source, float(tolerance),
                 judge(value, reference, tolerance, kind), unit, kind, note, gating)


OTHER_MODEL_NOTE = "not this model's reference, non-gating: "
"""How the note of a check made non-gating by :func:`not_gating` begins (the report counts
these apart from the paper's contradictions and the model's validity limits)."""


def not_gating(check: Check, reason: str) -> Check:
    """``check`` shown but not gating, its note begun by OTHER_MODEL_NOTE and ``reason``: a
    check whose reference does not apply to the model under test (the paper's laminar model
    for a physical one)."""
    note = OTHER_MODEL_NOTE + (f"{reason}; {check.note}" if check.note else reason)
    return dataclasses.replace(check, gating=False, note=note)


def for_other_model(check: Check) -> bool:
    """Whether ``check`` was made non-gating by :func:`not_gating`."""
    return check.note.startswith(OTHER_MODEL_NOTE)
