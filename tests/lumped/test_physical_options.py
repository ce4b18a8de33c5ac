"""The physical model's options in the parameter file: each a choice with provenance, validated
like every other entry (one error naming the key and the file), and absent options leave the
paper's model itself, checked against the laminar closed forms."""
import math
import re
from pathlib import Path

import pytest

import lumped
from lumped import GeometryError, ParameterError, load_buffer
from lumped.network import network
from lumped.passages import annulus_conductance, hagen_poiseuille_resistance
from lumped.plant import bore_radius, build_plant

DATA = Path(lumped.DEFAULT_BUFFER_PATH)
PHYSICAL = DATA.with_name("buffer_physical.toml")


def _edited(tmp_path, source, pattern, replacement):
    """A copy of ``source`` with the first line matching ``pattern`` replaced."""
    lines = source.read_text().splitlines(keepends=True)
    index = next(i for i, line in enumerate(lines) if re.match(pattern, line))
    lines[index] = re.sub(pattern, replacement, lines[index], count=1)
    (tmp_path / "buffer.toml").write_text("".join(lines))
    return tmp_path / "buffer.toml"


def test_the_physical_file_switches_every_option_on():
    buffer = load_buffer(PHYSICAL)
    assert not buffer.is_paper_model
    assert buffer.passages.law == "orifice" and buffer.gas.model == "real"
    assert buffer.oil.bulk_modulus_Pa > 0 and buffer.chambers is not None
    keys = {(r.section, r.key) for r in buffer.records}
    for key in [("passages", "law"), ("gas", "model"), ("gas", "thermal_time_constant_s"),
                ("gas", "wall_temperature_K"), ("oil", "bulk_modulus_Pa"),
                ("oil", "air_fraction"), ("chambers", "lower_volume_m3")]:
        assert key in keys, key
    assert all(r.source for r in buffer.records)


def test_the_paper_file_is_the_paper_model():
    buffer = load_buffer()
    assert buffer.is_paper_model and buffer.chambers is None
    assert not build_plant(buffer).is_physical
    assert not {r.section for r in buffer.records} & {"passages", "chambers"}


@pytest.mark.parametrize("pattern, replacement, message", [
    (r'^law = \{ value = "orifice"', 'law = { value = "turbulent"',
     r"\[passages\] law must be one of 'laminar', 'orifice'"),
    (r'^model = \{ value = "real"', 'model = { value = "ideal"',
     r"\[gas\] model must be one of 'polytropic', 'real'"),
    (r"^thermal_time_constant_s = \{ value = 5.0", "thermal_time_constant_s = { value = -5.0",
     r"\[gas\] thermal_time_constant_s must be positive"),
    (r"^thermal_time_constant_s = \{ value = 5.0", "thermal_time_constant_s = { value = nan",
     r"\[gas\] thermal_time_constant_s must be positive"),
    (r"^air_fraction = \{ value = 0.01", "air_fraction = { value = 1.5",
     r"\[oil\] air_fraction must be a number in \[0, 1\)"),
    (r"^bulk_modulus_Pa = \{ value = 1.5e9", 'bulk_modulus_Pa = { value = "stiff"',
     r"\[oil\] bulk_modulus_Pa must be a number"),
    (r"^wall_temperature_K = .*$", "", r"\[gas\] model = 'real' needs \[gas\] wall_temperature_K"),
    (r"^\[chambers\]$", "[chamber]", r"unknown section \[chamber\]"),
    (r"^upper_oil_volume_m3 = .*$", "", r"missing parameter \[chambers\] upper_oil_volume_m3"),
    (r'^law = \{ value = "orifice", source = "assumed"', 'law = { value = "orifice", '
     'source = "guessed"', r"\[passages\] law has source 'guessed'"),
])
def test_a_bad_option_names_its_key_and_the_file(tmp_path, pattern, replacement, message):
    path = _edited(tmp_path, PHYSICAL, pattern, replacement)
    with pytest.raises(ParameterError, match=message) as info:
        load_buffer(path)
    assert str(path) in str(info.value)


def test_options_that_need_each_other(tmp_path):
    no_modulus = _edited(tmp_path, PHYSICAL, r"^bulk_modulus_Pa = .*$", "")
    with pytest.raises(ParameterError, match=r"\[oil\] air_fraction needs \[oil\] bulk_modulus"):
        load_buffer(no_modulus)
    text = PHYSICAL.read_text()
    text = re.sub(r"^(bulk_modulus_Pa|air_fraction) = .*$", "", text, flags=re.M)
    path = tmp_path / "rigid.toml"
    path.write_text(text)
    with pytest.raises(ParameterError, match=r"\[chambers\] is given but \[oil\] bulk_modulus"):
        load_buffer(path)
    polytropic = _edited(tmp_path, PHYSICAL, r'^model = \{ value = "real"',
                         'model = { value = "polytropic"')
    with pytest.raises(ParameterError, match="act only with \\[gas\\] model = 'real'"):
        load_buffer(polytropic)


def test_a_chamber_that_would_vanish_is_refused(tmp_path):
    path = _edited(tmp_path, PHYSICAL, r"^lower_volume_m3 = \{ value = 0.0045",
                   "lower_volume_m3 = { value = 0.004")
    with pytest.raises(GeometryError, match=r"\[chambers\] lower_volume_m3 .* would vanish"):
        load_buffer(path)


def test_infinite_time_constant_is_adiabatic(tmp_path):
    path = _edited(tmp_path, PHYSICAL, r"^thermal_time_constant_s = \{ value = 5.0",
                   "thermal_time_constant_s = { value = inf")
    assert load_buffer(path).gas.thermal_time_constant_s == math.inf


def test_a_calibration_is_refused_with_a_physical_option():
    buffer = load_buffer().with_values({("passages", "law"): "orifice"})
    with pytest.raises(ParameterError, match="calibration"):
        build_plant(buffer, calibration=lumped.Calibration((("inner_holes", 1.1),)))


@pytest.mark.parametrize("x, v, damper", [(0.0, 3.0, "variable"), (0.1, 1.7, "variable"),
                                          (0.2, 0.4, "fixed"), (0.05, -0.3, "variable")])
def test_the_default_network_is_the_laminar_closed_form(x, v, damper):
    """Seated spool: P2 - P1 = (R_in + 1 / (G_spool + G_annulus [+ G_valve])) A_eff v with the
    textbook Hagen-Poiseuille and annulus laws, P1 the polytrope (eq. 8)."""
    buffer = load_buffer()
    plant = build_plant(buffer, damper=damper)
    mu = buffer.oil.viscosity_Pa_s
    holes, flow = buffer.inner_holes, buffer.flow_hole
    g_in = (1 / hagen_poiseuille_resistance(holes.diameter_m, holes.length_m, mu, holes.count)
            + 1 / hagen_poiseuille_resistance(flow.diameter_m, holes.length_m, mu, flow.count))
    g_n1 = (1 / hagen_poiseuille_resistance(buffer.spool_holes.diameter_m,
                                            buffer.spool_holes.length_m, mu,
                                            buffer.spool_holes.count)
            + annulus_conductance(buffer.annulus.spool_guide_diameter_m / 2,
                                  bore_radius(plant, x), buffer.annulus.initial_length_m, mu))
    if v < 0:
        valve = buffer.one_way_valve
        g_n1 += 1 / hagen_poiseuille_resistance(valve.diameter_m, valve.length_m, mu,
                                                valve.count)
    q = buffer.cylinders.effective_area_m2 * v
    p1 = buffer.gas.initial_pressure_Pa * (buffer.gas.column_length_m / (
        buffer.gas.column_length_m - x)) ** buffer.gas.polytropic_index
    net = network(plant, x, v, 0.0, 0.0)
    assert net.p_upper_Pa == pytest.approx(p1, rel=1e-14)
    assert net.p_lower_Pa - net.p_upper_Pa == pytest.approx(q / g_in + q / g_n1, rel=1e-12)
    assert net.q_inner_holes_m3_s + net.q_flow_hole_m3_s == pytest.approx(q, rel=1e-14)
    assert net.physical is None


def test_with_values_adds_an_absent_section_only_in_full():
    """Compressible oil switched on from the paper's file: [chambers] is added when all of its
    keys are given, and the result equals the physical file's oil and chambers; a part of it
    is one error naming the section and the missing keys."""
    physical = load_buffer(PHYSICAL)
    chambers = {("chambers", key): getattr(physical.chambers, key)
                for key in ("lower_volume_m3", "inner_volume_m3", "upper_oil_volume_m3")}
    oil = {("oil", "bulk_modulus_Pa"): physical.oil.bulk_modulus_Pa,
           ("oil", "air_fraction"): physical.oil.air_fraction}
    compressible = load_buffer().with_values({**oil, **chambers})
    assert compressible.chambers == physical.chambers and compressible.oil == physical.oil
    partial = dict(list(chambers.items())[:2])
    with pytest.raises(ParameterError, match=r"section \[chambers\] is absent.*upper_oil_volume_m3"):
        load_buffer().with_values({**oil, **partial})
    with pytest.raises(ParameterError, match=r"needs the section \[chambers\]"):
        load_buffer().with_values(oil)
