"""``hpbuffer report``: the validation report (index.html, summary.json, CSV tables)."""
from __future__ import annotations


def register(subparsers) -> None:
    """Add the ``report`` subcommand."""
    parser = subparsers.add_parser(
        "report", help="run the whole chain and write the validation report",
        description="Run every stage (parameters, paper reproduction, the paper's consistency, "
                    "solver verification, passage resistances, the 54 MPa check, Reynolds "
                    "validity, regression, assumptions) and write DIR/index.html, "
                    "DIR/summary.json and the tables as CSV. Exits 1 when a check fails.")
    parser.add_argument("--out", default="report", metavar="DIR",
                        help="output folder, replaced only when the run succeeds (default: report)")
    parser.add_argument("--quick", action="store_true",
                        help="coarse meshes and fewer landings per section (under a minute)")
    parser.add_argument("--params", metavar="FILE", help="buffer data file of either model "
                        "(default data/buffer.toml)")
    parser.add_argument("--calibration", metavar="FILE", help="resistance calibration file "
                        "(TOML): the laminar kind for the paper model (section cfd54's default "
                        "data/calibration.toml), the physical kind for a physical file (default "
                        "none)")
