"""One 3 m/s landing (``lumped.simulate``, paper model) of several checkouts, interleaved.

    .venv/bin/python benchmarks/bench_landing_checkouts.py CHECKOUT... [--landings N] [--rounds N]

Each round runs every checkout in a fresh process (its ``lumped`` first on sys.path), times N
landings after one warm-up and prints the median; the rounds interleave the checkouts so that
the machine's changing speed falls on all of them alike.
"""
from __future__ import annotations

import argparse
import subprocess
import sys

CHILD = """
import statistics, sys, time
sys.path.insert(0, sys.argv[1])
import lumped
buffer = lumped.load_buffer()
lumped.simulate(buffer, v0=3.0)
times = []
for _ in range(int(sys.argv[2])):
    start = time.perf_counter()
    lumped.simulate(buffer, v0=3.0)
    times.append(time.perf_counter() - start)
print(f"{1e3 * statistics.median(times):.1f}")
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkouts", nargs="+")
    parser.add_argument("--landings", type=int, default=10)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    medians = {c: [] for c in args.checkouts}
    for _ in range(args.rounds):
        for checkout in args.checkouts:
            out = subprocess.run([sys.executable, "-c", CHILD, checkout, str(args.landings)],
                                 capture_output=True, text=True, check=True, cwd="/")
            medians[checkout].append(float(out.stdout.strip()))
    for checkout, values in medians.items():
        print(f"{checkout}: " + ", ".join(f"{v:.1f}" for v in values) + " ms (medians per round)")


if __name__ == "__main__":
    main()
