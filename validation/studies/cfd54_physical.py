"""Section cfd54's study for a buffer of the physical model: its own maximum compression
against the CFD and the hydrostatic value, without the paper's laminar calibration.

The paper model's study (:mod:`validation.studies.cfd54`) drives the CFD with the laminar
calibration (data/calibration.toml: factors on Hagen-Poiseuille, an implied d_5, a fitted oil
inertance); none of it belongs to the orifice law, compressible oil or real gas, which
``lumped.plant`` refuses to combine with it. For a physical buffer the landing is the report's
own 3 m/s landing (its ``--calibration``, a physical one of ``[discharge.<passage>]`` tables, or
none: the data file's own laws), and at its ``max_stroke`` event:

* every passage's flow, its rate and the chamber pressures are the lumped network's (the
  compressible oil's chambers: the damping holes carry the flow of the decompressing oil, the
  P_n -> P_1 group the flow the returning spool drives);
* the CFD lower-chamber pressure is P_1 (the gas) plus the CFD pressure drop of each group at
  its lumped flow, as :mod:`validation.studies.stroke` takes it: flow2d at the instant's flow up
  to its laminar reach, above it the stored OpenFOAM points of data/calibration_physical.toml.
  The spool holes carry the P_n -> P_1 group's drop (the annulus beside them shares it; flow2d's
  steady gap solve does not reach its Re), the damping holes that of P_2 -> P_n (the flow hole
  beside them shares it);
* the hydrostatic value is P_n plus the oil's deceleration in the damping group, rho L / A
  dQ/dt (plug flow, :func:`validation.coupling.instant.group_inertial_dp`): with the body at
  rest the damping holes carry only the compressible oil's flow. It is not the gas pressure
  plus the deceleration, as it is in the paper model (its spool is seated at that instant):
  here the returning spool drives flow through P_n -> P_1, a drop that the CFD checks.

:func:`run` returns one :class:`PhysicalCfd54Result`; :func:`validation.checks.cfd54.physical_checks`
judges it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from lumped.datafile import shown_path
from lumped.reported import load_reported

from validation.coupling.instant import (DOWNSTREAM_GROUP, UPSTREAM_GROUP, group_inertial_dp,
                                         passage_states)
from validation.studies.stroke import (PHYSICAL_CALIBRATION, StrokePoint, cfd_tables,
                                       hole_point, rans_range)

GROUP_HOLES = (("P_2 -> P_n", "inner_holes"), ("P_n -> P_1", "spool_holes"))
"""(group, the hole set whose CFD gives its pressure drop): the flow hole shares the damping
holes' drop, the annulus (and the one-way valve, closed in compression) the spool holes'."""


@dataclass(frozen=True)
class GroupDrop:
    """One group's pressure drop at maximum compression (Pa), with the signed lumped flow of
    its hole set (m^3/s; ``point`` None: no flow)."""
    group: str
    passage: str
    lumped_dp_Pa: float
    flow_m3_s: float
    point: StrokePoint | None

    @property
    def cfd_dp_Pa(self) -> float:
        """The CFD drop, signed as the flow (0 without flow, nan where no CFD reaches)."""
        if self.point is None:
            return 0.0
        return math.copysign(self.point.dp_cfd_Pa, self.flow_m3_s)


@dataclass(frozen=True, eq=False)
class PhysicalCfd54Result:
    """The physical buffer's maximum compression: lumped, CFD and hydrostatic lower-chamber
    pressures (Pa, s, m/s), each group's drop and the calibration the landing ran."""
    time_s: float
    stroke_m: float
    spool_velocity_m_s: float
    p_gas_Pa: float
    p_inner_Pa: float
    lumped_p_lower_Pa: float
    inertial_dp_upstream_Pa: float
    inertial_dp_downstream_Pa: float
    groups: tuple[GroupDrop, ...]
    flows_m3_s: tuple[tuple[str, float], ...]
    calibration_source: str
    cfd_table_file: str
    paper_Pa: float
    landing: object = field(default=None, repr=False)
    missing: tuple[str, ...] = ()

    @property
    def hydrostatic_p_lower_Pa(self) -> float:
        """P_n plus the oil's deceleration in the P_2 -> P_n group (plug flow), Pa: the lower
        chamber when the body's flow has stopped (the P_n -> P_1 group still carries the
        spool's, so the gas pressure is not hydrostatic with it)."""
        return self.p_inner_Pa + self.inertial_dp_upstream_Pa

    @property
    def cfd_p_lower_Pa(self) -> float:
        """P_1 plus the CFD drop of both groups at their lumped flows, Pa (nan where a group
        carrying flow has no CFD)."""
        return self.p_gas_Pa + sum(g.cfd_dp_Pa for g in self.groups)


def run(buffer, landing, calibration_label: str,
        cfd_table_file: str | Path = PHYSICAL_CALIBRATION) -> PhysicalCfd54Result:
    """The physical buffer's ``landing`` at its maximum compression (module docstring);
    ``calibration_label`` names the calibration it ran (or none), ``cfd_table_file`` holds the
    stored OpenFOAM points above flow2d's laminar reach."""
    event = landing.events["max_stroke"]
    states, net = passage_states(buffer, landing)
    rho = buffer.oil.density_kg_m3
    path = Path(cfd_table_file)
    tables, limits, missing = ({}, {}, (f"{path} is missing: above flow2d's laminar reach no "
                                         "CFD is compared (hpbuffer calibrate --model physical)",))
    if path.is_file():
        tables, limits, missing = cfd_tables(path), rans_range(path), ()
    lumped_dp = {"P_2 -> P_n": net.p_lower_Pa - net.p_inner_Pa,
                 "P_n -> P_1": net.p_inner_Pa - net.p_upper_Pa}
    row = {"time_s": event.time_s, "stroke_m": event.stroke_m,
           **{f"q_{name}_m3_s": s.flow_rate_m3_s for name, s in states.items()}}
    groups = tuple(GroupDrop(group, passage, lumped_dp[group], states[passage].flow_rate_m3_s,
                             hole_point(buffer, passage, row, tables, limits))
                   for group, passage in GROUP_HOLES)
    missing += tuple(f"{g.group}: {g.passage} at Re = {g.point.reynolds:.4g} has no CFD (beyond "
                     "flow2d's laminar reach and the stored OpenFOAM points)"
                     for g in groups if g.point is not None and g.point.source == "none")
    return PhysicalCfd54Result(
        float(event.time_s), float(event.stroke_m), float(event.spool_velocity_m_s),
        float(net.p_upper_Pa), float(net.p_inner_Pa), float(net.p_lower_Pa),
        group_inertial_dp(states, UPSTREAM_GROUP, rho),
        group_inertial_dp(states, DOWNSTREAM_GROUP, rho), groups,
        tuple((name, s.flow_rate_m3_s) for name, s in states.items()), calibration_label,
        shown_path(path), load_reported()["landing_3ms_variable"]["p_lower_cfd_Pa"], landing,
        missing)
