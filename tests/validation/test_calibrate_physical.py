"""The physical model's calibration by regime (data/calibration_physical.toml, written by
``hpbuffer calibrate --model physical``) and the landing it gives."""
import math

import pytest

import lumped
from lumped.calibration import load_calibration
from lumped.datafile import DATA_DIR, read_toml
from lumped.passages import creeping_hole_coefficient
from validation.calibration import rans

FILE = DATA_DIR / "calibration_physical.toml"
PHYSICAL = DATA_DIR / "buffer_physical.toml"


def test_each_hole_tables_creeping_point_is_sampson_plus_poiseuille():
    # Creeping flow through a hole of finite length: dP = mu Q (3 / a^3 + 8 L / (pi a^4))
    # (Dagan, Weinbaum & Pfeffer 1982, within about 1 %), i.e. C_d = sqrt(Re / (12 pi + 64 L/d)).
    raw = read_toml(FILE, "calibration")
    buffer = lumped.load_buffer(PHYSICAL)
    for name in ("inner_holes", "flow_hole", "spool_holes", "one_way_valve"):
        table = raw["discharge"][name]
        assert table["source"][0] == "flow2d"
        d, length = rans.hole_of(buffer, name)
        re = table["reynolds"][0]
        expected = math.sqrt(re / creeping_hole_coefficient(length / d))
        assert table["discharge_coefficient"][0] == pytest.approx(expected, rel=0.01), name


def test_every_point_names_its_source_and_the_rans_points_their_provenance():
    raw = read_toml(FILE, "calibration")
    for name, table in raw["discharge"].items():
        assert set(table["source"]) <= {"flow2d", "openfoam", "correlation"}
        for key in table["rans_points"]:
            point = raw["rans"][key]
            assert point["converged"] and point["openfoam_version"]
            assert point["passage"] == name and point["cells"] > 0
            assert point["resistance_change"] <= 1e-4


def test_the_calibrated_landing_is_the_loops_last_pass():
    calibration = load_calibration(FILE)
    provenance = read_toml(FILE, "calibration")["provenance"]
    assert provenance["loop_converged"]
    passes = provenance["loop_p_lower_max_Pa"]
    assert abs(passes[-1] - passes[-2]) / passes[-2] < provenance["loop_tolerance"]
    landing = lumped.simulate(lumped.load_buffer(PHYSICAL), v0=3.0, calibration=calibration)
    assert landing.metrics.p_lower_max_Pa == pytest.approx(passes[-1], rel=1e-6)


def test_model_physical_needs_the_orifice_law(cli, tmp_path):
    done = cli("calibrate", "--model", "physical", "--params", "data/buffer.toml", "--out",
               str(tmp_path / "c.toml")).done
    assert done.returncode != 0
    assert "law" in done.stderr and "buffer_physical" in done.stderr


def test_simulate_applies_the_table_and_the_paper_model_refuses_it(cli):
    done = cli("simulate", "--params", str(PHYSICAL), "--calibration", str(FILE), "--json").done
    assert done.returncode == 0, done.stderr
    refused = cli("simulate", "--calibration", str(FILE)).done
    assert refused.returncode != 0 and "law = 'orifice'" in refused.stderr
