"""``hpbuffer envelope``: its files, a physical sanity check of its statistics and indices, the
same landings in process and on a LocalCluster of 2 workers, one clear error per bad spec, and
an earlier result kept when a run is stopped."""
import json
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import lumped
from lumped.errors import ParameterError
from lumped.plant import min_landing_mass_kg
from validation.cli import main
from validation.envelope.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "data" / "envelope_example.toml"

SPEED = """
[inputs.landing_speed]
distribution = "uniform"
low = 2.0
high = 4.0
unit = "m/s"
"""
VALVE = """
[inputs.one_way_valve_diameter_deviation]
distribution = "uniform"
low = -1.0
high = 1.0
unit = "mm"
"""
MASS = """
[inputs.mass]
distribution = "truncnormal"
mean = 25.0
std = 2.0
low = 21.0
high = 29.0
unit = "t"
"""


def _spec(tmp_path, text, name="spec.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def sanity(tmp_path_factory):
    """Landing speed uniform on 2-4 m/s and the one-way valve's diameter +- 1 mm, 32 base
    samples (128 landings), in process."""
    tmp = tmp_path_factory.mktemp("sanity")
    out = tmp / "out"
    assert main(["envelope", "--spec", str(_spec(tmp, SPEED + VALVE)), "--samples", "32",
                 "--jobs", "1", "--no-progress", "--out", str(out)]) == 0
    return out, json.loads((out / "summary.json").read_text())


def test_the_envelope_writes_its_files(sanity):
    out, summary = sanity
    assert {p.name for p in out.iterdir()} >= {"landings.csv", "summary.json", "sobol.csv",
                                                "histograms.png", ".hpbuffer-output"}
    landings = pd.read_csv(out / "landings.csv", keep_default_na=False)
    assert len(landings) == 32 * 4 == summary["landings"]
    assert summary["monte_carlo_landings"] == 64 and summary["failed_landings"] == 0
    assert landings["landing_speed_m_s"].between(2.0, 4.0).all()
    nominal = lumped.load_buffer().one_way_valve.diameter_m
    deviation = (landings["one_way_valve_diameter_m"]
                 - landings["one_way_valve_diameter_deviation_m"] - nominal)
    assert deviation.abs().max() < 1e-15
    sobol = pd.read_csv(out / "sobol.csv")
    assert len(sobol) == 3 * 2 and set(sobol["input"]) == {"landing_speed",
                                                           "one_way_valve_diameter_deviation"}


def test_the_closed_one_way_valve_has_no_share_in_the_compression(sanity):
    """The one-way valve opens only in recovery (the compression -> recovery switch): its hole
    cannot change the peak overload, the peak pressure or the maximum stroke, all of the
    compression, so its total index is zero; the landing speed then carries all the variance."""
    _, summary = sanity
    for s in summary["sobol"]:
        if s["input"] == "one_way_valve_diameter_deviation":
            assert abs(s["total"]) < 1e-9 and abs(s["first"]) < 1e-6
        else:
            assert s["total"] == pytest.approx(1.0, abs=max(0.2, s["total_conf"]))


def test_the_median_overload_is_the_overload_of_the_median_speed(sanity):
    """With the valve inert, the overload is an increasing function of the speed alone, and a
    quantile commutes with an increasing map: P50 of the overload is the overload at the median
    speed, 3 m/s (one independent simulate), inside the order-statistic interval."""
    _, summary = sanity
    p50 = summary["quantiles"]["overload_max_g"]["P50"]
    overload = {v0: lumped.simulate(lumped.load_buffer(), v0=v0).metrics.overload_max_g
                for v0 in (2.5, 3.0, 3.5)}
    assert p50["n"] == 64 and p50["low"] <= overload[3.0] <= p50["high"]
    # and it discriminates: the 95 % interval of 64 landings spans the speed's 38-62 % points,
    # 2.76-3.24 m/s, so the overloads at the quartile-like 2.5 and 3.5 m/s lie outside it
    assert overload[2.5] < p50["low"] and overload[3.5] > p50["high"]


def test_the_envelope_is_the_same_in_process_and_on_two_workers(tmp_path):
    spec = _spec(tmp_path, SPEED + MASS)
    tables = []
    for jobs in ("1", "2"):
        out = tmp_path / f"out{jobs}"
        assert main(["envelope", "--spec", str(spec), "--samples", "4", "--seed", "7",
                     "--batch-size", "5", "--jobs", jobs, "--no-progress", "--no-figures",
                     "--out", str(out)]) == 0
        tables.append(pd.read_csv(out / "landings.csv"))
    pd.testing.assert_frame_equal(tables[0], tables[1])
    assert len(tables[0]) == 4 * 4


def test_the_example_spec_loads():
    spec = load_spec(EXAMPLE, lumped.load_buffer())
    assert spec.names == ("landing_speed", "mass", "oil_temperature", "gas_precharge_pressure",
                          "gas_temperature", "inner_holes_diameter_deviation")
    assert spec.get("mass").params["low"] == 20000.0 and spec.oil.key == "light_machine_oil"
    assert spec.get("gas_temperature").params["low"] == pytest.approx(263.15)


def _preload_mass_t() -> float:
    """The mass in t whose weight the file's gas preload carries at 2.2 MPa."""
    buffer = lumped.load_buffer().with_values({("gas", "initial_pressure_Pa"): 2.2e6})
    return min_landing_mass_kg(buffer) / 1e3


BAD_SPECS = [
    (SPEED.replace("uniform", "lognormal"), r"\[inputs.landing_speed\]: unknown distribution "
                                            r"'lognormal'"),
    (SPEED.replace("low = 2.0", "low = -1.0"), r"\[inputs.landing_speed\]: its bounds reach -1"),
    (MASS.replace('std = 2.0\nlow = 21.0\nhigh = 29.0\n', 'std = 5.0\n').replace(
        "truncnormal", "normal"), r"\[inputs.mass\]: its bounds reach -5000"),
    (SPEED + "[inputs.gas_precharge_pressure]\ndistribution = \"uniform\"\nlow = 1.8\n"
     "high = 2.2\nunit = \"MPa\"\n[inputs.mass]\ndistribution = \"uniform\"\nlow = "
     f"{_preload_mass_t() - 0.5}\nhigh = 30.0\nunit = \"t\"\n",
     r"\[inputs.mass\]: masses down to .* kg, not above .* gas preload .* 2.2 MPa"),
    (SPEED.replace('"m/s"', '"mph"'), r"\[inputs.landing_speed\]: unknown unit 'mph'"),
    (SPEED.replace("landing_speed", "wind"), r"\[inputs.wind\]: unknown input"),
    (SPEED.replace("high = 4.0", "high = 1.0"), r"\[inputs.landing_speed\]: low must be below"),
    (SPEED.replace("high = 4.0", "high = \"fast\""), r"landing_speed\]: high must be a finite"),
    ("[inputs.oil_temperature]\ndistribution = \"uniform\"\nlow = 20\nhigh = 60\n"
     "unit = \"degC\"\n", r"\[inputs.oil_temperature\] needs \[envelope\] oil"),
    ("[envelope]\noil = \"light_machine_oil\"\n[inputs.oil_temperature]\ndistribution = "
     "\"uniform\"\nlow = 20\nhigh = 200\nunit = \"degC\"\n",
     r"\[inputs.oil_temperature\]: bounds .* leave oil 'light_machine_oil'"),
    (VALVE.replace("-1.0", "-5.0"), r"one_way_valve_diameter_deviation\]: .* closes the 4 mm"),
    ("[envelope]\nsamples = 3\n" + SPEED, r"unknown key \[envelope\] samples"),
    ("", r"no \[inputs.NAME\] entry"),
]


@pytest.mark.parametrize("text, message", BAD_SPECS)
def test_a_bad_spec_is_one_error_naming_its_entry(tmp_path, capsys, text, message):
    spec = _spec(tmp_path, text)
    with pytest.raises(ParameterError, match=message):
        load_spec(spec, lumped.load_buffer())
    out = tmp_path / "out"
    assert main(["envelope", "--spec", str(spec), "--samples", "4", "--jobs", "1",
                 "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("hpbuffer envelope: error:") and str(spec) in err[0]
    assert not out.exists()


def _interruptible() -> None:
    """In the child before exec: SIGINT unblocked and at its default disposition, as a shell
    starts a command, whatever the test process's own signal state is (an ignored or blocked
    SIGINT is inherited across exec, and Python then installs no KeyboardInterrupt; the whole
    suite's process has been seen to pass one on, so that the command never saw the signal)."""
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _landings_done(stderr_text: str) -> int:
    """The largest count of finished landings in a tqdm bar's output (0 before the first)."""
    counts = [int(n) for n in re.findall(r"\|\s*(\d+)/\d+", stderr_text)]
    return max(counts, default=0)


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_a_stopped_envelope_leaves_the_earlier_result(tmp_path, jobs):
    """Ctrl-C (SIGINT) during the landings (2^16 base samples: minutes of landings even on the
    compiled engine), in process or on a LocalCluster: the command ends
    within seconds, the earlier --out folder is as it was, no staging folder is left beside
    it. The signal is sent once the progress bar shows finished landings: before that the
    process may be inside numba's compilation, which holds a signal until it returns (tens of
    seconds on a loaded machine), and the landings are what this test stops."""
    spec = _spec(tmp_path, SPEED + MASS)
    out = tmp_path / "out"
    assert main(["envelope", "--spec", str(spec), "--samples", "2", "--jobs", "1",
                 "--no-progress", "--no-figures", "--out", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    process = subprocess.Popen([sys.executable, "-m", "validation.cli", "envelope", "--spec",
                                str(spec), "--samples", "65536", "--jobs", jobs,
                                "--out", str(out)], cwd=ROOT, stderr=subprocess.PIPE,
                               stdout=subprocess.DEVNULL, text=True,
                               preexec_fn=_interruptible)
    stderr: list[str] = []
    reader = threading.Thread(target=lambda: stderr.extend(iter(lambda: process.stderr.read(1),
                                                                "")), daemon=True)
    reader.start()
    deadline = time.monotonic() + 300.0
    while _landings_done("".join(stderr)) == 0 and time.monotonic() < deadline:
        assert process.poll() is None, "".join(stderr)
        time.sleep(0.2)
    assert _landings_done("".join(stderr)) > 0, "no landing finished in 300 s"
    assert process.poll() is None, "".join(stderr)
    process.send_signal(signal.SIGINT)
    assert process.wait(timeout=30) != 0
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".out")] == []


def test_the_gas_preload_follows_nitrogens_isochore_within_1p5_percent(tmp_path):
    """P0 = p_charge T / T_charge against real nitrogen at the charge's density (CoolProp, Span
    et al. 2000) from 2 MPa at 20 degC: within 1.5 % from -40 to 80 degC, and the ideal ratio
    itself exactly."""
    from CoolProp.CoolProp import PropsSI
    from validation.envelope.sampling import input_table, landing_cases
    spec = load_spec(_spec(tmp_path, "[envelope]\ngas_charge_temperature = { value = 20.0, "
                                     "unit = \"degC\" }\n[inputs.gas_temperature]\n"
                                     "distribution = \"uniform\"\nlow = -40\nhigh = 80\n"
                                     "unit = \"degC\"\n"), lumped.load_buffer())
    temperatures = np.array([[233.15], [273.15], [293.15], [353.15]])
    cases, derived = landing_cases(spec, lumped.load_buffer(),
                                   input_table(spec, temperatures, ["A"] * 4))
    density = PropsSI("D", "T", 293.15, "P", 2.0e6, "Nitrogen")
    for t, p0, override in zip(temperatures[:, 0], derived["gas_initial_pressure_Pa"],
                               cases["overrides"]):
        assert p0 == pytest.approx(2.0e6 * t / 293.15, rel=1e-14)
        assert override == {("gas", "initial_pressure_Pa"): p0}
        assert p0 == pytest.approx(PropsSI("P", "T", t, "D", density, "Nitrogen"), rel=0.015)
