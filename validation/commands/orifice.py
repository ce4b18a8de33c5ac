"""``hpbuffer orifice``: laminar flow through a chamber - hole - chamber orifice (flow2d)."""
from __future__ import annotations

from validation.commands import add_oil_options


def register(subparsers) -> None:
    """Add the ``orifice`` subcommand (its handler: validation.handlers.orifice)."""
    parser = subparsers.add_parser(
        "orifice", help="laminar resistance of a hole between two chambers (axisymmetric FV)",
        description="Solve the steady laminar flow through a round hole between two coaxial "
                    "chambers and report R = dP/Q between the inlet plane of the upstream "
                    "chamber and the outlet plane of the downstream chamber (chamber losses "
                    "included).")
    parser.add_argument("--radius", type=float, required=True, metavar="M", help="hole radius, m")
    parser.add_argument("--length", type=float, required=True, metavar="M", help="hole length, m")
    parser.add_argument("--chamber-radius", type=float, metavar="M",
                        help="chamber radius, m (default: flow2d.cases.CHAMBER_SIZE_IN_HOLE_RADII "
                             "hole radii)")
    parser.add_argument("--chamber-length", type=float, metavar="M",
                        help="chamber length, m (default: flow2d.cases.CHAMBER_SIZE_IN_HOLE_RADII "
                             "hole radii)")
    parser.add_argument("--downstream-length", type=float, metavar="M",
                        help="downstream chamber length, m (default: above hole Re 10 and "
                             "with --reynolds, doubled from --chamber-length until R changes by "
                             "< 0.2 %% when doubled; below, --chamber-length)")
    add_oil_options(parser)
    flow = parser.add_mutually_exclusive_group(required=True)
    flow.add_argument("--flow-rate", type=float, metavar="M3_S", help="volume flow rate, m^3/s")
    flow.add_argument("--reynolds", metavar="LIST",
                      help="hole Reynolds numbers rho V 2a / mu, increasing, comma-separated "
                           "(e.g. 1,10,100,300,1000,2000): the discharge coefficient C_d(Re) by "
                           "continuation, with Roache's GCI per point (three meshes)")
    parser.add_argument("--csv", metavar="FILE",
                        help="with --reynolds: write C_d(Re) and its GCI as CSV")
    parser.add_argument("--refine", type=int, default=0, metavar="LEVEL",
                        help="mesh level; each level multiplies the cell counts by sqrt(2) per direction")
    parser.add_argument("--gci", action="store_true",
                        help="also solve two coarser meshes and report Roache's GCI")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--vtk", metavar="FILE", help="write the fields as VTK (ParaView)")
    parser.add_argument("--plot", metavar="FILE",
                        help="write a PNG of pressure and speed (with --reynolds: of C_d(Re) "
                             "against the Lichtarowicz-Duggins-Markland correlation)")
