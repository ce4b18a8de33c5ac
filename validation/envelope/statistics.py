"""Statistics of an envelope's landings: the probability of bottoming out (Wilson score
interval), quantiles with distribution-free order-statistic intervals, and Sobol' first-order
and total indices (SALib, Saltelli/Jansen estimators with bootstrap intervals).

Wilson's interval (Wilson 1927; Newcombe 1998) is scipy's ``binomtest(...).proportion_ci(method=
"wilson")``; a quantile's interval is the pair of order statistics whose binomial coverage is at
least the confidence (scipy's ``quantile_test(...).confidence_interval``; NaN where the sample
is too small to bound it, e.g. the upper end of P99 below ~300 landings).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from SALib.analyze import sobol as sobol_analyze
from scipy.stats import binomtest, quantile_test

from lumped.errors import ParameterError

from validation.envelope.distributions import Distribution
from validation.envelope.sampling import problem

QUANTILE_METRICS = ("overload_max_g", "p_lower_max_Pa", "stroke_max_m")
"""The metrics whose quantiles and Sobol' indices an envelope reports: the peak overload, the
peak pressure (the lower chamber's, the buffer's highest) and the maximum stroke."""
QUANTILES = {"P50": 0.50, "P99": 0.99}
SOBOL_RESAMPLES = 200


@dataclass(frozen=True)
class Proportion:
    """k of n with its two-sided interval at ``confidence`` (Wilson score)."""
    count: int
    n: int
    probability: float
    low: float
    high: float
    confidence: float


@dataclass(frozen=True)
class Quantile:
    """The p-quantile of a sample (numpy's linear interpolation) with the order-statistic
    interval at ``confidence`` (NaN ends: the sample cannot bound it)."""
    p: float
    value: float
    low: float
    high: float
    confidence: float
    n: int


@dataclass(frozen=True)
class SobolIndex:
    """One input's first-order and total Sobol' index for one output, each with the half-width
    of its bootstrap interval at SALib's ``conf_level``."""
    output: str
    input: str
    first: float
    first_conf: float
    total: float
    total_conf: float


def wilson_proportion(count: int, n: int, confidence: float) -> Proportion:
    """``count`` of ``n`` with Wilson's score interval."""
    if n < 1:
        raise ParameterError("a proportion needs at least one landing")
    ci = binomtest(int(count), int(n)).proportion_ci(confidence, method="wilson")
    return Proportion(int(count), int(n), count / n, float(ci.low), float(ci.high), confidence)


def quantile_with_interval(values: np.ndarray, p: float, confidence: float) -> Quantile:
    """The ``p``-quantile of ``values`` with its distribution-free interval."""
    values = np.asarray(values, dtype=float)
    if values.size < 1 or not np.isfinite(values).all():
        raise ParameterError("a quantile needs finite values")
    value = float(np.quantile(values, p))
    ci = quantile_test(values, q=value, p=p).confidence_interval(confidence)
    return Quantile(p, value, float(ci.low), float(ci.high), confidence, int(values.size))


def sobol_indices(distributions: tuple[Distribution, ...], outputs: np.ndarray, output: str,
                  confidence: float, seed: int) -> tuple[SobolIndex, ...]:
    """First-order and total indices of each input for ``outputs``, the model's values on
    :func:`validation.envelope.sampling.saltelli_sample`'s rows in their order."""
    outputs = np.asarray(outputs, dtype=float)
    if not np.isfinite(outputs).all():
        raise ParameterError(f"Sobol' indices of {output} need every landing's value")
    if np.ptp(outputs) == 0.0:
        raise ParameterError(f"{output} does not vary over the envelope: no Sobol' indices")
    result = sobol_analyze.analyze(problem(distributions), outputs, calc_second_order=False,
                                   num_resamples=SOBOL_RESAMPLES, conf_level=confidence,
                                   seed=seed)
    return tuple(SobolIndex(output, d.name, float(result["S1"][i]),
                            float(result["S1_conf"][i]), float(result["ST"][i]),
                            float(result["ST_conf"][i]))
                 for i, d in enumerate(distributions))
