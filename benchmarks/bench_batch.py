"""Benchmark of simulate_many's compiled batched engine against sequential simulate, side by
side in one run (interleaved repeats, medians), on the same seeded random landings of the paper
model (v0 uniform 1-6 m/s, mass 25 t +- 40 %, the variable damper; 2 s each, LSODA's default
rtol 1e-6 for both).

    .venv/bin/python benchmarks/bench_batch.py                  # 40 landings, 5 repeats
    .venv/bin/python benchmarks/bench_batch.py --count 100 --repeat 7

Printed: each engine's median landings per second and their ratio. The compiled engine is
compiled (or loaded from numba's cache) by a warm-up call before the timing; the time of that
first call in a fresh process is printed too.
"""
from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import pandas as pd

import lumped
from lumped.batch import simulate_many


def design(buffer, count: int, seed: int = 2015) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    mass = buffer.vehicle.vehicle_mass_kg
    return pd.DataFrame({"v0": rng.uniform(1.0, 6.0, count),
                         "mass": rng.uniform(0.6 * mass, 1.4 * mass, count)})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--count", type=int, default=40, help="landings per repeat")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    buffer = lumped.load_buffer()
    cases = design(buffer, args.count)
    start = time.perf_counter()
    simulate_many(buffer, cases.iloc[:1], engine="compiled")
    print(f"first compiled call (compile or load the cache): {time.perf_counter() - start:.1f} s")
    lumped.simulate(buffer, v0=3.0)     # warm-up of the reference path
    rates = {"reference": [], "compiled": []}
    for _ in range(args.repeat):
        for engine in rates:
            start = time.perf_counter()
            table = simulate_many(buffer, cases, engine=engine)
            rates[engine].append(len(cases) / (time.perf_counter() - start))
            if (table["error"] != "").any():
                raise SystemExit(f"{engine}: a landing failed")
    medians = {engine: statistics.median(values) for engine, values in rates.items()}
    for engine, value in medians.items():
        spread = f"{min(rates[engine]):.1f}-{max(rates[engine]):.1f}"
        print(f"{engine}: median {value:.1f} landings/s ({spread}, n = {args.repeat} x "
              f"{args.count})")
    print(f"compiled / sequential simulate throughput: "
          f"{medians['compiled'] / medians['reference']:.1f}x")


if __name__ == "__main__":
    main()
