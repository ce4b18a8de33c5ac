"""The whole ``hpbuffer sweep`` command of several checkouts, side by side in one run
(interleaved repeats, medians): e.g. this branch's dask.distributed path against main's.

    .venv/bin/python benchmarks/bench_sweep_checkouts.py /work/main . --count 1000 --repeat 3

Each checkout's code runs with this interpreter and PYTHONPATH set to the checkout (its own
packages first); the load average before and after is printed, since other work on the machine
moves every row.
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def one_sweep(checkout: Path, count: int, jobs: int, out: Path) -> float:
    """Wall time in s of one whole sweep command of ``checkout``."""
    env = dict(os.environ, PYTHONPATH=str(checkout))
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "validation.cli", "sweep", "--count", str(count),
                    "--jobs", str(jobs), "--no-progress", "--out", str(out)], cwd=checkout,
                   env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkouts", nargs="+", type=Path)
    parser.add_argument("--count", type=int, default=1000)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    checkouts = [c.resolve() for c in args.checkouts]
    times = {c: [] for c in checkouts}
    print(f"load average before: {os.getloadavg()}")
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeat):
            for checkout in checkouts:
                times[checkout].append(one_sweep(checkout, args.count, args.jobs,
                                                 Path(tmp) / "sweep.csv"))
    print(f"load average after: {os.getloadavg()}")
    first = statistics.median(times[checkouts[0]])
    for checkout, values in times.items():
        median = statistics.median(values)
        print(f"{checkout}: median {median:.1f} s ({', '.join(f'{v:.1f}' for v in values)}); "
              f"{median / first:.2f}x the first")


if __name__ == "__main__":
    main()
