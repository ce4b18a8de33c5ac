"""The figures of docs/model.md, "Oil inertia (optional)", on the taper's end: the jump of the
right-hand side there, the round-off of I_n1's central differences, and how many landings of
the property test's range (tests/lumped/test_spool_inertance.py) finish with the bore's ends as
segment boundaries, without them, and without them at another central-difference step.

Run: .venv/bin/python benchmarks/print_taper_end_figures.py [--draws N] [--limit-s S]
[--stall-s S]
"""
from __future__ import annotations

import argparse
import signal
import statistics
import time

import numpy as np
from scipy.integrate import LSODA
from scipy.stats import qmc

import lumped
import lumped.integration
import lumped.plant
from lumped.calibration import Calibration
from lumped.dynamics import SpoolMode, accelerations, rhs
from lumped.plant import BoreRegion, bore_radius, build_plant, spool_group_branches

STALLED = (4.616407332404554, 20104.063329870216, 1.5329596550843347, 1.25)
LOW, HIGH = (1.0, 15000.0, 1.0, 1.0), (6.0, 35000.0, 2.0, 2.0)


def factors(c_spool: float, c_annulus: float) -> tuple:
    return (("inner_holes", 1.2), ("flow_hole", 1.2), ("spool_holes", c_spool),
            ("annulus", c_annulus))


def print_jump(buffer) -> None:
    """The stalled draw's crossing of the taper's end and the accelerations on either side."""
    v0, mass, c_spool, c_annulus = STALLED
    calibration = Calibration(inertance_factors=factors(c_spool, c_annulus))
    run = lumped.simulate(buffer, v0=v0, mass=mass, calibration=calibration)
    event = run.events["leaves_taper"]
    state = (event.stroke_m, event.velocity_m_s, event.spool_travel_m, event.spool_velocity_m_s)
    sides = {region: accelerations(run.plant, *state, SpoolMode.FREE, region=region)
             for region in (BoreRegion.TAPER, BoreRegion.BEYOND)}
    print(f"stalled draw {STALLED}: crosses the taper's end at {1e3 * event.time_s:.2f} ms, "
          f"x_h = {1e3 * event.spool_travel_m:.2f} mm, v = {event.velocity_m_s:.3f} m/s, "
          f"v_h = {event.spool_velocity_m_s:.3f} m/s, spool leaves seat at "
          f"{1e3 * run.events['spool_leaves_seat'].time_s:.2f} ms")
    for region, acc in sides.items():
        print(f"  {region}: x'' = {acc.acceleration_m_s2:.2f} m/s^2, "
              f"x_h'' = {acc.spool_acceleration_m_s2:.2f} m/s^2")


def print_stall(buffer, seconds: float) -> None:
    """LSODA's steps without the segment boundary (the stroke's own side of the end), from the
    stalled draw's lift-off towards simulate's t_end of 2 s, for ``seconds`` of wall time (the
    free segment of the old path; its first step, and so where its steps fall against the
    jump, depends on that t_end: towards 1 s it crosses the end in normal steps)."""
    v0, mass, c_spool, c_annulus = STALLED
    calibration = Calibration(inertance_factors=factors(c_spool, c_annulus))
    run = lumped.simulate(buffer, v0=v0, mass=mass, calibration=calibration)
    lift = run.events["spool_leaves_seat"]
    plant = run.plant
    rtol = lumped.integration.DEFAULT_RTOL
    solver = LSODA(rhs(plant, SpoolMode.FREE), lift.time_s, lift.state, 2.0, rtol=rtol,
                   atol=rtol * lumped.integration.atol_scale(plant), max_step=0.01)
    start, steps, calls = time.perf_counter(), 0, 0
    while solver.status == "running" and time.perf_counter() - start < seconds:
        if steps == 1000:
            calls = solver.nfev
        solver.step()
        steps += 1
    print(f"  without the boundary, LSODA from the lift-off for {seconds:g} s: {steps} steps, "
          f"t = {1e3 * solver.t:.4f} ms, x = {1e3 * solver.y[0]:.4f} mm, last step "
          f"{solver.step_size:.3g} s, {(solver.nfev - calls) / max(steps - 1000, 1):.2f} "
          "right-hand sides a step after the first 1000")


def print_difference_noise(buffer) -> None:
    """The relative scatter of dI_n1/dr_o and dI_n1/dL by central differences of a step h,
    over 30 radii 1e-14 m apart, at the stroke just before the taper's end."""
    plant = build_plant(buffer, calibration=Calibration(inertance_factors=factors(4 / 3, 1.2)))
    x = plant.taper_m - 1e-4
    bore, length = bore_radius(plant, x), plant.annulus_l0_m + 0.003
    def inertance(r, ell):  # noqa: E306
        return spool_group_branches(plant, r, ell).slow_change_inertance_kg_m4
    print(f"I_n1's central differences at x = {x:.4f} m (gap "
          f"{1e3 * (bore - plant.guide_radius_m):.3f} mm): relative scatter")
    for h in (1e-8, 1e-7, 1e-6):
        shifts = 1e-14 * np.arange(30)
        d_r = [(inertance(bore + s + h, length) - inertance(bore + s - h, length)) / (2 * h)
               for s in shifts]
        d_l = [(inertance(bore, length + s + h) - inertance(bore, length + s - h)) / (2 * h)
               for s in shifts]
        print(f"  h = {h:.0e} m: dI/dr_o {np.std(d_r) / abs(np.mean(d_r)):.1e}, "
              f"dI/dL {np.std(d_l) / abs(np.mean(d_l)):.1e}")


class Expired(Exception):
    pass


def _expired(signum, frame):
    raise Expired


def sweep(buffer, draws: np.ndarray, limit_s: float) -> tuple[int, list[float], float]:
    """(landings past ``limit_s``, the others' wall times in s, their largest energy
    residual)."""
    stalled, times, residual = 0, [], 0.0
    previous = signal.signal(signal.SIGALRM, _expired)
    try:
        for v0, mass, c_spool, c_annulus in draws:
            calibration = Calibration(inertance_factors=factors(c_spool, c_annulus))
            start = time.perf_counter()
            signal.setitimer(signal.ITIMER_REAL, limit_s)
            try:
                run = lumped.simulate(buffer, v0=float(v0), mass=float(mass),
                                      calibration=calibration)
            except Expired:
                stalled += 1
                continue
            finally:
                signal.setitimer(signal.ITIMER_REAL, 0.0)
            times.append(time.perf_counter() - start)
            residual = max(residual, run.metrics.energy_residual)
    finally:
        signal.signal(signal.SIGALRM, previous)
    return stalled, times, residual


def print_sweeps(buffer, count: int, limit_s: float) -> None:
    draws = qmc.scale(qmc.LatinHypercube(d=4, seed=1).random(count), LOW, HIGH)
    with_boundaries = lumped.integration.initial_region
    step = lumped.plant.INERTANCE_SLOPE_STEP_M
    cases = (("bore's ends as segment boundaries", with_boundaries, step),
             ("without them (x's own side)", lambda plant, y0: None, step),
             ("without them, central-difference step 1e-7 m", lambda plant, y0: None, 1e-7))
    print(f"{count} Latin-hypercube draws (scipy.stats.qmc, seed 1) of v0 {LOW[0]}-{HIGH[0]} "
          f"m/s, mass {LOW[1]:g}-{HIGH[1]:g} kg, c_spool, c_annulus 1-2; limit {limit_s:g} s "
          "each:")
    try:
        for name, region_of, slope_step in cases:
            lumped.integration.initial_region = region_of
            lumped.plant.INERTANCE_SLOPE_STEP_M = slope_step
            stalled, times, residual = sweep(buffer, draws, limit_s)
            print(f"  {name}: {stalled} past the limit; the others' median "
                  f"{statistics.median(times):.3f} s, slowest {max(times):.3f} s, largest "
                  f"energy residual {residual:.2e}")
    finally:
        lumped.integration.initial_region = with_boundaries
        lumped.plant.INERTANCE_SLOPE_STEP_M = step


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--draws", type=int, default=200)
    parser.add_argument("--limit-s", type=float, default=10.0)
    parser.add_argument("--stall-s", type=float, default=10.0)
    args = parser.parse_args(argv)
    buffer = lumped.load_buffer()
    print_jump(buffer)
    print_stall(buffer, args.stall_s)
    print_difference_noise(buffer)
    print_sweeps(buffer, args.draws, args.limit_s)


if __name__ == "__main__":
    main()
