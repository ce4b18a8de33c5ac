"""The spline taper of the annular chamber ([annulus] taper_profile = "spline"): a monotone
cubic (PCHIP) through the knots, checked against the paper's linear taper written out here, the
shape-preserving property of Fritsch & Carlson's interpolant and scipy's own evaluation of it;
knots on the linear taper give the linear model's landing; bad knot lists are refused with one
error naming the key and the file."""
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.interpolate import PchipInterpolator

import lumped
from lumped import ParameterError, load_buffer, simulate, simulate_many
from lumped.datafile import PHYSICAL_BUFFER_PATH
from lumped.integration import ATOL_SCALE, DEFAULT_RTOL, PHYSICAL_RTOL
from lumped.plant import bore_radius, bore_slope, build_plant
from lumped.taper import spline_profile

PAPER = Path(lumped.DEFAULT_BUFFER_PATH)
KEY_METRICS = ("stroke_max_m", "t_stroke_max_s", "force_max_N", "p_gas_max_Pa",
               "p_lower_max_Pa", "overload_max_g", "spool_stroke_max_m")


def linear_knots(buffer, count=5):
    """``count`` knots on the paper's linear taper d_7 -> d_6 over taper_length_m."""
    a = buffer.annulus
    return (tuple(np.linspace(0.0, a.taper_length_m, count)),
            tuple(np.linspace(a.chamber_large_diameter_m, a.chamber_small_diameter_m, count)))


def with_spline(buffer, strokes, diameters):
    return buffer.with_values({("annulus", "taper_profile"): "spline",
                               ("annulus", "taper_knot_stroke_m"): tuple(strokes),
                               ("annulus", "taper_knot_diameter_m"): tuple(diameters)})


def paper_linear_radius(buffer, x):
    """The paper's taper written out: d_7 + (d_6 - d_7) clip(x / L, 0, 1), halved."""
    a = buffer.annulus
    s = np.clip(np.asarray(x) / a.taper_length_m, 0.0, 1.0)
    return (a.chamber_large_diameter_m
            + (a.chamber_small_diameter_m - a.chamber_large_diameter_m) * s) / 2.0


def test_the_default_is_the_linear_taper():
    buffer = load_buffer()
    assert buffer.annulus.taper_profile == "linear"
    assert buffer.annulus.taper_knot_stroke_m == ()
    assert build_plant(buffer).bore_profile is None


def test_knots_on_the_line_give_the_linear_taper_everywhere():
    buffer = load_buffer()
    spline = build_plant(with_spline(buffer, *linear_knots(buffer)))
    x = np.linspace(-0.02, buffer.cylinders.stroke_end_m, 2001)
    radius = np.array([bore_radius(spline, xi) for xi in x])
    assert np.max(np.abs(radius - paper_linear_radius(buffer, x))) < 1e-15
    slope = np.array([bore_slope(spline, xi) for xi in x])
    a = buffer.annulus
    inside = (x >= 0.0) & (x < a.taper_length_m)
    expected = np.where(inside, (a.chamber_small_diameter_m - a.chamber_large_diameter_m)
                        / (2.0 * a.taper_length_m), 0.0)
    assert np.max(np.abs(slope - expected)) < 1e-12


def test_the_spline_is_scipys_pchip_and_keeps_its_knots_monotone():
    rng = np.random.default_rng(7)
    for _ in range(20):
        count = int(rng.integers(4, 9))
        strokes = np.sort(rng.uniform(0.0, 0.2, count))
        diameters = np.sort(rng.uniform(0.08, 0.12, count))[::-1]
        diameters[1] = diameters[2]        # a flat stretch too
        profile = spline_profile(strokes, diameters)
        reference = PchipInterpolator(strokes, diameters / 2.0)
        x = np.linspace(strokes[0], strokes[-1], 3001)[:-1]
        radius = np.array([profile.radius_m(xi) for xi in x])
        assert np.max(np.abs(radius - reference(x))) < 1e-15
        slope = np.array([profile.slope(xi) for xi in x])
        assert np.max(np.abs(slope - reference.derivative()(x))) < 1e-10
        # Fritsch & Carlson: monotone data, monotone interpolant, within the knots' range
        assert np.all(np.diff(radius) <= 1e-16)
        assert radius.max() <= diameters[0] / 2 and radius.min() >= diameters[-1] / 2
        assert [profile.radius_m(s) for s in strokes[:-1]] == pytest.approx(diameters[:-1] / 2,
                                                                           abs=1e-16)
        assert profile.radius_m(strokes[-1] + 0.01) == diameters[-1] / 2
        assert profile.radius_m(strokes[0] - 0.01) == diameters[0] / 2


@pytest.mark.parametrize("path, v0", [(PAPER, 3.0), (PAPER, 5.0), (PHYSICAL_BUFFER_PATH, 3.0)])
def test_knots_on_the_linear_taper_reproduce_the_linear_landing(path, v0):
    buffer = load_buffer(path)
    linear = simulate(buffer, v0=v0, t_end=0.6).metrics
    spline = simulate(with_spline(buffer, *linear_knots(buffer, 6)), v0=v0, t_end=0.6).metrics
    # each model at its default tolerance; agreement within 1e-6 = DEFAULT_RTOL, which is
    # 10 PHYSICAL_RTOL: the physical model's located gas-pressure peak (on the dense output,
    # after root solves of its own tolerance) moves by ~2 PHYSICAL_RTOL with round-off alone
    rtol = DEFAULT_RTOL
    assert rtol == 10 * PHYSICAL_RTOL
    for name in KEY_METRICS:
        # the spool's few micrometres at 3 m/s lie at the solver's absolute tolerance of x_h
        atol = rtol * ATOL_SCALE[2] if name == "spool_stroke_max_m" else 0.0
        assert getattr(spline, name) == pytest.approx(getattr(linear, name), rel=rtol,
                                                      abs=atol), name
    assert spline.bottomed_out == linear.bottomed_out


def test_a_narrower_taper_damps_more():
    """Closing the gap sooner damps more over the stroke: the landing's energy is taken over
    a shorter stroke; the landing's bore is scipy's PCHIP through the knots at every step."""
    buffer = load_buffer()
    strokes, diameters = linear_knots(buffer)
    narrow = [diameters[0]] + [d - 0.3 * (d - diameters[-1]) for d in diameters[1:]]
    linear = simulate(buffer, v0=3.0, t_end=0.6)
    tighter = simulate(with_spline(buffer, strokes, narrow), v0=3.0, t_end=0.6)
    assert tighter.metrics.stroke_max_m < linear.metrics.stroke_max_m
    x = tighter.history["stroke_m"].to_numpy()
    reference = PchipInterpolator(strokes, narrow)(np.clip(x, 0.0, strokes[-1]))
    assert np.max(np.abs(tighter.history["annulus_bore_diameter_m"] - reference)) < 1e-15


def test_simulate_many_honours_the_spline():
    """The batched interface gives simulate's landing for a spline taper too."""
    buffer = load_buffer()
    strokes, diameters = linear_knots(buffer)
    spline = with_spline(buffer, strokes, [diameters[0]] + [0.08] * (len(diameters) - 1))
    cases = pd.DataFrame({"v0": [2.5, 4.0], "mass": [22000.0, 28000.0], "t_end": [0.6, 0.6]})
    table = simulate_many(spline, cases)
    for i, row in cases.iterrows():
        one = simulate(spline, v0=row.v0, mass=row.mass, t_end=row.t_end).metrics
        assert table.loc[i, "stroke_max_m"] == pytest.approx(one.stroke_max_m, rel=1e-6)
        assert table.loc[i, "overload_max_g"] == pytest.approx(one.overload_max_g, rel=1e-6)


def _with_annulus_lines(tmp_path, lines):
    """data/buffer.toml with ``lines`` added to its [annulus] section."""
    text = PAPER.read_text()
    text = re.sub(r"(\[annulus\]\n)", lambda m: m.group(1) + "".join(f"{line}\n" for line in lines),
                  text, count=1)
    path = tmp_path / "buffer.toml"
    path.write_text(text)
    return path


def _spline_lines(strokes, diameters, profile="spline"):
    lines = [f'taper_profile = {{ value = "{profile}", source = "assumed", why = "test" }}']
    if strokes is not None:
        lines.append(f"taper_knot_stroke_m = {{ value = {list(strokes)}, source = \"assumed\", "
                     "why = \"test\" }")
    if diameters is not None:
        lines.append(f"taper_knot_diameter_m = {{ value = {list(diameters)}, source = "
                     "\"assumed\", why = \"test\" }")
    return lines


def test_a_spline_file_loads_with_its_provenance(tmp_path):
    path = _with_annulus_lines(tmp_path, _spline_lines([0.0, 0.05, 0.1, 0.203],
                                                       [0.12, 0.1, 0.09, 0.08]))
    buffer = load_buffer(path)
    assert buffer.annulus.taper_knot_diameter_m == (0.12, 0.1, 0.09, 0.08)
    keys = {(r.section, r.key) for r in buffer.records}
    assert ("annulus", "taper_knot_stroke_m") in keys
    assert build_plant(buffer).bore_profile is not None
    assert build_plant(buffer, damper="fixed").bore_profile is None


@pytest.mark.parametrize("strokes, diameters, profile, message", [
    ([0.0, 0.05, 0.1, 0.2], [0.12, 0.1, 0.11, 0.08], "spline",
     r"taper_knot_diameter_m\[2\] = 0.11 m exceeds .* monotone"),
    ([0.0, 0.05, 0.1, 0.2], [0.13, 0.1, 0.09, 0.08], "spline",
     r"taper_knot_diameter_m\[0\] = 0.13 m lies outside"),
    ([0.0, 0.05, 0.1, 0.2], [0.12, 0.1, 0.09, 0.075], "spline",
     r"taper_knot_diameter_m\[3\] = 0.075 m lies outside"),
    ([0.0, 0.1, 0.1, 0.2], [0.12, 0.1, 0.09, 0.08], "spline",
     r"taper_knot_stroke_m\[2\] = 0.1 m does not exceed"),
    ([-0.01, 0.1, 0.15, 0.2], [0.12, 0.1, 0.09, 0.08], "spline",
     r"taper_knot_stroke_m\[0\] must be a number >= 0"),
    ([0.0, 0.1, 0.15, 0.3], [0.12, 0.1, 0.09, 0.08], "spline",
     r"taper_knot_stroke_m\[3\] = 0.3 m lies beyond \[cylinders\] stroke_end_m"),
    ([0.0, 0.1, 0.2], [0.12, 0.1, 0.09, 0.08], "spline", r"taper_knot_stroke_m has 3 knots"),
    ([0.0], [0.12], "spline", r"at least 2 knots"),
    (None, [0.12, 0.1], "spline", r"needs \[annulus\] taper_knot_stroke_m"),
    ([0.0, 0.2], [0.12, 0.08], "linear", r"taper_knot_stroke_m acts only with"),
    ([0.0, 0.2], [0.12, 0.08], "cubic", r"taper_profile must be one of 'linear', 'spline'"),
])
def test_a_bad_knot_list_is_refused_naming_key_and_file(tmp_path, strokes, diameters, profile,
                                                        message):
    path = _with_annulus_lines(tmp_path, _spline_lines(strokes, diameters, profile))
    with pytest.raises(ParameterError, match=message) as error:
        load_buffer(path)
    assert str(path) in str(error.value)


def test_with_values_refuses_a_non_monotone_spline():
    buffer = load_buffer()
    with pytest.raises(ParameterError, match="must not widen"):
        with_spline(buffer, (0.0, 0.1, 0.2, 0.203), (0.12, 0.09, 0.1, 0.08))


def test_a_spool_grazing_its_top_stop_lands_at_the_physical_default_tolerance():
    """A tight-gap spline taper (one that hpbuffer optimize-taper wrote) puts the spool on its
    top stop at 0.138 s and lifts it at zero relative speed at 0.191 s. Its free segment used to
    start on the stop's event at zero, where round-off found a crossing at once: more than 5000
    contact changes without time advancing. It lands now, with no bottoming out, and conserves
    energy to the physical model's 1e-6 of the landing energy."""
    buffer = load_buffer(PHYSICAL_BUFFER_PATH).with_values({
        ("annulus", "taper_profile"): "spline",
        ("annulus", "taper_knot_stroke_m"): [0.0, 0.06766666666666667, 0.13533333333333333,
                                             0.203],
        ("annulus", "taper_knot_diameter_m"): [0.119314806662851, 0.09111194818791486,
                                               0.08067512642106373, 0.08051853234450226]})
    result = simulate(buffer, v0=3.0)
    assert {"spool_hits_top", "spool_leaves_top", "max_stroke"} <= set(result.events)
    assert not result.bottomed_out
    assert result.metrics.energy_residual <= 1e-6
