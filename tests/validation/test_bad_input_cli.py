"""Bad input and unsafe output: one clear error naming the option, file or step, and earlier
results (or a user's own files) left intact. Physics references where a number is checked:
the static stroke of eq. 8 at the weight's pressure, and the weight against the gas preload."""
import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import lumped
from flow2d.errors import MeshError
from lumped import GeometryError, ParameterError
from lumped.calibration import load_calibration
from lumped.events import PEAK_MIN_SPACING_S
from validation.cli import main
from validation.io.outputs import OUTPUT_MARKER, STAGING_MARKER, OutputError, staged_directory

ROOT = Path(__file__).resolve().parents[2]
BUFFER_TOML = ROOT / "data" / "buffer.toml"


def _one_error_line(capsys, *needles):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    for needle in needles:
        assert needle in err[0], err[0]
    return err[0]


def _edited(tmp_path, old, new, name="buffer.toml"):
    text = BUFFER_TOML.read_text()
    assert old in text
    path = tmp_path / name
    path.write_text(text.replace(old, new, 1))
    return path


# --- output folders --------------------------------------------------------------------------

def test_out_never_replaces_a_folder_that_hpbuffer_did_not_write(tmp_path, capsys):
    folder = tmp_path / "thesis"
    folder.mkdir()
    (folder / "chapter1.txt").write_text("mine")
    assert main(["simulate", "--out", str(folder)]) == 2
    _one_error_line(capsys, str(folder), OUTPUT_MARKER)
    assert (folder / "chapter1.txt").read_text() == "mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["thesis"]  # no stray temp folder


def test_out_refuses_a_file_and_keeps_it(tmp_path, capsys):
    target = tmp_path / "notes.txt"
    target.write_text("mine")
    assert main(["simulate", "--out", str(target)]) == 2
    _one_error_line(capsys, "notes.txt", "not a folder")
    assert target.read_text() == "mine"


def test_out_replaces_its_own_earlier_output_and_marks_it(tmp_path):
    out = tmp_path / "run"
    with staged_directory(out) as tmp:
        (tmp / "a.csv").write_text("1")
    assert (out / OUTPUT_MARKER).is_file()
    with staged_directory(out) as tmp:
        (tmp / "b.csv").write_text("2")
    assert sorted(p.name for p in out.iterdir()) == sorted([OUTPUT_MARKER, "b.csv"])
    with pytest.raises(RuntimeError):  # a failing run leaves the earlier result intact
        with staged_directory(out) as tmp:
            (tmp / "c.csv").write_text("3")
            raise RuntimeError("solver diverged")
    assert sorted(p.name for p in out.iterdir()) == sorted([OUTPUT_MARKER, "b.csv"])


def test_out_in_an_unwritable_place_names_the_path():
    with pytest.raises(OutputError, match="/proc/hpbuffer_test: cannot write there"):
        with staged_directory("/proc/hpbuffer_test"):
            pass


# --- killed runs ------------------------------------------------------------------------------

def _dead_pid() -> int:
    probe = subprocess.Popen([sys.executable, "-c", "pass"])
    probe.wait()
    return probe.pid


def test_a_folder_staged_by_a_dead_run_is_removed_by_the_next_run(tmp_path):
    """A run killed with SIGKILL leaves its staging folder (named with its pid, holding the
    staging marker with this host and that pid); the next run with that --out removes it.
    Kept: a live run's folder, another host's, and a user's folders that only look alike."""
    out = tmp_path / "run"
    host, dead_pid = socket.gethostname(), _dead_pid()
    folders = {
        "dead": (f".run.{dead_pid}.abcd_123", f"{host} {dead_pid}"),
        "live": (f".run.{os.getpid()}.zyxw_987", f"{host} {os.getpid()}"),
        "other host": (f".run.{dead_pid}.qwer_456", f"elsewhere.example {dead_pid}"),
        "user, no marker": (f".run.{dead_pid}.archived", None),
        "user, capitals": (f".run.{dead_pid}.ARCHIVED", f"{host} {dead_pid}"),
        "no pid": (".run.99999999999999999999.abcdefgh", f"{host} 99999999999999999999"),
    }
    for name, owner in folders.values():
        (tmp_path / name).mkdir()
        (tmp_path / name / "history.csv").write_text("1")
        if owner is not None:
            (tmp_path / name / STAGING_MARKER).write_text(owner + "\n")
    with staged_directory(out) as tmp:
        assert (tmp / STAGING_MARKER).read_text().split() == [host, str(os.getpid())]
        (tmp / "a.csv").write_text("1")
    assert not (tmp_path / folders["dead"][0]).exists()
    for key in folders.keys() - {"dead"}:
        assert (tmp_path / folders[key][0] / "history.csv").is_file(), key
    assert (out / "a.csv").is_file() and not (out / STAGING_MARKER).exists()


def test_sigterm_during_a_run_leaves_the_earlier_result_and_no_staging_folder(tmp_path):
    """SIGTERM (a scheduler's timeout) unwinds like Ctrl-C: exit status 143, the earlier
    result intact, no hidden folder left beside it."""
    out = tmp_path / "run"
    with staged_directory(out) as tmp:
        (tmp / "old.csv").write_text("earlier result")
    script = ("import os, signal, sys, time\n"
              "from validation.cli import termination_as_exit\n"
              "from validation.io.outputs import staged_directory\n"
              "with termination_as_exit():\n"
              f"    with staged_directory({str(out)!r}) as tmp:\n"
              "        (tmp / 'new.csv').write_text('partial')\n"
              "        os.kill(os.getpid(), signal.SIGTERM)\n"
              "        time.sleep(30)\n")
    done = subprocess.run([sys.executable, "-c", script], timeout=60)
    assert done.returncode == 128 + signal.SIGTERM
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]
    assert (out / "old.csv").read_text() == "earlier result"
    assert not (out / "new.csv").exists()


@pytest.mark.parametrize("args, needle", [
    (["orifice", "--radius", "1e-3", "--length", "1e-3", "--flow-rate", "1e-9", "--vtk",
      "fields.xyz"], "--vtk"),
    (["orifice", "--radius", "1e-3", "--length", "1e-3", "--flow-rate", "1e-9", "--plot",
      "{tmp}"], "--plot"),
    (["orifice", "--radius", "1e-3", "--length", "1e-3", "--flow-rate", "1e-9", "--vtk",
      "{tmp}/missing/fields.vtu"], "does not exist"),
    (["geometry", "--passage", "annulus", "--out", "annulus.xyz"], "--out"),
    (["geometry", "--passage", "annulus", "--out", "{tmp}/a.stl", "--flow-rate", "1e-3"],
     "--flow-rate does not apply to --passage"),
    (["geometry", "--passage", "annulus", "--out", "{tmp}/a.stl", "--scale", "1e-3", "--vtk",
      "{tmp}/f.vtu"], "--scale, --vtk do not apply to --passage"),
    (["geometry", "--from-stl", "{tmp}/a.stl", "--flow-rate", "1e-3", "--out", "{tmp}/b.stl"],
     "--out does not apply to --from-stl"),
    (["sweep", "--count", "2", "--out", "{tmp}"], "is a folder"),
    (["sweep", "--count", "2", "--jobs", "0", "--out", "{tmp}/s.csv"], "--jobs"),
    (["sweep", "--count", "2", "--v0-range", "1", "inf", "--out", "{tmp}/s.csv"], "--v0-range"),
    (["sweep", "--count", "2", "--seed", "-1", "--out", "{tmp}/s.csv"], "--seed"),
    (["sweep", "--count", "2", "--scheduler", "remote:8786", "--out", "{tmp}/s.csv"],
     "--scheduler must be 'local' or tcp://HOST:PORT"),
    (["sweep", "--count", "2", "--batch-size", "0", "--out", "{tmp}/s.csv"], "--batch-size"),
    (["envelope", "--spec", "data/envelope_example.toml", "--samples", "1", "--out",
      "{tmp}/e"], "--samples must be at least 2"),
    (["envelope", "--spec", "data/envelope_example.toml", "--samples", "4", "--jobs", "0",
      "--out", "{tmp}/e"], "--jobs"),
    (["envelope", "--spec", "data/envelope_example.toml", "--samples", "4", "--scheduler",
      "tcp://x", "--out", "{tmp}/e"], "--scheduler"),
    (["envelope", "--spec", "{tmp}/missing.toml", "--samples", "4", "--out", "{tmp}/e"],
     "envelope spec not found"),
])
def test_output_paths_and_options_are_checked_before_any_work(args, needle, tmp_path, capsys):
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    assert main(args) == 2
    _one_error_line(capsys, needle)


# --- landings ---------------------------------------------------------------------------------

def test_t_end_before_the_maximum_stroke_is_refused():
    buffer = lumped.load_buffer()
    for method in ("LSODA", "RK4"):
        with pytest.raises(ParameterError, match="t_end = 0.01 s ends before the maximum stroke"):
            lumped.simulate(buffer, t_end=0.01, method=method)
    with pytest.raises(ParameterError, match="t_end"):
        lumped.simulate(buffer, t_end=4e-4, method="RK4")  # shorter than one RK4 step


def test_static_metrics_are_the_exact_rest_state_or_flagged_nan(capsys):
    """At rest every chamber carries the weight at the gas pressure, p = W / A_eff, and eq. 8
    gives x = l_a0 (1 - (P0 / p)^(1/n)); a landing cut before it settles has NaN static values
    with settled = False, and the command says so."""
    buffer = lumped.load_buffer()
    v, g = buffer.vehicle, buffer.gas
    weight = (v.vehicle_mass_kg + v.inner_cylinder_mass_kg + v.spool_mass_kg) * v.gravity_m_s2
    p_rest = weight / buffer.cylinders.effective_area_m2
    x_rest = g.column_length_m * (1 - (g.initial_pressure_Pa / p_rest) ** (1 / g.polytropic_index))
    full = lumped.simulate(buffer).metrics
    assert full.settled is True
    assert full.stroke_static_m == pytest.approx(x_rest, rel=1e-5)
    assert full.force_static_N == pytest.approx(weight, rel=1e-4)
    cut = lumped.simulate(buffer, t_end=0.3).metrics
    assert cut.settled is False
    assert all(math.isnan(getattr(cut, k)) for k in ("stroke_static_m", "force_static_N",
                                                     "p_static_Pa"))
    assert main(["simulate", "--t-end", "0.3", "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["metrics"]["stroke_static_m"] is None
    assert "not settled" in captured.err and "--t-end" in captured.err


def test_weight_below_the_gas_preload_is_refused(tmp_path):
    """P0 A_eff = 2 MPa x 0.01916 m^2 = 38.3 kN: a lighter vehicle would not compress at rest."""
    buffer = lumped.load_buffer()
    preload = buffer.gas.initial_pressure_Pa * buffer.cylinders.effective_area_m2
    light = preload / buffer.vehicle.gravity_m_s2 - 100.0   # weight with m_n, m_h still below
    with pytest.raises(ParameterError, match="mass.*initial_pressure_Pa"):
        lumped.simulate(buffer, mass=light)
    lumped.simulate(buffer, mass=light + 200.0)          # just above: a valid landing
    path = _edited(tmp_path, "initial_pressure_Pa = { value = 2.0e6,",
                   "initial_pressure_Pa = { value = 2.0e12,")
    with pytest.raises(ParameterError, match=str(path)):
        lumped.simulate(lumped.load_buffer(path))


@pytest.mark.parametrize("rtol", [1e-20, 1e-11, 0.5, 10.0])
def test_rtol_outside_its_useful_range_is_refused(rtol):
    with pytest.raises(ParameterError, match="rtol must lie in"):
        lumped.simulate(lumped.load_buffer(), rtol=rtol)


def test_compare_paper_refuses_the_options_of_one_landing(capsys):
    assert main(["simulate", "--compare-paper", "--v0", "-5", "--mass", "3e4"]) == 2
    _one_error_line(capsys, "--compare-paper", "--v0", "--mass")


# --- parameter and calibration files -------------------------------------------------------------

@pytest.mark.parametrize("old, new, needle", [
    ("inner_cylinder_bore_m = { value = 0.15,", "inner_cylinder_bore_m = { value = 0.25,",
     "inner_cylinder_bore_m"),
    ("chamber_large_diameter_m = { value = 0.12,", "chamber_large_diameter_m = { value = 0.5,",
     "chamber_large_diameter_m"),
    ("count = { value = 12,", "count = { value = 100000,", "[inner_holes]"),
    ("polytropic_index = { value = 1.35,", "polytropic_index = { value = 0.1,",
     "polytropic_index"),
    ("polytropic_index = { value = 1.35,", "polytropic_index = { value = 1.8,",
     "polytropic_index"),
])
def test_impossible_buffers_name_the_key_and_the_file(tmp_path, old, new, needle):
    path = _edited(tmp_path, old, new)
    with pytest.raises((GeometryError, ParameterError)) as error:
        lumped.load_buffer(path)
    assert needle in str(error.value) and str(path) in str(error.value)


def test_unreadable_parameter_files_are_one_error(tmp_path, capsys):
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe")
    for path in (binary, tmp_path):
        assert main(["simulate", "--params", str(path)]) == 2
        _one_error_line(capsys, str(path), "cannot be read")


def test_a_calibration_file_must_be_one(tmp_path):
    with pytest.raises(ParameterError, match="unknown section"):
        load_calibration(BUFFER_TOML)
    other = tmp_path / "c.toml"
    other.write_text("[resistance]\ninner_holes = -1\n")
    with pytest.raises(ParameterError, match=r"unknown section \[resistance\]"):
        load_calibration(other)
    other.write_text("[provenance]\ncommand = 'x'\n")
    with pytest.raises(ParameterError, match="no \\[passages.<name>\\], \\[inertial\\]"):
        load_calibration(other)


def test_fit_that_misses_the_paper_writes_nothing(tmp_path, monkeypatch, capsys):
    from lumped import fit as fit_module
    from validation.handlers import fit as fit_command
    params = tmp_path / "buffer.toml"
    shutil.copy(BUFFER_TOML, params)
    before = params.read_text()
    derived, good = fit_module.derive_and_fit(lumped.load_buffer(params))
    bad = fit_module.FitResult(good.buffer, good.values, dict(good.residuals), good.cost,
                               good.evaluations, good.message,
                               on_bound=("[inner_holes] diameter_m",))
    assert good.acceptable and not bad.acceptable
    monkeypatch.setattr(fit_command, "derive_and_fit", lambda buffer, **options: (derived, bad))
    assert main(["fit", "--params", str(params), "--write"]) == 1
    err = capsys.readouterr().err
    assert "ends on its bound" in err and "nothing written" in err
    assert params.read_text() == before
    assert not (tmp_path / "buffer_fit.json").exists()


# --- flow2d and regression ---------------------------------------------------------------------

def test_a_mesh_too_large_to_solve_is_refused_before_it_is_built():
    from flow2d.cases import orifice_case
    with pytest.raises(MeshError, match="cells, more than"):
        orifice_case(radius_m=0.8e-3, length_m=100.0, flow_rate_m3_s=1e-5, viscosity_Pa_s=0.031,
                     density_kg_m3=890.0)


ORIFICE = ["orifice", "--radius", "5e-4", "--length", "1e-3", "--flow-rate", "1e-9"]


@pytest.mark.parametrize("args, cells_needle", [
    (ORIFICE + ["--refine", "99"], "12,738,103,345,051,632 cells across its radius"),
    (ORIFICE + ["--refine", "9"], "= 1,382,277 cells, more than 1,000,000"),
    (ORIFICE + ["--refine", "4000"], "more than 1e308 cells across one radius"),
    (["cfd", "--passage", "inner_holes", "--time", "0.133", "--refine", "99", "--out",
      "{tmp}/cfd"], "12,738,103,345,051,632 cells across its radius"),
    (["cfd", "--passage", "annulus", "--time", "0.133", "--refine", "12", "--out",
      "{tmp}/cfd"], "cells, more than 1,000,000"),
    (["cfd", "--passage", "flow_hole", "--window", "0.1329", "0.1330", "--transient",
      "--refine", "60", "--out", "{tmp}/cfd"], "cells, more than 1,000,000"),
])
def test_refine_beyond_the_cell_limit_is_one_error_before_any_mesh(args, cells_needle, tmp_path,
                                                                    capsys):
    """--refine is turned into a cell count and refused (exit 2, one line naming --refine and
    the count) before any mesh array is allocated: --refine 99 once ended in a numpy
    ArrayMemoryError of 90.5 PiB."""
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    level = args[args.index("--refine") + 1]
    assert main(args) == 2
    _one_error_line(capsys, f"--refine {level}:", cells_needle, "choose a lower --refine")
    assert not (tmp_path / "cfd").exists()


@pytest.mark.parametrize("passage", ["annulus", "damping_valve"])
def test_refine_is_refused_where_the_transient_mesh_ignores_it(passage, tmp_path, capsys):
    args = ["cfd", "--passage", passage, "--window", "0.1329", "0.1330", "--transient",
            "--refine", "2", "--out", str(tmp_path / "cfd")]
    assert main(args) == 2
    _one_error_line(capsys, "--refine does not apply to --passage")


def test_cells_across_beyond_the_cell_limit_is_one_error(tmp_path, capsys):
    """geometry --from-stl has no --refine; its --cells-across is counted the same way."""
    surface = tmp_path / "hole.stl"
    assert main(["geometry", "--passage", "one_way_valve", "--out", str(surface)]) == 0
    capsys.readouterr()
    assert main(["geometry", "--from-stl", str(surface), "--flow-rate", "1e-9",
                 "--cells-across", "100000"]) == 2
    _one_error_line(capsys, "--cells-across 100000:", "cells, more than 1,000,000")


def test_corrupt_regression_reference_is_named(tmp_path):
    from validation.io import regression_store as regression
    (tmp_path / "lumped_landings.json").write_text("{not json")
    with pytest.raises(ParameterError, match="lumped_landings.json: not a regression reference"):
        regression.load("lumped_landings", tmp_path)
    good = json.loads((ROOT / "data" / "regression" / "lumped_landings.json").read_text())
    key = next(iter(good["quantities"]))
    good["quantities"][key]["tolerance"] = float("inf")
    (tmp_path / "lumped_landings.json").write_text(json.dumps(good))
    with pytest.raises(ParameterError, match="finite positive 'tolerance'"):
        regression.load("lumped_landings", tmp_path)


def test_consistency_says_never_where_a_passage_never_turns_laminar():
    from validation.studies.consistency import laminar_validity
    five = laminar_validity(lumped.simulate(lumped.load_buffer(), v0=5.0))
    assert five["inner_holes"]["laminar_after_stroke_m"] is None
    assert all(v is None or math.isfinite(v) for row in five.values() for v in row.values())


def test_a_calibration_made_for_other_parameters_is_said(tmp_path, capsys):
    calibration = ROOT / "data" / "calibration.toml"
    assert main(["simulate", "--calibration", str(calibration), "--json"]) == 0
    assert "WARNING" not in capsys.readouterr().err       # made for data/buffer.toml itself
    other = _edited(tmp_path, "spool_mass_kg = { value = 10.0,", "spool_mass_kg = { value = 11.0,")
    assert main(["simulate", "--params", str(other), "--calibration", str(calibration),
                 "--json"]) == 0
    err = capsys.readouterr().err
    assert "calibrated on another parameter file" in err and str(other) in err


def test_isothermal_gas_is_accepted_with_its_log_energy():
    """n = 1: -integral P dV = P0 V0 ln(V0/V), the limit of the polytropic form as n -> 1."""
    from lumped.gas import polytropic_energy
    assert polytropic_energy(2e6, 1e-3, 0.4e-3, 1.0) == pytest.approx(2e6 * 1e-3 * math.log(2.5),
                                                                     rel=1e-12)
    assert polytropic_energy(2e6, 1e-3, 0.4e-3, 1.0 + 1e-7) == pytest.approx(
        polytropic_energy(2e6, 1e-3, 0.4e-3, 1.0), rel=1e-6)
    buffer = lumped.load_buffer().with_values({("gas", "polytropic_index"): 1.0})
    assert lumped.simulate(buffer).metrics.energy_residual < 1e-4


def test_located_peaks_never_sit_next_to_a_row():
    """Each located peak keeps PEAK_MIN_SPACING_S from every other row (no near-duplicate
    instants for np.gradient or the CFD windows): the rows that a run without located peaks
    lacks are each that far from all the others."""
    buffer = lumped.load_buffer()
    for damper in ("variable", "fixed"):
        with_peaks = lumped.simulate(buffer, damper=damper).history["time_s"].to_numpy()
        steps = lumped.simulate(buffer, damper=damper,
                                locate_peaks=False).history["time_s"].to_numpy()
        added = np.setdiff1d(with_peaks, steps)
        assert 1 <= len(added) == len(with_peaks) - len(steps), damper
        for t in added:
            others = with_peaks[with_peaks != t]
            assert np.min(np.abs(others - t)) >= PEAK_MIN_SPACING_S, (damper, t)


def test_an_earlier_versions_output_is_replaced_but_an_input_inside_is_kept(tmp_path, capsys):
    old_report = tmp_path / "report"
    old_report.mkdir()
    for name in ("index.html", "summary.json"):
        (old_report / name).write_text("{}")
    with staged_directory(old_report) as tmp:
        (tmp / "new.csv").write_text("1")
    assert (old_report / "new.csv").is_file() and not (old_report / "index.html").exists()
    calibration = old_report / "mine.toml"
    shutil.copy(ROOT / "data" / "calibration.toml", calibration)
    assert main(["simulate", "--out", str(old_report), "--calibration", str(calibration)]) == 2
    _one_error_line(capsys, "holds the input")
    assert calibration.is_file()


def test_an_interrupted_swap_restores_the_earlier_result(tmp_path):
    out = tmp_path / "run"
    stranded = tmp_path / ".run.old"        # the swap stopped after its first rename
    stranded.mkdir()
    (stranded / OUTPUT_MARKER).write_text("")
    (stranded / "result.csv").write_text("earlier")
    with pytest.raises(RuntimeError):        # the next run restores it first, even if it fails
        with staged_directory(out):
            raise RuntimeError("this run fails")
    assert (out / "result.csv").read_text() == "earlier" and not stranded.exists()
    with staged_directory(out) as tmp:
        (tmp / "result.csv").write_text("new")
    assert (out / "result.csv").read_text() == "new"


def test_a_sweep_keeps_its_landings_when_some_fail(tmp_path, capsys):
    import pandas as pd
    out = tmp_path / "s.csv"
    assert main(["sweep", "--count", "12", "--jobs", "1", "--no-progress", "--t-end", "0.12",
                 "--out", str(out)]) == 1
    table = pd.read_csv(out, keep_default_na=False)
    failed = table["error"] != ""
    assert len(table) == 12 and 0 < failed.sum() < 12
    assert table.loc[failed, "error"].str.contains("t_end = 0.12 s").all()
    assert "landings failed" in capsys.readouterr().err
    assert main(["sweep", "--count", "2", "--mass-range", "3000", "20000",
                 "--out", str(out)]) == 2
    _one_error_line(capsys, "--mass-range", "gas preload")


def test_sigterm_stops_a_parallel_sweep_at_once(tmp_path):
    """SIGTERM to `hpbuffer sweep --jobs 2`: exit 143 within seconds, no workers left, no CSV
    (the executor alone would first finish the landings it had handed out)."""
    out = tmp_path / "s.csv"
    process = subprocess.Popen([sys.executable, "-m", "validation.cli", "sweep", "--count",
                                "4000", "--jobs", "2", "--no-progress", "--out", str(out)],
                               cwd=ROOT, stderr=subprocess.DEVNULL)
    time.sleep(3.0)
    process.send_signal(signal.SIGTERM)
    assert process.wait(timeout=10) == 128 + signal.SIGTERM
    assert not out.exists()


def test_a_closed_pipe_does_not_lose_the_output_folder(tmp_path):
    """`hpbuffer simulate --out DIR | head -1`: the reader leaves after one line; the run still
    writes DIR and ends without a traceback."""
    import subprocess
    import sys
    out = tmp_path / "landing"
    process = subprocess.Popen([sys.executable, "-m", "validation.cli", "simulate", "--out",
                                str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               cwd=ROOT)
    process.stdout.readline()
    process.stdout.close()                   # the reader is gone
    err = process.stderr.read().decode()
    assert process.wait(timeout=120) == 0, err
    assert "Traceback" not in err
    assert (out / "metrics.json").is_file() and (out / "history.csv").is_file()


def test_a_stalled_orifice_solve_names_its_reynolds_number(capsys):
    """Q = 1 m^3/s through a 1 mm hole: Re = rho (Q / pi a^2) 2a / mu = 1.83e7, far beyond the
    laminar solve."""
    assert main(["orifice", "--radius", "1e-3", "--length", "1e-3", "--flow-rate", "1"]) == 2
    line = _one_error_line(capsys, "Re = rho V 2a / mu")
    assert "1.83e+07" in line
