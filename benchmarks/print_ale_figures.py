"""Print the figures the moving-mesh acceptance tests measure (issue 4, acceptance 1 and 2).

Run:  .venv/bin/python benchmarks/print_ale_figures.py

Each figure is computed by the helper the test named next to it uses (imported from
tests/flow2d/test_ale.py), so the printed figure and the test cannot drift apart.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "flow2d"))

import test_ale as ale  # noqa: E402


def main() -> None:
    deviation, steps = ale.uniform_flow_deviation(ale.SPEED_M_S, 100)
    print(f"uniform axial flow, oscillating mesh, {steps} BDF2 steps: largest deviation "
          f"{deviation:.2e} (limit 1e-12; test_uniform_axial_flow_stays_uniform_on_an_oscillating_mesh)")
    deviation, steps = ale.rest_deviation(100)
    print(f"fluid at rest, oscillating mesh, {steps} steps: largest velocity {deviation:.2e} "
          "(limit 1e-12; test_fluid_at_rest_stays_at_rest_on_an_oscillating_mesh)")
    error, _ = ale.piston_flow_error()
    print(f"piston: largest |Q / (A v) - 1| = {error:.2e} (limit 1e-10; "
          "test_piston_drives_q_equal_to_area_times_speed)")
    errors = ale.deforming_annulus_errors()
    print(f"annulus, sliding inner wall, deforming mesh: largest |Q / Q_exact - 1| = "
          f"{100 * np.max(np.abs(errors)):.3f} % (limit 0.2 %; "
          "test_annulus_with_sliding_inner_wall_on_deforming_mesh_matches_couette_poiseuille)")
    velocity, flow = ale._startup_error(32, 20)
    print(f"start-up pipe flow at t = 0.1 a^2/nu vs Szymanski: velocity {100 * velocity:.3f} %, "
          f"flow rate {100 * flow:+.3f} % (limit 1 %; "
          "test_startup_pipe_flow_matches_szymanski_at_tau_0p1)")
    print(f"BDF2 observed time order: {ale.bdf2_time_order():.3f} (>= 1.8; "
          "test_bdf2_observed_time_order_against_szymanski)")


if __name__ == "__main__":
    main()
