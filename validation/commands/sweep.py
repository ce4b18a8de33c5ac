"""``hpbuffer sweep``: many landings over touchdown speed and mass, on dask.distributed, as CSV."""
from __future__ import annotations

import os
from pathlib import Path

from lumped.datafile import DEFAULT_BUFFER_PATH


def add_cluster_arguments(parser) -> None:
    """--scheduler, --jobs and --batch-size: where and in which batches the landings run
    (validation.io.cluster; `hpbuffer envelope` takes them too)."""
    parser.add_argument("--scheduler", default="local", metavar="local|tcp://HOST:PORT",
                        help="'local' (default): a LocalCluster of --jobs worker processes "
                             "(--jobs 1: in this process); tcp://HOST:PORT: the running "
                             "`dask scheduler` there and its workers")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, metavar="N",
                        help="worker processes of the LocalCluster (default: the CPU count)")
    parser.add_argument("--batch-size", type=int, default=32, metavar="N",
                        help="landings per task (the results do not depend on it; the split "
                             "is the same on every scheduler)")


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "sweep", help="sweep landings over touchdown speed and mass (CSV)",
        description="Simulate COUNT landings on a scrambled Halton design over the v0 and mass "
                    "ranges and write one CSV row of metrics per landing.")
    parser.add_argument("--params", type=Path, default=DEFAULT_BUFFER_PATH, metavar="FILE")
    parser.add_argument("--count", type=int, default=1000, metavar="N")
    parser.add_argument("--v0-range", type=float, nargs=2, default=(1.0, 6.0),
                        metavar=("MIN_M_S", "MAX_M_S"))
    parser.add_argument("--mass-range", type=float, nargs=2, default=(15000.0, 35000.0),
                        metavar=("MIN_KG", "MAX_KG"))
    parser.add_argument("--damper", choices=("variable", "fixed"), default="variable")
    parser.add_argument("--t-end", type=float, default=2.0, metavar="S")
    add_cluster_arguments(parser)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("sweep.csv"), metavar="FILE")
    parser.add_argument("--no-progress", action="store_true")
