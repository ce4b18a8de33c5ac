"""How much the one-piece valve's steady start understates the inertial drop at t_max.

Run:  .venv/bin/python benchmarks/valve_start_bias.py

The valve's march (validation.valve_cfd) starts from a steady state 0.12 ms before t_max; the
lumped flow was already decelerating before that. This script solves the one-dimensional
unsteady developed flow (rho du/dt = G + mu lap(u), no-slip walls, no entrance or exit
effects) in the valve's parallel passages, which share one pressure drop, for the same linear
deceleration of the inlet flow to zero at t_max, started from a steady state 0, 1 and 5 ms
before the valve's start (the flow then higher, on the same line). It prints the pressure drop
of the bottom plate (flow hole and damping-hole slot) and of the spool group (spool-hole slot
and annular gap) at t_max, and its change from the steady start at the valve's t0. A model
estimate of the bias's sign and size, not a check (the earlier flow runs at Re up to ~1000).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.sparse import diags, identity
from scipy.sparse.linalg import splu

import lumped
from validation.cfd54 import calibration_for, implied_buffer, quasi_steady
from validation.passage_cfd import unique_times
from validation.valve_cfd import start_time_s, valve_geometry

CELLS = 400
STEPS_PER_WINDOW = 2000
PRIOR_DECELERATION_S = (0.0, 1e-3, 5e-3)


def radial_operator(r0: float, r1: float, n: int):
    """Finite-volume (1/r) d/dr (r du/dr) on n cells of [r0, r1], no slip at r1 (and at r0 > 0),
    symmetry at r0 = 0; returns the sparse operator (1/m^2) and the ring areas 2 pi r dr (m^2)."""
    edges = np.linspace(r0, r1, n + 1)
    rc, dr = 0.5 * (edges[1:] + edges[:-1]), edges[1] - edges[0]
    main, lower, upper = np.zeros(n), np.zeros(n - 1), np.zeros(n - 1)
    for i in range(n):
        if i < n - 1:
            main[i] -= edges[i + 1] / dr
            upper[i] += edges[i + 1] / dr
        else:
            main[i] -= edges[n] / (dr / 2)
        if i > 0:
            main[i] -= edges[i] / dr
            lower[i - 1] += edges[i] / dr
        elif r0 > 0:
            main[i] -= edges[0] / (dr / 2)
    operator = diags(1.0 / (rc * dr)) @ diags([lower, main, upper], [-1, 0, 1])
    return operator.tocsc(), 2.0 * math.pi * rc * dr


def inertial_drop_Pa(passages, q0: float, window_s: float, prior_s: float, mu: float,
                     rho: float) -> float:
    """Pressure drop (Pa) shared by ``passages`` [(r0, r1, L), ...] at the end of a linear
    deceleration q(t) = q0 (1 - t / window_s) to zero, started steady at t = -prior_s."""
    steps = STEPS_PER_WINDOW + int(round(prior_s / window_s * STEPS_PER_WINDOW))
    dt = (window_s + prior_s) / steps
    systems = []
    for r0, r1, length in passages:
        lap, w = radial_operator(r0, r1, CELLS)
        step = splu(((rho / dt) * identity(CELLS) - mu * lap).tocsc())
        steady = splu((-mu * lap).tocsc()).solve(np.ones(CELLS))  # u per unit gradient
        systems.append((step, w, steady, length))
    flow = lambda t: q0 * (1.0 - t / window_s)  # noqa: E731
    t = -prior_s
    dp0 = flow(t) / sum(w @ s / length for _, w, s, length in systems)
    u = [dp0 * s / length for _, _, s, length in systems]
    dp = dp0
    for _ in range(steps):
        t += dt
        a = [step.solve(rho / dt * uk) for (step, _, _, _), uk in zip(systems, u)]
        b = [step.solve(np.full(CELLS, 1.0 / length)) for step, _, _, length in systems]
        qa = sum(w @ x for (_, w, _, _), x in zip(systems, a))
        qb = sum(w @ x for (_, w, _, _), x in zip(systems, b))
        dp = (flow(t) - qa) / qb
        u = [x + dp * y for x, y in zip(a, b)]
    return float(dp)


def main() -> None:
    buffer = lumped.load_buffer()
    calibration, raw, _ = calibration_for(None)
    landing = lumped.simulate(buffer, calibration=quasi_steady(calibration))
    t_max = float(landing.events["max_stroke"][0])
    t0 = start_time_s(landing.history, t_max)
    h = unique_times(landing.history)
    q0 = float(np.interp(t0, h["time_s"], h["q_displaced_m3_s"]))
    g = valve_geometry(implied_buffer(buffer, raw), 0.08, float(np.interp(
        t_max, h["time_s"], h["annulus_length_m"])))
    mu, rho = buffer.oil.viscosity_Pa_s, buffer.oil.density_kg_m3
    groups = {
        "bottom plate": [(0.0, g.flow_hole_radius_m, g.plate_length_m),
                         (g.inner_ring.inner_radius_m, g.inner_ring.outer_radius_m,
                          g.plate_length_m)],
        "spool group": [(g.spool_ring.inner_radius_m, g.spool_ring.outer_radius_m,
                         g.spool_holes_length_m),
                        (g.guide_radius_m, g.chamber_radius_m, g.spool_length_m)],
    }
    print(f"valve start t0 = {t0:.6f} s, t_max = {t_max:.6f} s, q_in(t0) = {q0:.4e} m3/s, "
          f"dQ/dt = {-q0 / (t_max - t0):.4g} m3/s2 (linear)")
    for name, passages in groups.items():
        base = None
        for prior in PRIOR_DECELERATION_S:
            dp = inertial_drop_Pa(passages, q0, t_max - t0, prior, mu, rho)
            base = dp if base is None else base
            print(f"{name:12s} steady start {1e3 * prior:4.1f} ms before t0: drop at t_max "
                  f"{dp / 1e6:+.4f} MPa (change {(dp - base) / 1e6:+.4f} MPa)", flush=True)


if __name__ == "__main__":
    main()
