"""hpbuffer report: its files, its checks, its exit status, its safe output.

The tests that read a whole quick report (the session's ``quick_report``, a subprocess of about
half a minute) are ``slow``; the stage machinery is tested in-process on one or two stages."""
import json
import math
import os
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

import lumped
from lumped.datafile import PHYSICAL_BUFFER_PATH

from validation.io.outputs import OUTPUT_MARKER

from validation.report import build as report_module
from validation.cli import main
from validation.report.build import Stage
from validation.report.sections import buffer

ROOT = Path(__file__).resolve().parents[2]
SECTIONS = ("buffer", "reproduction", "consistency", "solver", "passages", "cfd54", "stroke",
            "reynolds", "ladder", "physical_fit", "predictions", "regression", "assumptions")
SUMMARY_KEYS = {"name", "quantity", "value", "reference", "reference_source", "tolerance",
                "passed"}
# One check (or name prefix) of each kind the report must carry: the paper's numbers, the
# paper's own consistency, the solver's verification, each passage, the Reynolds numbers and the
# regression with its independent checks.
REQUIRED_CHECKS = (
    "paper_3ms_variable.stroke_max_m", "paper_3ms_variable.force_max_N",
    "paper_3ms_fixed_0p10.force_max_N", "paper_5ms_variable.p_oil_max_Pa",
    "paper_consistency.efficiency_bound", "solver.poiseuille", "solver.annulus",
    "solver.couette_poiseuille", "solver.sampson_dagan", "solver.mms_order_u_z",
    "solver.mms_order_u_r", "solver.mms_order_p", "solver.gci_fine", "solver.gci_extrapolated",
    "solver.geometric_conservation", "passage_inner_holes.resistance",
    "passage_flow_hole.resistance", "passage_spool_holes.resistance",
    "passage_one_way_valve.resistance", "passage_annulus.resistance",
    "reynolds_variable_3ms_inner_holes", "reynolds_variable_3ms_annulus",
    "reynolds_at_stroke_max_variable_3ms_inner_holes",
    "stroke_dp_physical_inner_holes_t13.880ms", "stroke_dp_laminar_inner_holes_t13.880ms",
    "regression.lumped_landings.variable_3ms.stroke_max_m",
    "independent.variable_3ms.stroke_max_m",
    "ladder.thermal_3ms.energy_residual", "ladder.real_gas_3ms.p_gas_at_max_stroke_Pa",
    "ladder.thermal_5ms.p_gas_second_law_high_Pa", "ladder.oil_3ms.t_first_force_peak_s",
    "ladder.rigid_oil_limit.force_max_N", "physical_3ms_variable.force_max_N",
    "predictions.bisection_failures", "physical_5ms_variable.p_lower_max_Pa",
)


@pytest.mark.slow
def test_quick_report_writes_html_summary_and_csv(quick_report):
    out, summary = quick_report.out, quick_report.summary  # its time is benchmarked (README)
    assert (out / "index.html").is_file() and (out / "checks.csv").is_file()
    for name in ("parameters", "reproduction", "passages", "solver_convergence",
                 "reynolds_variable_3ms", "assumed_parameters", "ladder_3ms", "ladder_5ms",
                 "physical_fit_targets", "bottoming_speed", "predictions_5ms"):
        assert len(pd.read_csv(out / f"{name}.csv")) > 0, name
    assert [s["key"] for s in summary["sections"]] == list(SECTIONS)


@pytest.mark.slow
def test_exit_status_is_the_verdict_and_the_first_screen_says_what_failed(quick_report):
    out, done, summary = quick_report.out, quick_report.run.done, quick_report.summary
    failed = [c for c in summary["checks"] if c["gating"] and not c["passed"]]
    assert done.returncode == (1 if failed else 0), done.stderr
    assert summary["passed"] is (not failed)
    assert summary["failed"] == [c["name"] for c in failed]
    page = (out / "index.html").read_text()
    first_screen = page[:page.index('<section id="buffer"')]
    assert ("FAIL" if failed else "PASS") in first_screen
    for check in failed:
        assert check["name"] in first_screen


@pytest.mark.slow
def test_summary_lists_every_named_check_with_a_real_number(quick_report):
    summary = quick_report.summary
    by_name = {c["name"]: c for c in summary["checks"]}
    assert len(by_name) == len(summary["checks"]), "check names must be unique"
    for name in REQUIRED_CHECKS:
        assert name in by_name, name
    for check in summary["checks"]:
        assert SUMMARY_KEYS <= set(check), check["name"]
        assert isinstance(check["passed"], bool)
        assert check["reference_source"]
        for key in ("value", "reference", "tolerance"):
            assert isinstance(check[key], (int, float)) and math.isfinite(check[key]), \
                (check["name"], key)


@pytest.mark.slow
def test_the_zero_flow_comparison_is_reported_as_a_hydrostatic_consistency_check(quick_report):
    """The 54 MPa comparison at zero flow is named for what it is, in the checks and in the
    section's text, and its repeat of the lumped model's number against the paper does not gate."""
    by_name = {c["name"]: c for c in quick_report.summary["checks"]}
    for name in ("cfd54.hydrostatic_consistency", "cfd54.hydrostatic_cfd_vs_paper"):
        assert not by_name[name]["gating"], name
        assert "hydrostatic consistency check" in by_name[name]["quantity"], name
    assert by_name["cfd54.hydrostatic_cfd_vs_paper"]["value"] == \
        by_name["cfd54.lumped_vs_paper"]["value"]
    for name in ("cfd54.lumped_vs_paper", "cfd54.inertance_fit_residual",
                 "cfd54.inertance_factor_bounds"):
        assert by_name[name]["gating"], name
    assert "fit residual" in by_name["cfd54.inertance_fit_residual"]["quantity"]
    page = (quick_report.out / "index.html").read_text()
    section = page[page.index('<section id="cfd54"'):page.index('<section id="reynolds"')]
    assert "hydrostatic consistency check, not a CFD validation" in section


@pytest.mark.slow
def test_every_section_is_filled(quick_report):
    """No section is partial or unavailable, and the page has no 'Not yet available' note."""
    out, summary = quick_report.out, quick_report.summary
    for section in summary["sections"]:
        assert section["status"] == "complete" and not section["missing"], section["key"]
    assert "Not yet available" not in (out / "index.html").read_text()


def test_a_missing_stage_says_so_without_numbers(tmp_path, monkeypatch):
    """A stage that cannot run reports itself as unavailable, with no checks or numbers."""
    from validation.report.model import Section

    def unavailable(ctx, outcomes):
        return Section("cfd54", "The 54 MPa check", missing=("flow2d is not installed",))

    monkeypatch.setattr(report_module, "STAGES", (Stage("buffer", buffer.section),
                                                  Stage("cfd54", unavailable)))
    report, out = report_module.run_report(tmp_path / "r", quick=True, stream=sys.stderr)
    summary = json.loads((out / "summary.json").read_text())
    cfd54 = next(s for s in summary["sections"] if s["key"] == "cfd54")
    assert cfd54["status"] == "unavailable" and cfd54["checks"] == []
    assert "Not yet available" in (out / "index.html").read_text()


@pytest.mark.slow
def test_progress_is_one_line_per_stage_with_its_time(quick_report):
    done = quick_report.run.done
    lines = [ln for ln in done.stderr.splitlines() if ln.startswith("[")]
    assert len(lines) == len(report_module.STAGES) + 2  # the landings, each stage, the layout
    assert all(ln.rstrip().endswith(" s") for ln in lines)


@pytest.mark.slow
def test_doubled_viscosity_fails_the_reproduction_and_the_exit_status(tmp_path, quick_report,
                                                                      cli):
    """A second whole quick report, of a buffer whose oil is twice as viscous (it cannot share
    the session's report: its input differs)."""
    text = (ROOT / "data" / "buffer.toml").read_text()
    assert text.count("viscosity_Pa_s = { value = 0.031,") == 1
    broken = tmp_path / "buffer_mu_doubled.toml"
    broken.write_text(text.replace("viscosity_Pa_s = { value = 0.031,",
                                   "viscosity_Pa_s = { value = 0.062,"))
    out = tmp_path / "broken"
    done = cli("report", "--quick", "--out", str(out), "--params", str(broken)).done
    assert done.returncode != 0
    summary = json.loads((out / "summary.json").read_text())
    checks = {c["name"]: c for c in summary["checks"]}
    good = {c["name"]: c for c in quick_report.summary["checks"]}
    newly_failed = [n for n, c in checks.items() if n.startswith("paper_3ms_variable.")
                    and c["gating"] and not c["passed"] and good[n]["passed"]]
    assert {"paper_3ms_variable.stroke_max_m", "paper_3ms_variable.force_max_N"} <= \
        set(newly_failed)
    assert summary["passed"] is False
    regression = next(s for s in summary["sections"] if s["key"] == "regression")
    assert regression["missing"], "references made with other parameters must not be compared"


def test_failing_run_leaves_the_previous_report_intact(tmp_path, monkeypatch):
    out = tmp_path / "report"
    out.mkdir()
    (out / "index.html").write_text("previous")
    (out / OUTPUT_MARKER).write_text("an earlier report")  # written by hpbuffer

    def broken_study(ctx):
        raise RuntimeError("stage failed")

    monkeypatch.setattr(report_module, "STAGES", (Stage("buffer", buffer.section),
                                                  Stage("broken", buffer.section, broken_study)))
    with pytest.raises(RuntimeError):
        report_module.run_report(out, quick=True, stream=sys.stderr)
    assert (out / "index.html").read_text() == "previous"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report"]


def test_successful_run_replaces_the_previous_report(tmp_path, monkeypatch):
    out = tmp_path / "report"
    out.mkdir()
    (out / "stale.txt").write_text("old")
    (out / OUTPUT_MARKER).write_text("an earlier report")  # written by hpbuffer
    monkeypatch.setattr(report_module, "STAGES", (Stage("buffer", buffer.section),))
    report, _ = report_module.run_report(out, quick=True, stream=sys.stderr)
    assert not (out / "stale.txt").exists()
    assert (out / "parameters.csv").is_file()
    assert json.loads((out / "summary.json").read_text())["passed"] is report.passed
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report"]


def test_unreadable_params_is_reported_as_an_error(tmp_path):
    assert main(["report", "--quick", "--out", str(tmp_path / "r"),
                 "--params", str(tmp_path / "absent.toml")]) == 2
    assert not (tmp_path / "r").exists()


# --- the page in a real browser -----------------------------------------------------------------

CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync",
                  "--allow-file-access-from-files", "--virtual-time-budget=10000",
                  "--hide-scrollbars", "--force-device-scale-factor=1")
FIRST_SCREEN_PX = (1280, 900)   # width, height of the first screen the headline must fill


def chromium_executable():
    """Debian's chromium (installed by .ci/run); None when absent."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    return None


class _RenderedPage(HTMLParser):
    """Collects the sections' rendered heights, the images' load flags and the image status."""

    def __init__(self):
        super().__init__()
        self.sections, self.images, self._in_status, self.image_status = {}, [], False, ""
        self.headline_boxes = []   # (src, (left, top, width, height) in CSS px) of headline images

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "section":
            self.sections[attrs.get("id")] = float(attrs.get("data-rendered-height", "nan"))
        elif tag == "img":
            self.images.append(attrs.get("data-loaded"))
            if attrs.get("class") == "headline" and attrs.get("data-box"):
                box = tuple(float(v) for v in attrs["data-box"].split(","))
                self.headline_boxes.append((attrs["src"], box))
        self._in_status = attrs.get("id") == "image-status"

    def handle_data(self, data):
        if self._in_status:
            self.image_status += data


@pytest.mark.slow
def test_report_renders_in_headless_chromium(quick_report, tmp_path):
    exe = chromium_executable()
    if exe is None:
        if os.environ.get("HPBUFFER_REQUIRE_BROWSER"):
            pytest.fail("HPBUFFER_REQUIRE_BROWSER is set but chromium is not installed")
        pytest.skip("chromium not installed (.ci/run installs Debian's chromium)")
    out = quick_report.out
    url = (out / "index.html").as_uri()
    flags = [*CHROMIUM_FLAGS, f"--user-data-dir={tmp_path / 'profile'}", "--window-size=1280,900"]
    done = subprocess.run([exe, *flags, "--dump-dom", url], capture_output=True, text=True,
                          timeout=180)
    page = _RenderedPage()
    page.feed(done.stdout)
    assert set(SECTIONS) <= set(page.sections), (sorted(page.sections), done.stderr[-2000:])
    for key in SECTIONS:
        assert page.sections[key] > 50, f"section {key} rendered {page.sections[key]} px high"
    source_images = (out / "index.html").read_text().count("<img ")
    assert source_images >= 10 and len(page.images) == source_images
    assert page.images == ["yes"] * source_images, "an image did not decode in the browser"
    assert page.image_status.strip() == f"{source_images}/{source_images} images loaded"
    shot = tmp_path / "first_screen.png"
    subprocess.run([exe, *flags, f"--screenshot={shot}", url], capture_output=True, timeout=180)
    pixels = plt.imread(shot)
    width, height = FIRST_SCREEN_PX
    assert pixels.shape[:2] == (height, width) and float(pixels.std()) > 0.05, "blank screenshot"
    assert_a_headline_figure_is_on_the_first_screen(page.headline_boxes, pixels, out)


def coarse_grey(rgb, cells=(24, 40)):
    """Mean grey level over a coarse grid of cells (rows, columns): an image compared at any
    scale, insensitive to how the browser resampled its thin lines."""
    grey = rgb.mean(axis=2)
    rows = np.linspace(0, grey.shape[0], cells[0] + 1).astype(int)
    cols = np.linspace(0, grey.shape[1], cells[1] + 1).astype(int)
    return np.array([[grey[r0:r1, c0:c1].mean() for c0, c1 in zip(cols[:-1], cols[1:])]
                     for r0, r1 in zip(rows[:-1], rows[1:])])


def assert_a_headline_figure_is_on_the_first_screen(boxes, pixels, out):
    """At least one headline figure lies wholly inside the first screen, and the screenshot shows
    it there: the pixels at its box correlate with the figure's own PNG scaled to the box."""
    width, height = FIRST_SCREEN_PX
    inside = [(src, box) for src, box in boxes
              if box[0] >= 0 and box[1] >= 0 and box[0] + box[2] <= width
              and box[1] + box[3] <= height and box[2] > 100 and box[3] > 100]
    assert inside, f"no headline figure inside the first {width}x{height} screen: {boxes}"
    for src, (left, top, w, h) in inside:
        l, t, w, h = (int(round(v)) for v in (left, top, w, h))
        shown = coarse_grey(pixels[t:t + h, l:l + w, :3])
        drawn = coarse_grey(plt.imread(out / src)[..., :3])
        correlation = float(np.corrcoef(shown.ravel(), drawn.ravel())[0, 1])
        assert correlation > 0.9, f"{src} not visible where the page puts it ({correlation:.3f})"


def test_the_parameters_table_shows_the_physical_files_choices_as_written():
    """data/buffer_physical.toml holds text choices (law = "orifice"): the table must show
    them, and every numeric entry as its number."""
    physical = lumped.load_buffer(PHYSICAL_BUFFER_PATH)
    frame = buffer.parameters_frame(physical)
    values = dict(zip(zip(frame["section"], frame["key"]), frame["value"]))
    assert values[("passages", "law")] == "orifice"
    for record in physical.records:
        if isinstance(record.value, float):
            assert float(values[(record.section, record.key)]) == pytest.approx(record.value,
                                                                               rel=1e-5)
