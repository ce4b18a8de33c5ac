"""Input distributions of an envelope spec, in SI units: uniform, normal, truncated normal.

Each maps a unit-cube coordinate u in (0, 1) to its value by the inverse CDF
(:meth:`Distribution.ppf`), so one Saltelli sample on the unit cube serves every input. A
distribution's :meth:`Distribution.support` is what the spec's bounds are checked against:
exact for uniform and truncated normal, mean +- NORMAL_SUPPORT_SIGMAS standard deviations for a
normal (the chance of a sample beyond is 2e-9).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

from lumped.errors import ParameterError

DISTRIBUTIONS = {"uniform": ("low", "high"), "normal": ("mean", "std"),
                 "truncnormal": ("mean", "std", "low", "high")}
"""Each distribution's keys (numbers, in the entry's unit)."""
NORMAL_SUPPORT_SIGMAS = 6.0
UNIT_EPSILON = 1e-12
"""Unit-cube coordinates are kept in [eps, 1 - eps]: a normal's inverse CDF is infinite at 0
and 1 (a scrambled Sobol' point lands there with probability ~2^-32)."""


@dataclass(frozen=True)
class Distribution:
    """One input's distribution; ``params`` in SI units by DISTRIBUTIONS' keys."""
    name: str
    kind: str
    params: dict

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """The values at unit-cube coordinates ``u`` (the inverse CDF)."""
        u = np.clip(np.asarray(u, dtype=float), UNIT_EPSILON, 1.0 - UNIT_EPSILON)
        p = self.params
        if self.kind == "uniform":
            return p["low"] + u * (p["high"] - p["low"])
        if self.kind == "normal":
            return stats.norm.ppf(u, loc=p["mean"], scale=p["std"])
        a, b = (p["low"] - p["mean"]) / p["std"], (p["high"] - p["mean"]) / p["std"]
        return stats.truncnorm.ppf(u, a, b, loc=p["mean"], scale=p["std"])

    def support(self) -> tuple[float, float]:
        """(lowest, highest) value a sample can take (see the module's note on normals)."""
        p = self.params
        if self.kind == "normal":
            return (p["mean"] - NORMAL_SUPPORT_SIGMAS * p["std"],
                    p["mean"] + NORMAL_SUPPORT_SIGMAS * p["std"])
        return p["low"], p["high"]


def parse_distribution(name: str, entry, to_si, label: str) -> Distribution:
    """The distribution of spec entry ``label`` (e.g. "[inputs.mass]"), its numbers converted
    by ``to_si(value, is_spread)`` (a spread, std, takes the unit's scale only).

    Raises
    ------
    ParameterError
        Naming ``label``: not a table, an unknown distribution, a missing, unknown or
        non-finite number, std <= 0, low >= high.
    """
    if not isinstance(entry, dict):
        raise ParameterError(f"{label} must be a table with 'distribution', its numbers and "
                             "'unit'")
    kind = entry.get("distribution")
    if kind not in DISTRIBUTIONS:
        raise ParameterError(f"{label}: unknown distribution {kind!r}; known: "
                             f"{', '.join(DISTRIBUTIONS)}")
    keys = DISTRIBUTIONS[kind]
    unknown = sorted(set(entry) - set(keys) - {"distribution", "unit", "note"})
    if unknown:
        raise ParameterError(f"{label}: unknown key {unknown[0]!r} for a {kind} distribution "
                             f"(its keys: {', '.join(keys)}, unit)")
    params = {}
    for key in keys:
        value = entry.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value):
            raise ParameterError(f"{label}: {key} must be a finite number, got {value!r}")
        params[key] = to_si(float(value), key == "std")
    if "std" in params and params["std"] <= 0:
        raise ParameterError(f"{label}: std must be positive, got {entry['std']!r}")
    if "low" in params and not params["low"] < params["high"]:
        raise ParameterError(f"{label}: low must be below high, got {entry['low']!r} and "
                             f"{entry['high']!r}")
    return Distribution(name, kind, params)
