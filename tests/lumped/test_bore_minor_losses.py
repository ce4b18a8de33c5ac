"""Area-ratio minor losses of a gap between chambers of its own bore: the square-edged orifice
of Rennels & Hudson (2012), eq. 13.13 (thick-edged, in a straight pipe) and eq. 13.5 (thin, in
a transition section), and the annulus law that uses them (lumped.passages)."""
import math

import pytest

from lumped.errors import ParameterError
from lumped.passages import (annulus_bore_pressure_drop_Pa, annulus_flow_area_m2,
                             annulus_pressure_drop_Pa, rennels_hudson_orifice_loss_coefficient)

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


def test_bore_law_of_a_long_thin_gap_is_the_default_law_within_its_minor_losses():
    """A long narrow gap (s = 0.025, L/D_h = 180, laminar): the two laws differ only by the
    minor losses (1.516 against 1.5 of the gap's head) and the 1.4 D_h of friction the source
    leaves to its coefficient, together below 1 % of the drop."""
    r_i, r_o, length, q = 0.0395, 0.04, 0.18, 2.084e-4
    bore = annulus_bore_pressure_drop_Pa(q, r_i, r_o, length, RHO, MU)
    default = annulus_pressure_drop_Pa(q, r_i, r_o, length, RHO, MU)
    assert bore == pytest.approx(default, rel=1e-2)
    assert bore != default


def test_bore_law_of_a_wide_short_gap_is_the_orifice_coefficient():
    """A wide short gap at turbulent Re: dP = K (s, L/D_h) rho V^2 / 2 plus the friction over the
    reattached length (none for L/D_h < 1.4)."""
    r_i, r_o, length, q = 0.0395, 0.0599, 0.05, 0.0132
    s = (r_o**2 - r_i**2) / r_o**2
    d_h = 2 * (r_o - r_i)
    speed = q / annulus_flow_area_m2(r_i, r_o)
    k = rennels_hudson_orifice_loss_coefficient(s, s, length / d_h)
    assert length / d_h < 1.4
    assert annulus_bore_pressure_drop_Pa(q, r_i, r_o, length, RHO, MU) == pytest.approx(
        k * RHO * speed**2 / 2, rel=1e-12)
    assert annulus_bore_pressure_drop_Pa(-q, r_i, r_o, length, RHO, MU) == pytest.approx(
        -k * RHO * speed**2 / 2, rel=1e-12)


@pytest.mark.parametrize("args, name", [((0.0, 0.5, 1.0), "upstream_area_ratio"),
                                        ((0.5, 1.5, 1.0), "downstream_area_ratio"),
                                        ((0.5, 0.5, -1.0), "length_over_diameter"),
                                        ((math.nan, 0.5, 1.0), "upstream_area_ratio")])
def test_bad_input_names_the_parameter(args, name):
    with pytest.raises(ParameterError, match=name):
        rennels_hudson_orifice_loss_coefficient(*args)
