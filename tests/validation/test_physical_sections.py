"""The physical model's report sections: the ladder's rungs are the two data files and one
option between each pair, the second-law bracket of the thermal rung holds an independently
built state, the bisection finds a known threshold, and (slow) the whole ladder passes its
gating checks with the stored fit's residuals reproduced."""
import dataclasses
import math

import numpy as np
import pandas as pd
import pytest

import lumped
from lumped import load_buffer
from lumped.datafile import PHYSICAL_BUFFER_PATH
from lumped.integration import simulate
from lumped.parameters import SCHEMA
from lumped.real_gas import density_kg_m3, gas_properties, isentrope_state, pressure_Pa
from lumped.reported import load_reported

from validation.checks.physical import gas_checks, ladder_checks
from validation.studies import ladder, physical_fit, predictions
from validation.studies.ladder import GasAtMaxStroke, RungLanding

PAPER, PHYSICAL = load_buffer(), load_buffer(PHYSICAL_BUFFER_PATH)


def entries(buffer):
    """{(section, key): value} of every entry a buffer holds (absent sections left out)."""
    return {(name, key): getattr(getattr(buffer, name), key)
            for name, (_, kinds) in SCHEMA.items() if getattr(buffer, name) is not None
            for key in kinds}


def test_the_ladder_runs_from_the_paper_file_to_the_physical_file():
    buffers = ladder.rung_buffers(PAPER, PHYSICAL)
    assert buffers[0] == PAPER
    assert dataclasses.replace(buffers[-1], path=PHYSICAL.path) == PHYSICAL


def test_each_rung_switches_on_its_own_entries_and_nothing_else():
    """Between two rungs exactly the rung's entries change, and every entry in which the two
    files differ belongs to one rung."""
    buffers = ladder.rung_buffers(PAPER, PHYSICAL)
    owned = []
    for rung, below, above in zip(ladder.RUNGS[1:], buffers, buffers[1:]):
        before, after = entries(below), entries(above)
        changed = {k for k in after if before.get(k, math.nan) != after[k]}
        assert changed <= set(rung.entries), rung.key
        assert changed, rung.key
        owned.extend(rung.entries)
    differ = {k for k, v in entries(PHYSICAL).items() if entries(PAPER).get(k, math.nan) != v}
    assert differ <= set(owned)
    assert len(owned) == len(set(owned))        # no entry switched on twice
    assert [b.is_paper_model for b in buffers] == [True] + [False] * (len(buffers) - 1)


def landing_with_gas(gas):
    empty = np.zeros(0)
    metrics = simulate(PAPER, v0=3.0, t_end=0.3).metrics
    return RungLanding("thermal", 3.0, metrics, 0.5, empty, empty, empty, empty, empty, gas)


def cooled_gas(ratio=8.0, heat_J_kg=2.0e3, p0=2.0e6, wall=293.15, mass=0.1):
    """The isentrope at ``ratio`` times the start's density, then cooled at constant volume
    by ``heat_J_kg`` (its internal energy lowered by it): an entropy drop between q / T_start
    and q / T_end, both inside the check's bracket [q / T_max, q / T_wall]."""
    density = density_kg_m3(p0, wall) * ratio
    _, hot = isentrope_state(p0, wall, density)
    target = gas_properties(density, hot).internal_energy_J_kg - heat_J_kg
    low, high = wall, hot
    for _ in range(80):                     # bisection of u(rho, T) = target
        middle = 0.5 * (low + high)
        if gas_properties(density, middle).internal_energy_J_kg > target:
            high = middle
        else:
            low = middle
    return GasAtMaxStroke(density, pressure_Pa(density, low), low, heat_J_kg * mass, hot, mass,
                          p0, wall)


def test_the_second_law_bracket_holds_a_gas_cooled_at_constant_volume():
    gas = cooled_gas()
    checks = gas_checks(landing_with_gas(gas))
    assert len(checks) == 2 and all(c.passed for c in checks), checks


def test_the_second_law_bracket_refuses_a_pressure_above_the_isentrope():
    gas = cooled_gas()
    isentrope, _ = isentrope_state(gas.initial_pressure_Pa, gas.wall_temperature_K,
                                   gas.density_kg_m3)
    too_high = dataclasses.replace(gas, pressure_Pa=isentrope * 1.001)
    verdicts = {c.name.rsplit(".", 1)[-1]: c.passed for c in gas_checks(landing_with_gas(too_high))}
    assert verdicts == {"p_gas_second_law_low_Pa": True, "p_gas_second_law_high_Pa": False}


def test_an_adiabatic_gas_is_checked_against_the_isentrope():
    density = density_kg_m3(2.0e6, 293.15) * 10.0
    p, t = isentrope_state(2.0e6, 293.15, density)
    on = GasAtMaxStroke(density, p, t, 0.0, t, 0.1, 2.0e6, 293.15)
    off = dataclasses.replace(on, pressure_Pa=p * (1 + 3e-5))
    assert [c.passed for c in gas_checks(landing_with_gas(on))] == [True]
    assert [c.passed for c in gas_checks(landing_with_gas(off))] == [False]


def fake_simulate_many(threshold):
    """simulate_many whose landings bottom out above ``threshold(mass)`` m/s."""
    def run(buffer, cases):
        bottomed = [v > threshold(m) for v, m in zip(cases["v0"], cases["mass"])]
        return pd.DataFrame({"bottomed_out": bottomed, "error": ""}, index=cases.index)
    return run


def test_the_bisection_brackets_a_known_threshold(monkeypatch):
    monkeypatch.setattr(lumped, "simulate_many", fake_simulate_many(lambda m: 1e5 / m))
    found = predictions.bottoming_speeds(PAPER, masses=(10000.0, 25000.0, 40000.0, 200000.0))
    statuses = [s.status for s in found]
    assert statuses == [predictions.NONE_IN_RANGE, predictions.BRACKETED,
                        predictions.BRACKETED, predictions.ALL_IN_RANGE]
    for speed in found[1:3]:
        assert speed.low_m_s < 1e5 / speed.mass_kg <= speed.high_m_s
        assert speed.high_m_s - speed.low_m_s <= 2 * predictions.SPEED_RESOLUTION_M_S
        assert abs(speed.speed_m_s - 1e5 / speed.mass_kg) <= predictions.SPEED_RESOLUTION_M_S
    assert math.isnan(found[0].speed_m_s) and math.isnan(found[3].speed_m_s)


def test_a_failed_landing_is_kept_with_its_error(monkeypatch):
    def failing(buffer, cases):
        return pd.DataFrame({"bottomed_out": np.nan, "error": "boom"}, index=cases.index)
    monkeypatch.setattr(lumped, "simulate_many", failing)
    found = predictions.bottoming_speeds(PAPER, masses=(25000.0,))
    assert found[0].error == "boom" and found[0].status == predictions.NONE_IN_RANGE


@pytest.mark.parametrize("v0", [3.2, 3.35])
def test_the_bisection_tolerance_gives_the_default_tolerance_verdict(v0):
    """Either side of the physical model's bottoming speed at 25 t (about 3.27 m/s)."""
    t_end = predictions.COMPRESSION_TIME_FACTOR * PHYSICAL.cylinders.stroke_end_m / v0
    coarse = simulate(PHYSICAL, v0=v0, t_end=t_end, rtol=predictions.BISECTION_RTOL)
    default = simulate(PHYSICAL, v0=v0, t_end=t_end)
    assert coarse.bottomed_out == default.bottomed_out
    assert coarse.metrics.stroke_max_m == pytest.approx(default.metrics.stroke_max_m, abs=1e-6)


@pytest.mark.slow
def test_the_ladder_passes_its_checks_and_reproduces_the_stored_fit():
    """Every rung's landings (about 20 s): the gating checks pass, the physical model's 3 m/s
    residuals equal those hpbuffer fit stored, and at 25 t both models stop within the stroke
    at 3 m/s and bottom out at 5 m/s."""
    result = ladder.run(PAPER, PHYSICAL)
    failed = [c for c in ladder_checks(result) if c.gating and not c.passed]
    assert not failed, failed
    fit = physical_fit.run(result, load_reported(with_sources=True))
    for row in fit.rows:
        assert row.residual == pytest.approx(row.residual_stored, abs=1e-2), row.metric
    for rung in ("paper", "thermal"):
        assert not result.landing(rung, 3.0).metrics.bottomed_out
        assert result.landing(rung, 5.0).metrics.bottomed_out


def test_a_landing_that_fails_first_is_run_again_longer(monkeypatch):
    """The first call's landings all fail (a table with only the error column, as
    simulate_many gives it); the retry with a longer t_end decides."""
    calls = []

    def flaky(buffer, cases):
        calls.append(cases["t_end"].to_numpy().copy())
        if len(calls) % 2:
            return pd.DataFrame({"error": "t_end ends before the maximum stroke"},
                                index=cases.index)
        return pd.DataFrame({"bottomed_out": cases["v0"] > 3.0, "error": ""}, index=cases.index)
    monkeypatch.setattr(lumped, "simulate_many", flaky)
    found = predictions.bottoming_speeds(PAPER, masses=(25000.0,))
    assert found[0].status == predictions.BRACKETED and not found[0].error
    assert found[0].low_m_s < 3.0 <= found[0].high_m_s
    assert calls[1][0] == pytest.approx(predictions.RETRY_FACTOR * calls[0][0])
