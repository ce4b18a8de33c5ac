"""The optional oil inertance of the P2 -> Pn holes: Newton's second law of a rigid oil column,
the added mass it puts on the body, the oil's kinetic energy, the energy balance of a landing
with it, the defaults (off) and the calibration file's errors."""
import math

import numpy as np
import pytest

import lumped
from lumped.calibration import load_calibration
from lumped.calibration import Calibration
from lumped.dynamics import SpoolMode, accelerations, impact, touchdown
from lumped.energy import mechanical_energy, oil_kinetic_energy
from lumped.network import network
from lumped.plant import build_plant
from lumped.passages import tube_inertance

C = 1.2
FACTORS = (("inner_holes", C), ("flow_hole", C))


@pytest.fixture(scope="module")
def buffer():
    return lumped.load_buffer()


@pytest.fixture(scope="module")
def plant(buffer):
    return build_plant(buffer, calibration=Calibration(inertance_factors=FACTORS))


def hole_area_sum(buffer):
    """sum n A of the damping holes and the flow hole, m^2 (both of length l_5)."""
    return sum(h.count * math.pi * h.diameter_m**2 / 4 for h in (buffer.inner_holes,
                                                               buffer.flow_hole))


def test_rigid_column_obeys_newton(buffer):
    """A rigid column of length L in a tube of area A accelerating at a needs dP A = rho L A a."""
    d, length, rho, a = 1.6e-3, 0.04, 890.0, -35.0
    area = math.pi * d * d / 4
    dp = tube_inertance(d, length, rho) * (area * a)
    assert dp * area == pytest.approx((rho * length * area) * a, rel=1e-14)
    assert tube_inertance(d, length, rho, count=3, factor=4 / 3) == pytest.approx(
        4 / 3 * rho * length / (3 * area), rel=1e-14)


def test_inertial_pressure_is_newton_for_the_hole_group(buffer, plant):
    """With plug flow (c = 1) every hole of length l_5 accelerates its oil alike, so the group
    needs rho L u' with u' = A_eff a / sum(n A): the column's Newton law, not the model's code."""
    one = build_plant(buffer, calibration=Calibration(inertance_factors=(
        ("inner_holes", 1.0), ("flow_hole", 1.0))))
    state = (0.12, 1.7, 0.0, 0.0)
    acc = accelerations(one, *state, SpoolMode.SEATED)
    net, quasi = acc.network, network(one, *state)
    hole_acceleration = one.area_m2 * acc.acceleration_m_s2 / hole_area_sum(buffer)
    newton = buffer.oil.density_kg_m3 * buffer.inner_holes.length_m * hole_acceleration
    assert net.p_lower_Pa - quasi.p_lower_Pa == pytest.approx(newton, rel=1e-12)
    assert net._replace(p_lower_Pa=quasi.p_lower_Pa) == quasi  # only P2 changes


def test_inertance_is_an_added_mass_on_the_body(buffer, plant):
    """Seated spool: (M + m_h + m_a) x'' = (M + m_h) g - P2_qs A_eff, m_a = I A_eff^2 with the
    holes' I = c rho l_5 / sum(n A) from the data file's geometry; free spool: (M + m_a) x'' =
    that plus the spool's free force."""
    m_a = C * buffer.oil.density_kg_m3 * buffer.inner_holes.length_m / hole_area_sum(buffer) \
        * plant.area_m2**2
    assert plant.added_mass_kg == pytest.approx(m_a, rel=1e-12)
    state = (0.12, 1.7, 0.0, 0.0)
    quasi = network(plant, *state)
    m, m_h, g = plant.mass_body_kg, plant.mass_spool_kg, plant.gravity_m_s2
    body = (m + m_h) * g - quasi.p_lower_Pa * plant.area_m2
    acc = accelerations(plant, *state, SpoolMode.SEATED)
    a = acc.acceleration_m_s2
    assert a == pytest.approx(body / (m + m_h + m_a), rel=1e-12)
    assert (m + m_h) * a == pytest.approx((m + m_h) * g - acc.network.p_lower_Pa * plant.area_m2,
                                          rel=1e-12)


def test_oil_kinetic_energy_is_the_columns(buffer, plant):
    """1/2 I Q^2 for c = 1 is 1/2 rho L sum(n A) v_hole^2 of the plug columns; c scales it."""
    v = 2.3
    v_hole = plant.area_m2 * v / hole_area_sum(buffer)
    column = 0.5 * buffer.oil.density_kg_m3 * buffer.inner_holes.length_m \
        * hole_area_sum(buffer) * v_hole**2
    assert oil_kinetic_energy(plant, 0.05, v, 0.0, 0.0) == pytest.approx(C * column, rel=1e-12)
    without = build_plant(buffer)
    state = (0.05, v, 0.0, 0.0)
    assert mechanical_energy(plant, *state) - mechanical_energy(without, *state) == \
        pytest.approx(C * column, rel=1e-12)


def test_touchdown_is_a_step_in_velocity_that_keeps_momentum(plant):
    """The oil at rest takes the flow A v at once: (M + m_h) v0 = (M + m_h + m_a) v, and the
    energy lost is the kinetic energy difference (a perfectly inelastic start)."""
    v0 = 3.0
    m, m_a = plant.mass_body_kg + plant.mass_spool_kg, plant.added_mass_kg
    v, vh, loss = touchdown(plant, v0)
    assert vh == 0.0   # the P2 -> Pn oil's start presses the spool into its seat
    assert m * v0 == pytest.approx((m + m_a) * v, rel=1e-14)
    assert loss == pytest.approx(0.5 * m * v0**2 - 0.5 * (m + m_a) * v**2, rel=1e-10)
    v_new, spool_loss = impact(plant, 0.1, 1.0, 0.0, 0.5)   # the spool's stop impact keeps the oil too
    before = 0.5 * (plant.mass_body_kg + m_a) + 0.5 * plant.mass_spool_kg * 0.25
    assert spool_loss == pytest.approx(before - 0.5 * (m + m_a) * v_new**2, rel=1e-10)


def test_landing_with_inertance_keeps_the_energy_balance(buffer):
    result = lumped.simulate(buffer, calibration=Calibration(inertance_factors=FACTORS))
    assert result.metrics.energy_residual < 1e-4
    assert result.history["dissipated_J"].iloc[0] > 0   # the oil's start at touchdown
    h = result.history
    i = int(np.argmin(abs(h["time_s"] - result.metrics.t_stroke_max_s)))
    plant = result.plant
    inertial = plant.inertance_inner_kg_m4 * plant.area_m2 * h["acceleration_m_s2"].iloc[i]
    assert inertial < -0.5e6    # the oil decelerates with the stroke: P2 drops by ~ 1 MPa
    assert h["force_N"].iloc[i] == pytest.approx(h["p_lower_Pa"].iloc[i] * plant.area_m2)


def test_off_by_default(buffer):
    plant = build_plant(buffer)
    assert plant.inertance_inner_kg_m4 == 0.0 and plant.added_mass_kg == 0.0
    assert touchdown(plant, 3.0) == (3.0, 0.0, 0.0)
    state = (0.1, 2.0, 0.01, 0.1)
    net = network(plant, *state)
    assert accelerations(plant, *state, SpoolMode.FREE).network == net
    assert Calibration().inertance_factor("inner_holes") is None


def test_partial_group_is_refused(buffer):
    with pytest.raises(lumped.ParameterError, match="all of"):
        build_plant(buffer, calibration=Calibration(inertance_factors=(("inner_holes", 1.0),)))


def _write(tmp_path, body):
    path = tmp_path / "cal.toml"
    path.write_text("[passages.inner_holes]\nfactor = 1.0\n\n[inertance]\n" + body)
    return path


def test_calibration_file_applies_the_inertance(tmp_path, buffer):
    path = _write(tmp_path, "inner_holes_factor = 1.2\nflow_hole_factor = 1.2\n"
                            "cfd_factor = 1.19\nnote = \"provenance keys are not read\"\n")
    calibration = load_calibration(path)
    assert dict(calibration.inertance_factors) == {"inner_holes": 1.2, "flow_hole": 1.2}
    assert load_calibration(_write(tmp_path, "cfd_factor = 1.19\n")).inertance_factors == ()


@pytest.mark.parametrize("body, key", [
    ("inner_holes_factor = -1.0\nflow_hole_factor = 1.0\n", "inner_holes_factor"),
    ("inner_holes_factor = \"4/3\"\nflow_hole_factor = 1.0\n", "inner_holes_factor"),
    ("inner_holes_factor = 1.0\nflow_hole_factor = true\n", "flow_hole_factor"),
    ("inner_holes_factor = 1.0\nflow_hole_factor = 1.0e6\n", "flow_hole_factor"),
    ("inner_holes_factor = 1.0\nflow_hole_factor = nan\n", "flow_hole_factor"),
    ("one_way_valve_factor = 1.0\n", "one_way_valve_factor"),
    ("spool_holes_factor = 1.0\n", "annulus_factor"),
    ("inner_holes_factor = 1.0\n", "flow_hole_factor"),
])
def test_bad_inertance_names_the_key_and_the_file(tmp_path, body, key):
    path = _write(tmp_path, body)
    with pytest.raises(lumped.ParameterError) as error:
        load_calibration(path)
    assert key in str(error.value) and str(path) in str(error.value)
