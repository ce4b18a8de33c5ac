"""``hpbuffer report --params`` of a physical-model file: section cfd54 checks the buffer's own
maximum compression against the hydrostatic value and the CFD, never with the paper's laminar
factors; the checks whose reference is the paper's laminar model do not gate; every stage runs.

The stage functions are run on one 3 m/s landing (seconds); the whole quick report is slow."""
import json
import math

import numpy as np
import pytest
from CoolProp.CoolProp import PropsSI

import lumped
from lumped import ParameterError
from lumped.calibration import load_calibration
from lumped.datafile import DEFAULT_CALIBRATION_PATH, PHYSICAL_BUFFER_PATH
from lumped.passages import parallel_inertance, passage_inertance_kernel

from flow2d.cases.buffer import passage_geometry
from validation.checks.record import for_other_model
from validation.report.build import STAGES, build_report, run_report
from validation.report.context import ReportContext
from validation.resolution import Resolution
from validation.studies.cfd54_physical import GroupDrop, PhysicalCfd54Result
from validation.studies.stroke import StrokePoint
from validation.studies.reproduction import Landings

CFD54 = next(s for s in STAGES if s.key == "cfd54")


def physical_cfd54(buffer, tmp_path, calibration=None, calibration_path=""):
    """The report's cfd54 stage (study and checks) on ``buffer``'s 3 m/s landing."""
    landing = lumped.simulate(buffer, **({"calibration": calibration} if calibration else {}))
    ctx = ReportContext(buffer, Resolution.quick(), tmp_path, calibration, calibration_path,
                        Landings(landing, None, None, None))
    result = CFD54.study(ctx)
    return landing, result, {c.name: c for c in CFD54.checks(result)}


def gas_pressure_Pa(buffer, landing) -> float:
    """The gas pressure at maximum compression by CoolProp from the gas's own mass (the
    charge at P0 and the wall temperature), volume and temperature there."""
    state = landing.plant.read_extra(landing.events["max_stroke"].extra)
    gas = buffer.gas
    volume0 = buffer.cylinders.effective_area_m2 * gas.column_length_m
    mass = PropsSI("D", "P", gas.initial_pressure_Pa, "T", gas.wall_temperature_K,
                   "Nitrogen") * volume0
    return PropsSI("P", "D", mass / state.gas_volume_m3, "T", state.gas_temperature_K,
                   "Nitrogen")


def damping_group_deceleration_Pa(buffer, landing) -> float:
    """rho L/A dQ/dt of the damping holes and flow hole in parallel at maximum compression:
    the rates by finite differences of the history (numpy), the inertances from the holes'
    geometry."""
    event = landing.events["max_stroke"]
    h = landing.history.drop_duplicates("time_s")
    t = h["time_s"].to_numpy()
    group = ("inner_holes", "flow_hole")
    rate = sum(np.interp(event.time_s, t, np.gradient(h[f"q_{n}_m3_s"].to_numpy(), t))
               for n in group)
    geometries = [passage_geometry(buffer, n) for n in group]
    return rate * parallel_inertance(*(passage_inertance_kernel(
        g.flow_area_m2, g.length_m, buffer.oil.density_kg_m3, g.count) for g in geometries))


def test_cfd54_of_a_physical_buffer_is_held_against_its_hydrostatic_maximum_compression(
        tmp_path):
    """At the physical landing's maximum compression the gating reference is P_n plus the
    oil's deceleration in the damping holes, recomputed here from the history; the gas pressure
    is CoolProp's at the gas's state, and P1 plus the CFD drops at the lumped flows give the
    lumped p_lower within 1 %."""
    buffer = lumped.load_buffer(PHYSICAL_BUFFER_PATH)
    landing, result, checks = physical_cfd54(buffer, tmp_path)
    assert isinstance(result, PhysicalCfd54Result) and not result.missing
    state = landing.plant.read_extra(landing.events["max_stroke"].extra)
    assert result.p_gas_Pa == pytest.approx(gas_pressure_Pa(buffer, landing), rel=1e-6)
    decel = damping_group_deceleration_Pa(buffer, landing)
    assert decel < -1e4   # the damping holes' flow stops: a deceleration of order 0.1 MPa
    check = checks["cfd54.max_compression_hydrostatic"]
    assert check.gating and check.passed
    assert check.reference - state.chamber_inner_Pa == pytest.approx(decel, rel=0.05)
    assert check.value == pytest.approx(state.chamber_lower_Pa, rel=1e-12)
    cfd = checks["cfd54.max_compression_cfd_vs_lumped"]
    assert cfd.gating and cfd.passed and math.isfinite(cfd.value)
    assert cfd.value == pytest.approx(result.p_gas_Pa + sum(g.cfd_dp_Pa for g in result.groups))
    # the spool still moves back at maximum compression: P_n -> P_1 carries flow, CFD there
    spool = next(g for g in result.groups if g.passage == "spool_holes")
    assert landing.events["max_stroke"].spool_velocity_m_s < 0
    assert spool.point.source in ("flow2d", "openfoam") and spool.cfd_dp_Pa > 0
    assert spool.cfd_dp_Pa == pytest.approx(spool.lumped_dp_Pa, rel=0.10)
    damping = next(g for g in result.groups if g.passage == "inner_holes")
    assert damping.point.source == "flow2d"   # Re ~ 1: the decompressing oil's flow
    assert damping.cfd_dp_Pa == pytest.approx(damping.lumped_dp_Pa, rel=0.01)
    paper = checks["cfd54.max_compression_vs_paper"]
    assert not paper.gating and for_other_model(paper)


def test_a_physical_file_takes_none_of_the_laminar_factors(tmp_path, monkeypatch):
    """The physical buffer's cfd54 stage never reads the laminar calibration (its reader
    fails the test if called) and lands the buffer exactly as simulate does without a
    calibration; a laminar --calibration is refused with one error naming the file."""
    import validation.studies.cfd54 as laminar_study

    def refuse(*args, **kwargs):
        raise AssertionError("the paper model's calibrated 54 MPa study ran on a physical buffer")
    monkeypatch.setattr(laminar_study, "run", refuse)
    monkeypatch.setattr(laminar_study, "calibrated_drive", refuse)
    buffer = lumped.load_buffer(PHYSICAL_BUFFER_PATH)
    landing, result, checks = physical_cfd54(buffer, tmp_path)
    assert "none given" in result.calibration_source
    assert not any(name.startswith(("calibration_", "cfd54.valve", "cfd54.inertance"))
                   for name in checks)
    reference = lumped.simulate(buffer)
    assert landing.plant.inertance_inner_kg_m4 == 0.0
    assert result.lumped_p_lower_Pa == reference.plant.read_extra(
        reference.events["max_stroke"].extra).chamber_lower_Pa
    with pytest.raises(ParameterError, match="laminar model of rigid oil"):
        build_report(tmp_path / "figures", quick=True, params=PHYSICAL_BUFFER_PATH,
                     calibration=DEFAULT_CALIBRATION_PATH)


@pytest.mark.slow
def test_the_quick_report_of_the_physical_file_runs_every_stage(tmp_path):
    """Every stage runs on data/buffer_physical.toml; the paper model's references do not gate
    (its landings, the laminar limit), the physics checks still do, and the verdict passes."""
    report, out = run_report(tmp_path / "report", quick=True, params=PHYSICAL_BUFFER_PATH)
    summary = json.loads((out / "summary.json").read_text())
    keys = [s["key"] for s in summary["sections"]]
    assert keys == [s.key for s in STAGES]
    assert report.passed, summary["failed"]
    checks = {c["name"]: c for c in summary["checks"]}
    for name in ("paper_3ms_variable.stroke_max_m", "fixed_0p12_not_below_variable.force_max_N",
                 "reynolds_at_stroke_max_variable_3ms_inner_holes"):
        assert not checks[name]["gating"] and checks[name]["note"].startswith(
            "not this model's reference"), name
    for name in ("energy_bound.model_efficiency", "cfd54.max_compression_hydrostatic",
                 "cfd54.max_compression_cfd_vs_lumped", "passage_inner_holes.resistance",
                 "ladder.thermal_3ms.energy_residual"):
        assert checks[name]["gating"], name
    assert not any(c["section"] == "cfd54" and c["name"].startswith("calibration_")
                   for c in summary["checks"])
    assert "laminar calibration does not apply" in summary["options"]["calibration"]
    assert report.other_model and "against the paper's laminar model" in \
        report.findings_phrase()


def test_a_physical_calibration_drives_the_physical_cfd54_stage(tmp_path):
    """With --calibration of the physical kind (C_d tables) the stage lands the buffer with it,
    names it, and its maximum compression still meets the CFD and the hydrostatic value."""
    buffer = lumped.load_buffer(PHYSICAL_BUFFER_PATH)
    path = PHYSICAL_BUFFER_PATH.parent / "calibration_physical.toml"
    calibration = load_calibration(path)
    landing, result, checks = physical_cfd54(buffer, tmp_path, calibration, str(path))
    assert str(path) in result.calibration_source
    plain = lumped.simulate(buffer)
    assert landing.metrics.p_lower_max_Pa != plain.metrics.p_lower_max_Pa   # the tables act
    for name in ("cfd54.max_compression_hydrostatic", "cfd54.max_compression_cfd_vs_lumped"):
        assert checks[name].gating and checks[name].passed, name


def test_a_group_drop_takes_the_sign_of_its_flow():
    """The stroke study's points carry |Q| and |dP|: the group's CFD drop is signed as the
    lumped flow (a reversed flow drops the pressure the other way), and is zero without flow."""
    point = StrokePoint(0.1, 0.2, "spool_holes", 2e-4, 900.0, "openfoam", 4e5, 4.2e5, 1e5, 14.8)
    assert GroupDrop("P_n -> P_1", "spool_holes", 4.2e5, 2e-4, point).cfd_dp_Pa == 4e5
    assert GroupDrop("P_n -> P_1", "spool_holes", -4.2e5, -2e-4, point).cfd_dp_Pa == -4e5
    assert GroupDrop("P_2 -> P_n", "inner_holes", 0.0, 0.0, None).cfd_dp_Pa == 0.0
