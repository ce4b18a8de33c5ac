"""The oil's viscosity and density against temperature: ASTM D341 (Walther) against a published
worked example and against the cited oil's tabulated viscosity the fit did not use; the density
law against mass conservation; ``simulate(overrides=...)`` against a changed parameter file."""
import math

import pytest

import lumped
from lumped.errors import ParameterError
from lumped.oil_temperature import (CELSIUS_K, expanded_density_kg_m3, load_oil,
                                    tabulated_viscosities, walther_constants,
                                    walther_viscosity_mm2_s)


def test_walther_constants_of_the_worked_example():
    """ASTM D341's two-point form for an ISO VG 32 oil: 32 mm^2/s at 313 K and 5.4 mm^2/s at
    373 K give A = 9.5259, B = 3.7449 and 8.5 mm^2/s at 353 K (the worked example of a
    published viscosity-temperature calculator, T = t + 273)."""
    a, b = walther_constants(313.0, 32.0, 373.0, 5.4)
    assert (round(a, 4), round(b, 4)) == (9.5259, 3.7449)
    assert round(walther_viscosity_mm2_s(353.0, a, b), 1) == 8.5
    assert walther_viscosity_mm2_s(313.0, a, b) == pytest.approx(32.0, rel=1e-12)


def test_the_oil_meets_its_tabulated_viscosity_that_the_fit_did_not_use():
    """Fitted at 30 and 100 degC, the law gives the source's 60 degC viscosity within 1 %."""
    oil = load_oil("light_machine_oil")
    points = tabulated_viscosities("light_machine_oil")
    assert len(points) == 3
    for temperature_K, viscosity_Pa_s in points:
        assert oil.viscosity_Pa_s(temperature_K) == pytest.approx(viscosity_Pa_s, rel=0.01)
    # the paper's 0.031 Pa s lies on this oil's curve near 37 degC
    assert oil.viscosity_Pa_s(37.0 + CELSIUS_K) == pytest.approx(0.031, rel=0.02)


def test_the_density_law_conserves_the_oils_mass():
    """rho(T) V(T) stays rho_ref V_ref when the volume grows linearly, V = V_ref (1 + beta dT)."""
    beta, reference = 7e-4, 288.15
    for temperature in (250.0, 288.15, 330.0, 390.0):
        volume = 1.0 + beta * (temperature - reference)
        assert expanded_density_kg_m3(temperature, 890.0, reference, beta) * volume == \
            pytest.approx(890.0, rel=1e-14)


def test_outside_its_range_the_oil_law_refuses_by_name():
    oil = load_oil("light_machine_oil")
    with pytest.raises(ParameterError, match="light_machine_oil.*outside its valid range"):
        oil.viscosity_Pa_s(200.0)
    with pytest.raises(ParameterError, match="no oil 'castor'"):
        load_oil("castor")


def test_simulate_overrides_equal_a_changed_parameter_file():
    buffer = lumped.load_buffer()
    change = {("oil", "viscosity_Pa_s"): 0.02, ("gas", "initial_pressure_Pa"): 2.1e6}
    by_override = lumped.simulate(buffer, v0=3.0, overrides=change).metrics
    by_file = lumped.simulate(buffer.with_values(change), v0=3.0).metrics
    assert by_override.as_dict() == pytest.approx(by_file.as_dict(), rel=0, nan_ok=True)
    assert by_override.stroke_max_m != lumped.simulate(buffer, v0=3.0).metrics.stroke_max_m
    with pytest.raises(ParameterError, match=r"unknown parameter \[oil\] colour"):
        lumped.simulate(buffer, overrides={("oil", "colour"): 1.0})
    assert math.isfinite(by_override.overload_max_g)
