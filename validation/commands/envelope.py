"""``hpbuffer envelope``: Monte Carlo landings over a spec of input distributions, with the
probability of bottoming out, quantiles and Sobol' indices (docs/envelope.md)."""
from __future__ import annotations

from pathlib import Path

from lumped.datafile import DEFAULT_BUFFER_PATH

from validation.commands.sweep import add_cluster_arguments


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "envelope", help="landings over input distributions: bottoming, P50/P99, Sobol' indices",
        description="Sample the spec's input distributions (SALib's Saltelli/Sobol' design: "
                    "N (D + 2) landings for D inputs), run the landings on dask.distributed and "
                    "write per-landing results, the probability of bottoming out and P50/P99 of "
                    "overload, peak pressure and stroke with confidence intervals, Sobol' "
                    "first-order and total indices, and figures into --out.")
    parser.add_argument("--spec", type=Path, required=True, metavar="FILE",
                        help="envelope spec (TOML; e.g. data/envelope_example.toml)")
    parser.add_argument("--samples", type=int, required=True, metavar="N",
                        help="base samples N of the Saltelli design (a power of 2 is best); "
                             "the run simulates N (D + 2) landings")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, required=True, metavar="DIR")
    parser.add_argument("--params", type=Path, default=DEFAULT_BUFFER_PATH, metavar="FILE")
    add_cluster_arguments(parser)
    parser.add_argument("--no-figures", action="store_true")
    parser.add_argument("--no-progress", action="store_true")
