"""The envelope's statistics against independent references: Sobol' indices of the Ishigami
function (analytic) through the envelope's own sampling and analysis, Wilson's interval against
Newcombe's published values, and the order-statistic interval's coverage."""
import math

import numpy as np
import pytest

from validation.envelope.distributions import Distribution
from validation.envelope.sampling import monte_carlo_rows, saltelli_sample
from validation.envelope.statistics import (quantile_with_interval, sobol_indices,
                                            wilson_proportion)

A, B = 7.0, 0.1  # the Ishigami function's usual constants


def ishigami(x):
    return np.sin(x[:, 0]) + A * np.sin(x[:, 1]) ** 2 + B * x[:, 2] ** 4 * np.sin(x[:, 0])


def ishigami_indices():
    """The analytic first-order and total indices (Ishigami & Homma 1990; Sobol' & Levitan
    1999) on three inputs uniform on [-pi, pi]."""
    pi = math.pi
    v1 = 0.5 * (1 + B * pi ** 4 / 5) ** 2
    v2 = A ** 2 / 8
    v13 = B ** 2 * pi ** 8 * (1 / 18 - 1 / 50)
    v = v1 + v2 + v13
    return [v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v]


def test_the_ishigami_indices_through_the_envelope_code_path():
    inputs = tuple(Distribution(f"x{i}", "uniform", {"low": -math.pi, "high": math.pi})
                   for i in range(3))
    values, blocks = saltelli_sample(inputs, 2 ** 13, seed=3)
    assert values.shape == (2 ** 13 * 5, 3) and monte_carlo_rows(blocks).sum() == 2 ** 14
    indices = sobol_indices(inputs, ishigami(values), "ishigami", 0.95, seed=3)
    first, total = ishigami_indices()
    assert [round(s, 4) for s in first] == [0.3139, 0.4424, 0.0]     # the published values
    assert [round(s, 4) for s in total] == [0.5576, 0.4424, 0.2437]
    for index, s1, st in zip(indices, first, total):
        assert index.first == pytest.approx(s1, abs=max(0.02, 1.5 * index.first_conf))
        assert index.total == pytest.approx(st, abs=max(0.02, 1.5 * index.total_conf))
        assert 0 < index.first_conf < 0.05 and 0 < index.total_conf < 0.05


def test_a_truncated_normal_sample_stays_within_its_bounds_and_keeps_its_mean():
    dist = Distribution("t", "truncnormal", {"mean": 300.0, "std": 20.0, "low": 280.0,
                                             "high": 340.0})
    values, _ = saltelli_sample((dist,), 2 ** 12, seed=1)
    # mean of a normal truncated to [a, b]: mu + sigma (phi(a) - phi(b)) / (Phi(b) - Phi(a))
    phi = lambda z: math.exp(-z * z / 2) / math.sqrt(2 * math.pi)
    Phi = lambda z: 0.5 * (1 + math.erf(z / math.sqrt(2)))
    expected = 300.0 + 20.0 * (phi(-1) - phi(2)) / (Phi(2) - Phi(-1))
    assert values.min() >= 280.0 and values.max() <= 340.0
    assert values.mean() == pytest.approx(expected, abs=0.05)


@pytest.mark.parametrize("count, n, low, high", [(81, 263, 0.2553, 0.3662),
                                                 (15, 148, 0.0624, 0.1605),
                                                 (0, 20, 0.0, 0.1611),
                                                 (1, 29, 0.0061, 0.1718)])
def test_wilson_interval_equals_newcombes_published_values(count, n, low, high):
    """Newcombe (1998), Statistics in Medicine 17, 857, Table II, method 3 (score)."""
    p = wilson_proportion(count, n, 0.95)
    assert (round(p.low, 4), round(p.high, 4)) == (low, high)


def test_the_order_statistic_interval_covers_the_true_quantile_at_its_confidence():
    """2000 samples of 400 exponential draws: the 95 % interval of P50 and of P99 holds the
    exact quantile ln(1 / (1 - p)) in 95 % (at least; binomial steps) of them."""
    rng = np.random.default_rng(11)
    for p in (0.5, 0.99):
        truth = math.log(1 / (1 - p))
        hits = 0
        for _ in range(2000):
            q = quantile_with_interval(rng.exponential(size=400), p, 0.95)
            hits += q.low <= truth <= q.high
        assert 0.94 <= hits / 2000 <= 0.985
