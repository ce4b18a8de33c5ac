"""Benchmark of simulate_many's compiled batched engine against sequential simulate, side by
side in one run (interleaved repeats, medians), on the same seeded random landings (v0 uniform
1-6 m/s, mass 25 t +- 40 %, the variable damper; 2 s each), for the paper model (rtol 1e-6)
and the physical model's orifice law with rigid oil and the polytrope (the holes and gas column
of data/buffer_physical.toml's refit, as benchmarks/bench_physical.py's "orifice law (rigid,
polytrope)"; its default rtol 1e-7).

    .venv/bin/python benchmarks/bench_batch.py                  # 40 landings, 5 repeats
    .venv/bin/python benchmarks/bench_batch.py --count 100 --repeat 5 --orifice-count 20

Printed: each model's and engine's median landings per second, compiled over sequential for
each model, and the cost of an orifice-law landing over a laminar one in each engine. The
compiled engine is compiled (or loaded from numba's cache) by a warm-up call before the timing;
the time of that first call in a fresh process is printed too.
"""
from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import pandas as pd

import lumped
from lumped.batch import simulate_many
from lumped.fit import PHYSICAL_FITTED

ENGINES = ("reference", "compiled")


def design(buffer, count: int, seed: int = 2015) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    mass = buffer.vehicle.vehicle_mass_kg
    return pd.DataFrame({"v0": rng.uniform(1.0, 6.0, count),
                         "mass": rng.uniform(0.6 * mass, 1.4 * mass, count)})


def models() -> dict:
    paper = lumped.load_buffer()
    physical = lumped.load_buffer(lumped.DEFAULT_BUFFER_PATH.with_name("buffer_physical.toml"))
    refit = {key: getattr(getattr(physical, key[0]), key[1]) for key in PHYSICAL_FITTED}
    return {"paper model": paper,
            "orifice law (rigid, polytrope)": paper.with_values(
                {("passages", "law"): "orifice", **refit})}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--count", type=int, default=40, help="paper-model landings a repeat")
    parser.add_argument("--orifice-count", type=int, default=10,
                        help="orifice-law landings a repeat")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    buffers = models()
    cases = {name: design(buffer, count) for (name, buffer), count in
             zip(buffers.items(), (args.count, args.orifice_count))}
    start = time.perf_counter()
    for name, buffer in buffers.items():
        simulate_many(buffer, cases[name].iloc[:1], engine="compiled")
        lumped.simulate(buffer, v0=3.0)       # warm-up of the reference path
    print(f"first compiled calls (compile or load the cache) and warm-up: "
          f"{time.perf_counter() - start:.1f} s")
    rates = {(name, engine): [] for name in buffers for engine in ENGINES}
    for _ in range(args.repeat):
        for name, engine in rates:
            start = time.perf_counter()
            table = simulate_many(buffers[name], cases[name], engine=engine)
            rates[name, engine].append(len(table) / (time.perf_counter() - start))
            if (table["error"] != "").any():
                raise SystemExit(f"{name}, {engine}: a landing failed")
    medians = {key: statistics.median(values) for key, values in rates.items()}
    for (name, engine), value in medians.items():
        values = rates[name, engine]
        print(f"{name}, {engine}: median {value:.1f} landings/s ({min(values):.1f}-"
              f"{max(values):.1f}, n = {args.repeat} x {len(cases[name])})")
    paper, orifice = buffers
    for name in buffers:
        print(f"{name}: compiled / sequential simulate throughput: "
              f"{medians[name, 'compiled'] / medians[name, 'reference']:.1f}x")
    for engine in ENGINES:
        print(f"orifice-law landing / laminar landing cost, {engine}: "
              f"{medians[paper, engine] / medians[orifice, engine]:.2f}")


if __name__ == "__main__":
    main()
