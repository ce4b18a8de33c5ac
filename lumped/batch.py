"""Many landings at once: ``simulate_many(buffer, cases)`` -> one row of metrics per case.

The cases are a DataFrame whose columns carry :func:`lumped.integration.simulate`'s keyword
names (``v0``, ``mass``, ``damper``, ``t_end``, ...); the result keeps their order. This module
holds the reference path, one :func:`simulate` per row; a faster engine must give the same
table (it is tested against this one).
"""
from __future__ import annotations

import inspect
import math

import pandas as pd

from lumped.errors import LumpedError, ParameterError
from lumped.integration import simulate
from lumped.parameters import BufferParameters

CASE_COLUMNS = tuple(name for name in inspect.signature(simulate).parameters
                     if name != "buffer")
"""The columns a case table may carry: simulate's keyword names."""
ERROR_COLUMN = "error"
"""The result column that holds a failed landing's error message ('' when it succeeded)."""


def check_cases(cases: pd.DataFrame) -> None:
    """Raise ParameterError naming the column when ``cases`` carries a name simulate lacks."""
    if not isinstance(cases, pd.DataFrame):
        raise ParameterError(f"cases must be a pandas DataFrame, got {type(cases).__name__}")
    unknown = [c for c in cases.columns if c not in CASE_COLUMNS]
    if unknown:
        raise ParameterError(f"cases column {unknown[0]!r} is not a keyword of simulate; "
                             f"known: {', '.join(CASE_COLUMNS)}")


def case_keywords(row: dict) -> dict:
    """A case row as simulate's keywords: a missing value (NaN, None) leaves the default."""
    out = {}
    for key, value in row.items():
        if value is None or (isinstance(value, float) and math.isnan(value)):
            continue
        out[key] = value.item() if hasattr(value, "item") else value
    return out


def landing_row(buffer: BufferParameters, keywords: dict, keep_errors: bool) -> dict:
    """One landing's metrics as a flat row (``reynolds_max_<passage>``), with ``error``."""
    try:
        metrics = simulate(buffer, **keywords).metrics
    except LumpedError as error:
        if not keep_errors:
            raise
        return {ERROR_COLUMN: str(error)}
    return {**metrics.as_dict(separator="_"), ERROR_COLUMN: ""}


def simulate_many(buffer: BufferParameters, cases: pd.DataFrame,
                  keep_errors: bool = True) -> pd.DataFrame:
    """Simulate every case (one row each) and return their metrics in the cases' order.

    Parameters
    ----------
    buffer : BufferParameters
        From :func:`lumped.load_buffer` (the paper's or the physical parameter file).
    cases : pandas.DataFrame
        One landing per row; columns named as simulate's keywords (``v0`` in m/s, ``mass``
        in kg, ...). A missing value leaves simulate's default.
    keep_errors : bool
        True: a landing that raises a LumpedError keeps its row, with the message in
        ``error`` and NaN metrics. False: the first such error is raised.

    Returns
    -------
    pandas.DataFrame
        The flat metrics of :meth:`lumped.metrics.LandingMetrics.as_dict` (separator "_") and
        ``error``, one row per case, with the cases' index.
    """
    check_cases(cases)
    rows = [landing_row(buffer, case_keywords(row), keep_errors)
            for row in cases.to_dict(orient="records")]
    return pd.DataFrame(rows, index=cases.index)
