"""The optional inertance of the Pn -> P1 group (spool holes in parallel with the annulus):
the slow-change limit of two parallel R-I branches against the circuit's own equations, the
power balance of the bodies and the oil at a free-spool state, the spool-stop impact, and the
energy balance and inertial pressure of a landing with it."""
import contextlib
import math
import signal

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.stats import qmc

import lumped
from lumped.calibration import Calibration, load_calibration
from lumped.dynamics import SpoolMode, accelerations, impact, touchdown
from lumped.energy import gas_energy, mechanical_energy
from lumped.network import network
from lumped.plant import BoreRegion, build_plant, spool_group_inertance
from lumped.passages import (annulus_conductance_kernel, annulus_flow_area_m2,
                             hagen_poiseuille_kernel, slow_change_inertance, tube_inertance)

BOTH = (("inner_holes", 1.2), ("flow_hole", 1.2), ("spool_holes", 4 / 3), ("annulus", 1.2))
SPOOL_ONLY = (("spool_holes", 4 / 3), ("annulus", 1.2))
LANDING_LIMIT_S = 30.0   # a landing takes well under 1 s; a guard against a hang


@contextlib.contextmanager
def time_limit(seconds: float, what: str):
    """Raise TimeoutError naming ``what`` when the block runs longer than ``seconds`` (wall
    time, SIGALRM: a landing that never finishes fails its test instead of hanging the suite)."""
    def expired(signum, frame):
        raise TimeoutError(f"{what} did not finish in {seconds:g} s")
    previous = signal.signal(signal.SIGALRM, expired)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


@pytest.fixture(scope="module")
def buffer():
    return lumped.load_buffer()


def circuit_pressure(r_s, i_s, r_a_of_t, i_a, flow_of_t, rate_of_t, t_end):
    """dP(t_end) of two parallel R-I branches carrying flow(t) (Q_s + Q_a = D), integrated from
    rest with its own equations: (I_s + I_a) Q_s' = R_a (D - Q_s) + I_a D' - R_s Q_s."""
    def rhs(t, y):
        return [(r_a_of_t(t) * (flow_of_t(t) - y[0]) + i_a * rate_of_t(t) - r_s * y[0])
                / (i_s + i_a)]
    r_a0 = r_a_of_t(0.0)
    q0 = flow_of_t(0.0) * r_a0 / (r_s + r_a0)
    sol = solve_ivp(rhs, (0.0, t_end), [q0], method="Radau", rtol=1e-11, atol=1e-18)
    q_s = sol.y[0, -1]
    return r_s * q_s + i_s * rhs(t_end, [q_s])[0]


def test_slow_change_limit_is_the_circuits_ramp_response():
    """Constant branches, flow ramping at a constant rate: after the circulation decays
    (time constant (I_s + I_a)/(R_s + R_a)) the drop is R_p D + I_eff D' exactly."""
    r_s, i_s, r_a, i_a = 4.0e7, 6.9e5, 6.0e8, 4.2e5
    tau = (i_s + i_a) / (r_s + r_a)
    rate, t_end = -0.6, 30 * tau
    dp = circuit_pressure(r_s, i_s, lambda t: r_a, i_a, lambda t: 0.01 + rate * t,
                          lambda t: rate, t_end)
    r_p = r_s * r_a / (r_s + r_a)
    inertial = dp - r_p * (0.01 + rate * t_end)
    assert inertial == pytest.approx(slow_change_inertance(r_s, i_s, r_a, i_a) * rate, rel=1e-6)
    assert abs(inertial) > 1.5 * abs(rate / (1 / i_s + 1 / i_a))   # not the plug-flow limit


def test_changing_split_adds_half_the_inertance_rate():
    """Constant flow, annulus resistance growing slowly (the gap closing): the drop's inertial
    part is 1/2 (dI_eff/dt) D, the circuit's, and not (dI_eff/dt) D."""
    r_s, i_s, i_a, flow = 4.0e7, 6.9e5, 4.2e5, 0.01
    tau = (i_s + i_a) / (r_s + 1e8)
    growth, t_end = 1e8 / (200 * tau), 100 * tau        # R_a: 1e8 -> 1.5e8 Pa s/m^3
    r_a = lambda t: 1e8 + growth * t                     # noqa: E731
    dp = circuit_pressure(r_s, i_s, r_a, i_a, lambda t: flow, lambda t: 0.0, t_end)
    r_end = r_a(t_end)
    inertial = dp - r_s * r_end / (r_s + r_end) * flow
    h = 1e-6 * t_end
    rate = (slow_change_inertance(r_s, i_s, r_a(t_end + h), i_a)
            - slow_change_inertance(r_s, i_s, r_a(t_end - h), i_a)) / (2 * h)
    assert inertial == pytest.approx(0.5 * rate * flow, rel=0.02)


def branch_inertance(buffer, x, xh):
    """I_eff of the spool holes and the annulus from their own laws (Hagen-Poiseuille, exact
    annulus, developed-flow 4/3 and the SPOOL_ONLY annulus factor 1.2) at stroke x, travel x_h
    (uncalibrated resistances; the bore tapers linearly up to taper_length_m)."""
    ann = buffer.annulus
    r_i = ann.spool_guide_diameter_m / 2
    r_o = 0.5 * (ann.chamber_large_diameter_m + (
        ann.chamber_small_diameter_m - ann.chamber_large_diameter_m)
        * min(x / ann.taper_length_m, 1.0))
    length, mu, rho = ann.initial_length_m + xh, buffer.oil.viscosity_Pa_s, \
        buffer.oil.density_kg_m3
    holes = buffer.spool_holes
    r_s = hagen_poiseuille_kernel(holes.diameter_m, holes.length_m, mu, holes.count)
    i_s = tube_inertance(holes.diameter_m, holes.length_m, rho, holes.count, 4 / 3)
    r_a = 1.0 / annulus_conductance_kernel(r_i, r_o, length, mu)
    i_a = 1.2 * rho * length / annulus_flow_area_m2(r_i, r_o)
    return (r_a**2 * i_s + r_s**2 * i_a) / (r_s + r_a) ** 2


def test_group_inertance_is_the_branches(buffer):
    """I_n1 at a state from the spool holes' and the annulus' own laws (seated: L = l_h0)."""
    plant = build_plant(buffer, calibration=Calibration(inertance_factors=SPOOL_ONLY))
    assert spool_group_inertance(plant, 0.2, 0.0) == pytest.approx(
        branch_inertance(buffer, 0.2, 0.0), rel=1e-10)
    assert spool_group_inertance(plant, 0.15, 0.004) == pytest.approx(
        branch_inertance(buffer, 0.15, 0.004), rel=1e-10)


@pytest.mark.parametrize("mode, state", [
    (SpoolMode.SEATED, (0.19, 0.8, 0.0, 0.0)),
    (SpoolMode.FREE, (0.15, 1.2, 0.004, 0.3)),
])
def test_inertial_pressure_on_the_spool_is_the_circuits(buffer, mode, state):
    """Pn's inertial part is the circuit's I_eff D' + 1/2 (dI_eff/dt) D (not Lagrange's
    (dI_eff/dt) D, which the power balance alone cannot tell apart): here from the branches'
    own laws and central differences of the test's own I_eff."""
    plant = build_plant(buffer, calibration=Calibration(inertance_factors=SPOOL_ONLY))
    x, v, xh, vh = state
    acc = accelerations(plant, x, v, xh, vh, mode)
    a, ah = acc.acceleration_m_s2, acc.spool_acceleration_m_s2
    h = 1e-6
    i_x = (branch_inertance(buffer, x + h, xh) - branch_inertance(buffer, x - h, xh)) / (2 * h)
    i_xh = (branch_inertance(buffer, x, xh + h) - branch_inertance(buffer, x, xh - h)) / (2 * h)
    area, a_s = plant.area_m2, plant.spool_area_m2
    flow = area * v - a_s * vh
    expected = branch_inertance(buffer, x, xh) * (area * a - a_s * ah) \
        + 0.5 * (i_x * v + i_xh * vh) * flow
    half = 0.5 * (i_x * v + i_xh * vh) * flow
    assert abs(half) > 0.05 * abs(expected)     # the term matters at these states
    assert acc.network.p_inner_Pa - network(plant, *state).p_inner_Pa == \
        pytest.approx(expected, rel=1e-5)
    assert build_plant(buffer).annulus_inertance_factor == 0.0
    assert spool_group_inertance(build_plant(buffer), x, 0.0) == 0.0


def _power_residual(plant, state, mode):
    """|dE_mech/dt + P1 A_eff v + dissipation| / |P1 A_eff v| along the motion at ``state``."""
    x, v, xh, vh = state
    acc = accelerations(plant, x, v, xh, vh, mode)
    a, ah, net = acc.acceleration_m_s2, acc.spool_acceleration_m_s2, acc.network
    h = 1e-7
    def energy(s):  # noqa: E306
        return mechanical_energy(plant, x + s * v, v + s * a, xh + s * vh, vh + s * ah) \
            + gas_energy(plant, x + s * v)
    rate = (energy(h) - energy(-h)) / (2 * h)
    gas_power = net.p_upper_Pa * plant.area_m2 * v
    return abs(rate + net.dissipation_W) / abs(gas_power)


@pytest.mark.parametrize("mode, state", [
    (SpoolMode.FREE, (0.19, 0.8, 0.004, 0.3)),
    (SpoolMode.FREE, (0.05, 2.2, 0.002, -0.4)),
    (SpoolMode.SEATED, (0.2, 0.3, 0.0, 0.0)),
])
def test_bodies_and_oil_keep_the_power_balance(buffer, mode, state):
    """d/dt (kinetic + potential + gas energy) = -dissipation at any state: the mass matrix,
    the inertial pressure on both bodies and the 1/2 dI/dt D term are consistent."""
    plant = build_plant(buffer, calibration=Calibration(inertance_factors=BOTH))
    assert _power_residual(plant, state, mode) < 1e-6


def test_spool_impact_keeps_the_generalized_momentum(buffer):
    """The stop's impulse acts on the spool only: M_11 v + M_12 v_h is kept, and the energy
    lost is the kinetic energy before minus after (bodies and oil)."""
    plant = build_plant(buffer, calibration=Calibration(inertance_factors=BOTH))
    x, v, vh = 0.2, 0.5, -0.8
    v_new, loss = impact(plant, x, v, 0.0, vh)
    before = mechanical_energy(plant, x, v, 0.0, vh)
    after = mechanical_energy(plant, x, v_new, 0.0, 0.0)
    assert loss == pytest.approx(before - after, rel=1e-10)
    assert loss > 0
    i = branch_inertance(buffer, x, 0.0)
    a, a_s, m_h = plant.area_m2, plant.spool_area_m2, plant.mass_spool_kg
    m11 = plant.mass_body_kg + m_h + plant.added_mass_kg + i * a * a
    assert m11 * v_new == pytest.approx(m11 * v - (m_h + i * a * a_s) * vh, rel=1e-12)


def test_touchdown_keeps_both_momenta_when_the_oil_lifts_the_spool(buffer):
    """The oil's impulsive start pushes on the spool too: with the Pn -> P1 group on, the
    bodies' generalized momenta at v0, ((M + m_h) v0, -m_h v0), are kept and the spool leaves
    its seat (v_h > 0); the loss is the kinetic energy before minus after."""
    plant = build_plant(buffer, calibration=Calibration(inertance_factors=BOTH))
    v0 = 3.0
    v, vh, loss = touchdown(plant, v0)
    m, m_h = plant.mass_body_kg + plant.mass_spool_kg, plant.mass_spool_kg
    i, a, a_s = branch_inertance(buffer, 0.0, 0.0), plant.area_m2, plant.spool_area_m2
    m11 = m + plant.added_mass_kg + i * a * a
    m12, m22 = -m_h - i * a * a_s, m_h + i * a_s * a_s
    assert vh > 0
    assert m11 * v + m12 * vh == pytest.approx(m * v0, rel=1e-12)
    assert m12 * v + m22 * vh == pytest.approx(-m_h * v0, rel=1e-9)
    assert loss == pytest.approx(0.5 * m * v0**2 - mechanical_energy(plant, 0.0, v, 0.0, vh)
                                 + mechanical_energy(plant, 0.0, 0.0, 0.0, 0.0), rel=1e-9)
    assert loss > 0
    result = lumped.simulate(buffer, calibration=Calibration(inertance_factors=BOTH))
    assert result.history["spool_mode"].iloc[0] == SpoolMode.FREE
    assert result.history["spool_velocity_m_s"].iloc[0] == pytest.approx(vh)


def test_landing_with_both_groups(buffer):
    """Energy balance below 1e-4; at maximum compression (spool seated, zero flow) the
    Pn -> P1 group's drop is its inertial pressure I_n1 A_eff x'' alone (a decelerating
    column lowers Pn below P1)."""
    result = lumped.simulate(buffer, calibration=Calibration(inertance_factors=BOTH))
    assert result.metrics.energy_residual < 1e-4
    event = result.events["max_stroke"]
    plant = result.plant
    acc = accelerations(plant, event.stroke_m, event.velocity_m_s, event.spool_travel_m,
                        event.spool_velocity_m_s, SpoolMode.SEATED)
    expected = branch_inertance(buffer, event.stroke_m, 0.0) * plant.area_m2 \
        * acc.acceleration_m_s2
    net = acc.network
    assert net.p_inner_Pa - net.p_upper_Pa == pytest.approx(expected, rel=1e-6, abs=1e-3)
    assert expected < -0.2e6


def test_calibration_file_with_both_groups(tmp_path, buffer):
    path = tmp_path / "cal.toml"
    path.write_text("[inertance]\nspool_holes_factor = 1.3333\nannulus_factor = 1.2\n")
    calibration = load_calibration(path)
    assert dict(calibration.inertance_factors) == {"spool_holes": 1.3333, "annulus": 1.2}
    plant = build_plant(buffer, calibration=calibration)
    holes = buffer.spool_holes
    assert plant.inertance_spool_holes_kg_m4 == pytest.approx(
        1.3333 * buffer.oil.density_kg_m3 * holes.length_m
        / (holes.count * math.pi * holes.diameter_m**2 / 4), rel=1e-12)
    assert plant.inertance_inner_kg_m4 == 0.0
    path.write_text("[inertance]\nannulus_factor = 1.2\n")
    with pytest.raises(lumped.ParameterError, match="spool_holes_factor"):
        load_calibration(path)
    np.testing.assert_equal(plant.annulus_inertance_factor, 1.2)


def landing_with_both_groups(buffer, v0, mass, c_spool, c_annulus, limit_s=LANDING_LIMIT_S):
    """The landing with the P2 -> Pn factors of BOTH and the given Pn -> P1 factors, within
    ``limit_s``."""
    factors = BOTH[:2] + (("spool_holes", c_spool), ("annulus", c_annulus))
    with time_limit(limit_s, f"lumped.simulate(v0={v0!r}, mass={mass!r}, spool_holes "
                                     f"c = {c_spool!r}, annulus c = {c_annulus!r})"):
        return lumped.simulate(buffer, v0=v0, mass=mass,
                               calibration=Calibration(inertance_factors=factors))


SWEEP_LOW, SWEEP_HIGH = (1.0, 15000.0, 1.0, 1.0), (6.0, 35000.0, 2.0, 2.0)
"""The sweep's range of (v0 m/s, mass kg, spool holes' c, annulus' c)."""
STALLED_DRAWS = {
    # each crossed the taper's end with the spool free and LSODA then held a ~5e-9 s step
    # (test_a_landing_across_the_taper_end_with_a_free_spool_finishes); the second (a spool
    # that left its seat at x ~ 0.19 m) crept near x = 0.2032 m, 500,000 right-hand sides in
    # 20 s, and finished after CONTACT_MARGIN_M changed its path, which left the cause
    "fresh-clone-ci": (4.616407332404554, 20104.063329870216, 1.5329596550843347, 1.25),
    "late-free-spool": (3.879229813940283, 21424.916186902505, 1.630947861271347,
                        1.0587851162064914),
    "lhs-a": (4.112649856116784, 23647.777997204917, 1.9976048324230091, 1.412294294733479),
    "lhs-b": (2.6523806193104935, 27997.62542063553, 1.9849514418251593, 1.8683650256934858),
}
"""Draws that did not finish before the bore's ends became segment boundaries: the first from
CI (Hypothesis drew c = 1.25 from lumped.gas_table's constants), the second from sampling the
range, the last two the 2 of 200 Latin-hypercube draws (scipy.stats.qmc, seed 1) that ran past
10 s each (all 200 now finish, the slowest in 0.2 s: benchmarks/print_taper_end_figures.py)."""


def sweep_draws():
    """The property test's landings: the range's two extreme-energy corners and its two
    opposite ones, 12 Latin-hypercube draws (scipy.stats.qmc, a fixed seed) and the
    STALLED_DRAWS; the same whichever modules are loaded (pytest ids name each)."""
    low, high = SWEEP_LOW, SWEEP_HIGH
    corners = {"slow-light-low-c": low, "fast-light-high-c": (high[0], low[1], high[2], high[3]),
               "fast-heavy": (high[0], high[1], low[2], high[3]),
               "slow-heavy": (low[0], high[1], high[2], low[3])}
    sample = qmc.scale(qmc.LatinHypercube(d=4, seed=20261222).random(12), low, high)
    draws = corners | {f"lhs-{k}": tuple(float(value) for value in row)
                       for k, row in enumerate(sample)} | STALLED_DRAWS
    return [pytest.param(*draw, id=name) for name, draw in draws.items()]


# Explicit draws, not Hypothesis' generation: Hypothesis (6.177) also draws the literal
# constants of every loaded local module (hypothesis.internal.conjecture.providers'
# _get_local_constants, with no setting to turn it off), so its draws changed with the modules
# a run had imported (1.25 of lumped/gas_table.py became a draw once the gas table's tests ran
# first); derandomize fixes the random stream but not that pool.
@pytest.mark.parametrize("v0, mass, c_spool, c_annulus", sweep_draws())
def test_landings_with_both_groups_never_give_nan_and_keep_their_energy(buffer, v0, mass,
                                                                        c_spool, c_annulus):
    """Over the sweep's range and plausible factors: finite histories, energy kept, or a
    bottomed-out flag (never a NaN), within LANDING_LIMIT_S."""
    result = landing_with_both_groups(buffer, v0, mass, c_spool, c_annulus)
    numeric = result.history.drop(columns=["spool_mode"]).to_numpy(dtype=float)
    assert np.all(np.isfinite(numeric))
    assert result.metrics.energy_residual < 1e-4


def test_the_law_of_a_segment_is_continuous_across_the_taper_end(buffer):
    """At the taper's end the bore's slope jumps to 0, and with it dI_n1/dx: the inertial
    pressure's 1/2 (dI_n1/dt) D drops by 1/2 I' v D (I' the taper side's slope of the test's own
    branch_inertance, one-sided differences), and the free spool's accelerations jump by the
    mass matrix's response to that force pair (-A_eff on the body, +A_s on the spool). Each
    region's law (one integration segment's) is continuous there and is the stroke's own law on
    its side."""
    plant = build_plant(buffer, calibration=Calibration(inertance_factors=BOTH))
    end = buffer.annulus.taper_length_m
    xh, v, vh = 0.0063, 1.118, 1.209
    def acc(x, region=None):  # noqa: E306
        a = accelerations(plant, x, v, xh, vh, SpoolMode.FREE, region=region)
        return np.array([a.acceleration_m_s2, a.spool_acceleration_m_s2])
    before, after = acc(end - 1e-12), acc(end)
    h = 1e-6
    slope = (branch_inertance(buffer, end, xh) - branch_inertance(buffer, end - h, xh)) / h
    area, a_s = plant.area_m2, plant.spool_area_m2
    half_jump = 0.5 * slope * v * (area * v - a_s * vh)
    i = branch_inertance(buffer, end, xh)
    m_h = plant.mass_spool_kg
    matrix = np.array([[plant.mass_body_kg + m_h + plant.added_mass_kg + i * area**2,
                        -m_h - i * area * a_s], [-m_h - i * area * a_s, m_h + i * a_s**2]])
    expected = np.linalg.solve(matrix, np.array([area, -a_s]) * half_jump)
    assert abs(expected[1]) > 10.0       # m/s^2: the spool's jump is not small
    np.testing.assert_allclose(after - before, expected, rtol=1e-3)
    for region, x_on_its_side in ((BoreRegion.TAPER, end - 1e-12), (BoreRegion.BEYOND, end)):
        # within the round-off of I_n1's central differences (~1e-5 of x_h'' here), not the jump
        np.testing.assert_allclose(acc(end - 1e-12, region), acc(end + 1e-12, region),
                                   rtol=1e-4)
        np.testing.assert_array_equal(acc(x_on_its_side, region), acc(x_on_its_side))


def test_a_landing_across_the_taper_end_with_a_free_spool_finishes(buffer):
    """The draw that CI found on a fresh clone (v0 4.616 m/s, 20.1 t, spool holes' c 1.533,
    annulus' c 1.25) never finished. Its spool is free (it left the seat at 64.25 ms) when the
    stroke crosses the taper's end at 75.68 ms, where the bore's slope, dI_n1/dx and with it the
    inertial pressure's 1/2 (dI_n1/dt) D jump: x_h'' from -26.5 to -104.9 m/s^2. LSODA, in its
    Adams mode, stepped onto the jump, cut its step to 4.66e-9 s at order 1 and kept it there,
    two right-hand sides a step (0.1 mm of stroke in 40 s). The jump drops the step; the
    round-off of I_n1's central differences (3.5e-7 of dI/dr_o at the 0.5 mm gap) holds it: at
    that step the corrector's corrections are that noise, and the Adams step's stability limit,
    set by a Lipschitz estimate from the corrector's convergence, cannot grow (with a step of
    1e-7 m the old code finishes these draws too: benchmarks/print_taper_end_figures.py). The
    bore's ends are now segment boundaries (lumped.integration._bore_events), each segment
    with one side's law. The landing finishes, keeps its energy, crosses the end with the spool
    free, and its maximum stroke is Radau's (an independent implicit Runge-Kutta method, rtol
    1e-7) to 3e-6 (LSODA runs at rtol 1e-6)."""
    draw = STALLED_DRAWS["fresh-clone-ci"]
    result = landing_with_both_groups(buffer, *draw)
    assert result.metrics.energy_residual < 1e-4
    crossing = result.events["leaves_taper"]
    assert crossing.stroke_m == pytest.approx(buffer.annulus.taper_length_m, abs=1e-12)
    assert crossing.spool_travel_m > 1e-3 and crossing.time_s < result.events["max_stroke"].time_s
    factors = BOTH[:2] + (("spool_holes", draw[2]), ("annulus", draw[3]))
    reference = lumped.simulate(buffer, v0=draw[0], mass=draw[1], method="Radau", rtol=1e-7,
                                t_end=0.2, calibration=Calibration(inertance_factors=factors))
    assert result.events["max_stroke"].stroke_m == pytest.approx(
        reference.events["max_stroke"].stroke_m, rel=3e-6)


def test_a_spline_taper_on_the_paper_line_crosses_its_last_knot_as_the_linear_one(buffer):
    """Knots on the paper's line make the spline the linear taper (lumped.taper): the stalled
    draw's landing then crosses the last knot as a segment boundary, its slope continued past
    the knot that of the last piece, and its maximum stroke is the linear taper's (to 3e-6,
    LSODA's tolerance)."""
    ann = buffer.annulus
    knots = np.linspace(0.0, ann.taper_length_m, 5)
    spline = buffer.with_values({
        ("annulus", "taper_profile"): "spline", ("annulus", "taper_knot_stroke_m"): tuple(knots),
        ("annulus", "taper_knot_diameter_m"): tuple(np.linspace(
            ann.chamber_large_diameter_m, ann.chamber_small_diameter_m, 5))})
    draw = STALLED_DRAWS["fresh-clone-ci"]
    result = landing_with_both_groups(spline, *draw)
    linear = landing_with_both_groups(buffer, *draw)
    assert result.metrics.energy_residual < 1e-4
    assert result.events["leaves_taper"].stroke_m == pytest.approx(knots[-1], abs=1e-12)
    assert result.events["max_stroke"].stroke_m == pytest.approx(
        linear.events["max_stroke"].stroke_m, rel=3e-6)
    profile = result.plant.bore_profile
    line_slope = (ann.chamber_small_diameter_m - ann.chamber_large_diameter_m) / 2 / knots[-1]
    assert profile.continued_slope(knots[-1] + 1e-3) == pytest.approx(line_slope, rel=1e-9)
    assert profile.slope(knots[-1] + 1e-3) == 0.0
