"""The compiled batched engine of simulate_many (lumped.compiled) against the scalar code it
re-expresses and against one lumped.simulate per landing (the reference path).

Agreement within 0.1 % on a seeded random design of landings (v0, mass, damper): every metric
of LandingMetrics except three, which are checked otherwise:

* the Reynolds maxima of the spool holes and the one-way valve: their flows spike at the
  spool's contacts and the valve's opening, which the reference samples at its steps without
  locating the peak (the reference at its default rtol 1e-6 differs from itself at 1e-9 by
  0.55-0.59 % there; the compiled engine locates them and agrees with the reference at 1e-9
  to 0.25 %): checked against the reference at rtol 1e-9 within 0.5 %;
* the efficiency of a landing that bottoms out: the reference integrates its work by the
  trapezoid of its own samples (no maximum stroke to take the stored energy at), 1e-3 from
  itself at rtol 1e-9; the compiled engine by Simpson's rule per step: checked against the
  reference at rtol 1e-9 within 0.1 %;
* final_speed_m_s, the speed left at t_end (um/s and less, a decaying oscillation): checked
  absolutely, within 0.1 % of the touchdown speed;
* energy_residual, the integrator's own energy error (1e-8 to 2e-5 of the landing energy in
  either engine at rtol 1e-6): checked against the reference's, the largest over the design no
  larger.
"""
import math
import os

import numpy as np
import pandas as pd
import pytest

import lumped
from lumped import compiled
from lumped.batch import ERROR_COLUMN, prepare_compiled, simulate_many
from lumped.batch import real_gas_table
from lumped.dynamics import SpoolMode, accelerations, impact, rhs
from lumped.energy import gas_energy, mechanical_energy, stored_energy_J
from lumped.network import network
from lumped.fit import PHYSICAL_FITTED
from lumped.plant import build_plant
from lumped.split import (SPLIT_TOLERANCE, GapGeometry, SplitMemory, gap_drop, gap_flow,
                          inner_split, spool_group_split)

AGREEMENT = 1e-3
ROUND_OFF = 1e-9
"""The compiled and the scalar formulas differ by round-off amplified where terms cancel (the
driving flow, the spool's force balance: 1e-11 seen); a wrong re-expression differs by O(1)."""
OWN_CHECKS = ("reynolds_max_spool_holes", "reynolds_max_one_way_valve", "final_speed_m_s",
              "energy_residual")
ROUND_OFF_FLOOR = {"spool_stroke_max_m": 1e-12, "spool_speed_max_m_s": 1e-12}
"""Below these (m, m/s) a seated spool's travel and speed are round-off (LSODA's seated spool
drifts to 1e-21 m), compared absolutely."""
PHYSICAL_ROUND_OFF_FLOOR = {**ROUND_OFF_FLOOR,
                            "spool_stroke_max_m": 10.0 * compiled.CONTACT_MARGIN_M}
"""With compressible oil a spool that only grazes its seat moves by a few of the stop events'
contact margins (lumped.integration.CONTACT_MARGIN_M, 1e-12 m) before its landing is found:
row 41 of the physical 200 (RODAS 1.85e-12 m, LSODA 1.4e-16 m), travel the contact cannot
resolve; compared absolutely below ten margins."""
MODES = {compiled.SEATED: SpoolMode.SEATED, compiled.FREE: SpoolMode.FREE,
         compiled.AT_TOP: SpoolMode.AT_TOP}


@pytest.fixture(scope="module")
def buffer():
    return lumped.load_buffer()


PHYSICAL_PATH = lumped.DEFAULT_BUFFER_PATH.with_name("buffer_physical.toml")


@pytest.fixture(scope="module")
def orifice_buffer(buffer):
    """The physical model's orifice law with rigid oil and the polytrope: the paper model with
    [passages] law = "orifice" and the holes and gas column of data/buffer_physical.toml's
    refit (benchmarks/bench_physical.py's "orifice law (rigid, polytrope)")."""
    physical = lumped.load_buffer(PHYSICAL_PATH)
    return buffer.with_values({("passages", "law"): "orifice", **{
        key: getattr(getattr(physical, key[0]), key[1]) for key in PHYSICAL_FITTED}})


@pytest.fixture(scope="module")
def real_gas_buffer(orifice_buffer):
    """The orifice law with the real gas of data/buffer_physical.toml and rigid oil (its
    [gas] model, thermal time constant and wall temperature; the physical file without its
    compressible oil)."""
    physical = lumped.load_buffer(PHYSICAL_PATH)
    return orifice_buffer.with_values({("gas", key): getattr(physical.gas, key) for key in (
        "model", "thermal_time_constant_s", "wall_temperature_K")})


def random_cases(buffer, count: int, seed: int) -> pd.DataFrame:
    """A seeded design: v0 uniform 1-6 m/s, mass uniform over the paper's 25 t +- 40 %, the
    variable damper or the fixed one (Table 2's first diameter)."""
    rng = np.random.default_rng(seed)
    mass = buffer.vehicle.vehicle_mass_kg
    return pd.DataFrame({"v0": rng.uniform(1.0, 6.0, count),
                         "mass": rng.uniform(0.6 * mass, 1.4 * mass, count),
                         "damper": rng.choice(["variable", "fixed"], count, p=[0.8, 0.2])})


def relative(a: pd.Series, b: pd.Series) -> pd.Series:
    return ((a - b).abs() / b.abs()).where(b != 0.0, (a - b).abs())


def assert_agree(fast: pd.DataFrame, ref: pd.DataFrame, cases: pd.DataFrame,
                 floors: dict = ROUND_OFF_FLOOR) -> None:
    assert list(fast.columns) == list(ref.columns)
    assert (fast[ERROR_COLUMN] == ref[ERROR_COLUMN]).all()
    for flag in ("bottomed_out", "settled"):
        assert (fast[flag] == ref[flag]).all(), flag
    for column in ref.columns:
        if ref[column].dtype.kind != "f" or column in OWN_CHECKS:
            continue
        assert (fast[column].isna() == ref[column].isna()).all(), column
        if ref[column].isna().all():
            continue            # no landing settled: no static values to compare
        rows = ref[column].notna() & (~ref["bottomed_out"] if column == "efficiency" else True)
        off = (fast[column][rows] - ref[column][rows]).abs()
        within = (off <= AGREEMENT * ref[column][rows].abs()) | (off <= floors.get(column, 0.0))
        assert within.all(), f"{column}: {relative(fast[column], ref[column]).max():.3g}"
    assert ((fast["final_speed_m_s"] - ref["final_speed_m_s"]).abs()
            <= AGREEMENT * cases["v0"]).all()
    assert fast["energy_residual"].max() <= ref["energy_residual"].max()


def test_compiled_network_matches_the_scalar_network(buffer):
    """lumped.compiled.evaluate re-expresses network + accelerations: equal to round-off at
    random states in every contact mode, both dampers, and a calibration's factors."""
    rng = np.random.default_rng(7)
    plants = [build_plant(buffer), build_plant(buffer, mass_kg=18000.0, damper="fixed")]
    out = np.empty(compiled.NET_SIZE)
    for plant in plants:
        params = compiled.parameter_vector(plant)
        for _ in range(200):
            x, v = rng.uniform(0.0, 0.21), rng.uniform(-3.0, 6.0)
            xh, vh = rng.uniform(0.0, plant.spool_travel_m), rng.uniform(-2.0, 2.0)
            for code, mode in MODES.items():
                compiled.evaluate(params, x, v, xh, vh, code, out)
                acc = accelerations(plant, x, v, xh, vh, mode)
                net = network(plant, x, v, xh, vh)
                expected = {compiled.ACC: acc.acceleration_m_s2,
                            compiled.SPOOL_ACC: acc.spool_acceleration_m_s2,
                            compiled.REACTION: acc.stop_reaction_N,
                            compiled.DISSIPATION: net.dissipation_W,
                            compiled.P_LOWER: net.p_lower_Pa, compiled.P_INNER: net.p_inner_Pa,
                            compiled.P_UPPER: net.p_upper_Pa,
                            compiled.Q_IN: net.q_displaced_m3_s,
                            compiled.Q_SPOOL: net.q_spool_holes_m3_s,
                            compiled.Q_ANNULUS: net.q_annulus_m3_s,
                            compiled.Q_VALVE: net.q_one_way_valve_m3_s,
                            compiled.Q_DAMPING: net.q_inner_holes_m3_s,
                            compiled.BORE: net.bore_radius_m,
                            compiled.DRIVING: net.driving_flow_m3_s,
                            compiled.WALL: net.spool_wall_force_N}
                force = abs(net.p_lower_Pa) * plant.area_m2   # the terms that cancel, N
                cancelling = {compiled.REACTION: force,
                              compiled.ACC: force / plant.mass_spool_kg,
                              compiled.SPOOL_ACC: force / plant.mass_spool_kg}
                for index, value in expected.items():
                    assert out[index] == pytest.approx(
                        value, rel=ROUND_OFF, abs=ROUND_OFF * cancelling.get(index, 0.0)), index


def test_compiled_orifice_network_matches_the_scalar_network(orifice_buffer):
    """The orifice law's network (two splits, lumped.split) compiled: equal to the scalar
    physical_network within round-off and the splits' tolerance at random states."""
    rng = np.random.default_rng(9)
    plant = build_plant(orifice_buffer)
    params = compiled.parameter_vector(plant)
    out = np.empty(compiled.NET_SIZE)
    for _ in range(300):
        x, v = rng.uniform(0.0, 0.21), rng.uniform(-3.0, 6.0) * rng.choice([1.0, 1e-3])
        xh, vh = rng.uniform(0.0, plant.spool_travel_m), rng.uniform(-2.0, 2.0)
        for code, mode in MODES.items():
            compiled.evaluate(params, x, v, xh, vh, code, out)
            acc = accelerations(plant, x, v, xh, vh, mode)
            net = acc.network
            scale = abs(net.p_lower_Pa) * plant.area_m2
            for index, value, cancelling in (
                    (compiled.ACC, acc.acceleration_m_s2, scale / plant.mass_spool_kg),
                    (compiled.SPOOL_ACC, acc.spool_acceleration_m_s2,
                     scale / plant.mass_spool_kg),
                    (compiled.REACTION, acc.stop_reaction_N, scale),
                    (compiled.P_LOWER, net.p_lower_Pa, 0.0),
                    (compiled.P_INNER, net.p_inner_Pa, abs(net.p_lower_Pa)),
                    (compiled.P_UPPER, net.p_upper_Pa, 0.0),
                    (compiled.DISSIPATION, net.dissipation_W, 0.0),
                    (compiled.Q_SPOOL, net.q_spool_holes_m3_s, abs(net.q_displaced_m3_s)),
                    (compiled.Q_ANNULUS, net.q_annulus_m3_s, abs(net.q_displaced_m3_s)),
                    (compiled.Q_VALVE, net.q_one_way_valve_m3_s, abs(net.q_displaced_m3_s)),
                    (compiled.Q_DAMPING, net.q_inner_holes_m3_s, 0.0),
                    (compiled.WALL, net.spool_wall_force_N, 0.0)):
                assert out[index] == pytest.approx(value, rel=ROUND_OFF,
                                                   abs=ROUND_OFF * abs(cancelling)), index
    assert params[compiled.SPLIT_FAILED] == 0.0


def test_compiled_splits_match_lumped_split(orifice_buffer):
    """The re-expressed roots against lumped.split's own (each from a fresh warm start)."""
    rng = np.random.default_rng(10)
    plant = build_plant(orifice_buffer)
    holes, rho, mu = plant.orifice, plant.density_kg_m3, plant.viscosity_Pa_s
    byproducts = np.empty(3)
    for _ in range(300):
        q = rng.choice([-1.0, 1.0]) * 10.0 ** rng.uniform(-9.0, -1.0)
        params = compiled.parameter_vector(plant)
        expected = inner_split(holes.inner_holes, holes.flow_hole, q, rho, mu, (0, 0, 0, 0),
                               SplitMemory())
        assert compiled._inner_split(params, q, byproducts) == pytest.approx(
            (expected.pressure_drop_Pa, expected.q_inner_holes_m3_s,
             expected.q_flow_hole_m3_s), rel=ROUND_OFF)
        gap = GapGeometry(plant.guide_radius_m, rng.uniform(0.0400, 0.06), rng.uniform(0.05, 0.2),
                          rng.uniform(-3.0, 3.0))
        couette = compiled._couette(gap.inner_radius_m, gap.outer_radius_m, gap.wall_speed_m_s)
        group = spool_group_split(holes.spool_holes, holes.one_way_valve, gap, q, couette, rho,
                                  mu, (0, 0, 0, 0), SplitMemory())
        got = compiled._group_split(params, np.array(gap), q, couette, byproducts)
        scale = max(abs(q), abs(couette))
        assert got[0] == pytest.approx(group.pressure_drop_Pa, rel=ROUND_OFF)
        assert got[1:4] == pytest.approx((group.q_spool_holes_m3_s, group.q_annulus_m3_s,
                                          group.q_one_way_valve_m3_s), abs=ROUND_OFF * scale)
        assert got[4] == pytest.approx(group.annulus_friction_drop_Pa, rel=ROUND_OFF,
                                       abs=ROUND_OFF * abs(group.pressure_drop_Pa))
        assert params[compiled.SPLIT_FAILED] == 0.0


def test_compiled_energies_and_impact_match_the_scalar_ones(buffer):
    rng = np.random.default_rng(8)
    plant = build_plant(buffer, mass_kg=30000.0)
    params = compiled.parameter_vector(plant)
    for _ in range(100):
        x, v = rng.uniform(0.0, 0.21), rng.uniform(-3.0, 6.0)
        xh, vh = rng.uniform(0.0, plant.spool_travel_m), rng.uniform(-2.0, 2.0)
        assert compiled.mechanical_energy(params, x, v, xh, vh) == pytest.approx(
            mechanical_energy(plant, x, v, xh, vh), rel=ROUND_OFF)
        assert compiled.stored_energy(params, x) == pytest.approx(gas_energy(plant, x),
                                                                  rel=ROUND_OFF)
        assert compiled.impact(params, v, vh) == pytest.approx(impact(plant, x, v, xh, vh),
                                                               rel=ROUND_OFF)


def test_compiled_landings_agree_with_simulate(buffer):
    """20 random landings (the fast tier's share of the 200 of the slow test)."""
    cases = random_cases(buffer, 20, seed=15)
    assert_agree(simulate_many(buffer, cases, engine="compiled"),
                 simulate_many(buffer, cases, engine="reference"), cases)


def test_compiled_orifice_landings_agree_with_simulate(orifice_buffer):
    """10 random landings of the orifice law (rigid oil, polytrope; at its default rtol 1e-7,
    as simulate's), the fast tier's share of the slow test's 200."""
    cases = random_cases(orifice_buffer, 10, seed=17)
    assert_agree(simulate_many(orifice_buffer, cases, engine="compiled"),
                 simulate_many(orifice_buffer, cases, engine="reference"), cases)


def test_per_landing_overrides_reach_the_compiled_engine(buffer):
    """The envelope's ``overrides`` column (oil viscosity and density, gas precharge, a hole
    diameter per landing) gives the reference path's landings, and changes them: a landing
    with the overrides differs from the same landing without them."""
    cases = random_cases(buffer, 6, seed=23)
    rng = np.random.default_rng(23)
    cases["overrides"] = [
        {("oil", "viscosity_Pa_s"): buffer.oil.viscosity_Pa_s * rng.uniform(0.5, 2.0),
         ("oil", "density_kg_m3"): buffer.oil.density_kg_m3 * rng.uniform(0.97, 1.03),
         ("gas", "initial_pressure_Pa"): buffer.gas.initial_pressure_Pa * rng.uniform(0.9, 1.1),
         ("inner_holes", "diameter_m"): buffer.inner_holes.diameter_m * rng.uniform(0.95, 1.05)}
        for _ in range(len(cases))]
    fast = simulate_many(buffer, cases, engine="compiled")
    assert_agree(fast, simulate_many(buffer, cases, engine="reference"), cases)
    plain = simulate_many(buffer, cases.drop(columns="overrides"), engine="compiled")
    assert (relative(fast["p_lower_max_Pa"], plain["p_lower_max_Pa"]) > 1e-3).all()


@pytest.mark.slow
def test_200_random_orifice_landings_agree_with_simulate(orifice_buffer):
    """Issue 15, acceptance 1, for the physical model's orifice law (rigid oil, polytrope)."""
    cases = random_cases(orifice_buffer, 200, seed=2016)
    fast = simulate_many(orifice_buffer, cases, engine="compiled")
    ref = simulate_many(orifice_buffer, cases, engine="reference")
    assert fast["bottomed_out"].any() and not fast["bottomed_out"].all()
    assert_agree(fast, ref, cases)


@pytest.mark.slow
def test_200_random_landings_agree_with_simulate(buffer):
    """Issue 15, acceptance 1: 200 seeded random landings within 0.1 % of lumped.simulate."""
    cases = random_cases(buffer, 200, seed=2015)
    fast = simulate_many(buffer, cases, engine="compiled")
    ref = simulate_many(buffer, cases, engine="reference")
    assert fast["bottomed_out"].any() and not fast["bottomed_out"].all()   # both kinds met
    assert_agree(fast, ref, cases)


def test_what_the_reference_samples_against_the_converged_reference(buffer):
    """The spool holes' and the valve's Re maxima against the reference at rtol 1e-9 (where its
    sampling of their spikes has converged to 0.25 %) within 0.5 %, and the efficiency of the
    landings that bottom out within 0.1 %."""
    cases = random_cases(buffer, 8, seed=16)
    cases["v0"] = np.linspace(2.0, 6.0, len(cases))       # the faster ones bottom out
    fast = simulate_many(buffer, cases, engine="compiled")
    ref = simulate_many(buffer, cases.assign(rtol=1e-9), engine="reference")
    for column in ("reynolds_max_spool_holes", "reynolds_max_one_way_valve"):
        assert relative(fast[column], ref[column]).max() <= 5e-3, column
    bottomed = ref["bottomed_out"]
    assert bottomed.any() and (fast["bottomed_out"] == bottomed).all()
    assert relative(fast["efficiency"][bottomed], ref["efficiency"][bottomed]).max() <= AGREEMENT


def test_bad_rows_get_the_reference_error(buffer):
    """A row simulate rejects keeps its row with the same message; the others are computed."""
    cases = pd.DataFrame({"v0": [3.0, -1.0, 3.0, 3.0], "mass": [25000.0, 25000.0, 100.0,
                                                                 math.nan],
                          "t_end": [2.0, 2.0, 2.0, 0.05]})
    fast = simulate_many(buffer, cases, engine="compiled")
    ref = simulate_many(buffer, cases, engine="reference")
    assert (fast[ERROR_COLUMN] == ref[ERROR_COLUMN]).all()
    assert fast[ERROR_COLUMN].iloc[0] == ""
    assert "v0" in fast[ERROR_COLUMN].iloc[1] and "mass" in fast[ERROR_COLUMN].iloc[2]
    assert "t_end" in fast[ERROR_COLUMN].iloc[3]
    assert fast["stroke_max_m"].iloc[0] == pytest.approx(ref["stroke_max_m"].iloc[0], rel=1e-5)
    with pytest.raises(lumped.ParameterError, match="v0"):
        simulate_many(buffer, cases, keep_errors=False, engine="compiled")


def test_rows_the_compiled_engine_does_not_take(buffer):
    """RK4, locate_peaks=False: 'auto' runs
    them by the reference path,
    'compiled' refuses them naming the row; an unknown engine is refused."""
    assert "RK4" in prepare_compiled(buffer, {"method": "RK4"})
    assert "locate_peaks" in prepare_compiled(buffer, {"locate_peaks": False})
    cases = pd.DataFrame({"v0": [3.0, 3.0], "method": ["LSODA", "RK4"]}, index=[10, 11])
    with pytest.raises(lumped.ParameterError, match="row 11: .*RK4"):
        simulate_many(buffer, cases, engine="compiled")
    auto = simulate_many(buffer, cases)
    rk4 = lumped.simulate(buffer, v0=3.0, method="RK4").metrics
    assert auto.loc[11, "stroke_max_m"] == rk4.stroke_max_m
    with pytest.raises(lumped.ParameterError, match="engine"):
        simulate_many(buffer, cases, engine="gpu")


TABLE_ACCURACY = 1e-6
"""The real gas from lumped.gas_table (1e-7 of each property) against CoolProp's, with the
margin of the terms that cancel in the bodies' forces."""


def real_gas_vector(plant):
    """The integrator's vector of a real-gas plant: its parameters and the batch's table."""
    return np.concatenate([compiled.parameter_vector(plant), real_gas_table([plant])])


def test_compiled_real_gas_rates_match_the_scalar_rhs(real_gas_buffer):
    """The seven rates (the bodies, the dissipation, the gas's temperature and heat to the
    wall: lumped.dynamics.rhs with lumped.states.extra_rates, CoolProp's gas) from the
    compiled engine's table, at random states in every contact mode, and the stored energy
    (lumped.energy.stored_energy_J)."""
    rng = np.random.default_rng(41)
    plant = build_plant(real_gas_buffer, mass_kg=22000.0)
    p = real_gas_vector(plant)
    net, rates = np.empty(compiled.NET_SIZE), np.empty(7)
    for _ in range(150):
        y = np.array([rng.uniform(0.0, 0.21), rng.uniform(-3.0, 6.0),
                      rng.uniform(0.0, plant.spool_travel_m), rng.uniform(-2.0, 2.0),
                      rng.uniform(0.0, 1e5), rng.uniform(280.0, 800.0),
                      rng.uniform(0.0, 1e4)])
        for code, mode in MODES.items():
            compiled._rate(p, y, code, net, rates)
            expected = rhs(plant, mode)(0.0, y)
            force = abs(net[compiled.P_LOWER]) * plant.area_m2
            scales = (0.0, force / plant.mass_spool_kg, 0.0, force / plant.mass_spool_kg, 0.0,
                      0.0, 0.0)
            for index, value in enumerate(expected):
                assert rates[index] == pytest.approx(
                    value, rel=TABLE_ACCURACY, abs=TABLE_ACCURACY * scales[index]), index
        energy = stored_energy_J(plant, y)
        scale = plant.real_gas.mass_kg * 745.0 * y[5]       # m c_v T
        compiled.evaluate_state(p, y, compiled.SEATED, net)
        assert abs(compiled.stored_energy_state(p, y, net[compiled.P_UPPER]) - energy) \
            <= TABLE_ACCURACY * scale
    assert p[compiled.TABLE_FAILED] == 0.0 and p[compiled.SPLIT_FAILED] == 0.0


def test_compiled_real_gas_landings_agree_with_simulate(real_gas_buffer):
    """10 random landings of the real gas with rigid oil (orifice law; rtol 1e-7, simulate's
    for the physical model), the fast tier's share of the slow test's 200."""
    cases = random_cases(real_gas_buffer, 10, seed=19)
    assert_agree(simulate_many(real_gas_buffer, cases, engine="compiled"),
                 simulate_many(real_gas_buffer, cases, engine="reference"), cases)


@pytest.mark.slow
def test_200_random_real_gas_landings_agree_with_simulate(real_gas_buffer):
    """Issue 15, acceptance 1, for the real gas with rigid oil (the physical file's gas and
    passages without its compressible oil)."""
    cases = random_cases(real_gas_buffer, 200, seed=2017)
    fast = simulate_many(real_gas_buffer, cases, engine="compiled")
    ref = simulate_many(real_gas_buffer, cases, engine="reference")
    assert fast["bottomed_out"].any() and not fast["bottomed_out"].all()
    assert_agree(fast, ref, cases)


def test_a_landing_that_leaves_the_gas_table_fails_clearly(real_gas_buffer, monkeypatch):
    """A table too small for the landing (its smallest volume 5x the end of stroke's) stops
    the landing with an error that names the table, and 'auto' keeps the row's error."""
    monkeypatch.setattr(lumped.gas_table, "END_VOLUME_FACTOR", 5.0)
    cases = pd.DataFrame({"v0": [4.0]})
    out = simulate_many(real_gas_buffer, cases, engine="compiled")
    assert "left its table" in out[ERROR_COLUMN].iloc[0]
    with pytest.raises(lumped.IntegrationError, match="table"):
        simulate_many(real_gas_buffer, cases, engine="compiled", keep_errors=False)


def test_compiled_gap_flow_from_the_last_root_matches_lumped_split():
    """Compressible oil's annulus flow at a given drop, started from the landing's last root
    (p[MEMORY_GAP]) and polished by one Newton step, against lumped.split.gap_flow (started
    from the laminar annulus each time) along a walk of drops and wall speeds such as a
    landing's evaluations make (neighbouring drops, the Jacobian's 1.5e-8 differences, jumps
    with a change of sign): the same root within lumped.split's tolerance (SPLIT_TOLERANCE of
    its bracket, the laminar annulus' flow, 10-1000 times the root in turbulent flow), and the
    drop law (lumped.passages' kernel) at the compiled root gives back the drop within 1e-12."""
    plant = build_plant(lumped.load_buffer(PHYSICAL_PATH))
    params = compiled.parameter_vector(plant)
    rho, mu = plant.density_kg_m3, plant.viscosity_Pa_s
    rng = np.random.default_rng(44)
    dp = 1e5
    for step in range(400):
        if step % 50 == 0:          # a jump: another drop of the other sign, another gap
            dp = -dp * 10.0 ** rng.uniform(-2.0, 2.0)
            gap = GapGeometry(plant.guide_radius_m, rng.uniform(0.0400, 0.06),
                              plant.annulus_l0_m + rng.uniform(0.0, plant.spool_travel_m),
                              rng.uniform(-3.0, 3.0))
        dp *= 1.0 + (1.5e-8 if step % 3 else rng.uniform(-0.05, 0.05))
        vh = gap.wall_speed_m_s
        couette = compiled._couette(gap.inner_radius_m, gap.outer_radius_m, vh)
        conductance = compiled._annulus_conductance(gap.inner_radius_m, gap.outer_radius_m,
                                                    gap.length_m, mu)
        got = compiled._gap_flow(params, *gap, dp, couette, conductance)
        expected = gap_flow(gap, dp, couette, conductance, rho, mu, (0, 0, 0, 0))
        bracket = abs(couette) + conductance * abs(dp)     # lumped.split's root tolerance
        assert abs(got - expected) <= 10.0 * SPLIT_TOLERANCE * bracket, step
        assert gap_drop(gap, got, rho, mu)[0] == pytest.approx(dp, rel=1e-12), step
        assert params[compiled.MEMORY_GAP] == got
    assert params[compiled.SPLIT_FAILED] == 0.0


def test_compiled_compressible_oil_rates_match_the_scalar_rhs():
    """Compressible oil (data/buffer_physical.toml with the polytrope, so that no table enters):
    the eight rates (the bodies, the dissipation, the chambers' pressures and the gas
    volume: lumped.states.extra_rates, every passage at its own drop) and the stored energy
    (with the oil's, lumped.chambers.oil_energy_J) against the scalar code at random states in
    every contact mode, to round-off and the gap law's root tolerance."""
    physical = lumped.load_buffer(PHYSICAL_PATH).with_values({
        ("gas", "model"): "polytropic", ("gas", "wall_temperature_K"): None,
        ("gas", "thermal_time_constant_s"): math.inf})
    plant = build_plant(physical)
    p = compiled.parameter_vector(plant)
    rng = np.random.default_rng(43)
    net, rates = np.empty(compiled.NET_SIZE), np.empty(8)
    for _ in range(150):
        x = rng.uniform(0.0, 0.2)
        volume = plant.area_m2 * (plant.column_m - x) * rng.uniform(1.0, 1.1)
        p1 = plant.p0_Pa * (plant.gas_volume0_m3 / volume) ** plant.polytropic_index
        y = np.array([x, rng.uniform(-3.0, 6.0), rng.uniform(0.0, plant.spool_travel_m),
                      rng.uniform(-2.0, 2.0), rng.uniform(0.0, 1e5),
                      p1 + rng.uniform(-1e6, 2e7), p1 + rng.uniform(-2e6, 2e6), volume])
        for code, mode in MODES.items():
            compiled._rate(p, y, code, net, rates)
            expected = rhs(plant, mode)(0.0, y)
            force = abs(net[compiled.P_LOWER]) * plant.area_m2
            for index, value in enumerate(expected):
                cancelling = force / plant.mass_spool_kg if index in (1, 3) else 0.0
                assert rates[index] == pytest.approx(
                    value, rel=1e-8, abs=ROUND_OFF * cancelling), index
        assert compiled.stored_energy_state(p, y, net[compiled.P_UPPER]) == pytest.approx(
            stored_energy_J(plant, y), rel=ROUND_OFF)
    assert p[compiled.SPLIT_FAILED] == 0.0


def test_compiled_physical_landings_agree_with_simulate():
    """4 random landings of data/buffer_physical.toml itself (orifice law, real gas,
    compressible oil; RODAS against simulate's LSODA at rtol 1e-7), the fast tier's share of
    the slow test's 200."""
    physical = lumped.load_buffer(PHYSICAL_PATH)
    cases = random_cases(physical, 4, seed=21)
    assert_agree(simulate_many(physical, cases, engine="compiled"),
                 simulate_many(physical, cases, engine="reference"), cases)


@pytest.mark.slow
@pytest.mark.skipif(os.environ.get("HPBUFFER_LONG_TESTS") != "1",
                    reason="about 15 min (the reference path takes about 3 s a physical landing): "
                           "run with HPBUFFER_LONG_TESTS=1")
def test_200_random_physical_landings_agree_with_simulate():
    """Issue 15, acceptance 1, for the physical model: 200 random landings of
    data/buffer_physical.toml within 0.1 % of lumped.simulate.

    The time of the force maximum is ill-conditioned where the force has a flat peak or two
    near-equal ones (a bottoming landing's touchdown peak and its end-of-stroke rise): where the
    two engines' times differ by more than 0.1 %, the reference at rtol 1e-9 is the reference
    (row 150 of this seed: simulate at its default tolerance 16.286 ms, at 1e-9 16.192 ms, the
    compiled engine 16.192 ms; the force maximum itself the same within 2.3e-5)."""
    physical = lumped.load_buffer(PHYSICAL_PATH)
    cases = random_cases(physical, 200, seed=2018)
    fast = simulate_many(physical, cases, engine="compiled")
    ref = simulate_many(physical, cases, engine="reference")
    assert fast["bottomed_out"].any() and not fast["bottomed_out"].all()
    ambiguous = (relative(fast["t_force_max_s"], ref["t_force_max_s"]) > AGREEMENT).to_numpy()
    if ambiguous.any():
        tight = simulate_many(physical, cases[ambiguous].assign(rtol=1e-9), engine="reference")
        tight_force = tight["force_max_N"].to_numpy()
        force = ref["force_max_N"].to_numpy()[ambiguous]
        assert (np.abs(tight_force - force) <= AGREEMENT * force).all()   # same peak, other instant
        ref.loc[ambiguous, "t_force_max_s"] = tight["t_force_max_s"].to_numpy()
    assert_agree(fast, ref, cases, floors=PHYSICAL_ROUND_OFF_FLOOR)


def test_a_stiff_landing_that_leaves_the_gas_table_fails_clearly(monkeypatch):
    """The same with compressible oil (RODAS): its stages may leave the table and are shortened,
    but an accepted state outside it stops the landing with the table's error."""
    monkeypatch.setattr(lumped.gas_table, "END_VOLUME_FACTOR", 5.0)
    physical = lumped.load_buffer(PHYSICAL_PATH)
    out = simulate_many(physical, pd.DataFrame({"v0": [4.0]}), engine="compiled")
    assert "left its table" in out[ERROR_COLUMN].iloc[0]
    assert "RODAS" in out[ERROR_COLUMN].iloc[0]
