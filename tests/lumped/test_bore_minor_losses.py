"""Area-ratio minor losses of a gap between chambers of its own bore: the square-edged orifice
of Rennels & Hudson (2012), eq. 13.13 (thick-edged, in a straight pipe) and eq. 13.5 (thin, in
a transition section), and the annulus law that uses them (lumped.passages)."""
import math

import pytest

import lumped
from lumped.compiled import supports as compiled_supports
from lumped.datafile import DATA_DIR
from lumped.errors import ParameterError
from lumped.passages import (annulus_bore_pressure_drop_Pa, annulus_flow_area_m2,
                             annulus_pressure_drop_Pa, rennels_hudson_orifice_loss_coefficient)
from lumped.plant import build_plant

RHO, MU = 890.0, 0.031
# The source's own values of K on the orifice's velocity head, published to four decimals
# (as reproduced in Pipe Flow Expert's verification cases 53 and 54, the "Rennels & Hudson"
# column). Two of the eq. 13.5 values lie 1.4e-4 and 8e-5 below ours (0.3508 against 0.35094,
# 0.0935 against 0.09358): the table's last digit is cut, not rounded; the tolerance is that
# digit.
TABLE_DIGIT = 2e-4
THICK_BETA_075 = [(0.2, 0.8539), (0.4, 0.8093), (0.6, 0.7211), (0.8, 0.6114), (1.0, 0.5243),
                  (1.2, 0.4889), (1.25, 0.4868), (1.3, 0.4860), (1.39, 0.4858)]
THIN_CONTRACTION = [(0.1, 0.5680), (0.2, 0.5619), (0.3, 0.5503), (0.4, 0.5301), (0.5, 0.4956),
                    (0.6, 0.4386), (0.7, 0.3508), (0.8, 0.2303), (0.9, 0.0935)]
THIN_DOWNSTREAM_09 = [(0.1, 0.8400), (0.2, 0.8322), (0.3, 0.8177), (0.4, 0.7926)]


@pytest.mark.parametrize("thickness, published", THICK_BETA_075)
def test_thick_orifice_in_a_straight_pipe_reproduces_the_source(thickness, published):
    """Eq. 13.13 at d0/d = 0.75 (area ratio 0.5625 both sides), t/d0 from 0.2 to 1.39."""
    k = rennels_hudson_orifice_loss_coefficient(0.5625, 0.5625, thickness)
    assert k == pytest.approx(published, abs=TABLE_DIGIT)


@pytest.mark.parametrize("beta, published", THIN_CONTRACTION)
def test_thin_orifice_into_its_own_diameter_is_the_sudden_contraction(beta, published):
    """Eq. 13.5 with d0/d2 = 1 (the downstream pipe is the orifice): a sudden contraction."""
    assert rennels_hudson_orifice_loss_coefficient(beta * beta, 1.0, 0.0) == pytest.approx(
        published, abs=TABLE_DIGIT)


@pytest.mark.parametrize("beta, published", THIN_DOWNSTREAM_09)
def test_thin_orifice_in_a_transition_section(beta, published):
    """Eq. 13.5 with d0/d2 = 0.9."""
    assert rennels_hudson_orifice_loss_coefficient(beta * beta, 0.81, 0.0) == pytest.approx(
        published, abs=TABLE_DIGIT)


def test_reattached_orifice_is_contraction_plus_borda_carnot():
    """Beyond t/d0 = 1.4 the jet has reattached: the loss is the sudden contraction's (the same
    formula's thin orifice into its own diameter) plus Borda-Carnot's (1 - s)^2 on the gap's
    head, an independent momentum balance; and the coefficient is continuous at 1.4."""
    for s in (0.025, 0.25, 0.5625):
        contraction = rennels_hudson_orifice_loss_coefficient(s, 1.0, 0.0)
        for ratio in (1.4, 3.0, 100.0):
            assert rennels_hudson_orifice_loss_coefficient(s, s, ratio) == pytest.approx(
                contraction + (1 - s) ** 2, rel=1e-12)
        assert rennels_hudson_orifice_loss_coefficient(s, s, 1.4 - 1e-9) == pytest.approx(
            contraction + (1 - s) ** 2, rel=1e-8)


def test_no_area_change_leaves_only_the_inlet_mixing_term():
    """An 'orifice' as wide as both pipes loses nothing to contraction or expansion: K = 0."""
    for ratio in (0.0, 0.7, 2.0):
        assert rennels_hudson_orifice_loss_coefficient(1.0, 1.0, ratio) == pytest.approx(
            0.0, abs=1e-15)


def test_bore_law_is_the_default_law_with_the_orifice_coefficient_for_its_ends():
    """Same friction (laminar to turbulent, with the Couette drag): the two laws differ by
    (K(s, L/D_h) - 1.5) rho V |V| / 2 exactly, a long narrow laminar gap (s = 0.025) and a wide
    short turbulent one (s = 0.56, L/D_h = 1.2) alike, either flow direction."""
    for r_i, r_o, length, q, speed in ((0.0395, 0.04, 0.18, 2.084e-4, -0.155),
                                       (0.0395, 0.0599, 0.05, 0.0132, 0.0)):
        s = (r_o**2 - r_i**2) / r_o**2
        k = rennels_hudson_orifice_loss_coefficient(s, s, length / (2 * (r_o - r_i)))
        for flow in (q, -q):
            v = flow / annulus_flow_area_m2(r_i, r_o)
            bore = annulus_bore_pressure_drop_Pa(flow, r_i, r_o, length, RHO, MU, speed)
            default = annulus_pressure_drop_Pa(flow, r_i, r_o, length, RHO, MU, speed)
            assert bore - default == pytest.approx((k - 1.5) * RHO * v * abs(v) / 2,
                                                   rel=1e-9)
    assert rennels_hudson_orifice_loss_coefficient(0.0248, 0.0248, 180.0) == pytest.approx(
        1.516, abs=1e-3)


@pytest.mark.parametrize("args, name", [((0.0, 0.5, 1.0), "upstream_area_ratio"),
                                        ((0.5, 1.5, 1.0), "downstream_area_ratio"),
                                        ((0.5, 0.5, -1.0), "length_over_diameter"),
                                        ((math.nan, 0.5, 1.0), "upstream_area_ratio")])
def test_bad_input_names_the_parameter(args, name):
    with pytest.raises(ParameterError, match=name):
        rennels_hudson_orifice_loss_coefficient(*args)


PHYSICAL = DATA_DIR / "buffer_physical.toml"
BORE = {("passages", "annulus_minor_losses"): "bore_area_ratio"}


@pytest.fixture(scope="module")
def bore_landing():
    buffer = lumped.load_buffer(PHYSICAL).with_values(BORE)
    return buffer, lumped.simulate(buffer, v0=buffer.vehicle.landing_speed_m_s)


def test_the_option_is_a_choice_of_the_physical_model_and_validated(tmp_path):
    """[passages] annulus_minor_losses: absent is today's gap law (large chambers); a bad value
    or the option with the laminar law gets one error naming the key and the file; the
    compiled engine declines it (the Python engine integrates it)."""
    default = lumped.load_buffer(PHYSICAL)
    assert default.passages.annulus_minor_losses == "large_chambers"
    assert not build_plant(default).annulus_bore_losses
    assert build_plant(default.with_values(BORE)).annulus_bore_losses
    assert "bore-ratio" in compiled_supports(build_plant(default.with_values(BORE)))
    text = PHYSICAL.read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('[passages]\n', '[passages]\nannulus_minor_losses = { value = '
                                '"bore", source = "assumed", why = "test" }\n', 1))
    with pytest.raises(ParameterError, match=r"bad.toml.*\[passages\] annulus_minor_losses "
                                             r"must be one of 'large_chambers', 'bore_area_ratio'"):
        lumped.load_buffer(bad)
    with pytest.raises(ParameterError, match=r"annulus_minor_losses = 'bore_area_ratio' needs "
                                             r"\[passages\] law = 'orifice'"):
        lumped.load_buffer().with_values(BORE)


@pytest.mark.parametrize("option", ["large_chambers", "bore_area_ratio"])
def test_the_landings_annulus_drop_is_its_law_at_its_flow(option, bore_landing):
    """At every saved instant of the 3 m/s landing with compressible oil the annulus carries the
    flow at which its law gives the inner-to-upper drop (each option its own law), and the
    landing conserves energy to 1e-6 of the landing energy, as the default."""
    if option == "bore_area_ratio":
        buffer, result = bore_landing
        law = annulus_bore_pressure_drop_Pa
    else:
        buffer = lumped.load_buffer(PHYSICAL)
        result = lumped.simulate(buffer, v0=buffer.vehicle.landing_speed_m_s)
        law = annulus_pressure_drop_Pa
    assert result.metrics.energy_residual <= 1e-6
    h = result.history
    h = h[h["time_s"] <= result.metrics.t_stroke_max_s].iloc[::25]
    r_i = buffer.annulus.spool_guide_diameter_m / 2
    for _, row in h.iterrows():
        drop = row["p_inner_Pa"] - row["p_upper_Pa"]
        ours = law(row["q_annulus_m3_s"], r_i, row["annulus_bore_diameter_m"] / 2,
                   row["annulus_length_m"], buffer.oil.density_kg_m3, buffer.oil.viscosity_Pa_s,
                   row["spool_velocity_m_s"])
        assert ours == pytest.approx(drop, rel=1e-9, abs=1e-6), row["time_s"]
