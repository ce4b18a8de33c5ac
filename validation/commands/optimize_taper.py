"""``hpbuffer optimize-taper``: the variable damper's bore profile that minimises the worst
overload over a landing envelope."""
from __future__ import annotations

from pathlib import Path

from lumped.datafile import DATA_DIR


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "optimize-taper", help="optimise the damper's taper d(x) over a landing envelope",
        description="Search the monotone spline bore profile d(x) of the variable damper (knots "
                    "within [d_6, d_7]) that minimises the worst overload over the spec's "
                    "envelope with no bottoming and a stroke margin (seeded differential "
                    "evolution); write the optimised parameter file, the comparison with the "
                    "paper's linear taper (CSV) and a figure into --out.")
    parser.add_argument("--spec", type=Path, default=DATA_DIR / "taper_spec.toml",
                        metavar="FILE.toml", help="envelope, constraint and search "
                        "(default data/taper_spec.toml)")
    parser.add_argument("--out", type=Path, default=Path("taper"), metavar="DIR",
                        help="output folder (default ./taper)")
    parser.add_argument("--seed", type=int, default=None, metavar="S",
                        help="overrides the spec's [search] seed")
    parser.add_argument("--jobs", type=int, default=1, metavar="N",
                        help="worker processes evaluating a population (same result; default 1)")
    parser.add_argument("--no-progress", action="store_true")
