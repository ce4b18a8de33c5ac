"""Benchmark of simulate_many's compiled batched engine against sequential simulate, side by
side in one run (interleaved repeats, medians), on the same seeded random landings (v0 uniform
1-6 m/s, mass 25 t +- 40 %, the variable damper; 2 s each), for the paper model (rtol 1e-6),
the physical model's orifice law with rigid oil and the polytrope (the holes and gas column
of data/buffer_physical.toml's refit, as benchmarks/bench_physical.py's "orifice law (rigid,
polytrope)"; its default rtol 1e-7), the same with data/buffer_physical.toml's real gas (rigid
oil), and data/buffer_physical.toml itself (orifice law, real gas, compressible oil: RODAS in
the compiled engine against simulate's LSODA, rtol 1e-7).

    .venv/bin/python benchmarks/bench_batch.py                  # 40 landings, 5 repeats
    .venv/bin/python benchmarks/bench_batch.py --count 100 --orifice-count 20 \
        --real-gas-count 20 --physical-count 4 --repeat 5      # README's figures
    .venv/bin/python benchmarks/bench_batch.py --count 0 --orifice-count 0 \
        --real-gas-count 0 --physical-count 4 --repeat 3       # one model alone (a count 0)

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


REAL_GAS_KEYS = ("model", "thermal_time_constant_s", "wall_temperature_K")
"""data/buffer_physical.toml's [gas] entries that switch on its real gas."""


def models() -> dict:
    paper = lumped.load_buffer()
    physical = lumped.load_buffer(lumped.DEFAULT_BUFFER_PATH.with_name("buffer_physical.toml"))
    refit = {key: getattr(getattr(physical, key[0]), key[1]) for key in PHYSICAL_FITTED}
    orifice = paper.with_values({("passages", "law"): "orifice", **refit})
    return {"paper model": paper,
            "orifice law (rigid, polytrope)": orifice,
            "real gas (orifice, rigid oil)": orifice.with_values(
                {("gas", key): getattr(physical.gas, key) for key in REAL_GAS_KEYS}),
            "data/buffer_physical.toml (compressible oil)": physical}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--count", type=int, default=40,
                        help="paper-model landings a repeat (0: none)")
    parser.add_argument("--orifice-count", type=int, default=10,
                        help="orifice-law landings a repeat (0: none)")
    parser.add_argument("--real-gas-count", type=int, default=10,
                        help="real-gas landings (rigid oil) a repeat (0: none)")
    parser.add_argument("--physical-count", type=int, default=1,
                        help="data/buffer_physical.toml landings a repeat (0: none)")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    counts = (args.count, args.orifice_count, args.real_gas_count, args.physical_count)
    buffers = {name: buffer for (name, buffer), count in zip(models().items(), counts)
               if count > 0}
    cases = {name: design(buffer, count) for (name, buffer), count in
             zip(models().items(), counts) if count > 0}
    start = time.perf_counter()
    for name, buffer in buffers.items():
        simulate_many(buffer, cases[name].iloc[:1])
        lumped.simulate(buffer, v0=3.0)       # warm-up of the reference path
    print(f"first compiled calls (compile or load the cache) and warm-up: "
          f"{time.perf_counter() - start:.1f} s")
    rates = {(name, engine): [] for name in buffers for engine in ENGINES}
    for _ in range(args.repeat):
        for name, engine in rates:
            start = time.perf_counter()
            table = simulate_many(buffers[name], cases[name],
                                  engine="auto" if engine == "compiled" else engine)
            rates[name, engine].append(len(table) / (time.perf_counter() - start))
            if (table["error"] != "").any():
                raise SystemExit(f"{name}, {engine}: a landing failed")
    medians = {key: statistics.median(values) for key, values in rates.items()}
    for (name, engine), value in medians.items():
        values = rates[name, engine]
        print(f"{name}, {engine}: median {value:.1f} landings/s ({min(values):.1f}-"
              f"{max(values):.1f}, n = {args.repeat} x {len(cases[name])})")
    for name in buffers:
        print(f"{name}: simulate_many / sequential simulate throughput: "
              f"{medians[name, 'compiled'] / medians[name, 'reference']:.1f}x")
    paper, orifice = list(models())[:2]
    if paper not in buffers or orifice not in buffers:
        return
    for engine in ENGINES:
        print(f"orifice-law landing / laminar landing cost, {engine}: "
              f"{medians[paper, engine] / medians[orifice, engine]:.2f}")


if __name__ == "__main__":
    main()
