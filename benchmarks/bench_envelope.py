"""How fast ``hpbuffer envelope`` runs its landings: seconds per landing in this process and
on a LocalCluster of 2 workers, side by side in one run (interleaved repeats, medians), and the
time 10^5 landings would take at each rate.

    .venv/bin/python benchmarks/bench_envelope.py                       # 8 base samples, 3 repeats
    .venv/bin/python benchmarks/bench_envelope.py --samples 32 --repeat 3

The landings are those of data/envelope_example.toml (six inputs: N (6 + 2) landings), run
through the command's own path (spec, Saltelli sample, cases, lumped.simulate_many batches on
validation.io.cluster). The LocalCluster of 2 processes is started once (its start, which the
command pays once per run, is printed apart) and the repeats run on it by its address; "per
landing" divides a run's wall time by its landings. The rate depends on lumped.simulate_many's
engine: measure again when a faster one lands.
"""
from __future__ import annotations

import argparse
import statistics
import time

import lumped
from lumped.datafile import DATA_DIR

from validation.envelope.sampling import input_table, landing_cases, saltelli_sample
from validation.envelope.spec import load_spec
from validation.io.cluster import run_batches, split_cases

TARGET_LANDINGS = 100_000
TARGET_S = 600.0


def cases_of(samples: int):
    buffer = lumped.load_buffer()
    spec = load_spec(DATA_DIR / "envelope_example.toml", buffer)
    values, blocks = saltelli_sample(spec.inputs, samples, seed=0)
    cases, _ = landing_cases(spec, buffer, input_table(spec, values, blocks))
    return buffer, cases


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=8)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--batch-size", type=int, default=32)
    args = parser.parse_args()
    buffer, cases = cases_of(args.samples)
    batches = split_cases(cases, args.batch_size)
    import distributed  # the benchmark's own cluster, started once
    start = time.perf_counter()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        start_s = time.perf_counter() - start
        modes = {"in process (--jobs 1)": ("local", 1),
                 "LocalCluster, 2 workers": (cluster.scheduler_address, 2)}
        times = {name: [] for name in modes}
        for _ in range(args.repeat):
            for name, (scheduler, jobs) in modes.items():
                start = time.perf_counter()
                table = run_batches(buffer, batches, scheduler, jobs, progress=False)
                times[name].append(time.perf_counter() - start)
                assert len(table) == len(cases)
    n = len(cases)
    print(f"{n} landings of data/envelope_example.toml per run, {args.repeat} repeats, "
          f"batches of {args.batch_size}; LocalCluster start {start_s:.1f} s")
    base = statistics.median(times[next(iter(modes))])
    for name, values in times.items():
        median = statistics.median(values)
        per = median / n
        print(f"  {name}: median {median:.2f} s ({min(values):.2f}-{max(values):.2f}), "
              f"{1e3 * per:.1f} ms per landing, speed-up {base / median:.2f}x; 10^5 landings: "
              f"{per * TARGET_LANDINGS / 60:.0f} min (target {TARGET_S / 60:.0f} min)")


if __name__ == "__main__":
    main()
