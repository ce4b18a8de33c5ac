"""``hpbuffer optimize-taper``: the knot parametrisation keeps every candidate monotone and
within [d_6, d_7] by construction and holds the linear taper exactly; the search is
reproducible with a seed (in one process or a pool) and never ends worse than the linear taper,
each scored again independently; the written parameter file is what ``simulate --params``
reads, and a physical one goes through the report's cfd54 stage; bad specs are refused naming the entry and the file."""
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import lumped
from lumped import ParameterError, load_buffer, simulate
from lumped.datafile import DATA_DIR, PHYSICAL_BUFFER_PATH
from validation.cli import main
from validation.handlers.optimize_taper import population_mapper
from validation.report.build import STAGES
from validation.report.context import ReportContext
from validation.resolution import Resolution
from validation.studies.reproduction import Landings
from validation.studies.taper_design import (INFEASIBLE_SCORE_G, diameters_from_fractions,
                                             envelope_cases, evaluate_envelope,
                                             knot_strokes_m, linear_fractions, load_spec,
                                             population_size, search_taper, spline_buffer,
                                             stroke_limit_m)

PAPER = Path(lumped.DEFAULT_BUFFER_PATH)


def write_spec(tmp_path, params=PAPER, **sections):
    """A spec file: a tiny envelope of the paper model unless ``sections`` say otherwise."""
    spec = {
        "model": {"params": str(params), "t_end_s": 0.6},
        "envelope": {"v0_m_s": [2.5, 3.0], "mass_kg": [22000.0, 25000.0]},
        "constraints": {"stroke_margin_m": 0.005},
        "taper": {"knots": 4},
        "search": {"popsize": 1, "generations": 2, "seed": 3},
    }
    for section, entries in sections.items():
        spec.setdefault(section, {}).update(entries)
    text = ""
    for section, entries in spec.items():
        text += f"[{section}]\n" + "".join(f"{k} = {json.dumps(v)}\n" for k, v in entries.items())
    path = tmp_path / "spec.toml"
    path.write_text(text)
    return path


def test_every_fraction_vector_is_a_monotone_taper_within_the_bounds():
    buffer = load_buffer()
    a = buffer.annulus
    rng = np.random.default_rng(0)
    for fractions in [*rng.uniform(0, 1, (200, 6)), np.zeros(6), np.ones(6)]:
        d = diameters_from_fractions(buffer, fractions)
        assert np.all(np.diff(d) <= 0.0)
        assert np.all((d >= a.chamber_small_diameter_m) & (d <= a.chamber_large_diameter_m))
        spline_buffer(buffer, d)   # accepted by the parameter checks


@pytest.mark.parametrize("knots", [4, 5, 8])
def test_the_linear_fractions_are_the_linear_taper(knots):
    buffer = load_buffer()
    a = buffer.annulus
    expected = np.linspace(a.chamber_large_diameter_m, a.chamber_small_diameter_m, knots)
    d = diameters_from_fractions(buffer, linear_fractions(knots))
    assert np.max(np.abs(d - expected)) < 1e-16
    assert knot_strokes_m(buffer, knots)[-1] == a.taper_length_m


def _search(path, jobs=1):
    spec = load_spec(path)
    buffer = load_buffer(spec.params_path)
    with population_mapper(jobs, _NoBar()) as mapper:
        return spec, buffer, search_taper(buffer, spec, mapper=mapper)


class _NoBar:
    def update(self):
        pass


def test_the_search_is_reproducible_and_never_worse_than_the_linear_taper(tmp_path):
    path = write_spec(tmp_path)
    spec, buffer, first = _search(path)
    _, _, again = _search(path)
    _, _, pooled = _search(path, jobs=2)
    assert first.diameters_m == again.diameters_m == pooled.diameters_m
    assert first.score == again.score == pooled.score
    assert first.evaluations == population_size(spec) * (spec.generations + 1)
    assert first.score <= first.linear_score
    # both scored again, independently of the search: the linear taper as the paper's model
    # (no spline), the optimised one from its knots
    cases = envelope_cases(spec, buffer)
    limit = stroke_limit_m(buffer, spec)
    linear = evaluate_envelope(buffer, cases, limit)
    optimised = evaluate_envelope(spline_buffer(buffer, first.diameters_m), cases, limit)
    assert optimised.score <= linear.score
    assert linear.score == pytest.approx(first.linear_score, rel=1e-9)
    assert linear.feasible   # this envelope's linear taper meets the constraints: the score
    assert linear.score == pytest.approx(linear.landings["overload_max_g"].max())  # is in g


def test_an_infeasible_taper_scores_its_violation():
    """A taper that lets the landing bottom out scores above every feasible one, by the stroke
    it lacks."""
    buffer = load_buffer()
    wide = spline_buffer(buffer, [buffer.annulus.chamber_large_diameter_m] * 4)
    cases = pd.DataFrame({"v0": [5.0], "mass": [30000.0], "t_end": [0.6]})
    outcome = evaluate_envelope(wide, cases, buffer.cylinders.stroke_end_m - 0.005)
    assert bool(outcome.landings["bottomed_out"].iloc[0])
    assert not outcome.feasible and outcome.violation_m > 0.005
    assert outcome.score == pytest.approx(INFEASIBLE_SCORE_G + 1e3 * outcome.violation_m)


def test_the_command_writes_a_parameter_file_that_simulate_reads(tmp_path, capsys):
    out = tmp_path / "taper"
    assert main(["optimize-taper", "--spec", str(write_spec(tmp_path)), "--out", str(out),
                 "--no-progress"]) == 0
    printed = capsys.readouterr().out
    assert "optimised: worst overload" in printed and "linear: worst overload" in printed
    for name in ("taper.toml", "comparison.csv", "summary.csv", "knots.csv", "bore.csv",
                 "search.csv", "summary.json"):
        assert (out / name).is_file(), name
    assert (out / "taper.png").stat().st_size > 10000
    optimised = load_buffer(out / "taper.toml")
    knots = pd.read_csv(out / "knots.csv")
    assert optimised.annulus.taper_profile == "spline"
    assert optimised.annulus.taper_knot_diameter_m == pytest.approx(
        knots["optimised_diameter_m"].tolist(), rel=1e-15)
    records = {r.key: r for r in optimised.records if r.section == "annulus"}
    for key in ("taper_profile", "taper_knot_stroke_m", "taper_knot_diameter_m"):
        assert records[key].source and records[key].note, key
    assert "optimize-taper --spec" in records["taper_knot_diameter_m"].note
    # every other entry as in the source file
    rest = {(r.section, r.key): r.value for r in load_buffer(PAPER).records}
    assert all(rest[(r.section, r.key)] == r.value for r in optimised.records
               if not r.key.startswith("taper_"))
    # the table's landings are simulate's on the written file
    table = pd.read_csv(out / "comparison.csv")
    row = table.iloc[0]
    one = simulate(optimised, v0=row.v0_m_s, mass=row.mass_kg, t_end=0.6).metrics
    assert row.optimised_overload_max_g == pytest.approx(one.overload_max_g, rel=1e-9)
    summary = pd.read_csv(out / "summary.csv").set_index("taper")
    assert summary.loc["optimised", "score"] <= summary.loc["linear", "score"]
    assert main(["simulate", "--params", str(out / "taper.toml"), "--v0", "3",
                 "--t-end", "0.6", "--json"]) == 0


@pytest.mark.slow
def test_the_physical_model_runs_on_a_tiny_envelope(tmp_path):
    path = write_spec(tmp_path, params=PHYSICAL_BUFFER_PATH,
                      envelope={"v0_m_s": [3.0, 3.0], "mass_kg": [22000.0, 25000.0]},
                      search={"generations": 1}, model={"t_end_s": 0.8, "rtol": 1e-6})
    out = tmp_path / "taper"
    code = main(["optimize-taper", "--spec", str(path), "--out", str(out), "--no-progress"])
    summary = pd.read_csv(out / "summary.csv").set_index("taper")
    assert code == (0 if summary.loc["optimised", "feasible"] else 1)
    assert summary.loc["optimised", "score"] <= summary.loc["linear", "score"]
    optimised = load_buffer(out / "taper.toml")
    assert not optimised.is_paper_model
    # the report's cfd54 stage, which refused a physical file (the paper's laminar factors),
    # checks the written taper's own maximum compression
    ctx = ReportContext(optimised, Resolution.quick(), tmp_path,
                        landings=Landings(simulate(optimised), None, None, None))
    stage = next(s for s in STAGES if s.key == "cfd54")
    checks = {c.name: c for c in stage.checks(stage.study(ctx))}
    assert checks["cfd54.max_compression_hydrostatic"].passed
    assert checks["cfd54.max_compression_cfd_vs_lumped"].passed
    assert not any(name.startswith("calibration_") for name in checks)


def test_the_default_spec_loads():
    spec = load_spec(DATA_DIR / "taper_spec.toml")
    assert spec.params_path == PHYSICAL_BUFFER_PATH.resolve()
    assert spec.knots >= 4 and spec.v0_range_m_s == (2.0, 5.0)
    assert len(envelope_cases(spec, load_buffer(spec.params_path))) == 5


@pytest.mark.parametrize("sections, message", [
    ({"envelope": {"v0_m_s": [-1.0, 5.0]}}, r"\[envelope\] v0_m_s must be a number > 0"),
    ({"envelope": {"v0_m_s": [5.0, 2.0]}}, r"\[envelope\] v0_m_s must be \[low, high\] with"),
    ({"envelope": {"mass_kg": [20000.0]}}, r"\[envelope\] mass_kg must be \[low, high\]"),
    ({"envelope": {"points": "random"}}, r"\[envelope\] points must be one of"),
    ({"envelope": {"spread": 1}}, r"unknown entry \[envelope\] spread"),
    ({"taper": {"knots": 3}}, r"\[taper\] knots must be a whole number >= 4"),
    ({"search": {"seed": -2}}, r"\[search\] seed must be a whole number >= 0"),
    ({"constraints": {"stroke_margin_m": -0.01}}, r"\[constraints\] stroke_margin_m must be"),
    ({"model": {"t_end_s": 0}}, r"\[model\] t_end_s must be a number > 0"),
    ({"model": {"rtol": 0.5}}, r"\[model\] rtol must be within \[1e-10, 0.01\]"),
    ({"optimizer": {"x": 1}}, r"unknown section \[optimizer\]"),
])
def test_a_bad_spec_is_refused_naming_the_entry_and_file(tmp_path, sections, message):
    path = write_spec(tmp_path, **sections)
    with pytest.raises(ParameterError, match=message) as error:
        load_spec(path)
    assert str(path) in str(error.value)


@pytest.mark.parametrize("sections, message", [
    ({"envelope": {"mass_kg": [3000.0, 25000.0]}}, r"\[envelope\] mass_kg starts at 3000 kg, "
                                                   r"not above"),
    ({"constraints": {"stroke_margin_m": 0.3}}, r"stroke_margin_m = 0.3 m leaves no stroke"),
])
def test_an_envelope_the_buffer_cannot_land_is_refused(tmp_path, sections, message):
    path = write_spec(tmp_path, **sections)
    spec = load_spec(path)
    with pytest.raises(ParameterError, match=message):
        envelope_cases(spec, load_buffer(spec.params_path))


def test_the_command_refuses_a_bad_spec_before_searching(tmp_path, capsys):
    path = write_spec(tmp_path, taper={"knots": 2})
    assert main(["optimize-taper", "--spec", str(path), "--out", str(tmp_path / "o")]) == 2
    assert "[taper] knots" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_a_spline_parameter_file_is_refused_as_the_start(tmp_path):
    spline = spline_buffer(load_buffer(), [0.12, 0.1, 0.09, 0.08])
    text = PAPER.read_text()
    source = tmp_path / "spline.toml"
    source.write_text(text.replace("[annulus]\n", "[annulus]\n" + "".join(
        f"{key} = {{ value = {json.dumps(list(value) if isinstance(value, tuple) else value)}, "
        f"source = \"assumed\", why = \"test\" }}\n" for key, value in (
            ("taper_profile", spline.annulus.taper_profile),
            ("taper_knot_stroke_m", spline.annulus.taper_knot_stroke_m),
            ("taper_knot_diameter_m", spline.annulus.taper_knot_diameter_m))), 1))
    path = write_spec(tmp_path, params=source)
    assert main(["optimize-taper", "--spec", str(path), "--out", str(tmp_path / "o")]) == 2
